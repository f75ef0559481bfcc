"""Tethered flight on a spherical parallel: the solution of Franchi & Gabellieri Sec. IV, with verdicts.

The aircraft flies the parallel of colatitude ``theta`` on the sphere of radius ``L`` (the tether)
at constant speed ``v0``, pulled towards the centre by the tension ``F_ext`` (no wind). The closed
forms that need no aircraft live in :mod:`ifd.tether.closed_forms`; this module builds the full steady-circle
solution from the GENERAL pieces of Sec. III (docs/architecture.md: the tethered case calls them):

* kinematics of eq. 30, eq. 31, eq. 32 and the tether force ``f_ext = -F_ext e_r`` (Sec. IV), at any phase;
* ``F_req`` by eq. 14 (:func:`ifd.inverse.flow_frame.required_force_W`), its split (eq. 15) and the lift direction
  (eq. 16, eq. 17) (:func:`ifd.inverse.flow_frame.flow_from_force`), which reproduce eq. 33 to eq. 36 of Franchi & Gabellieri
  (:func:`ifd.tether.closed_forms.circle_lift_direction`) -- ``f_par = 0``, ``f_perp = sqrt(A_h^2 + A_z^2)``;
* ``(T, alpha)`` of eq. 37 from the all-branch balance solver (:func:`ifd.balance.all_roots.solve_balance`),
  with the Cardano value of eq. 38 and eq. 39 beside it (:func:`ifd.balance.small_angle.cardano_alpha_thrust`);
* through the shared Steps 5-9 (:func:`ifd.inverse.core.steps_5_to_9`): the attitude (eq. 18, eq. 19),
  ``omega_W = +-omega_cir e3`` and ``omega_B = R^T omega_W`` (Sec. IV, constant in B since R rotates
  uniformly about e3), the required moment coefficients (eq. 25, eq. 26) with ``omega_dot = 0`` (the
  gyroscopic term and the damping ``D_omega``) and the deflections (eq. 28);
* Appendix B: the specific force ``f_meas_B = R^T (a_W - g_W)`` and its lateral ("ball") part.

Direction of travel: ``clockwise=False`` is Franchi & Gabellieri's (``psi`` increasing, counter-clockwise seen
from above, a left turn): ``e_a = e_t``, ``omega_W = +omega_cir e3``, an inward bank is a negative
JSBSim roll ``phi``. ``clockwise=True`` flies ``psi`` decreasing: ``e_a = -e_t``, ``omega_W =
-omega_cir e3``, ``s = n_curve x e_a`` changes sign, an inward bank is a positive ``phi``. The
wind-axis bank ``mu`` (eq. 40, eq. 41, positive inward) and ``A_h, A_z, f_perp, T, alpha`` are the same
for both directions. The phase ``psi`` is always the azimuth of the position (eq. 30).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ifd.aircraft.dynamics import gravity_W_of_magnitudes
from ifd.aircraft.parameters import Aircraft, load_aircraft
from ifd.aircraft.polar import LinearParabolicPolar
from ifd.balance.all_roots import PICK_RULE, BalanceSolution
from ifd.balance.one_sample import cubic_root_one
from ifd.balance.small_angle import cardano_alpha_thrust
from ifd.inverse.core import INFEASIBLE as IFD_INFEASIBLE
from ifd.inverse.core import MAX_ITER, U_TOL, Omega, OneSample, aerodynamic_flags, feasible_from, steps_5_to_9
from ifd.inverse.core import REASONS as IFD_REASONS
from ifd.inverse.flow_frame import FlowState, attitude_from_flow, flow_from_force, required_force_W
from ifd.io.jsonsafe import jsonable
from ifd.numerics.frames import FRDViews, flu_to_frd
from ifd.tether import closed_forms
from ifd.tether.circle_parts import CircleControls, CircleDemand, CircleTrim, CircleVerdict, flat_names, parts_of
from ifd.tether.closed_forms import (CircleGeometry, GeometryError, ParallelInputError, circle_geometry,
                                     circle_kinematics)
from ifd.tether.one_circle import solve_one

#: Reason codes a solution can carry (machine-readable); all of them make it infeasible. The
#: aerodynamic ones are the general IFD's (:data:`ifd.inverse.invert.REASONS`); two belong to the tether.
REASONS = {
    "tether_pushes_over": "A_z <= 0: the tether's vertical pull exceeds the weight, the required force points down",
    "slack_tether": "F_ext < 0: a tether cannot push (pass allow_push=True for a pushing external force)",
    **{k: v for k, v in IFD_REASONS.items() if k in IFD_INFEASIBLE and k != "zero_airspeed"},
}

_E3 = np.array([0.0, 0.0, 1.0])


@flat_names
@dataclass(frozen=True, eq=False)
class ParallelSolution(FRDViews):
    """The steady tethered circle (Sec. IV) in four parts (:mod:`ifd.tether.circle_parts`): what the circle
    demands, the trim that meets it, the controls, the verdict. Arrays have the broadcast shape of the inputs;
    every field of a part also reads by its own name (``sol.alpha`` is ``sol.trim.alpha``).

    Attitude-related vectors are given at phase ``psi = 0``; :meth:`state_at` gives the state at any
    phase. Angles in rad, forces in N, SI throughout.
    """

    aircraft: Aircraft = field(repr=False)
    demand: CircleDemand
    trim: CircleTrim
    controls: CircleControls
    verdict: CircleVerdict

    @classmethod
    def of(cls, aircraft: Aircraft, **flat) -> "ParallelSolution":
        """The solution of the flat fields of its parts (:func:`ifd.tether.circle_parts.parts_of`)."""
        return cls(aircraft=aircraft, **parts_of(flat))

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

    @property
    def reason_text(self) -> list:
        """The reasons in words (:data:`REASONS`), shaped as :attr:`reasons`: a list for a single circle, nested
        lists for a batch."""
        def words(r):
            return [REASONS[c] for c in r] if not r or isinstance(r[0], str) else [words(x) for x in r]
        return words(self.reasons)

    @property
    def regime_name(self):
        """The regime of eq. 42 by name (:func:`ifd.tether.closed_forms.regime_name`)."""
        return closed_forms.regime_name(self.regime)

    # --- the state along the circle --------------------------------------------------------------
    def state_at(self, psi) -> dict:
        """State at phase ``psi`` (azimuth of the position, rad; broadcasts with the solution's shape).

        Returns ``dict(p_W, v_W, a_W, R_W_B, omega_B, f_ext_W, e_r_W)`` -- the input of the forward model
        (with ``T = self.T`` and ``u = self.u``) and of the JSBSim state transfer.
        """
        psi = np.asarray(psi, dtype=float)
        kin = circle_kinematics(self.geometry, self.v0, self.F_ext, psi, self.direction)
        flow = _circle_flow(self.aircraft, kin, self.v0, self.rho, self.g)
        shape = kin["p_W"].shape[:-1]
        R = attitude_from_flow(kin["e_a_W"], flow.n_curve_W, np.broadcast_to(self.alpha, shape))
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

    def to_summary(self, index=()) -> dict:
        """JSON-ready summary of one circle (``index`` into a batch; ``()`` for a single circle)."""
        if not isinstance(index, tuple):
            index = (index,)
        if len(index) != len(self.shape):
            raise ValueError(f"to_summary needs an index of length {len(self.shape)} for a batch of shape {self.shape}")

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
            "regime": closed_forms.REGIME_NAMES[int(np.broadcast_to(self.regime, self.shape)[index])],
            "zero_bank_tension_N": f(self.zero_bank_tension),
            "zero_bank_eta": f(closed_forms.zero_bank_eta(self.kappa, geo.theta)),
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


def _circle_flow(aircraft: Aircraft, kin: dict, v0, rho, g) -> FlowState:
    """Steps 0-3 on the circle by the general pieces (Sec. IV): the flow ``e_a`` of the kinematics,
    ``q = rho v0^2/2`` (eq. 6, constant on the circle), ``F_req`` (eq. 14), its split and ``n_curve``."""
    g = np.asarray(g, dtype=float)  # one magnitude per circle: a batch of three is not a vector
    F_req = required_force_W(aircraft.mass_kg, kin["a_W"], gravity_W_of_magnitudes(g), kin["f_ext_W"])
    q = 0.5 * rho * v0 * v0
    return flow_from_force(kin["v_W"], kin["e_a_W"], np.broadcast_to(v0, np.shape(q)), q, F_req,
                           np.linalg.norm(F_req, axis=-1) + aircraft.mass_kg * np.abs(g))


def _broadcast_inputs(geo: CircleGeometry, v0, F_ext, rho, g, clockwise):
    """The circle's arguments broadcast to one shape as float arrays, validated (:func:`_check_inputs`);
    ``direction`` is +1 counter-clockwise, -1 clockwise."""
    v0, F_ext, rho, g = (np.asarray(x, dtype=float) for x in (v0, F_ext, rho, g))
    direction = np.where(np.asarray(clockwise, dtype=bool), -1.0, 1.0)
    shape = np.broadcast_shapes(geo.L.shape, v0.shape, F_ext.shape, rho.shape, g.shape, direction.shape)
    B = lambda x: np.broadcast_to(x, shape).astype(float)  # noqa: E731
    geo = CircleGeometry(L=B(geo.L), theta=B(geo.theta), r=B(geo.r), z0=B(geo.z0))
    v0, F_ext, rho, g, direction = B(v0), B(F_ext), B(rho), B(g), B(direction)
    _check_inputs(v0, F_ext, rho, g, geo)
    return geo, v0, F_ext, rho, g, direction


def _circle_omega_rule(omega_W):
    """Step 7 on the circle (Sec. IV): ``omega_B = R^T omega_W`` with ``omega_W = +-omega_cir e3`` constant,
    so ``omega_dot = 0`` (an :data:`ifd.inverse.core.OmegaRule`)."""
    def rule(alpha, R, C_L, C_D, dCL, dCD) -> Omega:
        return Omega(np.einsum("...ji,...j->...i", R, omega_W), np.zeros(np.shape(R)[:-1]),
                     "closed form: omega_W = +-omega_cir e3, omega_dot = 0 (Sec. IV)")

    return rule


def _check_inputs(v0, F_ext, rho, g, geometry):
    for name, x in (("speed v0", v0), ("tension F_ext", F_ext), ("rho", rho), ("g", g)):
        if not np.all(np.isfinite(x)):
            raise ParallelInputError(f"{name} must be finite")
    for name, x, unit in (("speed v0", v0, "m/s"), ("air density rho", rho, "kg/m^3"), ("gravity g", g, "m/s^2")):
        if np.any(x <= 0):
            (bad,) = closed_forms._first_bad(np.asarray(x <= 0), x)
            raise ParallelInputError(f"{name} must be > 0, got {bad:g} {unit}")
    if np.any(geometry.r <= 0):
        Lb, = closed_forms._first_bad(np.asarray(geometry.r <= 0), geometry.L)
        raise GeometryError(f"the circle has radius 0 (colatitude 0, height = L = {Lb:g} m): "
                            "it is a point, no speed v0 > 0 can be held on it")


def _cardano(polar, f_perp, Q):
    """Eq. 38 and eq. 39 beside the exact root, for the small-angle polar it assumes (NaN otherwise)."""
    if isinstance(polar, LinearParabolicPolar) and polar.CL0 == 0.0 and polar.CD0 + polar.CL_alpha > 0:
        return cardano_alpha_thrust(f_perp, Q, polar.CL_alpha, polar.CD0, polar.k_alpha)
    nan = np.full(np.shape(f_perp), np.nan)
    return nan, nan


def solve_parallel(aircraft, L, v0, F_ext, *, colatitude=None, radius=None, height=None, clockwise=False,
                   rho=1.225, g=9.80665, allow_push: bool = False, branches: str = "all", alpha_prev=None,
                   max_iter: int = MAX_ITER, u_tol: float = U_TOL, prefer_valid: bool = True) -> ParallelSolution:
    """The steady tethered circle of Sec. IV, solved by the shared Steps 5-9 with its closed-form omega.

    All numeric arguments broadcast against each other; the solution's arrays have the broadcast shape
    ``(...)`` (vectors ``(..., 3)``, matrices ``(..., 3, 3)``), attitude quantities at phase ``psi = 0``.

    Parameters
    ----------
    aircraft : Aircraft or str
        The airframe, or a name/path for :func:`ifd.aircraft.parameters.load_aircraft`.
    L : array_like, shape (...)
        Tether length, the sphere's radius [m].
    v0 : array_like, shape (...)
        Speed along the circle [m/s], > 0.
    F_ext : array_like, shape (...)
        Tether tension [N]; > 0 pulls towards the centre, < 0 is the verdict ``slack_tether`` unless
        ``allow_push``.
    colatitude, radius, height : array_like, shape (...), optional
        The circle by any one of: colatitude [rad] from the vertical, radius ``r`` [m], height ``z0`` [m];
        two that disagree raise :class:`~ifd.tether.closed_forms.GeometryError`.
    clockwise : bool or array_like of bool
        ``False`` (Franchi & Gabellieri): counter-clockwise seen from above, ``psi`` increasing.
    rho, g : array_like, shape (...)
        Air density [kg/m^3] and gravity [m/s^2] (along ``-e3`` of W, NWU).
    allow_push : bool
        Let a negative ``F_ext`` push (no ``slack_tether`` verdict).
    branches : {"all", "physical"}
        ``"all"`` lists every root of eq. 37 (the balance solver's full search), ``"physical"`` uses its
        fast path (only the physical root listed).
    alpha_prev, prefer_valid : array_like, shape (...), optional; bool
        Branch to follow [rad]; with ``prefer_valid=False`` also outside the polar's validity range (e.g.
        the post-stall branch of a 360-degree polar; still flagged ``alpha_beyond_validity``).
    max_iter, u_tol : int, float
        Steps 5-9 iteration limit and deflection tolerance [rad] (:func:`ifd.inverse.core.steps_5_to_9`).

    Returns
    -------
    ParallelSolution
        SI throughout, angles in rad; the infeasible edge cases follow :mod:`ifd.inverse.core`.
    """
    ac = aircraft if isinstance(aircraft, Aircraft) else load_aircraft(aircraft)
    if prefer_valid and branches in ("all", "physical"):  # one circle given by floats: the float path if it settles it
        one = solve_one(ac, L, v0, F_ext, colatitude, radius, height, clockwise, rho, g, allow_push, alpha_prev,
                        all_roots=branches == "all")
        if one is not None:
            return _solution_from_one(ac, one, allow_push)
    geo = circle_geometry(L, colatitude=colatitude, radius=radius, height=height)
    return _solve_arrays(ac, *_broadcast_inputs(geo, v0, F_ext, rho, g, clockwise), allow_push, branches, alpha_prev,
                         max_iter, u_tol, prefer_valid)


def _solve_arrays(ac: Aircraft, geo, v0, F_ext, rho, g, direction, allow_push, branches, alpha_prev, max_iter, u_tol,
                  prefer_valid) -> ParallelSolution:
    """:func:`solve_parallel` on arrays (any shape), the inputs broadcast and checked (:func:`_broadcast_inputs`)."""
    shape = v0.shape
    m = ac.mass_kg

    # Sec. IV closed forms (eq. 33, eq. 40, eq. 41, eq. 43)
    eta, kappa = closed_forms.eta_kappa(m, g, geo.L, v0, F_ext)
    A_h, A_z, A_h_in = closed_forms.required_force_components(m, g, geo.L, geo.r, geo.z0, v0, F_ext)
    omega_cir = v0 / geo.r

    # Steps 0-3 by the general pieces at phase 0 (eq. 30 to eq. 36 of Franchi & Gabellieri); Steps 5-9 by the shared core with the
    # circle's closed-form angular velocity omega_W = +-omega_cir e3 and omega_dot = 0 (Sec. IV)
    kin = circle_kinematics(geo, v0, F_ext, 0.0, direction)
    flow = _circle_flow(ac, kin, v0, rho, g)
    omega_W = (direction * omega_cir)[..., None] * _E3
    res = steps_5_to_9(ac, flow, rho, _circle_omega_rule(omega_W), alpha_prev=alpha_prev, branches=branches,
                       prefer_valid=prefer_valid, max_iter=max_iter, u_tol=u_tol)
    bal = res.balance
    alpha_c, T_c = _cardano(ac.polar, flow.f_perp, flow.q * ac.S_m2)

    # Appendix B: specific force (constant in B: R(psi) = Rz(+-psi) R(0) and a_W - g_W co-rotates)
    f_meas_B = np.einsum("...ji,...j->...i", res.R_W_B, kin["a_W"] - gravity_W_of_magnitudes(g))

    flags = {"tether_pushes_over": A_z <= 0, "slack_tether": (F_ext < 0) & (not allow_push),
             **aerodynamic_flags(ac, res)}
    flags = {k: np.broadcast_to(v, shape) for k, v in flags.items()}
    alloc = res.allocation
    return ParallelSolution.of(
        aircraft=ac, geometry=geo, v0=v0, F_ext=F_ext, rho=rho, g=g, direction=direction, allow_push=allow_push,
        eta=eta, kappa=kappa, omega_cir=omega_cir, q=flow.q, A_h=A_h, A_z=A_z, A_h_in=A_h_in, f_par=flow.f_par,
        f_perp=flow.f_perp, mu=closed_forms.bank_from_demand(A_h_in, A_z),
        regime=closed_forms.regime(eta, kappa, geo.theta),
        zero_bank_tension=closed_forms.zero_bank_tension(m, v0, geo.L, geo.r),
        alpha=np.where(bal.n_branches > 0, res.alpha, np.nan), T=res.T, balance=bal, alpha_cardano=alpha_c,
        T_cardano=T_c, C_L=res.C_L, C_D=res.C_D, R_W_B=res.R_W_B, omega_W=omega_W, omega_B=res.omega.omega_B,
        D_omega_B=res.D_omega_B, C_B=res.C_B, u=alloc.u, u_unclipped=alloc.u_unclipped, u_saturated=alloc.saturated,
        specific_force_B=f_meas_B, flags=flags, feasible=feasible_from(flags, REASONS), iterations=res.iterations,
    )


def _one_balance(one: OneSample) -> BalanceSolution:
    """The balance of the float path (0-d arrays and root lists, as the array path gives for one circle): every
    root when it listed them (:func:`ifd.balance.one_sample.all_roots_one`), else the one root it proved."""
    A = np.asarray
    if one.roots is None:
        return BalanceSolution(alpha=A(one.alpha), T=A(one.T), branch=A(0), n_branches=A(1),
                               alphas=np.array([one.alpha]), thrusts=np.array([one.T]),
                               positive_thrust=np.array([True]), in_validity=np.array([one.valid]),
                               tangent=np.array([False]), converged=A(True), valid=A(one.valid),
                               all_branches=A(False), pick_rule=PICK_RULE)
    r = one.roots
    lists = ("alphas", "thrusts", "positive_thrust", "in_validity", "tangent")
    return BalanceSolution(**{k: A(v) for k, v in r.items() if k not in lists},
                           **{k: np.array(r[k]) for k in lists}, pick_rule=PICK_RULE)


def _solution_from_one(ac: Aircraft, d: dict, allow_push: bool) -> ParallelSolution:
    """The :class:`ParallelSolution` of :func:`ifd.tether.one_circle.solve_one`'s floats (0-d arrays, as the array
    path gives for one circle)."""
    one = d["one"]
    A = np.asarray
    R = A(one.R_W_B)
    f_meas_B = R.T @ A((d["a_W"][0], d["a_W"][1], d["a_W"][2] + d["g"]))
    bal = _one_balance(one)
    pol, Q = ac.polar, d["q"] * ac.S_m2
    alpha_c = T_c = math.nan
    if pol.CL0 == 0.0 and pol.CD0 + pol.CL_alpha > 0:  # eq. 38, eq. 39 (_cardano)
        k = pol.k_alpha
        alpha_c = (cubic_root_one((pol.CD0 + pol.CL_alpha) / k, d["f_perp"] / (Q * k)) if k > 0
                   else d["f_perp"] / (Q * (pol.CD0 + pol.CL_alpha)))
        T_c = Q * (pol.CD0 + k * alpha_c * alpha_c) / math.cos(alpha_c)
    flags = {k: A(v) for k, v in d["flags"].items()}
    geo = CircleGeometry(L=A(d["L"]), theta=A(d["theta"]), r=A(d["r"]), z0=A(d["z0"]))
    omega_W = A((0.0, 0.0, d["direction"] * d["omega_cir"]))
    return ParallelSolution.of(
        aircraft=ac, geometry=geo, v0=A(d["v0"]), F_ext=A(d["F_ext"]), rho=A(d["rho"]), g=A(d["g"]),
        direction=A(d["direction"]), allow_push=allow_push, eta=A(d["eta"]), kappa=A(d["kappa"]),
        omega_cir=A(d["omega_cir"]), q=A(d["q"]), A_h=A(d["A_h"]), A_z=A(d["A_z"]), A_h_in=A(d["A_h_in"]),
        f_par=A(d["f_par"]), f_perp=A(d["f_perp"]), mu=A(d["mu"]), regime=A(d["regime"], dtype=np.int8),
        zero_bank_tension=A(d["zero_bank_tension"]), alpha=A(one.alpha), T=A(one.T), balance=bal,
        alpha_cardano=A(alpha_c), T_cardano=A(T_c), C_L=A(one.C_L), C_D=A(one.C_D), R_W_B=R, omega_W=omega_W,
        omega_B=A(one.omega_B), D_omega_B=A(one.D_omega_B), C_B=A(one.C_B), u=A(one.u), u_unclipped=A(one.u_unclipped),
        u_saturated=A(one.saturated), specific_force_B=f_meas_B, flags=flags,
        feasible=A(not any(flags[k] for k in REASONS if k in flags)), iterations=1,
    )
