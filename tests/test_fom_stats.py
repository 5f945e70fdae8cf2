"""Campaign statistics: Clopper-Pearson bounds (one- and two-sided, zero events), Poisson rate bounds,
detection-time statistics, robustness breakdown and cost, against independent formulas."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import beta

from fes.fom.assessment import assess
from fes.fom.stats import clopper_pearson, poisson_upper, rate, time_stats

from fom_support import design, fault, pulse, requirement, scenario, write_results


@pytest.mark.parametrize("n", [1, 5, 20, 100, 509])
def test_zero_events_one_sided_upper_bound(n):
    _, up = clopper_pearson(0, n, sided="upper")
    assert up == pytest.approx(1 - 0.05 ** (1 / n), rel=1e-9)


def test_zero_events_rule_of_three_and_two_sided_end():
    n = 1000
    assert clopper_pearson(0, n, sided="upper")[1] * n == pytest.approx(3.0, rel=0.01)   # "about 3/N"
    lo, hi = clopper_pearson(0, n, sided="two")
    assert lo == 0.0 and hi * n == pytest.approx(3.69, rel=0.01)                          # "about 3.69/N"


@pytest.mark.parametrize("k,n", [(1, 10), (5, 10), (3, 47), (10, 10)])
def test_two_sided_interval_is_the_beta_quantiles(k, n):
    """The exact interval: lower = Beta(0.025; k, n-k+1), upper = Beta(0.975; k+1, n-k)."""
    lo, hi = clopper_pearson(k, n, sided="two")
    exp_lo = 0.0 if k == 0 else beta.ppf(0.025, k, n - k + 1)
    exp_hi = 1.0 if k == n else beta.ppf(0.975, k + 1, n - k)
    assert lo == pytest.approx(exp_lo, rel=1e-7) and hi == pytest.approx(exp_hi, rel=1e-7)


def test_published_values():
    # textbook values of the exact 95 % interval for 5 events in 10 trials and for 0 in 10
    lo, hi = clopper_pearson(5, 10)
    assert (round(lo, 4), round(hi, 4)) == (0.1871, 0.8129)
    assert round(clopper_pearson(0, 10)[1], 4) == 0.3085


def test_rate_document_and_empty():
    r = rate(0, 20)
    assert r["rate"] == 0.0 and r["upper95_one_sided"] == pytest.approx(1 - 0.05 ** (1 / 20))
    assert r["ci95_two_sided"][0] == 0.0
    empty = rate(0, 0)
    assert empty["rate"] is None and empty["upper95_one_sided"] is None
    with pytest.raises(ValueError):
        clopper_pearson(3, 2)


def test_poisson_upper_bound():
    assert poisson_upper(0, 1.0) == pytest.approx(-np.log(0.05), rel=1e-9)      # 2.996 events
    assert poisson_upper(0, 10.0) == pytest.approx(-np.log(0.05) / 10, rel=1e-9)
    # k = 1: the rate mu with P(X <= 1 | mu) = 0.05, i.e. exp(-mu) (1 + mu) = 0.05
    mu = poisson_upper(1, 1.0)
    assert np.exp(-mu) * (1 + mu) == pytest.approx(0.05, rel=1e-7)
    assert np.isnan(poisson_upper(0, 0.0))


def test_time_statistics():
    s = time_stats([1.0, 2.0, 3.0, 4.0, np.nan])
    assert s["n"] == 4 and s["mean"] == 2.5 and s["min"] == 1.0 and s["max"] == 4.0
    assert s["std"] == pytest.approx(np.sqrt(5 / 3))          # sample std, ddof = 1
    assert s["p50"] == 2.5 and s["p5"] == pytest.approx(1.15) and s["p95"] == pytest.approx(3.85)
    assert time_stats([])["mean"] is None
    assert time_stats([0.7])["std"] is None and time_stats([0.7])["mean"] == 0.7  # one time: no spread measured


def test_robustness_breakdown_and_cost(tmp_path):
    n = 8
    mass = np.array([100e3, 110e3, 120e3, 130e3, 140e3, 150e3, 125e3, 105e3])
    onset = np.full(n, 10.0)
    # heavier aircraft detected later: detection time 1 s below 125 t, 3 s above; the heaviest missed
    det = {i: 10.0 + (1.0 if mass[i] < 125e3 else 3.0) for i in range(n) if mass[i] < 150e3}
    ev = [e for i, t in det.items() for e in pulse(i, t)]
    sc = scenario("jam", n, members=[fault("f", onset=10.0), {"id": "rcam", "type": "aircraft.rcam",
                                                              "parameters": {"mass": {"value": 120e3, "dimension": "mass"}},
                                                              "links": []}],
                  requirements=[requirement(detection_window=5.0)],
                  parameters={"rcam.mass": mass, "f.onset": onset})
    path = write_results(tmp_path / "r.h5", [sc], [design("mon", cost={"states": 3, "inputs": 4, "outputs": 1})], ev,
                         design_timings=[(0, 0, 2.0, 8, 1000), (1, 0, 1.0, 2, 500)])
    a = assess(path)
    d = a.document["designs"][0]
    rb = {e["parameter"]: e for e in d["robustness"]["jam"]}
    assert set(rb) == {"rcam.mass"}          # the onset does not vary
    bins = rb["rcam.mass"]["bins"]
    assert [b["runs"] for b in bins] == [2, 2, 2, 2]
    assert bins[0]["detection_time_s"]["mean"] == pytest.approx(1.0)
    assert bins[-1]["missed"] == 1 and bins[-1]["detection_time_s"]["mean"] == pytest.approx(3.0)
    c = d["cost"]
    assert (c["states"], c["inputs"], c["outputs"]) == (3, 4, 1)
    assert c["time_per_step_per_run_s"] == pytest.approx(3.0 / (8 * 1000 + 2 * 500))
