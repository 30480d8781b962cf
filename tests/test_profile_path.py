"""A prescribed profile's move sampled in time (:mod:`motorsel.core.moves.profile_path`, what ``explain`` draws)
against two references it does not share code with the engine's integrals through: the exact closed forms of
:func:`motorsel.core.moves.profile.evaluate` and the shaft-by-shaft grid of ``tests/test_motion_profiles._direct``
(written from the physics in the test), on random lossy axes (self-locking screws, loads of +-60 N, damping).

Peaks are sampled at the profile's corners exactly (both sides of each acceleration jump): to the rounding (an
s-curve's voltage, which can peak between two corners, to the grid).  The
integrals by the trapezoidal rule over 20,001 samples: RMS torque, copper loss and drawn energy to 1e-7 (the
s-curve's torque is quadratic between corners: the rule's error is ~1e-8 there).
"""

from __future__ import annotations

import numpy as np
import pytest
from test_motion_profiles import _axes, _direct

from motorsel.core.motor import LinearMotor
from motorsel.core.moves.profile import Profile, evaluate, kinematics
from motorsel.core.moves.profile_path import sample, sample_times
from motorsel.core.transmission import Chain

PROFILES = [Profile("trapezoid", 1.0 / 3.0), Profile("triangle"), Profile("trapezoid", 0.1),
            Profile("s-curve", 1.0 / 3.0, 0.5)]  # fmt: skip
N = 16


@pytest.fixture(scope="module")
def axes():
    return _axes(N, seed=5)


def _one(motor: LinearMotor, chain: Chain, i: int) -> tuple[LinearMotor, Chain]:
    m = LinearMotor(*(np.asarray(getattr(motor, k))[i : i + 1] for k in LinearMotor.__dataclass_fields__))
    c = Chain(*(np.asarray(getattr(chain, k))[:, i : i + 1] for k in Chain.__dataclass_fields__))
    return m, c


@pytest.mark.parametrize("prof", PROFILES, ids=lambda p: f"{p.kind}-{p.fraction:.2f}")
def test_sampled_move_is_the_profiles(axes, prof: Profile) -> None:
    motor, chain, p = axes
    for i in range(N):
        m, c = _one(motor, chain, i)
        ts, x = float(p["ts"][i]), float(p["dist"][i])
        path = sample(prof, m, c, x, ts, sample_times(prof, ts, 20001))
        exact = evaluate(prof, m, c, x, ts)
        ref = _direct(prof, p, i, n_grid=20001)
        pw = path.voltage * path.current

        def integral(y: np.ndarray, t: np.ndarray = path.time) -> float:
            return float(np.trapezoid(y, t))

        # peaks: at the corners, exactly (an s-curve's voltage can peak between two: to the grid, 1e-8)
        assert np.max(np.abs(path.torque)) == pytest.approx(float(exact.peak_torque[0]), rel=1e-12)
        u_tol = 1e-7 if prof.kind == "s-curve" else 1e-12
        assert np.max(np.abs(path.voltage)) == pytest.approx(float(exact.peak_voltage[0]), rel=u_tol)
        assert np.max(path.speed) == pytest.approx(float(exact.peak_speed[0]), rel=1e-12)
        assert np.max(np.abs(path.torque)) == pytest.approx(ref["peak"], rel=1e-9)
        assert np.max(np.abs(path.voltage)) == pytest.approx(ref["peak_u"], rel=max(u_tol, 1e-9))
        # integrals
        rms = np.sqrt(integral(path.torque**2) / ts)
        assert rms == pytest.approx(float(exact.rms_torque[0]), rel=1e-7)
        assert rms == pytest.approx(ref["rms"], rel=1e-6)
        res = float(m.resistance[0])
        assert res * integral(path.current**2) == pytest.approx(float(exact.copper_loss[0]), rel=1e-7)
        assert integral(np.maximum(pw, 0.0)) == pytest.approx(float(exact.energy_drawn[0]), rel=1e-6, abs=1e-12)
        # the motion: at rest at the distance at T_s, the load's travel times the chain's ratio at the motor
        n_total = float(np.prod(c.ratio[:, 0]))
        assert path.load_position[-1] == pytest.approx(x, rel=1e-12) and path.speed[-1] == pytest.approx(0.0, abs=1e-9)
        np.testing.assert_allclose(path.angle, path.load_position * n_total, rtol=1e-15)
        # the split: the inertia part is J_eff a (zero where the profile cruises), the rest the running torque
        cruise = (path.time > path.accel_end * (1 + 1e-9)) & (path.time < path.decel_start * (1 - 1e-9))
        if prof.kind != "triangle":
            assert np.all(np.abs(path.inertia_torque[cruise]) <= 1e-12 * np.max(np.abs(path.torque)))
        scale = float(np.max(np.abs(path.torque)))
        np.testing.assert_allclose(path.inertia_torque + path.load_torque, path.torque, rtol=0, atol=1e-14 * scale)


def test_corners_are_sampled_on_both_sides(axes) -> None:
    """A trapezoid's acceleration jumps at its corners: each corner is sampled twice, the value just before the
    jump and just after, so the sampled torque steps there instead of ramping over a sample interval."""
    motor, chain, _ = axes
    m, c = _one(motor, chain, 0)
    prof = Profile("trapezoid", 1.0 / 3.0)
    n_total = float(np.prod(c.ratio[:, 0]))
    seg = prof.segments()
    grid = np.linspace(0.01, 5.0, 2000)  # move times where corner / T_s rounds below the profile's own fraction
    odd = [float(x) for x in grid if any((f * x) / x < f for f in seg["t0"][1:])]
    assert len(odd) >= 3
    for ts in (*odd[:3], 2.9):
        t = sample_times(prof, ts, 11)
        path = sample(prof, m, c, 1.0, ts, t)
        corners = np.unique(t[1:][t[1:] == t[:-1]])
        inner = corners[(corners > 0.0) & (corners < ts)]
        assert inner.size == 2
        for corner in inner:
            k = np.flatnonzero(t == corner)
            _, _, a = kinematics(prof, np.array([corner * (1 - 1e-6), corner * (1 + 1e-6)]), ts, 1.0)
            assert a[0] != a[1]  # (a jump there)
            assert path.acceleration[k[0]] == pytest.approx(a[0] * n_total, rel=1e-9)
            assert path.acceleration[k[-1]] == pytest.approx(a[1] * n_total, rel=1e-9)
