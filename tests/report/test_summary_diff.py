"""ifd regress: leaf-by-leaf comparison of summary.json files, per-key tolerances, exit codes."""
from __future__ import annotations

import copy
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from junitparser import JUnitXml

from ifd.report import summary_diff as rg
from ifd.report.build import write_report
from ifd.report.case import parse_case

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def summary():
    """A real summary (the committed baseline when present, else a freshly built fast one)."""
    base = REPO / "reports" / "baseline" / "summary.json"
    if base.is_file():
        return json.loads(base.read_text())
    with tempfile.TemporaryDirectory() as d:
        write_report(parse_case("[checks]\njsbsim = false\npaper = false\n"), Path(d) / "r")
        return json.loads((Path(d) / "r" / "summary.json").read_text())


def _numeric_paths(s):
    return [p for p, v in rg.flatten(s).items()
            if isinstance(v, float) and v != 0 and not rg.Tolerances().ignored(p)]


def _set(obj, path, value):
    parts = re.findall(r"[^.\[\]]+|\[\d+\]", path)
    for p in parts[:-1]:
        obj = obj[int(p[1:-1])] if p.startswith("[") else obj[p]
    last = parts[-1]
    if last.startswith("["):
        obj[int(last[1:-1])] = value
    else:
        obj[last] = value


def _del(obj, path):
    parts = path.split(".")
    for p in parts[:-1]:
        obj = obj[p]
    del obj[parts[-1]]


def test_identical_summaries_pass(summary):
    cmp = rg.compare(summary, copy.deepcopy(summary), rg.Tolerances())
    assert cmp.ok and cmp.compared > 50 and not cmp.differences


def test_perturbed_value_beyond_tolerance_fails_and_is_named(summary):
    path = _numeric_paths(summary)[len(_numeric_paths(summary)) // 2]
    new = copy.deepcopy(summary)
    old = rg.flatten(summary)[path]
    _set(new, path, old * (1 + 1e-6))
    cmp = rg.compare(summary, new, rg.Tolerances(rtol=1e-9, atol=0.0))
    assert not cmp.ok
    (d,) = cmp.failures
    assert d.path == path and d.kind == "moved"
    assert d.rel_diff == pytest.approx(1e-6, rel=1e-6)
    assert path in rg.format_table(cmp)
    # the same perturbation inside a looser tolerance passes
    assert rg.compare(summary, new, rg.Tolerances(rtol=1e-5)).ok


def test_per_key_tolerance(summary, tmp_path):
    path = _numeric_paths(summary)[0]
    new = copy.deepcopy(summary)
    _set(new, path, rg.flatten(summary)[path] * (1 + 1e-4))
    tf = tmp_path / "tol.toml"
    tf.write_text(f'rtol = 1e-12\natol = 0.0\n[keys]\n"{path}" = {{ rtol = 1e-3 }}\n')
    assert rg.compare(summary, new, rg.load_tolerances(tf)).ok
    tf.write_text(f'rtol = 1e-12\natol = 0.0\n[keys]\n"{path}" = {{ rtol = 1e-6 }}\n')
    assert not rg.compare(summary, new, rg.load_tolerances(tf)).ok


def test_missing_key_is_reported(summary):
    new = copy.deepcopy(summary)
    _del(new, "verdict.passed")
    cmp = rg.compare(summary, new, rg.Tolerances())
    assert [(d.path, d.kind) for d in cmp.failures] == [("verdict.passed", "missing")]
    assert "missing" in rg.format_table(cmp) and "verdict.passed" in rg.format_table(cmp)


def test_missing_subtree_is_one_line(summary):
    new = copy.deepcopy(summary)
    del new["sections"]["ifd"]
    cmp = rg.compare(summary, new, rg.Tolerances())
    assert [(d.path, d.kind) for d in cmp.failures] == [("sections.ifd", "missing")]


def test_added_key_is_noted_but_passes(summary):
    new = copy.deepcopy(summary)
    new["sections"]["ifd"]["results"]["new_number"] = 1.0
    cmp = rg.compare(summary, new, rg.Tolerances())
    assert cmp.ok and [d.kind for d in cmp.differences] == ["added"]


def test_boolean_and_status_changes_fail(summary):
    new = copy.deepcopy(summary)
    new["verdict"]["overall"] = "FAIL" if summary["verdict"]["overall"] != "FAIL" else "PASS"
    assert not rg.compare(summary, new, rg.Tolerances()).ok


def test_ignored_leaves_do_not_count(summary):
    new = copy.deepcopy(summary)
    new["generated_utc"] = "1999-01-01T00:00:00Z"
    new["timings_s"] = {"total": 1e9}
    assert rg.compare(summary, new, rg.Tolerances()).ok


@pytest.fixture
def _cli(ifd_cli):
    """``ifd regress ARGS`` in this process (the exit codes and one-line errors are what is checked here)."""
    return lambda *args: ifd_cli("regress", *args, cwd=REPO)


def test_cli_exit_codes(summary, tmp_path, _cli):
    a = tmp_path / "a.json"
    a.write_text(json.dumps(summary))
    r = _cli("--baseline", str(a), "--summary", str(a))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "all within tolerance" in r.stdout
    new = copy.deepcopy(summary)
    path = _numeric_paths(summary)[0]
    _set(new, path, rg.flatten(summary)[path] * 1.01)
    b = tmp_path / "b.json"
    b.write_text(json.dumps(new))
    r = _cli("--baseline", str(a), "--summary", str(b))
    assert r.returncode == 1 and path in r.stdout
    r = _cli("--baseline", str(a), "--summary", str(b), "--rtol", "0.1")
    assert r.returncode == 0
    # unusable input: exit 2, one line
    (tmp_path / "bad.json").write_text("{not json")
    for args in (("--baseline", str(tmp_path / "nope.json"), "--summary", str(a)),
                 ("--baseline", str(a), "--summary", str(tmp_path / "bad.json")),
                 ("--baseline", str(a), "--summary", str(a), "--tolerances", str(tmp_path / "none.toml"))):
        r = _cli(*args)
        assert r.returncode == 2, args
        assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
    (tmp_path / "other.json").write_text(json.dumps({"x": 1}))
    r = _cli("--baseline", str(a), "--summary", str(tmp_path / "other.json"))
    assert r.returncode == 2 and "schema_version" in r.stderr


def test_cli_update_writes_the_new_baseline(summary, tmp_path, _cli):
    new = copy.deepcopy(summary)
    path = _numeric_paths(summary)[0]
    _set(new, path, rg.flatten(summary)[path] * 2.0)
    b = tmp_path / "new.json"
    b.write_text(json.dumps(new))
    base = tmp_path / "base" / "summary.json"
    r = _cli("--baseline", str(base), "--summary", str(b), "--update")  # the folder must exist: nothing made
    assert r.returncode == 2 and "does not exist" in r.stderr and not base.parent.exists()
    base.parent.mkdir()
    r = _cli("--baseline", str(base), "--summary", str(b), "--update")  # no baseline yet: created
    assert r.returncode == 0 and json.loads(base.read_text()) == new
    r = _cli("--baseline", str(base), "--summary", str(b))
    assert r.returncode == 0


def test_committed_tolerance_file_loads_and_matches_keys(summary):
    tol = rg.load_tolerances(REPO / "reports" / "baseline" / "tolerances.toml")
    assert tol.keys, "per-key tolerances"
    flat = rg.flatten(summary)
    for pat, _, _ in tol.keys:  # every pattern matches something: a typo would silently do nothing
        assert any(rg.fnmatch.fnmatchcase(p, pat) for p in flat), pat


# ----- laws that hold for every summary: hypothesis ------------------------------------------------
from hypothesis import given, strategies as st  # noqa: E402

_leaf = st.one_of(st.floats(allow_nan=False, allow_infinity=False, width=64), st.integers(-10**6, 10**6),
                  st.booleans(), st.text(max_size=5), st.none())
_tree = st.recursive(_leaf, lambda kids: st.one_of(st.lists(kids, max_size=4),
                                                    st.dictionaries(st.from_regex(r"[a-z]{1,6}", fullmatch=True),
                                                                    kids, max_size=4)), max_leaves=25)


@given(st.dictionaries(st.from_regex(r"[a-z]{1,6}", fullmatch=True), _tree, max_size=5))
def test_any_summary_equals_itself(body):
    s = {"schema_version": 1, **body}
    assert rg.compare(s, copy.deepcopy(s), rg.Tolerances(ignore=())).ok


@given(st.dictionaries(st.from_regex(r"[a-z]{1,6}", fullmatch=True), _tree, min_size=1, max_size=5), st.data())
def test_any_perturbed_numeric_leaf_is_named(body, data):
    s = {"schema_version": 1, **body}
    nums = [p for p, v in rg.flatten(s).items() if isinstance(v, float) and p != "schema_version"]
    if not nums:
        return
    path = data.draw(st.sampled_from(nums))
    new = copy.deepcopy(s)
    old = rg.flatten(s)[path]
    _set(new, path, old + 1.0 + abs(old))  # far outside rtol = 1e-9, atol = 1e-12
    cmp = rg.compare(s, new, rg.Tolerances(ignore=()))
    assert [d.path for d in cmp.failures] == [path]


def test_nan_against_a_number_is_a_difference_and_nan_against_nan_is_equal(summary):
    path = _numeric_paths(summary)[0]
    nan_new = copy.deepcopy(summary)
    _set(nan_new, path, float("nan"))
    cmp = rg.compare(summary, nan_new, rg.Tolerances())
    assert [d.path for d in cmp.failures] == [path]
    cmp = rg.compare(nan_new, copy.deepcopy(nan_new), rg.Tolerances())
    assert cmp.ok and cmp.both_null >= 1 and "NaN (null) in both, equal" in rg.format_table(cmp)
    null_new = copy.deepcopy(summary)
    _set(null_new, path, None)
    assert [d.path for d in rg.compare(summary, null_new, rg.Tolerances()).failures] == [path]


def test_renamed_keys_are_compared_under_their_new_name(summary):
    """The alias table: a baseline written with speed_ms/g_ms2 passes against a summary that says speed_mps."""
    old = copy.deepcopy(summary)
    new = copy.deepcopy(summary)
    fl = new["inputs"]["case"]["flight"]
    for o, n in (("speed_ms", "speed_mps"), ("g_ms2", "g_mps2")):
        if o in fl:
            fl[n] = fl.pop(o)
    o_fl = old["inputs"]["case"]["flight"]
    for o, n in (("speed_mps", "speed_ms"), ("g_mps2", "g_ms2")):
        if n in o_fl:
            o_fl[o] = o_fl.pop(n)
    assert rg.compare(old, new, rg.Tolerances()).ok
    new["inputs"]["case"]["flight"]["speed_mps"] *= 2
    assert [d.path for d in rg.compare(old, new, rg.Tolerances()).failures] == ["inputs.case.flight.speed_mps"]


@pytest.mark.parametrize("text,msg", [
    ('ignore = "*"\n', "ignore must be a list"),
    ("rtol = \"1e-3\"\n", "rtol must be a finite number"),
    ("atol = true\n", "atol must be a finite number"),
    ("exact_strings = [1]\n", "exact_strings must be a list"),
    ("keys = 5\n", "keys must be a [keys] table"),
    ('[keys]\n"a.*" = 1e-3\n', "must be { rtol"),
    ('[keys]\n"a.*" = { rtl = 1e-3 }\n', "unknown key 'rtl'"),
    ("rtol = -1.0\n", "rtol must be a finite number >= 0"),
])
def test_tolerance_values_of_the_wrong_type_are_refused(tmp_path, text, msg):
    f = tmp_path / "tol.toml"
    f.write_text(text)
    with pytest.raises(rg.RegressError) as ei:
        rg.load_tolerances(f)
    assert msg in str(ei.value)


def test_a_summary_without_report_sections_is_unusable(tmp_path):
    f = tmp_path / "s.json"
    f.write_text(json.dumps({"schema_version": 1, "verdict": {}}))
    with pytest.raises(rg.RegressError, match="unusable"):
        rg.load_summary(f)


def _moved_and_added(summary, tmp_path):
    """Baseline ``a.json`` and a new ``b.json`` with one leaf moved by 1 % and two leaves added."""
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.write_text(json.dumps(summary))
    new = copy.deepcopy(summary)
    path = _numeric_paths(summary)[0]
    _set(new, path, rg.flatten(summary)[path] * 1.01)
    new["sections"]["ifd"]["results"]["added_one"] = 1.0
    new["sections"]["ifd"]["results"]["added_two"] = 2.0
    b.write_text(json.dumps(new))
    return a, b, path


def test_cli_leads_with_the_verdict_and_its_counts(summary, tmp_path, _cli):
    a, b, path = _moved_and_added(summary, tmp_path)
    r = _cli("--baseline", str(a), "--summary", str(b))
    lines = r.stdout.splitlines()
    assert r.returncode == 1
    assert lines[0].startswith("verdict: REGRESSION (1 beyond tolerance or missing);")
    n = rg.compare(summary, json.loads(b.read_text()), rg.Tolerances()).compared
    assert (f"{n} leaves compared: 0 moved within tolerance, 1 beyond tolerance, 2 added, 0 removed"
            in lines[0])
    assert path in lines[2] and lines[2].startswith("FAIL")  # what moved beyond tolerance comes next
    assert "added_one" not in r.stdout and "2 notes" in lines[-1] and "--verbose" in lines[-1]
    r = _cli("--baseline", str(a), "--summary", str(b), "--verbose")
    assert r.returncode == 1 and "added_one" in r.stdout and "added_two" in r.stdout
    r = _cli("--baseline", str(a), "--summary", str(b), "--rtol", "0.1")
    assert r.returncode == 0 and r.stdout.startswith("verdict: PASS (all within tolerance);")
    assert "1 moved within tolerance, 0 beyond tolerance" in r.stdout


def test_a_comparison_counts_moved_within_tolerance(summary):
    new = copy.deepcopy(summary)
    paths = _numeric_paths(summary)[:3]
    for p in paths:
        _set(new, p, rg.flatten(summary)[p] * (1 + 1e-12))
    cmp = rg.compare(summary, new, rg.Tolerances(rtol=1e-9, atol=0.0))
    assert cmp.ok and cmp.moved_within == 3
    moved = [x for x in cmp.numeric if x.path in paths]
    for x in moved:  # the leaf's margin: |new - old| / (rtol |old|), by hand 1e-12 / 1e-9
        assert abs(x.margin - 1e-3) <= 1e-6


def test_regress_loads_neither_the_report_pipeline_nor_jsbsim(summary, tmp_path):
    """``ifd regress`` compares two JSON files: it imports neither the report's builder nor JSBSim, matplotlib,
    pandas or scipy (the report package imports them on first use only)."""
    a = tmp_path / "a.json"
    a.write_text(json.dumps(summary))
    heavy = ("ifd.report.build", "ifd.report.sections", "ifd.jsbsim", "jsbsim", "matplotlib", "pandas", "scipy")
    code = ("import sys\nfrom ifd.cli import main\ntry:\n    rc = main(sys.argv[1:])\nexcept SystemExit as e:\n"
            "    rc = e.code\n"
            f"print([m for m in sys.modules if m.split('.')[0] in {heavy!r} or m.startswith({heavy!r})])\n"
            "sys.exit(rc)")
    for argv in (["regress", "--baseline", str(a), "--summary", str(a)], ["regress", "--help"]):
        r = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, cwd=tmp_path)
        assert r.returncode == 0, r.stderr
        assert r.stdout.strip().splitlines()[-1] == "[]", r.stdout


def _on_a_terminal(argv, cwd):
    """Run ``ifd ARGV`` with stderr on a pseudo-terminal (stdout a pipe): (exit code, what stderr showed)."""
    master, slave = os.openpty()
    try:
        p = subprocess.Popen([sys.executable, "-m", "ifd", *argv], stdout=subprocess.PIPE, stderr=slave, cwd=cwd,
                             env={**os.environ, "PYTHONPATH": str(REPO)})
        os.close(slave)
        slave = None
        seen = b""
        while True:
            try:
                chunk = os.read(master, 4096)
            except OSError:  # EIO: the child closed its end
                break
            if not chunk:
                break
            seen += chunk
        p.stdout.read()
        p.wait(timeout=120)
    finally:
        os.close(master)
        if slave is not None:
            os.close(slave)
    return p.returncode, seen.decode("utf-8", "replace")


def test_progress_shows_on_a_terminal_and_not_on_a_pipe(summary, tmp_path):
    a = tmp_path / "a.json"
    a.write_text(json.dumps(summary))
    argv = ["regress", "--baseline", str(a), "--summary", str(a)]
    code, seen = _on_a_terminal(argv, tmp_path)
    assert code == 0 and "ifd regress: reading the baseline" in seen and "ifd regress: comparing" in seen
    assert seen.endswith("\r\x1b[K")  # the line is cleared at the end: the terminal is left clean
    code, seen = _on_a_terminal([*argv, "--quiet"], tmp_path)
    assert code == 0 and seen == ""
    r = subprocess.run([sys.executable, "-m", "ifd", *argv], capture_output=True, text=True, cwd=tmp_path,
                       env={**os.environ, "PYTHONPATH": str(REPO)})
    assert r.returncode == 0 and r.stderr == ""


def test_check_shows_its_parts_on_a_terminal_and_writes_its_junit_file(tmp_path):
    """``ifd check`` (a real run, a few seconds): its parts on the terminal, the line cleared at the end; the
    JUnit file's judged cases are those the text output judges (the counts' rows are information)."""
    f = tmp_path / "check.xml"
    code, seen = _on_a_terminal(["check", "--points", "4", "--revolutions", "0.5", "--junit", str(f)], tmp_path)
    assert code == 0, seen
    assert "ifd check: JSBSim: trim residuals ..." in seen and "ifd check: JSBSim: sign checks ..." in seen
    assert seen.endswith("\r\x1b[K")  # cleared before the result is printed
    xml = JUnitXml.fromfile(str(f))
    names = {c.name for s in xml for c in s}
    assert {"residual force", "residual moment", "flight radius"} <= names
    assert "sign experiments" not in names and xml.failures == 0


def test_a_checks_margin_is_allowed_what_its_value_is_allowed_over_its_tolerance():
    """margin = |value| / tolerance: a value that is rounding noise (allowed 1e-13 absolutely) moves its margin by
    1e-13 / tolerance, which passes; the same margin moved ten times that fails; a pattern naming it wins."""
    def summary(value):
        check = {"value": value, "tolerance": 1e-12, "margin": abs(value) / 1e-12, "status": "pass"}
        return {"schema_version": 1, "checks": {"conventions.roundtrip": check}}

    tol = rg.Tolerances(keys=[("checks.conventions.*.value", 0.0, 1e-13)])
    base, moved = summary(1.03e-14), summary(1.03e-14 + 0.9e-13)
    assert rg.compare(base, moved, tol).ok  # its margin moved by 9 %: rtol 1e-9 of its own would refuse it
    far = copy.deepcopy(moved)
    far["checks"]["conventions.roundtrip"]["margin"] = (1.03e-14 + 10 * 0.9e-13) / 1e-12
    (d,) = rg.compare(base, far, tol).failures
    assert d.path == "checks.conventions.roundtrip.margin"
    named = rg.Tolerances(keys=[("checks.*.margin", 0.0, 0.0), ("checks.conventions.*.value", 0.0, 1e-13)])
    assert [d.path for d in rg.compare(base, moved, named).failures] == ["checks.conventions.roundtrip.margin"]
