"""``ifd fleet --junit FILE``: per flown row its exact trim and, where FGTrim converged too, their agreement, read
back with junitparser and with the standard library's reader against the schema's required elements; the
judgement is the fleet table's (its category and its ``tol_*`` columns); information rows are properties; an
unwritable place is refused before the fleet runs; an interrupted run leaves the previous file whole."""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import pandas as pd
import pytest
from junitparser import Failure, JUnitXml, Skipped

from ifd.cli import fleet_run as fleet_cli
from ifd.fleet.columns import blank_row
from ifd.report import junit
from ifd.report.junit import FAILED, PASSED, SKIPPED
from junit_read import schema_read

G0 = 9.80665  # standard gravity: the exact solve's scale for the force residuals
TOL = 1e-9  # the exact solve's tolerance on every scaled residual (docs/fleet.md)
AGREE = {"alpha": "fg_minus_exact_alpha_deg", "theta": "fg_minus_exact_theta_deg", "throttle": "fg_minus_exact_throttle",
         "aileron_cmd": "fg_minus_exact_aileron_cmd", "elevator_cmd": "fg_minus_exact_elevator_cmd",
         "rudder_cmd": "fg_minus_exact_rudder_cmd"}


@pytest.mark.slow
@pytest.mark.jsbsim
def test_the_quick_fleet_as_junit_read_back_by_both_readers(tmp_path):
    out, f = tmp_path / "fleet", tmp_path / "fleet.xml"
    r = subprocess.run([sys.executable, "-m", "ifd", "fleet", "--out", str(out), "--aircraft", "c172x,SGS", "--quick",
                        "--workers", "0", "--junit", str(f)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    df = pd.read_csv(out / "fleet.csv", keep_default_na=False, na_values=[""])
    flown = df[df.status == "flown"]
    both = flown[flown.fgtrim_problem & flown.fgtrim_converged & flown.fgtrim_holds & flown.exact_converged]
    assert len(flown) == 3 and len(both) == 2  # level cruise and FGTrim's turn; the coordinated turn is not FGTrim's
    xml = JUnitXml.fromfile(str(f))
    assert (xml.tests, xml.failures, xml.errors, xml.skipped) == (len(flown) + len(both), 0, 0, 0)
    (suite,) = list(xml)
    assert {c.classname for c in suite} == {"ifd fleet.c172x"}  # SGS (no engine) is no test case
    read = schema_read(f)
    for row in flown.itertuples():
        out_, props, msg = read["cases"][f"c172x {row.condition} {row.constraint}: exact trim"]
        force = max(abs(getattr(row, f"exact_{c}dot_mps2")) for c in "uvw") / G0  # the table's residuals, in g
        assert out_ == PASSED and msg is None
        assert float(props["value"]) == pytest.approx(force, rel=1e-12) and float(props["tolerance"]) == TOL
        assert float(props["margin"]) == pytest.approx(force / TOL, rel=1e-12) and props["unit"] == "g"
    for row in both.itertuples():
        out_, props, _ = read["cases"][f"c172x {row.condition} {row.constraint}: agreement with FGTrim"]
        worst = max(abs(getattr(row, col)) / getattr(row, f"tol_{k}") for k, col in AGREE.items())
        assert out_ == PASSED and float(props["value"]) == pytest.approx(worst, rel=1e-12) and worst < 1.0
    summary = json.loads((out / "summary.json").read_text())
    agreement = next(t for t in summary["targets"] if t["name"] == "agreement")
    assert agreement["text"].startswith(f"{len(both)} of {len(both)} rows")  # the target counts the same rows
    p = read["properties"]
    assert p["info: SGS: not flown"] == "no engine" and p["fleet"] == summary["fleet"]
    assert p["target: agreement"] == f"agreement: met; {agreement['text']}"
    assert p["info: c172x turn-30 beta0: FGTrim"].startswith("not its problem: FGTrim has no coordinated turn")
    err = flown.set_index(["condition", "constraint"]).loc[("level-cruise", "beta0"), "err_alpha_deg"]
    mfe = p["info: c172x level-cruise beta0: model-form error"]
    assert float(mfe.split("alpha_deg ")[1].split(",")[0]) == pytest.approx(err, rel=1e-3)  # printed to 4 digits
    assert sorted(os.listdir(tmp_path)) == ["fleet", "fleet.xml"]


def _row(**kw) -> dict:
    """A flown row as ``fleet.csv`` reads back (empty cells NaN), with a converged exact trim by default."""
    r = blank_row() | {"aircraft": "demo", "status": "flown", "condition": "level-cruise", "constraint": "beta0",
                       "exact_available": True, "exact_converged": True, "exact_category": "converged",
                       "exact_reason": "all six residuals within 1e-09", "exact_udot_mps2": 2e-9 * G0,
                       "exact_vdot_mps2": -1e-10, "exact_wdot_mps2": -4e-9 * G0, "fgtrim_reason": math.nan,
                       "ifd_reason": math.nan, "reason": math.nan}
    return r | kw


def _both(**kw) -> dict:
    """A row where FGTrim converged too: every difference half its tolerance, unless ``kw`` says otherwise."""
    r = _row(fgtrim_problem=True, fgtrim_converged=True, fgtrim_holds=True, fgtrim_reason="trim successful")
    for k, col in AGREE.items():
        r[f"tol_{k}"], r[col] = 2e-4, -1e-4
    return r | kw


def _target(t):
    return f"{t['name']}: {t['met']}"


SUMMARY = {"fleet": "5 aircraft folders", "targets": [{"name": "agreement", "met": False, "text": "1 of 2 rows"}]}


def test_each_row_judged_as_the_fleet_judges_it(tmp_path):
    rows = [_both(),
            _both(aircraft="far", fg_minus_exact_theta_deg=6e-4),  # theta 3 tolerances away
            _row(aircraft="stuck", exact_converged=False, exact_category="failed",
                 exact_reason="not converged: udot residual 5e-02 > 1e-09", exact_udot_mps2=0.05 * G0,
                 fgtrim_problem=True, fgtrim_converged=False, fgtrim_reason="trim failed: no progress"),
            _row(aircraft="heavy", exact_converged=False, exact_category="no-trim",
                 exact_reason="a control at its limit: the throttle would need 3.2", exact_udot_mps2=math.nan),
            _row(aircraft="refuted", exact_converged=False, exact_category="failed", fgtrim_problem=True,
                 fgtrim_converged=True, fgtrim_holds=True,
                 exact_reason="a control at its limit: the throttle would need 1e8"),
            _both(aircraft="boost", fgtrim_holds=False, fgtrim_in_exact_ratio=16.1, fg_minus_exact_throttle=0.5),
            blank_row() | {"aircraft": "glider", "status": "not flown", "reason": "no engine"}]
    f = tmp_path / "fleet.xml"
    junit.write_junit(f, [junit.fleet_suite(rows, SUMMARY, _target, "ifd fleet --out x")])
    read = schema_read(f)
    cases = {k: v[0] for k, v in read["cases"].items()}
    assert cases == {"demo level-cruise beta0: exact trim": PASSED,
                     "demo level-cruise beta0: agreement with FGTrim": PASSED,
                     "far level-cruise beta0: exact trim": PASSED,
                     "far level-cruise beta0: agreement with FGTrim": FAILED,
                     "stuck level-cruise beta0: exact trim": FAILED,
                     "heavy level-cruise beta0: exact trim": SKIPPED,
                     "refuted level-cruise beta0: exact trim": FAILED,
                     "boost level-cruise beta0: exact trim": PASSED}  # FGTrim's answer does not hold: no agreement
    _, props, _ = read["cases"]["demo level-cruise beta0: exact trim"]
    assert float(props["value"]) == pytest.approx(4e-9, rel=1e-12)  # the largest force residual, in g
    assert float(props["margin"]) == pytest.approx(4.0, rel=1e-12) and props["command"] == "ifd fleet --out x"
    _, props, msg = read["cases"]["far level-cruise beta0: agreement with FGTrim"]
    assert float(props["value"]) == pytest.approx(3.0, rel=1e-12) and float(props["tolerance"]) == 1.0
    assert "theta 3" in msg and "alpha 0.5" in msg
    assert read["cases"]["stuck level-cruise beta0: exact trim"][2].endswith("udot residual 5e-02 > 1e-09")
    assert "FGTrim trims this problem" in read["cases"]["refuted level-cruise beta0: exact trim"][2]
    p = read["properties"]
    assert p["info: glider: not flown"] == "no engine" and p["target: agreement"] == "agreement: False"
    assert p["info: stuck level-cruise beta0: FGTrim"] == "failed: trim failed: no progress"
    assert "16.1 times its own tolerance there; not compared" in p["info: boost level-cruise beta0: FGTrim"]
    xml = JUnitXml.fromfile(str(f))
    by = {c.name: c for c in list(xml)[0]}
    assert isinstance(by["heavy level-cruise beta0: exact trim"].result[0], Skipped)
    assert "throttle would need 3.2" in by["heavy level-cruise beta0: exact trim"].result[0].message
    assert isinstance(by["stuck level-cruise beta0: exact trim"].result[0], Failure)
    assert (xml.tests, xml.failures, xml.skipped) == (8, 3, 1)


@pytest.mark.parametrize("where", ["nofolder/x.xml", "adir", "", "out/fleet.xml", "out"])
def test_junit_into_an_unwritable_place_is_refused_before_the_fleet_runs(tmp_path, ifd_cli, monkeypatch, where):
    (tmp_path / "adir").mkdir()
    (tmp_path / "out").mkdir()
    monkeypatch.setattr(fleet_cli, "run_fleet", lambda *a, **k: pytest.fail("the fleet ran before --junit"))
    monkeypatch.setattr(fleet_cli, "make_engine", lambda *a, **k: pytest.fail("an engine before --junit"))
    before = sorted(os.listdir(tmp_path))
    r = ifd_cli("fleet", "--out", tmp_path / "out", "--aircraft", "c172x", "--quick", "--workers", "0",
                "--junit", tmp_path / where if where else "")
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert r.stderr.count("\n") == 1 and "--junit" in r.stderr and "Traceback" not in r.stderr
    assert r.stdout == "" and sorted(os.listdir(tmp_path)) == before and os.listdir(tmp_path / "out") == []


def test_an_interrupted_fleet_leaves_the_previous_file_whole(tmp_path, ifd_cli, monkeypatch):
    f = tmp_path / "fleet.xml"
    junit.write_junit(f, [junit.fleet_suite([_both()], SUMMARY, _target)])
    previous = f.read_bytes()

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(fleet_cli, "run_fleet", interrupted)  # Ctrl-C while the pairs fly
    r = ifd_cli("fleet", "--out", tmp_path / "out", "--aircraft", "c172x", "--quick", "--workers", "0", "--junit", f)
    assert r.returncode == 130 and f.read_bytes() == previous


def test_junit_named_as_the_out_folder_is_refused_before_the_fleet_runs(tmp_path, ifd_cli, monkeypatch):
    monkeypatch.setattr(fleet_cli, "run_fleet", lambda *a, **k: pytest.fail("the fleet ran before --junit"))
    r = ifd_cli("fleet", "--out", tmp_path / "new", "--aircraft", "c172x", "--quick", "--workers", "0",
                "--junit", tmp_path / "new")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "the --out folder" in r.stderr
    assert os.listdir(tmp_path) == []
