"""The free gear's ratio of the real-axis engine (:mod:`motorsel.core.engine_axis`): per candidate, the ratio in
``[ratio_min, ratio_max]`` that minimises the objective's power (rated: the least voltage scale ``k``; peak:
``U I_peak``; average: the copper loss), the worse of the move's directions (a cycle's heat: every move's),
vectorised over the candidates (docs/axes.md).

Pure: numpy and :mod:`motorsel.core` only; SI.
"""

from __future__ import annotations

import math

import numpy as np

from motorsel.core.axis_checks import Setup, Sub
from motorsel.core.moves import bangbang
from motorsel.core.numerics import FloatArray

_SCAN = 9  # ratios of the coarse scan of the free gear
_GOLDEN = 40  # most parabolic / golden-section steps of the free gear's ratio (to a bracket of _RATIO_TOL)
_RATIO_TOL = 1e-5  # width of the parabolic search's final bracket in ln G (then Newton on the slope)
_POLISH_H = 3e-5  # central-difference step of that Newton in ln G
SCAN_NEWTON = True
"""The free gear: Newton from the scan's parabola first (False: the safeguarded search alone, the reference of
``tests/test_free_ratio_start.py``)."""
_START_NEWTON = 4  # most Newton steps from a start (the warm winding's previous pass; then searched afresh)
_START_STEP = 0.1  # the largest step from a start in ln G (beyond: searched afresh)
_START_TOL = 1e-5  # a step from a start this small ends it (the fresh search's final bracket)

def _objective(sub: Sub, ratio: FloatArray, objective: str) -> FloatArray:
    """The quantity the free gear minimises, the worse of the directions (inf where the move fails)."""
    worst = np.zeros(ratio.shape)
    total = bool(sub.s.move.cycle) and objective == "average"  # a cycle's heat: every move's
    for r in sub.solve_all(ratio, sub.s.move.move_time, search=True).values():  # k, copper loss only
        if objective == "peak":
            value = r.k * sub.motor.nominal_voltage * r.peak_current
        elif objective == "average":
            value = r.copper_loss
        else:
            value = r.k
        # (CLAMP: a servo drive's current limit cannot make the move at that ratio at any voltage, or cannot even
        # start or hold the load: its k is 0 or the arbitrary one that runs all of the move at the limit)
        bad = (r.reasons & (bangbang.JAM | bangbang.BAD_INPUT | bangbang.NO_CONVERGENCE | bangbang.CLAMP)) != 0
        value = np.where(bad, np.inf, value)
        worst = worst + value if total else np.maximum(worst, value)
    return worst


def free_ratio(s: Setup, idx: np.ndarray, objective: str, start: FloatArray | None = None) -> FloatArray:
    """The free gear's ratio for candidates ``idx``: a scan of ``ln G``, then Newton on the objective's slope
    from the vertex of the parabola through the best scan point and its neighbours, within their bracket
    (:func:`_from_start`); where that is not clean, successive parabolic interpolation on the best point and its
    neighbours, safeguarded by golden-section steps (Brent's rule: a parabolic step must land inside the bracket
    and move less than half the step before last), to a bracket of ``_RATIO_TOL``, then :func:`_polish`.

    ``start`` (one per candidate, or None): the ratios found for the same candidates at a nearby resistance
    (the warm winding's previous pass).  From each, Newton on the objective's slope (:func:`_from_start`);
    a candidate where that is not clean (a step beyond ``_START_STEP``, no positive curvature, a value that
    is not finite, a start near but not at an end of the range, no convergence in ``_START_NEWTON`` steps) is
    searched afresh."""
    move = s.move
    n = idx.size
    a0, b0 = math.log(move.ratio_min), math.log(move.ratio_max)
    if a0 == b0:
        return np.full(n, move.ratio_min)
    if start is not None:
        with np.errstate(divide="ignore", invalid="ignore"):  # (a start <= 0 or nan is not usable: searched afresh)
            x0 = np.log(np.asarray(start, dtype=np.float64))
        x, done = _from_start(s, idx, x0, a0, b0, _obj_name(objective))
        rest = np.flatnonzero(~done)
        if rest.size:
            x[rest] = np.log(free_ratio(s, idx[rest], objective))
        return np.exp(x)
    obj = _obj_name(objective)
    sub = s.take(idx)
    grid = np.linspace(a0, b0, _SCAN)
    # the whole scan in one solve (fewer, larger array operations)
    flat = _objective(s.take(np.tile(idx, _SCAN)), np.repeat(np.exp(grid), n), obj)
    vals = flat.reshape(_SCAN, n).T
    j = np.argmin(vals, axis=1)
    rows = np.arange(n)
    jl, jr = np.maximum(j - 1, 0), np.minimum(j + 1, _SCAN - 1)
    a, b, x = grid[jl], grid[jr], grid[j].copy()
    fa, fb, fx = vals[rows, jl], vals[rows, jr], vals[rows, j].copy()
    # Newton on the slope from the vertex of the parabola through the best scan point and its neighbours (an
    # end of the range where that is best), within their bracket; Brent's search where that is not clean
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        den = fa - 2.0 * fx + fb
        vertex = x + 0.5 * (grid[1] - grid[0]) * (fa - fb) / den
    inner = (j > 0) & (j < _SCAN - 1)
    x0 = np.where(inner, np.where(np.isfinite(vertex) & (den > 0.0), vertex, np.nan), x)
    xs, done = _from_start(s, idx, x0, a0, b0, obj, a, b) if SCAN_NEWTON else (x, np.zeros(n, dtype=bool))
    fx = np.where(done, np.inf, fx)  # (Brent's search and its polish for the others alone)
    step = np.full(n, b0 - a0)  # the step before last (Brent)
    last = np.full(n, b0 - a0)
    cgold = (3.0 - math.sqrt(5.0)) / 2.0
    act = np.flatnonzero(np.isfinite(fx))
    for _ in range(_GOLDEN):
        act = act[(b[act] - a[act]) > _RATIO_TOL]
        if act.size == 0:
            break
        aa, bb, xx, fla, flb, flx = a[act], b[act], x[act], fa[act], fb[act], fx[act]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            p1 = (xx - aa) ** 2 * (flx - flb) - (xx - bb) ** 2 * (flx - fla)
            q1 = (xx - aa) * (flx - flb) - (xx - bb) * (flx - fla)
            u = xx - 0.5 * p1 / q1
        d = u - xx
        para = np.isfinite(u) & (u > aa) & (u < bb) & (np.abs(d) < 0.5 * np.abs(step[act]))
        golden = np.where(bb - xx > xx - aa, xx + cgold * (bb - xx), xx - cgold * (xx - aa))
        u = np.where(para, u, golden)
        tiny = 0.25 * _RATIO_TOL
        u = np.where(np.abs(u - xx) < tiny, xx + np.where(bb - xx > xx - aa, tiny, -tiny), u)
        step[act], last[act] = last[act], u - xx
        fu = _objective(s.take(idx[act]), np.exp(u), obj)
        better = fu < flx
        right = u > xx
        # the new bracket: [x, b] or [a, x] around a better u; [a, u] or [u, b] around x otherwise
        a[act] = np.where(better, np.where(right, xx, aa), np.where(right, aa, u))
        fa[act] = np.where(better, np.where(right, flx, fla), np.where(right, fla, fu))
        b[act] = np.where(better, np.where(right, bb, xx), np.where(right, u, bb))
        fb[act] = np.where(better, np.where(right, flb, flx), np.where(right, fu, flb))
        x[act] = np.where(better, u, xx)
        fx[act] = np.where(better, fu, flx)
    return np.exp(np.where(done, xs, _polish(sub, x, fx, a, b, a0, b0, obj)))


def _obj_name(objective: str) -> str:
    return "peak" if objective == "peak" else "average" if objective == "average" else "rated"


def _from_start(s: Setup, idx: np.ndarray, x0: FloatArray, a0: float, b0: float, obj: str,
                lo: FloatArray | float | None = None,
                hi: FloatArray | float | None = None) -> tuple[FloatArray, np.ndarray]:  # fmt: skip
    """Newton on the objective's slope in ``ln G`` from ``x0``, the slope and curvature from central differences
    of step ``_POLISH_H`` (as :func:`_polish` ends the fresh search), at most ``_START_NEWTON`` steps.  ``(x,
    done)``: ``done`` where a step of at most ``_START_TOL`` was reached (the error after it is of the order of
    its square) with every step clean (finite values, positive curvature, at most ``_START_STEP``, within the
    range with room for the differences, and within ``[lo, hi]`` where given: a bracket per candidate);
    elsewhere ``x`` is ``x0`` and the caller searches afresh.  A start at
    an end of the range (where the fresh search leaves a minimum at the end) stays there where the objective
    still rises from it: ``f(end + h) > f(end)`` inward (with the first step's solve)."""
    h = _POLISH_H
    x = x0.copy()
    lo_c = np.broadcast_to(np.asarray(a0 if lo is None else lo, dtype=np.float64), x.shape)
    hi_c = np.broadcast_to(np.asarray(b0 if hi is None else hi, dtype=np.float64), x.shape)
    ok = np.isfinite(x) & (x - 2.0 * h > a0) & (x + 2.0 * h < b0)
    end = np.flatnonzero(np.isfinite(x) & ((x == a0) | (x == b0)))
    inward = np.where(x[end] == a0, h, -h)
    done = np.zeros(x.shape, dtype=bool)
    act = np.flatnonzero(ok)
    for it in range(_START_NEWTON):
        ne = end.size if it == 0 else 0
        if act.size == 0 and ne == 0:
            break
        xa = x[act]
        m = act.size
        pts = [xa + h, xa - h, xa] + ([x[end], x[end] + inward] if ne else [])
        rows = np.concatenate([np.tile(idx[act], 3), idx[end], idx[end]]) if ne else np.tile(idx[act], 3)
        vals = _objective(s.take(rows), np.exp(np.concatenate(pts)), obj)
        if ne:
            fe, fi = vals[3 * m : 3 * m + ne], vals[3 * m + ne :]
            done[end] = np.isfinite(fe) & np.isfinite(fi) & (fi > fe)
        fp, fm, fx = vals[:m], vals[m : 2 * m], vals[2 * m : 3 * m]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            curv = (fp - 2.0 * fx + fm) / (h * h)
            step = -(fp - fm) / (2.0 * h) / curv
        good = np.isfinite(step) & (curv > 0.0) & np.isfinite(fp + fm + fx) & (np.abs(step) <= _START_STEP)
        good &= (xa + step - 2.0 * h > a0) & (xa + step + 2.0 * h < b0)
        good &= (xa + step >= lo_c[act]) & (xa + step <= hi_c[act])
        x[act] = np.where(good, xa + step, xa)
        fin = good & (np.abs(step) <= _START_TOL)
        done[act[fin]] = True
        act = act[good & ~fin]
    return np.where(done, x, x0), done


def _polish(sub: Sub, x: FloatArray, fx: FloatArray, a: FloatArray, b: FloatArray, a0: float, b0: float,
            obj: str) -> FloatArray:  # fmt: skip
    """Newton on the objective's slope in ``ln G`` from central differences (step ``_POLISH_H``): comparing
    values cannot place a flat minimum closer than the square root of their rounding (~3e-8), its slope's
    zero can (~1e-10).  Two steps, each kept within the bracket ``[a, b]`` widened by the difference step, for
    the interior minima only (a minimum at an end of the range stays there)."""
    h = _POLISH_H
    act = np.flatnonzero(np.isfinite(fx) & (x - 2.0 * h > a0) & (x + 2.0 * h < b0))
    curv = None
    for _ in range(2):
        if act.size == 0:
            break
        xa = x[act]
        both = _objective(sub.s.take(np.tile(sub.idx[act], 2)), np.exp(np.concatenate([xa + h, xa - h])), obj)
        fp, fm = both[: act.size], both[act.size :]
        with np.errstate(divide="ignore", invalid="ignore"):  # a neighbour without a move is inf: no step there
            if curv is None:
                curv = (fp - 2.0 * fx[act] + fm) / (h * h)
            slope = (fp - fm) / (2.0 * h)
            step = -slope / curv
        lo, hi = a[act] - 2.0 * h, b[act] + 2.0 * h
        good = np.isfinite(step) & (curv > 0.0) & np.isfinite(fp + fm) & (xa + step > lo) & (xa + step < hi)
        x[act] = np.where(good, xa + step, xa)
        keep = np.flatnonzero(good)
        act, curv = act[keep], curv[keep]
    return x


__all__ = ["SCAN_NEWTON", "free_ratio"]
