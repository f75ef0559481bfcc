"""Probing an unmodified JSBSim aircraft at one condition: forces and moments with alpha-dot removed.

``run_ic()`` takes alpha-dot (and beta-dot, and in some aircraft the lift squared of an induced drag,
``aero/cl-squared``) from its previous pass (see :mod:`ifd.jsbsim.stock.stock_fdm`). Each probe is therefore repeated
until it no longer remembers the previous one (the state then feels its own alpha-dot), and every probe is
evaluated at six attitudes that change only gravity's body components (hence udot, wdot, vdot and the alpha-dot
and beta-dot the aerodynamics uses); the six aerodynamic components are fitted and evaluated at alpha-dot =
beta-dot = 0. Coefficients follow Franchi & Gabellieri eq. 10 (forces along the eq. 7 directions) and eq. 12 (moments).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ifd.aircraft import aero
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft, Reading
from ifd.numerics.frames import D
from ifd.numerics.stationary import stationary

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
class ProbeError(ValueError):
    """A probe JSBSim cannot evaluate (one-line reason)."""


#: The control surfaces in the order of the IFD deflections (delta_a, delta_e, delta_r) and their positions.
_SURFACES = ("aileron", "elevator", "rudder")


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
        self._ref = None

    def set_throttle(self, throttle: float, alpha_rad: float, *, govern: bool = False, omega_FRD=(0.0, 0.0, 0.0)):
        """Throttle and steady engines at the condition (and body rates: a yawing twin's propellers see different
        inflows); ``govern``: first freeze any constant-speed propeller at the blade angle its governor holds at this
        throttle (:meth:`ForeignAircraft.freeze_governors`)."""
        self.throttle = float(throttle)
        self.fa.set_state(vt_mps=self.cond.speed_mps, altitude_m=self.cond.altitude_m, alpha_rad=alpha_rad,
                          omega_FRD=omega_FRD)
        self.fa.set_controls()
        self.fa.set_throttle(self.throttle)
        if govern:
            self.fa.freeze_governors()
            self.fa.set_state(vt_mps=self.cond.speed_mps, altitude_m=self.cond.altitude_m, alpha_rad=alpha_rad)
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
        if not (np.isfinite(A).all() and np.isfinite(Y).all()):
            raise ProbeError(f"JSBSim's {fa.name} returned non-finite forces at alpha {math.degrees(alpha):.4g} deg, "
                             f"beta {math.degrees(beta):.4g} deg")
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
            self.fa.run_ic()
            self.n_evals += 1
            y = self.fa.aero_now()
            if prev is not None and stationary(y, prev, 1e-11):
                break
            prev = y
        return self.fa.read()

    @property
    def _bc(self):
        if self._ref is None:
            mp = self.fa.mass_properties()
            self._ref = (mp.b_m, mp.c_m)
        return self._ref


def coefficients(s: Sample, alpha, beta, S, b, c) -> np.ndarray:
    """(C_D, C_Y, C_L, C_l, C_m, C_n): C_D, C_L along the eq. 7 directions, moments in FRD about the CG.

    C_Y is taken along JSBSim's wind-axis side direction (``FGAerodynamics``: body x-z lift axis), as
    :mod:`ifd.jsbsim.xml.aircraft_xml` writes ``CY_beta``; it equals eq. 7's ``e_Y`` at beta = 0, where the IFD uses it.
    """
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    e_a_B = D @ np.array([ca * cb, sb, sa * cb])
    e_D, _, e_L = aero.aero_directions(e_a_B)
    y_w = D @ np.array([-ca * sb, cb, -sa * sb])
    qS = s.qbar_Pa * S
    M = D @ s.M_aero_B
    return np.array([s.F_aero_B @ e_D / qS, s.F_aero_B @ y_w / qS, s.F_aero_B @ e_L / qS,
                     M[0] / (qS * b), M[1] / (qS * c), M[2] / (qS * b)])


def _deflection_map(fa: ForeignAircraft, surface: str, cmds=np.linspace(-1.0, 1.0, 21)):
    """Surface position [rad] against its normalised command (trim status on: no actuator lag)."""
    pos = []
    for c in cmds:
        fa.set_controls(**{surface: float(c)})
        fa.evaluate()
        pos.append(fa.surface_positions()[_SURFACES.index(surface)])
    fa.set_controls()
    return np.asarray(cmds), np.asarray(pos)


def _cmd_for(cmds, pos, target):
    order = np.argsort(pos)
    return float(np.interp(target, pos[order], cmds[order]))


def _cmd_tuple(surface, value, base=(0.0, 0.0, 0.0)):
    out = list(base)
    out[_SURFACES.index(surface)] = value
    return tuple(out)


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


def _control_derivative(P: Prober, mp, alpha, surface, cmd0, omega_hat=(0.0, 0.0, 0.0)):
    """dC/d(position) by central differences of the command, and the nonlinearity over the full range."""
    fa = P.fa
    i = _SURFACES.index(surface)
    res = []
    for dc in (STEP_CMD, -STEP_CMD):
        cmd = _cmd_tuple(surface, cmd0[_SURFACES.index(surface)] + dc, cmd0)
        s = P.sample(alpha, cmd=cmd, omega_hat=omega_hat)
        res.append((coefficients(s, alpha, 0.0, mp.S_m2, mp.b_m, mp.c_m), fa.surface_positions()[i]))
    dpos = res[0][1] - res[1][1]
    if abs(dpos) < 1e-12:
        return np.zeros(6), math.nan
    dC = (res[0][0] - res[1][0]) / dpos
    s0 = P.sample(alpha, cmd=cmd0, omega_hat=omega_hat)
    C0, p0 = coefficients(s0, alpha, 0.0, mp.S_m2, mp.b_m, mp.c_m), fa.surface_positions()[i]
    axis = {"aileron": 3, "elevator": 4, "rudder": 5}[surface]
    worst = 0.0
    for c in (-1.0, -0.5, 0.5, 1.0):
        s = P.sample(alpha, cmd=_cmd_tuple(surface, c, cmd0), omega_hat=omega_hat)
        C, p = coefficients(s, alpha, 0.0, mp.S_m2, mp.b_m, mp.c_m), fa.surface_positions()[i]
        lin = dC[axis] * (p - p0)
        if abs(lin) > 0:
            worst = max(worst, abs(C[axis] - C0[axis] - lin) / abs(lin))
    return dC, worst
