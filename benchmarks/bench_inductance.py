"""Cost of solving the paper engine's moves with the winding inductance (``core/inductance.py``).

Baseline: the same ``engine.evaluate`` with the inductance neglected (``candidates.INDUCTANCE_SOLVE_SHARE`` set
to infinity for the run: no candidate is solved with ``L``).  With ``L``: the default (every candidate whose
``L / R`` exceeds 0.1 % of the move time or of the motor's ``T_m``).  The voltage-drive examples without a
mechanism; also the count of candidates solved with ``L`` and of free gears whose ratio is chosen again.

CPU time (``time.process_time``), best of ``--repeat``; run it with ``taskset -c 0``.  Prints figures, asserts
nothing, is never run by the tests.

    python benchmarks/bench_inductance.py [--repeat 3]

Measured on the 2-core development machine (shared with other jobs, +-30 %), 2026-12-21, best of 3, s per
evaluate (CPU), the code before and after the underdamped continuation's 4x steps and the warm winding's merged
passes (one shortest move per candidate instead of a last full pass), run twice each, interleaved (the code before
had itself been 1.82 s for pick_and_place before the shortest move with ``L`` became Newton and secant steps):

==================================  ===========  ======  =======  =========================================
example                             before       with L  L = 0    solved with L / free ratios chosen again
==================================  ===========  ======  =======  =========================================
pick_and_place (gearhead, direct)   1.51-1.57    1.11    0.30     83110 / 0 (the example ranks buyable parts)
disk_drive_seek                     0.47         0.25    0.008    2014 / 1007
direct_drive_table                  0.56         0.24    0.010    980 / 0 (direct drive only)
series_resistance_slow_move         0.25-0.26    0.16    0.027    980 / 0
==================================  ===========  ======  =======  =========================================

The inductive solver runs at about 3.6e4 moves/s (against 1.8e4/s before this change: the root iterations now
work on the unconverged candidates only, ``es`` evaluates one damping branch where all share it, and each
underdamped candidate continues in ``L`` over its own number of steps).  The paper's move is closed form, so
the ratio is large where few candidates are evaluated; pick-and-place's 1.1 s is the case that matters.
Next steps: fewer passes of the warm iteration on the ``L`` candidates, and a warm start of the switch instants
from the previous pass.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = ("pick_and_place", "disk_drive_seek", "direct_drive_table", "series_resistance_slow_move")


def main() -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from bench_axes_engine import _best  # CPU time, best of ``repeat``

    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    from motorsel import move as mv
    from motorsel.core import candidates, engine, inductance
    from motorsel.core.candidates import build
    from motorsel.selection import load_catalog

    with tempfile.TemporaryDirectory() as tmp:
        url = f"sqlite:///{tmp}/b.sqlite"
        subprocess.run([sys.executable, "-m", "motorsel", "db", "seed", "--db", url], check=True, capture_output=True)
        cat = load_catalog(url)
        share = candidates.INDUCTANCE_SOLVE_SHARE
        print("s per evaluate (CPU); baseline: the inductance neglected")
        for name in EXAMPLES:
            spec = mv.load_move(REPO / "data" / "examples" / f"{name}.toml").spec
            c = build(spec, cat).params
            n_l, n_g = inductance.selected(c).size, inductance.ratio_selected(c, spec, spec.objective).size
            t_l = _best(lambda s=spec: engine.evaluate(s, cat), args.repeat)
            candidates.INDUCTANCE_SOLVE_SHARE = float("inf")
            try:
                t_0 = _best(lambda s=spec: engine.evaluate(s, cat), args.repeat)
            finally:
                candidates.INDUCTANCE_SOLVE_SHARE = share
            print(f"  {name:30s} with L {t_l:6.2f}  L = 0 {t_0:6.3f}  ({t_l / t_0:5.1f}x)  solved with L {n_l}, "
                  f"ratio again {n_g}")


if __name__ == "__main__":
    main()
