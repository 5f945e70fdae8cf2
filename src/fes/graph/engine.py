"""The batched multi-rate engine: N runs of one graph in lock-step, fixed base step, RK4, zero-order holds.

One step from ``t_k = k h`` to ``t_k + h``:

1. *major output pass* at ``t_k``, in schedule order: blocks that are not held compute their outputs; a held
   block computes its outputs at its sample hits (``k`` a multiple of its period in steps) and holds them
   otherwise;
2. logging (every ``decimation`` steps, to float32) and the ``on_step`` observers;
3. discrete updates ``z_{k+1} = update(t_k, x_k, z_k, u_k)`` of the blocks at a sample hit, computed from the
   major-pass signals (applied after the integration, so the step integrates with ``z_k``);
4. classic RK4 over the concatenated continuous state of all blocks. Stage 1 reuses the major pass; stages 2
   to 4 re-evaluate only the stage-varying calls (see :mod:`fes.graph.schedule`), every held signal frozen.
   A block whose inputs and outputs are all held over the step and that offers :meth:`Block.integrate` (a
   fused, compiled RK4 step, as RCAM's) advances its own columns in one call, with the same arithmetic.
   On the compiled path, where every block the stages would re-evaluate or integrate is linear
   (:meth:`Block.linear_form`), they form one linear subsystem (:mod:`fes.graph.linear`), advanced by RK4's
   map of the composite system in one call, and no stage pass runs at all;
5. a per-run check for NaN or Inf in the state: a run that diverges is marked (time and the block whose
   state went bad) and the others go on. Runs never mix: nothing couples rows of the batch.

A final major pass at ``t_end`` gives the last logged sample, so a run of duration ``T`` at step ``h`` logs
``T / h + 1`` samples (before decimation).

Fused calls. Held blocks that offer :meth:`Block.fuse` (the healthy sensors, the healthy servos) are computed
as one call per group of the same sample period where the schedule allows (:mod:`fes.graph.schedule`), with
the same bits as one by one; ``Engine(graph, fuse=False)`` calls every block on its own.

Reproducibility. The engine does no arithmetic across runs; with blocks that keep products over the run axis
out of BLAS and einsum (both may pick kernels by the batch shape; :func:`fes.blocks._base.matvec` sums
in a fixed order instead), a run alone equals the same run inside any batch bit for bit, and the same batch
gives bit-identical results on any worker with the same package versions and CPU family. The compiled kernels
of :mod:`fes.kernels` keep both promises (each run computed from its own numbers, in a fixed order); against the
plain numpy path (``FES_KERNELS=numpy``) they agree to 1e-9 relative, not bit for bit.
"""

from __future__ import annotations

import math
import operator
import os
import threading
import time as _time
import weakref
from dataclasses import dataclass, field
from typing import Callable, Iterable, Mapping

import numpy as np

from ..errors import FesError, from_user_code, raised
from .block import Block
from .graph import Graph, split_signal
from .schedule import Call, Schedule, fusion_groups, schedule


def _block_in(exc: BaseException):
    """The innermost block whose method is on ``exc``'s traceback (``self`` of a frame), or None."""
    tb, found = exc.__traceback__, None
    while tb is not None:
        obj = tb.tb_frame.f_locals.get("self")
        if isinstance(obj, Block):
            found = obj
        tb = tb.tb_next
    return found


class BlockError(FesError):
    """A block broke the block API at run time (missing output, wrong shape or dtype)."""


@dataclass
class SimulationResult:
    """What a batch run returns.

    Attributes
    ----------
    time:
        Logged sample times (s), shape (T,).
    signals:
        ``block.port`` -> float32 array (n_runs, T, *shape).
    run_indices:
        Global run index of each row, shape (n_runs,).
    diverged:
        Per run, whether a NaN or Inf appeared in its state.
    diverged_time:
        Time (s) at which it appeared (NaN for runs that did not diverge).
    diverged_signal:
        Name of the first block (and state index) found non-finite, ``""`` for healthy runs.
    diverged_source:
        Per diverged run, the output ``block.port`` the non-finite value came from where the signals tell: the
        first, in the step's order, not finite while its block's inputs are (``""`` where none is, or healthy).
    """

    time: np.ndarray
    signals: dict[str, np.ndarray]
    run_indices: np.ndarray
    diverged: np.ndarray
    diverged_time: np.ndarray
    diverged_signal: list[str]
    base_step: float
    n_steps: int
    wall_time: float = 0.0
    final_state: np.ndarray | None = field(default=None, repr=False)
    diverged_source: list[str] = field(default_factory=list)

    @property
    def n_runs(self) -> int:
        return len(self.run_indices)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signals[name]

    def divergence(self, i: int) -> str:
        """Run ``i``'s divergence in words (``""`` where it did not diverge)."""
        if not self.diverged[i]:
            return ""
        text = f"diverged at t = {self.diverged_time[i]:g} s in {self.diverged_signal[i]}"
        source = self.diverged_source[i] if self.diverged_source else ""
        return text + (f", from the output {source}" if source and not
                       self.diverged_signal[i].startswith(source.partition(".")[0] + ".") else "")


class SignalView(Mapping):
    """Read-only access to the current signals by ``block.port`` name (for observers)."""

    def __init__(self, sig: dict[tuple[str, str], np.ndarray]):
        self._sig = sig

    def __getitem__(self, name: str) -> np.ndarray:
        return self._sig[split_signal(name)]

    def __iter__(self):
        return (f"{b}.{p}" for b, p in self._sig)

    def __len__(self) -> int:
        return len(self._sig)


Observer = Callable[[int, float, SignalView], None]
"""An engine observer: ``f(k, t, signals)`` after every major output pass. One that has an attribute ``signals``
(the ``block.port`` names it reads) lets the blocks skip outputs nobody reads (:meth:`Block.select_outputs`);
without it every output is computed."""


_total = np.add.reduce  # (the ufunc's method: no Python wrapper, as ndarray.sum has)


def reader(keys: tuple) -> Callable[[dict], tuple]:
    """``sig -> tuple(sig[k] for k in keys)``, in C (:func:`operator.itemgetter`, which gives a bare value for
    one key): some twice as fast as the comprehension, for the fused groups' 8 to 25 inputs, the log's 54 and a
    design block's inputs."""
    if len(keys) == 1:
        get = operator.itemgetter(keys[0])
        return lambda sig: (get(sig),)
    return operator.itemgetter(*keys) if keys else (lambda sig: ())


class Engine:
    """Runs a :class:`Graph`: all runs of the batch in lock-step.

    Parameters
    ----------
    graph:
        The graph (checked here).
    fuse:
        Compute candidate groups of blocks as fused calls (:meth:`fes.graph.block.Block.fuse`) where the
        schedule allows; ``False`` calls every block on its own (the results are the same bits).
    """

    def __init__(self, graph: Graph, fuse: bool = True):
        from .. import kernels
        from .linear import LinearSubsystem, subsystem_members

        graph.check()
        self.graph = graph
        base = schedule(graph)  # unfused: checks for algebraic loops, and tells what varies in the stages
        self.h = float(graph.base_step)
        blocks = graph.blocks
        self.n_runs = graph.n_runs
        # For every block, its inputs as (port, source key) pairs, resolved once.
        self._inputs: dict[str, tuple[tuple[str, tuple[str, str]], ...]] = {
            name: tuple((p, graph.wires[(name, p)]) for p in b.inputs) for name, b in blocks.items()
        }
        # The concatenated continuous state: block -> slice of columns.
        self._slices: dict[str, slice] = {}
        offset = 0
        for name, b in blocks.items():
            if b.n_states:
                self._slices[name] = slice(offset, offset + b.n_states)
                offset += b.n_states
        self.n_states = offset
        #: a block whose columns are the whole state gets the state array itself, not a view (the same object
        #: in its output and RK4 calls: RCAM's kernel tells its own step by it); its slice is this object, so
        #: that the step's calls tell it by identity
        self._whole = slice(0, offset)
        for name, sl in self._slices.items():
            if sl == self._whole:
                self._slices[name] = self._whole
        # Blocks that integrate themselves (Block.integrate): their inputs and outputs are all held over
        # the step, so their RK4 needs nothing from the stage passes and the stage passes nothing from it.
        stage_ports = base.stage_ports
        self._own_rk4 = [
            name for name, b in blocks.items()
            if b.n_states and type(b).integrate is not Block.integrate
            and not any(self._inputs[name][i][1] in stage_ports for i in range(len(b.inputs)))
            and not any((name, p) in stage_ports for p in b.outputs)
        ]  # fmt: skip
        # The linear subsystem (fes.graph.linear), on the compiled path: the blocks the stages would re-evaluate
        # and integrate, where all of them are linear.
        linear = None
        if fuse and kernels.enabled():
            linear = subsystem_members(graph, base, [n for n in self._slices if n not in self._own_rk4])
        self.schedule: Schedule = schedule(graph, fusion_groups(graph) if fuse else (),
                                           [linear] if linear else ())  # fmt: skip
        self._period = {name: graph.sample_period_steps(b) for name, b in blocks.items()}
        #: fused groups: group name -> FusedBlocks (members all held, one sample period) or LinearSubsystem
        self._fused = {}
        fused_members = set()
        for gname, members in self.schedule.groups.items():
            mb = [blocks[m] for m in members]
            if gname in self.schedule.linear:
                self._fused[gname] = LinearSubsystem(graph, members, base.calls, self._slices, self.h)
                self._period[gname] = 1
            else:
                self._fused[gname] = type(mb[0]).fuse(mb)
                self._period[gname] = self._period[members[0]]
            fused_members.update(members)
        self._updating = [name for name, b in blocks.items() if b.sample_time is not None
                          and name not in fused_members] + [g for g in self._fused if g not in self.schedule.linear]
        #: the linear subsystem's group name and its members (their states leave the engine's RK4)
        self._linear = [(g, self.schedule.groups[g]) for g in self.schedule.linear]
        self._selected: dict[str, set[str]] = {}

    # ------------------------------------------------------------------------------------------------------
    def initial_state(self) -> tuple[np.ndarray, dict[str, dict]]:
        """The continuous state (n_runs, n_states) and the discrete states at t = 0: per block, and per fused
        group of held blocks (under the group's name, in place of its members')."""
        x = np.zeros((self.n_runs, self.n_states))
        for name, sl in self._slices.items():
            x0 = np.asarray(self.graph.blocks[name].initial_state(), dtype=float)
            if x0.shape != (self.n_runs, sl.stop - sl.start):
                raise BlockError(
                    f"block {name!r}: initial_state() returned shape {x0.shape}, expected "
                    f"({self.n_runs}, {sl.stop - sl.start})"
                )
            x[:, sl] = x0
        linear = self.schedule.linear
        members = {m for g, ms in self.schedule.groups.items() if g not in linear for m in ms}
        z = {name: dict(b.initial_discrete()) for name, b in self.graph.blocks.items() if name not in members}
        z.update({name: ({} if name in linear else dict(g.initial_discrete())) for name, g in self._fused.items()})
        return x, z

    def run(
        self,
        duration: float,
        log: Iterable[str] = (),
        decimation: int = 1,
        observers: Iterable[Observer] = (),
        progress: Callable[[int, int], None] | None = None,
    ) -> SimulationResult:
        """Simulate ``duration`` seconds.

        Parameters
        ----------
        duration:
            Simulated time (s); rounded to a whole number of base steps.
        log:
            Signals ``block.port`` to record (as float32) every ``decimation`` base steps.
        observers:
            Callables ``f(k, t, signals)`` called after every major output pass (event detection at the full
            rate without logging everything).
        progress:
            Called as ``progress(k, n_steps)`` every few hundred steps.
        """
        if not np.isfinite(duration) or duration < 0:  # (before the count of steps, which NaN would not give)
            raise FesError(f"duration must be a non-negative number of seconds, got {duration!r}")
        n_steps = int(round(duration / self.h))
        decimation = max(1, int(decimation))
        log = list(dict.fromkeys(log))
        for name in log:
            self._check_signal(name)
        n_log = n_steps // decimation + 1
        N = self.n_runs
        observers = list(observers)
        blocks = self.graph.blocks
        h = self.h
        self._select_outputs(log, observers)
        # a linear subsystem nobody reads during the run is advanced many steps a call, writing its own logs
        ahead = self._ahead(observers)
        own_log, own_logs = (None, {}) if ahead is None else ahead[1].log_arrays(N, n_log)
        recorder = _Recorder({name: self._port(name).shape for name in log if name not in own_logs}, N, n_log)
        # what each call needs, resolved once (bound methods now: a wrapper installed on a block before the
        # run, such as the campaign's design guard, is what gets called)
        plan = self._plan(self.schedule.calls)
        if ahead is not None:
            plan = [entry for entry in plan if entry[0] != ahead[0]]
        stage_plan = self._plan(self.schedule.stage_calls)
        updates = []
        for name in self._updating:
            fused = self._fused.get(name)
            flat = None if fused is None else self._flat_inputs(fused)
            if flat is not None:
                updates.append((name, fused.update_flat, None, reader(flat), self._period[name], 2))
            elif fused is not None:
                inputs = tuple(self._inputs[b.name] for b in fused.members)
                updates.append((name, fused.update, None, inputs, self._period[name], 1))
            else:
                updates.append((name, blocks[name].update, self._slices.get(name), self._inputs[name],
                                self._period[name], 0))

        x, z = self.initial_state()
        # Placeholders: a block called for part of its outputs (port-level order) may read an input that is
        # computed later in the pass; none of the outputs of that call depends on it.
        sig: dict[tuple[str, str], np.ndarray] = {
            (name, p): np.zeros((N, *port.shape)) for name, b in blocks.items() for p, port in b.outputs.items()
        }
        view = SignalView(sig)
        diverged = np.zeros(N, dtype=bool)
        diverged_time = np.full(N, np.nan)
        diverged_signal = [""] * N
        diverged_source = [""] * N
        in_linear = {m for _, members in self._linear for m in members}
        stateful = [(name, sl) for name, sl in self._slices.items() if name not in self._own_rk4
                    and name not in in_linear]  # fmt: skip
        own_rk4 = [(name, self._slices[name]) for name in self._own_rk4]
        linear = [(self._fused[g], tuple(self._inputs[m] for m in members)) for g, members in self._linear]
        steps = None
        if ahead is not None:
            linear = []
            steps, ahead_inputs = ahead[1].steps(x), ahead[2]
        t0 = _time.perf_counter()

        t = 0.0
        try:
            with np.errstate(all="ignore"):
                self._pass(plan, 0.0, x, z, sig, major=0, check=True)
                for k in range(n_steps + 1):
                    t = k * h
                    if k:
                        self._pass(plan, t, x, z, sig, major=k, check=False)
                    if k % decimation == 0:
                        recorder.record(sig)
                    if steps is not None:
                        steps.take([{p: sig[src] for p, src in i} for i in ahead_inputs],
                                   k // decimation if k % decimation == 0 else -1)
                        if steps.full or k == n_steps:
                            runs, at = steps.advance(own_log, last=k == n_steps)
                            steps.states_into(x)
                            if runs.size:
                                bad = np.zeros(N, dtype=bool)
                                bad[runs] = True
                                when = np.zeros(N)
                                when[runs] = (at + 1) * h
                                self._mark_diverged(bad, diverged, diverged_time, diverged_signal, x, when)
                    for obs in observers:
                        obs(k, t, view)
                    if progress is not None and k % 256 == 0:
                        progress(k, n_steps)
                    if k == n_steps:
                        break
                    # Discrete updates from the major-pass signals, applied after the integration.
                    z_next = {}
                    for name, update, sl, inputs, period, fused in updates:
                        if k % period == 0:
                            if fused == 2:  # a fused group called with flat lists (``inputs`` their reader)
                                z_next[name] = update(t, z[name], inputs(sig))
                            elif fused:
                                z_next[name] = update(t, z[name], [{p: sig[src] for p, src in i} for i in inputs])
                            else:
                                z_next[name] = update(t, x[:, sl] if sl is not None else None, z[name],
                                                      {p: sig[src] for p, src in inputs})
                    if stateful or own_rk4 or linear:
                        x = self._step(t, x, z, sig, stage_plan, stateful, own_rk4, linear)
                        # One sum is finite where every state is (a NaN or an infinity makes it so, or an overflow,
                        # after which the per-run check finds nothing); the per-run check runs only then.
                        if not math.isfinite(_total(x, axis=None)):
                            bad = ~np.isfinite(x).all(axis=1)
                            new = bad & ~diverged
                            self._mark_diverged(bad, diverged, diverged_time, diverged_signal, x, t + h)
                            self._trace_sources(new, diverged_signal, diverged_source, sig)
                    z.update(z_next)
        except FesError:
            raise
        except Exception as exc:  # a plugin's block raised: the block, the time, the plugin's file and line
            if not from_user_code(exc):
                raise  # in FES's own code: a bug, with its traceback
            block = _block_in(exc)
            what = f"block {block.name!r} ({block.type_name})" if block is not None else "the simulation (an observer?)"
            raise BlockError(f"{what} raised {raised(exc)} at t = {t:g} s") from None
        logs = recorder.finish()
        if own_logs:
            logs = {name: logs[name] if name in logs else np.ascontiguousarray(own_logs[name]) for name in log}
        wall = _time.perf_counter() - t0
        if progress is not None:
            progress(n_steps, n_steps)
        return SimulationResult(
            time=np.arange(n_log) * (h * decimation),
            signals=logs,
            run_indices=self._run_indices(),
            diverged=diverged,
            diverged_time=diverged_time,
            diverged_signal=diverged_signal,
            diverged_source=diverged_source,
            base_step=h,
            n_steps=n_steps,
            wall_time=wall,
            final_state=x,
        )

    # ------------------------------------------------------------------------------------------------------
    def _u(self, name: str, sig) -> dict[str, np.ndarray]:
        return {p: sig[src] for p, src in self._inputs[name]}

    def _select_outputs(self, log, observers) -> None:
        """Tell the linear subsystems and the blocks that select their outputs which ones someone reads: a
        wire from outside, the log, the observers (all of them, unless each says what it reads)."""
        observed = set()
        for obs in observers:
            names = getattr(obs, "signals", None)
            if names is None:
                observed = None
                break
            for name in names:
                self._check_signal(name)
            observed.update(split_signal(name) for name in names)
        read = None if observed is None else observed | {split_signal(name) for name in log}
        for g, members in self._linear:  # a linear subsystem computes the outputs read outside it
            inside = set(members)
            wired = {src for (dst, _), src in self.graph.wires.items() if src[0] in inside and dst not in inside}
            self._fused[g].select_outputs(None if read is None else wired | read)
        wired = set(self.graph.wires.values())
        #: block -> the ports it computes (blocks that select their outputs)
        self._selected = {}
        for name, b in self.graph.blocks.items():
            if type(b).select_outputs is not Block.select_outputs:
                ports = None if read is None else {p for (bn, p) in wired | read if bn == name}
                b.select_outputs(ports)
                if ports is not None:
                    self._selected[name] = ports

    def _ahead(self, observers):
        """The graph's linear subsystem as (group name, subsystem, inputs per member) where it can be advanced
        many steps a call (:meth:`fes.graph.linear.LinearSubsystem.steps`): no block outside it reads it and
        no observer watches the run; else None."""
        if len(self._linear) != 1 or observers:
            return None
        g, members = self._linear[0]
        inside = set(members)
        if any(src[0] in inside and dst not in inside for (dst, _), src in self.graph.wires.items()):
            return None
        return g, self._fused[g], tuple(self._inputs[m] for m in members)

    def _flat_inputs(self, group) -> tuple | None:
        """The signal keys of a fused group's inputs, member by member, where it takes flat lists (None where
        it takes a dict per member)."""
        ports = getattr(group, "input_ports", ())
        if not ports:
            return None
        keys = []
        for b in group.members:
            wired = dict(self._inputs[b.name])
            for p in ports:
                if p not in wired:
                    raise BlockError(f"block {b.name!r} ({b.type_name}): input {p!r} is not connected")
                keys.append(wired[p])
        return tuple(keys)

    def _plan(self, calls: tuple[Call, ...]) -> list[tuple]:
        """Per call: (name, output method, state slice, inputs, (signal key, port) pairs, period, held, kind),
        kind 0 for a block, 1 for a fused group, 2 for a linear subsystem, 3 for a fused group called with flat
        lists (inputs a reader of the signal keys, :func:`reader`; outputs (signal key, index) pairs)."""
        blocks = self.graph.blocks
        plan = []
        for c in calls:
            group = self._fused.get(c.block) if c.members else None
            flat = None if group is None else self._flat_inputs(group)  # a linear subsystem names no ports
            if flat is not None:
                ports = group.output_ports
                at = {b.name: i * len(ports) for i, b in enumerate(group.members)}
                outs = tuple(((m, p), at[m] + ports.index(p)) for m, ps in c.members for p in ps)
                plan.append((c.block, group.output_flat, None, reader(flat), outs, self._period[c.block], True, 3))
                continue
            if c.members:
                linear = c.block in self.schedule.linear
                plan.append((c.block, self._fused[c.block].output, None,
                             tuple(self._inputs[m] for m, _ in c.members),
                             tuple(tuple(((m, p), p) for p in ps) for m, ps in c.members),
                             self._period[c.block], not linear, 2 if linear else 1))  # fmt: skip
            else:
                b = blocks[c.block]
                ports = [p for p in c.ports if p in self._selected.get(c.block, b.outputs)]
                plan.append((c.block, b.output, self._slices.get(c.block), self._inputs[c.block],
                             tuple(((c.block, p), p) for p in ports), self._period[c.block], b.held, 0))
        return plan

    def _pass(self, plan, t, x, z, sig, major: int | None, check: bool) -> None:
        """Evaluate the calls of ``plan`` in order; at a major step, held blocks only at their sample hits."""
        for name, output, sl, inputs, outs, period, held, fused in plan:
            if major is not None and held and major % period:
                continue
            if fused == 3:  # a fused group, flat lists in and out (``inputs`` their reader)
                res = output(t, z[name], inputs(sig))
                if check:
                    self._check_flat(name, res)
                for key, i in outs:
                    sig[key] = res[i]
                continue
            if fused == 2:  # a linear subsystem: the outputs it was asked for
                res = output(x, [{p: sig[src] for p, src in i} for i in inputs])
                for out, keys in zip(res, outs):
                    for key, p in keys:
                        if p in out:
                            sig[key] = out[p]
                continue
            if fused:
                res = output(t, z[name], [{p: sig[src] for p, src in i} for i in inputs])
                if check:
                    self._check_fused(name, res)
                for out, keys in zip(res, outs):
                    for key, p in keys:
                        sig[key] = out[p]
                continue
            xs = None if sl is None else x if sl is self._whole else x[:, sl]
            out = output(t, xs, z[name], {p: sig[src] for p, src in inputs})
            if check:
                self._check_outputs(self.graph.blocks[name], [p for _, p in outs], out)
            for key, p in outs:
                sig[key] = out[p]

    def _step(self, t, x, z, sig, stage_plan, stateful, own_rk4, linear=()):
        """The state at ``t + h``: the engine's RK4 over ``stateful``, the blocks' own over ``own_rk4`` and the
        linear subsystems' RK4 map over theirs."""
        if not own_rk4 and not linear:
            return self._rk4(t, x, z, sig, stage_plan, stateful)
        blocks = self.graph.blocks
        x_next = self._rk4(t, x, z, sig, stage_plan, stateful) if stateful else None
        for name, sl in own_rk4:
            b = blocks[name]
            xs = b.integrate(t, self.h, x if sl is self._whole else x[:, sl], z[name], self._u(name, sig))
            if xs is None:  # the block declined this step: the engine's RK4 of its columns alone
                xs = self._rk4(t, x, z, sig, (), [(name, sl)])[:, sl]
            if x_next is None:
                if (sl is self._whole and type(xs) is np.ndarray and xs.dtype == np.float64 and xs.shape == x.shape
                        and xs is not x):
                    x_next = xs  # the block holds the whole state (RCAM alone): its new array is the state
                    continue
                x_next = np.empty_like(x)
            x_next[:, sl] = xs
        if x_next is None:
            x_next = np.empty_like(x)
        for sub, inputs in linear:
            sub.step(x, [{p: sig[src] for p, src in i} for i in inputs], x_next)
        return x_next

    def _rk4(self, t, x, z, sig, stage_plan, stateful):
        h = self.h
        k1 = self._derivatives(t, x, z, sig, stateful)
        x2 = x + (0.5 * h) * k1
        self._pass(stage_plan, t + 0.5 * h, x2, z, sig, major=None, check=False)
        k2 = self._derivatives(t + 0.5 * h, x2, z, sig, stateful)
        x3 = x + (0.5 * h) * k2
        self._pass(stage_plan, t + 0.5 * h, x3, z, sig, major=None, check=False)
        k3 = self._derivatives(t + 0.5 * h, x3, z, sig, stateful)
        x4 = x + h * k3
        self._pass(stage_plan, t + h, x4, z, sig, major=None, check=False)
        k4 = self._derivatives(t + h, x4, z, sig, stateful)
        return x + (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)

    def _derivatives(self, t, x, z, sig, stateful) -> np.ndarray:
        # zeros: the columns of blocks that integrate themselves stay put in these stages
        dx = np.empty_like(x) if len(stateful) == len(self._slices) else np.zeros_like(x)
        blocks = self.graph.blocks
        for name, sl in stateful:
            dx[:, sl] = blocks[name].derivative(t, x[:, sl], z[name], self._u(name, sig))
        return dx

    def _mark_diverged(self, bad, diverged, diverged_time, diverged_signal, x, t) -> None:
        """Mark the runs ``bad`` that had not diverged yet, at time ``t`` (s; or per run, an (n_runs,) array),
        naming the first state of ``x`` not finite."""
        new = np.flatnonzero(bad & ~diverged)
        for i in new:
            diverged[i] = True
            diverged_time[i] = t if np.ndim(t) == 0 else t[i]
            row = x[i]
            for name, sl in self._slices.items():
                cols = np.flatnonzero(~np.isfinite(row[sl]))
                if cols.size:
                    diverged_signal[i] = f"{name}.state[{int(cols[0])}]"
                    break

    def _trace_sources(self, new, diverged_signal, source, sig) -> None:
        """For the runs ``new`` that diverged in this step, the output their non-finite value came from (a
        plugin's block fed the aircraft a NaN, say). The step's signals were computed from a finite state, so
        of the blocks the diverged one reads from, directly or not, the first in the schedule's order whose
        output is not finite while its inputs all are made it. Only the step a run diverges in pays for this."""
        order = [(m, ps) for c in self.schedule.calls for m, ps in (c.members or ((c.block, c.ports),))]
        finite = lambda key, i: bool(np.isfinite(sig[key][i]).all())  # noqa: E731
        upstream = {}
        for i in np.flatnonzero(new):
            block = diverged_signal[i].partition(".")[0]
            if block not in upstream:
                upstream[block] = self._upstream(block)
            for name, ports in order:
                if name not in upstream[block]:
                    continue
                bad_port = next((p for p in ports if not finite((name, p), i)), None)
                if bad_port is not None and all(finite(src, i) for _, src in self._inputs[name]):
                    source[i] = f"{name}.{bad_port}"
                    break

    def _upstream(self, block: str) -> set[str]:
        """``block`` and every block it reads from, directly or through others."""
        seen, todo = {block}, [block]
        while todo:
            for _, (src, _) in self._inputs.get(todo.pop(), ()):
                if src not in seen:
                    seen.add(src)
                    todo.append(src)
        return seen

    def _check_outputs(self, b: Block, ports, out) -> None:
        if not isinstance(out, Mapping):
            raise BlockError(f"block {b.name!r} ({b.type_name}): output() must return a dict, got {type(out).__name__}")
        for p in ports:
            if p not in out:
                raise BlockError(f"block {b.name!r} ({b.type_name}): output() did not return port {p!r}")
            v = out[p]
            want = (self.n_runs, *b.outputs[p].shape)
            if not isinstance(v, np.ndarray) or v.shape != want:
                got = getattr(v, "shape", type(v).__name__)
                raise BlockError(f"block {b.name!r} ({b.type_name}): output {p!r} has shape {got}, expected {want}")
            if v.dtype.kind not in "fb":
                raise BlockError(f"block {b.name!r} ({b.type_name}): output {p!r} has dtype {v.dtype}, expected float")

    def _check_fused(self, name: str, res) -> None:
        members = self._fused[name].members
        if not isinstance(res, (list, tuple)) or len(res) != len(members):
            raise BlockError(f"fused group {name!r}: output() must return one dict per member ({len(members)})")
        for b, out in zip(members, res):
            self._check_outputs(b, list(b.outputs), out)

    def _check_flat(self, name: str, res) -> None:
        group = self._fused[name]
        members, ports = group.members, group.output_ports
        if not isinstance(res, (list, tuple)) or len(res) != len(members) * len(ports):
            raise BlockError(f"fused group {name!r}: output_flat() must return {len(ports)} arrays per member "
                             f"({len(members) * len(ports)})")
        for i, b in enumerate(members):
            self._check_outputs(b, list(ports), dict(zip(ports, res[i * len(ports):(i + 1) * len(ports)])))

    def _check_signal(self, name: str) -> None:
        try:
            self._port(name)
        except (KeyError, ValueError):
            raise FesError(
                f"cannot log {name!r}: no such output. Outputs are block.port; blocks: {', '.join(self.graph.blocks)}"
            ) from None

    def _port(self, name: str):
        b, p = split_signal(name)
        return self.graph.blocks[b].outputs[p]

    def _run_indices(self) -> np.ndarray:
        for b in self.graph.blocks.values():
            return np.asarray(b.ctx.run_indices, dtype=np.int64) if len(b.ctx.run_indices) else np.arange(self.n_runs)
        return np.zeros(0, dtype=np.int64)


#: the size of a transparent huge page on x86-64 and arm64 Linux (bytes)
_HUGE_PAGE = 2 << 20


def _log_arrays(shapes: Mapping[str, tuple[int, ...]]) -> dict[str, np.ndarray]:
    """Uninitialised float32 arrays of ``shapes``, consecutive in one buffer, each on a cache line of its own.

    Every page of the logs is written during the simulation, so each costs the kernel a fault and its
    zeroing. A buffer of some megabytes is therefore a mapping whose pages the kernel makes present in one
    call (:func:`_populated`). The 430 MB of 512 runs logged for 60 s took 0.20 s that way here, against
    0.31 s in 105,000 faults on 4 KiB pages, and 0.07 to 0.64 s in a new process on the huge pages that
    numpy asks for (the kernel compacts memory to find them); the 1.7 GB of 2,048 runs about 1.0 s, against
    0.9 to 3.1 s on huge pages. A later run of the process takes such a mapping again once the earlier run's
    logs are gone (:class:`_SpareLogs`, up to 128 MB): the plant grid's 113 MB took 35 to 55 ms to populate
    each run. Where there is no such mapping (not Linux), it is one array on a 2 MiB boundary, so that the
    kernel can back the whole of it with huge pages. (The buffer lives as long as any of its logs.)
    """
    sizes = [-(-int(np.prod(shape, dtype=int)) // 16) * 16 for shape in shapes.values()]  # whole 64-byte lines
    big = 4 * sum(sizes) >= 2 * _HUGE_PAGE
    raw = None
    if big:
        raw = _SPARE.take(sum(sizes))
        if raw is None:
            raw = _populated(sum(sizes))
            _SPARE.keep(raw)
    align = 64  # (bytes) a cache line; a mapping starts on a page
    if raw is None:
        align = _HUGE_PAGE if big else 64
        raw = np.empty(sum(sizes) + align // 4, dtype=np.float32)
    start = (-raw.ctypes.data % align) // 4
    out = {}
    for (name, shape), size in zip(shapes.items(), sizes):
        out[name] = raw[start:start + int(np.prod(shape, dtype=int))].reshape(shape)
        start += size
    return out


class _SpareLogs:
    """The mappings of the latest runs' logs (:func:`_populated`), for a later run of this process to write its
    logs into once nothing holds them any more (its results let go): the kernel's population of a new
    mapping, some 0.4 ms a megabyte here (4 KiB pages faulted, zeroed and mapped), is paid once, not in every
    run (a campaign's chunks, the rounds of a sweep). Mappings of up to :attr:`MAX_BYTES` are kept, the latest
    :attr:`COUNT`; a run takes one of its size to twice its size.

    A mapping is free once the array made on it is gone (a weak reference tells): every view of the logs, and
    every array or buffer made from one, holds that array, so nothing can still read the memory."""

    MAX_BYTES = 128 << 20
    COUNT = 2

    def __init__(self):
        self._kept: list[tuple[object, weakref.ref]] = []  # (the mapping, the array on it)
        self._pid = os.getpid()
        self._lock = threading.Lock()

    def take(self, size: int) -> np.ndarray | None:
        """A float32 array (size,) on a kept mapping of ``size`` to ``2 size`` that nothing holds; else None."""
        with self._lock:
            if self._pid != os.getpid():  # a forked process: the parent's pages, copied on the first write
                self._kept, self._pid = [], os.getpid()
            for i, (pages, ref) in enumerate(self._kept):
                if ref() is None and size <= len(pages) // 4 <= 2 * size:
                    raw = np.frombuffer(pages, dtype=np.float32)
                    self._kept[i] = (pages, weakref.ref(raw))
                    return raw[:size]
        return None

    def keep(self, raw: np.ndarray | None) -> None:
        """Keep the mapping of ``raw`` (a new array of :func:`_populated`) for later runs, dropping the oldest
        beyond :attr:`COUNT` (unmapped once its array is gone)."""
        if raw is None or raw.nbytes > self.MAX_BYTES:
            return
        with self._lock:
            self._kept = [(raw.base.obj, weakref.ref(raw)), *self._kept][: self.COUNT]


_SPARE = _SpareLogs()


def _populated(size: int) -> np.ndarray | None:
    """float32 (size,) on a private anonymous mapping whose pages the kernel has made present (zeroed) in the
    call, Linux's ``MAP_POPULATE``; None where the platform has no such flag or the mapping fails."""
    import mmap

    flag = getattr(mmap, "MAP_POPULATE", None)
    if flag is None:
        return None
    try:
        pages = mmap.mmap(-1, 4 * size, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS | flag)
    except (OSError, ValueError):
        return None
    return np.frombuffer(pages, dtype=np.float32)  # (the array holds the mapping, unmapped with its last view)


class _Recorder:
    """The logged signals: float32 arrays (n_runs, T, *shape), filled a block of samples at a time.

    Each sample is first written time-major into a small staging buffer, and a full block is then copied into
    the run-major logs in one pass, run by run: writing one column of a run-major array per sample would
    touch a cache line (and, on first use, a page) per run and signal.

    The staging buffer is one float32 array (BLOCK, width): a sample's row holds every signal's values side
    by side (signal after signal, each run-major), so a sample is staged by one ``np.concatenate`` into
    the row (numpy's cast to float32, as an assignment does). The row length is padded to an odd number of
    cache lines: the block copy reads a column of rows (one run's samples) and, with a row stride a multiple
    of 4 KiB, all of those lines would fall in one set of the L1 cache and evict each other.
    """

    #: samples per block: 16 float32 are a cache line of a run's log. With 2,048 runs and 54 signals the copy of
    #: a block took 145 us a sample against 215 with 32 on huge pages (the staged block, 7 MB instead of 14,
    #: stays nearer in the caches)
    BLOCK = 16
    #: up to 4 times as many where the staged block stays within STAGE_BYTES: on 4 KiB pages the copy costs a
    #: TLB miss per run and signal, whatever the block (512 runs, 54 signals: 37-41 us a step with 16 samples,
    #: 23-27 with 48, the staging no slower; 2,048 runs in each of two processes at once, the record and the
    #: copy 201-206 us a step with 16 samples, 8 MiB staged, and 176-178 with 64, 28 MiB)
    MAX_BLOCK = 64
    STAGE_BYTES = 32 << 20
    _LINE = 16  # float32 per 64-byte cache line

    def __init__(self, shapes: Mapping[str, tuple[int, ...]], n_runs: int, n_log: int):
        from .. import kernels

        self.logs = _log_arrays({name: (n_runs, n_log, *shape) for name, shape in shapes.items()})
        self._keys = [split_signal(name) for name in shapes]
        self._read = reader(tuple(self._keys))
        sizes = [n_runs * int(np.prod(shape, dtype=int)) for shape in shapes.values()]
        self._width = int(sum(sizes))
        lines = -(-self._width // self._LINE)
        lines += 1 - lines % 2  # odd: consecutive rows start in different cache sets
        b = min(self._block_samples(lines * self._LINE * 4), max(n_log, 1))
        self._rows = np.empty((b, lines * self._LINE), dtype=np.float32)
        #: per signal: its staging columns as (B, n_runs, *shape); and for the block copy, the columns as
        #: (B, n_runs, size), the log as (n_runs, T, size), and both as shaped
        self._stage = {}
        self._copies = []
        start = 0
        for (name, shape), size in zip(shapes.items(), sizes):
            cols = self._rows[:, start:start + size]
            start += size
            self._stage[name] = cols.reshape(b, n_runs, *shape)
            log = self.logs[name]
            self._copies.append((cols.reshape(b, n_runs, -1), log.reshape(n_runs, n_log, -1), self._stage[name], log))
        #: signals whose values are not (n_runs,) arrays: staged flattened (a view, or a copy if strided)
        self._flat = [len(shape) > 0 for shape in shapes.values()]
        self._any_flat = any(self._flat)
        self._shapes = [(n_runs, *shape) for shape in shapes.values()]
        self._block = b
        self._j0 = 0
        self._fill = 0
        self._copy = None
        if kernels.enabled() and shapes:
            from ..kernels.engine import stage_into

            self._copy = stage_into

    @classmethod
    def _block_samples(cls, row_bytes: int) -> int:
        """Samples per staged block for rows of ``row_bytes``: BLOCK, or a multiple of it up to MAX_BLOCK that
        keeps the block within STAGE_BYTES."""
        fit = cls.STAGE_BYTES // max(1, cls.BLOCK * row_bytes)
        return cls.BLOCK * max(1, min(cls.MAX_BLOCK // cls.BLOCK, fit))

    def record(self, sig) -> None:
        if self._fill == self._block:
            self._flush()
        i = self._fill
        if not self._keys:
            self._fill = i + 1
            return
        values = self._read(sig)
        if [v.shape for v in values] == self._shapes:  # a list compared in C: 40 % faster than a generator
            if self._any_flat:
                values = [v.reshape(-1) if flat else v for v, flat in zip(values, self._flat)]
            np.concatenate(values, out=self._rows[i, : self._width], casting="unsafe")
        else:  # a value of another shape (broadcast to the port's): one signal at a time
            for stage, v in zip(self._stage.values(), values):
                stage[i] = v
        self._fill = i + 1

    def _flush(self) -> None:
        n = self._fill
        j0 = self._j0
        for stage, log, shaped, full in self._copies:
            if self._copy is not None:
                self._copy(stage, n, log, j0)
            else:
                full[:, j0:j0 + n] = np.swapaxes(shaped[:n], 0, 1)
        self._j0 = j0 + n
        self._fill = 0

    def finish(self) -> dict[str, np.ndarray]:
        if self._fill:
            self._flush()
        return self.logs
