"""The simulator's side of the lockstep (no rclpy): which valve command acts from which physics
instant (:mod:`mecant_config.timing`). The simulator node and the offline runner both ask
:meth:`ValveLockstep.due` at every physics step boundary."""
from __future__ import annotations

import numpy as np

from mecant_config.timing import Inbox, Transport, grids

__all__ = ['ValveLockstep']


class ValveLockstep:
    """Buffers the legs' valve commands; a command stamped ``s`` acts from ``s`` plus the
    valve hop's delay on."""

    def __init__(self, p: dict):
        self.grids = grids(p)
        self.inbox = Inbox(Transport(p))
        self.applied = dict.fromkeys(range(1, 7), 0)
        self.waiting_for: tuple[str, int] | None = None
        self._quiet_until = 0        # [ns] before this no newer command can act (see :meth:`due`)

    def put(self, leg: int, stamp: int, voltage) -> None:
        self.inbox.put('valve', leg, stamp, np.asarray(voltage, float))

    def due(self, t: int, give_up: bool = False) -> list[tuple[int, np.ndarray]] | None:
        """The commands to write at physics instant ``t`` [ns], or None while one that acts from
        ``t`` on has not arrived (``waiting_for`` says which leg's)."""
        if t < self._quiet_until and not give_up:
            return []
        found, servo = [], self.grids['servo']
        quiet = None
        for leg in range(1, 7):
            ok, s, u = self.inbox.take('valve', leg, servo, t, give_up=give_up)
            if not ok:
                self.waiting_for = ('valve', leg)
                return None
            if s is not None and s > self.applied[leg]:
                found.append((leg, s, u))
            # A command newer than s acts at the earliest one servo period and the hop's base delay later.
            nxt = (servo.period if s is None else s + servo.period) + self.inbox.transport.base['valve']
            quiet = nxt if quiet is None else min(quiet, nxt)
        self.waiting_for = None
        self._quiet_until = quiet
        for leg, s, _ in found:
            self.applied[leg] = s
        return [(leg, u) for leg, _, u in found]
