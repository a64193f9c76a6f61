"""Lockstep timing: instants on integer-nanosecond grids and the graph's transport delays (no rclpy).

Every controller of the graph works on a fixed grid of instants (sensor
samples every ``sim.sensor_period``, leg servos every
``leg_control.servo_period``, body cycles every ``body_control.period``;
the first instant of each is one period after zero). A message carries the
stamp of the instant it answers. In lockstep, the receiver of a hop uses,
at its own instant ``x``, the latest message of the sender's grid whose
stamp plus the hop's delay is at ``x`` or before (:meth:`Transport.latest`)
and waits until that message has arrived. Which input a computation uses is
therefore a function of the stamps and the configured delays alone, never
of the order in which callbacks happen to be served: one process, one
process per node and the offline runner compute the same thing.

Times are integer nanoseconds (:func:`to_ns`); seconds for the algorithms
are ``ns / 1e9`` (:func:`to_s`), the same float wherever it is computed.
"""
from __future__ import annotations

from dataclasses import dataclass

__all__ = ['NS', 'HOPS', 'delays', 'to_ns', 'to_s', 'stamp_ns', 'arrival_stamp', 'Grid', 'Transport', 'Inbox', 'Patience',
           'grids']

NS = 1_000_000_000
HOPS = ('sensor', 'valve', 'state', 'command')   # sim -> legs and body, leg -> valves, leg -> body, body -> leg
_MASK = (1 << 64) - 1


def delays(delay: float, hops=HOPS) -> dict[str, float]:
    """Parameter overrides delaying each of ``hops`` by ``delay`` [s]."""
    return {f'transport.{h}_delay': delay for h in hops}


def transport_delay(p: dict, hops) -> float:
    """The configured transport of ``hops`` in a row [s]: each hop's delay plus half its jitter (its mean)."""
    return sum(p[f'transport.{h}_delay'] + 0.5 * p[f'transport.{h}_jitter'] for h in hops)


def to_ns(seconds: float) -> int:
    """Seconds -> integer nanoseconds (rounded)."""
    return int(round(seconds * NS))


def to_s(ns: int) -> float:
    """Integer nanoseconds -> seconds: the one conversion every mode uses."""
    return ns / NS


def stamp_ns(stamp) -> int:
    """A builtin_interfaces/Time (anything with ``sec`` and ``nanosec``) -> integer nanoseconds."""
    return stamp.sec * NS + stamp.nanosec


def arrival_stamp(stamp: int, now: int, future: float = 0.05, past: float = 1.0) -> tuple[int, str | None]:
    """The stamp [ns] an input's age is counted from on arrival, on the receiver's clock ``now``.

    The sender's stamp, but never later than its arrival: an input is as old
    as the sender says or as its arrival, whichever is older. A stamp more
    than ``future`` [s] ahead of ``now`` or more than ``past`` [s] behind is
    from another clock (wall time on a sim-time graph, a sender's clock gone
    wrong): (now, why) with the reason, for the receiver to refuse the input.
    """
    if stamp > now + to_ns(future):
        return now, f'header.stamp {to_s(stamp):.3f} s is {to_s(stamp - now):.3g} s ahead of this clock ({to_s(now):.3f} s)'
    if stamp < now - to_ns(past):
        return now, f'header.stamp {to_s(stamp):.3f} s is {to_s(now - stamp):.3g} s old on this clock ({to_s(now):.3f} s)'
    return min(stamp, now), None


@dataclass(frozen=True)
class Grid:
    """Instants ``k * period`` for k = 1, 2, ... [ns]."""

    period: int

    def at(self, k: int) -> int:
        return k * self.period

    def index(self, t: int) -> int | None:
        """k when ``t`` is an instant of the grid, else None."""
        k, r = divmod(t, self.period)
        return k if r == 0 and k >= 1 else None

    def last(self, t: int, strict: bool = False) -> int | None:
        """The latest instant at or before ``t`` (before, with ``strict``); None before the first."""
        k = (t - 1 if strict else t) // self.period
        return k * self.period if k >= 1 else None


def grids(p: dict) -> dict[str, Grid]:
    """The graph's grids from the machine parameters: ``sample``, ``servo``, ``body``."""
    return {'sample': Grid(to_ns(p['sim.sensor_period'])), 'servo': Grid(to_ns(p['leg_control.servo_period'])),
            'body': Grid(to_ns(p['body_control.period']))}


def _mix(x: int) -> int:
    """splitmix64's finaliser: a well-spread 64-bit hash of ``x``."""
    x = (x + 0x9E3779B97F4A7C15) & _MASK
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & _MASK
    return x ^ (x >> 31)


class Transport:
    """The delay of each hop: ``transport.<hop>_delay`` plus a jitter drawn from the seed, the
    sender and the stamp, so the same message is delayed alike in every run and every mode."""

    def __init__(self, p: dict):
        self.base = {h: to_ns(p[f'transport.{h}_delay']) for h in HOPS}
        self.jitter = {h: to_ns(p[f'transport.{h}_jitter']) for h in HOPS}
        self.seed = int(p['transport.seed'])

    def delay(self, hop: str, source: int, stamp: int) -> int:
        """Delay [ns] of the message of ``source`` (a leg id, 0 for the body or the IMU) stamped ``stamp``."""
        j = self.jitter[hop]
        if j <= 0:
            return self.base[hop]
        h = _mix(_mix(_mix(self.seed * 8 + HOPS.index(hop)) ^ source) ^ stamp)
        return self.base[hop] + (h >> 11) * j // (1 << 53)

    def latest(self, hop: str, source: int, grid: Grid, t: int, strict: bool = False) -> int | None:
        """The sender's latest instant on ``grid`` whose message has arrived by ``t``
        (``strict``: before ``t``, for a hop into a computation that runs at the same instant
        as the sender's and before it); None if none has yet."""
        limit = t - 1 if strict else t
        s = grid.last(limit - self.base[hop])
        while s is not None and s + self.delay(hop, source, s) > limit:
            s = grid.last(s, strict=True)
        return s


class Inbox:
    """Messages by hop, sender and stamp, and the lockstep rule that picks the one to use.

    :meth:`take` answers ``(ready, stamp, value)``: ``ready`` False while the
    message the rule names has not arrived (the caller waits and asks again
    when something new arrives); ``stamp`` None when the sender has no
    instant old enough yet. With ``give_up`` (the wait exceeded
    ``transport.timeout``), or for a sender in :attr:`absent`, the latest
    message that did arrive is used.
    """

    HISTORY = NS            # messages older than this behind the instant asked for are dropped [ns]

    def __init__(self, transport: Transport):
        self.transport = transport
        self.boxes: dict[tuple[str, int], dict[int, object]] = {}
        self.absent: set[tuple[str, int]] = set()   # senders given up on: not waited for until they speak

    def put(self, hop: str, source: int, stamp: int, value) -> None:
        self.absent.discard((hop, source))
        self.boxes.setdefault((hop, source), {})[stamp] = value

    def get(self, hop: str, source: int, stamp: int):
        return self.boxes.get((hop, source), {}).get(stamp)

    def take(self, hop: str, source: int, grid: Grid, t: int, strict: bool = False,
             give_up: bool = False) -> tuple[bool, int | None, object]:
        s = self.transport.latest(hop, source, grid, t, strict)
        box = self.boxes.get((hop, source), {})
        if len(box) > 256:
            for old in [k for k in box if k < t - self.HISTORY]:
                del box[old]
        if s is None or s in box:
            return True, s, box.get(s) if s is not None else None
        if not give_up and (hop, source) not in self.absent:
            return False, s, None
        older = [k for k in box if k < s]
        return True, (max(older) if older else None), (box[max(older)] if older else None)


class Patience:
    """How long a lockstep node has waited for one sender [s of wall time], counted only while it
    is served: a gap of more than ``gap`` between two looks (nobody spun the node, e.g. a test
    between two steps) starts the count again."""

    def __init__(self, gap: float = 0.5):
        self.gap = gap
        self.who = None
        self.since = self.last = 0.0

    def waited(self, who, now: float) -> float:
        """Seconds waited for ``who`` (None: not waiting) as of wall time ``now``."""
        if who is None:
            self.who = None
            return 0.0
        if who != self.who or now - self.last > self.gap:
            self.who, self.since = who, now
        self.last = now
        return now - self.since

    def reset(self) -> None:
        self.who = None


class StatusPace:
    """When a node's status is due on ``/diagnostics``: at once when what it says changes (its level,
    message and any discrete values), else once per ``period`` of the stamps (1 s, the rate of ROS's
    diagnostic_updater), so that a fault is heard in the cycle it appears and a steady state does
    not flood the topic."""

    def __init__(self, period: float = 1.0):
        self.period_ns = to_ns(period)
        self.last = None
        self.at = 0

    def due(self, t_ns: int, status) -> bool:
        """True (and remembered as published) when ``status`` (any comparable value, e.g. a tuple of
        level, message and mode) stamped ``t_ns`` is due."""
        if status == self.last and t_ns - self.at < self.period_ns:
            return False
        self.last, self.at = status, t_ns
        return True
