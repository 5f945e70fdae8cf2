"""The compiled kernels (fes.kernels) against the plain numpy path, and the reproducibility they keep.

The numpy path is the reference: every block with a kernel must give the same numbers to 1e-9 relative
(in practice to a few ulp: only numpy's and the C library's transcendental functions round differently),
a run must give the same bits alone or inside a batch on the compiled path, and the hand-written numpy loop
that ``fes bench`` races against must fly exactly the engine's runs.
"""

from __future__ import annotations

import numpy as np
import pytest

from fes import kernels
from fes.aircraft import rcam
from fes.aircraft.rcam import RcamConstants
from fes.analysis.trim import trim_batch
from fes.db import load
from fes.graph.assemble import assemble
from fes.graph.engine import Engine

pytestmark = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")


@pytest.fixture(scope="module")
def db():
    return load()


@pytest.fixture
def mode():
    """Switch the kernel path for blocks built inside a test, and restore it afterwards."""
    saved = kernels.mode()
    yield kernels.use
    kernels.use(saved)


def _states(n, seed=1):
    """Trimmed RCAM states perturbed well away from equilibrium (rates, angles, sideslip, engines)."""
    c = RcamConstants()
    rng = np.random.default_rng(seed)
    t = trim_batch(c, rng.uniform(75, 105, n), rng.uniform(0, 2800, n))
    x = t.initial_state().copy()
    x[:, :3] += rng.normal(0, 3, (n, 3))
    x[:, 3:6] += rng.normal(0, 0.2, (n, 3))
    x[:, 6:9] += rng.normal(0, 0.3, (n, 3))
    x[:, 12:] *= rng.uniform(0.5, 1.5, (n, 2))
    u = t.controls + rng.normal(0, 0.05, (n, 8))
    return x, u, rng


def _rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300 + np.abs(b).max() * 1e-6)))


def _ports(u, wind, gust, rates):
    from fes.kernels import rcam as kr

    ports = dict(zip(kr._CONTROL_PORTS, np.ascontiguousarray(u.T)))
    ports.update(wind=wind, gust=gust, gust_rates=rates)
    return ports


@pytest.mark.parametrize("per_run", [False, True])
def test_rcam_kernel_matches_numpy(per_run):
    from fes.kernels import rcam as kr

    n = 64
    x, u, rng = _states(n)
    c = RcamConstants()
    if per_run:  # a different aircraft in every run: mass, CG, and one aerodynamic derivative
        c = c.at(mass=rng.uniform(1.0e5, 1.5e5, n), xcg=rng.uniform(0.15, 0.31, n))
        c = c.replace(cd0=rng.uniform(0.12, 0.14, n), density_model="isa")
    wind, gust, rates = rng.normal(0, 5, (n, 3)), rng.normal(0, 3, (n, 3)), rng.normal(0, 0.02, (n, 3))
    x[1, 8] += 3.0e5  # a heading beyond the fast sin and cos's domain (fes.kernels.elementary): the library's
    x[2, 1] = 2.0 * x[2, 0]  # a sideslip of some 60 degrees, beyond the fast asin's
    x[3:6, 11] = (10_990.0, 11_000.0, 12_500.0)  # at and above the tropopause: the stratosphere's pressure
    ev = rcam.evaluate(x, u, c, wind, gust, rates)
    K = kr.pack(c, n)
    assert K.shape[0] == (n if per_run else 1)
    xdot, aux = np.empty((n, 14)), np.empty((n, kr.N_AUX))
    kr.evaluate(x, u, wind, gust, rates, K, xdot, aux)
    assert _rel(xdot, ev.xdot) < 1e-12
    kernel = kr.RcamKernel(c, n)
    ports = _ports(u, wind, gust, rates)
    got = kernel.outputs(0.0, x, ports)
    ref = rcam.outputs(x, u, c, wind, gust, rates)
    for name in kr._STATE_PORTS + kr.AIR_DATA_ROWS:
        assert _rel(got[name], ref[name]) < 1e-12, name
    # the step's own evaluation over runs (vectorised, the runs outside the fast functions' domains again one
    # by one) starts its series with zero steps: the values of the evaluation one run at a time, bit for bit
    np.testing.assert_array_equal(kernel._work[kr._W_K1:kr._W_K1 + 14, :n].T, xdot)
    # the fused RK4 step against RK4 written out with the numpy derivative
    h = 0.01
    f = lambda s: rcam.derivative(s, u, c, wind, gust, rates)  # noqa: E731
    a1 = f(x)
    a2 = f(x + 0.5 * h * a1)
    a3 = f(x + 0.5 * h * a2)
    a4 = f(x + h * a3)
    want = x + (h / 6.0) * (a1 + 2.0 * (a2 + a3) + a4)
    step = kernel.rk4_step(0.0, h, x, ports)
    assert _rel(step - x, want - x) < 1e-9  # the increment, relative: the state itself would hide errors
    # without the output call, the step evaluates its state itself: the same bits
    again = kr.RcamKernel(c, n).rk4_step(0.0, h, x, ports)
    np.testing.assert_array_equal(again, step)
    # the output call's evaluation serves the step of the same state (a view of its memory too), not another
    kernel.outputs(0.0, x, ports)
    np.testing.assert_array_equal(kernel.rk4_step(0.0, h, x[:, :], ports), step)
    other = x * (1.0 + 1e-3)
    kernel.outputs(0.0, x, ports)
    np.testing.assert_array_equal(kernel.rk4_step(0.0, h, other, ports),
                                  kr.RcamKernel(c, n).rk4_step(0.0, h, other, ports))
    assert not np.array_equal(kernel.rk4_step(0.0, h, other, ports), step)


def test_rcam_constant_density_matches_numpy():
    from fes.kernels import rcam as kr

    x, u, _ = _states(8, seed=4)
    c = RcamConstants(density_model="constant")
    xdot, aux = np.empty((8, 14)), np.empty((8, kr.N_AUX))
    z = np.zeros((8, 3))
    kr.evaluate(x, u, z, z, z, kr.pack(c, 8), xdot, aux)
    assert _rel(xdot, rcam.derivative(x, u, c)) < 1e-12
    np.testing.assert_array_equal(aux[:, 3], 1.225)
    assert np.isnan(aux[:, 10]).all()  # no ISA pressure with the constant density
    kernel = kr.RcamKernel(c, 8)
    got = kernel.outputs(0.0, x, _ports(u, z, z, z))
    np.testing.assert_array_equal(kernel._work[kr._W_K1:kr._W_K1 + 14, :8].T, xdot)
    want = rcam.outputs(x, u, c)
    for name in ("cas", "mach"):  # the ISA's pressure, not the base values' NaN
        assert np.isfinite(got[name]).all() and _rel(got[name], want[name]) < 1e-12


def _stage_at(kernel, n, xs):
    """The RK4 stage over runs at the states ``xs`` (n, 14), from the step the kernel prepared last."""
    from fes.kernels import rcam as kr

    w = kernel._work
    XS = w[kr._W_XS:kr._W_XS + 14]
    XS[:, :n] = xs.T
    XD = np.empty_like(XS)
    args = (w[kr._W_WIND:kr._W_WIND + 9], w[kr._W_CTL:kr._W_CTL + 8])
    S = w[kr._W_S:kr._W_S + kr.N_STAGE]
    kr._stage(0, n, XS, w[kr._W_X0:kr._W_X0 + 14], *args, kernel.KT, w[kr._W_BASE:kr._W_BASE + kr.N_BASE], S, XD)
    kr._stage_fallback(n, XS, *args, kernel.K, S, XD)
    return XD[:, :n].T, S[kr.S_OK, :n].copy()


@pytest.mark.parametrize("density", ["isa", "constant"])
def test_rcam_stage_series_match_the_library(density):
    """The RK4 stages' evaluation over runs (the attitude, alpha, beta and the ISA pressure by series from the
    step's values) agrees with the library's evaluation to 1e-12 over the steps it takes them for, and a
    run whose step is too large for a series is evaluated with the library, to the bit."""
    from fes.kernels import rcam as kr

    n = 400
    x, u, rng = _states(n, seed=5)
    c = RcamConstants(density_model=density)
    wind, gust, rates = rng.normal(0, 5, (n, 3)), rng.normal(0, 3, (n, 3)), rng.normal(0, 0.02, (n, 3))
    kernel = kr.RcamKernel(c, n)
    kernel.outputs(0.0, x, _ports(u, wind, gust, rates))
    K = kr.pack(c, n)

    def library(xs):
        xdot = np.empty((n, 14))
        kr.evaluate(xs, u, wind, gust, rates, K, xdot, np.empty((n, kr.N_AUX)))
        return xdot

    # steps as RK4's stages take them (a fraction of a 0.01 s step of the derivative), up to far beyond
    xdot = library(x)
    for scale in (1e-9, 1e-3, 0.5, 1.0):
        xs = x + scale * 0.01 * xdot * rng.uniform(0.5, 1.0, (n, 1))
        got, ok = _stage_at(kernel, n, xs)
        assert ok.all()
        assert _rel(got, library(xs)) < 1e-12
    big = x.copy()
    big[::3, 6] += 0.05  # a roll angle step too large for the series
    big[1::3, 1] += 5.0  # a sideslip step of some 3 degrees
    big[2::3, 11] += 50.0  # 50 m of climb in a stage: too much for the pressure's series (the ISA only)
    got, ok = _stage_at(kernel, n, big)
    library_runs = np.arange(n) % 3 < (3 if density == "isa" else 2)
    np.testing.assert_array_equal(ok == 0.0, library_runs)
    np.testing.assert_array_equal(got[library_runs], library(big)[library_runs])
    assert _rel(got, library(big)) < 1e-12


def test_rcam_stage_attitude_series_matches_the_library():
    """The RK4 stages' sin and cos of an Euler angle a small step from the step's (the angle-sum identities
    with a short series) agree with the library's to a few ulp over the range of steps they are used for."""
    from fes.kernels import rcam as kr

    rng = np.random.default_rng(7)
    base = rng.uniform(-np.pi, np.pi, 4000)
    step = rng.uniform(-kr._SMALL_STEP, kr._SMALL_STEP, 4000) * rng.choice([1.0, 1e-3, 1e-9], 4000)
    for b, d in zip(base, step):
        s, c = kr._shift_series(np.sin(b), np.cos(b), (b + d) - b)
        assert abs(s - np.sin(b + d)) <= 4e-16 and abs(c - np.cos(b + d)) <= 4e-16


def test_rcam_step_gives_a_run_the_same_bits_alone_or_in_a_batch():
    """The vectorised loops over runs compute a run with the same operations wherever it falls in the batch
    (inside the vector lanes or in the remainder), so a batch of 37 runs steps each run as it steps alone."""
    from fes.kernels import rcam as kr

    n = 37
    x, u, rng = _states(n, seed=9)
    mass = rng.uniform(1.0e5, 1.5e5, n)
    wind, gust, rates = rng.normal(0, 5, (n, 3)), rng.normal(0, 3, (n, 3)), rng.normal(0, 0.02, (n, 3))
    batch = kr.RcamKernel(RcamConstants().at(mass=mass), n).rk4_step(0.0, 0.01, x, _ports(u, wind, gust, rates))
    for i in (0, 5, 17, 36):
        one = kr.RcamKernel(RcamConstants().at(mass=mass[i:i + 1]), 1)
        alone = one.rk4_step(0.0, 0.01, x[i:i + 1], _ports(u[i:i + 1], wind[i:i + 1], gust[i:i + 1],
                                                            rates[i:i + 1]))
        np.testing.assert_array_equal(alone[0], batch[i])


def test_row_length_keeps_rows_off_the_same_cache_sets():
    assert [kernels.row_length(n) for n in (1, 8, 9, 512, 2048, 2000)] == [8, 8, 24, 520, 2056, 2008]
    assert kernels.row_length(16, itemsize=4) == 16 and kernels.row_length(17, itemsize=4) == 48


def test_rcam_block_computes_only_the_outputs_read(db, mode):
    """The compiled RCAM block computes the air data and flight path only where someone reads them (a wire,
    the log, an observer that says what it reads); what it computes is what it computes with every output."""
    mode("numba")
    asm = assemble(db, "sc_fault_free", 4, seed=1, unit_points="random")
    eng = Engine(asm.graph)
    kernel = asm.graph.blocks["rcam"]._kernel
    res = eng.run(0.5, log=["rcam.cas"])
    selected = kernel.given
    assert "cas" in selected and "track" not in selected and "gamma" not in selected
    assert kernel._speeds and not kernel._path  # the flight path's loop is skipped, not only its rows
    seen = []
    res_all = Engine(asm.graph).run(0.5, log=["rcam.cas"], observers=[lambda k, t, s: seen.append(s["rcam.track"])])
    assert kernel.given == set(kr_names())
    np.testing.assert_array_equal(res.signals["rcam.cas"], res_all.signals["rcam.cas"])
    assert np.isfinite(seen[-1]).all()

    def declared(k, t, s):
        seen.append(s["rcam.gamma"])

    declared.signals = ("rcam.gamma",)
    Engine(asm.graph).run(0.1, observers=[declared])
    assert {"gamma", "cas"} <= kernel.given and "track" not in kernel.given


def kr_names():
    from fes.kernels import rcam as kr

    return kr._STATE_PORTS + kr.AIR_DATA_ROWS


def _fly(db, scenario, n, duration, run_indices=None, seed=3):
    asm = assemble(db, scenario, n, seed=seed, run_indices=run_indices, unit_points="random")
    log = ["rcam.state", "sen_p.measured", "sen_cur_ail_li.measured", "act_ail_li.rod_sensed", "act_elev.current",
           "fcl.rudder_cmd", "sen_alpha.measured"]
    return Engine(asm.graph).run(duration, log=log)


@pytest.mark.parametrize("scenario", ["sc_fault_free", "sc_ail_li_liquid_jam"])
def test_closed_loop_kernels_match_numpy(db, mode, scenario):
    """Every block with a kernel at once (RCAM, 25 sensors, 8 servos, a faulty servo on numpy beside them),
    in turbulence and with noise: the two paths fly the same runs."""
    mode("numpy")
    ref = _fly(db, scenario, 6, 2.0)
    mode("numba")
    got = _fly(db, scenario, 6, 2.0)
    assert ref.final_state.shape == got.final_state.shape
    scale = np.maximum(np.abs(ref.final_state).max(axis=0), 1.0)
    assert np.max(np.abs(got.final_state - ref.final_state) / scale) < 1e-9
    for name, v in ref.signals.items():
        w = got.signals[name]
        assert np.max(np.abs(w.astype(float) - v) / np.maximum(np.abs(v).max(), 1e-6)) < 1e-6, name  # float32 logs


def test_kernels_keep_batch_invariance(db, mode):
    """On the compiled path a run gives the same bits alone as inside a batch."""
    mode("numba")
    batch = _fly(db, "sc_fault_free", 5, 1.0, run_indices=[0, 1, 2, 3, 4])
    alone = _fly(db, "sc_fault_free", 1, 1.0, run_indices=[3])
    np.testing.assert_array_equal(alone.final_state[0], batch.final_state[3])
    for name in batch.signals:
        np.testing.assert_array_equal(alone.signals[name][0], batch.signals[name][3])


def test_fused_step_is_used_and_declines_cleanly(db, mode):
    """RCAM integrates itself on the compiled path (its ports are held over the step) and not on numpy."""
    mode("numba")
    asm = assemble(db, "sc_fault_free", 2, seed=0, unit_points="random")
    assert Engine(asm.graph)._own_rk4 == ["rcam"]
    mode("numpy")
    asm = assemble(db, "sc_fault_free", 2, seed=0, unit_points="random")
    e = Engine(asm.graph)
    assert e._own_rk4 == ["rcam"] and asm.graph.blocks["rcam"].integrate(0.0, 0.01, None, {}, {}) is None
    assert np.isfinite(e.run(0.05).final_state).all()  # declined: the engine's RK4 does the step


def test_hand_loop_flies_the_engines_runs(db, mode):
    """The bench's hand-written numpy loop is the same closed loop: bit for bit against the numpy engine."""
    from fes.bench_peers import DESIGN_ID, HandLoop
    from fes.bench import database

    mode("numpy")
    bdb = database()
    asm = assemble(bdb, "sc_fault_free", 4, seed=2, unit_points="random", extra_members=[DESIGN_ID])
    x_eng = Engine(asm.graph).run(1.0).final_state
    asm = assemble(bdb, "sc_fault_free", 4, seed=2, unit_points="random", extra_members=[DESIGN_ID])
    np.testing.assert_array_equal(HandLoop(asm).run(1.0)["state"], x_eng)


@pytest.mark.parametrize("intensity", ["light", "moderate", "severe"])
def test_dryden_kernel_matches_numpy(intensity):
    """The compiled Dryden step against the numpy one over 200 steps, at altitudes in all three bands of the
    MIL-F-8785C scales (below 1000 ft, the blend, above 2000 ft) and per-run wingspans."""
    from fes.aircraft import turbulence as turb
    from fes.kernels import wind as kw

    rng = np.random.default_rng(7)
    n = 300
    alt = np.concatenate([rng.uniform(0.0, 300.0, 100), rng.uniform(305.0, 609.0, 100), rng.uniform(610.0, 3000.0, 100)])
    alt[:3] = [0.0, 1000 * turb.FT, 2000 * turb.FT]  # the band edges themselves
    tas, b = rng.uniform(60.0, 120.0, n), rng.uniform(40.0, 50.0, n)
    s = turb.dryden_stationary(rng.standard_normal((n, 6)))
    k = {key: v.copy() for key, v in s.items()}
    table = np.ascontiguousarray(turb._TABLE_SIGMA_FT_S[intensity])
    for _ in range(200):
        noise = rng.standard_normal((n, 4))
        s, gust, rates = turb.dryden_step(s, noise, tas, alt, 0.01, b, intensity)
        out = {key: np.empty_like(v) for key, v in k.items()}
        g, r = np.empty((n, 3)), np.empty((n, 3))
        kw.dryden_step(k["u"], k["v"], k["w"], k["p"], noise, tas, alt, 0.01, b, turb.W20[intensity], table,
                       out["u"], out["v"], out["w"], out["p"], g, r, np.zeros(0, dtype=bool), g, r)
        k = out
    for key in s:
        assert _rel(k[key], s[key]) < 1e-9, key
    assert _rel(g, gust) < 1e-9 and _rel(r, rates) < 1e-9


def test_control_laws_kernel_matches_numpy(db, mode):
    """The compiled law update against the numpy one, per-run gains' schedule points, limits hit on purpose
    (large demands and errors wind the integrators up against the stops), for 100 updates."""
    mode("numba")
    asm = assemble(db, "sc_fault_free", 32, seed=5, unit_points="random")
    fcl = asm.graph.blocks["fcl"]
    assert fcl._kernel is not None
    from fes.systems.control_laws import DEMANDS, MEASUREMENTS

    rng = np.random.default_rng(3)
    z_k = z_n = fcl.initial_discrete()
    tr = fcl._trim
    for step in range(100):
        u = {m: tr[m] + rng.normal(0, 0.05, 32) * (10.0 if m == "cas" else 1.0) for m in MEASUREMENTS}
        u.update({d: rng.normal(0, 0.2, 32) * (20.0 if d == "speed_demand" else 1.0) for d in DEMANDS})
        u["cas"][0] = np.nan  # a failed airspeed: scheduled at the trim speed, no auto-thrust error
        z_k = fcl._update_kernel(z_k, u)
        kernel, fcl._kernel = fcl._kernel, None
        z_n = fcl.update(0.0, None, z_n, u)
        fcl._kernel = kernel
        for key, v in z_n.items():
            assert _rel(z_k[key], v) < 1e-9, (step, key)
        z_k = z_n = {k: v.copy() for k, v in z_n.items()}  # go on from the same state


def test_pilot_kernel_matches_numpy():
    """The compiled pilot against the numpy one with every manoeuvre type, drawn per run, over 80 s."""
    from fes.graph.testing import make_block
    from fes.systems.pilot import Manoeuvre

    n = 16
    rng = np.random.default_rng(9)
    pilot = make_block("pilot", "pilot", {"sample_time": 0.01}, n_runs=n, base_step=0.01)

    def m(type_name, texts=None, **values):
        full = {"enable": np.where(rng.random(n) < 0.8, 1.0, 0.0), **values}
        return Manoeuvre(type_name, type_name, {k: np.broadcast_to(np.asarray(v, float), (n,)) for k, v in full.items()},
                         texts or {}, None)

    u = lambda lo, hi: rng.uniform(lo, hi, n)  # noqa: E731
    pilot.manoeuvres = [
        m("manoeuvre.stick_step", {"axis": "pitch"}, amplitude=u(-0.05, 0.05), start=u(1, 5), duration=u(0, 3)),
        m("manoeuvre.stick_doublet", {"axis": "roll"}, amplitude=u(-0.1, 0.1), start=u(2, 4), width=u(0.5, 2)),
        m("manoeuvre.pedal_step", amplitude=u(-0.02, 0.02), start=u(5, 8), duration=u(1, 2)),
        m("manoeuvre.pedal_doublet", amplitude=u(-0.02, 0.02), start=u(9, 12), width=u(1, 2)),
        m("manoeuvre.speed_step", amplitude=u(-3, 3), start=u(3, 6), duration=np.zeros(n)),
        m("manoeuvre.turn", bank=u(-0.4, 0.4), start=u(10, 20), duration=u(5, 15), settle_time=u(2, 8)),
        m("manoeuvre.bank_to_bank", bank=u(-0.3, 0.3), start=u(15, 30), hold=u(3, 6), reversals=np.floor(u(0, 4)),
          settle_time=u(2, 8)),
    ]
    pilot._kernel = pilot._kernel_tables()
    kernel = pilot._kernel
    for k in range(0, 8000, 7):
        t = k * 0.01
        u_in = {"phi": rng.normal(0, 0.3, n)}
        got = pilot.output(t, None, {}, u_in)
        pilot._kernel = None
        want = pilot.output(t, None, {}, u_in)
        pilot._kernel = kernel
        for name, v in want.items():
            np.testing.assert_array_equal(got[name], v, err_msg=f"{name} at t = {t}")


def test_one_bracket_serves_every_table_over_the_same_breakpoints():
    """The control laws search their speed breakpoints once for nine gain tables: the same values as nine
    interpolations, bit for bit, also at the breakpoints, outside them and for NaN."""
    from fes.kernels.interp import bracket, interp, interp_at

    rng = np.random.default_rng(11)
    xp = np.array([60.0, 80.0, 100.0, 130.0, 170.0])
    tables = rng.normal(size=(9, xp.size))
    x = np.concatenate([rng.uniform(40.0, 190.0, 500), xp, [np.nan, -np.inf, np.inf]])
    for v in x:
        j = bracket(v, xp)
        for fp in tables:
            a, b = interp_at(j, v, xp, fp), interp(v, xp, fp)
            assert a == b or (np.isnan(a) and np.isnan(b))
            assert b == np.interp(v, xp, fp) or (np.isnan(b) and np.isnan(np.interp(v, xp, fp)))
    one = np.array([3.0])
    assert interp_at(bracket(5.0, one), 5.0, one, np.array([7.0])) == 7.0
