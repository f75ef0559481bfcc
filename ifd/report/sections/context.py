"""One report run's context: the case, the output folder, and every result computed once (cached, timed).

Each result is a property computed on first use inside a timed step; a result whose computation raised keeps
its exception, re-raised to every section that reads it (so a failing JSBSim run is run once, and every section
that needs it says why).
"""
from __future__ import annotations

import contextlib
import time
from pathlib import Path

from ifd.aircraft.parameters import Aircraft
from ifd.compare.convention_signs import LiveConventions, live_conventions
from ifd.jsbsim.checks.stock_tether import identification_anchor_m, real_aircraft_check
from ifd.jsbsim.stock.identified_file import load_any_aircraft
from ...compare.existence_at_circle import ExistenceAtCircle, existence_at_circle
from ...compare.fly_experiments import (Experiment, circle_experiments, figure_eight_experiments,
                                        robustness_experiments)
from ...compare.forward import ForwardSweep, forward_sweep
from ifd.compare.convention_table import jsbsim_frame_checks
from ifd.compare.feasibility import FlightCondition, Margins, flight_condition, margins
from ifd.compare.reproduction import PaperReproduction, reproduce
from ifd.compare.stock_vs_fgtrim import JSBSimAircraft, compare_all
from ifd.compare.tension_sweep import TensionSweep, tension_sweep
from ifd.jsbsim.checks.circle import Circle
from ...jsbsim.results import RealTetherCheck, SuiteResult
from ifd.jsbsim.checks.suite import run_suite
from ..case import Case
from .base import NotAvailable
from ifd.jsbsim.bridge.quiet_import import reraise_interrupt


#: Phases of the small JSBSim runs (the untethered circle, the nearest feasible circle): residuals only.
SMALL_SUITE_POINTS = 8


class _Result:
    """A cached, timed property of :class:`Context`; the step name is what ``timings`` and progress show."""

    def __init__(self, step: str):
        self.step = step

    def __set_name__(self, owner, name):
        self.name = name

    def __call__(self, fn):
        self.fn = fn
        self.__doc__ = fn.__doc__
        return self

    def __get__(self, ctx, owner=None):
        if ctx is None:
            return self
        if self.name not in ctx._cache:
            try:
                with ctx.step(self.step):
                    ctx._cache[self.name] = (True, self.fn(ctx))
            except Exception as exc:  # noqa: BLE001 - kept, re-raised to each reader
                reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
                ctx._cache[self.name] = (False, exc)
        ok, val = ctx._cache[self.name]
        if not ok:
            raise val
        return val


class Context:
    """Shared state of one report run: the case, the output folder, cached results, timings, progress."""

    def __init__(self, case: Case, out: Path, progress=None):
        self.case = case
        self.out = out
        self.progress = progress if progress is not None else (lambda msg: None)
        self.timings: dict[str, float] = {}
        self._cache: dict[str, tuple[bool, object]] = {}
        self._stack: list[float] = []

    def preset(self, name: str, value) -> None:
        """Give result ``name`` a value without computing it (tests render sections from made-up results)."""
        self._cache[name] = (True, value)

    @contextlib.contextmanager
    def step(self, name: str):
        """Time a step; ``timings`` records exclusive times (a nested step's time is not counted twice)."""
        self.progress(f"{name} ...")
        t0 = time.perf_counter()
        self._stack.append(0.0)
        try:
            yield
        finally:
            dt = time.perf_counter() - t0
            nested = self._stack.pop()
            if self._stack:
                self._stack[-1] += dt
            self.timings[name] = self.timings.get(name, 0.0) + dt - nested
            if dt >= 1.0:
                self.progress(f"{name}: {dt:.1f} s")

    @_Result("load aircraft")
    def aircraft(self) -> Aircraft:
        return load_any_aircraft(self.case.aircraft)

    @_Result("IFD sweep (ifd.tether.circle_solution)")
    def sweep(self) -> TensionSweep:
        return tension_sweep(self.aircraft, self.case)

    @_Result("forward model (ifd.aircraft.dynamics)")
    def forward(self) -> ForwardSweep:
        c, sw = self.case, self.sweep
        return forward_sweep(self.aircraft, sw.solutions, sw.tensions_N, c.rho_kgm3, c.g_mps2, c.speed_mps)

    @_Result("flight condition (ifd.compare.feasibility)")
    def flight_condition(self) -> FlightCondition:
        sw = self.sweep
        return flight_condition(sw.summaries, sw.tensions_N, sw.focus_index)

    @_Result("feasibility margins (ifd.compare.feasibility)")
    def margins(self) -> Margins:
        c, sw = self.case, self.sweep
        d = sw.summaries[sw.focus_index]
        return margins(self.aircraft, c.tether_length_m, c.speed_mps, sw.focus_N, float(d["radius_m"]),
                       clockwise=c.clockwise, rho=c.rho_kgm3, g=c.g_mps2)

    def _small_suite(self, speed_mps: float, F_ext_N: float) -> SuiteResult:
        """The JSBSim trim residuals alone (few phases, no flight, no turn trim) of the case's circle at another
        speed or tension."""
        c = self.case
        circle = Circle(L=c.tether_length_m, v0=speed_mps, F_ext=F_ext_N, clockwise=c.clockwise,
                        **c.geometry_kwargs())
        return run_suite(self.aircraft, circle, points=SMALL_SUITE_POINTS, revolutions=0.0, turn_speeds=(),
                         progress=self.progress)

    @_Result("JSBSim: the case's circle untethered (eta = 0)")
    def jsbsim_eta0(self) -> SuiteResult:
        return self._small_suite(self.case.speed_mps, 0.0)

    @_Result("JSBSim: the nearest feasible circle")
    def jsbsim_nearest(self) -> SuiteResult:
        v = self.margins.nearest_speed_mps
        if v is None:
            raise ValueError("no feasible speed at the case's tension and geometry")
        return self._small_suite(v, self.sweep.focus_N)

    @_Result("JSBSim checks (ifd.jsbsim)")
    def jsbsim(self) -> SuiteResult:
        """The JSBSim suite at the focus circle, with the report's parts: the residuals over the whole sweep, every
        branch, the rotating Earth and the frame experiments of :mod:`ifd.compare.convention_table` (part by part)."""
        c, sw = self.case, self.sweep
        circle = Circle(L=c.tether_length_m, v0=c.speed_mps, F_ext=sw.focus_N, clockwise=c.clockwise,
                        **c.geometry_kwargs())
        return run_suite(self.aircraft, circle, points=c.checks["jsbsim_points"],
                         revolutions=c.checks["flight_revolutions"], turn_speeds=None if c.checks["turn_trim"] else (),
                         sweep_tensions_N=sw.tensions_N, branches=True,
                         earth_residuals=c.checks.get("jsbsim_earth", True), frame_checks=jsbsim_frame_checks,
                         progress=self.progress)

    @_Result("JSBSim: the circle on the tethered real aircraft (ifd.jsbsim.checks.stock_tether)")
    def jsbsim_real_aircraft(self) -> RealTetherCheck:
        """The case's circle on a tethered copy of the real JSBSim aircraft a ``jsbsim:NAME`` case names (its anchor
        at the identification altitude minus the circle's height, as ``ifd check`` places it)."""
        c = self.case
        circle = Circle(L=c.tether_length_m, v0=c.speed_mps, F_ext=self.sweep.focus_N, clockwise=c.clockwise,
                        **c.geometry_kwargs())
        return real_aircraft_check(c.aircraft, self.aircraft, circle, points=c.checks["jsbsim_points"],
                                   anchor_height_m=identification_anchor_m(c.aircraft, circle))

    @_Result("conventions (ifd.compare.convention_table)")
    def conventions(self) -> LiveConventions:
        """The conventions table checked live, with the JSBSim suite's sign experiments when it ran."""
        if not self.case.checks["jsbsim"]:
            return live_conventions(None, "switched off in the case file ([checks] jsbsim = false)")
        try:
            suite = self.jsbsim
        except Exception as exc:  # noqa: BLE001 - shown as a failed JSBSim row, the numpy rows stand
            reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
            return live_conventions(exc)
        return live_conventions(suite)

    @_Result("existence (ifd.existence.analysis)")
    def existence(self) -> ExistenceAtCircle:
        sw, c = self.sweep, self.case
        return existence_at_circle(self.aircraft, sw.summaries[sw.focus_index], sw.focus_N, c.speed_mps, c.rho_kgm3)

    @_Result("reproduction of Franchi & Gabellieri (ifd.compare.reproduction)")
    def paper(self) -> PaperReproduction:
        return reproduce(self.progress)

    def _fly_wanted(self, experiment: str) -> dict:
        """The case's ``[fly]`` lengths when it flies ``experiment``; NotAvailable when JSBSim or it is off."""
        c = self.case
        if not c.checks["jsbsim"]:
            raise NotAvailable("needs JSBSim, switched off in the case file ([checks] jsbsim = false)")
        if experiment not in c.fly["experiments"]:
            raise NotAvailable(f"not in the case file's [fly] experiments ({', '.join(c.fly['experiments'])})")
        return c.fly

    @_Result("fly: Franchi & Gabellieri's circle closed loop (ifd.compare.fly_experiments)")
    def fly_circle(self) -> tuple[Experiment, ...]:
        return circle_experiments(self._fly_wanted("circle")["circle_revolutions"])

    @_Result("fly: the figure-eight in shear wind (ifd.compare.fly_experiments)")
    def fly_figure_eight(self) -> tuple[Experiment, ...]:
        return figure_eight_experiments(self._fly_wanted("figure_eight")["figure_eight_loops"])

    @_Result("fly: robustness, mismatch and turbulence (ifd.compare.fly_experiments)")
    def fly_robustness(self) -> tuple[Experiment, ...]:
        f = self._fly_wanted("robustness")
        return robustness_experiments(f["robustness_revolutions"], f["robustness_loops"])

    @_Result("JSBSim aircraft against FGTrim (ifd.compare.stock_vs_fgtrim)")
    def jsbsim_aircraft(self) -> JSBSimAircraft:
        """The case's ``[jsbsim_aircraft] names`` identified and compared with FGTrim (level flight, 30 deg turn)."""
        return compare_all(self.case.data["jsbsim_aircraft"]["names"], climb=False, progress=self.progress)
