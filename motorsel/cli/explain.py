"""``motorsel explain VENDOR PART MOVE.toml``: one candidate's move in numbers and pictures.

Only typer (and the light ``_common``) at module level; the library, numpy, rich and matplotlib are
imported inside the command.
"""

from __future__ import annotations

import math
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

if TYPE_CHECKING:
    from motorsel.explain import Explanation

HELP = """Explain one motor (its row in `motorsel rank`, or a gearhead, a fixed ratio, direct) for a move.

Prints the datasheet values used, the derived T_m, P_m, tau_s, P_l, the coupling and eta, the two phases of
the move, currents, powers and each limit with its margin, how the same setup serves other distances and
times, the optimum motor inertia for direct drive, and the time-optimal move beside a trapezoid and a
triangle of the same move.  With --out DIR, also writes six pictures (PNG and SVG): the move against time,
the speed-torque path (with the motor's continuous and intermittent ranges, the RMS point and a table of
operating points against their limits), move time against gear ratio, series resistance, the candidate on the
paper's Fig. 3, and every limit in per cent.

For a real axis (a [mechanism], a mass or load forces) it shows the loaded move the engine solved, in the
axis's own units (travel, m/s, N) and at the motor: each direction's phases, peaks, the split of the motor
torque between the load and the acceleration, energy and holding; --out writes three pictures (the move
against time; the speed-torque plane with the load's torque line, the holding point, the motor's ranges and
the operating points; the limits in %); for a duty cycle ([[cycle]]) also a Cycle table (each move with its
rest: distance, time, voltage, peaks, where its energy goes, its nearest limit; the totals), the bus and its
shunt, the binding move and the winding's peak, and two more pictures (the cycle over two periods: speed,
torque and current, travel and the winding temperature; the energy in and out per move and per cycle).

Without --gearhead, --ratio or --direct: the motor's row in `motorsel rank` for the move file (its best
feasible coupling; the free ideal gear where none is ranked), and where it stands there.  --time, --distance,
--inertia and --mass replace the move file's values, as in `motorsel rank`; the verdict holds the candidate to
the move file's [rank] margin (default 0.1) or --margin.

Example: motorsel explain maxon 148867 data/examples/pick_and_place.toml --gearhead maxon 203115 --out figs
"""


@cli_errors
def explain_command(
    vendor: Annotated[str, typer.Argument(metavar="VENDOR", help="Motor vendor, e.g. maxon.", show_default=False)],
    part_number: Annotated[str, typer.Argument(metavar="PART", help="Motor part number.", show_default=False)],
    move_file: Annotated[Path, typer.Argument(metavar="MOVE.toml", help="The move file (TOML).", show_default=False)],
    gearhead: Annotated[
        tuple[str, str] | None,
        typer.Option("--gearhead", metavar="VENDOR PART", help="A compatible catalogue gearhead.", show_default=False),
    ] = None,
    ratio: Annotated[
        str | None,
        typer.Option("--ratio", help="A fixed ideal gear ratio G (motor turns per load turn).", metavar="G"),
    ] = None,
    direct: Annotated[bool, typer.Option("--direct", help="Couple the load directly to the motor shaft.")] = False,
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            help="Write the six pictures (a real axis: three; a duty cycle: five) as PNG and SVG into DIR.",
            metavar="DIR",
        ),
    ] = None,
    distance: DistanceOption = None,
    time: TimeOption = None,
    inertia: InertiaOption = None,
    mass: MassOption = None,
    margin: MarginOption = None,
    voltage_max: VoltageMaxOption = None,
    current_max: CurrentMaxOption = None,
    drive: DriveOption = None,
    as_json: JsonOption = False,
    db: DbOption = None,
) -> None:
    from motorsel import move as mv
    from motorsel.errors import InputError
    from motorsel.explain import Coupling, explain

    chosen = [name for name, on in (("--gearhead", gearhead is not None), ("--ratio", ratio is not None),
                                    ("--direct", direct)) if on]  # fmt: skip
    if len(chosen) > 1:
        raise InputError(f"{' and '.join(chosen)}: give at most one of --gearhead, --ratio, --direct")
    if gearhead is not None:
        coupling = Coupling("gearhead", gearhead_vendor=gearhead[0], gearhead_part_number=gearhead[1])
    elif ratio is not None:
        try:
            g = float(ratio)
        except ValueError:
            raise InputError(f"--ratio {ratio!r}: expected a gear ratio > 0 (motor turns per load turn)") from None
        if not (math.isfinite(g) and g > 0):
            raise InputError(f"--ratio {g:g}: expected a gear ratio > 0 (motor turns per load turn)")
        coupling = Coupling("gear", ratio=g)
    elif direct:
        coupling = Coupling("direct")
    else:  # the motor's row in the ranking (else its free ideal gear)
        coupling = None
    request = mv.load_move(move_file, load=load_options(time, distance, inertia, mass))
    if margin is not None:
        request = mv.override(request, margin=mv.parse_margin(margin, "--margin"))
    request = mv.override(request, **drive_options(request, voltage_max, current_max, drive))  # as rank's
    if out is not None:
        from motorsel.plots.explain_figs import check_out_dir

        check_out_dir(out)
    ex = explain(request, vendor, part_number, db, coupling=coupling)
    if out is not None:
        from rich.markup import escape

        from motorsel.plots.explain_figs import plot_explanation

        written = plot_explanation(ex, out)
        err_console().print(f"wrote {len(written)} pictures to {escape(str(out))}", soft_wrap=True)
    if as_json:
        print_json(ex.to_json_dict())
    else:
        render(ex)


# --------------------------------------------------------------------------------------------------
# The report
# --------------------------------------------------------------------------------------------------

_RPM = 60.0 / (2.0 * math.pi)

# field -> (display unit, SI -> display factor, offset)
_DISPLAY = {
    "nominal_voltage": ("V", 1.0, 0.0),
    "no_load_speed": ("rpm", _RPM, 0.0),
    "stall_torque": ("mN·m", 1e3, 0.0),
    "rotor_inertia": ("g·cm²", 1e7, 0.0),
    "terminal_resistance": ("Ω", 1.0, 0.0),
    "torque_constant": ("mN·m/A", 1e3, 0.0),
    "stall_current": ("A", 1.0, 0.0),
    "max_speed": ("rpm", _RPM, 0.0),
    "nominal_current": ("A", 1.0, 0.0),
    "thermal_resistance_winding_housing": ("K/W", 1.0, 0.0),
    "thermal_resistance_housing_ambient": ("K/W", 1.0, 0.0),
    "max_winding_temperature": ("°C", 1.0, -273.15),
    "thermal_time_constant_winding": ("s", 1.0, 0.0),
    "thermal_time_constant_motor": ("s", 1.0, 0.0),
    "no_load_current": ("mA", 1e3, 0.0),
    "mass": ("g", 1e3, 0.0),
    "price": ("", 1.0, 0.0),
}


def _g(x: Any) -> str:
    from motorsel.cli.rank import _g as g

    return g(x)


def datasheet_table(ex: Explanation) -> Any:
    """The datasheet values used, as printed and in SI (a rich Table)."""
    from rich.markup import escape as e
    from rich.table import Table

    t = Table(title="Datasheet values used", title_justify="left", pad_edge=False)
    for col in ("field", "value", "SI", "original", "used for"):
        t.add_column(col, justify="right" if col in ("value", "SI") else "left")
    for f in ex.motor["fields"]:
        unit, k, off = _DISPLAY[f["field"]]
        val = f["value"]
        shown = "–" if not math.isfinite(val) else f"{_g(val * k + off)} {unit}".strip()
        si = "–" if not math.isfinite(val) else f"{val:.4g} {f['unit']}".strip()
        orig = e(f["original"] or "") + (" [dim](derived)[/]" if f["derived"] else "")
        t.add_row(f["field"], shown, si, orig, f["used_for"])
    return t


def limits_table(ex: Explanation) -> Any:
    """Every limit with its value, margin and status (a rich Table)."""
    from rich.table import Table

    lt = Table(title="Limits", title_justify="left", pad_edge=False)
    for col in ("check", "value", "limit", "margin", "status"):
        lt.add_column(col, justify="left" if col in ("check", "status") else "right")
    fmt = {"supply voltage": ("V", 1.0), "peak current": ("A", 1.0), "peak motor speed": ("rpm", _RPM),
           "gearhead peak torque": ("N·m", 1.0), "gearhead RMS torque over the cycle": ("N·m", 1.0),
           "average motor dissipation": ("W", 1.0),
           "winding temperature rise in a move": ("K", 1.0)}  # fmt: skip
    colour = {"ok": "green", "exceeded": "red", "unchecked": "yellow", "none": "dim", "no move": "dim"}
    for row in ex.limits:
        unit, k = fmt[row["check"]]
        status = {"none": "no limit given", "unchecked": "unchecked (no data)"}.get(row["status"], row["status"])
        margin = "–" if row["margin"] is None else f"{100 * row['margin']:.0f}%"
        check = row["check"]
        if ex.move.cycle and check == "winding temperature rise in a move":  # the periodic peak of the cycle
            check = "winding temperature rise, peak in the cycle"
        lt.add_row(check, f"{_g(row['value'] * k)} {unit}", f"{_g(row['limit'] * k)} {unit}", margin,
                   f"[{colour[row['status']]}]{status}[/]")  # fmt: skip
    return lt


def ranking_text(ex: Explanation) -> str:
    """Where the candidate stands in ``motorsel rank`` for the same move file: its motor among the motors (one
    row per motor) and the candidate among the candidates (``--expand``)."""
    c = ex.candidate
    if c.get("motor_rank") is None:
        return "Ranking: not in `motorsel rank` for this move file (no listed coupling of this motor is feasible)."
    head = f"Ranking: motor #{c['motor_rank']} of {c['motors_ranked']} in `motorsel rank` for this move file"
    more = c["more_couplings"]
    if c.get("rank") is None:
        return (f"{head} with another coupling ({more} feasible coupling{'s' if more != 1 else ''} of this motor: "
                "--expand); this coupling is not ranked.")  # fmt: skip
    others = f"{more} other feasible coupling{'s' if more != 1 else ''} of this motor: --expand" if more else (
        "no other feasible coupling of this motor")  # fmt: skip
    if c["best_of_motor"]:
        return f"{head}, this coupling its row (candidate {c['rank']} of {c['ranked_among']}; {others})."
    return f"{head}, its row another coupling; this one is candidate {c['rank']} of {c['ranked_among']} ({others})."


def verdict_text(ex: Explanation) -> str:
    """``Verdict: feasible``, ``Verdict: feasible, 2 limits not checked: gearhead inertia, winding temperature``
    (what the catalogue could not check is part of the verdict), ``Verdict: rejected, within every limit but
    margin 4.24% < 10% on ...`` (short of the ``[rank] margin`` / ``--margin``), or ``Verdict: not feasible:
    <reasons>`` (rich markup)."""
    from rich.markup import escape as e

    from motorsel.core.spec import REASON_TEXT, SHORT_TEXT

    c = ex.candidate
    if c["reasons"] and all(r.startswith("margin ") for r in c["reasons"]):  # within every limit, short of the margin
        return "Verdict: [red]rejected[/], within every limit but " + e("; ".join(c["reasons"]))
    if not c["feasible"]:
        return "Verdict: [red]not feasible[/]: " + e("; ".join(c["reasons"]))
    short = {REASON_TEXT[b]: name for b, name in SHORT_TEXT.items()}
    missing = [short.get(text, text) for text in c.get("unchecked", [])]
    if not missing:
        return "Verdict: [green]feasible[/]"
    n = len(missing)
    limits = f"{n} limit{'s' if n > 1 else ''} not checked"
    return f"Verdict: [green]feasible[/], [yellow]{limits}[/]: {e(', '.join(missing))}"


def profiles_tables(ex: Explanation) -> list:  # -> rich Tables (rich is imported lazily)
    """The optimal move beside a trapezoid and a triangle of the same move (:mod:`motorsel.explain.compare`), a
    table for each distinct move (one for a single move); empty where there is no move."""
    p = ex.profiles
    if not p:
        return []
    moves = p["moves"]
    several = len(moves) > 1 or len(moves[0]["moves"]) > 1
    tables = [_profiles_table(mv["rows"], _move_words(ex, mv) if several else "") for mv in moves]
    tables[-1].caption = (
        "The optimal move (full torque on the motor's own speed-torque line, then full braking) needs the least "
        "voltage for the move time. Its shortest move is the servo drive's (current-limited), which a prescribed "
        "profile needs too.")  # fmt: skip
    tables[-1].caption_justify = "left"
    return tables


def _move_words(ex: Explanation, mv: dict) -> str:
    """``Move 2 of the cycle: 300 mm in 200 ms`` (or ``The move up: ...``, ``Moves 1-6 of the cycle: ...``)."""
    names = mv["moves"]
    if names[0].isdigit():
        nums = [int(n) for n in names]
        run = len(nums) > 1 and nums == list(range(nums[0], nums[-1] + 1))
        which = (f"moves {nums[0]}-{nums[-1]}" if run else "moves " + ", ".join(names) if len(nums) > 1
                 else f"move {names[0]}") + " of the cycle"  # fmt: skip
    else:
        which = "the move " + " and ".join(names)
    which = which[0].upper() + which[1:]
    linear = bool((ex.axis or {}).get("linear"))
    sign = "-" if names[0].isdigit() and mv.get("direction") == "down" else ""  # as the cycle's file writes it
    dist = f"{sign}{_g(mv['distance'] * 1e3)} mm" if linear else f"{sign}{_g(math.degrees(mv['distance']))}°"
    return f"{which}: {dist} in {_g(mv['move_time'] * 1e3)} ms"


def _profiles_table(rows: dict, which: str):  # -> rich Table
    from rich.table import Table

    names = list(rows)
    title = "The time-optimal move against prescribed profiles (same motor, gear and move)"
    t = Table(title=title + (f"\n{which}" if which else ""), title_justify="left")
    t.add_column("")
    for n in names:
        t.add_column(n, justify="right")
    opt = rows["optimal"]

    def cell(n: str, key: str, scale: float, unit: str) -> str:
        v = rows[n][key]
        if v is None:
            return "–"
        text = f"{_g(v * scale)} {unit}"
        if n != "optimal" and opt[key] is not None and opt[key] > 0:
            text += f" ({v / opt[key] - 1.0:+.0%})"
        return text

    for label, key, scale, unit in (
        ("supply voltage needed", "voltage", 1.0, "V"),
        ("peak current", "peak_current", 1.0, "A"),
        ("peak motor torque", "peak_torque", 1e3, "mN·m"),
        ("RMS motor torque over the move", "rms_torque", 1e3, "mN·m"),
        ("peak motor speed", "peak_speed", _RPM, "rpm"),
        ("energy from the supply", "energy_drawn", 1.0, "J"),
        ("copper loss", "copper_loss", 1.0, "J"),
        ("shortest move, supply and current limits", "shortest", 1e3, "ms"),
    ):
        t.add_row(label, *(cell(n, key, scale, unit) for n in names))
    return t


def render(ex: Explanation) -> None:
    """Print the report (rich)."""
    if ex.axis:
        from motorsel.cli.explain_axis import render_axis

        render_axis(ex)
        return
    from rich.markup import escape as e
    from rich.table import Table

    out = console()  # the safe console (control characters shown escaped), 180 columns when piped
    c, d, m = ex.candidate, ex.derived, ex.move
    mo = ex.motor
    out.print(f"[bold]{e(mo['vendor'])} {e(mo['part_number'])}[/] {e(mo['name'])}", soft_wrap=True)
    out.print(
        f"[bold]Move[/] ({e(ex.request.source)}): I_l = {m.load_inertia:.4g} kg·m², N_ls = {m.distance:.4g} rad "
        f"({math.degrees(m.distance):.4g}°) in T_s = {m.move_time * 1e3:.4g} ms; objective {m.objective}.",
        soft_wrap=True,
    )
    if mo["flagged"]:
        out.print("[yellow]This motor is flagged by a catalogue consistency check.[/]")

    out.print(datasheet_table(ex))

    gh = mo.get("gearhead")
    if c["coupling"] == "gearhead" and gh:
        how = (f"gearhead {e(gh['vendor'])} {e(gh['part_number'])} ({e(gh['kind'])}), G = {_g(gh['ratio'])}:1, "
               f"input inertia {_g(gh['inertia'] * 1e7)} g·cm²")  # fmt: skip
    elif c["coupling"] == "gear":
        how = f"ideal gear G = {_g(c['gear_ratio'])}:1"
    else:
        how = "direct, G = 1"
    if c["rho"] > 0:
        how += f"; series resistance {_g(c['series_resistance'])} Ω (rho = {_g(c['rho'])})"
    opt = ", ".join(f"{k} {v:.4g} (G {_g(d['gear_ratio_opt'][k])})" for k, v in d["eta_opt"].items())
    out.print(
        f"\n[bold]Derived[/]: T_m = {_g(d['T_m'] * 1e3)} ms, P_m = {_g(d['P_m'])} W, tau_s = {_g(d['tau_s'])}"
        f" (tau_s* = {_g(d['tau_s_star'])}), P_l = {_g(d['P_l'])} W, Gamma* = {_g(d['gamma'])}.\n"
        f"[bold]Coupling[/]: {how}; eta = {c['eta']:.4g}, fit = {c['fit']:.4g} (vs {d['fit_objective']} "
        f"optimum).\n  eta_opt per objective: {opt}; inertia-match ratio sqrt(I_l/I_m) = "
        f"{_g(d['inertia_match_ratio'])}.",
        soft_wrap=True,
    )
    out.print(ranking_text(ex), soft_wrap=True, markup=False)
    ph = ex.phases
    out.print(
        f"[bold]Move[/]: accelerate 0 → {_g(ph['reversal_time'] * 1e3)} ms (alpha_r = {ph['reversal_alpha']:.4f}, "
        f"{_g(math.degrees(ph['acceleration']['distance']))}°), decelerate to {_g(m.move_time * 1e3)} ms "
        f"({_g(math.degrees(ph['deceleration']['distance']))}°); at reversal motor speed "
        f"{_g(ph['reversal_motor_speed'] * _RPM)} rpm, load speed {_g(ph['reversal_load_speed'] * _RPM)} rpm.",
        soft_wrap=True,
    )
    if ph.get("second_switch_time") is not None:
        out.print(
            f"[bold]Inductance[/]: L/R = {_g(ph['electrical_time_constant'] * 1e3)} ms, solved in the move: the "
            f"voltage reverses at {_g(ph['reversal_time'] * 1e3)} ms and returns to +U at "
            f"{_g(ph['second_switch_time'] * 1e3)} ms to bring the braking current to zero at rest "
            "(docs/inductance.md).",
            soft_wrap=True,
        )
    out.print(
        f"[bold]Drive[/]: supply {_g(c['voltage'])} V (k = {c['voltage_fraction']:.4g} of nominal), stall current "
        f"{_g(c['stall_current'])} A, peak current {_g(c['peak_current'])} A, peak speed "
        f"{_g(c['peak_speed'] * _RPM)} rpm, peak torque at the load {_g(c['peak_torque'] * 1e3)} mN·m.\n"
        f"[bold]Power[/]: input at stall {_g(c['input_power_stall'])} W, "
        + ("peak " if ph.get("second_switch_time") is not None else "just after reversal ")
        + f"{_g(c['input_power_peak'])} W, average {_g(c['input_power_avg'])} W; motor dissipation "
        f"{_g(c['motor_dissipation_avg'])} W"
        + (" averaged over the cycle" if m.dwell is not None else " over the move")
        + f"; shortest move within every limit {_g(c['min_move_time'] * 1e3)} ms.",
        soft_wrap=True,
    )

    out.print(limits_table(ex))
    out.print(verdict_text(ex), soft_wrap=True)
    for pt in profiles_tables(ex):
        out.print(pt)

    gm = ex.general
    how = "the move with L" if gm.get("inductance") else "Eqs. 51-52"
    gt = Table(title=f"Other moves with this setup ({how} at {_g(gm['operating_voltage'])} V; and within every "
               f"limit: supply up to {_g(gm['voltage_limit'])} V, current, speed, torque, heat)", title_justify="left",
               pad_edge=False)  # fmt: skip
    for col in ("distance", "time at U", "time within limits", "time", "distance at U", "distance within limits"):
        gt.add_column(col, justify="right")
    for i in range(len(gm["factors"])):
        gt.add_row(
            f"{_g(math.degrees(gm['distance'][i]))}°",
            f"{_g(gm['time_at_operating_voltage'][i] * 1e3)} ms",
            f"{_g(gm['time_within_limits'][i] * 1e3)} ms",
            f"{_g(gm['time'][i] * 1e3)} ms",
            f"{_g(math.degrees(gm['distance_at_operating_voltage'][i]))}°",
            f"{_g(math.degrees(gm['distance_within_limits'][i]))}°",
        )
    out.print(gt)

    dd = ex.direct
    tm = dd["this_motor"]
    ims = ", ".join(f"{k} {_g(v['optimum_inertia'] * 1e7)} g·cm² (eta_op {v['eta_opt']:.3g})"
                    for k, v in tm["optimum"].items())  # fmt: skip
    out.print(
        f"\n[bold]Direct drive[/]: this motor's rotor {_g(tm['rotor_inertia'] * 1e7)} g·cm² (eta {tm['eta']:.3g}, "
        f"fit {tm['fit']:.3g}, {'feasible' if tm['feasible'] else 'not feasible'}); optimum motor inertia "
        f"I_m = I_l eta_op/(1 - eta_op) at its tau_s*: {ims}.",
        soft_wrap=True,
    )
    if dd["closest"]:
        ct = Table(title=f"Catalogue motors closest to their direct-drive optimum ({dd['objective']})",
                   title_justify="left", pad_edge=False)  # fmt: skip
        for col in ("motor", "I_m g·cm²", "I_m,op g·cm²", "ratio", "fit", "supply V", "direct drive"):
            ct.add_column(col, justify="left" if col in ("motor", "direct drive") else "right")
        for r in dd["closest"]:
            ct.add_row(
                f"{e(r['vendor'])} {e(r['part_number'])}",
                _g(r["rotor_inertia"] * 1e7),
                _g(r["optimum_inertia"] * 1e7),
                _g(r["inertia_ratio_to_optimum"]),
                f"{r['fit']:.3g}",
                _g(r["voltage"]),
                "[green]feasible[/]" if r["feasible"] else "[red]" + e("; ".join(r["reasons"])) + "[/]",
            )
        out.print(ct)
    out.print("\n[bold]Assumptions[/] (Meier & Raider 1976):")
    for a in ex.assumptions:
        out.print(f"  • {e(a)}", soft_wrap=True)
    for n in ex.notes:
        out.print(f"[yellow]{e(n)}[/]", soft_wrap=True)
