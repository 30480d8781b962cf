"""The real-axis examples of ``data/examples`` show what their comments claim (bundled catalogue, top ten)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401

from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.selection import rank

EXAMPLES = Path(__file__).resolve().parents[1] / "data" / "examples"
RPM = 60.0 / (2.0 * math.pi)


_RANKED: dict[tuple, list[dict]] = {}


def _top(name: str, catalog: CatalogArrays, **kw) -> list[dict]:
    """The table's ten rows (one per motor) of example ``name`` (ranked once per module for the same arguments:
    several tests read the same ranking; the rows are only read)."""
    key = (name, id(catalog), tuple(sorted(kw.items())))
    if key not in _RANKED:
        r = rank(EXAMPLES / f"{name}.toml", catalog, top=10, **kw)
        assert r.motors_ranked >= 10
        rows = r.rows
        assert len({(c["vendor"], c["part_number"]) for c in rows}) == 10
        assert {c["coupling"] for c in r.candidates} <= {"gearhead", "direct"}  # buyable parts only
        _RANKED[key] = rows
    return _RANKED[key]


def _checked_first(rows: list[dict]) -> None:
    checked = [not c["unchecked"] for c in rows]
    assert checked == sorted(checked, reverse=True)


def test_ball_screw_axis(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    top = _top("ball_screw_axis", bundled_catalog)
    # fully checked first (maxon), then the smaller FAULHABER 3242G / 2657W whose winding is not checked
    assert [c["part_number"] for c in top[:4]] == ["272765", "283869", "DCX26L01GBKL598", "DCX26L01GBKL620"]
    assert all(not c["unchecked"] for c in top[:4]) and all(c["unchecked"] for c in top[4:])
    assert {c["part_number"][:5] for c in top[4:]} == {"3242G", "2657W"}
    loose = _top("ball_screw_axis", bundled_catalog, allow_unchecked=True)
    assert {c["part_number"] for c in loose[:3]} == {"3242G024CR", "3242G018CR", "3242G036CR"}  # smallest first
    for c in top:
        assert c["coupling"] == "direct" and c["required_ratio"] == pytest.approx(1.0, abs=1e-9)
        assert 3000 < c["peak_speed"] * RPM < 4000
        assert c["load_torque"] == pytest.approx(0.0284, rel=0.01)  # (15 N + 0.05 * 2.2 kg * g) * 10 mm/2pi / 0.9
        assert 1.05 <= c["peak_linear_speed"] / 0.5 <= 1.25  # the warm winding's softer line


def test_ball_screw_load_torque_is_the_hand_formula(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    c = _top("ball_screw_axis", bundled_catalog)[0]
    force = 15.0 + 0.05 * 2.2 * 9.80665  # process force + friction on the whole moving mass [N]
    assert c["load_torque"] == pytest.approx(force * 0.01 / (2.0 * math.pi) / 0.9, rel=1e-12)


def test_vertical_lift(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    top = _top("vertical_lift", bundled_catalog)
    assert [c["part_number"] for c in top[:4]] == ["236670", "236662", "272770", "272768"]
    assert all(c["vendor"] == "maxon" and not c["unchecked"] for c in top)
    for c in top:
        assert 1.25 <= c["up"]["voltage"] / c["down"]["voltage"] <= 2.4  # lifting pays the warm winding's R i
        assert 0.2 <= c["holding_current"] <= 0.9
        assert c["down"]["energy_returned"] > 0.0
        assert c["gear_ratio"] == pytest.approx(1.0, abs=0.01)
    loose = _top("vertical_lift", bundled_catalog, allow_unchecked=True)
    assert loose[0]["part_number"] == "3056K024B" and loose[0]["unchecked"]


def test_vertical_lift_load_torque_each_way_by_its_loss_law(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    # up, the motor lifts 3.3 kg through the screw (forward efficiency 0.9); down, the weight drives the screw
    # (back efficiency, by default the forward one): m g r / 0.9 against m g r 0.9, at the motor of a direct drive
    weight = 3.3 * 9.80665 * 0.005 / (2.0 * math.pi)
    for c in _top("vertical_lift", bundled_catalog):
        assert c["coupling"] == "direct" and c["gear_ratio"] == 1.0
        assert c["up"]["load_torque"] == pytest.approx(weight / 0.9 / c["gear_ratio"], rel=1e-12)
        assert c["down"]["load_torque"] == pytest.approx(-weight * 0.9 / c["gear_ratio"], rel=1e-12)
        assert c["load_torque"] == c["up"]["load_torque"]


def test_belt_axis(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    top = _top("belt_axis", bundled_catalog)
    _checked_first(top)
    assert [c["part_number"] for c in top[:5]] == ["283873", "272765", "283869", "G40_KV070", "G35_KV100"]
    for c in top[:3]:
        assert not c["unchecked"] and c["coupling"] == "gearhead" and 3.5 <= c["gear_ratio"] <= 6
        assert c["required_ratio"] < c["gear_ratio"]
    for c in top[3:5]:
        assert c["coupling"] == "direct" and c["peak_speed"] * RPM < 1000 and 90 <= c["inertia_ratio"] <= 115
    for c in top[5:]:
        assert c["vendor"] == "FAULHABER" and c["coupling"] == "gearhead" and 9 <= c["gear_ratio"] <= 14
    loose = _top("belt_axis", bundled_catalog, allow_unchecked=True)
    assert [c["part_number"] for c in loose[:2]] == ["G40_KV070", "G35_KV100"]


def test_rack_gantry(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    top = _top("rack_gantry", bundled_catalog)
    _checked_first(top)
    assert [c["part_number"] for c in top[:2]] == ["283873", "283869"]
    direct = [c for c in top if c["coupling"] == "direct"]
    assert {c["vendor"] for c in direct} == {"Allied Motion"} and len(direct) == 7
    for c in direct:
        assert c["unchecked"] and 39 <= c["inertia_ratio"] <= 110


def test_robot_arm(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    # maxon motors on catalogue planetaries, every limit checked; the gravity torque pushes the ratio each motor
    # needs (its ideal gear's, the least voltage at its own winding) to ~1.8x the paper's unloaded optimum (1.6x
    # before the ratio was searched at its own winding: 236670's 43.7:1 needed 17.49 V, its 49.9:1 17.17 V)
    top = _top("robot_arm", bundled_catalog)
    assert [c["part_number"] for c in top[:4]] == ["236670", "236662", "272770", "272768"]
    assert [c["gearhead_part_number"] for c in top[:4]] == ["166939", "166939", "326665", "326665"]
    assert all(c["vendor"] == "maxon" and not c["unchecked"] for c in top)
    for c in top[:4]:
        assert 49 <= c["required_ratio"] <= 69
        assert c["required_ratio"] / c["gear_ratio_unloaded"] == pytest.approx(1.8, abs=0.05)
        assert 2.5 <= c["up"]["voltage"] / c["down"]["voltage"] <= 2.9
        assert c["holding_current"] > 0
