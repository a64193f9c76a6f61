"""The PyBullet machine: settling, valve behaviour, soil, fork lift, determinism."""
import numpy as np
import pytest

from mecant_config import params
from mecant_sim.simulation import Simulation

P = params.load()
SHARE = P['machine.mass'] * P['machine.gravity'] / 6


@pytest.fixture
def make():
    sims = []

    def _make(scenario='flat', seed=0):
        sims.append(Simulation(P, scenario, seed))
        return sims[-1]
    yield _make
    for s in sims:
        s.close()


def test_with_all_valves_closed_the_machine_settles_on_its_belly(make):
    sim = make('flat')
    sim.step(3000)
    assert sim.truth().altitude < 0.57          # sinking: the valves' null flow lets the pistons in
    sim.step(17000)
    tr = sim.truth()
    assert tr.altitude == pytest.approx(P['machine.belly_altitude'], abs=0.02)
    assert abs(tr.roll) < 0.02 and abs(tr.pitch) < 0.02
    assert np.linalg.norm(tr.velocity) < 0.01


def test_a_constant_valve_voltage_drives_the_pressures_and_the_foot_force(make):
    """Lying machine, leg 1's vertical valve at +1 V: the foot goes down, meets the floor, force builds."""
    sim = make('lying')
    sim.step(500)
    z0 = sim.truth().foot_position[0, 2]
    assert z0 > 0.05                                       # feet in the air
    pa, forces = [], []
    for _ in range(150):
        sim.set_valves(1, [0.0, 1.0, 0.0])
        sim.step(10)
        pa.append(sim.hydraulics.state.pa[1])
        forces.append(sim.truth().foot_force[0, 2])
    s = sim.hydraulics.state
    assert sim.truth().foot_position[0, 2] < 0.01          # reached the floor
    assert forces[-1] > 3000.0                             # and pushes it
    assert s.pa[1] > 0.7 * s.ps and s.pb[1] < 0.3 * s.ps  # a fills towards supply, b drains (Eq. 65-66)
    hydraulic = s.pa[1] * sim.hydraulics.params.area_a[1] - s.pb[1] * sim.hydraulics.params.area_b[1]
    assert hydraulic == pytest.approx(abs(P['leg.k_v']) * forces[-1], rel=0.15)   # statics through K_v


def test_push_event_moves_the_body_and_bad_events_are_refused(make):
    sim = make('flat')
    sim.step(3000)                                          # on the belly
    x0 = sim.truth().position[0]
    sim.apply_push([20000.0, 0, 0], [0, 0, 0], 0.5)
    sim.step(500)
    assert sim.truth().position[0] > x0 + 0.01
    with pytest.raises(ValueError, match='duration'):
        sim.apply_push([1.0, 0, 0], [0, 0, 0], -1.0)
    with pytest.raises(ValueError, match='force'):
        sim.apply_push([np.nan, 0, 0], [0, 0, 0], 1.0)
    with pytest.raises(KeyError, match='patch'):
        sim.set_soil('bog', 2.0)


def test_a_valve_without_a_fresh_command_closes(make):
    sim = make('flat')
    sim.set_valves(3, [0.5, 0.5, 0.5])
    sim.step(20)
    assert sim.voltage_now()[6:9] == pytest.approx([0.5, 0.5, 0.5], abs=0.003)
    sim.step(int(P['sim.valve_timeout'] / P['sim.physics_period']) + 10)
    assert not sim.voltage_now().any()


def test_the_radial_and_rotary_valves_are_written_10_ms_after_the_vertical(make):
    sim = make('flat')
    sim.set_valves(1, [1.0, 1.0, 1.0])
    sim.step(5)
    assert sim.voltage_now()[:3].tolist() == [0.0, pytest.approx(1.0, abs=0.003), 0.0]
    sim.step(6)
    assert sim.voltage_now()[:3] == pytest.approx([1.0, 1.0, 1.0], abs=0.003)
