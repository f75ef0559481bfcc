"""The exact trim's solver: Powell's hybrid method (MINPACK ``hybrj`` through ``scipy.optimize.root``) on the six
residuals of :mod:`ifd.jsbsim.exact.residual`, the Jacobian by forward differences of JSBSim runs.

Why this method: the system is square (six equations, six unknowns) and smooth near the solution, and every
residual costs four JSBSim model passes, so the Jacobian is what costs. ``hybrj`` asks for it once and then
keeps it current with Broyden's rank-one updates from the steps it takes anyway, asking again only when progress
stalls; its dogleg trust region keeps it safe far from the solution. Along a path the previous sample's Jacobian
can be passed in (``jacobian=``) and the first differences are saved too. A Levenberg-Marquardt
(``least_squares``) would difference the Jacobian at every iteration: about twice the passes here.

Converged: every one of the six scaled residuals within ``tol`` (1e-9) at a certified evaluation (the passes
repeated until JSBSim remembers nothing of the previous state, :meth:`ExactModel.evaluate`), and every command
inside its limits (:data:`ifd.jsbsim.exact.residual.LIMITS`). Otherwise the result says why.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .requirement import Requirement
from .residual import LIMITS, VARIABLES, Evaluation, ExactModel

#: Convergence: every scaled residual within this.
TOL = 1e-9
#: Forward-difference steps per unknown (rad, normalised commands).
FD_STEP = {"alpha": 1e-6, "beta": 1e-6, "mu": 1e-6, "throttle": 1e-6, "gamma": 1e-6, "elevator": 1e-6,
           "aileron": 1e-6, "rudder": 1e-6}
_MAX_EVALS = 60
#: Residual evaluations (each with its differenced Jacobian) of the bounded least squares after hybr ends beyond a stop.
_MAX_BOUNDED = 12
#: The solver stops once a residual is within this fraction of the tolerance; the certified evaluation follows.
STOP_FRACTION = 1e-2
#: ... and within this fraction when that residual is a certified one (settled: it is the certificate, the margin
#: only keeps the answer clear of the tolerance; the path solver's, every evaluation of which is certified).
SETTLED_STOP_FRACTION = 1e-1
#: Once the best residual is within this many tolerances, the solver's evaluations are certified ones (settled):
#: the step that ends inside the target is then the certificate itself, and the certification's evaluation is
#: saved (its passes cost about a third of an evaluation; a Newton step from 1e-7 ends near 1e-9, the next inside).
SETTLE_WITHIN = 100.0
#: hybrj's initial trust region (its ``factor``): small, so that the first steps do not leave the control limits.
FACTOR = 0.1
#: A linear continuation of the residual beyond a stop is believed up to this share of the control's range beyond
#: it (the throttle would need 1.03); farther, JSBSim's residual barely responds to the control at the stop (a piston
#: engine's full-throttle thrust is flat) and the reason says what the stop leaves, never the extrapolated number.
PLAUSIBLE_BEYOND = 2.0
#: Two certified evaluations at one point differing by more than this: a state of the aircraft's own moves at every
#: pass even at zero time step (Short_S23's boost integrator), so the residual is no function of the unknowns.
REPEAT_TOL = 1e-6

#: A best point that is no trim lies against a stop when within this share of the control's range of it (the
#: bounded least squares approaches a stop from inside, and near a flat stop it ends short of it: c172x in a
#: 20-degree climb, throttle 0.9933).
STOP_SHARE = 1e-2

# The reason categories (:attr:`ExactResult.category`), decided where the reason is.
CONVERGED = "converged"
AT_LIMIT = "control at limit"
THROTTLE_AT_1 = "throttle at 1"
ALPHA_BEYOND = "alpha beyond the tables"
FCS_MOVING = "FCS not at rest"
ENGINE_STOPPED = "engine does not run"
NOT_CONVERGED = "not converged"
CATEGORIES = (CONVERGED, AT_LIMIT, THROTTLE_AT_1, ALPHA_BEYOND, FCS_MOVING, ENGINE_STOPPED, NOT_CONVERGED)
#: The categories that show no trim exists inside the limits (with the FCS at rest).
NO_TRIM = frozenset({AT_LIMIT, THROTTLE_AT_1, ALPHA_BEYOND, FCS_MOVING, ENGINE_STOPPED})


@dataclass(frozen=True)
class ExactResult:
    """One exact trim: every unknown, the six residuals, the cost, and whether (or why not) it converged."""

    aircraft: str
    requirement: Requirement
    values: dict  # VARIABLES -> value at the last certified evaluation
    residual: np.ndarray  # (6,) scaled, FRD (udot, vdot, wdot, pdot, qdot, rdot)
    evaluation: Evaluation
    converged: bool
    reason: str
    model_passes: int
    evaluations: int
    jacobians: int  # Jacobians differenced
    seconds: float
    jacobian: np.ndarray  # (6, 6) d residual / d free unknowns at the end (for the next sample of a path)
    free: tuple = ()  # the names of the free unknowns, the Jacobian's columns
    category: str = ""  # one of CATEGORIES, set with the reason (left empty: converged or not converged)

    def __post_init__(self):
        if not self.category:
            object.__setattr__(self, "category", CONVERGED if self.converged else NOT_CONVERGED)

    @property
    def max_residual(self) -> float:
        return float(np.abs(self.residual).max())

    def to_summary(self) -> dict:
        v, e = self.values, self.evaluation
        phi, theta, psi = e.euler_rad
        return {"aircraft": self.aircraft, "requirement": self.requirement.to_summary(),
                "converged": self.converged, "reason": self.reason,
                "category": self.category, "alpha_deg": math.degrees(v["alpha"]), "beta_deg": math.degrees(v["beta"]),
                "mu_deg": math.degrees(v["mu"]), "phi_deg": math.degrees(phi), "theta_deg": math.degrees(theta),
                "psi_deg": math.degrees(psi), "throttle": v["throttle"], "elevator_cmd": v["elevator"],
                "aileron_cmd": v["aileron"], "rudder_cmd": v["rudder"],
                "gamma_deg": math.degrees(math.atan2(self.requirement.v_W[2], math.hypot(*self.requirement.v_W[:2]))),
                "aileron_deg": math.degrees(e.surfaces_rad[0]), "elevator_deg": math.degrees(e.surfaces_rad[1]),
                "rudder_deg": math.degrees(e.surfaces_rad[2]), "thrust_N": float(e.thrust_N.sum()),
                "thrust_per_engine_N": e.thrust_N.tolist(), "engines": e.engines,
                "residual": dict(zip(("udot", "vdot", "wdot", "pdot", "qdot", "rdot"), self.residual.tolist())),
                "residual_scale": dict(zip(("udot", "vdot", "wdot", "pdot", "qdot", "rdot"), e.scale.tolist())),
                "residual_units": "udot..wdot over g0 = 9.80665 m/s^2; pdot..rdot over qbar S b / I_axis",
                "tolerance": TOL, "max_residual": self.max_residual, "model_passes": self.model_passes,
                "evaluations": self.evaluations, "jacobians": self.jacobians, "seconds": self.seconds}


def start_vector(model: ExactModel, req: Requirement, values: dict) -> np.ndarray:
    """The free unknowns (:meth:`ExactModel.free_names` order) of a full set of values (a seed or a previous
    sample; a glider's ``gamma`` from the requirement's velocity when the values have none)."""
    vals = dict(values)
    if model.glider and "gamma" not in vals:
        vals["gamma"] = math.atan2(req.v_W[2], math.hypot(req.v_W[0], req.v_W[1]))
    return np.array([float(vals[k]) for k in model.free_names(req)])


def _outside_limits(needed: dict, at: dict, stops: tuple, ev: Evaluation) -> tuple[str, str]:
    """Why the best point inside the limits (``at``, ``ev``) is no trim: the controls on their stops (``stops``),
    each with what hybr's linear continuation of the residual beyond the stop needs (``needed``) when that is
    within :data:`PLAUSIBLE_BEYOND` of the range, and the residual left; the category: the throttle on 1 is
    ``THROTTLE_AT_1``, any other stop ``AT_LIMIT``. A farther need is no number (JSBSim's residual barely responds
    to the control at its stop there: a piston engine's thrust is flat near full throttle)."""
    bad, cat = [], AT_LIMIT
    for k in stops:
        lo, hi = LIMITS[k]
        stop = hi if at[k] >= 0.5 * (lo + hi) else lo
        cat = THROTTLE_AT_1 if (k == "throttle" and stop == hi) else cat
        v = needed.get(k, stop)
        if (v - stop) * (1 if stop == hi else -1) > 0 and abs(v - stop) <= PLAUSIBLE_BEYOND * (hi - lo):
            bad.append(f"the {k} would need {v:.6g} (its stop {stop:g}; JSBSim's residual continued linearly "
                       "beyond it)")
        else:
            where = "at" if abs(at[k] - stop) <= 1e-9 * (hi - lo) else f"against ({at[k]:.9g} at the best point)"
            bad.append(f"the {k} {where} its stop {stop:g} (JSBSim's residual barely responds to it there: no "
                       "plausible continuation beyond the stop)")
    worst = int(np.argmax(np.abs(ev.residual)))
    left = f"; the best point inside the limits leaves the {_AXES[worst]} residual {ev.residual[worst]:.3e}"
    return "; ".join(bad) + left, cat


_AXES = ("udot", "vdot", "wdot", "pdot", "qdot", "rdot")


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    """Two points of unknowns equal bit for bit (asked at every evaluation: ``np.array_equal`` costs ten times)."""
    return a.tobytes() == b.tobytes()


class _Done(Exception):
    """Raised from inside the solver once a residual is far enough inside the tolerance to certify."""


class _Counted:
    """The residual and its differenced Jacobian for scipy, every evaluation kept (the last is what was solved)."""

    def __init__(self, model: ExactModel, req: Requirement, jacobian, command_columns: bool = False):
        self.model, self.req = model, req
        self.names = model.free_names(req)
        self.steps = np.array([FD_STEP[k] for k in self.names])
        self.given = None if jacobian is None else np.array(jacobian, dtype=float)
        self.jacobians = 0
        self.command_columns = command_columns
        self.last = None
        self.settled = False
        self.best = None
        self.J = None
        self.J_x = None
        self.centre = None  # (x, settled evaluation) at the centre of the last differenced Jacobian
        self.failed = ""
        self.start_drift = 0.0
        self.stop = 0.0
        self.tol = TOL
        self.lo = np.array([LIMITS.get(k, (-np.inf, np.inf))[0] for k in self.names])
        self.hi = np.array([LIMITS.get(k, (-np.inf, np.inf))[1] for k in self.names])

    def at_stop(self, x, share: float = 0.0) -> tuple:
        """The names of the unknowns of ``x`` that sit on a stop (within ``share`` of their range)."""
        x = np.asarray(x, dtype=float)
        return tuple(k for k, v, lo, hi in zip(self.names, x, self.lo, self.hi)
                     if k in LIMITS and (v <= lo + share * (hi - lo) or v >= hi - share * (hi - lo)))

    def clip(self, x) -> np.ndarray:
        return np.minimum(np.maximum(np.asarray(x, dtype=float), self.lo), self.hi)

    def _at(self, xc, settle: bool):
        """The evaluation at a point inside the limits (the last one again when asked twice)."""
        if self.last is not None and _same(xc, self.last[0]) and (self.settled or not settle):
            return self.last[1]  # hybrj asks again for the point it has just evaluated
        settle = settle or self.last is None  # the start remembers whatever ran before: settled
        ev = self.model.evaluate(self.req, xc, settle=settle)
        if self.last is None:
            self.start_drift = ev.drift
        self.last, self.settled = (xc, ev), settle
        return ev

    def fun(self, x, settle: bool = False):
        """The residual; beyond a control's limit (where JSBSim holds the control) it is continued linearly with
        the last Jacobian, so that the solver sees how far beyond the limit the trim lies."""
        x = np.array(x, dtype=float)
        xc = self.clip(x)
        settle = settle or (self.best is not None and self.best[2] <= SETTLE_WITHIN * self.tol)
        try:
            if self.centre is not None and _same(xc, self.centre[0]):
                ev = self.centre[1]  # scipy evaluates x0 before hybrj does: the Jacobian's centre, settled
            else:
                ev = self._at(xc, settle)
        except ValueError as exc:  # no attitude with the held roll: push the solver back
            self.failed = str(exc)
            return np.full(6, 1e6)
        beyond = x - xc
        r = ev.residual + (self.J @ beyond if self.J is not None and beyond.any() else 0.0)
        size = float(np.abs(r).max())
        if self.best is None or size < self.best[2]:
            self.best = (x, ev, size)
        if not beyond.any() and (size <= self.stop or (self.settled and self.last[1] is ev and
                                                        size <= SETTLED_STOP_FRACTION * self.tol)):
            raise _Done()
        return r

    def jac(self, x):
        if self.given is not None:
            J, self.given = self.given, None
            self.J, self.J_x = J, np.array(x, dtype=float)
            return J
        x = np.array(x, dtype=float)
        if self.J is not None and _same(x, self.J_x):
            return self.J  # scipy checks the Jacobian's shape at x0 before hybrj asks for it there
        xc = self.clip(x)  # the Jacobian of the continuation beyond a limit is the one at the limit
        centre = self._at(xc, True)  # free of JSBSim's memory of a distant trial point, like the columns
        self.centre, f0 = (xc, centre), centre.residual
        J = np.empty((6, len(x)))
        # the commands first, at the state f0 left in JSBSim (two passes each, the throttle last: it moves the
        # engines), then the attitude (a full evaluation each)
        cmds = [j for k in ("elevator", "aileron", "rudder", "throttle") for j, n in enumerate(self.names) if n == k
                and self.command_columns]
        for j in cmds + [j for j in range(len(x)) if j not in cmds]:
            h = self.steps[j] if xc[j] + self.steps[j] <= self.hi[j] else -self.steps[j]  # inward at a limit
            xp = xc.copy()
            xp[j] += h
            ev = self.model.evaluate_commands(self.req, xp) if j in cmds else self._at(xp, False)
            J[:, j] = (ev.residual - f0) / h
        self.jacobians += 1
        self.J, self.J_x = J, x
        return J


def solve(model: ExactModel, req: Requirement, start: dict, *, jacobian=None, tol: float = TOL,
          max_evals: int = _MAX_EVALS, command_columns: bool = False) -> ExactResult:
    """The exact trim of ``req`` on ``model`` from ``start`` (full values: the closed-form IFD's answer, or the
    previous sample's :attr:`ExactResult.values`); ``jacobian``: the previous sample's, to save the first
    differences. ``command_columns``: the Jacobian's command columns by two passes each
    (:meth:`ExactModel.evaluate_commands`: ~20 % of a trim's time saved; the columns carry JSBSim's memory of the
    centre point, 1e-4 to 4e-4 of their size on c172x, so a Jacobian kept for a whole path, as the path solver
    keeps it, is differenced the full way)."""
    from scipy.optimize import root  # heavy (0.8 s): imported where an exact solve starts

    t0 = time.perf_counter()
    p0, e0 = model.passes, model.evaluations
    c = _Counted(model, req, jacobian, command_columns)
    x0 = c.clip(start_vector(model, req, start))
    c.stop, c.tol = STOP_FRACTION * tol, tol
    try:
        sol = root(c.fun, x0, jac=c.jac, method="hybr",
                   options={"xtol": 1e-15, "maxfev": max_evals, "factor": FACTOR})
        message = " ".join(str(sol.message).split())
    except _Done:
        message = "stopped inside the tolerance"
    x_best = c.best[0] if c.best is not None else x0
    needed = x_best
    x_best = c.clip(x_best)
    if not np.array_equal(needed, x_best) or c.at_stop(x_best):  # a stop: the best point inside the limits instead
        x_best = _bounded(c, x_best, tol)
    # certified: no memory of the previous evaluation (the last evaluation again when it was a settled one there,
    # as a start already inside the tolerance is)
    ev = c._at(x_best, True) if c.last is not None and c.settled and np.array_equal(c.last[0], x_best) else \
        model.evaluate(req, x_best, settle=True)
    # near the solution a Newton step with the last Jacobian finishes what the trust region left
    for _ in range(3):
        if ev.max_abs <= tol or c.J is None or c.at_stop(x_best):
            break
        try:
            step = np.linalg.solve(c.J, -ev.residual)
        except np.linalg.LinAlgError:
            break
        if not np.array_equal(c.clip(x_best + step), x_best + step):
            break
        trial = model.evaluate(req, x_best + step, settle=True)
        if not trial.max_abs < ev.max_abs:
            break
        x_best, ev = x_best + step, trial
    converged = ev.max_abs <= tol
    stops = c.at_stop(x_best, STOP_SHARE) if not converged else ()
    limits, category = _outside_limits(dict(zip(c.names, needed)), dict(zip(c.names, x_best)), stops, ev) \
        if stops else ("", "")
    reason, category = _reason(converged, ev, limits, message, c, tol), (CONVERGED if converged else category)
    if not converged:
        moved = _unrepeatable(model, req, x_best, ev, c)
        if moved > REPEAT_TOL:  # the residual is no function of the unknowns: nothing above means anything
            reason, category = _moving_reason(moved, model.moving_states(req, x_best)), FCS_MOVING
    category = category or NOT_CONVERGED
    if not np.isfinite(ev.residual).all():  # no limit, no FCS state can be read from an undefined model
        reason, category = _undefined_reason(ev), NOT_CONVERGED
    J = c.J if c.J is not None else np.full((6, 6), np.nan)
    return ExactResult(aircraft=model.name, requirement=model.flown(req, x_best), values=ev.values, residual=ev.residual, evaluation=ev,
                       converged=converged, reason=reason, model_passes=model.passes - p0,
                       evaluations=model.evaluations - e0, jacobians=c.jacobians,
                       seconds=time.perf_counter() - t0, jacobian=J, free=c.names,
                       category=category)


def _undefined_reason(ev: Evaluation) -> str:
    """The reason of a best point where JSBSim's residual is not finite."""
    bad = ", ".join(f"{a} {r}" for a, r in zip(_AXES, ev.residual.tolist()) if not math.isfinite(r))
    return (f"not converged: JSBSim's accelerations are not finite at the best point ({bad}): its model is "
            "undefined there (a table or a formula beyond its range), so neither a trim nor a limit can be read "
            "from it")


def _moving_reason(moved: float, states: list) -> str:
    """The reason of a residual that moves at a fixed point, with what moved (:meth:`ExactModel.moving_states`)."""
    what = (", ".join(f"{name} by {change:+.3g}" for name, change in states) if states else
            "no control position or engine thrust among them")
    return (f"FCS not at rest: JSBSim's residual at one state and one set of commands moves by {moved:.3g} (scaled) "
            "between two passes or two certified evaluations, so a state of the aircraft's own moves at every pass, "
            "even at zero time step (an FCS integrator, an engine's or a gas cell's slow state), and the residual is "
            f"no function of the unknowns; what moved between two evaluations at the best point: {what}; no trim "
            "with that state at rest was found")


def _unrepeatable(model: ExactModel, req: Requirement, x_best: np.ndarray, ev: Evaluation, c: _Counted) -> float:
    """How far JSBSim's residual moved at one point (scaled): two certified evaluations at the best point, and the
    start's last settling pass against the one before (a moving state is seen there before the solve has moved it
    onto a clip: Short_S23's boost integrator ends clipped after a few hundred passes)."""
    moved = float(np.abs(model.evaluate(req, x_best, settle=True).residual - ev.residual).max())
    return max(moved, c.start_drift)


def _bounded(c: _Counted, x: np.ndarray, tol: float) -> np.ndarray:
    """Where hybr's best point lies beyond a stop (the residual continued linearly past it): the best point inside
    the limits, by a bounded least squares (``scipy.optimize.least_squares``, trust-region reflective, the same
    differenced Jacobian) from the clipped point. A trim inside the limits that the continuation hid is found
    there (its residual within the tolerance); else the point is where the stop leaves the least residual."""
    from scipy.optimize import least_squares  # heavy: imported where it is needed

    lo, hi = c.lo, c.hi
    finite = np.isfinite(lo) & np.isfinite(hi)
    margin = np.where(finite, 1e-9 * np.where(finite, hi - lo, 0.0), 0.0)
    inside = np.minimum(np.maximum(x, lo + margin), hi - margin)  # trf starts strictly inside
    jac = lambda z: c.jac(np.asarray(z, dtype=float))  # noqa: E731
    c.best = None
    try:
        least_squares(c.fun, inside, jac=jac, bounds=(lo, hi), method="trf", x_scale="jac", ftol=1e-15, xtol=1e-15,
                      gtol=1e-15, max_nfev=_MAX_BOUNDED)
    except _Done:
        pass
    return c.clip(c.best[0]) if c.best is not None else x


def _reason(converged: bool, ev: Evaluation, limits: str, message: str, c: _Counted, tol: float) -> str:
    if converged:
        return f"all six residuals within {tol:g}, every command inside its limits"
    if limits:
        return f"a control at its limit: {limits}"
    if c.failed:
        return c.failed
    worst = int(np.argmax(np.abs(ev.residual)))
    axis = _AXES[worst]
    return (f"not converged: {axis} residual {ev.residual[worst]:.3e} > {tol:g} after {c.jacobians} Jacobians "
            f"({message})")


__all__ = ["ExactResult", "solve", "start_vector", "TOL", "VARIABLES", "CATEGORIES", "NO_TRIM"]
