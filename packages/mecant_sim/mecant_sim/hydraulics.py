"""Hydraulic actuator model of MECANT I (thesis 5.1.1, Eq. 62-69), vectorised.

One :class:`HydraulicModel` integrates any number of actuators (the simulator
uses all 18: leg-major, axis order s_r, s_v, alpha as in Eq. 15) fed by one
pump with an accumulator. Each actuator is a cylinder (or the rotary motor:
its "area" is the displacement per radian) driven by a symmetric 4/3
proportional valve:

* valve: dead zone, then an *underlapped* spool. Edge openings are
  ``u_l + U`` (P->A, B->T) and ``u_l - U`` (A->T, P->B), so a blocked port
  swings 0 -> supply over ``2 u_l`` volts (Fig. 35). Flow through an edge is
  ``k_f * opening * sqrt(dp)`` (Eq. 65-68); ``dp < 0`` reverses the flow
  (Eq. 65-68 text, Fig. 42 at 0.75 s): a chamber above supply pressure pushes
  oil back into the supply line. Backflow from the tank is stopped by check
  valves, as 5.1.1 says it is in practice, so an expanding chamber with its
  supply edge closed cavitates. A 1 bar laminar region keeps the square
  root's slope finite.
* chambers: ``p' (V/B_oil + dV_hose) = q_valve -+ A x' -+ q_v`` (Eq. 63-68)
  with volumes that follow the piston, leakage ``q_v = c_v (p_a - p_b)``
  (Eq. 69), no chamber below vapour pressure (cavitation plateau, Fig. 42)
  nor above the relief pressure.
* piston: ``m x'' = p_a A_a - p_b A_b - F_leg - F_friction - b_v x'``
  (Eq. 62) where ``F_leg = k_leg (x - x_load) + c_leg (x' - x_load')`` is the
  leg compliance of Fig. 38 between piston and foot (``x_load`` is the
  foot-side coordinate expressed in piston units). Friction is Karnopp's
  stick-slip model: below ``stiction_velocity`` the piston sticks until the
  net force exceeds the breakaway (stiction) force, then slides with Coulomb
  friction. End stops cut the motion (5.1.1: "cut to be inside").
* supply: pressure-compensated pump of limited flow into a gas accumulator;
  when the valves draw more than the pump yields the supply pressure sags
  (the speed limit of Figs. 9-10).

Integration: classical RK4 on (x, v, p_a, p_b) per step; the supply pressure
is advanced afterwards with implicit Euler (its compensator is stiff). RK4
is stable here at up to ~2 ms: the fastest mode is the piston on k_leg plus
the oil spring (~450 rad/s, 0.9 rad per 2 ms step, inside RK4's 2.8 limit),
while the laminar region bounds the valve's pressure feedback. The thesis
used RK4 for speed and pressures and the trapezoidal rule for position
(5.1.1); integrating position inside RK4 too keeps the spring force
consistent with the pressures within a step.

Pure numpy, no ROS.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from .jit import njit

__all__ = ['ActuatorParams', 'HydraulicModel', 'HydraulicState', 'quantize', 'chamber_rates', 'AXES']

AXES = ('horizontal', 'vertical', 'rotary')
LAMINAR_DP = 1.0e5   # [Pa] below this the orifice flow is linear in dp
ATMOSPHERE = 1.013e5  # [Pa] absolute pressure of gauge zero (accumulator gas law)


def quantize(voltage, bits: int, limit: float) -> np.ndarray:
    """The ``bits``-bit DA converter over +-``limit`` V (1.2.2): clip and round."""
    step = 2.0 * limit / 2 ** bits
    return np.clip(np.round(np.asarray(voltage, float) / step) * step, -limit, limit)


@dataclass(frozen=True)
class ActuatorParams:
    """Per-actuator arrays (length n) and shared scalars of the model."""

    area_a: np.ndarray       # [m^2] (rotary: m^3/rad) a-chamber, pushes +x
    area_b: np.ndarray       # [m^2] b-chamber, pushes -x
    lo: np.ndarray           # [m] / [rad] end stops in piston coordinates
    hi: np.ndarray
    k_f: np.ndarray          # valve flow factor
    coulomb: np.ndarray      # [N] sliding friction
    stiction: np.ndarray     # [N] breakaway force
    viscous: np.ndarray      # [N s/m]
    mass: np.ndarray         # [kg]
    k_leg: np.ndarray        # [N/m]
    c_leg: np.ndarray        # [N s/m]
    hose_c: np.ndarray       # [m^3/Pa] hose compliance dV_hose per chamber (Eq. 65-68)
    axis: np.ndarray         # 0 horizontal, 1 vertical, 2 rotary
    supply: float = 26.5e6
    max_pressure: float = 3.2e7
    bulk: float = 1.4e9
    hose_volume: float = 4e-4
    deadzone: float = 0.02
    underlap: float = 0.15
    leakage: float = 0.0
    vapour: float = -0.95e5
    v_stick: float = 1e-3
    pump_flow: float = 1e-3
    pump_band: float = 1e6
    accumulator: float = 4e-3
    da_bits: int = 12
    voltage_limit: float = 5.0

    @property
    def n(self) -> int:
        return len(self.area_a)

    @classmethod
    def from_params(cls, p: dict, axes=(0, 1, 2) * 6, centres=None) -> 'ActuatorParams':
        """Build from the machine parameters for the given axis sequence.

        ``centres``: rotary stroke centre per actuator (the leg's outward
        direction in its leg frame) [rad]; ignored for the pistons.
        """
        axes = np.asarray(axes, int)
        half = p['leg.alpha_half_range']
        centres = np.zeros(len(axes)) if centres is None else np.asarray(centres, float)
        rot = p['hydraulics.rot_displacement']
        by_axis = lambda key: np.asarray(p[key], float)[axes]  # noqa: E731
        area_a = np.array([*p['hydraulics.area_a'], rot])[axes]
        area_b = np.array([*p['hydraulics.area_b'], rot])[axes]
        lo = np.array([p['leg.s_r_range'][0], p['leg.s_v_range'][0], -half])[axes]
        hi = np.array([p['leg.s_r_range'][1], p['leg.s_v_range'][1], half])[axes]
        shift = np.where(axes == 2, centres, 0.0)
        h = 'hydraulics.'
        return cls(area_a=area_a, area_b=area_b, lo=lo + shift, hi=hi + shift,
                   k_f=by_axis(h + 'valve_gain'), coulomb=by_axis(h + 'coulomb_friction'),
                   stiction=by_axis(h + 'stiction_friction'), viscous=by_axis(h + 'viscous_friction'),
                   mass=by_axis(h + 'piston_mass'), k_leg=by_axis(h + 'leg_stiffness'),
                   c_leg=by_axis(h + 'leg_damping'), hose_c=by_axis(h + 'hose_compliance'), axis=axes,
                   supply=p[h + 'supply_pressure'], max_pressure=p[h + 'max_pressure'],
                   bulk=p[h + 'bulk_modulus'], hose_volume=p[h + 'hose_volume'],
                   deadzone=p[h + 'valve_deadzone'],
                   underlap=p[h + 'valve_underlap'], leakage=p[h + 'leakage'],
                   vapour=p[h + 'vapour_pressure'], v_stick=p[h + 'stiction_velocity'],
                   pump_flow=p[h + 'pump_flow'], pump_band=p[h + 'pump_band'],
                   accumulator=p[h + 'accumulator_volume'], da_bits=p[h + 'da_bits'],
                   voltage_limit=p[h + 'voltage_limit'])

    def with_(self, **changes) -> 'ActuatorParams':
        """A copy with some fields replaced (scalars broadcast to arrays)."""
        n = self.n
        fixed = {k: (np.full(n, float(v)) if isinstance(getattr(self, k), np.ndarray) and np.ndim(v) == 0
                     else v) for k, v in changes.items()}
        return replace(self, **fixed)


@dataclass
class HydraulicState:
    """Piston positions and speeds, chamber pressures (gauge), supply pressure."""

    x: np.ndarray
    v: np.ndarray
    pa: np.ndarray
    pb: np.ndarray
    ps: float
    flow: float = 0.0  # [m^3/s] drawn from the supply in the last step


@dataclass
class HydraulicModel:
    """The actuators of :class:`ActuatorParams`, stepped with :meth:`step`."""

    params: ActuatorParams
    compiled: bool = True          # False: the same kernel as plain Python (scripts/bench_leg.py compares)
    state: HydraulicState = field(init=False)

    def __post_init__(self):
        a = self.params
        self._kernel = _rk4 if self.compiled else getattr(_rk4, 'py_func', _rk4)
        self._table = np.ascontiguousarray(np.stack([getattr(a, k) for k in _COLUMNS], axis=1), float)
        self._shared = np.array([getattr(a, k) for k in _SHARED], float)
        x = np.clip(np.zeros(a.n), a.lo, a.hi)
        self.state = HydraulicState(x, np.zeros(a.n), np.full(a.n, a.supply / 2), np.full(a.n, a.supply / 2),
                                    a.supply)

    # -- set-up ---------------------------------------------------------------
    def set_state(self, x, force=0.0, v=0.0, pb=None):
        """Pistons at ``x`` holding hydraulic force ``force``; b-chamber at ``pb`` (default half supply)."""
        a = self.params
        x = np.clip(np.broadcast_to(np.asarray(x, float), (a.n,)).copy(), a.lo, a.hi)
        pb = np.full(a.n, a.supply / 2 if pb is None else pb)
        pa = (np.broadcast_to(force, (a.n,)) + pb * a.area_b) / a.area_a
        pa = np.clip(pa, 0.0, a.supply)
        self.state = HydraulicState(x, np.broadcast_to(np.asarray(v, float), (a.n,)).copy(), pa, pb, a.supply)

    # -- model ----------------------------------------------------------------
    def force(self, pa=None, pb=None) -> np.ndarray:
        """Hydraulic force p_a A_a - p_b A_b (Eq. 72 with true pressures)."""
        s, a = self.state, self.params
        pa = s.pa if pa is None else pa
        pb = s.pb if pb is None else pb
        return pa * a.area_a - pb * a.area_b

    def step(self, dt: float, voltage, x_load, v_load) -> np.ndarray:
        """Advance ``dt`` with valve ``voltage`` [V] and the load coordinate held.

        ``voltage`` is what the valve amplifier receives (already DA-converted);
        returns the force passed to the load through the leg spring.
        """
        a, s = self.params, self.state
        n = a.n
        x, v, pa, pb = s.x.copy(), s.v.copy(), s.pa.copy(), s.pb.copy()
        force = np.empty(n)
        flow = self._kernel(dt, _vector(voltage, n), _vector(x_load, n), _vector(v_load, n), s.ps, x, v, pa, pb,
                            force, self._table, self._shared)
        self.state = HydraulicState(x, v, pa, pb, self._supply(dt, flow), flow)
        return force

    def _supply(self, dt: float, demand: float) -> float:
        """Pump + accumulator, implicit Euler: C p' = Q_pump(p) - demand."""
        a = self.params
        ps = self.state.ps
        cap = a.accumulator / (max(ps, 0.0) + ATMOSPHERE)  # isothermal gas: dV/dp = V/p
        g = a.pump_flow / a.pump_band                     # compensator slope [m^3/s/Pa]
        new = (ps + dt / cap * (g * a.supply - demand)) / (1.0 + dt / cap * g)
        if new < a.supply - a.pump_band:                  # full flow: explicit is exact enough
            new = ps + dt / cap * (a.pump_flow - demand)
        return float(min(max(new, 0.0), a.supply))


# -- the kernel: scalar code per actuator, compiled by numba when available --
_COLUMNS = ('area_a', 'area_b', 'lo', 'hi', 'k_f', 'coulomb', 'stiction', 'viscous', 'mass', 'k_leg', 'c_leg',
            'hose_c')
_SHARED = ('underlap', 'leakage', 'bulk', 'hose_volume', 'vapour', 'max_pressure', 'v_stick', 'voltage_limit',
           'deadzone')


def _vector(value, n: int) -> np.ndarray:
    """``value`` as a contiguous float array of length ``n`` (scalars broadcast; arrays as they are)."""
    if isinstance(value, np.ndarray) and value.shape == (n,) and value.dtype == np.float64:
        return value
    return np.broadcast_to(np.asarray(value, float), (n,)).copy()


@njit
def _root(dp):
    """Signed square root with a 1 bar laminar core: dp / (dp^2 + d0^2)^(1/4)."""
    return dp / math.sqrt(math.sqrt(dp * dp + LAMINAR_DP * LAMINAR_DP))


@njit
def _deriv(x, v, pa, pb, u, ps, xl, vl, c, sh):
    """d/dt (x, v, p_a, p_b) and the supply flow of one actuator (Eq. 62-69)."""
    area_a, area_b, lo, hi, k_f, coulomb, stiction, viscous, mass, k_leg, c_leg, hose_c = (
        c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], c[9], c[10], c[11])
    underlap, leakage, bulk, hose, vapour, pmax, v_stick = sh[0], sh[1], sh[2], sh[3], sh[4], sh[5], sh[6]
    open_pa = max(underlap + u, 0.0)            # P->A and B->T edges
    open_pb = max(underlap - u, 0.0)            # P->B and A->T edges
    in_a = k_f * open_pa * _root(ps - pa)       # dp < 0: back into the supply (flow reversal)
    in_b = k_f * open_pb * _root(ps - pb)
    qa = in_a - k_f * open_pb * max(_root(pa), 0.0)   # check valve: nothing from the tank
    qb = in_b - k_f * open_pa * max(_root(pb), 0.0)
    qv = leakage * (pa - pb)                                      # Eq. 69
    dpa = (qa - area_a * v - qv) / ((hose + area_a * (x - lo)) / bulk + hose_c)   # Eq. 65-68
    dpb = (qb + area_b * v + qv) / ((hose + area_b * (hi - x)) / bulk + hose_c)
    if (pa <= vapour and dpa < 0.0) or (pa >= pmax and dpa > 0.0):   # cavitation / relief
        dpa = 0.0
    if (pb <= vapour and dpb < 0.0) or (pb >= pmax and dpb > 0.0):
        dpb = 0.0
    drive = pa * area_a - pb * area_b - k_leg * (x - xl) - c_leg * (v - vl)
    if abs(v) < v_stick:                        # Karnopp: stuck below breakaway
        friction = drive if abs(drive) <= stiction else math.copysign(coulomb, drive)
    else:
        friction = math.copysign(coulomb, v)
    acc = (drive - friction - viscous * v) / mass                   # Eq. 62
    if (x <= lo and v <= 0.0 and acc < 0.0) or (x >= hi and v >= 0.0 and acc > 0.0):
        acc = 0.0                               # end stop
    return v, acc, dpa, dpb, in_a + in_b


@njit
def _rk4(dt, voltage, xl, vl, ps, x, v, pa, pb, force, table, shared):
    """One classical RK4 step of every actuator in place (valve amplifier: clip to the voltage limit,
    then the dead zone), ``force`` the leg-spring force over it (Fig. 38); returns the supply flow."""
    total = 0.0
    limit, deadzone = shared[7], shared[8]
    for i in range(x.shape[0]):
        c = table[i]
        u = min(max(voltage[i], -limit), limit)
        w = abs(u) - deadzone
        w = w if w > 0.0 else 0.0
        u = w if u > 0.0 else (-w if u < 0.0 else 0.0)
        x0, v0, a0, b0 = x[i], v[i], pa[i], pb[i]
        k1 = _deriv(x0, v0, a0, b0, u, ps, xl[i], vl[i], c, shared)
        k2 = _deriv(x0 + 0.5 * dt * k1[0], v0 + 0.5 * dt * k1[1], a0 + 0.5 * dt * k1[2], b0 + 0.5 * dt * k1[3],
                    u, ps, xl[i], vl[i], c, shared)
        k3 = _deriv(x0 + 0.5 * dt * k2[0], v0 + 0.5 * dt * k2[1], a0 + 0.5 * dt * k2[2], b0 + 0.5 * dt * k2[3],
                    u, ps, xl[i], vl[i], c, shared)
        k4 = _deriv(x0 + dt * k3[0], v0 + dt * k3[1], a0 + dt * k3[2], b0 + dt * k3[3],
                    u, ps, xl[i], vl[i], c, shared)
        # the leg-spring force at the four stages, RK4-weighted: the step's mean force (impulse / dt),
        # what the load receives over the step; the force at the end alone aliases the stiff
        # piston-on-spring mode and is only first-order accurate in dt
        k_leg, c_leg = c[9], c[10]
        force[i] = (k_leg * (x0 - xl[i]) + c_leg * (v0 - vl[i])
                    + 2.0 * (k_leg * (x0 + 0.5 * dt * k1[0] - xl[i]) + c_leg * (v0 + 0.5 * dt * k1[1] - vl[i]))
                    + 2.0 * (k_leg * (x0 + 0.5 * dt * k2[0] - xl[i]) + c_leg * (v0 + 0.5 * dt * k2[1] - vl[i]))
                    + k_leg * (x0 + dt * k3[0] - xl[i]) + c_leg * (v0 + dt * k3[1] - vl[i])) / 6.0
        xn = x0 + dt / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
        vn = v0 + dt / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
        lo, hi = c[2], c[3]
        if (xn <= lo and vn < 0.0) or (xn >= hi and vn > 0.0):
            vn = 0.0
        x[i] = min(max(xn, lo), hi)
        v[i] = vn
        pa[i] = min(max(a0 + dt / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]), shared[4]), shared[5])
        pb[i] = min(max(b0 + dt / 6.0 * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3]), shared[4]), shared[5])
        total += (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4]) / 6.0
    return total


def chamber_rates(params: ActuatorParams, index: int, u: float, pa: float, pb: float, ps: float,
                  x: float | None = None, v: float = 0.0) -> tuple[float, float]:
    """dp_a/dt, dp_b/dt of actuator ``index`` in a given state (the piston held at its load)."""
    model_table = np.array([getattr(params, k)[index] for k in _COLUMNS], float)
    shared = np.array([getattr(params, k) for k in _SHARED], float)
    x = 0.5 * (params.lo[index] + params.hi[index]) if x is None else x
    _, _, dpa, dpb, _ = _deriv(x, v, pa, pb, u, ps, x, v, model_table, shared)
    return dpa, dpb
