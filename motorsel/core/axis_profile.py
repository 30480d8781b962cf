"""A prescribed motion profile in the real-axis engine, in place of the time-optimal move.

With ``MoveSpec.profile`` set (``triangle``, ``trapezoid``, ``s-curve``), every candidate follows that profile
through its chain (:func:`motorsel.core.moves.profile.evaluate`: exact closed forms with the loads and the
direction-dependent losses) instead of the bang-bang move.  :func:`solve` returns, per candidate, the same
quantities a :class:`~motorsel.core.moves.bangbang.BangBangResult` gives the engine's checks
(:func:`motorsel.core.axis_checks.checks`): the voltage scale ``k`` is the peak terminal voltage over the
nominal one, so the supply check is "every point of the path inside the speed-torque envelope at the supply
voltage" (at the resistance given: the hot one where the caller passes it); the peak current, the peak
speed, the stage torques, the copper loss and the energies are the profile's; the holding current after the
move is the same static balance as the optimal move's.  A free gear takes the ratio that minimises the RMS
motor torque (:func:`motorsel.core.moves.profile_fit.rms_ratio`), a catalogue gearhead its own.

Pure: numpy and :mod:`motorsel.core` only; SI.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motorsel.core.load import holding_stage_torque, holding_torque
from motorsel.core.motor import LinearMotor
from motorsel.core.moves import bangbang, profile_fit
from motorsel.core.moves import profile as prof
from motorsel.core.numerics import FloatArray
from motorsel.core.spec import MoveSpec
from motorsel.core.transmission import Chain


def of(move: MoveSpec) -> prof.Profile | None:
    """The move's prescribed profile, or None for the optimal move."""
    if move.profile == "optimal":
        return None
    return prof.Profile(kind=move.profile, accel_fraction=move.accel_fraction, jerk_fraction=move.jerk_fraction)


@dataclass(frozen=True)
class ProfileMove:
    """The profile's move in the attributes :func:`motorsel.core.axis_checks.checks` reads (arrays ``(n,)``)."""

    k: FloatArray
    peak_current: FloatArray
    peak_speed: FloatArray
    copper_loss: FloatArray
    energy_returned: FloatArray
    energy_in: FloatArray
    energy_drawn: FloatArray
    holding_current: FloatArray
    holding_torque: FloatArray
    clamped_time: FloatArray
    clamp_floor: FloatArray
    peak_stage_torque: FloatArray
    stage_torque_square: FloatArray
    holding_stage_torque: FloatArray
    rms_torque: FloatArray
    reasons: np.ndarray
    result: prof.ProfileResult


def solve(p: prof.Profile, motor: LinearMotor, chain: Chain, distance: float, move_time, hold, static_friction,
          ) -> ProfileMove:  # fmt: skip
    """The profile's move for every candidate (``motor``, ``chain`` as for :func:`bangbang.solve`)."""
    r = prof.evaluate(p, motor, chain, distance, move_time)
    n = r.peak_speed.shape[0]
    v_n = np.broadcast_to(motor.nominal_voltage, (n,))
    bad = (r.reasons & prof.BAD_INPUT) != 0
    nn = chain.cumulative_ratio()
    eb = np.prod(np.maximum(np.broadcast_to(chain.back_efficiency, nn.shape), 0.0), axis=0)
    fric = np.broadcast_to(motor.friction, (n,))
    with np.errstate(invalid="ignore", divide="ignore"):
        th = holding_torque(np.broadcast_to(hold, (n,)), np.broadcast_to(static_friction, (n,)), nn[-1], eb, fric)
        hc = th / np.broadcast_to(motor.torque_constant, (n,))
        hold_st = holding_stage_torque(np.broadcast_to(hold, (n,)), np.broadcast_to(static_friction, (n,)), nn,
                                       np.broadcast_to(chain.back_efficiency, nn.shape))  # fmt: skip
    zero = np.zeros(n)
    return ProfileMove(
        k=np.where(bad, 0.0, r.peak_voltage / v_n),
        peak_current=r.peak_current,
        peak_speed=r.peak_speed,
        copper_loss=r.copper_loss,
        energy_returned=r.energy_returned,
        energy_in=r.energy_in,
        energy_drawn=r.energy_drawn,
        holding_current=np.where(np.isfinite(hc), hc, 0.0),
        holding_torque=np.where(np.isfinite(th), th, 0.0),
        clamped_time=zero,
        clamp_floor=zero,
        peak_stage_torque=r.peak_stage_torque,
        stage_torque_square=r.rms_stage_torque**2 * np.broadcast_to(move_time, (n,)),
        holding_stage_torque=np.where(np.isfinite(hold_st), hold_st, 0.0),
        rms_torque=r.rms_torque,
        reasons=np.where(bad, bangbang.BAD_INPUT, 0).astype(np.int64),
        result=r,
    )


def free_ratio(p: prof.Profile, motor: LinearMotor, chain: Chain, distance: float, move_time: float,
               ratio_min: float, ratio_max: float) -> FloatArray:  # fmt: skip
    """The free gear's ratio: the least RMS motor torque over ``[ratio_min, ratio_max]`` (``chain``'s first
    stage is the free gear)."""
    return profile_fit.rms_ratio(p, motor, chain, distance, move_time, ratio_min, ratio_max)


__all__ = ["ProfileMove", "free_ratio", "of", "solve"]
