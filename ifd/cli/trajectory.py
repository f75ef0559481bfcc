"""``ifd trajectory``: the general IFD (seed 000 Sec. III) on a sampled trajectory from a CSV file."""
from __future__ import annotations

import argparse

import numpy as np

from . import CliError

REQUIRED = ["t"] + [f"{q}_W_{ax}" for q in ("p", "v", "a") for ax in "xyz"]
OPTIONAL = {"j_W": "jerk", "s_W": "snap", "w_W": "wind", "w_dot_W": "wind rate", "f_ext_W": "external force",
            "tau_ext_B": "external moment"}


def register(sub) -> None:
    p = sub.add_parser(
        "trajectory", help="inverse flight dynamics of a sampled trajectory (CSV in, CSV out)",
        description="Attitude, angular velocity, thrust, angle of attack, moment coefficients and deflections "
        "for a CoM trajectory (seed 000 Sec. III). Input columns: " + ", ".join(REQUIRED)
        + "; optional groups (x, y, z each): " + ", ".join(f"{k}_* ({v})" for k, v in OPTIONAL.items()) + ".",
    )
    p.add_argument("--aircraft", required=True, help="aircraft NAME (aircraft/NAME/NAME.toml) or path to a .toml")
    p.add_argument("--input", required=True, help="trajectory CSV")
    p.add_argument("--output", required=True, help="output CSV (written atomically)")
    p.add_argument("--rho", type=float, default=1.225, help="air density [kg/m^3] (default 1.225)")
    p.add_argument("--g", type=float, default=9.80665, help="gravity [m/s^2] (default 9.80665)")
    p.set_defaults(func=run)


def read_trajectory_csv(path: str) -> dict:
    """Columns of a trajectory CSV as arrays; raises CliError with a one-line reason."""
    import pandas as pd

    try:
        df = pd.read_csv(path)
    except FileNotFoundError:
        raise CliError(f"input file {path} does not exist") from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise CliError(f"{path}: not a readable CSV ({str(exc).splitlines()[0]})") from None
    missing = [c for c in REQUIRED if c not in df.columns]
    if missing:
        raise CliError(f"{path}: missing column(s) {', '.join(missing)}")
    if len(df) == 0:
        raise CliError(f"{path}: no rows")
    out = {}
    groups = {"p_W": None, "v_W": None, "a_W": None, **{k: None for k in OPTIONAL}}
    for key in groups:
        cols = [f"{key}_{ax}" for ax in "xyz"]
        present = [c for c in cols if c in df.columns]
        if not present:
            continue
        if len(present) != 3:
            raise CliError(f"{path}: column group {key}_* needs x, y and z (found {', '.join(present)})")
        out[key] = _numeric(df[cols], path)
    out["t"] = _numeric(df[["t"]], path)[:, 0]
    if len(out["t"]) > 1 and np.any(np.diff(out["t"]) <= 0):
        i = int(np.flatnonzero(np.diff(out["t"]) <= 0)[0]) + 1
        raise CliError(f"{path}: time is not strictly increasing at row {i + 1} (t = {out['t'][i]:g})")
    return out


def _numeric(frame, path) -> np.ndarray:
    try:
        arr = frame.to_numpy(dtype=float)
    except (TypeError, ValueError):
        raise CliError(f"{path}: non-numeric values in column(s) {', '.join(frame.columns)}") from None
    bad = ~np.isfinite(arr)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        raise CliError(f"{path}: NaN or empty value in column {frame.columns[c]} at row {r + 1}")
    return arr


def run(args: argparse.Namespace) -> int:
    from ..aircraft import load_aircraft
    from ..atomic import atomic_write_text
    from ..inverse import invert
    from ..views import trajectory_frame

    if not (args.rho > 0 and args.g > 0):
        raise CliError("--rho and --g must be > 0")
    ac = load_aircraft(args.aircraft)
    cols = read_trajectory_csv(args.input)
    n = cols["t"].size
    if "j_W" not in cols and n < 3:
        raise CliError("without jerk columns (j_W_*) at least 3 samples are needed to differentiate R(t)")
    res = invert(ac, cols["t"], cols["p_W"], cols["v_W"], cols["a_W"], j_W=cols.get("j_W"), s_W=cols.get("s_W"),
                 w_W=cols.get("w_W"), w_dot_W=cols.get("w_dot_W"), f_ext_W=cols.get("f_ext_W"),
                 tau_ext_B=cols.get("tau_ext_B"), rho=args.rho, g=args.g)
    atomic_write_text(args.output, trajectory_frame(res).to_csv(index=False))
    nf = int((~res.feasible).sum())
    print(f"ifd trajectory: {n} samples of {ac.name} -> {args.output} ({nf} infeasible; omega: {res.omega_method})")
    return 0
