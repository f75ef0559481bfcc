"""The checks the JSBSim bridge performs (issue 4): every IFD number proven against JSBSim.

1. :func:`trim_residuals` -- the IFD's steady tethered circle (seed 000 Sec. IV) put into JSBSim at N
   phases; JSBSim's six state derivatives as forces (N) and moments (N m), absolute and relative to
   ``m g`` and ``q S b``. Two IFD solutions are transferred: the closed form of Sec. IV
   (:func:`ifd.parallel.solve_parallel`, uniform gravity ``-g e3`` with JSBSim's |g|), and the general
   IFD (:func:`ifd.inverse.invert`, Steps 0-9) with the gravity VECTOR JSBSim uses at the aircraft
   (on the sphere it tilts towards the planet's centre by ``r/R_planet``).
2. :func:`flight_along_parallel` -- K revolutions from the IFD state with constant inputs, the tether
   direction and tension computed inside JSBSim's step, at two time steps.
3. :func:`turn_trim_comparison` -- eta = 0: JSBSim's own turn trim (FGTrim mode 5) beside the IFD
   coordinated turn at the same speed and turn rate and the classical ``tan mu = v^2/(g r)``.
4. :func:`sign_checks` -- sign experiments inside JSBSim.

:func:`run_checks` runs all four and returns the ``ifd check --json`` content.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..aircraft import Aircraft
from ..frames import D
from .bridge import Bridge, jsbsim_version
from .units import FT_M

#: FGTrim's default tolerances (``src/initialization/FGTrimAxis.h``, DEFAULT_TOLERANCE): 1e-3 ft/s^2 on
#: udot/vdot/wdot, 1e-4 rad/s^2 on pdot/qdot/rdot (notes Sec. 5).
TRIM_TOL_ACCEL_FT_S2 = 1e-3
TRIM_TOL_ANGACC_RAD_S2 = 1e-4
_E3 = np.array([0.0, 0.0, 1.0])
#: JSBSim's default Earth rotation rate (``src/models/FGInertial.cpp``), rad/s.
EARTH_ROTATION_RATE = 0.00007292115


@dataclass(frozen=True)
class Circle:
    """A tethered circle as ``ifd parallel`` takes it (any one of colatitude [rad], radius, height [m])."""

    L: float
    v0: float
    F_ext: float | None = None  # None: the zero-bank tension
    colatitude: float | None = None
    radius: float | None = None
    height: float | None = None
    clockwise: bool = False

    def geometry_kwargs(self) -> dict:
        return {k: getattr(self, k) for k in ("colatitude", "radius", "height") if getattr(self, k) is not None}


class NoIFDSolution(ValueError):
    """The IFD has no state to transfer for this circle (one-line reason)."""


def _solve_parallel(ac: Aircraft, circle: Circle, rho: float, g: float):
    from ..parallel import solve_parallel

    F = circle.F_ext
    if F is None:
        F = zero_bank_tension(ac, circle)
    sol = solve_parallel(ac, circle.L, circle.v0, F, clockwise=circle.clockwise, rho=rho, g=g,
                         **circle.geometry_kwargs())
    if not (np.isfinite(sol.T).all() and np.isfinite(sol.alpha).all() and np.isfinite(sol.u).all()):
        raise NoIFDSolution(f"the IFD has no steady circle to check here ({', '.join(sol.reasons) or 'no root'})")
    return sol


def zero_bank_tension(ac: Aircraft, circle: Circle) -> float:
    from ..bank import circle_geometry, zero_bank_tension as zbt

    geo = circle_geometry(circle.L, **circle.geometry_kwargs())
    return float(zbt(ac.mass_kg, circle.v0, geo.L, geo.r))


def _scalar(x):
    return float(np.asarray(x).reshape(-1)[0])


def circle_environment(bridge: Bridge, ac: Aircraft, circle: Circle) -> tuple[float, float]:
    """(rho, |g|) JSBSim uses on the circle (the same at every phase: the circle is a parallel of the
    planet too, since the planet's centre lies below the anchor)."""
    from ..bank import circle_geometry

    geo = circle_geometry(circle.L, **circle.geometry_kwargs())
    p = np.array([_scalar(geo.r), 0.0, _scalar(geo.z0)])
    rho, g_W = bridge.environment(p)
    return rho, float(np.linalg.norm(g_W))


def exact_ifd_state(bridge: Bridge, ac: Aircraft, st: dict, omega_W: np.ndarray, **invert_kw):
    """The general IFD (:func:`ifd.inverse.invert`, Steps 0-9) at one circle state with JSBSim's gravity vector.

    The circle, the tether force and JSBSim's gravity at the aircraft all co-rotate about the anchor's
    vertical (the planet's centre is on that axis), so their rates are ``Omega x (.)`` with
    ``Omega = omega_W``: jerk ``j = Omega x a``, and the gravity's rate enters as an extra external-force
    rate ``m Omega x g_W`` (``F_req = m a - m g - f_ext``, eq. 14). One sample: ``omega_dot = 0`` (steady).
    rho is read at the same point: JSBSim's position is quantised (~7e-8 m in height at R = 1e9 m), which
    changes rho by ~1e-11 relative from one phase to the next. Returns ``(IFDResult, g_W, rho)``.
    """
    from ..inverse import invert

    rho, g_W = bridge.environment(st["p_W"])
    a = st["a_W"]
    f_ext = st["f_ext_W"]
    j = np.cross(omega_W, a)
    f_dot = np.cross(omega_W, f_ext) + ac.mass_kg * np.cross(omega_W, g_W)
    res = invert(ac, np.zeros(1), st["p_W"][None], st["v_W"][None], a[None], j_W=j[None], f_ext_W=f_ext[None],
                 f_ext_dot_W=f_dot[None], rho=rho, g=g_W[None], **invert_kw)
    return res, g_W, rho


def _exact_state_at_phase0(bridge: Bridge, ac: Aircraft, circle: Circle):
    """The circle solved at JSBSim's rho and |g|, and the general IFD state at phase 0 with JSBSim's gravity
    vector: ``(solution, F_ext, omega_W, circle state dict, IFDResult)`` (the start of flights and modes)."""
    rho, g = circle_environment(bridge, ac, circle)
    sol = _solve_parallel(ac, circle, rho, g)
    omega_W = np.asarray(sol.omega_W, dtype=float).reshape(3)
    st = {k: np.asarray(v, dtype=float) for k, v in sol.state_at(0.0).items()}
    ex, _, _ = exact_ifd_state(bridge, ac, st, omega_W)
    return sol, float(sol.F_ext), omega_W, st, ex


def earth_terms_SI(bridge: Bridge, ac: Aircraft, p_W, v_W, R_W_B, omega_B) -> np.ndarray:
    """The rotating-Earth terms JSBSim adds to the six derivatives, as forces and moments (FLU).

    ``FGAccelerations::CalculateUVWdot``: ``-2 Omega x v - Omega x (Omega x r)``; ``CalculatePQRdot`` with
    inertial rates ``omega_i = omega + Omega``: ``I^-1 (omega x I omega - omega_i x I omega_i) + omega_i x Omega``
    (the IFD makes ``I^-1 (tau - omega x I omega)`` vanish). ``Omega`` is the Earth's rate (ECEF z),
    ``r`` the position from the Earth's centre, all in body axes (D is a rotation, so FLU works as well).
    """
    R_W_E = bridge.R_ECEF_W.T
    Om_B = np.asarray(R_W_B).T @ (R_W_E @ np.array([0.0, 0.0, EARTH_ROTATION_RATE]))
    r_B = np.asarray(R_W_B).T @ (R_W_E @ (bridge.ecef_ft(p_W) * FT_M))
    v_B = np.asarray(R_W_B).T @ np.asarray(v_W)
    acc = -2.0 * np.cross(Om_B, v_B) - np.cross(Om_B, np.cross(Om_B, r_B))
    I = ac.I_B
    w = np.asarray(omega_B)
    wi = w + Om_B
    wdot = np.linalg.solve(I, np.cross(w, I @ w) - np.cross(wi, I @ wi)) + np.cross(wi, Om_B)
    return np.concatenate([ac.mass_kg * acc, I @ wdot])


def state_residual(bridge: Bridge, p_W, v_W, R_W_B, omega_B, T, u, F_ext, e_r_W) -> np.ndarray:
    """Transfer one IFD state (SI, FLU/NWU; tension ``F_ext`` towards ``-e_r_W``) and return JSBSim's six
    derivatives as forces and moments, FLU: ``(m v_dot_B, I_B omega_dot_B)`` (zero for an equilibrium).
    Any branch of any solution can be checked with it (e.g. a post-stall branch of a 360-degree polar)."""
    bridge.set_state(p_W, v_W, R_W_B, omega_B, thrust_N=T, u=u, tether_N=F_ext, tether_dir_W=-np.asarray(e_r_W))
    bridge.run_ic()
    return bridge.residual_SI()


def branch_residuals(bridge: Bridge, ac: Aircraft, circle: Circle, n_points: int = 8) -> dict:
    """Every positive-thrust branch of the circle's balance (eq. 37), each put into JSBSim (issue 6).

    Under a 360-degree polar the circle has pre-stall, post-stall and reversed (T < 0) branches (seed 001).
    Each ``T >= 0`` branch is followed with the general IFD (``prefer_valid=False``, ``alpha_prev`` = that
    branch) at ``n_points`` phases with JSBSim's gravity vector and rho, and transferred with the
    deflections eq. 28 requires (beyond the actuator limits where a branch needs more: ``saturated`` says so,
    since JSBSim's command is not clipped here). Residuals are relative to m g and q S b.
    """
    rho, g = circle_environment(bridge, ac, circle)
    sol = _solve_parallel(ac, circle, rho, g)
    d = sol.to_summary()
    F = float(sol.F_ext)
    omega_W = np.asarray(sol.omega_W, dtype=float).reshape(3)
    m_scale = _scalar(sol.q) * ac.S_m2 * ac.b_m
    rows = []
    for br in d["branches"]:
        row = dict(alpha_deg=br["alpha_deg"], thrust_N=br["thrust_N"], positive_thrust=br["positive_thrust"],
                   in_validity=br["in_validity"], picked=br["picked"])
        if br["positive_thrust"]:
            fmax = mmax = 0.0
            sat = False
            for psi in 2 * math.pi * np.arange(n_points) / n_points:
                st = {k: np.asarray(v, dtype=float) for k, v in sol.state_at(psi).items()}
                ex, _, _ = exact_ifd_state(bridge, ac, st, omega_W, alpha_prev=math.radians(br["alpha_deg"]),
                                           prefer_valid=False)
                sat = sat or bool(ex.u_saturated.any())
                r = state_residual(bridge, st["p_W"], st["v_W"], ex.R_W_B[0], ex.omega_B[0], float(ex.T[0]),
                                   ex.u_required[0], F, st["e_r_W"])
                fmax = max(fmax, float(np.linalg.norm(r[:3])) / (ac.mass_kg * g))
                mmax = max(mmax, float(np.linalg.norm(r[3:])) / m_scale)
            row.update(max_force_residual_rel=fmax, max_moment_residual_rel=mmax, saturated=sat,
                       deflections_deg=[math.degrees(x) for x in ex.u_required[0]],
                       alpha_ifd_deg=math.degrees(float(ex.alpha[0])))
        rows.append(row)
    return dict(F_ext_N=F, points=n_points, polar=ac.polar.describe(), branches=rows)


def trim_residuals(bridge: Bridge, ac: Aircraft, circle: Circle, n_points: int = 36) -> dict:
    """Check 1: JSBSim's derivatives at the IFD's circle state at ``n_points`` phases."""
    rho, g = circle_environment(bridge, ac, circle)
    sol = _solve_parallel(ac, circle, rho, g)
    F = float(sol.F_ext)
    T, u = _scalar(sol.T), np.asarray(sol.u, dtype=float).reshape(3)
    omega_W = np.asarray(sol.omega_W, dtype=float).reshape(3)
    psis = 2 * math.pi * np.arange(n_points) / n_points
    q = _scalar(sol.q)
    f_scale = ac.mass_kg * g
    m_scale = q * ac.S_m2 * ac.b_m
    rows, rows_exact, earth_rows = [], [], []
    max_dpsi = 0.0
    for psi in psis:
        st = {k: np.asarray(v, dtype=float) for k, v in sol.state_at(psi).items()}
        r_cf = state_residual(bridge, st["p_W"], st["v_W"], st["R_W_B"], st["omega_B"], T, u, F, st["e_r_W"])
        ex, g_W, _ = exact_ifd_state(bridge, ac, st, omega_W)
        r_ex = state_residual(bridge, st["p_W"], st["v_W"], ex.R_W_B[0], ex.omega_B[0], float(ex.T[0]), ex.u[0], F,
                         st["e_r_W"])
        tilt = math.atan2(math.hypot(g_W[0], g_W[1]), -float(g_W[2]))
        max_dpsi = max(max_dpsi, tilt)
        if bridge.earth:
            et = earth_terms_SI(bridge, ac, st["p_W"], st["v_W"], ex.R_W_B[0], ex.omega_B[0])
            earth_rows.append(dict(phase_deg=math.degrees(psi), force_N=[float(x) for x in et[:3]],
                                   moment_Nm=[float(x) for x in et[3:]],
                                   force_minus_terms_N=[float(x) for x in r_ex[:3] - et[:3]],
                                   moment_minus_terms_Nm=[float(x) for x in r_ex[3:] - et[3:]]))
        for rr, out in ((r_cf, rows), (r_ex, rows_exact)):
            out.append(dict(phase_deg=math.degrees(psi), udot=rr[0] / ac.mass_kg, vdot=rr[1] / ac.mass_kg,
                            wdot=rr[2] / ac.mass_kg, pdot=None, qdot=None, rdot=None,
                            force_N=[float(x) for x in rr[:3]], moment_Nm=[float(x) for x in rr[3:]]))
            wd = np.linalg.solve(ac.I_B, rr[3:])
            out[-1].update(pdot=float(wd[0]), qdot=float(wd[1]), rdot=float(wd[2]))

    def summary(rws):
        F = np.array([r["force_N"] for r in rws])
        M = np.array([r["moment_Nm"] for r in rws])
        Fn, Mn = np.linalg.norm(F, axis=-1).max(), np.linalg.norm(M, axis=-1).max()  # vector norms
        return dict(max_force_residual_N=float(Fn), max_moment_residual_Nm=float(Mn),
                    max_force_residual_rel=float(Fn / f_scale), max_moment_residual_rel=float(Mn / m_scale))

    s_cf, s_ex = summary(rows), summary(rows_exact)
    earth = None
    if earth_rows:
        nmax = lambda key: float(np.linalg.norm([r[key] for r in earth_rows], axis=-1).max())  # noqa: E731
        earth = dict(rows=earth_rows, max_terms_force_rel=nmax("force_N") / f_scale,
                     max_terms_moment_rel=nmax("moment_Nm") / m_scale,
                     max_force_residual_minus_terms_rel=nmax("force_minus_terms_N") / f_scale,
                     max_moment_residual_minus_terms_rel=nmax("moment_minus_terms_Nm") / m_scale,
                     note="JSBSim's rotating WGS84 Earth: Coriolis and centrifugal terms (and the ECEF-rate terms of "
                          "the rotational equation) are what the residual shows; subtracting them leaves rounding")
    sat = [k for k, b in zip(("aileron", "elevator", "rudder"), np.asarray(sol.u_saturated).reshape(3)) if b]
    return dict(
        saturated_controls=sat,
        saturation_note=(f"{', '.join(sat)} clipped at the deflection limit: the moment residual is the moment "
                         "the clipped deflection cannot give (the IFD says so in its verdict)") if sat else "",
        earth_terms=earth,
        circle=sol.to_summary(), rho_kgm3=rho, g_mps2=g, force_scale_N=f_scale, moment_scale_Nm=m_scale,
        gravity_tilt_rad=max_dpsi,
        gravity_tilt_expected_rad=math.atan2(_scalar(sol.geometry.r), bridge.sea_level_radius_ft * FT_M
                                             + bridge.anchor_height_m + _scalar(sol.geometry.z0))
        if not bridge.earth else None,
        residual_axes="FLU body axes; udot..wdot = force residual / m, pdot..rdot = I_B^-1 moment residual",
        closed_form=dict(s_cf, residuals=rows,
                         note="Sec. IV closed form, uniform gravity -|g| e3: misses the tilt of JSBSim's "
                              "gravity towards the planet's centre (~r/R_planet)"),
        exact=dict(s_ex, residuals=rows_exact,
                   note="general IFD (invert, Steps 0-9) with JSBSim's gravity vector at the aircraft"),
        **{k: s_ex[k] for k in ("max_force_residual_rel", "max_moment_residual_rel")},
        residuals=rows_exact,
        limit=("exact figure: floating-point rounding (~1e-14, unit factors are exact); it needs rho and the gravity "
               "vector read at each phase, since JSBSim's position is quantised (one ulp of the ECEF radius, "
               f"{np.spacing(bridge.r_anchor_ecef_ft[0]) * FT_M:.2g} m here) and rho changes by ~1e-4/m. "
               "Closed-form figure: the tilt of JSBSim's gravity towards the planet's centre, r/R_planet"),
    )


# --- check 2: flight along the parallel ---------------------------------------------------------

def _bank_from_state(p_W, v_W, R_W_B):
    """Wind-axis bank ``mu`` (eq. 40 sign: positive inward) of eq. 7's lift direction about the flow."""
    e_a = v_W / np.linalg.norm(v_W)
    n = R_W_B[:, 2]
    e_L = n - (n @ e_a) * e_a
    e_L /= np.linalg.norm(e_L)
    inward = -np.array([p_W[0], p_W[1], 0.0])
    inward /= np.linalg.norm(inward)
    return math.atan2(float(e_L @ inward), float(e_L @ _E3))


#: Planet radius for flights (m). JSBSim integrates the ECEF position in ft: one ulp of the radial
#: coordinate is 1.45e-7 m at R = 1e9 m, and a per-step height change below half of it is lost (at
#: dt = 1/480 s every vertical speed below ~3.5e-5 m/s), which freezes the height error; at 1e8 m the cut
#: is 10x lower. Static checks are not affected (they read rho and g where the state is).
FLIGHT_PLANET_RADIUS_M = 1e8


def flight_along_parallel(bridge: Bridge, ac: Aircraft, circle: Circle, revolutions: float = 3.0,
                          dts=(1 / 120, 1 / 480), samples_per_rev: int = 180, tether: str = "system",
                          modes: bool = True, stiffness_N_m: float = 0.0,
                          planet_radius_m: float | None = FLIGHT_PLANET_RADIUS_M) -> dict:
    """Check 2: fly the IFD's constant inputs in JSBSim, the tether inside JSBSim's step (XML system).

    ``tether="python"`` instead writes the LOCAL-frame direction from Python before every ``run()``: it is
    then used one step late (notes Sec. 4), the comparison that motivates the XML system.
    ``stiffness_N_m > 0``: an elastic tether, tension ``F_ext + k (length - L)`` (the XML system only).
    ``planet_radius_m``: when the bridge flies on a sphere of another radius, the flight runs on its own
    bridge with this radius (see :data:`FLIGHT_PLANET_RADIUS_M`); ``None`` flies on ``bridge`` as it is.
    """
    if tether not in ("system", "python"):
        raise ValueError(f"tether must be 'system' or 'python', got {tether!r}")
    if (planet_radius_m is not None and not bridge.earth and bridge.planet is not None
            and bridge.planet.radius_m != planet_radius_m):
        from .planet import SpherePlanet

        with Bridge(ac, planet=SpherePlanet(planet_radius_m, bridge.planet.g0),
                    anchor_height_m=bridge.anchor_height_m) as own:
            return flight_along_parallel(own, ac, circle, revolutions, dts, samples_per_rev, tether, modes,
                                         stiffness_N_m, None)
    sol, F, omega_W, st, ex = _exact_state_at_phase0(bridge, ac, circle)
    T, u = float(ex.T[0]), ex.u[0]
    r0, z0, v0 = _scalar(sol.geometry.r), _scalar(sol.geometry.z0), _scalar(sol.v0)
    alpha0 = float(ex.alpha[0])
    mu0 = _bank_from_state(st["p_W"], st["v_W"], ex.R_W_B[0])
    period = 2 * math.pi * r0 / v0
    runs = []
    for dt in dts:
        bridge.fdm.set_dt(dt)
        py = tether == "python"
        bridge.set_state(st["p_W"], st["v_W"], ex.R_W_B[0], ex.omega_B[0], thrust_N=T, u=u,
                         tether_N=F if py else 0.0)
        bridge.set_tether_system(not py, T0_N=F, k_N_m=stiffness_N_m, L0_m=circle_L(sol))
        bridge.run_ic()
        res0 = bridge.residual_SI()
        n_steps = int(round(revolutions * period / dt))
        every = max(1, n_steps // int(revolutions * samples_per_rev))
        series = {k: [] for k in ("t_s", "radius_err_m", "height_err_m", "speed_err_ms", "bank_err_deg",
                                  "alpha_err_deg", "beta_deg", "tether_len_err_m")}
        t0 = time.perf_counter()
        for k in range(n_steps + 1):
            if k % every == 0 or k == n_steps:
                s = bridge.read()
                p, v = s.p_W, s.v_W
                series["t_s"].append(k * dt)
                series["radius_err_m"].append(math.hypot(p[0], p[1]) - r0)
                series["height_err_m"].append(p[2] - z0)
                series["speed_err_ms"].append(float(np.linalg.norm(v)) - v0)
                series["bank_err_deg"].append(math.degrees(_bank_from_state(p, v, s.R_W_B) - mu0))
                series["alpha_err_deg"].append(math.degrees(s.alpha - alpha0))
                series["beta_deg"].append(math.degrees(s.beta))
                series["tether_len_err_m"].append(float(np.linalg.norm(p)) - circle_L(sol))
            if k < n_steps:
                if py:
                    bridge.set_tether_direction_from_state()
                bridge.run()
        wall = time.perf_counter() - t0
        bridge.set_tether_system(False)
        mx = {k: float(np.max(np.abs(v))) for k, v in series.items() if k != "t_s"}
        quantum = float(np.spacing(np.linalg.norm(bridge.r_anchor_ecef_ft)) * FT_M)
        runs.append(dict(revolutions=revolutions, dt_s=dt, steps=n_steps, wall_s=wall, force_scale_N=ac.mass_kg * _scalar(sol.g),
                         position_quantum_m=quantum, min_resolved_vertical_speed_ms=0.5 * quantum / dt,
                         quantum_note=("JSBSim integrates the ECEF position in ft: a height change per step below half "
                                       "an ulp of the radius is lost, so vertical speeds below "
                                       f"{0.5 * quantum / dt:.2g} m/s do not move the height (use a smaller planet, "
                                       ">= 1e8 m, for flights)"),
                         initial_residual_SI=[float(x) for x in res0],
                         max_radius_error_m=mx["radius_err_m"], max_height_error_m=mx["height_err_m"],
                         max_speed_error_ms=mx["speed_err_ms"], max_bank_error_deg=mx["bank_err_deg"],
                         max_alpha_error_deg=mx["alpha_err_deg"], max_beta_deg=mx["beta_deg"],
                         max_tether_length_error_m=mx["tether_len_err_m"], series=series))
    bridge.fdm.set_dt(1 / 120)
    m = circle_modes(bridge, ac, circle, stiffness_N_m=stiffness_N_m) if modes else None
    names = {0: "none", 1: "rectangular Euler", 2: "trapezoidal", 3: "Adams-Bashforth 2", 4: "Adams-Bashforth 3",
             5: "Adams-Bashforth 4", 6: "Buss 1", 7: "Buss 2", 8: "local linearization", 9: "Adams-Bashforth 5"}
    integ = {k: names.get(int(bridge.get(f"simulation/integrator/{k}")), "?")
             for k in ("rate/rotational", "rate/translational", "position/rotational", "position/translational")}
    return dict(period_s=period, tether=tether, stiffness_N_m=stiffness_N_m, runs=runs, modes=m, integrators=integ,
                planet_radius_m=None if bridge.earth else bridge.planet.radius_m,
                verdict=_flight_verdict(runs, m, period))


def circle_modes(bridge: Bridge, ac: Aircraft, circle: Circle, rel_step: float = 1e-6,
                 stiffness_N_m: float = 0.0) -> dict:
    """Open-loop modes of the tethered circle with constant inputs, linearised inside JSBSim.

    In the frame turning with the circle (rate ``Omega = omega_W``) the steady circle is an equilibrium
    of ``x = (p_r, v_B, theta, omega_B)``: ``p_r' = -Omega x p_r + R_r v_B``, ``v_B'`` and ``omega_B'`` are
    JSBSim's (udot, vdot, wdot) and (pdot, qdot, rdot), and the attitude error ``R_r = R_0 exp([theta]x)``
    moves with the relative rate ``theta' = omega_B - R_r^T Omega`` (first order; it is zero at the
    equilibrium). The tether pulls towards the anchor from the perturbed position with the tension
    ``F_ext + k (|p| - L)`` (``k = stiffness_N_m``, 0: constant tension).
    Central differences give the 12 x 12 Jacobian; its eigenvalues are the modes. One eigenvalue is zero by
    symmetry (a shift along the circle).
    """
    from ..frames import skew

    sol, F, Om, st, ex = _exact_state_at_phase0(bridge, ac, circle)
    R0, w0, T, u = ex.R_W_B[0], ex.omega_B[0], float(ex.T[0]), ex.u[0]
    L = circle_L(sol)
    p0, vB0 = st["p_W"], R0.T @ st["v_W"]

    def rodrigues(th):
        a = float(np.linalg.norm(th))
        K = skew(th)
        if a < 1e-300:
            return np.eye(3) + K
        return np.eye(3) + math.sin(a) / a * K + (1 - math.cos(a)) / a ** 2 * (K @ K)

    def f(x):
        p, vB, th, w = x[:3], x[3:6], x[6:9], x[9:]
        R = R0 @ rodrigues(th)
        n = np.linalg.norm(p)
        tension = max(0.0, F + stiffness_N_m * (n - L))
        bridge.set_state(p, R @ vB, R, w, thrust_N=T, u=u, tether_N=tension, tether_dir_W=-p / n)
        bridge.run_ic()
        js = bridge.derivatives_raw()
        vdot = D @ js[:3] * FT_M
        wdot = D @ js[3:]
        return np.concatenate([-np.cross(Om, p) + R @ vB, vdot, w - R.T @ Om, wdot])

    x0 = np.concatenate([p0, vB0, np.zeros(3), w0])
    scale = np.concatenate([np.full(3, np.linalg.norm(p0)), np.full(3, np.linalg.norm(vB0)), np.ones(3),
                            np.full(3, max(np.linalg.norm(w0), 1e-3))])
    f0 = f(x0)
    J = np.empty((12, 12))
    for i in range(12):
        h = rel_step * scale[i]
        e = np.zeros(12)
        e[i] = h
        J[:, i] = (f(x0 + e) - f(x0 - e)) / (2 * h)
    lam = np.linalg.eigvals(J)
    lam = lam[np.argsort(-lam.real)]
    nonzero = lam[np.abs(lam) > 1e-6 * np.abs(lam).max()]
    re_max = float(nonzero.real.max()) if nonzero.size else 0.0
    return dict(eigenvalues=[[float(z.real), float(z.imag)] for z in lam], max_real_part=re_max,
                time_to_double_s=(math.log(2) / re_max) if re_max > 0 else None,
                stable=bool(re_max < 0), equilibrium_residual=float(np.abs(f0).max()),
                stiffness_N_m=stiffness_N_m,
                note="zero eigenvalue: the shift along the circle (symmetry)")


def circle_L(sol) -> float:
    return _scalar(sol.geometry.L)


def _flight_verdict(runs: list, modes: dict | None = None, period: float | None = None) -> dict:
    """Integration error shrinks with dt (ratio ~ (dt1/dt2)^order); an open-loop instability does not.
    With the linearised modes, the growth an unstable mode allows over the run is stated beside it."""
    out = _flight_verdict_ratios(runs)
    if modes is not None and out.get("kind") != "forced by the initial residual":
        lam = modes["max_real_part"]
        t_run = max(r["revolutions"] for r in runs) * (period or 0.0)
        out["max_mode_real_part_per_s"] = lam
        out["mode_growth_over_run"] = math.exp(lam * t_run) if lam > 0 else 1.0
        if lam > 0:
            out["reason"] += (f"; the circle is open-loop unstable (largest eigenvalue real part {lam:.3g} 1/s, "
                              f"doubling in {math.log(2) / lam:.3g} s = {math.log(2) / lam / period:.3g} revolutions), "
                              f"which amplifies the integration error by up to {math.exp(lam * t_run):.3g}x over the run")
        else:
            out["reason"] += f"; the circle is open-loop stable (largest eigenvalue real part {lam:.3g} 1/s)"
    return out


def _flight_verdict_ratios(runs: list) -> dict:
    if len(runs) < 2:
        return dict(kind="undetermined", reason="one time step only")
    a, b = runs[0], runs[-1]
    keys = ("max_radius_error_m", "max_height_error_m", "max_speed_error_ms", "max_bank_error_deg",
            "max_alpha_error_deg")
    ratios = {k: (a[k] / b[k] if b[k] > 0 else math.inf) for k in keys}
    dt_ratio = a["dt_s"] / b["dt_s"]
    # growth: error at the end against the error after the first revolution, per revolution
    growth = {}
    for r in (a, b):
        s = np.abs(np.asarray(r["series"]["radius_err_m"]))
        n1 = max(1, len(s) // max(1, int(round(r["revolutions"]))))
        growth[r["dt_s"]] = float(s[-1] / max(s[:n1].max(), 1e-300))
    rmin = min(ratios.values())
    init = max(float(np.abs(r["initial_residual_SI"]).max()) for r in runs)
    if init > 1e-6 * a.get("force_scale_N", 1.0):
        return dict(kind="forced by the initial residual",
                    reason=(f"the IFD state is not a JSBSim equilibrium here (initial residual {init:.3g} N or N m, e.g. "
                            "the rotating Earth's Coriolis and centrifugal terms): the deviation is the response to "
                            f"that forcing; ratio {rmin:.3g} for a {dt_ratio:g}x smaller step"),
                    ratios=ratios, dt_ratio=dt_ratio, radius_error_growth_last_over_first_rev=None)
    if rmin > 0.5 * dt_ratio:
        kind = "integration error"
        reason = (f"every deviation shrinks by >= {rmin:.3g} when dt shrinks by {dt_ratio:g} "
                  f"(first order would give {dt_ratio:g}, second order {dt_ratio ** 2:g})")
    elif rmin < 1.5:
        kind = "open-loop instability"
        reason = (f"the deviations do not shrink with dt (ratio {rmin:.3g} for a {dt_ratio:g}x smaller step): "
                  "the constant-input circle diverges on its own")
    else:
        kind = "mixed"
        reason = f"deviations shrink by {rmin:.3g} for a {dt_ratio:g}x smaller step: partly integration error"
    return dict(kind=kind, reason=reason, ratios=ratios, dt_ratio=dt_ratio,
                observed_order=math.log(rmin) / math.log(dt_ratio) if rmin > 0 and dt_ratio > 1 else None,
                radius_error_growth_last_over_first_rev=growth)


# --- check 3: eta = 0, JSBSim's turn trim -------------------------------------------------------

def default_turn_speeds(ac: Aircraft, rho: float = 1.225, g: float = 9.80665, factors=(1.1, 1.4, 1.8)) -> tuple:
    """Speeds for the turn-trim grid: multiples of the level-flight speed at the polar's alpha_max
    (``V_min = sqrt(2 m g / (rho S C_L(alpha_max)))``), rounded to 0.1 m/s, so every trim stays pre-stall."""
    CL = float(np.asarray(ac.polar.CL(ac.alpha_max_rad)))
    if not CL > 0:
        return (10.0, 15.0, 20.0)
    v_min = math.sqrt(2 * ac.mass_kg * g / (rho * ac.S_m2 * CL))
    return tuple(round(f * v_min, 1) for f in factors)


def turn_trim_comparison(bridge: Bridge, ac: Aircraft, speeds=None, banks_deg=(0.0, 15.0, 30.0),
                         height_m: float = 30.0) -> list[dict]:
    """Check 3: FGTrim mode 5 (turn) at (V, Euler roll phi) beside the IFD coordinated turn.

    FGTrim holds the Euler roll and imposes ``psidot = g tan(phi)/V`` (``FGTrim::updateRates``). The IFD
    circle with the same speed and turn rate has radius ``r = V/psidot``; the general IFD (Steps 0-9)
    gives its wind-axis bank ``mu`` (= the classical ``atan(v^2/(g r))`` at beta = 0), Euler roll, alpha
    and thrust. ``tol_*`` convert FGTrim's tolerance into alpha and thrust.
    """
    import jsbsim
    from ..inverse import invert

    out = []
    if speeds is None:
        speeds = default_turn_speeds(ac)
    for V in speeds:
        for phi_deg in banks_deg:
            bridge.set_tether_system(False)
            p_W = np.array([0.0, 0.0, height_m])
            rho, g_W = bridge.environment(p_W)
            g = float(np.linalg.norm(g_W))
            bridge.set_inputs()
            bridge.set("external_reactions/tether/magnitude", 0.0)
            s = bridge.set
            s("ic/lat-gc-rad", 0.0)
            s("ic/long-gc-rad", 0.0)
            s("ic/h-sl-ft", height_m / FT_M + bridge.anchor_height_m / FT_M)
            s("ic/psi-true-rad", 0.0)
            s("ic/theta-rad", 0.0)
            s("ic/phi-rad", math.radians(phi_deg))
            for k, val in (("u", V / FT_M), ("v", 0.0), ("w", 0.0)):  # a clean velocity before vt/alpha/gamma
                s(f"ic/{k}-fps", val)
            for k in "pqr":
                s(f"ic/{k}-rad_sec", 0.0)
            s("ic/vt-fps", V / FT_M)
            s("ic/alpha-rad", 0.05)
            s("ic/beta-rad", 0.0)
            s("ic/gamma-rad", 0.0)
            s("fcs/throttle-cmd-norm", 0.2)
            s("ifd/lateral-mixing", 1.0)  # see model.lateral_mixing_matrix: FGTrim's pairing needs it
            bridge.run_ic()
            try:
                ok = jsbsim.FGTrim(bridge.fdm, jsbsim.TrimMode.TURN).do_trim()
                why = "" if ok else _CollectingLogger_last()
            except Exception as exc:  # TrimFailureError
                ok, why = False, " ".join(str(exc).split())
            js = bridge.read()
            resid = bridge.derivatives_raw()
            da_dr = (bridge.get("ifd/da-rad"), bridge.get("ifd/dr-rad"))
            s("ifd/lateral-mixing", 0.0)
            if not ok:
                out.append(dict(speed_ms=V, phi_cmd_deg=phi_deg, trim_ok=False,
                                trim_failure=f"JSBSim turn trim failed at V = {V} m/s, phi = {phi_deg} deg ({why})"))
                continue
            phi_js = js.euler_frd[0]
            psidot = g * math.tan(phi_js) / V
            # the IFD: a level circle of radius V/|psidot| (right turn for phi > 0), or straight flight.
            if abs(psidot) > 1e-12:
                r = V / abs(psidot)
                sgn = 1.0 if phi_js > 0 else -1.0  # phi > 0: clockwise seen from above (psi decreasing in NWU)
                Om = np.array([0.0, 0.0, -sgn * abs(psidot)])
                p = np.array([r, 0.0, height_m])
                v = np.array([0.0, -sgn * V, 0.0])
                a = np.array([-V * V / r, 0.0, 0.0])
                mu_cl = math.atan(V * V / (g * r))
            else:
                r, Om = math.inf, np.zeros(3)
                p, v, a = np.array([0.0, 0.0, height_m]), np.array([V, 0.0, 0.0]), np.zeros(3)
                mu_cl = 0.0
            # rho and g where the IFD state goes into JSBSim (read there: positions are quantised)
            rho_i, g_i = bridge.environment(np.array([0.0, 0.0, height_m]))
            gW = np.array([0.0, 0.0, -float(np.linalg.norm(g_i))])
            ifd = invert(ac, np.zeros(1), p[None], v[None], a[None], j_W=np.cross(Om, a)[None], rho=rho_i, g=gW[None])
            R = ifd.R_W_B[0]
            mu_ifd = _bank_from_state(p, v, R) if math.isfinite(r) else 0.0
            # the IFD turn put into JSBSim where FGTrim flew (on the anchor's vertical, so gravity is -g e3
            # exactly): it is a JSBSim equilibrium too, with beta = 0
            res = state_residual(bridge, np.array([0.0, 0.0, height_m]), v, R, ifd.omega_B[0], float(ifd.T[0]),
                                 ifd.u[0], 0.0, _E3)
            Q = 0.5 * js.rho * V * V * ac.S_m2
            dCL = float(np.asarray(ac.polar.dCL(float(ifd.alpha[0]))))
            tol_F = TRIM_TOL_ACCEL_FT_S2 * FT_M * ac.mass_kg
            out.append(dict(
                speed_ms=V, phi_cmd_deg=phi_deg, trim_ok=True, radius_m=r if math.isfinite(r) else None,
                psidot_rad_s=psidot,
                phi_deg_jsbsim=math.degrees(phi_js), beta_deg_jsbsim=math.degrees(js.beta),
                alpha_deg_jsbsim=math.degrees(js.alpha), theta_deg_jsbsim=math.degrees(js.euler_frd[1]),
                thrust_N_jsbsim=js.thrust,
                mu_deg_ifd=math.degrees(mu_ifd), phi_deg_ifd=math.degrees(float(ifd.euler_frd[0][0])),
                alpha_deg_ifd=math.degrees(float(ifd.alpha[0])), thrust_N_ifd=float(ifd.T[0]),
                mu_classical_deg=math.degrees(mu_cl),
                d_alpha_deg=math.degrees(js.alpha - float(ifd.alpha[0])), d_thrust_N=js.thrust - float(ifd.T[0]),
                deflections_deg_jsbsim=[math.degrees(da_dr[0]), math.degrees(bridge.get("ifd/de-rad")),
                                        math.degrees(da_dr[1])],
                deflections_deg_ifd=[math.degrees(float(x)) for x in ifd.u[0]],
                trim_residual_accel_ft_s2=[float(x) for x in resid[:3]],
                trim_residual_angacc_rad_s2=[float(x) for x in resid[3:]],
                tol_alpha_deg=math.degrees(tol_F / (Q * dCL)), tol_thrust_N=tol_F,
                ifd_turn_residual_force_rel=float(np.linalg.norm(res[:3]) / (ac.mass_kg * g)),
                ifd_turn_residual_moment_rel=float(np.linalg.norm(res[3:]) / (Q * ac.b_m)),
            ))
    return out


def _CollectingLogger_last() -> str:
    from .bridge import _CollectingLogger

    recs = _CollectingLogger.take()
    return recs[-1][1] if recs else "no message from JSBSim"


# --- check 4: sign experiments ------------------------------------------------------------------

def sign_checks(bridge: Bridge, ac: Aircraft, V: float = 12.0, height_m: float = 30.0) -> list[dict]:
    """Check 4: signs and angles inside JSBSim, against the conventions' predictions."""
    from .. import aero

    checks = []
    p_W = np.array([0.0, 0.0, height_m])
    R = np.eye(3)
    v_W = np.array([V, 0.0, 0.0])
    bridge.set_tether_system(False)

    def omega_dot(C_extra_B=(0, 0, 0)):
        bridge.set_state(p_W, v_W, R, np.zeros(3), C_extra_B=C_extra_B)
        bridge.run_ic()
        return bridge.read()

    base = omega_dot()
    qSb = base.qbar * ac.S_m2 * ac.b_m
    qSc = base.qbar * ac.S_m2 * ac.c_m
    Iinv = np.linalg.inv(ac.I_B)
    eps = 0.01
    for i, (name, scale, meaning) in enumerate((("C_l", qSb, "right wing down (roll right)"),
                                                ("C_m", qSc, "nose down"),
                                                ("C_n", qSb, "nose left"))):
        C = np.zeros(3)
        C[i] = eps
        st = omega_dot(C)
        dw = st.omega_dot_B - base.omega_dot_B
        pred = Iinv @ (C * np.array([qSb, qSc, qSb]))
        checks.append(dict(name=f"positive FLU {name} -> FLU angular acceleration about body axis {i + 1} > 0 "
                                f"({meaning})",
                           expected=float(np.sign(pred[i])), observed=float(np.sign(dw[i])),
                           rel_error=float(abs(dw[i] - pred[i]) / abs(pred[i])),
                           ok=bool(np.sign(dw[i]) == np.sign(pred[i]) > 0)))
        frd = D @ dw
        checks.append(dict(name=f"positive FLU {name} -> JSBSim FRD {'pqr'[i]}dot sign (C_m, C_n flip)",
                           expected=float(np.sign((D @ pred)[i])), observed=float(np.sign(frd[i])),
                           ok=bool(np.sign(frd[i]) == np.sign((D @ pred)[i]))))
        if i == 0 and abs(ac.I_B[0, 2]) > 0:
            checks.append(dict(name="product of inertia: a pure FLU roll moment gives the yaw acceleration of "
                                    "I_B^-1 (sign of -I_xz^FLU)",
                               expected=float(np.sign(pred[2])), observed=float(np.sign(dw[2])),
                               rel_error=float(abs(dw[2] - pred[2]) / abs(pred[2])),
                               ok=bool(np.sign(dw[2]) == np.sign(pred[2]))))
    J_read = bridge.inertia_FRD_read()
    checks.append(dict(name="JSBSim inertia tensor (FRD) equals D I_B D", expected=0.0,
                       observed=float(np.abs(J_read - ac.I_FRD).max() / np.abs(ac.I_FRD).max()),
                       ok=bool(np.abs(J_read - ac.I_FRD).max() <= 1e-12 * np.abs(ac.I_FRD).max())))
    # alpha and beta: a flow with alpha = 6 deg, beta = 4 deg (FLU body velocity)
    al, be = math.radians(6.0), math.radians(4.0)
    v_B = V * np.array([math.cos(al) * math.cos(be), -math.sin(be), -math.sin(al) * math.cos(be)])
    bridge.set_state(p_W, v_B, R, np.zeros(3))
    bridge.run_ic()
    st = bridge.read()
    e_a = v_B / np.linalg.norm(v_B)
    for nm, js_val, ifd_val in (("alpha", st.alpha, float(aero.angle_of_attack(e_a))),
                                ("beta", st.beta, float(aero.sideslip(e_a)))):
        checks.append(dict(name=f"{nm} read from JSBSim equals the IFD's (eq. {8 if nm == 'alpha' else 9})",
                           expected=math.degrees(ifd_val), observed=math.degrees(js_val),
                           ok=bool(abs(js_val - ifd_val) <= 1e-12)))
    # wind axes: at beta = 0 JSBSim's DRAG/SIDE/LIFT coincide with eq. 7's directions
    for be_deg in (0.0, 4.0):
        be = math.radians(be_deg)
        v_B = V * np.array([math.cos(al) * math.cos(be), -math.sin(be), -math.sin(al) * math.cos(be)])
        bridge.set_state(p_W, v_B, R, np.zeros(3))
        bridge.run_ic()
        st = bridge.read()
        e_a = v_B / np.linalg.norm(v_B)
        C_L = float(ac.polar.CL(st.alpha))
        C_D = float(ac.polar.CD(st.alpha))
        C_Y = ac.derivatives.CY_beta * st.beta
        F_ifd = aero.aero_force_B(st.qbar, ac.S_m2, C_D, C_L, C_Y, e_a)
        err = float(np.abs(st.F_aero_B - F_ifd).max() / np.linalg.norm(F_ifd))
        if be_deg == 0.0:
            checks.append(dict(name="beta = 0: JSBSim's DRAG/SIDE/LIFT forces equal eq. 10 with eq. 7 directions",
                               expected=0.0, observed=err, ok=bool(err <= 1e-12)))
        else:
            checks.append(dict(name=f"beta = {be_deg:g} deg: JSBSim's wind-axis lift differs from eq. 7's "
                                    "(symmetry-plane lift vs lift orthogonal to the flow, seed Sec. II remark)",
                               expected=None, observed=err, ok=bool(err > 1e-6)))
    return checks


# --- all checks ---------------------------------------------------------------------------------

def run_checks(aircraft: Aircraft, circle: Circle, *, points: int = 36, revolutions: float = 3.0,
               dts=(1 / 120, 1 / 480), earth: bool = False, planet=None, flight_planet=None,
               anchor_height_m: float = 0.0,
               turn_speeds=None, turn_banks_deg=(0.0, 15.0, 30.0), flight: bool = True,
               series: bool = True, tether_stiffness_N_m: float = 0.0) -> dict:
    """All four checks; the ``ifd check --json`` content (see issue 4 for the keys).

    ``planet`` (default: R = 1e9 m) carries the static checks; ``flight_planet`` (default: R =
    :data:`FLIGHT_PLANET_RADIUS_M`) the flight runs (JSBSim's position quantisation, see there).
    """
    from .planet import SpherePlanet

    if flight_planet is None and not earth:
        flight_planet = SpherePlanet(FLIGHT_PLANET_RADIUS_M)
    with Bridge(aircraft, planet=planet, earth=earth, anchor_height_m=anchor_height_m) as br:
        t0 = time.perf_counter()
        trim = trim_residuals(br, aircraft, circle, points)
        fl = fl_py = None
        if flight and revolutions > 0:
            with Bridge(aircraft, planet=flight_planet, earth=earth, anchor_height_m=anchor_height_m) as bf:
                fl = flight_along_parallel(bf, aircraft, circle, revolutions, dts, stiffness_N_m=tether_stiffness_N_m,
                                           planet_radius_m=None)
                fl_py = flight_along_parallel(bf, aircraft, circle, revolutions, dts, tether="python", modes=False,
                                              planet_radius_m=None)
        tt = turn_trim_comparison(br, aircraft, turn_speeds, turn_banks_deg)
        sc = sign_checks(br, aircraft)
        wall = time.perf_counter() - t0
        planet_desc = ("JSBSim default rotating WGS84 Earth" if earth else
                       dict(radius_m=br.planet.radius_m, g0=br.planet.g0, rotating=False, J2=0.0))
    flight_rows = []
    if fl:
        for r in fl["runs"]:
            row = {k: v for k, v in r.items() if series or k != "series"}
            flight_rows.append(row)
    return {
        "jsbsim_version": jsbsim_version(),
        "aircraft": aircraft.name,
        "planet": planet_desc,
        "anchor_height_m": anchor_height_m,
        "max_force_residual_rel": trim["max_force_residual_rel"],
        "max_moment_residual_rel": trim["max_moment_residual_rel"],
        "residuals": trim["residuals"],
        "trim": {k: v for k, v in trim.items() if k != "residuals"},
        "flight": flight_rows,
        "flight_verdict": fl["verdict"] if fl else None,
        "flight_modes": fl["modes"] if fl else None,
        "flight_integrators": fl["integrators"] if fl else None,
        "flight_python_tether": ([{k: v for k, v in r.items() if k != "series"} for r in fl_py["runs"]]
                                 if fl else None),
        "flight_python_tether_note": ("the same flight with the tether direction written from Python before each "
                                      "step, hence used one step late: its error is first order in dt"),
        "flight_period_s": fl["period_s"] if fl else None,
        "flight_planet_radius_m": fl["planet_radius_m"] if fl else None,
        "turn_trim": tt,
        "turn_trim_tolerance": dict(accel_ft_s2=TRIM_TOL_ACCEL_FT_S2, angacc_rad_s2=TRIM_TOL_ANGACC_RAD_S2,
                                    source="FGTrimAxis.h DEFAULT_TOLERANCE"),
        "turn_trim_failures": [r["trim_failure"] for r in tt if not r["trim_ok"]],
        "sign_checks": sc,
        "all_signs_ok": all(c["ok"] for c in sc),
        "wall_s": wall,
    }
