"""The single-move winding-temperature check (bit WINDING) against an independent thermal simulation.

Reference: the motor ODE (ideal motor from the datasheet values, +U then -U, reversal by root-finding,
as in test_engine_ode.py) integrated together with a first-order winding
``C_w dT/dt = i^2 R_m - T / R_wh`` with ``C_w = tau_w / R_wh`` (the datasheet's thermal time constant of
the winding and its winding-housing resistance).  The engine uses the move's average dissipation in the
closed form ``P R_wh (1 - exp(-T_s / tau_w))``; for moves much shorter than ``tau_w`` (nearly adiabatic,
the usual case) both must agree to O(T_s / tau_w).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from engine_helpers import MAXON_ROWS, make_catalog
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from motorsel.core.engine import THERMAL, WINDING, MoveSpec, evaluate

RE40 = MAXON_ROWS[0]  # maxon 148867, tau_w = 42.8 s, R_wh = 1.93 K/W, T_max = 155 degC


def _winding_rise_by_ode(res, j: int, move: MoveSpec, row: dict, t0_rise: float = 0.0) -> float:
    """Winding temperature rise at the end of the move, simulated (no closed form used)."""
    u = float(res.voltage[j])
    r_m = row["terminal_resistance"]
    r_tot = r_m * (1.0 + float(res.rho[j]))
    k_e = row["nominal_voltage"] / row["no_load_speed"]
    k_t = row["stall_torque"] * r_m / row["nominal_voltage"]
    g = float(res.gear_ratio[j])
    inertia = row["rotor_inertia"] + move.load_inertia / g**2
    target = move.distance * g  # at the motor shaft
    r_wh, tau_w = row["thermal_resistance_winding_housing"], row["thermal_time_constant_winding"]
    c_w = tau_w / r_wh

    def rhs(sign: float):
        def f(_t: float, y: np.ndarray) -> list[float]:
            i = (sign * u - k_e * y[1]) / r_tot
            return [y[1], k_t * i / inertia, (i * i * r_m - y[2] / r_wh) / c_w]

        return f

    opts = {"method": "DOP853", "rtol": 1e-11, "atol": 1e-13}

    def stop(_t: float, y: np.ndarray) -> float:
        return y[1]

    stop.terminal = True  # type: ignore[attr-defined]
    stop.direction = -1  # type: ignore[attr-defined]

    def run(t_r: float):
        acc = solve_ivp(rhs(1.0), (0.0, t_r), [0.0, 0.0, t0_rise], **opts)
        dec = solve_ivp(rhs(-1.0), (t_r, 10.0 * move.move_time), acc.y[:, -1], events=stop, **opts)
        return dec

    t_r = brentq(lambda t: run(t).y_events[0][0][0] - target, 1e-6 * move.move_time, move.move_time, xtol=1e-15)
    end = run(t_r)
    assert end.t_events[0][0] == pytest.approx(move.move_time, rel=1e-6)  # the engine's move, really
    return float(end.y_events[0][0][2])


@pytest.mark.parametrize(("distance", "move_time"), [(math.pi / 2, 0.06), (20.0, 0.2), (200.0, 1.0)])
def test_single_move_rise_matches_the_thermal_ode(distance: float, move_time: float) -> None:
    move = MoveSpec(1.2e-4, distance, move_time, kinds=("gear",), voltage_max=200.0)
    res = evaluate(move, make_catalog([RE40]))
    assert not res.unchecked[0] & WINDING
    reference = _winding_rise_by_ode(res, 0, move, RE40)
    # constant-power equivalent of the time-varying i^2 R: error O(T_s / tau_w) <= 1/42.8 here
    assert res.winding_temperature_rise[0] == pytest.approx(reference, rel=0.3 * move_time / 42.8 + 1e-6)
    assert res.winding_rise_limit[0] == pytest.approx(RE40["max_winding_temperature"] - move.ambient)


def test_a_move_that_cooks_the_winding_is_rejected_and_the_same_move_slower_is_not() -> None:
    # RE 40 at up to 200 V: 10 rad in 10 ms needs ~kW in a 150 W motor for 10 ms -- and 2 rad in 100 ms does not
    hot = evaluate(MoveSpec(1.2e-4, 200.0, 0.05, kinds=("gear",), voltage_max=2000.0), make_catalog([RE40]))
    assert hot.reasons[0] & WINDING
    assert hot.winding_temperature_rise[0] > hot.winding_rise_limit[0]
    assert hot.margin[0] < 0
    mild = evaluate(MoveSpec(1.2e-4, 2.0, 0.1, kinds=("gear",), voltage_max=48.0), make_catalog([RE40]))
    assert not mild.reasons[0] & WINDING
    assert 0 < mild.winding_temperature_rise[0] < mild.winding_rise_limit[0]


def test_with_a_duty_cycle_the_rise_starts_from_the_cycle_mean() -> None:
    move = MoveSpec(1.2e-4, math.pi / 2, 0.06, kinds=("gear",), dwell=0.14, ambient=313.15)
    res = evaluate(move, make_catalog([RE40]))
    r_wh, r_ha = RE40["thermal_resistance_winding_housing"], RE40["thermal_resistance_housing_ambient"]
    p_avg = float(res.motor_dissipation_avg[0])
    p_move = p_avg * (0.06 + 0.14) / 0.06
    x = -math.expm1(-0.06 / RE40["thermal_time_constant_winding"])
    assert res.winding_temperature_rise[0] == pytest.approx(p_avg * (r_wh + r_ha) + (p_move - p_avg) * r_wh * x)
    # stricter than the steady-state THERMAL check, never looser
    steady = p_avg * (r_wh + r_ha)
    assert res.winding_temperature_rise[0] > steady
    assert not res.reasons[0] & THERMAL


def test_missing_time_constant_is_unchecked_not_passed() -> None:
    row = {k: v for k, v in RE40.items() if k != "thermal_time_constant_winding"}
    res = evaluate(MoveSpec(1.2e-4, 200.0, 0.05, kinds=("gear",), voltage_max=2000.0), make_catalog([row]))
    assert res.unchecked[0] & WINDING
    assert not res.reasons[0] & WINDING
    assert res.winding_rise_limit[0] == math.inf


def test_overdrive_without_thermal_data_is_rejected_but_within_rating_only_unchecked() -> None:
    from motorsel.core.engine import OVERDRIVE

    row = {k: v for k, v in RE40.items() if k != "thermal_time_constant_winding"}
    cat = make_catalog([row, RE40])
    # 24 V motor on a 200 V supply, a move that needs k = 1.45 (within its max speed): only the motor whose
    # winding can be checked may be ranked
    fast = evaluate(MoveSpec(1e-2, 2.0, 0.05, kinds=("gear",), voltage_max=200.0), cat)
    assert (fast.voltage_fraction > 1).all()
    assert fast.reasons[0] & OVERDRIVE and not fast.reasons[1] & OVERDRIVE
    assert fast.order.tolist() == [1]
    # the same motors within their nominal voltage: no OVERDRIVE, the missing data only unchecked
    slow = evaluate(MoveSpec(1.2e-4, 2.0, 0.1, kinds=("gear",), voltage_max=200.0), cat)
    assert (slow.voltage_fraction < 1).all()
    assert not (slow.reasons & OVERDRIVE).any()
    assert slow.unchecked[0] & WINDING and sorted(slow.order.tolist()) == [0, 1]
