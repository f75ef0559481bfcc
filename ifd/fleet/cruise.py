"""An aircraft's cruise condition from its own data: the first airborne initialisation file in its folder.

JSBSim aircraft ship initialisation files (``reset01.xml``, ``cruise_init.xml``, ...) beside their definition;
an airborne one (at least :data:`MIN_AGL_M` above the ground, at least :data:`MIN_SPEED_MPS`, subsonic) is the
author's own flight condition. JSBSim reads the file itself (``FGFDMExec::LoadIC``), so every unit and every
way of giving the speed (``vt``, ``vc``, ``ubody``, ``mach``) is converted by JSBSim; the model is never run
after it (an initialisation file may ask for a trim). Files with ``cruise`` in their name are tried first, then
the others in name order.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from ifd.jsbsim.bridge.quiet_import import reraise_interrupt
from ifd.jsbsim.bridge.units import FT_M
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft

MIN_AGL_M = 150.0
MIN_SPEED_MPS = 15.0
MAX_MACH = 0.9
_INIT = re.compile(rb"<initialize\b")


@dataclass(frozen=True)
class Cruise:
    """A cruise condition and where it came from."""

    speed_mps: float
    altitude_m: float
    source: str  # "initialisation file NAME.xml" or "speed search at H m"


def initialisation_files(folder: Path) -> list[Path]:
    """The aircraft folder's initialisation files (an ``<initialize>`` element), ``*cruise*`` first."""
    found = []
    for p in sorted(folder.glob("*.xml")):
        try:
            head = p.read_bytes()[:4096]
        except OSError:
            continue
        if _INIT.search(head):
            found.append(p)
    return sorted(found, key=lambda p: ("cruise" not in p.name.lower(), p.name))


def cruise_from_files(fa: ForeignAircraft) -> Cruise | None:
    """The first airborne, subsonic initialisation file's true airspeed and altitude; None when there is none.
    Leaves the aircraft's IC as the file set it (the caller sets its own state afterwards)."""
    for p in initialisation_files(fa.source_dir):
        try:
            if not fa.fdm.load_ic(p.name, True):
                continue
            vt, h, agl, mach = (fa.get(k) for k in ("ic/vt-fps", "ic/h-sl-ft", "ic/h-agl-ft", "ic/mach"))
        except Exception as exc:  # noqa: BLE001 - JSBSim raises its own BaseError subclasses on a file it cannot read
            reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
            continue
        if vt * FT_M >= MIN_SPEED_MPS and agl * FT_M >= MIN_AGL_M and mach <= MAX_MACH:
            return Cruise(vt * FT_M, h * FT_M, f"initialisation file {p.name}")
    return None
