"""The graph as one OS process per node (``--processes`` of the runner and the benchmark).

:func:`start_graph` starts six leg controllers, the body controller and
the simulator, all in the deterministic lockstep (so the simulator waits
for them), with this interpreter, on an isolated DDS domain with localhost
discovery;
:func:`stop_graph` stops them with SIGINT (SIGKILL after 10 s).
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from typing import Callable

from mecant_config.timing import to_ns

__all__ = ['start_graph', 'stop_graph', 'record_processes']


def _module(name: str) -> list[str]:
    """A node's console script as this interpreter runs it (no PATH needed)."""
    return [sys.executable, '-m', name]


def start_graph(scenario: str, duration: float, *, seed: int = 0, real_time_factor: float = 0.0,
                gui: bool = False, quiet: bool = False, operator: bool = False, domain_id: int | None = None,
                overrides: dict[str, object] | None = None,
                controllers_via: list[str] | None = None) -> tuple[dict[str, subprocess.Popen], int]:
    """Start the eight processes in lockstep; returns ({name: process}, DDS domain id).

    ``overrides`` (parameter name -> value) go to every process; each node
    takes the ones it declares. ``operator``: a run driver in this process
    will play the operator (``lockstep_operator``). Without ``domain_id`` a free one is leased
    (:func:`mecant_bringup.testing.lease_domain`) until :func:`stop_graph`.
    ``controllers_via`` prefixes the leg and body controllers' command lines, which it must run
    as given with this environment: the controllers on another host, e.g. ``['ip', 'netns',
    'exec', 'robot']`` (the same interpreter path and packages there).
    """
    from .graph import lockstep_parameters
    from .testing import lease_domain
    lease = lease_domain() if domain_id is None else None
    domain = lease.domain_id if lease is not None else domain_id
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')   # this process, too, stays on the host
    env = {**os.environ, 'ROS_DOMAIN_ID': str(domain)}
    out = subprocess.DEVNULL if quiet else None
    args = ['-p', 'use_sim_time:=true']
    for k, v in {**lockstep_parameters(seed, operator), **(overrides or {})}.items():
        args += ['-p', f'{k}:={json.dumps(v)}']
    via = list(controllers_via or [])
    procs = {f'leg_{i}': subprocess.Popen([*via, *_module('mecant_leg_ctrl.node'), '--ros-args', '-p', f'leg_id:={i}',
                                           *args], env=env, stdout=out, stderr=out) for i in range(1, 7)}
    procs['body'] = subprocess.Popen([*via, *_module('mecant_body_ctrl.node'), '--ros-args', *args],
                                     env=env, stdout=out, stderr=out)
    procs['sim'] = subprocess.Popen(
        [*_module('mecant_sim.node'), '--ros-args', '-p', f'scenario:={scenario}', '-p', f'seed:={seed}',
         '-p', f'real_time_factor:={real_time_factor}', '-p', f'duration:={float(duration)}',
         '-p', f'gui:={str(gui).lower()}', *args[2:]],
        env=env, stdout=out, stderr=out)
    if lease is not None:
        _leases[id(procs)] = lease
    return procs, domain


_leases: dict = {}


def stop_graph(procs: dict[str, subprocess.Popen]) -> None:
    for p in procs.values():
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
    for p in procs.values():
        try:
            p.wait(10)
        except subprocess.TimeoutExpired:
            p.kill()
    lease = _leases.pop(id(procs), None)
    if lease is not None:
        lease.release()


def record_processes(run, bag, duration: float | None = None, *, seed: int = 0, gui: bool = False,
                     overrides: dict[str, object] | None = None, real_time_factor: float = 0.0,
                     progress: Callable[[float], None] | None = None,
                     controllers_via: list[str] | None = None,
                     view: tuple[str, int] | None = None) -> tuple[float, list[str], str]:
    """Play ``run`` on the graph as one OS process per node; this process drives, records ``bag``
    (None: no bag), hashes the truth and, with ``view`` (host, port), serves the live view.
    Returns (wall seconds, the driver's log, the truth digest). ``controllers_via``: see :func:`start_graph`."""
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    from mecant_config import params as P
    from .digest import listen
    from .driver import RunDriver
    from .graph import PROGRESS_PERIOD
    from .recorder import BagRecorder
    duration = duration or run.duration
    procs, domain = start_graph(run.scenario, duration + 0.5, seed=seed, real_time_factor=real_time_factor, gui=gui,
                                overrides=overrides, operator=True, controllers_via=controllers_via)
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    node = Node('run_driver', context=context, parameter_overrides=[Parameter('use_sim_time', value=True)])
    ex = EventsExecutor(context=context)
    ex.add_node(node)
    driver = RunDriver(node, run, P.load(overrides=overrides))
    digest = listen(node)
    recorder = BagRecorder(node, bag) if bag is not None else None
    bridge = None
    if view is not None:
        from .view import start_view
        bridge = start_view(node, P.load(overrides=overrides), run.scenario, view)
    start = time.monotonic()
    shown = -1.0
    try:
        while driver.t < duration and procs['sim'].poll() is None:
            ex.spin_once(timeout_sec=0.1)
            if progress is not None and driver.t >= shown + PROGRESS_PERIOD:
                progress(driver.t)
                shown = driver.t
        end = time.monotonic() + 2.0     # the last truth messages on their way
        while digest.samples < driver.sample.last(to_ns(duration)) // driver.sample.period and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
    finally:
        wall = time.monotonic() - start
        if recorder is not None:
            recorder.close()
        if bridge is not None:
            bridge.close()
        stop_graph(procs)
        node.destroy_node()
        ex.shutdown()
        rclpy.try_shutdown(context=context)
    return wall, driver.log, digest.hexdigest(to_ns(duration))
