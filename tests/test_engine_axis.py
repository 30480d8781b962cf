"""The real-axis engine (``MoveSpec.axis``): reduction to the paper's engine, and the independent ODE.

* Reduction: a rotary axis with no load force and no loss is the paper's move: every output equals the paper
  engine's (fixed ratios: the solver's closed forms; the free gear: its searched ratio, the paper's optimum
  to 1e-9 for every objective); the gearhead torque is the torque actually transmitted, ``(1 - eta)``
  of the paper's upper bound.
* ODE: for axes with gravity, friction, gear and mechanism losses, going up and down, the piecewise ODE of
  ``tests/reference/axis_ode.py`` (written from the equations, regimes from the sign of the power) driven
  at the engine's voltage, with its own switch instant found by root-finding to land at the distance, stops
  in exactly ``T_s`` and draws the engine's peak current.
"""

from __future__ import annotations

import csv
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from engine_helpers import MAXON_ROWS, make_catalog
from reference.axis_ode import Axis, simulate
from scipy.optimize import brentq

from motorsel.core.engine import (
    GEARHEAD_TORQUE,
    MOTOR_FRICTION,
    AxisSpec,
    MoveSpec,
    evaluate,
)
from motorsel.core.load import coulomb_friction, gravity_force, load_forces

REPO = Path(__file__).resolve().parents[1]


def _no_load_currents() -> dict[str, float]:
    """maxon's printed no-load current [A] of each part (``catalogs/maxon_web_2019_ekrimsk.csv``, mA)."""
    with open(REPO / "catalogs" / "maxon_web_2019_ekrimsk.csv", encoding="utf-8", errors="replace") as fh:
        rows = csv.reader(fh)
        header = next(rows)
        col = header.index("No load current [mA]")
        return {r[1]: float(r[col]) * 1e-3 for r in rows if len(r) > col and r[col]}


I0 = _no_load_currents()
ROWS = [{**r, "no_load_current": I0[r["part_number"]]} for r in MAXON_ROWS]
PAIRS = (
    {"motor_index": 0, "ratio": 3.5, "inertia": 9.1e-7, "efficiency": 0.9, "max_intermittent_torque": 20.0},
    {"motor_index": 0, "ratio": 12.0, "inertia": 5.0e-7, "efficiency": 0.81, "max_intermittent_torque": 20.0},
    {"motor_index": 2, "ratio": 4.0, "inertia": 1.0e-5, "efficiency": 0.9, "max_intermittent_torque": 60.0},
)
CAT = make_catalog(ROWS, PAIRS)
PICK = MoveSpec(load_inertia=1.2e-4, distance=math.pi / 2, move_time=0.06, voltage_max=48.0, current_max=10.0,
                dwell=0.14, ambient=313.15)  # fmt: skip


@pytest.mark.parametrize("rho", [0.0, 0.7])
def test_no_load_no_loss_is_the_papers_move(rho: float) -> None:
    paper = dataclasses.replace(PICK, series_resistance="rho", series_value=rho)
    a = evaluate(paper, CAT)
    b = evaluate(dataclasses.replace(paper, axis=AxisSpec(gear_losses=False)), CAT)
    fixed = a.coupling != 0
    for name in ("voltage", "voltage_fraction", "peak_current", "peak_speed", "motor_dissipation_avg",
                 "input_power_peak", "input_power_avg", "winding_temperature_rise", "eta", "psi_m"):  # fmt: skip
        x, y = getattr(a, name)[fixed], getattr(b, name)[fixed]
        assert y == pytest.approx(x, rel=1e-11), name
    # the gearhead torque is what the gear transmits, in both engines
    assert b.peak_torque[fixed] == pytest.approx(a.peak_torque[fixed], rel=1e-11)
    ok = a.feasible & fixed
    assert b.min_move_time[ok] == pytest.approx(a.min_move_time[ok], rel=1e-8)
    # the free gear's ratio: the least voltage (Newton on its slope from the scan, or the safeguarded search; both
    # place it to ~2e-11 in ln G). At a given winding the voltage is flat there (the fixed-temperature case below:
    # 4e-16); here the winding's temperature follows the cycle's heat, which is not flat in the ratio, so the
    # voltage moves with the ratio at first order: 1.0e-12 with a ratio 1.6e-11 from the paper's
    free = a.coupling == 0
    assert b.gear_ratio[free] == pytest.approx(a.gear_ratio[free], rel=1e-9)
    assert b.voltage[free] == pytest.approx(a.voltage[free], rel=1e-11)
    hot = {"winding_temperature": 373.15}
    a_t = evaluate(dataclasses.replace(paper, **hot), CAT)
    b_t = evaluate(dataclasses.replace(paper, axis=AxisSpec(gear_losses=False), **hot), CAT)
    assert b_t.gear_ratio[free] == pytest.approx(a_t.gear_ratio[free], rel=1e-9)
    assert b_t.voltage[free] == pytest.approx(a_t.voltage[free], rel=1e-14)
    gh = np.flatnonzero(fixed)
    assert np.array_equal(a.reasons[gh] & ~np.uint32(GEARHEAD_TORQUE), b.reasons[gh] & ~np.uint32(GEARHEAD_TORQUE))


def _axis(res, cat, j: int, move: MoveSpec, direction: str) -> Axis:
    """The candidate's axis for the ODE, from the datasheet values (not from the engine's arrays)."""
    ax = move.axis
    mi, pi = int(res.motor_index[j]), int(res.pair_index[j])
    m = cat.motors
    v_n, n0, q0, r_m = (float(a[mi]) for a in (m.nominal_voltage, m.no_load_speed, m.stall_torque,
                                               m.terminal_resistance))  # fmt: skip
    k_t = q0 * r_m / v_n
    inertia = float(m.rotor_inertia[mi]) + (float(cat.pairs.inertia[pi]) if pi >= 0 else 0.0)
    eff = float(cat.pairs.efficiency[pi]) if pi >= 0 else 1.0
    f = load_forces(direction, ax.gravity, ax.friction, ax.force, ax.viscous)
    return Axis(
        stall_torque=q0, no_load_speed=n0, resistance=r_m, nominal_voltage=v_n, motor_inertia=inertia,
        motor_friction=k_t * float(m.no_load_current[mi]),
        ratio=[float(res.gear_ratio[j]), 1.0 / ax.r_eff],
        efficiency=[eff, ax.mechanism_efficiency],
        back_efficiency=[eff, ax.mechanism_back_efficiency],
        inertia=[ax.mechanism_inertia, ax.mass],
        torque=[0.0, float(f.constant)],
        viscous=[0.0, float(f.viscous)],
    )  # fmt: skip


@pytest.mark.parametrize("objective", ["rated", "peak", "average"])
@pytest.mark.parametrize("rho", [0.0, 0.7])
def test_free_gear_is_the_papers_optimum_to_1e_9(objective: str, rho: float) -> None:
    """Issue 9: with no load and no loss the loaded optimum reduces to the paper's eta_opt to 1e-9 (the paper
    engine's ratio is its closed-form optimum, ``optimum.optimal_eta``)."""
    paper = dataclasses.replace(PICK, series_resistance="rho", series_value=rho, objective=objective)
    a = evaluate(paper, CAT)
    b = evaluate(dataclasses.replace(paper, axis=AxisSpec(gear_losses=False)), CAT)
    free = a.coupling == 0
    assert free.sum() == len(CAT.motors)
    assert b.eta[free] == pytest.approx(a.eta[free], rel=1e-9)
    assert b.gear_ratio[free] == pytest.approx(a.gear_ratio[free], rel=1e-9)


LEAD = 0.01 / (2.0 * math.pi)  # a 10 mm lead [m/rad]
AXES = {
    "horizontal ball screw": AxisSpec(mechanism="ball_screw", r_eff=LEAD, mass=2.2, mechanism_inertia=5e-6,
                                      mechanism_efficiency=0.9, mechanism_back_efficiency=0.9,
                                      friction=float(coulomb_friction(0.05, 2.2, 0.0)), force=15.0),
    "vertical lift up": AxisSpec(mechanism="ball_screw", r_eff=LEAD / 2, mass=3.0, mechanism_inertia=2e-6,
                                 mechanism_efficiency=0.9, mechanism_back_efficiency=0.8,
                                 gravity=float(gravity_force(3.0, math.pi / 2)), direction="up"),
    "vertical lift down": AxisSpec(mechanism="ball_screw", r_eff=LEAD / 2, mass=3.0, mechanism_inertia=2e-6,
                                   mechanism_efficiency=0.9, mechanism_back_efficiency=0.8,
                                   gravity=float(gravity_force(3.0, math.pi / 2)), direction="down"),
    "belt, viscous": AxisSpec(mechanism="belt", r_eff=0.02, mass=1.5, mechanism_inertia=4e-5,
                              mechanism_efficiency=0.95, mechanism_back_efficiency=0.95, viscous=2.0,
                              friction=float(coulomb_friction(0.1, 1.5, 0.0))),
}  # fmt: skip


@pytest.mark.parametrize("name", list(AXES))
def test_ode_lands_at_the_distance_in_the_move_time(name: str) -> None:
    ax = AXES[name]
    move = MoveSpec(load_inertia=0.0, distance=0.2, move_time=0.4, voltage_max=48.0, axis=ax,
                    kinds=("gear", "gearhead"))  # fmt: skip
    res = evaluate(move, CAT)
    checked = 0
    for j in range(len(res)):
        if res.reasons[j] & 0b1 or res.voltage[j] <= 0:
            continue
        sys = _axis(res, CAT, j, move, ax.direction)
        k = float(res.voltage[j]) / sys.nominal_voltage

        def miss(t_sw: float, sys: Axis = sys, k: float = k) -> float:
            return simulate(sys, k, t_sw, 2.0 * move.move_time).distance - move.distance

        t_sw = brentq(miss, 1e-4 * move.move_time, move.move_time, xtol=1e-15, rtol=1e-13)
        sim = simulate(sys, k, t_sw, 2.0 * move.move_time)
        assert sim.stop_time == pytest.approx(move.move_time, rel=1e-6)
        assert sim.peak_current == pytest.approx(float(res.peak_current[j]), rel=1e-6)
        assert sim.peak_speed == pytest.approx(float(res.peak_speed[j]), rel=1e-6)
        assert max(sim.peak_stage_torque[0], 0) == pytest.approx(float(res.peak_torque[j]), rel=1e-6)
        checked += 1
    assert checked >= 4
    assert not np.any(res.unchecked & MOTOR_FRICTION)  # every row carries maxon's no-load current


def test_fit_is_the_rated_power_over_the_free_gears() -> None:
    """With a load torque, ``fit`` is the rated power a coupling needs over what its motor needs on the free
    gear (the loaded optimum): 1 for the free gear, >= 1 for any ratio inside the free gear's range."""
    move = dataclasses.replace(PICK, axis=AxisSpec(gravity=0.3, friction=0.02), ratio_min=1.0, ratio_max=300.0)
    res = evaluate(move, CAT)
    assert np.all(res.fit[res.coupling == 0] == 1.0)
    fixed = res.coupling != 0
    assert np.all(res.fit[fixed] >= 1.0 - 1e-9)
    assert np.any(res.fit[fixed] > 1.01)
