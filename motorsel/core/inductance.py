"""The paper engine's move with the winding inductance: the operating point, the free gear's ratio and the
shortest move of the candidates whose electrical time constant ``L / R`` is a visible share of the move.

:mod:`motorsel.core.moves.inductive` solves the time-optimal voltage-drive move with ``L`` (``+U, -U, +U``,
two switches; ``docs/inductance.md``).  This module puts it where the paper's closed form stands in the
engine: :func:`operating_point` returns the same quantities as :func:`motorsel.core.limits.operating_point`
(so :func:`motorsel.core.limits.check` judges them against the same limits), :func:`free_ratio` chooses the
free gear's ratio for the objective with ``L`` (a scan of ``ln G`` and golden-section steps), and
:func:`shortest_time` the shortest move within every limit.

Which candidates: those with ``Candidates.inductance > 0``, which :func:`motorsel.core.candidates.build` sets
where the datasheet gives ``L`` and ``L / R`` exceeds :data:`SOLVE_SHARE` of the move time or of the motor's
``T_m`` (below both the voltage changes by less than about 0.3 % and the peak current by less than about 1 %,
measured in ``tests/test_engine_inductance.py``, and the paper's move stands).

Kept from the paper with ``L``: ``T_m``, ``tau_s``, the ``psi``'s and ``fit`` are the paper's normalised
quantities of the same ratio (they have no meaning with ``L``); every physical quantity (voltage, currents,
speed, torques, powers, heat) is the inductive move's.

Pure: numpy and :mod:`motorsel.core` only; SI.
"""

from __future__ import annotations

import math

import numpy as np

from motorsel.core import theory
from motorsel.core.limits import LIMIT_RTOL, Candidates, check, heat, voltage_scale_limit
from motorsel.core.limits import operating_point as paper_point
from motorsel.core.moves import inductive
from motorsel.core.numerics import FloatArray
from motorsel.core.shortest import _log_usage_slope
from motorsel.core.spec import INDUCTANCE_SOLVE_SHARE as SOLVE_SHARE
from motorsel.core.spec import MoveSpec

_SCAN = 7  # ratios of the free gear's scan, over ln G0 -+ span (G0: the paper's ratio)
_SPAN_PER_SHARE = 10.0  # span = 10 L / (R T), within [0.05, 1.5]: the optimum moves by at most 1.5 L / (R T)
_SPAN_MIN, _SPAN_MAX = 0.05, 1.5  # (measured on the bundled examples: ln G by 0.36 at L / (R T) = 0.26)
_TIME_ITER = 60
_SECANT = 8  # secant steps of the shortest move before the bracketed route
_F_TOL = 1e-10  # |ln usage| accepted as at the limit
_SPAN = 60.0  # the bracket of the shortest move: within e^60 of the guess

RATIO_SHARE = 1e-2
"""``L / R`` over the move time above which the free gear's least-voltage ratio is chosen again with the inductance
(the other objectives: always, :func:`ratio_selected`); below it the paper's ratio is kept (the optimum moves by
less than ``1.5 L / (R T)`` in ``ln G``, and the objective is flat there: the paper's ratio costs it less than
about 1e-4, measured in ``tests/test_engine_inductance.py``)."""


def selected(c: Candidates) -> np.ndarray:
    """Indices of the candidates whose move is solved with the inductance."""
    return np.flatnonzero(c.inductance > 0.0)


def ratio_selected(c: Candidates, move: MoveSpec, objective: str) -> np.ndarray:
    """Indices of the free gears whose ratio is chosen with the inductance for ``objective``: every one solved with
    it for "peak", "average" and "time" (their optimum follows the peak current, which the inductance changes at
    first order: on the RE 40 at 0.46 % the fastest ratio moves by 6 % in ``ln G``); above :data:`RATIO_SHARE`
    for the least voltage ("rated", "mass", "price"), which is flat at its optimum."""
    share = SOLVE_SHARE if objective in ("peak", "average", "time") else RATIO_SHARE
    return np.flatnonzero(c.free & (c.inductance > share * move.move_time * c.resistance))


def _motor_constants(c: Candidates) -> tuple[FloatArray, FloatArray]:
    """``(k_t, k_e)``: the engine's ideal motor, ``k_t = Q_mo R / V_n``, ``k_e = V_n / N_m_inf``."""
    return c.stall_torque * c.resistance / c.nominal_voltage, c.nominal_voltage / c.no_load_speed


def solve(
    c: Candidates, ratio: FloatArray, rho: FloatArray, move_time: FloatArray | float, distance: FloatArray | float,
    move: MoveSpec, k_max: FloatArray | None = None,
) -> inductive.InductiveResult:  # fmt: skip
    """The inductive move of each candidate at gear ``ratio`` and series resistance ``rho`` (``R (1 + rho)`` in
    the circuit, ``k`` relative to ``(1 + rho) V_n`` as in the paper engine)."""
    kt, ke = _motor_constants(c)
    onep = 1.0 + rho
    j = c.inertia + move.load_inertia / (ratio * ratio)
    return inductive.solve(onep * c.resistance, c.inductance, kt, j, ratio * np.asarray(distance, dtype=np.float64),
                           move_time, onep * c.nominal_voltage, k_max=k_max, k_e=ke)  # fmt: skip


def operating_point(
    c: Candidates, ratio: FloatArray, rho: FloatArray, move_time: FloatArray | float, distance: FloatArray | float,
    move: MoveSpec,
) -> tuple[dict[str, FloatArray], np.ndarray]:  # fmt: skip
    """Every quantity of :func:`motorsel.core.limits.operating_point` for the move with the inductance, and a bool
    array: solved (elsewhere the paper's values, with ``L = 0``, are returned).

    The physical quantities follow from the inductive move: voltage ``U = k (1 + rho) V_n``; the peak current
    ``max |i|`` (continuous: no plug jump); the torque the gear transmits at that instant ``G (1 - eta) k_t
    max|i|`` (the load's share of the motor torque at every instant, inertia only); the peak supply power ``U
    max|i|``; the copper loss ``int R (1 + rho) i^2 dt``, of which the motor's share ``1 / (1 + rho)`` heats it.
    """
    ts = np.asarray(move_time, dtype=np.float64)
    il = move.load_inertia
    eta = theory.eta_from_gear(ratio, c.inertia, il)
    ome = theory.one_minus_eta_from_gear(ratio, c.inertia, il)
    op = paper_point(c, eta, ome, ratio, rho, ts, distance, move)
    sol = solve(c, ratio, rho, ts, distance, move)
    ok = sol.feasible
    kt, _ = _motor_constants(c)
    onep = 1.0 + rho
    t = np.broadcast_to(ts, ok.shape)
    k = sol.k
    p_in = sol.copper_loss / t  # the supply's net energy is all copper loss: both ends at rest
    p_move = p_in / onep
    diss, rise = heat(c, p_move, t, move)
    stall = k * c.nominal_voltage / c.resistance
    new = {
        "voltage": sol.voltage,
        "voltage_fraction": k,
        "k2": k * k,
        "stall_current": stall,
        "peak_current": sol.peak_current,
        "peak_speed": sol.peak_speed,
        "peak_torque": ratio * ome * kt * sol.peak_current,
        "input_power_stall": sol.voltage * stall,
        "input_power_peak": sol.voltage * sol.peak_current,
        "input_power_avg": p_in,
        "motor_dissipation_avg": diss,
        "gearhead_rms_torque": ratio * ome * kt * np.sqrt(np.maximum(diss, 0.0) / c.resistance),
        "winding_temperature_rise": rise,
        "required_rated_power": k * k * op["P_m"],
        "p_move": p_move,
    }
    for key, val in new.items():
        op[key] = np.where(ok, val, op[key])
    return op, ok


def _score(c: Candidates, op: dict[str, FloatArray], rho: FloatArray, move: MoveSpec, objective: str) -> FloatArray:
    """What the free gear minimises with ``L``: ``ln k`` ("rated": the least voltage); for "peak" and "average"
    ``ln`` of the peak supply power or the motor's heat where the voltage is within its limit, and above
    every such value, by the excess, where it is not (the constrained optimum, as the paper engine's)."""
    k = op["voltage_fraction"]
    with np.errstate(divide="ignore", invalid="ignore"):
        if objective == "rated":
            return np.log(k)
        val = np.log(op["input_power_peak"] if objective == "peak" else op["motor_dissipation_avg"])
        over = np.log(k / voltage_scale_limit(c, rho, move))
    return np.where(over > LIMIT_RTOL, 1e3 + over, val)


def _vertex(x: FloatArray, f: FloatArray) -> tuple[FloatArray, np.ndarray]:
    """Per row of the evenly spaced grid ``x`` (n, m) with values ``f``: the vertex of the parabola through the
    smallest value and its two neighbours (the best grid point where that is at an end, or not convex), and the
    grid step."""
    n, m = x.shape
    rows = np.arange(n)
    j = np.argmin(f, axis=1)
    jc = np.clip(j, 1, m - 1 - 1)
    fm, f0, fp = f[rows, jc - 1], f[rows, jc], f[rows, jc + 1]
    h = x[:, 1] - x[:, 0]
    with np.errstate(all="ignore"):
        den = fm - 2.0 * f0 + fp
        shift = 0.5 * h * (fm - fp) / den
    ok = np.isfinite(shift) & (den > 0.0) & (np.abs(shift) <= h) & (j == jc)
    return np.where(ok, x[rows, jc] + np.where(ok, shift, 0.0), x[rows, j]), h


def free_ratio(c: Candidates, ratio0: FloatArray, rho: FloatArray, move: MoveSpec, objective: str,
               guess: FloatArray | None = None) -> FloatArray:  # fmt: skip
    """The free gear's ratio with the inductance for ``objective`` ("rated", "peak", "average", or "time": the
    shortest move within every limit, from ``guess``, the shortest move without ``L`` at ``ratio0``): a scan of
    :data:`_SCAN` ratios over ``ln ratio0 -+ span`` within ``[ratio_min, ratio_max]`` (``span`` grows with
    ``L / (R T)``), the vertex of the parabola through the best three, a finer scan around it and its vertex.
    ``ratio0`` is the paper's (``L = 0``) ratio; the result is the best ratio evaluated, so never worse than it.
    """
    n = len(c)

    def score(lng: FloatArray) -> FloatArray:
        """The objective at each row's ratios ``exp(lng)`` (n, m), in one solve."""
        m = lng.shape[1]
        rep = np.repeat(np.arange(n), m)
        cc, rr = c.take(rep), rho[rep]
        if objective == "time":
            t, ok = shortest_time(cc, np.exp(lng.reshape(-1)), rr, move.distance, move, np.repeat(guess, m))
            good = ok & (t > 0.0)
            return np.where(good, np.log(np.where(good, t, 1.0)), np.inf).reshape(n, m)
        op, ok = operating_point(cc, np.exp(lng.reshape(-1)), rr, move.move_time, move.distance, move)
        return np.where(ok, _score(cc, op, rr, move, objective), np.inf).reshape(n, m)

    return _search(c, ratio0, move, score)


def _search(c: Candidates, ratio0: FloatArray, move: MoveSpec, score) -> FloatArray:
    """The ratio minimising ``score`` (of ``ln G``, rows of candidates): see :func:`free_ratio`."""
    n = len(c)
    lo_b, hi_b = math.log(move.ratio_min), math.log(move.ratio_max)
    x0 = np.log(ratio0)
    span = np.clip(_SPAN_PER_SHARE * c.inductance / (c.resistance * move.move_time), _SPAN_MIN, _SPAN_MAX)
    a = np.clip(x0 - span, lo_b, hi_b)
    b = np.clip(x0 + span, lo_b, hi_b)
    grid = a[:, None] + (b - a)[:, None] * np.linspace(0.0, 1.0, _SCAN)[None, :]
    s_grid = score(grid)
    x1, h = _vertex(grid, s_grid)
    fine = np.clip(x1[:, None] + h[:, None] * np.linspace(-0.5, 0.5, 5)[None, :], lo_b, hi_b)
    s_fine = score(fine)
    x2, _ = _vertex(fine, s_fine)
    ends = np.stack([x0, x2], axis=1)
    pts = np.concatenate([ends, grid, fine], axis=1)
    vals = np.concatenate([score(ends), s_grid, s_fine], axis=1)
    return np.exp(pts[np.arange(n), np.argmin(vals, axis=1)])


def _log_usage(c: Candidates, ratio: FloatArray, rho: FloatArray, t: FloatArray, distance: FloatArray,
               move: MoveSpec) -> tuple[FloatArray, np.ndarray, FloatArray]:  # fmt: skip
    """``ln`` of the largest value/limit ratio of the move in ``t`` with the inductance (``<= 0``: within every
    limit), whether it was solved, and its average motor dissipation (over the cycle with a dwell)."""
    op, ok = operating_point(c, ratio, rho, t, distance, move)
    _, margin = check(c, op, rho, move)
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.log(np.maximum(1.0 - margin, 1e-300))
    # the overdrive rule (k <= 1 on an unchecked winding) is a limit on k too
    od = np.where(np.isfinite(c.winding_limit), -np.inf, np.log(np.maximum(op["voltage_fraction"], 1e-300)))
    return np.maximum(f, od), ok, op["motor_dissipation_avg"]


def shortest_time(c: Candidates, ratio: FloatArray, rho: FloatArray, distance: FloatArray | float, move: MoveSpec,
                  guess: FloatArray, heat: FloatArray | None = None) -> tuple[FloatArray, np.ndarray]:  # fmt: skip
    """The shortest move [s] over ``distance`` within every limit of ``move``, with the inductance, at the fixed
    ``ratio`` and ``rho``; and whether it was solved (elsewhere 0).  ``heat`` (an array of ``len(c)``, if given):
    filled with that move's average motor dissipation [W] where it was solved (the warm winding's iteration,
    :mod:`motorsel.core.warm_time`).

    Each limit's value falls as the move gets slower (as in :mod:`motorsel.core.shortest`; tested on a grid of
    times), so the answer is the root of ``f``, the largest ``ln(value / limit)``, in ``ln T``.  From ``guess``
    (the shortest move without ``L``, which ``L`` shifts by about ``L / R``): a Newton step with the paper's
    slope of ``f`` (:func:`motorsel.core.shortest._log_usage_slope`, closed form), then secant steps; a candidate
    not converged after :data:`_SECANT` of them (a change of the binding limit in between) is bracketed by steps
    that double and solved by the Illinois method.  Accepted at ``|f| <= 1e-10`` (the limit checks allow 1e-9).
    """
    n = len(c)
    dist = np.broadcast_to(np.asarray(distance, dtype=np.float64), (n,)).copy()
    good = np.isfinite(guess) & (guess > 0.0)
    x0 = np.log(np.where(good, guess, 1.0))
    t0 = np.exp(x0)
    f0, ok, h0 = _log_usage(c, ratio, rho, t0, dist, move)
    good &= ok
    out = np.where(good & (np.abs(f0) <= _F_TOL), t0, 0.0)
    if heat is not None:
        heat[:] = h0
    act = np.flatnonzero(good & (np.abs(f0) > _F_TOL))
    if act.size == 0:
        return out, good
    eta = theory.eta_from_gear(ratio[act], c.inertia[act], move.load_inertia)
    ome = theory.one_minus_eta_from_gear(ratio[act], c.inertia[act], move.load_inertia)
    _, slope = _log_usage_slope(c.take(act), eta, ome, ratio[act], rho[act], t0[act], dist[act], move)
    xa, fa = x0[act], f0[act]
    xb = xa - np.clip(fa / np.where(slope < 0.0, slope, -1.0), -0.7, 0.7)
    live = np.arange(act.size)
    fb, okb, hb = _log_usage(c.take(act), ratio[act], rho[act], np.exp(xb), dist[act], move)
    for _ in range(_SECANT):
        done = okb & (np.abs(fb) <= _F_TOL)
        out[act[live[done]]] = np.exp(xb[done])
        if heat is not None:
            heat[act[live[done]]] = hb[done]
        keep = ~done & okb & np.isfinite(fb)
        live, xa, fa, xb, fb = live[keep], xa[keep], fa[keep], xb[keep], fb[keep]
        if live.size == 0:
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            xn = xb - fb * (xb - xa) / (fb - fa)
        xn = np.where(np.isfinite(xn) & (np.abs(xn - xb) <= 0.7), xn, xb - np.sign(fb) * 0.05)
        xa, fa = xb, fb
        idx = act[live]
        fb, okb, hb = _log_usage(c.take(idx), ratio[idx], rho[idx], np.exp(xn), dist[idx], move)
        xb = xn
    rest = act[out[act] == 0.0]  # not converged, or the usage could not be evaluated on the way
    if rest.size:
        t_r, ok_r, h_r = _bracketed(c.take(rest), ratio[rest], rho[rest], dist[rest], x0[rest], f0[rest], h0[rest],
                                    move)  # fmt: skip
        out[rest] = t_r
        if heat is not None:
            heat[rest] = h_r
        good[rest] &= ok_r
    good &= out > 0.0
    return out, good


def _bracketed(sub: Candidates, g: FloatArray, r: FloatArray, d: FloatArray, x0: FloatArray, f0: FloatArray,
               h0: FloatArray, move: MoveSpec) -> tuple[FloatArray, np.ndarray, FloatArray]:  # fmt: skip
    """:func:`shortest_time`'s safe route from ``(ln T0, f(T0))`` (``h0``: the dissipation there): steps that
    double to a bracket, then Illinois.  ``(T, solved, dissipation)``."""
    act = np.arange(len(sub))
    c = sub
    up = f0 > 0.0  # too fast: the root lies above the guess
    step = np.maximum(2.0 * c.inductance / (c.resistance * np.exp(x0)), 1e-3)
    x_in, f_in, h_in = x0.copy(), f0.copy(), h0.copy()  # the end on the guess's side
    x_out, f_out, h_out = x_in.copy(), f_in.copy(), h_in.copy()  # the far end, moved out until the sign changes
    ok_a = np.ones(act.size, dtype=bool)
    for _ in range(_TIME_ITER):
        i = np.flatnonzero(ok_a & ((f_out > 0.0) == up))
        if i.size == 0:
            break
        x_in[i], f_in[i], h_in[i] = x_out[i], f_out[i], h_out[i]
        x_out[i] = x_out[i] + np.where(up[i], step[i], -step[i])
        step[i] *= 2.0
        beyond = np.abs(x_out[i] - x0[i]) > _SPAN  # nothing within e^60 of the guess: not solved
        ok_a[i[beyond]] = False
        i = i[~beyond]
        if i.size == 0:
            continue
        f_out[i], oki, h_out[i] = _log_usage(sub.take(i), g[i], r[i], np.exp(x_out[i]), d[i], move)
        ok_a[i] &= oki
    ok_a &= (f_out > 0.0) != up
    x_lo, fl = np.where(up, x_in, x_out), np.where(up, f_in, f_out)  # infeasible end (f > 0)
    x_hi, fh = np.where(up, x_out, x_in), np.where(up, f_out, f_in)  # feasible end (f <= 0)
    h_hi = np.where(up, h_out, h_in)
    side = np.zeros(act.size, dtype=np.int64)
    fin = ~ok_a | (fh >= -1e-10)
    for _ in range(_TIME_ITER):  # Illinois: keeps the feasible end x_hi
        i = np.flatnonzero(~fin)
        if i.size == 0:
            break
        xm = (x_lo[i] * fh[i] - x_hi[i] * fl[i]) / (fh[i] - fl[i])
        xm = np.where(np.isfinite(xm) & (xm > x_lo[i]) & (xm < x_hi[i]), xm, 0.5 * (x_lo[i] + x_hi[i]))
        fm, oki, hm = _log_usage(sub.take(i), g[i], r[i], np.exp(xm), d[i], move)
        ok_a[i] &= oki
        feas = fm <= 0.0
        x_hi[i], x_lo[i] = np.where(feas, xm, x_hi[i]), np.where(feas, x_lo[i], xm)
        h_hi[i] = np.where(feas, hm, h_hi[i])
        fh[i] = np.where(feas, fm, np.where(side[i] == -1, 0.5 * fh[i], fh[i]))
        fl[i] = np.where(feas, np.where(side[i] == 1, 0.5 * fl[i], fl[i]), fm)
        side[i] = np.where(feas, 1, -1)
        fin[i] |= ~oki | (feas & (fm >= -1e-10)) | (x_hi[i] - x_lo[i] <= 1e-12)
    return np.where(ok_a, np.exp(np.where(ok_a, x_hi, 0.0)), 0.0), ok_a, h_hi


__all__ = ["RATIO_SHARE", "SOLVE_SHARE", "free_ratio", "operating_point", "ratio_selected", "selected", "shortest_time",
           "solve"]
