"""Wind: steady wind, MIL-F-8785C Dryden turbulence and discrete (1 - cosine) gusts, vectorised over runs.

Dryden turbulence (MIL-F-8785C throughout; MIL-HDBK-1797's other factor-2 conventions for the lateral and
vertical scale lengths are not mixed in)

- Scales, altitude h in ft above ground (floored at 10 ft so that h = 0 is defined):
  up to 1000 ft ``L_w = h``, ``L_u = L_v = h / (0.177 + 0.000823 h)^1.2``, ``sigma_w = 0.1 W20``,
  ``sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4`` with the wind at 20 ft W20 = 15 / 30 / 45 kt
  (light / moderate / severe); from 2000 ft ``L = 1750 ft`` and the sigmas of the medium/high-altitude
  table (probability of exceedance 1e-2 / 1e-3 / 1e-5); linear in h between the 1000 ft and 2000 ft values.
- Shaping filters, with ``tau = L / V`` and unit-intensity white noise eta:
  ``u_g = sigma_u sqrt(2 tau_u) / (1 + tau_u s) eta``,
  ``v_g = sigma_v sqrt(tau_v) (1 + sqrt(3) tau_v s) / (1 + tau_v s)^2 eta`` (w likewise), whose
  correlation functions are MIL-F-8785C's ``sigma^2 exp(-x / L)`` and
  ``sigma^2 exp(-x / L) (1 - x / (2 L))`` over the distance x flown.
- Rotational: ``p_g = sigma_p sqrt(2 tau_p) / (1 + tau_p s) eta_p`` with ``sigma_p = 1.9 sigma_w /
  sqrt(L_w b)`` and ``tau_p = 4 b / (pi V)``; the pitch and yaw components follow the spatial gradients
  of w_g and v_g through the lags ``tau_q = 4 b / (pi V)``, ``tau_r = 3 b / (pi V)``.

  Sign convention: FES outputs the rotation of the air mass that the aerodynamics subtract from the body
  rates (``omega_air = omega - gust_rates``): ``(p_g, q_g, r_g) = (dw_g/dy, -dw_g/dx, dv_g/dx)``, which is
  MIL-F-8785C's ``(p_g, -q_g, -r_g)`` (it defines ``q_g = dw_g/dx`` and ``r_g = -dv_g/dx``).
- The components are applied in body axes (as the usual simulation practice at small angles of attack
  and sideslip); V is the true airspeed.

Discretisation: each filter is discretised exactly at the step dt for a white-noise sample
``n / sqrt(dt)`` (n ~ N(0, 1)) held over the step, i.e. over the engine's RK4 stages: the filter states
are advanced in closed form, ``x[k+1] = Phi x[k] + Gamma eta[k]``, with Phi and Gamma recomputed every
step for each run's airspeed and altitude. The filters start in their stationary distribution (the
pitch and yaw lags start at rest relative to their inputs, a transient of about one tau_q).

Discrete gust (MIL-F-8785C): ``v = V_m / 2 (1 - cos(pi x / d_m))`` over the distance x flown since the
onset, per body axis; ``hold`` keeps V_m after x = d_m (the standard's shape), ``pulse`` returns to zero
at x = 2 d_m.
"""

from __future__ import annotations

import numpy as np

from ..blocks._base import compact
from ..graph.block import Block, BlockContext, NoiseBuffer, Params, register_block

FT = 0.3048
KT = 1852.0 / 3600.0
#: wind speed at 20 ft (m/s) for each intensity
W20 = {"none": 0.0, "light": 15.0 * KT, "moderate": 30.0 * KT, "severe": 45.0 * KT}
INTENSITIES = tuple(W20)
#: medium/high-altitude sigma table (MIL-F-8785C), altitude ft and sigma ft/s per intensity
_TABLE_ALTITUDE_FT = np.array([500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0])
_TABLE_SIGMA_FT_S = {
    "none": np.zeros(10),
    "light": np.array([6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0]),
    "moderate": np.array([8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0]),
    "severe": np.array([15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9]),
}
ALTITUDE_FLOOR_FT = 10.0
#: steps per block of the turbulence's white noise where the draws are compiled
_NOISE_BLOCK_COMPILED = 32
_SQRT3 = np.sqrt(3.0)


def dryden_scales(altitude, intensity: str):
    """MIL-F-8785C Dryden intensities and scale lengths at ``altitude`` (m above ground).

    Returns
    -------
    (sigma_u, sigma_v, sigma_w, L_u, L_v, L_w)
        Arrays of ``altitude``'s shape: standard deviations (m/s) and scale lengths (m).
    """
    if intensity not in W20:
        raise ValueError(f"turbulence intensity must be one of {', '.join(INTENSITIES)}, not {intensity!r}")
    h = np.maximum(np.asarray(altitude, dtype=float) / FT, ALTITUDE_FLOOR_FT)  # ft

    def low(hh):
        k = 0.177 + 0.000823 * hh
        sigma_w = 0.1 * W20[intensity] / FT  # ft/s
        sigma_uv = sigma_w / k**0.4
        l_uv = hh / k**1.2
        return sigma_uv, sigma_w, l_uv, hh

    def high(hh):
        s = np.interp(hh, _TABLE_ALTITUDE_FT, _TABLE_SIGMA_FT_S[intensity])
        return s, s, np.full_like(hh, 1750.0), np.full_like(hh, 1750.0)

    lo = low(np.minimum(h, 1000.0))
    hi = high(np.maximum(h, 2000.0))
    blend = np.clip((h - 1000.0) / 1000.0, 0.0, 1.0)
    s_uv, s_w, l_uv, l_w = (np.where(h <= 1000.0, a, np.where(h >= 2000.0, b, a + (b - a) * blend))
                            for a, b in zip(lo, hi))  # fmt: skip
    return s_uv * FT, s_uv * FT, s_w * FT, l_uv * FT, l_uv * FT, l_w * FT


def sigma_p(sigma_w, l_w, wingspan):
    """Standard deviation of the rolling turbulence (rad/s): ``1.9 sigma_w / sqrt(L_w b)``."""
    return 1.9 * sigma_w / np.sqrt(l_w * wingspan)


def _phi1(x):
    """(1 - exp(-x)) / x, continuous at 0."""
    small = np.abs(x) < 1e-6
    xs = np.where(small, 1.0, x)
    return np.where(small, 1.0 - x / 2.0 + x * x / 6.0, -np.expm1(-xs) / xs)


def _chi(x):
    """(x - 1 + exp(-x)) / x^2, continuous at 0."""
    small = np.abs(x) < 1e-4
    xs = np.where(small, 1.0, x)
    return np.where(small, 0.5 - x / 6.0 + x * x / 24.0, (xs + np.expm1(-xs)) / (xs * xs))


def _first_order(tau, dt):
    """Phi, Gamma of the unit-variance lag x' = (-x + sqrt(2 tau) eta) / tau, ZOH noise."""
    a = np.exp(-dt / tau)
    return a, np.sqrt(2.0 * tau) * (1.0 - a)


def _dryden_pair(tau, tau_rot, dt):
    """Exact step of the unit-variance second-order Dryden filter and the rotational lag on its output.

    States ``x1, x2`` (``x1' = (-x1 + sqrt(tau) eta) / tau``, ``x2' = (-x2 + x1) / tau``), output
    ``y = sqrt(3) x1 + (1 - sqrt(3)) x2`` (unit variance), and ``z' = (-z + y) / tau_rot``. Returns the
    non-zero entries of Phi (3 x 3, lower triangular) and Gamma (3,) as arrays of the batch shape.
    """
    lam, mu = 1.0 / tau, 1.0 / tau_rot
    a = np.exp(-lam * dt)
    e_mu = np.exp(-mu * dt)
    ld = lam * dt
    d = (mu - lam) * dt
    i0 = a * dt * _phi1(d)  # int_0^dt exp(-mu (dt - s)) exp(-lam s) ds
    i1 = a * dt * dt * _chi(d)  # int_0^dt exp(-mu (dt - s)) s exp(-lam s) ds
    c1, c2 = _SQRT3, 1.0 - _SQRT3
    rt = np.sqrt(tau)
    phi11, phi21, phi22 = a, a * ld, a
    g1 = rt * (1.0 - a)
    g2 = rt * (1.0 - a * (1.0 + ld))
    phi31 = mu * (c1 * i0 + c2 * lam * i1)
    phi32 = mu * c2 * i0
    phi33 = e_mu
    j = 1.0 - e_mu  # mu int_0^dt exp(-mu (dt - s)) ds
    g3 = rt * (c1 * (j - mu * i0) + c2 * (j - mu * i0 - mu * lam * i1))
    return phi11, phi21, phi22, phi31, phi32, phi33, g1, g2, g3


class DrydenState(dict):
    """Filter states of a batch (normalised to unit variance): ``u`` (n,), ``v`` (n, 3), ``w`` (n, 3), ``p`` (n,).

    ``v`` and ``w`` hold ``(x1, x2, z)``: the two states of the second-order filter and the rotational lag.
    """


def dryden_stationary(normal: np.ndarray) -> DrydenState:
    """A draw of the filters' stationary distribution from standard normals ``normal`` (n, 6)."""
    # covariance of (x1, x2) for the unit-variance second-order filter: [[1/2, 1/4], [1/4, 1/4]]
    x1 = np.sqrt(0.5) * normal[:, 1]
    x2 = 0.5 * np.sqrt(0.5) * normal[:, 1] + 0.5 * np.sqrt(0.5) * normal[:, 2]
    y1 = np.sqrt(0.5) * normal[:, 3]
    y2 = 0.5 * np.sqrt(0.5) * normal[:, 3] + 0.5 * np.sqrt(0.5) * normal[:, 4]
    v = np.stack([x1, x2, _SQRT3 * x1 + (1 - _SQRT3) * x2], axis=1)
    w = np.stack([y1, y2, _SQRT3 * y1 + (1 - _SQRT3) * y2], axis=1)
    return DrydenState(u=normal[:, 0].copy(), v=v, w=w, p=normal[:, 5].copy())


def dryden_step(s: DrydenState, noise: np.ndarray, tas, altitude, dt: float, wingspan, intensity: str):
    """Advance the Dryden filters one step and return ``(state, gust (n, 3) m/s, gust_rates (n, 3) rad/s)``.

    Parameters
    ----------
    s:
        Filter states at step k.
    noise:
        (n, 4) standard normals for u, v, w, p at step k (scaled here by 1 / sqrt(dt)).
    tas, altitude:
        (n,) true airspeed (m/s) and altitude above ground (m) at step k.
    dt:
        Step (s).
    wingspan:
        Wingspan b (m), scalar or (n,).

    The returned gusts are the outputs of the *new* state (step k + 1), computed with the scales of step k.
    """
    v_air = np.maximum(np.asarray(tas, dtype=float), 1.0)
    su, sv, sw, lu, lv, lw = dryden_scales(altitude, intensity)
    eta = noise / np.sqrt(dt)
    tau_u, tau_v, tau_w = lu / v_air, lv / v_air, lw / v_air
    b = np.asarray(wingspan, dtype=float)
    tau_p = 4.0 * b / (np.pi * v_air)
    tau_q = 4.0 * b / (np.pi * v_air)
    tau_r = 3.0 * b / (np.pi * v_air)

    a_u, g_u = _first_order(tau_u, dt)
    a_p, g_p = _first_order(tau_p, dt)
    u_new = a_u * s["u"] + g_u * eta[:, 0]
    p_new = a_p * s["p"] + g_p * eta[:, 3]

    def pair(x, tau, tau_rot, e):
        f11, f21, f22, f31, f32, f33, g1, g2, g3 = _dryden_pair(tau, tau_rot, dt)
        x1, x2, z = x[:, 0], x[:, 1], x[:, 2]
        return np.stack([f11 * x1 + g1 * e, f21 * x1 + f22 * x2 + g2 * e, f31 * x1 + f32 * x2 + f33 * z + g3 * e],
                        axis=1)  # fmt: skip

    v_new = pair(s["v"], tau_v, tau_r, eta[:, 1])
    w_new = pair(s["w"], tau_w, tau_q, eta[:, 2])
    new = DrydenState(u=u_new, v=v_new, w=w_new, p=p_new)
    return (new, *dryden_output(new, altitude, wingspan, intensity))


def dryden_output(s: DrydenState, altitude, wingspan, intensity: str):
    """Gust velocity (n, 3) m/s and rates (n, 3) rad/s of filter state ``s`` (as :func:`dryden_step` returns
    them) at ``altitude`` (m), of a wing of span ``wingspan`` (m); the airspeed is in the state already (the
    scales depend on the altitude alone)."""
    su, sv, sw, _, _, lw = dryden_scales(altitude, intensity)
    b = np.asarray(wingspan, dtype=float)
    y_v = _SQRT3 * s["v"][:, 0] + (1.0 - _SQRT3) * s["v"][:, 1]
    y_w = _SQRT3 * s["w"][:, 0] + (1.0 - _SQRT3) * s["w"][:, 1]
    gust = np.stack([su * s["u"], sv * y_v, sw * y_w], axis=1)
    # (s / V) / (1 + tau s) y = (y - lag(y)) / (V tau), with V tau_q = 4 b / pi and V tau_r = 3 b / pi
    q_g = -sw * (y_w - s["w"][:, 2]) / (4.0 * b / np.pi)
    r_g = sv * (y_v - s["v"][:, 2]) / (3.0 * b / np.pi)
    p_g = sigma_p(sw, lw, b) * s["p"]
    return gust, np.stack(np.broadcast_arrays(p_g, q_g, r_g), axis=1)


def discrete_gust(distance, amplitude, length, shape: str = "hold"):
    """MIL-F-8785C 1 - cosine gust velocity (..., 3) m/s after ``distance`` (...,) m flown since the onset.

    ``amplitude`` V_m and ``length`` d_m are (..., 3) (or broadcastable) per body axis; a negative distance
    (before the onset) gives zero.
    """
    x = np.asarray(distance, dtype=float)[..., None]
    d_m = np.maximum(np.asarray(length, dtype=float), 1e-9)
    v_m = np.asarray(amplitude, dtype=float)
    rising = 0.5 * v_m * (1.0 - np.cos(np.pi * np.clip(x, 0.0, None) / d_m))
    if shape == "hold":
        out = np.where(x >= d_m, v_m, rising)
    elif shape == "pulse":
        out = np.where(x >= 2.0 * d_m, 0.0, rising)
    else:
        raise ValueError(f"gust shape must be 'hold' or 'pulse', not {shape!r}")
    return np.where(x <= 0.0, 0.0, out)


def _runs(value, n: int) -> np.ndarray:
    """``value`` as a contiguous float (n,) array (itself where it is one already)."""
    if isinstance(value, np.ndarray) and value.shape == (n,) and value.dtype == np.float64 and value.flags.c_contiguous:
        return value
    return np.ascontiguousarray(np.broadcast_to(np.asarray(value, dtype=float), (n,)))


def steady_wind(speed, direction):
    """North-east-down wind velocity (..., 3) m/s of a horizontal wind of ``speed`` (m/s) blowing *from*
    ``direction`` (rad clockwise from north, the meteorological convention)."""
    speed = np.asarray(speed, dtype=float)
    direction = np.asarray(direction, dtype=float)
    return np.stack(np.broadcast_arrays(-speed * np.cos(direction), -speed * np.sin(direction), 0.0 * speed),
                    axis=-1)  # fmt: skip


#: the discrete state a turbulent batch's quiet runs hold at zero
_TURBULENT_STATE = ("gust", "gust_rates", "dryden_u", "dryden_v", "dryden_w", "dryden_p")


@register_block
class WindBlock(Block):
    """Steady wind, Dryden turbulence and a discrete gust, as a held block at the base step.

    Inputs: ``tas`` (m/s) and ``altitude`` (m) of the aircraft (for the turbulence scales and the gust's
    distance flown). Outputs (held, no feedthrough): ``wind`` (3,) steady wind in north-east-down axes
    (m/s), ``gust`` (3,) body-axis turbulence plus discrete gust (m/s), ``gust_rates`` (3,) rotational
    turbulence (rad/s); link them to the aircraft's ports of the same names.
    """

    type_name = "atmosphere.wind"
    held = True

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        self.sample_time = ctx.base_step
        self.intensity = str(params.get("turbulence", "none"))
        if self.intensity not in W20:
            raise ValueError(f"{ctx.name}: turbulence must be one of {', '.join(INTENSITIES)}")
        self.gust_shape = str(params.get("gust_shape", "hold"))
        self.add_input("tas", (), "m/s", "true airspeed of the aircraft")
        self.add_input("altitude", (), "m", "altitude of the aircraft above ground")
        self.add_output("wind", (3,), "m/s", description="steady wind, north-east-down axes")
        self.add_output("gust", (3,), "m/s", description="turbulence and discrete gust, body axes")
        self.add_output("gust_rates", (3,), "rad/s", description="rotational turbulence p_g q_g r_g")
        n = ctx.n_runs
        self._wind = steady_wind(self._scalar("wind_speed", 0.0), self._scalar("wind_direction", 0.0))
        self._wind = np.broadcast_to(self._wind, (n, 3)).copy()
        # a nominal run (ctx.noise False) has no turbulence; the steady wind and the discrete gust stay. So
        # for the quiet runs of a turbulent batch (its nominal run): their filters and gusts stay at zero
        self._turbulent = self.intensity != "none" and getattr(ctx, "noise", True)
        quiet = getattr(ctx, "quiet", None)
        self._quiet = quiet if self._turbulent and quiet is not None and quiet.any() else None
        #: the quiet runs as the compiled step takes them (a bool per run, or none)
        self._quiet_mask = np.zeros(0, dtype=bool) if self._quiet is None else np.ascontiguousarray(self._quiet, bool)
        self._noise = self._white_noise() if self._turbulent else None
        self._gust_amplitude = self._vector("gust_amplitude", 0.0)
        self._gust_length = self._vector("gust_length", 1.0)
        self._gust_start = self._scalar("gust_start", np.inf)
        # a discrete gust in some run (an onset and a non-zero amplitude); else the gust term is 0 throughout
        self._gust_ever = bool(np.any(np.isfinite(self._gust_start)[:, None] & (self._gust_amplitude != 0)))
        self._wingspan = self._scalar("wingspan", 44.8)
        from .. import kernels

        #: the compiled Dryden step (fes.kernels.wind), or None for numpy
        self._kernel = None
        if kernels.enabled() and self._turbulent:
            from ..kernels.wind import dryden_step

            self._kernel = (np.ascontiguousarray(compact(self._wingspan)), float(W20[self.intensity]),
                            np.ascontiguousarray(_TABLE_SIGMA_FT_S[self.intensity], dtype=float))
            self._dryden_step = dryden_step  # (an import in the step costs a microsecond or two)

    def _white_noise(self) -> NoiseBuffer:
        """The turbulence's white noise from the start of its streams."""
        from .. import kernels

        # the same numbers in blocks of any length; the compiled draws take a short block, which stays in
        # cache until the steps read it (512 steps of 4 numbers per run would be 16 MB per 512 runs)
        steps = _NOISE_BLOCK_COMPILED if kernels.enabled() else 512
        return NoiseBuffer(self.ctx.streams("turbulence"), (4,), block_steps=steps)

    def _scalar(self, name, default):
        if name not in self.params:
            return np.full(self.n_runs, float(default))
        return np.broadcast_to(self.params.scalar(name), (self.n_runs,))

    def _vector(self, name, default):
        """A (n_runs, 3) parameter; a per-run scalar (a single number filling the vector) is broadcast."""
        if name not in self.params:
            return np.full((self.n_runs, 3), float(default))
        v = np.asarray(self.params[name], dtype=float)
        if v.ndim == 1:  # run axis only
            v = v[:, None]
        return np.broadcast_to(v, (self.n_runs, 3))

    def initial_discrete(self):
        n = self.n_runs
        z = {"gust_distance": np.zeros(n), "gust": np.zeros((n, 3)), "gust_rates": np.zeros((n, 3))}
        if self._turbulent:
            # every simulation of the block starts its white noise from the beginning (a graph run twice
            # flies the same turbulence)
            self._noise = self._white_noise()
            normal = self.ctx.streams("turbulence_start").standard_normal((6,))
            s = dryden_stationary(normal.reshape(n, 6))
            # the first output needs the scales at the start: from the operating point of the inputs where
            # the engine gives it, else the gusts start from zero and the stationary filters take over
            # from the first update on
            tas, alt = self.ctx.op("tas"), self.ctx.op("altitude")
            if tas is not None and alt is not None:
                z["gust"], z["gust_rates"] = dryden_output(s, np.broadcast_to(alt, (n,)), self._wingspan,
                                                           self.intensity)  # fmt: skip
            z.update({f"dryden_{k}": v for k, v in s.items()})
            if self._quiet is not None:
                for key in _TURBULENT_STATE:
                    z[key] = np.where(self._quiet.reshape(-1, *[1] * (z[key].ndim - 1)), 0.0, z[key])
        return z

    def _hold_quiet(self, new, z):
        """``new`` with the quiet runs' turbulence as it was (zero: they fly in still air)."""
        if self._quiet is not None:
            q = self._quiet
            for key in _TURBULENT_STATE:
                new[key] = np.where(q.reshape(-1, *[1] * (new[key].ndim - 1)), z[key], new[key])
        return new

    def output(self, t, x, z, u):
        if self._gust_ever:
            gust = z["gust"] + discrete_gust(z["gust_distance"], self._gust_amplitude, self._gust_length,
                                             self.gust_shape)  # fmt: skip
        else:
            gust = z["gust"] + 0.0
        return {"wind": self._wind, "gust": gust, "gust_rates": z["gust_rates"]}

    def update(self, t, x, z, u):
        dt = self.sample_time
        if self._kernel is not None:
            return self._update_kernel(t, z, u)
        if self._noise is None and not self._gust_ever:  # still air, no gust in any run: nothing changes (the
            # distance flown since a gust onset is read only where there is a gust)
            return dict(z)
        tas = np.broadcast_to(np.asarray(u["tas"], dtype=float), (self.n_runs,))
        alt = np.broadcast_to(np.asarray(u["altitude"], dtype=float), (self.n_runs,))
        start = self._gust_start
        # distance flown since the gust onset, at the end of this step
        dist = np.where(t + dt > start, z["gust_distance"] + tas * np.clip(t + dt - start, 0.0, dt), 0.0)
        new = {"gust_distance": dist, "gust": z["gust"], "gust_rates": z["gust_rates"]}
        if self._noise is not None:
            s = DrydenState(u=z["dryden_u"], v=z["dryden_v"], w=z["dryden_w"], p=z["dryden_p"])
            s, gust, rates = dryden_step(s, self._noise.next(), tas, alt, dt, self._wingspan,
                                         self.intensity)  # fmt: skip
            new.update(gust=gust, gust_rates=rates, **{f"dryden_{k}": v for k, v in s.items()})
            new = self._hold_quiet(new, z)
        return new

    def _update_kernel(self, t, z, u):
        """:meth:`update` with the compiled Dryden step (fes.kernels.wind); the same numbers."""
        step = self._dryden_step
        dt = self.sample_time
        n = self.n_runs
        tas, alt = (_runs(u[p], n) for p in ("tas", "altitude"))
        if self._gust_ever:  # distance flown since the gust onset, at the end of this step
            start = self._gust_start
            dist = np.where(t + dt > start, z["gust_distance"] + tas * np.clip(t + dt - start, 0.0, dt), 0.0)
        else:  # no gust in any run: nothing reads the distance, which stays as it started
            dist = z["gust_distance"]
        wingspan, w20, table = self._kernel
        new = {"gust_distance": dist, "dryden_u": np.empty(n), "dryden_p": np.empty(n), "dryden_v": np.empty((n, 3)),
               "dryden_w": np.empty((n, 3)), "gust": np.empty((n, 3)), "gust_rates": np.empty((n, 3))}
        step(z["dryden_u"], z["dryden_v"], z["dryden_w"], z["dryden_p"], self._noise.next(), tas, alt, float(dt),
             wingspan, w20, table, new["dryden_u"], new["dryden_v"], new["dryden_w"], new["dryden_p"], new["gust"],
             new["gust_rates"], self._quiet_mask, z["gust"], z["gust_rates"])  # the quiet runs held in the kernel
        return new
