"""Varga's linear figures of merit of a state-space residual filter, on the global filters' design model.

A filter ``r = Q u_Q`` that reads the lateral measurements and the surface positions (or the commands) of the
global filters' interface (:mod:`.reference.lateral`: :data:`~.reference.lateral.MEASUREMENTS`, and
``servo_model.<actuator>`` or :data:`~.reference.lateral.COMMANDS`) is put on the design model
``y = G_d d + G_w w + G_f f``: ``d`` the five surface positions (or commands), ``w`` the turbulence (lateral
gust ``gust_v`` in m/s, gust rates ``gust_p gust_r`` in rad/s) and ``f`` (rad) a deviation of one surface panel
from its servo model, on each of the five panels in turn. Its internal form is

    r = R_d d + R_w w + R_f f,        [R_d  R_w  R_f] = Q [G_d  G_w  G_f; I  0  0]

and the figures are those of A. Varga, *Solving Fault Diagnosis Problems* (Springer, 2017), with the H-infinity
norm ``||.||``:

- **decoupling**: ``||R_d|| / max_j ||R_f,j||``, 0 for a filter blind to the commands (the fault-free
  manoeuvres' residual, relative to the largest fault response);
- **structure matrix**: ``S[i, j] = 1`` where residual ``i`` responds to a fault of panel ``j``:
  ``||R_f,ij||`` over ``tolerance`` times the largest ``||R_f,ij||``;
- **fault sensitivity condition**: ``min_j ||R_f,j|| / max_j ||R_f,j||`` over the panels the filter responds to
  (1: equally sensitive to each);
- **fault-to-noise gap**: ``min_j ||R_f,j|| / ||R_w||`` over the same panels, the weakest fault's gain over the
  turbulence's, the gusts in SI units (m/s and rad/s): a larger gap is a fault easier told from turbulence;
- each panel's steady-state gain ``R_f,ij(0)``.

A discrete filter is put on the design model discretised at its sample time (zero-order hold). The norms are
python-control's (slycot's ``ab13dd``), of systems that are stable where the filter and the model are.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import control
import numpy as np

from ..errors import UsageError
from .reference.lateral import COMMANDS, GUSTS, MEASUREMENTS, OUTPUTS, PANELS, SERVOS, LateralModel, signal_name
from .statespace import StateSpaceFilter

#: the filter input naming the modelled position of each panel's actuator (the shipped H-infinity file's)
POSITIONS = {f"servo_model.{act}": panel for panel, act in SERVOS.values()}
#: the relative gain under which a residual counts as not responding to a fault (structure matrix)
TOLERANCE = 1e-4


@dataclass
class LinearFigures:
    """The figures of the module docstring for one filter; matrices (residuals, panels), panels :data:`PANELS`."""

    residuals: list[str]
    panels: list[str]
    fault_gain: np.ndarray  # ||R_f,ij||_inf (residual unit per rad)
    steady_gain: np.ndarray  # R_f,ij(0)
    structure: np.ndarray  # 0/1
    decoupling: float
    sensitivity_condition: float
    fault_to_noise_gap: float
    panel_gain: np.ndarray  # ||R_f,j||_inf, each panel's fault over all residuals (per rad)
    noise_gain: float  # ||R_w||_inf
    command_gain: float  # ||R_d||_inf
    reads: str  # "positions" or "commands"
    sample_time: float  # s; 0 continuous
    tolerance: float

    def as_dict(self) -> dict:
        """JSON-ready: arrays as lists, a figure that is not a number (NaN) as None."""
        d = asdict(self)
        for k in ("fault_gain", "steady_gain", "structure", "panel_gain"):
            d[k] = np.asarray(d[k]).tolist()
        d["structure"] = [[int(v) for v in row] for row in d["structure"]]
        return _finite(d)


def _finite(v):
    if isinstance(v, dict):
        return {k: _finite(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_finite(x) for x in v]
    return None if isinstance(v, float) and not np.isfinite(v) else v


def linear_figures(filt: StateSpaceFilter, model: LateralModel, tolerance: float = TOLERANCE) -> LinearFigures:
    """Varga's figures of ``filt`` on the design model ``model`` (see the module docstring)."""
    if not (0 < tolerance < 1):
        raise UsageError(f"tolerance must be between 0 and 1 (a fraction of the largest fault gain), got {tolerance:g}")
    if filt.dt is None:
        raise UsageError(f"{filt.source}: the filter is discrete without a sample time: give it one (Ts)")
    inputs = list(filt.inputs)
    if len(inputs) != filt.n_inputs:
        raise UsageError(f"{filt.source}: the filter has {filt.n_inputs} inputs but {len(inputs)} input names")
    if filt.residuals and len(filt.residuals) != filt.n_outputs:
        raise UsageError(f"{filt.source}: the filter has {filt.n_outputs} outputs but {len(filt.residuals)} "
                         "residual names")
    reads = _what_it_reads(inputs, filt.source)
    _refuse_unstable(filt)
    Q = control.ss(filt.A, filt.B, filt.C, filt.D, *(() if filt.dt == 0 else (filt.dt,)))
    fault_gain = np.zeros((filt.n_outputs, len(PANELS)))
    steady = np.zeros_like(fault_gain)
    column = np.zeros(len(PANELS))  # ||R_f,j||_inf, the panel's fault over all residuals
    for j, panel in enumerate(PANELS):
        R = _internal_form(Q, model, panel, inputs, reads, filt.dt)
        if j == 0:  # R_d and R_w do not depend on the faulty panel
            command_gain = _hinf(R[:, 0:len(COMMANDS)])
            noise_gain = _hinf(R[:, len(COMMANDS):len(COMMANDS) + len(GUSTS)])
        Rf = R[:, R.ninputs - 1:R.ninputs]
        fault_gain[:, j] = [_hinf(Rf[i:i + 1, :]) for i in range(filt.n_outputs)]
        column[j] = _hinf(Rf)
        steady[:, j] = np.real(np.ravel(control.dcgain(Rf)))
    largest = float(fault_gain.max(initial=0.0))
    structure = (fault_gain > tolerance * largest).astype(int) if largest > 0 else np.zeros_like(fault_gain, int)
    seen = column[structure.any(axis=0)]
    weakest = float(seen.min()) if seen.size else 0.0  # (a filter blind to every fault: no gap)
    return LinearFigures(
        residuals=list(filt.residuals) or [f"r{i + 1}" for i in range(filt.n_outputs)], panels=list(PANELS),
        fault_gain=fault_gain, steady_gain=steady, structure=structure, panel_gain=column,
        decoupling=command_gain / float(column.max()) if largest > 0 else float("inf"),
        sensitivity_condition=weakest / float(column.max()) if seen.size else 0.0,
        fault_to_noise_gap=weakest / noise_gain if noise_gain > 0 else float("inf") if weakest > 0 else float("nan"),
        noise_gain=noise_gain, command_gain=command_gain, reads=reads, sample_time=float(filt.dt),
        tolerance=tolerance,
    )


def design_figures(design) -> dict | None:
    """What a results file records of a design's linear figures: :meth:`LinearFigures.as_dict` on the shipped
    design model, with its ``condition``; ``{"not_computed": why}`` for a filter the model cannot take; None
    for a design without a state-space filter (``statespace_filter``)."""
    filt = getattr(design, "statespace_filter", None)
    if filt is None:
        return None
    from .reference.lateral import load_model, shipped_model_path

    try:
        model = load_model(shipped_model_path())
        return {"condition": model.condition, **linear_figures(filt, model).as_dict()}
    except UsageError as exc:
        return {"not_computed": exc.message}


def _refuse_unstable(filt: StateSpaceFilter) -> None:
    """The H-infinity norms are of stable systems (python-control's of an unstable one is its L-infinity norm, a
    finite and misleading figure): a filter with a pole on or beyond the stability boundary is refused."""
    if not filt.n_states:
        return
    poles = np.linalg.eigvals(filt.A)
    margin = -poles.real if filt.dt == 0 else 1.0 - np.abs(poles)
    worst = int(np.argmin(margin))
    if margin[worst] <= 1e-9:
        where = f"s = {poles[worst]:.4g}" if filt.dt == 0 else f"z = {poles[worst]:.4g} (|z| = {abs(poles[worst]):.4g})"
        raise UsageError(f"{filt.source}: the filter has a pole at {where}, on or beyond the stability boundary: its "
                         "gains are not finite, and the linear figures are for stable filters")


def _what_it_reads(inputs: list[str], source: str) -> str:
    """``positions`` (modelled surface positions) or ``commands``, whichever the filter reads beside the
    measurements; refused where it reads something the design model does not give."""
    known = set(MEASUREMENTS) | set(POSITIONS) | set(COMMANDS)
    unknown = [s for s in inputs if s not in known]
    if unknown:
        raise UsageError(f"{source}: the design model gives no signal {', '.join(map(repr, unknown))}; a filter "
                         f"reads the measurements ({', '.join(MEASUREMENTS)}) and the positions "
                         f"({', '.join(POSITIONS)}) or the commands ({', '.join(COMMANDS)})")
    positions, commands = any(s in POSITIONS for s in inputs), any(s in COMMANDS for s in inputs)
    if positions and commands:
        raise UsageError(f"{source}: the filter reads both modelled positions and commands; the design model gives "
                         "one or the other")
    return "commands" if commands else "positions"


def _internal_form(Q, model: LateralModel, panel: str, inputs: list[str], reads: str, dt: float):
    """``[R_d R_w R_f]`` for a fault of ``panel``: inputs the five commands' positions (or commands), the gusts,
    ``f``."""
    G = model.plant(panel, servos=reads == "commands")
    if dt:
        G = control.sample_system(G, dt, "zoh")
    n_in = G.ninputs
    d_names = [signal_name(c) for c in COMMANDS] if reads == "commands" else [SERVOS[c][0] for c in COMMANDS]
    # the filter's inputs from the model's outputs and inputs: u_Q = [Cy; 0] x + [Dy; S] [d; w; f]
    C, D = np.asarray(G.C), np.asarray(G.D)
    rows_c = np.zeros((len(inputs), G.nstates))
    rows_d = np.zeros((len(inputs), n_in))
    for k, name in enumerate(inputs):
        if name in MEASUREMENTS:
            i = OUTPUTS.index(name.split(".", 1)[0].removeprefix("sen_"))
            rows_c[k], rows_d[k] = C[i], D[i]
        else:
            rows_d[k, d_names.index(POSITIONS[name] if name in POSITIONS else signal_name(name))] = 1.0
    H = control.ss(G.A, G.B, rows_c, rows_d, *(() if not dt else (dt,)))
    return Q * H


def _hinf(sys) -> float:
    """The H-infinity norm (inf where unstable)."""
    if sys.ninputs == 0 or sys.noutputs == 0:
        return 0.0
    return float(control.norm(sys, p="inf"))

