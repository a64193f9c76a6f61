"""A user's own integration test of the MECANT I stack (copy it into your repository).

Needs only the installed packages: the ``mecant`` pytest plugin gives the
``mecant_graph`` fixture, the ``mecant_run`` marker configures it. Here the
attitude damping is raised, and the test asserts that the body comes back
level within a second of the roll couple of the ``altitude_attitude`` run.
"""
import math

import pytest

ROLL_COUPLE_END = 8.0      # [s] the run's roll couple (two opposite 5 kN pushes) acts 7.5-8.0 s


@pytest.mark.mecant_run('altitude_attitude', seed=1, overrides={'body_control.attitude_damping': [9000.0, 9000.0]})
def test_more_attitude_damping_still_recovers_the_roll_within_a_second(mecant_graph, mecant_params):
    m = mecant_graph
    assert mecant_params['body_control.attitude_damping'] == [9000.0, 9000.0]
    m.advance(ROLL_COUPLE_END)
    assert abs(m.body_state.roll) > math.radians(2.0), m.describe()      # the couple tilted it
    dead_zone = math.radians(0.5)
    t = m.run_until(lambda: abs(m.body_state.roll) < dead_zone, sim_timeout=1.0)
    assert t - ROLL_COUPLE_END <= 1.0
