#!/usr/bin/env python3
"""The IFD on JSBSim aircraft that no one here wrote (issue 12): writes ``reports/jsbsim-aircraft/``.

For c172x, J3Cub, 737, DHC6, c310 and SGS at one sensible condition each: the identification (time, passes,
alpha-dot removed, nonlinearities), the IFD against FGTrim in straight and level flight, a steady climb and a
30 deg coordinated turn (a glide for SGS) with the issue's targets marked, and FGTrim's convergence over a grid of
4 speeds x 5 bank angles from its default start and seeded with the IFD (``--no-grid`` skips it).

Files: ``summary.json`` (everything), ``README.md`` (a table per aircraft), one ``NAME.json`` per aircraft.
Run: ``.venv/bin/python scripts/jsbsim_aircraft.py [--aircraft c172x 737] [--no-grid] [--out DIR]``;
``--all-shipped`` tries every aircraft shipped with JSBSim in straight and level flight (``shipped.md``).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:  # running from a checkout without installing
    sys.path.insert(0, str(REPO))

from ifd.atomic import atomic_write_text  # noqa: E402
from ifd.jsbsim.bridge import jsbsim_version  # noqa: E402
from ifd.jsbsim.probe import Condition  # noqa: E402
from ifd.jsbsim.trim_compare import LEVEL_TARGETS, trim_compare  # noqa: E402
from ifd.jsbsim.trim_grid import convergence_grid  # noqa: E402
from ifd.jsonsafe import jsonable  # noqa: E402

KT = 1852.0 / 3600.0
#: (condition, climb angle for the climb row [deg], why this condition)
AIRCRAFT = {
    "c172x": (Condition(50.0, 1000.0), 3.0, "single piston, fixed gear: cruise-climb speed"),
    "J3Cub": (Condition(35.0, 500.0), 3.0, "light, low speed; propwash on lift, pitch and elevator"),
    "737": (Condition(180.0, 9000.0, gear_down=False), 1.0, "jet transport, gear up, near cruise"),
    "DHC6": (Condition(70.0, 2000.0), 1.5, "twin turboprop, fixed gear (3 deg of climb needs more than full throttle)"),
    "c310": (Condition(150 * KT, 6000 * 0.3048, gear_down=False), 2.0,
             "piston twin at 150 kt, 6000 ft, gear up; constant-speed propellers frozen at their governed pitch"),
    "SGS": (Condition(25.0, 1000.0), 0.0, "glider: no engine, the steady state is the zero-thrust glide"),
}
GRID_SPEED_FACTORS = (0.85, 0.95, 1.05, 1.15)
GRID_BANKS_DEG = (0.0, 10.0, 20.0, 30.0, 40.0)


def _fmt(x, spec=".3g"):
    return "n/a" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


def run_aircraft(name: str, grid: bool) -> dict:
    cond, climb, why = AIRCRAFT[name]
    t0 = time.perf_counter()
    ident, rows = trim_compare(name, cond, climbs_deg=(0.0, climb) if climb else (0.0,), banks_deg=(0.0, 30.0))
    out = {"aircraft": name, "why": why, "condition": cond.to_summary(), "identification": ident.to_summary(),
           "rows": [r.to_summary() for r in rows], "seconds_compare": time.perf_counter() - t0}
    if grid:
        speeds = [cond.speed_mps * f for f in GRID_SPEED_FACTORS]
        out["grid"] = convergence_grid(name, cond, speeds, GRID_BANKS_DEG).to_summary()
    return out


#: The conditions every other shipped aircraft is tried at (--all-shipped): a light aircraft's and a jet's.
SHIPPED_CONDITIONS = (Condition(60.0, 1000.0), Condition(150.0, 5000.0, gear_down=False))


def shipped_sweep() -> list[dict]:
    """Straight and level IFD vs FGTrim for every aircraft shipped with JSBSim, at both SHIPPED_CONDITIONS; every
    failure is the one-line reason the library gives (an aircraft that needs FlightGear's properties, no steady
    flight at that speed inside the probed alpha range, FGTrim's own message)."""
    from ifd.jsbsim.foreign import jsbsim_root

    root = jsbsim_root() / "aircraft"
    names = sorted(p.name for p in root.iterdir() if (p / f"{p.name}.xml").is_file())
    out = []
    for name in names:
        for cond in SHIPPED_CONDITIONS:
            t0 = time.perf_counter()
            entry = {"aircraft": name, "speed_mps": cond.speed_mps, "altitude_m": cond.altitude_m}
            try:
                ident, (row, *_) = trim_compare(name, cond)
                d = row.differences()
                entry.update(status="compared", fgtrim_converged=row.fgtrim.converged, reason=row.fgtrim.reason,
                             alpha_diff_deg=d.get("alpha_deg"), thrust_rel=d.get("thrust_rel"),
                             elevator_diff_deg=d.get("elevator_deg"), within_targets=row.within_targets(),
                             identification_seconds=ident.seconds)
            except ValueError as exc:  # every library error is a ValueError with a one-line reason
                entry.update(status="refused", reason=f"{type(exc).__name__}: {exc}")
            entry["seconds"] = time.perf_counter() - t0
            print(f"jsbsim_aircraft: {name} {cond.speed_mps:g} m/s: {entry['status']}", file=sys.stderr)
            out.append(entry)
    return out


def shipped_markdown(entries: list[dict]) -> str:
    lines = ["# Every aircraft shipped with JSBSim, straight and level (issue 12)", "",
             f"JSBSim {jsbsim_version()}; `scripts/jsbsim_aircraft.py --all-shipped`. Each aircraft at "
             + " and ".join(f"{c.speed_mps:g} m/s, {c.altitude_m:g} m" for c in SHIPPED_CONDITIONS)
             + " (gear up at the second). 'refused' is the one-line reason the library gives.", "",
             "| aircraft | condition | status | FGTrim | d alpha [deg] | d elevator [deg] | d thrust | targets | reason |",
             "|---|---|---|---|---|---|---|---|---|"]
    for e in entries:
        ok = e.get("within_targets") or {}
        tgt = "all met" if ok and all(ok.values()) else (", ".join(k for k, v in ok.items() if not v) if ok else "")
        fg = "" if e["status"] != "compared" else ("yes" if e["fgtrim_converged"] else "no")
        reason = "" if e.get("fgtrim_converged") else e.get("reason", "").replace("|", "/")[:160]
        lines.append(f"| {e['aircraft']} | {e['speed_mps']:g} m/s, {e['altitude_m']:g} m | {e['status']} | {fg} | "
                     f"{_fmt(e.get('alpha_diff_deg'), '.2e')} | {_fmt(e.get('elevator_diff_deg'), '.2e')} | "
                     f"{_fmt(e.get('thrust_rel'), '.2e')} | {tgt} | {reason} |")
    n_cmp = sum(e["status"] == "compared" and e["fgtrim_converged"] for e in entries)
    n_met = sum(bool(e.get("within_targets")) and all(e["within_targets"].values()) for e in entries)
    lines += ["", f"{n_cmp} of {len(entries)} (aircraft, condition) pairs trimmed by FGTrim; {n_met} of them meet "
              "every straight-and-level target."]
    return "\n".join(lines) + "\n"


def markdown(results: list[dict]) -> str:
    lines = ["# The IFD on unmodified JSBSim aircraft (issue 12)", "",
             f"JSBSim {jsbsim_version()}. Written by `scripts/jsbsim_aircraft.py`; every number below is computed by "
             "probing JSBSim (identification) and by FGTrim on the unmodified aircraft. Targets of issue 12 for "
             "straight and level flight: " + ", ".join(f"{k} {v:g}" for k, v in LEVEL_TARGETS.items()) + ".", ""]
    for r in results:
        s = r["identification"]
        c = r["condition"]
        lines += [f"## {r['aircraft']}", "", f"{r['why']}. Condition {c['speed_mps']:.4g} m/s, {c['altitude_m']:.5g} m. "
                  f"Identified in {s['seconds']:.2f} s ({s['n_evaluations']} JSBSim evaluations, "
                  f"{s['fixed_point_passes']} fixed-point passes); alpha_op {s['alpha_op_deg']:.4f} deg, throttle "
                  f"{s['throttle_op']:.4f}; largest C_m taken out by the alpha-dot removal "
                  f"{s['alphadot_removed_max']:.3g}; control nonlinearity over the full range (aileron, elevator, "
                  f"rudder) {', '.join(_fmt(s['derivative_checks'][k + '_nonlinearity'], '.2%') for k in ('aileron', 'elevator', 'rudder'))}.",
                  "", "| flight | FGTrim (start) | alpha IFD [deg] | d alpha | d theta | d elevator | d thrust | "
                  "d throttle | seeded | IFD state: udot, wdot [m/s^2], C_m | targets |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for row in r["rows"]:
            d = row["difference_ifd_minus_fgtrim"]
            res = row["ifd_state_in_jsbsim"]
            ok = row["within_targets"]
            label = row["kind"] + (f" {row['bank_deg']:g} deg" if row["kind"] == "turn" else
                                   (f" {row['climb_deg']:.3g} deg" if row["kind"] in ("climb", "glide") else ""))
            fg = row["fgtrim"] if row["difference_reference"] == "default" else row["fgtrim_ifd_seeded"]
            conv = ("yes" if fg["converged"] else "no: " + fg["reason"]) + f" ({row['difference_reference']})"
            tgt = "all met" if ok and all(ok.values()) else (", ".join(k for k, v in ok.items() if not v) + " missed"
                                                          if ok else "")
            lines.append(
                f"| {label} | {conv} | {row['ifd']['alpha_deg']:.5f} | {_fmt(d.get('alpha_deg'), '.2e')} | "
                f"{_fmt(d.get('theta_deg'), '.2e')} | {_fmt(d.get('elevator_deg'), '.2e')} | "
                f"{_fmt(d.get('thrust_rel'), '.2e')} | {_fmt(d.get('throttle'), '.2e')} | "
                f"{'yes' if row['fgtrim_ifd_seeded']['converged'] else 'no'} | "
                f"{res['v_dot_B_mps2'][0]:.1e}, {res['v_dot_B_mps2'][2]:.1e}, {res['Cm_residual']:.1e} | {tgt} |")
        turns = [row for row in r["rows"] if row["kind"] == "turn" and row["difference_ifd_minus_fgtrim"]]
        for row in turns:
            fg, d = row["fgtrim"], row["difference_ifd_minus_fgtrim"]
            share = -fg["beta_deg"] * math.sin(math.radians(fg["phi_deg"]))
            lines += ["", f"Turn {row['bank_deg']:g} deg: FGTrim flies it with beta = {fg['beta_deg']:.3f} deg (the IFD "
                      f"at beta = 0); in a level turn theta ~ alpha cos(phi) + beta sin(phi), so the sideslip accounts "
                      f"for {share:.3f} deg of the theta difference {d['theta_deg']:.3f} deg, and its drag for the "
                      f"thrust difference {d['thrust_rel']:.2%}. The IFD turn state put into JSBSim is the check: "
                      f"|udot|, |wdot| and the C_m residual in the table (targets 0.01 ft/s^2 = 3.0e-03 m/s^2, 1e-4)."]
            if row.get("note"):
                lines.append(f"Note: {row['note']}.")
        if "grid" in r:
            g = r["grid"]
            lines += ["", f"Convergence grid ({g['n_points']} points, {g['n_with_trim']} with a trim): FGTrim from its "
                      f"default start {_fmt(g['default_rate'], '.0%')}, seeded with the IFD {_fmt(g['seeded_rate'], '.0%')}."]
            fails = [p for p in g["points"] if p["has_trim"] and not (p["default_converged"] and p["seeded_converged"])]
            for p in fails:
                lines.append(f"- {p['speed_mps']:.4g} m/s, bank {p['bank_deg']:g} deg: default "
                             f"{'yes' if p['default_converged'] else 'no'}, seeded {'yes' if p['seeded_converged'] else 'no'}"
                             f"{' (' + p['note'] + ')' if p['note'] else ''}")
        lines.append("")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aircraft", nargs="+", default=list(AIRCRAFT), choices=list(AIRCRAFT))
    ap.add_argument("--no-grid", action="store_true", help="skip the speeds x banks convergence grid")
    ap.add_argument("--out", default=str(REPO / "reports" / "jsbsim-aircraft"))
    ap.add_argument("--render-only", action="store_true", help="rewrite README.md from OUT/summary.json")
    ap.add_argument("--all-shipped", action="store_true",
                    help="instead: every aircraft shipped with JSBSim, straight and level (OUT/shipped.md, shipped.json)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    if args.all_shipped:
        out.mkdir(parents=True, exist_ok=True)
        entries = shipped_sweep()
        atomic_write_text(out / "shipped.json", json.dumps(jsonable(entries), indent=1, allow_nan=False) + "\n")
        atomic_write_text(out / "shipped.md", shipped_markdown(entries))
        print(out / "shipped.md")
        return 0
    if args.render_only:
        atomic_write_text(out / "README.md", markdown(json.loads((out / "summary.json").read_text())["aircraft"]))
        return 0
    out.mkdir(parents=True, exist_ok=True)
    results = []
    for name in args.aircraft:
        print(f"jsbsim_aircraft: {name} ...", file=sys.stderr)
        r = run_aircraft(name, grid=not args.no_grid)
        results.append(r)
        atomic_write_text(out / f"{name}.json", json.dumps(jsonable(r), indent=1, allow_nan=False) + "\n")
    atomic_write_text(out / "summary.json", json.dumps(jsonable({"jsbsim": jsbsim_version(), "aircraft": results}),
                                                       indent=1, allow_nan=False) + "\n")
    atomic_write_text(out / "README.md", markdown(results))
    print(out / "README.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
