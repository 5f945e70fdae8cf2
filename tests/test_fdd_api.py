"""The design API in the engine: wiring from the bus, settings, refusals, failures kept to their own runs."""

import numpy as np
import pytest

from fdd_support import fixture_db, run_scenario
from fes.db.model import Link, Parameter, Record
from fes.errors import AssemblyError
from fes.fdd import Bus, BusSignal, Design, DesignBlock, Setting
from fes.fdd.api import declaration_problems
from fes.graph.assemble import assemble
from fes.graph.block import BlockContext, Params

import designs as D  # tests/data/fdd/designs.py


@pytest.fixture(scope="module")
def db():
    return fixture_db()


def lag_of_sine(t, tau, amp, w, bias):
    """act.y: the exact response of tau dy/dt = u - y, y(0) = 0, to u = bias + amp sin(w t)."""
    a = 1.0 / tau
    forced = amp * a * (a * np.sin(w * t) - w * np.cos(w * t)) / (a * a + w * w)
    y0_forced = amp * a * (-w) / (a * a + w * w)
    return bias * (1 - np.exp(-a * t)) + forced - y0_forced * np.exp(-a * t)


def test_design_reads_its_bus_signals_at_its_samples(db):
    res, graph, seen = run_scenario(db, ["d_default"], observe=["d_default.residuals", "cmd.y", "act.y"])
    blk = graph.blocks["d_default"]
    assert isinstance(blk, DesignBlock) and blk.held and blk.sample_time == 0.02
    assert blk.wiring() == {"in1": "cmd.y", "in2": "act.y"}
    assert (blk.design_name, blk.design_version, blk.residual_names, blk.alarm_names) == (
        "tracking_monitor", "1.2", ["tracking_error"], ["jam.act"])
    assert [(a.fault, a.target) for a in blk.alarm_classes] == [("jam", "act")]
    # Recompute the residual from the exact act.y and cmd.y at the design's samples (every 2nd base step).
    t = np.arange(0, 4.0 + 1e-9, 0.02)
    act = lag_of_sine(t, 0.15, 0.2, 2 * np.pi * 0.4, 0.05)
    cmd = 0.05 + 0.2 * np.sin(2 * np.pi * 0.4 * t)
    a = -np.expm1(-0.02 / 0.15)
    model, r = act[0], []
    for k in range(len(t)):
        model = act[0] if k == 0 else model + a * (cmd[k] - model)
        r.append(act[k] - model)
    got = seen["d_default.residuals"][0, ::2, 0]  # observed at every base step, held between samples
    np.testing.assert_allclose(got, r, atol=2e-6)  # RK4 at 10 ms on the lag: error of order 1e-7
    held = seen["d_default.residuals"][0, 1::2, 0]
    np.testing.assert_array_equal(held, seen["d_default.residuals"][0, 0:-1:2, 0])


def test_record_settings_override_the_designs_defaults_in_si(db):
    _, graph, _ = run_scenario(db, ["d_monitor", "d_default"], duration=0.1)
    mon, default = graph.blocks["d_monitor"].settings, graph.blocks["d_default"].settings
    assert mon["confirmation_time"].tolist() == [0.06]  # 60 ms in the record
    assert mon["threshold"].tolist() == [0.02]
    assert default["confirmation_time"].tolist() == [0.1] and default["threshold"].tolist() == [0.05]


def test_an_uncertain_setting_is_drawn_per_run(db):
    _, graph, _ = run_scenario(db, ["d_monitor"], n_runs=4, unit_points="random", seed=2, duration=0.02)
    thr = graph.blocks["d_monitor"].settings["threshold"]
    assert thr.shape == (4,) and len(set(thr.tolist())) == 4 and ((0.01 <= thr) & (thr <= 0.03)).all()


def test_undeclared_setting_is_refused_with_the_known_ones(db):
    rec = _record("bad_setting", "../designs.py:TrackingMonitor", threshhold=0.1)
    with pytest.raises(AssemblyError) as e:
        _assemble_with(db, rec)
    msg = str(e.value)
    assert "'threshhold'" in msg and "tracking_monitor" in msg and "threshold, confirmation_time" in msg


def test_a_setting_of_the_wrong_shape_is_refused(db):
    rec = _record("bad_shape", "../designs.py:TrackingMonitor", threshold=np.array([0.1, 0.2]))
    with pytest.raises(AssemblyError, match="'threshold' has shape"):
        _assemble_with(db, rec)


@pytest.mark.parametrize("record, signal, why", [
    ("d_hidden", "hidden.y", "marks unreadable"),
    ("d_missing", "nowhere.y", "which is not on bus 'bus_fixture'"),
])
def test_a_design_reading_an_unreadable_or_absent_signal_is_refused(db, record, signal, why):
    with pytest.raises(AssemblyError) as e:
        assemble(db, "sc_fixture", 1, extra_members=[record])
    msg = str(e.value)
    assert f"'{signal}'" in msg and why in msg and record in msg and "bus_fixture" in msg
    assert "fdd_fixture.xml" in msg  # where the design record is


def test_a_design_sees_only_its_declared_inputs():
    seen = {}

    class Spy(Design):
        name, version, sample_time = "spy", "1", 0.01
        inputs = ("a.y",)
        residuals, alarms = ("r",), ("any",)

        def reset(self, n_runs, settings, ctx):
            seen["ctx"] = set(vars(ctx))

        def step(self, t, u):
            seen["u"] = u.shape
            return u[:, :1], np.zeros((len(u), 1))

    from fes.graph import Engine, Graph
    from fes.graph.testing import make_block

    g = Graph(0.01)
    g.add(make_block("source.constant", "a", {"value": 1.0}, n_runs=2))
    g.add(make_block("source.constant", "secret", {"value": 7.0}, n_runs=2))
    ctx = BlockContext("spy", 2, 0.01, operating_point={"secret.y": np.array([7.0, 7.0])})
    blk = g.add(DesignBlock(Params(), ctx, Spy(), bus=Bus.from_signals("b", ["a.y", "secret.y"])))
    for port, src in blk.wiring().items():
        g.connect(src, f"spy.{port}")
    Engine(g).run(0.05)
    assert seen["u"] == (2, 1)
    assert seen["ctx"] == {"name", "n_runs", "sample_time", "seed", "run_indices", "initial_inputs", "noise",
                           "quiet"}


def test_a_raising_design_fails_its_own_runs_and_the_others_stand(db):
    members = ["d_default", "d_raises"]
    res, graph, seen = run_scenario(db, members, n_runs=3, unit_points="random", seed=4,
                                    observe=["d_default.residuals", "d_raises.residuals", "d_raises.failed",
                                             "act.y"])
    alone, _, seen_alone = run_scenario(db, ["d_default"], n_runs=3, unit_points="random", seed=4,
                                        observe=["d_default.residuals", "act.y"])
    # the good design and the aircraft are bit for bit what they are without the failing design
    np.testing.assert_array_equal(seen["d_default.residuals"], seen_alone["d_default.residuals"])
    np.testing.assert_array_equal(seen["act.y"], seen_alone["act.y"])
    bad = graph.blocks["d_raises"]
    assert [f.kind for f in bad.failures] == ["exception"] * 3
    assert all(f.time == pytest.approx(1.0) for f in bad.failures)
    assert "ZeroDivisionError: gain table ran out" in bad.failure_messages()[0]
    assert [f.run_index for f in bad.failures] == [0, 1, 2]
    k = 100  # t = 1.0 s at the 10 ms base step
    assert np.all(seen["d_raises.failed"][:, :k] == 0) and np.all(seen["d_raises.failed"][:, k:] == 1)
    assert np.isnan(seen["d_raises.residuals"][:, k:]).all() and np.isfinite(seen["d_raises.residuals"][:, :k]).all()


def _block(design, n=3, strict=False):
    bus = Bus.from_signals("b", ["cmd.y", "act.y"])
    return DesignBlock(Params(), BlockContext("d", n, 0.01, run_indices=np.arange(10, 10 + n)), design, bus=bus,
                       strict=strict)


def _feed(blk, t, values):
    return blk.output(t, None, {}, {"in1": values[:, 0], "in2": values[:, 1]})


def test_nan_fails_only_the_run_that_has_it():
    blk = _block(D.NaNInOneRun())
    blk.initial_discrete()
    u = np.tile([[0.1, 0.2]], (3, 1))
    for k in range(40):
        out = _feed(blk, k * 0.02, u)
    assert blk.failures[0] is None and blk.failures[1] is None
    f = blk.failures[2]
    assert (f.kind, f.run_index, f.time) == ("nonfinite", 12, pytest.approx(0.5))
    assert out["failed"].tolist() == [0.0, 0.0, 1.0]
    assert np.isfinite(out["residuals"][:2]).all() and np.isnan(out["residuals"][2]).all()
    assert out["alarms"][2].tolist() == [0.0]


def test_a_design_calling_sys_exit_fails_its_runs_and_the_process_goes_on():
    blk = _block(D.Exits())
    blk.initial_discrete()
    for k in range(10):
        out = _feed(blk, k * 0.02, np.ones((3, 2)))
    assert [f.kind for f in blk.failures] == ["exception"] * 3 and out["failed"].all()
    assert "step() raised SystemExit: 0" in blk.failures[0].message


@pytest.mark.parametrize("design, kind, text", [
    (D.WrongShape, "shape", "residuals has shape (3, 2), expected (3, 1)"),
    (D.WrongDtype, "dtype", "residuals has dtype complex128"),
    (D.AlarmNotBinary, "alarm_value", "alarms[0] is 0.5, expected 0 or 1"),
])
def test_bad_outputs_fail_the_runs_with_the_reason(design, kind, text):
    blk = _block(design())
    blk.initial_discrete()
    out = _feed(blk, 0.0, np.ones((3, 2)))
    assert [f.kind for f in blk.failures] == [kind] * 3
    assert text in blk.failures[0].message
    assert out["residuals"].shape == (3, 1) and np.isnan(out["residuals"]).all() and out["failed"].all()


def test_strict_mode_raises_at_the_first_failure():
    from fes.fdd import DesignError

    blk = _block(D.WrongShape(), strict=True)
    blk.initial_discrete()
    with pytest.raises(DesignError, match="residuals has shape"):
        _feed(blk, 0.0, np.ones((3, 2)))


def test_scalar_design_adapter_equals_the_batched_design():
    rng = np.random.default_rng(3)
    u = rng.normal(0, 0.1, (60, 4, 2))
    outs = []
    for design in (D.TrackingMonitor(), D.ScalarTrackingMonitor()):
        blk = _block(design, n=4)
        blk.initial_discrete()
        outs.append([_feed(blk, k * 0.02, u[k]) for k in range(60)])
    for a, b in zip(*outs):
        np.testing.assert_allclose(a["residuals"], b["residuals"], rtol=1e-14, atol=1e-15)
        np.testing.assert_array_equal(a["alarms"], b["alarms"])


def test_without_direct_feedthrough_outputs_lag_one_sample(db):
    rec = _record("d_feedback", "../designs.py:Feedback")
    direct = _record("d_direct", "../designs.py:TrackingMonitor")
    db2 = _with(db, rec, direct)
    _, graph, seen = run_scenario(db2, ["d_feedback", "d_direct"], duration=1.0,
                                  observe=["d_feedback.residuals", "d_direct.residuals"])
    assert graph.blocks["d_feedback"].feedthrough["alarms"] == () and graph.blocks["d_feedback"].closed_loop
    fb, dr = seen["d_feedback.residuals"][0, ::2, 0], seen["d_direct.residuals"][0, ::2, 0]
    assert fb[0] == 0.0
    np.testing.assert_array_equal(fb[1:], dr[:-1])


def test_estimates_port_cost_and_timing():
    blk = _block(D.WithEstimates())
    assert set(blk.outputs) == {"residuals", "alarms", "estimates", "failed"}
    assert blk.estimate_names == ["offset"]
    blk.initial_discrete()
    out = _feed(blk, 0.0, np.ones((3, 2)))
    np.testing.assert_array_equal(out["estimates"], 2 * out["residuals"])
    assert blk.cost() == {"states": 1, "inputs": 2, "outputs": 3}
    assert blk.timing()["steps"] == 1 and blk.timing()["seconds_per_step"] > 0
    assert "estimates" not in _block(D.TrackingMonitor()).outputs


def test_per_run_streams_do_not_depend_on_the_batch():
    u = np.tile([[0.1, 0.1]], (4, 1))
    big = _block(D.NoisyMonitor(), n=4)  # runs 10..13
    big.initial_discrete()
    r_big = [_feed(big, k * 0.02, u)["residuals"] for k in range(5)]
    one = DesignBlock(Params(), BlockContext("d", 1, 0.01, run_indices=np.array([12])), D.NoisyMonitor(),
                      bus=Bus.from_signals("b", ["cmd.y", "act.y"]))
    one.initial_discrete()
    r_one = [_feed(one, k * 0.02, u[:1])["residuals"] for k in range(5)]
    for a, b in zip(r_big, r_one):
        assert a[2, 0] == b[0, 0]


@pytest.mark.parametrize("declared, message", [
    ({"sample_time": "0.01"}, "sample_time must be a positive number of seconds, got '0.01'"),
    ({"sample_time": True}, "sample_time must be a positive number of seconds, got True"),
    ({"closed_loop": "no"}, "closed_loop must be True or False, got 'no'"),
    ({"direct_feedthrough": 1}, "direct_feedthrough must be True or False, got 1"),
    ({"settings": {"threshold": Setting("0.5", "deg")}}, "setting 'threshold' has default '0.5'; expected a number"),
    ({"settings": {"gains": Setting([1.0, "2"], "1")}}, "setting 'gains' has default [1.0, '2']"),
])
def test_declarations_of_the_wrong_type_are_refused(declared, message):
    """A value a design declares as text or a flag where a number is meant (or the reverse) is named, not read
    as what Python would make of it ("no" is true, "0.01" is no number)."""
    wrong = type("Wrong", (D.TrackingMonitor,), declared)
    assert not declaration_problems(D.TrackingMonitor())
    assert message in "\n".join(declaration_problems(wrong()))


def test_declaration_problems_name_what_is_wrong():
    problems = "\n".join(declaration_problems(D.NoInputs()))
    assert "declares no inputs" in problems and "sample_time must be a positive" in problems

    class Bad(Design):
        name, version = "bad name", ""
        inputs = ("not_a_signal", "a.y", "a.y")
        residuals = ("r",)
        alarms = ("jam.x.y",)
        settings = {"k": 3.0}

    from fes.fdd.api import api_compatible

    assert api_compatible("1.0") and api_compatible("1") and not api_compatible("2.0")
    assert not api_compatible("1.99") and not api_compatible("one")

    class Shouting(D.TrackingMonitor):
        evaluation = "CUSUM"

    assert "evaluation must be one of '', 'threshold', 'adaptive', 'cusum', got 'CUSUM'" in "\n".join(
        declaration_problems(Shouting()))

    class Future(D.TrackingMonitor):
        api_version = "2.0"

    assert "written for design API 2.0, this FES has 1.0" in "\n".join(declaration_problems(Future()))

    class Units(D.TrackingMonitor):
        residual_units = ("deg", "deg/s")

    class Unknown(D.TrackingMonitor):
        residual_units = ("degrees",)

    class Offset(D.TrackingMonitor):
        residual_units = ("degC",)

    class Text(D.TrackingMonitor):
        residual_units = "deg"

    assert declaration_problems(type("Shown", (D.TrackingMonitor,), {"residual_units": ("deg",)})()) == []
    for cls, expected in ((Units, "2 residual_units for 1 residuals: give one per residual, or none"),
                          (Unknown, "residual unit 'degrees' is not in the unit vocabulary"),
                          (Offset, "residual unit 'degC' has an offset from SI"),
                          (Text, "residual_units must be a tuple or list of unit symbols, got 'deg'")):
        assert expected in "\n".join(declaration_problems(cls())), cls.__name__

    text = "\n".join(declaration_problems(Bad()))
    for expected in ("name must be", "version must be", "'not_a_signal' is not a valid name (record.port)",
                     "inputs declared twice: a.y", "alarm class 'jam.x.y'", "setting 'k' must be a Setting"):
        assert expected in text, expected


def test_setting_defaults_in_units_reach_the_design_in_si():
    s = Setting(0.5, "deg")
    assert s.si == pytest.approx(np.deg2rad(0.5)) and s.dimension == "angle" and not s.required
    assert Setting(None, "rad", shape=(3,)).required and Setting(None, "rad", shape=(3,)).shape == (3,)


def test_setting_bounds_are_in_its_unit_and_refuse_what_is_not_finite():
    time = Setting(0.2, "s", minimum=0)
    assert time.bounds == ">= 0 s" and time.check(0.0) is None and time.check(np.zeros((4,))) is None
    assert time.check(-1.0) == "must be >= 0 s, got -1 s"
    assert time.check(-0.06, "ms") == "must be >= 0 s, got -60 ms"
    assert time.check(np.nan) == "must be a finite number >= 0 s, got nan"
    assert Setting(1.0, "s", positive=True).check(0.0) == "must be > 0 s, got 0 s"
    forgetting = Setting(0.99, positive=True, maximum=1)
    assert forgetting.bounds == "in (0, 1]" and forgetting.check(1.0) is None
    assert forgetting.check(2.0) == "must be in (0, 1], got 2"
    assert Setting(0.0, "1").check(np.inf) == "must be a finite number, got inf"  # unbounded, still finite
    thresholds = Setting([0.5, 0.5, 0.5], "deg", minimum=0)  # every element, shown in the setting's unit
    per_run = np.deg2rad([[0.1, 0.2, 0.3], [0.1, -0.2, 0.3]])
    assert thresholds.check(per_run) == "must be >= 0 deg, got -0.2 deg (element 1)"
    assert Setting(1.0, "deg", minimum=-25, maximum=25).check(np.deg2rad(25.0)) is None  # as given in deg


def test_declared_bounds_are_checked_with_the_declarations():
    def problems(**settings):
        return "\n".join(declaration_problems(type("Bounded", (D.TrackingMonitor,), {"settings": settings})()))

    assert problems(window=Setting(-1.0, "s", minimum=0)).endswith(
        "setting 'window': its default must be >= 0 s, got -1 s")
    assert "minimum (1) must not exceed maximum (0)" in problems(k=Setting(None, minimum=1, maximum=0))
    assert not problems(k=Setting(2.0, minimum=2, maximum=2))  # (inclusive: a fixed value)
    assert "positive, yet its maximum is 0" in problems(k=Setting(None, positive=True, maximum=0))
    assert "minimum must be a finite number in s or None, got '0'" in problems(k=Setting(1.0, "s", minimum="0"))


def test_a_record_setting_out_of_bounds_is_refused_at_assembly_with_the_run_that_drew_it(db):
    rec = _record("negative", "../designs.py:TrackingMonitor", confirmation_time=-0.5)
    with pytest.raises(AssemblyError) as e:
        _assemble_with(db, rec)
    msg = str(e.value)
    assert "fdd_fixture.xml:1:1" in msg and "design record 'negative': setting 'confirmation_time' of design " \
        "'tracking_monitor' must be >= 0 s, got -0.5 s" in msg and "in run" not in msg
    # a threshold drawn per run: the run (its index in the campaign) that drew one out of bounds
    ctx = BlockContext("drawn", 4, 0.01, run_indices=np.array([7, 8, 9, 10]))
    params = Params({"threshold": np.array([0.1, 0.2, -0.1, 0.3])})
    with pytest.raises(AssemblyError, match=r"setting 'threshold' of design 'tracking_monitor' must be >= 0, "
                                            r"got -0.1 in run 9"):
        DesignBlock(params, ctx, D.TrackingMonitor(), bus=Bus.from_signals("b", ["cmd.y", "act.y"]))


def test_validate_names_the_line_of_a_design_record_out_of_bounds(tmp_path, capsys):
    from fdd_support import CATALOGUE, DESIGNS, FIXTURE

    from fes.cli import main

    tuned = tmp_path / "tuned.xml"
    tuned.write_text(f"""<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <table name="tuned">
    <record id="d_negative" type="fdd.design.tracking_monitor">
      <parameter name="plugin" value="{DESIGNS}:TrackingMonitor"/>
      <parameter name="confirmation_time" value="-60" unit="ms"/>
      <link role="bus" to="bus_fixture"/>
    </record>
    <record id="d_spread" type="fdd.design.tracking_monitor">
      <parameter name="plugin" value="{DESIGNS}:TrackingMonitor"/>
      <parameter name="threshold" value="0.02">
        <uncertainty distribution="normal" sigma="0.01"/>
      </parameter>
      <link role="bus" to="bus_fixture"/>
    </record>
    <record id="d_drawn_above_zero" type="fdd.design.tracking_monitor">
      <parameter name="plugin" value="{DESIGNS}:TrackingMonitor"/>
      <parameter name="time_constant" value="0.2" unit="s">
        <uncertainty distribution="lognormal" sigma="0.1"/>
      </parameter>
      <link role="bus" to="bus_fixture"/>
    </record>
  </table>
</fesdb>
""")
    # the fixture's own two records that read what their bus does not give (the assembly's tests of them)
    assert main(["validate", str(CATALOGUE), str(FIXTURE)]) == 2
    err = capsys.readouterr().err
    assert "(record 'd_hidden') reads 'hidden.y', which bus 'bus_fixture'" in err and "marks unreadable" in err
    assert "(record 'd_missing') reads 'nowhere.y', which is not on bus 'bus_fixture'" in err
    assert "fes validate: 2 problems" in err
    assert main(["validate", str(CATALOGUE), str(FIXTURE), str(tuned)]) == 2
    err = capsys.readouterr().err
    assert f"{tuned}:6:7: design record 'd_negative': setting 'confirmation_time' of design 'tracking_monitor' " \
           "must be >= 0 s, got -60 ms" in err
    assert f"{tuned}:12:9: design record 'd_spread': setting 'threshold' of design 'tracking_monitor' must be " \
           ">= 0, but its normal uncertainty draws from [-inf, inf] (use truncnormal" in err
    assert "d_drawn_above_zero" not in err and "fes validate: 4 problems" in err


JOINTS = """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <table name="joints">
    <record id="d_envelope" type="fdd.design.tracking_monitor">
      <parameter name="plugin" value="{designs}:TrackingMonitor"/>
      <parameter name="threshold" value="0.02"/>
      <parameter name="confirmation_time" value="60" unit="ms"/>
      <joint name="envelope" kind="polygon" parameters="threshold confirmation_time" units="1 ms">
        <row>0.01 -40</row> <row>0.03 20</row> <row>0.03 100</row> <row>0.01 100</row>
      </joint>
    </record>
    <record id="d_cases" type="fdd.design.tracking_monitor">
      <parameter name="plugin" value="{designs}:TrackingMonitor"/>
      <parameter name="threshold" value="0.02"/>
      <parameter name="time_constant" value="0.2" unit="s"/>
      <joint name="cases" kind="table" parameters="threshold time_constant" units="1 s">
        <row>0.02 0.2</row> <row weight="2">-0.01 0.1</row>
      </joint>
    </record>
    <record id="d_spread" type="fdd.design.tracking_monitor">
      <parameter name="plugin" value="{designs}:TrackingMonitor"/>
      <parameter name="threshold" value="0.02"/>
      <parameter name="time_constant" value="0.2" unit="s"/>
      <joint name="spread" kind="normal" parameters="threshold time_constant" units="1 s">
        <sigma>0.005 0.01</sigma>
      </joint>
    </record>
    <record id="d_inside" type="fdd.design.tracking_monitor">
      <parameter name="plugin" value="{designs}:TrackingMonitor"/>
      <parameter name="threshold" value="0.02"/>
      <parameter name="confirmation_time" value="60" unit="ms"/>
      <joint name="envelope" kind="polygon" parameters="threshold confirmation_time" units="1 ms">
        <row>0 0</row> <row>0.03 20</row> <row>0.03 100</row> <row>0.01 100</row>
      </joint>
    </record>
  </table>
</fesdb>
"""


def test_validate_names_the_line_of_a_joint_uncertainty_that_draws_a_setting_out_of_bounds(tmp_path, capsys):
    """A polygon or table joint whose vertices or cases reach outside a design's bounds, in the unit the record
    gives the setting in; a normal joint over a bounded setting, unbounded; one on the bounds themselves is
    none of validate's business."""
    from fdd_support import CATALOGUE, DESIGNS, FIXTURE

    from fes.cli import main

    path = tmp_path / "joints.xml"
    path.write_text(JOINTS.format(designs=DESIGNS))
    assert main(["validate", str(CATALOGUE), str(FIXTURE), str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:8:7: design record 'd_envelope': setting 'confirmation_time' of design 'tracking_monitor' " \
           "must be >= 0 s, but its polygon joint 'envelope' draws from [-40, 100] ms" in err, err
    assert f"{path}:16:7: design record 'd_cases': setting 'threshold' of design 'tracking_monitor' must be " \
           ">= 0, but its table joint 'cases' draws from [-0.01, 0.02] (" in err, err
    unbounded = "draws from [-inf, inf]{} (use a polygon or table joint for a bounded setting)"
    assert f"{path}:24:7: design record 'd_spread': setting 'threshold' of design 'tracking_monitor' must be " \
           f">= 0, but its normal joint 'spread' {unbounded.format('')}" in err, err
    assert f"{path}:24:7: design record 'd_spread': setting 'time_constant' of design 'tracking_monitor' must " \
           f"be > 0 s, but its normal joint 'spread' {unbounded.format(' s')}" in err, err
    # the thresholds and time constants the joints draw in bounds, the inside envelope: nothing of them
    assert "d_inside" not in err and err.count("joint '") == 4
    assert "fes validate: 6 problems" in err  # (and the fixture's own two)


def test_a_setting_given_elsewhere_is_not_held_to_its_joint(tmp_path):
    """``fes check-design RECORD --set confirmation_time=...``: the value set replaces the joint's draws."""
    from fdd_support import DESIGNS

    from fes.fdd.api import record_design, record_setting_problems

    path = tmp_path / "joints.xml"
    path.write_text(JOINTS.format(designs=DESIGNS))
    rec = fixture_db(path)["d_envelope"]
    design = record_design(rec)
    held = record_setting_problems(rec, design)
    assert [(p.location.line, p.message.split(": ", 1)[1][:31]) for p in held] == \
        [(8, "setting 'confirmation_time' of ")]
    assert record_setting_problems(rec, design, skip={"confirmation_time"}) == []


def test_validate_refuses_a_state_space_record_of_more_thresholds_than_residuals(tmp_path, capsys):
    """The record type takes a threshold per residual (shape n_res): the filter's one residual is its design's
    shape, which the record's two thresholds do not fit."""
    from fes.cli import main
    from fes.db import shipped_database_dir
    from fes.fdd.statespace import save_statespace

    save_statespace(tmp_path / "f.npz", A=np.zeros((0, 0)), B=np.zeros((0, 1)), C=np.zeros((1, 0)),
                    D=np.ones((1, 1)), dt=0.02, inputs=["fcl.ail_li_cmd"])
    path = tmp_path / "two.xml"
    path.write_text("""<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <table name="two">
    <record id="ss_two" type="fdd.statespace">
      <parameter name="file" value="f.npz"/>
      <parameter name="threshold" value="0.01 0.02"/>
    </record>
  </table>
</fesdb>
""")
    assert main(["validate", str(shipped_database_dir()), str(path)]) == 2
    err = capsys.readouterr().err
    assert (f"{path}:6:7: design record 'ss_two': setting 'threshold' of design 'ss_two' takes 1 value(s) (shape "
            "(1,)), the record gives 2") in err, err


def test_validate_refuses_a_catalogue_type_whose_dimension_is_not_its_design_s(tmp_path, capsys):
    """A type declaring the TrackingMonitor's confirmation time an angle: validate says so at the record's line,
    and no bound is checked across dimensions (0.1 rad is no time of 5.7 s)."""
    from fdd_support import CATALOGUE, DESIGNS, FIXTURE

    from fes.cli import main

    path = tmp_path / "odd.xml"
    path.write_text(f"""<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <catalogue>
    <type name="fdd.design.odd_monitor">
      <parameter name="plugin" kind="text" default="{DESIGNS}:TrackingMonitor"/>
      <parameter name="confirmation_time" dimension="angle" default="0.1"/>
      <input name="in*"/>
      <output name="residuals" shape="n_res" feedthrough="in*"/>
      <output name="alarms" shape="n_alarm" feedthrough="in*"/>
      <output name="failed" feedthrough="in*"/>
      <role name="bus"/>
    </type>
  </catalogue>
  <table name="odd">
    <record id="d_odd" type="fdd.design.odd_monitor">
      <parameter name="confirmation_time" value="-0.1" unit="rad"/>
      <link role="bus" to="bus_fixture"/>
    </record>
  </table>
</fesdb>
""")
    assert main(["validate", str(CATALOGUE), str(FIXTURE), str(path)]) == 2
    err = capsys.readouterr().err
    assert (f"{path}:16:7: design record 'd_odd': setting 'confirmation_time' is given in rad (angle); design "
            "'tracking_monitor' expects time (s)") in err, err
    assert "must be >= 0" not in err


def test_bus_record_checks_every_column():
    rec = Record("b", "bus", "t", {
        "signals": Parameter("signals", "a.y a.y bad"), "units": Parameter("units", "deg furlong"),
        "readable": Parameter("readable", np.array([1.0, 2.0, 0.0])),
    })
    with pytest.raises(AssemblyError) as e:
        Bus.from_record(rec)
    msg = str(e.value)
    for expected in ("'bad' is not of the form record.port", "lists 'a.y' more than once", "2 units for 3",
                     "'furlong' is not in the unit vocabulary", "'readable' must be 1",
                     "unit 'deg': signals are in SI, give 'rad'"):
        assert expected in msg, expected
    ok = Bus.from_record(fixture_db()["bus_fixture"])
    assert ok["act.y"] == BusSignal("act.y", "1", 100.0, 0.015, True, "positive up")
    assert ok.readable == ["cmd.y", "act.y"] and not ok["hidden.y"].readable


# -- helpers -------------------------------------------------------------------------------------------------


def _record(rid, plugin, **settings):
    from fdd_support import FIXTURE

    from fes.errors import Location

    params = {"plugin": Parameter("plugin", plugin, dimension="text"),
              "isolation": Parameter("isolation", "inprocess", dimension="text")}
    for k, v in settings.items():
        params[k] = Parameter(k, np.asarray(v, dtype=float))
    return Record(rid, "fdd.design", "designs", params, [Link("bus_fixture", role="bus")],
                  location=Location(str(FIXTURE), 1, 1))


def _with(db, *records):
    import copy

    db2 = copy.copy(db)
    db2.records = dict(db.records)
    for r in records:
        db2.records[r.id] = r
    return db2


def _assemble_with(db, rec):
    return assemble(_with(db, rec), "sc_fixture", 1, extra_members=[rec.id])


def _loop_graph(design):
    """A design whose alarm feeds back into its own input through a sum (fault-tolerant reallocation)."""
    from fes.graph import Graph
    from fes.graph.testing import make_block

    g = Graph(0.01)
    g.add(make_block("source.constant", "cmd", {"value": 1.0}))
    g.add(make_block("math.demux", "flags", {"n": 1}))
    g.add(make_block("math.sum", "mix", {"signs": "+-"}))  # cmd - 0.5 alarm: the command backs off
    g.add(make_block("math.gain", "half", {"k": 0.5}))
    bus = Bus.from_signals("b", ["mix.y", "cmd.y"])
    blk = g.add(DesignBlock(Params(), BlockContext("d", 1, 0.01), design, bus=bus))
    for port, src in blk.wiring().items():
        g.connect(src, f"d.{port}")
    g.connect("d.alarms", "flags.u")
    g.connect("flags.y1", "half.u")
    g.connect("cmd.y", "mix.in1")
    g.connect("half.y", "mix.in2")
    return g


class _Trip(Design):
    """Alarms as soon as its first input exceeds 0.9; the alarm halves that input through the graph."""

    name, version, sample_time = "trip", "1", 0.01
    inputs = ("mix.y", "cmd.y")
    residuals, alarms = ("level",), ("runaway.cmd",)

    def step(self, t, u):
        return u[:, :1], u[:, :1] > 0.9


class _TripLagged(_Trip):
    name = "trip_lagged"
    closed_loop = True
    direct_feedthrough = False


def test_alarms_linked_back_into_the_graph():
    from fes.graph import Engine

    with pytest.raises(AssemblyError, match="algebraic loop through blocks .*d.*mix"):
        Engine(_loop_graph(_Trip()))
    res = Engine(_loop_graph(_TripLagged())).run(0.05, log=["mix.y", "d.alarms"])
    # sample 0: no alarm yet, mix = 1; the alarm raised on it acts from sample 1, mix = 0.5, and it clears
    assert res["mix.y"][0, :3].tolist() == [1.0, 0.5, 1.0]
    assert res["d.alarms"][0, :3, 0].tolist() == [0.0, 1.0, 0.0]


def test_bus_against_the_graph_names_absent_signals_and_unit_mismatches():
    from fes.fdd.bus import check_against_graph
    from fes.graph import Block, Graph
    from fes.graph.testing import make_block

    class Vane(Block):
        type_name = "t.vane"

        def __init__(self, params, ctx):
            super().__init__(params, ctx)
            self.add_output("alpha", unit="rad")

    g = Graph(0.01)
    g.add(Vane(Params(), BlockContext("vane", 1, 0.01)))
    g.add(make_block("source.constant", "k", {"value": 1.0}))
    bus = Bus.from_signals("b", [BusSignal("vane.alpha", "deg"), BusSignal("k.y", "m/s"), "gone.y",
                                 BusSignal("vane.alpha2", "rad")])
    problems = check_against_graph(bus, g)
    assert problems == ["bus 'b' gives 'vane.alpha' in 'deg', but the block outputs it in 'rad'",
                        "bus 'b' lists 'gone.y', which no block of the graph outputs",
                        "bus 'b' lists 'vane.alpha2', which no block of the graph outputs"]


def test_blocks_agree_with_the_fdd_catalogue(db):
    from fes.fdd import StateSpaceDesignBlock

    _, graph, _ = run_scenario(db, ["d_default", "d_ss"], duration=0.02)
    for rid, cls in (("d_default", DesignBlock), ("d_ss", StateSpaceDesignBlock)):
        blk, spec = graph.blocks[rid], db.types[cls.type_name]
        assert set(cls.FIXED_PARAMETERS) <= set(spec.parameters), rid
        assert set(blk.outputs) <= set(spec.outputs) and {"residuals", "alarms", "failed"} <= set(blk.outputs)
        assert all(spec.inputs["in*"].matches(p) for p in blk.inputs)
        assert spec.roles == ("bus",)
        for port, p in blk.outputs.items():
            assert len(p.shape) == len(spec.outputs[port].shape), port
    # every catalogue parameter of fdd.statespace is either fixed or a setting of the design
    ss = graph.blocks["d_ss"]
    params = set(db.types["fdd.statespace"].parameters)
    assert params == set(StateSpaceDesignBlock.FIXED_PARAMETERS) | set(ss.design.settings)


def _validate(tmp_path, capsys, name, body, *, shipped=False):
    """``fes validate`` of the fixture (or the shipped database) and a file of ``body``: its exit code and
    stderr, and the file."""
    from fdd_support import CATALOGUE, FIXTURE

    from fes.cli import main
    from fes.db import shipped_database_dir

    path = tmp_path / name
    path.write_text(f"""<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
{body}
</fesdb>
""")
    base = [str(shipped_database_dir())] if shipped else [str(CATALOGUE), str(FIXTURE)]
    code = main(["validate", *base, str(path)])
    return code, capsys.readouterr().err, path


def test_validate_refuses_a_design_record_no_scenario_flies_whose_design_cannot_be_made(tmp_path, capsys):
    """A plugin file that is not there, a class misspelt: refused at the plugin parameter's line, once, though no
    scenario flies the record (the assembly never sees it)."""
    from fdd_support import DESIGNS

    code, err, path = _validate(tmp_path, capsys, "unmade.xml", f"""  <table name="unmade">
    <record id="d_nofile" type="fdd.design">
      <parameter name="plugin" value="no_such_file.py:TrackingMonitor"/>
      <link role="bus" to="bus_fixture"/>
    </record>
    <record id="d_noclass" type="fdd.design">
      <parameter name="plugin" value="{DESIGNS}:TrakingMonitor"/>
    </record>
  </table>""")
    assert code == 2
    assert (f"{path}:5:7: design record 'd_nofile': design no_such_file.py:TrackingMonitor: no such file "
            f"'{tmp_path / 'no_such_file.py'}'") in err, err
    assert f"{path}:9:7: design record 'd_noclass': design '{DESIGNS}:TrakingMonitor': " in err, err
    assert "has no 'TrakingMonitor'; designs in it: " in err and "TrackingMonitor" in err
    assert err.count("record 'd_nofile'") == 1 and err.count("record 'd_noclass'") == 1
    assert "fes validate: 4 problems" in err  # (and the fixture's own two)


def test_validate_refuses_a_parameter_of_a_design_type_that_is_no_setting_of_its_design(tmp_path, capsys):
    """'threshhold' misspelt in the type and the record: refused at the record's line, with the design's settings,
    as check-design and the assembly word it."""
    from fdd_support import DESIGNS

    code, err, path = _validate(tmp_path, capsys, "typo.xml", f"""  <catalogue>
    <type name="fdd.design.typo_monitor">
      <parameter name="plugin" kind="text" default="{DESIGNS}:TrackingMonitor"/>
      <parameter name="threshhold" default="0.05"/>
      <input name="in*"/>
      <output name="residuals" shape="n_res" feedthrough="in*"/>
      <output name="alarms" shape="n_alarm" feedthrough="in*"/>
      <output name="failed" feedthrough="in*"/>
      <role name="bus"/>
    </type>
  </catalogue>
  <table name="typo">
    <record id="d_typo" type="fdd.design.typo_monitor">
      <parameter name="threshhold" value="0.04"/>
      <link role="bus" to="bus_fixture"/>
    </record>
  </table>""")
    assert code == 2
    assert (f"{path}:16:7: design record 'd_typo' gives 'threshhold', which design 'tracking_monitor' 1.2 does "
            "not declare; its settings: threshold, confirmation_time, time_constant") in err, err
    assert err.count("gives 'threshhold'") == 1


STATESPACE = """  <table name="filters">
    <record id="{rid}" type="fdd.statespace">
      <parameter name="file" value="{file}"/>
      <parameter name="sample_time" value="0.02" unit="s"/>
      <parameter name="inputs" value="fcl.ail_li_cmd"/>
      <parameter name="threshold" value="0.05"/>
{extra}
    </record>
  </table>"""


def _filter(tmp_path, a, dt=0.0):
    from fes.fdd.statespace import save_statespace

    return save_statespace(tmp_path / f"f{len(list(tmp_path.glob('*.npz')))}.npz", A=[[a]], B=[[1.0]],
                           C=[[1.0]], D=[[0.0]], dt=dt).name


@pytest.mark.parametrize("extra, line, message", [
    ('      <parameter name="alarm_classes" value="jam.act_ail_lii"/>', 9,
     "design record 'ss_x': alarm class jam.act_ail_lii: no record 'act_ail_lii' in the database; did you mean "
     "'act_ail_li'"),
    ('      <parameter name="residual_units" value="degs"/>', 9,
     "design record 'ss_x': design 'ss_x': residual unit 'degs' is not in the unit vocabulary"),
])
def test_validate_refuses_a_state_space_record_check_design_fails(tmp_path, capsys, extra, line, message):
    """An alarm class on no record, a residual unit not in the vocabulary: refused at the parameter's line."""
    code, err, path = _validate(tmp_path, capsys, "ss.xml", STATESPACE.format(
        rid="ss_x", file=_filter(tmp_path, -1.0), extra=extra), shipped=True)
    assert code == 2 and f"{path}:{line}:7: {message}" in err, err
    assert "fes validate: 1 problem\n" in err


def test_validate_refuses_an_unstable_filter_as_check_design_fails_it(tmp_path, capsys):
    """A continuous pole at +0.5 (1.01005 at 0.02 s) and a discrete one at 1.01 are refused, as check-design's
    filter stability check fails them; an integrator (on the boundary) is check-design's note, not a refusal,
    and a stable filter passes."""
    body = "\n".join(STATESPACE.format(rid=rid, file=_filter(tmp_path, a, dt), extra=extra).replace(
        '<table name="filters">', f'<table name="t_{rid}">')
        for rid, a, dt, extra in (("ss_rhp", 0.5, 0.0, ""), ("ss_disc", 1.01, 0.02, ""),
                                  ("ss_integ", 1.0, 0.02, '      <parameter name="initial" value="zero"/>'),
                                  ("ss_ok", -2.0, 0.0, "")))
    code, err, path = _validate(tmp_path, capsys, "ss.xml", body, shipped=True)
    assert code == 2
    grow = "in modulus, outside the unit circle: its residuals grow without bound (at its sample time, 0.02 s)"
    assert f"{path}:4:5: design record 'ss_rhp': the filter's largest eigenvalue is 1.01005 {grow}" in err, err
    assert f"{path}:13:5: design record 'ss_disc': the filter's largest eigenvalue is 1.01 {grow}" in err, err
    assert "ss_integ" not in err and "ss_ok" not in err and "fes validate: 2 problems" in err


def test_a_campaign_is_told_of_an_unstable_filter_it_flies(tmp_path):
    """validate refuses the record; a campaign run without validate flies it, but says so before it does."""
    from dataclasses import replace

    from fes.campaign.runner import plan_campaign
    from fes.campaign.spec import CampaignSpec
    from fes.db import load, shipped_database_dir

    path, bus = tmp_path / "ss.xml", '      <link role="bus" to="bus"/>'
    path.write_text(f"""<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
{STATESPACE.format(rid="ss_grow", file=_filter(tmp_path, 1.01, 0.02), extra=bus)}
{STATESPACE.format(rid="ss_fine", file=_filter(tmp_path, 0.5, 0.02), extra=bus).replace('"filters"', '"more"')}
</fesdb>
""")
    db = load([shipped_database_dir(), path])
    spec = CampaignSpec.from_db(db, "benchmark")
    plan = plan_campaign(db, replace(spec, designs=("ss_grow", "ss_fine"), scenarios=spec.scenarios[:1]))
    unstable = [n for n in plan.notes if "outside the unit circle" in n]
    assert unstable == ["design 'ss_grow': the filter's largest eigenvalue is 1.01 in modulus, outside the unit "
                        "circle: its residuals grow without bound (at its sample time, 0.02 s); fes check-design "
                        "fails it and fes validate refuses its record"]
