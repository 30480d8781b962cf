"""``motorsel db``: the database schema (Alembic migrations run from code).

Only typer and the light ``_common`` at module level.
"""

from __future__ import annotations

from typing import Annotated

import typer

from motorsel.cli._common import DbOption, JsonOption, cli_errors, print_json

app = typer.Typer(
    help=(
        "The catalogue database's schema: create, upgrade, show or downgrade its revision.\n\n"
        "Example: motorsel db upgrade --db sqlite:///motors.sqlite"
    ),
    no_args_is_help=True,
    rich_markup_mode=None,
)


@app.command("upgrade")
@cli_errors
def upgrade_command(
    revision: Annotated[
        str, typer.Argument(metavar="REVISION", help="Target revision (default: the newest).")
    ] = "head",
    db: DbOption = None,
) -> None:
    """Create the database or migrate it up to REVISION.

    Example: motorsel db upgrade
    """
    from motorsel.catalog import db as dbmod

    with dbmod.schema_engine(db) as (target, engine):  # refuses another program's or a damaged file
        before = dbmod.current_revision(engine)
        dbmod.upgrade(engine, revision)
        after = dbmod.current_revision(engine)
    if before == after:
        typer.echo(f"{target.display}: already at revision {after}")
    else:
        typer.echo(f"{target.display}: upgraded from {before or 'empty'} to {after}")


@app.command("current")
@cli_errors
def current_command(db: DbOption = None) -> None:
    """Print the database's schema revision and the one this motorsel needs.

    Example: motorsel db current
    """
    from motorsel.catalog import db as dbmod

    target, current = dbmod.revision_of(db)  # reads only: a missing file is not created
    head = dbmod.head_revision()
    state = "up to date" if current == head else "run `motorsel db upgrade`"
    typer.echo(f"{target.display}: revision {current or 'none (empty)'}; motorsel needs {head} ({state})")


@app.command("downgrade")
@cli_errors
def downgrade_command(
    revision: Annotated[
        str, typer.Argument(metavar="REVISION", help="Target revision, e.g. -1 or base (drops every table).")
    ],
    db: DbOption = None,
) -> None:
    """Migrate the database down to REVISION (`base` removes motorsel's tables and their data).

    Example: motorsel db downgrade base --db sqlite:///scratch.sqlite
    """
    from motorsel.catalog import db as dbmod

    with dbmod.schema_engine(db, must_exist=True) as (target, engine):
        before = dbmod.current_revision(engine)
        dbmod.downgrade(engine, revision)
        after = dbmod.current_revision(engine)
    typer.echo(f"{target.display}: downgraded from {before or 'empty'} to {after or 'base (no tables)'}")


@app.command("seed")
@cli_errors
def seed_command(db: DbOption = None, as_json: JsonOption = False) -> None:
    """Import the bundled catalogues (catalogs/bundled.toml) into the database, in one transaction.

    The default database is seeded automatically on first use; use this for a database chosen with --db or
    $MOTORSEL_DB (a team's PostgreSQL server, say).  Files already imported unchanged are left as they are.

    Example: motorsel db seed --db postgresql+psycopg://user@host/motorsel
    """
    from motorsel.catalog import db as dbmod
    from motorsel.catalog.bootstrap import import_bundled
    from motorsel.cli.progress import progress_bar

    target = dbmod.resolve_url(db)
    with (
        dbmod.opened(db, bootstrap=False, create=True) as engine,
        progress_bar(not as_json) as bar,
        dbmod.write_transaction(engine) as conn,
    ):
        results = import_bundled(conn, progress=bar)
    if as_json:
        print_json({"database": target.display, "files": [r.as_dict() for r in results]})
        return
    for r in results:
        typer.echo(
            f"{r.file}: {r.status}; {r.inserted} inserted, {r.updated} updated, {r.unchanged} unchanged"
            + (f", {r.pairs} pairs" if r.pairs else "")
            + (f", {r.skipped} skipped (not products of the table; see catalogs/README.md)" if r.skipped else "")
        )
    typer.echo(f"{target.display}: seeded with {len(results)} bundled files")
