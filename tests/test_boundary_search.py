"""The boundary search of the real-axis engine (``axis_checks._boundary``, under ``min_move_time`` and the auto
series resistor): it returns a passing point within ``width`` of the boundary, and it gets there in few checks
where regula falsi is slow, on a convex headroom whose secants all land on the failing side.

Each case knows its boundary in closed form (a root of an exponential), so the expected value is not the
search's own; the number of checks is the search's cost (every check is a full solve of the candidates left)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motorsel.core.axis_checks import _boundary


def _search(f, lo: float, hi: float, width: float, n: int = 1) -> tuple[np.ndarray, list[int]]:
    calls: list[int] = []

    def check(at: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        calls.append(at.size)
        v = f(x)
        return v >= 0.0, v

    lo_a, hi_a = np.full(n, float(lo)), np.full(n, float(hi))
    return _boundary(check, lo_a, hi_a, f(lo_a), f(hi_a), width), calls


@pytest.mark.parametrize("slope", [0.3, 1.0, 2.0, 6.0])
def test_a_headroom_like_the_engines_in_few_checks(slope: float) -> None:
    """The engine's headroom is ``ln(limit / value)`` of a value that grows as a power of the move time (plus a
    load's share): nearly linear in ``ln T``.  Here ``slope (x - r) + 0.3 tanh(x - r)`` from a bracket 4.3 wide:
    the passing end within 1e-10 of ``r`` in at most 8 checks (bisection would take 36)."""
    root = 0.3

    def f(x):
        return slope * (x - root) + 0.3 * np.tanh(x - root)

    x, calls = _search(f, -3.0, 1.3, 1e-10)
    assert f(x)[0] >= 0.0
    assert 0.0 <= x[0] - root <= 1e-10
    assert len(calls) <= 8, calls


@pytest.mark.parametrize("curvature", [0.5, 3.0, 12.0, 40.0])
@pytest.mark.parametrize("side", ["convex", "concave"])
def test_any_headroom_within_the_width_and_bisections_steps(curvature: float, side: str) -> None:
    """``f = exp(c (x - r)) - 1`` (convex: every secant lands below the root, on the failing side, and the flat
    failing side gives the Anderson-Bjorck rule nothing to scale by) and its mirror ``1 - exp(-c (x - r))``,
    from a bracket 4 wide: the passing end within 1e-10 of ``r``, in no more checks than bisection's 36 plus the
    projection's slack of 8 and the step above a failing end at the boundary (the Illinois rule alone, before,
    ended its 60 steps 7.6e-4 from the root on the concave one at c = 12; the price of the bound: on the convex
    one at c = 3 the early one-sided steps spend the projection's slack and the rest is bisection, 45 checks
    where the Illinois rule took 15)."""
    root = 0.3
    if side == "convex":

        def f(x):
            return np.expm1(curvature * (x - root))
    else:

        def f(x):
            return -np.expm1(-curvature * (x - root))

    x, calls = _search(f, root - 3.0, root + 1.0, 1e-10)
    assert f(x)[0] >= 0.0  # the passing end
    assert 0.0 <= x[0] - root <= 1e-10
    assert len(calls) <= 36 + 8 + 1, calls


def test_candidates_leave_the_search_as_they_converge() -> None:
    """Many candidates at once, each its own root, slope and curvature of an engine-like headroom: each within the
    width, in at most 10 checks, and the checks run on fewer candidates as they converge (the work is where the
    search is not done)."""
    rng = np.random.default_rng(7)
    n = 200
    roots = rng.uniform(-1.0, 1.0, n)
    slope = rng.uniform(0.2, 8.0, n)
    bend = rng.uniform(-0.5, 0.5, n)
    state = {"at": np.arange(n)}

    def f_all(x: np.ndarray) -> np.ndarray:
        at = state["at"]
        return slope[at] * (x - roots[at]) + bend[at] * np.tanh(x - roots[at]) * slope[at]

    calls: list[int] = []

    def check(at: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        calls.append(at.size)
        state["at"] = at
        v = f_all(x)
        return v >= 0.0, v

    lo, hi = np.full(n, -3.0), np.full(n, 3.0)
    state["at"] = np.arange(n)
    x = _boundary(check, lo, hi, f_all(lo), f_all(hi), 1e-10)
    assert np.all((x - roots >= -1e-15) & (x - roots <= 1e-10))
    assert len(calls) <= 10, calls
    assert calls == sorted(calls, reverse=True) and calls[-1] < n


def test_a_boundary_where_the_headroom_jumps() -> None:
    """A boundary that the headroom does not see (it passes with a positive headroom on one side and fails with
    a positive one on the other: a limit that switches on): bisection to the width, the passing end kept."""
    edge = math.sqrt(2.0) - 1.0

    def check(at: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return x >= edge, np.full(x.shape, 0.5)

    x = _boundary(check, np.array([0.0]), np.array([1.0]), np.array([0.5]), np.array([0.5]), 1e-10)
    assert 0.0 <= x[0] - edge <= 1e-10


@pytest.mark.parametrize(("kink", "steep", "flat"), [(0.01, 3.0, 0.5), (0.01, 1.0, 0.1), (0.05, 8.0, 1.0)])
def test_a_kinked_headroom_in_few_checks(kink: float, steep: float, flat: float) -> None:
    """The tightest of two limits: ``min(steep (x - r), flat (x - r) + kink)``, the kink just above the boundary
    (another limit takes over there).  The secant converges on the failing side to the root's rounding while
    the passing end stays on the other branch; the next point is then just above the failing end, not the
    bisection of the whole bracket: within 1e-10 in at most 10 checks (the Illinois rule alone took 13 at the
    first case)."""
    root = 0.3

    def f(x):
        return np.minimum(steep * (x - root), flat * (x - root) + kink)

    x, calls = _search(f, root - 2.0, root + 1.5, 1e-10)
    assert f(x)[0] >= 0.0
    assert 0.0 <= x[0] - root <= 1e-10
    assert len(calls) <= 10, calls


@pytest.mark.parametrize("plateau", [0.005, 0.05])
def test_a_limit_that_does_not_move_with_the_time_is_not_searched_on(plateau: float) -> None:
    """Two limits, one per row: a headroom that does not change with the move time (a servo drive's gearhead
    peak torque is its current limit's) and a steep one that fails below the root.  The tightest at the passing
    end is the plateau; the search runs on each limit's own secant, the failing one's: within 1e-10 in at most
    10 checks (5 here).  Searched on the tightest headroom alone (one row, as before) the secant crawls from
    the passing end: 45 and 21 checks (the bundled ball-screw example with a servo drive took 45)."""
    root = -1.497

    def rows(x):
        return np.stack([np.full(np.shape(x), plateau), 8.0 * (x - root) + 0.05 * np.sin(3.0 * x)])

    def f(x):
        return rows(x).min(axis=0)

    calls: list[int] = []

    def check(at: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        calls.append(at.size)
        v = rows(x)
        return v.min(axis=0) >= 0.0, v

    r_true = root  # the steep row's root, by its fixed point (a contraction: 0.05 * 3 / 8 < 1)
    for _ in range(80):
        r_true = root - 0.05 * math.sin(3.0 * r_true) / 8.0
    lo, hi = np.array([-4.93]), np.array([-1.016])
    x = _boundary(check, lo, hi, rows(lo), rows(hi), 1e-10)
    assert f(x)[0] >= 0.0
    assert 0.0 <= x[0] - r_true <= 1e-10
    assert len(calls) <= 10, calls
    _, tightest = _search(f, -4.93, -1.016, 1e-10)
    assert len(tightest) >= 20, tightest


def test_a_floor_the_solver_cannot_resolve_is_answered_within_its_tolerance() -> None:
    """A servo drive's floor (its move at the current limit throughout, ``ln T_f``): below it the limit's own
    headroom ``1 - T_f / T`` is the only value; within ~3e-9 above it the servo solver may fail to converge
    (a failure without a headroom).  Given the floor, the search does not try points within ``_FLOOR_TOL / 2``
    of it and takes a passing end within ``_FLOOR_TOL`` of it: within 1e-8 of the floor in at most 4 checks (3
    here; without the floor 12, bisecting down to the spurious failures' edge; on robot_arm with a servo drive the
    engine's shortest move took 37 rounds of checks before, 18 now)."""
    from motorsel.core.axis_checks import _FLOOR_TOL

    ln_f = -1.6

    def check(at: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        calls.append(at.size)
        head = -np.expm1(ln_f - x)  # 1 - T_f / T: < 0 below the floor
        spurious = (x > ln_f) & (x - ln_f < 3e-9)
        return (head >= 0.0) & ~spurious, np.where(spurious, 0.5, head)

    for floor, most in ((np.array([ln_f]), 4), (None, 60)):
        calls: list[int] = []
        lo, hi = np.array([ln_f - 0.3]), np.array([ln_f + 1e-6])
        x = _boundary(check, lo, hi, check(np.arange(1), lo)[1], check(np.arange(1), hi)[1], 1e-10, floor)
        assert 0.0 < x[0] - ln_f <= (_FLOOR_TOL if floor is not None else 1e-8)
        assert len(calls) - 2 <= most, calls
        if floor is None:
            assert len(calls) - 2 >= 10, calls
