"""`motorsel explain` (work in progress)."""

from __future__ import annotations


def explain_command() -> None:
    """Explain one candidate for a move (not yet implemented)."""
    raise SystemExit("not implemented")
