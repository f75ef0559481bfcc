"""A sweep from start to finish: the chunks still missing, the IFD of each (here, vectorised), the JSBSim tasks
(residuals, closed-loop flights) on the engine, one Parquet file per completed chunk, then the statistics over
every row.

Order of the work: chunk ``k`` holds points ``k*chunk_size ...``; its IFD is computed in this process, its
JSBSim task (when ``jsbsim_points > 0`` or ``fly_laps > 0``) goes to the engine, and the chunk is written when
its task comes back, in whatever order the tasks complete. A chunk already on disk is not computed again
(resuming).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import pyarrow.parquet as pq

from .engine import Engine, SerialEngine
from .ifd_bulk import REASON_CODES, solve_chunk
from .fly_task import FLY_COLUMNS, fly_chunk, not_flown
from .jsbsim_task import JSBSIM_COLUMNS, not_checked, residual_chunk
from .progress import Progress
from .spec import SweepSpec
from .store import SweepStore

#: The input columns of a row (all three geometry columns: the one given is exact, the others derived).
INPUT_COLUMNS = ("point_id", "aircraft", "tether_length_m", "colatitude_deg", "radius_m", "height_m", "speed_mps",
                 "tension_N", "rho_kgm3", "g_mps2")


def ifd_rows(spec: SweepSpec, k: int) -> tuple[dict, dict]:
    """(inputs, IFD columns) of chunk ``k``."""
    start, stop = spec.chunk_range(k)
    inputs = spec.inputs(start, stop)
    return inputs, solve_chunk(inputs, spec.clockwise)


def assemble(inputs: dict, ifd: dict, jsb: dict) -> dict:
    """One chunk's columns in the row order: inputs, IFD outputs, JSBSim residuals, flight errors."""
    cols = {k: (inputs[k] if k in inputs else ifd[k]) for k in INPUT_COLUMNS}
    cols.update((k, v) for k, v in ifd.items() if k not in cols)
    cols.update((k, jsb[k]) for k in JSBSIM_COLUMNS + FLY_COLUMNS)
    return cols


def jsbsim_task(inputs: dict, ifd: dict, clockwise: bool, K: int, force_tol: float, moment_tol: float,
                fly_laps: float = 0.0) -> tuple[dict, float]:
    """The engine task of one chunk (a module-level function, so that Dask can pickle it by reference): its
    JSBSim columns (residuals at ``K`` phases, flights of ``fly_laps`` laps; ``ifd`` holds the chunk's
    ``radius_m``, ``ifd_feasible`` and ``ifd_bound``) and the seconds it computed (for the scheduling overhead)."""
    t0 = time.perf_counter()
    n = len(inputs["point_id"])
    cols = residual_chunk(inputs, clockwise, K, force_tol, moment_tol) if K else not_checked(n, "not_requested")
    if fly_laps:
        cols.update(fly_chunk(inputs, ifd["radius_m"], ifd["ifd_feasible"], ifd["ifd_bound"], clockwise, fly_laps))
    else:
        cols.update(not_flown(n, "not_requested"))
    return cols, time.perf_counter() - t0


@dataclass(frozen=True)
class SweepStats:
    """What every row of the finished sweep says, counted (deterministic: a resumed sweep gives the same)."""

    n_points: int
    n_ifd_feasible: int
    bound_counts: dict  # first reason of every IFD-infeasible point -> count
    reason_counts: dict  # every reason code -> points carrying it
    n_jsbsim_checked: int
    n_jsbsim_ok: int
    n_jsbsim_error: int
    n_both_feasible: int  # IFD feasible and within the JSBSim tolerances
    max_force_residual_rel: float | None
    max_moment_residual_rel: float | None
    n_flown: int = 0  # points flown closed loop (--fly-laps), lost or not
    n_fly_lost: int = 0
    max_fly_position_error_m: float | None = None  # over the flights flown to the end

    def to_summary(self) -> dict:
        return {"n_points": self.n_points, "n_ifd_feasible": self.n_ifd_feasible, "bound_counts": self.bound_counts,
                "reason_counts": self.reason_counts, "n_jsbsim_checked": self.n_jsbsim_checked,
                "n_jsbsim_ok": self.n_jsbsim_ok, "n_jsbsim_error": self.n_jsbsim_error,
                "n_both_feasible": self.n_both_feasible, "max_force_residual_rel": self.max_force_residual_rel,
                "max_moment_residual_rel": self.max_moment_residual_rel, "n_flown": self.n_flown,
                "n_fly_lost": self.n_fly_lost, "max_fly_position_error_m": self.max_fly_position_error_m}


@dataclass(frozen=True)
class SweepResult:
    """A finished sweep: where, what (``stats``), and how the run went (``run``: not part of the result rows)."""

    out: str
    spec: SweepSpec = field(repr=False)
    stats: SweepStats
    chunks_total: int
    chunks_resumed: int
    wall_s: float
    ifd_s: float  # in this process, the vectorised IFD
    task_s: float  # summed over the engine's tasks, the JSBSim work
    engine: dict

    @property
    def points_per_s(self) -> float:
        done = self.stats.n_points * (1 - self.chunks_resumed / max(self.chunks_total, 1))
        return done / self.wall_s if self.wall_s > 0 else float("nan")

    @property
    def overhead(self) -> float | None:
        """Share of the workers' wall time not spent in a task: ``1 - task_s / (workers wall_s)`` (scheduling,
        transfers, the IFD and the writing in this process, idle workers at the end); None without tasks."""
        if not self.task_s or not self.wall_s:
            return None
        return 1.0 - self.task_s / (self.engine.get("workers", 1) * self.wall_s)

    def to_summary(self) -> dict:
        return {"sweep": self.spec.identity(), "case": self.spec.case_name, "results": self.stats.to_summary(),
                "run": {"chunks_total": self.chunks_total, "chunks_resumed": self.chunks_resumed,
                        "wall_s": self.wall_s, "ifd_s": self.ifd_s, "task_s": self.task_s,
                        "overhead": self.overhead, "points_per_s": self.points_per_s, **self.engine}}


def _statistics(store: SweepStore) -> SweepStats:
    cols = ["ifd_feasible", "ifd_bound", "ifd_reason_bits", "jsbsim_ok", "jsbsim_status", "jsbsim_force_residual_rel",
            "jsbsim_moment_residual_rel", "fly_lost", "fly_max_position_error_m"]
    flown = lost = 0
    fly_max = None
    n = feas = checked = ok = err = both = 0
    bounds: dict = {}
    reasons = np.zeros(len(REASON_CODES), dtype=np.int64)
    fmax = mmax = None
    for f in sorted(store.points_dir.glob("chunk-*.parquet")):
        t = pq.read_table(f, columns=cols)
        fe = t["ifd_feasible"].to_numpy(zero_copy_only=False)
        n += len(fe)
        feas += int(fe.sum())
        for b, c in zip(*np.unique(t["ifd_bound"].to_numpy(zero_copy_only=False)[~fe], return_counts=True)):
            bounds[str(b)] = bounds.get(str(b), 0) + int(c)
        bits = t["ifd_reason_bits"].to_numpy()
        reasons += np.array([int(((bits >> k) & 1).sum()) for k in range(len(REASON_CODES))])
        jok = t["jsbsim_ok"].to_pylist()
        has = np.array([x is not None for x in jok], dtype=bool)
        good = np.array([x is True for x in jok], dtype=bool)
        checked += int(has.sum())
        ok += int(good.sum())
        err += int(sum(str(s).startswith("jsbsim_error") for s in t["jsbsim_status"].to_pylist()))
        both += int((good & fe).sum())
        if has.any():
            fr = t["jsbsim_force_residual_rel"].to_numpy()[has]
            mr = t["jsbsim_moment_residual_rel"].to_numpy()[has]
            fmax = max(fmax or 0.0, float(fr.max()))
            mmax = max(mmax or 0.0, float(mr.max()))
        fl = t["fly_lost"].to_pylist()
        flown += sum(x is not None for x in fl)
        lost += sum(x is True for x in fl)
        done = np.array([x is False for x in fl], dtype=bool)
        if done.any():
            fly_max = max(fly_max or 0.0, float(t["fly_max_position_error_m"].to_numpy()[done].max()))
    return SweepStats(n, feas, dict(sorted(bounds.items())),
                      {c: int(x) for c, x in zip(REASON_CODES, reasons) if x}, checked, ok, err, both, fmax, mmax,
                      flown, lost, fly_max)


def run_sweep(spec: SweepSpec, store: SweepStore, engine: Engine | None = None, *, progress: Progress | None = None,
              on_chunk=None) -> SweepResult:
    """Compute every chunk of ``spec`` missing from ``store`` (opened here), then the statistics.
    ``on_chunk(k)`` is called after chunk ``k`` is written (tests use it to interrupt a sweep)."""
    t0 = time.perf_counter()
    store.open()
    done = store.done_chunks()
    todo = [k for k in range(spec.n_chunks) if k not in done]
    resumed = spec.n_chunks - len(todo)
    engine = engine or SerialEngine()
    n_done = sum(spec.chunk_range(k)[1] - spec.chunk_range(k)[0] for k in done if k < spec.n_chunks)
    prog = progress or Progress(spec.n_points, start=n_done, enabled=False)
    ifd_s = task_s = 0.0
    pending: dict = {}

    def finish(k: int, cols: dict) -> None:
        nonlocal n_done
        store.write_chunk(k, cols)
        n_done += len(cols["point_id"])
        prog.update(n_done)
        if on_chunk is not None:
            on_chunk(k)

    def tasks():
        nonlocal ifd_s
        for k in todo:
            t = time.perf_counter()
            inputs, ifd = ifd_rows(spec, k)
            ifd_s += time.perf_counter() - t
            if not spec.needs_engine:
                n = len(inputs["point_id"])
                finish(k, assemble(inputs, ifd, {**not_checked(n, "not_requested"), **not_flown(n, "not_requested")}))
                continue
            pending[k] = (inputs, ifd)
            part = {c: ifd[c] for c in ("radius_m", "ifd_feasible", "ifd_bound")}
            yield k, (inputs, part, spec.clockwise, spec.jsbsim_points, spec.force_tol_rel, spec.moment_tol_rel,
                      spec.fly_laps)

    if not spec.needs_engine:
        for _ in tasks():
            pass
        engine_desc = {"engine": "in-process (IFD only)", "workers": 1}
    else:
        for k, (jsb, seconds) in engine.run(jsbsim_task, tasks()):
            task_s += seconds
            inputs, ifd = pending.pop(k)
            finish(k, assemble(inputs, ifd, jsb))
        engine_desc = engine.describe()
    prog.finish()
    stats = _statistics(store)
    return SweepResult(out=str(store.out), spec=spec, stats=stats, chunks_total=spec.n_chunks, chunks_resumed=resumed,
                       wall_s=time.perf_counter() - t0, ifd_s=ifd_s, task_s=task_s, engine=engine_desc)
