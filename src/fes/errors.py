"""Errors that FES reports to its users.

Everything a user can get wrong (a database file, a command-line argument, a design plugin) raises a
:class:`FesError` subclass carrying a readable message. The command line prints those messages and exits
with :attr:`FesError.exit_code` (2 for a user's mistake); only a bug in FES itself gives a traceback.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True, order=True)
class Location:
    """Where something was read: a file, 1-based line and column, and the element's path in the file.

    ``line`` and ``column`` are 0 when unknown (a problem with a whole file, or an object built in Python).
    """

    file: str = "<python>"
    line: int = 0
    column: int = 0
    path: str = ""

    def __str__(self) -> str:
        parts = [self.file]
        if self.line:
            parts.append(str(self.line))
            parts.append(str(self.column or 1))
        return ":".join(parts)


@dataclass(frozen=True, order=True)
class Problem:
    """One thing wrong with an input, with where it is and what was expected."""

    location: Location
    message: str
    code: str = "invalid"

    def __str__(self) -> str:
        where = f" ({self.location.path})" if self.location.path else ""
        if self.location == Location():
            return f"{self.message}{where}"
        return f"{self.location}: {self.message}{where}"

    def as_dict(self) -> dict:
        return {
            "file": self.location.file,
            "line": self.location.line,
            "column": self.location.column,
            "path": self.location.path,
            "code": self.code,
            "message": self.message,
        }


class FesError(Exception):
    """Base class of the errors FES reports to a user without a traceback."""

    exit_code = 2

    def __init__(self, message: str, *, location: Location | None = None):
        super().__init__(message)
        self.message = message
        self.location = location

    def __str__(self) -> str:
        if self.location is not None:
            return f"{self.location}: {self.message}"
        return self.message


@dataclass
class ProblemList:
    """An accumulator of problems, so that a check reports all it finds and not only the first."""

    problems: list[Problem] = field(default_factory=list)

    def add(self, location: Location, message: str, code: str = "invalid") -> None:
        self.problems.append(Problem(location, message, code))

    def extend(self, problems) -> None:
        self.problems.extend(problems)

    def __bool__(self) -> bool:
        return bool(self.problems)

    def __len__(self) -> int:
        return len(self.problems)

    def __iter__(self):
        return iter(self.problems)

    def raise_if_any(self, error_class: type[ProblemsError] | None = None) -> None:
        if self.problems:
            raise (error_class or ProblemsError)(sorted(set(self.problems), key=_problem_order))


def _problem_order(p: Problem):
    return (p.location.file, p.location.line, p.location.column, p.message)


class ProblemsError(FesError):
    """One or more problems found in an input; ``str()`` gives one ``file:line:col: message`` line each."""

    def __init__(self, problems: list[Problem]):
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))

    def __str__(self) -> str:
        return self.message

    @classmethod
    def single(cls, message: str, location: Location | None = None, code: str = "invalid"):
        """An error holding one problem."""
        return cls([Problem(location or Location(), message, code)])


class DatabaseError(ProblemsError):
    """The database (FESDB) has problems: bad XML, schema violations, dangling links, bad values."""


class AssemblyError(ProblemsError):
    """A scenario could not be assembled into a simulation graph (unknown type, unconnected port, loop)."""


class UsageError(FesError):
    """A command-line argument or API call that makes no sense."""


def raised(exc: BaseException) -> str:
    """``Type: message (file.py, line N)`` for an exception raised in a user's code (a design, a plugin): the
    line is the innermost one of the traceback outside FES, the Python library and the installed packages
    (for a syntax error, the line it names), so that the message points into the user's own file."""
    from pathlib import Path

    text = str(exc).strip().splitlines()
    head = f"{type(exc).__name__}: {text[0][:300]}" if text else type(exc).__name__
    if isinstance(exc, SyntaxError) and exc.filename:
        return f"{type(exc).__name__}: {exc.msg} ({Path(exc.filename).name}, line {exc.lineno})"
    line = user_line(exc)
    return f"{head} ({line})" if line else head


def user_line(exc: BaseException) -> str:
    """``file.py, line N``: the innermost line of ``exc``'s traceback in a user's file (as :func:`raised` names
    it), or ""."""
    from pathlib import Path

    frame = _user_frame(exc)
    return "" if frame is None else f"{Path(frame.filename).name}, line {frame.lineno}"


def from_user_code(exc: BaseException) -> bool:
    """Whether ``exc`` was raised in a user's code (a plugin's block, a design: a frame of its traceback is in a
    file outside FES, the Python library and the installed packages), not in FES's own (a bug, with its
    traceback)."""
    return _user_frame(exc) is not None


def _user_frame(exc: BaseException):
    """The innermost frame of ``exc``'s traceback in a user's file, or None."""
    import sysconfig
    import traceback
    from pathlib import Path

    ours = Path(__file__).resolve().parent
    theirs = {Path(sysconfig.get_paths()[k]).resolve() for k in ("stdlib", "purelib", "platlib")}
    for frame in reversed(traceback.extract_tb(exc.__traceback__)):
        f = Path(frame.filename)
        if f.is_file() and not any(f.resolve().is_relative_to(d) for d in (ours, *theirs)):
            return frame
    return None
