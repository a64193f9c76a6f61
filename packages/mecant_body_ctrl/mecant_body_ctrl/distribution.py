"""Leg force distribution (thesis 4.3, 4.3.1, App. B, C).

Public API (names fixed; users and tests call them):

* :func:`pseudoinverse` — minimum norm over all 3N components (Eq. 34-38).
* :func:`two_phase` — horizontal forces first, then vertical forces with the
  corrected torques (Eq. 39-53), closed form of App. B and C built on the sums
  of Eq. 41-43; optimisation plane ``"body"``, ``"terrain"`` (Eq. 54-55) or
  ``"force_normal"`` (Eq. 56-57).
* :func:`qp` — OSQP with unilateral support, a friction pyramid and actuator
  limits (see :class:`QPDistributor`).

``feet`` is an (N, 3) array of supporting foot positions in the body frame,
N = 3..6; ``wrench`` is (6,) [Fx, Fy, Fz, Tx, Ty, Tz] with torques r x F
(Eq. 31-33). Each returns an (N, 3) array of the forces the ground exerts on
the feet. Bad geometry raises ``ValueError`` naming the problem.
"""
from __future__ import annotations

import math

import numpy as np

from .errors import DegenerateSupport, InfeasibleDistribution

__all__ = ['pseudoinverse', 'two_phase', 'qp', 'equilibrium_matrix', 'resultant', 'plane_rotation',
           'terrain_normal_from_feet', 'QPDistributor', 'PLANES', 'check_inputs', 'vertical_with_thrust',
           'phase_sums', 'horizontal_phase', 'vertical_phase']

PLANES = ('body', 'terrain', 'force_normal')


def check_inputs(feet, wrench, area: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Validate shapes and values; return float arrays. Raises ValueError naming the problem."""
    feet = np.asarray(feet, dtype=float)
    wrench = np.asarray(wrench, dtype=float)
    if feet.ndim != 2 or feet.shape[1] != 3:
        raise ValueError(f'feet must have shape (N, 3), got {feet.shape}')
    n = feet.shape[0]
    if not 3 <= n <= 6:
        raise DegenerateSupport(f'need 3 to 6 supporting feet, got {n}')
    if wrench.shape != (6,):
        raise ValueError(f'wrench must have shape (6,), got {wrench.shape}')
    if not math.isfinite(float(feet.sum())):
        raise ValueError('feet contain NaN or inf')
    if not math.isfinite(float(wrench.sum())):
        raise ValueError('wrench contains NaN or inf')
    if area:
        _check_area(n, phase_sums(feet[:, 0].tolist(), feet[:, 1].tolist()))
    return feet, wrench


def _check_area(n, sums) -> None:
    """Collinear or coincident feet make B B^T and C C^T singular (Eq. 45, 50)."""
    sx, sy, s2x, s2y, sxy = sums
    cxx, cyy, cxy = s2x - sx * sx / n, s2y - sy * sy / n, sxy - sx * sy / n
    if cxx + cyy < 1e-12 or cxx * cyy - cxy * cxy < 1e-6 * (cxx + cyy) ** 2:
        raise DegenerateSupport('feet are collinear (or coincide) in the XY plane: the support has no area')


def equilibrium_matrix(feet: np.ndarray) -> np.ndarray:
    """Matrix A of Eq. 34-35 (6 x 3N), columns [F1x..FNx, F1y..FNy, F1z..FNz].

    Row 5 uses -r_Nx in its last entry (the thesis prints r_Nx; DESIGN §4).
    """
    x, y, z = feet.T
    n = len(feet)
    one, zero = np.ones(n), np.zeros(n)
    return np.array([
        np.r_[one, zero, zero],
        np.r_[zero, one, zero],
        np.r_[zero, zero, one],
        np.r_[zero, -z, y],
        np.r_[z, zero, -x],
        np.r_[-y, x, zero],
    ])


def resultant(feet, forces) -> np.ndarray:
    """Wrench produced by leg forces: sum F and sum r x F (Eq. 28-33)."""
    feet = np.asarray(feet, float)
    forces = np.asarray(forces, float)
    return np.r_[forces.sum(axis=0), np.cross(feet, forces).sum(axis=0)]


def pseudoinverse(feet, wrench) -> np.ndarray:
    """Minimum-norm leg forces over all 3N components (Eq. 37-38 with V_n = 0)."""
    feet, wrench = check_inputs(feet, wrench)
    a = equilibrium_matrix(feet)
    f = a.T @ np.linalg.solve(a @ a.T, wrench)
    return f.reshape(3, -1).T


# --- two-phase closed form ------------------------------------------------------

def plane_rotation(normal) -> np.ndarray:
    """P (Eq. 54, rotation theta about Y after alpha about X) whose optimisation XY plane is
    perpendicular to ``normal`` (P @ normal ∥ +z).

    The thesis gives the plane's inclination angles (Eq. 56-57: theta =
    atan(Fx/Fz), alpha = -atan(Fy/Fz)); the rotation that takes body vectors
    *into* that plane uses the opposite signs, and the exact angle about Y
    uses the YZ length so that the rotated normal has no X component.
    """
    nx, ny, nz = (float(v) for v in normal)
    if not nz > 0:
        raise ValueError(f'optimisation plane normal must point up (z > 0), got {normal}')
    m = math.hypot(ny, nz)
    length = math.hypot(nx, m)
    ca, sa = nz / m, ny / m                 # alpha = atan2(ny, nz), without trigonometry
    ct, st = m / length, -nx / length       # theta = -atan2(nx, m)
    return np.array([[ct, sa * st, ca * st],
                     [0.0, ca, -sa],
                     [-st, sa * ct, ca * ct]])


def terrain_normal_from_feet(feet) -> np.ndarray:
    """Unit normal (z > 0) of the least-squares plane z = a x + b y + c through the feet (4.3.1)."""
    feet = np.asarray(feet, float)
    m = np.ones((len(feet), 3))
    m[:, :2] = feet[:, :2]
    a, b, _ = np.linalg.solve(m.T @ m, m.T @ feet[:, 2])
    n = np.array([-a, -b, 1.0])
    return n / np.linalg.norm(n)


def phase_sums(x, y):
    """The sums of Eq. 41-43 that both phases use (Python floats: N <= 6)."""
    sx, sy = sum(x), sum(y)
    s2x = sum(a * a for a in x)
    s2y = sum(b * b for b in y)
    sxy = sum(a * b for a, b in zip(x, y))
    return sx, sy, s2x, s2y, sxy


def horizontal_phase(x, y, sums, fx, fy, tz):
    """Phase 1 closed form (App. B, Eq. 44-45, 51-52): min-norm F_x, F_y for Fx, Fy, Tz.

    (B B^T)^-1 by its adjugate over the sums sx, sy, s2x + s2y; then
    F_ix = u0 - r_iy u2, F_iy = u1 + r_ix u2 with u = (B B^T)^-1 W_hor.
    """
    n = len(x)
    sx, sy, s2x, s2y, _ = sums
    ns2xy = n * (s2x + s2y)
    xpx, ypy = ns2xy - sx * sx, ns2xy - sy * sy          # App. B Eq. 8
    sxsy = sx * sy
    det = n * (ns2xy - sx * sx - sy * sy)                # Eq. 45
    u0 = (xpx * fx - sxsy * fy + n * sy * tz) / det
    u1 = (-sxsy * fx + ypy * fy - n * sx * tz) / det
    u2 = (n * sy * fx - n * sx * fy + n * n * tz) / det
    return [u0 - b * u2 for b in y], [u1 + a * u2 for a in x]


def vertical_phase(x, y, sums, fz, tx, ty):
    """Phase 2 closed form (App. C, Eq. 48-50, 53): min-norm F_z for Fz and corrected Tx, Ty.

    F_iz = det^-1 [(k1 r_ix + k2 r_iy + k3) Fz + (k4 r_ix + k5 r_iy + k2) Tx
    - (k6 r_ix + k4 r_iy + k1) Ty] with k1..k6 of App. C Eq. 9-14 (k3 printed
    there as s2x s2y - sx^2; it is s2x s2y - sxy^2, the cofactor of C C^T).
    """
    n = len(x)
    sx, sy, s2x, s2y, sxy = sums
    k1 = sxy * sy - s2y * sx
    k2 = sxy * sx - s2x * sy
    k3 = s2x * s2y - sxy * sxy
    k4 = sx * sy - n * sxy
    k5 = n * s2x - sx * sx
    k6 = n * s2y - sy * sy
    det = n * s2x * s2y + 2 * sx * sy * sxy - s2x * sy * sy - n * sxy * sxy - s2y * sx * sx   # Eq. 50
    a_fz, a_tx, a_ty = k1 * fz + k4 * tx - k6 * ty, k2 * fz + k5 * tx - k4 * ty, k3 * fz + k2 * tx - k1 * ty
    return [(a_fz * a + a_tx * b + a_ty) / det for a, b in zip(x, y)]


def two_phase(feet, wrench, plane: str = 'body', terrain_normal=None) -> np.ndarray:
    """Two-phase distribution (4.3): horizontal, then vertical with corrected torques.

    ``plane`` selects the first-phase plane: ``"body"`` (body XY), ``"terrain"``
    (Eq. 54-55; ``terrain_normal`` in the body frame or, when None, the
    least-squares plane through the feet) or ``"force_normal"`` (Eq. 56-57,
    perpendicular to the force reference).
    """
    feet, wrench = check_inputs(feet, wrench, area=False)
    if plane == 'body':
        rot = None
    elif plane == 'terrain':
        normal = terrain_normal_from_feet(feet) if terrain_normal is None else np.asarray(terrain_normal, float)
        if normal.shape != (3,) or not np.all(np.isfinite(normal)):
            raise ValueError(f'terrain_normal must be a finite 3-vector, got {terrain_normal!r}')
        rot = plane_rotation(normal)
    elif plane == 'force_normal':
        if wrench[2] <= 0:
            raise InfeasibleDistribution('plane="force_normal" needs an upward force reference (Fz > 0)')
        rot = plane_rotation(wrench[:3])
    else:
        raise ValueError(f'unknown plane {plane!r}; expected one of {", ".join(PLANES)}')
    if rot is not None:
        feet = feet @ rot.T
        wrench = (wrench.reshape(2, 3) @ rot.T).ravel()
    x, y, z = feet[:, 0].tolist(), feet[:, 1].tolist(), feet[:, 2].tolist()
    w = wrench.tolist()
    sums = phase_sums(x, y)
    _check_area(len(x), sums)
    fx, fy = horizontal_phase(x, y, sums, w[0], w[1], w[5])
    tx = w[3] + sum(a * b for a, b in zip(z, fy))        # Eq. 46
    ty = w[4] - sum(a * b for a, b in zip(z, fx))        # Eq. 47
    fz = vertical_phase(x, y, sums, w[2], tx, ty)
    forces = np.array([fx, fy, fz]).T
    return forces if rot is None else forces @ rot     # P^-1 = P^T (Eq. 55)


def vertical_with_thrust(feet, wrench, thrust) -> np.ndarray:
    """Decomposed control (6.2): vertical forces for the measured horizontal thrusts.

    The horizontal actuators are position-controlled, so their forces are
    what they are: ``thrust`` (N x 2, body frame, measured and filtered) takes
    the place of the first phase, and its tilting effect enters the torques
    of the vertical set by Eq. 46-47. Returns (N, 3): the thrusts and the
    minimum-norm vertical forces (App. C).
    """
    feet, wrench = check_inputs(feet, wrench, area=False)
    thrust = np.asarray(thrust, float)
    if thrust.shape != (len(feet), 2) or not np.all(np.isfinite(thrust)):
        raise ValueError(f'thrust must be finite, one (F_x, F_y) per foot, got shape {thrust.shape}')
    x, y, z = feet[:, 0].tolist(), feet[:, 1].tolist(), feet[:, 2].tolist()
    sums = phase_sums(x, y)
    _check_area(len(x), sums)
    fx, fy = thrust[:, 0].tolist(), thrust[:, 1].tolist()
    tx = float(wrench[3]) + sum(a * b for a, b in zip(z, fy))        # Eq. 46
    ty = float(wrench[4]) - sum(a * b for a, b in zip(z, fx))        # Eq. 47
    fz = vertical_phase(x, y, sums, float(wrench[2]), tx, ty)
    return np.array([fx, fy, fz]).T


# --- quadratic program ---------------------------------------------------------------

class QPDistributor:
    """OSQP leg force distribution with the constraints the pseudoinverse lacks.

    Cost: the thesis's aim — small tangential forces (weight ``w_tangential``)
    and evenly shared normal forces — as 0.5 f^T H f with H diagonal in the
    terrain frame. Constraints: the wrench exactly (Eq. 34); F_n >= f_min;
    the friction pyramid |F_t1|, |F_t2| <= mu F_n in the terrain frame; and,
    when joint states are given, the actuator limits of Table 1 through each
    leg's Jacobian (tau = -J^T F, App. A Eq. 16, F being the ground's force).

    Set up once per support-set size (the sparsity pattern depends on N only);
    each call updates the matrix values and bounds and warm-starts from the
    previous solution. Infeasible problems raise
    :class:`~mecant_body_ctrl.errors.InfeasibleDistribution`; a solution is
    checked against every constraint before it is returned.
    """

    def __init__(self, mu: float = 0.5, min_normal: float = 200.0, w_tangential: float = 10.0,
                 eps: float = 1e-7, tolerance: float = 1.0):
        if not (0 < mu <= 5):
            raise ValueError(f'mu must be in (0, 5], got {mu}')
        if min_normal < 0:
            raise ValueError(f'min_normal must be >= 0, got {min_normal}')
        self.mu, self.min_normal, self.w_t = float(mu), float(min_normal), float(w_tangential)
        self.eps, self.tolerance = eps, tolerance   # solver and check tolerance [N]
        self._solvers: dict[int, object] = {}
        self.setups = 0

    def _matrices(self, feet, rot, jac):
        """Dense cost H and constraint matrix: wrench rows (6), then per foot
        [normal, 4 pyramid faces, 3 actuator forces] acting on its [x, y, z]."""
        n = len(feet)
        a = np.zeros((6 + 8 * n, 3 * n))
        x, y, z = feet.T
        a[0, 0::3] = a[1, 1::3] = a[2, 2::3] = 1.0
        a[3, 1::3], a[3, 2::3] = -z, y          # Tx = y Fz - z Fy
        a[4, 0::3], a[4, 2::3] = z, -x          # Ty = z Fx - x Fz (row 5 of Eq. 35, corrected)
        a[5, 0::3], a[5, 1::3] = -y, x          # Tz = x Fy - y Fx
        t1, t2, nn = rot                        # rows of P: tangential axes and normal, body frame
        face = np.array([nn, t1 - self.mu * nn, -t1 - self.mu * nn, t2 - self.mu * nn, -t2 - self.mu * nn])
        w = rot.T @ np.diag([self.w_t, self.w_t, 1.0]) @ rot
        h = np.zeros((3 * n, 3 * n))
        for i in range(n):
            r, c = 6 + 8 * i, slice(3 * i, 3 * i + 3)
            a[r:r + 5, c] = face
            a[r + 5:r + 8, c] = -jac[i].T
            h[c, c] = w
        return a, h

    def _setup(self, n, a, h, lo, hi):
        """Create the solver for N feet on the structural sparsity pattern, once.

        Returns the solver and, for A and the upper triangle of H, the (row,
        col) indices in CSC data order, so later calls update values in place.
        """
        import osqp
        import scipy.sparse as sp
        pat_a = np.zeros(a.shape, bool)
        pat_a[:6] = True
        pat_h = np.zeros(h.shape, bool)
        for i in range(n):
            pat_a[6 + 8 * i:14 + 8 * i, 3 * i:3 * i + 3] = True
            pat_h[3 * i:3 * i + 3, 3 * i:3 * i + 3] = np.triu(np.ones((3, 3), bool))
        maps = []
        for pat in (pat_a, pat_h):
            cols, rows = np.nonzero(pat.T)           # column-major = CSC data order
            maps.append((rows, cols))
        (ar, ac), (hr, hc) = maps
        a_sp = sp.csc_matrix((a[ar, ac], (ar, ac)), shape=a.shape)
        h_sp = sp.csc_matrix((h[hr, hc], (hr, hc)), shape=h.shape)
        solver = osqp.OSQP()
        solver.setup(P=h_sp, q=np.zeros(3 * n), A=a_sp, l=lo, u=hi, verbose=False, warm_starting=True,
                     eps_abs=self.eps, eps_rel=self.eps, polishing=True, max_iter=4000)
        self.setups += 1
        return solver, maps

    def solve(self, feet, wrench, terrain_normal=None, jacobians=None, actuator_limits=None) -> np.ndarray:
        """Distribute ``wrench`` over ``feet``; see the class docstring.

        ``jacobians``: (N, 3, 3) leg Jacobians (App. A Eq. 15, body-frame axes);
        ``actuator_limits``: (N, 3, 2) [min, max] of F_r, F_v, T_r. Both or neither.
        """
        feet, wrench = check_inputs(feet, wrench)
        n = len(feet)
        normal = terrain_normal_from_feet(feet) if terrain_normal is None else np.asarray(terrain_normal, float)
        rot = plane_rotation(normal)
        if jacobians is None:
            jac = np.zeros((n, 3, 3))
            lim = np.tile([-np.inf, np.inf], (n, 3, 1))
        else:
            jac = np.asarray(jacobians, float)
            lim = np.asarray(actuator_limits, float)
            if jac.shape != (n, 3, 3) or lim.shape != (n, 3, 2):
                raise ValueError(f'jacobians must be ({n}, 3, 3) and actuator_limits ({n}, 3, 2)')
        a, h = self._matrices(feet, rot, jac)
        lo = np.full(6 + 8 * n, -np.inf)
        hi = np.zeros(6 + 8 * n)
        lo[:6] = hi[:6] = wrench
        lo[6::8] = self.min_normal
        hi[6::8] = np.inf
        for k in range(3):
            lo[11 + k::8] = lim[:, k, 0]
            hi[11 + k::8] = lim[:, k, 1]
        entry = self._solvers.get(n)
        if entry is None:
            entry = self._solvers[n] = self._setup(n, a, h, lo, hi)
        else:
            (ar, ac), (hr, hc) = entry[1]
            entry[0].update(Px=h[hr, hc], Ax=a[ar, ac], l=lo, u=hi)
        res = entry[0].solve(raise_error=False)
        if res.info.status_val not in (1, 2):   # solved, solved inaccurate
            raise InfeasibleDistribution(f'QP {res.info.status}: no leg forces meet the wrench with '
                                         f'F_n >= {self.min_normal:g} N, mu = {self.mu:g} and the actuator limits')
        f = res.x.reshape(n, 3)
        self._verify(f, feet, wrench, rot, jac, lim)
        return f

    def _verify(self, f, feet, wrench, rot, jac, lim):
        tol = self.tolerance
        err = np.abs(resultant(feet, f) - wrench).max()
        local = f @ rot.T
        tau = -np.einsum('nij,ni->nj', jac, f)
        bad = []
        if err > tol * 10:
            bad.append(f'wrench error {err:.3g}')
        if np.any(local[:, 2] < self.min_normal - tol):
            bad.append(f'F_n {local[:, 2].min():.1f} N below {self.min_normal:g} N')
        if np.any(np.abs(local[:, :2]) > self.mu * local[:, 2:3] + tol):
            bad.append('friction pyramid')
        if np.any(tau < lim[:, :, 0] - tol) or np.any(tau > lim[:, :, 1] + tol):
            bad.append('actuator limits')
        if bad:
            raise InfeasibleDistribution('QP solution violates ' + ', '.join(bad) + '; refused')


_default_qp: dict[tuple, QPDistributor] = {}


def qp(feet, wrench, *, mu: float = 0.5, min_normal: float = 200.0, terrain_normal=None,
       jacobians=None, actuator_limits=None) -> np.ndarray:
    """OSQP distribution (see :class:`QPDistributor`); one warm-started solver per (mu, min_normal)."""
    key = (float(mu), float(min_normal))
    dist = _default_qp.get(key)
    if dist is None:
        dist = _default_qp[key] = QPDistributor(mu=mu, min_normal=min_normal)
    return dist.solve(feet, wrench, terrain_normal=terrain_normal, jacobians=jacobians,
                      actuator_limits=actuator_limits)
