"""The shared CLI error handling: clean one-line messages, exit codes, no markup surprises."""

from __future__ import annotations

import typer
from typer.testing import CliRunner

from motorsel.cli._common import cli_errors, print_json
from motorsel.errors import CatalogError, MoveFileError


def _app(exc: Exception) -> typer.Typer:
    app = typer.Typer()

    @app.command()
    @cli_errors
    def boom() -> None:
        raise exc

    @app.command()
    def other() -> None:  # a second command so that typer keeps the sub-command name
        pass

    return app


def test_error_message_keeps_square_brackets_and_has_no_traceback() -> None:
    result = CliRunner().invoke(_app(MoveFileError("m.toml line 2: [load] inertai: unknown key; [/] x")), ["boom"])
    assert result.exit_code == 2
    assert "error: m.toml line 2: [load] inertai: unknown key; [/] x" in result.output
    assert "Traceback" not in result.output


def test_exit_code_follows_the_error_class() -> None:
    assert CliRunner().invoke(_app(CatalogError("bad")), ["boom"]).exit_code == 2


def test_missing_file_is_reported_by_name() -> None:
    result = CliRunner().invoke(_app(FileNotFoundError(2, "No such file", "nope.toml")), ["boom"])
    assert result.exit_code == 2
    assert "error: file not found: nope.toml" in result.output


def test_print_json_maps_non_finite_to_null(capsys) -> None:
    print_json({"a": float("inf"), "b": [1.0, float("nan")], "c": 2})
    assert capsys.readouterr().out.split() == [
        "{",
        '"a":',
        "null,",
        '"b":',
        "[",
        "1.0,",
        "null",
        "],",
        '"c":',
        "2",
        "}",
    ]


def test_print_json_writes_negative_zero_as_zero(capsys) -> None:
    import numpy as np

    print_json({"a": -0.0, "b": [np.float64(-0.0), -1e-300], "c": np.array([-0.0, 2.0])})
    assert "".join(capsys.readouterr().out.split()) == '{"a":0.0,"b":[0.0,-1e-300],"c":[0.0,2.0]}'
