"""State-space designs without code: a filter from MATLAB or python-control, read from ``.npz`` or ``.mat``.

A file holds the filter ``x+ = A x + B u, r = C x + D u`` (or ``dx/dt = A x + B u`` when continuous):

``A, B, C, D``
    the matrices (``D`` may be left out: zero);
``Ts``
    the sample time in s (``dt`` is accepted too). ``0`` or absent: continuous, discretised at the design's
    sample time; ``-1`` (MATLAB) or ``True`` (python-control): discrete with the sample time the record gives;
``inputs``
    the bus signal of each column of ``u`` (``record.port``), unless the record gives them;
``residuals``
    optional names of the rows of ``r`` (default ``r1 .. r<n>``).

Formats: ``.npz`` (``numpy.savez``, read without pickles), MATLAB ``.mat`` v5/v7 (``save -v7``, read by
``scipy.io``) and v7.3 (``save -v7.3``, HDF5, read by ``h5py``). In MATLAB, from an ``ss`` object ``F``::

    A = F.A; B = F.B; C = F.C; D = F.D; Ts = F.Ts;
    inputs = {'sen_beta.measured', 'sen_p.measured', 'fcl.ail_li_cmd'};
    save('filter.mat', 'A', 'B', 'C', 'D', 'Ts', 'inputs')

A ``fdd.statespace`` record points at the file and sets how residuals become alarms (see
:class:`StateSpaceDesign`); :func:`save_statespace` writes a python-control ``StateSpace`` as such a file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import ClassVar, Sequence

import numpy as np

from ..errors import AssemblyError, UsageError
from ..graph.block import BlockContext, Params, register_block
from .api import RULES, Design, DesignBlock, Setting, record_design
from .evaluation import AdaptiveThreshold, Cusum, Latch, ThresholdConfirm

DISCRETISATIONS = {"zoh": "zoh", "foh": "foh", "tustin": "bilinear"}


@dataclass
class StateSpaceFilter:
    """A linear filter as read from a file.

    ``dt``: 0.0 continuous, > 0 discrete with that sample time (s), ``None`` discrete with the sample time
    left to the record.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    dt: float | None = 0.0
    inputs: list[str] = field(default_factory=list)
    residuals: list[str] = field(default_factory=list)
    source: str = "<python>"

    def __post_init__(self):
        for k in "ABCD":
            if np.iscomplexobj(getattr(self, k)):  # (numpy would drop the imaginary parts with a warning)
                raise UsageError(f"{self.source}: {k} has complex entries; a filter's matrices are real")
            try:
                v = np.asarray(getattr(self, k), dtype=float)
            except (TypeError, ValueError):
                kind = np.asarray(getattr(self, k)).dtype
                what = "text" if kind.kind in "US" else f"entries of dtype {kind}"
                raise UsageError(f"{self.source}: {k} must be a matrix of numbers, got {what}") from None
            setattr(self, k, np.atleast_2d(v) if v.size else np.zeros((0, 0)))
        n = self.A.shape[0]
        # the input and residual counts are those most of the file agrees on (B's columns, D's, the names), so
        # that the one matrix or name list that disagrees is the one blamed
        m = _agreed([self.B.shape[1]] if self.B.size else [], [self.D.shape[1]] if self.D.size else [],
                    [len(self.inputs)] if self.inputs else [])
        p = _agreed([self.C.shape[0]] if self.C.size else [], [self.D.shape[0]] if self.D.size else [],
                    [len(self.residuals)] if self.residuals else [])
        if not self.D.size:
            self.D = np.zeros((p, m))
        if n == 0:
            self.A, self.B, self.C = np.zeros((0, 0)), np.zeros((0, m)), np.zeros((p, 0))
        problems = []
        if self.A.shape != (n, n):
            problems.append(f"A is {_dims(self.A)}, expected square")
        if self.B.shape != (n, m):
            problems.append(f"B has {self.B.shape[1]} columns for {m} inputs" if self.B.shape[0] == n else
                            f"B is {_dims(self.B)}, expected {n} x {m} (states x inputs)")
        if self.C.shape != (p, n):
            problems.append(f"C has {self.C.shape[0]} rows for {p} residuals" if self.C.shape[1] == n else
                            f"C is {_dims(self.C)}, expected {p} x {n} (residuals x states)")
        if self.D.shape != (p, m):
            problems.append(f"D is {_dims(self.D)}, expected {p} x {m} (residuals x inputs)")
        for k in "ABCD":
            if not np.all(np.isfinite(getattr(self, k))):
                problems.append(f"{k} has NaN or Inf entries")
        if self.dt is not None and not (math.isfinite(self.dt) and self.dt >= 0):
            problems.append(f"sample time {self.dt!r} is not 0 (continuous), -1 (unspecified) or positive")
        if problems:
            raise UsageError(f"{self.source}: " + "; ".join(problems))
        if not self.residuals:
            self.residuals = [f"r{i + 1}" for i in range(p)]

    @property
    def n_states(self) -> int:
        return self.A.shape[0]

    @property
    def n_inputs(self) -> int:
        return self.B.shape[1]

    @property
    def n_outputs(self) -> int:
        return self.C.shape[0]

    @property
    def continuous(self) -> bool:
        return self.dt == 0.0

    def discretised(self, sample_time: float, method: str = "zoh") -> StateSpaceFilter:
        """The filter at ``sample_time`` (s): discretised if continuous (scipy's cont2discrete), else checked."""
        if not self.continuous:
            if self.dt is not None and not math.isclose(self.dt, sample_time, rel_tol=1e-9):
                raise UsageError(f"{self.source}: the filter is discrete at {self.dt:g} s, the design samples at "
                                 f"{sample_time:g} s; resample it where it was designed (d2d in MATLAB)")
            return replace(self, dt=float(sample_time))
        from scipy.signal import cont2discrete

        if method not in DISCRETISATIONS:
            raise UsageError(f"discretisation {method!r}: expected one of {', '.join(DISCRETISATIONS)}")
        Ad, Bd, Cd, Dd, _ = cont2discrete((self.A, self.B, self.C, self.D), sample_time, DISCRETISATIONS[method])
        return replace(self, A=Ad, B=Bd, C=Cd, D=Dd, dt=float(sample_time))


def stability(filt: StateSpaceFilter) -> tuple[str, float]:
    """A discrete filter's stability: ``("unstable", radius)`` for an eigenvalue of A outside the unit circle
    (its residuals grow without bound, whatever the inputs), ``("marginal", radius)`` for one on it (an
    integrator: its residuals may drift with the inputs' offsets), else ``("stable", radius)``; the radius is
    the largest eigenvalue's modulus (0 for a filter without states). What ``fes check-design`` fails and
    ``fes validate`` refuses alike."""
    if not filt.n_states:
        return "stable", 0.0
    radius = float(np.max(np.abs(np.linalg.eigvals(filt.A))))
    if radius > 1.0 + 1e-9:
        return "unstable", radius
    return ("marginal" if radius > 1.0 - 1e-9 else "stable"), radius


def _agreed(*votes: list[int]) -> int:
    """The count most of ``votes`` give (each a list of none or one count, the first's on a tie), or 0."""
    counts = [v[0] for v in votes if v]
    return max(counts, key=lambda k: (counts.count(k), -counts.index(k))) if counts else 0


def _dims(a: np.ndarray) -> str:
    return " x ".join(str(k) for k in a.shape)


# -- files ------------------------------------------------------------------------------------------------------


def load_statespace(path: str | Path) -> StateSpaceFilter:
    """Read a filter from ``.npz``, ``.mat`` v5/v7 or ``.mat`` v7.3 (HDF5)."""
    path = Path(path)
    if not path.is_file():
        raise UsageError(f"{path}: no such state-space file")
    suffix = path.suffix.lower()
    try:
        if suffix == ".npz":
            data = _read_npz(path)
        elif suffix == ".mat":
            import h5py

            if h5py.is_hdf5(str(path)):
                data = _read_mat73(path)
            elif not _mat5_header(path):
                raise UsageError(f"{path}: not a MATLAB .mat file (v5/v7 or v7.3, as MATLAB's save -v7 or -v7.3 "
                                 "writes one)")
            else:
                data = _read_mat5(path)
        else:
            raise UsageError(f"{path}: a state-space file is .npz or .mat, not {suffix or 'without extension'}")
    except UsageError:
        raise
    except Exception as exc:  # noqa: BLE001 - a corrupt file of any kind is the user's input
        why = str(exc).strip() or type(exc).__name__
        raise UsageError(f"{path}: cannot be read as a {suffix} state-space file (a damaged or truncated file? "
                         f"{why})") from None
    missing = [k for k in "ABC" if k not in data]
    if missing:
        raise UsageError(f"{path}: missing matrices {', '.join(missing)} (expected A, B, C and optionally D, Ts, "
                         f"inputs, residuals); found: {', '.join(sorted(data)) or 'nothing'}")
    dt = data.get("Ts", data.get("dt", 0.0))
    dt = _sample_time(dt, path)
    return StateSpaceFilter(
        data["A"], data["B"], data["C"], data.get("D", np.zeros((0, 0))), dt,
        inputs=_names(data.get("inputs"), path, "inputs"), residuals=_names(data.get("residuals"), path, "residuals"),
        source=str(path),
    )


def _sample_time(v, path) -> float | None:
    if isinstance(v, (bool, np.bool_)):
        return None if v else 0.0
    a = np.asarray(v)
    if a.dtype.kind == "b":
        return None if bool(a.reshape(-1)[0]) else 0.0
    if a.size != 1 or a.dtype.kind not in "iuf":
        raise UsageError(f"{path}: Ts must be one number (s), got {v!r}")
    x = float(a.reshape(-1)[0])
    return None if x == -1 else x


def _names(v, path, what: str) -> list[str]:
    if v is None:
        return []
    if isinstance(v, str):
        return v.split()
    if isinstance(v, (list, tuple)):
        return [str(s).strip() for s in v]
    a = np.asarray(v)
    if a.dtype.kind in "US":
        return [str(s).strip() for s in a.reshape(-1)]
    raise UsageError(f"{path}: {what} must be names (strings), got an array of {a.dtype}")


def _mat5_header(path: Path) -> bool:
    """Whether the file opens with a MATLAB v5/v7 header: 128 bytes, the endian indicator ``IM`` or ``MI`` last
    (``MATLAB 5.0 MAT-file`` text first)."""
    with open(path, "rb") as f:
        head = f.read(128)
    return len(head) == 128 and head[126:128] in (b"IM", b"MI")


def _read_npz(path: Path) -> dict:
    import zipfile

    if not zipfile.is_zipfile(path):  # (numpy reads any other file as a pickle, and says to allow pickles)
        raise UsageError(f"{path}: not a .npz file (a zip of .npy arrays, as numpy.savez writes)")
    with np.load(path, allow_pickle=False) as f:
        return {k: f[k] for k in f.files}


def _read_mat5(path: Path) -> dict:
    from scipy.io import loadmat

    raw = loadmat(str(path), squeeze_me=False, chars_as_strings=True)
    out = {}
    for k, v in raw.items():
        if k.startswith("__"):
            continue
        if isinstance(v, np.ndarray) and v.dtype == object:  # a cell array of strings
            out[k] = [str(np.asarray(c).reshape(-1)[0]) if np.size(c) else "" for c in v.reshape(-1, order="F")]
        elif isinstance(v, np.ndarray) and v.dtype.kind == "U":  # a char row or matrix
            out[k] = [str(s).strip() for s in v.reshape(-1)]
        else:
            out[k] = v
    return out


def _read_mat73(path: Path) -> dict:
    """MATLAB v7.3: HDF5 with arrays stored column-major (transposed), chars as uint16, cells as references."""
    import h5py

    def value(f, ds):
        cls = ds.attrs.get("MATLAB_class", b"double")
        cls = cls.decode() if isinstance(cls, bytes) else str(cls)
        if ds.attrs.get("MATLAB_empty", 0):
            return [] if cls in ("cell", "char") else np.zeros((0, 0))
        data = ds[()]
        if cls == "char":
            chars = np.asarray(data).T  # MATLAB m x n chars -> rows of text
            return ["".join(chr(c) for c in row).strip() for row in np.atleast_2d(chars)]
        if cls == "cell":
            refs = np.asarray(data).T.reshape(-1, order="F")
            out = []
            for ref in refs:
                item = value(f, f[ref])
                out.append(item[0] if isinstance(item, list) and len(item) == 1 else item)
            return out
        if cls == "logical":
            return np.asarray(data).T.astype(bool)
        if data.dtype.names:
            raise UsageError(f"{path}: {ds.name} is complex; a filter has real matrices")
        return np.asarray(data, dtype=float).T

    out = {}
    with h5py.File(path, "r") as f:
        for k, ds in f.items():
            if k.startswith("#") or not isinstance(ds, h5py.Dataset):
                continue
            out[k] = value(f, ds)
    return out


def save_statespace(path: str | Path, sys=None, *, A=None, B=None, C=None, D=None, dt=None,
                    inputs: Sequence[str] = (), residuals: Sequence[str] = ()) -> Path:
    """Write a filter as ``.npz``: a python-control ``StateSpace`` (``sys``) or the matrices and ``dt``.

    Raises :class:`~fes.errors.UsageError`, writing nothing, for matrices whose shapes disagree or a count of
    ``inputs`` (or ``residuals``) names other than the filter's inputs (outputs)."""
    if sys is not None:
        A, B, C, D = sys.A, sys.B, sys.C, sys.D
        dt = sys.dt if dt is None else dt
    dt = 0.0 if dt is None or dt is False else (-1.0 if dt is True else float(dt))
    path = Path(path)
    who = f"save_statespace({str(path)!r})"
    if isinstance(inputs, str) or isinstance(residuals, str):
        raise UsageError(f"{who}: inputs and residuals are lists of names, not one string")
    if any(v is None for v in (A, B, C)):
        raise UsageError(f"{who}: give a StateSpace (sys) or the matrices A, B and C")
    filt = StateSpaceFilter(A, B, C, np.zeros((0, 0)) if D is None else D, None if dt == -1.0 else dt,
                            inputs=list(inputs), residuals=list(residuals), source=who)  # (checks the shapes)
    for what, names, count, of in (("input", inputs, filt.n_inputs, "columns of B"),
                                   ("residual", residuals, filt.n_outputs, "rows of C")):
        if names and len(names) != count:
            raise UsageError(f"{who}: {len(names)} {what} name{'s' if len(names) != 1 else ''} for the filter's "
                             f"{count} {what}s (the {of}); give one name each")
    arrays = {"A": np.asarray(A, float), "B": np.asarray(B, float), "C": np.asarray(C, float),
              "D": np.asarray(D if D is not None else np.zeros((np.shape(C)[0], np.shape(B)[1])), float),
              "Ts": np.asarray(dt)}
    if inputs:
        arrays["inputs"] = np.asarray(list(inputs), dtype=str)
    if residuals:
        arrays["residuals"] = np.asarray(list(residuals), dtype=str)
    np.savez(path, **arrays)
    return path if path.suffix == ".npz" else path.with_name(path.name + ".npz")


# -- the design --------------------------------------------------------------------------------------------------


class StateSpaceDesign(Design):
    """A discrete linear residual filter with a residual evaluation rule.

    Parameters
    ----------
    filt:
        The filter, discrete at ``filt.dt`` (use :meth:`StateSpaceFilter.discretised`).
    name, version, authors:
        The design's identity (a record's id by default).
    alarms:
        One alarm class for all residuals (raised when any residual's rule fires), or one per residual.
    evaluation:
        ``threshold`` (``|r| > threshold`` for ``confirmation_time``), ``adaptive`` (threshold
        ``threshold + gain * lowpass(|activity|, time_constant)``, ``activity`` an input signal) or ``cusum``
        (two-sided, ``drift`` and ``threshold``).
    initial:
        ``steady``: start the state at the steady state of the first input sample (no start-up transient;
        needs ``I - A`` invertible); ``zero``: start at zero.

    Settings (from the record; ``threshold``, ``gain`` and ``drift`` one value per residual, which a record made
    in Python may give once for all): ``threshold`` (required), ``confirmation_time``
    (s, default 0), ``latch`` (1 holds alarms once raised, default 0), and ``gain``, ``time_constant`` (s) for
    ``adaptive``, ``drift`` for ``cusum``; the residual's SI unit for thresholds, gains and drifts.
    """

    def __init__(self, filt: StateSpaceFilter, *, name: str = "statespace", version: str = "1",
                 authors: Sequence[str] = (), alarms: Sequence[str] = ("any",), evaluation: str = "threshold",
                 activity: str = "", initial: str = "steady"):
        if filt.dt is None or filt.dt <= 0:
            raise UsageError(f"{filt.source}: the filter must be discrete before it runs (discretised())")
        if not filt.inputs or len(filt.inputs) != filt.n_inputs:
            raise UsageError(f"{filt.source}: the filter has {filt.n_inputs} inputs but {len(filt.inputs)} input "
                             "signal names are given (record parameter 'inputs' or the file's 'inputs')")
        if len(filt.residuals) != filt.n_outputs:
            raise UsageError(f"{filt.source}: the filter has {filt.n_outputs} outputs but {len(filt.residuals)} "
                             "residual names are given")
        if evaluation not in RULES:
            raise UsageError(f"evaluation {evaluation!r}: expected {', '.join(RULES[:-1])} or {RULES[-1]}")
        if initial not in ("steady", "zero"):
            raise UsageError(f"initial {initial!r}: expected steady or zero")
        p = filt.n_outputs
        alarms = list(alarms) or ["any"]
        if len(alarms) not in (1, p):
            raise UsageError(f"{len(alarms)} alarm classes for {p} residuals: give one for all or one per residual")
        self.filter = filt
        self.name, self.version, self.authors = name, str(version), tuple(authors)
        self.description = f"state-space filter from {Path(filt.source).name}"
        self.sample_time = float(filt.dt)
        self.inputs = tuple(filt.inputs)
        self.residuals = tuple(filt.residuals)
        self.alarms = tuple(alarms)
        self.n_states = filt.n_states
        self.evaluation, self.initial = evaluation, initial
        if evaluation == "adaptive":
            if activity not in self.inputs:
                raise UsageError(f"adaptive evaluation needs 'activity', one of the filter's inputs "
                                 f"({', '.join(self.inputs)}); got {activity!r}")
            self._activity = self.inputs.index(activity)
        vec = (p,)
        # Every setting is declared whatever the rule, so one record type serves all three.
        self.settings = {
            "threshold": Setting(None, "1", "alarm threshold per residual (residual's SI unit)", vec, minimum=0),
            "confirmation_time": Setting(0.0, "s", "time a residual must stay over its threshold", minimum=0),
            "latch": Setting(0.0, "1", "1: an alarm stays on once raised", minimum=0, maximum=1),
            "gain": Setting(np.zeros(p), "1", "adaptive: threshold increase per unit of filtered |activity|",
                            minimum=0),
            "time_constant": Setting(1.0, "s", "adaptive: low-pass time constant of |activity|", positive=True),
            # a negative drift makes the sums grow without a change: an alarm in every run
            "drift": Setting(np.zeros(p), "1", "cusum: drift per residual (about half the change to detect)",
                             minimum=0),
        }
        self._CDAB = np.block([[filt.C, filt.D], [filt.A, filt.B]])
        self._M = None
        if initial == "steady" and filt.n_states:
            eye = np.eye(filt.n_states)
            if np.linalg.cond(eye - filt.A) > 1e12:
                raise UsageError(f"{filt.source}: I - A is singular (the filter has a pole at z = 1), so it has no "
                                 "steady state: set initial to 'zero'")
            self._M = np.linalg.solve(eye - filt.A, filt.B)  # x_ss = M u

    @property
    def statespace_filter(self) -> StateSpaceFilter:
        """The linear filter, for the linear figures (:mod:`.linear_figures`)."""
        return self.filter

    def reset(self, n_runs, settings, ctx):
        f = self.filter
        p = f.n_outputs
        self._x = None
        self._n = n_runs
        if self.evaluation == "cusum":
            self._rule = Cusum(settings["drift"], settings["threshold"])
        elif self.evaluation == "adaptive":
            self._rule = AdaptiveThreshold(settings["threshold"], settings["gain"], settings["time_constant"],
                                           self.sample_time, settings["confirmation_time"])
        else:
            self._rule = ThresholdConfirm(settings["threshold"], settings["confirmation_time"], self.sample_time)
        self._rule.reset(n_runs, p)
        self._latch = Latch()
        self._latch.reset(n_runs, len(self.alarms))
        self._latched = np.asarray(settings["latch"]).reshape(n_runs) > 0.5

    def step(self, t, u):
        f = self.filter
        if self._x is None:  # first sample: start at the steady state of the first input, or at zero
            self._x = (np.einsum("ij,rj->ri", self._M, u) if self._M is not None
                       else np.zeros((self._n, f.n_states)))
        # [r; x+] = [[C, D], [A, B]] [x; u], one product per run (einsum, not BLAS: no mixing across the batch
        # and a run's result does not depend on the batch size)
        ry = np.einsum("ij,rj->ri", self._CDAB, np.concatenate([self._x, u], axis=1))
        r, self._x = ry[:, :f.n_outputs], ry[:, f.n_outputs:]
        if self.evaluation == "adaptive":
            fired = self._rule.step(r, u[:, self._activity:self._activity + 1])
            self.threshold = self._rule.value
        else:
            fired = self._rule.step(r)
        alarms = fired.any(axis=1, keepdims=True) if len(self.alarms) == 1 else fired
        held = self._latch.step(alarms)
        alarms = np.where(self._latched[:, None], held, alarms)
        return r, alarms


@register_block
class StateSpaceDesignBlock(DesignBlock):
    """A state-space design record (type ``fdd.statespace``): a filter file and its residual evaluation.

    Record parameters: ``file`` (``.npz`` or ``.mat``, relative to the record's database file), ``inputs`` (bus
    signals, unless the file names them), ``residual_names``, ``residual_units`` (shown in the report),
    ``alarm_classes`` (one class or one per residual), ``sample_time`` (s; 0: the file's), ``discretisation``
    (``zoh``, ``foh``, ``tustin``, for a continuous filter), ``initial`` (``steady`` or ``zero``), ``evaluation``
    (``threshold``, ``adaptive``, ``cusum``), ``activity`` (for ``adaptive``), ``version``, ``authors``; every other
    parameter is a setting of :class:`StateSpaceDesign` (``threshold``, ``confirmation_time``, ``latch``, ``gain``,
    ``time_constant``, ``drift``).
    """

    type_name: ClassVar[str] = "fdd.statespace"
    FIXED_PARAMETERS: ClassVar[tuple[str, ...]] = (
        "file", "inputs", "residual_names", "residual_units", "alarm_classes", "sample_time", "discretisation",
        "initial", "evaluation", "activity", "version", "authors",
    )

    @classmethod
    def make_design(cls, params: Params, ctx: BlockContext) -> Design:
        from .. import files
        from .registry import base_dir_of

        def text(name: str, default: str = "") -> str:
            v = params.get(name, default)
            if not isinstance(v, str):
                raise AssemblyError.single(f"design record {ctx.name!r}: {name!r} must be text, got {v!r}")
            return v.strip()

        file = text("file")
        if not file:
            raise AssemblyError.single(f"design record {ctx.name!r} has no 'file' (a .npz or .mat filter file)")
        path = Path(file)
        if not path.is_absolute():
            path = base_dir_of(ctx) / path
        try:
            filt = load_statespace(files.local(path.resolve()))  # (a Dask worker elsewhere: the driver's copy)
            inputs = text("inputs").split()
            if inputs:
                filt.inputs = inputs
            residuals = text("residual_names").split()
            if residuals:
                filt.residuals = residuals
            st = params.get("sample_time")
            st = 0.0 if st is None else float(np.asarray(st).reshape(-1)[0])
            if st <= 0:
                if filt.dt is None or filt.dt == 0.0:
                    raise UsageError(f"{path}: the filter is {'continuous' if filt.dt == 0.0 else 'discrete without a sample time'}: "
                                     "give the design's sample_time in the record")
                st = filt.dt
            filt = filt.discretised(st, text("discretisation", "zoh") or "zoh")
            design = StateSpaceDesign(
                filt, name=ctx.name, version=text("version", "1") or "1", authors=tuple(text("authors").split(";"))
                if text("authors") else (), alarms=text("alarm_classes", "any").split() or ["any"],
                evaluation=text("evaluation", "threshold") or "threshold", activity=text("activity"),
                initial=text("initial", "steady") or "steady",
            )
            design.residual_units = tuple(text("residual_units").split())  # (checked with the declarations)
            design.source_files = (path,)  # the filter's numbers are the file's (DesignBlock.sources)
            return design
        except UsageError as exc:
            raise AssemblyError.single(f"design record {ctx.name!r}: {exc.message}") from None


def record_problems(db) -> list:
    """What ``fes validate`` finds wrong with the database's ``fdd.statespace`` records before anything flies:
    a filter file missing, unreadable or malformed, or one the record's names and sample time do not fit (the
    records' nominal values; :class:`~fes.errors.Problem` at each record)."""
    from ..errors import Problem

    out = []
    for rec in db.of_type(StateSpaceDesignBlock.type_name):
        try:
            record_design(rec).close()
        except AssemblyError as exc:
            out.extend(Problem(rec.location, p.message, "file") for p in exc.problems)
        except UsageError as exc:
            out.append(Problem(rec.location, exc.message, "file"))
    return out
