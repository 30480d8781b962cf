"""``explain`` for a real axis: the engine's candidate, its loaded move against an independent ODE integration
and hand formulas, the pictures and their data, and the paper's output left as it was.

The axis: the maxon RE 40 (148867) of the small test catalogue, with its printed no-load current (137 mA,
``catalogs/maxon_web_2019_ekrimsk.csv``), on an ideal gear, the GP 42 C 3.5:1 (203113) or direct, driving a
10 mm-lead ball screw that lifts 5 kg up a 60° incline with 5 % friction and lowers it again.
"""

from __future__ import annotations

import dataclasses
import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from reference.axis_ode import Axis, simulate, state
from scipy.integrate import solve_ivp
from selection_helpers import MOVE_TOML, small_catalog

from motorsel.explain import Coupling, explain
from motorsel.move import parse_move_text
from motorsel.selection import rank

G0 = 9.80665
MASS, LEAD, MU, INCLINE, ETA_SCREW, J_SCREW = 5.0, 0.01, 0.05, math.radians(60.0), 0.9, 5e-6
I0_148867 = 0.137  # A, maxon_web_2019_ekrimsk.csv "No load current [mA]" of 148867

AXIS_TOML = """\
[load]
mass      = "5 kg"
distance  = "100 mm"
time      = "0.3 s"
incline   = "60 deg"
friction  = 0.05
direction = "both"

[mechanism]
kind       = "ball_screw"
lead       = "10 mm"
efficiency = 0.9
inertia    = "0.05 kg*cm^2"

[coupling]
kinds = ["gear", "gearhead", "direct"]
ratio = [1, 20]

[drive]
voltage_max = "48 V"
current_max = "20 A"

[duty]
dwell = "0.3 s"
"""

COUPLINGS = {
    "gear": Coupling(),
    "gearhead": Coupling("gearhead", gearhead_vendor="maxon", gearhead_part_number="203113"),
    "direct": Coupling("direct"),
}


@pytest.fixture(scope="module")
def catalog():
    cat = small_catalog()
    i0 = np.full(len(cat.motors), np.nan)
    i0[list(cat.motors.part_number).index("148867")] = I0_148867
    return dataclasses.replace(cat, motors=dataclasses.replace(cat.motors, no_load_current=i0))


@pytest.fixture(scope="module")
def request_():
    return parse_move_text(AXIS_TOML, source="axis.toml")


@pytest.fixture(scope="module")
def explained(catalog, request_):
    return {k: explain(request_, "maxon", "148867", catalog, coupling=c) for k, c in COUPLINGS.items()}


def _forces(direction: str) -> tuple[float, float]:
    """(constant force against the motion, static load at rest) at the load [N], from the move file by hand."""
    g = MASS * G0 * math.sin(INCLINE)
    fr = MU * MASS * G0 * math.cos(INCLINE)
    return (g + fr, g) if direction == "up" else (-g + fr, -g)


def _hand_axis(catalog, ex, direction: str) -> Axis:
    """The candidate as the reference ODE's plain floats, written from the datasheet and the move file."""
    m = catalog.motors
    j = list(m.part_number).index("148867")
    v, q, r, n0 = (float(a[j]) for a in (m.nominal_voltage, m.stall_torque, m.terminal_resistance, m.no_load_speed))
    gh = ex.motor["gearhead"]
    j0 = float(m.rotor_inertia[j]) + (gh["inertia"] if gh else 0.0)
    eg = gh["efficiency"] if gh else 1.0
    ratio = [ex.candidate["gear_ratio"], 2.0 * math.pi / LEAD]
    # the winding at the resistance the engine says it solved the move at (warm: this cycle has a dwell); the
    # datasheet's k_t = Q R_25 / V_n and k_e = V_n / N_0 stay
    r_w = ex.candidate["winding_resistance"]
    assert r_w > 1.01 * r
    return Axis(q * r / r_w, n0, r_w, v, j0, q * r / v * I0_148867, ratio, [eg, ETA_SCREW], [eg, ETA_SCREW],
                [J_SCREW, MASS], [0.0, _forces(direction)[0]], [0.0, 0.0])  # fmt: skip


# ---- the engine's candidate ------------------------------------------------------------------------------------


def test_candidate_is_ranks_candidate(explained, catalog, request_) -> None:
    rr = rank(request_, catalog, include_infeasible=True, top=0)
    for kind, ex in explained.items():
        i = next(j for j in range(len(rr.engine)) if rr.candidate(j)["part_number"] == "148867"
                 and rr.candidate(j)["coupling"] == kind
                 and rr.candidate(j)["gearhead_part_number"] in (None, "203113"))  # fmt: skip
        theirs = rr.candidate(i)
        for key in ("gear_ratio", "voltage", "peak_current", "peak_speed", "min_move_time", "margin", "load_torque",
                    "inertia_ratio", "peak_force", "peak_linear_speed", "holding_current", "load_share", "up",
                    "down"):  # fmt: skip
            assert ex.candidate[key] == theirs[key], (kind, key)
        # fit: the rated power over the motor's on its free gear (explain's one candidate has no free gear: it fell
        # back to the paper's unloaded psi ratio, 1.04-3.5x rank's on the bundled axes)
        assert ex.candidate["fit"] == pytest.approx(theirs["fit"], rel=1e-12), kind
        assert ex.candidate["rank"] == theirs["rank"]
        # the moves drawn are the engine's: each direction's voltage and peak current
        for d in ("up", "down"):
            assert ex.phases[d]["voltage"] == theirs[d]["voltage"]
            assert ex.phases[d]["peak_current"] == theirs[d]["peak_current"]
    assert explained["gear"].candidate["fit"] == pytest.approx(1.0, rel=1e-12)  # the free gear against itself


# ---- the loaded move against the ODE and hand formulas --------------------------------------------------------


@pytest.mark.parametrize("kind", list(COUPLINGS))
@pytest.mark.parametrize("direction", ["up", "down"])
def test_move_curves_are_the_integrated_ode(explained, catalog, kind, direction) -> None:
    ex = explained[kind]
    ax = _hand_axis(catalog, ex, direction)
    ph = ex.phases[direction]
    mv = ex.curves["move"]["directions"][direction]
    k, t_sw, ts = ph["voltage"] / ax.nominal_voltage, ph["switch_time"], 0.3
    # the reference, with the engine's voltage and switch instant, stops at the distance in T_s
    sim = simulate(ax, k, t_sw, 3.0 * ts)
    assert sim.stop_time == pytest.approx(ts, rel=1e-7)
    assert sim.distance == pytest.approx(0.1, rel=1e-7)
    # and passes through the sampled curves
    u = k * ax.nominal_voltage

    def rhs(uu):
        return lambda _t, y: [y[1], state(ax, uu, max(y[1], 0.0))[0]]

    acc = solve_ivp(rhs(u), (0.0, t_sw), [0.0, 0.0], method="DOP853", rtol=1e-11, atol=1e-12, dense_output=True)
    brk = solve_ivp(rhs(-u), (t_sw, ts), acc.y[:, -1], method="DOP853", rtol=1e-11, atol=1e-12, dense_output=True)
    t, braking = mv["time"], mv["braking"]
    y = np.where(braking, brk.sol(np.maximum(t, t_sw)), acc.sol(np.minimum(t, t_sw)))
    per_load = ax.ratio[0] * ax.ratio[1]
    assert np.max(np.abs(y[1] - mv["motor_speed"])) < 1e-7 * ph["peak_motor_speed"]
    assert np.max(np.abs(y[1] / per_load - mv["load_speed"])) < 1e-7 * ph["peak_load_speed"]
    assert np.max(np.abs(y[0] / per_load - mv["position"])) < 1e-7 * 0.1
    i_ode = (np.where(braking, -u, u) - ax.nominal_voltage / ax.no_load_speed * y[1]) / ax.resistance
    assert np.max(np.abs(i_ode - mv["current"])) < 1e-7 * ph["peak_current"]


@pytest.mark.parametrize("kind", list(COUPLINGS))
def test_move_ends_at_rest_at_the_distance(explained, kind) -> None:
    ex = explained[kind]
    for d, mv in ex.curves["move"]["directions"].items():
        assert mv["time"][0] == 0.0 and mv["time"][-1] == pytest.approx(0.3, rel=1e-12)
        peak = ex.phases[d]["peak_load_speed"]
        assert mv["load_speed"][0] == 0.0 and abs(mv["load_speed"][-1]) < 1e-10 * peak
        assert mv["position"][-1] == pytest.approx(0.1, rel=1e-10)
        assert np.trapezoid(mv["load_speed"], mv["time"]) == pytest.approx(0.1, rel=1e-4)
        ph = ex.phases[d]
        assert ph["accelerate"]["distance"] + ph["brake"]["distance"] == pytest.approx(0.1, rel=1e-10)
        assert np.max(mv["load_speed"]) == pytest.approx(peak, rel=1e-12)
        # the motor's torque is what accelerates plus what goes to the load, sampled and on average
        np.testing.assert_allclose(mv["inertia_torque"] + mv["load_torque"], mv["torque"], rtol=1e-12, atol=1e-15)
        for name in ("accelerate", "brake"):
            p = ph[name]
            assert p["inertia_torque"] + p["load_torque"] == pytest.approx(p["torque"], rel=1e-12)
    # lifting needs more than lowering, and lowering returns energy (the weight drives the motor)
    up, down = ex.phases["up"], ex.phases["down"]
    assert up["voltage"] > down["voltage"]
    assert up["energy_returned"] == 0.0 and down["energy_returned"] > 0.0


@pytest.mark.parametrize("kind", list(COUPLINGS))
def test_load_line_and_holding_point_are_the_hand_formulas(explained, catalog, kind) -> None:
    ex = explained[kind]
    gh = ex.motor["gearhead"]
    eg = gh["efficiency"] if gh else 1.0
    g = ex.candidate["gear_ratio"]
    r_eff = LEAD / (2.0 * math.pi)
    m = catalog.motors
    j = list(m.part_number).index("148867")
    t_f = float(m.stall_torque[j] * m.terminal_resistance[j] / m.nominal_voltage[j]) * I0_148867
    for d in ("up", "down"):
        st = ex.curves["speed_torque"]["directions"][d]
        force, hold = _forces(d)
        # the running torque at the motor: the force through the screw and gear, forward lifting and back-driven
        # lowering (the weight drives the chain), plus the motor's friction; no damping, so the same at any speed
        forward = force * r_eff / (ETA_SCREW * eg * g)
        want = (forward if force >= 0 else force * r_eff * ETA_SCREW * eg / g) + t_f
        np.testing.assert_allclose(st["load_line_torque"], want, rtol=1e-12)
        # holding at rest: gravity less static friction, back-driving the chain, less the motor's friction;
        # signed along the move (after the move down the motor holds the load up: against the move)
        net = abs(hold) - MU * MASS * G0 * math.cos(INCLINE)
        t_hold = max(net * r_eff * ETA_SCREW * eg / g - t_f, 0.0)
        assert st["holding_torque"] == pytest.approx(math.copysign(t_hold, hold), rel=1e-12)
        # the motor's line at the operating voltage: stall torque k Q_mo, zero torque at k N_m_inf
        k = ex.phases[d]["voltage_scale"]
        # (Q_mo of the warm winding the move was solved at: Q_25 R_25 / R)
        q = float(m.stall_torque[j]) * float(m.terminal_resistance[j]) / ex.candidate["winding_resistance"]
        n0 = float(m.no_load_speed[j])
        assert st["line_torque_forward"][0] == pytest.approx(k * q, rel=1e-12)
        np.testing.assert_allclose(st["line_torque_forward"], k * q * (1.0 - st["line_speed"] / (k * n0)), rtol=1e-9,
                                   atol=1e-12 * q)  # fmt: skip
    assert ex.curves["speed_torque"]["frame_sign"] == {"up": 1.0, "down": -1.0}


def test_axis_numbers_in_the_axis_units(explained, catalog) -> None:
    ex = explained["gearhead"]
    ax = ex.axis
    assert ax["units"] == {"position": "m", "speed": "m/s", "force": "N"}
    assert ax["motor_per_load"] == pytest.approx(3.5 * 2.0 * math.pi / LEAD, rel=1e-12)
    # reflected inertia: (mass r_eff^2 + screw) / G^2; inertia ratio over rotor + gearhead input
    r_eff = LEAD / (2.0 * math.pi)
    refl = (MASS * r_eff**2 + J_SCREW) / 3.5**2
    assert ax["reflected_inertia"] == pytest.approx(refl, rel=1e-12)
    assert ax["inertia_ratio"] == pytest.approx(refl / (142e-7 + 1.4e-6), rel=1e-12)
    assert ax["average_speed"] == pytest.approx(0.1 / 0.3, rel=1e-15)
    assert ex.phases["up"]["load_force"] == pytest.approx(_forces("up")[0], rel=1e-12)
    assert ex.phases["down"]["load_force"] == pytest.approx(_forces("down")[0], rel=1e-12)
    assert ex.general == {} and ex.direct == {}
    data = json.loads(json.dumps(ex.to_json_dict()))
    assert set(data["curves"]) == {"move", "speed_torque"}
    assert set(data["curves"]["move"]["directions"]) == {"up", "down"}
    assert data["axis"]["load_torque"] == ex.candidate["load_torque"]
    assert set(data["phases"]["up"]["accelerate"]) == {"duration", "angle", "distance", "torque", "inertia_torque",
                                                       "load_torque"}  # fmt: skip
    assert any(f["field"] == "no_load_current" for f in data["motor"]["fields"])
    # the nominal current sets the continuous rating (the heat limit): shown with the value the engine takes
    shown = {f["field"]: f for f in data["motor"]["fields"]}
    i_n = float(catalog.motors.nominal_current[list(catalog.motors.part_number).index("148867")])
    assert shown["nominal_current"]["used_for"].startswith("thermal limit")
    assert math.isfinite(i_n) and shown["nominal_current"]["value"] == i_n


# ---- pictures -----------------------------------------------------------------------------------------------------


def test_three_pictures_written_and_valid(explained, tmp_path: Path) -> None:
    from motorsel.plots.explain_figs import plot_explanation

    files = plot_explanation(explained["gearhead"], tmp_path / "figs")
    names = ("move", "speed_torque", "utilisation")
    assert [f.name for f in files] == [f"explain_{n}_{s}.{x}" for n, s in enumerate(names, 1) for x in ("png", "svg")]
    for f in files:
        data = f.read_bytes()
        assert len(data) > 10_000
        if f.suffix == ".png":
            assert data[:8] == b"\x89PNG\r\n\x1a\n"
        else:
            assert ET.fromstring(data).tag.endswith("svg")


def test_figure_lines_are_the_json_curves(explained) -> None:
    from motorsel.plots.explain_axis_figs import FIGURES

    ex = explained["gear"]
    curves = json.loads(json.dumps(ex.to_json_dict()))["curves"]
    rpm = 60.0 / (2.0 * math.pi)
    fig = FIGURES["move"](ex)
    drawn = {ln.get_gid(): ln for a in fig.axes for ln in a.get_lines() if ln.get_gid()}
    for d in ("up", "down"):
        c = curves["move"]["directions"][d]
        for gid, key, scale in (("load_speed", "load_speed", 1.0), ("position", "position", 1e3),
                                ("torque", "torque", 1e3), ("load_torque", "load_torque", 1e3),
                                ("supply_power", "supply_power", 1.0)):  # fmt: skip
            ln = drawn[f"{gid}:{d}"]
            np.testing.assert_allclose(ln.get_xdata(), np.asarray(c["time"]) * 1e3, rtol=1e-15)
            np.testing.assert_allclose(ln.get_ydata(), np.asarray(c[key]) * scale, rtol=1e-15)
    fig = FIGURES["speed_torque"](ex)
    drawn = {ln.get_gid(): ln for ln in fig.axes[0].get_lines() if ln.get_gid()}
    for d, s in (("up", 1.0), ("down", -1.0)):  # the move down drawn negated, in the frame of the move up
        c = curves["speed_torque"]["directions"][d]
        for gid, xk, yk in (("path", "path_torque", "path_speed"), ("load_line", "load_line_torque", "line_speed")):
            np.testing.assert_allclose(drawn[f"{gid}:{d}"].get_xdata(), s * np.asarray(c[xk]) * 1e3, rtol=1e-15)
            np.testing.assert_allclose(drawn[f"{gid}:{d}"].get_ydata(), s * np.asarray(c[yk]) * rpm, rtol=1e-15)


# ---- the paper's explain is unchanged, errors --------------------------------------------------------------------


def test_paper_explanation_has_no_axis_part() -> None:
    ex = explain(parse_move_text(MOVE_TOML, source="move.toml"), "maxon", "148867", small_catalog())
    data = ex.to_json_dict()
    assert "axis" not in data and ex.axis == {}
    assert set(data["curves"]) == {"move", "speed_torque", "ratio_sweep", "series_sweep", "fig3"}


def test_auto_series_resistance_draws_the_move_at_ranks_resistor(catalog) -> None:
    # an 8 A drive: the motor needs a series resistor to keep its peak current (rho = 13)
    text = AXIS_TOML.replace('current_max = "20 A"', 'current_max = "8 A"\nseries_resistance = "auto"')
    req = parse_move_text(text, source="auto.toml")
    ex = explain(req, "maxon", "148867", catalog)
    rr = rank(req, catalog, include_infeasible=True, top=0)
    i = next(j for j in range(len(rr.engine)) if rr.candidate(j)["part_number"] == "148867"
             and rr.candidate(j)["coupling"] == ex.candidate["coupling"]
             and rr.candidate(j)["gearhead_part_number"] == ex.candidate["gearhead_part_number"])  # fmt: skip
    theirs = rr.candidate(i)
    assert theirs["rho"] > 0.0 and ex.candidate["rho"] == theirs["rho"]
    for d in ("up", "down"):  # the move drawn is at that resistor: the engine's voltage and current
        assert ex.phases[d]["voltage"] == theirs[d]["voltage"]
        assert ex.phases[d]["peak_current"] == theirs[d]["peak_current"]
        assert ex.phases[d]["peak_current"] <= 8.0 * (1.0 + 1e-9)


def test_a_jammed_axis_is_explained_without_a_move(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A self-locking lead screw overrun while lowering 400 kg: the solver has no motion (JAM); explain says so,
    shows the verdict and draws nothing instead of a move of zeros."""
    from motorsel.plots.explain_figs import plot_explanation

    text = """\
[load]
mass = "400 kg"
distance = "50 mm"
time = "0.2 s"
incline = "90 deg"
direction = "down"
[mechanism]
kind = "lead_screw"
lead = "2 mm"
inertia = "0.01 kg*cm^2"
efficiency = 0.3
back_efficiency = -0.8
[drive]
voltage_max = "48 V"
"""
    ex = explain(parse_move_text(text, source="jam.toml"), "maxon", "148867", small_catalog(),
                 coupling=Coupling("direct"))  # fmt: skip
    assert ex.candidate["reasons"] == ["a self-locking mechanism would be overrun while braking: the axis jams"]
    assert ex.phases == {} and ex.curves == {}
    assert "There is no move down to show: a self-locking stage would be overrun: the axis jams." in ex.notes
    assert plot_explanation(ex, tmp_path / "figs") == []
    json.dumps(ex.to_json_dict())
    from motorsel.cli.explain import render

    render(ex)
    out = capsys.readouterr().out
    assert "Verdict: not feasible: a self-locking mechanism would be overrun while braking" in out
    assert "There is no move down to show" in out and "The move" not in out
