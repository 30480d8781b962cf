"""Benchmark: ``motorsel rank`` end to end on the bundled catalogue, and ``motorsel --help``.

Targets (issue 4): ``motorsel rank`` under 2 s wall on a 2-core machine, database read included;
``motorsel --help`` under 0.3 s.  Prints figures, asserts nothing.

Run: ``python benchmarks/bench_rank.py [--repeat 5] [--move data/examples/pick_and_place.toml]``

The default database is created in a temporary data directory and filled with the bundled catalogues
first (not timed; that is ``bench_catalog.py``'s job).  Then each timed run is a fresh process, as a user
would start it.  A second part times the stages in one process (imports, opening the database, loading
the arrays, the engine, the table) to show where the time goes.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
DEFAULT_MOVE = REPO / "data" / "examples" / "pick_and_place.toml"


def _motorsel() -> list[str]:
    exe = Path(sys.executable).with_name("motorsel")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "motorsel"]


def _time(cmd: list[str], env: dict[str, str], repeat: int) -> list[float]:
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False)
        out.append(time.perf_counter() - t0)
        if proc.returncode != 0:
            raise SystemExit(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr}")
    return out


def _stages(move: Path, env: dict[str, str]) -> str:
    code = f"""
import time, io
t0 = time.perf_counter()
import numpy, sqlalchemy
t1 = time.perf_counter()
from motorsel.catalog.db import open_engine
from motorsel.catalog.load import load_catalog
from motorsel.selection import rank
t2 = time.perf_counter()
eng = open_engine(None, bootstrap=True, progress=False)
t3 = time.perf_counter()
cat = load_catalog(eng)
t4 = time.perf_counter()
from motorsel.move import load_move
req = load_move({str(move)!r})
t5 = time.perf_counter()
res = rank(req, cat)
t6 = time.perf_counter()
import contextlib
import motorsel.cli.rank as cr
with contextlib.redirect_stdout(io.StringIO()):
    cr.render(res)
t7 = time.perf_counter()
n = len(res.engine)
print(f"  import numpy + sqlalchemy     {{t1 - t0:6.3f}} s")
print(f"  import motorsel modules       {{t2 - t1:6.3f}} s")
print(f"  open database (schema check)  {{t3 - t2:6.3f}} s")
print(f"  load catalogue arrays         {{t4 - t3:6.3f}} s  ({{len(cat.motors)}} motors, {{len(cat.pairs)}} pairs)")
print(f"  read move file (pint)         {{t5 - t4:6.3f}} s")
print(f"  filter + engine               {{t6 - t5:6.3f}} s  ({{n}} candidates, {{res.feasible}} feasible)")
print(f"  render table                  {{t7 - t6:6.3f}} s")
print(f"  total                         {{t7 - t0:6.3f}} s")
"""
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=False)
    return proc.stdout + (proc.stderr if proc.returncode else "")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--move", type=Path, default=DEFAULT_MOVE)
    args = ap.parse_args()

    tmp = Path(tempfile.mkdtemp(prefix="motorsel-bench-rank-"))
    env = dict(os.environ, MOTORSEL_DATA_DIR=str(tmp / "data"), XDG_DATA_HOME=str(tmp / "xdg"))
    env.pop("MOTORSEL_DB", None)
    try:
        t0 = time.perf_counter()
        subprocess.run([*_motorsel(), "catalog", "stats"], env=env, capture_output=True, check=True)
        print(f"bootstrap of the default database (not part of the target): {time.perf_counter() - t0:.2f} s")
        print(f"cores: {os.cpu_count()}, python {sys.version.split()[0]}")

        help_t = _time([*_motorsel(), "--help"], env, args.repeat)
        print(f"motorsel --help: median {statistics.median(help_t):.3f} s, min {min(help_t):.3f} s (target < 0.3 s)")

        rank_cmd = [*_motorsel(), "rank", str(args.move)]
        rank_t = _time(rank_cmd, env, args.repeat)
        print(
            f"motorsel rank {args.move.name}: median {statistics.median(rank_t):.3f} s, "
            f"min {min(rank_t):.3f} s, max {max(rank_t):.3f} s (target < 2 s)"
        )
        json_t = _time([*rank_cmd, "--json", "--top", "0"], env, max(1, args.repeat // 2))
        print(f"motorsel rank --json --top 0: median {statistics.median(json_t):.3f} s")
        print("stages in one process:")
        print(_stages(args.move, env), end="")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
