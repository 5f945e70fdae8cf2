"""Designs in a worker process: same results, and a design that raises, crashes or hangs fails only its runs."""

import sys

import numpy as np
import pytest

from fdd_support import DESIGNS, fixture_db, run_scenario
from fes.errors import UsageError
from fes.fdd import Bus, DesignBlock
from fes.fdd.isolation import IsolatedDesign, pack, unpack
from fes.graph.block import BlockContext, Params


def block(design, n=2):
    return DesignBlock(Params(), BlockContext("iso", n, 0.01, run_indices=np.arange(n)), design,
                       bus=Bus.from_signals("b", ["cmd.y", "act.y"]))


def feed(blk, steps, n=2):
    rng = np.random.default_rng(0)
    outs = []
    for k in range(steps):
        u = rng.normal(0, 0.1, (n, 2))
        outs.append(blk.output(k * 0.02, None, {}, {"in1": u[:, 0], "in2": u[:, 1]}))
    return outs


def test_isolated_design_gives_the_in_process_results_bit_for_bit(tmp_path):
    """Residuals and alarms; and the thresholds an adaptive design, or a rule of its own, applied (the report
    draws them), which the worker sends back with each step's outputs."""
    record = """
    <record id="{0}_{2}" type="fdd.design">
      <parameter name="plugin" value="{designs}:{1}"/>
      <parameter name="isolation" value="{2}"/>
      <link role="bus" to="bus_fixture"/>
    </record>"""
    records = [record.format(rid, cls, where, designs=DESIGNS)
               for rid, cls in (("d_adaptive", "AdaptiveMonitor"), ("d_own", "OwnRule"))
               for where in ("inprocess", "process")]
    rules = tmp_path / "rules.xml"
    rules.write_text('<?xml version="1.0" encoding="UTF-8"?>\n<fesdb xmlns="urn:fes:fesdb:1" format="1.0" '
                     f'revision="t">\n  <table name="rules">{"".join(records)}\n  </table>\n</fesdb>\n')
    members = ["d_inprocess", "d_isolated", "d_adaptive_inprocess", "d_adaptive_process", "d_own_inprocess",
               "d_own_process"]
    thresholds = [f"{d}_{where}.thresholds" for d in ("d_adaptive", "d_own") for where in ("inprocess", "process")]
    _, graph, seen = run_scenario(fixture_db(rules), members, n_runs=2, duration=1.0, unit_points="random",
                                  observe=["d_inprocess.residuals", "d_isolated.residuals", "d_isolated.alarms",
                                           "d_inprocess.alarms", *thresholds])
    isolated = [graph.blocks[m].design for m in members[1::2]]
    try:
        iso = isolated[0]
        assert all(isinstance(d, IsolatedDesign) and d.pid is not None for d in isolated)
        assert (iso.name, iso.version, tuple(iso.inputs)) == ("tracking_monitor", "1.2", ("cmd.y", "act.y"))
        np.testing.assert_array_equal(seen["d_isolated.residuals"], seen["d_inprocess.residuals"])
        np.testing.assert_array_equal(seen["d_isolated.alarms"], seen["d_inprocess.alarms"])
        assert seen["d_inprocess.alarms"].any()  # the comparison covers alarms that fire
        for inprocess, process in zip(thresholds[::2], thresholds[1::2]):
            applied = seen[inprocess]
            assert np.isfinite(applied).all() and np.ptp(applied[0]) > 0 and np.ptp(applied[:, -1]) > 0, inprocess
            assert seen[process].tobytes() == applied.tobytes(), process  # (per run and sample, not NaN)
        assert graph.blocks["d_own_process"].applies_thresholds  # (sets_threshold, as the worker's design says)
    finally:
        for d in isolated:
            d.close()


def test_an_isolated_designs_code_is_imported_in_the_worker_only(tmp_path):
    f = tmp_path / "untrusted.py"
    f.write_text(DESIGNS.read_text())
    d = IsolatedDesign(f"{f}:TrackingMonitor", timeout=30)
    try:
        blk = block(d)
        blk.initial_discrete()
        feed(blk, 3)
        assert blk.failures == [None, None] and d.name == "tracking_monitor"
        assert not [m for m in list(sys.modules.values()) if getattr(m, "__file__", None) == str(f)]
    finally:
        d.close()


@pytest.mark.parametrize("name, kind, text", [
    ("RaisesLater", "exception", "ZeroDivisionError: gain table ran out"),
    ("Crashes", "crashed", "the worker process died during step (exit code 3)"),
])
def test_raise_and_crash_fail_only_the_designs_runs(name, kind, text):
    d = IsolatedDesign(f"{DESIGNS}:{name}", timeout=30)
    blk = block(d)
    blk.initial_discrete()
    outs = feed(blk, 60)
    assert [f.kind for f in blk.failures] == [kind, kind]
    assert text in blk.failures[0].message
    assert outs[-1]["failed"].tolist() == [1.0, 1.0] and outs[10]["failed"].tolist() == [0.0, 0.0]
    d.close()


def test_a_hanging_design_is_stopped_after_its_timeout():
    d = IsolatedDesign(f"{DESIGNS}:Hangs", timeout=1.0)
    blk = block(d)
    blk.initial_discrete()
    feed(blk, 15)
    assert [f.kind for f in blk.failures] == ["timeout", "timeout"]
    assert "no answer to step within 1 s" in blk.failures[0].message
    assert not d._proc.is_alive()


def test_the_start_has_its_own_timeout(tmp_path):
    """A worker has a minute to start (importing FES on a loaded machine takes seconds), whatever the steps'
    timeout; a design whose module never finishes importing is stopped after the start's own timeout."""
    slow = tmp_path / "slow.py"
    slow.write_text("import time\n\ntime.sleep(60)\n")
    with pytest.raises(UsageError, match="no answer to start within 0.5 s; the worker was stopped"):
        IsolatedDesign(f"{slow}:Slow", timeout=30, start_timeout=0.5)


def test_a_design_that_cannot_be_loaded_is_a_usage_error():
    with pytest.raises(UsageError, match="in a worker process: UsageError: no design named 'no_such'"):
        IsolatedDesign("no_such", timeout=30)


def test_messages_carry_numbers_only():
    import json
    import struct

    a = np.arange(6.0).reshape(2, 3)
    header, arrays = unpack(pack({"op": "step", "t": 0.5}, [a, np.array([True, False])]))
    assert header == {"op": "step", "t": 0.5} and np.array_equal(arrays[0], a) and arrays[1].dtype == bool
    for meta in (["|O", [1]], ["<U3", [1]], ["|V8", [1]]):  # objects (pickles), text, raw records: refused
        head = json.dumps({"arrays": [meta]}).encode()
        with pytest.raises(ValueError, match="only numbers and booleans"):
            unpack(struct.pack("<I", len(head)) + head + b"\0" * 64)
    head = json.dumps({"arrays": [["<f8", [1000]]]}).encode()
    with pytest.raises(ValueError, match="malformed array size"):  # claims more data than it sends
        unpack(struct.pack("<I", len(head)) + head + b"\0" * 8)


def test_an_isolated_design_keeps_its_evaluation():
    """What the report reads to draw thresholds: kalman_cusum's 'cusum' through the worker process too."""
    from fes.fdd.registry import design_from_spec

    isolated = design_from_spec("kalman_cusum", isolate=True)
    try:
        assert isolated.evaluation == "cusum" == design_from_spec("kalman_cusum").evaluation
        # and the settings' bounds, which the block checks the record's values against
        def bounds(d):
            return {k: (s.minimum, s.maximum, s.positive) for k, s in d.settings.items()}

        assert bounds(isolated) == bounds(design_from_spec("kalman_cusum"))
        assert isolated.settings["noise_floor"].bounds == "> 0 deg"
    finally:
        isolated.close()
