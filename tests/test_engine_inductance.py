"""The paper engine's move with the winding inductance (``motorsel.core.inductance``, issue 10).

Checked against what the engine does not share:

* ``solve_ivp`` of the circuit and the shaft (``tests/reference/inductive_ode.py``, written from the equations),
  with the switch instants found here by shooting (``i(T) = w(T) = 0``) at the engine's voltage, every input taken
  from the catalogue's own columns: the move lands at the distance, and the peak current and copper loss are the
  engine's (28 moves: worst 1.2e-14, 1.7e-12, 8e-14);
* a fine scan of the free gear's ratio;
* the limits at the shortest move and just below it;
* the two thresholds' stated bounds, measured on the bundled examples.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import fsolve
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401

from motorsel.core import engine as eng
from motorsel.core import inductance
from motorsel.core.candidates import build
from motorsel.core.limits import check
from motorsel.core.moves import inductive
from motorsel.core.spec import INDUCTANCE_NEGLECTED
from motorsel.selection import as_request
from tests.reference.inductive_ode import simulate

EXAMPLES = Path(__file__).resolve().parents[1] / "data" / "examples"


def _spec(name: str, **changes):
    spec = as_request(EXAMPLES / name).spec
    return dataclasses.replace(spec, **changes) if changes else spec


def _params(spec, res, catalog):
    """The engine's candidates as it solved them (the warm winding's resistance with a dwell)."""
    return build(spec, catalog, eng.resistance_factor(res, catalog)).params


def _inputs(res, catalog, spec, j: int) -> dict[str, float]:
    """The circuit of candidate ``j`` from the catalogue's columns (not from the engine's arrays)."""
    m, p = catalog.motors, catalog.pairs
    mi, pi = int(res.motor_index[j]), int(res.pair_index[j])
    r25 = float(m.terminal_resistance[mi])
    # the winding resistance the engine states it solved the move at (the warm winding with a dwell)
    r_w = float(res.ratings.winding_resistance[j]) if res.ratings is not None else 0.0
    r = r_w if r_w > 0.0 else r25
    j_gear = float(p.inertia[pi]) if pi >= 0 and np.isfinite(p.inertia[pi]) else 0.0
    g = float(res.gear_ratio[j])
    return {
        "res": r * (1.0 + float(res.rho[j])),
        "ind": float(m.terminal_inductance[mi]),
        "kt": float(m.stall_torque[mi]) * r25 / float(m.nominal_voltage[mi]),
        "ke": float(m.nominal_voltage[mi]) / float(m.no_load_speed[mi]),
        "inertia": float(m.rotor_inertia[mi]) + j_gear + spec.load_inertia / g**2,
        "dist": g * spec.distance,
        "rho": float(res.rho[j]),
    }


def _shoot(c: dict[str, float], volt: float, t_end: float):
    """The ``+U, -U, +U`` move at ``volt`` that ends at rest (``i = w = 0`` at ``t_end``), by shooting."""

    def rest(z):
        s = simulate(c["res"], c["ind"], c["kt"], c["ke"], c["inertia"], volt, z[0], z[1], t_end, c["dist"])
        return [s.current * c["res"] / volt, s.speed * c["ke"] / volt]

    # the start: the paper's reversal (L = 0: T - t_1 = T/2 - tau_m ln cosh(T / (2 tau_m))) and the last
    # segment's tau_e ln 2 (the braking current decaying under the reversed voltage)
    tau_m = c["res"] * c["inertia"] / (c["ke"] * c["kt"])
    y = 0.5 * t_end / tau_m
    t1 = 0.5 * t_end + tau_m * (y + np.log1p(np.exp(-2.0 * y)) - np.log(2.0))
    t2 = t_end - c["ind"] / c["res"] * np.log(2.0)
    z, _, ok, msg = fsolve(rest, [t1, t2], full_output=True, xtol=1e-13)
    assert ok == 1, msg
    return simulate(c["res"], c["ind"], c["kt"], c["ke"], c["inertia"], volt, z[0], z[1], t_end, c["dist"])


CASES = [
    ("disk_drive_seek.toml", {}),
    ("disk_drive_seek.toml", {"series_resistance": "rho", "series_value": 0.5}),  # R (1 + rho) in the circuit
    ("disk_drive_seek.toml", {"series_resistance": "auto"}),
    ("disk_drive_seek.toml", {"dwell": 0.012}),  # the warm winding of the cycle
]


@pytest.mark.parametrize(("example", "changes"), CASES)
def test_the_ranked_moves_with_inductance_land_at_the_distance(bundled_catalog, example, changes):  # noqa: F811
    spec = _spec(example, **changes)
    res = eng.evaluate(spec, bundled_catalog)
    solved = (res.unchecked & INDUCTANCE_NEGLECTED) == 0
    params = _params(spec, res, bundled_catalog)
    top = [j for j in res.order[:40] if params.inductance[j] > 0 and solved[j]][:8]
    assert len(top) >= 3
    for j in top:
        c = _inputs(res, bundled_catalog, spec, j)
        s = _shoot(c, float(res.voltage[j]), spec.move_time)
        assert s.distance == pytest.approx(c["dist"], rel=1e-9)  # measured 1.2e-14
        assert s.peak_current == pytest.approx(res.peak_current[j], rel=1e-9)  # 1.7e-12
        # the motor's heat over the cycle: its share 1 / (1 + rho) of the copper loss, over the cycle's time
        cycle = spec.move_time + (spec.dwell or 0.0)
        heat = s.copper_loss / (1.0 + c["rho"]) / cycle
        assert heat == pytest.approx(res.motor_dissipation_avg[j], rel=1e-9)  # 8e-14
        assert res.input_power_peak[j] == pytest.approx(res.voltage[j] * s.peak_current, rel=1e-9)


def test_the_disk_drive_needs_more_voltage_with_inductance_than_without(bundled_catalog):  # noqa: F811
    """The issue's example: L / R is a large share of the 4 ms seek; the paper's move understates the voltage."""
    spec = _spec("disk_drive_seek.toml")
    res = eng.evaluate(spec, bundled_catalog)
    params = _params(spec, res, bundled_catalog)
    top = [j for j in res.order[:10] if params.inductance[j] > 0]
    for j in top:
        c = _inputs(res, bundled_catalog, spec, j)
        k0 = inductive.solve(c["res"], 0.0, c["kt"], c["inertia"], c["dist"], spec.move_time, 1.0, k_e=c["ke"]).k[0]
        assert res.voltage[j] > k0 * (1.0 + 1e-3)  # the paper's voltage at the same ratio, in volts


def test_the_free_gear_ratio_with_inductance_is_the_best_of_a_fine_scan(bundled_catalog):  # noqa: F811
    spec = _spec("disk_drive_seek.toml")  # objective "peak": least peak supply power within the voltage limit
    res = eng.evaluate(spec, bundled_catalog)
    params = _params(spec, res, bundled_catalog)
    share = params.inductance / (params.resistance * spec.move_time)
    free = [j for j in res.order[:60] if res.coupling[j] == 0 and share[j] > inductance.RATIO_SHARE][:6]
    assert len(free) >= 3
    for j in free:
        c = params.take(np.array([j] * 201))
        g = res.gear_ratio[j] * np.exp(np.linspace(-0.4, 0.4, 201))
        g = g[(g >= spec.ratio_min) & (g <= spec.ratio_max)]
        c = c.take(np.arange(g.size))
        op, ok = inductance.operating_point(c, g, np.zeros(g.size), spec.move_time, spec.distance, spec)
        within = ok & (op["voltage"] <= spec.voltage_max)
        best = np.min(op["input_power_peak"][within])
        assert res.input_power_peak[j] <= best * (1.0 + 1e-4)


def test_the_shortest_move_with_inductance_is_at_its_binding_limit(bundled_catalog):  # noqa: F811
    spec = _spec("disk_drive_seek.toml")
    res = eng.evaluate(spec, bundled_catalog)
    params = _params(spec, res, bundled_catalog)
    solved = (params.inductance > 0) & ((res.unchecked & INDUCTANCE_NEGLECTED) == 0) & (res.min_move_time > 0)
    rng = np.random.default_rng(7)
    idx = rng.choice(np.flatnonzero(solved), 40, replace=False)
    c, g, rho = params.take(idx), res.gear_ratio[idx], res.rho[idx]
    for factor, feasible in ((1.0, True), (1.0 - 1e-6, False)):
        op, ok = inductance.operating_point(c, g, rho, res.min_move_time[idx] * factor, spec.distance, spec)
        reasons, _ = check(c, op, rho, spec)
        assert np.all(ok)
        assert np.all((reasons == 0) == feasible)
    # every limit's usage falls as the move gets slower (the premise of the root search), on a grid of times
    times = res.min_move_time[idx][None, :] * np.exp(np.linspace(-0.5, 1.0, 31))[:, None]
    usage = []
    for t in times:
        op, _ = inductance.operating_point(c, g, rho, t, spec.distance, spec)
        usage.append(1.0 - check(c, op, rho, spec)[1])
    assert np.all(np.diff(np.array(usage), axis=0) < 1e-12)


@pytest.mark.parametrize("example", ["pick_and_place.toml", "disk_drive_seek.toml", "direct_drive_table.toml",
                                     "series_resistance_slow_move.toml"])  # fmt: skip
def test_where_the_move_is_not_solved_with_inductance_its_numbers_hold(bundled_catalog, example):  # noqa: F811
    """The stated bound of ``INDUCTANCE_SOLVE_SHARE`` (``L / R`` over the shorter of the move time and the motor's
    mechanical time constant): every candidate of the example with ``L`` that the engine does not solve with it,
    solved with it here at the engine's ratio and resistance: the voltage the engine reports is at most 0.3 % low,
    its peak current at most 1 % high (measured: 0.25 %, 0.6 %)."""
    spec = _spec(example)
    res = eng.evaluate(spec, bundled_catalog)
    built = build(spec, bundled_catalog, eng.resistance_factor(res, bundled_catalog))
    ind = np.asarray(bundled_catalog.motors.terminal_inductance)[built.motor_index]
    left = np.flatnonzero(built.valid & np.isfinite(ind) & (ind > 0.0) & (built.params.inductance == 0.0)
                          & (res.gear_ratio > 0))  # fmt: skip
    assert left.size > 10
    c = dataclasses.replace(built.params.take(left), inductance=ind[left])
    sol = inductance.solve(c, res.gear_ratio[left], res.rho[left], spec.move_time, spec.distance, spec)
    ok = sol.feasible
    assert ok.mean() > 0.9
    assert np.max(sol.voltage[ok] / res.voltage[left][ok]) < 1.003
    assert np.min(sol.peak_current[ok] / res.peak_current[left][ok]) > 0.99


def test_below_the_ratio_share_the_papers_ratio_costs_less_than_1e_4(bundled_catalog):  # noqa: F811
    """The stated bound of ``RATIO_SHARE``: the free gears whose ``L / R`` is just below it keep the paper's ratio;
    the least voltage with ``L`` over a fine scan of ratios is within 1e-4 of the voltage at that ratio.  At a fixed
    winding temperature, the datasheet's 25 degC (the scan's candidates are at one resistance; with a dwell the
    ratio is the least voltage at its own winding, which moves with the ratio: ``tests/test_warm_time.py``; at 100
    degC the worst of these costs 1.04e-4)."""
    spec = _spec("pick_and_place.toml", objective="rated", kinds=("gear",), winding_temperature=298.15)
    res = eng.evaluate(spec, bundled_catalog)
    c_all = _params(spec, res, bundled_catalog)
    share = c_all.inductance / (c_all.resistance * spec.move_time)
    near = np.flatnonzero(c_all.free & (share > 0.3 * inductance.RATIO_SHARE) & (share <= inductance.RATIO_SHARE)
                          & (res.gear_ratio > 0))  # fmt: skip
    assert near.size > 10
    scan = np.exp(np.linspace(-0.1, 0.1, 41))
    for j in near[:40]:
        g = res.gear_ratio[j] * scan
        g = g[(g >= spec.ratio_min) & (g <= spec.ratio_max)]
        c = c_all.take(np.full(g.size, j))
        op, ok = inductance.operating_point(c, g, np.zeros(g.size), spec.move_time, spec.distance, spec)
        assert ok.all()
        assert res.voltage_fraction[j] <= np.min(op["voltage_fraction"]) * (1.0 + 1e-4)


def test_the_flag_stays_where_the_move_is_not_solved_with_inductance(bundled_catalog):  # noqa: F811
    paper = eng.evaluate(_spec("disk_drive_seek.toml"), bundled_catalog)
    servo = eng.evaluate(_spec("disk_drive_seek.toml", drive_mode="servo", current_max=30.0), bundled_catalog)
    assert np.count_nonzero(servo.unchecked & INDUCTANCE_NEGLECTED) > 100  # the loaded engine neglects L
    # the paper engine solves them: the flag is left only where the two-switch move could not be solved
    assert np.count_nonzero(paper.unchecked & INDUCTANCE_NEGLECTED) < 0.05 * np.count_nonzero(
        servo.unchecked & INDUCTANCE_NEGLECTED
    )


def test_explain_draws_the_move_with_inductance(bundled_catalog):  # noqa: F811
    """Picture 1 of the disk drive's first pick: the move the engine solved with ``L`` (continuous current, rest at
    the distance, the engine's peak current), not the paper's path at the engine's voltage."""
    from motorsel.explain import explain

    ex = explain(EXAMPLES / "disk_drive_seek.toml", "Allied Motion", "HT01003-A00", bundled_catalog)
    mv, cand = ex.curves["move"], ex.candidate
    assert mv["second_switch_time"] is not None
    assert mv["position"][-1] == pytest.approx(_spec("disk_drive_seek.toml").distance, rel=1e-9)
    assert abs(mv["motor_speed"][-1]) <= 1e-9 * np.max(mv["motor_speed"])
    assert np.max(np.abs(mv["current"])) == pytest.approx(cand["peak_current"], rel=2e-3)  # sampled
    assert np.max(np.abs(np.diff(mv["current"]))) < 0.1 * cand["peak_current"]  # no plug jump
    assert ex.phases["second_switch_time"] == mv["second_switch_time"]


def test_the_fastest_free_gear_with_inductance_is_the_best_of_a_scan(bundled_catalog):  # noqa: F811
    """``--objective time``: the free gear's ratio is the one whose shortest move with ``L`` within every limit is
    shortest (a 61-ratio scan of the same shortest move, around it, is never shorter by more than 1e-4)."""
    spec = _spec("disk_drive_seek.toml", objective="time")
    res = eng.evaluate(spec, bundled_catalog)
    params = _params(spec, res, bundled_catalog)
    share = params.inductance / (params.resistance * spec.move_time)
    free = [j for j in res.order[:80] if res.coupling[j] == 0 and share[j] > inductance.RATIO_SHARE][:5]
    assert len(free) >= 3
    for j in free:
        g = res.gear_ratio[j] * np.exp(np.linspace(-0.3, 0.3, 61))
        g = g[(g >= spec.ratio_min) & (g <= spec.ratio_max)]
        c = params.take(np.full(g.size, j))
        t, ok = inductance.shortest_time(c, g, np.zeros(g.size), spec.distance, spec, np.full(g.size, 2e-3))
        assert ok.all()
        assert res.min_move_time[j] <= np.min(t) * (1.0 + 1e-4)


@pytest.mark.parametrize(("vendor", "part"), [
    ("maxon", "539487"),  # its gearheads: one was pick_and_place's candidate #7994 on this catalogue
    ("Allied Motion", "MF0150075_300V"),  # direct coupling, frameless
    ("Allied Motion", "MF0210025_300V"),
])  # fmt: skip
def test_a_longer_move_is_never_the_infeasible_one(bundled_catalog, vendor, part):  # noqa: F811
    """Feasibility is monotone in the move time: a candidate that makes the move in ``T`` makes it in any longer
    time.  These underdamped windings' moves beyond ``omega T`` ~ 200 were refused by the inductive solver (it
    followed at most 64 of the current's oscillations) and the engine fell back to the paper's move, whose plug
    current ``~2U/R`` broke the 10 A limit: 40 candidates of ``pick_and_place`` were feasible at its 0.2145 s,
    infeasible from 0.25 s to 0.40 s and feasible again beyond (the gearhead of ``maxon 539487``: its shortest
    move 0.214 s).  Now every move is solved with ``L`` (no "inductance L/R" flag) and none of the times fails."""
    from engine_helpers import motor_alone

    one = motor_alone(bundled_catalog, vendor, part)
    spec = _spec("pick_and_place.toml")
    feasible = []
    for t in (0.22, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.7, 1.0):
        res = eng.evaluate(dataclasses.replace(spec, move_time=t), one)
        solved = (one.motors.terminal_inductance[res.motor_index] > 0.0) & (res.gear_ratio > 0.0)
        assert solved.any()
        assert not np.any(res.unchecked[solved] & INDUCTANCE_NEGLECTED), t
        feasible.append(res.feasible)
    f = np.array(feasible)
    assert f.any()
    later_fails = np.flip(np.logical_or.accumulate(np.flip(~f, 0), 0), 0)
    assert not np.any(f[:-1] & later_fails[1:]), f.astype(int)
