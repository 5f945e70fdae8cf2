"""``fes bench``: the JSON a user gets, its figures' consistency, and a usage error's exit code."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest


def _fes(*args):
    return subprocess.run([sys.executable, "-m", "fes.cli", *args], capture_output=True, text=True, timeout=300)


def test_bench_json_small():
    r = _fes("bench", "--runs", "6", "--duration", "0.3", "--hand-duration", "0.2", "--memory-runs", "2", "6",
             "--skip", "pseudolinear", "--json")
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    kinds = [m["measurement"] for m in report["measurements"]]
    assert kinds == ["closed_loop", "hand_numpy", "memory", "machine"]
    loop, hand, mem, mach = report["measurements"]
    fes = loop["fes"]
    assert fes["n_runs"] == 6 and fes["all_finite"]
    assert loop["flight_seconds_per_second"] == pytest.approx(6 * 0.3 / fes["wall_s"])
    assert 0.0 <= fes["system_share"] < 1.0 and fes["minor_faults"] >= 0  # the system's part of the flight
    peer = loop["peer"]
    if "error" not in peer:  # JSBSim is in the bench extra
        assert loop["ratio"] == pytest.approx(loop["flight_seconds_per_second"] / peer["flight_seconds_per_second"])
        assert peer["rate_hz"] == pytest.approx(120.0)
    assert hand["agreement"]["max_relative_difference"] < 1e-9
    assert hand["ratio"] == pytest.approx(loop["flight_seconds_per_second"] / hand["peer"]["flight_seconds_per_second"])
    assert [p["n_runs"] for p in mem["points"]] == [2, 6] and all(p["peak_rss_mb"] > 50 for p in mem["points"])
    flops = mach["flops_per_run_step"]
    assert flops["total"] > 4 * flops["rcam_evaluation"] > 0
    assert 0 < mach["fraction_of_peak"] < 1


def test_bench_usage_error():
    r = _fes("bench", "--runs", "0")
    assert r.returncode == 2 and "--runs" in r.stderr
    r = _fes("bench", "--rounds", "0")
    assert r.returncode == 2 and "--rounds" in r.stderr


def test_bench_rounds_give_medians():
    """JSBSim and the closed loop flown in turn, each size just after a JSBSim flight of its own: the figure is
    the median round's, the ratio the median of the rounds' ratios to that size's JSBSim."""
    r = _fes("bench", "--runs", "3", "4", "--duration", "0.2", "--rounds", "3", "--skip", "hand_numpy",
             "pseudolinear", "memory", "machine", "--json")
    assert r.returncode == 0, r.stderr
    loops = json.loads(r.stdout)["measurements"]
    assert [m["fes"]["n_runs"] for m in loops] == [3, 4]
    for loop in loops:
        rates = loop["fes"]["round_rates"]
        assert len(rates) == 3 and loop["flight_seconds_per_second"] == sorted(rates)[1]
        peer = loop["peer"]
        if "error" not in peer:  # JSBSim is in the bench extra
            assert len(peer["round_rates"]) == 3
            assert peer["flight_seconds_per_second"] == sorted(peer["round_rates"])[1]
            ratios = [f / p for f, p in zip(rates, peer["round_rates"])]
            assert loop["round_ratios"] == pytest.approx(ratios) and loop["ratio"] == pytest.approx(sorted(ratios)[1])
    if "error" not in loops[0]["peer"]:  # six JSBSim flights, timed apart
        assert loops[0]["peer"]["round_rates"] != loops[1]["peer"]["round_rates"]


def test_bench_sensor_rate_variant_and_pseudolinear():
    """The sensor-rate variant flies the same closed loop with every sensor at 50 Hz; the pseudo-linear figure
    compares the assessment's closed loop with python-control on the same plants."""
    from fes import bench

    db = bench.database()
    over = bench.sensor_overrides(db, bench.SCENARIO, 0.02)
    assert len(over) == 25 and set(over.values()) == {0.02} and all(k.startswith("sen_") for k in over)
    r = _fes("bench", "--runs", "4", "--duration", "0.2", "--skip", "jsbsim", "hand_numpy", "pseudolinear", "memory",
             "machine", "--sensor-rate", "50", "--unlogged", "--json")
    assert r.returncode == 0, r.stderr
    loop, bare, variant = json.loads(r.stdout)["measurements"]
    assert variant["measurement"] == "closed_loop_sensor_rate" and variant["fes"]["sensor_sample_time_s"] == 0.02
    assert variant["fes"]["all_finite"] and loop["fes"]["sensor_sample_time_s"] is None
    assert bare["measurement"] == "closed_loop_unlogged" and not bare["fes"]["logged"] and loop["fes"]["logged"]
    assert bare["fes"]["all_finite"] and bare["logging_share"] == pytest.approx(
        1 - loop["flight_seconds_per_second"] / bare["flight_seconds_per_second"])
    pl = bench.pseudolinear(n_plants=3, duration=0.1, control_plants=2)
    assert pl["plants"] == 3 and pl["states"] == 14 and pl["fes"]["all_finite"]
    assert pl["speedup"] == pytest.approx(pl["python_control"]["per_plant_step_s"] / pl["fes"]["per_plant_step_s"])


def test_unlogged_figures_pair_each_round():
    """The unlogged flights against the same rounds' JSBSim flights and logged flights: medians of the pairs."""
    from fes.bench import _unlogged

    logged = [{"flight_seconds_per_second": r} for r in (90.0, 60.0, 80.0)]
    bare = [{"flight_seconds_per_second": r} for r in (100.0, 80.0, 100.0)]
    peers = [{"flight_seconds_per_second": r} for r in (10.0, 5.0, 8.0)]
    m = _unlogged(logged, bare, peers)
    assert m["flight_seconds_per_second"] == 100.0  # the lower of the middle two
    assert m["round_ratios"] == pytest.approx([10.0, 16.0, 12.5]) and m["ratio"] == pytest.approx(12.5)
    assert m["round_logging_shares"] == pytest.approx([0.1, 0.25, 0.2]) and m["logging_share"] == pytest.approx(0.2)
    assert "ratio" not in _unlogged(logged, bare, [{"error": "no jsbsim"}] * 3)


def test_plant_grid_agrees_with_python_control():
    """Like for like: the grid's plants alone in the engine and in python-control (c2d, forced_response) give
    the same outputs to RK4's error and the log's float32, and the figure is the median of the rounds'
    per-plant-step ratios."""
    from fes import bench

    grid = bench.plant_grid(n_plants=3, duration=8.0, control_plants=2, repeats=3)
    assert grid["plants"] == 3 and grid["python_control"]["plants_timed"] == 2
    assert grid["max_difference_relative_to_peak"] < 1e-6
    assert len(grid["round_ratios"]) == 3 and grid["speedup"] == sorted(grid["round_ratios"])[1]
    one = bench.plant_grid(n_plants=3, duration=8.0, control_plants=2, repeats=1)
    assert one["speedup"] == pytest.approx(one["python_control"]["per_plant_step_s"] / one["fes"]["per_plant_step_s"])
    # FES's time is the whole run call (its set-up and its logs' allocation too), the loop's alone beside it
    assert one["fes"]["wall_s"] > one["fes"]["loop_wall_s"] > 0
