"""The exact inverse along a helix and along the tethered circle on shipped aircraft other than c172x (whose path
tests are in test_exact_path.py): a light single and an airliner, every sample within the exact trim's tolerance
and the attitude <-> rate sweeps settled (the last sweep's change of the unknowns at most 1e-9 of their scale)."""
from __future__ import annotations

import numpy as np
import pytest

from exact_runs import exact_trajectory
from ifd.jsbsim.exact.solver import TOL
from ifd.paths.analytic import helix

pytestmark = pytest.mark.jsbsim


@pytest.mark.parametrize("spec, radius_m, speed_mps", [("jsbsim:J3Cub", 300.0, 35.0), ("jsbsim:737", 6000.0, 180.0)])
def test_a_helix_within_the_tolerance_at_every_sample(tmp_path, spec, radius_m, speed_mps):
    """Five samples 1 s apart of a helix climbing at 1 m/s (measured: largest residuals 2.3e-11 and 2.9e-13, the last
    sweep's change 0 on both; the Euler roll 22.59 deg against atan(V^2 / (g r)) = 22.60 deg on J3Cub, 29.07 against
    28.83 deg on the 737)."""
    tr = helix(np.linspace(0.0, 4.0, 5), radius=radius_m, speed=speed_mps, climb=1.0, z0=0.0)
    cols = {"p_W": tr.p_W, "v_W": tr.v_W, "a_W": tr.a_W, "j_W": tr.j_W, "s_W": tr.s_W}
    df = exact_trajectory(tmp_path, "helix", tr.t, cols, spec=spec)
    assert df["exact_converged"].all(), df["exact_reason"].tolist()
    assert (df["exact_max_residual"] <= TOL).all(), df["exact_max_residual"].max()
    assert (df["exact_last_sweep_change"] <= 1e-9).all(), df["exact_last_sweep_change"].max()
    # the bank of the steady turn, atan(V^2 / (g r)) to first order: the answer is the turn flown, not a level trim
    bank = np.arctan(speed_mps ** 2 / (9.81 * radius_m))
    assert np.allclose(np.abs(df["exact_phi_rad"]), bank, atol=0.05 * bank + 0.01), (df["exact_phi_rad"], bank)


@pytest.mark.parametrize("spec, L_m, r_m, speed_mps, tension_N", [("jsbsim:J3Cub", 300.0, 200.0, 35.0, 200.0),
                                                                  ("jsbsim:737", 6000.0, 4000.0, 180.0, 3000.0)])
def test_a_tethered_circle_within_the_tolerance_at_every_sample(tmp_path, spec, L_m, r_m, speed_mps, tension_N):
    """The tethered circle as a path (the tether's pull toward the anchor and its rates as external-force columns),
    five samples 1 s apart: every sample within 1e-9, and the tether carrying part of the turn: the roll is shallower
    than on the same circle flown free (measured: largest residuals 8.2e-11 and 1.5e-12; the roll 29.86 against
    32.01 deg on J3Cub, 39.61 against 39.88 deg on the 737)."""
    tr = helix(np.linspace(0.0, 4.0, 5), radius=r_m, speed=speed_mps, climb=0.0, z0=0.0)
    anchor = np.array([0.0, 0.0, -np.sqrt(L_m ** 2 - r_m ** 2)])
    cols = {"p_W": tr.p_W, "v_W": tr.v_W, "a_W": tr.a_W, "j_W": tr.j_W, "s_W": tr.s_W,
            "f_ext_W": tension_N * (anchor - tr.p_W) / L_m, "f_ext_dot_W": -tension_N * tr.v_W / L_m,
            "f_ext_ddot_W": -tension_N * tr.a_W / L_m}
    df = exact_trajectory(tmp_path, "tether", tr.t, cols, spec=spec)
    assert df["exact_converged"].all(), df["exact_reason"].tolist()
    assert (df["exact_max_residual"] <= TOL).all(), df["exact_max_residual"].max()
    free = exact_trajectory(tmp_path, "free", tr.t, {k: cols[k] for k in ("p_W", "v_W", "a_W", "j_W", "s_W")},
                            spec=spec)
    assert free["exact_converged"].all()
    assert (np.abs(df["exact_phi_rad"]) < np.abs(free["exact_phi_rad"]) - 1e-5).all(), (df["exact_phi_rad"],
                                                                                       free["exact_phi_rad"])
