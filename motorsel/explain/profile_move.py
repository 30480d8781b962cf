"""What ``explain`` shows of one move of a prescribed profile (``[profile] kind = ...``): the curves, the
speed-torque path and the numbers of :mod:`motorsel.explain.axis` for the move every candidate is made to
follow, sampled exactly from :mod:`motorsel.core.moves.profile_path` (no solve: the profile prescribes the
motion).  The same keys as the time-optimal move's (so the table, the pictures and the cycle read either), with
the profile's meaning: ``voltage`` is the largest terminal voltage the path needs (``voltage_scale`` over the
nominal), ``switch_time`` the start of the deceleration, ``accelerate`` / ``cruise`` / ``brake`` the
accelerating, constant speed and decelerating parts, and the speed-torque lines are the motor's at the supply
limit (the envelope every point of the path must stay under).  All SI.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from motorsel.core import axis_profile
from motorsel.core.cycle import Leg
from motorsel.core.engine_axis import SolvedMove
from motorsel.core.moves.profile_path import ProfilePath, sample, sample_times
from motorsel.core.spec import MoveSpec
from motorsel.explain.move_numbers import one_chain, result_numbers
from motorsel.explain.move_numbers import plane as speed_torque


def _part(path: ProfilePath, lo: float, hi: float, per_load: float) -> dict[str, float]:
    """Duration, motor angle, travel and the time means of the torque and its two parts over ``[lo, hi]``."""
    sel = (path.time >= lo) & (path.time <= hi)
    t = path.time[sel]
    dur = float(hi - lo)
    angle = float(np.interp(hi, path.time, path.angle) - np.interp(lo, path.time, path.angle))

    def mean(y: np.ndarray) -> float:
        return float(np.trapezoid(y[sel], t) / dur) if dur > 0 and t.size > 1 else 0.0

    tq, ji = mean(path.torque), mean(path.inertia_torque)
    return {"duration": dur, "angle": angle, "distance": angle / per_load, "torque": tq, "inertia_torque": ji,
            "load_torque": tq - ji}  # fmt: skip


def profile_direction(spec: MoveSpec, leg: Leg, sm: SolvedMove, u_limit: float, j: int,
                      samples: int) -> dict[str, dict[str, Any]]:  # fmt: skip
    """The curves and numbers of candidate ``j``'s move ``leg`` (solved as ``sm``) along the file's profile,
    with the supply limit ``u_limit`` [V] for its speed-torque lines."""
    prof = axis_profile.of(spec)
    assert prof is not None
    r, m = sm.result, sm.motor
    motor = type(m)(*(np.asarray(getattr(m, f))[j : j + 1] for f in m.__dataclass_fields__))
    chain = one_chain(sm.chain, j)
    per_load = float(np.prod(sm.chain.ratio[:, j]))  # motor rad per unit of load travel
    path = sample(prof, motor, chain, leg.distance, leg.move_time, sample_times(prof, leg.move_time, samples))
    braking = path.time > path.decel_start
    move = {
        "time": path.time,
        "braking": braking,
        "motor_speed": path.speed,
        "load_speed": path.load_speed,
        "position": path.load_position,
        "current": path.current,
        "torque": path.torque,
        "inertia_torque": path.inertia_torque,
        "load_torque": path.load_torque,
        "voltage": path.voltage,
        "supply_power": path.voltage * path.current,
        "switch_time": path.decel_start,
        "stop_time": leg.move_time,
        "accel_end": path.accel_end,
    }
    k_lim = u_limit / float(m.nominal_voltage[j])
    plane = speed_torque(sm, j, k_lim, u_limit, path.speed, path.torque,
                         max(k_lim * float(m.no_load_speed[j]), float(r.peak_speed[j])))  # fmt: skip
    v_n = float(m.nominal_voltage[j])
    numbers = {
        "profile": prof.kind,
        "voltage": float(r.k[j]) * v_n,
        "voltage_scale": float(r.k[j]),
        "switch_time": path.decel_start,
        "accel_end": path.accel_end,
        "stop_time": leg.move_time,
        **result_numbers(sm, j, per_load, plane),
        "accelerate": _part(path, 0.0, path.accel_end, per_load),
        "cruise": _part(path, path.accel_end, path.decel_start, per_load),
        "brake": _part(path, path.decel_start, leg.move_time, per_load),
    }
    return {"move": move, "speed_torque": plane, "numbers": numbers}


__all__ = ["profile_direction"]
