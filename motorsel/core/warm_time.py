"""The shortest move of a duty cycle at its own cycle's winding temperature.

With a dwell the engine solves each candidate's move in ``T_s`` at the winding resistance its cycle's heat gives
(:func:`motorsel.core.engine._warm`).  ``min_move_time`` is another move, the shortest within every limit, and
its cycle (the same rests) is warmer or cooler than the one in ``T_s``: solved at the ``T_s`` cycle's resistance,
it was 0.06 % to 7.7 % from the shortest move at its own temperature (12 candidates of ``pick_and_place.toml``, by
bisection), optimistic where the hotter winding needs more voltage, pessimistic where it lowers the voltage
drive's reversal current.  :func:`refine` solves the fixed point ``f = factor(heat of the shortest move at f)``
for every candidate that has a shortest move: from the ``T_s`` cycle's factor, the shortest move at ``f``, the
factor of its cycle's steady temperature (:func:`motorsel.core.ratings.rate`,
:func:`~motorsel.core.ratings.winding_factor`: at most the max winding temperature), and Wegstein's step, until
the factor moves less than the warm iteration's tolerance (``ALPHA_CU * WINDING_XTOL``, 0.01 K; the shortest move
is then within about 1e-5 of the bisected one, ``tests/test_warm_time.py``).  The paper's engine iterates its
closed-form move first (every candidate, cheap), then the move with the winding inductance where the engine
solved it, from that fixed point and the secant's slope there (the inductive solve is ~20x dearer; most need two).

Kept from the ``T_s`` move: the ratio and the series resistor (its ohms: ``rho = R_e / R`` at the new resistance;
a ``"rho"`` ratio keeps its ratio).  Each candidate's numbers depend on its own data alone (the iteration is
elementwise).

Pure: numpy and :mod:`motorsel.core` only; SI.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from motorsel.core import inductance, ratings, theory, thermal
from motorsel.core.candidates import Built, build, rescaled
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.limits import Candidates, operating_point
from motorsel.core.numerics import FloatArray
from motorsel.core.shortest import longest_distance, shortest_time
from motorsel.core.spec import BAD_DATA, INDUCTANCE_NEGLECTED, EngineResult, MoveSpec, uses_paper_engine

_AT_TS = 1e-4  # a feasible candidate's shortest move up to this much above T_s is T_s (the tolerance's, 3e-5)

RhoAt = Callable[[FloatArray, np.ndarray], FloatArray]
"""``rho_at(f, pos)``: the series resistor's ``rho`` of the positions ``pos`` at resistance factors ``f``."""

ITER = 12
"""Passes of the fixed point at most (Wegstein's; 3 to 7 on the bundled examples with either drive, most candidates
done after 2 or 3)."""


def refine(move: MoveSpec, catalog: CatalogArrays, factor: FloatArray, res: EngineResult, r25: FloatArray,
           rth_total: FloatArray, t_max: FloatArray,
           series_ratio: FloatArray | None = None) -> EngineResult:  # fmt: skip
    """``res`` (the warm evaluation of ``move``, with a dwell, each candidate at its ``factor``; ``r25``,
    ``rth_total`` and ``t_max`` its motor's ``R_25``, ``R_th,wh + R_th,ha`` and max winding temperature) with each
    ``min_move_time`` at its own cycle's winding temperature, and ``order`` again under the ``"time"`` objective."""
    t_s = res.min_move_time
    idx = np.flatnonzero(np.isfinite(t_s) & (t_s > 0.0))
    if idx.size == 0:
        return res
    scale = sum(m.move_time for m in move.cycle) / move.move_time if move.cycle else 1.0
    t = shortest_warm(move, catalog, factor, res, idx, res.gear_ratio[idx], t_s[idx] / scale, r25, rth_total, t_max,
                      series_ratio)  # fmt: skip
    out = t_s.copy()
    out[idx] = t * scale
    # a candidate feasible in T_s moves in T_s: its shortest move a hair above it (a resistor sized to a limit, the
    # fixed point's tolerance: 338 of pick_and_place's with "auto", 2.5e-5 at most) is T_s
    total = move.move_time * scale
    out = np.where(res.feasible & (out > total) & (out <= total * (1.0 + _AT_TS)), total, out)
    res = dataclasses.replace(res, min_move_time=out)
    return dataclasses.replace(res, order=time_order(res)) if move.objective == "time" else res


def time_order(res: EngineResult) -> np.ndarray:
    """The feasible candidates of ``res``, shortest move first (ties: the larger margin to 12 digits, then the
    index, as the engines order them)."""
    cand = np.flatnonzero(res.feasible)
    return cand[np.lexsort((cand, -np.round(res.margin[cand], 12), res.min_move_time[cand]))].astype(np.int64)


def shortest_warm(move: MoveSpec, catalog: CatalogArrays, factor: FloatArray, res: EngineResult, idx: np.ndarray,
                  ratio: FloatArray, t_start: FloatArray | None, r25: FloatArray, rth_total: FloatArray,
                  t_max: FloatArray, series_ratio: FloatArray | None = None,
                  inductance_too: bool = True) -> FloatArray:  # fmt: skip
    """The shortest moves [s] (the first move's time of a cycle) of the candidates ``idx`` of ``res`` at gear
    ``ratio`` (one each), each at its own cycle's winding temperature, from their ``factor`` and series resistor
    (its ohms kept).  ``t_start``: their shortest moves at ``factor`` (the paper's, or with ``L`` where the engine
    solved that; the real axis's), or None: solved here first (at another ratio).  ``inf`` where a real axis cannot
    make the move in ``T_s`` at ``ratio`` at all.  Not ``inductance_too``: the paper's move alone (a search's
    first, cheap stage)."""
    built, f0, rho_at = _setup(move, catalog, factor, res, idx, series_ratio)
    factor_of = _factor_of(move, idx, r25, rth_total, t_max)
    f = f0.copy()
    g = np.zeros(idx.size)
    slope = np.full(idx.size, np.nan)
    every = np.arange(idx.size)
    if uses_paper_engine(move):  # the paper's move first (closed form, every candidate), then the move with L
        # from there where the engine solved it (its shortest move differs by about L / R, its heat a little)
        paper, with_l, _, l_solved = _paper(move, built, res, idx, ratio, f0, rho_at)
        # (``res`` may have their moves with L, or not: solved again, the paper's, at the T_s cycle's winding)
        sel = every if t_start is None else np.flatnonzero(l_solved)
        t = np.full(idx.size, np.nan) if t_start is None else np.array(t_start, dtype=np.float64)
        t[sel] = paper(sel, f[sel], np.full(sel.size, np.nan))[0]  # (no guess: the same bits either way)
        g[:] = factor_of(every, f, paper(every, f, t, heat_only=True)[1])
        _fixed_point(f, t, g, every, lambda pos, fk, tk: _with_factor(paper, factor_of, pos, fk, tk), slope)
        sel = np.flatnonzero(l_solved & inductance_too)
        _fixed_point(f, t, g, sel, lambda pos, fk, tk: _with_factor(with_l, factor_of, pos, fk, tk), slope,
                     solve_all=True)  # fmt: skip
        return t
    axis, feasible = _axis(move, built, idx, ratio, f0, rho_at)
    if t_start is None:  # (the axis's search of the shortest move starts from a move it can make in T_s)
        t = np.full(idx.size, np.inf)
        ok = np.flatnonzero(feasible(every))
        t[ok] = axis(ok, f[ok], t[ok])[0]
    else:
        t = np.array(t_start, dtype=np.float64)
        ok = every
    g[ok] = factor_of(ok, f[ok], axis(ok, f[ok], t[ok], heat_only=True)[1])
    _fixed_point(f, t, g, ok, lambda pos, fk, tk: _with_factor(axis, factor_of, pos, fk, tk), slope)
    return t


def other_moves(move: MoveSpec, catalog: CatalogArrays, factor: FloatArray, res: EngineResult, distances: FloatArray,
                times: FloatArray, shortest: FloatArray, longest: FloatArray, r25: FloatArray, rth_total: FloatArray,
                t_max: FloatArray) -> tuple[FloatArray, FloatArray]:  # fmt: skip
    """:func:`motorsel.core.engine.other_moves`'s ``shortest`` (per candidate and distance) and ``longest`` (per
    candidate and time) moves, solved at each candidate's ``factor`` (``res``: its evaluation there, the paper's
    engine), each at its own cycle's winding temperature: :func:`refine` of the move over each distance, and the
    same fixed point for the longest distance in each time (closed form at a fixed resistance, its heat growing
    with the distance's square)."""
    shortest, longest = shortest.copy(), longest.copy()
    for col, d in enumerate(np.asarray(distances, dtype=np.float64)):
        at = dataclasses.replace(res, min_move_time=shortest[:, col])
        shortest[:, col] = refine(dataclasses.replace(move, distance=float(d)), catalog, factor, at, r25, rth_total,
                                  t_max).min_move_time  # fmt: skip
    idx = np.flatnonzero((res.reasons & np.uint32(BAD_DATA)) == 0)
    if idx.size == 0 or np.size(times) == 0:
        return shortest, longest
    built, f0, rho_at = _setup(move, catalog, factor, res, idx, None)
    _, _, longest_in, _ = _paper(move, built, res, idx, res.gear_ratio[idx], f0, rho_at)
    factor_of = _factor_of(move, idx, r25, rth_total, t_max)
    every = np.arange(idx.size)
    for col, ts in enumerate(np.asarray(times, dtype=np.float64)):
        one = longest_in(float(ts))

        def step(pos: np.ndarray, fk: FloatArray, tk: FloatArray, one: Step = one) -> tuple[FloatArray, FloatArray]:
            return _with_factor(one, factor_of, pos, fk, tk)

        f = f0.copy()
        dist, g = step(every, f, longest[idx, col])
        _fixed_point(f, dist, g, every, step, np.full(idx.size, np.nan))
        longest[idx, col] = dist
    return shortest, longest


def _setup(move: MoveSpec, catalog: CatalogArrays, factor: FloatArray, res: EngineResult, idx: np.ndarray,
           series_ratio: FloatArray | None) -> tuple[Built, FloatArray, RhoAt]:  # fmt: skip
    """The candidates ``idx`` of ``res`` built at their ``factor``, those factors, and ``rho_at(f, pos)``: their series
    resistor at factors ``f`` (its ohms kept; a ``"rho"`` ratio keeps its ratio)."""
    f0 = factor[idx]
    rho = res.rho[idx]

    def rho_at(f: FloatArray, pos: np.ndarray) -> FloatArray:
        return rho[pos] if move.series_resistance == "rho" else rho[pos] * f0[pos] / f

    return build(move, catalog, factor, idx, series_ratio), f0, rho_at


def _factor_of(move: MoveSpec, idx: np.ndarray, r25: FloatArray, rth_total: FloatArray,
               t_max: FloatArray) -> Callable[[np.ndarray, FloatArray, FloatArray], FloatArray]:  # fmt: skip
    """``of(pos, f, diss)``: the resistance factor the cycle's steady temperature gives, of the candidates
    ``idx[pos]`` whose move at factor ``f`` dissipates ``diss`` [W] on average (``f`` where that is not known)."""

    def of(pos: np.ndarray, f: FloatArray, diss: FloatArray) -> FloatArray:
        i = idx[pos]
        fine = np.isfinite(diss) & (diss >= 0.0)
        rt = ratings.rate(np.where(fine, diss, 0.0), r25[i], np.zeros(pos.size), np.zeros(pos.size),
                          np.full(pos.size, np.nan), rth_total[i], move.ambient, None, None, fine,
                          resistance_move=r25[i] * f)  # fmt: skip
        return np.where(fine, ratings.winding_factor(rt, r25[i], t_max[i]), f)

    return of


Step = Callable[..., tuple[FloatArray, FloatArray]]
"""``step(pos, f, t, heat_only=False)``: the shortest moves [s] of the positions ``pos`` at resistance factors ``f``
(``t``: a starting guess) and their average motor dissipation [W]; ``heat_only``: the dissipation of the moves in
``t`` (``t`` returned)."""


def _with_factor(step: Step, factor_of: Callable[[np.ndarray, FloatArray, FloatArray], FloatArray],
                 pos: np.ndarray, f: FloatArray, t: FloatArray) -> tuple[FloatArray, FloatArray]:  # fmt: skip
    t_new, diss = step(pos, f, t)
    return t_new, factor_of(pos, f, diss)


def _fixed_point(f: FloatArray, t: FloatArray, g: FloatArray, sel: np.ndarray,
                 step: Callable[[np.ndarray, FloatArray, FloatArray], tuple[FloatArray, FloatArray]],
                 slope: FloatArray, solve_all: bool = False) -> None:  # fmt: skip
    """The fixed point ``f = g(f)`` of the candidates ``sel`` (positions; ``f``, ``t``, ``g`` updated in place):
    ``g`` the factor that the heat of the shortest move at ``f`` gives.  From the factors ``f``, moves ``t`` and
    ``g`` given, Wegstein's steps on those moving by more than ``ALPHA_CU * WINDING_XTOL``, at most :data:`ITER`
    passes; ``step(pos, f, t)``: the moves of ``pos`` at ``f`` (``t`` a guess) and the factor their heat gives.
    ``slope`` (in place): each candidate's last secant slope of the map, NaN where none: its first step a Wegstein
    step with it (the move with the inductance from the paper's), elsewhere a plain one.  ``solve_all``: ``t`` is
    a guess (another solver's) and ``g`` not known: every candidate is solved first at its ``f``."""
    if sel.size == 0:
        return
    f_old, g_old = f[sel].copy(), g[sel].copy()
    tol = thermal.ALPHA_CU * ratings.WINDING_XTOL
    first = np.ones(sel.size, dtype=bool)
    on_map = np.full(sel.size, not solve_all)  # (f, g) a point of the map (its move solved), the last one too
    last_on = np.zeros(sel.size, dtype=bool)
    for _ in range(ITER):
        act = np.flatnonzero((np.abs(g[sel] - f[sel]) > tol) | (first & solve_all))
        if act.size == 0:
            break
        pos = sel[act]
        fa, ga = f[pos], g[pos]
        secant = on_map[act] & last_on[act]  # the secant through two points of the map, else the slope kept
        q = np.where(secant, ratings.secant_slope(fa, ga, f_old[act], g_old[act]), slope[pos])
        slope[pos] = q
        nxt = fa + (ga - fa) / (1.0 - np.where(np.isnan(q), 0.0, q))
        if solve_all:  # solved first where they are (their ``g`` is not yet known)
            nxt = np.where(first[act], fa, nxt)
        first[act] = False
        last_on[act] = on_map[act]
        on_map[act] = True
        f_old[act], g_old[act] = fa, ga
        f[pos] = nxt
        t_new, g_new = step(pos, nxt, t[pos])
        solved = np.isfinite(t_new) & (t_new > 0.0)  # (none at that winding: the last move stands, and the search)
        t[pos] = np.where(solved, t_new, t[pos])
        g[pos] = np.where(solved, g_new, nxt)


def _paper(move: MoveSpec, built: Built, res: EngineResult, idx: np.ndarray, ratio: FloatArray, f0: FloatArray,
           rho_at: RhoAt) -> tuple[Step, Step, Callable, np.ndarray]:  # fmt: skip
    """The paper engine's :data:`Step` of the candidates ``pos`` (positions in ``idx``; ``built`` made at their
    factors ``f0``): the paper's move, the move with the winding inductance, ``longest(ts)``: the step of the
    longest distance in ``ts`` (with ``L`` where it is solved; its ``t`` the distance), and where ``res`` solved
    the move with it; at ``ratio``."""
    inertia = built.params.inertia
    eta = theory.eta_from_gear(ratio, inertia, move.load_inertia)
    ome = theory.one_minus_eta_from_gear(ratio, inertia, move.load_inertia)
    l_solved = (built.params.inductance > 0.0) & ((res.unchecked[idx] & INDUCTANCE_NEGLECTED) == 0)

    def cands(pos: np.ndarray, f: FloatArray) -> Candidates:  # at the ratio solved (a free gear's too)
        p = rescaled(built.take(pos), f / f0[pos], move).params
        return dataclasses.replace(p, ratio=ratio[pos], free=np.zeros(pos.size, dtype=bool))

    def paper(pos: np.ndarray, f: FloatArray, t: FloatArray, heat_only: bool = False) -> tuple[FloatArray, FloatArray]:
        c, r = cands(pos, f), rho_at(f, pos)
        if not heat_only:
            t = shortest_time(c, eta[pos], ome[pos], ratio[pos], r, move.distance, move)
        ok = np.isfinite(t) & (t > 0.0)
        op = operating_point(c, eta[pos], ome[pos], ratio[pos], r, np.where(ok, t, 1.0), move.distance, move)
        return t, np.where(ok, op["motor_dissipation_avg"], np.nan)

    def with_l(pos: np.ndarray, f: FloatArray, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        c, r = cands(pos, f), rho_at(f, pos)
        diss = np.full(pos.size, np.nan)
        t_l, ok = inductance.shortest_time(c, ratio[pos], r, move.distance, move, t, diss)
        again = np.flatnonzero(~ok)
        if again.size:  # from T_s, where the move with L was solved: the guess's move with L may not be (a
            # strongly underdamped winding the solver does not verify, whose paper move fails where its move with L
            # does not: its shortest move was the paper's, 0.64 s for a feasible 0.15 s move)
            d_a = np.full(again.size, np.nan)
            t_a, ok_a = inductance.shortest_time(c.take(again), ratio[pos][again], r[again], move.distance, move,
                                                 np.full(again.size, move.move_time), d_a)  # fmt: skip
            t_l[again], ok[again], diss[again] = t_a, ok_a, d_a
        return np.where(ok, t_l, np.nan), np.where(ok, diss, np.nan)

    def longest(ts: float) -> Step:
        def step(pos: np.ndarray, f: FloatArray, _: FloatArray) -> tuple[FloatArray, FloatArray]:
            c, r, g = cands(pos, f), rho_at(f, pos), ratio[pos]
            op = operating_point(c, eta[pos], ome[pos], g, r, ts, 1.0, move)  # (over 1 rad: scaled below)
            lk = np.flatnonzero(l_solved[pos])
            if lk.size:
                op_l, ok = inductance.operating_point(c.take(lk), g[lk], r[lk], ts, 1.0, move)
                op = {k: v.copy() for k, v in op.items()}
                for k, v in op_l.items():
                    if k in op and np.ndim(op[k]) == 1:
                        op[k][lk] = np.where(ok, v, op[k][lk])
            dist = longest_distance(c, None, None, g, r, ts, move, op=op)
            return dist, op["motor_dissipation_avg"] * dist * dist

        return step

    return paper, with_l, longest, l_solved


def _axis(move: MoveSpec, built: Built, idx: np.ndarray, ratio: FloatArray, f0: FloatArray,
          rho_at: RhoAt) -> tuple[Step, Callable]:  # fmt: skip
    """The real-axis engine's :data:`Step` (as :func:`_paper`), and ``feasible(pos)``: whether the move in ``T_s``
    is within every limit at the factors ``f0``."""
    from motorsel.core.axis_checks import Setup, checks, shortest

    def setup(pos: np.ndarray, f: FloatArray) -> Setup:
        return Setup(move, rescaled(built.take(pos), f / f0[pos], move), rho_at(f, pos))

    def step(pos: np.ndarray, f: FloatArray, t: FloatArray, heat_only: bool = False) -> tuple[FloatArray, FloatArray]:
        s = setup(pos, f)
        every = np.arange(pos.size)
        if not heat_only:
            t = shortest(s, s.take(every), ratio[pos])
        ok = np.isfinite(t) & (t > 0.0)
        diss = checks(s, s.take(every), ratio[pos], np.where(ok, t, move.move_time))["dissipation"]
        return t, np.where(ok, diss, np.nan)

    def feasible(pos: np.ndarray) -> np.ndarray:
        s = setup(pos, f0[pos])
        return checks(s, s.take(np.arange(pos.size)), ratio[pos], move.move_time)["reasons"] == 0

    return step, feasible


__all__ = ["ITER", "other_moves", "refine", "shortest_warm", "time_order"]
