"""``explain`` of a move file with a prescribed profile (``[profile] kind = "trapezoid"``): it explains the row
``rank`` gave (the profile's numbers and limits), says that it draws the time-optimal move only, and writes the
one picture that does not draw a move (the limits' utilisation).  Until this test it stopped with a traceback
(``'ProfileMove' object has no attribute 'stop_time'``) for every such file, one move or a cycle.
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
    assert data["profiles"] == {} and data["curves"] == {} and data["phases"] == {}
    assert any("prescribes a trapezoid profile" in n for n in data["notes"])
    assert any(a.startswith("The axis follows the prescribed trapezoid profile") for a in data["assumptions"])
    assert not any(a.startswith("The drive applies full voltage") for a in data["assumptions"])
    # the numbers are the ranking's row for the same file (the profile's move)
    rank = json.loads(runner.invoke(app, ["rank", str(path), "--db", bundled_db_url, "--json", "--expand",
                                          "--top", "100000"]).output)  # fmt: skip
    row = next(c for c in rank["candidates"] if c["part_number"] == part and c["coupling"] == data["coupling"]["kind"]
               and c.get("gearhead_part_number") == data["candidate"].get("gearhead_part_number"))  # fmt: skip
    for key in ("voltage", "peak_current", "rms_torque"):
        assert data["candidate"][key] == pytest.approx(row[key], rel=1e-12), key
    text = runner.invoke(app, args, env={"COLUMNS": "120"})
    assert text.exit_code == 0 and "Traceback" not in text.output
    assert "prescribes a trapezoid profile" in text.output
    assert "against prescribed profiles" not in text.output  # (the comparison is the optimal move's)
    out = tmp_path / "pictures"
    pics = runner.invoke(app, [*args, "--out", str(out)])
    assert pics.exit_code == 0, pics.output
    assert sorted(p.name for p in out.iterdir()) == ["explain_3_utilisation.png", "explain_3_utilisation.svg"]
