"""Sensors and servo actuators compiled: one sample hit of several healthy blocks as one loop over runs.

The numpy blocks (:class:`fes.systems.sensor.Sensor`, :class:`fes.systems.actuator.ServoActuator`) compute a
hit as a chain of some 20 array operations and ``where`` calls; these kernels do the same arithmetic in the
same order per run, in one call, for ``M`` blocks at once (arrays with the member index first: one block
alone is ``M = 1``, a fused group of the 25 sensors of the aircraft ``M = 25``). Only blocks without faults
take them (a fault's logic stays in numpy), and the noise samples come from the blocks' own streams as before.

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
                           noise_on, quantum, primed, filt, buf, y, filt_next, buf_next)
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


@jit(inline=True)
def _sensor_member(m, value, scale, bias, a, filtered, filtering, whole, frac, interp, length, noise, white, noise_on,
                   quantum, primed, filt, buf, y, filt_next, buf_next):
    """:func:`sensor_hits` for member ``m`` in general: figures per run, a delay line."""
    n = value.shape[1]
    length_m = length[m]
    interp_m = interp[m]
    noise_m = noise_on[m]
    for i in range(n):
        mv = _at(scale, m, i) * value[m, i] + _at(bias, m, i)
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
