"""What the time-optimal move and a prescribed profile's move of one candidate share in ``explain``'s numbers
(:mod:`motorsel.explain.axis`, :mod:`motorsel.explain.profile_move`): the peaks, forces, energies and holding read
from the solve's result, and the one candidate's chain.  All SI.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from motorsel.core.engine_axis import SolvedMove
from motorsel.core.moves.trajectory import running_torque
from motorsel.core.transmission import Chain


def one_chain(chain: Chain, j: int) -> Chain:
    """Candidate ``j``'s chain alone (shape ``(S, 1)``)."""
    return Chain(*(getattr(chain, f)[:, j : j + 1] for f in ("ratio", "efficiency", "back_efficiency", "inertia",
                                                              "torque", "viscous")))  # fmt: skip


def plane(sm: SolvedMove, j: int, k: float, u: float, path_speed: np.ndarray, path_torque: np.ndarray,
          top: float) -> dict[str, Any]:  # fmt: skip
    """The speed-torque picture's data of candidate ``j``'s move ``sm``: its path, the motor's lines at the
    voltage scale ``k`` (``u`` [V]) up to the speed ``top`` (plus 5 %), the load line and the holding point."""
    m, r = sm.motor, sm.result
    q, damping = float(m.stall_torque[j]), float(m.damping[j])
    w = np.linspace(0.0, top * 1.05, 60)
    hold_sign = float(np.sign(np.broadcast_to(sm.forces.hold, r.k.shape)[j]))
    return {
        "path_speed": path_speed,
        "path_torque": path_torque,
        "line_speed": w,
        "line_torque_forward": k * q - damping * w,
        "line_torque_reverse": -k * q - damping * w,
        "load_line_torque": running_torque(one_chain(sm.chain, j), w, float(m.friction[j])),
        "applied_voltage": u,
        "holding_torque": hold_sign * float(r.holding_torque[j]),
    }


def result_numbers(sm: SolvedMove, j: int, per_load: float, plane: dict[str, Any]) -> dict[str, float]:
    """Peaks, load force, the running torque at the start, energies and holding of candidate ``j``'s move ``sm``
    (``plane``: its speed-torque dict, for the load line and the holding torque)."""
    r = sm.result
    return {
        "peak_motor_speed": float(r.peak_speed[j]),
        "peak_load_speed": float(r.peak_speed[j]) / per_load,
        "peak_current": float(r.peak_current[j]),
        "peak_gear_torque": float(r.peak_stage_torque[0, j]),
        "peak_force": float(r.peak_stage_torque[-1, j]),
        "load_force": float(np.broadcast_to(sm.forces.constant, r.k.shape)[j]),
        "running_torque_at_start": float(plane["load_line_torque"][0]),
        "energy_in": float(r.energy_in[j]),
        "energy_drawn": float(r.energy_drawn[j]),
        "energy_returned": float(r.energy_returned[j]),
        "copper_loss": float(r.copper_loss[j]),
        "holding_torque": plane["holding_torque"],
        "holding_current": float(r.holding_current[j]),
    }


__all__ = ["one_chain", "plane", "result_numbers"]
