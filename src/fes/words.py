"""How FES words what it tells the user: counts with their nouns."""

from __future__ import annotations


def counted(n, one: str, many: str | None = None) -> str:
    """``n`` with its noun: ``1 residual``, ``3 residuals``, ``2 alarm classes`` (``many``: the plural where it
    is not ``one`` + s)."""
    return f"{n} {one if n == 1 else many or one + 's'}"
