"""The live view: a Foxglove WebSocket server that forwards the graph's topics and adds the 3D scene.

:class:`ViewBridge` runs on a helper node of the graph. Every ROS topic it
discovers is forwarded as it is: the serialized CDR bytes of a raw
subscription, under a channel whose schema is the ROS 2 message definition
(``ros2msg``, from the typestore of :mod:`mecant_bringup.bagtypes`, so
``mecant_msgs`` decode in Foxglove too). On top it publishes, at
``rate`` Hz of wall time, the scene of :class:`mecant_bringup.scene.MachineView`
on ``/scene`` (``foxglove.SceneUpdate``), its frames on ``/tf``
(``foxglove.FrameTransforms``) and the layout's plot records on
``/view/attitude`` and ``/view/feet`` (JSON).

Nothing is done for nobody: every topic is advertised, but the bridge
subscribes to a ROS topic only while a viewer subscribes to its channel (or,
for the scene's state topics, to the scene, its frames or plots), and builds
the scene only then, from the latest message of each state topic; the
subscriptions follow the viewers' every 0.25 s. The server is foxglove-sdk's (the maintained Foxglove
SDK, a Rust server: serialization and sockets do not run on the Python
interpreter the graph shares); it listens on localhost unless told
otherwise.

:class:`ViewClient` is a minimal client of the Foxglove WebSocket protocol
(subscribe, receive message data) for tests and ``bench_graph.py --view``.
"""
from __future__ import annotations

import asyncio
import json
import pathlib
import struct
import threading
import time

import foxglove
from foxglove import Channel, Schema
from rclpy.clock import Clock, ClockType
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message


from .bagtypes import typestore
from .recorder import get_message
from .scene import STATE_TOPICS, MachineView, update_from, view_channels

__all__ = ['ViewBridge', 'ViewClient', 'SCENE_TOPICS', 'start_view', 'address', 'layout_topics']

SCENE_TOPICS = ('/scene', '/tf', '/view/attitude', '/view/feet')


class ViewBridge:
    """Forwards the graph's topics to a Foxglove WebSocket server and adds the machine's scene."""

    def __init__(self, node, p: dict, *, host: str = '127.0.0.1', port: int = 8765, rate: float = 10.0,
                 terrain=None, topics: list[str] | None = None):
        self.node, self.topics = node, topics
        self.view = MachineView(p, terrain)
        self.ctx = foxglove.Context()
        self.server = foxglove.start_server(name='mecant', host=host, port=port, context=self.ctx)
        self.port = self.server.port
        self.store = typestore()
        self.channels: dict[str, tuple[Channel, type]] = {}     # topic -> (channel, message class)
        self._subs: dict[str, object] = {}                       # topic -> ROS subscription, while needed
        self._unknown: set[str] = set()
        self._latest: dict[str, tuple[type, bytes]] = {}          # state topic -> its latest message, raw
        self.scene_channel, self.tf_channel, self.plot_channels = view_channels(self.ctx)
        self._terrain_sent = 0.0
        self.forwarded = 0          # messages handed to a viewer
        self.scenes = 0             # scenes built
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        node.create_timer(1.0, self.scan, clock=steady)
        node.create_timer(0.25, self.follow_viewers, clock=steady)
        node.create_timer(1.0 / rate, self.publish_scene, clock=steady)
        self.scan()

    def close(self) -> None:
        self.server.stop()

    @property
    def subscribed(self) -> set[str]:
        """The ROS topics the bridge subscribes to now (what its viewers need)."""
        return set(self._subs)

    @property
    def watched(self) -> bool:
        """A viewer subscribes to the scene, its frames or its plots."""
        return self.scene_channel.has_sinks() or self.tf_channel.has_sinks() or \
            any(c.has_sinks() for c in self.plot_channels.values())

    def scan(self) -> None:
        """Advertise the topics that appeared since the last scan."""
        for topic, types in self.node.get_topic_names_and_types():
            if topic in self.channels or topic in self._unknown or topic in SCENE_TOPICS or \
                    (self.topics is not None and topic not in self.topics):
                continue
            msgtype = types[0]
            try:
                cls = get_message(msgtype)
                definition, _ = self.store.generate_msgdef(msgtype, ros_version=2)
            except (KeyError, AttributeError, ModuleNotFoundError, ValueError):
                self.node.get_logger().warn(f'view: {topic} has unknown type {msgtype}; not forwarded')
                self._unknown.add(topic)
                continue
            self.channels[topic] = (Channel(topic, schema=Schema(name=msgtype, encoding='ros2msg',
                                                                 data=definition.encode()),
                                            message_encoding='cdr', context=self.ctx), cls)

    def follow_viewers(self) -> None:
        """Subscribe to the ROS topics a viewer needs now, and to no other."""
        watched = self.watched
        for topic, (ch, cls) in self.channels.items():
            need = ch.has_sinks() or (watched and topic in STATE_TOPICS)
            if need and topic not in self._subs:
                qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
                self._subs[topic] = self.node.create_subscription(
                    cls, topic, lambda raw, topic=topic, ch=ch, cls=cls: self._on_message(topic, ch, cls, raw), qos,
                    raw=True)
            elif not need and topic in self._subs:
                self.node.destroy_subscription(self._subs.pop(topic))

    def _now(self) -> int:
        return self.node.get_clock().now().nanoseconds

    def _on_message(self, topic: str, ch: Channel, cls, raw: bytes) -> None:
        if ch.has_sinks():
            ch.log(bytes(raw), log_time=self._now())
            self.forwarded += 1
        if topic in STATE_TOPICS:
            self._latest[topic] = (cls, raw)       # deserialized at the next scene, the latest only

    def publish_scene(self) -> None:
        if not self.watched:
            return
        for topic, (cls, raw) in self._latest.items():
            update_from(self.view, topic, deserialize_message(raw, cls))
        self._latest.clear()
        now = self._now()
        terrain = time.monotonic() - self._terrain_sent > 5.0       # the terrain (big, static) every 5 s
        if terrain:
            self._terrain_sent = time.monotonic()
        self.scene_channel.log(self.view.scene(now, terrain=terrain), log_time=now)
        self.scenes += 1
        self.tf_channel.log(self.view.frames(now), log_time=now)
        for topic, record in self.view.plots().items():
            self.plot_channels[topic].log(json.dumps(record), log_time=now)


def layout_topics(path) -> set[str]:
    """The topics a Foxglove layout file shows: its plots' paths, its 3D panel's topics, the
    diagnostics panel's."""
    d = json.loads(pathlib.Path(path).read_text())
    out = set()
    for cfg in d['configById'].values():
        out |= {p['value'].split('.')[0] for p in cfg.get('paths', [])}
        out |= set(cfg.get('topics', {}))
        if 'topicToRender' in cfg:
            out.add(cfg['topicToRender'])
    return out


def address(text: str) -> tuple[str, int]:
    """``PORT`` or ``HOST:PORT`` -> (host, port); localhost by default."""
    host, _, port = text.rpartition(':')
    if not port.isdigit() or not 0 <= int(port) < 65536:
        raise ValueError(f'{text!r}: PORT or HOST:PORT, port 0-65535')
    return host or '127.0.0.1', int(port)


def start_view(node, p: dict, scenario: str, where: tuple[str, int]) -> ViewBridge:
    """A bridge on ``node`` for a run of ``scenario`` (its terrain drawn), listening on ``where``
    (host, port); says where to connect."""
    from mecant_sim.scenario import load_scenario
    bridge = ViewBridge(node, p, host=where[0], port=where[1], terrain=load_scenario(scenario).terrain)
    node.get_logger().info(f'live view: open Foxglove, connect to ws://{where[0]}:{bridge.port} '
                           f'(layout docs/foxglove/mecant.json)')
    return bridge


class ViewClient:
    """A Foxglove WebSocket client on its own thread: ``subscribe(topics)``, then :attr:`received`
    holds (topic, log time [ns], payload bytes) and :attr:`channels` the advertised channels."""

    def __init__(self, url: str, topics: list[str] | None = None, keep: bool = True):
        self.url, self.topics, self.keep = url, topics, keep
        self.channels: dict[int, dict] = {}
        self.received: list[tuple[str, int, bytes]] = []
        self.counts: dict[str, int] = {}
        self._subscribed: dict[int, str] = {}
        self._stop = threading.Event()
        self.error: BaseException | None = None
        self._thread = threading.Thread(target=lambda: asyncio.run(self._main()), daemon=True)
        self._thread.start()

    def close(self) -> None:
        self._stop.set()
        self._thread.join(5.0)

    def by_topic(self, topic: str) -> list[tuple[int, bytes]]:
        return [(t, data) for name, t, data in self.received if name == topic]

    async def _main(self) -> None:
        import websockets
        try:
            protocols = ['foxglove.sdk.v1', 'foxglove.websocket.v1']
            async with websockets.connect(self.url, subprotocols=protocols, max_size=None) as ws:
                next_id = 1
                while not self._stop.is_set():
                    try:
                        msg = await asyncio.wait_for(ws.recv(), 0.2)
                    except asyncio.TimeoutError:
                        continue
                    if isinstance(msg, str):
                        d = json.loads(msg)
                        if d.get('op') == 'advertise':
                            subs = []
                            for ch in d['channels']:
                                self.channels[ch['id']] = ch
                                if self.topics is None or ch['topic'] in self.topics:
                                    self._subscribed[next_id] = ch['topic']
                                    subs.append({'id': next_id, 'channelId': ch['id']})
                                    next_id += 1
                            if subs:
                                await ws.send(json.dumps({'op': 'subscribe', 'subscriptions': subs}))
                    elif msg[0] == 0x01:              # message data: op, subscription id, log time, payload
                        sub, t = struct.unpack_from('<IQ', msg, 1)
                        topic = self._subscribed.get(sub, '?')
                        self.counts[topic] = self.counts.get(topic, 0) + 1
                        if self.keep:
                            self.received.append((topic, t, bytes(msg[13:])))
        except Exception as exc:    # noqa: BLE001 - reported to the caller, not lost on the thread
            self.error = exc
