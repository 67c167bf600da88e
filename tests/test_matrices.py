import numpy as np

from simulator import Y32
from simulator.model.matrices import (damping_matrix, input_matrix, mass_matrix, output_matrix,
                                state_space, stiffness_matrix)


def test_suspension_parts_are_symmetric():
    # The springs and dampers of eqs. (3)-(8) derive from a potential and a
    # dissipation function, so with the creep terms removed K and C are symmetric.
    p = Y32
    K = stiffness_matrix(p.replace(kappa=1e-300))
    C = damping_matrix(p.replace(kappa=1e-300), 50.0)
    np.testing.assert_allclose(K, K.T, atol=1e-6)
    np.testing.assert_allclose(C, C.T, atol=1e-6)


def test_rigid_translation_loads_no_spring():
    # Moving every body laterally by the same amount stretches no suspension
    # element (eqs. 3-5, 7); only the conicity terms of eqs. (6), (8) respond.
    K = stiffness_matrix(Y32.replace(kappa=1e-300))
    q = np.array([1.0, 0, 1.0, 0, 1.0, 0])
    np.testing.assert_allclose(K @ q, 0.0, atol=1e-6)


def test_creep_terms_against_hand_values():
    # eq. (5): lateral creep damping 2 kappa Q / V and coupling -2 kappa Q alpha_1;
    # eq. (6): yaw creep damping 2 kappa Q e^2 / V and conicity term 2 kappa Q e gamma_e / r.
    p, V = Y32, 40.0
    C, K, E = damping_matrix(p, V), stiffness_matrix(p), input_matrix(p)
    f = 2 * p.kappa * p.Q
    assert np.isclose(C[2, 2] - 2 * p.c_y, f / V, rtol=1e-14)
    assert np.isclose(C[3, 3] - 2 * p.c_x * p.b**2, f * p.e**2 / V, rtol=1e-14)
    assert K[2, 3] == -f and K[4, 5] == -f
    conic = f * p.e * p.gamma_e / p.r
    assert np.isclose(K[3, 2], conic) and np.isclose(K[5, 4], conic)
    assert np.array_equal(np.nonzero(E)[0], [3, 5])  # misprint 3: only the yaw equations
    assert np.isclose(E[3, 0], conic) and np.isclose(E[5, 1], conic)


def test_state_space_reproduces_equations_of_motion():
    # x' = A x + B u must equal [q', M^-1 (E u - C q' - K q)] for any x, u.
    rng = np.random.default_rng(0)
    p, V = Y32, 55.0
    ss = state_space(p, V)
    q, qd, u = rng.normal(size=6), rng.normal(size=6), rng.normal(size=2)
    M, C, K, E = mass_matrix(p), damping_matrix(p, V), stiffness_matrix(p), input_matrix(p)
    qdd = np.linalg.solve(M, E @ u - C @ qd - K @ q)
    xd = ss.A @ np.r_[q, qd] + ss.B @ u
    np.testing.assert_allclose(xd, np.r_[qd, qdd], rtol=1e-12, atol=1e-9)
    acc = ss.C @ np.r_[q, qd] + ss.D @ u
    np.testing.assert_allclose(acc, output_matrix(p) @ qdd, rtol=1e-12, atol=1e-9)
    # Output points (ERRATA.md): y_b, y_b + a alpha_b, y_b - a alpha_b.
    np.testing.assert_array_equal(output_matrix(p)[:, :2], [[1, 0], [1, p.a], [1, -p.a]])
    assert np.all(ss.D == 0.0)  # the alignment acts on the wheelsets only


# Mutation testing (docs/testing.md) found these three behaviours untested by the physics tests.

def test_speed_must_be_finite_and_positive():
    # eqs. (5)-(8) divide by V: zero, negative and non-finite speeds are refused, not computed with.
    import pytest

    from simulator.errors import InputError

    for V in (0.0, -1.0, float("nan"), float("inf")):
        for build in (lambda v: damping_matrix(Y32, v), lambda v: state_space(Y32, v)):
            with pytest.raises(InputError):
                build(V)


def test_state_space_outputs_are_the_ones_asked_for():
    # C and D have one row per selected output, in the order of resolve_outputs; the frame
    # accelerations' rows do not depend on what else is selected (they are exact copies).
    from simulator.model.outputs import as_outputs

    default, every = state_space(Y32, 50.0), state_space(Y32, 50.0, outputs="all")
    names = tuple(o.name for o in as_outputs("all"))
    assert every.output_names == names and every.C.shape == (len(names), 12) and every.D.shape == (len(names), 2)
    assert default.C.shape == (3, 12) and default.output_names == names[:3]
    np.testing.assert_array_equal(every.C[:3], default.C)
    one = state_space(Y32, 50.0, outputs=[names[5]])
    assert one.output_names == (names[5],)
    np.testing.assert_array_equal(one.C, every.C[[5]])


def test_suspension_matrices_are_k_and_c_without_contact():
    # The contact terms of eqs. (3)-(8) are all proportional to kappa (creep coefficient), so with
    # kappa = 1e-300 the contact terms are below 1e-290 and K, C(V) are the primary suspension alone.
    from simulator.model.matrices import suspension_matrices

    # Y32's b is 1 m, where b, b**2 and 1/b**2 agree: a b of 0.8 m tells them apart.
    q = Y32.replace(b=0.8)
    p = q.replace(kappa=1e-300)
    Ks, Cs = suspension_matrices(q)
    np.testing.assert_allclose(Ks, stiffness_matrix(p), rtol=0, atol=1e-280)
    np.testing.assert_allclose(Cs, damping_matrix(p, 50.0), rtol=0, atol=1e-280)
