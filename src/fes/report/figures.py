"""The report's figures (matplotlib, no pyplot state): detection-time distributions, residual and threshold
time histories of every repetition against the nominal run, detection time against fault size, robustness
against the uncertain parameters, and the performance matrix.

Each function returns a :class:`matplotlib.figure.Figure` (or ``None`` when there is nothing to draw); the
report renders it to PNG for the HTML and to a page of the PDF.
"""

from __future__ import annotations

import re
import textwrap
import warnings

import numpy as np
from matplotlib import __version__ as mpl_version
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from ..db.units import SI_UNIT, UNITS
from ..fom.assessment import Assessment
from ..fom.matrix import COLUMNS, MET, NA, NOT_MET

#: colours per design, in leaderboard order (colour-blind safe, Okabe-Ito)
PALETTE = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000")
STATUS_COLOUR = {MET: "#8fd19e", NOT_MET: "#f4a6a6", NA: "#e6e6e6"}
#: the thresholds on the residual figures
THRESHOLD_COLOUR = "#D55E00"

#: parameter categories the robustness plots show first (REFERENCE: mass, CG, speed and turbulence, then the
#: manoeuvres): (category, pattern of the parameter's name, prefix of its record's type)
CATEGORIES = (
    ("mass", re.compile(r"(^|_)mass($|_)"), None),
    ("CG", re.compile(r"(^|_)[xyz]?cg($|_)"), None),
    ("speed", re.compile(r"(^|_)(tas|airspeed|vcas|cas|mach|speed|velocity)($|_)"), None),
    ("turbulence", re.compile(r"(turb|w20|gust|wind)"), "atmosphere"),
    ("manoeuvre", None, ("manoeuvre", "pilot")),
)

#: how an SI value of a dimension is shown: (factor, unit)
DISPLAY = {"angle": (180 / np.pi, "deg"), "angular_rate": (180 / np.pi, "deg/s"), "mass": (1e-3, "t"),
           "time": (1.0, "s"), "speed": (1.0, "m/s"), "length": (1.0, "m"), "frequency": (1.0, "Hz")}


# matplotlib 3.10 replaced boxplot's vert=False by orientation="horizontal"
_HORIZONTAL = {"orientation": "horizontal"} if tuple(int(x) for x in mpl_version.split(".")[:2]) >= (3, 10) \
    else {"vert": False}


def colours(a: Assessment) -> dict[str, str]:
    order = [e["design"] for e in a.document["leaderboard"]]
    return {d: PALETTE[i % len(PALETTE)] for i, d in enumerate(order)}


def _figure(w=8.0, h=4.0) -> Figure:
    fig = Figure(figsize=(w, h), dpi=100, layout="constrained")
    return fig


def parameter_display(a: Assessment, scenario: str, name: str) -> tuple[float, str]:
    """Factor and unit to show an SI parameter ``record.param`` in (from its member record's dimension)."""
    rec, _, param = name.partition(".")
    param = param.split("[")[0]
    m = a.results.scenarios[scenario].member(rec) or {}
    dim = (m.get("parameters", {}).get(param) or {}).get("dimension", "")
    return DISPLAY.get(dim, (1.0, "" if dim in ("", "dimensionless") else SI_UNIT.get(dim, dim)))


def _rows_of(a: Assessment, runs: np.ndarray) -> np.ndarray:
    return np.asarray(a.results.runs["row"], dtype=np.int64)[runs]


# -- detection-time distributions -------------------------------------------------------------------------


def detection_times(a: Assessment, scenario: str) -> Figure | None:
    """Detection times of every design that addresses the faults of one faulty scenario: box plot and every run
    as a dot."""
    col = colours(a)
    data, labels, cs, missed = [], [], [], []
    for did, dr in a.runs.items():
        here = (dr.scenario == scenario) & dr.addressed
        if not here.any():
            continue
        t = dr.detection_time[here]
        data.append(t[np.isfinite(t)])
        labels.append(did)
        cs.append(col[did])
        missed.append(int(dr.missed[here].sum()))
    if not data or not any(len(d) for d in data):
        return None
    fig = _figure(8, 0.9 + 0.55 * len(data))
    ax = fig.add_subplot()
    pos = np.arange(len(data))[::-1]
    ax.boxplot([d if len(d) else [np.nan] for d in data], positions=pos, widths=0.5, showfliers=False,
               medianprops={"color": "k"}, **_HORIZONTAL)
    rng = np.random.default_rng(0)
    for p, d, c in zip(pos, data, cs):
        ax.scatter(d, p + rng.uniform(-0.15, 0.15, len(d)), s=10, color=c, alpha=0.7, zorder=3)
    ax.set_yticks(pos, [f"{lab}  ({m} missed)" if m else lab for lab, m in zip(labels, missed)])
    ax.set_xlabel("detection time t_alarm - t_f [s]")
    ax.set_title(f"{scenario}: detection time per run")
    ax.grid(axis="x", alpha=0.3)
    return fig


# -- residual histories -----------------------------------------------------------------------------------


def residuals(a: Assessment, scenario: str, design: str, max_runs: int = 200, max_channels: int = 8) -> Figure | None:
    """Residuals of every repetition (grey) against the nominal run (black), with the thresholds the design's rule
    applied, the masking time (shaded) and the onsets.

    The thresholds are those the design logged with its residuals (``<design>.thresholds``, in a residual's unit):
    an adaptive one over time (the nominal run's dashed, the repetitions' faint), a CUSUM's bound on its
    statistic's panel. In a file without them (written before FES logged them, or a design that does not say),
    its ``threshold`` setting: the rule ``threshold``'s, an adaptive rule's base (the legend says so), none for a
    CUSUM. Every residual, up to ``max_channels``; of more, those with a threshold first (the ones the design
    decides on), then those that move most against their threshold (or their largest value where none is
    recorded), in their order, the title saying which."""
    res = a.results
    sc = res.scenarios[scenario]
    signal = f"{design}.residuals"
    if signal not in sc.trace_names or len(sc.time) == 0:
        return None
    dr = a.runs[design]
    here = np.flatnonzero(dr.scenario == scenario)
    if here.size == 0:
        return None
    runs = dr.run[here]
    rows = _rows_of(a, runs)
    nominal = dr.nominal[here]
    keep = np.r_[np.flatnonzero(nominal), np.flatnonzero(~nominal)[:max_runs]]
    rows, nominal, runs = rows[keep], nominal[keep], runs[keep]
    y = np.asarray(res.traces(scenario, signal, rows), dtype=float).reshape(len(rows), len(sc.time), -1)
    info = res.design(res.design_ids.index(design))
    names = info["residual_names"] or [f"r{i + 1}" for i in range(y.shape[2])]
    rule = info.get("evaluation")
    applied = None  # the thresholds the rule applied, (runs, T, residuals), where the design logged them
    if f"{design}.thresholds" in sc.trace_names:
        applied = np.asarray(res.traces(scenario, f"{design}.thresholds", rows), dtype=float).reshape(y.shape)
    logged = np.zeros(y.shape[2], dtype=bool) if applied is None else np.isfinite(applied).any(axis=(0, 1))
    settings = info.get("settings") or {}
    thr = settings.get("threshold") if rule != "cusum" else None
    thr = None if thr is None else np.broadcast_to(np.asarray(thr, dtype=float).reshape(-1), (y.shape[2],))
    channels = np.arange(y.shape[2])
    some_decide = False  # some residuals, not all, have a threshold: those are drawn first
    if y.shape[2] > max_channels:
        ref = np.broadcast_to(1.0 if thr is None else thr, y.shape)
        if applied is not None:
            ref = np.where(logged, applied, ref)
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.abs(y) / ref
        peak = np.max(np.where(np.isnan(ratio), -1.0, ratio), axis=(0, 1))
        # the residuals a threshold is applied to first (those the design decides on), then the others
        decides = logged | (np.isfinite(thr) if thr is not None else False)
        channels = np.sort(np.lexsort((-peak, ~decides))[:max_channels])
        some_decide = bool(decides.any() and not decides.all())
    k = len(channels)
    # each residual in the unit its design shows it in (Design.residual_units; computed in SI), where it says
    shown = list(info.get("residual_units") or ())
    if len(shown) == y.shape[2] and all(u in UNITS for u in shown):
        scale = np.array([UNITS[u].scale for u in shown])
        y = y / scale
        thr = None if thr is None else thr / scale
        applied = None if applied is None else applied / scale
    else:
        shown = [sc.trace_units.get(signal, "")] * y.shape[2]
    t = sc.time
    fig = _figure(8, 1.2 + 1.9 * k)
    axes = fig.subplots(k, 1, sharex=True, squeeze=False)[:, 0]
    t_f = a.context.t_f[runs]
    t_mask = float(np.nanmax(a.context.t_mask[runs])) if len(runs) else 0.0
    for c, ax in zip(channels, axes):
        rep = y[~nominal, :, c]
        if rep.size:  # one collection, drawn in one go, and an image in the PDF (some 10^5 points a panel)
            segments = np.stack([np.broadcast_to(t, rep.shape), rep], axis=-1)
            ax.add_collection(LineCollection(segments, colors="0.6", linewidths=0.5, alpha=0.5, rasterized=True))
            ax.autoscale_view()
        if nominal.any():
            ax.plot(t, y[nominal, :, c].T, color="k", lw=1.4, label="nominal run")
        if logged[c]:
            _applied_thresholds(ax, t, applied[:, :, c], nominal, rule)
        elif thr is not None and np.isfinite(thr[c]):
            label = "threshold (base; the applied one is not recorded)" if rule == "adaptive" else "threshold"
            for s in (1, -1):
                ax.axhline(s * thr[c], color=THRESHOLD_COLOUR, ls="--", lw=1.0, label=label if s > 0 else None)
        if t_mask > 0:
            ax.axvspan(0, t_mask, color="0.85", alpha=0.6, lw=0, label="masking time")
        fin = t_f[np.isfinite(t_f)]
        if fin.size:
            if fin.max() > fin.min():
                ax.axvspan(fin.min(), fin.max(), color="#56B4E9", alpha=0.15, lw=0, label="fault onsets")
            ax.axvline(fin[0] if not nominal.any() or not np.isfinite(t_f[nominal][0]) else t_f[nominal][0],
                       color="#0072B2", lw=1.0, label="onset (nominal)")
        _scale_to_thresholds(ax, y[:, :, c], applied[:, :, c] if logged[c] else None, nominal,
                             thr[c] if thr is not None and not logged[c] else None, rule)
        unit = shown[c]
        label = names[c] if c < len(names) else f"r{c + 1}"
        ax.set_ylabel(f"{label} [{unit}]" if unit not in ("", "1", "any") else label)
        ax.grid(alpha=0.3)
    # one legend of every panel's entries (a CUSUM's threshold is on its statistic's panel only), each once
    handles = {}
    for ax in axes:
        for h, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, h)
    if handles:  # (none: a fault-free run without threshold or masking)
        axes[0].legend(handles.values(), handles.keys(), loc="upper left", fontsize=7, ncol=4, framealpha=0.8)
    axes[-1].set_xlabel("time [s]")
    extra = "" if len(keep) == len(here) else f", first {max_runs} of {len(here) - int(dr.nominal[here].sum())}"
    which = "" if k == y.shape[2] else (f"; the {k} of its {y.shape[2]} residuals that move most" if not some_decide
                                        else f"; {k} of its {y.shape[2]} residuals: those it decides on, then those "
                                        "that move most")
    title = (f"{scenario}: residuals of {design} ({int((~nominal).sum())} repetitions{extra} and the nominal run"
             f"{which})")
    fig.suptitle(textwrap.fill(title, 110), fontsize=10)
    if not logged.any() and thr is None:
        axes[0].set_title("no threshold recorded for this design" if rule != "cusum"
                          else "CUSUM evaluation: its threshold bounds a cumulative sum this file does not record",
                          fontsize=8)
    return fig


def _applied_thresholds(ax, t: np.ndarray, h: np.ndarray, nominal: np.ndarray, rule: str) -> None:
    """The thresholds a rule applied on one residual's panel, ``h`` (runs, T) in the panel's unit: plus and minus
    for an adaptive rule (it holds ``|r|`` against them), plus only for a CUSUM (its statistic is not negative)
    and for a design's rule of its own (:attr:`fes.fdd.api.Design.sets_threshold`: the MRFDI's RMS and variance);
    one line where every run's is the same constant (a CUSUM's bound)."""
    signs = (1, -1) if rule == "adaptive" else (1,)
    kind = {"cusum": "CUSUM", "adaptive": "adaptive"}.get(rule, "the design's")
    fin = h[np.isfinite(h)]
    if fin.min() == fin.max():
        for s in signs:
            ax.axhline(s * fin[0], color=THRESHOLD_COLOUR, ls="--", lw=1.0,
                       label=f"threshold ({kind})" if s > 0 else None)
        return
    rep = h[~nominal]
    if rep.size:  # the repetitions' middle 80 %, one band (sixty faint lines piled up and hid the residuals)
        with np.errstate(invalid="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # (a sample no run has a threshold at: NaN)
            low, high = np.nanpercentile(rep, [10.0, 90.0], axis=0)
        for s in signs:
            ax.fill_between(t, s * low, s * high, color=THRESHOLD_COLOUR, alpha=0.18, lw=0, rasterized=True,
                            label=f"threshold ({kind}), repetitions' 10-90 %" if s > 0 else None)
    if nominal.any():
        for s in signs:
            ax.plot(t, s * h[nominal][0], color=THRESHOLD_COLOUR, ls="--", lw=1.2,
                    label=f"threshold ({kind}), nominal run" if s > 0 else None)


#: a CUSUM statistic reaching further than this many times its bound is drawn on a symmetric log scale, linear up
#: to the bound: the crossing and the statistic's growth are both seen
SYMLOG_RANGE = 20.0
#: the share of a panel's residual samples its axis holds at least (the rest, and a threshold's peaks, clipped)
AXIS_QUANTILE = 99.5


def _scale_to_thresholds(ax, y: np.ndarray, applied: np.ndarray | None, nominal: np.ndarray, fixed,
                         rule: str) -> None:
    """The y axis of one residual's panel (``y`` (runs, T); the thresholds applied ``applied``, or a ``fixed``
    one) scaled to what decides the alarms. An adaptive threshold's peaks (the local monitor's 100 deg on a
    command step) and a few samples' excursions would flatten everything else: the axis holds
    :data:`AXIS_QUANTILE` % of the residual's samples and 1.5 times the typical threshold, and says so where it
    clips. A CUSUM statistic far beyond its bound gets a symmetric log scale, linear up to the bound."""
    if applied is not None:
        h = applied[nominal] if nominal.any() else applied
    else:
        h = np.atleast_1d(np.nan if fixed is None else fixed).astype(float)
    h = np.abs(h[np.isfinite(h)])
    h = h[h > 0]
    v = np.abs(y[np.isfinite(y)])
    if not h.size or not v.size:
        return
    typical, extent = float(np.median(h)), float(np.percentile(v, AXIS_QUANTILE))
    if rule == "cusum" and extent > SYMLOG_RANGE * typical:
        ax.set_yscale("symlog", linthresh=typical, linscale=1.0)
        ax.text(0.995, 0.02, f"linear up to the bound {typical:.3g}, logarithmic beyond", transform=ax.transAxes,
                ha="right", va="bottom", fontsize=6, color="0.3")
        return
    limit = 1.15 * max(extent, 1.5 * typical)
    if max(float(v.max()), float(h.max())) <= 1.2 * limit:
        return
    ax.set_ylim(-limit if (y[np.isfinite(y)] < 0).any() or rule == "adaptive" else -0.05 * limit, limit)
    ax.text(0.995, 0.02, f"axis clipped at {limit:.3g}: {AXIS_QUANTILE:g} % of the samples, the threshold's peaks "
            "beyond", transform=ax.transAxes, ha="right", va="bottom", fontsize=6, color="0.3")


# -- detection time against fault size, robustness ---------------------------------------------------------


def _fault_parameters(a: Assessment, scenario: str) -> list[str]:
    """Sampled parameters of the scenario's faults that vary (not onset or enable): the sweep axes."""
    sc = a.results.scenarios[scenario]
    out = []
    for f in a.context.faults[scenario].faults:
        for name in sorted(sc.parameters):
            rec, _, param = name.partition(".")
            if rec != f.id or param in ("onset", "enable"):
                continue
            v = np.asarray(sc.parameters[name], dtype=float)
            if v.ndim == 1 and np.isfinite(v).sum() > 1 and np.nanmax(v) > np.nanmin(v):
                out.append(name)
    return out


def _scatter_panel(ax, a: Assessment, scenario: str, name: str, col: dict, faulty: bool) -> None:
    """One parameter's panel: each run's detection time (a faulty scenario: the designs that address its faults,
    missed runs as crosses along the top) or false alarms (fault-free)."""
    sc = a.results.scenarios[scenario]
    factor, unit = parameter_display(a, scenario, name)
    values = np.asarray(sc.parameters[name], dtype=float)
    for did, dr in a.runs.items():
        here = (dr.scenario == scenario) & (dr.addressed if faulty else dr.scored)
        if not here.any():
            continue
        x = values[_rows_of(a, dr.run[here])] * factor
        y = dr.detection_time[here] if faulty else dr.false_alarms[here]
        ax.scatter(x, y, s=12, color=col[did], alpha=0.75, label=did)
    if faulty:
        for did, dr in a.runs.items():
            here = (dr.scenario == scenario) & dr.missed
            if here.any():  # no time to plot: at the top of the panel (x: data, y: axes fraction)
                x = values[_rows_of(a, dr.run[here])] * factor
                ax.scatter(x, np.full(len(x), 0.96), marker="x", s=30, color=col[did],
                           transform=ax.get_xaxis_transform())
                # that transform adds nothing to the data limits: the x range must hold the missed runs too
                ax.update_datalim(np.column_stack([x, np.zeros(len(x))]), updatey=False)
        ax.autoscale_view()
    ax.set_xlabel(f"{name} [{unit}]" if unit else name)
    ax.set_ylabel("detection time [s]" if faulty else "false alarms")
    ax.grid(alpha=0.3)


def _legend(ax) -> None:
    """The designs' legend, where there is one (a campaign without designs plots nothing labelled)."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="best")


def sweep(a: Assessment, scenario: str) -> Figure | None:
    """Detection time against each varying parameter of the scenario's faults (a fault-size sweep, or a phase,
    a direction); missed runs as crosses."""
    names = _fault_parameters(a, scenario)
    if not names or not _addressed(a, scenario):
        return None
    col = colours(a)
    fig = _figure(8, 3.2 * len(names))
    axes = fig.subplots(len(names), 1, squeeze=False)[:, 0]
    for ax, name in zip(axes, names):
        _scatter_panel(ax, a, scenario, name, col, True)
    _legend(axes[0])
    fig.suptitle(f"{scenario}: detection time against the fault's parameters (x: missed detection)", fontsize=10)
    return fig


def robustness_parameters(a: Assessment, scenario: str, limit: int = 6) -> list[tuple[str, str]]:
    """(category, parameter) of the scenario's varying scalar parameters that are not the fault's: mass, CG,
    speed and turbulence first, then the others, at most ``limit``."""
    sc = a.results.scenarios[scenario]
    fault_ids = {f.id for f in a.context.faults[scenario].faults}
    found = []
    for name in sorted(sc.parameters):
        if name.partition(".")[0] in fault_ids:
            continue
        v = np.asarray(sc.parameters[name], dtype=float)
        if v.ndim != 1 or np.isfinite(v).sum() < 2 or not np.nanmax(v) > np.nanmin(v):
            continue
        found.append((category(sc, name), name))
    order = {c[0]: i for i, c in enumerate(CATEGORIES)}
    found.sort(key=lambda cn: (order.get(cn[0], len(order)), cn[1]))
    return found[:limit]


def category(sc, name: str) -> str:
    """The robustness category of a sampled parameter ``record.param``: by its name, or its record's type."""
    rec, _, param = name.partition(".")
    param = param.split("[")[0].lower()
    rtype = str((sc.member(rec) or {}).get("type", ""))
    for cat, rx, types in CATEGORIES:
        if rx is not None and rx.search(param):
            return cat
        if types is not None and rtype.startswith(types):
            return cat
    return "other"


def missing_categories(a: Assessment, scenario: str) -> list[str]:
    """Of mass, CG, speed and turbulence, those the campaign did not vary in a scenario."""
    have = {c for c, _ in robustness_parameters(a, scenario, limit=10 ** 6)}
    return [c for c, _, _ in CATEGORIES[:4] if c not in have]


def _addressed(a: Assessment, scenario: str) -> bool:
    """Whether some design addresses a fault of the scenario in one of its scored runs (else there is no
    detection time to plot)."""
    return any(((dr.scenario == scenario) & dr.addressed).any() for dr in a.runs.values())


def robustness(a: Assessment, scenario: str, limit: int = 6) -> Figure | None:
    """Detection time (faulty scenario) or false alarms (fault-free) against each uncertain parameter, the first
    ``limit`` in :func:`robustness_parameters`' order (the title says how many there are)."""
    every = robustness_parameters(a, scenario, limit=10 ** 6)
    params = every[:limit]
    faulty = bool(a.context.faulty[np.asarray(a.results.scenarios[scenario].runs)].any())
    if not params or (faulty and not _addressed(a, scenario)):
        return None
    col = colours(a)
    n = len(params)
    ncols = 2 if n > 1 else 1
    nrows = (n + ncols - 1) // ncols
    fig = _figure(8, 0.8 + 2.6 * nrows)
    axes = fig.subplots(nrows, ncols, squeeze=False).reshape(-1)
    for ax, (cat, name) in zip(axes, params):
        _scatter_panel(ax, a, scenario, name, col, faulty)
        ax.set_title(cat, fontsize=9)
    for ax in axes[n:]:
        ax.set_visible(False)
    _legend(axes[0])
    what = "detection time (x: missed)" if faulty else "false alarms per run"
    missing = missing_categories(a, scenario)
    shown = "" if len(params) == len(every) else f" (the first {len(params)} of {len(every)})"
    fig.suptitle(f"{scenario}: {what} against the uncertain parameters{shown}"
                 + (f"\n(not varied in this campaign: {', '.join(missing)})" if missing else ""), fontsize=10)
    return fig


# -- the matrix -------------------------------------------------------------------------------------------


def matrix(a: Assessment) -> Figure:
    """The performance and robustness matrix: one panel per design, scenarios x figures of merit."""
    doc = a.document
    designs = [e["design"] for e in doc["leaderboard"]]
    scen = [s["id"] for s in doc["scenarios"]]
    cells = {(r["scenario"], r["design"]): r["cells"] for r in doc["matrix"]["rows"]}
    fig = _figure(min(3.0 + 2.6 * len(designs), 16), 1.4 + 0.38 * len(scen))
    if not designs:  # a campaign of flights without a design (a tuning sweep): nothing to score
        fig.text(0.5, 0.5, "No FDD design ran in this campaign: there is no matrix to draw.", ha="center",
                 va="center", fontsize=10)
        return fig
    axes = fig.subplots(1, len(designs), squeeze=False, sharey=True)[0]
    for ax, did in zip(axes, designs):
        img = np.ones((len(scen), len(COLUMNS), 3))
        for i, sid in enumerate(scen):
            for j, c in enumerate(COLUMNS):
                st = cells.get((sid, did), {}).get(c, {"status": NA})["status"]
                h = STATUS_COLOUR[st].lstrip("#")
                img[i, j] = [int(h[k:k + 2], 16) / 255 for k in (0, 2, 4)]
                mark = {"met": "ok", "not met": "X", "n/a": ""}[st]
                ax.text(j, i, mark, ha="center", va="center", fontsize=8)
        ax.imshow(img, aspect="auto")
        ax.set_xticks(range(len(COLUMNS)), [c.replace(" ", "\n") for c in COLUMNS], fontsize=7)
        ax.set_yticks(range(len(scen)), scen, fontsize=8)
        ax.set_title(did, fontsize=9)
        ax.set_xticks(np.arange(-0.5, len(COLUMNS)), minor=True)
        ax.set_yticks(np.arange(-0.5, len(scen)), minor=True)
        ax.grid(which="minor", color="w", lw=1.5)
        ax.tick_params(which="minor", length=0)
    fig.suptitle("Performance and robustness matrix (green met, red not met, grey not applicable)", fontsize=10)
    return fig

