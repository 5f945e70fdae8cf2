"""The nominal run in a batch of sampled ones: it flies as it would alone, to the bit.

A campaign simulates each scenario's nominal run with its first chunk of samples (a batch of one run costs
nearly as much as a batch of sixty); the blocks that draw noise leave the batch's quiet runs
(``BlockContext.quiet``) without it, and a block that may not (a plugin's) has the nominal run simulated
apart.
"""

import numpy as np
import pytest

from fes.campaign.worker import sampled_ids
from fes.db import load, sampling
from fes.graph.assemble import assemble
from fes.graph.block import Block, honours_quiet
from fes.graph.engine import Engine

#: turbulence, sensor and rod noise, a fault, and the three reference designs
SCENARIO = "sc_ail_li_solid_jam_turbulence"
DESIGNS = ["local_monitor", "hinf_global", "kalman_cusum"]


@pytest.fixture(scope="module")
def flights():
    db = load()
    alone = assemble(db, SCENARIO, run_indices=[0], seed=5, extra_members=DESIGNS)
    probe = assemble(db, SCENARIO, run_indices=[1], seed=5, unit_points="random", extra_members=DESIGNS)
    points = np.random.default_rng(3).random((3, len(sampling.dimensions(db, sampled_ids(probe)))))
    # the nominal run (case 0) among two sampled ones; the same sampled ones without it
    mixed = assemble(db, SCENARIO, run_indices=[1, 0, 2], seed=5, unit_points=points, nominal=[False, True, False],
                     extra_members=DESIGNS)
    sampled = assemble(db, SCENARIO, run_indices=[1, 2], seed=5, unit_points=points[[0, 2]], extra_members=DESIGNS)
    names = [f"{b}.{p}" for b, block in alone.graph.blocks.items() for p in block.outputs]
    return names, [Engine(a.graph).run(6.0, log=names) for a in (alone, mixed, sampled)], mixed


def _bits(a):
    return np.asarray(a, dtype=np.float32).view(np.uint32)


def test_the_nominal_run_in_a_noisy_batch_flies_as_alone(flights):
    names, (alone, mixed, _), asm = flights
    assert asm.graph.blocks["turb_light"]._quiet is not None  # the batch is turbulent, its nominal run quiet
    differ = [n for n in names if not np.array_equal(_bits(alone.signals[n][0]), _bits(mixed.signals[n][1]))]
    assert differ == []
    assert np.array_equal(alone.final_state[0], mixed.final_state[1])
    # and it is the nominal run: no noise, no turbulence
    assert np.all(mixed.signals["turb_light.gust"][1] == 0) and np.any(mixed.signals["turb_light.gust"][0] != 0)


def test_the_sampled_runs_do_not_see_it(flights):
    names, (_, mixed, sampled), _ = flights
    differ = [n for n in names if not np.array_equal(_bits(sampled.signals[n]), _bits(mixed.signals[n][[0, 2]]))]
    assert differ == []
    # a control: the sampled runs differ from the nominal one
    assert not np.array_equal(mixed.signals["sen_p.measured"][0], mixed.signals["sen_p.measured"][1])


def test_the_nominal_runs_parameters_are_the_nominal_values(flights):
    _, _, asm = flights
    nominal = sampling.sample(load(), sampled_ids(asm), None, n_runs=1)
    for key, v in nominal.items():
        assert np.array_equal(asm.values[key][1], np.asarray(v)[0]), key


class _PluginBlock(Block):
    type_name = "test.plugin"


class _DeclaredBlock(Block):
    type_name = "test.declared"
    quiet_runs = True


def test_only_blocks_known_to_honour_quiet_runs_batch_the_nominal_run():
    from fes.blocks.noise import GaussianNoise

    assert GaussianNoise.quiet_runs is None and GaussianNoise.__module__.startswith("fes.")
    assert not honours_quiet(_PluginBlock.__new__(_PluginBlock))  # may draw noise of its own
    assert honours_quiet(_DeclaredBlock.__new__(_DeclaredBlock))
    db = load()
    asm = assemble(db, SCENARIO, extra_members=DESIGNS)
    assert all(honours_quiet(b) for b in asm.graph.blocks.values())
