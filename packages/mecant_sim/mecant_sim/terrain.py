"""Terrain under the feet: floor, heightfield, patches and the elasto-plastic soil (thesis 2.3, 6.2).

The feet touch the ground through this module, not through PyBullet's
contact solver, so that soil can sink and keep its sinkage, a support can be
taken away and friction can change per patch. For one foot point it gives
the ground height, the normal, the friction coefficient and the normal force
of an elasto-plastic soil law:

* envelope (virgin loading): ``F = k_plastic * d`` for penetration ``d``
  below the undisturbed surface: loading the soil compacts it;
* unloading / reloading: ``F = k_elastic * (d - z_p)`` with the permanent
  sinkage ``z_p`` that the envelope left (``z_p = d - F / k_elastic``);
  the force never pulls (``F >= 0``), so an unloaded foot leaves a footprint
  ``z_p`` deep; plus a damping term while in contact.

A rigid floor is the limit ``k_plastic = k_elastic = floor_stiffness``.

A soil patch with a strength (cohesion ``c``, friction angle ``phi``, unit
weight ``gamma``) also holds a sunk foot and can fail under it:

* **lateral grip** (thesis 4.3, Fig. 26: a sunk foot "has a good grip
  sideways"): the foot's buried face, as wide as the foot, pushes a wedge of
  soil ahead of it; the passive earth pressure of Rankine,
  ``sigma_p(z) = gamma z K_p + 2 c sqrt(K_p)``, ``K_p = tan^2(45 deg + phi/2)``,
  integrated over the sinkage ``d`` gives the bulldozing resistance
  ``R = b (gamma d^2 K_p / 2 + 2 c d sqrt(K_p))`` (Bekker 1956, Wong,
  *Theory of Ground Vehicles*, 2.x "bulldozing resistance"), added to the
  Coulomb limit ``mu F_n`` of the tangential force;
* **bearing limit**: the plastic envelope is capped by Terzaghi's bearing
  capacity of a circular footing of the foot's diameter ``B`` buried ``d``,
  ``q = 1.3 c N_c + gamma d N_q + 0.3 gamma B N_gamma`` over the foot's area,
  with ``N_q = e^(pi tan phi) K_p``, ``N_c = (N_q - 1) cot phi`` (pi + 2 at
  phi = 0), ``N_gamma = 2 (N_q + 1) tan phi`` (Prandtl, Reissner, Vesic):
  a foot loaded beyond it keeps sinking.

A patch without a strength (all three zero) has neither.

The per-foot arithmetic is scalar kernels over arrays (:func:`Terrain.arrays`,
``FootContact.state``), compiled by numba (:mod:`mecant_sim.jit`):
:func:`feet_forces` serves the six feet of a physics step in one call.
Pure numpy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .jit import njit

__all__ = ['Patch', 'Terrain', 'FootContact', 'soil_force', 'feet_forces']

FLOOR_STIFFNESS = 2.0e6   # [N/m] rigid floor penalty (1 mm under a 2 kN foot)
FLOOR_DAMPING = 2.0e4     # [N s/m]
TANGENT_STIFFNESS = 1.0e5  # [N/m] stick spring of the friction model
TANGENT_DAMPING = 2.0e3    # [N s/m]
KINDS = ('soil', 'slippery', 'hole', 'support')
SOIL, SLIPPERY, HOLE, SUPPORT = range(4)
# columns of Terrain.arrays()'s patch table
KIND, CX, CY, SX, SY, FRICTION, K_PLASTIC, K_ELASTIC, DAMPING, DEPTH, HEIGHT, RELEASED, SCALE, COHESION, \
    FRICTION_ANGLE, UNIT_WEIGHT = range(16)
# FootContact.state: permanent sinkage, footprint (x, y, set), friction anchor (x, y, z, set), sinkage
Z_P, FOOT_X, FOOT_Y, FOOT_SET, ANCHOR_X, ANCHOR_Y, ANCHOR_Z, ANCHOR_SET, SINKAGE = range(9)


@dataclass
class Patch:
    """A rectangle of the ground with its own property (scenario ``patches``)."""

    name: str
    kind: str                       # soil | slippery | hole | support
    centre: tuple[float, float]
    size: tuple[float, float]
    friction: float | None = None   # slippery (or any patch) friction coefficient
    k_plastic: float = 0.0          # soil envelope [N/m]
    k_elastic: float = 0.0          # soil unloading stiffness [N/m]
    damping: float = 0.0            # soil damping [N s/m]
    depth: float = 0.0              # hole depth [m]
    height: float = 0.0             # support top above the floor [m]
    released: bool = False          # support taken away (fork lift, 6.2)
    scale: float = 1.0              # soil stiffness scale (SimEvent SET_SOIL)
    cohesion: float = 0.0           # soil strength: cohesion c [Pa]
    friction_angle: float = 0.0     # internal friction angle phi [deg]
    unit_weight: float = 0.0        # gamma [N/m^3]

    def contains(self, x: float, y: float) -> bool:
        return bool(_inside(np.array(self.row()), x, y))

    def row(self) -> list[float]:
        """The patch as a row of the kernels' table (columns ``KIND`` .. ``UNIT_WEIGHT``)."""
        return [KINDS.index(self.kind), self.centre[0], self.centre[1], self.size[0], self.size[1],
                math.nan if self.friction is None else self.friction, self.k_plastic, self.k_elastic,
                self.damping, self.depth, self.height, float(self.released), self.scale, self.cohesion,
                self.friction_angle, self.unit_weight]


@njit
def soil_force(d: float, ddot: float, z_p: float, k_plastic: float, k_elastic: float,
               damping: float, bearing: float = math.inf) -> tuple[float, float]:
    """Normal force and new permanent sinkage for penetration ``d`` (elasto-plastic law; the
    envelope capped at the ``bearing`` capacity [N] at this depth)."""
    if d <= z_p:
        return 0.0, z_p
    elastic = k_elastic * (d - z_p)
    envelope = min(k_plastic * d, bearing)
    if elastic > envelope:             # on the virgin curve: the soil yields
        z_p = d - envelope / k_elastic
        elastic = envelope
    return max(0.0, elastic + damping * ddot), z_p


class FootContact:
    """Per-foot contact memory: footprint, permanent sinkage, friction anchor (a row of
    ``state``, columns ``Z_P`` .. ``SINKAGE``; the simulator's six rows are one array)."""

    def __init__(self, state: np.ndarray | None = None):
        self.state = np.zeros(9) if state is None else state

    @property
    def z_p(self) -> float:
        return float(self.state[Z_P])

    @property
    def sinkage(self) -> float:
        """Current depth below the undisturbed surface [m] (the footprint's, in the air)."""
        return float(self.state[SINKAGE])


@dataclass
class Terrain:
    """Floor (z = 0), optional heightfield, and patches."""

    friction: float = 0.7
    patches: list[Patch] = field(default_factory=list)
    grid: np.ndarray | None = None        # heightfield heights [m], rows along y
    grid_origin: tuple[float, float] = (0.0, 0.0)
    grid_step: float = 0.25

    def patch(self, name: str) -> Patch:
        for p in self.patches:
            if p.name == name:
                return p
        raise KeyError(f'patch: no patch named {name!r} (have: {", ".join(p.name for p in self.patches)})')

    def arrays(self) -> tuple:
        """The terrain as the kernels take it: (grid (0 x 0 without one), grid origin and step,
        patch table, friction). A copy: take it again after a patch changes."""
        grid = np.zeros((0, 0)) if self.grid is None else np.ascontiguousarray(self.grid, float)
        table = np.array([p.row() for p in self.patches], float).reshape(-1, UNIT_WEIGHT + 1)
        return grid, np.array([*self.grid_origin, self.grid_step], float), table, float(self.friction)

    def base_height(self, x: float, y: float) -> float:
        """Undisturbed rigid ground height under (x, y), before supports and soil."""
        return _base_height(x, y, *self.arrays()[:3])

    def surface(self, x: float, y: float) -> tuple[float, Patch | None, float]:
        """(height, soil patch or None, friction) of the ground a foot at (x, y) meets."""
        h, soil, mu = _surface(x, y, *self.arrays())
        return h, None if soil < 0 else self.patches[soil], mu

    def normal(self, x: float, y: float) -> tuple[float, float, float]:
        """Ground normal from the heightfield slope (the floor's z otherwise)."""
        return _normal(x, y, *self.arrays()[:3])

    def contact_force(self, c: FootContact, pos, vel, dt: float, radius: float = 0.1) -> tuple[float, float, float]:
        """Force of the ground on a foot at ``pos`` moving at ``vel`` (world frame) [N]."""
        return _contact(c.state, *map(float, pos), *map(float, vel), radius, *self.arrays())


@njit
def soil_strength(row, d, radius):
    """(bulldozing resistance [N], bearing capacity [N]) of soil patch ``row`` for a foot of
    ``radius`` sunk ``d`` (module docstring: Rankine, Terzaghi); (0, inf) without a strength."""
    c, gamma = row[COHESION], row[UNIT_WEIGHT]
    if c == 0.0 and gamma == 0.0:
        return 0.0, math.inf
    t = math.tan(math.radians(row[FRICTION_ANGLE]))
    k_p = (t + math.sqrt(1.0 + t * t)) ** 2            # tan^2(45 deg + phi / 2)
    b = 2.0 * radius
    lateral = b * (0.5 * gamma * d * d * k_p + 2.0 * c * d * math.sqrt(k_p))
    n_q = math.exp(math.pi * t) * k_p
    n_c = (n_q - 1.0) / t if t > 1e-9 else math.pi + 2.0
    n_gamma = 2.0 * (n_q + 1.0) * t
    q = 1.3 * c * n_c + gamma * d * n_q + 0.3 * gamma * b * n_gamma
    return lateral, q * math.pi * radius * radius


@njit
def _inside(row, x, y):
    return abs(x - row[CX]) <= row[SX] / 2 and abs(y - row[CY]) <= row[SY] / 2


@njit
def _base_height(x, y, grid, meta, table):
    """Undisturbed rigid ground height: the heightfield (bilinear) less the holes."""
    h = 0.0
    rows, cols = grid.shape
    if rows > 0:
        gx = (x - meta[0]) / meta[2]
        gy = (y - meta[1]) / meta[2]
        if 0 <= gx and gx < cols - 1 and 0 <= gy and gy < rows - 1:
            i, j = int(gy), int(gx)
            fx, fy = gx - j, gy - i
            h = ((1 - fx) * (1 - fy) * grid[i, j] + fx * (1 - fy) * grid[i, j + 1]
                 + (1 - fx) * fy * grid[i + 1, j] + fx * fy * grid[i + 1, j + 1])
    for k in range(table.shape[0]):
        if table[k, KIND] == HOLE and _inside(table[k], x, y):
            h -= table[k, DEPTH]
    return h


@njit
def _surface(x, y, grid, meta, table, friction):
    """(height, soil patch index or -1, friction) of the ground a foot at (x, y) meets."""
    h, soil, mu = _base_height(x, y, grid, meta, table), -1, friction
    for k in range(table.shape[0]):
        row = table[k]
        if not _inside(row, x, y):
            continue
        if row[KIND] == SUPPORT and row[RELEASED] == 0.0:
            h = max(h, row[HEIGHT])
            soil = -1
        elif row[KIND] == SOIL:
            soil = k
        if not math.isnan(row[FRICTION]):
            mu = row[FRICTION]
    return h, soil, mu


@njit
def _normal(x, y, grid, meta, table):
    if grid.shape[0] == 0:
        return 0.0, 0.0, 1.0
    eps = 0.05
    dx = (_base_height(x + eps, y, grid, meta, table) - _base_height(x - eps, y, grid, meta, table)) / (2 * eps)
    dy = (_base_height(x, y + eps, grid, meta, table) - _base_height(x, y - eps, grid, meta, table)) / (2 * eps)
    n = math.sqrt(dx * dx + dy * dy + 1.0)
    return -dx / n, -dy / n, 1.0 / n


@njit
def _contact(c, x, y, z, vx, vy, vz, radius, grid, meta, table, friction):
    """Ground force on one foot; updates its contact state ``c`` in place."""
    h, soil, mu = _surface(x, y, grid, meta, table, friction)
    nx, ny, nz = _normal(x, y, grid, meta, table)
    d = h - z                                   # penetration below the undisturbed surface
    if soil >= 0 and c[FOOT_SET] != 0.0 and math.hypot(x - c[FOOT_X], y - c[FOOT_Y]) > radius:
        c[Z_P] = 0.0                             # a fresh spot: no footprint yet
    if d <= 0.0 or (soil >= 0 and d <= c[Z_P]):
        c[ANCHOR_SET] = 0.0
        c[SINKAGE] = 0.0 if soil < 0 else c[Z_P]    # the footprint left under the foot
        return 0.0, 0.0, 0.0
    vn = vx * nx + vy * ny + vz * nz
    grip = 0.0                                  # bulldozing resistance of the soil around a sunk foot
    if soil < 0:
        fn = max(0.0, FLOOR_STIFFNESS * d - FLOOR_DAMPING * vn)
    else:
        s = table[soil]
        grip, bearing = soil_strength(s, d, radius)
        fn, c[Z_P] = soil_force(d, -vn, c[Z_P], s[K_PLASTIC] * s[SCALE], s[K_ELASTIC] * s[SCALE], s[DAMPING],
                                bearing)
        c[FOOT_X], c[FOOT_Y], c[FOOT_SET] = x, y, 1.0
    c[SINKAGE] = d
    if fn <= 0.0:
        c[ANCHOR_SET] = 0.0
        c[SINKAGE] = c[Z_P] if soil >= 0 else 0.0
        return 0.0, 0.0, 0.0
    # friction: a stick spring to an anchor that slides when it would exceed mu * Fn (+ the grip)
    if c[ANCHOR_SET] == 0.0:
        c[ANCHOR_X], c[ANCHOR_Y], c[ANCHOR_Z], c[ANCHOR_SET] = x, y, z, 1.0
    ox, oy, oz = x - c[ANCHOR_X], y - c[ANCHOR_Y], z - c[ANCHOR_Z]
    on = ox * nx + oy * ny + oz * nz
    ox, oy, oz = ox - on * nx, oy - on * ny, oz - on * nz
    tx, ty, tz = vx - vn * nx, vy - vn * ny, vz - vn * nz
    fx = -TANGENT_STIFFNESS * ox - TANGENT_DAMPING * tx
    fy = -TANGENT_STIFFNESS * oy - TANGENT_DAMPING * ty
    fz = -TANGENT_STIFFNESS * oz - TANGENT_DAMPING * tz
    norm = math.sqrt(fx * fx + fy * fy + fz * fz)
    limit = mu * fn + grip
    if norm > limit:                            # slip: the anchor slides with the foot
        k = limit / norm
        fx, fy, fz = fx * k, fy * k, fz * k
        c[ANCHOR_X], c[ANCHOR_Y], c[ANCHOR_Z] = x + fx / TANGENT_STIFFNESS, y + fy / TANGENT_STIFFNESS, \
            z + fz / TANGENT_STIFFNESS
    return fn * nx + fx, fn * ny + fy, fn * nz + fz


@njit
def feet_forces(pos, vel, state, radius, grid, meta, table, friction, out):
    """Ground force on every foot (rows of ``pos``, ``vel``; world frame) into ``out``; contact
    ``state`` rows updated in place."""
    for i in range(pos.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = _contact(state[i], pos[i, 0], pos[i, 1], pos[i, 2],
                                                   vel[i, 0], vel[i, 1], vel[i, 2], radius, grid, meta, table,
                                                   friction)
