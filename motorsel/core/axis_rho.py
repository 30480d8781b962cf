"""Series resistance ``"auto"`` on a real axis: the smallest ``rho`` that makes each candidate feasible.

Part of the real-axis engine (:mod:`motorsel.core.engine_axis`), built on the solves and checks of
:mod:`motorsel.core.axis_checks`.

Pure: numpy and :mod:`motorsel.core` only; SI.
"""

from __future__ import annotations

import math

import numpy as np

from motorsel.core.axis_checks import Setup, _boundary, _headroom, checks
from motorsel.core.candidates import Built
from motorsel.core.engine_kernel import RHO_MAX
from motorsel.core.numerics import FloatArray
from motorsel.core.spec import (
    CURRENT,
    GEARHEAD_TORQUE,
    HOLDING,
    LOAD,
    OVERDRIVE,
    SPEED,
    THERMAL,
    VOLTAGE,
    WINDING,
    MoveSpec,
)

_FALL_WITH_RHO = CURRENT | GEARHEAD_TORQUE | OVERDRIVE  # fall as rho grows (with the supply limit k <= 1 + rho)
_RISE_WITH_RHO = SPEED | LOAD | HOLDING  # rise as rho grows (with a voltage_max: the supply voltage)
_HEAT = THERMAL | WINDING  # neither: the holding heat stays, the move's current can grow with rho
_SCAN_STEP = math.log(1.02)  # the scan of 1 + rho for the heat between the two bounds
_SCAN_MAX = 400


def auto_rho(move: MoveSpec, built: Built, idx: np.ndarray, ratio: FloatArray,
             reasons0: np.ndarray) -> tuple[FloatArray, np.ndarray]:  # fmt: skip
    """Series resistance ``"auto"``: the smallest ``rho >= 0`` that makes each candidate ``idx`` feasible at
    its ``ratio`` (the free gear's, chosen without resistance), given its reasons at ``rho = 0``.

    On a loaded axis not every limit is monotone in ``rho``.  Peak current, gearhead torque, the overdrive
    rule (and the supply limit ``k <= 1 + rho`` without a ``voltage_max``) fall as ``rho`` grows: their
    boundary is a lower bound ``rho_lo`` (:func:`_boundary` in ``ln(1 + rho)`` on their headroom, to 1e-12).
    Peak speed, the load and holding limits (and the supply voltage with a ``voltage_max``) rise with ``rho``:
    their boundary is an upper bound ``rho_hi``.  The heat (thermal and winding checks) is neither -- the
    holding current's heat does not change, and the move's current can grow when the resistor slows it -- so
    between the bounds ``1 + rho`` is scanned in 2 % steps (at most 400) for the first point where the heat
    holds, and that boundary refined by :func:`_boundary`.  A window narrower than the scan step can be
    missed.  Returns ``rho`` per candidate of ``idx`` (0 where none is needed or none works) and a mask of
    those for which none was found."""
    n = idx.size
    rho = np.zeros(n)
    fails = np.zeros(n, dtype=bool)
    fall = _FALL_WITH_RHO | (0 if move.voltage_max is not None else VOLTAGE)
    rise = _RISE_WITH_RHO | (VOLTAGE if move.voltage_max is not None else 0)
    todo = np.flatnonzero((reasons0 & np.uint32(fall | _HEAT)) != 0)
    if todo.size == 0:
        return rho, fails
    n_all = len(built.params)

    def run(at: np.ndarray, x: FloatArray) -> dict:
        full = np.zeros(n_all)
        full[idx[todo[at]]] = np.expm1(x)
        st = Setup(move, built, full)
        return checks(st, st.take(idx[todo[at]]), ratio[todo[at]], move.move_time)

    def passing(bits: int, sign: float = 1.0):
        def check(at: np.ndarray, x: FloatArray) -> tuple[np.ndarray, FloatArray]:
            c = run(at, sign * x)
            return (c["reasons"] & np.uint32(bits)) == 0, _headroom(c, bits)

        return check

    every = np.arange(todo.size)
    top = np.full(todo.size, math.log1p(RHO_MAX))
    c_top = run(every, top)
    c_0 = run(every, np.zeros(todo.size))
    # the lower bound (the limits falling with rho), where needed and reachable
    ok_top = (c_top["reasons"] & np.uint32(fall)) == 0
    ok_0 = (c_0["reasons"] & np.uint32(fall)) == 0
    s_lo = np.zeros(todo.size)
    need = np.flatnonzero(ok_top & ~ok_0)
    if need.size:
        chk = passing(fall)
        s_lo[need] = _boundary(lambda at, x: chk(need[at], x), np.zeros(need.size), top[need],
                               _headroom(c_0, fall)[need], _headroom(c_top, fall)[need], 1e-12)  # fmt: skip
    # the upper bound (the limits rising with rho): -ln(1 + rho) passes at -s_lo
    c_lo = run(every, s_lo)
    ok_lo = (c_lo["reasons"] & np.uint32(rise)) == 0
    ok_hi = (c_top["reasons"] & np.uint32(rise)) == 0
    s_hi = top.copy()
    cap = np.flatnonzero(ok_lo & ~ok_hi)
    if cap.size:
        chk = passing(rise, -1.0)
        s_hi[cap] = -_boundary(lambda at, x: chk(cap[at], x), -top[cap], -s_lo[cap],
                               _headroom(c_top, rise)[cap], _headroom(c_lo, rise)[cap], 1e-12)  # fmt: skip
    alive = ok_top & ok_lo
    done = alive & (c_lo["reasons"] == 0)
    rho[todo[done]] = np.expm1(s_lo[done])
    # the heat: scan up from the lower bound, then refine the first passing step
    scan = np.flatnonzero(alive & ~done)
    prev, f_prev = s_lo[scan], _headroom(c_lo, _HEAT)[scan]
    found = np.zeros(scan.size, dtype=bool)
    at = np.arange(scan.size)
    for _ in range(_SCAN_MAX):
        at = at[~found[at] & (prev[at] < s_hi[scan[at]])]
        if at.size == 0:
            break
        x = np.minimum(prev[at] + _SCAN_STEP, s_hi[scan[at]])
        c = run(scan[at], x)
        hit = c["reasons"] == 0
        f = _headroom(c, _HEAT)
        # bracket the first passing step and refine it on the heat's headroom
        if hit.any():
            h = at[hit]
            chk = passing(_HEAT | fall | rise)

            def chk_h(a: np.ndarray, xx: FloatArray, h: np.ndarray = h, chk=chk) -> tuple[np.ndarray, FloatArray]:
                return chk(scan[h[a]], xx)

            s_h = _boundary(chk_h, prev[h], x[hit], f_prev[h], f[hit], 1e-12)
            rho[todo[scan[h]]] = np.expm1(s_h)
            found[h] = True
        prev[at], f_prev[at] = x, f
    fails[todo[~alive]] = True
    fails[todo[scan[~found]]] = True
    return rho, fails
