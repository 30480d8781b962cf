"""The free gear's search started from a nearby ratio (the warm winding's previous pass) finds the fresh search's
minimum (:func:`motorsel.core.axis_free.free_ratio` with ``start``).

The reference is the fresh search itself (scan, safeguarded parabolic steps, polish) at the same resistance, and
a dense scan of the objective written here: started from the fresh search's own answer moved by up to a few
hundredths in ``ln G``, the started search lands on the same minimum to 1e-8 in ``ln G`` (both are converged
to the rounding of the objective's slope, ~1e-10; the objective there agrees to 1e-13), never above the dense
scan's least value; a start too far away, or one the Newton steps cannot use, is searched afresh and gives the
fresh search's bits; a start at an end of the range stays there only where the objective still rises from it.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401

from motorsel import selection
from motorsel.core import axis_checks as ac
from motorsel.core import axis_free as af
from motorsel.core.candidates import GEAR, build

REPO = Path(__file__).resolve().parents[1]


def _setup(name: str, catalog, factor: float = 1.2):
    move = selection.evaluated_spec(selection.as_request(REPO / "data" / "examples" / f"{name}.toml"))
    n = len(build(move, catalog).params)
    built = build(move, catalog, np.full(n, factor))  # a warm winding, as in the warm passes
    s = ac.Setup(move, built)
    free = np.flatnonzero(built.valid & (built.coupling == GEAR))
    return move, s, free


@pytest.mark.parametrize("name", ["robot_arm", "vertical_lift"])
def test_started_search_finds_the_fresh_minimum(name: str, bundled_catalog) -> None:  # noqa: F811
    move, s, free = _setup(name, bundled_catalog)
    fresh = af.free_ratio(s, free, move.objective)
    a0, b0 = math.log(move.ratio_min), math.log(move.ratio_max)
    x = np.log(fresh)
    inside = np.flatnonzero((x > a0 + 0.05) & (x < b0 - 0.05))
    assert inside.size >= 20, "the example should have interior free-gear minima"
    rng = np.random.default_rng(3)
    shift = rng.uniform(-0.04, 0.04, inside.size)
    started = af.free_ratio(s, free[inside], move.objective, start=fresh[inside] * np.exp(shift))
    np.testing.assert_allclose(np.log(started), x[inside], rtol=0, atol=1e-8)
    f_fresh = af._objective(s.take(free[inside]), fresh[inside], af._obj_name(move.objective))
    f_start = af._objective(s.take(free[inside]), started, af._obj_name(move.objective))
    np.testing.assert_allclose(f_start, f_fresh, rtol=1e-13)
    # a dense scan around the minimum (written here): nothing below either answer
    grid = np.linspace(-0.02, 0.02, 81)
    for j in range(0, inside.size, max(1, inside.size // 5)):
        i = inside[j]
        g = np.exp(x[i] + grid)
        vals = af._objective(s.take(np.repeat(free[i : i + 1], g.size)), g, af._obj_name(move.objective))
        assert f_start[j] <= vals.min() * (1.0 + 1e-13)


def test_far_or_unusable_start_is_searched_afresh(bundled_catalog) -> None:  # noqa: F811
    move, s, free = _setup("robot_arm", bundled_catalog)
    fresh = af.free_ratio(s, free, move.objective)
    a0 = math.log(move.ratio_min)
    # half a decade away, not a number, and a start just inside an end (no room for the differences)
    far = fresh * np.where(np.log(fresh) > 1.0, 0.3, 3.0)
    odd = np.where(np.arange(free.size) % 3 == 0, np.nan, math.exp(a0 + 1e-5))
    odd = np.where(np.arange(free.size) % 3 == 1, 0.0, odd)  # (no ratio at all: no warning, searched afresh)
    for start in (far, odd):
        again = af.free_ratio(s, free, move.objective, start=start)
        with np.errstate(divide="ignore"):
            x0 = np.log(start)
        usable = np.isfinite(x0) & (x0 > a0 + 1e-3)
        # where the start was not usable the answer is the fresh search's, bit for bit
        assert np.array_equal(again[~usable], fresh[~usable])
        np.testing.assert_allclose(np.log(again), np.log(fresh), rtol=0, atol=1e-8)


def test_start_at_an_end_stays_only_where_the_objective_rises(bundled_catalog) -> None:  # noqa: F811
    move, s, free = _setup("vertical_lift", bundled_catalog)
    fresh = af.free_ratio(s, free, move.objective)
    at_end = np.isclose(fresh, move.ratio_min, rtol=0, atol=0)
    assert at_end.sum() >= 50 and (~at_end).sum() >= 3, "the example has minima at the end and inside"
    # every candidate started at the lower end: those whose minimum is the end stay, the others are searched
    started = af.free_ratio(s, free, move.objective, start=np.full(free.size, move.ratio_min))
    assert np.array_equal(started[at_end], fresh[at_end])
    np.testing.assert_allclose(np.log(started[~at_end]), np.log(fresh[~at_end]), rtol=0, atol=1e-8)
    h, obj, sub = af._POLISH_H, af._obj_name(move.objective), s.take(free[at_end])
    f0 = af._objective(sub, np.full(at_end.sum(), move.ratio_min), obj)
    f1 = af._objective(sub, np.full(at_end.sum(), move.ratio_min * math.exp(h)), obj)
    assert np.all(f1 > f0)


@pytest.mark.parametrize("name", ["robot_arm", "vertical_lift", "belt_axis"])
def test_newton_from_the_scan_finds_the_safeguarded_minimum(name: str, bundled_catalog, monkeypatch) -> None:  # noqa: F811
    """The fresh search's Newton from the scan's parabola against the safeguarded search alone (scan, Brent's
    parabolic and golden steps, polish): the same minimum to 1e-8 in ``ln G`` and the objective to 1e-13, for
    every free gear of the example (interior minima and minima at the end of the range)."""
    move, s, free = _setup(name, bundled_catalog)
    newton = af.free_ratio(s, free, move.objective)
    monkeypatch.setattr(af, "SCAN_NEWTON", False)
    brent = af.free_ratio(s, free, move.objective)
    np.testing.assert_allclose(np.log(newton), np.log(brent), rtol=0, atol=1e-8)
    obj = af._obj_name(move.objective)
    f_n, f_b = af._objective(s.take(free), newton, obj), af._objective(s.take(free), brent, obj)
    fin = np.isfinite(f_b)
    assert np.array_equal(fin, np.isfinite(f_n)) and fin.sum() >= 100
    np.testing.assert_allclose(f_n[fin], f_b[fin], rtol=1e-13)
