"""One exact trim as ``ifd trim`` runs it: the motion's requirement, the closed-form IFD on the identified model
(the start, and its model-form error), the exact solve on the unmodified aircraft, the FCS rest check, and FGTrim
on the same problem (:mod:`ifd.jsbsim.exact.fgtrim`).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from ifd.jsbsim.stock.identify import IdentificationError, identify
from ifd.jsbsim.stock.probe import Condition, ProbeError, _SURFACES, _deflection_map
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft
from ifd.numerics.frames import D
from . import motions
from .attitude import mu_for_roll
from .fgtrim import FGTrimAnswer, comparable, fgtrim_answer
from .requirement import Requirement
from .residual import Evaluation, ExactModel
from .rest import REST_S, fcs_drift, rest_reason
from .seed import ClosedForm, closed_form, solve_seeded
from .solver import ALPHA_BEYOND, FCS_MOVING, TOL, ExactResult, start_vector
from .tables import table_ranges

#: The motions ``ifd trim`` knows.
MOTIONS = ("level", "climb", "descent", "coordinated-turn", "fgtrim-turn", "pull-up")


@dataclass(frozen=True)
class Motion:
    """What the user asked for: speed, altitude, climb angle, bank or turn rate, load factor, constraint."""

    speed_mps: float
    altitude_m: float
    climb_rad: float = 0.0
    bank_rad: float | None = None
    turn_rate_radps: float | None = None
    load_factor: float | None = None
    constraint: str = "beta"

    @property
    def kind(self) -> str:
        if self.load_factor is not None:
            return "pull-up"
        if self.bank_rad is not None or self.turn_rate_radps is not None:
            return "fgtrim-turn" if self.constraint == "euler-roll" else "coordinated-turn"
        if self.constraint == "euler-roll":
            return "fgtrim-turn"  # straight, the roll held at 0 and beta free (FGTrim's turn mode at phi = 0)
        return "level" if self.climb_rad == 0.0 else ("climb" if self.climb_rad > 0 else "descent")

    def requirement(self, g_mps2: float) -> Requirement:
        V, h, gam = self.speed_mps, self.altitude_m, self.climb_rad
        kind = self.kind
        if kind == "pull-up":
            return motions.pullup(V, h, self.load_factor, g_mps2, gam)
        if kind == "fgtrim-turn":
            bank = (self.bank_rad if self.bank_rad is not None else
                    math.atan(self.turn_rate_radps * V / g_mps2) if self.turn_rate_radps is not None else 0.0)
            return motions.fgtrim_turn(V, h, bank, g_mps2, gam)
        if kind == "coordinated-turn":
            rate = (self.turn_rate_radps if self.turn_rate_radps is not None
                    else motions.bank_turn_rate(V, self.bank_rad, g_mps2))
            return motions.coordinated_turn(V, h, turn_rate_radps=rate, gamma_rad=gam)
        return motions.climb(V, h, gam) if gam else motions.level(V, h)

    def to_summary(self) -> dict:
        deg = lambda x: None if x is None else math.degrees(x)  # noqa: E731
        return {"kind": self.kind, "speed_mps": self.speed_mps, "altitude_m": self.altitude_m,
                "climb_deg": math.degrees(self.climb_rad), "bank_deg": deg(self.bank_rad),
                "turn_rate_dps": deg(self.turn_rate_radps), "load_factor": self.load_factor,
                "constraint": self.constraint}


@dataclass(frozen=True)
class TrimRun:
    """Everything one ``ifd trim`` computed."""

    aircraft: str
    motion: Motion
    requirement: Requirement
    exact: ExactResult
    rest_reason: str  # "" when the FCS is at rest at the exact trim
    fcs_moved_deg: np.ndarray  # how far each surface (aileron, elevator, rudder) moves in the rest check [deg]
    rest_passes: int
    closed: ClosedForm | None  # the closed-form IFD on the identified model (None: no identification)
    closed_in_jsbsim: Evaluation | None  # the IFD's state put into the unmodified aircraft
    closed_note: str
    fgtrim: FGTrimAnswer | None
    fgtrim_note: str  # why FGTrim was not run on this problem
    setup_seconds: float
    identification_seconds: float
    category: str = ""  # the outcome's category (:data:`ifd.jsbsim.exact.solver.CATEGORIES`), set with the reason
    fgtrim_in_exact: Evaluation | None = None  # FGTrim's converged answer put into the exact model (certified)

    @property
    def fgtrim_holds(self) -> bool | None:
        """Whether FGTrim's converged answer is a trim of the same problem: put into the unmodified aircraft as the
        exact trim evaluates it (engines settled, the FCS at rest), every residual within FGTrim's own tolerance.
        None where FGTrim did not converge or was not run."""
        if self.fgtrim_in_exact is None:
            return None
        return bool(np.all(np.abs(self.fgtrim_in_exact.residual) <= self.fgtrim.tolerance))

    @property
    def converged(self) -> bool:
        return self.exact.converged and not self.rest_reason

    @property
    def reason(self) -> str:
        return self.rest_reason if self.exact.converged and self.rest_reason else self.exact.reason

    def model_form_error(self) -> dict:
        """Closed-form IFD minus exact, per variable (deg, %, normalised commands), and the accelerations the IFD
        state leaves in JSBSim (m/s^2, rad/s^2)."""
        if self.closed is None or not self.exact.converged:
            return {}  # without an exact trim there is nothing to measure the closed form against
        c, x, ev = self.closed, self.exact.values, self.exact.evaluation
        out = _angle_diffs(c.alpha_rad, c.beta_rad, c.theta_rad, c.phi_rad, x, ev)
        out.update({"mu_deg": math.degrees(c.values["mu"] - x["mu"]),
                    "thrust_pct": _pct(c.thrust_N, float(ev.thrust_N.sum())),
                    "throttle": c.values["throttle"] - x["throttle"]})
        out.update({f"{s}_deg": math.degrees(c.u_rad[i] - ev.surfaces_rad[i]) for i, s in enumerate(_SURFACES)})
        out.update({f"{s}_cmd": c.values[s] - x[s] for s in ("elevator", "aileron", "rudder")})
        if self.closed_in_jsbsim is not None:
            r = self.closed_in_jsbsim
            out["ifd_state_v_dot_FRD_mps2"] = r.v_dot_FRD.tolist()
            out["ifd_state_omega_dot_FRD_radps2"] = r.omega_dot_FRD.tolist()
            out["ifd_state_residual_scaled"] = r.residual.tolist()
        return out

    def fgtrim_differences(self) -> dict:
        """FGTrim minus exact (deg, normalised commands), with FGTrim's tolerance carried to each variable
        through the exact trim's Jacobian (``sum_j |J^-1|_ij tol_j``) and whether the difference is inside it."""
        f = self.fgtrim
        if f is None or not f.trim.converged or not self.exact.converged:
            return {}
        x, ev, t = self.exact.values, self.exact.evaluation, f.trim
        out = _angle_diffs(t.alpha_rad, t.beta_rad, t.theta_rad, t.phi_rad, x, ev)
        out["throttle"] = t.throttle - x["throttle"]
        out["thrust_pct"] = _pct(t.thrust_N, float(ev.thrust_N.sum()))
        out.update({f"{s}_deg": math.degrees(t.u_rad[i] - ev.surfaces_rad[i]) for i, s in enumerate(_SURFACES)})
        out.update({f"{s}_cmd": f.values[s] - x[s] for s in ("elevator", "aileron", "rudder")})
        band = _tolerance_band(self.exact, f.tolerance)
        if band:
            out["fgtrim_tolerance_band"] = band
            out["within_fgtrim_tolerance"] = {k: bool(abs(out[_KEY[k]]) <= v) for k, v in band.items()
                                              if _KEY.get(k) in out}
        return out

    def verdict(self) -> str:
        e = self.exact
        head = "EXACT" if self.converged else "NO EXACT TRIM"
        line = (f"verdict: {head}: {self.aircraft} {self.requirement.label} at {self.motion.speed_mps:g} m/s, "
                f"{self.motion.altitude_m:g} m; max residual {e.max_residual:.2e} (tolerance {TOL:g}), "
                f"{e.model_passes} model passes, {e.seconds * 1e3:.1f} ms")
        if not self.converged:
            line += f"; {self.reason}"
        if self.fgtrim is not None:
            ft = self.fgtrim.trim
            line += (f"; FGTrim {'converged' if ft.converged else 'failed'} in {ft.model_passes} passes, "
                     f"{self.fgtrim.seconds_uncounted * 1e3:.1f} ms")
            if self.fgtrim_holds is False:
                ratio = np.abs(self.fgtrim_in_exact.residual) / self.fgtrim.tolerance
                line += (f", but its answer is no trim with the engines settled and the FCS at rest (put into the "
                         f"exact model it leaves the {_AXES[int(np.argmax(ratio))]} residual at {ratio.max():.3g} "
                         "times FGTrim's own tolerance)")
        else:
            line += f"; FGTrim not compared ({self.fgtrim_note})"
        return line

    def to_summary(self) -> dict:
        return {"verdict": self.verdict(), "aircraft": self.aircraft, "motion": self.motion.to_summary(),
                "converged": self.converged, "reason": self.reason, "category": self.category,
                "exact": self.exact.to_summary(),
                "fcs_at_rest": not self.rest_reason, "fcs_rest_reason": self.rest_reason,
                "fcs_rest_check_passes": self.rest_passes,
                "fcs_rest_check_surface_motion_deg": dict(zip(_SURFACES, self.fcs_moved_deg.tolist())),
                "fcs_rest_check_seconds": REST_S,
                "closed_form_ifd": None if self.closed is None else self.closed.to_summary(),
                "closed_form_note": self.closed_note,
                "model_form_error_ifd_minus_exact": self.model_form_error(),
                "fgtrim": None if self.fgtrim is None else self.fgtrim.to_summary(), "fgtrim_note": self.fgtrim_note,
                "fgtrim_answer_in_exact_model": None if self.fgtrim_in_exact is None else {
                    "residual": dict(zip(_AXES, self.fgtrim_in_exact.residual.tolist())),
                    "within_fgtrim_tolerance": self.fgtrim_holds},
                "difference_fgtrim_minus_exact": self.fgtrim_differences(),
                "setup_seconds": self.setup_seconds, "identification_seconds": self.identification_seconds}


_AXES = ("udot", "vdot", "wdot", "pdot", "qdot", "rdot")
_KEY = {"alpha": "alpha_deg", "beta": "beta_deg", "mu": "phi_deg", "throttle": "throttle",
        "elevator": "elevator_cmd", "aileron": "aileron_cmd", "rudder": "rudder_cmd"}


def _pct(a: float, b: float) -> float:
    return 100.0 * (a - b) / b if b else math.nan


def _angle_diffs(alpha, beta, theta, phi, x: dict, ev: Evaluation) -> dict:
    return {"alpha_deg": math.degrees(alpha - x["alpha"]), "beta_deg": math.degrees(beta - x["beta"]),
            "theta_deg": math.degrees(theta - ev.euler_rad[1]), "phi_deg": math.degrees(phi - ev.euler_rad[0])}


def _tolerance_band(exact: ExactResult, tol_scaled: np.ndarray) -> dict:
    """How far each free unknown may move while every residual stays within FGTrim's tolerance (first order):
    ``sum_j |J^-1|_ij tol_j``, in the units of the differences (deg, normalised)."""
    J = exact.jacobian
    if not np.isfinite(J).all():
        return {}
    try:
        Jinv = np.linalg.inv(J)
    except np.linalg.LinAlgError:
        return {}
    band = np.abs(Jinv) @ np.asarray(tol_scaled)
    out = {}
    for name, b in zip(exact.free, band):
        out[name] = math.degrees(b) if name in ("alpha", "beta", "mu") else float(b)
    return out


def alpha_beyond_tables(ranges: dict, alpha_rad: float) -> str:
    """"" when alpha lies inside the aircraft's widest alpha breakpoints (or no table takes alpha), else why."""
    if "alpha" not in ranges:
        return ""
    lo, hi = ranges["alpha"]
    if lo - 1e-12 <= alpha_rad <= hi + 1e-12:
        return ""
    return (f"alpha {math.degrees(alpha_rad):.4g} deg beyond the aircraft's tables ({math.degrees(lo):.4g} to "
            f"{math.degrees(hi):.4g} deg: JSBSim holds every table at its last breakpoint there)")


def _seed(name: str, cond: Condition, req: Requirement, model: ExactModel, motion: Motion):
    """The identification (at the motion's climb and turn rate, as ``trim-compare``) and the closed form."""
    t0 = time.perf_counter()
    rate = -float(req.omega_W[2]) if motion.kind in ("coordinated-turn", "fgtrim-turn") else 0.0
    try:
        ident = identify(name, cond, gamma_rad=motion.climb_rad, turn_rate_radps=rate)
    except (IdentificationError, ProbeError) as exc:
        return None, None, f"no closed form: {exc}", time.perf_counter() - t0
    maps = {s: _deflection_map(model.fa, s) for s in _SURFACES}
    if model.glider:  # the IFD's steady state without thrust: its zero-thrust glide
        req = req.at_climb(ident.gamma_op_rad)
    cf = closed_form(ident, req, maps, model.fa.n_engines)
    if model.glider:
        cf = replace(cf, values={**cf.values, "throttle": 0.0, "gamma": ident.gamma_op_rad})
    as_flown = replace(req, constraint="beta", value_rad=cf.beta_rad)
    try:
        in_jsbsim = model.evaluate(as_flown, start_vector(model, as_flown, cf.values), settle=True)
    except ValueError as exc:
        return cf, None, f"the IFD state could not be put into JSBSim: {exc}", time.perf_counter() - t0
    return cf, in_jsbsim, "", time.perf_counter() - t0


def fgtrim_in_exact(model: ExactModel, req: Requirement, fg: FGTrimAnswer) -> Evaluation | None:
    """FGTrim's converged answer (alpha, beta, its Euler roll as the bank about the requirement's air velocity,
    throttle, commands) evaluated on the exact model as the exact trim is certified (engines settled, passes until
    stationary, an FCS that moves at zero time step marched to rest when the solve needed it); None when no bank
    gives FGTrim's roll."""
    t, v = fg.trim, fg.values
    mu = mu_for_roll(D @ req.v_air_W, t.alpha_rad, t.beta_rad, t.phi_rad)
    values = {"alpha": t.alpha_rad, "beta": t.beta_rad, "mu": mu, "throttle": t.throttle,
              **{k: v[k] for k in ("elevator", "aileron", "rudder")}}
    try:
        return model.evaluate(req, start_vector(model, req, values), settle=True)
    except ValueError:
        return None


def exact_trim(name: str, cond: Condition, motion: Motion, *, with_fgtrim: bool = True,
               with_seed: bool = True) -> TrimRun:
    """One exact trim of ``motion`` on the unmodified aircraft ``name`` (see the module docstring)."""
    if (motion.speed_mps, motion.altitude_m) != (cond.speed_mps, cond.altitude_m):
        raise ValueError(f"the motion flies {motion.speed_mps:g} m/s at {motion.altitude_m:g} m, the condition is "
                         f"{cond.speed_mps:g} m/s at {cond.altitude_m:g} m")
    t0 = time.perf_counter()
    with ForeignAircraft(name, flaps_norm=cond.flaps_norm, gear_down=cond.gear_down) as fa:
        model = ExactModel(fa, cond)
        req = motion.requirement(model.gravity_mps2())
        setup = time.perf_counter() - t0
        cf, cf_eval, note, t_id = (_seed(name, cond, req, model, motion) if with_seed
                                   else (None, None, "not asked for", 0.0))
        ex = solve_seeded(model, req, cf)
        beyond = alpha_beyond_tables(table_ranges(fa.source_dir / f"{fa.name}.xml"), ex.values["alpha"])
        if beyond and ex.converged:
            ex = replace(ex, converged=False, reason=beyond, category=ALPHA_BEYOND)
        drift, rest_passes = fcs_drift(model, req, ex.values) if ex.converged else (np.zeros(3), 0)
        why = comparable(req, motion.kind)
        fg, fg_in_exact = None, None
        if with_fgtrim and not why:
            turn = req.constraint == "euler-roll"
            v = ex.requirement.v_W  # a glider's: at the glide angle the exact trim found
            fg = fgtrim_answer(name, cond, gamma_rad=math.atan2(v[2], math.hypot(v[0], v[1])),
                               phi_rad=req.value_rad if turn else 0.0, mode="turn" if turn else "full")
            fg_in_exact = fgtrim_in_exact(model, ex.requirement, fg) if fg.trim.converged else None
        elif not with_fgtrim:
            why = "not asked for"
    rest = rest_reason(drift)
    return TrimRun(aircraft=name, motion=motion, requirement=ex.requirement, exact=ex, rest_reason=rest,
                   fcs_moved_deg=drift,
                   rest_passes=rest_passes, closed=cf, closed_in_jsbsim=cf_eval, closed_note=note, fgtrim=fg,
                   fgtrim_note=why, setup_seconds=setup, identification_seconds=t_id, fgtrim_in_exact=fg_in_exact,
                   category=FCS_MOVING if ex.converged and rest else ex.category)
