"""The exact solve of one sample of a path, started next to its answer: Newton steps with the Jacobian carried
along the path, kept current by Broyden's rank-one update, every evaluation certified; the exact trim's solver
(:func:`ifd.jsbsim.exact.solver.solve`) when that does not converge.

Along a path consecutive samples (and consecutive attitude <-> rate sweeps of one sample) differ little, so the
start (the previous sweep's answer, or the closed form plus the model-form error carried from the samples before)
is within a small fraction of the solution and the Jacobian of the samples before is close to this one: a Newton
step on it leaves a residual of the order of the start's times the Jacobian's relative error (measured on the
c172x helix: 7e-7 -> 1e-9 -> 1e-12). The trim's solver would spend Powell's trust-region bookkeeping (and scipy's
overhead, about as much as an evaluation here) on a problem that needs none.

Each point is evaluated settled (:meth:`ExactModel.evaluate` with ``settle=True``: JSBSim's memory of the previous
evaluation repeated away), so every evaluation is a certified one and the answer is the first inside the target,
``STOP_FRACTION * tol`` (the criterion is the trim's, unchanged: every scaled residual within ``tol``, every
command inside its limits). Broyden's ("good") update ``J += (dr - J dx) dx^T / (dx . dx)`` uses each step
taken inside a solve (it is not carried to the next: updates from steps of 1e-10 carry JSBSim's noise, and on
the helix the next sample's first step then left 1e-2 of its residual instead of 2e-3). A step that does not
cut the largest residual tenfold has the Jacobian differenced afresh at the best point (once a solve; that one
is carried along the path); a second such step, or one that leaves a command's limits, hands the sample to the
trim's solver, from the best point and with the current Jacobian (it reports a control at its limit).

:func:`newton_step` is an intermediate sweep's: one evaluation and one step, not certified (the last sweep is).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from .requirement import Requirement
from .residual import LIMITS, Evaluation, ExactModel
from .solver import FD_STEP, TOL, ExactResult, _reason, solve, start_vector

#: Newton steps at most before the trim's solver takes over.
MAX_STEPS = 4
#: A step must bring the largest residual below this fraction of the last, else the Jacobian is differenced
#: afresh (once a solve) or the trim's solver takes over.
MIN_REDUCTION = 0.1
#: An intermediate sweep takes one step from a start whose largest residual is within this (the Newton region
#: measured on c172x: a step leaves 1e-3 of it); from farther it is solved to the tolerance.
ONE_STEP_RESIDUAL = 1e-4
#: A solve stops once every residual is within this fraction of the tolerance (the trim's solver: 1e-2). Every
#: evaluation here is certified, so the margin is only what keeps the sweeps' changes measurable: at 1e-1 the last
#: sweep of the c172x helix still starts inside it (change 0), and most last sweeps save their second evaluation
#: (scripts/bench_exact_path.py 200: 32.0 -> 29.5 passes a sample, largest residual 5.6e-11).
STOP_FRACTION = 0.1


@dataclass(frozen=True)
class Step:
    """One Newton step of an intermediate attitude <-> rate sweep: the unknowns after it (full values, and the free
    ones ``x`` in the order of ``free``), the Jacobian it used, the free unknowns' names and the largest scaled
    residual at its start."""

    values: dict
    jacobian: np.ndarray
    free: tuple
    start_residual: float
    x: np.ndarray


@lru_cache(maxsize=None)
def _limits(names: tuple) -> tuple[np.ndarray, np.ndarray]:
    lo = np.array([LIMITS.get(k, (-np.inf, np.inf))[0] for k in names])
    hi = np.array([LIMITS.get(k, (-np.inf, np.inf))[1] for k in names])
    lo.setflags(write=False)
    hi.setflags(write=False)
    return lo, hi


def _start(model: ExactModel, req: Requirement, start, names: tuple) -> np.ndarray:
    """The start's free unknowns (``start``: full values, or already the free unknowns) inside the limits."""
    lo, hi = _limits(names)
    x = start if isinstance(start, np.ndarray) else start_vector(model, req, start)
    return np.minimum(np.maximum(x, lo), hi)


def newton_step(model: ExactModel, req: Requirement, start, jacobian: np.ndarray, *, tol: float = TOL,
                inverse: np.ndarray | None = None) -> Step | ExactResult:
    """An intermediate sweep: one evaluation at ``start`` (full values, or the free unknowns), a solver step's, not
    settled (only the last sweep's answer is certified), and the Newton step with ``jacobian`` (none when the start
    is already inside the target; ``inverse``: the Jacobian's inverse, when the caller keeps it); a start outside
    the Newton region is solved (:func:`solve_near`)."""
    names = model.free_names(req)
    x = _start(model, req, start, names)
    t0, p0, e0 = time.perf_counter(), model.passes, model.evaluations
    ev = model.evaluate(req, x)
    worst = ev.max_abs
    if worst > ONE_STEP_RESIDUAL:
        return _converge(model, req, x, ev, np.array(jacobian, dtype=float), names, tol, (t0, p0, e0))
    if worst > STOP_FRACTION * tol:
        lo, hi = _limits(names)
        if inverse is not None:
            x = np.minimum(np.maximum(x - inverse @ ev.residual, lo), hi)
        else:
            try:
                x = np.minimum(np.maximum(x + np.linalg.solve(jacobian, -ev.residual), lo), hi)
            except np.linalg.LinAlgError:
                pass
    return Step(values=model.full_values(req, x), jacobian=jacobian, free=names, start_residual=worst, x=x)


def solve_near(model: ExactModel, req: Requirement, start, jacobian: np.ndarray, *,
               tol: float = TOL) -> ExactResult:
    """The exact solve of ``req`` from ``start`` (full values, or the free unknowns) with ``jacobian`` (its columns
    :meth:`ExactModel.free_names`): Newton-Broyden steps (module docstring), then :func:`solve` if needed."""
    names = model.free_names(req)
    x = _start(model, req, start, names)
    t0, p0, e0 = time.perf_counter(), model.passes, model.evaluations
    ev = model.evaluate(req, x, settle=True)
    return _converge(model, req, x, ev, np.array(jacobian, dtype=float), names, tol, (t0, p0, e0))


def _converge(model: ExactModel, req: Requirement, x: np.ndarray, ev: Evaluation, J: np.ndarray, names: tuple,
              tol: float, since: tuple) -> ExactResult:
    """Newton-Broyden steps from the evaluated ``x`` until the target; the trim's solver if they stall."""
    lo, hi = _limits(names)
    fresh = 0  # Jacobians differenced in this solve
    for _ in range(MAX_STEPS + 1):
        if ev.max_abs <= STOP_FRACTION * tol:
            break
        try:
            dx = np.linalg.solve(J, -ev.residual)
        except np.linalg.LinAlgError:
            dx = np.full(len(x), np.nan)
        x_new = x + dx
        trial = None
        if np.all(x_new >= lo) and np.all(x_new <= hi) and np.all(np.isfinite(x_new)):  # else: at a limit
            try:
                trial = model.evaluate(req, x_new, settle=True)
            except ValueError:  # no attitude with the held roll there
                trial = None
        reduced = trial is not None and trial.max_abs <= MIN_REDUCTION * ev.max_abs
        if reduced:
            J = J + np.outer(trial.residual - ev.residual - J @ dx, dx) / float(dx @ dx)
        if trial is not None and trial.max_abs < ev.max_abs:
            x, ev = x_new, trial
        if not reduced:
            if fresh:
                break
            J, fresh = jacobian_at(model, req, x, ev, names), 1
    t0, p0, e0 = since
    if ev.max_abs <= tol:  # inside the target, or stalled inside the tolerance (JSBSim's own floor)
        return ExactResult(aircraft=model.name, requirement=model.flown(req, x), values=ev.values,
                           residual=ev.residual, evaluation=ev, converged=True,
                           reason=_reason(True, ev, "", "", None, tol), model_passes=model.passes - p0,
                           evaluations=model.evaluations - e0, jacobians=fresh, seconds=time.perf_counter() - t0,
                           jacobian=J, free=names)
    held = {k: v for k, v in ev.values.items() if k not in names}  # the constraint's held unknown as it was
    res = solve(model, req, {**dict(zip(names, x)), **held}, jacobian=J, tol=tol)
    return replace(res, model_passes=model.passes - p0, evaluations=model.evaluations - e0,
                   jacobians=res.jacobians + fresh, seconds=time.perf_counter() - t0)


def jacobian_at(model: ExactModel, req: Requirement, x: np.ndarray, ev: Evaluation, names: tuple) -> np.ndarray:
    """Forward differences of the residual at the settled evaluation ``ev`` at ``x`` (the trim solver's steps,
    inward at a limit; the columns not settled, as the trim solver's: settled ones cost 30 % more passes on the
    c172x paths for no fewer steps)."""
    _, hi = _limits(names)
    J = np.empty((6, len(x)))
    for j, name in enumerate(names):
        h = FD_STEP[name] if x[j] + FD_STEP[name] <= hi[j] else -FD_STEP[name]
        xp = x.copy()
        xp[j] += h
        J[:, j] = (model.evaluate(req, xp).residual - ev.residual) / h
    return J
