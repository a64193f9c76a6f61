"""Leg force distribution: List 1, closed forms against numeric pseudoinverses,
planes, QP constraints and the documented errors (thesis 4.3)."""
import numpy as np
import pytest
from numpy.testing import assert_allclose

from mecant_body_ctrl import distribution as D
from mecant_body_ctrl.errors import DegenerateSupport, InfeasibleDistribution

LIST1_FEET = np.array([[0.715, 1.2115, -0.61], [0.0, -1.2115, -0.61], [-0.715, 1.2115, -0.61]])
LIST1_WRENCH = np.array([-1800.0, 0.0, 12000.0, 0.0, 0.0, 0.0])
LIST1_FORCES = np.array([[-481.1, -837.9, -481.1], [-105.3, 0.0, 105.3], [3767.8, 6000.0, 2232.2]]).T


def test_list1_reproduced_to_1N():
    assert_allclose(D.two_phase(LIST1_FEET, LIST1_WRENCH), LIST1_FORCES, atol=1.0)


def random_case(rng, n):
    """Feet around the CWVs of MECANT I and a wrench dominated by the weight."""
    x = np.array([0.715, 0.715, 0.0, 0.0, -0.715, -0.715])
    y = np.array([1.2115, -1.2115] * 3)
    idx = rng.choice(6, n, replace=False)
    feet = np.c_[x[idx] + rng.uniform(-0.3, 0.3, n), y[idx] + rng.uniform(-0.2, 0.2, n),
                 rng.uniform(-0.8, -0.45, n)]
    wrench = np.r_[rng.normal(0, 1000, 2), rng.uniform(8000, 16000), rng.normal(0, 800, 3)]
    return feet, wrench


def numeric_two_step(feet, wrench, rot=np.eye(3)):
    """Two-step pseudoinverse with numpy.linalg.pinv (the reference for the closed form)."""
    f_l = feet @ rot.T
    w = np.r_[rot @ wrench[:3], rot @ wrench[3:]]
    x, y, z = f_l.T
    b = np.array([np.r_[np.ones_like(x), 0 * x], np.r_[0 * x, np.ones_like(x)], np.r_[-y, x]])
    fh = np.linalg.pinv(b) @ w[[0, 1, 5]]
    fx, fy = np.split(fh, 2)
    c = np.array([np.ones_like(x), y, -x])
    fz = np.linalg.pinv(c) @ np.array([w[2], w[3] + z @ fy, w[4] - z @ fx])
    return np.c_[fx, fy, fz] @ rot


@pytest.mark.parametrize('n', [3, 4, 5, 6])
def test_every_method_reproduces_the_wrench(n):
    rng = np.random.default_rng(n)
    for _ in range(200):
        feet, wrench = random_case(rng, n)
        scale = np.linalg.norm(wrench)
        for plane in D.PLANES:
            f = D.two_phase(feet, wrench, plane=plane)
            assert np.abs(D.resultant(feet, f) - wrench).max() <= 1e-6 * scale
        f = D.pseudoinverse(feet, wrench)
        assert np.abs(D.resultant(feet, f) - wrench).max() <= 1e-6 * scale


@pytest.mark.parametrize('n', [3, 4, 5, 6])
def test_two_phase_equals_numeric_two_step_pinv(n):
    rng = np.random.default_rng(10 + n)
    for _ in range(200):
        feet, wrench = random_case(rng, n)
        tol = 1e-9 * np.linalg.norm(wrench)           # 1e-9 relative to the wrench
        for plane, rot in (('body', np.eye(3)), ('force_normal', D.plane_rotation(wrench[:3])),
                           ('terrain', D.plane_rotation(D.terrain_normal_from_feet(feet)))):
            ref = numeric_two_step(feet, wrench, rot)
            assert_allclose(D.two_phase(feet, wrench, plane), ref, rtol=1e-9, atol=tol)


def test_pseudoinverse_is_minimum_norm():
    rng = np.random.default_rng(3)
    feet, wrench = random_case(rng, 4)
    a = D.equilibrium_matrix(feet)
    ref = np.linalg.pinv(a) @ wrench
    assert_allclose(D.pseudoinverse(feet, wrench).T.ravel(), ref, atol=1e-6)


def test_force_normal_plane_rotates_the_force_onto_z():
    rot = D.plane_rotation([-3600.0, 1200.0, 12000.0])
    local = rot @ np.array([-3600.0, 1200.0, 12000.0])
    assert_allclose(local[:2], 0.0, atol=1e-9)
    assert local[2] > 0


def test_terrain_plane_given_or_estimated():
    feet = LIST1_FEET.copy()
    feet[:, 2] += 0.2 * feet[:, 0]                        # an 11 degree slope along x
    n = D.terrain_normal_from_feet(feet)
    assert_allclose(n, np.array([-0.2, 0, 1]) / np.hypot(0.2, 1), atol=1e-12)
    assert_allclose(D.two_phase(feet, LIST1_WRENCH, 'terrain'),
                    D.two_phase(feet, LIST1_WRENCH, 'terrain', terrain_normal=n), atol=1e-9)


def test_qp_satisfies_every_constraint_or_says_infeasible():
    rng = np.random.default_rng(7)
    dist = D.QPDistributor(mu=0.5, min_normal=200.0)
    solved = refused = 0
    for _ in range(150):
        n = int(rng.integers(3, 7))
        feet, wrench = random_case(rng, n)
        try:
            f = dist.solve(feet, wrench)
        except InfeasibleDistribution:
            refused += 1
            continue
        solved += 1
        rot = D.plane_rotation(D.terrain_normal_from_feet(feet))
        local = f @ rot.T
        assert np.abs(D.resultant(feet, f) - wrench).max() < 10.0
        assert np.all(local[:, 2] >= 200.0 - 1.0)
        assert np.all(np.abs(local[:, :2]) <= 0.5 * local[:, 2:3] + 1.0)
    assert solved > 50 and refused > 0
    assert dist.setups <= 4            # one set-up per support-set size, then warm updates


def test_qp_respects_actuator_limits():
    from mecant_config import kinematics as K
    hips = np.array([[0.715, 0.45, 0], [0, -0.45, 0], [-0.715, 0.45, 0]])
    joints = np.array([K.inverse(f - h) for f, h in zip(LIST1_FEET, hips)])
    jac = np.array([K.jacobian(j) for j in joints])
    lim = np.tile([[-12250, 18200], [-38800, 25900], [-478, 478]], (3, 1, 1)).astype(float)  # 295 bar
    f = D.qp(LIST1_FEET, LIST1_WRENCH, jacobians=jac, actuator_limits=lim)
    tau = np.array([K.actuator_forces(j, x) for j, x in zip(joints, f)])
    assert np.all(tau <= lim[..., 1] + 1) and np.all(tau >= lim[..., 0] - 1)
    lim[:, 1, 1] = 22800.0                # 260 bar: List 1 needs 24 kN on leg 2's vertical actuator
    with pytest.raises(InfeasibleDistribution, match='infeasible'):
        D.qp(LIST1_FEET, LIST1_WRENCH, jacobians=jac, actuator_limits=lim)


FRONT_HEAVY = np.array([[0.9, 1.3, -0.7], [0.9, -1.3, -0.7], [-0.1, 1.3, -0.7], [-0.1, -1.3, -0.7]])


def test_qp_refuses_where_pinv_asks_for_upward_forces():
    wrench = np.array([3600.0, 0, 12000, 0, 0, 0])      # 0.3 g forward, support polygon behind the cg
    assert D.pseudoinverse(FRONT_HEAVY, wrench)[:, 2].min() < 0
    assert D.two_phase(FRONT_HEAVY, wrench)[:, 2].min() < 0
    with pytest.raises(InfeasibleDistribution, match='infeasible'):
        D.qp(FRONT_HEAVY, wrench)


def test_qp_stays_in_the_friction_pyramid_where_pinv_does_not():
    wrench = np.array([-3600.0, 0, 12000, 0, 0, 0])
    f = D.pseudoinverse(FRONT_HEAVY, wrench)
    assert np.max(np.hypot(f[:, 0], f[:, 1]) / f[:, 2]) > 0.45
    g = D.qp(FRONT_HEAVY, wrench, mu=0.45)
    assert np.max(np.hypot(g[:, 0], g[:, 1]) / g[:, 2]) <= 0.45 + 1e-3
    assert_allclose(D.resultant(FRONT_HEAVY, g), wrench, atol=1.0)


@pytest.mark.parametrize('feet,wrench,error,match', [
    (LIST1_FEET[:2], LIST1_WRENCH, DegenerateSupport, '3 to 6 supporting feet'),
    (np.array([[0, 0, -0.6], [1, 0, -0.6], [2, 0, -0.6]]), LIST1_WRENCH, DegenerateSupport, 'collinear'),
    (LIST1_FEET[:, :2], LIST1_WRENCH, ValueError, r'shape \(N, 3\)'),              # a caller's bug: not a fault
    (LIST1_FEET, LIST1_WRENCH[:5], ValueError, r'wrench must have shape \(6,\)'),
    (np.where(np.eye(3, dtype=bool), np.nan, LIST1_FEET), LIST1_WRENCH, ValueError, 'feet contain NaN'),
    (LIST1_FEET, np.r_[LIST1_WRENCH[:5], np.inf], ValueError, 'wrench contains NaN or inf'),
])
def test_bad_geometry_is_named(feet, wrench, error, match):
    for fn in (D.pseudoinverse, D.two_phase, D.qp):
        with pytest.raises(error, match=match) as got:
            fn(feet, wrench)
        assert (got.type is ValueError) == (error is ValueError)   # a degenerate support is not a ValueError


def test_unknown_plane_and_downward_force_normal():
    with pytest.raises(ValueError, match="unknown plane 'side'"):
        D.two_phase(LIST1_FEET, LIST1_WRENCH, plane='side')
    with pytest.raises(InfeasibleDistribution, match='upward force reference'):
        D.two_phase(LIST1_FEET, -LIST1_WRENCH, plane='force_normal')
