"""The free gears' ratios at their own cycle's winding, after the engine's warm fixed point (a helper of
:func:`motorsel.core.engine._warm`, which passes itself in as ``warm`` and its row merge as ``put``: no import of
the engine here).

* :func:`fastest_free`: under the ``"time"`` objective with a dwell, the ratio whose shortest move at its own
  cycle's winding is shortest (:func:`motorsel.core.warm_ratio.fastest_ratio`).
* :func:`least_free`: with a dwell under the other objectives, the ratio of the least objective value (voltage,
  peak power, average dissipation) at its own cycle's winding (:func:`motorsel.core.warm_ratio.least_ratio`).

Each evaluates the free gears that move again at their new ratios (``warm(..., fixed_free=...)``: the winding
iterated at that ratio, not searched) and merges them into the result.

Pure: numpy and :mod:`motorsel.core` only; SI.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from motorsel.core.catalog_arrays import CatalogArrays, GearheadPairArrays, MotorArrays
from motorsel.core.numerics import FloatArray
from motorsel.core.spec import COUPLINGS, EngineResult, MoveSpec, uses_paper_engine

Warm = Callable[..., tuple[EngineResult, Any]]
Put = Callable[[Any, Any, np.ndarray], Any]


def fastest_free(move: MoveSpec, searched: MoveSpec, catalog: CatalogArrays, res: EngineResult, f: FloatArray,
                 built: Any, cols: tuple, series_ratio: FloatArray | None, warm: Warm,
                 put: Put) -> EngineResult:  # fmt: skip
    """``res`` with its free gears at the ratio whose shortest move at its own cycle's winding is shortest, each
    evaluated again there (``f`` updated in place); ``searched``: ``move`` as its shortest moves are solved (a
    servo drive's with the paper's bare inertia as an axis, :func:`motorsel.core.engine.as_axis`)."""
    from motorsel.core import warm_ratio, warm_time
    from motorsel.core.engine_axis import refit

    axis = not uses_paper_engine(move)
    code = COUPLINGS.index("gear")
    t = res.min_move_time
    gi = np.flatnonzero((res.coupling == code) & np.isfinite(t) & (t > 0.0))
    if gi.size == 0:
        return res
    g_new = warm_ratio.fastest_ratio(searched, catalog, f, res, gi, *cols, series_ratio)
    if np.array_equal(g_new, res.gear_ratio[gi]):
        return res
    every = np.flatnonzero(res.coupling == code)  # the layout of the free gears alone: every motor's, in order
    fixed = res.gear_ratio[every].copy()
    fixed[np.searchsorted(every, gi)] = g_new
    sr = None if series_ratio is None else np.asarray(series_ratio)[every]
    again, f_gear = warm(dataclasses.replace(move, kinds=("gear",)), catalog, sr, fixed_free=fixed)
    res = put(res, again, every)
    f[every] = f_gear
    res = dataclasses.replace(res, order=warm_time.time_order(res))
    if axis:
        res = dataclasses.replace(res, fit=refit(built, res))  # (fit: against the motor's free gear)
    return res


def least_free(move: MoveSpec, catalog: CatalogArrays, res: EngineResult, f: FloatArray, built: Any, warm: Warm,
               put: Put, shortest: bool = True) -> EngineResult:  # fmt: skip
    """``res`` with its free gears at the ratio of the least objective value at its own cycle's winding, those that
    move evaluated again there (``f`` updated in place); both engines.  The trial ratios of a parabola are
    evaluated in one call, on the motors repeated once per trial (the free gears alone).  Not ``shortest``: those
    that move evaluated again without their shortest move (:func:`motorsel.core.engine.evaluate`)."""
    from motorsel.core import warm_ratio
    from motorsel.core.engine_axis import refit
    from motorsel.core.engine_kernel import _order

    every = np.flatnonzero(res.coupling == COUPLINGS.index("gear"))  # every motor's free gear, in order
    g0 = res.gear_ratio[every]
    ok = g0 > 0.0
    if not ok.any() or every.size != len(catalog.motors):
        return res
    gear = dataclasses.replace(move, kinds=("gear",))
    key = {"peak": "input_power_peak", "average": "motor_dissipation_avg"}.get(move.objective, "voltage")
    motors = res.motor_index[every]
    tiled: dict[int, CatalogArrays] = {}

    def values(x: FloatArray) -> FloatArray:  # each row of ln G: every free gear at its own winding
        rows = x.shape[0]
        if rows not in tiled:
            tiled[rows] = motors_only(catalog, np.tile(motors, rows))
        g = np.where(np.tile(ok, rows), np.exp(x.ravel()), np.tile(g0, rows))
        r, _ = warm(gear, tiled[rows], fixed_free=g, shortest=False)
        v = getattr(r, key).reshape(rows, every.size)
        return np.where(ok & np.isfinite(v) & (v > 0.0), v, np.inf)

    x0 = np.log(np.where(ok, g0, 1.0))
    lo = np.full(every.size, math.log(move.ratio_min))
    hi = np.full(every.size, math.log(move.ratio_max))
    x = warm_ratio.least_ratio(x0, lo, hi, values)
    moved = np.flatnonzero(ok & (x != x0))
    if moved.size == 0:
        return res
    again, f_gear = warm(gear, motors_only(catalog, motors[moved]), fixed_free=np.exp(x[moved]), shortest=shortest)
    again = dataclasses.replace(again, motor_index=res.motor_index[every[moved]])  # (the whole catalogue's)
    res = put(res, again, every[moved])
    f[every[moved]] = f_gear
    order = _order(move, res.P_m, res.input_power_peak, res.motor_dissipation_avg, res.min_move_time, res.mass,
                   res.price, res.margin, res.feasible)  # fmt: skip
    res = dataclasses.replace(res, order=order.astype(np.int64))
    return res if uses_paper_engine(move) else dataclasses.replace(res, fit=refit(built, res))  # (vs the free gear)


def motors_only(catalog: CatalogArrays, idx: np.ndarray) -> CatalogArrays:
    """The motors ``idx`` of ``catalog`` (repeats allowed), without gearheads: their free gears and direct drives
    alone, each candidate's numbers those of the whole catalogue (the solves are elementwise)."""
    m, p = catalog.motors, catalog.pairs
    motors = MotorArrays(**{k: np.asarray(getattr(m, k))[idx] for k in MotorArrays.__dataclass_fields__})
    pairs = GearheadPairArrays(**{k: np.asarray(getattr(p, k))[:0] for k in GearheadPairArrays.__dataclass_fields__})
    return CatalogArrays(motors=motors, pairs=pairs)


__all__ = ["fastest_free", "least_free", "motors_only"]
