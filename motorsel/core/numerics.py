"""Numerically stable elementary functions used by the theory.

Every function takes a float or a numpy array and returns an array of the same shape (a 0-d array for
a scalar input).  Each one is written so that it neither overflows for large arguments nor loses digits
to cancellation for small ones; the tests compare them with mpmath at 40 digits over the whole range.

The key quantity of the paper is ``ln cosh(Gamma)``:

* for ``Gamma >= 1`` it is ``Gamma - ln 2 + log1p(exp(-2 Gamma))`` (no overflow, ``cosh`` is never formed);
* for ``Gamma < 1`` it is ``log1p(2 sinh^2(Gamma / 2))`` (no cancellation: ``cosh - 1`` is never formed);
* the ratio ``ln cosh(Gamma) / Gamma^2`` (which tends to 1/2) is given by its Taylor series below
  ``1e-3`` so that it stays exact when ``Gamma^2`` would underflow.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

_LN2 = float(np.log(2.0))

FloatArray = NDArray[np.float64]


def _arr(x: ArrayLike) -> FloatArray:
    return np.asarray(x, dtype=np.float64)


def ln_cosh(x: ArrayLike) -> FloatArray:
    """``ln(cosh(x))`` without overflow or cancellation.

    Parameters
    ----------
    x : float or array_like
        Argument (dimensionless), any real value.

    Returns
    -------
    ndarray
        ``ln cosh x``, accurate to a few ulp for every finite ``x``.
    """
    a = np.abs(_arr(x))
    with np.errstate(over="ignore", under="ignore"):
        small = np.log1p(2.0 * np.sinh(0.5 * np.minimum(a, 1.0)) ** 2)
        large = a - _LN2 + np.log1p(np.exp(-2.0 * a))
    return np.where(a < 1.0, small, large)


def ln_cosh_over_sq(x: ArrayLike) -> FloatArray:
    """``ln(cosh(x)) / x**2``, which tends to 1/2 as ``x -> 0``.

    Parameters
    ----------
    x : float or array_like
        Argument (dimensionless).

    Returns
    -------
    ndarray
        The ratio, exact at ``x = 0`` (value 0.5) and free of underflow for tiny ``x``.
    """
    a = np.abs(_arr(x))
    x2 = a * a
    series = 0.5 + x2 * (-1.0 / 12.0 + x2 * (1.0 / 45.0 + x2 * (-17.0 / 2520.0)))
    with np.errstate(divide="ignore", invalid="ignore"):
        direct = ln_cosh(a) / x2
    return np.where(a < 1e-3, series, direct)


def one_minus_tanh(x: ArrayLike) -> FloatArray:
    """``1 - tanh(x)`` for ``x >= 0`` without cancellation (``2 e^{-2x} / (1 + e^{-2x})``).

    Parameters
    ----------
    x : float or array_like
        Non-negative argument.

    Returns
    -------
    ndarray
    """
    e = np.exp(-2.0 * _arr(x))
    return 2.0 * e / (1.0 + e)


def sech_sq(x: ArrayLike) -> FloatArray:
    """``sech(x)**2 = 1 - tanh(x)**2`` without overflow (``4 e^{-2|x|} / (1 + e^{-2|x|})^2``).

    Parameters
    ----------
    x : float or array_like
        Argument (dimensionless).

    Returns
    -------
    ndarray
        Same shape as ``x``.
    """
    e = np.exp(-2.0 * np.abs(_arr(x)))
    return 4.0 * e / (1.0 + e) ** 2


def tanh_over_x(x: ArrayLike) -> FloatArray:
    """``tanh(x) / x``, equal to 1 at ``x = 0``.

    Parameters
    ----------
    x : float or array_like
        Argument (dimensionless).

    Returns
    -------
    ndarray
        Same shape as ``x``.
    """
    a = _arr(x)
    x2 = a * a
    with np.errstate(divide="ignore", invalid="ignore"):
        direct = np.tanh(a) / a
    return np.where(np.abs(a) < 1e-4, 1.0 - x2 / 3.0 + 2.0 * x2 * x2 / 15.0, direct)


def expm1_over_x(x: ArrayLike) -> FloatArray:
    """``(exp(x) - 1) / x``, equal to 1 at ``x = 0``, for ``x <= ~700``.

    Parameters
    ----------
    x : float or array_like
        Argument (dimensionless), at most ~700.

    Returns
    -------
    ndarray
        Same shape as ``x``.
    """
    a = _arr(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        direct = np.expm1(a) / a
    return np.where(np.abs(a) < 1e-8, 1.0 + 0.5 * a, direct)


def expm1_minus_x_over_sq(x: ArrayLike) -> FloatArray:
    """``(exp(x) - 1 - x) / x**2``, equal to 1/2 at ``x = 0``, for ``x <= ~700``.

    Below ``|x| = 0.25`` the Taylor series (to ``x^14``) is used, so no digits are lost to cancellation.

    Parameters
    ----------
    x : float or array_like
        Argument (dimensionless), at most ~700.

    Returns
    -------
    ndarray
        Same shape as ``x``.
    """
    a = _arr(x)
    small = np.abs(a) < 0.25
    if a.ndim and small.any() and not small.all():  # each form only where it is used (elementwise: the same bits)
        out = np.empty_like(a)
        out[small] = _em1x2_series(a[small])
        out[~small] = _em1x2_direct(a[~small])
        return out
    return np.where(small, _em1x2_series(a), _em1x2_direct(a))


# sum_{k>=0} x^k / (k+2)!, Horner form, 15 terms: truncation below 1e-20 relative for |x| < 0.25.
_EM1X2 = [1.0 / float(np.prod(np.arange(1, k + 3, dtype=np.float64))) for k in range(15)]


def _em1x2_series(a: FloatArray) -> FloatArray:
    series = np.zeros_like(a)
    for c in reversed(_EM1X2):
        series = series * a + c
    return series


def _em1x2_direct(a: FloatArray) -> FloatArray:
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return (np.expm1(a) - a) / (a * a)


def arccosh_exp(x: ArrayLike) -> FloatArray:
    """``arccosh(exp(x))`` for ``x >= 0`` without overflow or cancellation.

    For ``x >= 1`` it is ``x + log1p(sqrt(1 - e^{-2x}))``; below, with ``u = expm1(x)``,
    ``log1p(u + sqrt(u (u + 2)))`` (which behaves as ``sqrt(2 x)`` near 0).

    Parameters
    ----------
    x : float or array_like
        Argument (dimensionless), >= 0.

    Returns
    -------
    ndarray
        Same shape as ``x``.
    """
    a = _arr(x)
    am = np.minimum(a, 1.0)
    u = np.expm1(am)
    small = np.log1p(u + np.sqrt(u * (u + 2.0)))
    large = a + np.log1p(np.sqrt(-np.expm1(-2.0 * np.maximum(a, 1.0))))
    return np.where(a < 1.0, small, large)


def f_ratio(gamma: ArrayLike) -> FloatArray:
    """``f(Gamma) = Gamma tanh(Gamma) / ln cosh(Gamma)``: 2 at 0, decreasing to 1 as ``Gamma -> inf``.

    This ratio appears in every optimality condition (it is ``d ln(ln cosh G) / d ln G``).

    Parameters
    ----------
    gamma : float or array_like
        ``Gamma`` (dimensionless, >= 0).

    Returns
    -------
    ndarray
        ``f`` in (1, 2].
    """
    g = _arr(gamma)
    return tanh_over_x(g) / ln_cosh_over_sq(g)


def f_ratio_minus_one(gamma: ArrayLike) -> FloatArray:
    """``f(Gamma) - 1`` without cancellation for large ``Gamma`` (where it behaves as ``ln 2 / Gamma``).

    Parameters
    ----------
    gamma : float or array_like
        ``Gamma`` (dimensionless, >= 0).

    Returns
    -------
    ndarray
        ``f - 1`` in (0, 1].
    """
    g = _arr(gamma)
    gl = np.maximum(g, 1.0)
    e = np.exp(-2.0 * gl)
    # Gamma tanh Gamma - ln cosh Gamma = ln 2 - Gamma (1 - tanh Gamma) - log1p(e^{-2 Gamma})
    num_large = _LN2 - gl * (2.0 * e / (1.0 + e)) - np.log1p(e)
    large = num_large / ln_cosh(gl)
    return np.where(g < 1.0, f_ratio(np.minimum(g, 1.0)) - 1.0, large)


def f_ratio_derivative(gamma: ArrayLike) -> FloatArray:
    """``df/dGamma`` of :func:`f_ratio` (series below 0.05, closed forms above; tends to ``-ln 2 / Gamma^2``).

    Parameters
    ----------
    gamma : float or array_like
        ``Gamma`` (dimensionless, >= 0).

    Returns
    -------
    ndarray
        ``df/dGamma`` (<= 0).
    """
    g = _arr(gamma)
    with np.errstate(over="ignore", under="ignore"):  # huge Gamma: the true value underflows to -0
        g2 = g * g
        # Taylor series to Gamma^9 (the Gamma^9 term, -10067/149688, keeps it at 1e-15 relative up to the switch)
        series = g * (
            -2.0 / 3.0 + g2 * (22.0 / 45.0 + g2 * (-173.0 / 630.0 + g2 * (659.0 / 4725.0 + g2 * (-10067.0 / 149688.0))))
        )
        gl = np.maximum(g, 0.05)
        t = np.tanh(gl)
        lc = ln_cosh(gl)
        s2 = sech_sq(gl)
        direct = t / lc + gl * s2 / lc - gl * t * t / (lc * lc)
        # For Gamma >= 1 the first and last terms cancel (df/dGamma ~ -ln 2 / Gamma^2); with
        # ln cosh - Gamma tanh = log1p(e^{-2 Gamma}) - ln 2 + Gamma (1 - tanh) the numerator has no cancellation.
        gh = np.maximum(g, 1.0)
        th, lch, s2h = np.tanh(gh), ln_cosh(gh), sech_sq(gh)
        e = np.exp(-2.0 * gh)
        large = (th * (gh * one_minus_tanh(gh) + np.log1p(e) - _LN2) + gh * s2h * lch) / (lch * lch)
    return np.where(g < 0.05, series, np.where(g < 1.0, direct, large))
