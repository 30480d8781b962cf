"""Cost of solving every move at the warm winding (``engine._warm``) against the cold winding.

Baseline: the same evaluation at the datasheet's 25 degC winding (``[duty] winding_temperature = "25 degC"``,
one engine pass).  Warm: the default with a dwell, the cycle's own winding temperature (a light pass of every
candidate, light passes of those still moving, one full pass).  Each bundled example with a dwell, the voltage
and the servo drive (bundled catalogue in a temporary database, not timed); also the count of re-solved
candidates in each pass.

CPU time (``time.process_time``), best of ``--repeat``; run it with ``taskset -c 0``.  Prints figures, asserts
nothing, is never run by the tests.

    python benchmarks/bench_warm.py [--repeat 3] [--examples pick_and_place ...]

Measured on the 2-core development machine (shared, +-30 %), 2026-12-20, ``taskset -c 0``, best of 2, s per
evaluate (CPU); "passes": the candidates each engine pass solves (all = every candidate):

====================  =======  ======  ======  =====  ==================================
example               drive    cold    warm    ratio  passes
====================  =======  ======  ======  =====  ==================================
pick_and_place        voltage  0.16    0.25    1.6x   all (light), 9203, 9119, 6478, all
pick_and_place        servo    4.56    8.65    1.9x   all (light), 10780, 9997, 3022, all
ball_screw_axis       voltage  0.51    1.32    2.6x   all (light), 1246, 1244, 1169, all
ball_screw_axis       servo    3.54    7.26    2.0x   all (light), 4523, 4221, 74, all
robot_arm             voltage  1.96    4.10    2.1x   all (light), 17603, 17574, 14228, all
robot_arm             servo    9.64    14.85   1.5x   all (light), 21179, 21007, 6309, all
====================  =======  ======  ======  =====  ==================================

The light first pass of every candidate (no shortest move) and the final full pass cost most; the candidates
that start at their hottest and stay there (most that fail on heat) are solved twice.  Next step: keep the
first pass's results where the factor never moved and re-solve only the rest in the final pass.
"""

from __future__ import annotations

import argparse
import dataclasses
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = ("pick_and_place", "direct_drive_table", "ball_screw_axis", "belt_axis", "rack_gantry", "robot_arm",
            "vertical_lift")  # fmt: skip


def main() -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from bench_axes_engine import _best  # CPU time, best of ``repeat``

    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--examples", nargs="*", default=list(EXAMPLES))
    args = ap.parse_args()

    from motorsel import move as mv
    from motorsel.core import engine as eng
    from motorsel.selection import load_catalog

    passes: list[int] = []
    solve = eng._solve

    def counted(move, catalog, factor, subset=None, light=False):  # the candidates each pass re-solves
        passes.append(-1 if subset is None else len(subset))
        return solve(move, catalog, factor, subset, light)

    with tempfile.TemporaryDirectory() as tmp:
        url = f"sqlite:///{tmp}/b.sqlite"
        subprocess.run([sys.executable, "-m", "motorsel", "db", "seed", "--db", url], check=True, capture_output=True)
        cat = load_catalog(url)
        print("s per evaluate (CPU), cold = the 25 degC winding (baseline), warm = the cycle's own:")
        for name in args.examples:
            spec = mv.load_move(REPO / "data" / "examples" / f"{name}.toml").spec
            if spec.dwell is None:
                continue
            for drive in ("voltage", "servo"):
                if drive == "servo" and spec.current_max is None:
                    continue
                warm = dataclasses.replace(spec, drive_mode=drive)
                cold = dataclasses.replace(warm, winding_temperature=298.15)
                tc = _best(lambda s=cold: eng.evaluate(s, cat), args.repeat)
                tw = _best(lambda s=warm: eng.evaluate(s, cat), args.repeat)
                passes.clear()
                eng._solve = counted
                try:
                    eng.evaluate(warm, cat)
                finally:
                    eng._solve = solve
                shown = ", ".join("all" if k < 0 else str(k) for k in passes)
                print(f"  {name:20s} {drive:7s} cold {tc:7.2f}  warm {tw:7.2f}  ({tw / tc:.1f}x)  passes: {shown}")


if __name__ == "__main__":
    main()
