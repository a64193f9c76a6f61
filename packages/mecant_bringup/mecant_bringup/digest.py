"""A digest of the simulator's truth: one hash per run that says whether two runs computed the same.

Every ``/sim/truth/*`` stream (odometry, the six feet's forces, the
sinkage) is hashed in order, message by message, over the exact float64
values the messages carry (with the stamp where the message has one);
:func:`combine` joins the streams into one hex digest. :class:`TruthDigest`
takes the values directly (the offline runner), :func:`listen` takes them
from the topics (one process, one process per node).
"""
from __future__ import annotations

import hashlib
import struct

__all__ = ['TruthDigest', 'TRUTH_TOPICS', 'listen', 'offline_digest']

TRUTH_TOPICS = ('/sim/truth/odom', *(f'/sim/truth/leg_{i}/foot_force' for i in range(1, 7)), '/sim/truth/sinkage')


class TruthDigest:
    """The truth streams as they arrive, hashed up to a chosen instant."""

    def __init__(self):
        self.records: dict[str, list[tuple[int | None, bytes]]] = {topic: [] for topic in TRUTH_TOPICS}

    def add(self, topic: str, stamp: int | None, values) -> None:
        values = [float(v) for v in values]
        head = b'' if stamp is None else struct.pack('<q', stamp)
        self.records[topic].append((stamp, head + struct.pack(f'<{len(values)}d', *values)))

    def add_truth(self, stamp: int, truth) -> None:
        """One sample of :class:`mecant_sim.simulation.Truth`, as the simulator node publishes it."""
        self.add(TRUTH_TOPICS[0], stamp, [*truth.position, *truth.orientation, *truth.velocity,
                                          *truth.angular_velocity])
        for i in range(6):
            self.add(TRUTH_TOPICS[1 + i], stamp, truth.foot_force[i])
        self.add(TRUTH_TOPICS[7], None, truth.sinkage)

    @property
    def samples(self) -> int:
        """Samples complete on every stream."""
        return min(len(r) for r in self.records.values())

    def hexdigest(self, until: int | None = None) -> str:
        """One digest of every stream's messages stamped at or before ``until`` [ns] (all: None).
        The sinkage has no stamp: its first messages, as many as the odometry's, count."""
        kept = {t: [b for stamp, b in r if until is None or stamp is None or stamp <= until]
                for t, r in self.records.items()}
        kept[TRUTH_TOPICS[7]] = kept[TRUTH_TOPICS[7]][:len(kept[TRUTH_TOPICS[0]])]
        h = hashlib.sha256()
        for topic in TRUTH_TOPICS:
            h.update(f'{topic}:{len(kept[topic])}:'.encode())
            for b in kept[topic]:
                h.update(b)
        return h.hexdigest()[:16]


def listen(node) -> TruthDigest:
    """Subscribe ``node`` to the truth topics (reliable, every message) and hash what arrives."""
    from nav_msgs.msg import Odometry
    from geometry_msgs.msg import WrenchStamped
    from std_msgs.msg import Float64MultiArray
    from mecant_config.ros_params import lockstep_qos
    from mecant_config.timing import stamp_ns
    d = TruthDigest()
    qos = lockstep_qos(depth=1000)

    def odom(m):
        pose, tw = m.pose.pose, m.twist.twist
        d.add(TRUTH_TOPICS[0], stamp_ns(m.header.stamp), [
            pose.position.x, pose.position.y, pose.position.z, pose.orientation.x, pose.orientation.y,
            pose.orientation.z, pose.orientation.w, tw.linear.x, tw.linear.y, tw.linear.z,
            tw.angular.x, tw.angular.y, tw.angular.z])

    node.create_subscription(Odometry, TRUTH_TOPICS[0], odom, qos)
    for i in range(6):
        node.create_subscription(WrenchStamped, TRUTH_TOPICS[1 + i], lambda m, topic=TRUTH_TOPICS[1 + i]: d.add(
            topic, stamp_ns(m.header.stamp), [m.wrench.force.x, m.wrench.force.y, m.wrench.force.z]), qos)
    node.create_subscription(Float64MultiArray, TRUTH_TOPICS[7], lambda m: d.add(TRUTH_TOPICS[7], None, m.data), qos)
    return d


def offline_digest(run, duration: float, *, seed: int = 0, overrides: dict | None = None) -> str:
    """The truth digest of ``run`` played ``duration`` s by the offline runner."""
    from .offline import play
    return play(run, duration, seed=seed, overrides=overrides)[0]
