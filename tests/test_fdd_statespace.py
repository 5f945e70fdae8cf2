"""State-space designs from .npz, MATLAB v5 and v7.3 files, against python-control's response of the same filter."""

import control
import numpy as np
import pytest
import scipy.io

from fdd_support import CATALOGUE, FIXTURE, fixture_db, run_scenario, write_mat73
from fes.errors import AssemblyError, UsageError
from fes.fdd import StateSpaceFilter, load_statespace, save_statespace

TS = 0.02
# A continuous residual filter with two inputs (the bus signals cmd.y and act.y) and two outputs.
A = np.array([[-2.0, 1.0], [0.0, -5.0]])
B = np.array([[1.0, 0.0], [0.5, 2.0]])
C = np.array([[1.0, 0.0], [0.3, 1.0]])
D = np.array([[0.0, 0.1], [0.0, 0.0]])
INPUTS = ["cmd.y", "act.y"]


def write(fmt, path, sys, inputs=INPUTS, ts=0.0):
    if fmt == "npz":
        return save_statespace(path.with_suffix(".npz"), A=sys.A, B=sys.B, C=sys.C, D=sys.D, dt=ts, inputs=inputs)
    if fmt == "mat5":
        p = path.with_suffix(".mat")
        cell = np.empty((1, len(inputs)), dtype=object)
        cell[0, :] = inputs
        scipy.io.savemat(p, {"A": sys.A, "B": sys.B, "C": sys.C, "D": sys.D, "Ts": ts, "inputs": cell})
        return p
    return write_mat73(path.with_suffix(".mat"), A=sys.A, B=sys.B, C=sys.C, D=sys.D, Ts=ts, inputs=list(inputs))


def record_file(tmp_path, filter_path, **params):
    """A database file with a fdd.statespace record for ``filter_path``."""
    units = {"sample_time": "s", "confirmation_time": "s", "time_constant": "s"}
    extra = "\n".join(f'      <parameter name="{k}" value="{v}"' + (f' unit="{units[k]}"' if k in units else "") + "/>"
                      for k, v in params.items())
    text = f"""<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <table name="filters">
    <record id="f_test" type="fdd.statespace">
      <parameter name="file" value="{filter_path.name}"/>
{extra}
      <link role="bus" to="bus_fixture"/>
    </record>
  </table>
</fesdb>
"""
    p = tmp_path / "filters.xml"
    p.write_text(text)
    return p


def simulate(tmp_path, filter_path, duration=3.0, **params):
    params.setdefault("threshold", "1")
    db = fixture_db(record_file(tmp_path, filter_path, **params))
    _, graph, seen = run_scenario(db, ["f_test"], duration=duration,
                                  observe=["f_test.residuals", "cmd.y", "act.y"])
    return graph.blocks["f_test"], seen


@pytest.mark.parametrize("fmt", ["npz", "mat5", "mat73"])
def test_continuous_filter_matches_python_control(tmp_path, fmt):
    sys_c = control.ss(A, B, C, D)
    path = write(fmt, tmp_path / "filter", sys_c)
    loaded = load_statespace(path)
    assert loaded.continuous and loaded.inputs == INPUTS
    np.testing.assert_array_equal(loaded.B, B)  # MATLAB's column-major storage undone
    blk, seen = simulate(tmp_path, path, sample_time="0.02", initial="zero")
    assert blk.sample_time == TS and blk.cost() == {"states": 2, "inputs": 2, "outputs": 3}
    # zoh from its definition: the exponential of [[A, B], [0, 0]] Ts holds Ad and Bd
    from scipy.linalg import expm

    M = expm(np.block([[A, B], [np.zeros((2, 4))]]) * TS)
    np.testing.assert_allclose(blk.design.filter.A, M[:2, :2], rtol=1e-13)
    np.testing.assert_allclose(blk.design.filter.B, M[:2, 2:], rtol=1e-13)
    # python-control: the zoh discretisation, driven by the bus signals at the samples
    sys_d = control.c2d(sys_c, TS, "zoh")
    u = np.stack([seen["cmd.y"][0, ::2], seen["act.y"][0, ::2]])
    t = np.arange(u.shape[1]) * TS
    ref = control.forced_response(sys_d, t, u, X0=np.zeros(2)).outputs
    np.testing.assert_allclose(seen["f_test.residuals"][0, ::2].T, ref, rtol=1e-10, atol=1e-13)


def test_steady_initial_state_starts_at_the_dc_response(tmp_path):
    sys_c = control.ss(A, B, C, D)
    path = write("npz", tmp_path / "filter", sys_c)
    _, seen = simulate(tmp_path, path, duration=0.5, sample_time="0.02")
    u0 = np.array([seen["cmd.y"][0, 0], seen["act.y"][0, 0]])
    dc = control.dcgain(control.c2d(sys_c, TS, "zoh"))
    np.testing.assert_allclose(seen["f_test.residuals"][0, 0], dc @ u0, rtol=1e-12)


@pytest.mark.parametrize("method, control_method", [("tustin", "bilinear"), ("foh", "foh")])
def test_other_discretisations(tmp_path, method, control_method):
    sys_c = control.ss(A, B, C, D)
    path = write("npz", tmp_path / "filter", sys_c)
    _, seen = simulate(tmp_path, path, duration=1.0, sample_time="0.02", initial="zero", discretisation=method)
    sys_d = control.c2d(sys_c, TS, control_method)
    u = np.stack([seen["cmd.y"][0, ::2], seen["act.y"][0, ::2]])
    ref = control.forced_response(sys_d, np.arange(u.shape[1]) * TS, u, X0=np.zeros(sys_d.nstates)).outputs
    # foh adds a state-input coupling python-control keeps in D; the outputs agree
    np.testing.assert_allclose(seen["f_test.residuals"][0, ::2].T, ref, rtol=1e-9, atol=1e-12)


def test_discrete_filter_runs_at_its_own_sample_time(tmp_path):
    sys_d = control.c2d(control.ss(A, B, C, D), 0.04, "zoh")
    path = write("mat73", tmp_path / "filter", sys_d, ts=0.04)
    blk, seen = simulate(tmp_path, path, initial="zero")
    assert blk.sample_time == 0.04  # from the file
    u = np.stack([seen["cmd.y"][0, ::4], seen["act.y"][0, ::4]])
    ref = control.forced_response(sys_d, np.arange(u.shape[1]) * 0.04, u, X0=np.zeros(2)).outputs
    np.testing.assert_allclose(seen["f_test.residuals"][0, ::4].T, ref, rtol=1e-10, atol=1e-13)


def test_fixture_record_alarms_on_the_tracking_residual():
    db = fixture_db()
    _, graph, seen = run_scenario(db, ["d_ss"], observe=["d_ss.residuals", "d_ss.alarms"])
    blk = graph.blocks["d_ss"]
    assert blk.alarm_names == ["jam.act"] and blk.residual_names == ["tracking_error"]
    r, a = seen["d_ss.residuals"][0, ::2, 0], seen["d_ss.alarms"][0, ::2, 0]
    # latched, 3 samples (0.06 s) over 0.02: the first sample k with r[k-3..k] > 0.02
    over = np.abs(r) > 0.02
    first = next(k for k in range(3, len(r)) if over[k - 3:k + 1].all())
    assert np.argmax(a) == first and a[first:].all()


def test_python_control_statespace_round_trip(tmp_path):
    sys = control.ss(A, B, C, D, 0.01)
    p = save_statespace(tmp_path / "f.npz", sys, inputs=INPUTS, residuals=["ra", "rb"])
    f = load_statespace(p)
    assert f.dt == 0.01 and f.residuals == ["ra", "rb"]
    np.testing.assert_array_equal(f.A, sys.A)
    unspecified = load_statespace(save_statespace(tmp_path / "g.npz", control.ss(A, B, C, D, True)))
    assert unspecified.dt is None


@pytest.mark.parametrize("content, message", [
    ({"A": np.eye(2), "B": np.ones((2, 1))}, "missing matrices C"),
    ({"A": np.eye(2), "B": np.ones((3, 1)), "C": np.ones((1, 2))}, "B is 3 x 1, expected 2 x 1"),
    ({"A": np.ones((2, 3)), "B": np.ones((2, 1)), "C": np.ones((1, 2))}, "A is 2 x 3, expected square"),
    ({"A": [[np.nan]], "B": [[1.0]], "C": [[1.0]]}, "A has NaN or Inf"),
    ({"A": [[1.0]], "B": [[1.0]], "C": [[1.0]], "Ts": [1.0, 2.0]}, "Ts must be one number"),
    ({"A": [["a"]], "B": [[1.0]], "C": [[1.0]]}, "A must be a matrix of numbers, got text"),
])
def test_bad_filter_files_get_a_clear_error(tmp_path, content, message):
    p = tmp_path / "bad.npz"
    np.savez(p, **content)
    with pytest.raises(UsageError, match=message):
        load_statespace(p)


def test_unreadable_files(tmp_path):
    (tmp_path / "x.mat").write_bytes(b"not a mat file at all")
    with pytest.raises(UsageError, match=r"x.mat: not a MATLAB .mat file \(v5/v7 or v7.3") as err:
        load_statespace(tmp_path / "x.mat")
    assert "Error" not in str(err.value)  # (no exception's name leaked from the reader)
    with pytest.raises(UsageError, match="no such state-space file"):
        load_statespace(tmp_path / "missing.npz")
    (tmp_path / "f.txt").write_text("A")
    with pytest.raises(UsageError, match="is .npz or .mat"):
        load_statespace(tmp_path / "f.txt")
    (tmp_path / "t.npz").write_text("A = [1]")  # numpy would read it as a pickle, and advise allowing those
    with pytest.raises(UsageError, match=r"not a .npz file \(a zip of .npy arrays"):
        load_statespace(tmp_path / "t.npz")


def test_validate_reads_each_filter_file_and_names_the_record(tmp_path):
    """fes validate finds a missing or malformed filter file, or a record that does not fit its filter, at the
    record, before anything flies; a record that fits passes."""
    from fes.fdd.statespace import record_problems

    good = write("npz", tmp_path / "good", control.c2d(control.ss(A, B, C, D), 0.02), ts=0.02)
    assert record_problems(fixture_db(record_file(tmp_path, good, threshold="1"))) == []
    bad = tmp_path / "bad.npz"
    bad.write_text("A = [1]")
    problems = record_problems(fixture_db(record_file(tmp_path, bad, threshold="1")))
    assert [p.location.line for p in problems] == [4]
    assert "design record 'f_test'" in problems[0].message and "not a .npz file" in problems[0].message
    gone = record_problems(fixture_db(record_file(tmp_path, tmp_path / "gone.npz", threshold="1")))
    assert "gone.npz: no such state-space file" in gone[0].message
    slower = record_problems(fixture_db(record_file(tmp_path, good, threshold="1", sample_time="0.04")))
    assert "the filter is discrete at 0.02 s, the design samples at 0.04 s" in slower[0].message


def test_record_problems_are_reported_at_assembly(tmp_path):
    sys_c = control.ss(A, B, C, D)
    path = write("npz", tmp_path / "filter", sys_c)
    with pytest.raises(AssemblyError, match="continuous: give the design's sample_time"):
        simulate(tmp_path, path)
    disc = write("npz", tmp_path / "disc", control.c2d(sys_c, 0.04), ts=0.04)
    with pytest.raises(AssemblyError, match="discrete at 0.04 s, the design samples at 0.02 s"):
        simulate(tmp_path, disc, sample_time="0.02")
    with pytest.raises(AssemblyError, match="2 inputs but 1 input signal names"):
        simulate(tmp_path, path, sample_time="0.02", inputs="cmd.y")
    with pytest.raises(AssemblyError, match="marks unreadable"):
        simulate(tmp_path, path, sample_time="0.02", inputs="cmd.y hidden.y")
    integ = write("npz", tmp_path / "integ", control.ss([[0.0]], [[1.0, 0.0]], [[1.0]], [[0.0, 0.0]]))
    with pytest.raises(AssemblyError, match="I - A is singular"):
        simulate(tmp_path, integ, sample_time="0.02")
    with pytest.raises(AssemblyError, match="1 residual_units for 2 residuals: give one per residual, or none"):
        simulate(tmp_path, path, sample_time="0.02", residual_units="deg")


def test_a_filter_record_names_the_units_its_residuals_are_shown_in(tmp_path):
    path = write("npz", tmp_path / "filter", control.ss(A, B, C, D))
    blk, _ = simulate(tmp_path, path, duration=0.1, sample_time="0.02", residual_units="deg deg/s")
    assert blk.residual_units == ["deg", "deg/s"]
    blk, _ = simulate(tmp_path, path, duration=0.1, sample_time="0.02")
    assert blk.residual_units == []  # none given: the report shows the residuals as computed


def test_filter_checks_its_own_dimensions():
    with pytest.raises(UsageError, match="C is 1 x 3, expected 1 x 2"):
        StateSpaceFilter(np.eye(2), np.ones((2, 1)), np.ones((1, 3)), np.zeros((1, 1)))
    static = StateSpaceFilter([], [], [], [[1.0, -1.0]], dt=0.01, inputs=INPUTS)
    assert static.n_states == 0 and static.n_inputs == 2 and static.residuals == ["r1"]


def _cusum(r, drift, h):
    g_plus = g_minus = 0.0
    out = []
    for x in r:
        g_plus, g_minus = max(0.0, g_plus + x - drift), max(0.0, g_minus - x - drift)
        out.append(g_plus > h or g_minus > h)
    return np.array(out)


@pytest.mark.parametrize("evaluation", ["cusum", "adaptive"])
def test_cusum_and_adaptive_evaluation_of_a_filter(tmp_path, evaluation):
    sys_c = control.ss(A, B, C, D)
    path = write("npz", tmp_path / "filter", sys_c)
    thresholds = (0.3, 0.2) if evaluation == "cusum" else (0.05, 0.1)
    params = dict(sample_time="0.02", initial="zero", evaluation=evaluation,
                  threshold=" ".join(map(str, thresholds)), alarm_classes="jam.act oscillation.act")
    if evaluation == "cusum":
        params["drift"] = "0.05 0.05"
    else:
        params.update(activity="cmd.y", gain="0.2 0.2", time_constant="0.3")
    db = fixture_db(record_file(tmp_path, path, **params))
    _, graph, seen = run_scenario(db, ["f_test"], duration=3.0, observe=["f_test.residuals", "f_test.alarms",
                                                                         "f_test.thresholds", "cmd.y"])
    assert graph.blocks["f_test"].alarm_names == ["jam.act", "oscillation.act"]
    r, alarms = seen["f_test.residuals"][0, ::2], seen["f_test.alarms"][0, ::2]
    applied = seen["f_test.thresholds"][0, ::2]
    for j, h in enumerate(thresholds):
        if evaluation == "cusum":
            expected = _cusum(r[:, j], 0.05, h)
            assert np.isnan(applied[:, j]).all()  # (its threshold bounds the statistic, which it does not output)
        else:  # threshold + gain * (exact first-order low-pass of |cmd|, from |cmd_0|)
            cmd = np.abs(seen["cmd.y"][0, ::2])
            level = np.empty_like(cmd)
            a = 1 - np.exp(-0.02 / 0.3)
            level[0] = cmd[0]
            for k in range(1, len(cmd)):
                level[k] = level[k - 1] + a * (cmd[k] - level[k - 1])
            expected = np.abs(r[:, j]) > h + 0.2 * level
            np.testing.assert_allclose(applied[:, j], h + 0.2 * level, rtol=1e-12)  # what the block outputs
        assert expected.any() and not expected.all()
        np.testing.assert_array_equal(alarms[:, j], expected)


def test_a_worker_without_the_filter_file_reads_the_driver_s_copy(tmp_path, monkeypatch):
    """A Dask worker elsewhere: the record names the driver's file, which this machine does not have."""
    from fes import files

    path = write("npz", tmp_path / "filter", control.ss(A, B, C, D))
    own = tmp_path / "tmp"
    own.mkdir()
    monkeypatch.setattr(files.tempfile, "gettempdir", lambda: str(own))
    monkeypatch.setattr(files, "_COPIES", {})
    sent = {str(path.resolve()): path.read_bytes()}
    path.unlink()
    with pytest.raises(AssemblyError, match="no such state-space file"):
        simulate(tmp_path, path, duration=0.1, sample_time="0.02")
    files.install(sent)
    blk, _ = simulate(tmp_path, path, duration=0.1, sample_time="0.02")
    np.testing.assert_allclose(blk.design.filter.C, C)


def test_check_design_fails_a_filter_whose_residuals_grow_without_bound(tmp_path, capsys):
    """A = 1.5 I (discrete): every residual diverges whatever the inputs; a stable filter passes the check."""
    from fes.cli import main

    unstable = write("npz", tmp_path / "unstable", control.ss(1.5 * np.eye(2), B, C, D, 0.02), ts=0.02)
    db = record_file(tmp_path, unstable, threshold="1")
    code = main(["check-design", "f_test", "--db", str(CATALOGUE), "--db", str(FIXTURE), "--db", str(db)])
    out = capsys.readouterr().out
    assert code == 1 and "FAIL  filter stability" in out and "largest eigenvalue is 1.5 in modulus" in out
    stable = write("npz", tmp_path / "stable", control.c2d(control.ss(A, B, C, D), 0.02), ts=0.02)
    db = record_file(tmp_path, stable, threshold="1")
    assert main(["check-design", "f_test", "--db", str(CATALOGUE), "--db", str(FIXTURE), "--db", str(db)]) == 0
    assert "PASS  filter stability" in capsys.readouterr().out


def test_a_text_file_named_mat_is_no_matlab_file_to_fes_designs_linear(tmp_path, capsys):
    """A text file with a .mat name: not a MATLAB .mat file, said plainly (no IndexError from the reader), exit 2."""
    from fes.cli import main

    garbage = tmp_path / "garbage.mat"
    garbage.write_text("this is not a mat file\n")
    assert main(["designs", "linear", str(garbage)]) == 2
    err = capsys.readouterr().err
    assert f"{garbage}: not a MATLAB .mat file (v5/v7 or v7.3" in err, err
    assert "IndexError" not in err and "index out of range" not in err


@pytest.mark.parametrize("fmt", ["npz", "mat5"])
def test_a_wrong_shape_blames_the_matrix_the_rest_of_the_file_disagrees_with(tmp_path, fmt):
    """B of 9 columns, D 1 x 10 and 10 input names: B is the odd one out, not D."""
    names = [f"s{i}.y" for i in range(10)]
    content = {"A": -np.eye(2), "B": np.ones((2, 9)), "C": np.ones((1, 2)), "D": np.zeros((1, 10)), "Ts": 0.0}
    if fmt == "npz":
        p = tmp_path / "f.npz"
        np.savez(p, **content, inputs=np.asarray(names))
    else:
        p = tmp_path / "f.mat"
        cell = np.empty((1, 10), dtype=object)
        cell[0, :] = names
        scipy.io.savemat(p, {**content, "inputs": cell})
    with pytest.raises(UsageError) as err:
        load_statespace(p)
    assert str(err.value) == f"{p}: B has 9 columns for 10 inputs"
    # C the odd one out among C, D and the residual names
    np.savez(p := tmp_path / "c.npz", A=-np.eye(2), B=np.ones((2, 3)), C=np.ones((2, 2)), D=np.zeros((1, 3)),
             residuals=np.asarray(["r"]))
    with pytest.raises(UsageError, match=r"c.npz: C has 2 rows for 1 residuals\Z"):
        load_statespace(p)


def test_save_statespace_refuses_names_and_shapes_that_do_not_fit(tmp_path):
    """Three input names for a filter of ten inputs: refused at save time, and nothing is written."""
    sys10 = control.ss(-np.eye(2), np.ones((2, 10)), np.ones((1, 2)), np.zeros((1, 10)))
    out = tmp_path / "x.npz"
    with pytest.raises(UsageError, match=r"3 input names for the filter's 10 inputs \(the columns of B\); give "
                                         r"one name each"):
        save_statespace(out, sys10, inputs=["a.y", "b.y", "c.y"])
    with pytest.raises(UsageError, match=r"2 residual names for the filter's 1 residuals"):
        save_statespace(out, sys10, inputs=[f"s{i}.y" for i in range(10)], residuals=["r1", "r2"])
    with pytest.raises(UsageError, match=r"B has 9 columns for 10 inputs"):
        save_statespace(out, A=-np.eye(2), B=np.ones((2, 9)), C=np.ones((1, 2)), D=np.zeros((1, 10)),
                        inputs=[f"s{i}.y" for i in range(10)])
    assert not out.exists()
    save_statespace(out, sys10, inputs=[f"s{i}.y" for i in range(10)])
    assert load_statespace(out).inputs == [f"s{i}.y" for i in range(10)]


def test_validate_refuses_a_threshold_with_a_unit_once_not_the_defaults_it_would_size(tmp_path, capsys):
    """``threshold value="3" unit="deg/s"``: the threshold is refused (a bare number in the residual's SI unit),
    and the defaults of gain and drift, which its count of values would have sized, say nothing more."""
    from fes.cli import main
    from fes.db import shipped_database_dir

    save_statespace(tmp_path / "f.npz", A=[[-1.0]], B=[[1.0]], C=[[1.0]], D=[[0.0]], dt=0.0,
                    inputs=["fcl.ail_li_cmd"])
    path = tmp_path / "unit.xml"
    path.write_text("""<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <table name="unit">
    <record id="ss_unit" type="fdd.statespace">
      <parameter name="file" value="f.npz"/>
      <parameter name="sample_time" value="0.02" unit="s"/>
      <parameter name="threshold" value="3" unit="deg/s"/>
    </record>
  </table>
</fesdb>
""")
    assert main(["validate", str(shipped_database_dir()), str(path)]) == 2
    err = capsys.readouterr().err
    assert (f"{path}:7:51: ss_unit.threshold: unit 'deg/s' measures angular rate, but 'threshold' of "
            "fdd.statespace is dimensionless") in err, err
    assert "cannot size the default" not in err and "fes validate: 1 problem\n" in err
