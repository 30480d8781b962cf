"""Load the catalogue from the database into the engine's numpy arrays (:class:`CatalogArrays`).

Plain SQL selects straight into numpy, one query per table: the ~1,000 motors and ~2,900 gearheads row by
row, the ~85,000 compatibility pairs as one text cell (SQLite, PostgreSQL) parsed by numpy; then the pair
arrays are built by numpy indexing (no ORM objects).
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

import numpy as np

from motorsel.core.catalog_arrays import CatalogArrays, GearheadPairArrays, MotorArrays

if TYPE_CHECKING:
    from sqlalchemy.engine import Engine

_MOTOR_TEXT = ("vendor", "part_number", "name", "kind")
_GH_TEXT = ("vendor", "part_number", "kind")
# The float columns read are exactly the arrays' float fields (one list to keep, not two).
_MOTOR_FLOAT = tuple(f.name for f in dataclasses.fields(MotorArrays) if f.name not in ("id", *_MOTOR_TEXT, "flagged"))
_GH_FLOAT = tuple(
    f.name for f in dataclasses.fields(GearheadPairArrays) if f.name not in ("motor_index", "gearhead_id", *_GH_TEXT)
)


def _floats(rows: list[tuple], start: int, n: int) -> list[np.ndarray]:
    if not rows:
        return [np.empty(0, dtype=np.float64) for _ in range(n)]
    # None -> nan via float array of objects
    block = np.array([r[start : start + n] for r in rows], dtype=object)
    block[block == None] = np.nan  # noqa: E711  (elementwise comparison)
    block = block.astype(np.float64)
    return [np.ascontiguousarray(block[:, j]) for j in range(n)]


def _texts(rows: list[tuple], start: int, n: int) -> list[np.ndarray]:
    out = []
    for j in range(n):
        col = np.empty(len(rows), dtype=object)
        col[:] = [("" if r[start + j] is None else r[start + j]) for r in rows]
        out.append(col)
    return out


# The compatibility table as one text cell "m,g,m,g,...": one row instead of ~85,000 (a DBAPI row costs about
# 0.6 us to fetch and another 0.2 us to turn into numpy; the text is parsed by numpy in C).  Other dialects
# fetch the rows.
_PAIRS_AGGREGATE = {
    "sqlite": "group_concat(CAST(motor_id AS TEXT) || ',' || CAST(gearhead_id AS TEXT), ',')",
    "postgresql": "string_agg(CAST(motor_id AS TEXT) || ',' || CAST(gearhead_id AS TEXT), ',')",
}


def _pair_ids(cur, dialect: str) -> np.ndarray:
    """The (motor_id, gearhead_id) rows of ``compatibility`` as an ``(n, 2)`` int64 array, sorted by motor id,
    then gearhead id."""
    agg = _PAIRS_AGGREGATE.get(dialect)
    if agg is None:
        cur.execute("SELECT motor_id, gearhead_id FROM compatibility ORDER BY motor_id, gearhead_id")
        rows = cur.fetchall()
        return np.array(rows, dtype=np.int64).reshape(len(rows), 2)
    cur.execute(f"SELECT count(*), {agg} FROM compatibility")
    n, text = cur.fetchone()
    ids = np.fromstring(text or "", dtype=np.int64, sep=",") if n else np.empty(0, dtype=np.int64)
    if ids.size != 2 * n:  # pragma: no cover - an id that is not an integer cannot be stored
        raise ValueError(f"compatibility: read {ids.size} ids for {n} pairs")
    pairs = ids.reshape(n, 2)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]


def load_catalog(engine: Engine, *, vendors: list[str] | None = None, include_flagged: bool = True) -> CatalogArrays:
    """Read every motor and every compatible motor-gearhead pair into :class:`CatalogArrays` (SI).

    Parameters
    ----------
    engine
        Engine of a catalogue database at the current schema revision.
    vendors
        Only motors (and their pairs) of these vendors; None for all.
    include_flagged
        Include motors that failed a consistency check (their ``flagged`` entry is True).

    Returns
    -------
    CatalogArrays
        Motors ordered by database id; pairs ordered by motor, then gearhead id.  ``nan`` = not given.
    """
    cols = ", ".join(("id", *_MOTOR_TEXT, *_MOTOR_FLOAT, "flagged"))
    where = []
    params: list = []
    if vendors:
        where.append("vendor IN (" + ", ".join("?" for _ in vendors) + ")")
        params += list(vendors)
    if not include_flagged:
        where.append("NOT flagged")
    sql_where = (" WHERE " + " AND ".join(where)) if where else ""
    raw = engine.raw_connection()
    try:
        paramstyle = engine.dialect.paramstyle
        mark = "?" if paramstyle == "qmark" else "%s"
        cur = raw.cursor()
        cur.execute(f"SELECT {cols} FROM motors{sql_where.replace('?', mark)} ORDER BY id", tuple(params))
        mrows = cur.fetchall()
        cur.execute("SELECT id, " + ", ".join((*_GH_TEXT, *_GH_FLOAT)) + " FROM gearheads ORDER BY id")
        grows = cur.fetchall()
        pairs_arr = _pair_ids(cur, engine.dialect.name)
        cur.close()
    finally:
        raw.close()

    n_text = len(_MOTOR_TEXT)
    n_float = len(_MOTOR_FLOAT)
    motor_id = np.fromiter((r[0] for r in mrows), dtype=np.int64, count=len(mrows))
    texts = _texts(mrows, 1, n_text)
    floats = _floats(mrows, 1 + n_text, n_float)
    flagged = np.fromiter((bool(r[-1]) for r in mrows), dtype=np.bool_, count=len(mrows))
    motors = MotorArrays(
        id=motor_id,
        **dict(zip(_MOTOR_TEXT, texts, strict=True)),
        **dict(zip(_MOTOR_FLOAT, floats, strict=True)),
        flagged=flagged,
    )

    gh_id = np.fromiter((r[0] for r in grows), dtype=np.int64, count=len(grows))
    gh_text = _texts(grows, 1, len(_GH_TEXT))
    gh_float = _floats(grows, 1 + len(_GH_TEXT), len(_GH_FLOAT))
    p_motor, p_gh = pairs_arr[:, 0], pairs_arr[:, 1]
    # keep the pairs whose motor was loaded (vendor / flagged filters)
    m_pos = np.searchsorted(motor_id, p_motor)
    m_pos_c = np.minimum(m_pos, max(len(motor_id) - 1, 0))
    keep = (m_pos < len(motor_id)) & (motor_id[m_pos_c] == p_motor) if len(motor_id) else np.zeros(len(p_motor), bool)
    g_pos = np.searchsorted(gh_id, p_gh[keep])
    pairs = GearheadPairArrays(
        motor_index=m_pos[keep].astype(np.int64),
        gearhead_id=p_gh[keep],
        **{name: arr[g_pos] for name, arr in zip(_GH_TEXT, gh_text, strict=True)},
        **{name: arr[g_pos] for name, arr in zip(_GH_FLOAT, gh_float, strict=True)},
    )
    return CatalogArrays(motors=motors, pairs=pairs)
