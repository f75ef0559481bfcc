"""Physical bounds, the same on every path (held-out hostile round 3): a CLI option, a case-file key, a sweep grid's
values, a ``jsbsim:NAME@V,H`` condition and a sampled path's columns are all checked through the one table of
:mod:`ifd.io.limits`; each refusal is one line naming the option or key, the bound and the value, exit 2, nothing
written (the contract and sandbox of tests/contracts/test_hostile.py). One aircraft resolver: ``jsbsim:NAME`` in a sweep grid
as in every other ``--aircraft``.
"""
from __future__ import annotations

import argparse
import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ifd import cli
from ifd.cli import main
from ifd.io.limits import LIMITS, PARAMETERS, LimitError
from ifd.jsbsim.stock.identify import check_condition
from ifd.jsbsim.stock.probe import Condition
from ifd.report.case import BOUNDS, CaseError, parse_case
from ifd.sweep.grid import NUMERIC, GridError, parse_grid
from refusals import case_refusal
from test_hostile import assert_refused, make_box

CIRCLE = ["--aircraft", "paper-2kg", "--tether-length", "20", "--radius", "18.544", "--speed", "11.7",
          "--tension", "13"]
REPORT = ["report", "--case", "c.toml", "--out", "r"]
SWEEP = ["sweep", "--out", "o", "--workers", "0", "--grid"]


@pytest.fixture
def box(tmp_path, monkeypatch):
    b = make_box(tmp_path)
    monkeypatch.chdir(b)
    return b


def _write(name, text):
    return lambda b: (b / name).write_text(text)


def _path_csv(edit):
    """A sampled-path CSV (the sandbox's helix, jerk columns dropped) with ``edit(frame)`` applied."""
    def setup(b):
        df = pd.read_csv(b / "traj.csv").drop(columns=["j_W_x", "j_W_y", "j_W_z"])
        edit(df)
        df.to_csv(b / "bad.csv", index=False)
    return setup


def _set(col, value, row=3):
    def edit(df):
        df.loc[row, col] = value
    return edit


# (id, argv, setup or None, a phrase the one stderr line must contain)
CASES = [
    # --- exit 1 with nothing said, or accepted silently
    ("chk-speed-zero", ["check", "--speed", "0"], None, "--speed: must be a number in [1, 1000] m/s"),
    ("chk-speed-negative", ["check", "--speed", "-5"], None, "got -5"),
    ("chk-colatitude-zero", ["check", "--colatitude-deg", "0"], None, "--colatitude-deg: must be a number in [0.01, 90]"),
    ("chk-tether-1e308", ["check", "--tether-length", "1e308"], None, "--tether-length: must be a number in [0.1, 10000]"),
    ("ex-speed-zero", ["existence", "--polar", "flat-plate", "--speed", "0"], None, "--speed: must be a number"),
    # --- hangs and work beyond bounds
    ("chk-revolutions-1e9", ["check", "--revolutions", "1e9"], None, "--revolutions: must be a number in [0, 1000]"),
    ("chk-points-1e8", ["check", "--points", "100000000"], None, "--points: must be a whole number in [1, 3600]"),
    ("chk-steps-huge", ["check", "--tether-length", "10000", "--radius", "10000", "--speed", "1", "--revolutions",
                        "1000"], None, "control steps"),
    # --- case files: the same bounds as the options
    ("case-geometry-1e308", REPORT, _write("c.toml", "[geometry]\ntether_length_m = 1e308\n"),
     "[geometry] tether_length_m must be a number in [0.1, 10000] m"),
    ("case-radius-1e308", REPORT, _write("c.toml", "[geometry]\nradius_m = 1e308\n"), "radius_m must be"),
    ("case-speed-1e-300", REPORT, _write("c.toml", "[flight]\nspeed_mps = 1e-300\n"), "got 1e-300"),
    ("case-points-beyond-2-63", REPORT, _write("c.toml", "[checks]\njsbsim_points = 100000000000000000000\n"),
     "jsbsim_points must be a whole number in [1, 3600]"),
    ("case-points-1e9", REPORT, _write("c.toml", "[checks]\njsbsim_points = 1000000000\n"),
     "jsbsim_points must be a whole number in [1, 3600]"),
    ("case-revolutions-1e9", REPORT, _write("c.toml", "[checks]\nflight_revolutions = 1000000000\n"),
     "flight_revolutions must be a number in [0.01, 1000]"),
    ("case-flight-steps-huge", REPORT, _write("c.toml", "[geometry]\ntether_length_m = 10000.0\nradius_m = 10000.0\n"
                                              "[flight]\nspeed_mps = 1.0\n[checks]\nflight_revolutions = 1000\n"),
     "[checks] flight_revolutions: 3.02e+10 control steps"),
    ("case-tension-list-1e308", REPORT, _write("c.toml", "[sweep]\ntension_N = [10.0, 1e308]\n"), "tension_N"),
    ("case-tension-range-huge-int", REPORT,
     _write("c.toml", "[sweep]\ntension_N = { start = 1, stop = 100000000000000000000000, step = 1 }\n"),
     "tension_N start and stop must be"),
    ("case-rho-tiny", REPORT, _write("c.toml", "[flight]\nrho_kgm3 = 1e-300\n"), "rho_kgm3 must be a number in [0.01, 5]"),
    ("case-tolerance-huge", REPORT, _write("c.toml", "[tolerances]\ninverse_forward_rel = 1e300\n"),
     "inverse_forward_rel must be a number in [0, 1000]"),
    ("case-height-is-length", REPORT, _write("c.toml", "[geometry]\ntether_length_m = 20.0\nheight_m = 20.0\n"),
     "height_m"),
    ("chk-tolerances-huge", ["check", "--tolerances", "t.toml"], _write("t.toml", "jsbsim_force_residual_rel = 1e300\n"),
     "jsbsim_force_residual_rel must be"),
    # --- sweep: laps below one control step, grid values, its counts
    ("sweep-fly-laps-below-a-step", SWEEP + ["speed_mps=100, radius_m=0.5", "--fly-laps", "0.01"], None,
     "--fly-laps on the grid's circle of radius 0.5 m at 100 m/s: 0.0377 control steps"),
    ("sweep-fly-laps-tiny", SWEEP + ["speed_mps=10", "--fly-laps", "1e-300"], None,
     "--fly-laps (0 for none) must be a number in [0.01, 1000]"),
    ("case-fly-laps-tiny", REPORT, _write("c.toml", "[fly]\ncircle_revolutions = 1e-300\n"),
     "circle_revolutions must be a number in [0.01, 1000]"),
    ("chk-revolutions-tiny", ["check", "--revolutions", "1e-300"], None, "control steps"),
    ("sweep-fly-laps-slow-big-circle", SWEEP + ["speed_mps=1:2/2, tether_length_m=10000, radius_m=10000",
                                                "--fly-laps", "1000"], None, "control steps"),
    ("sweep-grid-speed-zero", SWEEP + ["speed_mps=0:10/3"], None, "--grid speed_mps: every value must be"),
    ("sweep-grid-tension-1e308", SWEEP + ["tension_N=1e308"], None, "--grid tension_N: every value must be"),
    ("sweep-grid-colatitude-zero", SWEEP + ["colatitude_deg=0|30"], None, "--grid colatitude_deg"),
    ("sweep-grid-lhs-rho", SWEEP + ["rho_kgm3=0.5:50", "--method", "lhs", "--samples", "3"], None,
     "--grid rho_kgm3: every value must be"),
    ("sweep-jsbsim-points-1e9", SWEEP + ["speed_mps=10", "--jsbsim-points", "1000000000"], None,
     "--jsbsim-points (0 for none) must be a whole number in [1, 3600]"),
    ("sweep-chunk-size-zero", SWEEP + ["speed_mps=10", "--chunk-size", "0"], None, "--chunk-size: must be"),
    ("sweep-samples-huge", SWEEP + ["speed_mps=8:9", "--method", "lhs", "--samples", "100000000000"], None,
     "--samples: must be"),
    # --- the identification condition: one rule on every path that identifies
    ("par-jsbsim-below-sea", ["parallel", "--aircraft", "jsbsim:c172x@50,-5000"] + CIRCLE[2:], None,
     "the identification altitude must be a number in [-400, 30000] m"),
    ("par-jsbsim-speed-zero", ["parallel", "--aircraft", "jsbsim:c172x@0,1000"] + CIRCLE[2:], None,
     "the identification airspeed must be"),
    ("chk-jsbsim-too-high", ["check", "--aircraft", "jsbsim:c172x@50,1e6"], None, "identification altitude"),
    ("traj-jsbsim-below-sea", ["trajectory", "--aircraft", "jsbsim:c172x@50,-5000", "--input", "traj.csv",
                               "--output", "o.csv"], None, "identification altitude"),
    ("sweep-jsbsim-below-sea", SWEEP + ["aircraft=jsbsim:c172x@50,-5000"], None, "identification altitude"),
    ("imp-altitude-below-sea", ["aircraft", "import-jsbsim", "c172x", "--speed-mps", "50", "--altitude-m", "-5000"],
     None, "--altitude-m: must be a number in [-400, 30000] m"),
    ("tc-flaps-two", ["trim-compare", "--jsbsim-aircraft", "c172x", "--speed-mps", "50", "--altitude-m", "1000",
                      "--flaps", "2"], None, "--flaps: must be a number in [0, 1]"),
    ("tc-climb-45", ["trim-compare", "--jsbsim-aircraft", "c172x", "--speed-mps", "50", "--altitude-m", "1000",
                     "--climb-deg", "45"], None, "--climb-deg: must be"),
    # --- sampled paths: positions, velocities, accelerations (the one reader of path CSVs)
    ("fly-path-positions-1e12", ["fly", "--path", "bad.csv"], _path_csv(_set("p_W_x", 1e12)),
     "column p_W_x at row 4 must be a number in [-100000, 100000] m"),
    ("fly-path-speed-1e9", ["fly", "--path", "bad.csv"], _path_csv(_set("v_W_y", -1e9, row=0)), "column v_W_y at row 1"),
    ("fly-path-accel-1e9", ["fly", "--path", "bad.csv"], _path_csv(_set("a_W_z", 1e9)), "column a_W_z"),
    ("traj-positions-1e12", ["trajectory", "--aircraft", "paper-2kg", "--input", "bad.csv", "--output", "o.csv"],
     _path_csv(_set("p_W_z", 1e12)), "column p_W_z at row 4"),
    ("traj-time-1e300", ["trajectory", "--aircraft", "paper-2kg", "--input", "bad.csv", "--output", "o.csv"],
     _path_csv(lambda df: df.__setitem__("t", df["t"] * 1e299)), "column t at row 2"),
    # --- siblings: every numeric option of fly, parallel, existence
    ("fly-speed-zero", ["fly", "--speed", "0"], None, "--speed: must be"),
    ("fly-mismatch-huge", ["fly", "--mismatch", "mass=1e9"], None, "--mismatch: mass must be a number in (-1, 10]"),
    ("fly-turbulence-huge", ["fly", "--turbulence", "1e9"], None, "--turbulence must be a number in [-100, 100]"),
    ("fly-wind-1e308", ["fly", "--wind", "1e308"], None, "--wind: must be"),
    ("fly-shear-two", ["fly", "--shear-exponent", "2"], None, "--shear-exponent: must be"),
    ("fly-width-zero", ["fly", "--path", "figure-eight", "--width-deg", "0"], None, "--width-deg: must be"),
    ("fly-stiffness-negative", ["fly", "--tether-stiffness", "-1"], None, "--tether-stiffness: must be"),
    ("par-rho-1e-300", ["parallel"] + CIRCLE + ["--rho", "1e-300"], None, "--rho: must be"),
    ("par-g-1e308", ["parallel"] + CIRCLE + ["--g", "1e308"], None, "--g: must be"),
    ("par-tension-1e300", ["parallel"] + CIRCLE[:-1] + ["1e300"], None, "--tension: must be a number in [-1e+06, 1e+06]"),
    ("par-sweep-speed-from-zero", ["parallel"] + CIRCLE + ["--sweep", "speed=0:10:1"], None,
     "--sweep speed: every value must be"),
    ("par-sweep-length-huge", ["parallel", "--aircraft", "paper-2kg", "--tether-length", "20", "--speed", "11",
                               "--tension", "3", "--sweep", "tether-length=10:1e6:1e5"], None,
     "--sweep tether-length: every value must be"),
    ("ex-mass-1e308", ["existence", "--polar", "flat-plate", "--mass", "1e308"], None, "--mass: must be"),
    ("ex-area-zero", ["existence", "--polar", "flat-plate", "--area", "0"], None, "--area: must be"),
    ("ex-rho-zero", ["existence", "--polar", "flat-plate", "--rho", "0"], None, "--rho: must be"),
    ("ex-accel-huge", ["existence", "--polar", "flat-plate", "--accel", "0", "1e9"], None, "--accel: must be"),
    ("chk-anchor-1e308", ["check", "--anchor-height", "1e308"], None, "--anchor-height: must be"),
    ("chk-planet-1e300", ["check", "--planet-radius", "1e300"], None, "--planet-radius: must be"),
    ("traj-chunk-rows-zero", ["trajectory", "--aircraft", "paper-2kg", "--input", "traj.csv", "--output", "o.csv",
                              "--chunk-rows", "0"], None, "--chunk-rows: must be a whole number"),
]


@pytest.mark.parametrize("argv,setup,phrase", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_a_number_outside_its_physical_bounds_is_one_line_exit_2(box, capsys, argv, setup, phrase):
    assert_refused(box, capsys, argv, setup, phrase)


def test_the_sweep_grid_takes_jsbsim_aircraft_as_every_other_aircraft_option(tmp_path, capsys):
    """``--grid aircraft=jsbsim:NAME`` was refused ("no aircraft named 'jsbsim:c172x'"): one resolver now."""
    out = tmp_path / "s"
    assert main(["sweep", "--grid", "aircraft=jsbsim:c172x|paper-2kg", "--out", str(out), "--workers", "0",
                 "--no-figures"]) == 0, capsys.readouterr().err
    rows = pd.concat([pd.read_parquet(p) for p in sorted((out / "points").glob("*.parquet"))])
    assert set(rows["aircraft"]) == {"jsbsim:c172x", "paper-2kg"}
    assert np.isfinite(rows.loc[rows["aircraft"] == "jsbsim:c172x", "alpha_deg"]).all()


# ----- the property: every quantity, every path ---------------------------------------------------------------
def _outside(b):
    """Values outside bound ``b``: below it, above it, not finite (integers for an integer quantity)."""
    if b.integer:
        return st.one_of(st.integers(max_value=int(b.lo) - 1), st.integers(min_value=int(b.hi) + 1))
    parts = [st.sampled_from([math.nan, math.inf, -math.inf])]
    if b.lo is not None:
        parts.append(st.floats(max_value=b.lo, exclude_max=b.lo_inclusive, allow_nan=False, allow_infinity=False))
    if b.hi is not None:
        parts.append(st.floats(min_value=b.hi, exclude_min=b.hi_inclusive, allow_nan=False, allow_infinity=False))
    return st.one_of(parts)


def _inside(b):
    if b.integer:
        return st.integers(int(b.lo), int(b.hi))
    return st.floats(b.lo, b.hi, exclude_min=not b.lo_inclusive, exclude_max=not b.hi_inclusive)


#: The required options of each command's parser (argv before the option under test).
_REQUIRED = {
    "parallel": ["parallel", "--aircraft", "paper-2kg", "--tether-length", "20"],
    "check": ["check"],
    "existence": ["existence", "--polar", "flat-plate"],
    "trajectory": ["trajectory", "--aircraft", "paper-2kg", "--input", "i.csv", "--output", "o.csv"],
    "fly": ["fly"],
    "sweep": ["sweep", "--grid", "speed_mps=10", "--out", "o"],
    "trim-compare": ["trim-compare", "--jsbsim-aircraft", "c172x", "--speed-mps", "50", "--altitude-m", "1000"],
    "aircraft": ["aircraft", "import-jsbsim", "c172x", "--speed-mps", "50", "--altitude-m", "1000"],
}


def _bounded_options():
    """(command, option, nargs, quantity) of every option whose type is a bounded quantity of ifd.io.limits."""
    out = []
    for command, base in _REQUIRED.items():
        parser = cli.build_parser(command)
        sub = parser
        for word in base[:2] if command == "aircraft" else base[:1]:
            sp = next(a for a in sub._actions if isinstance(a, argparse._SubParsersAction))
            sub = sp.choices[word]
        for a in sub._actions:
            b = getattr(a.type, "bound", None)
            if b is not None and a.option_strings:
                out.append((command, a.option_strings[0], a.nargs, b.name))
    return out


OPTIONS = _bounded_options()


def _argv(command, option, nargs, value):
    base = list(_REQUIRED[command])
    if option in base:  # a required option under test: drop its default value
        i = base.index(option)
        del base[i:i + 2]
    return base + [option] + [repr(value)] * (nargs if isinstance(nargs, int) else 1)


def test_every_quantity_of_the_table_is_taken_by_a_path():
    from ifd.cli.trajectory import BOUNDED  # noqa: PLC0415

    used = ({q for *_, q in OPTIONS} | set(BOUNDS.values()) | set(PARAMETERS.values()) | set(BOUNDED.values())
            | {"tolerance", "mismatch"})
    assert used == set(LIMITS), set(LIMITS) - used
    assert set(NUMERIC) == set(PARAMETERS)
    assert len(OPTIONS) >= 60


_PROPERTY = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.mark.parametrize("command,option,nargs,quantity", OPTIONS, ids=[f"{c}{o}" for c, o, _, _ in OPTIONS])
@_PROPERTY
@given(data=st.data())
def test_an_option_outside_its_bounds_exits_2_and_inside_parses(command, option, nargs, quantity, data, capsys):
    b = LIMITS[quantity]
    bad = data.draw(_outside(b), label="outside")
    assert main(_argv(command, option, nargs, bad)) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and option in err[0], err
    good = data.draw(_inside(b), label="inside")
    parser = cli.build_parser(command)
    args = cli._parse(parser, _argv(command, option, nargs, good))  # parsing only: no run
    got = getattr(args, option.lstrip("-").replace("-", "_"))
    assert (got if not isinstance(got, list) else got[0]) == good


def _case_text(sec, key, value) -> str:
    """A case with ``[sec] key = value`` and the other geometry keys chosen so that the relations hold."""
    v = repr(value) if not isinstance(value, float) or math.isfinite(value) else str(value).replace("inf", "inf")
    if sec == "geometry" and key == "tether_length_m":
        return f"[geometry]\ncolatitude_deg = 60.0\ntether_length_m = {v}\n"
    if sec == "geometry":
        return f"[geometry]\ntether_length_m = 10000.0\n{key} = {v}\n"
    return f"[{sec}]\n{key} = {v}\n"


@pytest.mark.parametrize("sec,key", sorted(BOUNDS) + [("tolerances", "flight_radius_error_m")])
@_PROPERTY
@given(data=st.data())
def test_a_case_key_outside_its_bounds_is_refused_and_inside_is_read(sec, key, data):
    b = LIMITS[BOUNDS.get((sec, key), "tolerance")]
    integer_key = key in ("jsbsim_points", "flight_revolutions")
    bad = data.draw(_outside(b) if not integer_key else st.integers(max_value=0) | st.integers(min_value=int(b.hi) + 1))
    msg = case_refusal(_case_text(sec, key, bad))
    assert key in msg
    good = data.draw(_inside(b) if not integer_key else st.integers(1, int(b.hi)))
    parse_case(_case_text(sec, key, good), "good.toml")


@pytest.mark.parametrize("name", NUMERIC)
@_PROPERTY
@given(data=st.data())
def test_a_grid_value_outside_its_bounds_is_refused_and_inside_is_taken(name, data):
    b = LIMITS[PARAMETERS[name]]
    bad = data.draw(_outside(b))
    with pytest.raises(GridError, match=rf"--grid {name}: (every value must be|a value must be a finite number)"):
        parse_grid(f"{name}={bad!r}|{(b.lo + b.hi) / 2!r}")
    good = data.draw(_inside(b))
    assert parse_grid(f"{name}={good!r}").dims[0].values == (good,)


@_PROPERTY
@given(speed=_outside(LIMITS["speed"]), altitude=_inside(LIMITS["altitude"]))
def test_an_identification_condition_has_the_one_rule(speed, altitude):
    with pytest.raises(LimitError, match="identification airspeed"):
        check_condition(Condition(speed, altitude), "c172x")
    check_condition(Condition(50.0, altitude), "c172x")


def test_the_case_refusal_names_the_old_spelling():
    assert "speed_ms must be a number" in case_refusal("[flight]\nspeed_ms = 0.0\n")
    with pytest.raises(CaseError):
        parse_case("[flight]\ng_ms2 = 1e300\n")


def test_a_bound_compares_whole_numbers_exactly_and_names_huge_ones():
    seed = LIMITS["seed"]
    assert seed.contains(2 ** 63 - 1) and not seed.contains(2 ** 63) and not seed.contains(-1)
    assert seed.interval() == "[0, 2^63 - 1]"
    assert not LIMITS["phases"].contains(3.5) and not LIMITS["phases"].contains(True)
    assert LIMITS["phases"].complaint(10 ** 400).endswith("got 1.000e+400")
    speed = LIMITS["speed"]
    assert speed.interval() == "[1, 1000] m/s" and speed.contains(1.0) and not speed.contains(math.nextafter(1.0, 0))
    assert LIMITS["height"].interval() == "[0, 10000) m" and not LIMITS["height"].contains(10_000.0)
    with pytest.raises(LimitError, match=r"^here must be a number in \[1, 1000\] m/s \(.*\), got nan$"):
        speed.check(math.nan, "here")


@given(st.sampled_from(sorted(k for k, b in LIMITS.items() if not b.integer)),
       st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), min_size=1, max_size=8))
def test_a_bounds_array_test_is_its_scalar_test(quantity, xs):
    """``Bound.outside`` (the row checks of trajectory files and of the exact inverse's altitudes) marks exactly
    the values ``Bound.contains`` refuses, open and closed ends and non-finite values alike."""
    b = LIMITS[quantity]
    assert b.outside(np.array(xs, dtype=float)).tolist() == [not b.contains(x) for x in xs]
