"""The time-optimal voltage-mode move with winding inductance (``motorsel.core.moves.inductive``).

Checked against things the solver does not share: the ODE integrated by ``solve_ivp``
(``tests/reference/inductive_ode.py``), a direct optimisation of the voltage over every piecewise-constant control
(``tests/reference/inductive_lp.py``) and the paper's closed form (``motorsel.core.theory``) as ``L -> 0``.

The random motors: ``R``, ``k`` and the motor's own ``tau_m = R J_m / k^2`` log-uniform over the seeded catalogue's
5-95 % ranges (``sqlite:////tmp/dev-default.sqlite``, the 1033 motors with ``R``, ``L``, ``k_t`` and ``J`` given:
``R`` 0.17-42 Ohm, ``k_t`` 2.4e-3-0.80 N m/A, ``tau_m`` 1.2-19 ms; their ``L / R`` is 11 us-2.1 ms and
``4 L/R > tau_m`` holds for 13 % of them alone), a load of 0.1-30 times the rotor inertia, ``Gamma = T / (2 tau_m)``
of the whole axis 0.05-10 and ``L / R`` 0.1 %-50 % of the move time: about a quarter of the draws are underdamped.
"""

from __future__ import annotations

import numpy as np
import pytest

from motorsel.core import theory
from motorsel.core.moves import inductive as ind
from tests.reference.inductive_lp import least_voltage
from tests.reference.inductive_ode import simulate

U_N = 24.0


def _draw(n: int, seed: int = 20240610) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)

    def lu(lo: float, hi: float) -> np.ndarray:
        return np.exp(rng.uniform(np.log(lo), np.log(hi), n))

    res, kt, tau_m0 = lu(0.17, 42.0), lu(2.4e-3, 0.80), lu(1.2e-3, 1.9e-2)
    ke = kt * rng.uniform(0.9, 1.1, n)  # the datasheet's k_e and k_t differ by a few per cent
    inertia = tau_m0 * ke * kt / res * (1.0 + lu(0.1, 30.0))
    t = 2.0 * lu(0.05, 10.0) * res * inertia / (ke * kt)
    return {"res": res, "ind": lu(1e-3, 0.5) * t * res, "kt": kt, "ke": ke, "inertia": inertia, "dist": lu(0.1, 100.0),
            "t": t}  # fmt: skip


def _solve(c: dict[str, np.ndarray], **kw) -> ind.InductiveResult:
    return ind.solve(c["res"], c["ind"], c["kt"], c["inertia"], c["dist"], c["t"], U_N, k_e=c["ke"], **kw)


def _paper_k(res, ke, kt, inertia, dist, t):
    """The paper's least voltage scale (Eq. 51 with the whole axis: ``eta = 1``, ``T_m = R J / (k_e k_t)``)."""
    per_volt = theory.distance_in_time(t, 1.0, res * inertia / (ke * kt), 1.0 / ke)
    return dist / (per_volt * U_N)


CASES = _draw(200)


def test_the_ode_lands_at_rest_at_the_distance_and_agrees_on_peaks_and_energies():
    r = _solve(CASES)
    assert np.all(r.reasons == 0), np.unique(r.reasons, return_counts=True)
    assert 20 <= np.count_nonzero(r.underdamped) <= 180  # both regimes are exercised
    for j in range(len(CASES["t"])):
        c = {key: float(v[j]) for key, v in CASES.items()}
        s = simulate(c["res"], c["ind"], c["kt"], c["ke"], c["inertia"], r.voltage[j], r.switch_time[j],
                     r.reverse_time[j], c["t"], c["dist"])  # fmt: skip
        msg = f"case {j}: {c}"
        assert s.distance == pytest.approx(c["dist"], rel=1e-8), msg
        assert abs(s.speed) <= 1e-8 * s.peak_speed, msg
        assert abs(s.current) <= 1e-8 * s.peak_current, msg
        assert r.peak_current[j] == pytest.approx(s.peak_current, rel=1e-8), msg
        assert r.peak_speed[j] == pytest.approx(s.peak_speed, rel=1e-8), msg
        assert r.energy_drawn[j] == pytest.approx(s.energy_drawn, rel=1e-8), msg
        assert abs(r.energy_returned[j] - s.energy_returned) <= 1e-8 * s.energy_drawn, msg
        assert r.copper_loss[j] == pytest.approx(s.copper_loss, rel=1e-8), msg
        assert r.energy_in[j] == pytest.approx(s.energy_drawn - s.energy_returned, rel=1e-8), msg


def test_no_lower_voltage_reaches_the_target_in_the_time():
    """Time-optimality: over every control piecewise constant on N intervals (no switch structure assumed) the least
    voltage is never below the solver's and tends to it from above (about second order in 1/N)."""
    picks = [int(j) for j in np.flatnonzero(_solve(CASES).underdamped)[:3]]
    picks += [int(j) for j in np.flatnonzero(~_solve(CASES).underdamped)[:3]]
    r = _solve(CASES)
    for j in picks:
        c = {key: float(v[j]) for key, v in CASES.items()}
        u = r.voltage[j]
        u1, _ = least_voltage(c["res"], c["ind"], c["kt"], c["ke"], c["inertia"], c["dist"], c["t"], 300)
        u2, ctrl = least_voltage(c["res"], c["ind"], c["kt"], c["ke"], c["inertia"], c["dist"], c["t"], 600)
        assert u1 >= u * (1.0 - 1e-9) and u2 >= u * (1.0 - 1e-9), j
        assert u2 - u <= 0.6 * (u1 - u) + 1e-9 * u, j  # converging to the solver's voltage
        assert u2 <= u * (1.0 + 1e-3), j
        # the optimal discretised control is the solver's +,-,+ (except on the intervals holding a switch)
        mid = (np.arange(600) + 0.5) * c["t"] / 600
        expect = np.where((mid > r.switch_time[j]) & (mid < r.reverse_time[j]), -u2, u2)
        away = (np.abs(mid - r.switch_time[j]) > c["t"] / 600) & (np.abs(mid - r.reverse_time[j]) > c["t"] / 600)
        assert np.allclose(ctrl[away], expect[away], rtol=1e-6, atol=1e-6 * u2), j


@pytest.mark.parametrize("share", [1e-14, 1e-13, 1e-12])
def test_reduces_to_the_paper_as_the_inductance_vanishes(share):
    c = dict(CASES)
    c["ind"] = share * c["t"] * c["res"]
    r = _solve(c)
    k0 = _paper_k(c["res"], c["ke"], c["kt"], c["inertia"], c["dist"], c["t"])
    assert np.all(r.reasons == 0)
    np.testing.assert_allclose(r.k, k0, rtol=1e-9)
    np.testing.assert_allclose(r.k_neglected, k0, rtol=1e-12)
    gamma = 0.5 * c["t"] * c["ke"] * c["kt"] / (c["res"] * c["inertia"])
    np.testing.assert_allclose(r.switch_time, theory.reversal_time(gamma) * c["t"], rtol=1e-9)  # Eq. 21
    np.testing.assert_allclose(r.reverse_time, c["t"], rtol=1e-9)


def test_zero_inductance_is_the_paper_move():
    c = dict(CASES)
    c["ind"] = np.zeros_like(c["t"])
    r = _solve(c)
    k0 = _paper_k(c["res"], c["ke"], c["kt"], c["inertia"], c["dist"], c["t"])
    np.testing.assert_allclose(r.k, k0, rtol=1e-12)
    gamma = 0.5 * c["t"] * c["ke"] * c["kt"] / (c["res"] * c["inertia"])
    w_r = r.voltage / c["ke"] * np.tanh(gamma)  # Eq. 41: the reversal speed
    np.testing.assert_allclose(r.peak_speed, w_r, rtol=1e-12)
    np.testing.assert_allclose(r.peak_current, (r.voltage + c["ke"] * w_r) / c["res"], rtol=1e-12)  # the plug
    assert np.all(r.energy_returned == 0.0)


def test_continuous_at_zero_inductance_and_the_last_segment_lasts_tau_e_ln2():
    c = {key: v[:50] for key, v in CASES.items()}
    k0 = _paper_k(c["res"], c["ke"], c["kt"], c["inertia"], c["dist"], c["t"])
    rise = []
    for share in (1e-6, 1e-5):
        c["ind"] = share * c["t"] * c["res"]
        r = _solve(c)
        rise.append(r.k / k0 - 1.0)
        tail = c["t"] - r.reverse_time
        np.testing.assert_allclose(tail / (share * c["t"] * np.log(2.0)), 1.0, rtol=1e-3)
    # k -> k_0 at least linearly in tau_e / T (quadratically for long moves: there the first-order effects of the
    # last segment, -2 tau_e ln 2 on the distance, and of the faster slow mode, +2 tau_e ln 2, cancel)
    assert np.all(rise[1] > 0.0) and np.all(rise[0] > 0.0)
    assert np.all(rise[0] <= 0.11 * rise[1])
    assert np.all(rise[1] <= 10.0 * 1e-5)


def test_the_voltage_grows_with_an_overdamped_inductance_and_always_exceeds_the_papers():
    c = {key: v[:20] for key, v in CASES.items()}
    shares = np.geomspace(1e-4, 2.0, 60)
    ks, under = [], []
    for share in shares:
        c["ind"] = share * c["t"] * c["res"]
        r = _solve(c)
        assert np.all(r.reasons == 0)
        assert np.all(r.k > r.k_neglected)
        ks.append(r.k)
        under.append(r.underdamped)
    ks, under = np.array(ks), np.array(under)
    over_pair = ~under[1:] & ~under[:-1]
    assert np.all(np.diff(ks, axis=0)[over_pair] > 0.0)
    assert np.any(under[0] != under[-1])  # the sweep crosses critical damping


def test_a_strongly_underdamped_winding_can_need_less_voltage_with_more_inductance():
    """Not monotone in general: case 4 (Gamma = 9.2, 4 tau_e / tau_m 20 -> 27) needs 3 % less voltage at the larger
    ``L``.  The direct optimisation says so too: the dip is the system's, not the solver's."""
    c = {key: v[4:5].copy() for key, v in CASES.items()}
    found, lp = [], []
    for share in (0.2668, 0.3733):
        c["ind"] = share * c["t"] * c["res"]
        r = _solve(c)
        assert r.underdamped[0] and r.reasons[0] == 0
        found.append(r.voltage[0])
        lp.append(
            least_voltage(*(float(c[key][0]) for key in ("res", "ind", "kt", "ke", "inertia", "dist", "t")), 400)[0]
        )
    assert found[1] < 0.98 * found[0]
    assert lp[1] < 0.98 * lp[0]
    np.testing.assert_allclose(found, lp, rtol=2e-5)


def test_the_shortest_move_at_a_voltage_is_the_inverse():
    c = {key: v[:60] for key, v in CASES.items()}
    r = _solve(c)
    k_max = r.k * np.exp(np.linspace(-1.0, 1.0, 60))
    t_min = ind.min_move_time(c["res"], c["ind"], c["kt"], c["inertia"], c["dist"], U_N, k_max, k_e=c["ke"])
    assert np.all(t_min > 0.0)
    back = ind.solve(c["res"], c["ind"], c["kt"], c["inertia"], c["dist"], t_min, U_N, k_e=c["ke"])
    np.testing.assert_allclose(back.k, k_max, rtol=1e-10)
    via = _solve(c, k_max=k_max)
    np.testing.assert_allclose(via.min_move_time, t_min, rtol=1e-14)
    # L = 0: the paper's Eq. 52
    t0 = ind.min_move_time(c["res"], 0.0, c["kt"], c["inertia"], c["dist"], U_N, k_max, k_e=c["ke"])
    tau_m = c["res"] * c["inertia"] / (c["ke"] * c["kt"])
    np.testing.assert_allclose(t0, theory.time_for_distance(c["dist"], 1.0, tau_m, k_max * U_N / c["ke"]), rtol=1e-9)
    assert np.all(t_min > t0)


def test_refused_and_extreme_inputs_give_finite_zeros_and_no_warning():
    n = 9
    ones = np.ones(n)
    res = np.array([1.0, -1.0, np.nan, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    ind_ = np.array([np.nan, 1e-3, 1e-3, -1e-3, 1e-3, 1e-3, 1e-3, 1e-20, 10.0])
    t = np.array([1e-2, 1e-2, 1e-2, 1e-2, 0.0, np.inf, 1e-2, 1e-2, 1e-5])
    r = ind.solve(res, ind_, 0.05 * ones, 1e-5 * ones, ones, t, U_N, k_max=ones)
    assert np.all(r.reasons[:6] == ind.BAD_INPUT)
    assert np.all(r.reasons[6:8] == 0)
    assert r.reasons[8] in (0, ind.NO_CONVERGENCE)  # L / R a thousand move times: ill-conditioned, refused or solved
    for name in ind.InductiveResult.__dataclass_fields__:
        val = getattr(r, name)
        assert np.all(np.isfinite(val)), name
        assert name == "reasons" or np.all(val[:6] == 0), name
    # corners: tau_e from 1e-15 to 1e3 move times, Gamma from 1e-6 to 1e3
    share, gam = np.meshgrid(np.geomspace(1e-15, 1e3, 19), np.geomspace(1e-6, 1e3, 10))
    tau_m = 1.0 * 1e-5 / 0.05**2
    t = 2.0 * gam.ravel() * tau_m
    r = ind.solve(1.0, share.ravel() * t, 0.05, 1e-5, 1.0, t, U_N, k_max=1.0)
    assert np.all(np.isin(r.reasons, (0, ind.NO_CONVERGENCE, ind.UNDERDAMPED)))
    # refused only beyond the catalogue: L / R above the move time, or a move of 2000 mechanical time constants
    ok = (share.ravel() <= 1.0) & (gam.ravel() <= 100.0)
    assert np.all(r.reasons[ok] == 0)
    for name in ind.InductiveResult.__dataclass_fields__:
        assert np.all(np.isfinite(getattr(r, name))), name


def test_a_candidate_does_not_depend_on_its_batch():
    """The continuation's step count follows the batch's worst case: the answers must not."""
    c = _draw(2000, seed=3)
    full = _solve(c, k_max=1.0)
    assert np.count_nonzero(full.min_move_time == 0.0) <= 2  # refused only far outside the catalogue
    for j in (69, 138, 224, 1800):
        one = _solve({key: v[j : j + 1] for key, v in c.items()}, k_max=1.0)
        assert one.k[0] == pytest.approx(full.k[j], rel=1e-12)
        assert one.min_move_time[0] == pytest.approx(full.min_move_time[j], rel=1e-11, abs=0.0)


def test_the_sampled_trajectory_follows_the_ode_between_the_switches():
    """``inductive.trajectory`` (explain's picture 1) against ``solve_ivp``'s dense output, segment by segment."""
    from scipy.integrate import solve_ivp

    cases = {key: v[:12] for key, v in CASES.items()}
    r = _solve(cases)
    for j in range(12):
        c = {key: float(v[j]) for key, v in cases.items()}
        t1, t2, t_end, volt = r.switch_time[j], r.reverse_time[j], c["t"], r.voltage[j]
        times = np.linspace(0.0, t_end, 57)
        tr = ind.trajectory(c["res"], c["ind"], c["kt"], c["inertia"], volt, t1, t2, times, k_e=c["ke"])
        y = np.zeros(3)
        for u, ta, tb in ((volt, 0.0, t1), (-volt, t1, t2), (volt, t2, t_end)):

            def rhs(_t, s, u=u, c=c):
                return [(u - c["res"] * s[0] - c["ke"] * s[1]) / c["ind"], c["kt"] * s[0] / c["inertia"], s[1]]

            scale_i, scale_w = r.peak_current[j], r.peak_speed[j]
            atol = 1e-15 * np.array([scale_i, scale_w, c["dist"]])
            sol = solve_ivp(rhs, (ta, tb), y, method="DOP853", rtol=1e-12, atol=atol, dense_output=True)
            inside = (times >= ta) & (times <= tb)
            ref = sol.sol(times[inside])
            assert np.max(np.abs(tr["current"][inside] - ref[0])) <= 1e-7 * scale_i
            assert np.max(np.abs(tr["speed"][inside] - ref[1])) <= 1e-7 * scale_w
            assert np.max(np.abs(tr["position"][inside] - ref[2])) <= 1e-7 * c["dist"]
            assert np.all(np.abs(tr["voltage"][inside & (times > ta) & (times < tb)]) == volt)
            y = sol.y[:, -1]


def test_the_coarse_continuation_finds_the_fine_ones_root_and_falls_back_where_it_fails(monkeypatch):
    """The underdamped switch times come from a continuation in ``L`` with steps of ``_FAST_STEPS`` (4x) first and
    of ``_STEPS`` (1.25x) for a candidate whose last Newton did not converge.  Both must land on the same root (the
    move is unique for these draws: the ODE test checks it), and the fallback must put its answers in place."""
    from motorsel.core.moves import _inductive_roots as ir

    c = _draw(2000, seed=5)
    under = np.flatnonzero(_solve(c).underdamped)
    assert under.size > 300 and np.max(c["ind"][under] / (c["res"][under] * c["t"][under])) > 0.3
    args = [c[k][under] for k in ("res", "ind", "ke", "kt", "inertia", "t")]
    b4, a4, ok4 = ir.underdamped(*args)
    fine = ir._continuation(*args, ir._STEPS)
    assert ir._FAST_STEPS == 4.0 and np.array_equal(ok4, fine[2]) and ok4.mean() > 0.99
    np.testing.assert_allclose(b4[ok4], fine[0][ok4], rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(a4[ok4], fine[1][ok4], rtol=1e-12, atol=0.0)

    real = ir._continuation
    calls = []

    def coarse_fails_on_every_third(*a):  # the coarse try "not converged" on every third candidate
        b, a_, ok = real(*a)
        calls.append((a[-1], ok.size))
        if a[-1] == ir._FAST_STEPS:
            ok = ok.copy()
            ok[::3] = False
            b, a_ = b.copy(), a_.copy()
            b[::3], a_[::3] = np.nan, np.nan
        return b, a_, ok

    monkeypatch.setattr(ir, "_continuation", coarse_fails_on_every_third)
    b, a, ok = ir.underdamped(*args)
    assert calls == [(4.0, under.size), (1.25, len(range(0, under.size, 3)))]
    np.testing.assert_array_equal(ok, ok4)
    np.testing.assert_allclose(b[ok], b4[ok], rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(a[ok], a4[ok], rtol=1e-12, atol=0.0)


def _draw_long(n: int, seed: int = 7) -> dict[str, np.ndarray]:
    """Long moves of underdamped windings, the bundled catalogue's other regime (``pick_and_place``'s engine solves
    such moves: ``4 tau_e / tau_m`` 1-39, ``T / tau_m`` 210-2.5e5, ``omega T`` 200-1.6e5): the switches sit within a
    few time constants of the end, the first segment holds hundreds of the current's oscillations."""
    rng = np.random.default_rng(seed)

    def lu(lo: float, hi: float) -> np.ndarray:
        return np.exp(rng.uniform(np.log(lo), np.log(hi), n))

    res, kt, tau_m = lu(0.17, 42.0), lu(2.4e-3, 0.80), lu(1.2e-3, 1.9e-2)
    inertia = tau_m * kt * kt / res
    return {"res": res, "ind": lu(0.26, 10.0) * tau_m * res, "kt": kt, "ke": kt, "inertia": inertia,
            "dist": lu(0.1, 100.0), "t": lu(200.0, 1e5) * tau_m}  # fmt: skip


def test_long_moves_of_an_underdamped_winding_are_solved_and_land_at_rest():
    """They were refused (``NO_CONVERGENCE``: the current's zeros were followed one by one, at most 64, so ``omega T``
    up to ~200) and the engine fell back to the paper's move, whose plug current ``~2 U / R`` is 1.4-3.2 times the
    real peak of these: a peak-current rejection where the motor makes the move.  Now solved for any ``omega T``;
    checked against the ODE (the sample below reaches ``omega T`` ~ 5,000; 20,000 was checked once, to 2e-12)."""
    c = _draw_long(400)
    r = _solve(c, k_max=np.full(400, 1.0))
    wt = np.sqrt(c["ke"] * c["kt"] / (c["ind"] * c["inertia"]) - (0.5 * c["res"] / c["ind"]) ** 2) * c["t"]
    assert np.all(r.underdamped) and np.min(wt) < 300.0 and np.max(wt) > 3e4, (np.min(wt), np.max(wt))
    assert np.all(r.reasons == 0), np.unique(r.reasons, return_counts=True)
    assert np.all(r.min_move_time > 0.0)
    plug = 2.0 * r.voltage / c["res"]  # the paper's peak (the plug at the reversal), what the engine used
    assert np.median(plug / r.peak_current) > 1.3
    picks = np.flatnonzero(wt < 6000.0)[:6]
    assert picks.size == 6
    for j in picks:
        cj = {key: float(v[j]) for key, v in c.items()}
        s = simulate(cj["res"], cj["ind"], cj["kt"], cj["ke"], cj["inertia"], r.voltage[j], r.switch_time[j],
                     r.reverse_time[j], cj["t"], cj["dist"])  # fmt: skip
        msg = f"case {j}: omega T {wt[j]:.0f}"
        assert s.distance == pytest.approx(cj["dist"], rel=1e-9), msg
        assert abs(s.speed) <= 1e-9 * s.peak_speed and abs(s.current) <= 1e-9 * s.peak_current, msg
        assert r.peak_current[j] == pytest.approx(s.peak_current, rel=1e-9), msg
        assert r.peak_speed[j] == pytest.approx(s.peak_speed, rel=1e-9), msg
        assert r.energy_drawn[j] == pytest.approx(s.energy_drawn, rel=1e-9), msg
        assert abs(r.energy_returned[j] - s.energy_returned) <= 1e-9 * s.energy_drawn, msg
        assert r.copper_loss[j] == pytest.approx(s.copper_loss, rel=1e-9), msg


def test_long_moves_of_an_underdamped_winding_need_no_less_voltage_on_a_fine_grid():
    """Time-optimality where the old sampled Pontryagin check could not see (512 samples over ``T``, the switching
    structure within the last ``T / 100``): the linear programme over piecewise-constant voltages on intervals fine
    near the end never goes below the solver's voltage and closes on it as the intervals halve."""
    c = _draw_long(400)
    r = _solve(c)
    wt = np.sqrt(c["ke"] * c["kt"] / (c["ind"] * c["inertia"]) - (0.5 * c["res"] / c["ind"]) ** 2) * c["t"]
    for j in (int(np.argmin(wt)), int(np.argsort(wt)[200]), int(np.argmax(wt))):
        cj = [float(c[key][j]) for key in ("res", "ind", "kt", "ke", "inertia", "dist", "t")]
        tail = 1.5 * (cj[-1] - r.switch_time[j])  # the last stretch, fine: both switches are in it
        u = []
        for fine in (150, 300):
            widths = np.concatenate([np.full(40, (cj[-1] - tail) / 40), np.full(fine, tail / fine)])
            u.append(least_voltage(*cj, widths=widths)[0])
        v = r.voltage[j]
        assert u[0] >= v * (1.0 - 1e-10) and u[1] >= v * (1.0 - 1e-10), j
        assert u[1] - v <= 0.6 * (u[0] - v) + 1e-10 * v, j
        assert u[1] <= v * (1.0 + 1e-6), j


def test_the_pontryagin_count_agrees_with_a_dense_sampling():
    """The closed-form count of the switching function's zeros (its extremes are a geometric sequence) against the
    sign changes of 40,000 samples over the move (the check this replaced, on a grid 80 times finer), on draws where
    the sampling resolves every half period, among them
    two-switch roots that are not optimal (some with the first segment vanishing, ``a -> T``)."""
    from motorsel.core.moves import _inductive_roots as rt
    from motorsel.core.moves import _inductive_segments as sg

    rng = np.random.default_rng(2)
    n = 3000

    def lu(lo: float, hi: float) -> np.ndarray:
        return np.exp(rng.uniform(np.log(lo), np.log(hi), n))

    res, kt, tau_m = lu(0.2, 40.0), lu(3e-3, 0.8), lu(1e-3, 2e-2)
    inertia = tau_m * kt * kt / res
    t = 2.0 * tau_m * lu(1e-2, 1e3)
    ind_ = t * lu(1e-3, 1e2) * res
    b, a, conv = rt.underdamped(res, ind_, kt, kt, inertia, t)
    r = sg.rates(res, ind_, kt, kt, inertia)
    keep = np.flatnonzero(conv & ~r.over & (r.root * t < 3000.0))
    rk, tk, bk, ak = r.take(keep), t[keep], b[keep], a[keep]
    found = rt.pontryagin_ok(rk, tk, bk, ak)
    e_t, s_t = sg.es(rk, tk)
    c1, c2 = -0.5 * s_t, -0.5 * (1.0 - e_t)
    e_b, s_b = sg.es(rk, bk)
    c0 = -(c1 * e_b + c2 * s_b)
    sampled = np.ones(keep.size, dtype=bool)
    for part in np.array_split(np.arange(keep.size), 20):
        tau = tk[part] * (np.arange(1, 40000) / 40000)[:, None]
        e, s = sg.es(rk.take(part), tau)
        sig = c0[part] + c1[part] * e + c2[part] * s
        e_m, s_m = sg.es(rk.take(part), 0.5 * (ak[part] + bk[part]))
        mid = np.sign(c0[part] + c1[part] * e_m + c2[part] * s_m)
        want = np.where((tau > bk[part]) & (tau < ak[part]), mid, -mid)
        near = (np.abs(tau - bk[part]) < 1e-6 * tk[part]) | (np.abs(tau - ak[part]) < 1e-6 * tk[part])
        scale = np.max(np.abs(sig), axis=0)
        sampled[part] = np.all(near | (sig * want > -1e-12 * scale), axis=0) & (mid != 0.0)
    assert keep.size > 1500 and 40 < np.count_nonzero(~sampled) < 500  # both answers are exercised
    np.testing.assert_array_equal(found, sampled)
