"""The flight-envelope grid's linear plants as an aircraft: one LTI plant per run, for the pseudo-linear assessment.

The seed paper assessed its filter "in a pseudo-linear fashion": linear plants at every flight condition of a
grid, driven through the benchmark's nonlinear actuator models. :class:`LtiGridAircraft` (record type
``aircraft.lti_grid``) is that plant. Each run picks a plant of the grid by its ``plant`` parameter (an index,
rounded to the nearest integer; a campaign sweeps every plant with a grid axis over it) and simulates

    dx/dt = A dx + B (u - u0),    y = y0 + C dx + D (u - u0),

``dx`` the deviation from that plant's trim and ``u`` the eight controls of RCAM (:data:`fes.aircraft.rcam.
CONTROL_NAMES`, from the actuators), in still air (the seed paper's assessment; the plants' gust columns are
not used). Its outputs have RCAM's names (every state, ``state``, the air data), absolute, so sensors and
control laws read it as they read RCAM.

The plants come from the grid record the block links in the role ``grid`` (trimmed and linearised in the
process, :func:`fes.analysis.envelope.build_plants`, once per process and grid), or from a plants file of
``fes plants`` (parameter ``file``, relative to the record's database file). The role ``aircraft`` names the
aircraft they linearise (its nominal constants give the file's trim outputs).

The initial condition ``initial.lti_grid`` (:func:`initial_lti_grid`) starts every run at its plant's trim:
the block's controls and outputs, and the same values under the linearised aircraft's id, where the control
laws look for the aircraft's trim.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import AssemblyError
from ..graph.block import Block, BlockContext, LinearForm, Params, register_block
from . import rcam

_CACHE: dict = {}


@dataclass
class Plants:
    """The linear plants of a grid with their trim: matrices (n_plants, ...) in the order of
    :mod:`fes.analysis.linearise` (inputs: the controls, then the gust velocity), trim controls ``u0`` (n, 8), trim
    state ``x0`` (n, 14) and trim outputs ``y0`` (n, 25, :data:`fes.aircraft.rcam.OUTPUT_NAMES`)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    x0: np.ndarray
    u0: np.ndarray
    y0: np.ndarray
    coordinates: np.ndarray
    source: str

    def __len__(self) -> int:
        return self.A.shape[0]


def _trim_outputs(state, controls, constants) -> np.ndarray:
    out = rcam.outputs(state, controls, constants)
    n = state.shape[0]
    return np.stack([np.broadcast_to(out[k], (n,)) for k in rcam.OUTPUT_NAMES], axis=1)


def _key(record) -> tuple:
    """A cache key for a record's nominal values."""
    items = []
    for name in sorted(record.parameters):
        v = record.parameters[name].value
        items.append((name, v if isinstance(v, str) else np.asarray(v, dtype=float).tobytes()))
    return (record.id, tuple(items))


def plants_from_grid(grid_record, aircraft_record) -> Plants:
    """The plants of a grid record for an aircraft record, trimmed and linearised (cached per process)."""
    key = ("grid", _key(grid_record), _key(aircraft_record))
    if key not in _CACHE:
        from ..analysis.envelope import Grid, build_plants

        c = rcam.RcamConstants.from_record(aircraft_record)
        ps = build_plants(c, Grid.from_record(grid_record))
        t, lin = ps.trim, ps.linear
        _CACHE[key] = Plants(lin.A, lin.B, lin.C, lin.D, t.state, t.controls,
                             _trim_outputs(t.state, t.controls, t.constants), ps.coordinates,
                             f"grid {grid_record.id}")
    return _CACHE[key]


def plants_from_file(path: Path, aircraft_record) -> Plants:
    """The plants of a ``fes plants`` HDF5 file; the aircraft record gives the constants of the trim outputs."""
    import h5py

    path = Path(path)
    st = path.stat() if path.is_file() else None
    if st is None:
        raise AssemblyError.single(f"{path}: no such plants file (write one with fes plants -o FILE.h5)")
    key = ("file", str(path.resolve()), st.st_mtime_ns, _key(aircraft_record))
    if key not in _CACHE:
        try:
            with h5py.File(path, "r") as f:
                if f.attrs.get("format") != "fes.plants":
                    raise AssemblyError.single(f"{path}: not a plants file of fes plants (format fes.plants)")
                A, B, C, D = (f["linear"][k][()] for k in "ABCD")
                x0, u0 = f["trim/state"][()], f["trim/controls"][()]
                coords = np.stack([f["coordinates"][k][()] for k in ("tas", "altitude", "mass", "xcg")], axis=1)
        except OSError as exc:
            raise AssemblyError.single(f"{path}: cannot be read as HDF5 ({exc})") from None
        c = rcam.RcamConstants.from_record(aircraft_record).at(mass=coords[:, 2], xcg=coords[:, 3])
        _CACHE[key] = Plants(A, B, C, D, x0, u0, _trim_outputs(x0, u0, c), coords, str(path))
    return _CACHE[key]


def _linked_record(links: dict, role: str, who: str):
    got = links.get(role, [])
    if len(got) != 1:
        raise AssemblyError.single(f"{who} must link exactly one record in the role {role!r}, it links {len(got)}")
    return got[0].record


def plants_of(record, linked_records: dict, base_dir: Path) -> Plants:
    """The plants an ``aircraft.lti_grid`` record names: its ``file`` if given, else its ``grid`` link."""
    aircraft = _linked_record(linked_records, "aircraft", f"record {record.id!r}")
    file = record.get("file", "")
    if isinstance(file, str) and file.strip():
        p = Path(file.strip())
        return plants_from_file(p if p.is_absolute() else base_dir / p, aircraft)
    return plants_from_grid(_linked_record(linked_records, "grid", f"record {record.id!r}"), aircraft)


def plant_index(values, n: int, count: int, who: str) -> np.ndarray:
    """Per-run plant indices (rounded), checked against the number of plants."""
    idx = np.rint(np.broadcast_to(np.asarray(values, dtype=float).reshape(-1), (n,))).astype(np.int64)
    bad = (idx < 0) | (idx >= count)
    if np.any(bad):
        raise AssemblyError.single(f"{who}: plant index {int(idx[np.flatnonzero(bad)[0]])} is outside the "
                                   f"{count} plants (0 to {count - 1})")
    return idx


def _base_dir(location) -> Path:
    f = getattr(location, "file", "") if location is not None else ""
    return Path(f).resolve().parent if f and not f.startswith("<") else Path.cwd()


@register_block
class LtiGridAircraft(Block):
    """One linear plant of a grid per run (see the module docstring): 14 deviation states per run."""

    type_name = "aircraft.lti_grid"
    n_states = rcam.N_STATES

    def __init__(self, params: Params, ctx: BlockContext):
        super().__init__(params, ctx)
        plants = plants_of(_RecordView(ctx.name, params), ctx.linked, _base_dir(ctx.location))
        idx = plant_index(params["plant"], self.n_runs, len(plants), f"{ctx.name!r} ({plants.source})")
        self.index = idx
        self.plants = plants
        nu = len(rcam.CONTROL_NAMES)
        self.A, self.B = plants.A[idx], plants.B[idx][..., :nu]
        self.C, self.D = plants.C[idx], plants.D[idx][..., :nu]
        self.u0, self.y0, self.x0 = plants.u0[idx], plants.y0[idx], plants.x0[idx]
        for name, unit in zip(rcam.CONTROL_NAMES, rcam.CONTROL_UNITS):
            self.add_input(name, (), unit)
        # RCAM's own feedthrough from the controls (the linear D has no other entries)
        units = rcam.STATE_UNITS + rcam.AIR_DATA_UNITS
        for name, unit in zip(rcam.OUTPUT_NAMES, units):
            ft = tuple(c for c in rcam._FEEDTHROUGH.get(name, ()) if c in rcam.CONTROL_NAMES)
            self.add_output(name, (), unit, feedthrough=ft)
        self.add_output("state", (rcam.N_STATES,), "1", description="x0 + dx, STATE_NAMES order")

    def _du(self, u) -> np.ndarray:
        n = self.n_runs
        controls = np.stack([np.broadcast_to(np.asarray(u[k], dtype=float), (n,)) for k in rcam.CONTROL_NAMES], 1)
        return controls - self.u0

    def derivative(self, t, x, z, u):
        return np.einsum("rij,rj->ri", self.A, x) + np.einsum("rij,rj->ri", self.B, self._du(u))

    def output(self, t, x, z, u):
        y = self.y0 + np.einsum("rij,rj->ri", self.C, x) + np.einsum("rij,rj->ri", self.D, self._du(u))
        out = {name: y[:, k] for k, name in enumerate(rcam.OUTPUT_NAMES)}
        out["state"] = self.x0 + x
        return out

    def linear_form(self) -> LinearForm:
        """The plants as an affine system of the controls (so that, on the compiled path, the engine advances
        them by RK4's map in one call, :mod:`fes.graph.linear`): ``dx/dt = A x + B u - B u0``, the outputs of
        :data:`fes.aircraft.rcam.OUTPUT_NAMES` ``C x + D u + (y0 - D u0)``, then ``state`` = ``x + x0``."""
        n = rcam.N_STATES
        eye = np.broadcast_to(np.eye(n), (self.n_runs, n, n))
        du0 = lambda M: np.einsum("rij,rj->ri", M, self.u0)  # noqa: E731
        return LinearForm(self.A, self.B, np.concatenate([self.C, eye], axis=1),
                          np.concatenate([self.D, np.zeros((self.n_runs, n, self.D.shape[2]))], axis=1),
                          -du0(self.B), np.concatenate([self.y0 - du0(self.D), self.x0], axis=1))

    def describe(self):
        d = super().describe()
        d.update(plants=self.plants.source, n_plants=len(self.plants))
        return d


class _RecordView:
    """The bits of a record :func:`plants_of` reads, from a block's parameters."""

    def __init__(self, rid: str, params: Params):
        self.id = rid
        self._params = params

    def get(self, name, default=None):
        return self._params.get(name, default)


# -- the initial condition ---------------------------------------------------------------------------------


def initial_lti_grid(record, db, values, members, n_runs):
    """Initialiser of ``initial.lti_grid`` records: every run at the trim of its own plant.

    The record links the ``aircraft.lti_grid`` block in the role ``plants``. Returns the operating point of
    the block's ports (controls, outputs, ``state``) and the same values under the id of the aircraft
    the plants linearise.
    """
    from ..graph.assemble import Attachment

    links = record.role_links("plants")
    if not links or links[0].to not in members:
        raise AssemblyError.single(f"initial condition {record.id!r} must link the scenario's aircraft.lti_grid "
                                   'block in the role "plants"', record.location)
    block = db[links[0].to]
    linked = {link.role: [Attachment(db[link.to], None)] for link in block.links if link.role and link.to in db}
    params = {name: values.get(f"{block.id}.{name}", p.value) for name, p in block.parameters.items()}
    view = _RecordView(block.id, Params(params))
    plants = plants_of(view, linked, _base_dir(block.location))
    idx = plant_index(params["plant"], n_runs, len(plants), f"{block.id!r} ({plants.source})")
    aircraft = linked["aircraft"][0].record.id
    op = {}
    for name in (block.id, aircraft):
        for k, c in enumerate(rcam.CONTROL_NAMES):
            op[f"{name}.{c}"] = plants.u0[idx, k].copy()
        for k, o in enumerate(rcam.OUTPUT_NAMES):
            op[f"{name}.{o}"] = plants.y0[idx, k].copy()
        op[f"{name}.state"] = plants.x0[idx].copy()
    return op


def _register() -> None:
    from ..graph.assemble import register_initialiser

    register_initialiser("initial.lti_grid")(initial_lti_grid)


_register()
