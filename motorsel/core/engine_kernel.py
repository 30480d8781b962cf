"""Vectorised kernel of :mod:`motorsel.core.engine` (the model is documented there).

Candidates are processed in blocks of :data:`BLOCK` so that the temporaries of a block stay in cache.
Pure: numpy and :mod:`motorsel.core` only.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from motorsel.core import engine_rho, inductance, optimum, theory
from motorsel.core.candidates import build
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.engine_rho import RHO_MAX  # noqa: F401  (re-exported: axis_rho)
from motorsel.core.limits import LIMIT_RTOL, MOVE_LIMIT_BITS, Candidates, check, operating_point, tightened
from motorsel.core.numerics import FloatArray, ln_cosh_over_sq
from motorsel.core.shortest import fastest_ratio, longest_distance, shortest_time
from motorsel.core.spec import (
    BAD_DATA,
    COUPLINGS,
    FLAGGED,
    INDUCTANCE_NEGLECTED,
    NO_SERIES_RESISTANCE,
    EngineResult,
    MoveSpec,
    uses_paper_engine,
)

BLOCK = 1 << 14
"""Candidates per block."""


_FIT_PSI = {"rated": "rated", "peak": "peak", "average": "average", "time": "rated", "mass": "rated", "price": "rated"}
"""Which of the paper's optimisations sets the free-gear eta (and eta_opt, fit) for each ranking objective."""

_GEAR, _GEARHEAD, _DIRECT = (COUPLINGS.index(k) for k in ("gear", "gearhead", "direct"))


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
    p: Candidates, rho: FloatArray, move: MoveSpec, eta_objective: str, fit_objective: str, bits: int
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
    k_max = (move.voltage_max / (onep * p.nominal_voltage) if move.voltage_max is not None
             else np.full_like(tau, move.supply_fraction))  # fmt: skip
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

    # ---- the move at tau_s*, eta, and its limits
    op = operating_point(p, eta, ome, ratio, rho, ts_move, dist, move)
    solved_l = np.zeros(tau.shape)
    sel = inductance.selected(p)
    if sel.size:  # the winding inductance is a visible share of the move: the move with L, its ratio
        ratio, eta, ome = ratio.copy(), eta.copy(), ome.copy()
        free_l = inductance.ratio_selected(p, move, eta_objective)
        if free_l.size:
            ratio[free_l] = inductance.free_ratio(p.take(free_l), ratio[free_l], rho[free_l], move, eta_objective)
            eta[free_l] = theory.eta_from_gear(ratio[free_l], im[free_l], il)
            ome[free_l] = theory.one_minus_eta_from_gear(ratio[free_l], im[free_l], il)
        op_l, ok = inductance.operating_point(p.take(sel), ratio[sel], rho[sel], ts_move, dist, move)
        for key, val in op.items():
            val = np.array(val, copy=True)
            val[sel] = op_l[key]
            op[key] = val
        solved_l[sel] = ok
    psi_iav = op["psi_iav"]
    fit_psi = {"rated": op["psi_io"], "peak": op["psi_ir"], "average": psi_iav}[fit_objective]
    fit_opt = theory.psi(fit_objective, eta_opt, tau_s, 1.0 - eta_opt)
    fit = np.maximum(fit_psi / fit_opt, 1.0)  # >= 1 mathematically; clamp the last-ulp rounding
    reasons, margin = check(p, op, rho, move, bits)
    voltage_limit = (np.full_like(tau, move.voltage_max) if move.voltage_max is not None
                     else move.supply_fraction * onep * p.nominal_voltage)  # fmt: skip
    current_limit = np.full_like(tau, np.inf if move.current_max is None else move.current_max)
    return {
        **{name: op[name] for name in _OP_OUTPUTS},
        "gear_ratio": ratio,
        "eta": eta,
        "ome": ome,
        "eta_opt": eta_opt,
        "fit": fit,
        "rho": rho,
        "series_resistance": rho * p.resistance,
        "margin": margin,
        "voltage_limit": voltage_limit,
        "current_limit": current_limit,
        "reasons": reasons,
        "inductance_solved": solved_l,
    }


_OP_OUTPUTS = (
    "T_m",
    "tau_s",
    "P_m",
    "psi_m",
    "psi_io",
    "psi_ir",
    "psi_iav",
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
    "required_rated_power",
    "gearhead_rms_torque",
)

_FLOAT_OUTPUTS = (
    *_OP_OUTPUTS,
    "gear_ratio",
    "eta",
    "eta_opt",
    "fit",
    "rho",
    "series_resistance",
    "margin",
    "voltage_limit",
    "current_limit",
    "ome",
    "inductance_solved",
)
"""Every float array :func:`_block` returns (the operating point's, then the choice of ratio and limits')."""


def _run(
    p: Candidates,
    rho: FloatArray,
    move: MoveSpec,
    eta_objective: str,
    fit_objective: str,
    bits: int = MOVE_LIMIT_BITS,
) -> dict[str, np.ndarray]:
    """:func:`_block` over all candidates, block by block, into preallocated arrays."""
    n = rho.shape[0]
    out: dict[str, np.ndarray] = {name: np.empty(n) for name in _FLOAT_OUTPUTS}
    out["reasons"] = np.empty(n, dtype=np.uint32)
    for lo in range(0, n, BLOCK):
        sl = slice(lo, lo + BLOCK)
        res = _block(p.take(sl), rho[sl], move, eta_objective, fit_objective, bits)
        for name, arr in out.items():
            arr[sl] = res[name]
    return out


def _positive(x: FloatArray) -> np.ndarray:
    return np.isfinite(x) & (x > 0.0)


def evaluate_catalog(move: MoveSpec, catalog: CatalogArrays, resistance_factor: FloatArray | None = None,
                     subset: np.ndarray | None = None, light: bool = False, time_ratio: FloatArray | None = None,
                     extras: dict[str, np.ndarray] | None = None,
                     series_ratio: FloatArray | None = None) -> EngineResult:  # fmt: skip
    """Implementation of :func:`motorsel.core.engine.evaluate` (the winding at ``resistance_factor`` times
    ``R_25``, the candidates ``subset`` alone, see :func:`motorsel.core.candidates.build`; ``light``: without
    ``min_move_time``; ``time_ratio``: see :func:`_evaluate`).  ``extras`` (a dict, or None): filled with what
    :func:`with_min_move_time` needs besides the result, per candidate (``ome``: ``1 - eta`` as the kernel
    formed it; ``inductance_solved``).  ``series_ratio``: see :func:`motorsel.core.candidates.build`."""
    return _evaluate(move, catalog, resistance_factor, subset, light, time_ratio, extras, series_ratio)[0]


def with_min_move_time(move: MoveSpec, catalog: CatalogArrays, resistance_factor: FloatArray | None,
                       res: EngineResult, extras: dict[str, np.ndarray], series_ratio: FloatArray | None = None,
                       inductance_too: bool = True, times: bool = True) -> EngineResult:  # fmt: skip
    """``res`` (light evaluations of every candidate, each at its own ``resistance_factor``, with their ``extras``)
    with ``min_move_time`` and ``order`` as the full evaluation at those factors gives them: the same numbers
    (each candidate's depend on its own data alone), without solving every move again.  Not ``inductance_too``:
    the paper's shortest moves alone (:mod:`motorsel.core.warm_time` solves them with the inductance).  Not
    ``times``: the order alone (``min_move_time`` 0; not under the ``"time"`` objective)."""
    built = build(move, catalog, resistance_factor, series_ratio=series_ratio)
    params, valid = built.params, built.valid
    eval_params = params
    if move.objective == "time":  # the free gears at their fastest ratios, as _evaluate takes them
        gear = np.flatnonzero(params.free & valid)
        ratio = params.ratio.copy()
        ratio[gear] = res.gear_ratio[gear]
        eval_params = dataclasses.replace(params, ratio=ratio, free=np.zeros(len(params), dtype=bool))
    ok = np.flatnonzero(valid) if times else np.zeros(0, dtype=np.int64)
    l_solved = np.asarray(extras["inductance_solved"], dtype=bool)
    min_time = min_times(move, eval_params, ok, res.eta, extras["ome"], res.gear_ratio, res.rho,
                         l_solved & inductance_too)  # fmt: skip
    order = _order(move, built.rated_power, res.input_power_peak, res.motor_dissipation_avg, min_time, built.mass,
                   built.price, res.margin, res.feasible)  # fmt: skip
    return dataclasses.replace(res, min_move_time=min_time, order=order.astype(np.int64))


def min_times(move: MoveSpec, c: Candidates, ok: np.ndarray, eta: FloatArray, ome: FloatArray, ratio: FloatArray,
               rho: FloatArray, l_solved: np.ndarray) -> FloatArray:  # fmt: skip
    """The shortest move within every limit of the candidates ``ok`` at their ``ratio`` and ``rho`` (0 elsewhere);
    with the winding inductance where it was solved with it (``l_solved``)."""
    n = len(c)
    min_time = np.zeros(n)
    for lo in range(0, ok.size, BLOCK):  # in cache-sized blocks, as the kernel
        blk = ok[lo : lo + BLOCK]
        min_time[blk] = shortest_time(c.take(blk), eta[blk], ome[blk], ratio[blk], rho[blk], move.distance, move)
    in_ok = np.zeros(n, dtype=bool)
    in_ok[ok] = True
    sel = np.flatnonzero(l_solved & in_ok)
    if sel.size:  # with the winding inductance
        t_l, ok_l = inductance.shortest_time(c.take(sel), ratio[sel], rho[sel], move.distance, move, min_time[sel])
        min_time[sel] = np.where(ok_l, t_l, min_time[sel])  # (unsolved: the move without L)
    return min_time


def _order(move: MoveSpec, rated_power: FloatArray, peak: FloatArray, average: FloatArray, min_time: FloatArray,
           mass: FloatArray, price: FloatArray, margin: FloatArray, feasible: np.ndarray) -> np.ndarray:  # fmt: skip
    """The feasible candidates, best first for the objective."""
    key = {
        "rated": lambda: rated_power,  # the datasheet's P_m (a warm winding's is smaller)
        "peak": lambda: peak,
        "average": lambda: average,
        "time": lambda: min_time,
        "mass": lambda: np.where(np.isfinite(mass), mass, np.inf),
        "price": lambda: np.where(np.isfinite(price), price, np.inf),
    }[move.objective]()
    cand = np.flatnonzero(feasible)
    # (ties: the larger margin, to 12 digits -- an ideal gear at its range's end and the direct coupling differ by
    # an ulp -- then the candidate's index)
    return cand[np.lexsort((cand, -np.round(margin[cand], 12), key[cand]))]


def other_moves(
    move: MoveSpec, catalog: CatalogArrays, distances: FloatArray, times: FloatArray,
    resistance_factor: FloatArray | None = None,
) -> tuple[EngineResult, FloatArray, FloatArray]:  # fmt: skip
    """Implementation of :func:`motorsel.core.engine.other_moves`."""
    if not uses_paper_engine(move):  # (a servo drive's were the voltage drive's paper moves)
        raise ValueError("other_moves: the paper's engine only, not yet for a real axis, a servo drive or a "
                         "prescribed profile")  # fmt: skip
    res, c = _evaluate(move, catalog, resistance_factor)
    n = len(res)
    d = np.asarray(distances, dtype=np.float64)
    t = np.asarray(times, dtype=np.float64)
    t_out = np.zeros((n, d.size))
    d_out = np.zeros((n, t.size))
    ok = np.flatnonzero((res.reasons & np.uint32(BAD_DATA)) == 0)
    if ok.size and (d.size or t.size):
        ome = theory.one_minus_eta_from_gear(res.gear_ratio[ok], c.inertia[ok], move.load_inertia)
        args = (res.eta[ok], ome, res.gear_ratio[ok], res.rho[ok])
        for col, dist in enumerate(d):
            t_out[ok, col] = shortest_time(c.take(ok), *args, float(dist), move)
        for col, ts in enumerate(t):
            d_out[ok, col] = longest_distance(c.take(ok), *args, float(ts), move)
        lk = ok[c.inductance[ok] > 0.0]  # the candidates whose move is solved with the inductance
        if lk.size:
            cl, gl, rl = c.take(lk), res.gear_ratio[lk], res.rho[lk]
            for col, dist in enumerate(d):
                t_l, solved = inductance.shortest_time(cl, gl, rl, float(dist), move, t_out[lk, col])
                t_out[lk, col] = np.where(solved, t_l, t_out[lk, col])
            for col, ts in enumerate(t):
                op, solved = inductance.operating_point(cl, gl, rl, float(ts), 1.0, move)
                d_l = longest_distance(cl, None, None, gl, rl, float(ts), move, op=op)
                d_out[lk, col] = np.where(solved, d_l, d_out[lk, col])
    return res, t_out, d_out


def _evaluate(move: MoveSpec, catalog: CatalogArrays, resistance_factor: FloatArray | None = None,
              subset: np.ndarray | None = None, light: bool = False, time_ratio: FloatArray | None = None,
              extras: dict[str, np.ndarray] | None = None,
              series_ratio: FloatArray | None = None) -> tuple[EngineResult, Candidates]:  # fmt: skip
    """The evaluation and the candidates it was solved for (``extras``: see :func:`evaluate_catalog`).
    ``time_ratio`` (one per candidate built, used at the free gears): under the ``"time"`` objective, the free
    gear's fastest ratios already found for this move at these resistance factors (``EngineResult.gear_ratio`` of
    an evaluation of the same candidates, e.g. the warm winding's last light pass), taken instead of searching
    again; each candidate's search depends on its own data alone, so they are the ratios the search gives.  Under
    the other objectives: the free gears' ratios to evaluate, not searched (their own winding's ratio search,
    :mod:`motorsel.core.engine_free`)."""
    built = build(move, catalog, resistance_factor, subset, series_ratio)
    mi, pi, code, valid = built.motor_index, built.pair_index, built.coupling, built.valid
    unchecked, params = built.unchecked, built.params
    n, rho_in = len(mi), params.rho_input
    diss_limit, winding_limit = params.dissipation_limit, params.winding_limit
    fit_objective = _FIT_PSI[move.objective]
    eval_params = params
    if time_ratio is not None and move.objective != "time":  # the free gears at the ratios given, not searched
        gear = np.flatnonzero(params.free & valid)
        ratio = params.ratio.copy()
        ratio[gear] = time_ratio[gear]
        eval_params = dataclasses.replace(params, ratio=ratio, free=np.zeros(n, dtype=bool))
    elif move.objective == "time":
        # the free gear at the ratio whose move is shortest within every limit (at the given rho; with
        # "auto", at rho = 0, after which rho makes that ratio feasible if needed)
        gear = np.flatnonzero(params.free & valid)
        if gear.size:
            if time_ratio is not None:
                g_fast = time_ratio[gear]
            else:
                g_fast, _, t_fast = fastest_ratio(params.take(gear), rho_in[gear], move.distance, move)
                sub_l = inductance.ratio_selected(params.take(gear), move, "time")  # the fastest ratio with L
                if sub_l.size:
                    g_fast[sub_l] = inductance.free_ratio(
                        params.take(gear[sub_l]), g_fast[sub_l], rho_in[gear[sub_l]], move, "time", guess=t_fast[sub_l]
                    )
            ratio = params.ratio.copy()
            ratio[gear] = g_fast
            eval_params = dataclasses.replace(params, ratio=ratio, free=np.zeros(n, dtype=bool))
    out = _run(eval_params, rho_in, move, fit_objective, fit_objective)
    extra = np.zeros(n, dtype=np.uint32)
    if move.series_resistance == "auto":
        # sized for the headroom asked (move.series_margin): on the limits scaled by 1 - margin
        p_a, move_a = tightened(eval_params, move, move.series_margin)
        reasons_a = out["reasons"] if move_a is move else _run(p_a, rho_in, move_a, fit_objective, fit_objective)[
            "reasons"]  # fmt: skip
        rho_auto, no_rho = engine_rho.auto_rho(
            p_a, move_a, np.where(valid, reasons_a, 0).astype(np.uint32),
            lambda c, r, bits=MOVE_LIMIT_BITS: _run(c, r, move_a, fit_objective, fit_objective, bits),
        )  # fmt: skip
        no_rho &= out["reasons"] != 0  # (feasible without one, but short of the headroom: the ranking says so)
        need = np.flatnonzero(rho_auto > 0.0)
        if need.size:
            redo = _run(eval_params.take(need), rho_auto[need], move, fit_objective, fit_objective)
            for name, arr in out.items():
                arr[need] = redo[name]
        extra |= np.where(no_rho, np.uint32(NO_SERIES_RESISTANCE), np.uint32(0))

    # the shortest move within every limit, at the chosen ratio and rho
    ome = out.pop("ome")
    l_solved = out.pop("inductance_solved") > 0.0
    if extras is not None:
        extras.update(ome=ome, inductance_solved=l_solved)
    ok = np.flatnonzero(valid) if not light else np.zeros(0, dtype=np.int64)
    min_time = min_times(move, eval_params, ok, out["eta"], ome, out["gear_ratio"], out["rho"], l_solved)
    unchecked = np.where(l_solved, unchecked & np.uint32(~INDUCTANCE_NEGLECTED & 0xFFFFFFFF), unchecked)
    # where the move with L could not be solved (inductive.UNDERDAMPED, NO_CONVERGENCE) the paper's move stands: say so
    unchecked |= np.where((params.inductance > 0.0) & ~l_solved, np.uint32(INDUCTANCE_NEGLECTED), np.uint32(0))
    out["min_move_time"] = min_time

    out["gearhead_rms_torque"] = np.where(params.gearhead, out["gearhead_rms_torque"], 0.0)  # a gearhead's only
    out["P_m"] = np.where(valid, built.rated_power, 0.0)  # the datasheet's (25 degC); T_m, tau_s, psi: warm
    reasons = out.pop("reasons") | extra
    reasons |= np.where(valid, np.uint32(0), np.uint32(BAD_DATA))
    flagged = built.flagged
    if not move.include_flagged:
        reasons |= np.where(flagged, np.uint32(FLAGGED), np.uint32(0))
    invalid = np.flatnonzero(~valid)
    if invalid.size:
        for name in out:
            out[name][invalid] = 0.0
        unchecked[invalid] = 0
    feasible = reasons == 0

    mass, price = built.mass, built.price
    order = _order(move, built.rated_power, out["input_power_peak"], out["motor_dissipation_avg"],
                   out["min_move_time"], mass, price, out["margin"], feasible)  # fmt: skip

    p_l = float(theory.load_power(move.distance, move.load_inertia, move.move_time))
    result = EngineResult(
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
        gearhead_continuous_limit=np.where(valid, params.max_continuous_torque, np.inf),
        mass=mass,
        price=price,
        **out,
    )
    return result, eval_params
