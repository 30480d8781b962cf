"""The free gear's ratio under ``objective = "time"`` on the real-axis engine (and the servo drive): the ratio
whose shortest move within every limit (:func:`motorsel.core.axis_checks.shortest`) is shortest.

There is no closed form as for the paper's voltage drive (:func:`motorsel.core.shortest.fastest_ratio`), so the
shortest move is computed on a log-spaced scan of ``[ratio_min, ratio_max]`` (every point the move can make in
``T_s``; the others cannot be faster than ``T_s``), then refined by golden-section steps in ``ln G`` around the
best point.  It starts from the least-voltage ratio as one more point, so it never returns a slower ratio than
that one.  Each evaluation is a full boundary search in ``ln T``: about ``(_SCAN + _STEPS)`` shortest moves per
candidate.

Pure: numpy and :mod:`motorsel.core` only; SI.
"""

from __future__ import annotations

import math

import numpy as np

from motorsel.core.axis_checks import Setup, checks, headroom_at, shortest
from motorsel.core.numerics import FloatArray

_SCAN = 9  # ratios of the scan
_STEPS = 12  # golden-section steps (the bracket shrinks to 0.618^12 = 3e-3 of two scan steps)
_WIDTH = 1e-6  # each shortest move to 1e-6 in ln T: enough to compare ratios (the chosen one is solved to 1e-10)


def _times(s: Setup, idx: np.ndarray, ratio: FloatArray) -> FloatArray:
    """The shortest move of candidates ``idx`` (repeats allowed) at ``ratio``; ``inf`` where the move cannot be
    made in ``T_s`` at that ratio."""
    out = np.full(idx.size, np.inf)
    c = checks(s, s.take(idx), ratio, s.move.move_time)
    ok = c["reasons"] == 0
    if np.any(ok):
        f = np.flatnonzero(ok)
        out[f] = shortest(s, s.take(idx[f]), ratio[f], _WIDTH, headroom_at(c, f))
    return out


def fastest_ratio(s: Setup, idx: np.ndarray, start: FloatArray) -> FloatArray:
    """The free gear's fastest ratio for candidates ``idx`` (``start``: their least-voltage ratios)."""
    move = s.move
    n = idx.size
    a0, b0 = math.log(move.ratio_min), math.log(move.ratio_max)
    if n == 0 or a0 == b0:
        return start.copy()
    grid = np.linspace(a0, b0, _SCAN)
    flat = _times(s, np.tile(idx, _SCAN), np.repeat(np.exp(grid), n)).reshape(_SCAN, n)
    t0 = _times(s, idx, start)
    j = np.argmin(flat, axis=0)
    rows = np.arange(n)
    best_t = flat[j, rows]
    best_x = grid[j]
    step = grid[1] - grid[0]
    lo = np.maximum(best_x - step, a0)
    hi = np.minimum(best_x + step, b0)
    g = (math.sqrt(5.0) - 1.0) / 2.0
    act = np.flatnonzero(np.isfinite(best_t))
    c = hi - g * (hi - lo)
    d = lo + g * (hi - lo)
    tc = np.full(n, np.inf)
    td = np.full(n, np.inf)
    if act.size:
        both = _times(s, np.tile(idx[act], 2), np.exp(np.concatenate([c[act], d[act]])))
        tc[act], td[act] = both[: act.size], both[act.size :]
    for _ in range(_STEPS):
        if act.size == 0:
            break
        cl, dl, tcl, tdl = c[act], d[act], tc[act], td[act]
        left = tcl <= tdl  # the minimum lies in [lo, d] (d <- c, a new c), else in [c, hi] (c <- d, a new d)
        lo[act] = np.where(left, lo[act], cl)
        hi[act] = np.where(left, dl, hi[act])
        new_c = hi[act] - g * (hi[act] - lo[act])
        new_d = lo[act] + g * (hi[act] - lo[act])
        tp = _times(s, idx[act], np.exp(np.where(left, new_c, new_d)))
        c[act] = np.where(left, new_c, dl)
        d[act] = np.where(left, cl, new_d)
        tc[act] = np.where(left, tp, tdl)
        td[act] = np.where(left, tcl, tp)
    for x, t in ((c, tc), (d, td)):
        better = t < best_t
        best_t = np.where(better, t, best_t)
        best_x = np.where(better, x, best_x)
    # never slower than the least-voltage ratio (nor where no scanned ratio makes the move)
    keep = ~(best_t < t0)
    return np.where(keep, start, np.exp(best_x))


__all__ = ["fastest_ratio"]
