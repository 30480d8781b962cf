"""Benchmark: duty cycles (issue 13) over the bundled catalogue.

For each bundled cycle example (``data/examples/cycle_*.toml``) and two cycles of a belt axis, three moves
and three rests (six ``[[cycle]]`` entries: six segments as the issue counts them) and six moves and six rests:

- the cycle engine's throughput: :func:`motorsel.core.axis_checks.checks` (every move solved and every limit
  checked) on every valid candidate at the ratio the engine chose, in candidate-moves per second (candidates
  times the cycle's distinct moves, the solves it makes), CPU time, best of ``--repeat``; the baseline is the same
  call on the cycle's first move alone (a one-move cycle), so the ratio says what the other moves cost;
- the whole engine (:func:`motorsel.core.engine.evaluate`: free gear, warm winding, shortest cycle), CPU;
- the whole process, ``motorsel rank FILE`` (wall, median of ``--repeat`` fresh processes, with compiled
  bytecode as an installed package has it: one untimed run first fills a temporary ``PYTHONPYCACHEPREFIX``),
  against the floor ``python -c "import numpy, sqlalchemy"`` timed in the same run (the issue's target: a
  6-segment cycle in under 2 s end to end).

Targets (issue 13): at least 2e5 candidate-cycles/s per segment on one core (``taskset -c 0``); a 6-segment
cycle ranked in under 2 s.  Prints figures, asserts nothing.

    python benchmarks/bench_cycle.py [--repeat 3] [--db URL]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((REPO / "data" / "examples").glob("cycle_*.toml"))
AXIS = """
[mechanism]
kind = "belt"
pulley_diameter = "40 mm"
pulley_mass = "80 g"
[load]
mass = "2 kg"
friction = 0.05
[coupling]
kinds = ["gearhead", "direct"]
ratio = [1, 30]
[drive]
voltage_max = "48 V"
current_max = "10 A"
[duty]
ambient = "40 degC"
"""
MOVES = ((300, 0.4, 2.5), (-150, 0.3, 2.5), (-150, 0.3, 2.0), (200, 0.35, 2.0), (-100, 0.25, 2.0), (-100, 0.25, 2.5))


def _cycle(moves: tuple[tuple[float, float, float], ...]) -> str:
    """The belt axis with each move followed by a rest of 0.2 s."""
    return AXIS + "".join(
        f'[[cycle]]\nmove = {{ distance = "{d} mm", time = "{t} s", mass = "{m} kg" }}\n[[cycle]]\ndwell = "0.2 s"\n'
        for d, t, m in moves
    )


SIX = _cycle(MOVES)  # six moves, twelve [[cycle]] entries
THREE = _cycle(MOVES[:2] + MOVES[3:4])  # three moves and three rests: six [[cycle]] entries


def _cpu(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.process_time()
        fn()
        best = min(best, time.process_time() - t)
    return best


def _wall(cmd: list[str], repeat: int, env: dict[str, str]) -> float:
    subprocess.run(cmd, check=True, capture_output=True, env=env)  # untimed: fills the bytecode cache
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, env=env)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def _env(tmp: Path) -> dict[str, str]:
    """The environment of an installed package: compiled bytecode (to a temporary cache), as bench_rank.py."""
    env = dict(os.environ)
    env.pop("MOTORSEL_DB", None)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env["PYTHONPYCACHEPREFIX"] = str(tmp / "pycache")
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), *filter(None, [os.environ.get("PYTHONPATH")])])
    return env


def _motorsel() -> list[str]:
    exe = Path(sys.executable).with_name("motorsel")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "motorsel"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--db", help="a catalogue database URL (default: a temporary one, seeded)")
    args = ap.parse_args()
    url = args.db
    if url is None:  # a fresh database of the bundled catalogues (not timed)
        url = f"sqlite:///{tempfile.mkdtemp()}/bench.sqlite"
        subprocess.run([sys.executable, "-m", "motorsel", "db", "seed", "--db", url], check=True, capture_output=True)

    from motorsel import selection
    from motorsel.core import axis_checks as ac
    from motorsel.core import engine as eng
    from motorsel.core.candidates import build
    from motorsel.move import parse_move_text

    catalog = selection.load_catalog(url)
    tmp = Path(tempfile.mkdtemp())
    made = []
    for name, text in (("three_moves_six_entries", THREE), ("six_moves", SIX)):
        made.append(tmp / f"{name}.toml")
        made[-1].write_text(text, encoding="utf-8")
    env = _env(tmp)
    floor = _wall([sys.executable, "-c", "import numpy, sqlalchemy"], args.repeat, env)
    print(f"bundled catalogue: {len(catalog.motors)} motors, {len(catalog.pairs)} pairs; "
          f"floor (python -c 'import numpy, sqlalchemy'): {floor:.3f} s")  # fmt: skip
    print(f"{'cycle':24} {'moves':>5} {'solved':>6} {'cand':>6} {'cand-moves/s':>12} {'1-move/s':>9} "
          f"{'engine s':>8} {'rank s':>7} {'x floor':>7}")  # fmt: skip
    for path in [*EXAMPLES, *made]:
        request = parse_move_text(path.read_text(encoding="utf-8"), source=str(path))
        move = selection.evaluated_spec(request)
        t0 = time.process_time()
        res = eng.evaluate(move, catalog)
        t_engine = time.process_time() - t0
        factor = eng.resistance_factor(res, catalog)
        built = build(move, catalog, factor)
        ok = np.flatnonzero(built.valid)
        ratio = res.gear_ratio[ok]
        s = ac.Setup(move, built)
        distinct = len({leg.key for leg in s.legs.values()})
        t_all = _cpu(lambda s=s, ok=ok, g=ratio, t=move.move_time: ac.checks(s, s.take(ok), g, t), args.repeat)
        one = dataclasses.replace(move, cycle=move.cycle[:1])
        s1 = ac.Setup(one, built)
        t_one = _cpu(lambda s=s1, ok=ok, g=ratio, t=one.move_time: ac.checks(s, s.take(ok), g, t), args.repeat)
        wall = _wall([*_motorsel(), "rank", str(path), "--db", url], args.repeat, env)
        print(f"{path.stem:24} {len(move.cycle):5d} {distinct:6d} {ok.size:6d} {ok.size * distinct / t_all:12.3g} "
              f"{ok.size / t_one:9.3g} {t_engine:8.2f} {wall:7.2f} {wall / floor:7.1f}")  # fmt: skip


if __name__ == "__main__":
    main()
