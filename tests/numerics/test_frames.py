"""Frames of docs/conventions.md: FLU/NWU <-> FRD/NED, Euler 3-2-1, rotation checks, sign rules."""
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ifd.numerics import frames as F
from strategies import finite, rotations, vectors


@given(vectors)
def test_vector_round_trip_is_identity(x):
    assert np.array_equal(F.frd_to_flu(F.flu_to_frd(x)), x)


@given(rotations())
def test_rotation_round_trip_and_still_a_rotation(R):
    R_ned = F.rotation_flu_to_frd(R)
    assert F.is_rotation(R_ned)
    np.testing.assert_allclose(F.rotation_frd_to_flu(R_ned), R, atol=0)


@given(rotations(), vectors)
def test_converted_rotation_maps_converted_vectors(R_W_B, x_B):
    # x_W = R_W_B x_B  must read  x_NED = R_NED_FRD x_FRD
    x_W = R_W_B @ x_B
    np.testing.assert_allclose(F.rotation_flu_to_frd(R_W_B) @ F.flu_to_frd(x_B), F.nwu_to_ned(x_W), atol=1e-9)


def test_D_changes_y_and_z_only():
    x = np.array([1.0, 2.0, 3.0])
    assert F.flu_to_frd(x).tolist() == [1.0, -2.0, -3.0]


@given(rotations())
def test_euler_round_trip_reproduces_rotation(R):
    phi, theta, psi = F.rotation_to_euler321(R)
    # near pitch +-90 deg the round trip is good to ~sqrt(eps) = 1.5e-8 (see rotation_to_euler321)
    np.testing.assert_allclose(F.euler321_to_rotation(phi, theta, psi), R, atol=3e-8)
    if np.hypot(R[0, 0], R[1, 0]) > 1e-3:
        np.testing.assert_allclose(F.euler321_to_rotation(phi, theta, psi), R, atol=1e-13)
    assert -np.pi / 2 <= theta <= np.pi / 2


@given(st.floats(-3.1, 3.1), st.floats(-1.5, 1.5), st.floats(-3.1, 3.1))
def test_angles_round_trip(phi, theta, psi):
    out = F.rotation_to_euler321(F.euler321_to_rotation(phi, theta, psi))
    np.testing.assert_allclose(out, (phi, theta, psi), atol=1e-8)


@pytest.mark.parametrize("theta", [np.pi / 2, -np.pi / 2])
def test_gimbal_lock_is_defined(theta):
    R = F.euler321_to_rotation(0.3, theta, -1.1)
    phi, th, psi = F.rotation_to_euler321(R)
    assert phi == 0.0 and th == pytest.approx(theta)
    np.testing.assert_allclose(F.euler321_to_rotation(phi, th, psi), R, atol=1e-12)


def test_euler_matches_hand_built_matrices():
    # 90 deg yaw: body x (forward) points East in NED.
    R = F.euler321_to_rotation(0.0, 0.0, np.pi / 2)
    np.testing.assert_allclose(R @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    # 30 deg pitch up: body x has a negative down component.
    R = F.euler321_to_rotation(0.0, np.radians(30), 0.0)
    np.testing.assert_allclose(R @ [1, 0, 0], [np.cos(np.radians(30)), 0, -0.5], atol=1e-15)
    # positive roll: right wing (FRD +y) goes down (+z NED).
    R = F.euler321_to_rotation(np.radians(20), 0.0, 0.0)
    assert (R @ [0, 1, 0])[2] > 0


def test_rates_flip_q_and_r():
    p, q, r = 0.1, 0.2, 0.3
    assert F.flu_to_frd(np.array([p, q, r])).tolist() == [p, -q, -r]


def _small_rotation_of_nose(axis_B, eps=1e-3):
    """Where the nose (e1) goes under a small positive rotation about axis_B."""
    return (np.eye(3) + eps * F.skew(axis_B)) @ np.array([1.0, 0.0, 0.0])


def test_moment_coefficient_signs_flu_vs_frd():
    C_flu = np.array([0.1, 0.2, 0.3])
    C_frd = F.moment_coefficients_flu_to_frd(C_flu)
    assert C_frd.tolist() == [0.1, -0.2, -0.3]
    # Level flight heading North: R_W_B = I and R_NED_FRD = D I D = I.
    # FLU: a positive moment about +y (left wing) moves the nose towards -z_W: nose-down.
    nose_W = _small_rotation_of_nose(np.array([0.0, 1.0, 0.0]))
    assert nose_W[2] < 0
    # FRD: a positive moment about +y (right wing) moves the nose, seen in NWU, upwards: nose-up.
    nose_NED = _small_rotation_of_nose(np.array([0.0, 1.0, 0.0]))
    assert F.ned_to_nwu(nose_NED)[2] > 0
    # Yaw: positive FLU C_n (about up) turns the nose West (left, +y_W); positive FRD C_n (about down)
    # turns it East (+y_NED), i.e. -y in NWU.
    assert _small_rotation_of_nose(np.array([0.0, 0.0, 1.0]))[1] > 0
    assert F.ned_to_nwu(_small_rotation_of_nose(np.array([0.0, 0.0, 1.0])))[1] < 0


@given(st.floats(0.1, 10), st.floats(0.1, 10), st.floats(0.1, 10), st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1))
def test_inertia_products_change_sign_as_stated(Ixx, Iyy, Izz, Ixy, Ixz, Iyz):
    I_B = np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])
    I_FRD = F.inertia_flu_to_frd(I_B)
    assert I_FRD[0, 1] == -Ixy and I_FRD[0, 2] == -Ixz and I_FRD[1, 2] == Iyz
    assert np.array_equal(np.diag(I_FRD), np.diag(I_B))
    w_B = np.array([0.3, -0.2, 0.5])
    # angular momentum is a vector: h_FRD = I_FRD w_FRD = D h_B
    np.testing.assert_allclose(I_FRD @ F.flu_to_frd(w_B), F.flu_to_frd(I_B @ w_B), atol=1e-12)


@given(vectors, vectors)
def test_skew_is_cross_product_and_vee_inverts_it(x, y):
    np.testing.assert_allclose(F.skew(x) @ y, np.cross(x, y), atol=1e-9)
    np.testing.assert_allclose(F.vee(F.skew(x)), x, atol=0)


@given(st.lists(finite, min_size=18, max_size=18))
def test_vee_of_one_matrix_is_the_batched_vee_bit_for_bit(entries):
    """One 3x3 matrix takes its own (faster) branch; its vee must be the batch's entry exactly, and twice the vee is
    the skew part's (2, 1), (0, 2), (1, 0) entries."""
    S = np.array(entries).reshape(2, 3, 3)
    batch = F.vee(S)
    for k in range(2):
        one = F.vee(S[k])
        assert one.shape == (3,) and np.array_equal(one, batch[k])
        A = S[k] - S[k].T
        np.testing.assert_allclose(2.0 * one, (A[2, 1], A[0, 2], A[1, 0]), rtol=0, atol=1e-12)


def test_is_rotation_rejects_reflections_and_scaling():
    assert not F.is_rotation(np.diag([1.0, 1.0, -1.0]))
    assert not F.is_rotation(1.001 * np.eye(3))
    assert F.is_rotation(np.eye(3))


def test_batch_shapes(rng):
    R = F.random_rotation(rng, (4, 5))
    assert R.shape == (4, 5, 3, 3) and F.is_rotation(R).all()
    phi, theta, psi = F.euler321_from_flu(R)
    assert phi.shape == (4, 5)


def test_euler_from_flu_equals_conversion_then_euler(rng):
    R = F.random_rotation(rng, 200)
    R[0] = F.rotation_frd_to_flu(F.euler321_to_rotation(0.2, np.pi / 2, 0.4))  # one at the gimbal lock
    got = F.euler321_from_flu(R)
    want = F.rotation_to_euler321(F.rotation_flu_to_frd(R))
    np.testing.assert_allclose(np.array(got), np.array(want), atol=0)


@pytest.mark.parametrize("c", [1e-12, 1e-9, 1.4e-8, 1e-7, 1e-5])
def test_round_trip_just_off_the_gimbal_lock(c):
    theta = np.pi / 2 - c
    R = F.euler321_to_rotation(0.7, theta, -0.4)
    np.testing.assert_allclose(F.euler321_to_rotation(*F.rotation_to_euler321(R)), R, atol=3e-8)
