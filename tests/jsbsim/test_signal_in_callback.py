"""A Ctrl-C or SIGTERM whose handler runs inside one of JSBSim's calls into Python (a logger callback) reaches the
caller as a SystemError with the interrupt as its cause: it must stay the interrupt, not become JSBSim's error."""
from __future__ import annotations

import pytest

from ifd.cli import Terminated
from ifd.jsbsim.bridge.quiet_import import reraise_interrupt
from ifd.jsbsim.stock import fgtrim_outcome
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft

pytestmark = pytest.mark.jsbsim


def _wrapped(inner: BaseException) -> SystemError:
    try:
        try:
            raise inner
        except BaseException as exc:
            raise SystemError("<cyfunction> returned a result with an exception set") from exc
    except SystemError as outer:
        return outer


def test_the_interrupt_inside_is_raised_and_nothing_else():
    with pytest.raises(Terminated):
        reraise_interrupt(_wrapped(Terminated()))
    with pytest.raises(KeyboardInterrupt):
        reraise_interrupt(_wrapped(KeyboardInterrupt()))
    reraise_interrupt(_wrapped(ValueError("a JSBSim error")))  # not an interrupt: left to the caller
    reraise_interrupt(ValueError("no cause"))


def test_sigterm_inside_fgtrims_log_callback_is_not_a_trim_failure(monkeypatch):
    """FGTrim on c172x with the pass-counting logger raising Terminated at its 100th record, as the SIGTERM handler
    does when the signal lands there: counted_trim raises Terminated. It used to return a failed trim ('returned a
    result with an exception set'), and ``ifd report`` under SIGTERM then finished and exited 0."""
    real = fgtrim_outcome._pass_counter

    def counter(jsbsim):
        c = real(jsbsim)
        record = c.record

        def interrupted(level, text):
            record(level, text)
            if c.passes == 100:
                raise Terminated()
        c.record = interrupted
        return c

    monkeypatch.setattr(fgtrim_outcome, "_pass_counter", counter)
    with ForeignAircraft("c172x") as fa:
        fa.configure()
        fa.set_state(vt_mps=50.0, altitude_m=1000.0, alpha_rad=0.05)
        fa.run_ic()
        fa.start_engines(1.0)
        with pytest.raises(Terminated):
            fgtrim_outcome.counted_trim(fa.fdm, "full")
