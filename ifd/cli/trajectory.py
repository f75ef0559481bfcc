"""``ifd trajectory``: the general IFD (Franchi & Gabellieri Sec. III) on a sampled trajectory from a CSV file.

Which columns make which output analytic (nothing differentiated over the samples):

- attitude ``R_W_B``, alpha, thrust, C_L, C_D: always -- they are pointwise in ``p, v, a`` (and ``w_W_*``,
  ``f_ext_W_*`` when given);
- ``omega_B`` (eq. 24): with the jerk ``j_W_*``, plus ``w_dot_W_*`` when ``w_W_*`` is given and
  ``f_ext_dot_W_*`` when ``f_ext_W_*`` is given (a wind or force without its rate column is differentiated over
  the samples); without ``j_W_*`` it is the numerical dR/dt;
- ``omega_dot_B``, hence C_l, C_m, C_n and the deflections: additionally the snap ``s_W_*``, plus
  ``w_ddot_W_*`` and ``f_ext_ddot_W_*`` for a wind or force (the analytic omega along the Taylor jet of those
  columns); otherwise central differences of ``omega_B`` over the samples.

A rate column without its quantity, or without the jerk (snap) it is used with, is refused: it would be
ignored. The printed ``omega:`` says which way each was obtained. The first line(s) printed say every physical input the
run took by default (:mod:`ifd.cli.defaults`): rho and g not given, and a wind, external force or moment that is
zero because its columns are absent.

The file is read, checked and inverted ``--chunk-rows`` rows at a time and the output appended to a temp file
beside ``--output``, renamed into place at the end (nothing is left on an error or SIGINT): the memory is that
of one chunk and its context rows (:func:`ifd.inverse.invert.window_context`) for any length of file, and the rows
are those of one inversion of the whole file, bit for bit (:mod:`ifd.cli.trajectory_stream`). Its run is
:mod:`ifd.cli.trajectory_run`.
"""
from __future__ import annotations

from . import bounded, command_parser
from .defaults import track_defaults

SWEEPS = 3  # ifd.jsbsim.exact.path.SWEEPS (checked by a test; the heavy module is imported only with --exact)

REQUIRED = ["t"] + [f"{q}_W_{ax}" for q in ("p", "v", "a") for ax in "xyz"]
OPTIONAL = {"j_W": "jerk", "s_W": "snap", "w_W": "wind", "w_dot_W": "wind rate", "w_ddot_W": "wind second rate",
            "f_ext_W": "external force", "f_ext_dot_W": "external force rate",
            "f_ext_ddot_W": "external force second rate", "tau_ext_B": "external moment"}
GROUPS = ("p_W", "v_W", "a_W") + tuple(OPTIONAL)
#: A group that is used only together with others (a rate without its quantity, or a rate where nothing is
#: analytic, would be silently ignored or mean a rate of zero): group -> the groups it needs.
NEEDS = {"s_W": ("j_W",), "w_dot_W": ("w_W", "j_W"), "w_ddot_W": ("w_dot_W", "s_W"),
         "f_ext_dot_W": ("f_ext_W", "j_W"), "f_ext_ddot_W": ("f_ext_dot_W", "s_W")}
KNOWN_COLUMNS = ["t"] + [f"{g}_{ax}" for g in GROUPS for ax in "xyz"]
#: The columns held to physical bounds: group -> quantity of :data:`ifd.io.limits.LIMITS`.
BOUNDED = {"t": "time", "p_W": "position", "v_W": "velocity", "a_W": "acceleration", "w_W": "wind"}
#: Rows per window by default (:mod:`ifd.cli.trajectory_stream`): with ~2.7 KB per row inside ``invert`` about
#: 60 MB, whatever the file's length.
CHUNK_ROWS = 20_000


def register(sub) -> None:
    p = command_parser(
        sub, "trajectory",
        description="Attitude, angular velocity, thrust, angle of attack, moment coefficients and deflections "
        "for a CoM trajectory (Franchi & Gabellieri Sec. III). Input columns: " + ", ".join(REQUIRED)
        + "; optional groups (x, y, z each): " + ", ".join(f"{k}_* ({v})" for k, v in OPTIONAL.items())
        + ". omega_B is analytic with j_W_* (and w_dot_W_*, f_ext_dot_W_* when wind or force vary), omega_dot_B "
        "also with s_W_*, w_ddot_W_*, f_ext_ddot_W_*.",
    )
    p.add_argument("--aircraft", required=True, help="aircraft NAME (aircraft/NAME/NAME.toml) or path to a .toml")
    p.add_argument("--input", required=True, help="trajectory CSV")
    p.add_argument("--output", required=True, help="output CSV (written atomically)")
    p.add_argument("--rho", type=bounded("rho"), default=None,
                   help="air density [kg/m^3] (default 1.225; with --exact the identification's)")
    p.add_argument("--g", type=bounded("g"), default=None,
                   help="gravity [m/s^2] (default 9.80665; with --exact the identification's)")
    p.add_argument("--exact", action="store_true",
                   help="jsbsim:NAME only: beside the closed form on the identified model, the exact inverse on the "
                        "unmodified aircraft (exact_* columns: attitude, rates and controls at which JSBSim's six "
                        "accelerations equal the path's; diff_* = closed form minus exact; the six residuals); exit 1 when a "
                        "sample has no exact solution")
    p.add_argument("--exact-sweeps", type=int, choices=range(1, 9), default=SWEEPS, metavar="K",
                   help=f"attitude <-> rate sweeps of --exact (default {SWEEPS})")
    p.add_argument("--allow-extra-columns", action="store_true",
                   help="ignore input columns that are not part of the format (default: refuse them)")
    p.add_argument("--require-feasible", action="store_true", help="exit 1 when any sample is infeasible")
    p.add_argument("--chunk-rows", type=bounded("chunk_rows"), default=CHUNK_ROWS, metavar="N",
                   help=f"rows read and inverted at a time (default {CHUNK_ROWS}): memory stays bounded for any "
                        "file length, the output is the same for every N")
    p.set_defaults(func="ifd.cli.trajectory_run:run")
    track_defaults(p, "rho", "g")
