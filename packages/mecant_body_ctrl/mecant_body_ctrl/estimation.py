"""What the body controller knows of the body: attitude, altitude over the feet, speed. No rclpy.

* Attitude (4.1.3): the inclinometer, median-filtered, fused with the rate
  gyro. The inclinometer is damped and reads body accelerations as tilt;
  integrating the gyro and pulling the result towards the inclinometer with
  time constant ``body_control.attitude_fusion_time`` removes both the lag
  and the false tilt of a swaying body (0: the inclinometer alone, as the
  thesis did).
* Altitude (4.1.3): the body origin over the supporting feet in the path
  frame, each foot's noticed sinkage added (:mod:`mecant_body_ctrl.sinkage`):
  over the surface where the feet landed, not over feet sunk since.
* Speed over the ground: odometry from the supporting feet, which stay where
  they are while the body moves and turns over them, filtered
  (``body_control.odometry_filter``). With ``body_control.accelerometer_fusion``
  the filter is complementary: between odometry speeds it integrates the
  IMU's horizontal acceleration, so the filter's lag is not in the velocity
  feedback's loop (the odometry still sets the speed at low frequency; the
  accelerometer's bias b leaves b times the filter's time constant).
"""
from __future__ import annotations

import numpy as np

from . import reference as R
from .sinkage import SinkageEstimator

__all__ = ['Estimator']


class Estimator:
    """The body's attitude, altitude and horizontal speed, updated once per body cycle."""

    def __init__(self, p: dict):
        self.p = p
        self._filters = [R.HybridMedianFilter(), R.HybridMedianFilter()]
        self._attitude: np.ndarray | None = None
        self.sinkage = SinkageEstimator(p['body_control.sinkage_limit'], p['body_control.sinkage_deadband'])
        self._feet_before: dict[int, np.ndarray] = {}
        self.velocity = np.zeros(2)      # [m/s] the body's horizontal speed over its feet, body frame

    def attitude(self, roll: float, pitch: float, gyro: np.ndarray, dt: float) -> tuple[float, float]:
        """Filtered and fused (roll, pitch) [rad] from an inclinometer reading and the gyro rates."""
        tau = self.p['body_control.attitude_fusion_time']
        meas = np.array([self._filters[0](roll), self._filters[1](pitch)])
        if tau <= 0.0 or self._attitude is None:
            self._attitude = meas
        else:
            self._attitude = self._attitude + np.asarray(gyro[:2]) * dt
            self._attitude += min(1.0, dt / tau) * (meas - self._attitude)
        return float(self._attitude[0]), float(self._attitude[1])

    def altitude(self, feet: np.ndarray, to_body: np.ndarray, support: list[int], loads: dict[int, float],
                 sinkage: bool = True) -> float:
        """Height of the body origin over the supporting ``feet`` (body frame, rows in ``support``
        order) in the path frame (``to_body``: path -> body); with ``sinkage`` (the force schemes)
        over the surface where they landed. The sinkage estimate is updated either way."""
        z = (feet @ to_body)[:, 2]      # body -> path: multiply by R^T on the left
        sunk = self.sinkage.update(dict(zip(support, z.tolist())), loads)
        if sinkage:
            z = z + np.array([sunk[i] for i in support])
        return float(-z.mean())

    def odometry(self, feet: dict[int, np.ndarray], dt: float, gyro=(0.0, 0.0, 0.0), accel=None,
                 attitude=(0.0, 0.0)) -> None:
        """The body moves against its ground-fixed supporting ``feet`` (leg -> body-frame position).

        A foot fixed on the ground moves in the body frame at -v - w x p (rigid body, body rates
        ``gyro``), so v = -dp/dt - w x p: without the rotation term a body pitching at w_y
        would read w_y times its height as speed."""
        both = [i for i in feet if i in self._feet_before]
        if both:
            now, before = (np.array([f[i] for i in both]) for f in (feet, self._feet_before))
            v = np.mean(-(now - before) / dt - np.cross(np.asarray(gyro, float), 0.5 * (now + before)), axis=0)
            if accel is not None and self.p['body_control.accelerometer_fusion']:
                self.velocity = self.velocity + dt * horizontal_acceleration(accel, attitude, gyro, self.velocity,
                                                                             self.p['machine.gravity'])
            self.velocity += self.p['body_control.odometry_filter'] * (v[:2] - self.velocity)
        self._feet_before = {i: np.asarray(f, float).copy() for i, f in feet.items()}


def horizontal_acceleration(accel, attitude, gyro, velocity, g: float) -> np.ndarray:
    """The body's acceleration along its own x and y [m/s^2] from the accelerometer's specific force
    (body frame): gravity, seen through the (roll, pitch) ``attitude``, taken off, and the rotation
    of the body frame under the body's ``velocity`` (dv/dt = a - w x v)."""
    roll, pitch = attitude
    f = np.asarray(accel, float)
    a = f[:2] + g * np.array([np.sin(pitch), -np.sin(roll) * np.cos(pitch)])
    w = float(np.asarray(gyro, float)[2])
    return a - w * np.array([-velocity[1], velocity[0]])
