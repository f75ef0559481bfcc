"""The exact trim's start: the closed-form IFD (Steps 0-9 of Franchi and Gabellieri, "Geometric Inverse Flight
Dynamics on SO(3) and Application to Tethered Fixed-Wing Aircraft", arXiv 2602.17166, Sec. III-A) on the model
identified by probing (:mod:`ifd.jsbsim.stock.identify`), turned into the exact trim's unknowns.

The IFD is given the requirement's velocity, acceleration, jerk ``omega x a`` and external-force rate
``omega x f_ext`` (a path turning steadily with the body: exact for the steady motions), the wind, the identified
model's effective gravity and density, and the propeller's moment about the CG as the external moment of eq. 25,
iterated to the thrust's fixed point (as :func:`ifd.jsbsim.stock.steady.solve_steady`). Its attitude gives alpha, beta
and the wind-axis bank; its thrust the throttle (the identified thrust map); its deflections the commands (the
aircraft's command-to-position maps at the condition).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ifd.inverse.invert import invert
from ifd.jsbsim.stock.identify import Identification
from ifd.jsbsim.stock.probe import _SURFACES, _cmd_for
from ifd.numerics.frames import D
from .attitude import flow_angles
from .requirement import Requirement
from .residual import LIMITS, ExactModel
from .fcs_march import FcsMarch
from .solver import AT_LIMIT, FCS_MOVING, NO_TRIM, NOT_CONVERGED, THROTTLE_AT_1, ExactResult, solve, start_vector

_PROP_ITER = 6


@dataclass(frozen=True)
class ClosedForm:
    """The closed-form IFD's answer to one requirement, and the same as the exact trim's unknowns."""

    values: dict  # VARIABLES -> value (rad, normalised commands)
    alpha_rad: float
    beta_rad: float
    theta_rad: float
    phi_rad: float
    thrust_N: float
    u_rad: np.ndarray  # (delta_a, delta_e, delta_r) deflections
    feasible: bool
    reasons: tuple

    def to_summary(self) -> dict:
        return {"alpha_deg": math.degrees(self.alpha_rad), "beta_deg": math.degrees(self.beta_rad),
                "theta_deg": math.degrees(self.theta_rad), "phi_deg": math.degrees(self.phi_rad),
                "mu_deg": math.degrees(self.values["mu"]), "thrust_N": self.thrust_N,
                "throttle": self.values["throttle"], "aileron_deg": math.degrees(self.u_rad[0]),
                "elevator_deg": math.degrees(self.u_rad[1]), "rudder_deg": math.degrees(self.u_rad[2]),
                "elevator_cmd": self.values["elevator"], "aileron_cmd": self.values["aileron"],
                "rudder_cmd": self.values["rudder"], "feasible": self.feasible, "reasons": list(self.reasons)}


def closed_form(ident: Identification, req: Requirement, maps: dict, n_engines: int) -> ClosedForm:
    """The IFD on ``ident``'s model for ``req`` (see the module docstring); ``maps``: surface -> (commands,
    positions) of :func:`ifd.jsbsim.stock.probe._deflection_map`."""
    ac, prop = ident.aircraft, ident.propulsion
    tau = np.zeros((1, 3))
    omega = req.omega_W
    res = None
    for _ in range(_PROP_ITER):
        res = invert(ac, np.zeros(1), np.zeros((1, 3)), req.v_W[None], req.a_W[None], j_W=req.jerk_W()[None],
                     w_W=req.wind_W[None], w_dot_W=np.zeros((1, 3)), f_ext_W=req.f_ext_W[None],
                     f_ext_dot_W=np.cross(omega, req.f_ext_W)[None], rho=ident.rho_kgm3,
                     g=np.asarray(ident.g_W, dtype=float), tau_ext_B=tau, branches="physical")
        if not n_engines:
            break
        new = prop.moment_B(float(res.T[0]), res.omega_B[0])[None, :]
        done = np.abs(new - tau).max() <= 1e-12 * (1.0 + np.abs(new).max())
        tau = new
        if done:
            break
    R_NED_FRD = D @ res.R_W_B[0] @ D
    alpha, beta, mu = flow_angles(R_NED_FRD, D @ req.v_air_W)
    T = float(res.T[0])
    thr = prop.throttle_for(T) if n_engines else 0.0
    u = np.asarray(res.u[0], dtype=float)
    cmds = {s: _cmd_for(*maps[s], u[i]) for i, s in enumerate(_SURFACES)}
    values = {"alpha": alpha, "beta": beta, "mu": mu, "throttle": thr if math.isfinite(thr) else 1.0,
              "elevator": cmds["elevator"], "aileron": cmds["aileron"], "rudder": cmds["rudder"]}
    phi, theta = math.atan2(R_NED_FRD[2, 1], R_NED_FRD[2, 2]), -math.asin(max(-1.0, min(1.0, R_NED_FRD[2, 0])))
    reasons = tuple(res.reasons[0]) + (() if math.isfinite(thr) else ("thrust outside the identified thrust map",))
    return ClosedForm(values=values, alpha_rad=alpha, beta_rad=beta, theta_rad=theta, phi_rad=phi, thrust_N=T,
                      u_rad=u, feasible=bool(res.feasible[0]) and math.isfinite(thr), reasons=reasons)


#: Where the solver starts when there is no closed form (an identification that failed).
NEUTRAL = {"alpha": math.radians(3.0), "beta": 0.0, "mu": 0.0, "throttle": 0.6, "elevator": 0.0, "aileron": 0.0,
           "rudder": 0.0}


def start_from(cf: ClosedForm | None, req: Requirement) -> dict:
    """The solver's start: the closed form's answer (its beta where the Euler roll is held), every command the
    closed form puts at or beyond a stop moved to :data:`NEUTRAL`'s: at a stop the Jacobian may see nothing (a
    piston engine's thrust is flat near full throttle; a surface map that saturates), so a solve started there
    extrapolates from a column of zeros."""
    if cf is None:
        return dict(NEUTRAL)
    start = {**cf.values, "beta": cf.beta_rad} if req.constraint == "euler-roll" else dict(cf.values)
    for k, (lo, hi) in LIMITS.items():
        if k in start and not lo < start[k] < hi:
            start[k] = NEUTRAL[k]
    return start


def _marched(model: ExactModel, req: Requirement, cf: ClosedForm | None) -> ExactResult | None:
    """The solve once more with the FCS marched to rest at every evaluation (:mod:`ifd.jsbsim.exact.fcs_march`),
    from the closed form's start; None (and the march off again) when the FCS does not come to rest there."""
    model.fcs_march = march = FcsMarch(model)
    start = start_from(cf, req)
    try:
        model.evaluate(req, start_vector(model, req, start), settle=True)
    except ValueError:
        march.at_rest = False
    if not march.at_rest:
        model.fcs_march = None
        return None
    return solve(model, req, start)


def solve_seeded(model: ExactModel, req: Requirement, cf: ClosedForm | None) -> ExactResult:
    """:func:`_solve_seeded`; where it ends on a control's limit but its best point has an engine in a state the
    search itself may have led it to (:func:`_engine_doubt`), the reason says so and the category is 'not
    converged', not a limit."""
    ex = _solve_seeded(model, req, cf)
    doubt = _engine_doubt(model, ex) if ex.category in (AT_LIMIT, THROTTLE_AT_1) else ""
    return replace(ex, reason=f"{ex.reason} ({doubt})", category=NOT_CONVERGED) if doubt else ex


def _engine_doubt(model: ExactModel, ex: ExactResult) -> str:
    """Why the engines at an unconverged best point may not be the aircraft's steady state, or "". JSBSim's piston
    engine and propeller can have more than one steady RPM at a state, and the march settles on the one nearest the
    RPM it starts from: the search's path decides. Two marks of it: a propeller at 0 rpm even after the settling
    started its engine anew (:meth:`SteadyEngines.settle`), and a constant-speed propeller on its fine-pitch stop with
    negative thrust (windmilling). Seen on c310 level at 87.7 m/s, 1000 m, gear down: 'the throttle would need
    -0.68' while the aircraft decelerates at 0.37 g (at 75 m/s both engines had stopped: 'the throttle at its stop
    0'; started anew they give 'the throttle at its stop 1')."""
    if ex.converged or not model.fa.n_engines:
        return ""
    engines, e = model.engines, ex.evaluation.engines
    stopped = engines.stopped(e.get("propeller_rpm", []))
    blade = dict(zip(engines.blade_engines, e.get("blade_angle_deg", [])))
    windmilling = [g.engine for g in engines.governors if g.engine not in stopped and g.engine in blade
                   and blade[g.engine] <= g.pitch_min_deg + 1e-9 and ex.evaluation.thrust_N[g.engine] < 0.0]
    said = []
    if stopped:
        said.append(f"engine {', '.join(map(str, stopped))} stopped (0 rpm at the best point, also when started "
                    "anew)")
    if windmilling:
        said.append(f"engine {', '.join(map(str, windmilling))} windmilling on its fine-pitch stop with negative "
                    "thrust")
    if not said:
        return ""
    return ("; ".join(said) + ": JSBSim's engine and propeller have more than one steady RPM there and the search's "
            "path chose this one, so no limit of the aircraft is shown")


def _solve_seeded(model: ExactModel, req: Requirement, cf: ClosedForm | None) -> ExactResult:
    """The exact solve from the closed form's start and, when that does not converge, once more from the neutral
    start (the closed form may start on the wrong side of a kink or a stop). The converged one wins; else, where a
    residual moved at a fixed point (the FCS not at rest: then the other's stop is no evidence either), the solve
    with the FCS marched to rest at every evaluation when that gives an answer; else the one whose reason shows no
    trim exists, else the first; the passes and time of every solve are counted."""
    ex = solve(model, req, start_from(cf, req), command_columns=True)
    if ex.converged:
        return ex
    retry = ex if cf is None else solve(model, req, NEUTRAL, command_columns=True)
    tried = (ex,) if retry is ex else (ex, retry)
    if retry.converged:
        return replace(retry, **_cost(tried), reason=retry.reason + " (from a neutral start after the closed form's "
                       "start failed)")
    moving = [r for r in tried if r.category == FCS_MOVING]
    if moving:  # one solve saw the residual move at a fixed point: neither's other conclusion can be trusted
        others = "".join(f" (the other start: {r.reason})" for r in tried if r is not moving[0])
        marched = _marched(model, req, cf)
        if marched is not None and marched.category not in (FCS_MOVING, NOT_CONVERGED):
            return replace(marched, **_cost(tried + (marched,)), reason=marched.reason + " (with the FCS marched to "
                           f"rest at every evaluation: without, {moving[0].reason})")
        if marched is not None:
            others += f" (with the FCS marched to rest at every evaluation: {marched.reason})"
        return replace(moving[0], **_cost(tried + ((marched,) if marched else ())), reason=moving[0].reason + others)
    if retry.category in NO_TRIM and ex.category not in NO_TRIM:
        return replace(retry, **_cost(tried), reason=retry.reason + " (from a neutral start; from the closed form's: "
                       f"{ex.reason})")
    return replace(ex, **_cost(tried))


def _cost(results) -> dict:
    """The passes, time, evaluations and Jacobians of several solves of one problem, summed."""
    return {k: sum(getattr(r, k) for r in results) for k in ("model_passes", "seconds", "evaluations", "jacobians")}
