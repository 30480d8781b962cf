"""The loader: database -> CatalogArrays (SI numpy arrays), checked against hand-built rows and the raw CSVs."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest
from catalog_db_helpers import bundled_sqlite_fixture, ec90, gearhead, motor, parsed

from motorsel.catalog import db
from motorsel.catalog.load import load_catalog
from motorsel.catalog.parse import locate_catalogs_dir
from motorsel.catalog.records import CompatRecord
from motorsel.catalog.store import store_parsed

bundled_sqlite = bundled_sqlite_fixture()


@pytest.fixture
def engine(tmp_path):
    eng = db.make_engine(f"sqlite:///{tmp_path / 'load.sqlite'}")
    db.ensure_schema(eng)
    store_parsed(
        eng,
        parsed(
            "m.csv",
            "motor",
            [
                ec90(line=2),
                motor("B1", vendor="FAULHABER", key="FH_B1", line=3, nominal_voltage=12.0, rotor_inertia=2e-7),
                motor("X", vendor="FAULHABER", key="FH_X", line=4, flagged=True, nominal_voltage=6.0),
            ],
        ),
    )
    store_parsed(
        eng,
        parsed(
            "g.csv",
            "gearhead",
            [
                gearhead(
                    "G4", key="MM_G4", line=2, ratio=4.0, inertia=3e-10, efficiency=0.9, max_intermittent_torque=0.5
                ),
                gearhead("G16", key="MM_G16", line=3, ratio=16.0, mass=0.1),
            ],
        ),
    )
    store_parsed(eng, parsed("fg.csv", "gearhead", [gearhead("F9", vendor="FAULHABER", key="FH_F9", ratio=9.0)]))
    store_parsed(
        eng,
        parsed(
            "c.csv",
            "compatibility",
            compat=[
                CompatRecord(1, "MM_597974", ["MM_G*"]),
                CompatRecord(2, "FH_B1", ["FH_F9"]),
                CompatRecord(3, "FH_X", ["FH_F9"]),
            ],
        ),
    )
    yield eng
    eng.dispose()


def test_motors_in_si_with_nan_for_not_given(engine):
    m = load_catalog(engine).motors
    assert list(m.part_number) == ["597974", "B1", "X"]
    assert list(m.vendor) == ["maxon", "FAULHABER", "FAULHABER"]
    assert m.stall_torque[0] == 14.6 and m.rotor_inertia[0] == 5.1e-4 and m.mechanical_time_constant[0] == 7.72e-3
    assert m.no_load_speed[0] == pytest.approx(2080 * 2 * math.pi / 60, rel=1e-15)
    assert math.isnan(m.stall_torque[1]) and m.rotor_inertia[1] == 2e-7
    assert list(m.flagged) == [False, False, True]
    assert m.id.dtype == np.int64 and m.stall_torque.dtype == np.float64 and m.flagged.dtype == np.bool_
    assert list(m.kind) == ["", "", ""]  # not given -> empty text


def test_pairs_point_at_their_motor_and_carry_the_gearhead_values(engine):
    a = load_catalog(engine)
    p = a.pairs
    got = sorted(zip(a.motors.part_number[p.motor_index], p.part_number, p.ratio, strict=True))
    assert got == [("597974", "G16", 16.0), ("597974", "G4", 4.0), ("B1", "F9", 9.0), ("X", "F9", 9.0)]
    g4 = list(p.part_number).index("G4")
    assert (p.inertia[g4], p.efficiency[g4], p.max_intermittent_torque[g4]) == (3e-10, 0.9, 0.5)
    assert math.isnan(p.mass[g4]) and p.mass[list(p.part_number).index("G16")] == 0.1


def test_filters_drop_motors_and_their_pairs(engine):
    a = load_catalog(engine, include_flagged=False)
    assert list(a.motors.part_number) == ["597974", "B1"]
    assert sorted(a.motors.part_number[a.pairs.motor_index]) == ["597974", "597974", "B1"]
    f = load_catalog(engine, vendors=["FAULHABER"])
    assert list(f.motors.part_number) == ["B1", "X"]
    assert list(f.motors.part_number[f.pairs.motor_index]) == ["B1", "X"]


def test_empty_database_gives_empty_arrays(tmp_path):
    eng = db.make_engine(f"sqlite:///{tmp_path / 'empty.sqlite'}")
    db.ensure_schema(eng)
    a = load_catalog(eng)
    assert len(a.motors) == 0 and len(a.pairs) == 0
    assert a.motors.stall_torque.dtype == np.float64 and a.pairs.motor_index.dtype == np.int64
    eng.dispose()


def _csv_rows(name: str) -> list[list[str]]:
    with open(locate_catalogs_dir() / name, encoding="utf-8", newline="") as fh:
        return list(csv.reader(fh))


def test_bundled_catalogue_counts_and_values_match_the_source_files(bundled_sqlite):
    eng = db.make_engine(bundled_sqlite)
    a = load_catalog(eng)
    eng.dispose()
    m, p = a.motors, a.pairs
    vendors, counts = np.unique(m.vendor.astype(str), return_counts=True)
    # PROVENANCE.md: 641 maxon rows, 237 FAULHABER (the 7 datasheet-page motors are MGDB rows too), 148, 9
    assert dict(zip(vendors, counts.tolist(), strict=True)) == {
        "maxon": 641,
        "FAULHABER": 237,
        "Allied Motion": 148,
        "T-MOTOR": 9,
    }
    pair_vendor = m.vendor[p.motor_index]
    assert int(np.sum(pair_vendor == "maxon")) == 60143  # PROVENANCE.md: 60,143 maxon pairs
    # the maxon compatibility file, expanded by hand here: every exact key of every row
    comp = _csv_rows("mgdb_maxon_compatibility.csv")
    assert sum(len(r) - 1 for r in comp) == 60143  # maxon lists have no prefixes
    # one specific pair: first row of the file, its first gearhead, ratio as printed in the gearbox file
    motor_part, gh_part = comp[0][0].removeprefix("MM_"), comp[0][1].removeprefix("MM_")
    gb = {r[0]: r for r in _csv_rows("mgdb_maxon_gearboxes.csv")[1:]}
    i = int(np.flatnonzero(m.part_number == motor_part)[0])
    sel = (p.motor_index == i) & (p.part_number == gh_part)
    assert int(sel.sum()) == 1
    assert p.ratio[sel][0] == float(gb[comp[0][1]][5]) and p.inertia[sel][0] == float(gb[comp[0][1]][7])
    assert int(np.sum(p.motor_index == i)) == len(comp[0]) - 1
    # maxon 597974 as printed: 14600 mNm, 5100 gcm², 2080 rpm
    j = int(np.flatnonzero(m.part_number == "597974")[0])
    assert m.stall_torque[j] == pytest.approx(14.6, rel=1e-12)
    assert m.rotor_inertia[j] == pytest.approx(5.1e-4, rel=1e-12)
    assert m.no_load_speed[j] == pytest.approx(2080 * 2 * math.pi / 60, rel=1e-12)
    assert np.all(np.isfinite(p.ratio)) and np.all(p.ratio > 0)
