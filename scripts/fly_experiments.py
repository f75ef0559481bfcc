#!/usr/bin/env python3
"""The experiments of issue 13, each a folder of reports/fly/ (summary.json and figures) and one README table.

1. circle: the seed's circle (paper-2kg, L = 20 m, r = 18.544 m, 11.7 m/s) at the zero-bank tension and at
   10 N, 20 revolutions: closed loop, feedback only (feed-forward off), open loop (the IFD's inputs only).
2. figure-eight: L = 50 m in a 6 m/s wind with shear (p = 0.14, z_ref = 10 m), paper-2kg and class-b, 10 loops,
   closed loop and feedback only; energy speed law; a braking propeller (regeneration 1.0: in crosswind the
   wind feeds power that a fixed-length tether cannot take, the IFD asks for negative thrust there).
3. robustness: the circle at 10 N (6 revolutions) and the paper-2kg figure-eight (4 loops) with the JSBSim
   aircraft's mass, CL_alpha and Cm0 10 % off (both signs, mixed) and with JSBSim turbulence.

Usage: ``python scripts/fly_experiments.py [OUT_DIR]`` (default reports/fly). Prints the table it writes.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from ifd.aircraft import load_aircraft
from ifd.bank import zero_bank_tension
from ifd.jsbsim.actuators import ActuatorLimits
from ifd.jsbsim.fly import fly
from ifd.jsbsim.path_residuals import path_residuals
from ifd.jsonsafe import jsonable
from ifd.paths import FigureEight, Parallel, Tether
from ifd.report.fly_figures import actuator_figure, error_figure, path_figure
from ifd.wind import Wind

ROOT = Path(__file__).resolve().parents[1]
COLS = ("mode", "duration_s", "rms_position_error_m", "max_position_error_m", "max_attitude_error_deg",
        "saturation_fraction", "feasible_fraction", "realtime_factor", "stop_reason")


def _save(out: Path, name: str, runs: list, path, notes: str) -> list:
    d = out / name
    d.mkdir(parents=True, exist_ok=True)
    ref = path.sample(np.linspace(0.0, path.lap_s, 400)).p_W
    path_figure(d / "figures" / "path", runs, ref)
    error_figure(d / "figures" / "errors", runs)
    actuator_figure(d / "figures" / "actuators", runs[0][0], runs[0][1])
    for svg in (d / "figures").glob("*.svg"):  # PNG only in the repository: the SVG of a long flight is large
        svg.unlink()
    summaries = {label: r.to_summary() for label, r in runs}
    (d / "summary.json").write_text(json.dumps(jsonable(dict(notes=notes, runs=summaries)), indent=1,
                                               allow_nan=False) + "\n")
    rows = []
    for label, s in summaries.items():
        sat = max(s["saturation_fraction"].values())
        rows.append(f"| {name} | {label} | {s['duration_s']:.1f} | {s['rms_position_error_m']:.3g} | "
                    f"{s['max_position_error_m']:.3g} | {s['max_attitude_error_deg']:.3g} | {100 * sat:.1f} | "
                    f"{100 * s['feasible_fraction']:.0f} | {s['realtime_factor']:.0f} | {s['stop_reason']} |")
        print(rows[-1], flush=True)
    return rows


def circle(out: Path) -> list:
    ac = load_aircraft("paper-2kg")
    rows = []
    T0 = float(zero_bank_tension(ac.mass_kg, 11.7, 20.0, 18.544))
    for tag, T in (("zero-bank", T0), ("10N", 10.0)):
        path = Parallel(L=20.0, radius_m=18.544, speed_mps=11.7, tether=Tether(T))
        runs = [(m, fly(ac, path, laps=20.0, mode=m)) for m in ("closed-loop", "feedback-only", "open-loop")]
        rows += _save(out, f"circle-{tag}", runs, path, f"seed circle, tension {T:.6g} N, 20 revolutions")
    return rows


def figure_eight(out: Path) -> list:
    wind = Wind(6.0, 0.0, 0.14, 10.0, 0.0)
    rows = []
    cases = (("paper-2kg", FigureEight(L=50.0, speed_mps=16.0, elevation_deg=30.0, width_deg=90.0, height_deg=24.0,
                                       speed_law="energy", tether=Tether(10.0))),
             ("class-b", FigureEight(L=50.0, speed_mps=21.0, elevation_deg=30.0, width_deg=140.0, height_deg=36.0,
                                     speed_law="energy", tether=Tether(200.0))))
    for name, path in cases:
        ac = load_aircraft(name)
        lim = ActuatorLimits(regeneration=1.0)
        runs = [(m, fly(ac, path, wind=wind, laps=10.0, mode=m, limits=lim)) for m in ("closed-loop", "feedback-only")]
        rows += _save(out, f"figure-eight-{name}", runs, path, "L = 50 m, 6 m/s wind, shear p = 0.14, 10 loops")
    return rows


def robustness(out: Path) -> list:
    ac = load_aircraft("paper-2kg")
    path = Parallel(L=20.0, radius_m=18.544, speed_mps=11.7, tether=Tether(10.0))
    cases = (("mismatch +10 %", dict(mismatch={"mass": 0.1, "CL_alpha": 0.1, "Cm0": 0.1})),
             ("mismatch -10 %", dict(mismatch={"mass": -0.1, "CL_alpha": -0.1, "Cm0": -0.1})),
             ("mismatch mixed", dict(mismatch={"mass": 0.1, "CL_alpha": -0.1, "Cm0": 0.1})),
             ("turbulence W20 = 1 m/s", dict(turbulence="1")),
             ("turbulence light (MIL-F-8785C)", dict(turbulence="light")))
    runs = [(label, fly(ac, path, laps=6.0, **kw)) for label, kw in cases]
    rows = _save(out, "robustness-circle", runs, path, "circle at 10 N, 6 revolutions, closed loop")
    eight = FigureEight(L=50.0, speed_mps=16.0, elevation_deg=30.0, width_deg=90.0, height_deg=24.0,
                        speed_law="energy", tether=Tether(10.0))
    wind, lim = Wind(6.0, 0.0, 0.14, 10.0, 0.0), ActuatorLimits(regeneration=1.0)
    runs = [(label, fly(ac, eight, wind=wind, laps=4.0, limits=lim, **kw)) for label, kw in cases[:4]]
    return rows + _save(out, "robustness-figure-eight", runs, eight,
                        "paper-2kg figure-eight in shear wind, 4 loops, closed loop")


def feedforward_gains(out: Path) -> list:
    """RMS position error without feed-forward over the one with it, per experiment that flew both."""
    rows = []
    for f in sorted(out.glob("*/summary.json")):
        runs = json.loads(f.read_text())["runs"]
        if "closed-loop" in runs and "feedback-only" in runs:
            on, off = runs["closed-loop"], runs["feedback-only"]
            note = "" if not off["diverged"] else f" (feedback only stopped: {off['stop_reason']})"
            rows.append(f"| {f.parent.name} | {off['rms_position_error_m'] / on['rms_position_error_m']:.3g} |{note}")
    return rows


def static_residuals() -> list:
    """The IFD along the experiments' paths put into JSBSim at 24 samples (issue 13 part 1)."""
    wind = Wind(6.0, 0.0, 0.14, 10.0, 0.0)
    rows = []
    for name, path, w in (("circle 10 N, calm", Parallel(tether=Tether(10.0)), None),
                          ("circle 10 N, shear wind", Parallel(tether=Tether(10.0)), wind),
                          ("figure-eight paper-2kg, shear wind",
                           FigureEight(L=50.0, speed_mps=16.0, width_deg=90.0, height_deg=24.0, speed_law="energy",
                                       tether=Tether(10.0)), wind)):
        s = path_residuals(load_aircraft("paper-2kg"), path, w, n=24).to_summary()
        rows.append(f"| {name} | {s['transferred']} of {s['samples']} | {s['max_force_residual_rel']:.2g} | "
                    f"{s['max_moment_residual_rel']:.2g} |")
    return rows


def main(argv) -> int:
    out = Path(argv[0]) if argv else ROOT / "reports" / "fly"
    head = ["| experiment | run | flown [s] | RMS position error [m] | max position error [m] | max attitude error [deg] |"
            " max saturation [%] | IFD feasible [%] | realtime factor (CPU) | end |", "|" + "---|" * 10]
    rows = circle(out) + figure_eight(out) + robustness(out)
    gains = ["| experiment | RMS error without / with feed-forward |", "|---|---|"] + feedforward_gains(out)
    stat = ["| path | samples in JSBSim (T >= 0) | max force residual / m g | max moment residual / q S b |",
            "|---|---|---|---|"] + static_residuals()
    text = ("# Closed-loop flights in JSBSim with the IFD as feed-forward (issue 13)\n\n"
            "Generated by `python scripts/fly_experiments.py`; each folder holds summary.json and figures/.\n\n"
            + "\n".join(head + rows) + "\n\n## What the feed-forward buys\n\n" + "\n".join(gains)
            + "\n\n## The IFD along the paths as a JSBSim equilibrium (static residuals)\n\n" + "\n".join(stat) + "\n")
    (out / "README.md").write_text(text)
    print("\n".join(gains + stat))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
