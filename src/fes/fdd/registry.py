"""Finding designs: built-in ones, installed packages (entry points ``fes.designs``), modules and files.

A design is named in one of three ways, wherever FES takes a design (a design record's ``plugin``,
``--design`` on the command line, ``fes check-design``):

``NAME``
    a registered design: built in (:data:`BUILTIN_DESIGN_MODULES`) or installed by a package that declares an
    entry point in the group ``fes.designs``::

        [project.entry-points."fes.designs"]
        my_monitor = "my_package.monitor:MyMonitor"

``module:Class``
    a class in an importable module;
``path/to/file.py:Class``
    a class in a Python file (a relative path from ``base_dir``: the folder of the database file for a
    record, the working directory on the command line).
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import sys
import threading
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import FesError, UsageError, raised

if TYPE_CHECKING:  # the API (numba's kernels) is imported where a design is looked at, not for the CLI's options
    from .api import Design

ENTRY_POINT_GROUP = "fes.designs"

#: modules whose import registers the shipped designs (the reference designs add theirs)
BUILTIN_DESIGN_MODULES: list[str] = ["fes.fdd.mrfdi", "fes.fdd.reference.local_monitor", "fes.fdd.reference.hinf",
                                     "fes.fdd.reference.kalman"]

_BUILTIN: dict[str, type[Design]] = {}
_builtins_loaded = False
_builtins_lock = threading.RLock()  # (re-entered if a built-in module looks a design up on import)


def register_design(cls: type[Design]) -> type[Design]:
    """Class decorator: make ``cls`` a built-in design under ``cls.name``."""
    from .api import Design

    if not (isinstance(cls, type) and issubclass(cls, Design)) or not cls.name:
        raise TypeError(f"{cls!r} is not a Design subclass with a name")
    other = _BUILTIN.get(cls.name)
    if other is not None and other is not cls:
        raise TypeError(f"design name {cls.name!r} is already taken by {other.__module__}.{other.__qualname__}")
    _BUILTIN[cls.name] = cls
    return cls


def _load_builtins() -> None:
    global _builtins_loaded
    if _builtins_loaded:
        return
    with _builtins_lock:  # a Dask worker with several threads may look designs up in two at once
        if not _builtins_loaded:
            for module in BUILTIN_DESIGN_MODULES:
                importlib.import_module(module)
            _builtins_loaded = True  # only once every module has registered its designs


@dataclass
class DesignEntry:
    """A design FES can find by name, for ``fes designs list``."""

    name: str
    origin: str  # "built-in" or "package DIST VERSION"
    target: str  # module:Class
    version: str = ""
    authors: tuple[str, ...] = ()
    error: str = ""  # why it could not be loaded

    def as_dict(self) -> dict:
        return {"name": self.name, "version": self.version, "origin": self.origin, "target": self.target,
                "authors": list(self.authors), "error": self.error}


def _entry_points():
    from importlib.metadata import entry_points

    return list(entry_points(group=ENTRY_POINT_GROUP))


def available_designs() -> list[DesignEntry]:
    """Built-in and installed designs, sorted by name; one that fails to load is listed with its error."""
    _load_builtins()
    out = [DesignEntry(n, "built-in", f"{c.__module__}:{c.__qualname__}", str(c.version), tuple(c.authors))
           for n, c in _BUILTIN.items()]
    for ep in _entry_points():
        dist = getattr(ep, "dist", None)
        origin = f"package {dist.name} {dist.version}" if dist is not None else "entry point"
        entry = DesignEntry(ep.name, origin, ep.value)
        if ep.name in _BUILTIN:
            entry.error = f"name taken by the built-in design {ep.name!r}; this one is ignored"
        else:
            try:
                cls = _checked(ep.load(), ep.value)
                entry.version, entry.authors = str(cls.version), tuple(cls.authors)
                if cls.name != ep.name:
                    entry.error = f"entry point {ep.name!r} loads a design named {cls.name!r}"
            except Exception as exc:  # noqa: BLE001 - a broken package must not break the listing
                entry.error = f"{type(exc).__name__}: {exc}"
        out.append(entry)
    return sorted(out, key=lambda e: (e.name, e.origin != "built-in"))


#: the start of the module name of a design file imported by :func:`load_design_class`
FILE_MODULE_PREFIX = "fes_design_"


def load_design_class(spec: str, base_dir: str | Path | None = None) -> type[Design]:
    """The design class named by ``spec`` (``NAME``, ``module:Class`` or ``path/file.py:Class``).

    Raises :class:`~fes.errors.UsageError` with what was tried when it cannot be found.
    """
    spec = spec.strip()
    path, sep, attr = spec.rpartition(":")
    if sep and is_file_spec(path):
        return _from_file(path, attr, base_dir)
    if sep:
        try:
            module = importlib.import_module(path)
        except ImportError as exc:
            raise UsageError(f"design {spec!r}: cannot import module {path!r} ({exc})") from None
        except (Exception, SystemExit) as exc:  # noqa: BLE001 - the module's own code failed
            raise UsageError(f"design {spec!r}: importing {path!r} raised {raised(exc)}") from None
        return _checked(_attribute(module, attr, spec), spec)
    _load_builtins()
    if spec in _BUILTIN:
        return _BUILTIN[spec]
    for ep in _entry_points():
        if ep.name == spec:
            try:
                return _checked(ep.load(), spec)
            except UsageError:
                raise
            except Exception as exc:  # noqa: BLE001
                raise UsageError(f"design {spec!r} (entry point {ep.value}): loading raised "
                                 f"{type(exc).__name__}: {exc}") from None
    known = ", ".join(e.name for e in available_designs() if not e.error) or "(none installed)"
    raise UsageError(f"no design named {spec!r}; registered designs: {known}. A design may also be given as "
                     "module:Class or path/to/file.py:Class")


def design_from_spec(spec: str, base_dir: str | Path | None = None, isolate: bool = False) -> Design:
    """A new design object for ``spec``; with ``isolate`` it runs in a worker process (see :mod:`.isolation`).

    An isolated design's code is imported only in the worker, never in this process.
    """
    if isolate:
        from .isolation import IsolatedDesign

        return IsolatedDesign(spec, base_dir=base_dir)
    cls = load_design_class(spec, base_dir)
    try:
        return cls()
    except Exception as exc:  # noqa: BLE001
        raise UsageError(f"design {spec!r}: {cls.__qualname__}() raised {raised(exc)}") from None


def base_dir_of(ctx) -> Path:
    """Where relative paths of a record are taken from: its database file's folder, else the working dir."""
    loc = getattr(ctx, "location", None)
    f = getattr(loc, "file", "") if loc is not None else ""
    if f and not f.startswith("<"):
        return Path(f).resolve().parent
    return Path.cwd()


def is_file_spec(path: str) -> bool:
    """Whether the part of a design spec before ``:Class`` (or a ``--plugin``) names a file (``file.py``,
    ``dir/file``), not a module."""
    return path.endswith(".py") or "/" in path or "\\" in path


def spec_path(path: str, base_dir=None) -> Path:
    """The file a file spec names, relative paths taken from ``base_dir`` (default: the working folder)."""
    p = Path(path)
    return (p if p.is_absolute() else Path(base_dir or Path.cwd()) / p).resolve()


def _from_file(path: str, attr: str, base_dir) -> type[Design]:
    from .. import files

    p = spec_path(path, base_dir)
    source = files.local(p)  # (a Dask worker elsewhere: the driver's copy)
    if not source.is_file():
        raise UsageError(f"design {path}:{attr}: no such file {str(p)!r}")
    module = _import_file(str(p), str(source), source.stat().st_mtime_ns)
    return _checked(_attribute(module, attr, f"{path}:{attr}"), f"{path}:{attr}")


@lru_cache(maxsize=64)
def _import_file(path: str, source: str, mtime_ns: int):
    """Import the design file ``path`` (read from ``source``, its copy or itself) once per content version, as
    a module of its own named after ``path`` (so classes pickle by name); the modules beside it import by
    name (:func:`fes.files.search_beside`)."""
    from .. import files

    name = FILE_MODULE_PREFIX + hashlib.sha1(path.encode()).hexdigest()[:12]
    spec = importlib.util.spec_from_file_location(name, source)
    if spec is None or spec.loader is None:
        raise UsageError(f"{path}: cannot be imported as Python")
    files.search_beside(source)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except (Exception, SystemExit) as exc:  # noqa: BLE001 - the design file's own error, without our traceback
        del sys.modules[name]
        raise UsageError(f"{path}: importing it raised {raised(exc)}") from None
    return module


def _attribute(module, attr: str, spec: str):
    from .api import Design

    obj = module
    for part in attr.split("."):
        if not part or not hasattr(obj, part):
            names = sorted(n for n, v in vars(module).items() if isinstance(v, type) and issubclass(v, Design)
                           and v is not Design and v.__module__ == module.__name__)
            where = spec.rpartition(":")[0] if module.__name__.startswith(FILE_MODULE_PREFIX) else module.__name__
            raise UsageError(f"design {spec!r}: {where} has no {attr!r}"
                             + (f"; designs in it: {', '.join(names)}" if names else ""))
        obj = getattr(obj, part)
    return obj


def _checked(obj, spec: str) -> type[Design]:
    from .api import Design

    if not (isinstance(obj, type) and issubclass(obj, Design)):
        what = f"the class {obj.__qualname__}" if isinstance(obj, type) else f"a {type(obj).__name__}"
        raise UsageError(f"design {spec!r} is {what}, not a subclass of fes.fdd.Design")
    return obj


def add_design_arguments(parser) -> None:
    """The command line's ``--design``, ``--compare`` and ``--bus`` (read by :func:`designs_from_arguments`)."""
    parser.add_argument("--design", action="append", default=None, metavar="DESIGN",
                        help="design to run instead of the campaign's designs (repeatable): a design record, a "
                             "registered design name, module:Class or path/to/file.py:Class")
    parser.add_argument("--compare", action="store_true",
                        help="with --design: keep the campaign's own designs beside the given ones")
    parser.add_argument("--bus", default=None, metavar="ID",
                        help="bus record a --design given as a class reads (default: the campaign designs' bus)")


def designs_from_arguments(db, items, *, bus: str | None = None, like: tuple[str, ...] = (),
                           compare: bool = False) -> tuple[str, ...]:
    """Design record ids for the command line's ``--design`` items, adding a record for each item that is not one.

    An item is a design record of ``db``, or a design given by name (``fes designs list``), ``module:Class``
    or ``path/to/file.py:Class``: for those a ``fdd.design`` record reading ``bus`` is added to ``db`` (which a
    campaign pickles to its workers). Without ``bus``, the bus the records ``like`` read (the campaign's own
    designs) is used when they agree, else the database's only bus. ``compare`` (``--compare``): the designs
    ``like`` first, the items' beside them.
    """
    from .bus import given_bus

    if compare and not items:
        raise UsageError("--compare scores the --design ones beside the campaign's own: give --design")
    if bus is not None and not items:
        raise UsageError("--bus names the bus a --design class reads: give --design, or leave --bus out")
    given_bus(bus, db)  # given, and wrong: refused whatever it would serve
    if bus is None:
        buses = {link.to for rid in like if rid in db for link in db[rid].role_links("bus")}
        if len(buses) != 1:
            buses = {r.id for r in db.of_type("bus")}
        if len(buses) == 1:
            bus = next(iter(buses))
    out = []
    for item in items:
        if item in db:  # a record: the campaign's planning checks that its block is a design
            out.append(item)
            continue
        try:
            load_design_class(item)
        except FesError as exc:
            raise UsageError(f"no design record {item!r} in the database, and no design class {item!r}: "
                             f"{exc.message}") from None
        if bus is None:
            raise UsageError(f"--design {item}: say which bus it reads with --bus (the database has "
                             f"{', '.join(sorted(r.id for r in db.of_type('bus')))})")
        rec = design_record(item, bus)
        while rec.id in db and rec.id not in out:
            rec.id += "_"
        db.records[rec.id] = rec
        out.append(rec.id)
    return tuple(dict.fromkeys((*like, *out) if compare else out))


def design_record(spec: str, bus: str, record_id: str | None = None, settings: dict | None = None,
                  isolate: bool = False):
    """A ``fdd.design`` record for ``spec`` reading bus ``bus``: what a campaign adds for ``--design SPEC``.

    ``settings`` are SI values (name -> number or array). The record is not in any database until the caller
    puts it there (``db.records[rec.id] = rec``) and names it in ``assemble(..., extra_members=[rec.id])``.
    """
    import re

    import numpy as np

    from ..db.model import Link, Parameter, Record

    if record_id is None:
        stem = re.sub(r"[^A-Za-z0-9_]", "_", spec.rpartition(":")[2] or spec).strip("_") or "design"
        record_id = "design_" + stem.lower()
    params = {"plugin": Parameter("plugin", spec, dimension="text"),
              "isolation": Parameter("isolation", "process" if isolate else "inprocess", dimension="text")}
    for k, v in (settings or {}).items():
        params[k] = Parameter(k, np.asarray(v, dtype=float))
    return Record(record_id, "fdd.design", "designs", params, [Link(bus, role="bus")])
