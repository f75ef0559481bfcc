"""The physical bounds of every numeric input: one table, the same bound on every path that takes the quantity.

A CLI option (:func:`ifd.cli.bounded`), a case-file key (:mod:`ifd.report.case`), a sweep grid's values
(:mod:`ifd.sweep.grid`, :mod:`ifd.sweep.spec`), a ``jsbsim:NAME@V,H`` identification condition and a sampled
path's columns are all checked here, so a number refused on one path is refused on all of them, with one line
naming where it came from, the value and the bound. The bounds are physical (an airspeed of a fixed-wing
aircraft, a density of air, a tether of at most ten kilometres) or they bound the work a run is asked for
(phases, laps, control steps): a number outside them is a typo, never a result.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


class LimitError(ValueError):
    """A number outside its quantity's physical bounds (one line: where, the value, the bound)."""


@dataclass(frozen=True)
class Bound:
    """One quantity: ``lo``/``hi`` (None: unbounded on that side; a number must still be finite), each inclusive
    or not; ``integer``: a whole number; ``why``: the reason for the bound, in words."""

    name: str
    unit: str
    lo: float | None
    hi: float | None
    why: str
    lo_inclusive: bool = True
    hi_inclusive: bool = True
    integer: bool = False

    def contains(self, value) -> bool:
        """Whether ``value`` is a (finite; for an integer quantity whole) number inside the bounds."""
        if isinstance(value, bool):
            return False
        if self.integer:
            if not (isinstance(value, int) or (isinstance(value, float) and math.isfinite(value) and value == int(value))):
                return False
        try:
            x = float(value)
        except (TypeError, ValueError, OverflowError):
            return False
        if not math.isfinite(x):
            return False
        if self.lo is not None and not (x >= self.lo if self.lo_inclusive else x > self.lo):
            return False
        if self.integer and self.hi is not None:  # compare whole numbers exactly (2**64 is not 2**64 - 1 as floats)
            return int(value) <= self.hi if self.hi_inclusive else int(value) < self.hi
        return self.hi is None or (x <= self.hi if self.hi_inclusive else x < self.hi)

    def outside(self, values: np.ndarray) -> np.ndarray:
        """Element by element, whether a float array's values are not inside the bounds (non-finite ones included):
        :meth:`contains` for arrays of a quantity that is not integer."""
        lo = -np.inf if self.lo is None else self.lo
        hi = np.inf if self.hi is None else self.hi
        return (~np.isfinite(values) | ((values < lo) if self.lo_inclusive else (values <= lo))
                | ((values > hi) if self.hi_inclusive else (values >= hi)))

    def interval(self) -> str:
        """The bounds as an interval with the unit, e.g. ``[1, 1000] m/s``."""
        lo = "-inf" if self.lo is None else self._number(self.lo)
        hi = "inf" if self.hi is None else self._number(self.hi)
        text = f"{'[' if self.lo_inclusive and self.lo is not None else '('}{lo}, {hi}" \
               f"{']' if self.hi_inclusive and self.hi is not None else ')'}"
        return text + (f" {self.unit}" if self.unit else "")

    def _number(self, x) -> str:
        return f"{x:d}" if self.integer and abs(x) < 10 ** 7 else (f"2^{x.bit_length()} - 1" if self.integer and
                                                                  x == 2 ** x.bit_length() - 1 else f"{x:g}")

    def complaint(self, value) -> str:
        """``must be ... in [lo, hi] unit (why), got VALUE``: the bound and the value, without the place."""
        kind = "a whole number" if self.integer else "a number"
        return f"must be {kind} in {self.interval()} ({self.why}), got {_shown(value)}"

    def check(self, value, where: str, error=LimitError):
        """``value`` (as a float, or an int for an integer quantity) if inside the bounds; else ``error`` of one
        line ``WHERE must be ...`` naming the place, the bound and the value."""
        if not self.contains(value):
            raise error(f"{where} {self.complaint(value)}")
        return int(value) if self.integer else float(value)

    def check_all(self, values, where: str, error=LimitError) -> None:
        """Every value of ``values`` inside the bounds (the first outside them is named)."""
        for v in values:
            self.check(v, where, error)


def _shown(value) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10 ** 16:  # beyond a float too
        digits = str(abs(value))
        return f"{'-' if value < 0 else ''}{digits[0]}.{digits[1:4]}e+{len(digits) - 1}"
    return repr(value) if isinstance(value, str) else str(value)


#: Control steps of one closed-loop flight (laps x lap time / step): ~1e7 steps are ~2 GB of series and ~40 min
#: of JSBSim; below one step nothing is flown.
CONTROL_STEPS = Bound("control steps", "", 1, 10_000_000, "steps of one flight: at least one, ~40 min of JSBSim at "
                      "the most", integer=True)

#: The table: quantity -> Bound. Every path that takes the quantity checks it through this entry.
LIMITS = {b.name: b for b in (
    # circles and paths
    Bound("tether_length", "m", 0.1, 10_000.0, "a tether of 10 cm to 10 km"),
    Bound("radius", "m", 0.01, 10_000.0, "a circle of 1 cm to 10 km"),
    Bound("height", "m", 0.0, 10_000.0, "a circle above its anchor, below the top of a tether of at most 10 km",
          hi_inclusive=False),
    Bound("colatitude", "deg", 0.01, 90.0, "from just off overhead, where there is no circle, to the horizon"),
    Bound("speed", "m/s", 1.0, 1000.0, "a fixed-wing airspeed: no lift below 1 m/s, beyond any aircraft above "
          "1000 m/s"),
    Bound("tension", "N", -1e6, 1e6, "a tether force of at most 1 MN, about a hundred tonnes"),
    Bound("rho", "kg/m^3", 0.01, 5.0, "air: 1.225 at sea level, 0.018 at 30 km; 5 leaves room for reference "
          "conditions"),
    Bound("g", "m/s^2", 0.1, 100.0, "a gravity: 1.62 on the Moon, 9.81 on Earth, 24.8 on Jupiter"),
    Bound("altitude", "m", -400.0, 30_000.0, "from the Dead Sea shore to the top of the standard atmosphere"),
    Bound("stiffness", "N/m", 0.0, 1e7, "a spring tether; 0 is a constant tension"),
    Bound("planet_radius", "m", 1e8, 1e12, "a non-rotating sphere large enough to be flat (>= 1e8 m) and small "
          "enough that its positions keep their precision"),
    Bound("revolutions", "", 0.0, 1000.0, "laps flown; a thousand laps are ~20 min of JSBSim"),
    Bound("laps", "", 0.01, 1000.0, "laps flown: from a hundredth of a lap; a thousand laps are ~20 min of JSBSim"),
    Bound("phases", "", 1, 3600, "phases along the circle: a phase every 0.1 deg at the most", integer=True),
    Bound("dt", "s", 1e-4, 0.05, "a JSBSim and control step of 0.1 to 50 ms"),
    Bound("residual_samples", "", 0, 100_000, "samples of one lap put into JSBSim, ~0.5 ms each", integer=True),
    Bound("fraction", "", 0.0, 1.0, "a normalised position or fraction"),
    Bound("mismatch", "", -1.0, 10.0, "a relative change of a parameter: above -100 % and at most 10 times",
          lo_inclusive=False),
    Bound("angle", "deg", -360.0, 360.0, "an angle of at most one turn either way"),
    Bound("elevation", "deg", -90.0, 90.0, "an elevation above the horizontal"),
    Bound("angular_size", "deg", 0.01, 180.0, "an angular size on the sphere"),
    Bound("velocity", "m/s", -1000.0, 1000.0, "a velocity component no faster than the largest airspeed"),
    Bound("position", "m", -100_000.0, 100_000.0, "within 100 km of the anchor or origin"),
    Bound("wind", "m/s", -100.0, 100.0, "a wind of at most 100 m/s, above the strongest gust measured"),
    Bound("shear_exponent", "", 0.0, 1.0, "a power-law wind shear exponent (1/7 over open ground)",
          hi_inclusive=False),
    Bound("reference_height", "m", 0.1, 10_000.0, "a height above the ground"),
    Bound("acceleration", "m/s^2", -1000.0, 1000.0, "at most about 100 g"),
    Bound("path_angle", "deg", -90.0, 90.0, "a flight-path angle, vertical at the most"),
    Bound("bank", "deg", -75.0, 75.0, "a coordinated turn FGTrim can trim", lo_inclusive=False,
          hi_inclusive=False),
    Bound("climb_angle", "deg", -30.0, 30.0, "a steady climb or glide FGTrim can trim", lo_inclusive=False,
          hi_inclusive=False),
    Bound("mass", "kg", 1e-3, 1e6, "an aircraft of a gram to 1000 tonnes"),
    Bound("area", "m^2", 1e-4, 10_000.0, "a reference area of 1 cm^2 to 1e4 m^2"),
    Bound("drag_coefficient", "", 1e-6, 100.0, "a drag coefficient above zero"),
    Bound("tolerance", "", 0.0, 1000.0, "a tolerance: 0 demands equality, above 1000 nothing could fail"),
    Bound("time", "s", -1e7, 1e7, "a time within about 4 months of the start"),
    Bound("chunk_rows", "", 1, 100_000_000, "rows read at a time", integer=True),
    Bound("samples", "", 1, 10_000_000, "a Latin hypercube drawn whole: 8 bytes per sample and dimension",
          integer=True),
    Bound("seed", "", 0, 2 ** 63 - 1, "a random seed: a whole number >= 0 of at most 63 bits", integer=True),
    Bound("chunk_size", "", 1, 100_000_000, "points per chunk, at most the largest sweep", integer=True),
)}

#: The quantity of each numeric parameter name of a case file's [geometry], [flight] and [sweep] and of a sweep
#: grid (SI names with their unit).
PARAMETERS = {"tether_length_m": "tether_length", "radius_m": "radius", "colatitude_deg": "colatitude",
              "height_m": "height", "speed_mps": "speed", "tension_N": "tension", "rho_kgm3": "rho", "g_mps2": "g"}


def check_control_steps(laps: float, lap_s: float, dt_s: float, where: str, error=LimitError) -> int:
    """The control steps of ``laps`` laps of ``lap_s`` seconds at the step ``dt_s`` (:data:`CONTROL_STEPS`: at least
    one, at most the ceiling of every closed-loop flight), or one line naming ``where``, the steps and the bound."""
    steps = laps * lap_s / dt_s
    whole = round(steps) if math.isfinite(steps) else steps
    if not CONTROL_STEPS.contains(whole):
        raise error(f"{where}: {steps:.3g} control steps ({laps:g} laps of a {lap_s:.3g} s lap at dt = {dt_s:.3g} s); "
                    f"{CONTROL_STEPS.complaint(whole)}")
    return whole
