"""A real axis's shortest move (``min_move_time``) against an independent integration of the axis's ODE.

``min_move_time`` is what the "time" objective ranks on and what the table's time column shows; it comes from a
bracketed search on the engine's own headroom (``motorsel.core.axis_checks._boundary``).  Here, for a sample of
the feasible candidates of the bundled catalogue on two axis examples, the move at each candidate's
``min_move_time`` (the engine's voltage scale and switch instant at that time) is integrated by
``tests/reference/axis_ode.py`` (DOP853, written from the equations), in every direction of the move:

* the integrated axis comes to rest at the distance in ``min_move_time`` (1e-6);
* no limit the integration measures is exceeded (supply voltage, peak current, peak speed, the gearhead's
  peak output torque, the nominal voltage of a motor without thermal data; the average dissipation from the
  integrated copper loss and the holding current), and the
  tightest of them is met exactly (1e-6) -- or, where a limit the ODE does not measure binds (the winding's
  rise, the gearhead's RMS torque), the engine's headroom on it is zero at that time;
* 1e-6 faster the candidate is infeasible (the search found the boundary, not merely a feasible time).

With a servo drive (``drive_mode = "servo"``: the current limit shapes the move) the integration follows the
drive law of ``tests/reference/servo_ode.py``; a candidate may then also end on its current limit's floor (no
voltage makes the move faster).  The winding is held at 90 degC (``winding_temperature``): the engine
searches the shortest move at the resistance of the move in ``T_s``, and a fixed winding keeps that resistance
when the move is solved again at ``min_move_time``.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from engine_helpers import on_sub_catalog
from reference.axis_ode import Axis, simulate
from reference.servo_ode import simulate as simulate_servo
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401

from motorsel.core import thermal
from motorsel.core.engine import evaluate
from motorsel.core.engine_axis import solved_moves
from motorsel.core.limits import MOVE_LIMIT_BITS
from motorsel.core.spec import CURRENT_LIMITED
from motorsel.move import parse_move_text
from motorsel.selection import evaluated_spec

EXAMPLES = Path(__file__).resolve().parents[1] / "data" / "examples"
WINDING = 363.15  # [K]
RTOL = 1e-6
SAMPLE = 8


def _move(name: str, drive: str):
    path = EXAMPLES / f"{name}.toml"
    move = evaluated_spec(parse_move_text(path.read_text(encoding="utf-8"), source=str(path)))
    return dataclasses.replace(move, winding_temperature=WINDING, drive_mode=drive)


def _axis(m, c, i: int) -> Axis:
    """Candidate ``i`` of a solved move's motor and chain as the reference integrator takes it (plain floats)."""
    f = [float(a[i]) for a in (m.stall_torque, m.no_load_speed, m.resistance, m.nominal_voltage, m.inertia, m.friction)]
    rows = [[float(x) for x in a[:, i]] for a in (c.ratio, c.efficiency, c.back_efficiency, c.inertia, c.torque,
                                                   c.viscous)]  # fmt: skip
    return Axis(*f, *rows)


@pytest.mark.parametrize(("name", "drive"), [("vertical_lift", "voltage"), ("ball_screw_axis", "voltage"),
                                           ("ball_screw_axis", "servo"), ("vertical_lift", "servo")])
def test_the_shortest_move_meets_a_limit_in_the_ode(name: str, drive: str, bundled_catalog) -> None:  # noqa: F811
    move = _move(name, drive)
    servo = drive == "servo"
    res = evaluate(move, bundled_catalog)
    feasible = res.order
    assert feasible.size >= SAMPLE
    picks = feasible[np.linspace(0, feasible.size - 1, SAMPLE).round().astype(int)]
    cat, sub = on_sub_catalog(move, res, bundled_catalog, picks)
    factor = thermal.resistance_at(1.0, WINDING)
    met_in_ode = 0
    for j, js in zip(picks, sub, strict=True):
        t_min = float(res.min_move_time[j])
        assert math.isfinite(t_min) and 0.0 < t_min < move.move_time
        at = dataclasses.replace(move, move_time=t_min)
        r = evaluate(at, cat)
        assert r.feasible[js], (j, r.reasons[js])
        faster = evaluate(dataclasses.replace(move, move_time=t_min * (1.0 - RTOL)), cat)
        assert faster.reasons[js] & MOVE_LIMIT_BITS, j
        ok, moves = solved_moves(at, cat, r.gear_ratio, r.rho, np.full(r.gear_ratio.size, factor))
        i = int(np.searchsorted(ok, js))
        assert ok[i] == js
        ratios = {"voltage": 0.0, "current": 0.0, "speed": 0.0, "gear torque": 0.0}
        copper = 0.0
        for sm in moves.values():
            k, t1 = float(sm.result.k[i]), float(sm.result.switch_time[i])
            ax = _axis(sm.motor, sm.chain, i)
            if servo:  # the drive law: the current clamped at the limit, the voltage at +-k V_n elsewhere
                sim = simulate_servo(ax, k, move.current_max, t1, 3.0 * t_min)
            else:
                sim = simulate(ax, k, t1, 3.0 * t_min)
            assert sim.stop_time == pytest.approx(t_min, rel=RTOL)
            assert sim.distance == pytest.approx(move.distance, rel=RTOL)
            ratios["voltage"] = max(ratios["voltage"], k * float(sm.motor.nominal_voltage[i]) / r.voltage_limit[js])
            if not servo:  # (a servo drive runs at its current limit: not a check)
                ratios["current"] = max(ratios["current"], sim.peak_current / r.current_limit[js])
            ratios["speed"] = max(ratios["speed"], sim.peak_speed / r.speed_limit[js])
            if np.isfinite(r.torque_limit[js]):
                ratios["gear torque"] = max(ratios["gear torque"], sim.peak_stage_torque[0] / r.torque_limit[js])
            copper += sim.copper_loss
        dirs = len(moves)
        dwell = move.dwell or 0.0
        holding = sum(float(sm.result.holding_current[i]) ** 2 for sm in moves.values())
        r_w = float(moves[next(iter(moves))].motor.resistance[i])
        heat = (copper + holding * r_w * dwell) / (dirs * (t_min + dwell))
        if not np.isfinite(r.winding_rise_limit[js]):  # no thermal data: the nominal voltage is the limit
            ratios["nominal voltage"] = max(float(sm.result.k[i]) for sm in moves.values()) / (1.0 + r.rho[js])
        if np.isfinite(r.dissipation_limit[js]):
            ratios["dissipation"] = heat / r.dissipation_limit[js]
        worst = max(ratios.values())
        assert worst <= 1.0 + RTOL, (j, ratios)
        if worst == pytest.approx(1.0, rel=RTOL):
            met_in_ode += 1
        else:  # a limit the integration does not measure binds: the winding's rise or the gearhead's RMS torque,
            # or a servo drive's current limit cannot go faster at any voltage (its move at the limit throughout)
            rise = 1.0 - r.winding_temperature_rise[js] / r.winding_rise_limit[js]
            rms = 1.0 - r.gearhead_rms_torque[js] / r.gearhead_continuous_limit[js]
            at_floor = servo and bool(faster.reasons[js] & CURRENT_LIMITED)
            assert at_floor or min(rise, rms) == pytest.approx(0.0, abs=RTOL), (j, ratios, rise, rms)
    assert met_in_ode >= SAMPLE // 2  # most shortest moves end on a limit the integration measures
