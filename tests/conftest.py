"""Shared test fixtures.

Every test runs with its own data directory and default database, so nothing touches the user's real
``motorsel`` data directory, and without the invoking shell's ``COLUMNS`` / ``LINES``.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"


@pytest.fixture(autouse=True)
def _isolated_data_dir(tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch) -> None:
    home = tmp_path_factory.mktemp("home")
    monkeypatch.setenv("XDG_DATA_HOME", str(home / "data"))
    monkeypatch.setenv("MOTORSEL_DATA_DIR", str(home / "motorsel"))
    monkeypatch.delenv("MOTORSEL_DB", raising=False)
    # the width of captured output is motorsel's own (180 columns when not a terminal) unless a test sets
    # COLUMNS: a shell's COLUMNS, or the 80 x 24 that pytest-xdist gives its workers, must not narrow it
    monkeypatch.delenv("COLUMNS", raising=False)
    monkeypatch.delenv("LINES", raising=False)


def postgres_url() -> str | None:
    """URL of the test PostgreSQL server (``MOTORSEL_TEST_PG_URL``), or None."""
    return os.environ.get("MOTORSEL_TEST_PG_URL") or None


@pytest.fixture
def unwritable(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    """A directory nobody may create files in.  Root may write anywhere, so there the kernel's answer for
    this one directory is stood in for (tempfile.mkstemp raising EACCES), and the check still runs."""
    d = tmp_path / "ro"
    d.mkdir()
    d.chmod(0o555)
    if os.geteuid() == 0:
        real = tempfile.mkstemp

        def mkstemp(*args, **kwargs):
            if Path(kwargs.get("dir") or "") == d:
                raise PermissionError(13, "Permission denied")
            return real(*args, **kwargs)

        monkeypatch.setattr(tempfile, "mkstemp", mkstemp)
    yield d
    d.chmod(0o755)
