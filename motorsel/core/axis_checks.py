"""The per-candidate solves and limit checks of the real-axis engine (:mod:`motorsel.core.engine_axis`).

Everything here works on a subset of the candidates at a given gear ratio, move time and series resistance:
:class:`Setup` (what does not depend on them), :func:`checks` (every direction's loaded move and every limit),
and two searches built on it -- the free gear's ratio (:func:`free_ratio`) and the shortest move within every
limit (:func:`shortest`); the smallest series resistance that makes a candidate feasible is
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

_SCAN = 9  # ratios of the coarse scan of the free gear
_GOLDEN = 40  # most parabolic / golden-section steps of the free gear's ratio (to a bracket of _RATIO_TOL)
_RATIO_TOL = 1e-5  # width of the parabolic search's final bracket in ln G (then Newton on the slope)
_POLISH_H = 3e-5  # central-difference step of that Newton in ln G
SCAN_NEWTON = True
"""The free gear: Newton from the scan's parabola first (False: the safeguarded search alone, the reference of
``tests/test_free_ratio_start.py``)."""
_START_NEWTON = 4  # most Newton steps from a start (the warm winding's previous pass; then searched afresh)
_START_STEP = 0.1  # the largest step from a start in ln G (beyond: searched afresh)
_START_TOL = 1e-5  # a step from a start this small ends it (the fresh search's final bracket)
_BISECT = 60  # most Illinois / bisection steps in ln T for min_move_time (to a width of 1e-10)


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

    def solve(self, ratio: FloatArray, direction: str, move_time: FloatArray | float,
              stage_squares: bool = True, tables: bool = False) -> bangbang.BangBangResult:  # fmt: skip
        """The move ``direction`` of each candidate at ``ratio``; ``stage_squares`` and ``tables`` (the segment
        tables, which only a trajectory needs: empty here unless asked) as for :func:`bangbang.solve`."""
        f, leg = self.s.forces[direction], self.s.legs[direction]
        move_time = leg_time(leg, self.s.move, move_time)
        if self.s.profile is not None:
            return axis_profile.solve(self.s.profile, self.motor, self.chain(ratio, direction), leg.distance,
                                      move_time, f.hold, f.static_friction)  # type: ignore[return-value]
        return bangbang.solve(self.motor, self.chain(ratio, direction), leg.distance, move_time,
                              k_max=self.k_max, hold=f.hold, static_friction=f.static_friction,
                              current_max=self.i_max, stage_squares=stage_squares, tables=tables)  # fmt: skip

    def solve_all(self, ratio: FloatArray, move_time: FloatArray | float,
                  stage_squares: bool = True) -> dict[str, bangbang.BangBangResult]:  # fmt: skip
        """Every direction's move at ``ratio``; the two of ``direction = "both"`` in one solve (the candidates
        side by side, each with its direction's load: per candidate the solver's result does not depend on
        what it is solved with), then split; a cycle's moves likewise, each distinct move once (the six equal
        steps of an indexing table are one solve).  ``stage_squares`` as for :func:`bangbang.solve`."""
        names = directions(self.s.move)
        first = {}  # each distinct move -> the name of its first occurrence
        for d in names:
            first.setdefault(self.s.legs[d].key, d)
        dirs = tuple(first.values())
        if len(dirs) < len(names):
            res = self._solve_distinct(dirs, ratio, move_time, stage_squares)
            return {d: res[first[self.s.legs[d].key]] for d in names}
        return self._solve_distinct(dirs, ratio, move_time, stage_squares)

    def _solve_distinct(self, dirs: tuple[str, ...], ratio: FloatArray, move_time: FloatArray | float,
                        stage_squares: bool) -> dict[str, bangbang.BangBangResult]:  # fmt: skip
        if len(dirs) == 1 or self.s.profile is not None:
            return {d: self.solve(ratio, d, move_time, stage_squares) for d in dirs}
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
                             stage_squares=stage_squares, tables=False)  # fmt: skip
        return {d: _half(res, i * n, (i + 1) * n) for i, d in enumerate(dirs)}


def _half(res: bangbang.BangBangResult, lo: int, hi: int) -> bangbang.BangBangResult:
    return bangbang.BangBangResult(**{k: v[..., lo:hi] for k, v in res.__dict__.items()})


def _objective(sub: Sub, ratio: FloatArray, objective: str) -> FloatArray:
    """The quantity the free gear minimises, the worse of the directions (inf where the move fails)."""
    worst = np.zeros(ratio.shape)
    total = bool(sub.s.move.cycle) and objective == "average"  # a cycle's heat: every move's
    for r in sub.solve_all(ratio, sub.s.move.move_time, stage_squares=False).values():  # k, copper loss only
        if objective == "peak":
            value = r.k * sub.motor.nominal_voltage * r.peak_current
        elif objective == "average":
            value = r.copper_loss
        else:
            value = r.k
        bad = (r.reasons & (bangbang.JAM | bangbang.BAD_INPUT | bangbang.NO_CONVERGENCE)) != 0
        value = np.where(bad, np.inf, value)
        worst = worst + value if total else np.maximum(worst, value)
    return worst


def free_ratio(s: Setup, idx: np.ndarray, objective: str, start: FloatArray | None = None) -> FloatArray:
    """The free gear's ratio for candidates ``idx``: a scan of ``ln G``, then Newton on the objective's slope
    from the vertex of the parabola through the best scan point and its neighbours, within their bracket
    (:func:`_from_start`); where that is not clean, successive parabolic interpolation on the best point and its
    neighbours, safeguarded by golden-section steps (Brent's rule: a parabolic step must land inside the bracket
    and move less than half the step before last), to a bracket of ``_RATIO_TOL``, then :func:`_polish`.

    ``start`` (one per candidate, or None): the ratios found for the same candidates at a nearby resistance
    (the warm winding's previous pass).  From each, Newton on the objective's slope (:func:`_from_start`);
    a candidate where that is not clean (a step beyond ``_START_STEP``, no positive curvature, a value that
    is not finite, a start near but not at an end of the range, no convergence in ``_START_NEWTON`` steps) is
    searched afresh."""
    move = s.move
    n = idx.size
    a0, b0 = math.log(move.ratio_min), math.log(move.ratio_max)
    if a0 == b0:
        return np.full(n, move.ratio_min)
    if start is not None:
        x, done = _from_start(s, idx, np.log(np.asarray(start, dtype=np.float64)), a0, b0, _obj_name(objective))
        rest = np.flatnonzero(~done)
        if rest.size:
            x[rest] = np.log(free_ratio(s, idx[rest], objective))
        return np.exp(x)
    obj = _obj_name(objective)
    sub = s.take(idx)
    grid = np.linspace(a0, b0, _SCAN)
    # the whole scan in one solve (fewer, larger array operations)
    flat = _objective(s.take(np.tile(idx, _SCAN)), np.repeat(np.exp(grid), n), obj)
    vals = flat.reshape(_SCAN, n).T
    j = np.argmin(vals, axis=1)
    rows = np.arange(n)
    jl, jr = np.maximum(j - 1, 0), np.minimum(j + 1, _SCAN - 1)
    a, b, x = grid[jl], grid[jr], grid[j].copy()
    fa, fb, fx = vals[rows, jl], vals[rows, jr], vals[rows, j].copy()
    # Newton on the slope from the vertex of the parabola through the best scan point and its neighbours (an
    # end of the range where that is best), within their bracket; Brent's search where that is not clean
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        den = fa - 2.0 * fx + fb
        vertex = x + 0.5 * (grid[1] - grid[0]) * (fa - fb) / den
    inner = (j > 0) & (j < _SCAN - 1)
    x0 = np.where(inner, np.where(np.isfinite(vertex) & (den > 0.0), vertex, np.nan), x)
    xs, done = _from_start(s, idx, x0, a0, b0, obj, a, b) if SCAN_NEWTON else (x, np.zeros(n, dtype=bool))
    fx = np.where(done, np.inf, fx)  # (Brent's search and its polish for the others alone)
    step = np.full(n, b0 - a0)  # the step before last (Brent)
    last = np.full(n, b0 - a0)
    cgold = (3.0 - math.sqrt(5.0)) / 2.0
    act = np.flatnonzero(np.isfinite(fx))
    for _ in range(_GOLDEN):
        act = act[(b[act] - a[act]) > _RATIO_TOL]
        if act.size == 0:
            break
        aa, bb, xx, fla, flb, flx = a[act], b[act], x[act], fa[act], fb[act], fx[act]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            p1 = (xx - aa) ** 2 * (flx - flb) - (xx - bb) ** 2 * (flx - fla)
            q1 = (xx - aa) * (flx - flb) - (xx - bb) * (flx - fla)
            u = xx - 0.5 * p1 / q1
        d = u - xx
        para = np.isfinite(u) & (u > aa) & (u < bb) & (np.abs(d) < 0.5 * np.abs(step[act]))
        golden = np.where(bb - xx > xx - aa, xx + cgold * (bb - xx), xx - cgold * (xx - aa))
        u = np.where(para, u, golden)
        tiny = 0.25 * _RATIO_TOL
        u = np.where(np.abs(u - xx) < tiny, xx + np.where(bb - xx > xx - aa, tiny, -tiny), u)
        step[act], last[act] = last[act], u - xx
        fu = _objective(s.take(idx[act]), np.exp(u), obj)
        better = fu < flx
        right = u > xx
        # the new bracket: [x, b] or [a, x] around a better u; [a, u] or [u, b] around x otherwise
        a[act] = np.where(better, np.where(right, xx, aa), np.where(right, aa, u))
        fa[act] = np.where(better, np.where(right, flx, fla), np.where(right, fla, fu))
        b[act] = np.where(better, np.where(right, bb, xx), np.where(right, u, bb))
        fb[act] = np.where(better, np.where(right, flb, flx), np.where(right, fu, flb))
        x[act] = np.where(better, u, xx)
        fx[act] = np.where(better, fu, flx)
    return np.exp(np.where(done, xs, _polish(sub, x, fx, a, b, a0, b0, obj)))


def _obj_name(objective: str) -> str:
    return "peak" if objective == "peak" else "average" if objective == "average" else "rated"


def _from_start(s: Setup, idx: np.ndarray, x0: FloatArray, a0: float, b0: float, obj: str,
                lo: FloatArray | float | None = None,
                hi: FloatArray | float | None = None) -> tuple[FloatArray, np.ndarray]:  # fmt: skip
    """Newton on the objective's slope in ``ln G`` from ``x0``, the slope and curvature from central differences
    of step ``_POLISH_H`` (as :func:`_polish` ends the fresh search), at most ``_START_NEWTON`` steps.  ``(x,
    done)``: ``done`` where a step of at most ``_START_TOL`` was reached (the error after it is of the order of
    its square) with every step clean (finite values, positive curvature, at most ``_START_STEP``, within the
    range with room for the differences, and within ``[lo, hi]`` where given: a bracket per candidate);
    elsewhere ``x`` is ``x0`` and the caller searches afresh.  A start at
    an end of the range (where the fresh search leaves a minimum at the end) stays there where the objective
    still rises from it: ``f(end + h) > f(end)`` inward (with the first step's solve)."""
    h = _POLISH_H
    x = x0.copy()
    lo_c = np.broadcast_to(np.asarray(a0 if lo is None else lo, dtype=np.float64), x.shape)
    hi_c = np.broadcast_to(np.asarray(b0 if hi is None else hi, dtype=np.float64), x.shape)
    ok = np.isfinite(x) & (x - 2.0 * h > a0) & (x + 2.0 * h < b0)
    end = np.flatnonzero(np.isfinite(x) & ((x == a0) | (x == b0)))
    inward = np.where(x[end] == a0, h, -h)
    done = np.zeros(x.shape, dtype=bool)
    act = np.flatnonzero(ok)
    for it in range(_START_NEWTON):
        ne = end.size if it == 0 else 0
        if act.size == 0 and ne == 0:
            break
        xa = x[act]
        m = act.size
        pts = [xa + h, xa - h, xa] + ([x[end], x[end] + inward] if ne else [])
        rows = np.concatenate([np.tile(idx[act], 3), idx[end], idx[end]]) if ne else np.tile(idx[act], 3)
        vals = _objective(s.take(rows), np.exp(np.concatenate(pts)), obj)
        if ne:
            fe, fi = vals[3 * m : 3 * m + ne], vals[3 * m + ne :]
            done[end] = np.isfinite(fe) & np.isfinite(fi) & (fi > fe)
        fp, fm, fx = vals[:m], vals[m : 2 * m], vals[2 * m : 3 * m]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            curv = (fp - 2.0 * fx + fm) / (h * h)
            step = -(fp - fm) / (2.0 * h) / curv
        good = np.isfinite(step) & (curv > 0.0) & np.isfinite(fp + fm + fx) & (np.abs(step) <= _START_STEP)
        good &= (xa + step - 2.0 * h > a0) & (xa + step + 2.0 * h < b0)
        good &= (xa + step >= lo_c[act]) & (xa + step <= hi_c[act])
        x[act] = np.where(good, xa + step, xa)
        fin = good & (np.abs(step) <= _START_TOL)
        done[act[fin]] = True
        act = act[good & ~fin]
    return np.where(done, x, x0), done


def _polish(sub: Sub, x: FloatArray, fx: FloatArray, a: FloatArray, b: FloatArray, a0: float, b0: float,
            obj: str) -> FloatArray:  # fmt: skip
    """Newton on the objective's slope in ``ln G`` from central differences (step ``_POLISH_H``): comparing
    values cannot place a flat minimum closer than the square root of their rounding (~3e-8), its slope's
    zero can (~1e-10).  Two steps, each kept within the bracket ``[a, b]`` widened by the difference step, for
    the interior minima only (a minimum at an end of the range stays there)."""
    h = _POLISH_H
    act = np.flatnonzero(np.isfinite(fx) & (x - 2.0 * h > a0) & (x + 2.0 * h < b0))
    curv = None
    for _ in range(2):
        if act.size == 0:
            break
        xa = x[act]
        both = _objective(sub.s.take(np.tile(sub.idx[act], 2)), np.exp(np.concatenate([xa + h, xa - h])), obj)
        fp, fm = both[: act.size], both[act.size :]
        with np.errstate(divide="ignore", invalid="ignore"):  # a neighbour without a move is inf: no step there
            if curv is None:
                curv = (fp - 2.0 * fx[act] + fm) / (h * h)
            slope = (fp - fm) / (2.0 * h)
            step = -slope / curv
        lo, hi = a[act] - 2.0 * h, b[act] + 2.0 * h
        good = np.isfinite(step) & (curv > 0.0) & np.isfinite(fp + fm) & (xa + step > lo) & (xa + step < hi)
        x[act] = np.where(good, xa + step, xa)
        keep = np.flatnonzero(good)
        act, curv = act[keep], curv[keep]
    return x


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
    p_move = w["copper_loss"] * share / ts
    x = -np.expm1(-ts / p.winding_tau[idx])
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
    margin = np.minimum.reduce([margin, *(h for b, h in heads.items() if b != CURRENT_LIMITED)])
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


def _headroom(c: dict, bits: int) -> FloatArray:
    """``-ln(value / limit)`` of the tightest of the limits ``bits`` (:func:`checks`), shifted so that 0 is the
    feasibility boundary itself (a limit holds to LIMIT_RTOL): > 0 inside, continuous, and for the power laws
    of the move time or the series resistance nearly linear in their logarithm (the secant's best case)."""
    h = np.full(c["reasons"].shape, np.inf)
    for bit, head in c["headroom"].items():
        if bit & bits:
            h = np.minimum(h, head)
    return math.log1p(LIMIT_RTOL) - np.log1p(-np.minimum(h, 1.0 - 1e-9))


def _illinois(check, lo: FloatArray, hi: FloatArray, f_lo: FloatArray, f_hi: FloatArray, width: float) -> FloatArray:
    """The boundary between ``lo`` (fails) and ``hi`` (passes) of ``check(at, x) -> (passes, headroom)``: the
    Illinois method on the headroom, the bracket kept by ``passes`` itself (bisection where the headroom
    does not change sign across it); returns the passing end once the bracket is ``width`` wide or the
    headroom there is zero to its rounding."""
    lo, hi, f_lo, f_hi = lo.copy(), hi.copy(), f_lo.copy(), f_hi.copy()
    side = np.zeros(lo.shape, dtype=np.int8)
    act = np.arange(lo.shape[0])
    for _ in range(_BISECT):
        act = act[((hi[act] - lo[act]) > width) & ~((f_hi[act] >= 0.0) & (f_hi[act] <= 1e-13))]
        if act.size == 0:
            break
        lw, h, fl, fh = lo[act], hi[act], f_lo[act], f_hi[act]
        with np.errstate(divide="ignore", invalid="ignore"):
            sec = (lw * fh - h * fl) / (fh - fl)
        usable = (fl < 0.0) & (fh > 0.0) & (sec > lw) & (sec < h)
        mid = np.where(usable, sec, 0.5 * (lw + h))
        ok, f = check(act, mid)
        sd = side[act]
        # Illinois: halve the retained end's headroom when the same end is replaced twice in a row
        f_lo[act] = np.where(ok, np.where(sd == 1, 0.5 * fl, fl), f)
        f_hi[act] = np.where(ok, f, np.where(sd == -1, 0.5 * fh, fh))
        hi[act] = np.where(ok, mid, h)
        lo[act] = np.where(ok, lw, mid)
        side[act] = np.where(ok, 1, -1)
    return hi


_ALL_LIMITS = (VOLTAGE | CURRENT | SPEED | GEARHEAD_TORQUE | GEARHEAD_CONTINUOUS | THERMAL | WINDING | OVERDRIVE
               | CURRENT_LIMITED)


def shortest(s: Setup, sub: Sub, ratio: FloatArray, width: float = 1e-10) -> FloatArray:
    """The shortest move within every limit (the candidates are feasible at ``T_s``): :func:`_illinois` in
    ``ln T`` on the headroom of the tightest limit, to a ``width`` in ``ln T`` (the passing end)."""
    ts = s.move.move_time
    n = ratio.shape[0]
    idx = sub.idx

    def check(at: np.ndarray, t: FloatArray) -> tuple[np.ndarray, FloatArray]:
        c = checks(s, s.take(idx[at]), ratio[at], np.exp(t))
        return c["reasons"] == 0, _headroom(c, _ALL_LIMITS)

    hi = np.full(n, math.log(ts))
    all_ = np.arange(n)
    _, f_hi = check(all_, hi)
    lo = hi - math.log(50.0)
    f_lo = np.zeros(n)
    act = all_
    # widen the lower end until infeasible (a move 50x faster is nearly always out of reach)
    for _ in range(8):
        ok, f = check(act, lo[act])
        f_lo[act] = f
        hi[act[ok]], f_hi[act[ok]] = lo[act[ok]], f[ok]
        lo[act[ok]] -= math.log(50.0)
        act = act[ok]
        if act.size == 0:
            break
    return np.exp(_illinois(check, lo, hi, f_lo, f_hi, width))
