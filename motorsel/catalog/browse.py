"""Read-only views of the catalogue database for ``motorsel catalog list|show|stats|check``.

Everything returned is plain data (dicts and lists) with canonical field names and SI values, ready for
JSON or a rich table.
"""

from __future__ import annotations

import difflib
from typing import TYPE_CHECKING, Any, Literal

from motorsel.catalog.fields import GEARHEAD_FIELDS, MOTOR_FIELDS
from motorsel.catalog.layout import Layouts, stored_checks, stored_extra, stored_sources
from motorsel.catalog.models import GEARHEAD_VALUE_COLUMNS, MOTOR_VALUE_COLUMNS
from motorsel.errors import CatalogError

if TYPE_CHECKING:
    from sqlalchemy.engine import Engine

TableName = Literal["motor", "gearhead"]


def list_rows(
    engine: Engine, *, table: TableName | Literal["all"] = "all", vendor: str | None = None, kind: str | None = None
) -> list[dict[str, Any]]:
    """Every motor and/or gearhead (optionally of one vendor / kind, case-insensitive), SI values."""
    from sqlalchemy import func, select

    from motorsel.catalog.models import Gearhead, Motor

    out: list[dict[str, Any]] = []
    with engine.connect() as conn:
        for name, model, columns in (
            ("motor", Motor, MOTOR_VALUE_COLUMNS),
            ("gearhead", Gearhead, GEARHEAD_VALUE_COLUMNS),
        ):
            if table not in ("all", name):
                continue
            extra = [model.id, model.derived] + ([Motor.flagged] if model is Motor else [])
            sel = select(*extra, *[model.__table__.c[c] for c in columns]).order_by(model.vendor, model.part_number)
            if vendor:
                sel = sel.where(func.lower(model.vendor) == vendor.lower())
            if kind:
                sel = sel.where(func.lower(model.kind) == kind.lower())
            for row in conn.execute(sel).mappings():
                d = {"table": name, **dict(row)}
                if name == "motor":
                    d["flagged"] = bool(d["flagged"])
                out.append(d)
    return out


def _vendors(conn: Any) -> list[str]:
    from sqlalchemy import select

    from motorsel.catalog.models import Gearhead, Motor

    return sorted(
        {v for (v,) in conn.execute(select(Motor.vendor).distinct())}
        | {v for (v,) in conn.execute(select(Gearhead.vendor).distinct())}
    )


def check_vendor(engine: Engine, vendor: str | None, option: str = "--vendor") -> None:
    """Refuse a vendor the catalogue does not hold (case-insensitive), suggesting the closest one.

    Raises
    ------
    CatalogError
        ``vendor`` matches no motor or gearhead vendor.
    """
    if not vendor:
        return
    with engine.connect() as conn:
        vendors = _vendors(conn)
    if vendor.casefold() in {v.casefold() for v in vendors}:
        return
    close = difflib.get_close_matches(vendor.casefold(), [v.casefold() for v in vendors], n=1, cutoff=0.6)
    named = next((v for v in vendors if close and v.casefold() == close[0]), None)
    hint = f"did you mean {named!r}? " if named else ""
    raise CatalogError(
        f"{option} {vendor!r}: no such vendor in the catalogue; {hint}"
        f"vendors: {', '.join(vendors) if vendors else '(none: empty)'}"
    )


def show_row(engine: Engine, vendor: str, part_number: str) -> dict[str, Any]:
    """One motor or gearhead with every field: SI value, unit, original text and unit, derived mark, source.

    Raises
    ------
    CatalogError
        When no motor or gearhead of that vendor has that part number (with close matches suggested).
    """
    from sqlalchemy import func, select

    from motorsel.catalog.models import Gearhead, ImportBatch, Motor

    with engine.connect() as conn:
        for name, model, fields in (("motor", Motor, MOTOR_FIELDS), ("gearhead", Gearhead, GEARHEAD_FIELDS)):
            row = (
                conn.execute(
                    select(
                        model.__table__,
                        ImportBatch.file_name,
                        ImportBatch.sha256,
                        ImportBatch.imported_at,
                        ImportBatch.layout,
                    )
                    .join(ImportBatch, ImportBatch.id == model.batch_id)
                    .where(func.lower(model.vendor) == vendor.lower(), model.part_number == part_number)
                )
                .mappings()
                .first()
            )
            if row is None:
                continue
            sources = stored_sources(row["sources"], row["layout"], row["file_name"])
            out_fields = []
            for f in fields:
                src = sources.get(f.name) or {}
                out_fields.append(
                    {
                        "field": f.name,
                        "value": row[f.name],
                        "unit": f.si_unit,
                        "raw": src.get("raw", ""),
                        "raw_unit": src.get("unit", ""),
                        "column": src.get("column", ""),
                        "derived": bool(src.get("derived", False)),
                        "note": src.get("note", ""),
                        "file": src.get("file", ""),
                        "line": src.get("line"),
                    }
                )
            result: dict[str, Any] = {
                "table": name,
                "id": row["id"],
                "vendor": row["vendor"],
                "part_number": row["part_number"],
                "values": {f.name: row[f.name] for f in fields},
                "fields": out_fields,
                "derived": list(row["derived"] or []),
                "row_key": row["row_key"],
                "batch": {
                    "id": row["batch_id"],
                    "file": row["file_name"],
                    "sha256": row["sha256"],
                    "imported_at": row["imported_at"].isoformat() if row["imported_at"] else None,
                    "line": row["line"],
                },
                "extra": stored_extra(row["extra"], row["layout"]),
            }
            if name == "motor":
                result["flagged"] = bool(row["flagged"])
                result["checks"] = stored_checks(row["checks"], row, row["layout"])
            return result
        # not found: suggest
        parts = [
            p for (p,) in conn.execute(select(Motor.part_number).where(func.lower(Motor.vendor) == vendor.lower()))
        ] + [
            p
            for (p,) in conn.execute(select(Gearhead.part_number).where(func.lower(Gearhead.vendor) == vendor.lower()))
        ]
        vendors = _vendors(conn)
    if not parts:
        raise CatalogError(
            f"no vendor {vendor!r} in the catalogue; vendors: {', '.join(vendors) if vendors else '(none: empty)'}"
        )
    close = difflib.get_close_matches(part_number, parts, n=3, cutoff=0.6)
    hint = f"; did you mean {', '.join(close)}?" if close else ""
    raise CatalogError(f"no {vendor} motor or gearhead with part number {part_number!r} in the catalogue{hint}")


def stats(engine: Engine) -> dict[str, Any]:
    """Counts per vendor and table: motors (and how many flagged), gearheads, compatible pairs, batches."""
    from sqlalchemy import func, select

    from motorsel.catalog.models import Compatibility, Gearhead, ImportBatch, Motor

    vendors: dict[str, dict[str, int]] = {}

    def slot(v: str) -> dict[str, int]:
        return vendors.setdefault(v, {"motors": 0, "flagged_motors": 0, "gearheads": 0, "pairs": 0})

    with engine.connect() as conn:
        for v, n, nf in conn.execute(
            select(Motor.vendor, func.count(), func.sum(func.cast(Motor.flagged, Motor.id.type))).group_by(Motor.vendor)
        ):
            slot(v)["motors"] = int(n)
            slot(v)["flagged_motors"] = int(nf or 0)
        for v, n in conn.execute(select(Gearhead.vendor, func.count()).group_by(Gearhead.vendor)):
            slot(v)["gearheads"] = int(n)
        for v, n in conn.execute(
            select(Motor.vendor, func.count())
            .select_from(Compatibility)
            .join(Motor, Motor.id == Compatibility.motor_id)
            .group_by(Motor.vendor)
        ):
            slot(v)["pairs"] = int(n)
        n_batches = conn.execute(select(func.count()).select_from(ImportBatch)).scalar_one()
    totals = {k: sum(d[k] for d in vendors.values()) for k in ("motors", "flagged_motors", "gearheads", "pairs")}
    return {"vendors": dict(sorted(vendors.items())), "totals": totals, "import_batches": int(n_batches)}


def flagged_report(engine: Engine) -> list[dict[str, Any]]:
    """Every flagged motor with each check it failed: datasheet value, expected value, ratio, deviation."""
    from sqlalchemy import select

    from motorsel.catalog.checks import PLAIN_CHECK_INPUTS
    from motorsel.catalog.models import Motor

    out: list[dict[str, Any]] = []
    with engine.connect() as conn:
        layouts = Layouts(conn)
        inputs = [Motor.__table__.c[n] for n in PLAIN_CHECK_INPUTS]
        sel = select(Motor.vendor, Motor.part_number, Motor.name, Motor.checks, Motor.batch_id, *inputs)
        for row in conn.execute(sel.where(Motor.flagged).order_by(Motor.vendor, Motor.part_number)).mappings().all():
            vendor, part, name, checks = row["vendor"], row["part_number"], row["name"], row["checks"]
            if isinstance(checks, dict):  # layout 3: computed again from the values
                checks = stored_checks(checks, row, layouts(row["batch_id"])[0])
            failed = []
            for c in checks or []:
                if c.get("passed") is False:
                    ratio = c.get("ratio")
                    failed.append({**c, "deviation": (ratio - 1.0) if ratio is not None else None})
            out.append({"vendor": vendor, "part_number": part, "name": name, "failed": failed})
    return out
