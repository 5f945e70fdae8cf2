"""Per-run figures of merit: false alarms, detection, missed detection, isolation, estimation, excitation.

Definitions (``docs/fom.md``; REFERENCE section 5), for a run with fault onset t_f (``inf`` when fault-free),
masking time t_mask, detection window T_req and end t_end, from the alarm edges the campaign recorded at each
design's own sample times:

- the design's alarm is the OR of its fault alarm classes: every class but the ``disturbance`` diagnosis
  (:func:`.faults.is_disturbance`), which says that healthy actuators and sensors meet a disturbance. A
  **false alarm** is a rising edge of that alarm in [t_mask, t_f) (faulty run) or [t_mask, t_end]
  (fault-free run); an alarm raised during the masking time and still high at t_mask counts as one false
  alarm at t_mask. A latched alarm is one event.
- a **true detection** is the first rising edge of any fault alarm class in [t_f, t_f + T_req]; the detection
  time is t_alarm - t_f, with the design's sample time as its resolution. An alarm already high at t_f (a
  false alarm that never cleared) detects nothing.
- a **missed detection** is a faulty run of a fault the design addresses without a true detection.
- **isolation**: among the rising edges in the window of the alarm classes that name a fault (not ``any``),
  the first sample's classes all name an active fault of the run; the isolation time is that of the first
  edge of a class that names it.
- **classification** of a disturbance: in a scenario whose requirement says ``disturbance``, a run of a design
  with a disturbance class is correctly classified when that class rises in [t_mask, t_end] and no fault
  alarm does (a false alarm).
- **estimation**: where a design outputs estimates and an estimate's name matches a fault parameter, the
  RMS error of the logged estimate against the parameter's per-run value from the detection to the end.
- **tracking**: where the requirement sets one, the largest deviation of a logged signal from its reference
  after the onset (:func:`tracking_error`): the flight a closed-loop design keeps. A property of the run, so of
  the closed-loop design in it.
- runs whose simulation diverged or failed, and runs in which the design failed, are excluded and counted;
  so is a scenario's nominal run where the scenario has sampled runs (the reference, not a draw).

Every figure is computed for all runs of a design at once (numpy over the event table).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .faults import DETECT_ONLY, RunFaults, alarm_addresses, excitation, is_disturbance, per_row, run_faults
from .requirements import Requirement, scenario_requirement
from .results import CampaignResults

SCORED = "scored"
#: the status of a nominal run where its scenario has sampled runs: the reference the figures draw the draws
#: against (nominal parameters, noise and turbulence off), not one of the Monte Carlo's draws, so not scored;
#: its own figures are computed (``fes fom --runs``)
NOMINAL = "nominal"
#: times closer than this (s) are the same instant (edges are timed at k times a step in floating point)
EPS = 1e-9


@dataclass
class Context:
    """Per run id of a campaign, what scoring needs besides the alarms: onset, window, masking, end, labels.

    Arrays have one entry per run id (``n_runs``); ``faults`` and ``requirements`` are per scenario.
    """

    t_f: np.ndarray
    window: np.ndarray
    t_mask: np.ndarray
    t_end: np.ndarray
    label: np.ndarray
    excited: np.ndarray
    faults: dict[str, RunFaults]
    requirements: dict[str, Requirement]
    notes: list[str] = field(default_factory=list)
    #: per run id: its scenario's requirement says ``disturbance`` (the correct diagnosis is a disturbance)
    disturbance: np.ndarray | None = None
    #: per run id: the largest tracking error of its scenario's requirement (:func:`tracking_error`; NaN where
    #: the requirement sets none or the signals were not logged)
    tracking: np.ndarray | None = None

    @property
    def faulty(self) -> np.ndarray:
        return np.isfinite(self.t_f)


def context(res: CampaignResults) -> Context:
    """Onsets, windows and labels of every run, from the scenarios' fault and requirement records."""
    n = res.n_runs
    t_f = np.full(n, np.inf)
    window = np.full(n, np.inf)
    t_mask = np.full(n, res.masking_time)
    t_end = np.full(n, np.nan)
    label = np.full(n, "none", dtype=object)
    excited = np.full(n, np.nan)
    disturbance = np.zeros(n, dtype=bool)
    tracking = np.full(n, np.nan)
    faults, reqs, notes = {}, {}, []
    for sid, sc in res.scenarios.items():
        rf = run_faults(sc)
        req = scenario_requirement(sc)
        faults[sid], reqs[sid] = rf, req
        runs = np.asarray(sc.runs, dtype=np.int64)
        t_f[runs] = rf.t_f
        window[runs] = req.window(sc, rf)
        if req.masking_time is not None:
            t_mask[runs] = req.masking_time
        t_end[runs] = sc.duration
        disturbance[runs] = req.disturbance
        label[runs] = rf.labels()
        end = np.minimum(rf.t_f + window[runs], sc.duration)

        def command(signal, rows, _sid=sid):
            return res.traces(_sid, signal, rows)

        ex, why = excitation(sc, rf, end, req.excitation_threshold, command)
        excited[runs] = ex
        notes.extend(f"scenario {sid}: {w}" for w in why)
        tracking[runs], why = tracking_error(sc, req, rf.t_f, t_mask[runs], command)
        notes.extend(f"scenario {sid}: {w}" for w in why)
    return Context(t_f, window, t_mask, t_end, label, excited, faults, reqs, notes, disturbance, tracking)


def tracking_error(sc, req: Requirement, t_f: np.ndarray, t_mask: np.ndarray, trace) -> tuple[np.ndarray, list[str]]:
    """Per row of scenario ``sc``: the largest ``|signal - reference|`` of the requirement's tracking over the
    logged samples from the onset ``t_f`` (from ``t_mask`` in a fault-free row) to the end; without a
    reference, the signal's value at the first of those samples. NaN everywhere where the requirement sets no
    tracking or a signal was not logged (and why, in the notes)."""
    out = np.full(sc.n_rows, np.nan)
    if req.tracking_signal is None or req.tracking_error is None or sc.n_rows == 0:
        return out, []
    names = [req.tracking_signal] + ([req.tracking_reference] if req.tracking_reference else [])
    missing = [n for n in names if n not in sc.trace_names]
    if missing:
        return out, [f"the tracking error is not scored: {', '.join(missing)} not logged (the campaign's log)"]
    rows = np.arange(sc.n_rows)
    t = np.asarray(sc.time, dtype=float)
    y = np.asarray(trace(names[0], rows), dtype=float).reshape(sc.n_rows, len(t), -1)[:, :, 0]
    start = np.where(np.isfinite(t_f), t_f, t_mask)
    after = t[None, :] >= start[:, None] - EPS
    first = np.argmax(after, axis=1)
    if len(names) > 1:
        ref = np.asarray(trace(names[1], rows), dtype=float).reshape(sc.n_rows, len(t), -1)[:, :, 0]
    else:
        ref = y[rows, first][:, None]
    err = np.where(after, np.abs(y - ref), -np.inf)
    out = np.where(after.any(axis=1), err.max(axis=1), np.nan)
    return out, []


@dataclass
class DesignRuns:
    """One design's per-run figures of merit, one entry per (run, design) pair of the campaign.

    ``status`` is ``scored``, or why the run is excluded: ``diverged``, ``failed`` (the simulation) or
    ``design failed``, whose figures are NaN / False / 0, or ``nominal`` (:data:`NOMINAL`), whose figures are
    its own but count in no statistic. Times in s. ``addressed``: the scored
    faulty runs one of whose active faults the design addresses (:func:`fes.fom.faults.alarm_addresses`); a
    run of faults it does not address is not missed, and its detection figures are not scored.
    """

    design: int
    design_id: str
    alarm_names: list[str]
    sample_time: float
    run: np.ndarray
    scenario: np.ndarray
    nominal: np.ndarray
    status: np.ndarray
    reason: np.ndarray
    faulty: np.ndarray
    label: np.ndarray
    t_f: np.ndarray
    window: np.ndarray
    t_mask: np.ndarray
    t_end: np.ndarray
    false_alarms: np.ndarray
    first_false_alarm: np.ndarray
    detected: np.ndarray
    detection_time: np.ndarray
    missed: np.ndarray
    isolated: np.ndarray
    isolation_time: np.ndarray
    first_alarm: np.ndarray
    excited: np.ndarray
    exposure_s: np.ndarray
    addressed: np.ndarray
    estimate_names: list[str] | None = None
    estimation_rms: np.ndarray | None = None
    #: 1.0 / 0.0: a run of a disturbance scenario classified correctly or not; NaN elsewhere (None: not computed)
    classified: np.ndarray | None = None
    #: per entry: a run of a scenario whose requirement says ``disturbance`` (None: not known)
    disturbance: np.ndarray | None = None
    #: per entry: the run's tracking error (NaN where not scored; None: not computed)
    tracking: np.ndarray | None = None

    @property
    def scored(self) -> np.ndarray:
        return self.status == SCORED

    def __len__(self) -> int:
        return len(self.run)

    def select(self, mask) -> "DesignRuns":
        """The entries where ``mask`` holds (a scenario's runs, a parameter bin)."""
        kw = {}
        for k, v in self.__dict__.items():
            kw[k] = v[mask] if isinstance(v, np.ndarray) and v.ndim >= 1 and len(v) == len(self.run) else v
        return DesignRuns(**kw)


def _first_per_key(keys: np.ndarray, times: np.ndarray, n: int, fill=np.inf) -> np.ndarray:
    out = np.full(n, fill, dtype=float)
    if len(keys):
        np.minimum.at(out, keys, times)
    return out


def _name_sets(out: np.ndarray, sets: np.ndarray, rows: np.ndarray, names: list[str]) -> None:
    """``out[i] = "a+b"`` for the rows where ``rows`` holds: the names of the classes set in ``sets[i]``, sorted
    (each distinct set is joined once)."""
    if not rows.any():
        return
    patterns, inverse = np.unique(sets[rows], axis=0, return_inverse=True)
    text = np.array(["+".join(sorted(names[k] for k in np.flatnonzero(p) if k < len(names))) for p in patterns],
                    dtype=object)
    out[rows] = text[inverse.reshape(-1)]


def _last_count(p: np.ndarray, count: np.ndarray, mask: np.ndarray, n: int) -> np.ndarray:
    """Per key of the sorted ``p``, ``count`` at its last element where ``mask`` holds (0 where none)."""
    out = np.zeros(n, dtype=np.int64)
    idx = np.flatnonzero(mask)
    if idx.size:
        last = idx[np.r_[p[idx][1:] != p[idx][:-1], True]]
        out[p[last]] = count[last]
    return out


def _addresses_an_active_fault(res: CampaignResults, ctx: Context, alarm_names, run: np.ndarray) -> np.ndarray:
    """Per entry of ``run``: whether one of the faults active in that run is one the design addresses (a
    scenario may draw one of several faults per run, through their ``enable``)."""
    out = np.zeros(len(run), dtype=bool)
    for sid, rf in ctx.faults.items():
        if not rf.faults:
            continue
        mine = np.array([any(alarm_addresses(a, f) for a in alarm_names) for f in rf.faults], dtype=bool)
        if not mine.any():
            continue
        rows = res.rows_in(sid, run)
        here = np.flatnonzero(rows >= 0)
        out[here] = rf.active[rows[here]][:, mine].any(axis=1)
    return out


def score_design(res: CampaignResults, ctx: Context, design: int) -> DesignRuns:
    """Per-run figures of merit of design ``design`` (index in the designs table) over all its runs."""
    with np.errstate(invalid="ignore"):  # inf - inf in fault-free runs, masked out
        return _score_design(res, ctx, design)


def _score_design(res: CampaignResults, ctx: Context, design: int) -> DesignRuns:
    info = res.design(design)
    alarm_names = info["alarm_names"]
    n_alarms = len(alarm_names)
    rd = res.run_designs
    mine = np.asarray(rd["design"]) == design
    run = np.asarray(rd["run"], dtype=np.int64)[mine]
    m = len(run)
    n = res.n_runs
    sim_status = np.asarray(res.runs["status"], dtype=object)[run]
    d_status = np.asarray(rd["status"], dtype=object)[mine]
    status = np.where(sim_status != "ok", sim_status, np.where(d_status != "ok", "design failed", SCORED))
    reason = np.where(sim_status != "ok", np.asarray(res.runs["error"], dtype=object)[run],
                      np.asarray(rd["error"], dtype=object)[mine])
    reason = np.where(status == SCORED, "", reason).astype(object)
    ok = status == SCORED
    # index of a run id in this design's arrays (-1: not one of its scored runs)
    pos = np.full(n, -1, dtype=np.int64)
    pos[run[ok]] = np.flatnonzero(ok)

    t_f, window, t_mask, t_end = ctx.t_f[run], ctx.window[run], ctx.t_mask[run], ctx.t_end[run]

    ev = res.events
    sel = (np.asarray(ev["design"]) == design)
    e_run = np.asarray(ev["run"], dtype=np.int64)[sel]
    keep = pos[e_run] >= 0
    e_pos = pos[e_run[keep]]
    e_alarm = np.asarray(ev["alarm"], dtype=np.int64)[sel][keep]
    e_time = np.asarray(ev["time"], dtype=float)[sel][keep]
    e_edge = np.asarray(ev["edge"], dtype=np.int64)[sel][keep]
    rising = e_edge > 0
    tf_e, tm_e, te_e = t_f[e_pos], t_mask[e_pos], t_end[e_pos]
    # the disturbance diagnosis is no fault alarm: it neither detects nor false-alarms
    disturbance_class = np.array([is_disturbance(a) for a in alarm_names] or [False], dtype=bool)
    fault_ev = ~disturbance_class[e_alarm] if n_alarms else np.ones(len(e_alarm), dtype=bool)

    # -- detection: first rising edge of any fault class in [t_f, t_f + T_req]
    in_window = rising & fault_ev & (e_time >= tf_e - EPS) & (e_time <= tf_e + window[e_pos] + EPS)
    det_abs = _first_per_key(e_pos[in_window], e_time[in_window], m)
    faulty = np.isfinite(t_f) & ok
    detected = faulty & np.isfinite(det_abs)
    detection_time = np.where(detected, det_abs - t_f, np.nan)
    scenario = np.asarray(res.runs["scenario"], dtype=object)[run]
    addressed = faulty & _addresses_an_active_fault(res, ctx, alarm_names, run)
    missed = addressed & ~detected

    # -- false alarms: rising edges of the OR of the fault classes in [t_mask, t_f) or [t_mask, t_end]
    f_pos, f_time, f_edge = e_pos[fault_ev], e_time[fault_ev], e_edge[fault_ev]
    order = np.lexsort((-f_edge, f_time, f_pos))  # at equal times a rise before a fall: no spurious OR edge
    p, tt, ed = f_pos[order], f_time[order], f_edge[order]
    cs = np.cumsum(ed)
    start = np.r_[True, p[1:] != p[:-1]] if len(p) else np.zeros(0, bool)
    base = np.maximum.accumulate(np.where(start, np.arange(len(p)), 0)) if len(p) else np.zeros(0, np.int64)
    after = cs - (cs[base] - ed[base])
    before = after - ed
    or_rise = (before <= 0) & (after > 0)
    end_fa = np.where(np.isfinite(t_f[p]), t_f[p], np.inf)
    in_fa = or_rise & (tt >= t_mask[p] - EPS) & ((tt < end_fa - EPS) | (np.isinf(end_fa) & (tt <= t_end[p] + EPS)))
    n_fa = np.bincount(p[in_fa], minlength=m).astype(np.int64)
    first_fa = _first_per_key(p[in_fa], tt[in_fa], m)
    # the OR high just before t_mask and still high at t_mask (after the edges at t_mask): one false alarm
    high_before = _last_count(p, after, tt < t_mask[p] - EPS, m) > 0
    high_at = _last_count(p, after, tt <= t_mask[p] + EPS, m) > 0
    # which classes were high then (for the confusion matrix): their last edge before t_mask is a rise
    pre = (e_time < tm_e - EPS) & fault_ev
    key = e_pos * max(n_alarms, 1) + e_alarm
    on_at_mask_alarm = np.zeros((m, max(n_alarms, 1)), dtype=bool)
    if pre.any():
        k_pre = key[pre]
        o = np.lexsort((e_time[pre], k_pre))
        k_sorted = k_pre[o]
        last = np.r_[k_sorted[1:] != k_sorted[:-1], True]
        on = (e_edge[pre][o] > 0) & last
        on_at_mask_alarm.reshape(-1)[k_sorted[on]] = True
    on_at_mask = high_before & high_at & (t_mask < np.where(np.isfinite(t_f), t_f, t_end + 1.0)) & ok
    n_fa = n_fa + on_at_mask
    first_fa = np.where(on_at_mask, t_mask, first_fa)
    false_alarms = np.where(ok, n_fa, 0)
    first_false_alarm = np.where(np.isfinite(first_fa) & ok, first_fa, np.nan)

    # -- isolation: which classes rise first in the window, and whether they all name an active fault
    names_fault = np.zeros((m, max(n_alarms, 1)), dtype=bool)
    for sid, rf in ctx.faults.items():
        if not rf.faults:
            continue
        M = np.array([[f.names(a) for a in alarm_names] for f in rf.faults], dtype=bool).reshape(len(rf.faults), -1)
        rows = res.rows_in(sid, run)
        mine_here = np.flatnonzero(rows >= 0)
        if mine_here.size and n_alarms:
            act = rf.active[rows[mine_here]]
            names_fault[mine_here] = (act.astype(int) @ M.astype(int)) > 0
    isolating = np.array([a.partition(".")[0] != DETECT_ONLY for a in alarm_names] or [False], dtype=bool)
    cand = in_window & isolating[e_alarm] if n_alarms else in_window & False
    first_iso = _first_per_key(e_pos[cand], e_time[cand], m)
    at_first = cand & (e_time == first_iso[e_pos])
    iso_ok = np.ones(m, dtype=bool)
    if at_first.any():
        np.logical_and.at(iso_ok, e_pos[at_first], names_fault[e_pos[at_first], e_alarm[at_first]])
    correct = cand & names_fault[e_pos, e_alarm] if n_alarms else cand
    iso_abs = _first_per_key(e_pos[correct], e_time[correct], m)
    has_iso = isolating.any() and n_alarms > 0
    isolated = np.where(faulty & has_iso, np.where(np.isfinite(first_iso) & iso_ok, 1.0, 0.0), np.nan)
    isolation_time = np.where(faulty & np.isfinite(iso_abs), iso_abs - t_f, np.nan)

    # -- confusion-matrix column: the classes raised first (in the window, or after t_mask when fault-free)
    first_alarm = np.full(m, "(none)", dtype=object)
    fault_free = ok & ~np.isfinite(t_f)
    after_mask = rising & (e_time >= tm_e - EPS) & (e_time <= te_e + EPS) & ~np.isfinite(tf_e)
    for mask_e, first_t, rows in ((cand if has_iso else in_window, first_iso if has_iso else det_abs, faulty),
                                  (after_mask, _first_per_key(e_pos[after_mask], e_time[after_mask], m), fault_free)):
        hit = mask_e & (e_time == first_t[e_pos])
        raised = np.zeros((m, max(n_alarms, 1)), dtype=bool)
        raised[e_pos[hit], e_alarm[hit]] = True
        _name_sets(first_alarm, raised, rows & raised.any(axis=1), alarm_names)
    _name_sets(first_alarm, on_at_mask_alarm, on_at_mask & fault_free, alarm_names)
    first_alarm = np.where(ok, first_alarm, "").astype(object)

    # -- classification of a disturbance: its class raised after t_mask, no false alarm
    classified = np.full(m, np.nan)
    dist_runs = ok & ctx.disturbance[run] & ~np.isfinite(t_f) if ctx.disturbance is not None else np.zeros(m, bool)
    if n_alarms and disturbance_class.any() and dist_runs.any():
        said = rising & ~fault_ev & (e_time >= tm_e - EPS) & (e_time <= te_e + EPS)
        raised = np.zeros(m, dtype=bool)
        raised[e_pos[said]] = True
        classified[dist_runs] = (raised & (false_alarms == 0))[dist_runs]

    exposure = np.where(ok, np.clip(np.minimum(t_f, t_end) - t_mask, 0.0, None), 0.0)
    excited = np.where(faulty, ctx.excited[run], np.nan)

    est_names, est_rms = _estimation(res, ctx, info, run, ok, det_abs)
    nominal = np.asarray(res.runs["nominal"], dtype=bool)
    sampled = set(np.asarray(res.runs["scenario"], dtype=object)[~nominal].tolist())
    reference = nominal[run] & np.isin(scenario, list(sampled)) & ok
    status = np.where(reference, NOMINAL, status)

    return DesignRuns(
        design=design, design_id=info["id"], alarm_names=alarm_names,
        sample_time=info["sample_time"], run=run, scenario=scenario,
        nominal=nominal[run], status=status.astype(object), reason=reason,
        faulty=faulty, label=ctx.label[run], t_f=t_f, window=window, t_mask=t_mask, t_end=t_end,
        false_alarms=false_alarms, first_false_alarm=first_false_alarm, detected=detected,
        detection_time=detection_time, missed=missed, isolated=isolated, isolation_time=isolation_time,
        first_alarm=first_alarm, excited=excited, exposure_s=exposure, addressed=addressed,
        estimate_names=est_names, estimation_rms=est_rms, classified=classified,
        disturbance=None if ctx.disturbance is None else ctx.disturbance[run],
        tracking=None if ctx.tracking is None else np.where(ok, ctx.tracking[run], np.nan),
    )


def _estimation(res: CampaignResults, ctx: Context, info: dict, run, ok, det_abs):
    """RMS error of each estimate against the matching fault parameter, from the detection to the end.

    An estimate named ``param.target`` matches the active fault on ``target`` that has the parameter
    ``param``; a name ``param`` matches the run's first active fault. Runs without detection, without a
    matching fault or without the trace get NaN. ``(None, None)`` when the design has no estimates or the
    file does not record their names.
    """
    names = info.get("estimate_names")
    if not names:
        return names, None
    signal = f"{info['id']}.estimates"
    out = np.full((len(run), len(names)), np.nan)
    for sid, rf in ctx.faults.items():
        sc = res.scenarios[sid]
        if signal not in sc.trace_names or not rf.faults:
            continue
        rows = res.rows_in(sid, run)
        here = np.flatnonzero((rows >= 0) & ok & np.isfinite(det_abs))
        if here.size == 0:
            continue
        rows = rows[here]
        y = np.asarray(res.traces(sid, signal, rows), dtype=float).reshape(len(rows), len(sc.time), -1)
        t = np.asarray(sc.time, dtype=float)
        after = t[None, :] >= det_abs[here][:, None]
        for k, name in enumerate(names):
            param, _, target = name.partition(".")
            truth = np.full(len(rows), np.nan)
            for j, f in enumerate(rf.faults):
                if param not in f.parameters or (target and f.target != target):
                    continue
                use = rf.active[rows, j] & (np.isnan(truth))
                if not target:
                    use &= rf.first[rows] == j
                truth = np.where(use, per_row(sc, f, param)[rows], truth)
            err = np.where(after, y[:, :, k] - truth[:, None], np.nan)
            cnt = np.sum(np.isfinite(err), axis=1)
            with np.errstate(invalid="ignore"):
                rms = np.sqrt(np.nansum(err ** 2, axis=1) / np.where(cnt > 0, cnt, 1))
            out[here, k] = np.where((cnt > 0) & np.isfinite(truth), rms, np.nan)
    return list(names), out


def applicable(res: CampaignResults, ctx: Context, design: int, scenario: str) -> bool:
    """Whether a design addresses a scenario's faults (``any``, the fault's class, or its target).

    A fault-free scenario has no fault to address: detection figures are not applicable there, false alarms
    always are.
    """
    rf = ctx.faults[scenario]
    names = res.design(design)["alarm_names"]
    return any(alarm_addresses(a, f) for f in rf.faults for a in names)
