"""MRFDI and FTFC (fes.fdd.mrfdi) on the B747: the seed paper's Tables 3 and 4, the state-variable filter, the
diagnosis of each situation, and the fault-tolerant reallocation.

The default tier flies one mixed batch per design (two runs of each situation, the fault onsets brought
forward to 80 s); the slow tier runs the shipped campaign (50 draws of each situation at about 350 s) and the
FTFC scenarios as shipped.
"""

import json

import numpy as np
import pytest
import control

from fes.db import load, shipped_database_dir
from fes.fdd.mrfdi import CLASSES, StateVariableFilter, diagnose, ftfc_allocation
from fes.graph.assemble import assemble
from fes.graph.engine import Engine

DEG = np.pi / 180
ONSET = 80.0
DURATION = 140.0
#: the situation of each run of a mixed batch: 0 none, 1 actuator fault, 2 instrument fault, 3 disturbance
SITUATIONS = np.array([0, 1, 2, 3, 0, 1, 2, 3])

MIXED = """<?xml version="1.0" encoding="UTF-8"?>
<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="test">
  <table name="t_b747">
    <record id="t_b747_mixed" type="scenario">
      <description>Every situation in one batch: each run enables its own event.</description>
      <link role="extends" to="b747_fault_free"/>
      <link role="member" to="f_b747_elevator_jam"/>
      <link role="member" to="f_b747_elevator_instrument"/>
      <link role="member" to="b747_gust"/>
      <link port="b747.gust_u" to="b747_gust.y"/>
    </record>
    <record id="t_b747_mixed_ftfc" type="scenario">
      <link role="extends" to="t_b747_mixed"/>
      <link role="member" to="b747_ftfc_loop"/>
      <link port="b747_allocation.select" to="b747_ftfc_select.y1"/>
    </record>
  </table>
</fesdb>
"""

LOG = ["b747.altitude", "b747_altitude_command.y", "b747_allocation.active"]


def test_table_3():
    # (actuator feedback, parameters) -> (actuator fault, instrument fault, disturbance)
    table = {(1, 0): (0, 1, 0), (1, 1): (1, 0, 0), (0, 1): (0, 0, 1), (0, 0): (0, 0, 0)}
    for (a, p), flags in table.items():
        assert tuple(diagnose(bool(a), bool(p)).astype(int)) == flags
    a = np.array([[1, 1], [0, 0]], dtype=bool)
    p = np.array([[0, 1], [1, 0]], dtype=bool)
    assert diagnose(a, p).shape == (2, 2, 3)
    assert CLASSES == ("actuator", "instrument", "disturbance")


def test_table_4_only_an_actuator_fault_moves_control_to_the_secondary():
    flags = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]], dtype=bool)
    np.testing.assert_array_equal(ftfc_allocation(flags), [1.0, 0.0, 0.0, 0.0])


def test_design_settings_agree_with_their_catalogue_type():
    from fes.db.units import UNITS
    from fes.fdd.mrfdi import Mrfdi, MrfdiFtfc

    spec = load().types["fdd.design.mrfdi"]
    assert set(spec.parameters) - {"plugin", "isolation"} == set(Mrfdi.settings) == set(MrfdiFtfc.settings)
    for name, setting in Mrfdi.settings.items():
        p = spec.parameters[name]
        assert p.dimension == UNITS[setting.unit].dimension, name
        assert tuple(int(k) for k in p.shape) == setting.shape, name
        if p.default is not None:  # the catalogue's default is the design's, in SI
            np.testing.assert_allclose(p.default, setting.si, rtol=1e-4, err_msg=name)


@pytest.mark.parametrize("hold", ["foh", "zoh"])
def test_state_variable_filter_gives_the_filtered_signal_and_its_derivative(hold):
    w, zeta, ts = 1.3, 0.7, 0.02
    t = np.arange(0, 20, ts)
    # a ramp is exact under a first-order hold, a staircase under a zero-order hold
    u = 0.5 * t if hold == "foh" else np.floor(t / 3.0)
    svf = StateVariableFilter(w, zeta, ts, (hold,), 1)
    value = np.empty_like(t)
    rate = np.empty_like(t)
    for k, uk in enumerate(u):
        v, r = svf.step(np.array([[uk]]))
        value[k], rate[k] = v[0, 0], r[0, 0]
    F = control.tf([w * w], [1, 2 * zeta * w, w * w])
    sF = control.tf([w * w, 0], [1, 2 * zeta * w, w * w])
    if hold == "foh":
        y = control.forced_response(F, t, u).outputs
        dy = control.forced_response(sF, t, u).outputs
    else:
        Fd, sFd = control.c2d(F, ts, "zoh"), control.c2d(sF, ts, "zoh")
        y = control.forced_response(Fd, t, u).outputs
        dy = control.forced_response(sFd, t, u).outputs
    np.testing.assert_allclose(value, y, atol=1e-9)
    np.testing.assert_allclose(rate, dy, atol=1e-9)


@pytest.fixture(scope="module")
def mixed_db(tmp_path_factory):
    folder = tmp_path_factory.mktemp("b747")
    (folder / "mixed.xml").write_text(MIXED)
    return load([shipped_database_dir(), folder])


def _mixed_overrides(design: str):
    n = len(SITUATIONS)
    return {
        "f_b747_elevator_jam.enable": (SITUATIONS == 1).astype(float),
        "f_b747_elevator_instrument.enable": (SITUATIONS == 2).astype(float),
        "b747_gust.amplitude": np.where(SITUATIONS == 3, np.array([0, 0, 0, 4.0, 0, 0, 0, 7.0]), 0.0),
        "f_b747_elevator_jam.onset": np.full(n, ONSET),
        "f_b747_elevator_instrument.onset": np.full(n, ONSET),
        "b747_gust.start_time": np.full(n, ONSET),
        f"{design}.warmup": np.full(n, 60.0),
    }


def _fly(db, scenario, design, extra=()):
    asm = assemble(db, scenario, len(SITUATIONS), seed=7, unit_points="random",
                   overrides=_mixed_overrides(design), extra_members=extra)
    log = LOG + [f"{design}.residuals", f"{design}.alarms"]
    return asm, Engine(asm.graph).run(DURATION, log=log)


@pytest.fixture(scope="module")
def passive(mixed_db):
    return _fly(mixed_db, "t_b747_mixed", "b747_mrfdi", extra=["b747_mrfdi"])


@pytest.fixture(scope="module")
def ftfc(mixed_db):
    return _fly(mixed_db, "t_b747_mixed_ftfc", "b747_ftfc")


def _diagnosis(res, design):
    """Per run: the class index + 1 of the latched flag (0: none), and the time it was raised (NaN: never)."""
    alarms = res[f"{design}.alarms"]  # (runs, T, 3)
    raised = alarms.any(axis=2)
    first = np.where(raised.any(axis=1), res.time[np.argmax(raised, axis=1)], np.nan)
    final = alarms[:, -1]
    cls = np.where(final.any(axis=1), final.argmax(axis=1) + 1, 0)
    return cls, first, final


def test_mrfdi_tells_the_four_situations_apart(passive):
    asm, res = passive
    cls, first, final = _diagnosis(res, "b747_mrfdi")
    np.testing.assert_array_equal(cls, SITUATIONS)
    assert np.all(final.sum(axis=1) <= 1)  # one diagnosis per run
    assert np.all(np.isnan(first[SITUATIONS == 0]))
    faulty = SITUATIONS > 0
    assert np.all(first[faulty] >= ONSET)  # nothing before the onset
    # an actuator fault is decided as soon as both channels agree; the others after the decision time
    assert np.all(first[SITUATIONS == 1] < ONSET + 5.0)
    decision = 20.0
    assert np.all((first[SITUATIONS >= 2] >= ONSET + decision) & (first[SITUATIONS >= 2] < ONSET + decision + 5.0))


def test_mrfdi_outputs_the_thresholds_of_its_two_decision_channels(mixed_db):
    """What the report draws on the MRFDI's residuals: the thresholds Table 3 holds the actuator-feedback RMS and
    the parameter variance against, NaN on the residuals it decides nothing on."""
    asm = assemble(mixed_db, "b747_fault_free", 2, seed=0, extra_members=["b747_mrfdi"])
    seen = []
    Engine(asm.graph).run(0.1, observers=[lambda k, t, view: seen.append(np.array(view["b747_mrfdi.thresholds"]))])
    block = asm.graph.blocks["b747_mrfdi"]
    expect = np.full(len(block.residual_names), np.nan)
    expect[1], expect[2] = block.settings["actuator_threshold"][0], block.settings["parameter_threshold"][0]
    assert list(block.residual_names[1:3]) == ["actuator_rms", "parameter_variance"] and expect[1] > 0
    for s in seen:
        np.testing.assert_array_equal(s, np.broadcast_to(expect, s.shape))


def test_mrfdi_channels_have_margins_on_both_sides_of_their_thresholds(passive, mixed_db):
    asm, res = passive
    r = res["b747_mrfdi.residuals"]
    t = res.time
    rms, pvar = r[:, :, 1], r[:, :, 2]
    a_thr = asm.values["b747_mrfdi.actuator_threshold"][0]
    p_thr = asm.values["b747_mrfdi.parameter_threshold"][0]
    settled = (t >= 60.0) & (t < ONSET)
    after = t >= ONSET
    # fault-free: well under both thresholds, and the reference servo matches the real one to the sensor noise
    assert rms[:, settled].max() < 0.5 * a_thr and pvar[:, settled].max() < 0.5 * p_thr
    assert rms[SITUATIONS == 0].max() < 0.1 * DEG
    # a jam and an instrument fault move the actuator feedback; a jam and a gust move the parameters
    for s, feedback, parameters in ((1, True, True), (2, True, False), (3, False, True)):
        runs = SITUATIONS == s
        assert (rms[runs][:, after].max(axis=1) > 2 * a_thr).all() == feedback
        assert (rms[runs][:, after].max(axis=1) < 0.5 * a_thr).all() == (not feedback)
        assert (pvar[runs][:, after].max(axis=1) > 2 * p_thr).all() == parameters
        assert (pvar[runs][:, after].max(axis=1) < 0.5 * p_thr).all() == (not parameters)
    # the parameter deviations: the elevator column of B collapses under a jam (dB21, dB31 ~ -B21, -B31)
    names = list(asm.graph.blocks["b747_mrfdi"].residual_names)
    jam = np.flatnonzero(SITUATIONS == 1)
    dB21 = r[jam, -1, names.index("dB21")]
    assert np.all(dB21 > 0.5 * 5.44)


def _altitude_error(res):
    return np.abs(res["b747.altitude"].astype(float) - res["b747_altitude_command.y"])


def test_ftfc_recovers_the_altitude_after_an_actuator_fault_and_only_then_reallocates(ftfc, passive):
    _, res = ftfc
    active = res["b747_allocation.active"]
    cls, first, _ = _diagnosis(res, "b747_ftfc")
    np.testing.assert_array_equal(cls, SITUATIONS)
    jam = SITUATIONS == 1
    # control moves to the secondary with the diagnosis (both one sample late: the design breaks the loop),
    # and only for the actuator fault
    assert np.all(active[~jam] == 0)
    switched = res.time[np.argmax(active[jam] > 0.5, axis=1)]
    assert np.all((switched >= first[jam]) & (switched <= first[jam] + 0.1))
    last = res.time >= DURATION - 20.0
    err = _altitude_error(res)
    assert np.all(err[jam][:, last].max(axis=1) < 10.0)
    # without the FTFC the same fault leaves the aircraft far off its altitude
    err_passive = _altitude_error(passive[1])
    assert np.all(err_passive[jam][:, last].min(axis=1) > 100.0)
    # and with it, the other situations stay as close to the altitude as without it
    np.testing.assert_allclose(err[~jam][:, last].max(axis=1), err_passive[~jam][:, last].max(axis=1), rtol=1e-6)


# -- slow tier: the shipped campaign and scenarios -------------------------------------------------------------


@pytest.mark.slow
def test_campaign_confusion_matrix_has_a_diagonal_of_at_least_95_percent(tmp_path):
    import h5py

    from fes.campaign.runner import run_campaign

    out = tmp_path / "results.h5"
    run_campaign(load(), "b747_mrfdi_assessment", out, workers=2)
    scenarios = ["b747_fault_free", "b747_actuator_fault", "b747_instrument_fault", "b747_disturbance"]
    with h5py.File(out, "r") as f:
        runs = {k: (v.asstr()[()] if v.dtype.kind == "O" else v[()]) for k, v in f["runs"].items()}
        ev = {k: v[()] for k, v in f["events"].items()}
        alarm_names = json.loads(f["designs"]["alarm_names"].asstr()[0])
        masking = float(f.attrs["masking_time"])
    assert alarm_names == ["actuator.act_b747_elevator", "sensor.sen_b747_elevator", "disturbance"]
    matrix = np.zeros((4, 4), dtype=int)
    for i in range(len(runs["run"])):
        if runs["nominal"][i]:
            continue
        assert runs["status"][i] == "ok"
        rising = (ev["run"] == i) & (ev["edge"] == 1) & (ev["time"] >= masking)
        first = ev["alarm"][rising][np.argsort(ev["time"][rising])][:1]
        matrix[scenarios.index(runs["scenario"][i]), int(first[0]) + 1 if first.size else 0] += 1
    assert np.all(matrix.sum(axis=1) >= 50), matrix
    diagonal = np.diag(matrix) / matrix.sum(axis=1)
    assert np.all(diagonal >= 0.95), matrix


@pytest.mark.slow
def test_shipped_ftfc_scenarios(mixed_db):
    """At the shipped onsets (about 350 s), five draws of each situation with the FTFC in the loop."""
    n = 20
    situations = np.arange(n) % 4
    over = {"f_b747_elevator_jam.enable": (situations == 1).astype(float),
            "f_b747_elevator_instrument.enable": (situations == 2).astype(float),
            "b747_gust.amplitude": np.where(situations == 3, 5.0, 0.0)}
    asm = assemble(mixed_db, "t_b747_mixed_ftfc", n, seed=11, unit_points="random", overrides=over)
    res = Engine(asm.graph).run(asm.scenario.duration, log=LOG + ["b747_ftfc.alarms"])
    cls, _, _ = _diagnosis(res, "b747_ftfc")
    np.testing.assert_array_equal(cls, situations)
    active = res["b747_allocation.active"]
    assert np.all(active[situations != 1] == 0)
    jam = situations == 1
    assert np.all(active[jam, -1] == 1)
    last = res.time >= res.time[-1] - 20.0
    assert np.all(_altitude_error(res)[jam][:, last].max(axis=1) < 10.0)
