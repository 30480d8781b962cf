"""The stable elementary functions of ``motorsel.core.numerics`` against mpmath at 40 digits.

The references (``tests/reference/mp_theory.py``) are the textbook definitions (``log(cosh(x))``,
``(exp(x) - 1) / x`` ...) evaluated with as many extra digits as the naive formula loses, so they share
no rewriting with the code.  Where the true value underflows float64 (``ln cosh 1e-300 = 5e-601``) the
code must return the nearest float, i.e. an absolute error below the smallest normal number.

Achieved maximum relative errors are recorded in ``docs/validation.md``; run this file as a script
(``python tests/test_numerics.py``) to re-measure them.
"""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest
from reference import mp_theory as ref

from motorsel.core import numerics

TINY = np.finfo(np.float64).tiny  # smallest normal float64
TOL = 2e-15  # a few ulp: these helpers are the foundation of every psi


def _grid(lo: float, hi: float, n: int) -> np.ndarray:
    pts = np.logspace(np.log10(lo), np.log10(hi), n)
    # the branch switches of the stable forms, with neighbours, must be covered explicitly
    special = [1e-8, 1e-4, 1e-3, 0.05, 0.25, 0.5, 1.0, 2.0, 20.0]
    near = [s * f for s in special for f in (1 - 1e-12, 1.0, 1 + 1e-12)]
    return np.unique(np.concatenate([pts, near]))


def max_error(name: str, xs: np.ndarray) -> tuple[float, float]:
    """Max relative error of ``numerics.<name>`` over ``xs`` (values whose true result is normal) and the x."""
    got = getattr(numerics, name)(xs)
    assert got.shape == xs.shape
    assert np.all(np.isfinite(got)), f"{name} returned non-finite values"
    worst, at = 0.0, float("nan")
    for x, g in zip(xs, got, strict=True):
        want = getattr(ref, name)(float(x))
        if abs(want) < TINY:  # underflows in float64: must be the nearest float (0 or subnormal)
            assert abs(float(g) - want) <= TINY, f"{name}({x}) = {g}, true {mp.nstr(want, 5)}"
            continue
        e = ref.rel(g, want)
        if e > worst:
            worst, at = e, float(x)
    return worst, at


CASES = {
    # name: positive-argument grid (mirrored to negative arguments where the function is defined there)
    "ln_cosh": (_grid(1e-300, 1e6, 400), True),
    "ln_cosh_over_sq": (_grid(1e-300, 1e6, 400), True),
    "tanh_over_x": (_grid(1e-300, 1e6, 300), True),
    "sech_sq": (_grid(1e-300, 700.0, 300), True),
    "one_minus_tanh": (_grid(1e-300, 700.0, 300), False),
    "expm1_over_x": (_grid(1e-300, 700.0, 300), True),
    "expm1_minus_x_over_sq": (_grid(1e-300, 700.0, 300), True),
    "arccosh_exp": (_grid(1e-300, 1e6, 400), False),
    "f_ratio": (_grid(1e-300, 1e6, 300), False),
    "f_ratio_minus_one": (_grid(1e-300, 1e6, 300), False),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_helper_matches_mpmath(name: str) -> None:
    xs, mirrored = CASES[name]
    if mirrored:
        xs = np.concatenate([-xs[::-1], xs])
    worst, at = max_error(name, xs)
    assert worst < TOL, f"{name}: max relative error {worst:.3g} at x = {at!r}"


def test_f_ratio_derivative_matches_mpmath() -> None:
    """``df/dGamma``: compared with mpmath's numerical derivative of ``Gamma tanh Gamma / ln cosh Gamma``."""
    xs = _grid(1e-6, 1e4, 120)
    got = numerics.f_ratio_derivative(xs)
    errs = [ref.rel(g, ref.f_ratio_derivative(float(x))) for x, g in zip(xs, got, strict=True)]
    # the closed form subtracts nearly equal terms just above its series switch at 0.05 and for large
    # Gamma (where df/dGamma ~ -ln 2 / Gamma^2): 1e-12 relative is what the optimum solver needs
    assert max(errs) < 1e-12, f"max relative error {max(errs):.3g} at {xs[int(np.argmax(errs))]!r}"


def test_ln_cosh_extremes_exact() -> None:
    """Spot values with known closed forms: ln cosh 0 = 0; for huge x, ln cosh x = x - ln 2 to double precision."""
    assert float(numerics.ln_cosh(0.0)) == 0.0
    assert float(numerics.ln_cosh(1e6)) == pytest.approx(1e6 - np.log(2.0), rel=1e-16)
    assert float(numerics.ln_cosh(-1e300)) == pytest.approx(1e300, rel=1e-16)
    assert float(numerics.ln_cosh_over_sq(0.0)) == 0.5
    assert float(numerics.tanh_over_x(0.0)) == 1.0
    assert float(numerics.expm1_over_x(0.0)) == 1.0
    assert float(numerics.expm1_minus_x_over_sq(0.0)) == 0.5
    assert float(numerics.arccosh_exp(0.0)) == 0.0


def test_scalar_in_zero_d_out_and_broadcast() -> None:
    for name in CASES:
        fn = getattr(numerics, name)
        assert np.shape(fn(0.7)) == (), name
        assert fn(np.ones((3, 1, 2))).shape == (3, 1, 2), name


if __name__ == "__main__":
    for name, (xs, mirrored) in sorted(CASES.items()):
        if mirrored:
            xs = np.concatenate([-xs[::-1], xs])
        w, at = max_error(name, xs)
        print(f"{name:24s} max rel err {w:.2e} at x = {at:.6g}  ({xs.size} points)")
