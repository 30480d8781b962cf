"""Every move file in ``data/examples`` runs on the bundled catalogue and shows what its comment claims."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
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
def test_example_runs_in_the_cli(path: Path, bundled_db_url: str, tmp_path: Path) -> None:  # noqa: F811
    """The table, and the ``rank --json`` document written by the same run (``--export``: ``write_json`` of the
    same ``to_json_dict`` that ``--json`` prints, without ``print_json``'s fallback for non-JSON types)."""
    text = path.read_text(encoding="utf-8")
    assert text.startswith("# "), "each example starts with a comment saying what it shows"
    assert "What you see" in text
    out = tmp_path / "rank.json"
    res = CliRunner().invoke(app, ["rank", str(path), "--db", bundled_db_url, "--export", str(out)],
                             catch_exceptions=False)  # fmt: skip
    assert res.exit_code == 0, res.output
    assert "candidates evaluated" in res.stdout
    doc = json.loads(out.read_text(encoding="utf-8"))
    assert doc["feasible"] > 0
    assert doc["candidates"][0]["rank"] == 1


def test_pick_and_place(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    r = rank(EXAMPLES / "pick_and_place.toml", bundled_catalog)
    rows = r.rows
    assert len(rows) == 30 and len({(x["vendor"], x["part_number"]) for x in rows}) == 30  # one row per motor
    assert {x["coupling"] for x in r.candidates} <= {"gearhead", "direct"}  # buyable parts only
    first = rows[0]
    assert (first["part_number"], first["gearhead_part_number"]) == ("283835", "407883")  # EC-max 16 + GP 16
    assert first["unchecked"] == [] and first["binding_limit"] == "gearhead peak torque"
    assert 0.1 <= first["margin"] < 0.11 and first["gear_ratio"] == pytest.approx(19.2, rel=0.01)
    # (the least voltage at its own winding: 22.55 V at 24.1:1, 22.67 V at 22.5:1, which the fixed point of the
    # ratio searched at the last pass's winding gave before 2026-12-22)
    assert first["required_ratio"] == pytest.approx(24.1, rel=0.01)
    # the fully checked motors first, then the ones with a limit not checked (FAULHABER 2237S from there)
    checked = [not x["unchecked"] for x in rows]
    assert checked == sorted(checked, reverse=True)
    full = rank(EXAMPLES / "pick_and_place.toml", bundled_catalog, top=0).rows
    faulhaber = next(x for x in full if x["vendor"] == "FAULHABER")
    assert faulhaber["unchecked"] and faulhaber["motor_rank"] > 30 and faulhaber["P_m"] < 10
    assert all(not x["unchecked"] for x in full[: faulhaber["motor_rank"] - 1])
    loose = rank(EXAMPLES / "pick_and_place.toml", bundled_catalog, top=5, allow_unchecked=True).rows
    assert [x["part_number"] for x in loose[:2]] == ["283835", "2237S012CXR"]
    assert all(0.9 <= x["continuous_torque_utilisation"] <= 0.95 for x in rows[:10])  # near the continuous rating
    reasons = r.rejected_by_reason()
    top4 = list(reasons)[:4]
    assert "peak current above the drive limit" in top4
    assert "average dissipation above the motor's thermal limit" in top4
    # the dwell makes the thermal check run: almost every candidate is checked for it
    assert r.move.dwell == pytest.approx(0.140)
    assert r.unchecked_by_reason().get("average dissipation above the motor's thermal limit", 0) < 0.01 * r.evaluated


def test_pick_and_place_margin_rejects_the_ec_max_16_283833(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    """Within every limit but 7.87 % from the heat limit: rejected at the default 10 %, #1 with --margin 0."""
    r = rank(EXAMPLES / "pick_and_place.toml", bundled_catalog, include_infeasible=True, top=0)
    # that candidate's record among the listed ones (not all 86 000 records built to find it)
    e, m, p = r.engine, r.catalog.motors, r.catalog.pairs
    gh = np.where(e.pair_index >= 0, p.part_number[np.maximum(e.pair_index, 0)], None)
    (i,) = np.flatnonzero((m.part_number[e.motor_index] == "283833") & (gh == "407883"))
    assert i in r.member_indices()
    c = r.candidate(int(i))
    assert (c["part_number"], c["gearhead_part_number"]) == ("283833", "407883")
    assert not c["feasible"] and c["rank"] is None
    assert c["reasons"] == ["margin 7.87% < 10% on average motor dissipation (5.16 W of 5.6 W)"]
    zero = rank(EXAMPLES / "pick_and_place.toml", bundled_catalog, margin=0.0).rows[0]
    assert (zero["part_number"], zero["gearhead_part_number"], zero["feasible"]) == ("283833", "407883", True)
    assert zero["margin"] == pytest.approx(c["margin"], rel=1e-12)


def test_disk_drive_seek(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    r = rank(EXAMPLES / "disk_drive_seek.toml", bundled_catalog)
    rows = r.rows
    assert r.move.objective == "peak"
    assert {x["coupling"] for x in rows} == {"gear"}  # "gear" asked for in kinds: the ideal gear is ranked
    assert all(x["more_couplings"] == 1 for x in rows)  # and each motor's direct coupling, behind it
    peak = [x["input_power_peak"] for x in rows]
    assert peak == sorted(peak) and 190 < peak[0] < 195
    assert all(x["unchecked"] == [] for x in rows)
    assert all(3.5 <= x["gear_ratio"] <= 3.7 and 0.35 <= x["eta"] <= 0.4 and x["tau_s"] < 4 for x in rows)
    loose = rank(EXAMPLES / "disk_drive_seek.toml", bundled_catalog, allow_unchecked=True).rows
    assert loose[0]["input_power_peak"] < 0.8 * peak[0] and loose[0]["unchecked"]
    assert all(2.0 <= x["gear_ratio"] <= 5.2 for x in loose)
    # the moves are solved with the winding inductance (issue 10): no row carries the "L/R neglected" flag, and
    # the maxon EC 496655 and 539487, third to sixth without L (their L / R is 22-26 % of the move), are not listed
    assert not any("inductance (L/R" in u for x in loose for u in x["unchecked"])
    assert not {"496655", "539487"} & {x["part_number"] for x in loose}
    assert next(iter(r.rejected_by_reason())) == "supply voltage above the limit"


def test_series_resistance_pays(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    auto = rank(EXAMPLES / "series_resistance_slow_move.toml", bundled_catalog)
    none = rank(EXAMPLES / "series_resistance_slow_move.toml", bundled_catalog, series_resistance="none")
    best_auto, best_none = auto.rows[0], none.rows[0]
    assert auto.request.margin == 0.0  # the file asks for none: motors that need all their nominal voltage
    assert best_auto["rho"] > 0.5
    assert best_none["rho"] == 0.0
    assert best_auto["P_m"] < 0.9 * best_none["P_m"]  # a smaller motor makes the move
    assert auto.feasible > none.feasible
    assert all(x["tau_s"] > 50 for x in auto.rows[:2])
    assert best_none["part_number"].startswith("DCX14L") and 2.5 < best_none["required_ratio"] < 3.5
    # at the default margin "auto" sizes each resistor for it: every feasible candidate on a resistor keeps 10 % on
    # every limit, and the DCX 16 S, which need all their nominal voltage on the best resistor, are not among them
    tight = rank(EXAMPLES / "series_resistance_slow_move.toml", bundled_catalog, margin=0.1, top=0)
    sized = [x for x in tight.candidates if x["feasible"] and x["rho"] > 0]
    assert len(sized) >= 10 and all(x["margin"] >= 0.1 - 1e-9 for x in sized)
    assert not any(x["part_number"].startswith("DCX16S") for x in sized)


def test_direct_drive_table(bundled_catalog: CatalogArrays) -> None:  # noqa: F811
    r = rank(EXAMPLES / "direct_drive_table.toml", bundled_catalog)
    c = r.rows
    assert {x["coupling"] for x in r.candidates} == {"direct"}
    assert all(x["gear_ratio"] == 1.0 and x["required_ratio"] > 1.4 for x in c)
    assert all(x["eta"] < 0.1 and x["fit"] > 1.0 for x in c)
    assert all(x["P_m"] > 3 * x["P_l"] for x in c)
    # fully checked first: big maxon motors far below their nominal voltage
    assert {x["vendor"] for x in c} == {"maxon"} and all(not x["unchecked"] for x in c)
    assert all(x["voltage_fraction"] <= 0.15 for x in c)
    # the torque and gimbal motors that suit the table lack max speed and winding data: first with allow_unchecked
    loose = rank(EXAMPLES / "direct_drive_table.toml", bundled_catalog, allow_unchecked=True).rows
    assert {x["vendor"] for x in loose} <= {"Allied Motion", "T-MOTOR"}  # torque and gimbal motors
    assert all(x["eta"] < 0.05 and x["P_m"] < 100 and x["unchecked"] for x in loose)
    assert sorted(x["fit"] for x in loose)[len(loose) // 2] > 1.5  # giving up the gear costs most of them dearly
    assert all(x["voltage_fraction"] <= 1.0 for x in loose)  # within nominal voltage (no thermal data to go beyond)
    assert r.move.dwell == pytest.approx(0.35)
