"""The tables of :func:`motorsel.explain.explain`: the phases, the limits, other moves, direct drive."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from motorsel.core import engine as eng
from motorsel.core import optimum, theory
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.moves import inductive
from motorsel.explain.curves import rank_resistor
from motorsel.explain.datasheet import _OBJ_PSI, _one_candidate
from motorsel.move import MoveRequest
from motorsel.selection import RankResult, apply_filter

F = np.ndarray


def _phases(spec: eng.MoveSpec, cand: dict[str, Any], d: dict, mv: dict) -> dict:
    a_r = mv["reversal_alpha"]
    t_r = a_r * spec.move_time
    if "reversal_position" in mv:  # the move with the winding inductance (its own trajectory)
        nu_r = mv["reversal_position"] / spec.distance
    else:
        nu_r = float(theory.position_profile(a_r, mv["gamma"]))
    return {
        "acceleration": {"start": 0.0, "end": t_r, "duration": t_r, "distance": nu_r * spec.distance},
        "deceleration": {
            "start": t_r,
            "end": spec.move_time,
            "duration": spec.move_time - t_r,
            "distance": (1.0 - nu_r) * spec.distance,
        },
        "reversal_alpha": a_r,
        "reversal_time": t_r,
        "reversal_motor_speed": mv.get("reversal_motor_speed", cand["peak_speed"]),
        "reversal_load_speed": mv.get("reversal_motor_speed", cand["peak_speed"]) / cand["gear_ratio"],
        "second_switch_time": mv.get("second_switch_time"),
        "electrical_time_constant": mv.get("electrical_time_constant"),
        "average_load_speed": spec.distance / spec.move_time,
        "gamma": mv["gamma"],
    }


_LIMIT_ROWS = (
    (eng.VOLTAGE, "supply voltage", "voltage", "voltage_limit"),
    (eng.CURRENT, "peak current", "peak_current", "current_limit"),
    (eng.SPEED, "peak motor speed", "peak_speed", "speed_limit"),
    (eng.GEARHEAD_TORQUE, "gearhead peak torque", "peak_torque", "torque_limit"),
    (eng.GEARHEAD_CONTINUOUS, "gearhead RMS torque over the cycle", "gearhead_rms_torque", "gearhead_continuous_limit"),
    (eng.THERMAL, "average motor dissipation", "motor_dissipation_avg", "dissipation_limit"),
    (eng.WINDING, "winding temperature rise in a move", "winding_temperature_rise", "winding_rise_limit"),
)


def _limits(cand: dict[str, Any], res: eng.EngineResult) -> list[dict[str, Any]]:
    rows = []
    reasons, unchecked = int(res.reasons[0]), int(res.unchecked[0])
    coupling = cand["coupling"]
    # a servo drive that cannot make the move in the time at any voltage: the values are the slower move's at the
    # current limit throughout (its voltage the one that runs it so), not a move to check
    beyond = bool(reasons & eng.CURRENT_LIMITED)
    for bit, label, value_name, limit_name in _LIMIT_ROWS:
        value = float(getattr(res, value_name)[0])
        limit = float(getattr(res, limit_name)[0])
        if bit in (eng.GEARHEAD_TORQUE, eng.GEARHEAD_CONTINUOUS) and coupling != "gearhead":
            status = "none"
        elif beyond and bit != eng.CURRENT:
            status = "no move"
        elif unchecked & bit:
            status = "unchecked"
        elif not math.isfinite(limit):
            status = "none"
        else:
            status = "exceeded" if reasons & bit else "ok"
        margin = (limit - value) / limit if math.isfinite(limit) and limit > 0 and status != "no move" else None
        rows.append({"check": label, "value": value, "limit": limit, "margin": margin, "status": status})
    return rows


def general_moves(
    spec: eng.MoveSpec,
    cand: dict[str, Any],
    motor: dict[str, Any],
    one: CatalogArrays,
    factors: Sequence[float] = (0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 10.0),
    inductive_move: dict[str, float] | None = None,
) -> dict:
    """Moves in general (Eqs. 50-53): this setup (ratio, series resistance) on other distances and times.

    At the operating supply ``U`` (the voltage chosen for the move: Eqs. 51/52, or with ``inductive_move``
    (:func:`motorsel.explain.curves.inductive_move`) the move with the winding inductance), and the fastest and
    farthest moves within every limit of the move file (voltage, current, speed, gearhead torque, dissipation,
    winding), which the engine computes.
    """
    v = motor["values"]
    n0, rho, g_ratio, eta = v["no_load_speed"], cand["rho"], cand["gear_ratio"], cand["eta"]
    t_ms = cand["T_m"] * (1.0 + rho)
    k = cand["voltage_fraction"]
    k_max = spec.voltage_max / ((1.0 + rho) * v["nominal_voltage"]) if spec.voltage_max is not None else 1.0
    n_op = k * (1.0 + rho) * n0 / g_ratio
    f = np.asarray(factors, dtype=np.float64)
    dists = f * spec.distance
    times = f * spec.move_time
    fixed = rank_resistor(spec, cand)
    if cand["coupling"] == "gear":  # (the ratio back from eta may miss the range's end by an ulp)
        lo, hi = eng.VALID_RANGES["ratio"][:2]
        g = min(max(float(g_ratio), lo, spec.ratio_min), hi, spec.ratio_max)
        fixed = dataclasses.replace(fixed, ratio_min=g, ratio_max=g)
    _, t_lim, d_lim = eng.other_moves(fixed, one, dists, times)
    if inductive_move is None:
        t_at_u = theory.time_for_distance(dists, eta, t_ms, n_op)
        d_at_u = theory.distance_in_time(times, eta, t_ms, n_op)
    else:  # the move with L at U: the shortest time at k = 1 of U; the distance, linear in U at a fixed time
        lm = inductive_move
        args = (lm["resistance"], lm["inductance"], lm["k_t"], lm["inertia"])
        u = lm["voltage"]
        t_at_u = inductive.min_move_time(*args, g_ratio * dists, u, 1.0, k_e=lm["k_e"])
        per_rad = inductive.solve(*args, g_ratio, times, u, k_e=lm["k_e"])  # 1 rad at the load
        d_at_u = np.where(per_rad.k > 0.0, 1.0 / np.where(per_rad.k > 0.0, per_rad.k, 1.0), 0.0)
    return {
        "factors": f,
        "distance": dists,
        "time_at_operating_voltage": t_at_u,
        "time_within_limits": t_lim[0],
        "time": times,
        "distance_at_operating_voltage": d_at_u,
        "inductance": inductive_move is not None,
        "distance_within_limits": d_lim[0],
        "operating_voltage": cand["voltage"],
        "voltage_limit": k_max * (1.0 + rho) * v["nominal_voltage"],
        "load_no_load_speed_operating": n_op,
    }


def direct_drive(request: MoveRequest, arrays: CatalogArrays, mi: int, n: int = 8) -> dict:
    """Direct coupling: the optimum motor inertia ``I_m = I_l eta_op / (1 - eta_op)`` (Eq. 54) and the motors
    closest to it.

    For this motor, ``eta_op`` per objective at its own ``tau_s*`` (rotor inertia, the move's series
    resistance if fixed).  For the catalogue (after the move's ``[filter]``), the engine's direct-coupling
    evaluation: each motor's ``I_m / I_m_op`` for the move's objective; the closest (smallest
    ``|ln(I_m / I_m_op)|``) are listed with their fit and feasibility.
    """
    spec = dataclasses.replace(request.spec, kinds=("direct",))
    il = spec.load_inertia
    one = _one_candidate(arrays, mi, -1)
    me = eng.evaluate(dataclasses.replace(spec, include_flagged=True), one)
    tau_star = float(me.tau_s[0]) / (1.0 + float(me.rho[0]))
    i_rot = float(arrays.motors.rotor_inertia[mi])
    per_obj = {}
    for obj in optimum.OBJECTIVES:
        e = float(optimum.optimal_eta(tau_star, obj))
        per_obj[obj] = {"eta_opt": e, "optimum_inertia": float(theory.optimum_motor_inertia(il, e))}
    filtered, _ = apply_filter(arrays, request.filter)
    res = eng.evaluate(spec, filtered)
    valid = (res.reasons & np.uint32(eng.BAD_DATA)) == 0
    im = np.asarray(filtered.motors.rotor_inertia, dtype=np.float64)
    e_op = np.where(valid, res.eta_opt, 0.5)
    i_op = theory.optimum_motor_inertia(il, e_op)
    with np.errstate(divide="ignore", invalid="ignore"):
        dist = np.where(valid, np.abs(np.log(im / i_op)), np.inf)
    order = np.lexsort((np.arange(dist.size), dist))[: max(n, 0)]
    order = order[np.isfinite(dist[order])]
    rr = RankResult(dataclasses.replace(request, spec=spec), filtered, res, include_infeasible=True)
    closest = []
    for i in order:
        closest.append(
            {
                "vendor": str(filtered.motors.vendor[i]),
                "part_number": str(filtered.motors.part_number[i]),
                "name": str(filtered.motors.name[i]),
                "rotor_inertia": float(im[i]),
                "optimum_inertia": float(i_op[i]),
                "inertia_ratio_to_optimum": float(im[i] / i_op[i]),
                "eta": float(res.eta[i]),
                "fit": float(res.fit[i]),
                "P_m": float(res.P_m[i]),
                "voltage": float(res.voltage[i]),
                "feasible": bool(res.feasible[i]),
                "reasons": rr.reason_texts(int(i)),
            }
        )
    return {
        "objective": _OBJ_PSI[spec.objective],
        "this_motor": {
            "rotor_inertia": i_rot,
            "tau_s_star": tau_star,
            "eta": float(me.eta[0]),
            "fit": float(me.fit[0]),
            "feasible": bool(me.feasible[0]),
            "optimum": per_obj,
        },
        "closest": closest,
        "motors_considered": int(np.count_nonzero(valid)),
    }


