"""What every section module shares: its declaration, the "not available" signal, number formatting."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ifd.report.content import FAIL, Check, Section
from ifd.jsbsim.bridge.quiet_import import reraise_interrupt


class NotAvailable(Exception):
    """A section's input is switched off or absent: the section says so and its checks count as not run."""


@dataclass(frozen=True)
class SectionSpec:
    """One section: its id and title, the function that renders it, the checks it declares (id, title) -- they
    count as not run when the section is not available and fail when it raises -- and the ``[checks]`` switch of the
    case file that turns it off."""
    id: str
    title: str
    render: Callable[..., Section]
    checks: tuple[tuple[str, str], ...] = ()
    switch: str | None = None
    at_case_condition: bool = False  # its checks are computed at the case's flight condition (said when infeasible)


def suite_part(suite, parts: tuple[str, ...], what: str, present: bool, missing: str) -> None:
    """Before a section reads one part of a JSBSim :class:`~ifd.jsbsim.results.SuiteResult`: a part in ``parts`` that
    failed fails the section (its reason shown); a part that returned nothing makes it not available."""
    for part in parts:
        if suite.errors.get(part):
            raise RuntimeError(f"JSBSim {what} failed: {suite.errors[part]}")
    if not present:
        raise NotAvailable(f"the JSBSim checks returned no {missing}")


def residual_checks(checks: tuple[tuple[str, str], ...], force_rel: float, moment_rel: float, tol: dict,
                    where: str = "") -> tuple[Check, Check]:
    """The section's first two declared ``checks`` (id, title): a JSBSim residual in forces / (m g) and in moments /
    (q S b), each within the case's ``jsbsim_force_residual_rel`` and ``jsbsim_moment_residual_rel`` tolerances."""
    return (Check.within(checks[0][0], checks[0][1], force_rel, tol["jsbsim_force_residual_rel"], "", where),
            Check.within(checks[1][0], checks[1][1], moment_rel, tol["jsbsim_moment_residual_rel"], "", where))


def circle_trim(ctx, suite: Callable, checks: tuple[tuple[str, str], ...],
                parts: tuple[str, ...] = ("trim_residuals",)):
    """The JSBSim trim residuals of one more circle a section puts into JSBSim (``suite()`` runs it), and ``()``;
    or, when there are none, ``None`` and the section's ``checks`` (id, title) saying why: not run when the case
    file switches JSBSim off, failed with JSBSim's reason (the first of the suite's ``parts`` that failed)."""
    if not ctx.case.checks["jsbsim"]:
        return None, tuple(Check.not_run(i, t, "switched off in the case file ([checks] jsbsim = false)")
                           for i, t in checks)
    try:
        js = suite()
        tr = js.trim
        if tr is None:
            raise RuntimeError(next((js.errors[p] for p in parts if js.errors.get(p)), "no trim residuals"))
    except Exception as exc:  # noqa: BLE001 - the JSBSim run failed: these checks fail, the rest of the section stands
        reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
        return None, tuple(Check(i, t, FAIL, detail=f"JSBSim failed: {exc}") for i, t in checks)
    return tr, ()


def deg(x) -> float:
    return float(np.degrees(x))


def short(v) -> str:
    """A compact text for a value inside a sentence or a table cell."""
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, float):
        return "0" if v == 0.0 else f"{v:.4g}"  # no "-0"
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(short(x) for x in v) + ")"
    return str(v)

