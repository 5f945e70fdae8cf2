"""The benchmark report: figures (matplotlib), one self-contained HTML file and a PDF, from a results file.

>>> from fes.report import build_report
>>> build_report("results.h5", "fes-report")
"""

from .._lazy import attach

__getattr__, __dir__, __all__ = attach(__name__, {".build": ["ReportFiles", "build_report"]})
