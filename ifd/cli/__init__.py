"""The ``ifd`` command line: thin sub-commands that parse, call the library and print.

Each sub-command lives in its own module of this package and exposes ``register(subparsers)``,
which adds its parser and sets ``func`` (a callable taking the parsed args and returning the exit
code). Errors a user can fix are raised as :class:`CliError` (or the library's ``ValueError``
subclasses) and end with a one-line reason on stderr and exit code 2 -- never a traceback.
"""
from __future__ import annotations

import argparse
import importlib
import sys

from .. import __version__

#: Sub-command modules, in the order ``ifd --help`` lists them. A module that is not there yet is skipped.
SUBCOMMANDS = ("trajectory", "parallel", "check", "aircraft_cmd", "existence", "conventions", "report", "regress",
               "fly")


class CliError(Exception):
    """A user error: printed as one line, exit code 2 (or ``code``)."""

    def __init__(self, message: str, code: int = 2):
        super().__init__(message)
        self.code = code


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ifd",
        description="Geometric inverse flight dynamics of fixed-wing aircraft on SO(3), checked against JSBSim.",
    )
    parser.add_argument("--version", action="version", version=f"ifd {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMANDS:
        try:
            mod = importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"{__name__}.{name}":
                continue
            raise
        mod.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except CliError as exc:
        print(f"ifd {args.command}: error: {exc}", file=sys.stderr)
        return exc.code
    except ValueError as exc:  # the library's input errors (AircraftError, GeometryError, ...)
        print(f"ifd {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"ifd {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
