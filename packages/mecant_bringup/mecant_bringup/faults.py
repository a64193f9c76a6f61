"""Faults played on the graph's own computation (:class:`~mecant_bringup.offline.OfflineMachine`, the
nodes' lockstep without the transport): each returns what the machine did, for
``scripts/fault_table.py`` to print and ``test/test_fail_safe.py`` to hold to its bounds.
The same faults from outside, against the graph as processes, are in ``test/test_faults.py``.
"""
from __future__ import annotations

import math

import numpy as np

from mecant_body_ctrl.controller import Operator
from mecant_leg_ctrl.leg import FAULT_BAD_INPUT, FAULT_STALE_COMMAND, MODE_IDLE, MODE_SUPPORT, Command

from .offline import OfflineMachine

__all__ = ['lost_body_controller', 'bad_command_burst', 'deadman_silence']

#: The rogue commands of :func:`bad_command_burst`: (mode, vertical force [N]), in turn.
BAD_COMMANDS = ((MODE_SUPPORT, math.nan), (9, 8e3), (MODE_SUPPORT, 1e9), (255, 8e3))


def _pose(m: OfflineMachine) -> np.ndarray:
    tr = m.sim.truth()
    return np.array([*tr.position, math.degrees(tr.roll), math.degrees(tr.pitch)])


def _standing(p: dict, settle: float) -> OfflineMachine:
    m = OfflineMachine(p, 'flat')
    m.run(settle)
    return m


def lost_body_controller(p: dict, settle: float = 4.0, watch: float = 6.0) -> dict:
    """The body controller vanishes from a standing machine: every leg keeps its last order
    until that is stale, then holds. Returns the largest displacement [m] and attitude change
    [deg] over ``watch`` seconds, the legs' final faults and modes, and the mean |valve voltage|."""
    m = _standing(p, settle)
    try:
        t_lost = m.sim.t
        last = {i: Command(t_lost, i, MODE_SUPPORT, f, np.zeros(3)) for i, f in m.out.forces.items()}
        m.override = lambda t, i: last.get(i)
        before, seen = _pose(m), []
        m.run(watch, lambda t: seen.append(_pose(m)))
        seen = np.array(seen)
        return {'displacement': float(np.max(np.abs(seen[:, :3] - before[:3]))),
                'attitude': float(np.max(np.abs(seen[:, 3:] - before[3:]))),
                'holding': all(s.fault == FAULT_STALE_COMMAND and s.mode == MODE_IDLE for s in m.status),
                'voltage': float(np.mean(np.abs([leg.voltage for leg in m.legs]))), 'legs_commanded': sorted(last)}
    finally:
        m.close()


def bad_command_burst(p: dict, leg: int = 3, burst: float = 2.0, settle: float = 4.0, watch: float = 4.0) -> dict:
    """``burst`` seconds of bad commands (:data:`BAD_COMMANDS`) on one leg beside the body controller's,
    then none. Returns whether the leg faulted and left the support, when it was back in the
    support [s after the burst] and whether it stayed, and the largest attitude [deg]."""
    m = _standing(p, settle)
    try:
        t0, k = m.sim.t, [0]

        def rogue(t, i):
            if i != leg or t > t0 + burst:
                return None
            mode, fz = BAD_COMMANDS[k[0] % len(BAD_COMMANDS)]
            k[0] += 1
            return Command(t, leg, mode, np.array([0.0, 0.0, fz]), np.zeros(3))
        m.override = rogue
        faults, support, attitude = [], [], []
        m.run(burst, lambda t: (faults.append(m.status[leg - 1].fault), attitude.append(_pose(m)[3:])))
        left = leg not in m.out.support
        m.run(watch, lambda t: (support.append((t, leg in m.out.support)), attitude.append(_pose(m)[3:])))
        back = next((t - (t0 + burst) for t, s in support if s), math.inf)
        return {'faulted': FAULT_BAD_INPUT in faults, 'left_support': left, 'back_after': back,
                'stayed': support[-1][1], 'fault_after': m.status[leg - 1].fault,
                'attitude': float(np.max(np.abs(attitude)))}
    finally:
        m.close()


def deadman_silence(p: dict, speed: float = 0.15, settle: float = 2.0, held: float = 1.0, watch: float = 1.5) -> dict:
    """Motion mode at ``speed`` [m/s] forward, then the joystick falls silent: the body goes on
    with the last input for ``body_control.joy_timeout`` and then sees the dead-man released
    (the lockstep's and the node's rule). Times are counted from the last /joy. Returns when the
    velocity reference reached zero, when the body stopped going forward, how far it went on
    [m], and its largest speed [m/s] from 1 s after the last /joy on."""
    m = _standing(p, settle)
    try:
        m.body.set_mode('motion')
        m.operator = Operator(velocity=np.array([speed, 0.0, 0.0]), deadman=True)
        m.run(held)
        moving, last_joy, x_joy = float(m.out.reference[0]), m.sim.t, m.sim.truth().position[0]
        seen = []

        def record(t):
            seen.append((t, m.out.reference[0], m.sim.truth().position[0], np.linalg.norm(m.sim.truth().velocity[:2])))
        m.run(p['body_control.joy_timeout'], record)
        m.operator = Operator()
        m.run(watch, record)
    finally:
        m.close()
    t, ref, x, v = np.array(seen).T
    t = t - last_joy
    zero = (np.abs(ref) < 1e-9) & (t > p['body_control.joy_timeout'])
    return {'moving': moving, 'reference_zero': float(t[np.argmax(zero)]), 'stopped': float(t[np.argmax(x)]),
            'went_on': float(np.max(x) - x_joy), 'speed_after_1s': float(np.max(v[t > 1.0]))}
