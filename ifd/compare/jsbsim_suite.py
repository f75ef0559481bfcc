"""The JSBSim checks of a report case, part by part (adapter over :mod:`ifd.jsbsim.checks`).

:func:`run_suite` runs ``run_checks`` for the focus circle of the sweep (its planets, steps and options are the
JSBSim layer's), then the residuals over the whole sweep, every T >= 0 branch, the frame experiments of
:mod:`ifd.conventions` and the residuals on the rotating Earth, each in its own ``Bridge``. When ``run_checks``
raises, its four parts are run one by one so that one failing part leaves the others standing; every error goes
to ``errors[part]`` and the sections that need that part say so.

The result is today's ``run_checks`` dict (the keys of ``ifd check --json``) plus ``residual_sweep``,
``branch_residuals``, ``earth``, ``tension_N`` and ``errors``: the one adapter the report reads.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Callable

from ..aircraft import Aircraft
from ..conventions import jsbsim_frame_checks
from ..jsbsim import checks as jc
from ..jsbsim.bridge import Bridge, jsbsim_version
from .sweep import TensionSweep

if TYPE_CHECKING:  # the case type belongs to the output layer; only its attributes are read here
    from ..report.case import Case


def _one_line(exc: Exception) -> str:
    return f"{type(exc).__name__}: {' '.join(str(exc).split())}"


class _Parts:
    """Runs named parts, each in its own Bridge; keeps what each returned and why each failed."""

    def __init__(self, ac: Aircraft, progress: Callable[[str], None]):
        self.ac, self.progress = ac, progress
        self.got: dict = {}
        self.errors: dict = {}

    def run(self, name: str, fn, **bridge_kw) -> None:
        self.progress(f"JSBSim: {name.replace('_', ' ')} ...")
        try:
            with Bridge(self.ac, **bridge_kw) as br:
                self.got[name] = fn(br)
        except Exception as exc:  # noqa: BLE001 - recorded per part, shown by the sections
            self.errors[name] = _one_line(exc)


def case_circle(case: "Case", F_ext_N: float) -> jc.Circle:
    return jc.Circle(L=case.tether_length_m, v0=case.speed_ms, F_ext=F_ext_N, clockwise=case.clockwise,
                     **case.geometry_kwargs())


def _sweep_rows(br, ac: Aircraft, case: "Case", sweep: TensionSweep) -> list[dict]:
    rows = []
    for Fi in sweep.tensions_N:
        tr = jc.trim_residuals(br, ac, case_circle(case, Fi), case.checks["jsbsim_points"])
        rows.append({"F_ext_N": Fi, "max_force_residual_rel": tr["max_force_residual_rel"],
                     "max_moment_residual_rel": tr["max_moment_residual_rel"],
                     "max_force_residual_N": tr.get("exact", {}).get("max_force_residual_N"),
                     "max_moment_residual_Nm": tr.get("exact", {}).get("max_moment_residual_Nm"),
                     "closed_form_force_rel": tr.get("closed_form", {}).get("max_force_residual_rel")})
    return rows


def run_suite(ac: Aircraft, case: "Case", sweep: TensionSweep, progress=None) -> dict:
    """Every JSBSim check of the report for the case (see the module docstring for the keys)."""
    progress = progress or (lambda msg: None)
    F = sweep.highlight_N if sweep.highlight_N is not None else case.tensions_N[-1]
    circle = case_circle(case, F)
    parts = _Parts(ac, progress)
    kw = dict(points=case.checks["jsbsim_points"], revolutions=case.checks["flight_revolutions"])
    if not case.checks["turn_trim"]:
        kw["turn_speeds"] = ()
    progress("JSBSim: run_checks (residuals, flight, turn trim, signs) ...")
    try:
        out = dict(jc.run_checks(ac, circle, **kw))
    except Exception as exc:  # noqa: BLE001 - fall back to the parts, say so
        parts.errors["run_checks"] = _one_line(exc)
        out = _run_parts(ac, case, circle, parts)
    parts.run("trim_sweep", lambda br: _sweep_rows(br, ac, case, sweep))
    parts.run("frame_checks", jsbsim_frame_checks)
    parts.run("branch_residuals", lambda br: jc.branch_residuals(br, ac, circle))
    if case.checks.get("jsbsim_earth", True):
        parts.run("earth", lambda br: jc.trim_residuals(br, ac, circle, case.checks["jsbsim_points"]), earth=True)
    got = parts.got
    out["branch_residuals"] = got.get("branch_residuals")
    out["earth"] = got.get("earth")
    if out.get("sign_checks") is not None or got.get("frame_checks") is not None:
        out["sign_checks"] = list(out.get("sign_checks") or []) + list(got.get("frame_checks") or [])
    out["residual_sweep"] = got.get("trim_sweep")
    out["tension_N"] = F
    out["errors"] = parts.errors
    return out


def _run_parts(ac: Aircraft, case: "Case", circle: jc.Circle, parts: _Parts) -> dict:
    """run_checks' content assembled from its four parts (each in its own Bridge)."""
    got = parts.got

    def trim(br):
        pl = br.planet
        got["planet"] = ("JSBSim default rotating WGS84 Earth" if pl is None else
                         {"radius_m": pl.radius_m, "g0": pl.g0, "rotating": False, "J2": 0.0})
        return jc.trim_residuals(br, ac, circle, case.checks["jsbsim_points"])

    parts.run("trim_residuals", trim)
    parts.run("flight_along_parallel",
              lambda br: jc.flight_along_parallel(br, ac, circle, case.checks["flight_revolutions"]))
    if case.checks["turn_trim"]:
        parts.run("turn_trim_comparison", lambda br: jc.turn_trim_comparison(br, ac))
    parts.run("sign_checks", lambda br: jc.sign_checks(br, ac))
    trim_ = got.get("trim_residuals") or {}
    fl = got.get("flight_along_parallel") or {}
    return {
        "jsbsim_version": jsbsim_version(), "planet": got.get("planet"),
        "max_force_residual_rel": trim_.get("max_force_residual_rel"),
        "max_moment_residual_rel": trim_.get("max_moment_residual_rel"),
        "residuals": trim_.get("residuals"),
        "trim": {k: v for k, v in trim_.items() if k != "residuals"},
        "flight": fl.get("runs"), "flight_verdict": fl.get("verdict"), "flight_period_s": fl.get("period_s"),
        "turn_trim": got.get("turn_trim_comparison"),
        "turn_trim_tolerance": {"accel_ft_s2": jc.TRIM_TOL_ACCEL_FT_S2, "angacc_rad_s2": jc.TRIM_TOL_ANGACC_RAD_S2},
        "sign_checks": got.get("sign_checks"),
    }
