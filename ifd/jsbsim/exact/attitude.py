"""The attitude of the exact trim as flow angles: alpha, beta and the wind-axis bank mu about the air velocity.

With the air velocity ``v_air`` given (NED), the body attitude has three degrees of freedom: the flow angles
alpha and beta fix the air velocity in the body, the bank ``mu`` turns the body about it. The wind frame is
``R_NED_wind = Rz(chi) Ry(gamma_a) Rx(mu)`` (chi the air-path azimuth, gamma_a its climb angle) and the body is
``R_NED_FRD = R_NED_wind C_BW(alpha, beta)^T``, with ``C_BW`` the wind-to-body matrix (Stevens and Lewis), so that
``v_air_FRD = V (cos alpha cos beta, sin beta, sin alpha cos beta)`` exactly as JSBSim's ``FGAuxiliary`` defines
alpha and beta. mu is right wing down positive, as JSBSim's Euler roll phi.
"""
from __future__ import annotations

import math

import numpy as np

from ifd.jsbsim.stock.readings import euler321
from ifd.numerics.frames import wrap_angle


def wind_to_body(alpha: float, beta: float) -> np.ndarray:
    """``C_BW``: wind-axis components to body (FRD) components."""
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    return np.array([[ca * cb, -ca * sb, -sa], [sb, cb, 0.0], [sa * cb, -sa * sb, ca]])


def path_angles(v_air_NED: np.ndarray) -> tuple[float, float]:
    """(chi, gamma_a) of the air velocity: azimuth from north, climb angle (up positive)."""
    v = np.asarray(v_air_NED, dtype=float)
    return math.atan2(v[1], v[0]), math.atan2(-v[2], math.hypot(v[0], v[1]))


def body_attitude(v_air_NED: np.ndarray, alpha: float, beta: float, mu: float) -> np.ndarray:
    """``R_NED_FRD`` of the flow angles."""
    chi, gam = path_angles(v_air_NED)
    return attitude_on_path(chi, gam, alpha, beta, mu)


def attitude_on_path(chi: float, gam: float, alpha: float, beta: float, mu: float) -> np.ndarray:
    """``R_NED_FRD = Rz(chi) Ry(gamma_a) Rx(mu) C_BW(alpha, beta)^T`` of the air path's angles
    (:func:`path_angles`, computed once per requirement by a solver that evaluates it many times)."""
    return euler321(mu, gam, chi) @ wind_to_body(alpha, beta).T


def mu_for_roll(v_air_NED: np.ndarray, alpha: float, beta: float, phi: float) -> float:
    """The bank mu at which the body's Euler roll is ``phi`` (closed form).

    The Euler roll is ``atan2(R[2,1], R[2,2])`` of ``R_NED_FRD``; its down row is linear in (sin mu, cos mu), so
    ``cos(phi) R[2,1] - sin(phi) R[2,2] = A sin(mu) + B cos(mu) + C = 0`` with
    ``A = cg (cphi cb + sphi sa sb)``, ``B = -sphi cg ca``, ``C = sg (sphi sa cb - cphi sb)``. Of its two roots the
    one with ``cos(phi) R[2,2] + sin(phi) R[2,1] > 0`` (roll phi, not phi + pi) is returned; NaN when none.
    """
    _, gam = path_angles(v_air_NED)
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    cg, sg, cf, sf = math.cos(gam), math.sin(gam), math.cos(phi), math.sin(phi)
    A, B, C = cg * (cf * cb + sf * sa * sb), -sf * cg * ca, sg * (sf * sa * cb - cf * sb)
    R = math.hypot(A, B)
    if R == 0.0 or abs(C) > R:
        return math.nan
    delta = math.atan2(B, A)
    s = math.asin(-C / R)
    best = math.nan
    for mu in (s - delta, math.pi - s - delta):
        Rb = body_attitude(v_air_NED, alpha, beta, mu)
        if cf * Rb[2, 2] + sf * Rb[2, 1] > 0.0:
            m = float(wrap_angle(mu))
            if not math.isfinite(best) or abs(wrap_angle(m - phi)) < abs(wrap_angle(best - phi)):
                best = m
    return best


def flow_angles(R_NED_FRD: np.ndarray, v_air_NED: np.ndarray) -> tuple[float, float, float]:
    """(alpha, beta, mu) of a body attitude in a given air velocity (the inverse of :func:`body_attitude`)."""
    v_B = np.asarray(R_NED_FRD, dtype=float).T @ np.asarray(v_air_NED, dtype=float)
    V = float(np.linalg.norm(v_B))
    alpha = math.atan2(v_B[2], v_B[0])
    beta = math.asin(max(-1.0, min(1.0, v_B[1] / V)))
    R_NED_wind = np.asarray(R_NED_FRD, dtype=float) @ wind_to_body(alpha, beta)
    return alpha, beta, math.atan2(R_NED_wind[2, 1], R_NED_wind[2, 2])
