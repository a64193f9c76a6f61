"""Integration testing of the MECANT I graph from your own tests (public API; pytest plugin in
:mod:`mecant_bringup.pytest_plugin`).

:class:`Machine` runs the whole graph — simulator, six leg controllers, body
controller — in this process on a private rclpy context and DDS domain (or,
with ``processes=True``, as one OS process per node, the same API), from a
run file or a scenario, a seed and parameter overrides. It steps simulated
time in the deterministic lockstep, so a test sees the same numbers every
time::

    from mecant_bringup.testing import Machine

    with Machine('altitude_attitude', seed=3, overrides={'body_control.attitude_damping': [9000.0, 9000.0]}) as m:
        m.advance(3.0)                                   # simulated seconds
        t = m.run_until(lambda: abs(m.body_state.roll) < 0.01, sim_timeout=2.0)
        print(m.latest('/sim/truth/odom').pose.pose.position.z, m.describe())

:class:`NodeGraph` is the smaller tool for testing one node: a private
context and executor, any nodes you add, and a ``/clock`` you drive.
:class:`NodeProcesses` starts console scripts as processes on a private
domain. Every DDS domain comes from :func:`lease_domain`, which holds a lock
file for it, so parallel tests (``pytest -n 2``) and parallel test sessions
never share one.
"""
from __future__ import annotations

import fcntl
import math
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time
from collections import deque
from typing import Callable, Iterable

__all__ = ['Machine', 'MachineTimeout', 'NodeGraph', 'NodeProcesses', 'DomainLease', 'lease_domain',
           'isolated_env', 'sim_time_overrides', 'topic_type']

_LOCKS = pathlib.Path(tempfile.gettempdir()) / 'mecant-ros-domains'
_DOMAINS = range(1, 233)       # DDS domain ids usable on one host


class DomainLease:
    """A DDS domain id held (by a lock file) until :meth:`release`."""

    def __init__(self, domain_id: int, handle):
        self.domain_id, self._handle = domain_id, handle

    def release(self) -> None:
        if self._handle is not None:
            self._handle.close()       # closing the file drops the lock
            self._handle = None


def lease_domain() -> DomainLease:
    """A DDS domain id no other lease on this host holds (lock files under the temp directory)."""
    _LOCKS.mkdir(exist_ok=True)
    start = (os.getpid() * 7919) % len(_DOMAINS)
    for k in range(len(_DOMAINS)):
        domain = _DOMAINS[(start + k) % len(_DOMAINS)]
        handle = open(_LOCKS / f'{domain}.lock', 'w')
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        return DomainLease(domain, handle)
    raise RuntimeError(f'every DDS domain id {_DOMAINS.start}..{_DOMAINS.stop - 1} is leased')


def sim_time_overrides():
    """parameter_overrides that make a node follow /clock."""
    from rclpy.parameter import Parameter
    return [Parameter('use_sim_time', Parameter.Type.BOOL, True)]


def isolated_env(domain_id: int) -> dict:
    """Environment for child processes: own DDS domain, localhost discovery only."""
    env = dict(os.environ)
    env.update(ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', PYTHONUNBUFFERED='1')
    return env


def topic_type(topic: str):
    """The message class of one of the graph's topics (``leg_3/state``, ``/sim/truth/odom`` ...)."""
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Imu, Joy
    from std_msgs.msg import Float64MultiArray
    from visualization_msgs.msg import MarkerArray

    from mecant_msgs.msg import BodyState, ForceDistribution, LegCommand, LegSensors, LegState, ValveCommand
    name = topic.lstrip('/')
    fixed = {'body/state': BodyState, 'body/wrench_reference': WrenchStamped, 'body/distribution': ForceDistribution,
             'body/force_markers': MarkerArray, 'imu': Imu, 'joy': Joy, 'clock': Clock, 'diagnostics': DiagnosticArray,
             'sim/truth/odom': Odometry, 'sim/truth/sinkage': Float64MultiArray}
    if name in fixed:
        return fixed[name]
    per_leg = {'state': LegState, 'command': LegCommand, 'sensors': LegSensors, 'valve_command': ValveCommand,
               'foot_force': WrenchStamped}
    last = name.rsplit('/', 1)[-1]
    if last in per_leg and ('leg_' in name):
        return per_leg[last]
    raise KeyError(f'{topic}: not a topic of the MECANT I graph; pass its type to Machine.subscribe')


#: Topics every Machine listens to from the start (latest message and history).
WATCHED = ('body/state', 'body/wrench_reference', 'body/distribution', 'imu', '/sim/truth/odom',
           '/sim/truth/sinkage', '/diagnostics', *(f'leg_{i}/{kind}' for i in range(1, 7) for kind in ('state', 'command')),
           *(f'/sim/truth/leg_{i}/foot_force' for i in range(1, 7)))


class MachineTimeout(AssertionError):
    """:meth:`Machine.run_until` ran out of simulated time; the message says where the machine was."""


class Machine:
    """The whole MECANT I graph under test, stepped in simulated time; a context manager.

    ``run`` is a run file's name or path (or a :class:`~mecant_bringup.runs.Run`): its
    scenario, events and scripted joystick are played by the lockstep's run driver.
    Without it the machine stands on ``scenario`` and waits for :meth:`event` and
    :meth:`joy`. ``overrides`` are machine parameters (``mecant1.yaml`` names),
    ``bag`` a directory to record every topic to (rosbag2, MCAP).
    """

    def __init__(self, run=None, *, scenario: str = 'flat', seed: int = 0, overrides: dict | None = None,
                 processes: bool = False, bag: str | os.PathLike | None = None, history: int = 20000):
        from .runs import Run, load_run
        from mecant_config import params as P
        if run is None:
            run = Run(name='test', scenario=scenario, duration=3600.0)
        elif not isinstance(run, Run):
            run = load_run(str(run))
        self.run, self.seed, self.processes = run, seed, processes
        self.overrides = dict(overrides or {})
        self.params = P.load(overrides=self.overrides)
        self.bag = pathlib.Path(bag) if bag is not None else None
        self._history = history
        self._topics: dict[str, deque] = {}
        self._clients: dict = {}
        self._lease = lease_domain()
        self.domain_id = self._lease.domain_id
        self._closed = False
        try:
            (self._start_processes if processes else self._start_in_process)()
        except BaseException:
            self._lease.release()
            raise

    # --- start and stop ------------------------------------------------------------
    def _start_in_process(self) -> None:
        from .graph import MachineGraph
        self._graph = MachineGraph(seed=self.seed, overrides=self.overrides, run=self.run, domain_id=self.domain_id)
        self.driver = self._graph.driver
        self.node = self._graph.helper('machine_probe')
        self._executor = self._graph.executor
        self._digest = self._graph.digest
        self._listen()

    def _start_processes(self) -> None:
        import rclpy
        from rclpy.experimental import EventsExecutor
        from rclpy.node import Node
        from .digest import listen
        from .driver import RunDriver
        from .processes import start_graph
        self._procs, _ = start_graph(self.run.scenario, 0.0, seed=self.seed, overrides=self.overrides,
                                     operator=True, quiet=True, domain_id=self.domain_id)
        self._context = rclpy.Context()
        rclpy.init(context=self._context, domain_id=self.domain_id)
        self.node = Node('machine_probe', context=self._context, parameter_overrides=sim_time_overrides())
        self._executor = EventsExecutor(context=self._context)
        self._executor.add_node(self.node)
        self.driver = RunDriver(self.node, self.run, self.params)
        self._digest = listen(self.node)
        self._listen()

    def _listen(self) -> None:
        for topic in WATCHED:
            self.subscribe(topic)
        self._recorder = None
        if self.bag is not None:
            from .recorder import BagRecorder
            self._recorder = BagRecorder(self.node, self.bag)

    def close(self) -> None:
        """Stop everything; nothing is left running or leased."""
        if self._closed:
            return
        self._closed = True
        try:
            if self._recorder is not None:
                self._recorder.close()
            if self.processes:
                import rclpy
                from .processes import stop_graph
                stop_graph(self._procs)
                self.node.destroy_node()
                self._executor.shutdown()
                rclpy.try_shutdown(context=self._context)
            else:
                self._graph.close()
        finally:
            self._lease.release()

    def __enter__(self) -> 'Machine':
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # --- time ----------------------------------------------------------------------
    @property
    def t(self) -> float:
        """Simulated time [s]: the latest sample instant the operator has played."""
        return self.driver.t

    def advance(self, seconds: float) -> float:
        """Simulate ``seconds`` more; returns the simulated time."""
        target = self.t + seconds
        if not self.processes:
            self._graph.run(target - self._graph.t)
            self._settle()
            return self.t
        deadline = time.monotonic() + 60.0 + 20.0 * seconds
        while self.t < target - 1e-9:
            if time.monotonic() > deadline or any(p.poll() is not None for p in self._procs.values()):
                raise MachineTimeout(f'the graph stopped advancing: {self.describe()}')
            self._executor.spin_once(timeout_sec=0.05)
        return self.t

    def _settle(self, wall: float = 0.05) -> None:
        """Serve what is on its way (the last instant's messages) without stepping physics."""
        end = time.monotonic() + wall
        while time.monotonic() < end:
            self._executor.spin_once(timeout_sec=0.005)

    def run_until(self, predicate: Callable[[], bool], sim_timeout: float, step: float = 0.05) -> float:
        """Advance in ``step`` s until ``predicate()`` holds; returns the simulated time it did.

        Raises :class:`MachineTimeout` (naming the time and the body state) after ``sim_timeout``.
        """
        end = self.t + sim_timeout
        while not predicate():
            if self.t >= end - 1e-9:
                raise MachineTimeout(f'not reached within {sim_timeout:g} s: {self.describe()}')
            self.advance(min(step, end - self.t))
        return self.t

    # --- what the graph says -------------------------------------------------------
    def subscribe(self, topic: str, msg_type=None) -> None:
        """Keep the messages of ``topic`` (the graph's topics need no type)."""
        if topic in self._topics:
            return
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        box = self._topics[topic] = deque(maxlen=self._history)
        self.node.create_subscription(msg_type or topic_type(topic), topic, lambda m: box.append(m),
                                      QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))

    def latest(self, topic: str):
        """The newest message of ``topic`` (None before the first)."""
        self.subscribe(topic)
        box = self._topics[topic]
        return box[-1] if box else None

    def history(self, topic: str) -> list:
        """Every message of ``topic`` kept so far (the newest ``history`` of them)."""
        self.subscribe(topic)
        return list(self._topics[topic])

    @property
    def body_state(self):
        """The latest mecant_msgs/BodyState."""
        return self.latest('body/state')

    def digest(self) -> str:
        """The truth digest up to now (:mod:`mecant_bringup.digest`): equal runs, equal digests."""
        from mecant_config.timing import to_ns
        until = to_ns(self.t)
        need = until // to_ns(self.params['sim.sensor_period'])
        end = time.monotonic() + 5.0          # the last instants' truth may still be on its way
        while self._digest.samples < need and time.monotonic() < end:
            self._executor.spin_once(timeout_sec=0.01)
        return self._digest.hexdigest(until)

    # --- acting on it --------------------------------------------------------------
    def event(self, **event) -> None:
        """A run-file event at the next sample instant, e.g. ``event(mode='walk')``,
        ``event(altitude=0.7)``, ``event(lift=[3, 6])``, ``event(push={'force': [0, 0, -3000],
        'duration': 0.5})``, ``event(release_support=2)``; its answer goes to :attr:`log`."""
        from .runs import EVENT_KEYS
        if len(event) != 1 or next(iter(event)) not in EVENT_KEYS:
            raise ValueError(f'event: one of {", ".join(EVENT_KEYS)}, got {sorted(event)}')
        self.driver.script.pending.append({'t': self.t, **event})

    def joy(self, axes: Iterable[float], buttons: Iterable[int]) -> None:
        """Hold this joystick from the next sample instant on (sensor_msgs/Joy axes, buttons)."""
        self.driver.script.joy_script.append({'t': self.t, 'axes': list(axes), 'buttons': list(buttons)})

    def call(self, service: str, request, timeout: float = 10.0):
        """Call one of the graph's services directly (``'body/set_distribution_method'``, a request
        of its type) and return the response. Unlike :meth:`event` it acts when it arrives, not at
        a set instant: use it for what does not change the motion, or accept that it is not
        repeatable to the bit."""
        from mecant_msgs import srv
        types = {'body/set_mode': srv.SetBodyMode, 'body/set_altitude': srv.SetAltitude,
                 'body/set_distribution_method': srv.SetDistributionMethod, 'body/lift_legs': srv.LiftLegs,
                 'sim/event': srv.SimEvent, 'sim/reset': srv.ResetSim}
        name = service.lstrip('/')
        if name not in types:
            raise KeyError(f'{service}: not a service of the graph ({", ".join(types)})')
        client = self._clients.get(name) or self._clients.setdefault(name, self.node.create_client(types[name], name))
        end = time.monotonic() + timeout
        while not client.service_is_ready():
            if time.monotonic() > end:
                raise MachineTimeout(f'{service}: no server within {timeout:g} s')
            self._executor.spin_once(timeout_sec=0.01)
        future = client.call_async(request)
        while not future.done():
            if time.monotonic() > end:
                raise MachineTimeout(f'{service}: no answer within {timeout:g} s')
            self._executor.spin_once(timeout_sec=0.01)
        return future.result()

    @property
    def log(self) -> list[str]:
        """The answers to the run's and :meth:`event`'s service calls."""
        return self.driver.log

    def describe(self) -> str:
        """Where the machine is: sim time, body state, bag."""
        s = self.body_state
        body = 'no body state yet' if s is None else (
            f'mode {s.mode}, altitude {s.altitude:.3f} m (reference {s.altitude_reference:.3f}), '
            f'roll {math.degrees(s.roll):.2f} deg, pitch {math.degrees(s.pitch):.2f} deg, '
            f'support {list(s.support_legs)}')
        bag = f'; bag {self.bag}' if self.bag is not None else ''
        return f'sim time {self.t:.3f} s; body: {body}{bag}'


class NodeGraph:
    """A private rclpy context + executor + optional /clock driver, for testing single nodes."""

    def __init__(self, executor: str = 'events', sim_time: bool = True):
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.experimental import EventsExecutor
        self._lease = lease_domain()
        self.domain_id = self._lease.domain_id
        self.context = Context()
        rclpy.init(context=self.context, domain_id=self.domain_id)
        self.executor = (EventsExecutor(context=self.context) if executor == 'events'
                         else SingleThreadedExecutor(context=self.context))
        self.nodes = []
        self.now = 0.0
        self._clock_pub = None
        if sim_time:
            from rclpy.node import Node
            from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
            from rosgraph_msgs.msg import Clock
            clock_node = self.add(Node('test_clock', context=self.context))
            qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)
            self._clock_pub = clock_node.create_publisher(Clock, '/clock', qos)

    def add(self, node):
        """Add a node (created with ``context=graph.context``) to the executor."""
        self.nodes.append(node)
        self.executor.add_node(node)
        return node

    def node(self, name: str, **kwargs):
        """A plain helper node in this graph, following sim time."""
        from rclpy.node import Node
        kwargs.setdefault('parameter_overrides', sim_time_overrides())
        return self.add(Node(name, context=self.context, **kwargs))

    def publish_clock(self, t: float) -> None:
        from rosgraph_msgs.msg import Clock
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
        import rclpy
        for node in self.nodes:
            self.executor.remove_node(node)
            node.destroy_node()
        self.nodes.clear()
        self.executor.shutdown()
        rclpy.try_shutdown(context=self.context)
        self._lease.release()


class NodeProcesses:
    """Run nodes as separate OS processes on one private DDS domain."""

    def __init__(self):
        self._lease = lease_domain()
        self.domain_id = self._lease.domain_id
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
        self._lease.release()

