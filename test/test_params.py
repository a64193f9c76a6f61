"""The machine parameter file: loads, and every bad value is refused by name."""

import pytest
import yaml

from mecant_config import params as P


def test_default_file_loads_and_matches_schema():
    values = P.load()
    assert set(values) == set(P.SCHEMA)
    assert values['machine.mass'] * values['machine.gravity'] == pytest.approx(12000, rel=0.01)
    assert values['leg.k_v'] == -4.0 and values['leg.k_r'] == 5.0


def _write(tmp_path, mutate):
    doc = yaml.safe_load(P.default_path().read_text())
    mutate(doc['/**']['ros__parameters'])
    path = tmp_path / 'bad.yaml'
    path.write_text(yaml.safe_dump(doc))
    return path


@pytest.mark.parametrize('section,key,value,match', [
    ('machine', 'mass', -5.0, r'machine\.mass: -5\.0 is outside'),
    ('machine', 'inertia', [1.0, 2.0], r'machine\.inertia: expected 3 values'),
    ('hydraulics', 'supply_pressure', 'high', r'hydraulics\.supply_pressure: .* not a number'),
    ('leg', 'k_v', 4.0, r'leg\.k_v: 4\.0 is outside'),
    ('distribution', 'plane', 'sideways', r'distribution\.plane: .* is not one of'),
    ('leg_control', 'friction_feedforward', 'yes', r'leg_control\.friction_feedforward: expected true/false'),
    ('hydraulics', 'bulk_modulus', float('nan'), r'hydraulics\.bulk_modulus: .* not finite'),
    ('leg', 's_v_range', [0.3, 0.1], r'leg\.s_v_range: lower bound'),
])
def test_bad_value_is_named(tmp_path, section, key, value, match):
    def mutate(tree):
        tree[section][key] = value
    with pytest.raises(P.ParameterError, match=match):
        P.load(_write(tmp_path, mutate))


def test_unknown_and_missing_keys_are_named(tmp_path):
    with pytest.raises(P.ParameterError, match=r'machine\.mas: unknown parameter'):
        P.load(_write(tmp_path, lambda t: t['machine'].update(mas=1.0)))
    with pytest.raises(P.ParameterError, match=r'leg\.k_r: missing'):
        P.load(_write(tmp_path, lambda t: t['leg'].pop('k_r')))


def test_unreadable_file(tmp_path):
    with pytest.raises(P.ParameterError, match='cannot read'):
        P.load(tmp_path / 'nope.yaml')
    (tmp_path / 'flat.yaml').write_text('mass: 3\n')
    with pytest.raises(P.ParameterError, match='ros__parameters'):
        P.load(tmp_path / 'flat.yaml')


def test_command_line_overrides_are_numbers_checked_against_the_schema():
    got = P.parse_overrides(['leg_control.friction_guard_gain=[2e-3, 0, 0.02]',
                                  'body_control.leg_mode=decomposed', 'body_control.support_ramp_time=1'])
    assert got == {'leg_control.friction_guard_gain': [0.002, 0.0, 0.02],      # YAML 1.1 reads 2e-3 as text
                   'body_control.leg_mode': 'decomposed', 'body_control.support_ramp_time': 1.0}
    for item, match in (('body_control.leg_mode=walk', 'leg_mode'), ('leg_control.friction_guard_gain=[1, 2]', '3 values'),
                        ('gait.swing_time', 'NAME=VALUE'), ('gait.swing_tme=1', 'unknown parameter'),
                        ('gait.swing_time=[1', 'not YAML'), ('gait.swing_time=-1', 'outside')):
        with pytest.raises(P.ParameterError, match=match):
            P.parse_overrides([item])


def test_the_test_leg_replaces_the_machines_actuator_and_tuning_only():
    p = P.load()
    leg = P.test_leg(p)
    assert leg['hydraulics.supply_pressure'] == p['test_leg.supply_pressure'] != p['hydraulics.supply_pressure']
    assert leg['hydraulics.area_a'] == p['test_leg.area_a']
    assert leg['leg_control.pi_table_gain'] == p['test_leg.pi_table_gain']
    assert leg['leg_control.pi_p_gain'] == p['test_leg.pi_p_gain']
    assert leg['hydraulics.valve_gain'] == p['hydraulics.valve_gain']          # the same valves
    assert P.test_leg(leg) == leg                                                # idempotent
    assert P.load()['hydraulics.area_a'] == p['hydraulics.area_a']              # the machine's untouched


def test_a_test_leg_table_of_the_wrong_length_is_named():
    with pytest.raises(P.ParameterError, match='test_leg.pi_table_gain'):
        P.load(overrides={'test_leg.pi_table_gain': [1e-3] * 5})
