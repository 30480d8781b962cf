"""Text from files on the terminal and in spreadsheets (issue "Hardening", points 9, 10 and 16).

* 9: terminal control sequences (ESC, OSC ``ESC ] ... BEL``, CSI ``ESC [``, C1 CSI ``0x9b``, DEL) in catalogue
  names, cell values and file names reached the terminal raw from ``catalog list``, ``rank`` and error
  messages; now every console of the CLI shows them escaped (``\\x1b``), and JSON output holds none.
* 10: ``catalog export`` (and the rejected-rows CSV of ``import --on-error skip``) wrote formula-looking text
  unescaped; every CSV writer now goes through :func:`motorsel.safetext.defuse_cell`.
* 16: ``explain --out`` with a part number holding matplotlib math text (``$\\foo{$``) crashed in the
  mathtext parser; names are drawn as plain text.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
from pathlib import Path

import numpy as np
import openpyxl
import pytest
from catalog_db_helpers import EC90, motor, parsed
from selection_helpers import MOVE_TOML, small_catalog
from typer.testing import CliRunner

from motorsel.cli import app
from motorsel.safetext import defuse_cell, is_formula_like, visible

OSC = "\x1b]0;pwned\x07"  # sets the terminal's title
CSI = "\x1b[31m"  # turns the terminal red
HOSTILE_NAME = f"EC 90 {OSC}flat{CSI} \x9b2J\x7f end"
RAW = ("\x1b", "\x07", "\x9b", "\x7f")
FORMULAS = ("=cmd|' /C calc'!A0", "+1+2", "-1+2", "@SUM(A1)", "\tx=1", "\rx=1")


def _no_raw_controls(*streams: str) -> None:
    for s in streams:
        for ch in RAW:
            assert ch not in s, (ch, s)


def _run(*args: str):
    return CliRunner().invoke(app, [str(a) for a in args], catch_exceptions=False)


# --------------------------------------------------------------------------------------------------
# visible() and defuse_cell()
# --------------------------------------------------------------------------------------------------


def test_visible_escapes_every_control_and_keeps_layout() -> None:
    assert visible(f"a{OSC}b{CSI}c") == "a\\x1b]0;pwned\\x07b\\x1b[31mc"
    assert visible("\x9b2J \x7f \x00 \u202e") == "\\x9b2J \\x7f \\x00 \\u202e"
    assert visible("line 1\nline 2\tcol") == "line 1\nline 2\tcol"
    assert visible("line 1\nline 2\tcol\r", layout=False) == "line 1\\nline 2\\tcol\\r"
    assert visible("b\udcffd.toml") == "b\\xffd.toml"  # a non-UTF-8 byte of a file name (surrogateescape)
    assert visible("Ø 40 mm, 150 W, µ, Ω") == "Ø 40 mm, 150 W, µ, Ω"


def test_defuse_cell() -> None:
    assert [defuse_cell(v) for v in FORMULAS] == ["'" + v for v in FORMULAS]
    assert defuse_cell("\uff1dcmd") == "'\uff1dcmd"  # full-width "="
    for number in ("-1.5", "-1", "+2e3", "-.5", "1e-3"):
        assert defuse_cell(number) == number and not is_formula_like(number)
    for value in (-1.5, -3, None, "RE 40", "", "a=b"):
        assert defuse_cell(value) == value


# --------------------------------------------------------------------------------------------------
# 9: the terminal
# --------------------------------------------------------------------------------------------------


@pytest.fixture
def hostile_db(tmp_path: Path) -> str:
    """A SQLite catalogue holding one motor whose vendor, part number and name carry control sequences."""
    from motorsel.catalog import db
    from motorsel.catalog.store import store_parsed

    url = f"sqlite:///{tmp_path / 'hostile.sqlite'}"
    engine = db.make_engine(url)
    db.ensure_schema(engine)
    values = {k: v[0] for k, v in EC90.items() if k not in {"vendor", "part_number", "name"}}
    rec = motor(f"597974{CSI}", vendor=f"max{OSC}on", name=HOSTILE_NAME, **values)
    store_parsed(engine, parsed(tmp_path / f"cat{CSI}.csv", "motor", [rec]))
    engine.dispose()
    return url


def test_catalog_list_show_check_and_stats_escape_control_sequences(hostile_db: str) -> None:
    res = _run("catalog", "list", "--db", hostile_db)
    assert res.exit_code == 0, res.output
    _no_raw_controls(res.stdout, res.stderr)
    text = "".join(res.stdout.split())  # the table folds long cells over lines
    assert "max\\x1b]0;pwned\\x07on" in text
    name = "".join("".join(ln.split("│")[4].split()) for ln in res.stdout.splitlines() if ln.startswith("│"))
    assert name == "EC90\\x1b]0;pwned\\x07flat\\x1b[31m\\x9b2J\\x7fend"  # the name column, over its lines
    for cmd in (("catalog", "show", f"max{OSC}on", f"597974{CSI}"), ("catalog", "stats"), ("catalog", "check")):
        res = _run(*cmd, "--db", hostile_db)
        assert res.exit_code == 0, res.output
        _no_raw_controls(res.stdout, res.stderr)
    assert "597974\\x1b[31m" in "".join(_run("catalog", "show", f"max{OSC}on", f"597974{CSI}", "--db",
                                                hostile_db).stdout.split())  # fmt: skip


def test_json_output_holds_no_raw_control_and_reads_back_the_same_text(hostile_db: str) -> None:
    res = _run("catalog", "list", "--json", "--db", hostile_db)
    assert res.exit_code == 0
    _no_raw_controls(res.stdout)
    (row,) = json.loads(res.stdout)
    assert (row["vendor"], row["part_number"], row["name"]) == (f"max{OSC}on", f"597974{CSI}", HOSTILE_NAME)


def test_print_json_escapes_every_control(capsys: pytest.CaptureFixture[str]) -> None:
    """Checked, not assumed: json.dumps (ensure_ascii) escapes C0, DEL and C1 alike."""
    from motorsel.cli._common import print_json

    print_json({"name": "a\x7fb\x1bc\x9b"})
    out = capsys.readouterr().out
    _no_raw_controls(out)
    assert json.loads(out) == {"name": "a\x7fb\x1bc\x9b"}


def _hostile_small_catalog():
    cat = small_catalog()
    m = cat.motors
    vendor = np.array(m.vendor, dtype=object)
    name = np.array(m.name, dtype=object)
    part = np.array(m.part_number, dtype=object)
    vendor[2], part[2], name[2] = f"max{OSC}on", f"110045{CSI}", "[/][bold]" + HOSTILE_NAME
    return dataclasses.replace(cat, motors=dataclasses.replace(m, vendor=vendor, name=name, part_number=part))


def test_rank_table_escapes_control_sequences_and_markup(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import motorsel.selection as sel

    monkeypatch.setattr(sel, "load_catalog", lambda db=None, progress=False: _hostile_small_catalog())
    f = tmp_path / f"move{CSI}.toml"
    f.write_text(MOVE_TOML, encoding="utf-8")
    res = _run("rank", f, "--top", "0", "--include-infeasible", "--include-flagged")
    assert res.exit_code == 0, res.output
    _no_raw_controls(res.stdout, res.stderr)
    assert "max\\x1b]0;pwned\\x07on" in res.stdout and "110045\\x1b[31m" in res.stdout
    assert "move\\x1b[31m.toml" in res.stdout  # the header names the move file
    assert "[/][bold]EC 90" in res.stdout  # rich markup in a name is shown as written, not run (or crashing)
    res = _run("rank", f, "--json", "--top", "0", "--include-infeasible", "--include-flagged")
    _no_raw_controls(res.stdout)
    assert f"110045{CSI}" in {c["part_number"] for c in json.loads(res.stdout)["candidates"]}


def test_error_messages_escape_control_sequences_and_stay_on_one_line(tmp_path: Path) -> None:
    """A file name with ESC, BEL and a newline: the message is one line and shows them escaped."""
    name = tmp_path / f"m{OSC}\n{CSI}.toml"
    res = _run("rank", name)
    assert res.exit_code == 2
    assert res.stderr == f"error: move file not found: {tmp_path}/m\\x1b]0;pwned\\x07\\n\\x1b[31m.toml\n"
    bad = tmp_path / "bad.toml"
    bad.write_text(MOVE_TOML.replace("[rank]", f"[rank{CSI}]"), encoding="utf-8")
    res = _run("rank", bad)
    assert res.exit_code == 2
    _no_raw_controls(res.stderr)
    assert len(res.stderr.splitlines()) == 1


def test_import_error_naming_a_hostile_file_is_escaped(tmp_path: Path) -> None:
    """Import errors go through the same ``cli_errors``: a file name with an OSC sequence is shown escaped."""
    f = tmp_path / f"motors{OSC}.csv"
    f.write_text("vendor,part_number,nominal_voltage [V]\nmaxon,1,abc\n", encoding="utf-8")
    res = _run("import", f, "--db", f"sqlite:///{tmp_path / 'x.sqlite'}")
    assert res.exit_code != 0
    _no_raw_controls(res.stdout, res.stderr)
    assert "motors\\x1b]0;pwned\\x07.csv" in res.stderr


def test_console_hooks_escape_text_objects_but_keep_rich_styles() -> None:
    """On a real terminal rich writes its own ESC sequences for colours: those stay; data ESC is escaped,
    also inside ready-made ``Text`` objects (which bypass ``render_str``)."""
    from rich.text import Text

    from motorsel.cli._common import _safe_console_class

    buf = io.StringIO()
    con = _safe_console_class()(file=buf, force_terminal=True, color_system="standard", width=200, highlight=False)
    con.print(f"[red]motor[/] {OSC}", Text(f"obj{CSI}x"))
    out = buf.getvalue()
    assert "\x1b[31mmotor\x1b[0m" in out  # rich's own colour
    assert "\\x1b]0;pwned\\x07" in out and "obj\\x1b[31mx" in out
    assert "\x1b]" not in out and "\x07" not in out


# --------------------------------------------------------------------------------------------------
# 10: every CSV and spreadsheet
# --------------------------------------------------------------------------------------------------


def _formula_db(tmp_path: Path) -> str:
    from motorsel.catalog import db
    from motorsel.catalog.store import store_parsed

    url = f"sqlite:///{tmp_path / 'formula.sqlite'}"
    engine = db.make_engine(url)
    db.ensure_schema(engine)
    values = {k: v[0] for k, v in EC90.items() if k not in {"vendor", "part_number", "name"}}
    recs = [motor(f"P{i}", vendor="maxon", name=text, line=i + 2, **values) for i, text in enumerate(FORMULAS)]
    recs.append(motor("-1+2", vendor="maxon", name="negative values", line=20,
                      **{**values, "max_winding_temperature": 233.15, "price": -5.5}))  # fmt: skip
    store_parsed(engine, parsed(tmp_path / "f.csv", "motor", recs))
    engine.dispose()
    return url


def test_catalog_export_defuses_formula_text_and_keeps_numbers(tmp_path: Path) -> None:
    url = _formula_db(tmp_path)
    out = tmp_path / "motors.csv"
    res = _run("catalog", "export", out, "--db", url)
    assert res.exit_code == 0, res.output
    rows = list(csv.DictReader(io.StringIO(out.read_bytes().decode("utf-8"), newline="")))
    names = {r["part_number"]: r["name"] for r in rows}
    assert [names[f"P{i}"] for i in range(len(FORMULAS))] == ["'" + v for v in FORMULAS]
    neg = next(r for r in rows if r["name"] == "negative values")
    assert neg["part_number"] == "'-1+2"
    assert neg["price"] == "-5.5"  # a real negative number stays a number
    assert all(not is_formula_like(v) for r in rows for v in r.values())


def test_rank_exports_defuse_every_text_cell(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import motorsel.selection as sel

    cat = small_catalog()
    m = cat.motors
    name = np.array(m.name, dtype=object)
    name[:3] = FORMULAS[3], FORMULAS[4], FORMULAS[5]
    vendor = np.array(m.vendor, dtype=object)
    vendor[:3] = FORMULAS[1]
    hostile = dataclasses.replace(cat, motors=dataclasses.replace(m, name=name, vendor=vendor))
    monkeypatch.setattr(sel, "load_catalog", lambda db=None, progress=False: hostile)
    f = tmp_path / "m.toml"
    f.write_text(MOVE_TOML + '[filter]\nvendor = "+1+2"\n'.replace("+1+2", FORMULAS[1]), encoding="utf-8")
    csv_out, xlsx_out = tmp_path / "r.csv", tmp_path / "r.xlsx"
    for out in (csv_out, xlsx_out):
        res = _run("rank", f, "--top", "0", "--include-infeasible", "--export", out)
        assert res.exit_code == 0, res.output
    rows = list(csv.reader(io.StringIO(csv_out.read_bytes().decode("utf-8"), newline="")))
    header = rows[0]
    cells = [dict(zip(header, r, strict=True)) for r in rows[1:]]
    assert {c["vendor"] for c in cells} == {"'+1+2"}
    assert {c["name"] for c in cells} >= {"'@SUM(A1)", "'\tx=1", "'\rx=1"}
    wb = openpyxl.load_workbook(xlsx_out)
    texts = [c for ws in wb for row in ws.iter_rows() for c in row if isinstance(c.value, str)]
    for c in texts:
        assert c.data_type == "s"  # never a formula
        if is_formula_like(c.value):
            assert c.quotePrefix, c.value
    assert {c.value for c in texts} >= {"+1+2", "@SUM(A1)"}
    numbers = [c.value for c in wb["candidates"]["A"][1:]]  # rank column: numbers stay numbers
    assert all(isinstance(v, int) for v in numbers if v is not None)


def test_xlsx_export_of_a_name_with_control_characters(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """openpyxl refuses ESC in a cell (IllegalCharacterError after the ranking): shown escaped instead."""
    import motorsel.selection as sel

    monkeypatch.setattr(sel, "load_catalog", lambda db=None, progress=False: _hostile_small_catalog())
    f = tmp_path / "m.toml"
    f.write_text(MOVE_TOML, encoding="utf-8")
    out = tmp_path / "r.xlsx"
    res = _run("rank", f, "--top", "0", "--include-infeasible", "--include-flagged", "--export", out)
    assert res.exit_code == 0, res.output
    values = {c.value for row in openpyxl.load_workbook(out)["candidates"].iter_rows() for c in row}
    assert "110045\\x1b[31m" in values


def test_rejected_rows_csv_defuses_formula_cells(tmp_path: Path) -> None:
    from motorsel.catalog.parse import parse_file, write_rejected_csv

    src = tmp_path / "in.csv"
    src.write_text(
        "vendor,part_number,nominal_voltage [V]\nmaxon,=cmd|' /C calc'!A0,abc\nmaxon,@SUM(A1),-1+2\n",
        encoding="utf-8",
    )
    p = parse_file(src, on_error="skip")
    out = write_rejected_csv(p, tmp_path / "rejected.csv")
    cells = [c for row in csv.reader(io.StringIO(out.read_bytes().decode("utf-8"), newline="")) for c in row]
    assert "'=cmd|' /C calc'!A0" in cells and "'@SUM(A1)" in cells and "'-1+2" in cells
    assert not any(is_formula_like(c) for c in cells)


# --------------------------------------------------------------------------------------------------
# 16: names drawn as plain text
# --------------------------------------------------------------------------------------------------


def test_explain_pictures_draw_math_text_names_as_plain_text(tmp_path: Path) -> None:
    from motorsel.explain import Coupling, explain
    from motorsel.plots.explain_figs import FIGURES, plain, plot_explanation

    assert plain(r"$\foo{$") == r"\$\foo{\$"
    cat = small_catalog()
    m = cat.motors
    part = np.array(m.part_number, dtype=object)
    vendor = np.array(m.vendor, dtype=object)
    part[1], vendor[1] = r"$\foo{$", "$x$ [bold]"
    cat = dataclasses.replace(cat, motors=dataclasses.replace(m, part_number=part, vendor=vendor))
    f = tmp_path / "m.toml"
    f.write_text(MOVE_TOML, encoding="utf-8")
    ex = explain(f, "$x$ [bold]", r"$\foo{$", cat, coupling=Coupling("gear", ratio=10.0))
    fig = FIGURES["move"](ex)
    fig.canvas.draw()  # the mathtext parser ran here: ValueError "Expected end of text ..."
    title = fig.get_suptitle()
    assert r"\$x\$ [bold] \$\foo{\$" in title
    written = plot_explanation(ex, tmp_path / "out")
    assert len(written) == 12
    svg = (tmp_path / "out" / "explain_1_move.svg").read_text(encoding="utf-8")
    assert "$\\foo{$" in svg or "foo{" in svg


def test_explain_report_escapes_control_sequences(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The review found explain's title line printing a part number's ESC raw (it built its own console)."""
    import motorsel.selection as sel

    monkeypatch.setattr(sel, "load_catalog", lambda db=None, progress=False: _hostile_small_catalog())
    monkeypatch.setattr("motorsel.explain._original_row", lambda db, vendor, part: None)
    f = tmp_path / "move.toml"
    f.write_text(MOVE_TOML, encoding="utf-8")
    res = _run("explain", f"max{OSC}on", f"110045{CSI}", f, "--direct")
    assert res.exit_code == 0, res.output
    _no_raw_controls(res.stdout, res.stderr)
    assert "max\\x1b]0;pwned\\x07on 110045\\x1b[31m" in res.stdout


def test_catalog_export_then_import_round_trips_formula_like_text(tmp_path: Path) -> None:
    """The review: formula-like text came back with the apostrophe export put before it (export defuses it;
    import now reverses that for motorsel's own CSV format, and only there)."""
    src = _formula_db(tmp_path)
    out = tmp_path / "e.csv"
    assert _run("catalog", "export", out, "--db", src).exit_code == 0
    assert "'=cmd" in out.read_text(encoding="utf-8")  # defused in the file
    dst = f"sqlite:///{tmp_path / 'back.sqlite'}"
    assert _run("db", "upgrade", "--db", dst).exit_code == 0
    # the fixture's "-1+2" row carries an out-of-range price (stored behind the importer's back): skip it
    res = _run("import", out, "--db", dst, "--on-error", "skip")
    assert res.exit_code == 0, res.output
    names = {r["part_number"]: r["name"] for r in json.loads(_run("catalog", "list", "--json", "--db", dst).stdout)}
    # (a cell's surrounding whitespace -- the tab- and CR-prefixed ones -- is stripped by every import)
    assert [names[f"P{i}"] for i in range(len(FORMULAS))] == [f.strip() for f in FORMULAS]


def test_a_huge_number_is_printed_with_an_exponent() -> None:
    """Beyond 1e7 a number is shown with its exponent, not as the digits of the float ("P_l = 540 000 000 000 000
    128 W" for 150 mm in 1 us); below it, grouped digits as before."""
    from motorsel.cli.rank import _g

    assert _g(5.4e17) == "5.400e+17"
    assert _g(-2.5e9) == "-2.500e+09"
    assert _g(12345.6) == "12 346"
    assert _g(9_999_999.0) == "9 999 999"
