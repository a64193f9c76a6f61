"""Soil law, patches and scenario files."""
import math

import numpy as np
import pytest

from mecant_sim import scenario as S
from mecant_sim.terrain import FootContact, Patch, Terrain, soil_force, soil_strength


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


BOG = dict(k_plastic=1.3e4, k_elastic=2e5, cohesion=6e3, friction_angle=20.0, unit_weight=9e3)


def _sideways_limit(t: Terrain, depth: float) -> tuple[float, float]:
    """(normal force, largest sideways force) of a foot pressed ``depth`` into ``t`` at the origin,
    then dragged sideways until it slips (held at its depth, no speed: no damping)."""
    c, z, f = FootContact(), 0.0, (0.0, 0.0, 0.0)
    while -z < depth - 1e-9:
        z -= 1e-4
        f = t.contact_force(c, (0.0, 0.0, z), (0.0, 0.0, 0.0), 0.001)
    largest = 0.0
    for k in range(1, 200):
        f = t.contact_force(c, (k * 5e-4, 0.0, z), (0.0, 0.0, 0.0), 0.001)
        largest = max(largest, math.hypot(f[0], f[1]))
    return f[2], largest


def test_a_sunk_foot_resists_a_sideways_push_more_than_one_on_the_surface():
    """Thesis 4.3 / Fig. 26: a foot sunk in the soil grips sideways. Beyond Coulomb's mu F_n, the
    Rankine passive pressure on the buried face of the 0.2 m wide foot, b (gamma d^2 K_p / 2 +
    2 c d sqrt(K_p)), here computed from tan(45 deg + phi / 2)."""
    mu, d, b = 0.7, 0.1, 0.2
    sunk = Terrain(friction=mu, patches=[Patch('bog', 'soil', (0.0, 0.0), (1.0, 1.0), **BOG)])
    fn, sideways = _sideways_limit(sunk, d)
    assert fn == pytest.approx(1.3e4 * d, rel=1e-3)              # virgin loading: k_plastic d
    k_p = math.tan(math.radians(45.0 + 20.0 / 2)) ** 2
    rankine = b * (0.5 * 9e3 * d * d * k_p + 2 * 6e3 * d * math.sqrt(k_p))
    assert sideways - mu * fn == pytest.approx(rankine, rel=0.01)   # ~360 N beyond 910 N
    floor_fn, floor_sideways = _sideways_limit(Terrain(friction=mu), 0.0007)   # a foot on the surface
    assert floor_sideways / floor_fn == pytest.approx(mu, rel=1e-3)
    assert sideways / fn > floor_sideways / floor_fn + 0.25      # 0.98 against 0.70
    weak = Terrain(friction=mu, patches=[Patch('bog', 'soil', (0.0, 0.0), (1.0, 1.0), k_plastic=1.3e4,
                                               k_elastic=2e5)])      # no strength: Coulomb alone
    fn, sideways = _sideways_limit(weak, d)
    assert sideways == pytest.approx(mu * fn, rel=1e-3)


@pytest.mark.parametrize('phi, n_c, n_q, n_gamma', [(0.0, 5.14, 1.0, 0.0), (30.0, 30.14, 18.40, 22.40)])
def test_bearing_capacity_is_terzaghis_with_the_textbook_factors(phi, n_c, n_q, n_gamma):
    """Circular footing of the foot's 0.2 m diameter buried d: q = 1.3 c N_c + gamma d N_q + 0.3 gamma B N_gamma,
    factors as tabulated (Vesic) for phi = 0 and 30 deg; a foot pressed beyond it keeps sinking at that force."""
    c, gamma, d, r = 5e3, 1e4, 0.1, 0.1
    row = Patch('p', 'soil', (0.0, 0.0), (1.0, 1.0), cohesion=c, friction_angle=phi, unit_weight=gamma).row()
    q = 1.3 * c * n_c + gamma * d * n_q + 0.3 * gamma * 2 * r * n_gamma
    _, bearing = soil_strength(np.array(row), d, r)
    assert bearing == pytest.approx(q * math.pi * r * r, rel=0.005)
    f, z_p = soil_force(d, 0.0, 0.0, 1e6, 1e7, 0.0, bearing)        # a stiff soil fails at its capacity
    assert f == pytest.approx(bearing) and z_p == pytest.approx(d - bearing / 1e7)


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
