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


def _top(name: str, catalog: CatalogArrays) -> list[dict]:
    r = rank(EXAMPLES / f"{name}.toml", catalog, top=10)
    assert r.feasible >= 10
    return r.candidates


def test_ball_screw_axis(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    top = _top("ball_screw_axis", bundled_catalog)
    assert {c["part_number"] for c in top[:4]} == {"3242G024CR", "3242G048CR"}  # smallest motor first
    for c in top:
        assert c["gear_ratio"] == pytest.approx(1.0, abs=1e-9)  # direct, or the ideal gear at its 1:1 end
        assert 3000 < c["peak_speed"] * RPM < 4000
        assert c["load_torque"] == pytest.approx(0.0284, rel=0.01)  # (15 N + 0.05 * 2.2 kg * g) * 10 mm/2pi / 0.9
        assert 1.1 <= c["peak_linear_speed"] / 0.5 <= 1.25  # the warm winding's softer line: 1.22


def test_ball_screw_load_torque_is_the_hand_formula(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    c = _top("ball_screw_axis", bundled_catalog)[0]
    force = 15.0 + 0.05 * 2.2 * 9.80665  # process force + friction on the whole moving mass [N]
    assert c["load_torque"] == pytest.approx(force * 0.01 / (2.0 * math.pi) / 0.9, rel=1e-12)


def test_vertical_lift(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    top = _top("vertical_lift", bundled_catalog)
    assert {c["part_number"] for c in top[:4]} == {"3056K024B", "2642W036CXR"}
    for c in top:
        assert 1.7 <= c["up"]["voltage"] / c["down"]["voltage"] <= 2.7  # lifting pays the warm winding's R i
        assert 0.3 <= c["holding_current"] <= 1.7
        assert c["down"]["energy_returned"] > 0.0
        assert c["gear_ratio"] == pytest.approx(1.0, abs=0.01)


def test_vertical_lift_load_torque_each_way_by_its_loss_law(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    # up, the motor lifts 3.3 kg through the screw (forward efficiency 0.9); down, the weight drives the screw
    # (back efficiency, by default the forward one): m g r / 0.9 against m g r 0.9, at the motor of a direct drive
    weight = 3.3 * 9.80665 * 0.005 / (2.0 * math.pi)
    for c in _top("vertical_lift", bundled_catalog):
        # the free gear at (or, with the warm winding's softer line, just above) its 1:1 end
        assert c["coupling"] in ("direct", "gear") and c["gear_ratio"] == pytest.approx(1.0, abs=0.01)
        assert c["up"]["load_torque"] == pytest.approx(weight / 0.9 / c["gear_ratio"], rel=1e-12)
        assert c["down"]["load_torque"] == pytest.approx(-weight * 0.9 / c["gear_ratio"], rel=1e-12)
        assert c["load_torque"] == c["up"]["load_torque"]


def test_belt_axis(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    top = _top("belt_axis", bundled_catalog)
    assert [c["part_number"] for c in top[:4]] == ["G40_KV070"] * 2 + ["G35_KV100"] * 2
    for c in top[:4]:
        assert c["gear_ratio"] <= 1.5
        assert c["peak_speed"] * RPM < 1000
        assert 60 <= c["inertia_ratio"] <= 115
    for c in top[4:]:
        assert c["vendor"] == "FAULHABER" and c["coupling"] == "gearhead" and 9 <= c["gear_ratio"] <= 14


def test_rack_gantry(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    top = _top("rack_gantry", bundled_catalog)
    assert {c["vendor"] for c in top} == {"Allied Motion"}
    for c in top:
        assert c["gear_ratio"] == pytest.approx(1.0, abs=1e-9)
        assert 30 <= c["inertia_ratio"] <= 70


def test_robot_arm(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    # at the temperature its own cycle gives the winding (145 degC, R +47 %) the free gear of maxon's EC-max 30
    # (283838, 283840) moves to ~160:1, where its RMS current is 99 % of the derated continuous current (at
    # 25 degC and its cold-optimal 137:1 it failed on heat); the T-MOTOR gimbal motors follow
    top = _top("robot_arm", bundled_catalog)
    assert [c["part_number"] for c in top[:3]] == ["283838", "283840", "G40_KV070"]
    for c in top[:2]:
        assert 150 <= c["gear_ratio"] <= 170
        assert 0.95 <= c["continuous_torque_utilisation"] <= 1.0
    for c in top:
        if c["coupling"] == "gear":
            assert c["gear_ratio"] / c["gear_ratio_unloaded"] == pytest.approx(1.6, abs=0.05)
            assert 2.3 <= c["up"]["voltage"] / c["down"]["voltage"] <= 2.6
        else:
            assert c["part_number"] in ("3056K024B", "110940") and 59 <= c["gear_ratio"] <= 159
