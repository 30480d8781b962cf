"""Safety on SQLite: two imports at once both finish; a killed import leaves the database as it was.

Real subprocesses (``python -m motorsel import``) on one SQLite file; the store's test hook
(``MOTORSEL_TEST_STORE_SLEEP``) holds the write transaction open after the rows are written.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from catalog_db_helpers import fresh_pg_url
from sqlalchemy import func, select, text

from motorsel.catalog import db
from motorsel.catalog.models import ImportBatch, Motor
from motorsel.catalog.parse import locate_catalogs_dir
from motorsel.catalog.store import SLEEP_HOOK_ENV

CATALOGS = locate_catalogs_dir()
MAXON = CATALOGS / "maxon_web_2019_ekrimsk.csv"
FAULHABER = CATALOGS / "mgdb_faulhaber_motors.csv"
ALLIED = CATALOGS / "mgdb_allied_motion_motors.csv"


def _start(url: str, path: Path, sleep: float | None = None, *extra: str) -> subprocess.Popen:
    env = dict(os.environ)
    env.pop(SLEEP_HOOK_ENV, None)
    if sleep is not None:
        env[SLEEP_HOOK_ENV] = str(sleep)
    return subprocess.Popen(
        [sys.executable, "-m", "motorsel", "import", str(path), "--db", url, *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )


def _wait_for_hook(proc: subprocess.Popen, timeout: float = 60.0) -> None:
    """Block until the subprocess reports that it sleeps inside its transaction."""
    deadline = time.monotonic() + timeout
    assert proc.stdout is not None
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if "motorsel-store-hook" in line:
            return
        if not line and proc.poll() is not None:
            raise AssertionError(f"import ended before the hook: rc={proc.returncode} {proc.stderr.read()}")
    raise AssertionError("the import never reached its transaction hook")


def _counts(url: str) -> dict[str, int]:
    engine = db.make_engine(url)
    with engine.connect() as conn:
        out = {v: n for v, n in conn.execute(select(Motor.vendor, func.count()).group_by(Motor.vendor))}
        out["batches"] = conn.execute(select(func.count()).select_from(ImportBatch)).scalar_one()
        assert conn.execute(text("PRAGMA integrity_check")).scalar_one() == "ok"
    engine.dispose()
    return out


def test_two_imports_at_once_on_a_fresh_sqlite_file_both_finish(tmp_path):
    url = f"sqlite:///{tmp_path / 'shared.sqlite'}"
    first = _start(url, MAXON, sleep=2.0)  # creates the schema, then holds the write lock for 2 s
    _wait_for_hook(first)
    second = _start(url, FAULHABER)  # must wait for the lock (busy timeout), not fail
    third = _start(url, ALLIED)
    outs = [p.communicate(timeout=120) for p in (first, second, third)]
    for p, (out, err) in zip((first, second, third), outs, strict=True):
        assert p.returncode == 0, (out, err)
    assert _counts(url) == {"maxon": 641, "FAULHABER": 237, "Allied Motion": 148, "batches": 3}


def test_killed_import_leaves_the_database_as_it_was(tmp_path):
    url = f"sqlite:///{tmp_path / 'kill.sqlite'}"
    done = subprocess.run(
        [sys.executable, "-m", "motorsel", "import", str(ALLIED), "--db", url],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    before = _counts(url)
    victim = _start(url, MAXON, sleep=60.0)
    _wait_for_hook(victim)  # 641 rows and the batch are written, not committed
    victim.send_signal(signal.SIGKILL)
    victim.communicate(timeout=30)  # reaps it and closes its pipes
    assert victim.returncode == -signal.SIGKILL
    assert _counts(url) == before == {"Allied Motion": 148, "batches": 1}
    # the lock died with the process: the same import now goes through
    again = subprocess.run(
        [sys.executable, "-m", "motorsel", "import", str(MAXON), "--db", url],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert again.returncode == 0, again.stderr
    assert _counts(url) == {"Allied Motion": 148, "maxon": 641, "batches": 2}


@pytest.mark.postgres
def test_the_same_file_imported_twice_at_once_on_postgresql(tmp_path):
    """The advisory lock serialises the two: the second waits, then finds the file already imported
    (without the lock both would insert the same 641 rows and one would hit the unique constraint)."""
    url, cleanup = fresh_pg_url()
    try:
        first = _start(url, MAXON, 2.0)  # holds motorsel's advisory lock inside its transaction
        _wait_for_hook(first)
        second = _start(url, MAXON, None, "--json")
        _, err1 = first.communicate(timeout=120)
        out2, err2 = second.communicate(timeout=120)
        assert first.returncode == 0, err1
        assert second.returncode == 0, err2
        assert json.loads(out2)["files"][0]["status"] == "unchanged"
        engine = db.make_engine(url)
        with engine.connect() as conn:
            got = dict(conn.execute(select(Motor.vendor, func.count()).group_by(Motor.vendor)).all())
            batches = conn.execute(select(func.count()).select_from(ImportBatch)).scalar_one()
        engine.dispose()
        assert got == {"maxon": 641} and batches == 1
    finally:
        cleanup()
