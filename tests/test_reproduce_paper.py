"""scripts/reproduce_paper.py: the seed's figures and numbers, computed."""
import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from ifd.parallel import solve_parallel

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "reproduce_paper.py"


@pytest.fixture(scope="module")
def rp():
    spec = importlib.util.spec_from_file_location("reproduce_paper", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def run(rp, tmp_path_factory):
    out = tmp_path_factory.mktemp("paper") / "paper"
    return out, rp.reproduce(out)


def test_files_written(run):
    out, res = run
    assert Path(res["out_dir"]) == out.resolve()
    for name in ("fig1a_bank_vs_eta", "fig1b_bank_vs_theta", "fig1c_bank_heatmap", "fig2_reading_A", "fig2_reading_B"):
        for ext in ("png", "svg", "csv"):
            assert (out / f"{name}.{ext}").stat().st_size > 0
    for name in ("paper.md", "results.json", "table1_signs.csv", "table4_derived.csv", "sec5_both_readings.csv"):
        assert (out / name).is_file()
    assert all(Path(p).is_file() for p in res["figures"].values())
    json.loads((out / "results.json").read_text())
    assert not list(out.parent.glob(".tmp-paper-*"))


def test_sec_v_readings_and_verdict(rp, run):
    _, res = run
    p = rp.SEED_SEC_V
    A, B = res["sec5_readings"]
    assert A["radius_m"] == pytest.approx(p["L"] * math.sin(math.radians(p["theta_deg"])), rel=1e-14)
    assert B["colatitude_deg"] == pytest.approx(math.degrees(math.asin(p["r"] / p["L"])), rel=1e-14)
    # the matching reading is the one whose zero-bank tension is nearest the seed's 16 N
    nearest = min((A, B), key=lambda d: abs(d["zero_bank_tension_N"] - p["zero_bank_tension"]))
    assert res["matching_reading"] == nearest["reading"] == "B"
    assert abs(B["bank_at_16N_deg"]) < abs(A["bank_at_16N_deg"])
    ref = solve_parallel("paper-2kg", p["L"], p["v0"], p["zero_bank_tension"], radius=p["r"])
    assert B["alpha_at_16N_deg"] == pytest.approx(math.degrees(float(ref.alpha)), rel=1e-12)
    assert not B["feasible_at_16N"] and "alpha_beyond_validity" in B["reasons_at_16N"]


def test_fig2_data_match_the_library(rp, run):
    out, _ = run
    p = rp.SEED_SEC_V
    df = pd.read_csv(out / "fig2_reading_B.csv")
    lo, hi, step = p["tensions"]
    np.testing.assert_allclose(df["tension_N"], np.arange(lo, hi + step / 2, step))
    ref = solve_parallel("paper-2kg", p["L"], p["v0"], df["tension_N"].to_numpy(), radius=p["r"])
    np.testing.assert_allclose(df["bank_deg"], np.degrees(ref.mu), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(df["thrust_N"], ref.T, rtol=1e-12)
    np.testing.assert_allclose(df["drag_N"], ref.drag, rtol=1e-12)


def test_table_I_signs(run):
    _, res = run
    assert [r["sign_computed"] for r in res["table1"]] == [r["sign_seed"] for r in res["table1"]]
    # central differences with h = 1e-6: truncation ~1e-12, rounding ~eps/h ~ 1e-10 relative
    assert max(r["max_rel_diff_vs_finite_difference"] for r in res["table1"]) < 1e-6


def test_table_IV_mismatch_flags_are_consistent(rp, run):
    _, res = run
    for row in res["table4"]:
        if isinstance(row["difference"], float):
            assert row["mismatch"] == (abs(row["difference"]) > row["printed_rounding"] * (1 + 1e-12))
    cls = rp.SEED_TABLE_IV["Class A"]
    ar = next(r for r in res["table4"] if r["quantity"] == "Class A nominal AR")
    assert ar["computed"] == pytest.approx(cls["b"] ** 2 / cls["S"], rel=1e-15)
    flagged = {r["quantity"] for r in res["table4"] if r["mismatch"] and "information" not in r["how"]}
    assert {m.split(":")[0].replace("Table IV ", "") for m in res["table4_mismatches"]} == flagged


def test_paper_md_says_what_matches(run):
    out, res = run
    text = (out / "paper.md").read_text()
    assert "Matching reading: B" in text
    for m in res["table4_mismatches"]:
        assert m in text
    assert "alpha_beyond_validity" in text


def test_failed_run_leaves_old_folder(rp, tmp_path, monkeypatch):
    out = tmp_path / "paper"
    out.mkdir()
    (out / "keep.txt").write_text("old")

    def boom(*a, **k):
        raise RuntimeError("boom")

    monkeypatch.setattr(rp, "table1", boom)
    with pytest.raises(RuntimeError):
        rp.reproduce(out)
    assert (out / "keep.txt").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["paper"]
