"""Safe, vectorised expressions for derived parameters (``expr="mass * [[40.07, 0], [0, 64]]"``).

An expression is parsed with :mod:`ast` and checked against a whitelist of node types, names and
functions; it is never passed to ``eval`` or ``exec``. It is then evaluated over a batch of runs: every
value carries a leading run axis, so a per-run scalar has shape ``(N,)``, a literal matrix ``(1, 3, 3)``,
and ``mass * [[...]]`` gives ``(N, 3, 3)``.

Grammar
-------
- numbers, names of parameters (``mass``: same record; ``aircraft.mass``: another record's), ``pi``;
- ``+ - * / **`` element-wise, unary ``+``/``-``, parentheses; the per-run shapes of the two operands must
  be equal or one of them a scalar (the scalar is padded on the right, then broadcast);
- ``@``: per-run matrix product (matrix @ matrix, matrix @ vector, vector @ matrix, vector @ vector);
- ``[a, b]`` a vector, ``[[a, b], [c, d]]`` a matrix; the items may be expressions;
- functions ``sqrt exp log sin cos tan asin acos atan atan2 abs min max deg``; ``deg(x)`` is the angle
  ``x`` degrees in radians.
"""

from __future__ import annotations

import ast
import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Callable, Mapping

import numpy as np

from ..errors import FesError

MAX_EXPRESSION_LENGTH = 4000
MAX_NODES = 2000

CONSTANTS = {"pi": math.pi}


class ExpressionError(FesError):
    """An expression that does not parse or does not evaluate. ``offset`` is the 0-based column in it."""

    def __init__(self, message: str, offset: int | None = None):
        super().__init__(message)
        self.offset = offset


def _unary(f):
    def apply(x):
        return f(x)

    return apply, 1, 1


def _minmax(f):
    def apply(*xs):
        _check_same_shapes(xs, "min/max")
        out = xs[0]
        for x in xs[1:]:
            out = f(*_broadcast_pair(out, x))
        return out

    return apply, 2, None


def _atan2(y, x):
    return np.arctan2(*_broadcast_pair(y, x))


#: name -> (function, min args, max args or None)
FUNCTIONS: dict[str, tuple[Callable, int, int | None]] = {
    "sqrt": _unary(np.sqrt),
    "exp": _unary(np.exp),
    "log": _unary(np.log),
    "sin": _unary(np.sin),
    "cos": _unary(np.cos),
    "tan": _unary(np.tan),
    "asin": _unary(np.arcsin),
    "acos": _unary(np.arccos),
    "atan": _unary(np.arctan),
    "abs": _unary(np.abs),
    "deg": _unary(np.deg2rad),
    "atan2": (_atan2, 2, 2),
    "min": _minmax(np.minimum),
    "max": _minmax(np.maximum),
}


def _shape_text(a: np.ndarray) -> str:
    s = a.shape[1:]
    return "scalar" if not s else "x".join(str(n) for n in s)


def _check_same_shapes(xs, what: str) -> None:
    shapes = {x.shape[1:] for x in xs if x.ndim > 1}
    if len(shapes) > 1:
        raise ExpressionError(f"{what}: per-run shapes {' and '.join(_shape_text(x) for x in xs)} do not match")


def _runs(a: np.ndarray, b: np.ndarray) -> int:
    na, nb = a.shape[0], b.shape[0]
    if na != nb and 1 not in (na, nb):
        raise ExpressionError(f"operands have {na} and {nb} runs")
    return max(na, nb)


def _broadcast_pair(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Broadcast two run-first arrays: equal per-run shapes, or one a per-run scalar padded on the right."""
    _runs(a, b)
    sa, sb = a.shape[1:], b.shape[1:]
    if sa != sb:
        if not sa:
            a = a.reshape(a.shape + (1,) * len(sb))
        elif not sb:
            b = b.reshape(b.shape + (1,) * len(sa))
        else:
            raise ExpressionError(f"per-run shapes {_shape_text(a)} and {_shape_text(b)} do not match")
    return a, b


def _matmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per-run matrix product. einsum (without BLAS) keeps each run's result independent of the batch."""
    n = _runs(a, b)
    ra, rb = a.ndim - 1, b.ndim - 1
    spec = {(2, 2): "nij,njk->nik", (2, 1): "nij,nj->ni", (1, 2): "ni,nij->nj", (1, 1): "ni,ni->n"}.get((ra, rb))
    if spec is None:
        raise ExpressionError(f"'@' needs vectors or matrices, not {_shape_text(a)} and {_shape_text(b)}")
    inner_a = a.shape[-1]
    inner_b = b.shape[1]
    if inner_a != inner_b:
        raise ExpressionError(f"'@' of {_shape_text(a)} and {_shape_text(b)}: inner sizes {inner_a} and {inner_b} differ")
    a = np.broadcast_to(a, (n,) + a.shape[1:])
    b = np.broadcast_to(b, (n,) + b.shape[1:])
    return np.einsum(spec, a, b, optimize=False)


def _elementwise(op):
    def apply(a, b):
        return op(*_broadcast_pair(a, b))

    return apply


_BINARY = {
    ast.Add: ("+", _elementwise(np.add)),
    ast.Sub: ("-", _elementwise(np.subtract)),
    ast.Mult: ("*", _elementwise(np.multiply)),
    ast.Div: ("/", _elementwise(np.divide)),
    ast.Pow: ("**", _elementwise(np.power)),
    ast.MatMult: ("@", _matmul),
}
_UNARY = {ast.USub: np.negative, ast.UAdd: np.positive}


def _stack(items: list[np.ndarray]) -> np.ndarray:
    """``[a, b, ...]``: stack items of equal per-run shape along a new axis after the run axis."""
    shapes = {x.shape[1:] for x in items}
    if len(shapes) > 1:
        raise ExpressionError(f"list items have different shapes ({', '.join(_shape_text(x) for x in items)})")
    n = max(x.shape[0] for x in items)
    if any(x.shape[0] not in (1, n) for x in items):
        raise ExpressionError("list items have different numbers of runs")
    return np.stack([np.broadcast_to(x, (n,) + x.shape[1:]) for x in items], axis=1)


@dataclass(frozen=True)
class Expression:
    """A parsed expression.

    Attributes
    ----------
    text:
        The expression as written.
    names:
        The parameter names it reads: ``param`` (same record) or ``record.param``, in order of appearance.
    """

    text: str
    names: tuple[str, ...]
    _tree: ast.Expression

    def evaluate(self, env: Mapping[str, np.ndarray]) -> np.ndarray:
        """Evaluate over runs; ``env`` maps each name of :attr:`names` to a run-first array (SI).

        Returns a float64 array ``(N, *shape)``. Raises :class:`ExpressionError` if it does not evaluate
        (shapes that do not match, a math domain error, a value that is not finite).
        """
        # an underflow rounds to zero or a subnormal, a finite value: only the other errors are refused
        with np.errstate(all="raise", under="ignore"):
            try:
                out = _Evaluator(env).visit(self._tree.body)
            except FloatingPointError as exc:
                raise ExpressionError(f"{self.text!r} does not evaluate: {exc}") from None
            except ExpressionError as exc:
                raise ExpressionError(f"{self.text!r} does not evaluate: {exc.message}", exc.offset) from None
        out = np.asarray(out, dtype=float)
        if not np.all(np.isfinite(out)):
            raise ExpressionError(f"{self.text!r} does not evaluate to a finite value")
        return out

    def dimension(self, dims: Mapping[str, str]) -> str | None:
        """The physical dimension (:mod:`fes.db.units`) of the value, where the dimensions ``dims`` of the names
        decide it; None where they do not, and :data:`FREE` where the value is a bare number.

        A name gives its dimension; ``+ -``, a sign, ``abs min max deg`` and a list keep the one their operands
        share (a number takes its neighbour's: ``altitude + 100`` is a length, and ``deg(25)`` is a number
        that may be a rate in deg/s); a product or quotient with a dimensionless factor keeps the other's;
        the inverse trigonometric functions give an angle, ``exp log sin cos tan`` a dimensionless value. Any other product, a power and ``sqrt`` decide nothing
        (the vocabulary has no algebra of dimensions, and a number in ``mass * [[40.07]]`` may carry one).
        Raises :class:`ExpressionError` where a sum, a list or ``min``/``max`` joins two dimensions."""
        try:
            return _Dimensions(dims).visit(self._tree.body)
        except ExpressionError as exc:
            raise ExpressionError(f"expression {self.text!r} {exc.message}", exc.offset) from None


#: the dimension of a bare number: whatever its context needs
FREE = ""


#: dimensions that are one in SI, a radian being dimensionless: an angle and a plain number may meet, and so
#: may an angular rate and a generic block's rate (signal units per second)
_SI_DIMENSION = {"angle": "dimensionless", "per_angle": "dimensionless", "angular_rate": "per_time",
                 "frequency": "per_time"}


def same_dimension(a: str, b: str) -> bool:
    """Whether values of dimensions ``a`` and ``b`` may meet (in a sum, or as a parameter's value)."""
    return _SI_DIMENSION.get(a, a) == _SI_DIMENSION.get(b, b)


class _Dimensions:
    """:meth:`Expression.dimension`'s walk: a node's dimension, :data:`FREE`, or None (undecided)."""

    def __init__(self, dims: Mapping[str, str]):
        self.dims = dims

    def joined(self, items: list[str | None], node: ast.AST, what: str) -> str | None:
        known = [d for d in items if d]
        for d in known[1:]:
            if not same_dimension(d, known[0]):
                raise ExpressionError(f"joins {known[0].replace('_', ' ')} and {d.replace('_', ' ')} in {what}",
                                      getattr(node, "col_offset", None))
        if known:
            return known[0]
        return FREE if all(d == FREE for d in items) else None

    def visit(self, node: ast.AST) -> str | None:
        if isinstance(node, ast.Constant):
            return FREE
        if isinstance(node, (ast.Name, ast.Attribute)):
            return self.dims.get(_dotted(node), FREE)  # pi
        if isinstance(node, ast.UnaryOp):
            return self.visit(node.operand)
        if isinstance(node, ast.List):
            return self.joined([self.visit(e) for e in node.elts], node, "a list")
        if isinstance(node, ast.BinOp):
            a, b = self.visit(node.left), self.visit(node.right)
            op = type(node.op)
            if op in (ast.Add, ast.Sub):
                return self.joined([a, b], node, f"{_BINARY[op][0]!r}")
            if a == FREE and b == FREE:
                return FREE
            if op is ast.Div:
                return a if b == "dimensionless" else None
            if op is ast.Pow:
                return "dimensionless" if a == "dimensionless" else None
            return a if b == "dimensionless" else b if a == "dimensionless" else None  # * and @
        if isinstance(node, ast.Call):
            name = node.func.id
            args = [self.visit(a) for a in node.args]
            if name in ("abs", "min", "max", "deg"):  # deg scales its argument: deg(25) may be 25 deg/s
                return self.joined(args, node, f"{name}()")
            if name in ("asin", "acos", "atan", "atan2"):
                return "angle"
            if name in ("exp", "log", "sin", "cos", "tan"):
                return "dimensionless"
            return FREE if all(d == FREE for d in args) else None
        return None


class _Evaluator:
    def __init__(self, env: Mapping[str, np.ndarray]):
        self.env = env

    def visit(self, node: ast.AST) -> np.ndarray:
        if isinstance(node, ast.Constant):
            return np.array([float(node.value)])
        if isinstance(node, (ast.Name, ast.Attribute)):
            name = _dotted(node)
            if name in self.env:
                v = np.asarray(self.env[name], dtype=float)
                if v.ndim == 0:
                    v = v.reshape(1)
                return v
            if name in CONSTANTS:
                return np.array([CONSTANTS[name]])
            raise ExpressionError(f"unknown name {name!r}", node.col_offset)
        if isinstance(node, ast.BinOp):
            try:
                return _BINARY[type(node.op)][1](self.visit(node.left), self.visit(node.right))
            except ExpressionError as exc:
                if exc.offset is None:
                    exc.offset = node.col_offset
                raise
        if isinstance(node, ast.UnaryOp):
            return _UNARY[type(node.op)](self.visit(node.operand))
        if isinstance(node, ast.List):
            return _stack([self.visit(e) for e in node.elts])
        if isinstance(node, ast.Call):
            f = FUNCTIONS[node.func.id][0]
            return f(*(self.visit(a) for a in node.args))
        raise ExpressionError(f"unexpected {type(node).__name__}", getattr(node, "col_offset", None))  # checked at parse


def _dotted(node: ast.AST) -> str:
    if isinstance(node, ast.Name):
        return node.id
    assert isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
    return f"{node.value.id}.{node.attr}"


_NODE_NAMES = {
    "Subscript": "indexing",
    "IfExp": "if-else",
    "Lambda": "lambda",
    "Compare": "a comparison",
    "BoolOp": "and/or",
    "Tuple": "a tuple (use [a, b])",
    "Dict": "a dict",
    "Set": "a set",
    "ListComp": "a comprehension",
    "GeneratorExp": "a comprehension",
    "NamedExpr": "':='",
    "JoinedStr": "an f-string",
}


def _check(tree: ast.Expression, text: str) -> tuple[str, ...]:
    """Walk the tree against the whitelist; return the parameter names read."""
    names: list[str] = []
    count = 0

    def fail(msg: str, node: ast.AST) -> None:
        raise ExpressionError(msg, getattr(node, "col_offset", None))

    def walk(node: ast.AST) -> None:
        nonlocal count
        count += 1
        if count > MAX_NODES:
            fail(f"expression is too long (more than {MAX_NODES} terms)", node)
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                fail(f"only numbers are allowed as literals, not {node.value!r}", node)
            return
        if isinstance(node, ast.Name):
            if node.id in FUNCTIONS:
                fail(f"function {node.id!r} used as a value", node)
            if node.id not in CONSTANTS:
                names.append(node.id)
            return
        if isinstance(node, ast.Attribute):
            if not isinstance(node.value, ast.Name):
                fail("a name is either 'param' or 'record.param'", node)
            names.append(_dotted(node))
            return
        if isinstance(node, ast.BinOp):
            if type(node.op) not in _BINARY:
                fail(f"operator {type(node.op).__name__} is not allowed (use + - * / ** @)", node)
            walk(node.left)
            walk(node.right)
            return
        if isinstance(node, ast.UnaryOp):
            if type(node.op) not in _UNARY:
                fail(f"operator {type(node.op).__name__} is not allowed", node)
            walk(node.operand)
            return
        if isinstance(node, ast.List):
            if not node.elts:
                fail("empty list", node)
            for e in node.elts:
                walk(e)
            return
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name):
                fail(f"only these functions may be called: {', '.join(sorted(FUNCTIONS))}", node)
            if node.func.id not in FUNCTIONS:
                fail(f"unknown function {node.func.id!r}; allowed: {', '.join(sorted(FUNCTIONS))}", node)
            if node.keywords:
                fail(f"{node.func.id}() takes no keyword arguments", node)
            _, lo, hi = FUNCTIONS[node.func.id]
            n = len(node.args)
            if n < lo or (hi is not None and n > hi):
                want = f"{lo}" if lo == hi else f"at least {lo}" if hi is None else f"{lo} to {hi}"
                fail(f"{node.func.id}() takes {want} argument{'s' if want != '1' else ''}, not {n}", node)
            for a in node.args:
                if isinstance(a, ast.Starred):
                    fail("'*' arguments are not allowed", a)
                walk(a)
            return
        what = _NODE_NAMES.get(type(node).__name__, type(node).__name__)
        fail(f"{what} is not allowed in an expression", node)

    walk(tree.body)
    return tuple(dict.fromkeys(names))


@lru_cache(maxsize=4096)
def parse(text: str) -> Expression:
    """Parse and check ``text``; raise :class:`ExpressionError` with the column where it goes wrong."""
    if len(text) > MAX_EXPRESSION_LENGTH:
        raise ExpressionError(f"expression is longer than {MAX_EXPRESSION_LENGTH} characters", 0)
    if not text.strip():
        raise ExpressionError("empty expression", 0)
    if "\n" in text or "\r" in text:
        raise ExpressionError("an expression is one line", text.find("\n"))
    lead = len(text) - len(text.lstrip())
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ExpressionError(f"syntax error: {exc.msg}", lead + (exc.offset or 1) - 1) from None
    except (ValueError, RecursionError, MemoryError):
        raise ExpressionError("expression is not valid", 0) from None
    try:
        names = _check(tree, text)
    except RecursionError:
        raise ExpressionError("expression is nested too deeply", 0) from None
    return Expression(text, names, tree)
