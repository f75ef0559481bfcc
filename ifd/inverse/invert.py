"""General inverse flight dynamics, Steps 0-9 of Franchi & Gabellieri Sec. III-A, vectorised over samples.

Given a sampled CoM trajectory (position, velocity, acceleration; jerk and snap optional), wind,
external force and moment, :func:`invert` returns per sample the attitude ``R_W_B`` (eq. 19), the
angular velocity ``omega_B`` (eq. 24) and its rate, the coordinated-flight pair (T, alpha) (eq. 23),
the force coefficients, the required moment coefficients (eq. 26, FLU; FRD derived), the control
deflections (eq. 28) and a feasibility verdict with machine-readable reasons (Sec. III-B).

Steps 0-3 are :mod:`ifd.inverse.flow_frame`, Steps 5-9 the core shared with the tethered circle (:mod:`ifd.inverse.core`);
this module normalises the inputs and supplies Step 7, the angular velocity:
with the jerk given, ``omega`` is analytic -- eq. 24 applied to the time derivatives of eq. 18, with
``alpha_dot`` from the implicit function theorem on eq. 23. Without jerk, ``R(t)`` is differentiated
numerically (second-order central differences, ``np.gradient`` with ``edge_order=2``). ``omega_dot`` is
a second-order central difference: of the analytic ``omega`` evaluated on the local Taylor jet
``t +- h`` when the snap is given (error O(h^2), h = 1e-5 s), of the sampled ``omega_B(t)`` otherwise.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ifd.aircraft.dynamics import gravity_W
from ifd.aircraft.parameters import Aircraft
from ifd.balance.all_roots import balance_partials, solve_balance
from ifd.inverse.core import (INFEASIBLE, MAX_ITER, REASONS, U_TOL, Omega, aerodynamic_flags, feasible_from,
                              picked_or_nearest, required_moment_coefficients_B, slowest, steps_5_to_9)
from ifd.inverse.flow_frame import (FlowState, attitude_from_flow, decompose_required_force, flow_state,
                                    level_reference, lift_direction_W, required_force_W)
from ifd.numerics.frames import FRDViews, cross, dot, norm, vee
from ifd.numerics.sample_windows import STENCIL, WINDOW_ROWS, Assembly, Window, windows


class TrajectoryError(ValueError):
    """Input arrays that cannot describe a trajectory."""


@dataclass(frozen=True)
class IFDResult(FRDViews):
    """Per-sample IFD output; arrays have the samples' leading shape ``(N,)``, vectors ``(N, 3)`` in the
    frame their name ends with (B = FLU body, W = NWU world), SI units, angles in rad.

    FRD values and the JSBSim Euler angles are derived (properties), not stored.
    """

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
    u: np.ndarray  # deflections (delta_a, delta_e, delta_r), rad, within the actuator limits
    u_saturated: np.ndarray
    u_required: np.ndarray  # the deflections eq. 28 asks for before the limits (= u where not saturated)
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
    passes: np.ndarray | None = None  # Steps 5-9 passes until each sample's deflections came to rest
    omega_method: str = ""

    @property
    def iterations(self) -> int:
        """The Steps 5-9 passes of the slowest sample (1 where the controls do not change lift or drag)."""
        return slowest(self.passes)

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


def _as_samples(name, x, n):
    x = np.asarray(x, dtype=float)
    if x.ndim == 1 and x.shape == (3,):
        x = np.broadcast_to(x, (n, 3))
    if x.shape != (n, 3):
        raise TrajectoryError(f"{name} must have shape ({n}, 3), got {x.shape}")
    if not np.isfinite(x).all():
        raise TrajectoryError(f"{name} contains NaN or infinite values")
    return x


def _rates(flow: FlowState, a_a, F_req_dot):
    """Time derivatives of ``e_a`` and ``n_curve`` and of ``f_par``, ``f_perp`` (Step 7: they depend on
    ``v_a(t)`` and ``F_req(t)``), from the air-relative acceleration ``a_a`` and ``dF_req/dt``, shape (N, 3)."""
    e_a, v_a_norm, F_req, f_par = flow.e_a_W, flow.speed, flow.F_req_W, flow.f_par
    f_perp, level, n_curve = flow.f_perp, flow.level, flow.n_curve_W
    P = lambda u, x: x - dot(u, x)[..., None] * u  # noqa: E731 - projection off a unit vector
    e_a_dot = P(e_a, a_a) / v_a_norm[..., None]
    f_par_dot = dot(F_req_dot, e_a) + dot(F_req, e_a_dot)
    F_perp_dot = F_req_dot - f_par_dot[..., None] * e_a - f_par[..., None] * e_a_dot
    safe = np.where(level, 1.0, f_perp)
    n_dot = P(n_curve, F_perp_dot) / safe[..., None]
    f_perp_dot = dot(n_curve, F_perp_dot)
    if np.any(level):  # wings-level rule: n = P(ref)/|P(ref)| with P the projection off e_a
        e, ed, nc = e_a[level], e_a_dot[level], n_curve[level]
        ref = level_reference(e)
        m = ref - dot(ref, e)[..., None] * e
        m_dot = -(dot(ref, ed)[..., None] * e + dot(ref, e)[..., None] * ed)
        n_dot[level] = P(nc, m_dot) / norm(m, keepdims=True)
    return e_a_dot, n_dot, f_par_dot, f_perp_dot


def _omega_from_jet(e_a, e_a_dot, n, n_dot, alpha, alpha_dot, s=None):
    """Angular velocity of eq. 19's ``R = [c s n]`` from the derivatives of eq. 18.

    Eq. 24, ``omega_W = (c x c_dot + s x s_dot + n x n_dot)/2``, is evaluated in the equivalent
    closed form (see :func:`omega_eq24` and its test): the trajectory frame ``(e_a, s, n_curve)``
    turns at ``e_a x e_a_dot - (s . n_curve_dot) e_a`` and the body pitches about ``s`` by ``alpha``
    (eq. 18 is a rotation by ``-alpha`` about ``s``), so ``omega_W = omega_traj - alpha_dot s``.
    """
    s = cross(n, e_a) if s is None else s
    return cross(e_a, e_a_dot) - dot(s, n_dot)[..., None] * e_a - alpha_dot[..., None] * s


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


@dataclass(frozen=True, eq=False)
class _Inputs:
    """The trajectory as arrays of shape (N,) and (N, 3), validated; the first derivatives of wind and
    external force only when the jerk is given (analytic omega), the snap jet's inputs only with the snap."""

    t: np.ndarray
    v_W: np.ndarray
    a_W: np.ndarray
    w_W: np.ndarray
    f_ext_W: np.ndarray
    tau_ext_B: np.ndarray | None
    rho: np.ndarray
    g_W: np.ndarray
    j_W: np.ndarray | None = None
    w_dot_W: np.ndarray | None = None
    f_ext_dot_W: np.ndarray | None = None
    s_W: np.ndarray | None = None
    w_ddot_W: np.ndarray | None = None
    f_ext_ddot_W: np.ndarray | None = None

    @property
    def n(self) -> int:
        return self.t.size

    def window(self, w: Window) -> "_Inputs":
        """The samples of window ``w`` (:mod:`ifd.numerics.sample_windows`)."""
        return _Inputs(**{f: (None if getattr(self, f) is None else w.take(getattr(self, f), is_time=f == "t"))
                          for f in self.__dataclass_fields__})

    def numdiff(self, x):
        """``dx/dt`` by second-order central differences (``np.gradient``, ``edge_order=2``)."""
        if self.n < 3:
            raise TrajectoryError("numerical differentiation needs at least 3 samples")
        return np.gradient(x, self.t, axis=0, edge_order=2)


def _normalise(t, p_W, v_W, a_W, j_W, s_W, w_W, w_dot_W, w_ddot_W, f_ext_W, f_ext_dot_W, f_ext_ddot_W, tau_ext_B,
               rho, g) -> _Inputs:
    """Validate and broadcast :func:`invert`'s arguments; derivatives not given are differentiated
    numerically from the samples (zero when the quantity itself is not given)."""
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 1 or not np.isfinite(t).all():
        raise TrajectoryError("t must be a 1-D array of finite times")
    n = t.size
    if n > 1 and np.any(np.diff(t) <= 0):
        raise TrajectoryError("t must be strictly increasing")
    _as_samples("p_W", p_W, n)
    inp = _Inputs(t=t, v_W=_as_samples("v_W", v_W, n), a_W=_as_samples("a_W", a_W, n),
                  w_W=np.zeros((n, 3)) if w_W is None else _as_samples("w_W", w_W, n),
                  f_ext_W=np.zeros((n, 3)) if f_ext_W is None else _as_samples("f_ext_W", f_ext_W, n),
                  tau_ext_B=None if tau_ext_B is None else _as_samples("tau_ext_B", tau_ext_B, n),
                  rho=np.broadcast_to(np.asarray(rho, dtype=float), (n,)), g_W=np.broadcast_to(gravity_W(g), (n, 3)))
    if np.any(inp.rho <= 0):
        raise TrajectoryError("rho must be > 0")
    if j_W is None:
        return inp

    def first(name, given, base, base_given):
        if given is not None:
            return _as_samples(name, given, n)
        return inp.numdiff(base) if base_given else np.zeros((n, 3))

    w_dot = first("w_dot_W", w_dot_W, inp.w_W, w_W is not None)
    f_dot = first("f_ext_dot_W", f_ext_dot_W, inp.f_ext_W, f_ext_W is not None)
    jet = {}
    if s_W is not None:
        def second(name, given, d1):
            if given is not None:
                return _as_samples(name, given, n)
            return inp.numdiff(d1) if n >= 3 else np.zeros((n, 3))

        jet = dict(s_W=_as_samples("s_W", s_W, n), w_ddot_W=second("w_ddot_W", w_ddot_W, w_dot),
                   f_ext_ddot_W=second("f_ext_ddot_W", f_ext_ddot_W, f_dot))
    return replace(inp, j_W=_as_samples("j_W", j_W, n), w_dot_W=w_dot, f_ext_dot_W=f_dot, **jet)


def _flow(ac: Aircraft, inp: _Inputs, eps_airspeed, h=0.0) -> FlowState:
    """Steps 0-3 at the samples (``h = 0``) or on the local Taylor jet ``t + h`` (needs jerk and snap)."""
    if h == 0.0:
        return flow_state(ac.mass_kg, inp.v_W, inp.a_W, inp.w_W, inp.f_ext_W, inp.rho, inp.g_W, eps_airspeed)
    v = inp.v_W + inp.a_W * h + inp.j_W * h * h / 2 + inp.s_W * h ** 3 / 6
    a = inp.a_W + inp.j_W * h + inp.s_W * h * h / 2
    w = inp.w_W + inp.w_dot_W * h + inp.w_ddot_W * h * h / 2
    fe = inp.f_ext_W + inp.f_ext_dot_W * h + inp.f_ext_ddot_W * h * h / 2
    return flow_state(ac.mass_kg, v, a, w, fe, inp.rho, inp.g_W, eps_airspeed)


def _jet_derivatives(inp: _Inputs, h: float):
    """``(a_W, j_W, w_dot_W, f_ext_dot_W)`` on the Taylor jet at ``t + h``."""
    return (inp.a_W + inp.j_W * h + inp.s_W * h * h / 2, inp.j_W + inp.s_W * h, inp.w_dot_W + inp.w_ddot_W * h,
            inp.f_ext_dot_W + inp.f_ext_ddot_W * h)


def _omega_dot_snap_jet(ac, inp: _Inputs, eps_airspeed, alpha, dCL, dCD, prefer_valid, h):
    """``omega_dot_B`` [rad/s^2] as the central difference of the analytic ``omega_B`` on the jets ``t +- h``."""
    om = []
    for sgn in (1.0, -1.0):
        hs = sgn * h
        fl = _flow(ac, inp, eps_airspeed, hs)
        Qh = fl.q * ac.S_m2
        bal_h = solve_balance(fl.f_par, fl.f_perp, Qh, ac.polar, dC_L=dCL, dC_D=dCD, alpha_prev=alpha,
                              branches="physical", prefer_valid=prefer_valid)
        ah, _ = picked_or_nearest(bal_h, alpha)
        Rh = attitude_from_flow(fl.e_a_W, fl.n_curve_W, ah, fl.s_W)
        a_h, j_h, wd_h, fd_h = _jet_derivatives(inp, hs)
        om_W, _ = _analytic_omega(ac, fl, ah, ac.polar.CL(ah) + dCL, ac.polar.CD(ah) + dCD, a_h, j_h, wd_h, fd_h,
                                  inp.rho)
        om.append(np.einsum("...ji,...j->...i", Rh, om_W))
    return (om[0] - om[1]) / (2 * h)


def _omega_rule(ac, inp: _Inputs, flow: FlowState, eps_airspeed, prefer_valid, jet_h):
    """Step 7 for sampled motion (see the module docstring): an :data:`ifd.inverse.core.OmegaRule`."""
    n = inp.n

    def rule(alpha, R, C_L, C_D, dCL, dCD) -> Omega:
        if inp.j_W is not None:
            omega_W, _ = _analytic_omega(ac, flow, alpha, C_L, C_D, inp.a_W, inp.j_W, inp.w_dot_W, inp.f_ext_dot_W,
                                         inp.rho)
            omega_B = np.einsum("...ji,...j->...i", R, omega_W)
            method = "analytic (jerk, eq. 24)"
        else:
            omega_B = vee(np.einsum("...ji,...jk->...ik", R, inp.numdiff(R)))
            method = "numerical dR/dt (2nd-order central differences)"
        if inp.j_W is not None and inp.s_W is not None:
            omega_dot_B = _omega_dot_snap_jet(ac, inp, eps_airspeed, alpha, dCL, dCD, prefer_valid, jet_h)
            method += "; omega_dot from the snap jet (central, h = %.0e s)" % jet_h
        elif n >= 3:
            omega_dot_B = inp.numdiff(omega_B)
            method += "; omega_dot by 2nd-order central differences of omega_B(t)"
        else:
            omega_dot_B = np.zeros((n, 3))
            method += "; omega_dot = 0 (single sample: steady)"
        return Omega(omega_B, omega_dot_B, method)

    return rule


def invert(aircraft: Aircraft, t, p_W, v_W, a_W, *, j_W=None, s_W=None, w_W=None, w_dot_W=None,
           f_ext_W=None, f_ext_dot_W=None, f_ext_ddot_W=None, w_ddot_W=None, tau_ext_B=None,
           rho=1.225, g=9.80665,
           eps_airspeed: float = 1e-3, max_iter: int = MAX_ITER, u_tol: float = U_TOL, alpha_prev=None,
           branches: str = "all", prefer_valid: bool = True,
           _jet_h: float = 1e-5) -> IFDResult:
    """Steps 0-9 of Franchi & Gabellieri Sec. III-A for ``N`` samples.

    Parameters
    ----------
    aircraft : Aircraft
        The airframe (:func:`ifd.load_aircraft`).
    t : array_like, shape (N,)
        Strictly increasing sample times [s].
    p_W, v_W, a_W : array_like, shape (N, 3) or (3,)
        CoM position [m], velocity [m/s] and acceleration [m/s^2] in W (NWU).
    j_W, s_W : array_like, shape (N, 3), optional
        Jerk [m/s^3] (analytic omega, eq. 24) and snap [m/s^4] (omega_dot from the snap jet).
    w_W, w_dot_W, w_ddot_W : array_like, shape (N, 3), optional
        Wind [m/s] in W and its first two time derivatives.
    f_ext_W, f_ext_dot_W, f_ext_ddot_W : array_like, shape (N, 3), optional
        External force [N] in W (eq. 14) and its first two time derivatives.
    tau_ext_B : array_like, shape (N, 3), optional
        External moment [N m] in B (FLU), eq. 25.
    rho : float or array_like, shape (N,)
        Air density [kg/m^3].
    g : float or array_like, shape (3,) or (N, 3)
        Gravity: scalar ``g`` [m/s^2] (``-g e3``) or the vector ``g_W``.
    eps_airspeed : float
        Airspeed [m/s] below which the flow frame is undefined (``zero_airspeed``).
    max_iter, u_tol : int, float
        Steps 5-9 iteration limit and deflection tolerance [rad] (:func:`ifd.inverse.core.steps_5_to_9`).
    alpha_prev : array_like, shape (N,), optional
        Branch to follow [rad]; ``prefer_valid=False`` follows it outside the polar's validity range
        (e.g. post-stall; it is still flagged).
    branches : {"all", "physical"}
        Passed to :func:`ifd.balance.all_roots.solve_balance`: every root per sample, or the fast path that lists only
        the picked one (same pick).
    prefer_valid : bool
        ``False`` picks the positive-thrust root nearest to ``alpha_prev`` even outside the validity range.

    ``w_dot_W`` (wind rate) and ``f_ext_dot_W`` enter the analytic ``omega`` only, their second derivatives
    the snap jet of ``omega_dot`` only; when the jerk (snap) is given and they are not, they are
    differentiated numerically from the samples (zero for one sample). The infeasible edge cases (no root,
    no ``T >= 0`` root) follow :mod:`ifd.inverse.core`.

    Returns
    -------
    IFDResult
    """
    inp = _normalise(t, p_W, v_W, a_W, j_W, s_W, w_W, w_dot_W, w_ddot_W, f_ext_W, f_ext_dot_W, f_ext_ddot_W,
                     tau_ext_B, rho, g)
    options = dict(eps_airspeed=eps_airspeed, max_iter=max_iter, u_tol=u_tol, branches=branches,
                   prefer_valid=prefer_valid, jet_h=_jet_h)
    if inp.n <= WINDOW_ROWS:
        return _invert_window(aircraft, inp, alpha_prev, **options)
    return _invert_windowed(aircraft, inp, alpha_prev, options)


def window_context(ac: Aircraft, *, jerk: bool, snap: bool, max_iter: int = MAX_ITER) -> int:
    """Samples on each side that a sample's :func:`invert` answer depends on (:mod:`ifd.numerics.sample_windows`).

    :data:`~ifd.numerics.sample_windows.STENCIL` where one pass of Steps 5-9 settles the answer or where the rates
    do not depend on the attitude (jerk and snap given: eq. 24 and its snap jet, pointwise). Where the controls
    change lift or drag and the rates are differenced from the attitude (no jerk, or jerk without snap), every
    pass differences the attitude the pass before left, so each of the ``max_iter`` passes reaches one stencil
    farther: ``STENCIL * (max_iter + 1)``."""
    d = ac.derivatives
    if (d.CL_de == 0.0 and d.CD_de == 0.0) or (jerk and snap):
        return STENCIL
    return STENCIL * (max_iter + 1)


def _invert_windowed(ac: Aircraft, inp: _Inputs, alpha_prev, options: dict) -> IFDResult:
    """:func:`invert` window by window (:mod:`ifd.numerics.sample_windows`), each with :func:`window_context` rows
    of context: the same numbers as one window of all the samples, bit for bit."""
    ap = None if alpha_prev is None else np.broadcast_to(np.asarray(alpha_prev, dtype=float), (inp.n,))
    context = window_context(ac, jerk=inp.j_W is not None, snap=inp.s_W is not None, max_iter=options["max_iter"])
    whole = Assembly(inp.n)
    for w in windows(inp.t, WINDOW_ROWS, context):
        whole.put(_invert_window(ac, inp.window(w), None if ap is None else w.take(ap), **options), w)
    return whole.result()


def _invert_window(ac: Aircraft, inp: _Inputs, alpha_prev, *, eps_airspeed, max_iter, u_tol, branches, prefer_valid,
                   jet_h) -> IFDResult:
    """Steps 0-9 on validated inputs (:func:`invert`'s parameters)."""
    flow = _flow(ac, inp, eps_airspeed)
    res = steps_5_to_9(ac, flow, inp.rho, _omega_rule(ac, inp, flow, eps_airspeed, prefer_valid, jet_h),
                       tau_ext_B=inp.tau_ext_B, alpha_prev=alpha_prev, branches=branches, prefer_valid=prefer_valid,
                       max_iter=max_iter, u_tol=u_tol)
    zero = flow.zero_airspeed
    flags = {"zero_airspeed": zero, "wings_level": flow.level & ~zero, **aerodynamic_flags(ac, res, zero)}
    alloc = res.allocation
    return IFDResult(
        t=inp.t, R_W_B=res.R_W_B, omega_B=res.omega.omega_B, omega_dot_B=res.omega.omega_dot_B, alpha=res.alpha,
        beta=res.beta, T=res.T, C_L=res.C_L, C_D=res.C_D, C_B=res.C_B, u=alloc.u, u_saturated=alloc.saturated,
        u_required=alloc.u_unclipped, q=flow.q, f_par=flow.f_par, f_perp=flow.f_perp, e_a_W=flow.e_a_W,
        n_curve_W=flow.n_curve_W, F_req_W=flow.F_req_W, D_omega_B=res.D_omega_B, flags=flags,
        feasible=feasible_from(flags), balance=res.balance, passes=res.passes, omega_method=res.omega.method,
    )


def _analytic_omega(ac, flow: FlowState, alpha, C_L, C_D, a_W, j_W, w_dot, f_ext_dot, rho):
    """Analytic omega_W from the jerk: eq. 24 on the derivatives of eq. 18 (control increments held fixed)."""
    a_a = a_W - w_dot
    F_req_dot = ac.mass_kg * j_W - f_ext_dot
    e_a_dot, n_dot, f_par_dot, f_perp_dot = _rates(flow, a_a, F_req_dot)
    Q = flow.q * ac.S_m2
    Q_dot = rho * ac.S_m2 * dot(flow.v_a_W, a_a)
    g_a, g_fpar, g_fperp, g_Q = balance_partials(alpha, flow.f_par, flow.f_perp, Q, C_L, C_D,
                                                 ac.polar.dCL(alpha), ac.polar.dCD(alpha))
    f_perp_rate = np.where(flow.level, 0.0, f_perp_dot)
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha_dot = -(g_fpar * f_par_dot + g_fperp * f_perp_rate + g_Q * Q_dot) / g_a
    alpha_dot = np.where(np.isfinite(alpha_dot), alpha_dot, 0.0)
    return _omega_from_jet(flow.e_a_W, e_a_dot, flow.n_curve_W, n_dot, alpha, alpha_dot, flow.s_W), alpha_dot
