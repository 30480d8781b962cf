"""What a parsed datasheet file is: validated SI records with their provenance, before any database.

:func:`motorsel.catalog.parse.parse_file` produces a :class:`ParsedFile`; the database layer stores it in one
transaction.  Every physical value is an SI float; the original cell text, unit and column are kept beside it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal


@dataclass
class FieldValue:
    """One field of one row: its SI value and where it came from.

    ``value`` is an SI float for physical fields, a str for text fields, None when not given.
    ``raw`` is the original cell text (``""`` when derived), ``unit`` the original unit text (``""`` if none),
    ``column`` the source column header (``""`` when derived).  ``derived`` is True when motorsel computed the
    value (see :mod:`motorsel.catalog.derive`); ``note`` then gives the formula.
    """

    value: float | str | None
    raw: str
    unit: str
    column: str
    derived: bool = False
    note: str = ""


@dataclass
class CheckResult:
    """One consistency check of one motor (see :mod:`motorsel.catalog.checks`).

    ``value`` is the datasheet value, ``expected`` what the other datasheet values imply, ``ratio`` =
    value / expected.  ``passed`` is None when the check could not be made (an input is missing).
    """

    name: str
    value: float | None
    expected: float | None
    ratio: float | None
    passed: bool | None
    message: str


@dataclass
class Record:
    """One motor or gearhead row of a datasheet file."""

    table: Literal["motor", "gearhead"]
    line: int  # 1-based physical line number in the file (header = line 1)
    key: str | None  # the row key used by compatibility lists (MGDB ``key``, or the profile's key template)
    fields: dict[str, FieldValue]  # canonical field name -> value
    checks: list[CheckResult] = field(default_factory=list)
    flagged: bool = False  # a consistency check failed: kept, but left out of rankings by default
    extra: dict[str, str] = field(default_factory=dict)  # unmapped columns, raw text

    def value(self, name: str) -> float | str | None:
        """The value of field ``name`` (None when absent or not given)."""
        fv = self.fields.get(name)
        return None if fv is None else fv.value

    @property
    def vendor(self) -> str:
        """The (normalised) vendor name."""
        return str(self.value("vendor"))

    @property
    def part_number(self) -> str:
        """The vendor's part number."""
        return str(self.value("part_number"))


@dataclass
class CompatRecord:
    """One row of a compatibility list: a motor key and the keys of the gearheads that mount on it.

    A gearhead key ending in ``*`` is a prefix: every gearhead whose key starts with the rest.
    """

    line: int
    motor_key: str
    gearhead_keys: list[str]


@dataclass
class Rejected:
    """A row left out under ``on_error="skip"``, with the reason."""

    line: int
    column: str
    value: str
    reason: str


@dataclass
class ParsedFile:
    """A whole datasheet file, parsed and validated."""

    path: Path
    sha256: str
    profile: str  # profile name ("motorsel" for the motorsel CSV format) or the user profile's path
    encoding: str
    table: Literal["motor", "gearhead", "compatibility"]
    records: list[Record]
    compat: list[CompatRecord]
    rejected: list[Rejected]
    n_rows: int  # data rows read (records + rejected, or compatibility rows)
