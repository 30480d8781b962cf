"""The sampled curves behind the pictures of :func:`motorsel.explain.explain` (all SI)."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from motorsel.core import engine as eng
from motorsel.core import inductance, optimum, theory
from motorsel.core.candidates import build
from motorsel.core.catalog_arrays import CatalogArrays, GearheadPairArrays
from motorsel.core.moves import inductive
from motorsel.selection import _subset

F = np.ndarray


def inductive_move(spec: eng.MoveSpec, one: CatalogArrays, res: eng.EngineResult) -> dict[str, float] | None:
    """The move with the winding inductance of the single candidate of ``res`` (``evaluate(spec, one)``), as the
    engine solved it (:mod:`motorsel.core.inductance`), or None where the engine used the paper's move."""
    factor = eng.resistance_factor(res, one)
    c = build(spec, one, factor).params
    if spec.axis is not None or not len(c) or c.inductance[0] <= 0.0 or res.gear_ratio[0] <= 0.0:
        return None
    ratio, rho = res.gear_ratio[:1], res.rho[:1]
    sol = inductance.solve(c, ratio, rho, spec.move_time, spec.distance, spec)
    if not sol.feasible[0]:
        return None
    kt = float(c.stall_torque[0] * c.resistance[0] / c.nominal_voltage[0])
    return {
        "resistance": float(c.resistance[0] * (1.0 + rho[0])),  # the circuit's: winding + series resistor
        "inductance": float(c.inductance[0]),
        "k_t": kt,
        "k_e": float(c.nominal_voltage[0] / c.no_load_speed[0]),
        "inertia": float(c.inertia[0] + spec.load_inertia / ratio[0] ** 2),
        "voltage": float(sol.voltage[0]),
        "switch_time": float(sol.switch_time[0]),
        "reverse_time": float(sol.reverse_time[0]),
        # (the comparison's optimal column, motorsel.explain.compare)
        "peak_current": float(sol.peak_current[0]),
        "peak_speed": float(sol.peak_speed[0]),
        "energy_drawn": float(sol.energy_drawn[0]),
        "copper_loss": float(sol.copper_loss[0]),
        "rms_current": float(sol.rms_current[0]),
    }


def _inductive_curves(spec: eng.MoveSpec, cand: dict[str, Any], lm: dict[str, float], samples: int) -> dict:
    """:func:`move_curves` for the move with the inductance: ``+U`` to ``t_1``, ``-U`` to ``t_2``, ``+U`` to ``T``
    (the current is continuous; both switches are sampled)."""
    t_1, t_2 = lm["switch_time"], lm["reverse_time"]

    def at(times: np.ndarray) -> dict[str, np.ndarray]:
        return inductive.trajectory(lm["resistance"], lm["inductance"], lm["k_t"], lm["inertia"], lm["voltage"], t_1,
                                    t_2, times, k_e=lm["k_e"])  # fmt: skip

    # denser after each switch, where the current swings with the electrical time constant
    tau_e = lm["inductance"] / lm["resistance"]
    fast = [np.linspace(ts, min(ts + 6.0 * tau_e, spec.move_time), samples // 4) for ts in (t_1, t_2)]
    # (four times the paper move's samples: the current's turns after the switches are sharper)
    t = np.unique(np.concatenate([np.linspace(0.0, spec.move_time, 4 * samples), [t_1, t_2], *fast]))
    tr = at(t)
    # the peaks sampled exactly: the peak speed where the current crosses zero, the peak current where di/dt = 0
    # (u - R i - k_e w = 0), each by bisection between the samples around the sampled peak
    emf = tr["voltage"] - lm["resistance"] * tr["current"] - lm["k_e"] * tr["speed"]
    extra = [_crossing(at, t, tr["current"], int(np.argmax(tr["speed"])), "current", None)]
    k = int(np.argmax(np.abs(tr["current"])))
    extra.append(_crossing(at, t, emf, k, "emf", lm))
    t = np.unique(np.concatenate([t, [x for x in extra if x is not None]]))
    tr = at(t)
    # each switch twice, the left limit (the voltage before it) then the right, so the power's jump is vertical
    left = np.flatnonzero((t == t_1) | (t == t_2))
    t = np.insert(t, left, t[left])
    for key in tr:
        tr[key] = np.insert(tr[key], left, -tr[key][left] if key == "voltage" else tr[key][left])
    g_ratio, rho = cand["gear_ratio"], cand["rho"]
    current, voltage = tr["current"], tr["voltage"]
    a_r = t_1 / spec.move_time
    r_m = lm["resistance"] / (1.0 + rho)
    return {
        "alpha": t / spec.move_time,
        "time": t,
        "decelerating": np.arange(t.size) > np.flatnonzero(t == t_1)[0],
        "load_speed": tr["speed"] / g_ratio,
        "motor_speed": tr["speed"],
        "position": tr["position"] / g_ratio,
        "current": current,
        "torque": lm["k_t"] * current,
        "voltage": voltage,
        "supply_power": voltage * current,
        "motor_dissipation": current * current * r_m,
        "reversal_alpha": a_r,
        "reversal_time": t_1,
        "gamma": 0.5 * cand["eta"] * cand["tau_s"] / (1.0 + rho),
        # with the inductance: the second switch, and where the first one leaves the load
        "second_switch_time": t_2,
        "reversal_position": float(np.interp(t_1, t, tr["position"])) / g_ratio,
        "reversal_motor_speed": float(np.interp(t_1, t, tr["speed"])),
        "electrical_time_constant": lm["inductance"] / lm["resistance"],
    }


def _crossing(at, t: np.ndarray, f: np.ndarray, k: int, key: str, lm: dict[str, float] | None) -> float | None:
    """The time of the sign change of ``f`` next to sample ``k`` (``key``: the trajectory's ``current``, or
    ``emf`` = ``u - R i - k_e w``), by bisection; None where there is none within one sample either side (the
    peak is at a switch or an end, already sampled)."""
    for lo, hi in ((k - 1, k), (k, k + 1)):
        if lo < 0 or hi >= t.size or not (f[lo] * f[hi] < 0.0):
            continue
        a, b, fa = float(t[lo]), float(t[hi]), float(f[lo])
        for _ in range(80):
            mid = 0.5 * (a + b)
            tr = at(np.array([mid]))
            fm = float(tr["current"][0] if lm is None else
                       tr["voltage"][0] - lm["resistance"] * tr["current"][0] - lm["k_e"] * tr["speed"][0])  # fmt: skip
            if (fm < 0.0) == (fa < 0.0):
                a, fa = mid, fm
            else:
                b = mid
            if b - a <= 1e-15 * b:
                break
        return 0.5 * (a + b)
    return None


def move_curves(spec: eng.MoveSpec, motor: dict[str, Any], cand: dict[str, Any], samples: int = 401,
                inductive_move: dict[str, float] | None = None) -> dict:  # fmt: skip
    """The move against time (picture 1): speed, position, current, torque, supply voltage and power.

    ``alpha`` runs over [0, 1] with the reversal instant ``alpha_r`` included twice (the left and right
    limits), so the jump of current and power is drawn vertical.  With ``inductive_move``
    (:func:`inductive_move`) the move with the winding inductance, whose current has no jump.
    """
    if inductive_move is not None:
        return _inductive_curves(spec, cand, inductive_move, samples)
    v = motor["values"]
    vn, n0, q0, rm = v["nominal_voltage"], v["no_load_speed"], v["stall_torque"], v["terminal_resistance"]
    k, rho, g_ratio = cand["voltage_fraction"], cand["rho"], cand["gear_ratio"]
    tau_star = cand["tau_s"] / (1.0 + rho)
    gam = 0.5 * cand["eta"] * tau_star
    a_r = float(theory.reversal_time(gam))
    base = np.linspace(0.0, 1.0, samples)
    before = np.append(base[base < a_r], a_r)
    after = np.insert(base[base > a_r], 0, a_r)
    alpha = np.concatenate([before, after])
    decel = np.concatenate([np.zeros(before.size, dtype=bool), np.ones(after.size, dtype=bool)])
    nu_d = theory.velocity_profile(alpha, gam)
    nu = theory.position_profile(alpha, gam)
    t = alpha * spec.move_time
    load_speed = nu_d * spec.distance / spec.move_time
    motor_speed = g_ratio * load_speed
    n_inf = k * (1.0 + rho) * n0  # no-load speed at the applied voltage
    stall = k * vn / rm
    x = motor_speed / n_inf
    current = np.where(decel, -stall * (1.0 + x), stall * (1.0 - x))
    u = cand["voltage"]
    voltage = np.where(decel, -u, u)
    power = voltage * current
    torque = q0 * rm / vn * current
    return {
        "alpha": alpha,
        "time": t,
        "decelerating": decel,
        "load_speed": load_speed,
        "motor_speed": motor_speed,
        "position": nu * spec.distance,
        "current": current,
        "torque": torque,
        "voltage": voltage,
        "supply_power": power,
        "motor_dissipation": current * current * rm,
        "reversal_alpha": a_r,
        "reversal_time": a_r * spec.move_time,
        "gamma": gam,
    }


def speed_torque_curves(spec: eng.MoveSpec, motor: dict[str, Any], cand: dict[str, Any], mv: dict) -> dict:
    """Picture 2: the operating path on the speed-torque plane, the motor's lines at the applied voltage and the
    limits (the supply voltage line with the warm winding and the operating ranges are
    :func:`motorsel.explain.plane.ranges`', which :func:`motorsel.explain.explain` adds)."""
    v = motor["values"]
    vn, n0, q0, rm = v["nominal_voltage"], v["no_load_speed"], v["stall_torque"], v["terminal_resistance"]
    k, rho = cand["voltage_fraction"], cand["rho"]
    n_inf = k * (1.0 + rho) * n0
    kt = q0 * rm / vn
    w = np.linspace(0.0, n_inf, 50)
    fwd = k * q0 * (1.0 - w / n_inf)
    rev = -k * q0 * (1.0 + w / n_inf)
    # the supply voltage limit (nominal voltage, times 1 + rho, without a limit)
    u_lim = cand["voltage"] / k if spec.voltage_max is None else spec.voltage_max
    return {
        "path_torque": mv["torque"],
        "path_speed": mv["motor_speed"],
        "line_speed": w,
        "line_torque_forward": fwd,
        "line_torque_reverse": rev,
        "limit_voltage": u_lim,
        "applied_voltage": cand["voltage"],
        "max_speed": v["max_speed"],
        "current_limit_torque": kt * spec.current_max if spec.current_max is not None else None,
    }


def ratio_sweep(
    spec: eng.MoveSpec, arrays: CatalogArrays, mi: int, cand: dict[str, Any], motor: dict, samples: int = 401
) -> dict:
    """Picture 3: the shortest move within every limit of the move file against the gear ratio.

    The curve is the ideal gear (rotor inertia only, lossless) at the candidate's series resistance, each
    ratio evaluated by the engine as a fixed ratio; ``voltage_only`` is the same at the voltage limit alone
    (Eq. 52), a lower bound that the curve meets where no other limit binds.  The points are the engine's
    evaluation of every catalogue gearhead compatible with the motor (their input inertia included).
    ``optimum_ratio`` is the engine's fastest ideal ratio (the free gear under the ``time`` objective), found
    by its own search, not read off the sweep.
    """
    v = motor["values"]
    vn, n0, q0, i_rot = v["nominal_voltage"], v["no_load_speed"], v["stall_torque"], v["rotor_inertia"]
    rho = cand["rho"]
    il = spec.load_inertia
    t_m = float(theory.motor_time_constant(i_rot, n0, q0))
    t_ms = t_m * (1.0 + rho)
    k_max = spec.voltage_max / ((1.0 + rho) * vn) if spec.voltage_max is not None else 1.0
    match = math.sqrt(il / i_rot)
    fixed = dataclasses.replace(rank_resistor(spec, cand), include_flagged=True)
    motor_only = CatalogArrays(motors=_subset(arrays.motors, np.arange(len(arrays.motors)) == mi),
                               pairs=_subset(arrays.pairs, np.zeros(len(arrays.pairs), dtype=bool)))  # fmt: skip
    lo = max(min(0.01 * match, 0.5), eng.VALID_RANGES["ratio"][0])
    hi = min(100.0 * match, eng.VALID_RANGES["ratio"][1])
    fastest = eng.evaluate(
        dataclasses.replace(fixed, kinds=("gear",), objective="time", ratio_min=lo, ratio_max=hi), motor_only
    )
    g_opt = float(fastest.gear_ratio[0])
    lo, hi = max(min(lo, g_opt / 30.0), eng.VALID_RANGES["ratio"][0]), min(max(hi, g_opt * 30.0), 1e6)
    ratios = np.geomspace(lo, hi, samples)
    times = _ideal_gear_times(fixed, motor_only, ratios)
    m_pairs = np.flatnonzero(np.asarray(arrays.pairs.motor_index) == mi)
    points: dict[str, Any] = {"ratio": np.zeros(0), "min_move_time": np.zeros(0), "feasible": [], "first_reason": [],
                              "part_number": []}  # fmt: skip
    if m_pairs.size:
        sub = CatalogArrays(
            motors=motor_only.motors,
            pairs=dataclasses.replace(
                _subset(arrays.pairs, np.isin(np.arange(len(arrays.pairs)), m_pairs)),
                motor_index=np.zeros(m_pairs.size, dtype=np.int64),
            ),
        )
        gs = dataclasses.replace(spec, kinds=("gearhead",), include_flagged=True)
        if spec.series_resistance == "auto":  # (the candidate's resistor on every gearhead)
            gs = rank_resistor(gs, cand)
        r = eng.evaluate(gs, sub)
        points = {
            "ratio": r.gear_ratio,
            "min_move_time": r.min_move_time,
            "feasible": [bool(x) for x in r.feasible],
            "first_reason": [_first_reason(int(m)) for m in r.reasons],
            "part_number": [str(x) for x in sub.pairs.part_number],
            "vendor": [str(x) for x in sub.pairs.vendor],
        }
    return {
        "ratio": ratios,
        "min_move_time": times,
        "voltage_only": min_time_at_ratio(spec, ratios, i_rot, t_ms, k_max * (1.0 + rho) * n0),
        "move_time": spec.move_time,
        "optimum_ratio": g_opt,
        "optimum_time": float(fastest.min_move_time[0]),
        "inertia_match_ratio": match,
        "candidate_ratio": cand["gear_ratio"],
        "candidate_time": cand["min_move_time"],
        "ratio_min": spec.ratio_min,
        "ratio_max": spec.ratio_max,
        "gearheads": points,
    }


def _first_reason(mask: int) -> str:
    """The text of the lowest rejection bit of ``mask`` (the engine's order of :data:`REASON_TEXT`), "" if none."""
    for bit in sorted(eng.REASON_TEXT):
        if mask & bit:
            return eng.REASON_TEXT[bit]
    return ""


def rank_resistor(spec: eng.MoveSpec, cand: dict) -> eng.MoveSpec:
    """``spec`` with the candidate's series resistor fixed as rank solved it: a ratio ``rho`` stays a ratio, ohms
    (given, or sized by ``"auto"``) stay ohms as the winding warms (with a dwell, the shortest move's winding is at
    its own cycle's temperature, :mod:`motorsel.core.warm_time`)."""
    if spec.series_resistance == "ohm":
        return spec
    if spec.series_resistance == "auto" and float(cand["rho"]) > 0.0:
        return dataclasses.replace(spec, series_resistance="ohm", series_value=float(cand["series_resistance"]))
    return dataclasses.replace(spec, series_resistance="rho", series_value=float(cand["rho"]))


def _ideal_gear_times(spec: eng.MoveSpec, motor_only: CatalogArrays, ratios: F) -> F:
    """The engine's shortest move within every limit with an ideal, lossless gear of each ratio: each ratio is
    a synthetic "gearhead" of zero inertia and no torque limit, so the whole sweep is one evaluation."""
    n = ratios.size
    nan = np.full(n, np.nan)
    pairs = GearheadPairArrays(
        motor_index=np.zeros(n, dtype=np.int64),
        gearhead_id=np.zeros(n, dtype=np.int64),
        vendor=np.full(n, "", dtype=object),
        part_number=np.full(n, "", dtype=object),
        kind=np.full(n, "ideal", dtype=object),
        ratio=np.asarray(ratios, dtype=np.float64),
        inertia=np.zeros(n),
        efficiency=np.ones(n),
        max_intermittent_torque=np.full(n, np.inf),
        max_continuous_torque=nan,
        mass=nan,
    )
    res = eng.evaluate(dataclasses.replace(spec, kinds=("gearhead",)), CatalogArrays(motor_only.motors, pairs))
    return res.min_move_time


def min_time_at_ratio(spec: eng.MoveSpec, ratios: F, inertia: float, t_m_star: float, n_inf_star: float) -> F:
    """Shortest move time [s] at the voltage limit alone with an ideal gear of each ratio (Eq. 52), motor
    inertia ``inertia`` [kg m^2], time constant ``T_m* = (1 + rho) T_m`` [s] and no-load speed at the voltage
    limit ``n_inf_star`` [rad/s]."""
    g = np.asarray(ratios, dtype=np.float64)
    eta = theory.eta_from_gear(g, inertia, spec.load_inertia)
    return theory.time_for_distance(spec.distance, eta, t_m_star, n_inf_star / g)


def copies(one: CatalogArrays, n: int) -> CatalogArrays:
    """``n`` copies of the one motor of ``one`` and of its pair (if any), pair ``j`` on motor ``j``: each
    coupling's candidates in copy order (:func:`motorsel.core.candidates.build`)."""
    idx = np.zeros(n, dtype=np.int64)

    def rep(arrays):  # type: ignore[no-untyped-def]
        return dataclasses.replace(arrays, **{f.name: np.asarray(getattr(arrays, f.name))[idx]
                                              for f in dataclasses.fields(arrays)})  # fmt: skip

    pairs = one.pairs
    if len(pairs):
        pairs = dataclasses.replace(rep(pairs), motor_index=np.arange(n, dtype=np.int64))
    return CatalogArrays(motors=rep(one.motors), pairs=pairs)


def series_sweep(spec: eng.MoveSpec, one: CatalogArrays, kind: str, cand: dict[str, Any], n: int = 61) -> dict:
    """Picture 4: the engine's required rated power and motor dissipation against ``rho = R_e / R_m``.

    Each point is :func:`motorsel.core.engine.evaluate` of the candidate at that ``rho`` (a free gear is
    re-optimised at each ``rho``, as the engine would): all in one evaluation, of one copy of the candidate per
    ``rho`` (each candidate's numbers are its own: the same as one evaluation per ``rho``).
    """
    rho_c = float(cand["rho"])
    top = max(5.0, 2.0 * rho_c)
    rhos = np.unique(np.concatenate([np.linspace(0.0, top, n), [rho_c]]))
    s = dataclasses.replace(spec, kinds=(kind,), series_resistance="rho", series_value=0.0)
    e = eng.evaluate(s, copies(one, rhos.size), series_ratio=rhos)
    keys = ("required_rated_power", "motor_dissipation_avg", "voltage", "input_power_avg", "peak_current")
    out = {k: np.array(getattr(e, k), dtype=np.float64) for k in keys}
    res_diss = out["input_power_avg"] - out["motor_dissipation_avg"] * (
        1.0 if spec.dwell is None else (spec.move_time + spec.dwell) / spec.move_time
    )
    return {
        "rho": rhos,
        **out,
        "resistor_dissipation_move": res_diss,
        "rated_power": float(cand["P_m"]),
        "candidate_rho": rho_c,
        "duty_factor": 1.0 if spec.dwell is None else spec.move_time / (spec.move_time + spec.dwell),
    }


def fig3_position(cand: dict[str, Any]) -> dict:
    """Picture 5: the paper's Fig. 3 optimum-eta curves and the candidate's ``(tau_s*, eta)``."""
    from motorsel.paper import fig3_data

    tau_star = cand["tau_s"] / (1.0 + cand["rho"])
    lo = min(0.01, tau_star / 3.0)
    hi = max(1e4, tau_star * 3.0)
    data = fig3_data(np.geomspace(lo, hi, 200))
    return {
        "tau_s": data.tau_s,
        "eta_opt": {obj: data.curves[obj].eta for obj in optimum.OBJECTIVES},
        "psi_io_opt": {obj: data.curves[obj].psi_io for obj in optimum.OBJECTIVES},
        "candidate_tau_s": tau_star,
        "candidate_eta": cand["eta"],
        "candidate_psi_io": cand["psi_io"],
    }


# --------------------------------------------------------------------------------------------------
# Tables
# --------------------------------------------------------------------------------------------------
