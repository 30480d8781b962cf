"""What a ranking's catalogue was: the database (its URL without the password), the files imported into it
(``import_batches``: name, SHA-256 of the file's bytes, table, time) with one checksum over them, and each
motor's price currency (``motors.price_currency``).

The checksum is the SHA-256 of the manifest ``"<sha256>  <file name>\\n"`` of every import, in import order
(the layout of ``sha256sum``): two databases filled from the same files in the same order have the same
checksum; it says nothing of rows edited in the database by hand.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from sqlalchemy.engine import URL, Engine

__all__ = ["CatalogStamp", "ImportedFile", "public_url", "read_stamp"]


@dataclass(frozen=True)
class ImportedFile:
    """One import run (a row of ``import_batches``)."""

    batch_id: int
    file_name: str
    sha256: str  # of the file's bytes, as recorded at import
    table_kind: str  # motor | gearhead | compatibility
    imported_at: str | None  # ISO 8601, as recorded


@dataclass(frozen=True)
class CatalogStamp:
    """The catalogue behind a ranking (see the module docstring)."""

    url: str
    files: tuple[ImportedFile, ...] = ()
    currency: Mapping[int, str] = field(default_factory=dict)  # motor database id -> ISO code of its price

    @property
    def manifest(self) -> str:
        """``"<sha256>  <file name>\\n"`` per import, in import order."""
        return "".join(f"{f.sha256}  {f.file_name}\n" for f in self.files)

    @property
    def checksum(self) -> str:
        """SHA-256 (hex) of :attr:`manifest`."""
        return hashlib.sha256(self.manifest.encode("utf-8")).hexdigest()


def public_url(url: URL | str) -> str:
    """The database URL with any password removed (not masked: nothing of it is written)."""
    from sqlalchemy.engine import URL, make_url

    u = make_url(url) if isinstance(url, str) else url
    bare = URL.create(u.drivername, u.username, None, u.host, u.port, u.database, u.query)
    return bare.render_as_string(hide_password=False)


def read_stamp(engine: Engine) -> CatalogStamp:
    """The :class:`CatalogStamp` of a catalogue database.

    Two Core selects on lightweight ``table()`` clauses naming only the columns read, with the ORM models'
    types (``imported_at`` is a ``DateTime``, so SQLite's text comes back as a datetime): importing
    :mod:`motorsel.catalog.models` would import the ORM (about 0.07 s), which ``rank`` needs nowhere else.
    ``tests/test_startup.py`` compares the stamp with the one read through the models.
    """
    from sqlalchemy import DateTime, Integer, String, column, select, table

    b = table(
        "import_batches",
        column("id", Integer),
        column("file_name", String),
        column("sha256", String),
        column("table_kind", String),
        column("imported_at", DateTime(timezone=True)),
    )
    m = table("motors", column("id", Integer), column("price_currency", String))
    with engine.connect() as conn:
        rows = conn.execute(
            select(b.c.id, b.c.file_name, b.c.sha256, b.c.table_kind, b.c.imported_at).order_by(b.c.id)
        ).all()
        cur = conn.execute(select(m.c.id, m.c.price_currency).where(m.c.price_currency.is_not(None))).all()
    files = tuple(
        ImportedFile(int(i), str(name), str(sha), str(kind), at.isoformat() if at is not None else None)
        for i, name, sha, kind, at in rows
    )
    return CatalogStamp(public_url(engine.url), files, {int(i): str(c) for i, c in cur if c})
