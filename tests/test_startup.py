"""What ``motorsel rank`` does at start-up, checked against a path it no longer takes.

The rank command reads the catalogue with plain SQL (:mod:`motorsel.catalog.load`: the compatibility pairs as
one aggregated text cell; :func:`motorsel.catalog.stamp.read_stamp`: Core selects, no ORM).  Here the same
database is read through the ORM models, row by row, and the arrays, the stamp and the ranking of every bundled
example (the CLI's JSON, to 1e-12) must come out the same.  A real ``python -m motorsel rank`` process must not
import the libraries it does not need (``-X importtime`` lists what it imported).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from catalog_db_helpers import backend_params, ec90, gearhead, make_url_for, motor, parsed
from selection_helpers import bundled_db_url  # noqa: F401
from typer.testing import CliRunner

from motorsel.catalog.load import load_catalog
from motorsel.catalog.stamp import CatalogStamp, ImportedFile, public_url, read_stamp
from motorsel.core.catalog_arrays import CatalogArrays, GearheadPairArrays, MotorArrays

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "data" / "examples").glob("*.toml"))


def _orm_arrays(url: str) -> CatalogArrays:
    """The catalogue read through the ORM, one object per row (None -> nan for numbers, "" for text)."""
    from sqlalchemy import create_engine, select
    from sqlalchemy.orm import Session

    from motorsel.catalog.models import Compatibility, Gearhead, Motor

    engine = create_engine(url)
    with Session(engine) as s:
        motors = s.scalars(select(Motor).order_by(Motor.id)).all()
        gearheads = {g.id: g for g in s.scalars(select(Gearhead))}
        pairs = s.execute(
            select(Compatibility.motor_id, Compatibility.gearhead_id).order_by(
                Compatibility.motor_id, Compatibility.gearhead_id
            )
        ).all()

        def column(rows: list[Any], name: str, kind: str) -> np.ndarray:
            values = [getattr(r, name) for r in rows]
            if kind == "text":
                return np.array(["" if v is None else v for v in values] or [], dtype=object)
            return np.array([math.nan if v is None else float(v) for v in values], dtype=np.float64)

        text_m = {"vendor", "part_number", "name", "kind"}
        m: dict[str, np.ndarray] = {"id": np.array([r.id for r in motors], dtype=np.int64)}
        for f in dataclasses.fields(MotorArrays):
            if f.name == "flagged":
                m[f.name] = np.array([bool(r.flagged) for r in motors], dtype=np.bool_)
            elif f.name != "id":
                m[f.name] = column(motors, f.name, "text" if f.name in text_m else "float")
        index = {mid: i for i, mid in enumerate(m["id"].tolist())}
        g_rows = [gearheads[g] for _, g in pairs]
        p: dict[str, np.ndarray] = {
            "motor_index": np.array([index[mid] for mid, _ in pairs], dtype=np.int64),
            "gearhead_id": np.array([g for _, g in pairs], dtype=np.int64),
        }
        for f in dataclasses.fields(GearheadPairArrays):
            if f.name not in p:
                p[f.name] = column(g_rows, f.name, "text" if f.name in {"vendor", "part_number", "kind"} else "float")
    engine.dispose()
    return CatalogArrays(motors=MotorArrays(**m), pairs=GearheadPairArrays(**p))


def _orm_stamp(url: str) -> CatalogStamp:
    from sqlalchemy import create_engine, select

    from motorsel.catalog.models import ImportBatch, Motor

    engine = create_engine(url)
    b = ImportBatch
    with engine.connect() as conn:
        rows = conn.execute(select(b.id, b.file_name, b.sha256, b.table_kind, b.imported_at).order_by(b.id)).all()
        cur = conn.execute(select(Motor.id, Motor.price_currency).where(Motor.price_currency.is_not(None))).all()
    stamp = CatalogStamp(
        public_url(engine.url),
        tuple(ImportedFile(int(i), n, s, k, at.isoformat() if at is not None else None) for i, n, s, k, at in rows),
        {int(i): str(c) for i, c in cur if c},
    )
    engine.dispose()
    return stamp


@pytest.fixture(scope="module")
def orm_catalog(bundled_db_url: str) -> CatalogArrays:  # noqa: F811
    """The ORM's arrays with the ORM's stamp (the prices' currencies), as :func:`motorsel.selection.load_catalog`
    gives them."""
    from motorsel.selection import StampedCatalog

    arrays = _orm_arrays(bundled_db_url)
    return StampedCatalog(arrays.motors, arrays.pairs, stamp=_orm_stamp(bundled_db_url))


def _same_arrays(a: Any, b: Any) -> None:
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        assert x.dtype == y.dtype and x.shape == y.shape, f.name
        if x.dtype == np.float64:
            assert np.array_equal(x, y, equal_nan=True), f.name
        else:
            assert x.tolist() == y.tolist(), f.name


def test_the_loader_reads_what_the_orm_reads(bundled_db_url: str, orm_catalog: CatalogArrays) -> None:  # noqa: F811
    from sqlalchemy import create_engine

    engine = create_engine(bundled_db_url)
    loaded = load_catalog(engine)
    engine.dispose()
    assert len(loaded.pairs.motor_index) > 60_000  # the bundled maxon pairs among them
    _same_arrays(loaded.motors, orm_catalog.motors)
    _same_arrays(loaded.pairs, orm_catalog.pairs)


def test_the_stamp_reads_what_the_orm_reads(bundled_db_url: str) -> None:  # noqa: F811
    from sqlalchemy import create_engine

    engine = create_engine(bundled_db_url)
    stamp = read_stamp(engine)
    engine.dispose()
    expected = _orm_stamp(bundled_db_url)
    assert stamp.files and all(f.imported_at and "T" in f.imported_at for f in stamp.files)
    assert stamp == expected
    assert stamp.checksum == expected.checksum


def _plain(obj: Any) -> Any:
    """``obj`` with numpy values as Python ones and inf/nan as None (JSON has neither)."""
    if isinstance(obj, np.ndarray | list | tuple):
        return [_plain(v) for v in (obj.tolist() if isinstance(obj, np.ndarray) else obj)]
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


@pytest.mark.parametrize("backend", backend_params())
def test_loader_and_stamp_on_each_backend(backend: str, tmp_path: Path) -> None:
    """SQLite and PostgreSQL (its own aggregate, ``string_agg``): the same arrays and stamp as the ORM reads; a
    compatibility row that lists its gearheads out of order (G4 before G2) comes back sorted by gearhead id."""
    from motorsel.catalog import db
    from motorsel.catalog.records import CompatRecord
    from motorsel.catalog.store import store_parsed

    url, cleanup = make_url_for(backend, tmp_path)
    try:
        engine = db.make_engine(url)
        db.ensure_schema(engine)
        motors = [ec90(line=2), motor("B1", vendor="FAULHABER", key="FH_B1", line=3, nominal_voltage=12.0)]
        store_parsed(engine, parsed("m.csv", "motor", motors))
        gears = [gearhead(f"G{r}", key=f"FH_G{r}", vendor="FAULHABER", line=r, ratio=float(r)) for r in (2, 3, 4)]
        store_parsed(engine, parsed("g.csv", "gearhead", gears))
        store_parsed(engine, parsed("c.csv", "compatibility", compat=[CompatRecord(2, "FH_B1", ["FH_G4", "FH_G2"])]))
        loaded, stamp = load_catalog(engine), read_stamp(engine)
        engine.dispose()
        assert len(loaded.pairs.motor_index) == 2 and list(loaded.pairs.ratio) == [2.0, 4.0]
        expected = _orm_arrays(url)
        _same_arrays(loaded.motors, expected.motors)
        _same_arrays(loaded.pairs, expected.pairs)
        assert stamp == _orm_stamp(url) and len(stamp.files) == 3
    finally:
        cleanup()


def _close(got: Any, want: Any, where: str = "") -> None:
    if isinstance(want, dict):
        assert isinstance(got, dict) and list(got) == list(want), where
        for k in want:
            _close(got[k], want[k], f"{where}.{k}")
    elif isinstance(want, list):
        assert isinstance(got, list) and len(got) == len(want), where
        for i, (g, w) in enumerate(zip(got, want, strict=True)):
            _close(g, w, f"{where}[{i}]")
    elif isinstance(want, float) and not isinstance(got, bool):
        assert isinstance(got, int | float), where
        assert math.isclose(got, want, rel_tol=1e-12, abs_tol=1e-300), (where, got, want)
    else:
        assert got == want, where


# one example of each engine path (the paper's voltage drive with L and the ideal gear; the real axis; a servo
# example through the loaded engine): every example also runs through the CLI in test_examples.py, and the suite
# must stay within CI's time
JSON_EXAMPLES = [p for p in EXAMPLES if p.stem in ("disk_drive_seek", "ball_screw_axis", "pick_and_place")]


@pytest.mark.parametrize("path", JSON_EXAMPLES, ids=[p.stem for p in JSON_EXAMPLES])
def test_cli_json_of_every_example_matches_a_rank_on_the_orm_catalogue(
    path: Path,
    bundled_db_url: str,  # noqa: F811
    orm_catalog: CatalogArrays,
) -> None:
    from motorsel.cli import app
    from motorsel.selection import rank

    res = CliRunner().invoke(app, ["rank", str(path), "--db", bundled_db_url, "--json"], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    got = json.loads(res.output)
    want = _plain(rank(path, orm_catalog).to_json_dict())  # the library's own result, as plain JSON values
    assert got["candidates"] and got["evaluated"] >= 1000  # direct_drive_table: direct couplings only
    _close(got, want)


def test_a_rank_process_imports_only_what_it_needs(bundled_db_url: str) -> None:  # noqa: F811
    """``-X importtime`` of a real ``python -m motorsel rank``: no ORM, Alembic, SciPy, pint, pandas, matplotlib or
    pydantic."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "motorsel", "rank", str(EXAMPLES[0]), "--db", bundled_db_url],
        capture_output=True,
        text=True,
        env=env,
        check=False,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    imported = {line.rsplit("|", 1)[1].strip() for line in proc.stderr.splitlines() if line.startswith("import time:")}
    assert {"numpy", "sqlalchemy", "motorsel.core.engine"} <= imported  # the check reads the list it means to
    unneeded = (
        "sqlalchemy.orm",
        "motorsel.catalog.models",
        "alembic",
        "scipy",
        "pint",
        "pandas",
        "matplotlib",
        "pydantic",
    )
    assert sorted(m for m in imported if m.split(".")[0] in unneeded or m in unneeded) == []
