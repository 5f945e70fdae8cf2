"""The global filters' compiled step (fes.kernels.fdd) against their numpy objects, and the design block's
compiled gathering of inputs and checking of outputs against its numpy code.

The numpy path is the reference: residuals agree to 1e-9 relative (in practice to a few ulp: only the linear
core sums in another order than ``einsum``), alarms are identical, a run gives the same bits alone or inside a
batch on the compiled path, and the design block hands a design the same inputs and records the same failures
either way.
"""

from __future__ import annotations

import numpy as np
import pytest

from fes import kernels
from fes.db import load
from fes.fdd import DesignBlock
from fes.fdd.api import DesignContext, _plain_columns, check_outputs
from fes.fdd.reference.hinf import HinfGlobal
from fes.fdd.reference.kalman import KalmanCusum
from fes.graph.assemble import assemble
from fes.graph.engine import Engine

pytestmark = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")

TS = 0.01
DESIGNS = {"hinf_global": HinfGlobal, "kalman_cusum": KalmanCusum}


@pytest.fixture
def mode():
    """Switch the kernel path for designs reset inside a test, and restore it afterwards."""
    saved = kernels.mode()
    yield kernels.use
    kernels.use(saved)


@pytest.fixture(scope="module")
def designs():
    return {name: cls() for name, cls in DESIGNS.items()}


def _rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300 + np.abs(b).max() * 1e-6)))


def _settings(design, n, rng=None, delays=None):
    """The design's default settings for ``n`` runs; with ``rng``, the evaluation's, the activity's and the
    servo models' settings drawn per run (``delays`` (n, 5) s replaces the servo delays)."""
    s = {k: np.ascontiguousarray(np.broadcast_to(v.si[None], (n, *v.shape))).copy()
         for k, v in design.settings.items()}
    if rng is not None:
        for k in ("manoeuvre_gain", "turbulence_gain", "manoeuvre_decay", "turbulence_floor", "rate_limit",
                  "time_constant", "position_max", "noise_floor", "drift", "threshold", "confirmation_time"):
            if k in s:
                s[k] = s[k] * rng.uniform(0.5, 1.5, s[k].shape)
        s["turbulence_band"] = s["turbulence_band"] * rng.uniform(0.7, 1.3, (n, 2))
    if delays is not None:
        s["delay"] = np.asarray(delays, dtype=float)
    return s


def _inputs(n, steps, seed=0, fault_at=2.0):
    """Lateral measurements (noise, a roll rate offset growing in some runs from ``fault_at``) and commands
    (doublets and sines of run-dependent size, a step on one aileron): (steps, n, 10)."""
    rng = np.random.default_rng(seed)
    t = np.arange(steps) * TS
    u = np.empty((steps, n, 10))
    u[:, :, :5] = rng.normal(0.0, [0.002, 0.002, 0.001, 0.002, 0.003], (steps, n, 5))
    size = rng.uniform(0.0, 0.3, n)
    u[:, :, 5:] = 0.01 + size[None, :, None] * np.sin(1.5 * t[:, None, None] + np.arange(5))
    u[:, :, 6] += np.where((t > 1.0) & (t < 1.5), 0.1, 0.0)[:, None]
    u[:, :, 1] += np.clip(t - fault_at, 0.0, None)[:, None] * rng.choice([0.0, 0.05], n)[None]
    return u


def _fly(design, n, u, settings, kernel_mode):
    """Reset ``design`` on the chosen path and step it over ``u``: residuals, alarms (steps, n, .), thresholds."""
    saved = kernels.use(kernel_mode)
    try:
        design.reset(n, settings, DesignContext("design", n, TS))
    finally:
        kernels.use(saved)
    assert (design._compiled is not None) == (kernel_mode == "numba")
    res, alarms, level = [], [], []
    for k in range(u.shape[0]):
        r, a = design.step(k * TS, u[k])
        res.append(np.array(r))
        alarms.append(np.array(a))
        level.append(np.array(getattr(design, "threshold", np.zeros((n, 1)))))
    return np.array(res), np.array(alarms), np.array(level)


DELAYS = {
    "shared": None,  # the nominal 0.075 s: 7.5 samples, interpolated
    "whole": np.full((8, 5), 0.05),  # 5 samples, no interpolation, the oldest sample of the line read
    "none": np.zeros((8, 5)),  # no delay line at all
    # per run: none, whole samples, between samples, the line's length
    "per_run": np.random.default_rng(5).choice([0.0, 0.03, 0.075, 0.08], (8, 5)),
}


@pytest.mark.parametrize("delays", sorted(DELAYS))
@pytest.mark.parametrize("name", sorted(DESIGNS))
def test_the_compiled_global_filters_compute_what_their_numpy_objects_do(designs, name, delays):
    design = designs[name]
    n = 8
    u = _inputs(n, 450)
    rng = np.random.default_rng(1) if delays == "per_run" else None
    settings = _settings(design, n, rng, DELAYS[delays])
    ref = _fly(design, n, u, {k: v.copy() for k, v in settings.items()}, "numpy")
    got = _fly(design, n, u, {k: v.copy() for k, v in settings.items()}, "numba")
    for a, b in zip(got, ref):
        assert a.shape == b.shape and a.dtype == b.dtype
    assert _rel(got[0], ref[0]) < 1e-9
    assert np.abs(got[0] - ref[0]).max() <= 1e-12 * np.abs(ref[0]).max()  # a few ulp of the largest residual
    np.testing.assert_array_equal(got[1], ref[1])
    assert ref[1].any() and not ref[1].all()  # the comparison covers both decisions
    # the thresholds applied (kalman_cusum's NaN on the estimate, which its CUSUM bound does not apply to)
    np.testing.assert_array_equal(np.isnan(got[2]), np.isnan(ref[2]))
    assert _rel(np.nan_to_num(got[2]), np.nan_to_num(ref[2])) < 1e-12


@pytest.mark.parametrize("name", sorted(DESIGNS))
def test_a_run_alone_is_the_same_run_inside_a_batch(designs, name):
    design = designs[name]
    n = 6
    u = _inputs(n, 300, seed=2)
    settings = _settings(design, n, np.random.default_rng(3), DELAYS["per_run"][:n])
    batch = _fly(design, n, u, {k: v.copy() for k, v in settings.items()}, "numba")
    for i in (0, 3, 5):
        alone = _fly(design, 1, u[:, i:i + 1], {k: v[i:i + 1].copy() for k, v in settings.items()}, "numba")
        for a, b in zip(alone, batch):
            np.testing.assert_array_equal(a[:, 0], b[:, i])


def test_nan_inputs_give_nan_residuals_on_both_paths(designs):
    design = designs["hinf_global"]
    n = 3
    u = _inputs(n, 60)
    u[30:, 1, 2] = np.nan  # run 1's yaw rate
    u[40:, 2, 7] = np.nan  # run 2's command of the right inboard aileron
    for kernel_mode in ("numpy", "numba"):
        res, alarms, _ = _fly(design, n, u, _settings(design, n), kernel_mode)
        assert np.isfinite(res[:, 0]).all()
        assert np.isfinite(res[:30, 1]).all() and np.isnan(res[30:, 1]).all()
        assert np.isnan(res[-1, 2]).all()


def test_the_compiled_step_is_taken_only_where_it_computes_the_design(designs, mode):
    mode("numba")
    n = 2
    for design in designs.values():
        design.reset(n, _settings(design, n), DesignContext("d", n, TS))
        assert design._compiled is not None

    class OwnRule(HinfGlobal):  # a subclass with its own evaluation keeps the numpy objects
        def evaluate(self, f, activity):
            return f, np.abs(f) > 1.0

    d = OwnRule()
    d.reset(n, _settings(d, n), DesignContext("d", n, TS))
    assert d._compiled is None
    r, a = d.step(0.0, np.zeros((n, 10)))
    assert r.shape == (n, 1) and not a.any()
    with pytest.raises(ValueError, match="inputs of shape"):
        designs["hinf_global"].step(0.0, np.zeros((n + 1, 10)))


# -- the design block ------------------------------------------------------------------------------------


def _outputs_cases(n=5):
    """What a step might return, with the declared (residuals, estimates): fine, non-finite, not 0/1, the wrong
    shape or dtype."""
    rng = np.random.default_rng(4)
    r = rng.normal(size=(n, 2))
    a = rng.random((n, 1)) > 0.5
    e = rng.normal(size=(n, 1))
    nan_r, inf_e, half, nan_a = r.copy(), e.copy(), a.astype(float), a.astype(float)
    nan_r[3, 1] = np.nan
    inf_e[1, 0] = -np.inf
    half[2, 0] = 0.5
    nan_a[4, 0] = np.nan
    return [
        ((r, a, e), 2, 1), ((r, a.astype(float), e), 2, 1), ((nan_r, a, e), 2, 1), ((r, a, inf_e), 2, 1),
        ((r, half, e), 2, 1), ((r, nan_a, e), 2, 1), ((nan_r, half, inf_e), 2, 1), ((r[:, 0], a[:, 0]), 1, 0),
        ((r[:, :1], a.astype(np.int64)), 1, 0), ((r.astype(np.float32), a, e), 2, 1), ((r, a), 2, 1),
        ((r, a, e[:3]), 2, 1), (r, 2, 0), ((r[:, ::-1], a), 2, 0),
    ]


@pytest.mark.parametrize("case", range(len(_outputs_cases())))
def test_the_compiled_output_check_finds_what_numpy_finds(case):
    from fes.kernels import fdd

    out, n_res, n_est = _outputs_cases()[case]
    ref = check_outputs(out, 5, n_res, 1, n_est)
    got = check_outputs(out, 5, n_res, 1, n_est, fdd.check_rows)
    assert got[4] == ref[4]
    for a, b in zip(got[:4], ref[:4]):
        if b is None:
            assert a is None
        else:
            assert a.dtype == b.dtype
            np.testing.assert_array_equal(a, b)


def test_the_design_block_gathers_and_fails_runs_alike_on_both_paths(mode):
    """A design block built on either path hands the design the same inputs (plain columns through the compiled
    gathering, views and broadcasts through numpy) and fails the same runs."""
    import fdd_support
    from fes.fdd import Bus
    from fes.graph.block import BlockContext, Params

    assert fdd_support.DATA.is_dir()  # importing it puts tests/data/fdd, the test designs, on the path
    import designs as D

    rng = np.random.default_rng(6)
    n = 4
    u = rng.normal(0.0, 0.1, (80, n, 2))
    u[50:, 2, 1] = np.nan
    outs = {}
    for kernel_mode in ("numpy", "numba"):
        mode(kernel_mode)
        blk = DesignBlock(Params(), BlockContext("d", n, 0.01, run_indices=np.arange(n)), D.TrackingMonitor(),
                          bus=Bus.from_signals("b", ["cmd.y", "act.y"]))
        assert (blk._kernels is not None) == (kernel_mode == "numba")
        blk.initial_discrete()
        got = []
        for k in range(80):
            cols = (u[k, :, 0].copy(), u[k, :, 1].copy()) if k % 2 else (u[k, :, 0], np.asarray(u[k, 0, 1]))
            got.append({p: v.copy() for p, v in blk.output(k * 0.02, None, {}, {"in1": cols[0], "in2": cols[1]})
                        .items()})
        outs[kernel_mode] = got, [str(f) for f in blk.failures]
    assert outs["numba"][1] == outs["numpy"][1] and outs["numpy"][1][2]
    for a, b in zip(outs["numba"][0], outs["numpy"][0]):
        assert a.keys() == b.keys()
        for p in a:
            np.testing.assert_array_equal(a[p], b[p])
    plain = np.zeros(n)
    assert _plain_columns((plain, plain.copy()), n)
    assert not _plain_columns((plain, np.zeros((n, 2))[:, 0]), n)
    assert not _plain_columns((plain, np.broadcast_to(1.0, (n,))), n)
    assert not _plain_columns((plain, np.zeros(n, dtype=np.float32)), n)


def test_the_global_filters_fly_the_same_on_both_paths_in_the_closed_loop(mode):
    """In turbulence with sensor noise, the designs of one graph reset on either path: the aircraft flies the
    same runs, the residuals agree to 1e-9 and the alarms are identical."""
    mode("numba")
    asm = assemble(load(), "sc_lateral_fault_free", 3, seed=2, unit_points="random",
                   extra_members=list(DESIGNS))
    eng = Engine(asm.graph)
    names = [f"{d}.{p}" for d in DESIGNS for p in ("residuals", "alarms", "failed")]

    def fly():
        seen = {k: [] for k in names}

        def obs(k, t, view):
            for name in names:
                seen[name].append(np.array(view[name], dtype=float))

        eng.run(2.0, observers=[obs])
        return {k: np.stack(v) for k, v in seen.items()}

    got = fly()
    assert all(asm.graph.blocks[d].design._compiled is not None for d in DESIGNS)
    mode("numpy")
    ref = fly()
    assert all(asm.graph.blocks[d].design._compiled is None for d in DESIGNS)
    for name in names:
        assert got[name].shape == ref[name].shape
        if name.endswith("residuals"):
            assert _rel(got[name], ref[name]) < 1e-9, name
        else:
            np.testing.assert_array_equal(got[name], ref[name])
    assert not got["hinf_global.failed"].any()


def _monitor_inputs(n, steps, seed=0):
    """The local monitor's inputs (steps, n, 12): six commands (sines and a doublet of run-dependent size, one
    beyond its stops) and the six rod sensors of nominal servos under them, with noise; run 1's first rod stuck
    from 2 s and run 2's last rod sensor NaN from 3 s."""
    from fes.fdd.reference.local_monitor import ACTUATORS
    from fes.fdd.reference.servo import ServoModel, nominal_settings

    rng = np.random.default_rng(seed)
    t = np.arange(steps) * TS
    size = rng.uniform(0.0, 0.3, n)
    c = 0.02 + size[None, :, None] * np.sin(2.0 * t[:, None, None] + np.arange(6))
    c[:, :, 0] += np.where((t > 1.0) & (t < 1.4), 0.2, 0.0)[:, None]
    c[:, :, 4] += np.where(t > 2.5, 0.5, 0.0)[:, None]  # beyond the elevator's upper stop (10 deg)
    servo = ServoModel(n, TS, **nominal_settings(ACTUATORS))
    rod = np.array([servo.step(ck) for ck in c]) + rng.normal(0.0, 2e-4, c.shape)
    rod[t >= 2.0, 1, 0] = rod[t < 2.0, 1, 0][-1]
    rod[t >= 3.0, 2, 5] = np.nan
    return np.concatenate([c, rod], axis=2)


@pytest.mark.parametrize("delays", ["nominal", "per_run", "none"])
def test_the_compiled_local_monitor_is_its_numpy_objects_bit_for_bit(delays):
    from fes.fdd.reference.local_monitor import LocalMonitor

    design, n = LocalMonitor(), 7
    u = _monitor_inputs(n, 500)
    settings = _settings(design, n)
    rng = np.random.default_rng(4)
    for k in ("threshold", "threshold_gain", "confirmation_time"):
        settings[k] = settings[k] * rng.uniform(0.5, 1.5, settings[k].shape)
    if delays == "per_run":  # none, whole samples, between samples, the line's length
        settings["delay"] = rng.choice([0.0, 0.03, 0.075, 0.08], (n, 6))
    elif delays == "none":
        settings["delay"] = np.zeros((n, 6))
    ref = _fly(design, n, u, {k: v.copy() for k, v in settings.items()}, "numpy")
    got = _fly(design, n, u, {k: v.copy() for k, v in settings.items()}, "numba")
    for a, b in zip(got, ref):
        assert a.shape == b.shape and a.dtype == b.dtype
        np.testing.assert_array_equal(a, b)
    if delays == "nominal":  # the model is the rods' servo: the stuck rod alarms, a healthy one does not
        assert ref[1][:, 1, 0].any() and not ref[1][:, 0].any()
    assert np.isnan(ref[0][-1, 2, 5]) and np.isfinite(ref[0][-1, 2, :5]).all()
