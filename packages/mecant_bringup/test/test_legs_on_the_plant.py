"""Six force-controlled legs on the simulated plant (the offline runner, every leg told to support its
share): soil that keeps a footprint, a support taken away, the same seed the same truth."""
import numpy as np
import pytest

from mecant_bringup.offline import OfflineMachine
from mecant_config import params
from mecant_leg_ctrl.leg import MODE_POSITION, MODE_SUPPORT, Command

P = params.load()
SHARE = P['machine.mass'] * P['machine.gravity'] / 6


def support(t, leg):
    return Command(t, leg, MODE_SUPPORT, np.array([0.0, 0.0, SHARE]))


@pytest.fixture
def machine():
    made = []

    def make(scenario, seed=0):
        made.append(OfflineMachine(P, scenario, seed))
        made[-1].override = support
        return made[-1]
    yield make
    for m in made:
        m.close()


def test_a_foot_pressed_into_soil_sinks_and_keeps_its_sinkage_when_lifted(machine):
    m = machine('soft_soil')
    samples = []
    m.run(1.5, lambda t: samples.append((m.sim.truth().sinkage[0], m.sim.truth().foot_force[0, 2])))
    sinkage, force = np.array(samples).T
    deepest = int(np.argmax(sinkage))
    loaded = sinkage[deepest]
    bog = m.sim.terrain.patch('bog')
    # at its deepest the foot is at rest on the virgin curve, where the bog carries k_plastic x
    # sinkage (the soil's damping adds to it while the foot still sinks): the soil law in the closed loop
    assert loaded == pytest.approx(force[deepest] / bog.k_plastic, rel=0.05)
    assert loaded == pytest.approx(0.15, abs=0.03)           # the bog: ~150 mm under its share (2.3)
    assert 0.01 < m.sim.truth().sinkage[2] < 0.08            # moss: tens of mm
    lift = m.sim.truth().foot_position[0] - m.sim.truth().position
    lift[2] += 0.2
    m.override = lambda t, leg: Command(t, 1, MODE_POSITION, position=lift) if leg == 1 else support(t, leg)
    m.run(0.4)
    tr = m.sim.truth()
    assert tr.foot_force[0, 2] == 0.0 and tr.foot_position[0, 2] > -loaded + 0.05     # unloaded
    assert tr.sinkage[0] > 0.8 * loaded                      # the footprint stays


def test_releasing_the_support_makes_that_foot_drop_and_reload(machine):
    m = machine('forklift')
    m.run(1.0)
    before = m.sim.truth().foot_position[1, 2]
    assert before == pytest.approx(0.15, abs=0.01)
    assert m.sim.release_support(2) == 'fork'
    m.run(0.5)
    assert m.sim.truth().foot_position[1, 2] < before - 0.1  # dropped towards the floor
    m.run(1.0)
    assert m.sim.truth().foot_force[1, 2] > 0.5 * SHARE      # force control found the ground again
    with pytest.raises(ValueError, match='leg_id'):
        m.sim.release_support(2)


def trajectory(m, seconds=5.0):
    out = []
    m.run(seconds, lambda t: out.append(m.sim.truth().position.copy()))
    return np.array(out)


def test_same_seed_gives_the_same_truth_trajectory_side_by_side(machine):
    a, b, c = machine('soft_soil', 3), machine('soft_soil', 3), machine('soft_soil', 4)
    ta, tb = trajectory(a), trajectory(b)
    assert np.array_equal(ta, tb)
    assert not np.array_equal(ta, trajectory(c))             # another seed: other sensor noise
