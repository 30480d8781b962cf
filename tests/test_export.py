"""Exports: .xlsx (four sheets, frozen header, units in headers, formula text neutralised), .csv, .json."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import openpyxl
import pytest
from selection_helpers import MOVE_TOML, small_catalog

from motorsel.errors import InputError
from motorsel.export import export, neutralise
from motorsel.selection import RankResult, rank


@pytest.fixture
def result(tmp_path: Path) -> RankResult:
    p = tmp_path / "move.toml"
    p.write_text(MOVE_TOML, encoding="utf-8")
    # include the flagged row whose vendor/part/name look like formulas
    return rank(p, small_catalog(), include_infeasible=True, top=0, expand=True)  # every candidate a row


FORMULA_TEXTS = {'=HYPERLINK("x")', "@SUM(1+1)", "-cmd|' /C calc'!A0"}


def test_xlsx_sheets_headers_frozen_and_neutralised(result: RankResult, tmp_path: Path) -> None:
    path = export(result, tmp_path / "out.xlsx")
    wb = openpyxl.load_workbook(path)
    assert wb.sheetnames == ["move", "candidates", "glossary", "stamp"]
    ws = wb["candidates"]
    assert all(wb[n].freeze_panes == "A2" for n in wb.sheetnames)
    header = [c.value for c in ws[1]]
    assert header[:4] == ["rank", "vendor", "part_number", "coupling"]
    assert "T_m [ms]" in header and "P_m [W]" in header and "voltage [V]" in header  # engineering units
    assert "peak_speed [rpm]" in header and "min_move_time [ms]" in header  # (test_export_stamp: all of them)
    assert ws.max_row == 1 + result.evaluated
    seen = set()
    for row in ws.iter_rows(min_row=2):
        for cell in row:
            if isinstance(cell.value, str) and cell.value in FORMULA_TEXTS:
                seen.add(cell.value)
                assert cell.data_type == "s"  # text, never a formula
                assert cell.quotePrefix
            assert cell.data_type != "f"
    assert seen == FORMULA_TEXTS
    # widths from the contents, bounded
    widths = [ws.column_dimensions[c].width for c in ("A", "B", "C")]
    assert all(8 <= w <= 50 for w in widths)
    # the move sheet restates the inputs as written and in SI
    rows = {r[0]: r[1:] for r in wb["move"].iter_rows(values_only=True)}
    assert rows["load.inertia"][0] == "1.2 kg*cm^2"
    assert rows["load.inertia"][1] == pytest.approx(1.2e-4)
    assert rows["load.inertia"][2] == "kg*m**2"
    assert rows["candidates evaluated"][1] == result.evaluated


def test_xlsx_raw_xml_has_no_formula(result: RankResult, tmp_path: Path) -> None:
    import zipfile

    path = export(result, tmp_path / "out.xlsx")
    with zipfile.ZipFile(path) as z:
        xml = "".join(z.read(n).decode() for n in z.namelist() if n.startswith("xl/worksheets/"))
    assert "<f>" not in xml and "<f " not in xml


def test_csv_header_units_and_neutralised(result: RankResult, tmp_path: Path) -> None:
    path = export(result, tmp_path / "out.csv")
    with path.open(encoding="utf-8", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:3] == ["rank", "vendor", "part_number"]
    assert "T_m [s]" in rows[0]
    assert len(rows) == 1 + result.evaluated
    cells = {c for r in rows[1:] for c in r}
    assert {"'" + t for t in FORMULA_TEXTS} <= cells
    assert not any(c.startswith(("=", "+", "@")) for c in cells)
    # negative numbers are numbers, not text: left alone
    margin = rows[0].index("margin")
    assert any(r[margin].startswith("-") for r in rows[1:])


def test_json_export_equals_api_document(result: RankResult, tmp_path: Path) -> None:
    path = export(result, tmp_path / "out.json")
    doc = json.loads(path.read_text(encoding="utf-8"))
    assert doc["evaluated"] == result.evaluated
    assert [c["part_number"] for c in doc["candidates"]] == [c["part_number"] for c in result.candidates]
    assert doc["candidates"][0]["reasons"] == []


def test_neutralise() -> None:
    assert neutralise("=1+1") == "'=1+1"
    assert neutralise("+1+2") == "'+1+2"
    assert neutralise("+1") == "+1"  # a plain number is a number to a spreadsheet, not a formula
    assert neutralise("-x") == "'-x"
    assert neutralise("@x") == "'@x"
    assert neutralise("RE 40") == "RE 40"
    assert neutralise(-3.5) == -3.5


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("out.txt", "--export {p}: unknown file type .txt; use a name ending in .xlsx, .csv, .json"),
        ("out", "--export {p}: unknown file type (none); use a name ending in .xlsx, .csv, .json"),
        ("nodir/out.csv", "--export {p}: directory {d} does not exist"),
    ],
)
def test_bad_targets(result: RankResult, tmp_path: Path, name: str, message: str) -> None:
    p = tmp_path / name
    with pytest.raises(InputError) as info:
        export(result, p)
    assert str(info.value) == message.format(p=p, d=p.parent)
    assert not p.exists()


def test_failed_write_leaves_no_file(result: RankResult, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import motorsel.export as ex

    def boom(*_a, **_k):
        raise RuntimeError("disk full")

    (tmp_path / "out.csv").write_text("old export\n", encoding="utf-8")
    monkeypatch.setattr(ex, "neutralise", boom)  # fails in the middle of writing the rows
    with pytest.raises(RuntimeError, match="disk full"):
        export(result, tmp_path / "out.csv")
    assert (tmp_path / "out.csv").read_text(encoding="utf-8") == "old export\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["move.toml", "out.csv"]


@pytest.mark.parametrize("suffix", [".csv", ".xlsx", ".json"])
@pytest.mark.parametrize("umask", [0o022, 0o077])
def test_exported_file_mode_follows_the_umask(result: RankResult, tmp_path: Path, suffix: str, umask: int) -> None:
    """The review found every export written 0600 whatever the umask (the atomic write's mkstemp)."""
    import os

    r = result
    old = os.umask(umask)
    try:
        out = tmp_path / f"r{suffix}"
        export(r, out)
    finally:
        os.umask(old)
    assert out.stat().st_mode & 0o777 == 0o666 & ~umask


def test_a_cycles_columns_are_its_records_flattened() -> None:
    """A duty cycle's export columns (``cycle.period``, ``cycle.1.voltage``, ...) hold every candidate's ``cycle``
    record of the JSON, row by row (they were built with a list of the rows before for every cell: quadratic, a
    cycle's every-candidate export of the bundled catalogue took over 20 minutes)."""
    import numpy as np

    example = Path(__file__).resolve().parents[1] / "data" / "examples" / "cycle_vertical_lift.toml"
    res = rank(example, small_catalog(), include_infeasible=True, top=0, expand=True)
    df = res.to_dataframe(all_candidates=True)
    assert len(df) >= 5
    idx = np.concatenate([res._order, np.flatnonzero(~res.engine.feasible & res._listed)])  # to_dataframe's rows
    records = [res.candidate(int(i)) for i in idx]
    n_moves = len(records[0]["cycle"]["moves"])
    assert n_moves >= 2
    for row, rec in zip(df.to_dict("records"), records, strict=True):
        assert row["part_number"] == rec["part_number"]
        assert row["cycle.period"] == rec["cycle"]["period"]
        for j, m in enumerate(rec["cycle"]["moves"], start=1):
            assert row[f"cycle.{j}.voltage"] == m["voltage"]
            assert row[f"cycle.{j}.energy_returned"] == m["energy_returned"]
