"""The ``motorsel explain`` report for a real axis: the loaded move in the axis's own units and at the motor.

Imported by :func:`motorsel.cli.explain.render` only when the move has an axis; rich is imported inside.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from motorsel.cli._common import console
from motorsel.cli.explain import _RPM, _g, datasheet_table, limits_table, profiles_tables, ranking_text, verdict_text

if TYPE_CHECKING:
    from motorsel.explain import Explanation


def _units(ax: dict[str, Any]) -> dict[str, Any]:
    """Display units of the load's travel, speed and force, with their SI factors."""
    if ax["linear"]:
        return {"pos": ("mm", 1e3), "speed": ("m/s", 1.0), "force": ("N", 1.0)}
    return {"pos": ("°", 180.0 / math.pi), "speed": ("rpm", _RPM), "force": ("N·m", 1.0)}


def _q(value: float, unit: tuple[str, float]) -> str:
    name, k = unit
    return f"{_g(value * k)}{'' if name == '°' else ' '}{name}"


def _mnm(x: float) -> str:
    return f"{_g(x * 1e3)} mN·m"


def axis_header(ex: Explanation) -> str:
    """One paragraph: the mechanism, the load's forces and the move (rich markup)."""
    from rich.markup import escape as e

    m, ax = ex.move, ex.axis
    u = _units(ax)
    fu = u["force"][0]
    if ax["linear"]:
        where = (f"{ax['mechanism'].replace('_', ' ')} ({_g(ax['r_eff'] * 2e3 * math.pi)} mm per turn of its input), "
                 f"moving mass {_g(ax['mass'])} kg, mechanism inertia {_g(ax['mechanism_inertia'] * 1e7)} g·cm², "
                 f"efficiency {_g(ax['mechanism_efficiency'])} (back {_g(ax['mechanism_back_efficiency'])})"
                 )  # fmt: skip
    else:
        where = f"rotary (the load on the coupling's output), load inertia {_g(ax['load_inertia'])} kg·m²"
    back = {"up": "", "down": "", "both": " and back"}[ax["direction"]]
    notes = "".join(f"\n[dim]Note: {e(n)}[/]" for n in ex.request.notes)  # what the move file left to a default
    if m.cycle:  # the moves are listed below; the forces are the first move's
        from motorsel.cli.rank import cycle_line

        what, whose = f"a duty cycle of {len(m.cycle)} moves", "move 1: "
        notes = "\n" + cycle_line(m) + notes
    else:
        what = (f"moves {_q(m.distance, u['pos'])}{back} in {_g(m.move_time * 1e3)} ms (direction {ax['direction']}, "
                f"average {_q(ax['average_speed'], u['speed'])})")  # fmt: skip
        whose = ""
    return (
        f"[bold]Axis[/] ({e(ex.request.source)}): {where}; {what}; {whose}gravity {_g(ax['gravity'])} {fu}, "
        f"friction {_g(ax['friction'])} {fu}, process {_g(ax['process_force'])} {fu}, viscous {_g(ax['viscous'])}; "
        f"gear losses {'on' if ax['gear_losses'] else 'off'}; objective {m.objective}.{notes}"
    )


def _coupling_text(ex: Explanation) -> str:
    from rich.markup import escape as e

    c, ax, d = ex.candidate, ex.axis, ex.derived
    gh = ex.motor.get("gearhead")
    if c["coupling"] == "gearhead" and gh:
        how = (f"gearhead {e(gh['vendor'])} {e(gh['part_number'])} ({e(gh['kind'])}), G = {_g(gh['ratio'])}:1, "
               f"efficiency {_g(ax['gear_efficiency'])}, input inertia {_g(gh['inertia'] * 1e7)} g·cm²")  # fmt: skip
    elif c["coupling"] == "gear":
        how = f"ideal gear G = {_g(c['gear_ratio'])}:1 (lossless)"
    else:
        how = "direct, G = 1"
    if c["rho"] > 0:
        how += f"; series resistance {_g(c['series_resistance'])} Ω (rho = {_g(c['rho'])})"
    lines = [f"\n[bold]Coupling[/]: {how}."]
    if "motor_per_load" in ax:
        n = ax["motor_per_load"]
        per_turn = (f"{_g(2e3 * math.pi / n)} mm of travel per motor turn ({_g(n)} rad/m)" if ax["linear"]
                    else f"{_g(n)} motor turns per load turn")  # fmt: skip
        lines.append(f"  The motor drives the load at {per_turn}.")
    g_un = d["gear_ratio_unloaded"]
    lo, hi = ax["ratio_range"]
    outside = "" if lo <= g_un <= hi else f", outside the move file's free-gear range {_g(lo)}..{_g(hi)}"
    lines.append(
        f"  Without the load's forces and losses (the paper's optimum) this motor's ideal gear would be "
        f"G = {_g(g_un)}:1 (eta_opt {d['eta_opt_unloaded']:.3g}{outside}); this coupling: eta {c['eta']:.3g}, "
        f"fit {c['fit']:.4g} (its rated power over the one on its best free gear with the load)."
    )
    if "motor_inertia" in ax:
        lines.append(
            f"[bold]Inertia[/]: the motor's own (rotor + gearhead input) {_g(ax['motor_inertia'] * 1e7)} g·cm², the "
            f"load and mechanism reflected to the motor shaft {_g(ax['reflected_inertia'] * 1e7)} g·cm²: inertia "
            f"ratio {_g(ax['inertia_ratio'])} (load / motor)."
        )
        i0 = ex.motor["values"].get("no_load_current", math.nan)
        known = math.isfinite(i0) and ax["gear_losses"]
        friction = _mnm(ax["motor_friction"]) if known else "not counted (no no-load current given, or gear losses off)"
        lines.append(
            f"[bold]Load[/]: {_mnm(ax['load_torque'])} at the motor shaft from the constant "
            f"{'force' if ax['linear'] else 'torque'} (through the chain's losses), {100 * ax['load_share']:.0f}% of "
            f"the motor's stall torque at the operating voltage; the motor's own friction k_t I_0: {friction}."
        )
    return "\n".join(lines)


def _move_table(ex: Explanation) -> Any:
    """Each direction of the move in a column: voltage, phases, peaks, forces, torque split, energy, holding."""
    from rich.table import Table

    u = _units(ex.axis)
    pos = u["pos"]
    dirs = list(ex.phases)
    names = " and ".join(dirs) if len(dirs) < 3 else ", ".join(dirs[:-1]) + " and " + dirs[-1]
    prescribed = ex.move.profile != "optimal"
    how = f" (the prescribed {ex.move.profile} profile)" if prescribed else " (time-optimal: +U, then −U)"
    title = ("The moves " if ex.cycle else "The move ") + names + how
    t = Table(title=title, title_justify="left", pad_edge=False)
    t.add_column("")
    for d in dirs:
        t.add_column(d, justify="right")
    rows: list[tuple[str, list[str]]] = []

    def row(label: str, fn: Any) -> None:
        rows.append((label, [fn(ex.phases[d]) for d in dirs]))

    if prescribed:  # the largest voltage the path needs; accelerate, cruise, decelerate
        row("supply voltage needed (peak)", lambda p: f"{_g(p['voltage'])} V (k = {p['voltage_scale']:.3g})")
        row("accelerate", lambda p: f"0 → {_g(p['accel_end'] * 1e3)} ms, {_q(p['accelerate']['distance'], pos)}")
        row("cruise", lambda p: f"→ {_g(p['switch_time'] * 1e3)} ms, {_q(p['cruise']['distance'], pos)}")
        row("decelerate", lambda p: f"→ {_g(p['stop_time'] * 1e3)} ms, {_q(p['brake']['distance'], pos)}")
    else:
        row("supply voltage ±U", lambda p: f"{_g(p['voltage'])} V (k = {p['voltage_scale']:.3g})")
        row("accelerate (+U)",
            lambda p: f"0 → {_g(p['switch_time'] * 1e3)} ms, {_q(p['accelerate']['distance'], pos)}")  # fmt: skip
        row("brake (−U)", lambda p: f"→ {_g(p['stop_time'] * 1e3)} ms, {_q(p['brake']['distance'], pos)}")
    row("peak speed at the load", lambda p: _q(p["peak_load_speed"], u["speed"]))
    row("peak motor speed", lambda p: f"{_g(p['peak_motor_speed'] * _RPM)} rpm")
    row("peak current", lambda p: f"{_g(p['peak_current'])} A")
    word = "force" if ex.axis["linear"] else "torque"
    row(f"constant {word} at the load", lambda p: _q(p["load_force"], u["force"]))
    row(f"peak {word} on the load", lambda p: _q(p["peak_force"], u["force"]))
    row("load torque at the motor, moving", lambda p: _mnm(p["running_torque_at_start"]))
    for name, ing in (("accelerate", "accelerating"), ("brake", "decelerating" if prescribed else "braking")):
        row(f"mean motor torque while {ing}", lambda p, n=name: _mnm(p[n]["torque"]))
        row(f"  of it to the load / to {name}",
            lambda p, n=name: f"{_g(p[n]['load_torque'] * 1e3)} / {_g(p[n]['inertia_torque'] * 1e3)} mN·m")  # fmt: skip
    row("energy from the supply (net)", lambda p: f"{_g(p['energy_in'])} J")
    row("energy returned to the supply", lambda p: f"{_g(p['energy_returned'])} J")
    row("copper loss", lambda p: f"{_g(p['copper_loss'])} J")
    row("holding at rest after the move", lambda p: f"{_mnm(p['holding_torque'])}, {_g(p['holding_current'])} A")
    for label, cells in rows:
        t.add_row(label, *cells)
    return t


def render_axis(ex: Explanation) -> None:
    """Print the report of a real axis (rich)."""
    from rich.markup import escape as e

    out = console()
    c, m, mo = ex.candidate, ex.move, ex.motor
    out.print(f"[bold]{e(mo['vendor'])} {e(mo['part_number'])}[/] {e(mo['name'])}", soft_wrap=True)
    out.print(axis_header(ex), soft_wrap=True)
    if mo["flagged"]:
        out.print("[yellow]This motor is flagged by a catalogue consistency check.[/]")
    out.print(datasheet_table(ex))
    out.print(_coupling_text(ex), soft_wrap=True)
    if ex.phases:
        out.print(_move_table(ex))
        out.print(
            "[dim]Forces and torques are signed along each move: + drives it (a negative force at the load helps the "
            "motion); the load torque at the motor includes the chain's losses and the motor's own friction.[/]",
            soft_wrap=True,
        )
    if ex.cycle:
        from motorsel.cli.explain_cycle import cycle_lines, cycle_table

        out.print(cycle_table(ex))
        out.print(cycle_lines(ex), soft_wrap=True)
    both = len(ex.phases) > 1
    worse = " (the worst move)" if ex.cycle else " (the worse direction)" if both else ""
    out.print(
        f"[bold]Drive[/]{worse}: supply {_g(c['voltage'])} V, peak current "
        f"{_g(c['peak_current'])} A, peak motor speed {_g(c['peak_speed'] * _RPM)} rpm, peak load speed "
        f"{_q(c['peak_linear_speed'], _units(ex.axis)['speed'])}; motor dissipation {_g(c['motor_dissipation_avg'])} W"
        + (" averaged over the cycle" if m.repeats else " over the move")
        + ("; shortest time in motion of the cycle within every limit (every move's time scaled alike) "
           if m.cycle else "; shortest move within every limit ")
        + f"{_g(c['min_move_time'] * 1e3)} ms.",
        soft_wrap=True,
    )
    out.print(ranking_text(ex), soft_wrap=True, markup=False)
    out.print(limits_table(ex))
    out.print(verdict_text(ex), soft_wrap=True)
    for pt in profiles_tables(ex):
        out.print(pt)
    out.print("\n[bold]Assumptions[/] (the loaded axis, docs/axes.md):")
    for a in ex.assumptions:
        out.print(f"  • {e(a)}", soft_wrap=True)
    for n in ex.notes:
        out.print(f"[yellow]{e(n)}[/]", soft_wrap=True)


__all__ = ["axis_header", "render_axis"]
