"""RCAM compiled: the equations of :func:`fes.aircraft.rcam.evaluate` as a loop over runs, and a fused RK4 step.

Every expression below follows :func:`fes.aircraft.rcam.evaluate` term by term and in the same order of
operations, except that a division by a per-run constant (mass, weight, chord, engine time constant, ...) or
by a value used several times (the airspeed, cos(theta)) is a multiplication by its reciprocal (a division
costs some ten multiplications): the two differ by a few ulp, where numpy's and the C library's ``sin``,
``arctan2``, ``power`` round differently and at those reciprocals (``tests/test_perf_kernels.py`` holds them
to 1e-12 relative per evaluation). Change both together.

Constants travel as one table ``K`` of shape (R, N_CONST): R = 1 where every run shares the aircraft, else one
row per run (:func:`pack`). Inputs are contiguous float64 arrays with the run index first.
"""

from __future__ import annotations

import math

import numpy as np

from ..aircraft import atmosphere as _atm
from . import jit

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
def _pressure(h):
    if h < _H_TROP:
        return _P0 * ((_T0 + _LAPSE * min(h, _H_TROP)) * _INV_T0) ** _EXPONENT
    return _P_TROP * math.exp(-_G0 * (h - _H_TROP) * _INV_STRAT)


# -- the model at one instant -------------------------------------------------------------------------------------


#: the largest angle step (rad) over which :func:`_shifted` uses its series: 0.02 rad, 2 rad/s over RK4's
#: full step of 0.01 s; the series' first omitted terms are then below 1e-18 of the result
_SMALL_STEP = 0.02


@jit(inline=True)
def _shifted(s, c, base, angle):
    """``sin(angle), cos(angle)`` from ``s, c`` = ``sin(base), cos(base)``, for the RK4 stages, whose Euler angles
    differ from the step's by a small ``d``: the angle-sum identities with the series of ``sin d``, ``cos d``
    to their 7th and 6th powers (the library's functions where ``d`` is not small). Agrees with the library
    to a few ulp, for a quarter of the cost."""
    d = angle - base
    if abs(d) > _SMALL_STEP:
        return math.sin(angle), math.cos(angle)
    d2 = d * d
    sd = d * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 * (1.0 / 5040.0))))
    cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0)))
    return s * cd + c * sd, c * cd - s * sd


@jit(inline=True)
def _attitude(x, trig):
    """``trig`` (6,) = sin and cos of phi, theta, psi of state ``x``."""
    trig[0], trig[1] = math.sin(x[6]), math.cos(x[6])
    trig[2], trig[3] = math.sin(x[7]), math.cos(x[7])
    trig[4], trig[5] = math.sin(x[8]), math.cos(x[8])


@jit(inline=True)
def _attitude_near(x, base, trig0, trig):
    """``trig`` (6,) of state ``x`` from ``trig0``, those of the nearby state ``base`` (:func:`_shifted`)."""
    trig[0], trig[1] = _shifted(trig0[0], trig0[1], base[6], x[6])
    trig[2], trig[3] = _shifted(trig0[2], trig0[3], base[7], x[7])
    trig[4], trig[5] = _shifted(trig0[4], trig0[5], base[8], x[8])


@jit(inline=True)
def _evaluate(x, ctl, wind, gust, rates, k, xdot, aux, trig):
    """RCAM at state ``x`` (14,) and controls ``ctl`` (8,) of one run: ``xdot`` (14,), and ``aux`` (11,) =
    alpha, beta, tas, rho, specific force (3), ground velocity north-east-down (3), static pressure (Pa,
    ISA; NaN with the constant density). ``trig`` (6,) holds sin and cos of the Euler angles of ``x``."""
    u, v, w = x[0], x[1], x[2]
    p, q, r = x[3], x[4], x[5]
    h = x[11]

    sphi, cphi = trig[0], trig[1]
    sth, cth = trig[2], trig[3]
    spsi, cpsi = trig[4], trig[5]
    r00, r01, r02 = cth * cpsi, cth * spsi, -sth
    r10, r11, r12 = sphi * sth * cpsi - cphi * spsi, sphi * sth * spsi + cphi * cpsi, sphi * cth
    r20, r21, r22 = cphi * sth * cpsi + sphi * spsi, cphi * sth * spsi - sphi * cpsi, cphi * cth

    wn, we, wd = wind[0], wind[1], wind[2]
    ua = u - (r00 * wn + r01 * we + r02 * wd)
    va = v - (r10 * wn + r11 * we + r12 * wd)
    wa = w - (r20 * wn + r21 * we + r22 * wd)
    ua, va, wa = ua - gust[0], va - gust[1], wa - gust[2]
    pa, qa, ra = p - rates[0], q - rates[1], r - rates[2]

    va_sq = ua * ua + va * va + wa * wa
    tas = math.sqrt(va_sq)
    alpha = math.atan2(wa, ua)
    inv_tas = 1.0 / tas
    beta = math.asin(min(max(va * inv_tas, -1.0), 1.0))
    if k[DENSITY_CONSTANT] != 0.0:
        rho, pressure = k[RHO0], math.nan
    else:
        pressure = _pressure(h)
        rho = _RHO0 * (pressure * _INV_P0) * (_T0 / _temperature(h))
    qbar = 0.5 * rho * va_sq

    side0, side1, side2, side3 = -1.0, -1.0, 1.0, 1.0
    pn0, pn1, pn2, pn3 = ctl[0], ctl[1], ctl[2], ctl[3]
    d_t = ctl[4]
    d_r = ctl[5]
    w0, w1, w2, w3 = k[SHARE], k[SHARE + 1], k[SHARE + 2], k[SHARE + 3]
    d_a = w0 * side0 * pn0 + w1 * side1 * pn1 + w2 * side2 * pn2 + w3 * side3 * pn3

    cbar, s_w, l_t = k[CBAR], k[S_W], k[L_T]
    inv_uw = 1.0 / math.sqrt(ua * ua + wa * wa)
    sa, ca = wa * inv_uw, ua * inv_uw

    if alpha <= k[ALPHA_SW]:
        cl_wb = k[LIFT_SLOPE] * (alpha - k[ALPHA_L0])
    else:
        cl_wb = ((k[POST] * alpha + k[POST + 1]) * alpha + k[POST + 2]) * alpha + k[POST + 3]
    eps = k[DOWNWASH] * (alpha - k[ALPHA_L0])
    alpha_t = alpha - eps + d_t + k[TAIL_RATE] * qa * l_t * inv_tas
    cl = cl_wb + k[TAIL_LIFT] * alpha_t

    cd0_, cd1_ = k[PDRAG] * abs(pn0), k[PDRAG + 1] * abs(pn1)
    cd2_, cd3_ = k[PDRAG + 2] * abs(pn2), k[PDRAG + 3] * abs(pn3)
    cda = k[CD_ALPHA] * alpha + k[CD_OFFSET]
    cd = k[CD0] + k[CD_K] * (cda * cda) + (cd0_ + cd1_ + cd2_ + cd3_)
    cy = k[CY_BETA] * beta + k[CY_RUDDER] * d_r

    fs_x, fs_y, fs_z = -cd * qbar * s_w, cy * qbar * s_w, -cl * qbar * s_w
    fa_x = ca * fs_x - sa * fs_z
    fa_y = fs_y
    fa_z = sa * fs_x + ca * fs_z

    kk = cbar * inv_tas
    cl_roll = (k[CL_BETA] * beta + kk * (k[DX] * pa + k[DX + 1] * qa + k[DX + 2] * ra)
               + k[DU] * d_a + k[DU + 1] * d_t + k[DU + 2] * d_r)
    cm = (k[CM0] + k[CM_ALPHA] * (alpha - eps) + kk * (k[DX + 3] * pa + k[DX + 4] * qa + k[DX + 5] * ra)
          + k[DU + 3] * d_a + k[DU + 4] * d_t + k[DU + 5] * d_r)
    cn = (k[CN_BETA] * (1.0 - alpha * k[INV_CNBA]) * beta
          + kk * (k[DX + 6] * pa + k[DX + 7] * qa + k[DX + 8] * ra)
          + k[DU + 6] * d_a + k[DU + 7] * d_t + k[DU + 8] * d_r)
    du00 = k[DU]
    pcl0, pcl1 = du00 * w0 * side0 * pn0, du00 * w1 * side1 * pn1
    pcl2, pcl3 = du00 * w2 * side2 * pn2, du00 * w3 * side3 * pn3
    drag_arm = (cd0_ * k[STATION] + cd1_ * k[STATION + 1] + cd2_ * k[STATION + 2] + cd3_ * k[STATION + 3]) * k[INV_CBAR]
    cn = cn + (k[YAW] * pcl0 + k[YAW + 1] * pcl1 + k[YAW + 2] * pcl2 + k[YAW + 3] * pcl3) + ca * drag_arm
    cl_roll = cl_roll - sa * drag_arm

    qsc = qbar * s_w * cbar
    cg0, cg1, cg2 = k[CG], k[CG + 1], k[CG + 2]
    dxc, dyc, dzc = cg0 - k[AC], cg1 - k[AC + 1], cg2 - k[AC + 2]
    m_x = cl_roll * qsc + (fa_y * dzc - fa_z * dyc)
    m_y = cm * qsc + (fa_z * dxc - fa_x * dzc)
    m_z = cn * qsc + (fa_x * dyc - fa_y * dxc)

    mass, g = k[MASS], k[G]
    thrust1 = x[12] * mass * g
    thrust2 = x[13] * mass * g
    arm1_y, arm1_z = k[ENG + 1] - cg1, cg2 - k[ENG + 2]
    arm2_y, arm2_z = k[ENG + 4] - cg1, cg2 - k[ENG + 5]
    m_y = m_y + arm1_z * thrust1 + arm2_z * thrust2
    m_z = m_z - arm1_y * thrust1 - arm2_y * thrust2

    f_x = fa_x + thrust1 + thrust2
    f_y = fa_y
    f_z = fa_z

    inv_mass = k[INV_MASS]
    xdot[0] = f_x * inv_mass - g * sth - (q * w - r * v)
    xdot[1] = f_y * inv_mass + g * cth * sphi - (r * u - p * w)
    xdot[2] = f_z * inv_mass + g * cth * cphi - (p * v - q * u)

    i_p = k[INERTIA] * p + k[INERTIA + 1] * q + k[INERTIA + 2] * r
    i_q = k[INERTIA + 3] * p + k[INERTIA + 4] * q + k[INERTIA + 5] * r
    i_r = k[INERTIA + 6] * p + k[INERTIA + 7] * q + k[INERTIA + 8] * r
    t_x = m_x - (q * i_r - r * i_q)
    t_y = m_y - (r * i_p - p * i_r)
    t_z = m_z - (p * i_q - q * i_p)
    xdot[3] = k[INV] * t_x + k[INV + 1] * t_y + k[INV + 2] * t_z
    xdot[4] = k[INV + 3] * t_x + k[INV + 4] * t_y + k[INV + 5] * t_z
    xdot[5] = k[INV + 6] * t_x + k[INV + 7] * t_y + k[INV + 8] * t_z

    inv_cth = 1.0 / cth
    xdot[6] = p + (q * sphi + r * cphi) * sth * inv_cth
    xdot[7] = q * cphi - r * sphi
    xdot[8] = (q * sphi + r * cphi) * inv_cth

    v_n = r00 * u + r10 * v + r20 * w
    v_e = r01 * u + r11 * v + r21 * w
    v_d = r02 * u + r12 * v + r22 * w
    xdot[9] = v_n
    xdot[10] = v_e
    xdot[11] = -v_d

    inv_tau = k[INV_TAU_E]
    xdot[12] = (ctl[6] - x[12]) * inv_tau
    xdot[13] = (ctl[7] - x[13]) * inv_tau

    aux[0] = alpha
    aux[1] = beta
    aux[2] = tas
    aux[3] = rho
    inv_mg = k[INV_WEIGHT]
    aux[4] = f_x * inv_mg
    aux[5] = f_y * inv_mg
    aux[6] = f_z * inv_mg
    aux[7] = v_n
    aux[8] = v_e
    aux[9] = v_d
    aux[10] = pressure


@jit
def evaluate(x, controls, wind, gust, rates, K, xdot, aux):
    """:func:`_evaluate` for every run: ``x`` (n, 14), ``controls`` (n, 8), winds (n, 3), ``K`` (R, N_CONST);
    writes ``xdot`` (n, 14) and ``aux`` (n, 11)."""
    shared = K.shape[0] == 1
    trig = np.empty(6)
    for i in range(x.shape[0]):
        _attitude(x[i], trig)
        _evaluate(x[i], controls[i], wind[i], gust[i], rates[i], K[0] if shared else K[i], xdot[i], aux[i], trig)


#: rows of :func:`outputs`' result after the 14 states
AIR_DATA_ROWS = ("alpha", "beta", "tas", "cas", "mach", "nx", "ny", "nz", "gamma", "track", "ground_speed")
_CAS, _MACH, _GAMMA_ROW, _TRACK, _GROUND_SPEED = (14 + AIR_DATA_ROWS.index(n) for n in
                                                  ("cas", "mach", "gamma", "track", "ground_speed"))


@jit
def outputs(x, controls, wind, gust, rates, K, rows, out, xdot, trig):
    """RCAM's outputs as :func:`fes.aircraft.rcam.outputs_of`: ``out`` (25, n) = the 14 states, then
    :data:`AIR_DATA_ROWS`, the rows where ``rows`` (25,) is true (the others are left as they are: the air data
    and flight path cost some ten library calls, for signals a scenario may not read); ``xdot`` (n, 14) the
    derivative at ``x`` (RK4's first stage) and ``trig`` (n, 6) sin and cos of its Euler angles."""
    shared = K.shape[0] == 1
    aux = np.empty(11)
    want_cas, want_mach = rows[_CAS], rows[_MACH]
    want_path = rows[_GAMMA_ROW] or rows[_TRACK] or rows[_GROUND_SPEED]
    for i in range(x.shape[0]):
        xi = x[i]
        _attitude(xi, trig[i])
        _evaluate(xi, controls[i], wind[i], gust[i], rates[i], K[0] if shared else K[i], xdot[i], aux, trig[i])
        for j in range(14):
            out[j, i] = xi[j]
        h = xi[11]
        tas = aux[2]
        out[14, i] = aux[0]
        out[15, i] = aux[1]
        out[16, i] = tas
        if want_cas or want_mach:
            temp = _temperature(h)
            a = math.sqrt(_GAMMA * _R_AIR * temp)
            m = tas / a
            if want_cas:
                pressure = _pressure(h) if math.isnan(aux[10]) else aux[10]  # NaN: constant density
                qc = pressure * math.expm1(_K_QC * math.log1p(_HALF_GM1 * (m * m)))
                out[17, i] = _A0 * math.sqrt(_TWO_GM1 * math.expm1(_K_CAS * math.log1p(qc / _P0)))
            out[18, i] = tas / a
        out[19, i] = aux[4]
        out[20, i] = aux[5]
        out[21, i] = -aux[6]
        if want_path:
            vn, ve, vd = aux[7], aux[8], aux[9]
            horizontal = math.hypot(vn, ve)
            out[22, i] = math.atan2(-vd, horizontal)
            out[23, i] = math.atan2(ve, vn)
            out[24, i] = math.sqrt(horizontal * horizontal + vd * vd)


@jit
def rk4_step(x, controls, wind, gust, rates, K, h, k1, trig, have_k1, x_next):
    """One classic RK4 step of RCAM with the inputs held, as the engine's RK4 computes it element by element:
    ``x_next = x + h/6 (k1 + 2 (k2 + k3) + k4)``. ``k1`` (n, 14) is the derivative at ``x`` and ``trig``
    (n, 6) the sin and cos of its Euler angles where ``have_k1`` (from :func:`outputs`), else scratch it
    computes. The stages take their attitude's sin and cos from ``trig`` (:func:`_shifted`)."""
    shared = K.shape[0] == 1
    n = x.shape[0]
    aux = np.empty(11)
    xs = np.empty(14)
    k2 = np.empty(14)
    k3 = np.empty(14)
    k4 = np.empty(14)
    ts = np.empty(6)
    half = 0.5 * h
    sixth = h / 6.0
    for i in range(n):
        xi, ci, wi, gi, ri = x[i], controls[i], wind[i], gust[i], rates[i]
        ki = K[0] if shared else K[i]
        d1, t0 = k1[i], trig[i]
        if not have_k1:
            _attitude(xi, t0)
            _evaluate(xi, ci, wi, gi, ri, ki, d1, aux, t0)
        for j in range(14):
            xs[j] = xi[j] + half * d1[j]
        _attitude_near(xs, xi, t0, ts)
        _evaluate(xs, ci, wi, gi, ri, ki, k2, aux, ts)
        for j in range(14):
            xs[j] = xi[j] + half * k2[j]
        _attitude_near(xs, xi, t0, ts)
        _evaluate(xs, ci, wi, gi, ri, ki, k3, aux, ts)
        for j in range(14):
            xs[j] = xi[j] + h * k3[j]
        _attitude_near(xs, xi, t0, ts)
        _evaluate(xs, ci, wi, gi, ri, ki, k4, aux, ts)
        xn = x_next[i]
        for j in range(14):
            xn[j] = xi[j] + sixth * (d1[j] + 2.0 * (k2[j] + k3[j]) + k4[j])


# -- the block's side -------------------------------------------------------------------------------------------

_CONTROL_PORTS = ("ail_li", "ail_lo", "ail_ri", "ail_ro", "elevator", "rudder", "throttle1", "throttle2")
_STATE_PORTS = ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "north", "east", "altitude", "eng1", "eng2")


class RcamKernel:
    """What :class:`fes.aircraft.rcam.RcamBlock` calls on the compiled path: outputs, derivative, RK4 step.

    The output call of a major step evaluates the model at ``x_k`` anyway; its derivative is kept for the
    RK4 step of the same step (the first stage) when that step sees the same time, state buffer and input
    arrays (the engine never writes into an array it handed out).
    """

    def __init__(self, constants, n_runs: int):
        self.n = n_runs
        self.K = pack(constants, n_runs)
        self._zeros3 = np.zeros((n_runs, 3))
        self._memo = None
        self.select(None)

    def select(self, ports) -> None:
        """Compute only the output ports in ``ports`` (names of :data:`_STATE_PORTS` and :data:`AIR_DATA_ROWS`;
        others are ignored), or all of them for None."""
        names = _STATE_PORTS + AIR_DATA_ROWS
        self._rows = np.array([ports is None or name in ports for name in names])
        self._names = [(j, name) for j, name in enumerate(names) if self._rows[j]]

    def _inputs(self, u):
        n = self.n
        controls = np.empty((n, 8))
        for j, name in enumerate(_CONTROL_PORTS):
            controls[:, j] = u[name]
        winds = []
        for name in ("wind", "gust", "gust_rates"):
            w = u.get(name)
            winds.append(self._zeros3 if w is None else np.ascontiguousarray(w, dtype=float))
        return controls, winds

    @staticmethod
    def _key(t, x, u):
        return (t, x.__array_interface__["data"][0], x.shape, x.strides, tuple(id(v) for v in u.values()))

    def outputs(self, t, x, u) -> dict:
        xc = np.ascontiguousarray(x, dtype=float)
        controls, (wind, gust, rates) = self._inputs(u)
        out = np.empty((25, self.n))
        k1 = np.empty((self.n, 14))
        trig = np.empty((self.n, 6))
        outputs(xc, controls, wind, gust, rates, self.K, self._rows, out, k1, trig)
        # keep the inputs alive with the key, so their ids cannot be reused by other arrays meanwhile
        self._memo = (self._key(t, x, u), k1, trig, (controls, wind, gust, rates), tuple(u.values()), x)
        return {name: out[j] for j, name in self._names}

    def derivative(self, x, u) -> np.ndarray:
        xc = np.ascontiguousarray(x, dtype=float)
        controls, (wind, gust, rates) = self._inputs(u)
        xdot = np.empty((self.n, 14))
        evaluate(xc, controls, wind, gust, rates, self.K, xdot, np.empty((self.n, 11)))
        return xdot

    def rk4_step(self, t, h, x, u) -> np.ndarray:
        memo, self._memo = self._memo, None
        have = memo is not None and memo[0] == self._key(t, x, u)
        if have:  # the inputs of the output call, gathered then
            k1, trig, (controls, wind, gust, rates) = memo[1:4]
        else:
            k1, trig = np.empty((self.n, 14)), np.empty((self.n, 6))
            controls, (wind, gust, rates) = self._inputs(u)
        xc = np.ascontiguousarray(x, dtype=float)
        x_next = np.empty((self.n, 14))
        rk4_step(xc, controls, wind, gust, rates, self.K, float(h), k1, trig, have, x_next)
        return x_next
