"""Input files by the paths the driver named them: a worker on another machine flies the driver's copies.

A campaign names files by absolute paths on the driver's machine: plugin files (``--plugin``), design
files (``file.py:Class``, from ``--design`` or a design record's ``plugin``) and a state-space filter's
``file``. A Dask worker elsewhere may have no file at such a path, or an older one. So the driver sends the
contents of those files with the campaign (:func:`gather`), and a worker keeps a copy of each where its own
file is missing or differs (:func:`install`). Whoever reads one of these files asks :func:`local` where it
is in this process; a module imported from a copy keeps the name it has on the driver (derived from the
driver's path), so that classes pickle by the same name everywhere.

A Python file travels with the other Python modules and the packages of its folder (:func:`siblings`), which
it may import by name: a worker copies such a folder whole, as it lies, and the importer puts the folder of
the file (or of its copy) on ``sys.path`` (:func:`search_beside`), as Python does for a script's folder.
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

from .errors import FesError

#: the driver's path -> this process's copy of that file (only the files this process holds a copy of)
_COPIES: dict[str, Path] = {}

#: a folder of more Python files than this is no team's package but a collection (a home folder): a file of
#: it travels alone
SIBLINGS_MAX = 100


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
    file (``path`` or ``path:Attribute``; a relative path is taken from the folder of the record's file);
    with each Python file, its :func:`siblings`."""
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
                for f in (p, *siblings(p)):
                    if str(f) not in out:  # (files of one folder named more than once: read once)
                        out[str(f)] = f.read_bytes()
        except (OSError, ValueError):  # a text that only looks like a path (too long a name, a NUL)
            continue
    return out


def siblings(path: str | os.PathLike) -> list[Path]:
    """The other Python modules (``*.py``) of the folder of the Python file ``path`` and the Python files of
    the packages in that folder (its subfolders with an ``__init__.py``, and theirs), which the file may
    import by name; none for a file of another kind. A folder of more than :data:`SIBLINGS_MAX` modules is
    no team's package but a collection (a home folder): its file travels alone. The packages are left out
    where their files would make more than that (the modules beside the file still travel)."""
    p = Path(path)
    if p.suffix != ".py":
        return []
    found = sorted(f for f in p.parent.glob("*.py") if f.is_file() and f.name != p.name)
    if len(found) >= SIBLINGS_MAX:  # (itself and the others)
        return []
    packaged = _package_files(p.parent, SIBLINGS_MAX - 1 - len(found))
    return found + (packaged or [])


def _package_files(folder: Path, room: int) -> list[Path] | None:
    """The ``*.py`` files of the packages in ``folder`` (subfolders with an ``__init__.py``, their subpackages
    too; neither hidden folders nor links to folders), sorted; None where there are more than ``room``."""
    out = []
    for top in sorted(d for d in folder.iterdir() if _is_package(d)):
        for here, dirs, names in os.walk(top):
            dirs[:] = sorted(d for d in dirs if _is_package(Path(here) / d))
            out.extend(Path(here) / n for n in sorted(names) if n.endswith(".py") and (Path(here) / n).is_file())
            if len(out) > room:
                return None
    return out


def _is_package(d: Path) -> bool:
    return not d.name.startswith(".") and not d.is_symlink() and (d / "__init__.py").is_file()


def search_beside(source: str | os.PathLike) -> None:
    """Put the folder of the Python file ``source`` (a design or plugin file, or a worker's copy of it) at the
    front of ``sys.path``, once: the modules and packages beside it import by name, as they do beside a
    script."""
    folder = str(Path(source).resolve().parent)
    if folder not in sys.path:
        sys.path.insert(0, folder)


def imported_beside(path: str | os.PathLike) -> list[Path]:
    """The files of the modules this process imported from the folder of the Python file ``path`` through
    :func:`search_beside` (the modules and packages a design file imports by name), sorted."""
    p = Path(path).resolve()
    folder = str(p.parent)
    found = {getattr(m, "__file__", None) for m in list(sys.modules.values())}
    return sorted(Path(f) for f in found if f and Path(f) != p and _beside(f, folder))


def _beside(file: str, folder: str) -> bool:
    """Whether ``file`` is a module of ``folder`` or of a package in it (every folder between them one with an
    ``__init__.py``)."""
    here = os.path.dirname(file)
    while here != folder:
        if not here.startswith(folder + os.sep) or not os.path.isfile(os.path.join(here, "__init__.py")):
            return False
        here = os.path.dirname(here)
    return True


def install(contents: dict[str, bytes]) -> dict[str, Path]:
    """Keep copies of the files of ``contents`` (by the driver's absolute paths), folder by folder (a folder
    with the packages in it that came with it): where this machine's file at one of a folder's paths is
    missing or holds other bytes, all of that folder's files are copied, as they lie in it, into a folder of
    the temporary directory named by their names and digests, and :func:`local` gives the copies (so that a
    module imported from a copy finds its siblings and packages as the driver has them). Returns the copies
    made or found (path -> copy)."""
    made = {}
    folders: dict[str, dict[str, bytes]] = defaultdict(dict)
    for path, data in contents.items():
        folders[_home_folder(path, contents)][path] = data
    for root, group in folders.items():
        shas = {path: hashlib.sha256(data).hexdigest() for path, data in group.items()}
        if all(Path(path).is_file() and digest(path) == sha for path, sha in shas.items()):
            for path in group:
                _COPIES.pop(path, None)
            continue
        inside = {path: os.path.relpath(path, root) for path in group}
        key = hashlib.sha256("".join(f"{inside[p]}\0{shas[p]}\n" for p in sorted(group)).encode())
        home = Path(tempfile.gettempdir()) / "fes-files" / key.hexdigest()[:16]
        for path, data in group.items():
            made[path] = _keep(path, data, shas[path], home / inside[path])
    return made


def _home_folder(path: str, contents) -> str:
    """The folder whose copy holds the copy of ``path``: its own, or above a package whose ``__init__.py`` came
    with it, the folder that holds the package."""
    folder = os.path.dirname(path)
    while os.path.join(folder, "__init__.py") in contents and os.path.dirname(folder) != folder:
        folder = os.path.dirname(folder)
    return folder


def _keep(path: str, data: bytes, sha: str, copy: Path) -> Path:
    """``copy``, holding ``data`` (the driver's file ``path``, of digest ``sha``) and given by :func:`local`."""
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
    return copy


def digest(path: str | os.PathLike) -> str:
    """The SHA-256 of a file's bytes (hexadecimal): what tells two versions of a file apart."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()

