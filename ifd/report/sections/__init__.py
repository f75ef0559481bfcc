"""The report's sections: one module per section, each rendering one result of :class:`Context`.

A section module defines ``SPEC`` (:class:`SectionSpec`: id, title, ``render(ctx) -> Section``, the checks it
declares, the case switch that turns it off). :func:`produce_all` renders them in page order: a switched-off
section or one whose input is absent (:class:`NotAvailable`) says so and its declared checks count as not run; a
section that raises is shown as an error and its declared checks fail -- nothing is ever filled in by hand.
"""
from __future__ import annotations

import time
import traceback
from pathlib import Path

from ..model import FAIL, Check, Section
from . import (conventions, eta0, existence, frd, ifd_solution, inputs, jsbsim_aircraft, jsbsim_earth, jsbsim_flight,
               jsbsim_residuals, margins, paper)
from .base import NotAvailable, SectionSpec
from .context import Context

__all__ = ["SECTIONS", "Context", "NotAvailable", "SectionSpec", "produce", "produce_all"]

#: The sections in page order.
SECTIONS: list[SectionSpec] = [m.SPEC for m in (inputs, ifd_solution, margins, frd, jsbsim_residuals, jsbsim_earth,
                                                jsbsim_flight, eta0, conventions, existence, paper, jsbsim_aircraft)]


def produce(ctx: Context, spec: SectionSpec) -> Section:
    """Render one section; a missing input becomes "not available", an exception an error."""
    t0 = time.perf_counter()
    try:
        with ctx.step(f"section {spec.id}"):
            sec = spec.render(ctx)
    except NotAvailable as exc:
        sec = Section(spec.id, spec.title, "not_available", str(exc))
        sec.checks = [Check.not_run(i, t, f"not available: {exc}") for i, t in spec.checks]
    except Exception as exc:  # noqa: BLE001 - a section bug is shown, and fails its checks
        tb = traceback.extract_tb(exc.__traceback__)
        where = f" at {Path(tb[-1].filename).name}:{tb[-1].lineno}" if tb else ""
        msg = f"{type(exc).__name__}: {exc}{where}"
        sec = Section(spec.id, spec.title, "error", msg)
        sec.checks = [Check(i, t, FAIL, detail=f"producer failed: {msg}") for i, t in spec.checks]
    sec.id, sec.title = spec.id, spec.title
    sec.seconds = time.perf_counter() - t0
    return sec


def produce_all(ctx: Context, sections: list[SectionSpec] | None = None) -> list[Section]:
    out = []
    for spec in SECTIONS if sections is None else sections:
        if spec.switch is not None and not ctx.case.checks.get(spec.switch, True):
            sec = Section(spec.id, spec.title, "not_available",
                          f"switched off in the case file ([checks] {spec.switch} = false)")
            sec.checks = [Check.not_run(i, t, sec.reason) for i, t in spec.checks]
            out.append(sec)
            continue
        out.append(produce(ctx, spec))
    return out
