"""The flight control laws and the pilot compiled: one update of :class:`fes.systems.control_laws.ControlLaws`
and one output of :class:`fes.systems.pilot.Pilot`, each a loop over runs.

Every expression follows the numpy code of those blocks term by term and in the same order of operations
(``np.interp`` and ``np.clip`` as numpy computes them), so the two paths differ only where numpy's and the
C library's ``sin`` round differently in the last bit. Change both together.
"""

from __future__ import annotations

import math

import numpy as np

from . import jit
from .interp import bracket, interp_at

#: columns of the laws' parameter table (R, N_LAW)
(A_W, K_V, GRAV, BANK_LIMIT, ROLL_RATE_LIMIT, PITCH_RATE_LIMIT, PITCH_MIN, PITCH_MAX) = range(8)
CMD_MIN, CMD_MAX = 8, 16
N_LAW = 24
#: columns of the trim table (R, 16): the measured signals (control_laws.MEASUREMENTS), then the commands
T_P, T_Q, T_R, T_PHI, T_THETA, T_BETA, T_CAS, T_NX = range(8)
T_CMD = 8
#: rows of the inputs (12, n): the measured signals, then the pilot's demands (control_laws.DEMANDS)
U_P, U_Q, U_R, U_PHI, U_THETA, U_BETA, U_CAS, U_NX, U_ROLL, U_PITCH, U_PEDAL, U_SPEED = range(12)
#: rows of the gain tables (9, K), in the order of control_laws.GAINS
G_ROLL_RATE, G_BANK, G_YAW_RATE, G_SIDESLIP, G_PITCH_RATE, G_PITCH, G_PITCH_INT, G_SPEED, G_SPEED_INT = range(9)
_SIDE = (-1.0, -1.0, 1.0, 1.0)


@jit(inline=True)
def _max(a, b):
    return a if (a != a or a > b) else b  # numpy's maximum in np.clip: a NaN first argument propagates


@jit(inline=True)
def _min(a, b):
    return a if (a != a or a < b) else b


@jit(inline=True)
def _clip(x, lo, hi):
    return _min(_max(x, lo), hi)


@jit(inline=True)
def _integrate(state, step, command, lo, hi):
    if (command >= hi and step > 0) or (command <= lo and step < 0):
        return state
    return state + step


@jit
def law_update(u, par, trim, bp, gains, T, speed_filter, bank_ref, pitch_ref, washout, i_e, i_t, v_e,
               bank_ref_n, pitch_ref_n, speed_ref_n, washout_n, i_e_n, i_t_n, v_e_n, cmd):
    """One update of the normal law (:meth:`fes.systems.control_laws.ControlLaws.update`) for every run."""
    n = u.shape[1]
    shared_p = par.shape[0] == 1
    shared_t = trim.shape[0] == 1
    lo_bp, hi_bp = bp[0], bp[bp.shape[0] - 1]
    for i in range(n):
        c = par[0] if shared_p else par[i]
        tr = trim[0] if shared_t else trim[i]
        cas = u[U_CAS, i]
        v = _clip(cas if math.isfinite(cas) else tr[T_CAS], lo_bp, hi_bp)
        j = bracket(v, bp)  # one search for the nine gain tables
        k_rr = interp_at(j, v, bp, gains[G_ROLL_RATE])
        k_bank = interp_at(j, v, bp, gains[G_BANK])
        k_yr = interp_at(j, v, bp, gains[G_YAW_RATE])
        k_sb = interp_at(j, v, bp, gains[G_SIDESLIP])
        k_pr = interp_at(j, v, bp, gains[G_PITCH_RATE])
        k_pg = interp_at(j, v, bp, gains[G_PITCH])
        k_pi = interp_at(j, v, bp, gains[G_PITCH_INT])
        k_sg = interp_at(j, v, bp, gains[G_SPEED])
        k_si = interp_at(j, v, bp, gains[G_SPEED_INT])
        g = c[GRAV]

        # lateral
        p_d = _clip(u[U_ROLL, i], -c[ROLL_RATE_LIMIT], c[ROLL_RATE_LIMIT])
        roll = k_rr * (u[U_P, i] - tr[T_P] - p_d) + k_bank * (u[U_PHI, i] - bank_ref[i])
        r_c = u[U_R, i] - g / v * math.sin(u[U_PHI, i])
        yaw = k_yr * (r_c - washout[i]) - k_sb * (u[U_BETA, i] - tr[T_BETA]) + u[U_PEDAL, i] + tr[T_CMD + 5]
        washout_n[i] = washout[i] + (1.0 - c[A_W]) * (r_c - washout[i])
        bank_ref_n[i] = _clip(bank_ref[i] + T * p_d, -c[BANK_LIMIT], c[BANK_LIMIT])

        # longitudinal
        q_d = _clip(u[U_PITCH, i], -c[PITCH_RATE_LIMIT], c[PITCH_RATE_LIMIT])
        e_theta = u[U_THETA, i] - pitch_ref[i]
        elevator = i_e[i] + k_pr * (u[U_Q, i] - tr[T_Q] - q_d) + k_pg * e_theta
        step = T * k_pi * e_theta
        lo4, hi4 = c[CMD_MIN + 4], c[CMD_MAX + 4]
        i_e_n[i] = _clip(_integrate(i_e[i], step, elevator, lo4, hi4), lo4, hi4)
        pitch_ref_n[i] = _clip(pitch_ref[i] + T * q_d, c[PITCH_MIN], c[PITCH_MAX])

        # auto-thrust
        speed_ref = tr[T_CAS] + u[U_SPEED, i]
        speed_ref_n[i] = speed_ref
        if speed_filter:
            ve = v_e[i]
            accel = g * ((u[U_NX, i] - tr[T_NX]) - (math.sin(u[U_THETA, i]) - math.sin(tr[T_THETA])))
            v_next = ve + T * accel + c[K_V] * (cas - ve)
            v_e_n[i] = v_next if math.isfinite(v_next) else ve
        else:
            ve = cas
            v_e_n[i] = cas
        e_v = ve - speed_ref
        if not math.isfinite(e_v):
            e_v = 0.0
        throttle = i_t[i] - k_sg * e_v
        lo6, hi6 = c[CMD_MIN + 6], c[CMD_MAX + 6]
        i_t_n[i] = _clip(_integrate(i_t[i], -T * k_si * e_v, throttle, lo6, hi6), lo6, hi6)

        for j in range(4):
            cmd[i, j] = _clip(tr[T_CMD + j] + _SIDE[j] * roll, c[CMD_MIN + j], c[CMD_MAX + j])
        cmd[i, 4] = _clip(elevator, c[CMD_MIN + 4], c[CMD_MAX + 4])
        cmd[i, 5] = _clip(yaw, c[CMD_MIN + 5], c[CMD_MAX + 5])
        cmd[i, 6] = _clip(throttle, lo6, hi6)
        cmd[i, 7] = _clip(throttle, c[CMD_MIN + 7], c[CMD_MAX + 7])


#: manoeuvre shapes and the demand each acts on, for :func:`pilot_output` (see :mod:`fes.systems.pilot`)
SHAPE_STEP, SHAPE_DOUBLET, SHAPE_TURN, SHAPE_BANK_TO_BANK = range(4)
#: columns of a manoeuvre's parameter table (n, 6): amplitude or bank, start, enable, duration / width / hold,
#: settle time, reversals
M_AMP, M_START, M_ENABLE, M_LENGTH, M_SETTLE, M_REVERSALS = range(6)


@jit(inline=True)
def _on(t, start, end, eps):
    return t >= start - eps and t < end - eps


@jit
def pilot_output(t, h, tol, shapes, demand, mpar, phi, bank_gain, roll_rate, out):
    """The demands (4, n) of :meth:`fes.systems.pilot.Pilot.output` at time ``t``: manoeuvre ``m`` has shape
    ``shapes[m]``, acts on demand row ``demand[m]`` (-1 for a bank manoeuvre) with parameters ``mpar[m]``
    (n, 6); manoeuvres in their order, as the numpy code adds them up."""
    n = out.shape[1]
    eps = tol * h
    any_flying = False
    flying = np.zeros(n, dtype=np.bool_)
    target = np.zeros(n)
    out[:, :] = 0.0
    for m in range(shapes.shape[0]):
        s = shapes[m]
        row = demand[m]
        for i in range(n):
            a, t0, enable, length = mpar[m, i, M_AMP], mpar[m, i, M_START], mpar[m, i, M_ENABLE], mpar[m, i, M_LENGTH]
            if s == SHAPE_STEP:
                end = t0 + length if length > 0 else np.inf
                out[row, i] += enable * (a if _on(t, t0, end, eps) else 0.0)
            elif s == SHAPE_DOUBLET:
                first = a if _on(t, t0, t0 + length, eps) else 0.0
                second = a if _on(t, t0 + length, t0 + 2 * length, eps) else 0.0
                out[row, i] += enable * (first - second)
            else:
                if s == SHAPE_TURN:
                    end = t0 + length
                    tgt = a if _on(t, t0, end, eps) else 0.0
                else:
                    end = t0 + (mpar[m, i, M_REVERSALS] + 1.0) * length
                    k = np.floor((t - t0 + tol * h) / (length if length > 0 else 1.0))
                    sign = 1.0 if k % 2.0 == 0 else -1.0
                    tgt = sign * a if _on(t, t0, end, eps) else 0.0
                if enable > 0 and _on(t, t0, end + mpar[m, i, M_SETTLE], eps):
                    if not flying[i]:
                        target[i] = tgt
                    flying[i] = True
                    any_flying = True
    if any_flying:
        for i in range(n):
            gain = bank_gain[0] if bank_gain.shape[0] == 1 else bank_gain[i]
            rate = roll_rate[0] if roll_rate.shape[0] == 1 else roll_rate[i]
            p_d = _clip(gain * (target[i] - phi[i]), -rate, rate)
            out[0, i] += p_d if flying[i] else 0.0
