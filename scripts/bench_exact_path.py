"""Samples per second of the exact inverse along a path (``ifd trajectory --aircraft jsbsim:c172x --exact``) on one
core, and where the time goes (JSBSim model passes against everything else).

    .venv/bin/python scripts/bench_exact_path.py [SAMPLES] [helix|eight] [SWEEPS]

A c172x helix (R = 600 m at 50 m/s, one revolution), or a figure of eight whose speed and bank vary along it
(x = 3000 sin(0.017 t), y = 1000 sin(0.034 t) m: 31 to 61 m/s, one lap); SWEEPS the attitude <-> rate sweeps
(default the command's). The identification and the aircraft's setup are timed apart (once per aircraft). Prints
samples/s, passes and evaluations a sample (and by sweep), where the CPU time goes, and the time of one bare JSBSim
pass here. ``scripts/bench.py exact_path`` runs :func:`bench`: both paths at 200 samples (the best of three runs),
the helix against the target of 500 samples/s per core.
"""
from __future__ import annotations

import sys
import time

import numpy as np

from ifd.cli.trajectory_stream import invert_columns
from ifd.compare.dataframes import trajectory_frame
from ifd.cli.trajectory_exact import ExactRows, exact_setup
from ifd.jsbsim.exact.path import SWEEPS
from ifd.paths.analytic import figure_eight, helix


def _timed(setup) -> dict:
    """Wrap JSBSim's calls of one exact model with CPU timers: name -> seconds spent (filled as they run)."""
    spent = {"run_ic (2 passes)": 0.0, "pass at dt = 0 (and reading 13 properties)": 0.0, "engines' steady state": 0.0,
             "evaluate": 0.0}
    model = setup.model

    def wrap(obj, attr, key):
        f = getattr(obj, attr)

        def timed(*a, **k):
            t = time.process_time()
            try:
                return f(*a, **k)
            finally:
                spent[key] += time.process_time() - t
        setattr(obj, attr, timed)

    wrap(model.fa, "run_ic", "run_ic (2 passes)")
    wrap(model, "_pass", "pass at dt = 0 (and reading 13 properties)")
    wrap(model.engines, "march", "engines' steady state")
    wrap(model, "evaluate", "evaluate")  # all of ExactModel.evaluate, the three above included
    return spent


def measure(n: int = 200, kind: str = "helix", sweeps: int = SWEEPS) -> dict:
    """One run of the exact inverse along the bench's path: its CPU time, the model's passes and evaluations (and by
    sweep), the timers of :func:`_timed`, a bare JSBSim pass's time, and the pipeline's own statistics."""
    if kind == "helix":
        tr = helix(np.linspace(0.0, 2 * np.pi * 600.0 / 50.0, n), radius=600.0, speed=50.0, climb=1.0, z0=0.0)
    elif kind == "eight":
        tr = figure_eight(np.linspace(0.0, 2 * np.pi / 0.017, n), a=3000.0, b=1000.0, omega=0.017, z0=0.0)
    else:
        raise SystemExit(f"unknown path {kind!r} (helix or eight)")
    cols = {"t": tr.t, "p_W": tr.p_W, "v_W": tr.v_W, "a_W": tr.a_W, "j_W": tr.j_W, "s_W": tr.s_W}
    t0 = time.perf_counter()
    with exact_setup("jsbsim:c172x") as setup:
        t_setup = time.perf_counter() - t0
        frame = trajectory_frame(invert_columns(setup.aircraft, cols, setup.ident.rho_kgm3,
                                                float(np.linalg.norm(setup.ident.g_W))))
        rows = ExactRows(setup, lambda text: None, sweeps=sweeps)
        spent = _timed(setup)
        c0, p0, e0 = time.process_time(), setup.model.passes, setup.model.evaluations
        rows.add(frame, cols)
        rows.finish()
        cpu = time.process_time() - c0
        passes, evals = setup.model.passes - p0, setup.model.evaluations - e0
        fdm = setup.model.fa.fdm
        fdm.set_dt(0.0)
        c1 = time.process_time()
        for _ in range(2000):
            fdm.run()
        bare = (time.process_time() - c1) / 2000
    return dict(n=n, kind=kind, sweeps=sweeps, cpu=cpu, passes=passes, evaluations=evals,
                by_sweep=list(rows.path.evaluations), spent=spent, bare=bare, setup=t_setup, stats=rows.stats)


def bench(repeat: int = 3) -> list[dict]:
    """For ``scripts/bench.py``: samples/s per core on the helix (the target 500) and on the eight, the best of
    ``repeat`` runs (least disturbed by load, as :func:`bench.best_rate`), and the share of samples within the
    tolerance."""
    out = []
    for kind, target in (("helix", 500.0), ("eight", None)):
        m = min((measure(200, kind) for _ in range(repeat)), key=lambda r: r["cpu"])
        out.append(dict(name=f"exact path c172x {kind}, 200 samples: samples/s per core", value=m["n"] / m["cpu"],
                        unit="samples/s (CPU)", target=target))
        out.append(dict(name=f"exact path c172x {kind}: samples within 1e-9", unit="share", target=1.0,
                        value=(m["stats"].n - m["stats"].not_converged) / max(1, m["stats"].n)))
    return out


def main(argv) -> int:
    n = int(argv[0]) if argv else 200
    kind = argv[1] if len(argv) > 1 else "helix"
    sweeps = int(argv[2]) if len(argv) > 2 else SWEEPS
    m = measure(n, kind, sweeps)
    cpu, passes, evals, spent, bare = m["cpu"], m["passes"], m["evaluations"], dict(m["spent"]), m["bare"]
    evaluate = spent.pop("evaluate")
    where = ", ".join(f"{k} {100 * v / cpu:.0f} %" for k, v in spent.items())
    print(f"exact path, c172x {kind}, {n} samples, {sweeps} sweeps: {n / cpu:.0f} samples/s per core "
          f"(CPU time {cpu:.2f} s); "
          f"{passes / n:.1f} model passes and {evals / n:.2f} evaluations a sample ({1e6 * evaluate / evals:.0f} us "
          f"each; by sweep {', '.join(f'{e / n:.2f}' for e in m['by_sweep'])}); a bare JSBSim pass {bare * 1e6:.1f} us "
          f"here, so the passes are {100 * passes * bare / cpu:.0f} % of the time; setup and identification "
          f"{m['setup']:.1f} s (once)")
    print(f"where the CPU time goes: {where}; the rest of ExactModel.evaluate (writing the state, reading "
          f"JSBSim, the residual's arithmetic) {100 * (evaluate - sum(spent.values())) / cpu:.0f} %; outside it "
          f"(the path's solver, rates, requirements, output) {100 * (1 - evaluate / cpu):.0f} %")
    print(m["stats"].line())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
