"""The switch instants of the time-optimal voltage-mode move with winding inductance (for :mod:`.inductive`).

The move is ``+U`` from rest, ``-U`` from ``t_1``, ``+U`` from ``t_2`` to ``T``.  In the backward times
``a = T - t_1``, ``b = T - t_2`` (``0 < b < a < T``) the two rest conditions ``i(T) = w(T) = 0`` do not depend on
``U`` (the system is linear) and read, for both eigenvalues ``-lambda`` of the winding (``docs/inductance.md``),

    e^{-lambda b} - e^{-lambda a} = (1 - e^{-lambda T}) / 2,

or in the real form of :mod:`._inductive_segments` (half the sum and the divided difference of the two)

    F1 = E(b) - E(a) - (1 - E(T)) / 2 = 0,   F2 = S(b) - S(a) + S(T) / 2 = 0.

Overdamped (real eigenvalues, critical damping included): the slow eigenvalue's equation gives ``a(b)`` in closed
form, and ``F2(b, a(b))`` is strictly increasing in ``b`` on the bracket ``(0, phi_1)``, ``phi_1 =
T/2 - ln cosh(lambda_1 T / 2) / lambda_1`` (negative at 0, positive at ``phi_1``): a safeguarded Newton.
Underdamped: continuation in ``L`` from the critically damped winding of the same ``R, J, k`` (2-D Newton per step),
then Pontryagin's condition is checked (the switching function has no zero but ``t_1``, ``t_2``; guaranteed where
``omega T < pi``, which holds whenever ``T < pi tau_m``).
"""

from __future__ import annotations

import numpy as np

from motorsel.core.moves import _inductive_segments as sg
from motorsel.core.numerics import FloatArray, ln_cosh, ln_cosh_over_sq

_EPS = float(np.finfo(np.float64).eps)
_STEPS = 1.25  # continuation: L grows by at most this factor per step (where the fast steps did not converge)
_FAST_STEPS = 4.0  # the first try's factor
_MAX_STEPS = 200


def phi(lam: FloatArray, t: FloatArray) -> FloatArray:
    """``T/2 - ln cosh(lambda T / 2) / lambda``: ``a`` at ``b = 0`` (the paper's ``T - t_1``)."""
    y = 0.5 * lam * t
    return 0.5 * t * (1.0 - y * ln_cosh_over_sq(y))


def _a_of_b(l1: FloatArray, h1: FloatArray, b: FloatArray) -> FloatArray:
    return -np.log1p(np.expm1(-l1 * b) - h1) / l1


def _expm1_over_x(x: FloatArray) -> FloatArray:
    """:func:`motorsel.core.numerics.expm1_over_x` inside the caller's ``errstate`` (the same operations)."""
    return np.where(np.abs(x) < 1e-8, 1.0 + 0.5 * x, np.expm1(x) / x)


def overdamped(r: sg.Rates, t: FloatArray, iters: int = 200) -> tuple[FloatArray, FloatArray, np.ndarray]:
    """``(b, a, converged)`` for real eigenvalues (``r.over``), by a safeguarded Newton in ``b``.

    Each step works on the candidates not yet converged only (most take 2 steps; a few need the bisection's
    ~50), so the cost follows the sum of the steps, not the slowest one times all."""
    with np.errstate(all="ignore"):
        l1, l2 = r.slow, r.alpha + r.root
        h1 = -0.5 * np.expm1(-l1 * t)
        hi = phi(l1, t)
        lo = np.zeros_like(hi)
        b = -np.log(-0.5 * np.expm1(-l2 * t) + np.exp(-l2 * hi)) / l2  # the fast equation with a = phi_1
        b = np.where((b > 0.0) & (b < hi), b, 0.5 * hi)
        _, s_t = sg.es(r, t)
        done = np.zeros(b.shape, dtype=bool)
        act = np.arange(b.size)
        # sg.es, sg.d_es and sg.es_scaled written out for real eigenvalues (every candidate here), the same
        # operations on the rates' products formed once (the loop runs on a few candidates for most of its steps)
        n1, n2, m2 = -l1, -l2, -2.0 * r.root  # e^{-l1 t}, e^{-l2 t}, e^{-2 gamma t} = e^{n t}
        l1a, h1a, s_ta, alpha = l1, h1, s_t, r.alpha
        ba, loa, hia = b, lo, hi
        for _ in range(iters):
            xb = n1 * ba
            a = -np.log1p(np.expm1(xb) - h1a) / l1a  # _a_of_b
            slow_b = np.exp(xb)
            e_b = 0.5 * (slow_b + np.exp(n2 * ba))
            s_b = slow_b * ba * _expm1_over_x(m2 * ba)
            ya = m2 * a
            xa = _expm1_over_x(ya)
            f = s_b - np.exp(n1 * a) * a * xa + 0.5 * s_ta
            ds_b = e_b - alpha * s_b
            # S'(a) a'(b) = (E(a) - alpha S(a)) e^{-l1 b} / e^{-l1 a}, both scaled by e^{l1 a} (sg.es_scaled)
            df = ds_b - (0.5 * (1.0 + np.exp(ya)) - alpha * (a * xa)) * slow_b
            loa = np.where(f < 0.0, ba, loa)
            hia = np.where(f > 0.0, ba, hia)
            bn = ba - f / df
            # a Newton step of a few ulp is the root (f at its rounding noise): taken, even where the noise puts
            # it a rounding outside the bracket (bisecting from there took ~35 more steps, on 5 % of the calls)
            tiny = np.abs(bn - ba) <= 4.0 * _EPS * ba
            inside = ((bn > loa) & (bn < hia) | tiny) & np.isfinite(bn)
            bn = np.where(inside, bn, 0.5 * (loa + hia))
            conv = tiny | (f == 0.0) | (hia - loa <= 4.0 * _EPS * hia)
            b[act] = bn
            done[act] = conv
            keep = ~conv
            if not keep.any():
                break
            act = act[keep]
            n1, n2, m2, alpha = n1[keep], n2[keep], m2[keep], alpha[keep]
            l1a, h1a, s_ta = l1a[keep], h1a[keep], s_ta[keep]
            ba, loa, hia = bn[keep], loa[keep], hia[keep]
        a = _a_of_b(l1, h1, b)
        ok = done & np.isfinite(a) & (b > 0.0) & (a > b) & (a < t)
    return b, a, ok


def distance_per_volt_over(r: sg.Rates, t: FloatArray, b: FloatArray) -> FloatArray:
    """``T - 2 (a - b)`` (``k_e x(T) / U``) for real eigenvalues, without the cancellation of the difference:
    ``(2 / lambda_1) [ln cosh(y) + log1p(-tanh(y) expm1(lambda_1 b))]``, ``y = lambda_1 T / 2``."""
    with np.errstate(all="ignore"):
        l1 = r.slow
        y = 0.5 * l1 * t
        return 2.0 * (ln_cosh(y) + np.log1p(-np.tanh(y) * np.expm1(l1 * b))) / l1


def _residual(r: sg.Rates, e_t: FloatArray, s_t: FloatArray, b: FloatArray, a: FloatArray):
    e_b, s_b = sg.es(r, b)
    e_a, s_a = sg.es(r, a)
    f1 = e_b - e_a - 0.5 * (1.0 - e_t)
    f2 = s_b - s_a + 0.5 * s_t
    de_b, ds_b = sg.d_es(r, e_b, s_b)
    de_a, ds_a = sg.d_es(r, e_a, s_a)
    return f1, f2, de_b, -de_a, ds_b, -ds_a


def newton2(
    r: sg.Rates, t: FloatArray, b: FloatArray, a: FloatArray, iters: int
) -> tuple[FloatArray, FloatArray, np.ndarray]:
    """Newton on ``(F1, F2) = 0`` in ``(b, a)`` kept inside ``0 < b < a < T``; ``converged`` where the last step was
    below the rounding (or the steps stopped shrinking below ``1e-10 a``).

    Each step works on the candidates not yet converged only (a converged one is left as it is: the same numbers
    as iterating all of them together, the cost the sum of the steps)."""
    b, a = np.array(b, dtype=np.float64), np.array(a, dtype=np.float64)
    done = np.zeros(b.shape, dtype=bool)
    act = np.arange(b.size)
    rk, ba, aa = r, b, a
    prev = np.full(b.shape, np.inf)
    with np.errstate(all="ignore"):
        e_t, s_t = sg.es(r, t)
        for _ in range(iters):
            f1, f2, j11, j12, j21, j22 = _residual(rk, e_t, s_t, ba, aa)
            det = j11 * j22 - j12 * j21
            db = (-f1 * j22 + j12 * f2) / det
            da = (-j11 * f2 + j21 * f1) / det
            lam = np.ones_like(ba)
            tk = t[act]
            for _ in range(40):  # shorten the step until it stays inside the domain
                bn, an = ba + lam * db, aa + lam * da
                bad = ~((bn > 0.0) & (an > bn) & (an < tk))
                if not bad.any():
                    break
                lam = np.where(bad, 0.5 * lam, lam)
            bn, an = ba + lam * db, aa + lam * da
            good = np.isfinite(bn) & np.isfinite(an) & (bn > 0.0) & (an > bn) & (an < tk)
            # the times are known to the rounding of the longest, a (a step of a few ulp of a is noise)
            conv = good & (np.abs(lam * db) <= 16.0 * _EPS * aa) & (np.abs(lam * da) <= 16.0 * _EPS * aa)
            conv |= good & (f1 == 0.0) & (f2 == 0.0)
            # or stalled at the rounding noise of an ill-conditioned system (the rest check in the caller decides)
            size = np.maximum(np.abs(lam * db), np.abs(lam * da))
            conv |= good & (size <= 1e-10 * aa) & (size >= 0.5 * prev)
            prev = np.where(good, size, prev)
            ba = np.where(good, bn, ba)
            aa = np.where(good, an, aa)
            b[act], a[act] = ba, aa
            done[act] = conv
            keep = ~conv
            if not keep.any():
                break
            act = act[keep]
            rk, ba, aa, prev = rk.take(keep), ba[keep], aa[keep], prev[keep]
            e_t, s_t = e_t[keep], s_t[keep]
    return b, a, done


def underdamped(res: FloatArray, ind: FloatArray, ke: FloatArray, kt: FloatArray, inertia: FloatArray,
                t: FloatArray) -> tuple[FloatArray, FloatArray, np.ndarray]:  # fmt: skip
    """``(b, a, converged)`` for complex eigenvalues: from the critically damped winding ``L_c = R^2 J / (4 k_e k_t)``
    (solved by :func:`overdamped`) along ``L_c (L / L_c)^s``, ``s`` from 0 to 1, by Newton at every step: steps of
    :data:`_FAST_STEPS` in ``L`` first, of :data:`_STEPS` for a candidate whose last Newton did not converge."""
    b, a, conv = _continuation(res, ind, ke, kt, inertia, t, _FAST_STEPS)
    redo = np.flatnonzero(~conv)
    if redo.size and _FAST_STEPS != _STEPS:
        b[redo], a[redo], conv[redo] = _continuation(res[redo], ind[redo], ke[redo], kt[redo], inertia[redo],
                                                     t[redo], _STEPS)  # fmt: skip
    return b, a, conv


def _continuation(res: FloatArray, ind: FloatArray, ke: FloatArray, kt: FloatArray, inertia: FloatArray,
                  t: FloatArray, factor: float) -> tuple[FloatArray, FloatArray, np.ndarray]:  # fmt: skip
    """:func:`underdamped` with ``L`` growing by at most ``factor`` per step."""
    l_c = res * res * inertia / (4.0 * ke * kt)
    b, a, ok = overdamped(sg.rates(res, l_c, ke, kt, inertia, critical=True), t)
    ratio = np.log(ind / l_c)
    # each candidate's own number of steps (a strongly underdamped one does not hold the others back)
    steps = np.clip(np.ceil(ratio / np.log(factor)), 1, _MAX_STEPS).astype(np.int64)
    conv = np.zeros(b.shape, dtype=bool)
    for j in range(1, int(np.max(steps, initial=1)) + 1):
        act = np.flatnonzero(steps >= j)
        last = steps[act] == j
        for idx, it in ((act[~last], 8), (act[last], 60)):
            if idx.size == 0:
                continue
            r = sg.rates(res[idx], l_c[idx] * np.exp(ratio[idx] * (j / steps[idx])), ke[idx], kt[idx], inertia[idx])
            b[idx], a[idx], conv[idx] = newton2(r, t[idx], b[idx], a[idx], it)
    return b, a, ok & conv


def pontryagin_ok(r: sg.Rates, t: FloatArray, b: FloatArray, a: FloatArray) -> np.ndarray:
    """Whether the switching function ``sigma(tau) = c0 + f(tau)``, ``f = c1 E(tau) + c2 S(tau)`` (``tau = T - t``),
    that vanishes at ``b`` and ``a`` has no other zero in ``(0, T)`` and the move's signs (``sigma(0)`` and ``sigma(T)``
    alike, the other sign between ``b`` and ``a``); checked where
    ``omega T >= pi`` (elsewhere true by Rolle: ``sigma'`` has one zero).

    Exact, not sampled: ``f`` is a damped oscillation without offset, so ``sigma``'s extremes are ``x_0 + j pi /
    omega`` (the zeros of ``f'``), ``f`` there is ``f(x_0) (-q)^j`` with ``q = e^{-alpha pi / omega}``, and
    ``sigma`` is monotone between them: its zeros are the sign changes of ``sigma(0), sigma(x_0), ...,
    sigma(x_(N-1)), sigma(T)``, counted in closed form (the extremes with ``|f| > |c0|`` alternate in sign, the
    others have ``c0``'s) however many periods the move holds.  An extreme within ``1e-12`` of ``|c0|`` (a double
    zero, within rounding) is not counted as a crossing."""
    need = ~r.over & (r.root * t >= np.pi)
    ok = np.ones(b.shape, dtype=bool)
    if not need.any():
        return ok
    k = np.flatnonzero(need)
    rk, tk, bk = r.take(k), t[k], b[k]
    with np.errstate(all="ignore"):
        e_t, s_t = sg.es(rk, tk)
        c1, c2 = -0.5 * s_t, -0.5 * (1.0 - e_t)
        e_b, s_b = sg.es(rk, bk)
        c0 = -(c1 * e_b + c2 * s_b)
        x0 = sg.zeros(rk, c2 - rk.alpha * c1, rk.gamma2 * c1 - rk.alpha * c2, tk, 1)[0]  # sigma's first extreme
        half = np.pi / rk.root
        n_ext = np.where(x0 < tk, 1.0 + np.floor((tk - x0) / half), 0.0)
        e_x, s_x = sg.es(rk, x0)
        f0 = c1 * e_x + c2 * s_x
        s_0, s_end = c0 + c1, c0 + c1 * e_t + c2 * s_t  # sigma(0) (E = 1, S = 0) and sigma(T)
        lq = rk.alpha * half
        big = np.log(np.abs(f0)) - np.log(np.abs(c0)) - 1e-12  # |f_j| > |c0| (1 + 1e-12) for j < big / lq
        n_big = np.clip(np.ceil(np.where(np.isfinite(big), big / lq, np.inf)), 0.0, n_ext)
        n_big = np.where(np.isnan(n_big), n_ext, n_big)
        so, sc = np.sign(f0), np.sign(c0)
        alt = np.where(np.mod(np.maximum(n_big - 1.0, 0.0), 2.0) == 1.0, -so, so)  # sign of the last big one
        changes = np.maximum(n_big - 1.0, 0.0) + ((n_big > 0.0) & (n_big < n_ext) & (alt != sc))
        first = np.where(n_big > 0.0, so, sc)
        last = np.where(n_big == n_ext, alt, sc)
        scale = np.maximum(np.maximum(np.abs(c0), np.abs(f0)), np.maximum(np.abs(s_0), np.abs(s_end)))
        tiny = 1e-12 * scale
        sg0 = np.where(np.abs(s_0) <= tiny, first, np.sign(s_0))
        sg_end = np.where(np.abs(s_end) <= tiny, last, np.sign(s_end))
        ends = np.where(n_ext > 0.0, (sg0 != first).astype(float) + (last != sg_end), (sg0 != sg_end).astype(float))
        zeros = np.where(n_ext > 0.0, changes, 0.0) + ends
        # and the move's signs: sigma(T) (on (a, T)) and sigma(0) (on (0, b)) alike, the middle (b, a) the other's
        e_m, s_m = sg.es(rk, 0.5 * (a[k] + bk))
        sign_mid = np.sign(c0 + c1 * e_m + c2 * s_m)
        signs = (sign_mid != 0.0) & (sg0 == sg_end) & (sign_mid != sg0)
    ok[k] = (zeros == 2.0) & (sc != 0.0) & signs
    return ok


__all__ = ["distance_per_volt_over", "newton2", "overdamped", "phi", "pontryagin_ok", "underdamped"]
