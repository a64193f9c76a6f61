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
Pure numpy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ['Patch', 'Terrain', 'FootContact', 'soil_force']

FLOOR_STIFFNESS = 2.0e6   # [N/m] rigid floor penalty (1 mm under a 2 kN foot)
FLOOR_DAMPING = 2.0e4     # [N s/m]
TANGENT_STIFFNESS = 1.0e5  # [N/m] stick spring of the friction model
TANGENT_DAMPING = 2.0e3    # [N s/m]
ZERO = (0.0, 0.0, 0.0)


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

    def contains(self, x: float, y: float) -> bool:
        return abs(x - self.centre[0]) <= self.size[0] / 2 and abs(y - self.centre[1]) <= self.size[1] / 2


def soil_force(d: float, ddot: float, z_p: float, k_plastic: float, k_elastic: float,
               damping: float) -> tuple[float, float]:
    """Normal force and new permanent sinkage for penetration ``d`` (elasto-plastic law)."""
    if d <= z_p:
        return 0.0, z_p
    elastic = k_elastic * (d - z_p)
    envelope = k_plastic * d
    if elastic > envelope:             # on the virgin curve: the soil yields
        z_p = d - envelope / k_elastic
        elastic = envelope
    return max(0.0, elastic + damping * ddot), z_p


@dataclass
class FootContact:
    """Per-foot contact memory: footprint, permanent sinkage, friction anchor."""

    z_p: float = 0.0
    footprint: tuple[float, float] | None = None
    anchor: tuple[float, float, float] | None = None
    sinkage: float = 0.0            # current depth below the undisturbed surface [m]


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

    def base_height(self, x: float, y: float) -> float:
        """Undisturbed rigid ground height under (x, y), before supports and soil."""
        h = 0.0
        if self.grid is not None:
            gx = (x - self.grid_origin[0]) / self.grid_step
            gy = (y - self.grid_origin[1]) / self.grid_step
            rows, cols = self.grid.shape
            if 0 <= gx < cols - 1 and 0 <= gy < rows - 1:
                i, j = int(gy), int(gx)
                fx, fy = gx - j, gy - i
                g = self.grid
                h = ((1 - fx) * (1 - fy) * g[i, j] + fx * (1 - fy) * g[i, j + 1]
                     + (1 - fx) * fy * g[i + 1, j] + fx * fy * g[i + 1, j + 1])
        for p in self.patches:
            if p.kind == 'hole' and p.contains(x, y):
                h -= p.depth
        return h

    def surface(self, x: float, y: float) -> tuple[float, Patch | None, float]:
        """(height, soil patch or None, friction) of the ground a foot at (x, y) meets."""
        h, soil, mu = self.base_height(x, y), None, self.friction
        for p in self.patches:
            if not p.contains(x, y):
                continue
            if p.kind == 'support' and not p.released:
                h = max(h, p.height)
                soil = None
            elif p.kind == 'soil':
                soil = p
            if p.friction is not None:
                mu = p.friction
        return h, soil, mu

    def normal(self, x: float, y: float, eps: float = 0.05) -> tuple[float, float, float]:
        """Ground normal from the heightfield slope (the floor's z otherwise)."""
        if self.grid is None:
            return (0.0, 0.0, 1.0)
        dx = (self.base_height(x + eps, y) - self.base_height(x - eps, y)) / (2 * eps)
        dy = (self.base_height(x, y + eps) - self.base_height(x, y - eps)) / (2 * eps)
        n = math.sqrt(dx * dx + dy * dy + 1.0)
        return (-dx / n, -dy / n, 1.0 / n)

    def contact_force(self, c: FootContact, pos, vel, dt: float, radius: float = 0.1) -> tuple[float, float, float]:
        """Force of the ground on a foot at ``pos`` moving at ``vel`` (world frame) [N].

        Plain float arithmetic: this runs for six feet every millisecond.
        """
        x, y, z = pos
        h, soil, mu = self.surface(x, y)
        nx, ny, nz = (0.0, 0.0, 1.0) if self.grid is None else self.normal(x, y)
        d = h - z                                   # penetration below the undisturbed surface
        if soil is not None and c.footprint is not None and math.hypot(x - c.footprint[0], y - c.footprint[1]) > radius:
            c.z_p = 0.0                              # a fresh spot: no footprint yet
        if d <= 0.0 or (soil is not None and d <= c.z_p):
            c.anchor = None
            c.sinkage = 0.0 if soil is None else c.z_p    # the footprint left under the foot
            return ZERO
        vx, vy, vz = vel
        vn = vx * nx + vy * ny + vz * nz
        if soil is None:
            fn = max(0.0, FLOOR_STIFFNESS * d - FLOOR_DAMPING * vn)
        else:
            fn, c.z_p = soil_force(d, -vn, c.z_p, soil.k_plastic * soil.scale, soil.k_elastic * soil.scale,
                                   soil.damping)
            c.footprint = (x, y)
        c.sinkage = d
        if fn <= 0.0:
            c.anchor = None
            c.sinkage = c.z_p if soil is not None else 0.0
            return ZERO
        # friction: a stick spring to an anchor that slides when it would exceed mu * Fn
        if c.anchor is None:
            c.anchor = (x, y, z)
        ox, oy, oz = x - c.anchor[0], y - c.anchor[1], z - c.anchor[2]
        on = ox * nx + oy * ny + oz * nz
        ox, oy, oz = ox - on * nx, oy - on * ny, oz - on * nz
        tx, ty, tz = vx - vn * nx, vy - vn * ny, vz - vn * nz
        fx = -TANGENT_STIFFNESS * ox - TANGENT_DAMPING * tx
        fy = -TANGENT_STIFFNESS * oy - TANGENT_DAMPING * ty
        fz = -TANGENT_STIFFNESS * oz - TANGENT_DAMPING * tz
        norm = math.sqrt(fx * fx + fy * fy + fz * fz)
        limit = mu * fn
        if norm > limit:                            # slip: the anchor slides with the foot
            k = limit / norm
            fx, fy, fz = fx * k, fy * k, fz * k
            c.anchor = (x + fx / TANGENT_STIFFNESS, y + fy / TANGENT_STIFFNESS, z + fz / TANGENT_STIFFNESS)
        return (fn * nx + fx, fn * ny + fy, fn * nz + fz)
