"""The fleet's discovery, cruise conditions and targets: hand-made folders and hand-derived values."""
from __future__ import annotations

import math
import shutil

import numpy as np
import pandas as pd
import pytest

from ifd.fleet.columns import COLUMNS, blank_row
from ifd.fleet.conditions import CONDITIONS, pair_specs, second_altitude
from ifd.fleet.discover import AircraftSurvey, aircraft_folders, aircraft_root, gear_retractable, survey
from ifd.fleet.speed_search import CARSON, SpeedSearch, SpeedStep, ladder, speed_of_sound
from ifd.fleet.run_fleet import comparable_only, refuted_by_fgtrim
from ifd.fleet.targets import targets


@pytest.mark.jsbsim
def test_every_unusable_folder_is_listed_with_its_reason(tmp_path):
    root = tmp_path / "aircraft"
    (root / "broken").mkdir(parents=True)
    (root / "broken" / "broken.xml").write_text("<fdm_config name='broken'><metrics>")  # cut off: not XML
    (root / "empty").mkdir()
    (root / "template.xml").write_text("<fdm_config/>")  # a file beside the folders is no aircraft
    shutil.copytree(aircraft_root() / "SGS", root / "SGS")
    assert [p.name for p in aircraft_folders(root)] == ["SGS", "broken", "empty"]
    got = {p.name: survey(p) for p in aircraft_folders(root)}
    assert not any(s.usable for s in got.values())
    assert got["empty"].reason == "no empty/empty.xml in the folder: not a JSBSim aircraft"
    assert got["broken"].reason.startswith("JSBSim cannot load it:") and "\n" not in got["broken"].reason
    assert str(root / "broken") in got["broken"].reason  # the user's folder, not a temporary copy
    assert got["SGS"].reason == "no engine" and got["SGS"].n_engines == 0


@pytest.mark.jsbsim
def test_a_usable_aircraft_has_a_cruise_condition_from_its_own_file():
    s = survey(aircraft_root() / "c172x")
    assert s.usable and s.reason == "" and s.n_engines == 1 and not s.gear_retractable
    # elevator_doublet_init.xml: vt 96 kt at 2000 ft (JSBSim converts; the altitude is its own ic/h-sl-ft)
    assert s.speed_source == "initialisation file elevator_doublet_init.xml"
    assert s.cruise_speed_mps == pytest.approx(96 * 1852 / 3600, rel=1e-9)
    assert s.cruise_altitude_m == pytest.approx(2000 * 0.3048, abs=0.01)


def test_gear_is_retractable_only_when_a_contact_says_so(tmp_path):
    for name, flag, want in (("fixed", "0", False), ("retract", "1", True)):
        (tmp_path / name).mkdir()
        (tmp_path / name / f"{name}.xml").write_text(
            f"<fdm_config><ground_reactions><contact type='BOGEY' name='NOSE'><retractable>{flag}</retractable>"
            "</contact></ground_reactions></fdm_config>")
        assert gear_retractable(tmp_path / name, name) is want
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "bad.xml").write_text("<fdm_config>")
    assert gear_retractable(tmp_path / "bad", "bad") is False


def test_the_speed_of_sound_and_the_ladder():
    assert speed_of_sound(0.0) == pytest.approx(340.294)
    # 11 km: 216.65 K, a = 340.294 sqrt(216.65 / 288.15)
    assert speed_of_sound(11000.0) == pytest.approx(340.294 * math.sqrt(216.65 / 288.15))
    assert speed_of_sound(15000.0) == speed_of_sound(11000.0)
    v = ladder(1000.0)
    assert v[0] == pytest.approx(15.0) and v[-1] == pytest.approx(0.85 * speed_of_sound(1000.0))
    assert np.all(np.diff(np.log(v)) == pytest.approx(np.log(v[1] / v[0])))


def test_carsons_speed_of_a_parabolic_drag():
    # D = a V^2 + b / V^2 has its least at V_md = (b / a)^(1/4); a parabola in log V through three ladder points
    # near it finds it to within the ladder's curvature error
    a, b = 0.5, 0.5 * 60.0 ** 4
    steps = tuple(SpeedStep(float(V), 2.0, a * V * V + b / (V * V), 1e9) for V in ladder(1000.0))
    s = SpeedSearch(1000.0, steps)
    assert s.least_drag_mps() == pytest.approx(60.0, rel=0.02)
    speed, how = s.cruise()
    assert speed == pytest.approx(CARSON * s.least_drag_mps()) and "Carson's speed" in how
    short = SpeedSearch(1000.0, tuple(SpeedStep(x.speed_mps, 2.0, x.drag_N, 1e-3) for x in steps))
    assert "needs more than 0.75" in short.cruise()[1]
    none = SpeedSearch(1000.0, tuple(SpeedStep(x.speed_mps, math.nan, math.nan, 1e9) for x in steps))
    assert math.isnan(none.cruise()[0]) and "lift never carries the weight" in none.cruise()[1]


def test_the_conditions_of_an_aircraft():
    s = AircraftSurvey("x", "/x", True, "", 1, True, 100.0, 4000.0, "initialisation file a.xml")
    specs = {p.condition: p for p in pair_specs(s)}
    assert list(specs) == list(CONDITIONS)
    assert (specs["level-slow-h2"].speed_mps, specs["level-slow-h2"].altitude_m) == (75.0, 2000.0)
    assert specs["climb-3"].climb_deg == 3.0 and specs["turn-30"].bank_deg == 30.0
    assert all(p.gear_down is False for p in specs.values())
    assert second_altitude(1000.0) == 2500.0 and second_altitude(3000.0) == 1500.0


def _rows(**cols) -> pd.DataFrame:
    n = len(next(iter(cols.values())))
    rows = [blank_row() | {"status": "flown", "fgtrim_problem": True, "exact_available": True}
            | {k: v[i] for k, v in cols.items()} for i in range(n)]
    return pd.DataFrame(rows, columns=list(COLUMNS))


def test_targets_are_computed_from_the_table():
    df = _rows(fgtrim_converged=[True, True, False, False, False], fgtrim_holds=[True, True, False, False, False],
               exact_converged=[True, True, True, False, False],
               exact_category=["converged", "converged", "converged", "no-trim", "failed"],
               fgtrim_passes=[500, 400, 0, 0, 0], exact_passes=[100, 60, 90, 0, 0],
               fgtrim_s=[0.3, 0.6, 0, 0, 0], exact_s=[0.1, 0.3, 0, 0, 0],
               **{f"tol_{k}": [0.01] * 5 for k in ("alpha", "theta", "throttle", "aileron_cmd", "elevator_cmd",
                                                   "rudder_cmd")},
               **{f"fg_minus_exact_{k}_deg": [0.001, -0.02, 0, 0, 0] for k in ("alpha", "theta")},
               **{f"fg_minus_exact_{k}_cmd": [0.0, 0.0, 0, 0, 0] for k in ("aileron", "elevator", "rudder")},
               fg_minus_exact_throttle=[0.0, 0.0, 0, 0, 0])
    t = {x.name: x for x in targets(df)}
    assert t["convergence where FGTrim converges"].met is True
    # FGTrim fails on 3: exact converges on 1, shows no trim on 1, fails otherwise on 1: 1/2 >= 1/2
    assert t["convergence where FGTrim fails"].met is True and "1/2 = 0.5" in t["convergence where FGTrim fails"].text
    assert t["agreement"].met is False and "1 of 2 rows" in t["agreement"].text
    # medians: passes 80 against 450 (0.178 <= 0.2), wall 0.2 against 0.45 s (0.444 > 1/3)
    assert t["cost: model passes"].met is True and "ratio 0.178" in t["cost: model passes"].text
    assert t["cost: wall time"].met is False and "ratio 0.444" in t["cost: wall time"].text
    no_exact = df.assign(exact_available=False)
    assert [x.met for x in targets(no_exact)] == [None]


def test_an_fgtrim_answer_that_does_not_hold_is_not_compared():
    """FGTrim converged on three rows; on the third its answer, put into the exact model (engines settled, the FCS
    at rest), leaves 16 times its tolerance: that row is left out of the convergence target's count, of the
    agreement and of the cost (the exact solve's different answer there is not a disagreement), and the text says
    so with the aircraft's name."""
    df = _rows(aircraft=["a", "b", "boost"], fgtrim_converged=[True, True, True], fgtrim_holds=[True, True, False],
               fgtrim_in_exact_ratio=[0.1, 0.2, 16.1], exact_converged=[True, True, True],
               exact_category=["converged"] * 3, fgtrim_passes=[500, 400, 1800], exact_passes=[100, 60, 5000],
               fgtrim_s=[0.3, 0.6, 0.08], exact_s=[0.1, 0.3, 0.3],
               **{f"tol_{k}": [0.01] * 3 for k in ("alpha", "theta", "throttle", "aileron_cmd", "elevator_cmd",
                                                   "rudder_cmd")},
               **{f"fg_minus_exact_{k}_deg": [0.001, 0.002, 0.0] for k in ("alpha", "theta")},
               **{f"fg_minus_exact_{k}_cmd": [0.0, 0.0, 0.0] for k in ("aileron", "elevator", "rudder")},
               fg_minus_exact_throttle=[0.0, 0.0, 0.5])  # 50 tolerances: compared, it would fail the agreement
    t = {x.name: x for x in targets(df)}
    conv = t["convergence where FGTrim converges"]
    assert conv.met is True and "FGTrim converges on 3 rows, 2 of them" in conv.text
    assert "1 (boost) leave up to 16.1 times" in conv.text and "converges on 2 of the 2 " in conv.text
    assert t["agreement"].met is True and "2 of 2 rows" in t["agreement"].text
    assert "exact 80, FGTrim 450" in t["cost: model passes"].text  # the boost row's 5000 passes are not in it
    assert refuted_by_fgtrim(df.assign(exact_category="no-trim")).exact_category.tolist() == \
        ["failed", "failed", "no-trim"]


def test_no_difference_is_kept_against_an_exact_solve_that_did_not_converge():
    df = pd.DataFrame([blank_row() | {"exact_converged": c, "err_alpha_deg": 1.0, "fg_minus_exact_throttle": 2.0,
                                      "exact_alpha_deg": 3.0} for c in (True, False)], columns=list(COLUMNS))
    d = comparable_only(df)
    assert d.err_alpha_deg.tolist()[0] == 1.0 and math.isnan(d.err_alpha_deg.tolist()[1])
    assert d.fg_minus_exact_throttle.tolist()[0] == 2.0 and math.isnan(d.fg_minus_exact_throttle.tolist()[1])
    assert d.exact_alpha_deg.tolist() == [3.0, 3.0]  # the exact solve's own numbers stay


def test_fgtrims_trim_refutes_an_exact_no_trim():
    df = pd.DataFrame([blank_row() | {"fgtrim_problem": p, "fgtrim_converged": c, "fgtrim_holds": c,
                                      "exact_category": "no-trim"}
                       for p, c in ((True, True), (True, False), (False, False))], columns=list(COLUMNS))
    assert refuted_by_fgtrim(df).exact_category.tolist() == ["failed", "no-trim", "no-trim"]
