"""The data builders of :mod:`motorsel.paper` (Table 1, Figs. 1-3) against references they do not share.

References: mpmath (``tests/reference/mp_theory.py``, the paper's formulas at 40 digits), numerical
integration of the normalised equation of motion (scipy ``solve_ivp``), and the statements of the paper's
Discussion, which the computed Fig. 3 must bear out.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest
from reference import mp_theory as ref
from scipy.integrate import solve_ivp

from motorsel.errors import InputError
from motorsel.paper import (
    PRINTED_TABLE1,
    default_tau_s,
    fig1_data,
    fig2_data,
    fig3_data,
    parse_printed,
    table1_rows,
)

# --------------------------------------------------------------------------------------------------
# Table 1
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "value", "half"),
    [("1.813", 1.813, 0.0005), ("0.5935", 0.5935, 0.00005), ("0.25", 0.25, 0.005), ("∞", math.inf, 0.0)],
)
def test_parse_printed(text: str, value: float, half: float) -> None:
    v, h = parse_printed(text)
    assert v == value
    assert h == pytest.approx(half, rel=1e-12)


def test_parse_printed_blank() -> None:
    assert parse_printed("") == (None, 0.0)


def _mp_limit(obj: str) -> dict[str, mp.mpf]:
    key = {"rated": "psi_io", "peak": "psi_ir"}[obj]
    with mp.workdps(40):
        gam = ref.minimise_over_gamma(lambda g: mp.log(ref.asymptotic_psi(g)[key]), 1.0, 2.5)
        return {"gamma": gam, **ref.asymptotic_psi(gam)}


def test_table1_rows_computed_match_mpmath() -> None:
    want = {obj: _mp_limit(obj) for obj in ("rated", "peak")}
    rows = table1_rows()
    assert [(r.objective, r.quantity) for r in rows] == [
        (o, q) for o in ("rated", "peak", "average") for q in ("gamma", "psi_io", "psi_ir", "psi_iav")
    ]
    for r in rows:
        assert r.printed_text == PRINTED_TABLE1[r.objective][r.quantity]
        if r.objective == "average":
            if r.quantity == "psi_iav":
                assert r.computed == pytest.approx(0.25, abs=1e-15)
            else:
                assert math.isinf(r.computed)
            continue
        assert ref.rel(r.computed, want[r.objective][r.quantity]) < 1e-13, r


def test_table1_flags_exactly_the_three_misprints() -> None:
    """Which printed entries the 40-digit limits do not round to: decided here from mpmath alone."""
    want = {obj: _mp_limit(obj) for obj in ("rated", "peak")}
    bad_by_mpmath = set()
    for obj, vals in want.items():
        for qty, v in vals.items():
            text = PRINTED_TABLE1[obj][qty]
            decimals = len(text.split(".")[1])
            if abs(mp.mpf(text) - v) > mp.mpf(5) * mp.mpf(10) ** (-decimals - 1):
                bad_by_mpmath.add((obj, qty))
    assert bad_by_mpmath == {("rated", "gamma"), ("rated", "psi_iav"), ("peak", "gamma")}
    flagged = {(r.objective, r.quantity) for r in table1_rows() if r.agrees is False}
    assert flagged == bad_by_mpmath
    blank = [(r.objective, r.quantity) for r in table1_rows() if r.agrees is None]
    assert blank == [("average", "psi_ir")]


def test_peak_column_psi_values_belong_to_the_true_optimum_not_to_the_printed_gamma() -> None:
    """Erratum evidence: the printed psi's of the peak column are those of Gamma = 1.5753, not 1.756."""
    with mp.workdps(40):
        at_true = ref.asymptotic_psi(mp.mpf("1.5753"))
        at_printed = ref.asymptotic_psi(mp.mpf("1.756"))
    printed = {q: float(PRINTED_TABLE1["peak"][q]) for q in ("psi_io", "psi_ir", "psi_iav")}
    for q, p in printed.items():
        decimals = len(PRINTED_TABLE1["peak"][q].split(".")[1])
        assert abs(float(at_true[q]) - p) <= 0.5 * 10.0**-decimals, q
    # at the printed Gamma = 1.756, psi_iav would be 0.6087, not 0.6668
    assert abs(float(at_printed["psi_iav"]) - printed["psi_iav"]) > 0.04


# --------------------------------------------------------------------------------------------------
# Fig. 1
# --------------------------------------------------------------------------------------------------


def _integrate_move(gam: float, decel_sign: float = +1.0) -> tuple[np.ndarray, object]:
    """Integrate nu'' + 2 Gamma nu' = 2 Delta, then (after alpha_r) nu'' + s 2 Gamma nu' = -2 Delta.

    ``s = +1`` is the physics (counter-emf adds to the braking torque, Eq. 2); ``s = -1`` is Eq. 16 as printed.
    ``alpha_r`` and ``Delta`` come from mpmath (Eqs. 21, 26).
    """
    ar = float(ref.reversal_time(gam))
    d = float(ref.delta(gam))
    opts = {"rtol": 1e-11, "atol": 1e-13, "method": "DOP853", "dense_output": True}
    acc = solve_ivp(lambda a, y: [y[1], 2 * d - 2 * gam * y[1]], (0.0, ar), [0.0, 0.0], **opts)
    dec = solve_ivp(lambda a, y: [y[1], -2 * d - decel_sign * 2 * gam * y[1]], (ar, 1.0), acc.y[:, -1], **opts)
    return np.array([ar]), (acc, dec)


@pytest.mark.parametrize("gam", [0.05, 0.5, 2.0, 10.0])
def test_fig1_velocity_matches_the_integrated_equation_of_motion(gam: float) -> None:
    data = fig1_data([gam], n=101)
    (ar,), (acc, dec) = _integrate_move(gam)
    assert data.alpha_r[0] == pytest.approx(ar, rel=1e-14)
    # the move ends at rest exactly at the target
    assert dec.y[0, -1] == pytest.approx(1.0, abs=1e-9)
    assert dec.y[1, -1] == pytest.approx(0.0, abs=1e-8)
    a = data.alpha[0]
    v_ref = np.where(a <= ar, acc.sol(np.minimum(a, ar))[1], dec.sol(np.maximum(a, ar))[1])
    np.testing.assert_allclose(data.nu_prime[0], v_ref, rtol=0, atol=1e-8)


def test_printed_eq16_sign_does_not_stop_the_load_at_the_target() -> None:
    """Erratum evidence for Eq. (16): with ``nu'' - 2 Gamma nu' = -2 Delta`` the move does not end at rest at nu = 1."""
    _, (_, dec) = _integrate_move(2.0, decel_sign=-1.0)
    assert dec.y[1, -1] > 1.0 and dec.y[0, -1] > 1.1  # still moving fast, and past the target


def test_fig1_diagrams_cover_unit_distance_and_peak_at_reversal() -> None:
    data = fig1_data(n=20001)
    assert data.alpha.shape == (8, 20002) and data.nu_prime.shape == data.alpha.shape
    assert np.all(np.diff(data.alpha, axis=1) >= 0)
    assert np.all(data.nu_prime[:, 0] == 0.0)
    np.testing.assert_allclose(data.nu_prime[:, -1], 0.0, atol=1e-12)
    # area under the velocity diagram = normalised distance = 1 (trapezoid; Gamma = 50 has the steepest edges)
    area = np.trapezoid(data.nu_prime, data.alpha, axis=1)
    np.testing.assert_allclose(area, 1.0, rtol=0, atol=2e-5)
    for i, g in enumerate(data.gamma):
        j = int(np.flatnonzero(data.alpha[i] == data.alpha_r[i])[0])
        assert data.nu_prime[i, j] == pytest.approx(data.nu_prime_r[i], rel=1e-14)
        # the peak (for large Gamma the plateau equals it to rounding long before reversal)
        assert np.max(data.nu_prime[i]) <= data.nu_prime_r[i] * (1 + 4e-16)
        assert ref.rel(data.nu_prime_r[i], ref.reversal_velocity(float(g))) < 1e-13
        assert ref.rel(data.nu_prime_inf[i], ref.delta_over_gamma(float(g))) < 1e-13
    # Gamma small: the triangle of a constant-torque drive; Gamma large: nearly rectangular
    assert data.nu_prime_r[0] == pytest.approx(2.0, rel=1e-3)
    assert data.alpha_r[0] == pytest.approx(0.5, abs=0.02)
    assert data.nu_prime_r[-1] == pytest.approx(1.0, abs=0.02)
    assert data.alpha_r[-1] > 0.99


# --------------------------------------------------------------------------------------------------
# Fig. 2
# --------------------------------------------------------------------------------------------------


def test_fig2_curves_and_optimum_locus() -> None:
    data = fig2_data()
    assert data.tau_s[0] == pytest.approx(0.1) and data.tau_s[-1] == pytest.approx(1000.0)
    assert data.psi_io.shape == (len(data.eta), len(data.tau_s))
    np.testing.assert_allclose(data.psi_m, data.psi_io / 4, rtol=1e-15)
    # the locus is the lower envelope of every curve ...
    assert np.all(data.psi_io >= data.psi_io_op * (1 - 1e-13))
    # ... and each curve touches it where its eta is the optimum (eta = 0.01 .. 0.3 are optimal in range)
    for e, curve in zip(data.eta, data.psi_io, strict=True):
        if data.eta_op.min() < e < data.eta_op.max():
            k = int(np.argmin(np.abs(data.eta_op - e)))
            assert curve[k] / data.psi_io_op[k] - 1 < 1e-3
    for k in (0, 57, 123, 199):
        tau = float(data.tau_s[k])
        assert ref.rel(data.eta_op[k], ref.optimum_eta(tau, "rated")) < 1e-9
        for i in (0, 4):
            assert ref.rel(data.psi_io[i, k], ref.psi_io(float(data.eta[i]), tau)) < 1e-12


# --------------------------------------------------------------------------------------------------
# Fig. 3, and the paper's Discussion read off it
# --------------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def fig3():
    return fig3_data()


def test_fig3_default_range(fig3) -> None:
    t = fig3.tau_s
    assert len(t) == 200 and t[0] == pytest.approx(0.01) and t[-1] == pytest.approx(1e4)
    d = np.diff(np.log(t))
    np.testing.assert_allclose(d, d[0], rtol=1e-9)
    for c in fig3.curves.values():
        for arr in (c.eta, c.psi_io, c.psi_ir, c.psi_iav):
            assert arr.shape == t.shape and np.all(np.isfinite(arr))


def test_fig3_small_tau_is_the_inertia_match(fig3) -> None:
    for c in fig3.curves.values():
        assert abs(c.eta[0] - 0.5) < 1e-3
        assert np.all(c.eta <= 0.5 + 1e-12)


def test_fig3_each_optimum_minimises_its_own_power(fig3) -> None:
    own = {"rated": "psi_io", "peak": "psi_ir", "average": "psi_iav"}
    for obj, qty in own.items():
        mine = getattr(fig3.curves[obj], qty)
        for other in own:
            assert np.all(mine <= getattr(fig3.curves[other], qty) * (1 + 1e-12)), (obj, other)


def test_fig3_optimum_eta_matches_mpmath(fig3) -> None:
    for k in (0, 66, 133, 199):
        tau = float(fig3.tau_s[k])
        for obj, c in fig3.curves.items():
            assert ref.rel(c.eta[k], ref.optimum_eta(tau, obj)) < 1e-9, (obj, tau)


def _between(fig3, lo: float, hi: float) -> np.ndarray:
    return (fig3.tau_s >= lo) & (fig3.tau_s <= hi)


def test_discussion_average_optimisation_has_broad_minimum_of_stall_and_reversal_power(fig3) -> None:
    """ "... the normalized powers at stall and upon torque reversal have a broad minimum in the range of
    tau_s from 8 to 25, and then increase toward infinity" (optimisation for average power)."""
    c = fig3.curves["average"]
    for p in (c.psi_io, c.psi_ir):
        k = int(np.argmin(p))
        assert 8 <= fig3.tau_s[k] <= 25
        band = _between(fig3, 8, 25)
        assert np.max(p[band]) / p[k] < 1.05  # broad: within 5 % of the minimum over the whole band
        assert p[-1] > 10 * p[k]  # and then increase toward infinity
    # "only the normalized average power has a finite asymptotic value"
    assert c.psi_iav[-1] == pytest.approx(0.25, rel=0.05)


def test_discussion_reversal_power_approaches_twice_stall_power_above_tau_8(fig3) -> None:
    c = fig3.curves["average"]
    ratio = c.psi_ir / c.psi_io
    assert np.all(ratio[fig3.tau_s >= 8] > 1.94)
    assert np.all(np.diff(ratio) >= 0) and ratio[-1] == pytest.approx(2.0, abs=1e-9)


def test_discussion_rated_and_peak_optimisations_are_practically_identical(fig3) -> None:
    r, p = fig3.curves["rated"], fig3.curves["peak"]
    assert np.max(np.abs(p.psi_io / r.psi_io - 1)) < 0.035  # 3.1 % at most (near tau_s = 5)
    assert np.max(np.abs(p.psi_ir / r.psi_ir - 1)) < 0.03


def test_discussion_improvement_left_at_tau_30_is_below_20_percent_for_rated_and_peak() -> None:
    """ "with tau_s at 30, the theoretically possible improvement ... is below 20%" -- true for the stall power
    under optimisation 1 and the reversal power under 2; not for the average power under 3 (about 50 %)."""
    d = fig3_data([30.0])
    lim = {obj: _mp_limit(obj) for obj in ("rated", "peak")}
    assert 1 - float(lim["rated"]["psi_io"]) / d.curves["rated"].psi_io[0] < 0.20
    assert 1 - float(lim["peak"]["psi_ir"]) / d.curves["peak"].psi_ir[0] < 0.20
    assert 1 - 0.25 / d.curves["average"].psi_iav[0] > 0.45


# --------------------------------------------------------------------------------------------------
# bad input, purity, the plotting functions' own checks
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: fig1_data([0.0]), "gamma must be finite and > 0; got 0.0"),
        (lambda: fig1_data([float("nan")]), "gamma must be finite and > 0; got nan"),
        (lambda: fig1_data([]), "gamma: no values given"),
        (lambda: fig2_data([1.0]), "eta must be < 1; got 1.0"),
        (lambda: fig3_data([-1.0]), "tau_s must be finite and > 0; got -1.0"),
        (lambda: default_tau_s(1), "points must be >= 2"),
    ],
)
def test_bad_input_raises_value_error(call, message: str) -> None:
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        call()


def test_paper_module_is_pure() -> None:
    code = (
        "import sys, motorsel.paper; "
        "print(sorted(m for m in ('matplotlib', 'pandas', 'sqlalchemy', 'typer', 'rich', 'pint') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


@pytest.mark.parametrize("name", ["plot_fig1", "plot_fig2", "plot_fig3"])
def test_plot_functions_reject_bad_suffix_before_drawing(name: str, tmp_path: Path) -> None:
    from motorsel.plots import paper_figs

    with pytest.raises(InputError, match=r"unsupported file type '\.pdf'; use a file name ending in \.png or \.svg"):
        getattr(paper_figs, name)(None, tmp_path / "x.pdf")  # data is never looked at
    assert list(tmp_path.iterdir()) == []
