"""Input files by the paths the driver named them: a worker on another machine flies the driver's copies.

A campaign names files by absolute paths on the driver's machine: plugin files (``--plugin``), design
files (``file.py:Class``, from ``--design`` or a design record's ``plugin``) and a state-space filter's
``file``. A Dask worker elsewhere may have no file at such a path, or an older one. So the driver sends the
contents of those files with the campaign (:func:`gather`), and a worker keeps a copy of each where its own
file is missing or differs (:func:`install`). Whoever reads one of these files asks :func:`local` where it
is in this process; a module imported from a copy keeps the name it has on the driver (derived from the
driver's path), so that classes pickle by the same name everywhere.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path

from .errors import FesError

#: the driver's path -> this process's copy of that file (only the files this process holds a copy of)
_COPIES: dict[str, Path] = {}


def local(path: str | os.PathLike) -> Path:
    """Where this process reads the file the driver named ``path``: its copy (:func:`install`), else ``path``."""
    return _COPIES.get(os.fspath(path), Path(path))


def copies() -> dict[str, str]:
    """This process's copies (the driver's path -> the copy), for a process it starts (:func:`use`)."""
    return {path: str(copy) for path, copy in _COPIES.items()}


def use(mapping: dict[str, str]) -> None:
    """Read the driver's files from the copies of ``mapping`` (:func:`copies` of the parent process)."""
    _COPIES.update({path: Path(copy) for path, copy in mapping.items()})


def gather(db, plugins=()) -> dict[str, bytes]:
    """The contents of the files a campaign's workers read, by absolute path: the plugin files among
    ``plugins`` and, for every record of the database ``db``, each text parameter that names an existing
    file (``path`` or ``path:Attribute``; a relative path is taken from the folder of the record's file)."""
    from .fdd.registry import base_dir_of, is_file_spec, spec_path

    named: list[tuple[str, Path | None]] = [(p, None) for p in plugins if is_file_spec(p)]
    for record in db:
        home = base_dir_of(record)
        for param in record.parameters.values():
            text = param.value.strip() if param.is_text else ""
            if not text or any(c.isspace() for c in text):  # (a list of names, a sentence: not a path)
                continue
            head, sep, _ = text.rpartition(":")
            for candidate in (text, head) if sep else (text,):
                if candidate and (is_file_spec(candidate) or Path(candidate).suffix):
                    named.append((candidate, home))
    out = {}
    for name, home in named:
        try:
            p = spec_path(name, home)
            if p.is_file():
                out[str(p)] = p.read_bytes()
        except (OSError, ValueError):  # a text that only looks like a path (too long a name, a NUL)
            continue
    return out


def install(contents: dict[str, bytes]) -> dict[str, Path]:
    """Keep a copy of each file of ``contents`` (by the driver's absolute paths) where this machine's file at
    that path is missing or holds other bytes, in a folder of the temporary directory named by the file's
    digest, and have :func:`local` give it. Returns the copies made or found (path -> copy)."""
    made = {}
    for path, data in contents.items():
        sha = hashlib.sha256(data).hexdigest()
        mine = Path(path)
        if mine.is_file() and digest(mine) == sha:
            _COPIES.pop(path, None)
            continue
        copy = Path(tempfile.gettempdir()) / "fes-files" / sha[:16] / mine.name
        if not (copy.is_file() and digest(copy) == sha):
            part = copy.with_name(f".{copy.name}.{os.getpid()}")  # written aside, then renamed: whole or absent
            try:
                copy.parent.mkdir(parents=True, exist_ok=True)
                part.write_bytes(data)
                os.replace(part, copy)
            except OSError as exc:
                raise FesError(f"cannot keep a copy of the driver's {path} in {copy.parent}: "
                               f"{exc.strerror or exc}") from None
        _COPIES[path] = copy
        made[path] = copy
    return made


def digest(path: str | os.PathLike) -> str:
    """The SHA-256 of a file's bytes (hexadecimal): what tells two versions of a file apart."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()

