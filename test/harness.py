"""In-process and multi-process test harness for the MECANT I graph.

``Graph`` gives a test its own rclpy context (on its own DDS domain), one
executor for any set of nodes, a ``/clock`` publisher that drives simulated
time when no simulator is present, and a teardown that destroys every node,
the executor and the context so that nothing leaks into the next test.

``NodeProcesses`` starts the same nodes as separate OS processes (their
console scripts or ``python -m``) with an isolated ``ROS_DOMAIN_ID`` and
localhost-only discovery, and stops them with SIGINT.

The executor is ``rclpy.experimental.EventsExecutor``: on this machine it
costs ~20 µs per in-process delivery against ~180 µs for the
SingleThreadedExecutor (``scripts/bench_executors.py`` prints both).
"""
from __future__ import annotations

import itertools
import os
import signal
import subprocess
import sys
import time
from typing import Callable, Iterable

import rclpy
from rclpy.context import Context
from rclpy.experimental import EventsExecutor
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy, HistoryPolicy
from rosgraph_msgs.msg import Clock

_domains = itertools.count(int(os.environ.get('MECANT_TEST_DOMAIN_BASE', 100 + os.getpid() % 60)))


def free_domain_id() -> int:
    """A DDS domain id for one test (0..232); distinct within a process."""
    return next(_domains) % 200 + 20


def sim_time_overrides() -> list[Parameter]:
    """parameter_overrides that make a node follow /clock."""
    return [Parameter('use_sim_time', Parameter.Type.BOOL, True)]


class Graph:
    """A private rclpy context + executor + optional /clock driver."""

    def __init__(self, executor: str = 'events', sim_time: bool = True):
        self.domain_id = free_domain_id()
        self.context = Context()
        rclpy.init(context=self.context, domain_id=self.domain_id)
        self.executor = (EventsExecutor(context=self.context) if executor == 'events'
                         else SingleThreadedExecutor(context=self.context))
        self.nodes: list[Node] = []
        self.now = 0.0
        self._clock_pub = None
        if sim_time:
            self._clock_node = self.add(Node('test_clock', context=self.context))
            qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)
            self._clock_pub = self._clock_node.create_publisher(Clock, '/clock', qos)

    def add(self, node: Node) -> Node:
        """Add a node (created with ``context=graph.context``) to the executor."""
        self.nodes.append(node)
        self.executor.add_node(node)
        return node

    def node(self, name: str, **kwargs) -> Node:
        """A plain helper node in this graph, following sim time."""
        kwargs.setdefault('parameter_overrides', sim_time_overrides())
        return self.add(Node(name, context=self.context, **kwargs))

    def publish_clock(self, t: float) -> None:
        msg = Clock()
        msg.clock.sec = int(t)
        msg.clock.nanosec = int(round((t - int(t)) * 1e9))
        self._clock_pub.publish(msg)
        self.now = t

    def spin(self, wall: float = 0.01) -> None:
        """Process whatever is pending for up to ``wall`` seconds."""
        end = time.monotonic() + wall
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=max(0.0, end - time.monotonic()))

    def advance(self, seconds: float, step: float = 0.01, wall_per_step: float = 0.002) -> None:
        """Drive /clock forward ``seconds`` in ``step`` increments, spinning in between."""
        for _ in range(int(round(seconds / step))):
            self.publish_clock(self.now + step)
            self.spin(wall_per_step)

    def spin_until(self, predicate: Callable[[], bool], timeout: float = 5.0, step: float | None = None) -> bool:
        """Spin (advancing /clock by ``step`` each round when given) until predicate() or wall timeout."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if predicate():
                return True
            if step and self._clock_pub is not None:
                self.publish_clock(self.now + step)
            self.spin(0.002)
        return predicate()

    def close(self) -> None:
        """Destroy nodes, executor and context; nothing leaks into the next test."""
        for node in self.nodes:
            self.executor.remove_node(node)
            node.destroy_node()
        self.nodes.clear()
        self.executor.shutdown()
        rclpy.try_shutdown(context=self.context)


def isolated_env(domain_id: int) -> dict:
    """Environment for child processes: own DDS domain, localhost discovery only."""
    env = dict(os.environ)
    env['ROS_DOMAIN_ID'] = str(domain_id)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env['PYTHONUNBUFFERED'] = '1'
    return env


class NodeProcesses:
    """Run nodes as separate OS processes on one isolated DDS domain."""

    def __init__(self, domain_id: int | None = None):
        self.domain_id = free_domain_id() if domain_id is None else domain_id
        self.procs: dict[str, subprocess.Popen] = {}

    def start(self, name: str, argv: Iterable[str]) -> subprocess.Popen:
        """Start ``argv`` (a console script or ``[sys.executable, '-m', ...]``)."""
        proc = subprocess.Popen(list(argv), env=isolated_env(self.domain_id),
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.procs[name] = proc
        return proc

    def start_module(self, name: str, module: str, *args: str) -> subprocess.Popen:
        return self.start(name, [sys.executable, '-m', module, *args])

    def stop(self, name: str, sig: int = signal.SIGINT, timeout: float = 10.0) -> str:
        """Stop one process (SIGINT by default) and return its output."""
        proc = self.procs.pop(name)
        if proc.poll() is None:
            proc.send_signal(sig)
            try:
                proc.wait(timeout)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        return proc.stdout.read() if proc.stdout else ''

    def close(self) -> None:
        for name in list(self.procs):
            self.stop(name)
