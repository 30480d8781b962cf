"""Layout 3 of stored rows (motorsel.catalog.layout, schema revision 0004) changes nothing a user sees.

Every bundled file is imported with ``motorsel import`` twice, in the seeding order (so that rows of several files
are merged: FAULHABER's pages into the MGDB rows, the compatibility lists resolved): once as the importer writes
today (new rows in layout 3) and once with the rows written in layout 2, as before revision 0004.  Then
``catalog list / show / stats / check / search / gearheads / export`` and ``rank`` must print the same bytes
(``imported_at`` aside), and a damaged file's rejected-rows file must be the same.  The rows are mostly layout 3
(checked), and reading them back gives what the layout-2 rows give.
"""

from __future__ import annotations

import csv
import json
import random
import re
from pathlib import Path

import pytest
from catalog_db_helpers import read_back
from sqlalchemy import select
from typer.testing import CliRunner

from motorsel.catalog import db, store
from motorsel.catalog.locate import bundled_files
from motorsel.catalog.models import Gearhead, ImportBatch, Motor
from motorsel.catalog.provenance import SourcesText
from motorsel.cli import app

ROOT = Path(__file__).resolve().parents[1]
runner = CliRunner()
_STAMP = re.compile(r"\d{4}-\d\d-\d\dT[\d:.+]+")  # the import time


def run(*args: object) -> str:
    res = runner.invoke(app, [str(a) for a in args])
    assert res.exit_code == 0, res.output
    return res.stdout


def _old_layout(monkeypatch: pytest.MonkeyPatch) -> None:
    """Write the new rows in layout 2 (what the importer wrote before revision 0004)."""
    monkeypatch.setattr(store, "row_text", lambda parsed, columns: SourcesText(parsed.path.name))


def _damaged(tmp_path: Path) -> Path:
    src = ROOT / "catalogs" / "maxon_web_2019_ekrimsk.csv"
    with src.open(encoding="utf-8", newline="") as fh:
        header, *body = list(csv.reader(fh))
    rng = random.Random(4)
    body = body[:120]
    for _ in range(12):
        r, c = rng.randrange(len(body)), rng.randrange(1, len(header))
        body[r][c] = rng.choice(["abc", "-1", "1e400", "", "On request", "0"])
    out = tmp_path / "maxon_damaged.csv"
    with out.open("w", encoding="utf-8", newline="") as fh:
        csv.writer(fh, lineterminator="\n").writerows([header, *body])
    return out


def _import_all(url: str, tmp_path: Path) -> bytes:
    run("db", "upgrade", "--db", url)
    for path, profile in bundled_files():
        run("import", path, "--profile", profile, "--on-error", "skip", "--db", url)
    damaged = _damaged(tmp_path)
    run("import", damaged, "--on-error", "skip", "--db", url)
    return damaged.with_name("maxon_damaged.rejected.csv").read_bytes()


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    """(URL of the catalogue written today, URL of the one written in layout 2, their rejected-rows files)."""
    mp = pytest.MonkeyPatch()
    try:
        new_dir, old_dir = tmp_path_factory.mktemp("new"), tmp_path_factory.mktemp("old")
        new_url, old_url = f"sqlite:///{new_dir / 'c.sqlite'}", f"sqlite:///{old_dir / 'c.sqlite'}"
        new_rejected = _import_all(new_url, new_dir)
        _old_layout(mp)
        old_rejected = _import_all(old_url, old_dir)
    finally:
        mp.undo()
    return new_url, old_url, new_rejected, old_rejected


def _parts(url: str) -> list[tuple[str, str]]:
    engine = db.make_engine(url)
    with engine.connect() as conn:
        parts = [tuple(r) for m in (Motor, Gearhead) for r in conn.execute(select(m.vendor, m.part_number))]
    engine.dispose()
    return sorted(parts)


def test_the_rows_are_mostly_layout_3_and_the_other_catalogue_layout_2(both):
    new_url, old_url, _, _ = both
    for url, layout in ((new_url, 3), (old_url, 2)):
        engine = db.make_engine(url)
        with engine.connect() as conn:
            rows = conn.execute(select(Motor.sources, Motor.extra, Motor.checks)).all()
            n_layouts = [x for x in conn.execute(select(ImportBatch.layout)).scalars() if x is not None]
        engine.dispose()
        in_3 = sum(s.get("v") == 3 for s, _, _ in rows)
        if layout == 3:
            assert in_3 > 0.8 * len(rows) and sum(isinstance(e, list) for _, e, _ in rows) > 0.8 * len(rows)
            assert sum(isinstance(c, dict) for _, _, c in rows) > 0.5 * len(rows)
            assert n_layouts
        else:
            assert in_3 == 0 and not n_layouts
            assert all(isinstance(e, dict) and isinstance(c, list) for _, e, c in rows)


def test_the_rejected_rows_file_is_the_same(both):
    _, _, new_rejected, old_rejected = both
    assert new_rejected == old_rejected and new_rejected.count(b"\n") > 3


def _unstamped(text: str) -> str:
    data = json.loads(text)
    data["batch"]["imported_at"] = None
    return json.dumps(data)


@pytest.mark.parametrize(
    "args",
    [
        ("catalog", "list"),
        ("catalog", "list", "--json", "--table", "all"),
        ("catalog", "stats"),
        ("catalog", "stats", "--json"),
        ("catalog", "check"),
        ("catalog", "check", "--json"),
        ("catalog", "search", "EC 90"),
        ("catalog", "search", "2232", "--json"),
        ("catalog", "gearheads", "maxon", "597974"),
        ("rank", ROOT / "data" / "examples" / "pick_and_place.toml", "--top", "15"),
        ("rank", ROOT / "data" / "examples" / "vertical_lift.toml", "--top", "15", "--json"),
    ],
    ids=lambda a: " ".join(str(x) for x in a if not isinstance(x, Path)),
)
def test_the_commands_print_the_same(both, args):
    new_url, old_url, _, _ = both
    assert run(*args, "--db", new_url) == run(*args, "--db", old_url)


def test_show_prints_the_same_for_every_row(both):
    new_url, old_url, _, _ = both
    parts = _parts(new_url)
    assert parts == _parts(old_url) and len(parts) > 3000
    rng = random.Random(1)
    for vendor, part in rng.sample(parts, 40):
        new = run("catalog", "show", vendor, part, "--json", "--db", new_url)
        assert _unstamped(new) == _unstamped(run("catalog", "show", vendor, part, "--json", "--db", old_url))
        new_text, old_text = (run("catalog", "show", vendor, part, "--db", u) for u in (new_url, old_url))
        assert _STAMP.sub("T", new_text) == _STAMP.sub("T", old_text) and _STAMP.search(new_text)


def test_every_row_reads_back_the_same(both):
    new_url, old_url, _, _ = both
    new, old = read_back(new_url), read_back(old_url)
    assert new.keys() == old.keys()
    for key, got in new.items():
        assert got == old[key], key
        assert json.dumps(got) == json.dumps(old[key]), key  # the same order and floats too


@pytest.mark.parametrize("table", ["motor", "gearhead"])
def test_export_writes_the_same_file(both, tmp_path, table):
    new_url, old_url, _, _ = both
    run("catalog", "export", tmp_path / "new.csv", "--table", table, "--db", new_url)
    run("catalog", "export", tmp_path / "old.csv", "--table", table, "--db", old_url)
    assert (tmp_path / "new.csv").read_bytes() == (tmp_path / "old.csv").read_bytes()
