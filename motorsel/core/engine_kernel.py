"""Vectorised kernel of :mod:`motorsel.core.engine` (the model is documented there).

Candidates are processed in blocks of :data:`BLOCK` so that the temporaries of a block stay in cache.
Pure: numpy and :mod:`motorsel.core` only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motorsel.core import optimum, theory
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.engine import (
    BAD_DATA,
    COUPLINGS,
    CURRENT,
    FLAGGED,
    GEARHEAD_INERTIA,
    GEARHEAD_TORQUE,
    NO_SERIES_RESISTANCE,
    OVERDRIVE,
    SPEED,
    THERMAL,
    VOLTAGE,
    WINDING,
    EngineResult,
    MoveSpec,
)
from motorsel.core.numerics import FloatArray, ln_cosh_over_sq, tanh_over_x

BLOCK = 1 << 14
"""Candidates per block."""

LIMIT_RTOL = 1e-9
"""Relative tolerance of every limit check (``value <= limit (1 + LIMIT_RTOL)``): a candidate exactly at a
limit, as the constrained-optimum and series-resistance solvers produce, is not rejected for rounding."""

RHO_MAX = 1e6
"""Largest series resistance ratio ``R_e / R_m`` tried by ``"auto"``."""

_AUTO_ITERATIONS = 42  # bisection steps in log(1 + rho): resolution 14 / 2^42 ~ 3e-12 relative in 1 + rho

_FIT_PSI = {"rated": "rated", "peak": "peak", "average": "average", "time": "rated", "mass": "rated", "price": "rated"}
"""Which of the paper's optimisations sets the free-gear eta (and eta_opt, fit) for each ranking objective."""

_GEAR, _GEARHEAD, _DIRECT = (COUPLINGS.index(k) for k in ("gear", "gearhead", "direct"))


@dataclass
class _Params:
    """Per-candidate inputs of the kernel (all float64 arrays of one length, SI)."""

    stall_torque: FloatArray
    no_load_speed: FloatArray
    inertia: FloatArray  # rotor + gearhead input
    resistance: FloatArray
    nominal_voltage: FloatArray
    ratio: FloatArray  # fixed ratio; ignored where free
    free: np.ndarray  # bool: ideal free gear
    gearhead: np.ndarray  # bool
    max_speed: FloatArray  # inf if unknown
    max_torque: FloatArray  # inf if unknown or not a gearhead
    dissipation_limit: FloatArray  # inf without dwell or if unknown
    winding_rth: FloatArray  # R_th winding-housing [K/W] (0 where the winding check is unchecked)
    winding_rth_total: FloatArray  # R_th winding-housing + housing-ambient [K/W] (0 where unchecked / no dwell)
    winding_tau: FloatArray  # thermal time constant of the winding [s] (1 where unchecked)
    winding_limit: FloatArray  # T_max - T_amb [K] (inf where unchecked)
    rho_input: FloatArray  # rho from MoveSpec ("rho" / "ohm"), 0 for "none" / "auto"

    def take(self, sl: slice | np.ndarray) -> _Params:
        return _Params(**{k: v[sl] for k, v in self.__dict__.items()})


def _clip_eta(
    eta: FloatArray, lo: FloatArray, ome_lo: FloatArray, hi: FloatArray, ome_hi: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Clip ``eta`` to ``[lo, hi]``, returning ``1 - eta`` from the bound's accurate value where clipped."""
    below = eta < lo
    above = eta > hi
    e = np.where(below, lo, np.where(above, hi, eta))
    ome = np.where(below, ome_lo, np.where(above, ome_hi, 1.0 - eta))
    return e, ome


def _psi_m(eta: FloatArray, ome: FloatArray, tau: FloatArray) -> FloatArray:
    g = 0.5 * eta * tau
    q = ln_cosh_over_sq(g)
    return 1.0 / (16.0 * ome * g * q * q)


def _voltage_clip(e0: FloatArray, e1: FloatArray, tau: FloatArray, bound: FloatArray) -> FloatArray:
    """``eta`` between ``e0`` (``psi_m <= bound``) and ``e1`` (``psi_m > bound``) where ``psi_m(eta, tau) = bound``.

    Safeguarded Newton in ``u = ln eta`` on ``h(u) = ln psi_m - ln bound``, with
    ``dh/du = eta / (1 - eta) - g_rated(Gamma)`` (the rated optimality condition of :mod:`optimum`); a step
    leaving the bracket is replaced by bisection.  ``eta <= 1/2`` here, so ``1 - eta`` is exact enough.
    """
    a = np.log(e0)  # h(a) <= 0
    b = np.log(e1)  # h(b) > 0
    u = b.copy()
    lb = np.log(bound)
    for _ in range(60):
        eta = np.exp(u)
        ome = 1.0 - eta
        h = np.log(_psi_m(eta, ome, tau)) - lb
        dh = eta / ome - optimum.g_function("rated", 0.5 * eta * tau)
        pos = h > 0.0
        b = np.where(pos, u, b)
        a = np.where(pos, a, u)
        with np.errstate(divide="ignore", invalid="ignore"):
            new = u - h / dh
        lo = np.minimum(a, b)
        hi = np.maximum(a, b)
        bad = ~((new > lo) & (new < hi))
        new = np.where(bad, 0.5 * (a + b), new)
        done = bool(np.all(np.abs(new - u) <= 1e-15 * np.abs(u) + 1e-300))
        u = new
        if done or bool(np.all(np.abs(b - a) <= 4e-16 * np.abs(a))):
            break
    # return the feasible side of the final bracket unless the iterate itself is feasible
    eta = np.exp(u)
    ok = _psi_m(eta, 1.0 - eta, tau) <= bound * (1.0 + LIMIT_RTOL)
    return np.where(ok, eta, np.exp(a))


def _block(
    p: _Params, rho: FloatArray, move: MoveSpec, eta_objective: str, fit_objective: str
) -> dict[str, FloatArray]:
    """The physics of one block of candidates at series resistance ratios ``rho``."""
    il, ts_move, dist = move.load_inertia, move.move_time, move.distance
    p_l = float(theory.load_power(dist, il, ts_move))
    q0, n0, im = p.stall_torque, p.no_load_speed, p.inertia
    t_m = im * n0 / q0
    tau = ts_move / t_m
    p_m = 0.25 * q0 * n0
    onep = 1.0 + rho
    tau_s = tau / onep
    p_ms = p_m * onep
    k_max = move.voltage_max / (onep * p.nominal_voltage) if move.voltage_max is not None else np.ones_like(tau)
    bound = k_max * k_max * p_ms / p_l

    # ---- eta: fixed ratio, or the (constrained) optimum of the free gear
    eta_fix = theory.eta_from_gear(p.ratio, im, il)
    ome_fix = theory.one_minus_eta_from_gear(p.ratio, im, il)
    eta_opt = optimum.optimal_eta(tau_s, fit_objective)
    eta, ome = eta_fix, ome_fix
    free = p.free
    if np.any(free):
        lo = theory.eta_from_gear(move.ratio_min, im, il)
        ome_lo = theory.one_minus_eta_from_gear(move.ratio_min, im, il)
        hi = theory.eta_from_gear(move.ratio_max, im, il)
        ome_hi = theory.one_minus_eta_from_gear(move.ratio_max, im, il)
        e_obj = eta_opt if eta_objective == fit_objective else optimum.optimal_eta(tau_s, eta_objective)
        e1, ome1 = _clip_eta(e_obj, lo, ome_lo, hi, ome_hi)
        if eta_objective in ("peak", "average"):
            e_r = optimum.optimal_eta(tau_s, "rated")
            e0, ome0 = _clip_eta(e_r, lo, ome_lo, hi, ome_hi)
            pm1 = _psi_m(e1, ome1, tau_s)
            pm0 = _psi_m(e0, ome0, tau_s)
            over = free & (pm1 > bound * (1.0 + LIMIT_RTOL))
            solvable = over & (pm0 <= bound)
            if np.any(solvable):
                idx = np.flatnonzero(solvable)
                root = _voltage_clip(e0[idx], e1[idx], tau_s[idx], bound[idx])
                e1 = e1.copy()
                ome1 = ome1.copy()
                e1[idx] = root
                ome1[idx] = 1.0 - root
            # no eta meets the voltage limit: take the one needing the least voltage
            hopeless = over & ~solvable
            e1 = np.where(hopeless, e0, e1)
            ome1 = np.where(hopeless, ome0, ome1)
        eta = np.where(free, e1, eta_fix)
        ome = np.where(free, ome1, ome_fix)
    ratio = np.where(free, theory.gear_from_eta(eta, im, il, ome), p.ratio)

    # ---- the move at tau_s*, eta
    gam = 0.5 * eta * tau_s
    q = ln_cosh_over_sq(gam)
    th = np.tanh(gam)
    psi_m = 1.0 / (16.0 * ome * gam * q * q)
    psi_io = 4.0 * psi_m
    psi_ir = psi_io * (1.0 + th)
    psi_iav = psi_io * tanh_over_x(gam)
    fit_psi = {"rated": psi_io, "peak": psi_ir, "average": psi_iav}[fit_objective]
    fit_opt = theory.psi(fit_objective, eta_opt, tau_s, 1.0 - eta_opt)
    fit = np.maximum(fit_psi / fit_opt, 1.0)  # >= 1 mathematically; clamp the last-ulp rounding

    k2 = psi_m * p_l / p_ms
    k = np.sqrt(k2)
    stall_current = k * p.nominal_voltage / p.resistance
    voltage = k * onep * p.nominal_voltage
    peak_current = stall_current * (1.0 + th)
    peak_speed = k * onep * n0 * th
    peak_torque = ratio * k * q0 * (1.0 + th)
    # Electrical input power U i.  The paper's P_io = 4 P_m assumes an ideal motor, V_n^2 = R_m Q_mo N_m_inf;
    # datasheet values agree with it only to their rounding (0.3 % for the RE 40), so the psi's are scaled
    # by c = V_n^2 / (R_m Q_mo N_m_inf), which makes input_power_peak = voltage * peak_current exactly.
    c = p.nominal_voltage * p.nominal_voltage / (p.resistance * q0 * n0) * p_l
    duty = 1.0 if move.dwell is None else ts_move / (ts_move + move.dwell)
    p_move = psi_iav * c / onep  # motor dissipation while the move lasts
    dissipation = p_move * duty
    # Winding temperature (first-order winding on its housing, time constant tau_w): during one move it
    # rises by P_move R_wh (1 - e^{-T_s/tau_w}) from where it starts -- the ambient for a single move, the
    # cycle's mean T_amb + P_avg (R_wh + R_ha) with a [duty] (then by the excess P_move - P_avg).
    x = -np.expm1(-ts_move / p.winding_tau)
    winding_rise = (p_move - dissipation) * p.winding_rth * x + dissipation * p.winding_rth_total
    if move.dwell is None:
        winding_rise = p_move * p.winding_rth * x

    # shortest move at the voltage limit with this ratio (Eq. 52)
    n_l = k_max * onep * n0 / ratio
    min_time = theory.time_for_distance(dist, eta, t_m * onep, n_l)

    # ---- limits
    voltage_limit = np.full_like(tau, move.voltage_max) if move.voltage_max is not None else onep * p.nominal_voltage
    current_limit = np.full_like(tau, np.inf if move.current_max is None else move.current_max)
    reasons = np.zeros(tau.shape, dtype=np.uint32)
    margin = np.full_like(tau, np.inf)
    for bit, value, limit in (
        (VOLTAGE, voltage, voltage_limit),
        (CURRENT, peak_current, current_limit),
        (SPEED, peak_speed, p.max_speed),
        (GEARHEAD_TORQUE, peak_torque, p.max_torque),
        (THERMAL, dissipation, p.dissipation_limit),
        (WINDING, winding_rise, p.winding_limit),
    ):
        finite = np.isfinite(limit)
        if not np.any(finite):
            continue
        with np.errstate(divide="ignore", invalid="ignore"):
            head = np.where(finite, (limit - value) / limit, np.inf)
        margin = np.minimum(margin, head)
        reasons |= np.where(finite & (value > limit * (1.0 + LIMIT_RTOL)), np.uint32(bit), np.uint32(0))

    return {
        "gear_ratio": ratio,
        "eta": eta,
        "eta_opt": eta_opt,
        "fit": fit,
        "T_m": t_m,
        "tau_s": tau,
        "P_m": p_m,
        "psi_m": psi_m,
        "psi_io": psi_io,
        "psi_ir": psi_ir,
        "psi_iav": psi_iav,
        "rho": rho,
        "series_resistance": rho * p.resistance,
        "voltage": voltage,
        "voltage_fraction": k,
        "stall_current": stall_current,
        "peak_current": peak_current,
        "peak_speed": peak_speed,
        "peak_torque": peak_torque,
        "input_power_stall": psi_io * c,
        "input_power_peak": psi_ir * c,
        "input_power_avg": psi_iav * c,
        "motor_dissipation_avg": dissipation,
        "winding_temperature_rise": winding_rise,
        "min_move_time": min_time,
        "margin": margin,
        "required_rated_power": k2 * p_m,
        "voltage_limit": voltage_limit,
        "current_limit": current_limit,
        "reasons": reasons,
    }


_FLOAT_OUTPUTS = (
    "gear_ratio",
    "eta",
    "eta_opt",
    "fit",
    "T_m",
    "tau_s",
    "P_m",
    "psi_m",
    "psi_io",
    "psi_ir",
    "psi_iav",
    "rho",
    "series_resistance",
    "voltage",
    "voltage_fraction",
    "stall_current",
    "peak_current",
    "peak_speed",
    "peak_torque",
    "input_power_stall",
    "input_power_peak",
    "input_power_avg",
    "motor_dissipation_avg",
    "winding_temperature_rise",
    "min_move_time",
    "margin",
    "required_rated_power",
    "voltage_limit",
    "current_limit",
)


def _run(p: _Params, rho: FloatArray, move: MoveSpec, eta_objective: str, fit_objective: str) -> dict[str, np.ndarray]:
    """:func:`_block` over all candidates, block by block, into preallocated arrays."""
    n = rho.shape[0]
    out: dict[str, np.ndarray] = {name: np.empty(n) for name in _FLOAT_OUTPUTS}
    out["reasons"] = np.empty(n, dtype=np.uint32)
    for lo in range(0, n, BLOCK):
        sl = slice(lo, lo + BLOCK)
        res = _block(p.take(sl), rho[sl], move, eta_objective, fit_objective)
        for name, arr in out.items():
            arr[sl] = res[name]
    return out


def _auto_rho(p: _Params, move: MoveSpec, reasons0: np.ndarray) -> tuple[FloatArray, np.ndarray]:
    """Smallest ``rho`` making each candidate pass the limits monotone in ``rho`` (see the engine docstring).

    Returns ``rho`` (0 where none is needed or none exists) and a bool mask of the candidates for which no
    ``rho <= RHO_MAX`` works.
    """
    n = reasons0.shape[0]
    rho = np.zeros(n)
    fails = np.zeros(n, dtype=bool)
    lower = CURRENT | GEARHEAD_TORQUE | (0 if move.voltage_max is not None else VOLTAGE)  # fall with rho
    upper = SPEED | (VOLTAGE if move.voltage_max is not None else 0)  # rise with rho
    todo = np.flatnonzero((reasons0 & np.uint32(lower)) != 0)
    if todo.size == 0:
        return rho, fails
    sub = p.take(todo)

    def lower_ok(r: FloatArray) -> np.ndarray:
        return (_run(sub, r, move, "rated", "rated")["reasons"] & np.uint32(lower)) == 0

    reachable = lower_ok(np.full(todo.size, RHO_MAX))
    fails[todo[~reachable]] = True
    todo = todo[reachable]
    if todo.size == 0:
        return rho, fails
    sub = sub.take(reachable)
    s_hi = np.full(todo.size, np.log1p(RHO_MAX))
    s_lo = np.zeros(todo.size)
    for _ in range(_AUTO_ITERATIONS):
        mid = 0.5 * (s_lo + s_hi)
        ok = lower_ok(np.expm1(mid))
        s_hi = np.where(ok, mid, s_hi)
        s_lo = np.where(ok, s_lo, mid)
    r = np.expm1(s_hi)
    upper_ok = (_run(sub, r, move, "rated", "rated")["reasons"] & np.uint32(upper)) == 0
    rho[todo] = np.where(upper_ok, r, 0.0)
    fails[todo] = ~upper_ok
    return rho, fails


def _positive(x: FloatArray) -> np.ndarray:
    return np.isfinite(x) & (x > 0.0)


def evaluate_catalog(move: MoveSpec, catalog: CatalogArrays) -> EngineResult:
    """Implementation of :func:`motorsel.core.engine.evaluate`."""
    m, pr = catalog.motors, catalog.pairs
    n_m, n_p = len(m), len(pr)
    mi_parts, pi_parts, code_parts = [], [], []
    for code, kind in enumerate(COUPLINGS):
        if kind not in move.kinds:
            continue
        if kind == "gearhead":
            mi_parts.append(np.asarray(pr.motor_index, dtype=np.int64))
            pi_parts.append(np.arange(n_p, dtype=np.int64))
            code_parts.append(np.full(n_p, code, dtype=np.int8))
        else:
            mi_parts.append(np.arange(n_m, dtype=np.int64))
            pi_parts.append(np.full(n_m, -1, dtype=np.int64))
            code_parts.append(np.full(n_m, code, dtype=np.int8))
    mi = np.concatenate(mi_parts)
    pi = np.concatenate(pi_parts)
    code = np.concatenate(code_parts)
    n = mi.shape[0]
    is_gh = code == _GEARHEAD
    gh = np.where(is_gh, pi, 0)
    f64 = np.float64

    def motor(a: np.ndarray) -> FloatArray:
        return np.asarray(a, dtype=f64)[mi] if n_m else np.zeros(n)

    def pair(a: np.ndarray, default: float) -> FloatArray:
        if n_p == 0:
            return np.full(n, default)
        return np.where(is_gh, np.asarray(a, dtype=f64)[gh], default)

    q0, n0, i_rotor = motor(m.stall_torque), motor(m.no_load_speed), motor(m.rotor_inertia)
    r_m, v_n = motor(m.terminal_resistance), motor(m.nominal_voltage)
    gh_inertia = pair(pr.inertia, 0.0)
    # A gearhead whose input inertia the datasheet does not give (most FAULHABER rows) is evaluated with
    # zero gear inertia -- the paper's assumption 2 -- and marked, instead of being thrown away.
    gh_inertia_known = np.isfinite(gh_inertia)
    gh_inertia = np.where(gh_inertia_known, gh_inertia, 0.0)
    gh_ratio = pair(pr.ratio, 1.0)
    valid = _positive(q0) & _positive(n0) & _positive(i_rotor) & _positive(r_m) & _positive(v_n)
    valid &= (gh_inertia >= 0.0) & _positive(gh_ratio)

    all_valid = bool(np.all(valid))

    def clean(x: FloatArray) -> FloatArray:
        """``x`` where the row is valid, a harmless 1.0 elsewhere (those rows are zeroed at the end)."""
        return x if all_valid else np.where(valid, x, 1.0)

    max_speed = motor(m.max_speed)
    speed_known = _positive(max_speed)
    max_torque = pair(pr.max_intermittent_torque, np.inf)
    torque_known = ~is_gh | _positive(max_torque)
    unchecked = np.zeros(n, dtype=np.uint32)
    unchecked |= np.where(speed_known, np.uint32(0), np.uint32(SPEED))
    unchecked |= np.where(torque_known, np.uint32(0), np.uint32(GEARHEAD_TORQUE))
    unchecked |= np.where(gh_inertia_known, np.uint32(0), np.uint32(GEARHEAD_INERTIA))
    if move.dwell is not None:
        # Allowed average dissipation: from the thermal resistances and the max winding temperature where
        # the datasheet gives them (this accounts for the move's ambient); otherwise from the nominal (max.
        # continuous, "thermal limit") current, I_n^2 R_m -- the same check as RMS current <= I_n.
        t_max = motor(m.max_winding_temperature)
        r_th = motor(m.thermal_resistance_winding_housing) + motor(m.thermal_resistance_housing_ambient)
        by_rth = np.isfinite(t_max) & _positive(r_th)
        i_nom = motor(m.nominal_current)
        by_inom = ~by_rth & _positive(i_nom) & _positive(r_m)
        thermal_known = by_rth | by_inom
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            limit_rth = (t_max - move.ambient) / np.where(by_rth, r_th, 1.0)
            limit_inom = i_nom * i_nom * r_m
        diss_limit = np.where(by_rth, limit_rth, np.where(by_inom, limit_inom, np.inf))
        unchecked |= np.where(thermal_known, np.uint32(0), np.uint32(THERMAL))
    else:
        diss_limit = np.full(n, np.inf)

    # single-move winding check: needs the winding's time constant, R_wh and T_max (and R_ha with a dwell)
    tau_w = motor(m.thermal_time_constant_winding)
    r_wh = motor(m.thermal_resistance_winding_housing)
    r_ha = motor(m.thermal_resistance_housing_ambient)
    t_max_w = motor(m.max_winding_temperature)
    winding_known = _positive(tau_w) & _positive(r_wh) & np.isfinite(t_max_w)
    if move.dwell is not None:
        winding_known &= _positive(r_ha)
    unchecked |= np.where(winding_known, np.uint32(0), np.uint32(WINDING))
    winding_limit = np.where(winding_known, t_max_w - move.ambient, np.inf)

    r_clean = clean(r_m)
    if move.series_resistance == "rho":
        rho_in = np.full(n, float(move.series_value))
    elif move.series_resistance == "ohm":
        rho_in = float(move.series_value) / r_clean
    else:
        rho_in = np.zeros(n)
    params = _Params(
        stall_torque=clean(q0),
        no_load_speed=clean(n0),
        inertia=clean(i_rotor + gh_inertia),
        resistance=r_clean,
        nominal_voltage=clean(v_n),
        ratio=np.where(code == _GEARHEAD, clean(gh_ratio), 1.0),
        free=code == _GEAR,
        gearhead=is_gh,
        max_speed=np.where(speed_known, max_speed, np.inf),
        max_torque=np.where(is_gh & torque_known, max_torque, np.inf),
        dissipation_limit=diss_limit,
        winding_rth=np.where(winding_known, r_wh, 0.0),
        winding_rth_total=np.where(winding_known & (move.dwell is not None), r_wh + r_ha, 0.0),
        winding_tau=np.where(winding_known, tau_w, 1.0),
        winding_limit=winding_limit,
        rho_input=rho_in,
    )

    fit_objective = _FIT_PSI[move.objective]
    out = _run(params, rho_in, move, fit_objective, fit_objective)
    extra = np.zeros(n, dtype=np.uint32)
    if move.series_resistance == "auto":
        rho_auto, no_rho = _auto_rho(params, move, np.where(valid, out["reasons"], 0).astype(np.uint32))
        need = np.flatnonzero(rho_auto > 0.0)
        if need.size:
            redo = _run(params.take(need), rho_auto[need], move, fit_objective, fit_objective)
            for name, arr in out.items():
                arr[need] = redo[name]
        extra |= np.where(no_rho, np.uint32(NO_SERIES_RESISTANCE), np.uint32(0))

    reasons = out.pop("reasons") | extra
    overdriven = out["voltage_fraction"] > 1.0 + LIMIT_RTOL
    reasons |= np.where(overdriven & ~winding_known, np.uint32(OVERDRIVE), np.uint32(0))
    reasons |= np.where(valid, np.uint32(0), np.uint32(BAD_DATA))
    flagged = np.asarray(m.flagged, dtype=bool)[mi] if n_m else np.zeros(n, dtype=bool)
    if not move.include_flagged:
        reasons |= np.where(flagged, np.uint32(FLAGGED), np.uint32(0))
    invalid = np.flatnonzero(~valid)
    if invalid.size:
        for name in _FLOAT_OUTPUTS:
            out[name][invalid] = 0.0
        unchecked[invalid] = 0
    feasible = reasons == 0

    mass = motor(m.mass) + pair(pr.mass, 0.0)
    price = np.where(is_gh, np.nan, motor(m.price))
    key = {
        "rated": out["P_m"],
        "peak": out["input_power_peak"],
        "average": out["motor_dissipation_avg"],
        "time": out["min_move_time"],
        "mass": np.where(np.isfinite(mass), mass, np.inf),
        "price": np.where(np.isfinite(price), price, np.inf),
    }[move.objective]
    cand = np.flatnonzero(feasible)
    order = cand[np.lexsort((cand, -out["margin"][cand], key[cand]))]

    p_l = float(theory.load_power(move.distance, move.load_inertia, move.move_time))
    return EngineResult(
        motor_index=mi,
        pair_index=pi,
        coupling=code,
        P_l=np.full(n, p_l),
        feasible=feasible,
        reasons=reasons.astype(np.uint32),
        unchecked=unchecked,
        order=order.astype(np.int64),
        speed_limit=np.where(valid, params.max_speed, np.inf),
        torque_limit=np.where(valid, params.max_torque, np.inf),
        dissipation_limit=np.where(valid, diss_limit, np.inf),
        winding_rise_limit=np.where(valid, winding_limit, np.inf),
        mass=mass,
        price=price,
        **out,
    )
