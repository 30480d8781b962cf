"""The move solved at the warm winding (:func:`motorsel.core.engine.evaluate`'s iteration, ``docs/drives.md``).

References that are not the engine's own formulas: a catalogue whose rows are rewritten by hand to the warm
motor (``R = f R_25``, stall torque ``k_t V_n / R``) and evaluated cold must give the same numbers as the
engine's fixed ``winding_temperature``; the converged temperature is the cycle's own (its heat at that
resistance through ``R_th,wh + R_th,ha`` gives it back, checked with the copper law written out here); and the
cold evaluation is the datasheet's unchanged.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from engine_helpers import MAXON_ROWS, make_catalog
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401

from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.engine import THERMAL, MoveSpec, evaluate
from motorsel.core.spec import COUPLINGS
from motorsel.selection import _subset

MOVE = MoveSpec(1.2e-4, math.pi / 2, 0.06, kinds=("gear", "direct"), dwell=0.14, ambient=313.15, voltage_max=48.0)
ALPHA, T25 = 0.00393, 298.15
REPO = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("drive", ["voltage", "servo"])
def test_fixed_temperature_is_the_hand_rewritten_warm_catalogue(drive: str) -> None:
    cat = make_catalog(MAXON_ROWS)
    t_w = 373.15
    f = 1.0 + ALPHA * (t_w - T25)
    move = dataclasses.replace(MOVE, drive_mode=drive, current_max=6.0 if drive == "servo" else None)
    warm = evaluate(dataclasses.replace(move, winding_temperature=t_w), cat)
    m = cat.motors
    hand = dataclasses.replace(cat, motors=dataclasses.replace(
        m, terminal_resistance=m.terminal_resistance * f, stall_torque=m.stall_torque / f))  # fmt: skip
    # the hand catalogue cold: its "R_25" is the warm resistance (the continuous rating would then be computed
    # from the wrong R_25, so only the move's numbers are compared)
    cold = evaluate(dataclasses.replace(move, winding_temperature=T25, dwell=None), hand)
    again = evaluate(dataclasses.replace(move, winding_temperature=t_w, dwell=None), cat)
    for key in ("gear_ratio", "voltage", "peak_current", "peak_speed", "input_power_avg", "T_m", "tau_s"):
        np.testing.assert_allclose(getattr(again, key), getattr(cold, key), rtol=1e-12, err_msg=key)
    np.testing.assert_allclose(warm.ratings.winding_resistance, m.terminal_resistance[warm.motor_index] * f,
                               rtol=1e-15)  # fmt: skip
    assert np.any(warm.voltage != evaluate(dataclasses.replace(move, winding_temperature=T25), cat).voltage)


@pytest.mark.parametrize(("move_time", "dwell"), [(0.06, 0.14), (0.035, 0.02)], ids=["cool", "hot"])
def test_cycle_temperature_is_its_own_heat(move_time: float, dwell: float) -> None:
    cat = make_catalog(MAXON_ROWS)
    move = dataclasses.replace(MOVE, move_time=move_time, dwell=dwell)
    res = evaluate(move, cat)
    m, mi = cat.motors, res.motor_index
    r25 = m.terminal_resistance[mi]
    r_w = res.ratings.winding_resistance
    t_solved = T25 + (r_w / r25 - 1.0) / ALPHA
    rth = m.thermal_resistance_winding_housing[mi] + m.thermal_resistance_housing_ambient[mi]
    # the motor's heat over the cycle at that resistance (motor_dissipation_avg is at r_w) through R_th
    t_heat = move.ambient + res.motor_dissipation_avg * rth
    t_max = m.max_winding_temperature[mi]
    below = t_solved < t_max - 1e-9
    assert np.all(r_w > r25)
    np.testing.assert_allclose(t_heat[below], t_solved[below], atol=0.02)
    # hotter than its max: solved at the max, and rejected on heat
    assert np.all(t_heat[~below] >= t_max[~below] - 0.02)
    assert np.all(res.reasons[~below] & np.uint32(THERMAL))
    assert below.sum() >= 3 if move_time > 0.05 else (~below).sum() >= 3


def test_single_move_is_the_datasheets_winding() -> None:
    cat = make_catalog(MAXON_ROWS)
    single = evaluate(dataclasses.replace(MOVE, dwell=None), cat)
    np.testing.assert_array_equal(single.ratings.winding_resistance, cat.motors.terminal_resistance[single.motor_index])


def test_rated_objective_ranks_by_the_datasheets_size() -> None:
    """A candidate whose winding runs hot has a smaller warm P_m; the ranking still orders by the datasheet's."""
    cat = make_catalog(MAXON_ROWS)
    res = evaluate(MOVE, cat)
    m, mi = cat.motors, res.motor_index[res.order]
    p_m_25 = 0.25 * m.stall_torque[mi] * m.no_load_speed[mi]
    assert np.all(np.diff(p_m_25) >= 0.0)
    # P_m is reported as the datasheet's; T_m = J N_0 / Q_mo is the warm motor's (its stall torque k_t V_n / R)
    np.testing.assert_allclose(res.P_m[res.order], p_m_25, rtol=1e-15)
    t_m_25 = m.rotor_inertia[mi] * m.no_load_speed[mi] / m.stall_torque[mi]
    f = res.ratings.winding_resistance[res.order] / m.terminal_resistance[mi]
    np.testing.assert_allclose(res.T_m[res.order], t_m_25 * f, rtol=1e-12)
    assert np.all(f > 1.0)


def _arrays(obj: object, path: str = "res") -> dict[str, np.ndarray]:
    """Every array of a result, by its path (dataclasses and dicts walked)."""
    if isinstance(obj, np.ndarray):
        return {path: obj}
    if isinstance(obj, dict):
        return {k: v for key, val in obj.items() for k, v in _arrays(val, f"{path}.{key}").items()}
    if dataclasses.is_dataclass(obj):
        fields = dataclasses.fields(obj)
        return {k: v for f in fields for k, v in _arrays(getattr(obj, f.name), f"{path}.{f.name}").items()}
    return {}


@pytest.mark.parametrize(("example", "objective", "dwell"), [
    ("cycle_vertical_lift", None, None), ("belt_axis", None, None),  # real axes
    ("pick_and_place", None, None), ("pick_and_place", "time", None), ("pick_and_place", "peak", None),  # paper's
    ("series_resistance_slow_move", None, 0.5),  # the paper's engine, the "auto" resistor sized at every pass
])  # fmt: skip
def test_merged_passes_are_the_full_last_pass(example: str, objective: str | None, dwell: float | None,
                                              bundled_catalog: CatalogArrays,  # noqa: F811
                                              monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    """The warm winding's passes merged into one result (real axes: the last pass on the feasible candidates
    alone; the paper's engine: the shortest moves alone, with the inductance where it is solved) give every
    number -- ``fit`` against each motor's free gear, ``min_move_time``, the order -- exactly as a last pass
    over every candidate, on a sample of the bundled catalogue where the iteration moves candidates."""
    from motorsel import selection
    from motorsel.core import engine
    from motorsel.core.spec import INDUCTANCE_NEGLECTED
    from motorsel.move import parse_move_text

    path = REPO / "data" / "examples" / f"{example}.toml"
    move = selection.evaluated_spec(parse_move_text(path.read_text(encoding="utf-8"), source=str(path)))
    if objective is not None:
        move = dataclasses.replace(move, objective=objective)
    if dwell is not None:
        move = dataclasses.replace(move, dwell=dwell)
    rng = np.random.default_rng(5)
    keep = np.zeros(len(bundled_catalog.pairs), dtype=bool)
    keep[rng.choice(len(bundled_catalog.pairs), 3000, replace=False)] = True
    cat = CatalogArrays(bundled_catalog.motors, _subset(bundled_catalog.pairs, keep))
    calls = []
    solve = engine._solve
    monkeypatch.setattr(engine, "_solve", lambda *a, **k: calls.append(len(a) < 4) or solve(*a, **k))
    merged = evaluate(move, cat)
    assert len(calls) >= 3 and calls[:2] == [True, False]  # the first pass, then passes on the moving ones
    monkeypatch.setattr(engine, "MERGE_PASSES", False)
    full = evaluate(move, cat)
    assert merged.feasible.sum() >= 10 and set(merged.coupling) == {COUPLINGS.index(k) for k in move.kinds}
    if move.series_resistance == "auto":
        assert np.count_nonzero(merged.rho > 0.0) > 10  # resistors sized
    if move.axis is None:  # the shortest moves of infeasible candidates too, many with the inductance
        assert np.count_nonzero((merged.min_move_time > 0.0) & ~merged.feasible) > 100
        assert np.count_nonzero((merged.unchecked & INDUCTANCE_NEGLECTED) == 0) > 1000
    a, b = _arrays(merged), _arrays(full)
    assert a.keys() == b.keys()
    for key in a:
        assert a[key].dtype == b[key].dtype and np.array_equal(a[key], b[key], equal_nan=True), key


@pytest.mark.parametrize("example", ["vertical_lift"])
def test_time_objective_on_a_real_axis_converges_to_its_own_heat(example: str,
                                                                 bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    """Under the ``"time"`` objective a real axis's free gear takes the fastest ratio, which its search places
    to ~3e-3 in ln G: searched again at every warm pass, the heat followed the search's steps, the iteration
    ran to its cap, and 4 feasible free gears of this example were reported at a winding temperature up to 30 K
    from their own heat's.  Every feasible candidate's temperature is now its cycle's heat through
    ``R_th,wh + R_th,ha`` (the copper law written out here) to 0.02 K."""
    from motorsel import selection
    from motorsel.move import parse_move_text

    path = REPO / "data" / "examples" / f"{example}.toml"
    move = selection.evaluated_spec(parse_move_text(path.read_text(encoding="utf-8"), source=str(path)))
    move = dataclasses.replace(move, objective="time")
    res = evaluate(move, bundled_catalog)
    m, mi = bundled_catalog.motors, res.motor_index
    r25 = m.terminal_resistance[mi]
    t_solved = T25 + (res.ratings.winding_resistance / r25 - 1.0) / ALPHA
    rth = m.thermal_resistance_winding_housing[mi] + m.thermal_resistance_housing_ambient[mi]
    t_heat = move.ambient + res.motor_dissipation_avg * rth
    fe = res.feasible & np.isfinite(rth) & (t_solved < m.max_winding_temperature[mi] - 1e-9)
    free = fe & (res.coupling == COUPLINGS.index("gear"))
    assert fe.sum() >= 50 and free.sum() >= 5
    np.testing.assert_allclose(t_heat[fe], t_solved[fe], rtol=0, atol=0.02)


def test_a_steady_mean_beyond_molten_copper_is_a_runaway() -> None:
    """The copper law's steady mean ``T - T_amb = I^2 R_25 (1 + a (T - T_25)) R_th`` has a pole at ``a I^2 R_25 R_th
    = 1``: just below it the closed form reads millions of kelvin (2.4e6 K for a rejected ``pick_and_place``
    candidate beside a 385 K rise).  Above 1085 degC it is a runaway, like the pole's other side; below, the law
    itself (written out here)."""
    from motorsel.core import ratings

    r25, rth, amb = 1.0, 10.0, 313.15
    pole = math.sqrt(1.0 / (ALPHA * r25 * rth))  # [A] the current at the pole
    currents = np.array([0.5, 3.0, 0.8 * pole, 0.999999 * pole, 1.001 * pole])
    diss = currents**2 * r25  # (solved at R_25: I_rms = sqrt(P / R_25))
    n = currents.size
    rt = ratings.rate(diss, np.full(n, r25), np.ones(n), np.zeros(n), np.full(n, np.nan), np.full(n, rth), amb,
                      None, None, np.ones(n, dtype=bool))  # fmt: skip
    g = currents**2 * r25 * rth
    law = amb + g * (1.0 + ALPHA * (amb - T25)) / (1.0 - ALPHA * g)
    assert law[3] > 1e6 and law[2] < ratings.RUNAWAY_TEMPERATURE < law[3]  # (the case: millions of kelvin)
    np.testing.assert_allclose(rt.winding_temperature[:3], law[:3], rtol=1e-12)
    assert np.all(np.isinf(rt.winding_temperature[3:])) and np.all(rt.resistance_hot[3:] == 0.0)
