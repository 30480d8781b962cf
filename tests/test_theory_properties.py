"""Property tests (hypothesis) of the theory core: inequalities, minima, limits, monotonicity, shapes.

Each property is a consequence of the physics (stated per test), not a restatement of the code.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis_helpers import eta_near_zero_and_one, log_floats

from motorsel.core import optimum, theory

SETTINGS = settings(max_examples=150, deadline=None)
EPS = np.finfo(np.float64).eps

# log-spread: plain st.floats(1e-6, 1e6) puts ~85 % of the examples above 1e5 (see hypothesis_helpers)
taus = log_floats(1e-6, 1e6)
etas = st.one_of(eta_near_zero_and_one(1e-300), st.sampled_from([1e-300, 1e-12, 0.5, 1 - 1e-12]))
omes = log_floats(1e-300, 0.5)  # small 1 - eta, given explicitly
gammas = log_floats(1e-8, 1e5)
rhos = st.one_of(st.just(0.0), log_floats(1e-9, 100.0))
objectives = st.sampled_from(optimum.OBJECTIVES)
PSI = {"rated": theory.psi_io, "peak": theory.psi_ir, "average": theory.psi_iav}


# ------------------------------------------------------------------------------------------------
# inequalities between the powers (Eqs. 39, 42, 46) and finiteness over the whole valid range
# ------------------------------------------------------------------------------------------------


@SETTINGS
@given(eta=etas, tau=taus)
def test_power_ordering_and_finiteness(eta: float, tau: float) -> None:
    """``psi_ir = psi_io (1 + tanh)`` lies in [psi_io, 2 psi_io]; ``psi_iav = psi_io tanh(G)/G <= psi_io``.

    (Just after reversal the current is ``(1 + N_m/N_m_inf)`` times the stall current, at most twice; the
    average current is below the stall current.)  Nothing is NaN or inf for valid input.
    """
    pio, pir, piav, pm = (f(eta, tau) for f in (theory.psi_io, theory.psi_ir, theory.psi_iav, theory.psi_m))
    for v in (pio, pir, piav, pm):
        assert np.isfinite(v) and v > 0.0
    assert pio * (1 - 4 * EPS) <= pir <= 2.0 * pio * (1 + 4 * EPS)
    assert piav <= pio * (1 + 4 * EPS)
    assert pm == pytest.approx(pio / 4.0, rel=4 * EPS)


@SETTINGS
@given(ome=omes, tau=taus)
def test_eta_near_one_with_one_minus_eta_given(ome: float, tau: float) -> None:
    """With ``1 - eta`` given (down to 1e-300) the powers stay finite and scale exactly as ``1 / (1 - eta)``."""
    eta = 1.0 - ome
    for f in (theory.psi_m, theory.psi_io, theory.psi_ir, theory.psi_iav):
        v = f(eta, tau, ome)
        assert np.isfinite(v) and v > 0.0
        # halving 1 - eta at the same eta doubles psi (1/(1-eta) is the only place it enters)
        assert f(eta, tau, ome / 2.0) == pytest.approx(2.0 * v, rel=4 * EPS)


# ------------------------------------------------------------------------------------------------
# the optimum
# ------------------------------------------------------------------------------------------------


@SETTINGS
@given(tau=taus, objective=objectives)
def test_optimum_is_a_minimum(tau: float, objective: str) -> None:
    """psi at ``eta_op (1 +- 1e-4)`` is not lower, and no point of a coarse eta grid is lower either."""
    psi = PSI[objective]
    e = float(optimum.optimal_eta(tau, objective))
    assert 0.0 < e <= 0.5 * (1 + 4 * EPS)
    p0 = float(psi(e, tau))
    tol = 1 + 1e-14  # evaluation noise; the second-order rise at 1e-4 is ~1e-8 relative
    assert float(psi(e * (1 - 1e-4), tau)) * tol >= p0
    assert float(psi(e * (1 + 1e-4), tau)) * tol >= p0
    grid = 1.0 / (1.0 + np.exp(-np.linspace(-30.0, 30.0, 241)))  # eta from 1e-13 to 1 - 1e-13
    assert np.min(psi(grid, tau)) * tol >= p0


@SETTINGS
@given(tau=log_floats(1e-6, 1e-2), objective=objectives)
def test_small_tau_limit_is_the_inertia_match(tau: float, objective: str) -> None:
    """For moves short against the time constant the torque is constant and the optimum is ``eta = 1/2``.

    (Reflected motor inertia equals the load inertia, Newton & Rasche's classical result; the paper's ref. 3.)
    The approach is at least linear in tau_s.
    """
    e = float(optimum.optimal_eta(tau, objective))
    assert abs(e - 0.5) <= tau / 8.0


@settings(max_examples=60, deadline=None)
@given(t1=taus, t2=taus, objective=objectives)
def test_optimum_eta_decreases_with_tau(t1: float, t2: float, objective: str) -> None:
    """Longer moves (relative to T_m) favour a smaller reflected motor inertia: eta_op is non-increasing."""
    lo, hi = sorted((t1, t2))
    e_lo, e_hi = optimum.optimal_eta(np.array([lo, hi]), objective)
    assert e_hi <= e_lo * (1 + 8 * EPS)  # equal to a few ulp where eta_op is flat at 1/2


def test_optimum_monotonicity_on_a_dense_grid() -> None:
    """Fig. 3's shapes.  Rated and peak: every optimised power falls monotonically with tau_s (to Table 1).
    Average: psi_iav falls monotonically to 1/4; psi_io and psi_ir do not -- they have the broad minimum the
    Discussion mentions and rise again (checked in test_theory_claims.py)."""
    tau = np.logspace(-6, 6, 4001)
    for obj in ("rated", "peak"):
        r = optimum.optimum(tau, obj)
        for key in ("psi_io", "psi_ir", "psi_iav"):
            assert np.all(np.diff(getattr(r, key)) <= 0.0), (obj, key)
    r = optimum.optimum(tau, "average")
    assert np.all(np.diff(r.psi_iav) <= 0.0)
    assert np.all(r.psi_iav > 0.25)
    assert float(optimum.optimum(1e6, "average").psi_iav) == pytest.approx(0.25, abs=2e-3)
    for obj in optimum.OBJECTIVES:
        eta = optimum.optimal_eta(tau, obj)
        assert np.all(np.diff(eta) <= 8 * EPS * eta[1:]), obj


@SETTINGS
@given(tau=taus, rho1=rhos, rho2=rhos)
def test_series_resistance_never_raises_the_rated_power(tau: float, rho1: float, rho2: float) -> None:
    """Paper, "Series resistance": the motor's own rating ``psi_io*(tau_s*) / (4 (1 + rho))`` at the optimum for
    ``tau_s* = tau_s / (1 + rho)`` does not increase with rho (Table 2)."""
    p_l = 1.0

    def rating(rho: float) -> float:
        _tm, tau_star, _pm = theory.with_series_resistance(rho, 1.0, tau, 1.0)
        return float(theory.rated_power_with_series(optimum.optimum(tau_star, "rated").psi_io, p_l, rho))

    lo, hi = sorted((rho1, rho2))
    assert rating(hi) <= rating(lo) * (1 + 1e-13)


# ------------------------------------------------------------------------------------------------
# the move (Eqs. 12-21, 51, 52)
# ------------------------------------------------------------------------------------------------


@SETTINGS
@given(gam=gammas)
def test_profile_ends_at_one_at_rest_and_is_continuous_at_reversal(gam: float) -> None:
    """nu(1) = 1 and nu'(1) = 0 exactly (the move ends at the target, at rest); nu(0) = nu'(0) = 0; both are
    continuous at the reversal instant (Eqs. 13/18 and 15/20 join there)."""
    assert float(theory.position_profile(1.0, gam)) == 1.0
    assert float(theory.velocity_profile(1.0, gam)) == 0.0
    assert float(theory.position_profile(0.0, gam)) == 0.0
    assert float(theory.velocity_profile(0.0, gam)) == 0.0
    ar = float(theory.reversal_time(gam))
    assert 0.5 <= ar < 1.0
    h = 1e-12 / max(1.0, gam)  # the velocity's slope after reversal is ~4 Gamma: keep the jump test sharp
    before, after = ar - h, min(ar + h, 1.0)
    vb, va = theory.velocity_profile(np.array([before, after]), gam)
    pb, pa = theory.position_profile(np.array([before, after]), gam)
    vr = float(theory.reversal_velocity(gam))
    assert vb == pytest.approx(vr, rel=1e-9) and va == pytest.approx(vr, rel=1e-9)
    assert pb == pytest.approx(pa, rel=1e-11, abs=1e-11)


@SETTINGS
@given(gam=gammas)
def test_profile_shape(gam: float) -> None:
    """Velocity >= 0 with its peak nu_r' at reversal; position rises monotonically from 0 to 1; the area under
    the velocity is the distance, 1 (trapezoid rule on a fine grid)."""
    a = np.linspace(0.0, 1.0, 20001)
    v, p = theory.velocity_profile(a, gam), theory.position_profile(a, gam)
    vr = float(theory.reversal_velocity(gam))
    assert np.all(v >= 0.0) and np.max(v) <= vr * (1 + 1e-12)
    assert np.all(np.diff(p) >= -1e-15)
    if gam < 200:  # the velocity has a boundary layer of width 1/(2 Gamma) that the grid must resolve
        assert np.trapezoid(v, a) == pytest.approx(1.0, rel=1e-6)


@SETTINGS
@given(
    t_s=log_floats(1e-4, 1e3),
    eta=st.one_of(log_floats(1e-9, 0.5), log_floats(1e-3, 0.5).map(lambda o: 1.0 - o)),
    t_m=log_floats(1e-4, 1.0),
    nl=log_floats(1e-2, 1e4),
)
def test_eq51_and_eq52_are_inverses(t_s: float, eta: float, t_m: float, nl: float) -> None:
    d = theory.distance_in_time(t_s, eta, t_m, nl)
    assert np.isfinite(d) and d > 0.0
    assert float(theory.time_for_distance(d, eta, t_m, nl)) == pytest.approx(t_s, rel=1e-12)


# ------------------------------------------------------------------------------------------------
# shapes
# ------------------------------------------------------------------------------------------------


def test_scalar_in_zero_d_out() -> None:
    for f in (theory.psi_m, theory.psi_io, theory.psi_ir, theory.psi_iav, theory.delta):
        assert np.shape(f(0.3, 2.0)) == ()
    for f in (theory.reversal_time, theory.reversal_velocity, theory.delta_from_gamma, theory.reversal_speed_ratio):
        assert np.shape(f(1.5)) == ()
    for obj in optimum.OBJECTIVES:
        assert np.shape(optimum.optimal_eta(3.0, obj)) == ()
        assert np.shape(optimum.optimum(3.0, obj).psi_iav) == ()
    assert np.shape(theory.velocity_profile(0.3, 1.0)) == ()


@SETTINGS
@given(objective=objectives, shape=st.sampled_from([(0,), (1,), (7,), (2, 3), (2, 1, 4)]))
def test_broadcasting(objective: str, shape: tuple[int, ...]) -> None:
    rng = np.random.default_rng(0)
    tau = 10.0 ** rng.uniform(-6, 6, shape)
    assert optimum.optimal_eta(tau, objective).shape == shape
    res = optimum.optimum(tau, objective)
    assert res.eta.shape == res.psi_io.shape == res.psi_iav.shape == shape
    eta_col = np.linspace(0.05, 0.95, 5).reshape(5, *([1] * len(shape)))
    assert theory.psi_ir(eta_col, tau).shape == (5, *shape)
    # broadcasting gives the same numbers as element-wise evaluation (to the last Newton step, a few ulp)
    if tau.size:
        flat = tau.ravel()
        each = np.array([float(optimum.optimal_eta(t, objective)) for t in flat[:5]])
        np.testing.assert_allclose(optimum.optimal_eta(tau, objective).ravel()[:5], each, rtol=1e-14)
