"""The ``fes`` command.

Each concept's package owns its sub-commands in a ``cli`` module exposing ``register(subparsers)``, which
adds its parsers with ``set_defaults(func=handler)``; a handler takes the parsed arguments and returns an
exit code. Errors a user can cause are :class:`fes.errors.FesError`: printed as one message, exit code 2.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys

from . import __version__
from .errors import FesError

#: modules that contribute sub-commands, in the order ``fes --help`` lists them
COMMAND_MODULES = [
    "fes.db.cli",
    "fes.graph.cli",
    "fes.analysis.cli",
    "fes.analysis.identify_cli",
    "fes.campaign.cli",
    "fes.fdd.cli",
    "fes.systems.cli",
    "fes.benchmark",
    "fes.fom.cli",
    "fes.report.cli",
    "fes.bench",
]


class _SubParsers(argparse._SubParsersAction):
    """Sub-commands whose parser refuses what it does not know itself: argparse hands a sub-command's unknown
    arguments up to the top-level parser, which would print ``usage: fes ...`` instead of the sub-command's
    usage. (Nested sub-commands, such as ``fes campaign run``, use this action too: the innermost refuses.)"""

    def __call__(self, parser, namespace, values, option_string=None):
        super().__call__(parser, namespace, values, option_string)
        # (argparse keeps a sub-command's leftovers on the namespace under this name, 3.11 to 3.13)
        extras = getattr(namespace, getattr(argparse, "_UNRECOGNIZED_ARGS_ATTR", "_unrecognized_args"), None)
        if extras:
            chosen = self._name_parser_map[values[0]]
            chosen.error(f"unrecognized arguments: {' '.join(extras)}")


class _Parser(argparse.ArgumentParser):
    """argparse exits with 2 on a usage error already; keep its message on one readable line."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.register("action", "parsers", _SubParsers)

    def error(self, message: str):  # pragma: no cover - argparse's own path
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="fes",
        description="FES: open functional engineering simulator for benchmarking aircraft FDD designs.",
    )
    parser.add_argument("--version", action="version", version=f"fes {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(args.func(args) or 0)
    except FesError as exc:
        print(f"fes {args.command}: {exc}" if "\n" not in str(exc) else str(exc), file=sys.stderr)
        hint = replaced_database_hint(exc, getattr(args, "db", None))
        if hint:
            print(f"fes {args.command}: {hint}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("fes: interrupted", file=sys.stderr)
        return 130
    except MemoryError as exc:  # a request larger than the machine (numpy names the size it could not get)
        print(f"fes {args.command}: not enough memory{f' ({exc})' if str(exc) else ''}: fewer runs, a shorter "
              "flight or fewer logged signals", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into head or similar
        return 0
    except OSError as exc:  # the file system's refusal (a folder where a file goes, a full disk, no permission)
        print(f"fes {args.command}: {_os_error(exc)}", file=sys.stderr)
        return 2
    except RuntimeError as exc:  # what the HDF5 library raises on a damaged file (h5py's other errors are OSError)
        if not _from_h5py(exc):
            raise  # a bug in FES: its traceback
        print(f"fes {args.command}: an HDF5 file could not be read or written ({exc}): is it damaged or not "
              "complete?", file=sys.stderr)
        return 2


def replaced_database_hint(exc: BaseException, db_paths) -> str | None:
    """The hint for a ``--db`` that was meant to extend the shipped database and replaced it: the files given
    name record types that only the shipped catalogue defines (``campaign``, ``fdd.design``, ...). None where
    that is not the case (no ``--db``, another error, or no such type among the unknown ones)."""
    from .errors import DatabaseError

    if not isinstance(exc, DatabaseError) or not db_paths:
        return None
    unknown = {m.group(1) for p in exc.problems if p.code == "type"
               and (m := re.match(r"unknown record type '([^']+)'", p.message))}
    if not unknown:
        return None
    from .db import load, shipped_database_dir

    if not unknown & set(load(None).types):  # (the shipped database loads in a tenth of a second)
        return None
    shipped = shipped_database_dir()
    return f"--db replaces the shipped database; add --db {shipped} (fes validate --help) to extend it"


def _os_error(exc: OSError) -> str:
    if exc.filename and exc.strerror:
        return f"{exc.filename}: {exc.strerror}"
    if _from_h5py(exc):  # h5py names no file: the library's own words
        return f"an HDF5 file cannot be read or written ({exc}): it is damaged, not complete or not HDF5"
    return str(exc)


def _from_h5py(exc: BaseException) -> bool:
    """Whether ``exc`` was raised inside h5py (what a damaged HDF5 file gives, whatever its type)."""
    tb = exc.__traceback__
    while tb is not None:
        if tb.tb_frame.f_globals.get("__name__", "").startswith("h5py"):
            return True
        tb = tb.tb_next
    return False


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
