"""What the body controller knows of the body: fused attitude, altitude over the feet, odometry."""
import math

import numpy as np
import pytest

from mecant_body_ctrl import reference as R
from mecant_body_ctrl.estimation import Estimator, horizontal_acceleration
from mecant_config import params

P = params.load()
DT = P['body_control.period']
FEET = np.array(P['machine.nominal_feet']).reshape(6, 3)      # z = -0.61: the nominal stand


def test_the_fused_attitude_follows_the_gyro_and_not_a_false_tilt_of_the_inclinometer():
    est = Estimator(P)
    for _ in range(20):
        est.attitude(0.0, 0.0, np.zeros(3), DT)
    for _ in range(5):                       # the body accelerates: the inclinometer reads 2 deg, the gyro nothing
        roll, _ = est.attitude(math.radians(2.0), 0.0, np.zeros(3), DT)
    assert abs(roll) < math.radians(2.0) * 5 * DT / P['body_control.attitude_fusion_time'] * 1.01
    est = Estimator(P)
    est.attitude(0.0, 0.0, np.zeros(3), DT)
    roll, _ = est.attitude(0.0, 0.0, np.array([0.1, 0.0, 0.0]), DT)   # a real roll rate shows at once
    assert roll == pytest.approx(0.1 * DT * (1 - DT / P['body_control.attitude_fusion_time']), rel=1e-9)


def test_without_fusion_the_attitude_is_the_median_filtered_inclinometer():
    est = Estimator({**P, 'body_control.attitude_fusion_time': 0.0})
    f = R.HybridMedianFilter()
    for x in (0.01, 0.02, 0.5, 0.02, 0.01):        # a spike is taken out
        assert est.attitude(x, 0.0, np.zeros(3), DT)[0] == f(x)


def test_the_altitude_is_over_the_supporting_feet_in_the_path_frame():
    est = Estimator(P)
    support = [1, 2, 3, 4, 5, 6]
    loads = {i: 8000.0 for i in support}
    assert est.altitude(FEET, np.eye(3), support, loads) == pytest.approx(0.61)
    tilt = R.path_to_body(0.0, math.radians(5.0))            # the body pitched over level feet
    feet = FEET @ tilt.T                                     # the same feet seen from the pitched body
    assert Estimator(P).altitude(feet, tilt, support, loads) == pytest.approx(0.61)


def test_odometry_reads_the_body_speed_from_feet_that_stay_put():
    est = Estimator(P)
    v = np.array([0.1, -0.05])
    for k in range(60):
        est.odometry({i: FEET[i - 1] - np.r_[v * k * DT, 0.0] for i in range(1, 7)}, DT)
    assert est.velocity == pytest.approx(v, rel=1e-6)


def test_odometry_does_not_read_a_pitching_body_as_speed():
    w = 0.1                                               # [rad/s] the body pitches over feet that stay put

    def speed(with_gyro):
        est = Estimator(P)
        for k in range(60):
            seen = R.path_to_body(0.0, w * k * DT)          # the feet, seen from the body pitched by w t
            est.odometry({i: seen @ FEET[i - 1] for i in range(1, 7)}, DT, (0.0, w, 0.0) if with_gyro else (0.0,) * 3)
        return est.velocity
    assert abs(speed(False)[0]) == pytest.approx(w * 0.61, rel=0.05)    # w times the height, without the rates
    assert np.abs(speed(True)).max() < 1e-3


def test_a_tilted_body_at_rest_reads_no_acceleration():
    g = P['machine.gravity']
    for roll, pitch in ((0.05, 0.0), (0.0, -0.08), (0.04, 0.07)):
        at_rest = g * (R.path_to_body(roll, pitch) @ np.array([0.0, 0.0, 1.0]))   # the accelerometer's reading
        assert horizontal_acceleration(at_rest, (roll, pitch), np.zeros(3), np.zeros(2), g) == \
            pytest.approx(np.zeros(2), abs=1e-12)


def test_the_accelerometer_takes_the_lag_out_of_the_odometry_speed():
    """The body speeds up at 0.5 m/s^2 over feet that stay put: the filtered odometry lags the speed
    by about a time constant's worth, the speed fused with the accelerometer by much less."""
    a, g = np.array([0.5, -0.2]), P['machine.gravity']

    def lag(fusion):
        est = Estimator({**P, 'body_control.accelerometer_fusion': fusion})
        for k in range(30):
            est.odometry({i: FEET[i - 1] - np.r_[0.5 * a * (k * DT) ** 2, 0.0] for i in range(1, 7)}, DT,
                         accel=np.r_[a, g], attitude=(0.0, 0.0))
        return np.linalg.norm(a * 29 * DT - est.velocity)
    alone = lag(False)
    assert alone == pytest.approx(np.linalg.norm(a) * DT * (1 / P['body_control.odometry_filter'] - 0.5), rel=0.05)
    assert lag(True) < 0.2 * alone


def test_an_accelerometer_bias_leaves_a_speed_error_of_the_bias_times_the_filter_time_constant():
    """Feet standing still, the accelerometer 0.1 m/s^2 off: the fused speed settles at b dt (1 - a) / a
    (a the odometry filter's weight, 77 ms at 0.3 per 33 ms cycle), as docs/CLOSED_LOOP.md says."""
    b, g, a = 0.1, P['machine.gravity'], P['body_control.odometry_filter']
    est = Estimator(P)
    for _ in range(200):
        est.odometry({i: FEET[i - 1] for i in range(1, 7)}, DT, accel=np.array([b, 0.0, g]), attitude=(0.0, 0.0))
    assert est.velocity[0] == pytest.approx(b * DT * (1 - a) / a, rel=1e-6)
    assert DT * (1 - a) / a == pytest.approx(0.077, abs=0.001)
