"""Identification of an IFD model from unmodified JSBSim aircraft, and the JSBSim facts it relies on."""
import math
import os
import tempfile
try:  # Python >= 3.11
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python 3.10
    import tomli as tomllib

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ifd.aircraft.parameters import load_aircraft
from ifd.jsbsim.bridge.units import FT_M, SLUG_KG
from ifd.jsbsim.stock import locate as foreign_locate
from ifd.jsbsim.stock.identified_file import (HEADER, IdentifiedFileError, load_any_aircraft, load_jsbsim_aircraft,
                                              parse_spec, toml_text, write_parameter_file)
from ifd.jsbsim.stock.identify import identify
from ifd.jsbsim.stock.probe import Condition, Prober, coefficients
from ifd.jsbsim.stock.readings import euler321
from ifd.jsbsim.stock.steady import solve_steady
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft, ForeignError, locate
from ifd.numerics.frames import euler321_to_rotation

pytestmark = pytest.mark.jsbsim

C172 = Condition(50.0, 1000.0)


@pytest.fixture(scope="module")
def c172x():
    return identify("c172x", C172)


def paper_dir():
    """The folder of the project's own generated paper-2kg.xml (beside its TOML, wherever the package keeps it)."""
    return str(load_aircraft("paper-2kg").path.parent)


@pytest.fixture(scope="module")
def paper_import():
    return identify(paper_dir(), Condition(12.0, 100.0), alpha_range_deg=(-10.0, 12.0))


def _started(name="c172x", throttle=0.7, alpha=math.radians(3.0), **kw):
    fa = ForeignAircraft(name, **kw)
    fa.configure()
    fa.set_state(vt_mps=50.0, altitude_m=1000.0, alpha_rad=alpha)
    fa.run_ic()
    fa.start_engines()
    fa.set_throttle(throttle)
    fa.settle_engines()
    return fa


# --- facts about JSBSim 1.3.3 ------------------------------------------------------------

def test_run_ic_takes_alpha_dot_from_its_previous_pass():
    """Two run_ic at the same IC differ (the first remembers the previous state); repeating converges."""
    with _started() as fa:
        fa.set_state(vt_mps=50.0, altitude_m=1000.0, alpha_rad=math.radians(10.0))
        seq = []
        for _ in range(5):
            fa.run_ic()
            seq.append(fa.read().alphadot_radps)
        assert abs(seq[1] - seq[0]) > 1e-4
        assert abs(seq[4] - seq[3]) < 1e-9 * (1 + abs(seq[4]))
        assert abs(seq[4]) > 0.05  # far from equilibrium: a state feels its own imbalance


def test_alpha_dot_is_about_a_fifth_of_the_pitching_moment_at_10_deg_on_c172x():
    with _started() as fa:
        P = Prober(fa, C172)
        mp = fa.mass_properties()
        a = math.radians(10.0)
        s = P.sample(a)
        clean = coefficients(s, a, 0.0, mp.S_m2, mp.b_m, mp.c_m)[4]
        raw = coefficients(s.raw(), a, 0.0, mp.S_m2, mp.b_m, mp.c_m)[4]
        share = abs(raw - clean) / abs(clean)
        assert 0.1 < share < 0.35, share


def test_alpha_dot_removal_matches_the_aircraft_files_own_derivative():
    """The removed C_m equals c172x.xml's Cmadot term, read from JSBSim's own aero/coefficient/Cmadot at the probe:
    two independent routes to one number. They differ by the moment the lift's alpha-dot term (CLadot) makes about
    the CG through the offset of the aerodynamic reference point (0.13 % here), hence rel = 5e-3."""
    with _started() as fa:
        P = Prober(fa, C172)
        mp = fa.mass_properties()
        a = math.radians(6.0)
        s = P.sample(a)
        fa.set_state(vt_mps=50.0, altitude_m=1000.0, alpha_rad=a)  # the upright probe, as s.raw() evaluated it
        P.settled()
        from_file = fa.get("aero/coefficient/Cmadot") / (fa.get("aero/qbar-area") * fa.get("metrics/cbarw-ft"))
        removed = (coefficients(s.raw(), a, 0.0, mp.S_m2, mp.b_m, mp.c_m)[4]
                   - coefficients(s, a, 0.0, mp.S_m2, mp.b_m, mp.c_m)[4])
        assert removed == pytest.approx(from_file, rel=5e-3)
        assert abs(from_file) > 0.01


def test_engines_need_set_running_and_a_propeller_its_steady_state():
    fa = ForeignAircraft("c172x")
    with fa:
        fa.configure()
        fa.set_state(vt_mps=50.0, altitude_m=1000.0, alpha_rad=0.05)
        fa.set_throttle(0.7)
        fa.settle_engines()
        assert abs(fa.read().thrust_N) < 1e-9  # not running
        fa.start_engines()
        fa.set_throttle(0.6)
        fa.settle_engines()
        T06 = fa.read().thrust_N
        fa.set_throttle(0.8)
        fa.run_ic()
        assert fa.read().thrust_N == pytest.approx(T06, rel=1e-12)  # no steady state yet: thrust unchanged
        fa.settle_engines()
        assert fa.read().thrust_N > 1.2 * T06


def test_effective_gravity_is_what_jsbsim_applies_not_the_gravity_property():
    with _started() as fa:
        r = fa.read()
        g_eff = np.linalg.norm(r.g_eff_B())
        g_prop = fa.get("accelerations/gravity-ft_sec2") * FT_M
        assert abs(g_eff / g_prop - 1) > 1e-3  # centrifugal of the rotating Earth at the equator
        assert abs(g_eff / 9.80665 - 1) > 1e-3
        # the rotating Earth's centrifugal acceleration omega^2 r at the equator explains the difference
        omega, r_m = 7.292115e-5, (20925646.32546 + 1000.0 / FT_M) * FT_M
        assert g_prop - g_eff == pytest.approx(omega ** 2 * r_m, rel=2e-2)


def test_mass_comes_from_the_property_tree_not_the_empty_weight():
    with _started() as fa:
        mp = fa.mass_properties()
        empty_kg = 1454.0 / 32.174049 * SLUG_KG  # c172x.xml <emptywt> 1454 LBS
        assert mp.mass_kg > empty_kg + 100.0  # fuel, pilot and passengers are point masses
        assert mp.mass_kg == pytest.approx(fa.get("inertia/mass-slugs") * SLUG_KG)


def test_flaps_must_be_set_not_only_commanded():
    with ForeignAircraft("c172x") as fa:
        fa.set("fcs/flap-cmd-norm", 1.0)
        fa.set_state(vt_mps=40.0, altitude_m=1000.0, alpha_rad=0.05)
        fa.run_ic()
        assert fa.get("fcs/flap-pos-norm") < 0.5  # the flap actuator has not moved at zero time step
    with ForeignAircraft("c172x", flaps_norm=1.0) as fa:
        fa.configure()
        fa.set_state(vt_mps=40.0, altitude_m=1000.0, alpha_rad=0.05)
        fa.run_ic()
        assert fa.get("fcs/flap-pos-norm") == pytest.approx(1.0)


def test_simple_trim_modes_and_fgtrim_moves_the_pitch_trim():
    with _started() as fa:
        fa.set_controls()
        out = fa.trim("full")
        assert out.converged, out.reason
        assert fa.get("fcs/elevator-cmd-norm") == 0.0 and abs(fa.get("fcs/pitch-trim-cmd-norm")) > 0.05
        fa.set_state(vt_mps=50.0, altitude_m=1000.0, alpha_rad=0.0, phi_rad=math.radians(30.0))
        out = fa.trim("turn")
        assert out.converged, out.reason
        assert fa.get("velocities/psidot-rad_sec") > 0.05  # mode 5 turns at g tan(phi)/u
        fa.set_state(vt_mps=50.0, altitude_m=1000.0, alpha_rad=0.0)
        assert fa.trim("longitudinal").converged


def test_euler_matrix_matches_frames():
    for ang in [(0.1, -0.2, 0.3), (1.0, 0.5, -2.0), (-0.3, 1.2, 3.0)]:
        assert np.allclose(euler321(*ang), euler321_to_rotation(*ang), atol=1e-15)


def test_unknown_aircraft_is_one_line():
    with pytest.raises(ForeignError, match="no JSBSim aircraft 'nosuch'"):
        locate("nosuch")


def test_an_aircraft_folder_is_copied_without_fifos_and_broken_links(tmp_path):
    src = tmp_path / "plane"
    (src / "Systems").mkdir(parents=True)
    (src / "plane.xml").write_text("<fdm_config/>")
    (src / "Systems" / "fcs.xml").write_text("<system/>")
    os.mkfifo(src / "pipe")  # copying it would fail (a named pipe), reading it would wait forever
    (src / "gone.xml").symlink_to(tmp_path / "nosuch.xml")
    (src / "fcs-link.xml").symlink_to(src / "Systems" / "fcs.xml")  # a link is copied as what it names
    foreign_locate.copy_model_folder(src, tmp_path / "copy")
    got = sorted(str(p.relative_to(tmp_path / "copy")) for p in (tmp_path / "copy").rglob("*"))
    assert got == ["Systems", "Systems/fcs.xml", "fcs-link.xml", "plane.xml"]
    assert not (tmp_path / "copy" / "fcs-link.xml").is_symlink()


def test_a_folder_of_other_things_is_refused_before_anything_is_copied(tmp_path, monkeypatch):
    monkeypatch.setattr(foreign_locate, "MAX_FILES", 5)
    home = tmp_path / "home"
    home.mkdir()
    (home / "plane.xml").write_text("<fdm_config/>")
    for k in range(6):
        (home / f"notes{k}.txt").write_text("x")
    # this process's own folders only (ifd-foreign-<pid>-...): a parallel worker makes and removes its own meanwhile
    ours = lambda: {p for p in os.listdir(tempfile.gettempdir())  # noqa: E731
                    if p.startswith(f"ifd-foreign-{os.getpid()}-")}
    before = ours()
    with pytest.raises(ForeignError, match=r"home: holds more than 5 files") as exc:
        ForeignAircraft(str(home / "plane.xml"))
    assert "\n" not in str(exc.value)
    assert ours() == before  # its temporary folder is gone again


# --- the round trip on the project's own generated aircraft -------------------------------------------

def test_paper_2kg_round_trip_recovers_polar_and_derivatives(paper_import, paper):
    ac = paper_import.aircraft
    a = np.radians(np.linspace(-10.0, 12.0, 301))
    assert np.allclose(ac.polar.CL(a), paper.polar.CL(a), rtol=1e-9, atol=1e-12)
    assert np.allclose(ac.polar.CD(a), paper.polar.CD(a), rtol=1e-9, atol=1e-12)
    for k in paper.derivatives.__dataclass_fields__:
        x, y = getattr(ac.derivatives, k), getattr(paper.derivatives, k)
        assert x == pytest.approx(y, rel=1e-9, abs=1e-12), k
    assert ac.mass_kg == pytest.approx(paper.mass_kg, rel=1e-12)
    assert np.allclose(ac.I_B, paper.I_B, rtol=1e-12, atol=1e-15)
    assert (ac.S_m2, ac.b_m, ac.c_m) == pytest.approx((paper.S_m2, paper.b_m, paper.c_m), rel=1e-12)
    assert np.allclose(ac.deflection_max_rad, paper.deflection_max_rad, rtol=1e-12)
    assert ac.T_max_N == pytest.approx(paper.T_max_N, rel=1e-12)


# --- c172x ---------------------------------------------------------------------------------------------

def test_c172x_identification_is_fast_and_converged(c172x):
    assert c172x.seconds < 10.0
    assert c172x.derivative_checks["fixed_point_steps"][-1] < 1e-8
    s = c172x.to_summary()
    assert s["mass_kg"] > 1000 and s["derivatives"]["Cm_alpha"] < 0 and s["derivatives"]["Cm_q"] < 0
    # the IFD at the identified model's own operating point returns that point
    st = solve_steady(c172x.aircraft, c172x.propulsion, c172x.rho_kgm3, c172x.g_W, C172.speed_mps)
    assert st.alpha_rad == pytest.approx(c172x.alpha_op_rad, abs=1e-8)


def test_parameter_file_round_trip(c172x, tmp_path):
    paths = write_parameter_file(c172x, tmp_path)
    toml = paths[-1]
    assert toml.read_text().startswith(HEADER)
    ac = load_aircraft(toml)
    a = np.radians(np.linspace(-6.0, 16.0, 101))
    assert np.array_equal(ac.polar.CL(a), c172x.aircraft.polar.CL(a))
    assert ac.derivatives == c172x.aircraft.derivatives
    assert np.array_equal(ac.I_B, c172x.aircraft.I_B)
    assert any("c172x" in s and "unmodified" in s for s in ac.sources)
    data = tomllib.loads(toml.read_text())
    assert data["nominal"]["jsbsim_aircraft"] == "c172x"
    # never over a file ifd did not write
    toml.write_text("# mine\n")
    with pytest.raises(IdentifiedFileError, match="not written by ifd"):
        write_parameter_file(c172x, tmp_path)
    assert toml.read_text() == "# mine\n"
    other = tmp_path / "x"
    (other / "c172x").mkdir(parents=True)
    (other / "c172x" / "c172x-polar.csv").write_text("mine")  # a user's CSV without ifd's TOML beside it
    with pytest.raises(IdentifiedFileError, match="c172x-polar.csv exists"):
        write_parameter_file(c172x, other)
    assert sorted(p.name for p in (other / "c172x").iterdir()) == ["c172x-polar.csv"]


def test_jsbsim_name_hook():
    assert parse_spec("jsbsim:c172x")[1] == Condition(50.0, 1000.0)
    assert parse_spec("jsbsim:foo@30,200")[1] == Condition(30.0, 200.0)
    for bad in ("jsbsim:", "jsbsim:foo", "jsbsim:c172x@x", "jsbsim:c172x@-1,0", "c172x"):
        with pytest.raises(IdentifiedFileError):
            parse_spec(bad)
    ac = load_jsbsim_aircraft(f"jsbsim:{paper_dir()}@12,100")
    assert ac.name == "paper-2kg" and ac.path is None


@given(st.dictionaries(st.from_regex(r"[A-Za-z][A-Za-z0-9_]{0,10}", fullmatch=True),
                       st.one_of(st.floats(allow_nan=False), st.text(max_size=20), st.booleans(),
                                 st.lists(st.floats(allow_nan=False, allow_infinity=False), max_size=4)),
                       max_size=6))
def test_toml_writer_round_trips(table):
    back = tomllib.loads(toml_text({"s": table}))["s"]
    assert back == table


def test_actuator_lag_is_bypassed_only_with_the_trim_status_on():
    """c172x's elevator actuator: one run_ic after a command step moves the surface only part of the way unless the
    trim status is on (ForeignAircraft.configure turns it on for every probe)."""
    with ForeignAircraft("c172x") as fa:
        fa.set_state(vt_mps=50.0, altitude_m=1000.0, alpha_rad=0.05)
        pos = []
        for status in (False, True):
            fa.fdm.set_trim_status(status)
            fa.set_controls(elevator=0.0)
            fa.run_ic()
            fa.set_controls(elevator=0.5)
            fa.run_ic()
            pos.append(fa.get("fcs/elevator-pos-rad"))
        assert pos[0] < 0.6 * pos[1]


def test_load_any_aircraft_passes_plain_names_through(paper):
    assert load_any_aircraft("paper-2kg").derivatives == paper.derivatives
    with pytest.raises(IdentifiedFileError, match="no default condition"):
        load_any_aircraft("jsbsim:nosuch")


@pytest.mark.jsbsim
def test_a_glider_identifies_and_loads_without_a_thrust_limit():
    """SGS has no engine: its file carries no T_max_N (the loader's default, unlimited) and says no thrust was
    probed; every command can then read it (a tethered check on it is refused in one line: no engine)."""
    ac = load_jsbsim_aircraft("jsbsim:SGS")
    assert ac.name == "SGS" and math.isinf(ac.T_max_N) and ac.mass_kg > 0
