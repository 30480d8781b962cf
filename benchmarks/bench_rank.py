"""Benchmark: whole ``motorsel`` processes against the cost of starting Python, measured in the same run.

Targets (issue 12), each a ratio to a floor timed here, interleaved with the commands (the machine's load
changes from minute to minute; a floor measured in another run says little):

- ``motorsel rank`` on every bundled example: at most 1.6x ``python -c "import numpy, sqlalchemy"``;
- ``motorsel --help`` and every command's ``--help``: at most 1.2x ``python -c "import typer"``;
- ``motorsel explain ... --out DIR`` (all pictures): under 1.5 s; ``motorsel paper fig3``: under 1 s.

Prints figures (median of ``--repeat`` runs, wall and CPU of the child), asserts nothing.

Run: ``python benchmarks/bench_rank.py [--repeat 5] [--db URL] [--only rank|help|explain|paper]``

Without ``--db`` a default database is created in a temporary data directory and filled with the bundled
catalogues first (not timed; that is ``bench_catalog.py``'s job).  Every timed run is a fresh process, as a
user would start it, with compiled bytecode as an installed package has it: ``PYTHONDONTWRITEBYTECODE`` is
dropped and the bytecode goes to a temporary ``PYTHONPYCACHEPREFIX`` (one untimed run of each command first
fills it), so no run pays for compiling sources.  A last part times the stages of ``rank`` in one process
(imports, opening the database, loading the arrays, the engine, the table) to show where the time goes.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((REPO / "data" / "examples").glob("*.toml"))
EXPLAIN = ["explain", "maxon", "283833", str(REPO / "data" / "examples" / "pick_and_place.toml")]  # README's


def _motorsel() -> list[str]:
    exe = Path(sys.executable).with_name("motorsel")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "motorsel"]


def _run(cmd: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall and CPU (user + system of the child) seconds of one run of ``cmd``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False, cwd=REPO)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _median(runs: list[tuple[float, float]]) -> tuple[float, float]:
    return statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs)


def _compare(
    label: str, floor: list[str], cmds: dict[str, list[str]], env: dict[str, str], repeat: int, limit: float
) -> None:
    """Time the floor and each command in turns (floor, a, b, ..., floor, a, b, ...); print medians and ratios."""
    for cmd in [floor, *cmds.values()]:
        _run(cmd, env)  # untimed: fills the bytecode cache
    runs: dict[str, list[tuple[float, float]]] = {name: [] for name in ["floor", *cmds]}
    for _ in range(repeat):
        runs["floor"].append(_run(floor, env))
        for name, cmd in cmds.items():
            runs[name].append(_run(cmd, env))
    f_wall, f_cpu = _median(runs["floor"])
    print(f"\n{label} (median of {repeat}; target: at most {limit:g}x the floor)")
    print(f"  {'floor: ' + ' '.join(floor[1:]):58s} wall {f_wall:6.3f} s  cpu {f_cpu:6.3f} s")
    for name in cmds:
        wall, cpu = _median(runs[name])
        flag = "" if wall <= limit * f_wall else "  above"
        print(f"  {name:58s} wall {wall:6.3f} s  cpu {cpu:6.3f} s  {wall / f_wall:5.2f}x{flag}")


def _absolute(cmds: dict[str, tuple[list[str], float]], env: dict[str, str], repeat: int) -> None:
    for name, (cmd, limit) in cmds.items():
        _run(cmd, env)
        wall, cpu = _median([_run(cmd, env) for _ in range(repeat)])
        flag = "" if wall < limit else "  above"
        print(f"  {name:58s} wall {wall:6.3f} s  cpu {cpu:6.3f} s  (target < {limit:g} s){flag}")


def _help_commands() -> list[list[str]]:
    """``[]`` (the top level) and every command and group of the app, as argument lists (the root loads its
    commands when asked: the click tree is walked through ``list_commands`` / ``get_command``)."""
    sys.path.insert(0, str(REPO))
    import typer

    from motorsel.cli import app

    def walk(cmd: object, prefix: list[str]) -> list[list[str]]:
        out = [prefix]
        if hasattr(cmd, "list_commands"):
            for name in cmd.list_commands(None):  # type: ignore[attr-defined]
                out += walk(cmd.get_command(None, name), [*prefix, name])  # type: ignore[attr-defined]
        return out

    return walk(typer.main.get_command(app), [])


def _stages(move: Path, env: dict[str, str], db: str | None) -> str:
    code = f"""
import time, io
t0 = time.perf_counter()
import numpy, sqlalchemy
t1 = time.perf_counter()
from motorsel.catalog.db import open_engine
from motorsel.catalog.load import load_catalog
from motorsel.catalog.stamp import read_stamp
from motorsel.selection import rank
t2 = time.perf_counter()
eng = open_engine({db!r}, bootstrap=True, progress=False, create=False)
t3 = time.perf_counter()
cat = load_catalog(eng)
read_stamp(eng)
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
print(f"  load catalogue arrays, stamp  {{t4 - t3:6.3f}} s  ({{len(cat.motors)}} motors, {{len(cat.pairs)}} pairs)")
print(f"  read move file                {{t5 - t4:6.3f}} s")
print(f"  filter + engine               {{t6 - t5:6.3f}} s  ({{n}} candidates, {{res.feasible}} feasible)")
print(f"  render table                  {{t7 - t6:6.3f}} s")
print(f"  total                         {{t7 - t0:6.3f}} s")
"""
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=False)
    return proc.stdout + (proc.stderr if proc.returncode else "")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--db", help="an existing catalogue database (default: bootstrap one in a temporary directory)")
    ap.add_argument("--only", choices=("rank", "help", "explain", "paper"), action="append")
    args = ap.parse_args()
    parts = set(args.only or ("rank", "help", "explain", "paper"))

    tmp = Path(tempfile.mkdtemp(prefix="motorsel-bench-rank-"))
    env = dict(os.environ, MOTORSEL_DATA_DIR=str(tmp / "data"), XDG_DATA_HOME=str(tmp / "xdg"))
    env.pop("MOTORSEL_DB", None)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env["PYTHONPYCACHEPREFIX"] = str(tmp / "pycache")
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), *filter(None, [os.environ.get("PYTHONPATH")])])
    exe = _motorsel()
    try:
        db = ["--db", args.db] if args.db else []
        if not args.db:
            t0 = time.perf_counter()
            subprocess.run([*exe, "catalog", "stats"], env=env, capture_output=True, check=True)
            print(f"bootstrap of the default database (not part of the target): {time.perf_counter() - t0:.2f} s")
        print(f"cores: {os.cpu_count()}, load average {os.getloadavg()[0]:.2f}, python {sys.version.split()[0]}")
        print(f"motorsel: {' '.join(exe)} (PYTHONPATH {env['PYTHONPATH']})")

        if "rank" in parts:
            floor = [sys.executable, "-c", "import numpy, sqlalchemy"]
            cmds = {f"rank {p.name}": [*exe, "rank", str(p), *db] for p in EXAMPLES}
            _compare("motorsel rank, every bundled example", floor, cmds, env, args.repeat, 1.6)
        if "help" in parts:
            floor = [sys.executable, "-c", "import typer"]
            cmds = {" ".join(["motorsel", *c, "--help"]): [*exe, *c, "--help"] for c in _help_commands()}
            _compare("--help", floor, cmds, env, args.repeat, 1.2)
        absolute: dict[str, tuple[list[str], float]] = {}
        if "explain" in parts:
            out = tmp / "explain"
            absolute["explain maxon 283833 pick_and_place --out DIR"] = ([*exe, *EXPLAIN, *db, "--out", str(out)], 1.5)
        if "paper" in parts:
            absolute["paper fig3 --out fig3.png"] = ([*exe, "paper", "fig3", "--out", str(tmp / "fig3.png")], 1.0)
        if absolute:
            print(f"\npictures (median of {args.repeat})")
            _absolute(absolute, env, args.repeat)
        if "rank" in parts:
            print("\nstages of rank pick_and_place in one process:")
            print(_stages(EXAMPLES[[p.stem for p in EXAMPLES].index("pick_and_place")], env, args.db), end="")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
