"""``explain`` of a move file with a prescribed profile (``[profile] kind = "trapezoid"``): it explains the row
``rank`` gave (the profile's numbers and limits) and shows the prescribed move itself -- its table (accelerate,
cruise, decelerate), pictures 1-3 and, for a cycle, 4-5 -- sampled from the profile
(:mod:`motorsel.core.moves.profile_path`, checked against the engine's exact integrals in
``tests/test_profile_path.py``), and beside it, in the comparison, the time-optimal move of the same motor and gear.
Until 2026-12-21 it stopped with a traceback (``'ProfileMove' object has no
attribute 'stop_time'``) for every such file.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from selection_helpers import bundled_catalog, bundled_db_url  # noqa: F401
from typer.testing import CliRunner

from motorsel.cli import app

REPO = Path(__file__).resolve().parents[1]
runner = CliRunner()

#: (example, motor explained: a ranked motor of the example, vendor maxon); pick_and_place has no [mechanism] (the
#: paper's bare inertia, explained as a plain axis, as its servo drive is)
CASES = [("ball_screw_axis", "272765"), ("cycle_pick_and_place", "283873"), ("pick_and_place", "283833")]


def _with_profile(tmp_path: Path, name: str) -> Path:
    text = (REPO / "data" / "examples" / f"{name}.toml").read_text()
    assert "[drive]" in text and "[profile]" not in text
    path = tmp_path / f"{name}_trapezoid.toml"
    path.write_text(text.replace("[drive]", '[profile]\nkind = "trapezoid"\n\n[drive]', 1))
    return path


@pytest.mark.parametrize(("name", "part"), CASES)
def test_explain_of_a_prescribed_profile(tmp_path: Path, bundled_db_url: str, name: str, part: str) -> None:  # noqa: F811
    path = _with_profile(tmp_path, name)
    args = ["explain", "maxon", part, str(path), "--db", bundled_db_url]
    data = json.loads(runner.invoke(app, [*args, "--json"]).output)
    assert data["move"]["profile"] == "trapezoid"
    # the comparison: the optimal move of the same motor and gear beside the profiles, the file's own (a 1/3
    # trapezoid) with the ranked numbers (the engine evaluated the same profile at the same ratio and winding)
    comp = data["profiles"]["moves"]
    assert len(comp) == len(data["phases"])
    first = comp[0]["rows"]
    assert set(first) == {"optimal", "trapezoid 1/3", "triangle"}
    if not name.startswith("cycle"):  # (a cycle's ranked voltage is its worst move's)
        assert first["trapezoid 1/3"]["voltage"] == pytest.approx(data["candidate"]["voltage"], rel=1e-9)
    for mv in comp:
        assert mv["rows"]["optimal"]["voltage"] <= mv["rows"]["trapezoid 1/3"]["voltage"]
    assert set(data["curves"]) >= {"move", "speed_torque"}
    assert any("prescribes the trapezoid profile" in n for n in data["notes"])
    assert not any("There is no move" in n for n in data["notes"])
    assert any(a.startswith("The axis follows the prescribed trapezoid profile") for a in data["assumptions"])
    assert not any(a.startswith("The drive applies full voltage") for a in data["assumptions"])
    # the numbers are the ranking's row for the same file (the profile's move)
    rank = json.loads(runner.invoke(app, ["rank", str(path), "--db", bundled_db_url, "--json", "--expand",
                                          "--top", "100000"]).output)  # fmt: skip
    row = next(c for c in rank["candidates"] if c["part_number"] == part and c["coupling"] == data["coupling"]["kind"]
               and c.get("gearhead_part_number") == data["candidate"].get("gearhead_part_number"))  # fmt: skip
    for key in ("voltage", "peak_current", "rms_torque"):
        assert data["candidate"][key] == pytest.approx(row[key], rel=1e-12), key
    # each move: a 1/3 trapezoid covers a quarter of the distance accelerating, half cruising, a quarter
    # decelerating (peak speed 1.5 d / T: the vendor formula); its peak current is the engine's
    assert len(data["phases"]) == (2 if name.startswith("cycle") else 1)
    for d, ph in data["phases"].items():
        assert ph["profile"] == "trapezoid"
        dist = ph["accelerate"]["distance"] + ph["cruise"]["distance"] + ph["brake"]["distance"]
        assert ph["accelerate"]["distance"] == pytest.approx(dist / 4, rel=1e-9)
        assert ph["cruise"]["distance"] == pytest.approx(dist / 2, rel=1e-9)
        assert ph["accel_end"] == pytest.approx(ph["stop_time"] / 3, rel=1e-12)
        assert ph["peak_load_speed"] == pytest.approx(1.5 * dist / ph["stop_time"], rel=1e-9)
        curve = data["curves"]["move"]["directions"][d]
        assert max(abs(v) for v in curve["current"]) == pytest.approx(ph["peak_current"], rel=1e-12)
    text = runner.invoke(app, args, env={"COLUMNS": "120"})
    assert text.exit_code == 0 and "Traceback" not in text.output
    assert "(the prescribed trapezoid profile)" in text.output and "cruise" in text.output
    assert "against prescribed profiles" in text.output
    out = tmp_path / "pictures"
    pics = runner.invoke(app, [*args, "--out", str(out)])
    assert pics.exit_code == 0, pics.output
    names = {"explain_1_move", "explain_2_speed_torque", "explain_3_utilisation"}
    if name.startswith("cycle"):
        names |= {"explain_4_cycle", "explain_5_energy"}
    assert sorted(p.name for p in out.iterdir()) == sorted(f"{n}.{x}" for n in names for x in ("png", "svg"))
