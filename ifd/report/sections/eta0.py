"""Section "No tether (eta = 0)": the IFD at F_ext = 0, the classical turn, and JSBSim's turn trim beside the IFD."""
from __future__ import annotations

import numpy as np

from ifd.compare.tension_sweep import classical_turn, solution_summary
from ...jsbsim.results import TurnTrimRow
from .. import figures
from ifd.report.content import FAIL, INFO, Check, Figure, Section, Table
from .base import NotAvailable, SectionSpec, circle_trim, residual_checks, short
from .context import Context
from ifd.jsbsim.bridge.quiet_import import reraise_interrupt

TITLE = "No tether (eta = 0): IFD, classical turn and JSBSim's turn trim"
CHECKS = (("eta0_jsbsim_force", "the case's circle untethered (eta = 0) in JSBSim: trim residual, forces / (m g)"),
          ("eta0_jsbsim_moment", "the case's circle untethered (eta = 0) in JSBSim: trim residual, moments / (q S b)"),
          ("turn_trim_alpha", "JSBSim turn trim vs IFD: alpha difference within the trim tolerance"),
          ("turn_trim_banked_residual", "banked turns like for like (beta = 0 on both sides): the IFD's coordinated "
                                        "turn put into JSBSim, largest residual (forces / m g, moments / q S b)"))
CLASSICAL_TITLE = "eta = 0: tan(mu) = v0^2/(g r) (eq. 41 at eta = 0)"
COLUMNS = ["speed_mps", "phi_cmd_deg", "radius_m", "phi_deg_jsbsim", "beta_deg_jsbsim", "alpha_deg_jsbsim",
           "thrust_N_jsbsim", "mu_deg_ifd", "phi_deg_ifd", "alpha_deg_ifd", "thrust_N_ifd", "mu_classical_deg",
           "d_alpha_deg", "d_thrust_N", "tol_alpha_deg", "tol_thrust_N"]

SHOWN = ["speed_mps", "phi_cmd_deg", "radius_m", "phi_deg_jsbsim", "beta_deg_jsbsim", "mu_deg_ifd", "phi_deg_ifd",
         "d_alpha_deg", "tol_alpha_deg", "d_thrust_N", "tol_thrust_N"]


def _ifd_part(ctx: Context) -> tuple[Table, Check, dict]:
    """The IFD at F_ext = 0 beside the classical turn: its table, the identity shown as information, its results."""
    c = ctx.case
    d = solution_summary(ctx.sweep.eta0)
    turn = classical_turn(d, c.speed_mps, c.g_mps2)
    e = d["euler_frd_deg"]
    table = Table("eta0_ifd", "IFD at F_ext = 0 on the case circle beside the classical turn",
                  ["quantity", "IFD", "classical", "unit"],
                  [["wind-axis bank mu", d["bank_deg"], turn.mu_classical_deg, "deg"],
                   ["Euler roll phi (JSBSim convention)", e["phi"], "", "deg"],
                   ["Euler pitch theta", e["theta"], "", "deg"],
                   ["alpha", d["alpha_deg"], "", "deg"], ["thrust", d["thrust_N"], "", "N"]])
    check = Check("classical_turn", CLASSICAL_TITLE, INFO, turn.tan_rel, None, "<=", "",
                  "an identity, not a check: eq. 41 at eta = 0 is the classical relation itself (relative "
                  "difference of tan(mu), rounding only); the independent comparison is JSBSim's residual "
                  "of this circle below")
    results = {"bank_deg": d["bank_deg"], "mu_classical_deg": turn.mu_classical_deg, "tan_mu_rel": turn.tan_rel,
               "euler_frd_deg": e, "alpha_deg": d["alpha_deg"], "thrust_N": d["thrust_N"]}
    return table, check, results


def _jsbsim_eta0(ctx: Context) -> tuple[tuple[Check, ...], dict]:
    """The case's circle (same radius and speed) at F_ext = 0 put into JSBSim: its residual is the IFD turn's.
    Returns the two checks and the results entry (``{}`` when JSBSim did not run)."""
    tr, missing = circle_trim(ctx, lambda: ctx.jsbsim_eta0, CHECKS[:2])
    if tr is None:
        return missing, {}
    tol = ctx.case.tolerances
    where = f"{len(tr.exact.residuals)} phases, F_ext = 0"
    checks = residual_checks(CHECKS, tr.exact.max_force_residual_rel, tr.exact.max_moment_residual_rel, tol, where)
    return checks, {"jsbsim_eta0": {"force_residual_rel": tr.exact.max_force_residual_rel,
                                    "moment_residual_rel": tr.exact.max_moment_residual_rel,
                                    "points": len(tr.exact.residuals)}}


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


def _turn_trim_rows(ctx: Context) -> tuple[list[TurnTrimRow] | None, tuple[str, ...], tuple[Check, ...]]:
    """The converged JSBSim turn trims (None when there are none), with the paragraphs and checks that say why
    there are none or which trims did not converge."""
    c = ctx.case
    title = CHECKS[2][1]
    try:
        if not (c.checks["jsbsim"] and c.checks["turn_trim"]):
            raise NotAvailable("switched off in the case file ([checks] jsbsim / turn_trim)")
        js = ctx.jsbsim
    except NotAvailable as exc:
        return None, (f"JSBSim turn trim: not available: {exc}",), (
            Check.not_run("turn_trim_alpha", title, f"not available: {exc}"),)
    except Exception as exc:  # noqa: BLE001 - the JSBSim run failed: that check fails, the IFD part stands
        reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
        return None, (f"JSBSim turn trim failed: {type(exc).__name__}: {exc}",), (
            Check("turn_trim_alpha", title, FAIL, detail=f"JSBSim checks failed: {exc}"),)
    why = js.errors.get("turn_trim_comparison") or js.errors.get("bridge")
    if why:
        return None, (f"JSBSim turn trim failed: {why}",), (
            Check("turn_trim_alpha", title, FAIL, detail=f"JSBSim turn trim failed: {why}"),)
    if js.turn_trim is None or not js.turn_trim.rows:
        return None, (), (Check.not_run("turn_trim_alpha", title, "the JSBSim checks returned no turn trim"),)
    tt = js.turn_trim.rows
    failed = tuple(Check(f"turn_trim_failed_{r.speed_mps:g}_{r.phi_cmd_deg:g}",
                         f"JSBSim turn trim at V = {short(r.speed_mps)} m/s, phi = {short(r.phi_cmd_deg)} "
                         "deg did not converge", INFO, detail=str(r.trim_failure)) for r in tt if not r.trim_ok)
    tt = [r for r in tt if r.trim_ok]
    if not tt:
        return None, (), failed + (Check("turn_trim_alpha", title, FAIL, detail="no JSBSim turn trim converged"),)
    return tt, (), failed


def _banked_residual(banked: list[TurnTrimRow], tol: dict) -> Check:
    """The banked turns judged like for like: the IFD's turn (beta = 0) is a JSBSim equilibrium at the same speed and
    turn rate (JSBSim's derivatives at the IFD state, relative to m g and q S b)."""
    f = max(r.ifd_turn_residual_force_rel for r in banked)
    m = max(r.ifd_turn_residual_moment_rel for r in banked)
    tol_f, tol_m = tol["jsbsim_force_residual_rel"], tol["jsbsim_moment_residual_rel"]
    return Check.within(CHECKS[3][0], CHECKS[3][1], max(f / tol_f, m / tol_m), 1.0, "x tol",
                        f"{len(banked)} banked trims: force {f:.3g} m g (tolerance {tol_f:g}), moment {m:.3g} q S b "
                        f"(tolerance {tol_m:g})")


def _turn_trim_checks(tt: list[TurnTrimRow], tol: dict) -> tuple[Check, ...]:
    level = [row for row in tt if abs(row.phi_cmd_deg) == 0.0]
    banked = [row for row in tt if abs(row.phi_cmd_deg) > 0.0]
    if level:
        worst = max(level, key=lambda row: abs(row.d_alpha_deg) / row.tol_alpha_deg)
        ratio = abs(worst.d_alpha_deg) / worst.tol_alpha_deg
        alpha = Check.within("turn_trim_alpha", CHECKS[2][1] + " (wings level, where the models agree)",
                             ratio, 1.0, "x trim tol",
                             f"|d_alpha| = {abs(worst.d_alpha_deg):.3g} deg against FGTrim's "
                             f"{worst.tol_alpha_deg:.3g} deg at V = {worst.speed_mps:g} m/s")
    else:
        alpha = Check.not_run("turn_trim_alpha", CHECKS[2][1], "no wings-level trim in the grid")
    if not banked:
        return (alpha,)
    worst = max(abs(r.mu_deg_ifd - r.phi_deg_jsbsim) for r in banked)
    betas = [r.beta_deg_jsbsim for r in banked]
    w = max(banked, key=lambda r: abs(r.d_alpha_deg) / r.tol_alpha_deg)
    return (alpha, _banked_residual(banked, tol),
            Check("turn_trim_rate", "banked turns: the IFD's wind-axis bank mu minus JSBSim's "
                  "trimmed Euler roll", INFO, worst, None, "<=", "deg",
                  f"an identity, not a check: the IFD circle's radius is derived from JSBSim's roll "
                  f"(psi_dot = g tan(phi)/V = g tan(mu)/V); {len(banked)} banked trims"),
            # one finding for every banked trim (the table of the section has each row)
            Check("turn_trim_banked", f"banked turns ({len(banked)} trims): alpha, JSBSim's turn trim - IFD, not "
                  "judged (different constraints)", INFO, w.d_alpha_deg, None, "<=", "deg",
                  f"largest against FGTrim's tolerance at V = {w.speed_mps:g} m/s, phi = {w.phi_cmd_deg:g} deg: "
                  f"{w.d_alpha_deg:.3g} deg against {w.tol_alpha_deg:.3g} deg "
                  f"({abs(w.d_alpha_deg) / w.tol_alpha_deg:.3g} x). FGTrim's turn holds the Euler roll and lets beta "
                  f"float (beta {w.beta_deg_jsbsim:.3g} deg there; from {min(betas):.3g} to {max(betas):.3g} deg "
                  f"over the banked trims), the IFD flies beta = 0 (Euler roll {w.phi_deg_ifd:.4g} deg against "
                  f"FGTrim's {w.phi_deg_jsbsim:.4g}): two different equilibria, so their alpha is not compared against "
                  "a trim tolerance. The like-for-like check is the IFD turn put into JSBSim (above); each trim is a "
                  "row of the table 'JSBSim turn trim'"))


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
    fig_id = "eta0_turn_trim"
    level = sorted(tt, key=lambda r: r.speed_mps)
    tol = {}
    for r in level:  # FGTrim's tolerance in alpha per speed (the same at every bank), the band of the alpha panel
        tol.setdefault(r.speed_mps, r.tol_alpha_deg)
    band = {keys[2]: (np.array(list(tol)), np.array(list(tol.values())), "FGTrim's tolerance in alpha")}
    return Figure(fig_id, "JSBSim turn trim beside the IFD coordinated turn",
                  "JSBSim's turn trim holds the Euler roll phi with psi_dot = g tan(phi)/V; the IFD's coordinated turn "
                  "at that rate has wind-axis bank mu = phi_JSBSim but a larger Euler roll, and JSBSim's trim flies "
                  "the turn with a sideslip instead. Grey: FGTrim's own tolerance converted into alpha.",
                  data=["eta0_turn_trim"],
                  files=figures.xy_figure(ctx.out / "figures" / fig_id, panels, "speed [m/s]", bands=band))


def render(ctx: Context) -> Section:
    ifd_table, classical, ifd_results = _ifd_part(ctx)
    eta0_checks, eta0_results = _jsbsim_eta0(ctx)
    tt, why_paragraphs, tt_checks = _turn_trim_rows(ctx)
    head = (classical,) + eta0_checks + tt_checks
    if tt is None:
        return Section("eta0", TITLE, paragraphs=why_paragraphs, tables=(ifd_table,), checks=head,
                       results={**eta0_results, "ifd": ifd_results})
    rows = [[getattr(row, k) for k in COLUMNS] for row in tt]
    banked = [row for row in tt if abs(row.phi_cmd_deg) > 0.0]
    return Section(
        "eta0", TITLE,
        paragraphs=(_sideslip_paragraph(banked),) if banked else (),
        tables=(ifd_table,
                Table("eta0_turn_trim", "JSBSim turn trim (FGTrim mode 5) beside the IFD coordinated turn at "
                      "the same speed and turn rate", COLUMNS, rows, display=SHOWN,
                      note="tol_* convert FGTrim's own tolerance (udot..wdot 1e-3 ft/s^2, pdot..rdot 1e-4 "
                           "rad/s^2) into alpha and thrust.")),
        figures=(_figure(ctx, tt),),
        checks=head + _turn_trim_checks(tt, ctx.case.tolerances),
        results={**eta0_results, "ifd": ifd_results, "turn_trim": [dict(zip(COLUMNS, r)) for r in rows]})


SPEC = SectionSpec("eta0", TITLE, render, CHECKS, "ifd")
