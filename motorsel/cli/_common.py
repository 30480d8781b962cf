"""Shared pieces of the command-line interface: consoles, error handling, common options.

Kept light: only typer and rich are imported here, so ``motorsel --help`` stays fast.
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Callable
from typing import Annotated, Any, TypeVar

import typer

F = TypeVar("F", bound=Callable[..., Any])

DbOption = Annotated[
    str | None,
    typer.Option(
        "--db",
        help="SQLAlchemy database URL (default: $MOTORSEL_DB, else a SQLite file in the user data directory).",
        show_default=False,
    ),
]
JsonOption = Annotated[bool, typer.Option("--json", help="Print machine-readable JSON (SI units) instead of a table.")]


def console():
    """The stdout rich console (created lazily).

    Piped or captured output is not squeezed into 80 columns: wide tables stay readable in files and logs.
    """
    from rich.console import Console

    out = Console(highlight=False)
    if not out.is_terminal:
        out = Console(highlight=False, width=max(out.width, 180))
    return out


def err_console():
    """The stderr rich console (created lazily)."""
    from rich.console import Console

    return Console(stderr=True, highlight=False)


def cli_errors(func: F) -> F:
    """Turn motorsel's domain errors into a clean one-line message on stderr and a non-zero exit code."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        from rich.markup import escape

        from motorsel.errors import MotorselError

        try:
            return func(*args, **kwargs)
        except MotorselError as exc:
            # escape: messages quote move-file tables such as "[load]", which rich would read as markup
            err_console().print(f"[bold red]error:[/] {escape(str(exc))}", soft_wrap=True)
            raise typer.Exit(exc.exit_code) from None
        except FileNotFoundError as exc:
            err_console().print(f"[bold red]error:[/] file not found: {escape(str(exc.filename))}", soft_wrap=True)
            raise typer.Exit(2) from None

    return wrapper  # type: ignore[return-value]


def _json_default(obj: Any) -> Any:
    try:
        import numpy as np
    except ImportError:  # pragma: no cover
        np = None
    if np is not None:
        if isinstance(obj, np.ndarray):
            return obj.tolist()
        if isinstance(obj, np.generic):
            return obj.item()
    raise TypeError(f"cannot serialise {type(obj).__name__} to JSON")


def _finite(obj: Any) -> Any:
    """Replace inf/nan by None recursively (JSON has no infinity)."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite(v) for v in obj]
    try:
        import numpy as np

        if isinstance(obj, np.ndarray):
            return _finite(obj.tolist())
        if isinstance(obj, np.generic):
            return _finite(obj.item())
    except ImportError:  # pragma: no cover
        pass
    return obj


def print_json(data: Any) -> None:
    """Print ``data`` as JSON on stdout; non-finite floats become ``null``."""
    typer.echo(json.dumps(_finite(data), indent=2, default=_json_default, allow_nan=False))
