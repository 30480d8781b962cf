"""The ``motorsel`` command line: a thin layer over the library.

Each command group lives in its own module and is joined here with ``add_typer``.  Heavy libraries
(numpy, pandas, SQLAlchemy, matplotlib) are imported inside the commands, never at module level.
"""

from __future__ import annotations

import typer

from motorsel import __version__
from motorsel.cli import catalog, db, explain, importcmd, paper, rank
from motorsel.cli._common import coerce_without_pydantic, reflow_help

coerce_without_pydantic()

app = typer.Typer(
    name="motorsel",
    help=(
        "Pick the electric motor and gear ratio for a point-to-point move from a real vendor catalogue.\n\n"
        "A load moved a given distance in a given time, as in Meier & Raider (IBM J. Res. Develop. 1976), or a "
        "real axis: a screw, belt, rack or conveyor with its mass and forces.\n\n"
        "Example: motorsel rank data/examples/pick_and_place.toml"
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"motorsel {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Show the version and exit."
    ),
) -> None:
    """motorsel: motor and gear-ratio selection for point-to-point moves."""


app.command("rank")(rank.rank_command)
app.command("explain", help=explain.EXPLAIN_HELP)(explain.explain_command)
app.command("import")(importcmd.import_command)
app.add_typer(catalog.app, name="catalog")
app.add_typer(db.app, name="db")
app.add_typer(paper.app, name="paper")
reflow_help(app)


def main() -> None:
    """Console-script entry point."""
    app()
