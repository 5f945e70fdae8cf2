"""The conformance suite: a good design passes, each deliberately broken design fails the check for its fault."""

import json
import re

import numpy as np
import pytest

from fdd_support import CATALOGUE, DESIGNS, FIXTURE, _catalogue_files, fixture_db
from fes.cli import main
from fes.fdd import Bus
from fes.fdd.conformance import FAIL, SKIP, Subject, check_design, parse_set, synthetic_inputs

import designs as D


@pytest.fixture(scope="module")
def bus():
    return Bus.from_record(fixture_db()["bus_fixture"])


def check(cls, bus, **kw):
    kw.setdefault("n_runs", 4)
    kw.setdefault("duration", 2.0)
    return check_design(Subject(cls.__name__, cls, bus), **kw)


def test_a_good_design_passes_every_check(bus):
    report = check(D.TrackingMonitor, bus)
    assert report.passed, report.render()
    names = [c.name for c in report.checks]
    assert names == ["declarations", "bus signals", "settings", "reset", "steps and outputs", "finite outputs",
                     "determinism", "batch invariance", "in the engine", "time per step"]
    text = report.render()
    assert "verdict: PASS" in text and "bit-identical" in text and "x real time per run" in text


@pytest.mark.parametrize("cls", [D.ScalarTrackingMonitor, D.WithEstimates, D.NoisyMonitor, D.Feedback])
def test_other_good_designs_pass(cls, bus):
    report = check(cls, bus)
    assert report.passed, report.render()


@pytest.mark.parametrize("cls, failing, text", [
    (D.NoInputs, "declarations", "declares no inputs"),
    (D.ReadsHidden, "bus signals", "marks unreadable"),
    (D.ReadsMissing, "bus signals", "'nowhere.y', which is not on bus 'bus_fixture'"),
    (D.RaisesLater, "steps and outputs", "step call 51 (t = 1 s) raised ZeroDivisionError: gain table ran out "
                                         "(designs.py, line"),
    (D.Exits, "steps and outputs", "step call 7 (t = 0.12 s) raised SystemExit: 0"),
    (D.WrongShape, "steps and outputs", "residuals has shape (4, 2), expected (4, 1)"),
    (D.WrongDtype, "steps and outputs", "residuals has dtype complex128"),
    (D.NaNInOneRun, "finite outputs", "residuals[0] is nan in run 3 at t = 0.5 s (1 of 4 runs)"),
    (D.AlarmNotBinary, "finite outputs", "alarms[0] is 0.5"),
    (D.MixesRuns, "batch invariance", "the design mixes runs"),
    (D.Unseeded, "determinism", "after reset: residuals differ"),
    (D.StateOutsideReset, "determinism", "after reset: residuals differ"),
    (D.Slow, "time per step", "slower than real time"),
])
def test_each_broken_design_fails_the_check_for_its_fault(cls, failing, text, bus):
    report = check(cls, bus, duration=0.02 if cls is D.Slow else 2.0)
    assert not report.passed
    assert report.status_of(failing) == FAIL, report.render()
    detail = next(c.detail for c in report.checks if c.name == failing)
    assert text in detail, detail
    # the checks before it passed: the verdict points at the fault, not at a consequence
    before = [c for c in report.checks[: [c.name for c in report.checks].index(failing)] if c.status == FAIL]
    assert not before, report.render()
    assert "verdict: FAIL" in report.render() and failing in report.render().splitlines()[-1]


def test_synthetic_inputs_are_smooth_bounded_and_seeded():
    t1 = synthetic_inputs(D.TrackingMonitor(), 3, 5.0, seed=1)
    t2 = synthetic_inputs(D.TrackingMonitor(), 3, 5.0, seed=1)
    assert t1.values.shape == (3, 251, 2) and np.array_equal(t1.values, t2.values)
    assert t1.values.min() >= 0.25 and t1.values.max() <= 1.75
    assert np.abs(np.diff(t1.values, axis=1)).max() < 0.1  # at most 2 Hz at 50 Hz sampling


def test_parse_set():
    values, dims = parse_set(["threshold=0.5deg", "window = 2 s", "gains=1 2 3"])
    assert values["threshold"] == pytest.approx(np.deg2rad(0.5)) and dims["threshold"] == "angle"
    assert values["window"] == 2.0 and dims["window"] == "time"
    assert values["gains"].tolist() == [1.0, 2.0, 3.0]


# -- the command ----------------------------------------------------------------------------------------------


def db_args():
    return [a for f in (*_catalogue_files(), str(FIXTURE)) for a in ("--db", f)]


def test_cli_passes_a_good_design(capsys):
    code = main(["check-design", f"{DESIGNS}:TrackingMonitor", *db_args(), "--runs", "3", "--duration", "1"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "verdict: PASS" in out and "PASS  bus signals" in out


def test_cli_fails_a_broken_design_with_exit_1(capsys):
    code = main(["check-design", f"{DESIGNS}:MixesRuns", *db_args(), "--runs", "3", "--duration", "1", "--json"])
    report = json.loads(capsys.readouterr().out)
    assert code == 1 and not report["passed"]
    assert {c["name"]: c["status"] for c in report["checks"]}["batch invariance"] == FAIL


def test_cli_checks_a_design_record_with_its_settings(capsys):
    code = main(["check-design", "d_monitor", *db_args(), "--runs", "2", "--duration", "1"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "threshold = 0.02" in out and "confirmation_time = 0.06" in out


def test_cli_checks_a_statespace_record(capsys):
    code = main(["check-design", "d_ss", *db_args(), "--runs", "2", "--duration", "1"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "check-design: d_ss 1 (record d_ss)" in out


def test_cli_set_of_an_unknown_name_suggests_numeric_parameters_only(capsys):
    """A state-space record's --set may name its type's numeric parameters (sample_time), not its text ones
    (authors, file): a near miss of a text one is not offered."""
    code = main(["check-design", "d_ss", *db_args(), "--set", "authorz=1"])
    err = capsys.readouterr().err
    assert code == 2 and "has no setting 'authorz'" in err and "authors" not in err
    code = main(["check-design", "d_ss", *db_args(), "--set", "sample_tim=0.02"])
    assert code == 2 and "did you mean 'sample_time'" in capsys.readouterr().err


def test_cli_set_overrides_and_is_checked(capsys):
    code = main(["check-design", f"{DESIGNS}:TrackingMonitor", *db_args(), "--duration", "1",
                 "--set", "confirmation_time=2 deg"])
    err = capsys.readouterr().err
    # the command line's mistake, not the design's: exit 2, before any check
    assert code == 2 and "--set confirmation_time: design 'tracking_monitor' declares it in s (time)" in err
    assert "the value given is angle" in err


@pytest.mark.parametrize("given, message", [
    ("confirmation_time=-1s", "--set confirmation_time=-1s: setting 'confirmation_time' of design "
                              "'tracking_monitor' must be >= 0 s, got -1 s"),
    ("time_constant=0ms", "--set time_constant=0ms: setting 'time_constant' of design 'tracking_monitor' must be "
                          "> 0 s, got 0 s"),
    # not "the value given is dimensionless": a NaN has no dimension, and no setting takes it
    ("threshold=nan", "--set threshold=nan: setting 'threshold' of design 'tracking_monitor' must be a finite "
                      "number >= 0, got nan"),
    ("confirmation_time=infs", "must be a finite number >= 0 s, got inf"),
    ("threshold=0.1 0.2", "--set threshold=0.1 0.2: setting 'threshold' of design 'tracking_monitor' takes 1 "
                          "value(s) (shape scalar), got 2"),
])
def test_cli_set_out_of_bounds_or_not_finite_is_refused_with_exit_2(given, message, capsys):
    code = main(["check-design", f"{DESIGNS}:TrackingMonitor", *db_args(), "--duration", "1", "--set", given])
    err = capsys.readouterr().err
    assert code == 2 and message in err and "Traceback" not in err, err


def test_cli_refuses_a_design_record_out_of_bounds_at_its_line_unless_set_overrides_it(tmp_path, capsys):
    tuned = tmp_path / "tuned.xml"
    tuned.write_text(f"""<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">
  <table name="tuned">
    <record id="d_negative" type="fdd.design.tracking_monitor">
      <parameter name="plugin" value="{DESIGNS}:TrackingMonitor"/>
      <parameter name="confirmation_time" value="-60" unit="ms"/>
      <link role="bus" to="bus_fixture"/>
    </record>
  </table>
</fesdb>
""")
    args = ["check-design", "d_negative", *db_args(), "--db", str(tuned), "--runs", "2", "--duration", "1"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert f"{tuned}:6:7: design record 'd_negative': setting 'confirmation_time' of design 'tracking_monitor' " \
           "must be >= 0 s, got -60 ms" in err
    assert main([*args, "--set", "confirmation_time=60ms"]) == 0, capsys.readouterr().out


def test_cli_set_fills_a_one_element_setting_with_a_number(capsys):
    """hinf_global's threshold is declared (1,): one number, as docs/designs.md shows, fills it."""
    code = main(["check-design", "hinf_global", "--set", "threshold=0.3deg", "--runs", "2", "--duration", "1"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "threshold = [0.005236]" in out, out  # 0.3 deg in rad


def test_cli_simulates_a_scenario(capsys):
    code = main(["check-design", f"{DESIGNS}:TrackingMonitor", *db_args(), "--scenario", "sc_fixture",
                 "--runs", "3", "--duration", "1"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "scenario sc_fixture: nominal run + 2 Monte Carlo runs" in out and "PASS  in the scenario" in out


def test_cli_refuses_an_unreadable_signal_with_a_verdict_before_simulating(capsys):
    code = main(["check-design", "d_hidden", *db_args(), "--scenario", "sc_fixture"])
    out = capsys.readouterr().out
    assert code == 1 and "FAIL  bus signals" in out and "marks unreadable" in out


def test_cli_replays_a_simulation_file(tmp_path, capsys):
    assert main(["simulate", "sc_fixture", *db_args(), "--runs", "2", "--log", "cmd.y", "act.y", "-o",
                 str(tmp_path / "sim.h5"), "--quiet"]) == 0
    code = main(["check-design", f"{DESIGNS}:TrackingMonitor", *db_args(), "--replay", str(tmp_path / "sim.h5")])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "sim.h5 (2 runs x 4 s)" in out


@pytest.mark.parametrize("argv, message", [
    (["no_such_design"], "no design named 'no_such_design'"),
    ([f"{DESIGNS}:TrackingMonitor", "--set", "threshold"], "expected NAME=VALUE"),
    ([f"{DESIGNS}:TrackingMonitor", "--bus", "nope"], "no bus record 'nope'"),
    (["cmd"], "is a 'source.sine', not a design record"),
    ([f"{DESIGNS}:TrackingMonitor", "--runs", "0"], "--runs must be at least 1"),
    ([f"{DESIGNS}:TrackingMonitor", "--seed", "-1"], "--seed must be a whole number from 0 to"),
])
def test_cli_usage_errors_exit_2(argv, message, capsys):
    code = main(["check-design", *argv, *db_args()])
    err = capsys.readouterr().err
    assert code == 2 and message in err, err


def test_cli_without_a_bus_in_the_database_is_a_usage_error(capsys):
    code = main(["check-design", f"{DESIGNS}:TrackingMonitor", "--db", str(CATALOGUE)])
    assert code == 2 and "no bus record" in capsys.readouterr().err


def test_alarm_classes_against_the_database():
    """A class on a record no fault can target fails (a typo isolates nothing); a word that names no fault mode
    is noted; the shipped database's actuators and fault words pass."""
    from fes.db import load
    from fes.fdd.conformance import INFO, PASS, alarm_vocabulary

    shipped = load()
    words, targets = alarm_vocabulary(shipped)
    assert {"jam", "solid_jam", "runaway", "bias", "any", "fault", "disturbance"} <= words
    assert {"act_ail_li", "act_rud", "sen_p"} <= targets
    bus = Bus.from_record(shipped["bus"])

    def status(alarm):
        class Monitor(D.TrackingMonitor):
            inputs = ("act_ail_li.position", "act_ail_li.rod_sensed")
            alarms = (alarm,)

        report = check_design(Subject("m", Monitor, bus, alarm_words=words, alarm_targets=targets), n_runs=2,
                              duration=0.5)
        return next(c for c in report.checks if c.name == "alarm classes")

    assert status("jam.act_ail_li").status == PASS
    typo = status("jam.act_ail_lj")
    assert typo.status == FAIL and "no record 'act_ail_lj'" in typo.detail and "act_ail_li" in typo.detail
    odd = status("jma.act_ail_li")
    assert odd.status == INFO and "'jma' names no fault mode" in odd.detail


def test_cli_set_on_a_badly_declared_setting_is_left_to_the_suite(tmp_path, capsys):
    """--set on a setting the design declares wrongly (not a Setting) gives the suite's verdict on the
    declaration, not a traceback."""
    (tmp_path / "plain.py").write_text(
        "import numpy as np\nfrom fes.fdd import Design\n\n"
        "class Plain(Design):\n    name = 'plain'\n    sample_time = 0.02\n    inputs = ('cmd.y',)\n"
        "    residuals = ('r',)\n    alarms = ('any',)\n    settings = {'th': 0.5}\n\n"
        "    def reset(self, n_runs, settings, ctx):\n        pass\n\n"
        "    def step(self, t, u):\n        return u[:, :1], np.zeros((len(u), 1), bool)\n")
    code = main(["check-design", f"{tmp_path / 'plain.py'}:Plain", *db_args(), "--duration", "1", "--set", "th=1"])
    out = capsys.readouterr().out
    assert code == 1 and "FAIL  declarations" in out and "Setting" in out


def test_cli_set_of_a_design_records_parameter_is_honoured(capsys):
    """A state-space design record's sample_time is a parameter of its record type, not a design setting:
    --set may still give it."""
    code = main(["check-design", "d_ss", *db_args(), "--runs", "2", "--duration", "1", "--set", "sample_time=0.04s"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "sample time 0.04 s" in out


def test_a_sample_time_no_scenario_can_run_fails(bus):
    """A sample time that is no whole multiple of any scenario's base step (known from the database) fails its
    own check before anything runs; a multiple of one of them passes it."""
    from fes.db import load
    from fes.fdd.conformance import base_steps

    steps = base_steps(load())
    assert float(load()["sc_base"]["base_step"]) in steps
    odd = type("Odd", (D.TrackingMonitor,), {"sample_time": 1.5 * steps[0]})
    report = check_design(Subject("Odd", odd, bus, base_steps=steps), n_runs=2, duration=1.0)
    assert [(c.name, c.status) for c in report.checks][1] == ("sample time", FAIL)
    assert {c.status for c in report.checks[2:]} == {SKIP}  # what could not run after it, said so
    assert f"{1.5 * steps[0]:g} s is not a whole multiple" in report.render()
    even = type("Even", (D.TrackingMonitor,), {"sample_time": 2 * steps[0]})
    assert check_design(Subject("Even", even, bus, base_steps=steps), n_runs=2, duration=1.0).passed


# -- a design that hangs or raises ----------------------------------------------------------------------------

MONITOR = """import time

import numpy as np
from fes.fdd import Design


class Monitor(Design):
    name = "monitor"
    sample_time = 0.02
    inputs = ("cmd.y", "act.y")
    residuals = ("r",)
    alarms = ("jam.act",)

    def reset(self, n_runs, settings, ctx):
        self.calls = 0

    def step(self, t, u):
        self.calls += 1
        {fault}
        return u[:, :1] - u[:, 1:], np.zeros((len(u), 1), bool)
"""


def monitor(tmp_path, fault: str) -> str:
    """The spec of a design file whose step does ``fault`` (a line of code); the file's line of the fault."""
    (tmp_path / "monitor.py").write_text(MONITOR.format(fault=fault))
    return f"{tmp_path / 'monitor.py'}:Monitor"


FAULT_LINE = MONITOR.splitlines().index("        {fault}") + 1


@pytest.mark.parametrize("isolate", [[], ["--isolate"]], ids=["in process", "isolated"])
def test_cli_a_step_that_hangs_fails_after_the_timeout(isolate, tmp_path, capsys):
    """Its second step sleeps 30 s: with --timeout 1 the check ends in seconds, failing the check it ran in with
    the call, its time and the limit; the checks that could not run are said to be not run. In process the
    SIGALRM handler is put back."""
    import signal
    import time

    spec = monitor(tmp_path, "if self.calls == 2: time.sleep(30)")
    handler = signal.getsignal(signal.SIGALRM)
    t0 = time.monotonic()
    code = main(["check-design", spec, *db_args(), "--runs", "2", "--duration", "1", "--timeout", "1", *isolate])
    elapsed = time.monotonic() - t0
    out = capsys.readouterr().out
    assert code == 1 and elapsed < 10, (elapsed, out)
    assert "FAIL  steps and outputs  step call 2 (t = 0.02 s) did not return within 1 s" in out, out
    if not isolate:  # where it was stopped (an isolated design's worker is killed)
        assert f"(stopped at monitor.py, line {FAULT_LINE})" in out, out
    for name in ("finite outputs", "determinism", "batch invariance", "in the engine", "time per step"):
        assert f"SKIP  {name:<17}  not run: steps and outputs failed" in out, out
    # the checks skipped are said as not run, not counted among the checks that were
    assert out.splitlines()[-1] == "verdict: FAIL (1 of 6 checks run failed: steps and outputs; 5 not run)"
    assert signal.getsignal(signal.SIGALRM) == handler


def test_cli_a_scenario_with_a_step_that_hangs_is_flown_without_it(tmp_path, capsys):
    """In the simulated scenario too, a step past the timeout fails the design's runs, not the command."""
    spec = monitor(tmp_path, "if self.calls == 2: time.sleep(30)")
    code = main(["check-design", spec, *db_args(), "--scenario", "sc_fixture", "--runs", "1", "--duration", "1",
                 "--timeout", "1"])
    out = capsys.readouterr().out
    assert code == 1
    assert "FAIL  in the scenario    run 0, t = 0.02 s: step() raised CallTimeout: did not return within 1 s" in out


@pytest.mark.parametrize("isolate", [[], ["--isolate"]], ids=["in process", "isolated"])
def test_cli_a_step_that_raises_is_told_with_its_call_time_and_line(isolate, tmp_path, capsys):
    spec = monitor(tmp_path, "if self.calls == 3: raise RuntimeError('table lookup out of range')")
    code = main(["check-design", spec, *db_args(), "--runs", "2", "--duration", "1", *isolate])
    out = capsys.readouterr().out
    assert code == 1
    assert ("FAIL  steps and outputs  step call 3 (t = 0.04 s) raised RuntimeError: table lookup out of range "
            f"(monitor.py, line {FAULT_LINE})") in out, out
    assert "SKIP  determinism        not run: steps and outputs failed" in out


def test_cli_a_design_far_slower_than_real_time_is_stopped_early(tmp_path, capsys):
    """0.15 s a step for 2 runs at a 0.02 s sample time: the suite would take some 8 minutes to fail its time
    per step; it stops after the first few steps, saying why."""
    import time

    spec = monitor(tmp_path, "time.sleep(0.15)")
    t0 = time.monotonic()
    code = main(["check-design", spec, *db_args(), "--runs", "2"])
    out = capsys.readouterr().out
    assert code == 1 and time.monotonic() - t0 < 20, out
    # (the time a step took is measured: 0.15 s of sleep, a few ms more on a loaded machine)
    assert re.search(r"FAIL  steps and outputs  step call 5 \(t = 0\.08 s\): 0\.1[5-9]\d* s a step for 2 runs", out), out
    assert re.search(r"slower than real time, and the suite would take some (8|9|10) min; stopped", out), out


def test_cli_a_design_whose_constructor_hangs_fails_after_the_timeout(tmp_path, capsys):
    """Its import and construction are bounded too (in process): exit 1, the design's failure, in seconds."""
    import time

    (tmp_path / "slow.py").write_text(MONITOR.format(fault="pass").replace(
        "    def reset(", "    def __init__(self):\n        time.sleep(30)\n\n    def reset("))
    t0 = time.monotonic()
    code = main(["check-design", f"{tmp_path / 'slow.py'}:Monitor", *db_args(), "--timeout", "1"])
    err = capsys.readouterr().err
    assert code == 1 and time.monotonic() - t0 < 10
    assert "importing and making it did not return within 1 s (--timeout)" in err, err


@pytest.mark.parametrize("value, message", [
    ("0", "--timeout must be a positive number of seconds up to 86400, got 0"),
    ("-1", "--timeout must be a positive number of seconds up to 86400, got -1"),
    ("nan", "--timeout must be a positive number of seconds up to 86400, got nan"),
    ("inf", "--timeout must be a positive number of seconds up to 86400, got inf"),
    ("1e300", "--timeout must be a positive number of seconds up to 86400, got 1e+300"),
    ("soon", "argument --timeout: invalid float value: 'soon'"),
])
def test_cli_a_bad_timeout_is_a_usage_error(value, message, capsys):
    try:
        code = main(["check-design", f"{DESIGNS}:TrackingMonitor", *db_args(), "--timeout", value])
    except SystemExit as exc:  # argparse's refusal of what is not a number
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2 and message in err, err


def test_each_checks_line_comes_as_it_ends_and_the_running_checks_before(bus):
    """The report's lines are echoed as they are known, the same as render() gives; a check that has started is
    echoed (pending) before the design is called in it."""
    echoed, seen = [], []

    class Watched(D.TrackingMonitor):
        def step(self, t, u):
            if not seen:
                seen.append(list(echoed))
            return super().step(t, u)

    report = check_design(Subject("Watched", Watched, bus), n_runs=2, duration=0.5,
                          echo=lambda line, pending=False: echoed.append((line, pending)))
    assert report.passed, report.render()
    assert seen[0][-1] == ("  ...   steps and outputs", True)
    assert seen[0][-2][0].startswith("  PASS  reset")
    assert [line for line, pending in echoed if not pending] == report.render().splitlines()[:-1]
