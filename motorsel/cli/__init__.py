"""The ``motorsel`` command line: a thin layer over the library.

Each command, or group of commands, lives in its own module, imported only when it runs or shows its help: the
root group (:class:`_LazyGroup`) lists them by name with their one-line descriptions (:data:`COMMANDS`) and loads
the one asked for, so ``motorsel --help`` and ``motorsel rank`` do not build every other command.  Heavy libraries
(numpy, pandas, SQLAlchemy, matplotlib) are imported inside the commands, never at module level.
"""

from __future__ import annotations

import importlib
from typing import Any

import typer
from typer.core import TyperGroup

from motorsel import __version__
from motorsel.cli._common import coerce_without_pydantic, reflow_help

coerce_without_pydantic()

COMMANDS: dict[str, tuple[str, str, str]] = {
    "rank": ("motorsel.cli.rank", "rank_command",
             "Rank every motor, motor + gearhead and direct-coupled motor of the catalogue for one move."),
    "explain": ("motorsel.cli.explain", "explain_command",
                "Explain one motor (its row in `motorsel rank`, or a gearhead, a fixed ratio, direct) for a move."),
    "import": ("motorsel.cli.importcmd", "import_command",
               "Import vendor datasheets (motors, gearheads, compatibility lists) into the catalogue."),
    "catalog": ("motorsel.cli.catalog", "app", "Browse the motor and gearhead catalogue: list, search, show, a "
                "motor's gearheads, counts, checks, export."),
    "db": ("motorsel.cli.db", "app",
           "The catalogue database's schema: create, upgrade, show or downgrade its revision."),
    "paper": ("motorsel.cli.paper", "app", "The paper (Meier & Raider 1976) reproduced: Table 1 and Figs. 1-3 computed "
              "from the theory."),
}  # fmt: skip
"""``name: (module, attribute, line in the root's --help)``: a command function (its help its docstring, or the
module's ``HELP``) or a ``typer.Typer`` group.  The line is its help's first paragraph (``tests/test_cli_help.py``
holds them equal)."""


def load_command(name: str) -> Any:
    """The click command (or group) ``name`` of :data:`COMMANDS`, built from its module."""
    module_name, attribute, _ = COMMANDS[name]
    module = importlib.import_module(module_name)
    obj = getattr(module, attribute)
    if not isinstance(obj, typer.Typer):  # a command function: a one-command app builds it
        single = typer.Typer(rich_markup_mode=None, add_completion=False)
        single.command(name, help=getattr(module, "HELP", None))(obj)
        obj = single
    reflow_help(obj)
    cmd = typer.main.get_command(obj)
    cmd.name = name
    return cmd


class _LazyGroup(TyperGroup):
    """The root group: its commands by name (:data:`COMMANDS`), each module imported when it is asked for."""

    def list_commands(self, ctx: Any) -> list[str]:
        return [*self.commands, *(n for n in COMMANDS if n not in self.commands)]

    def get_command(self, ctx: Any, cmd_name: str) -> Any:
        if cmd_name not in self.commands and cmd_name in COMMANDS:
            self.commands[cmd_name] = load_command(cmd_name)
        return self.commands.get(cmd_name)

    def format_commands(self, ctx: Any, formatter: Any) -> None:
        with formatter.section("Commands"):
            formatter.write_dl([(n, line) for n, (_, _, line) in COMMANDS.items()])


app = typer.Typer(
    name="motorsel",
    cls=_LazyGroup,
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


reflow_help(app)


def main() -> None:
    """Console-script entry point."""
    app()
