"""Winding thermal time constant on motors; importer version on import batches.

* ``motors.thermal_time_constant_winding`` (s, nullable): the datasheet's thermal time constant of the
  winding, for the engine's single-move winding-temperature limit.  Rows written before this revision
  hold NULL ("not given") until their file is imported again.
* ``import_batches.import_format_version`` (nullable integer): the importer version
  (``motorsel.catalog.store.IMPORT_FORMAT_VERSION``) that wrote the batch; NULL for the batches written
  before this revision.  A file whose SHA-256 and profile match only batches of an older importer is
  imported again instead of being reported "unchanged", so re-importing or ``motorsel db seed`` fills the
  new column.

Batch mode with ``recreate="never"``: plain ``ALTER TABLE ... ADD / DROP COLUMN`` on both SQLite and
PostgreSQL.  A batch table copy on SQLite would DROP the old ``motors`` / ``import_batches`` tables, which
with ``PRAGMA foreign_keys = ON`` (set on every motorsel connection, and not changeable inside the
migration's transaction) fails on the rows that refer to them, or worse, cascades and deletes the
compatibility pairs.  The columns have no index or constraint, so SQLite (>= 3.35, 2021) drops them in
place; an older SQLite is refused with a clear message instead of risking the data.

Revision ID: 0002
Revises: 0001
Create Date: 2026-12-20
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

from motorsel.errors import DatabaseError

revision: str = "0002"
down_revision: str | None = "0001"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    with op.batch_alter_table("motors", recreate="never") as batch:
        batch.add_column(sa.Column("thermal_time_constant_winding", sa.Float(), nullable=True))
    with op.batch_alter_table("import_batches", recreate="never") as batch:
        batch.add_column(sa.Column("import_format_version", sa.Integer(), nullable=True))


def downgrade() -> None:
    bind = op.get_bind()
    if bind.dialect.name == "sqlite":
        import sqlite3

        if sqlite3.sqlite_version_info < (3, 35, 0):
            raise DatabaseError(
                f"downgrading revision 0002 needs SQLite 3.35 or newer (ALTER TABLE DROP COLUMN); this Python has "
                f"SQLite {sqlite3.sqlite_version}"
            )
    with op.batch_alter_table("import_batches", recreate="never") as batch:
        batch.drop_column("import_format_version")
    with op.batch_alter_table("motors", recreate="never") as batch:
        batch.drop_column("thermal_time_constant_winding")
