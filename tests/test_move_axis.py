"""Axis move files ([mechanism] and the load's forces): SI values against hand calculations, defaults, and the
exact errors a user sees.

Reference values are computed here from the textbook formulas with ``math`` (not with motorsel.core):
``r_eff = lead / 2 pi`` (screw) or ``d / 2`` (pulley, pinion); a solid steel screw ``pi rho L d^4 / 32``; a solid
disc ``m d^2 / 8``; gravity along the incline ``m g sin a``; Coulomb friction ``mu m g cos a``; a square-thread
screw ``e_f = tan l / tan(l + phi)``, ``e_b = tan(l - phi) / tan l`` with ``tan l = lead / (pi d)``,
``tan phi = mu``; g = 9.80665 m/s^2, steel 7850 kg/m^3.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib

import pytest

from motorsel.core.spec import AxisSpec, MoveSpec
from motorsel.errors import MoveFileError
from motorsel.move import parse_move_text
from motorsel.move_axis import AxisParse, parse_axis, parse_distance
from motorsel.move_values import Context, key_lines

G = 9.80665
STEEL = 7850.0

SCREW = """\
[load]
mass = "2 kg"
distance = "200 mm"
time = "0.4 s"
force = "15 N"
friction = 0.05
viscous = "0.5 N*s/m"
incline = "90 deg"
direction = "both"

[mechanism]
kind = "ball_screw"
lead = "10 mm"
efficiency = 0.9
inertia = "0.05 kg*cm^2"
moving_mass = "0.2 kg"
"""
ROT = '[load]\ninertia = "1.2 kg*cm^2"\ndistance = "90 deg"\ntime = "60 ms"\n'


def _axis(text: str) -> AxisParse:
    """parse_axis on a move file whose keys are all valid (MoveSpec is not built: see the skip below)."""
    return parse_axis(tomllib.loads(text), Context("m.toml", key_lines(text)))


def _error(text: str) -> str:
    with pytest.raises(MoveFileError) as info:
        parse_move_text(text, source="m.toml")
    return str(info.value)


def _linear_movespec_supported() -> bool:
    try:
        MoveSpec(load_inertia=0.0, distance=0.1, move_time=0.1, axis=AxisSpec(mechanism="belt", r_eff=0.02, mass=1.0))
    except ValueError:
        return False
    return True


# --------------------------------------------------------------------------------------------------
# Values
# --------------------------------------------------------------------------------------------------


def test_ball_screw_axis_of_the_issue_in_si() -> None:
    p = _axis(SCREW)
    a = p.axis
    assert a is not None
    assert p.load_inertia == 0.0  # a linear load's inertia is its mass
    assert p.distance == pytest.approx(0.2, rel=1e-12)  # metres
    assert a.mechanism == "ball_screw" and a.linear
    assert a.r_eff == pytest.approx(0.010 / (2 * math.pi), rel=1e-12)
    assert a.mass == pytest.approx(2.2, rel=1e-12)  # load + moving_mass
    assert a.mechanism_inertia == pytest.approx(0.05e-4, rel=1e-12)
    assert (a.mechanism_efficiency, a.mechanism_back_efficiency) == (0.9, 0.9)
    assert a.gravity == pytest.approx(2.2 * G, rel=1e-12)  # vertical: all of m g along the motion
    assert a.friction == pytest.approx(0.0, abs=1e-12)  # vertical: no normal force
    assert a.force == 15.0
    assert a.viscous == 0.5
    assert a.direction == "both"
    assert a.gear_losses is True
    assert p.notes == ()


def test_horizontal_belt_with_pulley_masses_and_friction() -> None:
    p = _axis(
        '[load]\nmass = "1.5 kg"\ndistance = "500 mm"\ntime = "0.5 s"\nfriction = 0.1\n'
        '[mechanism]\nkind = "belt"\npulley_diameter = "40 mm"\npulley_mass = "100 g"\n'
    )
    a = p.axis
    assert a is not None
    assert a.r_eff == pytest.approx(0.020, rel=1e-12)
    assert a.mechanism_inertia == pytest.approx(2 * 0.1 * 0.040**2 / 8, rel=1e-12)  # drive + idler pulley
    assert a.mechanism_efficiency == a.mechanism_back_efficiency == 0.95
    assert a.gravity == 0.0  # horizontal
    assert a.friction == pytest.approx(0.1 * 1.5 * G, rel=1e-12)
    assert a.direction == "up"


def test_rack_pinion_mass_is_one_disc_and_conveyor_two() -> None:
    rack = _axis(
        '[load]\nmass = "5 kg"\ndistance = "1 m"\ntime = "1 s"\n'
        '[mechanism]\nkind = "rack_pinion"\npinion_diameter = "50 mm"\npinion_mass = "0.4 kg"\n'
    ).axis
    conveyor = _axis(
        '[load]\nmass = "5 kg"\ndistance = "1 m"\ntime = "1 s"\n'
        '[mechanism]\nkind = "conveyor"\npulley_diameter = "50 mm"\npulley_mass = "0.4 kg"\n'
    ).axis
    assert rack is not None and conveyor is not None
    assert rack.mechanism_inertia == pytest.approx(0.4 * 0.05**2 / 8, rel=1e-12)
    assert conveyor.mechanism_inertia == pytest.approx(2 * 0.4 * 0.05**2 / 8, rel=1e-12)
    assert (rack.mechanism_efficiency, conveyor.mechanism_efficiency) == (0.9, 0.95)


def test_screw_inertia_from_diameter_and_length_steel_by_default() -> None:
    base = '[load]\nmass = "2 kg"\ndistance = "0.1 m"\ntime = "1 s"\n[mechanism]\nkind = "ball_screw"\nlead = "5 mm"\n'
    steel = _axis(base + 'screw_diameter = "16 mm"\nscrew_length = "500 mm"\n').axis
    alu = _axis(base + 'screw_diameter = "16 mm"\nscrew_length = "500 mm"\ndensity = "2.7 g/cm^3"\n').axis
    assert steel is not None and alu is not None
    assert steel.mechanism_inertia == pytest.approx(math.pi * STEEL * 0.5 * 0.016**4 / 32, rel=1e-12)
    assert alu.mechanism_inertia == pytest.approx(math.pi * 2700 * 0.5 * 0.016**4 / 32, rel=1e-12)


def test_explicit_zero_mechanism_inertia_is_accepted() -> None:
    a = _axis('[load]\nmass = "1 kg"\ndistance = "1 m"\ntime = "1 s"\n[mechanism]\nkind = "belt"\n'
              'pulley_diameter = "30 mm"\ninertia = 0\n').axis  # fmt: skip
    assert a is not None and a.mechanism_inertia == 0.0


def test_load_inertia_of_a_linear_axis_adds_to_the_mechanism_inertia() -> None:
    p = _axis(SCREW.replace('mass = "2 kg"', 'mass = "2 kg"\ninertia = "0.1 kg*cm^2"'))
    assert p.load_inertia == 0.0
    assert p.axis is not None
    assert p.axis.mechanism_inertia == pytest.approx(0.05e-4 + 0.1e-4, rel=1e-12)


@pytest.mark.parametrize(("incline", "direction", "gravity", "normal", "expected"), [
    ('"30 deg"', "up", 0.5, math.sqrt(3) / 2, "up"),
    ('"30 deg"', "down", 0.5, math.sqrt(3) / 2, "down"),
    ('"-30 deg"', "up", 0.5, math.sqrt(3) / 2, "down"),  # the same axis seen from its other end
    ('"-30 deg"', "down", 0.5, math.sqrt(3) / 2, "up"),
    ('"-30 deg"', "both", 0.5, math.sqrt(3) / 2, "both"),
    ('"0.5235987755982988 rad"', "up", 0.5, math.sqrt(3) / 2, "up"),  # pi/6
    ('"0 deg"', "down", 0.0, 1.0, "down"),
    ("0", "down", 0.0, 1.0, "down"),  # zero needs no unit
])  # fmt: skip
def test_incline_sets_gravity_and_normal_force(
    incline: str, direction: str, gravity: float, normal: float, expected: str
) -> None:
    text = ('[load]\nmass = "4 kg"\ndistance = "300 mm"\ntime = "1 s"\nfriction = 0.2\n'
            f'incline = {incline}\ndirection = "{direction}"\n'
            '[mechanism]\nkind = "rack_pinion"\npinion_diameter = "30 mm"\ninertia = 0\n')  # fmt: skip
    a = _axis(text).axis
    assert a is not None
    assert a.gravity == pytest.approx(4 * G * gravity, rel=1e-12, abs=1e-12)
    assert a.friction == pytest.approx(0.2 * 4 * G * normal, rel=1e-12)
    assert a.direction == expected


@pytest.mark.parametrize("incline", ['"90 deg"', '"-90 deg"', f'"{math.pi / 2!r} rad"'])
def test_a_vertical_axis_has_no_normal_force(incline: str) -> None:
    """No friction from a coefficient on a vertical axis: exactly 0, not ``mu m g cos(fl(pi / 2))`` = 5.4e-16 N,
    which the header printed as "friction 5.40e-16 N"."""
    text = ('[load]\nmass = "4 kg"\ndistance = "300 mm"\ntime = "1 s"\nfriction = 0.3\n'
            f'incline = {incline}\n'
            '[mechanism]\nkind = "rack_pinion"\npinion_diameter = "30 mm"\ninertia = 0\n')  # fmt: skip
    a = _axis(text).axis
    assert a is not None
    assert a.friction == 0.0
    assert a.gravity == pytest.approx(4 * G, rel=1e-15)


def test_friction_force_instead_of_a_coefficient() -> None:
    a = _axis(SCREW.replace("friction = 0.05", 'friction_force = "3 N"')).axis
    assert a is not None and a.friction == 3.0


def test_rotary_load_torques() -> None:
    p = _axis(ROT + 'torque = "0.2 N*m"\nfriction_torque = "10 mN*m"\nviscous = "0.01 N*m*s/rad"\n'
                    'direction = "down"\n')  # fmt: skip
    a = p.axis
    assert a is not None
    assert p.load_inertia == pytest.approx(1.2e-4, rel=1e-12)
    assert p.distance == pytest.approx(math.pi / 2, rel=1e-12)
    assert a.mechanism == "rotary" and not a.linear
    assert (a.r_eff, a.mass, a.mechanism_inertia) == (1.0, 0.0, 0.0)
    assert a.gravity == 0.2  # an unbalanced arm: opposes up, helps down
    assert a.friction == pytest.approx(0.01, rel=1e-12)
    assert a.viscous == 0.01
    assert a.direction == "down"
    assert (a.mechanism_efficiency, a.mechanism_back_efficiency) == (1.0, 1.0)


# ---- defaults ------------------------------------------------------------------------------------

_SIZE = {"ball_screw": 'lead = "10 mm"', "lead_screw": 'lead = "10 mm"', "belt": 'pulley_diameter = "40 mm"',
         "conveyor": 'pulley_diameter = "40 mm"', "rack_pinion": 'pinion_diameter = "40 mm"'}  # fmt: skip


def _linear(kind: str, extra: str = "") -> str:
    return (f'[load]\nmass = "1 kg"\ndistance = "0.1 m"\ntime = "1 s"\n[mechanism]\nkind = "{kind}"\n'
            f"{_SIZE[kind]}\ninertia = 0\n{extra}")  # fmt: skip


@pytest.mark.parametrize(("kind", "efficiency"), [
    ("ball_screw", 0.9), ("lead_screw", 0.4), ("belt", 0.95), ("rack_pinion", 0.9), ("conveyor", 0.95),
])  # fmt: skip
def test_default_efficiencies_of_the_documented_table(kind: str, efficiency: float) -> None:
    a = _axis(_linear(kind)).axis
    assert a is not None
    assert a.mechanism_efficiency == efficiency
    assert a.mechanism_back_efficiency == efficiency  # the lead screw without screw_diameter: too, and a note


def test_rotary_default_efficiency_and_an_override() -> None:
    a = _axis(ROT + "[mechanism]\nkind = \"rotary\"\n").axis
    b = _axis(ROT + "[mechanism]\nefficiency = 0.8\n").axis
    assert a is not None and b is not None
    assert (a.mechanism_efficiency, a.mechanism_back_efficiency) == (1.0, 1.0)
    assert (b.mechanism_efficiency, b.mechanism_back_efficiency) == (0.8, 0.8)  # back defaults to forward


def test_back_efficiency_defaults_to_the_given_forward_one_and_can_be_set() -> None:
    a = _axis(_linear("belt", 'efficiency = "85 %"\n')).axis
    b = _axis(_linear("ball_screw", "efficiency = 0.92\nback_efficiency = 0.8\n")).axis
    assert a is not None and b is not None
    assert (a.mechanism_efficiency, a.mechanism_back_efficiency) == (pytest.approx(0.85), pytest.approx(0.85))
    assert (b.mechanism_efficiency, b.mechanism_back_efficiency) == (0.92, 0.8)


def test_lead_screw_without_diameter_says_back_equals_forward() -> None:
    p = _axis(_linear("lead_screw"))
    assert p.notes == (
        "[mechanism] lead_screw: back efficiency taken equal to the forward efficiency 0.4 (give screw_diameter to "
        "derive it from the lead angle, or back_efficiency)",
    )


def test_lead_screw_back_efficiency_from_lead_angle_and_forward_efficiency() -> None:
    # 5 mm lead on a 12 mm screw: tan l = 5 / (12 pi); e_f = 0.4 -> tan(l + phi) = tan l / 0.4
    a = _axis(_linear("lead_screw", 'screw_diameter = "12 mm"\n').replace('lead = "10 mm"', 'lead = "5 mm"')).axis
    assert a is not None
    lam = math.atan(5 / (12 * math.pi))
    phi = math.atan(math.tan(lam) / 0.4) - lam
    assert a.mechanism_efficiency == 0.4
    assert a.mechanism_back_efficiency == pytest.approx(math.tan(lam - phi) / math.tan(lam), rel=1e-12)
    assert a.mechanism_back_efficiency < 0  # 7.6 deg lead angle, 10.8 deg friction angle: self-locking


def test_lead_screw_efficiencies_from_friction_coefficient() -> None:
    # a fast lead screw: 20 mm lead on 16 mm, mu 0.1 (tan l = 20 / (16 pi) -> 21.7 deg, phi = 5.7 deg)
    text = _linear("lead_screw", 'screw_diameter = "16 mm"\nfriction_coefficient = 0.1\n')
    a = _axis(text.replace('lead = "10 mm"', 'lead = "20 mm"')).axis
    assert a is not None
    lam, phi = math.atan(20 / (16 * math.pi)), math.atan(0.1)
    assert a.mechanism_efficiency == pytest.approx(math.tan(lam) / math.tan(lam + phi), rel=1e-12)
    assert a.mechanism_back_efficiency == pytest.approx(math.tan(lam - phi) / math.tan(lam), rel=1e-12)
    assert 0 < a.mechanism_back_efficiency < a.mechanism_efficiency < 1


# ---- axis or not ---------------------------------------------------------------------------------


def test_a_paper_move_file_has_no_axis_and_the_same_spec() -> None:
    req = parse_move_text(ROT)
    assert req.spec.axis is None
    assert req.spec == MoveSpec(load_inertia=1.2e-4, distance=math.pi / 2, move_time=0.060)


@pytest.mark.parametrize("extra", [
    '[coupling]\ngear_losses = true\n', '[mechanism]\nkind = "rotary"\n', 'direction = "both"\n',
])  # fmt: skip
def test_any_axis_key_gives_an_axis_with_gear_losses(extra: str) -> None:
    a = parse_move_text(ROT + extra).spec.axis
    assert a == AxisSpec(gear_losses=True, direction="both" if "direction" in extra else "up")


def test_gear_losses_false_turns_them_off() -> None:
    a = parse_move_text(ROT + 'torque = "0.1 N*m"\n[coupling]\ngear_losses = false\n').spec.axis
    assert a is not None and a.gear_losses is False and a.gravity == 0.1


def test_mechanism_kind_spellings() -> None:
    a = _axis(_linear("ball_screw").replace('"ball_screw"', '"Ball-Screw"')).axis
    assert a is not None and a.mechanism == "ball_screw"


@pytest.mark.skipif(not _linear_movespec_supported(), reason="MoveSpec does not take load_inertia = 0 yet (lead)")
def test_linear_move_file_builds_a_movespec() -> None:
    spec = parse_move_text(SCREW).spec
    assert spec.load_inertia == 0.0
    assert spec.distance == pytest.approx(0.2)
    assert spec.axis == _axis(SCREW).axis


def test_parse_distance_for_the_cli() -> None:
    assert parse_distance("200 mm", "belt", "--distance") == pytest.approx(0.2)
    assert parse_distance("90 deg", "rotary", "--distance") == pytest.approx(math.pi / 2)
    with pytest.raises(MoveFileError) as info:
        parse_distance("90 deg", "belt", "--distance")
    assert str(info.value) == (
        "--distance = '90 deg': an angle, but a belt moves its load along a length; give a length such as \"200 mm\""
    )


def test_inputs_echo_the_mechanism() -> None:
    req = parse_move_text(ROT + '[mechanism]\nkind = "rotary"\nefficiency = 0.7\n')
    assert req.inputs["mechanism.kind"] == "rotary"
    assert req.inputs["mechanism.efficiency"] == 0.7
    assert dataclasses.replace(req.spec, axis=None) == parse_move_text(ROT).spec


# --------------------------------------------------------------------------------------------------
# Errors: exact text (more in tests/hostile_cases/axis_files.py, through the command line)
# --------------------------------------------------------------------------------------------------

BELT = ('[load]\nmass = "1.5 kg"\ndistance = "500 mm"\ntime = "0.5 s"\n'
        '[mechanism]\nkind = "belt"\npulley_diameter = "40 mm"\ninertia = "0.2 kg*cm^2"\n')  # fmt: skip


@pytest.mark.parametrize(("text", "message"), [
    (BELT.replace('"1.5 kg"', '"-1.5 kg"'), "m.toml line 2: [load] mass = '-1.5 kg': must be >= 0"),
    (BELT.replace('"40 mm"', "0"), "m.toml line 7: [mechanism] pulley_diameter = 0: must be greater than zero"),
    (BELT + "efficiency = 1.01\n",
     "m.toml line 9: [mechanism] efficiency = 1.01: an efficiency must lie in (0, 1] (0.9 = 90 %)"),
    (BELT + "efficiency = -0.5\n",
     "m.toml line 9: [mechanism] efficiency = -0.5: an efficiency must lie in (0, 1] (0.9 = 90 %)"),
    (BELT + "back_efficiency = -2000\n",
     "m.toml line 9: [mechanism] back_efficiency = -2000: a back efficiency must lie in -1000 .. 1 (<= 0: "
     "self-locking)"),
    (ROT.replace('"90 deg"', '"0.2 m"'),
     "m.toml line 3: [load] distance = '0.2 m': a length, but the load is rotary (no [mechanism] kind); give an "
     'angle such as "90 deg", or set [mechanism] kind to one of ball_screw, lead_screw, belt, rack_pinion, conveyor'),
    (BELT.replace('"500 mm"', '"1 rad"'),
     "m.toml line 3: [load] distance = '1 rad': an angle, but a belt moves its load along a length; give a length "
     'such as "200 mm"'),
    (BELT.replace('"500 mm"', '"500 ms"'),
     "m.toml line 3: [load] distance = '500 ms': expected a length (m, mm, in), got a time (unit 'ms')"),
    (BELT.replace('"500 mm"', '"0 mm"'), "m.toml line 3: [load] distance = '0 mm': must be greater than zero"),
    (ROT + 'force = "1 N"\n',
     "m.toml line 5: [load] force = '1 N': a force needs a linear mechanism; a rotary load gives torque [N*m] (or "
     "set [mechanism] kind to one of ball_screw, lead_screw, belt, rack_pinion, conveyor)"),
    (BELT.replace('time = "0.5 s"', 'time = "0.5 s"\ntorque = "1 N*m"'),
     "m.toml line 5: [load] torque = '1 N*m': a belt load takes force = \"15 N\", not a torque [N*m]"),
    (BELT.replace('mass = "1.5 kg"\n', "").replace('time = "0.5 s"', 'time = "0.5 s"\nincline = "10 deg"'),
     "m.toml line 4: [load] incline = '10 deg': needs [load] mass (gravity acts on the moving mass), e.g. "
     'mass = "2 kg"'),
    (BELT.replace('time = "0.5 s"', 'time = "0.5 s"\nincline = "-91 deg"'),
     "m.toml line 5: [load] incline = '-91 deg': -91 deg is outside -90 .. 90 deg (0 = horizontal, 90 = vertical)"),
    (BELT.replace('time = "0.5 s"', 'time = "0.5 s"\nfriction = 2.5'),
     "m.toml line 5: [load] friction = 2.5: a friction coefficient must lie in 0 .. 2"),
    (BELT.replace('"belt"', '"blet"'),
     "m.toml line 6: [mechanism] kind = 'blet': unknown mechanism; did you mean 'belt'? (expected one of rotary, "
     "ball_screw, lead_screw, belt, rack_pinion, conveyor)"),
    (BELT + 'lead = "5 mm"\n',
     "m.toml line 9: [mechanism] lead = '5 mm': not used by a belt mechanism (lead is for ball_screw, lead_screw); "
     "a belt takes pulley_diameter"),
    (BELT.replace('time = "0.5 s"', 'time = "0.5 s"\nfriction = 0.1\nfriction_force = "2 N"'),
     "m.toml line 6: [load] friction_force = '2 N': give friction (a coefficient) or friction_force, not both"),
    (BELT.replace('inertia = "0.2 kg*cm^2"\n', ""),
     "m.toml line 5: [mechanism]: the belt's own inertia is missing: give inertia = \"0.05 kg*cm^2\" (at its input "
     "shaft) or pulley_mass (each of the belt's two pulleys, a solid disc of pulley_diameter); inertia = 0 "
     "neglects it"),
    (BELT.replace('"0.2 kg*cm^2"', '"-0.2 kg*cm^2"'),
     "m.toml line 8: [mechanism] inertia = '-0.2 kg*cm^2': must be >= 0"),
    (ROT + 'direction = "sideways"\n',
     "m.toml line 5: [load] direction = 'sideways': expected one of up, down, both"),
    (ROT + 'viscous = "1 N*s/m"\n',
     "m.toml line 5: [load] viscous = '1 N*s/m': expected a rotary viscous friction (N·m·s/rad), got a linear "
     "viscous friction (unit 'N*s/m')"),
    (BELT.replace('mass = "1.5 kg"\n', ""),
     'm.toml: [load] mass is missing (required with a belt; for example: mass = "2 kg")'),
    (BELT.replace('distance = "500 mm"\n', ""),
     'm.toml: [load] distance is missing (required; for example: distance = "200 mm")'),
    ("[mechanism]\nkind = \"belt\"\n",
     'm.toml: [load] distance is missing (required; for example: distance = "200 mm")'),
])  # fmt: skip
def test_error_messages(text: str, message: str) -> None:
    assert _error(text) == message
