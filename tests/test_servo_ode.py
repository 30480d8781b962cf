"""The servo drive's move (current limit + voltage limit) against an independent integration of the drive law.

The random axes of ``test_axes_ode`` (gearhead and screw with losses, self-locking screws, weights lifted and
lowered, viscous damping) are solved with a servo drive whose current limit is 5-60 % of the peak current the
voltage drive's move draws, so the limit binds.  Each solved candidate is integrated by
``tests/reference/servo_ode.py`` (the drive law ``i = clip((+-k V_n - k_e w) / R, -I_max, I_max)`` written
from its definition, DOP853 with events at every clamp edge and regime change) with the solver's voltage
scale and switch instant: it must come to rest at the distance in ``T_s``, with the peak speed, energies,
copper loss, gear torque and the time at the current limit agreeing to 1e-6 relative (achieved: ~1e-10), and
its current never beyond the limit.  Candidates the solver marks ``CLAMP`` (no voltage makes the move with
that current) are checked against the integration too: the fastest move at the current limit alone (the
switch instant found by bisection on where the integrated move stops) takes longer than ``T_s``.
"""

from __future__ import annotations

import numpy as np
import pytest
from reference.axis_ode import Axis
from reference.servo_ode import simulate
from test_axes_ode import SCENARIOS, _random_axes, _scenarios, axis_of, motor_chain

from motorsel.core.moves import bangbang
from motorsel.core.moves.bangbang import CLAMP, JAM, solve

RTOL = 1e-6
N_RANDOM = 120


def _servo(p: dict[str, np.ndarray], lo: float, hi: float, seed: int = 7):
    motor, chain = motor_chain(p)
    volt = solve(motor, chain, p["dist"], p["ts"], k_max=np.inf)
    rng = np.random.default_rng(seed)
    i_max = volt.peak_current * rng.uniform(lo, hi, p["V"].size)
    return volt, solve(motor, chain, p["dist"], p["ts"], k_max=np.inf, current_max=i_max), i_max


def _errors(p, i, res, i_max) -> dict[str, float]:
    sim = simulate(axis_of(p, i), float(res.k[i]), float(i_max[i]), float(res.switch_time[i]), 3.0 * float(p["ts"][i]))
    drawn = float(res.energy_drawn[i])
    assert sim.peak_current <= i_max[i] * (1.0 + 1e-12)
    return {
        "stop time": sim.stop_time / p["ts"][i] - 1.0,
        "distance": sim.distance / p["dist"][i] - 1.0,
        "peak speed": sim.peak_speed / res.peak_speed[i] - 1.0,
        "peak current": sim.peak_current / res.peak_current[i] - 1.0,
        "energy drawn": (sim.energy_drawn - drawn) / drawn,
        "energy returned": (sim.energy_returned - res.energy_returned[i]) / drawn,
        "copper loss": sim.copper_loss / res.copper_loss[i] - 1.0,
        "gear torque": sim.peak_stage_torque[0] / res.peak_stage_torque[0, i] - 1.0,
        "mechanism force": sim.peak_stage_torque[1] / res.peak_stage_torque[1, i] - 1.0,
        # int T_0^2 dt: the gearhead's output torque squared over the move (its RMS over a cycle)
        "gear torque squared": sim.stage0_square / res.stage_torque_square[0, i] - 1.0,
        "time at the limit": (sim.clamped_time - res.clamped_time[i]) / p["ts"][i],
    }


def test_random_servo_axes_match_the_drive_law() -> None:
    p = _random_axes(N_RANDOM)
    volt, res, i_max = _servo(p, 0.05, 0.6)
    solved = np.flatnonzero(res.reasons == 0)
    assert solved.size >= 0.7 * N_RANDOM, np.unique(res.reasons, return_counts=True)
    # the limit binds: the move is at it for a while and needs more voltage than the voltage drive's
    assert np.all(res.clamped_time[solved] > 0.0)
    assert np.all(res.k[solved] >= volt.k[solved] * (1.0 - 1e-12))
    assert np.mean(res.k[solved] / volt.k[solved]) > 1.02 and np.max(res.k[solved] / volt.k[solved]) > 1.2
    worst: dict[str, float] = {}
    for i in solved:
        for key, val in _errors(p, int(i), res, i_max).items():
            worst[key] = max(worst.get(key, 0.0), abs(float(val)))
    assert all(v < RTOL for v in worst.values()), worst


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_named_scenarios_with_a_servo_drive(name: str) -> None:
    p = _scenarios()
    i = list(SCENARIOS).index(name)
    _volt, res, i_max = _servo(p, 0.5, 0.5)
    if res.reasons[i] & CLAMP:
        pytest.skip("the current limit cannot make this move (checked in test_clamp_is_truly_out_of_reach)")
    assert res.reasons[i] == 0
    errs = _errors(p, i, res, i_max)
    assert all(abs(v) < RTOL for v in errs.values()), errs


def _fastest_at_the_limit(ax: Axis, i_max: float, dist: float, t_hint: float) -> float:
    """The move time at the current limit alone (a voltage so high the clamp binds throughout): bisection on
    the switch instant until the integrated move stops at the distance."""
    k = 1e4
    lo, hi = 0.0, 4.0 * t_hint
    t_end = np.inf
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        sim = simulate(ax, k, i_max, mid, 40.0 * t_hint)
        if sim.distance > dist:
            hi, t_end = mid, sim.stop_time
        else:
            lo = mid
    return t_end


def test_clamp_is_truly_out_of_reach() -> None:
    p = _random_axes(N_RANDOM)
    _volt, res, i_max = _servo(p, 0.05, 0.6)
    out = np.flatnonzero((res.reasons & CLAMP) != 0)
    assert out.size >= 2
    for i in out[:3]:
        ax = axis_of(p, int(i))
        t_min = _fastest_at_the_limit(ax, float(i_max[i]), float(p["dist"][i]), float(p["ts"][i]))
        assert t_min > p["ts"][i]
        # and with that much time the solver makes it
        motor, chain = motor_chain({k: v[i : i + 1] for k, v in p.items()})
        again = solve(motor, chain, p["dist"][i], 1.01 * t_min, k_max=np.inf, current_max=i_max[i])
        assert again.reasons[0] == 0


@pytest.mark.parametrize("factor", [1.0 + 1e-9, 10.0, 1e9])
def test_a_limit_that_never_binds_is_the_voltage_drive(factor: float) -> None:
    """The paper's move as ``current_max -> infinity`` (and already for any limit above the voltage drive's
    peak current), to 1e-12 in every output (measured: 2e-15)."""
    p = _random_axes(N_RANDOM, seed=11)
    motor, chain = motor_chain(p)
    volt = solve(motor, chain, p["dist"], p["ts"], k_max=np.inf)
    res = solve(motor, chain, p["dist"], p["ts"], k_max=np.inf, current_max=volt.peak_current * factor)
    ok = volt.reasons == 0
    assert np.array_equal(res.reasons, volt.reasons)
    for key in ("k", "switch_time", "peak_speed", "peak_current", "energy_in", "energy_drawn", "copper_loss"):
        a, b = getattr(res, key)[ok], getattr(volt, key)[ok]
        assert np.all(np.abs(a - b) <= 1e-12 * np.maximum(np.abs(b), 1e-300)), key
    assert np.all(res.clamped_time[ok] <= 1e-12 * p["ts"][ok])


def test_fixed_route_and_general_iteration_agree() -> None:
    p = _random_axes(N_RANDOM, seed=3)
    motor, chain = motor_chain(p)
    volt = solve(motor, chain, p["dist"], p["ts"], k_max=np.inf)
    i_max = volt.peak_current * np.random.default_rng(5).uniform(0.05, 0.9, N_RANDOM)
    fast = solve(motor, chain, p["dist"], p["ts"], k_max=np.inf, current_max=i_max)
    try:
        bangbang.USE_FIXED = False
        slow = solve(motor, chain, p["dist"], p["ts"], k_max=np.inf, current_max=i_max)
    finally:
        bangbang.USE_FIXED = True
    assert np.array_equal(fast.reasons, slow.reasons)
    ok = fast.reasons == 0
    assert np.max(np.abs(fast.k[ok] / slow.k[ok] - 1.0)) < 1e-12
    # out of reach (the fixed route finds them by their floor after its first pass): the same floor, the checks'
    # headroom on the current limit, and a voltage that runs all of the move at the limit
    out = ((fast.reasons & CLAMP) != 0) & (slow.clamp_floor > 0.0)  # (floor 0: a limit that cannot even start it)
    assert out.sum() >= 5
    assert np.max(np.abs(fast.clamp_floor[out] / slow.clamp_floor[out] - 1.0)) < 1e-9
    assert np.all(fast.clamp_floor[out] > p["ts"][out])
    assert np.all(fast.clamped_time[out] == pytest.approx(fast.stop_time[out], rel=1e-9))


def test_a_limit_that_cannot_hold_or_start_the_load() -> None:
    """A weight whose static force needs more than ``k_t I_max`` at the motor: CLAMP, zeros, no warning."""
    p = _scenarios()
    motor, chain = motor_chain(p)
    res = solve(motor, chain, p["dist"], p["ts"], k_max=np.inf, current_max=1e-3)
    lifting = [i for i, name in enumerate(SCENARIOS) if "lowering" in name or "lifting" in name]
    not_jammed = [i for i in lifting if not res.reasons[i] & JAM]
    assert all(res.reasons[i] & CLAMP for i in not_jammed)
    assert np.all(np.isfinite(res.k))


def test_one_candidate_out_of_reach_alone() -> None:
    """Every candidate of a call refused before the solve (a limit below the static load): zeros, no error."""
    i = list(SCENARIOS).index("lifting 3 kg, self-locking lead screw")  # its static load needs far more than 1 mA
    p = {k: v[i : i + 1] for k, v in _scenarios().items()}
    motor, chain = motor_chain(p)
    res = solve(motor, chain, p["dist"], p["ts"], k_max=np.inf, current_max=1e-3)
    assert res.reasons[0] & CLAMP
    assert res.k[0] == 0.0 and res.accel_speed.shape[1] == 1
