"""Datasheet ratings in the engine: RMS against the continuous rating at the ambient, the hot winding, the
gearhead's max input speed, and the servo drive at the engine level (issue 10).

Expected values come from other code than the one under test: RMS currents from the loaded bang-bang solver
(``motorsel.core.moves.bangbang``, a different code path from the paper engine's closed forms), the winding
temperature from ``motorsel.core.thermal.cycle_temperature`` (an Illinois iteration, not the closed form the
ratings use), the continuous current from the formula written out here.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from engine_helpers import EC90_24V, RE40_24V, RE40_48V, make_catalog

from motorsel.core import thermal
from motorsel.core.engine import (
    CURRENT,
    CURRENT_LIMITED,
    GEARHEAD_SPEED,
    SPEED,
    THERMAL,
    MoveSpec,
    evaluate,
)
from motorsel.core.motor import LinearMotor
from motorsel.core.moves import bangbang
from motorsel.core.transmission import Chain

RPM = 2.0 * math.pi / 60.0
MOTORS = [RE40_24V, RE40_48V, EC90_24V]
MOVE = MoveSpec(1.2e-4, math.pi / 2, 0.06, kinds=("gear", "direct"), dwell=0.14, ambient=313.15, voltage_max=48.0)


def test_rms_current_is_the_cycles_own() -> None:
    """``rms_current^2 (T + dwell) R = int i^2 R dt`` of the move as the loaded solver integrates it (no load, no
    loss: the paper's move), at the engine's ratio and voltage and the warm winding resistance ``R`` it says it
    solved the move at (the datasheet's ``k_t`` and ``k_e``: stall torque ``Q_25 R_25 / R``)."""
    cat = make_catalog(MOTORS)
    res = evaluate(MOVE, cat)
    rt = res.ratings
    assert rt is not None
    m = cat.motors
    mi = res.motor_index
    r25 = m.terminal_resistance[mi]
    r = rt.winding_resistance
    assert np.all(r > 1.05 * r25)  # these cycles warm the winding by more than 13 K
    g = res.gear_ratio
    n = len(res)
    q = m.stall_torque[mi] * r25 / r
    motor = LinearMotor(q, m.no_load_speed[mi], r, m.nominal_voltage[mi], m.rotor_inertia[mi], 0.0)
    z = np.zeros((1, n))
    chain = Chain(g[None, :], np.ones((1, n)), np.ones((1, n)), np.full((1, n), MOVE.load_inertia), z, z)
    bb = bangbang.solve(motor, chain, MOVE.distance, MOVE.move_time)
    np.testing.assert_allclose(bb.k * m.nominal_voltage[mi], res.voltage, rtol=1e-9)
    i_rms = np.sqrt(bb.copper_loss / r / (MOVE.move_time + MOVE.dwell))
    np.testing.assert_allclose(rt.rms_current, i_rms, rtol=1e-9)
    kt = m.stall_torque[mi] * r25 / m.nominal_voltage[mi]
    np.testing.assert_allclose(rt.rms_torque, kt * i_rms, rtol=1e-9)


def test_continuous_rating_and_the_thermal_reason() -> None:
    cat = make_catalog(MOTORS)
    res = evaluate(dataclasses.replace(MOVE, move_time=0.045), cat)
    rt = res.ratings
    m = cat.motors
    mi = res.motor_index
    t_max, r25 = m.max_winding_temperature[mi], m.terminal_resistance[mi]
    r_th = m.thermal_resistance_winding_housing[mi] + m.thermal_resistance_housing_ambient[mi]
    i_th = np.sqrt((t_max - 298.15) / (r_th * r25 * (1.0 + 0.00393 * (t_max - 298.15))))
    i_cont = np.minimum(m.nominal_current[mi], i_th) * np.sqrt((t_max - 313.15) / (t_max - 298.15))
    np.testing.assert_allclose(rt.continuous_current, i_cont, rtol=1e-13)
    util = rt.rms_current / i_cont
    np.testing.assert_allclose(rt.continuous_torque_utilisation, util, rtol=1e-12)
    assert np.array_equal((res.reasons & THERMAL) != 0, util > 1.0 + 1e-9)
    assert np.any(util > 1.0) and np.any(util < 1.0)  # the move is chosen so that both occur


def test_winding_temperature_is_the_cycles_fixed_point() -> None:
    """The closed form of the ratings against :func:`thermal.cycle_temperature`'s iteration (a current-driven
    loss ``I_rms^2 R``)."""
    cat = make_catalog(MOTORS)
    res = evaluate(MOVE, cat)
    rt = res.ratings
    m = cat.motors
    mi = res.motor_index
    ok = res.feasible
    assert ok.sum() >= 3
    cycle = MOVE.move_time + MOVE.dwell
    i2 = rt.rms_current[ok] ** 2
    ct = thermal.cycle_temperature(
        lambda r: (i2 * r * cycle, np.full(r.shape, cycle)), m.terminal_resistance[mi][ok],
        m.thermal_resistance_winding_housing[mi][ok], m.thermal_resistance_housing_ambient[mi][ok],
        np.nan, np.nan, MOVE.ambient, m.max_winding_temperature[mi][ok], xtol=1e-9,
    )  # fmt: skip
    np.testing.assert_allclose(rt.winding_temperature[ok], ct.winding_mean, atol=1e-6)
    np.testing.assert_allclose(rt.resistance_hot[ok], ct.resistance, rtol=1e-9)
    # feasible (RMS within the continuous rating) means below the max winding temperature
    assert np.all(rt.winding_temperature[ok] <= m.max_winding_temperature[mi][ok])


def test_gearhead_max_input_speed_limits_the_speed() -> None:
    pairs = [
        {"motor_index": 0, "ratio": 12.0, "inertia": 5e-7, "max_intermittent_torque": 50.0,
         "max_intermittent_input_speed": 3000 * RPM, "max_continuous_input_speed": 2000 * RPM},
        {"motor_index": 0, "ratio": 12.0, "inertia": 5e-7, "max_intermittent_torque": 50.0,
         "max_continuous_input_speed": 2500 * RPM},
        {"motor_index": 0, "ratio": 12.0, "inertia": 5e-7, "max_intermittent_torque": 50.0},
    ]  # fmt: skip
    cat = make_catalog([RE40_24V], pairs)
    res = evaluate(MoveSpec(1e-3, 20.0, 0.5, kinds=("gearhead",), voltage_max=48.0), cat)
    speed = res.peak_speed
    assert np.all((speed > 2500 * RPM) & (speed < 12000 * RPM))  # between the gearheads' and the motor's limit
    np.testing.assert_allclose(res.speed_limit, [3000 * RPM, 2500 * RPM, 12000 * RPM], rtol=1e-15)
    assert [bool(r & SPEED) for r in res.reasons] == [bool(speed[0] > 3000 * RPM), True, False]
    assert [bool(u & GEARHEAD_SPEED) for u in res.unchecked] == [False, False, True]


def test_servo_without_a_binding_limit_is_the_paper() -> None:
    """A servo drive whose current limit the move never reaches gives the paper's numbers (through the loaded
    solver, with its own free-gear search)."""
    cat = make_catalog(MOTORS)
    volt = evaluate(MOVE, cat)
    servo = evaluate(dataclasses.replace(MOVE, drive_mode="servo", current_max=1e6), cat)
    np.testing.assert_array_equal(volt.reasons, servo.reasons)
    # measured: voltage 1.0e-12 (the free gear's: at the warm winding it moves with the ratio at first order, see
    # tests/test_engine_axis.py; the fixed couplings' 4e-16); the free gear's ratio 2e-11 (its search), peak
    # current 5e-12, min_move_time 3e-10 (the shortest move's Illinois stops at 1e-10 in ln T)
    fixed = volt.coupling != 0
    np.testing.assert_allclose(servo.voltage[fixed], volt.voltage[fixed], rtol=1e-14)
    np.testing.assert_allclose(servo.voltage, volt.voltage, rtol=1e-11)
    np.testing.assert_allclose(servo.gear_ratio, volt.gear_ratio, rtol=1e-9)
    np.testing.assert_allclose(servo.peak_current, volt.peak_current, rtol=1e-10)
    np.testing.assert_allclose(servo.min_move_time, volt.min_move_time, rtol=1e-9)
    np.testing.assert_array_equal(servo.ratings.current_limited_time, 0.0)


def test_servo_makes_moves_a_voltage_drive_fails_for_current() -> None:
    cat = make_catalog(MOTORS)
    limit = dataclasses.replace(MOVE, current_max=20.0, dwell=None)
    volt = evaluate(limit, cat)
    servo = evaluate(dataclasses.replace(limit, drive_mode="servo"), cat)
    only_current = (volt.reasons == CURRENT)
    assert only_current.any()
    assert np.all(servo.peak_current <= 20.0 * (1 + 1e-12))
    rescued = only_current & servo.feasible
    assert rescued.any()
    assert np.all(servo.ratings.current_limited_time[rescued] > 0.0)
    assert np.all(servo.voltage[rescued] >= volt.voltage[rescued] * (1 - 1e-12))  # the limit costs voltage
    # a current limit far too low for the move: no voltage makes it
    weak = evaluate(dataclasses.replace(limit, drive_mode="servo", current_max=0.05), cat)
    assert np.all((weak.reasons & CURRENT_LIMITED) != 0)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('mode = "servo"', "a servo drive needs [drive] current_max"),
        ('mode = "sevro"\ncurrent_max = "10 A"', "did you mean 'servo'"),
    ],
)
def test_drive_mode_errors(tmp_path, text: str, message: str) -> None:
    from motorsel.errors import MoveFileError
    from motorsel.move import load_move

    f = tmp_path / "m.toml"
    f.write_text(f'[load]\ninertia = "1 kg*cm^2"\ndistance = "90 deg"\ntime = "50 ms"\n[drive]\n{text}\n')
    with pytest.raises(MoveFileError, match="drive") as err:
        load_move(f)
    assert message in str(err.value) and str(f) in str(err.value)


def test_inductance_not_checked_or_flagged() -> None:
    """"Not checked" where L is not given; the loaded engine (servo drive) neglects L and flags it where L / R is more
    than 5 % of the move time; the paper engine solves that move with L and does not (RE 40 148867: 0.082 mH /
    0.299 ohm = 0.27 ms, maxon_web_2019_ekrimsk.csv)."""
    from motorsel.core.engine import INDUCTANCE, INDUCTANCE_NEGLECTED

    with_l = dict(RE40_24V, terminal_inductance=0.082e-3)
    cat = make_catalog([with_l, RE40_48V])  # the second without an inductance
    slow = evaluate(MoveSpec(1e-5, 1.0, 0.06, kinds=("direct",)), cat)
    fast = evaluate(MoveSpec(1e-5, 0.05, 0.003, kinds=("direct",)), cat)
    assert [bool(u & INDUCTANCE) for u in slow.unchecked] == [False, True]
    assert [bool(u & INDUCTANCE_NEGLECTED) for u in slow.unchecked] == [False, False]  # 0.45 % of 60 ms
    assert [bool(u & INDUCTANCE_NEGLECTED) for u in fast.unchecked] == [False, False]  # 9 % of 3 ms: solved
    servo = evaluate(MoveSpec(1e-5, 0.05, 0.003, kinds=("direct",), drive_mode="servo", current_max=1e3), cat)
    assert [bool(u & INDUCTANCE_NEGLECTED) for u in servo.unchecked] == [True, False]


@pytest.mark.parametrize("mode", ["voltage", "servo"])
@pytest.mark.parametrize("profile", ["optimal", "triangle"])
@pytest.mark.parametrize(("mass", "dist", "time", "i_max"), [(1000.0, 1e-9, 1e6, 1e9), (1000.0, 1e3, 1e-9, 1e-9)])
def test_extreme_axes_are_finite_without_warnings(mode, profile, mass, dist, time, i_max) -> None:
    """Corners of the accepted range on a loaded vertical axis (a ton moved a nanometre in eleven days, or a
    kilometre in a nanosecond), both drives, optimal and prescribed: no floating-point warning (pytest makes
    them errors), no NaN; a move whose numbers overflow is rejected, not zeroed."""
    from motorsel.core.engine import AxisSpec

    ax = AxisSpec(mechanism="ball_screw", r_eff=0.01 / (2 * math.pi), mass=mass, mechanism_efficiency=0.9,
                  mechanism_back_efficiency=0.9, gravity=9.81 * mass, friction=0.1 * mass, direction="both")
    move = MoveSpec(0.0, dist, time, voltage_max=1e9, current_max=i_max, drive_mode=mode, profile=profile,
                    dwell=1e3, axis=ax)  # fmt: skip
    res = evaluate(move, make_catalog(MOTORS))
    for f in dataclasses.fields(res):
        v = getattr(res, f.name)
        if isinstance(v, np.ndarray) and v.dtype.kind == "f" and f.name not in ("price", "mass"):
            assert not np.any(np.isnan(v)), f.name
    assert np.all(np.isfinite(res.voltage[res.feasible]))
    # the catalogue rows are sound: a move the solver cannot give is "no accurate move", not "non-physical data"
    from motorsel.core.engine import BAD_DATA

    assert not np.any(res.reasons & BAD_DATA)
