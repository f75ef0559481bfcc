"""The JSBSim check suite: every check of one circle, part by part (when one part raises, the others still run
and the suite records which part failed and why), and the verdict of ``ifd check`` against tolerances.

Parts: check 1 (:mod:`ifd.jsbsim.checks.residuals`), check 2 (:mod:`ifd.jsbsim.checks.open_loop`), check 3
(:mod:`ifd.jsbsim.checks.turn_trim`), check 4 (:mod:`ifd.jsbsim.checks.signs`); on request the report's extra parts (check 1 over
a sweep of tensions, every branch of the balance, the rotating Earth, and frame experiments passed in).
"""
from __future__ import annotations

import contextlib
import time

from ifd.aircraft.parameters import Aircraft
from ifd.jsbsim.bridge.fdm import Bridge
from ifd.jsbsim.bridge.quiet_import import jsbsim_version, reraise_interrupt
from ifd.jsbsim.checks.circle import Circle, NoIFDSolution
from ifd.jsbsim.checks.open_loop import FLIGHT_PLANET_RADIUS_M, flight_along_parallel
from ifd.jsbsim.checks.residuals import branch_residuals, residual_sweep, trim_residuals
from ifd.jsbsim.checks.signs import sign_checks
from ifd.jsbsim.checks.stock_tether import real_aircraft_check
from ifd.jsbsim.checks.turn_trim import turn_trim_comparison
from ifd.jsbsim.results import PlanetDesc, SignCheck, SuiteResult
from ifd.jsbsim.xml.planet import SpherePlanet

#: The parts of the suite, in the order they run (the keys of ``SuiteResult.errors``).
PARTS = ("trim_residuals", "flight_along_parallel", "flight_python_tether", "turn_trim_comparison", "sign_checks",
         "trim_sweep", "frame_checks", "branch_residuals", "earth")


class _Parts:
    """Runs each part, keeps its result or the one-line reason it raised."""

    def __init__(self, progress):
        self.errors: dict[str, str] = {}
        self.progress = progress

    def run(self, name: str, fn):
        if self.progress is not None:
            self.progress(f"JSBSim: {name.replace('_', ' ')} ...")
        try:
            return fn()
        except NoIFDSolution:  # the circle itself is the input error: no part can check it
            raise
        except Exception as exc:  # noqa: BLE001 - recorded per part, the other parts still run
            reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
            self.errors[name] = f"{type(exc).__name__}: {' '.join(str(exc).split())}"
            return None

    def with_bridge(self, name: str, make_bridge, fn):
        """``fn(bridge)`` in a fresh bridge made by ``make_bridge()`` (closed afterwards)."""
        def go():
            with make_bridge() as br:
                return fn(br)
        return self.run(name, go)


def _planet_desc(earth: bool, planet: SpherePlanet) -> PlanetDesc:
    return PlanetDesc(None, None) if earth else PlanetDesc(planet.radius_m, planet.g0)


def _frames_as_sign_checks(rows) -> list[SignCheck]:
    return [SignCheck(name=r["name"], expected=r["expected"], observed=r["observed"], ok=bool(r["ok"]),
                      row=r.get("row"), rel_error=r.get("rel_error")) for r in rows]


#: The two time steps [s] the flights of a check are flown at (their difference estimates the integration error).
DEFAULT_DTS = (1 / 120, 1 / 480)


def run_suite(aircraft: Aircraft, circle: Circle, *, points: int = 36, revolutions: float = 3.0,
              dts=DEFAULT_DTS, earth: bool = False, planet: SpherePlanet | None = None,
              flight_planet: SpherePlanet | None = None, anchor_height_m: float = 0.0, turn_speeds=None,
              turn_banks_deg=(0.0, 15.0, 30.0), tether_stiffness_N_m: float = 0.0, sweep_tensions_N=None,
              branches: bool = False, earth_residuals: bool = False, frame_checks=None,
              progress=None, real_aircraft: str | None = None) -> SuiteResult:
    """Every JSBSim check of ``circle`` (:class:`ifd.jsbsim.checks.circle.Circle`) for ``aircraft``.

    ``points``: phases for the residuals; ``revolutions`` flown at each time step of ``dts`` [s] (0 skips the
    flights); ``planet`` (default: R = 1e9 m) carries the static checks, ``flight_planet`` (default: R =
    :data:`~ifd.jsbsim.checks.open_loop.FLIGHT_PLANET_RADIUS_M`) the flights; ``earth``: JSBSim's rotating WGS84 Earth
    instead; ``anchor_height_m`` [m]; ``turn_speeds`` [m/s] (None: the default grid, ``()``: no turn trim) at
    Euler rolls ``turn_banks_deg``; ``tether_stiffness_N_m`` [N/m] for the flights. The report's parts:
    ``sweep_tensions_N`` (check 1 at each tension), ``branches``, ``earth_residuals`` (check 1 on the rotating
    Earth) and ``frame_checks`` (a callable ``bridge -> list[dict]`` of further sign experiments).
    ``progress``: a callable taking one line per part. Each part that raises is None with its reason in
    ``errors``; :class:`~ifd.jsbsim.checks.circle.NoIFDSolution` (the IFD has no steady circle to check) is raised.
    ``real_aircraft``: the ``jsbsim:NAME[@V,H]`` that ``aircraft`` was identified from; the circle is then also
    flown on a tethered copy of that real aircraft (:func:`ifd.jsbsim.checks.stock_tether.real_aircraft_check`, on the
    static checks' sphere), first, and an aircraft that cannot carry it raises (a ``ValueError``: a user error).
    """
    planet = None if earth else (planet or SpherePlanet())
    if flight_planet is None and not earth:
        flight_planet = SpherePlanet(FLIGHT_PLANET_RADIUS_M)
    parts = _Parts(progress)
    real = None
    if real_aircraft is not None:  # first, and not caught: an aircraft that cannot carry the check is a user error
        if progress is not None:
            progress("JSBSim: the circle on the real aircraft ...")
        real = real_aircraft_check(real_aircraft, aircraft, circle, points=points, planet=planet,
                                   anchor_height_m=anchor_height_m)

    def static():
        return Bridge(aircraft, planet=planet, earth=earth, anchor_height_m=anchor_height_m)

    t0 = time.perf_counter()
    with contextlib.ExitStack() as stack:
        br = parts.run("bridge", lambda: stack.enter_context(static()))
        trim = parts.run("trim_residuals", lambda: trim_residuals(_need(br), aircraft, circle, points))
        fl = fl_py = None
        if revolutions > 0:
            def flights(bf):
                a = parts.run("flight_along_parallel", lambda: flight_along_parallel(
                    bf, aircraft, circle, revolutions, dts, stiffness_N_m=tether_stiffness_N_m))
                b = parts.run("flight_python_tether", lambda: flight_along_parallel(
                    bf, aircraft, circle, revolutions, dts, tether="python", modes=False))
                return a, b

            fl, fl_py = parts.with_bridge("flight_bridge", lambda: Bridge(
                aircraft, planet=flight_planet, earth=earth, anchor_height_m=anchor_height_m), flights) or (None, None)
        tt = parts.run("turn_trim_comparison", lambda: turn_trim_comparison(
            _need(br), aircraft, turn_speeds, turn_banks_deg))
        sc = parts.run("sign_checks", lambda: sign_checks(_need(br), aircraft))
    wall = time.perf_counter() - t0
    extra = _report_parts(parts, static, aircraft, circle, points, sweep_tensions_N, branches, earth_residuals,
                          frame_checks, anchor_height_m)
    if extra["frames"] is not None:
        sc = tuple(sc or ()) + tuple(_frames_as_sign_checks(extra["frames"]))
    extended = sweep_tensions_N is not None or branches or earth_residuals or frame_checks is not None
    return SuiteResult(jsbsim_version=jsbsim_version(), aircraft=aircraft.name, planet=_planet_desc(earth, planet),
                       anchor_height_m=anchor_height_m, trim=trim, flight=fl, flight_python=fl_py, turn_trim=tt,
                       signs=sc, wall_s=wall, errors=dict(parts.errors), sweep=extra["sweep"],
                       branches=extra["branches"], earth=extra["earth"], tension_N=circle.F_ext, extended=extended,
                       real_aircraft=real)


def _need(br: Bridge | None) -> Bridge:
    if br is None:
        raise RuntimeError("the JSBSim bridge for the static checks could not be built (see the part 'bridge')")
    return br


def _report_parts(parts: _Parts, static, aircraft, circle, points, sweep_tensions_N, branches, earth_residuals,
                  frame_checks, anchor_height_m) -> dict:
    """The report's extra parts, each in its own bridge."""
    out = dict(sweep=None, frames=None, branches=None, earth=None)
    if sweep_tensions_N is not None:
        out["sweep"] = parts.with_bridge("trim_sweep", static, lambda br: residual_sweep(
            br, aircraft, circle, sweep_tensions_N, points))
    if frame_checks is not None:
        out["frames"] = parts.with_bridge("frame_checks", static, frame_checks)
    if branches:
        out["branches"] = parts.with_bridge("branch_residuals", static, lambda br: branch_residuals(br, aircraft, circle))
    if earth_residuals:
        out["earth"] = parts.with_bridge("earth", lambda: Bridge(aircraft, earth=True, anchor_height_m=anchor_height_m),
                                         lambda br: trim_residuals(br, aircraft, circle, points))
    return out
