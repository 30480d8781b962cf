"""Every move file in ``data/examples`` runs on the bundled catalogue and shows what its comment claims."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401
from typer.testing import CliRunner

from motorsel.cli import app
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.selection import rank

EXAMPLES = Path(__file__).resolve().parents[1] / "data" / "examples"
FILES = sorted(EXAMPLES.glob("*.toml"))


def test_the_four_examples_exist() -> None:
    names = {p.stem for p in FILES}
    assert {"pick_and_place", "disk_drive_seek", "series_resistance_slow_move", "direct_drive_table"} <= names


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_example_runs_in_the_cli(path: Path, bundled_db_url: str) -> None:  # noqa: F811
    text = path.read_text(encoding="utf-8")
    assert text.startswith("# "), "each example starts with a comment saying what it shows"
    assert "What you see" in text
    res = CliRunner().invoke(app, ["rank", str(path), "--db", bundled_db_url], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    assert "candidates evaluated" in res.output
    doc = json.loads(
        CliRunner().invoke(app, ["rank", str(path), "--db", bundled_db_url, "--json"], catch_exceptions=False).output
    )
    assert doc["feasible"] > 0
    assert doc["candidates"][0]["rank"] == 1


def test_pick_and_place(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    r = rank(EXAMPLES / "pick_and_place.toml", bundled_catalog)
    c = r.candidates
    assert len(c) == 30
    assert all(2.0 < x["P_m"] < 10.0 for x in c)  # 5-9 W class motors
    assert all(10.0 <= x["gear_ratio"] <= 23.0 for x in c)
    assert {"maxon", "FAULHABER"} <= {x["vendor"] for x in c}
    rated = [x["continuous_torque_utilisation"] for x in c if x["continuous_current"] > 0]
    assert all(u <= 1.0 + 1e-9 for u in rated) and sum(u >= 0.85 for u in rated) >= 0.8 * len(rated)
    gearheads = [x for x in c if x["coupling"] == "gearhead"]
    assert len(gearheads) > 10 and any(x["fit"] > 1.1 for x in gearheads)
    full = rank(EXAMPLES / "pick_and_place.toml", bundled_catalog, top=0).candidates
    first_direct = next(x for x in full if x["coupling"] == "direct")
    assert first_direct["rank"] > 30 and first_direct["vendor"] == "T-MOTOR"
    reasons = r.rejected_by_reason()
    top4 = list(reasons)[:4]
    assert "peak current above the drive limit" in top4
    assert "average dissipation above the motor's thermal limit" in top4
    # the dwell makes the thermal check run: almost every candidate is checked for it
    assert r.move.dwell == pytest.approx(0.140)
    assert r.unchecked_by_reason().get("average dissipation above the motor's thermal limit", 0) < 0.01 * r.evaluated


def test_disk_drive_seek(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    r = rank(EXAMPLES / "disk_drive_seek.toml", bundled_catalog)
    c = r.candidates
    assert r.move.objective == "peak"
    peak = [x["input_power_peak"] for x in c]
    assert peak == sorted(peak)
    assert all(x["gear_ratio"] <= 6.0 for x in c)
    assert all(0.2 <= x["eta"] <= 0.4 for x in c)
    assert all(x["tau_s"] < 10 for x in c)
    # solved with the winding inductance (issue 10): no candidate carries the "L/R neglected" flag, and the maxon
    # EC 496655 and 539487, third to sixth without L (their L / R is 22-26 % of the move), are out of the top ten
    assert not any("inductance (L/R" in u for x in c for u in x["unchecked"])
    assert not {"496655", "539487"} & {x["part_number"] for x in c}
    assert next(iter(r.rejected_by_reason())) == "supply voltage above the limit"


def test_series_resistance_pays(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    auto = rank(EXAMPLES / "series_resistance_slow_move.toml", bundled_catalog)
    none = rank(EXAMPLES / "series_resistance_slow_move.toml", bundled_catalog, series_resistance="none")
    best_auto, best_none = auto.candidates[0], none.candidates[0]
    assert best_auto["rho"] > 0.5
    assert best_none["rho"] == 0.0
    assert best_auto["P_m"] < 0.9 * best_none["P_m"]  # a smaller motor makes the move
    assert auto.feasible > none.feasible
    assert all(x["tau_s"] > 50 for x in auto.candidates[:2])


def test_direct_drive_table(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    r = rank(EXAMPLES / "direct_drive_table.toml", bundled_catalog)
    c = r.candidates
    assert {x["coupling"] for x in c} == {"direct"}
    assert all(x["gear_ratio"] == 1.0 for x in c)
    assert all(x["eta"] < 0.05 and x["fit"] > 1.0 for x in c)
    assert sorted(x["fit"] for x in c)[len(c) // 2] > 1.5  # giving up the gear costs most of them dearly
    assert all(x["P_m"] > 3 * x["P_l"] for x in c)
    assert {x["vendor"] for x in c} <= {"Allied Motion", "T-MOTOR"}  # torque and gimbal motors
    assert all(x["voltage_fraction"] <= 1.0 for x in c)  # within their nominal voltage (no thermal data to go beyond)
    assert r.move.dwell == pytest.approx(0.35)
