"""The disturbance diagnosis in the figures of merit (MRFDI's third class): not a false alarm, not a detection,
and in a scenario whose requirement says ``disturbance`` the correct classification. A synthetic results file
with a known answer per run."""

from __future__ import annotations

import numpy as np
import pytest

from fes.fom.assessment import assess
from fes.fom.faults import is_disturbance

from fom_support import actuator, design, fault, pulse, requirement, scenario, write_results

ACT, SEN, DIST = 0, 1, 2  # alarm classes of the classifying design


@pytest.fixture(scope="module")
def assessed(tmp_path_factory):
    path = tmp_path_factory.mktemp("fom") / "results.h5"
    ev = []
    # "dist" (requirement disturbance = 1), runs 0..3
    ev += pulse(0, 10.0, alarm=DIST)                                  # classified
    ev += pulse(1, 10.0, alarm=ACT)                                   # taken for a fault: a false alarm
    ev += []                                                          # run 2: silent, not classified
    ev += pulse(3, 10.0, alarm=DIST) + pulse(3, 12.0, alarm=SEN)      # both: a false alarm, not classified
    # "jam" (a fault at 10 s, window 5 s), runs 4..5
    ev += pulse(4, 5.0, 6.0, alarm=DIST) + pulse(4, 11.0, alarm=ACT)  # no false alarm, detected 1 s after onset
    ev += pulse(5, 11.0, alarm=DIST)                                  # a disturbance is no detection: missed
    # "free" (an ordinary fault-free scenario), run 6
    ev += pulse(6, 8.0, alarm=DIST)                                   # no false alarm, no classification scored
    # the design without a disturbance class ("any"), same runs
    ev += pulse(0, 10.0, design=1) + pulse(4, 11.0, design=1)
    dist = scenario("dist", 4, requirements=[requirement("req_dist", masking_time=2.0, disturbance=1.0)])
    jam = scenario("jam", 2, members=[actuator(), fault("f_jam", position=0.05)],
                   requirements=[requirement("req_jam", detection_window=5.0, masking_time=2.0)])
    free = scenario("free", 1, requirements=[requirement("req_free", masking_time=2.0)])
    designs = [design("mrfdi", ("actuator.act_x", "sensor.sen_x", "disturbance")), design("plain", ("any",))]
    write_results(path, [dist, jam, free], designs, ev, masking_time=1.0)
    return assess(path)


def test_the_disturbance_class_is_recognised():
    assert is_disturbance("disturbance") and is_disturbance("disturbance.gust")
    assert not is_disturbance("fault.act_ail_li") and not is_disturbance("any")


def test_a_disturbance_diagnosis_is_neither_a_false_alarm_nor_a_detection(assessed):
    dr = assessed.runs["mrfdi"]
    np.testing.assert_array_equal(dr.false_alarms, [0, 1, 0, 1, 0, 0, 0])
    np.testing.assert_array_equal(dr.detected, [False] * 4 + [True, False, False])
    np.testing.assert_allclose(dr.detection_time[4], 1.0)
    assert dr.missed[5]


def test_in_a_disturbance_scenario_it_is_the_correct_classification(assessed):
    dr = assessed.runs["mrfdi"]
    np.testing.assert_array_equal(dr.classified[:4], [1.0, 0.0, 0.0, 0.0])
    assert np.isnan(dr.classified[4:]).all()
    doc = next(d for d in assessed.document["designs"] if d["id"] == "mrfdi")
    st = doc["scenarios"]["dist"]
    assert (st["disturbance_classified"]["k"], st["disturbance_classified"]["n"]) == (1, 4)
    assert st["false_alarm_runs"]["k"] == 2
    assert st["cells"]["isolation"]["status"] == "not met"
    assert st["cells"]["isolation"]["value"] == "1/4 disturbance"
    assert doc["scenarios"]["free"]["disturbance_classified"] is None
    assert doc["scenarios"]["free"]["false_alarm_runs"]["k"] == 0
    rows = {r["run"]: r for r in assessed.per_run("mrfdi")}
    assert rows[0]["classified"] is True and rows[2]["classified"] is False and rows[6]["classified"] is None


def test_a_design_without_the_class_scores_as_before(assessed):
    dr = assessed.runs["plain"]
    np.testing.assert_array_equal(dr.false_alarms, [1, 0, 0, 0, 0, 0, 0])
    assert np.isnan(dr.classified).all()
    doc = next(d for d in assessed.document["designs"] if d["id"] == "plain")
    assert doc["scenarios"]["dist"]["disturbance_classified"] is None
    assert doc["scenarios"]["dist"]["cells"]["isolation"]["status"] == "n/a"


def test_the_confusion_matrix_has_a_row_for_the_disturbance(assessed):
    """The gust runs are a situation of their own, not fault-free flights: their row is "disturbance"."""
    c = next(d for d in assessed.document["designs"] if d["id"] == "mrfdi")["confusion"]
    rows = dict(zip(c["rows"], c["counts"]))
    assert set(c["rows"]) == {"disturbance", "none", "solid_jam.act_x"} and sum(rows["disturbance"]) == 4
    assert sum(rows["none"]) == 1  # the ordinary fault-free scenario's run
