"""The result of a ranking as data: :class:`RankResult` (the inputs, the filtered catalogue and the engine's
arrays) and the keys and SI units of its rows.

:func:`motorsel.selection.rank` builds it; tables, JSON, spreadsheets and pictures are rendered from it
(candidates as dicts or a DataFrame, the rejections counted and worded with their values).  All values are SI.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from motorsel.core import engine as eng
from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.margin_text import percent
from motorsel.move import MoveRequest
from motorsel.rank_keys import (
    _BITS,
    _FLOAT_KEYS,
    _LIMIT_WORDS,
    AXIS_KEYS,
    CANDIDATE_KEYS,
    CYCLE_KEYS,
    CYCLE_MOVE_KEYS,
    DIRECTION_KEYS,
    EXTRA_KEYS,
    LIMIT_NAMES,
    RATING_KEYS,
    REASON_TEXT,
    UNITS,
)
from motorsel.rank_screen import MARGIN, Groups, groups, listed, listed_kinds, rejected_order

_CYCLE_TOTALS = ("energy_in", "energy_returned", "energy_copper", "energy_series", "energy_load", "energy_losses",
                 "shunt_energy", "shunt_power", "bus_voltage_peak")  # fmt: skip

if TYPE_CHECKING:
    import pandas as pd

    from motorsel.catalog.stamp import CatalogStamp

@dataclass(frozen=True, repr=False)
class RankResult:
    """The outcome of :func:`rank`: the inputs, the (filtered) catalogue and the engine's arrays.

    In a notebook it shows as a few lines (``repr``: the move, the counts, the #1 with its key numbers) or as
    an HTML table of the first rows with units in the headers (:mod:`motorsel.notebook`).

    Attributes
    ----------
    request : MoveRequest
        The move, filter and display settings used.
    catalog : CatalogArrays
        The catalogue after the move's ``[filter]`` (the engine's indices point into it).
    engine : EngineResult
        One entry per candidate evaluated (SI arrays), with ``order`` = feasible candidates best first.
    include_infeasible : bool
        Whether :attr:`candidates` lists the rejected candidates too (after the feasible ones).
    filtered_out : dict
        How many motors and gearhead pairs the filter left out: ``{"motors": n, "pairs": m}``.
    catalog_stamp : CatalogStamp or None
        The database and files the catalogue came from, each motor's price currency (None for arrays built
        by hand: then ``price_currency`` is None).
    move_text : str or None
        The move file's text as read for the ranking (None when the move was not a file).
    """

    request: MoveRequest
    catalog: CatalogArrays
    engine: eng.EngineResult
    include_infeasible: bool = False
    filtered_out: Mapping[str, int] = dataclasses.field(default_factory=lambda: {"motors": 0, "pairs": 0})
    catalog_stamp: CatalogStamp | None = None
    move_text: str | None = None

    # ---- display ------------------------------------------------------------------------------
    def __repr__(self) -> str:
        from motorsel.notebook import rank_repr

        return rank_repr(self)

    def _repr_html_(self) -> str:
        from motorsel.notebook import rank_html

        return rank_html(self)

    # ---- counts -------------------------------------------------------------------------------
    @property
    def move(self) -> eng.MoveSpec:
        """The move and drive limits (SI) the engine evaluated."""
        return self.request.spec

    @property
    def top(self) -> int:
        """How many candidates :attr:`candidates` lists (0 = all)."""
        return self.request.top

    @property
    def evaluated(self) -> int:
        """Number of candidates evaluated of the couplings ranked (the ideal gear, evaluated for every motor's
        ``required_ratio``, counts only when it is ranked as rows)."""
        return int(np.count_nonzero(self._listed))

    @property
    def feasible(self) -> int:
        """Number of feasible candidates of the couplings ranked as rows (the ideal gear only when asked for)."""
        return int(np.count_nonzero(self.engine.feasible & self._listed))

    @functools.cached_property
    def _listed(self) -> np.ndarray:
        return listed(self.request, self.engine)

    @functools.cached_property
    def _order(self) -> np.ndarray:
        """The engine's ``order`` restricted to the couplings ranked (already so after :func:`screen`)."""
        order = np.asarray(self.engine.order, dtype=np.int64)
        return order[self._listed[order]]

    @functools.cached_property
    def _rejected(self) -> np.ndarray:
        """The listed rejected candidates, closest to feasible first (:func:`motorsel.rank_screen.rejected_order`)."""
        return rejected_order(self.engine, self._listed)

    @functools.cached_property
    def groups(self) -> Groups:
        """The ranking by motor (:func:`motorsel.rank_screen.groups`): each candidate's motor rank, whether it
        is its motor's best coupling, the count of the motor's other couplings of the same standing, the
        required ratio."""
        return groups(dataclasses.replace(self.engine, order=self._order), len(self.catalog.motors), self._rejected)

    @property
    def motors_ranked(self) -> int:
        """Number of motors with at least one feasible listed coupling."""
        return len(self.groups.heads)

    @property
    def load_power(self) -> float:
        """``P_l = 8 N_ls^2 I_l / T_s^3`` [W] (Eq. 31); for a linear axis ``8 x^2 m / T_s^3`` of its mass."""
        m = self.move
        inertia = m.axis.mass if m.axis is not None and m.axis.linear else m.load_inertia
        return 8.0 * m.distance**2 * inertia / m.move_time**3

    def rejected_by_reason(self) -> dict[str, int]:
        """How many candidates each reason rejected (a candidate with several reasons counts for each).

        Returns
        -------
        dict
            Reason label (:data:`motorsel.core.engine.REASON_TEXT`) -> count, most frequent first; only
            reasons that occurred.
        """
        return self._count_bits(self.engine.reasons[self._listed])

    def unchecked_by_reason(self) -> dict[str, int]:
        """How many candidates had each check left unchecked because the catalogue lacks its data."""
        return self._count_bits(self.engine.unchecked[self._listed])

    def _count_bits(self, masks: np.ndarray) -> dict[str, int]:
        counts = {REASON_TEXT[b]: int(np.count_nonzero(masks & np.uint32(b))) for b in _BITS}
        return dict(sorted(((k, v) for k, v in counts.items() if v), key=lambda kv: (-kv[1], kv[0])))

    # ---- which rows ---------------------------------------------------------------------------
    def indices(self, top: int | None = None) -> np.ndarray:
        """Candidate indices in display order: feasible best first, then (with ``include_infeasible``) the
        rejected ones, closest to feasible (largest margin) first -- by default one per motor, its best coupling
        (a motor with no feasible coupling: its closest to feasible; none for a motor already listed feasible),
        ``request.expand``: every coupling; cut to ``top`` (default :attr:`top`; 0 = all)."""
        g = self.groups
        expand = self.request.expand
        idx = np.asarray(self._order if expand else g.heads, dtype=np.int64)
        if self.include_infeasible:
            idx = np.concatenate([idx, self._rejected if expand else g.rejected_heads])
        n = self.top if top is None else top
        return idx if n == 0 else idx[:n]

    def member_indices(self, top: int | None = None) -> np.ndarray:
        """The candidates of the JSON and the exports: the rows of :meth:`indices` and, when grouped by motor,
        every other coupling of the same standing of each motor shown, after its best (``best_of_motor``
        False): the other feasible ones of a ranked motor, the other rejected ones of a motor with none."""
        idx = self.indices(top)
        if self.request.expand:
            return idx
        ok = self.engine.feasible[idx]
        return np.concatenate([self._members(idx[ok], self._order), self._members(idx[~ok], self._rejected)])

    def _members(self, heads: np.ndarray, order: np.ndarray) -> np.ndarray:
        """The candidates of ``order`` whose motor is one of ``heads``' motors, grouped in the order of
        ``heads`` (each head first in its group: it is its motor's first in ``order``)."""
        mi = self.engine.motor_index
        where = np.full(len(self.catalog.motors), -1, dtype=np.int64)
        where[mi[heads]] = np.arange(len(heads))
        place = where[mi[order]]
        return order[place >= 0][np.argsort(place[place >= 0], kind="stable")]

    @property
    def rows(self) -> list[dict[str, Any]]:
        """The table's rows (:meth:`indices`: one per motor unless ``expand``) as dicts with the JSON keys, SI."""
        return self._records(self.indices(), extra=False)

    @property
    def candidates(self) -> list[dict[str, Any]]:
        """The listed candidates (see :meth:`member_indices`) as dicts with exactly the JSON keys, SI."""
        return self._records(self.member_indices(), extra=False)

    def candidate(self, i: int) -> dict[str, Any]:
        """Candidate ``i`` (an engine index) as a dict with the JSON keys."""
        return self._records(np.array([i], dtype=np.int64), extra=True)[0]

    # ---- tables -------------------------------------------------------------------------------
    def columns(self, idx: np.ndarray, *, extra: bool = True) -> dict[str, list[Any]]:
        """Column lists for candidates ``idx`` (engine indices): the JSON keys (:data:`CANDIDATE_KEYS`, then a real
        axis's :data:`AXIS_KEYS` and ``up`` / ``down``); ``extra`` is kept for callers (every column is a JSON key)."""
        r = self.engine
        m = self.catalog.motors
        p = self.catalog.pairs
        mi = r.motor_index[idx]
        pi = r.pair_index[idx]
        has_gh = pi >= 0
        pis = np.where(has_gh, pi, 0)
        feasible = r.feasible[idx]
        rank_of = np.zeros(len(r), dtype=np.int64)
        rank_of[self._order] = np.arange(1, len(self._order) + 1)
        ranks = rank_of[idx]

        def gh(arr: np.ndarray) -> list[Any]:
            if len(p) == 0:
                return [None] * len(idx)
            vals = arr[pis]
            return [str(v) if h else None for v, h in zip(vals, has_gh, strict=True)]

        cols: dict[str, list[Any]] = {
            "rank": [int(k) if f and k > 0 else None for k, f in zip(ranks, feasible, strict=True)],
            "vendor": [str(v) for v in m.vendor[mi]],
            "part_number": [str(v) for v in m.part_number[mi]],
            "coupling": [eng.COUPLINGS[int(c)] for c in r.coupling[idx]],
            "gearhead_vendor": gh(p.vendor),
            "gearhead_part_number": gh(p.part_number),
        }
        for key, _ in CANDIDATE_KEYS:
            if key in _FLOAT_KEYS:
                cols[key] = _floats(getattr(r, key)[idx])
        # a gearhead's input speed is the motor's: its peak (0 for other couplings)
        cols["gearhead_input_speed"] = _floats(np.where(has_gh, r.peak_speed[idx], 0.0))
        cols["feasible"] = [bool(f) for f in feasible]
        cols["reasons"] = [self._reason_texts(int(i)) for i in idx]
        cols["unchecked"] = [[REASON_TEXT[b] for b in _BITS if int(r.unchecked[i]) & b] for i in idx]
        cols["binding_limit"] = self.binding_limits(idx)
        cols["name"] = [str(v) for v in m.name[mi]]
        g = self.groups
        cols["required_ratio"] = _floats(g.required_ratio[idx])
        cols["motor_rank"] = [int(k) if k > 0 else None for k in g.motor_rank[idx]]
        cols["best_of_motor"] = [bool(b) for b in g.best[idx]]
        cols["more_couplings"] = [int(k) for k in g.more[idx]]
        cols["gearhead_kind"] = gh(p.kind)
        currency = self.catalog_stamp.currency if self.catalog_stamp is not None else {}
        cols["price_currency"] = [
            currency.get(int(k)) if math.isfinite(v) else None for k, v in zip(m.id[mi], cols["price"], strict=True)
        ]
        out = {k: cols[k] for k, _ in CANDIDATE_KEYS}
        rt = r.ratings
        if rt is not None:
            out["drive_mode"] = [self.move.drive_mode] * len(idx)
            out["profile"] = [self.move.profile] * len(idx)
            for key, _ in RATING_KEYS[2:]:
                out[key] = _floats(getattr(rt, key)[idx])
        ax = r.axis
        if ax is not None:
            for key, _ in AXIS_KEYS:
                out[key] = _floats(getattr(ax, key)[idx])
            if ax.cycle is not None:
                out["cycle"] = self._cycle_records(idx)
            else:
                for direction, values in ax.directions.items():
                    out[direction] = [{k: float(v[i]) for k, v in values.items()} for i in idx]
        return out

    def _cycle_records(self, idx: np.ndarray) -> list[dict[str, Any]]:
        """Each candidate's ``cycle`` object (:data:`CYCLE_KEYS`, its ``moves`` :data:`CYCLE_MOVE_KEYS`)."""
        cyc = self.engine.axis.cycle  # type: ignore[union-attr]
        names = list(cyc.moves)
        rise = self.engine.winding_temperature_rise
        known = np.isfinite(self.engine.winding_rise_limit)
        out = []
        for i in idx:
            rec: dict[str, Any] = {k: float(getattr(cyc, k)[i]) for k in _CYCLE_TOTALS}
            rec["period"] = float(cyc.period[i])
            rec["peak_winding_temperature"] = float(self.move.ambient + rise[i]) if known[i] else None
            rec["bus_over_voltage"] = bool(cyc.bus_over_voltage[i])
            rec["binding_move"] = int(cyc.binding[i]) + 1
            rec["moves"] = [{k: float(cyc.moves[n][k][i]) for k, _ in CYCLE_MOVE_KEYS} for n in names]
            out.append({k: rec[k] for k, _ in CYCLE_KEYS})
        return out

    def binding_limits(self, idx: np.ndarray) -> list[str | None]:
        """The binding limit of candidates ``idx`` (engine indices): the checked limit with the least relative
        headroom ``(limit - value) / limit``, by name (:data:`LIMIT_NAMES`); the engine's ``margin`` is that
        headroom.  A limit without a finite value (not given, not checked) never binds; None when no limit is
        finite or the catalogue data are non-physical (``BAD_DATA``: no operating point).  Ties go to the
        first limit in the order of :data:`LIMIT_NAMES`.  The overdrive rule (above the nominal voltage without
        the data to check the winding) is a rejection, not a headroom: it is in ``reasons``, never here.
        """
        r = self.engine
        best = np.full(len(idx), np.inf)
        which = np.full(len(idx), -1, dtype=np.int64)
        for j, bit in enumerate(LIMIT_NAMES):
            if bit == eng.CURRENT and self.move.drive_mode == "servo":  # the move runs at it: not a headroom
                continue
            value_name, limit_name = eng.REASON_ARRAYS[bit]
            value = np.asarray(getattr(r, value_name)[idx], dtype=np.float64)
            limit = np.asarray(getattr(r, limit_name)[idx], dtype=np.float64)
            finite = np.isfinite(limit)
            with np.errstate(divide="ignore", invalid="ignore"):
                head = np.where(finite, (limit - value) / np.where(finite, limit, 1.0), np.inf)
            tighter = head < best
            best = np.where(tighter, head, best)
            which = np.where(tighter, j, which)
        names = list(LIMIT_NAMES.values())
        bad = (r.reasons[idx] & np.uint32(eng.BAD_DATA)) != 0
        return [None if w < 0 or b else names[w] for w, b in zip(which, bad, strict=True)]

    def _records(self, idx: np.ndarray, *, extra: bool) -> list[dict[str, Any]]:
        cols = self.columns(idx, extra=extra)
        keys = list(cols)
        return [dict(zip(keys, row, strict=True)) for row in zip(*cols.values(), strict=True)]

    def reason_texts(self, i: int) -> list[str]:
        """Why candidate ``i`` (an engine index) was rejected, with the values: ``[]`` when feasible."""
        return self._reason_texts(i)

    def _reason_texts(self, i: int) -> list[str]:
        r = self.engine
        mask = int(r.reasons[i])
        out: list[str] = []
        for b in _BITS:
            if not mask & b:
                continue
            if b == MARGIN:
                out.append(self._margin_text(i))
            elif b in eng.REASON_ARRAYS and b in _LIMIT_WORDS:
                value_name, limit_name = eng.REASON_ARRAYS[b]
                word, unit, f = _LIMIT_WORDS[b]
                value = float(getattr(r, value_name)[i]) * f
                limit = float(getattr(r, limit_name)[i]) * f
                shown_value, shown_limit = _num(value), _num(limit)
                digits = 4
                while shown_value == shown_limit and digits <= 12:  # "3.65 W > 3.65 W": show the digits that differ
                    shown_value, shown_limit = f"{value:.{digits}g}", f"{limit:.{digits}g}"
                    digits += 1
                out.append(f"{word} {shown_value} {unit} > {shown_limit} {unit}")
            else:
                out.append(REASON_TEXT[b])
        return out

    def _margin_text(self, i: int) -> str:
        """``margin 4.24% < 10% on average motor dissipation (3.16 W of 3.3 W)``: the binding limit's headroom
        (as the table's margin column, rounded down: :func:`motorsel.margin_text.percent`), the one required, and
        the value against the limit."""
        r = self.engine
        name = self.binding_limits(np.array([i], dtype=np.int64))[0]
        bit = next((b for b, n in LIMIT_NAMES.items() if n == name), None)
        have, need = percent(float(r.margin[i])), f"{100 * self.request.margin:.3g}%"  # as the header says it
        if bit is None:
            return f"margin {have} < {need}"
        value_name, limit_name = eng.REASON_ARRAYS[bit]
        _, unit, f = _LIMIT_WORDS[bit]
        value, limit = float(getattr(r, value_name)[i]) * f, float(getattr(r, limit_name)[i]) * f
        text = f"margin {have} < {need} on {name} ({_num(value)} {unit} of {_num(limit)} {unit})"
        if self.move.series_resistance == "auto" and float(r.rho[i]) > 0:
            text += "; the auto series resistance just meets the limits: give a fixed rho or a smaller margin"
        return text

    def to_dataframe(self, *, all_candidates: bool = False, unit_names: bool = False) -> pd.DataFrame:
        """The listed candidates as a pandas DataFrame, SI.

        The columns are the JSON keys (so ``df["peak_current"]`` is ``candidates[i]["peak_current"]``,
        :data:`CANDIDATE_KEYS`); a real axis adds its keys
        (:data:`AXIS_KEYS`), and each direction's move of ``direction = "both"`` in columns ``up.voltage``,
        ``down.peak_current``, ... (:data:`DIRECTION_KEYS`).

        The units: ``df.attrs["units"]`` maps every column to its SI unit ("" for dimensionless and text), and
        with ``unit_names=True`` the unit is in the column's name as well: ``peak_current [A]``,
        ``peak_speed [rad/s]``, ``T_m [s]`` (dimensionless and text columns keep their bare name).

        Parameters
        ----------
        all_candidates : bool
            Every candidate of the couplings ranked (the ideal gear only when asked for), feasible ones first
            in rank order (ignores ``top`` and the grouping by motor).
        unit_names : bool
            Put each column's SI unit in its name, ``key [unit]``.

        Returns
        -------
        pandas.DataFrame
            One row per candidate, in display order; ``rank`` is a nullable integer (``<NA>`` when rejected).
        """
        import pandas as pd

        if all_candidates:
            r = self.engine
            idx = np.concatenate([self._order, np.flatnonzero(~r.feasible & self._listed)])
        else:
            idx = self.member_indices()
        cols, units = self.flat_columns(idx)
        df = pd.DataFrame(cols)
        df["rank"] = df["rank"].astype("Int64")
        si = {k: units[k] for k in df.columns}
        if unit_names:
            df.columns = [f"{k} [{u}]" if u else k for k, u in si.items()]
        df.attrs["units"] = {name: u for name, u in zip(df.columns, si.values(), strict=True)}
        return df

    def flat_columns(self, idx: np.ndarray) -> tuple[dict[str, list[Any]], dict[str, str]]:
        """:meth:`columns` of candidates ``idx`` with each direction's move spread into columns ``up.voltage``,
        ``down.peak_current``, ..., and the SI unit of every column (a rotary axis's ``peak_force`` is a torque
        [N*m] and its ``peak_linear_speed`` a speed [rad/s]).  The one layout of the DataFrame and the CSV and
        spreadsheet exports."""
        cols = self.columns(idx)
        units = {k: UNITS.get(k, "") for k in cols}
        ax = self.move.axis
        if ax is not None and not ax.linear:
            units.update({"peak_force": "N*m", "peak_linear_speed": "rad/s"})
        for i, rec in enumerate(cols.pop("cycle", None) or ()):  # cycle.period, ..., cycle.1.voltage, ...
            for key, unit in CYCLE_KEYS[:-1]:
                cols.setdefault(f"cycle.{key}", []).append(rec[key])
                units[f"cycle.{key}"] = unit
            for j, m in enumerate(rec["moves"], start=1):
                for key, unit in CYCLE_MOVE_KEYS:
                    name = f"cycle.{j}.{key}"
                    if name not in cols:  # (not setdefault: its default, a list of i Nones, was built every time)
                        cols[name] = [None] * i
                    cols[name].append(m[key])
                    units[name] = unit
        units.pop("cycle", None)
        for direction in ("up", "down"):
            values = cols.pop(direction, None)
            units.pop(direction, None)
            if values is None:
                continue
            for key, unit in DIRECTION_KEYS:
                cols[f"{direction}.{key}"] = [float(v.get(key, math.nan)) for v in values]
                units[f"{direction}.{key}"] = unit
        return cols, units

    def move_dict(self) -> dict[str, Any]:
        """The move's inputs in SI (the ``"move"`` object of the JSON output)."""
        d = dataclasses.asdict(self.move)
        d["kinds"] = list(d["kinds"])
        d["load_power"] = self.load_power
        f = dataclasses.asdict(self.request.filter)
        d["filter"] = {k: list(v) if isinstance(v, tuple) else v for k, v in f.items()}
        d["top"] = self.top
        d["source"] = self.request.source
        req = self.request
        d.update(margin=req.margin, allow_unchecked=req.allow_unchecked, expand=req.expand,
                 ranked_kinds=list(listed_kinds(req)))  # fmt: skip
        return d

    def to_json_dict(self) -> dict[str, Any]:
        """``{"move": {...SI inputs...}, "evaluated": N, "feasible": M, "rejected_by_reason": {...},
        "unchecked_by_reason": {...}, "filtered_out": {"motors": n, "pairs": m}, "candidates": [...]}``; each
        candidate has every key of :data:`CANDIDATE_KEYS` (``docs/output.md`` explains them: the margin and the
        binding limit, the unchecked limits, name, mass, price and its currency...), a real axis's
        :data:`AXIS_KEYS` and, for ``direction = "both"``, ``up`` and ``down``.

        Non-finite floats stay as they are here (``inf`` for an unknown limit); the CLI writes them as
        ``null``.
        """
        return {
            "move": self.move_dict(),
            "evaluated": self.evaluated,
            "feasible": self.feasible,
            "rejected_by_reason": self.rejected_by_reason(),
            "unchecked_by_reason": self.unchecked_by_reason(),
            "filtered_out": dict(self.filtered_out),
            "candidates": self.candidates,
        }


def _floats(a: np.ndarray) -> list[float]:
    return [float(v) for v in np.asarray(a, dtype=np.float64)]


def _num(x: float) -> str:
    if not math.isfinite(x):
        return "∞" if x > 0 else str(x)
    return f"{x:.3g}" if abs(x) < 1000 else f"{x:.0f}"


__all__ = [
    "AXIS_KEYS", "CANDIDATE_KEYS", "DIRECTION_KEYS", "EXTRA_KEYS", "LIMIT_NAMES", "REASON_TEXT", "UNITS", "RankResult",
]  # fmt: skip
