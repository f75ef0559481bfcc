"""Section "JSBSim trim residuals along the circle": JSBSim's state derivatives at the IFD state (run_ic)."""
from __future__ import annotations

import numpy as np

from .. import figures
from ..model import FAIL, INFO, Check, Figure, Section, Table
from .base import NotAvailable, SectionSpec, planet_text
from .context import Context

TITLE = "JSBSim trim residuals along the circle"
CHECKS = (("jsbsim_force_residual", "JSBSim trim residual, forces / (m g)"),
          ("jsbsim_moment_residual", "JSBSim trim residual, moments / (q S b)"),
          ("jsbsim_branches", "every T >= 0 branch in JSBSim: largest residual"))
COLUMNS = ["phase_deg", "udot", "vdot", "wdot", "pdot", "qdot", "rdot", "F_x_N", "F_y_N", "F_z_N", "M_x_Nm",
           "M_y_Nm", "M_z_Nm", "force_rel", "moment_rel"]


def _phase_table(ctx: Context, sec: Section, js: dict) -> list[list]:
    res, trim = js["residuals"], js["trim"]
    fscale = float(trim["force_scale_N"])
    mscale = float(trim["moment_scale_Nm"])
    F = np.array([r["force_N"] for r in res], dtype=float)
    M = np.array([r["moment_Nm"] for r in res], dtype=float)
    ph = np.array([r["phase_deg"] for r in res], dtype=float)
    rows = [[r["phase_deg"], r["udot"], r["vdot"], r["wdot"], r["pdot"], r["qdot"], r["rdot"], *F[i], *M[i],
             float(np.abs(F[i]).max() / fscale), float(np.abs(M[i]).max() / mscale)] for i, r in enumerate(res)]
    sec.paragraphs.append(
        f"JSBSim {js.get('jsbsim_version', '')} evaluates its six state derivatives (run_ic, no time step) at the "
        f"IFD state transferred through the frame map of docs/conventions.md at {len(res)} phases, F_ext = "
        f"{js['tension_N']:.6g} N. Forces are scaled by m g = {fscale:.6g} N, moments by q S b = {mscale:.6g} N m; "
        f"rho = {trim.get('rho_kgm3', float('nan')):.7g} kg/m^3 and g = {trim.get('g_mps2', float('nan')):.8g} m/s^2 "
        "are read from JSBSim at the aircraft so that both sides solve the same problem. Planet: "
        + planet_text(js.get("planet")) + ".")
    sec.tables.append(Table("jsbsim_residuals", "JSBSim state derivatives at the IFD state (SI, FLU)", COLUMNS, rows,
                            display=["phase_deg", "udot", "vdot", "wdot", "pdot", "qdot", "rdot", "force_rel",
                                     "moment_rel"],
                            note="udot..wdot in m/s^2 and pdot..rdot in rad/s^2 (FLU body axes); F, M are m a and "
                                 "I omega_dot."))
    curves = {f"F_{a} / m g": F[:, j] / fscale for j, a in enumerate("xyz")}
    curves.update({f"M_{a} / q S b": M[:, j] / mscale for j, a in enumerate("xyz")})
    fig = Figure("jsbsim_residuals", "JSBSim residuals against the phase (log scale)",
                 "Exact zeros are drawn at 1e-18.", data=["jsbsim_residuals"])
    fig.files = figures.residual_figure(ctx.out / "figures" / fig.id, ph, curves,
                                        ctx.case.tolerances["jsbsim_force_residual_rel"])
    sec.figures.append(fig)
    return rows


def _branches(ctx: Context, sec: Section, js: dict) -> None:
    br_res = js.get("branch_residuals") or {}
    if js["errors"].get("branch_residuals"):
        sec.checks.append(Check("jsbsim_branches", "every T >= 0 branch in JSBSim: residual / (m g)", FAIL,
                                detail=f"failed: {js['errors']['branch_residuals']}"))
        return
    bl = br_res.get("branches")
    if not bl:
        return
    bcols = ["alpha_deg", "thrust_N", "positive_thrust", "in_validity", "picked", "max_force_residual_rel",
             "max_moment_residual_rel", "saturated", "deflections_deg"]
    sec.tables.append(Table("jsbsim_branches", f"Every branch of eq. 37 at F_ext = {br_res.get('F_ext_N', 0):.6g} N; "
                            "each T >= 0 branch put into JSBSim", bcols, [[b.get(k) for k in bcols] for b in bl],
                            note=f"{br_res.get('points')} phases per branch, with the deflections eq. 28 "
                                 "requires (beyond the limits where a branch needs more: saturated)."))
    pos = [b for b in bl if b.get("positive_thrust")]
    if pos:
        worst = max(max(b.get("max_force_residual_rel", float("nan")), b.get("max_moment_residual_rel", float("nan")))
                    for b in pos)
        sec.checks.append(Check.within("jsbsim_branches", "every T >= 0 branch in JSBSim: largest residual "
                                       "(forces / m g, moments / q S b)", worst,
                                       ctx.case.tolerances["jsbsim_force_residual_rel"], "",
                                       f"{len(pos)} of {len(bl)} branches have T >= 0"))


def _sweep_table(sec: Section, js: dict) -> None:
    sweep = js["residual_sweep"]
    scols = list(sweep[0].keys())
    hl_rows = [i for i, r in enumerate(sweep) if r["F_ext_N"] == js["tension_N"]]
    sec.tables.insert(0, Table("jsbsim_residual_sweep", "Largest JSBSim residual per tension of the sweep", scols,
                               [[r.get(k) for k in scols] for r in sweep], highlight=hl_rows,
                               note="closed_form_force_rel: the same check with the Sec. IV closed-form state, "
                                    "which assumes uniform gravity (JSBSim's points to the planet's centre)."))


def _info(sec: Section, trim: dict) -> None:
    for key in ("closed_form", "exact"):
        part = trim.get(key)
        if isinstance(part, dict):
            sec.checks.append(Check(f"residual_{key}", f"residuals with the {key.replace('_', ' ')} IFD state", INFO,
                                    part.get("max_force_residual_rel"), None, "", "",
                                    f"forces/(m g) {part.get('max_force_residual_rel', float('nan')):.3g}, "
                                    f"moments/(q S b) {part.get('max_moment_residual_rel', float('nan')):.3g}: "
                                    f"{part.get('note', '')}"))


def render(ctx: Context) -> Section:
    tol = ctx.case.tolerances
    js = ctx.jsbsim
    sec = Section("jsbsim_residuals", TITLE)
    if js["errors"].get("trim_residuals"):
        raise RuntimeError(f"JSBSim trim residuals failed: {js['errors']['trim_residuals']}")
    if not js.get("residuals"):
        raise NotAvailable("the JSBSim checks returned no residuals")
    trim = js["trim"]
    rows = _phase_table(ctx, sec, js)
    n = len(js["residuals"])
    fr, mr = js["max_force_residual_rel"], js["max_moment_residual_rel"]
    where = f"at F_ext = {js['tension_N']:.6g} N, {n} phases"
    if js["errors"].get("trim_sweep"):
        raise RuntimeError(f"JSBSim residuals over the sweep failed: {js['errors']['trim_sweep']}")
    sweep = js.get("residual_sweep")
    if sweep:
        fr = max([fr] + [r["max_force_residual_rel"] for r in sweep])
        mr = max([mr] + [r["max_moment_residual_rel"] for r in sweep])
        where = f"max over {len(sweep)} tensions x {n} phases"
        _sweep_table(sec, js)
    if js["errors"].get("run_checks"):
        sec.checks.append(Check("jsbsim_run_checks", "ifd.jsbsim.checks.run_checks() completed", FAIL,
                                detail=f"{js['errors']['run_checks']} (the checks below ran part by part instead)"))
    sec.checks.append(Check.within("jsbsim_force_residual", CHECKS[0][1], fr, tol["jsbsim_force_residual_rel"], "",
                                   where))
    sec.checks.append(Check.within("jsbsim_moment_residual", CHECKS[1][1], mr, tol["jsbsim_moment_residual_rel"], "",
                                   where))
    _info(sec, trim)
    _branches(ctx, sec, js)
    if trim.get("limit"):
        sec.paragraphs.append(f"What limits the figure: {trim['limit']}")
    sec.results = {"jsbsim_version": js.get("jsbsim_version"), "tension_N": js["tension_N"],
                   "max_force_residual_rel": fr, "max_moment_residual_rel": mr, "per_tension": sweep,
                   "branches": (js.get("branch_residuals") or {}).get("branches"),
                   "rho_kgm3": trim.get("rho_kgm3"), "g_mps2": trim.get("g_mps2"),
                   "residuals": [dict(zip(COLUMNS, r)) for r in rows]}
    return sec


SPEC = SectionSpec("jsbsim_residuals", TITLE, render, CHECKS, "jsbsim")
