"""Domain errors.  Each subclasses the matching built-in so library users can catch either.

Messages are for people: they name the file, line, field and value, and say what would be accepted.
The CLI prints them without a traceback and exits non-zero.
"""

from __future__ import annotations


class MotorselError(Exception):
    """Base class of every error motorsel reports to a user."""

    exit_code = 1


class InputError(MotorselError, ValueError):
    """Bad user input: a move file, a command-line value, a unit."""

    exit_code = 2


class MoveFileError(InputError):
    """A move file (TOML) that cannot be used: missing key, unknown key, wrong unit, bad value."""


class UnitError(InputError):
    """A unit that cannot be parsed, or one of the wrong dimension for its field."""


class CatalogError(MotorselError, ValueError):
    """A datasheet or profile that cannot be imported, or a catalogue lookup that fails."""

    exit_code = 2


class DatabaseError(MotorselError, RuntimeError):
    """The database cannot be opened, is at the wrong schema revision, or a write failed."""

    exit_code = 3
