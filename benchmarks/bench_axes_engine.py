"""Throughput of the loaded solver on the candidates the engine really solves, and the axis engine's stages.

For each real-axis example of ``data/examples`` and the bundled catalogue (a database filled in a temporary
directory, not timed): the engine's own inputs -- every valid candidate at the ratio the engine chose, each
direction -- are solved by :func:`motorsel.core.moves.bangbang.solve` with the fixed-sequence Newton
(``USE_FIXED = True``, the default) and with the general iteration alone (the baseline, ``False``), in the
same run; both must agree (``k`` to 1e-12).  Then :func:`motorsel.core.engine.evaluate` is timed whole and
by stage (free gear, main checks, shortest move).  CPU time (``time.process_time``), best of ``--repeat``;
run it with ``taskset -c 0``.  Prints figures, asserts nothing.

    python benchmarks/bench_axes_engine.py [--repeat 3] [--examples ball_screw_axis vertical_lift ...]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = ("ball_screw_axis", "vertical_lift", "belt_axis", "rack_gantry", "robot_arm")


def _best(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.process_time()
        fn()
        best = min(best, time.process_time() - t)
    return best


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--examples", nargs="*", default=list(EXAMPLES))
    ap.add_argument("--db", help="a catalogue database URL (default: a temporary one, seeded)")
    args = ap.parse_args()
    url = args.db
    if url is None:  # a fresh database of the bundled catalogues (not timed)
        url = f"sqlite:///{tempfile.mkdtemp()}/bench.sqlite"
        subprocess.run([sys.executable, "-m", "motorsel", "db", "seed", "--db", url], check=True, capture_output=True)

    from motorsel import selection
    from motorsel.core import axis_checks as ac
    from motorsel.core import engine as eng
    from motorsel.core import engine_axis as ea
    from motorsel.core.candidates import build
    from motorsel.core.moves import bangbang

    catalog = selection.load_catalog(url)
    print(f"bundled catalogue: {len(catalog.motors)} motors, {len(catalog.pairs)} motor-gearhead pairs")
    print(f"{'example':16} {'solves':>7} {'fixed/s':>9} {'general/s':>9} {'ratio':>6} {'max |dk|/k':>10} "
          f"{'engine s':>8} {'free s':>7} {'min-T s':>7}")  # fmt: skip
    for name in args.examples:
        # what `motorsel rank` evaluates: the file's couplings and the free gear (each motor's "ratio needed")
        move = selection.evaluated_spec(selection.as_request(REPO / "data" / "examples" / f"{name}.toml"))
        res = eng.evaluate(move, catalog)
        built = build(move, catalog)
        s = ac.Setup(move, built)
        ok = np.flatnonzero(built.valid)
        sub = s.take(ok)
        ratio = res.gear_ratio[ok]
        dirs = ac.directions(move)
        n = ok.size * len(dirs)

        def solve_all() -> list:
            return [sub.solve(ratio, d, move.move_time) for d in dirs]  # noqa: B023

        fixed = solve_all()
        t_fixed = _best(solve_all, args.repeat)
        bangbang.USE_FIXED = False
        try:
            general = solve_all()
            t_general = _best(solve_all, args.repeat)
        finally:
            bangbang.USE_FIXED = True
        pairs = zip(fixed, general, strict=True)
        dk = max(float(np.max(np.abs(a.k - b.k) / np.where(b.k > 0, b.k, 1.0))) for a, b in pairs)
        stages: dict[str, float] = {}
        saved = {fn: getattr(ea, fn) for fn in ("free_ratio", "shortest")}

        def timer(fn: str, saved: dict = saved, stages: dict = stages):
            def timed(*args, **kwargs):
                t = time.process_time()
                out = saved[fn](*args, **kwargs)
                stages[fn] = stages.get(fn, 0.0) + time.process_time() - t
                return out

            return timed

        for fn in saved:
            setattr(ea, fn, timer(fn))
        try:
            t0 = time.process_time()
            eng.evaluate(move, catalog)
            t_engine = time.process_time() - t0
        finally:
            for fn, f in saved.items():
                setattr(ea, fn, f)
        print(f"{name:16} {n:7d} {n / t_fixed:9.3g} {n / t_general:9.3g} {t_general / t_fixed:6.2f} {dk:10.1e} "
              f"{t_engine:8.2f} {stages.get('free_ratio', 0.0):7.2f} {stages.get('shortest', 0.0):7.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
