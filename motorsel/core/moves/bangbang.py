"""The time-optimal (bang-bang) move of a linear DC motor through a lossy chain against a load.

Pure: numpy only; SI arrays in and out, vectorised over candidates (no Python loop per candidate).

The model (derived in ``docs/axes.md``)
---------------------------------------
Motor (:class:`~motorsel.core.motor.LinearMotor`): terminal voltage ``U = +-k V_n``, current
``i = (U - k_e w) / R``, torque ``k_t i``, rotor inertia ``J_0``, Coulomb friction ``T_f`` (``k_t I_0``).
Chain (:class:`~motorsel.core.transmission.Chain`): stages ``j = 1..S`` of ratio ``n_j``, efficiencies
``e_f,j`` / ``e_b,j``; shaft ``j`` (the output of stage ``j``) carries inertia ``J_j``, a constant load
``L_j`` against the motion and viscous damping ``c_j``.  With ``N_j = n_1 ... n_j`` and the motor speed
``w >= 0``, the torque stage ``j`` delivers at its output is ``N_j D_j`` with

    D_S = (J_S a + c_S w) / N_S^2 + L_S / N_S,
    D_j = (J_j a + c_j w) / N_j^2 + L_j / N_j + g_{j+1} D_{j+1},
    k_t i = J_0 a + T_f + g_1 D_1,

``a = dw/dt`` and ``g_j = 1 / e_f,j`` where ``D_j >= 0`` (power flows motor -> load), ``g_j = e_b,j`` where
``D_j < 0`` (the load drives the stage).  In a fixed regime this is ``dw/dt = alpha - beta w`` with
``alpha = (s k Q - L_eff) / J_eff``, ``beta = (Q / N_inf + C_eff) / J_eff`` where ``J_eff = J_0 + g_1 dJ_1``
etc. are the reflected inertia, load and damping with each stage's efficiency applied to everything
downstream of it.  Along a segment ``D_j = p_j + q_j w`` is affine, so the speed at which stage ``j``'s
transmitted torque changes sign is ``w* = -p_j / q_j``; at that speed ``D_j = 0`` makes both of the stage's
laws give the same equations, so the switch speed and the sign of ``D_j`` on either side do not depend on
which regime is assumed (when every regime's effective inertia is positive: always for ``e_b > 0``).

The move: ``+k V_n`` from rest until the switch at speed ``w_s`` (the peak speed), then ``-k V_n`` until
rest.  Both phases are monotone in speed, so each is tabulated over speed once per ``k``
(:mod:`motorsel.core.moves._phase`); the distance ``X(w_s)`` is convex and increasing, solved by
safeguarded Newton; the move time ``T(k)`` falls with ``k`` and is solved by the Illinois method in
``ln(k - k_min)``, where ``k_min = |T_f + h_0| / Q`` is the least voltage scale that can start (``h_0 > 0``)
or stop (``h_0 < 0``, an overhauling load) the axis, ``h_0`` the reflected constant load at rest.

Reason bits (``reasons``): :data:`LOAD` (``k_min >= k_max``: the load needs more than the motor delivers at
the voltage limit), :data:`HOLD` (holding at rest after the move needs more than the stall torque at
``k_max``), :data:`JAM` (a self-locking stage would be overrun with a non-positive effective inertia: the
rigid Coulomb model has no unique motion, the axis jams), :data:`SEGMENTS`, :data:`NO_CONVERGENCE`,
:data:`BAD_INPUT`.  Outputs are finite always; candidates with JAM or BAD_INPUT carry zeros.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from motorsel.core.load import holding_stage_torque, holding_torque
from motorsel.core.motor import LinearMotor
from motorsel.core.moves import _distinct, _root
from motorsel.core.moves import _phase as ph
from motorsel.core.moves._root import BAD_INPUT, CLAMP, HOLD, JAM, LOAD, NO_CONVERGENCE, SEGMENTS
from motorsel.core.moves._stage import stage_square_to
from motorsel.core.numerics import FloatArray
from motorsel.core.transmission import Chain

REASON_TEXT: dict[int, str] = {
    LOAD: "the load needs more torque than the motor delivers at the voltage limit",
    HOLD: "holding the load at rest needs more than the stall torque at the voltage limit",
    JAM: "a self-locking stage would be overrun: the axis jams",
    SEGMENTS: "more power-flow regime switches than the solver supports",
    NO_CONVERGENCE: "the move solver did not converge",
    BAD_INPUT: "non-physical input",
    CLAMP: "the drive's current limit cannot make the move in the time at any voltage",
}

USE_FIXED = True
"""Solve along fixed regime sequences first (:mod:`._fixed`); False: the general iteration alone (the
baseline of ``benchmarks/bench_axes_engine.py``, same results to the rounding)."""
_SCALARS = ("k", "switch_time", "stop_time", "peak_speed", "peak_current", "energy_in", "copper_loss")
"""The outputs that must be finite for a move to count (else NO_CONVERGENCE; segment tables may hold inf)."""
_TABLES = ("accel_speed", "accel_time", "accel_current", "brake_speed", "brake_time", "brake_current", "accel_alpha",
           "accel_beta", "accel_inertia", "brake_alpha", "brake_beta", "brake_inertia")  # fmt: skip
"""The regime-segment tables (empty with ``tables=False``)."""
_BLOCK = 16384  # candidates solved together (bounded memory; 4096 measured slower: per-call overhead)


@dataclass(frozen=True)
class BangBangResult:
    """The loaded time-optimal move of each candidate (arrays of shape ``(n,)`` unless noted; SI).

    Attributes
    ----------
    k : voltage scale (terminal voltage ``k V_n``).
    k_min : least voltage scale that moves the axis at all (start and stop).
    switch_time : [s] instant of the voltage reversal.  stop_time : [s] time to rest (= ``move_time``).
    peak_speed : [rad/s] motor speed at the switch.  peak_current : [A] largest ``|i|``, just after it.
    energy_in : [J] net supply energy ``int U i dt``; energy_drawn, energy_returned : [J] its positive part
        and the magnitude of its negative part (``energy_in = energy_drawn - energy_returned``).
    copper_loss : [J] ``int i^2 R dt``.
    holding_torque : [N m] motor torque to hold at rest after the move; holding_current : [A].
    peak_stage_torque : (S, n) [N m or N] largest ``|torque|`` each stage delivers at its output.
    stage_torque_square : (S, n) ``int T_j^2 dt`` over the move of the torque each stage delivers at its output
        (row 0: a gearhead's output torque; its RMS over a cycle with it).
    holding_stage_torque : (S, n) [N m or N] the torque each stage transmits at rest holding the load after the
        move (:func:`motorsel.core.load.holding_stage_torque`).
    accel_speed, accel_time, accel_current : (M1 + 1, n) regime-segment boundaries of the accelerating
        phase (speed [rad/s], time [s], current [A]), from rest to the switch; unused rows repeat the switch.
    brake_speed, brake_time, brake_current : (M2 + 1, n) the same for the braking phase, from the switch to
        rest.
    accel_alpha, accel_beta, accel_inertia : (M1, n) each accelerating segment's ``dw/dt = alpha - beta w``
        (``alpha`` [rad/s^2], ``beta`` [1/s]) and its effective inertia at the motor shaft ``J_eff`` [kg m^2]
        (``k_t i = J_eff dw/dt + L_eff + C_eff w``); segment ``m`` runs from boundary ``m`` to ``m + 1``.
    brake_alpha, brake_beta, brake_inertia : (M2, n) the same for the braking segments, in time order.
    clamped_time : [s] time spent at the servo drive's current limit (0 for the voltage drive).
    line_current, emf_slope, current_limit : the current law: ``i = clip(s line_current - emf_slope w,
        -current_limit, current_limit)`` ([A], [A s/rad], [A]; ``s = +1`` accelerating, ``-1`` braking;
        ``current_limit`` inf for the voltage drive).
    clamp_floor : [s] the move time at the current limit throughout, which no voltage goes below (``CLAMP``
        where it exceeds ``T_s``), where the limit binds in the move; 0 elsewhere and for the voltage drive.
    reasons : int bits (:data:`REASON_TEXT`); ``feasible`` = no bit set.
    """

    k: FloatArray
    k_min: FloatArray
    switch_time: FloatArray
    stop_time: FloatArray
    peak_speed: FloatArray
    peak_current: FloatArray
    energy_in: FloatArray
    energy_drawn: FloatArray
    energy_returned: FloatArray
    copper_loss: FloatArray
    holding_torque: FloatArray
    holding_current: FloatArray
    peak_stage_torque: FloatArray
    stage_torque_square: FloatArray
    holding_stage_torque: FloatArray
    accel_speed: FloatArray
    accel_time: FloatArray
    accel_current: FloatArray
    brake_speed: FloatArray
    brake_time: FloatArray
    brake_current: FloatArray
    accel_alpha: FloatArray
    accel_beta: FloatArray
    accel_inertia: FloatArray
    brake_alpha: FloatArray
    brake_beta: FloatArray
    brake_inertia: FloatArray
    clamped_time: FloatArray
    clamp_floor: FloatArray
    line_current: FloatArray
    emf_slope: FloatArray
    current_limit: FloatArray
    reasons: np.ndarray

    @property
    def feasible(self) -> np.ndarray:
        return self.reasons == 0


def _reflect(motor: LinearMotor, chain: Chain, n: int) -> ph.Reflected:
    st = chain.stages
    b = (st, n)

    def c2(a: FloatArray) -> FloatArray:
        return np.broadcast_to(np.asarray(a, dtype=np.float64).reshape(st, -1), b)

    nn = np.cumprod(c2(chain.ratio), axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return ph.Reflected(
            jr=c2(chain.inertia) / (nn * nn),
            lr=c2(chain.torque) / nn,
            cr=c2(chain.viscous) / (nn * nn),
            gf=1.0 / c2(chain.efficiency),
            gb=c2(chain.back_efficiency).copy(),
            nn=nn,
            j0=np.broadcast_to(motor.inertia, (n,)).astype(np.float64),
            friction=np.broadcast_to(motor.friction, (n,)).astype(np.float64),
            stall=np.broadcast_to(motor.stall_torque, (n,)).astype(np.float64),
            damping=np.broadcast_to(motor.damping, (n,)).astype(np.float64),
        )


def _bcast(n: int, *xs: ArrayLike) -> list[FloatArray]:
    return [np.broadcast_to(np.asarray(x, dtype=np.float64), (n,)).copy() for x in xs]


def solve(
    motor: LinearMotor,
    chain: Chain,
    distance: ArrayLike,
    move_time: ArrayLike,
    k_max: ArrayLike = 1.0,
    hold: ArrayLike = 0.0,
    static_friction: ArrayLike = 0.0,
    current_max: ArrayLike | None = None,
    stage_squares: bool = True,
    tables: bool = True,
    floor: bool = True,
) -> BangBangResult:
    """Solve the loaded bang-bang move of every candidate.

    Parameters
    ----------
    motor : LinearMotor
        Per candidate, shape ``(n,)`` (or broadcastable).
    chain : Chain
        Per candidate, shape ``(S, n)``; the load is on its last shaft.
    distance : float or array_like
        Move distance at the load [m for a linear last stage, rad for a rotary one] (> 0).
    move_time : float or array_like
        ``T_s`` [s] (> 0).
    k_max : float or array_like, optional
        Largest voltage scale the drive can apply (for the LOAD and HOLD bits only: ``k`` itself is not
        limited; compare it with ``k_max`` for the voltage limit).
    hold, static_friction : float or array_like, optional
        The load's static force at rest after the move and the friction available to resist it, at the load
        (:class:`~motorsel.core.load.LoadForces` ``hold`` / ``static_friction``).
    current_max : float or array_like, optional
        The servo drive's current limit [A] (``|i| <= I_max``; ``inf`` or ``None``: the paper's voltage drive).
        The move is then the time-optimal move under both limits: at the current limit (constant motor torque
        ``k_t I_max``) wherever the voltage line would exceed it, along the voltage line ``+-k V_n`` elsewhere;
        ``k`` is the least voltage scale that makes the move in ``T_s`` with that current limit.  :data:`CLAMP`
        where no voltage does (or where the limit cannot start, stop or hold the load).
    stage_squares : bool, optional
        Compute ``stage_torque_square`` (about 10 % of a solve); False leaves it 0 (a search that only needs
        ``k`` or the copper loss).
    tables : bool, optional
        Compute the regime-segment tables (``accel_*``, ``brake_*``: what the trajectory of one candidate is
        drawn from); False leaves them empty, of shape ``(0, n)`` (the engine's checks, which read only the
        scalars and the stage torques).
    floor : bool, optional
        Compute ``clamp_floor`` (the servo drive's move at its current limit throughout: a few more solves of
        the candidates the limit binds); False leaves it 0 (a search that only needs ``k`` or the copper loss;
        no reason bit depends on it).

    Returns
    -------
    BangBangResult
        Each output of shape ``(n,)`` (segment tables ``(M, n)``), ``n`` the inputs' broadcast size.  Each
        distinct candidate is solved once (:mod:`._distinct`).
    """
    i_max_in = np.inf if current_max is None else current_max
    shape = np.broadcast_shapes(
        *(np.shape(a) for a in (motor.stall_torque, distance, move_time, k_max, hold, static_friction, i_max_in)),
        chain.ratio.shape[1:],
    )
    n = int(np.prod(shape)) if shape else 1
    st, c, m = chain.stages, chain, motor
    flat = [np.broadcast_to(np.asarray(a, dtype=np.float64), shape).reshape(n) for a in (
        m.stall_torque, m.no_load_speed, m.resistance, m.nominal_voltage, m.inertia, m.friction,
        distance, move_time, k_max, hold, static_friction, i_max_in)]  # fmt: skip
    rows = [np.broadcast_to(np.asarray(a, dtype=np.float64).reshape(st, -1), (st, n))
            for a in (c.ratio, c.efficiency, c.back_efficiency, c.inertia, c.torque, c.viscous)]  # fmt: skip
    d = _distinct.distinct([*flat, *(row[j] for row in rows for j in range(st))], n)
    if d is None:
        return _solve(motor, chain, distance, move_time, k_max, hold, static_friction, i_max_in, stage_squares, n,
                      tables, floor)  # fmt: skip
    first, inverse = d
    f = [a[first] for a in flat]
    sub = _solve(LinearMotor(*f[:6]), Chain(*(row[:, first] for row in rows)), *f[6:], stage_squares, first.size,
                 tables, floor)  # fmt: skip
    return BangBangResult(**{k: v[..., inverse] for k, v in sub.__dict__.items()})


def _solve(motor: LinearMotor, chain: Chain, distance: ArrayLike, move_time: ArrayLike, k_max: ArrayLike,
           hold: ArrayLike, static_friction: ArrayLike, i_max_in: ArrayLike, stage_squares: bool,
           n: int, tables: bool = True, with_floor: bool = True) -> BangBangResult:  # fmt: skip
    """:func:`solve` of all ``n`` candidates (``current_max`` as ``i_max_in``: inf for none)."""
    r = _reflect(motor, chain, n)
    dist, ts, kmax, hld, sfr, i_max = _bcast(n, distance, move_time, k_max, hold, static_friction, i_max_in)
    nn_last = r.nn[-1]
    x_motor = dist * nn_last
    ok = np.isfinite(x_motor) & (x_motor > 0.0) & np.isfinite(ts) & (ts > 0.0)
    for a in (r.j0, r.stall, r.damping):
        ok &= np.isfinite(a) & (a > 0.0)
    ok &= np.isfinite(r.friction) & (r.friction >= 0.0)
    for a in (r.jr, r.cr, r.gf):
        ok &= np.all(np.isfinite(a) & (a >= 0.0), axis=0)
    ok &= np.all(np.isfinite(r.lr) & np.isfinite(r.gb) & (r.gf >= 1.0) & (r.gb <= 1.0), axis=0)
    ok &= ~np.isnan(i_max) & (i_max > 0.0)
    reasons = np.where(ok, 0, BAD_INPUT).astype(np.int64)
    v_all, r_all = _bcast(n, motor.nominal_voltage, motor.resistance)
    kt = np.broadcast_to(motor.torque_constant, (n,))
    servo = np.isfinite(i_max)
    weak = np.zeros(n, dtype=bool)
    if servo.any():
        r.clamp = np.where(servo, kt * i_max, np.inf)
        # a limit that cannot start, stop or hold the load (the static load at rest, the holding force)
        with np.errstate(invalid="ignore"):
            weak = servo & ok & (np.abs(r.friction + ph.static_load(r)) >= r.clamp)
        reasons |= np.where(weak, CLAMP, 0)
    idx = np.flatnonzero(ok & ((reasons & CLAMP) == 0))
    k_min = np.zeros(n)
    floor = np.zeros(n)
    parts: list[dict] = []
    where: list[np.ndarray] = []
    # an extreme input (a move of days over nanometres) can overflow a segment's numbers: no warning, the move
    # is rejected below (NO_CONVERGENCE) where its outputs are not finite
    with np.errstate(all="ignore"):
        for b0 in range(0, max(idx.size, 1), _BLOCK):  # blocks that stay in the cache
            ib = idx[b0 : b0 + _BLOCK]
            rs = ph.tabulate(r.take(ib))
            k_min_s = np.abs(rs.friction + ph.static_load(rs)) / rs.stall
            k_min[ib] = k_min_s
            groups = (
                _root.solve_block(rs, x_motor[ib], ts[ib], k_min_s)
                if USE_FIXED
                else _root.general_block(rs, x_motor[ib], ts[ib], k_min_s)
            )
            if not groups and ib.size == 0:  # nothing to solve (every candidate refused): the empty tables
                z0 = np.zeros(0)
                groups = [(ib, z0, _root.evaluate(rs, z0, z0, z0), np.zeros(0, dtype=np.int64), None)]
            for gi, k_g, ev, fl, known in groups:
                jb = ib[gi]
                part = _finish(rs.take(gi), v_all[jb], r_all[jb], k_g, ev, None if rs.clamp is None else i_max[jb],
                               stage_squares, tables)  # fmt: skip
                reasons[jb] |= fl | part.pop("flags")
                if rs.clamp is not None and with_floor and known is not None:  # (found out of reach)
                    floor[jb] = known
                elif rs.clamp is not None and with_floor:  # where the limit binds (elsewhere it lies below T_s)
                    near = np.flatnonzero((part["clamped_time"] > 0.0) | ((reasons[jb] & CLAMP) != 0))
                    if near.size:
                        floor[jb[near]] = _root.clamp_floor(rs.take(gi[near]), x_motor[jb[near]], k_min_s[gi[near]],
                                                            part["peak_speed"][near])
                parts.append(part)
                where.append(jb)
    out = _join(parts)
    idx = np.concatenate(where) if where else idx
    reasons |= np.where(ok & (k_min >= kmax), LOAD, 0)
    eb_prod = np.prod(np.maximum(r.gb, 0.0), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        th = holding_torque(hld, sfr, nn_last, eb_prod, r.friction)
    th = np.where(ok & np.isfinite(th), th, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        hold_st = holding_stage_torque(hld, sfr, r.nn, r.gb)
    hold_st = np.where(ok & np.isfinite(hold_st), hold_st, 0.0)
    reasons |= np.where(ok & (th > kmax * r.stall * (1.0 + 1e-12)), HOLD, 0)
    if r.clamp is not None:
        reasons |= np.where(ok & (th > r.clamp * (1.0 + 1e-12)), CLAMP, 0)
    zero = (reasons & (JAM | BAD_INPUT)) != 0
    zero |= weak
    full: dict[str, FloatArray] = {}
    lost = np.zeros(n, dtype=bool)  # a move whose numbers overflowed (an extreme input): rejected, not zeroed
    for key, val in out.items():
        arr = np.zeros((*val.shape[:-1], n))
        arr[..., idx] = val
        arr[..., zero] = 0.0
        fin = np.isfinite(arr)
        if key in _SCALARS:
            lost |= ~fin
        full[key] = np.where(fin, arr, 0.0)
    reasons |= np.where(lost & ok, NO_CONVERGENCE, 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        hc = np.where(ok, th / kt, 0.0)
    floor = np.where(ok & ~weak & np.isfinite(floor), floor, 0.0)
    full["current_limit"] = np.where(ok & np.isfinite(i_max), i_max, np.inf)  # inf: the voltage drive
    return BangBangResult(k_min=k_min, clamp_floor=floor, holding_torque=th, holding_current=hc, reasons=reasons,
                          holding_stage_torque=hold_st, **full)  # fmt: skip


def _join(parts: list[dict]) -> dict:
    """The blocks' outputs side by side; segment tables padded to the longest (the accelerating phase's rows
    at the end with its switch values, the braking phase's at the start)."""
    if len(parts) == 1:
        return parts[0]
    out = {}
    for key in parts[0]:
        vals = [p[key] for p in parts]
        m = max(v.shape[0] for v in vals) if vals[0].ndim == 2 else 0
        if key.startswith("accel_"):
            vals = [np.concatenate([v, np.repeat(v[-1:], m - v.shape[0], axis=0)]) for v in vals]
        elif key.startswith("brake_"):
            vals = [np.concatenate([np.repeat(v[:1], m - v.shape[0], axis=0), v]) for v in vals]
        out[key] = np.concatenate(vals, axis=-1)
    return out


def _finish(r: ph.Reflected, v_n: FloatArray, res: FloatArray, k: FloatArray, ev: _root.Eval,
            i_max: FloatArray | None = None, stage_squares: bool = True, tables: bool = True) -> dict:  # fmt: skip
    """Every output at the converged ``k`` from its evaluation ``ev`` (the moments, boundaries, torques);
    ``i_max`` the servo drive's current limit (None: the voltage drive); ``stage_squares``: ``int T_j^2 dt``
    (else 0); ``tables``: the segment tables (else empty, ``(0, n)``)."""
    u = k * v_n
    kt = r.stall * res / v_n
    ke = v_n * r.damping / r.stall
    w_s = ev.w_s
    t1, t2 = ev.t1, ev.t2
    q1, sq1 = ph.moments_to(ev.p1, w_s, kt, ev.lgap)
    q2, sq2 = ph.moments_to(ev.p2, w_s, kt)
    w0 = u / ke
    # generating (i < 0) in phase 1 above the no-load speed w0: only an overhauling load gets there
    over = w_s > w0 * (1.0 + 1e-12)  # (unloaded, w0 is the top speed itself: nothing is returned)
    returned = np.zeros_like(k)
    if np.any(over):
        o = np.flatnonzero(over)
        q0, _ = ph.moments_to(ph.take_phase(ev.p1, o), w0[o], kt[o])
        returned[o] = -u[o] * (q1[o] - q0)
    e_in = u * q1 - u * q2
    i_cap = np.inf if i_max is None else i_max
    clamped_time = np.zeros_like(k)
    if i_max is not None:  # at the current limit the drive applies U = R i + k_e w, not +-k V_n
        tc1, xc1 = ph.clamped_tx(ev.p1, w_s, ev.lgap)
        tc2, xc2 = ph.clamped_tx(ev.p2, w_s)
        ii = np.where(np.isfinite(i_max), i_max, 0.0)
        e1 = u * (q1 - ii * tc1) + res * ii * ii * tc1 + ke * ii * xc1
        e2 = -u * (q2 + ii * tc2) + res * ii * ii * tc2 - ke * ii * xc2
        e_in = e1 + e2
        clamped_time = tc1 + tc2
        # braking at the current limit returns energy where k_e w > R I: from the larger of that speed and the
        # start of the limit's range (phase 2 is tabulated from rest) up to the peak speed
        with np.errstate(divide="ignore", invalid="ignore"):
            w_h2 = np.maximum((i_max * kt - k * r.stall) / r.damping, 0.0)
            w_g = np.maximum(w_h2, res * ii / ke)
        gen = np.isfinite(i_max) & (w_g < w_s)
        if np.any(gen):
            t_a, x_a, _ = ph.eval_tx(ev.p2, np.where(gen, w_g, w_s))
            t_b, x_b, _ = ph.eval_tx(ev.p2, w_s)
            back = np.maximum(ke * ii * (x_b - x_a) - res * ii * ii * (t_b - t_a), 0.0)
            returned = returned + np.where(gen, back, 0.0)
    out = {"clamped_time": clamped_time, "line_current": u / res, "emf_slope": ke / res, "flags": ev.flags}
    if tables:  # the segments' boundaries
        a_w = np.minimum(ev.p1.w, w_s)
        a_t = np.stack([np.where(wi >= w_s, t1, ph.eval_tx(ev.p1, wi)[0]) for wi in a_w])
        b_w = np.minimum(ev.p2.w, w_s)[::-1]
        b_t = np.stack([np.where(wi >= w_s, t1, t1 + t2 - ph.eval_tx(ev.p2, wi)[0]) for wi in b_w])
        out.update({
            "accel_speed": a_w, "accel_time": a_t, "accel_current": np.minimum((u - ke * a_w) / res, i_cap),
            "brake_speed": b_w, "brake_time": b_t, "brake_current": -np.minimum((u + ke * b_w) / res, i_cap),
            "accel_alpha": ev.p1.alpha, "accel_beta": ev.p1.beta, "accel_inertia": ev.p1.j_eff,
            "brake_alpha": ev.p2.alpha[::-1], "brake_beta": ev.p2.beta[::-1], "brake_inertia": ev.p2.j_eff[::-1],
        })  # fmt: skip
    else:
        empty = np.zeros((0, k.shape[0]))
        out.update(dict.fromkeys(_TABLES, empty))
    # stage torques at both ends of every segment
    peak_st = np.zeros_like(r.nn)
    for p in (ev.p1, ev.p2):
        for i in range(p.alpha.shape[0]):
            used = (p.w[i] < w_s) | (i == 0)  # segments above the peak speed are never run
            for w_end in (np.minimum(p.w[i], w_s), np.minimum(p.w[i + 1], w_s)):
                tq = np.abs(r.nn * (p.p[i] + p.q[i] * w_end))
                peak_st = np.where(used, np.maximum(peak_st, tq), peak_st)
    return {
        "k": k,
        "switch_time": t1,
        "stop_time": t1 + t2,
        "peak_speed": w_s,
        "peak_current": np.minimum((u + ke * w_s) / res, i_cap),
        "energy_in": e_in,
        "energy_drawn": e_in + returned,
        "energy_returned": returned,
        "copper_loss": res * (sq1 + sq2),
        "peak_stage_torque": peak_st,
        "stage_torque_square": (stage_square_to(ev.p1, w_s, r.nn, ev.lgap) + stage_square_to(ev.p2, w_s, r.nn)
                                if stage_squares else np.zeros_like(r.nn)),
        **out,
    }


__all__ = [
    "BAD_INPUT", "CLAMP", "HOLD", "JAM", "LOAD", "NO_CONVERGENCE", "REASON_TEXT", "SEGMENTS", "BangBangResult", "solve",
]  # fmt: skip
