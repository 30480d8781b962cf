"""One phase of a bang-bang move as exponential segments between power-flow regime switches.

Private helper of :mod:`motorsel.core.moves.bangbang` (the model and its derivation are documented there
and in ``docs/axes.md``).  Everything is referred to the motor shaft (speed ``w`` [rad/s], angle [rad]) and
vectorised over candidates (arrays of shape ``(n,)``; per stage ``(S, n)``; per segment ``(M, n)``).

In a segment the regime (forward / backward power flow through each stage) is fixed and
``dw/dt = u(w) = alpha - beta w``.  A phase is described *over speed*: both phases are integrated from
``w = 0`` up to the peak speed (the decelerating phase backwards in time), so one table of segments per phase
and voltage scale ``k`` serves every trial peak speed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from motorsel.core.moves._moments import lfun, seg_moments
from motorsel.core.numerics import FloatArray

MAX_SEGMENTS = 8
"""Most exponential segments per phase (regime switches + 1).  Two stages switch at most twice each per phase
(viscous damping can bring a sign back); more sets the ``SEGMENTS`` bit."""

@dataclass
class Regime:
    """Motor-shaft dynamics of one regime: ``J dw/dt = s k Q - L - (B + C) w``, and per stage the downstream
    torque ``D_j = p_j + q_j w`` along the trajectory (sign of the torque stage ``j`` transmits)."""

    alpha: FloatArray
    beta: FloatArray
    j_eff: FloatArray
    l_eff: FloatArray
    c_eff: FloatArray
    p: FloatArray  # (S, n)
    q: FloatArray  # (S, n)


@dataclass
class Reflected:
    """Per-candidate constants of the chain at the motor shaft (see :func:`reflect`)."""

    jr: FloatArray  # (S, n) J_j / N_j^2
    lr: FloatArray  # (S, n) L_j / N_j
    cr: FloatArray  # (S, n) c_j / N_j^2
    gf: FloatArray  # (S, n) 1 / e_f
    gb: FloatArray  # (S, n) e_b
    nn: FloatArray  # (S, n) N_j
    j0: FloatArray
    friction: FloatArray
    stall: FloatArray  # Q at k = 1
    damping: FloatArray  # Q / N_inf

    table: FloatArray | None = None  # (2^S, F, n) k-independent coefficients of every regime (:func:`tabulate`)
    clamp: FloatArray | None = None  # (n,) the drive's current limit as motor torque ``k_t I_max`` (None: no limit)

    def take(self, idx: np.ndarray) -> Reflected:
        if is_all(idx, self.j0.shape[0]):
            return self
        return Reflected(
            **{k: (None if v is None else np.ascontiguousarray(v[..., idx])) for k, v in self.__dict__.items()}
        )


def is_all(idx: np.ndarray, n: int) -> bool:
    """``idx`` is ``arange(n)`` (taking it would copy everything for nothing)."""
    return idx.size == n and (
        n == 0 or (int(idx[0]) == 0 and int(idx[-1]) == n - 1 and bool(np.all(np.diff(idx) == 1)))
    )


def _fwd_bits(nst: int) -> np.ndarray:
    """(2^S, S) bool: regime code ``c`` has stage ``j`` forward where bit ``j`` of ``c`` is 0."""
    return np.array([[(c >> j) & 1 == 0 for j in range(nst)] for c in range(2**nst)], dtype=bool)


def tabulate(r: Reflected) -> Reflected:
    """``r`` with :attr:`Reflected.table`: per regime code ``c`` (bit ``j`` set = stage ``j`` back-driven) the
    rows ``J_eff, L_eff, C_eff, beta``, then per stage ``dJ_j``, ``dL_j``, ``q_j`` -- all independent of ``k``,
    so that the regime at a voltage scale costs ``alpha = (s k Q - L_eff) / J_eff`` and ``p = dJ alpha + dL``."""
    nst, n = r.jr.shape
    bits = _fwd_bits(nst)
    tab = np.empty((bits.shape[0], 4 + 3 * nst, n))
    for c in range(bits.shape[0]):
        fwd = np.broadcast_to(bits[c][:, None], (nst, n))
        rg = regime(r, fwd, np.zeros(n), 1.0)
        g = np.where(fwd, r.gf, r.gb)
        dj = tab[c, 4 : 4 + nst]
        dl = tab[c, 4 + nst : 4 + 2 * nst]
        dj[-1], dl[-1] = r.jr[-1], r.lr[-1]
        for j in range(nst - 2, -1, -1):
            dj[j] = r.jr[j] + g[j + 1] * dj[j + 1]
            dl[j] = r.lr[j] + g[j + 1] * dl[j + 1]
        tab[c, 0], tab[c, 1], tab[c, 2], tab[c, 3] = rg.j_eff, rg.l_eff, rg.c_eff, rg.beta
        tab[c, 4 + 2 * nst :] = rg.q
    return Reflected(**{**r.__dict__, "table": tab})


def regime(r: Reflected, fwd: np.ndarray, k: FloatArray, s: float) -> Regime:
    """Coefficients of the regime ``fwd`` ((S, n) bool, True = forward power flow) at voltage scale ``s k``."""
    g = np.where(fwd, r.gf, r.gb)
    nst = r.jr.shape[0]
    dj = np.empty_like(r.jr)
    dl = np.empty_like(r.jr)
    dc = np.empty_like(r.jr)
    dj[-1], dl[-1], dc[-1] = r.jr[-1], r.lr[-1], r.cr[-1]
    for j in range(nst - 2, -1, -1):
        dj[j] = r.jr[j] + g[j + 1] * dj[j + 1]
        dl[j] = r.lr[j] + g[j + 1] * dl[j + 1]
        dc[j] = r.cr[j] + g[j + 1] * dc[j + 1]
    j_eff = r.j0 + g[0] * dj[0]
    l_eff = r.friction + g[0] * dl[0]
    c_eff = g[0] * dc[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha = (s * k * r.stall - l_eff) / j_eff
        beta = (r.damping + c_eff) / j_eff
    p = dj * alpha + dl
    q = dc - dj * beta
    return Regime(alpha, beta, j_eff, l_eff, c_eff, p, q)


def static_load(r: Reflected) -> FloatArray:
    """Reflected constant load at rest-on-the-point-of-moving (``a = 0, w = 0``): ``g_1 D_1`` with each stage's
    regime from the sign of what lies downstream (determined from the load backwards, without ambiguity)."""
    nst = r.jr.shape[0]
    d = r.lr[-1]
    for j in range(nst - 1, 0, -1):
        d = r.lr[j - 1] + np.where(d >= 0.0, r.gf[j], r.gb[j]) * d
    return np.where(d >= 0.0, r.gf[0], r.gb[0]) * d


def initial_regime(r: Reflected, k: FloatArray, s: float) -> tuple[np.ndarray, np.ndarray]:
    """The consistent regime at ``w = 0+`` (enumerating the ``2^S`` combinations; the dynamics is unique when
    every regime's effective inertia is positive).  Returns (fwd (S, n), found (n,))."""
    nst, n = r.jr.shape
    fwd = np.ones((nst, n), dtype=bool)
    found = np.zeros(n, dtype=bool)
    for code in range(2**nst):
        trial = np.array([[(code >> j) & 1 == 0] for j in range(nst)], dtype=bool)
        trial = np.broadcast_to(trial, (nst, n))
        rg = regime(r, trial, k, s)
        sig = np.where(rg.p != 0.0, rg.p, rg.q)
        ok = np.all((sig == 0.0) | ((sig > 0.0) == trial), axis=0) & (rg.j_eff > 0.0)
        new = ok & ~found
        fwd = np.where(new, trial, fwd)
        found |= ok
    return fwd, found


@dataclass
class Phase:
    """Segment table of one phase over speed ``[0, top]``: segment ``m`` spans ``[w[m], w[m + 1]]``."""

    s: float
    w: FloatArray  # (M + 1, n) breakpoints
    alpha: FloatArray  # (M, n)
    beta: FloatArray
    j_eff: FloatArray
    l_eff: FloatArray
    c_eff: FloatArray
    p: FloatArray  # (M, S, n)
    q: FloatArray
    code: np.ndarray  # (M, n) regime code of each segment (bit j set: stage j back-driven)
    clamped: np.ndarray  # (M, n) bool: the segment runs at the drive's current limit (constant motor torque)
    cum_t: FloatArray  # (M, n) time from w = 0 to the segment start
    cum_x: FloatArray  # (M, n) angle
    top: FloatArray  # (n,) end speed (phase 1: the equilibrium speed under load)
    complete: np.ndarray  # (n,) bool: reached ``top`` within MAX_SEGMENTS
    jam: np.ndarray  # (n,) bool: a regime with non-positive effective inertia was entered


def seg_tx(s: float, alpha, beta, w_a, w_b, log_ome=None) -> tuple[FloatArray, FloatArray]:
    """Time and motor angle of a segment from ``w_a`` to ``w_b`` (both >= 0); ``log_ome`` =
    ``ln(u(w_b) / u(w_a))`` where it is known more accurately than from ``w_b`` (near the equilibrium speed)."""
    u_a = alpha - beta * w_a
    dw = w_b - w_a
    with np.errstate(divide="ignore", invalid="ignore", under="ignore"):
        eps = np.where(dw != 0.0, beta * dw / u_a, 0.0)
        if log_ome is not None:
            eps = np.where(dw != 0.0, -np.expm1(log_ome), 0.0)
        l1, l2 = lfun(eps, 2, log_ome)
        t = np.where(dw != 0.0, s * dw * l1 / u_a, 0.0)
        x = np.where(dw != 0.0, s * dw * (w_a * l1 + dw * l2) / u_a, 0.0)
    return t, x


def initial_code(r: Reflected, kq: FloatArray) -> tuple[np.ndarray, np.ndarray]:
    """The consistent regime code at ``w = 0+`` under the motor torque ``kq = s k Q`` (:func:`tabulate`'d ``r``):
    the first of the ``2^S`` codes whose signs agree (unique when every regime's effective inertia is
    positive), and whether one exists (code 0, all forward, and the JAM bit where none does)."""
    tab = r.table
    assert tab is not None
    nst, n = r.jr.shape
    bits = _fwd_bits(nst)
    code = np.zeros(n, dtype=np.intp)
    found = np.zeros(n, dtype=bool)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for c in range(tab.shape[0]):
            tc = tab[c]
            a_c = (kq - tc[1]) / tc[0]
            ok = tc[0] > 0.0
            for j in range(nst):
                p_j = tc[4 + j] * a_c + tc[4 + nst + j]
                sig = np.where(p_j != 0.0, p_j, tc[4 + 2 * nst + j])
                ok &= (sig == 0.0) | ((sig > 0.0) == bits[c, j])
            new = ok & ~found
            code[new] = c
            found |= ok
    return code, found


def march(r: Reflected, k: FloatArray, s: float, top: FloatArray | None = None) -> Phase:
    """Segment table of the phase at voltage ``s k V_n`` from ``w = 0`` up to ``top`` (phase 1: to the
    equilibrium speed where ``dw/dt = 0``; pass ``top`` for the decelerating phase).  Needs
    :func:`tabulate`'d ``r``."""
    tab = r.table
    assert tab is not None
    nst, n = r.jr.shape
    nf = tab.shape[1]
    kq = s * k * r.stall
    big_t = r.clamp
    # the drive's current limit: phase 1 is clamped from rest while k Q - D w > T_c (below w_h), phase 2 (over
    # speed from rest, i.e. backwards in time) is clamped above w_h where k Q + D w > T_c
    servo = big_t is not None
    if servo:
        kk = k * r.stall
        with np.errstate(invalid="ignore"):
            w_h = (kk - big_t) / r.damping if s > 0 else (big_t - kk) / r.damping
            cl = kk > big_t if s > 0 else kk >= big_t
        code, found = initial_code(r, s * np.minimum(kk, big_t))
    else:
        w_h = cl = None
        code, found = initial_code(r, kq)
    jam = ~found
    flat_tab = tab.reshape(-1)
    rowoff = (np.arange(nf, dtype=np.intp) * n)[:, None] + np.arange(n, dtype=np.intp)
    w_a = np.zeros(n)
    done = np.zeros(n, dtype=bool)
    keys = ("w", "alpha", "beta", "j", "l", "c", "p", "q", "code", "clamped")
    rows: dict[str, list[FloatArray]] = {k_: [] for k_ in keys}
    top_out = np.zeros(n) if top is None else top
    for _ in range(MAX_SEGMENTS):
        g = flat_tab[code * (nf * n) + rowoff]  # (F, n) rows of each candidate's regime
        j_eff, l_eff, c_eff, beta = g[0], g[1], g[2], g[3]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            q = g[4 + 2 * nst :]
            if servo:  # clamped: the motor torque is s T_c, without the voltage line's slope D
                alpha = (np.where(cl, s * big_t, kq) - l_eff) / j_eff
                beta = np.where(cl, c_eff / j_eff, beta)  # exactly 0 without viscous damping
                dq = g[4 : 4 + nst] * np.where(cl, r.damping / j_eff, 0.0)
                q_c = q + dq  # dC - dJ beta with the clamped beta; the rounding of the sum snapped to 0
                q = np.where(np.abs(q_c) <= 1e-13 * np.abs(dq), 0.0, q_c)
            else:
                alpha = (kq - l_eff) / j_eff
            p = g[4 : 4 + nst] * alpha + g[4 + nst : 4 + 2 * nst]
            jam |= ~done & ~(j_eff > 0.0)
            wc = -p / q
            lim = w_a * (1.0 + 1e-13)
            w_next = np.full(n, np.inf)
            if servo:  # the hand-over between the current limit and the voltage line
                ahead_h = (cl if s > 0 else ~cl) & (w_h > lim) & np.isfinite(w_h)
                w_hand = np.where(ahead_h, w_h, np.inf)
                w_next = w_hand.copy()
            for j in range(nst):
                fwd_j = ((code >> j) & 1) == 0
                ahead = np.where(fwd_j, q[j] < 0.0, q[j] > 0.0) & (wc[j] > lim) & np.isfinite(wc[j])
                wc[j] = np.where(ahead, wc[j], np.inf)
                w_next = np.minimum(w_next, wc[j])
            if top is None:
                w_top = np.where(alpha > 0.0, np.maximum(alpha / beta, w_a), w_a)
                if servo:  # at the current limit beta = C_eff / J_eff can be <= 0 (a self-locking stage's e_b < 0
                    # scales the damping): no equilibrium, the segment runs to its hand-over
                    w_top = np.where(cl & (alpha > 0.0) & ~(beta > 0.0), np.inf, w_top)
                top_out = np.where(done, top_out, w_top)
            else:
                w_top = top
        # a crossing at the equilibrium speed itself (a stage carrying only inertia torque, D_j ~ dw/dt) is
        # never reached: the speed approaches it asymptotically
        end_here = w_next >= w_top * (1.0 - 1e-12)
        w_b = np.where(done, w_a, np.where(end_here, w_top, w_next))
        for key, val in (
            ("w", w_a),
            ("alpha", alpha),
            ("beta", beta),
            ("j", j_eff),
            ("l", l_eff),
            ("c", c_eff),
            ("p", p),
            ("q", q),
            ("code", code),
            ("clamped", np.zeros(n, dtype=bool) if cl is None else cl),
        ):
            rows[key].append(val)
        going = ~done & ~end_here
        for j in range(nst):
            code = code ^ ((going & (wc[j] <= w_next)).astype(np.intp) << j)
        if servo:
            cl = cl ^ (going & (w_hand <= w_next))
        done = done | end_here
        w_a = w_b
        if bool(np.all(done)):
            break
    rows["w"].append(w_a)
    m = len(rows["alpha"])
    w = np.stack(rows["w"])
    al, be = np.stack(rows["alpha"]), np.stack(rows["beta"])
    # cumulative time / angle at the segment starts (the last segment of phase 1 ends at the equilibrium, where
    # its time is infinite: it is never needed in full)
    cum_t = np.zeros((m, n))
    cum_x = np.zeros((m, n))
    for i in range(m - 1):
        wb = w[i + 1]
        t, x = seg_tx(s, al[i], be[i], w[i], wb)
        cum_t[i + 1] = cum_t[i] + t
        cum_x[i + 1] = cum_x[i] + x
    return Phase(
        s=s,
        w=w,
        alpha=al,
        beta=be,
        j_eff=np.stack(rows["j"]),
        l_eff=np.stack(rows["l"]),
        c_eff=np.stack(rows["c"]),
        p=np.stack(rows["p"]),
        q=np.stack(rows["q"]),
        code=np.stack(rows["code"]),
        clamped=np.stack(rows["clamped"]),
        cum_t=cum_t,
        cum_x=cum_x,
        top=top_out,
        complete=done,
        jam=jam,
    )


def take_phase(ph: Phase, idx: np.ndarray) -> Phase:
    """The candidates ``idx`` of a phase table."""
    if is_all(idx, ph.top.shape[0]):
        return ph
    return Phase(**{k: (v if np.ndim(v) == 0 else v[..., idx]) for k, v in ph.__dict__.items()})


def locate(ph: Phase, w: FloatArray) -> np.ndarray:
    """Index (n,) of the segment holding speed ``w``."""
    m = ph.alpha.shape[0]
    if m == 1:
        return np.zeros(w.shape, dtype=np.intp)
    idx = (w > ph.w[1]).astype(np.intp)
    for i in range(2, m):
        idx += w > ph.w[i]
    return idx


def pick(a: FloatArray, idx: np.ndarray) -> FloatArray:
    """``a[idx[i], i]`` for a row-indexed table ``a`` of shape (M, n)."""
    if a.shape[0] == 1:
        return a[0]
    n = a.shape[1]
    return np.ascontiguousarray(a).ravel()[idx * n + np.arange(n)]


def _log_ome(ph: Phase, i, w_a, w, lgap):
    """``ln(u(w) / u(w_a))`` in segment ``i``: from ``lgap = ln(top - w)`` in the segment that ends at the
    equilibrium speed ``top`` (phase 1), else from ``w``."""
    final = pick(ph.w, i + 1) >= ph.top if np.ndim(i) else ph.w[i + 1] >= ph.top
    al = pick(ph.alpha, i) if np.ndim(i) else ph.alpha[i]
    be = pick(ph.beta, i) if np.ndim(i) else ph.beta[i]
    with np.errstate(divide="ignore", invalid="ignore"):
        direct = np.log1p(-be * (w - w_a) / (al - be * w_a))
        return np.where(final, lgap - np.log(ph.top - w_a), direct), final


def eval_tx(ph: Phase, w: FloatArray, lgap: FloatArray | None = None) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Time and angle from ``w = 0`` to ``w`` in the phase, and ``h = 1 / |dw/dt|`` at ``w``.

    ``lgap`` = ``ln(top - w)`` (phase 1 only), exact where ``w`` rounds to ``top``: in the last segment, which
    ends at the equilibrium speed, ``u(w) / u(w_a) = (top - w) / (top - w_a)`` is taken from it, and ``h`` is
    returned multiplied by the gap ``top - w`` (i.e. ``1 / beta`` in that segment).
    """
    idx = locate(ph, w)
    al, be, wa = pick(ph.alpha, idx), pick(ph.beta, idx), pick(ph.w, idx)
    lo = None
    with np.errstate(divide="ignore", over="ignore"):
        h = 1.0 / np.abs(al - be * w)
        if lgap is not None:
            lo, final = _log_ome(ph, idx, wa, w, lgap)
            h = np.where(final, 1.0 / be, np.where(final, 0.0, h) * np.exp(lgap))
    t, x = seg_tx(ph.s, al, be, wa, w, lo)
    return pick(ph.cum_t, idx) + t, pick(ph.cum_x, idx) + x, h


def _span(ph: Phase, i: int, w: FloatArray, lgap: FloatArray | None) -> tuple[FloatArray, FloatArray, Any]:
    """Segment ``i``'s part of the phase from speed 0 to ``w``: its speeds ``(w_a, w_b)`` and ``ln(u_b / u_a)``
    (from ``lgap`` in the segment that ends at the equilibrium speed, as for :func:`eval_tx`; None without)."""
    m = ph.alpha.shape[0]
    wa = np.minimum(ph.w[i], w)
    wb = np.maximum(np.minimum(ph.w[i + 1], w) if i < m - 1 else w, wa)
    if lgap is None:
        return wa, wb, None
    lo, final = _log_ome(ph, i, wa, wb, lgap)
    with np.errstate(divide="ignore", invalid="ignore"):
        direct = np.log1p(-ph.beta[i] * (wb - wa) / (ph.alpha[i] - ph.beta[i] * wa))
    return wa, wb, np.where(final & (w > ph.w[i]), lo, direct)


def moments_to(
    ph: Phase, w: FloatArray, k_t: FloatArray, lgap: FloatArray | None = None
) -> tuple[FloatArray, FloatArray]:
    """Charge and ``int i^2 dt`` of the phase from speed 0 to ``w`` (``lgap`` as for :func:`eval_tx`)."""
    q_tot = np.zeros_like(w)
    i2_tot = np.zeros_like(w)
    for i in range(ph.alpha.shape[0]):
        wa, wb, lo = _span(ph, i, w, lgap)
        _, _, q, i2 = seg_moments(ph.s, ph.alpha[i], ph.beta[i], ph.j_eff[i], ph.l_eff[i], ph.c_eff[i], wa, wb, k_t, lo)
        q_tot += q
        i2_tot += i2
    return q_tot, i2_tot


def clamped_tx(ph: Phase, w: FloatArray, lgap: FloatArray | None = None) -> tuple[FloatArray, FloatArray]:
    """Time and angle spent at the drive's current limit from speed 0 to ``w`` (``lgap`` as for :func:`eval_tx`)."""
    t_tot = np.zeros_like(w)
    x_tot = np.zeros_like(w)
    for i in range(ph.alpha.shape[0]):
        on = ph.clamped[i]
        if not on.any():
            continue
        wa, wb, lo = _span(ph, i, w, lgap)
        t, x = seg_tx(ph.s, ph.alpha[i], ph.beta[i], wa, wb, lo)
        t_tot += np.where(on, t, 0.0)
        x_tot += np.where(on, x, 0.0)
    return t_tot, x_tot
