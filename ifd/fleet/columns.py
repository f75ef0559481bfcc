"""The fleet table's columns: their names, order and empty values (one schema for every chunk and every row)."""
from __future__ import annotations

import math

import numpy as np

_VARS = ("alpha_deg", "beta_deg", "theta_deg", "phi_deg", "throttle", "thrust_N", "aileron_deg", "elevator_deg",
         "rudder_deg")
#: JSBSim's six accelerations (FRD body axes), SI.
RESIDUALS = ("udot_mps2", "vdot_mps2", "wdot_mps2", "pdot_radps2", "qdot_radps2", "rdot_radps2")
_DIFFS = ("alpha_deg", "beta_deg", "theta_deg", "phi_deg", "aileron_deg", "elevator_deg", "rudder_deg", "throttle",
          "thrust_pct")
#: FGTrim's tolerances carried to the variables (degrees; the surfaces as normalised commands).
TOLERANCES = ("alpha", "theta", "throttle", "aileron_cmd", "elevator_cmd", "rudder_cmd")
_CMDS = ("aileron_cmd", "elevator_cmd", "rudder_cmd")

_STR, _F, _B, _I = "", math.nan, False, 0
#: name -> empty value (its type is the column's type)
COLUMNS = {
    "aircraft": _STR, "status": _STR, "reason": _STR, "n_engines": _I, "speed_source": _STR, "condition": _STR,
    "constraint": _STR, "speed_mps": _F, "altitude_m": _F, "climb_deg": _F, "bank_deg": _F, "turn_rate_radps": _F,
    "fgtrim_problem": _B, "fgtrim_converged": _B, "fgtrim_mode": _STR, "fgtrim_reason": _STR,
    **{f"fgtrim_{k}": _F for k in _VARS + _CMDS + RESIDUALS}, "fgtrim_passes": _I, "fgtrim_s": _F,
    "fgtrim_holds": _B, "fgtrim_in_exact_ratio": _F,
    "exact_available": _B, "exact_converged": _B, "exact_category": _STR,
    "exact_reason_category": _STR, "exact_reason": _STR,
    **{f"exact_{k}": _F for k in _VARS + _CMDS + RESIDUALS}, "exact_passes": _I, "exact_s": _F,
    "exact_rest_passes": _I, "exact_fcs_moved_deg": _F,
    **{f"tol_{k}": _F for k in TOLERANCES},
    "ifd_identified": _B, "ifd_feasible": _B, "ifd_reason": _STR, **{f"ifd_{k}": _F for k in _VARS},
    "ident_s": _F,
    **{f"err_{k}": _F for k in _DIFFS}, **{f"fg_minus_exact_{k}": _F for k in _DIFFS + _CMDS}, "pair_s": _F,
}


def blank_row() -> dict:
    return dict(COLUMNS)


def variables(prefix: str, alpha, beta, theta, phi, throttle, thrust_N, u_rad, v_dot_FRD=None,
              omega_dot_FRD=None) -> dict:
    """The variable columns of one side (angles in degrees; residuals when given)."""
    u = np.degrees(np.asarray(u_rad, dtype=float))
    out = {f"{prefix}_alpha_deg": math.degrees(alpha), f"{prefix}_beta_deg": math.degrees(beta),
           f"{prefix}_theta_deg": math.degrees(theta), f"{prefix}_phi_deg": math.degrees(phi),
           f"{prefix}_throttle": float(throttle), f"{prefix}_thrust_N": float(thrust_N),
           f"{prefix}_aileron_deg": float(u[0]), f"{prefix}_elevator_deg": float(u[1]),
           f"{prefix}_rudder_deg": float(u[2])}
    if v_dot_FRD is not None:
        res = np.concatenate([np.asarray(v_dot_FRD, dtype=float), np.asarray(omega_dot_FRD, dtype=float)])
        out.update({f"{prefix}_{k}": float(x) for k, x in zip(RESIDUALS, res)})
    return out


def to_columns(rows: list[dict]) -> dict:
    """Rows as the store's columns (numpy arrays in :data:`COLUMNS`' order and types)."""
    out = {}
    for k, empty in COLUMNS.items():
        vals = [r[k] for r in rows]
        if isinstance(empty, str):
            out[k] = np.array(vals, dtype=object)
        elif isinstance(empty, bool):
            out[k] = np.array(vals, dtype=bool)
        elif isinstance(empty, int):
            out[k] = np.array(vals, dtype=np.int64)
        else:
            out[k] = np.array(vals, dtype=float)
    return out
