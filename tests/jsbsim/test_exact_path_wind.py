"""``ifd trajectory --aircraft jsbsim:NAME --exact`` in a steady wind (the ``w_W_*`` columns of the trajectory file):
a straight level path flown at ground speed ``V - w`` into a head wind ``w`` (and at ``V + w`` with a tail wind)
is, to the air, the calm air's straight level flight at airspeed V, so the exact attitude, throttle and commands
on the stock c172x are the calm run's, to what a residual within the tolerance leaves of them."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from exact_runs import exact_trajectory
from ifd.jsbsim.exact.motions import level
from ifd.jsbsim.exact.residual import ExactModel
from ifd.jsbsim.exact.seed import NEUTRAL
from ifd.jsbsim.exact.solver import solve
from ifd.jsbsim.stock.probe import Condition
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft
from ifd.paths.analytic import straight

pytestmark = pytest.mark.jsbsim

V_AIR_MPS, WIND_MPS, N, SPAN_S = 50.0, 5.0, 5, 4.0
RESIDUALS = tuple(f"exact_residual_{a}" for a in ("udot", "vdot", "wdot", "pdot", "qdot", "rdot"))
COLUMN = {"alpha": "exact_alpha_rad", "mu": "exact_mu_rad", "throttle": "exact_throttle",
          "elevator": "exact_elevator_cmd", "aileron": "exact_aileron_cmd", "rudder": "exact_rudder_cmd"}


def run(tmp_path, name: str, ground_mps: float, wind_north_mps: float) -> pd.DataFrame:
    tr = straight(np.linspace(0.0, SPAN_S, N), speed=ground_mps, climb=0.0, z0=0.0)
    cols = {"p_W": tr.p_W, "v_W": tr.v_W, "a_W": tr.a_W, "j_W": tr.j_W, "s_W": tr.s_W,
            "w_W": np.tile([wind_north_mps, 0.0, 0.0], (N, 1))}
    return exact_trajectory(tmp_path, name, tr.t, cols)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("wind")
    # W = North-West-Up; the wind is the air's velocity over the ground: a head wind on a northward path blows south
    return {"calm": run(d, "calm", V_AIR_MPS, 0.0), "head": run(d, "head", V_AIR_MPS - WIND_MPS, -WIND_MPS),
            "tail": run(d, "tail", V_AIR_MPS + WIND_MPS, WIND_MPS)}


@pytest.fixture(scope="module")
def inverse_jacobian():
    """|J^-1| of the calm level trim at the airspeed (c172x, 50 m/s, 1000 m), its columns the free unknowns: how far
    an answer may sit from the root for a given residual (first order)."""
    with ForeignAircraft("c172x") as fa:
        model = ExactModel(fa, Condition(V_AIR_MPS, 1000.0))
        req = level(V_AIR_MPS, 1000.0)
        ex = solve(model, req, NEUTRAL)
    assert ex.converged
    return ex.free, np.abs(np.linalg.inv(ex.jacobian))


@pytest.mark.parametrize("case", ["head", "tail"])
def test_a_steady_wind_flies_the_calm_airs_controls_at_the_airspeed(runs, case, inverse_jacobian):
    calm, windy = runs["calm"], runs[case]
    for df in (calm, windy):
        assert df["exact_converged"].all() and (df["exact_max_residual"] <= 1e-9).all()
    # the ground speeds differ by 10 m/s, the air sees the same flight (JSBSim's forces and moments depend on the air's
    # velocity only): the two answers are one root, each off it by what its residual leaves, |J^-1| (|r_calm| +
    # |r_wind|) to first order; a factor 3 covers the Jacobian's change between 1000 m and the path's altitude
    # (measured: 2.4e-10 in the throttle against a band of 1.2e-9, 4.7e-13 rad in alpha against 2.6e-12; the ground
    # speed alone moves them by more than 1e-3)
    free, Jinv = inverse_jacobian
    r = np.abs(calm[list(RESIDUALS)].to_numpy()) + np.abs(windy[list(RESIDUALS)].to_numpy())
    band = 3.0 * r @ Jinv.T + 1e-13  # (samples, free unknowns)
    for j, name in enumerate(free):
        col = COLUMN[name]
        diff = np.abs(windy[col].to_numpy() - calm[col].to_numpy())
        assert (diff <= band[:, j]).all(), (name, diff.max(), band[:, j].min())
    # beta is held at 0 by both, theta and phi follow alpha and mu on a level path
    assert np.abs(windy["exact_beta_rad"] - calm["exact_beta_rad"]).max() <= 1e-15
    for col, name in (("exact_theta_rad", "alpha"), ("exact_phi_rad", "mu")):
        assert (np.abs(windy[col] - calm[col]).to_numpy() <= band[:, free.index(name)]).all(), col


def test_the_ground_speed_alone_is_another_flight(runs, tmp_path):
    """The detector fires: the head-wind path's ground speed (45 m/s) flown in calm air needs more alpha and
    another throttle than the head-wind run, by far more than the agreement above."""
    slow = run(tmp_path, "slow", V_AIR_MPS - WIND_MPS, 0.0)
    head = runs["head"]
    assert slow["exact_converged"].all()
    assert (slow["exact_alpha_rad"] - head["exact_alpha_rad"]).min() > 1e-3
    assert np.abs(slow["exact_throttle"] - head["exact_throttle"]).min() > 1e-3
