"""Two hosts for real: the simulator (and the run's driver) in one network namespace, the leg and
body controllers in another, joined by a veth pair; DDS over UDPv4 only (no shared memory), default
SUBNET discovery. The run gives the same truth as in one process, and a link cut mid-run only
pauses the lockstep: the graph carries on with the same result when the link returns."""
import os
import pathlib
import re
import subprocess
import sys
import time

import pytest

from mecant_bringup.graph import record_run
from mecant_bringup.runs import load_run

REPO = pathlib.Path(__file__).resolve().parents[1]
RUN, DURATION, SEED = 'support_release', 4.0, 1


def _ip(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(['ip', *args], capture_output=True, text=True, check=check)


def _can_make_namespaces() -> str | None:
    """None when network namespaces can be made here, else why not."""
    if os.geteuid() != 0:
        return 'needs root to create network namespaces'
    name = f'mecant_probe_{os.getpid()}'
    try:
        done = _ip('netns', 'add', name, check=False)
    except FileNotFoundError:
        return 'no ip command (iproute2)'
    if done.returncode:
        return f'cannot create a network namespace: {done.stderr.strip()}'
    _ip('netns', 'del', name, check=False)
    return None


WHY_NOT = _can_make_namespaces()


@pytest.fixture
def hosts():
    """Namespaces (sim host, robot host) joined by a veth pair; yields their names and the link."""
    k = os.getpid() % 200 + 20
    sim, robot = f'mecant_sim_{k}', f'mecant_robot_{k}'
    veth_sim, veth_robot = f'mcs{k}', f'mcr{k}'
    try:
        for ns in (sim, robot):
            _ip('netns', 'add', ns)
            _ip('-n', ns, 'link', 'set', 'lo', 'up')
        _ip('link', 'add', veth_sim, 'netns', sim, 'type', 'veth', 'peer', 'name', veth_robot, 'netns', robot)
        for ns, dev, addr in ((sim, veth_sim, f'10.77.{k}.1/24'), (robot, veth_robot, f'10.77.{k}.2/24')):
            _ip('-n', ns, 'addr', 'add', addr, 'dev', dev)
            _ip('-n', ns, 'link', 'set', dev, 'up', 'multicast', 'on')
            _ip('-n', ns, 'route', 'add', '224.0.0.0/4', 'dev', dev)
        yield sim, robot, veth_sim
    finally:
        for ns in (sim, robot):
            _ip('netns', 'del', ns, check=False)


@pytest.mark.skipif(WHY_NOT is not None, reason=WHY_NOT or '')
def test_controllers_on_another_host_same_result_and_a_cut_link_only_pauses(hosts, tmp_path):
    sim, robot, link = hosts
    env = {**os.environ, 'FASTDDS_BUILTIN_TRANSPORTS': 'UDPv4', 'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET'}
    cmd = ['ip', 'netns', 'exec', sim, sys.executable, str(REPO / 'scripts' / 'run_scenario.py'), RUN,
           '--processes', '--controllers-via', f'ip netns exec {robot}', '--duration', str(DURATION),
           '--seed', str(SEED), '--bag', str(tmp_path / 'bag'), '--check',
           # a message lost while the link is down comes again with DDS's next heartbeat (up to 3 s):
           # the lockstep waits for it instead of going on without it
           '--set', 'transport.timeout=6.0']
    proc = subprocess.Popen(cmd, env=env, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    time.sleep(12.0)                                   # discovery, start-up and part of the run
    _ip('-n', sim, 'link', 'set', link, 'down')        # the field bus cut
    time.sleep(0.5)
    _ip('-n', sim, 'link', 'set', link, 'up')
    out, _ = proc.communicate(timeout=240)
    assert proc.returncode == 0, out[-4000:]           # --check: every metric of the run passes
    digest = re.search(r'truth digest (\w+)', out)
    assert digest, out[-3000:]
    assert digest.group(1) == record_run(load_run(RUN), None, DURATION, seed=SEED)[2], out[-3000:]
