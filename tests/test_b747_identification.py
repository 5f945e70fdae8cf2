"""Least-squares identification (fes.analysis.identification) and ``fes identify``.

The batch and sequential estimates are checked against numpy's own least squares on synthetic regressions,
the rank deficiency of closed-loop data against its cause (inputs a static function of the states), and the
B747 flight against the reference model of REFERENCE.md section 3.
"""

import json

import numpy as np
import pytest
from scipy import signal

from fes.analysis import identification as ident
from fes.cli import main

A_REF = np.array([[-0.00687, 0.01394, 0, -9.81], [-0.09050, -0.31491, 235.89279, 0],
                  [0.00039, -0.00336, -0.42817, 0], [0, 0, 1, 0]])
B_REF = np.array([[-5.7e-5, 2.943], [-5.44, 0], [-1.158, 0], [0, 0]])


def _regression(n_runs=3, N=400, p=5, q=3, noise=0.01, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.standard_normal((n_runs, N, p)) * np.array([1e-3, 1.0, 1e2, 0.3, 5.0])[:p]  # very different scales
    theta = rng.standard_normal((n_runs, p, q))
    Y = X @ theta + noise * rng.standard_normal((n_runs, N, q))
    return X, Y, theta


def test_batch_least_squares_is_numpys_lstsq_run_by_run():
    X, Y, _ = _regression()
    fit = ident.least_squares(X, Y)
    for r in range(X.shape[0]):
        want, *_ = np.linalg.lstsq(X[r], Y[r], rcond=None)
        np.testing.assert_allclose(fit.theta[r], want, rtol=1e-9, atol=1e-12)
        resid = Y[r] - X[r] @ want
        np.testing.assert_allclose(fit.residual_rms[r], np.sqrt(np.mean(resid**2, axis=0)), rtol=1e-9)
        Xs = X[r] / np.linalg.norm(X[r], axis=0)
        assert fit.condition[r] == pytest.approx(np.linalg.cond(Xs), rel=1e-9)
    assert np.all(fit.rank == X.shape[2])


def test_static_state_feedback_makes_the_regression_rank_deficient_until_an_excitation_is_added():
    rng = np.random.default_rng(1)
    N, n = 500, 4
    x = rng.standard_normal((1, N, n))
    K = rng.standard_normal((2, n))
    u_closed = x @ K.T  # inputs a linear function of the states: closed loop without excitation
    X = ident.state_space_regression(x, u_closed)
    fit = ident.least_squares(X, x)
    assert fit.rank[0] == n and np.isinf(fit.condition[0])
    assert np.isinf(ident.condition_number(X)[0])
    k = np.arange(N)
    excitation = 0.1 * np.stack([np.sign(np.sin(0.37 * k)), np.sign(np.sin(0.11 * k + 1.0))], axis=1)[None]
    Xe = ident.state_space_regression(x, u_closed + excitation)
    fit_e = ident.least_squares(Xe, x)
    assert fit_e.rank[0] == n + 2 and np.isfinite(fit_e.condition[0])


def test_no_data_at_all_is_rank_zero():
    fit = ident.least_squares(np.zeros((2, 50, 3)), np.zeros((2, 50, 1)))
    assert np.all(fit.rank == 0) and np.all(np.isinf(fit.condition)) and np.all(fit.theta == 0)


def test_sequential_least_squares_without_forgetting_ends_at_the_batch_estimate():
    X, Y, _ = _regression(n_runs=2, N=300)
    hist = ident.sequential_least_squares(X, Y)
    np.testing.assert_allclose(hist[:, -1], ident.least_squares(X, Y).theta, rtol=1e-8, atol=1e-10)
    # after k samples it is the batch estimate of the first k (the seed paper's equation 6)
    k = 40
    want = np.linalg.lstsq(X[1, :k], Y[1, :k], rcond=None)[0]
    np.testing.assert_allclose(hist[1, k - 1], want, rtol=1e-7, atol=1e-9)
    # undefined (NaN) until the data determine every parameter
    assert np.all(np.isnan(hist[:, : X.shape[2] - 1]))


def test_forgetting_is_exponentially_weighted_least_squares():
    X, Y, _ = _regression(n_runs=2, N=200, noise=0.3)
    lam = np.array([0.97, 0.9])
    rls = ident.RecursiveLeastSquares(2, X.shape[2], Y.shape[2], forgetting=lam)
    for k in range(X.shape[1]):
        rls.update(X[:, k], Y[:, k])
    for r in range(2):
        w = np.sqrt(lam[r] ** np.arange(X.shape[1] - 1, -1, -1))[:, None]
        want = np.linalg.lstsq(X[r] * w, Y[r] * w, rcond=None)[0]
        np.testing.assert_allclose(rls.theta[r], want, rtol=1e-7, atol=1e-9)


def test_a_prior_pulls_towards_its_estimate_and_inactive_runs_keep_theirs():
    X, Y, theta = _regression(n_runs=2, N=30, p=3, q=1)
    prior = np.zeros((3, 1))
    P0 = 1e-6  # a strong prior at zero
    rls = ident.RecursiveLeastSquares(2, 3, 1, initial=prior, covariance=P0)
    for k in range(X.shape[1]):
        rls.update(X[:, k], Y[:, k], active=np.array([True, k < 10]))
    # the ridge regression it solves: (X^T X + P0^-1 I) theta = X^T y
    for r, n in ((0, 30), (1, 10)):
        want = np.linalg.solve(X[r, :n].T @ X[r, :n] + np.eye(3) / P0, X[r, :n].T @ Y[r, :n])
        np.testing.assert_allclose(rls.theta[r], want, rtol=1e-8, atol=1e-14)
    # the regressor of 1e-3 carries too little information to move its parameter off the prior
    assert np.all(np.abs(rls.theta[:, 0]) < 1e-3 * np.abs(theta[:, 0]))


def test_runs_do_not_mix():
    X, Y, _ = _regression(n_runs=3, N=80)
    both = ident.sequential_least_squares(X, Y, forgetting=0.95)
    alone = ident.sequential_least_squares(X[1:2], Y[1:2], forgetting=0.95)
    np.testing.assert_allclose(both[1:2], alone, rtol=1e-12, atol=1e-14)


def test_lagged_is_the_exact_step_response_of_the_lag():
    dt, tau = 0.02, 0.1
    u = np.ones((1, 50, 2))
    y = ident.lagged(u, [tau, 0.0], dt)
    k = np.arange(50)
    np.testing.assert_allclose(y[0, :, 0], 1 - np.exp(-k * dt / tau), rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(y[0, :, 1], u[0, :, 1])
    # and scipy's discretisation of 1 / (tau s + 1) says the same
    Ad, Bd, Cd, Dd, _ = signal.cont2discrete(
        (np.array([[-1 / tau]]), np.array([[1 / tau]]), np.eye(1), np.zeros((1, 1))), dt, method="zoh")
    _, yd, _ = signal.dlsim((Ad, Bd, Cd, Dd, dt), np.ones(50))
    np.testing.assert_allclose(y[0, :, 0], yd[:, 0], rtol=1e-10, atol=1e-13)


def test_convergence_time():
    t = np.arange(6.0)
    est = np.array([[[5.0, 0.0], [2.0, 0.5], [1.02, 0.0], [0.995, 0.009], [1.001, 0.0], [1.0, 0.0]]])
    # the zero element is judged against the largest (1.0): |0.009| < 0.01, |0.5| is not
    assert ident.convergence_time(t, est)[0] == 3.0  # 1.02 is 2 % off
    assert ident.convergence_time(t, est, rtol=0.001)[0] == 4.0
    assert np.isnan(ident.convergence_time(t, est, reference=[2.0, 0.0])[0])


def _identify(capsys, *args):
    code = main(["identify", "b747", *args, "--json"])
    out = capsys.readouterr()
    assert code == 0, out.err
    return json.loads(out.out)


def test_fes_identify_ls_recovers_the_reference_model(capsys):
    r = _identify(capsys, "--method", "ls")
    A, B = np.array(r["A"]), np.array(r["B"])
    # the seed paper's claim: A to 5 decimals; B to 1e-6 relative (its zeros to 1e-9 absolute)
    np.testing.assert_array_equal(np.round(A, 5), A_REF)
    nz = B_REF != 0
    assert np.max(np.abs(B[nz] - B_REF[nz]) / np.abs(B_REF[nz])) < 1e-6
    assert np.max(np.abs(B[~nz])) < 1e-9
    assert r["rank"] == 6 and 1 < r["condition_number"] < 100
    assert r["states"] == ["u", "w", "q", "theta"] and r["inputs"] == ["elevator", "throttle"]


def test_fes_identify_sls_converges_within_10_s_of_data(capsys, tmp_path):
    out = tmp_path / "sls.h5"
    r = _identify(capsys, "--method", "sls", "-o", str(out))
    assert r["converged_after"] is not None and r["converged_after"] <= 10.0
    np.testing.assert_array_equal(np.round(np.array(r["A"]), 5), A_REF)
    from fes.graph.io import read_simulation

    f = read_simulation(out)
    assert "sls.A11" in f.signal_names and "sls.B32" in f.signal_names
    a11 = f.signal("sls.A11")[0]
    assert a11[-1] == pytest.approx(-0.00687, abs=1e-7)
    assert np.all(np.isnan(a11[:50]))  # no estimate before the first second of excitation


def test_a_flight_without_excitation_holds_its_trim_and_tells_nothing(capsys, tmp_path):
    (tmp_path / "flat.xml").write_text("""<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <table name="t">
    <record id="t_flat" type="scenario">
      <parameter name="duration" value="20" unit="s"/>
      <link role="extends" to="b747_fault_free"/>
      <link role="member" to="b747_no_excitation"/>
      <link port="b747_elevator_command.in2" to="b747_no_excitation.y"/>
      <link port="b747_throttle_command.in2" to="b747_no_excitation.y"/>
    </record>
  </table>
</fesdb>""")
    from fes.db import shipped_database_dir

    r = _identify(capsys, "--db", str(shipped_database_dir()), "--db", str(tmp_path), "--scenario", "t_flat")
    assert r["rank"] == 0 and r["condition_number"] == float("inf")


@pytest.mark.parametrize("args, message", [
    (["identify", "nothing_here"], "no record 'nothing_here'"),
    (["identify", "act_b747_elevator"], "no identification case links to 'act_b747_elevator'"),
    (["identify", "b747", "--method", "ls", "-o", "x.h5"], "--output writes the estimates' histories"),
    (["identify", "b747", "--method", "sls", "--forgetting", "1.5"], "--forgetting must be in (0, 1]"),
])
def test_bad_input_is_a_message_and_exit_code_2(capsys, args, message):
    assert main(args) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
