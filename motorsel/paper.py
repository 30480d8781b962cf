"""The data behind the paper's Table 1 and Figs. 1-3 (Meier & Raider, 1976), computed from the theory.

Pure data builders: numpy and :mod:`motorsel.core` only, no plotting, no I/O.  The figures themselves are
drawn by :mod:`motorsel.plots.paper_figs`; the command line is ``motorsel paper``.

* :data:`PRINTED_TABLE1` -- Table 1 as printed in the paper (text exactly as printed, blank where blank);
* :func:`table1_rows` -- each entry of Table 1 computed beside the printed one, with a flag saying whether
  they agree within the printed rounding;
* :func:`fig1_data` -- normalised velocity diagrams ``nu'(alpha)`` for several ``Gamma`` (Fig. 1);
* :func:`fig2_data` -- normalised stall power ``psi_io(tau_s)`` for several inertia ratios ``eta`` and the
  locus of the minimum over ``eta`` (Fig. 2);
* :func:`fig3_data` -- for each optimisation, the optimum ``eta`` and the three normalised input powers it
  gives, against ``tau_s`` (Fig. 3).

All quantities are dimensionless (the paper's normalisation): ``alpha = T / T_s``, ``nu = N_l / N_ls``,
``tau_s = T_s / T_m``, ``psi = P / P_l``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from motorsel.core import theory
from motorsel.core.numerics import FloatArray
from motorsel.core.optimum import OBJECTIVES, optimum, table1

TABLE1_QUANTITIES: tuple[str, ...] = ("gamma", "psi_io", "psi_ir", "psi_iav")
"""Rows of Table 1: the optimum ``Gamma = eta tau_s / 2`` and the three normalised input powers."""

PRINTED_TABLE1: dict[str, dict[str, str]] = {
    "rated": {"gamma": "1.813", "psi_io": "1.134", "psi_ir": "2.209", "psi_iav": "0.5935"},
    "peak": {"gamma": "1.756", "psi_io": "1.144", "psi_ir": "2.195", "psi_iav": "0.6668"},
    "average": {"gamma": "∞", "psi_io": "∞", "psi_ir": "", "psi_iav": "0.25"},
}
"""Table 1 of the paper ("Asymptotic values as tau_s -> infinity") exactly as printed.

Keys: optimisation (``"rated"`` = for ``psi_io``, ``"peak"`` = for ``psi_ir``, ``"average"`` = for
``psi_iav``), then quantity (:data:`TABLE1_QUANTITIES`).  ``"∞"`` is printed infinity, ``""`` a blank
cell (the paper leaves ``psi_ir`` of the average optimisation empty).  Kept as text so that the printed
number of digits, and hence the rounding it claims, is not lost.
"""

OBJECTIVE_LABELS: dict[str, str] = {
    "rated": "1: min psi_io (rated power)",
    "peak": "2: min psi_ir (peak input)",
    "average": "3: min psi_iav (average input)",
}
"""The paper's curve numbers (Fig. 3 caption) with what each optimisation minimises."""


def parse_printed(text: str) -> tuple[float | None, float]:
    """Value and half a unit in the last printed digit of a printed table entry.

    Parameters
    ----------
    text : str
        The entry as printed, e.g. ``"1.813"``, ``"∞"`` or ``""``.

    Returns
    -------
    (value, half_unit) : tuple
        ``value`` is None for a blank entry and ``math.inf`` for ``"∞"`` (then ``half_unit`` is 0).
        ``half_unit`` is the rounding the printed digits claim, e.g. 0.0005 for ``"1.813"``.
    """
    text = text.strip()
    if not text:
        return None, 0.0
    if text in ("∞", "inf"):
        return math.inf, 0.0
    decimals = len(text.split(".", 1)[1]) if "." in text else 0
    return float(text), 0.5 * 10.0**-decimals


@dataclass(frozen=True)
class Table1Row:
    """One entry of Table 1: the computed value beside the printed one.

    Attributes
    ----------
    objective : str
        ``"rated"``, ``"peak"`` or ``"average"``.
    quantity : str
        ``"gamma"``, ``"psi_io"``, ``"psi_ir"`` or ``"psi_iav"``.
    computed : float
        The limit as ``tau_s -> infinity`` computed by :func:`motorsel.core.optimum.asymptotes`
        (``math.inf`` where unbounded).
    printed_text : str
        The entry as printed (``""`` if blank).
    printed : float or None
        Its value (None if blank).
    agrees : bool or None
        Whether ``computed`` rounds to the printed digits (``|computed - printed|`` within half a unit of
        the last printed digit; both infinite also agrees).  None where nothing is printed.
    """

    objective: str
    quantity: str
    computed: float
    printed_text: str
    printed: float | None
    agrees: bool | None


def _agrees(computed: float, printed: float | None, half_unit: float) -> bool | None:
    if printed is None:
        return None
    if math.isinf(printed) or math.isinf(computed):
        return math.isinf(printed) and math.isinf(computed)
    # a relative slack of 1e-12 keeps a value exactly on the rounding boundary from flipping
    return abs(computed - printed) <= half_unit * (1.0 + 1e-12)


def table1_rows() -> list[Table1Row]:
    """Table 1 computed (via :func:`motorsel.core.optimum.table1`) beside the printed values.

    Returns
    -------
    list of Table1Row
        Twelve rows, ordered by optimisation (rated, peak, average) then quantity (gamma, psi_io,
        psi_ir, psi_iav).
    """
    computed = table1()
    rows = []
    for obj in OBJECTIVES:
        for qty in TABLE1_QUANTITIES:
            text = PRINTED_TABLE1[obj][qty]
            value, half = parse_printed(text)
            c = float(computed[obj][qty])
            rows.append(Table1Row(obj, qty, c, text, value, _agrees(c, value, half)))
    return rows


# --------------------------------------------------------------------------------------------------
# Fig. 1: velocity diagrams
# --------------------------------------------------------------------------------------------------

FIG1_GAMMAS: tuple[float, ...] = (0.05, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 50.0)
"""Default ``Gamma`` values of Fig. 1 (the caption's range 0.05 ... 50)."""


@dataclass(frozen=True)
class Fig1Data:
    """Normalised velocity diagrams (Fig. 1), one row per ``Gamma``.

    Attributes
    ----------
    gamma : ndarray, shape (k,)
        ``Gamma = eta tau_s / 2``.
    alpha : ndarray, shape (k, n + 1)
        Normalised time ``T / T_s`` in [0, 1]: ``n`` evenly spaced points plus the reversal instant, sorted
        (so that the peak of each diagram is drawn sharp).
    nu_prime : ndarray, shape (k, n + 1)
        Normalised velocity ``nu' = d nu / d alpha`` (Eqs. 12, 17); its integral over the move is 1.
    alpha_r : ndarray, shape (k,)
        Instant of torque reversal (Eq. 21).
    nu_prime_r : ndarray, shape (k,)
        Velocity at reversal, the peak of the diagram (Eq. 27).
    nu_prime_inf : ndarray, shape (k,)
        Normalised ultimate (no-load) speed ``Delta / Gamma`` (Eq. 25), which the diagram approaches for
        large ``Gamma``.
    """

    gamma: FloatArray
    alpha: FloatArray
    nu_prime: FloatArray
    alpha_r: FloatArray
    nu_prime_r: FloatArray
    nu_prime_inf: FloatArray

    def to_dict(self) -> dict[str, object]:
        """Plain dict of lists, one entry per ``Gamma`` (for JSON)."""
        return {
            "curves": [
                {
                    "gamma": float(g),
                    "alpha_r": float(ar),
                    "nu_prime_r": float(vr),
                    "nu_prime_inf": float(vi),
                    "alpha": a.tolist(),
                    "nu_prime": v.tolist(),
                }
                for g, ar, vr, vi, a, v in zip(
                    self.gamma,
                    self.alpha_r,
                    self.nu_prime_r,
                    self.nu_prime_inf,
                    self.alpha,
                    self.nu_prime,
                    strict=True,
                )
            ]
        }


def _positive(name: str, values: FloatArray) -> None:
    if values.size == 0:
        raise ValueError(f"{name}: no values given")
    bad = ~(np.isfinite(values) & (values > 0))
    if np.any(bad):
        raise ValueError(f"{name} must be finite and > 0; got {float(values[bad][0])!r}")


def fig1_data(gammas: ArrayLike = FIG1_GAMMAS, n: int = 401) -> Fig1Data:
    """Normalised velocity diagrams ``nu'(alpha)`` for each ``Gamma`` (Fig. 1).

    Parameters
    ----------
    gammas : array_like of float
        ``Gamma`` values (> 0), default 0.05, 0.2, 0.5, 1, 2, 5, 10, 50.
    n : int
        Evenly spaced points in ``alpha`` in [0, 1] (>= 2); the reversal instant is added to them.

    Returns
    -------
    Fig1Data
    """
    g = np.atleast_1d(np.asarray(gammas, dtype=np.float64)).ravel()
    _positive("gamma", g)
    if n < 2:
        raise ValueError(f"n must be >= 2; got {n}")
    ar = theory.reversal_time(g)
    grid = np.linspace(0.0, 1.0, n)
    alpha = np.sort(np.concatenate([np.broadcast_to(grid, (g.size, n)), ar[:, None]], axis=1), axis=1)
    nu_prime = theory.velocity_profile(alpha, g[:, None])
    return Fig1Data(
        gamma=g,
        alpha=alpha,
        nu_prime=nu_prime,
        alpha_r=ar,
        nu_prime_r=theory.reversal_velocity(g),
        nu_prime_inf=theory.speed_ratio_ultimate_to_average(g),
    )


# --------------------------------------------------------------------------------------------------
# Fig. 2: stall power against move time for several inertia ratios
# --------------------------------------------------------------------------------------------------

FIG2_ETAS: tuple[float, ...] = (0.01, 0.03, 0.1, 0.3, 0.5, 0.7, 0.9)
"""Default inertia ratios of Fig. 2."""


def default_tau_s(points: int = 200, lo: float = 0.01, hi: float = 1e4) -> FloatArray:
    """Log-spaced ``tau_s`` from ``lo`` to ``hi`` (default 0.01 ... 1e4, 200 points)."""
    if points < 2:
        raise ValueError(f"points must be >= 2; got {points}")
    if not (0 < lo < hi and math.isfinite(hi)):
        raise ValueError(f"need 0 < tau_min < tau_max < inf; got tau_min={lo!r}, tau_max={hi!r}")
    return np.logspace(math.log10(lo), math.log10(hi), points)


@dataclass(frozen=True)
class Fig2Data:
    """Normalised stall power against normalised move time (Fig. 2).

    Attributes
    ----------
    tau_s : ndarray, shape (m,)
        Normalised move time ``T_s / T_m``.
    eta : ndarray, shape (k,)
        Inertia ratios, one curve each.
    psi_io : ndarray, shape (k, m)
        Normalised stall input power ``psi_io = 4 psi_m`` (Eq. 39) for each ``eta`` and ``tau_s``.
    eta_op : ndarray, shape (m,)
        The ``eta`` that minimises ``psi_io`` at each ``tau_s`` (rated-power optimisation).
    psi_io_op : ndarray, shape (m,)
        The minimum itself: the locus of the optimum, the lower envelope of the curves.
    """

    tau_s: FloatArray
    eta: FloatArray
    psi_io: FloatArray
    eta_op: FloatArray
    psi_io_op: FloatArray

    @property
    def psi_m(self) -> FloatArray:
        """Normalised rated motor power ``psi_m = psi_io / 4`` (Eq. 36), shape (k, m)."""
        return self.psi_io / 4.0

    def to_dict(self) -> dict[str, object]:
        """Plain dict (for JSON): ``tau_s``, one ``psi_io`` list per ``eta``, and the optimum locus."""
        return {
            "tau_s": self.tau_s.tolist(),
            "curves": [{"eta": float(e), "psi_io": p.tolist()} for e, p in zip(self.eta, self.psi_io, strict=True)],
            "optimum": {"eta": self.eta_op.tolist(), "psi_io": self.psi_io_op.tolist()},
        }


def fig2_data(etas: ArrayLike = FIG2_ETAS, tau_s: ArrayLike | None = None) -> Fig2Data:
    """``psi_io(tau_s)`` for several inertia ratios, and the locus of its minimum over ``eta`` (Fig. 2).

    Parameters
    ----------
    etas : array_like of float
        Inertia ratios in (0, 1).
    tau_s : array_like of float, optional
        Normalised move times (> 0); default 0.1 ... 1000, 200 log-spaced points.

    Returns
    -------
    Fig2Data
    """
    e = np.atleast_1d(np.asarray(etas, dtype=np.float64)).ravel()
    _positive("eta", e)
    if np.any(e >= 1.0):
        raise ValueError(f"eta must be < 1; got {float(e[e >= 1.0][0])!r}")
    t = default_tau_s(200, 0.1, 1e3) if tau_s is None else np.atleast_1d(np.asarray(tau_s, dtype=np.float64)).ravel()
    _positive("tau_s", t)
    op = optimum(t, "rated")
    return Fig2Data(
        tau_s=t,
        eta=e,
        psi_io=theory.psi_io(e[:, None], t[None, :]),
        eta_op=op.eta,
        psi_io_op=op.psi_io,
    )


# --------------------------------------------------------------------------------------------------
# Fig. 3: the three optimisations
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Fig3Curves:
    """One optimisation of Fig. 3: optimum ``eta`` and the powers it gives, each of the shape of ``tau_s``."""

    objective: str
    eta: FloatArray
    psi_io: FloatArray
    psi_ir: FloatArray
    psi_iav: FloatArray

    def to_dict(self) -> dict[str, list[float]]:
        """``{"eta", "psi_io", "psi_ir", "psi_iav"}`` as lists."""
        return {
            "eta": self.eta.tolist(),
            "psi_io": self.psi_io.tolist(),
            "psi_ir": self.psi_ir.tolist(),
            "psi_iav": self.psi_iav.tolist(),
        }


@dataclass(frozen=True)
class Fig3Data:
    """Optimised inertia ratios and normalised powers against normalised move time (Fig. 3).

    Attributes
    ----------
    tau_s : ndarray, shape (m,)
        Normalised move time ``T_s / T_m``.
    curves : dict
        ``{"rated": Fig3Curves, "peak": ..., "average": ...}`` (the paper's curves 1, 2, 3).
    """

    tau_s: FloatArray
    curves: dict[str, Fig3Curves]

    def to_dict(self) -> dict[str, object]:
        """``{"tau_s": [...], "rated": {"eta", "psi_io", "psi_ir", "psi_iav"}, "peak": ..., "average": ...}``."""
        out: dict[str, object] = {"tau_s": self.tau_s.tolist()}
        for obj in OBJECTIVES:
            out[obj] = self.curves[obj].to_dict()
        return out


def fig3_data(tau_s: ArrayLike | None = None) -> Fig3Data:
    """For each optimisation, ``eta_op`` and ``psi_io``, ``psi_ir``, ``psi_iav`` against ``tau_s`` (Fig. 3).

    Parameters
    ----------
    tau_s : array_like of float, optional
        Normalised move times (> 0); default :func:`default_tau_s` (0.01 ... 1e4, 200 log-spaced points).

    Returns
    -------
    Fig3Data
    """
    t = default_tau_s() if tau_s is None else np.atleast_1d(np.asarray(tau_s, dtype=np.float64)).ravel()
    _positive("tau_s", t)
    curves = {}
    for obj in OBJECTIVES:
        op = optimum(t, obj)
        curves[obj] = Fig3Curves(obj, op.eta, op.psi_io, op.psi_ir, op.psi_iav)
    return Fig3Data(tau_s=t, curves=curves)


__all__ = [
    "FIG1_GAMMAS",
    "FIG2_ETAS",
    "OBJECTIVE_LABELS",
    "PRINTED_TABLE1",
    "TABLE1_QUANTITIES",
    "Fig1Data",
    "Fig2Data",
    "Fig3Curves",
    "Fig3Data",
    "Table1Row",
    "default_tau_s",
    "fig1_data",
    "fig2_data",
    "fig3_data",
    "parse_printed",
    "table1_rows",
]
