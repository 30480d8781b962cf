"""What :func:`motorsel.explain.explain` shows for a real axis (``MoveSpec.axis``): the candidate's loaded move.

The move is the one the engine solved (:func:`motorsel.core.engine_axis.solved_moves` at the ratio
:func:`~motorsel.core.engine.evaluate` chose), sampled exactly from its segment table
(:mod:`motorsel.core.moves.trajectory`); each direction of the move (``up`` and ``down`` for
``direction = "both"``) is given at the motor shaft and in the axis's own units (travel [m] and speed [m/s]
of a linear load, angle [rad] of a rotary one), with the split of the motor torque into what accelerates the
inertia and what goes to the load's forces.  All SI.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from motorsel.core import engine as eng
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.cycle import legs
from motorsel.core.engine_axis import SolvedMove, solved_moves
from motorsel.core.moves import bangbang
from motorsel.core.moves.trajectory import phase_means, sample, sample_times
from motorsel.explain.cycle import cycle_parts
from motorsel.explain.move_numbers import plane as speed_torque
from motorsel.explain.move_numbers import result_numbers
from motorsel.explain.profile_move import profile_direction

AXIS_ASSUMPTIONS: tuple[str, ...] = (
    "The motor has a linear speed-torque line (ideal DC motor from the datasheet's stall torque, no-load speed, "
    "terminal resistance and nominal voltage; k_e = V_n / N_m_inf, k_t = Q_mo R_m / V_n), with Coulomb friction "
    "k_t I_0 from the no-load current where the datasheet gives it.",
    "The gearhead and the mechanism are rigid, with constant efficiencies: the forward one where the motor drives "
    "the load, the back one where the load drives the motor (braking the inertia, lowering a weight); a catalogue "
    "gearhead's one efficiency is used both ways; the ideal free gear is lossless.",
    "The load is its mass (or inertia), a constant force against the motion (process force, Coulomb friction, "
    "gravity along the incline) and viscous damping; at rest static friction equals the Coulomb value.",
    "The winding inductance is neglected (the current follows the voltage instantly).",
    "The drive applies full voltage +U until the reversal and -U after it (the time-optimal bang-bang move), "
    "so the axis ends at rest exactly at the target distance in exactly T_s; after the move the motor holds "
    "the load against gravity.",
    "With a dwell the move is solved at the winding resistance of the temperature the cycle's own heat gives it "
    "(the steady mean, at most the max winding temperature); thermal limits are steady-state averages over the "
    "cycle (moves and dwells, with the holding current's heat in each dwell).",
)

NOT_SHOWN = (
    "For a real axis explain shows the loaded move (pictures 1 and 2); the paper's unloaded analysis (other "
    "distances and times by Eqs. 51-52, the direct-drive optimum inertia, pictures 3-5) assumes a bare, "
    "lossless inertia and is not shown."
)

NOT_SHOWN_CYCLE = (
    "For a real axis explain shows the loaded moves (pictures 1 and 2) and the cycle (pictures 4 and 5); the paper's "
    "unloaded analysis (other distances and times by Eqs. 51-52, the direct-drive optimum inertia) assumes a bare, "
    "lossless inertia and is not shown."
)

PROFILE_ASSUMPTION = (
    "The axis follows the prescribed {kind} profile (docs/profiles.md): a current-controlled drive gives the torque "
    "the path needs at every instant, within the supply voltage and the current limit at every point of it; after "
    "the move the motor holds the load against gravity."
)

PROFILE_SHOWN = (
    "This move file prescribes the {kind} profile: the move shown is that one (what the motor must give along it), "
    "as ranked; the comparison below puts the time-optimal move of the same motor and gear beside it."
)

_LINEAR_UNITS = {"position": "m", "speed": "m/s", "force": "N"}
_ROTARY_UNITS = {"position": "rad", "speed": "rad/s", "force": "N*m"}


def _direction(sm: SolvedMove, j: int, samples: int) -> dict[str, dict[str, Any]]:
    """The curves and numbers of one direction of candidate ``j``'s move."""
    r, m = sm.result, sm.motor
    kt = float(m.torque_constant[j])
    v_n, n0 = float(m.nominal_voltage[j]), float(m.no_load_speed[j])
    k = float(r.k[j])
    u = k * v_n
    per_load = float(np.prod(sm.chain.ratio[:, j]))  # motor rad per unit of load travel
    times, braking = sample_times(r, j, samples)
    tr = sample(r, j, times, kt, braking)
    voltage = np.where(braking, -u, u)
    move = {
        "time": tr.time,
        "braking": braking,
        "motor_speed": tr.speed,
        "load_speed": tr.speed / per_load,
        "position": tr.angle / per_load,
        "current": tr.current,
        "torque": tr.torque,
        "inertia_torque": tr.inertia_torque,
        "load_torque": tr.load_torque,
        "voltage": voltage,
        "supply_power": voltage * tr.current,
        "switch_time": float(r.switch_time[j]),
        "stop_time": float(r.stop_time[j]),
    }
    plane = speed_torque(sm, j, k, u, tr.speed, tr.torque, max(k * n0, float(r.peak_speed[j])))
    pm = phase_means(r, j, kt)
    phases = {name: {**ph, "distance": ph["angle"] / per_load} for name, ph in pm.items()}
    numbers = {
        "voltage": u,
        "voltage_scale": k,
        "switch_time": float(r.switch_time[j]),
        "stop_time": float(r.stop_time[j]),
        **result_numbers(sm, j, per_load, plane),
        **phases,
    }
    return {"move": move, "speed_torque": plane, "numbers": numbers}


def axis_parts(spec: eng.MoveSpec, one: CatalogArrays, res: eng.EngineResult, cand: dict[str, Any],
               motor: dict[str, Any], samples: int = 401) -> dict[str, Any]:  # fmt: skip
    """``derived``, ``phases``, ``axis``, ``curves`` and ``notes`` of the explanation of the one candidate of
    ``one`` (evaluated by the engine as ``res``, ``cand`` its ``rank`` record)."""
    ax = spec.axis
    assert ax is not None
    valid, moves = solved_moves(spec, one, res.gear_ratio, res.rho, eng.resistance_factor(res, one))
    v = motor["values"]
    derived: dict[str, Any] = {
        "T_m": cand["T_m"],
        "P_m": cand["P_m"],
        "tau_s": cand["tau_s"],
        "P_l": cand["P_l"],
        "eta": cand["eta"],
        "eta_opt_unloaded": cand["eta_opt_unloaded"],
        "gear_ratio_unloaded": cand["gear_ratio_unloaded"],
        "k_e": v["nominal_voltage"] / v["no_load_speed"],
        "k_t": v["stall_torque"] * v["terminal_resistance"] / v["nominal_voltage"],
    }
    axis: dict[str, Any] = {
        "mechanism": ax.mechanism,
        "linear": ax.linear,
        "units": _LINEAR_UNITS if ax.linear else _ROTARY_UNITS,
        "r_eff": ax.r_eff if ax.linear else None,
        "mass": ax.mass if ax.linear else None,
        "load_inertia": spec.load_inertia,
        "mechanism_inertia": ax.mechanism_inertia,
        "mechanism_efficiency": ax.mechanism_efficiency,
        "mechanism_back_efficiency": ax.mechanism_back_efficiency,
        "gravity": ax.gravity,
        "friction": ax.friction,
        "process_force": ax.force,
        "viscous": ax.viscous,
        "direction": ax.direction,
        "gear_losses": ax.gear_losses,
        "average_speed": spec.distance / spec.move_time,
    }
    for key in ("load_torque", "reflected_inertia", "inertia_ratio", "gear_efficiency", "peak_force",
                "peak_linear_speed", "holding_current", "energy_returned", "energy_in", "load_share"):  # fmt: skip
        axis[key] = cand[key]
    notes = [NOT_SHOWN_CYCLE if spec.cycle else NOT_SHOWN]
    if valid.size == 0:
        notes.append("The catalogue data of this candidate are not physical: there is no move to show.")
        return {"derived": derived, "phases": {}, "axis": axis, "curves": {}, "notes": notes, "cycle": {}}
    none = bangbang.JAM | bangbang.BAD_INPUT  # the solver has no move to give (its outputs are zeros)
    for d, sm in moves.items():
        bits = int(sm.result.reasons[0]) & none
        if bits:
            why = "; ".join(t for b, t in bangbang.REASON_TEXT.items() if bits & b)
            notes.append(f"There is no move {d} to show: {why}.")
    u_lim = float(res.voltage_limit[0])
    if spec.profile != "optimal":  # the prescribed move every candidate follows, sampled from the profile
        leg_of = {leg.name: leg for leg in legs(spec)}
        per = {d: profile_direction(spec, leg_of[d], sm, u_lim, 0, samples) for d, sm in moves.items()
               if not int(sm.result.reasons[0]) & none}  # fmt: skip
        notes = [PROFILE_SHOWN.format(kind=spec.profile)]
    else:
        per = {d: _direction(sm, 0, samples) for d, sm in moves.items() if not int(sm.result.reasons[0]) & none}
    sm0 = next(iter(moves.values()))
    axis["motor_per_load"] = float(np.prod(sm0.chain.ratio[:, 0]))
    axis["motor_inertia"] = float(sm0.motor.inertia[0])
    axis["motor_friction"] = float(sm0.motor.friction[0])
    derived["I_m"] = axis["motor_inertia"]
    derived["motor_friction"] = axis["motor_friction"]
    both = ax.direction == "both"
    curves = {
        "move": {"directions": {d: p["move"] for d, p in per.items()}, "distance": spec.distance},
        "speed_torque": {
            "directions": {d: p["speed_torque"] for d, p in per.items()},
            "frame_sign": {d: (-1.0 if both and d == "down" else 1.0) for d in per},
            "limit_voltage": u_lim,  # its line with the warm winding and the ranges: motorsel.explain.plane
            "max_speed": v["max_speed"],
            "current_limit_torque": derived["k_t"] * spec.current_max if spec.current_max is not None else None,
        },
    }
    phases = {d: p["numbers"] for d, p in per.items()}
    cyc: dict[str, Any] = {}
    if spec.cycle:  # a duty cycle: its moves end to end, the winding over the periods, the energy flow
        first = spec.cycle[0].axis.direction
        way = {d: (1.0 if m.axis.direction == first else -1.0) for d, m in zip(moves, spec.cycle, strict=True)}
        curves["speed_torque"]["frame_sign"] = {d: s for d, s in way.items() if d in per}
        cyc, timeline = cycle_parts(spec, one, res, cand, moves, per, axis["motor_per_load"])
        if timeline is not None:
            curves["cycle"] = timeline
    if not per:
        curves = {}
    return {"derived": derived, "phases": phases, "axis": axis, "curves": curves, "notes": notes, "cycle": cyc}


__all__ = ["AXIS_ASSUMPTIONS", "NOT_SHOWN", "NOT_SHOWN_CYCLE", "PROFILE_ASSUMPTION", "PROFILE_SHOWN", "axis_parts"]
