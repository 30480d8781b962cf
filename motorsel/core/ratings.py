"""Each candidate judged the way its datasheet rates it: RMS current and torque over the cycle against the
motor's continuous rating at the move's ambient, peak torque against the drive's limit, and the winding
temperature the cycle settles at, with the winding resistance at that temperature.

The heat check itself (``THERMAL``) is the engines': the cycle's average motor dissipation ``P = I_rms^2 R_25``
against :func:`dissipation_limit`, which is the continuous current of :func:`motorsel.core.thermal.
continuous_current` at the ambient -- the smaller of the printed nominal current and the copper balance with
the *hot* resistance ``R(T_max)``, derated by the root of the temperature room left -- squared, times
``R_25``.  So ``P <= limit`` is exactly ``I_rms <= I_cont(T_amb)``: the winding, at the resistance its own
heat gives it, does not pass its max temperature in steady state, and the vendor's rating is not exceeded.
:func:`rate` adds what a sizing report shows beside it (:class:`Ratings`).

The move itself is solved at the warm winding (:func:`winding_factor`, iterated by :func:`motorsel.core.engine.
evaluate`): with a dwell, at the steady mean winding temperature its own cycle reaches (the current-driven
fixed point below, the move re-solved at that resistance until the temperature changes by less than
:data:`WINDING_XTOL`), or at a fixed ``MoveSpec.winding_temperature``.  Assumed, and said so in
``docs/drives.md``: the resistance is the cycle's mean (its ripple over one cycle is not in the move); RMS
torque is the electromagnetic ``k_t I_rms``; with no dwell the cycle is the move(s) alone, repeated, and
(without a fixed temperature) solved at ``R_25``.

Pure: numpy and :mod:`motorsel.core` only; SI (temperatures in kelvin).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motorsel.core import thermal
from motorsel.core.numerics import FloatArray

RATED_AMBIENT = thermal.T_REF
"""[K] The ambient datasheets rate the nominal (max continuous) current at (25 degC)."""

WINDING_XTOL = 0.01
"""[K] The warm winding's iteration stops once no candidate's temperature moves more than this."""

UNRATED_MAX_TEMPERATURE = 428.15
"""[K] The hottest winding a move is solved at where the datasheet gives no max winding temperature (155 degC:
insulation class F, the hottest max winding temperature of any row of the bundled catalogue).  Not a rating:
such a candidate is checked against its printed 25 degC current ("not checked: ambient derating")."""

RUNAWAY_TEMPERATURE = 1358.15
"""[K] A steady mean winding temperature above this (copper melts at 1085 degC) is reported as a runaway
(``inf``): the copper law and the winding are long gone there (near the closed form's pole a rejected
``pick_and_place`` candidate read 2.4e6 K)."""

WINDING_ITER = 8
"""Most re-solves of the warm winding's iteration (it contracts fast: the currents of a move barely depend on
the resistance, so 2-4 are usual)."""


def continuous_current(nominal_current: FloatArray, resistance_25: FloatArray, rth_wh: FloatArray,
                       rth_ha: FloatArray, max_temperature: FloatArray, ambient: float) -> FloatArray:  # fmt: skip
    """The motor's max continuous current at ``ambient`` [A] (NaN where neither the nominal current nor the
    thermal data are given): :func:`motorsel.core.thermal.continuous_current`, or the printed nominal current
    undereated where the datasheet gives no max winding temperature (the catalogue's rating is all there is)."""
    with np.errstate(all="ignore"):
        i_c = thermal.continuous_current(nominal_current, resistance_25, rth_wh, rth_ha, max_temperature, ambient)
    i_n = np.asarray(nominal_current, dtype=np.float64)
    known = np.isfinite(i_c) & (i_c >= 0.0)
    return np.where(known, i_c, np.where(np.isfinite(i_n) & (i_n > 0.0), i_n, np.nan))


def dissipation_limit(i_cont: FloatArray, resistance_25: FloatArray) -> FloatArray:
    """The engines' THERMAL limit on the average dissipation at ``R_25`` [W]: ``I_cont^2 R_25`` (``inf`` where
    ``I_cont`` is not known)."""
    with np.errstate(all="ignore"):
        out = i_cont * i_cont * resistance_25
    return np.where(np.isfinite(out), out, np.inf)


@dataclass(frozen=True)
class Ratings:
    """Per candidate (arrays of length ``N``, SI; 0 where a value is not known or the candidate is not valid).

    ``rms_current`` [A] and ``rms_torque`` [N m] (``k_t I_rms``) over the cycle (moves, dwell at the holding
    current); ``continuous_current`` [A]: the max continuous current at the ambient (:func:`continuous_current`);
    ``continuous_torque_utilisation``: ``I_rms / I_cont`` (1 = at the rating; 0 where not known);
    ``peak_torque_utilisation``: the peak current over the drive's ``current_max`` (0 without one);
    ``winding_temperature`` [K]: the steady mean winding temperature of the repeated cycle with the resistance
    following it (``inf``: thermal runaway, no steady state, or one above :data:`RUNAWAY_TEMPERATURE`);
    ``resistance_hot`` [ohm]: the winding resistance there; ``current_limited_time`` [s]: per move at a servo
    drive's current limit (0 for the voltage drive); ``winding_resistance`` [ohm]: the winding resistance the move
    was solved at (``R_25`` cold; after the warm iteration ``resistance_hot`` to its tolerance)."""

    rms_current: FloatArray
    rms_torque: FloatArray
    continuous_current: FloatArray
    continuous_torque_utilisation: FloatArray
    peak_torque_utilisation: FloatArray
    winding_temperature: FloatArray
    resistance_hot: FloatArray
    current_limited_time: FloatArray
    winding_resistance: FloatArray


def rate(dissipation: FloatArray, resistance_25: FloatArray, torque_constant: FloatArray, peak_current: FloatArray,
         i_cont: FloatArray, rth_total: FloatArray, ambient: float, current_max: float | None,
         current_limited_time: FloatArray | None, valid: np.ndarray, cycle: bool = True,
         resistance_move: FloatArray | None = None) -> Ratings:  # fmt: skip
    """:class:`Ratings` from the engine's average motor dissipation over the cycle [W] at the winding resistance
    the move was solved at (``EngineResult.motor_dissipation_avg``; ``resistance_move``, default ``R_25``), the
    motor's ``R_25``, ``k_t``, the peak current, the continuous current at the ambient, ``R_th,wh + R_th,ha``
    (NaN unknown) and the ambient [K].  Without a ``cycle`` (no dwell: a single move, which the engines do not
    rate against the continuous current) the utilisation and the winding temperature are 0 (not rated); the
    RMS current is that of the move."""
    n = dissipation.shape[0]
    r_move = resistance_25 if resistance_move is None else resistance_move
    ok = valid & np.isfinite(dissipation) & (dissipation >= 0.0) & (resistance_25 > 0.0) & (r_move > 0.0)
    r25 = np.where(ok, resistance_25, 1.0)
    i_rms = np.where(ok, np.sqrt(np.where(ok, dissipation, 0.0) / np.where(ok, r_move, 1.0)), 0.0)
    known = ok & np.isfinite(i_cont) & (i_cont > 0.0) & cycle
    util = np.where(known, i_rms / np.where(known, i_cont, 1.0), 0.0)
    # the current-driven fixed point T - T_amb = I^2 R(T) R_th: R(T) = R_25 (1 + a (T - T_25)), closed form
    hot = ok & np.isfinite(rth_total) & (rth_total > 0.0) & cycle
    a = thermal.ALPHA_CU
    g = np.where(hot, i_rms * i_rms * r25 * np.where(hot, rth_total, 0.0), 0.0)  # [K] per unit of R / R_25
    base = 1.0 + a * (ambient - thermal.T_REF)
    denom = 1.0 - a * g
    stable = hot & (denom > 0.0)
    rise = np.where(stable, g * base / np.where(stable, denom, 1.0), 0.0)
    stable &= ambient + rise <= RUNAWAY_TEMPERATURE
    t_w = np.where(stable, ambient + rise, np.where(hot, np.inf, 0.0))
    r_hot = np.where(stable, thermal.resistance_at(r25, np.where(stable, t_w, thermal.T_REF)), 0.0)
    pk = np.zeros(n) if current_max is None else np.where(valid, peak_current / current_max, 0.0)
    clt = np.zeros(n) if current_limited_time is None else current_limited_time
    return Ratings(
        rms_current=i_rms,
        rms_torque=np.where(ok, torque_constant * i_rms, 0.0),
        continuous_current=np.where(known, i_cont, 0.0),
        continuous_torque_utilisation=util,
        peak_torque_utilisation=pk,
        winding_temperature=t_w,
        resistance_hot=r_hot,
        current_limited_time=np.where(valid, clt, 0.0),
        winding_resistance=np.where(ok, r_move, 0.0),
    )


def hottest_factor(rth_total: FloatArray, max_temperature: FloatArray) -> FloatArray:
    """``R / R_25`` at the hottest temperature :func:`winding_factor` gives (the max winding temperature, else
    :data:`UNRATED_MAX_TEMPERATURE`) where the thermal resistances are known, else 1: where the warm
    iteration starts (a candidate whose cycle is that hot or hotter is done at once)."""
    rth = np.asarray(rth_total, dtype=np.float64)
    t_max = np.asarray(max_temperature, dtype=np.float64)
    top = np.where(np.isfinite(t_max) & (t_max > 0.0), t_max, UNRATED_MAX_TEMPERATURE)
    return np.where(np.isfinite(rth) & (rth > 0.0), thermal.resistance_at(1.0, top), 1.0)


def secant_slope(f: FloatArray, g: FloatArray, f_old: FloatArray, g_old: FloatArray) -> FloatArray:
    """The slope of the warm iteration's map through its last two passes (``f``: the factor a pass was solved at,
    ``g``: the one its heat gives), clipped to ``[-1, 0.75]`` (0 where it is not defined): Wegstein's step is
    ``f + (g - f) / (1 - slope)``, the fixed point of that secant."""
    df = f - f_old
    with np.errstate(divide="ignore", invalid="ignore"):
        q = (g - g_old) / df
    return np.where(np.isfinite(q) & (np.abs(df) > 1e-12), np.clip(q, -1.0, 0.75), 0.0)


def wegstein(f: FloatArray, g: FloatArray, f_old: FloatArray | None, g_old: FloatArray | None) -> FloatArray:
    """The warm iteration's next resistance factor: ``g`` at the first pass (``f_old`` None), then Wegstein's step
    (:func:`secant_slope`)."""
    if f_old is None or g_old is None:
        return g
    return f + (g - f) / (1.0 - secant_slope(f, g, f_old, g_old))


def winding_factor(rt: Ratings, resistance_25: FloatArray, max_temperature: FloatArray,
                   fixed_temperature: float | None = None) -> FloatArray:  # fmt: skip
    """The next winding resistance factor ``R / R_25`` of the warm iteration: ``R(T) / R_25`` at the cycle's
    steady temperature ``rt.winding_temperature`` (at most the max winding temperature where the datasheet
    gives one: a candidate hotter than that fails the heat check whatever its move; else at most
    :data:`UNRATED_MAX_TEMPERATURE`), also where the cycle has no steady state (a runaway); 1 where no
    temperature is known (no thermal data, no dwell).  With ``fixed_temperature`` [K] that temperature for
    every candidate."""
    r25 = np.asarray(resistance_25, dtype=np.float64)
    if fixed_temperature is not None:
        return np.broadcast_to(thermal.resistance_at(1.0, fixed_temperature), r25.shape).astype(np.float64)
    t = np.asarray(rt.winding_temperature, dtype=np.float64)
    t_max = np.asarray(max_temperature, dtype=np.float64)
    known_max = np.isfinite(t_max) & (t_max > 0.0)
    t = np.minimum(t, np.where(known_max, t_max, UNRATED_MAX_TEMPERATURE))
    steady = np.isfinite(t) & (t > 0.0)
    f = thermal.resistance_at(1.0, np.where(steady, t, thermal.T_REF))
    return np.where(steady & (f > 0.0), f, 1.0)


__all__ = [
    "RATED_AMBIENT",
    "RUNAWAY_TEMPERATURE",
    "UNRATED_MAX_TEMPERATURE",
    "WINDING_ITER",
    "WINDING_XTOL",
    "Ratings",
    "continuous_current",
    "dissipation_limit",
    "hottest_factor",
    "rate",
    "secant_slope",
    "wegstein",
    "winding_factor",
]
