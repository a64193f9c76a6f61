"""The machine as a Foxglove 3D scene: body, legs, foot forces, support polygon, terrain, frames.

:class:`MachineView` keeps the latest of what the graph's topics say (leg
states and commands, body state, the truth pose) as plain values and turns
them into Foxglove messages: a ``foxglove.SceneUpdate`` (:meth:`scene`), the
frames the scene needs (:meth:`frames`: ``world`` -> ``base_link`` from the
truth pose, ``base_link`` -> each leg's ``leg_N_hip`` and ``leg_N_foot``)
and small JSON records the layout plots (:meth:`plots`: attitude against its
reference, altitude, each foot's estimated and ordered force and its slip
ratio F_t/F_n). The live bridge (:mod:`mecant_bringup.view`) and the bag
scene writer (:mod:`mecant_bringup.scene_bag`, ``scripts/plot_bag.py --scene``)
both use it, so a bag and a live run look the same. No rclpy.

Drawing: each leg is drawn from its reported joints by forward kinematics
(Eq. 1-3): hip, the radial link at hip height out to above the foot, the
vertical link down to the foot. Supporting legs are green, legs in the air
orange, faulted legs red. Each foot's estimated ground force is an arrow,
1 m per 5 kN; the ordered force a thin grey one. The support polygon joins
the supporting feet; the sphere below the body is the centre of gravity's
projection on the feet's mean height. The wireframe box is where the
body controller thinks the body is (the truth pose's x, y and yaw, its own
altitude, roll and pitch).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np
from foxglove.messages import (ArrowPrimitive, Color, CubePrimitive, FrameTransform, FrameTransforms, LinePrimitive,
                               LinePrimitiveLineType, Point3, Pose, Quaternion, SceneEntity, SceneUpdate,
                               SpherePrimitive, Timestamp, TriangleListPrimitive, Vector3)

from mecant_config import kinematics as K

from .analysis import roll_pitch

__all__ = ['MachineView', 'LegView', 'FORCE_SCALE', 'STATE_TOPICS', 'quaternion_rpy', 'update_from', 'view_channels']

#: the topics :func:`update_from` takes into a :class:`MachineView`
STATE_TOPICS = frozenset({'/sim/truth/odom', '/body/state'} |
                         {f'/leg_{i}/{k}' for i in range(1, 7) for k in ('state', 'command')})
FORCE_SCALE = 1.0 / 5000.0     # [m/N] arrow length per newton
LOADED = 500.0                 # [N] a foot carrying this or more counts in the slip ratio (analysis.LOADED)
GREEN, ORANGE, RED, GREY, BLUE = (0.2, 0.75, 0.3, 1.0), (1.0, 0.6, 0.1, 1.0), (0.9, 0.15, 0.1, 1.0), \
    (0.6, 0.6, 0.6, 0.8), (0.2, 0.4, 0.9, 0.35)
PATCH_COLOURS = {'soil': (0.45, 0.3, 0.15, 0.8), 'slippery': (0.6, 0.85, 1.0, 0.8), 'hole': (0.1, 0.1, 0.1, 0.8),
                 'support': (0.7, 0.7, 0.2, 0.9)}


_NUMBER = {'type': ['number', 'null']}
_FOOT = {'type': 'object', 'properties': {'normal': _NUMBER, 'normal_ordered': _NUMBER, 'tangential': _NUMBER,
                                          'slip_ratio': _NUMBER, 'supporting': {'type': 'boolean'}}}
PLOT_SCHEMAS = {
    '/view/attitude': ('mecant_view.Attitude', {'type': 'object', 'properties': {k: _NUMBER for k in (
        'roll', 'pitch', 'roll_estimate', 'pitch_estimate', 'roll_reference', 'pitch_reference', 'altitude',
        'altitude_estimate', 'altitude_reference')}}),
    '/view/feet': ('mecant_view.Feet', {'type': 'object', 'properties': {f'leg_{i}': _FOOT for i in range(1, 7)}}),
}


def view_channels(ctx) -> tuple:
    """The scene's channels on a foxglove ``Context``: (/scene, /tf, {plot topic: channel})."""
    import json

    from foxglove import Channel, Schema
    from foxglove.channels import FrameTransformsChannel, SceneUpdateChannel
    plots = {t: Channel(t, message_encoding='json', context=ctx,
                        schema=Schema(name=name, encoding='jsonschema', data=json.dumps(schema).encode()))
             for t, (name, schema) in PLOT_SCHEMAS.items()}
    return SceneUpdateChannel('/scene', context=ctx), FrameTransformsChannel('/tf', context=ctx), plots


def _ts(ns: int) -> Timestamp:
    return Timestamp(int(ns // 1_000_000_000), int(ns % 1_000_000_000))


def _colour(c) -> Color:
    return Color(r=c[0], g=c[1], b=c[2], a=c[3])


def _p(v) -> Point3:
    return Point3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _pose(position=(0.0, 0.0, 0.0), q=(0.0, 0.0, 0.0, 1.0)) -> Pose:
    return Pose(position=Vector3(x=float(position[0]), y=float(position[1]), z=float(position[2])),
                orientation=Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3])))


def quaternion_rpy(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """x, y, z, w of roll about x, then pitch about y, then yaw about z (ZYX)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def _arrow_pose(start, vector) -> Pose | None:
    """An arrow primitive points along +x of its pose: the rotation taking x onto ``vector``."""
    n = float(np.linalg.norm(vector))
    if n < 1e-9:
        return None
    d = np.asarray(vector, float) / n
    axis = np.cross([1.0, 0.0, 0.0], d)
    s, c = float(np.linalg.norm(axis)), float(d[0])
    if s < 1e-9:
        q = (0.0, 0.0, 0.0, 1.0) if c > 0 else (0.0, 0.0, 1.0, 0.0)
    else:
        half = math.atan2(s, c) / 2
        a = axis / s * math.sin(half)
        q = (a[0], a[1], a[2], math.cos(half))
    return _pose(start, q)


def _arrow(start, vector, colour, diameter) -> ArrowPrimitive | None:
    pose = _arrow_pose(start, vector)
    if pose is None:
        return None
    n = float(np.linalg.norm(vector))
    head = min(0.3 * n, 0.12)
    return ArrowPrimitive(pose=pose, shaft_length=n - head, shaft_diameter=diameter, head_length=head,
                          head_diameter=2.5 * diameter, color=_colour(colour))


@dataclass
class LegView:
    """What the scene shows of one leg (its ``leg_N/state`` and ``leg_N/command``)."""

    joints: np.ndarray = field(default_factory=lambda: np.full(3, np.nan))
    foot: np.ndarray = field(default_factory=lambda: np.full(3, np.nan))     # body frame [m]
    force: np.ndarray = field(default_factory=lambda: np.zeros(3))           # estimated ground force, body frame [N]
    ordered: np.ndarray = field(default_factory=lambda: np.zeros(3))         # the body's force order [N]
    contact: bool = False
    fault: int = 0


class MachineView:
    """The latest state of the machine, as Foxglove scene, frames and plot records."""

    def __init__(self, p: dict, terrain=None):
        self.p = p
        self.geo = K.LegGeometry.from_params(p)
        self.hips = np.asarray(p['machine.hip_positions'], float).reshape(6, 3)
        self.cg = np.asarray(p['machine.cg_offset'], float)
        self.size = np.asarray(p['machine.body_size'], float)
        self.terrain = terrain
        self.legs = {i: LegView() for i in range(1, 7)}
        self.support: list[int] = []
        self.mode = 0
        self.altitude = math.nan              # the body controller's estimate [m]
        self.altitude_ref = math.nan
        self.roll = self.pitch = math.nan     # the body controller's estimate [rad]
        self.position = np.zeros(3)           # truth, world [m]
        self.orientation = np.array([0.0, 0.0, 0.0, 1.0])
        self.heard_truth = False

    # -- updates from messages (plain values) -------------------------------------------------
    def leg_state(self, i: int, joints, foot, force, contact: bool, fault: int) -> None:
        v = self.legs[i]
        v.joints, v.foot, v.force = (np.asarray(a, float) for a in (joints, foot, force))
        v.contact, v.fault = bool(contact), int(fault)

    def leg_command(self, i: int, force) -> None:
        self.legs[i].ordered = np.asarray(force, float)

    def body_state(self, mode: int, support, altitude: float, altitude_ref: float, roll: float, pitch: float):
        self.mode, self.support = int(mode), [int(i) for i in support]
        self.altitude, self.altitude_ref, self.roll, self.pitch = altitude, altitude_ref, roll, pitch

    def truth(self, position, orientation) -> None:
        self.position, self.orientation = np.asarray(position, float), np.asarray(orientation, float)
        self.heard_truth = True

    # -- derived --------------------------------------------------------------------------------
    def _truth_rpy(self) -> tuple[float, float, float]:
        x, y, z, w = self.orientation
        roll, pitch = roll_pitch(SimpleNamespace(x=x, y=y, z=z, w=w))
        return roll, pitch, math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))

    def leg_points(self, i: int) -> np.ndarray | None:
        """Hip, the end of the radial link (above the foot, at hip height) and the foot, body frame,
        from the leg's joints (Eq. 1-3)."""
        j = self.legs[i].joints
        if not np.all(np.isfinite(j)):
            return None
        foot = self.hips[i - 1] + K.forward(j, self.geo)
        knee = np.array([foot[0], foot[1], self.hips[i - 1][2]])
        return np.array([self.hips[i - 1], knee, foot])

    def colour(self, i: int) -> tuple:
        """Leg ``i``'s colour: red on a fault, green supporting, orange in the air."""
        return RED if self.legs[i].fault else GREEN if i in self.support else ORANGE

    def support_loop(self) -> np.ndarray:
        """The supporting feet (body frame) in order around their centre: the support polygon
        (empty below three feet)."""
        f = np.array([self.legs[i].foot for i in self.support if np.all(np.isfinite(self.legs[i].foot))])
        if len(f) < 3:
            return np.zeros((0, 3))
        c = f[:, :2].mean(axis=0)
        return f[np.argsort(np.arctan2(f[:, 1] - c[1], f[:, 0] - c[0]))]

    def slip(self, i: int) -> float:
        """|F_t| / F_n of the leg's estimated ground force (NaN below ``LOADED``)."""
        f = self.legs[i].force
        return float(np.hypot(f[0], f[1]) / f[2]) if f[2] >= LOADED else math.nan

    # -- Foxglove messages ----------------------------------------------------------------------
    def scene(self, now_ns: int, terrain: bool = False) -> SceneUpdate:
        """The machine's entities (and the terrain's, with ``terrain``) stamped ``now_ns``."""
        ts = _ts(now_ns)
        ents = [self._body(ts), self._legs(ts), self._forces(ts), self._support(ts)]
        if self.heard_truth and math.isfinite(self.altitude):
            ents.append(self._estimate(ts))
        if terrain and self.terrain is not None:
            ents.append(self._terrain(ts))
        return SceneUpdate(entities=ents)

    def _body(self, ts) -> SceneEntity:
        return SceneEntity(timestamp=ts, frame_id='base_link', id='body', frame_locked=True,
                           cubes=[CubePrimitive(pose=_pose(), size=Vector3(x=self.size[0], y=self.size[1],
                                                                           z=self.size[2]),
                                                color=_colour((0.35, 0.35, 0.4, 0.6)))])

    def _legs(self, ts) -> SceneEntity:
        lines = []
        for i in range(1, 7):
            pts = self.leg_points(i)
            if pts is not None:
                lines.append(LinePrimitive(type=LinePrimitiveLineType.LineStrip, pose=_pose(), thickness=0.05,
                                           points=[_p(q) for q in pts], color=_colour(self.colour(i))))
        return SceneEntity(timestamp=ts, frame_id='base_link', id='legs', frame_locked=True, lines=lines)

    def _forces(self, ts) -> SceneEntity:
        arrows = []
        for i in range(1, 7):
            v = self.legs[i]
            if not np.all(np.isfinite(v.foot)):
                continue
            for f, colour, d in ((v.force, BLUE[:3] + (1.0,), 0.03), (v.ordered, GREY, 0.015)):
                a = _arrow(v.foot, np.asarray(f) * FORCE_SCALE, colour, d) if np.linalg.norm(f) > 50.0 else None
                if a is not None:
                    arrows.append(a)
        return SceneEntity(timestamp=ts, frame_id='base_link', id='foot_forces', frame_locked=True, arrows=arrows)

    def _support(self, ts) -> SceneEntity:
        f = self.support_loop()
        lines, spheres = [], []
        if len(f):
            lines.append(LinePrimitive(type=LinePrimitiveLineType.LineLoop, pose=_pose(), thickness=0.03,
                                       points=[_p(q) for q in f], color=_colour(GREEN)))
            spheres.append(SpherePrimitive(pose=_pose((self.cg[0], self.cg[1], float(f[:, 2].mean()))),
                                           size=Vector3(x=0.08, y=0.08, z=0.08), color=_colour(RED)))
        return SceneEntity(timestamp=ts, frame_id='base_link', id='support', frame_locked=True, lines=lines,
                           spheres=spheres)

    def _estimate(self, ts) -> SceneEntity:
        _, _, yaw = self._truth_rpy()
        pose = _pose((self.position[0], self.position[1], self.altitude), quaternion_rpy(self.roll, self.pitch, yaw))
        half = self.size / 2
        corners = np.array([[sx * half[0], sy * half[1], sz * half[2]] for sx in (-1, 1) for sy in (-1, 1)
                            for sz in (-1, 1)])
        edges = [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)]
        return SceneEntity(timestamp=ts, frame_id='world', id='estimate', lines=[LinePrimitive(
            type=LinePrimitiveLineType.LineList, pose=pose, thickness=0.02,
            points=[_p(corners[k]) for e in edges for k in e], color=_colour((1.0, 1.0, 1.0, 0.8)))])

    def _terrain(self, ts) -> SceneEntity:
        t = self.terrain
        cubes = []
        for patch in t.patches:
            if patch.kind == 'support' and patch.released:
                continue
            top = patch.height if patch.kind == 'support' else -patch.depth if patch.kind == 'hole' else 0.0
            cubes.append(CubePrimitive(pose=_pose((patch.centre[0], patch.centre[1], top - 0.005)),
                                       size=Vector3(x=patch.size[0], y=patch.size[1], z=0.01),
                                       color=_colour(PATCH_COLOURS.get(patch.kind, GREY))))
        triangles = []
        if t.grid is not None:
            g, (x0, y0), h = t.grid, t.grid_origin, t.grid_step
            pts = []
            for r in range(g.shape[0] - 1):
                for c in range(g.shape[1] - 1):
                    a, b = (x0 + c * h, y0 + r * h, g[r, c]), (x0 + (c + 1) * h, y0 + r * h, g[r, c + 1])
                    cc, d = (x0 + (c + 1) * h, y0 + (r + 1) * h, g[r + 1, c + 1]), (x0 + c * h, y0 + (r + 1) * h,
                                                                                    g[r + 1, c])
                    pts += [a, b, cc, a, cc, d]
            triangles.append(TriangleListPrimitive(pose=_pose(), points=[_p(q) for q in pts],
                                                   color=_colour((0.45, 0.5, 0.4, 1.0))))
        else:
            cubes.append(CubePrimitive(pose=_pose((0.0, 0.0, -0.02)), size=Vector3(x=20.0, y=20.0, z=0.02),
                                       color=_colour((0.45, 0.5, 0.4, 1.0))))
        return SceneEntity(timestamp=ts, frame_id='world', id='terrain', cubes=cubes, triangles=triangles)

    def frames(self, now_ns: int) -> FrameTransforms:
        """world -> base_link (truth), base_link -> leg_N_hip and leg_N_foot."""
        ts = _ts(now_ns)
        out = [FrameTransform(timestamp=ts, parent_frame_id='world', child_frame_id='base_link',
                              translation=Vector3(x=self.position[0], y=self.position[1], z=self.position[2]),
                              rotation=Quaternion(x=self.orientation[0], y=self.orientation[1],
                                                  z=self.orientation[2], w=self.orientation[3]))]
        for i in range(1, 7):
            for name, where in ((f'leg_{i}_hip', self.hips[i - 1]), (f'leg_{i}_foot', self.legs[i].foot)):
                if np.all(np.isfinite(where)):
                    out.append(FrameTransform(timestamp=ts, parent_frame_id='base_link', child_frame_id=name,
                                              translation=Vector3(x=where[0], y=where[1], z=where[2]),
                                              rotation=Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)))
        return FrameTransforms(transforms=out)

    def plots(self) -> dict[str, dict]:
        """JSON records for the layout's plots: ``/view/attitude`` and ``/view/feet``."""
        roll, pitch, _ = self._truth_rpy()
        deg = math.degrees
        attitude = {'roll': deg(roll), 'pitch': deg(pitch), 'roll_estimate': deg(self.roll),
                    'pitch_estimate': deg(self.pitch), 'roll_reference': 0.0, 'pitch_reference': 0.0,
                    'altitude': float(self.position[2]), 'altitude_estimate': self.altitude,
                    'altitude_reference': self.altitude_ref}
        feet = {f'leg_{i}': {'normal': float(v.force[2]), 'normal_ordered': float(v.ordered[2]),
                             'tangential': float(np.hypot(v.force[0], v.force[1])), 'slip_ratio': self.slip(i),
                             'supporting': i in self.support} for i, v in self.legs.items()}
        clean = lambda d: {k: (clean(v) if isinstance(v, dict) else (None if isinstance(v, float)   # noqa: E731
                                                                      and not math.isfinite(v) else v))
                           for k, v in d.items()}
        return {'/view/attitude': clean(attitude), '/view/feet': clean(feet)}


def update_from(view: MachineView, topic: str, m) -> None:
    """One message of the scene's topics into ``view`` (the live bridge and the bag writer alike)."""
    if topic == '/sim/truth/odom':
        q, pos = m.pose.pose.orientation, m.pose.pose.position
        view.truth((pos.x, pos.y, pos.z), (q.x, q.y, q.z, q.w))
    elif topic == '/body/state':
        view.body_state(m.mode, m.support_legs, m.altitude, m.altitude_reference, m.roll, m.pitch)
    elif topic.endswith('/state'):
        f, p = m.foot_force, m.foot_position
        view.leg_state(int(m.leg_id), m.joint_position, (p.x, p.y, p.z), (f.x, f.y, f.z), m.contact, m.fault)
    elif topic.endswith('/command'):
        view.leg_command(int(topic.split('/')[1].split('_')[1]), (m.force.x, m.force.y, m.force.z))
