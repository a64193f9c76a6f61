"""How deep each supporting foot has sunk since it landed, from the legs alone (2.3, 4.1.3, 6.2).

The altitude of 4.1.3 is measured over the supporting feet. On plastic
soil those feet sink, so a body held at its altitude over them goes down
with them: along ``walk_soft``'s bog patches the body origin came within
0.03 m of its lying altitude (a belly contact) when three sunken feet
carried it at once. Gorinevsky & Shneider (1990, thesis 1.1) added "noticed
sinkages" to the nominal leg positions; this module notices them.

Plastic soil yields only under a load larger than any it has carried (the
envelope of ``mecant_sim.terrain``). So while a foot is being loaded past
its peak it may sink; the others, unloading or steady, stand still in the
world. The body's vertical motion is what the firm feet show (their mean
height change, body-relative, path frame); what a yielding foot moves down
beyond that is its sinkage. A foot that has just landed sits on the
surface: its sinkage starts at zero. The common sinkage of feet that all
yield at once is not observable from the legs and is not counted.
"""
from __future__ import annotations

import numpy as np

__all__ = ['SinkageEstimator']


class SinkageEstimator:
    """Sinkage [m] of every supporting foot below the surface where it landed.

    ``limit``: the most that is counted for one foot [m]; ``deadband``: what
    the estimate reads on rigid ground (attitude filter lag, load noise) and
    is not counted [m]; ``margin``: a foot counts as loaded past its peak
    when its load exceeds it by this much [N] (the load estimate is noisy: a
    steady load's noise is not a yield).
    """

    def __init__(self, limit: float, deadband: float = 0.0, margin: float = 50.0):
        self.limit = float(limit)
        self.deadband = float(deadband)
        self.margin = float(margin)
        self.sinkage: dict[int, float] = {}
        self._z: dict[int, float] = {}
        self._peak: dict[int, float] = {}

    def update(self, heights: dict[int, float], loads: dict[int, float]) -> dict[int, float]:
        """One cycle: ``heights`` of the supporting feet (path frame, body-relative) and their
        vertical ``loads`` [N]. Legs that left the support are forgotten; new ones start at zero.
        Returns each foot's counted sinkage (beyond the dead band) [m]."""
        both = [i for i in heights if i in self._z]
        yielding = [i for i in both if loads[i] > self._peak[i] + self.margin]
        firm = [i for i in both if i not in yielding]
        if firm and yielding:
            body = float(np.mean([heights[i] - self._z[i] for i in firm]))   # = minus the body's rise
            for i in yielding:
                self.sinkage[i] = float(np.clip(self.sinkage[i] + body - (heights[i] - self._z[i]),
                                                0.0, self.limit))
        self.sinkage = {i: self.sinkage.get(i, 0.0) for i in heights}
        self._peak = {i: max(self._peak.get(i, 0.0), loads[i]) for i in heights}
        self._z = dict(heights)
        return {i: max(0.0, s - self.deadband) for i, s in self.sinkage.items()}
