"""`motorsel db` commands (work in progress)."""

from __future__ import annotations

import typer

app = typer.Typer(help="motorsel db commands.", no_args_is_help=True)
