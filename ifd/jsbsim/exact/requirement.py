"""What one sample of a motion requires of the aircraft, and which attitude constraint closes the problem.

A sample is a point of any trajectory: the CoM velocity ``v_W`` and acceleration ``a_W``, the body's angular
velocity ``omega_W`` and its rate ``omega_dot_W``, the wind ``wind_W`` and an external force ``f_ext_W`` (a tether)
applied at ``r_ext_B`` from the CG. ``W`` is the IFD's world frame (North-West-Up) at the aircraft, fixed to the
Earth (JSBSim's ECEF frame): every derivative is the Earth-fixed one, every vector is expressed in the local
North-West-Up axes of the instant. The steady motions of :mod:`ifd.jsbsim.exact.motions` construct it.

Six equations (JSBSim's six accelerations) and seven unknowns (alpha, beta, the wind-axis bank mu, throttle,
elevator, aileron and rudder commands) leave one to fix: ``constraint`` "beta" holds the sideslip at ``value_rad``
(0: the coordinated flight the IFD flies), "euler-roll" holds JSBSim's Euler roll phi (FGTrim's turn mode).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

#: The attitude constraints: the name and what it holds.
CONSTRAINTS = {"beta": "sideslip held (beta0: zero sideslip)", "euler-roll": "Euler roll angle phi held"}


def _vec(x) -> np.ndarray:
    v = np.asarray(x, dtype=float).reshape(3)
    v.setflags(write=False)
    return v


def _zeros() -> np.ndarray:
    return _vec((0.0, 0.0, 0.0))


@dataclass(frozen=True)
class Requirement:
    """One sample's motion (SI, W = North-West-Up, Earth-fixed derivatives) and the attitude constraint."""

    altitude_m: float
    v_W: np.ndarray  # CoM velocity over the ground [m/s]
    a_W: np.ndarray = field(default_factory=_zeros)  # CoM acceleration [m/s^2]
    omega_W: np.ndarray = field(default_factory=_zeros)  # body angular velocity [rad/s]
    omega_dot_W: np.ndarray = field(default_factory=_zeros)  # its Earth-frame rate [rad/s^2]
    wind_W: np.ndarray = field(default_factory=_zeros)  # air velocity over the ground [m/s]
    f_ext_W: np.ndarray = field(default_factory=_zeros)  # external force [N] (a tether)
    r_ext_B: np.ndarray = field(default_factory=_zeros)  # where it acts, from the CG, body FLU [m]
    constraint: str = "beta"
    value_rad: float = 0.0  # the sideslip or the Euler roll held
    label: str = "sample"

    def __post_init__(self):
        for k in ("v_W", "a_W", "omega_W", "omega_dot_W", "wind_W", "f_ext_W", "r_ext_B"):
            object.__setattr__(self, k, _vec(getattr(self, k)))
        if self.constraint not in CONSTRAINTS:
            raise ValueError(f"unknown constraint {self.constraint!r} (choose from {', '.join(CONSTRAINTS)})")
        if not all(np.isfinite(getattr(self, k)).all() for k in ("v_W", "a_W", "omega_W", "omega_dot_W", "wind_W",
                                                                  "f_ext_W", "r_ext_B")):
            raise ValueError("a requirement needs finite vectors")
        if not (math.isfinite(self.altitude_m) and math.isfinite(self.value_rad)):
            raise ValueError("a requirement needs a finite altitude and constraint value")
        if np.linalg.norm(self.v_W - self.wind_W) < 1e-3:
            raise ValueError("the airspeed must be positive (the flow frame is undefined at zero airspeed)")

    def with_rates(self, omega_W, omega_dot_W) -> "Requirement":
        """The same sample with another angular velocity and rate (an attitude <-> rate sweep along a path): the
        other fields are this requirement's, already checked; the two vectors are checked finite as the
        constructor checks them (a fourth of the constructor's time)."""
        omega_W, omega_dot_W = _vec(omega_W), _vec(omega_dot_W)
        if not all(map(math.isfinite, omega_W.tolist() + omega_dot_W.tolist())):
            raise ValueError("a requirement needs finite vectors")
        out = object.__new__(Requirement)
        out.__dict__.update(self.__dict__, omega_W=omega_W, omega_dot_W=omega_dot_W)
        return out

    @property
    def v_air_W(self) -> np.ndarray:
        return self.v_W - self.wind_W

    @property
    def airspeed_mps(self) -> float:
        return float(np.linalg.norm(self.v_air_W))

    def at_climb(self, gamma_rad: float) -> "Requirement":
        """The same steady motion with the velocity at the flight-path angle ``gamma_rad`` (its heading and speed
        kept, ``a = omega x v``): a glider's glide. Only a steady motion in still air without external force has
        one."""
        steady = (np.allclose(self.a_W, np.cross(self.omega_W, self.v_W), rtol=0.0, atol=1e-12)
                  and not self.omega_dot_W.any() and not self.wind_W.any() and not self.f_ext_W.any())
        if not steady:
            raise ValueError("an aircraft without engines trims only a steady glide (still air, no external force)")
        V = float(np.linalg.norm(self.v_W))
        chi = math.atan2(self.v_W[1], self.v_W[0])
        v = V * np.array([math.cos(gamma_rad) * math.cos(chi), math.cos(gamma_rad) * math.sin(chi),
                          math.sin(gamma_rad)])
        label = self.label if "glide" in self.label else f"{self.label} glide"
        return replace(self, v_W=v, a_W=np.cross(self.omega_W, v), label=label)

    def jerk_W(self) -> np.ndarray:
        """The jerk of a path whose acceleration turns with the body, ``omega x a`` (exact for the steady motions;
        what the closed-form seed is given)."""
        return np.cross(self.omega_W, self.a_W)

    def to_summary(self) -> dict:
        return {"label": self.label, "altitude_m": self.altitude_m, "v_W_mps": self.v_W.tolist(),
                "a_W_mps2": self.a_W.tolist(), "omega_W_radps": self.omega_W.tolist(),
                "omega_dot_W_radps2": self.omega_dot_W.tolist(), "wind_W_mps": self.wind_W.tolist(),
                "f_ext_W_N": self.f_ext_W.tolist(), "r_ext_B_m": self.r_ext_B.tolist(),
                "constraint": self.constraint, "constraint_value_deg": math.degrees(self.value_rad),
                "frame": "W = North-West-Up at the aircraft, Earth-fixed derivatives; B = Forward-Left-Up"}
