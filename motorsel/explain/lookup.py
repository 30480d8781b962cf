"""Finding the motor and the gearhead :func:`motorsel.explain.explain` is asked about, with close names suggested,
and the motor's database row (its original text and units)."""

from __future__ import annotations

import difflib
import shlex
from typing import Any

import numpy as np

from motorsel.core.catalog_arrays import CatalogArrays
from motorsel.errors import CatalogError


def find_motor(catalog: CatalogArrays, vendor: str, part_number: str) -> int:
    """Index of motor ``vendor part_number`` (vendor case-insensitive) in ``catalog.motors``.

    Raises
    ------
    CatalogError
        No such motor (with close part numbers of that vendor suggested, or the vendors listed).
    """
    m = catalog.motors
    v = vendor.casefold()
    same_vendor = np.array([str(x).casefold() == v for x in m.vendor], dtype=bool)
    hits = np.flatnonzero(same_vendor & np.array([str(x) == part_number for x in m.part_number], dtype=bool))
    if hits.size:
        return int(hits[0])
    if not same_vendor.any():
        vendors = sorted({str(x) for x in m.vendor})
        raise CatalogError(
            f"no motor of vendor {vendor!r} in the catalogue; vendors: {', '.join(vendors) if vendors else '(none)'}"
        )
    parts = [str(x) for x in m.part_number[same_vendor]]
    close = difflib.get_close_matches(part_number, parts, n=3, cutoff=0.6)
    hint = f"; did you mean {', '.join(close)}?" if close else ""
    raise CatalogError(f"no {vendor} motor with part number {part_number!r} in the catalogue{hint}")


def find_pair(catalog: CatalogArrays, motor_index: int, vendor: str, part_number: str) -> int:
    """Index into ``catalog.pairs`` of gearhead ``vendor part_number`` paired with motor ``motor_index``.

    Raises
    ------
    CatalogError
        No such gearhead in the catalogue, or it is not listed as compatible with the motor (the compatible
        ones are suggested).
    """
    p = catalog.pairs
    m = catalog.motors
    mine = np.flatnonzero(np.asarray(p.motor_index) == motor_index)
    v = vendor.casefold()
    for i in mine:
        if str(p.vendor[i]).casefold() == v and str(p.part_number[i]) == part_number:
            return int(i)
    who = f"{m.vendor[motor_index]} {m.part_number[motor_index]}"
    listing = "`motorsel catalog gearheads " + shlex.join([str(m.vendor[motor_index]), str(m.part_number[motor_index])])
    listing += "`"
    # the arrays hold the gearheads of the pairs: one that fits no motor is not a part rank could use either
    listed = {str(p.part_number[i]) for i in range(len(p)) if str(p.vendor[i]).casefold() == v}
    if part_number not in listed:
        close = difflib.get_close_matches(part_number, sorted(listed), n=3, cutoff=0.6)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        if not listed:
            vendors = sorted({str(x) for x in p.vendor}, key=str.casefold)
            near = difflib.get_close_matches(v, [x.casefold() for x in vendors], n=1, cutoff=0.6)
            hint = "; " + "".join(f"did you mean {x!r}? " for x in vendors if near and x.casefold() == near[0])
            hint += f"gearhead vendors: {', '.join(vendors) if vendors else '(none)'}"
        raise CatalogError(
            f"no such gearhead: {vendor} {part_number} is not in the catalogue{hint} (the gearheads of motor "
            f"{who}: {listing})"
        )
    if mine.size == 0:
        raise CatalogError(
            f"gearhead {vendor} {part_number} is not compatible with motor {who}: the catalogue lists no "
            "compatible gearhead for this motor (use --ratio G for an ideal gear, or --direct)"
        )
    parts = [str(p.part_number[i]) for i in mine if str(p.vendor[i]).casefold() == v]
    close = difflib.get_close_matches(part_number, parts, n=3, cutoff=0.6)
    hint = f"; closest compatible: {', '.join(close)}" if close else ""
    raise CatalogError(
        f"gearhead {vendor} {part_number} is not compatible with motor {who} "
        f"({mine.size} compatible gearheads in the catalogue{hint}; list them with "
        f"{listing})"
    )


def _original_row(db: str | None, vendor: str, part_number: str) -> dict[str, Any] | None:
    from motorsel.catalog.browse import show_row
    from motorsel.catalog.db import open_engine

    engine = open_engine(db, bootstrap=True, create=False)
    try:
        row = show_row(engine, vendor, part_number)
    except CatalogError:
        return None
    finally:
        engine.dispose()
    return row if row.get("table") == "motor" else None


__all__ = ["find_motor", "find_pair"]
