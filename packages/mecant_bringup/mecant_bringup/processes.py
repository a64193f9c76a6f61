"""The graph as one OS process per node (``--processes`` of the runner and the benchmark).

:func:`start_graph` starts six leg controllers and the body controller, then
the simulator (in lockstep, so it waits for them), on an isolated DDS domain
with localhost discovery, and points this process at the same domain;
:func:`stop_graph` stops them with SIGINT (SIGKILL after 10 s).
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import time

__all__ = ['start_graph', 'stop_graph']


def start_graph(scenario: str, duration: float, *, seed: int = 0, real_time_factor: float = 0.0,
                gui: bool = False, quiet: bool = False,
                overrides: dict[str, object] | None = None) -> tuple[dict[str, subprocess.Popen], int]:
    """Start the eight processes; returns ({name: process}, DDS domain id).

    ``overrides`` (parameter name -> value) go to every process; each node
    takes the ones it declares.
    """
    domain = 100 + os.getpid() % 100
    os.environ.update(ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    env = dict(os.environ)
    out = subprocess.DEVNULL if quiet else None
    sim_time = ['-p', 'use_sim_time:=true']
    for k, v in (overrides or {}).items():
        sim_time += ['-p', f'{k}:={json.dumps(v)}']
    procs = {f'leg_{i}': subprocess.Popen(['leg_controller', '--ros-args', '-p', f'leg_id:={i}', *sim_time],
                                          env=env, stdout=out, stderr=out) for i in range(1, 7)}
    procs['body'] = subprocess.Popen(['body_controller', '--ros-args', *sim_time], env=env, stdout=out, stderr=out)
    time.sleep(1.0)
    procs['sim'] = subprocess.Popen(
        ['mecant_sim', '--ros-args', '-p', f'scenario:={scenario}', '-p', f'seed:={seed}', '-p', 'lockstep:=true',
         '-p', f'real_time_factor:={real_time_factor}', '-p', f'duration:={duration}',
         '-p', f'gui:={str(gui).lower()}',
         '-p', 'sim.clock_period:=0.005', *sim_time[2:]],   # 200 Hz /clock: every process pays for every tick
        env=env, stdout=out, stderr=out)
    return procs, domain


def stop_graph(procs: dict[str, subprocess.Popen]) -> None:
    for p in procs.values():
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
    for p in procs.values():
        try:
            p.wait(10)
        except subprocess.TimeoutExpired:
            p.kill()
