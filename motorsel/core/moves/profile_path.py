"""A prescribed profile's move of one candidate as functions of time (for ``explain``'s table and pictures).

Pure: numpy only; SI.  Nothing is solved: the profile prescribes the load's position, speed and acceleration
(:func:`motorsel.core.moves.profile.kinematics`), the chain's loss law gives the motor torque at every instant (each
stage forward where the torque it transmits is >= 0, back-driven below, as in
:mod:`motorsel.core.moves.profile`), and the winding gives the current ``i = T / k_t`` and the terminal voltage
``U = R i + k_e w`` at the resistance of the motor passed (the warm one where the engine solved it warm).  The
motor torque splits into the part that accelerates the inertia, ``J_eff a`` with ``J_eff`` the inertia reflected
through the stages' regimes of that instant, and the rest, which goes to the load's forces, the damping, the
chain's losses on them and the motor's friction (the split of :mod:`motorsel.core.moves.trajectory`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motorsel.core.motor import LinearMotor
from motorsel.core.moves.profile import Profile, kinematics
from motorsel.core.numerics import FloatArray
from motorsel.core.transmission import Chain


@dataclass(frozen=True)
class ProfilePath:
    """One candidate's prescribed move sampled at ``time`` (arrays of one shape, SI, at the motor shaft unless
    named for the load).

    Attributes
    ----------
    time : [s].  speed : [rad/s].  angle : [rad] from the start.  acceleration : [rad/s^2].
    torque : [N m] ``k_t i``.  inertia_torque, load_torque : [N m] its two parts (see the module docstring).
    current : [A].  voltage : [V] at the terminals.
    load_position, load_speed : [m, m/s] (or rad, rad/s) of the load.
    accel_end, decel_start : [s] the end of the accelerating part and the start of the decelerating one.
    """

    time: FloatArray
    speed: FloatArray
    angle: FloatArray
    acceleration: FloatArray
    torque: FloatArray
    inertia_torque: FloatArray
    load_torque: FloatArray
    current: FloatArray
    voltage: FloatArray
    load_position: FloatArray
    load_speed: FloatArray
    accel_end: float
    decel_start: float


def sample_times(profile: Profile, move_time: float, samples: int = 401) -> FloatArray:
    """``samples`` evenly spaced instants over ``[0, T_s]`` and every corner of the profile twice (the
    acceleration of a trapezoid jumps there: the value just before and just after), ascending."""
    seg = profile.segments()
    corners = np.concatenate([seg["t0"], [1.0]]) * move_time
    even = np.linspace(0.0, move_time, max(int(samples), 2))
    return np.sort(np.concatenate([even, corners, corners]))


def sample(profile: Profile, motor: LinearMotor, chain: Chain, distance: float, move_time: float,
           times: FloatArray) -> ProfilePath:  # fmt: skip
    """The move of the one candidate of ``motor`` (shape ``(1,)``) and ``chain`` (shape ``(S, 1)``) over
    ``distance`` in ``move_time`` at ``times`` (:func:`sample_times`: at a corner listed twice, the first value
    is the one before it)."""
    t = np.asarray(times, dtype=np.float64)
    x, v, a = kinematics(profile, t, move_time, distance)
    after = np.zeros(t.shape, dtype=bool)
    after[1:] = t[1:] == t[:-1]  # the second of a repeated instant: the value just after the corner
    before = np.roll(after, -1) & ~after  # the first of a pair: the value just before it
    if np.any(after):  # (the speed and position are continuous; only the acceleration jumps, so each side is
        # taken a hair away from the corner: t / T_s may not round back to the corner's own fraction)
        eps = 1e-9 * move_time
        a = np.where(before, kinematics(profile, np.maximum(t - eps, 0.0), move_time, distance)[2], a)
        a = np.where(after, kinematics(profile, np.minimum(t + eps, move_time), move_time, distance)[2], a)
    nn = np.cumprod(np.asarray(chain.ratio, dtype=np.float64)[:, 0])
    n_total = float(nn[-1])  # motor rad per unit of load travel
    w, acc = v * n_total, a * n_total
    torque, inertia = _law_split(motor, chain, nn, acc, w)
    kt = float(np.asarray(motor.torque_constant).reshape(-1)[0])
    ke = float(np.asarray(motor.nominal_voltage).reshape(-1)[0] / np.asarray(motor.no_load_speed).reshape(-1)[0])
    res = float(np.asarray(motor.resistance).reshape(-1)[0])
    cur = torque / kt
    f = profile.fraction
    return ProfilePath(
        time=t, speed=w, angle=x * n_total, acceleration=acc, torque=torque, inertia_torque=inertia,
        load_torque=torque - inertia, current=cur, voltage=res * cur + ke * w, load_position=x, load_speed=v,
        accel_end=f * move_time, decel_start=(1.0 - f) * move_time,
    )  # fmt: skip


def _law_split(motor: LinearMotor, chain: Chain, nn: FloatArray, a: FloatArray,
               w: FloatArray) -> tuple[FloatArray, FloatArray]:  # fmt: skip
    """Motor torque at motor acceleration ``a`` and speed ``w``, and its part ``J_eff a``: stage by stage from the
    load, each stage's regime from the sign of the torque it transmits (the law of
    :mod:`motorsel.core.moves.profile`), the inertia part carried through the same regimes."""

    def col(x: object, rows: int) -> FloatArray:
        return np.broadcast_to(np.asarray(x, dtype=np.float64).reshape(rows, -1)[:, :1], (rows, 1))[:, 0]

    st = nn.shape[0]
    jr, lr, cr = (col(getattr(chain, k), st) / d for k, d in (("inertia", nn * nn), ("torque", nn),
                                                                ("viscous", nn * nn)))  # fmt: skip
    gf = 1.0 / col(chain.efficiency, st)
    gb = col(chain.back_efficiency, st)
    d = jr[-1] * a + cr[-1] * w + lr[-1]
    dj = jr[-1] * a
    for j in range(st - 2, -1, -1):
        g = np.where(d >= 0.0, gf[j + 1], gb[j + 1])
        d = jr[j] * a + cr[j] * w + lr[j] + g * d
        dj = jr[j] * a + g * dj
    g0 = np.where(d >= 0.0, gf[0], gb[0])
    j0 = float(np.asarray(motor.inertia).reshape(-1)[0])
    friction = float(np.asarray(motor.friction).reshape(-1)[0])
    return j0 * a + friction + g0 * d, j0 * a + g0 * dj


__all__ = ["ProfilePath", "sample", "sample_times"]
