"""Campaign statistics: rates with Clopper-Pearson intervals, false alarms per flight hour, detection-time
statistics, the robustness breakdown over uncertain parameters, and design cost.

Rates (false-alarm rate, missed-detection rate, detection rate) come with two exact Clopper-Pearson
intervals from :func:`scipy.stats.binomtest`: the **two-sided 95 %** interval, and the **one-sided 95 % upper
bound** (the bound to quote for "the rate is at most"). With zero events in N runs the one-sided upper bound
is 1 - 0.05^(1/N) (about 3/N) and the two-sided interval's upper end about 3.69/N. False alarms per flight
hour divide the false-alarm events by the exposure (fault-free flight time after the masking time, in
hours) with the exact one-sided 95 % Poisson upper bound chi2(0.95, 2k + 2) / 2 / hours.
"""

from __future__ import annotations

import numpy as np
from scipy import stats as sps

from .events import DesignRuns
from .faults import EXCITATION_UNKNOWN

CONFIDENCE = 0.95
PERCENTILES = (5, 50, 95)


def clopper_pearson(k: int, n: int, confidence: float = CONFIDENCE, sided: str = "two") -> tuple[float, float]:
    """Exact binomial confidence interval for k events in n trials.

    Parameters
    ----------
    sided:
        ``"two"``: the two-sided interval (each tail (1 - confidence) / 2); ``"upper"``: the one-sided
        interval [0, upper]; ``"lower"``: [lower, 1].

    Returns ``(nan, nan)`` when ``n`` is 0.
    """
    if n <= 0:
        return (np.nan, np.nan)
    if not 0 <= k <= n:
        raise ValueError(f"k must be within 0..n, got k={k}, n={n}")
    alternative = {"two": "two-sided", "upper": "less", "lower": "greater"}[sided]
    ci = sps.binomtest(int(k), int(n), alternative=alternative).proportion_ci(confidence, method="exact")
    return (float(ci.low), float(ci.high))


def rate(k: int, n: int) -> dict:
    """A rate with its point estimate and both Clopper-Pearson intervals (95 %)."""
    lo, hi = clopper_pearson(k, n, sided="two")
    _, up = clopper_pearson(k, n, sided="upper")
    return {"k": int(k), "n": int(n), "rate": (k / n) if n else None,
            "ci95_two_sided": [_f(lo), _f(hi)], "upper95_one_sided": _f(up)}


def poisson_upper(k: int, exposure: float, confidence: float = CONFIDENCE) -> float:
    """One-sided exact upper bound of a Poisson rate: k events over ``exposure`` (any unit of time)."""
    if exposure <= 0:
        return np.nan
    return float(sps.chi2.ppf(confidence, 2 * k + 2) / 2.0 / exposure)


def time_stats(times) -> dict:
    """Mean, min, max, sample std (ddof = 1, as the seed paper's table; None for a single time) and percentiles
    of detection times."""
    t = np.asarray(times, dtype=float)
    t = t[np.isfinite(t)]
    out = {"n": int(t.size)}
    if t.size == 0:
        out.update(mean=None, min=None, max=None, std=None, **{f"p{p}": None for p in PERCENTILES})
        return out
    out.update(mean=float(t.mean()), min=float(t.min()), max=float(t.max()),
               std=float(t.std(ddof=1)) if t.size > 1 else None)
    for p, v in zip(PERCENTILES, np.percentile(t, PERCENTILES)):
        out[f"p{p}"] = float(v)
    return out


def _f(v):
    return None if v is None or not np.isfinite(v) else float(v)


def summary(dr: DesignRuns) -> dict:
    """The campaign statistics of one design over the runs of ``dr`` (one scenario, or a selection). The
    detection figures (detections, missed detections, detection and isolation times, excitation, estimation)
    are over the faulty runs whose faults the design addresses (``addressed_runs``)."""
    ok = dr.scored
    n_ok = int(ok.sum())
    n_faulty = int((dr.faulty & ok).sum())
    addressed = dr.addressed & ok  # the runs of the detection figures
    n_addressed = int(addressed.sum())
    fa_runs = int((dr.false_alarms[ok] > 0).sum())
    fa_events = int(dr.false_alarms[ok].sum())
    hours = float(dr.exposure_s[ok].sum()) / 3600.0
    det = int(dr.detected[addressed].sum())
    missed = int(dr.missed[addressed].sum())
    iso = dr.isolated[addressed]
    iso_known = np.isfinite(iso)
    excluded = {}
    for s in dr.status[~ok]:
        excluded[str(s)] = excluded.get(str(s), 0) + 1
    no_exc = addressed & (dr.excited == 0)
    unknown_exc = addressed & (dr.excited == EXCITATION_UNKNOWN)
    out = {
        "runs": int(len(dr)), "scored": n_ok, "excluded": excluded,
        "faulty_runs": n_faulty, "fault_free_runs": n_ok - n_faulty, "addressed_runs": n_addressed,
        "false_alarm_runs": rate(fa_runs, n_ok),
        "false_alarm_events": fa_events,
        "exposure_h": hours,
        "false_alarms_per_hour": (fa_events / hours) if hours > 0 else None,
        "false_alarms_per_hour_upper95": _f(poisson_upper(fa_events, hours)) if hours > 0 else None,
        "detections": rate(det, n_addressed),
        "missed_detections": rate(missed, n_addressed),
        "detection_time_s": time_stats(dr.detection_time[addressed]),
        "isolation": rate(int((iso[iso_known] > 0.5).sum()), int(iso_known.sum())) if iso_known.any() else None,
        "isolation_time_s": time_stats(dr.isolation_time[addressed]) if iso_known.any() else None,
        "not_excited_runs": [int(r) for r in dr.run[no_exc]],
        "excitation_unknown_runs": int(unknown_exc.sum()),
        "missed_not_excited": int((dr.missed & no_exc).sum()),
        "disturbance_classified": None,
    }
    if dr.classified is not None:
        cl = dr.classified[ok]
        known = np.isfinite(cl)
        if known.any():
            out["disturbance_classified"] = rate(int((cl[known] > 0.5).sum()), int(known.sum()))
    if dr.estimation_rms is not None and dr.estimate_names:
        est = {}
        for k, name in enumerate(dr.estimate_names):
            e = dr.estimation_rms[addressed, k]
            e = e[np.isfinite(e)]
            est[name] = {"n": int(e.size), "mean_rms": float(e.mean()) if e.size else None,
                         "max_rms": float(e.max()) if e.size else None}
        out["estimation"] = est
    else:
        out["estimation"] = None
    out["tracking"] = None
    if dr.tracking is not None:
        e = dr.tracking[ok]
        known = np.isfinite(e)
        if known.any():
            worst = int(np.argmax(np.where(known, e, -np.inf)))
            out["tracking"] = {"n": int(known.sum()), "mean": float(e[known].mean()), "max": float(e[worst]),
                               "worst_run": int(dr.run[ok][worst])}
    return out


def confusion(dr: DesignRuns) -> dict:
    """Confusion matrix over scored runs: true situation (the fault's label; ``none`` when fault-free, and
    ``disturbance`` in a disturbance scenario) x first alarm raised."""
    ok = dr.scored
    label = dr.label[ok]
    if dr.disturbance is not None:  # a gust is a situation of its own, not a fault-free flight
        label = np.where(dr.disturbance[ok] & (label == "none"), "disturbance", label)
    rows = sorted(set(label))
    cols = sorted(set(dr.first_alarm[ok]))
    counts = {r: {c: 0 for c in cols} for r in rows}
    for r, c in zip(label, dr.first_alarm[ok]):
        counts[r][c] += 1
    return {"rows": rows, "columns": cols, "counts": [[counts[r][c] for c in cols] for r in rows]}


# -- cost -------------------------------------------------------------------------------------------------


def cost(res, design: int) -> dict:
    """Filter states, inputs, outputs (as the design declares them) and measured time per step per run (s)."""
    declared = res.design(design)["cost"] or {}
    dt = res.design_timings
    out = {k: declared.get(k) for k in ("states", "inputs", "outputs")}
    out["declared"] = declared
    if dt and len(dt.get("design", ())):
        sel = np.asarray(dt["design"]) == design
        work = float(np.sum(np.asarray(dt["steps"], float)[sel] * np.asarray(dt["n_runs"], float)[sel]))
        sec = float(np.sum(np.asarray(dt["seconds"], float)[sel]))
        out["seconds"] = sec
        out["time_per_step_per_run_s"] = sec / work if work > 0 else None
    else:
        out["seconds"] = None
        out["time_per_step_per_run_s"] = None
    return out


# -- robustness -------------------------------------------------------------------------------------------


def robustness(res, dr: DesignRuns, scenario: str, bins: int = 4) -> list[dict]:
    """Figures of one scenario broken down over each sampled scalar parameter, in equal-count bins.

    Returns one entry per parameter that varies over the scenario's scored runs: its name, the bin edges (SI)
    and, per bin, the runs, false-alarm runs, missed detections and the detection-time statistics.
    """
    sc = res.scenarios[scenario]
    here = (dr.scenario == scenario) & dr.scored
    if not here.any():
        return []
    rows = res.rows_in(scenario, dr.run[here])
    sub = dr.select(here)
    out = []
    for name in sorted(sc.parameters):
        v = np.asarray(sc.parameters[name], dtype=float)
        if v.ndim != 1:
            continue
        x = v[rows]
        fin = np.isfinite(x)
        if fin.sum() < 2 or np.nanmax(x) == np.nanmin(x):
            continue
        uniq = np.unique(x[fin])
        if uniq.size <= bins:  # a few levels (a grid or a choice): one bin per level
            lows = highs = uniq
            idx = np.searchsorted(uniq, x)
        else:
            edges = np.quantile(x[fin], np.linspace(0, 1, bins + 1))
            lows, highs = edges[:-1], edges[1:]
            idx = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, bins - 1)
        entries = []
        for b in range(len(lows)):
            mask = fin & (idx == b)
            if not mask.any():
                continue
            part = sub.select(mask)
            addressed = part.addressed  # the detection figures: of the faults the design addresses
            entries.append({
                "low": float(lows[b]), "high": float(highs[b]), "runs": int(mask.sum()),
                "false_alarm_runs": int((part.false_alarms > 0).sum()), "faulty_runs": int(part.faulty.sum()),
                "missed": int(part.missed.sum()), "detection_time_s": time_stats(part.detection_time[addressed]),
            })
        out.append({"parameter": name, "bins": entries})
    return out
