"""A figure of merit as text: how ``fes fom``'s tables and the report's print a number."""

from __future__ import annotations

import numpy as np


def fmt(v, digits=3, unit="") -> str:
    """``v`` to ``digits`` significant digits with ``unit`` after it; a count as it is; ``-`` for none or NaN."""
    if v is None:
        return "-"
    if isinstance(v, float) and not np.isfinite(v):
        return "-"
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return f"{v}{unit}"
    return f"{float(v):.{digits}g}{unit}"
