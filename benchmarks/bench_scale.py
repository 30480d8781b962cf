"""Benchmark: ``motorsel rank`` end to end at catalogue sizes from 10^4 to over 10^6 candidates (issue 12, "Scale").

Synthetic catalogues made from the real rows by perturbation, never bundled: the bundled catalogue is seeded
into a fresh database (``motorsel db seed``: its import batches and its ~2,900 real gearheads stay), its motors
and compatibility rows are replaced by ``M`` motors, each a copy of a real motor (the copies spread evenly over
the 1,035 real rows) with every number multiplied by its own factor drawn uniformly from [0.95, 1.05]
(seeded) and the part number ``<part>~<copy>``, and ``P`` pairs, each a real pair ``(motor, gearhead)`` drawn
at random and given to a random copy of its motor (duplicates dropped, drawn again until there are ``P``).
The provenance columns (``sources``, ``checks``, ``extra``) are the real rows' (a realistic row size).

Sizes (motors, pairs): (2,000, 10,000), (20,000, 100,000), (200,000, 1,000,000), plus the bundled catalogue;
``motorsel rank`` ranks ``2 M + P`` candidates (each motor with the ideal gear and direct, every pair).

For each database and example: the whole process ``motorsel rank EXAMPLE --db URL --top 10``, wall time
(median of ``--repeat`` runs after one untimed run that fills the bytecode cache, as ``bench_rank.py``) and the
process's own peak resident memory (``VmHWM``), against the floor ``python -c "import numpy, sqlalchemy"`` timed in
the same run.  With ``--pg URL`` (a PostgreSQL server database the user may create databases from, e.g. the one
``scripts/pg-start.sh`` prints) every size is also built and ranked on PostgreSQL, in databases
``motorsel_scale_*`` dropped at the end.  ``--stages`` prints where the time of the largest rank goes.

Targets (issue 12): 200,000 motors with 1,000,000 pairs rank end to end in under 3 s and 1.5 GB, on SQLite and
PostgreSQL; PostgreSQL's rank of the bundled catalogue within 1.5x of SQLite's.  Prints figures, asserts
nothing.

    python benchmarks/bench_scale.py [--repeat 3] [--pg URL] [--sizes 2000:10000,20000:100000,200000:1000000]
                                     [--examples pick_and_place,ball_screw_axis] [--stages]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))
from bench_rank import _motorsel, _stages  # noqa: E402  (the same stages)

SIZES = ((2_000, 10_000), (20_000, 100_000), (200_000, 1_000_000))
EXAMPLES = ("pick_and_place", "ball_screw_axis")
_CHUNK = 20_000  # rows per INSERT


def _env(tmp: Path) -> dict[str, str]:
    env = dict(os.environ, MOTORSEL_DATA_DIR=str(tmp / "data"), XDG_DATA_HOME=str(tmp / "xdg"))
    env.pop("MOTORSEL_DB", None)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env["PYTHONPYCACHEPREFIX"] = str(tmp / "pycache")
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), *filter(None, [os.environ.get("PYTHONPATH")])])
    return env


# The child's own peak RSS: ``VmHWM`` of /proc/self/status at its exit (per address space: it starts afresh at
# exec).  ``ru_maxrss`` (wait4, getrusage) would not do: Linux carries the pre-exec high-water mark into it, and a
# child forked or vforked from this process (grown by the catalogues it built) starts at this process's size.
_WRAP = """
import sys
try:
    from motorsel.cli import main
    main()
finally:
    with open("/proc/self/status") as fh:
        hwm = [line.split()[1] for line in fh if line.startswith("VmHWM:")]
    sys.stderr.write(f"\\nVmHWM {hwm[0] if hwm else -1}\\n")
"""


def _run(args: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall seconds and peak RSS [MB] of one ``motorsel ARGS`` process (``python -c`` running its entry point,
    as the installed ``motorsel`` script does, and reporting its peak RSS)."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", _WRAP, *args], env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True, cwd=REPO, check=False)  # fmt: skip
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"motorsel {' '.join(args)} failed ({proc.returncode}):\n{proc.stderr}")
    hwm = [line.split()[1] for line in proc.stderr.splitlines() if line.startswith("VmHWM ")]
    return wall, int(hwm[-1]) / 1024.0 if hwm else float("nan")


def _floor(env: dict[str, str], repeat: int) -> float:
    cmd = [sys.executable, "-c", "import numpy, sqlalchemy"]
    subprocess.run(cmd, env=env, check=True)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, env=env, check=True)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _timed(args: list[str], env: dict[str, str], repeat: int) -> tuple[float, float]:
    _run(args, env)  # untimed: fills the bytecode cache (and the OS's file cache)
    runs = [_run(args, env) for _ in range(repeat)]
    return statistics.median(r[0] for r in runs), max(r[1] for r in runs)


def _seed(url: str, env: dict[str, str]) -> None:
    subprocess.run([*_motorsel(), "db", "seed", "--db", url], check=True, capture_output=True, env=env)


def _synthesise(url: str, motors: int, pairs: int, seed: int = 12) -> None:
    """Replace the motors and pairs of the seeded database ``url`` by the synthetic ones (module docstring)."""
    from sqlalchemy import delete, insert, select

    from motorsel.catalog.connection import make_engine
    from motorsel.catalog.models import Compatibility, Motor

    rng = np.random.default_rng(seed)
    engine = make_engine(url)
    mt, ct = Motor.__table__, Compatibility.__table__
    floats = [c.name for c in mt.columns if c.type.python_type is float]
    try:
        with engine.begin() as conn:
            real = [dict(r._mapping) for r in conn.execute(select(mt).order_by(mt.c.id))]
            real_pairs = np.array(conn.execute(select(ct.c.motor_id, ct.c.gearhead_id, ct.c.batch_id)).all())
            conn.execute(delete(ct))
            conn.execute(delete(mt))
            pos = {r["id"]: i for i, r in enumerate(real)}
            src = np.arange(motors) % len(real)  # motor i is a copy of real[src[i]]
            copy_no = np.arange(motors) // len(real)
            factors = rng.uniform(0.95, 1.05, size=(motors, len(floats)))
            rows = []
            for i in range(motors):
                row = dict(real[src[i]])
                row["id"] = i + 1
                row["part_number"] = f"{row['part_number']}~{copy_no[i]}"
                for j, name in enumerate(floats):
                    if row[name] is not None:
                        row[name] = row[name] * float(factors[i, j])
                rows.append(row)
                if len(rows) == _CHUNK:
                    conn.execute(insert(mt), rows)
                    rows = []
            if rows:
                conn.execute(insert(mt), rows)
            # copies of each real motor: ids j + 1 for j with src[j] == that motor's position
            n_copies = np.bincount(src, minlength=len(real))
            src_pos = np.array([pos[m] for m in real_pairs[:, 0]])
            have = np.zeros((0, 2), dtype=np.int64)
            while len(have) < pairs:
                k = rng.integers(0, len(real_pairs), size=2 * (pairs - len(have)))
                p = src_pos[k]
                ok = n_copies[p] > 0
                k, p = k[ok], p[ok]
                copy = (rng.random(k.size) * n_copies[p]).astype(np.int64)
                motor_id = copy * len(real) + p + 1  # the copy's id (src = id - 1 mod len(real))
                new = np.column_stack([motor_id, real_pairs[k, 1]])
                have = np.unique(np.concatenate([have, new]), axis=0)
            keep = np.sort(rng.choice(len(have), size=pairs, replace=False))
            have = have[keep]
            batch = int(real_pairs[0, 2])
            for a in range(0, pairs, _CHUNK):
                chunk = have[a : a + _CHUNK]
                rows = [{"motor_id": int(m), "gearhead_id": int(g), "batch_id": batch, "line": 0} for m, g in chunk]
                conn.execute(insert(ct), rows)
    finally:
        engine.dispose()


def _counts(url: str) -> tuple[int, int]:
    from sqlalchemy import text

    from motorsel.catalog.connection import make_engine

    engine = make_engine(url)
    try:
        with engine.connect() as conn:
            return tuple(int(conn.execute(text(f"SELECT count(*) FROM {t}")).scalar_one())  # type: ignore[return-value]
                         for t in ("motors", "compatibility"))  # fmt: skip
    finally:
        engine.dispose()


def _pg_database(server: str, name: str, drop_only: bool = False) -> str:
    """A fresh database ``name`` on the server of ``server`` (a URL of one of its databases); its URL."""
    from sqlalchemy import create_engine, text
    from sqlalchemy.engine import make_url

    admin = create_engine(server, isolation_level="AUTOCOMMIT")
    try:
        with admin.connect() as conn:
            conn.execute(text(f'DROP DATABASE IF EXISTS "{name}"'))
            if not drop_only:
                conn.execute(text(f'CREATE DATABASE "{name}"'))
    finally:
        admin.dispose()
    return make_url(server).set(database=name).render_as_string(hide_password=False)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--pg", help="a PostgreSQL database URL on a server where databases may be created")
    ap.add_argument("--sizes", default=",".join(f"{m}:{p}" for m, p in SIZES), help="motors:pairs,...")
    ap.add_argument("--examples", default=",".join(EXAMPLES), help="bundled examples (data/examples/NAME.toml)")
    ap.add_argument("--stages", action="store_true", help="where the time of the largest rank goes")
    args = ap.parse_args()
    sizes = [tuple(int(v) for v in s.split(":")) for s in args.sizes.split(",") if s]
    examples = [REPO / "data" / "examples" / f"{e}.toml" for e in args.examples.split(",") if e]
    tmp = Path(tempfile.mkdtemp())
    env = _env(tmp)
    backends = [("sqlite", None), *([("postgresql", args.pg)] if args.pg else [])]
    floor = _floor(env, args.repeat)
    print(f"floor (python -c 'import numpy, sqlalchemy'): {floor:.3f} s; median of {args.repeat}, "
          "peak RSS the largest (the process's own: VmHWM)")  # fmt: skip
    print(f"{'backend':10} {'motors':>7} {'pairs':>9} {'candidates':>10} {'example':16} {'wall s':>7} "
          f"{'x floor':>7} {'peak MB':>8} {'build s':>7}")  # fmt: skip
    made: list[str] = []
    try:
        for backend, server in backends:
            for motors, pairs in [(None, None), *sizes]:
                label = "bundled" if motors is None else f"{motors}_{pairs}"
                if server is None:
                    url = f"sqlite:///{tmp / f'{label}.sqlite'}"
                else:
                    url = _pg_database(server, f"motorsel_scale_{label}")
                    made.append(f"motorsel_scale_{label}")
                t0 = time.perf_counter()
                _seed(url, env)
                if motors is not None:
                    _synthesise(url, motors, pairs)
                build = time.perf_counter() - t0
                n_m, n_p = _counts(url)
                for ex in examples:
                    wall, rss = _timed(["rank", str(ex), "--db", url, "--top", "10"], env, args.repeat)
                    print(f"{backend:10} {n_m:7d} {n_p:9d} {2 * n_m + n_p:10d} {ex.stem:16} {wall:7.2f} "
                          f"{wall / floor:7.1f} {rss:8.0f} {build:7.1f}", flush=True)  # fmt: skip
            if args.stages and examples:  # the last (largest) database of this backend
                print(f"\nstages of {examples[0].stem} on the last {backend} database, in one process:")
                print(_stages(examples[0], env, url), flush=True)
    finally:
        for name in made:
            _pg_database(args.pg, name, drop_only=True)


if __name__ == "__main__":
    main()
