"""Engines at steady state for the exact trim: RPM and spool settled by JSBSim's own ``GetSteadyState``, and the
constant-speed propeller's governor solved at its fixed point.

How FGTrim settles engines (``FGTrimAxis::setThrottlesPct``): after every throttle move it runs the models once
and calls ``FGPropulsion::GetSteadyState``, a time march of each engine alone (``Calculate`` at a 0.5 s step until
the thrust changes by less than 1e-4 lbf for 120 steps). For a fixed-pitch propeller, a turbine's spools or a
rocket that march converges; one call leaves the thrust settled to ~1e-8 relative on a twin (c310), so here it
is repeated until the thrust and RPM of every engine stop changing (1e-12 relative).

A constant-speed propeller's governor (``FGPropeller::GetPowerRequired``: ``Pitch -= (rpm_req - RPM) dt``) is
unstable at that 0.5 s step, so the march bangs the blade angle between its stops. Its steady state is known
without marching: the governor is at rest when the propeller turns at the lever's RPM, ``rpm_req = MinRPM +
(MaxRPM - MinRPM) advance``, or when the blade angle sits on a stop. So the propeller is put in manual pitch and
the blade angle that makes the settled RPM equal ``rpm_req`` is solved (a bracketed secant, per engine; the
settled RPM falls as the blade angle grows); below the fine stop or beyond the coarse stop the blade angle is the
stop, as the governor would leave it. ``rpm_req`` and the stops are JSBSim's own numbers, measured once by one
step of the governor itself (:meth:`SteadyEngines.probe_governors`), since the Python module exposes neither.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ifd.jsbsim.stock.stock_fdm import ForeignAircraft
from ifd.numerics.bracket_root import illinois
from ifd.numerics.stationary import stationary

#: Stationarity of repeated ``GetSteadyState`` calls (relative change of thrust and RPM).
STEADY_RTOL = 1e-12
#: The governor's fixed point: |RPM - rpm_req| <= GOVERNOR_RTOL rpm_req (FAST_RTOL inside ``quick``).
GOVERNOR_RTOL = 1e-12
FAST_RTOL = 1e-9
_MAX_STEADY_CALLS = 40
#: The time step of the governor probe [s]: small, so that one step stays between the stops.
_PROBE_DT = 1e-4
_MAX_SECANT = 40


class EngineError(ValueError):
    """Engines that cannot be brought to a steady state this way (one line: why)."""


@dataclass(frozen=True)
class Governor:
    """One constant-speed propeller: its engine index, the RPM its lever asks for and its blade-angle stops."""

    engine: int
    rpm_req: float
    pitch_min_deg: float
    pitch_max_deg: float


class SteadyEngines:
    """Settles the engines of one :class:`ForeignAircraft` at the state of its last model pass."""

    def __init__(self, fa: ForeignAircraft):
        self.fa = fa
        self.governors: tuple[Governor, ...] = ()
        self.steady_calls = 0
        self.restarts = 0  # settlings that found a stopped propeller and started its engine again
        self.fast = False
        self._slope: dict[int, float] = {}  # d(rpm_req - RPM)/d(blade angle) of the last solve, per engine
        self._thrust = tuple(f"propulsion/engine[{i}]/thrust-lbs" for i in range(fa.n_engines))
        #: the engines with a propeller (the order of :meth:`state`'s ``propeller_rpm``) and with a blade angle (of
        #: its ``blade_angle_deg``)
        self.rpm_engines = tuple(i for i in range(fa.n_engines) if fa.has(f"propulsion/engine[{i}]/propeller-rpm"))
        self.blade_engines = tuple(i for i in range(fa.n_engines) if fa.has(f"propulsion/engine[{i}]/blade-angle"))
        self._rpm = tuple(f"propulsion/engine[{i}]/propeller-rpm" for i in self.rpm_engines)

    # --- the governor's numbers, from one governor step -----------------------------------------
    def probe_governors(self) -> tuple[Governor, ...]:
        """Measure ``rpm_req`` and the stops of every constant-speed propeller, then leave it in manual pitch.

        Call with the engines running after a ``run_ic`` at a flight state. One ``run()`` at a 1e-4 s step
        with the governor on moves the blade angle by ``-(rpm_req - RPM) dt`` (the RPM before the step), so
        ``rpm_req = RPM + (pitch_before - pitch_after) / dt``; a blade angle of +-1000 deg is clamped to the stops
        by the same step. The state moves by one step; the caller writes its own next IC.
        """
        fa = self.fa
        engines = fa.governed_engines()
        if not engines:
            return ()
        dt0, dt = fa.fdm.get_delta_t(), _PROBE_DT
        stops = {}
        fa.fdm.set_dt(dt)
        try:
            for i in engines:
                base = f"propulsion/engine[{i}]"
                fa.set(f"{base}/constant-speed-mode", 1)
                stops[i] = []
                for pitch in (-1000.0, 1000.0):
                    fa.set(f"{base}/blade-angle", pitch)
                    fa.fdm.run()
                    stops[i].append(fa.get(f"{base}/blade-angle"))
        finally:
            fa.fdm.set_dt(dt0)
        for i in engines:  # manual pitch, fine (a feathered start does not turn): the march is stable there
            fa.set(f"propulsion/engine[{i}]/constant-speed-mode", 0)
            fa.set(f"propulsion/engine[{i}]/blade-angle", stops[i][0] + 0.25 * (stops[i][1] - stops[i][0]))
        fa.run_ic()
        self.march()
        out = []
        for i in engines:
            base = f"propulsion/engine[{i}]"
            lo, hi = stops[i]
            if not fa.get(f"{base}/propeller-rpm") > 200.0:
                raise EngineError(f"{fa.name}: engine {i} does not run after JSBSim's propulsion/set-running: its "
                                  f"propeller turns at {fa.get(f'{base}/propeller-rpm'):.4g} rpm at a fine blade "
                                  "angle (its governor needs 200 rpm)")
            fa.set(f"{base}/constant-speed-mode", 1)
            mid = 0.5 * (lo + hi)
            fa.set(f"{base}/blade-angle", mid)
            rpm = fa.get(f"{base}/propeller-rpm")
            fa.fdm.set_dt(dt)
            try:
                fa.fdm.run()
            finally:
                fa.fdm.set_dt(dt0)
            after = fa.get(f"{base}/blade-angle")
            if not lo < after < hi:
                raise EngineError(f"{fa.name}: the governor of engine {i} left its range in one step; its RPM "
                                  "set-point cannot be measured")
            out.append(Governor(i, rpm + (mid - after) / dt, lo, hi))
            fa.set(f"{base}/constant-speed-mode", 0)
            fa.set(f"{base}/blade-angle", mid)
        self.governors = tuple(out)
        fa.run_ic()
        return self.governors

    # --- settling -----------------------------------------------------------------------------
    def _engine_values(self) -> np.ndarray:
        return self.fa.values(self._thrust + self._rpm)

    def march(self) -> np.ndarray | None:
        """``GetSteadyState`` repeated until every thrust and RPM is stationary; returns them (one call only when
        ``fast``, returning None)."""
        prop = self.fa.fdm.get_propulsion()
        if self.fast:  # one call, nothing compared (a solver step's settling: the caller reads what it needs)
            prop.get_steady_state()
            self.steady_calls += 1
            return None
        prev = self._engine_values()  # as the last model pass left them: already steady if one call keeps them
        for _ in range(_MAX_STEADY_CALLS):
            prop.get_steady_state()
            self.steady_calls += 1
            y = self._engine_values()
            if stationary(y, prev, STEADY_RTOL):
                return y
            prev = y
        return prev

    def quick(self, fast: bool = True) -> "_Quick":
        """Inside (a ``with``), one ``GetSteadyState`` call per settling and the governors to ``FAST_RTOL``: what a
        solver step or a differenced Jacobian needs (~1e-8 of thrust on a twin's slow propeller); a certified
        evaluation runs outside, to stationarity."""
        return _Quick(self, fast)

    def _rpm_of(self, g: Governor, pitch: float) -> float:
        """The settled propeller RPM of governed engine ``g`` at blade angle ``pitch`` [deg] (manual pitch)."""
        self.fa.set(f"propulsion/engine[{g.engine}]/blade-angle", pitch)
        self.march()
        return self.fa.get(f"propulsion/engine[{g.engine}]/propeller-rpm")

    def settle(self) -> None:
        """The engines at steady state at the last model pass's inflow: marched, governors at their fixed point. An
        engine whose propeller stopped there (0 rpm: JSBSim's piston engine then stops for good, and a search that
        once led it there would go on with a dead engine) is started again and settled once more."""
        if not self.fa.n_engines:
            return
        self._settle()
        if self._rpm and self._restart_stopped():
            self._settle()

    def _settle(self) -> None:
        self.march()
        for g in self.governors:
            self._solve_governor(g)

    def _restart_stopped(self) -> bool:
        """Start every engine whose propeller turns at 0 rpm again (``FGEngine::InitRunning``: running, 2 x its idle
        RPM), then one pass at zero time step so that JSBSim takes the FCS's mixture and throttle again (InitRunning
        sets its own mixture). Whether any was."""
        fa = self.fa
        stopped = self.stopped(fa.values(self._rpm))
        if not stopped:
            return False
        prop = fa.fdm.get_propulsion()
        for i in stopped:
            prop.get_engine(i).init_running()
        dt0 = fa.fdm.get_delta_t()
        fa.fdm.set_dt(0.0)
        try:
            fa.fdm.run()
        finally:
            fa.fdm.set_dt(dt0)
        self.restarts += 1
        return True

    def stopped(self, rpm) -> list[int]:
        """The engines whose propeller does not turn, of ``rpm`` (in :attr:`rpm_engines` order)."""
        return [i for i, r in zip(self.rpm_engines, rpm) if not r > 0.0]

    def _solve_governor(self, g: Governor) -> float:
        """The blade angle [deg] at which the settled RPM is ``rpm_req`` (a stop when none is in range).

        ``h(pitch) = rpm_req - RPM(pitch)`` grows with the blade angle. From the current blade angle (the previous
        solution) secant steps with the last solve's slope; when they do not converge, steps of 0.01 deg, growing
        fourfold, bracket the root and :func:`ifd.numerics.bracket_root.illinois` solves it. The engines are independent at a given state, so the governors are solved one after the other.
        """
        lo, hi = g.pitch_min_deg, g.pitch_max_deg
        x = min(max(self.fa.get(f"propulsion/engine[{g.engine}]/blade-angle"), lo), hi)
        tol = (FAST_RTOL if self.fast else GOVERNOR_RTOL) * g.rpm_req

        def h(p):
            return g.rpm_req - self._rpm_of(g, p)

        hx = h(x)
        if abs(hx) <= tol:
            return x
        slope = self._slope.get(g.engine)
        if slope:  # secant steps from the last solve's slope: one or two marches near the previous solution
            for _ in range(6):
                x2 = min(max(x - hx / slope, lo), hi)
                h2 = h(x2)
                if abs(h2) <= tol:
                    if x2 != x:
                        self._slope[g.engine] = (h2 - hx) / (x2 - x) or slope
                    return x2
                if x2 == x or not abs(h2) < abs(hx):
                    break
                slope = (h2 - hx) / (x2 - x) or slope
                x, hx = x2, h2
        d = 0.01 if hx < 0 else -0.01
        while abs(hx) > tol:
            x2 = min(max(x + d, lo), hi)
            if x2 == x:  # already on the stop it would step beyond: the governor rests there (JSBSim is at x)
                return x
            h2 = h(x2)
            if abs(h2) <= tol:
                return x2
            if (h2 > 0) != (hx > 0):
                a, b, ha, hb = (x, x2, hx, h2) if x < x2 else (x2, x, h2, hx)
                self._slope[g.engine] = (hb - ha) / (b - a)
                return illinois(h, a, b, ha, hb, ftol=tol, xtol=1e-13, maxiter=_MAX_SECANT)
            if x2 in (lo, hi):
                return x2  # no blade angle reaches rpm_req: the governor rests on this stop
            x, hx, d = x2, h2, 4.0 * d
        return x

    def state(self) -> dict:
        """Thrust [lbf], propeller RPM and blade angles [deg] of every engine now (for the record)."""
        fa = self.fa
        out = {"thrust_lbf": [fa.get(n) for n in self._thrust], "propeller_rpm": [fa.get(n) for n in self._rpm]}
        out["blade_angle_deg"] = [fa.get(f"propulsion/engine[{i}]/blade-angle") for i in self.blade_engines]
        out["governor_rpm_req"] = [g.rpm_req for g in self.governors]
        return out


class _Quick:
    """:meth:`SteadyEngines.quick`'s context: the flag set, then put back (a class, not a generator: it is entered at
    every evaluation, where a generator's context costs several microseconds)."""

    __slots__ = ("engines", "fast", "saved")

    def __init__(self, engines: SteadyEngines, fast: bool):
        self.engines, self.fast = engines, fast

    def __enter__(self):
        self.saved, self.engines.fast = self.engines.fast, self.fast
        return self

    def __exit__(self, *exc):
        self.engines.fast = self.saved
        return False
