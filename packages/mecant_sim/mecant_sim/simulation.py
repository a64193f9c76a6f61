"""The simulated MECANT I: PyBullet body and legs, hydraulics, terrain and sensors (no ROS).

:class:`Simulation` owns one ``BulletClient`` (never the global ``p.connect``),
so several run side by side in one process. Each physics step (1 ms):

1. read the 18 joints (foot-space coordinates of App. A: hip yaw alpha,
   radial distance p_r, foot height p_z) and map them to piston units
   (s_r = (p_r - R_0) / K_r, s_v = (p_z - H_0) / K_v);
2. step the hydraulic model (:mod:`mecant_sim.hydraulics`) with the valve
   voltages the DA converters hold; the leg springs give the actuator forces,
   applied as joint efforts through the magnification (F_joint = F / K);
3. compute each foot's ground force from :mod:`mecant_sim.terrain` (soil,
   supports, holes, slip) and apply it to the foot link;
4. step PyBullet (testing the body box against the ground only while it is
   near: far apart the test finds nothing and costs half of a step).

Sensors (:meth:`sensors`, 100 Hz) give what the leg computers and the
inclinometer gave: piston positions and speeds, chamber and supply pressures
with pump ripple, a damped inclinometer that feels body acceleration and a
rate gyro, all with noise from one seeded generator. :meth:`truth` gives the
evaluation-only values (pose, twist, foot forces, sinkage).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import pybullet
from pybullet_utils import bullet_client

from mecant_config import kinematics as K

from .hydraulics import ActuatorParams, HydraulicModel, quantize
from .scenario import Scenario, load_scenario
from .terrain import SINKAGE, feet_forces

__all__ = ['Simulation', 'LegSample', 'ImuSample', 'Truth', 'quaternion_from_roll_pitch']

LINK_MASS_SHARE = (0.5, 0.33, 0.17)   # leg mass on the yaw, radial and vertical links. est.
BELLY_TEST_MARGIN = 0.15              # [m] the box is tested against the ground within this of its top,
BELLY_TEST_EVERY = 10                 # looked at every 10 physics steps (10 ms: the body falls < 0.15 m in it)


@dataclass(frozen=True)
class LegSample:
    position: np.ndarray
    velocity: np.ndarray
    pressure_a: np.ndarray
    pressure_b: np.ndarray
    supply: float


@dataclass(frozen=True)
class ImuSample:
    roll: float            # inclinometer [rad] (damped, sees acceleration)
    pitch: float
    rate: np.ndarray       # rate gyro, body frame [rad/s]
    specific_force: np.ndarray   # accelerometer, body frame [m/s^2]


@dataclass(frozen=True)
class Truth:
    position: np.ndarray       # body origin, world [m]
    orientation: np.ndarray    # quaternion x y z w
    velocity: np.ndarray       # world [m/s]
    angular_velocity: np.ndarray   # world [rad/s]
    foot_force: np.ndarray     # (6, 3) ground on foot, body frame [N]
    foot_position: np.ndarray  # (6, 3) world [m]
    sinkage: np.ndarray        # (6,) depth below the undisturbed surface [m]
    roll: float
    pitch: float
    altitude: float            # body origin above the floor z = 0 [m]


def quaternion_from_roll_pitch(roll: float, pitch: float) -> tuple[float, float, float, float]:
    """x, y, z, w of the orientation with ``roll`` and ``pitch`` [rad] and yaw 0 (the IMU message's)."""
    cr, sr, cp, sp = math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2), math.sin(pitch / 2)
    return sr * cp, cr * sp, -sr * sp, cr * cp


def _rot(q) -> np.ndarray:
    return np.array(pybullet.getMatrixFromQuaternion(q)).reshape(3, 3)


class Simulation:
    """One simulated machine on one scenario; call :meth:`step` at ``dt``."""

    def __init__(self, p: dict, scenario: Scenario | str = 'flat', seed: int = 0, gui: bool = False):
        self.p = p
        self.dt = p['sim.physics_period']
        self.dt_ns = int(round(self.dt * 1e9))
        self.gui = gui
        self.bc = bullet_client.BulletClient(connection_mode=pybullet.GUI if gui else pybullet.DIRECT)
        self.geo = K.LegGeometry.from_params(p)
        self.hips = np.asarray(p['machine.hip_positions'], float).reshape(6, 3)
        self.nominal = np.asarray(p['machine.nominal_feet'], float).reshape(6, 3)
        self.centres = np.array([math.atan2(*(f - h)[1::-1]) for f, h in zip(self.nominal, self.hips)])
        self.reset(scenario, seed)

    # -- set-up ---------------------------------------------------------------
    def reset(self, scenario: Scenario | str | None = None, seed: int | None = None):
        """Rebuild the world for ``scenario`` (default: the current one) with noise ``seed``."""
        if scenario is not None:
            self.scenario = load_scenario(scenario) if isinstance(scenario, str) else scenario
        if seed is not None:
            self.seed = seed
        s = self.scenario
        self.rng = np.random.default_rng(self.seed)
        self.noise = {k: s.noise.get(k, self.p[f'sim.noise_{k}']) for k in (
            'position', 'velocity', 'pressure', 'ripple', 'ripple_frequency', 'gyro', 'inclinometer', 'accelerometer')}
        self.accel_rng = np.random.default_rng([self.seed, 1])   # its own stream: the others' draws stay as they were
        self.ripple_phase = self.rng.uniform(0, 2 * np.pi, 37)
        self.terrain = s.terrain
        self.t = 0.0
        self.steps = 0                         # physics steps since the reset: t_ns = steps x dt
        self.contact_state = np.zeros((6, 9))   # the six feet's FootContact.state rows
        self.foot_force = np.zeros((6, 3))
        self.pushes: list[tuple[np.ndarray, np.ndarray, float]] = []   # (force, offset, until)
        self.voltage = np.zeros(18)            # what the DA converters hold (quantised)
        self.stamp = np.full(18, -np.inf)      # when each was written
        self._oldest = -np.inf                 # the oldest of them
        self.pending: list[tuple[float, int, np.ndarray]] = []   # (due, leg index, voltages) delayed writes
        self.incl = None
        self._build()

    def _build(self):
        bc, p, s = self.bc, self.p, self.scenario
        bc.resetSimulation()
        bc.setGravity(0, 0, -self.p['machine.gravity'])
        bc.setTimeStep(self.dt)
        bc.setPhysicsEngineParameter(numSolverIterations=20, deterministicOverlappingPairs=1)
        self._build_ground()
        legs_mass = 6 * p['leg.mass']
        size = np.asarray(p['machine.body_size'], float)
        belly = p['machine.belly_altitude']
        box_z = -belly + size[2] / 2                 # belly at -belly_altitude in the body frame
        col = bc.createCollisionShape(pybullet.GEOM_BOX, halfExtents=(size / 2).tolist(),
                                      collisionFramePosition=[0, 0, box_z])
        vis = bc.createVisualShape(pybullet.GEOM_BOX, halfExtents=(size / 2).tolist(),
                                   visualFramePosition=[0, 0, box_z], rgbaColor=[0.8, 0.6, 0.2, 1])
        masses, cols, viss, pos, parents, types, axes = [], [], [], [], [], [], []
        foot_vis = bc.createVisualShape(pybullet.GEOM_SPHERE, radius=p['leg.foot_radius'], rgbaColor=[.2, .2, .2, 1],
                                        visualFramePosition=[0, 0, p['leg.foot_radius']])
        for i in range(6):
            base = len(masses)
            for k, (share, joint, axis, offset) in enumerate((
                    (LINK_MASS_SHARE[0], pybullet.JOINT_REVOLUTE, [0, 0, 1], self.hips[i].tolist()),
                    (LINK_MASS_SHARE[1], pybullet.JOINT_PRISMATIC, [1, 0, 0], [0, 0, 0]),
                    (LINK_MASS_SHARE[2], pybullet.JOINT_PRISMATIC, [0, 0, 1], [0, 0, 0]))):
                masses.append(share * p['leg.mass'])
                cols.append(-1)
                viss.append(foot_vis if k == 2 else -1)
                pos.append(offset)
                parents.append(0 if k == 0 else base + k)   # parent index is 1-based (0 = base)
                types.append(joint)
                axes.append(axis)
        start = [s.position[0], s.position[1], s.altitude if s.stance == 'standing' else belly + 0.01]
        orient = bc.getQuaternionFromEuler([0, 0, s.yaw])
        n = len(masses)
        self.body = bc.createMultiBody(
            baseMass=p['machine.mass'] - legs_mass, baseCollisionShapeIndex=col, baseVisualShapeIndex=vis,
            basePosition=start, baseOrientation=orient, linkMasses=masses, linkCollisionShapeIndices=cols,
            linkVisualShapeIndices=viss, linkPositions=pos, linkOrientations=[[0, 0, 0, 1]] * n,
            linkInertialFramePositions=[[0, 0, 0]] * n, linkInertialFrameOrientations=[[0, 0, 0, 1]] * n,
            linkParentIndices=parents, linkJointTypes=types, linkJointAxis=axes)
        bc.changeDynamics(self.body, -1, localInertiaDiagonal=p['machine.inertia'], linearDamping=0.0,
                          angularDamping=0.0, lateralFriction=0.6)
        for j in range(n):
            m = masses[j]
            bc.changeDynamics(self.body, j, localInertiaDiagonal=[m * 0.05] * 3, linearDamping=0.0,
                              angularDamping=0.0, jointDamping=0.0)
        self.joints = list(range(n))
        g = self.geo
        self._to_piston = np.array([[3 * i + 1, 3 * i + 2, 3 * i] for i in range(6)]).ravel()
        self._to_joint = np.argsort(self._to_piston)
        self._offset = np.tile([g.r0, g.h0, 0.0], 6)
        self._inv_scale = np.tile([1.0 / g.k_r, 1.0 / g.k_v, 1.0], 6)
        self.feet = [3 * i + 2 for i in range(6)]
        bc.setJointMotorControlArray(self.body, self.joints, pybullet.VELOCITY_CONTROL, forces=[0.0] * n)
        self.hydraulics = HydraulicModel(ActuatorParams.from_params(p, centres=np.repeat(self.centres, 3)))
        self._place_legs(start[2])
        self._build_sledge(start)
        self._debug = {}
        self._bind_step_calls()
        t = self.terrain
        self._ground = t.arrays()
        top = max([0.0 if t.grid is None else float(t.grid.max())]
                  + [patch.height for patch in t.patches if patch.kind == 'support'])
        self._belly_top = top + BELLY_TEST_MARGIN
        self._belly_tested = True
        half = size / 2
        self._box = (box_z, half[0], half[1], half[2])

    def _bind_step_calls(self):
        """The PyBullet calls of a physics step, bound to this client once (``BulletClient`` builds a
        partial at every attribute access)."""
        bind = lambda fn, *args, **kw: functools.partial(fn, *args, physicsClientId=self.bc._client, **kw)  # noqa: E731
        self._joint_states = bind(pybullet.getJointStates, self.body, self.joints)
        self._efforts = bind(pybullet.setJointMotorControlArray, self.body, self.joints, pybullet.TORQUE_CONTROL)
        self._foot_states = bind(pybullet.getLinkStates, self.body, self.feet, computeLinkVelocity=1)
        self._base_pose = bind(pybullet.getBasePositionAndOrientation, self.body)
        self._push = bind(pybullet.applyExternalForce, self.body)
        self._step_physics = bind(pybullet.stepSimulation)

    def _test_belly(self):
        """Let PyBullet test the body box against the ground only while its lowest corner is within
        ``BELLY_TEST_MARGIN`` of the highest ground (far apart the test finds nothing; the box cannot
        cover the margin in ``BELLY_TEST_EVERY`` steps unless falling faster than 15 m/s)."""
        (_, _, z), (qx, qy, qz, qw) = self._base_pose()
        zc, hx, hy, hz = self._box
        r20, r21, r22 = 2.0 * (qx * qz - qw * qy), 2.0 * (qy * qz + qw * qx), 1.0 - 2.0 * (qx * qx + qy * qy)
        lowest = z + r22 * zc - (abs(r20) * hx + abs(r21) * hy + abs(r22) * hz)
        near = lowest < self._belly_top
        if near != self._belly_tested:
            self.bc.setCollisionFilterPair(self.body, self.ground, -1, -1, int(near))
            self._belly_tested = near

    def _build_ground(self):
        bc, t = self.bc, self.terrain
        if t.grid is None:
            shape = bc.createCollisionShape(pybullet.GEOM_PLANE)
            self.ground = bc.createMultiBody(0, shape)
        else:
            rows, cols = t.grid.shape
            shape = bc.createCollisionShape(
                pybullet.GEOM_HEIGHTFIELD, meshScale=[t.grid_step, t.grid_step, 1.0],
                heightfieldData=t.grid.ravel().tolist(), numHeightfieldRows=cols, numHeightfieldColumns=rows)
            centre = [t.grid_origin[0] + (cols - 1) * t.grid_step / 2, t.grid_origin[1] + (rows - 1) * t.grid_step / 2,
                      (t.grid.max() + t.grid.min()) / 2]
            self.ground = bc.createMultiBody(0, shape, basePosition=centre)
        bc.changeDynamics(self.ground, -1, lateralFriction=1.0)
        if self.gui:
            colours = {'soil': [0.45, 0.3, 0.1, 0.8], 'slippery': [0.6, 0.8, 1.0, 0.8], 'hole': [0, 0, 0, 0.8],
                       'support': [0.5, 0.5, 0.5, 1.0]}
            for patch in t.patches:
                h = patch.height if patch.kind == 'support' else 0.005
                v = bc.createVisualShape(pybullet.GEOM_BOX, halfExtents=[patch.size[0] / 2, patch.size[1] / 2, h / 2],
                                         rgbaColor=colours[patch.kind])
                bc.createMultiBody(0, -1, v, basePosition=[*patch.centre, h / 2 - (patch.depth if patch.kind == 'hole' else 0)])

    def _place_legs(self, altitude: float):
        """Feet at their nominal places on the ground (or in the air when lying), pistons holding the weight."""
        bc, s = self.bc, self.scenario
        rot = _rot(bc.getBasePositionAndOrientation(self.body)[1])
        origin = np.array([*s.position, altitude])
        share = (self.p['machine.mass'] * self.p['machine.gravity']) / 6.0
        x_load, force = np.zeros(18), np.zeros(18)
        for i in range(6):
            world = origin + rot @ self.nominal[i]
            ground, _, _ = self.terrain.surface(world[0], world[1])
            foot = self.nominal[i].copy()
            if s.stance == 'standing':
                foot[2] += ground - world[2]                 # reach down (or up) to the ground
            else:
                foot[2] = self.geo.h0 + self.geo.k_v * 0.02   # lying on the belly: pistons nearly in
            q = K.inverse(rot.T @ (rot @ foot) - self.hips[i], self.geo, check=False)
            q = np.clip(q, [self.geo.s_r_range[0], self.geo.s_v_range[0], -np.inf],
                        [self.geo.s_r_range[1], self.geo.s_v_range[1], np.inf])
            q[2] = self.centres[i] + math.remainder(q[2] - self.centres[i], 2 * math.pi)
            joint = [q[2], self.geo.r0 + self.geo.k_r * q[0], self.geo.h0 + self.geo.k_v * q[1]]
            for k in range(3):
                bc.resetJointState(self.body, 3 * i + k, joint[k], 0.0)
            x_load[3 * i:3 * i + 3] = q
            if s.stance == 'standing':
                force[3 * i + 1] = -self.geo.k_v * share     # vertical actuator carries its share
        a = self.hydraulics.params
        self.hydraulics.set_state(x_load + force / a.k_leg, force)

    def _build_sledge(self, start):
        s = self.scenario.sledge
        self.sledge = None
        if s is None:
            return
        bc = self.bc
        half = [0.4, 0.4, 0.15]
        col = bc.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half)
        vis = bc.createVisualShape(pybullet.GEOM_BOX, halfExtents=half, rgbaColor=[0.3, 0.5, 0.3, 1])
        attach = np.array(start) + np.array(s.attach)
        dz = attach[2] - half[2]
        reach = math.sqrt(max((s.rope_length + half[0] - 0.05) ** 2 - dz ** 2, 0.0))   # 5 cm slack
        pos = np.array([attach[0] - reach, attach[1], half[2] + 0.001])
        self.sledge = bc.createMultiBody(s.mass, col, vis, basePosition=pos.tolist())
        bc.changeDynamics(self.sledge, -1, lateralFriction=s.friction, linearDamping=0.0, angularDamping=0.0)
        self.rope = s

    # -- inputs -------------------------------------------------------------
    def set_valves(self, leg: int, voltage) -> None:
        """Leg ``leg`` (1..6) writes its valves now: vertical at once, the others ``valve_delay`` later."""
        i = leg - 1
        a = self.hydraulics.params
        v = quantize(voltage, a.da_bits, a.voltage_limit)
        self.voltage[3 * i + 1], self.stamp[3 * i + 1] = v[1], self.t
        self._oldest = self.stamp.min()
        delay = self.p['sim.valve_delay']
        if delay <= 0:
            self._write(i, v, self.t)
        else:
            self.pending.append((self.t + delay, i, v))

    def _write(self, i: int, v: np.ndarray, t: float):
        for k in (0, 2):
            self.voltage[3 * i + k], self.stamp[3 * i + k] = v[k], t
        self._oldest = self.stamp.min()

    def release_support(self, leg: int) -> str:
        """Take away the support under leg ``leg`` (fork lift, 6.2); returns the patch name."""
        if leg not in range(1, 7):
            raise ValueError(f'leg_id: {leg} is not a leg (1..6)')
        foot = self.truth().foot_position[leg - 1]
        for patch in self.terrain.patches:
            if patch.kind == 'support' and not patch.released and (
                    patch.contains(foot[0], foot[1]) or self.scenario.support_legs.get(leg) == patch.name):
                patch.released = True
                self._ground = self.terrain.arrays()
                return patch.name
        raise ValueError(f'leg_id: no releasable support under leg {leg}')

    def set_soil(self, name: str, scale: float) -> None:
        patch = self.terrain.patch(name)
        if patch.kind != 'soil':
            raise ValueError(f'patch: {name!r} is a {patch.kind} patch, not soil')
        if not (math.isfinite(scale) and 0.01 <= scale <= 100.0):
            raise ValueError(f'value: stiffness scale {scale!r} outside [0.01, 100]')
        patch.scale = scale
        self._ground = self.terrain.arrays()

    def apply_push(self, force, offset, duration: float) -> None:
        """External force on the body (world frame, applied at ``offset`` in the body frame).

        Pushes add up: two opposite forces at opposite offsets make a pure couple.
        """
        if not (math.isfinite(duration) and 0.0 < duration <= 60.0):
            raise ValueError(f'duration: {duration!r} s outside (0, 60]')
        f, o = np.asarray(force, float), np.asarray(offset, float)
        if not (np.all(np.isfinite(f)) and np.all(np.isfinite(o))) or np.linalg.norm(f) > 1e5:
            raise ValueError(f'force: {f.tolist()} N is not finite or beyond 1e5 N')
        self.pushes.append((f, o, self.t + duration))

    # -- stepping -----------------------------------------------------------
    def step(self, n: int = 1) -> None:
        for _ in range(n):
            self._step()

    def _step(self):
        dt = self.dt
        while self.pending and self.pending[0][0] <= self.t + 1e-12:
            _, i, v = self.pending.pop(0)
            self._write(i, v, self.t)
        states = self._joint_states()
        # joints (alpha, p_r, p_z) per leg -> pistons (s_r, s_v, alpha)
        x_load = (np.array([s[0] for s in states])[self._to_piston] - self._offset) * self._inv_scale
        v_load = np.array([s[1] for s in states])[self._to_piston] * self._inv_scale
        f = self.hydraulics.step(dt, self.voltage_now(), x_load, v_load)
        self._efforts(forces=((f * self._inv_scale)[self._to_joint]).tolist())
        feet = self._foot_states()
        motion = np.array([ls[4] + ls[6] for ls in feet])      # world position, velocity
        feet_forces(motion[:, :3], motion[:, 3:], self.contact_state, self.p['leg.foot_radius'], *self._ground,
                    self.foot_force)
        for link, ls, force in zip(self.feet, feet, self.foot_force.tolist()):
            if force[2] or force[0] or force[1]:
                self._push(link, force, ls[4], pybullet.WORLD_FRAME)
        self._apply_push_and_rope()
        if self.steps % BELLY_TEST_EVERY == 0:
            self._test_belly()
        self._step_physics()
        self.t += dt
        self.steps += 1

    @property
    def t_ns(self) -> int:
        """Simulated time in integer nanoseconds: the stamp of everything published now."""
        return self.steps * self.dt_ns

    def voltage_now(self) -> np.ndarray:
        """Valve voltages after the DA converters; a valve without a fresh command is closed (read only:
        with every command fresh, this is the converters' own array)."""
        timeout = self.p['sim.valve_timeout']
        if self.t - self._oldest <= timeout:
            return self.voltage
        return np.where((self.t - self.stamp) <= timeout, self.voltage, 0.0)

    def _apply_push_and_rope(self):
        bc = self.bc
        self.pushes = [push for push in self.pushes if self.t < push[2]]
        if self.pushes:
            pos, orn = bc.getBasePositionAndOrientation(self.body)
            for f, o, _ in self.pushes:
                bc.applyExternalForce(self.body, -1, f.tolist(), (np.array(pos) + _rot(orn) @ o).tolist(),
                                      pybullet.WORLD_FRAME)
        if self.sledge is not None:
            pos, orn = bc.getBasePositionAndOrientation(self.body)
            attach = np.array(pos) + _rot(orn) @ np.array(self.rope.attach)
            spos = np.array(bc.getBasePositionAndOrientation(self.sledge)[0])
            d = attach - spos
            dist = np.linalg.norm(d)
            self.rope_tension = max(0.0, self.rope.stiffness * (dist - self.rope.rope_length - 0.4))
            if self.rope_tension > 0:
                f = self.rope_tension * d / dist
                bc.applyExternalForce(self.sledge, -1, f.tolist(), spos.tolist(), pybullet.WORLD_FRAME)
                bc.applyExternalForce(self.body, -1, (-f).tolist(), attach.tolist(), pybullet.WORLD_FRAME)

    # -- outputs ------------------------------------------------------------
    def _ripple(self, k: int) -> float:
        return self.noise['ripple'] * math.sin(2 * math.pi * self.noise['ripple_frequency'] * self.t
                                               + self.ripple_phase[k])

    def sensors(self) -> list[LegSample]:
        """What each leg computer reads now (noisy, with pump ripple, 5.2)."""
        s, n = self.hydraulics.state, self.noise
        # per leg 13 draws: position, velocity, p_a, p_b (3 each), supply
        z = self.rng.standard_normal(78).reshape(6, 13)
        z[:, :3] *= n['position']
        z[:, 3:6] *= n['velocity']
        z[:, 6:] *= n['pressure']
        ripple = [self._ripple(k) for k in range(37)]
        out = []
        for i in range(6):
            sl = slice(3 * i, 3 * i + 3)
            # the ripple reaches each chamber with its own phase and a third of the amplitude
            chamber = np.array(ripple[1 + 6 * i:7 + 6 * i]) / 3.0
            zi = z[i]
            out.append(LegSample(
                position=s.x[sl] + zi[:3], velocity=s.v[sl] + zi[3:6],
                pressure_a=s.pa[sl] + chamber[:3] + zi[6:9], pressure_b=s.pb[sl] + chamber[3:] + zi[9:12],
                supply=float(s.ps + ripple[0] + zi[12])))
        return out

    def imu(self, period: float) -> ImuSample:
        """Inclinometer (damped, sees body acceleration, 4.1.3) and rate gyro; call every ``period``."""
        bc = self.bc
        _, orn = bc.getBasePositionAndOrientation(self.body)
        lin, ang = (np.array(v) for v in bc.getBaseVelocity(self.body))
        rot = _rot(orn)
        last = getattr(self, '_last_lin', lin)
        acc = (lin - last) / period
        self._last_lin = lin
        f_body = rot.T @ (acc + [0.0, 0.0, self.p['machine.gravity']])
        roll = math.atan2(f_body[1], f_body[2])
        pitch = math.atan2(-f_body[0], math.hypot(f_body[1], f_body[2]))
        tau = self.p['sim.inclinometer_time_constant']
        w = 1.0 if tau <= 0 else 1.0 - math.exp(-period / tau)
        self.incl = np.array([roll, pitch]) if self.incl is None else self.incl + w * (np.array([roll, pitch]) - self.incl)
        noise = self.rng.normal(0, self.noise['inclinometer'], 2)
        return ImuSample(float(self.incl[0] + noise[0]), float(self.incl[1] + noise[1]),
                         rot.T @ ang + self.rng.normal(0, self.noise['gyro'], 3),
                         f_body + self.accel_rng.normal(0, self.noise['accelerometer'], 3))

    def truth(self) -> Truth:
        bc = self.bc
        pos, orn = bc.getBasePositionAndOrientation(self.body)
        lin, ang = bc.getBaseVelocity(self.body)
        rot = _rot(orn)
        feet = np.array([ls[4] for ls in bc.getLinkStates(self.body, self.feet)])
        roll, pitch, _ = bc.getEulerFromQuaternion(orn)
        return Truth(np.array(pos), np.array(orn), np.array(lin), np.array(ang), self.foot_force @ rot, feet,
                     self.contact_state[:, SINKAGE].copy(), roll, pitch, pos[2])

    def draw_forces(self):
        """GUI: a line per foot along its ground force (1 m per 5 kN)."""
        if not self.gui:
            return
        feet = self.truth().foot_position
        for i in range(6):
            end = feet[i] + self.foot_force[i] / 5000.0
            self._debug[i] = self.bc.addUserDebugLine(feet[i].tolist(), end.tolist(), [1, 0, 0], 3,
                                                      replaceItemUniqueId=self._debug.get(i, -1))

    def close(self):
        self.bc.disconnect()
