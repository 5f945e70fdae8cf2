"""The conformance suite of a design (``fes check-design``): does it keep the API's promises?

Checks, in order (a failed declaration, bus, settings, reset or steps check stops the suite, and so does a call
of the design past the time limit: the checks left are reported as not run):

declarations
    name, version, sample time, inputs (``record.port``), residuals, alarm classes, estimates, settings;
bus signals
    every declared input is on the bus and readable;
settings
    the record's settings are declared by the design, with the dimension the design gives them;
reset
    ``reset`` accepts a batch;
steps and outputs
    every ``step`` returns, without raising, the declared arrays, float or bool, of shape (n_runs, n) (a failure
    names the call and its time: ``step call 3 (t = 0.04 s) raised ...``);
finite outputs
    no NaN or Inf in residuals, alarms or estimates, and alarms 0 or 1, on the runs given (nominal runs of a
    scenario, a simulation file, or synthetic signals);
determinism
    the same inputs give the same outputs after ``reset``, and from a new instance;
batch invariance
    a run computed alone, and the batch in reverse order, give the same outputs as the batch (a design must
    not mix runs: its results would depend on the chunking of a campaign); skipped for a design that is not
    deterministic;
in the engine
    the design as a block (wired from the bus, held at its sample time) gives what its direct calls give;
time per step
    measured per batch and per run; a design slower than real time per run fails.

:func:`check_design` returns a :class:`ConformanceReport`; ``render()`` gives the readable verdict.

Each call of the design (``reset``, ``step``) has a time limit (``timeout``, 60 s by default): in process a
POSIX timer (:class:`CallTimer`) interrupts it, an isolated design's worker is stopped. A call that does not return
fails the check it ran in and ends the suite.
"""

from __future__ import annotations

import signal
import threading
import time as _time
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..db.units import UNITS
from ..db.catalogue import suggest
from ..errors import AssemblyError, FesError, UsageError, user_line
from ..graph.block import Block, BlockContext, Params
from ..words import counted
from .api import API_VERSION, DESIGN_ERRORS, Design, DesignBlock, DesignContext, check_outputs, design_raised
from .bus import Bus
from .isolation import CALL_TIMEOUT, IsolatedDesign, WorkerTimeout

PASS, FAIL, SKIP, INFO = "pass", "fail", "skip", "info"

#: relative tolerance of the batch-invariance comparison (round-off of a different BLAS path is accepted)
BATCH_RTOL = 1e-9

#: the width of the checks' names in the report, the longest one's: the columns line up as the lines come
_NAME_WIDTH = len("steps and outputs")


@dataclass
class Check:
    name: str
    status: str
    detail: str = ""


@dataclass
class InputTraces:
    """The design's inputs for a check: ``values`` (n_runs, T, n_inputs) at ``time`` (T,), the design's samples."""

    time: np.ndarray
    values: np.ndarray
    source: str
    run_indices: np.ndarray | None = None

    @property
    def n_runs(self) -> int:
        return self.values.shape[0]


@dataclass
class ConformanceReport:
    """The checks' results. ``echo(line, pending=False)``, where given, is called with each line of
    :meth:`render` as soon as it is known, and with ``pending=True`` for a check that has started (progress)."""

    design: str
    version: str
    spec: str
    inputs: str = ""
    checks: list[Check] = field(default_factory=list)
    echo: Callable[..., None] | None = field(default=None, repr=False, compare=False)
    #: the check that has started last (:meth:`begin`): the one a call past the time limit fails
    running: str = field(default="", repr=False, compare=False)

    @property
    def passed(self) -> bool:
        return bool(self.checks) and not any(c.status == FAIL for c in self.checks)

    @property
    def failed(self) -> list[str]:
        return [c.name for c in self.checks if c.status == FAIL]

    def add(self, name: str, status: str, detail: str = "") -> Check:
        c = Check(name, status, detail)
        self.checks.append(c)
        if self.echo is not None:
            self.echo(self._line(c))
        return c

    def begin(self, name: str) -> None:
        """Check ``name`` starts."""
        self.running = name
        if self.echo is not None:
            self.echo(f"  {'...':<5} {name}", pending=True)

    def status_of(self, name: str) -> str | None:
        return next((c.status for c in self.checks if c.name == name), None)

    def head(self) -> list[str]:
        """The lines above the checks': the design and the inputs."""
        lines = [f"check-design: {self.design or '?'} {self.version} ({self.spec}), design API {API_VERSION}"]
        return lines + ([f"inputs: {self.inputs}"] if self.inputs else [])

    def _line(self, c: Check) -> str:
        detail = c.detail.replace("\n", "\n" + " " * (_NAME_WIDTH + 10))
        return f"  {c.status.upper():<5} {c.name:<{_NAME_WIDTH}}  {detail}"

    def verdict(self) -> str:
        n = sum(c.status in (PASS, FAIL) for c in self.checks)
        skipped = sum(c.status == SKIP for c in self.checks)
        not_run = f"; {skipped} not run" if skipped else ""
        if self.passed:
            return f"verdict: PASS ({n} checks passed{not_run})"
        run = " run" if skipped else ""
        return f"verdict: FAIL ({len(self.failed)} of {n} checks{run} failed: {', '.join(self.failed)}{not_run})"

    def render(self) -> str:
        return "\n".join([*self.head(), *map(self._line, self.checks), self.verdict()])

    def as_dict(self) -> dict:
        return {"design": self.design, "version": self.version, "spec": self.spec, "inputs": self.inputs,
                "passed": self.passed, "checks": [c.__dict__ for c in self.checks]}


# -- inputs ---------------------------------------------------------------------------------------------------


def synthetic_inputs(design: Design, n_runs: int = 8, duration: float = 10.0, seed: int = 0) -> InputTraces:
    """Smooth random inputs: per run and signal, ``1 + 0.5 * (three sines of 0.05-2 Hz)``, within [0.25, 1.75].

    Kept away from zero so that a design dividing by an airspeed or a dynamic pressure does not fail on the
    inputs rather than on itself; use a scenario or a simulation file for realistic signals.
    """
    ts = float(design.sample_time)
    t = np.arange(int(round(duration / ts)) + 1) * ts
    m = len(design.inputs)
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0x5EED,)))
    f = rng.uniform(0.05, 2.0, (n_runs, m, 3))
    ph = rng.uniform(0, 2 * np.pi, (n_runs, m, 3))
    a = rng.uniform(-1, 1, (n_runs, m, 3)) / 3
    v = 1.0 + 0.5 * np.einsum("rmk,rmtk->rtm", a, np.sin(2 * np.pi * f[:, :, None, :] * t[None, None, :, None]
                                                          + ph[:, :, None, :]))
    return InputTraces(t, v, _synthetic_source(n_runs, duration), np.arange(n_runs))


def _synthetic_source(n_runs: int, duration: float) -> str:
    return f"synthetic, {n_runs} runs x {duration:g} s"


def traces_from_simulation(path, design: Design, n_runs: int | None = None) -> InputTraces:
    """The design's inputs from a ``fes simulate`` file, resampled at the design's sample time."""
    from ..graph.io import read_simulation

    sim = read_simulation(path)
    missing = [s for s in design.inputs if s not in sim.signal_names]
    if missing:
        raise UsageError(f"{path}: does not log {', '.join(missing)}; simulate with --log for every input of "
                         f"design {design.name!r}")
    dt = float(sim.time[1] - sim.time[0]) if len(sim.time) > 1 else float(design.sample_time)
    ratio = float(design.sample_time) / dt
    if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
        raise UsageError(f"{path}: logged every {dt:g} s; design {design.name!r} samples every "
                         f"{design.sample_time:g} s, which is not a multiple of it")
    k = int(round(ratio))
    cols = [np.asarray(sim.signal(s), dtype=float)[:, ::k] for s in design.inputs]
    values = np.stack(cols, axis=2)
    if n_runs is not None:
        values = values[:n_runs]
    return InputTraces(sim.time[::k], values, f"{path} ({values.shape[0]} runs x {sim.time[-1]:g} s)",
                       np.arange(values.shape[0]))


# -- the suite ---------------------------------------------------------------------------------------------------


@dataclass
class Subject:
    """What is checked: a way to make the design, its settings' sources, and the bus.

    ``make()`` returns a new design object; ``params`` are the record's parameters (or the ``--set`` values),
    ``dimensions`` the record's parameter dimensions where known (for the settings check); ``alarm_words`` and
    ``alarm_targets``, where known (:func:`alarm_vocabulary` of the database), what an alarm class may name.
    """

    spec: str
    make: Callable[[], Design]
    bus: Bus
    params: dict = field(default_factory=dict)
    dimensions: dict = field(default_factory=dict)
    block_class: type = DesignBlock
    record_id: str = "design"
    alarm_words: frozenset[str] | None = None
    alarm_targets: frozenset[str] | None = None
    #: the base steps (s) of the database's scenarios, where known: the design's sample time must be a whole
    #: multiple of one of them to run in any
    base_steps: tuple[float, ...] = ()


def base_steps(db) -> tuple[float, ...]:
    """The base steps (s) of the scenarios of ``db`` that are flown (those that resolve), smallest first."""
    from ..graph.assemble import resolve_scenario, scenario_ids

    steps = set()
    for sid in scenario_ids(db):
        try:
            steps.add(resolve_scenario(db, sid).base_step)
        except (FesError, KeyError):  # a scenario that does not resolve is validate's to report
            continue
    return tuple(sorted(steps))


def _whole_multiple(ts: float, h: float) -> bool:
    k = round(ts / h)
    return k >= 1 and abs(k * h - ts) <= 1e-9 * ts


def alarm_vocabulary(db) -> tuple[frozenset[str], frozenset[str]]:
    """What the figures of merit understand in an alarm class ``fault.target`` on this database: the words
    that name a fault mode of one of its fault types (``jam``, ``solid_jam``, ``bias`` ..., with ``any``,
    ``fault`` and ``disturbance``), and its records (a target is a record id); the records None where none is
    one a fault can act on (a database of a bus alone says nothing about targets)."""
    from ..fom.faults import DETECT_ONLY, DISTURBANCE, WILDCARD, Fault

    words = {DETECT_ONLY, WILDCARD, DISTURBANCE}
    roles = []
    for name, rt in db.types.items():
        if name.startswith("fault."):
            words |= Fault("", name, "", {}).words
            roles.extend(r for r in rt.role_specs.values() if r.name == "target")
    targetable = any(role.admits(r.type) for r in db.records.values() for role in roles)
    return frozenset(words), frozenset(db.records) if targetable else None


class CallTimeout(Exception):
    """A call of the design did not return within its time limit (raised in it by :class:`CallTimer`)."""


class CallTimer:
    """A time limit (s) on each call of an in-process design, kept by a POSIX timer: its SIGALRM raises
    :class:`CallTimeout` in the call, and again every second should the design catch it.

    It interrupts Python code only (a call stuck in compiled code is stopped once it is back in Python), and only
    on the main thread of a platform that has SIGALRM; elsewhere, or with ``active`` False (an isolated design,
    which its worker's timeout bounds), :attr:`active` is False and calls are not bounded. Entered around the
    calls; the SIGALRM handler and a timer that was running before are restored on exit.
    """

    #: how often (s) the timer fires again after the limit, for a design that catches the first
    REFIRE = 1.0

    def __init__(self, limit: float, active: bool = True):
        self.limit = float(limit)
        self.expired = False
        self.active = active and hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()

    def __enter__(self) -> "CallTimer":
        if self.active:
            self._handler = signal.signal(signal.SIGALRM, self._expire)
            self._before = signal.setitimer(signal.ITIMER_REAL, 0), _time.monotonic()
        return self

    def __exit__(self, *exc) -> None:
        if not self.active:
            return
        signal.setitimer(signal.ITIMER_REAL, 0)
        # (None: a handler installed outside Python, which cannot be put back)
        signal.signal(signal.SIGALRM, signal.SIG_DFL if self._handler is None else self._handler)
        (delay, interval), since = self._before
        if delay:  # what was left of it (it fires at once if it fell due meanwhile)
            signal.setitimer(signal.ITIMER_REAL, max(delay - (_time.monotonic() - since), 1e-6), interval)

    def _expire(self, signum, frame):
        self.expired = True  # (what the call raises may be turned into another error on its way out)
        raise CallTimeout(f"did not return within {self.limit:g} s")

    @contextmanager
    def call(self):
        """The body, one call of the design, within the limit."""
        if not self.active:
            yield
            return
        signal.setitimer(signal.ITIMER_REAL, self.limit, self.REFIRE)
        try:
            yield
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)

    @contextmanager
    def watching(self, design: Design):
        """Each call of ``design``'s ``reset`` and ``step`` within the limit while in the body, whoever makes it
        (a :class:`DesignBlock` in the engine, which fails the design's runs on the :class:`CallTimeout`)."""
        if not self.active:
            yield
            return

        def bounded(method):
            def call(*args, **kwargs):
                with self.call():
                    return method(*args, **kwargs)
            return call

        own = {name: vars(design).get(name) for name in ("reset", "step")}  # (put back after: a design may set them)
        for name in own:
            setattr(design, name, bounded(getattr(design, name)))
        try:
            yield
        finally:
            for name, method in own.items():
                if method is None:
                    delattr(design, name)
                else:
                    setattr(design, name, method)


def limited(design: Design, seconds: float) -> Design:
    """``design``; an isolated one answers each call within ``seconds`` (its worker's timeout), an in-process one
    is bounded by a :class:`CallTimer`."""
    if isinstance(design, IsolatedDesign):
        design.timeout = float(seconds)
    return design


def _bounded(timer: CallTimer, what: str, method, *args):
    """``method(*args)``, the design's call ``what`` (as the messages name it), within the time limit: its result,
    the seconds it took and "", or what it raised as the failure's message; a call past the limit raises
    :class:`CallTimeout`, which ends the suite."""
    try:
        with timer.call():
            t0 = _time.perf_counter()
            out = method(*args)
            return out, _time.perf_counter() - t0, ""
    except (CallTimeout, WorkerTimeout) as exc:
        line = user_line(exc)  # where an in-process design was stopped (an isolated one's worker is gone)
        raise CallTimeout(f"{what} did not return within {timer.limit:g} s"
                          + (f" (stopped at {line})" if line else "")) from None
    except DESIGN_ERRORS as exc:
        return None, 0.0, f"{what} raised {design_raised(exc)}"


def check_design(subject: Subject, traces: InputTraces | None = None, *, n_runs: int = 8, duration: float = 10.0,
                 seed: int = 0, scenario_failures: list[str] | None = None, timeout: float = CALL_TIMEOUT,
                 echo: Callable[..., None] | None = None) -> ConformanceReport:
    """Run the suite on ``subject`` with ``traces`` (default: :func:`synthetic_inputs`).

    ``timeout`` (s): the longest a call of the design (``reset``, a ``step``) may take; ``echo``: called with the
    report's lines as they come (see :class:`ConformanceReport`).
    """
    source = traces.source if traces is not None else _synthetic_source(n_runs, duration)
    report = ConformanceReport("", "", subject.spec, source, echo=echo)
    try:
        design, failure = limited(subject.make(), timeout), ""
    except UsageError:
        raise
    except FesError as exc:
        design, failure = None, exc.message
    if design is not None:
        report.design, report.version = str(getattr(design, "name", "")), str(getattr(design, "version", ""))
    if echo is not None:
        for line in report.head():
            echo(line)
    if design is None:
        report.add("declarations", FAIL, failure)
    else:
        try:
            with CallTimer(timeout, active=not isinstance(design, IsolatedDesign)) as timer:
                _run(report, subject, design, traces, n_runs, duration, seed, scenario_failures, timer)
        except CallTimeout as exc:
            report.add(report.running, FAIL, str(exc))
        finally:
            design.close()
    _not_run(report, subject, scenario_failures)
    return report


def _not_run(report, subject, scenario_failures) -> None:
    """The checks of a complete suite that a stopped one did not reach, reported as not run (but the scenario's
    verdict: it was simulated before the suite)."""
    done = {c.name for c in report.checks}
    why = f"not run: {report.checks[-1].name} failed"
    for name, applies in (("alarm classes", subject.alarm_words is not None), ("bus signals", True),
                          ("settings", True), ("reset", True), ("steps and outputs", True), ("finite outputs", True),
                          ("determinism", True), ("batch invariance", True), ("in the engine", True),
                          ("in the scenario", scenario_failures is not None), ("time per step", True)):
        if not applies or name in done:
            continue
        if name == "in the scenario":
            _scenario_check(report, scenario_failures)
        else:
            report.add(name, SKIP, why)


def _scenario_check(report, failures: list[str]) -> None:
    report.add("in the scenario", FAIL if any(failures) else PASS,
               "\n".join(f for f in failures if f) or "no run failed in the simulated scenario")


def _filter_stability(report, design) -> None:
    """A state-space design's filter (discrete, at the design's sample time): an eigenvalue outside the unit
    circle makes its residuals grow without bound, whatever the inputs (a FAIL); one on it (an integrator) lets
    them drift (noted)."""
    from .statespace import StateSpaceDesign, stability

    if not isinstance(design, StateSpaceDesign) or not design.filter.n_states:
        return
    verdict, radius = stability(design.filter)
    if verdict == "unstable":
        report.add("filter stability", FAIL, unstable_message(radius))
    elif verdict == "marginal":
        report.add("filter stability", INFO, "an eigenvalue on the unit circle (an integrator): its residuals may "
                   "drift with the inputs' offsets")
    else:
        report.add("filter stability", PASS, f"eigenvalues within the unit circle (largest modulus {radius:.4g})")


def unstable_message(radius: float) -> str:
    """What check-design and validate say of an unstable filter (:func:`fes.fdd.statespace.stability`)."""
    return (f"the filter's largest eigenvalue is {radius:.6g} in modulus, outside the unit circle: its residuals "
            "grow without bound")


def missing_targets(design, targets) -> list[str]:
    """The design's alarm classes whose target is no record of the database (``targets``, :func:`alarm_vocabulary`;
    None: nothing known), each as ``jam.act_ail_lii: no record 'act_ail_lii' in the database; did you mean ...``."""
    if targets is None:
        return []
    return [f"{a.name}: no record {a.target!r} in the database" + suggest(a.target, targets)
            for a in design.alarm_classes if a.target and a.target not in targets]


def _alarm_classes(report, design, words, targets) -> None:
    """An alarm class on a record the database does not have fails (a typo: no fault is ever isolated to it);
    one whose fault word names no fault mode of the database is noted: its alarms detect, but none counts as a
    correct isolation (a class of the design's own, or a typo)."""
    no_target = missing_targets(design, targets)
    if no_target:
        report.add("alarm classes", FAIL, "; ".join(no_target))
        return
    odd = [a.name for a in design.alarm_classes if a.fault not in words]
    if odd:
        report.add("alarm classes", INFO, "; ".join(f"{n}: {n.partition('.')[0]!r} names no fault mode of the "
                                                 "database (its alarms detect, but never isolate correctly)"
                                                 for n in odd))
    else:
        report.add("alarm classes", PASS, ", ".join(a.name for a in design.alarm_classes))


def _block(subject: Subject, design: Design, n_runs: int, run_indices, seed: int = 0) -> DesignBlock:
    params = Params({k: (v if isinstance(v, str) else np.broadcast_to(np.asarray(v, float), (n_runs, *np.shape(v))))
                     for k, v in subject.params.items()})
    ctx = BlockContext(subject.record_id, n_runs, float(design.sample_time), seed=seed,
                       run_indices=np.asarray(run_indices, dtype=np.int64), noise=False)
    return subject.block_class(params, ctx, design, bus=subject.bus, strict=True)


def _run(report, subject, design, traces, n_runs, duration, seed, scenario_failures, timer: CallTimer) -> None:
    from .api import declaration_problems

    problems = declaration_problems(design)
    if problems:
        report.add("declarations", FAIL, "\n".join(problems))
        return
    n_res, n_alarm, n_est = len(design.residuals), len(design.alarms), len(design.estimates)
    report.add("declarations", PASS, f"{counted(len(design.inputs), 'input')}, {counted(n_res, 'residual')}, "
               f"{counted(n_alarm, 'alarm class', 'alarm classes')} "
               f"({', '.join(a.name for a in design.alarm_classes)}), "
               f"{counted(n_est, 'estimate')}, sample time {design.sample_time:g} s")
    if not timer.active and not isinstance(design, IsolatedDesign):
        report.add("time limit", INFO, "none in process here (no SIGALRM on this platform, or not the main "
                   "thread): a call that hangs hangs the suite; isolate the design to bound its calls")
    if subject.base_steps and not any(_whole_multiple(float(design.sample_time), h) for h in subject.base_steps):
        steps = ", ".join(f"{h:g} s" for h in subject.base_steps)
        report.add("sample time", FAIL, f"{design.sample_time:g} s is not a whole multiple of the base step of any "
                   f"scenario in the database ({steps}): the design would run in none")
        return
    if subject.alarm_words is not None:
        _alarm_classes(report, design, subject.alarm_words, subject.alarm_targets)
    refusals = subject.bus.refusals(design.name, subject.record_id, design.inputs)
    if refusals:
        report.add("bus signals", FAIL, "\n".join(refusals))
        return
    report.add("bus signals", PASS, f"{len(design.inputs)} signals on {subject.bus.where()}, all readable")
    slow = [s.name for s in subject.bus.signals if s.name in design.inputs and s.sample_rate > 0
            and s.sample_rate * design.sample_time < 1 - 1e-9]
    if slow:
        report.add("signal rates", INFO, "sampled faster than the bus refreshes them: " + ", ".join(slow))

    wrong_dim = []
    for k, dim in subject.dimensions.items():
        spec = design.settings.get(k)
        if spec is not None and dim not in ("text", spec.dimension):
            wrong_dim.append(f"setting {k!r} is given as {dim}, design {design.name!r} declares it in {spec.unit} "
                             f"({spec.dimension})")
    traces = traces or synthetic_inputs(design, n_runs, duration, seed)
    n = traces.n_runs
    runs = traces.run_indices if traces.run_indices is not None else np.arange(n)
    try:
        block = _block(subject, design, n, runs, seed)
    except AssemblyError as exc:
        report.add("settings", FAIL, "\n".join(p.message for p in exc.problems))
        return
    if wrong_dim:
        report.add("settings", FAIL, "\n".join(wrong_dim))
        return
    settings = block.settings
    report.add("settings", PASS, (", ".join(f"{k} = {_fmt(v)}" for k, v in settings.items()) or "(none)"))
    _filter_stability(report, design)

    def ctx_for(rows) -> DesignContext:
        return DesignContext(subject.record_id, len(rows), float(design.sample_time), seed=seed,
                             run_indices=np.asarray(runs)[rows], noise=False,
                             initial_inputs=traces.values[rows, 0, :])

    def run(d: Design, rows, label: str = "", timed: list | None = None):
        """Outputs (R, A, E) of design ``d`` on the runs ``rows``, or a failure message naming the call (a design
        may fail only later in a flight) after ``label``; a call past the time limit raises :class:`CallTimeout`."""
        rows = np.asarray(rows)
        where = f"{label}: " if label else ""
        *_, failure = _bounded(timer, f"{where}reset({len(rows)}, ...)", d.reset, len(rows),
                               {k: v[rows].copy() for k, v in settings.items()}, ctx_for(rows))
        if failure:
            return failure
        T = len(traces.time)
        R = np.empty((len(rows), T, n_res))
        A = np.empty((len(rows), T, n_alarm))
        E = np.empty((len(rows), T, n_est))
        for k, t in enumerate(traces.time):
            u = np.ascontiguousarray(traces.values[rows, k, :])
            what = f"{where}step call {k + 1} (t = {t:g} s)"
            out, seconds, failure = _bounded(timer, what, d.step, float(t), u)
            if failure:
                return failure
            if timed is not None:
                timed.append(seconds)
                slow = _too_slow(timed, len(rows), T, float(design.sample_time))
                if slow:
                    return f"{what}: {slow}"
            res, alarms, est, bad, problem = check_outputs(out, len(rows), n_res, n_alarm, n_est)
            if res is None:
                return f"{what}: {problem[1]}"
            R[:, k], A[:, k], E[:, k] = res, alarms, est
        return R, A, E

    all_rows = np.arange(n)
    report.begin("reset")
    *_, failure = _bounded(timer, f"reset({n}, ...)", design.reset, n, {k: v.copy() for k, v in settings.items()},
                           ctx_for(all_rows))
    if failure:
        report.add("reset", FAIL, failure)
        return
    report.add("reset", PASS, f"{n} runs")

    report.begin("steps and outputs")
    timed: list[float] = []
    ref = run(design, all_rows, timed=timed)
    if isinstance(ref, str):
        report.add("steps and outputs", FAIL, ref)
        return
    report.add("steps and outputs", PASS, f"residuals ({n}, {n_res}), alarms ({n}, {n_alarm})"
               + (f", estimates ({n}, {n_est})" if n_est else "") + f" at each of {len(traces.time)} samples")
    R, A, E = ref
    bad = []
    for what, X in (("residuals", R), ("alarms", A), ("estimates", E)):
        nonfinite = ~np.isfinite(X)
        if nonfinite.any():
            r, k, c = (int(i[0]) for i in np.nonzero(nonfinite))
            bad.append(f"{what}[{c}] is {X[r, k, c]} in run {int(runs[r])} at t = {traces.time[k]:g} s "
                       f"({int(nonfinite.any(axis=(1, 2)).sum())} of {n} runs)")
    not_binary = np.isfinite(A) & (A != 0) & (A != 1)
    if not_binary.any():
        r, k, c = (int(i[0]) for i in np.nonzero(not_binary))
        bad.append(f"alarms[{c}] is {A[r, k, c]:g} in run {int(runs[r])} at t = {traces.time[k]:g} s, expected 0 "
                   "or 1")
    report.add("finite outputs", FAIL if bad else PASS, "\n".join(bad) or
               f"no NaN or Inf, alarms 0/1; {int(A.max(axis=1).any(axis=1).sum())} of {n} runs raise an alarm")

    # Determinism: the same instance after reset, and a new instance.
    report.begin("determinism")
    problems = []
    for label, make in (("after reset", lambda: design), ("a new instance", subject.make)):
        try:
            d = limited(make(), timer.limit)
        except DESIGN_ERRORS as exc:
            problems.append(f"{label}: raised {design_raised(exc)}")
            continue
        try:
            again = run(d, all_rows, label)
        finally:
            if d is not design:
                d.close()
        if isinstance(again, str):
            problems.append(again)
            continue
        diffs = [what for what, X, Y in zip(("residuals", "alarms", "estimates"), ref, again)
                 if not np.array_equal(X, Y, equal_nan=True)]
        if diffs:
            k = int(np.argmax(np.any(~_same(ref[0], again[0]), axis=(0, 2)))) if "residuals" in diffs else 0
            problems.append(f"{label}: {', '.join(diffs)} differ" + (f" (first at t = {traces.time[k]:g} s)"
                                                                      if "residuals" in diffs else ""))
    report.add("determinism", FAIL if problems else PASS, "\n".join(problems) or
               "bit-identical after reset and from a new instance")
    deterministic = not problems

    # Batch invariance: a few runs alone, and the batch reversed.
    worst, exact, problems = 0.0, True, []
    single_times: list[float] = []
    if deterministic:
        report.begin("batch invariance")
    for i in range(min(n, 3) if deterministic else 0):
        alone = run(design, [i], f"run {int(runs[i])} alone", single_times if i == 0 else None)
        if isinstance(alone, str):
            problems.append(alone)
            continue
        w, e, msg = _compare((R[i:i + 1], A[i:i + 1], E[i:i + 1]), alone, f"run {int(runs[i])} alone")
        worst, exact = max(worst, w), exact and e
        if msg:
            problems.append(msg)
    if n > 1 and deterministic:
        rev = all_rows[::-1]
        back = run(design, rev, "batch in reverse order")
        if isinstance(back, str):
            problems.append(back)
        else:
            w, e, msg = _compare((R[rev], A[rev], E[rev]), back, "batch in reverse order")
            worst, exact = max(worst, w), exact and e
            if msg:
                problems.append(msg)
    if not deterministic:
        report.add("batch invariance", SKIP, "not comparable: the design is not deterministic")
    else:
        report.add("batch invariance", FAIL if problems else PASS, "\n".join(problems) or (
            "runs alone and the batch reversed give bit-identical outputs" if exact else
            f"runs alone and the batch reversed agree within {worst:.1e} (relative); not bit-identical"))

    # In the engine: the block, wired from replayed bus signals, gives the direct results.
    if deterministic:
        report.begin("in the engine")
        with timer.watching(design):
            engine = _engine_check(subject, design, traces, runs, seed, ref)
        report.add(*engine)
    else:
        report.add("in the engine", SKIP, "not comparable: the design is not deterministic")
    if scenario_failures is not None:
        _scenario_check(report, scenario_failures)

    # Time per step.
    per_batch = float(np.median(timed)) if timed else float("nan")
    per_run = per_batch / n
    single = float(np.median(single_times)) if single_times else float("nan")
    ts = float(design.sample_time)
    detail = (f"{per_batch * 1e6:.1f} us per step for {n} runs ({per_run * 1e6:.2f} us per run and step), "
              + (f"{single * 1e6:.1f} us for 1 run; " if single_times else "")
              + f"{ts / per_run:,.3g}x real time per run")
    report.add("time per step", FAIL if per_run > ts else PASS,
               detail + (": slower than real time" if per_run > ts else ""))


#: steps of the first pass timed before the suite may be stopped for a design too slow to check
SLOW_AFTER_STEPS = 5
#: the longest (s) the whole suite may be expected to take for a design slower than real time (it fails the
#: time per step anyway): past it, the suite stops early rather than for tens of minutes
SLOW_SUITE_BUDGET = 300.0
#: passes over the inputs the suite makes (the first, determinism, batch invariance, one run alone, the engine)
_PASSES = 6


def _too_slow(timed: list[float], n_runs: int, n_steps: int, sample_time: float) -> str:
    """Why the suite stops now (the first pass's steps so far in ``timed``, s each): slower than real time per run
    and expected to take more than :data:`SLOW_SUITE_BUDGET`; "" otherwise."""
    if len(timed) < SLOW_AFTER_STEPS:
        return ""
    per_step = float(np.median(timed))
    expected = per_step * n_steps * _PASSES
    if per_step / n_runs <= sample_time or expected <= SLOW_SUITE_BUDGET:
        return ""
    return (f"{per_step:.3g} s a step for {n_runs} runs, {sample_time * n_runs / per_step:.3g}x real time per run: "
            f"slower than real time, and the suite would take some {expected / 60:.0f} min; stopped (fewer "
            "--runs or a shorter --duration checks the rest)")


def _same(X, Y):
    return (X == Y) | (np.isnan(X) & np.isnan(Y))


def _compare(ref, got, label):
    worst, exact = 0.0, True
    for what, X, Y in zip(("residuals", "alarms", "estimates"), ref, got):
        if X.size == 0:
            continue
        if what == "alarms":
            if not np.array_equal(X, Y):
                k = int(np.argmax(np.any(X != Y, axis=(0, 2))))
                return worst, False, f"{label}: alarms differ from the batch's (first at sample {k})"
            continue
        same = _same(X, Y)
        exact = exact and bool(same.all())
        scale = 1.0 + np.abs(np.where(np.isfinite(X), X, 0.0))
        err = np.where(same, 0.0, np.abs(X - Y) / scale)
        err = np.where(np.isnan(err), np.inf, err)
        w = float(err.max())
        worst = max(worst, w)
        if w > BATCH_RTOL:
            k = int(np.argmax(np.any(err > BATCH_RTOL, axis=(0, 2))))
            return worst, False, (f"{label}: {what} differ from the batch's by {w:.1e} (relative), first at "
                                  f"sample {k}: the design mixes runs")
    return worst, exact, ""


class _Replay(Block):
    """Outputs recorded signals of one source record at the design's samples (held)."""

    type_name = "fdd.conformance.replay"
    held = True

    def __init__(self, name, n_runs, ts, ports: dict[str, np.ndarray], run_indices):
        super().__init__(Params(), BlockContext(name, n_runs, ts, run_indices=run_indices))
        self.sample_time = ts
        self._data = ports
        for p in ports:
            self.add_output(p)

    def output(self, t, x, z, u):
        k = int(round(t / self.sample_time))
        return {p: np.ascontiguousarray(v[:, min(k, v.shape[1] - 1)]) for p, v in self._data.items()}


def _engine_check(subject, design, traces, runs, seed, ref):
    from ..graph.engine import Engine
    from ..graph.graph import Graph

    name = "in the engine"
    ts = float(design.sample_time)
    n = traces.n_runs
    try:
        block = _block(subject, design, n, runs, seed)
        g = Graph(base_step=ts)
        sources: dict[str, dict[str, np.ndarray]] = {}
        for j, sig in enumerate(design.inputs):
            rec, _, port = sig.rpartition(".")
            sources.setdefault(rec, {})[port] = traces.values[:, :, j]
        if block.name in sources:
            return name, SKIP, f"the design's record id {block.name!r} is also a signal source"
        for rec, ports in sources.items():
            g.add(_Replay(rec, n, ts, ports, np.asarray(runs, dtype=np.int64)))
        g.add(block)
        for port, src in block.wiring().items():
            g.connect(src, f"{block.name}.{port}")
        duration = float(traces.time[-1] - traces.time[0])
        log = [f"{block.name}.residuals", f"{block.name}.alarms"]
        res = Engine(g).run(duration, log=log)
    except FesError as exc:
        return name, FAIL, exc.message
    except DESIGN_ERRORS as exc:
        return name, FAIL, f"{type(exc).__name__}: {exc}"
    R, A, _ = ref
    if not design.direct_feedthrough:  # outputs lag one sample, zero at the start
        R = np.concatenate([np.zeros_like(R[:, :1]), R[:, :-1]], axis=1)
        A = np.concatenate([np.zeros_like(A[:, :1]), A[:, :-1]], axis=1)
    got_r = res[log[0]].astype(float)
    got_a = res[log[1]].astype(float)
    T = min(got_r.shape[1], R.shape[1])
    with np.errstate(over="ignore"):  # as the engine logs them (a value beyond float32's range is inf there too)
        r32 = R[:, :T].astype(np.float32).astype(float)
    if not (np.array_equal(got_a[:, :T], A[:, :T]) and np.allclose(got_r[:, :T], r32, rtol=1e-6, atol=0,
                                                                    equal_nan=True)):
        return name, FAIL, ("as a block in a graph it gives other outputs than called directly (does it keep "
                            "state outside reset()?)")
    return name, PASS, f"wired from replayed bus signals, {T} samples at {ts:g} s match the direct calls"


def _fmt(v: np.ndarray) -> str:
    v = np.asarray(v)
    first = v[0] if v.ndim else v
    uniform = v.ndim == 0 or bool(np.all(v == v[:1]))
    text = np.array2string(np.asarray(first), precision=6, separator=" ") if np.ndim(first) else f"{float(first):g}"
    return text if uniform else text + " (run 0; varies per run)"


def parse_set(items: list[str]) -> tuple[dict, dict]:
    """``["threshold=0.5deg", "window=2 s"]`` -> SI values and dimensions, for ``--set``."""
    values, dims = {}, {}
    for item in items or []:
        name, sep, text = item.partition("=")
        name, text = name.strip(), text.strip()
        if not sep or not name or not text:
            raise UsageError(f"--set {item!r}: expected NAME=VALUE[UNIT] (threshold=0.5deg)")
        num, unit = _split_unit(text)
        try:
            nums = [float(x) for x in num.replace(",", " ").split()]
        except ValueError:
            raise UsageError(f"--set {item!r}: expected a number and a unit of the vocabulary (0.5deg), got "
                             f"{text!r}") from None
        if not nums:
            raise UsageError(f"--set {item!r}: no value")
        if unit not in UNITS:
            raise UsageError(f"--set {item!r}: unit {unit!r} is not in the unit vocabulary")
        v = UNITS[unit].to_si(np.asarray(nums[0] if len(nums) == 1 else nums))
        values[name], dims[name] = v, UNITS[unit].dimension
    return values, dims


def _split_unit(text: str) -> tuple[str, str]:
    """``"0.5deg"`` -> ("0.5", "deg"); ``"3 1/s"`` -> ("3", "1/s") (a unit starting with a digit needs a space)."""
    for sym in sorted(UNITS, key=len, reverse=True):
        head = text[: len(text) - len(sym)]
        if text.endswith(sym) and head.strip() and (sym[0].isalpha() or sym[0] == "%" or head.endswith(" ")):
            return head.strip(), sym
    return text, "1"
