"""One stock aircraft per kind of FGTrim failure: FGTrim fails there, the exact trim converges or gives its reason.
Started without the closed form (``with_seed=False``: the neutral start) to keep the file short; the closed-form
start is exercised in tests/jsbsim/test_exact_solver.py."""
import math

import pytest

from ifd.jsbsim.exact.engines import EngineError
from ifd.jsbsim.exact.solver import FCS_MOVING, NOT_CONVERGED, THROTTLE_AT_1, TOL
from ifd.jsbsim.exact.exact_trim import Motion, exact_trim
from ifd.jsbsim.stock.probe import Condition

pytestmark = pytest.mark.jsbsim


def _run(name, V, h, gear_down=None, **motion):
    return exact_trim(name, Condition(V, h, gear_down=gear_down), Motion(V, h, **motion), with_seed=False)


@pytest.mark.parametrize("name, V, h", [("c310", 60.0, 1000.0), ("pa28", 50.0, 1000.0)])
def test_level_through_the_constant_speed_governor(name, V, h):
    """FGTrim's 0.5 s engine march makes the governor bang between its stops ("udot doesn't appear to be
    trimmable"); the exact trim solves the governor's fixed point: every propeller at its lever's RPM."""
    run = _run(name, V, h)
    assert run.fgtrim is not None and not run.fgtrim.trim.converged
    assert "trimmable" in run.fgtrim.trim.reason
    assert run.converged and run.exact.max_residual <= TOL, run.reason
    eng = run.exact.evaluation.engines
    assert eng["governor_rpm_req"] and all(
        rpm == pytest.approx(req, rel=1e-9) for rpm, req in zip(eng["propeller_rpm"], eng["governor_rpm_req"]))


def test_a_glider_trims_its_glide():
    """No engine: FGTrim's level trim has no throttle for its udot axis; the exact trim solves the glide angle
    in the throttle's place (and FGTrim, given that angle, agrees)."""
    level = exact_trim("SGS", Condition(25.0, 1000.0), Motion(25.0, 1000.0), with_seed=False, with_fgtrim=False)
    assert level.converged, level.reason
    v = level.requirement.v_W
    gamma = math.degrees(math.atan2(v[2], math.hypot(v[0], v[1])))
    assert -10.0 < gamma < -0.5 and level.exact.values["throttle"] == 0.0
    assert "glide" in level.requirement.label


def test_engines_that_do_not_run_are_a_reason():
    """L410's turboprops do not run after propulsion/set-running: no steady state to trim at, said so."""
    with pytest.raises(EngineError, match="does not run"):
        _run("L410", 80.0, 3000.0)


def test_an_airliner_with_its_gear_down_needs_more_than_full_throttle():
    """A320 as it loads (gear down) in a 30-degree turn at 200 m/s, 9000 m: FGTrim fails; the exact trim says the
    trim would need more than full throttle. Gear up, both converge on the same problem and agree."""
    down = _run("A320", 200.0, 9000.0, bank_rad=math.radians(30.0), constraint="euler-roll")
    assert not down.fgtrim.trim.converged and not down.converged
    assert down.reason.startswith("a control at its limit: the throttle would need")
    assert down.category == THROTTLE_AT_1
    up = _run("A320", 200.0, 9000.0, gear_down=False, bank_rad=math.radians(30.0), constraint="euler-roll")
    assert up.converged and up.fgtrim.trim.converged, up.reason
    assert all(up.fgtrim_differences()["within_fgtrim_tolerance"].values())


def test_a_fly_by_wire_turn_whose_fcs_is_not_at_rest():
    """f16 in FGTrim's 30-degree turn: the six residuals converge, but flown from there with the stick held its
    FCS moves the rudder by degrees in a second: a reason, not a number. Level, the same FCS is at rest."""
    turn = _run("f16", 180.0, 4572.0, bank_rad=math.radians(30.0), constraint="euler-roll")
    assert turn.exact.converged and turn.exact.max_residual <= TOL
    assert not turn.converged and turn.reason.startswith("FCS not at rest") and turn.category == FCS_MOVING
    assert max(turn.fcs_moved_deg) > 1.0
    level = _run("f16", 180.0, 4572.0)
    assert level.converged and max(level.fcs_moved_deg) < 0.01


def test_an_fcs_that_moves_at_zero_time_step_is_marched_to_rest():
    """Short_S23 level at 77 m/s, 913 m: its boost controller's integrator moves at every pass, so the plain solves
    end "FCS not at rest"; with the FCS marched to rest at every evaluation (ifd.jsbsim.exact.fcs_march) the trim
    converges, flown 1 s from it with the stick held nothing moves, and FGTrim's answer (which converged on the
    boost's state as FGTrim's passes left it) put into the same model with the boost at rest leaves more than its
    own tolerance (measured: udot 16 times): it is no trim of the same problem, and the verdict says so."""
    V, h = 77.1667, 913.17
    run = exact_trim("Short_S23", Condition(V, h), Motion(V, h))
    assert run.converged and run.exact.max_residual <= TOL, run.reason
    assert "with the FCS marched to rest at every evaluation" in run.reason and not run.rest_reason
    assert run.fgtrim.trim.converged and run.fgtrim_holds is False
    assert float((abs(run.fgtrim_in_exact.residual) / run.fgtrim.tolerance).max()) > 2.0
    assert "but its answer is no trim with the engines settled and the FCS at rest" in run.verdict()


@pytest.mark.parametrize("V", [75.0, 87.72])
def test_beyond_full_power_is_never_read_off_a_windmilling_or_stopped_engine(V):
    """c310 level at 1000 m with its gear down (as it loads) needs more than full power at 75 and 87.7 m/s. The
    search may lead its piston engines to a stopped propeller or to windmilling on the fine-pitch stop, where more
    throttle gives less thrust. The answer is the throttle's upper stop, or 'not converged' with the engines' state
    said; never a limit read off such an engine (before: 'the throttle would need -0.68 (its stop 0)' at 87.7 m/s,
    'the throttle at its stop 0' with both engines stopped at 75 m/s)."""
    run = exact_trim("c310", Condition(V, 1000.0), Motion(V, 1000.0), with_fgtrim=False)
    assert not run.converged
    assert run.exact.category in (THROTTLE_AT_1, NOT_CONVERGED), run.reason
    if run.exact.category == NOT_CONVERGED:
        assert "windmilling on its fine-pitch stop" in run.reason or "0 rpm at the best point" in run.reason
    else:
        assert "its stop 1" in run.reason and "its stop 0" not in run.reason
