"""Readable tick labels on log axes that span only a decade or two ("8", "20 ms" rather than "8×10^0")."""

from __future__ import annotations

import math
from typing import Any


def plain_log_ticks(ax: Any, which: str = "both") -> None:
    """Label the log axes of ``ax`` with plain numbers; label minor ticks too where an axis spans < 1.5 decades.

    Call it after the data are drawn (it reads the axis limits).
    """
    from matplotlib.ticker import FuncFormatter, NullFormatter

    plain = FuncFormatter(lambda v, _pos: f"{v:g}")
    for name in ("x", "y") if which == "both" else (which,):
        axis = getattr(ax, f"{name}axis")
        if axis.get_scale() != "log":
            continue
        lo, hi = sorted(getattr(ax, f"get_{name}lim")())
        narrow = lo > 0 and math.log10(hi / lo) < 1.5
        axis.set_major_formatter(plain)
        axis.set_minor_formatter(plain if narrow else NullFormatter())
