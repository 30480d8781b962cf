"""The time-optimal voltage-mode move of a DC motor with winding inductance (the paper's lossless model plus ``L``).

Pure: numpy only; SI arrays in and out, vectorised over candidates (no Python loop per candidate).

The model (derived in ``docs/inductance.md``)
---------------------------------------------
``L di/dt = u - R i - k_e w``, ``J dw/dt = k_t i``, ``dx/dt = w`` at the motor shaft (``J`` the rotor plus the
reflected load inertia), ``|u| <= k U_n``; rest to rest: ``i = w = x = 0`` at 0, ``i = w = 0``, ``x = D`` at ``T``.

The move: by Pontryagin the time-optimal voltage is bang-bang; the switching function is a combination of
``1, e^{lambda_1 t}, e^{lambda_2 t}`` (the system's modes), so with real eigenvalues it has at most two zeros:
``+U`` from rest, ``-U`` from ``t_1``, ``+U`` again from ``t_2`` to ``T``.  The last segment is needed (without it
``i`` and ``w`` cannot vanish together): it lasts about ``tau_e ln 2``, the time the braking current takes to
decay to zero under the reversed voltage.  As ``L -> 0`` it vanishes and ``t_1`` tends to the paper's reversal
instant (Eq. 21) continuously.  With complex eigenvalues (``4 tau_e > tau_m``, common: a light load on a motor of
large ``L / R``) the same two-switch move is solved, and its optimality is checked (:data:`UNDERDAMPED` where it
fails: the optimum then needs more reversals).

Integrating the equations over the move (``i = w = 0`` at both ends): ``k_e D = int u dt = U (T - 2 (t_2 - t_1))``,
so ``U`` follows from the switch instants, which the rest conditions fix alone (:mod:`._inductive_roots`).  The
supply energy ``int u i dt`` is all copper loss (nothing is stored at rest); on a sub-interval where ``i`` keeps its
sign, ``int i dt = (J / k_t) dw``, which splits it into the energy drawn and the energy returned.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from motorsel.core.moves import _inductive_roots as rt
from motorsel.core.moves import _inductive_segments as sg
from motorsel.core.numerics import FloatArray, arccosh_exp, ln_cosh_over_sq

BAD_INPUT = 1
NO_CONVERGENCE = 2
UNDERDAMPED = 4

REASON_TEXT: dict[int, str] = {
    BAD_INPUT: "non-physical input",
    NO_CONVERGENCE: "the inductive move solver did not converge",
    UNDERDAMPED: "underdamped winding (4 L/R > J R/k^2): the time-optimal move needs more than two voltage reversals",
}
_EPS = float(np.finfo(np.float64).eps)


@dataclass(frozen=True)
class InductiveResult:
    """The time-optimal voltage-mode move with winding inductance, per candidate (arrays of shape ``(n,)``; SI).

    Attributes
    ----------
    k : voltage scale (terminal voltage ``+-k U_n``).  voltage : [V] ``k U_n``.
    k_neglected : the voltage scale of the same move with ``L = 0`` (the paper's, Eq. 51).
    switch_time : [s] ``t_1``, the first reversal (``+`` to ``-``).  reverse_time : [s] ``t_2``, the second
        (``-`` to ``+``: the current is brought back to zero at rest).  stop_time : [s] ``T``.
    peak_current : [A] largest ``|i|`` (the current is continuous: there is no plug jump).
    peak_speed : [rad/s] largest motor speed (where the current crosses zero from + to -).
    energy_in : [J] net supply energy ``int u i dt`` (= ``copper_loss``); energy_drawn, energy_returned : [J] its
        positive part and the magnitude of its negative part.  copper_loss : [J] ``int R i^2 dt``.
    rms_current : [A] over the move.  electrical_time_constant : [s] ``L / R``.
    underdamped : complex eigenvalues (``4 L/R > J R / (k_e k_t)``), solved where ``reasons`` is 0.
    min_move_time : [s] the shortest move at ``k_max`` (0 where ``k_max`` is not given or the move is refused).
    reasons : int bits (:data:`REASON_TEXT`); ``feasible`` = no bit set.  Refused candidates carry zeros.
    """

    k: FloatArray
    voltage: FloatArray
    k_neglected: FloatArray
    switch_time: FloatArray
    reverse_time: FloatArray
    stop_time: FloatArray
    peak_current: FloatArray
    peak_speed: FloatArray
    energy_in: FloatArray
    energy_drawn: FloatArray
    energy_returned: FloatArray
    copper_loss: FloatArray
    rms_current: FloatArray
    electrical_time_constant: FloatArray
    underdamped: np.ndarray
    min_move_time: FloatArray
    reasons: np.ndarray

    @property
    def feasible(self) -> np.ndarray:
        return self.reasons == 0


def _paper(res: FloatArray, ke: FloatArray, kt: FloatArray, inertia: FloatArray, t: FloatArray) -> dict:
    """The move with ``L = 0`` at unit drive (``U = 1 V``): the paper's closed form (Eqs. 21, 51)."""
    lam = ke * kt / (res * inertia)  # 1 / tau_m
    a = rt.phi(lam, t)
    t1 = t - a
    w1 = -np.expm1(-lam * t1) / ke
    y = 0.5 * lam * t
    drawn = 2.0 * w1 * inertia / kt
    zero = np.zeros_like(t)
    return {"b": zero, "a": a, "per_volt": t * y * ln_cosh_over_sq(y), "peak_current": (1.0 + ke * w1) / res,
            "peak_speed": w1, "drawn": drawn, "returned": zero, "ok": np.isfinite(drawn)}  # fmt: skip


def _states(r: sg.Rates, t: FloatArray, b: FloatArray, a: FloatArray) -> dict:
    """Peak current, peak speed and the energies at unit drive, from the switch instants.

    Along a segment the current (``E q0 + S q1``) and the speed's deviation from the segment's steady speed are
    damped oscillations without offset.  Underdamped, both flip sign and shrink by ``q = e^{-alpha pi / omega}``
    every half period ``pi / omega``: the current's zeros (the speed's extremes, where the supply power changes
    sign) are ``z_0 + j pi / omega``, the speed's deviation there ``eps_0 (-q)^j``, and the current's extremes shrink
    the same way.  So the peaks are at the first zeros and extreme, and the energy booked between consecutive zeros
    is a geometric series, summed in closed form however many periods the segment holds (a long move's first
    segment: ``omega T`` up to ~1e5 on the bundled catalogue).  Overdamped: at most one zero and one extreme."""
    durations = (t - a, a - b, b)
    i0, w0 = np.zeros_like(t), np.zeros_like(t)
    peak_i, peak_w = np.zeros_like(t), np.zeros_like(t)
    drawn, returned = np.zeros_like(t), np.zeros_like(t)
    under = ~r.over
    half = np.where(under, np.pi / np.where(under, r.root, 1.0), np.inf)  # the zeros' spacing
    lq = np.where(under, r.alpha * np.where(under, half, 0.0), 0.0)  # -ln q
    q = np.exp(-lq)
    one_q2 = np.where(under, -np.expm1(-2.0 * lq), 1.0)  # 1 - q^2
    for sign, d in zip((1.0, -1.0, 1.0), durations, strict=True):
        q0, q1 = sg.current_coeffs(r, sign, i0, w0)
        z0 = sg.zeros(r, q0, q1, d, 1)[0]  # the current's first zero (d: none)
        x0 = sg.zeros(r, q1 - r.alpha * q0, r.gamma2 * q0 - r.alpha * q1, d, 1)[0]  # its first extreme
        z1 = np.minimum(z0 + half, d)
        e, s = sg.es(r, np.stack([z0, z1, x0, d]))
        eps0 = w0 - sign / r.ke
        cur = e * i0 + s * q1  # q1 = -alpha i0 - (k_e / L) eps0
        spd = e * eps0 + s * (r.kt_j * i0 + r.alpha * eps0) + sign / r.ke
        wz0, wz1, ix, i1, w1 = spd[0], spd[1], cur[2], cur[3], spd[3]
        peak_i = np.maximum(peak_i, np.maximum(np.abs(ix), np.abs(i1)))
        peak_w = np.maximum(peak_w, np.maximum(np.maximum(wz0, wz1), w1))
        # the zeros in (0, d): z_0 + j pi / omega, j < nz; the speed's deviation at the last, eps_z (-q)^(nz - 1)
        has = z0 < d
        nz = np.where(has, 1.0 + np.floor(np.where(under & has, (d - z0) / half, 0.0)), 0.0)
        eps_z = wz0 - sign / r.ke
        odd = np.mod(np.maximum(nz - 1.0, 0.0), 2.0) == 1.0
        w_last = sign / r.ke + eps_z * np.where(odd, -1.0, 1.0) * np.exp(-lq * np.maximum(nz - 1.0, 0.0))
        first = sign * np.where(has, wz0 - w0, w1 - w0)
        last = np.where(has, sign * (w1 - w_last), 0.0)
        # between consecutive zeros (j = 0 .. nz - 2): sign (eps_(j+1) - eps_j) = c (-1)^j q^j
        c = -sign * eps_z * (1.0 + q)
        k = np.maximum(nz - 1.0, 0.0)
        n_even, n_odd = np.ceil(0.5 * k), np.floor(0.5 * k)
        s_even = np.where(n_even > 0.0, -np.expm1(-2.0 * lq * n_even) / one_q2, 0.0)
        s_odd = np.where(n_odd > 0.0, q * -np.expm1(-2.0 * lq * n_odd) / one_q2, 0.0)
        up = np.where(c > 0.0, c * s_even, -c * s_odd)
        down = np.where(c > 0.0, c * s_odd, -c * s_even)
        drawn += (np.maximum(first, 0.0) + np.maximum(last, 0.0) + up) / r.kt_j
        returned += (np.maximum(-first, 0.0) + np.maximum(-last, 0.0) + down) / r.kt_j
        i0, w0 = i1, w1
    return {"peak_current": peak_i, "peak_speed": peak_w, "drawn": drawn, "returned": returned,
            "end_current": i0, "end_speed": w0}  # fmt: skip


def _unit_move(res: FloatArray, ind: FloatArray, ke: FloatArray, kt: FloatArray, inertia: FloatArray,
               t: FloatArray) -> dict:  # fmt: skip
    """Every candidate's move at unit drive: ``b``, ``a``, ``k_e x(T) / U`` (``per_volt``), peaks, energies, ``ok``
    (solved and verified) and ``under`` (complex eigenvalues)."""
    n = t.size
    out = {key: np.zeros(n) for key in ("b", "a", "per_volt", "peak_current", "peak_speed", "drawn", "returned")}
    out["ok"] = np.zeros(n, dtype=bool)
    out["unverified"] = np.zeros(n, dtype=bool)
    zero_l = ind == 0.0
    with np.errstate(all="ignore"):
        if zero_l.any():
            z = np.flatnonzero(zero_l)
            for key, val in _paper(res[z], ke[z], kt[z], inertia[z], t[z]).items():
                out[key][z] = val
        r_all = sg.rates(res, np.where(zero_l, 1.0, ind), ke, kt, inertia)
        out["under"] = ~zero_l & ~r_all.over
        for is_under in (False, True):
            g = np.flatnonzero(out["under"] if is_under else ~zero_l & r_all.over)
            if g.size == 0:
                continue
            r, tg = r_all.take(g), t[g]
            if is_under:
                b, a, ok = rt.underdamped(res[g], ind[g], ke[g], kt[g], inertia[g], tg)
                verified = rt.pontryagin_ok(r, tg, b, a)
                out["unverified"][g] = ok & ~verified
                ok &= verified
                per_volt = tg - 2.0 * (a - b)
            else:
                b, a, ok = rt.overdamped(r, tg)
                per_volt = rt.distance_per_volt_over(r, tg, b)
            st = _states(r, tg, b, a)
            # the rest conditions at T, recomputed from the closed-form segments: a check of the roots
            i_ref = np.maximum(st["peak_current"], 1e-300)
            w_ref = np.maximum(st["peak_speed"], 1e-300)
            # (the segments carry the speed as a deviation from u / k_e: digits lost as T / tau_m -> 0)
            tol = 1e-9 + 1e3 * _EPS / np.minimum(tg * ke[g] * kt[g] / (res[g] * inertia[g]), 1.0)
            ok &= (np.abs(st["end_current"]) <= tol * i_ref) & (np.abs(st["end_speed"]) <= tol * w_ref)
            ok &= per_volt > 0.0
            for key, val in (("b", b), ("a", a), ("per_volt", per_volt), ("ok", ok)):
                out[key][g] = val
            for key in ("peak_current", "peak_speed", "drawn", "returned"):
                out[key][g] = st[key]
    return out


def _inputs(*xs: ArrayLike) -> tuple[int, list[FloatArray]]:
    arrs = [np.asarray(x, dtype=np.float64) for x in xs]
    shape = np.broadcast_shapes(*(a.shape for a in arrs))
    n = int(np.prod(shape)) if shape else 1
    return n, [a.reshape(n).copy() if a.shape == shape else np.broadcast_to(a, shape).reshape(n).copy() for a in arrs]


def _valid(res, ind, ke, kt, inertia, dist, t, v_n) -> np.ndarray:
    ok = np.ones(res.shape, dtype=bool)
    for x in (res, ke, kt, inertia, dist, t, v_n):
        ok &= np.isfinite(x) & (x > 0.0)
    return ok & np.isfinite(ind) & (ind >= 0.0)


def solve(
    motor_R: ArrayLike,
    motor_L: ArrayLike,
    k_t: ArrayLike,
    J_total: ArrayLike,
    distance_motor: ArrayLike,
    move_time: ArrayLike,
    voltage_nominal: ArrayLike,
    k_max: ArrayLike | None = None,
    k_e: ArrayLike | None = None,
) -> InductiveResult:
    """Solve the time-optimal voltage-mode move with winding inductance for every candidate.

    Parameters
    ----------
    motor_R : [Ohm] terminal resistance ``R`` (> 0).
    motor_L : [H] terminal inductance ``L`` (>= 0; 0 gives the paper's move).
    k_t : [N m / A] torque constant.
    J_total : [kg m^2] inertia at the motor shaft: rotor plus the load reflected through the gear.
    distance_motor : [rad] the move's distance at the motor shaft (load distance times the gear ratio).
    move_time : [s] ``T_s``.
    voltage_nominal : [V] ``U_n`` (the result's ``k`` is the terminal voltage over ``U_n``).
    k_max : optional, the largest voltage scale of the drive: ``min_move_time`` is the shortest move at it.
    k_e : [V s / rad] optional back-emf constant (default ``k_t``, the paper's ``k_t = k_e``).

    Returns
    -------
    InductiveResult
        Arrays of the broadcast shape of the inputs, flattened to ``(n,)``.
    """
    ke_in = k_t if k_e is None else k_e
    n, (res, ind, kt, inertia, dist, t, v_n, ke, kmax) = _inputs(
        motor_R, motor_L, k_t, J_total, distance_motor, move_time, voltage_nominal, ke_in,
        np.nan if k_max is None else k_max)  # fmt: skip
    ok = _valid(res, ind, ke, kt, inertia, dist, t, v_n)
    reasons = np.where(ok, 0, BAD_INPUT).astype(np.int64)
    out = {key: np.zeros(n) for key in InductiveResult.__dataclass_fields__ if key not in ("underdamped", "reasons")}
    under = np.zeros(n, dtype=bool)
    g = np.flatnonzero(ok)
    with np.errstate(all="ignore"):
        if g.size:
            mv = _unit_move(res[g], ind[g], ke[g], kt[g], inertia[g], t[g])
            paper = _paper(res[g], ke[g], kt[g], inertia[g], t[g])
            u = ke[g] * dist[g] / mv["per_volt"]  # k_e D = U (T - 2 (t2 - t1))
            vals = {
                "k": u / v_n[g],
                "voltage": u,
                "k_neglected": ke[g] * dist[g] / (paper["per_volt"] * v_n[g]),
                "switch_time": t[g] - mv["a"],
                "reverse_time": t[g] - mv["b"],
                "stop_time": t[g],
                "peak_current": u * mv["peak_current"],
                "peak_speed": u * mv["peak_speed"],
                "energy_in": u * u * (mv["drawn"] - mv["returned"]),
                "energy_drawn": u * u * mv["drawn"],
                "energy_returned": u * u * mv["returned"],
                "copper_loss": u * u * (mv["drawn"] - mv["returned"]),
                "electrical_time_constant": ind[g] / res[g],
            }
            vals["rms_current"] = np.sqrt(np.maximum(vals["copper_loss"], 0.0) / (res[g] * t[g]))
            fine = mv["ok"] & np.all([np.isfinite(v) for v in vals.values()], axis=0)
            reasons[g] |= np.where(mv["unverified"], UNDERDAMPED, np.where(fine, 0, NO_CONVERGENCE))
            under[g] = mv["under"]
            good = fine & ~mv["unverified"]
            for key, val in vals.items():
                out[key][g] = np.where(good, val, 0.0)
    if k_max is not None:
        out["min_move_time"] = min_move_time(res, ind, kt, inertia, dist, v_n, kmax, ke, feasible=reasons == 0)
    return InductiveResult(underdamped=under, reasons=reasons, **out)


def min_move_time(
    motor_R: ArrayLike,
    motor_L: ArrayLike,
    k_t: ArrayLike,
    J_total: ArrayLike,
    distance_motor: ArrayLike,
    voltage_nominal: ArrayLike,
    k: ArrayLike,
    k_e: ArrayLike | None = None,
    feasible: np.ndarray | None = None,
    rtol: float = 1e-12,
) -> FloatArray:
    """The shortest move time at voltage scale ``k`` (the inverse of :func:`solve`), by the Illinois method in
    ``ln T`` between the paper's time (``L = 0``, Eq. 52: a lower bound) and a doubled upper bound.

    Parameters as for :func:`solve`; ``k`` the voltage scale; ``feasible`` optional mask (False: 0 returned).

    Returns
    -------
    ndarray
        [s] shape ``(n,)``; 0 where the input is refused or the solver fails.
    """
    ke_in = k_t if k_e is None else k_e
    n, (res, ind, kt, inertia, dist, v_n, kk, ke) = _inputs(motor_R, motor_L, k_t, J_total, distance_motor,
                                                           voltage_nominal, k, ke_in)  # fmt: skip
    ok = _valid(res, ind, ke, kt, inertia, dist, np.ones(n), v_n) & np.isfinite(kk) & (kk > 0.0)
    if feasible is not None:
        ok &= np.broadcast_to(feasible, (n,))
    out = np.zeros(n)
    g = np.flatnonzero(ok)
    if g.size == 0:
        return out
    res, ind, kt, inertia, dist, v_n, kk, ke = (x[g] for x in (res, ind, kt, inertia, dist, v_n, kk, ke))

    def f(t: FloatArray, idx: np.ndarray) -> tuple[FloatArray, np.ndarray]:
        """``ln(k(T) / k)`` (decreasing in ``T``) and whether the solve succeeded."""
        mv = _unit_move(res[idx], ind[idx], ke[idx], kt[idx], inertia[idx], t)
        with np.errstate(all="ignore"):
            val = np.log(ke[idx] * dist[idx] / (mv["per_volt"] * v_n[idx] * kk[idx]))
        return val, mv["ok"] & np.isfinite(val)

    with np.errstate(all="ignore"):
        tau_m = res * inertia / (ke * kt)
        t_lo = 2.0 * tau_m * arccosh_exp(0.5 * dist * ke / (tau_m * kk * v_n))  # L = 0: k(T_lo) >= k
        t_hi = t_lo * (1.0 + 1e-9) + 2.0 * ind / res
    every = np.arange(g.size)
    f_lo, good = f(t_lo, every)
    f_hi, good_hi = f(t_hi, every)
    good &= good_hi
    for _ in range(60):  # widen until k(T_hi) <= k
        low = good & (f_hi > 0.0)
        if not low.any():
            break
        i = np.flatnonzero(low)
        t_lo[i], f_lo[i] = t_hi[i], f_hi[i]
        t_hi[i] = 2.0 * t_hi[i]
        f_hi[i], gi = f(t_hi[i], i)
        good[i] &= gi
    good &= f_hi <= 0.0
    x_lo, x_hi = np.log(t_lo), np.log(t_hi)
    side = np.zeros(g.size, dtype=np.int64)
    at_lo = f_lo <= 0.0  # L = 0 (or rounding): the paper's time is the root
    done = ~good | at_lo | (f_hi == 0.0)
    x = np.where(at_lo, x_lo, x_hi)
    for _ in range(200):
        act = np.flatnonzero(~done)
        if act.size == 0:
            break
        fl, fh = f_lo[act], f_hi[act]
        xm = (x_lo[act] * fh - x_hi[act] * fl) / (fh - fl)
        xm = np.where(np.isfinite(xm) & (xm > x_lo[act]) & (xm < x_hi[act]), xm, 0.5 * (x_lo[act] + x_hi[act]))
        fm, gm = f(np.exp(xm), act)
        good[act] &= gm
        left = fm > 0.0  # the root lies above xm
        x_lo[act] = np.where(left, xm, x_lo[act])
        f_lo[act] = np.where(left, fm, np.where(side[act] == -1, 0.5 * f_lo[act], f_lo[act]))
        x_hi[act] = np.where(left, x_hi[act], xm)
        f_hi[act] = np.where(left, np.where(side[act] == 1, 0.5 * f_hi[act], f_hi[act]), fm)
        side[act] = np.where(left, 1, -1)
        x[act] = xm
        done[act] |= (x_hi[act] - x_lo[act] <= rtol) | (fm == 0.0) | ~gm
    out[g] = np.where(good & done, np.exp(x), 0.0)
    return out


def trajectory(motor_R: float, motor_L: float, k_t: float, J_total: float, voltage: float, switch_time: float,
               reverse_time: float, times: ArrayLike, k_e: float | None = None) -> dict[str, FloatArray]:  # fmt: skip
    """One candidate's move (the ``voltage`` and switch instants of :func:`solve`) sampled at ``times`` [s].

    Closed form per segment (``+U`` up to ``t_1``, ``-U`` up to ``t_2``, ``+U`` after): the current and speed from
    the segment's state transition, the position from the circuit equation integrated once,
    ``k_e (x - x_0) = u tau - R (J / k_t)(w - w_0) - L (i - i_0)`` (``int i dt = (J / k_t) dw``).

    Returns
    -------
    dict
        ``current`` [A], ``speed`` [rad/s] (motor shaft), ``position`` [rad] (motor shaft), ``voltage`` [V] (the
        terminal voltage), arrays shaped like ``times``.
    """
    ke = k_t if k_e is None else k_e
    t = np.asarray(times, dtype=np.float64)
    r = sg.rates(*(np.array([x], dtype=np.float64) for x in (motor_R, motor_L, ke, k_t, J_total)))
    out = {key: np.zeros(t.shape) for key in ("current", "speed", "position", "voltage")}
    i0, w0, x0 = np.zeros(1), np.zeros(1), np.zeros(1)
    starts = (0.0, switch_time, reverse_time)
    ends = (switch_time, reverse_time, np.inf)
    with np.errstate(all="ignore"):
        for sign, ta, tb in zip((1.0, -1.0, 1.0), starts, ends, strict=True):
            inside = (t >= ta) & (t < tb) if tb < np.inf else t >= ta
            tau = np.maximum(t[inside] - ta, 0.0)
            i, w = sg.step(r, sign, i0, w0, tau)
            x = x0 + (sign * tau - motor_R * J_total / k_t * (w - w0) - motor_L * (i - i0)) / ke
            for key, val in (("current", i), ("speed", w), ("position", x)):
                out[key][inside] = voltage * val
            out["voltage"][inside] = sign * voltage
            if tb < np.inf:
                d = np.array([tb - ta])
                i1, w1 = sg.step(r, sign, i0, w0, d)
                x0 = x0 + (sign * d - motor_R * J_total / k_t * (w1 - w0) - motor_L * (i1 - i0)) / ke
                i0, w0 = i1, w1
    return out


__all__ = ["BAD_INPUT", "NO_CONVERGENCE", "REASON_TEXT", "UNDERDAMPED", "InductiveResult", "min_move_time", "solve",
           "trajectory"]
