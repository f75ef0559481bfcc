"""Identify an IFD model from an unmodified JSBSim aircraft by probing JSBSim itself (issue 12).

JSBSim's own evaluation is the truth (tables, functions and systems differ between aircraft): every number
comes from states written into the IC and read back after ``run_ic()`` through :mod:`ifd.jsbsim.foreign`.

* mass, inertia (JSBSim's ``J``, FRD), CG and S, b, c from the property tree at t = 0;
* at the condition's density and speed, with the engines at the OPERATING throttle (propwash included) and
  beta = 0, zero rates, neutral controls: C_L, C_D over alpha (the tabulated polar, seed 000 eq. 10) with
  C_Y, C_l, C_m, C_n recorded beside them;
* the linear moment model of eq. 27 linearised at the operating point (alpha_op, delta_e_op): C_m0, C_m_alpha,
  control effectiveness by central differences, with the nonlinearity over the deflection range measured;
  rate damping (eq. 12) by central differences of the rates; the lift and drag of the elevator as the secant
  from 0 to delta_e_op (exact at the operating point);
* thrust: its body direction, the thrust per throttle at the condition, and its moment about the CG as
  ``tau_prop = M_op + dM/dT (T - T_op) + G omega`` (G: the propeller's gyroscopic and rate terms);
* the effective gravity JSBSim applies (gravity, centrifugal and Coriolis of the rotating Earth).

The operating point is a fixed point: identify at a throttle, solve the IFD (Steps 0-9 of seed 000,
:func:`ifd.inverse.invert`) for straight and level flight, move the throttle to the IFD thrust, repeat.

Alpha-dot: ``run_ic()`` takes alpha-dot (and beta-dot, and in some aircraft the lift squared of an induced drag,
``aero/cl-squared``) from its previous pass (see foreign.py). Each probe is therefore repeated until it no longer
remembers the previous one (the state then feels its own alpha-dot), and every probe
is evaluated at six attitudes that change only gravity's body components (hence udot, wdot, vdot and the
alpha-dot and beta-dot the aerodynamics uses) and the six aerodynamic components are fitted and evaluated at
alpha-dot = beta-dot = 0 (a quadratic fit over six attitudes); the size of that removal is reported (``alphadot_removed``).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .. import aero
from ..aircraft import Aircraft, StabilityDerivatives
from ..frames import D, inertia_frd_to_flu
from ..inverse import invert
from ..polar import TabulatedPolar
from .foreign import ForeignAircraft, Reading

#: Probe steps (rad, normalised command, nondimensional rate).
STEP_ALPHA_RAD = math.radians(0.1)
STEP_BETA_RAD = math.radians(0.5)
STEP_CMD = 0.02
STEP_RATE_HAT = 0.002
#: Attitudes (theta - alpha, phi) of the six alpha-dot probes (rad): upright, inverted, pitched by 60 and 120 deg
#: (gravity's body z component 1, -1, 1/2, -1/2: alpha-dot moves by up to 2 g/V) and both knife edges (gravity along
#: body y: beta-dot moves by +-g/V). The spread brackets alpha-dot = 0, so the fit interpolates.
_ADOT_OFFSETS = ((0.0, 0.0), (0.0, math.pi), (math.pi / 3, 0.0), (2 * math.pi / 3, 0.0),
                 (0.0, 0.5 * math.pi), (0.0, -0.5 * math.pi))


class IdentificationError(ValueError):
    """A condition at which no model can be identified (one-line reason)."""


@dataclass(frozen=True)
class Condition:
    speed_mps: float
    altitude_m: float
    flaps_norm: float = 0.0
    gear_down: bool | None = None
    mixture: float | None = None

    def to_summary(self) -> dict:
        return {"speed_mps": self.speed_mps, "altitude_m": self.altitude_m, "flaps_norm": self.flaps_norm,
                "gear_down": self.gear_down, "mixture": self.mixture}


@dataclass(frozen=True)
class Sample:
    """Aerodynamic and propulsive forces/moments at one probe with alpha-dot removed (FLU, SI)."""

    F_aero_B: np.ndarray
    M_aero_B: np.ndarray
    F_prop_B: np.ndarray
    M_prop_B: np.ndarray
    qbar_Pa: float
    F_aero_raw_B: np.ndarray  # the upright probe as JSBSim evaluated it (alpha-dot terms included)
    M_aero_raw_B: np.ndarray
    base: Reading

    def raw(self) -> "Sample":
        return Sample(self.F_aero_raw_B, self.M_aero_raw_B, self.F_prop_B, self.M_prop_B, self.qbar_Pa,
                      self.F_aero_raw_B, self.M_aero_raw_B, self.base)


class Prober:
    """Probes one aircraft at one condition (speed, altitude), engines at a set throttle."""

    def __init__(self, fa: ForeignAircraft, cond: Condition):
        self.fa, self.cond = fa, cond
        self.throttle = 0.0
        self.n_evals = 0

    def set_throttle(self, throttle: float, alpha_rad: float):
        self.throttle = float(throttle)
        self.fa.set_state(vt_mps=self.cond.speed_mps, altitude_m=self.cond.altitude_m, alpha_rad=alpha_rad)
        self.fa.set_controls()
        self.fa.set_throttle(self.throttle)
        self.fa.settle_engines()

    def sample(self, alpha, beta=0.0, omega_hat=(0.0, 0.0, 0.0), cmd=(0.0, 0.0, 0.0)) -> Sample:
        """Evaluate at (alpha, beta, rates, commands) and remove the alpha-dot/beta-dot terms.

        Each of the six force/moment components is fitted by ``y0 + y1 a + y2 a^2 + y3 b + y4 b^2`` over the six
        attitudes (a = alpha-dot, b = beta-dot as the aerodynamics used them) and ``y0`` kept: quadratic because
        an induced drag ``k C_L^2`` squares the lift's alpha-dot term (J3Cub).
        """
        fa, V = self.fa, self.cond.speed_mps
        mp_b, mp_c = self._bc
        omega = np.array([omega_hat[0] * 2 * V / mp_b, omega_hat[1] * 2 * V / mp_c, omega_hat[2] * 2 * V / mp_b])
        fa.set_controls(*cmd)
        rows, vals, base = [], [], None
        for dth, dph in _ADOT_OFFSETS:
            fa.set_state(vt_mps=V, altitude_m=self.cond.altitude_m, alpha_rad=alpha, beta_rad=beta,
                         theta_rad=alpha + dth, phi_rad=dph, omega_FRD=omega)
            r = self.settled()
            base = base or r
            a_, b_ = r.alphadot_radps, r.betadot_radps
            rows.append([1.0, a_, a_ * a_, b_, b_ * b_])
            vals.append(np.concatenate([r.F_B["aero"], r.M_B["aero"]]))
        A, Y = np.array(rows), np.array(vals)
        coef, *_ = np.linalg.lstsq(A, Y, rcond=None)
        y0 = coef[0]
        return Sample(F_aero_B=y0[:3], M_aero_B=y0[3:], F_prop_B=base.F_B["prop"], M_prop_B=base.M_B["prop"],
                      qbar_Pa=base.qbar_Pa, F_aero_raw_B=vals[0][:3], M_aero_raw_B=vals[0][3:], base=base)

    def settled(self, max_runs: int = 8) -> Reading:
        """``run_ic()`` repeated at the same IC until the evaluation no longer remembers the previous probe.

        Each ``run_ic()`` takes alpha-dot and, in ``aero/cl-squared``, the lift of its previous pass; repeating
        it converges (factor ~1e-2 per run on c172x) to the state's own alpha-dot and lift.
        """
        prev = None
        for _ in range(max_runs):
            r = self.fa.evaluate()
            self.n_evals += 1
            y = np.concatenate([r.F_B["aero"], r.M_B["aero"], [r.alphadot_radps, r.betadot_radps]])
            if prev is not None and np.all(np.abs(y - prev) <= 1e-11 * (1.0 + np.abs(y))):
                break
            prev = y
        return r

    @property
    def _bc(self):
        mp = self.fa.mass_properties()
        return mp.b_m, mp.c_m


def coefficients(s: Sample, alpha, beta, S, b, c) -> np.ndarray:
    """(C_D, C_Y, C_L, C_l, C_m, C_n): forces in the eq. 7 directions, moments in FRD about the CG."""
    e_a_B = D @ np.array([math.cos(alpha) * math.cos(beta), math.sin(beta), math.sin(alpha) * math.cos(beta)])
    e_D, e_Y, e_L = aero.aero_directions(e_a_B)
    qS = s.qbar_Pa * S
    M = D @ s.M_aero_B
    return np.array([s.F_aero_B @ e_D / qS, s.F_aero_B @ e_Y / qS, s.F_aero_B @ e_L / qS,
                     M[0] / (qS * b), M[1] / (qS * c), M[2] / (qS * b)])


@dataclass(frozen=True)
class PropulsionModel:
    """Thrust per throttle and its moment about the CG at the condition (FLU, SI)."""

    throttle: np.ndarray
    thrust_N: np.ndarray
    direction_B: np.ndarray  # unit vector of the propulsive force
    M_op_B: np.ndarray  # moment at the operating thrust, zero rates
    T_op_N: float
    dM_dT_B: np.ndarray  # (3,) N m per N
    G_B: np.ndarray  # (3, 3) N m per rad/s (FLU rates)

    def throttle_for(self, T: float) -> float:
        """The throttle that gives thrust T (linear interpolation of the measured map; NaN outside)."""
        if not self.thrust_N.size or T < self.thrust_N.min() or T > self.thrust_N.max():
            return math.nan
        return float(np.interp(T, self.thrust_N, self.throttle))

    def moment_B(self, T, omega_B) -> np.ndarray:
        return self.M_op_B + self.dM_dT_B * (T - self.T_op_N) + self.G_B @ np.asarray(omega_B, dtype=float)

    def to_summary(self) -> dict:
        return {"throttle": self.throttle.tolist(), "thrust_N": self.thrust_N.tolist(),
                "direction_B": self.direction_B.tolist(), "M_op_B_Nm": self.M_op_B.tolist(), "T_op_N": self.T_op_N,
                "dM_dT_B_m": self.dM_dT_B.tolist(), "G_B_Nms": self.G_B.tolist()}


@dataclass(frozen=True)
class Identification:
    """An IFD model of one JSBSim aircraft at one condition, with where every number came from."""

    aircraft: Aircraft
    jsbsim_name: str
    condition: Condition
    rho_kgm3: float
    g_W: np.ndarray  # effective gravity JSBSim applies, NWU at the aircraft (heading north)
    propulsion: PropulsionModel
    alpha_op_rad: float
    elevator_op_rad: float
    throttle_op: float
    table: dict  # alpha_deg and the six coefficients at the operating throttle
    derivative_checks: dict  # name -> {"central", "secant_or_tangent", "nonlinearity"}
    alphadot_removed_max: float  # the largest |C_m| the alpha-dot/beta-dot removal took out of the polar table
    fixed_point_passes: int
    n_evaluations: int
    seconds: float
    deflection_props: tuple = ("fcs/left-aileron-pos-rad", "fcs/elevator-pos-rad", "fcs/rudder-pos-rad")
    notes: tuple = field(default=())

    def to_summary(self) -> dict:
        return {
            "jsbsim_aircraft": self.jsbsim_name, "condition": self.condition.to_summary(), "rho_kgm3": self.rho_kgm3,
            "g_W_mps2": self.g_W.tolist(), "g_eff_mps2": float(np.linalg.norm(self.g_W)),
            "mass_kg": self.aircraft.mass_kg, "S_m2": self.aircraft.S_m2, "b_m": self.aircraft.b_m,
            "c_m": self.aircraft.c_m, "alpha_op_deg": math.degrees(self.alpha_op_rad),
            "elevator_op_deg": math.degrees(self.elevator_op_rad), "throttle_op": self.throttle_op,
            "derivatives": {k: getattr(self.aircraft.derivatives, k)
                            for k in StabilityDerivatives.__dataclass_fields__},
            "derivative_checks": self.derivative_checks, "propulsion": self.propulsion.to_summary(),
            "alphadot_removed_max": self.alphadot_removed_max, "fixed_point_passes": self.fixed_point_passes,
            "n_evaluations": self.n_evaluations, "seconds": self.seconds, "notes": list(self.notes),
        }


@dataclass(frozen=True)
class SteadyIFD:
    """The IFD answer for a steady flight (straight, climbing or a level coordinated turn)."""

    alpha_rad: float
    beta_rad: float
    theta_rad: float
    phi_rad: float
    mu_rad: float  # bank of the wings about the flow, right wing down positive (as phi)
    thrust_N: float
    u_rad: np.ndarray  # (delta_a, delta_e, delta_r)
    omega_B: np.ndarray
    R_W_B: np.ndarray
    feasible: bool
    reasons: tuple

    def to_summary(self) -> dict:
        return {"alpha_deg": math.degrees(self.alpha_rad), "beta_deg": math.degrees(self.beta_rad),
                "theta_deg": math.degrees(self.theta_rad), "phi_deg": math.degrees(self.phi_rad),
                "mu_deg": math.degrees(self.mu_rad), "thrust_N": self.thrust_N,
                "aileron_deg": math.degrees(self.u_rad[0]), "elevator_deg": math.degrees(self.u_rad[1]),
                "rudder_deg": math.degrees(self.u_rad[2]), "feasible": self.feasible, "reasons": list(self.reasons)}


def solve_steady(ac: Aircraft, prop: PropulsionModel | None, rho: float, g_W, V: float, *, gamma_rad: float = 0.0,
                 turn_rate_radps: float = 0.0, n_iter: int = 6) -> SteadyIFD:
    """Steps 0-9 of seed 000 (:func:`ifd.inverse.invert`) for one steady sample: speed ``V`` along the path,
    flight-path angle ``gamma``, heading north and turning at the heading rate ``turn_rate`` (positive to the
    right, as JSBSim's psi-dot; a helix about -e3 of the NWU frame W, jerk given: analytic omega).

    The propeller's moment about the CG enters as the external moment of eq. 25, ``tau_prop(T, omega)``,
    iterated to the thrust's fixed point.
    """
    Vh, Vz = V * math.cos(gamma_rad), V * math.sin(gamma_rad)
    w = turn_rate_radps
    p_W = np.zeros((1, 3))
    v_W = np.array([[Vh, 0.0, Vz]])
    a_W = np.array([[0.0, -Vh * w, 0.0]])
    j_W = np.array([[-Vh * w * w, 0.0, 0.0]])
    tau = np.zeros((1, 3))
    res = None
    for _ in range(n_iter):
        res = invert(ac, np.zeros(1), p_W, v_W, a_W, j_W=j_W, rho=rho, g=np.asarray(g_W, dtype=float),
                     tau_ext_B=tau, branches="physical")
        if prop is None:
            break
        new = prop.moment_B(float(res.T[0]), res.omega_B[0])[None, :]
        if np.abs(new - tau).max() <= 1e-12 * (1.0 + np.abs(new).max()):
            tau = new
            break
        tau = new
    phi, theta, _ = (float(x[0]) for x in res.euler_frd)
    R = res.R_W_B[0]
    e_a_W = res.e_a_W[0]
    s_W = R[:, 1]
    horiz = np.cross(np.array([0.0, 0.0, 1.0]), e_a_W)
    mu = math.atan2(s_W[2], s_W @ (horiz / (np.linalg.norm(horiz) or 1.0)))  # right wing down positive, as phi
    return SteadyIFD(alpha_rad=float(res.alpha[0]), beta_rad=float(res.beta[0]), theta_rad=theta, phi_rad=phi,
                     mu_rad=mu, thrust_N=float(res.T[0]), u_rad=res.u[0].copy(), omega_B=res.omega_B[0].copy(),
                     R_W_B=R.copy(), feasible=bool(res.feasible[0]), reasons=tuple(res.reasons[0]))


# --- the probes -------------------------------------------------------------------------------------

_SURFACES = ("aileron", "elevator", "rudder")


def _deflection_map(fa: ForeignAircraft, prop: str, surface: str, cmds=np.linspace(-1.0, 1.0, 21)):
    """Surface position [rad] against its normalised command (trim status on: no actuator lag)."""
    pos = []
    for c in cmds:
        fa.set_controls(**{surface: float(c)})
        fa.evaluate()
        pos.append(fa.get(prop))
    fa.set_controls()
    return np.asarray(cmds), np.asarray(pos)


def _cmd_for(cmds, pos, target):
    order = np.argsort(pos)
    return float(np.interp(target, pos[order], cmds[order]))


def _cmd_tuple(surface, value, base=(0.0, 0.0, 0.0)):
    out = list(base)
    out[_SURFACES.index(surface)] = value
    return tuple(out)


def _polar_table(P: Prober, alphas, mp, cmd) -> tuple[dict, float]:
    """The six coefficients over alpha (ascending: a stall hysteresis stays on its attached branch)."""
    rows, raw = [], []
    for a in alphas:
        s = P.sample(a, cmd=cmd)
        rows.append(coefficients(s, a, 0.0, mp.S_m2, mp.b_m, mp.c_m))
        raw.append(coefficients(s.raw(), a, 0.0, mp.S_m2, mp.b_m, mp.c_m))
    P.sample(alphas[0], cmd=cmd)  # back below any stall hysteresis
    rows, raw = np.array(rows), np.array(raw)
    names = ("C_D", "C_Y", "C_L", "C_l", "C_m", "C_n")
    table = {"alpha_deg": np.degrees(alphas)}
    table.update({k: rows[:, i] for i, k in enumerate(names)})
    table.update({k + "_with_alphadot": raw[:, i] for i, k in enumerate(names) if k in ("C_L", "C_m")})
    return table, float(np.abs(rows[:, 4] - raw[:, 4]).max())


def _central(P: Prober, mp, alpha, *, beta=0.0, omega_hat=(0.0, 0.0, 0.0), cmd=(0.0, 0.0, 0.0), which, step):
    """Central difference of the coefficients (and of the propeller moment) in one probe variable."""
    out = []
    for sgn in (1.0, -1.0):
        kw = dict(beta=beta, omega_hat=tuple(omega_hat), cmd=tuple(cmd))
        a = alpha
        if which == "alpha":
            a = alpha + sgn * step
        elif which == "beta":
            kw["beta"] = beta + sgn * step
        elif which in ("p", "q", "r"):
            om = list(omega_hat)
            om["pqr".index(which)] += sgn * step
            kw["omega_hat"] = tuple(om)
        s = P.sample(a, **kw)
        out.append((coefficients(s, a, kw["beta"], mp.S_m2, mp.b_m, mp.c_m), s.M_prop_B))
    return (out[0][0] - out[1][0]) / (2 * step), (out[0][1] - out[1][1]) / (2 * step)


def _control_derivative(P: Prober, mp, alpha, surface, prop, cmd0):
    """dC/d(position) by central differences of the command, and the nonlinearity over the full range."""
    fa = P.fa
    res = []
    for dc in (STEP_CMD, -STEP_CMD):
        cmd = _cmd_tuple(surface, cmd0[_SURFACES.index(surface)] + dc, cmd0)
        s = P.sample(alpha, cmd=cmd)
        res.append((coefficients(s, alpha, 0.0, mp.S_m2, mp.b_m, mp.c_m), fa.get(prop)))
    dpos = res[0][1] - res[1][1]
    if abs(dpos) < 1e-12:
        return np.zeros(6), math.nan
    dC = (res[0][0] - res[1][0]) / dpos
    s0 = P.sample(alpha, cmd=cmd0)
    C0, p0 = coefficients(s0, alpha, 0.0, mp.S_m2, mp.b_m, mp.c_m), fa.get(prop)
    axis = {"aileron": 3, "elevator": 4, "rudder": 5}[surface]
    worst = 0.0
    for c in (-1.0, -0.5, 0.5, 1.0):
        s = P.sample(alpha, cmd=_cmd_tuple(surface, c, cmd0))
        C, p = coefficients(s, alpha, 0.0, mp.S_m2, mp.b_m, mp.c_m), fa.get(prop)
        lin = dC[axis] * (p - p0)
        if abs(lin) > 0:
            worst = max(worst, abs(C[axis] - C0[axis] - lin) / abs(lin))
    return dC, worst


def _propulsion(P: Prober, alpha, throttle_op, G_B) -> PropulsionModel:
    fa = P.fa
    if fa.n_engines == 0:
        z = np.zeros(3)
        return PropulsionModel(np.zeros(0), np.zeros(0), np.array([1.0, 0, 0]), z, 0.0, z, np.zeros((3, 3)))
    thr, T = [], []
    for t in np.linspace(0.0, 1.0, 11):
        P.set_throttle(t, alpha)
        thr.append(t)
        T.append(fa.read().F_B["prop"][0])
    mom = []
    for t in (throttle_op + 0.01, throttle_op - 0.01):
        P.set_throttle(min(max(t, 0.0), 1.0), alpha)
        r = fa.read()
        mom.append((r.F_B["prop"][0], r.M_B["prop"]))
    P.set_throttle(throttle_op, alpha)
    r = P.sample(alpha)
    dT = mom[0][0] - mom[1][0]
    dM_dT = (mom[0][1] - mom[1][1]) / dT if abs(dT) > 1e-9 else np.zeros(3)
    F = r.F_prop_B
    order = np.argsort(T)
    return PropulsionModel(throttle=np.asarray(thr)[order], thrust_N=np.asarray(T)[order],
                           direction_B=F / (np.linalg.norm(F) or 1.0), M_op_B=r.M_prop_B, T_op_N=float(F[0]),
                           dM_dT_B=dM_dT, G_B=G_B)


def _solve_throttle(P: Prober, prop: PropulsionModel, T_target: float, alpha: float, guess: float) -> float:
    """The throttle whose steady thrust (body x) is ``T_target`` at the condition (secant on the settled engine)."""
    def thrust(t):
        P.set_throttle(t, alpha)
        return P.fa.read().F_B["prop"][0]

    t0 = min(max(guess, 0.0), 1.0)
    t1 = prop.throttle_for(T_target)
    t1 = t0 + 0.01 if not math.isfinite(t1) or abs(t1 - t0) < 1e-6 else t1
    f0, f1 = thrust(t0) - T_target, thrust(t1) - T_target
    for _ in range(20):
        if abs(f1) <= 1e-9 * max(1.0, abs(T_target)) or f1 == f0:
            break
        t0, t1, f0 = t1, min(max(t1 - f1 * (t1 - t0) / (f1 - f0), 0.0), 1.0), f1
        f1 = thrust(t1) - T_target
    return t1


def _alpha_grid(lo_deg, hi_deg, step_deg, alpha_op):
    grid = np.arange(lo_deg, hi_deg + 1e-9, step_deg)
    op = math.degrees(alpha_op)
    grid = grid[np.abs(grid - op) > 0.2 * step_deg]
    return np.radians(np.sort(np.append(grid, op)))


def _derivatives(P: Prober, mp, alpha, cmd_op, u_op, cmd_zero):
    """The eq. 27 derivatives at the operating point (FRD, per rad, rates as p b/2V, q c/2V, r b/2V).

    Every derivative is a central difference AT the operating deflections ``u_op`` (differential ailerons and
    asymmetric gearings have kinks at zero); ``C_l0``, ``C_m0``, ``C_n0`` make the affine model of eq. 27 exact
    there, and ``C_L_de``, ``C_D_de`` are the secant from neutral controls to ``u_op`` (exact there too).
    """
    checks = {}
    dA, _ = _central(P, mp, alpha, cmd=cmd_op, which="alpha", step=STEP_ALPHA_RAD)
    dB, _ = _central(P, mp, alpha, cmd=cmd_op, which="beta", step=STEP_BETA_RAD)
    rate, gyro = {}, np.zeros((3, 3))
    for k, ax in zip("pqr", range(3)):
        rate[k], dM = _central(P, mp, alpha, cmd=cmd_op, which=k, step=STEP_RATE_HAT)
        ref = (mp.b_m, mp.c_m, mp.b_m)[ax]
        # d(M_prop)/d(omega) in FLU: omega_FLU = D omega_FRD
        gyro[:, ax] = dM / (2 * P.cond.speed_mps / ref) * D[ax, ax]
    ctl = {}
    for surf, prop in zip(_SURFACES, ("fcs/left-aileron-pos-rad", "fcs/elevator-pos-rad", "fcs/rudder-pos-rad")):
        ctl[surf], checks[f"{surf}_nonlinearity"] = _control_derivative(P, mp, alpha, surf, prop, cmd_op)
    s_op = P.sample(alpha, cmd=cmd_op)
    C_op = coefficients(s_op, alpha, 0.0, mp.S_m2, mp.b_m, mp.c_m)
    s_0 = P.sample(alpha, cmd=cmd_zero)
    C_0 = coefficients(s_0, alpha, 0.0, mp.S_m2, mp.b_m, mp.c_m)
    da, de, dr = (float(x) for x in u_op)
    dde = de - P.fa.get("fcs/elevator-pos-rad")
    secant = (C_op - C_0) / dde if abs(dde) > 1e-9 else ctl["elevator"]
    Cm_a = dA[4]
    Cl_da, Cl_dr, Cn_da, Cn_dr = ctl["aileron"][3], ctl["rudder"][3], ctl["aileron"][5], ctl["rudder"][5]
    d = StabilityDerivatives(
        Cl0=C_op[3] - Cl_da * da - Cl_dr * dr, Cl_beta=dB[3], Cl_p=rate["p"][3], Cl_r=rate["r"][3], Cl_da=Cl_da,
        Cl_dr=Cl_dr, Cm0=C_op[4] - Cm_a * alpha - ctl["elevator"][4] * de, Cm_alpha=Cm_a, Cm_q=rate["q"][4],
        Cm_de=ctl["elevator"][4], Cn0=C_op[5] - Cn_da * da - Cn_dr * dr, Cn_beta=dB[5], Cn_p=rate["p"][5],
        Cn_r=rate["r"][5], Cn_da=Cn_da, Cn_dr=Cn_dr, CY_beta=dB[1], CL_de=secant[2], CD_de=secant[0])
    checks.update({
        "CL_de_central": ctl["elevator"][2], "CL_de_secant": secant[2], "CD_de_central": ctl["elevator"][0],
        "CD_de_secant": secant[0], "CL_q_not_modelled": rate["q"][2], "CL_alpha_at_op": dA[2],
        "CY_p_not_modelled": rate["p"][1], "CY_r_not_modelled": rate["r"][1], "CY_dr_not_modelled": ctl["rudder"][1],
    })
    return d, checks, gyro, s_op


def _gravity_W(r: Reading) -> np.ndarray:
    """Effective gravity in W (NWU at the aircraft): body FLU -> FRD -> NED -> NWU."""
    return D @ (r.R_NED_FRD @ (D @ r.g_eff_B()))


def _aircraft(name, mp, table, d, prop, umax, description, sources) -> Aircraft:
    polar = TabulatedPolar(table["alpha_deg"], table["C_L"], table["C_D"], name=f"{name}-polar",
                           source="probed in JSBSim")
    T_max = float(prop.thrust_N.max()) if prop.thrust_N.size and prop.thrust_N.max() > 0 else math.inf
    return Aircraft(name=name, mass_kg=mp.mass_kg, I_B=inertia_frd_to_flu(mp.I_FRD_kgm2), S_m2=mp.S_m2, b_m=mp.b_m,
                    c_m=mp.c_m, polar=polar, derivatives=d, T_max_N=T_max,
                    deflection_max_rad=np.where(umax > 1e-6, umax, math.radians(25.0)), description=description,
                    sources=tuple(sources))


def identify(name_or_path: str, cond: Condition, *, alpha_range_deg=(-6.0, 16.0), alpha_step_deg: float = 0.5,
             max_passes: int = 8, tol: float = 1e-8, fa: ForeignAircraft | None = None) -> Identification:
    """Probe ``name_or_path`` at ``cond`` and return the IFD model at its straight-and-level operating point."""
    t_start = time.perf_counter()
    own = fa is None
    fa = fa or ForeignAircraft(name_or_path, flaps_norm=cond.flaps_norm, gear_down=cond.gear_down)
    try:
        V, h = cond.speed_mps, cond.altitude_m
        fa.configure()
        fa.set_state(vt_mps=V, altitude_m=h, alpha_rad=0.05)
        fa.evaluate()
        mp = fa.mass_properties()
        fa.start_engines(cond.mixture)
        P = Prober(fa, cond)
        props = ("fcs/left-aileron-pos-rad", "fcs/elevator-pos-rad", "fcs/rudder-pos-rad")
        maps = {s: _deflection_map(fa, p, s) for s, p in zip(_SURFACES, props)}
        umax = np.array([np.abs(maps[s][1]).max() for s in _SURFACES])
        pos0 = float(np.interp(0.0, *maps["elevator"]))
        # "neutral controls": every surface at zero position (c172x's elevator sits at 0.11 deg for a zero command)
        cmd_zero = tuple(_cmd_for(*maps[s], 0.0) for s in _SURFACES)
        alpha_op, u_op, throttle = math.radians(2.0), np.zeros(3), (0.5 if fa.n_engines else 0.0)
        cmd_op = cmd_zero
        worst_adot, history = 0.0, []
        lo, hi = alpha_range_deg
        for n_pass in range(1, max_passes + 1):
            P.set_throttle(throttle, alpha_op)
            d, checks, G, s_op = _derivatives(P, mp, alpha_op, cmd_op, u_op, cmd_zero)
            prop = _propulsion(P, alpha_op, throttle, G)
            g_W, rho = _gravity_W(s_op.base), s_op.base.rho_kgm3
            # passes probe the polar near the operating alpha only; the last pass sweeps the whole range
            a_op = math.degrees(alpha_op)
            window = (max(lo, a_op - 3 * alpha_step_deg), min(hi, a_op + 3 * alpha_step_deg))
            table, w1 = _polar_table(P, _alpha_grid(*window, alpha_step_deg, alpha_op), mp, cmd_zero)
            worst_adot = max(worst_adot, w1)
            ac = _aircraft(fa.name, mp, table, d, prop, umax, "", ())
            st = solve_steady(ac, prop if fa.n_engines else None, rho, g_W, V)
            new_thr = _solve_throttle(P, prop, st.thrust_N, st.alpha_rad, throttle) if fa.n_engines else 0.0
            step = max(abs(st.alpha_rad - alpha_op), float(np.abs(st.u_rad - u_op).max()), abs(new_thr - throttle))
            history.append(step)
            if not (math.isfinite(st.alpha_rad) and math.isfinite(st.thrust_N)):
                raise IdentificationError(f"{fa.name}: the IFD finds no straight and level flight at {V:g} m/s with "
                                          f"the model of pass {n_pass} ({', '.join(st.reasons) or 'no reason'})")
            if step <= tol or n_pass == max_passes:
                break
            alpha_op, u_op, throttle = st.alpha_rad, st.u_rad.copy(), new_thr
            cmd_op = tuple(_cmd_for(*maps[s], u_op[i]) for i, s in enumerate(_SURFACES))
        P.set_throttle(throttle, alpha_op)
        table, w1 = _polar_table(P, _alpha_grid(lo, hi, alpha_step_deg, alpha_op), mp, cmd_zero)
        worst_adot = max(worst_adot, w1)
        de_op = float(u_op[1])
        checks["fixed_point_steps"] = history
        checks["deflection_max_deg"] = np.degrees(umax).tolist()
        checks["elevator_pos_at_zero_cmd_deg"] = math.degrees(pos0)
        sources = _provenance(fa, cond, mp, alpha_range_deg, alpha_step_deg, n_pass, throttle, alpha_op, de_op)
        ac = _aircraft(fa.name, mp, table, d, prop, umax,
                       f"Identified from JSBSim's {fa.name} at {V:g} m/s, {h:g} m (ifd aircraft import-jsbsim)", sources)
        return Identification(
            aircraft=ac, jsbsim_name=fa.name, condition=cond, rho_kgm3=rho, g_W=g_W, propulsion=prop,
            alpha_op_rad=alpha_op, elevator_op_rad=de_op, throttle_op=throttle,
            table={k: np.asarray(v) for k, v in table.items()}, derivative_checks=checks,
            alphadot_removed_max=worst_adot, fixed_point_passes=n_pass, n_evaluations=P.n_evals,
            seconds=time.perf_counter() - t_start)
    finally:
        if own:
            fa.close()


def _provenance(fa, cond, mp, arange, astep, n_pass, throttle, alpha_op, de_op) -> list[str]:
    V, h = cond.speed_mps, cond.altitude_m
    return [
        f"JSBSim {fa.name} ({fa.source_dir}), unmodified, probed through ifd.jsbsim.foreign on JSBSim's rotating "
        "WGS84 Earth at lat = lon = 0, heading north.",
        f"Condition: true airspeed {V:g} m/s, altitude {h:g} m, flaps {cond.flaps_norm:g} (norm), gear "
        f"{'as loaded' if cond.gear_down is None else ('down' if cond.gear_down else 'up')}, engines started "
        f"with propulsion/set-running = -1, throttle {throttle:.6f} (the operating point, fixed point in {n_pass} "
        "passes).",
        "Mass, inertia (JSBSim's J, FRD), CG and S, b, c: JSBSim's inertia/* and metrics/* at t = 0.",
        f"Polar: C_L, C_D at beta = 0, zero rates, every control surface at zero position, the operating throttle, alpha {arange[0]:g} to "
        f"{arange[1]:g} deg every {astep:g} deg plus the operating alpha {math.degrees(alpha_op):.6f} deg; "
        "alpha-dot/beta-dot removed by a quadratic fit over six attitudes per probe, each repeated until run_ic no longer remembers the previous probe.",
        f"Moment model linearised at alpha = {math.degrees(alpha_op):.6f} deg, elevator {math.degrees(de_op):.6f} "
        f"deg: central differences with steps alpha {math.degrees(STEP_ALPHA_RAD):g} deg, beta "
        f"{math.degrees(STEP_BETA_RAD):g} deg, commands {STEP_CMD:g}, rates {STEP_RATE_HAT:g} (nondimensional); "
        "CL_de, CD_de as the secant from 0 to the operating elevator.",
        "Deflections: fcs/left-aileron-pos-rad, fcs/elevator-pos-rad, fcs/rudder-pos-rad; limits = the largest "
        "position at a command of +-1.",
        "Not representable in the IFD model and left out: alpha-dot terms, C_L_q, C_Y_p, C_Y_r, C_Y_dr, the "
        "propeller moment (JSBSim's thrust acts off the CG; ifd trim-compare passes it as tau_ext).",
    ]
