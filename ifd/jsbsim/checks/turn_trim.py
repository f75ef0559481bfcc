"""Check 3 (eta = 0): JSBSim's own turn trim (FGTrim mode 5) beside the IFD coordinated turn at the same speed and
turn rate, and the classical ``tan mu = v^2/(g r)``."""
from __future__ import annotations

import math

import numpy as np

from ifd.aircraft.parameters import Aircraft
from ifd.inverse.invert import invert
from ifd.jsbsim.bridge.fdm import Bridge
from ifd.jsbsim.bridge.units import FT_M
from ifd.jsbsim.checks.open_loop import bank_from_state
from ifd.jsbsim.checks.residuals import state_residual
from ifd.jsbsim.results import TurnTrim, TurnTrimRow

#: FGTrim's default tolerances (``src/initialization/FGTrimAxis.h``, DEFAULT_TOLERANCE): 1e-3 ft/s^2 on
#: udot/vdot/wdot, 1e-4 rad/s^2 on pdot/qdot/rdot.
TRIM_TOL_ACCEL_FT_S2 = 1e-3
TRIM_TOL_ANGACC_RAD_S2 = 1e-4
_E3 = np.array([0.0, 0.0, 1.0])


def default_turn_speeds(ac: Aircraft, rho: float, g: float, factors=(1.1, 1.4, 1.8)) -> tuple:
    """Speeds [m/s] for the turn-trim grid: multiples of the level-flight speed at the polar's alpha_max
    (``V_min = sqrt(2 m g / (rho S C_L(alpha_max)))``, ``rho`` [kg/m^3] and ``g`` [m/s^2] as JSBSim reads them),
    rounded to 0.1 m/s, so every trim stays pre-stall."""
    CL = float(np.asarray(ac.polar.CL(ac.alpha_max_rad)))
    if not CL > 0:
        return (10.0, 15.0, 20.0)
    v_min = math.sqrt(2 * ac.mass_kg * g / (rho * ac.S_m2 * CL))
    return tuple(round(f * v_min, 1) for f in factors)


def _ifd_turn(ac: Aircraft, bridge: Bridge, V: float, phi_js: float, g: float, height_m: float):
    """The IFD coordinated turn at JSBSim's turn rate ``psidot = g tan(phi)/V``: a level circle of radius
    ``V/|psidot|`` (right turn for phi > 0), or straight flight. Returns (radius or inf, psidot, mu_classical,
    v_W, IFDResult, mu_ifd)."""
    psidot = g * math.tan(phi_js) / V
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
    mu_ifd = bank_from_state(p, v, ifd.R_W_B[0]) if math.isfinite(r) else 0.0
    return r, psidot, mu_cl, v, ifd, mu_ifd


#: The axes FGTrim trims alpha, thrust and elevator with: FLU x and z force, y moment of :func:`state_residual`.
LONGITUDINAL = (0, 2, 4)


def longitudinal_residual(bridge: Bridge, p_W, v_W, ifd, d_alpha: float = 0.0, d_T: float = 0.0,
                          d_e: float = 0.0) -> np.ndarray:
    """JSBSim's (m u_dot, m w_dot, I_yy q_dot) at the IFD state (one sample of ``ifd``) moved by ``d_alpha`` [rad]
    (a pitch about body y, the velocity held), ``d_T`` [N] and ``d_e`` [rad] of elevator."""
    c, s = math.cos(d_alpha), math.sin(d_alpha)
    pitched = ifd.R_W_B[0] @ np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])  # FLU: alpha + d_alpha
    u = np.array(ifd.u[0], dtype=float) + np.array([0.0, d_e, 0.0])
    res = state_residual(bridge, p_W, v_W, pitched, ifd.omega_B[0], float(ifd.T[0]) + d_T, u, 0.0, _E3)
    return res[list(LONGITUDINAL)]


def fgtrim_tolerance(ac: Aircraft) -> np.ndarray:
    """FGTrim's default tolerance on the longitudinal axes, as forces and moment: 1e-3 ft/s^2 times m (twice) and
    1e-4 rad/s^2 times I_yy."""
    return np.array([TRIM_TOL_ACCEL_FT_S2 * FT_M * ac.mass_kg] * 2 + [TRIM_TOL_ANGACC_RAD_S2 * ac.I_B[1, 1]])


def longitudinal_jacobian(bridge: Bridge, p_W, v_W, ifd) -> np.ndarray:
    """d(m u_dot, m w_dot, I_yy q_dot)/d(alpha, T, delta_e) of JSBSim at the IFD state, by forward differences."""
    h = np.array([1e-6, 1e-6 * max(abs(float(ifd.T[0])), 1.0), 1e-6])
    r0 = longitudinal_residual(bridge, p_W, v_W, ifd)
    return np.column_stack([(longitudinal_residual(bridge, p_W, v_W, ifd, *(h[j] * np.eye(3)[j])) - r0) / h[j]
                            for j in range(3)])


def tolerance_band(J: np.ndarray, tol: np.ndarray) -> np.ndarray:
    """How far (alpha [rad], T [N], delta_e [rad]) may lie from an exact trim while every longitudinal residual
    stays within ``tol``, to first order: ``sum_j |J^-1|_ij tol_j``. One axis alone (the lift slope for alpha)
    misses the coupling of the elevator's lift and the thrust's pitch moment: on JSBSim's pa28 at 50 m/s it made
    an agreement of 0.57 of this band read 1.36 of its own."""
    return np.abs(np.linalg.inv(J)) @ tol


def _ifd_turn_residual(bridge: Bridge, ac: Aircraft, p_W, v_W, ifd, g: float, V: float) -> tuple[float, float]:
    """The IFD turn put into JSBSim at ``p_W``: its force and moment residual relative to m g and q S b."""
    res = state_residual(bridge, p_W, v_W, ifd.R_W_B[0], ifd.omega_B[0], float(ifd.T[0]), ifd.u[0], 0.0, _E3)
    rho, _ = bridge.environment(p_W)
    Q = 0.5 * rho * V * V * ac.S_m2
    return float(np.linalg.norm(res[:3]) / (ac.mass_kg * g)), float(np.linalg.norm(res[3:]) / (Q * ac.b_m))


def _turn_row(bridge: Bridge, ac: Aircraft, V: float, phi_deg: float, height_m: float) -> TurnTrimRow:
    p_W = np.array([0.0, 0.0, height_m])
    bridge.set_tether_system(False)
    _, g_W = bridge.environment(p_W)
    g = float(np.linalg.norm(g_W))
    tr = bridge.trim_turn(V, math.radians(phi_deg), height_m)
    if not tr.ok:  # the IFD's turn at the same speed and turn rate: infeasible (FGTrim's failure agrees with it),
        # or a JSBSim equilibrium (a steady turn exists: the failure is FGTrim's own), or neither (a failure)
        _, _, _, v, ifd, _ = _ifd_turn(ac, bridge, V, math.radians(phi_deg), g, height_m)
        f_rel, m_rel = _ifd_turn_residual(bridge, ac, p_W, v, ifd, g, V)
        return TurnTrimRow(V, phi_deg, trim_failure=f"JSBSim turn trim failed at V = {V} m/s, phi = {phi_deg} deg "
                                                     f"({tr.why})",
                           ifd_infeasible=", ".join(ifd.reasons[0]) if not ifd.feasible[0] else "",
                           ifd_turn_residual_force_rel=f_rel, ifd_turn_residual_moment_rel=m_rel)
    js = tr.state
    phi_js = js.euler_frd[0]
    r, psidot, mu_cl, v, ifd, mu_ifd = _ifd_turn(ac, bridge, V, phi_js, g, height_m)
    # the IFD turn put into JSBSim where FGTrim flew (on the anchor's vertical, so gravity is -g e3
    # exactly): it is a JSBSim equilibrium too, with beta = 0
    f_rel, m_rel = _ifd_turn_residual(bridge, ac, p_W, v, ifd, g, V)
    band = tolerance_band(longitudinal_jacobian(bridge, p_W, v, ifd), fgtrim_tolerance(ac))
    return TurnTrimRow(
        speed_mps=V, phi_cmd_deg=phi_deg, radius_m=r if math.isfinite(r) else None, psidot_rad_s=psidot,
        phi_deg_jsbsim=math.degrees(phi_js), beta_deg_jsbsim=math.degrees(js.beta),
        alpha_deg_jsbsim=math.degrees(js.alpha), theta_deg_jsbsim=math.degrees(js.euler_frd[1]),
        thrust_N_jsbsim=js.thrust, mu_deg_ifd=math.degrees(mu_ifd), phi_deg_ifd=math.degrees(float(ifd.euler_frd[0][0])),
        alpha_deg_ifd=math.degrees(float(ifd.alpha[0])), thrust_N_ifd=float(ifd.T[0]),
        mu_classical_deg=math.degrees(mu_cl), d_alpha_deg=math.degrees(js.alpha - float(ifd.alpha[0])),
        d_thrust_N=js.thrust - float(ifd.T[0]),
        deflections_deg_jsbsim=tuple(math.degrees(x) for x in tr.deflections_rad),
        deflections_deg_ifd=tuple(math.degrees(float(x)) for x in ifd.u[0]),
        trim_residual_accel_ft_s2=tuple(float(x) for x in tr.derivatives_raw[:3]),
        trim_residual_angacc_rad_s2=tuple(float(x) for x in tr.derivatives_raw[3:]),
        tol_alpha_deg=math.degrees(band[0]), tol_thrust_N=float(band[1]),
        ifd_turn_residual_force_rel=f_rel, ifd_turn_residual_moment_rel=m_rel)


def turn_trim_comparison(bridge: Bridge, ac: Aircraft, speeds=None, banks_deg=(0.0, 15.0, 30.0),
                         height_m: float = 30.0) -> TurnTrim:
    """Check 3: FGTrim mode 5 (turn) at (V, Euler roll phi) beside the IFD coordinated turn.

    FGTrim holds the Euler roll and imposes ``psidot = g tan(phi)/V`` (``FGTrim::updateRates``). The IFD
    circle with the same speed and turn rate has radius ``r = V/psidot``; the general IFD (Steps 0-9)
    gives its wind-axis bank ``mu`` (= the classical ``atan(v^2/(g r))`` at beta = 0), Euler roll, alpha
    and thrust. ``tol_*`` convert FGTrim's tolerance into alpha and thrust. ``speeds`` None:
    :func:`default_turn_speeds` at the rho and |g| JSBSim reads at ``height_m`` above the anchor.
    """
    if speeds is None:
        rho, g_W = bridge.environment(np.array([0.0, 0.0, height_m]))
        speeds = default_turn_speeds(ac, rho, float(np.linalg.norm(g_W)))
    rows = tuple(_turn_row(bridge, ac, V, phi_deg, height_m) for V in speeds for phi_deg in banks_deg)
    return TurnTrim(rows, TRIM_TOL_ACCEL_FT_S2, TRIM_TOL_ANGACC_RAD_S2)
