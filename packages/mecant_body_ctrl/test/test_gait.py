"""Gaits (6.1, 4.4): duty times, step order, swing trajectories, support-set checks."""
import math

import numpy as np
import pytest

from mecant_body_ctrl import gait as G
from mecant_body_ctrl.controller import BodyController, LegInput, Operator
from mecant_leg_ctrl import params

P = params.load()
CENTRES = np.asarray(P['machine.nominal_feet']).reshape(6, 3)


def gait(kind='free', **kw):
    p = G.GaitParams.from_params(P)
    p.kind = kind
    for k, v in kw.items():
        setattr(p, k, v)
    return G.Gait(p, CENTRES)


def test_duty_time_is_the_time_to_the_cwv_boundary():
    assert G.duty_time([0.1, 0.0], [0.0, 0.0], [-0.1, 0.0], 0.2) == pytest.approx(3.0)   # 0.3 m at 0.1 m/s
    assert G.duty_time([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], 0.2) == math.inf
    assert G.duty_time([-0.3, 0.0], [0.0, 0.0], [-0.1, 0.0], 0.2) == 0.0               # outside, leaving
    assert G.duty_time([0.3, 0.0], [0.0, 0.0], [-0.1, 0.0], 0.2) == pytest.approx(5.0)  # ahead: crosses it


def test_free_gait_lifts_the_leg_closest_to_its_boundary_first():
    g = gait(duty_horizon=5.0)
    feet = {i: CENTRES[i - 1].copy() for i in range(1, 7)}
    feet[4][0] -= 0.15                  # leg 4 has walked back nearly to its boundary
    contact = {i: True for i in feet}
    targets = g.update(0.0, feet, contact, np.array([0.1, 0, 0]), 0.0, True, lambda legs: True)
    assert list(targets)[0] == 4
    assert not set(targets) & set(G.NEIGHBOURS[4])          # no neighbour of a swinging leg lifts


def test_free_gait_honours_the_support_check_and_standing_still():
    g = gait(duty_horizon=5.0)
    feet = {i: CENTRES[i - 1] - [0.15, 0, 0] for i in range(1, 7)}
    contact = {i: True for i in feet}
    assert g.update(0.0, feet, contact, np.array([0.1, 0, 0]), 0.0, True, lambda legs: False) == {}
    assert g.update(0.0, feet, contact, np.zeros(3), 0.0, False, lambda legs: True) == {}


def test_tripod_alternates_its_two_groups():
    g = gait('tripod')
    feet = {i: CENTRES[i - 1].copy() for i in range(1, 7)}
    contact = {i: True for i in feet}
    first = g.update(0.0, feet, contact, np.array([0.1, 0, 0]), 0.0, True, lambda legs: True)
    assert sorted(first) == [1, 4, 5]
    assert g.update(0.5, feet, {**contact, 1: False, 4: False, 5: False}, np.array([0.1, 0, 0]), 0.0, True,
                    lambda legs: True).keys() == first.keys()      # one group at a time
    second = g.update(1.0, feet, contact, np.array([0.1, 0, 0]), 0.0, True, lambda legs: True)
    assert sorted(second) == [2, 3, 6]                             # group 1 landed (contact after lift-off)


def test_swing_lifts_transfers_places_and_then_searches_down():
    p = G.GaitParams.from_params(P)
    s = G.Swing(0.0, np.array([0.0, 1.2, -0.61]), np.array([0.14, 1.2, -0.61]))
    top = s.target(0.5 * p.swing_time, p)
    assert top[2] == pytest.approx(-0.61 + p.step_height)
    assert s.target(0.0, p)[:2] == pytest.approx([0.0, 1.2])
    assert s.target(p.swing_time, p) == pytest.approx([0.14, 1.2, -0.61])
    later = s.target(p.swing_time + 1.0, p)
    assert later[2] == pytest.approx(-0.61 - min(p.search_depth, p.search_speed))   # the horse feels for the ground


def legs_at(centres, t=0.0):
    return {i: LegInput(centres[i - 1].copy(), np.array([0.3, 0.3, 0.0]), t) for i in range(1, 7)}


def test_lift_legs_refuses_unknown_ids_and_unstable_supports():
    c = BodyController(P)
    feet = {i: CENTRES[i - 1] for i in range(1, 7)}
    with pytest.raises(ValueError, match='unknown leg id 7'):
        c.lift_legs([7], feet)
    with pytest.raises(ValueError, match='at least 3'):
        c.lift_legs([1, 2, 3, 4], feet)
    with pytest.raises(ValueError, match='stability margin'):
        c.lift_legs([3, 4, 5], feet)                 # legs 1, 2, 6: the centre of gravity is outside
    assert 'supporting' in c.lift_legs([3, 6], feet)


def test_a_lifted_leg_is_unloaded_over_the_ramp_and_the_forces_keep_the_weight():
    c = BodyController(P)
    ramp = P['body_control.support_ramp_time']
    t, fz = 0.0, []
    c.step(t, legs_at(CENTRES, t), 0.0, 0.0, np.zeros(3), Operator())
    c.lift_legs([3, 6], {i: CENTRES[i - 1] for i in range(1, 7)})
    while t < ramp + 0.2:
        t += 0.033
        out = c.step(t, legs_at(CENTRES, t), 0.0, 0.0, np.zeros(3), Operator())
        fz.append(out.forces.get(3, np.zeros(3))[2])
        total = sum(f[2] for f in out.forces.values())
        assert total == pytest.approx(out.wrench[2], rel=1e-6)     # the blend keeps the wrench
    assert fz[0] > 1000.0 and fz[-1] == 0.0                        # 3 leaves the support after the ramp
    assert all(b <= a + 1e-6 for a, b in zip(fz, fz[1:]))           # ... decreasing on the way
    assert set(out.swing) == {3, 6}
