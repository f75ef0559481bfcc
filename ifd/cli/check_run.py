"""``ifd check``'s run: the JSBSim suite of the circle, judged against the tolerances, printed as text or JSON
(and JUnit XML)."""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from ifd.io.atomic import check_writable_file
from ifd.jsbsim.checks import verdict as _verdict
from ifd.jsbsim.checks.circle import Circle, zero_bank_tension
from ifd.jsbsim.checks.stock_tether import identification_anchor_m
from ifd.jsbsim.stock.identified_file import PREFIX, load_any_aircraft, parse_spec
from ifd.jsbsim.xml.planet import SpherePlanet
from ifd.jsbsim.results import RealTetherCheck, SuiteResult, TrimResiduals
from ifd.io.jsonsafe import jsonable
from ifd.jsbsim.checks.suite import DEFAULT_DTS, run_suite
from ifd.jsbsim.results.stock_tether_types import KINDS
from ifd.report.case import CaseError, default_case, parse_case
from ifd.report.junit import check_suite, write_junit
from ifd.sweep.progress import StatusLine
from ifd.io.limits import check_control_steps
from ifd.io.tomlfile import read_toml
from . import CliError
from .circle_args import clockwise_input
from .check import DEFAULTS, TRACKED
from .defaults import Input, defaults_text, inputs_summary, take


def load_tolerances(path: str | None) -> dict:
    """The tolerances of a TOML file: a ``[tolerances]`` table, or its keys at the top level; validated by the
    case-file parser (unknown keys and bad values refused), unset keys from the default case."""
    if path is None:
        return dict(default_case().tolerances)
    p = Path(path)
    data = read_toml(p, f"--tolerances: {p}", CliError)
    if isinstance(data.get("tolerances"), dict):
        other = sorted(set(data) - {"tolerances"})
        if other:
            raise CliError(f"--tolerances: {p}: unknown key or section {other[0]!r} beside [tolerances]")
        data = data["tolerances"]
    bad = [k for k, v in data.items() if isinstance(v, dict)]
    if bad:
        raise CliError(f"--tolerances: {p}: unknown section [{bad[0]}] (only [tolerances] or its keys)")
    text = "[tolerances]\n" + "".join(f"{k} = {json.dumps(v)}\n" for k, v in data.items())
    try:
        return dict(parse_case(text, f"--tolerances {p}").tolerances)
    except CaseError as exc:
        raise CliError(str(exc)) from None


def _circle(args) -> Circle:
    colat = None if args.colatitude_deg is None else math.radians(args.colatitude_deg)
    if colat is None and args.radius is None and args.height is None:
        colat = math.radians(DEFAULTS["colatitude_deg"])
    circle = Circle(L=args.tether_length, v0=args.speed, F_ext=args.tension, colatitude=colat, radius=args.radius,
                    height=args.height, clockwise=args.clockwise)
    geo = circle.geometry()  # GeometryError (a ValueError): one line, exit 2
    if args.revolutions > 0:  # the flights' control steps at the finest time step, bounded as ifd fly's
        check_control_steps(args.revolutions, 2 * math.pi * float(geo.r) / args.speed,
                            min(DEFAULT_DTS), "--revolutions", CliError)
    return circle


def _inputs(args, given: dict, ac, circle: Circle, anchor: float, suite: SuiteResult) -> list[Input]:
    """Every physical input of the run, given or defaulted (the defaults that change the answer, said)."""
    geo = circle.geometry()
    shape = next(((k, label, v, u) for k, label, v, u in (
        ("colatitude_deg", "colatitude", args.colatitude_deg, "deg"), ("radius_m", "radius", args.radius, "m"),
        ("height_m", "height", args.height, "m")) if v is not None), None)
    out = [Input("aircraft", "aircraft", args.aircraft, given=given["aircraft"]),
           Input("tether_length_m", "tether length", float(geo.L), "m", given["tether_length"]),
           Input("speed_mps", "speed", float(circle.v0), "m/s", given["speed"])]
    if shape is None:
        out.append(Input("colatitude_deg", "colatitude", DEFAULTS["colatitude_deg"], "deg", False,
                         "no --colatitude-deg, --radius or --height"))
    else:
        out.append(Input(shape[0], shape[1], float(shape[2]), shape[3]))
    tension = circle.F_ext if given["tension"] else zero_bank_tension(ac, circle, geo)
    out.append(Input("tension_N", "tension", float(tension), "N", given["tension"],
                     "" if given["tension"] else "the zero-bank tension m v^2 L / r^2, eq. 43"))
    out.append(clockwise_input(args))
    out += [Input("points", "phases", args.points, "", given["points"]),
            Input("revolutions", "revolutions", float(args.revolutions), "", given["revolutions"]),
            ]
    if args.revolutions > 0:
        dts = tuple(float(x) for x in DEFAULT_DTS)
        out.append(Input("flight_dt_s", "flight time steps", dts, "s", False, "fixed",
                         ", ".join(f"1/{1 / dt:.0f}" for dt in dts)))
    if not args.earth:
        out += [Input("planet_radius_m", "planet radius", float(args.planet_radius), "m", given["planet_radius"]),
                Input("flight_planet_radius_m", "flight planet radius", float(args.flight_planet_radius), "m",
                      given["flight_planet_radius"])]
    out += [Input("tether_stiffness_N_m", "tether stiffness", float(args.tether_stiffness), "N/m",
                  given["tether_stiffness"], "" if given["tether_stiffness"] else "a constant tension"),
            Input("anchor_height_m", "anchor height", float(anchor), "m", given["anchor_height"],
                  "" if given["anchor_height"] else ("the identification altitude minus the circle's height"
                                                     if args.aircraft.startswith(PREFIX) else "sea level")),
            Input("tolerances", "tolerances", args.tolerances or "the default case's", given=given["tolerances"])]
    if suite.trim is not None:
        out += [Input("rho_kgm3", "rho", float(suite.trim.rho_kgm3), "kg/m^3", False,
                      "JSBSim's standard atmosphere at the circle"),
                Input("g_mps2", "g", float(suite.trim.g_mps2), "m/s^2", False, "JSBSim's gravity at the circle")]
    return out


def run(args) -> int:
    given = {d: take(args, d)[1] for d in TRACKED}
    # the numbers are inside their physical bounds already (the option types of ifd.io.limits)
    tol = load_tolerances(args.tolerances)
    circle = _circle(args)
    real = args.aircraft if args.aircraft.startswith(PREFIX) else None
    anchor = args.anchor_height
    if anchor is None:
        anchor = identification_anchor_m(real, circle) if real else 0.0
    ac = load_any_aircraft(args.aircraft)
    planets = (None, None) if args.earth else (SpherePlanet(args.planet_radius), SpherePlanet(args.flight_planet_radius))
    if args.junit is not None:
        check_writable_file(args.junit, "--junit")
    status = StatusLine("ifd check", enabled=not args.quiet)
    with status:
            suite = run_suite(ac, circle, points=args.points, revolutions=args.revolutions, earth=args.earth,
                          planet=planets[0], flight_planet=planets[1], anchor_height_m=anchor,
                          tether_stiffness_N_m=args.tether_stiffness, real_aircraft=real, progress=status,
                          # an identified model holds near its condition: FGTrim's turns at that speed only (the
                          # default grid's speeds leave the probed alpha range or the thrust probed there)
                          turn_speeds=(parse_spec(real)[1].speed_mps,) if real else None)
    verdict = _verdict.judge(suite, tol)
    cond = _verdict.condition(suite)
    if args.junit is not None:
        write_junit(args.junit, [check_suite(verdict.judgements, _row, _banked_info(suite))])
    inputs = _inputs(args, given, ac, circle, anchor, suite)
    if args.json:
        out = suite.to_summary(series=not args.no_series)
        out["inputs"] = inputs_summary(inputs)
        out["verdict"] = verdict.to_summary(cond)
        json.dump(jsonable(out), sys.stdout, allow_nan=False)
        sys.stdout.write("\n")
        print(verdict.line(cond), file=sys.stderr)
    else:
        print(defaults_text(inputs))
        _print_summary(suite)
        for j in verdict.judgements:
            print(_row(j))
        for line in _banked_info(suite):
            print(line)
        print(verdict.line(cond))
    if not verdict.ok:
        return 1
    return 1 if (args.require_feasible and not cond.feasible) else 0


def _row(j) -> str:
    """A judgement's line in the text output (also its JUnit failure's message)."""
    return (f"   [{'ok' if j.ok else 'FAIL'}] {j.name}: {_num(j.value)} <= {_num(j.tolerance)} {j.unit}"
            f"{_margin(j)}{' (' + j.detail + ')' if j.detail else ''}")


def _margin(j) -> str:
    """The judgement's margin (value / tolerance), or what stands in for it."""
    if j.margin is not None:
        return f", margin {j.margin:.3g}"
    return ", a count: none may fail" if j.tolerance == 0.0 else ""


def _banked_info(suite: SuiteResult) -> list[str]:
    """The banked turn trims' alpha difference, shown as information with the reason it is not judged."""
    rows = [r for r in (suite.turn_trim.rows if suite.turn_trim is not None else ()) if r.trim_ok and r.phi_cmd_deg]
    if not rows:
        return []
    r = max(rows, key=lambda r: abs(r.d_alpha_deg) / r.tol_alpha_deg)
    return [f"   [info] turn trim banked: d_alpha {r.d_alpha_deg:.3g} deg at V = {r.speed_mps:g} m/s, phi = "
            f"{r.phi_cmd_deg:g} deg (FGTrim's tolerance {r.tol_alpha_deg:.3g} deg) is not judged: FGTrim holds the "
            f"Euler roll and lets beta float (beta {r.beta_deg_jsbsim:.3g} deg), the IFD flies beta = 0 (Euler roll "
            f"{r.phi_deg_ifd:.4g} deg); the like-for-like check is 'IFD turn in JSBSim'"]


def _num(x) -> str:
    return "-" if x is None else f"{x:.3g}"


def _value(x) -> str:
    """A sign experiment's expected/observed value without Python reprs."""
    if x is None:
        return "none"
    if isinstance(x, (list, tuple)):
        return "(" + ", ".join(f"{float(v):.6g}" for v in x) + ")"
    return f"{x:.6g}" if isinstance(x, float) else str(x)


def _print_residuals(tr: TrimResiduals) -> None:
    sol = tr.circle
    reasons = ", ".join(sol.reasons) or "none"
    print(f"circle: L = {float(sol.geometry.L):g} m, r = {float(sol.geometry.r):.4g} m, h = {float(sol.geometry.z0):.4g} m, "
          f"v0 = {float(sol.v0):g} m/s, tension {float(sol.F_ext):.6g} N, bank {math.degrees(float(sol.mu)):.4g} deg, "
          f"alpha {math.degrees(float(sol.alpha)):.4g} deg, T {float(sol.T):.4g} N, "
          f"feasible {'yes' if bool(sol.feasible) else 'no'} (reasons: {reasons})")
    print(f"1. trim residuals at {len(tr.residuals)} phases (rho {tr.rho_kgm3:.7g} kg/m^3, g {tr.g_mps2:.8g} m/s^2 "
          "from JSBSim):")
    for name, s in (("closed_form", tr.closed_form), ("exact", tr.exact)):
        print(f"   {name:12s} force {s.max_force_residual_N:.3g} N ({s.max_force_residual_rel:.3g} m g), "
              f"moment {s.max_moment_residual_Nm:.3g} N m ({s.max_moment_residual_rel:.3g} q S b)")
    if tr.saturation_note:
        print(f"   note: {tr.saturation_note}")
    if tr.earth_terms is not None:
        e = tr.earth_terms
        print(f"   rotating Earth: terms {e.max_terms_force_rel:.3g} m g, {e.max_terms_moment_rel:.3g} q S b; residual "
              f"minus terms {e.max_force_residual_minus_terms_rel:.3g} m g, "
              f"{e.max_moment_residual_minus_terms_rel:.3g} q S b")
    print(f"   gravity tilt at the aircraft {tr.gravity_tilt_rad:.3g} rad (r/R_planet); {tr.limit}")


def _print_flight(suite: SuiteResult) -> None:
    fl = suite.flight
    print(f"2. flight along the parallel (period {fl.period_s:.4g} s):")
    for r in fl.runs:
        print(f"   dt = 1/{1 / r.dt_s:.0f} s, {r.revolutions:g} rev: radius {r.max_radius_error_m:.3g} m, "
              f"height {r.max_height_error_m:.3g} m, speed {r.max_speed_error_mps:.3g} m/s, "
              f"bank {r.max_bank_error_deg:.3g} deg, alpha {r.max_alpha_error_deg:.3g} deg")
    print(f"   cause: {fl.verdict.kind}: {fl.verdict.reason}")
    for r in suite.flight_python.runs if suite.flight_python is not None else ():
        print(f"   (tether direction set from Python, one step late) dt = 1/{1 / r.dt_s:.0f} s: "
              f"radius {r.max_radius_error_m:.3g} m, speed {r.max_speed_error_mps:.3g} m/s, "
              f"bank {r.max_bank_error_deg:.3g} deg")


def _print_turn_trim(suite: SuiteResult) -> None:
    tt = suite.turn_trim
    print("3. eta = 0: JSBSim turn trim (mode 5) vs IFD coordinated turn")
    print("   V[m/s] phi_js  beta_js  alpha_js  alpha_ifd  T_js[N]  T_ifd[N]  mu_ifd  phi_ifd  mu_cl  (deg)"
          "  IFD-turn residual in JSBSim (m g)")
    for r in tt.rows:
        if not r.trim_ok:
            print(f"   {r.speed_mps:6.3g} {r.phi_cmd_deg:7.3f}  trim failed: {r.trim_failure}")
            continue
        print(f"   {r.speed_mps:6.3g} {r.phi_deg_jsbsim:7.3f} {r.beta_deg_jsbsim:8.4f} {r.alpha_deg_jsbsim:9.4f} "
              f"{r.alpha_deg_ifd:9.4f} {r.thrust_N_jsbsim:8.4f} {r.thrust_N_ifd:8.4f} {r.mu_deg_ifd:7.3f} "
              f"{r.phi_deg_ifd:8.3f} {r.mu_classical_deg:6.3f}  {r.ifd_turn_residual_force_rel:.2g}")
    print(f"   FGTrim tolerance {tt.accel_ft_s2} ft/s^2, {tt.angacc_rad_s2} rad/s^2 ({tt.source}); FGTrim holds the "
          "Euler roll at mu_cl, the IFD holds the wind-axis bank: JSBSim's beta is the difference")


def _print_real(rc: RealTetherCheck) -> None:
    s = rc.split
    print(f"5. the same circle on JSBSim's own {rc.aircraft} (a tethered copy of its definition, non-rotating sphere "
          f"R = {rc.planet_radius_m:g} m, anchor {rc.anchor_height_m:.6g} m): {rc.note}")
    print(f"   {rc.throttle_text()}; largest residual over "
          f"{len(rc.phases)} phases: force {rc.max_force_residual_rel:.3g} m g, moment {rc.max_moment_residual_rel:.3g} "
          "q S b")
    print("   by source at phase 0 (JSBSim - IFD)  force FRD x y z [N] | drag side lift [N] | moment roll pitch yaw [N m]")

    def row(name, f_frd, f_w, m):
        return (f"   {name:12s} {f_frd[0]:10.4g} {f_frd[1]:10.4g} {f_frd[2]:10.4g} | {f_w[0]:10.4g} {f_w[1]:10.4g} "
                f"{f_w[2]:10.4g} | {m[0]:10.4g} {m[1]:10.4g} {m[2]:10.4g}")

    for k, f, f_w, m in s.readings():
        print(row(k, f, f_w, m))
    print("   aerodynamics by axis at phase 0: JSBSim - identified model, by kind of term")
    print("   axis   unit  " + "".join(f"{k:>11s}" for k in KINDS) + "      total  largest  (JSBSim's largest term)")
    for a in rc.axes:
        d = a.difference
        big = max(a.terms, key=lambda t: abs(t.value)).name if a.terms else "-"
        print(f"   {a.axis:6s} {a.unit:4s} " + "".join(f"{d[k]:11.4g}" for k in KINDS)
              + f" {a.total_difference:10.4g}  {a.largest_kind:8s} ({big})")


def _print_real_exact(rc: RealTetherCheck) -> None:
    ex = rc.exact
    if ex is None:
        return
    e = ex.exact
    print(f"   exact state on the unmodified {rc.aircraft} ({'converged' if e.converged else 'NOT converged'}: "
          f"{e.reason}): max residual {ex.max_residual:.2e} (tolerance {ex.tolerance:g}; judged: {ex.what()})")
    v = e.values
    print(f"   exact: alpha {math.degrees(v['alpha']):.4f} deg, bank {math.degrees(v['mu']):.4f} deg, throttle "
          f"{v['throttle']:.5f}, aileron/elevator/rudder {', '.join(f'{math.degrees(x):.4f}' for x in e.evaluation.surfaces_rad)} deg; "
          f"{e.model_passes} model passes")
    mfe = ex.model_form_error()
    if mfe:
        print("   closed form minus exact (model-form error, information): "
              + ", ".join(f"{k} {mfe[k]:+.4g}" for k in ("alpha_deg", "bank_deg", "beta_deg", "aileron_deg",
                                                          "elevator_deg", "rudder_deg", "throttle") if k in mfe))
        if "roll_accel_left_radps2" in mfe:
            print(f"   the closed form's state leaves in JSBSim: roll {mfe['roll_accel_left_radps2']:+.4g}, pitch "
                  f"{mfe['pitch_accel_left_radps2']:+.4g}, yaw {mfe['yaw_accel_left_radps2']:+.4g} rad/s^2; u, v, w-dot "
                  f"{mfe['udot_left_mps2']:+.3g}, {mfe['vdot_left_mps2']:+.3g}, {mfe['wdot_left_mps2']:+.3g} m/s^2")


def _print_summary(suite: SuiteResult) -> None:
    print(f"JSBSim {suite.jsbsim_version}  aircraft {suite.aircraft}  planet: {suite.planet.text()}")
    for part, why in suite.errors.items():
        print(f"   part {part} failed: {why}")
    if suite.trim is not None:
        _print_residuals(suite.trim)
    if suite.flight is not None:
        _print_flight(suite)
    if suite.turn_trim is not None:
        _print_turn_trim(suite)
    if suite.signs is not None:
        print("4. sign experiments:")
        for s in suite.signs:
            row = f" [conventions row {s.row}]" if s.row else ""
            print(f"   [{'ok' if s.ok else 'FAIL'}] {s.name}{row}: expected {_value(s.expected)}, "
                  f"observed {_value(s.observed)}")
    if suite.real_aircraft is not None:
        _print_real(suite.real_aircraft)
        _print_real_exact(suite.real_aircraft)
    print("verdict against the tolerances (the real aircraft: the exact state's residuals judged; the closed form's "
          "model-form errors are information):" if suite.real_aircraft is not None else
          "verdict against the tolerances:")
