"""The support set and the loading and unloading ramps of 4.4."""
import numpy as np
import pytest

from mecant_body_ctrl.controller import LegInput
from mecant_body_ctrl.support import Support
from mecant_config import params

P = params.load()
RAMP = P['body_control.support_ramp_time']
DT = P['body_control.period']


def legs(t, contact=(1, 2, 3, 4, 5, 6), fault=None, stamp=None, fz=8000.0):
    fault = fault or {}
    return {i: LegInput(np.zeros(3), np.zeros(3), stamp if stamp is not None else t, i in contact, fault.get(i, 0),
                        np.array([0.0, 0.0, fz])) for i in range(1, 7)}


def test_fresh_healthy_legs_in_contact_support_and_untrustworthy_sensors_do_not():
    s = Support(P)
    assert s.select(1.0, legs(1.0)) == [1, 2, 3, 4, 5, 6]
    assert s.select(1.0, legs(1.0, fault={2: 1, 3: 3, 4: 2, 5: 4})) == [1, 4, 5, 6]   # stale command, unreachable: ok
    assert s.select(1.0, legs(1.0, stamp=1.0 - 2 * P['body_control.stale_leg_timeout'])) == []
    assert s.select(1.0, legs(1.0, contact=(1, 2, 3))) == [1, 2, 3]


def test_a_leg_to_lift_is_unloaded_over_the_ramp_then_leaves():
    s = Support(P)
    s.select(0.0, legs(0.0))
    s.lifted = {3: None}
    t, weights = 1.0, []
    while 3 in s.select(t, legs(t)):
        weights.append(s.weight(t, 3))
        assert s.ramping()
        t += DT
    assert t - 1.0 == pytest.approx(RAMP, abs=DT + 1e-9)
    assert weights[0] == 1.0 and np.all(np.diff(weights) < 0) and weights[-1] >= 0.0
    assert not s.ramping()


def test_a_leg_that_lands_after_a_ramp_time_away_is_loaded_from_the_force_it_carries():
    s = Support(P)
    s.select(0.0, legs(0.0))
    s.select(0.1, legs(0.1, contact=(1, 2, 3, 4, 5)))              # leg 6 away
    t = 0.1 + RAMP + 0.1
    assert s.select(t, legs(t, fz=2000.0)) == [1, 2, 3, 4, 5, 6]    # lands carrying 2 kN
    assert 6 in s.loading and s.ramping() and 6 in s.force_held()
    s.start_loading(t, [1, 2, 3, 4, 5, 6], np.tile([0.0, 0.0, 8000.0], (6, 1)))   # its share is 8 kN
    assert s.weight(t, 6) == pytest.approx(2000.0 / 8000.0)         # a quarter of the way already
    t2 = t + 0.5 * RAMP
    s.select(t2, legs(t2))
    assert s.weight(t2, 6) == pytest.approx(0.75)
    t3 = t + 0.8 * RAMP                                             # 0.25 + 0.8 of the ramp: loaded
    s.select(t3, legs(t3))
    assert 6 not in s.loading and not s.ramping()


def test_a_flicker_of_contact_is_not_a_landing():
    s = Support(P)
    s.select(0.0, legs(0.0))
    s.select(0.03, legs(0.03, contact=(1, 2, 3, 4, 5)))
    s.select(0.06, legs(0.06))
    assert not s.loading
