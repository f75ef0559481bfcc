"""Streaming ``ifd trajectory``: the file inverted in overlapping windows gives, byte for byte, the CSV of one
inversion of the whole file (every chunk size, every way of obtaining omega), bad rows past the first chunk are
refused with their row number and nothing written, and a SIGINT in the middle leaves no output and no temp file."""
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest

from ifd.aircraft.parameters import load_aircraft, resolve_aircraft_path
from ifd.cli import main
from ifd.cli.trajectory_run import read_trajectory_csv
from ifd.cli.trajectory_stream import invert_columns
from ifd.compare.dataframes import trajectory_frame
from ifd.paths import analytic as tr
from default_signals import default_signals


def _csv(path, T, groups, t=None, wind=False):
    d = {"t": T.t if t is None else t}
    for k in groups:
        for i, ax in enumerate("xyz"):
            d[f"{k}_W_{ax}"] = getattr(T, f"{k}_W")[:, i]
    if wind:  # a varying wind whose rates are differentiated over the samples
        for i, ax in enumerate("xyz"):
            d[f"w_W_{ax}"] = np.sin(0.3 * d["t"] + i) * (1.0 + i)
    pd.DataFrame(d).to_csv(path, index=False)
    return path


def _one_shot(path, aircraft="paper-2kg") -> bytes:
    """The output of one inversion over the whole file (what ``ifd trajectory`` wrote before streaming)."""
    cols = read_trajectory_csv(str(path))
    return trajectory_frame(invert_columns(load_aircraft(aircraft), cols, 1.225, 9.80665)).to_csv(
        index=False).encode()


def _streamed(path, out, rows, aircraft="paper-2kg") -> bytes:
    assert main(["trajectory", "--aircraft", str(aircraft), "--input", str(path), "--output", str(out),
                 "--chunk-rows", str(rows)]) == 0
    return out.read_bytes()


def _controls_aircraft(tmp_path):
    """paper-2kg whose elevator changes lift and drag (as the models identified from JSBSim aircraft do)."""
    text = resolve_aircraft_path("paper-2kg").read_text().replace(
        "[derivatives]", "[derivatives]\nCL_de = -0.36\nCD_de = 0.02", 1)
    p = tmp_path / "controls.toml"
    p.write_text(text)
    return p


HELIX = tr.helix(np.linspace(0, 6, 40), radius=40, speed=15, climb=1)


@pytest.mark.parametrize("groups, wind", [
    (("p", "v", "a"), False),  # omega from dR/dt, omega_dot from d omega/dt: the widest stencil
    (("p", "v", "a", "j"), True),  # analytic omega, wind rate and omega_dot over the samples
    (("p", "v", "a", "j", "s"), True),  # snap jet, the wind's second rate over the samples
])
def test_streamed_output_equals_one_shot_for_every_chunk_size(tmp_path, groups, wind):
    src = _csv(tmp_path / "in.csv", HELIX, groups, wind=wind)
    ref = _one_shot(src)
    assert ref.count(b"\n") == 41
    for rows in (1, 2, 3, 5, 7, 39, 40, 1000):
        assert _streamed(src, tmp_path / f"o{rows}.csv", rows) == ref, rows


@pytest.mark.parametrize("groups", [("p", "v", "a"), ("p", "v", "a", "j")])
def test_controls_that_change_lift_stream_exactly(tmp_path, groups):
    """Steps 5-9 iterated, each pass differencing the attitude the pass before left: the windows carry one stencil
    of context a pass (more rows than some chunks hold), and the file still streams byte for byte."""
    ac = _controls_aircraft(tmp_path)
    T = tr.helix(np.linspace(0, 60, 400), radius=40, speed=15, climb=1)
    src = _csv(tmp_path / "in.csv", T, groups)
    ref = _one_shot(src, ac)
    assert ref != _one_shot(src)  # the elevator's lift and drag change the answer
    for rows in (7, 120, 399, 1000):
        assert _streamed(src, tmp_path / f"o{rows}.csv", rows, ac) == ref, rows


def test_a_uniform_stretch_in_an_irregular_file_streams_exactly(tmp_path):
    # steps of 0.375 s (exactly equal in binary; not a power of 2, so the two formulas round differently) for 24
    # samples, then irregular ones: windows inside the uniform stretch would take np.gradient's uniform-spacing
    # formula where the whole file takes the other one
    t = np.concatenate([np.arange(24) * 0.375, 23 * 0.375 + np.cumsum(0.1 + 0.01 * np.arange(16))])
    T = tr.helix(t, radius=40, speed=15, climb=1)
    src = _csv(tmp_path / "in.csv", T, ("p", "v", "a"), t=t)
    ref = _one_shot(src)
    for rows in (3, 6, 10):
        assert _streamed(src, tmp_path / f"o{rows}.csv", rows) == ref, rows


def test_a_bad_row_in_a_later_chunk_is_named_and_nothing_is_written(tmp_path, capsys):
    src = _csv(tmp_path / "in.csv", HELIX, ("p", "v", "a"))
    df = pd.read_csv(src)
    bad = df.copy()
    bad.loc[30, "v_W_y"] = np.nan
    bad.to_csv(tmp_path / "nan.csv", index=False)
    back = df.copy()
    back.loc[33, "t"] = back.loc[32, "t"]
    back.to_csv(tmp_path / "back.csv", index=False)
    edge = df.copy()
    edge.loc[32, "t"] = edge.loc[31, "t"]  # the first row of the fifth chunk of 8 repeats the last of the fourth
    edge.to_csv(tmp_path / "edge.csv", index=False)
    for name, words in (("nan.csv", "in column v_W_y at row 31"), ("back.csv", "not strictly increasing at row 34"),
                        ("edge.csv", "not strictly increasing at row 33")):
        out = tmp_path / "out.csv"
        rc = main(["trajectory", "--aircraft", "paper-2kg", "--input", str(tmp_path / name), "--output", str(out),
                   "--chunk-rows", "8"])
        err = capsys.readouterr().err
        assert rc == 2 and words in err and len(err.strip().splitlines()) == 1, err
        assert not out.exists() and not [p for p in os.listdir(tmp_path) if p.endswith(".tmp")]


def test_sigint_in_the_middle_leaves_nothing(tmp_path):
    t = np.linspace(0, 400, 40001)
    src = _csv(tmp_path / "in.csv", tr.helix(t, radius=40, speed=15, climb=1), ("p", "v", "a", "j"))
    out = tmp_path / "out.csv"
    p = subprocess.Popen([sys.executable, "-m", "ifd", "trajectory", "--aircraft", "paper-2kg", "--input", str(src),
                          "--output", str(out), "--chunk-rows", "500"], stderr=subprocess.PIPE, text=True,
                         preexec_fn=default_signals)
    deadline = time.monotonic() + 60
    while not [n for n in os.listdir(tmp_path) if n.endswith(".tmp")]:  # the temp output exists: it is streaming
        assert p.poll() is None and time.monotonic() < deadline, p.stderr.read() if p.poll() is not None else ""
        time.sleep(0.01)
    p.send_signal(signal.SIGINT)
    p.wait(60)
    assert p.returncode != 0
    assert sorted(os.listdir(tmp_path)) == ["in.csv"]
