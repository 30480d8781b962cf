"""``motorsel paper``: the paper's Table 1 and Figs. 1-3, reproduced from the theory.

Only typer (and the light ``_common``) at module level: numpy, matplotlib and the library are imported
inside the commands so that ``motorsel --help`` stays fast.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from motorsel.cli._common import JsonOption, cli_errors, console, err_console, print_json

app = typer.Typer(
    help=(
        "The paper (Meier & Raider 1976) reproduced: Table 1 and Figs. 1-3 computed from the theory.\n\n"
        "Example: motorsel paper table1"
    ),
    no_args_is_help=True,
    rich_markup_mode=None,
)

OutOption = Annotated[
    Path | None,
    typer.Option(
        "--out",
        "-o",
        help="Write the figure to FILE; the format follows the suffix (.png or .svg).",
        metavar="FILE",
        show_default=False,
    ),
]
FigJsonOption = Annotated[bool, typer.Option("--json", help="Print the data behind the figure as JSON.")]
TauMinOption = Annotated[float, typer.Option("--tau-min", help="Smallest normalised move time tau_s = T_s/T_m.")]
TauMaxOption = Annotated[float, typer.Option("--tau-max", help="Largest normalised move time tau_s.")]
PointsOption = Annotated[int, typer.Option("--points", help="Number of log-spaced tau_s values.")]

_OBJ_HEAD = {"rated": "1 rated", "peak": "2 peak", "average": "3 average"}
_QTY_HEAD = {"gamma": "eta*tau_s/2", "psi_io": "psi_io", "psi_ir": "psi_ir", "psi_iav": "psi_iav"}


def _need_output(out: Path | None, as_json: bool) -> None:
    from motorsel.errors import InputError

    if out is None and not as_json:
        raise InputError("nothing to do: give --out FILE (.png or .svg) to draw the figure, or --json for its data")


def _checked(build, **kwargs):
    """Call a data builder, turning its ValueError about a bad option into an InputError."""
    from motorsel.errors import InputError

    try:
        return build(**kwargs)
    except ValueError as exc:
        raise InputError(f"invalid option value: {exc}") from None


def _check_out(out: Path | None) -> None:
    """Reject a bad --out (suffix, directory) before any work is done."""
    if out is not None:
        from motorsel.plots.paper_figs import output_format

        output_format(out)


def _emit(data, out: Path | None, as_json: bool, plot_name: str) -> None:
    """Draw ``data`` with ``motorsel.plots.paper_figs.<plot_name>`` to ``out`` and/or print it as JSON."""
    if out is not None:
        from rich.markup import escape

        from motorsel.plots import paper_figs

        written = getattr(paper_figs, plot_name)(data, out)
        err_console().print(f"wrote {escape(str(written))}", soft_wrap=True)
    if as_json:
        print_json(data.to_dict())


def _fmt(value: float | None, digits: int = 5) -> str:
    import math

    if value is None:
        return ""
    if math.isinf(value):
        return "∞"
    return f"{value:.{digits}f}"


@app.command("table1")
@cli_errors
def table1_command(as_json: JsonOption = False) -> None:
    """Table 1: the limits as tau_s -> infinity of each optimisation, computed beside the printed values.

    A red ✗ marks a printed value that the computed one does not round to (see docs/paper.md, Errata).
    With --json: {"rated": {"gamma", "psi_io", "psi_ir", "psi_iav"}, "peak": {...}, "average": {...}}
    (computed; null where unbounded).

    Example: motorsel paper table1 --json
    """
    from motorsel.paper import TABLE1_QUANTITIES, table1_rows

    rows = table1_rows()
    if as_json:
        out: dict[str, dict[str, float]] = {}
        for r in rows:
            out.setdefault(r.objective, {})[r.quantity] = r.computed
        print_json(out)
        return

    from rich.table import Table

    table = Table(
        title="Table 1  Asymptotic values as tau_s -> ∞: computed | printed",
        caption=(
            "optimisation for 1: psi_io (rated power), 2: psi_ir (peak input), 3: psi_iav (average input).\n"
            "✗: the computed value does not round to the printed digits (see docs/paper.md, Errata)"
        ),
    )
    table.add_column("", style="bold", no_wrap=True)
    for obj in _OBJ_HEAD:
        table.add_column(_OBJ_HEAD[obj], justify="right")
        table.add_column("printed", justify="right", style="dim")
    by_key = {(r.objective, r.quantity): r for r in rows}
    for qty in TABLE1_QUANTITIES:
        cells = [_QTY_HEAD[qty]]
        for obj in _OBJ_HEAD:
            r = by_key[(obj, qty)]
            mark = " [bold red]✗[/]" if r.agrees is False else ""
            cells += [_fmt(r.computed), (r.printed_text or "(blank)") + mark]
        table.add_row(*cells)
    console().print(table)


@app.command("fig1")
@cli_errors
def fig1_command(
    out: OutOption = None,
    as_json: FigJsonOption = False,
    gamma: Annotated[
        list[float] | None,
        typer.Option("--gamma", help="A Gamma = eta*tau_s/2 to draw (repeat the option); default 0.05 ... 50."),
    ] = None,
    points: Annotated[int, typer.Option("--points", help="Points in normalised time alpha.")] = 401,
) -> None:
    """Fig. 1: normalised velocity diagrams nu'(alpha) for Gamma = 0.05 ... 50, torque reversal marked.

    Example: motorsel paper fig1 --out fig1.png
    """
    _need_output(out, as_json)
    from motorsel.paper import FIG1_GAMMAS, fig1_data

    _check_out(out)
    data = _checked(fig1_data, gammas=gamma or FIG1_GAMMAS, n=points)
    _emit(data, out, as_json, "plot_fig1")


@app.command("fig2")
@cli_errors
def fig2_command(
    out: OutOption = None,
    as_json: FigJsonOption = False,
    eta: Annotated[
        list[float] | None,
        typer.Option("--eta", help="An inertia ratio in (0, 1) to draw (repeat the option); default 0.01 ... 0.9."),
    ] = None,
    tau_min: TauMinOption = 0.1,
    tau_max: TauMaxOption = 1000.0,
    points: PointsOption = 200,
) -> None:
    """Fig. 2: normalised stall power psi_io = 4 psi_m against tau_s for several inertia ratios eta (log-log).

    The thick dashed line is the minimum over eta (the rated-power optimum).

    Example: motorsel paper fig2 --out fig2.svg --eta 0.05 --eta 0.2 --eta 0.5
    """
    _need_output(out, as_json)
    from motorsel.paper import FIG2_ETAS, default_tau_s, fig2_data

    _check_out(out)
    tau = _checked(default_tau_s, points=points, lo=tau_min, hi=tau_max)
    data = _checked(fig2_data, etas=eta or FIG2_ETAS, tau_s=tau)
    _emit(data, out, as_json, "plot_fig2")


@app.command("fig3")
@cli_errors
def fig3_command(
    out: OutOption = None,
    as_json: FigJsonOption = False,
    tau_min: TauMinOption = 0.01,
    tau_max: TauMaxOption = 1e4,
    points: PointsOption = 200,
) -> None:
    """Fig. 3: optimum eta and the normalised powers psi_io, psi_ir, psi_iav against tau_s for each optimisation.

    Curves 1, 2, 3 are the optimisations for psi_io (rated power), psi_ir (peak input) and psi_iav
    (average input).  With --json: {"tau_s": [...], "rated": {"eta", "psi_io", "psi_ir", "psi_iav"},
    "peak": {...}, "average": {...}}.

    Example: motorsel paper fig3 --out fig3.png
    """
    _need_output(out, as_json)
    from motorsel.paper import default_tau_s, fig3_data

    _check_out(out)
    tau = _checked(default_tau_s, points=points, lo=tau_min, hi=tau_max)
    data = _checked(fig3_data, tau_s=tau)
    _emit(data, out, as_json, "plot_fig3")
