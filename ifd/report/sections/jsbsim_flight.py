"""Section "Flight along the parallel in JSBSim": open-loop flight from the IFD state, per time step."""
from __future__ import annotations

import numpy as np

from .. import figures
from ..model import INFO, Check, Figure, Section, Table
from .base import NotAvailable, SectionSpec, short
from .context import Context

TITLE = "Flight along the parallel in JSBSim"
CHECKS = (("flight_radius", "open-loop flight along the parallel: radius deviation at the finest step"),)
SHOWN = ("dt_s", "steps", "max_radius_error_m", "max_height_error_m", "max_speed_error_ms", "max_bank_error_deg",
         "max_alpha_error_deg", "max_beta_deg")


def _tables(sec: Section, js: dict, runs: list[dict]) -> None:
    cols = [k for k in runs[0].keys() if not isinstance(runs[0][k], (list, dict))]
    shown = [k for k in SHOWN if k in cols]
    sec.tables.append(Table("jsbsim_flight", "Largest deviation from the IFD circle per time step", cols,
                            [[r.get(k) for k in cols] for r in runs], display=shown or None))
    py = js.get("flight_python_tether") or []
    if py:
        pcols = [k for k in py[0].keys() if not isinstance(py[0][k], (list, dict))]
        pshown = [k for k in shown if k in pcols]
        sec.tables.append(Table("jsbsim_flight_python_tether", "The same flight with the tether direction written "
                                "from Python before each step", pcols, [[r.get(k) for k in pcols] for r in py],
                                display=pshown or None, note=str(js.get("flight_python_tether_note") or "")))
    extra = []
    if js.get("flight_planet_radius_m"):
        extra.append(f"planet radius for the flight {js['flight_planet_radius_m']:.3g} m")
    if js.get("flight_integrators"):
        extra.append(f"JSBSim integrators {short(js['flight_integrators'])}")
    if extra:
        sec.paragraphs.append("Set-up: " + "; ".join(extra) + ".")


def _series(ctx: Context, sec: Section, runs: list[dict]) -> None:
    panels = {}
    srows, skeys = [], None
    for r in runs:
        ts = r.get("series")
        if not ts:
            continue
        t = np.asarray(ts["t_s"], dtype=float)
        keys = [k for k in ts if k != "t_s"]
        skeys = skeys or keys
        for k in keys:
            panels.setdefault(k, {})[f"dt = 1/{1 / r['dt_s']:.0f} s"] = (t, np.asarray(ts[k], dtype=float))
        for j in range(len(t)):
            srows.append([r["dt_s"], ts["t_s"][j]] + [ts[k][j] for k in skeys])
    if not panels:
        return
    sec.tables.append(Table("jsbsim_flight_series", "Flight time series (deviation from the IFD circle)",
                            ["dt_s", "t_s"] + skeys, srows, render=False))
    fig = Figure("jsbsim_flight", "Deviation from the IFD circle over time, per time step",
                 data=["jsbsim_flight_series"])
    fig.files = figures.timeseries_figure(ctx.out / "figures" / fig.id, panels)
    sec.figures.append(fig)


def render(ctx: Context) -> Section:
    tol = ctx.case.tolerances
    js = ctx.jsbsim
    runs = js.get("flight") or []
    if js["errors"].get("flight_along_parallel"):
        raise RuntimeError(f"JSBSim flight failed: {js['errors']['flight_along_parallel']}")
    if not runs:
        raise NotAvailable("the JSBSim checks returned no flight run")
    sec = Section("jsbsim_flight", TITLE)
    sec.paragraphs.append(
        "From the IFD state at phase 0, JSBSim flies the IFD's constant thrust and deflections with the tether "
        "direction computed inside its own time step, for each time step below. A deviation that shrinks with the "
        "step is integration error; one that does not is the aircraft's own open-loop instability.")
    _tables(sec, js, runs)
    _series(ctx, sec, runs)
    finest = min(runs, key=lambda r: r.get("dt_s", 1.0))
    sec.checks.append(Check.within("flight_radius", CHECKS[0][1], finest.get("max_radius_error_m"),
                                   tol["flight_radius_error_m"], "m", f"dt = {finest.get('dt_s'):.6g} s"))
    verdict = js.get("flight_verdict") or {}
    if verdict:
        sec.checks.append(Check("flight_cause", "cause of the deviation", INFO,
                                detail=f"{verdict.get('kind')}: {verdict.get('reason')}"))
        sec.paragraphs.append(f"Verdict: {verdict.get('kind')}: {verdict.get('reason')}.")
        for key, title, unit in (("observed_order", "observed convergence order of the deviation with dt", ""),
                                 ("max_mode_real_part_per_s", "largest real part of the circle's open-loop modes",
                                  "1/s"),
                                 ("mode_growth_over_run", "growth of that mode over the run", "x")):
            if isinstance(verdict.get(key), (int, float)):
                sec.checks.append(Check(f"flight_{key}", title, INFO, float(verdict[key]), None, "", unit))
    cols = [k for k in runs[0].keys() if not isinstance(runs[0][k], (list, dict))]
    sec.results = {"runs": [{k: r.get(k) for k in cols} for r in runs], "verdict": verdict}
    return sec


SPEC = SectionSpec("jsbsim_flight", TITLE, render, CHECKS, "jsbsim")
