"""Importing the jsbsim module once, silenced: its banner off and its log records collected (layer: cross-check).

:func:`import_jsbsim` imports it on first use (an optional heavy dependency) and installs
:class:`CollectingLogger`, which prints nothing and keeps the WARN/ERROR/FATAL records for the one-line error
messages of :class:`JSBSimError`. Re-exported by :mod:`ifd.jsbsim.bridge.fdm`.
"""
from __future__ import annotations


_jsbsim = None
_BufferedLogger = None


class JSBSimError(ValueError):
    """JSBSim refused a model, a state or a trim (one-line reason)."""


def reraise_interrupt(exc: BaseException) -> None:
    """Raise the Ctrl-C or SIGTERM hidden in ``exc``, if any; call it first in every ``except Exception`` that a
    JSBSim call can reach. Python runs a signal's handler at the next bytecode, which during a JSBSim call is often
    inside one of JSBSim's calls into Python (the log records of :class:`CollectingLogger`, thousands in a trim);
    the binding then returns a SystemError whose cause is the interrupt. Taken for JSBSim's own error, the signal
    was lost: SIGTERM during the report's FGTrim runs let the report finish and exit 0."""
    inner = exc.__cause__ or exc.__context__
    if isinstance(exc, SystemError) and isinstance(inner, KeyboardInterrupt):
        raise inner from None


def import_jsbsim():
    global _jsbsim
    if _jsbsim is None:
        import jsbsim  # optional heavy dependency, imported on first use

        jsbsim.FGJSBBase().debug_lvl = 0  # before any FGFDMExec: silences the banner
        jsbsim.set_logger(CollectingLogger.instance(jsbsim))
        _jsbsim = jsbsim
    return _jsbsim


def buffered_logger(jsbsim):
    """The base class of this package's JSBSim loggers (built once, on first use: jsbsim is imported late). It
    gathers the pieces of one log record (prefixed with its ``file:line`` when ``LOCATION``) and hands the
    record's level and text to ``record`` when JSBSim flushes it."""
    global _BufferedLogger
    if _BufferedLogger is None:
        class BufferedLogger(jsbsim.FGLogger):
            LOCATION = True

            def __init__(self):
                super().__init__()
                self._level = 0
                self._buf: list[str] = []

            def set_level(self, level):
                self._level = int(level)
                self._buf = []

            def file_location(self, filename, line):
                if self.LOCATION:
                    self._buf.append(f"{filename}:{line}: ")

            def message(self, message):
                self._buf.append(message)

            def format(self, format):
                pass

            def flush(self):
                text = "".join(self._buf)
                self._buf = []
                self.record(self._level, text)

            def record(self, level: int, text: str) -> None:  # pragma: no cover - interface
                raise NotImplementedError

        _BufferedLogger = BufferedLogger
    return _BufferedLogger


class CollectingLogger:
    """A JSBSim logger that prints nothing and keeps the WARN/ERROR/FATAL records (for error messages)."""

    _inst = None

    @classmethod
    def instance(cls, jsbsim):
        if cls._inst is None:
            class Logger(buffered_logger(jsbsim)):
                def __init__(self):
                    super().__init__()
                    self.records: list[tuple[int, str]] = []

                def record(self, level, text):
                    if level >= int(jsbsim.LogLevel.WARN):
                        text = " ".join(text.split())
                        if text:
                            self.records.append((level, text))
                            del self.records[:-50]

            cls._inst = Logger()
        return cls._inst

    @classmethod
    def take(cls) -> list[tuple[int, str]]:
        if cls._inst is None:
            return []
        out = list(cls._inst.records)
        cls._inst.records.clear()
        return out


def jsbsim_version() -> str:
    return import_jsbsim().__version__
