"""General inverse flight dynamics, Steps 0-9 of seed 000 Sec. III-A, vectorised over samples.

Given a sampled CoM trajectory (position, velocity, acceleration; jerk and snap optional), wind,
external force and moment, :func:`invert` returns per sample the attitude ``R_W_B`` (eq. 19), the
angular velocity ``omega_B`` (eq. 24) and its rate, the coordinated-flight pair (T, alpha) (eq. 23),
the force coefficients, the required moment coefficients (eq. 26, FLU and FRD), the control
deflections (eq. 28) and a feasibility verdict with machine-readable reasons (Sec. III-B).

Angular velocity: with the jerk given, ``omega`` is analytic -- eq. 24 applied to the time
derivatives of eq. 18, with ``alpha_dot`` from the implicit function theorem on eq. 23. Without
jerk, ``R(t)`` is differentiated numerically (second-order central differences, ``np.gradient`` with
``edge_order=2``). ``omega_dot`` is a second-order central difference: of the analytic ``omega``
evaluated on the local Taylor jet ``t +- h`` when the snap is given (error O(h^2), h = 1e-5 s), of
the sampled ``omega_B(t)`` otherwise.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import aero, moments
from .aircraft import Aircraft
from .dynamics import gravity_W
from .frames import cross, euler321_from_flu, flu_to_frd, norm, vee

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


class TrajectoryError(ValueError):
    """Input arrays that cannot describe a trajectory."""


def _dot(a, b):
    return np.einsum("...i,...i->...", a, b)


def _unit(x):
    return x / norm(x, keepdims=True)


def required_force_W(m, a_W, g, f_ext_W=None):
    """``F_req^W = m a^W - m g^W - f_ext^W`` (eq. 14); ``g`` scalar (``-g e3``) or vector ``g_W``."""
    F = m * (np.asarray(a_W, dtype=float) - gravity_W(g))
    return F if f_ext_W is None else F - np.asarray(f_ext_W, dtype=float)


def decompose_required_force(F_req_W, e_a_W):
    """``f_par = F_req . e_a``, ``F_perp = F_req - f_par e_a``, ``f_perp = |F_perp|`` (eq. 15)."""
    f_par = _dot(F_req_W, e_a_W)
    F_perp = F_req_W - f_par[..., None] * e_a_W
    return f_par, F_perp, norm(F_perp)


def _level_reference(e_a_W):
    """+e3 projected off the flow; +e1 where the flow is vertical (both as in Sec. III-B)."""
    up = np.broadcast_to(np.array([0.0, 0.0, 1.0]), e_a_W.shape)
    ref = np.where((np.abs(e_a_W[..., 2]) > 1.0 - 1e-9)[..., None], np.array([1.0, 0.0, 0.0]), up)
    return ref


def lift_direction_W(F_perp_W, f_perp, e_a_W, tol):
    """``n_curve = F_perp/|F_perp|`` and ``s = n_curve x e_a`` (eqs. 16-17).

    Where ``f_perp <= tol`` the roll is undetermined and the wings are kept level: ``n_curve`` is +e3
    projected onto the plane orthogonal to ``e_a`` (Sec. III-B). Returns ``(n_curve, s, level_mask)``.
    """
    level = np.asarray(f_perp <= tol)
    n = np.array(F_perp_W, dtype=float, copy=True)
    if level.any():
        e = np.broadcast_to(e_a_W, n.shape)[level]
        ref = _level_reference(e)
        n[level] = ref - _dot(ref, e)[..., None] * e
    n = _unit(n)
    return n, cross(n, e_a_W), level


def attitude_from_flow(e_a_W, n_curve_W, alpha):
    """Eqs. 18-19: ``c = cos(a) e_a + sin(a) n``, ``n = -sin(a) e_a + cos(a) n_curve``, ``R = [c s n]``."""
    ca, sa = np.cos(alpha)[..., None], np.sin(alpha)[..., None]
    c = ca * e_a_W + sa * n_curve_W
    n = -sa * e_a_W + ca * n_curve_W
    s = cross(n_curve_W, e_a_W)
    return np.stack([c, s, n], axis=-1)


def required_moment_coefficients_B(I_B, omega_B, omega_dot_B, tau_ext_B, tau_prop_B, D_omega_B, q, S, b, c):
    """Eqs. 25-26: ``tau_req = I w_dot + w x I w - tau_ext - tau_prop``, ``zeta = tau_req - D_omega w``,
    ``(C_l, C_m, C_n) = zeta / (q S (b, c, b))`` (FLU)."""
    I_B = np.asarray(I_B, dtype=float)
    omega_B = np.asarray(omega_B, dtype=float)
    tau = np.einsum("ij,...j->...i", I_B, omega_dot_B) + cross(omega_B, np.einsum("ij,...j->...i", I_B, omega_B))
    if tau_ext_B is not None:
        tau = tau - tau_ext_B
    if tau_prop_B is not None:
        tau = tau - tau_prop_B
    zeta = tau - np.einsum("...ij,...j->...i", D_omega_B, omega_B)
    return zeta / (np.asarray(q, dtype=float)[..., None] * S * np.array([b, c, b]))


@dataclass(frozen=True)
class IFDResult:
    """Per-sample IFD output; arrays have the samples' leading shape."""

    t: np.ndarray
    R_W_B: np.ndarray
    omega_B: np.ndarray
    omega_dot_B: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    T: np.ndarray
    C_L: np.ndarray
    C_D: np.ndarray
    C_B: np.ndarray  # required (C_l, C_m, C_n), FLU
    C_FRD: np.ndarray  # the same in FRD
    u: np.ndarray  # deflections (delta_a, delta_e, delta_r), rad, within the actuator limits
    u_saturated: np.ndarray
    u_required: np.ndarray  # the deflections eq. 28 asks for before the limits (= u where not saturated)
    euler_frd: tuple  # (phi, theta, psi) of R_NED_FRD
    q: np.ndarray
    f_par: np.ndarray
    f_perp: np.ndarray
    e_a_W: np.ndarray
    n_curve_W: np.ndarray
    F_req_W: np.ndarray
    D_omega_B: np.ndarray
    flags: dict  # reason code -> bool array over samples (see REASONS)
    feasible: np.ndarray
    balance: object = field(repr=False, default=None)
    iterations: int = 0
    omega_method: str = ""

    @property
    def reasons(self) -> list:
        """Per sample, the list of reason codes that apply (in the order of REASONS)."""
        n = self.feasible.shape[0]
        out = [[] for _ in range(n)]
        for code in REASONS:
            for i in np.flatnonzero(self.flags.get(code, ())):
                out[i].append(code)
        return out

    @property
    def reason(self) -> list:
        """One ';'-joined string per sample (empty when nothing to say)."""
        return [";".join(r) for r in self.reasons]

    def to_frame(self):
        """The output table of ``ifd trajectory`` (pandas DataFrame)."""
        import pandas as pd

        cols = {"t": self.t, "alpha_rad": self.alpha, "beta_rad": self.beta, "thrust_N": self.T}
        for i in range(3):
            for j in range(3):
                cols[f"R_W_B_{i}{j}"] = self.R_W_B[..., i, j]
        for k, ax in enumerate("xyz"):
            cols[f"omega_B_{ax}"] = self.omega_B[..., k]
        for k, ax in enumerate("xyz"):
            cols[f"omega_dot_B_{ax}"] = self.omega_dot_B[..., k]
        cols.update(C_L=self.C_L, C_D=self.C_D, C_l=self.C_B[..., 0], C_m=self.C_B[..., 1], C_n=self.C_B[..., 2],
                    C_m_frd=self.C_FRD[..., 1], C_n_frd=self.C_FRD[..., 2],
                    delta_a_rad=self.u[..., 0], delta_e_rad=self.u[..., 1], delta_r_rad=self.u[..., 2],
                    phi_rad=self.euler_frd[0], theta_rad=self.euler_frd[1], psi_rad=self.euler_frd[2],
                    q_Pa=self.q, f_par_N=self.f_par, f_perp_N=self.f_perp,
                    feasible=self.feasible, reason=self.reason)
        return pd.DataFrame(cols)


def _as_samples(name, x, n):
    x = np.asarray(x, dtype=float)
    if x.ndim == 1 and x.shape == (3,):
        x = np.broadcast_to(x, (n, 3))
    if x.shape != (n, 3):
        raise TrajectoryError(f"{name} must have shape ({n}, 3), got {x.shape}")
    if not np.isfinite(x).all():
        raise TrajectoryError(f"{name} contains NaN or infinite values")
    return x


def _rates(e_a, v_a_norm, a_a, F_req, F_req_dot, f_par, F_perp, f_perp, level, n_curve):
    """Time derivatives of e_a and n_curve (Step 7: they depend on v_a(t) and F_req(t))."""
    P = lambda u, x: x - _dot(u, x)[..., None] * u  # noqa: E731 - projection off a unit vector
    e_a_dot = P(e_a, a_a) / v_a_norm[..., None]
    f_par_dot = _dot(F_req_dot, e_a) + _dot(F_req, e_a_dot)
    F_perp_dot = F_req_dot - f_par_dot[..., None] * e_a - f_par[..., None] * e_a_dot
    safe = np.where(level, 1.0, f_perp)
    n_dot = P(n_curve, F_perp_dot) / safe[..., None]
    f_perp_dot = _dot(n_curve, F_perp_dot)
    if np.any(level):  # wings-level rule: n = P(ref)/|P(ref)| with P the projection off e_a
        e, ed, nc = e_a[level], e_a_dot[level], n_curve[level]
        ref = _level_reference(e)
        m = ref - _dot(ref, e)[..., None] * e
        m_dot = -(_dot(ref, ed)[..., None] * e + _dot(ref, e)[..., None] * ed)
        n_dot[level] = P(nc, m_dot) / norm(m, keepdims=True)
    return e_a_dot, n_dot, f_par_dot, f_perp_dot


def _omega_from_jet(e_a, e_a_dot, n, n_dot, alpha, alpha_dot):
    """Angular velocity of eq. 19's ``R = [c s n]`` from the derivatives of eq. 18.

    Eq. 24, ``omega_W = (c x c_dot + s x s_dot + n x n_dot)/2``, is evaluated in the equivalent
    closed form (see :func:`omega_eq24` and its test): the trajectory frame ``(e_a, s, n_curve)``
    turns at ``e_a x e_a_dot - (s . n_curve_dot) e_a`` and the body pitches about ``s`` by ``alpha``
    (eq. 18 is a rotation by ``-alpha`` about ``s``), so ``omega_W = omega_traj - alpha_dot s``.
    """
    s = cross(n, e_a)
    return cross(e_a, e_a_dot) - _dot(s, n_dot)[..., None] * e_a - alpha_dot[..., None] * s


def omega_eq24(e_a, e_a_dot, n, n_dot, alpha, alpha_dot):
    """Eq. 24 literally, ``(c x c_dot + s x s_dot + n x n_dot)/2`` with the derivatives of eq. 18."""
    ca, sa = np.cos(alpha)[..., None], np.sin(alpha)[..., None]
    ad = alpha_dot[..., None]
    c = ca * e_a + sa * n
    nb = -sa * e_a + ca * n
    s = cross(n, e_a)
    c_dot = ca * e_a_dot + sa * n_dot + ad * nb
    nb_dot = -sa * e_a_dot + ca * n_dot - ad * c
    s_dot = cross(n_dot, e_a) + cross(n, e_a_dot)
    return 0.5 * (cross(c, c_dot) + cross(s, s_dot) + cross(nb, nb_dot))


def invert(aircraft: Aircraft, t, p_W, v_W, a_W, *, j_W=None, s_W=None, w_W=None, w_dot_W=None,
           f_ext_W=None, f_ext_dot_W=None, f_ext_ddot_W=None, w_ddot_W=None, tau_ext_B=None,
           rho=1.225, g=9.80665,
           eps_airspeed: float = 1e-3, max_iter: int = 50, u_tol: float = 1e-12, alpha_prev=None, branches: str = "all",
           prefer_valid: bool = True,
           _jet_h: float = 1e-5) -> IFDResult:
    """Steps 0-9 of seed 000 Sec. III-A for ``N`` samples (arrays ``(N,)`` and ``(N, 3)``).

    ``w_dot_W`` (wind rate) and ``f_ext_dot_W`` enter the analytic ``omega`` only, their second
    derivatives ``w_ddot_W``, ``f_ext_ddot_W`` the snap jet of ``omega_dot`` only; when the jerk (snap) is
    given and they are not, they are differentiated numerically from the samples (zero for one sample). ``rho`` and ``g`` may be
    per-sample arrays; ``g`` may be a gravity vector ``g_W``. ``branches`` is passed to
    :func:`ifd.balance.solve_balance`: ``"all"`` lists every root per sample, ``"physical"`` is the fast
    path that lists only the picked one (same pick). ``prefer_valid=False`` with ``alpha_prev`` follows
    a chosen branch outside the polar's validity range (e.g. post-stall; it is still flagged).
    """
    ac = aircraft
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 1 or not np.isfinite(t).all():
        raise TrajectoryError("t must be a 1-D array of finite times")
    n = t.size
    if n > 1 and np.any(np.diff(t) <= 0):
        raise TrajectoryError("t must be strictly increasing")
    p_W = _as_samples("p_W", p_W, n)
    v_W = _as_samples("v_W", v_W, n)
    a_W = _as_samples("a_W", a_W, n)
    w = np.zeros((n, 3)) if w_W is None else _as_samples("w_W", w_W, n)
    f_ext = np.zeros((n, 3)) if f_ext_W is None else _as_samples("f_ext_W", f_ext_W, n)
    tau_ext = None if tau_ext_B is None else _as_samples("tau_ext_B", tau_ext_B, n)
    rho = np.broadcast_to(np.asarray(rho, dtype=float), (n,))
    g_W = np.broadcast_to(gravity_W(g), (n, 3))
    if np.any(rho <= 0):
        raise TrajectoryError("rho must be > 0")

    def numdiff(x):
        if n < 3:
            raise TrajectoryError("numerical differentiation needs at least 3 samples")
        return np.gradient(x, t, axis=0, edge_order=2)

    analytic = j_W is not None
    if analytic:
        j_W = _as_samples("j_W", j_W, n)
        w_dot = (np.zeros((n, 3)) if w_W is None else numdiff(w)) if w_dot_W is None else _as_samples("w_dot_W", w_dot_W, n)
        f_ext_dot = (np.zeros((n, 3)) if f_ext_W is None else numdiff(f_ext)) if f_ext_dot_W is None else \
            _as_samples("f_ext_dot_W", f_ext_dot_W, n)
    else:
        w_dot = f_ext_dot = None

    def kinematics(v, a, wv, fe):
        """Steps 0-3: flow direction, q, required force, its split, lift direction."""
        v_a = v - wv
        e_a, speed = aero.flow_direction(v_a, eps_airspeed)
        q = aero.dynamic_pressure(rho, speed)
        F_req = required_force_W(ac.mass_kg, a, g_W, fe)
        f_par, F_perp, f_perp = decompose_required_force(F_req, e_a)
        tol = 1e-12 * (norm(F_req) + ac.mass_kg * norm(g_W))
        n_c, s_c, level = lift_direction_W(F_perp, f_perp, e_a, tol)
        return dict(v_a=v_a, e_a=e_a, speed=speed, q=q, F_req=F_req, f_par=f_par, F_perp=F_perp,
                    f_perp=f_perp, n_c=n_c, level=level, zero_airspeed=norm(v_a) < eps_airspeed)

    from .balance import solve_balance  # the 2D force-balance solver (eqs. 21-23)

    K = kinematics(v_W, a_W, w, f_ext)
    Q = K["q"] * ac.S_m2
    d = ac.derivatives
    u = np.zeros((n, 3))
    dCL = np.zeros(n)
    dCD = np.zeros(n)
    converged = np.zeros(n, dtype=bool)
    uses_controls = (d.CL_de != 0.0) or (d.CD_de != 0.0)
    it = 0
    prev = alpha_prev
    for it in range(1, max_iter + 1):  # Steps 5-9, iterated only when controls change lift/drag
        bal = solve_balance(K["f_par"], K["f_perp"], Q, ac.polar, dC_L=dCL, dC_D=dCD, alpha_prev=prev,
                            branches=branches, prefer_valid=prefer_valid)
        alpha, T = _picked_or_nearest(bal, prev)
        C_L = ac.polar.CL(alpha) + dCL
        C_D = ac.polar.CD(alpha) + dCD
        R = attitude_from_flow(K["e_a"], K["n_c"], alpha)
        # Sec. III-B zero airspeed: thrust along F_req, T = |F_req|, roll kept from the level reference.
        za = K["zero_airspeed"]
        if np.any(za):
            Fr = K["F_req"][za]
            c_z = _unit(Fr)
            ref = _level_reference(c_z)
            n_z = _unit(ref - _dot(ref, c_z)[..., None] * c_z)
            R[za] = np.stack([c_z, cross(n_z, c_z), n_z], axis=-1)
            T = np.where(za, norm(K["F_req"]), T)
            alpha = np.where(za, 0.0, alpha)

        # Step 7: angular velocity
        if analytic:
            omega_W, alpha_dot = _analytic_omega(ac, K, alpha, C_L, C_D, dCL, dCD, Q, a_W, j_W, w_dot, f_ext_dot, rho)
            omega_B = np.einsum("...ji,...j->...i", R, omega_W)
            method = "analytic (jerk, eq. 24)"
        else:
            R_dot = numdiff(R)
            omega_B = vee(np.einsum("...ji,...jk->...ik", R, R_dot))
            method = "numerical dR/dt (2nd-order central differences)"
        if analytic and s_W is not None:
            s_arr = _as_samples("s_W", s_W, n)

            def second(name, given, first):
                if given is not None:
                    return _as_samples(name, given, n)
                return numdiff(first) if n >= 3 else np.zeros((n, 3))

            w_dd = second("w_ddot_W", w_ddot_W, w_dot)
            f_dd = second("f_ext_ddot_W", f_ext_ddot_W, f_ext_dot)
            om = []
            for sgn in (1.0, -1.0):
                h = sgn * _jet_h
                Kh = kinematics(v_W + a_W * h + j_W * h * h / 2 + s_arr * h ** 3 / 6, a_W + j_W * h + s_arr * h * h / 2,
                                w + w_dot * h + w_dd * h * h / 2, f_ext + f_ext_dot * h + f_dd * h * h / 2)
                Qh = Kh["q"] * ac.S_m2
                bal_h = solve_balance(Kh["f_par"], Kh["f_perp"], Qh, ac.polar, dC_L=dCL, dC_D=dCD, alpha_prev=alpha,
                                      branches="physical", prefer_valid=prefer_valid)
                ah, _ = _picked_or_nearest(bal_h, alpha)
                Rh = attitude_from_flow(Kh["e_a"], Kh["n_c"], ah)
                om_W, _ = _analytic_omega(ac, Kh, ah, ac.polar.CL(ah) + dCL, ac.polar.CD(ah) + dCD, dCL, dCD, Qh,
                                          a_W + j_W * h + s_arr * h * h / 2, j_W + s_arr * h, w_dot + w_dd * h,
                                          f_ext_dot + f_dd * h, rho)
                om.append(np.einsum("...ji,...j->...i", Rh, om_W))
            omega_dot_B = (om[0] - om[1]) / (2 * _jet_h)
            method += "; omega_dot from the snap jet (central, h = %.0e s)" % _jet_h
        elif n >= 3:
            omega_dot_B = numdiff(omega_B)
            method += "; omega_dot by 2nd-order central differences of omega_B(t)"
        else:
            omega_dot_B = np.zeros((n, 3))
            method += "; omega_dot = 0 (single sample: steady)"

        # Step 8: required moment coefficients; Step 9: allocation
        D_omega = moments.damping_matrix_B(d, rho, K["speed"], ac.S_m2, ac.b_m, ac.c_m)
        C_req = required_moment_coefficients_B(ac.I_B, omega_B, omega_dot_B, tau_ext, None, D_omega,
                                               K["q"], ac.S_m2, ac.b_m, ac.c_m)
        e_a_B = np.einsum("...ji,...j->...i", R, K["e_a"])
        beta = aero.sideslip(e_a_B)
        alloc = moments.allocate_controls(C_req, moments.passive_coefficients_B(d, alpha, beta),
                                          moments.control_effectiveness_B(d), ac.deflection_max_rad)
        du = np.abs(alloc.u - u).max(axis=-1) if n else np.zeros(0)
        u = alloc.u
        converged = du <= u_tol
        if not uses_controls:
            converged[:] = True
            break
        if converged.all():
            break
        dCL, dCD = moments.force_coefficient_increments(d, u)
        prev = alpha

    zero = K["zero_airspeed"]
    flags = {
        "zero_airspeed": zero,
        "wings_level": K["level"] & ~zero,
        "no_attitude": (bal.n_branches == 0) & ~zero,
        "negative_thrust": ~zero & (bal.n_branches > 0) & ~(T > 0),
        "alpha_beyond_validity": ~zero & ~ac.polar.in_validity(alpha),
        "thrust_above_max": T > ac.T_max_N,
        "aileron_saturated": alloc.saturated[:, 0],
        "elevator_saturated": alloc.saturated[:, 1],
        "rudder_saturated": alloc.saturated[:, 2],
        "controls_not_converged": ~converged,
    }
    feasible = ~np.logical_or.reduce([flags[k] for k in flags if k in INFEASIBLE])
    C_FRD = flu_to_frd(C_req)
    return IFDResult(
        t=t, R_W_B=R, omega_B=omega_B, omega_dot_B=omega_dot_B, alpha=alpha, beta=beta, T=T, C_L=C_L, C_D=C_D,
        C_B=C_req, C_FRD=C_FRD, u=u, u_saturated=alloc.saturated, u_required=alloc.u_unclipped, euler_frd=euler321_from_flu(R), q=K["q"],
        f_par=K["f_par"], f_perp=K["f_perp"], e_a_W=K["e_a"], n_curve_W=K["n_c"], F_req_W=K["F_req"],
        D_omega_B=D_omega, flags=flags, feasible=feasible, balance=bal, iterations=it, omega_method=method,
    )


def _picked_or_nearest(bal, alpha_prev):
    """The balance's picked root; where it picked none but roots exist (all need T < 0), the root
    nearest to ``alpha_prev`` (default 0), so the attitude is still defined and the sample is flagged
    ``negative_thrust``; ``alpha = 0, T = NaN`` where there is no root at all (``no_attitude``)."""
    alpha = np.array(bal.alpha, dtype=float, copy=True)
    T = np.array(bal.T, dtype=float, copy=True)
    miss = ~np.isfinite(alpha) & (bal.n_branches > 0)
    if np.any(miss):
        ref = 0.0 if alpha_prev is None else np.broadcast_to(alpha_prev, alpha.shape)[miss]
        A = bal.alphas[miss]
        dist = np.abs(np.angle(np.exp(1j * (A - np.asarray(ref)[..., None]))))
        dist = np.where(np.isfinite(A), dist, np.inf)
        k = np.argmin(dist, axis=-1)
        alpha[miss] = np.take_along_axis(A, k[:, None], -1)[:, 0]
        T[miss] = np.take_along_axis(bal.thrusts[miss], k[:, None], -1)[:, 0]
    alpha = np.where(np.isfinite(alpha), alpha, 0.0)
    return alpha, T


def _analytic_omega(ac, K, alpha, C_L, C_D, dCL, dCD, Q, a_W, j_W, w_dot, f_ext_dot, rho):
    """Analytic omega_W from the jerk: eq. 24 on the derivatives of eq. 18 (control increments held fixed)."""
    a_a = a_W - w_dot
    F_req_dot = ac.mass_kg * j_W - f_ext_dot
    e_a_dot, n_dot, f_par_dot, f_perp_dot = _rates(K["e_a"], K["speed"], a_a, K["F_req"], F_req_dot, K["f_par"],
                                                   K["F_perp"], K["f_perp"], K["level"], K["n_c"])
    Q_dot = rho * ac.S_m2 * _dot(K["v_a"], a_a)
    from .balance import balance_partials

    g_a, g_fpar, g_fperp, g_Q = balance_partials(alpha, K["f_par"], K["f_perp"], Q, C_L, C_D,
                                                 ac.polar.dCL(alpha), ac.polar.dCD(alpha))
    f_perp_rate = np.where(K["level"], 0.0, f_perp_dot)
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha_dot = -(g_fpar * f_par_dot + g_fperp * f_perp_rate + g_Q * Q_dot) / g_a
    alpha_dot = np.where(np.isfinite(alpha_dot), alpha_dot, 0.0)
    return _omega_from_jet(K["e_a"], e_a_dot, K["n_c"], n_dot, alpha, alpha_dot), alpha_dot
