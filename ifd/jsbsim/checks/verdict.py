"""The verdict of ``ifd check``: each check of a :class:`~ifd.jsbsim.results.SuiteResult` against its tolerance
(the keys of a case file's ``[tolerances]`` section, docs/architecture.md), one :class:`Judgement` each.

* residuals: the general IFD's largest force / moment residual relative to ``m g`` / ``q S b`` (on the rotating
  Earth: after subtracting the rotating-Earth terms, which the IFD does not model);
* flight: the largest radius deviation at the finest time step [m];
* sign experiments: every one holds;
* turn trim: FGTrim converged at every grid point where the IFD's turn is feasible and not itself a JSBSim
  equilibrium (there a steady turn exists and the failure is FGTrim's own); wings level, JSBSim's alpha and thrust
  equal the IFD's within FGTrim's own tolerance; the IFD's turn put into JSBSim is an equilibrium within the
  residual tolerances (on JSBSim's rotating Earth neither holds: the IFD knows no Earth rotation, and the detail
  says so);
* the real aircraft (``jsbsim:NAME``): the exact state of the tethered circle on the unmodified aircraft, its six
  scaled residuals at 1e-9 (the closed form's model-form error beside it, information).
A part that raised fails its judgement with the reason. A judgement computed at a circle the IFD finds infeasible
(alpha beyond the polar's validity, ...) says so in its detail (:data:`BEYOND`): JSBSim evaluates the same
extrapolated model there, so the agreement is one of two implementations, not of the model with flight.
"""
from __future__ import annotations

import math

from ifd.jsbsim.results import Condition, Judgement, SuiteResult, TrimResiduals, Verdict

#: The ``[tolerances]`` keys ``ifd check`` uses.
KEYS = ("jsbsim_force_residual_rel", "jsbsim_moment_residual_rel", "flight_radius_error_m")

#: What a check computed at an infeasible flight condition says in its row.
BEYOND = "beyond validity: a consistency check, not a validation"


def condition(suite: SuiteResult) -> Condition:
    """The flight condition of the suite's circle as the IFD solved it at JSBSim's rho and g (check 1's circle)."""
    if suite.trim is None:
        why = suite.errors.get("trim_residuals") or suite.errors.get("bridge") or "no trim residuals"
        return Condition(None, why_unknown=f"the circle was not solved: {why}")
    sol = suite.trim.circle
    return Condition(bool(sol.feasible), tuple(sol.reasons), math.degrees(float(sol.alpha)))


def beyond(detail: str, cond: Condition | None) -> str:
    """``detail`` with :data:`BEYOND` and the reasons appended when ``cond`` is not feasible."""
    if cond is None or cond.feasible:
        return detail
    why = cond.why() if cond.feasible is False else cond.text()
    return f"{detail}; {BEYOND} ({why})" if detail else f"{BEYOND} ({why})"


def _failed(name: str, why: str) -> Judgement:
    return Judgement(name, None, None, "", False, f"not computed: {why}")


def _residuals(tr: TrimResiduals, tol: dict, cond: Condition) -> list[Judgement]:
    if tr.earth_terms is not None:
        f, m = tr.earth_terms.max_force_residual_minus_terms_rel, tr.earth_terms.max_moment_residual_minus_terms_rel
        how = "minus the rotating-Earth terms"
    else:
        f, m, how = tr.max_force_residual_rel, tr.max_moment_residual_rel, "general IFD"
    return [Judgement("residual force", f, tol["jsbsim_force_residual_rel"], "m g", f <= tol["jsbsim_force_residual_rel"],
                      beyond(f"{len(tr.residuals)} phases, {how}", cond)),
            Judgement("residual moment", m, tol["jsbsim_moment_residual_rel"], "q S b",
                      m <= tol["jsbsim_moment_residual_rel"], beyond(f"{len(tr.residuals)} phases, {how}", cond))]


def _explained(r, tol: dict) -> str:
    """Why FGTrim's failure at grid point ``r`` is no failure of the model, or "": where the IFD finds the same turn
    infeasible FGTrim's failure agrees with it; where the IFD's turn is a JSBSim equilibrium within the residual
    tolerances a steady turn exists, and the failure is FGTrim's own."""
    if r.ifd_infeasible:
        return f"the IFD finds the turn infeasible too ({r.ifd_infeasible})"
    f, m = r.ifd_turn_residual_force_rel, r.ifd_turn_residual_moment_rel
    if f is not None and f <= tol["jsbsim_force_residual_rel"] and m <= tol["jsbsim_moment_residual_rel"]:
        return (f"the IFD's turn holds in JSBSim ({f:.2g} m g, {m:.2g} q S b): a steady turn exists, FGTrim did "
                "not find it")
    return ""


def _turn_trim(rows, tol: dict, earth: bool) -> list[Judgement]:
    why = "; the IFD knows no Earth rotation, JSBSim's rotating Earth adds it" if earth else ""
    ok_rows = [r for r in rows if r.trim_ok]
    explained = {id(r): _explained(r, tol) for r in rows if not r.trim_ok}
    failed = [r for r in rows if not r.trim_ok and not explained[id(r)]]
    detail = "; ".join(r.trim_failure + (f", where {explained[id(r)]}" if explained[id(r)] else "")
                       for r in rows if not r.trim_ok)
    out = [Judgement("turn trim converged", float(len(failed)), 0.0,
                     "failed grid points that neither an infeasible IFD turn nor its JSBSim equilibrium explains",
                     not failed, detail)]
    level = [r for r in ok_rows if r.phi_cmd_deg == 0.0]
    if level:
        worst = max(level, key=lambda r: max(abs(r.d_alpha_deg) / r.tol_alpha_deg, abs(r.d_thrust_N) / r.tol_thrust_N))
        ratio = max(abs(worst.d_alpha_deg) / worst.tol_alpha_deg, abs(worst.d_thrust_N) / worst.tol_thrust_N)
        out.append(Judgement("turn trim wings level", ratio, 1.0, "x FGTrim tolerance", ratio <= 1.0,
                             f"V = {worst.speed_mps:g} m/s: d_alpha {worst.d_alpha_deg:.3g} deg, "
                             f"d_thrust {worst.d_thrust_N:.3g} N{why}"))
    judged = [r for r in rows if r.trim_ok or (not r.ifd_infeasible and r.ifd_turn_residual_force_rel is not None)]
    if judged:  # every feasible IFD turn, FGTrim's failures included: the like-for-like check
        f = max(r.ifd_turn_residual_force_rel for r in judged)
        m = max(r.ifd_turn_residual_moment_rel for r in judged)
        ok = f <= tol["jsbsim_force_residual_rel"] and m <= tol["jsbsim_moment_residual_rel"]
        out.append(Judgement("IFD turn in JSBSim", max(f, m), min(tol["jsbsim_force_residual_rel"],
                             tol["jsbsim_moment_residual_rel"]), "m g | q S b", ok,
                             f"force {f:.3g} m g, moment {m:.3g} q S b over {len(judged)} turns, each at beta = 0 "
                             f"in both models (the like-for-like check of the banked turns){why}"))
    return out


def judge(suite: SuiteResult, tol: dict) -> Verdict:
    """Every check of ``suite`` against ``tol`` (a dict with at least :data:`KEYS`)."""
    err = suite.errors
    cond = condition(suite)
    out: list[Judgement] = []
    if suite.trim is not None:
        out += _residuals(suite.trim, tol, cond)
    else:
        out.append(_failed("residuals", err.get("trim_residuals") or err.get("bridge", "?")))
    if suite.flight is not None:
        finest = min(suite.flight.runs, key=lambda r: r.dt_s)
        out.append(Judgement("flight radius", finest.max_radius_error_m, tol["flight_radius_error_m"], "m",
                             finest.max_radius_error_m <= tol["flight_radius_error_m"],
                             beyond(f"dt = {finest.dt_s:.6g} s, {finest.revolutions:g} revolutions", cond)))
    elif "flight_along_parallel" in err or "flight_bridge" in err:
        out.append(_failed("flight radius", err.get("flight_along_parallel") or err["flight_bridge"]))
    if suite.signs is not None:
        bad = [s.name for s in suite.signs if not s.ok]
        out.append(Judgement("sign experiments", float(len(bad)), 0.0, "failed", not bad,
                             "; ".join(bad) if bad else f"{len(suite.signs)} experiments"))
    else:
        out.append(_failed("sign experiments", err.get("sign_checks") or err.get("bridge", "?")))
    if suite.turn_trim is not None:
        if suite.turn_trim.rows:
            out += _turn_trim(suite.turn_trim.rows, tol, suite.planet.earth)
    else:
        out.append(_failed("turn trim", err.get("turn_trim_comparison") or err.get("bridge", "?")))
    if suite.real_aircraft is not None:
        out.append(real_aircraft_judgement(suite.real_aircraft))
    return Verdict(tuple(out))


def real_aircraft_judgement(rc) -> Judgement:
    """The tethered circle on the real aircraft: the exact state's six scaled residuals at the exact trim's
    tolerance (:mod:`ifd.jsbsim.exact.tether`); the closed form's model-form error is information, in the detail."""
    ex = rc.exact
    if ex is None:
        return _failed("real aircraft: exact tethered state", "not solved")
    detail = ex.what() if ex.exact.converged else f"{ex.what()}; {ex.exact.reason}"
    mfe = ex.model_form_error()
    if mfe:
        detail += ("; the closed form's model-form error (information): "
                   + ", ".join(f"{k} {mfe[k]:+.3g}" for k in ("alpha_deg", "bank_deg", "aileron_deg", "elevator_deg",
                                                             "rudder_deg", "throttle", "roll_accel_left_radps2",
                                                             "pitch_accel_left_radps2", "yaw_accel_left_radps2")
                              if k in mfe))
    return Judgement("real aircraft: exact tethered state", ex.max_residual, ex.tolerance, "scaled (g0 | qbar S b / I)",
                     ex.ok, detail)
