"""Winding temperature of a repeated move, hot resistance, and the continuous ratings the way datasheets give them.

Pure: numpy and :mod:`motorsel.core.numerics` only; SI (temperatures in kelvin), vectorised over candidates.

Copper resistance
-----------------
``R(T) = R_25 (1 + ALPHA_CU (T - T_REF))`` with ``ALPHA_CU = 0.00393 1/K`` (annealed copper near room
temperature) and ``T_REF = 298.15 K`` (25 degC, the temperature of the datasheet's terminal resistance).  The
factor is held at ``RESISTANCE_FLOOR`` or above: the linear law means nothing far below room temperature
and the floor only keeps ``R`` positive there.

Thermal network (two nodes, the datasheet's four values)
--------------------------------------------------------
Winding (heat capacity ``C_w = tau_w / R_th,wh``) on the housing (``C_h = tau_m / R_th,ha``), housing to
ambient::

    C_w dT_w/dt = P(t) - (T_w - T_h) / R_th,wh
    C_h dT_h/dt = (T_w - T_h) / R_th,wh - (T_h - T_amb) / R_th,ha

``tau_w`` is the datasheet's "thermal time constant winding" and ``tau_m`` its "thermal time constant motor"
(read as each node's ``R C``, the usual reading of these two values).  The power ``P(t)`` is
piecewise constant over the segments of the cycle (e.g. accelerate, brake, dwell): segment ``k`` dissipates
``E_k`` in ``d_k`` (``d_k = 0``: an impulse).  The network is linear with two real negative eigenvalues
``lambda_fast, lambda_slow`` (from ``a = 1/tau_w``, ``c = 1/tau_m``, ``b = c R_th,ha / R_th,wh``: trace
``-(a + b + c)``, determinant ``a c``), so each mode ``u_i' = lambda_i u_i + c_i P / C_w`` (winding rise
``u_1 + u_2``) has the closed-form *periodic* steady state ``u(0) = u_end(0 -> T) / (1 - exp(lambda T))``
where ``u_end(0 -> T)`` is the mode started at zero and carried over one cycle; within a segment
``u(t) = u_s e^{lambda t} + g t (e^{lambda t} - 1) / (lambda t)``.  Exactly (no approximation): the cycle
means are ``T_h = T_amb + P_mean R_th,ha`` and ``T_w = T_amb + P_mean (R_th,wh + R_th,ha)``; the peak winding
temperature is the largest of each segment's ends and its interior extremum (where ``u_1' + u_2' = 0``, one
closed-form instant per segment).

Where ``tau_m`` is not given (or ``R_th,ha = 0``, or the two modes coincide) the *one-node* approximation is
used instead (flag :data:`ONE_NODE`): the housing held at its exact cycle mean ``T_amb + P_mean R_th,ha``
(the limit ``tau_m -> inf``, good when the cycle is much shorter than ``tau_m``: seconds against the
minutes of a real motor) and the winding a first-order node on it.  Without ``tau_w`` the ripple is not
known: the peak is reported equal to the mean (flag :data:`RIPPLE_UNCHECKED`).

The power model inside a segment is its mean power: the bang-bang current decays within a phase, which only
matters when a phase lasts a fair share of ``tau_w``.  Against the coupled motor/network ODE with the
resistance following the instantaneous winding temperature (``tests/test_thermal.py``, six maxon motors,
phases up to 2 % of ``tau_w``) the mean and peak rises agree to 0.1 %.

Self-consistent temperature
---------------------------
``loss_at(resistance)`` (the caller's move solver, vectorised; it re-solves the move at that winding
resistance, since the voltage line shrinks as ``R`` grows) returns ``(energy, duration)``, each ``(K, n)`` or
``(n,)``: what each segment dissipates in the winding [J] and how long it lasts [s] (their sum is the period).
:func:`cycle_temperature` finds ``T`` with ``T = T_amb + rise(loss_at(R(T)))``, ``rise`` the
*loss-weighted* mean winding rise over the segments (``sum E_k mean_k / sum E_k``: the temperature the heat
is made at; one resistance per cycle, so the instantaneous ``R(T(t))`` is replaced by this mean).  The root
of ``h(T) = g(T) - T`` is bracketed in ``[T_amb, T_top]`` (``h(T_amb) >= 0`` since losses are not negative;
``T_top`` the max winding temperature, at most ``T_amb + MAX_RISE``, which is also used where it is unknown)
and found by the Illinois method (regula falsi that halves a stale end), vectorised, to ``|h| <= xtol``.
If ``h(T_top) > xtol`` there is no self-consistent temperature at or below ``T_top`` (flag :data:`RUNAWAY`):
the winding would pass its max temperature (a current-driven loss grows with ``R`` and may have no fixed
point at all).  The outputs are then those at ``T_top``: finite, never NaN, no warnings; likewise for bad
inputs (flag :data:`BAD_INPUT`, outputs at the ambient).

Continuous ratings
------------------
The continuous current is the one that heats the winding, in steady state, to its max temperature:
``I_th(T_amb) = sqrt((T_max - T_amb) / ((R_th,wh + R_th,ha) R(T_max)))`` (copper loss only, hot resistance),
:func:`continuous_current_thermal`.  On ``catalogs/maxon_web_2019_ekrimsk.csv`` (640 rows with the fields) it
is at or above the printed nominal current on 579 rows (median ratio 1.039): on the 302 brushed-DC rows never
below it beyond the rounding of the printed digits (median 1.019, 5th percentile 1.001); down to 0.88 on
ECX SPEED rows (high speed); up to 2.9 on precious-metal-brush DCX and EC flat rows (printed values
presumably held low by something other than the winding's heat).  The rating used is therefore the smaller
of the two, derated by the root of the room left, :func:`continuous_current`:
``I_cont(T_amb) = min(I_n, I_th(25 degC)) sqrt((T_max - T_amb) / (T_max - 25 degC))``, i.e.
``min(I_n sqrt(..), I_th(T_amb))``: never above the copper balance, nor above the vendor's rating scaled the
same way.  Not chosen: ``I^2 = I_n^2 - (T_amb - 25 degC) / (R_th R(T_max))``, exact if the gap between
``I_th`` and ``I_n`` were heat that does not change with the ambient, but it leaves *no* current at 70 degC
on 24 of the 302 brushed rows, whose printed value is held low by a limit the data cannot tell from heat.
Continuous (shaft) torque ``k_t (I_cont - I_0)``: maxon's nominal torque is its nominal current minus the
no-load current, times the torque constant (median ratio 1.010 on the 640 rows, against 0.957 for
``k_t I_n``), :func:`continuous_torque`.

RMS over a cycle
----------------
``I_rms = sqrt((int i^2 dt + I_hold^2 t_dwell) / (t_move + t_dwell))`` with ``int i^2 dt`` the move's
``copper_loss / R`` (:func:`rms_current`); RMS torque ``k_t I_rms`` (electromagnetic, :func:`rms_torque`);
:func:`utilisation` in percent.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from motorsel.core.numerics import FloatArray, expm1_minus_x_over_sq, expm1_over_x

ALPHA_CU = 0.00393
"""Temperature coefficient of copper's resistance [1/K] (the issue's and the usual value near 20-25 degC)."""
T_REF = 298.15
"""[K] 25 degC: the temperature of the datasheet terminal resistance and of the rated ambient."""
RESISTANCE_FLOOR = 0.05
"""Least ``R(T) / R_25`` (only below about -200 degC, where the linear law has no meaning)."""
MAX_RISE = 1000.0
"""[K] top of the bracket above the ambient where the max winding temperature is not given."""
XTOL = 1e-6
"""[K] convergence tolerance on the self-consistent winding temperature."""
MAX_ITER = 60

RUNAWAY = 1
"""No self-consistent winding temperature at or below the max (outputs at the max)."""
NO_CONVERGENCE = 2
BAD_INPUT = 4
"""Non-physical thermal data or non-finite / negative losses from ``loss_at`` (outputs at the ambient)."""
RIPPLE_UNCHECKED = 8
"""No winding time constant: the peak is reported as the mean."""
ONE_NODE = 16
"""No motor time constant: the housing is held at its cycle mean (see the module docstring)."""

LossAt = Callable[[FloatArray], tuple[ArrayLike, ArrayLike]]


def _arr(x: ArrayLike) -> FloatArray:
    return np.asarray(x, dtype=np.float64)


def resistance_at(resistance_25: ArrayLike, temperature: ArrayLike) -> FloatArray:
    """Copper winding resistance at ``temperature`` [K]: ``R_25 (1 + ALPHA_CU (T - T_REF))`` [ohm].

    Parameters
    ----------
    resistance_25 : float or array_like
        Resistance at 25 degC [ohm] (the datasheet's terminal resistance).
    temperature : float or array_like
        Winding temperature [K].

    Returns
    -------
    ndarray
        [ohm], broadcast.
    """
    factor = 1.0 + ALPHA_CU * (_arr(temperature) - T_REF)
    with np.errstate(over="ignore", invalid="ignore"):  # (0 * inf -> NaN: a non-physical input)
        return _arr(resistance_25) * np.maximum(factor, RESISTANCE_FLOOR)


@dataclass(frozen=True)
class PeriodicRise:
    """The periodic steady state of the network, rises above ambient [K] (arrays ``(n,)``; ``(K, n)`` noted)."""

    mean: FloatArray  # winding, over the cycle
    power: FloatArray  # [W] mean heat
    peak: FloatArray  # winding, largest over the cycle
    housing: FloatArray  # housing, over the cycle
    segment_mean: FloatArray  # (K, n) winding, over each segment (the middle of the jump if d_k = 0)
    flags: np.ndarray  # ONE_NODE | RIPPLE_UNCHECKED | BAD_INPUT


def _modes(rth_wh: FloatArray, rth_ha: FloatArray, tau_w: FloatArray, tau_m: FloatArray):
    """Eigenvalues and winding weights of the two modes, and where the one-node model is used instead."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        a = 1.0 / tau_w
        c = 1.0 / tau_m
        b = c * rth_ha / rth_wh
        s = a + b + c
        q = np.sqrt((a - c) ** 2 + b * b + 2.0 * b * (a + c))
        lam_fast = -0.5 * (s + q)
        lam_slow = -2.0 * a * c / (s + q)
        two = np.isfinite(tau_m) & (tau_m > 0.0) & (rth_ha > 0.0) & np.isfinite(q) & (q > 1e-9 * s)
        two &= np.isfinite(lam_fast) & np.isfinite(lam_slow) & (lam_slow < 0.0)
        c_fast = np.where(two, -(a + lam_slow) / (lam_fast - lam_slow), 1.0)
        c_slow = np.where(two, (a + lam_fast) / (lam_fast - lam_slow), 0.0)
    lam1 = np.where(two, lam_fast, -a)
    lam2 = np.where(two, lam_slow, -2.0 * a)  # unused (weight 0) in the one-node model
    return (lam1, c_fast), (lam2, c_slow), two


def periodic_rise(
    energy: ArrayLike,
    duration: ArrayLike,
    rth_wh: ArrayLike,
    rth_ha: ArrayLike,
    tau_w: ArrayLike,
    tau_m: ArrayLike = np.nan,
) -> PeriodicRise:
    """Closed-form periodic steady state of the winding/housing network for piecewise-constant power.

    Parameters
    ----------
    energy, duration : array_like, shape (K, n) or (n,)
        Heat each segment of the cycle makes in the winding [J] and how long it lasts [s] (in cycle order;
        the period is their sum, > 0).
    rth_wh, rth_ha : float or array_like
        Thermal resistances winding-housing and housing-ambient [K/W].
    tau_w, tau_m : float or array_like
        Thermal time constants of the winding and of the motor [s]; NaN = not given (see module docstring).

    Returns
    -------
    PeriodicRise
    """
    e = np.atleast_2d(_arr(energy))
    d = np.atleast_2d(_arr(duration))
    e, d = np.broadcast_arrays(e, d)
    n = e.shape[1]
    r1, r2, tw, tm = (np.broadcast_to(_arr(x), (n,)) for x in (rth_wh, rth_ha, tau_w, tau_m))
    period = d.sum(axis=0)
    bad = ~(np.all(np.isfinite(e) & (e >= 0.0) & np.isfinite(d) & (d >= 0.0), axis=0) & (period > 0.0))
    bad |= ~(np.isfinite(r1) & (r1 > 0.0) & np.isfinite(r2) & (r2 >= 0.0))
    e = np.where(bad, 0.0, e)
    d = np.where(bad, 1.0, d)
    period = np.where(bad, float(e.shape[0]), period)
    r1 = np.where(bad, 1.0, r1)
    r2 = np.where(bad, 0.0, r2)
    with np.errstate(all="ignore"):  # overflow of hostile inputs is caught below, per candidate
        p_mean = e.sum(axis=0) / period
        housing = p_mean * r2
        mean = p_mean * (r1 + r2)
        ripple = np.isfinite(tw) & (tw > 0.0) & ~bad
        tw = np.where(ripple, tw, 1.0)
        (l1, c1), (l2, c2), two = _modes(r1, r2, tw, np.where(ripple, tm, np.nan))
        g_int = e * r1 / tw  # int P dt / C_w over each segment [K]
        rate = np.where(d > 0.0, g_int / d, 0.0)  # P / C_w [K/s]
        offset = np.where(two, 0.0, housing)
        starts = []
        ends = []  # per mode, over each whole segment: exp(lam d) and (exp(lam d) - 1) / (lam d)
        for lam, cw in ((l1, c1), (l2, c2)):
            x = np.maximum(lam * d, -1e300)
            decay = np.exp(x)
            eo = expm1_over_x(x)
            inc = cw * g_int * eo
            ends.append((decay, eo))
            u = np.zeros(n)
            for k in range(e.shape[0]):
                u = u * decay[k] + inc[k]
            denom = -np.expm1(np.maximum(lam * period, -1e300))
            ripple &= denom > 0.0  # (a cycle too short for a float to resolve: no ripple)
            u0 = np.where(denom > 0.0, u / np.where(denom > 0.0, denom, 1.0), 0.0)
            us = [u0]
            for k in range(e.shape[0] - 1):
                us.append(us[-1] * decay[k] + inc[k])
            starts.append(np.stack(us))
        seg_mean = offset.copy()[None, :] + np.zeros_like(e)
        peak = np.full(n, -np.inf)
        b1 = l1 * starts[0] + c1 * rate  # each mode's slope at the segment's start
        b2 = l2 * starts[1] + c2 * rate
        ratio = -b2 / b1
        ok = (b1 != 0.0) & (ratio > 0.0) & np.isfinite(ratio) & two
        t_star = np.where(ok, np.log(np.where(ok, ratio, 1.0)) / (l1 - l2), 0.0)  # where the slopes cancel
        t_star = np.clip(np.nan_to_num(t_star, nan=0.0, posinf=0.0, neginf=0.0), 0.0, d)
        for lam, cw, us, (_, eo) in ((l1, c1, starts[0], ends[0]), (l2, c2, starts[1], ends[1])):
            x = np.maximum(lam * d, -1e300)
            seg_mean = seg_mean + us * eo + cw * g_int * expm1_minus_x_over_sq(x)
        for t in (None, t_star, d):
            val = offset + np.zeros_like(e)
            for lam, cw, us, (decay, eo) in ((l1, c1, starts[0], ends[0]), (l2, c2, starts[1], ends[1])):
                if t is None:  # the segment's start: exp(0) = (exp(0) - 1) / 0 = 1 exactly
                    val = val + us * 1.0 + cw * rate * 0.0 * 1.0
                    continue
                if t is d:  # the segment's end: its exponentials as above
                    val = val + us * decay + cw * rate * t * eo
                    continue
                x = np.maximum(lam * t, -1e300)
                val = val + us * np.exp(x) + cw * rate * t * expm1_over_x(x)
            peak = np.maximum(peak, val.max(axis=0))
        bad |= ~np.isfinite(mean)  # beyond the float range
        ripple &= np.isfinite(peak) & np.all(np.isfinite(seg_mean), axis=0) & ~bad
        mean = np.where(bad, 0.0, mean)
        peak = np.where(ripple, np.maximum(peak, mean), mean)
        seg_mean = np.where(ripple, seg_mean, mean)
    flags = np.where(bad, BAD_INPUT, 0) | np.where(ripple, 0, RIPPLE_UNCHECKED) | np.where(two | ~ripple, 0, ONE_NODE)
    zero = np.zeros(n)
    return PeriodicRise(
        mean=mean,
        power=np.where(bad, zero, p_mean),
        peak=np.where(bad, zero, peak),
        housing=np.where(bad, zero, housing),
        segment_mean=np.where(bad, 0.0, seg_mean),
        flags=flags.astype(np.int64),
    )


@dataclass(frozen=True)
class CycleTemperature:
    """The self-consistent thermal state of a repeated cycle (arrays ``(n,)``, SI, temperatures in K).

    Attributes
    ----------
    winding_mean : winding temperature averaged over the cycle.  winding_peak : its largest value.
    housing_mean : housing temperature averaged over the cycle.
    effective : the temperature the resistance is evaluated at: the loss-weighted mean winding temperature
        (to ``xtol``; ``T_max`` with RUNAWAY).
    resistance : the hot resistance ``R(effective)`` [ohm].  power : mean heat [W] at that resistance.
    iterations : calls of ``loss_at`` until the candidate converged (the two bracket ends and the Illinois
        steps; the final call at the converged temperature not counted) (int).  flags : :data:`RUNAWAY` etc. (int bits).
    """

    winding_mean: FloatArray
    winding_peak: FloatArray
    housing_mean: FloatArray
    effective: FloatArray
    resistance: FloatArray
    power: FloatArray
    iterations: np.ndarray
    flags: np.ndarray


def cycle_temperature(
    loss_at: LossAt,
    resistance_25: ArrayLike,
    rth_wh: ArrayLike,
    rth_ha: ArrayLike,
    tau_w: ArrayLike,
    tau_m: ArrayLike,
    ambient: ArrayLike,
    max_temperature: ArrayLike,
    xtol: float = XTOL,
    max_iter: int = MAX_ITER,
) -> CycleTemperature:
    """The winding temperature a repeated cycle settles at, with the resistance at that temperature.

    Parameters
    ----------
    loss_at : callable
        ``loss_at(resistance) -> (energy, duration)``: the cycle re-solved at winding resistance
        ``resistance`` (ndarray ``(n,)`` [ohm]); each output ``(K, n)`` or ``(n,)`` [J], [s] (see
        :func:`periodic_rise`; :func:`move_and_dwell` builds one from a move solver).
    resistance_25 : float or array_like
        Winding (terminal) resistance at 25 degC [ohm].
    rth_wh, rth_ha, tau_w, tau_m : float or array_like
        Thermal resistances [K/W] and time constants [s] (NaN ``tau`` = not given).
    ambient, max_temperature : float or array_like
        [K]; NaN max temperature = not given (bracket top ``ambient + MAX_RISE``).  The array inputs broadcast
        to the candidates (flattened to ``(n,)``); ``loss_at`` must return ``n`` of them (else ValueError).
        The winding check is the caller's: ``winding_peak`` against the max temperature.
    xtol : float
        [K] tolerance on the temperature.
    max_iter : int
        Most Illinois steps (flag :data:`NO_CONVERGENCE` beyond).

    Returns
    -------
    CycleTemperature
    """
    inputs = (resistance_25, rth_wh, rth_ha, tau_w, tau_m, ambient, max_temperature)
    shape = np.broadcast_shapes(*(np.shape(x) for x in inputs))
    n = int(np.prod(shape)) if shape else 1
    r25, r1, r2, tw, tm, ta, tmax = (np.broadcast_to(_arr(x), (n,)).copy() for x in inputs)
    bad = ~(np.isfinite(r25) & (r25 > 0.0) & np.isfinite(ta) & (ta > 0.0))
    r25 = np.where(bad, 1.0, r25)
    ta = np.where(bad, T_REF, ta)
    top = np.where(np.isfinite(tmax), np.clip(tmax, ta, ta + MAX_RISE), ta + MAX_RISE)
    calls = np.zeros(n, dtype=np.int64)

    def evaluate(temp: FloatArray, active: np.ndarray) -> tuple[FloatArray, PeriodicRise, FloatArray]:
        res = resistance_at(r25, temp)
        energy, duration = loss_at(res)
        rise = periodic_rise(energy, duration, r1, r2, tw, tm)
        if rise.mean.shape != (n,):
            raise ValueError(f"loss_at returned {rise.mean.shape[0]} candidates for {n} (broadcast the inputs)")
        e = np.atleast_2d(_arr(energy))
        e = np.broadcast_to(np.where(np.isfinite(e), e, 0.0), rise.segment_mean.shape)
        with np.errstate(all="ignore"):
            total = e.sum(axis=0)
            eff = np.where(total > 0.0, (e * rise.segment_mean).sum(axis=0) / total, rise.mean)
        eff = np.where(np.isfinite(eff), eff, 0.0)
        calls[active] += 1
        return ta + eff - temp, rise, res

    everyone = np.ones(n, dtype=bool)
    h_lo, first, _ = evaluate(ta.copy(), everyone)
    h_hi, _, _ = evaluate(top.copy(), everyone)
    flags = first.flags & BAD_INPUT | np.where(bad, BAD_INPUT, 0)
    lo, hi = ta.copy(), top.copy()
    runaway = (h_hi > xtol) & (h_lo > xtol) & (flags == 0)
    x = np.where(runaway, top, ta)
    done = (flags != 0) | runaway | (h_lo <= xtol)
    side = np.zeros(n, dtype=np.int64)
    for _ in range(max_iter):
        if np.all(done):
            break
        with np.errstate(all="ignore"):
            step = lo + h_lo * (hi - lo) / (h_lo - h_hi)
        step = np.where(np.isfinite(step), np.clip(step, lo, hi), 0.5 * (lo + hi))
        x = np.where(done, x, step)
        h, _, _ = evaluate(x, ~done)
        now = ~done & ((np.abs(h) <= xtol) | (hi - lo <= xtol))
        pos = ~done & ~now & (h > 0.0)
        neg = ~done & ~now & (h <= 0.0)
        # Illinois: halve the value kept at the end that did not move twice in a row
        h_hi = np.where(pos & (side == 1), 0.5 * h_hi, h_hi)
        h_lo = np.where(neg & (side == -1), 0.5 * h_lo, h_lo)
        lo, h_lo = np.where(pos, x, lo), np.where(pos, h, h_lo)
        hi, h_hi = np.where(neg, x, hi), np.where(neg, h, h_hi)
        side = np.where(pos, 1, np.where(neg, -1, side))
        done |= now
    flags |= np.where(done, 0, NO_CONVERGENCE) | np.where(runaway, RUNAWAY, 0)
    x = np.where(flags & BAD_INPUT, ta, x)
    h, rise, res = evaluate(x, ~everyone)
    flags |= rise.flags
    eff = np.where(flags & BAD_INPUT, ta, x)
    return CycleTemperature(
        winding_mean=ta + rise.mean,
        winding_peak=ta + rise.peak,
        housing_mean=ta + rise.housing,
        effective=eff,
        resistance=np.where(flags & BAD_INPUT, r25, res),
        power=rise.power,
        iterations=calls,
        flags=flags.astype(np.int64),
    )


def move_and_dwell(
    move_at: Callable[[FloatArray], tuple[ArrayLike, ArrayLike]], holding_current: ArrayLike, dwell: ArrayLike
) -> LossAt:
    """A ``loss_at`` for :func:`cycle_temperature` from a move solver and a dwell at a holding current.

    Parameters
    ----------
    move_at : callable
        ``move_at(resistance) -> (copper_loss [J], move_time [s])`` per candidate (e.g. the move re-solved
        at that resistance, ``BangBangResult.copper_loss`` and ``stop_time``).
    holding_current : float or array_like
        Current through the winding during the dwell [A] (0: none).
    dwell : float or array_like
        Time at rest between moves [s].

    Returns
    -------
    callable
        Two segments: the move, then the dwell (heat ``I_hold^2 R t_dwell``).
    """

    def loss_at(resistance: FloatArray) -> tuple[FloatArray, FloatArray]:
        loss, time = (_arr(v) for v in move_at(resistance))
        ih, dw = _arr(holding_current), _arr(dwell)
        e = np.stack(np.broadcast_arrays(loss, ih * ih * resistance * dw))
        return e, np.stack(np.broadcast_arrays(time, dw, loss)[:2])

    return loss_at


def continuous_current_thermal(
    resistance_25: ArrayLike, rth_wh: ArrayLike, rth_ha: ArrayLike, max_temperature: ArrayLike, ambient: ArrayLike
) -> FloatArray:
    """``sqrt((T_max - T_amb) / ((R_th,wh + R_th,ha) R(T_max)))`` [A]: the current that, alone, heats the
    winding to its max temperature in steady state (0 where ``T_amb >= T_max``; NaN where data is missing).
    """
    r_hot = resistance_at(resistance_25, max_temperature)
    with np.errstate(all="ignore"):  # NaN where the data is missing or not physical
        room = np.maximum(_arr(max_temperature) - _arr(ambient), 0.0)
        return np.sqrt(room / ((_arr(rth_wh) + _arr(rth_ha)) * r_hot))


def continuous_current(
    nominal_current: ArrayLike,
    resistance_25: ArrayLike,
    rth_wh: ArrayLike,
    rth_ha: ArrayLike,
    max_temperature: ArrayLike,
    ambient: ArrayLike,
    rated_ambient: float = T_REF,
) -> FloatArray:
    """The continuous current at ``ambient`` [A]: ``min(I_n, I_th(T_rated)) sqrt((T_max - T_amb) / (T_max - T_rated))``.

    The smaller of the printed nominal current ``I_n`` (rated at ``rated_ambient``) and the copper balance
    :func:`continuous_current_thermal`, scaled by the root of the room left (so never above ``I_th(T_amb)``,
    see the module docstring).  ``I_n`` NaN: ``I_th`` alone; thermal data missing: ``I_n`` scaled alone
    (NaN where ``T_max`` is missing too, except at the rated ambient, where it is ``I_n``).  0 where the ambient
    leaves no room.
    """
    i_n, t_max, ta = _arr(nominal_current), _arr(max_temperature), _arr(ambient)
    i_th = continuous_current_thermal(resistance_25, rth_wh, rth_ha, max_temperature, rated_ambient)
    base = np.fmin(i_n, i_th)  # NaN only where both are
    with np.errstate(all="ignore"):
        scale = np.sqrt(np.maximum(t_max - ta, 0.0) / (t_max - rated_ambient))
        scale = np.where(ta == rated_ambient, 1.0, np.where(t_max > rated_ambient, scale, 0.0 * t_max))
        return base * scale


def continuous_torque(
    torque_constant: ArrayLike, continuous_current: ArrayLike, no_load_current: ArrayLike = 0.0
) -> FloatArray:
    """Continuous shaft torque ``k_t (I_cont - I_0)`` [N m] (maxon's nominal torque; ``I_0`` NaN -> 0)."""
    i0 = np.nan_to_num(_arr(no_load_current), nan=0.0)
    with np.errstate(all="ignore"):
        return _arr(torque_constant) * np.maximum(_arr(continuous_current) - i0, 0.0)


def rms_current(
    copper_loss: ArrayLike,
    resistance: ArrayLike,
    move_time: ArrayLike,
    dwell: ArrayLike = 0.0,
    holding_current: ArrayLike = 0.0,
) -> FloatArray:
    """RMS winding current over a move and a dwell [A].

    Parameters
    ----------
    copper_loss : float or array_like
        The move's ``int i^2 R dt`` [J] (``BangBangResult.copper_loss``) at ``resistance`` [ohm].
    move_time, dwell : float or array_like
        [s].
    holding_current : float or array_like
        Current during the dwell [A].
    """
    ih = _arr(holding_current)
    with np.errstate(all="ignore"):
        sq = (_arr(copper_loss) / _arr(resistance) + ih * ih * _arr(dwell)) / (_arr(move_time) + _arr(dwell))
        return np.sqrt(np.maximum(sq, 0.0))


def rms_torque(torque_constant: ArrayLike, rms_current_: ArrayLike) -> FloatArray:
    """Electromagnetic RMS torque ``k_t I_rms`` [N m]."""
    return _arr(torque_constant) * _arr(rms_current_)


def utilisation(value: ArrayLike, limit: ArrayLike) -> FloatArray:
    """``100 value / limit`` [%]: ``inf`` for a positive value on a zero limit, 0 for 0 / 0; NaN limit -> NaN."""
    v, lim = _arr(value), _arr(limit)
    with np.errstate(all="ignore"):
        out = 100.0 * v / lim
    return np.where((lim == 0.0) & (v == 0.0), 0.0, np.where(lim == 0.0, np.inf, out))


__all__ = [
    "ALPHA_CU", "BAD_INPUT", "MAX_RISE", "NO_CONVERGENCE", "ONE_NODE", "RIPPLE_UNCHECKED", "RUNAWAY", "T_REF",
    "CycleTemperature", "PeriodicRise", "continuous_current", "continuous_current_thermal", "continuous_torque",
    "cycle_temperature", "move_and_dwell", "periodic_rise", "resistance_at", "rms_current", "rms_torque",
    "utilisation"
]  # fmt: skip
