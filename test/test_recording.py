"""Recording: bags are readable after Ctrl-C, recoverable after SIGKILL, and carry custom types."""
import pathlib
import signal
import subprocess
import sys
import time

import pytest
from rosbags.rosbag2 import Reader
from std_msgs.msg import String

from mecant_bringup.testing import isolated_env, lease_domain
from mecant_bringup.recorder import BagRecorder, typestore
from mecant_msgs.msg import LegState

SCRIPTS = pathlib.Path(__file__).resolve().parents[1] / 'scripts'


def read_all(path):
    store, out = typestore(), []
    with Reader(path) as r:
        for c, t, raw in r.messages():
            out.append((c.topic, store.deserialize_cdr(raw, c.msgtype)))
    return out


def test_in_process_recorder_writes_custom_types_unchanged(mecant_nodes, tmp_path):
    graph = mecant_nodes
    node = graph.node('rec')
    pub = node.create_publisher(LegState, 'leg_3/state', 10)
    rec = BagRecorder(node, tmp_path / 'bag', ['/leg_3/state'])
    graph.spin(0.3)
    rec.scan()
    graph.spin(0.3)
    for k in range(20):
        pub.publish(LegState(leg_id=3, fault=k % 5, actuator_force=[1.0, float(k), 3.0]))
        graph.spin(0.01)
    graph.spin(0.3)
    rec.close()
    msgs = read_all(tmp_path / 'bag')
    assert len(msgs) == 20 and msgs[-1][0] == '/leg_3/state'
    assert msgs[-1][1].actuator_force[1] == 19.0 and msgs[-1][1].leg_id == 3


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGKILL])
def test_a_recording_survives_its_recorder_being_stopped(tmp_path, sig):
    import rclpy
    from rclpy.context import Context
    lease = lease_domain()
    domain, env = lease.domain_id, isolated_env(lease.domain_id)
    bag = tmp_path / 'run'
    proc = subprocess.Popen([sys.executable, str(SCRIPTS / 'record.py'), str(bag), '/chatter'], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    ctx = Context()
    rclpy.init(context=ctx, domain_id=domain)
    node = rclpy.create_node('talker', context=ctx)
    pub = node.create_publisher(String, '/chatter', 10)
    try:
        deadline = time.monotonic() + 20
        while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert pub.get_subscription_count() > 0, 'recorder never subscribed'
        time.sleep(0.5)                       # matched is not yet connected both ways on a loaded machine
        sent = 0
        for k in range(60):
            pub.publish(String(data=f'msg {k}'))
            sent += 1
            time.sleep(0.05)
        time.sleep(2.5)                       # > two flush periods after the last message
        proc.send_signal(sig)
        out, _ = proc.communicate(timeout=20)
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
        lease.release()
    if sig == signal.SIGINT:
        assert '/chatter' in out and 'recorded' in out
        got = read_all(bag)
    else:
        assert not (bag / 'metadata.yaml').exists()        # killed: the bag was never finished
        res = subprocess.run([sys.executable, str(SCRIPTS / 'record.py'), '--recover', str(bag)], env=env,
                             capture_output=True, text=True, timeout=60)
        assert res.returncode == 0, res.stdout + res.stderr
        got = read_all(bag.with_name('run_recovered'))
    assert [m.data for _, m in got] == [f'msg {k}' for k in range(sent)]
