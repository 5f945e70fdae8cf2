"""Linearisation about a trim: step independence, analytic entries, the modes at 80 m/s, reductions, export."""

import numpy as np
import pytest
import scipy.io

from fes.aircraft import rcam
from fes.aircraft.rcam import RcamConstants
from fes.analysis import linearise as lin
from fes.analysis.trim import trim, trim_batch
from fes.cli import main

G = 9.81


@pytest.fixture(scope="module")
def point():
    return trim(RcamConstants(), 80.0, 0.0)


@pytest.fixture(scope="module")
def model(point):
    return lin.linearise(point)


def test_named_state_space(model):
    assert list(model.state_labels) == list(rcam.STATE_NAMES)
    assert list(model.input_labels) == list(rcam.CONTROL_NAMES) + ["gust_u", "gust_v", "gust_w"]
    assert list(model.output_labels) == list(rcam.OUTPUT_NAMES)
    assert model.A.shape == (14, 14) and model.D.shape == (25, 11)


def test_independent_of_the_finite_difference_step(point):
    # central differences: over three decades of step every entry agrees to 1e-6 of its row's largest entry
    ref = lin.linearise_batch(point, step=1e-6)
    for h in (1e-4, 1e-5, 1e-7):
        m = lin.linearise_batch(point, step=h)
        for name in "ABCD":
            want, got = getattr(ref, name)[0], getattr(m, name)[0]
            row = np.maximum(np.abs(want).max(axis=1, keepdims=True), 1e-9)
            assert np.max(np.abs(got - want) / row) < 1e-6, (h, name)


def test_entries_known_in_closed_form(point, model):
    a, b, c = np.asarray(model.A), np.asarray(model.B), np.asarray(model.C)
    s = lambda n: rcam.STATE_NAMES.index(n)  # noqa: E731
    theta = point.theta[0]
    u0, w0 = point.state[0, rcam.U], point.state[0, rcam.W]
    # gravity and kinematics at a wings-level trim
    assert a[s("u"), s("theta")] == pytest.approx(-G * np.cos(theta), rel=1e-7)
    assert a[s("w"), s("theta")] == pytest.approx(-G * np.sin(theta), rel=1e-6)
    assert a[s("v"), s("phi")] == pytest.approx(G * np.cos(theta), rel=1e-7)
    assert a[s("theta"), s("q")] == pytest.approx(1.0, rel=1e-9)
    assert a[s("phi"), s("r")] == pytest.approx(np.tan(theta), rel=1e-7)
    assert a[s("altitude"), s("theta")] == pytest.approx(u0 * np.cos(theta) + w0 * np.sin(theta), rel=1e-7)
    # engine lag 1.5 s, and the thrust of each engine is throttle m g along body x
    assert a[s("eng1"), s("eng1")] == pytest.approx(-1 / 1.5, rel=1e-9)
    assert b[s("eng2"), rcam.THROTTLE2] == pytest.approx(1 / 1.5, rel=1e-9)
    assert a[s("u"), s("eng1")] == pytest.approx(G, rel=1e-9)
    # alpha = atan(w / u): d alpha / dw = u / V^2
    assert c[rcam.OUTPUT_NAMES.index("alpha"), s("w")] == pytest.approx(u0 / 80.0**2, rel=1e-7)
    # a body-axis gust acts as the opposite of the body velocity on the forces
    np.testing.assert_allclose(b[:6, 8:11], -a[:6, :3], rtol=1e-6, atol=1e-9)


def test_lateral_and_longitudinal_are_decoupled_at_a_symmetric_trim(model):
    lon = [rcam.STATE_NAMES.index(n) for n in ("u", "w", "q", "theta", "altitude")]
    lat = [rcam.STATE_NAMES.index(n) for n in ("v", "p", "r", "phi", "psi")]
    e1, e2 = rcam.STATE_NAMES.index("eng1"), rcam.STATE_NAMES.index("eng2")
    a = np.asarray(model.A)
    assert np.abs(a[np.ix_(lat, lon)]).max() < 1e-9
    assert np.abs(a[np.ix_(lon, lat)]).max() < 1e-9
    # the engines' common mode is longitudinal; their difference yaws the aircraft
    np.testing.assert_allclose(a[lat, e1], -a[lat, e2], atol=1e-12)
    np.testing.assert_allclose(a[lon, e1], a[lon, e2], atol=1e-12)
    assert a[rcam.R, e1] > 1e-3  # more thrust on the left engine yaws right


def test_modes_at_80_m_s_are_in_sensible_ranges(model):
    m = lin.modes(model)
    assert set(m) == {"short_period", "phugoid", "roll", "dutch_roll", "spiral"}
    # roll subsidence: close to the roll damping L_p = q S cbar Clp (cbar / V) / Ixx alone
    qbar, s, cbar, ixx = 0.5 * 1.225 * 80.0**2, 260.0, 6.6, 120e3 * 40.07
    l_p = qbar * s * cbar * (-11.0) * (cbar / 80.0) / ixx
    assert m["roll"]["eigenvalue"].real == pytest.approx(l_p, rel=0.25)
    # phugoid: Lanchester's sqrt(2) g / V, lightly damped
    assert m["phugoid"]["wn"] == pytest.approx(np.sqrt(2) * G / 80.0, rel=0.3)
    assert 0.0 < m["phugoid"]["zeta"] < 0.2
    # short period: a stable, well-damped pitch oscillation of a transport (MIL-F-8785C Level 1 zeta 0.35-1.3)
    assert 0.8 < m["short_period"]["wn"] < 3.0
    assert 0.35 < m["short_period"]["zeta"] < 1.3
    assert m["short_period"]["wn"] > 5 * m["phugoid"]["wn"]
    # Dutch roll near sqrt(N_beta) = sqrt(q S cbar Cn_beta / Izz), damped
    izz = 120e3 * 99.92
    n_beta = qbar * s * cbar * 1.0 * (1 - np.deg2rad(2.21) / np.deg2rad(15.0)) / izz
    assert m["dutch_roll"]["wn"] == pytest.approx(np.sqrt(n_beta), rel=0.3)
    assert 0.05 < m["dutch_roll"]["zeta"] < 0.6
    # spiral: slow, far slower than the roll
    assert abs(m["spiral"]["eigenvalue"]) < 0.3
    assert abs(m["spiral"]["eigenvalue"]) < abs(m["roll"]["eigenvalue"]) / 5


def test_reductions_are_the_blocks_of_the_full_model(model):
    lo, la = lin.longitudinal(model), lin.lateral(model)
    assert list(lo.state_labels) == list(lin.LONGITUDINAL[0]) and list(la.input_labels) == list(lin.LATERAL[1])
    si = [rcam.STATE_NAMES.index(n) for n in lin.LATERAL[0]]
    ui = [lin.INPUT_NAMES.index(n) for n in lin.LATERAL[1]]
    np.testing.assert_array_equal(la.A, np.asarray(model.A)[np.ix_(si, si)])
    np.testing.assert_array_equal(la.B, np.asarray(model.B)[np.ix_(si, ui)])
    # the reduced eigenvalues are the full model's
    full = np.sort_complex(np.linalg.eigvals(model.A))
    for e in np.linalg.eigvals(la.A):
        assert np.min(np.abs(full - e)) < 1e-9
    with pytest.raises(Exception, match="no state named"):
        lin.reduce(model, ["u", "nope"], ["elevator"], ["u"])


def test_batch_linearisation_equals_one_point_at_a_time():
    c = RcamConstants().at(mass=np.array([105e3, 140e3]), xcg=np.array([0.2, 0.3]))
    r = trim_batch(c, [75.0, 105.0], [200.0, 2800.0])
    batch = lin.linearise_batch(r)
    for i in range(2):
        one = lin.linearise(r, i)
        np.testing.assert_allclose(batch.A[i], one.A, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(batch.B[i], one.B, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("suffix", [".npz", ".mat"])
def test_export_round_trip(tmp_path, model, suffix):
    path = tmp_path / f"plant{suffix}"
    lin.save(model, path, metadata={"tas": 80.0})
    back = lin.load(path)
    np.testing.assert_array_equal(back.A, model.A)
    np.testing.assert_array_equal(back.D, model.D)
    assert list(back.state_labels) == list(model.state_labels)
    assert list(back.output_labels) == list(model.output_labels)
    if suffix == ".mat":
        m = scipy.io.loadmat(path)
        assert m["A"].shape == (14, 14) and float(m["tas"].squeeze()) == 80.0


def test_cli_writes_a_reduced_model(tmp_path, capsys):
    out = tmp_path / "lat.mat"
    assert main(["linearise", "--tas", "80", "--altitude", "0", "--reduce", "lateral", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "dutch_roll" in text and "5 states" in text
    assert "short_period" not in text and "phugoid" not in text  # the lateral model's modes only
    back = lin.load(out)
    assert list(back.state_labels) == list(lin.LATERAL[0])
    assert main(["linearise", "--tas", "80", "--altitude", "0", "-o", str(tmp_path / "x.txt")]) == 2


def test_heading_does_not_change_the_model_even_across_the_track_wrap(model):
    south = lin.linearise(trim(RcamConstants(), 80.0, 0.0, heading=np.pi))
    np.testing.assert_allclose(south.C, model.C, atol=1e-8)  # the track row too, at +-pi
    keep = [rcam.STATE_NAMES.index(n) for n in rcam.STATE_NAMES if n not in ("north", "east")]
    np.testing.assert_allclose(np.asarray(south.A)[np.ix_(keep, keep)], np.asarray(model.A)[np.ix_(keep, keep)],
                               atol=1e-12)
