"""explain's utilisation picture: every limit of the candidate in per cent of what it allows.

One horizontal bar per limit (supply voltage, peak current, speed, gearhead peak torque, RMS current against
the continuous rating at the ambient, winding temperature rise in a move): solid where the limit was checked
(red beyond 100 %), hatched and labelled "not checked" where the catalogue lacks the value, "no limit" where
the move file or the coupling sets none.  The numbers are the explanation's (``limits`` and the candidate's
ratings), nothing is computed here.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from matplotlib.figure import Figure

from motorsel.plots._text import plain

if TYPE_CHECKING:
    from motorsel.explain import Explanation

_LABELS = {
    "supply voltage": "supply voltage",
    "peak current": "peak current",
    "peak motor speed": "speed (motor, gearhead input)",
    "gearhead peak torque": "gearhead peak torque",
    "gearhead RMS torque over the cycle": "gearhead continuous torque",
    "winding temperature rise in a move": "winding rise in a move",
}


def bars(ex: Explanation) -> list[dict[str, Any]]:
    """``[{"label", "share", "status"}]``: ``share`` = value / limit (None where there is none), ``status`` ok,
    exceeded, unchecked, none or no move (a servo drive that cannot make the move in the time)."""
    out = []
    c = ex.candidate
    for row in ex.limits:
        if row["check"] == "average motor dissipation":  # shown as the RMS current against the rating below
            continue
        lim, val = row["limit"], row["value"]
        share = val / lim if row["status"] in ("ok", "exceeded") and math.isfinite(lim) and lim > 0 else None
        text = _LABELS.get(row["check"], row["check"])
        if ex.move.cycle and row["check"] == "winding temperature rise in a move":  # the periodic peak of the cycle
            text = "winding rise, peak in the cycle"
        out.append({"label": text, "share": share, "status": row["status"]})
    i_cont = c.get("continuous_current", 0.0) or 0.0
    heat = next((r for r in ex.limits if r["check"] == "average motor dissipation"), None)
    if i_cont > 0 and heat is not None and heat["status"] in ("ok", "exceeded"):
        out.append({"label": "RMS current / continuous", "share": c["continuous_torque_utilisation"],
                    "status": heat["status"]})  # fmt: skip
    elif heat is not None:
        status = heat["status"] if heat["status"] in ("unchecked", "no move") else "none"
        out.append({"label": "RMS current / continuous", "share": None, "status": status})
    return out


def figure_utilisation(ex: Explanation) -> Figure:
    """Picture: each limit's utilisation in per cent."""
    rows = bars(ex)
    fig = Figure(figsize=(7.5, 0.5 * len(rows) + 1.6), layout="constrained")
    ax = fig.add_subplot()
    top = max([1.2] + [r["share"] * 1.1 for r in rows if r["share"] is not None])
    named: set[str] = set()

    def label(text: str) -> str:  # the legend names the first bar of each kind (only drawn bars)
        if text in named:
            return "_"
        named.add(text)
        return text

    for y, r in enumerate(rows):
        if r["share"] is not None:
            over = r["share"] > 1.0 + 1e-9
            ax.barh(y, 100 * r["share"], color="tab:red" if over else "tab:blue", edgecolor="k", lw=0.6,
                    label=label("checked, exceeded" if over else "checked, within"))  # fmt: skip
            ax.text(100 * r["share"] + 1.5, y, f"{100 * r['share']:.0f} %", va="center", fontsize=8)
        else:
            hatched = r["status"] == "unchecked"
            ax.barh(y, 100 * top, color="none", edgecolor="0.6", hatch="///" if hatched else None, lw=0.6,
                    ls="-" if hatched else ":", label=label("not checked") if hatched else "_")  # fmt: skip
            none = "no gearhead" if r["label"].startswith("gearhead") and ex.candidate["coupling"] != "gearhead" \
                else "no move in the time: the drive's current limit cannot make it" if r["status"] == "no move" \
                else "no limit given"
            ax.text(2, y, "not checked (the catalogue lacks the value)" if hatched else none,
                    va="center", fontsize=8, color="0.3")  # fmt: skip
    ax.axvline(100, color="k", lw=1.0)
    ax.set_yticks(range(len(rows)), [r["label"] for r in rows], fontsize=9)
    ax.invert_yaxis()
    ax.set_xlim(0, 100 * top)
    ax.set_xlabel("utilisation: value / limit [%]")
    ax.grid(True, axis="x", alpha=0.3)
    if named:
        ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=len(named), fontsize=8, frameon=False)
    mo = ex.motor
    how = f"{ex.move.drive_mode} drive" if ex.move.profile == "optimal" else f"prescribed {ex.move.profile} profile"
    fig.suptitle(f"Limits in per cent\n{plain(mo['vendor'])} {plain(mo['part_number'])}, {how}", fontsize=10)
    return fig


__all__ = ["bars", "figure_utilisation"]
