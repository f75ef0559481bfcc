"""FGTrim on the same problem as an exact trim, on its own copy of the UNMODIFIED aircraft (governors as shipped),
read in the exact trim's variables and scaling.

Same problem: straight flight, a climb or a descent is FGTrim's full trim (``FGTrim::SetMode``: beta stays at
the IC's 0, the Euler roll is its vdot axis), the exact trim's beta = 0; a turn at an Euler roll held is FGTrim's
turn mode (heading rate ``g tan(phi) / V``, beta free), the exact trim's euler-roll constraint with
:func:`ifd.jsbsim.exact.motions.fgtrim_turn`. Nothing else (a coordinated turn, a pull-up by kinematic load factor,
a tether) is a problem FGTrim solves: :func:`comparable` says why.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ifd.jsbsim.bridge.units import FT_M, LBF_N
from ifd.jsbsim.stock.probe import Condition
from ifd.jsbsim.stock.stock_fdm import TRIM_MODES, TRIM_TOL_FT_S2, TRIM_TOL_RAD_S2, ForeignAircraft
from ifd.jsbsim.stock.trim_vs_ifd import TrimResult, run_fgtrim, stock_aircraft
from ifd.numerics.frames import D
from .requirement import Requirement
from .residual import G0
from ifd.jsbsim.bridge.quiet_import import reraise_interrupt

#: FGTrim's own tolerances (FGTrimAxis) in SI: udot..wdot [m/s^2], pdot..rdot [rad/s^2].
FGTRIM_TOL_SI = np.array([TRIM_TOL_FT_S2 * FT_M] * 3 + [TRIM_TOL_RAD_S2] * 3)


@dataclass(frozen=True)
class FGTrimAnswer:
    """FGTrim's answer in the exact trim's variables: commands, residual scaled as the exact one."""

    trim: TrimResult
    values: dict  # alpha, beta, mu-less: phi, theta, throttle, elevator (pitch trim + elevator cmd), aileron, rudder
    residual: np.ndarray  # (6,) FRD, scaled as ExactModel's
    tolerance: np.ndarray  # (6,) FGTrim's tolerance in the same scaling
    seconds_uncounted: float  # the same trim again without the pass counter (its logger costs time)

    def to_summary(self) -> dict:
        return {"converged": self.trim.converged, "reason": self.trim.reason, "mode": self.trim.mode,
                "model_passes": self.trim.model_passes, "seconds": self.seconds_uncounted,
                "seconds_with_pass_counter": self.trim.seconds,
                "alpha_deg": math.degrees(self.trim.alpha_rad), "beta_deg": math.degrees(self.trim.beta_rad),
                "theta_deg": math.degrees(self.trim.theta_rad), "phi_deg": math.degrees(self.trim.phi_rad),
                "throttle": self.trim.throttle, "thrust_N": self.trim.thrust_N,
                "aileron_deg": math.degrees(self.trim.u_rad[0]), "elevator_deg": math.degrees(self.trim.u_rad[1]),
                "rudder_deg": math.degrees(self.trim.u_rad[2]), "elevator_cmd": self.values["elevator"],
                "aileron_cmd": self.values["aileron"], "rudder_cmd": self.values["rudder"],
                "residual": dict(zip(("udot", "vdot", "wdot", "pdot", "qdot", "rdot"), self.residual.tolist())),
                "tolerance_scaled": self.tolerance.tolist()}


def comparable(req: Requirement, motion: str) -> str:
    """"" when FGTrim solves this problem, else why not (one line)."""
    if motion in ("level", "climb", "descent") and req.constraint == "beta" and req.value_rad == 0.0:
        return ""
    if motion == "fgtrim-turn":
        return ""
    if motion == "coordinated-turn":
        return "FGTrim has no coordinated turn (its turn mode holds the Euler roll and lets beta free: " \
               "--constraint euler-roll compares it)"
    if motion == "pull-up":
        return "FGTrim's pull-up trims lift over weight (forces/load-factor), not the path's load factor"
    return f"FGTrim has no mode for a {req.label}"


def _scaled(fa: ForeignAircraft, v_dot_FLU, w_dot_FLU, S_m2: float, b_m: float, J_diag) -> tuple:
    qbar = fa.get("aero/qbar-psf") * LBF_N / FT_M ** 2
    scale = np.concatenate([np.full(3, G0), qbar * S_m2 * b_m / np.asarray(J_diag)])
    raw = np.concatenate([D @ np.asarray(v_dot_FLU), D @ np.asarray(w_dot_FLU)])
    return raw / scale, FGTRIM_TOL_SI / scale


def fgtrim_answer(name: str, cond: Condition, *, gamma_rad: float, phi_rad: float, mode: str) -> FGTrimAnswer:
    """FGTrim (``mode``: "full" or "turn") from its default start (:func:`ifd.jsbsim.stock.trim_vs_ifd.run_fgtrim`) on a
    fresh copy of the stock aircraft, then timed again from the same start without the pass counter."""
    with stock_aircraft(name, cond) as fa:
        tr = run_fgtrim(fa, cond, gamma_rad=gamma_rad, phi_rad=phi_rad, mode=mode)
        cmds = {"elevator": fa.get("fcs/elevator-cmd-norm") + fa.get("fcs/pitch-trim-cmd-norm"),
                "aileron": fa.get("fcs/aileron-cmd-norm"), "rudder": fa.get("fcs/rudder-cmd-norm")}
        mp = fa.mass_properties()
        res, tol = _scaled(fa, tr.v_dot_B, tr.omega_dot_B, mp.S_m2, mp.b_m, np.diag(mp.I_FRD_kgm2))
        seconds = fgtrim_seconds(fa, cond, gamma_rad=gamma_rad, phi_rad=phi_rad, mode=tr.mode)
    values = {"alpha": tr.alpha_rad, "beta": tr.beta_rad, "phi": tr.phi_rad, "theta": tr.theta_rad,
              "throttle": tr.throttle, **cmds}
    return FGTrimAnswer(trim=tr, values=values, residual=res, tolerance=tol, seconds_uncounted=seconds)


def fgtrim_seconds(fa: ForeignAircraft, cond: Condition, *, gamma_rad: float, phi_rad: float, mode: str) -> float:
    """FGTrim's wall time on ``fa`` (:func:`ifd.jsbsim.stock.trim_vs_ifd.stock_aircraft`) from run_fgtrim's default
    start, with JSBSim's logger as usual (no pass counter)."""
    fa.set_state(vt_mps=cond.speed_mps, altitude_m=cond.altitude_m, alpha_rad=0.0, theta_rad=gamma_rad,
                 phi_rad=phi_rad)
    fa.set_controls()
    fa.set_throttle(0.5)
    fa.set_flight_path(gamma_rad)
    fa.settle_engines()
    t0 = time.perf_counter()
    try:
        fa.fdm["simulation/do_simple_trim"] = TRIM_MODES[mode]
    except Exception as exc:  # noqa: BLE001 - jsbsim's TrimFailureError: the time is what is measured
        reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
        pass
    finally:
        fa.fdm.set_trim_status(True)
    seconds = time.perf_counter() - t0
    if not fa.engines_finite():  # a failed FGTrim can leave a piston engine NaN (ifd.jsbsim.stock.stock_fdm)
        fa.reload()
    return seconds
