"""A fleet run from start to finish, resumable: the aircraft surveys, then the pairs, each an independent task on
the sweep engine (:mod:`ifd.sweep.engine`), each written as one chunk of a sweep store (:mod:`ifd.sweep.store`)
as it completes; then the table, its figure and ``summary.json``.

Layout of ``--out DIR``::

    DIR/aircraft/   a sweep store: one chunk per aircraft folder (its survey), chunk k = folder k (sorted)
    DIR/pairs/      a sweep store: one chunk per pair (one or two rows), chunk i * n_conditions + j
    DIR/fleet.csv, fleet.md, fleet.html, figures/fleet.{png,svg}, summary.json   written at the end

A restarted run with the same arguments computes only the chunks still missing. ``DIR`` is refused when it holds
anything the fleet does not write, or a fleet run of other arguments (the stores' own check).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ifd.io.atomic import atomic_write_text
from ifd.io.jsonsafe import jsonable
from ifd.jsbsim.bridge.quiet_import import jsbsim_version
from ..sweep.engine import Engine, SerialEngine
from ..sweep.progress import Progress
from ..sweep.store import SweepStore
from .columns import COLUMNS, blank_row, to_columns
from .conditions import PairSpec, pair_specs
from .discover import AircraftSurvey, survey
from .figure import fleet_figure
from .pair import pair_rows
from .table import write_tables
from .targets import targets

if TYPE_CHECKING:
    import pandas as pd


#: What the fleet writes into ``--out``.
NAMES = ("aircraft", "pairs", "fleet.csv", "fleet.md", "fleet.html", "figures", "summary.json")


class FleetError(ValueError):
    """An output folder the fleet cannot use (one line naming it)."""


def aircraft_task(folder: str) -> dict:
    """Engine task: the survey of one aircraft folder (a module-level function: Dask pickles it by reference)."""
    return dataclasses.asdict(survey(folder))


def pair_task(spec: PairSpec) -> list[dict]:
    """Engine task: the rows of one pair."""
    return pair_rows(spec)


def identity(folders: list[Path], conditions: tuple) -> dict:
    return {"tool": "ifd fleet", "aircraft": [p.name for p in folders], "aircraft_root": str(folders[0].parent)
            if folders else "", "conditions": list(conditions), "jsbsim": jsbsim_version(),
            "columns": hashlib.sha256(",".join(COLUMNS).encode()).hexdigest()[:16]}


def stores(out: Path, ident: dict) -> tuple[SweepStore, SweepStore]:
    return SweepStore(out / "aircraft", ident | {"part": "aircraft"}), SweepStore(out / "pairs", ident | {"part": "pairs"})


def check_out(out: Path, ident: dict) -> bool:
    """Refuse an unusable ``--out`` before any work; True when it holds a fleet run to resume (whose two stores
    then check their own identity, :meth:`ifd.sweep.store.SweepStore.check`)."""
    if out.is_dir():
        names = os.listdir(out)
        if not names:
            return False
        if not any((out / n / ".ifd-sweep").is_file() for n in ("aircraft", "pairs")):
            raise FleetError(f"--out {out}: the folder is not empty and holds no ifd fleet run (nothing is replaced)")
        strange = [n for n in names if n not in NAMES and not n.startswith(".")]
        if strange:
            raise FleetError(f"--out {out}: holds {strange[0]!r}, which ifd fleet did not write")
        for s in stores(out, ident):
            s.check()
        return True
    if out.exists():
        raise FleetError(f"--out {out}: exists and is not a folder")
    if not out.parent.is_dir():
        raise FleetError(f"--out {out}: the folder {out.parent} does not exist")
    return False


def _run_part(engine: Engine, store: SweepStore, fn, keyed: dict, label: str, to_cols) -> int:
    """Every task of ``keyed`` (chunk -> argument) whose chunk is missing, written as it completes; returns how
    many were already done (resumed)."""
    done = store.done_chunks()
    todo = [k for k in keyed if k not in done]
    prog = Progress(len(keyed), start=len(keyed) - len(todo), label=label)
    n = len(keyed) - len(todo)
    for key, result in engine.run(fn, ((f"{label.split()[-1]}-{k}", (keyed[k],)) for k in todo)):
        store.write_chunk(int(key.rsplit("-", 1)[1]), to_cols(result))
        n += 1
        prog.update(n)
    prog.finish()
    return len(keyed) - len(todo)


def _survey_columns(s: dict) -> dict:
    return {k: np.array([v], dtype=object if isinstance(v, str) else None) for k, v in s.items()}


def _survey_of(store: SweepStore, k: int) -> AircraftSurvey:
    row = store.read_chunk(k).to_pylist()[0]
    return AircraftSurvey(**row)


def run_fleet(out: Path, folders: list[Path], conditions: tuple, engine: Engine | None = None) -> dict:
    """Survey every folder, fly every pair, write the table; returns the summary (also ``summary.json``)."""
    import pandas as pd  # heavy: imported where the path that needs it starts

    t0 = time.perf_counter()
    engine = engine or SerialEngine()
    ident = identity(folders, conditions)
    st_a, st_p = stores(out, ident)
    out.mkdir(exist_ok=True)
    st_a.open()
    st_p.open()
    resumed = {"aircraft_resumed": _run_part(engine, st_a, aircraft_task, {k: str(p) for k, p in enumerate(folders)},
                                             "fleet aircraft", _survey_columns)}
    surveys = [_survey_of(st_a, k) for k in range(len(folders))]
    nc = len(conditions)
    specs = {i * nc + j: spec for i, s in enumerate(surveys) if s.usable
             for j, spec in enumerate(pair_specs(s, conditions))}
    resumed["pairs_resumed"] = _run_part(engine, st_p, pair_task, specs, "fleet pairs", to_columns)
    resumed["pairs"] = len(specs)
    rows = []
    for i, s in enumerate(surveys):
        if not s.usable:
            rows.append(blank_row() | {"aircraft": s.aircraft, "status": "not flown", "reason": s.reason,
                                       "n_engines": s.n_engines, "speed_source": s.speed_source})
            continue
        for j in range(nc):
            rows += st_p.read_chunk(i * nc + j).to_pylist()
    df = refuted_by_fgtrim(comparable_only(pd.DataFrame(rows, columns=list(COLUMNS))))
    return write_outputs(out, df, surveys, conditions, engine, time.perf_counter() - t0, resumed)


def comparable_only(df: pd.DataFrame) -> pd.DataFrame:
    """The differences against the exact answer (``err_*``, ``fg_minus_exact_*``) only where the exact solve
    converged: against one that did not, a difference measures nothing. Applied when the table is assembled,
    so that it holds for every chunk."""
    cols = [c for c in df.columns if c.startswith(("err_", "fg_minus_exact_"))]
    df.loc[~df.exact_converged.astype(bool), cols] = np.nan
    return df


def refuted_by_fgtrim(df: pd.DataFrame) -> pd.DataFrame:
    """An exact solve that says no trim exists (``no-trim``) on a problem where FGTrim converged, on an answer that
    holds in the exact model, is refuted by FGTrim's trim, inside every limit: it counts as ``failed`` (Short_S23
    level: the solver extrapolated a throttle of 1e8 where FGTrim trims at a throttle inside [0, 1]). Applied when
    the table is assembled."""
    refuted = (df.fgtrim_problem.astype(bool) & df.fgtrim_converged.astype(bool) & df.fgtrim_holds.astype(bool)
               & (df.exact_category == "no-trim"))
    df.loc[refuted, "exact_category"] = "failed"
    return df


def write_outputs(out: Path, df: pd.DataFrame, surveys, conditions, engine: Engine, wall_s: float,
                  resumed: dict) -> dict:
    lines = targets(df)
    flown = df[df.status == "flown"]
    head = [f"{len(surveys)} aircraft folders: {sum(s.usable for s in surveys)} flown, "
            f"{sum(not s.usable for s in surveys)} listed with a reason; {len(flown)} rows "
            f"({', '.join(conditions)}); JSBSim {jsbsim_version()}; {wall_s:.4g} s on "
            f"{engine.describe().get('workers', 1)} worker(s) ({engine.describe()['engine']}), "
            f"{resumed['pairs_resumed']} of {resumed['pairs']} pairs resumed from an earlier run"]
    figure = fleet_figure(df, out / "figures")
    files = write_tables(df, out, lines, head, figure)
    summary = jsonable({"fleet": head[0], "targets": [t.to_summary() for t in lines], "files": files,
                        "figure": figure, "run": {"wall_s": wall_s, **resumed, **engine.describe()},
                        "counts": {"folders": len(surveys), "flown": int(sum(s.usable for s in surveys)),
                                   "rows": int(len(flown)),
                                   "fgtrim_converged": int(flown.fgtrim_converged.sum()),
                                   "exact_converged": int(flown.exact_converged.sum())}})
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=2, allow_nan=False) + "\n")
    return summary
