"""``ifd trajectory``'s run: the CSV read and checked block by block, the streamed inversion (or, with ``--exact``,
the exact inverse beside it) and the printed inputs and totals. Its options: :mod:`ifd.cli.trajectory`."""
from __future__ import annotations

import argparse
import csv
import difflib
import itertools
import os

import numpy as np

from ifd.io.atomic import atomic_stream, check_writable_file
from ifd.io.limits import LIMITS
from ifd.io.userfile import reading
from ifd.jsbsim.stock.identified_file import load_any_aircraft
from . import CliError
from .defaults import Input, defaults_text, take
from .trajectory import BOUNDED, GROUPS, KNOWN_COLUMNS, NEEDS, OPTIONAL, REQUIRED
from .trajectory_exact import MIN_SAMPLES, ExactRows, exact_setup
from .trajectory_stream import FileSpacing, StreamedInversion


def _header(path: str) -> list[str]:
    """The first row of the CSV; file-system and encoding faults become one line naming the file."""
    with reading(f"--input {path}", CliError, "text CSV"):
        try:
            with open(path, newline="", encoding="utf-8-sig") as fh:  # a spreadsheet's byte-order mark is no name
                return next(csv.reader(fh), [])
        except csv.Error as exc:
            raise CliError(f"--input {path}: not a readable CSV ({exc})") from None


def _check_columns(path: str, header: list[str], allow_extra: bool) -> None:
    seen = set()
    for c in header:
        if c in seen:
            raise CliError(f"{path}: duplicate column {c!r}")
        seen.add(c)
    if "" in seen:
        raise CliError(f"{path}: a column has no name")
    if not allow_extra:
        for c in header:
            if c not in KNOWN_COLUMNS:
                near = difflib.get_close_matches(c, KNOWN_COLUMNS, n=1, cutoff=0.5)
                hint = f"did you mean {near[0]}? " if near else ""
                raise CliError(f"{path}: unknown column {c!r} ({hint}--allow-extra-columns ignores it)")
    missing = [c for c in REQUIRED if c not in seen]
    if missing:
        raise CliError(f"{path}: missing column(s) {', '.join(missing)}")


def _groups(path: str, header: list[str]) -> list[str]:
    """The column groups present (each complete, each with the groups it needs)."""
    out = []
    for key in GROUPS:
        present = [c for c in (f"{key}_{ax}" for ax in "xyz") if c in header]
        if not present:
            continue
        if len(present) != 3:
            raise CliError(f"{path}: column group {key}_* needs x, y and z (found {', '.join(present)})")
        out.append(key)
    for key, needs in NEEDS.items():
        lacking = [g for g in needs if key in out and g not in out]
        if lacking:
            raise CliError(f"{path}: columns {key}_* need {lacking[0]}_* ({OPTIONAL[lacking[0]]}); without it they "
                           "would be ignored")
    return out


def _parse(df, path: str, groups: list[str], offset: int, t_before: float | None) -> dict:
    """The arrays of one block of rows (the first is row ``offset + 1`` of the file); ``t_before`` is the time
    of the row before the block (None for the first block): the time must increase across blocks too. Time,
    positions, velocities, accelerations and wind are held to their physical bounds (:data:`ifd.io.limits.LIMITS`)."""
    out = {key: _numeric(df[[f"{key}_{ax}" for ax in "xyz"]], path, offset) for key in groups}
    out["t"] = t = _numeric(df[["t"]], path, offset)[:, 0]
    for key, quantity in BOUNDED.items():
        if key in out:
            _bounded(out[key], quantity, [key] if key == "t" else [f"{key}_{ax}" for ax in "xyz"], path, offset)
    tt = t if t_before is None else np.concatenate([[t_before], t])
    if len(tt) > 1 and np.any(np.diff(tt) <= 0):
        i = int(np.flatnonzero(np.diff(tt) <= 0)[0]) + 1 - (t_before is not None)
        raise CliError(f"{path}: time is not strictly increasing at row {offset + i + 1} (t = {t[i]:g})")
    return out


def _blocks(path: str, allow_extra_columns: bool, rows: int | None):
    """Yield the file's rows as parsed blocks of at most ``rows`` rows (None: one block), checked as they come."""
    header = _header(path)
    _check_columns(path, header, allow_extra_columns)
    groups = _groups(path, header)
    offset, t_last = 0, None
    import pandas as pd  # heavy (0.5 s): imported where a CSV is read

    with reading(f"--input {path}", CliError, "text CSV"):
        try:
            reader = pd.read_csv(path, dtype=str, keep_default_na=False, encoding="utf-8-sig", chunksize=rows)
            for df in ([reader] if rows is None else reader):
                if len(df) == 0:
                    continue
                cols = _parse(df, path, groups, offset, t_last)
                offset += len(df)
                t_last = float(cols["t"][-1])
                yield cols
        except (pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
            raise CliError(f"{path}: not a readable CSV ({str(exc).splitlines()[0]})") from None
    if offset == 0:
        raise CliError(f"{path}: no rows")


def read_trajectory_csv(path: str, allow_extra_columns: bool = False) -> dict:
    """Columns of a trajectory CSV as arrays (the whole file at once); raises CliError with a one-line reason."""
    return next(iter(_blocks(path, allow_extra_columns, None)))


def _numeric(frame, path, offset: int = 0) -> np.ndarray:
    """Finite floats, or one line naming the first bad cell (empty, a word, nan, inf); the frame's first row is
    row ``offset + 1`` of the file."""
    import pandas as pd

    cols = []
    for col in frame.columns:
        text = frame[col].astype(str).str.strip()
        vals = pd.to_numeric(text, errors="coerce").to_numpy(dtype=float)
        bad = ~np.isfinite(vals)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            cell = text.iloc[i]
            what = ("an empty value" if cell == "" else f"non-finite value {cell!r}"
                    if is_number(cell) else f"{cell!r} (not a number)")
            raise CliError(f"{path}: {what} in column {col} at row {offset + i + 1}")
        cols.append(vals)
    return np.column_stack(cols)


def _bounded(values: np.ndarray, quantity: str, columns: list[str], path: str, offset: int) -> None:
    """One line naming the first cell (column and row) of ``values`` outside the bounds of ``quantity``."""
    b = LIMITS[quantity]
    bad = b.outside(values)
    if bad.any():
        i, k = (int(x[0]) for x in np.nonzero(bad.reshape(len(values), -1)))
        raise CliError(f"{path}: column {columns[k]} at row {offset + i + 1} {b.complaint(float(values.reshape(len(values), -1)[i, k]))}")


def is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


#: The loads a file may bring, zero when their columns are absent: group -> (JSON key, label, unit).
_ZERO_WITHOUT = {"w_W": ("wind_W_mps", "wind", "m/s"), "f_ext_W": ("f_ext_W_N", "external force", "N"),
                 "tau_ext_B": ("tau_ext_B_Nm", "external moment", "N m")}


def trajectory_inputs(given: dict, rho: float, g: float, groups, exact: bool) -> list[Input]:
    """The physical inputs that are not the file's samples: rho and g (given, or ISA sea level and standard gravity;
    with ``--exact`` JSBSim's at the identification), and each load whose columns are absent (zero)."""
    out = [Input("rho_kgm3", "rho", float(rho), "kg/m^3", given["rho"],
                 "" if given["rho"] else ("JSBSim's at the identification" if exact else "ISA sea level")),
           Input("g_mps2", "g", float(g), "m/s^2", given["g"],
                 "" if given["g"] else ("JSBSim's at the identification" if exact else "standard gravity"))]
    out += [Input(key, label, (0.0, 0.0, 0.0), unit, False, f"no {group}_* columns")
            for group, (key, label, unit) in _ZERO_WITHOUT.items() if group not in groups]
    return out


def run(args: argparse.Namespace) -> int:
    given = {d: take(args, d)[1] for d in ("rho", "g")}
    check_writable_file(args.output, "--output")
    if os.path.exists(args.output) and os.path.exists(args.input) and os.path.samefile(args.output, args.input):
        raise CliError(f"--output {args.output} is the input file; choose another output")
    if args.exact and not args.aircraft.startswith("jsbsim:"):
        raise CliError(f"--exact needs a JSBSim aircraft (--aircraft jsbsim:NAME), got {args.aircraft!r}")
    blocks = _blocks(args.input, args.allow_extra_columns, args.chunk_rows)
    ahead = [next(blocks)]  # the header and the first two chunks are checked before anything is created
    ahead += [b for b in (next(blocks, None),) if b is not None]
    if len(ahead) == 1 and ahead[0]["t"].size < 3 and "j_W" not in ahead[0]:
        raise CliError("without jerk columns (j_W_*) at least 3 samples are needed to differentiate R(t)")
    if args.exact:
        return _run_exact(args, itertools.chain(ahead, blocks), ahead, given)
    ac = load_any_aircraft(args.aircraft)
    rho, g = (1.225 if args.rho is None else args.rho), (9.80665 if args.g is None else args.g)
    with atomic_stream(args.output) as fh:
        inv = StreamedInversion(ac, rho, g, lambda text: fh.write(text.encode("utf-8")),
                                FileSpacing(args.input, args.chunk_rows))
        for block in itertools.chain(ahead, blocks):
            inv.add(block)
        inv.finish()
    n, nf = inv.n, inv.n_infeasible
    print(defaults_text(trajectory_inputs(given, rho, g, ahead[0], exact=False)))
    print(f"ifd trajectory: {n} samples of {ac.name} -> {args.output} ({nf} infeasible; omega: {inv.omega_method})")
    return 1 if (args.require_feasible and nf) else 0


def _run_exact(args: argparse.Namespace, blocks, ahead: list, given: dict) -> int:
    """``--exact``: the closed form on the identified model and the exact inverse beside it, streamed."""
    with exact_setup(args.aircraft) as setup:
        ident = setup.ident
        rho = ident.rho_kgm3 if args.rho is None else args.rho
        g = float(np.linalg.norm(ident.g_W)) if args.g is None else args.g
        with atomic_stream(args.output) as fh:
            ex = ExactRows(setup, lambda text: fh.write(text.encode("utf-8")), args.exact_sweeps, args.input)
            inv = StreamedInversion(setup.aircraft, rho, g, None, FileSpacing(args.input, args.chunk_rows),
                                    rows=ex.add)
            for block in blocks:
                inv.add(block)
            inv.finish()
            if inv.n < MIN_SAMPLES:  # known only at the end of a stream (nothing is written: an atomic file)
                raise CliError(f"{args.input}: --exact needs at least {MIN_SAMPLES} samples (it differences the "
                               f"exact attitude), found {inv.n}")
            ex.finish()
    n, nf = inv.n, inv.n_infeasible
    print(defaults_text(trajectory_inputs(given, rho, g, ahead[0], exact=True)))
    print(f"ifd trajectory: {n} samples of {setup.aircraft.name} -> {args.output} ({nf} infeasible on the "
          f"identified model; omega: {inv.omega_method})")
    print(ex.stats.line())
    return 1 if (args.require_feasible and nf) or ex.stats.not_converged else 0
