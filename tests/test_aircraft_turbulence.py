"""Wind: MIL-F-8785C Dryden scales, the exact discretisation, the statistics of a long run, gusts, steady wind."""

import numpy as np
import pytest
import scipy.linalg
from scipy.optimize import minimize_scalar

from fes.aircraft import turbulence as tb
from fes.graph.testing import PerRun, make_block

FT = 0.3048
KT = 1852.0 / 3600.0


def test_low_altitude_scales_follow_the_formulas():
    h_ft = 500.0
    su, sv, sw, lu, lv, lw = tb.dryden_scales(h_ft * FT, "moderate")
    k = 0.177 + 0.000823 * h_ft
    assert lw == pytest.approx(h_ft * FT)
    assert lu == lv == pytest.approx(h_ft / k**1.2 * FT)
    assert sw == pytest.approx(0.1 * 30 * KT)
    assert su == sv == pytest.approx(0.1 * 30 * KT / k**0.4)


def test_high_altitude_scales_come_from_the_table():
    su, sv, sw, lu, lv, lw = tb.dryden_scales(5000 * FT, "moderate")
    # 5000 ft lies between the 3750 ft (10.6 ft/s) and 7500 ft (10.1 ft/s) rows
    want = (10.6 + (10.1 - 10.6) * (5000 - 3750) / (7500 - 3750)) * FT
    assert su == sv == sw == pytest.approx(want)
    assert lu == lv == lw == pytest.approx(1750 * FT)
    assert tb.dryden_scales(20000 * FT, "severe")[2] == pytest.approx((22.1 + (20.0 - 22.1) * 0.5) * FT)


def test_blend_between_1000_and_2000_ft_and_the_floor():
    lo = np.array(tb.dryden_scales(1000 * FT, "light"))
    hi = np.array(tb.dryden_scales(2000 * FT, "light"))
    mid = np.array(tb.dryden_scales(1500 * FT, "light"))
    np.testing.assert_allclose(mid, 0.5 * (lo + hi), rtol=1e-12)
    # at 1000 ft the low-altitude formulas give sigma_u = sigma_w and L_u = L_w = 1000 ft
    assert lo[0] == pytest.approx(lo[2]) and lo[3] == pytest.approx(1000 * FT)
    ground = np.array(tb.dryden_scales(0.0, "severe"))
    assert np.all(np.isfinite(ground)) and ground[5] == pytest.approx(10 * FT)
    assert np.all(np.array(tb.dryden_scales(500.0, "none"))[:3] == 0)


@pytest.mark.parametrize("tau, tau_rot, dt", [(1.3, 0.7, 0.01), (0.7, 0.7, 0.01), (5.0, 0.3, 0.05), (0.2, 4.0, 0.02)])
def test_second_order_filter_discretisation_is_exact(tau, tau_rot, dt):
    # the continuous system, discretised by the matrix exponential of its augmented [A B; 0 0]
    lam, mu = 1 / tau, 1 / tau_rot
    c1, c2 = np.sqrt(3), 1 - np.sqrt(3)
    a = np.array([[-lam, 0, 0], [lam, -lam, 0], [mu * c1, mu * c2, -mu]])
    b = np.array([lam * np.sqrt(tau), 0, 0])
    m = np.zeros((4, 4))
    m[:3, :3], m[:3, 3] = a * dt, b * dt
    e = scipy.linalg.expm(m)
    f11, f21, f22, f31, f32, f33, g1, g2, g3 = tb._dryden_pair(np.array(tau), np.array(tau_rot), dt)
    np.testing.assert_allclose([[f11, 0, 0], [f21, f22, 0], [f31, f32, f33]], e[:3, :3], atol=1e-15)
    np.testing.assert_allclose([g1, g2, g3], e[:3, 3], atol=1e-15)


def _record(h, intensity, n=128, steps=6000, dt=0.05, tas=80.0, seed=11):
    b = make_block("atmosphere.wind", "wind", {"turbulence": intensity}, n_runs=n, base_step=dt, seed=seed)
    z = b.initial_discrete()
    u = {"tas": np.full(n, tas), "altitude": np.full(n, h)}
    rec = np.empty((steps, n, 6))
    for k in range(steps):
        out = b.output(k * dt, None, z, u)
        rec[k, :, :3], rec[k, :, 3:] = out["gust"], out["gust_rates"]
        z = b.update(k * dt, None, z, u)
    return rec


def _fit_scale(series, dt, speed, shape, guess):
    """Scale length L fitted to the sample autocorrelation with MIL-F-8785C's correlation function."""
    s = series - series.mean()
    var = np.mean(s * s)
    lags = np.arange(0, int(3 * guess / speed / dt), 2)
    acf = np.array([np.mean(s[: len(s) - k] * s[k:]) for k in lags]) / var
    xi = lags * dt * speed

    def model(length):
        return np.exp(-xi / length) if shape == "u" else np.exp(-xi / length) * (1 - xi / (2 * length))

    return minimize_scalar(lambda length: np.sum((acf - model(length)) ** 2), bounds=(guess / 4, 4 * guess),
                           method="bounded").x


@pytest.mark.parametrize("h, intensity", [(100.0, "light"), (2000.0, "moderate")])
def test_long_run_statistics_match_mil_f_8785c(h, intensity):
    dt, speed = 0.05, 80.0
    rec = _record(h, intensity, dt=dt, tas=speed)
    su, sv, sw, lu, lv, lw = tb.dryden_scales(h, intensity)
    std = rec.std(axis=(0, 1))
    np.testing.assert_allclose(std[:3], [su, sv, sw], rtol=0.1)
    assert std[3] == pytest.approx(1.9 * sw / np.sqrt(lw * 44.8), rel=0.1)  # sigma_p
    for j, (length, shape) in enumerate(((lu, "u"), (lv, "v"), (lw, "w"))):
        assert _fit_scale(rec[:, :, j], dt, speed, shape, length) == pytest.approx(length, rel=0.1)


def test_gust_pitch_and_yaw_rates_are_the_lagged_derivatives_of_w_and_v():
    """MIL-F-8785C's rotary gusts: q_g = (-s / V) / (1 + 4b s / (pi V)) w_g and r_g = (s / V) / (1 + 3b s / (pi V))
    v_g. Their standard deviations are the integrals of those filters over the Dryden spectra of w and v, and
    each series is the lag of its velocity's derivative, with its sign (the rates feed the aerodynamics)."""
    from scipy.integrate import quad

    h, intensity, dt, speed, span = 2000.0, "moderate", 0.05, 80.0, 44.8
    rec = _record(h, intensity, dt=dt, tas=speed)
    su, sv, sw, lu, lv, lw = tb.dryden_scales(h, intensity)

    def spectrum(omega, sigma, length):  # one-sided: its integral over [0, inf) is sigma^2
        x = length * omega / speed
        return sigma**2 * length / (np.pi * speed) * (1 + 3 * x**2) / (1 + x**2) ** 2

    std = rec.std(axis=(0, 1))
    for col, j, sigma, length, lag, sign in ((4, 2, sw, lw, 4 * span / (np.pi * speed), -1.0),
                                             (5, 1, sv, lv, 3 * span / (np.pi * speed), 1.0)):
        var = quad(lambda om: (om / speed) ** 2 / (1 + (lag * om) ** 2) * spectrum(om, sigma, length), 0, np.inf,
                   limit=500)[0]
        assert std[col] == pytest.approx(np.sqrt(var), rel=0.1)
        rate = sign * np.diff(rec[:, :, j], axis=0) / (speed * dt)
        a, lagged = np.exp(-dt / lag), np.zeros_like(rate)
        for k in range(1, len(rate)):
            lagged[k] = a * lagged[k - 1] + (1 - a) * rate[k]
        assert np.corrcoef(lagged[100:].ravel(), rec[101:, :, col].ravel())[0, 1] > 0.99


def test_streams_are_per_run_and_nominal_runs_are_calm():
    def first_gusts(runs, seed=5):
        b = make_block("atmosphere.wind", "wind", {"turbulence": "severe"}, n_runs=len(runs), base_step=0.02,
                       seed=seed, run_indices=runs)
        z = b.initial_discrete()
        u = {"tas": np.full(len(runs), 80.0), "altitude": np.full(len(runs), 300.0)}
        out = []
        for k in range(20):
            z = b.update(k * 0.02, None, z, u)
            out.append(b.output(k * 0.02, None, z, u)["gust"])
        return np.stack(out, axis=1)

    a = first_gusts([0, 1, 2, 3])
    b = first_gusts([3, 7, 1])
    np.testing.assert_array_equal(a[3], b[0])
    np.testing.assert_array_equal(a[1], b[2])
    assert not np.allclose(a[0], a[1])
    assert not np.allclose(first_gusts([0], seed=6)[0], a[0])
    calm = make_block("atmosphere.wind", "wind", {"turbulence": "severe"}, n_runs=2, base_step=0.02)
    calm.ctx.noise = False
    calm = type(calm)(calm.params, calm.ctx)
    z = calm.update(0.0, None, calm.initial_discrete(), {"tas": np.full(2, 80.0), "altitude": np.full(2, 300.0)})
    assert np.all(calm.output(0.02, None, z, {})["gust"] == 0)


def test_discrete_gust_shapes():
    d = np.array([0.0, 25.0, 50.0, 100.0, 150.0, 200.0, 300.0])
    hold = tb.discrete_gust(d, [0, 0, 4.0], [100.0, 100.0, 100.0], "hold")[:, 2]
    np.testing.assert_allclose(hold, [0, 2 * (1 - np.cos(np.pi / 4)), 2, 4, 4, 4, 4], atol=1e-12)
    pulse = tb.discrete_gust(d, [0, 0, 4.0], [100.0, 100.0, 100.0], "pulse")[:, 2]
    np.testing.assert_allclose(pulse, [0, 2 * (1 - np.cos(np.pi / 4)), 2, 4, 2, 0, 0], atol=1e-12)
    assert np.all(tb.discrete_gust(np.array([-5.0]), [1, 1, 1], [10, 10, 10])[0] == 0)


def test_gust_block_follows_the_distance_flown():
    dt, tas = 0.02, 80.0
    b = make_block("atmosphere.wind", "wind", {"gust_start": 1.0, "gust_amplitude": [0.0, 0.0, -5.0],
                                               "gust_length": [100.0, 100.0, 100.0], "gust_shape": "pulse"},
                   n_runs=1, base_step=dt)  # fmt: skip
    z = b.initial_discrete()
    u = {"tas": np.array([tas]), "altitude": np.array([300.0])}
    w = []
    for k in range(200):
        w.append(b.output(k * dt, None, z, u)["gust"][0, 2])
        z = b.update(k * dt, None, z, u)
    t = np.arange(200) * dt
    want = tb.discrete_gust(np.maximum(t - 1.0, 0.0) * tas, [0, 0, -5.0], [100.0] * 3, "pulse")[:, 2]
    np.testing.assert_allclose(w, want, atol=1e-9)


def test_steady_wind_blows_from_its_direction():
    # a wind from the east (090) moves the air mass west
    np.testing.assert_allclose(tb.steady_wind(10.0, np.deg2rad(90.0)), [0.0, -10.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(tb.steady_wind(10.0, 0.0), [-10.0, 0.0, 0.0], atol=1e-12)
    b = make_block("atmosphere.wind", "wind", {"wind_speed": 15 * KT, "wind_direction": np.deg2rad(270.0)},
                   n_runs=2)
    np.testing.assert_allclose(b.output(0.0, None, b.initial_discrete(), {})["wind"], [[0, 15 * KT, 0]] * 2,
                               atol=1e-12)


@pytest.mark.parametrize("gust, quiet", [(False, False), (True, False), (True, True)])
def test_compiled_wind_block_flies_the_numpy_one(gust, quiet):
    """The wind block on the compiled path (fes.kernels.wind, its noise drawn in short blocks) against the
    numpy path: turbulence at altitudes in the three bands of the scales, per-run speeds, with and without a
    discrete gust (whose distance flown only a gust reads), to 1e-9 over 300 steps; with two quiet runs (a
    batch's nominal runs), which fly in still air but for their gust, on both paths."""
    from fes import kernels

    if not kernels.HAVE_NUMBA:
        pytest.skip("numba is not installed")
    n, dt = 9, 0.01
    params = {"turbulence": "moderate"}
    if gust:
        params.update(gust_start=PerRun(np.array([0.5, 1.0, 2.0] * 3)), gust_amplitude=[1.0, -2.0, 3.0],
                      gust_length=[40.0] * 3)
    alt = np.array([0.0, 150.0, 304.8, 305.0, 400.0, 609.6, 700.0, 2000.0, 9000.0])
    out = {}
    for mode in ("numpy", "numba"):
        saved = kernels.use(mode)
        try:
            b = make_block("atmosphere.wind", "wind", params, n_runs=n, base_step=dt, seed=4,
                           quiet=np.isin(np.arange(n), [1, 5]) if quiet else None)
        finally:
            kernels.use(saved)
        assert (b._kernel is not None) == (mode == "numba")
        z = b.initial_discrete()
        rows = []
        for k in range(300):
            u = {"tas": 70.0 + 10.0 * np.sin(0.01 * k + np.arange(n)), "altitude": alt + 0.1 * k}
            o = b.output(k * dt, None, z, u)
            rows.append(np.concatenate([o["gust"], o["gust_rates"]], axis=1))
            z = b.update(k * dt, None, z, u)
        out[mode] = np.stack(rows)
        if gust:
            out[mode + ".distance"] = z["gust_distance"]
    scale = np.abs(out["numpy"]).max(axis=(0, 1))
    assert np.max(np.abs(out["numba"] - out["numpy"]) / scale) < 1e-9
    assert np.ptp(out["numpy"][:, :, 0]) > 0
    if gust:
        np.testing.assert_array_equal(out["numba.distance"], out["numpy.distance"])
        assert np.abs(out["numpy"][-1, :, 2]).max() > 1.0  # the gusts blew
    if quiet:  # no turbulence in the quiet runs, 1 and 5: only their discrete gusts, from 1 s and 2 s
        for mode in ("numpy", "numba"):
            np.testing.assert_array_equal(out[mode][:, [1, 5], 3:], 0.0)
            np.testing.assert_array_equal(out[mode][:100, 1, :3], 0.0)
            np.testing.assert_array_equal(out[mode][:200, 5, :3], 0.0)
            assert abs(out[mode][-1, 5, 2]) > 0.1
