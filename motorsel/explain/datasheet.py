"""The datasheet values behind one candidate of :func:`motorsel.explain.explain`, and what they derive."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from motorsel.core import engine as eng
from motorsel.core import optimum, theory
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.selection import _subset

F = np.ndarray

_OBJ_PSI = {"rated": "rated", "peak": "peak", "average": "average", "time": "rated", "mass": "rated", "price": "rated"}


def _one_candidate(arrays: CatalogArrays, mi: int, pi: int) -> CatalogArrays:
    """The catalogue reduced to motor ``mi`` and (if ``pi >= 0``) its pair ``pi``."""
    m_mask = np.zeros(len(arrays.motors), dtype=bool)
    m_mask[mi] = True
    p_mask = np.zeros(len(arrays.pairs), dtype=bool)
    if pi >= 0:
        p_mask[pi] = True
    pairs = _subset(arrays.pairs, p_mask)
    pairs = dataclasses.replace(pairs, motor_index=np.zeros(len(pairs), dtype=np.int64))
    return CatalogArrays(motors=_subset(arrays.motors, m_mask), pairs=pairs)



_MOTOR_FIELDS = (
    ("nominal_voltage", "V"),
    ("no_load_speed", "rad/s"),
    ("stall_torque", "N*m"),
    ("rotor_inertia", "kg*m^2"),
    ("terminal_resistance", "ohm"),
    ("torque_constant", "N*m/A"),
    ("stall_current", "A"),
    ("max_speed", "rad/s"),
    ("nominal_current", "A"),
    ("thermal_resistance_winding_housing", "K/W"),
    ("thermal_resistance_housing_ambient", "K/W"),
    ("max_winding_temperature", "K"),
    ("mass", "kg"),
    ("price", ""),
)
USED_FOR = {
    "nominal_voltage": "physics",
    "no_load_speed": "physics",
    "stall_torque": "physics",
    "rotor_inertia": "physics",
    "terminal_resistance": "physics",
    "torque_constant": "not used (k_t = Q_mo R_m / V_n)",
    "stall_current": "not used (V_n / R_m)",
    "max_speed": "speed limit",
    "nominal_current": "thermal limit (continuous current, derated)",
    "thermal_resistance_winding_housing": "thermal limit",
    "thermal_resistance_housing_ambient": "thermal limit",
    "max_winding_temperature": "thermal limit",
    "mass": "ranking",
    "price": "ranking",
}


AXIS_MOTOR_FIELDS = (*_MOTOR_FIELDS[:7], ("no_load_current", "A"), *_MOTOR_FIELDS[7:12],
                     ("thermal_time_constant_winding", "s"), ("thermal_time_constant_motor", "s"),
                     *_MOTOR_FIELDS[12:])  # fmt: skip
AXIS_USED_FOR = {**USED_FOR, "no_load_current": "motor friction k_t I_0",
                 "thermal_time_constant_winding": "winding temperature", "thermal_time_constant_motor":
                 "winding temperature over a cycle (the housing node)"}  # fmt: skip
"""The datasheet values a real axis uses: the paper's, the no-load current (the motor's friction) and the
thermal time constants (the winding's temperature in a move and over a cycle)."""


def _motor_values(
    arrays: CatalogArrays,
    mi: int,
    original: Mapping[str, Any] | None,
    fields_used: tuple[tuple[str, str], ...] = _MOTOR_FIELDS,
    used_for: Mapping[str, str] = USED_FOR,
) -> dict[str, Any]:
    m = arrays.motors
    raw: dict[str, dict[str, Any]] = {}
    if original:
        for f in original.get("fields", []):
            raw[f["field"]] = f
    fields = []
    for name, unit in fields_used:
        v = float(getattr(m, name)[mi])
        src = raw.get(name, {})
        fields.append(
            {
                "field": name,
                "value": v,
                "unit": unit,
                "original": (f"{src.get('raw', '')} {src.get('raw_unit', '')}".strip() or None) if src else None,
                "derived": bool(src.get("derived", False)),
                "used_for": used_for[name],
            }
        )
    return {
        "vendor": str(m.vendor[mi]),
        "part_number": str(m.part_number[mi]),
        "name": str(m.name[mi]),
        "kind": str(m.kind[mi]),
        "flagged": bool(m.flagged[mi]),
        "source": (original or {}).get("batch", {}).get("file") if original else None,
        "fields": fields,
        "values": {f["field"]: f["value"] for f in fields},
    }


def _derived(spec: eng.MoveSpec, motor: dict[str, Any], cand: dict[str, Any], gh: dict[str, Any] | None) -> dict:
    v = motor["values"]
    i_m = v["rotor_inertia"] + (gh["inertia"] if gh else 0.0)
    rho = cand["rho"]
    tau_star = cand["tau_s"] / (1.0 + rho)
    eta_opt = {obj: float(optimum.optimal_eta(tau_star, obj)) for obj in optimum.OBJECTIVES}
    g_opt = {
        obj: float(theory.gear_from_eta(e, i_m, spec.load_inertia)) for obj, e in eta_opt.items()
    }
    return {
        "I_m": i_m,
        "I_l": spec.load_inertia,
        "T_m": cand["T_m"],
        "P_m": cand["P_m"],
        "tau_s": cand["tau_s"],
        "P_l": cand["P_l"],
        "tau_s_star": tau_star,
        "T_m_star": cand["T_m"] * (1.0 + rho),
        "gamma": 0.5 * cand["eta"] * tau_star,
        "eta": cand["eta"],
        "eta_opt": eta_opt,
        "gear_ratio_opt": g_opt,
        "fit_objective": _OBJ_PSI[spec.objective],
        "inertia_match_ratio": math.sqrt(spec.load_inertia / i_m),
        "k_e": v["nominal_voltage"] / v["no_load_speed"],
        "k_t": v["stall_torque"] * v["terminal_resistance"] / v["nominal_voltage"],
    }


# --------------------------------------------------------------------------------------------------
# Pictures' data
# --------------------------------------------------------------------------------------------------
