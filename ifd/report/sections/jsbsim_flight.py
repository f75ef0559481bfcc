"""Section "Flight along the parallel in JSBSim": open-loop flight from the IFD state, per time step."""
from __future__ import annotations

import numpy as np

from ...compare.richardson import lowest_order, richardson_tolerance
from ...jsbsim.results import FLIGHT_PYTHON_TETHER_NOTE, Flight, FlightSeries, SuiteResult
from .. import figures
from ..model import INFO, Check, Figure, Section, Table
from .base import NotAvailable, SectionSpec
from .context import Context

TITLE = "Flight along the parallel in JSBSim"
CHECKS = (("flight_radius", "open-loop flight along the parallel: radius deviation at the finest step"),)
SHOWN = ("dt_s", "steps", "max_radius_error_m", "max_height_error_m", "max_speed_error_mps", "max_bank_error_deg",
         "max_alpha_error_deg", "max_beta_deg")
SERIES = FlightSeries.KEYS[1:]  # the deviations (after t_s)


def _scalar_rows(fl: Flight) -> tuple[list[str], list[dict]]:
    """Each run's scalar summary (the table and summary.json show the same numbers)."""
    rows = [{k: v for k, v in r.to_summary(series=False).items() if not isinstance(v, (list, dict))} for r in fl.runs]
    return list(rows[0]), rows


def _tables(sec: Section, js: SuiteResult) -> list[dict]:
    cols, rows = _scalar_rows(js.flight)
    shown = [k for k in SHOWN if k in cols]
    sec.tables.append(Table("jsbsim_flight", "Largest deviation from the IFD circle per time step", cols,
                            [[r[k] for k in cols] for r in rows], display=shown))
    if js.flight_python is not None and js.flight_python.runs:
        pcols, prows = _scalar_rows(js.flight_python)
        sec.tables.append(Table("jsbsim_flight_python_tether", "The same flight with the tether direction written "
                                "from Python before each step", pcols, [[r[k] for k in pcols] for r in prows],
                                display=[k for k in shown if k in pcols],
                                note=FLIGHT_PYTHON_TETHER_NOTE))
    fl = js.flight
    extra = []
    if fl.planet_radius_m:
        extra.append(f"planet radius for the flight {fl.planet_radius_m:.3g} m")
    if fl.integrators:
        extra.append("JSBSim integrators " + ", ".join(f"{k}: {v}" for k, v in fl.integrators.items()))
    if extra:
        sec.paragraphs.append("Set-up: " + "; ".join(extra) + ".")
    return rows


def _series(ctx: Context, sec: Section, fl: Flight) -> None:
    panels: dict = {}
    srows = []
    for r in fl.runs:
        ts = r.series
        t = np.asarray(ts.t_s, dtype=float)
        for k in SERIES:
            panels.setdefault(k, {})[f"dt = 1/{1 / r.dt_s:.0f} s"] = (t, np.asarray(getattr(ts, k), dtype=float))
        cols = [getattr(ts, k) for k in SERIES]
        srows += [[r.dt_s, ts.t_s[j]] + [c[j] for c in cols] for j in range(len(t))]
    if not srows:
        return
    sec.tables.append(Table("jsbsim_flight_series", "Flight time series (deviation from the IFD circle)",
                            ["dt_s", "t_s", *SERIES], srows, render=False))
    fig = Figure("jsbsim_flight", "Deviation from the IFD circle over time, per time step",
                 data=["jsbsim_flight_series"])
    fig.files = figures.timeseries_figure(ctx.out / "figures" / fig.id, panels)
    sec.figures.append(fig)


def _verdict(sec: Section, fl: Flight) -> None:
    v = fl.verdict
    sec.checks.append(Check("flight_cause", "cause of the deviation", INFO, detail=f"{v.kind}: {v.reason}"))
    sec.paragraphs.append(f"Verdict: {v.kind}: {v.reason}.")
    for key, title, unit in (("observed_order", "observed convergence order of the deviation with dt", ""),
                             ("max_mode_real_part_per_s", "largest real part of the circle's open-loop modes", "1/s"),
                             ("mode_growth_over_run", "growth of that mode over the run", "x")):
        value = getattr(v, key)
        if value is not None:
            sec.checks.append(Check(f"flight_{key}", title, INFO, float(value), None, "", unit))


def _radius_check(sec: Section, fl: Flight, tol_fixed_m: float) -> None:
    """The finest flight's radius deviation against a tolerance derived from the observed integration error
    (Richardson, :mod:`ifd.compare.richardson`); with one time step only, against the case's fixed tolerance."""
    runs = sorted(fl.runs, key=lambda r: r.dt_s)
    finest = runs[0]
    if len(runs) < 2:
        sec.checks.append(Check.within("flight_radius", CHECKS[0][1], finest.max_radius_error_m, tol_fixed_m, "m",
                                       f"dt = {finest.dt_s:.6g} s; one time step only: the case's fixed tolerance"))
        return
    coarse = runs[1]
    rt = richardson_tolerance(coarse.dt_s, coarse.max_radius_error_m, finest.dt_s, finest.max_radius_error_m,
                              lowest_order(fl.integrators or {}))
    sec.checks.append(Check.within("flight_radius", CHECKS[0][1], finest.max_radius_error_m, rt.tolerance, "m",
                                   f"dt = {finest.dt_s:.6g} s; {rt.text('m')}"))
    sec.results["radius_tolerance"] = rt.to_summary()


def render(ctx: Context) -> Section:
    tol = ctx.case.tolerances
    js = ctx.jsbsim
    for part in ("flight_bridge", "flight_along_parallel"):
        if js.errors.get(part):
            raise RuntimeError(f"JSBSim flight failed: {js.errors[part]}")
    if js.flight is None or not js.flight.runs:
        raise NotAvailable("the JSBSim checks returned no flight run")
    sec = Section("jsbsim_flight", TITLE)
    sec.paragraphs.append(
        "From the IFD state at phase 0, JSBSim flies the IFD's constant thrust and deflections with the tether "
        "direction computed inside its own time step, for each time step below. A deviation that shrinks with the "
        "step is integration error; one that does not is the aircraft's own open-loop instability.")
    rows = _tables(sec, js)
    _series(ctx, sec, js.flight)
    _radius_check(sec, js.flight, tol["flight_radius_error_m"])
    _verdict(sec, js.flight)
    sec.results.update({"runs": rows, "verdict": js.flight.verdict.to_summary()})
    return sec


SPEC = SectionSpec("jsbsim_flight", TITLE, render, CHECKS, "jsbsim")
