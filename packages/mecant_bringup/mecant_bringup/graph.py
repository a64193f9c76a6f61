"""The MECANT I graph in one process: simulator, six leg controllers, body controller.

:class:`MachineGraph` is the in-process equivalent of launching the three
console scripts: one rclpy context on a DDS domain of its own (leased,
:func:`mecant_bringup.testing.lease_domain`, unless one is given), one
EventsExecutor serving every node, the simulator's physics stepped by a
wall timer of the simulator node (``SimulatorNode.start``). The graph runs
in the deterministic lockstep of :mod:`mecant_config.timing`: every
controller computes each of its instants on the inputs the stamps and the
configured transport delays name, so a run is a function of its run file
and seed, whatever the speed and the order callbacks are served in. With a
``run`` the graph plays it through :class:`mecant_bringup.driver.RunDriver`.

    with MachineGraph('soft_soil') as g:
        g.run(10.0, on_tick=...)
"""
from __future__ import annotations

import time
from typing import Callable

import rclpy
from rclpy.context import Context
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

from mecant_body_ctrl.node import BodyControllerNode
from mecant_config import params as P
from mecant_leg_ctrl.node import LegControllerNode
from mecant_config.timing import to_ns
from mecant_sim.node import SimulatorNode, spin_until

from .digest import listen
from .driver import RunDriver
from .runs import Run

__all__ = ['MachineGraph', 'record_run', 'lockstep_parameters', 'PROGRESS_PERIOD']

PROGRESS_PERIOD = 0.05      # [s of sim time] between a run's progress calls, in one process or in processes


def _sim_time() -> list[Parameter]:
    return [Parameter('use_sim_time', value=True)]


def lockstep_parameters(seed: int, operator: bool) -> dict[str, object]:
    """The parameters every node of a lockstep run gets (one process or one per node)."""
    return {'lockstep': True, 'lockstep_operator': operator, 'transport.seed': seed}


class MachineGraph:
    """Build, run and tear down the whole graph (plus any helper nodes) in this process.

    ``run`` (a :class:`~mecant_bringup.runs.Run`) sets the scenario and plays the run's
    operator script (:attr:`driver`); :attr:`digest` hashes the truth as it arrives.
    """

    def __init__(self, scenario: str = 'flat', seed: int = 0, gui: bool = False, domain_id: int | None = None,
                 overrides: dict[str, object] | None = None, run: Run | None = None):
        from .testing import lease_domain
        self._lease = lease_domain() if domain_id is None else None     # never the default domain: runs
        self.domain_id = self._lease.domain_id if self._lease is not None else domain_id   # side by side
        self.context = Context()
        rclpy.init(context=self.context, domain_id=self.domain_id)
        self.executor = EventsExecutor(context=self.context)
        scenario = run.scenario if run is not None else scenario
        common = {**lockstep_parameters(seed, run is not None), **(overrides or {})}
        extra = [Parameter(k, value=v) for k, v in common.items()]
        self.sim = SimulatorNode(context=self.context, parameter_overrides=[
            Parameter('scenario', value=scenario), Parameter('seed', value=seed), Parameter('gui', value=gui),
            *extra])
        ctrl = _sim_time() + [x for x in extra if not x.name.startswith('sim.')]
        self.legs = [LegControllerNode(i, context=self.context, parameter_overrides=ctrl) for i in range(1, 7)]
        self.body = BodyControllerNode(context=self.context, parameter_overrides=ctrl)
        self.nodes: list[Node] = [self.sim, *self.legs, self.body]
        for n in self.nodes:
            self.executor.add_node(n)
        probe = self.helper('truth_digest')
        self.digest = listen(probe)
        self.driver = None
        if run is not None:
            self.driver = RunDriver(self.helper('run_driver'), run, P.load(overrides=overrides))

    def add(self, node: Node) -> Node:
        """Add a helper node (created with ``context=graph.context``)."""
        self.nodes.append(node)
        self.executor.add_node(node)
        return node

    def helper(self, name: str) -> Node:
        """A plain node following sim time, for scripted inputs and probes."""
        return self.add(Node(name, context=self.context, parameter_overrides=_sim_time()))

    @property
    def t(self) -> float:
        return self.sim.sim.t

    def run(self, duration: float, real_time_factor: float = 0.0, on_tick: Callable[[float], None] | None = None,
            tick_period: float = PROGRESS_PERIOD) -> float:
        """Simulate ``duration`` s; ``on_tick(t)`` is called about every ``tick_period`` sim seconds.

        Returns the wall time it took.
        """
        start = time.monotonic()
        next_tick = [self.t]

        def sample(t):
            if on_tick is not None and t >= next_tick[0] - 1e-9:
                on_tick(t)
                next_tick[0] = t + tick_period
        self.sim.on_sample = sample
        try:
            spin_until(self.executor, self.sim.start(duration, real_time_factor))
            end = time.monotonic() + 2.0       # the last samples' messages on their way
            while self.digest.samples < self.sim.sim.t_ns // self.sim.sample.period and time.monotonic() < end:
                self.executor.spin_once(timeout_sec=0.01)
        finally:
            self.sim.on_sample = None
        return time.monotonic() - start

    def spin_for(self, wall: float):
        end = time.monotonic() + wall
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=max(0.0, min(0.01, end - time.monotonic())))

    def close(self):
        for n in self.nodes:
            self.executor.remove_node(n)
            n.destroy_node()
        self.executor.shutdown()
        rclpy.try_shutdown(context=self.context)
        if self._lease is not None:
            self._lease.release()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def record_run(run, bag, duration: float | None = None, *, seed: int = 0, gui: bool = False,
               overrides: dict[str, object] | None = None, real_time_factor: float = 0.0,
               progress: Callable[[float], None] | None = None,
               view: tuple[str, int] | None = None) -> tuple[float, list[str], str]:
    """Play ``run`` (a :class:`mecant_bringup.runs.Run`) on a fresh in-process graph, recording ``bag``
    (None: no bag); with ``view`` (host, port) the live view's bridge serves it (:mod:`mecant_bringup.view`).

    Returns (wall seconds, the driver's log of service answers, the truth digest).
    """
    from .recorder import BagRecorder
    with MachineGraph(seed=seed, gui=gui, overrides=overrides, run=run) as g:
        recorder = BagRecorder(g.helper('recorder'), bag) if bag is not None else None
        bridge = None
        if view is not None:
            from .view import start_view
            bridge = start_view(g.helper('view'), P.load(overrides=overrides), run.scenario, view)
        try:
            wall = g.run(duration or run.duration, real_time_factor, on_tick=progress)
        finally:
            if recorder is not None:
                recorder.close()
            if bridge is not None:
                bridge.close()
        return wall, g.driver.log, g.digest.hexdigest(to_ns(duration or run.duration))
