"""The servo actuator of one control surface: from the flight control computer's command to the surface.

Type ``actuator.servo`` (records in ``fesdb/actuators.xml``). The servo loop, per run:

- the command is delayed by ``delay`` (the computer-to-actuator transport; see
  :class:`fes.systems.sensor.DelayLine`);
- the rod position sensor (in the loop) reads ``rod + noise``, the noise of its ``grade`` for a rod
  sensor unless ``rod_sensor_noise`` is given;
- the servo current is ``i = K_i (command - sensed rod)``, saturated at ``current_max``, with
  ``K_i = current_max / (time_constant * rate_limit)``;
- the servo valve moves the rod at ``K_v sqrt(hydraulic_supply) i`` with ``K_v = rate_limit / current_max``:
  valve flow grows as the square root of the supply pressure (``hydraulic_supply`` is the supply pressure
  over its nominal value), so a low supply gives a slower loop and a lower rate limit;
- the rod stops at ``position_min`` and ``position_max`` (which may be dissymmetric);
- the surface is rigidly attached to the rod, until a disconnection;
- the aircraft sees ``position``: the surface deflection times its effectiveness (1 when healthy).

So, unsaturated and with the nominal supply, the loop is the first-order lag ``time_constant`` from the
delayed command to the rod, and the current saturation is the rate limit ``rate_limit``.

Timing (exact, and which part is exact)
    The actuator is a held block at ``sample_time`` (0: the base step ``h``): everything changes at major
    steps only and is held through the RK4 stages. Over one step, with the delayed command, the sensor
    reading and any injected current held (zero-order hold):

    - in the linear range, the rod moves by the exact solution of the continuous loop over the step,
      ``(1 - exp(-h / tau')) (equilibrium - rod)`` with ``tau' = time_constant / sqrt(hydraulic_supply)``;
      with the loop open (a stuck or replaced rod sensor, a replaced current, a runaway) the rod rate is
      constant over the step and the travel is exactly ``h`` times it;
    - the travel of a step is limited to ``h`` times the rate limit (exact while the rate limit holds over
      the whole step); the switch between the two regimes happens at a major step;
    - the stops clip the rod position (exact);
    - a disconnected surface follows its float dynamics ``x'' + 2 zeta w x' + w^2 x = 0`` about the trail
      position, ``w = 2 pi float_frequency``, ``zeta = float_damping``, stepped with the exact transition
      matrix ``expm(A h)``.

    The outputs at ``t_k`` are the state at ``t_k`` (rod, surface) and the loop signals computed from it
    (rod sensor reading, current). The surface position does not read the command in the same step, which
    breaks the loop through the flight control laws; the current does where a run has a command delay
    under one step.

Equilibrium
    The actuator starts at rest at the operating point of ``position`` (``ctx.op("position")``, from the
    trim; else that of ``command``; else 0, or the nearer stop where 0 is outside the stops), with the
    delay line full of the command's operating value. An operating point outside the stops is an error.

Faults (:mod:`fes.systems.faults`), each from its onset at a major step: liquid jam and angle sensor faults
on the rod sensor, OFC (liquid, solid) at the rod sensor or the servo current, runaway, solid jam,
disconnection, loss of effectiveness. Several may act in one run; they compose as the physics does: the
sensor faults change what the loop sees, the current faults what the valve gets, a solid jam locks the rod
(and the surface with it, while connected), a disconnection frees the surface from the rod.

Outputs
    ``position`` (rad, effective deflection, to the aircraft), ``surface`` (rad, the surface's true angle,
    for a surface position sensor), ``rod`` (rad, the true rod position), ``rod_sensed`` (rad, the in-loop
    rod sensor reading the computer sees), ``current`` (A, the servo current after saturation).
"""

from __future__ import annotations

import operator

import numpy as np
from scipy.linalg import expm

from ..blocks._base import ParameterError, compact, sample_time, scalar, text
from ..errors import AssemblyError
from ..graph.block import Block, BlockContext, FusedBlocks, Params, register_block
from .faults import ONSET_TOLERANCE, SIGNAL_EFFECTS, FaultMode, SignalFaults, injections, oscillation
from .sensor import GRADES, DelayLine, MemberBank, StepMemo, WhiteBank, WhiteSequences, figures, next_count


def _accepts(mode: FaultMode) -> str | None:
    if mode.target == "actuator":
        return None
    if mode.quantity in (None, "angle"):
        return None  # a sensor fault on the in-loop rod sensor
    return (f"an actuator takes fault.actuator.* faults and angle sensor faults on its rod sensor "
            f"(fault.sensor.{mode.effect}.angle), not {mode.type_name}")


@register_block
class ServoActuator(Block):
    """The servo loop of one control surface, with its in-loop rod sensor and its fault modes.

    See the module docstring for the model, its timing and its faults.
    """

    type_name = "actuator.servo"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.sample_time = h = sample_time(self)
        tau = scalar(self, "time_constant", positive=True)
        rate = scalar(self, "rate_limit", positive=True)
        self.position_min = pmin = scalar(self, "position_min")
        self.position_max = pmax = scalar(self, "position_max")
        if not np.all(pmin < pmax):
            raise ParameterError(self, "position_max", "must be > position_min")
        delay = scalar(self, "delay", nonnegative=True)
        i_max = scalar(self, "current_max", positive=True)
        supply = scalar(self, "hydraulic_supply", positive=True)
        f_float = scalar(self, "float_frequency", positive=True)
        zeta = scalar(self, "float_damping", nonnegative=True)
        self.grade = text(self, "grade", tuple(GRADES))
        noise = scalar(self, "rod_sensor_noise", nonnegative=True)

        root = np.sqrt(supply)
        self.current_max = compact(i_max)
        self.current_gain = compact(i_max / (tau * rate))  # K_i (A/rad)
        self.valve_gain = compact(root * rate / i_max)  # K_v sqrt(supply) ((rad/s)/A)
        self.max_step = compact(root * rate * h)  # rod travel per step at the rate limit
        loop = root / tau  # closed-loop bandwidth (1/s)
        # travel per step over the valve's rate command, closed loop: (1 - exp(-loop h)) / loop (exact ZOH)
        self._closed_step = compact(-np.expm1(-loop * h) / loop)
        self._pmin, self._pmax = compact(pmin), compact(pmax)
        self.rod_noise = compact(np.where(noise > 0, noise, figures(self.grade, "rod").noise))
        self._noise_on = bool(ctx.noise) and bool(np.any(self.rod_noise > 0))
        self.line = DelayLine(delay, h)
        self._white = WhiteSequences(ctx, noise=("rod_noise",))
        self._memo = StepMemo()

        # float dynamics of a disconnected surface, exact transition over one step, per run
        w = 2.0 * np.pi * f_float
        A = np.zeros((self.n_runs, 2, 2))
        A[:, 0, 1] = 1.0
        A[:, 1, 0] = -w * w
        A[:, 1, 1] = -2.0 * zeta * w
        self._float = expm(A * h) if self.n_runs else A

        self._start = self._operating_point()
        self._faults = injections(self, ctx.attachments, _accepts)
        self._check_faults()
        at_sensor = [f for f in self._faults if f.effect in ("ofc_liquid", "ofc_solid")
                     and f.texts["location"] == "sensor"]
        at_current = [f for f in self._faults if f.effect in ("ofc_liquid", "ofc_solid")
                      and f.texts["location"] == "current"]
        self.rod_faults = SignalFaults(
            [f for f in self._faults if f.effect in SIGNAL_EFFECTS or f.effect == "liquid_jam" or f in at_sensor],
            h, self._white,
        )
        self._current_faults = [f for f in self._faults if f in at_current or f.effect == "runaway"]
        self._jams = [f for f in self._faults if f.effect == "solid_jam"]
        self._disconnections = [f for f in self._faults if f.effect == "disconnection"]
        self._losses = [f for f in self._faults if f.effect == "effectiveness"]

        from .. import kernels

        # the compiled step (fes.kernels.servo) for an actuator without faults, and for one with
        self._kernel = kernels.enabled() and not self._faults
        self._faulty = _FaultTable(self) if kernels.enabled() and self._faults else None
        self._no_white = np.zeros(self.n_runs)
        self._k = _ServoBank([self]) if self._kernel else None
        self.add_input("command", unit="rad")
        through = ("command",) if self.line.feedthrough else ()
        self.add_output("position", unit="rad")
        self.add_output("surface", unit="rad")
        self.add_output("rod", unit="rad")
        self.add_output("rod_sensed", unit="rad")
        self.add_output("current", unit="A", feedthrough=through)

    def _check_faults(self) -> None:
        for f in self._faults:
            e = f.effect
            if e in ("ofc_liquid", "ofc_solid"):
                loc = f.texts["location"]
                given, unused = (("amplitude", "current_amplitude") if loc == "sensor"
                                 else ("current_amplitude", "amplitude"))
                if np.any(f[unused] != 0):
                    raise f.error(f"at location {loc!r} the size is {given!r}; {unused!r} is for location "
                                  f"{'current' if loc == 'sensor' else 'sensor'}")
            if e == "solid_jam" and f.texts["jam_at"] == "position":
                p = f["position"]
                if np.any((p < self.position_min) | (p > self.position_max)):
                    raise f.error("position is outside the actuator's position limits")

    # -- state ---------------------------------------------------------------------------------------------
    def _operating_point(self) -> tuple[np.ndarray, np.ndarray]:
        """The rod position and the command the actuator starts at rest with, per run, checked."""
        n = self.n_runs
        p0, c0 = self.ctx.op("position"), self.ctx.op("command")
        if p0 is None and c0 is None:  # no trim: at 0, or at the nearer stop where 0 is outside them (a throttle)
            rod = np.clip(np.zeros(n), self.position_min, self.position_max)
            return rod, rod.copy()
        rod = np.broadcast_to(np.asarray(p0 if p0 is not None else c0, dtype=float), (n,)).astype(float)
        tol = 1e-9 * np.maximum(1.0, np.abs(rod))
        out = (rod < self.position_min - tol) | (rod > self.position_max + tol)
        if np.any(out):
            bad = int(np.flatnonzero(out)[0])
            raise AssemblyError.single(
                f"actuator {self.name!r}: the operating point {np.degrees(rod[bad]):.4g} deg (run {bad}) is outside "
                f"its position limits [{np.degrees(self.position_min[bad]):.4g}, "
                f"{np.degrees(self.position_max[bad]):.4g}] deg", code="operating_point")
        cmd = rod if c0 is None else np.broadcast_to(np.asarray(c0, dtype=float), (n,)).astype(float)
        return rod, cmd

    def initial_discrete(self):
        rod, cmd = self._start
        return {
            "k": np.zeros(self.n_runs, dtype=np.int64),
            "rod": rod.copy(),
            "surface": rod.copy(),
            "surface_rate": np.zeros(self.n_runs),
            "buffer": self.line.initial(cmd),
            "held": rod.copy(),  # last healthy rod sensor reading (what a stuck sensor keeps)
        }

    # -- one major step ------------------------------------------------------------------------------------
    def _step_kernel(self, z, u):
        n = self.n_runs
        k = int(z["k"][0]) if n else 0
        white = self._white("rod_noise", k) if self._noise_on else self._no_white
        buf = z["buffer"]
        # the delay buffer (newest first) as the kernel's ring at step 0: sample j back in slot R - j
        ring = self._k.ring([z])
        current, sensed, rod_next, rate_next = self._k.step(u["command"][None], ring, 0, z["rod"][None], white[None])
        surface = z["surface"]  # healthy: effectiveness 1 and the surface on the rod (state arrays are never
        outputs = {"position": surface, "surface": surface, "rod": z["rod"],  # written in place)
                   "rod_sensed": sensed[0], "current": current[0]}
        z_next = {"k": z["k"] + 1, "rod": rod_next[0], "surface": rod_next[0], "surface_rate": rate_next[0],
                  "buffer": self.line.push(buf, u["command"]), "held": sensed[0]}
        return outputs, z_next

    def _step_faulty(self, t, z, u):
        """:meth:`_step` of an actuator with faults, compiled (:func:`fes.kernels.servo.faulty_servo_step`)."""
        n = self.n_runs
        k = int(z["k"][0]) if n else 0
        ft = self._faulty
        white = self._white("rod_noise", k) if self._noise_on else self._no_white
        for f, inj in ft.noise:  # a noise increase's draws, where it has started (as the numpy step draws them)
            if inj.started(t, self.sample_time):
                ft.white[f] = self._white(f"fault.{inj.record_id}", k)
        buf = z["buffer"]
        out = np.empty((7, n))
        buf_next = np.empty(buf.shape) if buf.shape[1] else buf
        ft.step(float(t), float(self.sample_time), np.ascontiguousarray(u["command"], dtype=float), buf, self.line,
                z["rod"], z["surface"], z["surface_rate"], z["held"], white, self._noise_on, out, buf_next)
        position, sensed, current, rod_next, surface_next, rate_next, held = out
        outputs = {"position": position, "surface": z["surface"], "rod": z["rod"], "rod_sensed": sensed,
                   "current": current}
        z_next = {"k": z["k"] + 1, "rod": rod_next, "surface": surface_next, "surface_rate": rate_next,
                  "buffer": buf_next, "held": held}
        return outputs, z_next

    def _step(self, t, z, u):
        if self._kernel:
            return self._step_kernel(z, u)
        if self._faulty is not None:
            return self._step_faulty(t, z, u)
        n = self.n_runs
        h = self.sample_time
        k = int(z["k"][0]) if n else 0
        rod, surface = z["rod"], z["surface"]
        command = self.line.read(z["buffer"], u["command"])

        # the in-loop rod sensor
        reading = rod
        if self._noise_on:
            reading = reading + self.rod_noise * self._white("rod_noise", k)
        if self.rod_faults.additive:
            reading = reading + self.rod_faults.offset(t, k, n)
        sensed, sensor_open = self.rod_faults.replace(t, reading, z["held"])

        # the servo current: loop demand, then the current faults
        demand = self.current_gain * (command - sensed)
        current_open = np.zeros(n, dtype=bool)
        for f in self._current_faults:
            if not f.started(t, h):
                continue
            on = f.active(t, h)
            if f.effect == "runaway":
                r = f["rate"]
                frac = np.where(r > 0, np.minimum(r * h / self.max_step, 1.0), 1.0)
                demand = np.where(on, f["direction"] * frac * self.current_max, demand)
                current_open |= on
            elif f.effect == "ofc_liquid":
                demand = demand + np.where(on, oscillation(f, t, "current_amplitude"), 0.0)
            else:  # ofc_solid: the current is the sinusoid
                demand = np.where(on, oscillation(f, t, "current_amplitude"), demand)
                current_open |= on
        # (the arrays' clip method: np.clip's wrapper around it costs some 2 us a call)
        current = demand.clip(-self.current_max, self.current_max)

        # rod travel over the step: exact for the closed loop, h x rate for an open one; rate limit; stops
        closed = ~(sensor_open | current_open)
        travel = np.where(closed, self._closed_step, h) * self.valve_gain * demand
        travel = travel.clip(-self.max_step, self.max_step)
        for f in self._jams:
            if f.started(t, h):
                on = f.active(t, h)
                to = rod if f.texts["jam_at"] == "onset" else (f["position"] - rod).clip(-self.max_step,
                                                                                          self.max_step) + rod
                travel = np.where(on, to - rod, travel)
        rod_next = (rod + travel).clip(self._pmin, self._pmax)

        # the surface: with the rod, or floating after a disconnection
        loose = np.zeros(n, dtype=bool)
        trail = np.zeros(n)
        for f in self._disconnections:
            on = f.active(t, h) & ~loose
            trail = np.where(on, f["trail_position"], trail)
            loose |= on
        surface_next, rate_next = rod_next, (rod_next - rod) / h
        if self._disconnections and loose.any():
            x, v = surface - trail, z["surface_rate"]
            P = self._float
            fx = P[:, 0, 0] * x + P[:, 0, 1] * v + trail
            fv = P[:, 1, 0] * x + P[:, 1, 1] * v
            at_stop = (fx <= self._pmin) | (fx >= self._pmax)
            fx = fx.clip(self._pmin, self._pmax)
            fv = np.where(at_stop, 0.0, fv)
            surface_next = np.where(loose, fx, surface_next)
            rate_next = np.where(loose, fv, rate_next)

        effectiveness = np.ones(n)
        for f in self._losses:
            effectiveness = np.where(f.active(t, h), effectiveness * f["effectiveness"], effectiveness)

        outputs = {
            "position": effectiveness * surface,
            "surface": surface.copy(),
            "rod": rod.copy(),
            "rod_sensed": sensed,
            "current": current,
        }
        z_next = {
            "k": z["k"] + 1,
            "rod": rod_next,
            "surface": surface_next,
            "surface_rate": rate_next,
            "buffer": self.line.push(z["buffer"], u["command"]),
            "held": np.where(sensor_open, z["held"], reading),
        }
        return outputs, z_next

    def output(self, t, x, z, u):
        out, z_next = self._step(t, z, u)
        self._memo.keep(t, z, u, z_next)
        return out

    def update(self, t, x, z, u):
        z_next = self._memo.get(t, z, u)
        if z_next is None and not self.line.feedthrough:
            # the command came later in the pass than the output call (the control laws' new one, at their
            # hits); with a delay of a step or more in every run it only enters the delay line, so the output
            # call's next state serves with the final command pushed instead (on either path: the numpy step of
            # a faulty actuator costs some 60 us)
            z_next = self._memo.same_step(t, z)
            if z_next is not None:  # (its buffer is the step's own new array, the command in front: replaced)
                z_next["buffer"][:, 0] = u["command"]
        return z_next if z_next is not None else self._step(t, z, u)[1]

    def describe(self):
        d = super().describe()
        d.update(faults=[f.record_id for f in self._faults])
        return d

    # -- fusion: healthy servo loops of one rate as one compiled call ----------------------------------------
    def fusion_key(self):
        return "servo" if self._kernel else None

    @classmethod
    def fuse(cls, members):
        return FusedServos(members)


class _FaultTable:
    """An actuator's faults as the tables of :func:`fes.kernels.servo.faulty_servo_step`, and its parameters
    one value per run.

    The faults go in the order the numpy step applies them: the rod sensor's additive faults, its replacing
    ones last first (the first listed wins), the current faults, the jams, the disconnections and the losses
    of effectiveness. ``par`` (F, 3, n) holds each mode's values: a bias or liquid jam's ``bias``; a drift's
    ``drift, drift_time``; a noise increase's ``sigma``; an oscillation's or OFC's amplitude (``amplitude``
    at the sensor, ``current_amplitude`` at the current), ``frequency, phase``; a runaway's ``rate,
    direction``; a jam's ``position``; a disconnection's ``trail_position``; a loss's ``effectiveness``.
    """

    def __init__(self, act: "ServoActuator"):
        from ..kernels import servo as ks

        h, n = act.sample_time, act.n_runs
        table = []  # (injection, code, values)
        for f in act.rod_faults.additive:
            e = f.effect
            if e in ("bias", "liquid_jam"):
                table.append((f, ks.ADD_BIAS, ("bias",)))
            elif e == "drift":
                table.append((f, ks.ADD_DRIFT, ("drift", "drift_time")))
            elif e == "noise":
                table.append((f, ks.ADD_NOISE, ("sigma",)))
            else:  # an oscillation, a liquid OFC at the sensor
                table.append((f, ks.ADD_OSC, ("amplitude", "frequency", "phase")))
        for f in reversed(act.rod_faults.replacing):
            table.append((f, ks.REPLACE_STUCK, ()) if f.effect == "stuck"
                         else (f, ks.REPLACE_OSC, ("amplitude", "frequency", "phase")))
        for f in act._current_faults:
            if f.effect == "runaway":
                table.append((f, ks.CURRENT_RUNAWAY, ("rate", "direction")))
            else:
                code = ks.CURRENT_ADD_OSC if f.effect == "ofc_liquid" else ks.CURRENT_OSC
                table.append((f, code, ("current_amplitude", "frequency", "phase")))
        for f in act._jams:
            table.append((f, ks.JAM_HERE, ()) if f.texts["jam_at"] == "onset" else (f, ks.JAM_AT, ("position",)))
        table += [(f, ks.DISCONNECT, ("trail_position",)) for f in act._disconnections]
        table += [(f, ks.LOSS, ("effectiveness",)) for f in act._losses]
        F = len(table)
        self.kinds = np.array([code for _, code, _ in table], dtype=np.int64)
        self.onset = np.zeros((F, n))
        self.lead = np.zeros((F, n))
        self.enabled = np.zeros((F, n), dtype=bool)
        self.par = np.zeros((F, 3, n))
        self.first = np.array([f.first_time(h) for f, _, _ in table])
        for j, (f, _, names) in enumerate(table):
            self.onset[j] = f.onset
            self.lead[j] = f.onset - ONSET_TOLERANCE * h  # as Injection.active computes it
            self.enabled[j] = f.enabled
            for r, name in enumerate(names):
                self.par[j, r] = f[name]
        #: the noise increases: (row, injection), and their draws of the step (rows of the others stay 0)
        self.noise = [(j, f) for j, (f, code, _) in enumerate(table) if code == ks.ADD_NOISE]
        self.white = np.zeros((F, n))
        self.additive = bool(act.rod_faults.additive)

        #: the loop's parameters, one value per run
        self.loop = np.stack([np.broadcast_to(np.asarray(getattr(act, name), dtype=float), (n,)) for name in (
            "rod_noise", "current_gain", "current_max", "_closed_step", "valve_gain", "max_step", "_pmin", "_pmax")])
        self.P = np.ascontiguousarray(act._float, dtype=float)
        self._kernel = ks.faulty_servo_step

    def step(self, t, h, command, buf, line, rod, surface, surface_rate, held, white, noise_on, out, buf_next):
        """One major step into ``out`` (7, n) (see :func:`fes.kernels.servo.faulty_servo_step`) and
        ``buf_next``."""
        self._kernel(t, h, command, buf, line.whole, line.frac, line._interp, rod, surface, surface_rate, held,
                     white, noise_on, self.loop, self.P, self.kinds, self.lead, self.onset, self.enabled, self.par,
                     self.first, self.white, self.additive, out, buf_next)


class _ServoBank(MemberBank):
    """The parameters of M healthy servo loops stacked for :func:`fes.kernels.servo.servo_steps`, and the call.

    The kernel keeps the command delay lines as a ring of past commands (M, R, n), ``R`` = the longest line
    + 1: the command of major step ``q`` in slot ``q % R``. A fused group (:class:`FusedServos`) holds the
    ring in its state: a step reads its delayed command from the slots of earlier steps and writes its own
    into slot ``k % R``, the one the state at ``k`` does not read, so the next state shares the ring and
    nothing is shifted or copied (the state at ``k`` reads as before; only older states lose their oldest
    sample, and nothing reads them). A block alone keeps the numpy path's buffer (newest first) in its
    state and lends it to the kernel as a ring at step 0.
    """

    def __init__(self, members):
        from ..kernels.servo import servo_steps

        super().__init__(members)
        self._servo_steps = servo_steps
        n = members[0].n_runs
        # one value per run for every parameter (contiguous: the kernel's arithmetic loop vectorises)
        self.params = tuple(np.ascontiguousarray(np.broadcast_to(self.stack(a), (len(members), n)))
                            for a in ("rod_noise", "current_gain", "current_max", "_closed_step", "valve_gain",
                                      "max_step", "_pmin", "_pmax"))  # fmt: skip
        self.h = float(members[0].sample_time)
        self.slots = int(self.length.max()) + 1
        #: no run of any member reads the command of the same step (a delay of a step or more): then only the
        #: newest sample of the delay line depends on the command (what a block alone asks of its line)
        self.command_free = not any(b.line.feedthrough for b in members)

    def ring(self, states) -> np.ndarray:
        """The members' delay buffers (newest first, from their states) as the ring (M, R, n) at step 0:
        sample ``j`` back in slot ``R - j``; the other slots are written before they are read."""
        out = np.zeros((len(states), self.slots, self.members[0].n_runs))
        for m, z in enumerate(states):
            buf = z["buffer"]
            if buf.shape[1]:
                out[m, self.slots - buf.shape[1]:] = buf[:, ::-1].T
        return out

    def with_command(self, z_next, command):
        """``z_next``, a group's next state computed with an earlier command array, with the step's final
        ``command`` (M, n) as the delay lines' newest sample (written into the ring in place); None where there
        is no such state. Exact where :attr:`command_free` (nothing else of the step reads the command)."""
        if z_next is None:
            return None
        ring = z_next["ring"]
        ring[:, (int(z_next["k"][0]) - 1) % ring.shape[1]] = command
        return z_next

    def step(self, command, ring, k, rod, white):
        """(current, sensed, rod_next, rate_next) (M, n) of step ``k``; the command goes into ``ring``."""
        shape = rod.shape
        current, sensed, rod_next, rate_next = np.empty(shape), np.empty(shape), np.empty(shape), np.empty(shape)
        self._servo_steps(np.ascontiguousarray(command, dtype=float), ring, k, rod, white, self.noise_on,
                          *self.params, self.whole, self.frac, self.interp, self.length, self.h,
                          current, sensed, rod_next, rate_next)  # fmt: skip
        return current, sensed, rod_next, rate_next


class FusedServos(FusedBlocks):
    """Healthy servo loops of one sample period computed as one compiled call over (members, runs).

    The same arithmetic as each actuator's own compiled step, with its own parameters, command delay and rod
    sensor noise; the state holds the members' rods and rates stacked, and their delay lines as one ring of
    past commands (see :class:`_ServoBank`).
    """

    input_ports = ("command",)
    output_ports = ("position", "surface", "rod", "rod_sensed", "current")

    def __init__(self, members):
        super().__init__(members)
        self._bank = _ServoBank(self.members)
        self._white = WhiteBank([b.ctx if b._noise_on else None for b in self.members], "rod_noise", self.n_runs,
                                self.members[0].ctx.quiet)
        self._memo = StepMemo()
        self._command = np.empty((len(self.members), self.n_runs))
        self._command_flat = self._command.reshape(-1)  # (a view: the rows one after the other)
        m = len(self.members)
        #: output_ports' rows of member i out of (surfaces, rods, sensed rods, currents) one after the other
        self._pick = operator.itemgetter(*(j for i in range(m) for j in (i, i, m + i, 2 * m + i, 3 * m + i)))

    def initial_discrete(self):
        zs = [b.initial_discrete() for b in self.members]
        out = {"k": zs[0]["k"][:1].copy(), "ring": self._bank.ring(zs)}  # the delay lines (see _ServoBank)
        out.update({key: np.stack([z[key] for z in zs]) for key in ("rod", "surface", "surface_rate", "held")})
        return out

    def _commands(self, commands):
        """The members' commands stacked (M, n), a scratch array the kernel reads at once (filled in one call)."""
        np.concatenate(commands, out=self._command_flat)
        return self._command

    def _step(self, z, commands):
        k = int(z["k"][0]) if self.n_runs else 0
        ring = z["ring"]
        current, sensed, rod_next, rate_next = self._bank.step(self._commands(commands), ring, k, z["rod"],
                                                               self._white(k))
        # the members' rows in output_ports' order, member by member, picked in C
        outputs = self._pick((*z["surface"], *z["rod"], *sensed, *current))
        z_next = {"k": next_count(z["k"], k), "rod": rod_next, "surface": rod_next, "surface_rate": rate_next,
                  "ring": ring, "held": sensed}
        return outputs, z_next

    def output_flat(self, t, z, u):
        out, z_next = self._step(z, u)
        self._memo.keep_flat(t, z, u, z_next)
        return out

    def update_flat(self, t, z, u):
        z_next = self._memo.get_flat(t, z, u)
        if z_next is None and self._bank.command_free:  # a command came later in the pass than the output call
            z_next = self._bank.with_command(self._memo.same_step(t, z), self._commands(u))
        return z_next if z_next is not None else self._step(z, u)[1]
