"""Typed results of the JSBSim cross-check, one frozen dataclass per idea, from where they are computed to where
they are printed (issue 10). Every type has ``to_summary()``: the JSON content of ``ifd check --json`` (and of the
report's summary), with the same keys and values as before the types existed (see docs/architecture.md).

Frames and units: SI inside; body vectors in FLU (``B``), world vectors in NWU (``W``); angles in the JSON in degrees
where the key says ``_deg``. The few JSBSim-unit values (FGTrim's own tolerance and residuals, ft/s^2) say so in
their names.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def _floats(x) -> list[float]:
    return [float(v) for v in np.asarray(x, dtype=float).reshape(-1)]


# --- check 1: residuals ------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class PhaseResidual:
    """JSBSim's six state derivatives at one phase of the circle (FLU body axes, SI).

    ``phase_deg``: the phase psi along the circle [deg]; ``force_N = m v_dot_B`` [N] and ``moment_Nm =
    I_B omega_dot_B`` [N m] (zero for an equilibrium); ``v_dot_B_mps2 = force_N / m`` [m/s^2] and
    ``omega_dot_B_radps2 = I_B^-1 moment_Nm`` [rad/s^2], the derivatives themselves (FLU).
    """

    phase_deg: float
    force_N: np.ndarray
    moment_Nm: np.ndarray
    v_dot_B_mps2: np.ndarray
    omega_dot_B_radps2: np.ndarray

    def to_summary(self) -> dict:
        a, w = self.v_dot_B_mps2, self.omega_dot_B_radps2
        return dict(phase_deg=self.phase_deg, udot=float(a[0]), vdot=float(a[1]), wdot=float(a[2]),
                    pdot=float(w[0]), qdot=float(w[1]), rdot=float(w[2]),
                    force_N=_floats(self.force_N), moment_Nm=_floats(self.moment_Nm))


@dataclass(frozen=True)
class ResidualSeries:
    """The residuals of ONE IFD solution at every phase, with their largest vector norms.

    ``max_force_residual_N`` [N] / ``max_moment_residual_Nm`` [N m]: largest |force| / |moment| over the phases;
    ``*_rel``: the same relative to ``m g`` and ``q S b``; ``note``: which IFD solution this is.
    """

    max_force_residual_N: float
    max_moment_residual_Nm: float
    max_force_residual_rel: float
    max_moment_residual_rel: float
    residuals: tuple[PhaseResidual, ...]
    note: str

    def to_summary(self) -> dict:
        return dict(max_force_residual_N=self.max_force_residual_N,
                    max_moment_residual_Nm=self.max_moment_residual_Nm,
                    max_force_residual_rel=self.max_force_residual_rel,
                    max_moment_residual_rel=self.max_moment_residual_rel,
                    residuals=[r.to_summary() for r in self.residuals], note=self.note)


@dataclass(frozen=True)
class EarthTermsRow:
    """The rotating-Earth terms at one phase (FLU, SI): ``force_N`` [N] and ``moment_Nm`` [N m] JSBSim adds
    (Coriolis, centrifugal, ECEF-rate terms), and the residual minus those terms (``*_minus_terms_*``)."""

    phase_deg: float
    force_N: np.ndarray
    moment_Nm: np.ndarray
    force_minus_terms_N: np.ndarray
    moment_minus_terms_Nm: np.ndarray

    def to_summary(self) -> dict:
        return dict(phase_deg=self.phase_deg, force_N=_floats(self.force_N), moment_Nm=_floats(self.moment_Nm),
                    force_minus_terms_N=_floats(self.force_minus_terms_N),
                    moment_minus_terms_Nm=_floats(self.moment_minus_terms_Nm))


EARTH_TERMS_NOTE = ("JSBSim's rotating WGS84 Earth: Coriolis and centrifugal terms (and the ECEF-rate terms of the "
                    "rotational equation) are what the residual shows; subtracting them leaves rounding")


@dataclass(frozen=True)
class EarthTerms:
    """The rotating-Earth terms along the circle; ``max_*_rel`` are largest norms over the phases relative to
    ``m g`` (forces) and ``q S b`` (moments): of the terms themselves and of the residual minus the terms."""

    rows: tuple[EarthTermsRow, ...]
    max_terms_force_rel: float
    max_terms_moment_rel: float
    max_force_residual_minus_terms_rel: float
    max_moment_residual_minus_terms_rel: float
    note: str = EARTH_TERMS_NOTE

    def to_summary(self) -> dict:
        return dict(rows=[r.to_summary() for r in self.rows], max_terms_force_rel=self.max_terms_force_rel,
                    max_terms_moment_rel=self.max_terms_moment_rel,
                    max_force_residual_minus_terms_rel=self.max_force_residual_minus_terms_rel,
                    max_moment_residual_minus_terms_rel=self.max_moment_residual_minus_terms_rel, note=self.note)


RESIDUAL_AXES = "FLU body axes; udot..wdot = force residual / m, pdot..rdot = I_B^-1 moment residual"
CLOSED_FORM_NOTE = ("Sec. IV closed form, uniform gravity -|g| e3: misses the tilt of JSBSim's gravity towards the "
                    "planet's centre (~r/R_planet)")
EXACT_NOTE = "general IFD (invert, Steps 0-9) with JSBSim's gravity vector at the aircraft"


@dataclass(frozen=True)
class TrimResiduals:
    """Check 1: the IFD's steady circle put into JSBSim at N phases (JSBSim's derivatives as residuals).

    ``circle``: the circle solved at JSBSim's rho and |g| (:class:`ifd.parallel.ParallelSolution`);
    ``rho_kgm3`` [kg/m^3] and ``g_mps2`` [m/s^2]: what JSBSim reads on the circle; ``force_scale_N = m g`` [N],
    ``moment_scale_Nm = q S b`` [N m]; ``closed_form`` / ``exact``: the residuals of the Sec. IV closed form and of
    the general IFD with JSBSim's gravity vector; ``gravity_tilt_rad``: largest angle of JSBSim's gravity from
    -e3 [rad], ``gravity_tilt_expected_rad``: ``atan(r / R_planet)`` (None on the rotating Earth);
    ``saturated_controls``: controls the closed form clips; ``earth_terms``: the rotating-Earth terms (None on the
    sphere); ``position_quantum_m``: one ulp of the anchor's ECEF x coordinate [m].
    """

    circle: object
    rho_kgm3: float
    g_mps2: float
    force_scale_N: float
    moment_scale_Nm: float
    closed_form: ResidualSeries
    exact: ResidualSeries
    gravity_tilt_rad: float
    gravity_tilt_expected_rad: float | None
    saturated_controls: tuple[str, ...]
    earth_terms: EarthTerms | None
    position_quantum_m: float

    @property
    def max_force_residual_rel(self) -> float:
        return self.exact.max_force_residual_rel

    @property
    def max_moment_residual_rel(self) -> float:
        return self.exact.max_moment_residual_rel

    @property
    def residuals(self) -> tuple[PhaseResidual, ...]:
        return self.exact.residuals

    @property
    def saturation_note(self) -> str:
        if not self.saturated_controls:
            return ""
        return (f"{', '.join(self.saturated_controls)} clipped at the deflection limit: the moment residual is the "
                "moment the clipped deflection cannot give (the IFD says so in its verdict)")

    @property
    def limit(self) -> str:
        return ("exact figure: floating-point rounding (~1e-14, unit factors are exact); it needs rho and the gravity "
                "vector read at each phase, since JSBSim's position is quantised (one ulp of the ECEF radius, "
                f"{self.position_quantum_m:.2g} m here) and rho changes by ~1e-4/m. "
                "Closed-form figure: the tilt of JSBSim's gravity towards the planet's centre, r/R_planet")

    def to_summary(self) -> dict:
        return dict(
            saturated_controls=list(self.saturated_controls), saturation_note=self.saturation_note,
            earth_terms=self.earth_terms.to_summary() if self.earth_terms is not None else None,
            circle=circle_summary(self.circle), rho_kgm3=self.rho_kgm3, g_mps2=self.g_mps2,
            force_scale_N=self.force_scale_N, moment_scale_Nm=self.moment_scale_Nm,
            gravity_tilt_rad=self.gravity_tilt_rad, gravity_tilt_expected_rad=self.gravity_tilt_expected_rad,
            residual_axes=RESIDUAL_AXES, closed_form=self.closed_form.to_summary(), exact=self.exact.to_summary(),
            max_force_residual_rel=self.max_force_residual_rel, max_moment_residual_rel=self.max_moment_residual_rel,
            residuals=[r.to_summary() for r in self.residuals], limit=self.limit)


def circle_summary(sol) -> dict:
    """The JSON of a :class:`ifd.parallel.ParallelSolution` (the one call site of its summary method)."""
    return sol.to_dict()


@dataclass(frozen=True)
class ResidualSweep:
    """Check 1 over a sweep of tensions: one :class:`TrimResiduals` per tension ``F_ext`` [N]."""

    tensions_N: tuple[float, ...]
    results: tuple[TrimResiduals, ...]

    def to_summary(self) -> list[dict]:
        return [{"F_ext_N": F, "max_force_residual_rel": tr.max_force_residual_rel,
                 "max_moment_residual_rel": tr.max_moment_residual_rel,
                 "max_force_residual_N": tr.exact.max_force_residual_N,
                 "max_moment_residual_Nm": tr.exact.max_moment_residual_Nm,
                 "closed_form_force_rel": tr.closed_form.max_force_residual_rel}
                for F, tr in zip(self.tensions_N, self.results)]


@dataclass(frozen=True)
class BranchResidual:
    """One branch of the circle's balance (eq. 37) and, for ``T >= 0``, its residuals in JSBSim.

    ``alpha_deg`` [deg] and ``thrust_N`` [N]: the branch's root; ``picked``: the branch the solver keeps;
    ``max_*_residual_rel`` (relative to m g and q S b), ``saturated`` (a deflection beyond its limit),
    ``deflections_deg`` (aileron, elevator, rudder, FLU signs) and ``alpha_ifd_deg`` at the last phase: only for
    ``positive_thrust`` branches (None otherwise).
    """

    alpha_deg: float
    thrust_N: float
    positive_thrust: bool
    in_validity: bool
    picked: bool
    max_force_residual_rel: float | None = None
    max_moment_residual_rel: float | None = None
    saturated: bool | None = None
    deflections_deg: tuple[float, ...] | None = None
    alpha_ifd_deg: float | None = None

    def to_summary(self) -> dict:
        out = dict(alpha_deg=self.alpha_deg, thrust_N=self.thrust_N, positive_thrust=self.positive_thrust,
                   in_validity=self.in_validity, picked=self.picked)
        if self.positive_thrust:
            out.update(max_force_residual_rel=self.max_force_residual_rel,
                       max_moment_residual_rel=self.max_moment_residual_rel, saturated=self.saturated,
                       deflections_deg=list(self.deflections_deg), alpha_ifd_deg=self.alpha_ifd_deg)
        return out


@dataclass(frozen=True)
class BranchResiduals:
    """Every positive-thrust branch of the circle at tension ``F_ext_N`` [N], followed at ``points`` phases;
    ``polar``: the polar's description (``Polar.describe()``)."""

    F_ext_N: float
    points: int
    polar: dict
    branches: tuple[BranchResidual, ...]

    def to_summary(self) -> dict:
        return dict(F_ext_N=self.F_ext_N, points=self.points, polar=self.polar,
                    branches=[b.to_summary() for b in self.branches])


# --- check 2: flight and modes -----------------------------------------------------------------------------------

@dataclass(frozen=True)
class FlightSeries:
    """The sampled deviation from the IFD circle during one flight: time ``t_s`` [s]; radius, height and
    tether-length errors [m]; speed error [m/s]; wind-axis bank and alpha errors and sideslip [deg]."""

    t_s: tuple[float, ...]
    radius_err_m: tuple[float, ...]
    height_err_m: tuple[float, ...]
    speed_err_mps: tuple[float, ...]
    bank_err_deg: tuple[float, ...]
    alpha_err_deg: tuple[float, ...]
    beta_deg: tuple[float, ...]
    tether_len_err_m: tuple[float, ...]

    KEYS = ("t_s", "radius_err_m", "height_err_m", "speed_err_mps", "bank_err_deg", "alpha_err_deg", "beta_deg",
            "tether_len_err_m")

    def to_summary(self) -> dict:
        return {k: list(getattr(self, k)) for k in self.KEYS}


QUANTUM_NOTE = ("JSBSim integrates the ECEF position in ft: a height change per step below half an ulp of the "
                "radius is lost, so vertical speeds below {:.2g} m/s do not move the height (use a smaller planet, "
                ">= 1e8 m, for flights)")


@dataclass(frozen=True)
class FlightRun:
    """One open-loop flight from the IFD state with constant inputs at time step ``dt_s`` [s].

    ``steps``: JSBSim steps flown; ``wall_s``: wall time of the loop [s]; ``force_scale_N = m g`` [N];
    ``position_quantum_m``: one ulp of the ECEF radius [m]; ``initial_residual_SI``: JSBSim's six derivatives at
    the start as forces [N] and moments [N m] (FLU); ``max_*``: the largest absolute deviations of ``series``.
    """

    revolutions: float
    dt_s: float
    steps: int
    wall_s: float
    force_scale_N: float
    position_quantum_m: float
    initial_residual_SI: tuple[float, ...]
    max_radius_error_m: float
    max_height_error_m: float
    max_speed_error_mps: float
    max_bank_error_deg: float
    max_alpha_error_deg: float
    max_beta_deg: float
    max_tether_length_error_m: float
    series: FlightSeries

    @property
    def min_resolved_vertical_speed_mps(self) -> float:
        """The smallest vertical speed [m/s] that moves JSBSim's height in one step (half an ulp per step)."""
        return 0.5 * self.position_quantum_m / self.dt_s

    def to_summary(self, series: bool = True) -> dict:
        out = dict(revolutions=self.revolutions, dt_s=self.dt_s, steps=self.steps, wall_s=self.wall_s,
                   force_scale_N=self.force_scale_N, position_quantum_m=self.position_quantum_m,
                   min_resolved_vertical_speed_mps=self.min_resolved_vertical_speed_mps,
                   quantum_note=QUANTUM_NOTE.format(self.min_resolved_vertical_speed_mps),
                   initial_residual_SI=list(self.initial_residual_SI),
                   max_radius_error_m=self.max_radius_error_m, max_height_error_m=self.max_height_error_m,
                   max_speed_error_mps=self.max_speed_error_mps, max_bank_error_deg=self.max_bank_error_deg,
                   max_alpha_error_deg=self.max_alpha_error_deg, max_beta_deg=self.max_beta_deg,
                   max_tether_length_error_m=self.max_tether_length_error_m)
        if series:
            out["series"] = self.series.to_summary()
        return out


@dataclass(frozen=True)
class CircleModes:
    """Open-loop modes of the tethered circle with constant inputs, linearised inside JSBSim.

    ``eigenvalues`` [1/s] (complex, sorted by decreasing real part); ``max_real_part`` [1/s] of the non-zero ones;
    ``time_to_double_s`` [s] (None when stable); ``equilibrium_residual``: largest |f(x0)| of the 12-state model;
    ``stiffness_N_m`` [N/m]: the tether's stiffness in the model.
    """

    eigenvalues: np.ndarray
    max_real_part: float
    time_to_double_s: float | None
    stable: bool
    equilibrium_residual: float
    stiffness_N_m: float
    note: str = "zero eigenvalue: the shift along the circle (symmetry)"

    def to_summary(self) -> dict:
        return dict(eigenvalues=[[float(z.real), float(z.imag)] for z in self.eigenvalues],
                    max_real_part=self.max_real_part, time_to_double_s=self.time_to_double_s, stable=self.stable,
                    equilibrium_residual=self.equilibrium_residual, stiffness_N_m=self.stiffness_N_m, note=self.note)


FORCED = "forced by the initial residual"


@dataclass(frozen=True)
class FlightVerdict:
    """Why the flight deviates: ``kind`` (integration error / open-loop instability / mixed / forced by the initial
    residual / undetermined) and a one-line ``reason``; ``ratios``: per deviation, coarse-step over fine-step
    maximum; ``dt_ratio``: coarse over fine step; ``observed_order``: log(min ratio)/log(dt_ratio);
    ``radius_error_growth_last_over_first_rev``: per time step [s], last over first-revolution radius error;
    ``max_mode_real_part_per_s`` [1/s] and ``mode_growth_over_run`` [x]: the linearised modes' growth (None when
    the modes were not computed)."""

    kind: str
    reason: str
    ratios: dict | None = None
    dt_ratio: float | None = None
    observed_order: float | None = None
    radius_error_growth_last_over_first_rev: dict | None = None
    max_mode_real_part_per_s: float | None = None
    mode_growth_over_run: float | None = None

    def to_summary(self) -> dict:
        out = dict(kind=self.kind, reason=self.reason)
        if self.ratios is not None:
            out.update(ratios=dict(self.ratios), dt_ratio=self.dt_ratio)
            if self.kind != FORCED:
                out["observed_order"] = self.observed_order
            out["radius_error_growth_last_over_first_rev"] = self.radius_error_growth_last_over_first_rev
        if self.max_mode_real_part_per_s is not None:
            out.update(max_mode_real_part_per_s=self.max_mode_real_part_per_s,
                       mode_growth_over_run=self.mode_growth_over_run)
        return out


@dataclass(frozen=True)
class Flight:
    """Check 2: flights along the parallel at several time steps, the circle's modes and the verdict.

    ``period_s`` [s]: one revolution; ``tether``: "system" (direction inside JSBSim's step) or "python" (one step
    late); ``stiffness_N_m`` [N/m]; ``integrators``: JSBSim's integrator names; ``planet_radius_m`` [m] (None on
    the rotating Earth); ``modes``: None when not computed.
    """

    period_s: float
    tether: str
    stiffness_N_m: float
    runs: tuple[FlightRun, ...]
    modes: CircleModes | None
    integrators: dict
    planet_radius_m: float | None
    verdict: FlightVerdict

    def to_summary(self, series: bool = True) -> dict:
        return dict(period_s=self.period_s, tether=self.tether, stiffness_N_m=self.stiffness_N_m,
                    runs=[r.to_summary(series) for r in self.runs],
                    modes=self.modes.to_summary() if self.modes is not None else None,
                    integrators=dict(self.integrators), planet_radius_m=self.planet_radius_m,
                    verdict=self.verdict.to_summary())


# --- check 3: turn trim ------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class TurnTrimRow:
    """FGTrim mode 5 (turn) at one grid point beside the IFD coordinated turn at the same speed and turn rate.

    ``speed_mps`` [m/s] and ``phi_cmd_deg`` [deg]: the grid point; ``trim_failure``: why FGTrim failed (then every
    other field is None). ``*_jsbsim``: JSBSim's trimmed Euler roll/pitch, sideslip, alpha [deg] and thrust [N];
    ``*_ifd``: the IFD's wind-axis bank mu, Euler roll, alpha [deg] and thrust [N]; ``mu_classical_deg``:
    ``atan(V^2/(g r))``; ``radius_m`` (None: straight flight) and ``psidot_rad_s`` [rad/s]: the turn;
    ``d_alpha_deg``/``d_thrust_N``: JSBSim minus IFD; ``deflections_deg_*``: (aileron, elevator, rudder) [deg];
    ``trim_residual_*``: FGTrim's residual derivatives in JSBSim units (FRD, ft/s^2 and rad/s^2);
    ``tol_alpha_deg``/``tol_thrust_N``: FGTrim's tolerance converted into alpha and thrust;
    ``ifd_turn_residual_*_rel``: the IFD turn put into JSBSim, residual relative to m g and q S b.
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

    _FIELDS = ("radius_m", "psidot_rad_s", "phi_deg_jsbsim", "beta_deg_jsbsim", "alpha_deg_jsbsim",
               "theta_deg_jsbsim", "thrust_N_jsbsim", "mu_deg_ifd", "phi_deg_ifd", "alpha_deg_ifd", "thrust_N_ifd",
               "mu_classical_deg", "d_alpha_deg", "d_thrust_N", "deflections_deg_jsbsim", "deflections_deg_ifd",
               "trim_residual_accel_ft_s2", "trim_residual_angacc_rad_s2", "tol_alpha_deg", "tol_thrust_N",
               "ifd_turn_residual_force_rel", "ifd_turn_residual_moment_rel")

    @property
    def trim_ok(self) -> bool:
        return self.trim_failure is None

    def to_summary(self) -> dict:
        out = dict(speed_mps=self.speed_mps, phi_cmd_deg=self.phi_cmd_deg, trim_ok=self.trim_ok)
        if not self.trim_ok:
            out["trim_failure"] = self.trim_failure
            return out
        for k in self._FIELDS:
            v = getattr(self, k)
            out[k] = list(v) if isinstance(v, tuple) else v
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


# --- check 4: sign experiments -----------------------------------------------------------------------------------

@dataclass(frozen=True)
class SignCheck:
    """One sign or angle experiment inside JSBSim against the conventions' prediction.

    ``row``: the id of the row of :mod:`ifd.conventions` it proves (None: no row, it is shown on its own);
    ``expected``/``observed``: a sign (+1/-1), an angle [deg], a relative error or a vector, as ``name`` says
    (``expected`` None: no prediction, ``ok`` is a bound on ``observed``); ``rel_error``: relative difference of
    the observed and predicted magnitudes (None when not measured).
    """

    name: str
    expected: object
    observed: object
    ok: bool
    row: str | None = None
    rel_error: float | None = None

    def to_summary(self) -> dict:
        out = dict(name=self.name, expected=self.expected, observed=self.observed)
        if self.rel_error is not None:
            out["rel_error"] = self.rel_error
        out.update(ok=self.ok, row=self.row)
        return out


# --- verdict against tolerances ----------------------------------------------------------------------------------

@dataclass(frozen=True)
class Judgement:
    """One check of ``ifd check`` against its tolerance: ``value <= tolerance`` (``unit`` of both), or a
    pass/fail ``ok`` with ``tolerance`` None; ``detail``: where the worst value is."""

    name: str
    value: float | None
    tolerance: float | None
    unit: str
    ok: bool
    detail: str = ""

    def to_summary(self) -> dict:
        return dict(name=self.name, value=self.value, tolerance=self.tolerance, unit=self.unit, ok=self.ok,
                    detail=self.detail)


@dataclass(frozen=True)
class Verdict:
    """Every judgement of one suite; ``ok`` when all hold (``ifd check`` exit code 0, else 1)."""

    judgements: tuple[Judgement, ...]

    @property
    def ok(self) -> bool:
        return all(j.ok for j in self.judgements)

    @property
    def failed(self) -> tuple[Judgement, ...]:
        return tuple(j for j in self.judgements if not j.ok)

    def line(self) -> str:
        """The one-line verdict ``ifd check`` prints last."""
        if self.ok:
            return f"verdict: PASS ({len(self.judgements)} checks within tolerance)"
        return "verdict: FAIL: " + "; ".join(f"{j.name} ({j.detail})" if j.detail else j.name for j in self.failed)

    def to_summary(self) -> dict:
        return dict(ok=self.ok, line=self.line(), judgements=[j.to_summary() for j in self.judgements])


@dataclass(frozen=True)
class PlanetDesc:
    """The planet of the static checks: a non-rotating sphere of radius ``radius_m`` [m] and surface gravity
    ``g0_mps2`` [m/s^2] without J2, or (both None) JSBSim's default rotating WGS84 Earth."""

    radius_m: float | None
    g0_mps2: float | None

    @property
    def earth(self) -> bool:
        return self.radius_m is None

    def text(self) -> str:
        if self.earth:
            return "JSBSim default rotating WGS84 Earth"
        return f"non-rotating sphere, radius {self.radius_m:.4g} m, g0 {self.g0_mps2:g} m/s^2, J2 = 0"

    def to_summary(self):
        if self.earth:
            return "JSBSim default rotating WGS84 Earth"
        return dict(radius_m=self.radius_m, g0=self.g0_mps2, rotating=False, J2=0.0)


# --- the suite ---------------------------------------------------------------------------------------------------

FLIGHT_PYTHON_TETHER_NOTE = ("the same flight with the tether direction written from Python before each step, hence "
                             "used one step late: its error is first order in dt")


@dataclass(frozen=True)
class SuiteResult:
    """Every JSBSim check of one circle (:func:`ifd.jsbsim.suite.run_suite`); a part that raised is None and
    ``errors[part]`` says why (one line: ``ExceptionType: message``).

    ``planet``: the static checks' planet; ``anchor_height_m`` [m]; ``trim``: check 1 at the circle; ``flight``/``flight_python``:
    check 2 with the tether inside JSBSim / written from Python; ``turn_trim``: check 3; ``signs``: check 4
    (the bridge's experiments, then the frame experiments passed in); ``sweep``, ``branches``, ``earth``: the
    report's extra parts (check 1 over the tension sweep, every branch, the rotating Earth), None when not asked;
    ``tension_N`` [N]: the circle's tension as given (None: the zero-bank tension); ``wall_s`` [s]: total time.
    """

    jsbsim_version: str
    aircraft: str
    planet: PlanetDesc
    anchor_height_m: float
    trim: TrimResiduals | None
    flight: Flight | None
    flight_python: Flight | None
    turn_trim: TurnTrim | None
    signs: tuple[SignCheck, ...] | None
    wall_s: float
    errors: dict = field(default_factory=dict)
    sweep: ResidualSweep | None = None
    branches: BranchResiduals | None = None
    earth: TrimResiduals | None = None
    tension_N: float | None = None
    extended: bool = False  # the report's parts were asked for: their keys go into the summary

    @property
    def all_signs_ok(self) -> bool:
        return self.signs is not None and all(s.ok for s in self.signs)

    def to_summary(self, series: bool = True) -> dict:
        """The ``ifd check --json`` content (with ``series=False``: no flight time series)."""
        tr, fl, tt = self.trim, self.flight, self.turn_trim
        trim = tr.to_summary() if tr is not None else None
        out = {
            "jsbsim_version": self.jsbsim_version,
            "aircraft": self.aircraft,
            "planet": self.planet.to_summary(),
            "anchor_height_m": self.anchor_height_m,
            "max_force_residual_rel": tr.max_force_residual_rel if tr is not None else None,
            "max_moment_residual_rel": tr.max_moment_residual_rel if tr is not None else None,
            "residuals": trim["residuals"] if trim is not None else None,
            "trim": {k: v for k, v in trim.items() if k != "residuals"} if trim is not None else None,
            "flight": [r.to_summary(series) for r in fl.runs] if fl is not None else [],
            "flight_verdict": fl.verdict.to_summary() if fl is not None else None,
            "flight_modes": fl.modes.to_summary() if fl is not None and fl.modes is not None else None,
            "flight_integrators": dict(fl.integrators) if fl is not None else None,
            "flight_python_tether": ([r.to_summary(False) for r in self.flight_python.runs]
                                     if self.flight_python is not None else None),
            "flight_python_tether_note": FLIGHT_PYTHON_TETHER_NOTE,
            "flight_period_s": fl.period_s if fl is not None else None,
            "flight_planet_radius_m": fl.planet_radius_m if fl is not None else None,
            "turn_trim": [r.to_summary() for r in tt.rows] if tt is not None else None,
            "turn_trim_tolerance": tt.tolerance_summary() if tt is not None else None,
            "turn_trim_failures": tt.failures if tt is not None else [],
            "sign_checks": [s.to_summary() for s in self.signs] if self.signs is not None else None,
            "all_signs_ok": self.all_signs_ok,
            "wall_s": self.wall_s,
        }
        if self.extended:
            out.update(branch_residuals=self.branches.to_summary() if self.branches is not None else None,
                       earth=self.earth.to_summary() if self.earth is not None else None,
                       residual_sweep=self.sweep.to_summary() if self.sweep is not None else None,
                       tension_N=self.tension_N, errors=dict(self.errors))
        elif self.errors:
            out["errors"] = dict(self.errors)
        return out

