"""One leg's servo instants in lockstep (no rclpy): which sensor sample and which body command
each servo cycle uses (:mod:`mecant_config.timing`). The leg node and the offline runner
both ask :meth:`LegLockstep.next`, so both run each cycle on the same inputs."""
from __future__ import annotations

from .leg import Command, Reading
from mecant_config.timing import Inbox, Transport, grids

__all__ = ['LegLockstep']


class LegLockstep:
    """Buffers a leg's inputs and names the next servo instant whose inputs are all there."""

    def __init__(self, p: dict, leg_id: int):
        self.leg = leg_id
        self.grids = grids(p)
        self.inbox = Inbox(Transport(p))
        self.k: int | None = None       # next servo instant's index; set by the first sample heard
        self.waiting_for: tuple[str, int] | None = None

    def put_reading(self, stamp: int, reading: Reading) -> None:
        """A sample; the first one heard sets the first servo instant (a node that starts late, or
        again, joins at the time it finds)."""
        if self.k is None:
            self.k = max(1, -(-stamp // self.grids['servo'].period))
        self.inbox.put('sensor', self.leg, stamp, reading)

    def put_command(self, stamp: int, command: Command) -> None:
        self.inbox.put('command', self.leg, stamp, command)

    def next(self, give_up: bool = False) -> tuple[int, Reading | None, Reading | None, Command | None] | None:
        """(instant [ns], reading, the reading one sample before it, command) of the next servo
        cycle, or None while an input it needs has not arrived (``waiting_for`` says which).
        ``give_up`` goes on without a missing command, never without the sample: the
        simulator's samples are the time.

        The cycle at ``s`` uses the latest sample that has reached the leg by ``s`` and the
        latest body command that reached it before ``s`` (a body cycle at the same instant
        runs on this cycle's state, 4.4)."""
        g, box = self.grids, self.inbox
        if self.k is None:
            self.waiting_for = ('sensor', self.leg)
            return None
        s = g['servo'].at(self.k)
        ok, rs, reading = box.take('sensor', self.leg, g['sample'], s)
        if not ok:
            self.waiting_for = ('sensor', self.leg)
            return None
        ok, _, command = box.take('command', self.leg, g['body'], s, strict=True, give_up=give_up)
        if not ok:
            self.waiting_for = ('command', self.leg)
            return None
        self.waiting_for = None
        self.k += 1
        earlier = box.get('sensor', self.leg, rs - g['sample'].period) if rs is not None else None
        return s, reading, earlier, command
