"""Feasibility and stability of a leg force distribution (thesis 4.3, 6.1).

Detects upward or too small vertical forces, actuator limits exceeded and a
tangential/normal ratio above mu; computes the stability margin of the
support polygon and the slip-risk figure. :func:`feasible_distribution`
then acts as the thesis says: scale down the operator's share (and warn),
and if that is not enough add the stabilising force from the centre of
gravity towards the centre of the support polygon.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .distribution import plane_rotation, terrain_normal_from_feet

__all__ = ['Feasibility', 'assess', 'stability_margin', 'support_centre', 'feasible_distribution',
           'SCALE_STEPS']

#: Bisection steps for the largest feasible operator share (resolution 2**-SCALE_STEPS).
SCALE_STEPS = 6


@dataclass
class Feasibility:
    """Flags and figures of one distribution."""

    upward_force: bool = False          # some F_n below the minimum support force
    actuator_limit: bool = False        # some actuator force beyond its limit
    friction_exceeded: bool = False     # some |F_t| / F_n above mu
    max_ratio: float = 0.0              # slip risk: max |F_t| / F_n
    stability_margin: float = 0.0       # [m] cg to the nearest support polygon edge (negative outside)
    change_support_set: bool = False    # the gait should change the support set (6.1)
    messages: list[str] = field(default_factory=list)

    @property
    def feasible(self) -> bool:
        return not (self.upward_force or self.actuator_limit or self.friction_exceeded)


def _cross(u, v) -> float:
    return float(u[0] * v[1] - u[1] * v[0])


def _hull(points: np.ndarray) -> np.ndarray:
    """Convex hull (counter-clockwise) of 2-D points, monotone chain."""
    pts = sorted(map(tuple, points))
    if len(pts) < 3:
        return np.array(pts)

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and _cross(np.subtract(out[-1], out[-2]), np.subtract(p, out[-2])) <= 0:
                out.pop()
            out.append(p)
        return out
    lower, upper = half(pts), half(reversed(pts))
    return np.array(lower[:-1] + upper[:-1])


def stability_margin(feet, cg_xy=(0.0, 0.0)) -> float:
    """Signed distance [m] from the cg's XY projection to the support polygon edge (> 0 inside)."""
    hull = _hull(np.asarray(feet, float)[:, :2])
    c = np.asarray(cg_xy, float)
    d = np.inf
    for a, b in zip(hull, np.roll(hull, -1, axis=0)):
        e = b - a
        d = min(d, _cross(e, c - a) / np.linalg.norm(e))   # left of a CCW edge = inside
    return float(d)


def support_centre(feet) -> np.ndarray:
    """Centre point (vertex mean of the hull) of the support polygon in XY."""
    return _hull(np.asarray(feet, float)[:, :2]).mean(axis=0)


def assess(feet, forces, *, mu: float, min_normal: float, terrain_normal=None, cg_xy=(0.0, 0.0),
           min_margin: float = 0.1, actuator_forces=None, actuator_limits=None) -> Feasibility:
    """Check one distribution. Normals and tangents are taken in the terrain frame."""
    feet = np.asarray(feet, float)
    forces = np.asarray(forces, float)
    normal = terrain_normal_from_feet(feet) if terrain_normal is None else np.asarray(terrain_normal, float)
    local = forces @ plane_rotation(normal).T
    fn = local[:, 2]
    ft = np.hypot(local[:, 0], local[:, 1])
    out = Feasibility()
    out.max_ratio = float(np.max(np.where(fn > 1e-9, ft / np.maximum(fn, 1e-9), np.inf)))
    if np.any(fn < min_normal):
        out.upward_force = True
        out.messages.append(f'normal force {fn.min():.0f} N below {min_normal:.0f} N')
    if out.max_ratio > mu:
        out.friction_exceeded = True
        out.messages.append(f'tangential/normal {out.max_ratio:.2f} above mu {mu:.2f}')
    if actuator_forces is not None:
        tau = np.asarray(actuator_forces, float)
        lim = np.asarray(actuator_limits, float)
        if np.any(tau < lim[..., 0]) or np.any(tau > lim[..., 1]):
            out.actuator_limit = True
            out.messages.append('actuator force beyond its limit')
    out.stability_margin = stability_margin(feet, cg_xy)
    out.change_support_set = out.upward_force or out.stability_margin < min_margin
    return out


def feasible_distribution(distribute: Callable, feet, base_wrench, operator_wrench, check: Callable,
                          cg_xy=(0.0, 0.0), stabilising_gain: float = 5000.0, stabilising_max: float = 1500.0):
    """Distribute ``base + s * operator`` with the largest share s in [0, 1] that ``check`` passes (4.3).

    ``distribute(feet, wrench) -> forces``; ``check(feet, forces) -> Feasibility``.
    When even s = 0 fails, a stabilising horizontal force from the cg towards
    the support polygon centre (gain [N/m], capped) is added. Returns
    ``(forces, wrench, feasibility, scale, stabilising_force)``; the caller
    warns whenever ``scale < 1`` and refuses when the result is still
    infeasible.
    """
    base = np.asarray(base_wrench, float)
    oper = np.asarray(operator_wrench, float)

    def attempt(scale):
        wrench = base + scale * oper
        forces = distribute(feet, wrench)
        return forces, wrench, check(feet, forces), scale, np.zeros(3)
    best = attempt(1.0)
    if best[2].feasible:
        return best
    zero = attempt(0.0)
    if zero[2].feasible:
        # Feasible shares form an interval [0, s*] for a distribution linear in the wrench
        # (constraints convex in s): bisect for s*, keeping the best feasible result.
        best, lo, hi = zero, 0.0, 1.0
        for _ in range(SCALE_STEPS):
            mid = 0.5 * (lo + hi)
            trial = attempt(mid)
            if trial[2].feasible:
                best, lo = trial, mid
            else:
                hi = mid
        return best
    towards = support_centre(feet) - np.asarray(cg_xy, float)
    stab = stabilising_gain * towards
    norm = np.linalg.norm(stab)
    if norm > stabilising_max:
        stab *= stabilising_max / norm
    stab3 = np.r_[stab, 0.0]
    wrench = base + np.r_[stab3, 0, 0, 0]
    forces = distribute(feet, wrench)
    result = check(feet, forces)
    result.messages.append(f'stabilising force {stab3[0]:.0f}, {stab3[1]:.0f} N added')
    return forces, wrench, result, 0.0, stab3
