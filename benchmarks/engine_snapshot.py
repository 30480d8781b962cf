"""Every array of every engine result on every bundled example: write a snapshot, or compare two.

What an engine change is checked against before it lands: the snapshot of the code before it and of the code
after, compared array by array (bit for bit, or the largest relative difference per example with ``--rel``),
and the engine's CPU time per example (``time.process_time``; one evaluation each, pin it with ``taskset -c 0``
and interleave the two checkouts for a fair ratio).  Each example is evaluated as ``motorsel rank`` evaluates it
(:func:`motorsel.selection.evaluated_spec`: the file's couplings plus each motor's free gear); ``--servo`` adds
each axis example with ``mode = "servo"`` (10 A where the file gives no current limit).

    python benchmarks/engine_snapshot.py write OUT.npz [--db URL] [--servo] [FILE.toml ...]
    python benchmarks/engine_snapshot.py compare BEFORE.npz AFTER.npz [--rel]

Run ``write`` in each checkout (``PYTHONPATH=<checkout>`` for another one).  Without ``--db`` a temporary
database is seeded with the bundled catalogues first (not timed).  Prints; asserts nothing.
"""

from __future__ import annotations

import argparse
import dataclasses
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]


def _arrays(prefix: str, obj: object, out: dict[str, np.ndarray]) -> None:
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        for f in dataclasses.fields(obj):
            _arrays(f"{prefix}.{f.name}", getattr(obj, f.name), out)
    elif isinstance(obj, np.ndarray):
        out[prefix] = obj
    elif isinstance(obj, dict):
        for k, v in obj.items():
            _arrays(f"{prefix}.{k}", v, out)


def write(path: str, db: str | None, servo: bool, files: list[str]) -> None:
    if db is None:
        db = f"sqlite:///{tempfile.mkdtemp()}/snapshot.sqlite"
        subprocess.run([sys.executable, "-m", "motorsel", "db", "seed", "--db", db], check=True, capture_output=True)
    from motorsel import selection
    from motorsel.core import engine as eng

    catalog = selection.load_catalog(db)
    paths = [Path(f) for f in files] or sorted((REPO / "data" / "examples").glob("*.toml"))
    out: dict[str, np.ndarray] = {}
    total = 0.0
    for p in paths:
        move = selection.evaluated_spec(selection.as_request(p))
        runs = [(p.stem, move)]
        if servo and move.axis is not None:
            runs.append((f"{p.stem}+servo", dataclasses.replace(move, drive_mode="servo",
                                                                  current_max=move.current_max or 10.0)))
        for name, m in runs:
            t = time.process_time()
            res = eng.evaluate(m, catalog)
            dt = time.process_time() - t
            total += dt
            arrays: dict[str, np.ndarray] = {}
            _arrays("res", res, arrays)
            out.update({f"{name}|{k}": v for k, v in arrays.items()})
            print(f"{name:40} {dt:6.2f} s CPU  {int(np.count_nonzero(res.feasible)):6d} feasible")
    print(f"{'total':40} {total:6.2f} s CPU")
    np.savez_compressed(path, **out)


def compare(before: str, after: str, rel: bool) -> None:
    a, b = np.load(before), np.load(after)
    names = sorted({k.split("|", 1)[0] for k in a.files})
    for name in names:
        keys = [k for k in a.files if k.split("|", 1)[0] == name]
        worst: list[tuple[float, str]] = []
        for k in keys:
            x = a[k]
            if k not in b.files or b[k].shape != x.shape:
                worst.append((np.inf, f"{k.split('|', 1)[1]} (missing or reshaped)"))
                continue
            y = b[k]
            if np.array_equal(x, y, equal_nan=x.dtype.kind in "fc"):
                continue
            if not rel or x.dtype.kind not in "fc" or not np.array_equal(np.isfinite(x), np.isfinite(y)):
                worst.append((np.inf, k.split("|", 1)[1]))
                continue
            fin = np.isfinite(x) & (np.abs(x) > 1e-200)
            d = np.abs(x[fin] - y[fin]) / np.abs(x[fin])
            worst.append((float(d.max(initial=0.0)), k.split("|", 1)[1]))
        worst.sort(reverse=True)
        if not worst:
            print(f"{name:40} identical ({len(keys)} arrays)")
        else:
            shown = ", ".join(f"{k} {v:.1e}" if np.isfinite(v) else f"{k} DIFFERS" for v, k in worst[:4])
            print(f"{name:40} {len(worst)} of {len(keys)} arrays differ: {shown}")
    extra = sorted({k.split("|", 1)[0] for k in b.files} - set(names))
    if extra:
        print("only in", after, ":", ", ".join(extra))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("cmd", choices=("write", "compare"))
    ap.add_argument("paths", nargs="+", help="write: OUT.npz [FILE.toml ...]; compare: BEFORE.npz AFTER.npz")
    ap.add_argument("--db")
    ap.add_argument("--servo", action="store_true")
    ap.add_argument("--rel", action="store_true", help="compare: the largest relative difference of float arrays")
    args = ap.parse_intermixed_args()
    if args.cmd == "write":
        write(args.paths[0], args.db, args.servo, args.paths[1:])
    elif len(args.paths) == 2:
        compare(args.paths[0], args.paths[1], args.rel)
    else:
        ap.error("compare needs BEFORE.npz AFTER.npz")


if __name__ == "__main__":
    main()
