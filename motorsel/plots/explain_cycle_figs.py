"""Pictures 4 and 5 of ``motorsel explain`` for a duty cycle: the cycle against time, and its energy flow.

Drawn from :class:`motorsel.explain.Explanation` data only (``curves["cycle"]`` and ``cycle``: the engine's
moves end to end, the winding's periodic steady state and the energy per move, :mod:`motorsel.explain.cycle`);
no physics here.  Every data line carries a ``gid`` (``"cycle:torque"``, ``"energy:copper:1"``) so tests can
read the drawn data back.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from motorsel.plots import _limits as lim
from motorsel.plots.explain_axis_figs import MQ, _title, _units, colours
from motorsel.plots.explain_figs import RPM, _line
from motorsel.plots.paper_figs import _new_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from motorsel.explain import Explanation

KELVIN = 273.15
SECONDS_ABOVE = 10.0
"""[s] Time drawn in s (not ms) when the periods shown last longer."""

#: Where a move's energy goes (the "out" bar, bottom to top), with its colour and legend text.
SINKS: tuple[tuple[str, str, str], ...] = (
    ("energy_copper", "tab:red", "copper loss in the winding"),
    ("energy_series", "tab:pink", "heat in the series resistor"),
    ("energy_losses", "tab:gray", "friction, gearhead and mechanism losses"),
    ("energy_load", "tab:purple", "work on the load (lifting, process force)"),
    ("energy_returned", "tab:green", "returned to the supply (braking, lowering)"),
)
DRAWN = ("energy_in", "tab:blue", "drawn from the supply")
GIVEN_BACK = {"energy_load": ("#c5b0d5", "given back by the load (lowering)"),
              "energy_losses": ("#c7c7c7", "losses below zero (rounding)")}  # fmt: skip
"""A sink below zero is a source: shown on the "in" bar (a weight being lowered gives its work back)."""


def _time_unit(period: float, periods: int) -> tuple[str, float]:
    return ("s", 1.0) if period * periods > SECONDS_ABOVE else ("ms", 1e3)


def _shade(axes: list[Any], cv: dict[str, Any], tf: float) -> None:
    """Each move's span in its colour (lighter), the binding move's hatched; rests left white."""
    for sp in cv["spans"]:
        name = str(sp["move"] + 1)
        light = colours(name)[1]
        binding = sp["move"] == cv["binding"]
        for a in axes:
            a.axvspan(sp["start"] * tf, sp["end"] * tf, color=light, alpha=0.45, lw=0, zorder=0)
            if binding:
                a.axvspan(sp["start"] * tf, sp["end"] * tf, facecolor="none", edgecolor="0.55", hatch="//",
                          lw=0, zorder=0)  # fmt: skip


def _move_labels(ax: Any, cv: dict[str, Any], tf: float) -> None:
    """The move numbers above the top panel (``rest`` over a long enough rest)."""
    import matplotlib.transforms as mtransforms

    tr = mtransforms.blended_transform_factory(ax.transData, ax.transAxes)
    total = cv["spans"][-1]["rest_end"]
    for sp in cv["spans"]:
        ax.text(0.5 * (sp["start"] + sp["end"]) * tf, 1.02, f"{sp['move'] + 1}", transform=tr, ha="center",
                va="bottom", fontsize=8, fontweight="bold" if sp["move"] == cv["binding"] else "normal")  # fmt: skip
        if sp["rest_end"] - sp["end"] > 0.06 * total:
            ax.text(0.5 * (sp["end"] + sp["rest_end"]) * tf, 1.02, "rest", transform=tr, ha="center", va="bottom",
                    fontsize=7, color="0.4")  # fmt: skip


def figure_cycle(ex: Explanation) -> Figure:
    """Picture 4: motor speed, motor torque (and current), the load's travel and the winding temperature over two
    periods of the cycle, each move shaded in its colour, the binding move hatched.

    Parameters
    ----------
    ex : Explanation
        From :func:`motorsel.explain.explain`, for a move file with a ``[[cycle]]``.

    Returns
    -------
    matplotlib.figure.Figure
        On an Agg canvas, not registered with pyplot.
    """
    from matplotlib.patches import Patch

    cv, c = ex.curves["cycle"], ex.cycle
    u = _units(ex)
    kt = ex.derived["k_t"]
    per_load = ex.axis["motor_per_load"]
    periods = len(cv["spans"]) // len(c["moves"])
    t_unit, tf = _time_unit(cv["period"], periods)
    thermal = "winding_temperature" in cv
    fig = _new_figure(7.5, 10.0)
    axes = list(fig.subplots(4 if thermal else 3, 1, sharex=True))
    t = cv["time"] * tf
    _line(axes[0], t, cv["motor_speed"] * RPM, "cycle:motor_speed", color="k", lw=1.3)
    s_unit, s_f = u["speed"]
    sec = axes[0].secondary_yaxis("right", functions=(lambda n: n / RPM / per_load * s_f,
                                                      lambda v: v / s_f * per_load * RPM))  # fmt: skip
    sec.set_ylabel(f"load speed [{s_unit}]")
    axes[0].set_ylabel("motor speed [rpm]")
    _line(axes[1], t, cv["torque"] * MQ, "cycle:torque", color="k", lw=1.3)
    cur = axes[1].secondary_yaxis("right", functions=(lambda q: q / (kt * MQ), lambda i: i * kt * MQ))
    cur.set_ylabel("current [A]")
    axes[1].set_ylabel("motor torque k_t·i [mN·m]")
    handles: list[Any] = []
    if ex.move.current_max is not None:  # the drive's limit as torque k_t I_max, where it is near the torque drawn
        c_lim = ex.move.current_max * kt * MQ
        if lim.near(c_lim, float(np.max(np.abs(cv["torque"]))) * MQ):
            for s in (1, -1):
                (h,) = axes[1].plot([t[0], t[-1]], [s * c_lim] * 2, color="tab:red", lw=1.0, ls=lim.CURRENT_STYLE,
                                    gid="cycle:current_limit")  # fmt: skip
            h.set_label(f"drive current limit ±{ex.move.current_max:.3g} A")
            handles.append(h)
    p_unit, p_f = u["position"]
    _line(axes[2], t, cv["position"] * p_f, "cycle:position", color="k", lw=1.3)
    axes[2].set_ylabel(f"load travel [{p_unit}]" if ex.axis["linear"] else f"load angle [{p_unit}]")
    for a in axes[:3]:
        a.axhline(0.0, color="0.5", lw=0.7)
    if thermal:
        ta = axes[3]
        tt = cv["thermal_time"] * tf
        w_c = cv["winding_temperature"] - KELVIN
        h_c = cv["housing_temperature"] - KELVIN
        (hw,) = ta.plot(tt, w_c, color="tab:red", lw=1.6, gid="cycle:winding", label="winding (periodic steady state)")
        peak = c["peak_winding_temperature"] - KELVIN
        limit = c["winding_temperature_limit"] - KELVIN
        j = int(np.argmax(w_c))
        (hp,) = ta.plot([tt[j]], [peak], "o", color="tab:red", ms=5, zorder=5, gid="cycle:winding_peak",
                        label=f"peak {peak:.4g} °C (limit {limit:.4g} °C)")  # fmt: skip
        # the frame: the winding's own swing (at least 1 K), so its ripple shows; the housing and the limit
        # where they fall inside it, else named in the legend
        lo, hi = float(np.min(w_c)), peak
        pad = 0.5 * max(hi - lo, 1.0)
        y0, y1 = lo - pad, hi + pad
        one_node = c["thermal_model"] is not None and c["thermal_model"].startswith("one node")
        housing = "housing (held at its cycle mean)" if one_node else "housing"
        if float(np.min(h_c)) >= y0:
            (hh,) = ta.plot(tt, h_c, color="tab:brown", lw=1.1, ls="--", gid="cycle:housing", label=housing)
        else:
            which = " (its cycle mean)" if one_node else " at most"
            (hh,) = ta.plot([], [], color="tab:brown", lw=1.1, ls="--", gid="cycle:housing",
                            label=f"housing {float(np.max(h_c)):.4g} °C{which}, below")  # fmt: skip
        handles += [hw, hh, hp]
        if limit <= y1 + pad:  # the max winding temperature, where it is near the frame
            y1 = max(y1, limit + 0.2 * pad)
            ta.axhline(limit, color="tab:red", lw=1.0, ls=":", gid="cycle:winding_limit")
        ta.set_ylim(y0, y1)
        ta.ticklabel_format(axis="y", useOffset=False)
        ta.set_ylabel("temperature [°C]")
    else:  # said where the picture would show it
        (hn,) = axes[-1].plot([], [], ls="none", label="winding temperature: not checked (no thermal data)")
        handles.append(hn)
    _shade(axes, cv, tf)
    _move_labels(axes[0], cv, tf)
    axes[-1].set_xlim(0.0, cv["spans"][-1]["rest_end"] * tf)
    axes[-1].set_xlabel(f"time [{t_unit}] ({periods} periods of {cv['period'] * tf:.4g} {t_unit})")
    for a in axes:
        a.grid(True, alpha=0.35)
    b = c["moves"][c["binding_move"] - 1]
    why = (f"{c['binding_limit']}, {100 * c['binding_headroom']:.0f}% headroom" if c["binding_limit"]
           else "no limit of its own given")  # fmt: skip
    for k, m in enumerate(c["moves"]):
        name = str(k + 1)
        handles.append(Patch(facecolor=colours(name)[1], alpha=0.45, label=f"move {name}: {_move_text(ex, m)}"))
    handles.append(Patch(facecolor="none", edgecolor="0.55", hatch="//", label=f"binding move {b['name']}: {why}"))
    handles.append(Patch(facecolor="white", edgecolor="0.7", label="rest: at rest, holding the load"))
    fig.legend(handles=handles, loc="outside lower center", ncol=2, fontsize=7.5, framealpha=0.9)
    way = "; signed along the axis, positive the way move 1 goes" if any(m["way"] < 0 for m in c["moves"]) else ""
    fig.suptitle(f"4  The duty cycle against time{way}\n{_title(ex)}", fontsize=10)
    return fig


def _move_text(ex: Explanation, m: dict[str, Any]) -> str:
    unit, f = _units(ex)["position"]
    gap = "" if unit == "°" else " "
    rest = f", rest {m['dwell'] * 1e3:.4g} ms" if m["dwell"] > 0 else ""
    where = f"{m['way'] * m['distance'] * f:.4g}{gap}{unit} in {m['move_time'] * 1e3:.4g} ms"
    volts = f"±{m['voltage']:.3g} V" if ex.move.profile == "optimal" else f"up to {m['voltage']:.3g} V"
    return f"{where}{rest}, {volts}"


def energy_bars(ex: Explanation) -> list[dict[str, Any]]:
    """Per move and per cycle: ``label`` and the ``in`` and ``out`` bars, each a list of ``(key, value,
    colour, legend text)`` from the bottom up (values >= 0; the two bars of a move are equal in height)."""
    c = ex.cycle
    groups = [(f"move {m['name']}" + (f"\n+ rest {m['dwell'] * 1e3:.4g} ms" if m["dwell"] > 0 else ""), m)
              for m in c["moves"]]  # fmt: skip
    groups.append(("per cycle", c))
    out = []
    for label, src in groups:
        bar_in = [(DRAWN[0], float(src[DRAWN[0]]), DRAWN[1], DRAWN[2])]
        bar_out = []
        for key, colour, text in SINKS:
            v = float(src[key])
            if v >= 0.0:
                bar_out.append((key, v, colour, text))
            else:
                bar_in.append((key, -v, *GIVEN_BACK.get(key, (colour, text))))
        out.append({"label": label, "in": bar_in, "out": bar_out})
    return out


def figure_energy(ex: Explanation) -> Figure:
    """Picture 5: where the energy goes, per move (with the rest after it) and per cycle: beside each other the
    energy that comes in (drawn from the supply; what a weight being lowered gives back) and where it goes
    (copper, series resistor, friction and transmission losses, work on the load, returned to the supply).

    Parameters
    ----------
    ex : Explanation
        From :func:`motorsel.explain.explain`, for a move file with a ``[[cycle]]``.

    Returns
    -------
    matplotlib.figure.Figure
        On an Agg canvas, not registered with pyplot.
    """
    c = ex.cycle
    groups = energy_bars(ex)
    fig = _new_figure(7.5, 6.4)
    ax = fig.subplots(1, 1)
    width, seen = 0.36, set()
    top = max(sum(v for _, v, _, _ in g[side]) for g in groups for side in ("in", "out"))
    for gi, g in enumerate(groups):
        x0 = gi * 1.25
        for side, dx in (("in", -0.2), ("out", 0.2)):
            bottom = 0.0
            for key, v, colour, text in g[side]:
                if v <= 0.0:
                    continue
                label = text if text not in seen else None
                seen.add(text)
                rect = ax.bar(x0 + dx, v, width, bottom=bottom, color=colour, edgecolor="white", lw=0.6, label=label)
                rect[0].set_gid(f"energy:{key}:{side}:{gi + 1 if gi < len(c['moves']) else 'cycle'}")
                if v > 0.06 * top:  # the value inside its segment (dark on the light shades)
                    ax.text(x0 + dx, bottom + 0.5 * v, f"{v:.3g}", ha="center", va="center", fontsize=7,
                            color="k" if colour.startswith("#") else "white")  # fmt: skip
                bottom += v
        total = sum(v for _, v, _, _ in g["in"])  # = the out bar's (the balance closes)
        ax.text(x0, total + 0.01 * top, f"{total:.3g} J", ha="center", va="bottom", fontsize=7.5)
    ax.set_xticks([gi * 1.25 for gi in range(len(groups))], [g["label"] for g in groups], fontsize=8)
    if len(groups) > 1:
        ax.axvline((len(groups) - 1.5) * 1.25, color="0.5", lw=0.8, ls=":")
    ax.set_ylim(0.0, 1.18 * top if top > 0 else 1.0)
    ax.set_ylabel("energy [J] (per move with its rest; per cycle)")
    ax.grid(True, axis="y", alpha=0.35)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=7.5, framealpha=0.9)
    bus = f"shunt {c['shunt_energy']:.3g} J per cycle ({c['shunt_power']:.3g} W mean)"
    if c["bus_capacitance"] and math.isfinite(c["bus_voltage_peak"]):
        bus += f"; bus peak {c['bus_voltage_peak']:.3g} V"
    else:
        bus += ", no bus capacitance given"
    if c["bus_voltage_max"] is not None:
        bus += f"; over-voltage (above {c['bus_voltage_max']:.3g} V): {'yes' if c['bus_over_voltage'] else 'no'}"
    what = "5  Where the energy goes: in (the left bar of each pair) and out (the right bar)"
    fig.suptitle(f"{what}\n{_title(ex)}\n{bus}", fontsize=10)
    return fig


FIGURES = {"cycle": figure_cycle, "energy": figure_energy}
NAMES: tuple[str, ...] = tuple(FIGURES)


__all__ = ["FIGURES", "NAMES", "energy_bars", "figure_cycle", "figure_energy"]
