"""The paper's Figs. 1-3 drawn with matplotlib (Agg backend, no pyplot state).

Each ``plot_fig*`` takes the data from :mod:`motorsel.paper` and a path; the format (PNG or SVG) follows
the suffix.  The file is written to a temporary name in the same directory and renamed into place, so a
failed write leaves nothing half-written.
"""

from __future__ import annotations

import contextlib
import math
import os
import secrets
from pathlib import Path
from typing import TYPE_CHECKING

from motorsel.errors import InputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from motorsel.paper import Fig1Data, Fig2Data, Fig3Data

FORMATS: dict[str, str] = {".png": "png", ".svg": "svg"}
"""Accepted output suffixes (case-insensitive) and the matplotlib format each one selects."""

_OBJ_COLOURS = {"rated": "tab:blue", "peak": "tab:orange", "average": "tab:green"}
_OBJ_STYLES = {"rated": "-", "peak": "--", "average": "-."}
_OBJ_LABEL_AT = {"rated": 0.80, "peak": 0.87, "average": 0.94}
_PSI_TOP = 100.0
_OBJ_NUMBER = {"rated": "1", "peak": "2", "average": "3"}
_OBJ_TEXT = {
    "rated": r"1: optimised for $\psi_{io}$ (rated power)",
    "peak": r"2: optimised for $\psi_{ir}$ (peak input)",
    "average": r"3: optimised for $\psi_{i\,av}$ (average input)",
}


def output_format(path: str | os.PathLike[str], option: str = "--out") -> str:
    """The image format for ``path`` from its suffix, after checking that it can be written.

    Parameters
    ----------
    path : str or path-like
        Output file; its suffix must be ``.png`` or ``.svg`` and its directory must exist and be writable.
    option : str
        The command-line option named in error messages.

    Returns
    -------
    str
        ``"png"`` or ``"svg"``.

    Raises
    ------
    InputError
        For another suffix, a missing directory, or a directory that cannot be written.
    """
    p = Path(path)
    fmt = FORMATS.get(p.suffix.lower())
    if fmt is None:
        shown = p.suffix or "(none)"
        raise InputError(
            f"{option} {str(p)!r}: unsupported file type {shown!r}; use a file name ending in .png or .svg"
        )
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        what = "is not a directory" if parent.exists() else "does not exist"
        raise InputError(f"{option} {str(p)!r}: {str(parent)!r} {what}")
    if p.is_dir():
        raise InputError(f"{option} {str(p)!r}: is a directory; give a file name ending in .png or .svg")
    from motorsel.paths import unwritable_reason

    reason = unwritable_reason(parent)
    if reason:
        raise InputError(f"{option} {str(p)!r}: directory {str(parent)!r} is not writable ({reason})")
    return fmt


def _new_figure(width: float, height: float) -> Figure:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=120, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _log_grid(ax, alpha_major: float = 0.4, alpha_minor: float = 0.12) -> None:  # type: ignore[no-untyped-def]
    """The major grid, and the minor grid of the log axes of ``ax`` as one line collection per axis (at 2..9 times
    each power of ten within the limits), without minor ticks: matplotlib builds a tick object (two marks, two
    labels, a grid line) for every minor tick, 431 of them on Fig. 3, most of its drawing time.  Call it after
    the limits are final."""
    import matplotlib as mpl
    from matplotlib.ticker import NullLocator

    ax.grid(True, which="major", alpha=alpha_major)
    ax.set_xlim(ax.get_xlim())  # frozen: the lines below span the axes, not the data
    ax.set_ylim(ax.get_ylim())
    style = {"color": mpl.rcParams["grid.color"], "lw": mpl.rcParams["grid.linewidth"], "alpha": alpha_minor,
             "zorder": 0.5}  # fmt: skip
    for name in ("x", "y"):
        axis = getattr(ax, f"{name}axis")
        if axis.get_scale() != "log":
            continue
        lo, hi = sorted(getattr(ax, f"get_{name}lim")())
        if not (lo > 0 and math.isfinite(hi)):
            continue
        at = [m * 10.0**d for d in range(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1)
              for m in range(2, 10) if lo < m * 10.0**d < hi]  # fmt: skip
        axis.set_minor_locator(NullLocator())
        if name == "x":
            ax.vlines(at, 0.0, 1.0, transform=ax.get_xaxis_transform(), **style)
        else:
            ax.hlines(at, 0.0, 1.0, transform=ax.get_yaxis_transform(), **style)


def _save(fig: Figure, path: str | os.PathLike[str]) -> Path:
    p = Path(path)
    fmt = output_format(p)
    # a fresh name beside the target, opened with "x" so that it honours the umask (mkstemp would give 0600)
    tmp = p.with_name(f".{p.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        with open(tmp, "xb") as fh:
            # no creation date in SVGs: the same data give the same file
            fig.savefig(fh, format=fmt, metadata={"Date": None} if fmt == "svg" else None)
        os.replace(tmp, p)
    except OSError as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise InputError(f"--out {str(p)!r}: cannot write the figure ({exc.strerror or exc})") from exc
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return p


def plot_fig1(data: Fig1Data, path: str | os.PathLike[str]) -> Path:
    """Fig. 1: normalised velocity diagrams ``nu'(alpha)``, one curve per ``Gamma``, reversal marked.

    Parameters
    ----------
    data : Fig1Data
        From :func:`motorsel.paper.fig1_data`.
    path : str or path-like
        Output file (``.png`` or ``.svg``).

    Returns
    -------
    Path
        The file written.
    """
    output_format(path)
    from matplotlib import colormaps

    fig = _new_figure(7.5, 5.0)
    ax = fig.add_subplot()
    cmap = colormaps["viridis"]
    k = len(data.gamma)
    for i in range(k):
        colour = cmap(i / max(k - 1, 1) * 0.9)
        g = float(data.gamma[i])
        ax.plot(data.alpha[i], data.nu_prime[i], color=colour, lw=1.6, label=rf"$\Gamma$ = {g:g}")
        ax.plot([data.alpha_r[i]], [data.nu_prime_r[i]], "o", color=colour, ms=5, mec="black", mew=0.6)
    ax.plot([], [], "o", color="white", mec="black", mew=0.6, label=r"torque reversal $(\alpha_r, \nu_r')$")
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(0.0, max(2.1, float(data.nu_prime.max()) * 1.05))
    ax.set_xlabel(r"normalised time $\alpha = T / T_s$")
    ax.set_ylabel(r"normalised velocity $\nu' = d\nu/d\alpha = \dot N_l T_s / N_{ls}$")
    ax.set_title(r"Fig. 1  Velocity diagrams normalised to unit length of move ($\Gamma = \eta\tau_s/2$)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower center", fontsize=8, ncols=2, framealpha=0.9)
    return _save(fig, path)


def plot_fig2(data: Fig2Data, path: str | os.PathLike[str]) -> Path:
    """Fig. 2: normalised stall power ``psi_io`` against ``tau_s`` for several ``eta`` (log-log).

    The lower envelope (the minimum over ``eta``, i.e. the rated-power optimum) is drawn as a thick line.

    Parameters
    ----------
    data : Fig2Data
        From :func:`motorsel.paper.fig2_data`.
    path : str or path-like
        Output file (``.png`` or ``.svg``).

    Returns
    -------
    Path
        The file written.
    """
    output_format(path)
    import numpy as np
    from matplotlib import colormaps

    fig = _new_figure(7.5, 5.5)
    ax = fig.add_subplot()
    cmap = colormaps["plasma"]
    k = len(data.eta)
    for i in range(k):
        ax.loglog(
            data.tau_s, data.psi_io[i], color=cmap(i / max(k - 1, 1) * 0.85), lw=1.4, label=rf"$\eta$ = {data.eta[i]:g}"
        )
    ax.loglog(data.tau_s, data.psi_io_op, color="black", lw=2.6, ls=(0, (5, 2)), label=r"minimum over $\eta$")
    lo = float(np.min(data.psi_io_op))
    top = min(float(np.max(data.psi_io)), 1e3 * lo)
    ax.set_ylim(10 ** math.floor(math.log10(lo * 0.9)), top * 1.2)
    ax.set_xlim(float(data.tau_s[0]), float(data.tau_s[-1]))
    ax.set_xlabel(r"normalised move time $\tau_s = T_s / T_m$")
    ax.set_ylabel(r"normalised stall power $\psi_{io} = 4\psi_m = P_{io} / P_l$")
    ax.set_title("Fig. 2  Normalised stall power vs normalised move time for several inertia ratios")
    _log_grid(ax)
    ax.legend(loc="lower left", fontsize=8, ncols=2, framealpha=0.9)
    return _save(fig, path)


def plot_fig3(data: Fig3Data, path: str | os.PathLike[str]) -> Path:
    """Fig. 3: optimum ``eta`` (top) and the resulting ``psi_io``, ``psi_ir``, ``psi_iav`` against ``tau_s``.

    Curves 1, 2, 3 are the optimisations for ``psi_io`` (rated), ``psi_ir`` (peak) and ``psi_iav``
    (average), as in the paper.  The dotted horizontal lines are the limits as ``tau_s -> infinity``
    (Table 1).

    Parameters
    ----------
    data : Fig3Data
        From :func:`motorsel.paper.fig3_data`.
    path : str or path-like
        Output file (``.png`` or ``.svg``).

    Returns
    -------
    Path
        The file written.
    """
    output_format(path)
    from motorsel.core.optimum import OBJECTIVES, table1

    limits = table1()
    fig = _new_figure(7.5, 10.5)
    axes = fig.subplots(4, 1, sharex=True, height_ratios=[1.2, 1, 1, 1])
    panels = [
        ("eta", r"optimum inertia ratio $\eta_{op}$"),
        ("psi_io", r"stall input $\psi_{io} = 4\psi_m$"),
        ("psi_ir", r"peak input $\psi_{ir}$"),
        ("psi_iav", r"average input $\psi_{i\,av}$"),
    ]
    t = data.tau_s
    for ax, (qty, ylabel) in zip(axes, panels, strict=True):
        for obj in OBJECTIVES:
            y = getattr(data.curves[obj], qty)
            ax.loglog(t, y, color=_OBJ_COLOURS[obj], ls=_OBJ_STYLES[obj], lw=1.7, label=_OBJ_TEXT[obj])
            # the paper's curve number, staggered along the right-hand part so that the numbers do not collide
            j = min(int(len(t) * _OBJ_LABEL_AT[obj]), len(t) - 1)
            ax.annotate(
                _OBJ_NUMBER[obj],
                (t[j], y[j]),
                xytext=(0, 4),
                textcoords="offset points",
                color=_OBJ_COLOURS[obj],
                fontsize=9,
                fontweight="bold",
                ha="center",
                va="bottom",
            )
            if qty != "eta":
                lim = limits[obj][qty]
                if math.isfinite(lim):
                    ax.axhline(lim, color=_OBJ_COLOURS[obj], lw=0.8, ls=":")
        if qty != "eta":
            # psi ~ 8 / tau_s for short moves: clip the top so that the region of the optima stays readable
            lo = min(float(getattr(data.curves[o], qty).min()) for o in OBJECTIVES)
            hi = max(float(getattr(data.curves[o], qty).max()) for o in OBJECTIVES)
            ax.set_ylim(lo * 0.6, max(min(hi, _PSI_TOP) * 1.3, lo * 2.0))
        ax.set_ylabel(ylabel)
    axes[0].legend(loc="lower left", fontsize=8, framealpha=0.9)
    axes[-1].set_xlabel(r"normalised move time $\tau_s = T_s / T_m$")
    axes[-1].set_xlim(float(t[0]), float(t[-1]))
    for ax in axes:  # (after the limits: the shared x and each panel's y)
        _log_grid(ax)
    fig.suptitle(
        "Fig. 3  Optimised inertia ratios and normalised powers vs normalised move time\n"
        r"(powers normalised to $P_l = 8 N_{ls}^2 I_l / T_s^3$; dotted: limits as $\tau_s\to\infty$, Table 1)",
        fontsize=10,
    )
    return _save(fig, path)


__all__ = ["FORMATS", "output_format", "plot_fig1", "plot_fig2", "plot_fig3"]
