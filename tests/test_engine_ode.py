"""The engine against an independent numerical integration of the motor ODE (scipy ``solve_ivp``).

The motor is the ideal one the paper assumes, built from the datasheet values the engine uses: total
resistance ``R_m (1 + rho)``, back-emf constant ``V_n / N_m_inf``, torque constant ``Q_mo R_m / V_n``,
inertia ``I_m + I_gearhead + I_l / G^2`` at the motor shaft.  The drive applies ``+U`` until reversal and
``-U`` after.  The reversal instant is found by root-finding so that the motor comes to rest exactly at the
target distance; then the simulated stop time, peak current, peak speed, peak torque and dissipation are
compared with what the engine reports.  Nothing of the closed forms is used here.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import pytest
from engine_helpers import MAXON_ROWS, make_catalog
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from motorsel.core import ratings, thermal
from motorsel.core.engine import COUPLINGS, OBJECTIVES, EngineResult, MoveSpec, evaluate

RTOL = 1e-6


@dataclass
class Sim:
    stop_time: float
    distance: float  # at the load [rad]
    peak_current: float  # [A], magnitude
    peak_speed: float  # motor [rad/s]
    motor_energy: float  # integral of i^2 R_m over the move [J]
    gear_square: float = 0.0  # integral of the gear's output torque squared, (J_L / G dw/dt)^2 [N^2 m^2 s]


def simulate(
    u: float, r_total: float, r_motor: float, k_e: float, k_t: float, inertia: float, ratio: float, target: float,
    load_inertia: float = 0.0,
) -> Sim:
    """Bang-bang move of ``target`` rad at the load, motor at rest at the end; reversal found by brentq."""
    tau_e = inertia * r_total / (k_t * k_e)  # electromechanical time constant [s]
    w_inf = u / k_e

    def rhs(sign: float):
        def f(_t: float, y: np.ndarray) -> list[float]:
            i = (sign * u - k_e * y[1]) / r_total
            acc = k_t * i / inertia
            # the gear's output torque accelerates the load: J_L times the load's acceleration dw/dt / G
            return [y[1], acc, i * i * r_motor, (load_inertia * acc / ratio) ** 2]

        return f

    e_scale = u * u / r_total * tau_e
    t_scale = (load_inertia * w_inf / tau_e / ratio) ** 2 * tau_e
    opts = {"method": "DOP853", "rtol": 1e-12,
            "atol": [target * ratio * 1e-14, w_inf * 1e-14, e_scale * 1e-14, max(t_scale, 1e-300) * 1e-14]}

    def accelerate(t_r: float) -> np.ndarray:
        if t_r == 0.0:
            return np.zeros(4)
        return solve_ivp(rhs(1.0), (0.0, t_r), [0.0, 0.0, 0.0, 0.0], **opts).y[:, -1]

    def stop(_t: float, y: np.ndarray) -> float:
        return y[1]

    stop.terminal = True  # type: ignore[attr-defined]
    stop.direction = -1  # type: ignore[attr-defined]

    def decelerate(t_r: float, y0: np.ndarray):
        return solve_ivp(rhs(-1.0), (t_r, t_r + 2.0 * tau_e), y0, events=stop, **opts)

    def miss(t_r: float) -> float:
        y0 = accelerate(t_r)
        sol = decelerate(t_r, y0)
        return sol.y_events[0][0][0] / ratio - target

    hi = tau_e
    while miss(hi) < 0.0:
        hi *= 2.0
    t_r = brentq(miss, 0.0, hi, xtol=1e-16, rtol=1e-15, maxiter=200)
    y0 = accelerate(t_r)
    sol = decelerate(t_r, y0)
    t_end = sol.t_events[0][0]
    y_end = sol.y_events[0][0]
    w_r = y0[1]
    return Sim(
        stop_time=float(t_end),
        distance=float(y_end[0] / ratio),
        peak_current=float((u + k_e * w_r) / r_total),  # |i| is largest right after reversal
        peak_speed=float(w_r),
        motor_energy=float(y_end[2]),
        gear_square=float(y_end[3]),
    )


def check_candidate(res: EngineResult, j: int, move: MoveSpec, cat) -> None:
    m = cat.motors
    mi = int(res.motor_index[j])
    v_n, n0, q0, r_25 = (
        float(a[mi]) for a in (m.nominal_voltage, m.no_load_speed, m.stall_torque, m.terminal_resistance)
    )
    k_e, k_t = v_n / n0, q0 * r_25 / v_n  # the datasheet's constants
    # the winding resistance the engine says it solved the move at: R_25 for a single move, warmer with a dwell
    r_m = float(res.ratings.winding_resistance[j])
    if move.dwell is None and move.winding_temperature is None:
        assert r_m == r_25
    i_m = float(m.rotor_inertia[mi])
    if res.pair_index[j] >= 0:
        i_m += float(cat.pairs.inertia[res.pair_index[j]])
    g = float(res.gear_ratio[j])
    inertia = i_m + move.load_inertia / g**2
    rho = float(res.rho[j])
    assert res.series_resistance[j] == pytest.approx(rho * r_m, rel=1e-12)
    r_tot = r_m * (1.0 + rho)
    sim = simulate(float(res.voltage[j]), r_tot, r_m, k_e, k_t, inertia, g, move.distance, move.load_inertia)
    assert sim.distance == pytest.approx(move.distance, rel=1e-9)
    # a gearhead's RMS output torque over the cycle (the move, then the dwell at rest)
    period = move.move_time + (move.dwell or 0.0)
    want = math.sqrt(sim.gear_square / period) if res.pair_index[j] >= 0 else 0.0
    assert res.gearhead_rms_torque[j] == pytest.approx(want, rel=RTOL)
    assert sim.stop_time == pytest.approx(move.move_time, rel=RTOL)
    assert sim.peak_current == pytest.approx(res.peak_current[j], rel=RTOL)
    assert sim.peak_speed == pytest.approx(res.peak_speed[j], rel=RTOL)
    # the gear transmits the load's share of the motor torque (its inertia over the total at the motor shaft)
    load_share = (move.load_inertia / g**2) / inertia
    assert g * k_t * sim.peak_current * load_share == pytest.approx(res.peak_torque[j], rel=RTOL)
    duty = 1.0 if move.dwell is None else move.move_time / (move.move_time + move.dwell)
    assert sim.motor_energy / move.move_time * duty == pytest.approx(res.motor_dissipation_avg[j], rel=RTOL)
    if move.dwell is not None and move.winding_temperature is None:
        # warm: the ODE's own heat at that resistance, I^2 R(T) over the cycle through R_th,wh + R_th,ha, heats
        # the winding to the temperature whose resistance it is (to the iteration's tolerance), or beyond the
        # max winding temperature where the engine stops at it
        rth = float(m.thermal_resistance_winding_housing[mi]) + float(m.thermal_resistance_housing_ambient[mi])
        t_solved = thermal.T_REF + (r_m / r_25 - 1.0) / thermal.ALPHA_CU
        t_heat = move.ambient + sim.motor_energy / (move.move_time + move.dwell) * rth
        t_max = float(m.max_winding_temperature[mi])
        if t_solved < t_max - 1e-9:
            assert abs(t_heat - t_solved) < 2.0 * ratings.WINDING_XTOL, (t_heat, t_solved)
        else:
            assert t_heat >= t_max - 2.0 * ratings.WINDING_XTOL
    check_min_move_time(res, j, move, cat, (r_tot, r_m, k_e, k_t, inertia, g))


def check_min_move_time(res: EngineResult, j: int, move: MoveSpec, cat, motor: tuple) -> None:
    """``min_move_time`` is the shortest move within every limit: re-planned in that time (same ratio and
    series resistor), the ODE driven at the engine's voltage lands at rest in exactly that time, no limit is
    exceeded, and one is met exactly (every limit's value rises with the voltage, so a shorter move breaks it).
    With a dwell the winding is at that cycle's own temperature: found here from the ODE's heat (the move's
    copper loss over the cycle through ``R_th,wh + R_th,ha``, at most the max winding temperature), iterated."""
    r_tot, r_m, k_e, k_t, inertia, g = motor
    t_min = float(res.min_move_time[j])
    assert 0.0 < t_min <= move.move_time * (1.0 + 1e-9) or not res.feasible[j]
    mi = int(res.motor_index[j])
    r_25 = float(cat.motors.terminal_resistance[mi])
    t_w = thermal.T_REF + (r_m / r_25 - 1.0) / thermal.ALPHA_CU  # from the move in T_s's winding
    r_e = r_tot - r_m  # the series resistor's ohms
    warm = move.dwell is not None and move.winding_temperature is None
    rth = float(cat.motors.thermal_resistance_winding_housing[mi]) + float(
        cat.motors.thermal_resistance_housing_ambient[mi])
    for _ in range(40 if warm else 1):
        r_w = r_25 * (1.0 + thermal.ALPHA_CU * (t_w - thermal.T_REF))
        fixed = dataclasses.replace(
            move, move_time=t_min, ratio_min=g, ratio_max=g, series_resistance="rho", series_value=r_e / r_w,
            winding_temperature=t_w,
        )
        again = evaluate(fixed, cat)
        u = float(again.voltage[j])
        fast = simulate(u, r_w + r_e, r_w, k_e, k_t, inertia, g, move.distance)
        if not warm:
            break
        t_heat = min(move.ambient + fast.motor_energy / (t_min + move.dwell) * rth,
                     float(cat.motors.max_winding_temperature[mi]))  # fmt: skip
        if abs(t_heat - t_w) < 1e-7:
            break
        t_w = t_heat
    else:
        raise AssertionError(f"the ODE's winding temperature did not settle: {t_w} K, {t_heat} K")
    assert fast.stop_time == pytest.approx(t_min, rel=RTOL)
    duty = 1.0 if move.dwell is None else t_min / (t_min + move.dwell)
    p_move = fast.motor_energy / t_min
    tau_w = float(cat.motors.thermal_time_constant_winding[mi])
    r_wh = float(cat.motors.thermal_resistance_winding_housing[mi])
    r_ha = float(cat.motors.thermal_resistance_housing_ambient[mi])
    winding_rise = (
        p_move * r_wh * -math.expm1(-t_min / tau_w)
        if move.dwell is None
        else p_move * (1 - duty) * r_wh * -math.expm1(-t_min / tau_w) + p_move * duty * (r_wh + r_ha)
    )
    v_nominal = (1.0 + float(again.rho[j])) * float(cat.motors.nominal_voltage[mi])
    usage = [  # (the limits at that winding: the dissipation's is I_cont^2 R)
        u / float(again.voltage_limit[j]),
        fast.peak_current / float(again.current_limit[j]),
        fast.peak_speed / float(again.speed_limit[j]),
        g * k_t * fast.peak_current * (move.load_inertia / g**2) / inertia / float(again.torque_limit[j]),
        p_move * duty / float(again.dissipation_limit[j]),
        winding_rise / float(again.winding_rise_limit[j]) if math.isfinite(again.winding_rise_limit[j]) else 0.0,
        u / v_nominal if not math.isfinite(again.winding_rise_limit[j]) else 0.0,  # the overdrive rule
    ]
    # (with a dwell the engine's fixed point stops within 0.01 K: its shortest move within about 1e-5)
    assert max(usage) == pytest.approx(1.0, rel=1e-4 if warm else RTOL), usage


PAIRS = (
    {"motor_index": 0, "ratio": 3.5, "inertia": 9.1e-7, "max_intermittent_torque": 20.0},
    {"motor_index": 0, "ratio": 12.0, "inertia": 5.0e-7, "max_intermittent_torque": 20.0},
    {"motor_index": 2, "ratio": 4.0, "inertia": 1.0e-5, "max_intermittent_torque": 60.0},
)


def _cat():
    return make_catalog(MAXON_ROWS, PAIRS)


def _pick(res: EngineResult) -> list[int]:
    """Two candidates of each coupling kind: the first and the last of its block."""
    out = []
    for code in range(len(COUPLINGS)):
        idx = np.flatnonzero(res.coupling == code)
        out += sorted({int(idx[0]), int(idx[-1])})
    return out


@pytest.mark.parametrize("objective", OBJECTIVES)
def test_ode_matches_engine_each_objective(objective: str) -> None:
    cat = _cat()
    move = MoveSpec(load_inertia=1.2e-4, distance=math.pi / 2, move_time=0.06, objective=objective, dwell=0.14)
    res = evaluate(move, cat)
    for j in _pick(res):
        check_candidate(res, j, move, cat)


@pytest.mark.parametrize(("mode", "value", "vmax"), [("rho", 0.7, None), ("ohm", 2.0, 48.0), ("auto", 0.0, None)])
def test_ode_matches_engine_with_series_resistance(mode: str, value: float, vmax: float | None) -> None:
    cat = _cat()
    # a long move of a large load: large tau_s, where series resistance pays
    move = MoveSpec(
        load_inertia=0.1,
        distance=50.0,
        move_time=1.0,
        series_resistance=mode,
        series_value=value,
        voltage_max=vmax,
        objective="average",
    )
    res = evaluate(move, cat)
    picks = _pick(res)
    if mode == "auto":
        picks = [int(j) for j in np.flatnonzero(res.rho > 0)][:4]
        assert picks, "the auto case should need series resistance for some candidate"
    for j in picks:
        check_candidate(res, j, move, cat)


def test_ode_voltage_clipped_free_gear() -> None:
    """Peak / average optimum clipped to the voltage limit: the candidate runs exactly at k = 1."""
    cat = make_catalog(MAXON_ROWS[:1])

    def k_rated(t: float) -> float:
        move = MoveSpec(load_inertia=1.2e-4, distance=math.pi / 2, move_time=t, kinds=("gear",))
        return float(evaluate(move, cat).voltage_fraction[0]) - 1.0

    # the shortest time the motor can make the move in (rated-optimal ratio at exactly k = 1), plus 0.2 %
    t_star = brentq(k_rated, 1e-3, 1.0, rtol=1e-14)
    t_min = 1.002 * t_star
    assert k_rated(t_min) < 0.0
    for objective in ("peak", "average"):
        move = MoveSpec(
            load_inertia=1.2e-4, distance=math.pi / 2, move_time=t_min, kinds=("gear",), objective=objective
        )
        res = evaluate(move, cat)
        assert res.voltage_fraction[0] == pytest.approx(1.0, rel=1e-9)
        assert res.feasible[0]
        assert res.fit[0] > 1.0
        check_candidate(res, 0, move, cat)


@pytest.mark.parametrize("objective", ["rated", "time"])
@pytest.mark.parametrize("current_max", [1.0, 4.0])
def test_ode_min_move_time_within_the_current_limit(objective: str, current_max: float) -> None:
    """With a 48 V supply and a small drive the peak current, not the voltage, sets the shortest move: the
    ODE at the engine's voltage meets the current limit exactly (issue 8.1: min_move_time checked only the
    voltage and reported moves needing 10-50x the drive's current)."""
    cat = _cat()
    move = MoveSpec(
        load_inertia=1.2e-4,
        distance=math.pi / 2,
        move_time=0.3,
        objective=objective,
        voltage_max=48.0,
        current_max=current_max,
    )
    res = evaluate(move, cat)
    picks = [j for j in _pick(res) if res.reasons[j] & 0b11 == 0]
    bound_by_current = 0
    for j in picks:
        check_candidate(res, j, move, cat)
        again = evaluate(
            dataclasses.replace(
                move, move_time=float(res.min_move_time[j]), ratio_min=float(res.gear_ratio[j]),
                ratio_max=float(res.gear_ratio[j]),
            ),
            cat,
        )
        bound_by_current += again.peak_current[j] == pytest.approx(current_max, rel=1e-6)
    assert bound_by_current >= 2
