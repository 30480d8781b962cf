"""Synthetic and datasheet-typed catalogues for the engine tests.

The datasheet rows are typed from ``/work/shared/datasheets/maxon_web_2019_ekrimsk.csv`` (maxon's online
catalogue, 2019; see its PROVENANCE.md), in maxon's units, and converted to SI here, in one visible place.
Values a row does not give stay ``nan``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from motorsel.core.catalog_arrays import CatalogArrays, GearheadPairArrays, MotorArrays

RPM = 2.0 * math.pi / 60.0  # rad/s per rpm
GCM2 = 1e-7  # kg m^2 per g cm^2
MNM = 1e-3  # N m per mN m
ZERO_C = 273.15

MOTOR_FLOATS = (
    "nominal_voltage",
    "no_load_speed",
    "stall_torque",
    "rotor_inertia",
    "terminal_resistance",
    "torque_constant",
    "stall_current",
    "max_speed",
    "nominal_torque",
    "nominal_current",
    "thermal_resistance_winding_housing",
    "thermal_resistance_housing_ambient",
    "max_winding_temperature",
    "thermal_time_constant_winding",
    "thermal_time_constant_motor",
    "no_load_current",
    "terminal_inductance",
    "mechanical_time_constant",
    "mass",
    "price",
)
PAIR_FLOATS = (
    "ratio", "inertia", "efficiency", "max_intermittent_torque", "max_continuous_torque", "mass",
    "max_continuous_input_speed", "max_intermittent_input_speed",
)  # fmt: skip


def maxon(
    part: str,
    name: str,
    volt: float,
    no_load_rpm: float,
    stall_mnm: float,
    stall_a: float,
    ohm: float,
    kt_mnm_a: float,
    inertia_gcm2: float,
    max_rpm: float,
    rth_ha: float,
    rth_wh: float,
    t_max_c: float,
    weight_g: float,
    price_chf: float,
    nominal_a: float,
    tau_w_s: float,
) -> dict[str, Any]:
    """One maxon row, in the CSV's units, as SI motor fields."""
    return {
        "vendor": "maxon",
        "part_number": part,
        "name": name,
        "kind": "bldc" if name.startswith("EC") else "dc",
        "nominal_voltage": volt,
        "no_load_speed": no_load_rpm * RPM,
        "stall_torque": stall_mnm * MNM,
        "stall_current": stall_a,
        "terminal_resistance": ohm,
        "torque_constant": kt_mnm_a * MNM,
        "rotor_inertia": inertia_gcm2 * GCM2,
        "max_speed": max_rpm * RPM,
        "thermal_resistance_housing_ambient": rth_ha,
        "thermal_resistance_winding_housing": rth_wh,
        "max_winding_temperature": t_max_c + ZERO_C,
        "mass": weight_g * 1e-3,
        "price": price_chf,
        "nominal_current": nominal_a,
        "thermal_time_constant_winding": tau_w_s,
    }


# Columns: part, name, V, no-load rpm, stall mNm, stall A, ohm, mNm/A, g cm^2, max rpm, Rth ha, Rth wh,
# max winding degC, weight g, etracker price CHF, nominal current A, thermal time constant winding s --
# as printed in maxon_web_2019_ekrimsk.csv.
RE40_24V = maxon(
    "148867", "RE 40 150 W 24 V", 24, 7580, 2420, 80.2, 0.299, 30.2, 142, 12000, 4.65, 1.93, 155, 480, 382.5, 6, 42.8
)
RE40_48V = maxon(
    "148877", "RE 40 150 W 48 V", 48, 7590, 2560, 42.4, 1.13, 60.3, 137, 12000, 4.65, 1.93, 155, 480, 382.5, 3.17, 41.5
)
EC90_30V = maxon(
    "597974",
    "EC 90 flat 600 W 30 V",
    30,
    2080,
    14600,
    107,
    0.28,
    136,
    5100,
    5000,
    0.867,
    0.848,
    125,
    980,
    240.7,
    10.5,
    26.6,
)
EC90_24V = maxon(
    "607942",
    "EC 90 flat 220 W 24 V",
    24,
    3170,
    7910,
    111,
    0.216,
    71.2,
    2870,
    5000,
    1.37,
    1.13,
    125,
    620,
    193.7,
    9.44,
    21.3,
)
EC90_60V = maxon(
    "580047",
    "EC 90 flat 160 W 60 V",
    60,
    2600,
    6410,
    29.6,
    2.03,
    217,
    3170,
    5000,
    1.95,
    3.62,
    125,
    630,
    183.9,
    2.1,
    66.9,
)
MAXON_ROWS = (RE40_24V, RE40_48V, EC90_30V, EC90_24V, EC90_60V)


def make_catalog(motors: Sequence[dict[str, Any]], pairs: Sequence[dict[str, Any]] = ()) -> CatalogArrays:
    """A :class:`CatalogArrays` from dicts of SI fields (missing floats -> nan; pairs give ``motor_index``)."""
    n = len(motors)

    def col(rows: Sequence[dict[str, Any]], key: str, default: Any = math.nan, dtype: Any = np.float64) -> np.ndarray:
        return np.array([r.get(key, default) for r in rows], dtype=dtype).reshape(len(rows))

    m = MotorArrays(
        id=np.arange(1, n + 1, dtype=np.int64),
        vendor=col(motors, "vendor", "synthetic", object),
        part_number=col(motors, "part_number", "", object),
        name=col(motors, "name", "", object),
        kind=col(motors, "kind", "dc", object),
        flagged=col(motors, "flagged", False, bool),
        **{k: col(motors, k) for k in MOTOR_FLOATS},
    )
    p = GearheadPairArrays(
        motor_index=col(pairs, "motor_index", 0, np.int64),
        gearhead_id=np.arange(1, len(pairs) + 1, dtype=np.int64),
        vendor=col(pairs, "vendor", "synthetic", object),
        part_number=col(pairs, "part_number", "", object),
        kind=col(pairs, "kind", "planetary", object),
        **{k: col(pairs, k) for k in PAIR_FLOATS},
    )
    return CatalogArrays(motors=m, pairs=p)


def random_catalog(n_motors: int, pairs_per_motor: int, seed: int = 0, complete: bool = True) -> CatalogArrays:
    """A synthetic catalogue spanning small to large motors; ``pairs_per_motor`` gearheads for each.

    Motors are generated from physically consistent ideal-motor parameters (``Q_mo = k_t V_n / R_m``,
    ``N_m_inf = V_n / k_t``); ``complete=False`` knocks out limit data (max speed, thermal, gearhead torque)
    at random so that the ``unchecked`` paths are exercised.
    """
    rng = np.random.default_rng(seed)
    # drawn from a stream of its own so that adding it left every other synthetic value unchanged
    tau_w = np.random.default_rng(seed + 7919).uniform(5.0, 120.0, n_motors)
    v = rng.choice([6.0, 12.0, 24.0, 36.0, 48.0], n_motors)
    r = np.exp(rng.uniform(np.log(0.05), np.log(50.0), n_motors))
    kt = np.exp(rng.uniform(np.log(2e-3), np.log(0.3), n_motors))
    q0 = kt * v / r
    n0 = v / kt
    inertia = np.exp(rng.uniform(np.log(1e-8), np.log(1e-3), n_motors))
    motors = []
    for i in range(n_motors):
        row = {
            "part_number": f"M{i}",
            "nominal_voltage": v[i],
            "terminal_resistance": r[i],
            "stall_torque": q0[i],
            "no_load_speed": n0[i],
            "rotor_inertia": inertia[i],
            "max_speed": n0[i] * rng.uniform(1.0, 3.0),
            "thermal_resistance_winding_housing": rng.uniform(0.5, 10.0),
            "thermal_resistance_housing_ambient": rng.uniform(1.0, 30.0),
            "max_winding_temperature": rng.choice([398.15, 428.15]),
            "mass": rng.uniform(0.01, 3.0),
            "price": rng.uniform(20.0, 800.0),
        }
        row["thermal_time_constant_winding"] = tau_w[i]
        if not complete and rng.random() < 0.3:
            row.pop(rng.choice(["max_speed", "thermal_resistance_housing_ambient", "max_winding_temperature"]))
        motors.append(row)
    pairs = []
    ratios = np.array([3.7, 5.2, 14.0, 19.0, 26.0, 51.0, 74.0, 111.0, 190.0, 326.0, 1600.0])
    for i in range(n_motors):
        for j in range(pairs_per_motor):
            row = {
                "motor_index": i,
                "part_number": f"G{i}-{j}",
                "ratio": float(ratios[j % ratios.size]),
                "inertia": inertia[i] * rng.uniform(0.01, 0.5),
                "efficiency": 0.8,
                "max_intermittent_torque": q0[i] * ratios[j % ratios.size] * rng.uniform(0.1, 2.0),
                "mass": rng.uniform(0.01, 1.0),
            }
            if not complete and rng.random() < 0.2:
                row.pop("max_intermittent_torque")
            pairs.append(row)
    return make_catalog(motors, pairs)


def sub_catalog(cat: CatalogArrays, motors: np.ndarray, pairs: np.ndarray) -> CatalogArrays:
    """The motors ``motors`` (indices) of ``cat`` and of its gearhead pairs only ``pairs`` (indices, each on one of
    those motors), ids kept; every candidate's numbers are those of the whole catalogue (the engine's blocks and
    subsets do not change them: ``test_engine.test_blocks_and_subsets_do_not_change_results``)."""
    motors, pairs = np.asarray(motors, dtype=np.int64), np.asarray(pairs, dtype=np.int64)
    new_index = np.full(len(cat.motors), -1, dtype=np.int64)
    new_index[motors] = np.arange(motors.size)
    m = MotorArrays(**{f: getattr(cat.motors, f)[motors] for f in MotorArrays.__dataclass_fields__})
    p = {f: getattr(cat.pairs, f)[pairs] for f in GearheadPairArrays.__dataclass_fields__}
    p["motor_index"] = new_index[p["motor_index"]]
    assert np.all(p["motor_index"] >= 0), "a pair on a motor left out"
    return CatalogArrays(motors=m, pairs=GearheadPairArrays(**p))


def candidate_keys(res: Any, cat: CatalogArrays) -> list[tuple[int, int, int]]:
    """Each candidate of ``res = evaluate(move, cat)`` as (motor id, coupling, gearhead id or -1)."""
    gid = np.full(res.pair_index.shape, -1, dtype=np.int64)
    paired = res.pair_index >= 0  # (a catalogue of motors alone has no pairs to index)
    gid[paired] = cat.pairs.gearhead_id[res.pair_index[paired]]
    return list(zip(cat.motors.id[res.motor_index].tolist(), res.coupling.tolist(), gid.tolist(), strict=True))


def on_sub_catalog(move: Any, res: Any, cat: CatalogArrays, cands: np.ndarray) -> tuple[CatalogArrays, np.ndarray]:
    """The sub-catalogue (:func:`sub_catalog`) of the candidates ``cands`` (indices into ``res = evaluate(move,
    cat)``) and where each of them is among the candidates ``evaluate(move, sub)`` returns."""
    from motorsel.core.candidates import build

    cands = np.asarray(cands, dtype=np.int64)
    pairs = res.pair_index[cands]
    sub = sub_catalog(cat, np.unique(res.motor_index[cands]), np.unique(pairs[pairs >= 0]))
    built = build(move, sub)
    row = {key: j for j, key in enumerate(candidate_keys(built, sub))}
    assert len(row) == built.motor_index.size, "two candidates of one motor, coupling and gearhead"
    keys = candidate_keys(res, cat)
    return sub, np.array([row[keys[i]] for i in cands], dtype=np.int64)


def motor_alone(cat: CatalogArrays, vendor: str, part_number: str) -> CatalogArrays:
    """The rows of one motor of ``cat`` and of its gearhead pairs (:func:`sub_catalog`): explain gives the same
    explanation on it but for what depends on the rest of the catalogue (``candidate.ranked_among``, the
    direct drive's ``closest`` motors), without the ranking of the whole catalogue it runs to place the motor."""
    from motorsel.explain import find_motor

    mi = find_motor(cat, vendor, part_number)
    return sub_catalog(cat, [mi], np.flatnonzero(cat.pairs.motor_index == mi))
