"""Sensors: what the flight control computer and the FDD designs see of a true signal.

A sensor record (``fesdb/sensors.xml``) of type ``sensor.<quantity>`` measures one scalar signal of that
dimension (:data:`fes.systems.faults.QUANTITIES`): ``sensor.angle`` (attitudes, alpha, beta, surface
positions), ``sensor.angular_rate`` (body rates), ``sensor.dimensionless`` (load factors), ``sensor.speed``
(airspeed), ``sensor.length`` (altitude), ``sensor.current`` (servo currents). It is a held block: at each
sample hit (every ``sample_time``, 0 meaning the base step) it computes, in this order,

1. sensing: ``m = scale_factor * value + bias + faults``; the bias, drift and oscillation faults act here,
   at the sensing element, so the filter and the delay act on them too;
2. a first-order filter of time constant ``time_constant``, discretised exactly for an input held over the
   sample (``f[k+1] = a f[k] + (1 - a) m[k]``, ``a = exp(-Ts / tau)``; the output is ``f[k]``); none when
   the time constant is 0;
3. a transport delay of ``delay`` seconds: whole samples from a buffer, and a fraction of a sample by
   linear interpolation between the two neighbouring samples (exact for a whole number of samples, and
   for a ramp);
4. white noise ``noise * w[k]`` (``w`` of unit variance from the per-run stream ``<record>.noise``; zero in
   a nominal run, ``ctx.noise`` False) and the noise-increase faults: ``noise`` is the standard deviation
   of the reading's noise, as sensor figures are given, unchanged by the filter and the delay;
5. quantisation to a multiple of ``quantum`` (round to nearest; none when 0);
6. a stuck fault freezes the output at its last value before onset.

The output reads the input of the same hit only where a run has neither filter nor a delay of a whole
sample (declared feedthrough then).

Sensor grades
    ``grade`` selects figures for the ``signal`` the sensor measures (:data:`GRADES`): ``transport`` (the
    benchmark default: estimates for a full-size transport aircraft, uncertain), ``subscale`` (the NASA
    GTM figures: noisier, with filters and delays) or ``custom`` (none). A figure the record leaves at 0
    (``noise``, ``time_constant``, ``delay``) takes the grade's value; ``bias`` adds to the grade's bias.
    Give ``grade = custom`` for a sensor without the grade's figures.

Monitoring sensors are these blocks: a fault on one changes only what is seen. The rod position sensor
inside a servo loop belongs to the actuator (:mod:`fes.systems.actuator`), where a fault moves the surface.
"""

from __future__ import annotations

import operator
from dataclasses import dataclass

import numpy as np

from ..blocks._base import ParameterError, compact, sample_time, scalar, text
from ..graph.block import Block, BlockContext, FusedBlocks, Params, RunStreams, register_block
from .faults import QUANTITIES, SignalFaults, accept_signal_faults, injections

_DEG = np.pi / 180.0
_KT = 1852.0 / 3600.0
_FT = 0.3048

#: the signals a grade has figures for, and the dimension of each
SIGNAL_QUANTITY = {
    "phi": "angle", "theta": "angle", "psi": "angle", "alpha": "angle", "beta": "angle",
    "surface": "angle", "rod": "angle",
    "p": "angular_rate", "q": "angular_rate", "r": "angular_rate",
    "nx": "dimensionless", "ny": "dimensionless", "nz": "dimensionless",
    "airspeed": "speed", "altitude": "length", "current": "current",
}  # fmt: skip
SIGNALS = (*SIGNAL_QUANTITY, "other")


@dataclass(frozen=True)
class Figures:
    """A grade's figures for one signal, in SI: noise standard deviation, bias, filter time constant, delay."""

    noise: float = 0.0
    bias: float = 0.0
    time_constant: float = 0.0
    delay: float = 0.0


def _transport() -> dict[str, Figures]:
    # Estimates for a full-size transport (REFERENCE section 4, uncertain): noise only.
    f = {s: Figures(0.01 * _DEG) for s in ("phi", "theta", "psi")}
    f.update({s: Figures(0.05 * _DEG) for s in ("p", "q", "r")})
    f.update({s: Figures(0.001) for s in ("nx", "ny", "nz")})  # 0.001 g as a load factor
    f.update({s: Figures(0.1 * _DEG) for s in ("alpha", "beta")})
    f.update(airspeed=Figures(0.3 * _KT), altitude=Figures(3.0 * _FT))
    f.update(surface=Figures(0.05 * _DEG), rod=Figures(0.05 * _DEG))
    return f


def _subscale() -> dict[str, Figures]:
    # NASA GTM figures (REFERENCE section 4). System-wide: a 15 ms bus delay on every signal and a 16 Hz
    # anti-alias filter, kept as a first-order lag where the sensor has no slower filter of its own.
    bus, aa = 0.015, 1.0 / (2.0 * np.pi * 16.0)
    f = {
        "phi": Figures(0.02 * _DEG, 0.0, aa, 0.040 + bus),
        "theta": Figures(0.02 * _DEG, -0.09 * _DEG, aa, 0.040 + bus),
        "psi": Figures(0.02 * _DEG, 0.0, aa, 0.040 + bus),
        "p": Figures(0.535 * _DEG, 0.0, aa, bus),
        "q": Figures(0.474 * _DEG, 0.0, aa, bus),
        "r": Figures(0.340 * _DEG, 0.0, aa, bus),
        "nx": Figures(0.0012, 0.0, 0.1, bus),
        "ny": Figures(0.0022, 0.0, 0.1, bus),
        "nz": Figures(0.0068, 0.0, 0.1, bus),
        "alpha": Figures(0.031 * _DEG, 0.0, 0.1, bus),
        "beta": Figures(0.033 * _DEG, 0.0, 0.1, bus),
        "airspeed": Figures(0.06 * _KT, 0.07 * _KT, aa, bus),
        "altitude": Figures(2.36 * _FT, 0.0, aa, bus),
        "surface": Figures(0.01 * _DEG, 0.0, aa, bus),
        "rod": Figures(0.01 * _DEG, 0.0, aa, bus),
    }
    return f


#: grade -> signal -> :class:`Figures` (a signal a grade does not list has no figures)
GRADES: dict[str, dict[str, Figures]] = {"transport": _transport(), "subscale": _subscale(), "custom": {}}


def figures(grade: str, signal: str) -> Figures:
    """The figures of ``grade`` for ``signal`` (all zero where the grade has none)."""
    return GRADES[grade].get(signal, Figures())


# -- helpers shared with the actuator's in-loop rod sensor --------------------------------------------------

#: samples drawn per run and per refill of a white sequence
CHUNK = 512


#: samples per refill where the draws are compiled (a refill is one call for all runs, so a short block costs
#: little and keeps the buffers small)
CHUNK_COMPILED = 64


def _chunk() -> int:
    from .. import kernels

    return CHUNK_COMPILED if kernels.enabled() else CHUNK


#: the sample a quiet run (a nominal run in a batch of noisy ones) draws: ``x + s * QUIET`` is ``x`` exactly for
#: every ``x`` and every amplitude ``s >= 0`` (-0.0 is IEEE 754's additive identity; +0.0 would turn a reading
#: of -0.0 into +0.0), so such a run reads what it reads alone, with the noise off
QUIET = -0.0


class WhiteSequence:
    """Sample ``k`` (n_runs,) of a per-run standard normal sequence, a pure function of (seed, run, name, k).

    Run ``i`` draws from ``RunStreams(seed, run_indices, name)``, a block of samples at a time (512 on the
    numpy path, 64 on the compiled one: the numbers do not depend on it); asking for the same ``k`` twice (the
    engine's output and update calls of one hit) gives the same numbers, and so does a restart from the
    initial state.
    """

    def __init__(self, ctx: BlockContext, purpose: str, quiet: np.ndarray | None = None):
        self.ctx = ctx
        self.name = f"{ctx.name}.{purpose}"
        runs = ctx.run_indices if len(ctx.run_indices) else np.arange(ctx.n_runs)
        self._runs = np.asarray(runs, dtype=np.int64)
        self.chunk = _chunk()
        #: the runs that draw :data:`QUIET` instead (a nominal run in a batch of noisy ones), or None
        self.quiet = quiet if quiet is not None and quiet.any() else None
        self._rewind()

    def _rewind(self) -> None:
        self._streams = None
        self._start = -self.chunk
        self._buf = None

    def __call__(self, k: int) -> np.ndarray:
        if k < self._start:
            self._rewind()
        if self._streams is None:
            self._streams = RunStreams(self.ctx.seed, self._runs, self.name)
        while k >= self._start + self.chunk:
            self._buf = self._streams.standard_normal_steps(self.chunk)
            self._start += self.chunk
            if self.quiet is not None:
                self._buf[:, self.quiet] = QUIET
        return self._buf[k - self._start]


class WhiteBank:
    """Sample ``k`` (M, n_runs) of M blocks' white sequences at once: row ``m`` is what
    ``WhiteSequence(ctxs[m], purpose)(k)`` gives, and zeros where ``ctxs[m]`` is None (a block without noise).
    For a fused group (:class:`FusedSensors`), drawn for all members together.

    Where the compiled draws are in use (:class:`fes.graph.block.RunStreams` with its generator states), the
    members' states are stacked and each step's numbers are drawn straight into the rows of one (M, n_runs)
    array by one call (:func:`fes.kernels.random.normals_rows`): no block of samples per member, no copy. That
    array is the bank's own and is overwritten at the next step: a caller reads it at once (the group's
    kernel does) and keeps no reference. Asking for the same ``k`` again gives the same numbers; an earlier
    ``k`` (a restart) rewinds to the initial states. Elsewhere, blocks of samples from each member's
    :class:`WhiteSequence`, copied into the rows.
    """

    def __init__(self, ctxs, purpose: str, n_runs: int, quiet: np.ndarray | None = None):
        self.quiet = quiet if quiet is not None and quiet.any() else None
        self.seqs = [None if c is None else WhiteSequence(c, purpose, self.quiet) for c in ctxs]
        self.n_runs = n_runs
        self.chunk = _chunk()
        self._start = -self.chunk
        self._buf = None
        self._rows = np.array([m for m, seq in enumerate(self.seqs) if seq is not None], dtype=np.int64)
        self._compiled = None  # the stacked generator states, on first use; False where the draws are numpy's
        self._k = -1  # the step whose numbers ``_now`` holds

    def _setup(self) -> None:
        states = []
        for m in self._rows:
            seq = self.seqs[m]
            st = RunStreams(seq.ctx.seed, seq._runs, seq.name)._states
            if st is None:  # numpy's own generators (the compiled draws failed their check)
                self._compiled = False
                return
            states.append(st.T)  # the words as rows (normals_rows's layout)
        self._initial = np.stack(states) if states else np.zeros((0, 4, self.n_runs), dtype=np.uint64)
        self._states = self._initial.copy()
        self._now = np.zeros((1, len(self.seqs), self.n_runs))  # rows of blocks without noise stay 0
        from ..kernels.random import normals_rows

        self._normals_rows = normals_rows  # (an import in the step costs a microsecond or two)
        self._compiled = True

    def __call__(self, k: int) -> np.ndarray:
        if self._compiled is None:
            self._setup()
        if self._compiled:
            if k != self._k:
                normals_rows = self._normals_rows
                if k < self._k:  # a restart: the streams from their start
                    self._states[...] = self._initial
                    self._k = -1
                while self._k < k:
                    normals_rows(self._states, self._rows, self._now)
                    self._k += 1
                if self.quiet is not None:
                    self._now[0][:, self.quiet] = QUIET
            return self._now[0]
        if k < self._start or k >= self._start + self.chunk:
            start = (k // self.chunk) * self.chunk
            buf = np.zeros((self.chunk, len(self.seqs), self.n_runs))
            for m, seq in enumerate(self.seqs):
                if seq is not None:
                    seq(start)  # the member's block of samples from ``start`` (a multiple of its own chunk)
                    buf[:, m] = seq._buf
            self._buf, self._start = buf, start
        return self._buf[k - self._start]


class WhiteSequences:
    """One :class:`WhiteSequence` per purpose, made on first use: ``white(purpose, k)``. The purposes in
    ``noise`` are the block's noise, which the batch's nominal run does not have (``BlockContext.quiet``); the
    others (a fault's extra noise) every run draws."""

    def __init__(self, ctx: BlockContext, noise: tuple[str, ...] = ()):
        self.ctx = ctx
        self.noise = noise
        self._seqs: dict[str, WhiteSequence] = {}

    def __call__(self, purpose: str, k: int) -> np.ndarray:
        seq = self._seqs.get(purpose)
        if seq is None:
            quiet = self.ctx.quiet if purpose in self.noise else None
            seq = self._seqs[purpose] = WhiteSequence(self.ctx, purpose, quiet)
        return seq(k)


class DelayLine:
    """A per-run transport delay at sample hits: ``y[k] = u(t_k - delay)``.

    ``delay / period = n + f`` per run (``n`` whole samples, ``0 <= f < 1``); the output interpolates
    linearly between ``u[k - n]`` and ``u[k - n - 1]``, which is exact when ``f`` is 0. The past inputs live
    in a buffer ``(n_runs, length)`` in the owner's discrete state, newest first.
    """

    def __init__(self, delay: np.ndarray, period: float):
        steps = np.asarray(delay, dtype=float) / period
        n = np.floor(steps + 1e-9)
        frac = steps - n
        frac = np.where(frac < 1e-9, 0.0, frac)
        self.whole = n.astype(np.int64)
        self.frac = frac
        self.length = int(np.max(self.whole + (frac > 0))) if len(steps) else 0
        #: whether some run reads the input of the same hit
        self.feedthrough = bool(np.any(self.whole == 0))
        self._rows = np.arange(len(steps))
        self._next = np.minimum(self.whole + 1, self.length)
        self._interp = bool(np.any(frac > 0))
        # where each run's samples sit in the flattened buffer (n_runs, length): sample j >= 1 back is column
        # j - 1; sample 0 (this hit's input) is not in the buffer
        width = max(self.length, 1)
        self._at = self._rows * width + np.maximum(self.whole - 1, 0)
        self._at_next = self._rows * width + np.maximum(self._next - 1, 0)
        self._now = self.whole == 0
        self._now_next = self._next == 0
        self._reads_now = bool(self._now.any())

    def initial(self, value: np.ndarray) -> np.ndarray:
        """A buffer full of ``value`` (n_runs,): the signal was steady before t = 0."""
        return np.repeat(np.asarray(value, dtype=float)[:, None], self.length, axis=1)

    def read(self, buf: np.ndarray, now: np.ndarray) -> np.ndarray:
        if self.length == 0:
            return now
        flat = np.ascontiguousarray(buf).reshape(-1)
        y = np.take(flat, self._at)
        if self._reads_now:
            y = np.where(self._now, now, y)
        if self._interp:
            nxt = np.take(flat, self._at_next)
            if self._reads_now:
                nxt = np.where(self._now_next, now, nxt)
            y = y + self.frac * (nxt - y)
        return y

    def push(self, buf: np.ndarray, now: np.ndarray) -> np.ndarray:
        if self.length == 0:
            return buf
        out = np.empty(buf.shape)
        out[:, 0] = now
        out[:, 1:] = buf[:, :-1]
        return out


class StepMemo:
    """The next discrete state computed by a held block's output call, for its update call of the same hit.

    The engine calls ``output(t, z, u)`` and then ``update(t, z, u)`` at a sample hit. A block whose output
    and next state come from one computation keeps the state here and reuses it when the update sees the
    same time, the same state dict and the same input arrays (the engine replaces signal arrays, it never
    writes into them); otherwise (a block called early in a pass, before an input was final) it recomputes.
    """

    def __init__(self):
        self._key = None
        self._value = None

    def keep(self, t: float, z: dict, u, value) -> None:
        self._key = (t, z, tuple(u.items()))
        self._value = value

    def same_step(self, t: float, z: dict):
        """The value kept for time ``t`` and state ``z``, whatever the inputs were (or None)."""
        key = self._key
        if key is None or key[0] != t or key[1] is not z:
            return None
        return self._value

    def get(self, t: float, z: dict, u):
        key = self._key
        if key is None or key[0] != t or key[1] is not z or len(key[2]) != len(u):
            return None
        if any(u.get(name) is not arr for name, arr in key[2]):
            return None
        return self._value

    def keep_flat(self, t: float, z: dict, u: list, value) -> None:
        """:meth:`keep` for a fused group, whose inputs ``u`` are a flat list of arrays (the same ports in the
        same order at every call, a new list each call)."""
        self._key = (t, z, u)
        self._value = value

    def get_flat(self, t: float, z: dict, u: list):
        """:meth:`get` for a flat list of input arrays (see :meth:`keep_flat`)."""
        key = self._key
        if key is None or key[0] != t or key[1] is not z:
            return None
        kept = key[2]
        if len(u) != len(kept) or not all(map(operator.is_, u, kept)):
            return None
        return self._value


def quantise(v: np.ndarray, quantum: np.ndarray) -> np.ndarray:
    """``v`` rounded to the nearest multiple of ``quantum`` per run (unchanged where ``quantum`` is 0)."""
    q = np.where(quantum > 0, quantum, 1.0)
    return np.where(quantum > 0, q * np.floor(v / q + 0.5), v)


# -- the sensor block ---------------------------------------------------------------------------------------


class Sensor(Block):
    """A sensor of one scalar signal of dimension :attr:`quantity`: noise, bias, scale factor, filter,
    quantisation, delay, sample rate, grade figures and sensor faults (see the module docstring).

    Input ``value`` (the true signal, SI); output ``measured`` (SI).
    """

    held = True
    quantity: str = ""

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.sample_time = ts = sample_time(self)
        self.grade = text(self, "grade", tuple(GRADES))
        self.signal = text(self, "signal", SIGNALS)
        if self.signal != "other" and SIGNAL_QUANTITY[self.signal] != self.quantity:
            raise ParameterError(self, "signal", f"{self.signal!r} is a signal of dimension "
                                 f"{SIGNAL_QUANTITY[self.signal]!r}, but a {self.type_name} measures "
                                 f"{self.quantity!r}; use sensor.{SIGNAL_QUANTITY[self.signal]} or signal 'other'")
        fig = figures(self.grade, self.signal)
        noise = scalar(self, "noise", nonnegative=True)
        tau = scalar(self, "time_constant", nonnegative=True)
        delay = scalar(self, "delay", nonnegative=True)
        self.noise = compact(np.where(noise > 0, noise, fig.noise))
        self.time_constant = np.where(tau > 0, tau, fig.time_constant)
        self.delay = np.where(delay > 0, delay, fig.delay)
        self.bias = compact(scalar(self, "bias") + fig.bias)
        self.scale_factor = compact(scalar(self, "scale_factor"))
        self.quantum = compact(scalar(self, "quantum", nonnegative=True))
        self._filtered = self.time_constant > 0
        self._a = compact(np.exp(-ts / np.where(self._filtered, self.time_constant, 1.0)) * self._filtered)
        self.line = DelayLine(self.delay, ts)
        self._white = WhiteSequences(ctx, noise=("noise",))
        self._memo = StepMemo()
        self._noise_on = bool(ctx.noise) and bool(np.any(self.noise > 0))
        self.faults = SignalFaults(
            injections(self, ctx.attachments, accept_signal_faults(self.quantity, f"a {self.type_name} sensor")),
            ts, self._white,
        )
        from .. import kernels

        # the compiled hit (fes.kernels.servo) for a sensor without faults (a fused group's member, or alone),
        # and with faults (its faults' offsets and replacements by numpy around the compiled hit)
        self._kernel = kernels.enabled() and not self.faults
        self._ones = np.ones(ctx.n_runs, dtype=bool)
        self._no_white = np.zeros(ctx.n_runs)
        self._k = _SensorBank([self]) if kernels.enabled() else None
        #: which offsets the faults add on that path: at the sensing element, to the reading (a noise increase);
        #: a kind no fault has is zeros, which the numpy hit adds too
        additive = self.faults.additive
        self._element_offsets = any(inj.effect != "noise" for inj in additive)
        self._reading_offsets = any(inj.effect == "noise" for inj in additive)
        self.add_input("value", unit=_SI[self.quantity])
        through = bool(np.any(~self._filtered & (self.line.whole == 0)))
        self.add_output("measured", unit=_SI[self.quantity], feedthrough=("value",) if through else ())

    # -- state ---------------------------------------------------------------------------------------------
    def initial_discrete(self):
        n = self.n_runs
        x0 = self.ctx.op("value")
        if x0 is None:
            zero = np.zeros(n)
            return {"k": np.zeros(n, dtype=np.int64), "primed": np.zeros(n, dtype=bool), "filter": zero,
                    "buffer": self.line.initial(zero), "held": zero}
        m0 = np.broadcast_to(self.scale_factor * np.asarray(x0, dtype=float) + self.bias, (n,)).astype(float)
        return {"k": np.zeros(n, dtype=np.int64), "primed": np.ones(n, dtype=bool), "filter": m0,
                "buffer": self.line.initial(m0), "held": quantise(m0, self.quantum)}

    # -- one sample hit --------------------------------------------------------------------------------------
    def _hit_kernel(self, z, u):
        n = self.n_runs
        k = int(z["k"][0]) if n else 0
        white = self._white("noise", k) if self._noise_on else self._no_white
        y, state = self._k.hit(u["value"][None], white[None], z["primed"][None], z["filter"][None],
                               z["buffer"][None])  # fmt: skip
        y = y[0]
        return y, {"k": z["k"] + 1, "primed": self._ones, "filter": state["filter"][0], "buffer": state["buffer"][0],
                   "held": y}

    def _hit_faulty_kernel(self, t, z, u):
        """:meth:`_hit` of a sensor with faults, the hit compiled (:func:`fes.kernels.servo.faulty_sensor_hit`):
        the same numbers, the faults' offsets drawn and computed here in the same order."""
        n = self.n_runs
        k = int(z["k"][0]) if n else 0
        faults = self.faults
        element = faults.offset(t, k, n, at_element=True) if self._element_offsets else self._no_white
        white = self._white("noise", k) if self._noise_on else self._no_white
        reading = faults.offset(t, k, n, at_element=False) if self._reading_offsets else self._no_white
        y, state = self._k.faulty_hit(u["value"][None], white[None], z["primed"][None], z["filter"][None],
                                      z["buffer"][None], element[None], reading[None], bool(faults.additive))
        y = y[0]
        primed = z["primed"]
        held = np.where(primed, z["held"], y)
        out, replaced = self.faults.replace(t, y, held)
        return out, {"k": z["k"] + 1, "primed": self._ones, "filter": state["filter"][0],
                     "buffer": state["buffer"][0], "held": np.where(replaced, held, y)}

    def _hit(self, t, z, u):
        if self._kernel:
            return self._hit_kernel(z, u)
        if self._k is not None:
            return self._hit_faulty_kernel(t, z, u)
        n = self.n_runs
        k = int(z["k"][0]) if n else 0
        m = self.scale_factor * u["value"] + self.bias
        if self.faults.additive:
            m = m + self.faults.offset(t, k, n, at_element=True)
        primed = z["primed"]
        filt = np.where(primed, z["filter"], m)
        f = np.where(self._filtered, filt, m)
        buf = np.where(primed[:, None], z["buffer"], f[:, None]) if self.line.length else z["buffer"]
        y = self.line.read(buf, f)
        if self._noise_on:
            y = y + self.noise * self._white("noise", k)
        if self.faults.additive:
            y = y + self.faults.offset(t, k, n, at_element=False)
        y = quantise(y, self.quantum)
        held = np.where(primed, z["held"], y)
        out, replaced = self.faults.replace(t, y, held)
        return out, {
            "k": z["k"] + 1,
            "primed": np.ones(n, dtype=bool),
            "filter": self._a * filt + (1.0 - self._a) * m,
            "buffer": self.line.push(buf, f),
            "held": np.where(replaced, held, y),
        }

    def output(self, t, x, z, u):
        y, z_next = self._hit(t, z, u)
        self._memo.keep(t, z, u, z_next)
        return {"measured": y}

    def update(self, t, x, z, u):
        z_next = self._memo.get(t, z, u)
        return z_next if z_next is not None else self._hit(t, z, u)[1]

    def describe(self):
        d = super().describe()
        d.update(quantity=self.quantity, grade=self.grade, signal=self.signal)
        return d

    # -- fusion: healthy sensors of one rate as one compiled call --------------------------------------------
    def fusion_key(self):
        return "sensor" if self._kernel else None

    @classmethod
    def fuse(cls, members):
        return FusedSensors(members)


#: the hit counts of the first 2**17 hits as read-only (1,) views, for :func:`next_count`
_COUNTS = np.arange(1 << 17, dtype=np.int64)
_COUNTS.setflags(write=False)


def next_count(count: np.ndarray, k: int) -> np.ndarray:
    """A fused group's hit counter ``count`` ((1,) int64, or (0,) for no runs) after hit ``k``: ``count + 1``,
    for the first hits as a view of :data:`_COUNTS` (a tenth of the time of numpy's addition on one element;
    states are never written into)."""
    if count.shape[0] and k + 1 < _COUNTS.shape[0]:
        return _COUNTS[k + 1:k + 2]
    return count + 1


class MemberBank:
    """What a fused kernel over M blocks with a delay line and a noise stream each reads: their parameters
    stacked (:meth:`stack`), their delay lines and their noise switches."""

    def __init__(self, members):
        self.members = members
        self.whole = np.stack([b.line.whole for b in members])
        self.frac = np.stack([b.line.frac for b in members])
        self.interp = np.array([b.line._interp for b in members])
        self.length = np.array([b.line.length for b in members], dtype=np.int64)
        self.noise_on = np.array([b._noise_on for b in members])

    def stack(self, attr: str) -> np.ndarray:
        """The members' parameter ``attr`` as (M, R): R = 1 where every member shares it across its runs."""
        vals = [np.asarray(getattr(b, attr), dtype=float) for b in self.members]
        rows = 1 if all(v.shape[0] == 1 for v in vals) else self.members[0].n_runs
        return np.stack([np.broadcast_to(v, (rows,)) for v in vals])

    def buffers(self, states) -> np.ndarray:
        """The members' delay buffers (from their initial states) stacked (M, n_runs, L), padded to the
        longest."""
        buf = np.zeros((len(states), self.members[0].n_runs, max(1, int(self.length.max()))))
        for m, z in enumerate(states):
            buf[m, :, : z["buffer"].shape[1]] = z["buffer"]
        return buf


class _SensorBank(MemberBank):
    """The parameters of M healthy sensors stacked for :func:`fes.kernels.servo.sensor_hits`, and the call."""

    def __init__(self, members):
        from ..kernels.servo import faulty_sensor_hit, sensor_hits

        super().__init__(members)
        self._sensor_hits = sensor_hits
        self._faulty_sensor_hit = faulty_sensor_hit
        n = members[0].n_runs
        self.scale, self.bias, self.a = self.stack("scale_factor"), self.stack("bias"), self.stack("_a")
        self.noise, self.quantum = self.stack("noise"), self.stack("quantum")
        self.filtered = np.stack([np.broadcast_to(b._filtered, (n,)) for b in members])
        self.delayed = bool(self.length.any())
        self.filtering = bool(self.filtered.any())

    def hit(self, value, white, primed, filt, buf):
        """Readings (M, n) and the next filter states and buffers of one hit; arguments (M, n) and (M, n, L)."""
        y, filt_next, buf_next = self._next(value, filt, buf)
        self._sensor_hits(np.ascontiguousarray(value, dtype=float), self.scale, self.bias, self.a, self.filtered,
                          self.filtering, self.whole, self.frac, self.interp, self.length, self.noise, white,
                          self.noise_on, self.quantum, primed, filt, buf, y, filt_next, buf_next)
        return y, {"filter": filt_next, "buffer": buf_next}

    def faulty_hit(self, value, white, primed, filt, buf, element, reading, additive: bool):
        """:meth:`hit` of one sensor with faults (M = 1): ``element`` and ``reading`` (1, n) the offsets of its
        additive faults (see :func:`fes.kernels.servo.faulty_sensor_hit`), added where ``additive``."""
        y, filt_next, buf_next = self._next(value, filt, buf)
        self._faulty_sensor_hit(np.ascontiguousarray(value, dtype=float), self.scale, self.bias, self.a,
                                self.filtered, self.filtering, self.whole, self.frac, self.interp, self.length,
                                self.noise, np.ascontiguousarray(white, dtype=float), self.noise_on, self.quantum,
                                primed, filt, buf, np.ascontiguousarray(element, dtype=float),
                                np.ascontiguousarray(reading, dtype=float), additive, y, filt_next, buf_next)
        return y, {"filter": filt_next, "buffer": buf_next}

    def _next(self, value, filt, buf):
        """The arrays a hit writes: readings, filter states and buffers. Without a filter (a delay line) in any
        member the filter states (buffers) stay as they are, unread (state arrays are never written in place,
        so the same array serves)."""
        return (np.empty(value.shape), np.empty(value.shape) if self.filtering else filt,
                np.empty_like(buf) if self.delayed else buf)


class FusedSensors(FusedBlocks):
    """Healthy sensors of one sample period computed as one compiled call over (members, runs).

    The same arithmetic as each sensor's own compiled hit, with each member's own parameters, delay line and
    noise stream; the state holds the members' filter states, delay buffers (padded to the longest) and
    primed flags stacked.
    """

    input_ports = ("value",)
    output_ports = ("measured",)

    def __init__(self, members):
        super().__init__(members)
        self._bank = _SensorBank(self.members)
        self._white = WhiteBank([b.ctx if b._noise_on else None for b in self.members], "noise", self.n_runs,
                                self.members[0].ctx.quiet)
        self._memo = StepMemo()
        self._ones = np.ones((len(self.members), self.n_runs), dtype=bool)
        self._value = np.empty((len(self.members), self.n_runs))
        self._value_flat = self._value.reshape(-1)  # (a view: the rows one after the other)

    def initial_discrete(self):
        zs = [b.initial_discrete() for b in self.members]
        return {"k": zs[0]["k"][:1].copy(), "primed": np.stack([z["primed"] for z in zs]),
                "filter": np.stack([z["filter"] for z in zs]), "buffer": self._bank.buffers(zs),
                "held": np.stack([z["held"] for z in zs])}  # fmt: skip

    def _hit(self, z, values):
        k = int(z["k"][0]) if self.n_runs else 0
        # the members' inputs stacked into a scratch array the kernel reads at once, in one call (half the time
        # of a row assignment each at 8 runs, a quarter less at 2,048)
        np.concatenate(values, out=self._value_flat)
        y, state = self._bank.hit(self._value, self._white(k), z["primed"], z["filter"], z["buffer"])
        return list(y), {"k": next_count(z["k"], k), "primed": self._ones, **state, "held": y}

    def output_flat(self, t, z, u):
        out, z_next = self._hit(z, u)
        self._memo.keep_flat(t, z, u, z_next)
        return out

    def update_flat(self, t, z, u):
        z_next = self._memo.get_flat(t, z, u)
        return z_next if z_next is not None else self._hit(z, u)[1]


_SI = {"angle": "rad", "angular_rate": "rad/s", "dimensionless": "1", "speed": "m/s", "length": "m",
       "current": "A"}


def _sensor_class(quantity: str) -> type[Sensor]:
    cls = type(f"{''.join(w.title() for w in quantity.split('_'))}Sensor", (Sensor,), {
        "type_name": f"sensor.{quantity}",
        "quantity": quantity,
        "__doc__": f"A sensor of a signal of dimension {quantity!r} (type sensor.{quantity}); see :class:`Sensor`.",
        "__module__": __name__,
    })
    return register_block(cls)


#: the sensor block class of each quantity
SENSOR_CLASSES: dict[str, type[Sensor]] = {q: _sensor_class(q) for q in QUANTITIES}
AngleSensor = SENSOR_CLASSES["angle"]
AngularRateSensor = SENSOR_CLASSES["angular_rate"]
DimensionlessSensor = SENSOR_CLASSES["dimensionless"]
SpeedSensor = SENSOR_CLASSES["speed"]
LengthSensor = SENSOR_CLASSES["length"]
CurrentSensor = SENSOR_CLASSES["current"]
