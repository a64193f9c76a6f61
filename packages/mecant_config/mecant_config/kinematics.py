"""Pantograph leg kinematics and static forces (thesis App. A).

Joints are ordered as in Eq. 15: radial piston s_r [m], vertical piston
s_v [m], rotation alpha [rad]. Positions are in the leg frame (a body frame
translated to the hip). Forces are the force of the **ground on the foot**
(DESIGN §3); the leg pushes the ground with the opposite force, so actuator
forces are tau = -J^T F (Eq. 12-16). With K_v < 0 a supporting foot (F_z > 0)
therefore needs a positive vertical actuator force of |K_v| F_z.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .params import load

__all__ = ['LegGeometry', 'Unreachable', 'forward', 'inverse', 'jacobian', 'actuator_forces', 'foot_force',
           'DEFAULT_GEOMETRY']


class Unreachable(ValueError):
    """A foot position outside the leg's strokes (or not finite); the message names the limit."""


@dataclass(frozen=True)
class LegGeometry:
    """Constants of App. A and the actuator strokes."""

    k_r: float
    k_v: float
    r0: float
    h0: float
    s_r_range: tuple[float, float]
    s_v_range: tuple[float, float]

    @classmethod
    def from_params(cls, p: dict) -> 'LegGeometry':
        return cls(p['leg.k_r'], p['leg.k_v'], p['leg.r0'], p['leg.h0'],
                   tuple(p['leg.s_r_range']), tuple(p['leg.s_v_range']))


DEFAULT_GEOMETRY = LegGeometry.from_params(load())   # MECANT I's legs, from mecant1.yaml


def forward(joints, geo: LegGeometry = DEFAULT_GEOMETRY) -> np.ndarray:
    """Foot position from (s_r, s_v, alpha) (Eq. 1-3)."""
    s_r, s_v, alpha = np.asarray(joints, float)
    p_r = geo.r0 + geo.k_r * s_r
    return np.array([p_r * np.cos(alpha), p_r * np.sin(alpha), geo.h0 + geo.k_v * s_v])


def inverse(foot, geo: LegGeometry = DEFAULT_GEOMETRY, check: bool = True) -> np.ndarray:
    """Joints from a foot position (Eq. 4-6, with the four-sector rule for s_r).

    Eq. 5 is used as s_v = (p_z - H_0) / K_v. Raises :class:`Unreachable` naming the
    limit when the target is outside the strokes (``check=True``).
    """
    px, py, pz = np.asarray(foot, float)
    if not np.all(np.isfinite([px, py, pz])):
        raise Unreachable(f'foot position {foot} is not finite')
    alpha = float(np.arctan2(py, px))
    if abs(np.cos(alpha)) >= np.sqrt(2) / 2:
        s_r = (px / np.cos(alpha) - geo.r0) / geo.k_r
    else:
        s_r = (py / np.sin(alpha) - geo.r0) / geo.k_r
    s_v = (pz - geo.h0) / geo.k_v
    if check:
        for name, value, (lo, hi) in (('s_r', s_r, geo.s_r_range), ('s_v', s_v, geo.s_v_range)):
            if not lo - 1e-9 <= value <= hi + 1e-9:
                raise Unreachable(f'foot {np.round(foot, 3).tolist()} unreachable: {name} = {value:.3f} m '
                                 f'outside its stroke [{lo:g}, {hi:g}] m')
    return np.array([s_r, s_v, alpha])


def jacobian(joints, geo: LegGeometry = DEFAULT_GEOMETRY) -> np.ndarray:
    """d(foot)/d(joints) (Eq. 15)."""
    s_r, _, alpha = np.asarray(joints, float)
    p_r = geo.r0 + geo.k_r * s_r
    c, s = np.cos(alpha), np.sin(alpha)
    return np.array([[geo.k_r * c, 0.0, -p_r * s],
                     [geo.k_r * s, 0.0, p_r * c],
                     [0.0, geo.k_v, 0.0]])


def actuator_forces(joints, foot_force, geo: LegGeometry = DEFAULT_GEOMETRY) -> np.ndarray:
    """(F_r, F_v, T_r) that make the ground push the foot with ``foot_force`` (Eq. 12-16)."""
    return -jacobian(joints, geo).T @ np.asarray(foot_force, float)


def foot_force(joints, actuator, geo: LegGeometry = DEFAULT_GEOMETRY) -> np.ndarray:
    """Force of the ground on the foot balancing actuator forces (Eq. 7-11, with F_t = T_r / p_r)."""
    return -np.linalg.solve(jacobian(joints, geo).T, np.asarray(actuator, float))
