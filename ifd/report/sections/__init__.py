"""The report's sections: one module per section, each rendering one result of :class:`Context`.

A section module defines ``SPEC`` (:class:`SectionSpec`: id, title, ``render(ctx) -> Section``, the checks it
declares, the case switch that turns it off). :func:`produce_all` renders them in page order: a switched-off
section or one whose input is absent (:class:`NotAvailable`) says so and its declared checks count as not run; a
section that raises is shown as an error and its declared checks fail -- nothing is ever filled in by hand.
"""
from __future__ import annotations

import dataclasses
import time
import traceback
from pathlib import Path

from ifd.jsbsim.bridge.quiet_import import reraise_interrupt
from ifd.jsbsim.checks.verdict import BEYOND
from ifd.report.content import FAIL, PASS, Check, Section, without_margin
from ifd.report.sections import (eta0, fly_circle, fly_feedforward, fly_figure_eight, fly_robustness, frd,
                                 ifd_solution, inputs, jsbsim_aircraft, jsbsim_earth, jsbsim_real_aircraft,
                                 jsbsim_residuals, margins, paper)
from ifd.report.sections import conventions_checked as conventions
from ifd.report.sections import existence_focus as existence
from ifd.report.sections import open_loop_flight as jsbsim_flight
from .base import NotAvailable, SectionSpec
from .context import Context

__all__ = ["SECTIONS", "Context", "NotAvailable", "SectionSpec", "produce", "produce_all"]

#: The sections in page order.
SECTIONS: list[SectionSpec] = [m.SPEC for m in (inputs, ifd_solution, margins, frd, jsbsim_residuals, jsbsim_earth,
                                                jsbsim_real_aircraft, jsbsim_flight, eta0, conventions, existence, paper, jsbsim_aircraft,
                                                fly_circle, fly_figure_eight, fly_feedforward, fly_robustness)]


def produce(ctx: Context, spec: SectionSpec) -> Section:
    """Render one section; a missing input becomes "not available", an exception an error."""
    t0 = time.perf_counter()
    try:
        with ctx.step(f"section {spec.id}"):
            sec = spec.render(ctx)
    except NotAvailable as exc:
        sec = Section(spec.id, spec.title, "not_available", str(exc),
                      checks=tuple(Check.not_run(i, t, f"not available: {exc}") for i, t in spec.checks))
    except Exception as exc:  # noqa: BLE001 - a section bug is shown, and fails its checks
        reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
        tb = traceback.extract_tb(exc.__traceback__)
        where = f" at {Path(tb[-1].filename).name}:{tb[-1].lineno}" if tb else ""
        msg = f"{type(exc).__name__}: {exc}{where}"
        sec = Section(spec.id, spec.title, "error", msg,
                      checks=tuple(Check(i, t, FAIL, detail=f"producer failed: {msg}") for i, t in spec.checks))
    checks = beyond_validity(ctx, sec.checks) if spec.at_case_condition and sec.status == "ok" else sec.checks
    return dataclasses.replace(sec, id=spec.id, title=spec.title, seconds=time.perf_counter() - t0,
                               checks=tuple(without_margin(c) for c in checks))


def validity_note(ctx: Context) -> str:
    """:data:`BEYOND` with the case's reasons, F_ext and alpha when its flight condition is infeasible, else ``""``."""
    try:
        fc, sw = ctx.flight_condition, ctx.sweep
        alpha = float(sw.summaries[sw.focus_index]["alpha_deg"])
    except Exception as exc:  # noqa: BLE001 - no flight condition: the sections that need it say why
        reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
        return ""
    if fc.feasible:
        return ""
    return f"{BEYOND} ({', '.join(fc.reasons)} at F_ext = {fc.F_ext_N:.6g} N, alpha {alpha:.4g} deg)"


def beyond_validity(ctx: Context, checks) -> tuple[Check, ...]:
    """The judged checks (pass or fail) with :func:`validity_note` appended to their detail."""
    note = validity_note(ctx)
    if not note:
        return tuple(checks)
    return tuple(dataclasses.replace(c, detail=f"{c.detail}; {note}" if c.detail else note)
                 if c.status in (PASS, FAIL) else c for c in checks)


def produce_all(ctx: Context, sections: list[SectionSpec] | None = None) -> list[Section]:
    out = []
    for spec in SECTIONS if sections is None else sections:
        if spec.switch is not None and not ctx.case.checks.get(spec.switch, True):
            why = f"switched off in the case file ([checks] {spec.switch} = false)"
            out.append(Section(spec.id, spec.title, "not_available", why,
                               checks=tuple(Check.not_run(i, t, why) for i, t in spec.checks)))
            continue
        out.append(produce(ctx, spec))
    return out
