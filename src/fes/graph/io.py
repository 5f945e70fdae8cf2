"""The simulation file written by ``fes simulate``: logged signals of a batch of runs, in HDF5.

Layout (open it with h5py without FES)::

    /                      attrs: format "fes-simulation", format_version, fes_version, scenario, seed,
                                  n_runs, base_step (s), duration (s), decimation, database_hash, nominal
    /time                  (T,) float64, s
    /signals/<block.port>  (n_runs, T, *shape) float32, attrs: unit
    /runs/run_index        (n_runs,) int64
    /runs/diverged         (n_runs,) bool
    /runs/diverged_time    (n_runs,) float64, s (NaN where the run did not diverge)
    /runs/diverged_signal  (n_runs,) str, the first state found not finite
    /runs/diverged_source  (n_runs,) str, the output the non-finite value came from (block.port), where told
    /parameters/<record.param>  (n_runs, *shape) float64, the per-run values in SI
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from .. import __version__
from ..errors import FesError
from .engine import SimulationResult

FORMAT = "fes-simulation"
FORMAT_VERSION = "1"


def write_simulation(
    path: str | os.PathLike,
    result: SimulationResult,
    *,
    scenario: str,
    seed: int,
    duration: float,
    decimation: int,
    database_hash: str,
    nominal: bool,
    units: dict[str, str] | None = None,
    parameters: dict[str, np.ndarray] | None = None,
) -> Path:
    """Write ``result`` to ``path`` atomically (a temporary file renamed into place)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with h5py.File(tmp, "w") as f:
        f.attrs.update(
            format=FORMAT, format_version=FORMAT_VERSION, fes_version=__version__, scenario=scenario, seed=seed,
            n_runs=result.n_runs, base_step=result.base_step, duration=duration, decimation=decimation,
            database_hash=database_hash, nominal=nominal,
        )
        f.create_dataset("time", data=result.time)
        sig = f.create_group("signals")
        for name, data in result.signals.items():
            ds = sig.create_dataset(name, data=data, compression="gzip", compression_opts=4, shuffle=True)
            ds.attrs["unit"] = (units or {}).get(name, "")
        runs = f.create_group("runs")
        runs.create_dataset("run_index", data=result.run_indices)
        runs.create_dataset("diverged", data=result.diverged)
        runs.create_dataset("diverged_time", data=result.diverged_time)
        runs.create_dataset("diverged_signal", data=np.array(result.diverged_signal, dtype=h5py.string_dtype()))
        source = result.diverged_source or [""] * result.n_runs
        runs.create_dataset("diverged_source", data=np.array(source, dtype=h5py.string_dtype()))
        pg = f.create_group("parameters")
        for name, v in (parameters or {}).items():
            pg.create_dataset(name, data=v)
    os.replace(tmp, path)
    return path


@dataclass
class SimulationFile:
    """A simulation file read back: attributes, time, and signals loaded on demand."""

    path: Path
    attrs: dict
    time: np.ndarray
    signal_names: list[str]

    def signal(self, name: str) -> np.ndarray:
        with h5py.File(self.path, "r") as f:
            return f["signals"][name][()]

    def unit(self, name: str) -> str:
        with h5py.File(self.path, "r") as f:
            return str(f["signals"][name].attrs.get("unit", ""))


def read_simulation(path: str | os.PathLike) -> SimulationFile:
    """Open a file written by :func:`write_simulation`, with a clear error for anything else."""
    path = Path(path)
    if not path.is_file():
        raise FesError(f"{path}: " + ("a folder, not a simulation file" if path.is_dir() else "no such file"))
    try:
        with h5py.File(path, "r") as f:
            attrs = dict(f.attrs)
            if attrs.get("format") != FORMAT:
                raise FesError(f"{path}: not a FES simulation file (written by fes simulate)")
            return SimulationFile(path, attrs, f["time"][()], sorted(f["signals"].keys()))
    except OSError as exc:
        raise FesError(f"{path}: cannot be read as HDF5 ({exc})") from None
