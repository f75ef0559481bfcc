"""Fly a path closed loop in JSBSim with the IFD as feed-forward (:mod:`ifd.control.se3_tracking`), in wind.

Set-up (stated, not tuned per case):

* JSBSim steps at ``dt_s`` (default 1/120 s) and the controller runs at every step (120 Hz). JSBSim's
  ``run()`` first propagates the state with the derivatives of the previous step and then evaluates the
  models, so the command computed from the state at ``t_k`` enters the forces at ``t_(k+1)``: the
  input delay is one step, ``dt_s``. It is accounted for by prediction: the state at ``t_(k+1)`` is
  predicted from the measured state and JSBSim's current derivatives (:func:`ifd.control.se3_tracking.predict`; they
  are the ones the next propagation uses), and the controller compares it with the reference and the
  feed-forward at ``t_(k+1)``.
* Actuators (:mod:`ifd.jsbsim.xml.actuators`) with the aircraft's deflection limits and stated rate limits are
  in the JSBSim model; saturation is read from JSBSim (``fcs/ifd-*/saturated``) at every step.
* The tether is the generated model's ``ifd-tether`` system (direction and tension inside JSBSim's step).
* Wind: written every step into ``atmosphere/wind-{north,east,down}-fps`` at the predicted position of the
  next force evaluation (the shear's height dependence); optional JSBSim turbulence
  (Tustin, MIL-F-8785C severity table, ``atmosphere/turb-type`` = 4) for robustness runs.
* The JSBSim aircraft may differ from the IFD's (``mismatch``: mass, CL_alpha, Cm0 by relative amounts).
* The planet is a sphere of radius :data:`ifd.jsbsim.checks.open_loop.FLIGHT_PLANET_RADIUS_M` (JSBSim integrates the
  ECEF position in ft: on a larger planet one ulp of the radius swallows slow height changes); rho and |g|
  for the IFD are JSBSim's at the path's mean height.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
import time
from pathlib import Path

import numpy as np

from ifd.aircraft.parameters import Aircraft
from ifd.control.feedforward import feedforward
from ifd.control.se3_tracking import Controller, Reference, gains_from_rule, predict
from ifd.inverse.invert import INFEASIBLE
from ifd.io.atomic import private_temp_folder
from ifd.jsbsim.bridge.fdm import Bridge
from ifd.jsbsim.bridge.geodesy import T_ec2l
from ifd.jsbsim.bridge.quiet_import import JSBSimError
from ifd.jsbsim.bridge.units import FT_M, SLUGFT3_KGM3
from ifd.jsbsim.checks.open_loop import FLIGHT_PLANET_RADIUS_M
from ifd.jsbsim.fly.closed_loop_types import ErrorStats, FlightResult, FlightSeries
from ifd.jsbsim.xml.actuators import (ACTUATORS, ActuatorLimits, command_property, model_files_with_actuators,
                                      saturated_property, set_rate_limits)
from ifd.jsbsim.xml.aircraft_xml import thrust_scale_N
from ifd.jsbsim.xml.planet import SpherePlanet
from ifd.numerics.frames import cross3
from ifd.paths.sampled import TableWind
from ifd.paths.wind import Wind

MODES = ("closed-loop", "feedback-only", "open-loop")
MISMATCH_KEYS = ("mass", "CL_alpha", "Cm0")
#: --turbulence LEVEL -> (wind speed at 20 ft [kt], MIL-F-8785C probability-of-exceedance severity index); a number
#: is W20 in m/s with severity 3.
TURBULENCE = {"light": (15.0, 3), "moderate": (30.0, 4), "severe": (45.0, 6)}
KT_FPS = 1852.0 / 3600.0 / FT_M


class FlyError(ValueError):
    """A flight that cannot be set up (one-line reason)."""


class InfeasiblePath(FlyError):
    """The IFD marks samples of the flight infeasible (refused before any step unless ``allow_infeasible``)."""

    def __init__(self, plan: "FlightPlan"):
        self.plan = plan
        super().__init__(f"the IFD marks the path infeasible at {100 * plan.infeasible_fraction:.1f} % of the "
                         f"{plan.samples} samples flown ({plan.reason_text()}); nothing flown "
                         "(--allow-infeasible flies it anyway)")


@dataclass(frozen=True)
class FlightPlan:
    """The IFD's verdict on the samples the flight will fly (the control steps, a lap's samples once per lap)."""

    samples: int
    feasible_fraction: float
    reasons: dict  # infeasibility reason -> number of the flown samples it marks

    @property
    def infeasible_fraction(self) -> float:
        return 1.0 - self.feasible_fraction

    def reason_text(self) -> str:
        return ", ".join(f"{k} at {n} samples" for k, n in self.reasons.items()) or "no reason"

    @classmethod
    def of(cls, ff, idx) -> "FlightPlan":
        """The verdicts of the feed-forward's samples ``idx`` (one per control step flown)."""
        idx = np.asarray(idx, dtype=int)
        ok = ff.feasible[idx]
        reasons = {k: int(np.count_nonzero(v[idx])) for k, v in ff.ifd.flags.items() if k in INFEASIBLE}
        if np.any(ff.slack[idx]):
            reasons["slack_tether"] = int(np.count_nonzero(ff.slack[idx]))
        return cls(samples=int(idx.size), feasible_fraction=float(np.mean(ok)) if idx.size else 1.0,
                   reasons={k: n for k, n in reasons.items() if n})


def mismatched(ac: Aircraft, mismatch: dict | None) -> Aircraft:
    """The aircraft JSBSim flies: ``mass``, ``CL_alpha`` and ``Cm0`` scaled by ``1 + x``; unknown keys refused."""
    mismatch = dict(mismatch or {})
    bad = sorted(set(mismatch) - set(MISMATCH_KEYS))
    if bad:
        raise FlyError(f"unknown mismatch key {bad[0]!r} (known: {', '.join(MISMATCH_KEYS)})")
    if not mismatch:
        return ac
    out = ac
    if "mass" in mismatch:
        out = dataclasses.replace(out, mass_kg=ac.mass_kg * (1.0 + mismatch["mass"]))
    if "CL_alpha" in mismatch:
        if not hasattr(ac.polar, "CL_alpha"):
            raise FlyError(f"mismatch CL_alpha needs a linear-parabolic polar ({ac.name!r} has another)")
        polar = dataclasses.replace(ac.polar, CL_alpha=ac.polar.CL_alpha * (1.0 + mismatch["CL_alpha"]))
        out = dataclasses.replace(out, polar=polar)
    if "Cm0" in mismatch:
        d = ac.derivatives
        out = dataclasses.replace(out, derivatives=dataclasses.replace(d, Cm0=d.Cm0 * (1.0 + mismatch["Cm0"])))
    return out


class _Lean:
    """The few JSBSim reads and writes of one control step, through cached property nodes."""

    def __init__(self, bridge: Bridge):
        self.b = bridge
        n = bridge.node
        self.state_nodes(n, bridge)
        self.cmd = [n(command_property(a[0])) for a in ACTUATORS]
        self.out = [n(a[1]) for a in ACTUATORS]
        self.sat = [n(saturated_property(a[0])) for a in ACTUATORS]

    def state_nodes(self, n, frames) -> None:
        """The nodes :meth:`state` and :meth:`set_wind` use (``n``: name -> node), the anchor frame of ``frames``
        (a :class:`Bridge` with the same planet and anchor)."""
        self.r = [n(f"position/ecef-{c}-ft") for c in "xyz"]
        self.uvw = [n(f"velocities/{c}-fps") for c in "uvw"]
        self.pqr = [n(f"velocities/{c}-rad_sec") for c in "pqr"]
        self.ab = [n("aero/alpha-rad"), n("aero/beta-rad"), n("atmosphere/rho-slugs_ft3")]
        self.deriv = [n(f"accelerations/{c}dot-ft_sec2") for c in "uvw"] + [n(f"accelerations/{c}dot-rad_sec2")
                                                                             for c in "pqr"]
        self.wind = [n(f"atmosphere/wind-{c}-fps") for c in ("north", "east", "down")]
        self.euler = [n(f"attitude/{c}-rad") for c in ("phi", "theta", "psi")]
        self.latlon = [n("position/lat-geod-rad"), n("position/long-gc-rad")]
        self.R_W_ECEF = frames.R_ECEF_W.T
        self.r0 = frames.r_anchor_ecef_ft

    def attitude_W_B(self):
        """``R_W_B = R_W_ECEF T_ec2l^T R_NED_FRD D`` from JSBSim's Euler angles at the aircraft's NED frame
        (:func:`ifd.numerics.frames.euler321_to_rotation` written out in floats: this runs every step)."""
        ph, th, ps = (x.get_double_value() for x in self.euler)
        sf, cf, st, ct, sp, cp = math.sin(ph), math.cos(ph), math.sin(th), math.cos(th), math.sin(ps), math.cos(ps)
        R_ned_frd = np.array([[ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
                              [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
                              [-st, sf * ct, cf * ct]])
        lat, lon = (x.get_double_value() for x in self.latlon)
        return (self.R_W_ECEF @ T_ec2l(lat, lon).T @ R_ned_frd) * _FLIP

    def state(self):
        r = np.array([x.get_double_value() for x in self.r])
        R = self.attitude_W_B()
        uvw = np.array([x.get_double_value() for x in self.uvw]) * FT_M
        p = self.R_W_ECEF @ ((r - self.r0) * FT_M)
        v = R @ (uvw * np.array([1.0, -1.0, -1.0]))
        om = np.array([x.get_double_value() for x in self.pqr]) * np.array([1.0, -1.0, -1.0])
        a, b, rho = (x.get_double_value() for x in self.ab)
        d = np.array([x.get_double_value() for x in self.deriv]) * np.array([1.0, -1.0, -1.0, 1.0, -1.0, -1.0])
        v_B = R.T @ v
        a_W = R @ (d[:3] * FT_M + cross3(om, v_B))  # body derivative of v_B plus the transport term
        return p, v, R, om, a, b, rho * SLUGFT3_KGM3, a_W, d[3:]

    def set_wind(self, w_W):  # NWU -> NED (the aircraft's NED differs from the anchor's by |p|/R_planet ~ 1e-6)
        self.wind[0].set_double_value(w_W[0] / FT_M)
        self.wind[1].set_double_value(-w_W[1] / FT_M)
        self.wind[2].set_double_value(-w_W[2] / FT_M)

    def set_commands(self, c4):
        for node, x in zip(self.cmd, c4):
            node.set_double_value(x)


_FLIP = np.array([1.0, -1.0, -1.0])  # right-multiplying by D flips columns 2 and 3


def _attitude_error_deg(R_d, R):
    c = (float(np.einsum("ij,ij->", R_d, R)) - 1.0) * 0.5  # cos of the angle of R_d^T R
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def lost_reason(e_p_m: float, limit_m: float, t_s: float) -> str:
    """Why a flight stops when its position error is not below ``limit_m``: the error, or JSBSim's state gone
    non-finite (an error of NaN is no distance: the integration itself failed)."""
    if not math.isfinite(e_p_m):
        return f"JSBSim's state is not finite at t = {t_s:.3g} s (the integration failed: no position to compare)"
    return f"position error {e_p_m:.3g} m above {limit_m:.3g} m at t = {t_s:.3g} s"


def bank_error_deg(R_W_B, v_a_W, R_d, v_a_d):
    """Wind-axis bank error: the angle about the flow from the reference's lift direction to the flown one
    (eq. 7's ``e_L``, the wing normal with its flow component removed), per sample, in degrees."""
    def lift_dir(R, va):
        e = va / np.linalg.norm(va, axis=-1, keepdims=True)
        nb = R[..., :, 2]
        eL = nb - np.einsum("...i,...i->...", nb, e)[..., None] * e
        return eL / np.linalg.norm(eL, axis=-1, keepdims=True), e

    with np.errstate(invalid="ignore"):
        a, e = lift_dir(R_W_B, v_a_W)
        b, _ = lift_dir(R_d, v_a_d)
        s = np.einsum("...i,...i->...", np.cross(b, a), e)
        return np.degrees(np.arctan2(s, np.einsum("...i,...i->...", a, b)))


def wind_at(wind, p_W, t: float) -> np.ndarray:
    """The wind at one point and time: a :class:`~ifd.paths.wind.Wind` varies with height, a
    :class:`~ifd.paths.sampled.TableWind` (a trajectory's wind columns) with time."""
    return wind.velocity_at(p_W, t) if isinstance(wind, TableWind) else wind.velocity_at(p_W)


def winds_at(wind, P_W, t) -> np.ndarray:
    """:func:`wind_at` at points ``P_W`` (N, 3) and times ``t`` (N,)."""
    return wind.velocity_W(P_W, t) if isinstance(wind, TableWind) else wind.velocity_W(P_W)


def _normalised(T, u, T_scale, u_max):
    c = np.empty(4)
    c[:3] = np.asarray(u) / u_max
    c[3] = T / T_scale
    return c


def _setup_bridge(ac_true, limits, planet, anchor_height_m, tmp: Path) -> Bridge:
    for name, text in model_files_with_actuators(ac_true, limits, planet).items():
        (tmp / name).write_text(text)
    return Bridge(ac_true, planet=planet, model_dir=tmp, anchor_height_m=anchor_height_m)


def turbulence_setting(level) -> tuple[float, int] | None:
    """``(wind speed at 20 ft [m/s], severity index)`` of a level name or of a number (W20 in m/s, severity 3)."""
    if level is None:
        return None
    if level in TURBULENCE:
        w20, sev = TURBULENCE[level]
        return w20 * KT_FPS * FT_M, sev
    try:
        w = float(level)
    except (TypeError, ValueError):
        raise FlyError(f"unknown turbulence level {level!r} (known: {', '.join(TURBULENCE)}, or W20 in m/s)") from None
    if not (math.isfinite(w) and w >= 0):
        raise FlyError(f"turbulence wind speed must be a finite number >= 0 m/s, got {level!r}")
    return w, 3


def _set_turbulence(bridge, level):
    setting = turbulence_setting(level)
    if setting is None:
        return
    w20, sev = setting
    bridge.set("atmosphere/turb-type", 4)
    bridge.set("atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps", w20 / FT_M)
    bridge.set("atmosphere/turbulence/milspec/severity", sev)


def fly(ac: Aircraft, path, *, wind: Wind | None = None, laps: float = 1.0, mode: str = "closed-loop",
        mismatch: dict | None = None, turbulence: str | None = None, dt_s: float = 1 / 120,
        limits: ActuatorLimits = ActuatorLimits(), anchor_height_m: float = 0.0,
        planet_radius_m: float = FLIGHT_PLANET_RADIUS_M, max_error_m: float | None = None, progress=None,
        allow_infeasible: bool = True) -> FlightResult:
    """Fly ``laps`` laps of ``path`` in JSBSim (module docstring). ``progress(fraction)`` is called now and then.
    ``allow_infeasible=False``: a flight with any sample the IFD marks infeasible raises :class:`InfeasiblePath`
    before the first step."""
    if mode not in MODES:
        raise FlyError(f"unknown flight mode {mode!r} (known: {', '.join(MODES)})")
    if not (math.isfinite(laps) and laps > 0):
        raise FlyError(f"laps must be > 0, got {laps!r}")
    turbulence_setting(turbulence)  # refused before any work
    if getattr(path, "bounded", False) and laps > 1.0:
        raise FlyError(f"a sampled trajectory is flown once (laps <= 1), got {laps:g}")
    if path.tethered and path.tether is not None and path.tether.c_Ns_m:
        raise FlyError("the JSBSim tether (ifd-tether system) has no damper: fly with tether damping 0")
    wind = wind or Wind(z_ground_m=-anchor_height_m)
    ac_true = mismatched(ac, mismatch)
    with private_temp_folder("fly") as tmp:  # marked: a killed flight's folder is swept by the next run
        bridge = _setup_bridge(ac_true, limits, SpherePlanet(planet_radius_m), anchor_height_m, tmp)
        try:
            return _fly(bridge, ac, ac_true, path, wind, laps, mode, dict(mismatch or {}), turbulence, dt_s, limits,
                        max_error_m, progress, allow_infeasible)
        finally:
            bridge.close()


@dataclass(frozen=True)
class _Setup:
    """What the loop needs: the reference at every step, the controller and the scales (internal)."""

    dt: float
    n: int
    ff: object
    ref: Reference
    gains: object
    ctl: Controller
    T_scale: float
    u_max: np.ndarray
    lower: np.ndarray  # the actuators' lower clips (normalised)
    plan: FlightPlan  # the IFD's verdict on the samples flown


def _prepare(bridge, ac, ac_true, path, wind, laps, mode, dt, limits) -> _Setup:
    """The IFD along the path (one lap for a periodic path: dt is adjusted to an integer number of steps
    per lap), the reference at every control step, the gains and the controller."""
    per_lap = None
    if path.periodic:
        per_lap = max(1, int(round(path.lap_s / dt)))
        dt = path.lap_s / per_lap
    n = int(round(laps * path.lap_s / dt))
    if getattr(path, "bounded", False):  # a table ends: the feed-forward needs two steps beyond the last one
        n = min(n, int(math.floor(path.lap_s / dt + 1e-9)) - 1)
    m = per_lap if per_lap is not None else n + 2
    t_ff = np.arange(m) * dt
    p_mid = path.sample(t_ff[:: max(1, m // 50)]).p_W.mean(axis=0)
    rho, g_W = bridge.environment(p_mid)
    ff = feedforward(ac, path, t_ff, wind, rho=rho, g=float(np.linalg.norm(g_W)))
    ref = Reference.from_feedforward(ff, feedforward=mode == "closed-loop").take(np.arange(n + 2) % m,
                                                                                  np.arange(n + 2) * dt)
    gains = gains_from_rule(ac, float(np.median(ff.ifd.q)), 1.0 / dt)
    tether = path.tether if path.tethered else None
    ctl = Controller(ac, ref, gains, g_W=g_W, tether=tether, L_m=path.L_m,
                     T_min_N=-limits.regeneration * thrust_scale_N(ac))
    return _Setup(dt=dt, n=n, ff=ff, ref=ref, gains=gains, ctl=ctl, T_scale=thrust_scale_N(ac_true),
                  u_max=np.asarray(ac_true.deflection_max_rad, float),
                  lower=np.array([-1.0, -1.0, -1.0, -limits.regeneration]), plan=FlightPlan.of(ff, np.arange(n) % m))


def _start(bridge, lean, su: _Setup, path, wind, limits, ac_true, turbulence) -> None:
    """The reference state at t = 0 with the IFD's inputs; actuators there without a ramp; wind; turbulence."""
    ref = su.ref
    dt_scale = su.dt / bridge.fdm.get_delta_t()  # the FCS keeps the step it was loaded with (set_rate_limits)
    bridge.fdm.set_dt(su.dt)
    R0 = ref.R_W_B[0]
    bridge.set_state(ref.p_W[0], ref.v_W[0], R0, R0.T @ ref.omega_W[0], thrust_N=float(ref.T_N[0]), u=ref.u_rad[0])
    tether = path.tether if path.tethered else None
    if tether is not None:
        bridge.set_tether_system(True, T0_N=tether.T0_N, k_N_m=tether.k_N_m,
                                 L0_m=tether.L0_m if tether.L0_m is not None else path.L_m)
    lean.set_commands(np.clip(_normalised(float(ref.T_N[0]), ref.u_rad[0], su.T_scale, su.u_max), su.lower, 1.0))
    set_rate_limits(bridge, {a[0]: 1e9 for a in ACTUATORS})
    bridge.run_ic()
    lean.set_wind(wind_at(wind, ref.p_W[0], 0.0))  # run_ic resets the wind: set it, evaluate again without moving time
    bridge.fdm.suspend_integration()
    for _ in range(2):
        bridge.fdm.run()
    bridge.fdm.resume_integration()
    set_rate_limits(bridge, limits.normalised_rates(ac_true), dt_scale)
    _set_turbulence(bridge, turbulence)  # after run_ic: JSBSim's turbulence filters divide by the step (0 there)


def _fly(bridge, ac, ac_true, path, wind, laps, mode, mismatch, turbulence, dt, limits, max_error_m, progress,
         allow_infeasible):
    t_pre, c_pre = time.perf_counter(), time.process_time()
    su = _prepare(bridge, ac, ac_true, path, wind, laps, mode, dt, limits)
    if not allow_infeasible and su.plan.feasible_fraction < 1.0:
        raise InfeasiblePath(su.plan)
    lean = _Lean(bridge)
    _start(bridge, lean, su, path, wind, limits, ac_true, turbulence)
    precompute = (time.perf_counter() - t_pre, time.process_time() - c_pre)
    limit = max_error_m if max_error_m is not None else (path.L_m if path.L_m else 50.0)
    t0, c0 = time.perf_counter(), time.process_time()
    rec, stop, done = _loop(bridge, lean, su, wind, mode, limit, progress)
    wall = (time.perf_counter() - t0, time.process_time() - c0)
    if progress is not None:
        progress(1.0)
    return _result(path, ac, mode, su, laps, limits, wind, mismatch, turbulence, stop, done, wall, precompute, rec)


def _loop(bridge, lean, su: _Setup, wind, mode, limit, progress):
    """The closed loop: measure, predict one step (the input delay), command, step JSBSim, record."""
    ref, ctl, dt, n = su.ref, su.ctl, su.dt, su.n
    rec = dict(P=np.full((n, 3), np.nan), V=np.full((n, 3), np.nan), R=np.full((n, 3, 3), np.nan),
               e_p=np.full(n, np.nan), e_att=np.full(n, np.nan), e_v=np.full(n, np.nan), act=np.zeros((n, 4)),
               asked=np.zeros((n, 4)), sat=np.zeros((n, 4), bool), rate=np.zeros((n, 4), bool))
    stop, done = "completed", n
    every = max(1, n // 50)
    for k in range(n):
        p, v, R, om, al, be, rho_m, a_W, omd = lean.state()
        rec["P"][k], rec["V"][k], rec["R"][k] = p, v, R
        e = p - ref.p_W[k]
        rec["e_p"][k] = e_p = math.sqrt(float(e @ e))
        rec["e_att"][k] = _attitude_error_deg(ref.R_W_B[k], R)
        rec["e_v"][k] = math.sqrt(v @ v) - math.sqrt(ref.v_W[k] @ ref.v_W[k])
        if not (e_p <= limit):
            return rec, lost_reason(e_p, limit, k * dt), k
        if p[2] <= wind.z_ground_m:
            return rec, f"hit the ground at t = {k * dt:.3g} s", k
        p1, v1, R1, om1 = predict(p, v, R, om, a_W, omd, dt)
        w1 = wind_at(wind, p1, (k + 1) * dt)  # the wind where (and when) the forces are next evaluated
        if mode == "open-loop":
            c = _normalised(float(ref.T_N[k + 1]), ref.u_rad[k + 1], su.T_scale, su.u_max)
        else:
            e_a = R1.T @ (v1 - w1)
            al1 = math.atan2(-e_a[2], e_a[0])
            be1 = math.asin(max(-1.0, min(1.0, -e_a[1] / math.sqrt(e_a @ e_a))))
            cm = ctl.command(k + 1, p1, v1, R1, om1, rho_m, w1, al1, be1)
            c = _normalised(cm.T_asked_N, cm.u_asked_rad, su.T_scale, su.u_max)
        rec["asked"][k] = c
        c = np.clip(c, su.lower, 1.0)
        lean.set_commands(c)
        lean.set_wind(w1)
        try:
            bridge.run()
        except JSBSimError as exc:
            return rec, f"JSBSim stopped at t = {k * dt:.3g} s: {exc}", k
        out = np.array([x.get_double_value() for x in lean.out])
        rec["act"][k] = out
        rec["sat"][k] = [x.get_double_value() > 0.5 for x in lean.sat]
        rec["rate"][k] = np.abs(out - c) > 1e-9
        if progress is not None and k % every == 0:
            progress(k / n)
    return rec, stop, done


def _result(path, ac, mode, su: _Setup, laps, limits, wind, mismatch, turbulence, stop, done, wall, precompute, rec):
    dt, ref, ff = su.dt, su.ref, su.ff
    m = slice(0, done)
    e_p, e_att, sat, rate = rec["e_p"], rec["e_att"], rec["sat"], rec["rate"]
    total = ErrorStats.of(dt, e_p[m], e_att[m], sat[m], rate[m])
    per_lap = []
    steps_per_lap = path.lap_s / dt
    for j in range(int(math.ceil(done / steps_per_lap - 1e-9))):
        a, b = int(round(j * steps_per_lap)), min(done, int(round((j + 1) * steps_per_lap)))
        if b > a:
            per_lap.append(ErrorStats.of(dt, e_p[a:b], e_att[a:b], sat[a:b], rate[a:b]))
    P, V = rec["P"][m], rec["V"][m]
    t_done = ref.t[:done]
    bank = bank_error_deg(rec["R"][m], V - winds_at(wind, P, t_done), ref.R_W_B[:done],
                          ref.v_W[:done] - winds_at(wind, ref.p_W[:done], t_done))
    series = FlightSeries(t_s=ref.t[:done], p_W=P, p_ref_W=ref.p_W[:done], position_error_m=e_p[m],
                          attitude_error_deg=e_att[m], speed_error_mps=rec["e_v"][m], bank_error_deg=bank,
                          actuator_norm=rec["act"][m], command_norm=rec["asked"][m], saturated=sat[m],
                          rate_limited=rate[m])
    T_min = -limits.regeneration * thrust_scale_N(ac)
    return FlightResult(path=path.to_summary(), aircraft=ac.name, mode=mode, feedforward=mode == "closed-loop",
                        dt_s=dt, control_rate_hz=1.0 / dt, input_delay_s=dt, laps=laps, total=total,
                        per_lap=tuple(per_lap), feasible_fraction=su.plan.feasible_fraction,
                        flown_samples=su.plan.samples, infeasible_reasons=dict(su.plan.reasons),
                        feasible_fraction_with_braking=(ff.feasible_fraction_with_braking(T_min)
                                                        if limits.regeneration > 0 else None),
                        feedforward_summary=ff.to_summary(), gains=su.gains.to_summary(),
                        actuator_limits=limits.to_summary(), wind=wind.to_summary(), mismatch=mismatch,
                        turbulence=turbulence, diverged=stop != "completed", stop_reason=stop, wall_s=wall[0],
                        cpu_s=wall[1], precompute_s=precompute[0], precompute_cpu_s=precompute[1], series=series)
