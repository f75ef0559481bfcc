"""The one place the fleet calls the exact trim (:func:`ifd.jsbsim.exact.exact_trim.exact_trim`), and how one of its
runs becomes columns of the fleet table.

One run solves one problem on the unmodified aircraft: the exact trim (from the closed-form IFD on the
identified model, a neutral start when that fails; alpha beyond the aircraft's tables and an FCS not at rest are
reasons, not numbers), the closed-form IFD itself, and FGTrim on the same problem when FGTrim has it (full trim
for straight flight, its turn mode for the Euler-roll turn). The exact solve's category says what its reason
means for the targets: ``converged``; ``no-trim`` when it shows that no trim exists inside the limits (the trim
needs a command beyond its stop -- the solver continues JSBSim's residual linearly past it and says how far --,
alpha beyond the aircraft's tables, the FCS not at rest, an engine that does not run as the aircraft loads);
``failed`` otherwise.

Agreement tolerances: FGTrim's own (1e-3 ft/s^2, 1e-4 rad/s^2) carried to each unknown through the exact trim's
Jacobian (``TrimRun.fgtrim_differences``: ``sum_j |J^-1|_ij tol_j``), and to theta through theta's first-order
dependence on those unknowns (:func:`ifd.jsbsim.exact.attitude.body_attitude`).
"""
from __future__ import annotations

import math

import numpy as np

from ifd.numerics.frames import D
from ..jsbsim.exact.attitude import body_attitude, mu_for_roll
from ..jsbsim.exact.residual import free_names
from ..jsbsim.exact.solver import NO_TRIM
from ..jsbsim.exact.exact_trim import Motion, TrimRun, exact_trim
from ifd.jsbsim.stock.probe import Condition
from .columns import variables
from .conditions import PairSpec

#: The exact solve's outcome categories (see the module docstring).
CATEGORIES = ("converged", "no-trim", "failed")
_SURF = ("aileron", "elevator", "rudder")


def motion_of(spec: PairSpec, constraint: str) -> Motion:
    """The exact trim's motion of a pair: straight (level or climbing) at zero sideslip, or the turn at its bank:
    coordinated (``beta0``) or FGTrim's (``euler-roll``), both at FGTrim's heading rate ``g tan(phi) / V``."""
    bank = math.radians(spec.bank_deg) if spec.bank_deg else None
    return Motion(spec.speed_mps, spec.altitude_m, climb_rad=math.radians(spec.climb_deg), bank_rad=bank,
                  constraint="euler-roll" if constraint == "euler-roll" else "beta")


def category(run: TrimRun) -> str:
    """converged / no-trim / failed (see the module docstring), from the run's typed category
    (:data:`ifd.jsbsim.exact.solver.CATEGORIES`), set where its reason was decided."""
    if run.converged:
        return "converged"
    return "no-trim" if run.category in NO_TRIM else "failed"


def _theta_band(run: TrimRun, band: dict) -> float:
    """theta's tolerance [deg]: ``sum_i |d theta / d x_i| band_i`` over the free unknowns."""
    req, ex = run.requirement, run.exact
    names = free_names(req.constraint)
    x = np.array([ex.values[k] for k in names])
    width = np.array([math.radians(band[k]) if k in ("alpha", "beta", "mu") else band[k] for k in names])

    def theta(xx):
        vals = dict(zip(names, xx))
        vals.setdefault("beta", req.value_rad)
        if "mu" not in vals:  # the Euler roll held: mu follows from it (the solver's own rule)
            vals["mu"] = mu_for_roll(D @ req.v_air_W, vals["alpha"], vals["beta"], req.value_rad)
        R = body_attitude(D @ req.v_air_W, vals["alpha"], vals["beta"], vals["mu"])
        return -math.asin(max(-1.0, min(1.0, R[2, 0])))

    h = 1e-7
    d = np.array([(theta(x + h * e) - theta(x - h * e)) / (2 * h) for e in np.eye(len(x))])
    return math.degrees(float(np.abs(d) @ width))


def exact_columns(run: TrimRun) -> dict:
    ex, ev = run.exact, run.exact.evaluation
    raw = np.asarray(ex.residual) * ev.scale
    v = ex.values
    row = {"exact_available": True, "exact_converged": bool(run.converged), "exact_category": category(run),
           "exact_reason_category": run.category, "exact_reason": run.reason, "exact_passes": int(ex.model_passes), "exact_s": float(ex.seconds),
           "exact_rest_passes": int(run.rest_passes),
           "exact_fcs_moved_deg": float(np.abs(run.fcs_moved_deg).max()) if ex.converged else math.nan}
    row.update(variables("exact", v["alpha"], v["beta"], ev.euler_rad[1], ev.euler_rad[0], v["throttle"],
                         float(np.sum(ev.thrust_N)), ev.surfaces_rad, raw[:3], raw[3:]))
    row.update({f"exact_{s}_cmd": v[s] for s in _SURF})
    return row


def fgtrim_columns(run: TrimRun) -> dict:
    if run.fgtrim is None:
        return {"fgtrim_problem": False, "fgtrim_reason": run.fgtrim_note}
    f, t = run.fgtrim, run.fgtrim.trim
    row = {"fgtrim_problem": True, "fgtrim_converged": bool(t.converged), "fgtrim_reason": t.reason,
           "fgtrim_mode": t.mode, "fgtrim_passes": int(t.model_passes), "fgtrim_s": float(f.seconds_uncounted)}
    if t.converged:  # a failed FGTrim puts the initial state back: its accelerations are not the trim's
        e = run.fgtrim_in_exact  # FGTrim's answer on the exact model (None: no bank gives its roll: taken as is)
        row["fgtrim_holds"] = run.fgtrim_holds is not False
        row["fgtrim_in_exact_ratio"] = math.nan if e is None else float(np.max(np.abs(e.residual) / f.tolerance))
        row.update(variables("fgtrim", t.alpha_rad, t.beta_rad, t.theta_rad, t.phi_rad, t.throttle, t.thrust_N,
                             t.u_rad, D @ t.v_dot_B, D @ t.omega_dot_B))
        row.update({f"fgtrim_{s}_cmd": f.values[s] for s in _SURF})
    d = run.fgtrim_differences()
    band = d.get("fgtrim_tolerance_band", {})
    if band:
        row.update({"tol_alpha": band["alpha"], "tol_theta": _theta_band(run, band), "tol_throttle": band["throttle"],
                    **{f"tol_{s}_cmd": band[s] for s in _SURF}})
    return row


def ifd_columns(run: TrimRun) -> dict:
    c = run.closed
    if c is None:
        return {"ifd_reason": run.closed_note}
    row = {"ifd_identified": True, "ifd_feasible": bool(c.feasible), "ifd_reason": "; ".join(c.reasons),
           "ident_s": float(run.identification_seconds)}
    row.update(variables("ifd", c.alpha_rad, c.beta_rad, c.theta_rad, c.phi_rad, c.values["throttle"], c.thrust_N,
                         c.u_rad))
    return row


def run_columns(spec: PairSpec, constraint: str) -> dict:
    """The exact trim of one row of a pair, as columns (the differences are the caller's)."""
    cond = Condition(spec.speed_mps, spec.altitude_m, gear_down=spec.gear_down)
    run = exact_trim(spec.folder, cond, motion_of(spec, constraint))
    row = {"turn_rate_radps": -float(run.requirement.omega_W[2])}
    row.update(exact_columns(run))
    row.update(fgtrim_columns(run))
    row.update(ifd_columns(run))
    return row
