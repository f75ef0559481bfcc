"""The exact feed-forward along a flown path: per control step, the attitude and controls at which the unmodified
JSBSim aircraft's own six accelerations equal the path's: the exact inverse along a path of ``ifd trajectory
--exact`` (:class:`ifd.jsbsim.exact.path.ExactPath`, the exact trim's residual, its solver behind it), started from
the closed-form IFD (Franchi and Gabellieri, arXiv 2602.17166, Sec. III-A, Steps 0-9 on the identified model).

The angular velocity and its rate are iterated with the exact attitude (:data:`SWEEPS` sweeps: at a control step
of 1/120 s one is enough). Measured on c172x (``fly_stock``, the exact feed-forward's flight): the tethered circle
(a twentieth of a lap) tracks with the same RMS position error to 5 digits as on the closed form's rates (0.01455 m),
a helix in a 5 m/s wind (a tenth of a lap) 0.20809 m against 0.20842 m; the iteration costs 8.2 against 4.2 model
passes a step on the circle and 127 against 101 on the helix (whose throttle crosses c172x's full-throttle kink).
The vectors of a sample are turned from the anchor's North-West-Up frame into the one at the aircraft (the exact
model flies at lat = lon = 0, heading as given).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ifd.jsbsim.bridge.units import FT_M
from ifd.jsbsim.exact.path import ExactPath, PathInput
from ifd.jsbsim.exact.residual import ExactModel
from ifd.jsbsim.exact.solver import TOL
from ifd.numerics.frames import D

#: Attitude <-> rate sweeps of the flight's feed-forward (its samples are a control step apart).
SWEEPS = 1


@dataclass(frozen=True)
class ExactAlong:
    """The exact state at every sample: attitude (anchor W), throttle and the pilot's commands, and the cost."""

    R_W_B: np.ndarray  # (N, 3, 3)
    throttle: np.ndarray  # (N,)
    commands: np.ndarray  # (N, 3) aileron, elevator, rudder (normalised, the FCS's pilot inputs)
    alpha_rad: np.ndarray
    max_residual: np.ndarray  # (N,) scaled, as the exact trim's
    converged: np.ndarray  # (N,) bool
    reasons: tuple  # the reason of every sample that did not converge (empty when all did)
    model_passes: int
    seconds: float
    last_sweep_change: float = 0.0  # the largest change of the unknowns in the last attitude <-> rate sweep
    categories: tuple = ()  # per sample: the exact solve's category (ifd.jsbsim.exact.solver.CATEGORIES)

    @property
    def unsolved_fraction(self) -> float:
        """The share of the samples without an exact solution within the tolerance."""
        return 1.0 - float(np.count_nonzero(self.converged)) / max(1, self.converged.size)

    def unsolved_by_category(self) -> dict:
        """Category -> samples, over the samples that did not converge (most first)."""
        counts: dict = {}
        for ok, c in zip(self.converged.tolist(), self.categories):
            if not ok:
                counts[c] = counts.get(c, 0) + 1
        return dict(sorted(counts.items(), key=lambda kv: -kv[1]))

    def unsolved_text(self) -> str:
        """``X % of the N samples (category at n, ...; first: REASON)``."""
        cats = ", ".join(f"{c} at {n}" for c, n in self.unsolved_by_category().items())
        return (f"{100 * self.unsolved_fraction:.1f} % of the {self.converged.size} samples ({cats}; first: "
                f"{self.reasons[0] if self.reasons else 'none'})")

    def to_summary(self) -> dict:
        return dict(samples=int(self.throttle.size), converged=int(np.count_nonzero(self.converged)),
                    unsolved_by_category=self.unsolved_by_category(),
                    max_residual=float(np.max(self.max_residual)), tolerance=TOL, model_passes=self.model_passes,
                    seconds=self.seconds, samples_per_s=self.throttle.size / self.seconds if self.seconds else None,
                    first_failure=self.reasons[0] if self.reasons else "", last_sweep_change=self.last_sweep_change,
                    method=f"the exact inverse along the path on JSBSim's own model (ifd trajectory --exact's), "
                           f"the rates iterated with the attitude ({SWEEPS} sweep)")


def local_rotation(br, p_W) -> tuple[np.ndarray, float]:
    """``(Q, h)``: the rotation from the anchor's W to North-West-Up at ``p_W`` and the height above sea level [m]."""
    _, _, h_ft, Tl = br.local_frame(p_W)
    return D @ Tl @ br.R_ECEF_W, h_ft * FT_M


def exact_along(model: ExactModel, ident, maps: dict, br, ff, f_ext_W: np.ndarray, progress=None) -> ExactAlong:
    """The exact state at every sample of ``ff`` (:class:`ifd.control.feedforward.FeedForward` on the identified model),
    with the external force ``f_ext_W`` (N, 3) (the tether) at each."""
    s, i = ff.sample, ff.ifd
    n = s.t.size
    out = _Along(n)
    p0, t0 = model.passes, time.perf_counter()
    path = ExactPath(model, ident.propulsion, maps, sweeps=SWEEPS)
    for k in range(n):
        Q, h = local_rotation(br, s.p_W[k])
        out.Q.append(Q)
        x = PathInput(t=float(s.t[k]), altitude_m=h, v_W=Q @ s.v_W[k], a_W=Q @ s.a_W[k], wind_W=Q @ ff.w_W[k],
                      f_ext_W=Q @ f_ext_W[k], R_W_B=Q @ i.R_W_B[k], omega_B=i.omega_B[k],
                      omega_dot_B=i.omega_dot_B[k], thrust_N=float(i.T[k]), u_rad=np.asarray(i.u[k], dtype=float))
        out.put_all(path.push(x), s.t)
        if progress is not None and k % max(1, n // 20) == 0:
            progress(k / n)
    out.put_all(path.finish(), s.t)
    return out.result(model.passes - p0, time.perf_counter() - t0)


class _Along:
    """The arrays of :class:`ExactAlong`, filled as the pipeline finishes samples."""

    def __init__(self, n: int):
        self.Q: list = []  # per sample: the anchor's W -> North-West-Up at the aircraft
        self.R, self.thr, self.cmd = np.empty((n, 3, 3)), np.empty(n), np.empty((n, 3))
        self.alpha, self.res, self.ok = np.empty(n), np.empty(n), np.zeros(n, bool)
        self.category = [""] * n
        self.reasons: list[str] = []
        self.change = 0.0

    def put_all(self, done, t: np.ndarray) -> None:
        for d in done:
            k, r, v = d.index, d.result, d.result.values
            self.R[k] = self.Q[k].T @ d.R_W_B
            self.thr[k], self.alpha[k] = v["throttle"], v["alpha"]
            self.cmd[k] = (v["aileron"], v["elevator"], v["rudder"])
            self.res[k], self.ok[k], self.category[k] = r.max_residual, r.converged, r.category
            self.change = max(self.change, d.changes[-1] if d.changes else 0.0)
            if not r.converged:
                self.reasons.append(f"sample {k} (t = {t[k]:.3g} s): {r.reason}")

    def result(self, passes: int, seconds: float) -> ExactAlong:
        return ExactAlong(R_W_B=self.R, throttle=self.thr, commands=self.cmd, alpha_rad=self.alpha,
                          max_residual=self.res, converged=self.ok, reasons=tuple(self.reasons),
                          model_passes=passes, seconds=seconds, last_sweep_change=self.change,
                          categories=tuple(self.category))
