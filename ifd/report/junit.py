"""JUnit XML of ifd's verdicts (``--junit FILE`` of ``ifd check``, ``ifd regress``, ``ifd report`` and ``ifd
fleet``), for the test reporters of CI systems (GitLab, Jenkins, GitHub's).

One :class:`JUnitCase` per judged check: a ``<testcase>`` with the value, the tolerance and the margin
(``|value| / tolerance``, 1 at the tolerance) as its properties and in its system-out; a failed one carries the
line the text output prints as its ``<failure message>``; a check that did not run is skipped, with its reason.
Information is never a passed test: an information row is a property of its suite (``info: NAME``), and so is a
check that held without a margin to show (a yes/no condition, a count allowed no failure: the report's
:func:`ifd.report.content.without_margin` rule, :func:`outcome`) unless it fails.

:func:`write_junit` is the one writer (the file written atomically through :mod:`ifd.io.atomic`: an interrupted run
leaves the previous file whole); the converters build its neutral input from each command's own result
(:func:`check_suite`, :func:`report_suite`, :func:`regress_suite`, :func:`fleet_suite`). The XML itself is junitparser's, the schema's
maintained implementation.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


from ifd.io.atomic import atomic_write_bytes

PASSED, FAILED, INFORMATION, SKIPPED = "passed", "failed", "information", "skipped"
OUTCOMES = (PASSED, FAILED, INFORMATION, SKIPPED)


@dataclass(frozen=True)
class JUnitCase:
    """One check: ``outcome`` one of :data:`OUTCOMES`; ``message`` the text output's line (a failure's message, a
    skip's reason, an information row's text); ``command`` the command line that recomputes it."""

    name: str
    classname: str
    outcome: str
    value: float | None = None
    tolerance: float | None = None
    margin: float | None = None
    unit: str = ""
    message: str = ""
    command: str = ""

    def __post_init__(self):
        if self.outcome not in OUTCOMES:
            raise ValueError(f"JUnitCase {self.name!r}: outcome {self.outcome!r} is not one of {', '.join(OUTCOMES)}")


@dataclass(frozen=True)
class JUnitSuite:
    """One ``<testsuite>``: its cases (information ones become its properties) and further properties."""

    name: str
    cases: tuple[JUnitCase, ...]
    properties: tuple[tuple[str, str], ...] = ()


def outcome(ok: bool, margin: float | None) -> str:
    """``failed`` unless ``ok``; a check that held with no margin to show (None or 0) is ``information``."""
    if not ok:
        return FAILED
    return PASSED if margin else INFORMATION


def _num(x) -> str:
    if x is None:
        return "-"
    return f"{x:.6g}" if isinstance(x, float) else str(x)


def _numbers(c: JUnitCase) -> str:
    """``value 0.012 <= tolerance 0.05 m, margin 0.24`` (what is known of the three)."""
    unit = f" {c.unit}" if c.unit else ""
    parts = [f"value {_num(c.value)}{unit}"] if c.value is not None else []
    if c.tolerance is not None:
        parts.append(f"tolerance {_num(c.tolerance)}{unit}")
    text = " <= ".join(parts) or "no value"
    return text + (f", margin {_num(c.margin)}" if c.margin is not None else "")


def _testcase(c: JUnitCase):
    from junitparser import Failure, Skipped  # imported where a JUnit file is written
    from junitparser.xunit2 import TestCase

    tc = TestCase(c.name, c.classname, 0.0)
    for key in ("value", "tolerance", "margin"):
        v = getattr(c, key)
        if v is not None:
            tc.add_property(key, repr(float(v)) if math.isfinite(float(v)) else str(float(v)))
    for key in ("unit", "command"):
        if getattr(c, key):
            tc.add_property(key, getattr(c, key))
    if c.outcome == FAILED:
        tc.result = [Failure(c.message or c.name)]
    elif c.outcome == SKIPPED:
        tc.result = [Skipped(c.message or "not run")]
    tc.system_out = _numbers(c) + (f"\n{c.message}" if c.message else "") + "\n"
    return tc


def to_xml(suites) -> bytes:
    """The JUnit XML (UTF-8 bytes) of ``suites`` (:class:`JUnitSuite`)."""
    from junitparser import JUnitXml, TestSuite  # imported where a JUnit file is written

    xml = JUnitXml("ifd")
    for s in suites:
        ts = TestSuite(s.name)
        for key, value in s.properties:
            ts.add_property(key, str(value))
        for c in s.cases:
            if c.outcome == INFORMATION:
                text = _numbers(c) + (f"; {c.message}" if c.message else "")
                ts.add_property(f"info: {c.classname}.{c.name}" if c.classname else f"info: {c.name}", text)
        ts.add_testcases([_testcase(c) for c in s.cases if c.outcome != INFORMATION])
        xml.add_testsuite(ts)
    xml.update_statistics()
    return xml.tostring()


def write_junit(path, suites) -> None:
    """Write ``suites`` (:class:`JUnitSuite`) to ``path`` as JUnit XML, atomically (:mod:`ifd.io.atomic`)."""
    data = to_xml(suites)
    if not data.startswith(b"<?xml"):
        data = b"<?xml version='1.0' encoding='utf-8'?>\n" + data
    atomic_write_bytes(path, data)


def check_suite(judgements, line, info=(), command: str = "", name: str = "ifd check") -> JUnitSuite:
    """The suite of ``ifd check``: one case per :class:`~ifd.jsbsim.results.Judgement`; ``line(j)`` is the row the
    text output prints for it (a failure's message); ``info``: the text output's information rows (properties)."""
    cases = tuple(JUnitCase(j.name, name, outcome(j.ok, j.margin), j.value, j.tolerance, j.margin, j.unit,
                            line(j).strip(), command) for j in judgements)
    return JUnitSuite(name, cases, tuple((f"info: {i}", text.strip()) for i, text in enumerate(info, 1)))


_REPORT_OUTCOMES = {"pass": PASSED, "fail": FAILED, "info": INFORMATION, "not_run": SKIPPED}


def report_suite(summary: dict, line, command: str = "", name: str = "ifd report") -> JUnitSuite:
    """The suite of ``ifd report``: one case per check of ``summary.json`` (its status already follows the
    report's rules: a check held without a margin is ``info``); ``line(key, check)`` is the text output's row."""
    cases = []
    for key, c in summary["checks"].items():
        out = _REPORT_OUTCOMES[c["status"]]
        msg = line(key, c) if out in (FAILED, SKIPPED) else (c.get("detail") or "")
        num = [v if isinstance(v, (int, float)) and not isinstance(v, bool) else None
               for v in (c.get("value"), c.get("tolerance"), c.get("margin"))]
        cases.append(JUnitCase(key, name, out, *num, c.get("unit") or "", msg, c.get("reproduce") or command))
    v = summary["verdict"]
    return JUnitSuite(name, tuple(cases), (("verdict", str(v["overall"])),))


def regress_suite(cmp, row, command: str = "", name: str = "ifd regress") -> JUnitSuite:
    """The suite of ``ifd regress`` (a :class:`~ifd.report.summary_diff.Comparison`): one case per numeric leaf, value
    ``|new - old|`` against ``atol + rtol |old|``. Unlike a report's check, a leaf unmoved between the two files has
    a margin (0): the two files come from two runs, not from one arithmetic. Every other failing difference
    (missing, changed, of another type) is a failed case whose message is the table's ``row(d)``; the leaves equal
    without a margin (booleans, exact strings, NaN in both) and the added ones are counted in properties."""
    beyond = {d.path: d for d in cmp.differences if d.kind == "moved"}
    cases = [JUnitCase(x.path, name, FAILED if x.path in beyond else (PASSED if x.allowed > 0 else INFORMATION),
                       x.abs_diff, x.allowed, x.margin, "", row(beyond[x.path]) if x.path in beyond else
                       f"baseline {x.old!r}, new {x.new!r}", command) for x in cmp.numeric]
    cases += [JUnitCase(d.path, name, FAILED, message=row(d), command=command)
              for d in cmp.differences if d.fails and d.kind != "moved"]
    props = (("verdict", "REGRESSION" if not cmp.ok else "PASS"), ("compared", str(cmp.compared)),
             ("moved within tolerance", str(cmp.moved_within)),
             ("equal without a margin (booleans, exact strings)", str(cmp.held)),
             ("NaN (null) in both", str(cmp.both_null)), ("added", str(cmp.count("added"))),
             ("removed", str(cmp.count("missing"))))
    return JUnitSuite(name, tuple(cases), props)


def _text(x) -> str:
    """A table cell as text: an empty cell (NaN in a data frame's record) is ``""``."""
    return x if isinstance(x, str) else ""


def _finite(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _fleet_exact_case(r: dict, classname: str, command: str) -> JUnitCase:
    """The exact trim of one fleet row, judged as the fleet's targets judge it (:mod:`ifd.fleet.targets`, its
    category: :func:`ifd.fleet.run_fleet.refuted_by_fgtrim` already applied): ``converged`` passes, ``failed`` fails with
    the table's reason, ``no-trim`` (the solve shows that no trim exists inside the limits; the convergence target
    leaves such rows out) is skipped with its reason. The value is the largest force residual in g (the solver's
    scale for the forces; its tolerance :data:`ifd.jsbsim.exact.solver.TOL`); the moments are judged by the
    solver against q S b / I, a scale the table does not hold."""
    from ifd.jsbsim.exact.residual import G0  # the fleet has loaded JSBSim's side already
    from ifd.jsbsim.exact.solver import TOL

    forces = [abs(r[f"exact_{c}dot_mps2"]) / G0 for c in "uvw"]
    value = max(forces) if all(_finite(f) for f in forces) else None
    margin = None if value is None else value / TOL
    name = f"{r['aircraft']} {r['condition']} {r['constraint']}: exact trim"
    category, reason = _text(r["exact_category"]), _text(r["exact_reason"])
    if category == "converged":
        out, msg = outcome(True, margin), f"{reason} (the force residual shown; the moments' scale q S b / I is " \
                                          "not in the table)"
    elif category == "no-trim":
        out, msg = SKIPPED, f"not judged: the exact solve shows no trim inside the limits: {reason}"
    else:
        refuted = " (FGTrim trims this problem inside the limits)" if r["fgtrim_problem"] and r["fgtrim_converged"] \
            and r["fgtrim_holds"] else ""
        out, msg = FAILED, f"{name}: {reason or 'no reason given'}{refuted}"
    return JUnitCase(name, classname, out, value, TOL, margin, "g", msg, command)


def _fleet_agreement_case(r: dict, classname: str, command: str) -> JUnitCase:
    """FGTrim minus exact where both converged, as the agreement target judges it: each of
    :data:`ifd.fleet.targets.AGREE` within its ``tol_*`` (FGTrim's tolerance carried to it); the value is the
    largest ``|difference| / tolerance`` (tolerance 1)."""
    from ifd.fleet.targets import AGREE, difference_column

    ratios = {}
    for k in AGREE:
        diff = r[difference_column(k)]
        ratios[k] = abs(diff) / r[f"tol_{k}"] if _finite(diff) and _finite(r[f"tol_{k}"]) else math.nan
    worst = max(ratios.values())
    ok = all(x <= 1.0 for x in ratios.values())
    detail = ", ".join(f"{k} {x:.3g}" for k, x in ratios.items())
    name = f"{r['aircraft']} {r['condition']} {r['constraint']}: agreement with FGTrim"
    msg = (f"|FGTrim - exact| / FGTrim's tolerance: {detail}" if ok else
           f"{name}: beyond FGTrim's tolerance (|FGTrim - exact| / tolerance: {detail})")
    return JUnitCase(name, classname, PASSED if ok else FAILED, worst if math.isfinite(worst) else None, 1.0,
                     worst if math.isfinite(worst) else None, "", msg, command)


def _fleet_information(r: dict) -> list[tuple[str, str]]:
    """A flown row's information (suite properties): FGTrim when it failed or does not solve the problem, the
    closed-form IFD's model-form error (IFD minus exact) or why there is none."""
    where = f"info: {r['aircraft']} {r['condition']} {r['constraint']}"
    out = []
    if not r["fgtrim_problem"]:
        out.append((f"{where}: FGTrim", f"not its problem: {_text(r['fgtrim_reason'])}"))
    elif not r["fgtrim_converged"]:
        out.append((f"{where}: FGTrim", f"failed: {_text(r['fgtrim_reason'])}"))
    elif not r["fgtrim_holds"]:
        out.append((f"{where}: FGTrim", f"converged on an answer that does not hold in the unmodified aircraft as "
                    f"the exact trim evaluates it (engines settled, the FCS at rest): "
                    f"{r['fgtrim_in_exact_ratio']:.3g} times its own tolerance there; not compared"))
    errs = {k: r[f"err_{k}"] for k in ("alpha_deg", "theta_deg", "elevator_deg", "aileron_deg", "rudder_deg",
                                         "throttle", "thrust_pct") if _finite(r[f"err_{k}"])}
    if errs:
        out.append((f"{where}: model-form error", "IFD minus exact: " + ", ".join(f"{k} {v:+.4g}"
                                                                                  for k, v in errs.items())))
    elif r["constraint"] == "beta0" and _text(r["ifd_reason"]):
        out.append((f"{where}: IFD", _text(r["ifd_reason"])))
    return out


def fleet_suite(rows, summary: dict, target_line, command: str = "", name: str = "ifd fleet") -> JUnitSuite:
    """The suite of ``ifd fleet`` from its table's rows (``fleet.csv`` as records) and ``summary.json``
    (``target_line(t)``: the text output's line of a target, a property's value): per flown
    row, its exact trim (:func:`_fleet_exact_case`) and, where FGTrim (on an answer that holds in the exact model) and
    the exact solve both converged, their
    agreement (:func:`_fleet_agreement_case`). Information is in properties: the fleet's head line and targets
    (they summarise the cases, and the cost target is a wall time of this machine), the aircraft not flown and
    why, each row's FGTrim failure and model-form error."""
    cases, props = [], [("fleet", str(summary["fleet"]))]
    props += [(f"target: {t['name']}", target_line(t)) for t in summary["targets"]]
    for r in rows:
        classname = f"{name}.{r['aircraft']}"
        if r["status"] != "flown":
            props.append((f"info: {r['aircraft']}: not flown", _text(r["reason"])))
            continue
        cases.append(_fleet_exact_case(r, classname, command))
        if r["fgtrim_problem"] and r["fgtrim_converged"] and r["fgtrim_holds"] and r["exact_converged"]:
            cases.append(_fleet_agreement_case(r, classname, command))
        props += _fleet_information(r)
    return JUnitSuite(name, tuple(cases), tuple(props))
