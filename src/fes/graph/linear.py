"""Linear subsystems: continuous linear blocks integrated together by the RK4 map of their composite system.

Where every signal that varies inside the RK4 stages comes from blocks that describe themselves as affine
time-invariant systems (:meth:`fes.graph.block.Block.linear_form`: the first-order lag, the state space, the
transfer function, gains, sums, mux and demux), those blocks form one linear subsystem: per run,

    dx/dt = A x + B w + c,    y = C x + D w + e

with ``x`` their states, ``w`` the signals they read from the rest of the graph (held over the step, since
nothing outside the subsystem varies in the stages) and ``y`` all their outputs. Classic RK4 applied to it
with ``w`` held is exactly the map

    x[k+1] = M x[k] + h P (B w + c),    P = I + Z/2 + Z^2/6 + Z^3/24,  M = I + Z P,  Z = h A

(the four stages summed in closed form), so the engine advances the subsystem in one compiled call per step
and evaluates all its outputs in one more, instead of the four stage passes over every block. The result is
RK4's, to rounding: the sums run in another order than the blocks' own, so the numbers agree with the
stage-by-stage engine to some 1e-15 relative, not bit for bit. Every product over the run axis is a fixed
elementwise sum per run, so a run gives the same bits alone or inside a batch.

The engine forms a subsystem only on the compiled path (:mod:`fes.kernels`) and only where it covers every
stage-varying call and every state the engine integrates itself (one subsystem per graph, or none); blocks
that integrate themselves (RCAM) are outside it. Linear blocks without states that feed only the subsystem,
from signals that do not depend on it (gains and muxes between a source and the plants), join it.

Where nothing reads the subsystem during the run (no block outside it, no observer: the plant grid's plants
under a doublet, only logged), the engine advances it many steps a call (:class:`Steps`): it gathers each
major step's inputs, then one compiled call computes a tile of runs over all of them, the tile's matrices
staying in the cache instead of streaming from memory once a step, and writes the logged outputs itself.
The sums are those of the step-by-step path, in the same order: the same bits.
"""

from __future__ import annotations

import numpy as np

from .block import Block, LinearForm
from .graph import Graph
from .schedule import Schedule


def subsystem_members(graph: Graph, sched: Schedule, stateful: list[str]) -> tuple[str, ...] | None:
    """The blocks of the graph's linear subsystem, or None: every block of a stage-varying call and every
    block in ``stateful`` (those the engine's RK4 integrates), if each of them is linear, continuous (not held,
    no sample time) and time-invariant."""
    names = list(dict.fromkeys([c.block for c in sched.calls if c.stage_varying and not c.members] + stateful))
    if not names or not all(_linear(graph.blocks[name]) for name in names):
        return None
    return tuple(_with_feeders(graph, names))


def _linear(b: Block) -> bool:
    return (not b.held and b.sample_time is None and not b.time_varying
            and type(b).linear_form is not Block.linear_form and b.linear_form() is not None)


def _with_feeders(graph: Graph, names: list[str]) -> list[str]:
    """``names`` and the linear blocks without states that feed only them, from signals that do not depend on
    them (the plant grid's mux and gains between a source and its plants): their outputs come with the
    subsystem's, and their input is its input, one signal instead of several; never a block downstream of the
    subsystem, which would put the subsystem's inputs after its outputs."""
    readers: dict[str, set[str]] = {}
    for (dst, _), (src, _) in graph.wires.items():
        readers.setdefault(src, set()).add(dst)
    downstream, todo = set(names), list(names)
    while todo:
        for dst in readers.get(todo.pop(), ()):
            if dst not in downstream:
                downstream.add(dst)
                todo.append(dst)
    members = set(names)
    grown = True
    while grown:
        grown = False
        for name, b in graph.blocks.items():
            if (name not in members and name not in downstream and not b.n_states and readers.get(name)
                    and readers[name] <= members and _linear(b)):
                members.add(name)
                grown = True
    return [name for name in graph.blocks if name in members and name not in names] + names


def _mm(A, B):
    """Per-run products ``A[r] @ B[r]`` as fixed elementwise sums (leading sizes 1 or R broadcast)."""
    R = max(A.shape[0], B.shape[0])
    out = np.zeros((R, A.shape[1], B.shape[2]))
    for k in range(A.shape[2]):
        out = out + A[:, :, k, None] * B[:, None, k, :]
    return out


def _mv(A, v):
    R = max(A.shape[0], v.shape[0])
    out = np.zeros((R, A.shape[1]))
    for k in range(A.shape[2]):
        out = out + A[:, :, k] * v[:, k, None]
    return out


def _size(port) -> int:
    return int(np.prod(port.shape, dtype=int))


class LinearSubsystem:
    """The composite of ``members`` (see the module docstring): outputs and the RK4 step, for all runs.

    Parameters
    ----------
    graph:
        The graph.
    members:
        The member blocks' names.
    calls:
        The unfused schedule's calls, for the order in which member outputs depend on one another.
    slices:
        The engine's state columns of each block.
    h:
        The base step (s).
    """

    def __init__(self, graph: Graph, members: tuple[str, ...], calls, slices: dict[str, slice], h: float):
        blocks = graph.blocks
        self.members = [blocks[m] for m in members]
        self.names = tuple(members)
        index = {m: i for i, m in enumerate(members)}
        forms: dict[str, LinearForm] = {m: blocks[m].linear_form() for m in members}
        # the states: each member's columns of the engine's state, in member order
        cols, offset, own = [], 0, {}
        for m in members:
            sl = slices.get(m)
            k = 0 if sl is None else sl.stop - sl.start
            own[m] = (offset, k)
            if k:
                cols.extend(range(sl.start, sl.stop))
            offset += k
        self.cols = np.asarray(cols, dtype=np.int64)
        nx = offset
        # the inputs from outside: one slot per source signal
        ext: dict[tuple[str, str], tuple[int, int]] = {}
        self._gather: list[tuple[int, str, int, int]] = []  # (member index, port, offset, size)
        for m in members:
            b = blocks[m]
            for p, port in b.inputs.items():
                src = graph.wires[(m, p)]
                if src[0] in index or src in ext:
                    continue
                size = _size(port)
                ext[src] = (sum(s for _, s in ext.values()), size)
                self._gather.append((index[m], p, ext[src][0], size))
        nw = sum(s for _, s in ext.values())
        self.n_w = nw

        def R(*arrays):
            return max(a.shape[0] for a in arrays)

        # the outputs, port by port in dependency order: y = Yx x + Yw w + yc
        Y: dict[tuple[str, str], tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

        def input_rows(m, allow_missing_rows=None):
            """Rows of the member's input vector as (Ux, Uw, uc), the unknown ones (not computed yet) zero."""
            b, rows = blocks[m], []
            missing = []
            for p, port in b.inputs.items():
                src = graph.wires[(m, p)]
                size = _size(port)
                if src[0] in index:
                    got = Y.get(src)
                    if got is None:
                        missing.append((p, size))
                        got = (np.zeros((1, size, nx)), np.zeros((1, size, nw)), np.zeros((1, size)))
                    rows.append(got)
                else:
                    o, _ = ext[src]
                    Uw = np.zeros((1, size, nw))
                    Uw[0, np.arange(size), o + np.arange(size)] = 1.0
                    rows.append((np.zeros((1, size, nx)), Uw, np.zeros((1, size))))
            r = R(*(x for row in rows for x in row)) if rows else 1
            Ux = np.concatenate([np.broadcast_to(a, (r, *a.shape[1:])) for a, _, _ in rows], axis=1) if rows \
                else np.zeros((1, 0, nx))
            Uw = np.concatenate([np.broadcast_to(a, (r, *a.shape[1:])) for _, a, _ in rows], axis=1) if rows \
                else np.zeros((1, 0, nw))
            uc = np.concatenate([np.broadcast_to(a, (r, *a.shape[1:])) for _, _, a in rows], axis=1) if rows \
                else np.zeros((1, 0))
            return Ux, Uw, uc, missing

        def select(m):
            """E (1, k, nx): the member's own states out of x."""
            o, k = own[m]
            E = np.zeros((1, k, nx))
            E[0, np.arange(k), o + np.arange(k)] = 1.0
            return E

        for c in calls:
            if c.block not in index or c.members:
                continue
            m, b, F = c.block, blocks[c.block], forms[c.block]
            Ux, Uw, uc, missing = input_rows(m)
            starts = np.cumsum([0] + [_size(port) for port in b.outputs.values()])
            rows_of = {p: np.arange(starts[i], starts[i + 1]) for i, p in enumerate(b.outputs)}
            in_starts = np.cumsum([0] + [_size(port) for port in b.inputs.values()])
            in_rows = {p: np.arange(in_starts[i], in_starts[i + 1]) for i, p in enumerate(b.inputs)}
            for p in c.ports:
                rows = rows_of[p]
                Cp, Dp, gp = F.C[:, rows, :], F.D[:, rows, :], F.g[:, rows]
                for q, _ in missing:
                    if np.any(Dp[:, :, in_rows[q]] != 0):
                        raise ValueError(f"{m}: output {p} reads input {q} directly, against its feedthrough")
                Yx = _mm(Cp, select(m)) + _mm(Dp, Ux)
                Y[(m, p)] = (Yx, _mm(Dp, Uw), _mv(Dp, uc) + gp)
        # the states' rates, once every output is known
        A_rows, B_rows, c_rows = [], [], []
        for m in members:
            o, k = own[m]
            if not k:
                continue
            F = forms[m]
            Ux, Uw, uc, missing = input_rows(m)
            if missing:  # pragma: no cover - every member output is computed above
                raise ValueError(f"{m}: inputs {missing} unknown")
            A_rows.append(_mm(F.A, select(m)) + _mm(F.B, Ux))
            B_rows.append(_mm(F.B, Uw))
            c_rows.append(_mv(F.B, uc) + F.f)
        r = R(*A_rows, *B_rows, *c_rows) if A_rows else 1
        A = np.concatenate([np.broadcast_to(a, (r, *a.shape[1:])) for a in A_rows], axis=1) if A_rows \
            else np.zeros((1, 0, 0))
        Bw = np.concatenate([np.broadcast_to(a, (r, *a.shape[1:])) for a in B_rows], axis=1) if B_rows \
            else np.zeros((1, 0, nw))
        cc = np.concatenate([np.broadcast_to(a, (r, *a.shape[1:])) for a in c_rows], axis=1) if c_rows \
            else np.zeros((1, 0))
        # RK4's map for a held w: x+ = (I + Z P) x + h P (Bw w + c), P = I + Z/2 + Z^2/6 + Z^3/24, Z = h A
        eye = np.eye(nx)[None]
        Z = h * A
        P = eye + _mm(Z, eye / 2.0 + _mm(Z, eye / 6.0 + Z / 24.0))
        self._step_terms = _sparse(eye + _mm(Z, P), h * _mm(P, Bw), h * _mv(P, cc))
        # every member output, stacked: (p, ...) rows per port
        order = [(m, p) for m in members for p in blocks[m].outputs]
        r = R(*(a for key in order for a in Y[key]))

        def stacked(i):
            return np.concatenate([np.broadcast_to(Y[k][i], (r, *Y[k][i].shape[1:])) for k in order], axis=1)

        self._Y = (stacked(0), stacked(1), stacked(2))
        self._all_ports = []
        start = 0
        for m, p in order:
            port = blocks[m].outputs[p]
            size = _size(port)
            self._all_ports.append((index[m], p, start, size, port.shape))
            start += size
        self._none = np.empty((0, 0))
        from ..kernels.linear import sparse_affine

        self._sparse_affine = sparse_affine  # (an import in the step costs a microsecond or two)
        #: the engine state whose subsystem states ``_xs`` (n_states, n_runs) holds; the output call's inputs
        self._x_of, self._xs = None, None
        self._w_kept = None
        self._tiled = None  # the terms tiled for Steps, for the outputs selected
        self.select_outputs(None)

    def select_outputs(self, wanted) -> None:
        """Compute only the member outputs ``(block, port)`` in ``wanted`` (those read outside the subsystem,
        logged or observed), or all of them for None."""
        ports, rows, start = [], [], 0
        for mi, p, first, size, shape in self._all_ports:
            if wanted is None or (self.names[mi], p) in wanted:
                ports.append((mi, p, start, size, shape))
                rows.extend(range(first, first + size))
                start += size
        rows = np.asarray(rows, dtype=np.int64)
        Yx, Yw, yc = self._Y
        self._output_terms = _sparse(Yx[:, rows], Yw[:, rows], yc[:, rows])
        self._ports = ports
        self.n_y = start
        self._tiled = None

    def _w(self, u, keep: bool) -> np.ndarray:
        """The inputs from outside as (n_w, n_runs). The output call keeps them (``keep``) for the step of the
        same major step, which reads the same signal arrays: it takes them again if it gets those arrays."""
        arrays = [u[mi][p] for mi, p, _, _ in self._gather]
        kept, self._w_kept = self._w_kept, None
        if kept is not None and all(a is b for a, b in zip(arrays, kept[0])):
            return kept[1]
        w = self._gather_into(arrays, np.empty((self.n_w, self.members[0].n_runs)))
        if keep:
            self._w_kept = (arrays, w)
        return w

    def _gather_into(self, arrays, w: np.ndarray) -> np.ndarray:
        """The input ports' ``arrays`` (as :attr:`_gather` lists them) run-last into the first n_runs columns
        of ``w`` (n_w, >= n_runs); returns ``w``."""
        n = self.members[0].n_runs
        for (_, _, o, size), a in zip(self._gather, arrays):
            w[o:o + size, :n] = np.asarray(a, dtype=float).reshape(n, size).T
        return w

    def _apply(self, terms, x, u, rows: int, x_next):
        """``sparse_affine`` at the engine's state ``x``: its columns of the subsystem's states gathered run-last,
        unless ``x`` is the state this subsystem stepped to last (whose states it keeps so laid out)."""
        n = self.members[0].n_runs
        out = np.empty((rows, n))
        have = x is self._x_of
        xs = self._xs if have else np.empty((len(self.cols), n))
        self._sparse_affine(x, self.cols, self._w(u, keep=x_next is self._none), *terms, out, xs, x_next, have)
        if not have:
            self._x_of, self._xs = x, xs
        return out

    def output(self, x, u) -> list[dict[str, np.ndarray]]:
        """The members' outputs (those selected, :meth:`select_outputs`) at state ``x`` (the engine's, n_runs x
        n_states) and inputs ``u``."""
        n = self.members[0].n_runs
        y = self._apply(self._output_terms, x, u, self.n_y, self._none)
        out = [{} for _ in self.members]
        for mi, p, start, size, shape in self._ports:
            if shape == ():
                out[mi][p] = y[start]
            else:
                out[mi][p] = np.ascontiguousarray(y[start:start + size].T).reshape(n, *shape)
        return out

    def step(self, x, u, x_next) -> None:
        """Write the members' states at ``t + h`` into ``x_next`` (RK4 with ``u`` held)."""
        xs = self._apply(self._step_terms, x, u, len(self.cols), x_next)
        self._x_of, self._xs = x_next, xs  # (nothing else writes these columns of x_next)

    # -- many steps at a time, where nothing reads the subsystem during them ----------------------------------
    def log_arrays(self, n_runs: int, n_log: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """The float32 log of the selected outputs, (n_runs, n_log, n_y), that :class:`Steps` writes, and its
        part for each port as ``{"block.port": (n_runs, n_log, *shape)}`` (views)."""
        from .engine import _log_arrays

        Y = _log_arrays({"": (n_runs, n_log, self.n_y)})[""]
        return Y, {f"{self.names[mi]}.{p}": Y[:, :, start:start + size].reshape(n_runs, n_log, *shape)
                   for mi, p, start, size, shape in self._ports}

    def steps(self, x) -> "Steps":
        """The subsystem advanced from the engine's state ``x`` many steps a call (:class:`Steps`)."""
        from ..kernels.linear import TILE

        n = self.members[0].n_runs
        tiles = -(-n // TILE)
        if self._tiled is None:
            self._tiled = (_tiled(self._step_terms, tiles, TILE), _tiled(self._output_terms, tiles, TILE))
        self._x_of = self._xs = None
        return Steps(self, np.ascontiguousarray(x[:, self.cols].T), tiles * TILE)


class Steps:
    """A linear subsystem's states advanced by :func:`fes.kernels.linear.affine_steps`: the engine gives it
    each major step's inputs (:meth:`take`), and every ``length`` steps (:meth:`advance`) it computes their
    outputs, writing those logged into its log, and its states over them."""

    def __init__(self, sub: LinearSubsystem, xs: np.ndarray, width: int):
        from ..kernels.linear import affine_steps

        self._affine_steps = affine_steps
        n = xs.shape[1]
        self.sub, self.xs = sub, xs
        # a chunk's inputs: at most some 2 MB of them, the tiles' padding zero
        self.length = int(max(1, min(64, (2 << 20) // (8 * max(sub.n_w, 1) * width))))
        self.W = np.zeros((self.length, sub.n_w, width))
        self.log_rows = np.full(self.length, -1, dtype=np.int64)
        self.bad = np.full(n, -1, dtype=np.int64)
        self.taken = 0
        self.first_step = 0  # the major step of the chunk's first inputs

    def take(self, u, log_row: int) -> None:
        """The inputs of the next major step (``u`` per member, as :meth:`LinearSubsystem.output` takes them),
        and its row of the log (-1: not logged)."""
        s = self.taken
        self.sub._gather_into([u[mi][p] for mi, p, _, _ in self.sub._gather], self.W[s])
        self.log_rows[s] = log_row
        self.taken = s + 1

    @property
    def full(self) -> bool:
        return self.taken == self.length

    def advance(self, Y: np.ndarray, last: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """The outputs and states of the steps taken (the state after the last of them too, unless ``last``);
        returns the runs whose states stopped being finite and the step after which, as (runs, steps)."""
        m = self.taken
        if m:
            step, out = self.sub._tiled
            self.bad[:] = -1
            self._affine_steps(self.xs, self.W, m, not last, *step, *out, Y, self.log_rows, self.bad)
        runs = np.flatnonzero(self.bad >= 0)
        steps = self.first_step + self.bad[runs]
        self.first_step += m
        self.taken = 0
        self.log_rows[:] = -1
        return runs, steps

    def states_into(self, x: np.ndarray) -> None:
        """Write the subsystem's states into its columns of the engine's state ``x``."""
        x[:, self.sub.cols] = self.xs.T


def _sparse(Mx, Mw, c):
    """The terms of ``Mx x + Mw w + c`` (per run, R x p x ...) for :func:`fes.kernels.linear.sparse_affine`:
    the entries non-zero in some run (by row, then column: states, then inputs), each with one value for
    every run where all runs share it, and the constant (p, R) with the rows where it is non-zero somewhere."""
    R = max(Mx.shape[0], Mw.shape[0])
    M = np.concatenate([np.broadcast_to(Mx, (R, *Mx.shape[1:])), np.broadcast_to(Mw, (R, *Mw.shape[1:]))], axis=2)
    rows, cols = np.nonzero(np.any(M != 0, axis=0))  # row-major order: by row, then column
    v = M[:, rows, cols]  # (R, nnz)
    same = np.all(v == v[:1], axis=0)
    per_run = np.where(same, -1, np.cumsum(~same) - 1).astype(np.int64)
    vals = np.ascontiguousarray(v[:, ~same].T) if (~same).any() else np.zeros((0, 1))
    cT = np.ascontiguousarray(np.asarray(c, dtype=float).T)
    if cT.shape[1] > 1 and np.all(cT == cT[:, :1]):
        cT = np.ascontiguousarray(cT[:, :1])
    return (rows.astype(np.int64), cols.astype(np.int64), per_run, np.ascontiguousarray(v[0]), vals, cT,
            np.any(cT != 0, axis=1))


def _tiled(terms, tiles: int, tile: int):
    """:func:`_sparse`'s terms with the per-run values and the constant laid out by tiles of runs, (tiles, rows,
    tile), the padding zero (for :func:`fes.kernels.linear.affine_steps`)."""
    rows, cols, per_run, shared, vals, c, c_rows = terms

    def by_tiles(a):
        n = a.shape[1]
        out = np.zeros((a.shape[0], tiles * tile))
        out[:, :n] = a
        return np.ascontiguousarray(out.reshape(a.shape[0], tiles, tile).transpose(1, 0, 2))

    n = tiles * tile
    return (rows, cols, per_run, shared, by_tiles(vals) if vals.shape[0] else np.zeros((tiles, 0, tile)),
            by_tiles(c if c.shape[1] > 1 else np.broadcast_to(c, (c.shape[0], n))), c_rows)
