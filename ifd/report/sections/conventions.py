"""Section "Conventions, checked live": every row of docs/conventions.md checked in numpy and inside JSBSim."""
from __future__ import annotations

from ..model import FAIL, NOT_RUN, PASS, Check, Section, Table
from .base import SectionSpec, short
from .context import Context

TITLE = "Conventions, checked live"


def _jdetail(r) -> str:
    return "; ".join(f"{x.get('name')}: expected {short(x.get('expected'))}, observed {short(x.get('observed'))}"
                     f" -> {'ok' if x.get('ok') else 'FAIL'}" for x in r.jsbsim)


def _numpy_cell(r) -> str:
    if r.value is None or r.tolerance is None:
        return r.numpy_status
    return f"{r.numpy_status} ({short(r.value)} <= {short(r.tolerance)})"


def _checks(live) -> tuple[Check, ...]:
    def status(r) -> str:
        return NOT_RUN if r.status == "not_run" and r.ok else (PASS if r.ok else FAIL)

    return tuple(Check(f"conv_{r.id}", r.convention if r.quantity == "JSBSim experiment" else f"{r.quantity}: {r.check}",
                       status(r), r.value, r.tolerance, "<=", "", r.detail) for r in live.rows) + (
        (Check.not_run("conv_jsbsim", "sign experiments inside JSBSim", live.why_not),)
        if live.sign_checks is None else ())


def render(ctx: Context) -> Section:
    live = ctx.conventions
    rows = live.rows
    exp = [[r.quantity, x.get("name"), short(x.get("expected")), short(x.get("observed")), bool(x.get("ok"))]
           for r in rows for x in r.jsbsim]
    table = Table("conventions", "The conventions, row by row",
                  ["quantity", "convention", "check", "numpy", "error", "tolerance", "detail", "JSBSim",
                   "JSBSim experiments", "numpy (error <= tolerance)"],
                  [[r.quantity, r.convention, r.check, r.numpy_status, r.value, r.tolerance, r.detail,
                    r.jsbsim_status, _jdetail(r), _numpy_cell(r)] for r in rows],
                  display=["quantity", "convention", "check", "numpy (error <= tolerance)", "JSBSim"],
                  note="The CSV also has each row's detail (the measured numbers) and the JSBSim "
                       "experiments' text.")
    return Section(
        "conventions", TITLE,
        paragraphs=("Each row is checked live: pure numpy with ifd.frames / ifd.aero / ifd.inverse / "
                    "ifd.parallel, and, where the JSBSim bridge is there, by experiments inside JSBSim "
                    "(same as `ifd conventions`).",),
        tables=(table,) + ((Table("conventions_jsbsim", "The experiments inside JSBSim",
                                  ["row", "experiment", "expected", "observed", "ok"], exp),) if exp else ()),
        checks=_checks(live), results=live.to_summary(), show_checks=False)


SPEC = SectionSpec("conventions", TITLE, render, (("conv_all", "convention table"),), "conventions")
