"""``motorsel rank MOVE.toml``: every motor and motor + gearhead of the catalogue, ranked for one move.

Only typer (and the light ``_common``) at module level; the library, numpy and rich come in inside the
command so that ``motorsel --help`` stays fast.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from motorsel.cli._common import (
    CurrentMaxOption,
    DbOption,
    DistanceOption,
    DriveOption,
    InertiaOption,
    JsonOption,
    MarginOption,
    MassOption,
    TimeOption,
    VoltageMaxOption,
    cli_errors,
    console,
    drive_options,
    err_console,
    load_options,
    print_json,
)
from motorsel.errors import InputError

if TYPE_CHECKING:
    from motorsel.rank_result import RankResult


@cli_errors
def rank_command(
    move_file: Annotated[Path, typer.Argument(metavar="MOVE.toml", help="The move file (TOML).", show_default=False)],
    top: Annotated[
        str | None,
        typer.Option("--top", "-n", help="Show the best N motors (--expand: rows; 0 = all; default: the file's, "
                     "else 15).", metavar="N"),
    ] = None,
    objective: Annotated[
        str | None,
        typer.Option("--objective", help="rated | peak | average | time | mass | price (default: the file's)."),
    ] = None,
    include_infeasible: Annotated[
        bool, typer.Option("--include-infeasible", help="Also list rejected candidates, with their reasons.")
    ] = False,
    include_flagged: Annotated[
        bool, typer.Option("--include-flagged", help="Also rank motors whose datasheet failed a consistency check.")
    ] = False,
    margin: MarginOption = None,
    allow_unchecked: Annotated[
        bool,
        typer.Option("--allow-unchecked", help="Rank candidates with limits not checked among the checked ones "
                     "(default: after them)."),
    ] = False,
    expand: Annotated[
        bool, typer.Option("--expand", help="List every coupling of a motor as its own row (default: one row per "
                           "motor, its best coupling).")
    ] = False,
    voltage_max: VoltageMaxOption = None,
    current_max: CurrentMaxOption = None,
    drive: DriveOption = None,
    series_resistance: Annotated[
        str | None,
        typer.Option(
            "--series-resistance",
            help='none | auto | a ratio rho such as 0.5 | a resistance such as "2 ohm".',
            show_default=False,
        ),
    ] = None,
    kinds: Annotated[
        str | None,
        typer.Option("--kinds", help="Couplings to rank, comma-separated: gearhead,direct (the default), gear (the "
                     "ideal gear as a reference row).", show_default=False),
    ] = None,
    vendor: Annotated[
        str | None, typer.Option("--vendor", help="Only these vendors, comma-separated.", show_default=False)
    ] = None,
    dwell: Annotated[
        str | None,
        typer.Option("--dwell", help='Rest after each move, e.g. "140 ms" (thermal check).', show_default=False),
    ] = None,
    time: TimeOption = None,
    distance: DistanceOption = None,
    inertia: InertiaOption = None,
    mass: MassOption = None,
    db: DbOption = None,
    as_json: JsonOption = False,
    export_file: Annotated[
        Path | None,
        typer.Option("--export", help="Also write the ranking to FILE (.xlsx, .csv or .json).", metavar="FILE"),
    ] = None,
    plot_file: Annotated[
        Path | None,
        typer.Option("--plot", metavar="FILE", help="Also draw the shortlist to FILE (.png or .svg)."),
    ] = None,
    plot_kind: Annotated[
        str,
        typer.Option("--plot-kind", help="power: P_m against tau_s; time: minimum move time against average heat."),
    ] = "power",
    view: Annotated[
        str,
        typer.Option("--columns", help="The table's columns: default (datasheet terms) | paper (eta, fit, tau_s, "
                     "T_m, P_m, psi) | axis (a real axis's load speed, force, load share) | wide (all of them, "
                     "uncut)."),
    ] = "default",
) -> None:
    """Rank every motor, motor + gearhead and direct-coupled motor of the catalogue for one move.

    MOVE.toml is a move file: [load] inertia, distance, time (a real axis: a [mechanism] and the load's mass
    and forces); optional [coupling], [drive], [duty], [filter] (vendors, kinds, mass and price limits)
    and [rank].  Every table and key, with units and defaults: docs/move-file.md; examples in data/examples/.
    Command-line options override the file; values with units are quoted text such as "48 V".

    By default it lists buyable couplings (catalogue gearheads, direct drive), one row per motor with its best
    coupling, the ratio its ideal gear would have, and the binding limit's margin; every checked limit keeps 10 %
    headroom (--margin), and candidates with a limit not checked come after the fully checked ones.

    Example: motorsel rank data/examples/pick_and_place.toml --top 10 --voltage-max "24 V" --time "50 ms"
    """
    _rank(**locals())


def _rank(
    move_file: Path,
    top: str | None,
    objective: str | None,
    include_infeasible: bool,
    include_flagged: bool,
    margin: str | None,
    allow_unchecked: bool,
    expand: bool,
    voltage_max: str | None,
    current_max: str | None,
    drive: str | None,
    series_resistance: str | None,
    kinds: str | None,
    vendor: str | None,
    dwell: str | None,
    time: str | None,
    distance: str | None,
    inertia: str | None,
    mass: str | None,
    db: str | None,
    as_json: bool,
    export_file: Path | None,
    plot_file: Path | None,
    plot_kind: str,
    view: str,
) -> None:
    from rich.markup import escape

    from motorsel import move as mv
    from motorsel.cli.rank_table import VIEWS
    from motorsel.selection import load_catalog, rank

    if view not in VIEWS:  # before the work, not after
        raise InputError(f"--columns {view!r}: expected one of {', '.join(VIEWS)}")
    request = mv.load_move(move_file, load=load_options(time, distance, inertia, mass))
    opts: dict[str, Any] = {}
    if top is not None:
        opts["top"] = mv.parse_top(top, "--top")
    if objective is not None:
        opts["objective"] = mv.parse_objective(objective, "--objective")
    if include_flagged:
        opts["include_flagged"] = True
    if margin is not None:
        opts["margin"] = mv.parse_margin(margin, "--margin")
    if allow_unchecked:
        opts["allow_unchecked"] = True
    if expand:
        opts["expand"] = True
    opts.update(drive_options(request, voltage_max, current_max, drive))
    if series_resistance is not None:
        mode, value = mv.parse_series_resistance(series_resistance, "--series-resistance")
        opts["series_resistance"], opts["series_value"] = mode, value
    if kinds is not None:
        opts["kinds"] = mv.parse_kinds(_split(kinds), f"--kinds {kinds!r}")
    if vendor is not None:
        opts["vendors"] = tuple(_split(vendor))
        if not opts["vendors"]:
            raise InputError(f"--vendor {vendor!r}: empty; give one or more vendor names, comma-separated")
    if dwell is not None:
        if request.spec.cycle:
            raise InputError(f"--dwell {dwell!r}: the move file's [[cycle]] gives its own rests (dwell entries)")
        opts["dwell"] = mv.parse_dwell(dwell, "--dwell")
    request = mv.override(request, origins={"vendors": "--vendor"} if vendor is not None else None, **opts)
    if export_file is not None:
        from motorsel.export import check_target

        check_target(export_file)
    if plot_file is not None:  # fail on a bad file name or kind before the work, not after
        from motorsel.plots.paper_figs import output_format
        from motorsel.plots.shortlist import KINDS

        output_format(plot_file, "--plot")
        if plot_kind not in KINDS:
            raise InputError(f"--plot-kind {plot_kind!r}: expected one of {', '.join(KINDS)}")

    from motorsel.cli.progress import progress_bar

    with progress_bar() as bar:  # the bundled import on the default database's first use
        catalog = load_catalog(db, progress=bar)
    mv.check_filter(request, catalog)  # a [filter] / --vendor value that matches nothing is a typo, not a result
    result = rank(request, catalog, include_infeasible=include_infeasible)

    if export_file is not None:
        from motorsel.export import export

        written = export(result, export_file)
        err_console().print(f"wrote {escape(str(written))}", soft_wrap=True)
    if plot_file is not None:
        from motorsel.plots.shortlist import plot_shortlist

        written = plot_shortlist(result, plot_file, kind=plot_kind)
        err_console().print(f"wrote {escape(str(written))}", soft_wrap=True)
    if as_json:
        print_json(result.to_json_dict())
    else:
        render(result, view)


def _split(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]


# --------------------------------------------------------------------------------------------------
# The table
# --------------------------------------------------------------------------------------------------


def render(result: RankResult, view: str = "default") -> None:
    """Print the header (the move and P_l), the ranked table of ``view`` (:mod:`motorsel.cli.rank_table`) with
    its legend, and the footer (counts, reasons)."""
    from motorsel.cli.rank_table import render_table

    out = console()
    out.print(header_text(result), soft_wrap=True)
    idx = result.indices()
    if len(idx):
        render_table(result, idx, view, out)
    elif result.evaluated == 0:
        out.print("[bold]No candidates to evaluate:[/] the catalogue (after the move's filter) is empty.")
    else:
        hint = "" if result.include_infeasible else " Try --include-infeasible to see why."
        out.print(f"[bold]No candidate makes this move within the limits.[/]{hint}")
    out.print(footer_text(result), soft_wrap=True)


def header_text(result: RankResult) -> str:
    """One paragraph restating the move, the limits and P_l."""
    import math

    from rich.markup import escape

    m = result.move
    req = result.request
    written = req.inputs
    inertia = written.get("load.inertia", f"{m.load_inertia:.4g} kg*m^2")
    distance = written.get("load.distance", f"{m.distance:.4g} rad")
    time = written.get("load.time", f"{m.move_time * 1e3:.4g} ms")
    ax = m.axis
    if ax is None:
        parts = [
            f"[bold]Move[/] ({escape(req.source)}): load inertia {inertia} ({m.load_inertia:.4g} kg·m²), "
            f"distance {distance} ({m.distance:.4g} rad = {math.degrees(m.distance):.4g}°), in {time} "
            f"({m.move_time * 1e3:.4g} ms); load power P_l = {_g(result.load_power)} W.",
        ]
    else:
        unit = "N" if ax.linear else "N·m"
        where = (f"{ax.mechanism.replace('_', ' ')} ({_g(ax.r_eff * 2e3 * math.pi)} mm per turn), moving mass "
                 f"{_g(ax.mass)} kg" if ax.linear else f"rotary, load inertia {_g(m.load_inertia)} kg·m²")
        dist = f"{_g(m.distance * 1e3)} mm" if ax.linear else f"{_g(math.degrees(m.distance))}°"
        parts = [
            f"[bold]Axis[/] ({escape(req.source)}): {where}, mechanism inertia {_g(ax.mechanism_inertia)} kg·m², "
            f"efficiency {_g(ax.mechanism_efficiency)} (back {_g(ax.mechanism_back_efficiency)}); "
            f"moves {dist} in {_g(m.move_time * 1e3)} ms, direction {ax.direction}; "
            f"gravity {_g(ax.gravity)} {unit}, friction {_g(ax.friction)} {unit}, process {_g(ax.force)} {unit}, "
            f"viscous {_g(ax.viscous)}; gear losses {'on' if ax.gear_losses else 'off'}; "
            f"load power P_l = {_g(result.load_power)} W.",
        ]  # fmt: skip
        if m.cycle:
            parts[0] = parts[0].replace(f"moves {dist} in {_g(m.move_time * 1e3)} ms, direction {ax.direction}; ",
                                        "the first move's ")
            parts.append(cycle_line(m))
    limits = [f"supply ≤ {_g(m.voltage_max)} V" if m.voltage_max else "supply ≤ each motor's nominal voltage"]
    if m.drive_mode == "servo":
        limits.append(f"servo drive: current limited to {_g(m.current_max)} A (it shapes the move)")
    elif m.current_max:
        limits.append(f"peak current ≤ {_g(m.current_max)} A")
    if m.profile != "optimal":
        acc = f", accelerating {m.accel_fraction:.3g} of the time"
        shape = {"trapezoid": acc, "s-curve": f"{acc}, jerk {m.jerk_fraction:.3g}"}
        limits.append(f"[bold]prescribed {m.profile}[/]{shape.get(m.profile, '')} (not the time-optimal move)")
    if m.series_resistance == "auto":
        limits.append("series resistance: auto" + (f" (sized for the {100 * req.margin:.3g} % margin)"
                                                   if req.margin > 0 else ""))  # fmt: skip
    elif m.series_resistance == "rho":
        limits.append(f"series resistance rho = {_g(m.series_value)}")
    elif m.series_resistance == "ohm":
        limits.append(f"series resistance {_g(m.series_value)} Ω")
    if m.dwell is not None:
        limits.append(f"dwell {_g(m.dwell * 1e3)} ms at {m.ambient - 273.15:.4g} °C")
    elif m.cycle:
        limits.append(f"ambient {m.ambient - 273.15:.4g} °C")
    if m.winding_temperature is not None:
        limits.append(f"winding at {m.winding_temperature - 273.15:.4g} °C")
    elif m.repeats:
        limits.append("winding at its cycle's temperature")
    parts += [f"[dim]Note: {escape(note)}[/]" for note in req.notes]  # what the move file left to a default
    from motorsel.rank_screen import listed_kinds

    ranked = listed_kinds(req)
    free = f"free in {_g(m.ratio_min)}..{_g(m.ratio_max)}"
    names = [f"ideal gear ({free})" if k == "gear" else k for k in ranked]
    ideal = "" if "gear" in ranked else f"; ratio needed: each motor's ideal gear ({free})"
    checked = "" if req.allow_unchecked else ", fully checked candidates first"
    parts.append(
        f"Couplings ranked: {', '.join(names)}{ideal}; "
        + "; ".join(limits)
        + f"; margin ≥ {100 * req.margin:.3g}% on every checked limit{checked}; objective [bold]{m.objective}[/]."
    )
    return "\n".join(parts)


def footer_text(result: RankResult) -> str:
    """Counts of candidates evaluated, feasible and rejected by reason."""
    import numpy as np
    from rich.markup import escape

    from motorsel.core.engine import COUPLINGS
    from motorsel.rank_screen import listed_kinds

    r = result.engine
    ranked = listed_kinds(result.request)
    counts = {k: int(np.count_nonzero(r.coupling == i)) for i, k in enumerate(COUPLINGS) if np.any(r.coupling == i)}
    per_kind = ", ".join(f"{k} {n}" for k, n in counts.items() if k in ranked)
    if "gear" in counts and "gear" not in ranked:
        per_kind += f"; and the ideal gear of each motor for the ratio needed, not ranked: {counts['gear']}"
    idx = result.indices()
    shown = len(idx)
    top = "" if result.top == 0 else f" (--top {result.top}; 0 = all)"
    if result.request.expand:
        listing = f"{shown} shown{top}"
    else:
        n = result.motors_ranked
        rejected = ", a rejected motor's closest to feasible" if not r.feasible[idx].all() else ""
        listing = (f"{n} motor{'' if n == 1 else 's'} ranked; {shown} shown{top}, a ranked motor's best coupling per "
                   f"row{rejected} (--expand: every coupling)")  # fmt: skip
    lines = [f"{result.evaluated} candidates evaluated ({per_kind}); {result.feasible} feasible; {listing}."]
    feasible = r.order
    if not result.request.allow_unchecked and np.any(r.unchecked[feasible] != 0) and np.any(r.unchecked[feasible] == 0):
        lines.append("Candidates with a limit not checked rank after the fully checked ones (--allow-unchecked: "
                     "together).")  # fmt: skip
    rejected = result.rejected_by_reason()
    if rejected:
        lines.append("Rejected: " + "; ".join(f"{escape(reason)}: {n}" for reason, n in rejected.items()) + ".")
    lower = lower_limit_might_pass(result)
    if lower:
        lines.append(f"Servo drive: each move uses the drive's full current limit; {lower} candidate"
                     f"{'' if lower == 1 else 's'} rejected only for heat or gearhead torque might pass with a lower "
                     "limit set on the drive (not searched: try a smaller --current-max; docs/drives.md).")  # fmt: skip
    unchecked = result.unchecked_by_reason()
    if unchecked:
        lines.append(
            "Not checked (catalogue lacks the data): "
            + "; ".join(f"{escape(k)}: {n}" for k, n in unchecked.items())
            + "."
        )
    left = {k: n for k, n in result.filtered_out.items() if n}
    if left:
        lines.append("Left out by \\[filter]: " + ", ".join(f"{n} {k}" for k, n in left.items()) + ".")
    return "\n".join(lines)


def lower_limit_might_pass(result: RankResult) -> int:
    """On a servo drive: the listed candidates rejected only for what the current drives (heat, winding
    temperature, gearhead peak and RMS torque, the margin), which a lower current limit can relieve (the engine
    runs every move at the full limit: a larger one can reject a candidate a smaller one passes)."""
    import numpy as np

    from motorsel.core import engine as eng
    from motorsel.rank_screen import MARGIN, listed

    if result.request.spec.drive_mode != "servo":
        return 0
    r = result.engine
    relieved = np.uint32(eng.THERMAL | eng.WINDING | eng.GEARHEAD_TORQUE | eng.GEARHEAD_CONTINUOUS | MARGIN)
    only = (r.reasons != 0) & ((r.reasons & ~relieved) == 0) & ((r.reasons & relieved & ~np.uint32(MARGIN)) != 0)
    return int(np.count_nonzero(only & listed(result.request, r)))


def cycle_line(m: Any) -> str:
    """``Cycle: 1) 300 mm up in 400 ms, 2.5 kg; rest 100 ms  2) ...; period 1.1 s.``"""
    import math

    texts = []
    for c in m.cycle:
        ax = c.axis
        back = "-" if ax.gravity == 0 and ax.direction != m.cycle[0].axis.direction else ""  # the way back
        dist = f"{back}{_g(c.distance * 1e3)} mm" if ax.linear else f"{back}{_g(math.degrees(c.distance))}°"
        load = f"{_g(ax.mass)} kg" if ax.linear else f"{_g(c.load_inertia)} kg·m²"
        way = f" {ax.direction}" if ax.gravity > 0 else ""
        rest = f"; rest {_g(c.dwell * 1e3)} ms" if c.dwell > 0 else ""
        texts.append(f"{dist}{way} in {_g(c.move_time * 1e3)} ms, {load}{rest}")
    steps, i = [], 0
    while i < len(texts):  # equal moves in a row once: "1-5) 60° in 120 ms, ...; rest 250 ms"
        j = i
        while j + 1 < len(texts) and texts[j + 1] == texts[i]:
            j += 1
        steps.append(f"{i + 1}{f'-{j + 1}' if j > i else ''}) {texts[i]}")
        i = j + 1
    period = sum(c.move_time + c.dwell for c in m.cycle)
    return f"[bold]Cycle[/]: {'  '.join(steps)}; period {_g(period)} s."


def _g(x: float | None) -> str:
    import math

    if x is None or not math.isfinite(x):
        return "–"
    if x == 0:
        return "0"
    a = abs(x)
    if a >= 1e7:  # beyond the digits a float holds or a reader counts ("540 000 000 000 000 128 W")
        return f"{x:.3e}"
    if a >= 1000:
        return f"{x:,.0f}".replace(",", " ")
    if a >= 100:
        return f"{x:.0f}"
    if a >= 0.01:
        return f"{x:.3g}"
    return f"{x:.2e}"
