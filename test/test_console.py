"""Clean start and stop: every console script and script answers --help at once; nodes stop on
SIGINT/SIGTERM soon whatever their clock, and sleep while they wait for it; each leg node is
named after its leg."""
import os
import pathlib
import resource
import shutil
import signal
import subprocess
import sys
import time

import pytest

REPO = pathlib.Path(__file__).resolve().parents[1]
CONSOLE = ['leg_controller', 'body_controller', 'mecant_sim']


def console(name: str) -> str:
    """The console script on PATH (tools/env.sh puts the packages' script folders there)."""
    path = shutil.which(name)
    assert path, f'{name}: not on PATH; source tools/env.sh (or the venv) first'
    return path
SCRIPTS = sorted(p.name for p in (REPO / 'scripts').glob('*.py'))


@pytest.mark.parametrize('argv', [[c] for c in CONSOLE] +
                         [[sys.executable, str(REPO / 'scripts' / s)] for s in SCRIPTS], ids=CONSOLE + SCRIPTS)
def test_help_prints_the_usage_and_exits_at_once(argv):
    """Judged on the CPU the child used (about 2 s for a script importing matplotlib), which the
    parallel suite's load does not stretch as it stretches wall time; a node that spins instead
    burns CPU until the timeout."""
    argv = [console(argv[0]), *argv[1:]] if argv[0] in CONSOLE else argv
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run([*argv, '--help'], capture_output=True, text=True, timeout=60, cwd=REPO)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    assert done.returncode == 0, done.stderr[-2000:]
    assert 'usage' in done.stdout.lower(), done.stdout[:500]
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    assert cpu < 8.0, f'--help used {cpu:.1f} s of CPU'


def wait_for_node(domain_id: int, name: str, timeout: float = 60.0) -> None:
    """Until a node called ``name`` is in the ROS graph of ``domain_id``: up and spinning."""
    import rclpy
    from rclpy.context import Context
    from rclpy.node import Node
    ctx = Context()
    rclpy.init(context=ctx, domain_id=domain_id)
    probe = Node('up_probe', context=ctx)
    try:
        end = time.monotonic() + timeout
        while name not in probe.get_node_names():
            assert time.monotonic() < end, f'{name} did not come up in {timeout:g} s'
            time.sleep(0.2)
    finally:
        probe.destroy_node()
        rclpy.try_shutdown(context=ctx)
    time.sleep(1.0)                                   # and past its first callbacks


# A node stops within 0.3 s (the simulator, which releases PyBullet and the middleware, within 1 s)
# on a quiet machine; while the rest of the suite loads both cores up to 2.2 s was measured here and
# 1.5 s for the body controller on CI. The bound, 3 s for every node, tells stopping from hanging.
STOP_WITHIN = 3.0


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
@pytest.mark.parametrize('clock', ['wall', 'sim time, no /clock'])
def test_a_leg_controller_stops_soon_whatever_its_clock(mecant_processes, sig, clock):
    args = ['-p', 'leg_id:=2', *(['-p', 'use_sim_time:=true'] if clock != 'wall' else [])]
    proc = mecant_processes.start('leg', [console('leg_controller'), '--ros-args', *args])
    wait_for_node(mecant_processes.domain_id, 'leg_2_controller')
    assert proc.poll() is None
    t0 = time.monotonic()
    proc.send_signal(sig)
    proc.wait(timeout=10.0)
    assert time.monotonic() - t0 <= STOP_WITHIN
    out = mecant_processes.stop('leg')
    assert 'Traceback' not in out and 'FATAL' not in out, out[-2000:]


@pytest.mark.parametrize('script, node, args', [
    ('body_controller', 'body_controller', ['-p', 'use_sim_time:=true']),
    ('mecant_sim', 'mecant_sim', ['-p', 'scenario:=flat'])])
def test_the_body_controller_and_the_simulator_stop_soon_after_sigterm(mecant_processes, script, node, args):
    proc = mecant_processes.start(script, [console(script), '--ros-args', *args])
    wait_for_node(mecant_processes.domain_id, node)
    assert proc.poll() is None
    t0 = time.monotonic()
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=10.0)
    assert time.monotonic() - t0 <= STOP_WITHIN
    out = mecant_processes.stop(script)
    assert 'Traceback' not in out and 'FATAL' not in out, out[-2000:]


def test_each_leg_node_is_named_after_its_leg(mecant_processes):
    import rclpy
    from rclpy.context import Context
    from rclpy.node import Node
    mecant_processes.start('leg', [console('leg_controller'), '--ros-args', '-p', 'leg_id:=3'])
    mecant_processes.start('legs', [console('leg_controller'), '--all'])
    ctx = Context()
    rclpy.init(context=ctx, domain_id=mecant_processes.domain_id)
    node = Node('name_probe', context=ctx)
    try:
        want = {'leg_3_controller'} | {f'leg_{i}_controller' for i in range(1, 7)}
        end = time.monotonic() + 20.0
        names = []
        while time.monotonic() < end:
            names = node.get_node_names()
            if want <= set(names):
                break
            time.sleep(0.2)
        assert want <= set(names), names
        assert 'leg_controller' not in names
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)


def _cpu_seconds(pid: int) -> float:
    """User + system CPU of process ``pid`` so far [s] (Linux /proc)."""
    fields = pathlib.Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


@pytest.mark.skipif(not pathlib.Path('/proc/self/stat').exists(), reason='needs Linux /proc')
def test_a_controller_waiting_for_its_clock_uses_no_cpu(mecant_processes):
    """Under use_sim_time with no /clock yet, a controller process's executor sleeps: no busy spin."""
    procs = {name: mecant_processes.start(name, [console(name), '--ros-args', '-p', 'use_sim_time:=true', *args])
             for name, args in (('leg_controller', ['-p', 'leg_id:=4']), ('body_controller', []))}
    wait_for_node(mecant_processes.domain_id, 'leg_4_controller')
    wait_for_node(mecant_processes.domain_id, 'body_controller')
    before = {name: _cpu_seconds(p.pid) for name, p in procs.items()}
    time.sleep(2.0)
    used = {name: _cpu_seconds(p.pid) - before[name] for name, p in procs.items()}
    assert all(v < 0.4 for v in used.values()), f'CPU seconds in 2 s of waiting: {used}'
