"""Result types of the tethered circle on a real JSBSim aircraft (:mod:`ifd.jsbsim.checks.stock_tether`), SI.

Forces and moments are stored in FLU body axes (the project's one stored frame); the FRD and the
drag/side/lift readings are properties. The residuals are model-form errors of the identified model: information;
the exact state of the same circle (``exact``) is what is judged (:data:`TOLERANCE_NOTE`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ifd.io.jsonsafe import float_list
from ifd.numerics.frames import D

#: The aerodynamic axes of JSBSim's ``<aerodynamics>`` as the check reads them (forces: wind axes, magnitudes of drag
#: and lift; moments: FRD body axes about the CG).
AXES = ("drag", "side", "lift", "roll", "pitch", "yaw")
#: The kinds of aerodynamic term (the identified model's: polar and Cm0 + Cm_alpha alpha; beta; p, q, r; deflections).
KINDS = ("static", "sideslip", "rate", "control")
TOLERANCE_NOTE = ("model-form errors of the identified model on the real aircraft: information; what is judged is the "
                  "exact state of the same circle on the unmodified aircraft, its six residuals at 1e-9")


@dataclass(frozen=True)
class AeroTerm:
    """One function of a JSBSim ``<axis>`` (its property name), its value [N or N m] and that value split by kind
    (:func:`ifd.jsbsim.checks.stock_tether._axis_split`: the kinds add up to the value)."""

    name: str
    value: float
    by_kind: dict

    def to_summary(self) -> dict:
        return {"name": self.name, "value": self.value, "by_kind": dict(self.by_kind)}


@dataclass(frozen=True)
class AxisSplit:
    """One aerodynamic axis: JSBSim's terms summed by kind against the identified model's (kind -> N or N m)."""

    axis: str
    unit: str
    jsbsim: dict
    ifd: dict
    terms: tuple[AeroTerm, ...]

    @property
    def difference(self) -> dict:
        """JSBSim minus identified model, by kind."""
        return {k: self.jsbsim[k] - self.ifd[k] for k in KINDS}

    @property
    def total_difference(self) -> float:
        return float(sum(self.difference.values()))

    @property
    def largest_kind(self) -> str:
        d = self.difference
        return max(KINDS, key=lambda k: abs(d[k]))

    def to_summary(self) -> dict:
        return {"axis": self.axis, "unit": self.unit, "jsbsim": dict(self.jsbsim), "ifd": dict(self.ifd),
                "difference": self.difference, "total_difference": self.total_difference,
                "largest_kind": self.largest_kind, "terms": [t.to_summary() for t in self.terms]}


@dataclass(frozen=True)
class SourceSplit:
    """JSBSim's force/moment minus the IFD's, by source (FLU; N, N m), and JSBSim's totals ``m v_dot_B``,
    ``J omega_dot_B`` they add up to; ``wind_axes_B`` rows: the drag, side and lift directions (FLU)."""

    force_N: dict
    moment_Nm: dict
    total_force_N: np.ndarray
    total_moment_Nm: np.ndarray
    wind_axes_B: np.ndarray
    F_aero_ifd_B: np.ndarray  # the aerodynamic force and moment the IFD's balance requires (FLU)
    M_aero_ifd_B: np.ndarray

    @property
    def force_sum_N(self) -> np.ndarray:
        return sum(self.force_N.values())

    @property
    def moment_sum_Nm(self) -> np.ndarray:
        return sum(self.moment_Nm.values())

    def force_FRD(self, source: str | None = None) -> np.ndarray:
        return D @ (self.total_force_N if source is None else self.force_N[source])

    def force_wind(self, source: str | None = None) -> np.ndarray:
        """(drag, side, lift) components [N] (drag positive rearwards along the flow, lift up)."""
        return self.wind_axes_B @ (self.total_force_N if source is None else self.force_N[source])

    def moment_FRD(self, source: str | None = None) -> np.ndarray:
        """(roll, pitch, yaw) [N m], FRD."""
        return D @ (self.total_moment_Nm if source is None else self.moment_Nm[source])

    def readings(self):
        """``(source, force FRD, (drag, side, lift), moment (roll, pitch, yaw))`` per source, then ``"total"``; a source
        with no moment (gravity, kinematics) reads a zero moment."""
        zero = np.zeros(3)
        rows = [(k, self.force_FRD(k), self.force_wind(k), self.moment_FRD(k) if k in self.moment_Nm else zero)
                for k in self.force_N]
        return rows + [("total", self.force_FRD(), self.force_wind(), self.moment_FRD())]

    def to_summary(self) -> dict:
        return {"force_FRD_N": {k: float_list(D @ v) for k, v in self.force_N.items()},
                "force_drag_side_lift_N": {k: float_list(self.wind_axes_B @ v) for k, v in self.force_N.items()},
                "moment_FRD_Nm": {k: float_list(D @ v) for k, v in self.moment_Nm.items()},
                "total_force_FRD_N": float_list(self.force_FRD()), "total_force_drag_side_lift_N": float_list(self.force_wind()),
                "total_moment_FRD_Nm": float_list(self.moment_FRD()),
                "sum_minus_total_force_N": float_list(self.force_sum_N - self.total_force_N),
                "sum_minus_total_moment_Nm": float_list(self.moment_sum_Nm - self.total_moment_Nm)}


@dataclass(frozen=True)
class RealPhase:
    """JSBSim's residual at one phase (FLU, N and N m), the alpha-dot it implies and JSBSim's thrust along x."""

    phase_deg: float
    force_N: np.ndarray
    moment_Nm: np.ndarray
    alphadot_radps: float
    thrust_N: float

    def to_summary(self) -> dict:
        return {"phase_deg": self.phase_deg, "force_FRD_N": float_list(D @ self.force_N),
                "moment_FRD_Nm": float_list(D @ self.moment_Nm), "alphadot_radps": self.alphadot_radps,
                "thrust_N": self.thrust_N}


@dataclass(frozen=True)
class RealTetherCheck:
    """The IFD's tethered circle on a tethered copy of the real aircraft (non-rotating sphere).

    ``phases``: JSBSim's residual at each phase; ``split`` / ``axes``: at the first phase, by source and by
    aerodynamic axis and term kind; ``force_scale_N = m g``, ``moment_scale_Nm = q S b`` for the relative figures.
    """

    aircraft: str
    spec: str
    condition: object
    throttle: float
    ifd_thrust_N: float
    tension_N: float
    alpha_deg: float
    bank_deg: float
    planet_radius_m: float
    anchor_height_m: float
    force_scale_N: float
    moment_scale_Nm: float
    phases: tuple[RealPhase, ...]
    split: SourceSplit
    axes: tuple[AxisSplit, ...]
    note: str = TOLERANCE_NOTE
    exact: object = None  # ifd.jsbsim.exact.tether.ExactTether: the exact state, judged
    throttle_note: str = ""  # why the throttle is not the closed form's thrust's (beyond full throttle), else ""

    def throttle_text(self) -> str:
        """``throttle T for the IFD thrust F N`` and, where the thrust was beyond full throttle, why in brackets."""
        beyond = f" ({self.throttle_note})" if self.throttle_note else ""
        return f"throttle {self.throttle:.6g} for the IFD thrust {self.ifd_thrust_N:.6g} N{beyond}"

    @property
    def max_force_residual_rel(self) -> float:
        return float(max(np.linalg.norm(p.force_N) for p in self.phases) / self.force_scale_N)

    @property
    def max_moment_residual_rel(self) -> float:
        return float(max(np.linalg.norm(p.moment_Nm) for p in self.phases) / self.moment_scale_Nm)

    def to_summary(self) -> dict:
        return {"aircraft": self.aircraft, "spec": self.spec, "condition": self.condition.to_summary(),
                "throttle": self.throttle, "ifd_thrust_N": self.ifd_thrust_N, "tension_N": self.tension_N,
                "alpha_deg": self.alpha_deg, "bank_deg": self.bank_deg, "planet_radius_m": self.planet_radius_m,
                "anchor_height_m": self.anchor_height_m, "force_scale_N": self.force_scale_N,
                "moment_scale_Nm": self.moment_scale_Nm, "max_force_residual_rel": self.max_force_residual_rel,
                "max_moment_residual_rel": self.max_moment_residual_rel,
                "phases": [p.to_summary() for p in self.phases], "by_source": self.split.to_summary(),
                "by_axis": [a.to_summary() for a in self.axes], "note": self.note, "throttle_note": self.throttle_note,
                "exact": None if self.exact is None else self.exact.to_summary()}
