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

import rclpy.clock

import numpy as np
import rclpy
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.task import Future
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64MultiArray, Header, MultiArrayDimension

from mecant_leg_ctrl.ros_params import declare_machine_parameters
from mecant_msgs.msg import LegSensors, ValveCommand
from mecant_msgs.srv import ResetSim, SimEvent

from .scenario import ScenarioError
from .simulation import Simulation

LEGS = range(1, 7)
CLOCK_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
                       history=HistoryPolicy.KEEP_LAST)


def _time_msg(t: float) -> Time:
    ns = int(round(t * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def _quat_from_roll_pitch(roll: float, pitch: float):
    cr, sr, cp, sp = math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2), math.sin(pitch / 2)
    return sr * cp, cr * sp, -sr * sp, cr * cp   # x y z w, yaw 0


class SimulatorNode(Node):
    """Thin node around the simulation; :meth:`tick` advances one clock period."""

    def __init__(self, **kwargs):
        super().__init__('mecant_sim', **kwargs)
        p = declare_machine_parameters(self, ('machine.', 'leg.', 'hydraulics.', 'sim.', 'leg_control.', 'body_control.'))
        desc = lambda text: ParameterDescriptor(description=text, read_only=True)  # noqa: E731
        scenario = self.declare_parameter('scenario', 'flat', desc('scenario file name or path')).value
        seed = self.declare_parameter('seed', 0, desc('noise seed')).value
        gui = self.declare_parameter('gui', False, desc('show the PyBullet window')).value
        self.lockstep = self.declare_parameter('lockstep', False, desc(
            'never run ahead of the controllers: wait for each leg\'s valve command and the body state '
            'once a period (faster-than-real-time runs)')).value
        self.sim = Simulation(p, scenario, seed, gui)
        self.p = p
        self.steps_per_tick = max(1, int(round(p['sim.clock_period'] / p['sim.physics_period'])))
        self.ticks_per_sample = max(1, int(round(p['sim.sensor_period'] / p['sim.clock_period'])))
        self.tick_count = 0
        self.followers: dict[str, list] = {}   # lockstep: name -> [period, last stamp, heard]
        self._reminded = -math.inf
        self._late_since: float | None = None
        self._stepper = None
        self.done = None
        self.on_sample = None           # optional hook called after each sensor sample with the sim time
        self.rejected: list[str] = []
        self.clock_pub = self.create_publisher(Clock, '/clock', CLOCK_QOS)
        self.sensor_pubs = {i: self.create_publisher(LegSensors, f'leg_{i}/sensors', qos_profile_sensor_data)
                            for i in LEGS}
        self.imu_pub = self.create_publisher(Imu, 'imu', qos_profile_sensor_data)
        self.odom_pub = self.create_publisher(Odometry, '/sim/truth/odom', qos_profile_sensor_data)
        self.force_pubs = {i: self.create_publisher(WrenchStamped, f'/sim/truth/leg_{i}/foot_force',
                                                    qos_profile_sensor_data) for i in LEGS}
        self.sink_pub = self.create_publisher(Float64MultiArray, '/sim/truth/sinkage', qos_profile_sensor_data)
        self.diag_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        reliable = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
        for i in LEGS:
            self.create_subscription(ValveCommand, f'leg_{i}/valve_command', lambda m, i=i: self._on_valve(i, m),
                                     reliable)
        if self.lockstep:   # expect six legs and the body from the start; a silent one is dropped after 1 s
            self.followers = {f'leg_{i}': [p['leg_control.servo_period'], 0.0, False] for i in LEGS}
            self.followers['body'] = [p['body_control.period'], 0.0, False]
            from mecant_msgs.msg import BodyState
            self.create_subscription(BodyState, 'body/state', lambda m: self._follow(
                'body', p['body_control.period'], m.header.stamp), reliable)
        self.create_service(ResetSim, 'sim/reset', self._srv_reset)
        self.create_service(SimEvent, 'sim/event', self._srv_event)
        self.get_logger().info(f'scenario {self.sim.scenario.name!r}, seed {seed}')

    # -- inputs -------------------------------------------------------------
    def _reject(self, why: str):
        self.rejected.append(why)
        self.get_logger().warn(why, throttle_duration_sec=1.0)

    def _on_valve(self, topic_leg: int, m: ValveCommand):
        v = list(m.voltage)
        if m.leg_id != topic_leg:
            return self._reject(f'leg_id: valve command for leg {m.leg_id} on leg_{topic_leg}/valve_command')
        if not all(math.isfinite(x) for x in v):
            return self._reject(f'voltage: leg {topic_leg} sent {v}: not finite')
        if any(abs(x) > ValveCommand.VOLTAGE_LIMIT for x in v):
            return self._reject(f'voltage: leg {topic_leg} sent {v}: beyond +-{ValveCommand.VOLTAGE_LIMIT} V')
        self.sim.set_valves(topic_leg, v)
        if self.lockstep:
            self._follow(f'leg_{topic_leg}', self.p['leg_control.servo_period'], m.header.stamp)

    def _follow(self, name: str, period: float, stamp):
        self.followers[name] = [period, stamp.sec + stamp.nanosec * 1e-9, True]

    def lagging(self) -> list[str]:
        """Lockstep: controllers whose next output is due at (or before) sim time and not yet heard.

        The simulation stops at a follower's due instant, last stamp + period:
        its timer then fires at exactly that sim time, on the sensors of that
        instant, and its valve command acts from that instant on, as on the
        machine and in the offline stack (a leg servo every 4th sample, 1.2.2).
        Letting the simulation run on a tick or more past the due instant (the
        1.5 ms tolerance before) made each servo fire 1-6 ms late on sensors up
        to 5 ms old, a delay that walk_soft's touch-downs and the attitude loop
        felt (docs/WALKING.md, Known problems 1). The stop is the first tick at
        or past the due instant, and a follower whose timer fired late keeps
        that phase, so the simulation never waits on a timer that is not due,
        whatever the clock period.

        One that stays silent is dropped (and logged): after 1 s of wall time
        once it has been heard, after 30 s if it never was (process start-up).
        """
        t, now = self.sim.t, time.monotonic()
        late = [n for n, (period, stamp, _) in self.followers.items() if t - stamp >= period - 1e-6]
        if not late:
            self._late_since = None
            return late
        if self._late_since is None:
            self._late_since = now
        for name in late:
            heard = self.followers[name][2]
            if now - self._late_since > (1.0 if heard else 30.0):
                self.get_logger().warn(f'lockstep: {name} silent; not waiting for it until it speaks again')
                del self.followers[name]
        return late

    def _srv_reset(self, req, res):
        try:
            self.sim.reset(req.scenario or None, int(req.seed))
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
    def tick(self):
        """One clock period of physics, then /clock (and the sensors when due)."""
        self.sim.step(self.steps_per_tick)
        self.tick_count += 1
        stamp = _time_msg(self.sim.t)
        self.clock_pub.publish(Clock(clock=stamp))
        if self.tick_count % self.ticks_per_sample == 0:
            self.publish_sensors(stamp)
            self.sim.draw_forces()
            if self.on_sample is not None:
                self.on_sample(self.sim.t)
        if self.tick_count % (100 * self.ticks_per_sample) == 0:
            self.publish_diagnostics(stamp)

    def start(self, duration: float = math.inf, real_time_factor: float = 1.0, batch: float = 0.01) -> Future:
        """Step the simulation from a wall timer of this node; the returned future completes after ``duration``.

        Everything runs in the executor's thread (publishing from another
        thread can deadlock the EventsExecutor with in-process subscribers).
        Each timer call advances up to ``batch`` simulated seconds, stopping
        early in lockstep when a controller lags; ``real_time_factor`` > 0
        paces the simulation to wall time, 0 runs as fast as it goes.
        """
        self.done = Future()
        end = self.sim.t + duration
        start_wall, start_sim = time.monotonic(), self.sim.t
        ticks = max(1, int(round(batch / self.p['sim.clock_period'])))
        wall_clock = rclpy.clock.Clock(clock_type=rclpy.clock.ClockType.STEADY_TIME)

        def step():
            if self.done.done():
                return
            for _ in range(ticks):
                if self.sim.t >= end - 1e-9:
                    self._stepper.cancel()
                    self.done.set_result(self.sim.t)
                    return
                if real_time_factor > 0 and (self.sim.t - start_sim) / real_time_factor > time.monotonic() - start_wall:
                    return
                if self.lockstep and self.lagging():
                    self._remind(wall_clock)
                    return
                self.tick()
        period = 1e-4 if real_time_factor <= 0 else min(batch, self.p['sim.clock_period']) / real_time_factor
        self._stepper = self.create_timer(period, step, clock=wall_clock)
        return self.done

    def _remind(self, wall_clock) -> None:
        """While waiting for a lagging controller, repeat /clock and the sensors every 0.2 s of wall
        time: a controller that joined after the last ones (slow discovery at start-up) has no
        time and nothing to answer, and would otherwise be waited for in vain."""
        now = wall_clock.now().nanoseconds * 1e-9
        if now - self._reminded < 0.2:
            return
        self._reminded = now
        stamp = _time_msg(self.sim.t)
        self.clock_pub.publish(Clock(clock=stamp))
        self.publish_sensors(stamp)

    def advance(self, seconds: float):
        """Lock-step: ``seconds`` of ticks without serving callbacks (tests spin in between)."""
        for _ in range(int(round(seconds / self.p['sim.clock_period']))):
            self.tick()

    def publish_sensors(self, stamp):
        for i, s in zip(LEGS, self.sim.sensors()):
            m = LegSensors(leg_id=i, position=s.position.tolist(), velocity=s.velocity.tolist(),
                           pressure_a=s.pressure_a.tolist(), pressure_b=s.pressure_b.tolist(),
                           supply_pressure=s.supply)
            m.header = Header(stamp=stamp, frame_id=f'leg_{i}')
            self.sensor_pubs[i].publish(m)
        imu = self.sim.imu(self.p['sim.sensor_period'])
        m = Imu(header=Header(stamp=stamp, frame_id='base_link'))
        o = m.orientation
        o.x, o.y, o.z, o.w = _quat_from_roll_pitch(imu.roll, imu.pitch)
        ni, ng = self.sim.noise['inclinometer'], self.sim.noise['gyro']
        m.orientation_covariance = [ni ** 2, 0, 0, 0, ni ** 2, 0, 0, 0, 1e6]    # yaw unknown
        m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = imu.rate.tolist()
        m.angular_velocity_covariance = [ng ** 2, 0, 0, 0, ng ** 2, 0, 0, 0, ng ** 2]
        a = m.linear_acceleration
        a.x, a.y, a.z = imu.specific_force.tolist()
        self.imu_pub.publish(m)
        self.publish_truth(stamp)

    def publish_truth(self, stamp):
        tr = self.sim.truth()
        od = Odometry(header=Header(stamp=stamp, frame_id='world'), child_frame_id='base_link')
        pose = od.pose.pose
        pose.position.x, pose.position.y, pose.position.z = tr.position.tolist()
        pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = tr.orientation.tolist()
        tw = od.twist.twist       # world-frame twist (truth, for evaluation)
        tw.linear.x, tw.linear.y, tw.linear.z = tr.velocity.tolist()
        tw.angular.x, tw.angular.y, tw.angular.z = tr.angular_velocity.tolist()
        self.odom_pub.publish(od)
        for i in LEGS:
            w = WrenchStamped(header=Header(stamp=stamp, frame_id='base_link'))
            w.wrench.force.x, w.wrench.force.y, w.wrench.force.z = tr.foot_force[i - 1].tolist()
            self.force_pubs[i].publish(w)
        sink = Float64MultiArray(data=tr.sinkage.tolist())
        sink.layout.dim = [MultiArrayDimension(label='leg', size=6, stride=6)]
        self.sink_pub.publish(sink)

    def publish_diagnostics(self, stamp):
        closed = [i for i in LEGS if np.any(self.sim.voltage_now()[3 * (i - 1):3 * i] == 0.0)
                  and np.any(self.sim.t - self.sim.stamp[3 * (i - 1):3 * i] > self.p['sim.valve_timeout'])]
        level = DiagnosticStatus.OK
        message = 'ok'
        if closed:
            level, message = DiagnosticStatus.WARN, f'valves closed (no command for > {self.p["sim.valve_timeout"]} s): legs {closed}'
        if self.rejected:
            level = DiagnosticStatus.WARN
            message = f'{message}; rejected {len(self.rejected)}: {self.rejected[-1]}'
            self.rejected.clear()
        st = DiagnosticStatus(level=level, name='mecant/simulator', message=message, hardware_id='mecant1-sim',
                              values=[KeyValue(key='scenario', value=self.sim.scenario.name),
                                      KeyValue(key='supply_pressure', value=f'{self.sim.hydraulics.state.ps:.3g}')])
        self.diag_pub.publish(DiagnosticArray(header=Header(stamp=stamp), status=[st]))

    def destroy_node(self):
        self.sim.close()
        super().destroy_node()


def spin_until(executor, future: Future) -> None:
    """Serve callbacks until ``future`` is done (rclpy's EventsExecutor can hang in
    ``spin_until_future_complete`` without a timeout, so it is called in 1 s slices)."""
    while not future.done() and executor.context.ok():
        executor.spin_until_future_complete(future, timeout_sec=1.0)


def main(args=None) -> None:
    """``mecant_sim [--gui] [--ros-args ...]``; headless unless ``--gui``."""
    argv = list(sys.argv if args is None else args)
    gui = '--gui' in argv
    rclpy.init(args=[a for a in argv if a != '--gui'])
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
        spin_until(executor, node.start(duration or math.inf, rtf))
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
