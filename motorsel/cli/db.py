"""``motorsel db``: the database schema (Alembic migrations run from code).

Only typer and the light ``_common`` at module level.
"""

from __future__ import annotations

from typing import Annotated

import typer

from motorsel.cli._common import DbOption, cli_errors

app = typer.Typer(
    help=(
        "The catalogue database's schema: create, upgrade, show or downgrade its revision.\n\n"
        "Example: motorsel db upgrade --db sqlite:///motors.sqlite"
    ),
    no_args_is_help=True,
)


@app.command("upgrade")
@cli_errors
def upgrade_command(
    revision: Annotated[str, typer.Argument(help="Target revision (default: the newest).")] = "head",
    db: DbOption = None,
) -> None:
    """Create the database or migrate it up to REVISION.

    Example: motorsel db upgrade
    """
    from motorsel.catalog import db as dbmod

    target = dbmod.resolve_url(db)
    with dbmod.raw_engine(db) as engine:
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

    target = dbmod.resolve_url(db)
    with dbmod.raw_engine(db) as engine:
        current = dbmod.current_revision(engine)
    head = dbmod.head_revision()
    state = "up to date" if current == head else "run `motorsel db upgrade`"
    typer.echo(f"{target.display}: revision {current or 'none (empty)'}; motorsel needs {head} ({state})")


@app.command("downgrade")
@cli_errors
def downgrade_command(
    revision: Annotated[str, typer.Argument(help="Target revision, e.g. -1 or base (drops every table).")],
    db: DbOption = None,
) -> None:
    """Migrate the database down to REVISION (``base`` removes motorsel's tables and their data).

    Example: motorsel db downgrade base --db sqlite:///scratch.sqlite
    """
    from motorsel.catalog import db as dbmod

    target = dbmod.resolve_url(db)
    with dbmod.raw_engine(db) as engine:
        before = dbmod.current_revision(engine)
        dbmod.downgrade(engine, revision)
        after = dbmod.current_revision(engine)
    typer.echo(f"{target.display}: downgraded from {before or 'empty'} to {after or 'base (no tables)'}")
