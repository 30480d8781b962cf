"""Finding parts in the catalogue: a motor's compatible gearheads, and a search by name, series or part number.

Read-only views for ``motorsel catalog gearheads`` and ``motorsel catalog search``; everything returned is plain
data (dicts and lists, SI values) ready for JSON or a table.

How text is matched (:func:`text_matches`): both the search text and each catalogue text are folded to lower
case and stripped of everything but letters and digits, so ``EC-max16``, ``ecmax 16`` and ``EC-MAX 16`` all find
"EC-max 16 Ø16 mm, ...".  A number is matched whole (``EC 6`` does not find "EC 60 flat", nor ``16`` the "160"
of "EC-max 160"), except at the start of a part number, where the text may be its beginning (``5979`` finds
part 597974).
"""

from __future__ import annotations

import difflib
from typing import TYPE_CHECKING, Any, Literal

from motorsel.errors import CatalogError, InputError
from motorsel.safetext import shown

if TYPE_CHECKING:
    from sqlalchemy.engine import Engine

#: The gearhead values listed by :func:`compatible_gearheads` (SI; the catalogue's own names).
GEARHEAD_COLUMNS: tuple[str, ...] = (
    "kind", "stages", "ratio", "efficiency", "max_intermittent_torque", "max_continuous_torque", "inertia", "mass",
    "max_continuous_input_speed", "max_intermittent_input_speed",
)  # fmt: skip

#: The values each search hit carries besides its names (SI), per table.
SEARCH_VALUES: dict[str, tuple[str, ...]] = {
    "motor": ("nominal_voltage", "stall_torque", "no_load_speed"),
    "gearhead": ("ratio", "efficiency", "max_intermittent_torque"),
}


# --------------------------------------------------------------------------------------------------
# Matching text
# --------------------------------------------------------------------------------------------------


def normalize(text: str) -> str:
    """``text`` folded to lower case with only its letters and digits kept (``"EC-max 16"`` -> ``"ecmax16"``).

    Two numbers that only a space or a sign kept apart stay apart (``"45 12"`` -> ``"45|12"``), so that a
    number is never read as longer than it is.
    """
    out: list[str] = []
    gap = False
    for ch in str(text).casefold():
        if ch.isalnum():
            if gap and out and out[-1].isdigit() and ch.isdigit():
                out.append("|")
            out.append(ch)
            gap = False
        else:
            gap = True
    return "".join(out)


def text_matches(query: str, text: str, *, prefix_number: bool = False) -> bool:
    """Whether normalized ``query`` occurs in ``text`` (see :func:`normalize`) without cutting a number.

    ``prefix_number``: a match at the very start of ``text`` may end inside a number (part numbers).
    """
    q, t = normalize(query), normalize(text)
    if not q:
        return False
    start = t.find(q)
    while start != -1:
        end = start + len(q)
        cuts_start = q[0].isdigit() and start > 0 and t[start - 1].isdigit()
        cuts_end = q[-1].isdigit() and end < len(t) and t[end].isdigit() and not (prefix_number and start == 0)
        if not (cuts_start or cuts_end):
            return True
        start = t.find(q, start + 1)
    return False


# --------------------------------------------------------------------------------------------------
# A motor's gearheads
# --------------------------------------------------------------------------------------------------


def compatible_gearheads(engine: Engine, vendor: str, part_number: str) -> dict[str, Any]:
    """Motor ``vendor part_number`` (vendor case-insensitive) and every gearhead the catalogue lists for it.

    Returns
    -------
    dict
        ``{"motor": {vendor, part_number, name, kind}, "gearheads": [{vendor, part_number, kind, stages, ratio,
        efficiency, max_intermittent_torque, max_continuous_torque, inertia, mass, max_continuous_input_speed,
        max_intermittent_input_speed}, ...]}``, SI values (None: not given), the
        gearheads by ratio (then vendor and part number).

    Raises
    ------
    CatalogError
        No such motor (with the closest part numbers of that vendor, or the vendors, suggested), or the part is
        a gearhead.
    """
    from sqlalchemy import func, select

    from motorsel.catalog.models import Compatibility, Gearhead, Motor

    with engine.connect() as conn:
        row = conn.execute(
            select(Motor.id, Motor.vendor, Motor.part_number, Motor.name, Motor.kind).where(
                func.lower(Motor.vendor) == vendor.lower(), Motor.part_number == part_number
            )
        ).first()
        if row is None:
            _no_motor(conn, vendor, part_number)
        cols = [Gearhead.vendor, Gearhead.part_number, *(Gearhead.__table__.c[c] for c in GEARHEAD_COLUMNS)]
        sel = (
            select(*cols)
            .join(Compatibility, Compatibility.gearhead_id == Gearhead.id)
            .where(Compatibility.motor_id == row.id)
        )
        gearheads = [dict(r) for r in conn.execute(sel).mappings()]
    gearheads.sort(key=lambda g: (g["ratio"] if g["ratio"] is not None else float("inf"), g["vendor"].casefold(),
                                  g["part_number"]))  # fmt: skip
    motor = {"vendor": row.vendor, "part_number": row.part_number, "name": row.name or "", "kind": row.kind or ""}
    return {"motor": motor, "gearheads": gearheads}


def _no_motor(conn: Any, vendor: str, part_number: str) -> None:
    """Raise the CatalogError for a motor that is not in the catalogue, saying what is."""
    from sqlalchemy import func, select

    from motorsel.catalog.browse import _vendors
    from motorsel.catalog.models import Gearhead, Motor

    gearhead = conn.execute(
        select(Gearhead.vendor).where(
            func.lower(Gearhead.vendor) == vendor.lower(), Gearhead.part_number == part_number
        )
    ).first()
    if gearhead is not None:
        raise CatalogError(
            f"{gearhead.vendor} {shown(part_number)} is a gearhead, not a motor; give a motor's part number "
            "(find motors with `motorsel catalog search TEXT`)"
        )
    parts = [p for (p,) in conn.execute(select(Motor.part_number).where(func.lower(Motor.vendor) == vendor.lower()))]
    if not parts:
        vendors = _vendors(conn)
        close = difflib.get_close_matches(vendor.casefold(), [v.casefold() for v in vendors], n=1, cutoff=0.6)
        named = next((v for v in vendors if close and v.casefold() == close[0]), None)
        hint = f"did you mean {named!r}? " if named else ""
        raise CatalogError(
            f"no motor of vendor {shown(vendor)} in the catalogue; {hint}"
            f"vendors: {', '.join(vendors) if vendors else '(none: empty)'}"
        )
    name = conn.execute(select(Motor.vendor).where(func.lower(Motor.vendor) == vendor.lower())).scalar()
    close = [p for p in parts if normalize(p) == normalize(part_number)]
    close += [p for p in difflib.get_close_matches(part_number, parts, n=3, cutoff=0.6) if p not in close]
    hint = f"; did you mean {', '.join(close[:3])}?" if close else ""
    raise CatalogError(
        f"no {name} motor with part number {shown(part_number)} in the catalogue{hint} "
        "(find parts with `motorsel catalog search TEXT`)"
    )


# --------------------------------------------------------------------------------------------------
# Search
# --------------------------------------------------------------------------------------------------

#: The texts of an entry a search looks at, in the order a hit names them.
SEARCH_FIELDS: tuple[str, ...] = ("part number", "name", "series")


def search(
    engine: Engine,
    text: str,
    *,
    table: Literal["motor", "gearhead", "all"] = "all",
    vendor: str | None = None,
) -> list[dict[str, Any]]:
    """Motors and gearheads whose part number, name or series matches ``text`` (see :func:`text_matches`).

    Each text is also tried with the vendor in front (``maxon EC-max 16``).

    Parameters
    ----------
    engine
        The catalogue database.
    text
        What to look for.
    table
        ``"motor"``, ``"gearhead"`` or ``"all"``.
    vendor
        Only entries of this vendor (case-insensitive).

    Returns
    -------
    list of dict
        ``{table, vendor, part_number, kind, name, series, matched, <values>}`` per hit, where ``matched`` lists
        the fields that matched and ``<values>`` are :data:`SEARCH_VALUES` (SI).  An exact part number comes
        first, then motors before gearheads, by vendor, name and part number.

    Raises
    ------
    InputError
        ``text`` holds no letter or digit.
    """
    from sqlalchemy import func, select

    from motorsel.catalog.layout import Layouts, stored_extra
    from motorsel.catalog.models import Gearhead, Motor

    if not normalize(text):
        raise InputError(f"search text {shown(text)}: holds no letter or digit; give a name, series or part number")
    hits: list[dict[str, Any]] = []
    with engine.connect() as conn:
        layouts = Layouts(conn)
        for name, model in (("motor", Motor), ("gearhead", Gearhead)):
            if table not in ("all", name):
                continue
            cols = [model.vendor, model.part_number, model.kind, model.name, model.extra, model.batch_id]
            sel = select(*cols, *(model.__table__.c[c] for c in SEARCH_VALUES[name]))
            if vendor:
                sel = sel.where(func.lower(model.vendor) == vendor.lower())
            for row in conn.execute(sel).mappings().all():
                extra = row["extra"]
                if isinstance(extra, list):  # layout 3 (motorsel.catalog.layout)
                    extra = stored_extra(extra, layouts(row["batch_id"])[0])
                series = (extra or {}).get("series") or ""
                texts = {"part number": row["part_number"], "name": row["name"] or "", "series": str(series)}
                matched = [
                    field
                    for field, value in texts.items()
                    if value
                    and (
                        text_matches(text, value, prefix_number=field == "part number")
                        or text_matches(text, f"{row['vendor']} {value}")
                    )
                ]
                if matched:
                    hit = {"table": name, "vendor": row["vendor"], "part_number": row["part_number"],
                           "kind": row["kind"] or "", "name": row["name"] or "", "series": str(series),
                           "matched": matched}  # fmt: skip
                    hit.update({c: row[c] for c in SEARCH_VALUES[name]})
                    hits.append(hit)
    q = normalize(text)
    hits.sort(key=lambda h: (normalize(h["part_number"]) != q, h["table"] != "motor", h["vendor"].casefold(),
                             h["name"].casefold(), h["part_number"]))  # fmt: skip
    return hits
