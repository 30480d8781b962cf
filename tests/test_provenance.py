"""The ``sources`` JSON of stored rows (motorsel.catalog.provenance): layout 2 writes the file and line once per
row and leaves empty keys out, loses nothing, and every reader accepts layout 1 (databases written by importer
versions 1 and 2) too.  Run on SQLite and PostgreSQL."""

from __future__ import annotations

import json
import math

import pytest
from catalog_db_helpers import backend_params, ec90, fv, make_url_for, parsed
from sqlalchemy import select, text

from motorsel.catalog import db
from motorsel.catalog.browse import show_row
from motorsel.catalog.locate import bundled_files
from motorsel.catalog.models import GEARHEAD_VALUE_COLUMNS, MOTOR_VALUE_COLUMNS, ImportBatch, Motor
from motorsel.catalog.parse import parse_file
from motorsel.catalog.provenance import SourcesText, compact_sources, dumps, expand_sources
from motorsel.catalog.records import CheckResult
from motorsel.catalog.store import _record_row, store_parsed
from motorsel.catalog.store_rows import check_dicts as _check_dicts
from motorsel.catalog.store_rows import checks_json as _checks_json
from motorsel.catalog.store_rows import new_row as _new_row

FULL = {
    "stall_torque": {"raw": "14600", "unit": "mNm", "column": "Stall torque [mNm]", "derived": False, "note": "",
                     "file": "maxon.csv", "line": 7},
    "stall_current": {"raw": "", "unit": "", "column": "", "derived": True, "note": "V/R (nominal voltage, R)",
                      "file": "maxon.csv", "line": 7},
    "mass": {"raw": "0,5", "unit": "kg", "column": "Gewicht", "derived": False, "note": "", "file": "other.csv",
             "line": 12},
    "vendor": {"raw": "", "unit": "", "column": "", "derived": False, "note": "constant of the profile",
               "file": "maxon.csv", "line": 7},
}  # fmt: skip


def test_checks_json_is_what_json_dumps_writes():
    from motorsel.catalog.records import CheckResult
    from motorsel.catalog.store_rows import checks_json as _checks_json

    checks = [CheckResult("power", 0.1 + 0.2, 3.0, 1e-300, True, "ok: µ \"q\""),
              CheckResult("back_emf", None, float("nan"), float("inf"), None, "not checked"),
              CheckResult("time_constant", 5.0, -float("inf"), 2.5e17, False, "FAILED")]  # fmt: skip
    assert _checks_json(checks) == json.dumps(_check_dicts(checks), separators=(",", ":"))
    assert _checks_json([]) == "[]"


def test_compact_layout_names_file_and_line_once_and_expands_to_every_key():
    compact = compact_sources(FULL, "maxon.csv", 7)
    assert compact == {
        "v": 2,
        "file": "maxon.csv",
        "line": 7,
        "fields": {
            "stall_torque": {"raw": "14600", "unit": "mNm", "column": "Stall torque [mNm]"},
            "stall_current": {"derived": True, "note": "V/R (nominal voltage, R)"},
            "mass": {"raw": "0,5", "unit": "kg", "column": "Gewicht", "file": "other.csv", "line": 12},
            "vendor": {"note": "constant of the profile"},
        },
    }
    assert expand_sources(json.loads(json.dumps(compact))) == FULL
    assert expand_sources(FULL) == FULL  # layout 1 is read as it is
    assert expand_sources({}) == {} and expand_sources(None) == {}


@pytest.mark.parametrize("path", [p for p, _ in bundled_files()], ids=lambda p: p.name)
def test_rows_written_directly_are_the_compact_layout_of_the_full_provenance(path):
    """The insert path writes the JSON text itself (SourcesText); it must be exactly the compact layout of the
    entries the merge path builds (_record_row), for every bundled file."""
    pf = parse_file(path)
    if pf.table == "compatibility":
        pytest.skip("no motor or gearhead rows")
    columns = MOTOR_VALUE_COLUMNS if pf.table == "motor" else GEARHEAD_VALUE_COLUMNS
    writer = SourcesText(pf.path.name)
    n_extra = 2 if pf.table == "motor" else 0  # checks, flagged
    for rec in pf.records:
        row = _new_row(rec, columns, writer, 1, pf.table == "motor")
        values, full = _record_row(rec, columns, pf.path.name)
        stored = json.loads(row[-2 - n_extra])
        assert stored == compact_sources(full, pf.path.name, rec.line)
        assert expand_sources(stored) == full
        assert list(row[: len(columns)]) == [values[c] for c in columns]
        assert json.loads(row[-3 - n_extra]) == sorted(k for k, s in full.items() if s["derived"])
        assert json.loads(row[-1 - n_extra]) == rec.extra and row[-1 - n_extra] == dumps(rec.extra)
        if pf.table == "motor":
            assert json.loads(row[-2]) == _check_dicts(rec.checks) and row[-1] is rec.flagged
            assert row[-2] == dumps(_check_dicts(rec.checks))  # the same bytes as the JSON encoder's


def test_checks_and_extra_text_are_the_json_encoders_for_any_number():
    """Numbers a stored row may hold (NaN, infinities, -0.0, tiny and huge ones, None) and text needing escapes."""
    numbers = [
        (math.nan, math.inf, -math.inf, None),
        (-0.0, 5e-324, 1.7976931348623157e308, True),
        (None, 0.1, 1 / 3, False),
    ]
    checks = [CheckResult("power", v, e, r, p, 'ok "quoted" \u00b5\n') for v, e, r, p in numbers]
    assert _checks_json(checks) == dumps(_check_dicts(checks))
    extra = {"Ambient temperature [\u00b0C]": "-40...+100 \u00b0C", 'a "b"': "\u20ac1\t", "": ""}
    assert SourcesText("f.csv").extra(extra) == dumps(extra) and SourcesText("f.csv").extra({}) == "{}"


@pytest.fixture(params=backend_params())
def engine(request, tmp_path):
    url, cleanup = make_url_for(request.param, tmp_path)
    eng = db.make_engine(url)
    db.ensure_schema(eng)
    yield eng
    eng.dispose()
    cleanup()


def _sources(engine, part: str = "597974"):
    with engine.connect() as conn:
        return conn.execute(select(Motor.sources).where(Motor.part_number == part)).scalar_one()


def test_a_stored_row_holds_its_file_name_once(engine):
    store_parsed(engine, parsed("maxon.csv", "motor", [ec90(line=5)]))
    with engine.connect() as conn:
        raw_text = conn.execute(text("SELECT CAST(sources AS TEXT) FROM motors")).scalar_one()
    assert raw_text.count("maxon.csv") == 1 and raw_text.count('"line"') == 1
    full = expand_sources(_sources(engine))
    assert full["stall_torque"] == {"raw": "14600", "unit": "mNm", "column": "stall_torque [mNm]", "derived": False,
                                    "note": "", "file": "maxon.csv", "line": 5}  # fmt: skip
    assert {s["file"] for s in full.values()} == {"maxon.csv"}


def test_rows_of_the_old_layout_are_read_merged_and_shown(engine):
    """A database written by importer version 2 holds layout 1: the same file again changes no row (and the
    row keeps its layout), a second file merges with it field by field, `catalog show` gives every entry."""
    store_parsed(engine, parsed("maxon.csv", "motor", [ec90(line=5)]))
    old_layout = expand_sources(_sources(engine))
    with db.write_transaction(engine) as conn:  # what importer version 2 wrote
        conn.execute(Motor.__table__.update().values(sources=old_layout))
        conn.execute(ImportBatch.__table__.update().values(import_format_version=2))
    res = store_parsed(engine, parsed("maxon.csv", "motor", [ec90(line=5)]))
    assert (res.status, res.unchanged, res.updated) == ("unchanged", 1, 0)
    assert _sources(engine) == old_layout
    shown = {f["field"]: f for f in show_row(engine, "maxon", "597974")["fields"]}
    assert (shown["stall_torque"]["raw"], shown["stall_torque"]["file"], shown["stall_torque"]["line"]) == (
        "14600", "maxon.csv", 5)  # fmt: skip

    second = ec90(line=9)
    del second.fields["mechanical_time_constant"]  # kept from maxon.csv
    second.fields["mass"] = fv(0.5, "500", "g", "Weight [g]")
    res = store_parsed(engine, parsed("other.csv", "motor", [second]))
    assert (res.status, res.updated) == ("updated", 1)
    stored = _sources(engine)
    assert stored["v"] == 2 and stored["file"] == "other.csv" and stored["line"] == 9
    full = expand_sources(stored)
    assert full["mechanical_time_constant"] == {**old_layout["mechanical_time_constant"], "file": "maxon.csv",
                                                "line": 5}  # fmt: skip
    assert full["mass"] == {"raw": "500", "unit": "g", "column": "Weight [g]", "derived": False, "note": "",
                            "file": "other.csv", "line": 9}  # fmt: skip
    shown = {f["field"]: f for f in show_row(engine, "maxon", "597974")["fields"]}
    assert (shown["mechanical_time_constant"]["file"], shown["mechanical_time_constant"]["line"]) == ("maxon.csv", 5)
    assert (shown["mass"]["raw"], shown["mass"]["file"], shown["mass"]["line"]) == ("500", "other.csv", 9)
