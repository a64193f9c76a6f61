"""One body cycle's answers to bad input: a refused input holds every leg; a bug is raised, not held."""
import numpy as np
import pytest

from mecant_body_ctrl.controller import BodyController, LegInput, Operator
from mecant_body_ctrl.errors import InfeasibleDistribution, RejectedInput
from mecant_config import params
from mecant_leg_ctrl.leg import MODE_IDLE

P = params.load()
FEET = np.asarray(P['machine.nominal_feet']).reshape(6, 3)


def legs(t=1.0, foot=None):
    return {i: LegInput(FEET[i - 1] if foot is None else foot, np.array([0.15, 0.1, 0.0]), t,
                        force=np.array([0.0, 0.0, 8000.0])) for i in range(1, 7)}


def test_an_implausible_attitude_is_refused_and_every_leg_holds():
    cycle = BodyController(P).cycle(1.0, legs(), (1.2, 0.0, np.zeros(3), None), Operator())
    assert cycle.out is None and cycle.problem.startswith('input refused: roll')
    assert all(mode == MODE_IDLE for mode, _, _, _ in cycle.commands.values())


def test_a_non_finite_specific_force_is_refused_and_every_leg_holds():
    cycle = BodyController(P).cycle(1.0, legs(), (0.0, 0.0, np.zeros(3), np.array([np.nan, 0.0, 9.81])), Operator())
    assert cycle.out is None and cycle.problem.startswith('input refused: the specific force')
    assert all(mode == MODE_IDLE for mode, _, _, _ in cycle.commands.values())


def test_a_wrongly_shaped_leg_state_is_a_bug_and_is_raised_not_held():
    with pytest.raises(Exception) as got:
        BodyController(P).cycle(1.0, legs(foot=np.zeros(2)), (0.0, 0.0, np.zeros(3), None), Operator())
    assert not isinstance(got.value, (RejectedInput, InfeasibleDistribution))


def test_a_good_cycle_commands_every_leg():
    cycle = BodyController(P).cycle(1.0, legs(), (0.0, 0.0, np.zeros(3), None), Operator())
    assert cycle.out is not None and sorted(cycle.commands) == [1, 2, 3, 4, 5, 6]
    assert sum(f[2] for _, f, _, _ in cycle.commands.values()) == pytest.approx(P['machine.mass'] * P['machine.gravity'],
                                                                              rel=0.05)


def test_supporting_legs_are_asked_the_foot_velocity_of_the_altitude_target_s_ramp():
    """Standing at the reference the feet are asked no motion; after the operator's step up the
    target ramps at max_speed[z], and every supporting foot is asked to move down relative to the
    body at that speed; when the support set changes, the target's ramp back from the new set's
    altitude asks nothing (that altitude jumped with the feet, not with the body)."""
    c = BodyController(P)
    level = (0.0, 0.0, np.zeros(3), None)
    period = P['body_control.period']
    first = c.cycle(1.0, legs(), level, Operator())
    assert all(not v.any() for _, _, _, v in first.commands.values())
    c.set_altitude(c.altitude_ref + 0.05)
    cycle = c.cycle(1.0 + period, legs(1.0 + period), level, Operator())
    for mode, _, _, v in cycle.commands.values():
        assert mode != MODE_IDLE
        assert v == pytest.approx([0.0, 0.0, -P['body_control.max_speed'][2]])
    five = legs(1.0 + 2 * period)
    five[3].foot = FEET[2] - np.array([0.0, 0.0, 0.08])    # leg 3 off the ground (a fork taken away)
    five[3].contact, five[3].force = False, np.zeros(3)
    cycle = c.cycle(1.0 + 2 * period, five, level, Operator())
    assert 3 not in cycle.out.support and c.posture._alt_target != c.altitude_ref
    assert all(not v.any() for _, _, _, v in cycle.commands.values())
