"""Flying the unmodified JSBSim aircraft (ifd.jsbsim.fly.stock_flight): the exact feed-forward against the closed-form
and none, on c172x, short flights only; the wind in the exact model; the command line's refusals."""
import json
import math

import numpy as np
import pandas as pd
import pytest

from ifd.cli import main
from ifd.jsbsim.exact import motions
from ifd.jsbsim.exact.seed import NEUTRAL
from ifd.jsbsim.exact.solver import TOL, solve
from ifd.jsbsim.exact.residual import ExactModel
from ifd.jsbsim.fly import stock_flight
from ifd.jsbsim.fly.stock_flight import fly_stock
from ifd.jsbsim.stock.probe import Condition
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft
from ifd.paths.shapes import Helix, Parallel, Tether

pytestmark = pytest.mark.jsbsim


def test_the_exact_feedforward_tracks_better_than_the_closed_form_and_tenfold_better_than_none():
    """A twentieth of the tethered circle (300 m on 400 m at 500 N, 50 m/s, about 1.9 s): the exact feed-forward's
    every sample converged within the exact trim's tolerance, and its RMS position error is below the closed-form
    feed-forward's (measured 0.015 m against 0.51 m) and at most 1/10 of feedback only's (3.0 m)."""
    circle = Parallel(L=400.0, radius_m=300.0, speed_mps=50.0, tether=Tether(500.0))
    res = fly_stock("jsbsim:c172x", circle, laps=0.05)
    e = res.exact
    assert bool(e.converged.all()) and float(e.max_residual.max()) <= TOL
    rms = {k: f.total.rms_position_error_m for k, f in res.flights.items()}
    assert all(f.stop_reason == "completed" for f in res.flights.values())
    assert rms["exact"] < rms["closed-form"] and rms["exact"] <= 0.1 * rms["none"], rms
    d = res.to_summary()
    assert set(d["flights"]) == {"exact", "closed-form", "none"}
    for f in d["flights"].values():
        assert {"rms_position_error_m", "max_position_error_m", "saturation_fraction"} <= set(f)
    assert math.isclose(d["rms_ratio_exact_over_none"], rms["exact"] / rms["none"], rel_tol=1e-12)
    json.dumps(d, allow_nan=False)


def test_the_exact_model_flies_the_wind():
    """A 3 m/s tail wind at 45 m/s ground speed is the calm 42 m/s trim (the same air velocity; an independent
    solve): alpha and throttle agree to 1e-8."""
    model = ExactModel(ForeignAircraft("c172x"), Condition(50.0, 1000.0))
    flat = dict(a_W=[0, 0, 0], R_W_B=np.eye(3), omega_B=[0, 0, 0], omega_dot_B=[0, 0, 0])
    windy = solve(model, motions.trajectory_sample(1000.0, v_W=[45, 0, 0], wind_W=[3, 0, 0], **flat), NEUTRAL)
    calm = solve(model, motions.trajectory_sample(1000.0, v_W=[42, 0, 0], **flat), NEUTRAL)
    assert windy.converged and calm.converged
    assert abs(windy.values["alpha"] - calm.values["alpha"]) <= 1e-8
    assert abs(windy.values["throttle"] - calm.values["throttle"]) <= 1e-8
    assert abs(windy.evaluation.alpha_jsbsim_rad - windy.values["alpha"]) <= 1e-9  # JSBSim's own flow angle


@pytest.mark.parametrize("argv, needle", [
    (["--open-loop"], "--open-loop: not with a jsbsim: aircraft"),
    (["--mismatch", "mass=0.1"], "--mismatch: not with a jsbsim: aircraft"),
    (["--out", "x"], "--out: not with a jsbsim: aircraft"),
])
def test_options_a_stock_flight_does_not_take_are_one_line_exit_2(capsys, argv, needle):
    code = main(["fly", "--aircraft", "jsbsim:c172x"] + argv)
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1 and needle in err


def test_an_unknown_stock_aircraft_is_one_line_exit_2(capsys):
    code = main(["fly", "--aircraft", "jsbsim:c999", "--path", "helix"])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1 and "c999" in err


def test_an_infeasible_stock_flight_exits_1_unless_allowed(capsys):
    """The closed-form IFD on the identified model finds a 60 m helix at 50 m/s beyond c172x's (a 77 deg bank):
    exit 1 with the share and the reasons, nothing flown; --allow-infeasible flies it, its JSON leading with
    the infeasible share."""
    argv = ["fly", "--aircraft", "jsbsim:c172x", "--path", "helix", "--radius", "60", "--revolutions", "0.01"]
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 1 and out == "" and err.count("\n") == 1 and "infeasible at" in err and "nothing flown" in err
    code = main(argv + ["--allow-infeasible", "--json"])
    out, err = capsys.readouterr()
    d = json.loads(out)
    assert list(d)[:3] == ["infeasible_fraction", "infeasible_reasons", "flown_samples"] and d["infeasible_fraction"] > 0


def test_a_path_the_exact_inverse_cannot_trim_exits_1_unless_allowed(capsys):
    """pa28's 400 m helix at 50 m/s in a 3 m/s wind: the closed form on the identified model finds it feasible, but
    a constant ground speed in wind needs air-relative acceleration (here +0.37 m/s^2 along the airflow at the
    start), beyond the unmodified aircraft's full throttle (its governed propeller). Exit 1 naming the share and
    the categories, nothing flown; --allow-infeasible flies it, the JSON leading with that share."""
    argv = ["fly", "--aircraft", "jsbsim:pa28@50,1000", "--path", "helix", "--wind", "3", "--revolutions", "0.02"]
    code = main(argv)
    out, err = capsys.readouterr()
    lines = [ln for ln in err.splitlines() if not ln.startswith("ifd fly: ") or "error" in ln]
    assert code == 1 and out == "" and len(lines) == 1, err
    assert "the exact inverse on the unmodified aircraft finds no trim within 1e-09 at" in lines[0]
    assert "throttle at 1 at" in lines[0] and "nothing flown" in lines[0]
    code = main(argv + ["--allow-infeasible", "--json"])
    d = json.loads(capsys.readouterr()[0])
    assert code == 0 and d["feasible_fraction"] == 1.0 and list(d)[:2] == ["exact_unsolved_fraction",
                                                                         "exact_unsolved_by_category"]
    assert d["exact_unsolved_fraction"] > 0.5 and d["exact_unsolved_by_category"]["throttle at 1"] > 0
    assert sum(d["exact_unsolved_by_category"].values()) == d["exact_feedforward"]["samples"] - \
        d["exact_feedforward"]["converged"]


def test_a_trajectory_csv_is_flown_on_the_stock_aircraft(capsys, tmp_path):
    """One second of a descending helix (r = 400 m, 50 m/s) as a CSV with jerk and snap, flown on c172x: the three
    flights and the exact feed-forward's RMS below the closed-form's (measured 6 s of the same path: 0.24 against
    3.8 m)."""
    h = Helix(radius_m=400.0, speed_mps=50.0, climb_mps=-1.0, z0_m=0.0)
    t = np.arange(0.0, 1.0001, 0.25)
    s = h.sample(t)
    cols = {"t": t}
    for q in ("p_W", "v_W", "a_W", "j_W", "s_W"):
        for k, ax in enumerate("xyz"):
            cols[f"{q}_{ax}"] = getattr(s, q)[:, k]
    f = tmp_path / "helix.csv"
    pd.DataFrame(cols).to_csv(f, index=False)
    code = main(["fly", "--aircraft", "jsbsim:c172x", "--path", str(f), "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    d = json.loads(out)
    assert d["path"]["interpolation"] == "nonic (p, v, a, jerk, snap)"
    rms = {k: v["rms_position_error_m"] for k, v in d["flights"].items()}
    assert rms["exact"] < rms["closed-form"], rms


def test_a_constant_speed_propeller_is_flown_with_its_governor(monkeypatch):
    """pa28 (constant-speed propeller) on 3 % of a level helix (r = 600 m, 50 m/s, about 2.3 s). The plant keeps its
    governor working, as the exact model does: every flight starts with the propeller in constant-speed mode at the
    lever's RPM (the governor at rest), the exact feed-forward converged at every sample, and it tracks better than
    the closed form, identified with the blade frozen (measured 0.39 m against 0.43 m; feedback only 1.66 m)."""
    starts = []
    write_ic = stock_flight._write_ic

    def spy(tc, *args):
        write_ic(tc, *args)
        steady = args[-1]
        for g in steady.governors:
            base = f"propulsion/engine[{g.engine}]"
            starts.append((tc.fa.get(f"{base}/constant-speed-mode"), tc.fa.get(f"{base}/propeller-rpm"), g.rpm_req))

    monkeypatch.setattr(stock_flight, "_write_ic", spy)
    res = fly_stock("jsbsim:pa28@50,1000", Helix(radius_m=600.0, speed_mps=50.0, climb_mps=0.0, z0_m=0.0), laps=0.03)
    assert len(starts) == 3  # one governed engine, three flights
    for mode, rpm, rpm_req in starts:
        assert mode == 1.0 and abs(rpm - rpm_req) <= 1e-9 * rpm_req, (mode, rpm, rpm_req)
    e = res.exact
    assert bool(e.converged.all()) and float(e.max_residual.max()) <= TOL
    assert all(f.stop_reason == "completed" for f in res.flights.values())
    rms = {k: f.total.rms_position_error_m for k, f in res.flights.items()}
    assert rms["exact"] < rms["closed-form"] < rms["none"], rms
