"""Tethered flight on a spherical parallel: the solution of seed 000 Sec. IV, with verdicts.

The aircraft flies the parallel of colatitude ``theta`` on the sphere of radius ``L`` (the tether)
at constant speed ``v0``, pulled towards the centre by the tension ``F_ext`` (no wind). The closed
forms that need no aircraft live in :mod:`ifd.bank`; this module builds the full steady-circle
solution from the GENERAL pieces of Sec. III (ARCHITECTURE: the tethered case calls them):

* kinematics of eqs. (30)-(32) and the tether force ``f_ext = -F_ext e_r`` (Sec. IV), at any phase;
* ``F_req`` by eq. (14) (:func:`ifd.inverse.required_force_W`), its split (15) and the lift direction
  (16)-(17) (:func:`ifd.inverse.decompose_required_force`, :func:`ifd.inverse.lift_direction_W`),
  which reproduce eqs. (33)-(36) -- ``f_par = 0``, ``f_perp = sqrt(A_h^2 + A_z^2)``;
* ``(T, alpha)`` of eq. (37) from the all-branch balance solver (:func:`ifd.balance.solve_balance`),
  with the Cardano value of eqs. (38)-(39) beside it (:func:`ifd.balance.cardano_alpha_thrust`);
* the attitude (18)-(19) (:func:`ifd.inverse.attitude_from_flow`), ``omega_W = +-omega_cir e3`` and
  ``omega_B = R^T omega_W`` (Sec. IV, constant in B since R rotates uniformly about e3);
* the required moment coefficients (25)-(26) with ``omega_dot = 0`` (the gyroscopic term and the
  damping ``D_omega``) and the deflections (28), iterating Steps 5-9 when controls change lift/drag;
* Appendix B: the specific force ``f_meas_B = R^T (a_W - g_W)`` and its lateral ("ball") part.

Direction of travel: ``clockwise=False`` is the seed's (``psi`` increasing, counter-clockwise seen
from above, a left turn): ``e_a = e_t``, ``omega_W = +omega_cir e3``, an inward bank is a negative
JSBSim roll ``phi``. ``clockwise=True`` flies ``psi`` decreasing: ``e_a = -e_t``, ``omega_W =
-omega_cir e3``, ``s = n_curve x e_a`` changes sign, an inward bank is a positive ``phi``. The
wind-axis bank ``mu`` (eq. 40-41, positive inward) and ``A_h, A_z, f_perp, T, alpha`` are the same
for both directions. The phase ``psi`` is always the azimuth of the position (eq. 30).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import bank
from .aircraft import Aircraft, load_aircraft
from .bank import (CircleGeometry, GeometryError, ParallelInputError, circle_geometry,  # noqa: F401 (API)
                   circle_kinematics)
from .frames import euler321_from_flu, flu_to_frd
from .inverse import INFEASIBLE as IFD_INFEASIBLE
from .jsonsafe import jsonable
from .inverse import REASONS as IFD_REASONS
from .polar import LinearParabolicPolar

#: Reason codes a solution can carry (machine-readable); all of them make it infeasible. The
#: aerodynamic ones are the general IFD's (:data:`ifd.inverse.REASONS`); two belong to the tether.
REASONS = {
    "tether_pushes_over": "A_z <= 0: the tether's vertical pull exceeds the weight, the required force points down",
    "slack_tether": "F_ext < 0: a tether cannot push (pass allow_push=True for a pushing external force)",
    **{k: v for k, v in IFD_REASONS.items() if k in IFD_INFEASIBLE and k != "zero_airspeed"},
}

_E3 = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True, eq=False)
class ParallelSolution:
    """The steady tethered circle (Sec. IV); arrays have the broadcast shape of the inputs.

    Attitude-related vectors are given at phase ``psi = 0``; :meth:`state_at` gives the state at any
    phase. Angles in rad, forces in N, SI throughout.
    """

    aircraft: Aircraft = field(repr=False)
    geometry: CircleGeometry
    v0: np.ndarray
    F_ext: np.ndarray
    rho: np.ndarray
    g: np.ndarray
    direction: np.ndarray  # +1 counter-clockwise (seed), -1 clockwise
    allow_push: bool
    eta: np.ndarray
    kappa: np.ndarray
    omega_cir: np.ndarray
    q: np.ndarray
    A_h: np.ndarray
    A_z: np.ndarray
    A_h_in: np.ndarray
    f_par: np.ndarray  # from eq. 15 on the general F_req (0 up to rounding)
    f_perp: np.ndarray
    mu: np.ndarray  # wind-axis bank, eq. 40 (positive inward)
    regime: np.ndarray  # bank.CENTRIFUGAL / ZERO_BANK / TENSION
    zero_bank_tension: np.ndarray
    alpha: np.ndarray
    T: np.ndarray
    balance: object = field(repr=False)
    alpha_cardano: np.ndarray = None
    T_cardano: np.ndarray = None
    C_L: np.ndarray = None
    C_D: np.ndarray = None
    R_W_B: np.ndarray = None  # phase 0
    omega_W: np.ndarray = None
    omega_B: np.ndarray = None  # constant along the circle
    euler_frd: tuple = None  # (phi, theta, psi) at phase 0, JSBSim convention
    D_omega_B: np.ndarray = None
    C_B: np.ndarray = None  # required (C_l, C_m, C_n), FLU (eq. 26)
    C_FRD: np.ndarray = None
    u: np.ndarray = None  # (delta_a, delta_e, delta_r) rad (eq. 28, clipped)
    u_unclipped: np.ndarray = None
    u_saturated: np.ndarray = None
    specific_force_B: np.ndarray = None  # App. B, constant in B
    flags: dict = field(default_factory=dict)
    feasible: np.ndarray = None
    iterations: int = 0

    # --- derived quantities ------------------------------------------------------------------
    @property
    def shape(self):
        return np.shape(self.v0)

    @property
    def phi(self):
        """JSBSim Euler roll at phase 0 (differs from ``mu`` when alpha != 0)."""
        return self.euler_frd[0]

    @property
    def lift(self):
        return self.q * self.aircraft.S_m2 * self.C_L

    @property
    def drag(self):
        return self.q * self.aircraft.S_m2 * self.C_D

    @property
    def lateral_specific_force(self):
        """App. B: the body-y (FLU, +left) specific force an accelerometer reads although beta = 0."""
        return self.specific_force_B[..., 1]

    @property
    def ball_angle(self):
        """App. B: tilt of the specific force from the body z axis about x, ``atan2(f_y, f_z)`` (FLU)."""
        return np.arctan2(self.specific_force_B[..., 1], self.specific_force_B[..., 2])

    def _flat_reasons(self) -> list:
        shape = self.shape
        flat = [[] for _ in range(int(np.prod(shape)))]
        for code in REASONS:
            mask = np.broadcast_to(self.flags.get(code, False), shape).reshape(-1)
            for i in np.flatnonzero(mask):
                flat[i].append(code)
        return flat

    @property
    def reasons(self):
        """Reason codes (in the order of :data:`REASONS`): a list for a single circle, nested lists for a batch."""
        flat = self._flat_reasons()
        shape = self.shape
        if shape == ():
            return flat[0]

        def nest(items, dims):
            if len(dims) == 1:
                return items
            step = len(items) // dims[0]
            return [nest(items[i * step:(i + 1) * step], dims[1:]) for i in range(dims[0])]

        return nest(flat, list(shape))

    # --- the state along the circle --------------------------------------------------------------
    def state_at(self, psi) -> dict:
        """State at phase ``psi`` (azimuth of the position, rad; broadcasts with the solution's shape).

        Returns ``dict(p_W, v_W, a_W, R_W_B, omega_B, f_ext_W, e_r_W)`` -- the input of the forward model
        (with ``T = self.T`` and ``u = self.u``) and of the JSBSim state transfer.
        """
        from .inverse import attitude_from_flow

        psi = np.asarray(psi, dtype=float)
        kin = circle_kinematics(self.geometry, self.v0, self.F_ext, psi, self.direction)
        n_curve, _ = _lift_direction(self.aircraft, kin, self.g)
        shape = kin["p_W"].shape[:-1]
        R = attitude_from_flow(kin["e_a_W"], n_curve, np.broadcast_to(self.alpha, shape))
        return dict(p_W=kin["p_W"], v_W=kin["v_W"], a_W=kin["a_W"], R_W_B=R,
                    omega_B=np.broadcast_to(self.omega_B, shape + (3,)).copy(),
                    f_ext_W=kin["f_ext_W"], e_r_W=kin["e_r_W"])

    def state_at_time(self, t, psi0=0.0) -> dict:
        """:meth:`state_at` of ``psi(t) = psi0 + direction omega_cir t``."""
        return self.state_at(np.asarray(psi0, dtype=float) + self.direction * self.omega_cir * np.asarray(t, dtype=float))

    # --- output ----------------------------------------------------------------------------------
    def branches_list(self, index=()):
        bal = self.balance
        out = []
        for k in range(int(bal.n_branches[index])):
            out.append(dict(alpha_deg=math.degrees(float(bal.alphas[index + (k,)])),
                            thrust_N=float(bal.thrusts[index + (k,)]),
                            positive_thrust=bool(bal.positive_thrust[index + (k,)]),
                            in_validity=bool(bal.in_validity[index + (k,)]),
                            picked=k == int(bal.branch[index])))
        return out

    def to_dict(self, index=()) -> dict:
        """JSON-ready summary of one circle (``index`` into a batch; ``()`` for a single circle)."""
        if not isinstance(index, tuple):
            index = (index,)
        if len(index) != len(self.shape):
            raise ValueError(f"to_dict needs an index of length {len(self.shape)} for a batch of shape {self.shape}")

        def f(x):
            return float(np.broadcast_to(x, self.shape)[index])

        def vec(x):
            return [float(v) for v in np.broadcast_to(x, self.shape + np.shape(x)[len(np.shape(x)) - 1:])[index]]

        geo = self.geometry
        phi, th, ps = (f(a) for a in self.euler_frd)
        R = np.broadcast_to(self.R_W_B, self.shape + (3, 3))[index]
        reasons = self._flat_reasons()[int(np.ravel_multi_index(index, self.shape)) if self.shape else 0]
        ac = self.aircraft
        u = np.broadcast_to(self.u, self.shape + (3,))[index]
        return jsonable({
            "aircraft": ac.name,
            "tether_length_m": f(geo.L), "colatitude_deg": math.degrees(f(geo.theta)),
            "radius_m": f(geo.r), "height_m": f(geo.z0), "speed_mps": f(self.v0), "tension_N": f(self.F_ext),
            "direction": "counter-clockwise" if f(self.direction) > 0 else "clockwise",
            "rho_kgm3": f(self.rho), "g_mps2": f(self.g),
            "eta": f(self.eta), "kappa": f(self.kappa), "omega_cir_radps": f(self.omega_cir), "q_Pa": f(self.q),
            "A_h_N": f(self.A_h), "A_z_N": f(self.A_z), "A_h_in_N": f(self.A_h_in), "f_par_N": f(self.f_par),
            "f_perp_N": f(self.f_perp),
            "bank_deg": math.degrees(f(self.mu)),
            "euler_frd_deg": {"phi": math.degrees(phi), "theta": math.degrees(th), "psi": math.degrees(ps)},
            "regime": bank.REGIME_NAMES[int(np.broadcast_to(self.regime, self.shape)[index])],
            "zero_bank_tension_N": f(self.zero_bank_tension),
            "zero_bank_eta": f(bank.zero_bank_eta(self.kappa, geo.theta)),
            "alpha_deg": math.degrees(f(self.alpha)), "thrust_N": f(self.T),
            "alpha_cardano_deg": math.degrees(f(self.alpha_cardano)), "thrust_cardano_N": f(self.T_cardano),
            "C_L": f(self.C_L), "C_D": f(self.C_D), "lift_N": f(self.lift), "drag_N": f(self.drag),
            "omega_B_flu": vec(self.omega_B),
            "omega_FRD": [float(x) for x in flu_to_frd(np.broadcast_to(self.omega_B, self.shape + (3,))[index])],
            "R_W_B": [[float(x) for x in row] for row in R],
            "C_l": f(self.C_B[..., 0]), "C_m": f(self.C_B[..., 1]), "C_n": f(self.C_B[..., 2]),
            "C_m_frd": f(self.C_FRD[..., 1]), "C_n_frd": f(self.C_FRD[..., 2]),
            "deflections_rad": {"aileron": float(u[0]), "elevator": float(u[1]), "rudder": float(u[2])},
            "deflections_saturated": [bool(x) for x in np.broadcast_to(self.u_saturated, self.shape + (3,))[index]],
            "specific_force_B": vec(self.specific_force_B),
            "lateral_specific_force_mps2": f(self.lateral_specific_force),
            "ball_deg": math.degrees(f(self.ball_angle)),
            "branches": self.branches_list(index),
            "pick_rule": self.balance.pick_rule,
            "feasible": bool(np.broadcast_to(self.feasible, self.shape)[index]),
            "reasons": list(reasons),
            "reason_text": [REASONS[c] for c in reasons],
        })

    def table(self):
        """One row per circle of a batch (pandas DataFrame) with the scalar outputs."""
        import pandas as pd

        S = self.shape
        b = lambda x: np.broadcast_to(x, S).reshape(-1)  # noqa: E731
        geo = self.geometry
        cols = {
            "tether_length_m": b(geo.L), "colatitude_deg": np.degrees(b(geo.theta)), "radius_m": b(geo.r),
            "height_m": b(geo.z0), "speed_mps": b(self.v0), "tension_N": b(self.F_ext),
            "eta": b(self.eta), "kappa": b(self.kappa), "A_h_N": b(self.A_h), "A_z_N": b(self.A_z),
            "f_perp_N": b(self.f_perp), "bank_deg": np.degrees(b(self.mu)), "phi_deg": np.degrees(b(self.euler_frd[0])),
            "theta_deg": np.degrees(b(self.euler_frd[1])), "alpha_deg": np.degrees(b(self.alpha)),
            "thrust_N": b(self.T), "drag_N": b(self.drag), "lift_N": b(self.lift),
            "alpha_cardano_deg": np.degrees(b(self.alpha_cardano)), "thrust_cardano_N": b(self.T_cardano),
            "zero_bank_tension_N": b(self.zero_bank_tension),
            "regime": [bank.REGIME_NAMES[int(x)] for x in b(self.regime)],
            "C_l": b(self.C_B[..., 0]), "C_m": b(self.C_B[..., 1]), "C_n": b(self.C_B[..., 2]),
            "delta_a_rad": b(self.u[..., 0]), "delta_e_rad": b(self.u[..., 1]), "delta_r_rad": b(self.u[..., 2]),
            "lateral_specific_force_mps2": b(self.lateral_specific_force),
            "feasible": b(self.feasible),
        }
        cols["reasons"] = [";".join(x) for x in self._flat_reasons()]
        return pd.DataFrame(cols)


def _lift_direction(aircraft: Aircraft, kin: dict, g):
    """Eqs. (14)-(17) by the general pieces: ``F_req``, its split on ``e_a``, and ``n_curve``."""
    from .inverse import decompose_required_force, lift_direction_W, required_force_W

    F_req = required_force_W(aircraft.mass_kg, kin["a_W"], np.asarray(g, dtype=float), kin["f_ext_W"])
    f_par, F_perp, f_perp = decompose_required_force(F_req, kin["e_a_W"])
    tol = 1e-12 * (np.linalg.norm(F_req, axis=-1) + aircraft.mass_kg * np.abs(g))
    n_curve, _, _ = lift_direction_W(F_perp, f_perp, kin["e_a_W"], tol)
    return n_curve, dict(F_req_W=F_req, f_par=f_par, f_perp=f_perp)


def _check_inputs(v0, F_ext, rho, g, geometry):
    for name, x in (("speed v0", v0), ("tension F_ext", F_ext), ("rho", rho), ("g", g)):
        if not np.all(np.isfinite(x)):
            raise ParallelInputError(f"{name} must be finite")
    for name, x, unit in (("speed v0", v0, "m/s"), ("air density rho", rho, "kg/m^3"), ("gravity g", g, "m/s^2")):
        if np.any(x <= 0):
            (bad,) = bank._first_bad(np.asarray(x <= 0), x)
            raise ParallelInputError(f"{name} must be > 0, got {bad:g} {unit}")
    if np.any(geometry.r <= 0):
        Lb, = bank._first_bad(np.asarray(geometry.r <= 0), geometry.L)
        raise GeometryError(f"the circle has radius 0 (colatitude 0, height = L = {Lb:g} m): "
                            "it is a point, no speed v0 > 0 can be held on it")


def _cardano(polar, f_perp, Q):
    """Eqs. (38)-(39) beside the exact root, for the small-angle polar it assumes (NaN otherwise)."""
    from .balance import cardano_alpha_thrust

    if isinstance(polar, LinearParabolicPolar) and polar.CL0 == 0.0 and polar.CD0 + polar.CL_alpha > 0:
        return cardano_alpha_thrust(f_perp, Q, polar.CL_alpha, polar.CD0, polar.k_alpha)
    nan = np.full(np.shape(f_perp), np.nan)
    return nan, nan


def solve_parallel(aircraft, L, v0, F_ext, *, colatitude=None, radius=None, height=None, clockwise=False,
                   rho=1.225, g=9.80665, allow_push: bool = False, branches: str = "all", alpha_prev=None,
                   max_iter: int = 50, u_tol: float = 1e-12, prefer_valid: bool = True) -> ParallelSolution:
    """The steady circle of Sec. IV for an aircraft (an :class:`~ifd.aircraft.Aircraft` or a name).

    ``L`` tether length [m]; the circle by ``colatitude`` [rad], ``radius`` or ``height`` [m] (any one;
    two that disagree raise :class:`~ifd.bank.GeometryError`); ``v0 > 0`` speed [m/s]; ``F_ext``
    tension [N] (> 0 pulls to the centre; < 0 is a verdict ``slack_tether`` unless ``allow_push``).
    All numeric arguments broadcast. ``branches``: ``"all"`` lists every root of eq. (37) (the balance
    solver's full search), ``"physical"`` uses its fast path (only the physical root listed).
    ``prefer_valid=False`` with ``alpha_prev`` follows a chosen branch outside the polar's validity range
    (e.g. the post-stall branch of a 360-degree polar; still flagged ``alpha_beyond_validity``).
    """
    ac = aircraft if isinstance(aircraft, Aircraft) else load_aircraft(aircraft)
    from . import moments
    from .balance import solve_balance
    from .inverse import attitude_from_flow, required_moment_coefficients_B

    geo = circle_geometry(L, colatitude=colatitude, radius=radius, height=height)
    v0, F_ext, rho, g = (np.asarray(x, dtype=float) for x in (v0, F_ext, rho, g))
    direction = np.where(np.asarray(clockwise, dtype=bool), -1.0, 1.0)
    shape = np.broadcast_shapes(geo.L.shape, v0.shape, F_ext.shape, rho.shape, g.shape, direction.shape)
    B = lambda x: np.broadcast_to(x, shape).astype(float)  # noqa: E731
    geo = CircleGeometry(L=B(geo.L), theta=B(geo.theta), r=B(geo.r), z0=B(geo.z0))
    v0, F_ext, rho, g, direction = B(v0), B(F_ext), B(rho), B(g), B(direction)
    _check_inputs(v0, F_ext, rho, g, geo)
    m = ac.mass_kg

    # Sec. IV closed forms (eqs. 33, 40, 41, 43)
    eta, kappa = bank.eta_kappa(m, g, geo.L, v0, F_ext)
    A_h, A_z, A_h_in = bank.required_force_components(m, g, geo.L, geo.r, geo.z0, v0, F_ext)
    mu = bank.bank_from_demand(A_h_in, A_z)
    regime = bank.regime(eta, kappa, geo.theta)
    F0 = bank.zero_bank_tension(m, v0, geo.L, geo.r)
    omega_cir = v0 / geo.r

    # Steps 0-3 by the general pieces at phase 0 (eqs. 30-36)
    kin = circle_kinematics(geo, v0, F_ext, 0.0, direction)
    n_curve, req = _lift_direction(ac, kin, g)
    q = 0.5 * rho * v0 * v0  # eq. 6, constant on the circle
    Q = q * ac.S_m2
    f_par, f_perp = req["f_par"], req["f_perp"]

    # Steps 5-9: balance (eq. 37), attitude, moments (eq. 26), allocation (eq. 28)
    d = ac.derivatives
    uses_controls = (d.CL_de != 0.0) or (d.CD_de != 0.0)
    u = np.zeros(shape + (3,))
    dCL = np.zeros(shape)
    dCD = np.zeros(shape)
    D_omega = moments.damping_matrix_B(d, rho, v0, ac.S_m2, ac.b_m, ac.c_m)
    B_eff = moments.control_effectiveness_B(d)
    omega_W = (direction * omega_cir)[..., None] * _E3
    prev = alpha_prev
    converged = np.ones(shape, dtype=bool)
    it = 0
    for it in range(1, max_iter + 1):
        bal = solve_balance(f_par, f_perp, Q, ac.polar, dC_L=dCL, dC_D=dCD, alpha_prev=prev, branches=branches,
                            prefer_valid=prefer_valid)
        alpha = np.where(np.isfinite(bal.alpha), bal.alpha, 0.0)
        R = attitude_from_flow(kin["e_a_W"], n_curve, alpha)
        omega_B = np.einsum("...ji,...j->...i", R, omega_W)
        C_req = required_moment_coefficients_B(ac.I_B, omega_B, np.zeros(shape + (3,)), None, None, D_omega,
                                               q, ac.S_m2, ac.b_m, ac.c_m)
        C_pas = moments.passive_coefficients_B(d, alpha, np.zeros(shape))
        alloc = moments.allocate_controls(C_req, C_pas, B_eff, ac.deflection_max_rad)
        du = np.abs(alloc.u - u).max(axis=-1)
        u = alloc.u
        converged = du <= u_tol
        if not uses_controls:
            converged = np.ones(shape, dtype=bool)
            break
        if converged.all():
            break
        dCL, dCD = moments.force_coefficient_increments(d, u)
        prev = alpha
    T = bal.T
    C_L = ac.polar.CL(alpha) + dCL
    C_D = ac.polar.CD(alpha) + dCD
    alpha_c, T_c = _cardano(ac.polar, f_perp, Q)

    # Appendix B: specific force (constant in B: R(psi) = Rz(+-psi) R(0) and a_W - g_W co-rotates)
    from .dynamics import gravity_W

    f_meas_W = kin["a_W"] - gravity_W(g)
    f_meas_B = np.einsum("...ji,...j->...i", R, f_meas_W)

    has = bal.n_branches > 0
    flags = {
        "tether_pushes_over": A_z <= 0,
        "slack_tether": (F_ext < 0) & (not allow_push),
        "no_attitude": ~has,
        "negative_thrust": has & ~(bal.T > 0),
        "alpha_beyond_validity": has & ~ac.polar.in_validity(alpha),
        "thrust_above_max": bal.T > ac.T_max_N,
        "aileron_saturated": alloc.saturated[..., 0],
        "elevator_saturated": alloc.saturated[..., 1],
        "rudder_saturated": alloc.saturated[..., 2],
        "controls_not_converged": ~converged,
    }
    flags = {k: np.broadcast_to(v, shape) for k, v in flags.items()}
    feasible = ~np.logical_or.reduce(list(flags.values()))
    return ParallelSolution(
        aircraft=ac, geometry=geo, v0=v0, F_ext=F_ext, rho=rho, g=g, direction=direction, allow_push=allow_push,
        eta=eta, kappa=kappa, omega_cir=omega_cir, q=q, A_h=A_h, A_z=A_z, A_h_in=A_h_in, f_par=f_par,
        f_perp=f_perp, mu=mu, regime=regime, zero_bank_tension=F0, alpha=np.where(has, alpha, np.nan), T=T,
        balance=bal, alpha_cardano=alpha_c, T_cardano=T_c, C_L=C_L, C_D=C_D, R_W_B=R, omega_W=omega_W,
        omega_B=omega_B, euler_frd=euler321_from_flu(R), D_omega_B=D_omega, C_B=C_req, C_FRD=flu_to_frd(C_req),
        u=u, u_unclipped=alloc.u_unclipped, u_saturated=alloc.saturated, specific_force_B=f_meas_B,
        flags=flags, feasible=feasible, iterations=it,
    )
