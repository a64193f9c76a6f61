"""The public harness (mecant_bringup.testing): deterministic steps, typed topics, events, leases."""
import math

import pytest

from mecant_bringup.testing import Machine, MachineTimeout, lease_domain
from mecant_msgs.msg import BodyState, LegState
from mecant_msgs.srv import SetDistributionMethod


def test_stepping_in_pieces_is_the_same_run_as_in_one_go():
    with Machine(scenario='flat', seed=5) as a:
        a.advance(0.6)
        a.advance(0.4)
        pieces = a.digest()
    with Machine(scenario='flat', seed=5) as b:
        b.advance(1.0)
        assert b.t == pytest.approx(1.0)
        assert b.digest() == pieces
        assert isinstance(b.body_state, BodyState) and isinstance(b.latest('leg_3/state'), LegState)
        assert len(b.history('/sim/truth/odom')) >= 99


def test_events_act_at_the_next_instant_and_run_until_names_the_time_when_it_runs_out():
    with Machine(scenario='flat') as m:
        m.advance(2.0)
        m.event(altitude=0.7)
        t = m.run_until(lambda: m.body_state.altitude_reference == pytest.approx(0.7), sim_timeout=0.2)
        assert t <= 2.05 and any('altitude: ok' in line for line in m.log)
        m.event(lift=[3, 3])
        m.advance(0.05)
        assert any('lift: refused leg 3 named twice' in line for line in m.log), m.log
        with pytest.raises(MachineTimeout, match=r'sim time 2\.\d+ s; body: mode 0'):
            m.run_until(lambda: abs(m.body_state.roll) > math.radians(30), sim_timeout=0.3)
        with pytest.raises(ValueError, match='one of altitude'):
            m.event(fly=True)
        answer = m.call('body/set_distribution_method', SetDistributionMethod.Request(method=2, plane=0))
        assert answer.success and 'qp' in answer.message


def test_the_processes_variant_is_the_same_machine():
    with Machine('support_release', seed=2) as one:
        one.advance(0.5)
        expected = one.digest()
    with Machine('support_release', seed=2, processes=True) as many:
        many.advance(0.5)
        gave_up = [s.message for d in many.history('/diagnostics') for s in d.status if 'lockstep' in s.message]
        assert many.digest() == expected, gave_up
        assert many.body_state is not None


def test_domain_leases_are_exclusive_until_released():
    a, b = lease_domain(), lease_domain()
    assert a.domain_id != b.domain_id
    a.release()
    c = lease_domain()
    b.release()
    c.release()
