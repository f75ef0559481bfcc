"""ifd report: case files, the atomic writer, sections from producers (and without them), the outputs."""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from ifd.report import case as case_mod
from ifd.report import sections as sec_mod
from ifd.report.build import write_report
from ifd.report.case import CaseError, default_case, load_case, parse_case
from ifd.report.writer import atomic_dir
from ifd.resources import cases_dir

REPO = Path(__file__).resolve().parents[1]

#: The default case without the slow producers (JSBSim, the seed reproduction): the framework under test.
FAST = """
[checks]
jsbsim = false
paper = false
existence = false
"""


@pytest.fixture(scope="module")
def fast_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "latest"
    msgs = []
    summary = write_report(parse_case(FAST, "fast"), out, msgs.append)
    return out, summary, msgs


# ----- case files --------------------------------------------------------------------------------

def test_default_case_is_the_seed_setup():
    c = default_case()
    assert c.aircraft == "paper-2kg"
    assert c.tether_length_m == 20.0 and c.geometry == {"radius_m": 18.544} and c.speed_ms == 11.7
    # 10-16 N in 1.5 N steps, computed from the start/stop/step of the embedded TOML
    assert c.tensions_N == pytest.approx((10.0, 11.5, 13.0, 14.5, 16.0), abs=1e-12)
    assert c.include_zero_bank
    assert math.isclose(c.colatitude_rad, math.asin(18.544 / 20.0))


def test_shipped_example_cases_load():
    files = sorted(cases_dir().glob("*.toml"))
    assert len(files) >= 2
    for f in files:
        c = load_case(f)
        assert c.tensions_N and c.aircraft


def test_case_geometry_key_replaces_the_default():
    c = parse_case("[geometry]\ncolatitude_deg = 60.0\n")
    assert c.geometry == {"colatitude_deg": 60.0}
    assert c.geometry_kwargs() == {"colatitude": pytest.approx(math.radians(60.0))}


@pytest.mark.parametrize("text, words", [
    ("[geometry]\nradiuss_m = 3.0\n", "unknown key 'radiuss_m'"),
    ("[nonsense]\n", "unknown section"),
    ("[geometry]\nradius_m = 30.0\n", "radius_m = 30.0"),
    ("[flight]\nspeed_ms = -1.0\n", "speed_ms"),
    ("[sweep]\ntension_N = { start = 16.0, stop = 10.0, step = 1.5 }\n", "stop >= start"),
    ("[flight]\nspeed_ms = 'fast'\n", "wrong type"),
    ("not toml [", "not valid TOML"),
])
def test_bad_case_is_refused_with_a_reason(text, words):
    with pytest.raises(CaseError, match=words.replace("(", r"\(").replace(")", r"\)")):
        parse_case(text, "bad.toml")


def test_missing_case_file(tmp_path):
    with pytest.raises(CaseError, match="does not exist"):
        load_case(tmp_path / "nope.toml")


# ----- atomic writer -----------------------------------------------------------------------------

def test_atomic_dir_replaces_on_success_and_keeps_old_on_failure(tmp_path):
    out = tmp_path / "rep"
    with atomic_dir(out) as t:
        (t / "a.txt").write_text("first")
    assert (out / "a.txt").read_text() == "first"
    with pytest.raises(RuntimeError):
        with atomic_dir(out) as t:
            (t / "a.txt").write_text("second")
            raise RuntimeError("boom")
    assert (out / "a.txt").read_text() == "first"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]  # no temporary folder left behind


def _only(monkeypatch, *ids):
    """Run only these sections (framework tests do not need the slow ones)."""
    monkeypatch.setattr(sec_mod, "SECTIONS", [s for s in sec_mod.SECTIONS if s[0] in ids])


def test_failed_report_leaves_previous_report_untouched(tmp_path, monkeypatch):
    _only(monkeypatch, "inputs", "frd")
    out = tmp_path / "latest"
    write_report(parse_case(FAST), out)
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    from ifd.report import build

    def broken(*a, **k):
        raise RuntimeError("renderer exploded")

    monkeypatch.setattr(build, "render_html", broken)
    with pytest.raises(RuntimeError, match="renderer exploded"):
        write_report(parse_case(FAST), out)
    after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert after == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["latest"]


def test_cli_bad_case_exits_2_with_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[geometry]\nradius_m = 99.0\n")
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "ifd", "report", "--case", str(bad), "--out", str(out)],
                       capture_output=True, text=True, cwd=REPO)
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "radius_m = 99.0" in r.stderr
    assert "Traceback" not in r.stderr
    assert not out.exists()


# ----- the report --------------------------------------------------------------------------------

def test_report_files_exist(fast_report):
    out, summary, _ = fast_report
    for name in ("index.html", "report.md", "summary.json"):
        assert (out / name).is_file() and (out / name).stat().st_size > 1000
    for sec in summary["sections"].values():
        for t in sec["tables"]:
            assert (out / "data" / f"{t}.csv").is_file(), t
        for f in sec["figures"]:
            assert (out / "figures" / f"{f}.png").stat().st_size > 1000
            assert (out / "figures" / f"{f}.svg").read_text().lstrip().startswith("<?xml")


def test_summary_has_schema_inputs_versions_commit(fast_report):
    out, summary, _ = fast_report
    s = json.loads((out / "summary.json").read_text())
    assert s["schema_version"] == 1
    assert s["inputs"]["case"]["geometry"]["radius_m"] == 18.544
    assert s["versions"]["numpy"] and "jsbsim" in s["versions"]
    assert "git_commit" in s
    assert s["verdict"] == summary["verdict"]


def test_switched_off_sections_count_as_not_run(fast_report):
    _, s, _ = fast_report
    assert s["sections"]["jsbsim_residuals"]["status"] == "not_available"
    assert s["checks"]["jsbsim_residuals.jsbsim_force_residual"]["status"] == "not_run"
    assert s["verdict"]["not_run"] >= 3
    assert s["verdict"]["overall"] in ("INCOMPLETE", "FAIL")  # never PASS with checks not run


def test_ifd_section_highlights_the_zero_bank_tension(fast_report):
    out, s, _ = fast_report
    res = s["sections"]["ifd"]["results"]
    zb = res["zero_bank_tension_N"]
    assert res["highlight_N"] == zb and zb in res["tensions_N"]
    # the sweep is the case's 10..16 N plus the zero-bank point, in order
    assert res["tensions_N"] == sorted(res["tensions_N"]) and len(res["tensions_N"]) == 6
    assert s["checks"]["ifd.zero_bank_mu"]["status"] == "pass"
    assert s["checks"]["ifd.inverse_forward"]["status"] == "pass"
    html = (out / "index.html").read_text()
    assert '<tr class="hl">' in html


def test_html_is_offline_and_links_resolve(fast_report):
    import re

    out, _, _ = fast_report
    html = (out / "index.html").read_text()
    assert "http://" not in html and "https://" not in html and "<script" not in html
    for ref in re.findall(r'(?:src|href)="([^"#]+)"', html):
        assert (out / ref).is_file(), ref


def test_markdown_has_the_same_sections(fast_report):
    out, s, _ = fast_report
    md = (out / "report.md").read_text()
    for sec in s["sections"].values():
        assert sec["title"] in md
    assert s["verdict"]["overall"] in md


def test_progress_is_reported(fast_report):
    _, _, msgs = fast_report
    assert any("IFD sweep" in m for m in msgs)


def test_missing_producer_is_not_available_and_not_run(tmp_path, monkeypatch):
    real = sec_mod.need

    def fake_need(modname, *attrs):
        if modname == "ifd.parallel":
            raise sec_mod.Unavailable("module ifd.parallel is not in this checkout yet")
        return real(modname, *attrs)

    monkeypatch.setattr(sec_mod, "need", fake_need)
    _only(monkeypatch, "inputs", "ifd", "frd")
    s = write_report(parse_case(FAST), tmp_path / "r")
    ifd = s["sections"]["ifd"]
    assert ifd["status"] == "not_available" and "ifd.parallel" in ifd["reason"]
    assert s["checks"]["ifd.zero_bank_mu"]["status"] == "not_run"
    assert s["verdict"]["overall"] == "INCOMPLETE"
    assert "Not available: module ifd.parallel" in (tmp_path / "r" / "index.html").read_text()


def test_producer_exception_fails_its_checks(tmp_path, monkeypatch):
    def boom(ctx):
        raise ZeroDivisionError("bad producer")

    monkeypatch.setattr(sec_mod, "SECTIONS", [(i, t, boom if i == "frd" else f, d)
                                              for i, t, f, d in sec_mod.SECTIONS if i in ("inputs", "frd")])
    s = write_report(parse_case(FAST), tmp_path / "r")
    assert s["sections"]["frd"]["status"] == "error"
    assert s["checks"]["frd.frd_moment_signs"]["status"] == "fail"
    assert s["verdict"]["overall"] == "FAIL"


def test_cli_report_writes_and_strict_exit(tmp_path):
    case = tmp_path / "fast.toml"
    case.write_text(FAST.replace("[checks]", "[checks]\nconventions = false"))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "ifd", "report", "--case", str(case), "--out", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO)
    assert r.returncode == 0, r.stderr
    assert "verdict: INCOMPLETE" in r.stdout and "not run" in r.stdout
    assert "ifd report:" in r.stderr  # progress on stderr
    assert (out / "index.html").is_file()
    # --strict: a report with checks not run is not a pass
    r = subprocess.run(cmd + ["--strict", "--quiet"], capture_output=True, text=True, cwd=REPO)
    assert r.returncode == 1 and r.stderr == ""


def test_cli_out_is_a_file_exits_2(tmp_path):
    f = tmp_path / "file.txt"
    f.write_text("keep me")
    r = subprocess.run([sys.executable, "-m", "ifd", "report", "--quiet", "--out", str(f)], capture_output=True,
                       text=True, cwd=REPO)
    assert r.returncode == 2 and "is not a folder" in r.stderr and "untouched" in r.stderr
    assert f.read_text() == "keep me"


def test_cli_unknown_aircraft_exits_2_before_writing(tmp_path):
    case = tmp_path / "c.toml"
    case.write_text('[case]\naircraft = "no-such-aircraft"\n')
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "ifd", "report", "--quiet", "--case", str(case), "--out", str(out)],
                       capture_output=True, text=True, cwd=REPO)
    assert r.returncode == 2 and "no-such-aircraft" in r.stderr and "Traceback" not in r.stderr
    assert not out.exists()


def test_html_is_well_formed(fast_report):
    from html.parser import HTMLParser

    void = {"meta", "img", "br", "link", "hr", "input"}

    class Nesting(HTMLParser):
        def __init__(self):
            super().__init__()
            self.stack, self.errors = [], []

        def handle_starttag(self, tag, attrs):
            if tag not in void:
                self.stack.append(tag)

        def handle_endtag(self, tag):
            if self.stack and self.stack[-1] == tag:
                self.stack.pop()
            else:
                self.errors.append((tag, self.getpos()))

    out, _, _ = fast_report
    p = Nesting()
    p.feed((out / "index.html").read_text())
    assert p.errors == [] and p.stack == []


def _fake_jsbsim(F, force_rel=1e-11):
    """A JSBSim result dict of the shape ifd.jsbsim.checks.run_checks returns (numbers made up for the test)."""
    res = [{"phase_deg": float(p), "udot": 0.0, "vdot": 0.0, "wdot": 0.0, "pdot": 0.0, "qdot": 0.0, "rdot": 0.0,
            "force_N": [force_rel * 19.6, 0.0, 0.0], "moment_Nm": [0.0, 0.0, 0.0]} for p in range(0, 360, 90)]
    ok_row = {"speed_mps": 12.0, "phi_cmd_deg": 0.0, "radius_m": math.inf, "phi_deg_jsbsim": 0.0,
              "beta_deg_jsbsim": 0.0, "alpha_deg_jsbsim": 5.0, "thrust_N_jsbsim": 2.0, "mu_deg_ifd": 0.0,
              "phi_deg_ifd": 0.0, "alpha_deg_ifd": 5.0 + 1e-5, "thrust_N_ifd": 2.0, "mu_classical_deg": 0.0,
              "d_alpha_deg": -1e-5, "d_thrust_N": 0.0, "tol_alpha_deg": 1e-4, "tol_thrust_N": 1e-3}
    return {"jsbsim_version": "test", "tension_N": F, "errors": {}, "max_force_residual_rel": force_rel,
            "max_moment_residual_rel": 1e-15, "residuals": res,
            "trim": {"force_scale_N": 19.6, "moment_scale_Nm": 24.8, "rho_kgm3": 1.225, "g_mps2": 9.8},
            "flight": [{"dt_s": 1 / 120, "steps": 10, "max_radius_error_m": 2e-3},
                       {"dt_s": 1 / 480, "steps": 40, "max_radius_error_m": 1e-4}],
            "flight_verdict": {"kind": "integration error", "reason": "shrinks with dt"},
            "turn_trim": [ok_row, {"speed_mps": 11.0, "phi_cmd_deg": 30.0, "trim_ok": False,
                                   "trim_failure": "wdot doesn't appear to be trimmable"}],
            "sign_checks": [{"name": "positive FLU C_m -> JSBSim FRD qdot sign", "expected": -1, "observed": -1,
                             "ok": True}]}


def _ctx_with(tmp_path, js, text=""):
    ctx = sec_mod.Context(parse_case(text), tmp_path)
    (tmp_path / "figures").mkdir(exist_ok=True)
    F = ctx.sweep["highlight_N"]
    ctx._cache["JSBSim checks (ifd.jsbsim)"] = (True, js(F))
    return ctx


def test_jsbsim_sections_render_from_a_dict(tmp_path):
    ctx = _ctx_with(tmp_path, _fake_jsbsim)
    res = sec_mod.jsbsim_residuals(ctx)
    assert {c.id: c.status for c in res.checks}["jsbsim_force_residual"] == "pass"
    assert (tmp_path / "figures" / "jsbsim_residuals.svg").is_file()
    fl = sec_mod.jsbsim_flight(ctx)
    assert {c.id: c.status for c in fl.checks}["flight_radius"] == "pass"
    eta = sec_mod.eta0(ctx)
    st = {c.id: c.status for c in eta.checks}
    assert st["turn_trim_alpha"] == "pass" and st["classical_turn"] == "pass"
    # the trim that did not converge is reported, not compared
    assert st["turn_trim_failed_11_30"] == "info"
    conv = sec_mod.conventions(ctx)
    assert any(r[0] == "C_m (pitch)" for r in conv.tables[-1].rows)  # the JSBSim experiment sits on its row


def test_jsbsim_residual_beyond_tolerance_fails(tmp_path):
    ctx = _ctx_with(tmp_path, lambda F: _fake_jsbsim(F, force_rel=1e-6))
    res = sec_mod.jsbsim_residuals(ctx)
    c = {c.id: c for c in res.checks}["jsbsim_force_residual"]
    assert c.status == "fail" and c.value == pytest.approx(1e-6)


def test_jsbsim_part_error_fails_only_its_section(tmp_path):
    def broken(F):
        js = _fake_jsbsim(F)
        js["errors"] = {"flight_along_parallel": "TrimError: boom"}
        return js

    ctx = _ctx_with(tmp_path, broken)
    sec = sec_mod.produce(ctx, "jsbsim_flight", "flight", sec_mod.jsbsim_flight, sec_mod.FLIGHT_CHECKS)
    assert sec.status == "error" and "boom" in sec.reason and sec.checks[0].status == "fail"
    assert {c.status for c in sec_mod.jsbsim_residuals(ctx).checks} >= {"pass"}
