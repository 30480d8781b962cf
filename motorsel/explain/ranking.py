"""Which coupling ``explain`` shows, and where the candidate stands in ``motorsel rank``'s ranking.

Explain evaluates the whole ranking of the move once (:func:`ranking`), as ``motorsel rank`` does: the
motor's row there is explain's default coupling (:func:`ranked_coupling`), and the candidate's place, both
among the candidates (``--expand``) and among the motors (one row per motor), is reported
(:func:`place_in_ranking`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from motorsel.core import engine as eng
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.move import MoveRequest
from motorsel.rank_screen import evaluated_spec, groups, listed_kinds, screen
from motorsel.selection import apply_filter

Ranking = tuple[CatalogArrays, eng.EngineResult]


@dataclass(frozen=True)
class Coupling:
    """Which coupling to explain: ``kind`` ``"gear"`` (free ideal gear, or ``ratio`` fixed), ``"gearhead"``
    (``gearhead_vendor``, ``gearhead_part_number``) or ``"direct"``."""

    kind: str = "gear"
    ratio: float | None = None
    gearhead_vendor: str | None = None
    gearhead_part_number: str | None = None


def ranking(request: MoveRequest, arrays: CatalogArrays) -> Ranking:
    """``motorsel rank``'s evaluation of ``request``: the filtered catalogue and the screened result; without the
    shortest moves (``min_move_time`` 0) but under the ``"time"`` objective, whose order they are: the verdicts
    and the order are the same (``tests/test_engine.py``), and the place is all explain takes from it."""
    filtered, _ = apply_filter(arrays, request.filter)
    spec = evaluated_spec(request)
    return filtered, screen(request, eng.evaluate(spec, filtered, shortest=spec.objective == "time"))


def _motor_in(filtered: CatalogArrays, arrays: CatalogArrays, mi: int) -> int | None:
    fm = np.flatnonzero(np.asarray(filtered.motors.id) == arrays.motors.id[mi])
    return int(fm[0]) if fm.size else None


def ranked_coupling(request: MoveRequest, ranked: Ranking, arrays: CatalogArrays, mi: int) -> Coupling | None:
    """The motor ``mi``'s best coupling in ``ranked`` (its row in ``motorsel rank``); None where the ranking
    lists none of the motor's couplings (infeasible, flagged, filtered out)."""
    filtered, res = ranked
    fm = _motor_in(filtered, arrays, mi)
    if fm is None:
        return None
    codes = [eng.COUPLINGS.index(k) for k in listed_kinds(request)]
    mine = res.order[(res.motor_index[res.order] == fm) & np.isin(res.coupling[res.order], codes)]
    if mine.size == 0:
        return None
    kind = eng.COUPLINGS[int(res.coupling[mine[0]])]
    if kind == "gearhead":
        p, j = filtered.pairs, int(res.pair_index[mine[0]])
        return Coupling("gearhead", gearhead_vendor=str(p.vendor[j]), gearhead_part_number=str(p.part_number[j]))
    return Coupling(kind)


def free_gear_rated_power(ranked: Ranking, arrays: CatalogArrays, mi: int) -> float | None:
    """The rated power motor ``mi`` needs on its free gear in ``ranked`` (the reference of a real axis's ``fit``,
    :func:`motorsel.core.engine_axis._fit`); None where the ranking has no such row (the motor filtered out)."""
    filtered, res = ranked
    fm = _motor_in(filtered, arrays, mi)
    if fm is None:
        return None
    row = np.flatnonzero((res.motor_index == fm) & (res.coupling == eng.COUPLINGS.index("gear")))
    p = float(res.required_rated_power[row[0]]) if row.size else np.nan
    return p if np.isfinite(p) and p > 0.0 else None


def place_in_ranking(request: MoveRequest, ranked: Ranking, arrays: CatalogArrays, mi: int, pi: int,
                     coupling: Coupling) -> dict[str, Any]:  # fmt: skip
    """Where motor ``mi`` with ``coupling`` (``pi``: its pair, -1 for none) stands in ``ranked``:

    ``rank`` / ``ranked_among``: its place among the feasible candidates ranked (``motorsel rank --expand``;
    None where rank does not list it: infeasible, flagged, filtered out, or a coupling rank does not evaluate
    such as a fixed ``--ratio``); ``motor_rank`` / ``motors_ranked``: its motor's place among the motors ranked
    (one row per motor; None where none of its couplings is ranked); ``best_of_motor``: this coupling is the
    motor's row; ``more_couplings``: the motor's other feasible couplings ranked."""
    filtered, res = ranked
    g = groups(res, len(filtered.motors))
    out: dict[str, Any] = {"rank": None, "ranked_among": len(res.order), "motor_rank": None,
                           "motors_ranked": len(g.heads), "best_of_motor": False, "more_couplings": 0}  # fmt: skip
    fm = _motor_in(filtered, arrays, mi)
    if fm is None:
        return out
    in_motor = np.flatnonzero(res.motor_index == fm)
    if in_motor.size and g.motor_rank[in_motor[0]] > 0:
        out["motor_rank"] = int(g.motor_rank[in_motor[0]])
        out["more_couplings"] = int(np.count_nonzero(res.motor_index[res.order] == fm))  # (this one not ranked)
    if coupling.kind not in listed_kinds(request) or (coupling.kind == "gear" and coupling.ratio is not None):
        return out
    hit = (res.coupling == eng.COUPLINGS.index(coupling.kind)) & (res.motor_index == fm)
    if coupling.kind == "gearhead":
        fp = np.flatnonzero(
            (np.asarray(filtered.pairs.gearhead_id) == arrays.pairs.gearhead_id[pi])
            & (np.asarray(filtered.pairs.motor_index) == fm)
        )
        hit &= np.isin(res.pair_index, fp)
    where = np.flatnonzero(np.isin(res.order, np.flatnonzero(hit)))
    if where.size:
        j = int(res.order[where[0]])
        out["rank"] = int(where[0]) + 1
        out["best_of_motor"] = bool(g.best[j])
        out["more_couplings"] -= 1
    return out
