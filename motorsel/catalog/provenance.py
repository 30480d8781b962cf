"""The ``sources`` JSON of a stored motor or gearhead row: where each field's value came from.

Every field entry says: the original cell text (``raw``), its unit text (``unit``), the column header
(``column``), whether motorsel derived the value (``derived``) and how (``note``), and the file and line
that gave it (``file``, ``line``).

Two layouts are written here, and :func:`expand_sources` reads both (a third, layout 3 of
:mod:`motorsel.catalog.layout`, refers to its batch; :func:`motorsel.catalog.layout.stored_sources` reads all three):

* layout 1 (importer versions 1 and 2): ``{field: {raw, unit, column, derived, note, file, line}}``, every
  key of every entry written (about 170 bytes a field, 4 KB a maxon row);
* layout 2 (importer version 3, :func:`compact_sources`): ``{"v": 2, "file": F, "line": L, "fields":
  {field: entry}}``: the file and line once per row; an entry holds only its non-empty keys (``raw``,
  ``unit``, ``column``, ``derived`` only when true, ``note``) and ``file`` / ``line`` only when they are not
  the row's (a value kept from another file by a merge).  Nothing is lost: :func:`expand_sources` gives
  back exactly the layout-1 entries.
"""

from __future__ import annotations

import json
import json.encoder
from collections.abc import Callable
from typing import Any

#: the layout :func:`compact_sources` writes
LAYOUT = 2
_KEYS = ("raw", "unit", "column", "note")


def expand_sources(stored: dict[str, Any] | None) -> dict[str, dict[str, Any]]:
    """The ``sources`` of a stored row (either layout) as ``{field: {raw, unit, column, derived, note, file,
    line}}`` with every key present."""
    if not stored:
        return {}
    if stored.get("v") != LAYOUT:  # layout 1: already complete
        return stored
    file, line = stored.get("file", ""), stored.get("line")
    return {
        name: {
            "raw": e.get("raw", ""),
            "unit": e.get("unit", ""),
            "column": e.get("column", ""),
            "derived": bool(e.get("derived", False)),
            "note": e.get("note", ""),
            "file": e.get("file", file),
            "line": e.get("line", line),
        }
        for name, e in stored["fields"].items()
    }


def compact_entry(raw: str, unit: str, column: str, derived: bool, note: str) -> dict[str, Any]:
    """One field's layout-2 entry, the row's file and line implied (empty keys left out)."""
    e: dict[str, Any] = {}
    if raw:
        e["raw"] = raw
    if unit:
        e["unit"] = unit
    if column:
        e["column"] = column
    if derived:
        e["derived"] = True
    if note:
        e["note"] = note
    return e


def compact_sources(full: dict[str, dict[str, Any]], file: str, line: int) -> dict[str, Any]:
    """Layout 2 of complete (layout-1) entries, for a row last written from ``file`` line ``line``."""
    fields: dict[str, Any] = {}
    for name, src in full.items():
        e = compact_entry(src.get("raw", ""), src.get("unit", ""), src.get("column", ""),
                          bool(src.get("derived")), src.get("note", ""))  # fmt: skip
        if src.get("file", "") != file:
            e["file"] = src.get("file", "")
        if src.get("line") != line:
            e["line"] = src.get("line")
        fields[name] = e
    return {"v": LAYOUT, "file": file, "line": line, "fields": fields}


class SourcesText:
    """The layout-2 JSON text of new rows of one file, written directly: the fragments of a field entry that
    are the same on every row (unit, column, derived, note) are serialised once, only the raw text per row.

    ``json.loads(text(line, entries))`` equals :func:`compact_sources` of the same entries, :meth:`extra` is
    :data:`dumps` to the byte (tests check both).
    """

    def __init__(self, file: str) -> None:
        self._head = f'{{"v":{LAYOUT},"file":{_enc(file)},"line":'
        self.cache: dict[tuple[str, str, str, bool, str], tuple[str, str, str]] = {}
        self._extra_keys: dict[str, str] = {}

    def fragments(self, name: str, unit: str, column: str, derived: bool, note: str) -> tuple[str, str, str]:
        """(before the raw text, after it, the whole entry when raw is empty) of one field entry."""
        key = (name, unit, column, derived, note)
        frag = self.cache.get(key)
        if frag is None:  # once per field and column of a file
            rest = _dumps(compact_entry("", unit, column, derived, note))[1:]  # '"unit":..}' or '}'
            name_json = _enc(name)
            frag = (name_json + ':{"raw":', ("," + rest) if rest != "}" else "}", name_json + ":{" + rest)
            self.cache[key] = frag
        return frag

    def text(self, line: int, entries: list[str]) -> str:
        """The whole ``sources`` text from entries built with :meth:`fragments` and :data:`encode_raw`."""
        return self._head + str(line) + ',"fields":{' + ",".join(entries) + "}}"

    def joined(self, line: int, body: str) -> str:
        """:meth:`text` of entries already joined with ``,``."""
        return self._head + str(line) + ',"fields":{' + body + "}}"

    def extra(self, extra: dict[str, str]) -> str:
        """``dumps(extra)`` of a row's unmapped cells (column -> text), the column names' JSON made once a file."""
        keys = self._extra_keys
        parts = []
        for column, cell in extra.items():
            key = keys.get(column)
            if key is None:
                key = keys[column] = _enc(column) + ":"
            parts.append(key + (_enc(cell) if type(cell) is str else _dumps(cell)))
        return "{" + ",".join(parts) + "}"


#: a raw cell text as a JSON string (what ``json.dumps`` writes for a str)
_enc = encode_raw = json.encoder.encode_basestring_ascii  # type: ignore[attr-defined]


def _no_default(o: object) -> None:
    raise TypeError(f"Object of type {type(o).__name__} is not JSON serializable")


def _make_dumps() -> Callable[[Any], str]:
    """``json.dumps(o, separators=(",", ":"), check_circular=False)`` without building an encoder per call
    (which costs more than encoding a small row's JSON)."""
    make = getattr(json.encoder, "c_make_encoder", None)
    if make is None:  # pragma: no cover - CPython has the C encoder
        return json.JSONEncoder(separators=(",", ":"), check_circular=False).encode
    encode = make(None, _no_default, _enc, None, ":", ",", False, False, True)
    return lambda o: "".join(encode(o, 0))


#: JSON text of a row's value (dicts, lists, str, float, bool, None), compact
dumps = _dumps = _make_dumps()
