"""Figures of merit: what a results file says about each FDD design.

Read a campaign's ``results.h5`` (never simulate), score every run of every design (:mod:`.events`), gather
campaign statistics with exact confidence bounds (:mod:`.stats`), check them against each scenario's
requirement in the performance and robustness matrix and rank the designs (:mod:`.matrix`).

>>> from fes.fom import assess
>>> a = assess("results.h5")
>>> a.document["leaderboard"]          # designs, best first
>>> a.runs["hinf_global"].detection_time
"""

from .._lazy import attach

__getattr__, __dir__, __all__ = attach(__name__, {
    ".assessment": ["Assessment", "assess"],
    ".events": ["DesignRuns", "score_design"],
    ".results": ["CampaignResults", "ResultsError", "load"],
    ".stats": ["clopper_pearson", "poisson_upper", "time_stats"],
})
