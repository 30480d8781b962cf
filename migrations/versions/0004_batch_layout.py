"""The text a file's rows share, kept once in their batch (layout 3 of ``motorsel.catalog.layout``).

* ``import_batches.layout`` (JSON, nullable): the field order, each field's unit, column and note, the unmapped
  columns' names and the checks' tolerances and texts of the rows the batch wrote in layout 3.  Rows written
  before this revision keep their layouts 1 and 2 (every reader reads them as before) and their batches NULL.

The upgrade changes no row.  The downgrade first writes every layout-3 row back in layout 2 (``sources`` with the
file name and line, ``extra`` a dict, ``checks`` the list of dicts made from the row's values), in batches of
rows, so that the older motorsel reads the same catalogue; then it drops the column.  The conversion is written
out here, not imported from motorsel, so that it stays what this revision needs.

Batch mode with ``recreate="never"`` (plain ``ALTER TABLE``), for the reason given in revision 0002.

Revision ID: 0004
Revises: 0003
Create Date: 2026-12-20
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import sqlalchemy as sa
from alembic import op

from motorsel.errors import DatabaseError

revision: str = "0004"
down_revision: str | None = "0003"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

_CHECK_INPUTS = ("rotor_inertia", "no_load_speed", "stall_torque", "mechanical_time_constant", "nominal_voltage",
                 "terminal_resistance", "torque_constant")  # fmt: skip
_ROWS = 1000


def upgrade() -> None:
    with op.batch_alter_table("import_batches", recreate="never") as batch:
        batch.add_column(sa.Column("layout", sa.JSON(), nullable=True))


def _entry(e: dict[str, Any], file: str, line: int, row_file: str, row_line: int) -> dict[str, Any]:
    """A layout-2 entry of a row written from ``row_file`` line ``row_line``."""
    out: dict[str, Any] = {}
    for key in ("raw", "unit", "column"):
        if e.get(key):
            out[key] = e[key]
    if e.get("derived"):
        out["derived"] = True
    if e.get("note"):
        out["note"] = e["note"]
    if file != row_file:
        out["file"] = file
    if line != row_line:
        out["line"] = line
    return out


def _sources_2(stored: dict[str, Any], layout: dict[str, Any], file: str) -> dict[str, Any]:
    line, defaults, fields = stored["line"], layout["defaults"], {}
    for name, e in zip(layout["fields"], stored["raw"], strict=False):
        if e is None:
            continue
        if isinstance(e, str):
            unit, column, note = defaults[name]
            fields[name] = _entry({"raw": e, "unit": unit, "column": column, "note": note}, file, line, file, line)
        else:
            fields[name] = _entry(e, e.get("file", file), e.get("line", line), file, line)
    return {"v": 2, "file": file, "line": line, "fields": fields}


def _checks_2(row: Any, constants: dict[str, Any]) -> list[dict[str, Any]]:
    inertia, speed, torque, t_m, voltage, resistance, k_t = (row[n] for n in _CHECK_INPUTS)
    out = []
    for name, value, expected in (("time_constant", t_m, inertia * speed / torque),
                                  ("power", torque * speed, voltage * voltage / resistance),
                                  ("back_emf", k_t * speed, voltage)):  # fmt: skip
        ratio = value / expected
        if not (value > 0 and expected > 0 and math.isfinite(ratio)):
            raise DatabaseError(f"downgrading revision 0004: motor id {row['id']} has checks that cannot be rebuilt")
        tol = constants["tolerances"][name]
        passed = 1.0 / (1.0 + tol) <= ratio <= 1.0 + tol
        message = (f"{'ok' if passed else 'FAILED'}: {constants['what'][name]} ratio {ratio:.4g} "
                   f"({(ratio - 1.0) * 100.0:+.1f} %, tolerance {tol * 100:.0f} %)")  # fmt: skip
        out.append({"name": name, "value": value, "expected": expected, "ratio": ratio, "passed": passed,
                    "message": message})  # fmt: skip
    return out


def _to_layout_2(bind: Any, batches: Any, table: Any, is_motor: bool) -> None:
    for batch_id, file, layout in bind.execute(
        sa.select(batches.c.id, batches.c.file_name, batches.c.layout).where(batches.c.layout.is_not(None))
    ).all():
        if not layout:  # (a JSON null)
            continue
        cols = [table.c.id, table.c.sources, table.c.extra]
        if is_motor:
            cols += [table.c.checks, *(table.c[n] for n in _CHECK_INPUTS)]
        last = 0
        while True:
            sel = sa.select(*cols).where(table.c.batch_id == batch_id, table.c.id > last)
            rows = bind.execute(sel.order_by(table.c.id).limit(_ROWS)).mappings().all()
            if not rows:
                break
            last = rows[-1]["id"]
            updates = []
            for row in rows:
                values: dict[str, Any] = {}
                sources, extra = row["sources"], row["extra"]
                if isinstance(sources, dict) and sources.get("v") == 3:
                    values["sources"] = _sources_2(sources, layout, file)
                if isinstance(extra, list):
                    values["extra"] = {c: v for c, v in zip(layout["extra"], extra, strict=False) if v is not None}
                if is_motor and isinstance(row["checks"], dict):
                    values["checks"] = _checks_2(row, layout["checks"])
                if values:  # (bind names other than the columns': an executemany update reserves those)
                    old = {
                        "sources": row["sources"],
                        "extra": row["extra"],
                        **({"checks": row["checks"]} if is_motor else {}),
                    }
                    updates.append({"_id": row["id"], **{"_" + k: v for k, v in {**old, **values}.items()}})
            if updates:
                names = ["sources", "extra", *(["checks"] if is_motor else [])]
                stmt = (
                    table.update()
                    .where(table.c.id == sa.bindparam("_id"))
                    .values({n: sa.bindparam("_" + n) for n in names})
                )
                bind.execute(stmt, updates)


def downgrade() -> None:
    bind = op.get_bind()
    meta = sa.MetaData()
    batches = sa.Table("import_batches", meta, sa.Column("id", sa.Integer, primary_key=True),
                       sa.Column("file_name", sa.String), sa.Column("layout", sa.JSON))  # fmt: skip

    def row_columns() -> list[sa.Column]:
        return [sa.Column("id", sa.Integer, primary_key=True), sa.Column("batch_id", sa.Integer),
                sa.Column("sources", sa.JSON), sa.Column("extra", sa.JSON)]  # fmt: skip

    motors = sa.Table("motors", meta, *row_columns(), sa.Column("checks", sa.JSON),
                      *(sa.Column(n, sa.Float) for n in _CHECK_INPUTS))  # fmt: skip
    gearheads = sa.Table("gearheads", meta, *row_columns())
    if bind.dialect.name == "sqlite":
        import sqlite3

        if sqlite3.sqlite_version_info < (3, 35, 0):
            raise DatabaseError(
                f"downgrading revision 0004 needs SQLite 3.35 or newer (ALTER TABLE DROP COLUMN); this Python has "
                f"SQLite {sqlite3.sqlite_version}"
            )
    _to_layout_2(bind, batches, motors, True)
    _to_layout_2(bind, batches, gearheads, False)
    with op.batch_alter_table("import_batches", recreate="never") as batch:
        batch.drop_column("layout")
