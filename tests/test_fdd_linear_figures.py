"""Varga's linear figures of a state-space filter on the design model (fes.fdd.linear_figures, fes designs linear)."""

import json
import re
import shutil

import numpy as np
import pytest

from fes.cli import main
from fes.errors import UsageError
from fes.fdd.linear_figures import linear_figures
from fes.fdd.reference.hinf import shipped_filter_path
from fes.fdd.reference.lateral import COMMANDS, GUSTS, MEASUREMENTS, PANELS, SERVOS, load_model, shipped_model_path
from fes.fdd.statespace import StateSpaceFilter, load_statespace, save_statespace

#: the filter inputs naming each command's modelled surface position, in the model's command order
POSITION_INPUTS = [f"servo_model.{SERVOS[c][1]}" for c in COMMANDS]


@pytest.fixture(scope="module")
def model():
    return load_model(shipped_model_path())


def _output_error_filter(model) -> StateSpaceFilter:
    """r = y - G_d d: the measurements less the model's response to the surface positions, which decouples the
    commands exactly and leaves each panel's fault its own column of G_d."""
    G = model.plant("ail_li")
    A, B, C, D = (np.asarray(getattr(G, k)) for k in "ABCD")
    n_d, n_y = len(COMMANDS), len(MEASUREMENTS)
    Bd, Dd = B[:, :n_d], D[:, :n_d]
    return StateSpaceFilter(A, np.hstack([np.zeros((A.shape[0], n_y)), Bd]), -C, np.hstack([np.eye(n_y), -Dd]),
                            dt=0.0, inputs=list(MEASUREMENTS) + POSITION_INPUTS,
                            residuals=[f"r_{m.split('.')[0]}" for m in MEASUREMENTS])


def _peak_gain(sys, omega):
    """max over omega of the largest singular value of sys(j omega), from the frequency response."""
    resp = np.asarray(sys(1j * omega, squeeze=False))  # (outputs, inputs, n_omega)
    return max(np.linalg.svd(resp[:, :, k], compute_uv=False)[0] for k in range(resp.shape[2]))


def test_the_output_error_filter_has_the_model_s_gains(model):
    """The figures of a filter whose internal form is known: R_d = 0, R_w = G_w and R_f,j = G_d,j, the gains
    checked against the model's frequency response on a dense grid."""
    fig = linear_figures(_output_error_filter(model), model)
    G = model.plant("ail_li")
    omega = np.logspace(-4, 3, 4000)
    order = [SERVOS[c][0] for c in COMMANDS]  # the model's position inputs, in command order
    for j, panel in enumerate(PANELS):
        k = order.index(panel)
        for i in range(len(MEASUREMENTS)):
            assert fig.fault_gain[i, j] == pytest.approx(_peak_gain(G[i, k], omega), rel=2e-3)
            assert fig.steady_gain[i, j] == pytest.approx(float(np.real(G[i, k](0.0))), rel=1e-6, abs=1e-12)
    n_d = len(COMMANDS)
    assert fig.noise_gain == pytest.approx(_peak_gain(G[:, n_d:n_d + len(GUSTS)], omega), rel=2e-3)
    assert fig.decoupling < 1e-8
    columns = [_peak_gain(G[:, order.index(p)], omega) for p in PANELS]
    assert fig.sensitivity_condition == pytest.approx(min(columns) / max(columns), rel=5e-3)
    assert fig.fault_to_noise_gap == pytest.approx(min(columns) / fig.noise_gain, rel=5e-3)
    assert fig.structure.tolist() == (fig.fault_gain > 1e-4 * fig.fault_gain.max()).astype(int).tolist()


def test_a_discrete_filter_is_put_on_the_model_discretised_at_its_sample_time(model):
    """The output-error filter held at 0.02 s still cancels the commands exactly on the model held alike; on
    the continuous model it would not."""
    filt = _output_error_filter(model).discretised(0.02, "zoh")
    fig = linear_figures(filt, model)
    assert fig.sample_time == 0.02
    assert fig.decoupling < 1e-8
    assert fig.fault_gain.min() > 0


def test_the_shipped_hinf_filter_estimates_the_left_inboard_fault_and_cannot_isolate_it(model):
    """The model-matching filter's residual follows the left inboard aileron's deviation at steady state (T_f(0)
    is 1), is blind to the commands at its design point, and responds to a fault of every lateral panel: the
    right ailerons with the opposite sign (the aircraft is symmetric)."""
    fig = linear_figures(load_statespace(shipped_filter_path()), model)
    assert fig.reads == "positions"
    ail_li, ail_lo, ail_ri, ail_ro = (PANELS.index(p) for p in ("ail_li", "ail_lo", "ail_ri", "ail_ro"))
    assert fig.steady_gain[0, ail_li] == pytest.approx(1.0, abs=0.05)
    assert fig.decoupling < 1e-3
    assert fig.structure.tolist() == [[1] * len(PANELS)]
    assert fig.steady_gain[0, ail_ri] == pytest.approx(-fig.steady_gain[0, ail_li], rel=1e-6)
    assert fig.steady_gain[0, ail_ro] == pytest.approx(-fig.steady_gain[0, ail_lo], rel=1e-6)
    assert 0 < fig.sensitivity_condition < 1


def test_fes_designs_linear_prints_the_figures_and_json(capsys, tmp_path):
    assert main(["designs", "linear", "hinf_global"]) == 0
    out = capsys.readouterr().out
    assert "structure matrix" in out and "fault-to-noise gap" in out and "trim_rcam_design" in out
    path = save_statespace(tmp_path / "f.npz", A=np.zeros((0, 0)), B=np.zeros((0, 10)), C=np.zeros((1, 0)),
                           D=np.eye(1, 10, 1), dt=0.0, inputs=list(MEASUREMENTS) + POSITION_INPUTS)
    assert main(["designs", "linear", str(path), "--json"]) == 0
    (fig,) = json.loads(capsys.readouterr().out)
    # r = the roll rate alone: every panel's fault shows, none of the commands (it reads none of them) does
    assert fig["structure"] == [[1] * len(PANELS)] and fig["command_gain"] > 0
    assert fig["condition"]["trim"] == "trim_rcam_design"


@pytest.mark.parametrize("inputs, tolerance, message", [
    (list(MEASUREMENTS) + ["sen_q.measured"] * 5, None, "the design model gives no signal 'sen_q.measured'"),
    (list(MEASUREMENTS) + POSITION_INPUTS[:4] + ["fcl.ail_ro_cmd"], None, "both modelled positions and commands"),
    (list(MEASUREMENTS) + POSITION_INPUTS, "2", "--tolerance must be between 0 and 1"),
])
def test_fes_designs_linear_refuses_what_it_cannot_compute(capsys, tmp_path, inputs, tolerance, message):
    path = save_statespace(tmp_path / "f.npz", A=np.zeros((0, 0)), B=np.zeros((0, 10)), C=np.zeros((1, 0)),
                           D=np.ones((1, 10)), dt=0.0, inputs=inputs)
    args = ["designs", "linear", str(path)] + ([] if tolerance is None else ["--tolerance", tolerance])
    assert main(args) == 2
    assert message in capsys.readouterr().err


def test_a_design_without_a_state_space_filter_is_refused(capsys):
    assert main(["designs", "linear", "local_monitor"]) == 2
    assert "has no state-space filter" in capsys.readouterr().err



def test_an_fdd_statespace_record_is_read_at_its_sample_time(capsys, tmp_path):
    """A record's filter is the one its campaign would fly: discretised at the record's sample time."""
    from fes.db import shipped_database_dir

    shutil.copy(shipped_filter_path(), tmp_path / "f.npz")
    (tmp_path / "ss.xml").write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n<fesdb xmlns="urn:fes:fesdb:1" format="1.0" revision="t">\n'
        '<table name="mine"><record id="my_ss" type="fdd.statespace">'
        '<parameter name="file" value="f.npz"/><parameter name="sample_time" value="0.02" unit="s"/>'
        '<parameter name="alarm_classes" value="jam.act_ail_li"/><parameter name="threshold" value="0.004"/>'
        '</record></table></fesdb>\n')
    assert main(["designs", "linear", "my_ss", "--db", str(shipped_database_dir()), "--db", str(tmp_path / "ss.xml"),
                 "--json"]) == 0
    (fig,) = json.loads(capsys.readouterr().out)
    assert fig["design"] == "my_ss" and fig["sample_time"] == 0.02


def test_a_campaign_records_the_figures_of_the_designs_that_have_a_filter(model):
    """What the results file keeps of a design (fes.campaign.worker.design_info): the figures on the shipped
    design model for a state-space filter, why not for one the model cannot take, nothing for other designs."""
    from fes.fdd.linear_figures import design_figures
    from fes.fdd.reference.hinf import HinfGlobal
    from fes.fdd.reference.local_monitor import LocalMonitor

    rec = design_figures(HinfGlobal())
    direct = linear_figures(load_statespace(shipped_filter_path()), model).as_dict()
    assert rec["condition"]["trim"] == "trim_rcam_design"
    assert rec["structure"] == direct["structure"] and rec["panel_gain"] == pytest.approx(direct["panel_gain"])
    assert design_figures(LocalMonitor()) is None

    class Other:
        statespace_filter = StateSpaceFilter(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1)),
                                             inputs=["sen_q.measured"], source="other.npz")

    assert "the design model gives no signal 'sen_q.measured'" in design_figures(Other())["not_computed"]


@pytest.mark.parametrize("A, dt, where", [
    (np.array([[0.5]]), 0.0, "s = 0.5"),
    (np.array([[0.0]]), 0.0, "s = 0"),  # an integrator: no finite gain either
    (np.array([[1.2]]), 0.02, "|z| = 1.2"),
])
def test_an_unstable_filter_is_refused(model, A, dt, where):
    """python-control's norm of an unstable system is its L-infinity norm, finite and misleading."""
    filt = StateSpaceFilter(A, np.eye(1, 10), np.ones((1, 1)), np.zeros((1, 10)), dt=dt,
                            inputs=list(MEASUREMENTS) + POSITION_INPUTS, source="f.npz")
    with pytest.raises(UsageError, match=f"pole at .*{re.escape(where)}.*stable filters"):
        linear_figures(filt, model)


def test_what_the_figures_cannot_take_is_refused(model, capsys):
    inputs = list(MEASUREMENTS) + POSITION_INPUTS
    with pytest.raises(UsageError, match="1 outputs but 2 residual names"):
        linear_figures(StateSpaceFilter(np.zeros((0, 0)), np.zeros((0, 10)), np.zeros((1, 0)), np.ones((1, 10)),
                                        inputs=inputs, residuals=["a", "b"], source="f.npz"), model)
    with pytest.raises(UsageError, match="D has complex entries"):
        StateSpaceFilter(np.zeros((0, 0)), np.zeros((0, 10)), np.zeros((1, 0)), np.ones((1, 10)) * 1j, inputs=inputs)
    assert main(["designs", "linear", "hinf_global", "--trim", "trim_rcam_turn"]) == 2
    assert "is a turn (1.5 deg/s)" in capsys.readouterr().err
    assert main(["designs", "linear", "hinf_global", "--trim", "act_rud"]) == 2
    assert "not an initial.trim" in capsys.readouterr().err


def test_a_design_record_of_another_type_and_strict_json(capsys, tmp_path):
    """The shipped hinf_global_pl record (fdd.design) is read by its design; a filter blind to every fault has no
    gap, written null (JSON has no NaN)."""
    assert main(["designs", "linear", "hinf_global_pl", "--json"]) == 0
    (fig,) = json.loads(capsys.readouterr().out)
    assert fig["design"] == "hinf_global_pl" and fig["structure"] == [[1] * len(PANELS)]
    path = save_statespace(tmp_path / "blind.npz", A=np.zeros((0, 0)), B=np.zeros((0, 10)), C=np.zeros((1, 0)),
                           D=np.zeros((1, 10)), dt=0.0, inputs=list(MEASUREMENTS) + POSITION_INPUTS)
    assert main(["designs", "linear", str(path), "--json"]) == 0
    text = capsys.readouterr().out
    assert "NaN" not in text and "Infinity" not in text
    (fig,) = json.loads(text)
    assert fig["fault_to_noise_gap"] is None and fig["structure"] == [[0] * len(PANELS)]
