"""Closed-loop flights in JSBSim (ifd.jsbsim.fly.closed_loop): short flights only."""
import math
import pathlib
import tempfile

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ifd.aircraft.parameters import load_aircraft
from ifd.jsbsim.checks.path_residuals import path_residuals
from ifd.jsbsim.fly.closed_loop import FlyError, _Lean, _setup_bridge, bank_error_deg, fly, lost_reason, mismatched
from ifd.jsbsim.xml.actuators import ActuatorLimits, set_rate_limits
from ifd.jsbsim.xml.planet import SpherePlanet
from ifd.paths.sampled import TablePath, TableWind
from ifd.paths.shapes import FigureEight, Helix, Loop, Parallel, Tether
from ifd.paths.wind import Wind

pytestmark = pytest.mark.jsbsim

AC = load_aircraft("paper-2kg")
CIRCLE = Parallel(L=20.0, radius_m=18.544, speed_mps=11.7, tether=Tether(10.0))
ISSUE_KEYS = {"path", "duration_s", "dt_s", "max_position_error_m", "rms_position_error_m", "max_attitude_error_deg",
              "saturation_fraction", "per_lap", "feedforward", "feasible_fraction"}


@pytest.fixture(scope="module")
def circle_flights():
    return {mode: fly(AC, CIRCLE, laps=0.5, mode=mode) for mode in ("closed-loop", "feedback-only")}


def test_feedforward_makes_the_position_error_at_least_ten_times_smaller(circle_flights):
    on, off = circle_flights["closed-loop"], circle_flights["feedback-only"]
    assert not on.diverged and not off.diverged
    assert on.total.rms_position_error_m * 10 <= off.total.rms_position_error_m
    assert on.total.rms_position_error_m < 0.01  # the IFD's feed-forward flies Franchi & Gabellieri's circle to millimetres
    assert on.total.max_attitude_error_deg < 0.05
    assert all(v == 0.0 for v in on.total.saturation_fraction.values())


def test_summary_has_the_issue_keys(circle_flights):
    s = circle_flights["closed-loop"].to_summary()
    assert ISSUE_KEYS <= set(s)
    assert s["feedforward"] is True and circle_flights["feedback-only"].to_summary()["feedforward"] is False
    assert set(s["saturation_fraction"]) == {"aileron", "elevator", "rudder", "throttle"}
    assert s["per_lap"] and ISSUE_KEYS & set(s["per_lap"][0]) >= {"max_position_error_m", "rms_position_error_m"}
    # an integer number of steps per lap (the IFD of one lap serves every lap): dt within 1/lap of 1/120 s
    assert s["dt_s"] == pytest.approx(1 / 120, rel=1e-3) and s["input_delay_s"] == s["dt_s"]
    assert CIRCLE.lap_s / s["dt_s"] == pytest.approx(round(CIRCLE.lap_s * 120), abs=1e-9)
    assert s["duration_s"] == pytest.approx(0.5 * CIRCLE.lap_s, abs=1 / 120)
    series = circle_flights["closed-loop"].series
    assert series.p_W.shape == (series.t_s.size, 3)


def test_actuators_limit_rate_and_position_inside_jsbsim():
    limits = ActuatorLimits(surface_rate_degps=120.0, throttle_rate_per_s=1.0)
    with tempfile.TemporaryDirectory() as d:
        b = _setup_bridge(AC, limits, SpherePlanet(1e8), 0.0, pathlib.Path(d))
        try:
            scale = 0.01 / b.fdm.get_delta_t()
            b.fdm.set_dt(0.01)
            b.set_state([18.0, 0.0, 7.0], [0.0, 11.0, 0.0], np.eye(3), np.zeros(3))
            lean = _Lean(b)
            lean.set_commands([0.5, 0.0, 0.0, 0.2])
            set_rate_limits(b, {n: 1e9 for n in ("aileron", "elevator", "rudder", "throttle")})
            b.run_ic()
            set_rate_limits(b, limits.normalised_rates(AC), scale)
            assert b.get("fcs/aileron-cmd-norm") == pytest.approx(0.5)  # no ramp at the start
            lean.set_commands([-0.5, 3.0, 0.0, 0.2])
            b.run()
            step = math.radians(120.0) / math.radians(25.0) * 0.01
            assert b.get("fcs/aileron-cmd-norm") == pytest.approx(0.5 - step, rel=1e-12)
            for _ in range(60):
                b.run()
            assert b.get("fcs/elevator-cmd-norm") == pytest.approx(1.0)
            assert b.get("fcs/ifd-elevator/saturated") == 1.0 and b.get("fcs/ifd-aileron/saturated") == 0.0
            assert b.get("ifd/de-rad") == pytest.approx(math.radians(25.0))
        finally:
            b.close()


def test_mismatch_changes_only_the_jsbsim_aircraft_and_unknown_keys_are_refused():
    m = mismatched(AC, {"mass": 0.1, "CL_alpha": -0.1, "Cm0": 0.1})
    assert m.mass_kg == pytest.approx(2.2) and m.polar.CL_alpha == pytest.approx(4.3 * 0.9)
    assert m.derivatives.Cm0 == pytest.approx(AC.derivatives.Cm0 * 1.1) and AC.mass_kg == 2.0
    with pytest.raises(FlyError, match="unknown mismatch key 'inertia'"):
        mismatched(AC, {"inertia": 0.1})
    with pytest.raises(FlyError, match="turbulence"):
        fly(AC, CIRCLE, laps=0.1, turbulence="hurricane")
    with pytest.raises(FlyError, match="mode"):
        fly(AC, CIRCLE, laps=0.1, mode="autopilot")


def test_robust_to_mismatch_and_turbulence_with_bounded_error():
    """The JSBSim aircraft 10 % off the IFD's model and JSBSim turbulence (W20 = 1 m/s): bounded (measured
    2.9 m at the start of the mismatch flight, settling to ~0.6 m rms per lap over six laps)."""
    r = fly(AC, CIRCLE, laps=0.5, mismatch={"mass": 0.1, "CL_alpha": -0.1, "Cm0": 0.1}, turbulence="1")
    assert not r.diverged
    assert r.total.max_position_error_m < 4.0
    s = r.to_summary()
    assert s["mismatch"] == {"mass": 0.1, "CL_alpha": -0.1, "Cm0": 0.1} and s["turbulence"] == "1"
    calm = fly(AC, CIRCLE, laps=0.5)
    assert r.total.rms_position_error_m > 10 * calm.total.rms_position_error_m  # the mismatch is really flown


def test_the_ifd_along_paths_in_shear_is_an_equilibrium_of_jsbsim_at_every_sample():
    """Closed-loop flight: every sample's IFD state (with the path's acceleration) put into JSBSim, <= 1e-9."""
    cases = [(CIRCLE, Wind(4.0, 30.0, 0.14)),
             (FigureEight(L=50.0, speed_mps=16.0, width_deg=90.0, height_deg=24.0, speed_law="energy",
                          tether=Tether(10.0)), Wind(6.0, 0.0, 0.14)),
             (Loop(tether=Tether(20.0)), Wind(3.0))]
    for path, wind in cases:
        s = path_residuals(AC, path, wind, n=12).to_summary()
        assert s["transferred"] >= 4, path.name
        assert s["max_force_residual_rel"] <= 1e-9 and s["max_moment_residual_rel"] <= 1e-9, (path.name, s)


def test_bank_error_by_hand():
    """A roll of the wing about the flow by 3 deg reads as a 3 deg bank error; yaw about the lift does not."""
    v = np.array([[10.0, 0.0, 0.0]])
    R_d = np.eye(3)[None]
    R = Rotation.from_rotvec([math.radians(3.0), 0.0, 0.0]).as_matrix()[None]
    assert bank_error_deg(R, v, R_d, v)[0] == pytest.approx(3.0, rel=1e-12)
    R2 = Rotation.from_rotvec([0.0, 0.0, 0.1]).as_matrix()[None]
    assert abs(bank_error_deg(R2, v, R_d, v)[0]) < 1e-12


def test_the_table_hermite_reproduces_polynomials_of_its_degree_and_the_given_jerk_and_snap():
    """With p, v, a (quintic), + jerk (septic), + snap (nonic) a polynomial of degree 2m - 1 is reproduced exactly
    between the samples, and the jerk and snap at the samples are the given ones."""
    rng = np.random.default_rng(3)
    for m, name in ((3, "quintic"), (4, "septic"), (5, "nonic")):
        c = rng.normal(size=(2 * m, 3))
        t = np.array([0.0, 0.4, 1.1, 1.5, 2.6])

        def d(k, tt):  # the k-th derivative of sum_j c_j t^j
            return sum(c[j] * (math.factorial(j) / math.factorial(j - k)) * tt[:, None] ** (j - k)
                       for j in range(k, 2 * m))

        given = [d(k, t) for k in range(m)]
        tab = TablePath(t, *given[:3], j_W=given[3] if m > 3 else None, s_W=given[4] if m > 4 else None)
        assert tab.interpolation.startswith(name)
        tt = np.linspace(0.0, 2.6, 37)
        s = tab.sample(tt)
        for k, got in enumerate((s.p_W, s.v_W, s.a_W, s.j_W, s.s_W)):
            scale = float(np.abs(d(k, tt)).max())
            assert np.abs(got - d(k, tt)).max() <= 1e-9 * scale, (name, k)


def test_a_table_of_a_helix_with_jerk_and_snap_flies_the_helix_closer_than_the_quintic():
    h = Helix(radius_m=30.0, speed_mps=13.0, climb_mps=1.0, z0_m=30.0)
    t = np.arange(0.0, 3.0001, 0.5)
    s = h.sample(t)
    quintic = TablePath(t, s.p_W, s.v_W, s.a_W)
    nonic = TablePath(t, s.p_W, s.v_W, s.a_W, j_W=s.j_W, s_W=s.s_W)
    tt = np.linspace(0.0, 3.0, 61)
    exact = h.sample(tt)
    err = {k: float(np.abs(p.sample(tt).s_W - exact.s_W).max()) for k, p in (("q", quintic), ("n", nonic))}
    assert np.abs(nonic.sample(t).s_W - s.s_W).max() <= 1e-12 * np.abs(s.s_W).max()  # the given snap
    assert err["n"] < 0.05 * err["q"], err


def test_a_table_wind_passes_through_its_samples_and_rates():
    """The table's wind at its samples is the given one, with ``w_dot_W`` its rate too (the cubic through both);
    between samples a wind linear in time is reproduced exactly (by both); past the table's end it is held."""
    t = np.array([0.0, 0.5, 1.25, 2.0]) + 10.0
    rate = np.array([0.4, -0.2, 0.1])
    w = np.outer(t - 10.0, rate) + np.array([1.0, 2.0, 0.0])
    for tw in (TableWind(t, w), TableWind(t, w, np.tile(rate, (t.size, 1)))):
        tt = np.linspace(0.0, 2.0, 17)
        got, got_dot, _ = tw.along_path(None, tt)
        assert np.abs(got - (np.outer(tt, rate) + np.array([1.0, 2.0, 0.0]))).max() <= 1e-12
        assert np.abs(got_dot - rate).max() <= 1e-12
        assert np.allclose(tw.velocity_at(np.zeros(3), 2.5), w[-1], rtol=0.0, atol=1e-12)
    wiggle = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    rates = np.array([[0.5, 0.0, 0.0], [-1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    tw = TableWind(t, wiggle, rates)
    _, got_dot, _ = tw.along_path(None, t - 10.0)
    assert np.abs(got_dot - rates).max() <= 1e-12  # the given rates at the samples


@pytest.mark.parametrize("e_p", [float("nan"), float("inf")])
def test_a_flight_whose_state_is_not_finite_says_so(e_p):
    """A NaN position error is no distance above the limit: the stop reason names the failed integration."""
    assert "not finite at t = 0.5 s" in lost_reason(e_p, 100.0, 0.5)
    assert lost_reason(150.0, 100.0, 0.5) == "position error 150 m above 100 m at t = 0.5 s"
