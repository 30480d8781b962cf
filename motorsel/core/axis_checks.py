"""The per-candidate solves and limit checks of the real-axis engine (:mod:`motorsel.core.engine_axis`).

Everything here works on a subset of the candidates at a given gear ratio, move time and series resistance:
:class:`Setup` (what does not depend on them), :func:`checks` (every direction's loaded move and every limit),
and the shortest move within every limit built on it (:func:`shortest`); the free gear's ratio is
:func:`motorsel.core.axis_free.free_ratio`, the smallest series resistance that makes a candidate feasible
:func:`motorsel.core.axis_rho.auto_rho`.

Pure: numpy and :mod:`motorsel.core` only; SI.
"""

from __future__ import annotations

import math

import numpy as np

from motorsel.core import axis_profile, cycle
from motorsel.core.candidates import Built
from motorsel.core.cycle import directions, leg_time, legs
from motorsel.core.limits import LIMIT_RTOL
from motorsel.core.load import load_forces
from motorsel.core.motor import LinearMotor
from motorsel.core.moves import bangbang
from motorsel.core.numerics import FloatArray
from motorsel.core.spec import (
    BAD_DATA,
    CURRENT,
    CURRENT_LIMITED,
    GEARHEAD_CONTINUOUS,
    GEARHEAD_TORQUE,
    HOLDING,
    JAM,
    LOAD,
    NO_SOLUTION,
    OVERDRIVE,
    SPEED,
    THERMAL,
    VOLTAGE,
    WINDING,
    MoveSpec,
)
from motorsel.core.transmission import Chain, axis_chain

_BISECT = 60  # most steps of the boundary search (:func:`_boundary`; from a bracket of width 4 to 1e-10, 44)
_ABOVE_FLOOR = 1e-6  # [ln T] a servo drive's failing end moved this far above its floor (closer, within ~3e-9 of
# it, the servo solver can fail to converge: a spurious failure the search would then bisect down to)
_FLOOR_TOL = 1e-8  # [ln T] a shortest move this close to a servo drive's floor is the floor's (to 1e-8)
_SLACK = 8.0  # steps the boundary search may take beyond bisection's (the ITP projection's n0: room for the secant)


class Setup:
    """The per-candidate data of the axis engine that does not depend on the ratio or the move time."""

    def __init__(self, move: MoveSpec, built: Built, rho: FloatArray | None = None) -> None:
        ax = move.axis
        assert ax is not None
        p = built.params
        self.move, self.built, self.p = move, built, p
        n = len(p)
        if rho is None:
            rho = p.rho_input if move.series_resistance in ("rho", "ohm") else np.zeros(n)
        self.rho = rho
        i0 = built.no_load_current
        self.friction_known = np.isfinite(i0) & (i0 >= 0.0)
        self.i0 = np.where(self.friction_known & ax.gear_losses, i0, 0.0)
        eff = built.gear_efficiency
        self.eff_known = ~p.gearhead | (np.isfinite(eff) & (eff > 0.0) & (eff <= 1.0))
        self.gear_eff = np.where(p.gearhead & self.eff_known & ax.gear_losses, eff, 1.0)
        self.motor = LinearMotor.from_datasheet(
            p.stall_torque, p.no_load_speed, p.resistance, p.nominal_voltage, p.inertia,
            no_load_current=self.i0, series_resistance=self.rho * p.resistance,
        )  # fmt: skip
        onep = 1.0 + self.rho
        if move.voltage_max is None:
            k_max = onep * move.supply_fraction  # at most the nominal voltage across the motor: U <= (1 + rho) V_n
        else:
            k_max = move.voltage_max / p.nominal_voltage
            k_max = np.where(np.isfinite(p.winding_limit), k_max, np.minimum(k_max, onep))  # overdrive rule
        self.k_max = k_max
        self.profile = axis_profile.of(move)  # a prescribed profile instead of the optimal move (None: optimal)
        # a servo drive's current limit shapes the move (the voltage drive's is a check)
        self.i_max = np.full(n, move.current_max) if move.drive_mode == "servo" else None
        self.legs = {leg.name: leg for leg in legs(move)}
        self.forces = {name: load_forces(leg.direction, leg.axis.gravity, leg.axis.friction, leg.axis.force,
                                         leg.axis.viscous) for name, leg in self.legs.items()}  # fmt: skip

    def take(self, idx: np.ndarray) -> Sub:
        return Sub(self, idx)


class Sub:
    """The candidates ``idx`` of a :class:`Setup` (what one solve needs)."""

    def __init__(self, s: Setup, idx: np.ndarray) -> None:
        self.s, self.idx = s, idx
        m = s.motor
        self.motor = LinearMotor(
            m.stall_torque[idx], m.no_load_speed[idx], m.resistance[idx], m.nominal_voltage[idx], m.inertia[idx],
            m.friction[idx],
        )  # fmt: skip
        self.k_max = s.k_max[idx]
        self.gear_eff = s.gear_eff[idx]
        self.i_max = None if s.i_max is None else s.i_max[idx]

    def chain(self, ratio: FloatArray, direction: str) -> Chain:
        """The chain the move ``direction`` is solved through at gear ratio ``ratio``."""
        leg, f = self.s.legs[direction], self.s.forces[direction]
        ax = leg.axis
        linear = ax.linear
        return axis_chain(
            ratio,
            ax.mass if linear else leg.load_inertia,
            load_torque=f.constant,
            load_viscous=f.viscous,
            gear_efficiency=self.gear_eff,
            mechanism_ratio=1.0 / ax.r_eff if linear else 1.0,
            mechanism_efficiency=ax.mechanism_efficiency,
            mechanism_back_efficiency=ax.mechanism_back_efficiency,
            mechanism_inertia=ax.mechanism_inertia + (leg.load_inertia if linear else 0.0),
        )

    def solve(self, ratio: FloatArray, direction: str, move_time: FloatArray | float, stage_squares: bool = True,
              tables: bool = False, floor: bool = True) -> bangbang.BangBangResult:  # fmt: skip
        """The move ``direction`` of each candidate at ``ratio``; ``stage_squares``, ``tables`` (the segment
        tables, which only a trajectory needs: empty here unless asked) and ``floor`` as for
        :func:`bangbang.solve`."""
        f, leg = self.s.forces[direction], self.s.legs[direction]
        move_time = leg_time(leg, self.s.move, move_time)
        if self.s.profile is not None:
            return axis_profile.solve(self.s.profile, self.motor, self.chain(ratio, direction), leg.distance,
                                      move_time, f.hold, f.static_friction)  # type: ignore[return-value]
        return bangbang.solve(self.motor, self.chain(ratio, direction), leg.distance, move_time,
                              k_max=self.k_max, hold=f.hold, static_friction=f.static_friction,
                              current_max=self.i_max, stage_squares=stage_squares, tables=tables,
                              floor=floor)  # fmt: skip

    def solve_all(self, ratio: FloatArray, move_time: FloatArray | float,
                  search: bool = False) -> dict[str, bangbang.BangBangResult]:  # fmt: skip
        """Every direction's move at ``ratio``; the two of ``direction = "both"`` in one solve (the candidates
        side by side, each with its direction's load: per candidate the solver's result does not depend on
        what it is solved with), then split; a cycle's moves likewise, each distinct move once (the six equal
        steps of an indexing table are one solve).  ``search``: only what the free gear's search reads (``k``,
        the peak current, the copper loss, the reasons): without the stage torques' squares and the servo
        drive's ``clamp_floor`` (``stage_squares`` and ``floor`` of :func:`bangbang.solve`)."""
        names = directions(self.s.move)
        first = {}  # each distinct move -> the name of its first occurrence
        for d in names:
            first.setdefault(self.s.legs[d].key, d)
        dirs = tuple(first.values())
        if len(dirs) < len(names):
            res = self._solve_distinct(dirs, ratio, move_time, not search)
            return {d: res[first[self.s.legs[d].key]] for d in names}
        return self._solve_distinct(dirs, ratio, move_time, not search)

    def _solve_distinct(self, dirs: tuple[str, ...], ratio: FloatArray, move_time: FloatArray | float,
                        full: bool) -> dict[str, bangbang.BangBangResult]:  # fmt: skip
        if len(dirs) == 1 or self.s.profile is not None:
            return {d: self.solve(ratio, d, move_time, stage_squares=full, floor=full) for d in dirs}
        n = self.idx.size
        fs = [self.s.forces[d] for d in dirs]
        ls = [self.s.legs[d] for d in dirs]
        k = len(dirs)

        def stack(values: list) -> FloatArray:
            return np.concatenate([np.broadcast_to(np.asarray(v, dtype=np.float64), (n,)) for v in values])

        m = self.motor
        motor = LinearMotor(*(stack([a] * k) for a in (m.stall_torque, m.no_load_speed, m.resistance,
                                                        m.nominal_voltage, m.inertia, m.friction)))  # fmt: skip
        lin = [leg.axis.linear for leg in ls]
        chain = axis_chain(
            stack([ratio] * k),
            stack([leg.axis.mass if li else leg.load_inertia for leg, li in zip(ls, lin, strict=True)]),
            load_torque=stack([f.constant for f in fs]),
            load_viscous=stack([f.viscous for f in fs]),
            gear_efficiency=stack([self.gear_eff] * k),
            mechanism_ratio=stack([1.0 / leg.axis.r_eff if li else 1.0 for leg, li in zip(ls, lin, strict=True)]),
            mechanism_efficiency=stack([leg.axis.mechanism_efficiency for leg in ls]),
            mechanism_back_efficiency=stack([leg.axis.mechanism_back_efficiency for leg in ls]),
            mechanism_inertia=stack([leg.axis.mechanism_inertia + (leg.load_inertia if li else 0.0)
                                     for leg, li in zip(ls, lin, strict=True)]),
        )
        res = bangbang.solve(motor, chain, stack([leg.distance for leg in ls]),
                             stack([leg_time(leg, self.s.move, move_time) for leg in ls]),
                             k_max=stack([self.k_max] * k),
                             hold=stack([f.hold for f in fs]),
                             static_friction=stack([f.static_friction for f in fs]),
                             current_max=None if self.i_max is None else stack([self.i_max] * k),
                             stage_squares=full, tables=False, floor=full)  # fmt: skip
        return {d: _half(res, i * n, (i + 1) * n) for i, d in enumerate(dirs)}


def _half(res: bangbang.BangBangResult, lo: int, hi: int) -> bangbang.BangBangResult:
    return bangbang.BangBangResult(**{k: v[..., lo:hi] for k, v in res.__dict__.items()})


def checks(s: Setup, sub: Sub, ratio: FloatArray, move_time: FloatArray | float) -> dict[str, FloatArray]:
    """Solve every direction at ``ratio`` and ``move_time`` and check every limit (worst direction)."""
    move, p, idx = s.move, s.p, sub.idx
    dirs = directions(move)
    res = sub.solve_all(ratio, move_time)
    ts = np.asarray(move_time, dtype=np.float64)
    onep = 1.0 + s.rho[idx]
    r_m = p.resistance[idx]
    share = 1.0 / onep  # the motor's share of the copper loss (the rest heats the series resistor)
    times = {d: leg_time(s.legs[d], move, ts) for d in dirs}
    if s.i_max is not None:  # a servo candidate out of reach (CLAMP) is solved as the move at the limit throughout,
        # which takes its floor, longer than the time asked: its cycle is that move's, so its RMS stays within its
        # peak and its time at the limit within its move (over T_s they read 10.5 A RMS at a 10 A limit)
        # (a prescribed profile's move takes its time: no such case)
        times = {d: np.where((r.reasons & bangbang.CLAMP) != 0, np.maximum(r.stop_time, times[d]), times[d])
                 if hasattr(r, "stop_time") else times[d] for d, r in res.items()}  # fmt: skip
    dwells = {d: s.legs[d].dwell for d in dirs}
    period = sum(times[d] + dwells[d] for d in dirs)
    heat = {d: (r.copper_loss * share, r.holding_current**2 * r_m * dwells[d]) for d, r in res.items()}
    energy_motor = sum(a + b for a, b in heat.values())
    dissipation = energy_motor / period  # over the cycle (over the move(s) alone without a dwell)
    # the gearhead's (stage 0's) output torque squared over the cycle: the moves and the holding in each dwell
    gh_square = sum(r.stage_torque_square[0] + r.holding_stage_torque[0] ** 2 * dwells[d] for d, r in res.items())
    gh_rms = np.where(p.gearhead[idx], np.sqrt(np.maximum(gh_square, 0.0) / period), 0.0)
    w = {}
    for key in ("k", "peak_current", "peak_speed", "copper_loss", "energy_returned", "energy_in", "holding_current",
                "clamped_time"):
        w[key] = np.maximum.reduce([getattr(r, key) for r in res.values()])
    w["peak_torque"] = np.maximum.reduce([r.peak_stage_torque[0] for r in res.values()])
    w["peak_force"] = np.maximum.reduce([r.peak_stage_torque[1] for r in res.values()])
    reasons = np.zeros(idx.size, dtype=np.uint32)
    for r in res.values():
        for bit, mine in ((bangbang.LOAD, LOAD), (bangbang.HOLD, HOLDING), (bangbang.JAM, JAM),
                          (bangbang.BAD_INPUT, BAD_DATA), (bangbang.NO_CONVERGENCE, NO_SOLUTION),
                          (bangbang.SEGMENTS, NO_SOLUTION), (bangbang.CLAMP, CURRENT_LIMITED)):  # fmt: skip
            reasons |= np.where((r.reasons & bit) != 0, np.uint32(mine), np.uint32(0))
    voltage = w["k"] * p.nominal_voltage[idx]
    fraction = w["k"] / onep
    p_move = np.maximum.reduce([r.copper_loss * share / times[d] for d, r in res.items()])
    x = -np.expm1(-np.maximum.reduce([times[d] for d in dirs]) / p.winding_tau[idx])
    if move.cycle:  # the peak of the periodic steady state, every move and rest of the cycle in order
        rise = cycle.cycle_rise(s.p, idx, heat, times, dwells)
    elif move.dwell is None:
        rise = p_move * p.winding_rth[idx] * x
    else:
        rise = (p_move - dissipation) * p.winding_rth[idx] * x + dissipation * p.winding_rth_total[idx]
    v_n = p.nominal_voltage[idx]
    voltage_limit = (np.full(idx.size, move.voltage_max) if move.voltage_max is not None
                     else move.supply_fraction * onep * v_n)  # fmt: skip
    current_limit = np.full(idx.size, np.inf if move.current_max is None else move.current_max)
    margin = np.full(idx.size, np.inf)
    heads = {}
    for bit, value, limit in (
        (VOLTAGE, voltage, voltage_limit),
        (CURRENT, w["peak_current"], current_limit),
        (SPEED, w["peak_speed"], p.max_speed[idx]),
        (GEARHEAD_TORQUE, w["peak_torque"], p.max_torque[idx]),
        (GEARHEAD_CONTINUOUS, gh_rms, p.max_continuous_torque[idx]),
        (THERMAL, dissipation, p.dissipation_limit[idx]),
        (WINDING, rise, p.winding_limit[idx]),
    ):
        finite = np.isfinite(limit)
        with np.errstate(divide="ignore", invalid="ignore"):
            head = np.where(finite, (limit - value) / np.where(finite, limit, 1.0), np.inf)
        heads[bit] = head
        reasons |= np.where(finite & (value > limit * (1.0 + LIMIT_RTOL)), np.uint32(bit), np.uint32(0))
    if s.i_max is not None:  # the servo's current limit is not a check: the move runs at it
        heads[CURRENT] = np.full(idx.size, np.inf)
        # the move time against the floor of the move at the limit throughout (which no voltage goes below;
        # the CLAMP bit beyond it): 1 - T_floor / T_s, continuous on both sides
        floor = np.maximum.reduce([r.clamp_floor for r in res.values()])
        heads[CURRENT_LIMITED] = np.where(floor > 0.0, 1.0 - floor / ts, np.inf)
        beyond = (reasons & np.uint32(CURRENT_LIMITED)) != 0  # no move: the other limits' values mean nothing
        for b in (VOLTAGE, SPEED, GEARHEAD_TORQUE, GEARHEAD_CONTINUOUS, THERMAL, WINDING):
            heads[b] = np.where(beyond, np.inf, heads[b])
            # nor are they its reasons (its voltage is the one that runs the slower move at the limit throughout:
            # "supply voltage 1338 V > 48 V" beside "cannot make the move in the time at any voltage")
            reasons = np.where(beyond, reasons & ~np.uint32(b), reasons)
    margin = np.minimum.reduce([margin, *(h for b, h in heads.items() if b != CURRENT_LIMITED)])
    if s.i_max is not None:  # out of the servo's reach: over by its floor (1 - T_floor / T_s < 0), not "inf" from
        # the other limits it has no value for (that ranked it first among the rejected, "closest to feasible");
        # a direction whose limit cannot even start or hold the load (no floor) is the furthest
        none = np.logical_or.reduce([((r.reasons & bangbang.CLAMP) != 0) & (r.clamp_floor <= 0.0)
                                     for r in res.values()])  # fmt: skip
        margin = np.where(beyond, np.where(none, -np.inf, heads[CURRENT_LIMITED]), margin)
    over = (fraction > 1.0 + LIMIT_RTOL) & ~np.isfinite(p.winding_limit[idx])
    reasons |= np.where(over, np.uint32(OVERDRIVE), np.uint32(0))
    heads[OVERDRIVE] = np.where(np.isfinite(p.winding_limit[idx]), np.inf, 1.0 - fraction)
    if s.i_max is not None:
        heads[OVERDRIVE] = np.where((reasons & np.uint32(CURRENT_LIMITED)) != 0, np.inf, heads[OVERDRIVE])
    if move.cycle:
        extra = {"cycle_energy": _cycle_energy(s, idx, res, dwells, share), "period": period,
                 "binding": _binding(s, idx, res, voltage_limit, current_limit)}  # fmt: skip
    else:
        extra = {}
    return {**w, **extra, "voltage": voltage, "voltage_fraction": fraction, "dissipation": dissipation, "rise": rise,
            "gearhead_rms_torque": gh_rms,
            "voltage_limit": voltage_limit, "current_limit": current_limit, "margin": margin, "reasons": reasons,
            "headroom": heads, "results": res}  # fmt: skip


def _cycle_energy(s: Setup, idx: np.ndarray, res: dict, dwells: dict, share: FloatArray) -> dict[str, cycle.MoveEnergy]:
    """Each move's energy flow with its rest's (:func:`motorsel.core.cycle.move_energy`)."""
    r_total = s.p.resistance[idx] * (1.0 + s.rho[idx])
    return {d: cycle.move_energy(r.energy_drawn, r.energy_returned, r.copper_loss, share,
                                 cycle.load_work(s.legs[d].axis, s.legs[d].distance),
                                 cycle.holding_energy(r.holding_current, r_total, dwells[d]))
            for d, r in res.items()}  # fmt: skip


def _binding(s: Setup, idx: np.ndarray, res: dict, voltage_limit: FloatArray, current_limit: FloatArray) -> np.ndarray:
    """Per candidate, the index of the cycle's move closest to a limit of its own (voltage, current, speed,
    gearhead torque: the cycle's heat and RMS values belong to no one move)."""
    p = s.p
    heads = []
    limit = current_limit if s.i_max is None else np.full(idx.size, np.inf)  # (a servo runs at its limit)
    for r in res.values():
        v = r.k * p.nominal_voltage[idx]
        heads.append(np.minimum.reduce([cycle.headroom(v, voltage_limit), cycle.headroom(r.peak_current, limit),
                                        cycle.headroom(r.peak_speed, p.max_speed[idx]),
                                        cycle.headroom(r.peak_stage_torque[0], p.max_torque[idx])]))  # fmt: skip
    return np.argmin(np.stack(heads), axis=0).astype(np.int64)


def _headrooms(c: dict, bits: int) -> FloatArray:
    """:func:`_headroom` of each of the limits ``bits`` apart, ``(L, n)`` (in the order of ``c["headroom"]``)."""
    return np.stack([_headroom({"reasons": c["reasons"], "headroom": {b: h}}, b)
                     for b, h in c["headroom"].items() if b & bits])  # fmt: skip


def _headroom(c: dict, bits: int) -> FloatArray:
    """``-ln(value / limit)`` of the tightest of the limits ``bits`` (:func:`checks`), shifted so that 0 is the
    feasibility boundary itself (a limit holds to LIMIT_RTOL): > 0 inside, continuous, and for the power laws
    of the move time or the series resistance nearly linear in their logarithm (the secant's best case)."""
    h = np.full(c["reasons"].shape, np.inf)
    for bit, head in c["headroom"].items():
        if bit & bits:
            h = np.minimum(h, head)
    return math.log1p(LIMIT_RTOL) - np.log1p(-np.minimum(h, 1.0 - 1e-9))


def _boundary(check, lo: FloatArray, hi: FloatArray, f_lo: FloatArray, f_hi: FloatArray, width: float,
              floor: FloatArray | None = None) -> FloatArray:  # fmt: skip
    """The boundary between ``lo`` (fails) and ``hi`` (passes) of ``check(at, x) -> (passes, headroom)``, to a
    bracket ``width`` wide.  The headroom is one per candidate (shape ``(n,)``) or one per limit and candidate
    (``(L, n)``: the tightest is the smallest).  Regula falsi with the Anderson-Bjorck rule (when the same end
    is replaced twice in a row, the retained end's headroom is scaled by ``1 - f / f_b``, or by 1/2 where that
    is not positive), on each limit that fails at the failing end, the next point the largest of their secants'
    roots (the first limit to fail going down); each point projected into a window around the midpoint that
    shrinks as bisection's bracket would (the ITP method's projection, Oliveira and Takahashi, ACM TOMS 47(1),
    2020): as fast as the secant on a smooth headroom, never more than ``_SLACK`` steps more than bisection
    whatever its shape.  Per limit, because the tightest limit at the passing end is often not the one that
    fails: a servo drive's gearhead peak torque is its current limit's, the same at every move time, and the
    secant on the smallest headroom then crawled from the passing end (45 checks where the failing limit's took
    10).  The bracket is kept by ``passes`` itself (where no limit's headroom changes sign across it, the
    midpoint).  Returns the passing end once the bracket is ``width`` wide or the tightest headroom there is
    zero to its rounding; a failing end whose tightest headroom is zero to its rounding is the boundary too: the
    next point is then ``width / 2`` above it.  Those two tests read the headroom each end was checked with,
    never the scaled one.  ``floor`` (per candidate, ``-inf``: none): a bound no boundary lies below (a servo
    drive's move at its current limit throughout, in ``ln T``); no point is tried within ``_FLOOR_TOL / 2`` of it
    and a passing end within ``_FLOOR_TOL`` of it is the answer (closer, the servo solver can fail to converge)."""
    lo, hi = lo.copy(), hi.copy()
    f_lo = np.array(f_lo, dtype=np.float64, ndmin=2)  # (L, n), as scaled
    f_hi = np.array(f_hi, dtype=np.float64, ndmin=2)
    g_lo, g_hi = f_lo.min(axis=0), f_hi.min(axis=0)  # the tightest headroom as checked
    eps = 0.5 * width
    with np.errstate(divide="ignore", invalid="ignore"):
        n_max = np.ceil(np.log2(np.maximum((hi - lo) / width, 1.0))) + _SLACK  # bisection's steps and a slack
    side = np.zeros(lo.shape, dtype=np.int8)
    act = np.arange(lo.shape[0])
    for j in range(_BISECT):
        # (a passing end whose headroom is zero to its rounding, of either sign: the boundary itself; bisecting
        # on would only try failing points below it)
        act = act[((hi[act] - lo[act]) > width) & ~(np.abs(g_hi[act]) <= 1e-13)]
        if floor is not None:
            act = act[hi[act] - floor[act] > _FLOOR_TOL]
        if act.size == 0:
            break
        lw, h, fl_all, fh_all = lo[act], hi[act], f_lo[:, act], f_hi[:, act]
        half = 0.5 * (lw + h)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            sec_all = (lw * fh_all - h * fl_all) / (fh_all - fl_all)
            r = np.maximum(eps * np.exp2(n_max[act] - j) - 0.5 * (h - lw), 0.0)
        usable_all = (fl_all < 0.0) & (fh_all > 0.0) & np.isfinite(sec_all) & (sec_all > lw) & (sec_all < h)
        pick = np.argmax(np.where(usable_all, sec_all, -np.inf), axis=0)  # the limit whose secant is largest
        cols = np.arange(act.size)
        fl, fh, sec = fl_all[pick, cols], fh_all[pick, cols], sec_all[pick, cols]
        usable = usable_all[pick, cols]
        mid = np.where(usable, np.clip(sec, half - r, half + r), half)
        mid = np.where(np.abs(g_lo[act]) <= 1e-13, np.minimum(lw + eps, mid), mid)
        if floor is not None:
            mid = np.maximum(mid, floor[act] + 0.5 * _FLOOR_TOL)
        ok, f_all = check(act, mid)
        f_all = np.array(f_all, dtype=np.float64, ndmin=2)
        f = f_all[pick, cols]
        sd = side[act]
        with np.errstate(divide="ignore", invalid="ignore"):
            m_lo = 1.0 - f / fh  # (hi replaced by mid again, lo retained; fh is the last step's, as checked)
            m_hi = 1.0 - f / fl
        m_lo = np.where(np.isfinite(m_lo) & (m_lo > 0.0), m_lo, 0.5)
        m_hi = np.where(np.isfinite(m_hi) & (m_hi > 0.0), m_hi, 0.5)
        f_lo[:, act] = np.where(ok, np.where(sd == 1, m_lo * fl_all, fl_all), f_all)
        f_hi[:, act] = np.where(ok, f_all, np.where(sd == -1, m_hi * fh_all, fh_all))
        g = f_all.min(axis=0)
        g_lo[act] = np.where(ok, g_lo[act], g)
        g_hi[act] = np.where(ok, g, g_hi[act])
        hi[act] = np.where(ok, mid, h)
        lo[act] = np.where(ok, lw, mid)
        side[act] = np.where(ok, 1, -1)
    return hi


_ALL_LIMITS = (VOLTAGE | CURRENT | SPEED | GEARHEAD_TORQUE | GEARHEAD_CONTINUOUS | THERMAL | WINDING | OVERDRIVE
               | CURRENT_LIMITED)


def headroom_at(c: dict, at: np.ndarray) -> dict:
    """What :func:`shortest` reads of :func:`checks`'s result ``c`` (the reasons and each limit's headroom), at
    the positions ``at``."""
    return {"reasons": c["reasons"][at], "headroom": {bit: h[at] for bit, h in c["headroom"].items()}}


def shortest(s: Setup, sub: Sub, ratio: FloatArray, width: float = 1e-10, at_ts: dict | None = None) -> FloatArray:
    """The shortest move within every limit (the candidates are feasible at ``T_s``): :func:`_boundary` in
    ``ln T`` on the headroom of the tightest limit, to a ``width`` in ``ln T`` (the passing end).

    ``at_ts``: :func:`checks` of these candidates at ``T_s`` if already made (its headroom is the bracket's
    passing end).  The failing end is first tried at ``ln T_s - 2 h``, ``h`` the headroom at ``T_s``: the boundary
    if the tightest limit's value grew as ``T^(-1/2)`` (the speed grows as ``1/T``, the voltage, current and
    heat of an inertia faster; a constant load's share grows slower, and there the first try can still pass);
    where it passes, the secant through the two passing points, extrapolated twice as far (at least 0.1, at
    most ``ln 50`` in ``ln T``), until one fails."""
    ts = s.move.move_time
    n = ratio.shape[0]
    idx = sub.idx

    def check(at: np.ndarray, t: FloatArray) -> tuple[np.ndarray, FloatArray]:
        c = checks(s, s.take(idx[at]), ratio[at], np.exp(t))
        return c["reasons"] == 0, _headrooms(c, _ALL_LIMITS)  # (each limit's: _boundary's secants)

    hi = np.full(n, math.log(ts))
    all_ = np.arange(n)
    if at_ts is None:
        at_ts = headroom_at(checks(s, sub, ratio, ts), all_)
    f_hi = _headrooms(at_ts, _ALL_LIMITS)
    wide = math.log(50.0)
    tight = f_hi.min(axis=0)
    step = np.clip(2.0 * np.where(np.isfinite(tight), tight, wide), 0.1, wide)
    lo = hi - step
    keys = [b for b in at_ts["headroom"] if b & _ALL_LIMITS]
    cl = keys.index(CURRENT_LIMITED) if CURRENT_LIMITED in keys else None  # a servo drive: its floor's row
    f_lo = np.zeros(f_hi.shape)
    ln_floor = np.full(n, -np.inf)  # a servo drive's floor where seen (its limit's headroom is 1 - T_floor / T)
    if cl is not None:  # (found at T_s where the limit binds there: 1 - T_floor / T_s; inf where not found)
        head = at_ts["headroom"][CURRENT_LIMITED]
        with np.errstate(invalid="ignore"):
            ln_floor = np.where(np.isfinite(head), math.log(ts) + np.log1p(-head), -np.inf)
    tried = np.zeros(n, dtype=bool)  # tried again just above the servo's floor
    b_lo, b_f = np.zeros(n), np.zeros(f_hi.shape)  # where it was below it
    act = all_
    for _ in range(12):
        ok, f = check(act, lo[act])
        f_lo[:, act] = f
        back = ok & tried[act]  # passes just above its floor: the bracket is from below the floor to here
        q = act[back]
        hi[q], f_hi[:, q], lo[q], f_lo[:, q] = lo[q], f[:, back], b_lo[q], b_f[:, q]
        up = np.zeros(act.size, dtype=bool)
        if cl is not None:  # below a servo drive's floor (no move at the current limit) no other limit has a value
            # to search on: the failing end again just above the floor (T_floor from its headroom 1 - T_floor / T)
            with np.errstate(invalid="ignore"):
                ln_fl = lo[act] + math.log1p(LIMIT_RTOL) - f[cl]
                up = ~ok & ~tried[act] & (f[cl] < 0.0) & np.isfinite(ln_fl) & (ln_fl + _ABOVE_FLOOR < hi[act])
            q = act[up]
            ln_floor[q] = ln_fl[up]
            b_lo[q], b_f[:, q], lo[q], tried[q] = lo[q], f[:, up], ln_fl[up] + _ABOVE_FLOOR, True
        ext = ok & ~back
        p = act[ext]  # still feasible: each limit's secant through the two passing points, the nearest zero
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = (f_hi[:, p] - f[:, ext]) / (hi[p] - lo[p])
            reach = np.where(slope > 0.0, f[:, ext] / slope, np.inf)
            nxt = 2.0 * reach.min(axis=0)  # twice as far
        nxt = np.where(np.isfinite(nxt), np.clip(nxt, 0.1, wide), wide)
        hi[p], f_hi[:, p] = lo[p], f[:, ext]
        lo[p] -= nxt
        act = np.sort(np.concatenate([p, act[up]]))
        if act.size == 0:
            break
    return np.exp(_boundary(check, lo, hi, f_lo, f_hi, width, ln_floor if cl is not None else None))
