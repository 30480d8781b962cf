"""``evaluate(..., shortest=False)``: the verdicts and the order without the shortest moves (explain's place in the
ranking; the shortest move at its own cycle's winding is most of the paper engine's time with a dwell).  Every
array but ``min_move_time`` must be the full evaluation's, bit for bit, on every engine path: the paper's with and
without a dwell, a real axis with its warm winding, a duty cycle, the servo drive, a fixed winding temperature."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from engine_helpers import sub_catalog
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401

from motorsel.core.engine import evaluate

REPO = Path(__file__).resolve().parents[1]


def _spec(name: str, **changes: object):
    from motorsel import selection

    spec = selection.evaluated_spec(selection.as_request(REPO / "data" / "examples" / f"{name}.toml"))
    return dataclasses.replace(spec, **changes) if changes else spec


def _arrays(res) -> dict[str, np.ndarray]:  # type: ignore[no-untyped-def]
    out = {k: getattr(res, k) for k in res.__dataclass_fields__ if isinstance(getattr(res, k), np.ndarray)}
    if res.ratings is not None:
        out.update({f"ratings.{k}": np.asarray(getattr(res.ratings, k)) for k in res.ratings.__dataclass_fields__})
    return out


@pytest.mark.parametrize(("name", "changes"), [
    ("pick_and_place", {}),  # the paper's engine, a dwell, the inductance
    ("disk_drive_seek", {}),  # a single move
    ("pick_and_place", {"winding_temperature": 373.15}),
    ("vertical_lift", {}),  # a real axis, both directions, holding in the dwell
    ("cycle_pick_and_place", {}),
    ("ball_screw_axis", {"drive_mode": "servo", "current_max": 10.0}),
])  # fmt: skip
def test_without_the_shortest_move_every_other_array_is_the_same(name: str, changes: dict,
                                                                 bundled_catalog) -> None:  # noqa: F811
    cat = bundled_catalog
    motors = np.arange(0, len(cat.motors), 4)  # a quarter of the motors and their pairs: every kind of candidate
    cat = sub_catalog(cat, motors, np.flatnonzero(np.isin(cat.pairs.motor_index, motors)))
    spec = _spec(name, **changes)
    full, light = _arrays(evaluate(spec, cat)), _arrays(evaluate(spec, cat, shortest=False))
    assert set(full) == set(light)
    assert np.any(full["min_move_time"] > 0.0) and np.all(light["min_move_time"] == 0.0)
    assert np.count_nonzero(full["feasible"]) > 10
    differ = [k for k in full if k != "min_move_time" and not np.array_equal(full[k], light[k], equal_nan=True)]
    assert differ == []


def test_the_time_objective_needs_the_shortest_move(bundled_catalog) -> None:  # noqa: F811
    with pytest.raises(ValueError, match="time objective"):
        evaluate(_spec("pick_and_place", objective="time"), bundled_catalog, shortest=False)
