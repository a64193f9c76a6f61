"""Leg kinematics of App. A: round trip, Jacobian, static forces, limits."""
import numpy as np
import pytest

from mecant_config import kinematics as K


def random_joints(rng, n=200):
    g = K.DEFAULT_GEOMETRY
    return np.column_stack([rng.uniform(*g.s_r_range, n), rng.uniform(*g.s_v_range, n), rng.uniform(-np.pi, np.pi, n)])


def test_forward_inverse_round_trip_in_all_four_sectors():
    rng = np.random.default_rng(1)
    for q in random_joints(rng):
        back = K.inverse(K.forward(q))
        assert back[:2] == pytest.approx(q[:2], abs=1e-12)
        assert np.cos(back[2] - q[2]) == pytest.approx(1.0, abs=1e-12)


def test_forward_matches_eq_1_to_3():
    g = K.DEFAULT_GEOMETRY
    foot = K.forward([0.2, 0.1, np.pi / 2])
    assert foot == pytest.approx([0.0, g.k_r * 0.2, g.h0 + g.k_v * 0.1], abs=1e-12)


def test_jacobian_is_the_derivative_of_forward():
    rng = np.random.default_rng(2)
    for q in random_joints(rng, 50):
        numeric = np.column_stack([(K.forward(q + e) - K.forward(q - e)) / 2e-7 for e in np.eye(3) * 1e-7])
        assert K.jacobian(q) == pytest.approx(numeric, abs=1e-6)


def test_actuator_forces_balance_by_virtual_work():
    """tau = -J^T F: for any joint motion dq the actuators' work equals the leg's work on the ground."""
    rng = np.random.default_rng(3)
    for q in random_joints(rng, 50):
        force = rng.normal(0, 1000, 3)
        tau = K.actuator_forces(q, force)
        dq = rng.normal(0, 1e-7, 3)
        dfoot = K.forward(q + dq) - K.forward(q)
        assert tau @ dq == pytest.approx(-force @ dfoot, rel=1e-4, abs=1e-9)
        assert K.foot_force(q, tau) == pytest.approx(force, rel=1e-9, abs=1e-6)


def test_support_needs_positive_vertical_force_and_eq_8_tangential():
    q = np.array([0.2, 0.1, 0.3])
    f_r, f_v, t_r = K.actuator_forces(q, [0.0, 0.0, 1000.0])
    assert f_v == pytest.approx(4000.0) and f_r == pytest.approx(0.0, abs=1e-9)
    # a tangential foot force F_t needs T_r = F_t p_r (Eq. 8 read as F_t = T_r / p_r)
    tangent = np.array([-np.sin(q[2]), np.cos(q[2]), 0.0])
    t = K.actuator_forces(q, 100.0 * tangent)[2]
    assert abs(t) == pytest.approx(100.0 * 5.0 * 0.2)


@pytest.mark.parametrize('foot, name', [([2.0, 0.0, -0.5], 's_r'), ([0.0, 0.5, -2.0], 's_v'),
                                        ([0.05, 0.0, -0.5], 's_r')])
def test_unreachable_targets_name_the_limit(foot, name):
    with pytest.raises(ValueError, match=name):
        K.inverse(foot)


def test_non_finite_target_is_refused():
    with pytest.raises(ValueError, match='not finite'):
        K.inverse([np.nan, 0.0, -0.5])
