"""Body controller node: ROS I/O around :class:`mecant_body_ctrl.controller.BodyController`.

Subscribes ``leg_N/state`` (N = 1..6), ``imu`` (orientation as roll and pitch, the gyro, and
the accelerometer unless ``linear_acceleration_covariance[0]`` is -1, the message's "no such
measurement") and ``joy``; publishes
``leg_N/command``, ``body/wrench_reference`` (WrenchStamped),
``body/distribution`` (ForceDistribution), ``body/state``,
``body/force_markers`` (MarkerArray, while someone subscribes) and ``/diagnostics`` (a change at
once, else once a second). Services
``body/set_mode``, ``body/set_distribution_method``, ``body/set_altitude``,
``body/lift_legs``.
"""
from __future__ import annotations

import math
import sys
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, Vector3, WrenchStamped
from builtin_interfaces.msg import Time
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from sensor_msgs.msg import Imu, Joy
from visualization_msgs.msg import Marker, MarkerArray

from mecant_config.ros_params import LOCKSTEP_GRIDS, declare_machine_parameters, drain, lockstep_qos, run_nodes, validator
from mecant_config.timing import NS, Patience, StatusPace, arrival_stamp, stamp_ns, to_s
from mecant_msgs.msg import BodyState, ForceDistribution, LegCommand, LegState
from mecant_msgs.srv import LiftLegs, SetAltitude, SetBodyMode, SetDistributionMethod

from .controller import METHODS, MODES, BodyController, LegInput, Operator
from .distribution import PLANES
from .errors import RejectedInput
from .inputs import attitude_from_quaternion, leg_input, operator_from_joy
from .lockstep import BodyLockstep

LEGS = range(1, 7)
PREFIXES = ('machine.', 'leg.', 'hydraulics.', 'body_control.', 'distribution.', 'gait.', 'transport.',
            *LOCKSTEP_GRIDS)


def _arrow(ns: str, i: int, scale, rgb) -> Marker:
    """An opaque arrow marker with two points to fill in."""
    m = Marker(ns=ns, id=i, type=Marker.ARROW, action=Marker.ADD, points=[Point(), Point()])
    m.scale.x, m.scale.y, m.scale.z = scale
    m.color.r, m.color.g, m.color.b, m.color.a = (*rgb, 1.0)
    return m


class BodyControllerNode(Node):
    """Thin node: messages, parameters and timers only."""

    def __init__(self, **kwargs):
        super().__init__('body_controller', **kwargs)
        p = declare_machine_parameters(self, PREFIXES)
        self.joy_map = {name: self.declare_parameter(f'joy.{name}', default, ParameterDescriptor(
            description=desc, read_only=True)).value for name, default, desc in (
            ('axis_vx', 1, 'Joy axis for forward velocity / utility u_x'),
            ('axis_vy', 0, 'Joy axis for lateral velocity / utility u_y'),
            ('axis_wz', 3, 'Joy axis for yaw rate'),
            ('enable_button', 4, 'dead-man (enable) button'))}
        read_only = lambda text: ParameterDescriptor(description=text, read_only=True)  # noqa: E731
        self.lockstep = self.declare_parameter('lockstep', False, read_only(
            'deterministic lockstep: run each cycle instant once its IMU sample and leg states have arrived '
            '(mecant_config.timing), not on a timer')).value
        operator = self.declare_parameter('lockstep_operator', False, read_only(
            'lockstep: also wait for the scripted operator\'s /joy of each instant (the run driver)')).value
        self.core = BodyController(p)
        self.schedule = BodyLockstep(p, operator)
        self.timeout = p['transport.timeout']
        self.patience = Patience()
        self.add_on_set_parameters_callback(self._on_parameters)
        self.add_on_set_parameters_callback(validator(PREFIXES))   # rclpy runs the last added first
        self.legs: dict[int, LegInput] = {}
        self.attitude = None           # (roll, pitch, gyro, specific force, stamp)
        self.operator = Operator()
        self._last_joy = None
        self._bad_inputs: list[str] = []
        reliable = lockstep_qos() if self.lockstep else QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
        for i in LEGS:
            self.create_subscription(LegState, f'leg_{i}/state', lambda m, i=i: self._on_leg(i, m), reliable)
        self.cmd_pubs = {i: self.create_publisher(LegCommand, f'leg_{i}/command', reliable) for i in LEGS}
        self.create_subscription(Imu, 'imu', self._on_imu, lockstep_qos() if self.lockstep else qos_profile_sensor_data)
        self.create_subscription(Joy, 'joy', self._on_joy, lockstep_qos() if operator else 10)
        self.wrench_pub = self.create_publisher(WrenchStamped, 'body/wrench_reference', 10)
        self.dist_pub = self.create_publisher(ForceDistribution, 'body/distribution', 10)
        self.state_pub = self.create_publisher(BodyState, 'body/state', lockstep_qos() if self.lockstep else 10)
        self.marker_pub = self.create_publisher(MarkerArray, 'body/force_markers', 1)
        self._arrows = {i: _arrow('leg_forces', i, (0.03, 0.06, 0.1), (1.0, 0.4, 0.0)) for i in range(1, 7)}
        self._arrows[0] = _arrow('resultant', 0, (0.05, 0.1, 0.15), (0.0, 0.0, 1.0))
        self.diag_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self._diag_pace = StatusPace()
        self.create_service(SetBodyMode, 'body/set_mode', self._srv_mode)
        self.create_service(SetDistributionMethod, 'body/set_distribution_method', self._srv_method)
        self.create_service(SetAltitude, 'body/set_altitude', self._srv_altitude)
        self.create_service(LiftLegs, 'body/lift_legs', self._srv_lift)
        if self.lockstep:
            self.create_timer(0.02, self._watchdog, clock=Clock(clock_type=ClockType.STEADY_TIME))
        else:
            self.create_timer(p['body_control.period'], self._tick)

    def now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_parameters(self, changes):
        """Run-time changes of the writable parameters (already validated) reach the core."""
        for c in changes:
            if c.name in self.core.p:
                self.core.p[c.name] = list(c.value) if isinstance(self.core.p[c.name], list) else c.value
            if c.name == 'body_control.leg_mode':
                self.core.leg_mode = c.value
            elif c.name == 'gait.kind':
                self.core.set_gait(c.value)
        return SetParametersResult(successful=True)

    # --- inputs -------------------------------------------------------------
    def _reject(self, what: str) -> None:
        self._bad_inputs.append(what)
        self.get_logger().warn(what, throttle_duration_sec=1.0)

    def _on_leg(self, topic_id: int, m: LegState) -> None:
        if m.leg_id != topic_id:
            return self._reject(f'leg_{topic_id}/state carries leg_id {m.leg_id}: ignored')
        t = stamp_ns(m.header.stamp)
        if not self.lockstep:     # the age counts on this node's clock
            t, why = arrival_stamp(t, self.get_clock().now().nanoseconds)
            if why is not None:
                return self._reject(f'leg_{topic_id}/state refused: {why}')
        try:
            leg = leg_input(topic_id, [m.foot_position.x, m.foot_position.y, m.foot_position.z], m.joint_position,
                            to_s(t), m.contact, m.fault, [m.foot_force.x, m.foot_force.y, m.foot_force.z])
        except RejectedInput as exc:
            leg = None
            self._reject(str(exc))
        if self.lockstep:     # a refused state still marks its instant: the cycle goes on without it
            self.schedule.put_leg(topic_id, t, leg)
            return self._advance()
        if leg is not None:
            self.legs[topic_id] = leg

    def _on_imu(self, m: Imu) -> None:
        q, g, a = m.orientation, m.angular_velocity, m.linear_acceleration
        try:
            roll, pitch = attitude_from_quaternion(q.x, q.y, q.z, q.w)
            if not all(math.isfinite(v) for v in (g.x, g.y, g.z)):
                raise RejectedInput('imu angular_velocity is not finite')
            accel = None if m.linear_acceleration_covariance[0] == -1.0 else np.array([a.x, a.y, a.z])  # -1: none
            if accel is not None and not np.all(np.isfinite(accel)):
                raise RejectedInput('imu linear_acceleration is not finite')
        except RejectedInput as exc:
            return self._reject(str(exc))
        if self.lockstep:
            self.schedule.put_imu(stamp_ns(m.header.stamp), (roll, pitch, np.array([g.x, g.y, g.z]), accel))
            return self._advance()
        self.attitude = (roll, pitch, np.array([g.x, g.y, g.z]), accel, self.now())

    def _on_joy(self, m: Joy) -> None:
        try:
            op = operator_from_joy(list(m.axes), list(m.buttons), self.joy_map, self.core.p['body_control.max_speed'],
                                   self.core.p['body_control.max_rate'])
        except RejectedInput as exc:
            op = None
            self._reject(str(exc))
        if self.lockstep:   # a scripted operator's stamp is its instant; a person's joystick acts on arrival
            sch = self.schedule
            sch.put_joy(stamp_ns(m.header.stamp) if sch.operator else sch.latest_imu, op)
            return self._advance()
        if op is not None:
            self.operator = op
            self._last_joy = self.now()

    # --- services ------------------------------------------------------------
    @staticmethod
    def _answer(res, action):
        """Run ``action()`` (which returns the success message); a RejectedInput is the refusal."""
        try:
            res.success, res.message = True, action()
        except RejectedInput as exc:
            res.success, res.message = False, str(exc)
        return res

    @staticmethod
    def _name(names, index, what):
        if index >= len(names):
            raise RejectedInput(f'unknown {what} #{index}; expected 0..{len(names) - 1} ({", ".join(names)})')
        return names[index]

    def _srv_mode(self, req, res):
        def action():
            self.core.set_mode(self._name(MODES, req.mode, 'mode'))
            return f'mode {self.core.mode}'
        return self._answer(res, action)

    def _srv_method(self, req, res):
        def action():
            method = self._name(METHODS, req.method, 'distribution method')
            plane = self._name(PLANES, req.plane, 'plane')
            self.core.set_method(method, plane)
            return f'{method}, plane {plane}'
        return self._answer(res, action)

    def _srv_altitude(self, req, res):
        def action():
            self.core.set_altitude(req.altitude)
            return f'altitude reference {req.altitude:.3f} m'
        return self._answer(res, action)

    def _srv_lift(self, req, res):
        return self._answer(res, lambda: self.core.lift_legs(list(req.legs), {i: leg.foot for i, leg in self.legs.items()}))

    # --- the cycle ---------------------------------------------------------------
    def _tick(self) -> None:
        t = self.now()
        if self._last_joy is None or t - self._last_joy > self.core.p['body_control.joy_timeout']:
            self.operator.deadman = False
        fresh = self.attitude is not None and t - self.attitude[4] <= 0.2
        self._cycle(t, self.legs, self.attitude[:4] if fresh else None, self.operator, self.get_clock().now().to_msg())

    def _advance(self, give_up: bool = False) -> None:
        """Lockstep: run every cycle instant whose inputs have arrived."""
        while (ready := self.schedule.next(give_up)) is not None:
            b, legs, attitude, operator = ready
            self.legs, self.operator = legs, operator
            self._cycle(to_s(b), legs, attitude, operator, Time(sec=b // NS, nanosec=b % NS))
            give_up = False

    def _watchdog(self) -> None:
        """Lockstep: an input that waits in a subscription is taken (``drain``); a leg state or
        operator message missing for ``transport.timeout`` of wall time is given up on (and said);
        the simulator's IMU sample is the time and is always waited for."""
        if self.schedule.waiting_for is not None and drain(self):
            return
        who = self.schedule.waiting_for
        if who is not None and who[0] == 'sensor':
            who = None
        heard = who is not None and (self.schedule.joy_through >= 0 if who[0] == 'operator'
                                     else who in self.schedule.inbox.boxes)
        patience = self.timeout if heard else 30.0       # a sender never heard may still be starting up
        if self.patience.waited(who, time.monotonic()) > patience:
            self.patience.reset()
            name = 'the operator' if who[0] == 'operator' else f'leg {who[1]}'
            self._reject(f'lockstep: nothing from {name} for {patience:g} s; going on without it')
            self.schedule.inbox.absent.add(who)
            self._advance(give_up=True)

    def _cycle(self, t: float, legs, attitude, operator, stamp) -> None:
        cycle = self.core.cycle(t, legs, attitude, operator)
        for i, (mode, f, pos, v) in cycle.commands.items():
            cmd = LegCommand(leg_id=i, mode=mode, force=Vector3(x=float(f[0]), y=float(f[1]), z=float(f[2])),
                             position=Point(x=float(pos[0]), y=float(pos[1]), z=float(pos[2])),
                             velocity=Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2])))
            cmd.header.stamp, cmd.header.frame_id = stamp, 'base_link'
            self.cmd_pubs[i].publish(cmd)
        out = cycle.out
        if out is None:
            s = BodyState(mode=MODES.index(self.core.mode), altitude_reference=self.core.altitude_ref,
                          deadman=operator.deadman)
            s.header.stamp, s.header.frame_id = stamp, 'base_link'
            self.state_pub.publish(s)
            level = DiagnosticStatus.ERROR if cycle.problem.startswith('input refused') else DiagnosticStatus.WARN
            return self._diagnose(level, cycle.problem, None, stamp)
        self._publish_outputs(stamp, out)
        level = DiagnosticStatus.OK if out.feasibility.feasible and not out.held else DiagnosticStatus.WARN
        self._diagnose(level, '; '.join(out.messages) or 'ok', out, stamp)

    def _publish_outputs(self, stamp, out) -> None:
        w = WrenchStamped()
        w.header.stamp, w.header.frame_id = stamp, 'base_link'
        (w.wrench.force.x, w.wrench.force.y, w.wrench.force.z,
         w.wrench.torque.x, w.wrench.torque.y, w.wrench.torque.z) = map(float, out.wrench)
        self.wrench_pub.publish(w)
        d = ForceDistribution(method=METHODS.index(self.core.method), plane=PLANES.index(self.core.plane))
        d.header = w.header
        d.leg_ids = list(out.forces)
        d.forces = [Vector3(x=float(f[0]), y=float(f[1]), z=float(f[2])) for f in out.forces.values()]
        d.wrench_reference = w.wrench
        a = out.achieved
        (d.wrench_achieved.force.x, d.wrench_achieved.force.y, d.wrench_achieved.force.z,
         d.wrench_achieved.torque.x, d.wrench_achieved.torque.y, d.wrench_achieved.torque.z) = map(float, a)
        fz = out.feasibility
        d.feasible, d.upward_force, d.actuator_limit = fz.feasible, fz.upward_force, fz.actuator_limit
        d.friction_exceeded, d.change_support_set = fz.friction_exceeded, fz.change_support_set
        d.operator_scale, d.stability_margin = float(out.operator_scale), float(fz.stability_margin)
        d.max_tangential_ratio = float(min(fz.max_ratio, 1e9))
        d.compute_time = float(out.compute_time)
        self.dist_pub.publish(d)
        s = BodyState(mode=MODES.index(self.core.mode), altitude=float(out.altitude),
                      altitude_reference=self.core.altitude_ref, roll=float(out.roll), pitch=float(out.pitch),
                      rule_state=list(out.rule_state), support_legs=list(out.support),
                      deadman=self.operator.deadman)
        s.header = w.header
        self.state_pub.publish(s)
        if self.marker_pub.get_subscription_count():      # a costly message, for viewers only
            self.marker_pub.publish(self._force_markers(w.header, out))

    def _force_markers(self, header, out) -> MarkerArray:
        """An arrow per supporting foot along its force order and one from the origin along the
        resultant, 1 m per 5 kN (the messages are made once and refilled: a Marker is costly to build)."""
        ends = {i: (self.legs[i].foot, f) for i, f in out.forces.items()}
        ends[0] = (np.zeros(3), out.achieved[:3])
        markers = MarkerArray()
        for i, (start, f) in ends.items():
            m = self._arrows[i]
            m.header = header
            p0, p1 = m.points
            p0.x, p0.y, p0.z = (float(v) for v in start)
            p1.x, p1.y, p1.z = (float(start[k] + f[k] / 5000) for k in range(3))
            markers.markers.append(m)
        return markers

    def _diagnose(self, level, message, out, stamp) -> None:
        if self._bad_inputs:
            level = max(level, DiagnosticStatus.WARN)
            message = f'{message}; rejected: {self._bad_inputs[-1]} ({len(self._bad_inputs)}x)'
            self._bad_inputs.clear()
        if not self._diag_pace.due(stamp_ns(stamp), (level, message)):   # its values refresh once a second
            return
        arr = DiagnosticArray()
        arr.header.stamp = stamp
        st = DiagnosticStatus(level=level, name='mecant/body_controller', message=message,
                              hardware_id='mecant1')
        if out is not None:
            st.values = [KeyValue(key='support', value=str(out.support)),
                         KeyValue(key='operator_scale', value=f'{out.operator_scale:.2f}'),
                         KeyValue(key='max_tangential_ratio', value=f'{out.feasibility.max_ratio:.3f}'),
                         KeyValue(key='sinkage_mm', value=', '.join(
                             f'{i}: {1e3 * d:.0f}' for i, d in sorted(self.core.estimator.sinkage.sinkage.items())))]
        arr.status = [st]
        self.diag_pub.publish(arr)


USAGE = """usage: body_controller [--ros-args -p use_sim_time:=true --params-file mecant1.yaml ...]

The MECANT I body controller: leg states, IMU and joystick in; leg commands,
the wrench reference, the force distribution and the body state out, every
33 ms (-p lockstep:=true: at each cycle instant of the deterministic lockstep)."""


def main(args=None) -> int:
    return run_nodes(lambda: [BodyControllerNode()], list(sys.argv if args is None else args), USAGE)


if __name__ == '__main__':
    sys.exit(main())
