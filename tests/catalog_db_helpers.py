"""Helpers for the database tests: hand-built records (independent of the CSV parser) and engines."""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

from motorsel.catalog.records import CheckResult, CompatRecord, FieldValue, ParsedFile, Record

# A maxon EC 90 flat (597974) as printed in the maxon web catalogue, converted by hand to SI:
# 30 V, 2080 rpm, 14600 mNm, 5100 gcm^2, 0.28 ohm, 136 mNm/A, 7.72 ms.
EC90 = {
    "vendor": ("maxon", "maxon", ""),
    "part_number": ("597974", "597974", ""),
    "name": ("EC 90 flat", "EC 90 flat", ""),
    "nominal_voltage": (30.0, "30", "V"),
    "no_load_speed": (2080 * 2 * 3.141592653589793 / 60, "2080", "rpm"),
    "stall_torque": (14.6, "14600", "mNm"),
    "rotor_inertia": (5.1e-4, "5100", "gcm²"),
    "terminal_resistance": (0.28, "0.28", "Ω"),
    "torque_constant": (0.136, "136", "mNm/A"),
    "mechanical_time_constant": (7.72e-3, "7.72", "ms"),
}


def fv(
    value: Any, raw: str = "", unit: str = "", column: str = "", derived: bool = False, note: str = ""
) -> FieldValue:
    return FieldValue(value, raw, unit, column or "", derived, note)


def motor(
    part: str,
    vendor: str = "maxon",
    line: int = 2,
    key: str | None = None,
    flagged: bool = False,
    derived: tuple[str, ...] = (),
    **values: Any,
) -> Record:
    """A motor record; ``values`` are SI floats (raw text = repr of the value, unit = SI)."""
    fields = {"vendor": fv(vendor, vendor, "", "vendor"), "part_number": fv(part, part, "", "part_number")}
    for name, v in values.items():
        if name in derived:
            fields[name] = fv(v, "", "", "", True, f"{name} derived")
        else:
            fields[name] = fv(v, str(v), "SI", f"{name} [SI]")
    checks = [CheckResult("k_t*N_m_inf vs V", 1.0, 1.0, 1.0, not flagged, "ok" if not flagged else "off by 40 %")]
    return Record("motor", line, key, fields, checks, flagged, {"note": "x"})


def gearhead(part: str, vendor: str = "maxon", line: int = 2, key: str | None = None, **values: Any) -> Record:
    fields = {"vendor": fv(vendor, vendor, "", "vendor"), "part_number": fv(part, part, "", "part_number")}
    for name, v in values.items():
        fields[name] = fv(v, str(v), "", name)
    return Record("gearhead", line, key, fields, [], False, {})


def parsed(
    path: str | Path,
    table: str,
    records: list[Record] | None = None,
    compat: list[CompatRecord] | None = None,
    profile: str = "test",
    salt: str = "",
) -> ParsedFile:
    """A ParsedFile whose SHA-256 is derived from its content (so changed content = new SHA)."""
    records = records or []
    compat = compat or []
    sha = hashlib.sha256((repr(records) + repr(compat) + salt).encode()).hexdigest()
    return ParsedFile(
        Path(path),
        sha,
        profile,
        "utf-8",
        table,
        records,
        compat,
        [],  # type: ignore[arg-type]
        len(records) + len(compat),
    )


def ec90(line: int = 2, **over: Any) -> Record:
    vals = {k: v[0] for k, v in EC90.items() if k not in {"vendor", "part_number"}}
    vals.update(over)
    rec = motor("597974", line=line, key="MM_597974", **vals)
    for k, (v, raw, unit) in EC90.items():
        if k in over:
            continue
        rec.fields[k] = fv(v, raw, unit, f"{k} [{unit}]" if unit else k)
    return rec


# ------------------------------------------------------------------------------------------- databases
def pg_base_url_or_skip() -> str:
    """The test PostgreSQL URL; skip when unset/unreachable, but FAIL under CI=true."""
    import os

    import pytest
    from conftest import postgres_url
    from sqlalchemy import create_engine, text

    ci = os.environ.get("CI", "").lower() == "true"
    url = postgres_url()
    if not url:
        if ci:
            pytest.fail("MOTORSEL_TEST_PG_URL is not set: under CI=true the PostgreSQL tests must run")
        pytest.skip("MOTORSEL_TEST_PG_URL not set (start scripts/pg-start.sh)")
    try:
        eng = create_engine(url)
        with eng.connect() as conn:
            conn.execute(text("SELECT 1"))
        eng.dispose()
    except Exception as exc:  # pragma: no cover - depends on the machine
        if ci:
            pytest.fail(f"PostgreSQL at {url} is unreachable under CI=true: {exc}")
        pytest.skip(f"PostgreSQL at {url} unreachable: {exc}")
    return url


def fresh_pg_url() -> tuple[str, Any]:
    """A URL whose search_path is a brand-new schema; returns (url, cleanup)."""
    import uuid

    from sqlalchemy import create_engine, text

    base = pg_base_url_or_skip()
    schema = "t_" + uuid.uuid4().hex[:12]
    eng = create_engine(base)
    with eng.begin() as conn:
        conn.execute(text(f'CREATE SCHEMA "{schema}"'))
    sep = "&" if "?" in base else "?"
    url = f"{base}{sep}options=-csearch_path%3D{schema}"

    def cleanup() -> None:
        with eng.begin() as conn:
            conn.execute(text(f'DROP SCHEMA "{schema}" CASCADE'))
        eng.dispose()

    return url, cleanup


def backend_params():
    """pytest params for the two database backends."""
    import pytest

    return [pytest.param("sqlite", id="sqlite"), pytest.param("postgres", id="postgres", marks=pytest.mark.postgres)]


def make_url_for(backend: str, tmp_path: Path) -> tuple[str, Any]:
    if backend == "sqlite":
        return f"sqlite:///{tmp_path / 'test.sqlite'}", lambda: None
    return fresh_pg_url()


def build_bundled_sqlite(path: Path) -> str:
    """Import every bundled catalogue into a fresh SQLite file at ``path``; returns its URL."""
    from motorsel.catalog import db
    from motorsel.catalog.bootstrap import import_bundled

    url = f"sqlite:///{path}"
    engine = db.make_engine(url)
    db.ensure_schema(engine)
    with db.write_transaction(engine) as conn:
        import_bundled(conn, progress=False)
    engine.dispose()
    return url


def _bundled_sqlite(tmp_path_factory):
    return build_bundled_sqlite(tmp_path_factory.mktemp("bundled") / "bundled.sqlite")


def bundled_sqlite_fixture():
    """A session-scoped fixture: URL of a SQLite file holding the whole bundled catalogue (read-only use)."""
    import pytest

    return pytest.fixture(scope="session", name="bundled_sqlite")(_bundled_sqlite)


def read_back(url: str) -> dict[tuple[str, str, str], tuple]:
    """Every stored motor and gearhead row, by (table, vendor, part number): its columns, and its sources, extra
    (as a list of items: the order counts) and checks as the readers see them, whatever the row's layout."""
    from sqlalchemy import select

    from motorsel.catalog import db
    from motorsel.catalog.layout import Layouts, stored_checks, stored_extra, stored_sources
    from motorsel.catalog.models import Gearhead, Motor

    engine = db.make_engine(url)
    out = {}
    with engine.connect() as conn:
        layouts = Layouts(conn)
        for name, model in (("motor", Motor), ("gearhead", Gearhead)):
            for row in conn.execute(select(model.__table__)).mappings():
                layout, file = layouts(row["batch_id"])
                sources = stored_sources(row["sources"], layout, file)
                extra = stored_extra(row["extra"], layout)
                checks = stored_checks(row["checks"], row, layout) if name == "motor" else None
                values = {k: v for k, v in row.items() if k not in ("sources", "extra", "checks")}
                out[(name, row["vendor"], row["part_number"])] = (values, sources, list(extra.items()), checks)
    engine.dispose()
    return out
