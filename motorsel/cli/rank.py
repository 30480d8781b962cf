"""`motorsel rank` (work in progress)."""

from __future__ import annotations


def rank_command() -> None:
    """Rank motors for a move (not yet implemented)."""
    raise SystemExit("not implemented")
