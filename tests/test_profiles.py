"""Profile files: the bundled ones load; bad profiles fail with a clear message."""

from __future__ import annotations

from pathlib import Path

import pytest

from motorsel.catalog.profiles import bundled_profiles, get_profile, normalise_vendor
from motorsel.errors import CatalogError

BASE = """format = 1
table = "motor"
vendor = "maxon"
part_number = "{Part number}"
"""


def _load(tmp_path: Path, text: str) -> str:
    path = tmp_path / "p.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(CatalogError) as err:
        get_profile(path)
    return str(err.value).replace(str(path), "P")


def test_bundled_profiles_load() -> None:
    names = set(bundled_profiles())
    assert names == {
        "maxon_web", "faulhaber_page_0816", "faulhaber_page_1331", "mgdb_motors", "mgdb_gearheads",
        "mgdb_compatibility",
    }  # fmt: skip
    assert get_profile("maxon_web").vendor == "maxon"
    assert get_profile("faulhaber_page_0816").decimal == ","


@pytest.mark.parametrize(
    ("raw", "expected"),
    [("Maxon", "maxon"), ("Faulhaber", "FAULHABER"), ("Allied_Motion", "Allied Motion"), ("Tmotor", "T-MOTOR"),
     ("Acme_Drives", "Acme Drives")],
)  # fmt: skip
def test_vendor_normalisation(raw: str, expected: str) -> None:
    assert normalise_vendor(raw) == expected


def test_unknown_top_level_key(tmp_path: Path) -> None:
    assert _load(tmp_path, BASE + 'colour = "red"\n').startswith("profile P: unknown key 'colour'; allowed keys: ")


def test_unknown_column_key(tmp_path: Path) -> None:
    text = BASE + '[columns."Stall torque [mNm]"]\nfield = "stall_torque"\nunits = "mNm"\n'
    assert _load(tmp_path, text).startswith("profile P: unknown key 'units' in column 'Stall torque [mNm]'")


def test_unknown_field(tmp_path: Path) -> None:
    text = BASE + '[columns."X"]\nfield = "stall_torq"\n'
    assert _load(tmp_path, text).startswith("profile P: column 'X': unknown field 'stall_torq'; known motor fields: ")


def test_format_version_and_table(tmp_path: Path) -> None:
    assert _load(tmp_path, BASE.replace("format = 1", "format = 2")) == (
        "profile P: 'format' must be 1 (the profile format version), not 2"
    )
    assert _load(tmp_path, BASE.replace('"motor"', '"servo"')) == (
        "profile P: 'table' must be 'motor', 'gearhead' or 'compatibility', not 'servo'"
    )


def test_vendor_exactly_once(tmp_path: Path) -> None:
    text = BASE + 'vendor_column = "manufacturer"\n'
    assert _load(tmp_path, text) == "profile P: give exactly one of 'vendor' (a constant) and 'vendor_column'"


def test_not_toml_and_missing(tmp_path: Path) -> None:
    assert _load(tmp_path, "format = = 1").startswith("profile P: not valid TOML")
    with pytest.raises(CatalogError, match=r"^profile .*nope\.toml: no such file$"):
        get_profile(tmp_path / "nope.toml")
