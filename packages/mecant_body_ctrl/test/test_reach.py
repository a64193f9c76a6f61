"""Walking's velocity scale in motion mode (the body stops at its legs' reach) and the feet held in the air."""
import numpy as np
import pytest

from mecant_body_ctrl.controller import LegInput, Operator
from mecant_body_ctrl.walking import Walking
from mecant_config import params

P = params.load()
CENTRES = np.asarray(P['machine.nominal_feet']).reshape(6, 3)
HIPS = np.asarray(P['machine.hip_positions']).reshape(6, 3)
RADIUS, HORIZON = P['gait.cwv_radius'], P['body_control.workspace_horizon']


def walking():
    return Walking(P, CENTRES, HIPS, P['machine.cg_offset'])


def legs(shift=(0.0, 0.0)):
    return {i: LegInput(CENTRES[i - 1] + [*shift, 0.0], np.zeros(3), 0.0) for i in range(1, 7)}


def forward(v):
    return Operator(velocity=np.array([v, 0.0, 0.0]), deadman=True)


def test_feet_far_from_their_edge_leave_the_motion_free():
    w = walking()
    w.reach(legs(), forward(0.2))
    assert w.scale == 1.0 and w.note == ''                     # 0.28 m at 0.2 m/s: 1.4 s > the 1 s horizon


def test_the_body_slows_as_a_foot_nears_the_edge_and_stops_there():
    w = walking()
    body_moved = 0.2                                            # the feet are 0.2 m behind their centres
    w.reach(legs((-body_moved, 0.0)), forward(0.2))
    assert w.scale == pytest.approx((RADIUS - body_moved) / 0.2 / HORIZON)
    assert 'working volume' in w.note
    w.reach(legs((-RADIUS, 0.0)), forward(0.2))
    assert w.scale == 0.0                                       # at the edge: no further
    w.reach(legs((-RADIUS, 0.0)), forward(-0.2))
    assert w.scale == 1.0                                       # back inwards is free


def test_without_the_dead_man_nothing_is_slowed():
    w = walking()
    w.reach(legs((-RADIUS, 0.0)), Operator(velocity=np.array([0.2, 0.0, 0.0]), deadman=False))
    assert w.scale == 1.0


def test_a_lifted_leg_is_held_lift_height_above_where_it_left():
    w = walking()
    lifted = {3: None}
    out = w.swing_targets(legs(), [1, 2, 4, 5, 6], lifted)
    assert out[3] == pytest.approx(CENTRES[2] + [0.0, 0.0, P['body_control.lift_height']])
    assert lifted[3] is not None                                # captured once, then held
    assert w.swing_targets(legs(), [1, 2, 3, 4, 5, 6], lifted) == {}   # still supporting: no target
