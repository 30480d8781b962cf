"""The optimal move beside the prescribed profiles a vendor tool would check, for one candidate.

Same motor, same gear ratio, same move (distance and time), same load, losses and supply: the time-optimal
move the engine solved (:mod:`motorsel.core.moves.bangbang`) against a 1/3-1/3-1/3 trapezoid and a triangle
(:mod:`motorsel.core.moves.profile`, exact closed forms), each with the supply voltage and current it needs,
its peak and RMS motor torque, peak speed, energy and copper loss, and the shortest move each can make
within the supply voltage and the drive's current limit -- for the optimal move that of a servo drive, since a
prescribed profile needs a current-controlled drive to follow it (the paper's voltage drive draws a current
spike at the reversal that can make its own shortest move longer than a profile's).  The optimal move is
then never longer than a prescribed one (tested): this is by how much.

Every distinct move is compared: the one move of the file, both directions of ``direction = "both"``, each move
of a duty cycle (moves that are the same -- the six equal steps of an indexing table -- once), each with its own
distance, time and load.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from motorsel.core import axis_profile
from motorsel.core import engine as eng
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.core.cycle import legs
from motorsel.core.engine_axis import SolvedMove, solved_moves
from motorsel.core.moves import bangbang, profile_fit
from motorsel.core.moves import profile as prof
from motorsel.explain.curves import inductive_move

PROFILES: tuple[tuple[str, prof.Profile], ...] = (
    ("trapezoid 1/3", prof.Profile(kind="trapezoid", accel_fraction=1.0 / 3.0)),
    ("triangle", prof.Profile(kind="triangle")),
)
_GRID = 64  # times per solve of the shortest optimal move's search
_ROUNDS = 8  # most grids (each narrows the bracket 63-fold: 1e3 to 1e-9 in ln T takes 6)


def _optimal_shortest(sm: SolvedMove, distance: float, t_s: float, k_lim: float, i_max: float | None) -> float:
    """The shortest optimal move within the supply voltage on a servo drive with the current limit ``i_max``
    (None: none), to 1e-9 in ``ln T``: the feasible move in ``[T_s / 1000, T_s]`` found on grids of
    :data:`_GRID` times in ``ln T``, each solved in one call and each spanning the last one's bracket around
    the first feasible time (feasibility falls monotonically as the move gets shorter)."""
    f = sm.forces

    def ok(t: np.ndarray) -> np.ndarray:
        r = bangbang.solve(sm.motor, sm.chain, distance, t, k_max=k_lim, hold=f.hold, static_friction=f.static_friction,
                           current_max=i_max, tables=False)  # fmt: skip
        return (r.reasons == 0) & (r.k <= k_lim * (1.0 + 1e-12))

    if not bool(ok(np.array([t_s]))[0]):
        return math.nan
    lo, hi = math.log(t_s) - math.log(1e3), math.log(t_s)  # lo: infeasible (tested in the first grid); hi: feasible
    for k in range(_ROUNDS):
        if hi - lo < 1e-9:
            break
        x = np.linspace(lo, hi, _GRID + 1)[(0 if k == 0 else 1) : -1]  # (hi is known; lo too after the first)
        good = ok(np.exp(x))
        if k == 0 and good[0]:  # feasible down to T_s / 1000 (where the search stops)
            return math.exp(x[0])
        j = int(np.argmax(good)) if good.any() else x.size  # the first feasible time
        lo, hi = (x[j - 1] if j > 0 else lo), (x[j] if j < x.size else hi)
    return math.exp(hi)


def compare(spec: eng.MoveSpec, one: CatalogArrays, res: eng.EngineResult) -> dict[str, Any]:
    """``{"direction", "rows": {name: {...}}, "moves": [...]}`` for the one candidate of ``one`` (evaluated as
    ``res``; SI).  ``direction`` / ``rows``: the first move; ``moves``: every distinct move in order, each
    ``{"moves": [names], "distance" [m or rad], "move_time" [s], "rows"}`` (``names``: the move's name --
    ``"up"``/``"down"``, or the cycle's ``"1"``, ``"2"``, ... -- and those of the later moves that are the
    same; a move without one to compare, a jam, is left out; ``"direction"``: ``"up"`` or ``"down"``, the
    way it goes).  Each row has ``voltage`` [V], ``peak_current`` [A], ``peak_torque`` and ``rms_torque``
    [N m, motor], ``peak_speed`` [rad/s, motor], ``energy_drawn`` and ``copper_loss`` [J] and ``shortest``
    [s] (None where the move cannot be made within the supply; None for any value that is not finite).
    Empty where the candidate has no move.  For a file that prescribes a profile the optimal move is solved
    for the comparison at the same ratio and winding (the engine ranked the profile), and the file's own profile
    is a column of its own where it is not one of :data:`PROFILES`."""
    aspec = eng.as_axis(spec)
    own = axis_profile.of(aspec)
    if own is not None:  # the candidate was ranked on the profile: its optimal move, for the comparison
        aspec = dataclasses.replace(aspec, profile="optimal")
    valid, moves = solved_moves(aspec, one, res.gear_ratio, res.rho, eng.resistance_factor(res, one))
    if valid.size == 0:
        return {}
    u_lim = float(res.voltage_limit[0])
    out: list[dict[str, Any]] = []
    seen: dict[tuple, dict[str, Any]] = {}
    for leg in legs(aspec):
        if leg.key in seen:
            seen[leg.key]["moves"].append(leg.name)
            continue
        # the leg's own time where the first move takes spec.move_time (every move of a cycle as written)
        rows = _rows(moves[leg.name], spec, leg.distance, leg.move_time, u_lim, _columns(own))
        if rows is None:  # (this move has none to compare)
            continue
        seen[leg.key] = {"moves": [leg.name], "direction": leg.direction, "distance": leg.distance,
                         "move_time": leg.move_time, "rows": rows}  # fmt: skip
        out.append(seen[leg.key])
    if not out:
        return {}
    with_l = _inductive_optimal(spec, one, res)
    if with_l is not None:  # the paper's engine solved this move with the inductance: its numbers, not L = 0's
        out[0]["rows"]["optimal"].update(with_l)
    return {"direction": out[0]["moves"][0], "rows": out[0]["rows"], "moves": out}


def _inductive_optimal(spec: eng.MoveSpec, one: CatalogArrays, res: eng.EngineResult) -> dict[str, float | None] | None:
    """The optimal column's numbers (all but ``shortest``) for a candidate whose move the paper's engine solved
    with the winding inductance (:mod:`motorsel.core.inductance`): the move the header and the limits show.  The
    loaded solver the comparison uses otherwise neglects ``L``: on a strongly underdamped winding its plugging
    spike (121 A for the Allied Motion MF0150075_300V on ``pick_and_place``) stood beside the engine's 37.7 A.
    None where the engine used the paper's move (no ``L``, or below the share that solves it)."""
    lm = inductive_move(spec, one, res) if eng.uses_paper_engine(spec) else None
    if lm is None:
        return None
    kt = lm["k_t"]  # the engine's k_t = Q_mo R / V_n
    vals = {
        "voltage": lm["voltage"],
        "peak_current": lm["peak_current"],
        "peak_torque": kt * lm["peak_current"],
        "rms_torque": kt * lm["rms_current"],
        "peak_speed": lm["peak_speed"],
        "energy_drawn": lm["energy_drawn"],
        "copper_loss": lm["copper_loss"],
    }
    return {k: (v if math.isfinite(v) else None) for k, v in vals.items()}


_Columns = tuple[tuple[str, prof.Profile], ...]


def _columns(own: prof.Profile | None) -> _Columns:
    """:data:`PROFILES`, and the file's own profile where it is another one."""
    if own is None or any(own == p for _, p in PROFILES) or (own.kind == "triangle"):
        return PROFILES
    return (*PROFILES, (f"this file's {own.kind}", own))


def _rows(sm: SolvedMove, spec: eng.MoveSpec, distance: float, t_s: float, u_lim: float,
          columns: _Columns = PROFILES) -> dict[str, dict[str, float | None]] | None:  # fmt: skip
    """The comparison's rows for one move (``sm``, solved over ``distance`` in ``t_s``); None where it has no
    move (a jam, non-physical data)."""
    r = sm.result
    if int(r.reasons[0]) & (bangbang.JAM | bangbang.BAD_INPUT):
        return None
    m = sm.motor
    v_n, res_ohm = float(m.nominal_voltage[0]), float(m.resistance[0])
    kt = float(m.torque_constant[0])
    k_lim = u_lim / v_n
    i_max = spec.current_max
    rows: dict[str, dict[str, float]] = {}
    # over the move's own duration: T_s, or the floor of a servo drive that cannot make it in T_s (CLAMP: the move
    # at the limit throughout, which takes longer; over T_s its RMS read above its peak)
    rms_i = math.sqrt(float(r.copper_loss[0]) / res_ohm / max(float(r.stop_time[0]), t_s))
    tq = np.abs(kt * np.concatenate([r.accel_current[:, 0], r.brake_current[:, 0]]))
    rows["optimal"] = {
        "voltage": float(r.k[0]) * v_n,
        "peak_current": float(r.peak_current[0]),
        "peak_torque": float(np.max(tq)),
        "rms_torque": kt * rms_i,
        "peak_speed": float(r.peak_speed[0]),
        "energy_drawn": float(r.energy_drawn[0]),
        "copper_loss": float(r.copper_loss[0]),
        # a prescribed profile needs a current-controlled drive to follow it: the fair optimal is the servo's,
        # the time-optimal move under both the supply and the current limit (the voltage drive's plugging
        # spike can make its own shortest move longer than a profile's)
        "shortest": _optimal_shortest(sm, distance, t_s, k_lim, i_max),
    }
    for name, p in columns:
        pr = prof.evaluate(p, m, sm.chain, distance, t_s, resistance=res_ohm)
        short = profile_fit.shortest_time(p, m, sm.chain, distance, u_lim,
                                          current_max=i_max if i_max is not None else math.inf,
                                          resistance=res_ohm, t_guess=t_s)  # fmt: skip
        rows[name] = {
            "voltage": float(pr.peak_voltage[0]),
            "peak_current": float(pr.peak_current[0]),
            "peak_torque": float(pr.peak_torque[0]),
            "rms_torque": float(pr.rms_torque[0]),
            "peak_speed": float(pr.peak_speed[0]),
            "energy_drawn": float(pr.energy_drawn[0]),
            "copper_loss": float(pr.copper_loss[0]),
            "shortest": float(short[0]) if np.isfinite(short[0]) else math.nan,
        }
    # JSON-safe: a value the move cannot give (no feasible shortest move, an extreme input) is None
    return {n: {k: (v if math.isfinite(v) else None) for k, v in row.items()} for n, row in rows.items()}


__all__ = ["PROFILES", "compare"]
