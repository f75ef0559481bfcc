"""Steps 5-9 of Franchi & Gabellieri Sec. III-A, the one inversion core of :func:`ifd.inverse.invert.invert` and
:func:`ifd.tether.circle_solution.solve_parallel`: force balance (eq. 23) -> attitude (eq. 19) -> angular velocity
(supplied by the caller) -> required moment coefficients (eq. 26) -> control deflections (eq. 28),
iterated while control-dependent lift/drag increments change; plus the feasibility flags (Sec. III-B).

The infeasible edge case, decided here once for both callers: where the balance has roots but none
with ``T >= 0`` the attitude is that of the root nearest to ``alpha_prev`` (to 0 without one; wrapped
distance), its negative thrust is reported and the sample is flagged ``negative_thrust``; where there
is no root at all the attitude uses ``alpha = 0``, ``T = NaN`` and the sample is flagged ``no_attitude``.
Either way every downstream quantity (``R_W_B``, moments, deflections) stays defined.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from ifd.aircraft import aero
from ifd.aircraft import moments
from ifd.aircraft.parameters import Aircraft
from ifd.aircraft.polar import LinearParabolicPolar
from ifd.balance.all_roots import solve_balance
from ifd.balance.one_sample import all_roots_one, fast_physical_one
from ifd.inverse.flow_frame import FlowState, attitude_from_flow, thrust_along_force
from ifd.numerics.frames import apply_constant, cross, cross3, wrap_angle

#: Steps 5-9 passes at most where the controls change lift or drag.
MAX_ITER = 50
#: A sample's deflections are at rest when a pass moves them by at most this [rad] ...
U_TOL = 1e-12
#: ... or, within this many ``u_tol``, when a pass moved them no less than the pass before: the iteration has
#: reached its rounding floor. That floor is the processor's and grows as 1/dt^2 where the rates are differenced
#: from the attitude: a c172x helix in wind (the README's ``ifd fly``) settles below 1e-12 rad on one processor and
#: cycles between two values 1.2e-12 rad apart on an AMD EPYC, where the tolerance alone failed it.
FLOOR_FACTOR = 100.0

#: Reasons a sample can carry (machine-readable). Only those in INFEASIBLE make it infeasible.
REASONS = {
    "zero_airspeed": "airspeed below eps: the flow frame is undefined; thrust carries the whole required force (Sec. III-B)",
    "wings_level": "f_perp ~ 0: roll undetermined, wings kept level by projecting +e3 (Sec. III-B)",
    "no_attitude": "no angle of attack balances the required force (eq. 23 has no root)",
    "negative_thrust": "the balance needs negative thrust (no positive-thrust branch)",
    "alpha_beyond_validity": "the angle of attack is outside the polar's validity range (stall)",
    "thrust_above_max": "the required thrust exceeds T_max",
    "aileron_saturated": "the aileron deflection exceeds its limit",
    "elevator_saturated": "the elevator deflection exceeds its limit",
    "rudder_saturated": "the rudder deflection exceeds its limit",
    "controls_not_converged": "the Steps 5-9 iteration on control-dependent lift/drag did not converge",
}
INFEASIBLE = frozenset(REASONS) - {"wings_level"}


def required_moment_coefficients_B(I_B, omega_B, omega_dot_B, tau_ext_B, tau_prop_B, D_omega_B, q, S, b, c):
    """The required moment coefficients of eq. 26 (Step 8), FLU.

    Eq. 25: ``tau_req = I omega_dot + omega x I omega - tau_ext - tau_prop``; eq. 26:
    ``zeta = tau_req - D_omega omega``, ``(C_l, C_m, C_n) = zeta / (q S (b, c, b))``.

    Parameters
    ----------
    I_B : array_like, shape (3, 3)
        Inertia about the CoM in B (FLU) [kg m^2].
    omega_B, omega_dot_B : array_like, shape (..., 3)
        Body angular velocity [rad/s] and its rate [rad/s^2] in B.
    tau_ext_B, tau_prop_B : array_like, shape (..., 3), or None
        External and propeller moments in B [N m].
    D_omega_B : array_like, shape (..., 3, 3)
        Rate-damping matrix of eq. 12 [N m s].
    q : array_like, shape (...)
        Dynamic pressure [Pa]; ``S`` [m^2], ``b``, ``c`` [m] the reference area, span and chord.
    """
    I_B = np.asarray(I_B, dtype=float)
    omega_B = np.asarray(omega_B, dtype=float)
    tau = apply_constant(I_B, omega_dot_B) + cross(omega_B, apply_constant(I_B, omega_B))
    if tau_ext_B is not None:
        tau = tau - tau_ext_B
    if tau_prop_B is not None:
        tau = tau - tau_prop_B
    zeta = tau - np.einsum("...ij,...j->...i", D_omega_B, omega_B)
    return zeta / (np.asarray(q, dtype=float)[..., None] * S * np.array([b, c, b]))


def picked_or_nearest(bal, alpha_prev):
    """``(alpha, T)`` by the module's edge-case rule: the balance's picked root; where it picked none but
    roots exist (all need ``T < 0``) the root nearest to ``alpha_prev`` (default 0); ``alpha = 0``,
    ``T = NaN`` where there is no root at all."""
    alpha = np.array(bal.alpha, dtype=float, copy=True)
    T = np.array(bal.T, dtype=float, copy=True)
    miss = ~np.isfinite(alpha) & (bal.n_branches > 0)
    if np.any(miss):
        ref = 0.0 if alpha_prev is None else np.broadcast_to(alpha_prev, alpha.shape)[miss]
        A = bal.alphas[miss]
        dist = np.abs(wrap_angle(A - np.asarray(ref)[..., None]))
        dist = np.where(np.isfinite(A), dist, np.inf)
        k = np.argmin(dist, axis=-1)
        alpha[miss] = np.take_along_axis(A, k[:, None], -1)[:, 0]
        T[miss] = np.take_along_axis(bal.thrusts[miss], k[:, None], -1)[:, 0]
    alpha = np.where(np.isfinite(alpha), alpha, 0.0)
    return alpha, T


@dataclass(frozen=True, eq=False)
class Omega:
    """Step 7's output for a batch: ``omega_B`` [rad/s], ``omega_dot_B`` [rad/s^2] (shape (..., 3), FLU) and
    how they were obtained."""

    omega_B: np.ndarray
    omega_dot_B: np.ndarray
    method: str


#: Step 7 as the caller supplies it: ``(alpha, R_W_B, C_L, C_D, dC_L, dC_D) -> Omega`` (the pass's angle of
#: attack, attitude, force coefficients and the control increments held fixed in it).
OmegaRule = Callable[..., Omega]


def slowest(passes) -> int:
    """The Steps 5-9 passes a batch made: those of its slowest sample (``passes`` per sample; 1 for no samples)."""
    return int(passes.max()) if passes is not None and passes.size else 1


@dataclass(frozen=True, eq=False)
class StepsResult:
    """Steps 5-9 for a batch of leading shape ``(...)``: angles [rad], thrust [N], coefficients, ``R_W_B``
    (..., 3, 3), the required FLU moment coefficients ``C_B`` (eq. 26), the allocation (eq. 28), the
    balance solution of the last pass and the number of passes."""

    alpha: np.ndarray
    T: np.ndarray
    beta: np.ndarray
    C_L: np.ndarray
    C_D: np.ndarray
    R_W_B: np.ndarray
    omega: Omega
    D_omega_B: np.ndarray
    C_B: np.ndarray
    allocation: moments.AllocationResult
    converged: np.ndarray
    balance: object
    passes: np.ndarray

    @property
    def iterations(self) -> int:
        """The passes the batch made: its slowest sample's."""
        return slowest(self.passes)

    @property
    def u(self):
        return self.allocation.u


def _pass(ac: Aircraft, flow: FlowState, rho, omega_rule: OmegaRule, tau_ext_B, dCL, dCD, prev,
          options) -> StepsResult:
    """One pass of Steps 5-9 with the lift/drag increments ``dCL``, ``dCD`` held fixed (not yet judged for
    convergence: ``converged`` is None)."""
    Q = flow.q * ac.S_m2
    bal = solve_balance(flow.f_par, flow.f_perp, Q, ac.polar, dC_L=dCL, dC_D=dCD, alpha_prev=prev, **options)
    alpha, T = picked_or_nearest(bal, prev)
    C_L = ac.polar.CL(alpha) + dCL
    C_D = ac.polar.CD(alpha) + dCD
    R = attitude_from_flow(flow.e_a_W, flow.n_curve_W, alpha, flow.s_W)
    za = flow.zero_airspeed
    if np.any(za):  # Sec. III-B zero airspeed
        R[za], T_z = thrust_along_force(flow.F_req_W[za])
        T = np.array(T, copy=True)
        T[za] = T_z
        alpha = np.where(za, 0.0, alpha)
    omega = omega_rule(alpha, R, C_L, C_D, dCL, dCD)
    d = ac.derivatives
    D_omega = moments.damping_matrix_B(d, rho, flow.speed, ac.S_m2, ac.b_m, ac.c_m)
    C_req = required_moment_coefficients_B(ac.I_B, omega.omega_B, omega.omega_dot_B, tau_ext_B, None, D_omega,
                                           flow.q, ac.S_m2, ac.b_m, ac.c_m)
    beta = aero.sideslip(np.einsum("...ji,...j->...i", R, flow.e_a_W))
    alloc = moments.allocate_controls(C_req, moments.passive_coefficients_B(d, alpha, beta),
                                      moments.control_effectiveness_B(d), ac.deflection_max_rad)
    return StepsResult(alpha=alpha, T=T, beta=beta, C_L=C_L, C_D=C_D, R_W_B=R, omega=omega, D_omega_B=D_omega,
                       C_B=C_req, allocation=alloc, converged=None, balance=bal,
                       passes=np.ones(np.shape(alpha), int))


def steps_5_to_9(ac: Aircraft, flow: FlowState, rho, omega_rule: OmegaRule, *, tau_ext_B=None, alpha_prev=None,
                 branches: str = "all", prefer_valid: bool = True, max_iter: int = MAX_ITER,
                 u_tol: float = U_TOL) -> StepsResult:
    """Steps 5-9 on a :class:`~ifd.inverse.flow_frame.FlowState`, iterated when the controls change lift/drag
    (``CL_de`` or ``CD_de`` non-zero) until the deflections move by at most ``u_tol`` [rad].

    Each sample comes to rest on its own: from the pass where its deflections moved by at most ``u_tol`` (or by
    at most :data:`FLOOR_FACTOR` ``u_tol`` and no less than the pass before: the rounding floor), its lift/drag
    increments and its branch are held, while the others go on (``passes``: that pass per sample). A
    sample's answer therefore depends on the samples within :func:`ifd.inverse.invert.window_context` of it only,
    whatever else the batch holds -- what makes a batch cut into windows give the whole's numbers bit for bit.

    ``omega_rule`` is Step 7 (:data:`OmegaRule`): the general IFD passes its analytic or numerical rule,
    the tethered circle its closed form. ``branches``/``prefer_valid``/``alpha_prev`` go to
    :func:`ifd.balance.all_roots.solve_balance`; the edge cases follow the module docstring.
    """
    shape = np.shape(flow.f_par)
    d = ac.derivatives
    options = dict(branches=branches, prefer_valid=prefer_valid)
    dCL, dCD = np.zeros(shape), np.zeros(shape)
    p = _pass(ac, flow, rho, omega_rule, tau_ext_B, dCL, dCD, alpha_prev, options)
    if (d.CL_de == 0.0) and (d.CD_de == 0.0):  # one pass settles it (nothing to compare)
        return replace(p, converged=np.ones(shape, bool))
    u = np.zeros(shape + (3,))
    rest = np.zeros(shape, bool)
    moved_before = np.full(shape, np.inf)
    passes = np.full(shape, max_iter, int)
    prev = p.alpha if alpha_prev is None else np.broadcast_to(alpha_prev, shape)
    for it in range(1, max_iter + 1):
        if it > 1:
            p = _pass(ac, flow, rho, omega_rule, tau_ext_B, dCL, dCD, prev, options)
        moved = np.abs(p.u - u).max(axis=-1)
        new = ~rest & ((moved <= u_tol) | ((moved <= FLOOR_FACTOR * u_tol) & (moved >= moved_before)))
        moved_before = moved
        passes = np.where(new, it, passes)
        rest = rest | new
        u = p.u
        if rest.all():
            break
        dCL_next, dCD_next = moments.force_coefficient_increments(d, u)
        dCL, dCD = np.where(rest, dCL, dCL_next), np.where(rest, dCD, dCD_next)
        prev = np.where(rest, prev, p.alpha)
    return replace(p, converged=rest, passes=passes)


def aerodynamic_flags(ac: Aircraft, res: StepsResult, zero_airspeed=None) -> dict:
    """The feasibility flags of Steps 5-9 (reason code -> bool array, see :data:`REASONS`); samples at zero
    airspeed carry no balance flags (their thrust carries the whole force)."""
    bal, alpha, T = res.balance, res.alpha, res.T
    zero = np.zeros(np.shape(alpha), bool) if zero_airspeed is None else zero_airspeed
    has = (bal.n_branches > 0) & ~zero
    sat = res.allocation.saturated
    return {
        "no_attitude": (bal.n_branches == 0) & ~zero,
        "negative_thrust": has & ~(T > 0),
        "alpha_beyond_validity": has & ~ac.polar.in_validity(alpha),
        "thrust_above_max": T > ac.T_max_N,
        "aileron_saturated": sat[..., 0],
        "elevator_saturated": sat[..., 1],
        "rudder_saturated": sat[..., 2],
        "controls_not_converged": ~res.converged,
    }


def feasible_from(flags: dict, infeasible=INFEASIBLE) -> np.ndarray:
    """``True`` where no flag of ``infeasible`` is set."""
    return ~np.logical_or.reduce([np.asarray(v) for k, v in flags.items() if k in infeasible])


# --- the same Steps 5-9 for ONE sample in plain floats (the one-circle call) -------------------------------

@dataclass(frozen=True, eq=False)
class OneSample:
    """:class:`StepsResult` of one sample in floats: vectors are 3-tuples, matrices tuples of rows (FLU/NWU)."""

    alpha: float
    T: float
    C_L: float
    C_D: float
    R_W_B: tuple
    omega_B: tuple
    D_omega_B: tuple
    C_B: tuple
    beta: float
    u: tuple
    u_unclipped: tuple
    saturated: tuple
    valid: bool  # the root is inside the polar's validity range
    roots: dict | None = None  # every root of eq. 23 (ifd.balance.one_sample.all_roots_one) when they were asked for


@functools.lru_cache(maxsize=64)
def _pinv(d, rcond: float = 1e-9) -> tuple:
    """The pseudoinverse of eq. 28's ``B_eff`` (as :func:`ifd.aircraft.moments.allocate_controls` computes it), once per
    set of derivatives."""
    B_pinv = np.linalg.pinv(moments.control_effectiveness_B(d), rcond=rcond)
    return tuple(tuple(float(x) for x in row) for row in B_pinv)


def _mv(M, v):
    a, b, c = M
    return (a[0] * v[0] + a[1] * v[1] + a[2] * v[2], b[0] * v[0] + b[1] * v[1] + b[2] * v[2],
            c[0] * v[0] + c[1] * v[1] + c[2] * v[2])


def steps_5_to_9_one(ac: Aircraft, f_par: float, f_perp: float, q: float, speed: float, rho: float, e_a_W: tuple,
                     n_curve_W: tuple, omega_W: tuple, alpha_prev: float = 0.0, all_roots: bool = False):
    """Steps 5-9 of ONE sample in floats, for a :class:`~ifd.aircraft.polar.LinearParabolicPolar` without control
    effects on lift and drag and Step 7 given as a constant ``omega_W`` with ``omega_dot = 0`` (the circle):
    eq. 23 by :func:`ifd.balance.one_sample.fast_physical_one`, eq. 19, ``omega_B = R^T omega_W``, eq. 26 and eq. 28,
    each the formula of the array path above. ``None`` where the fast path's proof fails (the caller then
    takes the array path, which settles every case). ``all_roots``: the root is the pick of every root listed by
    :func:`ifd.balance.one_sample.all_roots_one` (the full search of ``branches="all"``), kept in ``roots``."""
    d = ac.derivatives
    pol = ac.polar
    if not isinstance(pol, LinearParabolicPolar) or d.CL_de != 0.0 or d.CD_de != 0.0:
        return None
    S, b, c = ac.S_m2, ac.b_m, ac.c_m
    roots = all_roots_one(f_par, f_perp, q * S, 0.0, 0.0, pol, alpha_prev) if all_roots else None
    if all_roots and (roots is None or roots["branch"] < 0):
        return None
    root = (roots["alpha"], roots["T"], roots["valid"]) if all_roots else fast_physical_one(
        f_par, f_perp, q * S, 0.0, 0.0, pol, alpha_prev)
    if root is None:
        return None
    alpha, T, valid = root
    ca, sa = math.cos(alpha), math.sin(alpha)
    # eq. 18, eq. 19: R_W_B = [c s n]
    cb = tuple(ca * e_a_W[i] + sa * n_curve_W[i] for i in range(3))
    nb = tuple(-sa * e_a_W[i] + ca * n_curve_W[i] for i in range(3))
    sb = cross3(n_curve_W, e_a_W)
    R = tuple((cb[i], sb[i], nb[i]) for i in range(3))
    RT = (cb, sb, nb)
    omega_B = _mv(RT, omega_W)
    # eq. 12's damping in FLU and eq. 25, eq. 26 with omega_dot = 0
    k = 0.25 * rho * speed * S
    bb, cc = b * b, c * c
    D_om = ((k * (bb * d.Cl_p), 0.0, k * -(bb * d.Cl_r)), (0.0, k * (cc * d.Cm_q), 0.0),
            (k * -(bb * d.Cn_p), 0.0, k * (bb * d.Cn_r)))
    I = ac.I_B.tolist()
    tau = cross3(omega_B, _mv(I, omega_B))
    damp = _mv(D_om, omega_B)
    qS = q * S
    C_B = tuple((tau[i] - damp[i]) / (qS * ref) for i, ref in enumerate((b, c, b)))
    # eq. 9 at the attitude (0 up to rounding: coordinated flight) and eq. 27, eq. 28
    e_aB = _mv(RT, e_a_W)
    sy = e_aB[1] / max(math.sqrt(e_aB[0] * e_aB[0] + e_aB[1] * e_aB[1] + e_aB[2] * e_aB[2]), 1e-300)
    beta = math.atan2(-sy, math.sqrt(max(1.0 - sy * sy, 0.0)))
    passive = (d.Cl0 + d.Cl_beta * beta, -(d.Cm0 + d.Cm_alpha * alpha), -(d.Cn0 + d.Cn_beta * beta))
    dC = tuple(C_B[i] - passive[i] for i in range(3))
    u_raw = _mv(_pinv(d), dC)
    u_max = np.broadcast_to(ac.deflection_max_rad, (3,)).tolist()
    u = tuple(min(max(u_raw[i], -u_max[i]), u_max[i]) for i in range(3))
    return OneSample(alpha=alpha, T=T, C_L=pol.CL0 + pol.CL_alpha * alpha, C_D=pol.CD0 + pol.k_alpha * alpha * alpha,
                     R_W_B=R, omega_B=omega_B, D_omega_B=D_om, C_B=C_B, beta=beta, u=u, u_unclipped=u_raw,
                     saturated=tuple(abs(u_raw[i]) > u_max[i] for i in range(3)), valid=valid, roots=roots)
