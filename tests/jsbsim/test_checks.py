"""The four checks on the aircraft files, and ``ifd check``."""
from __future__ import annotations

import functools
import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ifd.aircraft import moments
from ifd.aircraft.parameters import load_aircraft
from ifd.cli.check_run import load_tolerances
from ifd.compare.convention_table import check_all
from ifd.io.limits import LIMITS
from ifd.jsbsim.bridge.fdm import Bridge
import ifd.jsbsim.bridge.fdm as bridge_mod
from ifd.jsbsim.bridge.units import FT_M
from ifd.jsbsim.checks.circle import Circle, prepare, zero_bank_tension
from ifd.jsbsim.checks.modes import circle_modes
from ifd.jsbsim.checks.open_loop import flight_along_parallel
from ifd.jsbsim.checks.residuals import state_residual, trim_residuals
from ifd.jsbsim.checks.signs import sign_checks
from ifd.jsbsim.checks.suite import run_suite
from ifd.jsbsim.checks.turn_trim import (TRIM_TOL_ACCEL_FT_S2, TRIM_TOL_ANGACC_RAD_S2, _ifd_turn,
                                         default_turn_speeds, fgtrim_tolerance, longitudinal_jacobian,
                                         longitudinal_residual, tolerance_band, turn_trim_comparison)
from ifd.jsbsim.checks.verdict import judge
from ifd.jsbsim.results import PlanetDesc, SignCheck, SuiteResult
from ifd.jsbsim.xml import aircraft_xml as model
from ifd.jsbsim.xml.planet import SpherePlanet
from ifd.report.case import default_case

pytestmark = pytest.mark.jsbsim
PAPER = dict(L=20.0, v0=11.7, colatitude=math.radians(60.0))
#: The residual goal, relative to m g and q S b.
GOAL_REL = 1e-9


@functools.lru_cache(maxsize=None)
def _ac(name="paper-2kg"):
    return load_aircraft(name)


@functools.lru_cache(maxsize=None)
def _bridge(name="paper-2kg"):
    return Bridge(_ac(name))


@pytest.mark.parametrize("dF", [0.0, -10.0], ids=["zero-bank", "10N-below"])
def test_trim_residuals_paper_aircraft(dF):
    """At the zero-bank tension and 10 N below it: the general IFD state (with JSBSim's gravity vector)
    is a JSBSim equilibrium to far below the goal; the closed form misses only the gravity tilt."""
    ac = _ac()
    F0 = zero_bank_tension(ac, Circle(**PAPER))
    c = Circle(F_ext=F0 + dF, **PAPER)
    r = trim_residuals(_bridge(), ac, c, 12)
    assert float(r.circle.F_ext) == pytest.approx(F0 + dF)
    assert r.max_force_residual_rel <= GOAL_REL * 1e-3
    assert r.max_moment_residual_rel <= GOAL_REL * 1e-3
    # the closed form (uniform gravity) is off by exactly the tilt of gravity, m g r/(R + h)
    tilt = r.gravity_tilt_expected_rad
    assert r.closed_form.max_force_residual_rel == pytest.approx(tilt, rel=0.02)
    assert r.gravity_tilt_rad == pytest.approx(tilt, rel=1e-6)  # JSBSim's gravity vector, read at each phase
    assert len(r.residuals) == 12
    bank_deg = math.degrees(float(r.circle.mu))
    if dF == 0.0:
        assert abs(bank_deg) < 1e-9  # zero-bank tension: mu = 0 (eq. 43)
    else:
        assert bank_deg > 1.0  # less tension: centrifugal-dominated, inward bank
    d = r.to_summary()  # the JSON keys of ifd check --json
    assert d["max_force_residual_rel"] == r.exact.max_force_residual_rel
    assert [x["phase_deg"] for x in d["residuals"]] == [x.phase_deg for x in r.exact.residuals]


@pytest.mark.parametrize("name", [n for n in model.all_aircraft_names() if n != "paper-2kg"])
def test_trim_residuals_other_aircraft(name):
    """A feasible circle for each aircraft: 1.4x its stall speed, kappa = v^2/(g L) = 0.1, colatitude 60 deg."""
    ac = _ac(name)
    v = default_turn_speeds(ac, 1.225, 9.80665)[1]
    c = Circle(L=v * v / (0.1 * 9.80665), v0=v, colatitude=math.radians(60.0))
    r = trim_residuals(_bridge(name), ac, c, 4)
    assert bool(r.circle.feasible), r.circle.reasons
    assert r.max_force_residual_rel <= GOAL_REL * 1e-3
    assert r.max_moment_residual_rel <= GOAL_REL * 1e-3


def test_sign_experiments_all_hold():
    rows = sign_checks(_bridge(), _ac())
    assert rows and all(r.ok for r in rows), [r.name for r in rows if not r.ok]
    names = " ".join(r.name for r in rows)
    for k in ("C_l", "C_m", "C_n", "product of inertia", "alpha", "beta"):
        assert k in names


@functools.lru_cache(maxsize=None)
def _turn_rows():
    return turn_trim_comparison(_bridge(), _ac(), speeds=(13.0, 17.0), banks_deg=(0.0, 30.0))


def test_turn_trim_agrees_within_jsbsims_tolerance_where_the_models_agree():
    """Wings level (phi = 0), both solve the same problem: alpha and thrust agree within what FGTrim's
    tolerance (1e-3 ft/s^2) allows; the IFD bank obeys the classical law exactly at every bank."""
    rows = _turn_rows()
    assert all(r.trim_ok for r in rows.rows) and not rows.failures
    for r in rows.rows:
        assert r.mu_deg_ifd == pytest.approx(r.mu_classical_deg, abs=1e-9)
        assert r.phi_deg_jsbsim == pytest.approx(r.mu_classical_deg, abs=1e-9)  # FGTrim holds phi = mu
        # the IFD's coordinated turn is itself a JSBSim equilibrium (a different one, with beta = 0)
        assert r.ifd_turn_residual_force_rel <= 1e-12
        assert r.ifd_turn_residual_moment_rel <= 1e-12
        # the stated FGTrim tolerance is what the trim reached (FGTrimAxis.h DEFAULT_TOLERANCE)
        assert max(abs(x) for x in r.trim_residual_accel_ft_s2) <= TRIM_TOL_ACCEL_FT_S2
        assert max(abs(x) for x in r.trim_residual_angacc_rad_s2) <= TRIM_TOL_ANGACC_RAD_S2
        if r.phi_cmd_deg == 0.0:
            assert abs(r.d_alpha_deg) <= r.tol_alpha_deg
            assert abs(r.d_thrust_N) <= r.tol_thrust_N
            assert abs(r.beta_deg_jsbsim) <= 1e-9


def test_the_tolerance_band_is_what_fgtrim_accepts():
    """The wings-level check's alpha band (FGTrim's tolerance through the differenced longitudinal Jacobian): the
    IFD state moved to the band's edge (the move that reaches it, J^-1 of a corner of the tolerance box) leaves
    every longitudinal residual in JSBSim within FGTrim's tolerance, and 1.2 times that move leaves one beyond it.
    The detector of the wings-level check: what it accepts is what FGTrim accepts, to first order."""
    ac, br, h = _ac(), _bridge(), 30.0
    p_W = np.array([0.0, 0.0, h])
    g = float(np.linalg.norm(br.environment(p_W)[1]))
    _, _, _, v_W, ifd, _ = _ifd_turn(ac, br, 13.0, 0.0, g, h)
    J, tol = longitudinal_jacobian(br, p_W, v_W, ifd), fgtrim_tolerance(ac)
    band = tolerance_band(J, tol)
    Jinv = np.linalg.inv(J)
    move = Jinv @ (np.sign(Jinv[0]) * tol)
    assert abs(move[0]) == pytest.approx(band[0], rel=1e-12)
    r0 = longitudinal_residual(br, p_W, v_W, ifd)
    edge = np.abs(longitudinal_residual(br, p_W, v_W, ifd, *move) - r0) / tol
    beyond = np.abs(longitudinal_residual(br, p_W, v_W, ifd, *(1.2 * move)) - r0) / tol
    assert edge.max() <= 1.01 and beyond.max() >= 1.15, (edge, beyond)


def test_turn_trim_sideslip_where_the_models_differ():
    """Banked, FGTrim holds the EULER roll at mu = atan(v^2/(g r)) while the IFD's coordinated turn has
    that as its WIND-AXIS bank and a larger Euler roll: JSBSim must sideslip (beta < 0 in a right turn).
    The sideslip is far outside what the trim tolerance could explain."""
    for r in _turn_rows().rows:
        if r.phi_cmd_deg == 0.0:
            continue
        assert r.phi_deg_ifd > r.mu_deg_ifd
        assert r.beta_deg_jsbsim < 0
        # beta tolerance equivalent: the side force FGTrim may leave, tol * m, over q S |CY_beta|
        ac = _ac()
        rho = 1.2
        tol_beta_deg = math.degrees(TRIM_TOL_ACCEL_FT_S2 * FT_M * ac.mass_kg /
                                    (0.5 * rho * r.speed_mps ** 2 * ac.S_m2 * abs(ac.derivatives.CY_beta)))
        assert abs(r.beta_deg_jsbsim) > 100 * tol_beta_deg


def test_flight_along_parallel_error_shrinks_with_the_step():
    """Half a revolution at 1/120 s and 1/480 s: the deviations are integration error (they shrink at
    least 4x for a 4x smaller step, at least first order; the run states JSBSim's integrators)."""
    ac = _ac()
    with Bridge(ac, planet=SpherePlanet(1e8)) as br:
        f = flight_along_parallel(br, ac, Circle(**PAPER), 0.5, samples_per_rev=60)
    a, b = f.runs
    assert b.max_radius_error_m < a.max_radius_error_m / 4
    assert b.max_speed_error_mps < a.max_speed_error_mps / 4
    assert f.verdict.kind == "integration error"
    assert f.verdict.observed_order >= 1.0
    assert set(f.integrators) == {"rate/rotational", "rate/translational", "position/rotational",
                                  "position/translational"}
    assert a.max_radius_error_m < 0.01  # within a centimetre over half a lap
    assert len(a.series.t_s) == len(a.series.radius_err_m) > 10
    m = f.modes
    lam = np.asarray(m.eigenvalues)
    assert m.equilibrium_residual < 1e-10  # linearised about a true JSBSim equilibrium
    # the shift along the circle is neutral: one eigenvalue ~ 0 (finite differences, step 1e-6)
    assert np.min(np.abs(lam)) < 1e-4 * np.max(np.abs(lam))
    assert f.verdict.max_mode_real_part_per_s == m.max_real_part
    assert "max_mode_real_part_per_s" in f.verdict.to_summary()


def test_python_set_tether_direction_lags_one_step():
    """Writing the tether direction from Python before each step makes JSBSim use it one step late: a
    first-order error (about 4x smaller for a 4x smaller step) far above the XML system's."""
    ac = _ac()
    with Bridge(ac, planet=SpherePlanet(1e8)) as br:
        sysf = flight_along_parallel(br, ac, Circle(**PAPER), 0.5, samples_per_rev=60, modes=False)
        pyf = flight_along_parallel(br, ac, Circle(**PAPER), 0.5, samples_per_rev=60, modes=False,
                                    tether="python")
    (a, b), (sa, sb) = pyf.runs, sysf.runs
    ratio = a.max_radius_error_m / b.max_radius_error_m
    assert 2.5 < ratio < 6.0  # first order: 4
    # far above the XML system's at both steps (measured: ~75x at 1/120 s, ~280x at 1/480 s)
    assert a.max_radius_error_m > 10 * sa.max_radius_error_m
    assert b.max_radius_error_m > 10 * sb.max_radius_error_m


def test_cli_check_json_has_the_agreed_keys(ifd_cli):
    out = ifd_cli("check", "--points", "4", "--revolutions", "0.2", "--json", "--no-series")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    for k in ("jsbsim_version", "max_force_residual_rel", "max_moment_residual_rel", "residuals", "flight",
              "turn_trim", "sign_checks"):
        assert k in d
    assert set(d["residuals"][0]) >= {"phase_deg", "udot", "vdot", "wdot", "pdot", "qdot", "rdot"}
    assert set(d["flight"][0]) >= {"revolutions", "dt_s", "max_radius_error_m", "max_height_error_m",
                                   "max_speed_error_mps", "max_bank_error_deg"}
    assert set(d["turn_trim"][0]) >= {"speed_mps", "phi_deg_jsbsim", "beta_deg_jsbsim", "alpha_deg_jsbsim",
                                      "thrust_N_jsbsim", "mu_deg_ifd", "phi_deg_ifd", "alpha_deg_ifd", "thrust_N_ifd",
                                      "mu_classical_deg"}
    assert set(d["sign_checks"][0]) >= {"name", "expected", "observed", "ok"}
    assert d["jsbsim_version"].startswith("1.3.")


@pytest.mark.parametrize("args", [["--aircraft", "no-such-aircraft"], ["--tether-length", "-3"],
                                  ["--planet-radius", "10"]])
def test_cli_check_refuses_bad_input_in_one_line(args, tmp_path, ifd_cli):
    out = ifd_cli("check", "--points", "2", "--revolutions", "0", *args)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr and len(out.stderr.strip().splitlines()) == 1


def test_saturated_elevator_residual_is_the_missing_moment():
    """Past the deflection limit the IFD clips the elevator; JSBSim's moment residual is then exactly the
    moment of the clipped-off deflection, q S c B_eff (u - u_unclipped) (FLU), and nothing else."""
    ac = _ac()
    c = Circle(F_ext=200.0, **PAPER)
    br = _bridge()
    sol = prepare(br, ac, c).solution
    assert bool(np.asarray(sol.u_saturated).reshape(3)[1])
    st = {k: np.asarray(v, dtype=float) for k, v in sol.state_at(0.3).items()}
    res = state_residual(br, st["p_W"], st["v_W"], st["R_W_B"], st["omega_B"], float(sol.T),
                                np.asarray(sol.u).reshape(3), float(sol.F_ext), st["e_r_W"])
    du = np.asarray(sol.u).reshape(3) - np.asarray(sol.u_unclipped).reshape(3)
    ref = np.array([ac.b_m, ac.c_m, ac.b_m])
    expected = float(sol.q) * ac.S_m2 * ref * (moments.control_effectiveness_B(ac.derivatives) @ du)
    np.testing.assert_allclose(res[3:], expected, rtol=1e-9, atol=1e-12)


def test_elastic_tether_enters_the_modes():
    """A spring tether adds radial stiffness: the linearised modes change, the radial drift mode is damped."""
    ac, br = _ac(), _bridge()
    c = Circle(**PAPER)
    m0 = circle_modes(br, ac, c)
    m1 = circle_modes(br, ac, c, stiffness_N_m=200.0)
    assert m1.equilibrium_residual < 1e-10  # the spring is unstretched on the circle
    assert m1.max_real_part < m0.max_real_part


# --- ifd check: verdict, exit codes, --tolerances ------------------------------------------

@pytest.fixture
def _check(ifd_cli):
    """``ifd check`` on a short run, in this process (``ifd_cli``: exit code, stdout and stderr as the command's)."""
    return lambda *args: ifd_cli("check", "--points", "4", "--revolutions", "0.2", *args)


def test_cli_check_passes_and_ends_with_a_one_line_verdict(_check):
    out = _check()
    assert out.returncode == 0, out.stderr
    lines = out.stdout.strip().splitlines()
    assert lines[-1].startswith("verdict: PASS (") and "checks within tolerance" in lines[-1]
    for repr_mark in ("{'", "['", "None", "array("):  # printed from attributes, no Python reprs
        assert repr_mark not in out.stdout, repr_mark


@pytest.mark.parametrize("text, failed", [
    ("flight_radius_error_m = 0.0\n", "flight radius"),
    ("[tolerances]\njsbsim_force_residual_rel = 0.0\n", "residual force"),
])
def test_cli_check_exits_1_outside_a_tolerance(tmp_path, text, failed, _check):
    f = tmp_path / "tol.toml"
    f.write_text(text)
    out = _check("--tolerances", str(f))
    assert out.returncode == 1, out.stderr
    last = out.stdout.strip().splitlines()[-1]
    assert last.startswith("verdict: FAIL: ") and failed in last


@pytest.mark.parametrize("text, word", [("flight_radius_error_mm = 1.0\n", "flight_radius_error_mm"),
                                        ("[geometry]\nradius_m = 3.0\n", "geometry"),
                                        ("flight_radius_error_m = -1.0\n", "flight_radius_error_m"),
                                        ("flight_radius_error_m = \n", "TOML")])
def test_cli_check_refuses_a_bad_tolerance_file_in_one_line(tmp_path, text, word, _check):
    f = tmp_path / "tol.toml"
    f.write_text(text)
    out = _check("--tolerances", str(f))
    assert out.returncode == 2 and out.stdout == ""
    assert len(out.stderr.strip().splitlines()) == 1 and word in out.stderr and "--tolerances" in out.stderr


def test_cli_check_json_keeps_stdout_json_and_the_verdict_on_stderr(_check):
    out = _check("--json", "--no-series")
    assert out.returncode == 0
    d = json.loads(out.stdout)
    assert "series" not in d["flight"][0] and d["turn_trim_failures"] == []
    assert out.stderr.strip().splitlines()[-1].startswith("verdict: PASS")


# --- the suite: part by part ------------------------------------------------------------------------------------

def test_suite_records_a_failing_part_and_runs_the_others():
    def broken(bridge):
        raise RuntimeError("frame experiment broke\non two lines")

    suite = run_suite(_ac(), Circle(**PAPER), points=2, revolutions=0, turn_speeds=(), frame_checks=broken)
    assert suite.errors == {"frame_checks": "RuntimeError: frame experiment broke on two lines"}
    assert suite.trim is not None and suite.signs and suite.flight is None
    d = suite.to_summary()
    assert d["errors"] == suite.errors and d["residual_sweep"] is None and d["max_force_residual_rel"] <= 1e-12
    # the keys of ifd check --json plus the report's parts, asked for here by frame_checks
    assert set(d) == {"jsbsim_version", "aircraft", "planet", "anchor_height_m", "max_force_residual_rel",
                      "max_moment_residual_rel", "residuals", "trim", "flight", "flight_verdict", "flight_modes",
                      "flight_integrators", "flight_python_tether", "flight_python_tether_note", "flight_period_s",
                      "flight_planet_radius_m", "turn_trim", "turn_trim_tolerance", "turn_trim_failures",
                      "sign_checks", "all_signs_ok", "wall_s", "branch_residuals", "earth", "residual_sweep",
                      "tension_N", "errors"}
    v = judge(suite, default_case().tolerances)
    assert v.ok and [j.name for j in v.judgements] == ["residual force", "residual moment", "sign experiments"]


def test_sign_experiments_are_tagged_with_their_conventions_rows():
    rows = sign_checks(_bridge(), _ac())
    ids = {r.row for r in rows} - {None}
    assert ids == {"C_l", "C_m", "C_n", "inertia", "alpha_beta", "euler_roundtrip"}
    assert ids <= {r.id for r in check_all()}
    att = next(r for r in rows if r.row == "euler_roundtrip")
    assert att.ok and att.observed <= 1e-12  # Tec2b and the Euler angles 3-2-1 give one attitude


def test_verdict_fails_a_part_that_did_not_run():
    suite = SuiteResult(jsbsim_version="x", aircraft="a", planet=PlanetDesc(1e9, 9.8), anchor_height_m=0.0, trim=None,
                        flight=None, flight_python=None, turn_trim=None, signs=(SignCheck("s", 1.0, 1.0, True),),
                        wall_s=0.0, errors={"trim_residuals": "NoIFDSolution: none", "turn_trim_comparison": "X: y"})
    v = judge(suite, default_case().tolerances)
    assert not v.ok
    assert v.line() == ("verdict: FAIL: residuals (not computed: NoIFDSolution: none); "
                        "turn trim (not computed: X: y)")


@given(st.dictionaries(st.sampled_from(sorted(default_case().tolerances)),
                       st.floats(min_value=0.0, max_value=LIMITS["tolerance"].hi, allow_nan=False), max_size=6),
       st.booleans())
def test_tolerance_file_overrides_exactly_the_keys_it_gives(tmp_path_factory, given_tol, as_table):
    """Any subset of the case file's [tolerances] keys, as a table or at the top level, replaces exactly those
    defaults (the same keys and validation as a case file)."""
    f = tmp_path_factory.mktemp("tol") / "t.toml"
    body = "".join(f"{k} = {v!r}\n" for k, v in given_tol.items())
    f.write_text(("[tolerances]\n" if as_table else "") + body)
    assert load_tolerances(str(f)) == {**default_case().tolerances, **given_tol}


def test_a_flipped_bridge_frame_map_fails_the_moment_sign_rows(monkeypatch):
    """The moment sign experiments read JSBSim's raw pdot/qdot/rdot: a bridge whose frame map is wrong (here the
    identity instead of D, in and out) cannot hide the error by undoing it on the read-back."""
    monkeypatch.setattr(bridge_mod, "D", np.eye(3))
    ac = _ac()
    with bridge_mod.Bridge(ac) as br:
        rows = sign_checks(br, ac)
    bad = {r.name for r in rows if not r.ok}
    for name in ("C_m", "C_n"):
        assert any(name in n and "FRD" in n for n in bad), (name, bad)
        assert any(name in n and "FLU angular acceleration" in n for n in bad), (name, bad)
