"""`motorsel import` (work in progress)."""

from __future__ import annotations


def import_command() -> None:
    """Import vendor datasheets (not yet implemented)."""
    raise SystemExit("not implemented")
