"""The motor's operating ranges, the RMS point and the operating-point table on both speed-torque pictures.

Drawn from the explanation's numbers only (:mod:`motorsel.explain.plane` computes them): the continuous range
(gid ``continuous_range``) and the intermittent range (``intermittent_range``) as filled outlines, the RMS
point (``rms_point``), and the table of :attr:`motorsel.explain.Explanation.operating_points` under the plot
(gid ``operating_points``).  Display units: mN·m, rpm.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

CONTINUOUS = {"color": "tab:green", "alpha": 0.22, "lw": 0.0}
INTERMITTENT = {"color": "gold", "alpha": 0.22, "lw": 0.0, "hatch": "..."}
_UNITS = {"N*m": ("mN·m", 1e3), "rad/s": ("rpm", 60.0 / (2.0 * math.pi))}


def extent(st: dict[str, Any], mq: float, rpm: float) -> tuple[list[float], list[float]]:
    """Torques and speeds the window has to hold besides the path: the continuous torque (both signs) and the
    RMS point."""
    xs = [st["rms_torque"] * mq]
    if math.isfinite(st["continuous_torque"]):
        xs += [st["continuous_torque"] * mq, -st["continuous_torque"] * mq]
    return xs, [st["mean_speed"] * rpm]


def draw_ranges(ax: Any, st: dict[str, Any], mq: float, rpm: float, mirrored: bool) -> None:
    """The intermittent range, the continuous range on it, and the RMS point; ``mirrored``: a four-quadrant
    frame (each range drawn again point-reflected, the motor running the other way)."""
    halves = (1.0, -1.0) if mirrored else (1.0,)
    u = st["limit_voltage"]
    c_lim = st["current_limit_torque"]
    bound = "±k_t I_max" if c_lim is not None else "no current limit"
    amb = st["ambient"] - 273.15
    ms = st["max_speed"]
    speed = "max speed" if ms is not None and math.isfinite(ms) else "no max speed given"
    names = {
        "intermittent_range": f"intermittent range: {bound}, {u:.3g} V line, {speed}",
        "continuous_range": f"continuous range at {amb:.3g} °C: ±k_t I_cont = {st['continuous_torque'] * mq:.3g} mN·m",
    }
    rms = f"RMS torque {st['rms_torque'] * mq:.3g} mN·m at the cycle's mean speed"
    (ln,) = ax.plot([st["rms_torque"] * mq], [st["mean_speed"] * rpm], "P", color="tab:green", mec="k", ms=9,
                    zorder=7, label=rms)  # fmt: skip
    ln.set_gid("rms_point")
    # the fills last: the legend lists the lines (drawn before) first, then the ranges
    for key, style, z in (("intermittent_range", INTERMITTENT, 0.2), ("continuous_range", CONTINUOUS, 0.3)):
        t, w = np.asarray(st[f"{key}_torque"]), np.asarray(st[f"{key}_speed"])
        if t.size == 0:
            continue
        for s in halves:
            (p,) = ax.fill(t * mq * s, w * rpm * s, zorder=z, label=names[key] if s > 0 else None, **style)
            p.set_gid(key)


def _cell(value: float | None, unit: str) -> str:
    if value is None or not math.isfinite(value):
        return "–"
    name, f = _UNITS[unit]
    v = value * f
    return f"{v:.4g} {name}" if abs(v) < 1e4 else f"{v:.0f} {name}"  # 35000 rpm, not 3.5e+04


def table_rows(points: list[dict[str, Any]]) -> list[list[str]]:
    """The text of the table: point, value, limit (with its name), value / limit, checked by the engine."""
    out = []
    for p in points:
        lim = f"{_cell(p['limit'], p['unit'])}: {p['limit_name']}" if p["limit"] is not None else {
            "none": "no limit given", "unchecked": "not known (catalogue)"}.get(p["status"], "–")  # fmt: skip
        share = f"{100.0 * p['utilisation']:.0f} %" if p["utilisation"] is not None else "–"
        out.append([p["point"], _cell(p["value"], p["unit"]), lim, share, "yes" if p["checked"] else "no"])
    return out


def draw_table(ax: Any, points: list[dict[str, Any]]) -> None:
    """The operating-point table in ``ax`` (its frame hidden); a checked share above 100 % in red."""
    ax.axis("off")
    rows = table_rows(points)
    # a little wider than the plot (its y label's room): the limits' names fit
    tab = ax.table(cellText=rows, colLabels=["operating point", "value", "limit", "of limit", "checked"],
                   loc="upper center", cellLoc="left", colLoc="left",
                   colWidths=[0.28, 0.14, 0.5, 0.1, 0.1])  # fmt: skip
    tab.auto_set_font_size(False)
    tab.set_fontsize(7)
    tab.scale(1.0, 1.25)
    tab.set_gid("operating_points")
    for (r, _c), cell in tab.get_celld().items():
        cell.set_edgecolor("0.75")
        if r == 0:
            cell.set_text_props(weight="bold")
    for r, p in enumerate(points, start=1):
        if p["status"] == "exceeded" and p["checked"]:  # beyond a limit the engine checks
            tab[r, 3].get_text().set_color("tab:red")


__all__ = ["draw_ranges", "draw_table", "extent", "table_rows"]
