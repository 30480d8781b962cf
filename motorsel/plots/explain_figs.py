"""The six pictures of ``motorsel explain`` (matplotlib, Agg; imported only when pictures are drawn).

Each ``figure_*`` function draws from :class:`motorsel.explain.Explanation` curves only (no physics here)
and tags every data line with a ``gid`` naming the curve it shows, so tests can read the drawn arrays back.
:func:`explanation_figures` returns them as figures (a notebook's way in), :func:`plot_explanation` writes all
five as PNG and SVG.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from motorsel.errors import InputError
from motorsel.plots import _limits as lim
from motorsel.plots import _plane as plane
from motorsel.plots._text import plain
from motorsel.plots._ticks import plain_log_ticks
from motorsel.plots.explain_utilisation import figure_utilisation
from motorsel.plots.paper_figs import _new_figure, _save

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from motorsel.explain import Explanation

RPM = 60.0 / (2.0 * math.pi)
NAMES: tuple[str, ...] = ("move", "speed_torque", "ratio_sweep", "series_sweep", "fig3", "utilisation")
"""File stems of the pictures, in the issue's order (1..5)."""

_REJECT_STYLES = (("x", "tab:red"), ("D", "tab:purple"), ("+", "tab:brown"), ("v", "tab:pink"), ("^", "tab:olive"),
                  ("P", "tab:cyan"), ("<", "tab:gray"), (">", "k"))  # fmt: skip
"""Marker and colour of the rejected gearheads of picture 3, by their first reason (in the engine's order)."""
_OBJ_COLOURS = {"rated": "tab:blue", "peak": "tab:red", "average": "tab:green"}


def _title(ex: Explanation) -> str:
    c = ex.candidate
    who = f"{plain(c['vendor'])} {plain(c['part_number'])}"
    if c["coupling"] == "gearhead":
        how = f"+ {plain(c['gearhead_vendor'])} {plain(c['gearhead_part_number'])} ({c['gear_ratio']:.4g}:1)"
    elif c["coupling"] == "gear":
        how = f"ideal gear {c['gear_ratio']:.4g}:1"
    else:
        how = "direct"
    if c["rho"] > 0:
        how += f", series R {c['series_resistance']:.3g} Ω (ρ = {c['rho']:.3g})"
    m = ex.move
    return f"{who}, {how}; {math.degrees(m.distance):.4g}° in {m.move_time * 1e3:.4g} ms"


def _line(ax, x, y, gid: str, **kw):
    (ln,) = ax.plot(x, y, **kw)
    ln.set_gid(gid)
    return ln


def figure_move(ex: Explanation) -> Figure:
    """Picture 1: motor speed, load position, current and supply power against time, reversal marked.

    Parameters
    ----------
    ex : Explanation
        From :func:`motorsel.explain.explain`, for the paper's bare inertia (a real axis: :func:`explanation_figures`).

    Returns
    -------
    matplotlib.figure.Figure
        On an Agg canvas, not registered with pyplot: ``fig.savefig("x.png")`` writes it; in a notebook it
        shows as a cell's value once the inline backend is on (``%matplotlib inline``).
    """
    mv = ex.curves["move"]
    t = mv["time"] * 1e3
    fig = _new_figure(7.5, 8.0)
    axes = fig.subplots(4, 1, sharex=True)
    panels = (
        ("motor_speed", RPM, "motor speed [rpm]", "tab:blue"),
        ("position", 180.0 / math.pi, "load position [°]", "tab:purple"),
        ("current", 1.0, "current [A]", "tab:red"),
        ("supply_power", 1.0, "supply power [W]", "tab:orange"),
    )
    for ax, (key, scale, label, colour) in zip(axes, panels, strict=True):
        _line(ax, t, mv[key] * scale, key, color=colour, lw=1.6)
        ax.axvline(mv["reversal_time"] * 1e3, color="0.4", ls="--", lw=0.9)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.35)
    axes[0].annotate(
        f"reversal at {mv['reversal_time'] * 1e3:.3g} ms (α_r = {mv['reversal_alpha']:.3f})",
        (mv["reversal_time"] * 1e3, 0.0),
        xytext=(-6, 6),
        textcoords="offset points",
        ha="right",
        va="bottom",
        fontsize=8,
        color="0.25",
    )
    axes[1].axhline(math.degrees(ex.move.distance), color="0.5", lw=0.8, ls=":")
    axes[2].axhline(0.0, color="0.5", lw=0.8)
    if ex.move.current_max is not None:
        for s in (1, -1):
            axes[2].axhline(s * ex.move.current_max, color="tab:red", lw=0.8, ls=":")
        axes[2].annotate("drive current limit", (0, -ex.move.current_max), xytext=(4, 3), textcoords="offset points",
                         fontsize=8, color="tab:red")  # fmt: skip
    pav = ex.candidate["input_power_avg"]
    axes[3].axhline(pav, color="tab:orange", lw=0.8, ls=":")
    axes[3].annotate(f"average {pav:.3g} W", (0, pav), xytext=(4, 3), textcoords="offset points", fontsize=8)
    axes[-1].set_xlabel("time [ms]")
    axes[-1].set_xlim(0.0, ex.move.move_time * 1e3)
    fig.suptitle(f"1  The move against time\n{_title(ex)}", fontsize=10)
    return fig


def figure_speed_torque(ex: Explanation) -> Figure:
    """Picture 2: the operating path on the motor's speed-torque plane, with its lines and the limits.

    Parameters
    ----------
    ex : Explanation
        From :func:`motorsel.explain.explain`, for the paper's bare inertia (a real axis: :func:`explanation_figures`).

    Returns
    -------
    matplotlib.figure.Figure
        On an Agg canvas, not registered with pyplot: ``fig.savefig("x.png")`` writes it; in a notebook it
        shows as a cell's value once the inline backend is on (``%matplotlib inline``).
    """
    st = ex.curves["speed_torque"]
    mq = 1e3  # N m -> mN m
    fig = _new_figure(7.5, 9.6)
    ax, tab = fig.subplots(2, 1, height_ratios=[4.0, 1.0])
    _line(ax, st["line_torque_forward"] * mq, st["line_speed"] * RPM, "line_forward", color="0.35", lw=1.0, ls="--",
          label=f"motor line at +{st['applied_voltage']:.3g} V / −{st['applied_voltage']:.3g} V")  # fmt: skip
    _line(ax, st["line_torque_reverse"] * mq, st["line_speed"] * RPM, "line_reverse", color="0.35", lw=1.0, ls="--")
    _line(ax, st["path_torque"] * mq, st["path_speed"] * RPM, "path", color="tab:blue", lw=2.4,
          label="operating path (accelerate, reverse, brake)")  # fmt: skip
    tq, sp = st["path_torque"] * mq, st["path_speed"] * RPM
    ax.plot([tq[0]], [sp[0]], "o", color="tab:green", ms=6, label="start")
    ax.plot([tq[-1]], [sp[-1]], "s", color="tab:red", ms=6, label="end (at rest)")
    # the window: the operating path and the applied-voltage lines, widened to a limit within ZOOM times it
    # (motorsel.plots._limits); a limit farther out gets an arrow on the edge and "(off scale)"
    xs, ys = plane.extent(st, mq, RPM)
    left = min(float(np.min(tq)), float(np.min(st["line_torque_reverse"] * mq)), *xs)
    right = max(float(np.max(tq)), float(np.max(st["line_torque_forward"] * mq)), *xs)
    top0 = max(float(np.max(st["line_speed"])) * RPM, float(np.max(st["path_speed"])) * RPM, *ys)
    w = lim.window(st, left, right, top0, mq, RPM)
    left, right, top = w.left, w.right, w.top
    ax.axvline(0.0, color="0.5", lw=0.6)
    pad = 0.08 * (right - left)
    x0, x1, y1 = left - pad, right + pad, top * 1.12
    ax.set_xlim(x0, x1)
    ax.set_ylim(0.0, y1)
    lim.draw(ax, st, w, x0, x1, 0.0, y1, mirrored=False)
    plane.draw_ranges(ax, st, mq, RPM, mirrored=False)
    plane.draw_table(tab, ex.operating_points)
    ax.set_xlabel("motor torque k_t·i [mN·m]")
    ax.set_ylabel("motor speed [rpm]")
    ax.grid(True, alpha=0.35)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, fontsize=7.5, framealpha=0.9)
    fig.suptitle(f"2  Operating path on the speed-torque plane\n{_title(ex)}", fontsize=10)
    return fig


def figure_ratio_sweep(ex: Explanation) -> Figure:
    """Picture 3: the shortest move within every limit against gear ratio, with the catalogue gearheads.

    Parameters
    ----------
    ex : Explanation
        From :func:`motorsel.explain.explain`, for the paper's bare inertia (a real axis: :func:`explanation_figures`).

    Returns
    -------
    matplotlib.figure.Figure
        On an Agg canvas, not registered with pyplot: ``fig.savefig("x.png")`` writes it; in a notebook it
        shows as a cell's value once the inline backend is on (``%matplotlib inline``).
    """
    rs = ex.curves["ratio_sweep"]
    fig = _new_figure(7.5, 7.8)
    ax = fig.subplots()
    _line(ax, rs["ratio"], rs["min_move_time"] * 1e3, "ideal_gear", color="tab:blue", lw=1.8,
          label="ideal gear (rotor inertia only), within every limit")  # fmt: skip
    _line(ax, rs["ratio"], rs["voltage_only"] * 1e3, "voltage_only", color="tab:blue", lw=1.0, ls="--",
          label="ideal gear, supply voltage limit alone (Eq. 52)")  # fmt: skip
    y = rs["min_move_time"] * 1e3
    lo = min(float(np.min(y)), float(np.min(rs["voltage_only"])) * 1e3, rs["move_time"] * 1e3)  # both minima shown
    y0, y1 = lo * 0.8, max(lo * 20.0, rs["move_time"] * 1e3 * 3.0, rs["candidate_time"] * 1e3 * 1.3)
    gh = rs["gearheads"]
    if len(gh["ratio"]):
        ok = np.asarray(gh["feasible"], dtype=bool)
        r, tm = np.asarray(gh["ratio"]), np.asarray(gh["min_move_time"]) * 1e3
        if ok.any():
            p = ax.plot(r[ok], tm[ok], "o", color="tab:green", ms=5, ls="none", label="catalogue gearhead, feasible")[0]
            p.set_gid("gearheads_feasible")
        # the rejected ones grouped by their first reason (the engine's order), each its own marker and colour;
        # one far slower than the frame's top is drawn on the top edge, and its legend entry counts them
        from motorsel.core.engine import REASON_TEXT

        order = list(REASON_TEXT.values())
        why = np.asarray(gh["first_reason"], dtype=object)
        for n, reason in enumerate(sorted(set(why[~ok]), key=lambda t: order.index(t) if t in order else len(order))):
            sel = ~ok & (why == reason)
            above = int(np.count_nonzero(~(tm[sel] <= y1)))  # slower, or no move time at all (nan)
            count = f"{int(sel.sum())}" + (f", {above} beyond the top, drawn on its edge" if above else "")
            marker, colour = _REJECT_STYLES[n % len(_REJECT_STYLES)]
            mfc = "none" if marker in "Dv^<>" else colour
            p = ax.plot(r[sel], np.where(tm[sel] <= y1, tm[sel], y1), marker, color=colour, ms=6, ls="none",
                        clip_on=False, mfc=mfc, label=f"rejected: {reason} ({count})")[0]  # fmt: skip
            p.set_gid(f"gearheads_rejected:{reason}")
    t_s = rs["move_time"] * 1e3
    ax.axhline(t_s, color="0.3", ls=":", lw=1.0, label=f"required T_s = {t_s:.4g} ms")
    fastest = f"fastest ideal ratio {rs['optimum_ratio']:.3g}:1 ({rs['optimum_time'] * 1e3:.3g} ms)"
    ax.axvline(rs["optimum_ratio"], color="tab:blue", ls=(0, (1, 1)), lw=1.4, label=fastest)
    ax.axvline(rs["inertia_match_ratio"], color="tab:purple", ls="-.", lw=1.0,
               label=f"inertia match √(I_l/I_m) = {rs['inertia_match_ratio']:.3g}")  # fmt: skip
    ax.plot([rs["candidate_ratio"]], [rs["candidate_time"] * 1e3], "*", color="tab:orange", ms=14, mec="k",
            label=f"this candidate {rs['candidate_ratio']:.3g}:1 ({rs['candidate_time'] * 1e3:.3g} ms)")  # fmt: skip
    ax.axvspan(rs["ratio_min"], rs["ratio_max"], color="tab:blue", alpha=0.05, label="allowed free-gear range")
    ax.set_xscale("log")
    ax.set_yscale("log")
    g = np.asarray(gh["ratio"], dtype=float)  # the sweep's range, widened to every gearhead
    ax.set_xlim(float(np.min(np.append(g / 1.2, rs["ratio"][0]))), float(np.max(np.append(g * 1.2, rs["ratio"][-1]))))
    ax.set_ylim(y0, y1)
    plain_log_ticks(ax, "y")
    ax.set_xlabel("gear ratio G (motor turns per load turn)")
    ax.set_ylabel("shortest move within the limits [ms]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=1, fontsize=8, framealpha=0.9)
    fig.suptitle(f"3  Minimum move time against gear ratio\n{_title(ex)}", fontsize=10)
    return fig


def figure_series_sweep(ex: Explanation) -> Figure:
    """Picture 4: required rated power and motor dissipation against series resistance ratio ``rho``.

    Parameters
    ----------
    ex : Explanation
        From :func:`motorsel.explain.explain`, for the paper's bare inertia (a real axis: :func:`explanation_figures`).

    Returns
    -------
    matplotlib.figure.Figure
        On an Agg canvas, not registered with pyplot: ``fig.savefig("x.png")`` writes it; in a notebook it
        shows as a cell's value once the inline backend is on (``%matplotlib inline``).
    """
    ss = ex.curves["series_sweep"]
    fig = _new_figure(7.5, 6.5)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    rho = ss["rho"]
    _line(ax1, rho, ss["required_rated_power"], "required_rated_power", color="tab:blue", lw=1.8,
          label="rated power the motor needs, k² P_m")  # fmt: skip
    ax1.axhline(ss["rated_power"], color="0.35", ls="--", lw=1.0, label=f"this motor's P_m = {ss['rated_power']:.3g} W")
    ax1.set_ylabel("rated power [W]")
    _line(ax2, rho, ss["motor_dissipation_avg"], "motor_dissipation_avg", color="tab:red", lw=1.8,
          label="average motor dissipation" + (" over the cycle" if ss["duty_factor"] < 1 else ""))  # fmt: skip
    _line(ax2, rho, ss["resistor_dissipation_move"] * ss["duty_factor"], "resistor_dissipation", color="tab:orange",
          lw=1.2, ls="--", label="average dissipation in the series resistor")  # fmt: skip
    ax2.set_ylabel("power [W]")
    ax2.set_xlabel("series resistance ratio ρ = R_e / R_m")
    for ax in (ax1, ax2):
        here = f"this candidate ρ = {ss['candidate_rho']:.3g}"
        ax.axvline(ss["candidate_rho"], color="tab:green", ls=":", lw=1.2, label=here)
        ax.grid(True, alpha=0.35)
        ax.legend(fontsize=8, framealpha=0.9)
    ax1.set_yscale("log")  # the motor's P_m is often far above what the move needs
    plain_log_ticks(ax1, "y")
    ax2.set_ylim(bottom=0.0)
    ax2.set_xlim(0.0, float(rho[-1]))
    fig.suptitle(f"4  Series resistance: what the motor needs and dissipates\n{_title(ex)}", fontsize=10)
    return fig


def figure_fig3(ex: Explanation) -> Figure:
    """Picture 5: the candidate's ``(tau_s*, eta)`` on the paper's Fig. 3 optimum curves.

    Parameters
    ----------
    ex : Explanation
        From :func:`motorsel.explain.explain`, for the paper's bare inertia (a real axis: :func:`explanation_figures`).

    Returns
    -------
    matplotlib.figure.Figure
        On an Agg canvas, not registered with pyplot: ``fig.savefig("x.png")`` writes it; in a notebook it
        shows as a cell's value once the inline backend is on (``%matplotlib inline``).
    """
    f3 = ex.curves["fig3"]
    fig = _new_figure(7.5, 5.5)
    ax = fig.subplots()
    labels = {"rated": "1: optimum for rated power ψ_io", "peak": "2: optimum for peak input ψ_ir",
              "average": "3: optimum for average input ψ_iav"}  # fmt: skip
    for obj, eta in f3["eta_opt"].items():
        _line(ax, f3["tau_s"], eta, f"eta_opt_{obj}", color=_OBJ_COLOURS[obj], lw=1.6, label=labels[obj])
    ax.plot([f3["candidate_tau_s"]], [f3["candidate_eta"]], "*", color="tab:orange", ms=15, mec="k",
            label=f"this candidate: τ_s* = {f3['candidate_tau_s']:.3g}, η = {f3['candidate_eta']:.3g}")  # fmt: skip
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(float(f3["tau_s"][0]), float(f3["tau_s"][-1]))
    lo = min(min(float(np.min(e)) for e in f3["eta_opt"].values()), f3["candidate_eta"])
    ax.set_ylim(max(lo * 0.5, 1e-6), 1.05)
    ax.set_xlabel("normalised move time τ_s* = T_s / ((1 + ρ) T_m)")
    ax.set_ylabel("inertia ratio η = G² I_m / (I_l + G² I_m)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower right", fontsize=8, framealpha=0.9)
    fig.suptitle(f"5  The candidate on the paper's Fig. 3\n{_title(ex)}", fontsize=10)
    return fig


FIGURES = {
    "move": figure_move,
    "speed_torque": figure_speed_torque,
    "ratio_sweep": figure_ratio_sweep,
    "series_sweep": figure_series_sweep,
    "fig3": figure_fig3,
    "utilisation": figure_utilisation,
}


def check_out_dir(out: str | os.PathLike[str], *, create: bool = False) -> Path:
    """``out`` as a Path; InputError if it is a file, or it (or, while it does not exist yet, the directory it
    would be created in) cannot be written.  With ``create``, a missing directory is created.

    Called with ``create=False`` before the work, so that a bad ``--out`` is reported before anything is
    computed and no directory is left behind by a command that fails later.
    """
    from motorsel.paths import nearest_existing, unwritable_reason

    p = Path(out)
    if p.exists() and not p.is_dir():
        raise InputError(f"--out {str(p)!r}: is not a directory")
    base = nearest_existing(p)
    if not base.is_dir():
        raise InputError(f"--out {str(p)!r}: cannot create the directory ({str(base)!r} is not a directory)")
    reason = unwritable_reason(base)
    if reason:
        raise InputError(f"--out {str(p)!r}: cannot write into {str(base)!r} ({reason})")
    if create:
        try:
            p.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"--out {str(p)!r}: cannot create the directory ({exc.strerror or exc})") from None
    return p


def _figure_set(ex: Explanation) -> tuple[dict, tuple[str, ...]]:
    """The figure functions and picture names for ``ex``: the six pictures, or a real axis's three."""
    if ex.axis:  # a real axis: pictures 1 and 2 of its loaded move (none if its data have no move)
        from motorsel.plots import explain_axis_figs as axis_figs

        if ex.cycle and "cycle" in ex.curves:  # a duty cycle: pictures 4 and 5, the cycle and its energy
            from motorsel.plots import explain_cycle_figs as cycle_figs

            return {**axis_figs.FIGURES, **cycle_figs.FIGURES}, axis_figs.NAMES + cycle_figs.NAMES
        if ex.curves:
            return axis_figs.FIGURES, axis_figs.NAMES
        # a prescribed profile (its move is not drawn): the limits' utilisation alone; no move at all: nothing
        return axis_figs.FIGURES, ("utilisation",) if ex.move.profile != "optimal" and ex.limits else ()
    return FIGURES, NAMES


def explanation_figures(ex: Explanation) -> dict[str, Figure]:
    """The pictures of ``motorsel explain --out`` as matplotlib figures, for a notebook.

    Parameters
    ----------
    ex : Explanation
        From :func:`motorsel.explain.explain`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        By picture name, in order: ``move``, ``speed_torque``, ``ratio_sweep``, ``series_sweep``, ``fig3``
        (:data:`NAMES`); for a real axis ``move`` and ``speed_torque`` of its loaded move
        (:mod:`motorsel.plots.explain_axis_figs`).  Each on an Agg canvas, not registered with pyplot:
        ``fig.savefig("x.png")`` writes it; in a notebook it shows as a cell's value once the inline backend is
        on (``%matplotlib inline``).
    """
    figures, names = _figure_set(ex)
    return {name: figures[name](ex) for name in names}


def plot_explanation(
    ex: Explanation, out: str | os.PathLike[str], formats: tuple[str, ...] = ("png", "svg")
) -> list[Path]:
    """Write the six pictures (a real axis: three) to directory ``out`` as ``explain_<n>_<name>.<fmt>``.

    Parameters
    ----------
    ex : Explanation
        From :func:`motorsel.explain.explain`.
    out : str or path-like
        The directory (created if missing).
    formats : tuple of str
        ``"png"`` and / or ``"svg"``.

    Returns
    -------
    list of Path
        The files written, in picture order.

    Raises
    ------
    InputError
        ``out`` is a file, or cannot be created or written.
    """
    d = check_out_dir(out, create=True)
    figures, names = _figure_set(ex)
    written = []
    order = list(figures)  # each picture keeps its number in the full set (explain_3_utilisation of an axis)
    for name in names:
        n = order.index(name) + 1
        fig = figures[name](ex)
        for fmt in formats:
            written.append(_save(fig, d / f"explain_{n}_{name}.{fmt}"))
            # the constrained layout is solved at the first save; the other formats keep it (solving it again
            # is a quarter of the time the pictures take)
            fig.set_layout_engine("none")
    return written


__all__ = ["FIGURES", "NAMES", "check_out_dir", "explanation_figures", "figure_fig3", "figure_move",
           "figure_ratio_sweep", "figure_series_sweep", "figure_speed_torque", "plot_explanation"]  # fmt: skip
