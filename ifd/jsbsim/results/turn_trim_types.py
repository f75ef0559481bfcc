"""Result types of check 3: FGTrim's turn trim beside the IFD coordinated turn (eta = 0)."""
from __future__ import annotations

from dataclasses import dataclass, fields


@dataclass(frozen=True)
class TurnTrimRow:
    """FGTrim mode 5 (turn) at one grid point beside the IFD coordinated turn at the same speed and turn rate.

    ``speed_mps`` [m/s] and ``phi_cmd_deg`` [deg]: the grid point; ``trim_failure``: why FGTrim failed (then every
    other field is None). ``*_jsbsim``: JSBSim's trimmed Euler roll/pitch, sideslip, alpha [deg] and thrust [N];
    ``*_ifd``: the IFD's wind-axis bank mu, Euler roll, alpha [deg] and thrust [N]; ``mu_classical_deg``:
    ``atan(V^2/(g r))``; ``radius_m`` (None: straight flight) and ``psidot_rad_s`` [rad/s]: the turn;
    ``d_alpha_deg``/``d_thrust_N``: JSBSim minus IFD; ``deflections_deg_*``: (aileron, elevator, rudder) [deg];
    ``trim_residual_*``: FGTrim's residual derivatives in JSBSim units (FRD, ft/s^2 and rad/s^2);
    ``tol_alpha_deg``/``tol_thrust_N``: FGTrim's tolerance converted into alpha and thrust (first order, through
    JSBSim's longitudinal Jacobian: :func:`ifd.jsbsim.checks.turn_trim.tolerance_band`);
    ``ifd_turn_residual_*_rel``: the IFD turn put into JSBSim, residual relative to m g and q S b;
    ``ifd_infeasible``: where FGTrim failed, why the IFD finds the same turn infeasible ("" where it is feasible).
    """

    speed_mps: float
    phi_cmd_deg: float
    trim_failure: str | None = None
    radius_m: float | None = None
    psidot_rad_s: float | None = None
    phi_deg_jsbsim: float | None = None
    beta_deg_jsbsim: float | None = None
    alpha_deg_jsbsim: float | None = None
    theta_deg_jsbsim: float | None = None
    thrust_N_jsbsim: float | None = None
    mu_deg_ifd: float | None = None
    phi_deg_ifd: float | None = None
    alpha_deg_ifd: float | None = None
    thrust_N_ifd: float | None = None
    mu_classical_deg: float | None = None
    d_alpha_deg: float | None = None
    d_thrust_N: float | None = None
    deflections_deg_jsbsim: tuple[float, ...] | None = None
    deflections_deg_ifd: tuple[float, ...] | None = None
    trim_residual_accel_ft_s2: tuple[float, ...] | None = None
    trim_residual_angacc_rad_s2: tuple[float, ...] | None = None
    tol_alpha_deg: float | None = None
    tol_thrust_N: float | None = None
    ifd_turn_residual_force_rel: float | None = None
    ifd_turn_residual_moment_rel: float | None = None
    ifd_infeasible: str | None = None  # where FGTrim failed: the IFD's reasons the turn is infeasible ("" feasible)

    @property
    def trim_ok(self) -> bool:
        return self.trim_failure is None

    def to_summary(self) -> dict:
        out = dict(speed_mps=self.speed_mps, phi_cmd_deg=self.phi_cmd_deg, trim_ok=self.trim_ok)
        if not self.trim_ok:
            out["trim_failure"] = self.trim_failure
            out["ifd_infeasible"] = self.ifd_infeasible
            return out
        for f in fields(self)[3:]:  # every field after the grid point and trim_failure, in declaration order
            if f.name == "ifd_infeasible":  # a failed trim's only
                continue
            v = getattr(self, f.name)
            out[f.name] = list(v) if isinstance(v, tuple) else v
        return out


@dataclass(frozen=True)
class TurnTrim:
    """Check 3 (eta = 0): the turn-trim grid; ``accel_ft_s2`` / ``angacc_rad_s2``: FGTrim's own tolerance on
    udot..wdot and pdot..rdot (JSBSim units, as JSBSim states it)."""

    rows: tuple[TurnTrimRow, ...]
    accel_ft_s2: float
    angacc_rad_s2: float
    source: str = "FGTrimAxis.h DEFAULT_TOLERANCE"

    @property
    def failures(self) -> list[str]:
        return [r.trim_failure for r in self.rows if not r.trim_ok]

    def tolerance_summary(self) -> dict:
        return dict(accel_ft_s2=self.accel_ft_s2, angacc_rad_s2=self.angacc_rad_s2, source=self.source)
