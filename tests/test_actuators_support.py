"""Helpers of the actuator and sensor tests (no tests here): blocks and fault records with their catalogue
defaults, and small graphs of a command source, an actuator and sensors run by the engine."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from fes import kernels
from fes.db import load
from fes.db.model import Link, Record
from fes.graph import Engine, Graph
from fes.graph.assemble import Attachment
from fes.graph.block import BlockContext, Params, block_class

ROOT = Path(__file__).resolve().parents[1]
CATALOGUES = [ROOT / "fesdb" / "catalogue" / f for f in ("actuators.xml", "sensors.xml", "faults.xml", "blocks.xml")]
DEG = np.pi / 180.0
H = 0.01

#: an aileron servo as in fesdb/actuators.xml, without uncertainty, delay or noise
AILERON = {"time_constant": 0.15, "rate_limit": 25 * DEG, "position_min": -25 * DEG, "position_max": 25 * DEG,
           "delay": 0.0, "grade": "custom"}


@lru_cache(maxsize=1)
def types():
    """The record types of the actuator, sensor, fault and generic-block catalogues, read by the loader."""
    return load([str(p) for p in CATALOGUES]).types


def _params(type_name: str, given: dict, n: int) -> Params:
    spec = types()[type_name]
    merged = {name: ps.default for name, ps in spec.parameters.items() if ps.default is not None}
    unknown = set(given) - set(spec.parameters)
    if unknown:
        raise KeyError(f"{type_name} has no parameters {sorted(unknown)}")
    merged.update(given)
    out = Params()
    for key, v in merged.items():
        if isinstance(v, str):
            out[key] = v
        else:
            a = np.asarray(v, dtype=float)
            out[key] = np.ascontiguousarray(a if a.shape[:1] == (n,) else np.broadcast_to(a, (n, *a.shape)))
    return out


def fault(type_name: str, target: str, n: int = 1, id: str | None = None, **params) -> Attachment:
    """A fault record of ``type_name`` on ``target`` as the assembly attaches it (arrays of length n per run)."""
    rec = Record(id or type_name.replace(".", "_"), type_name, "faults", links=[Link(to=target, role="target")])
    return Attachment(rec, _params(type_name, params, n))


def staggered(specs, target: str, n: int = 6) -> list[Attachment]:
    """Faults ``specs`` ((type, parameters) pairs) on ``target`` for ``n`` runs (at most 6), as the tests of the
    two paths' equality take them: onsets per run, each fault 0.1 s after the one listed before it, the
    ``j``-th enabled in the runs from ``j mod n`` on."""
    onsets = np.array([0.3, 0.5, 0.8, 1.1, 1.4, 1.7])[:n]
    return [fault(kind, target, n=n, id=f"f{j}", onset=onsets + 0.1 * j, enable=(np.arange(n) >= j % n).astype(float),
                  **p)
            for j, (kind, p) in enumerate(specs)]


def on_both_paths(fly):
    """``{path: fly(path)}`` on the numpy path and on the compiled one, the kernels' mode restored after."""
    saved = kernels.mode()
    try:
        out = {}
        for path in ("numpy", "numba"):
            kernels.use(path)
            out[path] = fly(path)
        return out
    finally:
        kernels.use(saved)


def block(type_name: str, name: str, params: dict | None = None, n: int = 1, h: float = H, faults=(),
          noise: bool = False, op: dict | None = None, seed: int = 0, run_indices=None):
    """A block of ``type_name`` with catalogue defaults; noise off (a nominal run) unless asked."""
    runs = np.arange(n) if run_indices is None else np.asarray(run_indices)
    ctx = BlockContext(name=name, n_runs=n, base_step=h, seed=seed, run_indices=runs,
                       operating_point=dict(op or {}), attachments=list(faults), noise=noise)
    return block_class(type_name)(_params(type_name, params or {}, n), ctx)


def run(blocks, wires, duration: float, log, h: float = H):
    """Run the blocks wired ``{dst: src}`` for ``duration`` s; returns (time, {signal: float64 array})."""
    g = Graph(base_step=h)
    for b in blocks:
        g.add(b)
    for dst, src in wires.items():
        g.connect(src, dst)
    # the engine logs float32; exact checks need the float64 signals, so an observer keeps them
    rows: dict[str, list] = {name: [] for name in log}

    def keep(k, t, view):
        for name in rows:
            rows[name].append(np.array(view[name], dtype=np.float64))

    res = Engine(g).run(duration, observers=[keep])
    return res.time, {k: np.stack(v, axis=1) for k, v in rows.items()}


def servo(command: dict, params: dict | None = None, n: int = 1, faults=(), duration: float = 3.0,
          log=("act.position", "act.surface", "act.rod", "act.rod_sensed", "act.current"), noise=False, op=None,
          sensors=(), h: float = H):
    """An actuator ``act`` driven by a source block ``cmd`` (``command``: type and parameters) and sensors.

    ``sensors``: (name, type, params, faults, input signal) tuples. Returns (time, signals) in float64.
    """
    cmd = block(command["type"], "cmd", {k: v for k, v in command.items() if k != "type"}, n=n, h=h)
    act = block("actuator.servo", "act", {**AILERON, **(params or {})}, n=n, h=h, faults=faults, noise=noise,
                op=op)
    blocks, wires = [cmd, act], {"act.command": "cmd.y"}
    for name, type_name, p, f, src in sensors:
        blocks.append(block(type_name, name, p, n=n, h=h, faults=f, noise=noise))
        wires[f"{name}.value"] = src
    return run(blocks, wires, duration, list(log), h=h)


def sine_fit(t: np.ndarray, y: np.ndarray):
    """Least-squares fit ``y = c + a sin(2 pi f t + phi)`` with the frequency free: (amplitude, frequency).

    The frequency starts from the FFT peak (zero-padded) and is refined by scipy's least squares, so the
    estimate is independent of the model that produced the signal.
    """
    from scipy.optimize import least_squares

    y = y - y.mean()
    dt = t[1] - t[0]
    nfft = 16 * len(y)
    spec = np.abs(np.fft.rfft(y * np.hanning(len(y)), nfft))
    f0 = np.fft.rfftfreq(nfft, dt)[np.argmax(spec[1:]) + 1]

    def resid(p):
        c, s, off, f = p
        w = 2 * np.pi * f * t
        return off + c * np.cos(w) + s * np.sin(w) - y

    w = 2 * np.pi * f0 * t
    A = np.column_stack([np.cos(w), np.sin(w), np.ones_like(t)])
    c, s, off = np.linalg.lstsq(A, y, rcond=None)[0]
    sol = least_squares(resid, [c, s, off, f0], x_scale="jac")
    c, s, _, f = sol.x
    return float(np.hypot(c, s)), float(f)
