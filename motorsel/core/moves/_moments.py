"""Closed-form moments of one exponential segment ``dw/dt = s (alpha - beta w)`` (private helper of
:mod:`motorsel.core.moves._phase`): time, angle, ``int w^2 dt``, charge and ``int i^2 dt``, without
cancellation near ``beta = 0`` (the ``L_m`` functions).  Pure numpy; SI.
"""

from __future__ import annotations

import numpy as np

from motorsel.core.numerics import FloatArray

_SERIES_EPS = 0.1
_N_SERIES = 16  # 0.1^16: below the rounding of the terms


def _series(eps: FloatArray, m: int) -> FloatArray:
    """``sum_{n>=0} eps^n / (n + m)`` by Horner (|eps| < 1/4)."""
    out = np.full_like(eps, 1.0 / (_N_SERIES - 1 + m))
    for n in range(_N_SERIES - 2, -1, -1):
        out = out * eps + 1.0 / (n + m)
    return out


def lfun(eps: FloatArray, upto: int = 2, log_ome: FloatArray | None = None) -> tuple[FloatArray, ...]:
    """``L_m(eps) = int_0^1 z^(m-1) / (1 - eps z) dz`` for m = 1..upto (``eps < 1``), without cancellation.

    ``L_1 = -log1p(-eps) / eps``, ``L_2 = (L_1 - 1) / eps``, ``L_3 = (L_2 - 1/2) / eps``; for ``m >= 2`` and
    ``|eps| < 0.1`` the power series ``sum eps^n / (n + m)``.  ``log_ome``, if given, is ``ln(1 - eps)`` known
    more accurately than from ``eps`` (close to the equilibrium speed, where ``L_1`` grows as ``-ln(1 - eps)``).
    """
    small = np.abs(eps) < _SERIES_EPS
    es = np.where(small, eps, 0.0)
    el = np.where(small, 0.5, eps)  # a stand-in where the series is used
    with np.errstate(divide="ignore", invalid="ignore"):
        # log1p is accurate for every eps: L_1 needs no series (only eps = 0, where it is 1)
        zero = eps == 0.0
        e1 = np.where(zero, 0.5, eps)
        lg1 = np.log1p(-e1) if log_ome is None else log_ome
        l1 = np.where(zero, 1.0, -lg1 / e1)
        out = [l1]
        prev = l1
        any_small = bool(small.any())
        all_small = any_small and bool(small.all())
        # the series only where it is needed (it costs 32 array operations), and only where eps != 0: at 0 it
        # is 1 / m exactly (Horner's last step, 0 + 1/m), and most of its entries are 0 (empty segments)
        where = np.flatnonzero(small & (eps != 0.0)) if any_small else None
        for m in range(2, upto + 1):
            if all_small:
                cur = np.full(eps.shape, 1.0 / m)
            else:
                cur = (prev - 1.0 / (m - 1)) / el
                if any_small:
                    cur = np.where(small, 1.0 / m, cur)
            if where is not None and where.size:
                flat = cur.reshape(-1)  # (a new array: a view of it)
                flat[where] = _series(es.reshape(-1)[where], m)
            out.append(cur)
            prev = cur
    return tuple(out)


def seg_txw2(s: float, alpha, beta, w_a, w_b, log_ome=None):
    """Over a segment: time, angle ``int w dt`` and ``int w^2 dt`` (and ``u_a``, ``dw``, ``nz`` for
    :func:`seg_moments`)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        u_a = alpha - beta * w_a
        dw = w_b - w_a
        nz = dw != 0.0
        eps = np.where(nz, beta * dw / u_a, 0.0)
        if log_ome is not None:
            eps = np.where(nz, -np.expm1(log_ome), 0.0)
        l1, l2, l3 = lfun(eps, 3, log_ome)
        inv = np.where(nz, s * dw / u_a, 0.0)
        t = inv * l1
        x = inv * (w_a * l1 + dw * l2)
        w2 = inv * (w_a * w_a * l1 + 2.0 * w_a * dw * l2 + dw * dw * l3)
    return t, x, w2, u_a, dw, nz


def seg_moments(s: float, alpha, beta, j_eff, l_eff, c_eff, w_a, w_b, k_t, log_ome=None):
    """Over a segment: time, angle, charge ``int i dt`` [C] and ``int i^2 dt`` [A^2 s].

    With ``k_t i = J u + lambda``, ``lambda = L + C w``, ``u = dw/dt``:
    ``int i dt = (J s dw + L t + C x) / k_t`` and
    ``int i^2 dt = (J^2 int u^2 dt + 2 J int u lambda dt + int lambda^2 dt) / k_t^2``.
    """
    t, x, w2, u_a, dw, nz = seg_txw2(s, alpha, beta, w_a, w_b, log_ome)
    # (an unbounded segment of an extreme input gives inf and nan here: the caller rejects such a move)
    with np.errstate(under="ignore", invalid="ignore", over="ignore"):
        u_b = alpha - beta * w_b if log_ome is None else np.where(nz, u_a * np.exp(np.where(nz, log_ome, 0.0)), u_a)
        uu = s * dw * 0.5 * (u_a + u_b)
        ul = s * (l_eff * dw + c_eff * 0.5 * dw * (w_a + w_b))
        ll = l_eff * l_eff * t + 2.0 * l_eff * c_eff * x + c_eff * c_eff * w2
        q = (j_eff * s * dw + l_eff * t + c_eff * x) / k_t
        i2 = (j_eff * j_eff * uu + 2.0 * j_eff * ul + ll) / (k_t * k_t)
    return t, x, q, i2


__all__ = ["lfun", "seg_moments", "seg_txw2"]
