"""Simulator node: ROS I/O around :class:`mecant_sim.simulation.Simulation`.

The node is the graph's clock: it steps physics (1 kHz) and publishes
``/clock`` (every ``sim.clock_period``), and every ``sim.sensor_period``
``leg_N/sensors`` (LegSensors), ``imu`` (sensor_msgs/Imu: inclinometer roll
and pitch as orientation with unknown yaw, rate gyro, specific force) and the
evaluation-only truth: ``/sim/truth/odom`` (nav_msgs/Odometry, world frame
``world``, flat floor z = 0), ``/sim/truth/leg_N/foot_force``
(WrenchStamped, ground on foot, ``base_link``) and ``/sim/truth/sinkage``
(Float64MultiArray, one value per leg [m]). Controllers must not subscribe
to ``/sim/truth``. It subscribes ``leg_N/valve_command``; a command naming
another leg, a NaN or a voltage beyond +-5 V is rejected and logged, and a
valve whose command is older than ``sim.valve_timeout`` closes. Services
``sim/reset`` (ResetSim) and ``sim/event`` (SimEvent).

    mecant_sim --ros-args -p scenario:=soft_soil [-p gui:=true] [-p real_time_factor:=1.0]
"""
from __future__ import annotations

import math
import sys
import time

import numpy as np
import rclpy
import rclpy.clock
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import ExternalShutdownException
from rclpy.signals import SignalHandlerOptions
from rclpy.node import Node
from rclpy.task import Future
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, Joy
from std_msgs.msg import Float64MultiArray, Header, MultiArrayDimension

from mecant_config.params import ParameterError
from mecant_config.ros_params import declare_machine_parameters, drain, lockstep_qos, stop_on_signals, wants_help
from mecant_config.timing import NS, Patience, grids, stamp_ns, to_ns, to_s
from mecant_msgs.msg import LegSensors, ValveCommand
from mecant_msgs.srv import ResetSim, SimEvent

from .lockstep import ValveLockstep
from .scenario import ScenarioError
from .simulation import Simulation, quaternion_from_roll_pitch

LEGS = range(1, 7)
CLOCK_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
                       history=HistoryPolicy.KEEP_LAST)


def time_msg(ns: int) -> Time:
    """builtin_interfaces Time of ``ns`` nanoseconds."""
    return Time(sec=ns // NS, nanosec=ns % NS)


class SimulatorNode(Node):
    """Thin node around the simulation; :meth:`start` steps it from a wall timer."""

    def __init__(self, **kwargs):
        super().__init__('mecant_sim', **kwargs)
        p = declare_machine_parameters(self, ('machine.', 'leg.', 'hydraulics.', 'sim.', 'leg_control.',
                                              'body_control.', 'transport.'))
        desc = lambda text: ParameterDescriptor(description=text, read_only=True)  # noqa: E731
        scenario = self.declare_parameter('scenario', 'flat', desc('scenario file name or path')).value
        seed = self.declare_parameter('seed', 0, desc('noise seed')).value
        gui = self.declare_parameter('gui', False, desc('show the PyBullet window')).value
        self.lockstep = self.declare_parameter('lockstep', False, desc(
            'deterministic lockstep: each valve command acts from its stamp plus the valve hop\'s delay on, '
            'and physics waits for it (mecant_config.timing); faster than real time')).value
        self.operator = self.declare_parameter('lockstep_operator', False, desc(
            'lockstep: also wait, at every sensor sample, for the scripted operator\'s /joy of that instant '
            '(the run driver)')).value
        self.sim = Simulation(p, scenario, seed, gui)
        self.p = p
        self.sample = grids(p)['sample']
        self.clock_ns = to_ns(p['sim.clock_period'])
        self.valves = ValveLockstep(p)
        self.timeout = 2.0 * p['transport.timeout']     # longer than a leg waits for the body
        self.joy_through = -1            # lockstep operator: latest /joy stamp heard [ns]
        self.heard: set[tuple[str, int]] = set()
        self._published = -1             # t_ns whose outputs are out
        self._reminded = -math.inf
        self.patience = Patience()
        self._stepper = None
        self.pace = 0.0                  # the wanted real-time factor of start() (0: as fast as it goes)
        self.achieved = math.nan         # the real-time factor over the last second of wall time
        self._pace_mark = (time.monotonic(), 0.0)
        self.done = None
        self.on_sample = None           # optional hook called after each sensor sample with the sim time
        self.rejected: list[str] = []
        data_qos = lockstep_qos() if self.lockstep else qos_profile_sensor_data
        self.clock_pub = self.create_publisher(Clock, '/clock', CLOCK_QOS)
        self.sensor_pubs = {i: self.create_publisher(LegSensors, f'leg_{i}/sensors', data_qos) for i in LEGS}
        self.imu_pub = self.create_publisher(Imu, 'imu', data_qos)
        self.odom_pub = self.create_publisher(Odometry, '/sim/truth/odom', data_qos)
        self.force_pubs = {i: self.create_publisher(WrenchStamped, f'/sim/truth/leg_{i}/foot_force', data_qos)
                           for i in LEGS}
        self.sink_pub = self.create_publisher(Float64MultiArray, '/sim/truth/sinkage', data_qos)
        self.diag_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self._outgoing()
        command_qos = lockstep_qos() if self.lockstep else QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
        for i in LEGS:
            self.create_subscription(ValveCommand, f'leg_{i}/valve_command', lambda m, i=i: self.on_valve(i, m),
                                     command_qos)
        if self.lockstep and self.operator:
            self.create_subscription(Joy, 'joy', self._on_joy, lockstep_qos())
        self.create_service(ResetSim, 'sim/reset', self._srv_reset)
        self.create_service(SimEvent, 'sim/event', self._srv_event)
        self.get_logger().info(f'scenario {self.sim.scenario.name!r}, seed {seed}'
                               + (', lockstep' if self.lockstep else ''))

    # -- inputs -------------------------------------------------------------
    def _reject(self, why: str):
        self.rejected.append(why)
        self.get_logger().warn(why, throttle_duration_sec=1.0)

    def on_valve(self, topic_leg: int, m: ValveCommand):
        """A leg's valve voltages: checked (leg id, finite, range), then applied at their lockstep instant."""
        v = list(m.voltage)
        if m.leg_id != topic_leg:
            return self._reject(f'leg_id: valve command for leg {m.leg_id} on leg_{topic_leg}/valve_command')
        if not all(math.isfinite(x) for x in v):
            return self._reject(f'voltage: leg {topic_leg} sent {v}: not finite')
        if any(abs(x) > ValveCommand.VOLTAGE_LIMIT for x in v):
            return self._reject(f'voltage: leg {topic_leg} sent {v}: beyond +-{ValveCommand.VOLTAGE_LIMIT} V')
        if self.lockstep:
            self.heard.add(('valve', topic_leg))
            self.valves.put(topic_leg, stamp_ns(m.header.stamp), v)
            self._resume()
        else:
            self.sim.set_valves(topic_leg, v)

    def _on_joy(self, m: Joy):
        self.heard.add(('operator', 0))
        self.joy_through = max(self.joy_through, stamp_ns(m.header.stamp))
        self._resume()

    def _ready(self, t: int, give_up: bool) -> bool:
        """Lockstep: may physics step on from ``t``? Writes the valve commands that act from ``t``."""
        if (self.operator and self.sample.index(t) and self.joy_through < t and not give_up
                and ('operator', 0) not in self.valves.inbox.absent):
            self.valves.waiting_for = ('operator', 0)
            return False
        due = self.valves.due(t, give_up)
        if due is None:
            return False
        for leg, u in due:
            self.sim.set_valves(leg, u)
        return True

    def _waiting(self, now: float) -> None:
        """Lockstep wait: after ``transport.timeout`` of wall time (30 s for a sender never heard: a
        process starting up) go on without the missing sender, say so, and stop waiting for it
        until it speaks again."""
        who = self.valves.waiting_for
        patience = self.timeout if who in self.heard else 30.0
        if self.patience.waited(who, now) > patience:
            self.patience.reset()
            name = 'the operator' if who[0] == 'operator' else f'leg {who[1]}'
            self._reject(f'lockstep: no message from {name} for {patience:g} s at t = '
                         f'{to_s(self.sim.t_ns):.3f} s; going on without it until it speaks again')
            self.valves.inbox.absent.add(who)

    def _srv_reset(self, req, res):
        try:
            self.sim.reset(req.scenario or None, int(req.seed))
            self._outgoing()
            res.success, res.message = True, f'scenario {self.sim.scenario.name!r}, seed {req.seed}'
        except (ScenarioError, ValueError) as exc:
            res.success, res.message = False, str(exc)
        return res

    def _srv_event(self, req, res):
        try:
            if req.event == SimEvent.Request.RELEASE_SUPPORT:
                res.message = f'released support {self.sim.release_support(int(req.leg_id))!r}'
            elif req.event == SimEvent.Request.SET_SOIL:
                self.sim.set_soil(req.patch, float(req.value))
                res.message = f'soil {req.patch!r} stiffness x{req.value:g}'
            elif req.event == SimEvent.Request.PUSH:
                f, o = req.force, req.offset
                self.sim.apply_push([f.x, f.y, f.z], [o.x, o.y, o.z], float(req.duration))
                res.message = f'push {f.x:g} {f.y:g} {f.z:g} N for {req.duration:g} s'
            else:
                raise ValueError(f'event: unknown event {req.event} (RELEASE_SUPPORT, SET_SOIL, PUSH)')
            res.success = True
        except (ValueError, KeyError) as exc:
            res.success, res.message = False, str(exc).strip('"')
        return res

    # -- stepping -----------------------------------------------------------
    def _publish_instant(self) -> None:
        """/clock when due, and at a sample instant the sensors, the truth and the hook (once each).

        In the lockstep nothing computes from /clock (every input carries its
        instant), so it comes with the samples only: between them it would
        only be delivered to every node."""
        t = self.sim.t_ns
        if t == self._published:
            return
        self._published = t
        k = self.sample.index(t)
        if k is None and (self.lockstep or t % self.clock_ns):
            return
        stamp = time_msg(t)
        self._clock_msg.clock = stamp
        self.clock_pub.publish(self._clock_msg)
        if k is None:
            return
        self.publish_sensors(stamp)
        self.sim.draw_forces()
        if k % 100 == 0:
            self.publish_diagnostics(stamp)
        if self.on_sample is not None:
            self.on_sample(self.sim.t)

    def tick(self) -> bool:
        """Publish what is due now, then one physics step; False (nothing stepped) while the
        lockstep waits for a controller."""
        self._publish_instant()
        if self.lockstep and not self._ready(self.sim.t_ns, False):
            return False
        self.sim.step(1)
        return True

    def start(self, duration: float = math.inf, real_time_factor: float = 1.0, batch: float = 0.01) -> Future:
        """Step the simulation from a wall timer of this node; the returned future completes after ``duration``.

        Everything runs in the executor's thread (publishing from another
        thread can deadlock the EventsExecutor with in-process subscribers).
        Each timer call advances up to ``batch`` simulated seconds, stopping
        early while the lockstep waits; ``real_time_factor`` > 0 paces the
        simulation to wall time, 0 runs as fast as it goes.
        """
        self.done = Future()
        self.pace, self._pace_mark = real_time_factor, (time.monotonic(), self.sim.t)
        end = self.sim.t_ns + (to_ns(duration) if math.isfinite(duration) else 1 << 62)
        start_wall, start_sim = time.monotonic(), self.sim.t
        steps = max(1, int(round(batch / self.p['sim.physics_period'])))
        wall = rclpy.clock.Clock(clock_type=rclpy.clock.ClockType.STEADY_TIME)

        def step():
            if self.done.done():
                return
            for _ in range(steps):
                if self.sim.t_ns >= end:
                    self._publish_instant()
                    self._stepper.cancel()
                    self._watch.cancel()
                    self.done.set_result(self.sim.t)
                    return
                if real_time_factor > 0 and (self.sim.t - start_sim) / real_time_factor > time.monotonic() - start_wall:
                    return
                if not self.tick():
                    self._stepper.cancel()      # paused: an arriving input (or the watch) resumes it
                    return

        def watch():
            """While paused: the wait's bookkeeping, messages whose notification was lost, resume."""
            if not self._stepper.is_canceled() or self.done.done():
                return
            now = time.monotonic()
            self._remind(now)
            self._waiting(now)
            drain(self)
            self._resume()
        period = 1e-4 if real_time_factor <= 0 else min(batch, self.p['sim.clock_period']) / real_time_factor
        if self._stepper is not None:          # a run before this one: its timers go
            self.destroy_timer(self._stepper)
            self.destroy_timer(self._watch)
        self._stepper = self.create_timer(period, step, clock=wall)
        self._watch = self.create_timer(0.02, watch, clock=wall)
        return self.done

    def _resume(self) -> None:
        """Lockstep: step on if what the paused simulation waits for is here."""
        if self._stepper is not None and self._stepper.is_canceled() and not self.done.done() \
                and self._ready(self.sim.t_ns, False):
            self.patience.reset()
            self._stepper.reset()

    def _remind(self, now: float) -> None:
        """While the lockstep waits, repeat /clock every 0.2 s of wall time, so that a node that
        joined late (and follows sim time) learns the time."""
        if now - self._reminded < 0.2:
            return
        self._reminded = now
        self.clock_pub.publish(Clock(clock=time_msg(self.sim.t_ns)))

    def advance(self, seconds: float):
        """``seconds`` of physics without serving callbacks (no lockstep: tests spin in between)."""
        for _ in range(int(round(seconds / self.p['sim.physics_period']))):
            self._publish_instant()
            self.sim.step(1)

    def _outgoing(self) -> None:
        """The messages of a sample instant, built once: each sample refills them (publishing
        serialises a message at once, so one object serves every instant)."""
        n = self.sim.noise
        self._leg_msgs = {i: LegSensors(leg_id=i, header=Header(frame_id=f'leg_{i}')) for i in LEGS}
        ni, ng, na = n['inclinometer'], n['gyro'], n['accelerometer']
        self._imu_msg = Imu(header=Header(frame_id='base_link'),
                            orientation_covariance=[ni ** 2, 0, 0, 0, ni ** 2, 0, 0, 0, 1e6],    # yaw unknown
                            angular_velocity_covariance=[ng ** 2, 0, 0, 0, ng ** 2, 0, 0, 0, ng ** 2],
                            linear_acceleration_covariance=[na ** 2, 0, 0, 0, na ** 2, 0, 0, 0, na ** 2])
        self._odom_msg = Odometry(header=Header(frame_id='world'), child_frame_id='base_link')
        self._force_msgs = {i: WrenchStamped(header=Header(frame_id='base_link')) for i in LEGS}
        self._sink_msg = Float64MultiArray()
        self._sink_msg.layout.dim = [MultiArrayDimension(label='leg', size=6, stride=6)]
        self._clock_msg = Clock()

    def publish_sensors(self, stamp):
        for i, s in zip(LEGS, self.sim.sensors()):
            m = self._leg_msgs[i]
            m.header.stamp = stamp
            m.position, m.velocity, m.pressure_a, m.pressure_b = s.position, s.velocity, s.pressure_a, s.pressure_b
            m.supply_pressure = s.supply
            self.sensor_pubs[i].publish(m)
        imu = self.sim.imu(self.p['sim.sensor_period'])
        m = self._imu_msg
        m.header.stamp = stamp
        o = m.orientation
        o.x, o.y, o.z, o.w = quaternion_from_roll_pitch(imu.roll, imu.pitch)
        m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = imu.rate.tolist()
        a = m.linear_acceleration
        a.x, a.y, a.z = imu.specific_force.tolist()
        self.imu_pub.publish(m)
        self.publish_truth(stamp)

    def publish_truth(self, stamp):
        tr = self.sim.truth()
        od = self._odom_msg
        od.header.stamp = stamp
        pose = od.pose.pose
        pose.position.x, pose.position.y, pose.position.z = tr.position.tolist()
        pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = tr.orientation.tolist()
        tw = od.twist.twist       # world-frame twist (truth, for evaluation)
        tw.linear.x, tw.linear.y, tw.linear.z = tr.velocity.tolist()
        tw.angular.x, tw.angular.y, tw.angular.z = tr.angular_velocity.tolist()
        self.odom_pub.publish(od)
        for i, force in zip(LEGS, tr.foot_force.tolist()):
            w = self._force_msgs[i]
            w.header.stamp = stamp
            w.wrench.force.x, w.wrench.force.y, w.wrench.force.z = force
            self.force_pubs[i].publish(w)
        self._sink_msg.data = tr.sinkage.tolist()
        self.sink_pub.publish(self._sink_msg)

    def _measure_pace(self) -> None:
        """The achieved real-time factor (``achieved``), over windows of a second of wall time."""
        now = time.monotonic()
        wall, sim = self._pace_mark
        if now - wall >= 1.0:
            self.achieved, self._pace_mark = (self.sim.t - sim) / (now - wall), (now, self.sim.t)

    def publish_diagnostics(self, stamp):
        self._measure_pace()
        closed = [i for i in LEGS if np.any(self.sim.voltage_now()[3 * (i - 1):3 * i] == 0.0)
                  and np.any(self.sim.t - self.sim.stamp[3 * (i - 1):3 * i] > self.p['sim.valve_timeout'])]
        problems = []
        if closed:
            problems.append(f'valves closed (no command for > {self.p["sim.valve_timeout"]} s): legs {closed}')
        if self.pace > 0 and self.achieved < 0.8 * self.pace:
            problems.append(f'slower than wanted: {self.achieved:.2f}x real time for {self.pace:g}x (' +
                            ('the lockstep waits for the controllers; the result is the same)' if self.lockstep
                             else 'starved: the controllers see the machine late)'))
        if self.rejected:
            problems.append(f'rejected {len(self.rejected)}: {self.rejected[-1]}')
            self.rejected.clear()
        level = DiagnosticStatus.WARN if problems else DiagnosticStatus.OK
        message = '; '.join(problems) or 'ok'
        st = DiagnosticStatus(level=level, name='mecant/simulator', message=message, hardware_id='mecant1-sim',
                              values=[KeyValue(key='scenario', value=self.sim.scenario.name),
                                      KeyValue(key='real_time_factor', value=f'{self.achieved:.3g}'),
                                      KeyValue(key='supply_pressure', value=f'{self.sim.hydraulics.state.ps:.3g}')])
        self.diag_pub.publish(DiagnosticArray(header=Header(stamp=stamp), status=[st]))

    def destroy_node(self):
        self.sim.close()
        super().destroy_node()


def spin_until(executor, future: Future, stopping: list[bool] | None = None) -> None:
    """Serve callbacks until ``future`` is done or ``stopping[0]`` is set (rclpy's EventsExecutor
    can hang in ``spin_until_future_complete`` without a timeout, so it is called in slices)."""
    while not future.done() and executor.context.ok() and not (stopping and stopping[0]):
        executor.spin_until_future_complete(future, timeout_sec=0.2)


USAGE = """usage: mecant_sim [--gui] [--ros-args -p scenario:=NAME -p seed:=N -p lockstep:=true
                  -p real_time_factor:=1.0 -p duration:=S ...]

The MECANT I simulator: PyBullet physics and the hydraulic actuators at 1 kHz,
/clock, sensors and IMU at 100 Hz, the truth under /sim/truth; valve commands in."""


def main(args=None) -> int:
    """``mecant_sim [--gui] [--ros-args ...]``; headless unless ``--gui``."""
    argv = list(sys.argv if args is None else args)
    if wants_help(argv):
        print(USAGE)
        return 0
    gui = '--gui' in argv
    stopping = stop_on_signals()
    rclpy.init(args=[a for a in argv if a != '--gui'], signal_handler_options=SignalHandlerOptions.NO)
    from rclpy.experimental import EventsExecutor
    from rclpy.parameter import Parameter
    node = None
    try:
        node = SimulatorNode(parameter_overrides=[Parameter('gui', value=True)] if gui else [])
        rtf = node.declare_parameter('real_time_factor', 1.0, ParameterDescriptor(
            description='wall-clock pacing: 1 = real time, 0 = as fast as possible', read_only=True)).value
        duration = node.declare_parameter('duration', 0.0, ParameterDescriptor(
            description='stop after this much simulated time [s] (0 = run until stopped)', read_only=True)).value
        executor = EventsExecutor()
        executor.add_node(node)
        spin_until(executor, node.start(duration or math.inf, rtf), stopping)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ParameterError, ScenarioError) as exc:
        print(f'mecant_sim: {exc}', file=sys.stderr)
        return 2
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
