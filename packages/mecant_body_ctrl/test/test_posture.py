"""The posture loops (4.1.3 rules plus stiffness and damping) as one correction wrench."""
import numpy as np
import pytest

from mecant_body_ctrl.posture import Posture
from mecant_config import params

P = params.load()
DT = P['body_control.period']
UP = np.array([0.0, 0.0, 1.0])
SIX = [1, 2, 3, 4, 5, 6]


def cycles(posture, n, altitude, reference, roll=0.0, pitch=0.0, gyro=(0.0, 0.0, 0.0), support=SIX, t0=0.0):
    return [posture.correction(t0 + k * DT, DT, support, altitude=altitude, altitude_ref=reference, roll=roll, pitch=pitch,
                               gyro=np.array(gyro), up=UP)
            for k in range(n)]


def test_an_altitude_step_becomes_a_ramp_of_the_spring_force():
    post = Posture(P)
    out = cycles(post, 4, altitude=0.60, reference=0.65)       # 50 mm low: beyond the rules' 15 mm dead zone
    spring = P['body_control.altitude_stiffness'] * P['body_control.max_speed'][2] * DT
    rule = out[0][2] - spring                                    # the rules' lift, held between rule instants
    assert rule > 0
    for k, w in enumerate(out):                                  # the target moves max_speed[z] per second
        assert w[2] == pytest.approx(rule + (k + 1) * spring, rel=1e-9)
        assert np.allclose(w[[0, 1, 3, 4, 5]], 0.0)


def test_a_small_tilt_inside_the_dead_zone_is_met_by_stiffness_and_damping_alone():
    post = Posture(P)
    roll, pitch, gyro = 0.004, -0.003, (0.01, -0.02, 0.0)        # below the 0.0087 rad dead zone
    w = cycles(post, 1, altitude=0.61, reference=0.61, roll=roll, pitch=pitch, gyro=gyro)[0]
    k, c = np.array(P['body_control.attitude_stiffness']), np.array(P['body_control.attitude_damping'])
    assert w[3:5] == pytest.approx(-k * [roll, pitch] - c * np.array(gyro[:2]), rel=1e-9)
    assert post.states == (0, 0, 0)                              # RULE_IDLE on every axis


def test_four_supporting_legs_take_the_attitude_pair_of_their_own():
    p = {**P, 'body_control.attitude_stiffness_4': [1.5e5, 4.0e4], 'body_control.attitude_damping_4': [800.0, 2e3]}
    roll, pitch, gyro = 0.004, -0.003, (0.01, -0.02, 0.0)        # inside the rules' dead zone
    for support, suffix in (([1, 2, 4, 5], '_4'), ([1, 2, 3, 4, 5], ''), (SIX, '')):
        w = cycles(Posture(p), 1, altitude=0.61, reference=0.61, roll=roll, pitch=pitch, gyro=gyro, support=support)[0]
        k = np.array(p[f'body_control.attitude_stiffness{suffix}'])
        c = np.array(p[f'body_control.attitude_damping{suffix}'])
        assert w[3:5] == pytest.approx(-k * [roll, pitch] - c * np.array(gyro[:2]), rel=1e-9), support


def test_a_new_support_set_restarts_the_altitude_rate_without_a_kick():
    post = Posture(P)
    cycles(post, 10, altitude=0.61, reference=0.61)
    four = [1, 2, 4, 5]                     # over other feet the altitude reads 10 mm more (inside the dead zone)
    w = post.correction(10 * DT, DT, four, altitude=0.62, altitude_ref=0.61, roll=0.0, pitch=0.0, gyro=np.zeros(3), up=UP)
    spring = P['body_control.altitude_stiffness'] * P['body_control.max_speed'][2] * DT
    assert w[2] == pytest.approx(-spring, rel=1e-9)              # the spring's ramp from there; no damping kick


def test_each_support_size_has_its_own_rules_started_afresh_on_a_change():
    post = Posture(P)
    six, four = post.rule_set(6), post.rule_set(4)
    assert six is not four and post.rule_set(5) is not six
    assert six[0].p == post.rule_set(6)[0].p and six[0].p != four[0].p
