"""Helpers of the campaign tests: the toy database, running a campaign, and reading a results file's
deterministic content with h5py alone (no FES reader), for bit-for-bit comparisons."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "campaign"
DB_PATHS = [str(ROOT / "fesdb" / "catalogue" / "campaign.xml"), str(DATA / "toy.xml")]
PLUGIN = str(DATA / "toy_blocks.py")
CLI_DB = [a for p in DB_PATHS for a in ("--db", p)] + ["--plugin", PLUGIN]


@lru_cache(maxsize=1)
def toy_db():
    from fes.plugins import import_plugins
    from fes.db import load

    import_plugins([PLUGIN])
    return load(DB_PATHS)


def run(campaign, output, executor=None, **kw):
    """Run a campaign of the toy database (a record id or a CampaignSpec) without a progress bar."""
    from fes.campaign.executors import SerialExecutor
    from fes.campaign.runner import run_campaign

    return run_campaign(toy_db(), campaign, output, executor=executor or SerialExecutor(), progress=False,
                        plugins=[PLUGIN], db_paths=DB_PATHS, **kw)


def spec(campaign_id, **changes):
    import dataclasses

    from fes.campaign.spec import CampaignSpec

    s = CampaignSpec.from_db(toy_db(), campaign_id)
    return dataclasses.replace(s, **changes) if changes else s


#: groups whose content depends on the machine or the moment, not on the campaign
VOLATILE = ("provenance", "timings", "design_timings")


def contents(path, skip=("runs/attempts",)) -> dict[str, np.ndarray]:
    """Every dataset of a results file except timings and provenance, as numpy arrays (strings decoded)."""
    out = {}

    def visit(name, obj):
        if not isinstance(obj, h5py.Dataset) or name.split("/")[0] in VOLATILE or name in skip:
            return
        if h5py.check_string_dtype(obj.dtype) is not None:
            out[name] = obj.asstr()[()] if obj.shape else np.array([], dtype=object)
        else:
            out[name] = obj[()]

    with h5py.File(path, "r") as f:
        f.visititems(visit)
    return out


def assert_same_results(a, b, skip=("runs/attempts",)) -> None:
    """Two results files hold the same runs, events and traces, bit for bit (NaN where NaN)."""
    ca, cb = contents(a, skip), contents(b, skip)
    assert sorted(ca) == sorted(cb)
    for name in ca:
        x, y = ca[name], cb[name]
        assert x.dtype == y.dtype, name
        assert x.shape == y.shape, name
        if x.dtype.kind == "f":
            assert np.array_equal(x, y, equal_nan=True), name
        else:
            assert np.array_equal(x, y), name
