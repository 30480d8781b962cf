"""A gearhead's RMS output torque over the cycle against its max continuous torque (issue 10, "Ratings").

References: the moves' ``int T_0^2 dt`` is checked against ``solve_ivp`` of the drive law in
``test_axes_ode.py`` / ``test_servo_ode.py`` (the paper's lossless gear in ``test_engine_ode.py``: ``(J_L / G
dw/dt)^2`` integrated); here the torque a gear transmits holding a weight, written out by hand, and the check's
reason, "not checked" and message.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from engine_helpers import MAXON_ROWS, make_catalog

from motorsel.core.engine import GEARHEAD_CONTINUOUS, AxisSpec, EngineResult, MoveSpec, evaluate
from motorsel.core.load import gravity_force, holding_stage_torque

LEAD = 0.005  # [m] screw lead


def test_holding_torque_of_each_stage_by_hand() -> None:
    # a 2 kg load hung on a screw (back efficiency 0.7) behind a 12:1 gearhead (back efficiency 0.8), 3 N of
    # static friction at the load: the gearhead's output holds (19.61 - 3) N through the screw, the screw's
    # output the net force itself; the gearhead's own back efficiency only matters at its input
    weight = 2.0 * 9.80665
    n_screw = 2.0 * math.pi / LEAD
    nn = np.array([[12.0], [12.0 * n_screw]])
    eb = np.array([[0.8], [0.7]])
    got = holding_stage_torque(weight, 3.0, nn, eb)
    net = weight - 3.0
    assert got[1, 0] == pytest.approx(net, rel=1e-15)
    assert got[0, 0] == pytest.approx(net * 0.7 * LEAD / (2.0 * math.pi), rel=1e-15)
    # a self-locking screw (back efficiency <= 0) holds the load itself: the gearhead transmits nothing
    assert holding_stage_torque(weight, 3.0, nn, np.array([[0.8], [-0.2]]))[0, 0] == 0.0
    # friction above the weight: nothing to hold
    assert np.all(holding_stage_torque(weight, 25.0, nn, eb) == 0.0)


def _lift(max_cont: float | None, dwell: float | None) -> EngineResult:
    pair = {"motor_index": 0, "ratio": 12.0, "inertia": 5e-7, "efficiency": 0.8, "max_intermittent_torque": 20.0}
    if max_cont is not None:
        pair["max_continuous_torque"] = max_cont
    cat = make_catalog(MAXON_ROWS[:1], [pair])
    ax = AxisSpec(mechanism="ball_screw", r_eff=LEAD / (2 * math.pi), mass=2.0, mechanism_efficiency=0.9,
                  mechanism_back_efficiency=0.7, gravity=float(gravity_force(2.0, math.pi / 2)),
                  direction="both")  # fmt: skip
    # (a fixed winding temperature: the same moves whatever the dwell)
    move = MoveSpec(load_inertia=0.0, distance=0.05, move_time=0.3, kinds=("gearhead",), voltage_max=48.0, axis=ax,
                    dwell=dwell, winding_temperature=353.15)  # fmt: skip
    return evaluate(move, cat)


def test_holding_is_in_the_cycles_rms_and_the_limit_rejects() -> None:
    long_dwell = _lift(None, 60.0)
    short_dwell = _lift(None, 0.1)
    moves_only = _lift(None, None)
    hold = 2.0 * 9.80665 * 0.7 * LEAD / (2 * math.pi)  # held through the screw; no static friction on this axis
    # the cycle (up, dwell, down, dwell): the moves' own square integral and the holding torque in each dwell
    # (2 T_s + 2 dwell) rms^2 = 2 T_s rms_moves^2 + 2 dwell hold^2
    for res, dwell in ((long_dwell, 60.0), (short_dwell, 0.1)):
        lhs = 2.0 * (0.3 + dwell) * float(res.gearhead_rms_torque[0]) ** 2
        rhs = 2.0 * 0.3 * float(moves_only.gearhead_rms_torque[0]) ** 2 + 2.0 * dwell * hold**2
        assert lhs == pytest.approx(rhs, rel=1e-9)
    # holding a minute per move: the RMS is the holding torque itself to the moves' small share
    assert long_dwell.gearhead_rms_torque[0] == pytest.approx(hold, rel=0.01)
    assert short_dwell.gearhead_rms_torque[0] > long_dwell.gearhead_rms_torque[0]
    rms = float(short_dwell.gearhead_rms_torque[0])
    ok = _lift(1.01 * rms, 0.1)
    over = _lift(0.99 * rms, 0.1)
    assert not ok.reasons[0] & GEARHEAD_CONTINUOUS and over.reasons[0] & GEARHEAD_CONTINUOUS
    assert over.gearhead_continuous_limit[0] == pytest.approx(0.99 * rms, rel=1e-15)
    # not given: "not checked"; without a dwell: no duty cycle, no continuous check
    assert short_dwell.unchecked[0] & GEARHEAD_CONTINUOUS and not short_dwell.reasons[0] & GEARHEAD_CONTINUOUS
    single = _lift(0.5 * rms, None)
    assert not single.reasons[0] & GEARHEAD_CONTINUOUS and math.isinf(single.gearhead_continuous_limit[0])


def test_without_stage_squares_every_other_output_is_the_same() -> None:
    """The free gear's search solves without ``int T_j^2 dt`` (10 % of a solve): nothing else changes."""
    from test_axes_ode import _random_axes, motor_chain

    from motorsel.core.moves.bangbang import solve

    p = _random_axes(60, seed=5)
    motor, chain = motor_chain(p)
    full = solve(motor, chain, p["dist"], p["ts"], k_max=np.inf)
    lean = solve(motor, chain, p["dist"], p["ts"], k_max=np.inf, stage_squares=False)
    assert np.any(full.stage_torque_square > 0.0) and np.all(lean.stage_torque_square == 0.0)
    for key, value in full.__dict__.items():
        if key != "stage_torque_square":
            np.testing.assert_array_equal(getattr(lean, key), value, err_msg=key)
