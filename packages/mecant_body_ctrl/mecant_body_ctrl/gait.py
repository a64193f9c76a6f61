"""Gaits for walking with force control (thesis 1.1.4, 4.4, 6.1; Halme et al. 1993).

Which legs step, when, and where their feet go while in the air. The body
controller asks :meth:`Gait.update` every cycle with the supporting feet,
the velocity references and a feasibility test of candidate support sets;
the gait answers with the legs to hold in the air and their foot targets.
Loading and unloading (the force ramps of 4.4) are the body controller's.

* ``tripod``, ``tetrapod`` and ``wave``: periodic gaits, a fixed order of
  step groups (tripods {1, 4, 5} / {2, 3, 6}; pairs {3, 6}, {1, 4}, {2, 5},
  four legs always down as MECANT I usually walked (4.3); wave 5, 3, 1, 6,
  4, 2 - back to front, left then right);
* ``free``: after Halme et al. (1993) as summarised in 1.1.4 and 6.1: every
  supporting foot has a predicted *duty time* to the boundary of its
  constrained working volume (CWV); the leg closest to zero is lifted first,
  provided no neighbour is in the air and the legs that stay pass the force
  distribution check (no upward force, stability margin above the
  threshold). Legs far from their boundary keep supporting, so a machine
  that stands still keeps all six feet down.

Swing legs follow a lift - transfer - place trajectory; a foot that has not
found the ground where it was expected keeps searching downwards (the horse
of the introduction) until it touches or reaches ``search_depth``.
Pure numpy; time is passed in.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

__all__ = ['GaitParams', 'Gait', 'Swing', 'duty_time', 'foot_velocity', 'smooth', 'KINDS', 'NEIGHBOURS', 'GROUPS']

KINDS = ('free', 'tripod', 'tetrapod', 'wave')
#: Step groups of the periodic gaits, in order.
GROUPS = {'tripod': [(1, 4, 5), (2, 3, 6)], 'tetrapod': [(3, 6), (1, 4), (2, 5)],
          'wave': [(5,), (3,), (1,), (6,), (4,), (2,)]}
#: Legs whose feet are next to each other (front-back along a side, left-right across).
NEIGHBOURS = {1: (2, 3), 2: (1, 4), 3: (1, 4, 5), 4: (2, 3, 6), 5: (3, 6), 6: (4, 5)}
LIFT, TRANSFER = 0.25, 0.75     # phase fractions where lifting ends and placing starts
SHIFT = (0.1, 0.7)              # phase fractions of the horizontal transfer
HOVER = 0.04                    # [m] placing ends this far above the expected ground; the search
                                # (at search_speed) makes the touch-down
ARRIVED = 0.05                  # [m] the search starts when the foot is this close to the end of placing,
SETTLE = 0.25                   # ... or this fraction of the swing after it at the latest


@dataclass
class GaitParams:
    kind: str                 # free | tripod | wave
    cwv_radius: float         # [m] horizontal radius of each foot's CWV around its nominal place
    swing_time: float         # [s] lift + transfer + place
    step_height: float        # [m] foot clearance above the higher of lift-off and landing
    search_speed: float       # [m/s] downward speed of a foot still looking for the ground
    search_depth: float       # [m] how far below the expected ground a foot searches
    duty_horizon: float       # [s] free gait: a leg with less duty time than this should step
    placement: float          # [-] landing point, fraction of the CWV radius ahead of its centre
    transfer_turn_rate: float  # [rad/s] mean rotary speed of a transfer the leg can follow; longer swings are slower

    @classmethod
    def from_params(cls, p: dict) -> 'GaitParams':
        return cls(**{k: p[f'gait.{k}'] for k in cls.__dataclass_fields__})


def duty_time(foot_xy, centre_xy, velocity_xy, radius: float) -> float:
    """Time [s] until a supporting foot moving at ``velocity_xy`` (body frame) leaves its CWV.

    The CWV is a vertical cylinder of ``radius`` about ``centre_xy``; the
    foot is at ``foot_xy``. The later root of |p + v t - c| = r: infinite for
    a foot at rest, zero for a foot outside that is not crossing the CWV
    (a foot outside but moving through it has until it leaves on the far side).
    """
    d = np.asarray(foot_xy, float) - np.asarray(centre_xy, float)
    v = np.asarray(velocity_xy, float)
    c = float(d @ d) - radius * radius
    a = float(v @ v)
    if a < 1e-12:
        return math.inf if c < 0.0 else 0.0
    b = float(d @ v)
    disc = b * b - a * c
    if disc <= 0.0:
        return 0.0
    return max(0.0, (-b + math.sqrt(disc)) / a)


def foot_velocity(foot, velocity, yaw_rate: float) -> np.ndarray:
    """Velocity of a ground-fixed foot in the body frame: -(v + w x p), horizontal."""
    return -(np.asarray(velocity, float)[:2] + yaw_rate * np.array([-foot[1], foot[0]]))


@dataclass
class Swing:
    """One leg's flight: from ``start`` (lift-off) to ``goal`` (expected landing), body frame."""

    t0: float
    start: np.ndarray
    goal: np.ndarray
    height: float | None = None     # clearance over the higher end; None: the gait's step_height
    ground_velocity: np.ndarray = field(default_factory=lambda: np.zeros(2))   # of the ground, body frame
    search_from: float | None = None   # [s] when the downward search started (the foot had come down)
    duration: float = 0.0           # [s] lift + transfer + place; 0: the gait's swing_time

    def time(self, p: GaitParams) -> float:
        """This swing's lift + transfer + place time [s]."""
        return self.duration or p.swing_time

    def target(self, t: float, p: GaitParams) -> np.ndarray:
        """Lift - transfer - place (each part smooth), then search downwards.

        Vertically the foot rises to the step height over ``LIFT`` of the
        swing and comes down from ``TRANSFER``. Horizontally it moves with the
        ground under it while near the ground (no drag as it unloads or
        lands) and from start to goal over ``SHIFT``, which overlaps lifting
        and placing so that the transfer stays within the leg's speed.
        """
        elapsed, swing_time = t - self.t0, self.time(p)
        s = elapsed / swing_time
        top = max(self.start[2], self.goal[2]) + (p.step_height if self.height is None else self.height)
        out = self.start.copy()
        lifted = self.start[:2] + self.ground_velocity * min(max(elapsed, 0.0), SHIFT[0] * swing_time)
        out[:2] = lifted + smooth((s - SHIFT[0]) / (SHIFT[1] - SHIFT[0])) * (self.goal[:2] - lifted)
        if s > SHIFT[1]:
            out[:2] += self.ground_velocity * (elapsed - SHIFT[1] * swing_time)
        if s < LIFT:
            out[2] = self.start[2] + (top - self.start[2]) * smooth(s / LIFT)
        elif s < TRANSFER:
            out[2] = top
        elif s < 1.0:
            out[2] = top + (self.goal[2] - top) * smooth((s - TRANSFER) / (1.0 - TRANSFER))
        elif self.search_from is not None:      # not on the ground yet: keep going down
            out[2] = self.goal[2] - min(p.search_depth, p.search_speed * (t - self.search_from))
        else:                                   # wait above the expected ground for the foot
            out[2] = self.goal[2]
        return out

    def follow(self, t: float, foot, p: GaitParams) -> None:
        """Start the search once the foot (``foot``, body frame) has come down to the end of
        placing, or ``SETTLE`` of the swing after it.

        The leg's position loop rate-limits its reference, so a foot placed in
        ``1 - TRANSFER`` of the swing lags it by several centimetres; a search
        that ran on the clock from there let the reference run down at the
        search speed while the foot caught up at the leg's full speed, and
        feet met the ground at 0.3-0.4 m/s instead of ``search_speed``.
        """
        swing_time = self.time(p)
        if self.search_from is None and t - self.t0 >= swing_time and (
                foot[2] <= self.goal[2] + ARRIVED or t - self.t0 >= (1.0 + SETTLE) * swing_time):
            self.search_from = t


def smooth(x: float) -> float:
    """Smooth step 0 -> 1 over x in [0, 1] (3x^2 - 2x^3), clamped outside."""
    x = min(1.0, max(0.0, x))
    return x * x * (3.0 - 2.0 * x)


class Gait:
    """Step sequencing and swing trajectories for six legs."""

    def __init__(self, params: GaitParams, centres: np.ndarray, hips: np.ndarray | None = None):
        """``centres``: the CWV centres (nominal feet), ``hips``: the rotary axes (both (6, 3), body
        frame); without ``hips`` every swing takes ``swing_time``."""
        if params.kind not in KINDS:
            raise ValueError(f'unknown gait {params.kind!r}; expected one of {", ".join(KINDS)}')
        self.p = params
        self.centres = np.asarray(centres, float).reshape(6, 3)
        self.hips = None if hips is None else np.asarray(hips, float).reshape(6, 3)
        self.swings: dict[int, Swing] = {}
        self._landed: dict[int, float] = {}
        self._touched: dict[int, float] = {}     # leg -> foot height (body frame) when it last touched down
        self._group = 0
        self.duty: dict[int, float] = {}

    def reset(self) -> None:
        self.swings.clear()
        self._landed.clear()
        self._touched.clear()
        self._group = 0

    def swing_time(self, leg: int, start, goal) -> float:
        """``swing_time``, or longer for a transfer that turns the leg faster on average than
        ``transfer_turn_rate`` over ``SHIFT`` (from a standing start, a foot near its hip turns
        0.8 rad: the rotary's rate-limited reference fell 0.2 m behind the transfer and
        the foot swung past its goal and back as it landed)."""
        if self.hips is None:
            return self.p.swing_time
        a, b = np.asarray(start)[:2] - self.hips[leg - 1, :2], np.asarray(goal)[:2] - self.hips[leg - 1, :2]
        turn = abs(math.atan2(a[0] * b[1] - a[1] * b[0], float(a @ b)))
        return max(self.p.swing_time, turn / self.p.transfer_turn_rate / (SHIFT[1] - SHIFT[0]))

    def goal(self, leg: int, velocity, yaw_rate: float, ground_z: float) -> np.ndarray:
        """Landing point: ``placement`` of the CWV radius ahead of its centre along the body's motion."""
        c = self.centres[leg - 1].copy()
        v = -foot_velocity(c, velocity, yaw_rate)
        n = float(np.linalg.norm(v))
        if n > 1e-6:
            c[:2] += self.p.placement * self.p.cwv_radius * v / n
        c[2] = ground_z + HOVER
        return c

    def update(self, t: float, feet: dict[int, np.ndarray], contact: dict[int, bool], *, velocity, yaw_rate: float,
               moving: bool, can_lift: Callable[[list[int]], bool], unload_time: float = 0.0,
               carrying=None, body_motion=None) -> dict[int, np.ndarray]:
        """Legs in the air now and their foot targets (body frame).

        ``feet``: every leg's foot position; ``contact``: its ground contact;
        ``moving``: the operator wants motion (otherwise no new step starts);
        ``can_lift(legs)``: True when the other legs can carry the body
        without these (the body controller's distribution check);
        ``unload_time``: a new swing leaves the ground this much later (4.4 ramp);
        ``carrying``: legs the body controller still loads. A swing starts
        when its leg has been unloaded (a ramp that starts over delays it),
        from where the foot is then. ``body_motion``: the body's velocity and
        yaw rate now (the references planned for, when not given); a foot
        near the ground moves with the ground at that speed.
        """
        now_v, now_w = (velocity, yaw_rate) if body_motion is None else body_motion
        for i, s in self.swings.items():
            s.ground_velocity = foot_velocity(s.goal, now_v, now_w)
            if carrying is not None and i in carrying:
                s.t0 = max(s.t0, t)
            if t <= s.t0 and i in feet:
                s.start = feet[i].copy()
        self._land(t, contact, feet)
        for i, s in self.swings.items():
            if i in feet:
                s.follow(t, feet[i], self.p)
        support = [i for i in feet if i not in self.swings and contact.get(i, False)]
        settled = [i for i in support if t - self._landed.get(i, -math.inf) >= unload_time]   # loaded again
        ground = self.ground(feet, support)
        self.duty = {i: duty_time(feet[i][:2], self.centres[i - 1][:2], foot_velocity(feet[i], velocity, yaw_rate),
                                  self.p.cwv_radius) for i in support}
        if moving and settled:
            for legs in self._candidates(settled, can_lift):
                for i in legs:
                    goal = self.goal(i, velocity, yaw_rate, ground)
                    self.swings[i] = Swing(t + unload_time, feet[i].copy(), goal,
                                           ground_velocity=foot_velocity(goal, now_v, now_w),
                                           duration=self.swing_time(i, feet[i], goal))
                if self.p.kind != 'free':
                    self._group = (self._group + 1) % len(GROUPS[self.p.kind])
        return {i: s.target(t, self.p) for i, s in self.swings.items()}

    def land_now(self, t: float, ground_z: float) -> None:
        """The support cannot carry the body (4.3 "change the support set"): every foot in the
        air goes straight down where it is and searches for the ground."""
        for i, s in self.swings.items():
            if t - s.t0 < TRANSFER * s.time(self.p):       # not yet placing
                here = s.target(t, self.p)
                goal = np.array([here[0], here[1], min(ground_z, here[2])])
                self.swings[i] = Swing(t - TRANSFER * s.time(self.p), here, goal, height=0.0,
                                       ground_velocity=s.ground_velocity, duration=s.duration)

    def cancel(self, t: float, leg: int) -> None:
        """A step that could not start (its leg could not be unloaded): the leg supports again
        and, like a leg that has just landed, is loaded before it may be chosen again."""
        if self.swings.pop(leg, None) is not None:
            self._landed[leg] = t

    def ground(self, feet: dict[int, np.ndarray], support: list[int]) -> float:
        """Expected ground height (body frame) where a foot will land: the mean height at which the
        supporting feet touched down. On soft soil they have sunk since, the surface has not: aimed
        at their present depth a foot would meet the surface while still moving."""
        if not support:
            return float(np.mean(self.centres[:, 2]))      # the nominal feet's height
        return float(np.mean([max(feet[i][2], self._touched.get(i, -math.inf)) for i in support]))

    def _land(self, t: float, contact: dict[int, bool], feet: dict[int, np.ndarray]) -> None:
        """A swinging foot that touches after lifting off has landed (at its present height)."""
        for i, s in list(self.swings.items()):
            if contact.get(i, False) and (t - s.t0) >= LIFT * s.time(self.p):
                del self.swings[i]
                self._landed[i] = t
                if i in feet:
                    self._touched[i] = float(feet[i][2])

    def _candidates(self, support: list[int], can_lift: Callable[[list[int]], bool]) -> list[tuple[int, ...]]:
        """The step group to start now (at most one), or none.

        Periodic gaits: the next group of their order, when all its legs
        support and the others can carry the body. Free gait: legs with less
        duty time than ``duty_horizon``, least first, each joining the group
        when no neighbour is in the air or in the group and the legs that stay
        can still carry the body - so several legs lift together whenever the
        support allows it (a tripod at speed, one leg at a time when slow).
        """
        if self.p.kind != 'free':
            if self.swings:
                return []                                   # periodic: one group at a time
            group = GROUPS[self.p.kind][self._group]
            return [group] if all(i in support for i in group) and can_lift(list(group)) else []
        busy = set(self.swings)
        group: list[int] = []
        for i in sorted(support, key=lambda i: self.duty[i]):
            if self.duty[i] >= self.p.duty_horizon or busy.intersection(NEIGHBOURS[i]):
                continue
            if can_lift(group + [i]):
                group.append(i)
                busy.add(i)
        return [tuple(group)] if group else []
