"""The root of the loaded bang-bang move: the voltage scale ``k`` and the peak speed that make it land at rest at
the distance in exactly ``T_s``.

Private helper of :mod:`motorsel.core.moves.bangbang` (the model is documented there and in ``docs/axes.md``):
the general piecewise evaluation of a trial ``k`` (:func:`evaluate`: both phases marched, the peak speed for
the distance by safeguarded Newton), the general Illinois iteration on ``k`` (:func:`solve_k`), and the fast
route (:func:`solve_block`): Newton along fixed regime sequences (:mod:`._fixed`), each root kept only where
:func:`evaluate` confirms it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motorsel.core.moves import _fixed as fx
from motorsel.core.moves import _phase as ph
from motorsel.core.numerics import FloatArray, ln_cosh, one_minus_tanh

LOAD = 1 << 0
HOLD = 1 << 1
JAM = 1 << 2
SEGMENTS = 1 << 3
NO_CONVERGENCE = 1 << 4
BAD_INPUT = 1 << 5
CLAMP = 1 << 6

_ZMAX = 1e4  # largest phase-1 "time constants" -ln(1 - w / W) tried by the inner solve
_OUTER_ITER = 80
_INNER_ITER = 60
_CONFIRM = 1e-14  # |ln(T / T_s)| of the general model at a closed-form root that confirms it
_PASSES = 3  # regime sequences tried (at rest, then the general march's at the previous root) before Illinois


@dataclass
class Eval:
    time: FloatArray
    z: FloatArray
    w_s: FloatArray
    lgap: FloatArray  # ln(phase-1 equilibrium speed - w_s), exact
    t1: FloatArray
    t2: FloatArray
    p1: ph.Phase
    p2: ph.Phase
    flags: np.ndarray


def _newton_z(p1: ph.Phase, p2: ph.Phase, big_w, x_motor, z0) -> tuple[FloatArray, np.ndarray]:
    """Peak speed ``w = W (1 - exp(-z))`` where the distance is ``x_motor``: safeguarded Newton in ``z``.

    Converged candidates leave the loop (the tables are re-gathered when the active set has halved)."""
    n = z0.shape[0]
    z = np.clip(z0, 1e-300, _ZMAX)
    conv = np.zeros(n, dtype=bool)
    act = np.arange(n)  # candidates of the current tables q1, q2 still iterating
    pos_in = act  # their indices into z
    q1, q2, bw, xm = p1, p2, big_w, x_motor
    za = z.copy()
    zlo = np.zeros(n)
    zhi = np.full(n, _ZMAX)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(_INNER_ITER):
            w = -bw * np.expm1(-za)
            lgap = np.log(bw) - za
            _t1, x1, h1 = ph.eval_tx(q1, w, lgap)
            _t2, x2, h2 = ph.eval_tx(q2, w)
            f = x1 + x2 - xm
            df = w * (h1 + h2 * np.exp(lgap))
            pos = f > 0.0
            zhi = np.where(pos, za, zhi)
            zlo = np.where(pos, zlo, za)
            new = za - f / df
            mid = np.where(zlo > 0.0, np.sqrt(zlo * zhi), 0.125 * zhi)
            inside = (new > zlo) & (new < zhi) & np.isfinite(new)
            new = np.where(inside, new, mid)
            new = np.where(f == 0.0, za, new)
            af = np.abs(f)
            small_f = af <= 4e-16 * xm
            # a Newton step from |f| <= 1e-12 x lands at rounding level (quadratic convergence): take it, stop
            done = (np.abs(new - za) <= 4e-16 * za) | (zhi - zlo <= 4e-16 * zhi) | small_f
            done |= inside & (af <= 1e-12 * xm)
            za = np.where(small_f, za, new)
            z[pos_in] = za
            conv[pos_in[done]] = True
            keep = ~done
            if not keep.any():
                break
            if 2 * int(np.count_nonzero(keep)) <= keep.size:  # compact
                sub = np.flatnonzero(keep)
                act, pos_in = act[sub], pos_in[sub]
                q1, q2 = ph.take_phase(p1, act), ph.take_phase(p2, act)
                bw, xm = big_w[act], x_motor[act]
                za, zlo, zhi = za[sub], zlo[sub], zhi[sub]
    return z, conv


def evaluate(r: ph.Reflected, k: FloatArray, x_motor: FloatArray, z0: FloatArray) -> Eval:
    """Move time at voltage scale ``k`` for motor angle ``x_motor``: peak speed by safeguarded Newton."""
    p1 = ph.march(r, k, 1.0)
    big_w = p1.top
    p2 = ph.march(r, k, -1.0, big_w)
    flags = np.where(p1.jam | p2.jam, JAM, 0) | np.where(p1.complete & p2.complete, 0, SEGMENTS)
    z, conv = _newton_z(p1, p2, big_w, x_motor, z0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        w = -big_w * np.expm1(-z)
        lgap = np.log(big_w) - z
        t1, x1, _ = ph.eval_tx(p1, w, lgap)
        t2, x2, _ = ph.eval_tx(p2, w)
        # beyond _ZMAX (a move of many time constants at the top speed) the rest is run at that speed
        extra = np.where(x1 + x2 < x_motor, (x_motor - x1 - x2) / big_w, 0.0)
    flags = flags | np.where(conv, 0, NO_CONVERGENCE)
    total = t1 + t2 + extra
    return Eval(np.where(np.isfinite(total), total, np.inf), z, w, lgap, t1, t2 + extra, p1, p2, flags)


def initial_k(r: ph.Reflected, x_motor: FloatArray, move_time: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The paper's voltage scale and switch ``z`` for the chain's forward-regime inertia, load ignored."""
    j = r.j0 + np.sum(r.jr * np.cumprod(r.gf, axis=0), axis=0)
    beta = r.damping / j
    gam = 0.5 * beta * move_time
    n_inf = r.stall / r.damping
    kp = x_motor * beta / (2.0 * n_inf * np.maximum(ln_cosh(gam), 1e-300))
    with np.errstate(divide="ignore"):
        z = -np.log(one_minus_tanh(gam))
    return kp, np.where(np.isfinite(z), z, 2.0 * gam)


def solve_k(r: ph.Reflected, x_motor: FloatArray, move_time: FloatArray, k_min: FloatArray):
    """Illinois iteration on ``g(v) = ln(T(k) / T_s)``, ``v = ln(k - k_min)`` (g decreasing).

    With the drive's current limit ``T_c`` (``r.clamp``) the move time falls to a floor: once ``k Q >= T_c +
    D w_s`` the whole move runs at the current limit and more voltage changes nothing.  A candidate still too
    slow there gets :data:`CLAMP` (the current limit cannot make the move at any voltage); until a bracket is
    found the step in ``v`` is at least the one that reaches that point."""
    n = x_motor.shape[0]
    clamp = r.clamp
    kp, z = initial_k(r, x_motor, move_time)
    v = np.log(np.maximum(kp, 1e-300))
    if clamp is not None and n:  # out of reach at the current limit: start where the move is all at it
        floor, k_pure = clamp_floor(r, x_motor, k_min, 2.0 * x_motor / move_time, with_k=True)
        out = (floor > move_time) & np.isfinite(k_pure)
        with np.errstate(divide="ignore", invalid="ignore"):
            v = np.where(out, np.log(np.maximum(k_pure - k_min, 1e-300)), v)
    lo_v = np.full(n, np.nan)
    lo_g = np.full(n, np.nan)  # g > 0 side (too slow)
    hi_v = np.full(n, np.nan)
    hi_g = np.full(n, np.nan)  # g < 0 side
    side = np.zeros(n, dtype=np.int8)  # last replaced side, for Illinois
    done = np.zeros(n, dtype=bool)
    flags = np.zeros(n, dtype=np.int64)
    act = np.arange(n)
    for _ in range(_OUTER_ITER):
        rs = r.take(act)
        k = k_min[act] + np.exp(v[act])
        z_in = z[act]
        ev = evaluate(rs, k, x_motor[act], z_in)
        z[act] = ev.z
        flags[act] = ev.flags
        with np.errstate(divide="ignore"):
            g = np.log(ev.time / move_time[act])
        va = v[act]
        pos = g > 0.0
        # update the bracket (Illinois: halve the retained end's g when the same side is replaced twice)
        lv, lg, hv, hg, sd = lo_v[act], lo_g[act], hi_v[act], hi_g[act], side[act]
        hg = np.where(pos & (sd == 1), 0.5 * hg, hg)
        lg = np.where(~pos & (sd == -1), 0.5 * lg, lg)
        lv, lg = np.where(pos, va, lv), np.where(pos, g, lg)
        hv, hg = np.where(pos, hv, va), np.where(pos, hg, g)
        sd = np.where(pos, 1, -1).astype(np.int8)
        have = ~np.isnan(lv) & ~np.isnan(hv)
        with np.errstate(divide="ignore", invalid="ignore"):
            sec = (lv * hg - hv * lg) / (hg - lg)
        step = np.where(pos, 1.0, -1.0) * np.maximum(1.5 * np.abs(g), 0.05)
        if clamp is not None:
            kq, tc = k * rs.stall, clamp[act]
            pure = kq >= (tc + rs.damping * ev.w_s) * (1.0 - 1e-12)  # all of the move at the current limit
            floor = pos & pure
            flags[act] |= np.where(floor, CLAMP, 0)
            with np.errstate(divide="ignore", invalid="ignore"):
                reach = np.log(np.maximum(2.0 * (tc + rs.damping * ev.w_s) / rs.stall - k_min[act], 1e-300)) - va
            step = np.where(pos & ~pure & np.isfinite(reach), np.maximum(step, reach), step)
        width_ok = have & (np.abs(hv - lv) <= 1e-15 * np.maximum(1.0, np.abs(va)))
        # or the bracket's ends are the same voltage scale or neighbouring floats (v far below ln k_min, where
        # k_min + e^v no longer moves, or T(k) jumping between two neighbouring floats at the corners of the
        # accepted range): every v between gives one of them, nothing is left to resolve (it was chased to the
        # width above or the iteration cap, ~50 more evaluations of the same two k)
        with np.errstate(over="ignore", invalid="ignore"):
            k_lo, k_hi = k_min[act] + np.exp(lv), k_min[act] + np.exp(hv)
        width_ok |= have & (np.abs(k_hi - k_lo) <= np.spacing(np.maximum(k_lo, k_hi)))
        new_v = np.where(have, sec, va + step)
        bad_sec = have & ~((new_v > np.minimum(lv, hv)) & (new_v < np.maximum(lv, hv)))
        new_v = np.where(bad_sec, 0.5 * (lv + hv), new_v)
        # |g| <= 4e-15: the rounding noise of the move time (below it Illinois only chases noise)
        fin = (np.abs(g) <= 4e-15) | width_ok | ((ev.flags & JAM) != 0) | ~np.isfinite(va)
        if clamp is not None:
            fin |= floor
        # too fast even at k = k_min to the last bit, no bracket yet and the solve at its own fixed point (z out =
        # z in): every further step lowers v, so k, z and the move stay these exactly to the iteration cap (the
        # same state the cap would leave, NO_CONVERGENCE); stopped now
        stuck = ~have & ~pos & np.isfinite(g) & (k == k_min[act]) & (ev.z == z_in) & ~fin
        lo_v[act], lo_g[act], hi_v[act], hi_g[act], side[act] = lv, lg, hv, hg, sd
        v[act] = np.where(fin, va, new_v)
        done[act] = fin
        fin |= stuck
        act = act[~fin]
        if act.size == 0:
            break
    flags[~done] |= NO_CONVERGENCE
    return k_min + np.exp(v), z, flags


def clamp_floor(r: ph.Reflected, x_motor: FloatArray, k_min: FloatArray, w_hint: FloatArray,
                with_k: bool = False):  # fmt: skip
    """The move time with the servo drive at its current limit throughout (``r.clamp``; any voltage above
    ``(T_c + D w_s) / Q`` gives it): the floor no voltage can go below.  A few evaluations at a voltage scale
    raised until the move is all at the limit, from twice the one for the peak speed ``w_hint`` (that of the
    solved move); ``inf`` where it cannot be reached.  ``with_k``: also the voltage scale at which it was found
    (``nan`` where none)."""
    assert r.clamp is not None
    n = x_motor.shape[0]
    t_c = np.where(np.isfinite(r.clamp), r.clamp, 0.0)
    k = np.maximum(2.0 * (t_c + r.damping * w_hint) / r.stall, 2.0 * k_min)
    out = np.full(n, np.inf)
    k_at = np.full(n, np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = np.where(k > 0.0, -np.log1p(-np.clip(0.5 * r.damping * w_hint / (k * r.stall), 0.0, 0.5)), 1.0)
    act = np.flatnonzero(np.isfinite(r.clamp))
    for _ in range(6):
        if act.size == 0:
            break
        ev = evaluate(r.take(act), k[act], x_motor[act], z[act])
        need = (t_c[act] + r.damping[act] * ev.w_s) / r.stall[act]
        pure = (k[act] >= need) & (ev.flags == 0)
        out[act[pure]] = ev.time[pure]
        k_at[act[pure]] = k[act[pure]]
        k[act] = np.maximum(4.0 * need, 2.0 * k[act])
        z[act] = ev.z
        act = act[~pure & (ev.flags == 0)]
    return (out, k_at) if with_k else out


def solve_block(r: ph.Reflected, x_motor: FloatArray, move_time: FloatArray, k_min: FloatArray):
    """Groups ``(idx, k, ev, flags, floor)`` covering a block (``floor``: the servo's :func:`clamp_floor` where
    already found, else None): Newton along a fixed regime sequence (:mod:`._fixed`)
    -- first each phase's regime at rest, then the sequence the general march finds at that root -- kept
    where the general piecewise model confirms it (its move time at that ``k`` is ``T_s`` to the rounding;
    ``ev`` is that evaluation); the general iteration (:func:`solve_k`) for the rest."""
    n = x_motor.shape[0]
    kp, z = initial_k(r, x_motor, move_time)
    k = k_min + kp  # the load's share plus the paper's for the inertia (as _solve_k starts)
    conv = np.zeros(n, dtype=bool)
    p1 = ph.march(r, k, 1.0)
    p2 = ph.march(r, k, -1.0, p1.top)
    _fixed_groups(r, (p1.code, p1.clamped), (p2.code, p2.clamped), np.arange(n), x_motor, move_time, k_min, k, z,
                  conv)  # fmt: skip
    conv &= ~(p1.jam | p2.jam)
    todo = np.flatnonzero(np.isfinite(k) & (k > k_min))
    accepted = np.zeros(n, dtype=bool)
    groups = []
    for npass in range(_PASSES):
        if todo.size == 0:
            break
        rt = r.take(todo)
        ev = evaluate(rt, k[todo], x_motor[todo], z[todo])
        with np.errstate(divide="ignore", invalid="ignore"):
            g = np.log(ev.time / move_time[todo])
        good = conv[todo] & (np.abs(g) <= _CONFIRM) & (ev.flags == 0)
        if good.all():
            groups.append((todo, k[todo], ev, np.zeros(todo.size, dtype=np.int64), None))
        elif good.any():
            gi = np.flatnonzero(good)
            groups.append((todo[gi], k[todo[gi]], take_eval(ev, gi), np.zeros(gi.size, dtype=np.int64), None))
        accepted[todo[good]] = True
        retry = ~good & ((ev.flags & JAM) == 0)
        if npass == 0 and r.clamp is not None and retry.any():
            retry = _out_of_reach(rt, todo, retry, x_motor, move_time, k_min, accepted, groups)
        if npass == _PASSES - 1 or not retry.any():
            break
        sub = np.flatnonzero(retry)
        _fixed_groups(rt.take(sub), (ev.p1.code[:, sub], ev.p1.clamped[:, sub]),
                      (ev.p2.code[:, sub], ev.p2.clamped[:, sub]), todo[sub], x_motor, move_time, k_min, k, z,
                      conv)  # fmt: skip
        todo = todo[sub]
    rest = np.flatnonzero(~accepted)
    if rest.size:
        rr = r.take(rest)
        kr, zr, fl = solve_k(rr, x_motor[rest], move_time[rest], k_min[rest])
        groups.append((rest, kr, evaluate(rr, kr, x_motor[rest], zr), fl, None))
    return groups


def _out_of_reach(rt: ph.Reflected, todo: np.ndarray, retry: np.ndarray, x_motor, move_time, k_min,
                  accepted: np.ndarray, groups: list) -> np.ndarray:  # fmt: skip
    """:func:`solve_block`'s servo candidates ``todo[retry]`` (``rt`` theirs) that the current limit cannot move in
    ``T_s`` even at the limit throughout: no root, so the fixed sequences' Newton diverges and the general
    iteration ends at once where the move is all at the limit (:func:`solve_k`'s start).  Found by their floor
    (:func:`clamp_floor`), each is solved at the voltage scale that runs all of it at the limit, flagged
    :data:`CLAMP`, its floor kept (``groups`` gains them, ``accepted`` marks them); the others are returned to retry.
    Half the servo candidates of the bundled axis examples: they no longer pass through two more sequences and the
    general iteration."""
    sub = np.flatnonzero(retry)
    b = todo[sub]
    rs = rt.take(sub)
    fl_t, fl_k = clamp_floor(rs, x_motor[b], k_min[b], 2.0 * x_motor[b] / move_time[b], with_k=True)
    out = (fl_t > move_time[b]) & np.isfinite(fl_k)
    if out.any():
        o = np.flatnonzero(out)
        z0 = initial_k(rs.take(o), x_motor[b[o]], move_time[b[o]])[1]
        ev = evaluate(rs.take(o), fl_k[o], x_motor[b[o]], z0)
        groups.append((b[o], fl_k[o], ev, ev.flags | CLAMP, fl_t[o]))
        accepted[b[o]] = True
        retry = retry.copy()
        retry[sub[o]] = False
    return retry


def _fixed_groups(r: ph.Reflected, seq1, seq2, where, x_motor, move_time, k_min, k, z, conv) -> None:
    """:func:`._fixed.solve_fixed` for the candidates ``where`` (``r``, ``seq1``, ``seq2`` are theirs) along the
    regime sequences ``seq1`` / ``seq2`` (each ``(codes, clamped)``: the regime codes and the segments at the
    current limit), grouped by their numbers of segments; ``k``, ``z``, ``conv`` (whole block) updated in
    place."""
    q1 = fx.sequence(r, seq1[0], 1.0, seq1[1])
    q2 = fx.sequence(r, seq2[0], -1.0, seq2[1])
    key = q1.last * (ph.MAX_SEGMENTS + 1) + q2.last
    for kk in np.unique(key).tolist():
        m1, m2 = divmod(kk, ph.MAX_SEGMENTS + 1)
        grp = np.flatnonzero(key == kk)
        ig = where[grp]
        rg = r if grp.size == where.size else r.take(grp)
        kg, zg, cg = fx.solve_fixed(rg, q1.take(grp, m1 + 1), q2.take(grp, m2 + 1), x_motor[ig], move_time[ig],
                                    k_min[ig], k[ig], z[ig])  # fmt: skip
        k[ig], z[ig], conv[ig] = kg, zg, cg


def general_block(r: ph.Reflected, x_motor: FloatArray, move_time: FloatArray, k_min: FloatArray):
    """The block by the general iteration alone (the benchmarks' baseline, ``USE_FIXED = False``)."""
    k, z, fl = solve_k(r, x_motor, move_time, k_min)
    return [(np.arange(k.shape[0]), k, evaluate(r, k, x_motor, z), fl, None)]


def take_eval(ev: Eval, idx: np.ndarray) -> Eval:
    if ph.is_all(idx, ev.time.shape[0]):
        return ev
    return Eval(*(ph.take_phase(v, idx) if isinstance(v, ph.Phase) else v[idx] for v in
                   (ev.time, ev.z, ev.w_s, ev.lgap, ev.t1, ev.t2, ev.p1, ev.p2, ev.flags)))  # fmt: skip
