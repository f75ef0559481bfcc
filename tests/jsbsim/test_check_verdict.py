"""``ifd check``'s last line names both verdicts (the checks' and the flight condition's), ``--require-feasible``
turns an infeasible condition into exit 1, and a check computed at an infeasible condition says so in its row."""
from __future__ import annotations

import json
import math

import pytest

from ifd.jsbsim.checks.verdict import BEYOND, _turn_trim, beyond, condition
from ifd.jsbsim.results import Condition, Judgement, PlanetDesc, SignCheck, SuiteResult, TurnTrimRow, Verdict

pytestmark = pytest.mark.jsbsim
SHORT = ("--points", "2", "--revolutions", "0")


def test_the_verdict_line_names_the_checks_and_the_flight_condition():
    v = Verdict((Judgement("residual force", 1e-14, 1e-9, "m g", True),))
    assert v.line(Condition(True)) == "verdict: PASS (1 checks within tolerance); flight condition: feasible"
    bad = Condition(False, ("alpha_beyond_validity",), 17.61)
    assert v.line(bad).endswith("; flight condition: NOT feasible (alpha_beyond_validity, alpha 17.61 deg)")
    assert "NOT KNOWN" in v.line(Condition(None, why_unknown="x"))


def test_a_judgement_has_a_margin_unless_it_is_a_count():
    assert math.isclose(Judgement("a", -3e-10, 1e-9, "", True).margin, 0.3, rel_tol=1e-12)
    assert Judgement("count", 0.0, 0.0, "failed", True).margin is None
    assert Judgement("flag", None, None, "", True).margin is None


def test_beyond_validity_is_said_only_where_the_condition_is_infeasible():
    assert beyond("36 phases", Condition(True)) == "36 phases"
    text = beyond("36 phases", Condition(False, ("alpha_beyond_validity",), 15.75))
    assert text.startswith("36 phases; " + BEYOND) and "alpha 15.75 deg" in text


def test_a_failed_fgtrim_is_judged_by_the_ifds_turn():
    """Hand-set grid points where FGTrim failed: where the IFD finds the turn infeasible (it agrees), or where the
    IFD's turn holds in JSBSim (a steady turn exists: FGTrim's own failure), the count stays 0 and the detail says
    why; where neither, the point counts (1e-6 m g is beyond the 1e-9 tolerance). The IFD's turn at a failed point
    joins the like-for-like 'IFD turn in JSBSim' check, so a residual there fails that check too."""
    tol = {"jsbsim_force_residual_rel": 1e-9, "jsbsim_moment_residual_rel": 1e-9}
    fail = "JSBSim turn trim failed at V = 80.0 m/s, phi = 30.0 deg (Sorry, wdot doesn't appear to be trimmable)"

    def row(**kw):
        return TurnTrimRow(80.0, 30.0, trim_failure=fail, **kw)

    infeasible = row(ifd_infeasible="thrust_above_max")
    holds = row(ifd_infeasible="", ifd_turn_residual_force_rel=1.3e-13, ifd_turn_residual_moment_rel=5.8e-17)
    neither = row(ifd_infeasible="", ifd_turn_residual_force_rel=1e-6, ifd_turn_residual_moment_rel=1e-17)
    for rows, count in (((infeasible,), 0), ((holds,), 0), ((neither,), 1), ((infeasible, holds, neither), 1)):
        out = {j.name: j for j in _turn_trim(rows, tol, earth=False)}
        converged = out["turn trim converged"]
        assert converged.value == count and converged.ok == (count == 0), converged
    detail = {j.name: j for j in _turn_trim((infeasible, holds), tol, earth=False)}["turn trim converged"].detail
    assert "infeasible too (thrust_above_max)" in detail and "a steady turn exists, FGTrim did not find it" in detail
    in_jsbsim = {j.name: j for j in _turn_trim((holds, neither), tol, earth=False)}["IFD turn in JSBSim"]
    assert not in_jsbsim.ok and in_jsbsim.value == 1e-6


def test_an_unsolved_circle_is_a_condition_not_known():
    suite = SuiteResult(jsbsim_version="x", aircraft="a", planet=PlanetDesc(1e9, 9.8), anchor_height_m=0.0, trim=None,
                        flight=None, flight_python=None, turn_trim=None, signs=(SignCheck("s", 1.0, 1.0, True),),
                        wall_s=0.0, errors={"trim_residuals": "NoIFDSolution: none"})
    c = condition(suite)
    assert c.feasible is None and "NoIFDSolution" in c.text()


def test_cli_check_at_the_stalled_default_circle(ifd_cli):
    """The default circle (alpha 17.6 deg, beyond the 12-deg validity): the checks pass, the last line says NOT
    feasible, each JSBSim residual row says it is a consistency check, and --require-feasible exits 1."""
    out = ifd_cli("check", *SHORT)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.strip().splitlines()
    assert lines[-1].startswith("verdict: PASS (") and "flight condition: NOT feasible (alpha_beyond_validity" in lines[-1]
    residual = next(line for line in lines if "residual force:" in line)
    assert BEYOND in residual and "margin" in residual
    banked = next(line for line in lines if "[info] turn trim banked" in line)
    assert "beta" in banked and "not judged" in banked
    strict = ifd_cli("check", *SHORT, "--require-feasible")
    assert strict.returncode == 1 and strict.stdout.strip().splitlines()[-1] == lines[-1]


def test_cli_check_require_feasible_passes_a_feasible_circle(ifd_cli):
    out = ifd_cli("check", *SHORT, "--speed", "18", "--require-feasible", "--json", "--no-series")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert d["verdict"]["flight_condition"]["feasible"] is True and d["verdict"]["ok"] is True
    assert out.stderr.strip().splitlines()[-1].endswith("flight condition: feasible")
    assert all(BEYOND not in j["detail"] for j in d["verdict"]["judgements"])
