"""The value readers shared by :mod:`motorsel.move`, :mod:`motorsel.move_axis` and :mod:`motorsel.move_mechanism`:
a location for messages, quantities with units (positive, in the engine's range, bounded above for an axis),
friction coefficients, booleans, strings, suggestions, and the map of ``(table, key)`` to the line it is
written on.  Every error is a :class:`~motorsel.errors.MoveFileError`
naming the location and the value."""

from __future__ import annotations

import contextlib
import difflib
import math
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from motorsel.core.spec import DRIVE_MODES, PROFILE_KINDS, check_range
from motorsel.errors import MoveFileError, UnitError
from motorsel.safetext import shown


@dataclass(frozen=True)
class Context:
    """The move file's name and its ``(table, key) -> line`` map, to name where a value is written; ``options``
    names the values given on the command line instead (``{("load", "time"): "--time"}``)."""

    source: str
    lines: Mapping[tuple[str, str], int]
    options: Mapping[tuple[str, str], str] = field(default_factory=dict)

    def where(self, table: str, key: str | None = None) -> str:
        """``"m.toml line 7: [load] mass"`` (without the line when it is not known), or the option (``"--mass"``)."""
        if key and (table, key) in self.options:
            return self.options[table, key]
        line = self.lines.get((table, key or ""))
        at = f" line {line}" if line else ""
        return f"{self.source}{at}: [{table}]" + (f" {key}" if key else "")


#: The [load] keys the command line may set in place of the file's (``rank``, ``explain``): key -> option.
LOAD_OPTIONS: dict[str, str] = {"time": "--time", "distance": "--distance", "inertia": "--inertia", "mass": "--mass"}


def with_load_options(
    data: Mapping[str, Any], ctx: Context, load: Mapping[str, Any]
) -> tuple[Mapping[str, Any], Context, dict[str, str]]:
    """The tables of a move file with the command line's ``[load]`` values in place (``{"time": "0.3 s"}``, keys
    of :data:`LOAD_OPTIONS`), the context naming their options in messages, and a note per value given
    (``--time '0.3 s' in place of the move file's [load] time = '60 ms'``)."""
    given = {k: v for k, v in load.items() if v is not None}
    unknown = set(given) - set(LOAD_OPTIONS)
    if unknown:
        raise TypeError(f"unknown [load] option(s): {sorted(unknown)}")
    if not given:
        return data, ctx, {}
    table = data.get("load", {})
    notes = {}
    for key, value in given.items():
        was = f"in place of the move file's [load] {key} = {shown(table[key])}" if key in table else (
            f"(the move file gives no [load] {key})")  # fmt: skip
        notes[key] = f"{LOAD_OPTIONS[key]} {shown(value)} {was}"
    options = {("load", key): LOAD_OPTIONS[key] for key in given}
    merged = {**data, "load": {**table, **given}}
    return merged, replace(ctx, options=options), notes


def units():
    """:mod:`motorsel.units`, imported on first use (it imports pint lazily itself)."""
    from motorsel import units as u

    return u


def parse_drive_mode(value: Any, where: str, has_current_max: bool) -> str:
    """One of :data:`~motorsel.core.spec.DRIVE_MODES`; ``servo`` needs the drive's ``current_max``."""
    if not isinstance(value, str) or value.strip().lower() not in DRIVE_MODES:
        raise MoveFileError(
            f"{where} = {shown(value)}: expected one of {', '.join(DRIVE_MODES)}{suggest(str(value), DRIVE_MODES)}"
        )
    mode = value.strip().lower()
    if mode == "servo" and not has_current_max:
        raise MoveFileError(f"{where} = {shown(value)}: a servo drive needs [drive] current_max (its peak current)")
    return mode


def parse_winding_temperature(value: Any, where: str) -> float | None:
    """``[duty] winding_temperature``: ``"cycle"`` (None: each candidate's winding at the temperature its own
    cycle reaches, the default) or a temperature such as ``"100 degC"`` [K] every move is solved at, within
    ``VALID_RANGES["winding_temperature"]``."""
    if isinstance(value, str) and value.strip().lower() == "cycle":
        return None
    if isinstance(value, bool) or not isinstance(value, str):
        raise MoveFileError(f'{where} = {shown(value)}: expected "cycle" or a temperature such as "100 degC"')
    t = quantity(value, "temperature", where)
    accepted = check_range("winding_temperature", t)
    if accepted:
        raise MoveFileError(f"{where} = {shown(value)}: {t:.6g} K = {t - 273.15:.6g} degC is outside {accepted}")
    return t


def parse_profile(table: Mapping[str, Any], ctx: Context) -> dict[str, Any]:
    """The ``[profile]`` table as ``MoveSpec`` keywords: ``kind`` (one of :data:`~motorsel.core.spec.PROFILE_KINDS`),
    ``accel_fraction`` in (0, 0.5], ``jerk_fraction`` in [0, 1] (plain numbers or per cent, ``"33 %"``)."""
    kw: dict[str, Any] = {}
    if "kind" in table:
        v, where = table["kind"], ctx.where("profile", "kind")
        if not isinstance(v, str) or v.strip().lower() not in PROFILE_KINDS:
            raise MoveFileError(
                f"{where} = {shown(v)}: expected one of {', '.join(PROFILE_KINDS)}{suggest(str(v), PROFILE_KINDS)}"
            )
        kw["profile"] = v.strip().lower()
    for key, lo, hi, open_lo in (("accel_fraction", 0.0, 0.5, True), ("jerk_fraction", 0.0, 1.0, False)):
        if key in table:
            where = ctx.where("profile", key)
            x = quantity(table[key], "dimensionless", where)
            if not ((lo < x if open_lo else lo <= x) and x <= hi):
                bounds = f"{'>' if open_lo else '>='} {lo:g} and <= {hi:g}"
                raise MoveFileError(f"{where} = {shown(table[key])}: must be {bounds}")
            kw[key] = x
    kind = kw.get("profile", "optimal")
    uses = {"trapezoid": ("accel_fraction",), "s-curve": ("accel_fraction", "jerk_fraction")}.get(kind, ())
    for key in ("accel_fraction", "jerk_fraction"):  # a value the kind does not use would be ignored: refused
        if key in table and key not in uses:
            users = "the trapezoid and the s-curve take" if key == "accel_fraction" else "the s-curve takes"
            raise MoveFileError(f"{ctx.where('profile', key)} = {shown(table[key])}: kind = {kind!r} has no {key} "
                                f"(only {users} it)")
    return kw


def suggest(word: str, choices: Sequence[str]) -> str:
    """``"; did you mean 'x'?"`` for the closest choice, or ``""``."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.5)
    return f"; did you mean {close[0]!r}?" if close else ""


def quantity(value: Any, dimension: str, where: str, *, minimum: float | None = None) -> float:
    """A finite quantity of ``dimension`` in SI, optionally ``>= minimum``.

    A dimensional quantity needs its unit: a bare number (``60``, ``"60"``) is an error naming the units it
    needs, except zero (of a unit without an offset) and plain numbers (``dimension="dimensionless"``)."""
    if isinstance(value, bool) or not isinstance(value, str | int | float):
        raise MoveFileError(f'{where} = {shown(value)}: expected a quantity with a unit, e.g. "{example(dimension)}"')
    try:
        si = float(units().parse_quantity(value, dimension, where=where, unit_required=True))
    except UnitError as exc:
        text = str(exc)
        detail = text[len(where) + 2 :] if text.startswith(f"{where}: ") else text
        raise MoveFileError(f"{where} = {shown(value)}: {detail}") from None
    if not math.isfinite(si):
        raise MoveFileError(f"{where} = {shown(value)}: must be finite")
    if minimum is not None and si < minimum:
        raise MoveFileError(f"{where} = {shown(value)}: must be >= {minimum:g}")
    return si


def positive(value: Any, dimension: str, where: str) -> float:
    """A finite quantity ``> 0`` of ``dimension``, in SI."""
    si = quantity(value, dimension, where)
    if not si > 0:
        raise MoveFileError(f"{where} = {shown(value)}: must be greater than zero")
    return si


def ranged(value: Any, dimension: str, where: str, key: str) -> float:
    """A positive quantity that must also lie in the engine's :data:`~motorsel.core.spec.VALID_RANGES` ``[key]``."""
    si = positive(value, dimension, where)
    accepted = check_range(key, si)
    if accepted:
        raise MoveFileError(
            f"{where} = {shown(value)}: {si:g} in SI is outside the supported range {accepted} (a unit error?)"
        )
    return si


#: Upper limits of the axis's other quantities (SI), by dimension or key: far beyond any real axis, they catch
#: unit errors and keep every derived value (gravity, inertia) finite.
UPPER: dict[str, tuple[float, str]] = {
    "mass": (1e9, "kg"),
    "force": (1e12, "N"),
    "torque": (1e12, "N*m"),
    "linear_viscous_friction": (1e12, "N*s/m"),
    "viscous_friction": (1e12, "N*m*s/rad"),
    "inertia": (1e9, "kg*m^2"),
    "screw_length": (100.0, "m"),
    "density": (1e5, "kg/m^3"),
}
FRICTION_RANGE: tuple[float, float] = (0.0, 2.0)


def bounded(value: Any, dimension: str, where: str, *, limit: str | None = None, strict: bool = False) -> float:
    """A quantity ``>= 0`` (``> 0`` if ``strict``) up to :data:`UPPER` ``[limit or dimension]``."""
    si = positive(value, dimension, where) if strict else quantity(value, dimension, where, minimum=0.0)
    hi, unit = UPPER[limit or dimension]
    if si > hi:
        raise MoveFileError(
            f"{where} = {shown(value)}: {si:g} in SI is outside the supported range 0 .. {hi:g} {unit} (a unit error?)"
        )
    return si


def coefficient(value: Any, where: str) -> float:
    mu = quantity(value, "dimensionless", where)
    lo, hi = FRICTION_RANGE
    if not lo <= mu <= hi:
        raise MoveFileError(f"{where} = {shown(value)}: a friction coefficient must lie in {lo:g} .. {hi:g}")
    return mu


def example(dimension: str) -> str:
    """An example quantity of ``dimension`` for messages."""
    return {
        "inertia": "1.2 kg*cm^2",
        "angle": "90 deg",
        "time": "60 ms",
        "voltage": "48 V",
        "current": "10 A",
        "temperature": "25 degC",
        "mass": "500 g",
        "resistance": "2 ohm",
        "length": "200 mm",
        "force": "15 N",
        "torque": "0.2 N*m",
        "linear_viscous_friction": "0.5 N*s/m",
        "viscous_friction": "0.01 N*m*s/rad",
        "density": "7850 kg/m^3",
    }.get(dimension, "1")


#: ``[rank] margin`` / ``--margin``: the headroom every checked limit must keep, ``(limit - value) / limit``;
#: accepted ``0 <= margin < 1`` (a plain number or per cent, ``"10 %"``).
MARGIN_RANGE: tuple[float, float] = (0.0, 1.0)


def parse_margin(value: Any, where: str) -> float:
    """The required headroom in :data:`MARGIN_RANGE` (``0 <= margin < 1``): ``0.1``, ``"0.1"`` or ``"10 %"``."""
    lo, hi = MARGIN_RANGE
    x = quantity(value, "dimensionless", where)
    if not lo <= x < hi:
        raise MoveFileError(
            f"{where} = {shown(value)}: must be >= {lo:g} and < {hi:g} (the headroom (limit - value) / limit each "
            'checked limit keeps, e.g. 0.1 or "10 %")'
        )
    return x


def boolean(value: Any, where: str) -> bool:
    """``true`` or ``false`` (nothing else: not ``"yes"``, not 1)."""
    if not isinstance(value, bool):
        raise MoveFileError(f"{where} = {shown(value)}: expected true or false")
    return value


def strings(value: Any, where: str, *, lower: bool = False) -> tuple[str, ...]:
    """A string or a list of strings -> a tuple without blanks or repeats."""
    items = [value] if isinstance(value, str) else value
    if not isinstance(items, list | tuple) or not all(isinstance(v, str) for v in items):
        raise MoveFileError(f"{where} = {shown(value)}: expected a string or a list of strings")
    out = tuple(v.strip().lower() if lower else v.strip() for v in items)
    return tuple(dict.fromkeys(v for v in out if v))


_ARRAY_RE = re.compile(r"^\s*\[\[\s*([A-Za-z0-9_-]+)\s*\]\]")
_TABLE_RE = re.compile(r"^\s*\[\s*([A-Za-z0-9_-]+)\s*\]")
_KEY_RE = re.compile(r"""^\s*(?:"([^"]+)"|'([^']+)'|([A-Za-z0-9_-]+))\s*=""")


def key_lines(text: str) -> dict[tuple[str, str], int]:
    """Best-effort ``(table, key) -> 1-based line`` map of a TOML text (simple tables only)."""
    out: dict[tuple[str, str], int] = {}
    table = ""
    counts: dict[str, int] = {}
    for n, line in enumerate(text.splitlines(), start=1):
        if m := _ARRAY_RE.match(line):  # [[cycle]]: "cycle.1", "cycle.2", ...
            counts[m.group(1)] = counts.get(m.group(1), 0) + 1
            table = f"{m.group(1)}.{counts[m.group(1)]}"
            out.setdefault((table, ""), n)
        elif m := _TABLE_RE.match(line):
            table = m.group(1)
            out.setdefault((table, ""), n)
        elif m := _KEY_RE.match(line):
            key = next(g for g in m.groups() if g)
            if m.group(1) and "\\" in key:  # a quoted key with escapes ("in\u001bertia"): as TOML reads it
                with contextlib.suppress(tomllib.TOMLDecodeError, StopIteration):
                    key = next(iter(tomllib.loads(m.group(0) + " 0")))
            out.setdefault((table, key), n)
    return out
