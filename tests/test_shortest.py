"""The shortest move within every limit (``min_move_time``) and the time objective's free-gear ratio.

The ODE tests (``test_engine_ode.py``) show that at ``min_move_time`` the ODE lands in that time with one
limit met exactly; here: the premise of the bisection (feasibility is monotone in the move time) on the
bundled catalogue, the time objective's ratio against a brute-force ratio scan, the longest distance against
the shortest time (inverse functions), and the bundled examples' time ranking within the drive's limits.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from engine_helpers import MAXON_ROWS, make_catalog, on_sub_catalog
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401

from motorsel.core.engine import BAD_DATA, FLAGGED, MoveSpec, evaluate
from motorsel.core.limits import MOVE_LIMIT_BITS

PICK = MoveSpec(load_inertia=1.2e-4, distance=math.pi / 2, move_time=0.06, voltage_max=48.0, current_max=10.0,
                dwell=0.14, ambient=313.15)  # fmt: skip


def test_feasibility_is_monotone_in_the_move_time(bundled_catalog) -> None:  # noqa: F811
    """Every limit's value falls as the move gets slower: on a grid of move times from 0.3x to 30x of each
    candidate's min_move_time, a candidate is feasible exactly from min_move_time on.  At a fixed winding
    temperature: ``min_move_time`` is at the winding the move in ``T_s`` warms (each time of the grid would
    warm it differently)."""
    fixed = dataclasses.replace(PICK, winding_temperature=363.15)
    res = evaluate(fixed, bundled_catalog)
    ok = (res.reasons & (BAD_DATA | FLAGGED)) == 0
    rng = np.random.default_rng(3)
    sample = rng.choice(np.flatnonzero(ok & (res.coupling != 0)), 400, replace=False)
    t_min = res.min_move_time[sample]
    times = np.geomspace(t_min.min() * 0.3, t_min.max() * 30.0, 40)
    # the grid on the sample's motors and gearhead pairs alone (their numbers are the whole catalogue's)
    cat, sub = on_sub_catalog(fixed, res, bundled_catalog, sample)
    np.testing.assert_allclose(evaluate(fixed, cat).min_move_time[sub], t_min, rtol=1e-13)
    for t in times:
        r = evaluate(dataclasses.replace(fixed, move_time=float(t)), cat)
        feasible = (r.reasons[sub] & MOVE_LIMIT_BITS) == 0
        expected = t >= t_min * (1.0 - 1e-9)
        mismatch = feasible != expected
        # a candidate within 1e-9 of its boundary may fall either way
        near = np.abs(t / t_min - 1.0) < 1e-8
        assert not np.any(mismatch & ~near), sample[mismatch & ~near]


@pytest.mark.parametrize("current_max", [None, 2.0, 6.0])
def test_time_objective_ratio_beats_a_brute_force_scan(current_max: float | None) -> None:
    """Under ``objective = "time"`` the free gear's ratio is the one whose move is shortest within the
    limits: no ratio of a fine scan (each evaluated as a fixed ratio) is faster, and the best scanned one is
    within the scan's resolution."""
    cat = make_catalog(MAXON_ROWS)
    move = MoveSpec(load_inertia=1.2e-4, distance=math.pi / 2, move_time=0.2, kinds=("gear",), ratio_min=1.0,
                    ratio_max=100.0, voltage_max=48.0, current_max=current_max, objective="time")  # fmt: skip
    res = evaluate(move, cat)
    scan = np.geomspace(1.0, 100.0, 801)
    best = np.full(len(res), np.inf)
    for g in scan:
        r = evaluate(dataclasses.replace(move, ratio_min=float(g), ratio_max=float(g), objective="rated"), cat)
        best = np.minimum(best, r.min_move_time)
    ok = (res.reasons & BAD_DATA) == 0
    assert np.all(res.min_move_time[ok] <= best[ok] * (1.0 + 1e-9))
    assert np.all(res.min_move_time[ok] >= best[ok] * (1.0 - 1e-4))


@pytest.mark.parametrize("case", ["servo", "ball screw"])
def test_time_objective_ratio_on_the_loaded_engine_beats_a_scan(case: str) -> None:
    """The loaded engine (a servo drive; a real axis) under ``objective = "time"``: the free gear's ratio is as
    fast as the best of a 31-ratio scan (each a fixed ratio, as an ideal gearhead) to 1e-3, and faster than the
    least-voltage ratio where that one is not the fastest (a servo drive at its current limit: up to ~25 % here)."""
    from motorsel.core.engine import AxisSpec

    cat = make_catalog(MAXON_ROWS)
    if case == "servo":
        move = MoveSpec(load_inertia=1.2e-4, distance=math.pi / 2, move_time=0.2, kinds=("gear",), ratio_min=1.0,
                        ratio_max=100.0, voltage_max=48.0, current_max=6.0, objective="time",
                        drive_mode="servo")  # fmt: skip
    else:
        ax = AxisSpec(mechanism="ball_screw", r_eff=0.01 / (2 * math.pi), mass=2.2, mechanism_efficiency=0.9,
                      mechanism_back_efficiency=0.9, force=15.0, friction=1.08)  # fmt: skip
        move = MoveSpec(0.0, 0.2, 0.4, kinds=("gear",), ratio_min=0.2, ratio_max=20.0, voltage_max=48.0, axis=ax,
                        objective="time")  # fmt: skip
    res = evaluate(move, cat)
    rated = evaluate(dataclasses.replace(move, objective="rated"), cat)
    scan = np.geomspace(move.ratio_min, move.ratio_max, 31)
    # the scan in one evaluation: each motor behind an ideal gearhead (efficiency 1, no inertia, no limits) at
    # each ratio, which is the motor at that fixed ratio (the same numbers: checked at three of them below)
    n = len(MAXON_ROWS)
    ideal = [{"motor_index": i, "ratio": float(g), "inertia": 0.0, "efficiency": 1.0} for g in scan for i in range(n)]
    fixed = evaluate(dataclasses.replace(move, kinds=("gearhead",), objective="rated"), make_catalog(MAXON_ROWS, ideal))
    times = np.where(fixed.feasible, fixed.min_move_time, np.inf).reshape(scan.size, n)
    for j in (0, scan.size // 2, scan.size - 1):
        g = float(scan[j])
        r = evaluate(dataclasses.replace(move, ratio_min=g, ratio_max=g, objective="rated"), cat)
        np.testing.assert_allclose(times[j], np.where(r.feasible, r.min_move_time, np.inf), rtol=1e-12)
    best = times.min(axis=0)
    ok = np.isfinite(best)
    assert ok.sum() >= 3
    assert np.all(res.feasible[ok])
    assert np.all(res.min_move_time[ok] <= best[ok] * (1.0 + 1e-3))
    assert np.all(res.min_move_time[ok] <= np.where(rated.feasible, rated.min_move_time, np.inf)[ok] * (1 + 1e-9))
    if case == "servo":
        assert np.min(res.min_move_time[ok] / rated.min_move_time[ok]) < 0.85


def test_longest_distance_inverts_the_shortest_time() -> None:
    """other_moves: the longest distance in each candidate's shortest time over a distance is that distance,
    and the shortest time over the longest distance in a time is that time.  (``PICK`` has a dwell: each move at
    its own cycle's winding temperature, both fixed points to 0.01 K: 8e-8 apart at most here; 1e-8 at a fixed
    winding.)"""
    from motorsel.core.engine import other_moves

    cat = make_catalog(MAXON_ROWS)
    move = PICK
    dists = np.array([0.1, 1.0, math.pi / 2, 10.0])
    res, t, _ = other_moves(move, cat, dists, [])
    ok = (res.reasons & BAD_DATA) == 0
    for col, dist in enumerate(dists):
        _, _, d = other_moves(move, cat, [], [float(x) for x in t[ok, col][:1]])
        assert d[ok][0, 0] == pytest.approx(dist, rel=1e-6)
    fixed = dataclasses.replace(move, winding_temperature=353.15)
    _, t, _ = other_moves(fixed, cat, dists, [])
    for col, dist in enumerate(dists):
        _, _, d = other_moves(fixed, cat, [], [float(x) for x in t[ok, col][:1]])
        assert d[ok][0, 0] == pytest.approx(dist, rel=1e-8)
    res2, _, d2 = other_moves(move, cat, [], [0.06])
    # at the move's own time: the longest distance is >= the move's for feasible candidates, < for the rest
    assert np.all(d2[res2.feasible, 0] >= move.distance * (1 - 1e-9))
    limited = ok & ((res2.reasons & MOVE_LIMIT_BITS) != 0)
    assert np.all(d2[limited, 0] < move.distance)
