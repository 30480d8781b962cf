"""``explain`` of a duty cycle (``[[cycle]]``): the numbers are the ranking's, the moves laid end to end end at
rest at their distances, the winding's periodic steady state peaks at the engine's peak, and the CLI's text,
JSON and pictures (bundled catalogue).

Two cycles, each explained for its ranking's first candidate: a belt pick-and-place (300 mm out with a 2.5 kg
payload, rest, back empty, rest: no energy returned, a bus capacitance that takes it all) and a vertical ball
screw (up loaded, rest holding, down, rest holding: lowering returns energy, no capacitance, so the shunt
dumps it).  Each file's ``[filter]`` keeps the ranking small (the explained candidate is in it).
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401
from typer.testing import CliRunner

from motorsel.cli import app
from motorsel.explain import Coupling, explain
from motorsel.move import parse_move_text
from motorsel.rank_keys import CYCLE_MOVE_KEYS
from motorsel.selection import rank

REPO = Path(__file__).resolve().parents[1]

BELT = """\
# pick and place: out with the payload, rest, back empty, rest
[mechanism]
kind = "belt"
pulley_diameter = "40 mm"
efficiency = 0.9
inertia = "0.3 kg*cm^2"

[load]
mass = "2.0 kg"
friction = 0.05

[[cycle]]
move = { distance = "300 mm", time = "0.4 s", mass = "2.5 kg" }
[[cycle]]
dwell = "0.1 s"
[[cycle]]
move = { distance = "-300 mm", time = "0.3 s" }
[[cycle]]
dwell = "0.3 s"

[drive]
voltage_max = "48 V"
current_max = "10 A"
bus_capacitance = "1000 uF"
bus_voltage_max = "56 V"

[filter]
vendor = ["maxon"]
kind = ["bldc"]
"""

LIFT = """\
# vertical lift: up loaded, rest holding, down, rest holding
[load]
mass      = "3 kg"
incline   = "90 deg"

[mechanism]
kind        = "ball_screw"
lead        = "5 mm"
efficiency  = 0.9
inertia     = "0.02 kg*cm^2"
moving_mass = "0.3 kg"

[coupling]
kinds = ["gearhead", "direct"]
ratio = [1, 20]

[drive]
voltage_max = "48 V"
current_max = "10 A"

[duty]
ambient = "40 degC"

[filter]
vendor = ["maxon"]
kind = ["dc"]
max_mass = "0.3 kg"

[[cycle]]
move = { distance = "150 mm", time = "0.5 s" }
[[cycle]]
dwell = "0.5 s"
[[cycle]]
move = { distance = "-150 mm", time = "0.5 s" }
[[cycle]]
dwell = "0.5 s"
"""

CYCLES = {"belt": BELT, "lift": LIFT}
runner = CliRunner()


def _first(r) -> tuple[int, dict]:
    """The ranking's first candidate: its engine index and record."""
    i = int(r.indices()[0])
    return i, r.candidate(i)


def _coupling(c: dict) -> Coupling:
    if c["coupling"] == "gearhead":
        return Coupling("gearhead", gearhead_vendor=c["gearhead_vendor"],
                        gearhead_part_number=c["gearhead_part_number"])  # fmt: skip
    return Coupling(c["coupling"])


@pytest.fixture(scope="module")
def cases(bundled_catalog):  # noqa: F811
    """name -> (ranking, first candidate's engine index, its record, its explanation)."""
    out = {}
    for name, text in CYCLES.items():
        req = parse_move_text(text, source=f"{name}.toml")
        r = rank(req, bundled_catalog)
        i, c = _first(r)
        ex = explain(req, c["vendor"], c["part_number"], bundled_catalog, coupling=_coupling(c))
        out[name] = (r, i, c, ex)
    return out


def _same(a, b) -> bool:
    return a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))


# ---- the numbers ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(CYCLES))
def test_explained_cycle_is_the_rankings(cases, name: str) -> None:
    r, i, c, ex = cases[name]
    assert ex.candidate["rank"] == 1
    cyc, ranked = ex.cycle, c["cycle"]
    for key, value in ranked.items():  # totals, bus, binding move: exactly the ranking's
        if key != "moves":
            assert _same(cyc[key], value), key
    assert len(cyc["moves"]) == len(ranked["moves"]) == 2
    for mine, theirs in zip(cyc["moves"], ranked["moves"], strict=True):
        for key, _ in CYCLE_MOVE_KEYS:
            assert mine[key] == theirs[key], key
    # and the engine's arrays behind the ranking
    eng_cycle = r.engine.axis.cycle
    for k, m in enumerate(cyc["moves"]):
        for key in ("voltage", "peak_current", "energy_in", "energy_copper"):
            assert m[key] == float(eng_cycle.moves[str(k + 1)][key][i])
    assert cyc["binding_move"] == int(eng_cycle.binding[i]) + 1


@pytest.mark.parametrize("name", list(CYCLES))
def test_binding_move_is_the_one_nearest_its_own_limits(cases, name: str) -> None:
    ex = cases[name][3]
    cyc = ex.cycle
    least = [min(m["headroom"].values()) for m in cyc["moves"]]
    assert int(np.argmin(least)) + 1 == cyc["binding_move"]  # explain's headrooms agree with the engine's choice
    b = cyc["moves"][cyc["binding_move"] - 1]
    limits = {row["check"]: row["limit"] for row in ex.limits}
    value = {"supply voltage": b["voltage"], "peak current": b["peak_current"], "peak motor speed": b["peak_speed"]}
    near = cyc["binding_limit"]
    assert cyc["binding_headroom"] == pytest.approx((limits[near] - value[near]) / limits[near], rel=1e-12)


@pytest.mark.parametrize("name", list(CYCLES))
def test_energy_balance_of_each_move_and_the_cycle(cases, name: str) -> None:
    cyc = cases[name][3].cycle
    for m in [*cyc["moves"], cyc]:
        out = m["energy_returned"] + m["energy_copper"] + m["energy_series"] + m["energy_load"] + m["energy_losses"]
        assert out == pytest.approx(m["energy_in"], rel=1e-12)
        assert m["energy_losses"] > 0.0
    if name == "lift":  # up: the motor lifts the weight; down: the weight gives the work back, some to the supply
        up, down = cyc["moves"]
        assert up["energy_load"] > 0.0 and down["energy_load"] == pytest.approx(-up["energy_load"], rel=1e-12)
        assert down["energy_returned"] > 0.0 and cyc["shunt_energy"] == pytest.approx(cyc["energy_returned"])
        assert cyc["bus_capacitance"] is None and math.isnan(cyc["bus_voltage_peak"])
    else:  # the belt returns nothing: the capacitor stays at the supply
        assert cyc["energy_returned"] == 0.0 and cyc["bus_voltage_peak"] == pytest.approx(48.0, rel=1e-15)


# ---- the curves -----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(CYCLES))
def test_each_move_ends_at_rest_at_its_distance(cases, name: str) -> None:
    ex = cases[name][3]
    cv, cyc = ex.curves["cycle"], ex.cycle
    spans = cv["spans"]
    assert len(spans) == 2 * len(cyc["moves"])
    x = 0.0
    for sp in spans:
        m = cyc["moves"][sp["move"]]
        eps = 1e-9 * sp["end"]
        sel = np.flatnonzero((cv["segment"] == sp["move"]) & (cv["time"] >= sp["start"] - eps)
                             & (cv["time"] <= sp["end"] + eps) & ~cv["resting"])  # fmt: skip
        start, end = sel[0], sel[-1]
        assert cv["time"][start] == pytest.approx(sp["start"], abs=1e-12)
        assert cv["time"][end] == pytest.approx(sp["end"], abs=1e-12)
        # from rest at the previous stop to rest at this move's distance, the way the move goes
        assert cv["position"][start] == pytest.approx(x, abs=1e-12)
        x += m["way"] * m["distance"]
        assert cv["position"][end] == pytest.approx(x, abs=1e-9 * m["distance"])
        for i in (start, end):
            assert abs(cv["motor_speed"][i]) <= 1e-9 * m["peak_speed"]
        # the peaks drawn are the ranking's (the samples hold the reversal and the start)
        assert float(np.max(np.abs(cv["current"][sel]))) == pytest.approx(m["peak_current"], rel=1e-9)
        assert float(np.max(np.abs(cv["motor_speed"][sel]))) == pytest.approx(m["peak_speed"], rel=1e-9)
        assert np.all(m["way"] * cv["motor_speed"][sel] >= -1e-9 * m["peak_speed"])  # signed along the axis
        rest = np.flatnonzero((cv["segment"] == sp["move"]) & cv["resting"] & (cv["time"] >= sp["end"] - eps)
                              & (cv["time"] <= sp["rest_end"] + eps))  # fmt: skip
        assert rest.size == 2 and np.all(cv["motor_speed"][rest] == 0.0)
        np.testing.assert_array_equal(cv["position"][rest], x)
        # at rest the drive holds the load: its torque and current are the holding point's, k_t apart
        np.testing.assert_allclose(np.abs(cv["current"][rest]), m["holding_current"], rtol=1e-12)
        if m["holding_current"] > 0.0:
            np.testing.assert_allclose(cv["torque"][rest] / cv["current"][rest], ex.derived["k_t"], rtol=1e-9)
    assert x == pytest.approx(0.0, abs=1e-12)  # both cycles come back to where they start
    assert spans[-1]["rest_end"] == pytest.approx(2.0 * cyc["period"], rel=1e-15)
    if name == "lift":  # the weight is held up after either move: the same torque, the way up
        rest = cv["resting"]
        assert np.all(cv["torque"][rest] > 0.0)


@pytest.mark.parametrize("name", list(CYCLES))
def test_winding_temperature_is_periodic_and_peaks_at_the_engines(cases, name: str) -> None:
    _, _, c, ex = cases[name]
    cv, cyc = ex.curves["cycle"], ex.cycle
    t, w = cv["thermal_time"], cv["winding_temperature"]
    period = cyc["period"]
    ambient = ex.move.ambient
    rise = c["winding_temperature_rise"]
    assert rise > 10.0 and cyc["winding_rise"] == rise
    assert t[0] == 0.0 and t[-1] == pytest.approx(2.0 * period, rel=1e-15)
    # periodic: the end of period 2 is the start, and each segment end of period 2 that of period 1
    assert w[-1] - ambient == pytest.approx(w[0] - ambient, rel=1e-12)
    ends = np.cumsum([0.0] + [v for m in cyc["moves"] for v in (m["move_time"], m["dwell"])])
    first = np.interp(ends, t, w)
    second = np.interp(ends + period, t, w)
    np.testing.assert_allclose(second - ambient, first - ambient, rtol=1e-12)
    # its largest sample is the engine's peak rise (the one the winding limit is checked on)
    assert float(np.max(w)) - ambient == pytest.approx(rise, rel=1e-9)
    assert cyc["peak_winding_temperature"] == pytest.approx(ambient + rise, rel=1e-15)
    assert cyc["mean_winding_temperature"] < cyc["peak_winding_temperature"]
    # the mean of the samples over a period is the network's mean (trapezoid on the dense grid)
    one = t <= period
    assert np.trapezoid(w[one] - ambient, t[one]) / period == pytest.approx(cyc["mean_winding_temperature"] - ambient,
                                                                           rel=1e-5)  # fmt: skip


# ---- pictures -------------------------------------------------------------------------------------------------


def _lines(fig) -> dict[str, object]:
    return {ln.get_gid(): ln for a in fig.axes for ln in a.get_lines() if ln.get_gid()}


@pytest.mark.parametrize("name", list(CYCLES))
def test_pictures_draw_the_curves_and_the_energy_flow(cases, name: str) -> None:
    from motorsel.plots import explain_cycle_figs as cf
    from motorsel.plots.explain_figs import explanation_figures

    ex = cases[name][3]
    figs = explanation_figures(ex)
    assert list(figs) == ["move", "speed_torque", "utilisation", "cycle", "energy"]
    cv, cyc = ex.curves["cycle"], ex.cycle
    lines = _lines(figs["cycle"])
    np.testing.assert_allclose(lines["cycle:torque"].get_xdata(), cv["time"] * 1e3, rtol=1e-15)  # ms
    np.testing.assert_allclose(lines["cycle:torque"].get_ydata(), cv["torque"] * 1e3, rtol=1e-15)  # mN·m
    np.testing.assert_allclose(lines["cycle:motor_speed"].get_ydata(), cv["motor_speed"] * 60 / (2 * math.pi))
    np.testing.assert_allclose(lines["cycle:winding"].get_ydata(), cv["winding_temperature"] - 273.15)
    peak = lines["cycle:winding_peak"].get_ydata()[0]
    assert peak == pytest.approx(cyc["peak_winding_temperature"] - 273.15, rel=1e-12)
    # the energy bars: in and out of each move equal, each part the explanation's number
    bars = {p.get_gid(): p.get_height() for a in figs["energy"].axes for p in a.patches if p.get_gid()}
    groups = [*(str(k + 1) for k in range(len(cyc["moves"]))), "cycle"]
    for g, src in zip(groups, [*cyc["moves"], cyc], strict=True):
        total_in = sum(h for k, h in bars.items() if k.endswith(f":in:{g}"))
        total_out = sum(h for k, h in bars.items() if k.endswith(f":out:{g}"))
        assert total_in == pytest.approx(total_out, rel=1e-12)
        assert bars[f"energy:energy_in:in:{g}"] == pytest.approx(src["energy_in"], rel=1e-15)
        assert bars[f"energy:energy_copper:out:{g}"] == pytest.approx(src["energy_copper"], rel=1e-15)
    if name == "lift":  # lowering: the load's work is on the in side
        assert bars["energy:energy_load:in:2"] == pytest.approx(-cyc["moves"][1]["energy_load"], rel=1e-15)
        assert bars["energy:energy_load:out:1"] == pytest.approx(cyc["moves"][0]["energy_load"], rel=1e-15)
        assert bars["energy:energy_returned:out:2"] == pytest.approx(cyc["moves"][1]["energy_returned"])
    assert cf.NAMES == ("cycle", "energy")


# ---- the command line -----------------------------------------------------------------------------------------


def _doc_keys(title: str) -> list[list[str]]:
    """The keys of each table of docs/output.md's section ``title``."""
    text = (REPO / "docs" / "output.md").read_text(encoding="utf-8")
    part = text[text.index(f"## {title}") :]
    part = part[: part.index("\n## ", 1)]
    tables = [t for t in re.split(r"\n\n", part) if t.lstrip().startswith("| key")]
    return [re.findall(r"^\| `([^`]+)` \|", t, flags=re.M) for t in tables]


@pytest.mark.parametrize("name", list(CYCLES))
def test_cli_json_and_pictures(cases, bundled_db_url: str, tmp_path: Path, name: str) -> None:  # noqa: F811
    _, _, c, ex = cases[name]
    f = tmp_path / f"{name}.toml"
    f.write_text(CYCLES[name], encoding="utf-8")
    how = ["--gearhead", c["gearhead_vendor"], c["gearhead_part_number"]] if c["coupling"] == "gearhead" else (
        ["--direct"] if c["coupling"] == "direct" else [])  # fmt: skip
    res = runner.invoke(app, ["explain", c["vendor"], c["part_number"], str(f), *how, "--json", "--out",
                              str(tmp_path / "figs"), "--db", bundled_db_url])  # fmt: skip
    assert res.exit_code == 0, res.output
    assert "wrote 10 pictures" in res.stderr
    written = sorted(p.name for p in (tmp_path / "figs").iterdir())
    stems = ("1_move", "2_speed_torque", "3_utilisation", "4_cycle", "5_energy")
    assert written == sorted(f"explain_{s}.{x}" for s in stems for x in ("png", "svg"))
    for s in stems:
        assert (tmp_path / "figs" / f"explain_{s}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads(res.stdout)
    cyc = data["cycle"]
    totals, per_move = _doc_keys("`explain --json`: a duty cycle")
    assert set(cyc) == set(totals)
    for m in cyc["moves"]:
        assert set(m) == {k for k, _ in CYCLE_MOVE_KEYS} | set(per_move)
    # the library's numbers, through JSON (non-finite values as null)
    for key, value in ex.cycle.items():
        if key != "moves":
            assert cyc[key] == (None if isinstance(value, float) and not math.isfinite(value) else value), key
    for mine, theirs in zip(cyc["moves"], ex.cycle["moves"], strict=True):
        for key, _ in CYCLE_MOVE_KEYS:
            assert mine[key] == theirs[key]
    assert set(data["curves"]["cycle"]) >= {"time", "motor_speed", "torque", "current", "position",
                                            "winding_temperature", "spans"}  # fmt: skip


@pytest.mark.parametrize("name", list(CYCLES))
def test_cli_text_has_the_cycle_section(cases, bundled_db_url: str, tmp_path: Path, name: str) -> None:  # noqa: F811
    from motorsel.cli.rank import _g

    _, _, c, ex = cases[name]
    f = tmp_path / f"{name}.toml"
    f.write_text(CYCLES[name], encoding="utf-8")
    how = ["--gearhead", c["gearhead_vendor"], c["gearhead_part_number"]] if c["coupling"] == "gearhead" else (
        ["--direct"] if c["coupling"] == "direct" else [])  # fmt: skip
    res = runner.invoke(app, ["explain", c["vendor"], c["part_number"], str(f), *how, "--db", bundled_db_url])
    assert res.exit_code == 0, res.output
    out = res.stdout
    cyc = ex.cycle
    assert f"Cycle: 2 moves in {_g(cyc['period'] * 1e3)} ms, repeated" in out
    rows = [ln for ln in out.splitlines() if re.match(r"│[12] ", ln) or ln.startswith("│cycle ")]
    assert len(rows) == 3, out
    for k, m in enumerate(cyc["moves"]):
        cells = [x.strip() for x in rows[k].strip("│").split("│")]
        assert cells[1] == f"{_g(m['way'] * m['distance'] * 1e3)} mm"
        assert [cells[2], cells[4], cells[5]] == [f"{_g(m['move_time'] * 1e3)} ms", f"{_g(m['voltage'])} V",
                                                  f"{_g(m['peak_current'])} A"]  # fmt: skip
        assert ("(binds)" in cells[0]) == (k + 1 == cyc["binding_move"])
    total = [x.strip() for x in rows[2].strip("│").split("│")]
    assert _g(cyc["energy_in"]) in total[7]
    binding = cyc["moves"][cyc["binding_move"] - 1]["name"]
    assert f"Binding move: {binding}, nearest its {cyc['binding_limit']} limit" in out
    peak = _g(cyc["peak_winding_temperature"] - 273.15)
    assert f"Winding: peak {peak} °C (limit {_g(cyc['winding_temperature_limit'] - 273.15)} °C)" in out
    assert f"the shunt dumps {_g(cyc['shunt_energy'])} J per cycle" in out
    assert "winding temperature rise, peak in the cycle" in out


# ---- the optimal move against prescribed profiles, every move of the cycle ------------------------------------

#: each cycle's moves as its file writes them: (distance [m], time [s], the way it goes)
CYCLE_MOVES = {"belt": [(0.3, 0.4, "up"), (0.3, 0.3, "down")], "lift": [(0.15, 0.5, "up"), (0.15, 0.5, "down")]}


@pytest.mark.parametrize("name", list(CYCLES))
def test_profiles_are_compared_for_every_move(cases, name: str) -> None:
    """One comparison per move, each over its own distance and time: a 1/3 trapezoid's peak speed at the load is
    1.5 d / T and a triangle's 2 d / T (the vendor manuals' formulas), at the motor times G / r_eff; the optimal
    move's voltage, peak current and speed are the engine's for that move (the cycle's per-move numbers), and
    it needs the least voltage of the three."""
    _, _, c, ex = cases[name]
    moves = ex.profiles["moves"]
    assert [m["moves"] for m in moves] == [["1"], ["2"]]
    assert ex.profiles["direction"] == "1" and ex.profiles["rows"] == moves[0]["rows"]
    motor_per_load = c["gear_ratio"] / ex.axis["r_eff"]  # motor rad per m at the load
    for m, (d, t, way), engine in zip(moves, CYCLE_MOVES[name], ex.cycle["moves"], strict=True):
        assert (m["distance"], m["move_time"], m["direction"]) == (pytest.approx(d, rel=1e-12), t, way)
        rows = m["rows"]
        assert rows["trapezoid 1/3"]["peak_speed"] == pytest.approx(1.5 * d / t * motor_per_load, rel=1e-9)
        assert rows["triangle"]["peak_speed"] == pytest.approx(2.0 * d / t * motor_per_load, rel=1e-9)
        opt = rows["optimal"]
        for key in ("voltage", "peak_current", "peak_speed"):
            assert opt[key] == pytest.approx(engine[key], rel=1e-9), key
        assert opt["voltage"] <= min(rows["trapezoid 1/3"]["voltage"], rows["triangle"]["voltage"])
    # the two moves differ (payload out, empty back; up against gravity, down with it): so do their rows
    assert moves[0]["rows"]["optimal"]["voltage"] != pytest.approx(moves[1]["rows"]["optimal"]["voltage"], rel=1e-3)


def test_equal_moves_of_a_cycle_are_compared_once(bundled_db_url: str) -> None:  # noqa: F811
    """The indexing table's six equal steps: one comparison, named for all six, in the text and the JSON."""
    path = REPO / "data" / "examples" / "cycle_indexing_table.toml"
    args = ["explain", "maxon", "DCX22S01EBKL665", str(path), "--db", bundled_db_url]
    out = runner.invoke(app, [*args, "--json"])
    assert out.exit_code == 0, out.output
    moves = json.loads(out.output)["profiles"]["moves"]
    assert [m["moves"] for m in moves] == [[str(i) for i in range(1, 7)]]
    assert moves[0]["distance"] == pytest.approx(math.radians(60.0), rel=1e-12)
    text = runner.invoke(app, args, env={"COLUMNS": "120"})
    assert text.exit_code == 0, text.output
    assert "Moves 1-6 of the cycle: 60° in 120 ms" in text.output
    assert text.output.count("against prescribed profiles") == 1
