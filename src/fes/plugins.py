"""Plugins: modules or files that register blocks or designs (``--plugin``), imported before a database is
assembled, in the driver and in every worker of a campaign."""

from __future__ import annotations

import os
from typing import Sequence

from .errors import FesError, raised


def add_plugin_option(parser, workers: bool = False) -> None:
    """The command line's ``--plugin`` (repeatable), read by :func:`import_plugins`."""
    where = ", in the driver and every worker" if workers else ""
    parser.add_argument("--plugin", action="append", default=[], metavar="MODULE|FILE.py",
                        help=f"import this module or file first{where} (blocks or designs that are not installed; "
                             "repeatable)")


#: module name -> the SHA-256 of the plugin file it was imported from
_PLUGIN_DIGESTS: dict[str, str] = {}


def module_shown(name: str) -> str:
    """A module's name as its author knows it: a plugin file's stem (``my_blocks``), not the name it was
    imported under (``fes_plugin_…``, from its path)."""
    import sys

    if name in _PLUGIN_DIGESTS:
        return os.path.splitext(os.path.basename(sys.modules[name].__file__))[0]
    return name


def import_plugins(plugins: Sequence[str]) -> None:
    """Import modules (``package.module``) or files (``path/to/blocks.py``) that register blocks or designs,
    after FES's own blocks (so that a plugin's type that is one of theirs is refused, naming both).

    Importing a file twice gives the same module (named after its resolved path), so its blocks register once.
    The modules beside a file import by name (:func:`fes.files.search_beside`).
    """
    import hashlib
    import importlib
    import importlib.util
    import sys

    from . import files
    from .fdd.registry import is_file_spec
    from .graph.block import registered_types

    registered_types()  # FES's blocks and the installed ones first

    for item in plugins:
        if is_file_spec(item):
            path = os.path.realpath(item)
            source = files.local(path)  # (a Dask worker elsewhere: the driver's copy)
            if not source.is_file():
                raise FesError(f"plugin {item!r}: no such file")
            name = "fes_plugin_" + hashlib.sha1(path.encode()).hexdigest()[:12]  # the driver's name everywhere
            digest = files.digest(source)
            if name in sys.modules:
                if _PLUGIN_DIGESTS.get(name, digest) != digest:  # its blocks are registered: no second import
                    raise FesError(f"plugin {item!r} has changed since this process imported it; restart it "
                                   "(a Dask worker keeps the modules it imported)")
                continue
            _PLUGIN_DIGESTS[name] = digest
            files.search_beside(source)  # its sibling modules import by name
            spec = importlib.util.spec_from_file_location(name, source)
            module = importlib.util.module_from_spec(spec)
            sys.modules[name] = module
            try:
                spec.loader.exec_module(module)
            except Exception as exc:  # noqa: BLE001 - the plugin's own error, at its line, without our traceback
                del sys.modules[name]
                raise FesError(f"plugin {item!r}: importing it raised {raised(exc)}") from None
        else:
            try:
                importlib.import_module(item)
            except ImportError as exc:
                raise FesError(f"plugin {item!r} cannot be imported: {exc}") from None
