"""Lazy package exports (PEP 562): a package's public names imported from their modules on first use.

``fes.fom`` needs scipy.stats, ``fes.report`` matplotlib and ``fes.fdd`` numba's kernels: importing them
eagerly made every ``fes`` command, ``fes validate`` included, pay some 2.5 s of imports before it started.
"""

from __future__ import annotations

import importlib


def attach(package: str, exports: dict[str, list[str]]):
    """``(__getattr__, __dir__, __all__)`` for ``package``, whose public names are ``exports``: module (relative
    to the package) -> the names it defines."""
    where = {name: module for module, names in exports.items() for name in names}

    def __getattr__(name: str):
        module = where.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module, package), name)
        setattr(importlib.import_module(package), name, value)  # later look-ups skip this function
        return value

    def __dir__():
        return sorted(set(where) | set(vars(importlib.import_module(package))))

    return __getattr__, __dir__, list(where)
