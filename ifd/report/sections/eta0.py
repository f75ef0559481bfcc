"""Section "No tether (eta = 0)": the IFD at F_ext = 0, the classical turn, and JSBSim's turn trim beside the IFD."""
from __future__ import annotations

import numpy as np

from ...compare.sweep import classical_turn, solution_summary
from ...jsbsim.results import TurnTrimRow
from .. import figures
from ..model import FAIL, INFO, Check, Figure, Section, Table
from .base import NotAvailable, SectionSpec, short
from .context import Context

TITLE = "No tether (eta = 0): IFD, classical turn and JSBSim's turn trim"
CHECKS = (("eta0_jsbsim_force", "the case's circle untethered (eta = 0) in JSBSim: trim residual, forces / (m g)"),
          ("eta0_jsbsim_moment", "the case's circle untethered (eta = 0) in JSBSim: trim residual, moments / (q S b)"),
          ("turn_trim_alpha", "JSBSim turn trim vs IFD: alpha difference within the trim tolerance"))
CLASSICAL_TITLE = "eta = 0: tan(mu) = v0^2/(g r) (eq. 41 at eta = 0)"
COLUMNS = ["speed_mps", "phi_cmd_deg", "radius_m", "phi_deg_jsbsim", "beta_deg_jsbsim", "alpha_deg_jsbsim",
           "thrust_N_jsbsim", "mu_deg_ifd", "phi_deg_ifd", "alpha_deg_ifd", "thrust_N_ifd", "mu_classical_deg",
           "d_alpha_deg", "d_thrust_N", "tol_alpha_deg", "tol_thrust_N"]

SHOWN = ["speed_mps", "phi_cmd_deg", "radius_m", "phi_deg_jsbsim", "beta_deg_jsbsim", "mu_deg_ifd", "phi_deg_ifd",
         "d_alpha_deg", "tol_alpha_deg", "d_thrust_N", "tol_thrust_N"]


def _ifd_part(ctx: Context, sec: Section) -> None:
    c, tol = ctx.case, ctx.case.tolerances
    d = solution_summary(ctx.sweep.eta0)
    turn = classical_turn(d, c.speed_mps, c.g_mps2)
    e = d["euler_frd_deg"]
    sec.tables.append(Table("eta0_ifd", "IFD at F_ext = 0 on the case circle beside the classical turn",
                            ["quantity", "IFD", "classical", "unit"],
                            [["wind-axis bank mu", d["bank_deg"], turn.mu_classical_deg, "deg"],
                             ["Euler roll phi (JSBSim convention)", e["phi"], "", "deg"],
                             ["Euler pitch theta", e["theta"], "", "deg"],
                             ["alpha", d["alpha_deg"], "", "deg"], ["thrust", d["thrust_N"], "", "N"]]))
    sec.checks.append(Check("classical_turn", CLASSICAL_TITLE, INFO, turn.tan_rel, None, "<=", "",
                            "an identity, not a check: eq. 41 at eta = 0 is the classical relation itself (relative "
                            "difference of tan(mu), rounding only); the independent comparison is JSBSim's residual "
                            "of this circle below"))
    _jsbsim_eta0(ctx, sec)
    sec.results["ifd"] = {"bank_deg": d["bank_deg"], "mu_classical_deg": turn.mu_classical_deg,
                          "tan_mu_rel": turn.tan_rel,
                          "euler_frd_deg": e, "alpha_deg": d["alpha_deg"], "thrust_N": d["thrust_N"]}


def _jsbsim_eta0(ctx: Context, sec: Section) -> None:
    """The case's circle (same radius and speed) at F_ext = 0 put into JSBSim: its residual is the IFD turn's."""
    c, tol = ctx.case, ctx.case.tolerances
    if not c.checks["jsbsim"]:
        for i, t in CHECKS[:2]:
            sec.checks.append(Check.not_run(i, t, "switched off in the case file ([checks] jsbsim = false)"))
        return
    try:
        tr = ctx.jsbsim_eta0.trim
        if tr is None:
            raise RuntimeError(ctx.jsbsim_eta0.errors.get("trim_residuals") or "no trim residuals")
    except Exception as exc:  # noqa: BLE001 - the JSBSim run failed: these checks fail, the IFD part stands
        for i, t in CHECKS[:2]:
            sec.checks.append(Check(i, t, FAIL, detail=f"JSBSim failed: {exc}"))
        return
    where = f"{len(tr.exact.residuals)} phases, F_ext = 0"
    sec.checks.append(Check.within(CHECKS[0][0], CHECKS[0][1], tr.exact.max_force_residual_rel,
                                   tol["jsbsim_force_residual_rel"], "", where))
    sec.checks.append(Check.within(CHECKS[1][0], CHECKS[1][1], tr.exact.max_moment_residual_rel,
                                   tol["jsbsim_moment_residual_rel"], "", where))
    sec.results["jsbsim_eta0"] = {"force_residual_rel": tr.exact.max_force_residual_rel,
                                  "moment_residual_rel": tr.exact.max_moment_residual_rel,
                                  "points": len(tr.exact.residuals)}


def _sideslip_paragraph(tt: list[TurnTrimRow]) -> str:
    """Why JSBSim's turn trim sideslips, with the numbers of the banked trim that sideslips most."""
    r = max(tt, key=lambda row: abs(row.beta_deg_jsbsim))
    phi_from_mu = np.degrees(np.arctan(np.tan(np.radians(r.mu_deg_ifd)) / np.cos(np.radians(r.alpha_deg_ifd))))
    return (f"Why JSBSim's turn trim sideslips (its trim at V = {r.speed_mps:g} m/s, phi = {r.phi_cmd_deg:g} deg): "
            f"FGTrim's turn mode imposes psi_dot = g tan(phi)/V = {r.psidot_rad_s:.4g} rad/s with phi its Euler "
            "roll. A coordinated turn at that rate has tan(mu) = V psi_dot/g for the wind-axis bank mu, so the IFD "
            f"flies mu = {r.mu_deg_ifd:.4g} deg (equal to JSBSim's roll by construction, not a check), and its Euler "
            f"roll is larger: tan(phi) = tan(mu)/cos(alpha) gives {phi_from_mu:.4g} deg at alpha = "
            f"{r.alpha_deg_ifd:.4g} deg (the IFD's own Euler roll: {r.phi_deg_ifd:.4g} deg). Held at the smaller "
            f"roll {r.phi_deg_jsbsim:.4g} deg, JSBSim's lift is tilted too little to turn at that rate and the trim "
            f"makes up the side force with a sideslip beta = {r.beta_deg_jsbsim:.4g} deg.")


def _turn_trim_rows(ctx: Context, sec: Section) -> list[TurnTrimRow] | None:
    """The converged JSBSim turn trims, or None after recording why there are none."""
    c = ctx.case
    title = CHECKS[2][1]
    try:
        if not (c.checks["jsbsim"] and c.checks["turn_trim"]):
            raise NotAvailable("switched off in the case file ([checks] jsbsim / turn_trim)")
        js = ctx.jsbsim
    except NotAvailable as exc:
        sec.paragraphs.append(f"JSBSim turn trim: not available: {exc}")
        sec.checks.append(Check.not_run("turn_trim_alpha", title, f"not available: {exc}"))
        return None
    except Exception as exc:  # noqa: BLE001 - the JSBSim run failed: that check fails, the IFD part stands
        sec.paragraphs.append(f"JSBSim turn trim failed: {type(exc).__name__}: {exc}")
        sec.checks.append(Check("turn_trim_alpha", title, FAIL, detail=f"JSBSim checks failed: {exc}"))
        return None
    why = js.errors.get("turn_trim_comparison") or js.errors.get("bridge")
    if why:
        sec.paragraphs.append(f"JSBSim turn trim failed: {why}")
        sec.checks.append(Check("turn_trim_alpha", title, FAIL, detail=f"JSBSim turn trim failed: {why}"))
        return None
    if js.turn_trim is None or not js.turn_trim.rows:
        sec.checks.append(Check.not_run("turn_trim_alpha", title, "the JSBSim checks returned no turn trim"))
        return None
    tt = js.turn_trim.rows
    for r in tt:
        if not r.trim_ok:
            sec.checks.append(Check(f"turn_trim_failed_{r.speed_mps:g}_{r.phi_cmd_deg:g}",
                                    f"JSBSim turn trim at V = {short(r.speed_mps)} m/s, phi = {short(r.phi_cmd_deg)} "
                                    "deg did not converge", INFO, detail=str(r.trim_failure)))
    tt = [r for r in tt if r.trim_ok]
    if not tt:
        sec.checks.append(Check("turn_trim_alpha", title, FAIL, detail="no JSBSim turn trim converged"))
        return None
    return tt


def _turn_trim_checks(sec: Section, tt: list[TurnTrimRow]) -> None:
    level = [row for row in tt if abs(row.phi_cmd_deg) == 0.0]
    banked = [row for row in tt if abs(row.phi_cmd_deg) > 0.0]
    if level:
        worst = max(level, key=lambda row: abs(row.d_alpha_deg) / row.tol_alpha_deg)
        ratio = abs(worst.d_alpha_deg) / worst.tol_alpha_deg
        sec.checks.append(Check.within("turn_trim_alpha", CHECKS[2][1] + " (wings level, where the models agree)",
                                       ratio, 1.0, "x trim tol",
                                       f"|d_alpha| = {abs(worst.d_alpha_deg):.3g} deg against FGTrim's "
                                       f"{worst.tol_alpha_deg:.3g} deg at V = {worst.speed_mps:g} m/s"))
    else:
        sec.checks.append(Check.not_run("turn_trim_alpha", CHECKS[2][1], "no wings-level trim in the grid"))
    if banked:
        worst = max(abs(r.mu_deg_ifd - r.phi_deg_jsbsim) for r in banked)
        sec.checks.append(Check("turn_trim_rate", "banked turns: the IFD's wind-axis bank mu minus JSBSim's "
                                "trimmed Euler roll", INFO, worst, None, "<=", "deg",
                                f"an identity, not a check: the IFD circle's radius is derived from JSBSim's roll "
                                f"(psi_dot = g tan(phi)/V = g tan(mu)/V); {len(banked)} banked trims"))
    if banked:  # one finding for every banked trim (the table of the section has each row)
        betas = [r.beta_deg_jsbsim for r in banked]
        d_alpha = max(abs(r.d_alpha_deg) for r in banked)
        sec.checks.append(Check("turn_trim_banked", f"banked turns ({len(banked)} trims): JSBSim's trim sideslips",
                                INFO, None, None, "<=", "",
                                f"beta from {min(betas):.3g} to {max(betas):.3g} deg; alpha differs from the IFD's "
                                f"by at most {d_alpha:.3g} deg; each trim is a row of the table 'JSBSim turn trim' "
                                "in the section"))


def _figure(ctx: Context, tt: list[TurnTrimRow]) -> Figure:
    def get(rows, k):
        return np.array([np.nan if getattr(r, k) is None else getattr(r, k) for r in rows], dtype=float)

    keys = ("Euler roll: IFD - JSBSim trim [deg]", "sideslip JSBSim's trim needs [deg]", "alpha: JSBSim - IFD [deg]")
    panels: dict = {k: {} for k in keys}
    for phi_cmd in sorted({row.phi_cmd_deg for row in tt}):
        rows = sorted([r for r in tt if r.phi_cmd_deg == phi_cmd], key=lambda r: r.speed_mps)
        v = get(rows, "speed_mps")
        lab = f"phi = {phi_cmd:g} deg"
        panels[keys[0]][lab] = (v, get(rows, "phi_deg_ifd") - get(rows, "phi_deg_jsbsim"))
        panels[keys[1]][lab] = (v, get(rows, "beta_deg_jsbsim"))
        panels[keys[2]][lab] = (v, get(rows, "d_alpha_deg"))
    fig = Figure("eta0_turn_trim", "JSBSim turn trim beside the IFD coordinated turn",
                 "JSBSim's turn trim holds the Euler roll phi with psi_dot = g tan(phi)/V; the IFD's coordinated turn "
                 "at that rate has wind-axis bank mu = phi_JSBSim but a larger Euler roll, and JSBSim's trim flies "
                 "the turn with a sideslip instead. Grey: FGTrim's own tolerance converted into alpha.",
                 data=["eta0_turn_trim"])
    level = sorted(tt, key=lambda r: r.speed_mps)
    tol = {}
    for r in level:  # FGTrim's tolerance in alpha per speed (the same at every bank), the band of the alpha panel
        tol.setdefault(r.speed_mps, r.tol_alpha_deg)
    band = {keys[2]: (np.array(list(tol)), np.array(list(tol.values())), "FGTrim's tolerance in alpha")}
    fig.files = figures.xy_figure(ctx.out / "figures" / fig.id, panels, "speed [m/s]", bands=band)
    return fig


def render(ctx: Context) -> Section:
    sec = Section("eta0", TITLE)
    _ifd_part(ctx, sec)
    tt = _turn_trim_rows(ctx, sec)
    if tt is None:
        return sec
    rows = [[getattr(row, k) for k in COLUMNS] for row in tt]
    sec.tables.append(Table("eta0_turn_trim", "JSBSim turn trim (FGTrim mode 5) beside the IFD coordinated turn at "
                            "the same speed and turn rate", COLUMNS, rows, display=SHOWN,
                            note="tol_* convert FGTrim's own tolerance (udot..wdot 1e-3 ft/s^2, pdot..rdot 1e-4 "
                                 "rad/s^2) into alpha and thrust."))
    _turn_trim_checks(sec, tt)
    banked = [row for row in tt if abs(row.phi_cmd_deg) > 0.0]
    if banked:
        sec.paragraphs.append(_sideslip_paragraph(banked))
    sec.figures.append(_figure(ctx, tt))
    sec.results["turn_trim"] = [dict(zip(COLUMNS, r)) for r in rows]
    return sec


SPEC = SectionSpec("eta0", TITLE, render, CHECKS, "ifd")
