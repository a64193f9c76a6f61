"""Leg controller node: ROS I/O around :class:`mecant_leg_ctrl.leg.LegController`.

One node per leg (parameter ``leg_id``). Subscribes ``leg_N/sensors``
(LegSensors, 100 Hz) and ``leg_N/command`` (LegCommand); every servo
interval (40 ms, sim time under ``use_sim_time``) publishes
``leg_N/valve_command`` (ValveCommand), ``leg_N/state`` (LegState) and its
status on ``/diagnostics`` (a change at once, else once a second).
``leg_control.controller`` and ``leg_control.friction_feedforward`` may be
changed at run time.

``leg_controllers`` (the console script) runs all six in one process.
"""
from __future__ import annotations

import re
import sys
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

from builtin_interfaces.msg import Time
from rclpy.clock import Clock, ClockType
from std_msgs.msg import Header

from mecant_msgs.msg import LegCommand, LegSensors, LegState, ValveCommand

from .leg import Command, LegController, Reading, as_finite
from .lockstep import LegLockstep
from mecant_config.ros_params import LOCKSTEP_GRIDS, declare_machine_parameters, drain, lockstep_qos, run_nodes, validator
from mecant_config.timing import NS, Patience, StatusPace, arrival_stamp, stamp_ns, to_s

PREFIXES = ('machine.', 'leg.', 'hydraulics.', 'leg_control.', 'transport.', *LOCKSTEP_GRIDS)


class LegControllerNode(Node):
    """Thin node: messages, parameters and the servo timer only."""

    def __init__(self, leg_id: int | None = None, **kwargs):
        name = f'leg_{leg_id}_controller' if leg_id else 'leg_controller'
        super().__init__(name, **kwargs)
        self.leg_id = self.declare_parameter('leg_id', leg_id or 1, ParameterDescriptor(
            description='which leg this node servos (1 front-left ... 6 rear-right)', read_only=True,
            integer_range=[IntegerRange(from_value=1, to_value=6, step=1)])).value
        p = declare_machine_parameters(self, PREFIXES)
        self.lockstep = self.declare_parameter('lockstep', False, ParameterDescriptor(
            description='deterministic lockstep: run each servo instant once its sensor sample and body command '
                        'have arrived (mecant_config.timing), not on a timer', read_only=True)).value
        self.core = LegController(p, self.leg_id)
        self.schedule = LegLockstep(p, self.leg_id)
        self.timeout = 1.5 * p['transport.timeout']     # longer than the body waits for a silent leg
        self.patience = Patience()
        self.add_on_set_parameters_callback(self._on_parameters)
        self.add_on_set_parameters_callback(validator(PREFIXES))   # rclpy runs the last added first
        self.readings: list[Reading] = []       # the latest two: now and ~10 ms earlier (Eq. 72)
        self.command: Command | None = None
        self.rejected: str | None = None
        n = self.leg_id
        reliable = lockstep_qos() if self.lockstep else QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
        sensor_qos = lockstep_qos() if self.lockstep else qos_profile_sensor_data
        self.create_subscription(LegSensors, f'leg_{n}/sensors', self._on_sensors, sensor_qos)
        self.command_sub = self.create_subscription(LegCommand, f'leg_{n}/command', self._on_command, reliable)
        self.valve_pub = self.create_publisher(ValveCommand, f'leg_{n}/valve_command', reliable)
        self.state_pub = self.create_publisher(LegState, f'leg_{n}/state', reliable)
        self.diag_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self._diag = DiagnosticArray(status=[DiagnosticStatus(     # filled in when due
            name=f'mecant/leg_{self.leg_id}', hardware_id='mecant1',
            values=[KeyValue(key='mode'), KeyValue(key='fault'), KeyValue(key='contact')])])
        self._diag_pace = StatusPace()
        self.create_timer(1.0, self._check_publishers, clock=Clock(clock_type=ClockType.STEADY_TIME))
        if self.lockstep:
            self.create_timer(0.02, self._watchdog, clock=Clock(clock_type=ClockType.STEADY_TIME))
        else:
            self.create_timer(p['leg_control.servo_period'], self._tick)

    def now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_parameters(self, changes):
        for change in changes:
            if change.name == 'leg_control.controller':
                try:
                    self.core.set_controller(change.value)
                except ValueError as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
            elif change.name == 'leg_control.friction_feedforward':
                self.core.use_feedforward = bool(change.value)
        return SetParametersResult(successful=True)

    def _reject(self, why: str):
        self.rejected = why
        self.get_logger().warn(why, throttle_duration_sec=1.0)

    def _check_publishers(self):
        """The command topic has one publisher, the body controller; another (a rogue or a second
        body controller) is diagnosed, by node name, every second while it is there."""
        topic = self.command_sub.topic_name
        infos = self.get_publishers_info_by_topic(topic)
        if len(infos) > 1:
            names = ', '.join(sorted(f'{i.node_namespace.rstrip("/")}/{i.node_name}' for i in infos))
            self._reject(f'{len(infos)} publishers on {topic} ({names}); commands may not be the body controller\'s')

    def _on_sensors(self, m: LegSensors):
        if m.leg_id != self.leg_id:
            return self._reject(f'leg_id: sensors of leg {m.leg_id} on leg {self.leg_id}\'s topic')
        t = stamp_ns(m.header.stamp)
        if not self.lockstep:
            t, why = arrival_stamp(t, self.get_clock().now().nanoseconds)
            if why is not None:
                return self._reject(f'sensors refused: {why}')
        r = Reading(to_s(t), np.array(m.position), np.array(m.velocity), np.array(m.pressure_a),
                    np.array(m.pressure_b), float(m.supply_pressure))
        if self.lockstep:
            self.schedule.put_reading(t, r)
            return self._advance()
        self.readings = [*self.readings[-1:], r]

    def _on_command(self, m: LegCommand):
        t = stamp_ns(m.header.stamp)
        if not self.lockstep:     # the age counts on this node's clock
            t, why = arrival_stamp(t, self.get_clock().now().nanoseconds)
            if why is not None:
                return self._reject(f'command refused: {why}')
        c = Command(to_s(t), int(m.leg_id), int(m.mode), np.array([m.force.x, m.force.y, m.force.z]),
                    np.array([m.position.x, m.position.y, m.position.z]),
                    np.array([m.velocity.x, m.velocity.y, m.velocity.z]))
        if self.lockstep:
            self.schedule.put_command(t, c)
            return self._advance()
        self.command = c

    def _tick(self):
        reading = self.readings[-1] if self.readings else None
        earlier = self.readings[0] if len(self.readings) == 2 else None
        self._cycle(self.now(), reading, earlier, self.command, self.get_clock().now().to_msg())

    def _advance(self, give_up: bool = False):
        """Lockstep: run every servo instant whose inputs have arrived."""
        while (ready := self.schedule.next(give_up)) is not None:
            s, reading, earlier, command = ready
            self._cycle(to_s(s), reading, earlier, command, Time(sec=s // NS, nanosec=s % NS))
            give_up = False

    def _watchdog(self):
        """Lockstep: an input that waits in a subscription is taken (:func:`drain`); one missing
        for 1.5 x ``transport.timeout`` of wall time is given up on (and said)."""
        if self.schedule.waiting_for is not None and drain(self):
            return
        who = self.schedule.waiting_for
        if who is not None and who[0] != 'command':
            who = None                   # waiting for the simulator's time is not a fault
        patience = self.timeout if who in self.schedule.inbox.boxes else 30.0
        if self.patience.waited(who, time.monotonic()) > patience:
            self.patience.reset()
            self._reject(f'lockstep: no body command for {patience:g} s; going on without it (the leg holds)')
            self.schedule.inbox.absent.add(self.schedule.waiting_for)
            self._advance(give_up=True)

    def _cycle(self, now: float, reading, earlier, command, stamp):
        voltage, st = self.core.step(now, reading, command, earlier)
        self.valve_pub.publish(ValveCommand(leg_id=self.leg_id, voltage=voltage.tolist(),
                                            header=self._header(stamp, f'leg_{self.leg_id}')))
        out = LegState(leg_id=self.leg_id, mode=st.mode, contact=st.contact, fault=st.fault,
                       end_of_stroke_near=st.end_of_stroke_near, saturated=[bool(s) for s in st.saturated],
                       actuator_force=as_finite(st.actuator_force).tolist(),
                       joint_position=as_finite(st.joints).tolist(), header=self._header(stamp, 'base_link'))
        out.foot_position.x, out.foot_position.y, out.foot_position.z = as_finite(st.foot_position).tolist()
        out.foot_force.x, out.foot_force.y, out.foot_force.z = as_finite(st.foot_force).tolist()
        self.state_pub.publish(out)
        if st.reason == 'no command':     # expected until the body controller's first command
            self.get_logger().debug(st.reason, throttle_duration_sec=1.0)
        elif st.reason:
            self.get_logger().warn(st.reason, throttle_duration_sec=1.0)
        self._diagnose(stamp, st)

    @staticmethod
    def _header(stamp, frame):
        return Header(stamp=stamp, frame_id=frame)

    def _diagnose(self, stamp, st):
        level = DiagnosticStatus.OK if not st.fault else DiagnosticStatus.ERROR
        message = st.reason or 'ok'
        if self.rejected:
            level, message = max(level, DiagnosticStatus.WARN), f'{message}; rejected: {self.rejected}'
            self.rejected = None
        if not self._diag_pace.due(stamp_ns(stamp), (level, message, st.mode, st.fault, st.contact)):
            return
        arr = self._diag
        status = arr.status[0]
        status.level, status.message = level, message
        for kv, value in zip(status.values, (st.mode, st.fault, st.contact)):
            kv.value = str(value)
        arr.header.stamp = stamp
        self.diag_pub.publish(arr)


USAGE = """usage: leg_controller [--all] [--ros-args -p leg_id:=N -p use_sim_time:=true ...]

Servo one MECANT I leg (leg_id, 1..6) or, with --all, all six in one process:
LegSensors + LegCommand in, ValveCommand + LegState out, every 40 ms
(-p lockstep:=true: at each servo instant of the deterministic lockstep)."""


def main(args=None) -> int:
    """Run one leg (``--ros-args -p leg_id:=N``) or, with ``--all``, all six in one process."""
    argv = list(sys.argv if args is None else args)
    all_legs = '--all' in argv
    argv = [a for a in argv if a != '--all']
    named = [int(m.group(1)) for a in argv if (m := re.fullmatch(r'leg_id:=([1-6])', a))]
    return run_nodes(lambda: [LegControllerNode(i) for i in range(1, 7)] if all_legs else
                     [LegControllerNode(named[-1] if named else None)], argv, USAGE)


if __name__ == '__main__':
    sys.exit(main())
