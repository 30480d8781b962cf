"""Limits on the speed-torque pictures: zoomed into view when near, an arrow at the edge when far.

The rule (both speed-torque pictures of ``motorsel explain``): a limit is brought into the window when it lies
within :data:`ZOOM` times the extent of what the picture is about (the operating path and the motor's lines at
the applied voltage), so the path still fills a third of the frame.  A limit farther out is not drawn as a
line; its legend entry says "(off scale)" and its handle is an arrow marker on the frame's edge pointing
where the limit lies (gid ``<name>_offscale``), so every legend entry belongs to something drawn in the frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

ZOOM = 3.0
"""A limit within this factor of the picture's own extent is shown in the window."""

OFF_SCALE = " (off scale)"

# greyscale: each limit has its own dash pattern, distinct from the solid path and the dashed motor lines
SPEED_STYLE = ":"
CURRENT_STYLE = (0, (6, 2, 1, 2, 1, 2))
VOLTAGE_STYLE = "-."


def near(limit: float, extent: float) -> bool:
    """True when ``limit`` (a positive distance from zero) is within :data:`ZOOM` times ``extent``."""
    return abs(limit) <= ZOOM * abs(extent)


def edge_arrow(ax: Any, x: float, y: float, marker: str, colour: str, gid: str, label: str | None) -> Any:
    """An arrow marker at ``(x, y)`` (data coordinates on the frame's edge, drawn unclipped) for a limit beyond
    the window; call it after the axis limits are set."""
    (ln,) = ax.plot([x], [y], marker=marker, ls="none", color=colour, ms=9, clip_on=False, zorder=6, label=label)
    ln.set_gid(gid)
    return ln


@dataclass(frozen=True)
class Window:
    """The speed-torque window after the limits that are near have widened it (display units: mN·m, rpm)."""

    left: float
    right: float
    top: float
    max_speed: float
    max_speed_near: bool
    current: float | None  # the drive current limit as a torque, None without a current_max
    current_near: bool
    limit_torque: np.ndarray  # the motor line at the voltage limit
    limit_speed: np.ndarray
    limit_near: bool


def window(st: dict, left: float, right: float, top0: float, mq: float, rpm: float) -> Window:
    """Widen ``[left, right] x [.., top0]`` (what the picture is about) to each limit of ``st`` (the explain
    ``speed_torque`` curves, SI) that is :func:`near`: max speed and the voltage-limit line against ``top0``,
    the current limit against the torque extent."""
    top, half = top0, max(abs(left), abs(right))
    ms = st["max_speed"] * rpm
    ms_near = math.isfinite(ms) and near(ms, top0)
    if ms_near:
        top = max(top, ms)
    c = st["current_limit_torque"] * mq if st["current_limit_torque"] is not None else None
    c_near = c is not None and near(c, half)
    if c_near:
        left, right = min(left, -c), max(right, c)
    lt, lw = st["limit_line_torque"] * mq, st["limit_line_speed"] * rpm
    u_near = near(float(np.max(lw)), top0)
    if u_near:
        top = max(top, float(np.max(lw)))
    return Window(left, right, top, ms, ms_near, c, c_near, lt, lw, u_near)


def supply_line_name(st: dict) -> str:
    """The legend text of the motor line at the supply voltage limit, with the resistance it is drawn at."""
    r = st["limit_line_resistance"]
    how = f"warm {r:.3g} Ω" if st["limit_line_hot"] else f"R_25 {r:.3g} Ω"  # R_25: the warm one is not known
    if st["series_resistance"] > 0:
        how += f" + {st['series_resistance']:.3g} Ω series"
    return f"supply limit {st['limit_voltage']:.3g} V line ({how})"


def draw(ax: Any, st: dict, w: Window, x0: float, x1: float, y0: float, y1: float, mirrored: bool) -> None:
    """The three limits on a speed-torque frame ``[x0, x1] x [y0, y1]`` (axis limits already set): each as a line
    where :func:`window` brought it in, else an :func:`edge_arrow` with "(off scale)"; ``mirrored``: a
    four-quadrant frame whose lower half is the move down drawn negated, so speed and voltage line twice."""
    halves = (1.0, -1.0) if mirrored else (1.0,)
    u_name = supply_line_name(st)
    if w.limit_near:
        for s in halves:
            (ln,) = ax.plot(w.limit_torque * s, w.limit_speed * s, color="0.55", lw=1.0, ls=VOLTAGE_STYLE,
                            label=u_name if s > 0 else None)  # fmt: skip
            ln.set_gid("limit_line")
    else:  # up and to the right of the window (its stall torque and no-load speed both beyond)
        edge_arrow(ax, x1, y1, r"$\nearrow$", "0.45", "limit_line_offscale", u_name + OFF_SCALE)
        if mirrored:
            edge_arrow(ax, x0, y0, r"$\swarrow$", "0.45", "limit_line_offscale", None)
    if math.isfinite(w.max_speed):
        ms_name = f"motor max speed {w.max_speed:.4g} rpm"
        for s in halves:
            if w.max_speed_near:
                ax.axhline(s * w.max_speed, color="tab:purple", ls=SPEED_STYLE, lw=1.2, gid="max_speed",
                           label=ms_name if s > 0 else None)  # fmt: skip
            else:
                edge_arrow(ax, 0.0, y1 if s > 0 else y0, "^" if s > 0 else "v", "tab:purple", "max_speed_offscale",
                           ms_name + OFF_SCALE if s > 0 else None)  # fmt: skip
    if w.current is not None:
        c_name = f"drive current limit ±{w.current:.4g} mN·m (k_t I_max)"
        for s, x, m in ((1, x1, ">"), (-1, x0, "<")):
            if w.current_near:
                ax.axvline(s * w.current, color="tab:red", ls=CURRENT_STYLE, lw=1.2, gid="current_limit",
                           label=c_name if s > 0 else None)  # fmt: skip
            else:
                edge_arrow(ax, x, 0.5 * y1, m, "tab:red", "current_limit_offscale",
                           c_name + OFF_SCALE if s > 0 else None)  # fmt: skip
