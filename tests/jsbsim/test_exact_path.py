"""The exact inverse along a path (``ifd trajectory --aircraft jsbsim:NAME --exact``) on the stock c172x: a helix
scaled to it (R = 600 m at 50 m/s), every sample's six residuals within 1e-9; the same numbers for two chunk sizes;
replaying the exact controls open loop in JSBSim keeps the path to the step's first-order error; bad input."""
from __future__ import annotations

import contextlib
import io
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from ifd.cli import main
from ifd.cli.trajectory import SWEEPS
from ifd.cli.trajectory_exact import exact_setup
from ifd.jsbsim.bridge.units import FT_M
from ifd.jsbsim.exact import path as exact_path
from ifd.jsbsim.exact.motions import trajectory_sample
from ifd.jsbsim.exact.path_solver import jacobian_at, solve_near
from ifd.jsbsim.exact.requirement import Requirement
from ifd.jsbsim.exact.residual import ExactModel
from ifd.jsbsim.exact.seed import NEUTRAL, closed_form
from ifd.jsbsim.exact.solver import solve, start_vector
from ifd.numerics.frames import D
from ifd.jsbsim.stock.probe import Condition
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft
from ifd.paths.analytic import helix

pytestmark = pytest.mark.jsbsim

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
from make_helix import csv_text  # noqa: E402
from exact_runs import exact_trajectory  # noqa: E402

R_M, V_MPS, N, SPAN_S = 600.0, 50.0, 13, 12.0


@pytest.fixture(scope="module")
def helix_csv(tmp_path_factory):
    p = tmp_path_factory.mktemp("path") / "helix.csv"
    p.write_text(csv_text(helix(np.linspace(0.0, SPAN_S, N), radius=R_M, speed=V_MPS, climb=1.0, z0=0.0)))
    return p


@pytest.fixture(scope="module")
def runs(helix_csv):
    out = {}
    for chunk in (4, 100):
        o = helix_csv.with_name(f"out{chunk}.csv")
        text = io.StringIO()
        with contextlib.redirect_stdout(text):
            code = main(["trajectory", "--aircraft", "jsbsim:c172x", "--exact", "--input", str(helix_csv),
                         "--output", str(o), "--chunk-rows", str(chunk)])
        assert code == 0
        out[chunk] = (pd.read_csv(o), text.getvalue())
    return out


def test_sweeps_constant_is_the_modules():
    assert SWEEPS == exact_path.SWEEPS


def test_every_sample_within_1e9_and_the_sweeps_converge(runs):
    df, text = runs[100]
    res = df[[f"exact_residual_{a}" for a in ("udot", "vdot", "wdot", "pdot", "qdot", "rdot")]].to_numpy()
    assert len(df) == N and df["exact_converged"].all()
    assert np.abs(res).max() <= 1e-9
    assert (df["exact_max_residual"] <= 1e-9).all()
    # the last sweep changes the unknowns by far less than the first (measured 1.7e-5, 4.8e-8, 0 on 21 samples)
    assert (df["exact_last_sweep_change"] <= 1e-9).all()
    assert "Richardson" in text and "samples within 1e-09" in text
    # today's columns kept, the exact ones and the differences beside them
    for c in ("alpha_rad", "delta_a_rad", "exact_alpha_rad", "exact_throttle", "exact_elevator_cmd", "diff_alpha",
              "diff_delta_a_rad"):
        assert c in df.columns


def test_the_same_numbers_for_two_chunk_sizes(runs):
    a, b = runs[4][0], runs[100][0]
    num = [c for c in a.select_dtypes("number").columns]
    assert list(a.columns) == list(b.columns)
    np.testing.assert_allclose(a[num].to_numpy(), b[num].to_numpy(), rtol=0, atol=1e-12)


def test_without_jerk_the_same_bytes_for_any_chunk_size(tmp_path):
    """A sampled path (no jerk, no snap): the closed form's rates are differenced from each Steps 5-9 pass's
    attitude, so its windows carry a stencil of context a pass; the exact output is still the same bytes for a chunk
    smaller than that context and for one chunk of the whole (measured before the context: exact omega_dot 5.3e-8
    rad/s^2 and the elevator 7.2e-9 apart on 801 samples)."""
    tr = helix(np.linspace(0.0, 40.0, 321), radius=R_M, speed=V_MPS, climb=1.0, z0=0.0)
    cols = {"t": tr.t, **{f"{g}_{a}": getattr(tr, g)[:, i] for g in ("p_W", "v_W", "a_W") for i, a in enumerate("xyz")}}
    src = tmp_path / "sampled.csv"
    pd.DataFrame(cols).to_csv(src, index=False)
    out = {}
    for chunk in (40, 20000):
        o = tmp_path / f"out{chunk}.csv"
        with contextlib.redirect_stdout(io.StringIO()):
            assert main(["trajectory", "--aircraft", "jsbsim:c172x", "--exact", "--input", str(src), "--output",
                         str(o), "--chunk-rows", str(chunk)]) == 0
        out[chunk] = o.read_bytes()
    assert out[40] == out[20000]
    df = pd.read_csv(tmp_path / "out40.csv")
    assert df["exact_converged"].all() and (df["exact_max_residual"] <= 1e-9).all()


def replay_error(df: pd.DataFrame, csv_path, *, row: int, dt_s: float, spec: str = "jsbsim:c172x"):
    """Replaying the exact inverse open loop: from one sample's exact state and commands, JSBSim flown for a short
    step with the commands held. ``(|v_JSBSim(t + dt) - v_path(t + dt)|, dt |a(t + dt) - a(t)|)`` [m/s] from ``row``
    of an ``--exact`` output: the first is bounded by the second (the acceleration at the start is the path's)."""
    inp = pd.read_csv(csv_path)
    vec = lambda frame, k, name: frame.loc[k, [f"{name}_{a}" for a in "xyz"]].to_numpy(dtype=float)  # noqa: E731
    t0 = float(inp.loc[row, "t"])
    k1 = int(np.searchsorted(inp["t"].to_numpy(), t0 + dt_s - 1e-12))
    dt = float(inp.loc[k1, "t"]) - t0
    R = np.array([[df.loc[row, f"exact_R_W_B_{i}{j}"] for j in range(3)] for i in range(3)])
    with exact_setup(spec) as setup:
        model = setup.model
        alt = model.cond.altitude_m + float(inp.loc[row, "p_W_z"] - inp.loc[0, "p_W_z"])
        req = trajectory_sample(alt, vec(inp, row, "v_W"), vec(inp, row, "a_W"), R, vec(df, row, "exact_omega_B"),
                                vec(df, row, "exact_omega_dot_B"))
        vals = {k: float(df.loc[row, f"exact_{k}" if k in ("throttle",) else f"exact_{k}_rad"
                              if k in ("alpha", "beta", "mu") else f"exact_{k}_cmd"])
                for k in ("alpha", "beta", "mu", "throttle", "elevator", "aileron", "rudder")}
        ev = model.evaluate(req, start_vector(model, req, vals), settle=True)
        fa = model.fa
        fdm = fa.fdm
        step = fdm.get_delta_t()
        n = max(1, int(round(dt / step)))
        fdm.set_dt(dt / n)
        for _ in range(n):
            fdm.run()
        v_NED = np.array([fa.get(f"velocities/v-{c}-fps") for c in ("north", "east", "down")]) * FT_M
    v_path = D @ vec(inp, k1, "v_W")
    err = float(np.linalg.norm(v_NED - v_path))
    bound = dt * float(np.linalg.norm(vec(inp, k1, "a_W") - vec(inp, row, "a_W")))
    return err, bound, float(ev.max_abs)


def test_replaying_the_exact_controls_keeps_the_path(runs, helix_csv):
    """Open loop from sample 6's exact state with its exact commands held for dt: JSBSim's acceleration is the
    path's at the start (residual <= 1e-9 g0), so the position after dt departs from the path only by the change
    of the commands and attitude over the step: O(dt^2) in position. Measured: see the assert's comment."""
    df, _ = runs[100]
    err, bound, start_residual = replay_error(df, helix_csv, row=6, dt_s=1.0)
    assert start_residual <= 1e-9
    # measured on c172x (21-sample helix, dt 1 s): 1.5e-3 m/s against the first-order bound 0.35 m/s
    assert err <= bound


def test_bad_input_is_one_line_exit_2(helix_csv, ifd_cli, tmp_path):
    out = tmp_path / "o.csv"
    r = ifd_cli("trajectory", "--aircraft", "paper-2kg", "--exact", "--input", str(helix_csv), "--output", str(out))
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "JSBSim aircraft" in r.stderr
    bad = tmp_path / "bad.csv"
    df = pd.read_csv(helix_csv).drop(columns=["p_W_z"])
    df.to_csv(bad, index=False)
    r = ifd_cli("trajectory", "--aircraft", "jsbsim:c172x", "--exact", "--input", str(bad), "--output", str(out))
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "p_W_z" in r.stderr
    assert not out.exists()


def test_a_path_that_leaves_the_atmosphere_is_refused(ifd_cli, tmp_path):
    """A dive whose altitude (the identification's 1000 m plus p_W_z - p_W_z[0]) goes below -400 m at row 9: one
    line naming the row, exit 2, nothing written, also when the row lies in a later chunk than the first. Without
    the check JSBSim's residual there moved between two evaluations and the rows read 'FCS not at rest'."""
    t = np.arange(0.0, 12.0)
    vz = -200.0  # W is North-West-Up: 200 m/s down, at 50 m/s ahead
    rows = np.column_stack([t, 50.0 * t, 0 * t, vz * t, 50.0 + 0 * t, 0 * t, vz + 0 * t, 0 * t, 0 * t, 0 * t])
    src = tmp_path / "dive.csv"
    pd.DataFrame(rows, columns=["t"] + [f"{q}_W_{a}" for q in "pva" for a in "xyz"]).to_csv(src, index=False)
    out = tmp_path / "o.csv"
    for chunk in ("20000", "3"):
        r = ifd_cli("trajectory", "--aircraft", "jsbsim:c172x", "--exact", "--input", str(src), "--output", str(out),
                    "--chunk-rows", chunk)
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
        assert "row 9:" in r.stderr and "altitude" in r.stderr and "got -600" in r.stderr
        assert not out.exists()


def test_an_external_moment_is_the_force_at_its_point(tmp_path):
    """``tau_ext_B`` columns: a straight level path with a force ``f`` at the CG and the moment ``r x f`` flies the
    exact trim of the same force applied at ``r`` (the residual's own lever arm): the two codes agree to 1e-9."""
    V, f_W, r_B = 50.0, np.array([0.0, 150.0, -250.0]), np.array([0.4, 1.5, 0.3])
    with exact_setup("jsbsim:c172x") as setup:
        model = setup.model
        ref, at_cg = (solve(model, q, closed_form(setup.ident, q, setup.maps, model.fa.n_engines).values)
                      for q in (Requirement(altitude_m=model.cond.altitude_m, v_W=(V, 0.0, 0.0), f_ext_W=f_W, r_ext_B=r)
                                for r in (r_B, np.zeros(3))))
    assert ref.converged and at_cg.converged
    # the lever arm matters: the force at the CG needs other surfaces (the detector below has something to find)
    assert abs(ref.values["aileron"] - at_cg.values["aileron"]) > 1e-3
    tau_B = np.cross(r_B, exact_path.attitude_W_B(ref.requirement.v_air_W, ref.values).T @ f_W)  # FLU
    t = np.linspace(0.0, 4.0, 5)
    cols = {"p_W": np.column_stack([V * t, 0 * t, 0 * t]), "v_W": np.tile([V, 0.0, 0.0], (5, 1)),
            "a_W": np.zeros((5, 3)), "f_ext_W": np.tile(f_W, (5, 1)), "tau_ext_B": np.tile(tau_B, (5, 1))}
    df = exact_trajectory(tmp_path, "moment", t, cols)
    assert df["exact_converged"].all() and (df["exact_max_residual"] <= 1e-9).all()
    cols = {"alpha": "exact_alpha_rad", "beta": "exact_beta_rad", "mu": "exact_mu_rad", "throttle": "exact_throttle",
            "elevator": "exact_elevator_cmd", "aileron": "exact_aileron_cmd", "rudder": "exact_rudder_cmd"}
    for k, c in cols.items():  # measured: within 2e-10 (the rudder), the lever arm's effect 2.6e-2 (the aileron)
        np.testing.assert_allclose(df[c], ref.values[k], rtol=0, atol=1e-9, err_msg=k)


def test_a_tethered_circle_path_within_1e9(tmp_path):
    """The tethered circle as a path (r = 300 m, L = 400 m, 50 m/s, 300 N toward the anchor, with its rates): every
    sample of the exact inverse within 1e-9 (measured 9.4e-12), the tether pulling in the exact solve too."""
    r, L, V, T = 300.0, 400.0, 50.0, 300.0
    tr = helix(np.linspace(0.0, 8.0, 9), radius=r, speed=V, climb=0.0, z0=0.0)
    anchor = np.array([0.0, 0.0, -np.sqrt(L ** 2 - r ** 2)])
    cols = {"p_W": tr.p_W, "v_W": tr.v_W, "a_W": tr.a_W, "j_W": tr.j_W, "s_W": tr.s_W,
            "f_ext_W": T * (anchor - tr.p_W) / L, "f_ext_dot_W": -T * tr.v_W / L, "f_ext_ddot_W": -T * tr.a_W / L}
    df = exact_trajectory(tmp_path, "tether", tr.t, cols)
    assert df["exact_converged"].all() and (df["exact_max_residual"] <= 1e-9).all()
    # the tether's inward pull carries part of the turn: the bank is shallower than the free turn's, atan(V^2 / g r)
    # (measured 39.5 deg against 40.3 deg)
    assert (np.abs(df["exact_phi_rad"]) < np.arctan(V ** 2 / (9.81 * r)) - 0.005).all()


def test_the_path_solver_refreshes_a_wrong_jacobian_and_hands_a_limit_to_the_trim_solver():
    """:func:`solve_near` from a start near the answer: with the true Jacobian it converges in Newton steps
    without differencing; with one three times too large its steps cut the residual only by 2/3, so it differences
    a fresh one (``jacobians == 1``) and converges; a required throttle beyond 1 is reported by the trim's solver."""
    model = ExactModel(ForeignAircraft("c172x"), Condition(50.0, 1000.0))
    req = trajectory_sample(1000.0, [50.0, 0.0, 0.0], [0.0, 0.0, 0.0], np.eye(3), [0.0] * 3, [0.0] * 3)
    ref = solve(model, req, NEUTRAL)
    assert ref.converged
    x = start_vector(model, req, ref.values)
    J = jacobian_at(model, req, x, model.evaluate(req, x, settle=True), model.free_names(req))  # at the answer
    near = {**ref.values, "alpha": ref.values["alpha"] + 1e-4, "elevator": ref.values["elevator"] - 1e-3}
    good = solve_near(model, req, near, J)
    assert good.converged and good.jacobians == 0 and good.evaluations <= 4  # measured: 3 (the start, two steps)
    wrong = solve_near(model, req, near, 3.0 * J)
    assert wrong.converged and wrong.jacobians == 1 and wrong.max_residual <= 1e-9  # measured: 10 evaluations
    for k in ("alpha", "throttle", "elevator"):  # the same answer, to what the tolerance leaves of it
        assert abs(good.values[k] - ref.values[k]) <= 1e-8 and abs(wrong.values[k] - ref.values[k]) <= 1e-8
    climb = trajectory_sample(1000.0, [50.0, 0.0, 15.0], [0.0, 0.0, 0.0], np.eye(3), [0.0] * 3, [0.0] * 3)
    steep = solve_near(model, climb, ref.values, J)  # 17 deg at 52 m/s: beyond full power
    assert not steep.converged and steep.reason.startswith("a control at its limit: the throttle")
