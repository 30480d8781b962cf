"""Properties of the selection engine (hypothesis) and its bookkeeping: reasons, unchecked, ranking."""

from __future__ import annotations

import itertools
import math
import subprocess
import sys

import numpy as np
import pytest
from engine_helpers import MAXON_ROWS, make_catalog, random_catalog
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st
from hypothesis_helpers import log_floats
from scipy.optimize import minimize_scalar

from motorsel.core import theory
from motorsel.core.engine import (
    AMBIENT_DERATING,
    BAD_DATA,
    CURRENT,
    FLAGGED,
    GEARHEAD_INERTIA,
    GEARHEAD_TORQUE,
    OBJECTIVES,
    SPEED,
    THERMAL,
    VOLTAGE,
    EngineResult,
    MoveSpec,
    evaluate,
)
from motorsel.core.engine_kernel import BLOCK
from motorsel.core.limits import MOVE_LIMIT_BITS

FLOAT_FIELDS = [
    f
    for f in EngineResult.__dataclass_fields__
    if f
    not in ("motor_index", "pair_index", "coupling", "feasible", "reasons", "unchecked", "order", "axis", "ratings")
]
LIMITS = ("voltage_limit", "current_limit", "speed_limit", "torque_limit", "dissipation_limit", "winding_rise_limit",
          "gearhead_continuous_limit")
CATALOG_DATA = ("mass", "price")

PAIRS = (
    {"motor_index": 0, "ratio": 3.5, "inertia": 9.1e-7, "max_intermittent_torque": 20.0, "mass": 0.2},
    {"motor_index": 1, "ratio": 12.0, "inertia": 5.0e-7, "max_intermittent_torque": 20.0, "mass": 0.3},
    {"motor_index": 2, "ratio": 4.0, "inertia": 1.0e-5, "max_intermittent_torque": 60.0},
    {"motor_index": 4, "ratio": 100.0, "inertia": 1.0e-6, "max_intermittent_torque": 100.0, "mass": 1.0},
)
CAT = make_catalog(MAXON_ROWS, PAIRS)

# log-spread (plain st.floats put most examples in the top decade: heavy, long, slow moves only)
moves = st.builds(
    dict,
    load_inertia=log_floats(1e-6, 1e-1),
    distance=log_floats(0.05, 100.0),
    move_time=log_floats(0.005, 2.0),
)
# moves that the random catalogue's motors can mostly make (measured: 99 % of draws leave >= 2 feasible
# candidates, median 150 of 200), so that the ranking order is checked on real lists, not on empty ones
feasible_moves = st.builds(
    dict,
    load_inertia=log_floats(1e-7, 1e-3),
    distance=log_floats(0.05, 10.0),
    move_time=log_floats(0.05, 2.0),
)
SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(
    moves,
    st.sampled_from([None, 12.0, 48.0]),
    st.sampled_from([None, 0.5, 3.0]),
    st.one_of(st.just(0.0), log_floats(1e-6, 3.0)),
)
def test_replanned_in_its_min_move_time_a_candidate_is_just_feasible(mv, vmax, imax, rho) -> None:
    """Re-plan each candidate's move in its own minimum time: it then passes every limit, and a move 1e-7
    faster fails one (min_move_time is the shortest move within *every* limit, not only the voltage)."""
    spec = {"voltage_max": vmax, "current_max": imax, "series_resistance": "rho", "series_value": rho}
    first = evaluate(MoveSpec(**mv, **spec), CAT)
    fixed = np.flatnonzero((first.coupling != 0) & ((first.reasons & (BAD_DATA | FLAGGED)) == 0))
    for j in fixed[:4]:
        t = float(first.min_move_time[j])
        again = evaluate(MoveSpec(**{**mv, "move_time": t}, **spec), CAT)
        faster = evaluate(MoveSpec(**{**mv, "move_time": t * (1.0 - 1e-7)}, **spec), CAT)
        assert again.reasons[j] & MOVE_LIMIT_BITS == 0
        assert faster.reasons[j] & MOVE_LIMIT_BITS != 0
        assert again.min_move_time[j] == pytest.approx(t, rel=1e-9)
        if faster.reasons[j] == VOLTAGE:  # only the voltage binds: Eq. 52, the move at the voltage limit
            assert again.voltage[j] == pytest.approx(again.voltage_limit[j], rel=1e-9)


@SETTINGS
@given(moves, st.sampled_from(["rated", "peak", "average"]))
def test_fit_is_psi_over_its_true_minimum(mv, objective) -> None:
    """``fit`` against an independent bounded minimisation of the objective's psi over eta."""
    res = evaluate(MoveSpec(**mv, objective=objective), CAT)
    assert np.all(res.fit >= 1.0)
    for j in range(len(res)):
        tau = float(res.tau_s[j])
        best = minimize_scalar(
            lambda e, tau=tau: float(theory.psi(objective, e, tau)),
            bounds=(1e-12, 0.999),
            method="bounded",
            options={"xatol": 1e-13},
        )
        assert best.fun <= float(theory.psi(objective, res.eta_opt[j], tau)) * (1 + 1e-9)
        want = float(theory.psi(objective, res.eta[j], tau)) / best.fun
        assert res.fit[j] == pytest.approx(max(want, 1.0), rel=1e-7)


@SETTINGS
@given(
    moves,
    st.lists(st.one_of(st.just(0.0), log_floats(1e-6, 50.0)), min_size=2, max_size=5),
    st.sampled_from(["rated", "peak", "average"]),
)
def test_more_series_resistance_never_raises_required_rated_power(mv, rhos, objective) -> None:
    rhos = sorted(rhos)
    power = [
        evaluate(MoveSpec(**mv, series_resistance="rho", series_value=r, objective=objective), CAT).required_rated_power
        for r in rhos
    ]
    for a, b in itertools.pairwise(power):
        # fixed ratios: tau* psi_m(eta, tau*) grows with tau*; rated free gear: a minimum over eta of such
        # functions.  For the peak / average free gear (ratio moving with rho) this is checked, not derived.
        assert np.all(b <= a * (1 + 1e-12))


@SETTINGS
@given(feasible_moves, st.sampled_from(OBJECTIVES), st.sampled_from([None, 24.0]), st.sampled_from([None, 10.0]))
# two couplings of one motor whose margins differ by 1e-13 but agree to 12 digits (found by hypothesis)
@example(mv={"load_inertia": 0.0001, "distance": 0.05, "move_time": 2.0}, objective="rated", vmax=None, imax=10.0)
def test_ranking_order_matches_its_key(mv, objective, vmax, imax) -> None:
    cat = random_catalog(40, 3, seed=7, complete=False)
    res = evaluate(MoveSpec(**mv, objective=objective, voltage_max=vmax, current_max=imax, dwell=0.1), cat)
    assume(np.count_nonzero(res.feasible) >= 2)  # an order of 0 or 1 candidates checks nothing
    assert sorted(res.order.tolist()) == np.flatnonzero(res.feasible).tolist()
    mi = res.motor_index
    key = {
        "rated": 0.25 * cat.motors.stall_torque[mi] * cat.motors.no_load_speed[mi],  # the datasheet's P_m at 25 degC
        "peak": res.input_power_peak,
        "average": res.motor_dissipation_avg,
        "time": res.min_move_time,
        "mass": np.where(np.isnan(res.mass), np.inf, res.mass),
        "price": np.where(np.isnan(res.price), np.inf, res.price),
    }[objective][res.order]
    margin = np.round(res.margin[res.order], 12)  # ties broken by the margin to 12 digits, as the order does
    assert np.all(key[1:] >= key[:-1])
    ties = key[1:] == key[:-1]
    assert np.all(np.diff(margin)[ties] <= 0)
    assert np.all(res.margin[res.feasible] >= -1e-9)
    assert np.all(res.margin[res.reasons & (VOLTAGE | CURRENT | SPEED | GEARHEAD_TORQUE | THERMAL) != 0] < 0)


@settings(max_examples=60, deadline=None)
@given(
    log_floats(1e-12, 1e3),
    log_floats(1e-6, 1e4),
    log_floats(1e-5, 1e3),
    st.sampled_from(OBJECTIVES),
    st.sampled_from(["none", "auto", "rho", "ohm"]),
)
def test_no_nan_for_valid_input(il, dist, t, objective, mode) -> None:
    cat = random_catalog(12, 2, seed=3, complete=False)
    res = evaluate(MoveSpec(il, dist, t, objective=objective, series_resistance=mode, series_value=1.5, dwell=0.2), cat)
    for name in FLOAT_FIELDS:
        arr = getattr(res, name)
        if name in CATALOG_DATA:
            continue
        assert not np.any(np.isnan(arr)), name
        if name not in LIMITS and name != "margin":
            assert np.all(np.isfinite(arr)), name
    assert np.all(np.isfinite(res.margin))
    assert np.all((res.eta > 0) & (res.eta < 1) | (res.reasons & BAD_DATA != 0))


def test_blocks_and_subsets_do_not_change_results() -> None:
    """Evaluating more than one block at once gives the same per-candidate numbers as a small catalogue."""
    big = random_catalog(BLOCK // 4 + 3, 3, seed=11)
    move = MoveSpec(1e-4, 2.0, 0.05, objective="average", current_max=5.0, series_resistance="auto", dwell=0.1)
    res = evaluate(move, big)
    assert len(res) > BLOCK
    keep = np.array([0, 1, BLOCK // 4, BLOCK // 4 + 2])
    m = big.motors
    rows = []
    for i in keep:
        row = {f: getattr(m, f)[i] for f in m.__dataclass_fields__ if f != "id"}
        rows.append(row)
    pair_rows = []
    for new_i, i in enumerate(keep):
        for p in np.flatnonzero(big.pairs.motor_index == i):
            pr = {f: getattr(big.pairs, f)[p] for f in big.pairs.__dataclass_fields__ if f != "gearhead_id"}
            pr["motor_index"] = new_i
            pair_rows.append(pr)
    small_cat = make_catalog(rows, pair_rows)
    small = evaluate(move, small_cat)
    for sj in range(len(small)):
        mi = keep[small.motor_index[sj]]
        same = (res.motor_index == mi) & (res.coupling == small.coupling[sj])
        if small.pair_index[sj] >= 0:
            ratio = small_cat.pairs.ratio[small.pair_index[sj]]
            same &= (res.pair_index >= 0) & (big.pairs.ratio[np.maximum(res.pair_index, 0)] == ratio)
        (bj,) = np.flatnonzero(same)
        for name in FLOAT_FIELDS:
            np.testing.assert_allclose(getattr(small, name)[sj], getattr(res, name)[bj], rtol=1e-13, err_msg=name)
        assert small.reasons[sj] == res.reasons[bj]


def test_bad_catalogue_rows_are_rejected_without_nan() -> None:
    good = MAXON_ROWS[0]
    rows = [good, {**good, "stall_torque": math.nan}, {**good, "rotor_inertia": 0.0}, {**good, "nominal_voltage": -1}]
    pairs = [{"motor_index": 0, "ratio": 0.0, "inertia": 1e-7}, {"motor_index": 0, "ratio": 5.0, "inertia": -1e-7}]
    res = evaluate(MoveSpec(1e-4, 1.0, 0.05), make_catalog(rows, pairs))
    bad = (res.reasons & BAD_DATA) != 0
    assert bad.tolist() == [False, True, True, True, True, True, False, True, True, True]
    for name in FLOAT_FIELDS:
        if name not in (*CATALOG_DATA, *LIMITS, "P_l"):
            assert np.all(getattr(res, name)[bad] == 0.0), name
        if name not in CATALOG_DATA:
            assert not np.any(np.isnan(getattr(res, name))), name
    assert not set(res.order.tolist()) & set(np.flatnonzero(bad).tolist())


def test_flagged_motors_are_left_out_unless_asked_for() -> None:
    cat = make_catalog([MAXON_ROWS[0], {**MAXON_ROWS[1], "flagged": True}])
    move = MoveSpec(1e-4, 1.0, 0.05, kinds=("direct",))
    res = evaluate(move, cat)
    assert res.reasons.tolist() == [0, FLAGGED]
    assert res.order.tolist() == [0]
    res = evaluate(MoveSpec(1e-4, 1.0, 0.05, kinds=("direct",), include_flagged=True), cat)
    assert sorted(res.order.tolist()) == [0, 1]


def test_missing_limit_data_is_unchecked_not_failed() -> None:
    missing = ("max_speed", "thermal_resistance_housing_ambient", "nominal_current")
    row = {k: v for k, v in MAXON_ROWS[0].items() if k not in missing}
    cat = make_catalog([row], [{"motor_index": 0, "ratio": 5.0, "inertia": 1e-7}])
    res = evaluate(MoveSpec(1e-4, 100.0, 0.05, dwell=0.0), cat)  # a fast move: the speed would fail
    assert np.all(res.unchecked & SPEED)
    assert np.all(res.unchecked & THERMAL)
    assert res.unchecked[1] & GEARHEAD_TORQUE
    assert not np.any(res.reasons & (SPEED | THERMAL | GEARHEAD_TORQUE))
    with_speed = evaluate(MoveSpec(1e-4, 100.0, 0.05, dwell=0.0), make_catalog([MAXON_ROWS[0]]))
    assert np.all(with_speed.reasons & SPEED)  # the same move fails where the datasheet gives the max speed


def test_limits_each_set_their_reason() -> None:
    move = MoveSpec(1.2e-4, math.pi / 2, 0.06, current_max=8.0, dwell=0.01, ambient=400.0)
    res = evaluate(move, CAT)
    assert np.array_equal((res.reasons & CURRENT) != 0, res.peak_current > 8.0)
    # hotter ambient than the 155 degC / 125 degC windings allow: every thermal check fails
    assert np.all(res.reasons & THERMAL)
    m = CAT.motors
    mi = res.motor_index
    # I_cont^2 R_25, I_cont = min(I_n, I_th(25 degC)) sqrt((T_max - T_amb)+ / (T_max - 25 degC)),
    # I_th(T) = sqrt((T_max - T) / (R_th (R_25 (1 + 0.00393 (T_max - 25 degC)))))  (hot copper at T_max)
    t_max, r25 = m.max_winding_temperature[mi], m.terminal_resistance[mi]
    r_th = m.thermal_resistance_winding_housing[mi] + m.thermal_resistance_housing_ambient[mi]
    i_th = np.sqrt((t_max - 298.15) / (r_th * r25 * (1.0 + 0.00393 * (t_max - 298.15))))
    for ambient in (400.0, 313.15):
        at = evaluate(MoveSpec(1.2e-4, math.pi / 2, 0.06, current_max=8.0, dwell=0.01, ambient=ambient), CAT)
        i_cont = np.minimum(m.nominal_current[mi], i_th) * np.sqrt(np.maximum(t_max - ambient, 0) / (t_max - 298.15))
        # ... at the winding resistance the move was solved at (warm: between R_25 and R(T_max)), so that the
        # check is I_rms <= I_cont whatever that resistance
        r_move = at.ratings.winding_resistance
        assert np.all(r_move >= r25) and np.all(r_move <= r25 * (1.0 + 0.00393 * (t_max - 298.15)) * (1 + 1e-12))
        np.testing.assert_allclose(at.dissipation_limit, i_cont**2 * r_move, rtol=1e-13)
    assert np.any(res.dissipation_limit == 0.0)  # the 125 degC windings: no room left at 400 K
    small = evaluate(MoveSpec(1.2e-3, 20.0, 0.06), CAT)
    gh = small.pair_index >= 0
    over = small.peak_torque > np.where(gh, CAT.pairs.max_intermittent_torque[np.maximum(small.pair_index, 0)], np.inf)
    assert np.array_equal((small.reasons & GEARHEAD_TORQUE) != 0, over)
    assert np.any(over)


def test_auto_series_resistance_is_the_smallest_that_works() -> None:
    move = dict(load_inertia=0.1, distance=50.0, move_time=1.0)
    auto = evaluate(MoveSpec(**move, series_resistance="auto"), CAT)
    plain = evaluate(MoveSpec(**move), CAT)
    helped = np.flatnonzero(auto.rho > 0)
    assert helped.size >= 2
    assert np.all(~plain.feasible[helped]) and np.all(auto.feasible[helped])
    for j in helped:
        r = float(auto.rho[j])
        at = evaluate(MoveSpec(**move, series_resistance="rho", series_value=r), CAT)
        below = evaluate(MoveSpec(**move, series_resistance="rho", series_value=r * (1 - 1e-6)), CAT)
        assert at.feasible[j] and not below.feasible[j]
    # never rescued where nothing helps, and rho 0 where none is needed
    assert np.all(auto.rho[plain.feasible] == 0)


def test_ohm_series_resistance_is_rho_per_motor() -> None:
    res = evaluate(MoveSpec(1e-4, 1.0, 0.05, series_resistance="ohm", series_value=2.0), CAT)
    np.testing.assert_allclose(res.rho, 2.0 / CAT.motors.terminal_resistance[res.motor_index], rtol=1e-15)
    np.testing.assert_allclose(res.series_resistance, 2.0, rtol=1e-15)


def test_voltage_max_caps_supply_voltage_of_feasible_candidates() -> None:
    res = evaluate(MoveSpec(1.2e-4, 6.0, 0.06, voltage_max=24.0, objective="peak"), CAT)
    assert np.all(res.voltage[res.feasible] <= 24.0 * (1 + 1e-9))
    assert np.array_equal((res.reasons & VOLTAGE) != 0, res.voltage > 24.0 * (1 + 1e-9))
    np.testing.assert_allclose(res.input_power_peak, res.voltage * res.peak_current, rtol=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"load_inertia": 0.0}, "load_inertia"),
        ({"move_time": math.nan}, "move_time"),
        ({"ratio_min": 10.0, "ratio_max": 2.0}, "ratio_min"),
        ({"kinds": ("belt",)}, "kinds"),
        ({"objective": "cheap"}, "objective"),
        ({"series_resistance": "lots"}, "series_resistance"),
    ],
)
def test_movespec_rejects_bad_values(kwargs, field) -> None:
    base = {"load_inertia": 1e-4, "distance": 1.0, "move_time": 0.05}
    with pytest.raises(ValueError, match=f"MoveSpec.{field}"):
        MoveSpec(**{**base, **kwargs})


def test_engine_is_pure() -> None:
    code = (
        "import sys, motorsel.core.engine, motorsel.core.engine_kernel; "
        "bad = {'pandas', 'sqlalchemy', 'typer', 'rich', 'pint', 'matplotlib'} & set(sys.modules); print(sorted(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_gearhead_without_inertia_is_evaluated_with_zero_gear_inertia_and_marked() -> None:
    # The paper's assumption 2 (zero gear inertia) stands in for a datasheet that gives none; the bit says so.
    pairs = [{"motor_index": 0, "ratio": 5.0, "inertia": math.nan}, {"motor_index": 0, "ratio": 5.0, "inertia": 0.0}]
    move = MoveSpec(1e-4, 1.0, 0.05, kinds=("gearhead",))
    res = evaluate(move, make_catalog([MAXON_ROWS[0]], pairs))
    assert (res.reasons & BAD_DATA).tolist() == [0, 0]
    assert [(u & GEARHEAD_INERTIA) != 0 for u in res.unchecked.tolist()] == [True, False]
    for name in ("eta", "P_m", "voltage", "peak_current", "min_move_time"):
        assert getattr(res, name)[0] == getattr(res, name)[1], name


def test_thermal_limit_falls_back_to_the_nominal_current() -> None:
    # Without thermal resistances (MGDB rows lack the max winding temperature) the allowed average
    # dissipation is the datasheet's continuous rating, I_n^2 R_m: the check is then RMS current <= I_n.
    row = {k: v for k, v in MAXON_ROWS[0].items() if k != "max_winding_temperature"}
    cat = make_catalog([row])
    i_n, r_m = row["nominal_current"], row["terminal_resistance"]
    res = evaluate(MoveSpec(1e-4, 1.0, 0.05, kinds=("direct", "gear"), dwell=0.05), cat)
    assert not np.any(res.unchecked & THERMAL)
    # at the warm winding the move was solved at (R(T) of its own cycle, at most 155 degC without a max
    # winding temperature): the limit is I_n^2 R, the check still I_rms <= I_n
    r_w = res.ratings.winding_resistance
    assert np.all(r_w > r_m) and np.all(r_w <= r_m * (1.0 + 0.00393 * 130.0) * (1 + 1e-12))
    np.testing.assert_allclose(res.dissipation_limit, i_n**2 * r_w, rtol=1e-15)
    i_rms = np.sqrt(res.motor_dissipation_avg / r_w)
    assert np.array_equal((res.reasons & THERMAL) != 0, i_rms > i_n * (1 + 1e-9))
    hot = evaluate(MoveSpec(1e-4, 40.0, 0.05, kinds=("gear",), voltage_max=200.0, dwell=0.0), cat)
    r_h = hot.ratings.winding_resistance
    assert np.all(hot.reasons & THERMAL) and np.all(np.sqrt(hot.motor_dissipation_avg / r_h) > i_n)
    # at another ambient the printed rating cannot be derated without a max winding temperature: said so
    assert not np.any(res.unchecked & AMBIENT_DERATING)
    warm = evaluate(MoveSpec(1e-4, 1.0, 0.05, kinds=("direct", "gear"), dwell=0.05, ambient=313.15), cat)
    assert np.all(warm.unchecked & AMBIENT_DERATING)
    np.testing.assert_allclose(warm.dissipation_limit, i_n**2 * warm.ratings.winding_resistance, rtol=1e-15)
