"""Section "IFD solution along the tension sweep": attitude, trim, rates, moments, deflections, every branch."""
from __future__ import annotations

import math

import numpy as np

from .. import figures
from ..model import INFO, Check, Figure, Section, Table
from .base import SectionSpec, deflections_rad, short
from .context import Context

CHECKS = (("zero_bank_mu", "bank mu = 0 at the eq. 43 zero-bank tension"),
          ("inverse_forward", "IFD solution fed through the forward dynamics (eqs. 1-3): residual / (m g)"),
          ("inverse_forward_rot", "IFD solution fed through the forward dynamics: angular-acceleration residual"))

COLUMNS = ["F_ext_N", "eta", "regime", "mu_deg", "phi_deg", "theta_deg", "psi_deg", "alpha_deg", "alpha_cardano_deg",
           "thrust_N", "thrust_cardano_N", "drag_N", "C_L", "omega_B_x", "omega_B_y", "omega_B_z", "C_l", "C_m", "C_n",
           "delta_a_deg", "delta_e_deg", "delta_r_deg", "saturated", "feasible", "reasons"]


def _row(F: float, d: dict) -> list:
    e = d["euler_frd_deg"]
    u = np.degrees(deflections_rad(d))
    saturated = ", ".join(n for n, f in zip(("aileron", "elevator", "rudder"), d["deflections_saturated"]) if f)
    return [F, d["eta"], d["regime"], d["bank_deg"], e["phi"], e["theta"], e["psi"], d["alpha_deg"],
            d["alpha_cardano_deg"], d["thrust_N"], d["thrust_cardano_N"], d["drag_N"], d["C_L"], *d["omega_B_flu"],
            d["C_l"], d["C_m"], d["C_n"], *u.tolist(), saturated or "none", d["feasible"],
            "; ".join(d["reason_text"] or d["reasons"])]


def _tables(sec: Section, sw) -> None:
    rows = [_row(F, d) for F, d in zip(sw.tensions_N, sw.summaries)]
    hi_rows = [i for i, F in enumerate(sw.tensions_N) if sw.highlight_N is not None and F == sw.highlight_N]
    sec.tables.append(Table("ifd_attitude", "Attitude and trim per tension (phase 0)", COLUMNS, rows, highlight=hi_rows,
                            display=["F_ext_N", "eta", "regime", "mu_deg", "phi_deg", "theta_deg", "psi_deg",
                                     "alpha_deg", "alpha_cardano_deg", "thrust_N", "thrust_cardano_N", "drag_N",
                                     "C_L", "feasible"]))
    sec.tables.append(Table("ifd_moments", "Body rates, required moment coefficients (eq. 26) and deflections (eq. 28)",
                            COLUMNS, rows, highlight=hi_rows,
                            display=["F_ext_N", "omega_B_x", "omega_B_y", "omega_B_z", "C_l", "C_m", "C_n",
                                     "delta_a_deg", "delta_e_deg", "delta_r_deg", "saturated"],
                            note="omega_B in rad/s and C_l, C_m, C_n in FLU body axes; the FRD values are in the "
                                 "next section."))
    dh = sw.summaries[sw.focus_index]
    R = dh["R_W_B"]
    hrows = [["R_W_B row 1 (x_W = R_W_B x_B)", short(R[0]), ""], ["R_W_B row 2", short(R[1]), ""],
             ["R_W_B row 3", short(R[2]), ""],
             ["omega_B (FLU)", short(dh["omega_B_flu"]), "rad/s"],
             ["omega_cir (about e3)", dh["omega_cir_radps"], "rad/s"],
             ["A_h, A_z (eq. 33)", f"{short(dh['A_h_N'])}, {short(dh['A_z_N'])}", "N"],
             ["f_par, f_perp (eq. 15, 35)", f"{short(dh['f_par_N'])}, {short(dh['f_perp_N'])}", "N"],
             ["lift, drag", f"{short(dh['lift_N'])}, {short(dh['drag_N'])}", "N"],
             ["q", dh["q_Pa"], "Pa"],
             ["specific force (App. B, FLU)", short(dh["specific_force_B"]), "m/s^2"],
             ["lateral specific force / ball angle", f"{short(dh['lateral_specific_force_mps2'])} m/s^2, "
              f"{short(dh['ball_deg'])} deg", ""],
             ["pick rule of the trim solver", dh["pick_rule"], ""]]
    sec.tables.append(Table("ifd_highlight", f"The circle at F_ext = {sw.focus_N:.6g} N, phase 0",
                            ["quantity", "value", "unit"], hrows,
                            note="The accelerometer's lateral reading (App. B) is not zero although beta = 0."))
    brows = [[F, k, b["alpha_deg"], b["thrust_N"], b["positive_thrust"], b["in_validity"], b["picked"]]
             for F, d in zip(sw.tensions_N, sw.summaries) for k, b in enumerate(d["branches"])]
    sec.tables.append(Table("ifd_branches", "All branches of the force balance (eq. 37) per tension",
                            ["F_ext_N", "branch", "alpha_deg", "thrust_N", "positive_thrust", "in_validity", "picked"],
                            brows, note="Every solution over alpha in (-180, 180] deg; the solver's pick rule "
                                        "takes the physical one (positive thrust, inside the polar's validity)."))


def _figure(ctx: Context, sw) -> Figure:
    ds = sw.summaries
    arr = lambda key: np.array([float(d[key]) for d in ds])  # noqa: E731
    phi = np.array([float(d["euler_frd_deg"]["phi"]) for d in ds])
    U = np.degrees(np.array([deflections_rad(d) for d in ds], dtype=float))
    fig = Figure("ifd_sweep", "Attitude, thrust and deflections against the tether tension",
                 "Compare with seed 000 Fig. 2. Red dashed: the polar's alpha validity limits and the deflection "
                 "limits.", data=["ifd_attitude"])
    fig.files = figures.sweep_figure(ctx.out / "figures" / fig.id, np.array(sw.tensions_N), {
        "bank [deg]": {"wind-axis bank mu (seed)": arr("bank_deg"), "Euler roll phi (JSBSim)": phi},
        "angle of attack [deg]": {"exact (eq. 37)": arr("alpha_deg"), "Cardano (eqs. 38-39)": arr("alpha_cardano_deg")},
        "thrust and drag [N]": {"thrust (eq. 37)": arr("thrust_N"), "thrust Cardano (eqs. 38-39)": arr("thrust_cardano_N"),
                                "drag": arr("drag_N")},
        "control deflections [deg]": {"delta_a": U[:, 0], "delta_e": U[:, 1], "delta_r": U[:, 2]},
    }, sw.highlight_N, limits=_limits(ctx))
    return fig


def _limits(ctx: Context) -> dict:
    """The alpha validity limits of the polar and the deflection limits, drawn on their panels."""
    ac = ctx.aircraft
    lo, hi = (math.degrees(a) for a in ac.polar.alpha_valid)
    dm = np.degrees(np.asarray(ac.deflection_max_rad, dtype=float))
    dmax = float(dm.max())
    dlab = (f"deflection limit +-{dmax:g} deg" if np.allclose(dm, dmax) else
            "largest deflection limit +-{:g} deg (a, e, r: {})".format(dmax, ", ".join(f"{x:g}" for x in dm)))
    return {"angle of attack [deg]": [(hi, f"polar validity limit {lo:g} .. {hi:g} deg"), (lo, "")],
            "control deflections [deg]": [(dmax, dlab), (-dmax, "")]}


def _checks(ctx: Context, sec: Section, sw) -> None:
    tol = ctx.case.tolerances
    hl = sw.highlight_N
    if hl is not None:
        mu = math.radians(sw.summaries[sw.focus_index]["bank_deg"])
        sec.checks.append(Check.within("zero_bank_mu", CHECKS[0][1], mu, tol["zero_bank_mu_rad"], "rad",
                                       f"F_ext = {hl:.9g} N"))
    else:
        sec.checks.append(Check.not_run("zero_bank_mu", CHECKS[0][1], "the case does not include the zero-bank tension"))
    fw = ctx.forward
    where = f"max over {len(fw.per_tension)} tensions x {fw.n_phase} phases"
    sec.checks.append(Check.within("inverse_forward", CHECKS[1][1], fw.max_force_rel, tol["inverse_forward_rel"], "",
                                   where))
    sec.checks.append(Check.within("inverse_forward_rot", CHECKS[2][1] + " / (q S b)", fw.max_moment_rel,
                                   tol["inverse_forward_rel"], "", where))
    sec.results["inverse_forward"] = fw.to_summary()
    bad: dict[str, list] = {}
    for d, F in zip(sw.summaries, sw.tensions_N):
        if not d["feasible"]:
            bad.setdefault("; ".join(d["reason_text"] or d["reasons"] or ["infeasible"]), []).append(F)
    n = len(sw.summaries)
    for k, (why, Fs) in enumerate(bad.items()):
        sec.checks.append(Check(f"feasibility_{k}", f"IFD verdict: not feasible at {len(Fs)} of {n} tensions",
                                INFO, detail=f"F_ext = {', '.join(f'{x:.6g}' for x in Fs)} N: {why}"))


def render(ctx: Context) -> Section:
    c, sw = ctx.case, ctx.sweep
    sec = Section("ifd", "IFD solution along the tension sweep")
    d0 = sw.summaries[0]
    sec.paragraphs.append(
        f"Circle: L = {c.tether_length_m:g} m, r = {d0['radius_m']:.6g} m, colatitude "
        f"{d0['colatitude_deg']:.6g} deg, v0 = {c.speed_mps:g} m/s, kappa = v0^2/(g L) = {d0['kappa']:.6g}. "
        f"Zero-bank tension (eq. 43): {sw.zero_bank_tension_N:.6g} N"
        + (" (highlighted row)." if sw.highlight_N is not None else ".")
        + " Euler angles are JSBSim's 3-2-1 angles of R_NED_FRD at phase 0; mu is the seed's wind-axis bank "
          "(positive inward); rates and C_l, C_m, C_n are FLU; the Cardano columns are eqs. 38-39 beside the "
          "exact all-branch solution of eq. 37.")
    _tables(sec, sw)
    sec.figures.append(_figure(ctx, sw))
    _checks(ctx, sec, sw)
    sec.results.update(sw.to_summary())
    return sec


SPEC = SectionSpec("ifd", "IFD solution along the tension sweep", render, CHECKS, "ifd")
