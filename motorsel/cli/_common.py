"""Shared pieces of the command-line interface: consoles, error handling, common options.

Kept light: only typer is imported here (rich inside the functions that print), so ``motorsel --help`` stays fast;
the help is click's plain text (``rich_markup_mode=None``: rich's help panels cost more than typer's own import).
"""

from __future__ import annotations

import functools
import inspect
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
MarginOption = Annotated[
    str | None,
    typer.Option(
        "--margin",
        metavar="M",
        help="Headroom every checked limit must keep, (limit - value) / limit, 0 <= M < 1 (default: the file's, "
        "else 0.1).",
        show_default=False,
    ),
]

# The move file's [load] values on the command line (rank, explain): read exactly as the file's own keys by
# motorsel.move.load_move(..., load=load_options(...)), an error naming the option.
VoltageMaxOption = Annotated[
    str | None, typer.Option("--voltage-max", help='Supply voltage limit, e.g. "48 V".', show_default=False)
]
CurrentMaxOption = Annotated[
    str | None, typer.Option("--current-max", help='Drive peak current limit, e.g. "10 A".', show_default=False)
]
DriveOption = Annotated[
    str | None,
    typer.Option("--drive", help="voltage | servo (current-limited: --current-max shapes the move).",
                 show_default=False),
]


def drive_options(request: Any, voltage_max: str | None, current_max: str | None, drive: str | None) -> dict[str, Any]:
    """The ``MoveSpec`` overrides of ``--voltage-max``, ``--current-max`` and ``--drive`` (given ones only; SI),
    as ``rank`` and ``explain`` read them."""
    from motorsel import move as mv

    opts: dict[str, Any] = {}
    if voltage_max is not None:
        opts["voltage_max"] = mv.parse_limit(voltage_max, "voltage", "--voltage-max", "voltage_max")
    if current_max is not None:
        opts["current_max"] = mv.parse_limit(current_max, "current", "--current-max", "current_max")
    if drive is not None:
        has_current = current_max is not None or request.spec.current_max is not None
        opts["drive_mode"] = mv.parse_drive_mode(drive, "--drive", has_current)
    return opts


TimeOption = Annotated[
    str | None,
    typer.Option(
        "--time", metavar="TIME", help='The move time in place of the file\'s, e.g. "0.3 s".', show_default=False
    ),
]
DistanceOption = Annotated[
    str | None,
    typer.Option(
        "--distance",
        metavar="DISTANCE",
        help='The move distance in place of the file\'s: an angle such as "180 deg"; with a linear mechanism a '
        'length such as "150 mm".',
        show_default=False,
    ),
]
InertiaOption = Annotated[
    str | None,
    typer.Option(
        "--inertia",
        metavar="INERTIA",
        help='The load inertia in place of the file\'s, e.g. "2 kg*cm^2" (with a linear mechanism: an inertia at '
        "its input shaft, added to the mechanism's own).",
        show_default=False,
    ),
]
MassOption = Annotated[
    str | None,
    typer.Option(
        "--mass",
        metavar="MASS",
        help='The moving mass in place of the file\'s, e.g. "5 kg" (only for a move file with a linear [mechanism]).',
        show_default=False,
    ),
]


def reflow(text: str | None) -> str | None:
    """A help text with each paragraph on one line (paragraphs apart by an empty line), for the terminal to wrap:
    a paragraph written at 120 columns must not break mid-sentence on an 80-column terminal."""
    if text is None:
        return None
    paragraphs = inspect.cleandoc(text).split("\n\n")
    return "\n\n".join(" ".join(p.split()) for p in paragraphs)


def _first_paragraph(text: str | None) -> str | None:
    return None if text is None else text.split("\n\n", 1)[0]


def reflow_help(app: Any) -> None:
    """:func:`reflow` the help of ``app``, its commands and its groups (recursively), as typer will show them; each
    command's line in its group's list is its help's first paragraph, whole (click would cut it at the first
    sentence or at the terminal's width with "...")."""
    if isinstance(getattr(app.info, "help", None), str):
        app.info.help = reflow(app.info.help)
    for info in app.registered_commands:
        info.help = reflow(info.help if isinstance(info.help, str) else inspect.getdoc(info.callback))
        if info.short_help is None:
            info.short_help = _first_paragraph(info.help)
    for group in app.registered_groups:
        reflow_help(group.typer_instance)
        if not isinstance(group.short_help, str):  # unset: typer's DefaultPlaceholder
            group.short_help = _first_paragraph(group.typer_instance.info.help)


def coerce_without_pydantic() -> None:
    """Let typer take a value that needs no conversion without building a pydantic coercer for it.

    Typer 0.2x builds a pydantic ``TypeAdapter`` for every parameter it processes, whatever the value: it
    imports pydantic (about 0.07 s) and builds one adapter per option (about 1 ms each).  For most values
    the adapter has nothing to do, and these are answered here exactly as typer's adapter would answer them:

    - None (an option left out; the group's own ``--help`` under every subcommand): typer's
      ``RuntimeParam.coerce`` returns None (``()`` for a multiple option) before it uses the adapter;
    - a ``str`` value of a ``str`` parameter: typer's ``_parse_cli_str`` and pydantic's ``str`` return it;
    - an ``int`` / ``float`` value of that very type (a default) for a parameter without min/max: pydantic
      returns it;
    - a ``str`` value of a ``Path`` parameter (no ``path_type``): typer's adapter makes it a ``Path`` with
      pydantic and hands it to typer's ``coerce_cli_path`` (the exists / file / dir checks); here it is made
      a ``Path`` with ``Path(value)`` and handed to the same function;
    - the ``str`` values of a ``list[Path]`` parameter (``import FILE...``): typer's adapter does that to each
      and returns the list (here too).

    Anything else (a number typed on the command line, choices, other lists, files, parsers) goes to typer's own
    coercer, built at its first use.  This wraps ``_TyperParameter.get_runtime_param`` (its only caller is
    ``process_value``); ``tests/test_cli_coercion.py`` compares the answers with typer's.  Guarded like
    a version check: a typer without these names is left as it is, and a second call does nothing.
    """
    try:
        from pathlib import Path

        from typer._param_types import coerce_cli_path
        from typer.core import _TyperParameter
    except ImportError:  # pragma: no cover - another typer: its own coercion is used
        return
    original = getattr(_TyperParameter, "get_runtime_param", None)
    if original is None or getattr(original, "_motorsel_light", False):
        return

    class Light:
        """The answer for values that need no conversion; typer's coercer for the others."""

        __slots__ = ("owner",)

        def __init__(self, owner: Any) -> None:
            self.owner = owner

        def coerce(self, value: Any, param: Any, ctx: Any) -> Any:
            multiple = param.multiple or param.nargs == -1
            if multiple and type(value) in (tuple, list) and all(type(v) is str for v in value):
                desc = param.type_descriptor
                kind, info = desc.validation_annotation, desc.parameter_info
                if kind == list[Path] and info.parser is None and info.path_type is None:
                    return [coerce_cli_path(Path(v), info, path_type=Path, param=param, ctx=ctx) for v in value]
            if not multiple:
                if value is None:
                    return None  # what typer's RuntimeParam.coerce returns for None
                desc = param.type_descriptor
                kind, info = desc.validation_annotation, desc.parameter_info
                if info.parser is None and type(value) is kind:
                    if kind is str:
                        return value
                    if kind in (int, float) and info.min is None and info.max is None:
                        return value
                if kind is Path and info.parser is None and info.path_type is None and type(value) is str:
                    return coerce_cli_path(Path(value), info, path_type=Path, param=param, ctx=ctx)
            return original(self.owner).coerce(value, param=param, ctx=ctx)

    def get_runtime_param(self: Any) -> Any:
        built = getattr(self, "_runtime_param", None)
        return built if built is not None else Light(self)

    get_runtime_param._motorsel_light = True  # type: ignore[attr-defined]
    _TyperParameter.get_runtime_param = get_runtime_param  # type: ignore[method-assign]


def load_options(
    time: str | None = None, distance: str | None = None, inertia: str | None = None, mass: str | None = None
) -> dict[str, str]:
    """The ``[load]`` values given on the command line, for :func:`motorsel.move.load_move` (``load=``)."""
    given = {"time": time, "distance": distance, "inertia": inertia, "mass": mass}
    return {k: v for k, v in given.items() if v is not None}


def _safe_console_class():
    """A rich ``Console`` that shows control characters in text visibly (see :func:`motorsel.safetext.visible`).

    Two hooks, so that nothing printed escapes them: every ``str`` that becomes text (``print`` arguments,
    table cells, titles) passes :meth:`render_str`, where a control character is escaped *before* rich's
    ``Text`` would silently drop some of them (BEL, CR); every segment rich finally writes passes
    :meth:`_render_buffer`, which catches text handed in as ready-made ``Text`` objects.  Rich's own
    control segments (cursor moves, the styles it renders) are left alone.
    """
    from rich.console import Console
    from rich.segment import Segment

    from motorsel.safetext import has_controls, visible

    class SafeConsole(Console):
        def render_str(self, text: str, **kwargs: Any) -> Any:
            return super().render_str(visible(text), **kwargs)

        def _render_buffer(self, buffer: Any) -> str:
            return super()._render_buffer(
                Segment(visible(seg.text), seg.style, seg.control)
                if not seg.control and has_controls(seg.text)
                else seg
                for seg in buffer
            )

    return SafeConsole


def console():
    """The stdout rich console (created lazily); control characters in printed text are shown escaped.

    Piped or captured output is not squeezed into 80 columns: wide tables stay readable in files and logs
    (180 columns), unless ``COLUMNS`` says how wide.  Emoji codes are off: a catalogue name such as
    ``:warning:`` is printed as written.
    """
    import os

    cls = _safe_console_class()
    out = cls(highlight=False, emoji=False)
    if not out.is_terminal and not os.environ.get("COLUMNS", "").strip().isdigit():
        out = cls(highlight=False, emoji=False, width=max(out.width, 180))
    return out


def err_console():
    """The stderr rich console (created lazily); control characters are shown escaped, as on stdout."""
    return _safe_console_class()(stderr=True, highlight=False, emoji=False)


def echo(text: str, *, err: bool = False) -> None:
    """``typer.echo`` of ``text`` with its control characters shown escaped (newline and tab kept)."""
    from motorsel.safetext import visible

    typer.echo(visible(text), err=err)


def error_line(message: str) -> str:
    """The one-line, markup-safe ``error: ...`` text of a message (newlines and controls shown escaped)."""
    from rich.markup import escape

    from motorsel.safetext import visible

    # escape: messages quote move-file tables such as "[load]", which rich would read as markup
    return f"[bold red]error:[/] {escape(visible(message, layout=False))}"


def cli_errors(func: F) -> F:
    """Turn motorsel's domain errors into a clean one-line message on stderr and a non-zero exit code.

    The message is printed with every control character (ESC, BEL, newline, ...) shown escaped, so that a
    file name or a cell value quoted in it can neither drive the terminal nor split the line.
    """

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        from motorsel.errors import MotorselError

        try:
            return func(*args, **kwargs)
        except MotorselError as exc:
            err_console().print(error_line(str(exc)), soft_wrap=True)
            raise typer.Exit(exc.exit_code) from None
        except FileNotFoundError as exc:
            err_console().print(error_line(f"file not found: {exc.filename}"), soft_wrap=True)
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
    """Replace inf/nan by None recursively (JSON has no infinity), and -0.0 by 0.0 (a self-locking screw's load torque
    read ``-0.0``)."""
    if isinstance(obj, float):
        return obj + 0.0 if math.isfinite(obj) else None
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
    """Print ``data`` as JSON on stdout; non-finite floats become ``null``.

    Safe for a terminal as it is: with ``ensure_ascii`` every character outside printable ASCII (ESC, BEL,
    DEL, the C1 controls...) is written as a ``\\uXXXX`` escape (``tests/test_cli_text.py`` checks it).
    """
    typer.echo(json.dumps(_finite(data), indent=2, default=_json_default, allow_nan=False, ensure_ascii=True))
