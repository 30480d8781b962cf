"""The stored form of a motor or gearhead row that is new to the database: one tuple per row, JSON written directly.

:func:`new_row` serialises a :class:`~motorsel.catalog.records.Record` field by field, or takes what
:mod:`motorsel.catalog.fastrows` computed for a :class:`~motorsel.catalog.fastrows.FastRecord` a chunk at a time
(the same tuple: ``tests/test_import_fast.py`` compares the two on every row of the bundled files and of damaged
copies of them).  :func:`insert_sql` is the ``INSERT`` the rows go through (plain tuples, the driver's placeholders).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from motorsel.catalog.checks import PLAIN_CHECK_INPUTS, plain_check_dicts
from motorsel.catalog.fastrows import FastRecord
from motorsel.catalog.layout import PLAIN_CHECKS, FileText
from motorsel.catalog.provenance import SourcesText, encode_raw
from motorsel.catalog.provenance import dumps as _dumps

if TYPE_CHECKING:
    from sqlalchemy.engine import Connection

    from motorsel.catalog.records import CheckResult, Record


def check_dicts(checks: list[CheckResult]) -> list[dict[str, Any]]:
    """The checks as stored (as ``dataclasses.asdict``, without its deep copy: floats, bools, None and str)."""
    return [{"name": c.name, "value": c.value, "expected": c.expected, "ratio": c.ratio, "passed": c.passed,
             "message": c.message} for c in checks]  # fmt: skip


_JSON_BOOL = {None: "null", True: "true", False: "false"}


def checks_json(checks: list[CheckResult]) -> str:
    """``dumps(check_dicts(checks))``, written directly (the float fields' text is all the work): a finite
    number as its ``repr`` (``v - v == 0.0`` only for a finite one), NaN and infinities as ``json.dumps`` does."""
    out = []
    for c in checks:
        v, e, r = c.value, c.expected, c.ratio
        out.append(
            f'{{"name":{encode_raw(c.name)},"value":{"null" if v is None else repr(v) if v - v == 0.0 else _dumps(v)},'
            f'"expected":{"null" if e is None else repr(e) if e - e == 0.0 else _dumps(e)},'
            f'"ratio":{"null" if r is None else repr(r) if r - r == 0.0 else _dumps(r)},'
            f'"passed":{_JSON_BOOL[c.passed]},"message":{encode_raw(c.message)}}}'
        )
    return "[" + ",".join(out) + "]"


def insert_sql(conn: Connection, table: Any, names: list[str]) -> str:
    """A plain ``INSERT`` of ``names`` with the driver's positional placeholders (rows passed as tuples)."""
    mark = "?" if conn.dialect.paramstyle == "qmark" else "%s"
    prep = conn.dialect.identifier_preparer
    return (f"INSERT INTO {prep.format_table(table)} ({', '.join(prep.quote(n) for n in names)}) "
            f"VALUES ({', '.join([mark] * len(names))})")  # fmt: skip


def new_row(
    rec: Record, columns: tuple[str, ...], sources: SourcesText | FileText, batch_id: int, is_motor: bool
) -> tuple:
    """The row to insert for a record with no stored row: its values in ``columns`` order, then ``batch_id``,
    line, row key, derived, sources, extra and, for a motor, checks and flagged: in layout 3 of
    :mod:`motorsel.catalog.layout` with a :class:`~motorsel.catalog.layout.FileText` (a
    :class:`~motorsel.catalog.fastrows.FastRecord` is made for one), else in layout 2 of
    :mod:`motorsel.catalog.provenance`."""
    if type(rec) is FastRecord and rec.names == columns and sources is rec.text:
        tail = (batch_id, rec.line, rec.key, rec.derived, sources.joined(rec.line, rec.entries), rec.extra_json)
        if is_motor:
            return (*rec.values, *tail, rec.checks_json or checks_json(rec.checks), rec.flagged)
        return (*rec.values, *tail)
    return slow_row(rec, columns, sources, batch_id, is_motor)


def slow_row(
    rec: Record, columns: tuple[str, ...], sources: SourcesText | FileText, batch_id: int, is_motor: bool
) -> tuple:
    """:func:`new_row` field by field, from the record's :class:`~motorsel.catalog.records.FieldValue` objects."""
    positional = type(sources) is FileText
    fields = rec.fields
    values: list[Any] = []
    entries: list[str] = []
    derived: list[str] = []
    cached, fragments, encode = sources.cache.get, sources.fragments, encode_raw
    value, entry = values.append, entries.append
    for name, fv in zip(columns, map(fields.get, columns), strict=True):
        if fv is None:
            value(None)
            if positional:
                entry("null")
            continue
        v = fv.value
        if v != v:  # NaN never stored: "not given"
            v = None
        value(v)
        if v is None:
            if positional:
                entry("null")
        else:
            key = (name, fv.unit, fv.column, fv.derived, fv.note)
            before, after, empty = cached(key) or fragments(*key)
            entry(before + encode(fv.raw) + after if fv.raw else empty)
            if fv.derived:
                derived.append(name)
    values += [batch_id, rec.line, rec.key, _dumps(sorted(derived)), sources.text(rec.line, entries)]
    values.append(sources.extra(rec.extra))
    if is_motor:
        stored = checks_json(rec.checks)
        if positional and not derived:  # checks computed again from the values when read, when they would be these
            plain = plain_check_dicts(*(values[columns.index(n)] for n in PLAIN_CHECK_INPUTS))
            if plain is not None and plain == check_dicts(rec.checks):
                stored = PLAIN_CHECKS
        values += [stored, rec.flagged]
    return tuple(values)
