"""Reading a TOML file a user gives (layer: foundations): one place for the one-line errors of the error contract.

Every parameter, case and tolerance file goes through :func:`read_toml`, so a missing file, a folder, an
unreadable or non-UTF-8 file and invalid TOML are refused with the same words everywhere.
"""
from __future__ import annotations

import os
from pathlib import Path

try:  # Python >= 3.11
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python 3.10
    import tomli as tomllib


def read_toml(path: str | os.PathLike, where: str, error: type[Exception] = ValueError) -> dict:
    """The table of the TOML file ``path``; any failure raises ``error`` with one line that starts with ``where``."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{where} does not exist") from None
    except IsADirectoryError:
        raise error(f"{where} is a folder, not a file") from None
    except UnicodeDecodeError:
        raise error(f"{where}: not a text file (not UTF-8)") from None
    except OSError as exc:
        raise error(f"{where}: cannot read ({exc.strerror or type(exc).__name__})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{where}: not valid TOML ({exc})") from None
