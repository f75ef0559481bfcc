"""Loading a JSBSim model (and running its initial condition) and refusing in one line: what
:mod:`ifd.jsbsim.bridge.fdm` and :mod:`ifd.jsbsim.stock.stock_fdm` share when they open an FGFDMExec (the error class is the
caller's, so this module imports neither), and the private model folder both own."""
from __future__ import annotations

import contextlib
import shutil

from ifd.jsbsim.bridge.quiet_import import CollectingLogger, reraise_interrupt


class PrivateModelFolder(contextlib.AbstractContextManager):
    """What owns the private temporary folder (``self._tmp``, an :func:`ifd.io.atomic.private_temp_dir`) its
    FGFDMExec loads the model from: ``close()`` removes it, also on leaving a ``with`` block and (best effort) when the object is collected."""

    _tmp = None

    def close(self):
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None

    def __del__(self):  # pragma: no cover - best effort
        with contextlib.suppress(Exception):
            self.close()

    def __exit__(self, *exc):
        self.close()


def reason_of(records: list[tuple[int, str]]) -> str:
    """JSBSim's last ERROR/FATAL record (else its last record) of ``CollectingLogger.take()``, one line."""
    errs = [t for lvl, t in records if lvl >= 4] or [t for _, t in records]
    return (errs[-1] if errs else "no message from JSBSim")[:300]


def jsbsim_reason() -> str:
    """:func:`reason_of` the records JSBSim logged since the last call (they are taken, so each is told once)."""
    return reason_of(CollectingLogger.take())


def load_model(fdm, name: str, error: type[Exception]) -> None:
    """``fdm.load_model(name)``; a refusal raises ``error`` with JSBSim's reason (:func:`jsbsim_reason`, one line)."""
    if not fdm.load_model(name):
        raise error(f"JSBSim could not load aircraft {name!r}: {jsbsim_reason()}")


def load_error(exc: BaseException, name: str, error: type[Exception], keep=()) -> BaseException:
    """What a failed load block raises: ``exc`` itself when it is already one of ours (``error`` or ``keep``),
    else ``error`` with the jsbsim module's message on one line (it raises its own BaseError subclasses)."""
    if isinstance(exc, (error, *keep)):
        return exc
    return error(f"JSBSim failed loading {name!r}: {' '.join(str(exc).split())}")


def run_ic(fdm, error: type[Exception], where: str) -> None:
    """``fdm.run_ic()``; an exception or a refusal raises ``error`` ("JSBSim run_ic failed{where}: ...", one line)."""
    try:
        ok = fdm.run_ic()
    except Exception as exc:  # jsbsim raises its own BaseError subclasses
        reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
        raise error(f"JSBSim run_ic failed{where}: {' '.join(str(exc).split())}") from None
    if ok is False:
        raise error(f"JSBSim run_ic failed{where}: {jsbsim_reason()}")
