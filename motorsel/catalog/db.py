"""Where the catalogue database is, how to open it, and how its schema is migrated.

URL resolution: ``--db URL`` > ``$MOTORSEL_DB`` > the SQLite file ``motorsel.sqlite`` in ``$MOTORSEL_DATA_DIR``
or, without it, in ``platformdirs.user_data_dir("motorsel")``.

SQLite connections use WAL journaling, a busy timeout and foreign keys; write transactions start with
``BEGIN IMMEDIATE`` so that two importers on one file queue instead of failing.  Migrations are Alembic
scripts shipped with the package (``migrations/`` in a source checkout, ``motorsel/_data/migrations`` in an
installed wheel) and run from code; no ``alembic.ini`` is needed.
"""

from __future__ import annotations

import contextlib
import functools
import os
import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from motorsel.errors import DatabaseError

if TYPE_CHECKING:
    from alembic.config import Config
    from sqlalchemy.engine import Connection, Engine

SQLITE_BUSY_TIMEOUT_S = 60.0
DB_FILE_NAME = "motorsel.sqlite"
_PKG_DIR = Path(__file__).resolve().parents[1]  # .../motorsel


@dataclass(frozen=True)
class DbTarget:
    """A resolved database location."""

    url: str
    is_default: bool  # True when neither --db nor MOTORSEL_DB chose it

    @property
    def display(self) -> str:
        """The URL with any password hidden."""
        return display_url(self.url)


def default_data_dir() -> Path:
    """motorsel's data directory: ``$MOTORSEL_DATA_DIR`` or the platform's user data directory."""
    env = os.environ.get("MOTORSEL_DATA_DIR")
    if env:
        return Path(env)
    import platformdirs

    return Path(platformdirs.user_data_dir("motorsel"))


def default_db_path() -> Path:
    """Path of the default SQLite database file."""
    return default_data_dir() / DB_FILE_NAME


def resolve_url(db: str | None = None) -> DbTarget:
    """Pick the database URL: ``db`` (the ``--db`` option), else ``$MOTORSEL_DB``, else the default file."""
    if db:
        return DbTarget(db, False)
    env = os.environ.get("MOTORSEL_DB")
    if env:
        return DbTarget(env, False)
    return DbTarget(f"sqlite:///{default_db_path()}", True)


def display_url(url: str) -> str:
    """``url`` with its password replaced by ``***`` (for messages)."""
    try:
        from sqlalchemy.engine import make_url

        return make_url(url).render_as_string(hide_password=True)
    except Exception:
        return url


def _is_sqlite(url: str) -> bool:
    return url.split(":", 1)[0].split("+", 1)[0] == "sqlite"


def make_engine(url: str, *, create_dirs: bool = True) -> Engine:
    """Create a SQLAlchemy engine for ``url`` (SQLite: WAL, busy timeout, foreign keys, IMMEDIATE writes).

    Parameters
    ----------
    url
        A SQLAlchemy URL.
    create_dirs
        Create the directory of a SQLite file that does not exist yet.

    Raises
    ------
    DatabaseError
        If ``url`` is not a usable SQLAlchemy URL, or its database driver is not installed.
    """
    from sqlalchemy import create_engine, event
    from sqlalchemy.exc import ArgumentError, NoSuchModuleError

    try:
        if _is_sqlite(url):
            from sqlalchemy.engine import make_url

            parsed = make_url(url)
            if (
                create_dirs
                and parsed.database
                and parsed.database != ":memory:"
                and not parsed.database.startswith("file:")
            ):
                Path(parsed.database).expanduser().parent.mkdir(parents=True, exist_ok=True)
            engine = create_engine(url, connect_args={"timeout": SQLITE_BUSY_TIMEOUT_S})
        else:
            engine = create_engine(url, pool_pre_ping=True)
    except (ArgumentError, NoSuchModuleError, ValueError) as exc:
        raise DatabaseError(
            f"not a usable database URL: {url!r} ({exc}); expected e.g. sqlite:///path/to/motorsel.sqlite "
            "or postgresql+psycopg://user@host:5432/dbname"
        ) from None
    except ImportError as exc:  # the dialect exists but its driver (e.g. MySQLdb) is not installed
        raise DatabaseError(
            f"database {display_url(url)}: its driver is not installed ({exc}); motorsel supports "
            "sqlite:///path/to/motorsel.sqlite and postgresql+psycopg://user@host:5432/dbname"
        ) from None
    except OSError as exc:
        raise DatabaseError(f"cannot create the directory for database {display_url(url)}: {exc}") from None

    if engine.dialect.name == "sqlite":

        @event.listens_for(engine, "connect")
        def _sqlite_connect(dbapi_conn, _record) -> None:  # pragma: no cover - trivial
            dbapi_conn.isolation_level = None  # SQLAlchemy emits BEGIN itself (below)
            cur = dbapi_conn.cursor()
            cur.execute(f"PRAGMA busy_timeout = {int(SQLITE_BUSY_TIMEOUT_S * 1000)}")
            with contextlib.suppress(Exception):
                cur.execute("PRAGMA journal_mode = WAL")
            cur.execute("PRAGMA foreign_keys = ON")
            cur.execute("PRAGMA synchronous = NORMAL")
            cur.close()

        @event.listens_for(engine, "begin")
        def _sqlite_begin(conn) -> None:
            mode = conn.get_execution_options().get("motorsel_begin", "DEFERRED")
            conn.exec_driver_sql(f"BEGIN {mode}")

    return engine


@contextlib.contextmanager
def write_transaction(engine: Engine) -> Iterator[Connection]:
    """A connection inside one write transaction, committed on success, rolled back on any error.

    On SQLite the transaction starts with ``BEGIN IMMEDIATE`` (the write lock is taken at once, concurrent
    writers wait up to the busy timeout); on PostgreSQL a transaction-level advisory lock serialises
    motorsel's writers.
    """
    from sqlalchemy import text
    from sqlalchemy.exc import DBAPIError

    try:
        with engine.connect() as conn:
            conn = conn.execution_options(motorsel_begin="IMMEDIATE")
            with conn.begin():
                if engine.dialect.name == "postgresql":
                    conn.execute(text("SELECT pg_advisory_xact_lock(7243001)"))
                yield conn
    except DBAPIError as exc:
        raise DatabaseError(
            f"database {display_url(str(engine.url))}: write failed, nothing was changed: {exc.orig}"
        ) from None


# --------------------------------------------------------------------------------------------- migrations
def migrations_dir() -> Path:
    """The Alembic script directory: ``migrations/`` of a source checkout, else the wheel's copy."""
    candidates = (_PKG_DIR.parent / "migrations", _PKG_DIR / "_data" / "migrations")
    for cand in candidates:
        if (cand / "env.py").is_file() and (cand / "versions").is_dir():
            return cand
    raise DatabaseError(
        "motorsel's database migrations are missing (looked in " + ", ".join(str(c) for c in candidates) + ")"
    )


def alembic_config(connection: Connection | None = None, url: str | None = None) -> Config:
    """An Alembic Config built in code from the package's own migration scripts."""
    from alembic.config import Config

    cfg = Config()
    cfg.set_main_option("script_location", str(migrations_dir()))
    if url:
        cfg.set_main_option("sqlalchemy.url", url.replace("%", "%%"))
    if connection is not None:
        cfg.attributes["connection"] = connection
    return cfg


@functools.cache
def head_revision() -> str:
    """The newest schema revision this motorsel knows.

    Read from the ``revision`` / ``down_revision`` lines of the version scripts (the one revision no other
    script builds on), so that opening a database does not import Alembic (about 0.2 s); Alembic's own
    answer is used when the scripts do not form one simple chain.
    """
    revisions: dict[str, str | None] = {}
    pattern = re.compile(r'^(down_)?revision\s*(?::[^=]*)?=\s*(?:"([^"]*)"|\'([^\']*)\'|None)', re.M)
    for script in sorted((migrations_dir() / "versions").glob("*.py")):
        found = {bool(m.group(1)): (m.group(2) or m.group(3)) for m in pattern.finditer(script.read_text("utf-8"))}
        if found.get(False):
            revisions[found[False]] = found.get(True)
    heads = set(revisions) - {down for down in revisions.values() if down}
    if len(heads) == 1:
        return heads.pop()
    from alembic.script import ScriptDirectory

    head = ScriptDirectory.from_config(alembic_config()).get_current_head()
    assert head is not None
    return head


def current_revision(engine: Engine) -> str | None:
    """The database's schema revision, or None for a database motorsel never migrated."""
    from sqlalchemy import inspect, text
    from sqlalchemy.exc import DBAPIError

    # Alembic's own table, read directly: importing Alembic for it would cost ~0.2 s on every command.
    try:
        with engine.connect() as conn:
            if not inspect(conn).has_table("alembic_version"):
                return None
            rows = [r[0] for r in conn.execute(text("SELECT version_num FROM alembic_version"))]
            if len(rows) > 1:  # several heads: let Alembic say what it makes of them
                from alembic.runtime.migration import MigrationContext

                return MigrationContext.configure(conn).get_current_revision()
            return rows[0] if rows else None
    except DBAPIError as exc:
        detail = " ".join(str(exc.orig).split())  # one line (psycopg's messages span several)
        raise DatabaseError(f"cannot open database {display_url(str(engine.url))}: {detail}") from None


def upgrade(engine: Engine, revision: str = "head") -> None:
    """Migrate the database up to ``revision`` (in one locked transaction)."""
    from alembic import command
    from alembic.util import CommandError

    with write_transaction(engine) as conn:
        try:
            command.upgrade(alembic_config(conn), revision)
        except CommandError as exc:
            raise DatabaseError(f"cannot upgrade to revision {revision!r}: {exc}") from None


def downgrade(engine: Engine, revision: str) -> None:
    """Migrate the database down to ``revision`` (``base`` drops every motorsel table)."""
    from alembic import command
    from alembic.util import CommandError

    with write_transaction(engine) as conn:
        try:
            command.downgrade(alembic_config(conn), revision)
        except CommandError as exc:
            raise DatabaseError(f"cannot downgrade to revision {revision!r}: {exc}") from None


def ensure_schema(engine: Engine) -> None:
    """Create the schema in a brand-new database; refuse a database at another revision.

    Raises
    ------
    DatabaseError
        ``database at revision X, motorsel needs Y: run `motorsel db upgrade```.
    """
    head = head_revision()
    current = current_revision(engine)
    if current == head:
        return
    if current is None:  # a database motorsel never used: create the schema
        upgrade(engine, "head")
        return
    raise DatabaseError(
        f"database at revision {current}, motorsel needs {head}: run `motorsel db upgrade`"
        + ("" if _revision_known(current) else " (revision unknown to this motorsel: is it a newer version?)")
    )


def _revision_known(rev: str) -> bool:
    from alembic.script import ScriptDirectory
    from alembic.util import CommandError

    try:
        return ScriptDirectory.from_config(alembic_config()).get_revision(rev) is not None
    except CommandError:
        return False


def open_engine(db: str | None = None, *, bootstrap: bool = True, progress: bool = True, create: bool = True) -> Engine:
    """Open the catalogue database, ready to use.

    Resolves the URL (see :func:`resolve_url`), creates and migrates a brand-new database, refuses one at
    an older revision, and on first use of an empty *default* database imports the bundled catalogues (and
    imports them again when an older importer wrote them, e.g. after ``motorsel db upgrade`` to 0002).
    With ``create=False`` (the readers: ``rank``, ``explain``) a database chosen with ``--db`` or
    ``$MOTORSEL_DB`` is only read: a SQLite file that does not exist, or a database without motorsel's
    schema (another program's file, a fresh server database), is refused instead of being created or
    migrated (the default database is still created and seeded on first use).

    Parameters
    ----------
    db
        A SQLAlchemy URL, or None for ``$MOTORSEL_DB`` / the default file.
    bootstrap
        Import the bundled catalogues into an empty default database.
    progress
        Show a progress bar on stderr while bootstrapping.
    create
        Create and migrate a database that has no motorsel schema yet (always for the default database).
    """
    target = resolve_url(db)
    if create or target.is_default:
        engine = make_engine(target.url)
        ensure_schema(engine)
    else:
        engine = _open_existing(target)
    if bootstrap and target.is_default:
        from motorsel.catalog.bootstrap import bootstrap_default

        bootstrap_default(engine, progress=progress)
    return engine


def _open_existing(target: DbTarget) -> Engine:
    """An engine on a database that must already hold motorsel's schema (see :func:`open_engine`)."""
    from sqlalchemy import inspect
    from sqlalchemy.exc import DBAPIError

    hint = f"create and fill it with `motorsel db seed --db {target.display}`"
    if _is_sqlite(target.url):
        from sqlalchemy.engine import make_url

        path = make_url(target.url).database
        if path and path != ":memory:" and not path.startswith("file:") and not Path(path).expanduser().is_file():
            where = Path(path).expanduser()
            why = "does not exist" if where.parent.is_dir() else f"does not exist (no directory {where.parent})"
            raise DatabaseError(f"database {target.display}: file {where} {why}; {hint}")
        if path and Path(path).expanduser().is_file() and Path(path).expanduser().stat().st_size == 0:
            raise DatabaseError(f"database {target.display} is not a motorsel catalogue: it is empty; {hint}")
    engine = make_engine(target.url, create_dirs=False)
    try:
        current = current_revision(engine)
        if current is None:
            try:
                with engine.connect() as conn:
                    tables = sorted(inspect(conn).get_table_names())
            except DBAPIError as exc:
                raise DatabaseError(f"cannot open database {target.display}: {exc.orig}") from None
            more = ", ..." if len(tables) > 5 else ""
            if tables:
                what = f"has other tables ({', '.join(tables[:5])}{more})"
                hint = "point --db at a motorsel database (`motorsel db seed --db URL` creates one)"
            else:
                what = "is empty"
            raise DatabaseError(f"database {target.display} is not a motorsel catalogue: it {what}; {hint}")
        head = head_revision()
        if current != head:
            ensure_schema(engine)  # raises the "run `motorsel db upgrade`" message
    except BaseException:
        engine.dispose()
        raise
    return engine


@contextlib.contextmanager
def opened(db: str | None = None, *, bootstrap: bool = True, progress: bool = True) -> Iterator[Engine]:
    """:func:`open_engine` as a context manager that disposes the engine (closes its connections) at exit."""
    engine = open_engine(db, bootstrap=bootstrap, progress=progress)
    try:
        yield engine
    finally:
        engine.dispose()


@contextlib.contextmanager
def raw_engine(db: str | None = None) -> Iterator[Engine]:
    """:func:`make_engine` on the resolved URL, without any schema check; disposed at exit."""
    engine = make_engine(resolve_url(db).url)
    try:
        yield engine
    finally:
        engine.dispose()
