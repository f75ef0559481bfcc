"""Fly a path closed loop on an UNMODIFIED JSBSim aircraft (``ifd fly --aircraft jsbsim:NAME``), with three
feed-forwards compared on the same controller, the same gains and the same start.

* The plant: a copy of the stock aircraft (its own tables, FCS, engines) with ifd's tether force added at its CG
  (:class:`ifd.jsbsim.checks.stock_tether._Tethered`, on the non-rotating sphere of the flights,
  :data:`ifd.jsbsim.checks.open_loop.FLIGHT_PLANET_RADIUS_M`); an untethered path leaves the tether at 0 N. Per control step
  (120 Hz) the tether's tension and direction toward the anchor, the wind and the pilot's commands
  (``fcs/*-cmd-norm``, throttle) are written at the position predicted for the next force evaluation (the input
  delay of one step, as :mod:`ifd.jsbsim.fly.closed_loop`), then JSBSim steps.
* The controller: :class:`ifd.control.se3_tracking.Controller` on the model identified from the aircraft
  (:mod:`ifd.jsbsim.stock.identify`), its gains by :func:`ifd.control.se3_tracking.gains_from_rule`; its thrust goes to the throttle
  through the identified thrust map, its deflections to the commands through the command-to-position maps.
* The feed-forwards: ``none`` (feedback only: no reference acceleration, rates or rate derivatives);
  ``closed-form`` (the IFD on the identified model: today's); ``exact`` (the closed-form one plus, at every step,
  the exact state's difference from it: the attitude ``R_cf^T R_exact`` applied to the commanded attitude, the
  throttle and the commands added; at the reference state the command is then the exact one,
  :mod:`ifd.jsbsim.fly.exact_feedforward`).
* A constant-speed propeller keeps its governor in the plant, as in the exact model (the identification froze it at
  its full-throttle blade angle: that is the closed form's model-form error). Every flight's start settles the
  engines as the exact trim settles them (:class:`ifd.jsbsim.exact.engines.SteadyEngines`: the blade angle at which
  the settled RPM is the lever's), then hands the propeller back to its governor, at rest there.
* Every flight starts at the exact state of the first sample (the same for all three). Saturation: the fraction of
  steps whose asked throttle or surface command was outside its range [0, 1], [-1, 1] (clipped).
* Refused before any step unless ``allow_infeasible``: a path the closed form marks infeasible on the identified
  model (:class:`InfeasiblePath`), and one the exact inverse finds no trim for at some sample on the unmodified
  aircraft (:class:`NoExactTrim`: the real aircraft beyond a stop where the identified model is not).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ifd.control.feedforward import feedforward
from ifd.control.se3_tracking import Controller, Reference, gains_from_rule, predict
from ifd.io.atomic import private_temp_folder
from ifd.jsbsim.bridge.fdm import Bridge
from ifd.jsbsim.bridge.units import FT_M, LBF_N
from ifd.jsbsim.checks.open_loop import FLIGHT_PLANET_RADIUS_M
from ifd.jsbsim.checks.stock_tether import TETHER_DIRECTION, TETHER_MAGNITUDE, _Tethered
from ifd.jsbsim.fly.closed_loop import (FlightPlan, FlyError, InfeasiblePath, _attitude_error_deg, _Lean, lost_reason,
                                       wind_at)
from ifd.jsbsim.fly.closed_loop_types import ErrorStats
from ifd.jsbsim.exact.engines import SteadyEngines
from ifd.jsbsim.exact.residual import ExactModel
from ifd.jsbsim.exact.solver import TOL
from ifd.jsbsim.fly.exact_feedforward import ExactAlong, exact_along
from ifd.jsbsim.stock.identified_file import parse_spec
from ifd.jsbsim.stock.identify import identify
from ifd.jsbsim.stock.probe import _SURFACES, _cmd_for
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft
from ifd.jsbsim.xml.planet import SpherePlanet
from ifd.numerics.frames import D, rotation_to_euler321
from ifd.paths.wind import Wind

FEEDFORWARDS = ("exact", "closed-form", "none")
_IC = ("ic/lat-gc-rad", "ic/long-gc-rad", "ic/h-sl-ft", "ic/phi-rad", "ic/theta-rad", "ic/psi-true-rad", "ic/u-fps",
       "ic/v-fps", "ic/w-fps", "ic/p-rad_sec", "ic/q-rad_sec", "ic/r-rad_sec", "ic/vw-north-fps", "ic/vw-east-fps",
       "ic/vw-down-fps")
_CMD = ("fcs/aileron-cmd-norm", "fcs/elevator-cmd-norm", "fcs/rudder-cmd-norm")


class FlyStockError(ValueError):
    """A stock-aircraft flight that cannot be set up (one line)."""


class NoExactTrim(FlyError):
    """The exact inverse finds no trim within its tolerance at samples of the flight on the unmodified aircraft
    (refused before any step unless ``allow_infeasible``): the path is infeasible on the real aircraft there, whatever
    the identified model says."""

    def __init__(self, exact: ExactAlong):
        self.exact = exact
        super().__init__(f"the exact inverse on the unmodified aircraft finds no trim within {TOL:g} at "
                         f"{exact.unsolved_text()}; nothing flown (--allow-infeasible flies it anyway)")


@dataclass(frozen=True)
class StockFlight:
    """One flight of the comparison."""

    feedforward: str
    total: ErrorStats
    stop_reason: str
    steps: int
    wall_s: float

    @property
    def diverged(self) -> bool:
        return self.stop_reason != "completed"

    def to_summary(self) -> dict:
        return dict(feedforward=self.feedforward, **self.total.to_summary(), stop_reason=self.stop_reason,
                    diverged=self.diverged, steps=self.steps, wall_s=self.wall_s)


@dataclass(frozen=True)
class StockComparison:
    """The three flights of one path on one stock aircraft, and the exact feed-forward's cost and residuals."""

    aircraft: str
    spec: str
    path: dict
    wind: dict
    dt_s: float
    anchor_height_m: float
    plan: FlightPlan  # the closed-form IFD's verdict on the identified model at the samples flown
    exact: ExactAlong
    flights: dict  # feed-forward -> StockFlight
    identification_s: float

    def ratio(self, a: str, b: str) -> float:
        fa, fb = self.flights.get(a), self.flights.get(b)
        if fa is None or fb is None or not fb.total.rms_position_error_m > 0:
            return math.nan
        return fa.total.rms_position_error_m / fb.total.rms_position_error_m

    def to_summary(self) -> dict:
        lead = {}
        if self.plan.feasible_fraction < 1.0:  # flown with allow_infeasible: the infeasible share first
            lead = dict(infeasible_fraction=self.plan.infeasible_fraction, infeasible_reasons=dict(self.plan.reasons),
                        flown_samples=self.plan.samples)
        if not self.exact.converged.all():  # and the share the exact inverse finds no trim at
            lead |= dict(exact_unsolved_fraction=self.exact.unsolved_fraction,
                         exact_unsolved_by_category=self.exact.unsolved_by_category())
        return {**lead, **self._summary()}

    def _summary(self) -> dict:
        return dict(aircraft=self.aircraft, spec=self.spec, plant="the unmodified JSBSim aircraft (a copy with "
                    "ifd's tether force at its CG)", path=self.path, wind=self.wind, dt_s=self.dt_s,
                    anchor_height_m=self.anchor_height_m, feasible_fraction=self.plan.feasible_fraction,
                    flown_samples=self.plan.samples, infeasible_reasons=dict(self.plan.reasons),
                    flights={k: f.to_summary() for k, f in self.flights.items()},
                    rms_ratio_exact_over_none=self.ratio("exact", "none"),
                    rms_ratio_exact_over_closed_form=self.ratio("exact", "closed-form"),
                    rms_ratio_closed_form_over_none=self.ratio("closed-form", "none"),
                    exact_feedforward=self.exact.to_summary(), identification_s=self.identification_s)


class _StockLean(_Lean):
    """:class:`ifd.jsbsim.fly.closed_loop._Lean`'s state reads on the stock copy; the pilot's commands and the tether written."""

    def __init__(self, fa: ForeignAircraft, br: Bridge):  # not super().__init__: no generated actuators here
        n = fa.fdm.get_property_manager().get_node
        self.state_nodes(n, br)
        self.cmd = [n(c) for c in _CMD] + [n(f"fcs/throttle-cmd-norm[{i}]") for i in range(fa.n_engines)]
        self.tether = [n(TETHER_MAGNITUDE)] + [n(c) for c in TETHER_DIRECTION]
        self.br = br

    def set_commands(self, c4):
        for node, x in zip(self.cmd, list(c4[:3]) + [c4[3]] * (len(self.cmd) - 3)):
            node.set_double_value(float(x))

    def set_tether(self, T_N: float, p_W):
        """The tether's tension and its direction toward the anchor in the local NED frame at ``p_W``."""
        Tl = self.br.local_frame(p_W)[3]
        e_NED = Tl @ (self.br.R_ECEF_W @ (-np.asarray(p_W) / math.sqrt(p_W @ p_W)))
        self.tether[0].set_double_value(T_N / LBF_N)
        for node, x in zip(self.tether[1:], e_NED):
            node.set_double_value(float(x))


class _ExactController(Controller):
    """The controller with its commanded attitude turned by the exact feed-forward's ``R_cf^T R_exact`` of the
    step (identity for the other feed-forwards)."""

    delta_R = np.eye(3)

    def attitude_from_force(self, F_W, v_a_W, rho):
        R_c, T, a = super().attitude_from_force(F_W, v_a_W, rho)
        return R_c @ self.delta_R, T, a


def _tension(path, p_W) -> float:
    """The tether's tension at ``p_W`` (the path's tether model; 0 for an untethered path)."""
    t = path.tether if path.tethered else None
    if t is None:
        return 0.0
    L0 = t.L0_m if t.L0_m is not None else path.L_m
    return max(t.T0_N + (t.k_N_m * (math.sqrt(p_W @ p_W) - L0) if t.k_N_m else 0.0), 0.0)


def _governed_start(tc: _Tethered) -> SteadyEngines | None:
    """The plant's constant-speed propellers measured for :func:`_write_ic` (their set-points and stops, once);
    None when it has none."""
    if not (tc.fa.n_engines and tc.fa.governed_engines()):
        return None
    steady = SteadyEngines(tc.fa)
    steady.probe_governors()  # leaves them in manual pitch; _write_ic hands them back to the governor
    return steady


def _write_ic(tc: _Tethered, br: Bridge, p_W, v_W, R_W_B, omega_B, w_W, commands, throttle,
              steady: SteadyEngines | None = None) -> None:
    """The state at ``p_W`` as JSBSim's IC (position on the sphere, attitude against the local NED frame, body
    velocity and rates), the commands, the engines settled there (``steady``: a constant-speed propeller at the blade
    angle where its governor rests, then governed again)."""
    lat, lon, h_ft, Tl = br.local_frame(p_W)
    R_NED_FRD = Tl @ br.R_ECEF_W @ R_W_B @ D
    phi, theta, psi = rotation_to_euler321(R_NED_FRD)
    uvw = D @ (R_W_B.T @ v_W) / FT_M
    pqr = D @ omega_B
    w_NED = Tl @ br.R_ECEF_W @ w_W / FT_M
    fa = tc.fa
    for k, x in zip(_IC, (lat, lon, h_ft, phi, theta, psi, *uvw, *pqr, *w_NED)):
        fa.set(k, float(x))
    fa.set_controls(*commands)
    fa.set_throttle(float(throttle))
    if steady is None:
        fa.settle_engines()
        return
    for g in steady.governors:  # manual pitch while settling: the governor diverges under the 0.5 s march
        fa.set(f"propulsion/engine[{g.engine}]/constant-speed-mode", 0)
    fa.run_ic()
    steady.settle()
    for g in steady.governors:
        fa.set(f"propulsion/engine[{g.engine}]/constant-speed-mode", 1)
    fa.run_ic()


@dataclass(frozen=True)
class _Plant:
    """What every flight of the comparison shares."""

    tc: _Tethered
    steady: SteadyEngines | None  # the plant's governors (None: no constant-speed propeller)
    br: Bridge
    ident: object
    path: object
    wind: object
    dt: float
    n: int
    idx: np.ndarray  # (n + 2,) the feed-forward's sample of every control step
    ff: object
    exact: ExactAlong
    cf_throttle: np.ndarray  # the closed-form thrust through the identified thrust map, per sample
    cf_commands: np.ndarray  # the closed-form deflections through the command maps, per sample
    g_W: np.ndarray


def _to_commands(maps, u_rad) -> np.ndarray:
    return np.array([_cmd_for(*maps[s], float(u_rad[i])) for i, s in enumerate(_SURFACES)])


def _throttle(prop, T: float) -> float:
    """The throttle of a thrust through the identified map, extended linearly beyond its ends (clipped later)."""
    th, Tn = prop.throttle, prop.thrust_N
    o = np.argsort(Tn)
    th, Tn = th[o], Tn[o]
    if T < Tn[0]:
        return float(th[0] + (T - Tn[0]) * (th[1] - th[0]) / (Tn[1] - Tn[0]))
    if T > Tn[-1]:
        return float(th[-1] + (T - Tn[-1]) * (th[-1] - th[-2]) / (Tn[-1] - Tn[-2]))
    return float(np.interp(T, Tn, th))


def _fly_one(pl: _Plant, mode: str, limit_m: float, progress=None) -> StockFlight:
    """One flight with the feed-forward ``mode`` (:data:`FEEDFORWARDS`)."""
    t0 = time.perf_counter()
    ac, prop, maps, ex, ff = pl.ident.aircraft, pl.ident.propulsion, pl.tc.maps, pl.exact, pl.ff
    idx = pl.idx  # control step -> sample of the feed-forward (a periodic path: one lap's, every lap)
    ref = Reference.from_feedforward(ff, feedforward=mode != "none").take(idx, np.arange(idx.size) * pl.dt)
    gains = gains_from_rule(ac, float(np.median(ff.ifd.q)), 1.0 / pl.dt)
    ctl = _ExactController(ac, ref, gains, g_W=pl.g_W, tether=pl.path.tether if pl.path.tethered else None,
                           L_m=pl.path.L_m)
    s = ff.sample
    _write_ic(pl.tc, pl.br, s.p_W[0], s.v_W[0], ex.R_W_B[0], ff.ifd.omega_B[0], ff.w_W[0], ex.commands[0],
              ex.throttle[0], pl.steady)
    lean = _StockLean(pl.tc.fa, pl.br)
    lean.set_tether(_tension(pl.path, s.p_W[0]), s.p_W[0])
    lean.set_wind(wind_at(pl.wind, s.p_W[0], 0.0))  # run_ic leaves the atmosphere calm: the wind, then passes at
    fdm = pl.tc.fa.fdm  # zero time step so that the first step's derivatives see it (as ifd.jsbsim.fly.closed_loop's start)
    fdm.suspend_integration()
    for _ in range(3):
        fdm.run()
    fdm.resume_integration()
    fdm.set_dt(pl.dt)
    n = pl.n
    e_p, e_att, sat = np.full(n, np.nan), np.full(n, np.nan), np.zeros((n, 4), bool)
    stop, done = "completed", n
    lower, upper = np.array([-1.0, -1.0, -1.0, 0.0]), np.ones(4)
    for k in range(n):
        p, v, R, om, al, be, rho, a_W, omd = lean.state()
        i, j = idx[k], idx[k + 1]
        e = p - s.p_W[i]
        e_p[k] = math.sqrt(float(e @ e))
        e_att[k] = _attitude_error_deg(ex.R_W_B[i], R)
        if not e_p[k] <= limit_m:
            stop, done = lost_reason(e_p[k], limit_m, k * pl.dt), k
            break
        p1, v1, R1, om1 = predict(p, v, R, om, a_W, omd, pl.dt)
        w1 = wind_at(pl.wind, p1, (k + 1) * pl.dt)
        e_a = R1.T @ (v1 - w1)
        al1 = math.atan2(-e_a[2], e_a[0])
        be1 = math.asin(max(-1.0, min(1.0, -e_a[1] / math.sqrt(e_a @ e_a))))
        ctl.delta_R = ff.ifd.R_W_B[j].T @ ex.R_W_B[j] if mode == "exact" else np.eye(3)
        cm = ctl.command(k + 1, p1, v1, R1, om1, rho, w1, al1, be1)
        c = np.empty(4)
        c[:3] = _to_commands(maps, cm.u_asked_rad)
        c[3] = _throttle(prop, cm.T_asked_N)
        if mode == "exact":
            c[:3] += ex.commands[j] - pl.cf_commands[j]
            c[3] += ex.throttle[j] - pl.cf_throttle[j]
        sat[k] = (c < lower) | (c > upper)
        lean.set_commands(np.clip(c, lower, upper))
        lean.set_wind(w1)
        lean.set_tether(_tension(pl.path, p1), p1)
        fdm.run()
        if progress is not None and k % max(1, n // 10) == 0:
            progress(k / n)
    m = slice(0, done)
    total = ErrorStats.of(pl.dt, e_p[m], e_att[m], sat[m], np.zeros((done, 4), bool))
    return StockFlight(feedforward=mode, total=total, stop_reason=stop, steps=done, wall_s=time.perf_counter() - t0)


def _steps(path, laps: float, dt: float) -> int:
    n = int(round(laps * path.lap_s / dt))
    if getattr(path, "bounded", False):  # a table ends: the reference needs two steps beyond the last one flown
        n = min(n, int(math.floor(path.lap_s / dt + 1e-9)) - 1)
    if n < 1:
        raise FlyStockError(f"a flight of {laps:g} laps at dt = {dt:g} s has no step")
    return n


def identified_anchor_m(cond, path, laps: float, dt_s: float) -> float:
    """The anchor's height above sea level that puts the path's mean height (over the samples flown) at the
    identification altitude ``cond.altitude_m``."""
    n = _steps(path, laps, dt_s)
    t = np.arange(n + 2) * dt_s
    return cond.altitude_m - float(path.sample(t[:: max(1, n // 50)]).p_W[:, 2].mean())


def _schedule(path, laps: float, dt: float) -> tuple[float, int, np.ndarray]:
    """``(dt, n, idx)``: a periodic path's step made an integer fraction of its lap (its feed-forward, exact one
    included, solved over one lap and reused every lap, as :mod:`ifd.jsbsim.fly.closed_loop`), the steps flown and the sample
    of every step's reference (n + 2: the prediction looks one step ahead)."""
    if path.periodic:
        per_lap = max(1, int(round(path.lap_s / dt)))
        dt = path.lap_s / per_lap
        n = _steps(path, laps, dt)
        return dt, n, np.arange(n + 2) % per_lap
    n = _steps(path, laps, dt)
    return dt, n, np.arange(n + 2)


def fly_stock(spec: str, path, *, wind=None, laps: float = 1.0, dt_s: float = 1 / 120,
              feedforwards=FEEDFORWARDS, anchor_height_m: float | None = None, max_error_m: float | None = None,
              allow_infeasible: bool = True, progress=None) -> StockComparison:
    """Fly ``laps`` of ``path`` on the stock aircraft of ``spec`` (``jsbsim:NAME[@V,H]``) once per feed-forward
    (module docstring). Without ``anchor_height_m`` the path's mean height is put at the identified altitude."""
    bad = [f for f in feedforwards if f not in FEEDFORWARDS]
    if bad:
        raise FlyStockError(f"unknown feed-forward {bad[0]!r} (known: {', '.join(FEEDFORWARDS)})")
    name, cond = parse_spec(spec)
    dt_s, n, idx = _schedule(path, laps, dt_s)
    t = np.arange(int(idx.max()) + 1) * dt_s
    p_mid = path.sample(t[:: max(1, t.size // 50)]).p_W.mean(axis=0)
    anchor = identified_anchor_m(cond, path, laps, dt_s) if anchor_height_m is None else float(anchor_height_m)
    wind = wind or Wind(z_ground_m=-anchor)
    t_id = time.perf_counter()
    ident = identify(name, cond)
    id_s = time.perf_counter() - t_id
    ac = ident.aircraft
    planet = SpherePlanet(FLIGHT_PLANET_RADIUS_M)
    with private_temp_folder("fly") as tmp, Bridge(ac, planet=planet, anchor_height_m=anchor) as br:
        rho, g_W = br.environment(p_mid)
        ff = feedforward(ac, path, t, wind, rho=rho, g=float(np.linalg.norm(g_W)))
        plan = FlightPlan.of(ff, idx[:n])
        if not allow_infeasible and plan.feasible_fraction < 1.0:
            raise InfeasiblePath(plan)
        tc = _Tethered(name, cond, planet, tmp, freeze_governors=False)
        fa2 = None
        try:
            steady = _governed_start(tc)
            fa2 = ForeignAircraft(str(tmp / tc.fa.name), flaps_norm=cond.flaps_norm, gear_down=cond.gear_down)
            if not fa2.fdm.load_planet(str(tmp / "planet.xml"), False):
                raise FlyStockError(f"JSBSim could not load the planet for {name!r}")
            model = ExactModel(fa2, cond)
            s = ff.sample
            f_ext = np.array([_tension(path, p) * (-p / math.sqrt(p @ p)) if path.tethered else np.zeros(3)
                              for p in s.p_W])
            def part(a, b):  # the exact feed-forward is the first half of the progress, the flights the second
                return None if progress is None else (lambda f: progress(a + (b - a) * f))

            exact = exact_along(model, ident, tc.maps, br, ff, f_ext, progress=part(0.0, 0.5))
            if not allow_infeasible and not exact.converged.all():
                raise NoExactTrim(exact)
            pl = _Plant(tc=tc, steady=steady, br=br, ident=ident, path=path, wind=wind, dt=dt_s, n=n, idx=idx, ff=ff,
                        exact=exact,
                        cf_throttle=np.array([_throttle(ident.propulsion, float(T)) for T in ff.ifd.T]),
                        cf_commands=np.array([_to_commands(tc.maps, u) for u in ff.ifd.u]), g_W=g_W)
            limit = max_error_m if max_error_m is not None else max(path.L_m or 0.0, 100.0)
            k = len(feedforwards)
            flights = {m: _fly_one(pl, m, limit, part(0.5 + 0.5 * i / k, 0.5 + 0.5 * (i + 1) / k))
                       for i, m in enumerate(feedforwards)}
            if progress is not None:
                progress(1.0)
        finally:
            tc.close()
            if fa2 is not None:
                fa2.close()
    return StockComparison(aircraft=name, spec=spec, path=path.to_summary(), wind=wind.to_summary(), dt_s=dt_s,
                           anchor_height_m=anchor, plan=plan, exact=exact, flights=flights, identification_s=id_s)
