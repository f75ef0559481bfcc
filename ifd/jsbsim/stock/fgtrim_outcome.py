"""FGTrim on an unmodified JSBSim aircraft: converged or not, JSBSim's reason, and how many model passes
the trim took.

FGTrim keeps its iteration counter private: JSBSim 1.3.3 prints it only from ``FGTrim::TrimStats()``, which the
Python module does not bind (``jsbsim.FGTrim`` has ``do_trim`` and ``report`` only, and ``report`` prints the axes'
final accelerations, not the counts), and ``simulation/do_simple_trim`` prints neither. What can be counted
honestly is the work: every pass of the models (``FGFDMExec::Run``) announces itself in the log when bit 4 of
``debug_lvl`` ("Run() method entry") is set, so during the trim a logger counts the passes that entered
``FGPropagate`` -- ``run_ic()`` is two such passes, ``run()`` one (``tests/jsbsim/test_stock_facts.py``).
"""
from __future__ import annotations

import contextlib
from dataclasses import dataclass

from ifd.jsbsim.bridge.quiet_import import CollectingLogger, buffered_logger, import_jsbsim, reraise_interrupt

#: FGTrim's modes as ``simulation/do_simple_trim`` takes them.
TRIM_MODES = {"longitudinal": 0, "full": 1, "turn": 5}
#: FGTrimAxis tolerances (``FGTrimAxis.cpp``): accelerations in ft/s^2, angular accelerations in rad/s^2.
TRIM_TOL_FT_S2 = 1e-3
TRIM_TOL_RAD_S2 = 1e-4
#: ``debug_lvl`` bit 4: FGFDMExec announces each model's ``Run()``.
_RUN_ENTRY_BIT = 4
_WARN = 3


@dataclass(frozen=True)
class TrimOutcome:
    """One FGTrim run: converged or not, JSBSim's last message about it, and the model passes it took."""

    converged: bool
    reason: str
    model_passes: int


def _pass_counter(jsbsim):
    """A JSBSim logger that counts model passes and keeps the WARN/ERROR records (for the failure reason)."""

    class PassCounter(buffered_logger(jsbsim)):
        LOCATION = False

        def __init__(self):
            super().__init__()
            self.passes = 0
            self.records: list[str] = []

        def record(self, level, text):
            if "Run() for model FGPropagate" in text:
                self.passes += 1
            elif level >= _WARN and text.strip():
                self.records.append(" ".join(text.split()))

    return PassCounter()


@contextlib.contextmanager
def passes_counted():
    """Count the model passes (and keep the WARN/ERROR records) of whatever runs inside; JSBSim's own logger and
    ``debug_lvl`` are put back afterwards. Yields the counter (``.passes``, ``.records``)."""
    jsbsim = import_jsbsim()
    base = jsbsim.FGJSBBase()
    counter = _pass_counter(jsbsim)
    saved_lvl = base.debug_lvl
    CollectingLogger.take()
    jsbsim.set_logger(counter)
    base.debug_lvl = saved_lvl | _RUN_ENTRY_BIT
    try:
        yield counter
    finally:
        base.debug_lvl = saved_lvl
        jsbsim.set_logger(CollectingLogger.instance(jsbsim))


def counted_trim(fdm, mode: str) -> tuple[bool, str, int]:
    """``simulation/do_simple_trim = TRIM_MODES[mode]`` with the model passes counted: (converged, the message
    that explains a failure, passes)."""
    with passes_counted() as counter:
        try:
            fdm["simulation/do_simple_trim"] = TRIM_MODES[mode]
            ok, exc = True, None
        except Exception as e:  # noqa: BLE001 - jsbsim's TrimFailureError (a BaseError subclass)
            reraise_interrupt(e)  # a signal inside a JSBSim callback is no JSBSim error
            ok, exc = False, e
    if ok:
        return True, "trim successful", counter.passes
    return False, failure_reason(counter.records, str(exc)), counter.passes


def failure_reason(records: list[str], fallback: str = "") -> str:
    """Why FGTrim failed, from its WARN-and-above records: the axis it found untrimmable, else the first axis its
    report marks Failed ("Pitch Trim : 0.21 qdot : 5.17e-01 Tolerance: 1e-04 Failed"), else its verdict ("Trim
    Failed"); the report's header and its passed axes are never the reason. One line, at most 200 characters."""
    why = (next((m for m in reversed(records) if "trimmable" in m), None)
           or next((m for m in records if "Tolerance" in m and m.endswith("Failed")), None)
           or next((m for m in reversed(records) if "Trim" in m and "Trim Results" not in m and "Tolerance" not in m),
                   None))
    return " ".join((why or fallback or "trim failed").split())[:200]
