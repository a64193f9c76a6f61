"""Which legs carry the body, and the loading and unloading ramps of 4.4 (no rclpy).

A leg joins the support when it has a fresh, healthy state and ground
contact; a leg to be lifted is unloaded over ``body_control.support_ramp_time``
while the others take its share, and a leg that lands is loaded over the same
time from the force its touch-down already put on it. The ramps' weights
blend the distribution with and without the leg (``BodyController._ramp``).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ['Support', 'SENSOR_FAULTS', 'fresh']

SENSOR_FAULTS = (1, 3)   # LegState.FAULT_STALE_SENSORS, FAULT_BAD_INPUT: the leg's own readings are not to be trusted


def fresh(p: dict, t: float, legs: dict) -> dict:
    """The legs whose state is fresh (``body_control.stale_leg_timeout``) and whose sensors are trusted."""
    timeout = p['body_control.stale_leg_timeout']
    return {i: leg for i, leg in legs.items() if t - leg.stamp <= timeout and leg.fault not in SENSOR_FAULTS}


class Support:
    """The support set of each cycle and the state of its ramps."""

    def __init__(self, p: dict):
        self.p = p
        self.lifted: dict[int, np.ndarray | None] = {}   # leg -> foot target in the air (None: not yet captured)
        self.unloading: dict[int, float] = {}            # leg -> time its unloading ramp started
        self.waited: dict[int, float] = {}               # leg -> how long its unloading has waited [s]
        self.loading: dict[int, float] = {}              # leg -> time it landed: its loading ramp
        self.landed: dict[int, float] = {}               # leg -> time it landed, for one ramp time
        self.landing_force: dict[int, float] = {}        # leg -> vertical force it carried as it landed [N]
        self.before: set[int] | None = None              # the support set of the last cycle
        self.supported_at: dict[int, float] = {}         # leg -> last time it was in the support

    def select(self, t: float, legs: dict) -> list[int]:
        """Legs with a fresh state (<= two servo intervals old), usable sensors and ground contact.

        A leg waiting for commands (FAULT_STALE_COMMAND) or refusing a position
        target (FAULT_UNREACHABLE) is healthy and may support; a leg without
        trustworthy sensors (FAULT_STALE_SENSORS, FAULT_BAD_INPUT) may not. A
        leg to lift stays until its unloading ramp has run; a leg that has
        just landed stays through its loading ramp even if its small first
        force reads as no contact.
        """
        timeout = self.p['body_control.stale_leg_timeout']
        ramp = self.p['body_control.support_ramp_time']
        out = []
        for i, leg in legs.items():
            if t - leg.stamp > timeout or leg.fault in SENSOR_FAULTS:
                continue
            if i in self.lifted:
                if leg.contact and t - self.unloading.setdefault(i, t) < ramp - 1e-9:
                    out.append(i)
            elif leg.contact or t - self.loading.get(i, -math.inf) < ramp - 1e-9:
                out.append(i)
        for i in out:   # a leg back after more than a ramp time away has landed: load it (a flicker is not)
            if (self.before is not None and i not in self.before and i not in self.lifted
                    and t - self.supported_at.get(i, -math.inf) > ramp):
                if i not in self.loading:
                    self.loading[i] = self.landed[i] = t
                    self.landing_force[i] = float(legs[i].force[2])
            self.supported_at[i] = t
        self.loading = {i: s for i, s in self.loading.items() if i in out and t - s < ramp - 1e-9}
        self.landed = {i: s for i, s in self.landed.items() if i in out and t - s < ramp - 1e-9}
        self.before = set(out)
        return sorted(out)

    def weight(self, t: float, leg: int) -> float:
        """A ramping leg's share of its distributed force, linear in time (4.4): 1 -> 0 unloading, 0 -> 1 loading."""
        ramp = self.p['body_control.support_ramp_time']
        if ramp <= 0:
            return 0.0 if leg in self.lifted else 1.0
        if leg in self.lifted:
            return max(0.0, 1.0 - (t - self.unloading.get(leg, t)) / ramp)
        return min(1.0, (t - self.loading.get(leg, t)) / ramp)

    def ramping(self) -> bool:
        """A loading or unloading ramp is running (a lifted leg still in the support)."""
        return bool(self.loading) or any(i in (self.before or ()) for i in self.lifted)

    def start_loading(self, t: float, support: list[int], forces: np.ndarray) -> None:
        """A landed leg's loading ramp starts from the force it already carries (4.4).

        The touch-down itself loads the foot (the search pushes down until the
        contact is seen); starting the ramp at zero would take that force off
        again, and a foot whose normal force falls while its tangential force
        has not yet followed slips.
        """
        ramp = self.p['body_control.support_ramp_time']
        for k, i in enumerate(support):
            f = self.landing_force.pop(i, None)
            if f is not None and i in self.loading and forces[k][2] > 0.0:
                self.loading[i] = t - float(np.clip(f / forces[k][2], 0.0, 1.0)) * ramp

    def force_held(self) -> set[int]:
        """Decomposed legs under force control: loading (4.4), and for a whole ramp time after landing
        even when the touch-down force let the ramp start near its end."""
        return set(self.loading) | set(self.landed)
