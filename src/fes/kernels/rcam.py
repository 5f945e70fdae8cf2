"""RCAM compiled: the equations of :func:`fes.aircraft.rcam.evaluate` as loops over runs, and a fused RK4 step.

Every expression below follows :func:`fes.aircraft.rcam.evaluate` term by term and in the same order of
operations, except that a division by a per-run constant (mass, weight, chord, engine time constant, ...) or
by a value used several times (the airspeed, cos(theta)) is a multiplication by its reciprocal (a division
costs some ten multiplications), that the elementary functions (sin, cos, atan2, asin, and the atmosphere's
power and exponentials as exp and log) are :mod:`.elementary`'s (within an ulp or two of the C library's, in
loops that vectorise), and that the RK4 stages take them at their states from the step's by short series (see
"the model over runs" below): the two differ by a few ulp, where numpy's and these functions round
differently, at those reciprocals and by the series (``tests/test_perf_kernels.py`` holds them to 1e-12
relative per evaluation). Change both together.

Constants travel as one table ``K`` of shape (R, N_CONST): R = 1 where every run shares the aircraft, else one
row per run (:func:`pack`), and, for the loops over runs, transposed with a column per run (``KT``). Inputs
are contiguous float64 arrays with the run index first; the loops over runs keep theirs in a work array with
the run index last (:data:`N_WORK` rows, :func:`fes.kernels.row_length` columns).
"""
from __future__ import annotations

import itertools
import math
import operator

import numpy as np

from ..aircraft import atmosphere as _atm
from . import elementary as _el
from . import jit, row_length

# -- the constants table ---------------------------------------------------------------------------------------

#: (field, size) in table order; matrices row-major
LAYOUT = (
    ("mass", 1), ("cbar", 1), ("wing_area", 1), ("tail_area", 1), ("tail_arm", 1), ("gravity", 1),
    ("lift_slope", 1), ("alpha_zero_lift", 1), ("alpha_switch", 1), ("downwash_slope", 1),
    ("tail_lift_slope", 1), ("tail_rate_factor", 1), ("cd0", 1), ("cd_k", 1), ("cd_alpha", 1), ("cd_offset", 1),
    ("cy_beta", 1), ("cy_rudder", 1), ("cl_beta", 1), ("cm0", 1), ("cm_alpha", 1), ("cn_beta", 1),
    ("cn_beta_alpha", 1), ("engine_time_constant", 1), ("rho0", 1), ("density_constant", 1),
    ("inertia", 9), ("inertia_inverse", 9), ("cg_position", 3), ("ac_position", 3), ("engine_position", 6),
    ("poststall", 4), ("rate_derivatives", 9), ("control_derivatives", 9), ("panel_roll_share", 4),
    ("panel_yaw_ratio", 4), ("panel_drag", 4), ("panel_span_station", 4),
)  # fmt: skip
#: constants derived from the others in :func:`pack` (reciprocals, so that the kernel multiplies where the
#: numpy code divides by a constant)
DERIVED = ("inv_mass", "inv_weight", "tail_lift", "inv_cn_beta_alpha", "inv_cbar", "inv_engine_time_constant")
_OFFSET = {}
_o = 0
for _name, _size in LAYOUT + tuple((d, 1) for d in DERIVED):
    _OFFSET[_name] = _o
    _o += _size
N_CONST = _o

(MASS, CBAR, S_W, S_T, L_T, G, LIFT_SLOPE, ALPHA_L0, ALPHA_SW, DOWNWASH, TAIL_SLOPE, TAIL_RATE, CD0, CD_K,
 CD_ALPHA, CD_OFFSET, CY_BETA, CY_RUDDER, CL_BETA, CM0, CM_ALPHA, CN_BETA, CN_BETA_ALPHA, TAU_E, RHO0,
 DENSITY_CONSTANT) = range(26)  # fmt: skip
INERTIA = _OFFSET["inertia"]
INV = _OFFSET["inertia_inverse"]
CG = _OFFSET["cg_position"]
AC = _OFFSET["ac_position"]
ENG = _OFFSET["engine_position"]
POST = _OFFSET["poststall"]
DX = _OFFSET["rate_derivatives"]
DU = _OFFSET["control_derivatives"]
SHARE = _OFFSET["panel_roll_share"]
YAW = _OFFSET["panel_yaw_ratio"]
PDRAG = _OFFSET["panel_drag"]
STATION = _OFFSET["panel_span_station"]
INV_MASS, INV_WEIGHT, TAIL_LIFT, INV_CNBA, INV_CBAR, INV_TAU_E = (_OFFSET[d] for d in DERIVED)

_RANK = {"inertia": 2, "inertia_inverse": 2, "cg_position": 1, "ac_position": 1, "engine_position": 2,
         "poststall": 1, "rate_derivatives": 2, "control_derivatives": 2, "panel_roll_share": 1,
         "panel_yaw_ratio": 1, "panel_drag": 1, "panel_span_station": 1}  # fmt: skip


def pack(c, n_runs: int) -> np.ndarray:
    """The constants of :class:`fes.aircraft.rcam.RcamConstants` ``c`` as a table (R, N_CONST), R 1 or n_runs."""
    values = {}
    rows = 1
    for name, size in LAYOUT:
        if name == "density_constant":
            v = np.asarray(1.0 if c.density_model == "constant" else 0.0)
        elif name == "inertia_inverse":
            v = np.asarray(c.inertia_inverse, dtype=float)
        else:
            v = np.asarray(getattr(c, name), dtype=float)
        rank = _RANK.get(name, 0)
        if v.ndim > rank:
            rows = n_runs
        values[name] = v
    table = np.empty((rows, N_CONST))
    for name, size in LAYOUT:
        v = values[name]
        rank = _RANK.get(name, 0)
        per_run = v.reshape(-1, size) if v.ndim > rank else v.reshape(1, size)
        table[:, _OFFSET[name]:_OFFSET[name] + size] = np.broadcast_to(per_run, (rows, size))
    table[:, INV_MASS] = 1.0 / table[:, MASS]
    table[:, INV_WEIGHT] = 1.0 / (table[:, MASS] * table[:, G])
    table[:, TAIL_LIFT] = table[:, TAIL_SLOPE] * (table[:, S_T] / table[:, S_W])
    table[:, INV_CNBA] = 1.0 / table[:, CN_BETA_ALPHA]
    table[:, INV_CBAR] = 1.0 / table[:, CBAR]
    table[:, INV_TAU_E] = 1.0 / table[:, TAU_E]
    return table


# -- atmosphere (as fes.aircraft.atmosphere, one altitude at a time) ----------------------------------------------

_T0, _P0, _RHO0 = _atm.T0, _atm.P0, _atm.RHO0
_LAPSE, _H_TROP, _T_TROP, _P_TROP = _atm.LAPSE, _atm.H_TROPOPAUSE, _atm.T_TROPOPAUSE, _atm.P_TROPOPAUSE
_EXPONENT = -_atm.G0 / (_atm.LAPSE * _atm.R_AIR)
_STRAT = _atm.R_AIR * _atm.T_TROPOPAUSE
_G0 = _atm.G0
_GAMMA, _R_AIR, _A0 = _atm.GAMMA, _atm.R_AIR, _atm.A0
_K_QC = _GAMMA / (_GAMMA - 1.0)
_HALF_GM1 = 0.5 * (_GAMMA - 1.0)
_K_CAS = (_GAMMA - 1.0) / _GAMMA
_TWO_GM1 = 2.0 / (_GAMMA - 1.0)
_INV_T0, _INV_P0, _INV_STRAT = 1.0 / _T0, 1.0 / _P0, 1.0 / _STRAT


@jit(inline=True)
def _temperature(h):
    return _T0 + _LAPSE * h if h < _H_TROP else _T_TROP


@jit(inline=True)
def _tropo_pressure(h):
    """The troposphere's power law of :func:`_pressure` alone (Pa): the ISA's pressure below the tropopause
    (at the tropopause's altitude above it)."""
    return _P0 * _el.exp(_EXPONENT * _el.log((_T0 + _LAPSE * min(h, _H_TROP)) * _INV_T0))


@jit(inline=True)
def _strato_pressure(h):
    """The stratosphere's exponential of :func:`_pressure` alone (Pa)."""
    return _P_TROP * _el.exp(-_G0 * (h - _H_TROP) * _INV_STRAT)


@jit(inline=True)
def _pressure(h):
    """The ISA's static pressure (Pa) at ``h`` (m): the troposphere's power law as ``exp(E log(T / T0))`` and
    the stratosphere's exponential by :mod:`.elementary` (a select between them, so that loops vectorise)."""
    tropo = _tropo_pressure(h)
    strato = _strato_pressure(h)
    return tropo if h < _H_TROP else strato


# -- the model at one instant -------------------------------------------------------------------------------------


#: the largest angle step (rad) over which the RK4 stages take the attitude's sin and cos by a series
#: (:func:`_shift_series`): 0.02 rad, 2 rad/s over RK4's full step of 0.01 s; the series' first omitted terms
#: are then below 1e-18 of the result
_SMALL_STEP = 0.02


@jit(inline=True)
def _attitude(x, trig):
    """``trig`` (6,) = sin and cos of phi, theta, psi of state ``x`` (:mod:`.elementary`)."""
    trig[0], trig[1] = _el.sin_cos(x[6])
    trig[2], trig[3] = _el.sin_cos(x[7])
    trig[4], trig[5] = _el.sin_cos(x[8])


@jit(inline=True)
def _rotation(sphi, cphi, sth, cth, spsi, cpsi):
    """The body-from-NED direction cosines, row-major (9 values), from the Euler angles' sin and cos."""
    return (cth * cpsi, cth * spsi, -sth,
            sphi * sth * cpsi - cphi * spsi, sphi * sth * spsi + cphi * cpsi, sphi * cth,
            cphi * sth * cpsi + sphi * spsi, cphi * sth * spsi - sphi * cpsi, cphi * cth)  # fmt: skip


@jit(inline=True)
def _air_velocity(u, v, w, rot, wn, we, wd, gu, gv, gw):
    """The body-axis velocity relative to the air (m/s): ground velocity less the wind (NED) and the gust (body)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    ua = u - (r00 * wn + r01 * we + r02 * wd)
    va = v - (r10 * wn + r11 * we + r12 * wd)
    wa = w - (r20 * wn + r21 * we + r22 * wd)
    return ua - gu, va - gv, wa - gw


@jit(inline=True)
def _dynamics(K, run, state, rot, air, ctl):
    """RCAM's forces, moments and state derivative from the air data of one run: the 14 derivatives, then the
    force (N, body axes). ``K[run, j]`` is constant ``j``: ``K`` is the table (R, N_CONST) or, for the loops
    over runs, the transposed one's (N_CONST, n) transpose (the run index then contiguous). ``state`` = u, v,
    w, p, q, r, the engines' states, sin and cos of phi and theta; ``air`` = the air-relative u and w, the
    air-relative body rates, the airspeed squared and its reciprocal, alpha, beta, rho; ``ctl`` the controls."""
    u, v, w, p, q, r, eng1, eng2, sphi, cphi, sth, cth = state
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    ua, wa, pa, qa, ra, va_sq, inv_tas, alpha, beta, rho = air
    pn0, pn1, pn2, pn3, d_t, d_r, thr1, thr2 = ctl
    qbar = 0.5 * rho * va_sq

    side0, side1, side2, side3 = -1.0, -1.0, 1.0, 1.0
    w0, w1, w2, w3 = K[run, SHARE], K[run, SHARE + 1], K[run, SHARE + 2], K[run, SHARE + 3]
    d_a = w0 * side0 * pn0 + w1 * side1 * pn1 + w2 * side2 * pn2 + w3 * side3 * pn3

    cbar, s_w, l_t = K[run, CBAR], K[run, S_W], K[run, L_T]
    inv_uw = 1.0 / math.sqrt(ua * ua + wa * wa)
    sa, ca = wa * inv_uw, ua * inv_uw

    if alpha <= K[run, ALPHA_SW]:
        cl_wb = K[run, LIFT_SLOPE] * (alpha - K[run, ALPHA_L0])
    else:
        cl_wb = ((K[run, POST] * alpha + K[run, POST + 1]) * alpha + K[run, POST + 2]) * alpha + K[run, POST + 3]
    eps = K[run, DOWNWASH] * (alpha - K[run, ALPHA_L0])
    alpha_t = alpha - eps + d_t + K[run, TAIL_RATE] * qa * l_t * inv_tas
    cl = cl_wb + K[run, TAIL_LIFT] * alpha_t

    cd0_, cd1_ = K[run, PDRAG] * abs(pn0), K[run, PDRAG + 1] * abs(pn1)
    cd2_, cd3_ = K[run, PDRAG + 2] * abs(pn2), K[run, PDRAG + 3] * abs(pn3)
    cda = K[run, CD_ALPHA] * alpha + K[run, CD_OFFSET]
    cd = K[run, CD0] + K[run, CD_K] * (cda * cda) + (cd0_ + cd1_ + cd2_ + cd3_)
    cy = K[run, CY_BETA] * beta + K[run, CY_RUDDER] * d_r

    fs_x, fs_y, fs_z = -cd * qbar * s_w, cy * qbar * s_w, -cl * qbar * s_w
    fa_x = ca * fs_x - sa * fs_z
    fa_y = fs_y
    fa_z = sa * fs_x + ca * fs_z

    kk = cbar * inv_tas
    cl_roll = (K[run, CL_BETA] * beta + kk * (K[run, DX] * pa + K[run, DX + 1] * qa + K[run, DX + 2] * ra)
               + K[run, DU] * d_a + K[run, DU + 1] * d_t + K[run, DU + 2] * d_r)
    cm = (K[run, CM0] + K[run, CM_ALPHA] * (alpha - eps)
          + kk * (K[run, DX + 3] * pa + K[run, DX + 4] * qa + K[run, DX + 5] * ra)
          + K[run, DU + 3] * d_a + K[run, DU + 4] * d_t + K[run, DU + 5] * d_r)
    cn = (K[run, CN_BETA] * (1.0 - alpha * K[run, INV_CNBA]) * beta
          + kk * (K[run, DX + 6] * pa + K[run, DX + 7] * qa + K[run, DX + 8] * ra)
          + K[run, DU + 6] * d_a + K[run, DU + 7] * d_t + K[run, DU + 8] * d_r)
    du00 = K[run, DU]
    pcl0, pcl1 = du00 * w0 * side0 * pn0, du00 * w1 * side1 * pn1
    pcl2, pcl3 = du00 * w2 * side2 * pn2, du00 * w3 * side3 * pn3
    drag_arm = (cd0_ * K[run, STATION] + cd1_ * K[run, STATION + 1] + cd2_ * K[run, STATION + 2]
                + cd3_ * K[run, STATION + 3]) * K[run, INV_CBAR]
    cn = cn + (K[run, YAW] * pcl0 + K[run, YAW + 1] * pcl1 + K[run, YAW + 2] * pcl2
               + K[run, YAW + 3] * pcl3) + ca * drag_arm
    cl_roll = cl_roll - sa * drag_arm

    qsc = qbar * s_w * cbar
    cg0, cg1, cg2 = K[run, CG], K[run, CG + 1], K[run, CG + 2]
    dxc, dyc, dzc = cg0 - K[run, AC], cg1 - K[run, AC + 1], cg2 - K[run, AC + 2]
    m_x = cl_roll * qsc + (fa_y * dzc - fa_z * dyc)
    m_y = cm * qsc + (fa_z * dxc - fa_x * dzc)
    m_z = cn * qsc + (fa_x * dyc - fa_y * dxc)

    mass, g = K[run, MASS], K[run, G]
    thrust1 = eng1 * mass * g
    thrust2 = eng2 * mass * g
    arm1_y, arm1_z = K[run, ENG + 1] - cg1, cg2 - K[run, ENG + 2]
    arm2_y, arm2_z = K[run, ENG + 4] - cg1, cg2 - K[run, ENG + 5]
    m_y = m_y + arm1_z * thrust1 + arm2_z * thrust2
    m_z = m_z - arm1_y * thrust1 - arm2_y * thrust2

    f_x = fa_x + thrust1 + thrust2
    f_y = fa_y
    f_z = fa_z

    inv_mass = K[run, INV_MASS]
    d0 = f_x * inv_mass - g * sth - (q * w - r * v)
    d1 = f_y * inv_mass + g * cth * sphi - (r * u - p * w)
    d2 = f_z * inv_mass + g * cth * cphi - (p * v - q * u)

    i_p = K[run, INERTIA] * p + K[run, INERTIA + 1] * q + K[run, INERTIA + 2] * r
    i_q = K[run, INERTIA + 3] * p + K[run, INERTIA + 4] * q + K[run, INERTIA + 5] * r
    i_r = K[run, INERTIA + 6] * p + K[run, INERTIA + 7] * q + K[run, INERTIA + 8] * r
    t_x = m_x - (q * i_r - r * i_q)
    t_y = m_y - (r * i_p - p * i_r)
    t_z = m_z - (p * i_q - q * i_p)
    d3 = K[run, INV] * t_x + K[run, INV + 1] * t_y + K[run, INV + 2] * t_z
    d4 = K[run, INV + 3] * t_x + K[run, INV + 4] * t_y + K[run, INV + 5] * t_z
    d5 = K[run, INV + 6] * t_x + K[run, INV + 7] * t_y + K[run, INV + 8] * t_z

    inv_cth = 1.0 / cth
    d6 = p + (q * sphi + r * cphi) * sth * inv_cth
    d7 = q * cphi - r * sphi
    d8 = (q * sphi + r * cphi) * inv_cth

    v_n = r00 * u + r10 * v + r20 * w
    v_e = r01 * u + r11 * v + r21 * w
    v_d = r02 * u + r12 * v + r22 * w
    d9 = v_n
    d10 = v_e
    d11 = -v_d

    inv_tau = K[run, INV_TAU_E]
    d12 = (thr1 - eng1) * inv_tau
    d13 = (thr2 - eng2) * inv_tau
    return d0, d1, d2, d3, d4, d5, d6, d7, d8, d9, d10, d11, d12, d13, f_x, f_y, f_z


#: :func:`_dynamics` compiled as a function of its own, for the one-run evaluation (the stages' fallback, rare):
#: inlined there too, numba's typing of it would take some seconds more of a cold compile
_dynamics_called = jit(_dynamics.py_func)


@jit
def _evaluate(x, ctl, wind, gust, rates, K, run, xdot, aux, trig):
    """RCAM at state ``x`` (14,) and controls ``ctl`` (8,) of one run (constants ``K[run]``): ``xdot`` (14,),
    and ``aux`` (:data:`N_AUX`,) = alpha, beta, tas, rho, specific force (3), ground velocity north-east-down
    (3), static pressure (Pa, ISA; NaN with the constant density), the air-relative velocity's u and w (m/s)
    and sin(beta). ``trig`` (6,) holds sin and cos of the Euler angles of ``x``."""
    u, v, w = x[0], x[1], x[2]
    p, q, r = x[3], x[4], x[5]
    h = x[11]
    sphi, cphi, sth, cth = trig[0], trig[1], trig[2], trig[3]
    rot = _rotation(sphi, cphi, sth, cth, trig[4], trig[5])
    ua, va, wa = _air_velocity(u, v, w, rot, wind[0], wind[1], wind[2], gust[0], gust[1], gust[2])
    pa, qa, ra = p - rates[0], q - rates[1], r - rates[2]

    va_sq = ua * ua + va * va + wa * wa
    tas = math.sqrt(va_sq)
    alpha = _el.atan2(wa, ua)
    inv_tas = 1.0 / tas
    s_beta = min(max(va * inv_tas, -1.0), 1.0)
    beta = _el.asin(s_beta)
    if K[run, DENSITY_CONSTANT] != 0.0:
        rho, pressure = K[run, RHO0], math.nan
    else:
        pressure = _pressure(h)
        rho = _RHO0 * (pressure * _INV_P0) * (_T0 / _temperature(h))
    d = _dynamics_called(K, run, (u, v, w, p, q, r, x[12], x[13], sphi, cphi, sth, cth), rot,
                         (ua, wa, pa, qa, ra, va_sq, inv_tas, alpha, beta, rho),
                         (ctl[0], ctl[1], ctl[2], ctl[3], ctl[4], ctl[5], ctl[6], ctl[7]))
    for j in range(14):
        xdot[j] = d[j]
    aux[0] = alpha
    aux[1] = beta
    aux[2] = tas
    aux[3] = rho
    inv_mg = K[run, INV_WEIGHT]
    aux[4] = d[14] * inv_mg
    aux[5] = d[15] * inv_mg
    aux[6] = d[16] * inv_mg
    aux[7] = d[9]
    aux[8] = d[10]
    aux[9] = -d[11]
    aux[10] = pressure
    aux[11] = ua
    aux[12] = wa
    aux[13] = s_beta


#: width of :func:`_evaluate`'s ``aux``
N_AUX = 14


@jit
def evaluate(x, controls, wind, gust, rates, K, xdot, aux):
    """:func:`_evaluate` for every run: ``x`` (n, 14), ``controls`` (n, 8), winds (n, 3), ``K`` (R, N_CONST);
    writes ``xdot`` (n, 14) and ``aux`` (n, :data:`N_AUX`)."""
    shared = K.shape[0] == 1
    trig = np.empty(6)
    for i in range(x.shape[0]):
        _attitude(x[i], trig)
        _evaluate(x[i], controls[i], wind[i], gust[i], rates[i], K, 0 if shared else i, xdot[i], aux[i], trig)


#: rows of :func:`outputs`' result after the 14 states
AIR_DATA_ROWS = ("alpha", "beta", "tas", "cas", "mach", "nx", "ny", "nz", "gamma", "track", "ground_speed")


@jit
def outputs(n, out, work, speeds, path):
    """RCAM's outputs as :func:`fes.aircraft.rcam.outputs_of` at the state that :func:`_prepare` has evaluated
    into ``work``: ``out`` (25, m), m >= n, columns ``:n`` = the 14 states, then :data:`AIR_DATA_ROWS`; the
    calibrated airspeed and Mach number only where ``speeds``, the flight path angle, track and ground speed
    only where ``path`` (their rows are left as they were otherwise: some 20 ns a run each, for ports that
    nobody reads). Each group in a loop that vectorises (:mod:`.elementary`'s functions); a run outside
    their domain takes its own loop after it: the ISA's pressure where the density is constant (NaN in the
    base values), the library's atan2 where the flight path or track have no ground speed."""
    X0, S = work[_W_X0:_W_X0 + 14], work[_W_S:_W_S + N_STAGE]
    B, K1 = work[_W_BASE:_W_BASE + N_BASE], work[_W_K1:_W_K1 + 14]
    for j in range(14):
        oj, xj = out[j], X0[j]
        for i in range(n):
            oj[i] = xj[i]
    h_, tas_, bp_ = X0[11], S[S_TAS], B[B_P]
    alpha_, beta_, nx_, ny_, nz_ = S[S_ALPHA], S[S_BETA], S[S_NX], S[S_NY], S[S_NZ]
    o_alpha, o_beta, o_tas, o_cas, o_mach, o_nx, o_ny, o_nz = (out[14], out[15], out[16], out[17], out[18],
                                                               out[19], out[20], out[21])  # fmt: skip
    for i in range(n):
        o_alpha[i], o_beta[i], o_tas[i] = alpha_[i], beta_[i], tas_[i]
        o_nx[i], o_ny[i], o_nz[i] = nx_[i], ny_[i], -nz_[i]
    if speeds:
        for i in range(n):
            o_cas[i], o_mach[i] = _speeds(h_[i], tas_[i], bp_[i])
        for i in range(n):
            bp = bp_[i]
            if bp != bp:  # NaN: constant density (the CAS is the ISA's)
                o_cas[i], o_mach[i] = _speeds(h_[i], tas_[i], _pressure(h_[i]))
    if path:
        _path(n, out, K1, S[_S_SPARE])


# the impact pressure's power law, (1 + y)^(gamma / (gamma - 1)) - 1, is (1 + y)^3.5 - 1 for air's gamma of 1.4
assert abs(_K_QC - 3.5) < 1e-12


@jit(inline=True)
def _power_3_5_m1(y):
    """``(1 + y)^3.5 - 1`` without cancellation at small ``y`` (low Mach numbers), by products and a square
    root instead of ``expm1(3.5 log1p(y))`` (some 10 ns a run less; the two agree to a few ulp):
    ``(1 + y)^3 (1 + z) - 1`` with ``z = sqrt(1 + y) - 1 = y / (sqrt(1 + y) + 1)``."""
    c = 1.0 + y
    z = y / (math.sqrt(c) + 1.0)
    return y * (3.0 + y * (3.0 + y)) + z * (c * c * c)


@jit(inline=True)
def _speeds(h, tas, pressure):
    """The calibrated airspeed (m/s) and Mach number at altitude ``h`` (m), true airspeed ``tas`` (m/s) and
    static pressure (Pa)."""
    a = math.sqrt(_GAMMA * _R_AIR * _temperature(h))
    m = tas / a
    qc = pressure * _power_3_5_m1(_HALF_GM1 * (m * m))
    return _A0 * math.sqrt(_TWO_GM1 * _el.expm1(_K_CAS * _el.log1p(qc / _P0))), m


@jit
def _path(n, out, K1, ok_):
    """The flight path angle, track and ground speed rows of :func:`outputs` from the earth-axes velocity in
    ``K1`` (the position's derivative); ``ok_`` a scratch row."""
    vn_, ve_, vd_ = K1[9], K1[10], K1[11]
    o_gamma, o_track, o_gs = out[22], out[23], out[24]
    for i in range(n):
        vn, ve, vd = vn_[i], ve_[i], -vd_[i]
        horizontal = math.sqrt(vn * vn + ve * ve)
        o_gamma[i] = _el.atan2_fast(-vd, horizontal)
        o_track[i] = _el.atan2_fast(ve, vn)
        o_gs[i] = math.sqrt(horizontal * horizontal + vd * vd)
        ok_[i] = 1.0 if _el.atan2_ok(-vd, horizontal) & _el.atan2_ok(ve, vn) else 0.0
    for i in range(n):
        if ok_[i] == 0.0:
            vn, ve, vd = vn_[i], ve_[i], -vd_[i]
            o_gamma[i] = _el.atan2(-vd, math.sqrt(vn * vn + ve * ve))
            o_track[i] = _el.atan2(ve, vn)


# -- the model over runs: the step's evaluation and the RK4 stages -----------------------------------------------
#
# A step evaluates the model at its state (:func:`_prepare`: sin, cos, atan2, asin and the ISA pressure by
# :mod:`.elementary` in a loop that vectorises, :func:`_base`; it keeps those values, ``base``); inside the step
# the state moves little, so the RK4 stages take them from the step's by short series: the attitude's sin and
# cos by the angle sums (:func:`_shift_series`), alpha by atan2's difference formula, beta by asin's, the ISA
# pressure by the binomial series of its power law. An evaluation is then two loops over runs that the
# compiler vectorises (the run index innermost: states, inputs and constants transposed into rows, KT
# (N_CONST, m)). A run whose step is too large for a series (a flag per run) is evaluated again as one run, on
# its own (:func:`_stage_fallback`). The same loops evaluate the step's own state, from which the series start
# with zero steps and give the base values exactly.

#: the largest alpha and beta steps (rad) and ISA temperature ratio step over which the stages use series:
#: their first omitted terms are then below 1e-20
_SMALL_AIR = 0.02
_SMALL_TEMP = 1.0e-4
_E = _EXPONENT
_BINOMIAL = (_E, _E * (_E - 1.0) / 2.0, _E * (_E - 1.0) * (_E - 2.0) / 6.0,
             _E * (_E - 1.0) * (_E - 2.0) * (_E - 3.0) / 24.0)  # fmt: skip
#: rows of a stage's scratch ``S`` (N_STAGE, m) between its two loops, and its results
N_STAGE = 19
(S_SPHI, S_CPHI, S_STH, S_CTH, S_SPSI, S_CPSI, S_UA, S_WA, S_VSQ, S_INV_TAS, S_ALPHA, S_BETA, S_RHO, S_OK,
 S_TAS, S_NX, S_NY, S_NZ, _S_SPARE) = range(N_STAGE)  # fmt: skip
#: rows of the step's base values (N_BASE, m): sin and cos of phi, theta, psi, then alpha, the air-relative u
#: and w, sin and cos of beta, beta, the ISA pressure (Pa; NaN with the constant density) and temperature (K)
N_BASE = 14
B_ALPHA, B_UA, B_WA, B_SB, B_CB, B_BETA, B_P, B_T = range(6, 14)
#: rows of the work array (N_WORK, m) a kernel keeps from one call to the next: the step's state, a stage's
#: state, the four derivatives, the winds (wind, gust, rates), the controls, a stage's scratch, the base
_W_X0, _W_XS, _W_K1, _W_K2, _W_K3, _W_K4 = (0, 14, 28, 42, 56, 70)
_W_WIND, _W_CTL, _W_S = 84, 93, 101
_W_BASE = _W_S + N_STAGE
N_WORK = _W_BASE + N_BASE


@jit(inline=True)
def _shift_series(s, c, d):
    """``sin(b + d), cos(b + d)`` from ``s, c`` = ``sin b, cos b`` by the angle sums, with the series of ``sin d``
    and ``cos d`` to their 7th and 6th powers (for ``|d|`` up to :data:`_SMALL_STEP`)."""
    d2 = d * d
    sd = d * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 * (1.0 / 5040.0))))
    cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0)))
    return s * cd + c * sd, c * cd - s * sd


@jit
def _stage(lo, hi, XS, X0, W, CT, KT, base, S, XD):
    """The derivative ``XD`` (14, m) at the stage states ``XS`` (14, m) of the step from ``X0`` (14, m), winds
    ``W`` (9, m), controls ``CT`` (8, m), constants ``KT`` (N_CONST, m), by the series from ``base``, for the
    columns (runs) ``lo`` to ``hi``; the air data in ``S``. The runs where a series does not hold are marked
    in ``S[S_OK]`` (0.0) and left to :func:`_stage_fallback`."""
    u_, v_, w_, phi_, th_, psi_, h_ = XS[0], XS[1], XS[2], XS[6], XS[7], XS[8], XS[11]
    phi0, th0, psi0, h0_ = X0[6], X0[7], X0[8], X0[11]
    wn_, we_, wd_, gu_, gv_, gw_ = W[0], W[1], W[2], W[3], W[4], W[5]
    bsphi, bcphi, bsth, bcth, bspsi, bcpsi = base[0], base[1], base[2], base[3], base[4], base[5]
    balpha, bua, bwa, bsb, bcb, bbeta, bp, bt = (base[B_ALPHA], base[B_UA], base[B_WA], base[B_SB], base[B_CB],
                                                 base[B_BETA], base[B_P], base[B_T])  # fmt: skip
    const_, rho0_ = KT[DENSITY_CONSTANT], KT[RHO0]
    o_sphi, o_cphi, o_sth, o_cth, o_spsi, o_cpsi = S[0], S[1], S[2], S[3], S[4], S[5]
    o_ua, o_wa, o_vsq, o_itas, o_alpha, o_beta, o_rho, o_ok = S[6], S[7], S[8], S[9], S[10], S[11], S[12], S[13]
    o_tas = S[S_TAS]
    c1, c2, c3, c4 = _BINOMIAL
    for i in range(lo, hi):
        d_phi, d_th, d_psi = phi_[i] - phi0[i], th_[i] - th0[i], psi_[i] - psi0[i]
        sphi, cphi = _shift_series(bsphi[i], bcphi[i], d_phi)
        sth, cth = _shift_series(bsth[i], bcth[i], d_th)
        spsi, cpsi = _shift_series(bspsi[i], bcpsi[i], d_psi)
        rot = _rotation(sphi, cphi, sth, cth, spsi, cpsi)
        ua, va, wa = _air_velocity(u_[i], v_[i], w_[i], rot, wn_[i], we_[i], wd_[i], gu_[i], gv_[i], gw_[i])
        va_sq = ua * ua + va * va + wa * wa
        tas = math.sqrt(va_sq)
        inv_tas = 1.0 / tas
        ua0, wa0 = bua[i], bwa[i]  # alpha - alpha0 = atan(t)
        den = ua0 * ua + wa0 * wa
        t = (ua0 * wa - wa0 * ua) / den
        t2 = t * t
        alpha = balpha[i] + t * (1.0 - t2 * (1.0 / 3.0 - t2 * (0.2 - t2 * (1.0 / 7.0 - t2 * (1.0 / 9.0)))))
        sb = min(max(va * inv_tas, -1.0), 1.0)  # beta - beta0 = asin(d)
        d = sb * bcb[i] - bsb[i] * math.sqrt(1.0 - sb * sb)
        d2 = d * d
        beta = bbeta[i] + d * (1.0 + d2 * (1.0 / 6.0 + d2 * (3.0 / 40.0 + d2 * (5.0 / 112.0 + d2 * (35.0 / 1152.0)))))
        h = h_[i]
        e = _LAPSE * (h - h0_[i]) / bt[i]  # T(h) / T(h0) - 1
        pressure = bp[i] * (1.0 + e * (c1 + e * (c2 + e * (c3 + e * c4))))
        rho_isa = _RHO0 * (pressure * _INV_P0) * (_T0 / (_T0 + _LAPSE * h))
        constant = const_[i] != 0.0
        rho_c = rho0_[i]  # loaded either way: a select, not a branch, so that the loop vectorises
        rho = rho_c if constant else rho_isa
        ok_isa = constant | ((abs(e) <= _SMALL_TEMP) & (h < _H_TROP) & (h0_[i] < _H_TROP))
        ok = ((abs(d_phi) <= _SMALL_STEP) & (abs(d_th) <= _SMALL_STEP) & (abs(d_psi) <= _SMALL_STEP)
              & (abs(t) <= _SMALL_AIR) & (den > 0.0) & (ua0 > 0.0) & (abs(d) <= _SMALL_AIR) & ok_isa)
        o_sphi[i], o_cphi[i], o_sth[i], o_cth[i], o_spsi[i], o_cpsi[i] = sphi, cphi, sth, cth, spsi, cpsi
        o_ua[i], o_wa[i], o_vsq[i], o_itas[i], o_tas[i] = ua, wa, va_sq, inv_tas, tas
        o_alpha[i], o_beta[i], o_rho[i] = alpha, beta, rho
        o_ok[i] = 1.0 if ok else 0.0
    _stage_dynamics(lo, hi, XS, W, CT, KT, S, XD)


@jit
def _stage_dynamics(lo, hi, XS, W, CT, KT, S, XD):
    """The second loop of :func:`_stage`: :func:`_dynamics` from the stage's air data in ``S``; the load
    factors into ``S`` too."""
    u_, v_, w_, p_, q_, r_, e1_, e2_ = XS[0], XS[1], XS[2], XS[3], XS[4], XS[5], XS[12], XS[13]
    pr_, qr_, rr_ = W[6], W[7], W[8]
    c0, c1, c2, c3, c4, c5, c6, c7 = CT[0], CT[1], CT[2], CT[3], CT[4], CT[5], CT[6], CT[7]
    sphi_, cphi_, sth_, cth_, spsi_, cpsi_ = S[0], S[1], S[2], S[3], S[4], S[5]
    ua_, wa_, vsq_, itas_, alpha_, beta_, rho_ = S[6], S[7], S[8], S[9], S[10], S[11], S[12]
    nx_, ny_, nz_, inv_mg_ = S[S_NX], S[S_NY], S[S_NZ], KT[INV_WEIGHT]
    d0, d1, d2, d3, d4, d5, d6 = XD[0], XD[1], XD[2], XD[3], XD[4], XD[5], XD[6]
    d7, d8, d9, d10, d11, d12, d13 = XD[7], XD[8], XD[9], XD[10], XD[11], XD[12], XD[13]
    KF = KT.T
    for i in range(lo, hi):
        sphi, cphi, sth, cth = sphi_[i], cphi_[i], sth_[i], cth_[i]
        rot = _rotation(sphi, cphi, sth, cth, spsi_[i], cpsi_[i])
        p, q, r = p_[i], q_[i], r_[i]
        d = _dynamics(KF, i, (u_[i], v_[i], w_[i], p, q, r, e1_[i], e2_[i], sphi, cphi, sth, cth), rot,
                      (ua_[i], wa_[i], p - pr_[i], q - qr_[i], r - rr_[i], vsq_[i], itas_[i], alpha_[i], beta_[i],
                       rho_[i]), (c0[i], c1[i], c2[i], c3[i], c4[i], c5[i], c6[i], c7[i]))
        d0[i], d1[i], d2[i], d3[i], d4[i], d5[i], d6[i] = d[0], d[1], d[2], d[3], d[4], d[5], d[6]
        d7[i], d8[i], d9[i], d10[i], d11[i], d12[i], d13[i] = d[7], d[8], d[9], d[10], d[11], d[12], d[13]
        inv_mg = inv_mg_[i]
        nx_[i], ny_[i], nz_[i] = d[14] * inv_mg, d[15] * inv_mg, d[16] * inv_mg


@jit
def _stage_fallback(n, XS, W, CT, K, S, XD):
    """The runs of a stage that :func:`_stage` marked: :func:`_evaluate`, one run at a time. (Its callers pass
    no constant, which numba would compile a version of its own for: :func:`compile_aside` compiles it.)"""
    shared = K.shape[0] == 1
    xs, ctl, wind, gust, rates = np.empty(14), np.empty(8), np.empty(3), np.empty(3), np.empty(3)
    trig, aux, xdot = np.empty(6), np.empty(N_AUX), np.empty(14)
    ok = S[S_OK]
    for i in range(n):
        if ok[i] != 0.0:
            continue
        for j in range(14):
            xs[j] = XS[j, i]
        for j in range(8):
            ctl[j] = CT[j, i]
        for j in range(3):
            wind[j], gust[j], rates[j] = W[j, i], W[3 + j, i], W[6 + j, i]
        _attitude(xs, trig)
        _evaluate(xs, ctl, wind, gust, rates, K, 0 if shared else i, xdot, aux, trig)
        for j in range(14):
            XD[j, i] = xdot[j]
        S[S_ALPHA, i], S[S_BETA, i], S[S_TAS, i], S[S_RHO, i] = aux[0], aux[1], aux[2], aux[3]
        S[S_NX, i], S[S_NY, i], S[S_NZ, i] = aux[4], aux[5], aux[6]


@jit
def _base(n, X0, W, KT, B, ok_):
    """The step's values the stages start from (``B``, :data:`N_BASE` rows) at the state ``X0`` and winds ``W``
    (rows, the run index innermost), by :mod:`.elementary`'s functions in a loop that vectorises; ``ok_`` 0.0
    for a run outside their domains (:func:`_base_one` evaluates it again)."""
    u_, v_, w_, phi_, th_, psi_, h_ = X0[0], X0[1], X0[2], X0[6], X0[7], X0[8], X0[11]
    const_, o_p, o_t = KT[DENSITY_CONSTANT], B[B_P], B[B_T]
    wn_, we_, wd_, gu_, gv_, gw_ = W[0], W[1], W[2], W[3], W[4], W[5]
    o_sphi, o_cphi, o_sth, o_cth, o_spsi, o_cpsi = B[0], B[1], B[2], B[3], B[4], B[5]
    o_alpha, o_ua, o_wa, o_sb, o_cb, o_beta = B[B_ALPHA], B[B_UA], B[B_WA], B[B_SB], B[B_CB], B[B_BETA]
    for i in range(n):
        phi, th, psi = phi_[i], th_[i], psi_[i]
        sphi, cphi = _el.sincos(phi)
        sth, cth = _el.sincos(th)
        spsi, cpsi = _el.sincos(psi)
        rot = _rotation(sphi, cphi, sth, cth, spsi, cpsi)
        ua, va, wa = _air_velocity(u_[i], v_[i], w_[i], rot, wn_[i], we_[i], wd_[i], gu_[i], gv_[i], gw_[i])
        inv_tas = 1.0 / math.sqrt(ua * ua + va * va + wa * wa)
        s_beta = min(max(va * inv_tas, -1.0), 1.0)
        o_sphi[i], o_cphi[i], o_sth[i], o_cth[i], o_spsi[i], o_cpsi[i] = sphi, cphi, sth, cth, spsi, cpsi
        o_alpha[i] = _el.atan2_fast(wa, ua)
        o_ua[i], o_wa[i] = ua, wa
        o_sb[i], o_cb[i], o_beta[i] = s_beta, math.sqrt(1.0 - s_beta * s_beta), _el.asin_small(s_beta)
        h = h_[i]
        o_p[i] = math.nan if const_[i] != 0.0 else _tropo_pressure(h)
        o_t[i] = _temperature(h)
        ok = (_el.sin_cos_ok(phi) & _el.sin_cos_ok(th) & _el.sin_cos_ok(psi) & _el.atan2_ok(wa, ua)
              & _el.asin_ok(s_beta))
        ok_[i] = 1.0 if ok else 0.0
    for i in range(n):  # above the tropopause, the stratosphere's law: a loop of its own, which the one above
        # would otherwise compute for every run (a select evaluates both sides)
        if h_[i] >= _H_TROP and const_[i] == 0.0:
            o_p[i] = _strato_pressure(h_[i])


@jit(inline=True)
def _base_one(i, X0, W, B):
    """:func:`_base` of run ``i`` with :mod:`.elementary`'s functions that take the library outside their
    domains (the values :func:`_evaluate` computes)."""
    trig = _el.sin_cos(X0[6, i]) + _el.sin_cos(X0[7, i]) + _el.sin_cos(X0[8, i])
    rot = _rotation(trig[0], trig[1], trig[2], trig[3], trig[4], trig[5])
    ua, va, wa = _air_velocity(X0[0, i], X0[1, i], X0[2, i], rot, W[0, i], W[1, i], W[2, i], W[3, i], W[4, i],
                               W[5, i])
    inv_tas = 1.0 / math.sqrt(ua * ua + va * va + wa * wa)
    s_beta = min(max(va * inv_tas, -1.0), 1.0)
    for j in range(6):
        B[j, i] = trig[j]
    B[B_ALPHA, i] = _el.atan2(wa, ua)
    B[B_UA, i], B[B_WA, i] = ua, wa
    B[B_SB, i], B[B_CB, i], B[B_BETA, i] = s_beta, math.sqrt(1.0 - s_beta * s_beta), _el.asin(s_beta)


@jit(inline=True)
def _prepare(n, x, wind, gust, rates, K, KT, work):
    """A step's evaluation at its state ``x`` (n, 14) with winds (n, 3) and the controls in ``work``'s rows
    (:data:`N_WORK`, m): the state and winds transposed into ``work``, the values the stages start from there
    (``base``), and the derivative (RCAM's first RK4 stage) and air data at ``x``, for :func:`outputs` and
    :func:`_rk4`."""
    X0, W, CT = work[_W_X0:_W_X0 + 14], work[_W_WIND:_W_WIND + 9], work[_W_CTL:_W_CTL + 8]
    S, B, K1 = work[_W_S:_W_S + N_STAGE], work[_W_BASE:_W_BASE + N_BASE], work[_W_K1:_W_K1 + 14]
    for i in range(n):
        for j in range(14):
            X0[j, i] = x[i, j]
        for j in range(3):
            W[j, i], W[3 + j, i], W[6 + j, i] = wind[i, j], gust[i, j], rates[i, j]
    ok = S[S_OK]  # scratch here; the stage below writes its own flags
    _base(n, X0, W, KT, B, ok)
    for i in range(n):  # the runs outside the fast functions' domains
        if ok[i] == 0.0:
            _base_one(i, X0, W, B)
    _stage(0, n, X0, X0, W, CT, KT, B, S, K1)
    _stage_fallback(n, X0, W, CT, K, S, K1)


@jit(inline=True)
def _rk4(n, K, KT, h, x_next, work):
    """One classic RK4 step of RCAM with the inputs held, from the step :func:`_prepare` left in ``work``:
    ``x_next`` (n, 14) = ``x + h/6 (k1 + 2 (k2 + k3) + k4)``, the stages by :func:`_stage`."""
    X0, XS = work[_W_X0:_W_X0 + 14], work[_W_XS:_W_XS + 14]
    K1, K2, K3, K4 = (work[_W_K1:_W_K1 + 14], work[_W_K2:_W_K2 + 14], work[_W_K3:_W_K3 + 14],
                      work[_W_K4:_W_K4 + 14])  # fmt: skip
    W, CT, S = work[_W_WIND:_W_WIND + 9], work[_W_CTL:_W_CTL + 8], work[_W_S:_W_S + N_STAGE]
    B = work[_W_BASE:_W_BASE + N_BASE]
    half = 0.5 * h
    for dk, step, kout in ((K1, half, K2), (K2, half, K3), (K3, h, K4)):
        for j in range(14):
            xs, x0, dj = XS[j], X0[j], dk[j]
            for i in range(n):
                xs[i] = x0[i] + step * dj[i]
        _stage(0, n, XS, X0, W, CT, KT, B, S, kout)
        _stage_fallback(n, XS, W, CT, K, S, kout)
    sixth = h / 6.0
    for i in range(n):
        for j in range(14):
            x_next[i, j] = X0[j, i] + sixth * (K1[j, i] + 2.0 * (K2[j, i] + K3[j, i]) + K4[j, i])


@jit
def step(n, x, wind, gust, rates, K, KT, work, start, advance, h, x_next):
    """The step in the work array: with ``start``, its evaluation at ``x`` (:func:`_prepare`, what the output
    call needs); with ``advance``, the RK4 step from there into ``x_next`` (:func:`_rk4`).

    One entry point for both, because LLVM optimises the stages' code (some 10 s for a cold cache) once for
    each function that calls it, with the callee's code copied into the caller's module."""
    if start:
        _prepare(n, x, wind, gust, rates, K, KT, work)
    if advance:
        _rk4(n, K, KT, h, x_next, work)


# -- the block's side -------------------------------------------------------------------------------------------

_CONTROL_PORTS = ("ail_li", "ail_lo", "ail_ri", "ail_ro", "elevator", "rudder", "throttle1", "throttle2")
_STATE_PORTS = ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "north", "east", "altitude", "eng1", "eng2")
#: the rows of :func:`outputs`, in order
_OUTPUT_ROWS = _STATE_PORTS + AIR_DATA_ROWS


class RcamKernel:
    """What :class:`fes.aircraft.rcam.RcamBlock` calls on the compiled path: outputs, derivative, RK4 step.

    The output call of a major step evaluates the model at ``x_k`` anyway (:func:`_prepare`); what it leaves in
    the work array (the derivative, the base values the stages start from, the transposed inputs) serves
    the RK4 step of the same step when that step sees the same time, state buffer and input arrays (the engine
    never writes into an array it handed out).
    """

    def __init__(self, constants, n_runs: int):
        self.n = n_runs
        self.K = pack(constants, n_runs)
        m = row_length(n_runs)
        self.KT = np.zeros((N_CONST, m))  # a column per run
        self.KT[:, :n_runs] = np.broadcast_to(self.K, (n_runs, N_CONST)).T
        #: the step's state, winds, controls, base values and stages (:data:`N_WORK`), the run index innermost
        self._work = np.zeros((N_WORK, m))
        #: the work array's control rows, the runs' part (views made once: the work array lives as long)
        self._controls = [row[:n_runs] for row in self._work[_W_CTL:_W_CTL + 8]]
        self._zeros3 = np.zeros((n_runs, 3))
        self._no_state = np.zeros((0, 14))  # what :func:`step` does not read or write, of the same types
        self._memo = None
        self.select(None)

    def select(self, ports) -> None:
        """Give only the output ports in ``ports`` (names of :data:`_STATE_PORTS` and :data:`AIR_DATA_ROWS`;
        others are ignored), or all of them for None. The kernel computes the Mach number and calibrated
        airspeed only where one of them is given, and the flight path angle, track and ground speed likewise
        (some 20 ns a run each); the other rows always (a few ns)."""
        #: which of the output rows to give (the dictionary built by itertools.compress, in C)
        self._given = [ports is None or name in ports for name in _OUTPUT_ROWS]
        given = self.given
        self._speeds = bool(given & {"cas", "mach"})
        self._path = bool(given & {"gamma", "track", "ground_speed"})

    @property
    def given(self) -> set[str]:
        """The output ports :meth:`outputs` gives (:meth:`select`)."""
        return set(itertools.compress(_OUTPUT_ROWS, self._given))

    def _winds(self, u):
        winds = []
        for name in ("wind", "gust", "gust_rates"):
            w = u.get(name)
            winds.append(self._zeros3 if w is None else np.ascontiguousarray(w, dtype=float))
        return winds

    def _step(self, x, u, h: float = 0.0, x_next=None) -> None:
        """The step at ``x``, inputs ``u`` into the work array (:func:`_prepare`), and with ``x_next`` the RK4
        step into it; without ``x`` (None) the RK4 step alone."""
        start, advance = x is not None, x_next is not None
        if start:
            for row, name in zip(self._controls, _CONTROL_PORTS):
                row[...] = u[name]
            wind, gust, rates = self._winds(u)
            x = np.ascontiguousarray(x, dtype=float)
        else:
            x, wind, gust, rates = self._no_state, self._zeros3, self._zeros3, self._zeros3
        step(self.n, x, wind, gust, rates, self.K, self.KT, self._work, start, advance, float(h),
             x_next if advance else self._no_state)

    def _prepared(self, t, x, u) -> bool:
        """Whether the work array holds the step at ``t``, ``x``, ``u`` (the output call's): the same time, the
        same input arrays, and ``x`` the same array or a view of the same memory (the engine never writes into
        a state or a signal; the object test first, since ``__array_interface__`` costs microseconds)."""
        memo, self._memo = self._memo, None
        if memo is None or memo[0] != t:
            return False
        kept_x, kept_u = memo[1], memo[2]
        if len(kept_u) != len(u) or not all(map(operator.is_, kept_u, u.values())):
            return False
        if x is kept_x:
            return True
        a, b = x.__array_interface__, kept_x.__array_interface__
        return all(a[k] == b[k] for k in ("data", "shape", "strides", "typestr"))

    def outputs(self, t, x, u) -> dict:
        self._step(x, u)
        # rows of row_length: the kernel writes a run's 25 outputs down a column, and rows a multiple of 4 KiB
        # apart (512 or 2,048 runs) would share cache sets (the outputs took 90 ns a run instead of 40)
        out = np.empty((25, self._work.shape[1]))
        outputs(self.n, out, self._work, self._speeds, self._path)
        # the step's time, inputs and state, for the RK4 step's call (kept alive: no other array can take
        # their place at the same address meanwhile)
        self._memo = (t, x, tuple(u.values()))
        n = self.n
        return dict(itertools.compress(zip(_OUTPUT_ROWS, out[:, :n]), self._given))

    def derivative(self, x, u) -> np.ndarray:
        n = self.n
        controls = np.empty((n, 8))
        for j, name in enumerate(_CONTROL_PORTS):
            controls[:, j] = u[name]
        wind, gust, rates = self._winds(u)
        xdot = np.empty((n, 14))
        evaluate(np.ascontiguousarray(x, dtype=float), controls, wind, gust, rates, self.K, xdot,
                 np.empty((n, N_AUX)))
        return xdot

    def rk4_step(self, t, h, x, u) -> np.ndarray:
        x_next = np.empty((self.n, 14))
        # the output call's evaluation of this very step, else this step's own
        self._step(None if self._prepared(t, x, u) else x, u, h, x_next)
        return x_next


def compile_aside() -> None:
    """Compile (or load from the cache) the kernels that :func:`step` calls last and :func:`outputs`, on small
    arrays of the types :class:`RcamKernel` passes, so that a process compiling :func:`step` meanwhile finds
    them in the cache when it gets to them (some 12 of its 45 s for a cold cache; :mod:`fes.campaign.warmup`)."""
    from ..aircraft.rcam import RcamConstants

    k = RcamKernel(RcamConstants(), 2)
    work = k._work
    S = work[_W_S:_W_S + N_STAGE]
    S[S_OK] = 1.0  # no run to evaluate again: the call compiles and returns
    _stage_fallback(k.n, work[_W_XS:_W_XS + 14], work[_W_WIND:_W_WIND + 9], work[_W_CTL:_W_CTL + 8], k.K, S,
                    work[_W_K2:_W_K2 + 14])
    outputs(k.n, np.empty((25, work.shape[1])), work, k._speeds, k._path)
