"""The README is tested: its quick start is the CI's test command, and every command of its tour runs.

Each ``motorsel ...`` line of a ``console`` block in the tour is run in-process (typer's CliRunner) from a
scratch directory that sees the repository's ``data/`` and ``catalogs/``, on a database holding the
bundled catalogue; the Python block ("In Python / a notebook") is executed too, and what it says a notebook
shows is checked.
"""

from __future__ import annotations

import os
import re
import shlex
from pathlib import Path
from typing import Any

import pytest
from selection_helpers import bundled_db_url  # noqa: F401
from typer.testing import CliRunner

from motorsel.cli import app

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text(encoding="utf-8")


def _section(title: str) -> str:
    start = README.index(f"\n## {title}\n")
    end = README.find("\n## ", start + 1)
    return README[start : end if end != -1 else None]


def _blocks(text: str, lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", text, flags=re.S)


def _tour_commands() -> list[str]:
    lines = [ln.strip() for block in _blocks(_section("A tour"), "console") for ln in block.splitlines()]
    return [ln for ln in lines if ln.startswith("motorsel ")]


def test_quick_start_is_two_commands_and_the_second_is_what_ci_runs() -> None:
    blocks = _blocks(_section("Quick start"), "console")
    assert len(blocks) == 2 and all(len(b.strip().splitlines()) == 1 for b in blocks)
    install_run, install_test = (b.strip() for b in blocks)
    assert "pip install ." in install_run and "motorsel rank data/examples/" in install_run
    example = install_run.split("motorsel rank ")[1].split()[0]
    assert (REPO / example).is_file()
    assert "pip install -e '.[test]'" in install_test and install_test.endswith("python -m pytest -q -n auto")
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8")
    assert "pip install -q -e '.[test]'" in ci and 'python" -m pytest -q -n auto' in ci


def test_the_tour_shows_every_command_group() -> None:
    groups = {shlex.split(c)[1] for c in _tour_commands()}
    assert {"rank", "explain", "catalog", "import", "paper"} <= groups


@pytest.fixture
def scratch(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, bundled_db_url: str) -> Path:  # noqa: F811
    for name in ("data", "catalogs"):
        (tmp_path / name).symlink_to(REPO / name)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MOTORSEL_DB", bundled_db_url)
    return tmp_path


@pytest.mark.parametrize("command", _tour_commands())
def test_tour_command_runs(command: str, scratch: Path) -> None:
    args = shlex.split(command)[1:]
    res = CliRunner().invoke(app, args, catch_exceptions=False)
    assert res.exit_code == 0, f"{command}\n{res.output}"
    assert res.output.strip()
    for i, arg in enumerate(args[:-1]):  # files the command says it writes exist and are not empty
        if arg in ("--export", "--plot", "--out"):
            target = scratch / args[i + 1]
            files = list(target.iterdir()) if target.is_dir() else [target]
            assert files and all(f.stat().st_size > 0 for f in files), command


def test_python_example_runs(scratch: Path) -> None:
    (code,) = _blocks(README, "python")
    namespace: dict[str, Any] = {}
    exec(compile(code, "README.md", "exec"), namespace)
    df = namespace["df"]
    assert len(df) > 0 and os.environ["MOTORSEL_DB"]  # ranked from the test database
    # what the block says a notebook shows: a short repr, an HTML table with units, unit-named columns, figures
    result, ex = namespace["result"], namespace["ex"]
    assert (
        repr(result).startswith("<RankResult data/examples/pick_and_place.toml: 90° in 60 ms")
        and len(repr(result)) < 800
    )
    assert repr(ex).startswith("<Explanation data/examples/pick_and_place.toml: maxon 283833 (EC-max 16")
    assert "<th>peak current [A]</th>" in result._repr_html_() and "<th>margin [%]</th>" in ex._repr_html_()
    assert "peak_current [A]" in df.columns and list(df["peak_current [A]"]) == [
        c["peak_current"] for c in result.candidates
    ]
    assert type(namespace["fig"]).__name__ == "Figure"
    assert list(namespace["figures"]) == ["move", "speed_torque", "ratio_sweep", "series_sweep", "fig3", "utilisation"]
