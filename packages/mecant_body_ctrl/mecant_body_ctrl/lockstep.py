"""The body controller's cycle instants in lockstep (no rclpy): which IMU sample, which leg
states and which operator input each cycle uses (:mod:`mecant_config.timing`). The body node
and the offline runner both ask :meth:`BodyLockstep.next`."""
from __future__ import annotations

from mecant_config.timing import Inbox, Transport, grids, to_ns

from .controller import LegInput, Operator

__all__ = ['BodyLockstep']

Attitude = tuple      # roll, pitch [rad], gyro [rad/s], the IMU's specific force [m/s^2] or None


class BodyLockstep:
    """Buffers the body's inputs and names the next cycle instant whose inputs are all there.

    With ``operator`` (a scripted operator in lockstep: the run driver) a cycle also waits
    for the operator's joystick message of the latest sample instant at or before it: the
    driver sends it once it has made that instant's service calls, so a cycle sees exactly
    the operator actions stamped at or before it.
    """

    def __init__(self, p: dict, operator: bool = False):
        self.grids = grids(p)
        self.inbox = Inbox(Transport(p))
        self.operator = operator
        self.joy_timeout = to_ns(p['body_control.joy_timeout'])
        self.k: int | None = None       # next cycle instant's index; set by the first IMU sample heard
        self.joys: list[tuple[int, Operator]] = []
        self.joy_through = -1            # stamp of the latest operator message received [ns]
        self.latest_imu = 0              # stamp of the latest IMU sample received [ns]
        self.waiting_for: tuple[str, int] | None = None

    def put_imu(self, stamp: int, attitude: Attitude) -> None:
        """An IMU sample; the first one heard sets the first cycle instant (a late start joins at
        the time it finds)."""
        if self.k is None:
            self.k = max(1, -(-stamp // self.grids['body'].period))
        self.latest_imu = max(self.latest_imu, stamp)
        self.inbox.put('sensor', 0, stamp, attitude)

    def put_leg(self, leg: int, stamp: int, state: LegInput) -> None:
        self.inbox.put('state', leg, stamp, state)

    def put_joy(self, stamp: int, operator: Operator | None) -> None:
        """An operator message (None: one that was refused, which still marks the time)."""
        self.inbox.absent.discard(('operator', 0))
        self.joy_through = max(self.joy_through, stamp)
        if operator is not None:
            self.joys = [*self.joys[-7:], (stamp, operator)]

    def operator_at(self, t: int) -> Operator:
        """The latest operator input stamped at or before ``t``; dead-man released when it is older
        than ``body_control.joy_timeout``."""
        for stamp, op in reversed(self.joys):
            if stamp <= t:
                if t - stamp > self.joy_timeout:
                    break
                return op
        return Operator()

    def next(self, give_up: bool = False) -> tuple[int, dict[int, LegInput], Attitude | None, Operator] | None:
        """(instant [ns], leg states, attitude, operator) of the next cycle, or None while an input
        it needs has not arrived (``waiting_for`` says which). ``give_up`` goes on without a
        missing leg state or operator message, never without the IMU sample: the simulator's
        samples are the time."""
        g, box = self.grids, self.inbox
        if self.k is None:
            self.waiting_for = ('sensor', 0)
            return None
        b = g['body'].at(self.k)
        ok, _, attitude = box.take('sensor', 0, g['sample'], b)
        if not ok:
            self.waiting_for = ('sensor', 0)
            return None
        legs = {}
        for i in range(1, 7):
            ok, _, state = box.take('state', i, g['servo'], b, give_up=give_up)
            if not ok:
                self.waiting_for = ('state', i)
                return None
            if state is not None:
                legs[i] = state
        last_sample = g['sample'].last(b)
        if (self.operator and last_sample is not None and self.joy_through < last_sample and not give_up
                and ('operator', 0) not in box.absent):
            self.waiting_for = ('operator', 0)
            return None
        self.waiting_for = None
        self.k += 1
        return b, legs, attitude, self.operator_at(b)
