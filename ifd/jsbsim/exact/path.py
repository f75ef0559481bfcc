"""The exact inverse along a path (inverse simulation on the unmodified JSBSim aircraft): at every sample the
attitude and the controls at which JSBSim's own six accelerations equal the path's (docs/exact.md, "Along a path").

Each sample is one :func:`ifd.jsbsim.exact.motions.trajectory_sample` on :class:`ExactModel`'s residual. The angular
velocity and acceleration the sample requires depend on the attitude history, so the attitude and the rates are
iterated to agreement, a fixed number of sweeps (:data:`SWEEPS`), sample by sample in the file's order:

* sweep 0: the rates of the closed-form IFD on the identified model (its own, analytic with jerk and snap
  columns); the start is the closed form of this sample plus the model-form error (exact minus closed form)
  carried linearly from the two samples before;
* sweep k: the rates of sweep k-1's exact attitudes (:mod:`ifd.jsbsim.exact.path_rates`: the IFD's rates turned by
  the correction, only the correction differenced), the start sweep k-1's answer of the same sample.

Sweeps 0 .. K-1 take one Newton step each (:func:`ifd.jsbsim.exact.path_solver.newton_step`: one evaluation, a
solver step's, not settled: one steady-state call for the engines and one pass more, since only the last sweep's
answer is certified; the rates and the attitude converge together, as Newton on the coupled problem with the rates
lagged one sweep); the last sweep is solved to the tolerance and certified
(:func:`~ifd.jsbsim.exact.path_solver.solve_near`, the trim's solver behind it). Every solve uses the Jacobian last
differenced along the path (the first sample's, by the trim's solver, or a later one's where the steps stalled). A
start farther than the Newton region is solved to the tolerance at any sweep.

Sweep k of sample i reads sweep k-1 of samples ``i - 4 .. i + 2``, so the samples stream through a pipeline with
a lag of ``2 SWEEPS`` samples (and 4 more for the error estimate of the differences): every sample is computed by
the same sequence of JSBSim evaluations whatever the chunks of the file, and the memory is that of a few dozen
samples. The change of the unknowns per sweep is kept (the measured convergence of the iteration).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ifd.jsbsim.stock.probe import _SURFACES, _cmd_for
from ifd.numerics.frames import D, wrap_angle
from .attitude import body_attitude, flow_angles
from .motions import trajectory_sample
from .path_rates import exact_rates, forget, richardson_error
from .path_solver import Step, newton_step, solve_near
from .residual import ExactModel
from .seed import NEUTRAL
from .requirement import Requirement
from .solver import TOL, ExactResult, solve, start_vector

#: Attitude <-> rate sweeps after the first solve (measured: the unknowns change by ~1e-6 rad in the first, below
#: 1e-12 by the third on the c172x helix; docs/exact.md).
SWEEPS = 3
#: Samples behind the newest before a finished sample is handed out (its error estimate reads i + 4).
_ERROR_LAG = 4
#: The intermediate sweeps take one Newton step while the latest last-sweep solve took at most this many
#: evaluations (two steps) on the carried Jacobian (and from the first sample's converged solve on, whose Jacobian is
#: differenced at its answer); else (a first solve that failed, a kink such as c172x's full-throttle manifold
#: pressure, a Jacobian gone stale) they are solved to the tolerance like the last.
_SMOOTH_EVALUATIONS = 2
#: Samples kept behind the oldest one still being solved (sweep k reads k-1 at i - 4).
_KEEP = 6


@dataclass(frozen=True)
class PathInput:
    """One sample as the exact inverse reads it: the path (W = North-West-Up), the altitude JSBSim flies it at,
    and the closed-form IFD's answer on the identified model (attitude, rates, thrust, deflections)."""

    t: float
    altitude_m: float
    v_W: np.ndarray
    a_W: np.ndarray
    wind_W: np.ndarray
    f_ext_W: np.ndarray
    R_W_B: np.ndarray
    omega_B: np.ndarray
    omega_dot_B: np.ndarray
    thrust_N: float
    u_rad: np.ndarray
    tau_ext_B: np.ndarray = field(default_factory=lambda: np.zeros(3))  # external moment about the CG, FLU [N m]


@dataclass(frozen=True)
class PathSample:
    """The exact answer at one sample: the last sweep's solve, its attitude and rates, and how it converged."""

    index: int
    result: ExactResult
    closed: dict  # the closed form's values (the start's base)
    R_W_B: np.ndarray
    omega_B: np.ndarray
    omega_dot_B: np.ndarray
    changes: tuple  # max |change| of the unknowns per sweep (rad, normalised commands)
    omega_error_radps: float  # Richardson estimate of the differencing error (NaN near the ends)
    omega_dot_error_radps2: float
    passes: int  # JSBSim model passes of every sweep of this sample


#: The output columns of :func:`exact_columns`, in order (``exact_*``, ``diff_*`` = closed form minus exact).
_VALUE_COLUMNS = (("exact_alpha_rad", "alpha"), ("exact_beta_rad", "beta"), ("exact_mu_rad", "mu"))
_COMMAND_COLUMNS = (("exact_throttle", "throttle"), ("exact_elevator_cmd", "elevator"),
                    ("exact_aileron_cmd", "aileron"), ("exact_rudder_cmd", "rudder"))
_DIFFERENCES = ("alpha", "mu", "throttle", "elevator", "aileron", "rudder")
_RESIDUALS = ("udot", "vdot", "wdot", "pdot", "qdot", "rdot")


def exact_columns(samples: list[PathSample]) -> dict:
    """The output columns of finished samples (``exact_*``, ``diff_*`` = closed form minus exact, residuals), each
    a list or an array with one entry per sample, in the output's order."""
    res = [s.result for s in samples]
    vals = [r.values for r in res]
    ev = [r.evaluation for r in res]
    out = {c: [v[k] for v in vals] for c, k in _VALUE_COLUMNS}
    euler = np.array([e.euler_rad for e in ev], dtype=float).reshape(-1, 3)
    out.update(exact_phi_rad=euler[:, 0], exact_theta_rad=euler[:, 1], exact_psi_rad=euler[:, 2])
    out.update({c: [v[k] for v in vals] for c, k in _COMMAND_COLUMNS})
    out["exact_thrust_N"] = [float(e.thrust_N.sum()) for e in ev]
    surfaces = np.array([e.surfaces_rad for e in ev], dtype=float).reshape(-1, 3)
    out.update({f"exact_delta_{s[0]}_rad": surfaces[:, k] for k, s in enumerate(_SURFACES)})
    R = np.array([s.R_W_B for s in samples], dtype=float).reshape(-1, 3, 3)
    out.update({f"exact_R_W_B_{i}{j}": R[:, i, j] for i in range(3) for j in range(3)})
    for name, attr in (("omega_B", "omega_B"), ("omega_dot_B", "omega_dot_B")):
        w = np.array([getattr(s, attr) for s in samples], dtype=float).reshape(-1, 3)
        out.update({f"exact_{name}_{a}": w[:, k] for k, a in enumerate("xyz")})
    for k in _DIFFERENCES:
        d = np.array([s.closed[k] for s in samples], dtype=float) - np.array([v[k] for v in vals], dtype=float)
        out[f"diff_{k}"] = wrap_angle(d) if k in ("alpha", "mu") else d
    r6 = np.array([r.residual for r in res], dtype=float).reshape(-1, 6)
    out.update({f"exact_residual_{a}": r6[:, k] for k, a in enumerate(_RESIDUALS)})
    out.update(exact_max_residual=[r.max_residual for r in res], exact_converged=[r.converged for r in res],
               exact_last_sweep_change=[s.changes[-1] if s.changes else math.nan for s in samples],
               exact_omega_error_radps=[s.omega_error_radps for s in samples],
               exact_omega_dot_error_radps2=[s.omega_dot_error_radps2 for s in samples],
               exact_model_passes=[s.passes for s in samples],
               exact_reason=["" if r.converged else r.reason for r in res])
    return out


def closed_values(model: ExactModel, prop, maps: dict, x: PathInput, v_air_NED: np.ndarray | None = None) -> dict:
    """The closed-form IFD's answer as the exact trim's unknowns (as :func:`ifd.jsbsim.exact.seed.closed_form`);
    ``v_air_NED``: the sample's air velocity in NED when the caller has it."""
    alpha, beta, mu = flow_angles(D @ x.R_W_B @ D, D @ (x.v_W - x.wind_W) if v_air_NED is None else v_air_NED)
    thr = prop.throttle_for(x.thrust_N) if model.fa.n_engines else 0.0
    vals = {"alpha": alpha, "beta": beta, "mu": mu, "throttle": thr if math.isfinite(thr) else 1.0}
    vals.update({s: _cmd_for(*maps[s], float(x.u_rad[k])) for k, s in enumerate(_SURFACES)})
    return vals


def attitude_W_B(req_v_air_W: np.ndarray, values: dict) -> np.ndarray:
    """``R_W_B`` (NWU <- FLU) of the exact unknowns in the given air velocity."""
    return _attitude_W_B(D @ req_v_air_W, values)


def _attitude_W_B(v_air_NED: np.ndarray, values: dict) -> np.ndarray:
    return D @ body_attitude(v_air_NED, values["alpha"], values["beta"], values["mu"]) @ D


class ExactPath:
    """The pipeline: :meth:`push` samples in order, :meth:`finish` at the end; each returns the samples finished
    (:class:`PathSample`, in order)."""

    def __init__(self, model: ExactModel, prop, maps: dict, sweeps: int = SWEEPS, tol: float = TOL,
                 whole_attitude: bool = False):
        self.model, self.prop, self.maps, self.sweeps, self.tol = model, prop, maps, sweeps, tol
        self.whole_attitude = whole_attitude  # the error estimate of the whole attitude's differences (below)
        self.inp: dict[int, PathInput] = {}
        self.t: dict[int, float] = {}
        self.v_air_NED: dict[int, np.ndarray] = {}
        self.closed: dict[int, dict] = {}
        self.req: dict[int, Requirement] = {}  # sweep 0's requirement (the IFD's rates); later sweeps turn its rates
        self.tau: dict[int, np.ndarray | None] = {}  # J^-1 tau_ext (FLU) of an external moment, None without one
        self.level: list[dict[int, ExactResult | Step]] = [dict() for _ in range(sweeps + 1)]  # Step: one Newton step
        self.x: list[dict[int, np.ndarray]] = [dict() for _ in range(sweeps + 1)]  # the free unknowns of level[k]
        self.R: list[dict[int, np.ndarray]] = [dict() for _ in range(sweeps + 1)]
        self.E: list[dict[int, np.ndarray]] = [dict() for _ in range(sweeps + 1)]
        self.memo: list[dict] = [dict() for _ in range(sweeps + 2)]  # the correction's rates per level (+ R's)
        self.rates: dict[int, tuple] = {}
        self.passes: dict[int, int] = {}
        self.evaluations = [0] * (sweeps + 1)  # the model's evaluations at each sweep (every sample's)
        self.changes: dict[int, list] = {}
        self.n = 0  # samples pushed
        self.next = [0] * (sweeps + 1)  # next sample to solve at each sweep
        self.emitted = 0
        self.final_n: int | None = None
        self.J: np.ndarray | None = None  # the Jacobian of the latest solve (Broyden-updated), carried along
        self.J_inv: np.ndarray | None = None  # its inverse (the intermediate sweeps' steps)
        self.J_inv_B = D @ model.J_inv @ D  # JSBSim's inverse inertia, FLU
        # the intermediate sweeps take one Newton step: the first solve converged (its Jacobian differenced at the
        # answer), then the last certified solve converged in Newton steps on the carried Jacobian
        self.smooth = False

    def push(self, x: PathInput) -> list[PathSample]:
        i = self.n
        self.inp[i], self.t[i], self.n = x, x.t, i + 1
        self.v_air_NED[i] = v = D @ (x.v_W - x.wind_W)
        self.closed[i] = closed_values(self.model, self.prop, self.maps, x, v)
        # an external moment tau adds J^-1 tau to JSBSim's angular acceleration: the same residual as the required
        # angular acceleration less J^-1 tau (the requirement carries a force only)
        tau = self.J_inv_B @ x.tau_ext_B if np.any(x.tau_ext_B) else None
        self.tau[i] = tau
        self.req[i] = trajectory_sample(x.altitude_m, x.v_W, x.a_W, x.R_W_B, x.omega_B,
                                        x.omega_dot_B if tau is None else x.omega_dot_B - tau,
                                        wind_W=x.wind_W, f_ext_W=x.f_ext_W)
        self._advance()
        return self._emit()

    def finish(self) -> list[PathSample]:
        self.final_n = self.n
        self._advance()
        return self._emit()

    # --- the sweeps ---------------------------------------------------------------------------------
    def _ready(self, k: int, i: int) -> bool:
        if i >= self.n:
            return False
        if k == 0:
            return True
        if self.final_n is not None:
            return self.next[k - 1] > min(i + 2, self.final_n - 1)
        return self.next[k - 1] > i + 2

    def _advance(self) -> None:
        for k in range(self.sweeps + 1):
            while self._ready(k, self.next[k]):
                self._solve(k, self.next[k])
                self.next[k] += 1

    def _solve(self, k: int, i: int) -> None:
        x = self.inp[i]
        if k == 0:
            req, start = self.req[i], self._predicted_start(i)
        else:
            n = self.final_n if self.final_n is not None and self.final_n <= i + 2 else i + 3
            omega, omega_dot = exact_rates(self.t, self.E[k - 1], x.omega_B, x.omega_dot_B, i, n,
                                           memo=self.memo[k - 1])
            if k == self.sweeps:
                self.rates[i] = (omega, omega_dot)
            R, tau = self.R[k - 1][i], self.tau[i]
            # as :func:`trajectory_sample`: the body rates carried to W by the sweep's attitude
            req = self.req[i].with_rates(R @ omega, R @ (omega_dot if tau is None else omega_dot - tau))
            start = self.x[k - 1][i]
        jac = self.J
        p0, e0 = self.model.passes, self.model.evaluations
        if jac is None:
            res = solve(self.model, req, self.level[k - 1][i].values if k else start, tol=self.tol)
        elif k < self.sweeps and self.smooth:
            res = newton_step(self.model, req, start, jac, tol=self.tol, inverse=self.J_inv)
        else:
            res = solve_near(self.model, req, start, jac, tol=self.tol)
        if jac is None and not res.converged and k == 0 and not res.reason.startswith("a control"):
            retry = solve(self.model, req, NEUTRAL, tol=self.tol)  # as ``ifd trim``: the other start
            res = retry if retry.converged else res
        if jac is None and k < self.sweeps:  # the first solve's Jacobian is differenced at (or near) its answer
            self.smooth = res.converged
        self.passes[i] = self.passes.get(i, 0) + self.model.passes - p0
        self.evaluations[k] += self.model.evaluations - e0
        xk = res.x if isinstance(res, Step) else start_vector(self.model, req, res.values)
        if k:
            self.changes.setdefault(i, []).append(float(np.abs(xk - start).max()))
        if k == self.sweeps:
            self.smooth = res.converged and res.evaluations <= _SMOOTH_EVALUATIONS and not res.jacobians
            if not k:
                self.rates[i] = (x.omega_B, x.omega_dot_B)
        if not isinstance(res, Step) and res.jacobians and np.isfinite(res.jacobian).all():
            self.J = res.jacobian  # differenced afresh: for every solve after this one
            try:
                self.J_inv = np.linalg.inv(self.J)
            except np.linalg.LinAlgError:
                self.J_inv = None
        self.level[k][i], self.x[k][i] = res, xk
        self.R[k][i] = _attitude_W_B(self.v_air_NED[i], res.values)
        self.E[k][i] = x.R_W_B.T @ self.R[k][i]

    def _predicted_start(self, i: int) -> dict:
        """Sweep 0's start: this sample's closed form plus the model-form error (exact minus closed form) carried
        linearly in time from the two samples before (one before: held; none: the closed form)."""
        cf = self.closed[i]
        prev = self.level[0].get(i - 1)
        if prev is None:
            return cf
        err1 = {key: prev.values[key] - self.closed[i - 1][key] for key in cf}
        before = self.level[0].get(i - 2)
        if before is None:
            return {key: cf[key] + err1[key] for key in cf}
        s = (self.inp[i].t - self.inp[i - 1].t) / (self.inp[i - 1].t - self.inp[i - 2].t)
        return {key: cf[key] + err1[key] + s * (err1[key] - (before.values[key] - self.closed[i - 2][key]))
                for key in cf}

    # --- finished samples -------------------------------------------------------------------------
    def _emit(self) -> list[PathSample]:
        out = []
        K = self.sweeps
        while self.emitted < self.next[K] and (self.next[K] > self.emitted + _ERROR_LAG or
                                                (self.final_n is not None and self.next[K] == self.final_n)):
            i = self.emitted
            n = self.final_n if self.final_n is not None else self.next[K]
            # the closed form's own rates differenced (no jerk and snap columns): the estimate of the whole
            # attitude's differences, vee(R^T R_dot); else of the correction's only
            e_w, e_wd = richardson_error(self.t, self.R[K] if self.whole_attitude else self.E[K], i, n,
                                         memo=self.memo[K + 1] if self.whole_attitude else self.memo[K])
            omega, omega_dot = self.rates[i]
            out.append(PathSample(index=i, result=self.level[K][i], closed=self.closed[i], R_W_B=self.R[K][i],
                                  omega_B=omega, omega_dot_B=omega_dot, changes=tuple(self.changes.get(i, ())),
                                  omega_error_radps=e_w, omega_dot_error_radps2=e_wd, passes=self.passes[i]))
            self.emitted += 1
            self._forget(i - _KEEP)
        return out

    def _forget(self, j: int) -> None:
        if j < 0:
            return
        for d in (self.inp, self.t, self.v_air_NED, self.closed, self.req, self.tau, self.rates, self.passes,
                  self.changes, *self.level, *self.x, *self.R, *self.E):
            d.pop(j, None)
        for memo in self.memo:
            forget(memo, j + 1)
