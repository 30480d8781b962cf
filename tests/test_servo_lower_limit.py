"""A servo drive's move runs at its full current limit (docs/drives.md): a larger limit can reject a candidate a
smaller one passes (heat and gearhead torque grow with the current; found by a review session: ``ball_screw_axis``
546 feasible at 10 A, 366 at 15 A).  Not searched yet; ``rank`` says so in its footer, counting the candidates
rejected only for what the current drives.  This checks the count and that the hint is true: some of them pass
with the lower limit."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
from engine_helpers import candidate_keys, sub_catalog
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401

from motorsel import selection
from motorsel.cli.rank import footer_text, lower_limit_might_pass
from motorsel.core import engine as eng

REPO = Path(__file__).resolve().parents[1]


def test_the_footer_counts_what_a_lower_current_limit_can_relieve(bundled_catalog) -> None:  # noqa: F811
    cat = bundled_catalog
    motors = np.arange(0, len(cat.motors), 3)
    cat = sub_catalog(cat, motors, np.flatnonzero(np.isin(cat.pairs.motor_index, motors)))
    request = selection.as_request(REPO / "data" / "examples" / "ball_screw_axis.toml")
    spec = dataclasses.replace(request.spec, drive_mode="servo", current_max=15.0)
    high = selection.rank(dataclasses.replace(request, spec=spec), cat)
    low = selection.rank(dataclasses.replace(request, spec=dataclasses.replace(spec, current_max=10.0)), cat)
    n = lower_limit_might_pass(high)
    assert n > 0 and f"{n} candidates rejected only for heat or gearhead torque" in footer_text(high)
    r = high.engine
    relieved = eng.THERMAL | eng.WINDING | eng.GEARHEAD_TORQUE | eng.GEARHEAD_CONTINUOUS
    counted = np.flatnonzero((r.reasons != 0) & ((r.reasons & ~np.uint32(relieved | (1 << 30))) == 0))
    keys_low = {k: i for i, k in enumerate(candidate_keys(low.engine, cat))}
    keys_high = candidate_keys(r, cat)
    passing = [i for i in counted if low.engine.feasible[keys_low[keys_high[i]]]]
    assert len(passing) > 0.05 * counted.size  # the hint is true for a good share of them
    # a voltage drive has no such line
    volt = selection.rank(request, cat)
    assert lower_limit_might_pass(volt) == 0 and "Servo drive:" not in footer_text(volt)
