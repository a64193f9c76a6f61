"""Drive it and watch it: the live Foxglove view, bags read by the official mcap reader, the
scene of a bag, the layout, drive.py with a scripted joystick, and the command-line tool."""
import base64
import json
import pathlib
import subprocess
import sys
import threading

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2._dynamic import generate_dynamic
from mcap_ros2.decoder import DecoderFactory

from mecant_bringup import analysis as A
from mecant_bringup.cli import main as cli
from mecant_bringup.graph import MachineGraph, record_run
from mecant_bringup.runs import load_run
from mecant_bringup.scene_bag import scene_from_bag
from mecant_bringup.view import SCENE_TOPICS, ViewBridge, ViewClient, layout_topics
from mecant_config import params as P

ROOT = pathlib.Path(__file__).resolve().parents[1]


def protobuf_class(schema_b64: str, name: str):
    """The message class of ``name`` from a Foxglove channel's protobuf FileDescriptorSet."""
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
    pool = descriptor_pool.DescriptorPool()
    for f in descriptor_pb2.FileDescriptorSet.FromString(base64.b64decode(schema_b64)).file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(name))


def watch(seconds: float, topics):
    """walk_flat in one process with the bridge; a client subscribed to ``topics`` (None: no client)."""
    with MachineGraph(run=load_run('walk_flat')) as g:
        bridge = ViewBridge(g.helper('view'), P.load(), port=0, terrain=g.sim.sim.terrain)
        client = ViewClient(f'ws://127.0.0.1:{bridge.port}', topics) if topics is not None else None
        try:
            g.spin_for(1.0)                                   # discovery and subscription
            g.run(seconds, real_time_factor=2.0)
        finally:
            if client is not None:
                client.close()
            bridge.close()
    return bridge, client


def test_a_viewer_gets_the_scene_and_a_mecant_msgs_topic_and_decodes_both():
    bridge, client = watch(3.0, ['/scene', '/leg_3/state', '/view/feet'])
    assert client.error is None
    assert {'/leg_3/state', '/body/state', '/sim/truth/odom'} <= bridge.subscribed    # the scene's, and the asked
    assert '/leg_3/sensors' not in bridge.subscribed and '/imu' not in bridge.subscribed
    channels = {c['topic']: c for c in client.channels.values()}
    scene_ch, leg_ch = channels['/scene'], channels['/leg_3/state']
    assert scene_ch['schemaName'] == 'foxglove.SceneUpdate'
    assert (leg_ch['encoding'], leg_ch['schemaEncoding'], leg_ch['schemaName']) == \
        ('cdr', 'ros2msg', 'mecant_msgs/msg/LegState')
    scenes = client.by_topic('/scene')
    assert len(scenes) >= 10
    update = protobuf_class(scene_ch['schema'], 'foxglove.SceneUpdate').FromString(scenes[-1][1])
    entities = {e.id: e for e in update.entities}
    assert {'body', 'legs', 'foot_forces', 'support'} <= set(entities)
    assert len(entities['legs'].lines) == 6 and len(entities['foot_forces'].arrows) >= 6
    decode = generate_dynamic(leg_ch['schemaName'], leg_ch['schema'])[leg_ch['schemaName']]
    states = [decode(data) for _, data in client.by_topic('/leg_3/state')]
    assert len(states) >= 40 and all(s.leg_id == 3 for s in states)
    assert np.isfinite([states[-1].foot_position.x, states[-1].foot_position.z]).all()
    feet = json.loads(client.by_topic('/view/feet')[-1][1])
    assert set(feet) == {f'leg_{i}' for i in range(1, 7)} and feet['leg_3']['normal'] > 500.0


def test_without_a_viewer_the_bridge_subscribes_to_nothing_and_encodes_nothing():
    bridge, _ = watch(1.0, None)
    assert bridge.forwarded == 0 and bridge.scenes == 0 and bridge.subscribed == set()
    assert '/leg_3/state' in bridge.channels          # advertised all the same


def test_the_layout_shows_topics_the_view_serves():
    path = ROOT / 'docs' / 'foxglove' / 'mecant.json'
    served = set(SCENE_TOPICS) | {'/diagnostics', '/body/state'} | \
        {f'/leg_{i}/{k}' for i in range(1, 7) for k in ('state', 'command')}
    shown = layout_topics(path)
    assert {'/scene', '/view/attitude', '/view/feet', '/diagnostics', '/leg_6/command'} <= shown <= served
    layout = json.loads(path.read_text())
    assert sum(len(c.get('paths', [])) for c in layout['configById'].values()) >= 20


def test_a_recorded_bag_reads_with_the_mcap_reader_and_gets_its_scene(tmp_path):
    bag = tmp_path / 'bag'
    record_run(load_run('walk_flat'), bag, 3.0)
    counts = A.read_bag(bag).topics
    [mcap] = bag.glob('*.mcap')
    with mcap.open('rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        got, legs = {}, []
        for schema, channel, _, m in reader.iter_decoded_messages():
            got[channel.topic] = got.get(channel.topic, 0) + 1
            if channel.topic == '/leg_2/state':
                legs.append(m)
    assert got == counts
    assert legs and legs[-1].leg_id == 2 and legs[-1].foot_position.y < -0.9
    n = scene_from_bag(bag, bag / 'scene.mcap', P.load())
    with (bag / 'scene.mcap').open('rb') as f:
        summary = make_reader(f).get_summary()
    by_topic = {c.topic: summary.statistics.channel_message_counts[c.id] for c in summary.channels.values()}
    assert n >= 25 and by_topic['/scene'] == n and by_topic['/tf'] == n
    assert {s.name for s in summary.schemas.values()} >= {'foxglove.SceneUpdate', 'foxglove.FrameTransforms'}


@pytest.mark.parametrize('mode', [[], ['--processes']], ids=['one process', 'processes'])
def test_drive_walks_the_machine_from_its_radio_buttons(tmp_path, mode):
    """The script's time starts once the body controller answers (with processes, a second or more
    after the start), so the radio's walk button is heard."""
    script = tmp_path / 'joy.yaml'
    script.write_text('- {t: 0.0, axes: [0, 0, 0, 0], buttons: [0, 0, 0, 0, 0, 0, 0]}\n'
                      '- {t: 1.0, axes: [0, 0, 0, 0], buttons: [0, 0, 0, 1, 0, 0, 0]}\n'      # walk
                      '- {t: 1.3, axes: [0, 0, 0, 0], buttons: [0, 0, 0, 0, 0, 0, 0]}\n'
                      '- {t: 1.6, axes: [0, 0.5, 0, 0], buttons: [0, 0, 0, 0, 1, 0, 0]}\n'    # dead-man, forward
                      '- {t: 6.5, axes: [0, 0, 0, 0], buttons: [0, 0, 0, 0, 0, 0, 0]}\n')
    bag = tmp_path / 'bag'
    r = subprocess.run([sys.executable, str(ROOT / 'scripts' / 'drive.py'), '--script', str(script), '--bag', str(bag),
                        '--duration', '7', *mode], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    assert 'radio: mode walk: ok' in r.stderr
    s = A.read_bag(bag)
    assert s.xy[-1][0] - s.xy[0][0] > 0.1                 # walked forward
    assert s.body_t[-1] > 6.0


def test_the_command_line_tool_calls_the_services_and_reads_the_topics(capfd):
    with MachineGraph() as g:
        # the graph outlives the calls even on a loaded machine (each call discovers the graph anew)
        worker = threading.Thread(target=g.run, args=(25.0,), kwargs={'real_time_factor': 1.0})
        worker.start()
        try:
            d = ['--domain', str(g.domain_id)]
            assert cli([*d, 'set-mode', 'motion']) == 0
            assert 'mode motion' in capfd.readouterr().out
            assert cli([*d, 'echo', '/body/state']) == 0          # while the graph runs
            assert 'mode: 1' in capfd.readouterr().out
            assert cli([*d, 'set-altitude', '5.0']) == 1
            assert 'outside' in capfd.readouterr().err
            assert cli([*d, 'lift-legs', '9']) == 1
            assert 'unknown leg id 9' in capfd.readouterr().err
            assert cli([*d, 'topics']) == 0
            assert '/body/state  [mecant_msgs/msg/BodyState]' in capfd.readouterr().out
        finally:
            worker.join()
    with pytest.raises(SystemExit):
        cli(['sim-event', 'push', '1', '2'])                 # three force components needed
