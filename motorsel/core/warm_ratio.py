"""The free gear's ratio at its own cycle's winding: under the ``"time"`` objective with a dwell, the ratio whose
shortest move, at the winding temperature of its own cycle (:func:`motorsel.core.warm_time.shortest_warm`), is
shortest (:func:`fastest_ratio`); on a real axis under the other objectives, the ratio of the least value at its own
winding (:func:`least_ratio`).

The engines search the fastest ratio at a fixed winding resistance (:func:`motorsel.core.shortest.fastest_ratio`,
:func:`motorsel.core.axis_fastest.fastest_ratio`), and with a dwell that is the resistance of the cycle in ``T_s``;
the shortest move's own cycle is warmer, and another ratio can then be faster (on ``pick_and_place`` with the
ideal gear, 60 of 1,034 free gears by up to 4.2 %).  From that ratio ``G0``, on the paper's engine: a scan of
``ln G`` over ``ln G0 -+ _SPAN`` (within ``[ratio_min, ratio_max]``) and golden-section steps around its best
point, on the paper's closed-form move (cheap), then the move with the winding inductance at three ratios
``_NEAR`` apart around it and at their parabola's vertex (the inductance moves the optimum by about
``1.5 L / (R T)`` in ``ln G``, :mod:`motorsel.core.inductance`).  A real axis's every move is a search of its
own: there, two such parabolas from ``G0`` (half-widths :data:`_AXIS_STEPS`), not a scan.  The answer is the
best ratio evaluated, ``G0`` included, so never slower than it.  Each evaluation is the warm shortest move,
vectorised over every candidate and trial ratio at once.

Pure: numpy and :mod:`motorsel.core` only; SI.
"""

from __future__ import annotations

import math

import numpy as np

from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.numerics import FloatArray
from motorsel.core.spec import EngineResult, MoveSpec, uses_paper_engine
from motorsel.core.warm_time import shortest_warm

_SPAN = 1.0  # [ln G] either side of G0 (a factor of e)
_SCAN = 9  # ratios of the scan (a step of 0.25 in ln G)
_STEPS = 16  # golden-section steps: the bracket (two scan steps) shrinks to 0.618^16 = 5e-4 of it
_NEAR = 0.05  # [ln G] the paper's engine: the moves with L around the paper's move's fastest ratio
_AXIS_STEPS = (0.1, 0.03)  # [ln G] a real axis: the parabolas' half-widths, from G0 then from the best


def fastest_ratio(move: MoveSpec, catalog: CatalogArrays, factor: FloatArray, res: EngineResult, idx: np.ndarray,
                  r25: FloatArray, rth_total: FloatArray, t_max: FloatArray,
                  series_ratio: FloatArray | None = None) -> FloatArray:  # fmt: skip
    """The fastest ratio of the free gears ``idx`` of ``res`` (the warm evaluation of ``move``, each candidate at
    its resistance ``factor``; its ``min_move_time`` already at its own cycle's winding), as described above."""
    scale = sum(m.move_time for m in move.cycle) / move.move_time if move.cycle else 1.0
    x0 = np.log(res.gear_ratio[idx])
    t0 = res.min_move_time[idx] / scale
    lo = np.maximum(math.log(move.ratio_min), x0 - _SPAN)
    hi = np.minimum(math.log(move.ratio_max), x0 + _SPAN)
    paper = uses_paper_engine(move)

    def times(x: FloatArray, at: np.ndarray, with_l: bool = True) -> FloatArray:  # at ratios e^x (rows: trials)
        rows = x.shape[0]
        t = shortest_warm(move, catalog, factor, res, np.tile(idx[at], rows), np.exp(x.ravel()), None, r25,
                          rth_total, t_max, series_ratio, inductance_too=with_l)  # fmt: skip
        return np.where(np.isfinite(t) & (t > 0.0), t, np.inf).reshape(rows, at.size)

    out_x, out_t = x0.copy(), np.where(np.isfinite(t0) & (t0 > 0.0), t0, np.inf)
    if paper:  # the scan and golden section on the paper's closed-form move, then the move with L around it
        x_s, _ = _golden(lambda x, at: times(x, at, with_l=False), lo, hi)
        for x, t in _parabola(times, x_s, None, _NEAR, lo, hi):
            better = t < out_t
            out_x, out_t = np.where(better, x, out_x), np.where(better, t, out_t)
    else:  # (each move of a real axis is a search of its own: two parabolas from G0, not a scan)
        for delta in _AXIS_STEPS:
            for x, t in _parabola(times, out_x.copy(), out_t.copy(), delta, lo, hi):
                better = t < out_t
                out_x, out_t = np.where(better, x, out_x), np.where(better, t, out_t)
    return np.where(out_x == x0, res.gear_ratio[idx], np.exp(out_x))


def _parabola(times, x: FloatArray, t: FloatArray | None, delta: float, lo: FloatArray,  # type: ignore[no-untyped-def]
              hi: FloatArray) -> list[tuple[FloatArray, FloatArray]]:  # fmt: skip
    """The moves at ``x - delta``, ``x`` (``t``, or solved here) and ``x + delta`` in ``ln G`` (within ``[lo, hi]``)
    and at their parabola's vertex (within ``2 delta`` of ``x``; ``x`` where the three are not convex)."""
    every = np.arange(x.size)
    pts = np.clip(x + np.array([-delta, 0.0, delta])[:, None], lo, hi)
    if t is None:
        tp = times(pts, every)
    else:
        ends = times(pts[[0, 2]], every)
        tp = np.stack([ends[0], np.where(np.isfinite(t), t, np.inf), ends[1]])
    with np.errstate(divide="ignore", invalid="ignore"):
        curv = tp[0] - 2.0 * tp[1] + tp[2]
        vertex = x + 0.5 * delta * (tp[0] - tp[2]) / curv
    fine = np.isfinite(vertex) & (curv > 0.0) & (pts[0] < x) & (pts[2] > x)
    vertex = np.clip(np.where(fine, vertex, x), np.maximum(x - 2.0 * delta, lo), np.minimum(x + 2.0 * delta, hi))
    return [(pts[k], tp[k]) for k in range(3)] + [(vertex, times(vertex[None, :], every)[0])]


def _golden(times, lo: FloatArray, hi: FloatArray) -> tuple[FloatArray, FloatArray]:  # type: ignore[no-untyped-def]
    """The best ``ln G`` in ``[lo, hi]`` of ``times(x, at)`` (rows of trial ``x`` of the candidates ``at``): a scan,
    then golden-section steps around its best point; ``(x, time)``."""
    n = lo.size
    every = np.arange(n)
    grid = lo + (hi - lo) * np.linspace(0.0, 1.0, _SCAN)[:, None]
    scan = times(grid, every)
    j = np.argmin(scan, axis=0)
    best_x, best_t = grid[j, every], scan[j, every]
    step = (hi - lo) / (_SCAN - 1)
    a, b = np.maximum(best_x - step, lo), np.minimum(best_x + step, hi)
    r = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - r * (b - a), a + r * (b - a)
    act = np.flatnonzero(np.isfinite(best_t) & (b > a))
    tc, td = np.full(n, np.inf), np.full(n, np.inf)
    if act.size:
        tc[act], td[act] = times(np.stack([c[act], d[act]]), act)
    for _ in range(_STEPS):
        if act.size == 0:
            break
        left = tc[act] <= td[act]  # the minimum in [a, d] (d <- c, a new c), else in [c, b] (c <- d, a new d)
        ca, da, tca, tda = c[act], d[act], tc[act], td[act]
        b[act] = np.where(left, da, b[act])
        a[act] = np.where(left, a[act], ca)
        new = np.where(left, b[act] - r * (b[act] - a[act]), a[act] + r * (b[act] - a[act]))
        tn = times(new[None, :], act)[0]
        c[act], d[act] = np.where(left, new, da), np.where(left, ca, new)
        tc[act], td[act] = np.where(left, tn, tda), np.where(left, tca, tn)
    for x, t in ((c, tc), (d, td)):
        better = t < best_t
        best_x, best_t = np.where(better, x, best_x), np.where(better, t, best_t)
    return best_x, best_t


_LEAST_STEPS = (0.15, 0.04)  # [ln G] the least value's parabolas' half-widths, from G0 then from the best
LEAST_GAIN = 1e-5
"""The least relative gain in the objective for which a free gear leaves the engine's ratio: the warm fixed point
places each value to about this (0.01 K of winding is 4e-5 of its resistance), so a smaller gain is its noise.
It also keeps the paper's special case the paper's: a real axis without load or loss gives the paper engine's
free gear (``tests/test_engine_axis.py``, to 1e-9), which is not searched again (on ``pick_and_place`` no free
gear gains more than 1e-4 by it)."""


def least_ratio(x0: FloatArray, lo: FloatArray, hi: FloatArray, values) -> FloatArray:  # type: ignore[no-untyped-def]
    """A real axis's free gears under the other objectives with a dwell: the ``ln G`` whose objective value (the
    least voltage, peak power or average dissipation) at its own cycle's winding is least, from the engine's ``x0``.

    The axis engine searches the ratio at the winding resistance of the last pass and iterates the two to a fixed
    point: there the ratio is the best *at that resistance*, but a higher ratio runs cooler (less current holds a
    load torque) and its own winding needs less voltage still (a review found the ideal gear of ``robot_arm`` up
    to 2.7 % off in voltage, and 68-109 of its free gears rejected for heat where their least-voltage ratio
    passes).  ``values(x_rows)``: each row of trial ``ln G`` (one per free gear) evaluated at its own winding
    (``inf`` where it has no move).  ``x0``'s own value is evaluated alike (the fixed point's tolerance moves it by
    ~1e-5), then two parabolas (:data:`_LEAST_STEPS`); the best ratio evaluated, ``x0`` where none is lower by
    :data:`LEAST_GAIN`."""
    v0 = values(x0[None, :])[0]
    out_x, out_v = x0.copy(), v0.copy()

    def rows(x: FloatArray, at: np.ndarray) -> FloatArray:  # (_parabola's form: every candidate at once)
        return values(x)

    for delta in _LEAST_STEPS:
        for x, v in _parabola(rows, out_x.copy(), out_v.copy(), delta, lo, hi):
            better = v < out_v
            out_x, out_v = np.where(better, x, out_x), np.where(better, v, out_v)
    return np.where(np.isfinite(v0) & (out_v < v0 * (1.0 - LEAST_GAIN)), out_x, x0)


__all__ = ["LEAST_GAIN", "fastest_ratio", "least_ratio"]
