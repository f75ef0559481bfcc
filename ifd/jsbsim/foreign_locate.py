"""Where an unmodified JSBSim aircraft lives (issue 12): JSBSim's own data folder, a shipped NAME, a folder or an
XML file. :mod:`ifd.jsbsim.foreign` copies what is found here into a temporary root and only reads the original."""
from __future__ import annotations

from pathlib import Path

from .jsbsim_import import JSBSimError, import_jsbsim


class ForeignError(JSBSimError):
    """An aircraft that cannot be found or loaded (one-line reason)."""


def jsbsim_root() -> Path:
    """JSBSim's own data folder (its aircraft, engine and systems folders) of the installed ``jsbsim`` package.

    ``jsbsim.get_default_root_dir()`` looks for it under the interpreter's own prefix, so it fails (``OSError``)
    when the package is importable from another environment's site-packages; the package folder itself holds
    the same data, so that is where we look next."""
    js = import_jsbsim()
    try:
        return Path(js.get_default_root_dir())
    except OSError:
        here = Path(js.__file__).resolve().parent
        if (here / "aircraft").is_dir():
            return here
        raise ForeignError(f"JSBSim's aircraft folder cannot be found (not beside {here})") from None


def locate(name_or_path: str) -> tuple[str, Path]:
    """(model name, folder holding ``NAME.xml``): a shipped aircraft name, a folder or an XML file."""
    p = Path(name_or_path)
    if p.suffix == ".xml" and p.is_file():
        return p.stem, p.parent
    if p.is_dir() and (p / f"{p.name}.xml").is_file():
        return p.name, p
    shipped = jsbsim_root() / "aircraft" / str(name_or_path)
    if "/" not in str(name_or_path) and (shipped / f"{name_or_path}.xml").is_file():
        return str(name_or_path), shipped
    raise ForeignError(f"no JSBSim aircraft {name_or_path!r} (neither a shipped aircraft in "
                       f"{jsbsim_root() / 'aircraft'} nor a folder NAME/NAME.xml nor an XML file)")


def shipped_names() -> list[str]:
    """Every aircraft shipped with JSBSim (a folder NAME holding NAME.xml), sorted."""
    root = jsbsim_root() / "aircraft"
    return sorted(p.name for p in root.iterdir() if (p / f"{p.name}.xml").is_file())
