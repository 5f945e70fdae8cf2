"""Output files checked before the work that fills them, so that a bad path costs nothing computed."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from .errors import UsageError


#: the names an HDF5 file a command writes may have
HDF5_SUFFIXES = (".h5", ".hdf5")


def output_file(path: str | os.PathLike, *, option: str = "-o", keep_results: bool = True,
                suffixes: tuple[str, ...] = ()) -> Path:
    """``path`` as a file a command may write, its folder made where it is missing.

    Refused (:class:`~fes.errors.UsageError`): a folder; a name that does not end in one of ``suffixes``
    (where given: the format the command writes); a path whose folder cannot be made (a file stands where a
    folder should, no permission) or written in; and a campaign's results file, which only ``fes campaign run --resume``
    completes and nothing else replaces (a replay or a simulation written over it would lose every run).
    ``keep_results=False`` lets the campaign runner itself name one, to complete it.
    """
    p = Path(path)
    if p.is_dir():
        raise UsageError(f"{option} {path}: is a folder; give the name of a file")
    if suffixes and p.suffix.lower() not in suffixes:
        raise UsageError(f"{option} {path}: give a name ending in {' or '.join(suffixes)} (the format written)")
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"{option} {path}: cannot make its folder {p.parent}: {exc.strerror or exc}") from None
    try:  # a folder this process may not write in is found now, not after the work the file was to keep
        with tempfile.TemporaryFile(dir=p.parent):
            pass
    except OSError as exc:
        raise UsageError(f"{option} {path}: cannot write in its folder {p.parent}: {exc.strerror or exc}") from None
    if keep_results and p.is_file() and _campaign_results(p):
        raise UsageError(f"{option} {path} holds a campaign's results (fes campaign run): write elsewhere, or "
                         "remove it first")
    return p


def _campaign_results(path: Path) -> bool:
    from .campaign.store import FORMAT

    return format_of(path) == FORMAT


def format_of(path: str | os.PathLike) -> str | None:
    """The ``format`` attribute of HDF5 file ``path`` (``""`` where it has none), or None where it cannot be read
    as HDF5 (damaged, or another kind of file)."""
    import h5py

    try:
        with h5py.File(path, "r") as f:
            return str(f.attrs.get("format", ""))
    except (OSError, ValueError):
        return None
