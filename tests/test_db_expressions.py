"""Safe expressions: a whitelist parse, vectorised evaluation with the run axis first."""

from __future__ import annotations

import re

import numpy as np
import pytest

from fes.db.expressions import FREE, ExpressionError, parse

RCAM_INERTIA = np.array([[40.07, 0, -2.0923], [0, 64, 0], [-2.0923, 0, 99.92]])


def test_mass_times_matrix_per_run():
    mass = np.array([100e3, 120e3, 150e3])
    e = parse("mass * [[40.07, 0, -2.0923], [0, 64, 0], [-2.0923, 0, 99.92]]")
    assert e.names == ("mass",)
    out = e.evaluate({"mass": mass})
    assert out.shape == (3, 3, 3)
    for i, m in enumerate(mass):
        np.testing.assert_array_equal(out[i], m * RCAM_INERTIA)


def test_literals_carry_a_run_axis_of_one():
    assert parse("[[1, 2], [3, 4]]").evaluate({}).shape == (1, 2, 2)
    assert parse("2.5").evaluate({}).shape == (1,)
    assert parse("[1, 2, 3]").evaluate({}).shape == (1, 3)
    assert parse("pi").evaluate({})[0] == pytest.approx(np.pi)
    assert parse("deg(180)").evaluate({})[0] == pytest.approx(np.pi)


def test_list_items_may_be_per_run_expressions():
    cbar = np.array([6.6, 7.0])
    out = parse("[0.12 * cbar, 0, -cbar]").evaluate({"cbar": cbar})
    np.testing.assert_allclose(out, [[0.792, 0, -6.6], [0.84, 0, -7.0]])


def test_per_run_matrix_products_match_numpy_run_by_run():
    rng = np.random.default_rng(0)
    a, b, v = rng.normal(size=(5, 3, 4)), rng.normal(size=(5, 4, 2)), rng.normal(size=(5, 4))
    env = {"a": a, "b": b, "v": v, "w": v[:, :3]}
    np.testing.assert_allclose(parse("a @ b").evaluate(env), [a[i] @ b[i] for i in range(5)], rtol=1e-13)
    np.testing.assert_allclose(parse("a @ v").evaluate(env), [a[i] @ v[i] for i in range(5)], rtol=1e-13)
    np.testing.assert_allclose(parse("w @ a").evaluate(env), [v[i, :3] @ a[i] for i in range(5)], rtol=1e-13)
    np.testing.assert_allclose(parse("v @ v").evaluate(env), [v[i] @ v[i] for i in range(5)], rtol=1e-13)
    # a literal matrix (one run) against per-run vectors
    np.testing.assert_allclose(parse("[[1, 0, 0, 0], [0, 2, 0, 0]] @ v").evaluate(env), v[:, :2] * [1, 2])


def test_results_do_not_depend_on_the_batch():
    rng = np.random.default_rng(1)
    a, b = rng.normal(size=(64, 6, 6)), rng.normal(size=(64, 6, 6))
    e = parse("(a @ b) * 2 + sqrt(abs(a)) - a / 3")
    full = e.evaluate({"a": a, "b": b})
    for rows in ([0], [5, 63], list(range(17))):
        np.testing.assert_array_equal(e.evaluate({"a": a[rows], "b": b[rows]}), full[rows])


def test_functions():
    env = {"x": np.array([0.25, 0.5]), "y": np.array([1.0, -1.0])}
    np.testing.assert_allclose(parse("atan2(y, x)").evaluate(env), np.arctan2([1, -1], [0.25, 0.5]))
    np.testing.assert_allclose(parse("min(x, y, 0.3)").evaluate(env), [0.25, -1.0])
    np.testing.assert_allclose(parse("max(x, y)").evaluate(env), [1.0, 0.5])
    np.testing.assert_allclose(parse("exp(log(x)) + sin(0) + cos(0) - tan(0) + asin(0) + acos(1) + atan(0)")
                               .evaluate(env), [1.25, 1.5])
    np.testing.assert_allclose(parse("x ** 2 - -x + +1").evaluate(env), [1.3125, 1.75])


def test_qualified_names():
    e = parse("aircraft.mass * g / 2")
    assert e.names == ("aircraft.mass", "g")
    assert e.evaluate({"aircraft.mass": np.array([2.0]), "g": np.array([9.81])})[0] == pytest.approx(9.81)


@pytest.mark.parametrize("text, fragment", [
    ("__import__('os').system('true')", "only these functions may be called"),
    ("open('/etc/passwd')", "unknown function 'open'"),
    ("x.__class__", "'x.__class__'"),  # a qualified name, never an attribute access: it is just unknown
    ("().__class__.__bases__", "a name is either"),
    ("x[0]", "indexing is not allowed"),
    ("lambda: 1", "lambda is not allowed"),
    ("[y for y in x]", "a comprehension is not allowed"),
    ("x if x else 1", "if-else is not allowed"),
    ("x < 1", "a comparison is not allowed"),
    ("'text'", "only numbers are allowed"),
    ("True", "only numbers are allowed"),
    ("1j", "only numbers are allowed"),
    ("sqrt", "used as a value"),
    ("sqrt(x, y)", "sqrt() takes 1 argument, not 2"),
    ("min(x)", "min() takes at least 2 arguments"),
    ("sqrt(x=1)", "no keyword arguments"),
    ("sqrt(*x)", "'*' arguments are not allowed"),
    ("x % 2", "operator Mod is not allowed"),
    ("(x, 1)", "a tuple"),
    ("1 +", "syntax error"),
    ("", "empty expression"),
    ("x\n+1", "one line"),
    ("+".join(["x"] * 3000), "longer than"),
])
def test_rejected(text, fragment):
    with pytest.raises(ExpressionError, match=None) as info:
        e = parse(text)
        e.evaluate({"x": np.ones(1), "y": np.ones(1)})
    assert fragment in info.value.message


def test_error_columns_point_into_the_expression():
    with pytest.raises(ExpressionError) as info:
        parse("mass * foo(2)")
    assert info.value.offset == 7


@pytest.mark.parametrize("text, env, fragment", [
    ("[1, 2] * [[1, 2], [3, 4]]", {}, "per-run shapes 2 and 2x2 do not match"),
    ("a @ a", {"a": np.ones((1, 2, 3))}, "inner sizes 3 and 2 differ"),
    ("a @ 2", {"a": np.ones((1, 2, 2))}, "'@' needs vectors or matrices"),
    ("[a, 1]", {"a": np.ones((1, 2))}, "list items have different shapes"),
    ("a + b", {"a": np.ones(2), "b": np.ones(3)}, "operands have 2 and 3 runs"),
    ("1 / x", {"x": np.zeros(1)}, "divide by zero"),
    ("log(x)", {"x": -np.ones(1)}, "invalid value"),
    ("exp(x)", {"x": np.array([1000.0])}, "overflow"),
    ("mass", {}, "unknown name 'mass'"),
])
def test_does_not_evaluate(text, env, fragment):
    with pytest.raises(ExpressionError) as info:
        parse(text).evaluate(env)
    assert fragment in info.value.message


def test_an_underflow_is_a_finite_value():
    """A term that underflows rounds to zero (or a subnormal): the expression is finite and evaluates."""
    out = parse("[x * 2, x ** 2000, exp(-800)]").evaluate({"x": np.array([0.5])})
    assert out[0, 0] == 1.0 and out[0, 1] == 0.5**2000 == 0.0 and 0.0 <= out[0, 2] < 1e-300


DIMS = {"alt": "length", "h": "length", "tau": "time", "k": "dimensionless", "mass": "mass", "phi": "angle",
        "p": "angular_rate", "r": "per_time"}


@pytest.mark.parametrize("text, dimension", [
    ("alt", "length"),
    ("alt + 100", "length"),                 # a number takes its neighbour's dimension
    ("-(h - alt) * k", "length"),            # a dimensionless factor keeps it
    ("[tau, 2 * k * tau, 0.5]", "time"),
    ("max(alt, h, 10)", "length"),
    ("deg(3) + phi", "angle"),
    ("deg(25)", FREE),                       # a number in degrees: an angle, or a rate with unit="1/s"
    ("atan2(alt, h)", "angle"),
    ("phi + k", "angle"),                    # a radian is dimensionless
    ("[p, r]", "angular_rate"),              # and so is a radian per second: both are 1/s
    ("2 * pi", FREE),
    ("mass * [[40.07, 0], [0, 64]]", None),  # the numbers may carry a unit: undecided
    ("alt * h", None),
    ("sqrt(alt)", None),
    ("k ** 2", "dimensionless"),
])
def test_dimension_of_an_expression(text, dimension):
    assert parse(text).dimension(DIMS) == dimension


@pytest.mark.parametrize("text, message", [
    ("alt + tau", "joins length and time in '+'"),
    ("[alt, tau]", "joins length and time in a list"),
    ("min(mass, k * alt)", "joins mass and length in min()"),
])
def test_sums_of_two_dimensions_are_refused(text, message):
    with pytest.raises(ExpressionError, match=re.escape(message)):
        parse(text).dimension(DIMS)
