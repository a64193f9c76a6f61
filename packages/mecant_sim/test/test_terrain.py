"""Soil law, patches and scenario files."""
import math

import pytest

from mecant_sim import scenario as S
from mecant_sim.terrain import FootContact, Patch, Terrain, soil_force


def test_soil_yields_on_loading_and_keeps_its_sinkage_when_unloaded():
    kp, ke = 1.3e4, 2.0e5
    z_p = 0.0
    for d in (0.05, 0.10, 0.15):            # loading along the envelope F = kp d
        f, z_p = soil_force(d, 0.0, z_p, kp, ke, 0.0)
        assert f == pytest.approx(kp * d)
    assert z_p == pytest.approx(0.15 - kp * 0.15 / ke)
    f, z_p2 = soil_force(0.145, 0.0, z_p, kp, ke, 0.0)   # unloading: stiff, no new yield
    assert z_p2 == z_p and f == pytest.approx(ke * (0.145 - z_p))
    f, _ = soil_force(z_p - 0.01, 0.0, z_p, kp, ke, 0.0)  # foot lifted off the footprint
    assert f == 0.0


def test_a_foot_under_its_weight_share_sinks_about_150_mm_on_the_softest_patch():
    scen = S.load_scenario('soft_soil')
    bog = scen.terrain.patch('bog')
    share = 1223 * 9.81 / 6
    assert share / bog.k_plastic == pytest.approx(0.15, rel=0.1)


def test_foot_contact_on_soil_sinks_then_leaves_a_footprint():
    t = Terrain(patches=[Patch('bog', 'soil', (0.0, 0.0), (1.0, 1.0), k_plastic=1.3e4, k_elastic=2e5)])
    c = FootContact()
    z = 0.0
    for _ in range(2000):      # press down slowly until the soil carries 2 kN
        f = t.contact_force(c, (0.0, 0.0, z), (0.0, 0.0, -0.1), 0.001)
        if f[2] >= 2000.0:
            break
        z -= 1e-4
    assert c.sinkage == pytest.approx(2000.0 / 1.3e4, rel=0.05)
    f = t.contact_force(c, (0.0, 0.0, 0.05), (0.0, 0.0, 0.1), 0.001)   # lifted
    assert f == (0.0, 0.0, 0.0)
    assert c.sinkage == pytest.approx(0.154 - 2000.0 / 2e5, rel=0.05)


def test_friction_limits_the_tangential_force_and_slips():
    t = Terrain(friction=0.7, patches=[Patch('ice', 'slippery', (5.0, 0.0), (1.0, 1.0), friction=0.1)])
    for x, mu in ((0.0, 0.7), (5.0, 0.1)):
        c = FootContact()
        f = t.contact_force(c, (x, 0.0, -0.001), (0.0, 0.0, 0.0), 0.001)
        f = t.contact_force(c, (x + 0.1, 0.0, -0.001), (1.0, 0.0, 0.0), 0.001)
        assert math.hypot(f[0], f[1]) == pytest.approx(mu * f[2], rel=1e-6)


def test_released_support_and_hole_change_the_ground_height():
    fork = Patch('fork', 'support', (0.0, 0.0), (0.5, 0.5), height=0.15)
    pit = Patch('pit', 'hole', (2.0, 0.0), (0.5, 0.5), depth=0.3)
    t = Terrain(patches=[fork, pit])
    assert t.surface(0.0, 0.0)[0] == pytest.approx(0.15)
    fork.released = True
    assert t.surface(0.0, 0.0)[0] == pytest.approx(0.0)
    assert t.surface(2.0, 0.0)[0] == pytest.approx(-0.3)


@pytest.mark.parametrize('name', S.available())
def test_every_shipped_scenario_loads(name):
    assert S.load_scenario(name).name == name


@pytest.mark.parametrize('data, key', [
    ({'name': 'x', 'patchez': []}, 'patchez'),
    ({'name': 'x', 'patches': [{'kind': 'lava', 'centre': [0, 0], 'size': [1, 1]}]}, 'patches[0].kind'),
    ({'name': 'x', 'patches': [{'kind': 'soil', 'centre': [0, 0], 'size': [1, 1]}]}, 'patches[0].k_plastic'),
    ({'name': 'x', 'patches': [{'kind': 'hole', 'centre': [0, 0], 'size': [1, 1], 'depth': 0.2,
                                'height': 1}]}, 'patches[0].height'),
    ({'name': 'x', 'start': {'altitude': float('nan')}}, 'start.altitude'),
    ({'name': 'x', 'sledge': {'mass': -1}}, 'sledge.mass'),
    ({'description': 'no name'}, 'name'),
])
def test_bad_scenario_names_the_key(data, key):
    with pytest.raises(S.ScenarioError, match=key.replace('[', r'\[').replace(']', r'\]')):
        S.parse(data)


def test_unknown_scenario_lists_the_available_ones():
    with pytest.raises(S.ScenarioError, match='flat'):
        S.load_scenario('no_such_place')
