"""The servo drive in the engine: the free gear's ratio against a scan of pinned ratios, and the margin of a
candidate out of the drive's reach.

With a servo drive the current limit cannot make the move at every ratio: on the robot arm (gravity on the
arm, 10 A) a low ratio cannot even hold the arm, and the solver then reports ``CLAMP`` with a voltage scale of
0 (or, out of reach at any voltage, the one that runs all of the move at the limit).  The free gear's search
took those values as the least voltage and put 952 of the 1,035 motors' ideal gears at ``ratio_min``, 1:1,
rejected for the current limit, and the table showed "(1.00)" as the ratio every motor needs (the voltage
drive's 43-61:1).  Here, for two motors of the example, the engine's free gear is compared with the ideal gear
pinned at each of 81 ratios (``ratio_min = ratio_max``) on their own: no pinned ratio the drive can make needs
less voltage, the engine's is within one scan step of the best one, and it is not rejected for the current
limit.  The winding is held at 90 degC, so that every evaluation sees the same resistance.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from engine_helpers import motor_alone, sub_catalog
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401

from motorsel.core import thermal
from motorsel.core.engine import evaluate
from motorsel.core.engine_axis import solved_moves
from motorsel.core.moves.bangbang import CLAMP
from motorsel.core.spec import CURRENT_LIMITED, GEARHEAD_CONTINUOUS, GEARHEAD_TORQUE, SPEED, THERMAL, VOLTAGE, WINDING
from motorsel.move import parse_move_text
from motorsel.rank_screen import rejected_order
from motorsel.selection import evaluated_spec

EXAMPLE = Path(__file__).resolve().parents[1] / "data" / "examples" / "robot_arm.toml"


@pytest.mark.parametrize("part", ["236670", "272770"])
def test_the_servo_drives_free_gear_is_the_least_voltage_it_can_make(part: str, bundled_catalog) -> None:  # noqa: F811
    move = evaluated_spec(parse_move_text(EXAMPLE.read_text(encoding="utf-8"), source=str(EXAMPLE)))
    move = dataclasses.replace(move, drive_mode="servo", kinds=("gear",), winding_temperature=363.15)
    cat = motor_alone(bundled_catalog, "maxon", part)
    res = evaluate(move, cat)
    assert res.coupling.size == 1
    g, u = float(res.gear_ratio[0]), float(res.voltage[0])
    assert not res.reasons[0] & CURRENT_LIMITED
    scan = np.geomspace(move.ratio_min, move.ratio_max, 81)
    volts = np.full(scan.size, np.inf)
    for i, gi in enumerate(scan):
        r = evaluate(dataclasses.replace(move, ratio_min=float(gi), ratio_max=float(gi)), cat)
        if not r.reasons[0] & CURRENT_LIMITED:
            volts[i] = r.voltage[0]
    assert np.isfinite(volts).sum() >= 10  # the drive makes the move over a range of ratios, not at the low ones
    assert not np.isfinite(volts[0])  # (1:1 cannot hold the arm at 10 A)
    best = int(np.argmin(volts))
    assert u <= volts[best] * (1.0 + 1e-9)
    step = np.log(scan[1] / scan[0])
    assert abs(np.log(g / scan[best])) <= step


def _every_25th_motor(catalog, winding_temperature: float | None):
    """The robot arm with the servo drive, over every 25th motor of ``catalog`` and its gearheads."""
    move = evaluated_spec(parse_move_text(EXAMPLE.read_text(encoding="utf-8"), source=str(EXAMPLE)))
    move = dataclasses.replace(move, drive_mode="servo", winding_temperature=winding_temperature)
    motors = np.arange(0, len(catalog.motors), 25)
    pairs = np.flatnonzero(np.isin(catalog.pairs.motor_index, motors))
    return move, sub_catalog(catalog, motors, pairs)


def test_a_candidate_out_of_reach_is_over_by_its_floor(bundled_catalog) -> None:  # noqa: F811
    """A candidate the current limit cannot move in ``T_s`` at any voltage has no value for the other limits; its
    margin is its floor's, ``1 - T_floor / T_s < 0`` (``-inf`` where the limit cannot even hold the load), not
    the ``inf`` the other limits left (which listed it first among the rejected, "closest to feasible")."""
    move, cat = _every_25th_motor(bundled_catalog, winding_temperature=363.15)
    res = evaluate(move, cat)
    out = np.flatnonzero((res.reasons & CURRENT_LIMITED) != 0)
    assert out.size >= 20
    assert np.all(res.margin[out] < 0.0)
    factor = np.full(len(res), thermal.resistance_at(1.0, 363.15))  # (the winding held there)
    ok, moves = solved_moves(move, cat, res.gear_ratio, res.rho, factor)
    floor = np.maximum.reduce([m.result.clamp_floor for m in moves.values()])
    # a direction the limit cannot even start or hold (CLAMP, no floor: the robot arm's lift at a low ratio)
    stuck = np.logical_or.reduce([(m.result.reasons & CLAMP != 0) & (m.result.clamp_floor <= 0.0)
                                  for m in moves.values()])  # fmt: skip
    pos = np.searchsorted(ok, out)
    reach = ~stuck[pos]
    assert reach.sum() >= 10 and (~reach).sum() >= 10
    np.testing.assert_allclose(res.margin[out[reach]], 1.0 - floor[pos[reach]] / move.move_time, rtol=1e-12)
    assert np.all(np.isneginf(res.margin[out[~reach]]))
    order = rejected_order(res, res.coupling != 0)
    first_out = np.flatnonzero(np.isin(order, out))[0]
    assert np.all(res.margin[order[:first_out]] >= res.margin[order[first_out]])
    assert first_out > 0  # candidates over an ordinary limit come first


def test_a_candidate_out_of_reach_reports_its_own_move(bundled_catalog) -> None:  # noqa: F811
    """Out of reach, the engine solves the move at the current limit throughout, which takes the floor (longer than
    ``T_s``): its cycle is that move and the file's rest, so the RMS current stays within the peak (the current
    limit) and the time at the limit within the move (over ``T_s`` + rest they read up to 10.5 A RMS at a 10 A limit
    and 219 ms at the limit in a 200 ms cycle); and the other limits' values, the slower move's, are no reasons
    (its voltage is the one that runs that move at the limit: "supply voltage 1338 V > 48 V")."""
    move, cat = _every_25th_motor(bundled_catalog, winding_temperature=None)  # the cycle's own heat, rest 0.3 s
    res = evaluate(move, cat)
    out = np.flatnonzero((res.reasons & CURRENT_LIMITED) != 0)
    assert out.size >= 20
    clt, rms, peak = res.axis.current_limited_time[out], res.ratings.rms_current[out], res.peak_current[out]
    floor = move.move_time * (1.0 - res.margin[out])  # (the margin is 1 - T_floor / T_s: the test above)
    reach = np.isfinite(floor)
    assert reach.sum() >= 10
    assert np.all(rms[reach] <= peak[reach] * (1.0 + 1e-12))  # (no floor: no move, the RMS is the dwell's hold)
    assert np.all(clt[reach] <= floor[reach] * (1.0 + 1e-9))
    assert np.any(clt[reach] > move.move_time)  # (moves longer than T_s: the case that read wrong)
    others = VOLTAGE | SPEED | GEARHEAD_TORQUE | GEARHEAD_CONTINUOUS | THERMAL | WINDING
    assert not np.any(res.reasons[out] & others)
