"""Move files: SI values from quantities with units, defaults, and the exact error a user sees."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from motorsel.errors import InputError, MoveFileError
from motorsel.move import load_move, override, parse_move, parse_move_text

FULL = """\
[load]
inertia  = "1.2 kg*cm^2"
distance = "90 deg"
time     = "60 ms"

[coupling]
kinds = ["direct", "gear"]
ratio = [2, 50]

[drive]
voltage_max = "48 V"
current_max = "10 A"
series_resistance = "2 ohm"

[duty]
dwell = "140 ms"
ambient = "40 degC"

[filter]
vendor = "maxon"
kind = ["DC"]
gearhead_kind = "planetary"
max_mass = "500 g"
max_price = 400
include_flagged = true

[rank]
objective = "average"
top = 5
"""


def _write(tmp_path: Path, text: str, name: str = "move.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_full_file_in_si(tmp_path: Path) -> None:
    req = load_move(_write(tmp_path, FULL))
    s = req.spec
    # hand conversions: 1 kg cm^2 = 1e-4 kg m^2; 90 deg = pi/2; 40 degC = 313.15 K
    assert s.load_inertia == pytest.approx(1.2e-4, rel=1e-12)
    assert s.distance == pytest.approx(math.pi / 2, rel=1e-12)
    assert s.move_time == pytest.approx(0.060, rel=1e-12)
    assert s.kinds == ("gear", "direct")  # canonical order
    assert (s.ratio_min, s.ratio_max) == (2.0, 50.0)
    assert s.voltage_max == pytest.approx(48.0)
    assert s.current_max == pytest.approx(10.0)
    assert (s.series_resistance, s.series_value) == ("ohm", pytest.approx(2.0))
    assert s.dwell == pytest.approx(0.140)
    assert s.ambient == pytest.approx(313.15)
    assert s.objective == "average"
    assert s.include_flagged is True
    f = req.filter
    assert f.vendors == ("maxon",)
    assert f.motor_kinds == ("dc",)
    assert f.gearhead_kinds == ("planetary",)
    assert f.max_mass == pytest.approx(0.5)
    assert f.max_price == pytest.approx(400.0)
    assert req.top == 5
    assert req.inputs["load.inertia"] == "1.2 kg*cm^2"


def test_minimal_file_defaults(tmp_path: Path) -> None:
    req = load_move(_write(tmp_path, '[load]\ninertia = "2e-5 kg*m^2"\ndistance = "3 rad"\ntime = "0.1 s"\n'))
    s = req.spec
    assert (s.load_inertia, s.distance, s.move_time) == (2e-5, 3.0, 0.1)
    assert s.kinds == ("gear", "gearhead", "direct")
    assert (s.ratio_min, s.ratio_max) == (1.0, 300.0)
    assert s.voltage_max is None and s.current_max is None and s.dwell is None
    assert s.series_resistance == "none"
    assert s.objective == "rated"
    assert req.top == 15
    assert not req.filter.active


BASE = '[load]\ninertia = "1.2 kg*cm^2"\ndistance = "90 deg"\ntime = "60 ms"\n'


@pytest.mark.parametrize(
    ("text", "mode", "value"),
    [('"none"', "none", 0.0), ('"AUTO"', "auto", 0.0), ("0.5", "rho", 0.5), ('"0.25"', "rho", 0.25),
     ('"2 ohm"', "ohm", 2.0), ('"500 mΩ"', "ohm", 0.5), ("0", "rho", 0.0)],
)  # fmt: skip
def test_series_resistance_forms(text: str, mode: str, value: float) -> None:
    req = parse_move_text(f"{BASE}[drive]\nseries_resistance = {text}\n")
    assert req.spec.series_resistance == mode
    assert req.spec.series_value == pytest.approx(value)


def test_revolutions_and_other_units() -> None:
    req = parse_move_text('[load]\ninertia = "3 g*cm^2"\ndistance = "2 rev"\ntime = "1.5 s"\n')
    assert req.spec.distance == pytest.approx(4 * math.pi)
    assert req.spec.load_inertia == pytest.approx(3e-7)


# --------------------------------------------------------------------------------------------------
# Errors: exact text
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            BASE.replace("inertia", "inertai"),
            "m.toml line 2: [load] inertai: unknown key; did you mean 'inertia'? "
            "(valid keys in [load]: inertia, distance, time, mass, force, torque, friction, friction_force, "
            "friction_torque, viscous, incline, direction)",
        ),
        (
            BASE + "[drive]\nvoltage_mx = 24\n",
            "m.toml line 6: [drive] voltage_mx: unknown key; did you mean 'voltage_max'? "
            "(valid keys in [drive]: mode, voltage_max, current_max, series_resistance, bus_capacitance, "
            "bus_voltage_max)",
        ),
        (  # a value the profile's kind does not use is refused, not ignored
            BASE + '[profile]\nkind = "triangle"\naccel_fraction = 0.3\n',
            "m.toml line 7: [profile] accel_fraction = 0.3: kind = 'triangle' has no accel_fraction (only the "
            "trapezoid and the s-curve take it)",
        ),
        (
            BASE + "[profile]\njerk_fraction = 0.5\n",
            "m.toml line 6: [profile] jerk_fraction = 0.5: kind = 'optimal' has no jerk_fraction (only the s-curve "
            "takes it)",
        ),
        (
            BASE + "[dutty]\ndwell = 1\n",
            "m.toml line 5: [dutty]: unknown table; did you mean 'duty'? "
            "(valid tables: load, mechanism, coupling, drive, profile, duty, filter, rank)",
        ),
        (
            BASE.replace('"1.2 kg*cm^2"', '"1.2 kg"'),
            "m.toml line 2: [load] inertia = '1.2 kg': expected an inertia (kg·m², gcm², oz-in-s²), got a mass "
            "(unit 'kg')",
        ),
        (
            BASE.replace('"60 ms"', '"60 mm"'),
            "m.toml line 4: [load] time = '60 mm': expected a time (s, ms), got a length (unit 'mm')",
        ),
        (
            BASE.replace('time = "60 ms"\n', ""),
            'm.toml: [load] time is missing (required; for example: time = "60 ms")',
        ),
        (
            "[rank]\ntop = 3\n",
            'm.toml: [load] inertia is missing (required; for example: inertia = "1.2 kg*cm^2")',
        ),
        (
            BASE.replace('"90 deg"', '"-90 deg"'),
            "m.toml line 3: [load] distance = '-90 deg': must be greater than zero",
        ),
        (
            BASE + '[drive]\nseries_resistance = "2 V"\n',
            'm.toml line 6: [drive] series_resistance = \'2 V\': expected "none", "auto", '
            'a ratio rho >= 0 such as 0.5, or a resistance such as "2 ohm"',
        ),
        (
            BASE + '[rank]\nobjective = "rate"\n',
            "m.toml line 6: [rank] objective = 'rate': expected one of rated, peak, average, time, mass, price; "
            "did you mean 'rated'?",
        ),
        (
            BASE + "[rank]\ntop = -1\n",
            "m.toml line 6: [rank] top = -1: expected a whole number >= 0 (0 = all)",
        ),
        (
            BASE + '[coupling]\nkinds = ["gears"]\n',
            "m.toml line 6: [coupling] kinds: unknown coupling kind 'gears'; did you mean 'gear'? "
            "(expected one or more of gear, gearhead, direct)",
        ),
        (
            BASE + "[coupling]\nratio = [10, 2]\n",
            "m.toml line 6: [coupling] ratio = [10, 2]: expected 0 < min <= max, e.g. ratio = [1, 300]",
        ),
        (
            BASE + '[filter]\ninclude_flagged = "yes"\n',
            "m.toml line 6: [filter] include_flagged = 'yes': expected true or false",
        ),
        (
            "[load\ninertia = 1\n",
            "m.toml: not valid TOML: Expected ']' at the end of a table declaration (at line 1, column 6)",
        ),
    ],
)
def test_error_messages(text: str, message: str) -> None:
    with pytest.raises(MoveFileError) as info:
        parse_move_text(text, source="m.toml")
    assert str(info.value) == message


# --------------------------------------------------------------------------------------------------
# A dimensional quantity needs its unit
# --------------------------------------------------------------------------------------------------

SCREW = (
    '[load]\nmass = "2 kg"\ndistance = "200 mm"\ntime = "0.4 s"\n'
    '[mechanism]\nkind = "ball_screw"\nlead = "10 mm"\ninertia = 0\n'
)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (BASE.replace('"90 deg"', "90"), 'move.toml line 3: [load] distance = 90: an angle needs a unit, e.g. "90 deg" '
         'or "90 rev"'),
        (BASE.replace('"60 ms"', "60"), 'move.toml line 4: [load] time = 60: a time needs a unit, e.g. "60 s" or '
         '"60 ms"'),
        (BASE.replace('"60 ms"', "0.06"), 'move.toml line 4: [load] time = 0.06: a time needs a unit, e.g. "0.06 s" '
         'or "0.06 ms"'),
        (BASE.replace('"1.2 kg*cm^2"', "1.2e-4"), "move.toml line 2: [load] inertia = 0.00012: an inertia needs a "
         'unit, e.g. "0.00012 kg*cm^2" or "0.00012 g*cm^2"'),
        (BASE + '[duty]\ndwell = "140"\n', "move.toml line 6: [duty] dwell = '140': a time needs a unit, e.g. "
         '"140 s" or "140 ms"'),
        (BASE + "[duty]\nambient = 25\n", 'move.toml line 6: [duty] ambient = 25: a temperature needs a unit, e.g. '
         '"25 degC" or "25 K"'),
        (BASE + "[duty]\nambient = 0\n", 'move.toml line 6: [duty] ambient = 0: a temperature needs a unit, e.g. '
         '"0 degC" or "0 K"'),
        (BASE + "[drive]\nvoltage_max = 48\n", 'move.toml line 6: [drive] voltage_max = 48: a voltage needs a unit, '
         'e.g. "48 V"'),
        (BASE + '[drive]\ncurrent_max = "10"\n', "move.toml line 6: [drive] current_max = '10': a current needs a "
         'unit, e.g. "10 A" or "10 mA"'),
        (BASE + "[filter]\nmax_mass = 0.5\n", 'move.toml line 6: [filter] max_mass = 0.5: a mass needs a unit, e.g. '
         '"0.5 kg" or "0.5 g"'),
        (SCREW.replace('"10 mm"', "10"), 'move.toml line 7: [mechanism] lead = 10: a length needs a unit, e.g. '
         '"10 mm" or "10 m"'),
        (SCREW.replace('"2 kg"', "2"), 'move.toml line 2: [load] mass = 2: a mass needs a unit, e.g. "2 kg" or "2 g"'),
        (SCREW.replace("0.4 s\"\n", '0.4 s"\nincline = 30\n'), 'move.toml line 5: [load] incline = 30: an angle '
         'needs a unit, e.g. "30 deg" or "30 rev"'),
        (SCREW.replace("0.4 s\"\n", '0.4 s"\nforce = 15\n'), 'move.toml line 5: [load] force = 15: a force needs a '
         'unit, e.g. "15 N"'),
    ],
)  # fmt: skip
def test_a_bare_number_needs_a_unit(text: str, message: str) -> None:
    with pytest.raises(MoveFileError) as info:
        parse_move_text(text, source="move.toml")
    assert str(info.value) == message


def test_plain_numbers_and_zero_need_no_unit() -> None:
    """Efficiencies, friction coefficients, ratios, rho and prices are plain numbers; zero is zero in every unit
    without an offset (so ``dwell = 0``, ``incline = 0`` and a mechanism's ``inertia = 0`` read as written)."""
    text = (
        '[load]\nmass = "2 kg"\ndistance = "200 mm"\ntime = "0.4 s"\nfriction = 0.1\nincline = 0\n'
        '[mechanism]\nkind = "ball_screw"\nlead = "10 mm"\ninertia = 0\nefficiency = 0.85\n'
        "[coupling]\nratio = [2, 50]\n[drive]\nseries_resistance = 0.5\n[duty]\ndwell = 0\n"
        "[filter]\nmax_price = 400\n"
    )
    req = parse_move_text(text, source="move.toml")
    s = req.spec
    assert s.axis is not None
    assert (s.axis.mechanism_efficiency, s.axis.mechanism_inertia) == (0.85, 0.0)
    assert s.axis.friction == pytest.approx(0.1 * 2 * 9.80665)
    assert (s.ratio_min, s.ratio_max, s.series_resistance, s.series_value) == (2.0, 50.0, "rho", 0.5)
    assert s.dwell == 0.0
    assert req.filter.max_price == 400.0


def test_a_dict_of_tables_is_a_move_file_and_needs_units_too() -> None:
    """``rank(move={...})`` reads a dict as the tables of a move file: its numbers are bare numbers (SI numbers
    go in a MoveSpec)."""
    with pytest.raises(MoveFileError) as info:
        parse_move({"load": {"inertia": 1.2e-4, "distance": "90 deg", "time": "60 ms"}}, source="<dict>")
    assert str(info.value) == (
        '<dict>: [load] inertia = 0.00012: an inertia needs a unit, e.g. "0.00012 kg*cm^2" or "0.00012 g*cm^2"'
    )


def test_missing_file(tmp_path: Path) -> None:
    missing = tmp_path / "nope.toml"
    with pytest.raises(MoveFileError) as info:
        load_move(missing)
    assert str(info.value) == f"move file not found: {missing}"


def test_move_file_error_is_an_input_error_and_a_value_error() -> None:
    with pytest.raises(ValueError):
        parse_move({"load": {}})
    assert issubclass(MoveFileError, InputError)


def test_override_replaces_only_given_values() -> None:
    req = parse_move_text(BASE + '[drive]\nvoltage_max = "24 V"\n')
    new = override(req, voltage_max=None, current_max=5.0, top=0, vendors=("maxon",))
    assert new.spec.voltage_max == pytest.approx(24.0)
    assert new.spec.current_max == 5.0
    assert new.top == 0
    assert new.filter.vendors == ("maxon",)
    with pytest.raises(TypeError):
        override(req, voltage=3.0)
