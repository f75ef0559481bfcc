"""Frames and the FLU/NWU <-> FRD/NED map (docs/conventions.md).

World ``W`` is North-West-Up, body ``B`` is Forward-Left-Up (Franchi & Gabellieri, Sec. II). The aeronautical
frames ``NED`` and ``FRD`` appear only at the JSBSim boundary. One constant matrix
``D = diag(1, -1, -1)`` maps NWU to NED and FLU to FRD, so every conversion below is a
conjugation or a product with ``D``.

All functions accept leading batch dimensions: a vector argument has shape ``(..., 3)``, a
matrix argument ``(..., 3, 3)``.
"""
from __future__ import annotations

import math

import numpy as np

#: The NWU->NED and FLU->FRD map (it is its own inverse).
D = np.diag([1.0, -1.0, -1.0])
_D_DIAG = np.array([1.0, -1.0, -1.0])


def wrap_angle(a):
    """Angles [rad] wrapped into (-pi, pi] (the one angle wrapping of the package); shape preserved."""
    a = np.asarray(a, dtype=float)
    return math.pi - np.mod(math.pi - a, 2.0 * math.pi)


def skew(x: np.ndarray) -> np.ndarray:
    """Skew operator ``[x]_x`` of Franchi & Gabellieri Sec. II: ``skew(x) @ y == cross(x, y)``."""
    x = np.asarray(x, dtype=float)
    z = np.zeros(x.shape[:-1])
    return np.stack(
        [
            np.stack([z, -x[..., 2], x[..., 1]], axis=-1),
            np.stack([x[..., 2], z, -x[..., 0]], axis=-1),
            np.stack([-x[..., 1], x[..., 0], z], axis=-1),
        ],
        axis=-2,
    )


def cross3(a, b) -> tuple:
    """``a x b`` of two single 3-vectors (sequences of floats) as a tuple of floats, with no numpy call: the
    one-sample paths (the one-circle solve, the controller's step), where numpy's per-call cost is most of the
    time. The same roundings as :func:`cross`."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a x b`` over the last axis; the same as ``np.cross`` for 3-vectors, without its axis shuffling
    (several times faster on large ``(N, 3)`` batches)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    # each component written in place (no np.stack of three temporaries); the same roundings as a1*b2 - a2*b1
    for k, (x, y, u, v) in enumerate(((a1, b2, a2, b1), (a2, b0, a0, b2), (a0, b1, a1, b0))):
        o = out[..., k]
        np.multiply(x, y, out=o)
        o -= u * v
    return out


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot product over the last axis, shapes (..., 3) -> (...): ``(a0 b0 + a2 b2) + a1 b1``, the order in which
    ``np.einsum("...i,...i->...")`` sums contiguous 3-vectors (the same bits, twice as fast on large batches)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    out = a[..., 0] * b[..., 0]
    out += a[..., 2] * b[..., 2]
    out += a[..., 1] * b[..., 1]
    return out


def apply_constant(M, v: np.ndarray) -> np.ndarray:
    """``M v`` for one constant matrix ``M`` (3, 3) over a batch ``v`` (..., 3): each component the :func:`dot` of
    ``v`` with a row of ``M`` (``np.einsum("ij,...j->...i")``'s order for contiguous operands; the same bits, faster)."""
    M = np.asarray(M, dtype=float)
    v = np.asarray(v, dtype=float)
    out = np.empty(v.shape)
    for i in range(3):
        out[..., i] = dot(v, M[i])
    return out


def unit(x: np.ndarray) -> np.ndarray:
    """``x / |x|`` over the last axis, shape (..., 3)."""
    return x / norm(x, keepdims=True)


def norm(x: np.ndarray, keepdims: bool = False) -> np.ndarray:
    """Euclidean norm over the last axis (``np.linalg.norm(x, axis=-1)``, faster on large batches)."""
    x = np.asarray(x, dtype=float)
    n = np.sqrt(dot(x, x))
    return n[..., None] if keepdims else n


def vee(S: np.ndarray) -> np.ndarray:
    """Inverse of :func:`skew` (takes the skew-symmetric part first)."""
    S = np.asarray(S, dtype=float)
    if S.ndim == 2:  # one matrix: the same differences, without np.stack's overhead (a fourth of the time)
        return 0.5 * np.array((S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]))
    return 0.5 * np.stack(
        [S[..., 2, 1] - S[..., 1, 2], S[..., 0, 2] - S[..., 2, 0], S[..., 1, 0] - S[..., 0, 1]], axis=-1
    )


# --- vectors, rotations, tensors ---------------------------------------------------------------

def flu_to_frd(x_B: np.ndarray) -> np.ndarray:
    """Body vector FLU -> FRD (also NWU -> NED for world vectors): ``D @ x``."""
    return np.asarray(x_B, dtype=float) * _D_DIAG


#: The map is an involution: FRD -> FLU and NED -> NWU are the same operation.
frd_to_flu = flu_to_frd
nwu_to_ned = flu_to_frd
ned_to_nwu = flu_to_frd


def rotation_flu_to_frd(R_W_B: np.ndarray) -> np.ndarray:
    """``R_NED_FRD = D @ R_W_B @ D`` (and back, the same formula)."""
    R = np.asarray(R_W_B, dtype=float)
    return R * _D_DIAG[:, None] * _D_DIAG[None, :]


rotation_frd_to_flu = rotation_flu_to_frd


def inertia_flu_to_frd(I_B: np.ndarray) -> np.ndarray:
    """``I_FRD = D @ I_B @ D``: Ixy and Ixz change sign, Iyz does not."""
    return rotation_flu_to_frd(I_B)


inertia_frd_to_flu = inertia_flu_to_frd


def moment_coefficients_flu_to_frd(C_B: np.ndarray) -> np.ndarray:
    """``(C_l, C_m, C_n)`` FLU -> FRD: C_l unchanged, C_m and C_n change sign (footnote to eq. 26)."""
    return flu_to_frd(C_B)


moment_coefficients_frd_to_flu = moment_coefficients_flu_to_frd


# --- rotation checks ---------------------------------------------------------------------------

def rotation_error(R: np.ndarray) -> np.ndarray:
    """Largest deviation from a rotation: ``max(|R^T R - I|, |det R - 1|)`` per matrix."""
    R = np.asarray(R, dtype=float)
    orth = np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3)).max(axis=(-1, -2))
    return np.maximum(orth, np.abs(np.linalg.det(R) - 1.0))


def is_rotation(R: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """True where ``R`` is in SO(3) to ``tol`` (orthonormal and right-handed)."""
    return rotation_error(R) <= tol


# --- aeronautical 3-2-1 Euler angles -----------------------------------------------------------

#: Switch to the gimbal-lock formulas below this |cos(theta)| (sqrt of the double epsilon).
_GIMBAL_TOL = float(np.sqrt(np.finfo(float).eps))


def rot_x(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    c, s, o, z = np.cos(a), np.sin(a), np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def rot_y(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    c, s, o, z = np.cos(a), np.sin(a), np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)


def rot_z(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    c, s, o, z = np.cos(a), np.sin(a), np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def euler321_to_rotation(phi: np.ndarray, theta: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """``R_NED_FRD = Rz(psi) Ry(theta) Rx(phi)``, JSBSim's attitude/{psi,theta,phi}-rad."""
    return rot_z(psi) @ rot_y(theta) @ rot_x(phi)


def rotation_to_euler321(R_NED_FRD: np.ndarray, gimbal_tol: float = _GIMBAL_TOL):
    """Aeronautical 3-2-1 angles ``(phi, theta, psi)`` of ``R_NED_FRD``.

    ``theta`` is in [-pi/2, pi/2], ``phi`` and ``psi`` in (-pi, pi]. At the gimbal lock
    (``|cos theta| < gimbal_tol``, pitch +-90 deg) only ``psi -+ phi`` is defined: the function then
    sets ``phi = 0`` and puts the whole rotation about the vertical into ``psi``, so that
    ``euler321_to_rotation`` of the result still reproduces ``R``. Near the lock the regular formulas
    lose ``eps/cos(theta)`` and the locked ones ``cos(theta)``; the default ``gimbal_tol = sqrt(eps)``
    balances the two, so ``R`` is reproduced to about 1.5e-8 everywhere and to 1e-15 away from the lock.
    """
    R = np.asarray(R_NED_FRD, dtype=float)
    return _euler321(R[..., 0, 0], R[..., 1, 0], R[..., 2, 0], R[..., 2, 1], R[..., 2, 2], R[..., 0, 1],
                     R[..., 1, 1], gimbal_tol)


def _euler321(r00, r10, r20, r21, r22, r01, r11, gimbal_tol):
    """The 3-2-1 angles from the seven entries of ``R_NED_FRD`` they depend on."""
    s_theta = np.clip(-r20, -1.0, 1.0)
    cos_theta = np.sqrt(r00 * r00 + r10 * r10)
    regular = cos_theta >= gimbal_tol
    theta = np.arcsin(s_theta)
    phi = np.arctan2(r21, r22)
    psi = np.arctan2(r10, r00)
    if np.all(regular):
        return phi, theta, psi
    # Gimbal lock: R = Rz(psi) Ry(+-pi/2) with phi = 0, so psi is read from the second row.
    theta_lock = np.where(s_theta >= 0, np.pi / 2, -np.pi / 2)
    psi_lock = np.arctan2(-r01, r11)
    return (np.where(regular, phi, 0.0), np.where(regular, theta, theta_lock), np.where(regular, psi, psi_lock))


def euler321_from_flu(R_W_B: np.ndarray, gimbal_tol: float = _GIMBAL_TOL):
    """3-2-1 Euler angles in the JSBSim convention of an FLU/NWU attitude ``R_W_B``.

    Same as ``rotation_to_euler321(rotation_flu_to_frd(R_W_B))``, reading the entries of
    ``R_NED_FRD[i, j] = d_i d_j R_W_B[i, j]`` (``d = (1, -1, -1)``) without forming the matrix.
    """
    R = np.asarray(R_W_B, dtype=float)
    return _euler321(R[..., 0, 0], -R[..., 1, 0], -R[..., 2, 0], R[..., 2, 1], R[..., 2, 2], -R[..., 0, 1],
                     R[..., 1, 1], gimbal_tol)


def random_rotation(rng: np.random.Generator, size=None) -> np.ndarray:
    """Uniform random rotations (unit quaternions from a normal sample)."""
    shape = () if size is None else (size if isinstance(size, tuple) else (size,))
    q = rng.normal(size=shape + (4,))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    return quaternion_to_rotation(q)


def quaternion_to_rotation(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion ``(w, x, y, z)``."""
    q = np.asarray(q, dtype=float)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


class FRDViews:
    """Derived FRD/NED views of a result that stores FLU/NWU values (``C_B``, ``omega_B``, ``R_W_B``).

    One frame is stored and the others derived: the FRD moment coefficients and body rates are
    ``D @ x_B`` (``C_m``, ``C_n``, ``q``, ``r`` change sign), the Euler angles are JSBSim's 3-2-1 angles of
    ``R_NED_FRD = D R_W_B D``. A mix-in for the frozen result dataclasses of the inversion.
    """

    @property
    def C_FRD(self) -> np.ndarray:
        """The required moment coefficients in FRD, shape (..., 3) (derived from ``C_B``)."""
        return flu_to_frd(self.C_B)

    @property
    def omega_FRD(self) -> np.ndarray:
        """``omega_B`` in FRD [rad/s], shape (..., 3)."""
        return flu_to_frd(self.omega_B)

    @property
    def euler_frd(self) -> tuple:
        """JSBSim's Euler angles ``(phi, theta, psi)`` [rad] of ``R_NED_FRD`` (derived from ``R_W_B``)."""
        return euler321_from_flu(self.R_W_B)

