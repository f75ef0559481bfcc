"""The tethered circle on a real JSBSim aircraft (ifd.jsbsim.checks.stock_tether), on c172x: the identified model's own
generated XML at rounding level, the real aircraft's residual split adding up to JSBSim's derivatives, the added
tether force equal to the IFD's, JSBSim's axis functions adding up to its aerodynamic force and moment, and the
error contract of ``ifd check`` for an aircraft that cannot carry the check."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from ifd.jsbsim.bridge.fdm import Bridge
from ifd.jsbsim.checks import stock_tether as FT
from ifd.jsbsim.checks.circle import Circle
from ifd.jsbsim.checks.residuals import trim_residuals
from ifd.jsbsim.results.stock_tether_types import AXES, KINDS
from ifd.jsbsim.stock.identified_file import load_any_aircraft
from ifd.jsbsim.xml.planet import SpherePlanet

pytestmark = pytest.mark.jsbsim

SPEC = "jsbsim:c172x"
#: L = 400 m, r = 300 m at 50 m/s: a circle the IFD finds feasible with the identified c172x (alpha ~3.5 deg)
CIRCLE = Circle(L=400.0, v0=50.0, radius=300.0)
ANCHOR_M = 1000.0 - math.sqrt(400.0 ** 2 - 300.0 ** 2)  # the circle at the identification altitude


@pytest.fixture(scope="module")
def c172x():
    return load_any_aircraft(SPEC)


@pytest.fixture(scope="module")
def real(c172x):
    return FT.real_aircraft_check(SPEC, c172x, CIRCLE, points=3, planet=SpherePlanet(1e9), anchor_height_m=ANCHOR_M)


def test_identified_xml_residuals_at_rounding_level(c172x):
    """(a) The identified model's generated XML (its polar as the spline XML) holds the circle to <= 1e-9."""
    with Bridge(c172x, planet=SpherePlanet(1e9), anchor_height_m=ANCHOR_M) as br:
        tr = trim_residuals(br, c172x, CIRCLE, 6)
    assert tr.exact.max_force_residual_rel <= 1e-9
    assert tr.exact.max_moment_residual_rel <= 1e-9


def test_real_residual_split_adds_up_to_jsbsims_derivatives(real):
    """(b) Aero + prop + gravity + tether + gear + kinematics (each JSBSim's force minus the IFD's) equals JSBSim's
    m v_dot and J omega_dot, read from its accelerations."""
    s = real.split
    assert np.abs(s.force_sum_N - s.total_force_N).max() <= 1e-9 * real.force_scale_N
    assert np.abs(s.moment_sum_Nm - s.total_moment_Nm).max() <= 1e-9 * real.moment_scale_Nm
    # the residual is a model-form error, far above rounding (else the real aircraft would not have been flown)
    assert real.max_moment_residual_rel > 1e-6


def test_added_tether_is_the_ifds_tether(real):
    """The tether force added to the real aircraft's copy is the IFD's (LOCAL frame, at the CG: no moment)."""
    s = real.split
    assert np.abs(s.force_N["tether"]).max() <= 1e-9 * real.tension_N
    assert np.abs(s.moment_Nm["tether"]).max() <= 1e-9 * real.moment_scale_Nm
    assert np.abs(s.force_N["gravity"]).max() <= 1e-9 * real.force_scale_N  # same sphere, same gravity
    assert np.abs(s.force_N["prop"][0]) <= 1e-6 * real.ifd_thrust_N  # throttle solved for the IFD thrust


def test_jsbsim_axis_functions_add_up_to_its_aerodynamic_force_and_moment(real):
    """JSBSim's own per-function outputs (plus the AERORP -> CG transfer) against its total aerodynamic force and
    moment about the CG; the identified model's terms against the aerodynamic force and moment its balance needs."""
    s = real.split
    ax = {a.axis: a for a in real.axes}
    F_js_B = s.force_N["aero"] + s.F_aero_ifd_B
    M_js_FRD = s.moment_FRD("aero") + np.diag([1.0, -1.0, -1.0]) @ s.M_aero_ifd_B
    js = np.array([sum(ax[a].jsbsim.values()) for a in AXES])
    ifd = np.array([sum(ax[a].ifd.values()) for a in AXES])
    assert np.allclose(js[:3], s.wind_axes_B @ F_js_B, rtol=0, atol=1e-9 * real.force_scale_N)
    assert np.allclose(js[3:], M_js_FRD, rtol=0, atol=1e-9 * real.moment_scale_Nm)
    assert np.allclose(ifd[:3], s.wind_axes_B @ s.F_aero_ifd_B, rtol=0, atol=1e-9 * real.force_scale_N)
    assert np.allclose(ifd[3:], np.diag([1.0, -1.0, -1.0]) @ s.M_aero_ifd_B, rtol=0, atol=1e-9 * real.moment_scale_Nm)
    for a in real.axes:  # each JSBSim term's kinds add up to its value (the ordered decomposition)
        for t in a.terms:
            assert sum(t.by_kind[k] for k in KINDS) == pytest.approx(t.value, rel=1e-12, abs=1e-9)


def test_the_residual_is_the_same_at_every_phase(real):
    """The circle is a parallel of the sphere: every phase is the same flight (information, to rounding)."""
    f = np.array([np.linalg.norm(p.force_N) for p in real.phases])
    assert np.ptp(f) <= 1e-6 * real.force_scale_N


def test_summary_is_plain_json(real):
    d = json.loads(json.dumps(real.to_summary(), allow_nan=False))
    assert d["aircraft"] == "c172x" and len(d["by_axis"]) == 6 and "information" in d["note"]
    assert d["exact"]["ok"] and d["exact"]["max_residual"] <= 1e-9 and "exact state" in d["exact"]["judged"]


def test_tether_force_is_added_to_every_kind_of_external_reactions():
    cg = np.array([1.0, 0.1, 0.9])
    base = '<fdm_config name="x"><aerodynamics/>{}</fdm_config>'
    for body in ("", "<external_reactions/>", "<external_reactions>\n<force name='other'/></external_reactions>"):
        out = FT.with_tether(base.format(body), cg)
        assert out.count('<force name="tether" frame="LOCAL">') == 1
        assert out.count("<external_reactions>") == 1 and out.count("</external_reactions>") == 1
    with pytest.raises(FT.ForeignTetherError, match="already defines"):
        FT.with_tether(base.format('<external_reactions><force name="tether"/></external_reactions>'), cg)


def test_an_aircraft_that_cannot_carry_the_circle_is_judged_not_refused(ifd_cli):
    """A circle the real aircraft's engines cannot fly (737, a tight fast circle; c310 on a 300 m circle at 50 m/s):
    a verdict, not a user error. The closed form's state is flown at full throttle (said, with both thrusts), and
    the exact state on the unmodified aircraft, which is judged, finds no trim: FAIL, exit 1 (both used to be
    refused in one line, exit 2, as if the input were wrong)."""
    for argv in (("jsbsim:737", "2000", "1500", "180"), ("jsbsim:c310", "400", "300", "50")):
        spec, L, r, v = argv
        out = ifd_cli("check", "--aircraft", spec, "--tether-length", L, "--radius", r, "--speed", v,
                      "--revolutions", "0", "--points", "2")
        assert out.returncode == 1, out.stderr
        assert "is beyond full throttle's" in out.stdout and "flown at full throttle" in out.stdout
        judged = [ln for ln in out.stdout.splitlines()
                  if ln.lstrip().startswith("[") and "real aircraft: exact tethered state" in ln]
        assert len(judged) == 1 and judged[0].lstrip().startswith("[FAIL]") and "its stop 1" in judged[0], judged
        assert "Traceback" not in out.stderr


def test_check_json_carries_the_real_aircraft_and_exits_0(ifd_cli):
    """``ifd check --json`` on a jsbsim: aircraft: exit 0 from the identified XML's checks, the real aircraft's
    model-form errors under ``real_aircraft`` (information), its exact state judged, the verdict line on stderr."""
    out = ifd_cli("check", "--aircraft", SPEC, "--tether-length", "400", "--radius", "300", "--speed", "50",
                  "--revolutions", "0", "--points", "2", "--json")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert d["max_force_residual_rel"] <= 1e-9 and d["real_aircraft"]["max_moment_residual_rel"] > 1e-6
    assert d["anchor_height_m"] == pytest.approx(ANCHOR_M)
    assert out.stderr.strip().startswith("verdict: PASS")


def test_the_exact_tethered_state_is_judged_at_1e9(real):
    """The same circle solved exactly on the unmodified c172x: all six scaled residuals within 1e-9 (measured
    5e-12), the closed form's model-form error beside it in physical units (measured: aileron ~0.5 deg, roll
    acceleration ~0.13 rad/s^2), and the verdict's judgement is the exact state's."""
    from ifd.jsbsim.checks.verdict import real_aircraft_judgement

    ex = real.exact
    assert ex.ok and ex.max_residual <= 1e-9
    mfe = ex.model_form_error()
    assert abs(mfe["aileron_deg"]) > 0.05 and abs(mfe["roll_accel_left_radps2"]) > 1e-3  # information, not round-off
    j = real_aircraft_judgement(real)
    assert j.ok and j.tolerance == 1e-9 and j.value == ex.max_residual and "exact state" in j.detail


def test_the_judged_tether_check_fails_on_a_perturbed_state(real):
    """The detector fires: the exact state with the aileron command moved by 1e-5 (or alpha by 1e-6 rad) fails the
    judgement that the exact state passes."""
    from dataclasses import replace

    from ifd.jsbsim.exact.residual import ExactModel
    from ifd.jsbsim.exact.tether import judge_state
    from ifd.jsbsim.stock.stock_fdm import ForeignAircraft
    from ifd.jsbsim.stock.identified_file import parse_spec
    from ifd.jsbsim.checks.verdict import real_aircraft_judgement

    ex = real.exact
    name, cond = parse_spec(SPEC)
    with ForeignAircraft(name, flaps_norm=cond.flaps_norm, gear_down=cond.gear_down) as fa:
        model = ExactModel(fa, cond)
        again = judge_state(model, ex.requirement, ex.exact.values)
        assert again.max_abs <= 1e-9  # an independent evaluation of the solution holds it
        for key, dx in (("aileron", 1e-5), ("alpha", 1e-6)):
            bad = judge_state(model, ex.requirement, {**ex.exact.values, key: ex.exact.values[key] + dx})
            perturbed = replace(real, exact=replace(ex, judged=bad))
            j = real_aircraft_judgement(perturbed)
            assert bad.max_abs > 1e-9 and not j.ok, (key, bad.max_abs)


@pytest.mark.parametrize("spec, L_m, r_m, tension_N", [("jsbsim:J3Cub", 300.0, 200.0, 200.0),
                                                       ("jsbsim:737", 6000.0, 4000.0, 3000.0)])
def test_the_exact_tethered_state_on_other_shipped_aircraft(spec, L_m, r_m, tension_N):
    """The exact tethered state within 1e-9 on J3Cub and the 737 too (measured 1.9e-12 and 1.4e-14), at their
    identification condition."""
    from ifd.jsbsim.exact.tether import exact_tether
    from ifd.jsbsim.stock.identified_file import parse_spec

    name, cond = parse_spec(spec)
    ex = exact_tether(name, cond, speed_mps=cond.speed_mps, altitude_m=cond.altitude_m, radius_m=r_m, tether_m=L_m,
                      tension_N=tension_N)
    assert ex.ok and ex.max_residual <= 1e-9, ex.exact.reason
    assert ex.model_form_error()  # the closed form beside it
