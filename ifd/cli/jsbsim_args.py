"""Options shared by the commands that work on an unmodified JSBSim aircraft (issue 12)."""
from __future__ import annotations

import math

from . import CliError
from ..jsbsim.foreign import ForeignAircraft
from ..jsbsim.probe import Condition


def add_condition_arguments(p) -> None:
    p.add_argument("--speed-mps", "--speed-ms", dest="speed_mps", type=float, required=True, metavar="V",
                   help="true airspeed [m/s] (--speed-ms: the issue's spelling)")
    p.add_argument("--altitude-m", type=float, required=True, metavar="H", help="altitude above sea level [m]")
    p.add_argument("--flaps", type=float, default=0.0, metavar="NORM",
                   help="flap position, normalised 0..1 (set, not only commanded; default 0)")
    p.add_argument("--gear", choices=("up", "down"), default=None,
                   help="landing gear position (set, not only commanded; default: as the aircraft loads)")
    p.add_argument("--mixture", type=float, default=None, metavar="NORM",
                   help="mixture after the engines are started (default: JSBSim's 1 from propulsion/set-running)")


def condition_from_args(args):
    """The checked :class:`ifd.jsbsim.probe.Condition` of the parsed options (one-line CliError otherwise)."""
    if not (math.isfinite(args.speed_mps) and 1.0 <= args.speed_mps <= 1000.0):
        raise CliError(f"--speed-mps must be a true airspeed between 1 and 1000 m/s, got {args.speed_mps:g}")
    if not (math.isfinite(args.altitude_m) and -400.0 <= args.altitude_m <= 30000.0):
        raise CliError(f"--altitude-m must be between -400 and 30000 m, got {args.altitude_m:g}")
    if not (math.isfinite(args.flaps) and 0.0 <= args.flaps <= 1.0):
        raise CliError(f"--flaps must be a normalised position in [0, 1], got {args.flaps:g}")
    if args.mixture is not None and not (math.isfinite(args.mixture) and 0.0 <= args.mixture <= 1.0):
        raise CliError(f"--mixture must be in [0, 1], got {args.mixture:g}")
    gear = None if args.gear is None else args.gear == "down"
    return Condition(args.speed_mps, args.altitude_m, flaps_norm=args.flaps, gear_down=gear, mixture=args.mixture)


def open_aircraft(name_or_path: str, cond) -> ForeignAircraft:
    """The JSBSim aircraft loaded at ``cond``'s flaps and gear, before any work or progress output: an aircraft
    JSBSim refuses (an XML file that does not parse, not an aircraft) is refused in one line first."""
    return ForeignAircraft(name_or_path, flaps_norm=cond.flaps_norm, gear_down=cond.gear_down)
