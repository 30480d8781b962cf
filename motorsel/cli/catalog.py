"""``motorsel catalog``: browse the catalogue database (list, show, search, gearheads, stats, check, export).

Only typer and the light ``_common`` at module level; the library is imported inside the commands.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

import typer

from motorsel.cli._common import DbOption, JsonOption, cli_errors, console, echo, print_json

app = typer.Typer(
    help=(
        "Browse the motor and gearhead catalogue: list, search, show, a motor's gearheads, counts, checks, "
        "export.\n\nExample: motorsel catalog search EC-max16"
    ),
    no_args_is_help=True,
    rich_markup_mode=None,
)

VendorOption = Annotated[str | None, typer.Option("--vendor", help="Only this vendor (case-insensitive).")]
KindOption = Annotated[str | None, typer.Option("--kind", help="Only this kind: dc, bldc, planetary, spur, ...")]
TableOption = Annotated[str, typer.Option("--table", help="motor, gearhead or all.")]


def _num(v: Any) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.6g}"
    return _t(v)


def _t(v: Any) -> str:
    """Text from the database as a table cell: rich markup in it (``[/]``) is shown, not run."""
    from rich.markup import escape

    return escape(str(v)) if v is not None else ""


def _table_name(value: str, allow_all: bool) -> str:
    """``motor``, ``gearhead`` (or ``all``); the plural (``motors``) is accepted too."""
    import difflib

    from motorsel.errors import InputError

    allowed = ("motor", "gearhead", "all") if allow_all else ("motor", "gearhead")
    word = value.strip().lower()
    singular = word[:-1] if word.endswith("s") and word[:-1] in allowed else word
    if singular not in allowed:
        close = difflib.get_close_matches(word, allowed, n=1, cutoff=0.6)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise InputError(f"--table {value!r}: expected one of {', '.join(allowed)}{hint}")
    return singular


_LIST_COLS = {
    "motor": (
        ("nominal_voltage", "V [V]"),
        ("no_load_speed", "no-load speed [rad/s]"),
        ("stall_torque", "stall torque [N m]"),
        ("rotor_inertia", "inertia [kg m²]"),
        ("terminal_resistance", "R [ohm]"),
    ),
    "gearhead": (
        ("ratio", "ratio"),
        ("inertia", "inertia [kg m²]"),
        ("efficiency", "efficiency"),
        ("max_intermittent_torque", "max int. torque [N m]"),
        ("max_continuous_input_speed", "max cont. input speed [rad/s]"),
        ("mass", "mass [kg]"),
    ),
}


@app.command("list")
@cli_errors
def list_command(
    vendor: VendorOption = None,
    kind: KindOption = None,
    table: TableOption = "all",
    as_json: JsonOption = False,
    db: DbOption = None,
) -> None:
    """List motors and gearheads (SI values; flagged motors marked).

    Example: motorsel catalog list --vendor maxon --kind bldc
    """
    from motorsel.catalog.browse import check_vendor, list_rows
    from motorsel.cli.progress import open_db

    with open_db(db) as engine:
        check_vendor(engine, vendor)
        rows = list_rows(engine, table=_table_name(table, True), vendor=vendor, kind=kind)  # type: ignore[arg-type]
    if as_json:
        print_json(rows)
        return
    from rich.table import Table

    con = console()
    for name in ("motor", "gearhead"):
        sel = [r for r in rows if r["table"] == name]
        if not sel:
            continue
        t = Table(title=f"{len(sel)} {name}s", show_lines=False)
        for head in ("vendor", "part number", "kind", "name", *(h for _, h in _LIST_COLS[name])):
            t.add_column(_t(head), overflow="fold")  # escaped: "[kg m²]" would be read as markup
        if name == "motor":
            t.add_column("flagged")
        for r in sel:
            cells = [_t(r["vendor"]), _t(r["part_number"]), _t(r["kind"]), _t(r["name"])]
            cells += [_num(r[c]) for c, _ in _LIST_COLS[name]]
            if name == "motor":
                cells.append("FLAGGED" if r["flagged"] else "")
            t.add_row(*cells)
        con.print(t)
    if not rows:
        con.print("no matching motors or gearheads")


@app.command("show")
@cli_errors
def show_command(
    vendor: Annotated[str, typer.Argument(metavar="VENDOR", help="Vendor, e.g. maxon, FAULHABER.")],
    part: Annotated[str, typer.Argument(metavar="PART", help="The vendor's part number.")],
    as_json: JsonOption = False,
    db: DbOption = None,
) -> None:
    """Show one motor or gearhead: every field in SI with its original text and unit, derived and flagged marks.

    Example: motorsel catalog show maxon 597974
    """
    from motorsel.catalog.browse import show_row
    from motorsel.cli.progress import open_db

    with open_db(db) as engine:
        data = show_row(engine, vendor, part)
    if as_json:
        print_json(data)
        return
    from rich.table import Table

    con = console()
    flag = " [bold red]FLAGGED[/]" if data.get("flagged") else ""
    con.print(f"[bold]{_t(data['vendor'])} {_t(data['part_number'])}[/] ({data['table']}){flag}", soft_wrap=True)
    b = data["batch"]
    con.print(
        f"from {_t(b['file'])} line {b['line']} (batch {b['id']}, imported {b['imported_at']}, "
        f"key {_t(data['row_key'])})",
        soft_wrap=True,
    )
    t = Table()
    for head in ("field", "value (SI)", "unit", "original", "original unit", "source column", "mark"):
        t.add_column(head, overflow="fold")
    for f in data["fields"]:
        if f["value"] is None:
            continue
        mark = "derived: " + f["note"] if f["derived"] else f["note"]  # a printed value's note: a doubt
        t.add_row(f["field"], _num(f["value"]), f["unit"], _t(f["raw"]), _t(f["raw_unit"]), _t(f["column"]), _t(mark))
    con.print(t)
    missing = [f["field"] for f in data["fields"] if f["value"] is None]
    if missing:
        con.print("not given: " + ", ".join(missing))
    if data.get("checks"):
        c = Table(title="consistency checks")
        for head in ("check", "datasheet", "expected", "ratio", "result", "message"):
            c.add_column(head, overflow="fold")
        for ch in data["checks"]:
            res = {True: "ok", False: "[red]FAILED[/]", None: "not checked"}[ch.get("passed")]
            c.add_row(
                ch["name"],
                _num(ch.get("value")),
                _num(ch.get("expected")),
                _num(ch.get("ratio")),
                res,
                _t(ch.get("message", "")),
            )
        con.print(c)
    if data["extra"]:
        extra = "; ".join(f"{_t(k)} = {_t(v)}" for k, v in data["extra"].items() if v != "")
        con.print("other columns: " + extra, soft_wrap=True)


def _ratio(r: Any) -> str:
    return "-" if r is None else f"{r:.4g}:1"


def _scaled(v: Any, k: float, unit: str, fmt: str | None = None) -> str:
    """``v * k`` with its unit, e.g. ``"4.5 N·m"`` (``-`` when not given); rank's number format unless ``fmt``."""
    from motorsel.cli.rank import _g

    if v is None:
        return "-"
    return f"{v * k:{fmt}} {unit}" if fmt else f"{_g(v * k)} {unit}"


def _input_speeds(continuous: Any, intermittent: Any) -> str:
    """``"8000 / 10000 rpm"`` from rad/s (``-`` for a limit not given; ``-`` alone when neither is)."""
    if continuous is None and intermittent is None:
        return "-"
    rpm = 30.0 / math.pi
    return " / ".join("-" if v is None else f"{v * rpm:.0f}" for v in (continuous, intermittent)) + " rpm"


@app.command("gearheads")
@cli_errors
def gearheads_command(
    vendor: Annotated[str, typer.Argument(metavar="VENDOR", help="Motor vendor, e.g. maxon.", show_default=False)],
    part: Annotated[str, typer.Argument(metavar="PART", help="The motor's part number.", show_default=False)],
    as_json: JsonOption = False,
    db: DbOption = None,
) -> None:
    """List the gearheads the catalogue says fit one motor: part number, kind, ratio, efficiency, torque, input speed.

    These are the gearheads `motorsel rank` pairs the motor with and `motorsel explain --gearhead` accepts.
    JSON values are SI.

    Example: motorsel catalog gearheads maxon 148867
    """
    from motorsel.catalog.find import compatible_gearheads
    from motorsel.cli.progress import open_db

    with open_db(db) as engine:
        data = compatible_gearheads(engine, vendor, part)
    if as_json:
        print_json(data)
        return
    from rich.table import Table

    m, rows = data["motor"], data["gearheads"]
    con = console()
    who = f"[bold]{_t(m['vendor'])} {_t(m['part_number'])}[/]" + (f" {_t(m['name'])}" if m["name"] else "")
    if not rows:
        con.print(f"{who}: the catalogue lists no compatible gearhead (rank and explain can still use an ideal "
                  "gear, --ratio G, or --direct)", soft_wrap=True)  # fmt: skip
        return
    con.print(f"{who}: {len(rows)} compatible gearhead{'s' if len(rows) != 1 else ''}", soft_wrap=True)
    t = Table()
    for head, justify in (("vendor", "left"), ("part number", "left"), ("kind", "left"), ("stages", "right"),
                          ("ratio", "right"), ("efficiency", "right"), ("max torque\nintermittent", "right"),
                          ("max torque\ncontinuous", "right"), ("max input speed\ncont. / int.", "right"),
                          ("inertia", "right"), ("mass", "right")):  # fmt: skip
        t.add_column(head, justify=justify, overflow="fold")
    for g in rows:
        t.add_row(
            _t(g["vendor"]),
            _t(g["part_number"]),
            _t(g["kind"]),
            "-" if g["stages"] is None else f"{g['stages']:g}",
            _ratio(g["ratio"]),
            _scaled(g["efficiency"], 100, "%", ".0f"),
            _scaled(g["max_intermittent_torque"], 1.0, "N·m"),
            _scaled(g["max_continuous_torque"], 1.0, "N·m"),
            _input_speeds(g["max_continuous_input_speed"], g["max_intermittent_input_speed"]),
            _scaled(g["inertia"], 1e7, "g·cm²"),
            _scaled(g["mass"], 1e3, "g"),
        )
    con.print(t)


@app.command("search")
@cli_errors
def search_command(
    text: Annotated[
        str, typer.Argument(metavar="TEXT", help="A name, series or part number, e.g. EC-max16.", show_default=False)
    ],
    table: TableOption = "all",
    vendor: VendorOption = None,
    limit: Annotated[int, typer.Option("--limit", metavar="N", help="Show at most N hits (0 = all).", min=0)] = 30,
    as_json: JsonOption = False,
    db: DbOption = None,
) -> None:
    """Find motors and gearheads by name, series or part number, ignoring case, spaces and punctuation.

    `EC-max16`, `ecmax 16` and `EC-MAX 16` all find "EC-max 16"; a number is matched whole (`EC 6` does not
    find "EC 60"), except at the start of a part number (`5979` finds 597974).  The vendor may lead the text
    (`maxon EC-max 16`).  JSON values are SI.

    Example: motorsel catalog search "EC-max16" --table motor
    """
    from motorsel.catalog.browse import check_vendor
    from motorsel.catalog.find import search
    from motorsel.cli.progress import open_db

    with open_db(db) as engine:
        check_vendor(engine, vendor)
        hits = search(engine, text, table=_table_name(table, True), vendor=vendor)  # type: ignore[arg-type]
    shown = hits if limit == 0 else hits[:limit]
    if as_json:
        print_json({"query": text, "total": len(hits), "matches": shown})
        return
    from rich.table import Table

    con = console()
    if not hits:
        con.print(f"nothing in the catalogue matches {_t(repr(text))} (by name, series or part number)",
                  soft_wrap=True)  # fmt: skip
        return
    t = Table()
    for head in ("", "vendor", "part number", "kind", "name", "details"):
        t.add_column(head, overflow="fold")
    for h in shown:
        if h["table"] == "motor":
            details = f"{_scaled(h['nominal_voltage'], 1.0, 'V')}, stall {_scaled(h['stall_torque'], 1e3, 'mN·m')}"
        else:
            details = f"{_ratio(h['ratio'])}, {_scaled(h['efficiency'], 100, '%', '.0f')}, max " + _scaled(
                h["max_intermittent_torque"], 1.0, "N·m"
            )
        t.add_row(h["table"], _t(h["vendor"]), _t(h["part_number"]), _t(h["kind"]), _t(h["name"]), details)
    con.print(t)
    more = f"; the first {len(shown)} shown (--limit 0 for all)" if len(shown) < len(hits) else ""
    con.print(f"{len(hits)} match{'es' if len(hits) != 1 else ''}{more}.", soft_wrap=True)


@app.command("stats")
@cli_errors
def stats_command(as_json: JsonOption = False, db: DbOption = None) -> None:
    """Count motors (and flagged ones), gearheads and compatible pairs per vendor.

    Example: motorsel catalog stats --json
    """
    from motorsel.catalog.browse import stats
    from motorsel.cli.progress import open_db

    with open_db(db) as engine:
        data = stats(engine)
    if as_json:
        print_json(data)
        return
    from rich.table import Table

    t = Table(title=f"catalogue ({data['import_batches']} import batches)")
    for head in ("vendor", "motors", "flagged motors", "gearheads", "motor-gearhead pairs"):
        t.add_column(head, justify="right")
    for v, d in data["vendors"].items():
        t.add_row(_t(v), str(d["motors"]), str(d["flagged_motors"]), str(d["gearheads"]), str(d["pairs"]))
    tot = data["totals"]
    t.add_row("total", str(tot["motors"]), str(tot["flagged_motors"]), str(tot["gearheads"]), str(tot["pairs"]))
    console().print(t)


@app.command("check")
@cli_errors
def check_command(as_json: JsonOption = False, db: DbOption = None) -> None:
    """The consistency report: each flagged motor, the check it failed and by how much.

    Example: motorsel catalog check
    """
    from motorsel.catalog.browse import flagged_report
    from motorsel.cli.progress import open_db

    with open_db(db) as engine:
        data = flagged_report(engine)
    if as_json:
        print_json(data)
        return
    from rich.table import Table

    t = Table(title=f"{len(data)} flagged motors (kept, left out of rankings unless asked for)")
    for head in ("vendor", "part number", "name", "failed check", "datasheet", "expected", "off by", "message"):
        t.add_column(head, overflow="fold")
    for m in data:
        for c in m["failed"] or [{}]:
            dev = c.get("deviation")
            t.add_row(
                _t(m["vendor"]),
                _t(m["part_number"]),
                _t(m["name"]),
                _t(c.get("name", "")),
                _num(c.get("value")),
                _num(c.get("expected")),
                f"{dev:+.1%}" if dev is not None else "-",
                _t(c.get("message", "")),
            )
    console().print(t)


@app.command("export")
@cli_errors
def export_command(
    file: Annotated[
        Path, typer.Argument(metavar="FILE", help="CSV file to write (motorsel format: header `field [unit]`, SI).")
    ],
    table: Annotated[str, typer.Option("--table", help="motor or gearhead.")] = "motor",
    vendor: VendorOption = None,
    db: DbOption = None,
) -> None:
    """Write the catalogue's motors (or gearheads) as a motorsel CSV that `motorsel import` reads back.

    Example: motorsel catalog export motors.csv --vendor maxon
    """
    from motorsel.catalog.browse import check_vendor
    from motorsel.catalog.export import check_target, export_csv
    from motorsel.cli.progress import open_db

    name = _table_name(table, False)
    check_target(file)  # before the database is opened: a bad target is found before any work
    with open_db(db) as engine:
        check_vendor(engine, vendor)  # before the file is written
        n = export_csv(engine, file, table=name, vendor=vendor)  # type: ignore[arg-type]
    echo(f"wrote {n} {name}s to {file}")
