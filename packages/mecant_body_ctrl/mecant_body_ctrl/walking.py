"""Walking (6.1) and motion over fixed feet: which legs step, where their feet go, how fast the body may go.

The gait (:mod:`mecant_body_ctrl.gait`) chooses the legs in the air and
their foot trajectories; this module runs it in walk mode and scales the
body's velocity references so that the body waits for its legs: in walk mode
when a supporting foot nears its reach before it can step, in motion mode
(no stepping) when a supporting foot nears the edge of its working volume.
No rclpy.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np

from . import feasibility as FZ
from . import gait as G
from .support import Support

__all__ = ['Walking', 'REACH', 'SHIFT_SPEED']

SHIFT_SPEED = 0.05    # [m/s] a body waiting for a leg that cannot step moves over the other legs this fast
REACH = 1.5          # a supporting foot may go this many CWV radii from its centre before the body waits


class Walking:
    """The gait and the velocity scale of walk and motion modes; call :meth:`plan` (walk) or
    :meth:`reach` (motion) once per body cycle, before the cycle uses :attr:`scale`."""

    def __init__(self, p: dict, centres, hips, cg):
        self.p, self.hips, self.cg = p, np.asarray(hips, float), np.asarray(cg, float)
        self.gait = G.Gait(G.GaitParams.from_params(p), np.asarray(centres, float), self.hips)
        self.targets: dict[int, np.ndarray] = {}   # legs in the air -> foot targets (body frame)
        self.scale = 1.0                           # the velocity references' scale: the body waits for its legs
        self.shift = np.zeros(2)                   # [m/s] moves a waiting body over the legs that carry it next
        self.note = ''                             # why the body is slowed (motion mode)

    def set_gait(self, kind: str) -> None:
        self.gait = G.Gait(G.GaitParams(**{**self.gait.p.__dict__, 'kind': kind}), self.gait.centres, self.hips)

    def reset(self) -> None:
        """Out of walk mode: legs in the air come down and support."""
        self.gait.reset()
        self.targets = {}

    def plan(self, t: float, fresh: dict, op, *, support: Support, held: bool, altitude_ref: float,
             can_lift: Callable[[dict, list[int]], bool], body_motion: tuple[np.ndarray, float]) -> None:
        """Walk mode: the gait chooses the legs in the air (6.1) and their foot targets.

        Steps are planned for the operator's velocity references (dead-man
        held), not for the body's present speed, which waits for the legs.
        """
        velocity = np.asarray(op.velocity, float) if op.deadman else np.zeros(3)
        yaw_rate = float(op.rate[2]) if op.deadman else 0.0
        moving = bool(np.linalg.norm(velocity[:2]) > 1e-3 or abs(yaw_rate) > 1e-3)
        if held:            # the last cycle could not carry the body: feet down, no new step
            ground = [leg.foot[2] for i, leg in fresh.items() if i not in self.gait.swings and leg.contact]
            self.gait.land_now(t, float(np.mean(ground)) if ground else -altitude_ref)
            moving = False
        targets = self.gait.update(t, {i: leg.foot for i, leg in fresh.items()},
                                   {i: leg.contact for i, leg in fresh.items()}, velocity=velocity, yaw_rate=yaw_rate,
                                   moving=moving, can_lift=lambda lift: can_lift(fresh, lift),
                                   unload_time=self.p['body_control.support_ramp_time'], carrying=support.before,
                                   body_motion=body_motion)
        support.lifted = {i: None for i in targets}
        self.targets = targets
        # The body waits for its legs: the CWV is where the gait wants a foot, the reach (taken as
        # REACH times the CWV radius) is where it must stop. With a supporting foot closer (in time)
        # to that limit than half a step takes, the velocity references shrink with its duty time.
        step = self.p['gait.swing_time'] + 2.0 * self.p['body_control.support_ramp_time']
        limit = REACH * self.p['gait.cwv_radius']
        duty = [G.duty_time(fresh[i].foot[:2], self.gait.centres[i - 1][:2],
                            G.foot_velocity(fresh[i].foot, velocity, yaw_rate), limit)
                for i in self.gait.duty if i not in targets]
        self.scale = float(np.clip(min(duty) / (0.5 * step), 0.0, 1.0)) if duty else 1.0
        self.shift = self.shift_over_support(fresh, moving and not targets and self.scale == 0.0)
        self.note = ''

    def reach(self, fresh: dict, op) -> None:
        """Motion mode moves the body over fixed feet: its velocity references shrink as a
        supporting foot nears the edge of its CWV (``gait.cwv_radius`` about its nominal place),
        so the body comes to rest before a leg runs out of reach. The slowing starts
        ``body_control.workspace_horizon`` [s] before the edge (speed <= distance / horizon: the
        body approaches the edge exponentially and never crosses it); motion back inwards is free.
        """
        velocity = np.asarray(op.velocity, float) if op.deadman else np.zeros(3)
        yaw_rate = float(op.rate[2]) if op.deadman else 0.0
        left = [(G.duty_time(leg.foot[:2], self.gait.centres[i - 1][:2], G.foot_velocity(leg.foot, velocity, yaw_rate),
                             self.p['gait.cwv_radius']), i)
                for i, leg in fresh.items() if leg.contact and (np.any(velocity[:2]) or yaw_rate)]
        time_left, leg = min(left, default=(math.inf, 0))     # a body not asked to move is not slowed
        self.scale = float(np.clip(time_left / self.p['body_control.workspace_horizon'], 0.0, 1.0))
        self.note = (f'motion slowed to {self.scale:.2f}: leg {leg} {time_left:.2f} s from the edge of '
                     f'its working volume' if self.scale < 1.0 else '')

    def shift_over_support(self, legs: dict, stuck: bool) -> np.ndarray:
        """Velocity [m/s] that moves a waiting body over the legs that must carry it next.

        The body waits for a foot at its reach, and that leg cannot step: the
        others would leave the centre of gravity too close to the edge of
        their polygon. The body is moved towards the centre of that polygon
        until the step is possible (4.3: the body moved "to a position, where
        force references are feasible").
        """
        if not stuck or not self.gait.duty:
            return np.zeros(2)
        urgent = min(self.gait.duty, key=self.gait.duty.get)
        stay = [leg.foot for i, leg in legs.items() if i != urgent and leg.contact]
        if len(stay) < 3:
            return np.zeros(2)
        away = FZ.support_centre(np.array(stay)) - self.cg[:2]
        dist = float(np.linalg.norm(away))
        return SHIFT_SPEED * away / dist * min(1.0, dist / 0.05) if dist > 1e-6 else np.zeros(2)

    def swing_targets(self, legs: dict, support: list[int], lifted: dict) -> dict[int, np.ndarray]:
        """Lifted legs off the support: on the gait's trajectory, else ``lift_height`` above where they left."""
        out = {}
        for i, target in lifted.items():
            if i in support or i not in legs:
                continue
            if i in self.targets:
                target = self.targets[i]
            elif target is None:
                target = lifted[i] = legs[i].foot + np.array([0.0, 0.0, self.p['body_control.lift_height']])
            out[i] = target.copy()
        return out
