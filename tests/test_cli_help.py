"""Help that reads (issue 11): every command's ``--help`` has a description and an example, shows the text in
square brackets it was given (``[load]``, ``[unit]``: typer's rich markup read them as tags and printed
``( inertia, distance, time; optional , , , , )``), and shows on/off options as flags (``--json``, not
``--json <bool>``).  ``rank --help`` points to the move-file reference, docs/move-file.md."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

from motorsel.cli import app

REPO = Path(__file__).resolve().parents[1]


def _commands() -> list[tuple[list[str], object]]:
    out = []

    def walk(cmd: object, path: list[str]) -> None:
        out.append((path, cmd))
        if hasattr(cmd, "list_commands"):  # the root loads its commands when asked (motorsel.cli._LazyGroup)
            for name in sorted(cmd.list_commands(None)):  # type: ignore[attr-defined]
                walk(cmd.get_command(None, name), [*path, name])  # type: ignore[attr-defined]

    walk(typer.main.get_command(app), [])
    return out


COMMANDS = _commands()


def _help(path: list[str]) -> str:
    res = CliRunner().invoke(app, [*path, "--help"], env={"COLUMNS": "120"}, catch_exceptions=False)
    assert res.exit_code == 0, res.output
    return res.stdout


def _flat(text: str) -> str:
    """The text as one line: every run of white space one space."""
    return " ".join(text.split())


def _shown(source: str) -> str:
    """What a help source text should read as."""
    return _flat(source)


def test_the_tree_holds_every_command() -> None:
    names = {" ".join(p) for p, _ in COMMANDS}
    assert {"rank", "explain", "import", "catalog search", "catalog gearheads", "catalog export", "db seed",
            "paper fig3"} <= names  # fmt: skip


@pytest.mark.parametrize("path", [p for p, _ in COMMANDS], ids=lambda p: " ".join(p) or "motorsel")
def test_every_command_has_a_description_and_an_example(path: list[str]) -> None:
    cmd = dict((tuple(p), c) for p, c in COMMANDS)[tuple(path)]
    first = (cmd.help or "").strip().split("\n\n")[0]  # type: ignore[attr-defined]
    assert first and len(first) <= 120, f"no one-line description: {first!r}"
    out = _flat(_help(path))
    assert _shown(first) in out
    assert re.search(r"Example: motorsel " + re.escape(" ".join(path)), out), out


@pytest.mark.parametrize("path", [p for p, _ in COMMANDS], ids=lambda p: " ".join(p) or "motorsel")
def test_no_text_in_square_brackets_is_swallowed(path: list[str]) -> None:
    cmd = dict((tuple(p), c) for p, c in COMMANDS)[tuple(path)]
    sources = [cmd.help or ""] + [getattr(p, "help", None) or "" for p in cmd.params]  # type: ignore[attr-defined]
    out = _flat(_help(path))
    for source in sources:
        for bracketed in re.findall(r"\[[^\[\]]*\]", _shown(source)):
            assert bracketed in out, f"{bracketed!r} of {source!r} is not shown"
        assert "``" not in out  # reStructuredText quotes are for docstrings, not for help


@pytest.mark.parametrize("path", [p for p, _ in COMMANDS], ids=lambda p: " ".join(p) or "motorsel")
def test_flags_show_as_flags(path: list[str]) -> None:
    cmd = dict((tuple(p), c) for p, c in COMMANDS)[tuple(path)]
    out = _help(path)
    assert "<bool>" not in out
    flags = [o for p in cmd.params if getattr(p, "is_flag", False) for o in p.opts]  # type: ignore[attr-defined]
    rows = [ln.strip() for ln in out.splitlines() if re.match(r"\s+-", ln)]  # the Options list's rows
    for flag in flags:
        (row,) = [r for r in rows if re.match(rf"{re.escape(flag)}\b", r)]
        assert re.match(rf"{re.escape(flag)}\s{{2,}}[A-Z]", row), row  # the flag, then its help: no type


GROUPS = [p for p, c in COMMANDS if hasattr(c, "list_commands")]


@pytest.mark.parametrize("path", GROUPS, ids=lambda p: " ".join(p) or "motorsel")
def test_a_group_lists_each_command_with_its_whole_description(path: list[str]) -> None:
    """click's plain help cuts a command's line at its first sentence or the terminal's width ("..."): each command's
    line in its group's list is its help's first paragraph, whole, at 80 columns too."""
    cmd = dict((tuple(p), c) for p, c in COMMANDS)[tuple(path)]
    res = CliRunner().invoke(app, [*path, "--help"], env={"COLUMNS": "80"}, catch_exceptions=False)
    listing = _flat(res.stdout.split("Commands:", 1)[1])
    for name in cmd.list_commands(None):  # type: ignore[attr-defined]
        first = (cmd.get_command(None, name).help or "").split("\n\n")[0]  # type: ignore[attr-defined]
        assert f"{name} {_flat(first)}" in listing, (name, listing)
    assert "..." not in listing.replace("0.05 ... 50", "")  # fig1's own "Gamma = 0.05 ... 50"


def test_the_root_loads_only_the_command_asked_for() -> None:
    """``motorsel --help`` lists every command without importing one; ``motorsel rank`` imports rank's module alone
    (in a fresh interpreter: this one has them all)."""
    import subprocess
    import sys

    code = (
        "import sys; from typer.testing import CliRunner; from motorsel.cli import app; "
        "r = CliRunner().invoke(app, sys.argv[1:]); assert r.exit_code == 0, r.output; "
        "print(sorted(m for m in sys.modules if m.startswith('motorsel.cli.')))"
    )
    run = [sys.executable, "-c", code]
    assert subprocess.run([*run, "--help"], capture_output=True, text=True, check=True).stdout.split() == [
        "['motorsel.cli._common']"
    ]
    loaded = subprocess.run([*run, "rank", "--help"], capture_output=True, text=True, check=True).stdout
    assert loaded.strip() == "['motorsel.cli._common', 'motorsel.cli.rank']"


def test_rank_help_names_the_tables_and_points_to_the_reference() -> None:
    out = _flat(_help(["rank"]))
    assert (
        "MOVE.toml is a move file: [load] inertia, distance, time (a real axis: a [mechanism] and the load's mass "
        "and forces); optional [coupling], [drive], [duty], [filter] (vendors, kinds, mass and price limits) and "
        "[rank]. Every table and key, with units and defaults: docs/move-file.md; examples in data/examples/."
    ) in out
    assert (REPO / "docs" / "move-file.md").is_file()
    for text in (
        '--time TIME The move time in place of the file\'s, e.g. "0.3 s".',
        '--mass MASS The moving mass in place of the file\'s, e.g. "5 kg" (only for a move file with a linear '
        "[mechanism]).",
        "--json Print machine-readable JSON (SI units) instead of a table.",
        "--include-infeasible Also list rejected candidates, with their reasons.",
    ):
        assert text in out, text


def test_catalog_export_help_keeps_the_unit_of_its_header() -> None:
    assert "CSV file to write (motorsel format: header `field [unit]`, SI)." in _flat(_help(["catalog", "export"]))


@pytest.mark.parametrize("path", [p for p, _ in COMMANDS], ids=lambda p: " ".join(p) or "motorsel")
def test_paragraphs_are_left_to_the_terminal_to_wrap(path: list[str]) -> None:
    """A docstring's line breaks must not reach the help: written at 120 columns, it broke mid-sentence at 80."""
    cmd = dict((tuple(p), c) for p, c in COMMANDS)[tuple(path)]
    assert "\n" not in (cmd.help or "").replace("\n\n", ""), cmd.help  # type: ignore[attr-defined]


def test_reflow() -> None:
    from motorsel.cli._common import reflow

    assert (
        reflow("""First line.

        A paragraph written
        over  two lines.

        Example: motorsel x
        """)
        == "First line.\n\nA paragraph written over two lines.\n\nExample: motorsel x"
    )
    assert reflow(None) is None
