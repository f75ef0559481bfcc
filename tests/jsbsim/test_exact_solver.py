"""The exact trim's solver: converged to 1e-9 on every residual, agreeing with FGTrim inside FGTrim's own
tolerance (carried through the Jacobian), cheaper in model passes, back to itself from a perturbed start, and the
controls' limits as a reason."""
import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ifd.jsbsim.exact import motions
from ifd.jsbsim.exact.residual import ExactModel
from ifd.jsbsim.exact.seed import NEUTRAL, start_from
from ifd.jsbsim.exact.solver import (AT_LIMIT, FCS_MOVING, NOT_CONVERGED, THROTTLE_AT_1, TOL, _outside_limits, solve,
                                    start_vector)
from ifd.jsbsim.exact.exact_trim import Motion, exact_trim
from ifd.jsbsim.stock.probe import Condition
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft
from ifd.numerics.frames import D, euler321_to_rotation

pytestmark = pytest.mark.jsbsim

C172 = Condition(50.0, 1000.0)


@pytest.fixture(scope="module")
def c172x():
    with ForeignAircraft("c172x") as fa:
        model = ExactModel(fa, C172)
        ref = solve(model, motions.level(50.0, 1000.0), NEUTRAL)
        assert ref.converged, ref.reason
        yield model, ref


def test_c172x_level_from_the_closed_form_agrees_with_fgtrim_inside_its_tolerance():
    run = exact_trim("c172x", C172, Motion(50.0, 1000.0))
    assert run.converged and run.exact.max_residual <= TOL
    assert run.closed is not None and run.fgtrim is not None and run.fgtrim.trim.converged
    d = run.fgtrim_differences()
    assert d["within_fgtrim_tolerance"] and all(d["within_fgtrim_tolerance"].values()), d
    # FGTrim's own residual is inside its tolerance but far above the exact trim's; put into the exact model (an
    # independent evaluation: engines settled to stationarity, passes until stationary) its answer holds there too
    assert np.all(np.abs(run.fgtrim.residual) <= run.fgtrim.tolerance)
    assert run.fgtrim_holds is True and np.all(np.abs(run.fgtrim_in_exact.residual) <= 0.5 * run.fgtrim.tolerance)
    assert np.abs(run.fgtrim.residual).max() > 1e3 * run.exact.max_residual
    # the closed form starts close: a few Newton-like steps, far fewer passes than FGTrim
    assert run.exact.jacobians == 1
    assert 5 * run.exact.model_passes <= run.fgtrim.trim.model_passes
    # the model-form error of the identified model: the side force it lacks at beta = 0 banks the exact trim
    mfe = run.model_form_error()
    assert abs(mfe["alpha_deg"]) < 1e-3 and abs(mfe["phi_deg"]) > 0.05
    assert abs(mfe["ifd_state_v_dot_FRD_mps2"][1]) > 1e-3


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.floats(-1.0, 1.0), min_size=6, max_size=6))
def test_an_exact_trim_perturbed_returns_to_itself(c172x, unit):
    """From the exact trim moved by up to 2 deg of alpha and bank, 0.1 of throttle and 0.1 of each command, the
    solver comes back to the same trim (to 1e-9 in every unknown)."""
    model, ref = c172x
    req = ref.requirement
    span = {"alpha": math.radians(2.0), "mu": math.radians(2.0), "throttle": 0.1, "elevator": 0.1,
            "aileron": 0.1, "rudder": 0.1}
    start = dict(ref.values)
    for k, u in zip(model.free_names(req), unit):
        start[k] += span[k] * u
    again = solve(model, req, start)
    assert again.converged, again.reason
    for k in model.free_names(req):
        assert again.values[k] == pytest.approx(ref.values[k], abs=1e-9), k


def test_the_fgtrim_turn_holds_the_roll_and_the_coordinated_turn_zero_sideslip(c172x):
    model, _ = c172x
    g = model.gravity_mps2()
    bank = math.radians(30.0)
    fg = solve(model, motions.fgtrim_turn(50.0, 1000.0, bank, g), NEUTRAL)
    co = solve(model, motions.coordinated_turn(50.0, 1000.0, turn_rate_radps=motions.bank_turn_rate(50.0, bank, g)),
               NEUTRAL)
    assert fg.converged and co.converged
    assert fg.evaluation.euler_rad[0] == pytest.approx(bank, abs=1e-12)
    assert co.values["beta"] == 0.0 and co.evaluation.beta_jsbsim_rad == pytest.approx(0.0, abs=1e-12)
    assert abs(fg.values["beta"]) > 1e-4  # FGTrim's turn sideslips
    assert co.evaluation.euler_rad[0] != pytest.approx(bank, abs=1e-4)  # the coordinated turn banks its own way


def test_a_pull_up_and_a_tethered_phase_converge(c172x):
    model, _ = c172x
    pull = solve(model, motions.pullup(50.0, 1000.0, 1.5, model.gravity_mps2()), NEUTRAL)
    assert pull.converged, pull.reason
    assert pull.values["alpha"] > 0.04  # more lift than level flight
    teth = solve(model, motions.tethered_phase(40.0, 1000.0, radius_m=150.0, tether_m=300.0, tension_N=800.0),
                 NEUTRAL)
    assert teth.converged, teth.reason
    with pytest.raises(ValueError, match="shorter than the tether"):
        motions.tethered_phase(40.0, 1000.0, radius_m=300.0, tether_m=200.0, tension_N=1.0)


def test_a_trim_beyond_full_throttle_says_so(c172x):
    model, _ = c172x
    res = solve(model, motions.climb(50.0, 1000.0, math.radians(20.0)), NEUTRAL)
    assert not res.converged
    assert res.reason.startswith("a control at its limit: the throttle would need")
    assert res.category == THROTTLE_AT_1
    assert 0.0 <= res.values["throttle"] <= 1.0  # what JSBSim flew


def test_a_trajectory_sample_of_the_ifds_kind_is_the_same_problem(c172x):
    """One sample given as the IFD gives it (attitude R_W_B, body rates in FLU): the requirement of a steady
    coordinated turn rebuilt from its own exact trim is that turn, and solves to the same trim."""
    model, _ = c172x
    turn = motions.coordinated_turn(50.0, 1000.0, turn_rate_radps=0.15)
    ref = solve(model, turn, NEUTRAL)
    assert ref.converged
    R_W_B = D @ euler321_to_rotation(*ref.evaluation.euler_rad) @ D
    omega_B = R_W_B.T @ turn.omega_W
    sample = motions.trajectory_sample(1000.0, turn.v_W, turn.a_W, R_W_B, omega_B, np.zeros(3))
    assert np.allclose(sample.omega_W, turn.omega_W, atol=1e-15) and not sample.omega_dot_W.any()
    again = solve(model, sample, ref.values, jacobian=ref.jacobian)
    assert again.converged and again.jacobians == 0
    for k in model.free_names(sample):
        assert again.values[k] == pytest.approx(ref.values[k], abs=1e-9)


def test_a_need_far_beyond_a_stop_is_a_reason_not_a_number():
    """Hand-set: the throttle on its stop 1 while hybr's linear continuation needs 2.8e8 (a flat thrust near full
    throttle); the elevator needing 1.2, within two ranges of its stop, is believed. The category is the throttle's."""
    ev = SimpleNamespace(residual=np.array([0.1, 0.0, -0.02, 0.0, 0.0, 0.0]))
    text, cat = _outside_limits({"throttle": 2.8e8, "elevator": 1.2}, {"throttle": 1.0, "elevator": 1.0},
                                ("throttle", "elevator"), ev)
    assert cat == THROTTLE_AT_1
    assert "2.8e+08" not in text and "throttle at its stop 1 " in text
    assert "the elevator would need 1.2 " in text and "udot residual 1.000e-01" in text
    text, cat = _outside_limits({"rudder": -1.4}, {"rudder": -1.0}, ("rudder",), ev)
    assert cat == AT_LIMIT and "the rudder would need -1.4 " in text


class _UndefinedBeyond:
    """The c172x's exact model whose residual is NaN wherever the throttle exceeds 0.3 (as JSBSim's paraglider
    gives NaN accelerations at 60 m/s): every other call is the real model's."""

    def __init__(self, model):
        self.model = model

    def __getattr__(self, name):
        return getattr(self.model, name)

    def evaluate(self, req, x, settle=False):
        ev = self.model.evaluate(req, x, settle=settle)
        return replace(ev, residual=np.full(6, np.nan)) if ev.values["throttle"] > 0.3 else ev


def test_a_residual_that_is_not_finite_is_said_so(c172x):
    """Level c172x needs a throttle above 0.3: the solve meets only NaN there. Its reason names the NaN axes
    instead of reading a limit or a moving FCS out of them (before: 'a control at its limit ... leaves the vdot
    residual nan')."""
    model, ref = c172x
    assert ref.values["throttle"] > 0.3
    res = solve(_UndefinedBeyond(model), motions.level(50.0, 1000.0), NEUTRAL)
    assert not res.converged and res.category == NOT_CONVERGED
    assert "accelerations are not finite at the best point (udot nan, vdot nan" in res.reason, res.reason


def test_a_residual_that_moves_at_one_point_is_the_fcs_not_at_rest():
    """Short_S23 as it loads, level at its initialisation file's 77 m/s, 913 m: its throttle goes through a boost
    controller whose FCS integrator runs at every pass, even at zero time step, so the residual at one point is no
    function of the unknowns (measured: 1.5e-3 from one certified evaluation to the next). The reason says so, and
    names what moved: the throttle positions the boost controller sets (fcs/throttle-pos-norm), while c172x's (an
    FCS at rest) show nothing moving at the same kind of point."""
    with ForeignAircraft("Short_S23") as fa:
        model = ExactModel(fa, Condition(77.1667, 913.17))
        req = motions.level(77.1667, 913.17)
        res = solve(model, req, NEUTRAL)
        moving = dict(model.moving_states(req, start_vector(model, req, NEUTRAL), top=10))
    assert not res.converged and res.category == FCS_MOVING, res.reason
    assert res.reason.startswith("FCS not at rest")
    assert "what moved between two evaluations at the best point: fcs/" in res.reason, res.reason
    assert abs(moving["fcs/throttle-pos-norm"]) > 1e-6, moving
    with ForeignAircraft("c172x") as fa:
        model = ExactModel(fa, C172)
        req = motions.level(C172.speed_mps, C172.altitude_m)
        assert model.moving_states(req, start_vector(model, req, NEUTRAL)) == []


def test_a_closed_form_on_the_stops_starts_from_neutral_commands():
    """T38 in FGTrim's 30-degree turn at 158 m/s, 1000 m: the closed form's commands sit on their stops (its
    surfaces' positions are not mapped), and a solve started there saw no rudder column and extrapolated it to
    -1.7e7. Started from the neutral commands it converges, and FGTrim agrees inside its tolerance."""
    V, h = 157.946, 1000.0
    run = exact_trim("T38", Condition(V, h), Motion(V, h, bank_rad=math.radians(30.0), constraint="euler-roll"))
    assert run.closed is not None and abs(run.closed.values["rudder"]) == 1.0
    assert start_from(run.closed, run.requirement)["rudder"] == NEUTRAL["rudder"]
    assert run.converged and run.category == "converged", run.reason
    assert run.fgtrim.trim.converged and all(run.fgtrim_differences()["within_fgtrim_tolerance"].values())
