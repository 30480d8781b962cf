"""First use: fill an empty default database with the bundled catalogues; refresh them after an upgrade.

The files and their profiles are listed, in import order, in ``catalogs/bundled.toml`` (shipped in the
wheel as ``motorsel/_data/catalogs``).  All files go in ONE transaction, taken with the write lock before
the emptiness check, so two first uses at once import the catalogue once, and a killed bootstrap leaves
the database empty (the next use starts again).

Refresh: when the newest batch of a bundled file was written by an older importer
(``import_batches.import_format_version`` below :data:`motorsel.catalog.store.IMPORT_FORMAT_VERSION`, or
NULL: before schema revision 0002), the default database re-imports the bundled files on its next use
(:func:`bootstrap_default`), in one transaction with the same double check under the write lock.  So after
``motorsel db upgrade`` the default database picks up the fields the new importer reads (the winding's
thermal time constant).  Databases chosen with ``--db`` are refreshed with ``motorsel db seed``.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import TYPE_CHECKING, Any

from motorsel.errors import CatalogError

if TYPE_CHECKING:
    from sqlalchemy.engine import Connection, Engine

    from motorsel.catalog.store import StoreResult


def bundled_files() -> list[tuple[Path, str | None]]:
    """The bundled catalogue files in import order, each with its profile name (None = detect)."""
    from motorsel.catalog.parse import locate_catalogs_dir

    root = Path(locate_catalogs_dir())
    manifest = root / "bundled.toml"
    try:
        data: dict[str, Any] = tomllib.loads(manifest.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise CatalogError(f"{manifest}: cannot read the list of bundled catalogues: {exc}") from None
    entries = None
    for key in ("file", "files", "catalog", "catalogs", "bundled"):
        if isinstance(data.get(key), list):
            entries = data[key]
            break
    if entries is None:
        raise CatalogError(f"{manifest}: expected an array of tables [[file]] with keys path and profile")
    out: list[tuple[Path, str | None]] = []
    for i, ent in enumerate(entries, start=1):
        name = ent.get("path") or ent.get("file") or ent.get("name")
        if not name:
            raise CatalogError(f"{manifest}: entry {i} has no path")
        out.append((root / name, ent.get("profile")))
    return out


def is_empty(conn: Connection) -> bool:
    """True when the database holds no import batch at all."""
    from sqlalchemy import func, select

    from motorsel.catalog.models import ImportBatch

    return conn.execute(select(func.count()).select_from(ImportBatch)).scalar_one() == 0


def stale_bundled_files(conn: Connection) -> list[str]:
    """Names of the bundled files whose newest batch in the database was written by an older importer.

    A bundled file never imported is not listed (an empty database is :func:`is_empty`'s case; a file the
    user removed stays removed).
    """
    from sqlalchemy import func, or_, select

    from motorsel.catalog.models import ImportBatch
    from motorsel.catalog.store import IMPORT_FORMAT_VERSION

    names = sorted({path.name for path, _ in bundled_files()})
    newest = (
        select(func.max(ImportBatch.id).label("id"))
        .where(ImportBatch.file_name.in_(names))
        .group_by(ImportBatch.file_name)
        .subquery()
    )
    version = ImportBatch.import_format_version
    rows = conn.execute(
        select(ImportBatch.file_name)
        .where(ImportBatch.id.in_(select(newest.c.id)))
        .where(or_(version.is_(None), version < IMPORT_FORMAT_VERSION))
        .order_by(ImportBatch.file_name)
    )
    return [r[0] for r in rows]


def import_bundled(
    conn: Connection, *, progress: bool = True, label: str = "importing the bundled catalogues"
) -> list[StoreResult]:
    """Parse and store every bundled catalogue file using ``conn`` (inside the caller's transaction)."""
    from motorsel.catalog.parse import parse_file
    from motorsel.catalog.store import store_in_transaction

    files = bundled_files()
    results: list[StoreResult] = []
    if not progress:
        for path, profile in files:
            results.append(store_in_transaction(conn, parse_file(path, profile)))
        return results
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from motorsel.cli._common import err_console

    with Progress(
        TextColumn(f"[bold]{label}[/]"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.description}"),
        TimeElapsedColumn(),
        console=err_console(),
        transient=False,
    ) as bar:
        task = bar.add_task("", total=len(files))
        for path, profile in files:
            bar.update(task, description=path.name)
            results.append(store_in_transaction(conn, parse_file(path, profile)))
            bar.advance(task)
        bar.update(task, description="done")
    return results


def bootstrap_if_empty(engine: Engine, *, progress: bool = True) -> list[StoreResult]:
    """Import the bundled catalogues if the database holds nothing yet; returns what was stored."""
    from motorsel.catalog.db import write_transaction

    with engine.connect() as conn:
        if not is_empty(conn):
            return []
    with write_transaction(engine) as conn:
        if not is_empty(conn):  # another process bootstrapped meanwhile
            return []
        return import_bundled(conn, progress=progress)


def bootstrap_default(engine: Engine, *, progress: bool = True) -> list[StoreResult]:
    """The default database's first use and refresh: import the bundled catalogues when it is empty or
    when an older importer wrote them (:func:`stale_bundled_files`); returns what was stored (``[]``: nothing).
    """
    from motorsel.catalog.db import write_transaction

    with engine.connect() as conn:
        if not is_empty(conn) and not stale_bundled_files(conn):
            return []
    with write_transaction(engine) as conn:  # check again under the write lock: another process may have done it
        if is_empty(conn):
            return import_bundled(conn, progress=progress)
        if not stale_bundled_files(conn):
            return []
        return import_bundled(conn, progress=progress, label="refreshing the bundled catalogues (new importer)")
