"""Section "The circle on the real JSBSim aircraft": the identified model's circle on a tethered copy.

Shown when the case's aircraft is ``jsbsim:NAME``: the IFD's tethered circle of the model identified from that
aircraft is put into a copy of the aircraft's own definition with the tether force added (the non-rotating sphere
of the other static checks, the throttle solved for the IFD thrust). The residuals are the identified model's
model-form errors, so they are shown by source, by axis and by kind of aerodynamic term, as information; the
split adding up to JSBSim's own total is checked (two independently computed quantities: JSBSim's accelerations
and the sum of its force and moment sources). What is judged is the exact state of the same circle on the
unmodified aircraft (:mod:`ifd.jsbsim.exact.tether`): its six scaled residuals at 1e-9, the closed form's
model-form error beside it in degrees, throttle and the accelerations it leaves.
"""
from __future__ import annotations

import numpy as np

from ifd.jsbsim.results.stock_tether_types import KINDS
from ifd.jsbsim.stock.identified_file import PREFIX
from ifd.report.content import Check, FAIL, INFO, PASS, Section, Table
from .base import SectionSpec
from .context import Context

TITLE = "The circle on the real JSBSim aircraft (model-form errors)"
CHECKS = (("real_split_adds_up_force", "real aircraft: sources add up to JSBSim's total force / (m g)"),
          ("real_split_adds_up_moment", "real aircraft: sources add up to JSBSim's total moment / (q S b)"),
          ("real_exact_residual", "real aircraft: the exact tethered state's six residuals (g0 | qbar S b / I)"))
#: The closed form's model-form error shown (information), as the exact state's ``model_form_error`` names it.
MFE_ROWS = ("alpha_deg", "bank_deg", "aileron_deg", "elevator_deg", "rudder_deg", "throttle", "roll_accel_left_radps2",
            "pitch_accel_left_radps2", "yaw_accel_left_radps2", "udot_left_mps2", "vdot_left_mps2", "wdot_left_mps2")
#: The split is a sum of JSBSim's own outputs: it adds up to the total to rounding (measured ~2e-12 N on c172x).
SPLIT_TOL_REL = 1e-9


def render(ctx: Context) -> Section:
    if not ctx.case.aircraft.startswith(PREFIX):  # not applicable: says so, and its checks are not owed
        return Section("jsbsim_real_aircraft", TITLE, "not_available",
                       f"the case's aircraft {ctx.case.aircraft!r} is not a JSBSim aircraft (aircraft = \"jsbsim:NAME\" "
                       "in the case file names one)")
    rc = ctx.jsbsim_real_aircraft
    s = rc.split
    src_rows = [[k, *f, *f_w, *m] for k, f, f_w, m in s.readings()]
    axis_rows = [[a.axis, a.unit, *(a.difference[k] for k in KINDS), a.total_difference, a.largest_kind]
                 for a in rc.axes]
    ex = rc.exact
    mfe = ex.model_form_error() if ex is not None else {}
    mfe_rows = [[k, mfe[k]] for k in MFE_ROWS if k in mfe]
    exact_check = (Check(CHECKS[2][0], CHECKS[2][1], PASS if ex.ok else FAIL, ex.max_residual, ex.tolerance, "<=",
                         "scaled", ex.what() + ("" if ex.exact.converged else f"; {ex.exact.reason}"))
                   if ex is not None else Check(CHECKS[2][0], CHECKS[2][1], FAIL, detail="not solved"))
    f_gap = float(np.linalg.norm(s.force_sum_N - s.total_force_N)) / rc.force_scale_N
    m_gap = float(np.linalg.norm(s.moment_sum_Nm - s.total_moment_Nm)) / rc.moment_scale_Nm
    return Section(
        "jsbsim_real_aircraft", TITLE,
        paragraphs=(f"The case's circle on JSBSim's own {rc.aircraft} ({rc.spec}): a tethered copy of its definition "
                    f"on the non-rotating sphere R = {rc.planet_radius_m:g} m, anchor {rc.anchor_height_m:.6g} m, "
                    f"{rc.throttle_text()} (alpha "
                    f"{rc.alpha_deg:.4g} deg, bank {rc.bank_deg:.4g} deg). The residuals are {rc.note}.",),
        tables=(Table("jsbsim_real_by_source", "By source at phase 0: JSBSim - IFD",
                      ["source", "F_x_FRD_N", "F_y_FRD_N", "F_z_FRD_N", "drag_N", "side_N", "lift_N",
                       "roll_Nm", "pitch_Nm", "yaw_Nm"], src_rows),
                Table("jsbsim_real_by_axis", "Aerodynamics by axis at phase 0: JSBSim - identified model, by kind "
                      "of term (an ordered decomposition: rates, then deflections, then sideslip set to zero)",
                      ["axis", "unit", *KINDS, "total", "largest"], axis_rows),
                Table("jsbsim_real_model_form_error", "The closed form minus the exact state on the unmodified "
                      "aircraft, and the accelerations the closed form's state leaves there (information)",
                      ["quantity", "value"], mfe_rows)),
        checks=(Check("real_force_residual", "real aircraft: largest force residual / (m g) (model-form error)",
                      INFO, rc.max_force_residual_rel, detail=f"{len(rc.phases)} phases"),
                Check("real_moment_residual", "real aircraft: largest moment residual / (q S b) (model-form error)",
                      INFO, rc.max_moment_residual_rel, detail=f"{len(rc.phases)} phases"),
                Check.within(CHECKS[0][0], CHECKS[0][1], f_gap, SPLIT_TOL_REL),
                Check.within(CHECKS[1][0], CHECKS[1][1], m_gap, SPLIT_TOL_REL), exact_check),
        results={k: v for k, v in rc.to_summary().items() if k != "phases"})


SPEC = SectionSpec("jsbsim_real_aircraft", TITLE, render, CHECKS, "jsbsim")
