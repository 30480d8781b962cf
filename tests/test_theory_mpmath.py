"""The closed forms of ``motorsel.core.theory`` and the optimum solver against mpmath at 40 digits.

References (``tests/reference/mp_theory.py``) are the paper's formulas as printed, evaluated in mpmath
with enough extra digits that nothing cancels; where the paper offers two routes, the reference takes
the other one (e.g. ``psi_m`` from Eq. 32 with ``Delta = Gamma / (2 alpha_r - 1)`` and ``alpha_r`` from
the first form of Eq. 21; ``psi_iav`` from Eq. 45).  The optimum ``eta`` is found by minimising
``ln psi`` itself in mpmath (root of mpmath's numerical derivative, bracketed by a scan), not from the
code's ``g``-function condition.

Targets (issue 2): psi relative error below 1e-12, optimum eta below 1e-9.  Achieved figures are in
``docs/validation.md``; ``python tests/test_theory_mpmath.py`` re-measures and prints them.
"""

from __future__ import annotations

import numpy as np
import pytest
from reference import mp_theory as ref

from motorsel.core import optimum, theory

PSI_TOL = 1e-12
ETA_TOL = 1e-9
PROFILE_TOL = 1e-12

TAUS = np.unique(np.concatenate([np.logspace(-6, 6, 97), [1e-6, 1e6, 8.0, 25.0, 30.0]]))
# inertia ratios: a dense logit grid plus the extremes named in the issue
ETAS = np.unique(np.concatenate([1.0 / (1.0 + np.exp(-np.linspace(-27.0, 27.0, 37))), [1e-12, 1e-6, 0.5, 1e-300]]))
OME_SMALL = [1e-12, 1e-9, 1e-300]  # 1 - eta given explicitly, with eta = 1 - that (rounded)
GAMMAS = np.unique(np.concatenate([np.logspace(-8, 5, 40), [0.05, 1.0, 50.0]]))
ALPHAS = np.array([0.0, 1e-9, 1e-6, 1e-3, 0.1, 0.3, 0.5, 0.5 + 1e-9, 0.6, 0.75, 0.9, 0.99, 0.999, 1 - 1e-9, 1.0])


def psi_errors(name: str) -> tuple[float, tuple[float, float]]:
    """Max relative error of ``theory.<name>`` on the (eta, tau_s) grid and at eta -> 1 with one_minus_eta."""
    e, t = np.meshgrid(ETAS, TAUS, indexing="ij")
    got = getattr(theory, name)(e, t)
    assert got.shape == e.shape
    assert np.all(np.isfinite(got)) and np.all(got > 0)
    worst, at = 0.0, (np.nan, np.nan)
    fn = getattr(ref, name)
    for idx in np.ndindex(e.shape):
        err = ref.rel(got[idx], fn(float(e[idx]), float(t[idx])))
        if err > worst:
            worst, at = err, (float(e[idx]), float(t[idx]))
    for ome in OME_SMALL:
        eta = 1.0 - ome
        got1 = getattr(theory, name)(eta, TAUS, ome)
        assert np.all(np.isfinite(got1))
        for tau, g in zip(TAUS, got1, strict=True):
            err = ref.rel(g, fn(eta, float(tau), ome))
            if err > worst:
                worst, at = err, (-ome, float(tau))  # negative eta in the report: "1 - eta = ome"
    return worst, at


@pytest.mark.parametrize("name", ["psi_m", "psi_io", "psi_ir", "psi_iav"])
def test_psi_matches_mpmath(name: str) -> None:
    worst, at = psi_errors(name)
    assert worst < PSI_TOL, f"{name}: max relative error {worst:.3g} at (eta, tau_s) = {at}"


def gamma_function_errors() -> dict[str, float]:
    g = GAMMAS
    out = {}
    pairs = {
        "reversal_time": (theory.reversal_time, ref.reversal_time),
        "reversal_velocity": (theory.reversal_velocity, ref.reversal_velocity),
        "delta_from_gamma": (theory.delta_from_gamma, ref.delta),
        "speed_ratio_ultimate_to_average": (theory.speed_ratio_ultimate_to_average, ref.delta_over_gamma),
    }
    for name, (code, want) in pairs.items():
        got = code(g)
        out[name] = max(ref.rel(v, want(float(x))) for x, v in zip(g, got, strict=True))
    # Eq. 41: the speed ratio at reversal, nu_r' / (Delta / Gamma), against tanh from the paper's Eq. 22 route
    got = theory.reversal_speed_ratio(g)
    out["reversal_speed_ratio"] = max(
        ref.rel(v, ref.reversal_velocity(float(x)) / ref.delta_over_gamma(float(x)))
        for x, v in zip(g, got, strict=True)
    )
    # Delta(eta, tau_s) of Eq. 35 on a few pairs
    out["delta"] = max(
        ref.rel(theory.delta(e, t), ref.delta(ref.mpf(e) * ref.mpf(t) / 2))
        for e in (1e-12, 0.3, 0.999)
        for t in (1e-6, 1.0, 1e6)
    )
    return out


def test_reversal_and_delta_match_mpmath() -> None:
    errs = gamma_function_errors()
    bad = {k: v for k, v in errs.items() if not v < PSI_TOL}
    assert not bad, f"relative errors above {PSI_TOL}: {bad}"


def profile_errors() -> dict[str, float]:
    """Max error of the velocity and position profiles; relative, or absolute where the value is ~0."""
    a, g = np.meshgrid(ALPHAS, GAMMAS, indexing="ij")
    v, p = theory.velocity_profile(a, g), theory.position_profile(a, g)
    assert v.shape == p.shape == a.shape
    worst = {"velocity": 0.0, "position": 0.0}
    for idx in np.ndindex(a.shape):
        for key, got, want in (
            ("velocity", v[idx], ref.velocity(float(a[idx]), float(g[idx]))),
            ("position", p[idx], ref.position(float(a[idx]), float(g[idx]))),
        ):
            # the velocity scale is Delta/Gamma >= 1 and the position scale 1: absolute below 1e-30
            err = abs(float(got) - float(want)) if abs(want) < 1e-30 else ref.rel(got, want)
            worst[key] = max(worst[key], err)
    return worst


def test_profiles_match_mpmath() -> None:
    errs = profile_errors()
    assert errs["velocity"] < PROFILE_TOL, errs
    assert errs["position"] < PROFILE_TOL, errs


def move_errors() -> dict[str, float]:
    """Eqs. 51 and 52 in SI (T_m = 0.02 s, N_l_inf = 300 rad/s) over Gamma from 1e-8 to 1e5."""
    tm, nl = 0.02, 300.0
    worst = {"distance_in_time": 0.0, "time_for_distance": 0.0}
    for eta in (1e-9, 1e-3, 0.25, 0.9):
        ts = 2.0 * tm / eta * GAMMAS  # Gamma = eta T_s / (2 T_m)
        d = theory.distance_in_time(ts, eta, tm, nl)
        for t, got in zip(ts, d, strict=True):
            worst["distance_in_time"] = max(
                worst["distance_in_time"], ref.rel(got, ref.distance_in_time(t, eta, tm, nl))
            )
        dist = np.array([float(ref.distance_in_time(t, eta, tm, nl)) for t in ts])
        t_back = theory.time_for_distance(dist, eta, tm, nl)
        for x, got in zip(dist, t_back, strict=True):
            worst["time_for_distance"] = max(
                worst["time_for_distance"], ref.rel(got, ref.time_for_distance(float(x), eta, tm, nl))
            )
    return worst


def test_moves_in_general_match_mpmath() -> None:
    errs = move_errors()
    assert errs["distance_in_time"] < PSI_TOL, errs
    assert errs["time_for_distance"] < PSI_TOL, errs


OPT_TAUS = np.unique(np.concatenate([np.logspace(-6, 6, 121), [8.0, 25.0, 30.0]]))


def optimum_errors(objective: str) -> tuple[float, float]:
    got = optimum.optimal_eta(OPT_TAUS, objective)
    errs = [ref.rel(g, ref.optimum_eta(float(t), objective)) for t, g in zip(OPT_TAUS, got, strict=True)]
    k = int(np.argmax(errs))
    return errs[k], float(OPT_TAUS[k])


@pytest.mark.parametrize("objective", ["rated", "peak", "average"])
def test_optimum_eta_matches_mpmath_minimisation(objective: str) -> None:
    worst, at = optimum_errors(objective)
    assert worst < ETA_TOL, f"{objective}: optimum eta relative error {worst:.3g} at tau_s = {at}"


@pytest.mark.parametrize("objective", ["rated", "peak", "average"])
def test_optimum_powers_match_mpmath(objective: str) -> None:
    """The psi values the ``optimum()`` result reports, against the mpmath psi at the mpmath optimum."""
    taus = OPT_TAUS[::4]
    res = optimum.optimum(taus, objective)
    for i, t in enumerate(taus):
        eta = ref.optimum_eta(float(t), objective)
        g = eta * ref.mpf(t) / 2
        pio = g**3 / (4 * (1 - eta) * ref.ln_cosh(g) ** 2)
        want = {
            "psi_io": pio,
            "psi_m": pio / 4,
            "psi_ir": pio * (1 + ref.mp.tanh(g)),
            "psi_iav": pio * ref.mp.tanh(g) / g,
        }
        for key, w in want.items():
            # at the minimum the objective is flat in eta: its error is second order; the others first order
            assert ref.rel(getattr(res, key)[i], w) < 1e-11, (objective, float(t), key)
        assert ref.rel(res.gamma[i], g) < ETA_TOL


def g_function_errors(objective: str) -> tuple[float, float]:
    gams = np.unique(np.concatenate([np.logspace(-6, 3, 60), [0.25, 1.0, 10.0, 15.0]]))
    got, dgot = optimum.g_function(objective, gams), optimum.g_derivative(objective, gams)
    worst = [0.0, 0.0]
    for x, g, dg in zip(gams, got, dgot, strict=True):
        want = ref.g_condition(objective, float(x))
        # g crosses 0 at the asymptotic optimum (rated, peak): measure its error against the scale 1 + |g|
        # (the solver uses g / (1 + g)), not relative to g itself
        worst[0] = max(worst[0], float(abs(ref.mpf(float(g)) - want) / (1 + abs(want))))
        dwant = ref.g_condition_derivative(objective, float(x))
        worst[1] = max(worst[1], ref.rel(dg, dwant))
    return worst[0], worst[1]


@pytest.mark.parametrize("objective", ["rated", "peak", "average"])
def test_g_function_matches_stationarity_condition(objective: str) -> None:
    """The solver's optimality function ``g`` against ``-Gamma (ln A)'`` by mpmath differentiation of psi.

    Tighter than the 1e-9 of the optimum: an accurate ``g`` gives an optimum accurate to a few ulp (before
    the fix of ``e = exp(-2 Gamma)`` in ``_g_and_derivative`` the average ``g`` was 1.2e-14 off at Gamma = 10).
    Its derivative only steers Newton's steps; 1e-9 is ample (before the fix of its small-Gamma series the
    average objective's ``dg/dGamma`` was 0.4 % off at Gamma = 0.04).
    """
    g_err, dg_err = g_function_errors(objective)
    assert g_err < 5e-15, f"{objective}: g relative error {g_err:.3g}"
    assert dg_err < 1e-9, f"{objective}: dg/dGamma relative error {dg_err:.3g}"


if __name__ == "__main__":
    for name in ("psi_m", "psi_io", "psi_ir", "psi_iav"):
        w, at = psi_errors(name)
        print(f"{name:8s} max rel err {w:.2e} at (eta, tau_s) = {at}  ({ETAS.size}x{TAUS.size} grid + eta->1)")
    for name, w in gamma_function_errors().items():
        print(f"{name:32s} max rel err {w:.2e}")
    for name, w in profile_errors().items():
        print(f"{name}_profile max err {w:.2e}")
    for name, w in move_errors().items():
        print(f"{name} max rel err {w:.2e}")
    for obj in ("rated", "peak", "average"):
        w, at = optimum_errors(obj)
        print(f"optimal_eta {obj:8s} max rel err {w:.2e} at tau_s = {at}  ({OPT_TAUS.size} tau_s values)")
    for obj in ("rated", "peak", "average"):
        g_err, dg_err = g_function_errors(obj)
        print(f"g_function {obj:8s} max rel err {g_err:.2e}; g_derivative {dg_err:.2e}")
