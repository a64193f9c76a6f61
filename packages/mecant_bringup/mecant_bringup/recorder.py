"""Record ROS topics to rosbag2 bags (MCAP) with the ``rosbags`` library, losing nothing.

:class:`BagRecorder` subscribes with ``raw=True`` and writes the CDR bytes as
they arrive (no re-serialisation), stamped with the node's clock (sim time
under ``use_sim_time``). Custom ``mecant_msgs`` types are registered from
their ``.msg`` files so the bag carries their definitions.

Nothing received is lost:

* :meth:`close` (called on Ctrl-C / SIGTERM by ``scripts/record.py`` and by
  the scenario runner) finishes the bag: ``metadata.yaml`` and the MCAP
  summary;
* the pending MCAP chunk is written and flushed every ``flush_period``
  seconds of wall time, so after a SIGKILL the file holds every flushed
  chunk, and :func:`recover` rebuilds a readable bag from them;
* ``split`` starts a new bag every so many seconds, bounding what any crash
  can cost to one split.

Messages the middleware reports lost (QoS ``message_lost`` events) are
counted per topic in :attr:`lost`.
"""
from __future__ import annotations

import pathlib
import struct
import time
from dataclasses import dataclass, field

from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy
from rosbags.rosbag2 import Writer
from rosbags.rosbag2.enums import StoragePlugin

from .bagtypes import typestore

__all__ = ['BagRecorder', 'recover', 'typestore']


@dataclass
class _Topic:
    connection: object
    count: int = 0


@dataclass
class BagRecorder:
    """Record ``topics`` (None: every topic seen, rescanned every second) into ``path``."""

    node: Node
    path: pathlib.Path
    topics: list[str] | None = None
    split: float = 0.0              # [s] wall seconds per bag (0: one bag)
    flush_period: float = 1.0       # [s] wall seconds between chunk flushes
    lost: dict[str, int] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)

    def __post_init__(self):
        self.path = pathlib.Path(self.path)
        self.store = typestore()
        self._subs = {}
        self._writer = None
        self._conns: dict[str, object] = {}
        self._types: dict[str, str] = {}
        self._index = 0
        self.bags: list[pathlib.Path] = []
        self._open()
        self._last_flush = self._opened = time.monotonic()
        self.scan()
        self.node.create_timer(1.0, self.scan, clock=_steady())

    # -- bag files ----------------------------------------------------------
    def _open(self):
        path = self.path if not self.split else self.path / f'{self.path.name}_{self._index:03d}'
        if self.split:
            self.path.mkdir(parents=True, exist_ok=True)
        self._writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self._conns = {}
        self.bags.append(path)

    def _connection(self, topic: str):
        conn = self._conns.get(topic)
        if conn is None:
            conn = self._writer.add_connection(topic, self._types[topic], typestore=self.store)
            self._conns[topic] = conn
        return conn

    def _maintain(self):
        now = time.monotonic()
        if self.split and now - self._opened >= self.split:
            self._writer.close()
            self._index += 1
            self._open()
            self._opened = now
        elif now - self._last_flush >= self.flush_period:
            storage = self._writer.storage
            storage.close_chunk()            # pending messages to disk: a SIGKILL loses at most this period
            storage.bio.flush()
            self._last_flush = now

    # -- subscriptions ------------------------------------------------------
    def scan(self):
        """Subscribe to the topics (of ``topics``, or all) that have appeared since the last scan."""
        for topic, types in self.node.get_topic_names_and_types():
            if topic in self._subs or (self.topics is not None and topic not in self.topics):
                continue
            msgtype = types[0]
            try:
                cls = get_message(msgtype)
                self.store.types[msgtype]   # noqa: B018 - must be known to write its definition
            except (KeyError, AttributeError, ModuleNotFoundError, ValueError):
                self.node.get_logger().warn(f'record: {topic} has unknown type {msgtype}; skipped',
                                            throttle_duration_sec=10.0)
                continue
            pubs = self.node.get_publishers_info_by_topic(topic)
            if not pubs:          # only subscribers so far: wait for a publisher, whose QoS decides
                continue
            best_effort = any(p.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT for p in pubs)
            latched = pubs and all(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in pubs)
            qos = QoSProfile(depth=200, reliability=ReliabilityPolicy.BEST_EFFORT if best_effort
                             else ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            self._types[topic] = msgtype
            self.lost[topic] = 0
            self.counts[topic] = 0
            events = SubscriptionEventCallbacks(message_lost=lambda info, t=topic: self._lost(t, info))
            try:
                self._subs[topic] = self.node.create_subscription(
                    cls, topic, lambda data, t=topic: self._write(t, data), qos, raw=True, event_callbacks=events)
            except Exception:   # message_lost not supported by this RMW
                self._subs[topic] = self.node.create_subscription(
                    cls, topic, lambda data, t=topic: self._write(t, data), qos, raw=True)
        if self._writer is not None:
            self._maintain()

    def _lost(self, topic, info):
        self.lost[topic] += int(getattr(info, 'total_count_change', 1))

    def _write(self, topic: str, data: bytes):
        if self._writer is None:
            return
        stamp = self.node.get_clock().now().nanoseconds
        self._writer.write(self._connection(topic), stamp, data)
        self.counts[topic] += 1

    def close(self) -> list[pathlib.Path]:
        """Finish the bag(s); returns their paths."""
        for sub in self._subs.values():
            self.node.destroy_subscription(sub)
        self._subs.clear()
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        return self.bags


def get_message(msgtype: str):
    """The Python class of ``pkg/msg/Type`` (rosidl_runtime_py is not in the PyPI wheels)."""
    import importlib
    pkg, kind, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{pkg}.{kind}'), name)


def _steady():
    from rclpy.clock import Clock, ClockType
    return Clock(clock_type=ClockType.STEADY_TIME)


# -- recovery of a bag whose writer was killed ----------------------------------
def _str(buf, i):
    n = struct.unpack_from('<I', buf, i)[0]
    return buf[i + 4:i + 4 + n].decode(), i + 4 + n


def _records(buf, i, end):
    while i + 9 <= end:
        op, length = struct.unpack_from('<BQ', buf, i)
        if i + 9 + length > end:
            return                      # truncated record: the crash point
        yield op, buf[i + 9:i + 9 + length]
        i += 9 + length


def recover(mcap: pathlib.Path, out: pathlib.Path) -> int:
    """Rebuild a readable bag ``out`` from the complete chunks of a killed writer's ``.mcap``.

    Returns the number of messages recovered.
    """
    buf = pathlib.Path(mcap).read_bytes()
    if not buf.startswith(b'\x89MCAP0\r\n'):
        raise ValueError(f'{mcap}: not an MCAP file')
    schemas, channels, messages = {}, {}, []
    for op, body in _records(buf, 8, len(buf)):
        if op != 0x06:                  # only chunks hold data in rosbags' MCAP files
            continue
        j = 8 + 8 + 8 + 4
        compression, j = _str(body, j)
        size = struct.unpack_from('<Q', body, j)[0]
        data = body[j + 8:j + 8 + size]
        if compression == 'zstd':
            import zstandard
            data = zstandard.ZstdDecompressor().decompress(data)
        for rop, rec in _records(data, 0, len(data)):
            if rop == 0x03:
                sid = struct.unpack_from('<H', rec, 0)[0]
                name, k = _str(rec, 2)
                _enc, k = _str(rec, k)
                n = struct.unpack_from('<I', rec, k)[0]
                schemas[sid] = (name, rec[k + 4:k + 4 + n].decode())
            elif rop == 0x04:
                cid, sid = struct.unpack_from('<HH', rec, 0)
                topic, _ = _str(rec, 4)
                channels[cid] = (topic, sid)
            elif rop == 0x05:
                cid, _seq, log_time, _pub = struct.unpack_from('<HIQQ', rec, 0)
                messages.append((cid, log_time, bytes(rec[22:])))
    writer = Writer(out, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    conns = {}
    for cid, (topic, sid) in channels.items():
        name, _msgdef = schemas[sid]
        conns[cid] = writer.add_connection(topic, name, typestore=typestore())
    for cid, stamp, data in messages:
        if cid in conns:
            writer.write(conns[cid], stamp, data)
    writer.close()
    return len(messages)
