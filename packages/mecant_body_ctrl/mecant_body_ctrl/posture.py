"""The posture loops of 4.1.3 as one correction wrench: altitude along the path-frame vertical,
roll and pitch torques about the body axes (Eq. 23-24). No rclpy.

The thesis's rules (:class:`~mecant_body_ctrl.reference.RuleController`, one
set per number of supporting legs) act every ``body_control.rule_period``;
a stiffness on the error and a rate damping act every body cycle (the rules
alone limit-cycle on this machine, docs/CLOSED_LOOP.md), the attitude's with
a pair of their own on four supporting legs. The altitude is
over the supporting feet, so a new support set moves it at once: its rates
restart then, and the spring's target ramps from where the body is towards
the reference at ``max_speed[z]``. While it ramps to a reference the operator
moved, its rate (:attr:`Posture.target_rate`) is the speed the supporting legs
are asked to move at (their valves' feedforward).
"""
from __future__ import annotations

import numpy as np

from . import reference as R

__all__ = ['Posture', 'RATE_FILTER', 'attitude_gains', 'attitude_pair']

RATE_FILTER = 0.3    # weight of a new finite difference in the altitude rate the damping takes


def attitude_pair(n: int) -> str:
    """The suffix of the attitude's stiffness and damping on ``n`` supporting legs: ``_4`` on four or
    fewer (the four-leg roll plant has the least gain margin, docs/CLOSED_LOOP.md "Margins"), else none."""
    return '_4' if n <= 4 else ''


def attitude_gains(p: dict, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The roll and pitch (stiffness, damping) on ``n`` supporting legs (:func:`attitude_pair`)."""
    suffix = attitude_pair(n)
    return (np.asarray(p[f'body_control.attitude_stiffness{suffix}']),
            np.asarray(p[f'body_control.attitude_damping{suffix}']))


class Posture:
    """State of the altitude, roll and pitch loops; :meth:`correction` once per body cycle."""

    def __init__(self, p: dict):
        self.p = p                     # read at every cycle: parameters may change at run time
        self._rules: dict[int, list[R.RuleController]] = {}
        self._n_rules: int | None = None
        self._rule_out = np.zeros(3)
        self._next_rule: float | None = None
        self._last_alt: float | None = None      # altitude at the last rule instant
        self._alt_prev: float | None = None      # altitude of the last cycle
        self._alt_rate = 0.0                     # its filtered rate
        self._alt_target: float | None = None    # the spring's target, ramping to the reference
        self.target_rate = 0.0                   # its rate towards an operator's new reference [m/s]
        self._asked: float | None = None         # the operator's reference last seen
        self._commanded = False                  # the target ramps to a reference the operator moved
        self._support: list[int] = []
        self.states: tuple[int, int, int] = (0, 0, 0)

    def rule_set(self, n: int) -> list[R.RuleController]:
        """The rules for ``n`` supporting legs (sets for 6, 5 and 4); a new size starts them afresh."""
        key = 6 if n >= 6 else 5 if n == 5 else 4
        if key not in self._rules:
            alt = R.RuleParams.from_list(self.p[f'body_control.rules_altitude_{key}'])
            att = R.RuleParams.from_list(self.p[f'body_control.rules_attitude_{key}'])
            self._rules[key] = [R.RuleController(alt, vertical=True), R.RuleController(att), R.RuleController(att)]
        if self._n_rules != key and self._n_rules in self._rules:
            for rule in self._rules[key]:
                rule.reset()
        self._n_rules = key
        return self._rules[key]

    def correction(self, t: float, dt: float, support: list[int], *, altitude: float, altitude_ref: float,
                   roll: float, pitch: float, gyro: np.ndarray, up: np.ndarray) -> np.ndarray:
        """The correction wrench (6,) of this cycle at ``t`` [s], ``dt`` after the last: the rules'
        output (stepped when a rule instant is due) plus stiffness and damping, the altitude
        force along ``up`` (the path-frame vertical in the body frame), the attitude torques
        about body x and y; ``states`` then holds the rules' RULE_* states."""
        bc = 'body_control.'
        if support != self._support:
            self._support = support
            self._alt_target = self._alt_prev = self._last_alt = altitude
            self._commanded = False
        if altitude_ref != self._asked:
            self._commanded, self._asked = self._asked is not None, altitude_ref
        rules = self.rule_set(len(support))
        if self._next_rule is None or t >= self._next_rule - 1e-9:
            rp = self.p[bc + 'rule_period']
            v_alt = 0.0 if self._last_alt is None else (altitude - self._last_alt) / rp
            self._last_alt = altitude
            self._rule_out = np.array([
                rules[0].step(altitude_ref - altitude, v_alt, altitude),
                rules[1].step(0.0 - roll, gyro[0], altitude),
                rules[2].step(0.0 - pitch, gyro[1], altitude)])
            self._next_rule = (t if self._next_rule is None else self._next_rule) + rp
        self.states = tuple(r.state for r in rules)
        if self._alt_prev is not None:   # filtered altitude rate for the damping term
            self._alt_rate += RATE_FILTER * ((altitude - self._alt_prev) / dt - self._alt_rate)
        self._alt_prev = altitude
        vz = self.p[bc + 'max_speed'][2] * dt   # an operator's step becomes a ramp the legs can follow
        move = float(np.clip(altitude_ref - self._alt_target, -vz, vz))
        self._alt_target += move
        # A motion the operator asked, the legs' speed feedforward; the ramp back from a new support
        # set's altitude is not: that altitude jumped with the feet it is measured over, not the body.
        self.target_rate = move / dt if self._commanded else 0.0
        corr = np.zeros(6)
        corr[:3] = (self._rule_out[0] + self.p[bc + 'altitude_stiffness'] * (self._alt_target - altitude)
                    - self.p[bc + 'altitude_damping'] * self._alt_rate) * up
        stiffness, damping = attitude_gains(self.p, len(support))
        corr[3:5] = self._rule_out[1:] - stiffness * np.array([roll, pitch]) - damping * gyro[:2]
        return corr
