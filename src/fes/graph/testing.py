"""Helpers to build blocks and graphs in Python, for tests and notebooks.

``make_block`` fills the parameters a test does not give from the catalogue defaults of the shipped database,
and broadcasts every value to the per-run form ``(n_runs, *shape)`` a block receives from the assembly. Wrap
a value in :class:`PerRun` to give each run its own value.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Mapping

import numpy as np

from .block import Block, BlockContext, Params, block_class


class PerRun:
    """A parameter value given per run: an array (n_runs, *shape)."""

    def __init__(self, values):
        self.values = np.asarray(values, dtype=float)


@lru_cache(maxsize=1)
def _catalogue():
    from ..db import load

    return load().types


def make_block(
    type_name: str,
    name: str,
    params: Mapping[str, object] | None = None,
    n_runs: int = 1,
    base_step: float = 0.01,
    seed: int = 0,
    run_indices=None,
    operating_point: Mapping[str, np.ndarray] | None = None,
    attachments: list | None = None,
    use_catalogue: bool = True,
    quiet=None,
) -> Block:
    """An instance of the block registered for ``type_name``, with catalogue defaults for missing params;
    ``quiet`` (a bool per run) marks the batch's nominal runs (:attr:`fes.graph.block.BlockContext.quiet`)."""
    cls = block_class(type_name)
    if cls is None:
        raise KeyError(f"no block registered for type {type_name!r}")
    given = dict(params or {})
    merged: dict[str, object] = {}
    if use_catalogue:
        spec = _catalogue().get(type_name)
        if spec is not None:
            for pname, ps in spec.parameters.items():
                if ps.default is not None:
                    merged[pname] = ps.default
    merged.update(given)
    out = Params()
    for key, v in merged.items():
        if isinstance(v, str):
            out[key] = v
        elif isinstance(v, PerRun):
            if v.values.shape[0] != n_runs:
                raise ValueError(f"PerRun value of {key!r} has {v.values.shape[0]} rows, expected {n_runs}")
            out[key] = v.values
        else:
            a = np.asarray(v, dtype=float)
            out[key] = np.ascontiguousarray(np.broadcast_to(a, (n_runs, *a.shape)))
    runs = np.arange(n_runs, dtype=np.int64) if run_indices is None else np.asarray(run_indices, dtype=np.int64)
    ctx = BlockContext(name=name, n_runs=n_runs, base_step=base_step, seed=seed, run_indices=runs,
                       operating_point=dict(operating_point or {}), attachments=list(attachments or []),
                       quiet=None if quiet is None else np.asarray(quiet, dtype=bool))
    return cls(out, ctx)
