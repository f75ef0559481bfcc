"""Section "Conventions, checked live": every row of docs/conventions.md checked in numpy and inside JSBSim."""
from __future__ import annotations

from ...conventions import check_all
from ..model import FAIL, NOT_RUN, PASS, Check, Section, Table
from .base import SectionSpec, short
from .context import Context

TITLE = "Conventions, checked live"


def _jsbsim_sign_checks(ctx: Context) -> tuple[list | None, str]:
    """The JSBSim sign experiments (with a failed row per failed part), or None and why."""
    if not ctx.case.checks["jsbsim"]:
        return None, "switched off in the case file ([checks] jsbsim = false)"
    try:
        js = ctx.jsbsim
    except Exception as exc:  # noqa: BLE001 - shown as a failed JSBSim row, the numpy rows stand
        why = f"JSBSim checks failed: {type(exc).__name__}: {exc}"
        return [{"name": "JSBSim sign experiments", "expected": "run", "observed": why, "ok": False}], why
    sign_checks = [s.to_summary() for s in js.signs] if js.signs is not None else None
    why = "the JSBSim checks returned no sign experiments"
    for key in ("sign_checks", "frame_checks"):
        if js.errors.get(key):
            why = f"JSBSim {key.replace('_', ' ')} failed: {js.errors[key]}"
            sign_checks = (sign_checks or []) + [{"name": f"JSBSim {key.replace('_', ' ')}", "expected": "run",
                                                  "observed": why, "ok": False}]
    return sign_checks, why


def _jdetail(r) -> str:
    return "; ".join(f"{x.get('name')}: expected {short(x.get('expected'))}, observed {short(x.get('observed'))}"
                     f" -> {'ok' if x.get('ok') else 'FAIL'}" for x in r.jsbsim)


def _numpy_cell(r) -> str:
    if r.value is None or r.tolerance is None:
        return r.numpy_status
    return f"{r.numpy_status} ({short(r.value)} <= {short(r.tolerance)})"


def render(ctx: Context) -> Section:
    sign_checks, why = _jsbsim_sign_checks(ctx)
    rows = check_all(jsbsim_sign_checks=sign_checks)
    sec = Section("conventions", TITLE)
    sec.paragraphs.append("Each row is checked live: pure numpy with ifd.frames / ifd.aero / ifd.inverse / "
                          "ifd.parallel, and, where the JSBSim bridge is there, by experiments inside JSBSim "
                          "(same as `ifd conventions`).")
    sec.tables.append(Table("conventions", "The conventions, row by row",
                            ["quantity", "convention", "check", "numpy", "error", "tolerance", "detail", "JSBSim",
                             "JSBSim experiments", "numpy (error <= tolerance)"],
                            [[r.quantity, r.convention, r.check, r.numpy_status, r.value, r.tolerance, r.detail,
                              r.jsbsim_status, _jdetail(r), _numpy_cell(r)] for r in rows],
                            display=["quantity", "convention", "check", "numpy (error <= tolerance)", "JSBSim"],
                            note="The CSV also has each row's detail (the measured numbers) and the JSBSim "
                                 "experiments' text."))
    exp = [[r.quantity, x.get("name"), short(x.get("expected")), short(x.get("observed")), bool(x.get("ok"))]
           for r in rows for x in r.jsbsim]
    if exp:
        sec.tables.append(Table("conventions_jsbsim", "The experiments inside JSBSim",
                                ["row", "experiment", "expected", "observed", "ok"], exp))
    sec.show_checks = False
    for r in rows:
        title = r.convention if r.quantity == "JSBSim experiment" else f"{r.quantity}: {r.check}"
        st = PASS if r.ok else FAIL
        if r.status == "not_run" and r.ok:
            st = NOT_RUN
        sec.checks.append(Check(f"conv_{r.id}", title, st, r.value, r.tolerance, "<=", "", r.detail))
    if sign_checks is None:
        sec.checks.append(Check.not_run("conv_jsbsim", "sign experiments inside JSBSim", why))
    sec.results = {"rows": [r.to_dict() for r in rows]}
    return sec


SPEC = SectionSpec("conventions", TITLE, render, (("conv_all", "convention table"),), "conventions")
