"""``ifd check``: the JSBSim cross-check of a tethered circle (issue 4, checks 1-4)."""
from __future__ import annotations

import json
import math
import sys

from ..jsonsafe import jsonable
from . import CliError
from .circle_args import add_circle_arguments


def register(subparsers) -> None:
    p = subparsers.add_parser("check", help="prove the IFD solution against JSBSim (residuals, flight, turn trim, signs)")
    add_circle_arguments(p, defaults=dict(aircraft="paper-2kg", tether_length=20.0, speed=11.7, colatitude_deg=60.0),
                         tension_help="tether tension F_ext [N] (default: the zero-bank tension, eq. 43)")
    p.add_argument("--points", type=int, default=36, help="phases for the trim residuals (default 36)")
    p.add_argument("--revolutions", type=float, default=3.0, help="revolutions flown at each time step (default 3; 0 skips)")
    p.add_argument("--planet-radius", type=float, default=1e9, metavar="M",
                   help="radius of the non-rotating planet for the static checks [m] (default 1e9, >= 1e8)")
    p.add_argument("--flight-planet-radius", type=float, default=1e8, metavar="M",
                   help="planet radius for the flight runs [m] (default 1e8: finer position quantisation)")
    p.add_argument("--tether-stiffness", type=float, default=0.0, metavar="N/M",
                   help="elastic tether for the flight runs: tension + k (length - L) (default 0: constant tension)")
    p.add_argument("--anchor-height", type=float, default=0.0, metavar="M", help="anchor height above sea level [m]")
    p.add_argument("--earth", action="store_true", help="JSBSim's default rotating WGS84 Earth instead of the sphere")
    p.add_argument("--no-series", action="store_true", help="leave the flight time series out of the JSON")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_run)


def _run(args) -> int:
    from ..aircraft import load_aircraft
    from ..jsbsim.checks import Circle, run_checks
    from ..jsbsim.planet import SpherePlanet

    if args.points < 1:
        raise CliError("--points must be >= 1")
    if args.revolutions < 0:
        raise CliError("--revolutions must be >= 0")
    if args.tether_stiffness < 0:
        raise CliError("--tether-stiffness must be >= 0")
    ac = load_aircraft(args.aircraft)
    colat = None if args.colatitude_deg is None else math.radians(args.colatitude_deg)
    if colat is None and args.radius is None and args.height is None:
        colat = math.radians(60.0)
    circle = Circle(L=args.tether_length, v0=args.speed, F_ext=args.tension, colatitude=colat, radius=args.radius,
                    height=args.height, clockwise=args.clockwise)
    out = run_checks(ac, circle, points=args.points, revolutions=args.revolutions, earth=args.earth,
                     planet=None if args.earth else SpherePlanet(args.planet_radius),
                     flight_planet=None if args.earth else SpherePlanet(args.flight_planet_radius),
                     anchor_height_m=args.anchor_height, series=not args.no_series,
                     tether_stiffness_N_m=args.tether_stiffness)
    if args.json:
        json.dump(jsonable(out), sys.stdout, allow_nan=False)
        sys.stdout.write("\n")
    else:
        _print_summary(out)
    fails = out["turn_trim_failures"]
    if fails:
        more = f" (and {len(fails) - 1} more grid point(s))" if len(fails) > 1 else ""
        print(f"ifd check: error: {fails[0]}{more}", file=sys.stderr)
        return 2
    return 0 if out["all_signs_ok"] else 1


def _print_summary(out: dict) -> None:
    tr = out["trim"]
    c = tr["circle"]
    print(f"JSBSim {out['jsbsim_version']}  aircraft {out['aircraft']}  planet {out['planet']}")
    print(f"circle: L = {c['tether_length_m']:g} m, r = {c['radius_m']:.4g} m, h = {c['height_m']:.4g} m, "
          f"v0 = {c['speed_mps']:g} m/s, tension {c['tension_N']:.6g} N, bank {c['bank_deg']:.4g} deg, "
          f"alpha {c['alpha_deg']:.4g} deg, T {c['thrust_N']:.4g} N, feasible {c['feasible']} {c['reasons']}")
    print(f"1. trim residuals at {len(out['residuals'])} phases (rho {tr['rho_kgm3']:.7g}, g {tr['g_mps2']:.8g} from JSBSim):")
    for name in ("closed_form", "exact"):
        s = tr[name]
        print(f"   {name:12s} force {s['max_force_residual_N']:.3g} N ({s['max_force_residual_rel']:.3g} m g), "
              f"moment {s['max_moment_residual_Nm']:.3g} N m ({s['max_moment_residual_rel']:.3g} q S b)")
    if tr.get("saturation_note"):
        print(f"   note: {tr['saturation_note']}")
    print(f"   gravity tilt at the aircraft {tr['gravity_tilt_rad']:.3g} rad (r/R_planet); {tr['limit']}")
    if out["flight"]:
        print(f"2. flight along the parallel (period {out['flight_period_s']:.4g} s):")
        for r in out["flight"]:
            print(f"   dt = 1/{1 / r['dt_s']:.0f} s, {r['revolutions']:g} rev: radius {r['max_radius_error_m']:.3g} m, "
                  f"height {r['max_height_error_m']:.3g} m, speed {r['max_speed_error_ms']:.3g} m/s, "
                  f"bank {r['max_bank_error_deg']:.3g} deg, alpha {r['max_alpha_error_deg']:.3g} deg")
        v = out["flight_verdict"]
        print(f"   verdict: {v['kind']}: {v['reason']}")
        for r in out.get("flight_python_tether") or []:
            print(f"   (tether direction set from Python, one step late) dt = 1/{1 / r['dt_s']:.0f} s: "
                  f"radius {r['max_radius_error_m']:.3g} m, speed {r['max_speed_error_ms']:.3g} m/s, "
                  f"bank {r['max_bank_error_deg']:.3g} deg")
    print("3. eta = 0: JSBSim turn trim (mode 5) vs IFD coordinated turn")
    print("   V[m/s] phi_js  beta_js  alpha_js  alpha_ifd  T_js[N]  T_ifd[N]  mu_ifd  phi_ifd  mu_cl  (deg)"
          "  IFD-turn residual in JSBSim (m g)")
    for r in out["turn_trim"]:
        if not r["trim_ok"]:
            print(f"   {r['speed_ms']:6.3g} {r['phi_cmd_deg']:7.3f}  trim failed: {r['trim_failure']}")
            continue
        print(f"   {r['speed_ms']:6.3g} {r['phi_deg_jsbsim']:7.3f} {r['beta_deg_jsbsim']:8.4f} {r['alpha_deg_jsbsim']:9.4f} "
              f"{r['alpha_deg_ifd']:9.4f} {r['thrust_N_jsbsim']:8.4f} {r['thrust_N_ifd']:8.4f} {r['mu_deg_ifd']:7.3f} "
              f"{r['phi_deg_ifd']:8.3f} {r['mu_classical_deg']:6.3f}  {r['ifd_turn_residual_force_rel']:.2g}")
    t = out["turn_trim_tolerance"]
    print(f"   FGTrim tolerance {t['accel_ft_s2']} ft/s^2, {t['angacc_rad_s2']} rad/s^2 ({t['source']}); FGTrim holds the "
          "Euler roll at mu_cl, the IFD holds the wind-axis bank: JSBSim's beta is the difference")
    print("4. sign experiments:")
    for s in out["sign_checks"]:
        print(f"   [{'ok' if s['ok'] else 'FAIL'}] {s['name']}: expected {s['expected']}, observed {s['observed']}")
