"""The shortest move of a duty cycle at its own cycle's winding temperature (:mod:`motorsel.core.warm_time`).

The reference is not the fixed point's code: for a candidate alone, the engine's evaluation of the move in a trial
time ``T`` (its warm winding iterated to that cycle's own heat, which ``tests/test_engine_ode.py`` and
``tests/test_warm_winding.py`` check against an ODE and the copper law) says whether it is feasible; the shortest
such ``T``, bisected, is the shortest move within every limit at its own winding temperature.  Solved at the ``T_s``
cycle's winding (before), ``min_move_time`` was 0.06 % to 7.7 % from it on the sample of ``pick_and_place.toml``
below (a shorter move's cycle is warmer; the iteration's own tolerance, 0.01 K, leaves about 1e-5).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from engine_helpers import sub_catalog
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401

from motorsel.core.candidates import build, rescaled
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.engine import evaluate
from motorsel.core.spec import COUPLINGS, MoveSpec

REPO = Path(__file__).resolve().parents[1]


def _example(name: str, **changes: object) -> MoveSpec:
    from motorsel import selection
    from motorsel.move import parse_move_text

    path = REPO / "data" / "examples" / f"{name}.toml"
    move = selection.evaluated_spec(parse_move_text(path.read_text(encoding="utf-8"), source=str(path)))
    return dataclasses.replace(move, **changes)


def _in_time(move: MoveSpec, total: float) -> MoveSpec:
    """``move`` with its time in motion ``total`` [s] (a cycle's moves all scaled alike, as ``min_move_time``)."""
    if not move.cycle:
        return dataclasses.replace(move, move_time=total)
    s = total / sum(m.move_time for m in move.cycle)
    cyc = tuple(dataclasses.replace(m, move_time=m.move_time * s) for m in move.cycle)
    return dataclasses.replace(move, move_time=cyc[0].move_time, cycle=cyc)


def _bisected(move: MoveSpec, cat: CatalogArrays, res, i: int, guess: float) -> float:  # type: ignore[no-untyped-def]
    """The shortest time in motion at which candidate ``i`` of ``res`` (a gearhead or direct coupling, whose ratio
    is the catalogue's) alone is feasible, to 1e-7."""
    pj = int(res.pair_index[i])
    sub = sub_catalog(cat, np.array([res.motor_index[i]]), np.array([pj] if pj >= 0 else [], dtype=np.int64))
    kind = COUPLINGS[int(res.coupling[i])]
    one = dataclasses.replace(move, kinds=(kind,))

    def feasible(t: float) -> bool:
        r = evaluate(_in_time(one, t), sub)
        assert len(r) == 1
        return bool(r.feasible[0])

    lo, hi = 0.95 * guess, 1.05 * guess
    assert feasible(hi) and not feasible(lo), "the bracket"
    while hi / lo - 1.0 > 1e-7:
        mid = (lo * hi) ** 0.5
        lo, hi = (lo, mid) if feasible(mid) else (mid, hi)
    return hi


@pytest.mark.parametrize(("example", "changes", "n"), [
    ("pick_and_place", {}, 4),  # the paper's engine, the move with the winding inductance
    ("pick_and_place", {"drive_mode": "servo", "current_max": 10.0}, 2),  # the servo drive's move
    ("vertical_lift", {}, 2),  # a real axis, up and down, holding in the dwell
    ("cycle_pick_and_place", {}, 2),  # a duty cycle of several moves and rests
])  # fmt: skip
def test_the_shortest_move_is_the_bisected_one_at_its_own_cycle_temperature(
        example: str, changes: dict, n: int, bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    move = _example(example, series_margin=0.0, **changes)
    res = evaluate(move, bundled_catalog)
    fixed = np.isin(res.coupling, [COUPLINGS.index("gearhead"), COUPLINGS.index("direct")])
    cand = np.flatnonzero(res.feasible & fixed & (res.min_move_time > 0.0) & np.isfinite(res.min_move_time))
    pick = np.random.default_rng(3).choice(cand, n, replace=False)
    for i in pick:
        t = float(res.min_move_time[i])
        ref = _bisected(move, bundled_catalog, res, int(i), t)
        assert t == pytest.approx(ref, rel=1e-4), (int(i), t, ref)


def test_without_a_dwell_or_at_a_fixed_temperature_nothing_is_iterated(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    """The iteration is the cycle's: a single move (no dwell) or a fixed ``winding_temperature`` keeps the shortest
    move of that winding, which the bisection of the same engine gives."""
    move = _example("pick_and_place", series_margin=0.0, winding_temperature=373.15)
    res = evaluate(move, bundled_catalog)
    cand = np.flatnonzero(res.feasible & (res.coupling == COUPLINGS.index("gearhead")))
    i = int(np.random.default_rng(4).choice(cand))
    assert float(res.min_move_time[i]) == pytest.approx(
        _bisected(move, bundled_catalog, res, i, float(res.min_move_time[i])), rel=1e-6)


def test_the_time_objective_orders_by_the_iterated_shortest_move(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    res = evaluate(_example("pick_and_place", objective="time"), bundled_catalog)
    t = res.min_move_time[res.order]
    assert res.order.size > 100 and np.all(np.diff(t) >= 0.0)
    assert set(res.order.tolist()) == set(np.flatnonzero(res.feasible).tolist())


@pytest.mark.parametrize("series", [("none", 0.0), ("ohm", 2.0), ("rho", 0.5)])
def test_a_rescaled_winding_is_the_one_built_at_that_resistance(series: tuple[str, float],
                                                                bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    """:func:`motorsel.core.candidates.rescaled` (the iteration's cheap rebuild) against :func:`build` at the
    scaled factors: every parameter equal, but which candidates are solved with the inductance (kept)."""
    move = dataclasses.replace(_example("pick_and_place"), series_resistance=series[0], series_value=series[1])
    n = len(build(move, bundled_catalog).params)
    rng = np.random.default_rng(6)
    f = rng.uniform(1.0, 1.5, n)
    s = rng.uniform(0.9, 1.2, n)
    sub = rng.choice(n, 4000, replace=False)
    got = rescaled(build(move, bundled_catalog, f, sub), s[sub], move).params
    want = build(move, bundled_catalog, f * s, sub).params
    for field in dataclasses.fields(want):
        if field.name == "inductance":
            continue
        a, b = getattr(got, field.name), getattr(want, field.name)
        np.testing.assert_allclose(a, b, rtol=1e-14, atol=0.0, err_msg=field.name)


@pytest.mark.parametrize(("example", "changes"), [
    ("direct_drive_table", {}),  # a strongly underdamped winding (L / R 6.5 ms, T_m 0.9 ms) its solver does not verify
    ("pick_and_place", {"series_resistance": "auto"}),  # resistors sized to a limit at T_s
])  # fmt: skip
def test_a_feasible_candidate_moves_in_T_s_or_faster(example: str, changes: dict,
                                                     bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    """Feasible in ``T_s``: the shortest move is at most ``T_s``.  The direct-drive table's Allied Motion MF0255100
    (a 0.038 kg m^2 frameless motor) moves in 0.15 s with its inductance; from the paper's shortest move (0.64 s,
    where the solver does not verify the inductive move and the paper's reversal current 2 U / R breaks the 30 A
    limit) the search fell back to that paper move: 0.64 s reported for a feasible 0.15 s move (bisected: 0.1417 s)."""
    move = _example(example, **changes)
    res = evaluate(move, bundled_catalog)
    fe = res.feasible
    assert fe.sum() > 50
    assert np.all(res.min_move_time[fe] <= move.move_time)
    if example == "direct_drive_table":
        i = int(np.flatnonzero(fe & (res.coupling == COUPLINGS.index("direct")) & (bundled_catalog.motors.part_number[
            res.motor_index] == "MF0255100_300V"))[0])  # fmt: skip
        assert float(res.min_move_time[i]) == pytest.approx(
            _bisected(move, bundled_catalog, res, i, float(res.min_move_time[i])), rel=1e-4)


def test_explain_keeps_an_absolute_resistor_in_ohms(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    """explain's table of other moves and its shortest move at the design distance are rank's with a 2 ohm resistor:
    the resistor keeps its ohms as the shortest move's winding warms (explain passed it as the ratio rho, whose ohms
    grew with the winding: 49.8 ms in the table against 49.5 ms in rank and explain's own header)."""
    from engine_helpers import motor_alone

    from motorsel.explain import Coupling, explain
    from motorsel.move import parse_move_text

    text = (REPO / "data" / "examples" / "pick_and_place.toml").read_text(encoding="utf-8")
    text = text.replace('current_max = "10 A"', 'current_max = "10 A"\nseries_resistance = "2 ohm"')
    request = parse_move_text(text, source="pp_ohm.toml")
    one = motor_alone(bundled_catalog, "maxon", "ECXZ19L1VF35N1IL1D474B")
    ex = explain(request, "maxon", "ECXZ19L1VF35N1IL1D474B", one,
                 coupling=Coupling("gearhead", gearhead_vendor="maxon", gearhead_part_number="GPX19LZKLSL26D0CPLW"))
    gm = ex.general
    at = list(gm["factors"]).index(1.0)
    assert gm["time_within_limits"][at] == pytest.approx(ex.candidate["min_move_time"], rel=1e-9)
    assert ex.candidate["min_move_time"] == pytest.approx(0.0495, abs=5e-5)


def test_other_moves_are_the_paper_engines_only(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    """A servo drive's other moves were the voltage drive's paper moves (then, with the warm winding, an internal
    assertion): refused in words until the loaded engine has them."""
    from motorsel.core.engine import other_moves

    move = _example("pick_and_place", drive_mode="servo", current_max=10.0)
    with pytest.raises(ValueError, match="paper's engine only"):
        other_moves(move, bundled_catalog, [1.0], [0.06])


def test_the_time_objectives_free_gear_is_fastest_at_its_own_winding(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    """Under ``--objective time`` a free gear's ratio was the fastest at the winding of the cycle in ``T_s``; at the
    shortest move's own winding another ratio was faster (60 of 1,034 free gears of ``pick_and_place``, up to
    4.2 %: FAULHABER 2668W024CR 44.17 ms at 2.70, 42.37 ms at 3.17, bisected by a review session).  Each chosen
    ratio is now no slower than a ratio 5 % either side of it within the range, each evaluated alone at that fixed
    ratio."""
    move = _example("pick_and_place", objective="time", kinds=("gear", "gearhead", "direct"))
    res = evaluate(move, bundled_catalog)
    parts = bundled_catalog.motors.part_number[res.motor_index]
    gear = np.flatnonzero((res.coupling == COUPLINGS.index("gear")) & res.feasible)
    (k,) = gear[parts[gear] == "2668W024CR"]
    assert res.min_move_time[k] < 0.0424
    for i in [k, *np.random.default_rng(7).choice(gear, 3, replace=False)]:
        g, t = float(res.gear_ratio[i]), float(res.min_move_time[i])
        one = sub_catalog(bundled_catalog, np.array([res.motor_index[i]]), np.zeros(0, dtype=np.int64))
        for s in (0.95, 1.05):
            if not move.ratio_min <= g * s <= move.ratio_max:  # (at the range's end)
                continue
            fixed = dataclasses.replace(move, kinds=("gear",), ratio_min=g * s, ratio_max=g * s)
            other = evaluate(fixed, one)
            assert other.min_move_time[0] >= t * (1.0 - 1e-9), (int(i), g, s, t, float(other.min_move_time[0]))


def test_a_real_axis_free_gear_is_fastest_at_its_own_winding(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    """The same on a real axis (``vertical_lift``, up and down, 12 motors that can lift it): each free gear's
    ratio under ``--objective time`` no slower than 5 % either side of it, each evaluated alone."""
    move = _example("vertical_lift", objective="time", kinds=("gear",))
    rated = evaluate(dataclasses.replace(move, objective="rated"), bundled_catalog)  # (motors that can lift it)
    motors = np.sort(np.random.default_rng(8).choice(rated.motor_index[rated.feasible], 12, replace=False))
    cat = sub_catalog(bundled_catalog, motors, np.zeros(0, dtype=np.int64))
    res = evaluate(move, cat)
    fe = np.flatnonzero(res.feasible)
    assert fe.size >= 3
    for i in fe[:3]:
        g, t = float(res.gear_ratio[i]), float(res.min_move_time[i])
        one = sub_catalog(cat, np.array([res.motor_index[i]]), np.zeros(0, dtype=np.int64))
        for s in (0.95, 1.05):
            if not move.ratio_min <= g * s <= move.ratio_max:
                continue
            other = evaluate(dataclasses.replace(move, ratio_min=g * s, ratio_max=g * s), one)
            assert other.min_move_time[0] >= t * (1.0 - 1e-9), (int(i), g, s, t, float(other.min_move_time[0]))


@pytest.mark.parametrize(("example", "changes"), [
    ("pick_and_place", {}),  # the paper's engine (283835: 22.5:1 needed 22.67 V, 24.1:1 22.55 V)
    ("robot_arm", {}),  # gravity on the arm: a higher ratio holds it with less current, and runs cooler
    ("robot_arm", {"drive_mode": "servo", "current_max": 10.0}),
    ("cycle_vertical_lift", {"objective": "peak"}),
])  # fmt: skip
def test_a_free_gear_needs_the_least_voltage_at_its_own_winding(
        example: str, changes: dict, bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    """With a dwell, both engines: the free gear's ratio is the one of the least objective value (the voltage; the
    peak power under ``"peak"``) at its own cycle's winding.  The engine searched it at the winding of its last
    pass and stopped at that fixed point; a review found ``robot_arm``'s maxon ECXZ19M1KN46K1SC1D474A at 162.67:1
    needing 3.537 V and rejected for heat, where 185:1 needs 3.439 V and passes (364 of its 1,035 free gears moved,
    by up to 0.19 in ln G).  Now no ratio 4 % either side is lower, each evaluated alone at that ratio."""
    from engine_helpers import motor_alone

    move = _example(example, kinds=("gear",), **changes)
    key = "input_power_peak" if move.objective == "peak" else "voltage"
    named = motor_alone(bundled_catalog, "maxon", "ECXZ19M1KN46K1SC1D474A").motors.id[0]
    ids = np.asarray(bundled_catalog.motors.id)
    rng = np.random.default_rng(4)
    motors = np.unique(np.concatenate([np.flatnonzero(ids == named), rng.choice(ids.size, 11, replace=False)]))
    cat = sub_catalog(bundled_catalog, motors, np.zeros(0, dtype=np.int64))
    res = evaluate(move, cat)
    checked = 0
    for i in np.flatnonzero(res.gear_ratio > 0.0):
        g, v = float(res.gear_ratio[i]), float(getattr(res, key)[i])
        one = sub_catalog(cat, np.array([res.motor_index[i]]), np.zeros(0, dtype=np.int64))
        for s in (0.96, 1.04):
            if not move.ratio_min <= g * s <= move.ratio_max:
                continue
            fixed = dataclasses.replace(move, ratio_min=g * s, ratio_max=g * s)
            other = float(getattr(evaluate(fixed, one, shortest=False), key)[0])
            if other > 0.0:
                assert v <= other * (1.0 + 1e-5), (int(i), g, s, v, other)
                checked += 1
    assert checked >= 8
