"""What the body controller's inputs mean, without ROS: attitude from the IMU quaternion, the
operator from the joystick, a leg's state checked. The node and the offline runner both turn
their inputs into :class:`~mecant_body_ctrl.controller.LegInput` and
:class:`~mecant_body_ctrl.controller.Operator` here, so both compute on the same numbers."""
from __future__ import annotations

import math

import numpy as np

from .controller import LegInput, Operator
from .errors import RejectedInput

__all__ = ['attitude_from_quaternion', 'operator_from_joy', 'leg_input']

def _finite(*values) -> bool:
    return all(math.isfinite(v) for v in values)


def attitude_from_quaternion(x: float, y: float, z: float, w: float) -> tuple[float, float]:
    """Roll and pitch [rad] of a unit quaternion (the IMU's orientation, yaw unknown)."""
    if not _finite(x, y, z, w) or abs(x ** 2 + y ** 2 + z ** 2 + w ** 2 - 1.0) > 0.05:
        raise RejectedInput('imu orientation is not a finite unit quaternion')
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x ** 2 + y ** 2))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    return roll, pitch


def operator_from_joy(axes, buttons, joy_map: dict, max_speed, max_rate) -> Operator:
    """Joystick axes (clamped to [-1, 1], NaN as 0) and the enable button -> operator references."""
    need = max(joy_map['axis_vx'], joy_map['axis_vy'], joy_map['axis_wz'])
    if len(axes) <= need or len(buttons) <= joy_map['enable_button']:
        raise RejectedInput(f'joy: needs {need + 1} axes and {joy_map["enable_button"] + 1} buttons')
    axes = [max(-1.0, min(1.0, a)) if math.isfinite(a) else 0.0 for a in axes]
    ux, uy = axes[joy_map['axis_vx']], axes[joy_map['axis_vy']]
    return Operator(velocity=np.array([ux * max_speed[0], uy * max_speed[1], 0.0]),
                    rate=np.array([0.0, 0.0, axes[joy_map['axis_wz']] * max_rate[2]]),
                    utility=(ux, uy), deadman=bool(buttons[joy_map['enable_button']]))


def leg_input(leg_id: int, foot, joints, stamp: float, contact: bool, fault: int, force) -> LegInput:
    """A leg's reported state as the body controller uses it; implausible values are refused."""
    foot, joints, force = (np.asarray(v, float) for v in (foot, joints, force))
    if not _finite(*foot, *joints) or np.abs(foot).max() > 5.0:
        raise RejectedInput(f'leg_{leg_id}/state foot_position or joint_position not finite/plausible')
    if not _finite(*force):
        raise RejectedInput(f'leg_{leg_id}/state foot_force not finite')
    return LegInput(foot, joints, stamp, bool(contact), int(fault), force)
