"""``motorsel explain`` in-process on the bundled catalogue: report, --json, --out pictures, exact errors."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from selection_helpers import MOVE_TOML, bundled_catalog, bundled_db_url, motor_rows  # noqa: F401
from typer.testing import CliRunner

from motorsel.cli import app

runner = CliRunner()


@pytest.fixture
def move_file(tmp_path: Path) -> Path:
    p = tmp_path / "move.toml"
    p.write_text(MOVE_TOML, encoding="utf-8")
    return p


def run(*args: object):
    return runner.invoke(app, ["explain", *[str(a) for a in args]])


def test_report_names_every_section(bundled_db_url: str, move_file: Path) -> None:  # noqa: F811
    res = run("maxon", "148867", move_file, "--gearhead", "maxon", "203115", "--db", bundled_db_url)
    assert res.exit_code == 0, res.output
    out = res.stdout
    for text in ("Datasheet values used", "Derived: T_m =", "Coupling: gearhead maxon 203115", "alpha_r =",
                 "Drive: supply", "Limits", "gearhead peak torque", "Verdict: not feasible",
                 "Other moves with this setup", "Direct drive:", "Assumptions",
                 "Inductance: L/R", "inductance is in the move", "2420 mNm"):  # fmt: skip
        assert text in out, text
    assert "inductance is neglected" not in out  # (the assumptions said so beside "solved in the move")


def test_json_matches_rank_and_has_curves(bundled_db_url: str, move_file: Path) -> None:  # noqa: F811
    res = run("maxon", "148867", move_file, "--json", "--db", bundled_db_url)
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert set(data["curves"]) == {"move", "speed_torque", "ratio_sweep", "series_sweep", "fig3"}
    assert data["candidate"]["coupling"] == "gear"
    ranked = runner.invoke(app, ["rank", str(move_file), "--json", "--top", "0", "--include-infeasible",
                                 "--kinds", "gear", "--vendor", "maxon", "--db", bundled_db_url])  # fmt: skip
    assert ranked.exit_code == 0, ranked.output
    theirs = next(c for c in json.loads(ranked.stdout)["candidates"] if c["part_number"] == "148867")
    for key in ("gear_ratio", "eta", "voltage", "peak_current", "min_move_time", "feasible", "reasons"):
        assert data["candidate"][key] == theirs[key], key
    # the gearheads of picture 3 are every compatible catalogue gearhead of this motor
    assert len(data["curves"]["ratio_sweep"]["gearheads"]["ratio"]) > 10


def test_out_writes_twelve_pictures(bundled_db_url: str, move_file: Path, tmp_path: Path) -> None:  # noqa: F811
    res = run("maxon", "148867", move_file, "--direct", "--out", tmp_path / "figs", "--db", bundled_db_url,
              "--distance", "180 deg", "--time", "80 ms", "--json")  # fmt: skip
    assert res.exit_code == 0, res.output
    assert len(list((tmp_path / "figs").glob("explain_*.png"))) == 6
    assert len(list((tmp_path / "figs").glob("explain_*.svg"))) == 6
    data = json.loads(res.stdout)
    assert data["move"]["distance"] == pytest.approx(math.pi, rel=1e-15) and data["move"]["move_time"] == 0.08


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("maxon", "148868"), "error: no maxon motor with part number '148868' in the catalogue; did you mean"),
        (("maxon", "148867", "--ratio", "-2"),
         "error: --ratio -2: expected a gear ratio > 0 (motor turns per load turn)"),
        (("maxon", "148867", "--ratio", "3", "--direct"),
         "error: --ratio and --direct: give at most one of --gearhead, --ratio, --direct"),
        (("maxon", "148867", "--gearhead", "maxon", "no-such"),
         "error: no such gearhead: maxon no-such is not in the catalogue (the gearheads of motor maxon 148867: "
         "`motorsel catalog gearheads maxon 148867`)"),
        (("maxon", "148867", "--gearhead", "maxon", "110308"),
         "error: gearhead maxon 110308 is not compatible with motor maxon 148867 (64 compatible gearheads in the "
         "catalogue; list them with `motorsel catalog gearheads maxon 148867`)"),
    ],
)  # fmt: skip
def test_errors_are_clean(bundled_db_url: str, move_file: Path, args, message) -> None:  # noqa: F811
    a = list(args)
    res = run(*a[:2], move_file, *a[2:], "--db", bundled_db_url)
    assert res.exit_code == 2
    assert res.stderr.replace("\n", " ").startswith(message), res.stderr
    assert "Traceback" not in res.output


def test_out_is_a_file(bundled_db_url: str, move_file: Path) -> None:  # noqa: F811
    res = run("maxon", "148867", move_file, "--out", move_file, "--db", bundled_db_url)
    assert res.exit_code == 2
    assert res.stderr.strip() == f"error: --out {str(move_file)!r}: is not a directory"


def test_verdict_names_what_was_not_checked(bundled_db_url: str, motor_rows) -> None:  # noqa: F811
    """Issue 11: a feasible candidate with unchecked limits is not just "feasible".  (Each motor explained on its
    own catalogue rows: the verdict is the motor's own.)"""
    examples = Path(__file__).resolve().parents[1] / "data" / "examples"
    # (FAULHABER's first on this move; with its winding warm the 1741U024CXR of earlier needs more than its
    # nominal voltage and is out)
    motor_rows("FAULHABER", "2237S012CXR")
    res = run("FAULHABER", "2237S012CXR", examples / "pick_and_place.toml", "--gearhead", "FAULHABER",
              "22F_R16:1", "--db", bundled_db_url)  # fmt: skip
    assert res.exit_code == 0, res.output
    data = json.loads(run("FAULHABER", "2237S012CXR", examples / "pick_and_place.toml", "--gearhead", "FAULHABER",
                          "22F_R16:1", "--db", bundled_db_url, "--json").stdout)  # fmt: skip
    assert data["candidate"]["feasible"] and len(data["candidate"]["unchecked"]) == 4
    assert ("Verdict: feasible, 4 limits not checked: gearhead inertia, winding temperature, ambient derating, "
            "gearhead input speed") in res.stdout.replace("\n", " ")  # fmt: skip
    # fully checked: the plain verdict
    motor_rows("maxon", "283833")
    res = run("maxon", "283833", examples / "pick_and_place.toml", "--db", bundled_db_url)
    assert "Verdict: feasible\n" in res.stdout
