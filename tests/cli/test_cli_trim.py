"""``ifd trim``: the verdict first, strict JSON, exit 0 for an exact trim and 1 for none, and bad input refused in
one line with exit 2 and nothing written."""
import json
import math

import pytest

from ifd.cli import main

pytestmark = pytest.mark.jsbsim

BASE = ["trim", "--jsbsim-aircraft", "c172x", "--speed-mps", "50", "--altitude-m", "1000"]


@pytest.mark.parametrize("argv, needle", [
    (["trim", "--jsbsim-aircraft", "no-such-aircraft", "--speed-mps", "50", "--altitude-m", "1000"], "no-such-aircraft"),
    (["trim", "--jsbsim-aircraft", "c172x", "--speed-mps", "5000", "--altitude-m", "1000"], "--speed-mps"),
    (["trim", "--jsbsim-aircraft", "c172x", "--speed-mps", "50", "--altitude-m", "90000"], "--altitude-m"),
    (["trim", "--jsbsim-aircraft", "f16", "--speed-mps", "700", "--altitude-m", "0"], "beyond f16's tables"),
    (BASE + ["--bank-deg", "90"], "--bank-deg"),
    (BASE + ["--bank-deg", "-95"], "--bank-deg"),
    (BASE + ["--load-factor", "-0.5"], "--load-factor"),
    (BASE + ["--bank-deg", "30", "--load-factor", "2"], "not allowed with"),
    (BASE + ["--constraint", "beta1"], "--constraint"),
    (BASE + ["--climb-deg", "nan"], "--climb-deg"),
    # a glider's flight-path angle is what its trim solves: a climb asked of it would be silently replaced
    (["trim", "--jsbsim-aircraft", "SGS", "--speed-mps", "25", "--altitude-m", "1000", "--climb-deg", "3"],
     "--climb-deg: SGS has no engine"),
])
def test_bad_input_is_one_line_exit_2_and_nothing_written(capsys, argv, needle):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], err


def test_text_output_leads_with_the_verdict_and_json_is_strict(capsys):
    assert main(BASE + ["--no-fgtrim"]) == 0
    out, _ = capsys.readouterr()
    first, *rest = out.splitlines()
    assert first.startswith("verdict: EXACT: c172x level")
    assert any(line.split()[:1] == ["alpha"] for line in rest)
    assert main(BASE + ["--bank-deg", "30", "--constraint", "euler-roll", "--json"]) == 0
    out, _ = capsys.readouterr()
    s = json.loads(out)
    assert s["converged"] and s["verdict"].startswith("verdict: EXACT")
    assert s["exact"]["phi_deg"] == pytest.approx(30.0, abs=1e-9)
    assert max(abs(v) for v in s["exact"]["residual"].values()) <= 1e-9
    assert s["fgtrim"]["mode"] == "turn" and s["fgtrim"]["converged"]
    assert set(s["model_form_error_ifd_minus_exact"]) >= {"alpha_deg", "thrust_pct", "elevator_deg",
                                                          "ifd_state_v_dot_FRD_mps2"}
    assert math.isfinite(s["exact"]["seconds"]) and s["exact"]["model_passes"] > 0


def test_no_exact_trim_exits_1_with_its_reason(capsys):
    assert main(BASE + ["--climb-deg", "20", "--no-fgtrim"]) == 1
    out, _ = capsys.readouterr()
    assert out.splitlines()[0].startswith("verdict: NO EXACT TRIM") and "throttle would need" in out
