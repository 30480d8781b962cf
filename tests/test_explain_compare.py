"""explain's comparison of the time-optimal move with a trapezoid and a triangle (issue 10: "how much shorter
the optimal move could be ... make it visible")."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest
from engine_helpers import EC90_24V, RE40_24V, RE40_48V, make_catalog, motor_alone
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401

from motorsel.core.engine import AxisSpec, MoveSpec, evaluate
from motorsel.explain import _one_candidate
from motorsel.explain.compare import compare

EXAMPLES = Path(__file__).resolve().parents[1] / "data" / "examples"

MOVES = [
    MoveSpec(1.2e-4, math.pi / 2, 0.06, kinds=("gear",), voltage_max=48.0, current_max=40.0),
    MoveSpec(0.0, 0.2, 0.4, kinds=("direct",), voltage_max=48.0, current_max=40.0,
             axis=AxisSpec(mechanism="ball_screw", r_eff=0.01 / (2 * math.pi), mass=2.2, mechanism_efficiency=0.9,
                           mechanism_back_efficiency=0.9, force=15.0, friction=1.08)),
    MoveSpec(1.2e-4, math.pi / 2, 0.06, kinds=("gear",), voltage_max=48.0, current_max=40.0, drive_mode="servo"),
]  # fmt: skip


@pytest.mark.parametrize("move", MOVES, ids=["paper", "ball screw", "servo"])
@pytest.mark.parametrize("row", [RE40_24V, RE40_48V, EC90_24V], ids=["RE40 24V", "RE40 48V", "EC90 24V"])
def test_the_optimal_move_is_never_longer(move: MoveSpec, row: dict) -> None:
    one = _one_candidate(make_catalog([row]), 0, -1)
    res = evaluate(dataclasses.replace(move, include_flagged=True), one)
    out = compare(move, one, res)
    if not res.feasible[0]:
        pytest.skip(f"not feasible: {res.reasons[0]}")
    rows = out["rows"]
    assert set(rows) == {"optimal", "trapezoid 1/3", "triangle"}
    opt = rows["optimal"]
    # the same move: the optimal one needs the least voltage for the move time (the paper's objective)
    for name in ("trapezoid 1/3", "triangle"):
        assert opt["voltage"] <= rows[name]["voltage"] * (1 + 1e-9)
        if rows[name]["shortest"] is not None:
            assert opt["shortest"] <= rows[name]["shortest"] * (1 + 1e-6)
    # a 1/3 trapezoid: 12.5 % more peak acceleration than a triangle, lower RMS and peak speed 1.5 X / T
    tr, tp = rows["triangle"], rows["trapezoid 1/3"]
    assert tp["peak_speed"] / tr["peak_speed"] == pytest.approx(0.75, rel=1e-9)
    assert opt["shortest"] <= move.move_time * (1 + 1e-9)  # the candidate is feasible at T_s


def test_utilisation_bars_are_the_limits_table() -> None:
    """Picture 6: one bar per limit, value / limit from explain's own limits table; the heat as RMS current over
    the continuous rating (the engine's continuous_torque_utilisation); unchecked limits marked so."""
    from motorsel.explain import explain
    from motorsel.move import MoveRequest
    from motorsel.plots.explain_utilisation import bars, figure_utilisation

    cat = make_catalog([RE40_48V])
    spec = dataclasses.replace(MOVES[0], dwell=0.2, ambient=313.15)
    ex = explain(MoveRequest(spec=spec), "maxon", RE40_48V["part_number"], cat)
    rows = {b["label"]: b for b in bars(ex)}
    lim = {r["check"]: r for r in ex.limits}
    assert rows["supply voltage"]["share"] == pytest.approx(lim["supply voltage"]["value"] / 48.0, rel=1e-12)
    # RMS current over the continuous rating: the root of the engine's heat over its THERMAL limit (I^2 R each)
    heat = lim["average motor dissipation"]
    assert rows["RMS current / continuous"]["share"] == pytest.approx(math.sqrt(heat["value"] / heat["limit"]),
                                                                     rel=1e-12)  # fmt: skip
    assert rows["gearhead peak torque"]["share"] is None  # a free gear: no gearhead
    fig = figure_utilisation(ex)
    ax = fig.axes[0]
    assert len(ax.patches) == len(rows)
    # the legend names drawn bars only, one per kind shown
    shown = [t.get_text() for t in ax.get_legend().get_texts()]
    assert shown == [c.get_label() for c in ax.containers if not c.get_label().startswith("_")]


def _bisected_shortest(sm, distance: float, t_s: float, k_lim: float, i_max: float | None) -> float:
    """The shortest optimal move as the comparison first found it: bisection in ``ln T``, one solve per step."""
    from motorsel.core.moves import bangbang

    def ok(t: float) -> bool:
        r = bangbang.solve(sm.motor, sm.chain, distance, t, k_max=k_lim, hold=sm.forces.hold,
                           static_friction=sm.forces.static_friction, current_max=i_max)  # fmt: skip
        return int(r.reasons[0]) == 0 and float(r.k[0]) <= k_lim * (1.0 + 1e-12)

    if not ok(t_s):
        return math.nan
    lo, hi = math.log(t_s) - math.log(1e3), math.log(t_s)
    while hi - lo >= 1e-9:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(math.exp(mid)) else (mid, hi)
    return math.exp(hi)


@pytest.mark.parametrize("move", MOVES, ids=["paper", "ball screw", "servo"])
@pytest.mark.parametrize("row", [RE40_24V, RE40_48V, EC90_24V], ids=["RE40 24V", "RE40 48V", "EC90 24V"])
@pytest.mark.parametrize("scale", [1.0, 0.5, 3.0])
def test_the_shortest_optimal_move_is_the_bisections(move: MoveSpec, row: dict, scale: float,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    """The grid search of the shortest optimal move (a few solves of 64 times each) lands where a bisection in
    ``ln T`` (one solve per step) does, to its 1e-9, for every move the comparison asks about."""
    import importlib

    cmp = importlib.import_module("motorsel.explain.compare")  # (the package exports the function of that name)

    one = _one_candidate(make_catalog([row]), 0, -1)
    move = dataclasses.replace(move, include_flagged=True, voltage_max=move.voltage_max * scale)
    res = evaluate(move, one)
    calls = []
    real = cmp._optimal_shortest
    monkeypatch.setattr(cmp, "_optimal_shortest", lambda *a: calls.append((a, real(*a))) or calls[-1][1])
    compare(move, one, res)
    assert calls
    for args, got in calls:
        ref = _bisected_shortest(*args)
        if math.isnan(ref):
            assert math.isnan(got)
        else:
            assert got == pytest.approx(ref, rel=3e-9, abs=0.0)


def test_the_optimal_column_is_the_move_the_engine_solved_with_the_inductance(bundled_catalog) -> None:  # noqa: F811
    """The paper's engine solves this move with the winding inductance (L/R 3.7 ms against the 60 ms move,
    strongly underdamped); the comparison's optimal column showed the loaded solver's L = 0 move beside it (121 A
    of plugging spike and 44.3 V against the header's 37.7 A and 45.4 V).  Now its numbers are the move with L's:
    against the ODE of the circuit and shaft integrated at the engine's voltage and switch times
    (``tests/reference/inductive_ode.py``)."""
    import numpy as np

    from motorsel import selection
    from motorsel.core.candidates import build
    from motorsel.core.engine import resistance_factor
    from motorsel.explain import curves
    from tests.reference.inductive_ode import simulate

    spec = selection.evaluated_spec(selection.as_request(EXAMPLES / "pick_and_place.toml"))
    one = motor_alone(bundled_catalog, "Allied Motion", "MF0150075_300V")
    spec = dataclasses.replace(spec, kinds=("gear",))
    res = evaluate(spec, one)
    lm = curves.inductive_move(spec, one, res)
    assert lm is not None
    opt = compare(spec, one, res)["rows"]["optimal"]
    assert opt["voltage"] == pytest.approx(float(res.voltage[0]), rel=1e-12)
    assert opt["peak_current"] == pytest.approx(float(res.peak_current[0]), rel=1e-12)
    s = simulate(lm["resistance"], lm["inductance"], lm["k_t"], lm["k_e"], lm["inertia"], lm["voltage"],
                 lm["switch_time"], lm["reverse_time"], spec.move_time, spec.distance * float(res.gear_ratio[0]))
    assert opt["peak_current"] == pytest.approx(s.peak_current, rel=1e-8)
    assert opt["peak_speed"] == pytest.approx(s.peak_speed, rel=1e-8)
    assert opt["energy_drawn"] == pytest.approx(s.energy_drawn, rel=1e-8)
    assert opt["copper_loss"] == pytest.approx(s.copper_loss, rel=1e-8)
    c = build(spec, one, resistance_factor(res, one)).params
    kt = float(c.stall_torque[0] * c.resistance[0] / c.nominal_voltage[0])
    rms = np.sqrt(s.copper_loss / (lm["resistance"] * spec.move_time))
    assert opt["rms_torque"] == pytest.approx(kt * rms, rel=1e-8)
    assert opt["peak_current"] < 0.5 * 2.0 * opt["voltage"] / lm["resistance"]  # far below the L = 0 plug
