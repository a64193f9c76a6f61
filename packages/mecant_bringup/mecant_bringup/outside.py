"""Faults from outside: the graph started as OS processes (the README's commands, lockstep paced to
wall time) and an own rclpy client (:class:`Probe`) that kills nodes, publishes rogue messages
and watches the truth. Each experiment returns what happened, for ``test/test_faults.py`` to hold
to its bounds and ``scripts/fault_table.py --outside`` to print. Times are simulated seconds.
"""
from __future__ import annotations

import math
import signal
import subprocess
import sys
import time
from typing import Callable

from .analysis import roll_pitch
from .testing import NodeProcesses

__all__ = ['Probe', 'readme_graph', 'killed_body_controller', 'rogue_command_publisher', 'killed_leg_controller',
           'killed_joystick', 'starved_computer']


def _level(level) -> int:
    """DiagnosticStatus.level as a number (rclpy gives the byte as bytes)."""
    return level[0] if isinstance(level, (bytes, bytearray)) else int(level)


def _stamp(h) -> float:
    return h.stamp.sec + h.stamp.nanosec * 1e-9


class Probe:
    """An own rclpy client on ``domain_id``: keeps the truth pose (t, z, roll, pitch), the body
    states (t, support legs, dead-man), each leg's latest state and every diagnostic status."""

    def __init__(self, domain_id: int):
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from nav_msgs.msg import Odometry
        from rclpy.context import Context
        from rclpy.experimental import EventsExecutor
        from rclpy.node import Node
        from rclpy.parameter import Parameter
        from rclpy.qos import qos_profile_sensor_data

        from mecant_msgs.msg import BodyState, LegState
        self._rclpy, self.context = rclpy, Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = Node('fault_probe', context=self.context, parameter_overrides=[Parameter('use_sim_time', value=True)])
        self.pose: list[tuple[float, float, float, float]] = []
        self.body: list[tuple[float, list[int], bool]] = []
        self.legs: dict[int, object] = {}
        self.diagnostics: list[tuple[str, int, str]] = []
        self.node.create_subscription(Odometry, '/sim/truth/odom', self._odom, qos_profile_sensor_data)
        self.node.create_subscription(BodyState, 'body/state', lambda m: self.body.append(
            (_stamp(m.header), list(m.support_legs), bool(m.deadman))), 10)
        for i in range(1, 7):
            self.node.create_subscription(LegState, f'leg_{i}/state', lambda m, i=i: self.legs.__setitem__(i, m), 10)
        self.node.create_subscription(DiagnosticArray, '/diagnostics', lambda m: self.diagnostics.extend(
            (s.name, _level(s.level), s.message) for s in m.status), 50)
        self.executor = EventsExecutor(context=self.context)
        self.executor.add_node(self.node)

    def _odom(self, m) -> None:
        roll, pitch = roll_pitch(m.pose.pose.orientation)
        self.pose.append((_stamp(m.header), m.pose.pose.position.z, roll, pitch))

    @property
    def now(self) -> float:
        """The latest truth stamp heard [s]."""
        return self.pose[-1][0] if self.pose else 0.0

    @property
    def support(self) -> list[int]:
        return self.body[-1][1] if self.body else []

    def spin_until(self, predicate: Callable[[], bool], wall: float) -> bool:
        end = time.monotonic() + wall
        while time.monotonic() < end and not predicate():
            self.executor.spin_once(timeout_sec=0.05)
        return predicate()

    def spin_for(self, wall: float, each: Callable[[], None] | None = None, period: float = 0.03) -> None:
        """Spin ``wall`` seconds, calling ``each()`` every ``period``."""
        end = time.monotonic() + wall
        while time.monotonic() < end:
            if each is not None:
                each()
            self.executor.spin_once(timeout_sec=period)

    def pose_at(self, t: float) -> tuple[float, float, float]:
        """(z, roll, pitch) of the latest truth sample at or before ``t``."""
        return [(z, r, p) for s, z, r, p in self.pose if s <= t][-1]

    def excursion(self, since: float) -> tuple[float, float]:
        """Largest |z change| [m] and attitude change [deg] after ``since``, from the pose then."""
        z0, r0, p0 = self.pose_at(since)
        after = [(z, r, p) for s, z, r, p in self.pose if s > since]
        return (max(abs(z - z0) for z, _, _ in after),
                math.degrees(max(max(abs(r - r0), abs(p - p0)) for _, r, p in after)))

    def said(self, name: str, text: str) -> bool:
        return any(n == name and text in m for n, _, m in self.diagnostics)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        self._rclpy.try_shutdown(context=self.context)


def _params() -> list[str]:
    from mecant_config.params import default_path
    return ['--params-file', str(default_path())]


def leg_process(i: int) -> list[str]:
    """One leg controller's command line (lockstep, sim time)."""
    return [sys.executable, '-m', 'mecant_leg_ctrl.node', '--ros-args', '-p', f'leg_id:={i}', '-p', 'use_sim_time:=true',
            '-p', 'lockstep:=true', *_params()]


def readme_graph(scenario: str = 'flat', one_leg_process: bool = True) -> NodeProcesses:
    """The README's processes on a leased domain: the legs (all in one, or one process each), the
    body and the simulator paced at real time, all in the lockstep."""
    p = NodeProcesses()
    common = ['-p', 'use_sim_time:=true', '-p', 'lockstep:=true', *_params()]
    if one_leg_process:
        p.start('legs', [sys.executable, '-m', 'mecant_leg_ctrl.node', '--all', '--ros-args', *common])
    else:
        for i in range(1, 7):
            p.start(f'leg_{i}', leg_process(i))
    p.start('body', [sys.executable, '-m', 'mecant_body_ctrl.node', '--ros-args', *common])
    p.start('sim', [sys.executable, '-m', 'mecant_sim.node', '--ros-args', '-p', f'scenario:={scenario}',
                    '-p', 'lockstep:=true', *_params()])
    return p


def _with_graph(experiment, **graph):
    procs = readme_graph(**graph)
    probe = Probe(procs.domain_id)
    try:
        return experiment(procs, probe)
    finally:
        probe.close()
        procs.close()


def killed_body_controller(settle: float = 4.0, watch: float = 4.0) -> dict:
    """SIGKILL of the body controller of a standing machine. Returns whether every leg then
    reports a stale command and holds (``MODE_IDLE``), whether a leg said so, and the largest
    altitude [m] and attitude [deg] change over ``watch`` seconds."""
    from mecant_msgs.msg import LegCommand, LegState

    def experiment(procs, probe):
        if not probe.spin_until(lambda: probe.now > settle, 90):
            raise RuntimeError('the graph did not come up')
        procs.stop('body', signal.SIGKILL)
        t_kill = probe.now
        went_on = probe.spin_until(lambda: probe.now > t_kill + watch, 60)
        dz, att = probe.excursion(t_kill)
        return {'went_on': went_on, 'dz': dz, 'attitude': att, 'said': probe.said('mecant/leg_1', 'no body command'),
                'holding': all(probe.legs[i].fault == LegState.FAULT_STALE_COMMAND and
                               probe.legs[i].mode == LegCommand.MODE_IDLE for i in range(1, 7))}
    return _with_graph(experiment)


def rogue_command_publisher(leg: int = 3, burst: float = 2.0, settle: float = 3.0) -> dict:
    """``burst`` seconds (wall) of bad and zero-force commands on ``leg_N/command`` beside the body
    controller's, stamped at the graph's time, from a second publisher. Returns whether the
    leg's diagnostics named both publishers, when [s after the burst] the leg supported again,
    and the largest attitude [deg] from the burst on."""
    from mecant_config.ros_params import lockstep_qos
    from mecant_msgs.msg import LegCommand
    bad = ((LegCommand.MODE_SUPPORT, math.nan), (9, 8e3), (255, 8e3), (LegCommand.MODE_SUPPORT, 1e9),
           (LegCommand.MODE_SUPPORT, 0.0))

    def experiment(procs, probe):
        if not probe.spin_until(lambda: probe.now > settle and leg in probe.support, 90):
            raise RuntimeError('the graph did not come up')
        pub = probe.node.create_publisher(LegCommand, f'leg_{leg}/command', lockstep_qos())
        t0, k = probe.now, [0]

        def rogue():
            mode, fz = bad[k[0] % len(bad)]
            c = LegCommand(leg_id=leg if k[0] % 7 else leg % 6 + 1, mode=mode)
            c.force.z = fz
            c.header.stamp.sec, c.header.stamp.nanosec = int(probe.now), int((probe.now % 1) * 1e9)
            pub.publish(c)
            k[0] += 1
        probe.spin_for(burst, rogue)
        probe.node.destroy_publisher(pub)
        t_stop = probe.now
        back = probe.spin_until(lambda: probe.now > t_stop + 1.0 and leg in probe.support, 60)
        back_at = next((t for t, s, _ in probe.body if t >= t_stop and leg in s), math.inf) if back else math.inf
        return {'named': probe.said(f'mecant/leg_{leg}', f'2 publishers on /leg_{leg}/command') and
                probe.said(f'mecant/leg_{leg}', '/fault_probe'),
                'back_after': back_at - t_stop, 'attitude': probe.excursion(t0)[1]}
    return _with_graph(experiment)


def killed_leg_controller(leg: int = 4, watch: float = 3.0) -> dict:
    """SIGKILL of one leg controller (forklift scenario, one process per leg), then a restart.
    Returns when it left the support [s after the kill], the largest attitude [deg] over
    ``watch`` seconds, and when it rejoined after the restart [s]."""
    def experiment(procs, probe):
        if not probe.spin_until(lambda: len(probe.support) == 6 and probe.now > 2.0, 90):
            raise RuntimeError('the graph did not come up')
        procs.stop(f'leg_{leg}', signal.SIGKILL)
        t_kill = probe.now
        probe.spin_until(lambda: leg not in probe.support, 20)
        dropped = next((t for t, s, _ in probe.body if t >= t_kill and leg not in s), math.inf)
        probe.spin_until(lambda: probe.now > t_kill + watch, 30)
        attitude = probe.excursion(t_kill)[1]
        procs.start(f'leg_{leg}', leg_process(leg))
        t_start = probe.now
        probe.spin_until(lambda: leg in probe.support, 40)
        rejoined = next((t for t, s, _ in probe.body if t >= t_start and leg in s), math.inf)
        return {'dropped_after': dropped - t_kill, 'attitude': attitude, 'rejoined_after': rejoined - t_start}
    return _with_graph(experiment, scenario='forklift', one_leg_process=False)


def killed_joystick(held: float = 2.0) -> dict:
    """A joystick holds the enable button for ``held`` seconds (wall), then dies. Returns whether
    the body saw the dead-man held, and when [s after its last /joy] it counted it released."""
    from sensor_msgs.msg import Joy

    def experiment(procs, probe):
        if not probe.spin_until(lambda: probe.now > 1.0, 90):
            raise RuntimeError('the graph did not come up')
        pub = probe.node.create_publisher(Joy, 'joy', 10)
        probe.spin_for(held, lambda: pub.publish(Joy(axes=[0.0] * 4, buttons=[0, 0, 0, 0, 1])))
        t_last = probe.now
        probe.spin_until(lambda: probe.body and probe.body[-1][0] > t_last and not probe.body[-1][2], 10)
        # the body's states answer instants a little behind the truth: judged by their stamps, once in
        seen_held = next((d for t, _, d in reversed(probe.body) if t <= t_last), False)
        released = next((t for t, _, d in probe.body if t >= t_last and not d), math.inf)
        return {'held': seen_held, 'released_after': released - t_last}
    return _with_graph(experiment)


def starved_computer(run: str = 'support_release', duration: float = 3.0, out=None) -> dict:
    """``run`` with one process per node, paced at real time, while a busy loop takes each core.
    Returns the wall time, whether the simulator said it ran slower than wanted, and whether
    the truth digest equals the unloaded one-process run's."""
    import pathlib
    import shutil
    import tempfile

    from . import analysis as A
    from .graph import record_run
    from .processes import record_processes
    from .runs import load_run
    r = load_run(run)
    bag = pathlib.Path(out or tempfile.mkdtemp(prefix='mecant-starved-')) / 'bag'
    shutil.rmtree(bag, ignore_errors=True)          # a bag of an earlier run: this run's replaces it
    hogs = [subprocess.Popen([sys.executable, '-c', 'while True: pass']) for _ in range(2)]
    try:
        wall, _, digest = record_processes(r, bag, duration, real_time_factor=1.0)
    finally:
        for h in hogs:
            h.kill()
            h.wait()
    slow = [m for _, name, _, m in A.read_bag(bag).diagnostics if name == 'mecant/simulator' and 'slower than' in m]
    return {'wall': wall, 'duration': duration, 'said': bool(slow), 'message': slow[0] if slow else '',
            'same_digest': digest == record_run(r, None, duration)[2]}
