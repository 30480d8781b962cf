"""The paper's printed numbers and Discussion statements, checked against computation (mpmath the judge).

Table 1 ("Asymptotic values as tau_s -> infinity") is recomputed in mpmath at 40 digits by minimising the
``eta -> 0`` limits of Eqs. 39, 42 and 46 over Gamma (root of mpmath's numerical derivative), independently
of the code's solver, and the code's ``table1()`` is compared with that.  Printed values are then checked
digit by digit: where a printed value agrees with the computation to its printed digits the test asserts
agreement; where it does not, the test asserts the specific disagreement (the erratum), so a reader of
``docs/validation.md`` can see the evidence in executable form.  (The erratum in Eq. 3, the missing gear
factor on the torque, is established by simulation in ``test_theory_ode.py``.)
"""

from __future__ import annotations

import itertools
import math

import mpmath as mp
import numpy as np
import pytest
from reference import mp_theory as ref

from motorsel.core import optimum

# Table 1 as printed (OCR'd text, checked against the page layout: rows eta tau_s / 2, psi_io, psi_ir,
# psi_iav; columns optimisation for psi_io, psi_ir, psi_iav; "-" = blank cell)
PRINTED = {
    "rated": {"gamma": "1.813", "psi_io": "1.134", "psi_ir": "2.209", "psi_iav": "0.5935"},
    "peak": {"gamma": "1.756", "psi_io": "1.144", "psi_ir": "2.195", "psi_iav": "0.6668"},
    "average": {"gamma": "inf", "psi_io": "inf", "psi_ir": "-", "psi_iav": "0.25"},
}


def agrees_to_printed_digits(printed: str, value: float | mp.mpf) -> bool:
    """True when ``value`` rounds to ``printed`` (half a unit of the last printed digit, plus float slack)."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return abs(mp.mpf(value) - mp.mpf(printed)) <= 0.5 * mp.mpf(10) ** (-decimals) * (1 + 1e-12)


@pytest.fixture(scope="module")
def mp_table1() -> dict[str, dict[str, mp.mpf]]:
    """Table 1 in mpmath: Gamma minimising each asymptotic power, and the three powers there."""
    with mp.workdps(40):
        out = {}
        for obj, key, lo, hi in (("rated", "psi_io", 1.6, 2.0), ("peak", "psi_ir", 1.4, 1.8)):
            g = ref.minimise_over_gamma(lambda x, k=key: mp.log(ref.asymptotic_psi(x)[k]), lo, hi)
            out[obj] = {"gamma": g, **ref.asymptotic_psi(g)}
        # average: psi_iav(Gamma) = Gamma^2 tanh / (4 ln^2 cosh) decreases for ever; limit 1/4 (ln cosh ~ Gamma)
        big = mp.mpf(10) ** 30
        out["average"] = {
            "gamma": mp.inf,
            "psi_io": mp.inf,
            "psi_ir": mp.inf,
            "psi_iav": ref.asymptotic_psi(big)["psi_iav"],
        }
        return out


def test_mp_table1_is_a_minimum(mp_table1: dict) -> None:
    """Sanity of the judge: the mpmath optimum Gamma beats its neighbours and the average limit is 1/4."""
    for obj, key in (("rated", "psi_io"), ("peak", "psi_ir")):
        g = mp_table1[obj]["gamma"]
        for h in (mp.mpf("1e-6"), mp.mpf("-1e-6")):
            assert ref.asymptotic_psi(g + h)[key] > mp_table1[obj][key]
    assert abs(mp_table1["average"]["psi_iav"] - mp.mpf(1) / 4) < mp.mpf(10) ** -25
    # psi_iav really keeps decreasing in Gamma: no finite optimum for the average column
    vals = [ref.asymptotic_psi(mp.mpf(x))["psi_iav"] for x in (1, 3, 10, 100, 1000)]
    assert all(a > b for a, b in itertools.pairwise(vals))


def test_code_table1_matches_mpmath(mp_table1: dict) -> None:
    code = optimum.table1()
    for obj in ("rated", "peak"):
        for key in ("gamma", "psi_io", "psi_ir", "psi_iav"):
            assert ref.rel(code[obj][key], mp_table1[obj][key]) < 1e-13, (obj, key)
    assert code["average"]["gamma"] == math.inf
    assert code["average"]["psi_io"] == math.inf and code["average"]["psi_ir"] == math.inf
    assert code["average"]["psi_iav"] == pytest.approx(0.25, rel=1e-15)


AGREEING = [
    ("rated", "psi_io"),
    ("rated", "psi_ir"),
    ("peak", "psi_io"),
    ("peak", "psi_ir"),
    ("peak", "psi_iav"),
    ("average", "psi_iav"),
]


@pytest.mark.parametrize(("obj", "key"), AGREEING)
def test_printed_table1_values_that_agree(mp_table1: dict, obj: str, key: str) -> None:
    assert agrees_to_printed_digits(PRINTED[obj][key], mp_table1[obj][key])


def test_printed_average_column_is_unbounded(mp_table1: dict) -> None:
    """Printed inf, inf, (blank), 0.25: psi_io and psi_ir grow without bound (the blank cell is inf too)."""
    assert mp_table1["average"]["psi_io"] == mp.inf and mp_table1["average"]["psi_ir"] == mp.inf
    r = optimum.optimum(np.array([1e3, 1e4, 1e5, 1e6]), "average")
    assert (
        np.all(np.diff(r.psi_io) > 0) and np.all(np.diff(r.psi_ir) > 0) and r.psi_ir[-1] > 400.0
    )  # grows ~ sqrt(tau_s)
    assert np.all(np.diff(r.gamma) > 0) and r.gamma[-1] > 1e2


def test_erratum_rated_gamma(mp_table1: dict) -> None:
    """Printed 1.813; computed 1.812242 (rounds to 1.812): one unit off in the last digit."""
    g = mp_table1["rated"]["gamma"]
    assert mp.nstr(g, 7) == "1.812242"
    assert not agrees_to_printed_digits("1.813", g)
    assert agrees_to_printed_digits("1.812", g)
    # the printed psi_io and psi_ir of the column cannot tell 1.812 from 1.813 (psi is flat at its minimum)
    for x in ("1.812", "1.813"):
        p = ref.asymptotic_psi(mp.mpf(x))
        assert agrees_to_printed_digits("1.134", p["psi_io"]) and agrees_to_printed_digits("2.209", p["psi_ir"])


def test_erratum_rated_psi_iav(mp_table1: dict) -> None:
    """Printed 0.5935; computed 0.593317 -> 0.5933.  Not explained by the printed Gamma either (0.5931 there)."""
    v = mp_table1["rated"]["psi_iav"]
    assert mp.nstr(v, 6) == "0.593317"
    assert not agrees_to_printed_digits("0.5935", v)
    assert agrees_to_printed_digits("0.5933", v)
    assert agrees_to_printed_digits("0.5931", ref.asymptotic_psi(mp.mpf("1.813"))["psi_iav"])


def test_erratum_peak_gamma(mp_table1: dict) -> None:
    """Printed 1.756; computed 1.575290.  The column's printed psi values (1.144, 2.195, 0.6668) are those at
    Gamma = 1.5753, not at 1.756 (which gives 1.135, 2.204, 0.6087): the 1.756 is a misprint, not a
    different optimum."""
    g = mp_table1["peak"]["gamma"]
    assert mp.nstr(g, 7) == "1.57529"
    assert not agrees_to_printed_digits("1.756", g)
    at_printed = ref.asymptotic_psi(mp.mpf("1.756"))
    at_computed = ref.asymptotic_psi(g)
    printed = PRINTED["peak"]
    for key in ("psi_io", "psi_ir", "psi_iav"):
        assert agrees_to_printed_digits(printed[key], at_computed[key]), key
        assert not agrees_to_printed_digits(printed[key], at_printed[key]), key


# ------------------------------------------------------------------------------------------------
# Discussion statements
# ------------------------------------------------------------------------------------------------


def test_average_optimisation_broad_minimum_of_stall_and_reversal_power_8_to_25() -> None:
    """'... the normalized powers at stall and upon torque reversal have a broad minimum in the range of
    tau_s from 8 to 25, and then increase toward infinity.'  Computed: minima at tau_s = 13.9 (psi_io = 1.960)
    and 12.9 (psi_ir = 3.899); over 8 ... 25 both stay within 5 % of their minimum; they rise beyond."""
    tau = np.logspace(0, 3, 3001)
    r = optimum.optimum(tau, "average")
    for key, where in (("psi_io", 13.93), ("psi_ir", 12.88)):
        v = getattr(r, key)
        i = int(np.argmin(v))
        assert tau[i] == pytest.approx(where, rel=0.01), key
        band = (tau >= 8.0) & (tau <= 25.0)
        assert np.max(v[band]) / v[i] < 1.05, key
        assert np.all(np.diff(v[tau > 30.0]) > 0), key  # "and then increase toward infinity"
        assert v[-1] > 2 * v[i]


def test_average_optimisation_reversal_power_approaches_twice_stall_above_8() -> None:
    """'The power drain upon torque reversal ... approaches twice the stall power for values of tau_s above 8.'
    psi_ir / psi_io = 1 + tanh Gamma_op: 1.946 at tau_s = 8, 1.997 at 20, -> 2."""
    tau = np.logspace(np.log10(8.0), 6, 400)
    r = optimum.optimum(tau, "average")
    ratio = r.psi_ir / r.psi_io
    assert np.all(ratio > 1.94) and np.all(ratio <= 2.0)
    assert np.all(np.diff(ratio) >= 0)
    assert ratio[-1] == pytest.approx(2.0, abs=1e-12)
    # and below 8 it is clearly less than twice (the statement's threshold is meaningful)
    assert float(optimum.optimum(3.0, "average").psi_ir / optimum.optimum(3.0, "average").psi_io) < 1.7


def _improvement_at_30(obj: str, key: str) -> float:
    """Fraction by which psi at tau_s = 30 could still fall if tau_s -> inf (factor of merit -> inf)."""
    at30 = float(getattr(optimum.optimum(30.0, obj), key))
    return 1.0 - optimum.asymptotes(obj)[key] / at30


def test_below_20_percent_improvement_left_at_tau_30() -> None:
    """'... with tau_s at 30, the theoretically possible improvement with the factor of merit becoming very
    large is below 20%.'  Read as: the optimised power at tau_s = 30 against its tau_s -> inf limit.

    Holds for the rated and the peak optimisation: the rated power psi_io (hence the motor size) can fall by
    11.3 % (rated) / 11.8 % (peak), the peak input psi_ir by 10.0 % / 9.7 %.  It does NOT hold for the average
    input power: psi_iav could still fall by 19.7 % under rated optimisation (just under 20 %), 20.6 % under
    peak optimisation and 49.8 % under average optimisation (0.498 at tau_s = 30 against the limit 1/4).
    """
    for obj in ("rated", "peak"):
        for key in ("psi_io", "psi_ir"):
            assert 0.09 < _improvement_at_30(obj, key) < 0.12, (obj, key)
    assert _improvement_at_30("rated", "psi_iav") == pytest.approx(0.197, abs=0.001)
    assert _improvement_at_30("peak", "psi_iav") > 0.20
    assert _improvement_at_30("average", "psi_iav") == pytest.approx(0.498, abs=0.001)


def test_little_difference_between_stall_and_reversal_optimisation() -> None:
    """'... relatively little difference between optimization for input power at stall and ... upon torque
    reversal.  Their eta curves and their normalized average power curves are very similar; their normalized
    stall power curves and their curves of normalized power upon torque reversal are practically identical.'

    Over tau_s = 0.1 ... 1000: psi_io and psi_ir differ by at most 3.1 % and 2.6 %; eta by at most 19 % and
    psi_iav by at most 14 %.  Average optimisation differs by factors (eta up to 14x, psi_io up to 6x).
    """
    tau = np.logspace(-1, 3, 401)
    a, b, c = (optimum.optimum(tau, obj) for obj in ("rated", "peak", "average"))

    def dev(x: optimum.Optimum, key: str) -> float:
        return float(np.max(np.abs(getattr(x, key) / getattr(a, key) - 1.0)))

    assert dev(b, "psi_io") < 0.035 and dev(b, "psi_ir") < 0.03
    assert dev(b, "eta") < 0.2 and dev(b, "psi_iav") < 0.15
    assert dev(c, "eta") > 5.0 and dev(c, "psi_io") > 3.0


def test_series_resistance_statements() -> None:
    """'A series resistance may be used to boost motor power output at the expense of increased total power
    consumption ... a series resistance reduces the required power rating ... The reduction is greater for
    large values of tau_s ... The power dissipated within the motor actually decreases.'  Checked at the
    rated optimum for tau_s* = tau_s / (1 + rho) (Table 2), rho from 0 to 20."""
    rho = np.linspace(0.0, 20.0, 201)
    reductions = []
    for tau in (3.0, 10.0, 30.0, 100.0, 1000.0):
        r = optimum.optimum(tau / (1.0 + rho), "rated")
        rating = r.psi_io / (4.0 * (1.0 + rho))
        dissipated = r.psi_iav / (1.0 + rho)
        total = r.psi_iav
        assert np.all(np.diff(rating) < 0) and np.all(np.diff(dissipated) < 0) and np.all(np.diff(total) > 0)
        reductions.append(rating[-1] / rating[0])
    assert all(x > y for x, y in itertools.pairwise(reductions))  # greater for large tau_s
