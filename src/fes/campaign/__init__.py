"""Monte Carlo campaigns: scenarios x designs x samples, run in chunks on an executor, results crash-safe.

>>> from fes import db, campaign
>>> summary = campaign.run_campaign(db.load(), "tuning", "results.h5", workers=2)
>>> res = campaign.ResultsFile("results.h5")
>>> t, y = res.trace(12, "act_ail_li.surface")
>>> campaign.replay_run("results.h5", 12).matches      # re-simulated bit for bit
True

(In a script, under ``if __name__ == "__main__":``: the local workers are processes that import it.
``docs/python-api.md`` has the whole example, tested.)

Modules: :mod:`~fes.campaign.spec` (campaign records), :mod:`~fes.campaign.sampling` (random, Latin hypercube,
grid), :mod:`~fes.campaign.chunks` (run ids, cases, chunks), :mod:`~fes.campaign.executors` (serial, local
processes, Dask), :mod:`~fes.campaign.worker` (a chunk's simulation), :mod:`~fes.campaign.store` (shards,
manifest, merge, reading), :mod:`~fes.campaign.runner` (the driver), :mod:`~fes.campaign.replay`. The results
layout is documented in ``docs/results-format.md``.
"""

from __future__ import annotations

import importlib

#: public name -> module that defines it (imported on first use, so that ``fes --help`` stays quick)
_EXPORTS = {
    "CampaignSpec": "spec",
    "CampaignError": "spec",
    "run_campaign": "runner",
    "plan_campaign": "runner",
    "CampaignSummary": "runner",
    "SerialExecutor": "executors",
    "ProcessExecutor": "executors",
    "DaskExecutor": "executors",
    "make_executor": "executors",
    "ResultsFile": "store",
    "status_summary": "store",
    "replay_run": "replay",  # fes.campaign.replay is the module
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'fes.campaign' has no attribute {name!r}")
    attr = "replay" if name == "replay_run" else name
    return getattr(importlib.import_module(f".{module}", __name__), attr)
