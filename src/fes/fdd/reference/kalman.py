"""Observer residual: a Kalman filter on the global filters' lateral model, with CUSUM evaluation.

The usual academic baseline. The state of the lateral aircraft (:mod:`.lateral`: ``v p r phi``) is augmented
with the turbulence, each component a first-order Gauss-Markov process (lateral gust ``gust_v``, rolling and
yawing gust rates ``gust_p gust_r``; Dryden's spectra to first order), and with the fault ``f`` of the left
inboard aileron as a random walk. The filter reads the measurements and the nominal servo models' surface
positions (:mod:`.global_filter`); the servo models' error enters as process noise on the surfaces, the
sensors' noise as measurement noise. The steady-state gain comes from the discrete Riccati equation
(``scipy.linalg.solve_discrete_are``) at the design's sample time, the model discretised exactly (zero-order
hold for the surfaces, Van Loan's method for the process noise).

Evaluation: the estimate ``f`` divided by its expected spread, ``noise_floor + manoeuvre_gain x m +
turbulence_gain x w`` (``m`` the aileron deflection envelope, ``w`` the turbulence level of
:mod:`.global_filter`: the model's error grows with the manoeuvres, and the rolling gusts look like the fault),
goes into a two-sided CUSUM (:class:`fes.fdd.Cusum`: ``drift`` and ``threshold`` on that normalised
residual), which accumulates a persistent offset and forgets a passing one.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.linalg import expm, solve_discrete_are

from ...errors import UsageError
from ..api import Setting
from ..evaluation import Cusum
from ..registry import register_design
from .global_filter import GlobalFilter, LinearCore, activity_settings, gains, servo_settings
from .lateral import COMMANDS, GUSTS, LateralModel, load_model, shipped_model_path

_DEG = np.pi / 180.0
#: the augmented state: aircraft, turbulence, fault
STATES = ("v", "p", "r", "phi", *GUSTS, "f")


@dataclass
class KalmanFilter:
    """The result of :func:`kalman_filter` (discrete, at the design's sample time)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    K: np.ndarray
    P: np.ndarray
    core: LinearCore


def kalman_filter(model: LateralModel, sample_time: float, *, turbulence, turbulence_time, fault_rate: float,
                  sensor_noise, servo_noise: float):
    """The steady-state Kalman filter of the augmented model, as a :class:`.global_filter.LinearCore`.

    Parameters (SI)
    ---------------
    turbulence, turbulence_time:
        Standard deviations (m/s, rad/s, rad/s) and correlation times (s) of :data:`.lateral.GUSTS`.
    fault_rate:
        Growth of the fault's random walk: its standard deviation after 1 s (rad).
    sensor_noise:
        Standard deviation of each measured signal (beta rad, p r rad/s, phi rad, ny g).
    servo_noise:
        Standard deviation of the servo models' error on each surface (rad).

    Returns
    -------
    KalmanFilter
        The discrete model (``A B C D``, process and measurement noise ``Q R``), the gain ``K`` of the
        measurement update, the steady-state prediction covariance ``P`` (:data:`STATES`), and ``core``: the
        filter from ``[y; d]`` (measurements, modelled positions) to the estimate of ``f`` after each sample.
    """
    G = model.plant("ail_li")
    A, B, C, D = (np.asarray(getattr(G, k), dtype=float) for k in "ABCD")
    nd, ng = len(COMMANDS), len(GUSTS)
    n = A.shape[0] + ng + 1
    tau = np.asarray(turbulence_time, dtype=float)
    sig = np.asarray(turbulence, dtype=float)
    Ac = np.zeros((n, n))
    Ac[:4, :4] = A
    Ac[:4, 4:4 + ng] = B[:, nd:nd + ng]
    Ac[:4, -1] = B[:, -1]
    Ac[4:4 + ng, 4:4 + ng] = np.diag(-1.0 / tau)
    Bu = np.zeros((n, nd))
    Bu[:4] = B[:, :nd]
    Cc = np.hstack([C, D[:, nd:nd + ng], D[:, -1:]])
    Du = D[:, :nd]
    Qc = np.zeros((n, n))
    Qc[4:4 + ng, 4:4 + ng] = np.diag(2.0 * sig ** 2 / tau)
    Qc[-1, -1] = float(fault_rate) ** 2
    h = float(sample_time)
    # Van Loan: the discrete process noise of the continuous white noise Qc over one sample
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n], M[:n, n:], M[n:, n:] = -Ac, Qc, Ac.T
    E = expm(M * h)
    Ad = E[n:, n:].T
    Qd = Ad @ E[:n, n:]
    Z = np.zeros((n + nd, n + nd))
    Z[:n, :n], Z[:n, n:] = Ac, Bu
    Bd = expm(Z * h)[:n, n:]
    Qd = Qd + Bd @ Bd.T * float(servo_noise) ** 2 + 1e-15 * np.eye(n)
    R = np.diag(np.asarray(sensor_noise, dtype=float) ** 2)
    P = solve_discrete_are(Ad.T, Cc.T, (Qd + Qd.T) / 2, R)
    K = P @ Cc.T @ np.linalg.inv(Cc @ P @ Cc.T + R)
    # x(k|k) = s + K (y - C s - D d), s(k+1) = Ad x(k|k) + Bd d, with s = x(k|k-1)
    I_KC = np.eye(n) - K @ Cc
    e_f = np.zeros((1, n))
    e_f[0, -1] = 1.0
    core = LinearCore(Ad @ I_KC, np.hstack([Ad @ K, Bd - Ad @ K @ Du]), e_f @ I_KC, e_f @ np.hstack([K, -K @ Du]))
    return KalmanFilter(Ad, Bd, Cc, Du, Qd, R, K, P, core)


@register_design
class KalmanCusum(GlobalFilter):
    """The Kalman filter of the module docstring behind the nominal servo models, with CUSUM evaluation.

    Residuals: ``f_ail_li`` (rad, the fault estimate) and ``cusum`` (the CUSUM statistic on the normalised
    estimate); alarm ``fault.act_ail_li`` while the statistic exceeds ``threshold``.
    """

    name = "kalman_cusum"
    version = "2.0"
    authors = ("FES reference designs",)
    description = "Kalman filter with a fault state (left inboard aileron) and CUSUM on its estimate"
    residuals = ("f_ail_li", "cusum")
    residual_units = ("deg", "1")  # (the estimate computed in rad; the statistic is a pure number)
    evaluation = "cusum"  # its threshold bounds the cumulative sum of the normalised estimate, not a residual
    n_states = len(STATES) + GlobalFilter.PREFILTER_STATES
    settings = {
        # the estimate is divided by the spread: its floor must be > 0
        "noise_floor": Setting(0.5, "deg", "expected spread of the estimate in still air with the commands at trim",
                               positive=True),
        "manoeuvre_gain": Setting(0.4, "1", "its increase per unit of aileron deflection envelope", minimum=0),
        "turbulence_gain": Setting(5000.0, "deg", "its increase per g of turbulence level", minimum=0),
        "drift": Setting(0.5, "1", "CUSUM drift on the normalised estimate", minimum=0),
        "threshold": Setting(5.0, "1", "CUSUM decision threshold (normalised estimate x samples)", minimum=0),
        "turbulence": Setting([0.84, 0.013, 0.008], "1", "turbulence standard deviations: gust_v m/s, "
                              "gust_p gust_r rad/s (light turbulence at the design point)", minimum=0),
        "turbulence_time": Setting([3.8, 0.71, 0.53], "s", "turbulence correlation times (L/V, 4b/(pi V), "
                                   "3b/(pi V))", positive=True),
        "fault_rate": Setting(1.0, "deg", "fault random walk: its standard deviation after 1 s", minimum=0),
        # no sensor is noise-free, and with every one noise-free the Riccati equation has no solution
        "sensor_noise": Setting([0.1 * _DEG, 0.05 * _DEG, 0.05 * _DEG, 0.01 * _DEG, 0.001], "1",
                                "sensor noise, SI: beta rad, p r rad/s, phi rad, ny g", positive=True),
        "servo_noise": Setting(0.3, "deg", "error of the servo models per surface", minimum=0),
        **activity_settings(),
        **servo_settings(),
    }
    _MODEL = ("turbulence", "turbulence_time", "fault_rate", "sensor_noise", "servo_noise")

    def __init__(self, path: str | Path | None = None):
        self._model = load_model(path or shipped_model_path())

    def core(self, settings) -> LinearCore:
        for k in self._MODEL:
            v = np.asarray(settings[k])
            if v.shape[0] > 1 and not np.all(v == v[:1]):
                raise UsageError(f"kalman_cusum: setting {k!r} differs between the runs of a batch; the gain is "
                                 "computed once per batch, give it one value")
        one = {k: np.asarray(settings[k])[0] for k in self._MODEL}
        self.filter = kalman_filter(self._model, self.sample_time, **one)
        return self.filter.core

    def start(self, n_runs, settings):
        self._floor = np.asarray(settings["noise_floor"], dtype=float).reshape(n_runs, 1)
        self._gains = gains(settings, n_runs)
        self._cusum = Cusum(settings["drift"], settings["threshold"])
        self._cusum.reset(n_runs, 1)
        # the bound is on the statistic (the residual cusum); none applies to the estimate itself
        self.threshold = np.column_stack([np.full(n_runs, np.nan),
                                          np.broadcast_to(np.asarray(settings["threshold"], dtype=float), (n_runs,))])

    def evaluate(self, f, activity):
        spread = self._floor + np.sum(self._gains * activity, axis=1, keepdims=True)
        alarm = self._cusum.step(f / spread)
        return np.concatenate([f, self._cusum.statistic], axis=1), alarm

    def compiled_evaluation(self, n_runs):
        from ...kernels.fdd import CUSUM

        if self._cusum.one_sided or self._cusum.reset_on_alarm:  # pragma: no cover - not this design's CUSUM
            return None
        return CUSUM, self._floor[:, 0], self._gains, self._cusum._drift, self._cusum._h
