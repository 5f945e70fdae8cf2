"""The grid's linear plants as an aircraft block, its initial condition and the pseudo-linear campaign."""

import control
import numpy as np
import pytest

from fes.aircraft import lti_grid, rcam
from fes.analysis.envelope import Grid, build_plants, write_plants
from fes.campaign.runner import plan_campaign
from fes.campaign.spec import CampaignSpec
from fes.db import load
from fes.errors import AssemblyError
from fes.graph.assemble import assemble
from fes.graph.engine import Engine

DEG = np.pi / 180


@pytest.fixture(scope="module")
def db():
    return load()


@pytest.fixture(scope="module")
def plants(db):
    return lti_grid.plants_from_grid(db["grid_default"], db["rcam"])


def test_the_grid_has_the_plants_the_campaign_sweeps(db, plants):
    spec = CampaignSpec.from_db(db, "pseudolinear")
    assert len(plants) == 940 == spec.grid[0].levels
    assert db["lti_plants"].parameters["plant"].uncertainty.args["high"] == len(plants) - 1
    # the nominal run flies the grid point nearest the scenarios' design point
    tas, alt, mass, xcg = plants.coordinates[int(db["lti_plants"]["plant"])]
    assert (tas, alt, mass, xcg) == (80.0, 500.0, 125000.0, 0.23)


def test_the_campaign_flies_every_plant_once_per_case(db):
    plan = plan_campaign(db, CampaignSpec.from_db(db, "pseudolinear"))
    assert len(plan.scenarios) == 4
    for sp in plan.scenarios:
        (group, points), = sp.points.items()
        idx = np.rint(points[:, sp.group_dimensions[group].index("lti_plants.plant")] * 939)
        assert sorted(idx.astype(int).tolist()) == list(range(940)), sp.id


def test_a_run_is_its_plant_driven_through_python_control(db, plants):
    """Three runs on three plants, an aileron and a rudder input: the block against forced_response."""
    from fes.graph.block import BlockContext, Params

    idx = np.array([0, 227, 939])
    params = Params({"plant": idx.astype(float), "file": ""})
    ctx = BlockContext("lti", 3, 0.01, linked={"grid": [_Att(db["grid_default"])], "aircraft": [_Att(db["rcam"])]})
    blk = lti_grid.LtiGridAircraft(params, ctx)
    h, n = 0.01, 300
    t = np.arange(n) * h
    du = np.zeros((n, 8))
    du[:, rcam.AIL_LI] = np.where(t > 0.5, 2 * DEG, 0.0)
    du[:, rcam.RUDDER] = np.where(t > 1.5, -1 * DEG, 0.0)
    x = np.zeros((3, rcam.N_STATES))
    got = []
    for k in range(n):  # RK4 with the inputs held over the step, as the engine integrates
        u = {c: plants.u0[idx, j] + du[k, j] for j, c in enumerate(rcam.CONTROL_NAMES)}
        got.append(blk.output(t[k], x, {}, u)["ny"].copy())
        f = lambda xx: blk.derivative(t[k], xx, {}, u)  # noqa: E731
        k1 = f(x); k2 = f(x + h / 2 * k1); k3 = f(x + h / 2 * k2); k4 = f(x + h * k3)  # noqa: E702
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    got = np.array(got)
    ny = rcam.OUTPUT_NAMES.index("ny")
    for j, i in enumerate(idx):
        sys = control.ss(plants.A[i], plants.B[i][:, :8], plants.C[i][ny:ny + 1], plants.D[i][ny:ny + 1, :8])
        d = control.c2d(sys, h, "zoh")
        ref = control.forced_response(d, t, du.T).outputs.ravel() + plants.y0[i, ny]
        np.testing.assert_allclose(got[:, j], ref, atol=2e-5 * np.abs(ref - plants.y0[i, ny]).max() + 1e-12)


class _Att:
    def __init__(self, record):
        self.record = record


def test_a_plants_file_gives_the_same_plants_as_the_grid(db, plants, tmp_path):
    grid = Grid.from_record(db["grid_coarse"])
    path = write_plants(tmp_path / "coarse.h5", build_plants(rcam.RcamConstants.from_record(db["rcam"]), grid))
    a = lti_grid.plants_from_file(path, db["rcam"])
    b = lti_grid.plants_from_grid(db["grid_coarse"], db["rcam"])
    for k in ("A", "B", "C", "D", "x0", "u0", "y0"):
        np.testing.assert_allclose(getattr(a, k), getattr(b, k), rtol=1e-12, atol=1e-12)


def test_every_run_starts_at_its_plant_s_trim_and_stays_there_without_input(db, plants):
    asm = assemble(db, "sc_pl_fault_free", 3, overrides={"lti_plants.plant": np.array([5.0, 227.0, 900.0])},
                   noise=False, unit_points=None)
    res = Engine(asm.graph).run(2.0, log=["lti_plants.state", "act_elev.position", "fcl.elevator_cmd",
                                          "lti_plants.cas"])
    i = np.array([5, 227, 900])
    np.testing.assert_allclose(res["lti_plants.state"][:, -1], plants.x0[i], atol=1e-7)
    np.testing.assert_allclose(res["act_elev.position"][:, 0], plants.u0[i, rcam.ELEVATOR], atol=1e-6)
    np.testing.assert_allclose(res["fcl.elevator_cmd"][:, -1], plants.u0[i, rcam.ELEVATOR], atol=1e-6)
    np.testing.assert_allclose(res["lti_plants.cas"][:, -1], plants.y0[i, rcam.OUTPUT_NAMES.index("cas")], rtol=1e-6)


def test_a_plant_index_outside_the_grid_is_refused_with_the_record(db):
    with pytest.raises(AssemblyError, match=r"lti_plants.*plant index 940 is outside the 940 plants"):
        assemble(db, "sc_pl_fault_free", 1, overrides={"lti_plants.plant": 940.0})


def test_the_compiled_path_advances_the_plants_as_one_linear_subsystem(db):
    """On the compiled path the plants are a linear subsystem (RK4's map in one call, not four derivative
    calls a step); the pseudo-linear closed loop with its design flies the same runs as on the numpy path."""
    from fes import kernels

    names = ["lti_plants.state", "lti_plants.ny", "lti_plants.cas", "act_ail_li.position", "hinf_global_pl.residuals"]
    res = {}
    for mode in ("numpy", "numba"):
        saved = kernels.use(mode)
        try:
            asm = assemble(db, "sc_pl_solid_jam", 3, seed=4, unit_points="random",
                           overrides={"lti_plants.plant": np.array([5.0, 227.0, 900.0])},
                           extra_members=["hinf_global_pl"])
            eng = Engine(asm.graph)
        finally:
            kernels.use(saved)
        assert [m for _, m in eng._linear] == ([("lti_plants",)] if mode == "numba" else [])
        res[mode] = eng.run(8.0, log=names)
    x_fast, x_ref = res["numba"].final_state, res["numpy"].final_state  # the deviations from trim, float64
    assert np.abs(x_ref).max() > 1e-3
    np.testing.assert_allclose(x_fast, x_ref, rtol=0, atol=1e-9 * np.abs(x_ref).max())
    for name in names:  # logged as float32: equal up to the rounding of nearly equal values
        a, b = np.asarray(res["numba"][name], float), np.asarray(res["numpy"][name], float)
        assert np.max(np.abs(a - b)) <= 2.0**-22 * np.abs(b).max(), name
