"""The solved loaded move as functions of time (``core/moves/trajectory.py``) against an independent integration.

The same axes as ``test_axes_ode.py`` (a seeded random set and the named scenarios: lowering, overrunning,
friction above gravity, self-locking, viscous).  For each, the solver's voltage scale and switch instant drive
``solve_ivp`` (DOP853) on the piecewise ODE of ``tests/reference/axis_ode.py`` (the regime from the sign of
each stage's transmitted torque, written from the equations); the sampled speed, angle and current must
agree with the integration at every sample, and the split of the motor torque into inertia and load parts
must agree with the reference's torques at zero acceleration in the instantaneous regime.  The sampled move
must start and end at rest, peak at the solver's peak speed and current, and its speed integrate (trapezoid)
to the distance; the phase averages are checked against the trapezoid of the samples, and the running
torque line against the reference propagated at zero acceleration.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from engine_helpers import MAXON_ROWS, make_catalog
from reference.axis_ode import Axis, _torques, state
from scipy.integrate import solve_ivp
from test_axes_ode import _random_axes, _scenarios, _solve

from motorsel.core.engine import AxisSpec, MoveSpec, evaluate, resistance_factor
from motorsel.core.engine_axis import solved_moves
from motorsel.core.load import gravity_force
from motorsel.core.moves.bangbang import JAM
from motorsel.core.moves.trajectory import phase_means, running_torque, sample, sample_times
from motorsel.core.transmission import Chain

N_RANDOM = 24


def _axis(p: dict[str, np.ndarray], i: int) -> Axis:
    return Axis(p["Q"][i], p["N"][i], p["R"][i], p["V"][i], p["J0"][i], p["Tf"][i], [p["G"][i], p["nm"][i]],
                [p["eg"][i], p["em"][i]], [p["ebg"][i], p["ebm"][i]], [p["J1"][i], p["m"][i]], [0.0, p["F"][i]],
                [0.0, p["c"][i]])  # fmt: skip


def _cases():
    out = []
    for name, p in (("random", _random_axes(N_RANDOM, seed=7)), ("scenario", _scenarios())):
        res = _solve(p)
        for i in range(p["V"].size):
            if res.reasons[i] & JAM:
                continue
            out.append((name, i, p, res))
    return out


CASES = _cases()


def _kt(p, i) -> float:
    return float(p["Q"][i] * p["R"][i] / p["V"][i])


def _ode(ax: Axis, k: float, t_switch: float, t_stop: float):
    """Dense solutions of the two phases: +k V_n on [0, t_switch], -k V_n on [t_switch, t_stop]."""
    u = k * ax.nominal_voltage
    w_scale = k * ax.no_load_speed

    def rhs(uu):
        return lambda _t, y: [y[1], state(ax, uu, max(y[1], 0.0))[0]]

    kw = {"method": "DOP853", "rtol": 1e-11, "dense_output": True}
    acc = solve_ivp(rhs(u), (0.0, t_switch), [0.0, 0.0], atol=[1e-14 * w_scale * t_stop, 1e-14 * w_scale], **kw)
    brk = solve_ivp(rhs(-u), (t_switch, t_stop), acc.y[:, -1], atol=[1e-14 * w_scale * t_stop, 1e-14 * w_scale],
                    **kw)  # fmt: skip
    return acc, brk, u


@pytest.mark.parametrize(("kind", "i"), [(c[0], c[1]) for c in CASES])
def test_sampled_move_is_the_integrated_ode(kind: str, i: int) -> None:
    _, _, p, res = next(c for c in CASES if c[0] == kind and c[1] == i)
    ax = _axis(p, i)
    kt = _kt(p, i)
    ts, w_s = float(res.stop_time[i]), float(res.peak_speed[i])
    t, braking = sample_times(res, i, 301)
    tr = sample(res, i, t, kt, braking)
    acc, brk, u = _ode(ax, float(res.k[i]), float(res.switch_time[i]), ts)
    ode = np.where(braking, brk.sol(np.maximum(t, brk.t[0])), acc.sol(np.minimum(t, acc.t[-1])))
    assert np.max(np.abs(ode[1] - tr.speed)) < 1e-7 * w_s
    x_motor = p["dist"][i] * p["G"][i] * p["nm"][i]
    assert np.max(np.abs(ode[0] - tr.angle)) < 1e-7 * x_motor
    ke = ax.nominal_voltage / ax.no_load_speed
    i_ode = (np.where(braking, -u, u) - ke * ode[1]) / ax.resistance
    assert np.max(np.abs(i_ode - tr.current)) < 1e-7 * float(res.peak_current[i])
    # the load part of the torque: the reference's motor torque at zero acceleration in the instantaneous regime
    # (away from the regime switches, where a stage transmits nothing and the split jumps)
    bounds = np.concatenate([res.accel_time[:, i], res.brake_time[:, i]])
    for n in range(0, t.size, 7):
        if np.any(np.abs(t[n] - bounds) <= 1e-12 * ts):
            continue
        uu = -u if braking[n] else u
        _, _, fwd = state(ax, uu, max(float(tr.speed[n]), 0.0))
        want = _torques(ax, 0.0, max(float(tr.speed[n]), 0.0), fwd)[0]
        assert abs(tr.load_torque[n] - want) < 1e-9 * float(np.max(np.abs(tr.torque))), n


@pytest.mark.parametrize(("kind", "i"), [(c[0], c[1]) for c in CASES])
def test_sampled_move_ends_at_rest_at_the_distance(kind: str, i: int) -> None:
    _, _, p, res = next(c for c in CASES if c[0] == kind and c[1] == i)
    kt = _kt(p, i)
    ts, w_s = float(res.stop_time[i]), float(res.peak_speed[i])
    assert ts == pytest.approx(p["ts"][i], rel=1e-12)
    t, braking = sample_times(res, i, 4001)
    tr = sample(res, i, t, kt, braking)
    assert t[0] == 0.0 and t[-1] == ts
    assert tr.speed[0] == 0.0 and abs(tr.speed[-1]) < 1e-10 * w_s
    assert np.max(tr.speed) == pytest.approx(w_s, rel=1e-12)
    assert np.max(np.abs(tr.current)) == pytest.approx(float(res.peak_current[i]), rel=1e-12)
    x_motor = p["dist"][i] * p["G"][i] * p["nm"][i]
    assert tr.angle[-1] == pytest.approx(x_motor, rel=1e-10)
    assert np.trapezoid(tr.speed, tr.time) == pytest.approx(x_motor, rel=1e-5)
    # the switch instant is held twice: the accelerating current, then the braking one
    k = int(np.flatnonzero(braking)[0])
    assert t[k - 1] == t[k] == res.switch_time[i]
    assert tr.current[k - 1] == pytest.approx(res.accel_current[-1, i], abs=1e-12 * res.peak_current[i])
    assert tr.current[k] == pytest.approx(-res.peak_current[i], rel=1e-12)
    # the phase averages in closed form against the trapezoid of the samples
    pm = phase_means(res, i, kt)
    scale = float(np.max(np.abs(tr.torque)))
    for name, late in (("accelerate", False), ("brake", True)):
        m = braking == late
        dur = t[m][-1] - t[m][0]
        assert pm[name]["duration"] == pytest.approx(dur, rel=1e-12)
        fine = np.linspace(t[m][0], t[m][-1], 20001)
        ph = sample(res, i, fine, kt, np.full(fine.size, late))
        for key in ("torque", "inertia_torque", "load_torque"):
            avg = np.trapezoid(getattr(ph, key), fine) / dur
            assert abs(pm[name][key] - avg) < 1e-6 * scale, (name, key)
    assert pm["accelerate"]["angle"] + pm["brake"]["angle"] == pytest.approx(x_motor, rel=1e-10)


def test_running_torque_is_the_reference_at_zero_acceleration() -> None:
    p = _scenarios()
    n = p["V"].size
    z = np.zeros(n)
    chain = Chain(np.stack([p["G"], p["nm"]]), np.stack([p["eg"], p["em"]]), np.stack([p["ebg"], p["ebm"]]),
                  np.stack([p["J1"], p["m"]]), np.stack([z, p["F"]]), np.stack([z, p["c"]]))  # fmt: skip
    for i in range(n):
        ax = _axis(p, i)
        one = Chain(*(getattr(chain, f)[:, i : i + 1] for f in ("ratio", "efficiency", "back_efficiency", "inertia",
                                                                 "torque", "viscous")))  # fmt: skip
        speeds = np.linspace(0.0, 2.0 * ax.no_load_speed, 9)
        mine = running_torque(one, speeds, ax.motor_friction)
        for w, got in zip(speeds, mine, strict=True):
            # the regime whose transmitted torques at zero acceleration have the signs it assumes
            want = None
            for fwd in itertools.product((True, False), repeat=2):
                t0, outs = _torques(ax, 0.0, float(w), fwd)
                if all((o >= 0.0) == f for o, f in zip(outs, fwd, strict=True)):
                    want = t0
                    break
            assert want is not None
            assert got == pytest.approx(want, rel=1e-13, abs=1e-15)


def test_solved_moves_are_the_engines() -> None:
    """``engine_axis.solved_moves`` re-solves what ``evaluate`` solved: per direction the voltage and peak
    current the engine reports (the worse of both for direction = "both", each in ``axis.directions``)."""
    pairs = ({"motor_index": 0, "ratio": 3.5, "inertia": 9.1e-7, "efficiency": 0.9, "max_intermittent_torque": 20.0},)
    cat = make_catalog(MAXON_ROWS, pairs)
    ax = AxisSpec(mechanism="ball_screw", r_eff=0.005 / (2 * math.pi), mass=3.0, mechanism_inertia=2e-6,
                  mechanism_efficiency=0.9, mechanism_back_efficiency=0.8,
                  gravity=float(gravity_force(3.0, math.pi / 2)), direction="both")  # fmt: skip
    move = MoveSpec(load_inertia=0.0, distance=0.15, move_time=0.5, voltage_max=48.0, axis=ax, dwell=0.5)
    res = evaluate(move, cat)
    valid, moves = solved_moves(move, cat, res.gear_ratio, None, resistance_factor(res, cat))  # the warm winding
    assert valid.size == len(res) and set(moves) == {"up", "down"}
    v_n = cat.motors.nominal_voltage[res.motor_index[valid]]
    for d, sm in moves.items():
        r = sm.result
        np.testing.assert_array_equal(r.k * v_n, res.axis.directions[d]["voltage"][valid])
        np.testing.assert_array_equal(r.peak_current, res.axis.directions[d]["peak_current"][valid])
        assert np.all(r.stop_time == pytest.approx(0.5, rel=1e-12))
    worst = np.maximum(moves["up"].result.k, moves["down"].result.k) * v_n
    np.testing.assert_array_equal(worst, res.voltage[valid])
    assert np.all(moves["up"].result.k > moves["down"].result.k)  # lifting needs more than lowering
