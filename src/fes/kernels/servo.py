"""Sensors and servo actuators compiled: one sample hit of several healthy blocks as one loop over runs.

The numpy blocks (:class:`fes.systems.sensor.Sensor`, :class:`fes.systems.actuator.ServoActuator`) compute a
hit as a chain of some 20 array operations and ``where`` calls; these kernels do the same arithmetic in the
same order per run, in one call, for ``M`` blocks at once (arrays with the member index first: one block
alone is ``M = 1``, a fused group of the 25 sensors of the aircraft ``M = 25``); the noise samples come from
the blocks' own streams as before. Only blocks without faults take :func:`sensor_hits` and
:func:`servo_steps`; a servo actuator with faults takes :func:`faulty_servo_step`, one block at a time (its
faults as tables), and a sensor with faults :func:`faulty_sensor_hit` (its faults' offsets computed by numpy).

A per-run parameter is an array (M, R) with R = 1 (shared by every run, as :func:`fes.blocks._base.compact`
makes it) or n_runs; ``_at`` picks run ``i``'s value of member ``m``.
"""

from __future__ import annotations

import math

import numpy as np

from . import jit


@jit(inline=True)
def _at(a, m, i):
    return a[m, i] if a.shape[1] > 1 else a[m, 0]


@jit
def sensor_hits(value, scale, bias, a, filtered, filtering, whole, frac, interp, length, noise, white, noise_on,
                quantum, primed, filt, buf, y, filt_next, buf_next):
    """One hit of ``M`` healthy sensors (see :meth:`fes.systems.sensor.Sensor._hit`): the readings ``y``
    (M, n), the filter states and the delay buffers (M, n, L) after the hit. Member ``m`` uses the first
    ``length[m]`` samples of its buffer (``buf_next`` is not written for a member without a delay line).
    Where ``filtering`` is False (no run of any member has a filter), the filter states are neither read nor
    written: a sensor without a filter reads its sensed value itself, so nothing reads them."""
    members, n = value.shape
    shared = (scale.shape[1] == 1 and bias.shape[1] == 1 and a.shape[1] == 1 and noise.shape[1] == 1
              and quantum.shape[1] == 1)
    for m in range(members):
        if length[m] > 0 or not shared:
            _sensor_member(m, value, scale, bias, a, filtered, filtering, whole, frac, interp, length, noise, white,
                           noise_on, quantum, primed, filt, buf, white, white, False, y, filt_next, buf_next)
            continue
        # no delay line and the same figures in every run: the member's figures read once, a plain loop over
        # the runs (the arithmetic of _sensor_member, term by term)
        s_m, b_m, a_m, q_m, w_m = scale[m, 0], bias[m, 0], a[m, 0], quantum[m, 0], noise[m, 0]
        c_m = 1.0 - a_m
        noisy = noise_on[m]
        for i in range(n):
            mv = s_m * value[m, i] + b_m
            if filtering:
                fi = filt[m, i] if primed[m, i] else mv
                yi = fi if filtered[m, i] else mv
                filt_next[m, i] = a_m * fi + c_m * mv
            else:
                yi = mv
            if noisy:
                yi = yi + w_m * white[m, i]
            if q_m > 0:
                yi = q_m * math.floor(yi / q_m + 0.5)
            y[m, i] = yi


@jit
def faulty_sensor_hit(value, scale, bias, a, filtered, filtering, whole, frac, interp, length, noise, white,
                      noise_on, quantum, primed, filt, buf, element, reading, additive, y, filt_next, buf_next):
    """One hit of one sensor with faults (``M = 1``; see :meth:`fes.systems.sensor.Sensor._hit`): the healthy
    hit of :func:`sensor_hits` with, where ``additive``, the offsets of the sensing element's faults
    ``element`` (1, n) added to the sensed value before the filter and the delay line, and the noise
    increase's ``reading`` (1, n) added to the reading before its quantisation. The replacing faults (a stuck
    reading) act on the readings afterwards."""
    _sensor_member(0, value, scale, bias, a, filtered, filtering, whole, frac, interp, length, noise, white,
                   noise_on, quantum, primed, filt, buf, element, reading, additive, y, filt_next, buf_next)


@jit(inline=True)
def _sensor_member(m, value, scale, bias, a, filtered, filtering, whole, frac, interp, length, noise, white, noise_on,
                   quantum, primed, filt, buf, element, reading, additive, y, filt_next, buf_next):
    """:func:`sensor_hits` for member ``m`` in general: figures per run, a delay line; where ``additive``, the
    faults' offsets ``element[m]`` and ``reading[m]`` (:func:`faulty_sensor_hit`)."""
    n = value.shape[1]
    length_m = length[m]
    interp_m = interp[m]
    noise_m = noise_on[m]
    for i in range(n):
        mv = _at(scale, m, i) * value[m, i] + _at(bias, m, i)
        if additive:
            mv = mv + element[m, i]
        p = primed[m, i]
        fi = mv
        if filtering:
            fi = filt[m, i] if p else mv
        f = fi if filtered[m, i] else mv
        if length_m == 0:
            yi = f
        else:
            wi = whole[m, i]
            nx = min(wi + 1, length_m)
            yi = f if wi == 0 else (buf[m, i, wi - 1] if p else f)
            if interp_m:
                hn = f if nx == 0 else (buf[m, i, nx - 1] if p else f)
                yi = yi + frac[m, i] * (hn - yi)
            # the buffer after the hit: this hit's value in front, the oldest dropped
            for j in range(length_m - 1, 0, -1):
                buf_next[m, i, j] = buf[m, i, j - 1] if p else f
            buf_next[m, i, 0] = f
        if noise_m:
            yi = yi + _at(noise, m, i) * white[m, i]
        if additive:
            yi = yi + reading[m, i]
        qi = _at(quantum, m, i)
        if qi > 0:
            yi = qi * math.floor(yi / qi + 0.5)
        y[m, i] = yi
        if filtering:
            ai = _at(a, m, i)
            filt_next[m, i] = ai * fi + (1.0 - ai) * mv


@jit(inline=True)
def _back(front, j, slots):
    """The ring slot ``j`` steps before slot ``front`` (0 <= j < slots; no integer division)."""
    q = front - j
    return q + slots if q < 0 else q


@jit
def servo_steps(command_in, ring, k, rod, white, noise_on, rod_noise, current_gain, current_max, closed_step,
                valve_gain, max_step, pmin, pmax, whole, frac, interp, length, h,
                current, sensed, rod_next, rate_next):
    """Major step ``k`` of ``M`` healthy servo loops (see :meth:`fes.systems.actuator.ServoActuator._step`):
    the current, the rod sensor reading, the rod position and rate after the step, all (M, n); the
    parameters are (M, n) here (one value per run, broadcast by the caller).

    The command delay line is a ring ``ring`` (M, R, n), R > ``length[m]``: the command of step ``q`` sits in
    slot ``q % R``, so the samples before step ``k`` are in place and the step only writes its own command,
    into slot ``k % R``, the one its reading does not use (no buffer is shifted or copied). Three loops over
    the runs per member: the delayed command (a gather from the ring), the loop arithmetic (contiguous
    arrays, no branch but the loop's: it vectorises), the ring's new slot.
    """
    members, n = rod.shape
    slots = ring.shape[1]
    front = k % slots
    cmd = np.empty(n)
    for m in range(members):
        length_m = length[m]
        if length_m == 0:
            for i in range(n):
                cmd[i] = command_in[m, i]
        else:
            interp_m = interp[m]
            for i in range(n):
                u = command_in[m, i]
                wi = whole[m, i]
                c = u if wi == 0 else ring[m, _back(front, wi, slots), i]
                if interp_m:
                    nx = min(wi + 1, length_m)
                    hn = u if nx == 0 else ring[m, _back(front, nx, slots), i]
                    c = c + frac[m, i] * (hn - c)
                cmd[i] = c
        if noise_on[m]:
            for i in range(n):
                sensed[m, i] = rod[m, i] + rod_noise[m, i] * white[m, i]
        else:
            for i in range(n):
                sensed[m, i] = rod[m, i]
        for i in range(n):
            r = rod[m, i]
            demand = current_gain[m, i] * (cmd[i] - sensed[m, i])
            imax = current_max[m, i]
            current[m, i] = min(max(demand, -imax), imax)
            ms = max_step[m, i]
            travel = closed_step[m, i] * valve_gain[m, i] * demand
            travel = min(max(travel, -ms), ms)
            rn = min(max(r + travel, pmin[m, i]), pmax[m, i])
            rod_next[m, i] = rn
            rate_next[m, i] = (rn - r) / h
        for i in range(n):
            ring[m, front, i] = command_in[m, i]


# -- a servo loop with faults -----------------------------------------------------------------------------------

#: the fault codes of :func:`faulty_servo_step`, grouped as the step applies them: additive rod sensor faults
#: (a bias or liquid jam, a drift, a noise increase, an oscillation or a liquid OFC at the sensor), the
#: replacing ones (stuck, a solid OFC at the sensor), the current faults (runaway, liquid and solid OFC at the
#: current), solid jams (where they are, at a position), disconnections, losses of effectiveness
ADD_BIAS, ADD_DRIFT, ADD_NOISE, ADD_OSC = 0, 1, 2, 3
REPLACE_STUCK, REPLACE_OSC = 4, 5
CURRENT_RUNAWAY, CURRENT_ADD_OSC, CURRENT_OSC = 6, 7, 8
JAM_HERE, JAM_AT = 9, 10
DISCONNECT, LOSS = 11, 12
_TWO_PI = 2.0 * math.pi


@jit(inline=True)
def _osc(par, f, i, t, onset):
    """``amplitude sin(2 pi frequency (t - onset) + phase)`` of fault ``f``, run ``i`` (amplitude, frequency
    and phase in rows 0, 1 and 2 of ``par[f]``), as :func:`fes.systems.faults.oscillation`."""
    return par[f, 0, i] * math.sin(_TWO_PI * par[f, 1, i] * (t - onset[f, i]) + par[f, 2, i])


@jit
def faulty_servo_step(t, h, command_in, buf, whole, frac, interp, rod, surface, surface_rate, held, white,
                      noise_on, loop, P, kinds, lead, onset, enabled, par, first, fault_white, additive, out,
                      buf_next):
    """A major step at ``t`` (s) of one servo loop with faults, per run, as the numpy step of
    :class:`fes.systems.actuator.ServoActuator` computes it, term by term and in the same order: ``out``
    (7, n) the surface's effective position, the rod sensor reading, the current (the outputs the state does
    not hold), then the rod, surface and surface rate after the step and the sensor's held reading.

    The command delay line is the block's buffer ``buf`` (n, L), newest first (``buf_next``: with the
    command in front). ``loop`` (8, n) holds the loop's parameters per run: rod sensor noise, current gain,
    current limit, the closed loop's travel per valve command, valve gain, travel limit per step, the stops;
    ``P`` (n, 2, 2) is a disconnected surface's transition over a step.

    Faults, in the order the numpy step applies them in each group (the replacing ones last first): ``kinds``
    (F,) their codes, ``lead`` (F, n) the onset less its tolerance (active from ``t >= lead`` where
    ``enabled``), ``onset`` (F, n), ``par`` (F, 3, n) the mode's values (see
    :class:`fes.systems.actuator._FaultTable`), ``first`` (F,) the earliest ``lead`` of a run where it is
    enabled (the fault has started in some run: :meth:`fes.systems.faults.Injection.started`),
    ``fault_white`` (F, n) a noise increase's draws. ``additive``: whether the rod sensor has additive
    faults (the numpy step then adds their sum, zero where none acts)."""
    n = rod.shape[0]
    L = buf.shape[1]
    F = kinds.shape[0]
    rod_noise, current_gain, current_max, closed_step = loop[0], loop[1], loop[2], loop[3]
    valve_gain, max_step, pmin, pmax = loop[4], loop[5], loop[6], loop[7]
    position, sensed, current, rod_next = out[0], out[1], out[2], out[3]
    surface_next, rate_next, held_next = out[4], out[5], out[6]
    for i in range(n):
        now = command_in[i]
        # the delayed command (fes.systems.sensor.DelayLine.read) and the line after the step
        if L == 0:
            cmd = now
        else:
            w = whole[i]
            cmd = now if w == 0 else buf[i, w - 1]
            if interp:  # the sample before: at most the line's last (w + 1 <= L is at least 1 back)
                cmd = cmd + frac[i] * (buf[i, min(w + 1, L) - 1] - cmd)
            for j in range(L - 1, 0, -1):
                buf_next[i, j] = buf[i, j - 1]
            buf_next[i, 0] = now
        r = rod[i]
        # the in-loop rod sensor: noise, the additive faults' sum, then the replacing faults
        reading = r
        if noise_on:
            reading = reading + rod_noise[i] * white[i]
        if additive:
            total = 0.0
            for f in range(F):
                k = kinds[f]
                if k > ADD_OSC or not t >= first[f] or not (enabled[f, i] and t >= lead[f, i]):
                    continue
                if k == ADD_BIAS:
                    d = par[f, 0, i]
                elif k == ADD_DRIFT:
                    d = par[f, 0, i] * (t - onset[f, i]) / par[f, 1, i]
                elif k == ADD_NOISE:
                    d = par[f, 0, i] * fault_white[f, i]
                else:
                    d = _osc(par, f, i, t, onset)
                total += d
            reading = reading + total
        s = reading
        replaced = False
        for f in range(F):
            k = kinds[f]
            if k != REPLACE_STUCK and k != REPLACE_OSC:
                continue
            if t >= first[f] and enabled[f, i] and t >= lead[f, i]:
                s = held[i] if k == REPLACE_STUCK else held[i] + _osc(par, f, i, t, onset)
                replaced = True
        sensed[i] = s
        # the servo current: the loop's demand, then the current faults
        imax = current_max[i]
        ms = max_step[i]
        demand = current_gain[i] * (cmd - s)
        current_open = False
        for f in range(F):
            k = kinds[f]
            if k < CURRENT_RUNAWAY or k > CURRENT_OSC or not t >= first[f]:
                continue
            on = enabled[f, i] and t >= lead[f, i]
            if k == CURRENT_RUNAWAY:
                rate = par[f, 0, i]
                fr = min(rate * h / ms, 1.0) if rate > 0 else 1.0
                if on:
                    demand = par[f, 1, i] * fr * imax
                    current_open = True
            elif k == CURRENT_ADD_OSC:
                demand = demand + (_osc(par, f, i, t, onset) if on else 0.0)
            elif on:
                demand = _osc(par, f, i, t, onset)
                current_open = True
        current[i] = min(max(demand, -imax), imax)
        # the rod's travel over the step (exact closed loop, h x rate open), the rate limit, jams, the stops
        travel = (h if replaced or current_open else closed_step[i]) * valve_gain[i] * demand
        travel = min(max(travel, -ms), ms)
        for f in range(F):
            k = kinds[f]
            if (k == JAM_HERE or k == JAM_AT) and t >= first[f] and enabled[f, i] and t >= lead[f, i]:
                to = r if k == JAM_HERE else min(max(par[f, 0, i] - r, -ms), ms) + r
                travel = to - r
        rn = min(max(r + travel, pmin[i]), pmax[i])
        rod_next[i] = rn
        # the surface: with the rod, or floating after a disconnection; its effectiveness
        loose = False
        trail = 0.0
        effect = 1.0
        for f in range(F):
            k = kinds[f]
            if k == DISCONNECT:
                if not loose and enabled[f, i] and t >= lead[f, i]:
                    trail = par[f, 0, i]
                    loose = True
            elif k == LOSS and enabled[f, i] and t >= lead[f, i]:
                effect = effect * par[f, 0, i]
        sn, vn = rn, (rn - r) / h
        if loose:
            x, v = surface[i] - trail, surface_rate[i]
            fx = P[i, 0, 0] * x + P[i, 0, 1] * v + trail
            fv = P[i, 1, 0] * x + P[i, 1, 1] * v
            at_stop = fx <= pmin[i] or fx >= pmax[i]
            sn = min(max(fx, pmin[i]), pmax[i])
            vn = 0.0 if at_stop else fv
        surface_next[i] = sn
        rate_next[i] = vn
        position[i] = effect * surface[i]
        held_next[i] = held[i] if replaced else reading


def compile_aside() -> None:
    """Compile (or load from the cache) :func:`faulty_servo_step` on two runs and one fault, with the types
    :class:`fes.systems.actuator._FaultTable` passes, and :func:`faulty_sensor_hit` with the types
    :meth:`fes.systems.sensor._SensorBank.faulty_hit` passes, so that the workers of a campaign do not each
    compile them at their first faulty chunk (some 2 s; :mod:`fes.campaign.warmup`)."""
    n = 2
    rows, flags, whole = np.zeros((1, n)), np.zeros((1, n), dtype=np.bool_), np.zeros((1, n), dtype=np.int64)
    one, no, buf = np.zeros((1, 1)), np.zeros(1, dtype=np.bool_), np.zeros((1, n, 0))
    faulty_sensor_hit(rows, one, one, one, flags, False, whole, rows, no, np.zeros(1, dtype=np.int64), one, rows, no,
                      one, flags, rows, buf, rows, rows, True, np.empty((1, n)), np.empty((1, n)), buf)
    faulty_servo_step(0.0, 0.01, np.zeros(n), np.zeros((n, 1)), np.ones(n, dtype=np.int64), np.zeros(n), False,
                      np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), False, np.ones((8, n)),
                      np.zeros((n, 2, 2)), np.zeros(1, dtype=np.int64), np.zeros((1, n)), np.zeros((1, n)),
                      np.zeros((1, n), dtype=np.bool_), np.zeros((1, 3, n)), np.full(1, np.inf), np.zeros((1, n)),
                      False, np.empty((7, n)), np.empty((n, 1)))
