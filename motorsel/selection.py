"""The ranking as a library call: a move and a catalogue in, a :class:`RankResult` out.

For notebooks::

    from motorsel.selection import rank
    result = rank("data/examples/pick_and_place.toml")      # default catalogue database
    result.to_dataframe().head()
    result.rejected_by_reason()

``rank`` reads the move (a move file, a :class:`~motorsel.move.MoveRequest`, a
:class:`~motorsel.core.engine.MoveSpec` or the tables of a move file as a dict), loads the catalogue (the
default database, a database URL, or :class:`~motorsel.core.catalog_arrays.CatalogArrays` you built),
applies the move's ``[filter]``, runs the vectorised engine (:func:`motorsel.core.engine.evaluate`) once over
every candidate, and keeps the arrays.  Presentation (tables, JSON, spreadsheets) works from the result
(:mod:`motorsel.rank_result`, re-exported here).  All values are SI.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from motorsel.core import engine as eng
from motorsel.core.catalog_arrays import CatalogArrays, GearheadPairArrays, MotorArrays
from motorsel.move import CatalogFilter, MoveRequest, load_move, override, parse_move
from motorsel.rank_result import AXIS_KEYS, CANDIDATE_KEYS, EXTRA_KEYS, UNITS, RankResult
from motorsel.rank_screen import evaluated_spec, screen

if TYPE_CHECKING:
    from motorsel.catalog.stamp import CatalogStamp

_T = TypeVar("_T", MotorArrays, GearheadPairArrays)


# --------------------------------------------------------------------------------------------------
# The call
# --------------------------------------------------------------------------------------------------


def rank(
    move: MoveRequest | eng.MoveSpec | Mapping[str, Any] | str | Path,
    catalog: CatalogArrays | str | None = None,
    *,
    include_infeasible: bool = False,
    top: int | None = None,
    progress: bool = False,
    **overrides: Any,
) -> RankResult:
    """Rank every motor, motor + gearhead and direct-coupled motor of a catalogue for one move.

    Parameters
    ----------
    move : MoveRequest, MoveSpec, dict, str or Path
        A move file path, its tables as a dict (``{"load": {"inertia": "1.2 kg*cm^2", ...}}``: read as a move
        file, so a dimensional quantity needs its unit and a bare number such as ``1.2e-4`` is an error), a
        parsed :class:`~motorsel.move.MoveRequest`, or an SI :class:`~motorsel.core.engine.MoveSpec` (the way
        to pass SI numbers).
    catalog : CatalogArrays, str or None
        The catalogue: None = the default database (``$MOTORSEL_DB`` or the user data file, created and
        filled with the bundled catalogues on first use); a SQLAlchemy URL; or arrays built by hand.
    include_infeasible : bool
        List the rejected candidates too (after the feasible ones, with their reasons).
    top : int, optional
        How many candidates to list (0 = all); default the move's ``[rank] top``.
    progress : bool
        Show a progress bar on stderr if the default database is being filled on first use.
    **overrides
        SI values replacing the move's settings: any :class:`MoveSpec` field (``objective="peak"``,
        ``voltage_max=24.0``, ``kinds=("gear",)``, ``series_resistance="auto"``...) or
        :class:`~motorsel.move.CatalogFilter` field (``vendors=("maxon",)``, ``max_mass=0.5``...), or a setting
        of the ranking: ``margin=0.2`` (the headroom every checked limit keeps), ``allow_unchecked=True``
        (candidates with limits not checked among the checked ones), ``expand=True`` (every coupling of a motor
        as its own row, not one row per motor).  ``kinds`` given here is asked for: with ``"gear"`` in it the
        ideal gear is ranked as rows too (it is always evaluated, for each motor's ``required_ratio``).

    Returns
    -------
    RankResult
    """
    request = as_request(move)
    if top is not None:
        overrides["top"] = top
    if overrides:
        request = override(request, **overrides)
    arrays = catalog if isinstance(catalog, CatalogArrays) else load_catalog(catalog, progress=progress)
    filtered, removed = apply_filter(arrays, request.filter)
    result = screen(request, eng.evaluate(evaluated_spec(request), filtered))
    return RankResult(request, filtered, result, include_infeasible=include_infeasible, filtered_out=removed,
                      catalog_stamp=getattr(arrays, "stamp", None), move_text=_move_text(request.source))  # fmt: skip


@dataclasses.dataclass(frozen=True)
class StampedCatalog(CatalogArrays):
    """Catalogue arrays read from a database, with what the database was (:class:`CatalogStamp`): the URL
    without its password, the imported files and their checksum, each motor's price currency."""

    stamp: CatalogStamp | None = None


def _move_text(source: str) -> str | None:
    """The text of the move file ``source`` (None when the move did not come from a readable file)."""
    try:
        path = Path(source)
        return path.read_text(encoding="utf-8") if source and path.is_file() else None
    except (OSError, UnicodeDecodeError, ValueError):
        return None


def as_request(move: MoveRequest | eng.MoveSpec | Mapping[str, Any] | str | Path) -> MoveRequest:
    """Any accepted form of a move (see :func:`rank`) as a :class:`MoveRequest`."""
    if isinstance(move, MoveRequest):
        return move
    if isinstance(move, eng.MoveSpec):  # kinds other than the default are asked for: the ideal gear listed if there
        return MoveRequest(spec=move, ideal_rows="gear" in move.kinds and move.kinds != eng.COUPLINGS)
    if isinstance(move, str | Path):
        return load_move(move)
    if isinstance(move, Mapping):
        return parse_move(move, source="<dict>")
    raise TypeError(f"rank(move=...): expected a move file path, a dict, a MoveRequest or a MoveSpec, not {move!r}")


def load_catalog(
    db: str | None = None, *, progress: bool | Callable[[str, int, int, str], None] = False
) -> CatalogArrays:
    """Load the whole catalogue from a database (None = the default one, bootstrapped on first use).

    ``progress``: a callback ``(label, done, total, item)`` for the first-use import, True for plain lines on
    stderr, False for none.  The arrays are a :class:`StampedCatalog`: its ``stamp`` says which database and
    files they came from (the export's stamp sheet) and each motor's price currency.
    """
    from motorsel.catalog import load as catalog_load
    from motorsel.catalog.db import open_engine
    from motorsel.catalog.stamp import read_stamp

    engine = open_engine(db, bootstrap=True, progress=progress, create=False)
    try:
        arrays = catalog_load.load_catalog(engine)
        return StampedCatalog(arrays.motors, arrays.pairs, stamp=read_stamp(engine))
    finally:
        engine.dispose()


def apply_filter(catalog: CatalogArrays, flt: CatalogFilter) -> tuple[CatalogArrays, dict[str, int]]:
    """The catalogue restricted by ``flt``; pairs whose motor is left out go too.

    Returns
    -------
    (CatalogArrays, dict)
        The filtered arrays (motor indices of the pairs renumbered) and ``{"motors": n, "pairs": m}``
        left out.
    """
    if not flt.active:
        return catalog, {"motors": 0, "pairs": 0}
    m, p = catalog.motors, catalog.pairs
    keep_m = np.ones(len(m), dtype=bool)
    if flt.vendors:
        wanted = {v.casefold() for v in flt.vendors}
        keep_m &= np.array([str(v).casefold() in wanted for v in m.vendor], dtype=bool)
    if flt.motor_kinds:
        wanted = {v.casefold() for v in flt.motor_kinds}
        keep_m &= np.array([str(v).casefold() in wanted for v in m.kind], dtype=bool)
    if flt.max_mass is not None:
        keep_m &= np.asarray(m.mass <= flt.max_mass)  # nan (unknown) compares False: left out
    if flt.max_price is not None:
        keep_m &= np.asarray(m.price <= flt.max_price)
    keep_p = keep_m[p.motor_index] if len(p) else np.zeros(0, dtype=bool)
    if flt.gearhead_kinds and len(p):
        wanted = {v.casefold() for v in flt.gearhead_kinds}
        keep_p &= np.array([str(v).casefold() in wanted for v in p.kind], dtype=bool)
    if flt.max_mass is not None and len(p):
        keep_p &= np.asarray(m.mass[p.motor_index] + p.mass <= flt.max_mass)
    new_index = np.cumsum(keep_m) - 1
    motors = _subset(m, keep_m)
    pairs = _subset(p, keep_p)
    pairs = dataclasses.replace(pairs, motor_index=new_index[pairs.motor_index].astype(np.int64))
    removed = {"motors": int(len(m) - np.count_nonzero(keep_m)), "pairs": int(len(p) - np.count_nonzero(keep_p))}
    return CatalogArrays(motors=motors, pairs=pairs), removed


def _subset(arrays: _T, mask: np.ndarray) -> _T:
    return dataclasses.replace(arrays, **{f.name: getattr(arrays, f.name)[mask] for f in dataclasses.fields(arrays)})


def empty_catalog() -> CatalogArrays:
    """A catalogue with no motors and no pairs (for tests and filters that leave nothing)."""
    f = np.zeros(0)
    o = np.zeros(0, dtype=object)
    i = np.zeros(0, dtype=np.int64)
    motors = MotorArrays(
        id=i, vendor=o, part_number=o, name=o, kind=o, flagged=np.zeros(0, dtype=bool),
        **{k.name: f for k in dataclasses.fields(MotorArrays) if k.name not in {
            "id", "vendor", "part_number", "name", "kind", "flagged"}},
    )  # fmt: skip
    pairs = GearheadPairArrays(
        motor_index=i, gearhead_id=i, vendor=o, part_number=o, kind=o,
        **{k.name: f for k in dataclasses.fields(GearheadPairArrays) if k.name not in {
            "motor_index", "gearhead_id", "vendor", "part_number", "kind"}},
    )  # fmt: skip
    return CatalogArrays(motors=motors, pairs=pairs)


__all__: Sequence[str] = [  # RankResult and its keys live in rank_result and are part of this module's interface
    "AXIS_KEYS", "CANDIDATE_KEYS", "EXTRA_KEYS", "UNITS", "RankResult", "apply_filter", "as_request", "load_catalog",
    "rank",
]  # fmt: skip
