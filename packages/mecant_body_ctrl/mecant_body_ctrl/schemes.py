"""The control schemes' foot places: full force control, decomposed (6.2) and the position baseline.

Full force control commands forces alone. The decomposed scheme holds each
supporting foot's horizontal place with the leg's horizontal actuators while
its vertical one is force-controlled; the position baseline holds every foot
at its place and the altitude reference below the body, as the machine stood
before force control. :class:`FootPlaces` keeps those places (and the measured
horizontal thrusts the decomposed distribution uses); :func:`leg_commands`
turns a cycle's output into each leg's command. No rclpy.
"""
from __future__ import annotations

import numpy as np

from mecant_leg_ctrl.leg import MODE_DECOMPOSED, MODE_POSITION, MODE_SUPPORT, MODE_SWING

from . import reference as R

__all__ = ['FootPlaces', 'leg_commands']


class FootPlaces:
    """Each supporting foot's place (path frame) and filtered horizontal thrust; :meth:`update` once per cycle."""

    def __init__(self, p: dict):
        self.p = p
        self._anchors: dict[int, np.ndarray] = {}       # leg -> foot place, path frame (6.2)
        self.to_body = np.eye(3)                         # this cycle's path -> body rotation
        self._feet_z: dict[int, float] = {}
        self._thrust: dict[int, np.ndarray] = {}

    def update(self, legs: dict, support: list[int], dt: float, *, roll: float, pitch: float, leg_mode: str,
               force_held: set[int], body_motion: tuple[np.ndarray, float] | None) -> None:
        """Decomposed mode (6.2): each supporting foot keeps the horizontal place where it joined.

        The places are kept in the path frame (level, 4.1.3), so a body that
        rolls or pitches over its feet does not drag them along with it. With
        ``body_motion`` (the velocity and yaw rate references of motion and walk
        modes) they move against it, so the body sways, turns and walks over its feet. In
        decomposed mode they also yield to the legs' internal thrusts
        (``body_control.decomposed_admittance``).
        """
        a = self.p['body_control.thrust_filter']      # measured and filtered horizontal thrusts (6.2)
        self._thrust = {i: self._thrust.get(i, legs[i].force[:2]) * (1 - a) + a * legs[i].force[:2] for i in support}
        self.to_body = R.path_to_body(roll, pitch)
        self._feet_z = {i: float(legs[i].foot[2]) for i in support}
        following = force_held if leg_mode == 'decomposed' else set()   # joins where its foot comes to rest
        self._anchors = {i: self.to_body.T @ legs[i].foot if i in following or i not in self._anchors
                         else self._anchors[i] for i in support}
        if body_motion is not None:      # motion and walk modes: the body moves over its feet
            velocity, yaw_rate = body_motion
            c, s_ = np.cos(-yaw_rate * dt), np.sin(-yaw_rate * dt)
            for a in self._anchors.values():
                a[:2] = np.array([[c, -s_], [s_, c]]) @ a[:2] - velocity[:2] * dt
        gain = self.p['body_control.decomposed_admittance']
        if leg_mode == 'decomposed' and gain > 0.0 and len(support) >= 2:
            # Feet on the ground cannot follow position targets that disagree: the loops then
            # push against each other. Each place yields to its thrust beyond its share of the
            # total, the share in proportion to the leg's vertical force (horizontal forces
            # parallel to the resultant, 4.3.1): the legs push the body, not one another, and
            # a lightly loaded foot is not asked to push as hard as a heavily loaded one.
            thrust = {i: (self.to_body.T @ np.r_[self._thrust[i], 0.0])[:2] for i in support}
            total = np.sum(list(thrust.values()), axis=0)
            load = {i: max(float(legs[i].force[2]), 0.0) for i in support}
            weight = sum(load.values())
            for i in support:
                share = load[i] / weight if weight > 0.0 else 1.0 / len(support)
                self._anchors[i][:2] += gain * (thrust[i] - share * total) * dt

    def thrusts(self, legs: list[int]) -> np.ndarray:
        """Filtered measured horizontal foot forces of ``legs`` (N, 2), body frame."""
        return np.array([self._thrust.get(i, np.zeros(2)) for i in legs]).reshape(len(legs), 2)

    def targets(self, leg_mode: str, altitude_ref: float, force_held: set[int]) -> dict[int, np.ndarray]:
        """Support-leg position targets in the body frame: decomposed (6.2) and the position baseline.

        Decomposed: the anchor's place at the foot's present height (only the
        horizontal actuators follow it). A leg in its loading ramp (4.4) has
        none: it is force-controlled with no horizontal force, and its anchor
        follows the foot until the ramp ends, and for a whole ramp time after
        the landing even when the touch-down force let the ramp end sooner
        (``force_held``; graph walk_soft seeds 0-7: 0.21-0.35 -> 0.18-0.29).
        Held at the place where it joined, its position loops braced a foot
        still moving from the swing against soil that did not yet carry it
        (max F_t/F_n, 60 s graph runs: walk_soft seeds 0-7 median 0.365 ->
        0.34, walk_hole seeds 0-3 median 0.62 -> 0.31; offline walk_soft
        seeds 0-3 mean 0.38 -> 0.33). The baseline holds every foot at the
        altitude reference below the body, as the machine stood before force
        control: no force feedback at all.
        """
        out = {}
        for i, a in self._anchors.items():
            if leg_mode == 'decomposed' and i in force_held:
                continue
            target = self.to_body @ a
            target[2] = -altitude_ref if leg_mode == 'position' else self._feet_z[i]
            out[i] = target
        return out


def leg_commands(out, leg_mode: str, search_force: float) -> dict[int, tuple[int, np.ndarray, np.ndarray, np.ndarray]]:
    """What to send each leg: {leg: (LegCommand mode, force, position, velocity)}, body frame.

    Supporting legs follow their force (``support``), their vertical force
    and horizontal position (``decomposed``, 6.2; while being loaded, their
    vertical force with no horizontal force: :meth:`FootPlaces.targets`)
    or their position alone (``position``, the baseline); legs in the air follow their swing target
    (``MODE_SWING``: position control that sheds thrust as the foot touches down);
    legs searching for the ground go down under ``search_force``. Force-controlled
    supporting legs get the foot velocity the body's altitude target asks
    (``out.foot_velocity``), their valves' speed feedforward; the others none.
    """
    zero = np.zeros(3)
    cmds = {}
    for i, f in out.forces.items():
        f = np.asarray(f, float)
        v = np.asarray(out.foot_velocity.get(i, zero), float)
        if leg_mode == 'decomposed' and i in out.positions:
            cmds[i] = (MODE_DECOMPOSED, f, out.positions[i], v)
        elif leg_mode == 'position' and i in out.positions:
            cmds[i] = (MODE_POSITION, f, out.positions[i], zero)
        elif leg_mode == 'decomposed':
            cmds[i] = (MODE_SUPPORT, np.array([0.0, 0.0, f[2]]), zero, v)
        else:
            cmds[i] = (MODE_SUPPORT, f, zero, v)
    for i, target in out.swing.items():
        cmds[i] = (MODE_SWING, zero, np.asarray(target, float), zero)
    for i in out.search:
        cmds[i] = (MODE_SUPPORT, np.array([0.0, 0.0, search_force]), zero, zero)
    return cmds
