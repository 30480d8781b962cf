"""``rank`` and ``explain`` take ``--time``, ``--distance``, ``--inertia`` and ``--mass`` (issue 11): each is read
exactly as the same ``[load]`` key of the move file (one implementation, :func:`motorsel.move.load_move`'s
``load=``), so a ranking with an option is the ranking of the file with that value written in it; a bad value
is the file's one-line error naming the option instead of the line, and nothing is written."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from selection_helpers import bundled_db_url  # noqa: F401
from typer.testing import CliRunner

from motorsel.cli import app
from motorsel.move import load_move

EXAMPLES = Path(__file__).resolve().parents[1] / "data" / "examples"
PICK = EXAMPLES / "pick_and_place.toml"  # rotary: [load] inertia, distance = "90 deg", time = "60 ms"
SCREW = EXAMPLES / "ball_screw_axis.toml"  # a ball screw: [load] mass = "2 kg", distance = "200 mm"


def run(*args: object):
    return CliRunner().invoke(app, [str(a) for a in args])


def _edited(tmp_path: Path, source: Path, **values: str) -> Path:
    """A copy of ``source`` with ``[load]`` keys set to ``values`` (replaced where written, else added)."""
    head, rest = source.read_text(encoding="utf-8").split("[load]\n", 1)
    load, tail = rest.split("\n[", 1)  # the [load] table alone: [mechanism] has an inertia too
    for key, value in values.items():
        line = f'{key} = "{value}"'
        load, n = re.subn(rf"(?m)^{key}\s*=.*$", line, load, count=1)
        if not n:
            load = f"{line}\n{load}"
    f = tmp_path / f"edited_{source.name}"
    f.write_text(f"{head}[load]\n{load}\n[{tail}", encoding="utf-8")
    return f


def _ranking(*args: object) -> dict:
    res = run("rank", *args, "--json", "--top", "20")
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    data["move"].pop("source")
    return data


@pytest.mark.parametrize(
    ("source", "values"),
    [
        (PICK, {"time": "0.3 s", "distance": "180 deg"}),
        (PICK, {"inertia": "5 kg*cm^2"}),
        (SCREW, {"mass": "5 kg", "distance": "150 mm"}),
        (SCREW, {"inertia": "2 kg*cm^2"}),  # a linear axis: an inertia at the screw's input, added to its own
    ],
)
def test_an_option_ranks_as_the_file_with_that_value(bundled_db_url: str, tmp_path: Path, source, values) -> None:  # noqa: F811
    options = [a for key, value in values.items() for a in (f"--{key}", value)]
    with_options = _ranking(source, *options, "--db", bundled_db_url)
    written = _ranking(_edited(tmp_path, source, **values), "--db", bundled_db_url)
    assert with_options == written
    assert with_options != _as_written(source, bundled_db_url)  # the option changed the ranking


_WRITTEN: dict[tuple[Path, str], dict] = {}


def _as_written(source: Path, db: str) -> dict:
    """The ranking of the example as written (the same for the cases of one example: ranked once)."""
    if (source, db) not in _WRITTEN:
        _WRITTEN[source, db] = _ranking(source, "--db", db)
    return _WRITTEN[source, db]


def test_the_values_in_si_and_the_header_note(bundled_db_url: str) -> None:  # noqa: F811
    request = load_move(SCREW, load={"mass": "5 kg", "distance": "150 mm", "time": None})
    assert request.spec.distance == pytest.approx(0.15)
    assert request.spec.axis.mass == pytest.approx(5.0 + 0.2)  # + the file's [mechanism] moving_mass = "200 g"
    assert request.origins["load.mass"] == "--mass" and request.inputs["load.mass"] == "5 kg"
    res = run("rank", PICK, "--time", "0.3 s", "--top", "1", "--db", bundled_db_url)
    assert res.exit_code == 0, res.output
    lines = res.stdout.splitlines()
    assert "in 0.3 s (300 ms)" in lines[0]
    assert lines[1] == "Note: --time '0.3 s' in place of the move file's [load] time = '60 ms'"


@pytest.mark.parametrize(
    ("source", "option", "value", "message"),
    [
        (PICK, "--time", "0.3 x", "error: --time = '0.3 x': unit 'x' is not a known unit; expected a time (s, ms)"),
        (PICK, "--time", "-1 s", "error: --time = '-1 s': must be greater than zero"),
        (PICK, "--time", "1e-300 s", "error: --time = '1e-300 s': 1e-300 in SI is outside the supported range "
         "1e-12 s .. 1e+09 s (a unit error?)"),
        (PICK, "--distance", "150 mm", "error: --distance = '150 mm': a length, but the load is rotary (no "
         "[mechanism] kind); give an angle such as \"90 deg\", or set [mechanism] kind to one of ball_screw, "
         "lead_screw, belt, rack_pinion, conveyor"),
        (SCREW, "--distance", "90 deg", "error: --distance = '90 deg': an angle, but a ball_screw moves its load "
         "along a length; give a length such as \"200 mm\""),
        (PICK, "--inertia", "5 kg", "error: --inertia = '5 kg': expected an inertia (kg·m², gcm², oz-in-s²), got a "
         "mass (unit 'kg')"),
        (PICK, "--mass", "2 kg", "error: --mass = '2 kg': a mass needs a linear mechanism: set [mechanism] kind to "
         "one of ball_screw, lead_screw, belt, rack_pinion, conveyor (a rotary load gives its inertia)"),
        (SCREW, "--mass", "10 A", "error: --mass = '10 A': expected a mass (kg, g, oz), got a current (unit 'A')"),
    ],
)  # fmt: skip
@pytest.mark.parametrize("command", ["rank", "explain"])
def test_a_bad_value_is_one_line_naming_the_option(tmp_path: Path, command, source, option, value, message) -> None:
    out = tmp_path / "out.json"
    head = ("rank", source, "--export", out) if command == "rank" else ("explain", "maxon", "148867", source)
    res = run(*head, option, value, "--db", f"sqlite:///{tmp_path / 'never-opened.sqlite'}")
    assert res.exit_code == 2, res.output
    assert res.stderr.splitlines() == [message] and res.stdout == ""
    assert not out.exists() and not (tmp_path / "never-opened.sqlite").exists()  # read before any work


def _explained(db: str, *args: object) -> dict:
    """``explain maxon 283860 ARGS --json``: its candidate and its move (without the file's name)."""
    res = run("explain", "maxon", "283860", *args, "--json", "--db", db)
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    data["move"].pop("source")
    return data["candidate"] | {"move": data["move"]}


def test_explain_takes_the_same_options(bundled_db_url: str, tmp_path: Path) -> None:  # noqa: F811
    def explained(*args: object) -> dict:
        return _explained(bundled_db_url, *args)

    with_option = explained(SCREW, "--mass", "5 kg")
    assert with_option == explained(_edited(tmp_path, SCREW, mass="5 kg"))
    assert with_option["move"]["axis"]["mass"] == pytest.approx(5.2)


def test_explain_takes_the_drive_options_of_rank(bundled_db_url: str, tmp_path: Path) -> None:  # noqa: F811
    """``explain --drive servo --current-max --voltage-max``, as ``rank`` takes them (``rank --drive servo`` then
    ``explain`` explained the voltage drive: it had no such option): the candidate of the file with them written
    in its ``[drive]``, and rank's own row."""

    def explained(*args: object) -> dict:
        return _explained(bundled_db_url, *args)

    opts = ("--drive", "servo", "--current-max", "8 A", "--voltage-max", "36 V")
    with_options = explained(SCREW, *opts)
    text = SCREW.read_text(encoding="utf-8").replace('voltage_max = "48 V"\ncurrent_max = "10 A"\n',
                                                     'voltage_max = "36 V"\ncurrent_max = "8 A"\nmode = "servo"\n')
    assert 'mode = "servo"' in text
    edited = tmp_path / "servo_ball_screw.toml"
    edited.write_text(text, encoding="utf-8")
    assert with_options == explained(edited)
    assert with_options["drive_mode"] == "servo" and with_options["move"]["current_max"] == 8.0
    ranked = json.loads(run("rank", SCREW, *opts, "--json", "--expand", "--top", "0", "--include-infeasible",
                            "--kinds", "gear,gearhead,direct", "--db", bundled_db_url).stdout)  # fmt: skip
    row = next(c for c in ranked["candidates"] if c["part_number"] == "283860"
               and c["coupling"] == with_options["coupling"]
               and c.get("gearhead_part_number") == with_options.get("gearhead_part_number"))  # fmt: skip
    assert row["voltage"] == with_options["voltage"]
