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
    assert all(mode == MODE_IDLE for mode, _, _ in cycle.commands.values())


def test_a_non_finite_specific_force_is_refused_and_every_leg_holds():
    cycle = BodyController(P).cycle(1.0, legs(), (0.0, 0.0, np.zeros(3), np.array([np.nan, 0.0, 9.81])), Operator())
    assert cycle.out is None and cycle.problem.startswith('input refused: the specific force')
    assert all(mode == MODE_IDLE for mode, _, _ in cycle.commands.values())


def test_a_wrongly_shaped_leg_state_is_a_bug_and_is_raised_not_held():
    with pytest.raises(Exception) as got:
        BodyController(P).cycle(1.0, legs(foot=np.zeros(2)), (0.0, 0.0, np.zeros(3), None), Operator())
    assert not isinstance(got.value, (RejectedInput, InfeasibleDistribution))


def test_a_good_cycle_commands_every_leg():
    cycle = BodyController(P).cycle(1.0, legs(), (0.0, 0.0, np.zeros(3), None), Operator())
    assert cycle.out is not None and sorted(cycle.commands) == [1, 2, 3, 4, 5, 6]
    assert sum(f[2] for _, f, _ in cycle.commands.values()) == pytest.approx(P['machine.mass'] * P['machine.gravity'],
                                                                              rel=0.05)
