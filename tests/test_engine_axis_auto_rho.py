"""``series_resistance = "auto"`` on a real axis: the smallest series resistance that makes a candidate feasible.

Catalogue gearheads and direct drives (fixed ratios): checked against a brute-force scan, each sampled
candidate evaluated at fixed ``rho`` on a log grid (as ``tests/test_engine_auto_rho.py`` does for the paper's
engine): the smallest feasible grid value is never below the "auto" rho (which must itself be feasible) and
within one grid step of it, and a candidate for which "auto" finds none has no feasible grid point.  The free
gear keeps the ratio chosen without resistance ("auto" is the smallest rho at that ratio): there, "auto" is
feasible and a slightly smaller rho is not, at the same ratio.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401

from motorsel.core.axis_checks import Setup, checks
from motorsel.core.candidates import GEAR, build
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.engine import BAD_DATA, FLAGGED, NO_SERIES_RESISTANCE, MoveSpec, evaluate
from motorsel.core.load import coulomb_friction, gravity_force
from motorsel.core.spec import AxisSpec
from motorsel.selection import _subset

LEAD = 0.005 / (2.0 * math.pi)
# a vertical ball-screw lift, both ways, on a 48 V / 4 A drive: fast enough that many candidates draw too much
# current or run too hot without a resistor
AXIS = AxisSpec(mechanism="ball_screw", r_eff=LEAD, mass=3.0, mechanism_inertia=2e-6, mechanism_efficiency=0.9,
                mechanism_back_efficiency=0.85, gravity=float(gravity_force(3.0, math.pi / 2)),
                friction=float(coulomb_friction(0.02, 3.0, math.pi / 2)), direction="both")  # fmt: skip
MOVE = MoveSpec(load_inertia=0.0, distance=0.1, move_time=0.25, voltage_max=48.0, current_max=4.0, dwell=0.25,
                ambient=313.15, axis=AXIS, series_resistance="auto", kinds=("gearhead", "direct"))  # fmt: skip
GRID = np.concatenate([[0.0], np.geomspace(1e-3, 1e2, 201)])  # 40 points a decade: step 5.9 %


def _sample(catalog: CatalogArrays, n_pairs: int, seed: int) -> CatalogArrays:
    rng = np.random.default_rng(seed)
    keep = np.zeros(len(catalog.pairs), dtype=bool)
    keep[rng.choice(len(catalog.pairs), n_pairs, replace=False)] = True
    return CatalogArrays(catalog.motors, _subset(catalog.pairs, keep))


@pytest.fixture(scope="module")
def sample(bundled_catalog: CatalogArrays) -> CatalogArrays:  # noqa: F811
    return _sample(bundled_catalog, 250, seed=11)


def test_auto_rho_is_the_smallest_feasible_rho_on_a_grid(sample: CatalogArrays) -> None:
    auto = evaluate(MOVE, sample)
    real = (auto.reasons & (BAD_DATA | FLAGGED)) == 0
    feasible_grid = np.zeros((GRID.size, len(auto)), dtype=bool)
    for i, rho in enumerate(GRID):
        r = evaluate(dataclasses.replace(MOVE, series_resistance="rho", series_value=float(rho)), sample)
        feasible_grid[i] = r.feasible
    any_grid = feasible_grid.any(axis=0)
    first = np.where(any_grid, GRID[np.argmax(feasible_grid, axis=0)], np.inf)
    needs = real & (auto.rho > 0)
    assert needs.sum() >= 10, "the sample should contain candidates that need series resistance"
    assert (real & ~feasible_grid[0] & any_grid).sum() >= 10
    # feasible with "auto" wherever some grid rho is feasible
    assert np.all(auto.feasible[real & any_grid])
    # never more resistance than the smallest feasible grid point, and within one step of it
    assert np.all(auto.rho[real & any_grid] <= first[real & any_grid] * (1.0 + 1e-9))
    step = GRID[2] / GRID[1]
    inside = real & any_grid & (first > GRID[1])
    assert np.all(auto.rho[inside] * step >= first[inside] * (1.0 - 1e-9))
    # "auto" reports no resistor: no grid point works either (and the reason is named)
    none = real & ((auto.reasons & NO_SERIES_RESISTANCE) != 0)
    assert not np.any(any_grid[none])
    assert np.all(auto.rho[real & feasible_grid[0]] == 0.0)
    # the resistor in ohms is rho times the winding's resistance (the warm one the move is solved at)
    r_m = auto.ratings.winding_resistance
    assert np.all(r_m[real] >= build(MOVE, sample).params.resistance[real])
    assert np.allclose(auto.series_resistance[real], auto.rho[real] * r_m[real], rtol=1e-15, atol=0.0)


def test_free_gear_auto_rho_is_the_boundary_at_its_ratio(sample: CatalogArrays) -> None:
    move = dataclasses.replace(MOVE, kinds=("gear",), ratio_min=1.0, ratio_max=20.0)
    auto = evaluate(move, sample)
    need = np.flatnonzero(auto.feasible & (auto.rho > 0) & (auto.coupling == GEAR))
    assert need.size >= 3
    # at the warm winding the engine solved each move at
    r25 = sample.motors.terminal_resistance[auto.motor_index]
    r_w = auto.ratings.winding_resistance
    built = build(move, sample, np.where(r_w > 0, r_w / r25, 1.0))
    for scale, expect in ((1.0, True), (1.0 - 1e-6, False)):
        rho = np.zeros(len(auto))
        rho[need] = auto.rho[need] * scale
        s = Setup(move, built, rho)
        c = checks(s, s.take(need), auto.gear_ratio[need], move.move_time)
        assert np.all((c["reasons"] == 0) == expect), scale


def test_auto_rho_is_sized_for_the_margin(sample: CatalogArrays) -> None:
    """With ``series_margin``, "auto" on the axis is a resistor with that headroom on every limit, and 0.5 % less
    (in ``1 + rho``) loses it."""
    margin = 0.1
    move = dataclasses.replace(MOVE, series_margin=margin, winding_temperature=373.15)
    auto = evaluate(move, sample)
    real = (auto.reasons & (BAD_DATA | FLAGGED)) == 0
    sized = np.flatnonzero(real & auto.feasible & (auto.rho > 0))
    assert sized.size >= 3
    assert np.all(auto.margin[sized] >= margin - 1e-9)
    for j in sized[:8]:
        below = (1.0 + auto.rho[j]) * (1.0 - 5e-3) - 1.0
        r = evaluate(dataclasses.replace(move, series_resistance="rho", series_value=float(below)), sample)
        assert not (r.feasible[j] and r.margin[j] >= margin - 1e-9)
