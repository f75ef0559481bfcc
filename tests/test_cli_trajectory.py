"""``ifd trajectory``: CSV in, CSV out; bad input refused with one line, exit 2, no output left behind."""
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from ifd import trajectories as tr
from ifd.cli import main
from ifd.inverse import invert


def _csv(path, T, groups=("p", "v", "a", "j")):
    d = {"t": T.t}
    for k in groups:
        for i, ax in enumerate("xyz"):
            d[f"{k}_W_{ax}"] = getattr(T, f"{k}_W")[:, i]
    pd.DataFrame(d).to_csv(path, index=False)
    return path


@pytest.fixture
def helix_csv(tmp_path):
    return _csv(tmp_path / "in.csv", tr.helix(np.linspace(0, 10, 51), radius=50, speed=15, climb=1))


def test_output_matches_library_and_has_required_columns(tmp_path, helix_csv, paper):
    out = tmp_path / "out.csv"
    assert main(["trajectory", "--aircraft", "paper-2kg", "--input", str(helix_csv), "--output", str(out)]) == 0
    df = pd.read_csv(out)
    need = ["t", "alpha_rad", "beta_rad", "thrust_N"] + [f"R_W_B_{i}{j}" for i in range(3) for j in range(3)] + \
        ["omega_B_x", "omega_B_y", "omega_B_z", "C_L", "C_D", "C_l", "C_m", "C_n", "phi_rad", "theta_rad", "psi_rad",
         "feasible", "reason"]
    assert set(need) <= set(df.columns)
    T = tr.helix(np.linspace(0, 10, 51), radius=50, speed=15, climb=1)
    r = invert(paper, **T.kwargs(3))
    np.testing.assert_allclose(df["thrust_N"], r.T, rtol=1e-14)
    np.testing.assert_allclose(df["C_m"], r.C_B[:, 1], rtol=1e-12)
    assert df["feasible"].all()


def test_rho_and_g_options_change_the_answer(tmp_path, helix_csv):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    main(["trajectory", "--aircraft", "paper-2kg", "--input", str(helix_csv), "--output", str(a)])
    main(["trajectory", "--aircraft", "paper-2kg", "--input", str(helix_csv), "--output", str(b), "--rho", "1.0"])
    assert pd.read_csv(b)["alpha_rad"][0] > pd.read_csv(a)["alpha_rad"][0]


def _bad(tmp_path, mutate):
    T = tr.helix(np.linspace(0, 10, 11), radius=50, speed=15)
    p = _csv(tmp_path / "bad.csv", T)
    df = pd.read_csv(p)
    df = mutate(df)
    df.to_csv(p, index=False)
    return p


@pytest.mark.parametrize("mutate,msg", [
    (lambda d: d.drop(columns=["a_W_y"]), "missing column"),
    (lambda d: d.assign(v_W_x=[np.nan] + list(d.v_W_x[1:])), "NaN"),
    (lambda d: d.assign(t=list(d.t[::-1])), "not strictly increasing"),
    (lambda d: d.drop(columns=["j_W_z"]), "needs x, y and z"),
])
def test_bad_csv_refused_cleanly(tmp_path, capsys, mutate, msg):
    p = _bad(tmp_path, mutate)
    out = tmp_path / "out.csv"
    assert main(["trajectory", "--aircraft", "paper-2kg", "--input", str(p), "--output", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert msg in err and len(err.splitlines()) == 1
    assert not out.exists() and not list(tmp_path.glob(".out.csv*"))


def test_runs_as_console_script(tmp_path, helix_csv):
    out = tmp_path / "o.csv"
    r = subprocess.run([sys.executable, "-m", "ifd", "trajectory", "--aircraft", "paper-2kg", "--input",
                        str(helix_csv), "--output", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert out.exists()
    r = subprocess.run([sys.executable, "-m", "ifd", "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.startswith("ifd ")
