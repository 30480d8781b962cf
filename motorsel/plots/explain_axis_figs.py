"""Pictures 1 and 2 of ``motorsel explain`` for a real axis: the loaded move (matplotlib, Agg, imported lazily).

Drawn from :class:`motorsel.explain.Explanation` curves only (no physics here: the curves are the engine's
solved move, :mod:`motorsel.explain.axis`); every data line carries a ``gid`` naming the curve and the
direction it shows (``"motor_speed:up"``), so tests can read the drawn arrays back.  With ``direction =
"both"`` the move up and the move down share each picture: over time side by side in colour, and on the
speed-torque plane in one four-quadrant frame where up is positive (the move down is drawn with speed and
torque negated).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from motorsel.plots import _limits as lim
from motorsel.plots import _plane as plane
from motorsel.plots.explain_figs import RPM, _line, plain
from motorsel.plots.explain_utilisation import figure_utilisation
from motorsel.plots.paper_figs import _new_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from motorsel.explain import Explanation

COLOURS = {"up": ("tab:blue", "#9ecae1"), "down": ("tab:orange", "#fdd0a2")}
"""Direction -> (its curves' colour, its motor lines' lighter shade)."""
CYCLE_COLOURS = (("tab:blue", "#9ecae1"), ("tab:orange", "#fdd0a2"), ("tab:green", "#a1d99b"),
                 ("tab:purple", "#bcbddc"), ("tab:brown", "#d9b38c"), ("tab:pink", "#f4b6d6"),
                 ("tab:olive", "#dbdb8d"), ("tab:cyan", "#9edae5"))  # fmt: skip
"""A duty cycle's moves "1", "2", ... in turn (then again from the first)."""
MQ = 1e3  # N m -> mN m

# greyscale: each legend series has its own (marker, dash pattern); the limits' patterns are _limits'
DIRECTION_MARKERS = {"up": "^", "down": "v"}
"""Both directions in one picture: the move up's curves marked ▲, the move down's ▼."""
CYCLE_MARKERS = ("o", "s", "^", "v", "D", "P", "X", "h")
"""A duty cycle's moves in turn, as :data:`CYCLE_COLOURS`."""
LOAD_STYLE = (0, (9, 3))
"""The load's running torque: a long dash, apart from the motor lines' "--" and the path's solid line."""
HOLD_MARKERS = {"": "D", "up": "D", "down": "h"}


def colours(d: str) -> tuple[str, str]:
    """The (curve, lighter line) colours of direction ``d`` or of a cycle's move ``"1"``, ``"2"``, ..."""
    if d in COLOURS:
        return COLOURS[d]
    return CYCLE_COLOURS[(int(d) - 1) % len(CYCLE_COLOURS)]


def marker(d: str) -> str:
    """The marker of direction ``d`` or of a cycle's move (:data:`CYCLE_MARKERS`)."""
    if d in DIRECTION_MARKERS:
        return DIRECTION_MARKERS[d]
    return CYCLE_MARKERS[(int(d) - 1) % len(CYCLE_MARKERS)]


def _hold_marker(d: str) -> str:
    return HOLD_MARKERS[d] if d in HOLD_MARKERS else marker(d)


def _units(ex: Explanation) -> dict[str, tuple[str, float]]:
    """Display unit and SI factor of the load's position, speed and force."""
    if ex.axis["linear"]:
        return {"position": ("mm", 1e3), "speed": ("m/s", 1.0), "force": ("N", 1.0)}
    return {"position": ("°", 180.0 / math.pi), "speed": ("rpm", RPM), "force": ("N·m", 1.0)}


def _title(ex: Explanation) -> str:
    c, m, ax = ex.candidate, ex.move, ex.axis
    who = f"{plain(c['vendor'])} {plain(c['part_number'])}"
    if c["coupling"] == "gearhead":
        how = f"+ {plain(c['gearhead_vendor'])} {plain(c['gearhead_part_number'])} ({c['gear_ratio']:.4g}:1)"
    elif c["coupling"] == "gear":
        how = f"ideal gear {c['gear_ratio']:.4g}:1"
    else:
        how = "direct"
    if c["rho"] > 0:
        how += f", series R {c['series_resistance']:.3g} Ω (ρ = {c['rho']:.3g})"
    unit, f = _units(ex)["position"]
    where = ax["mechanism"].replace("_", " ")
    both = " and back" if ax["direction"] == "both" else ""
    gap = "" if unit == "°" else " "
    if m.cycle:
        period = sum(c.move_time + c.dwell for c in m.cycle)
        return f"{who}, {how}, {where};\na cycle of {len(m.cycle)} moves in {period * 1e3:.4g} ms"
    return f"{who}, {how}, {where}; {m.distance * f:.4g}{gap}{unit}{both} in {m.move_time * 1e3:.4g} ms"


def _label(ex: Explanation, d: str) -> str:
    ph = ex.phases[d]
    who = (f"move {d}: " if ex.move.cycle else f"{d}: ") if len(ex.phases) > 1 else ""
    if "profile" in ph:  # a prescribed profile: the largest voltage its path needs, where it decelerates
        return f"{who}{ph['profile']}, up to {ph['voltage']:.3g} V, decelerating from {ph['switch_time'] * 1e3:.3g} ms"
    return f"{who}±{ph['voltage']:.3g} V, reversal at {ph['switch_time'] * 1e3:.3g} ms"


def _tag(ex: Explanation, d: str) -> str:
    """`` (up)`` where the picture shows both directions, else nothing."""
    if len(ex.phases) < 2:
        return ""
    return f" (move {d})" if ex.move.cycle else f" ({d})"


def _marks(ex: Explanation, d: str) -> dict:
    """Greyscale: where the picture shows both directions, the move up's curves carry ▲ and the move down's ▼
    (spaced along the line), so the directions are told apart without their colours."""
    if len(ex.phases) < 2:
        return {}
    return {"marker": marker(d), "markevery": 0.1, "ms": 4.5}


def figure_axis_move(ex: Explanation) -> Figure:
    """Picture 1: load speed, load position, motor torque (with its part that goes to the load) and supply
    power against time, each direction in its own colour with its reversal marked.

    Parameters
    ----------
    ex : Explanation
        From :func:`motorsel.explain.explain`, for a real axis (``MoveSpec.axis``).

    Returns
    -------
    matplotlib.figure.Figure
        On an Agg canvas, not registered with pyplot: ``fig.savefig("x.png")`` writes it; in a notebook it
        shows as a cell's value once the inline backend is on (``%matplotlib inline``).
    """
    mv = ex.curves["move"]["directions"]
    u = _units(ex)
    kt = ex.derived["k_t"]
    per_load = ex.axis["motor_per_load"]
    fig = _new_figure(7.5, 9.0)
    axes = fig.subplots(4, 1, sharex=True)
    s_unit, s_f = u["speed"]
    p_unit, p_f = u["position"]
    for d, c in mv.items():
        colour, mk = colours(d)[0], _marks(ex, d)
        t = c["time"] * 1e3
        _line(axes[0], t, c["load_speed"] * s_f, f"load_speed:{d}", color=colour, lw=1.6, label=_label(ex, d), **mk)
        _line(axes[1], t, c["position"] * p_f, f"position:{d}", color=colour, lw=1.6, **mk)
        _line(axes[2], t, c["torque"] * MQ, f"torque:{d}", color=colour, lw=1.6, **mk)
        if ex.move.cycle and len(mv) > 1:  # one entry for every move's (in its own colour)
            text = "torque to the load (dashed, each move's colour): forces, friction, losses" if d == "1" else None
        else:
            text = f"torque to the load{_tag(ex, d)}: forces, friction, losses"
        _line(axes[2], t, c["load_torque"] * MQ, f"load_torque:{d}", color=colour, lw=1.1, ls="--", label=text,
              **mk)  # fmt: skip
        _line(axes[3], t, c["supply_power"], f"supply_power:{d}", color=colour, lw=1.6, **mk)
        for a in axes:
            a.axvline(c["switch_time"] * 1e3, color=colour, ls=":", lw=0.9)
    axes[0].set_ylabel(f"load speed [{s_unit}]")
    axes[0].set_ylim(bottom=0.0)
    # the motor's own speed on the right: a fixed scale of the load's
    sec = axes[0].secondary_yaxis("right", functions=(lambda v: v / s_f * per_load * RPM,
                                                      lambda n: n / RPM / per_load * s_f))  # fmt: skip
    sec.set_ylabel("motor speed [rpm]")
    for dist in sorted({m.distance for m in ex.move.cycle} or {ex.move.distance}):  # each move's own distance
        axes[1].axhline(dist * p_f, color="0.5", lw=0.8, ls=":")
    axes[1].set_ylabel(f"load travel [{p_unit}]" if ex.axis["linear"] else f"load angle [{p_unit}]")
    axes[2].axhline(0.0, color="0.5", lw=0.8)
    axes[2].set_ylabel("motor torque k_t·i [mN·m]")
    cur = axes[2].secondary_yaxis("right", functions=(lambda q: q / (kt * MQ), lambda i: i * kt * MQ))
    cur.set_ylabel("current [A]")
    axes[-1].set_xlim(0.0, max(c["stop_time"] for c in mv.values()) * 1e3)  # (a cycle's moves: each from 0)
    if ex.move.current_max is not None:
        # the drive's limit as torque k_t I_max: drawn when within ZOOM times the torque's range, else an arrow
        # on the panel's top and bottom edges (motorsel.plots._limits)
        c_lim = ex.move.current_max * kt * MQ
        peak = max(float(np.max(np.abs(c["torque"]))) for c in mv.values()) * MQ
        name = f"drive current limit ±{ex.move.current_max:.3g} A"
        if lim.near(c_lim, peak):
            for s in (1, -1):
                axes[2].axhline(s * c_lim, color="tab:red", lw=1.0, ls=lim.CURRENT_STYLE, gid="current_limit",
                                label=name if s > 0 else None)  # fmt: skip
        else:
            y0, y1 = axes[2].get_ylim()
            axes[2].set_ylim(y0, y1)
            xm = 0.5 * max(c["stop_time"] for c in mv.values()) * 1e3
            lim.edge_arrow(axes[2], xm, y1, "^", "tab:red", "current_limit_offscale", name + lim.OFF_SCALE)
            lim.edge_arrow(axes[2], xm, y0, "v", "tab:red", "current_limit_offscale", None)
    axes[3].axhline(0.0, color="0.5", lw=0.8)
    axes[3].set_ylabel("supply power U·i [W]")
    for a in axes:
        a.grid(True, alpha=0.35)
    axes[-1].set_xlabel("time [ms]")
    # one legend below the panels, of the lines drawn (the directions, the torque panel's), clear of the data
    handles, labels = [], []
    for a in axes:
        h, lab = a.get_legend_handles_labels()
        handles += h
        labels += lab
    fig.legend(handles, labels, loc="outside lower center", ncol=2, fontsize=8, framealpha=0.9)
    fig.suptitle(f"1  The loaded move against time\n{_title(ex)}", fontsize=10)
    return fig


def figure_axis_speed_torque(ex: Explanation) -> Figure:
    """Picture 2: the operating path on the motor's speed-torque plane, the motor's lines at the operating
    voltage, the load's running torque at the motor shaft, the holding point and the limits.

    Parameters
    ----------
    ex : Explanation
        From :func:`motorsel.explain.explain`, for a real axis (``MoveSpec.axis``).

    Returns
    -------
    matplotlib.figure.Figure
        On an Agg canvas, not registered with pyplot: ``fig.savefig("x.png")`` writes it; in a notebook it
        shows as a cell's value once the inline backend is on (``%matplotlib inline``).
    """
    st = ex.curves["speed_torque"]
    sign = st["frame_sign"]
    both = len(st["directions"]) > 1 and (not ex.move.cycle or any(v < 0 for v in sign.values()))  # mirrored
    fig = _new_figure(7.5, 10.4)
    ax, tab = fig.subplots(2, 1, height_ratios=[4.0, 1.0])
    xs: list[float] = []
    ys: list[float] = []
    holds: list[tuple[float, str]] = []
    for k, (d, c) in enumerate(st["directions"].items()):
        s, mk = sign[d], _marks(ex, d)
        dark, light = colours(d)
        w = c["line_speed"] * RPM * s
        u = c["applied_voltage"]
        # a prescribed profile applies no fixed voltage: its envelope is the supply limit's line, drawn below
        prescribed = ex.move.profile != "optimal"
        if not prescribed:
            _line(ax, c["line_torque_forward"] * MQ * s, w, f"line_forward:{d}", color=light, lw=1.2, ls="--",
                  label=f"motor line at +{u:.3g} V / −{u:.3g} V{_tag(ex, d)}", **mk)  # fmt: skip
            _line(ax, c["line_torque_reverse"] * MQ * s, w, f"line_reverse:{d}", color=light, lw=1.2, ls="--", **mk)
        _line(ax, c["load_line_torque"] * MQ * s, w, f"load_line:{d}", color=dark, lw=1.1, ls=LOAD_STYLE,
              label=f"load torque at the motor shaft at steady speed{_tag(ex, d)}", **mk)  # fmt: skip
        tq, sp = c["path_torque"] * MQ * s, c["path_speed"] * RPM * s
        _line(ax, tq, sp, f"path:{d}", color=dark, lw=2.4,
              label=f"operating path{_tag(ex, d)}: " + (f"the {ex.move.profile} profile" if prescribed
                                                            else "accelerate, reverse, brake"), **mk)  # fmt: skip
        ax.plot([tq[0]], [sp[0]], "o", color="tab:green", ms=6, zorder=5, label="start" if k == 0 else None)
        ax.plot([tq[-1]], [sp[-1]], "s", color="tab:red", ms=5, zorder=5, label="end (at rest)" if k == 0 else None)
        h = c["holding_torque"] * MQ * s
        holds.append((h, d))
        xs += [float(np.min(tq)), float(np.max(tq)), h, float(np.min(c["load_line_torque"] * MQ * s)),
               float(np.max(c["load_line_torque"] * MQ * s))]  # fmt: skip
        ys += [float(np.max(np.abs(sp)))]
    if len(holds) > 1 and all(math.isclose(holds[0][0], h, rel_tol=1e-9, abs_tol=1e-12) for h, _ in holds):
        holds = [(holds[0][0], "")]  # the same torque holds the load after every move (up and down)
    many = len(st["directions"]) > 1
    for h, d in holds:
        after = ("every move" if ex.move.cycle else "either move") if not d and many else (
            f"the move {d}" if many else "the move")  # fmt: skip
        ax.plot([h], [0.0], _hold_marker(d), color=colours(d)[0] if d else "0.3", mec="k", ms=7, zorder=6,
                label=f"holding at rest after {after}: {h:.3g} mN·m")  # fmt: skip
    # the window: what the load asks (path, load line, holding), widened to a limit within ZOOM times it
    # (motorsel.plots._limits); a limit farther out gets an arrow on the edge and "(off scale)"
    more_x, more_y = plane.extent(st, MQ, RPM)
    left, right = min(xs + more_x), max(xs + more_x)
    top0 = max(ys + more_y)
    w = lim.window(st, left, right, top0, MQ, RPM)
    left, right, top = w.left, w.right, w.top
    ax.axvline(0.0, color="0.5", lw=0.6)
    ax.axhline(0.0, color="0.5", lw=0.6)
    pad = 0.08 * (right - left)
    x0, x1, y1 = left - pad, right + pad, top * 1.12
    y0 = -y1 if both else -0.04 * top
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    lim.draw(ax, st, w, x0, x1, y0, y1, mirrored=both)
    plane.draw_ranges(ax, st, MQ, RPM, mirrored=both)
    plane.draw_table(tab, ex.operating_points)
    if both and ex.move.cycle:
        ax.set_xlabel("motor torque k_t·i [mN·m] (positive drives the axis the way move 1 goes)")
        ax.set_ylabel("motor speed [rpm] (the way of move 1 positive)")
    elif both:
        ax.set_xlabel("motor torque k_t·i [mN·m] (positive drives the axis up)")
        ax.set_ylabel("motor speed [rpm] (up positive, down negative)")
    else:
        ax.set_xlabel("motor torque k_t·i [mN·m] (positive drives the move)")
        ax.set_ylabel("motor speed [rpm]")
    ax.grid(True, alpha=0.35)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=7.5, framealpha=0.9)
    fig.suptitle(f"2  Operating path on the speed-torque plane, with the load\n{_title(ex)}", fontsize=10)
    return fig


FIGURES = {"move": figure_axis_move, "speed_torque": figure_axis_speed_torque, "utilisation": figure_utilisation}
NAMES: tuple[str, ...] = tuple(FIGURES)


__all__ = ["FIGURES", "NAMES", "figure_axis_move", "figure_axis_speed_torque"]
