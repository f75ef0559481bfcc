"""Aircraft parameter sets, loaded from ``NAME/NAME.toml`` files (the single source of truth).

The TOML file keeps the aeronautical conventions its sources use (stability derivatives and
products of inertia in FRD body axes, angles in degrees, names carrying units); this module turns
them into the SI/FLU quantities the IFD works with. The shipped files are package data
(:func:`ifd.resources.aircraft_dir`); the format is described in the README ("Aircraft files").
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np

from .frames import inertia_frd_to_flu
from .polar import LinearParabolicPolar, Polar, PolarError, TabulatedPolar
from .resources import aircraft_dir

try:  # Python >= 3.11
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python 3.10
    import tomli as tomllib


class AircraftError(ValueError):
    """A missing or malformed aircraft parameter file."""


@dataclass(frozen=True)
class StabilityDerivatives:
    """Nondimensional stability and control derivatives in the aeronautical FRD convention.

    Angles and deflections in rad; the rates are nondimensionalised as ``p b/(2V)``, ``q c/(2V)``,
    ``r b/(2V)`` with FRD body rates. Deflections ``u = (delta_a, delta_e, delta_r)`` (seed 000
    eq. 28), positive as in the source tables. ``CL_de`` and ``CD_de`` are the control effect on
    lift and drag that Steps 5-9 iterate on; the side force has no control term (the beta = 0
    construction of Sec. III has no side-force channel to absorb it).
    """

    Cl0: float = 0.0
    Cl_beta: float = 0.0
    Cl_p: float = 0.0
    Cl_r: float = 0.0
    Cl_da: float = 0.0
    Cl_dr: float = 0.0
    Cm0: float = 0.0
    Cm_alpha: float = 0.0
    Cm_q: float = 0.0
    Cm_de: float = 0.0
    Cn0: float = 0.0
    Cn_beta: float = 0.0
    Cn_p: float = 0.0
    Cn_r: float = 0.0
    Cn_da: float = 0.0
    Cn_dr: float = 0.0
    CY_beta: float = 0.0
    CL_de: float = 0.0
    CD_de: float = 0.0


@dataclass(frozen=True, eq=False)
class Aircraft:
    """One aircraft, SI units, inertia in FLU body axes."""

    name: str
    mass_kg: float
    I_B: np.ndarray  # (3, 3) kg m^2, FLU
    S_m2: float
    b_m: float
    c_m: float
    polar: Polar
    derivatives: StabilityDerivatives = field(default_factory=StabilityDerivatives)
    T_max_N: float = math.inf
    #: Deflection limits (delta_a, delta_e, delta_r) in rad; also the JSBSim scale per unit cmd-norm.
    deflection_max_rad: np.ndarray = field(default_factory=lambda: np.radians([25.0, 25.0, 25.0]))
    description: str = ""
    sources: tuple[str, ...] = ()
    path: Path | None = None
    raw: dict = field(default_factory=dict, repr=False)

    @property
    def I_FRD(self) -> np.ndarray:
        return inertia_frd_to_flu(self.I_B)

    @property
    def alpha_max_rad(self) -> float:
        return self.polar.alpha_valid[1]

    @property
    def alpha_min_rad(self) -> float:
        return self.polar.alpha_valid[0]


def resolve_aircraft_path(name_or_path: str | os.PathLike) -> Path:
    """A path to an existing file, or a NAME looked up as ``NAME/NAME.toml`` in the aircraft folders.

    Search order for a name: ``$IFD_AIRCRAFT_PATH`` (colon-separated folders), ``./aircraft``,
    the aircraft shipped with the package (:func:`ifd.resources.aircraft_dir`).
    """
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        if not p.is_file():
            raise AircraftError(f"aircraft file {p} does not exist")
        return p
    name = str(name_or_path)
    dirs = [Path(d) for d in os.environ.get("IFD_AIRCRAFT_PATH", "").split(os.pathsep) if d]
    dirs += [Path.cwd() / "aircraft", aircraft_dir()]
    dirs = list(dict.fromkeys(d.resolve() for d in dirs))
    for d in dirs:
        cand = d / name / f"{name}.toml"
        if cand.is_file():
            return cand
    raise AircraftError(
        f"no aircraft named {name!r} (looked for {name}/{name}.toml in " + ", ".join(str(d) for d in dirs) + ")"
    )


def _num(table: dict, key: str, where: str, default=None, positive=False) -> float:
    if key not in table:
        if default is None:
            raise AircraftError(f"{where}: missing required key {key!r}")
        return float(default)
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise AircraftError(f"{where}: {key} must be a number, got {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise AircraftError(f"{where}: {key} = {v} is not finite")
    if positive and v <= 0:
        raise AircraftError(f"{where}: {key} must be > 0, got {v}")
    return v


def polar_from_table(tab: dict, base_dir: Path, where: str) -> Polar:
    """Build the polar described by an aircraft file's ``[polar]`` table."""
    kind = tab.get("kind", "linear-parabolic")
    try:
        if kind == "linear-parabolic":
            lo = math.radians(_num(tab, "alpha_min_deg", where, -12.0))
            hi = math.radians(_num(tab, "alpha_max_deg", where, 12.0))
            CD0 = _num(tab, "CD0", where)
            CL0 = _num(tab, "CL0", where, 0.0)
            a = tab.get("CL_alpha_per_rad")
            if "k_alpha_per_rad2" in tab:
                if a is None:
                    raise AircraftError(f"{where}: k_alpha_per_rad2 given without CL_alpha_per_rad")
                return LinearParabolicPolar(CL_alpha=_num(tab, "CL_alpha_per_rad", where), CD0=CD0,
                                            k_alpha=_num(tab, "k_alpha_per_rad2", where), CL0=CL0,
                                            alpha_valid=(lo, hi))
            AR = _num(tab, "AR", where, positive=True)
            e = _num(tab, "oswald_e", where, positive=True)
            a0 = _num(tab, "a0_per_rad", where, 2.0 * math.pi)
            return LinearParabolicPolar.from_geometry(
                AR, e, CD0, a0=a0, CL_alpha=None if a is None else _num(tab, "CL_alpha_per_rad", where),
                CL0=CL0, alpha_valid=(lo, hi))
        if kind == "tabulated":
            csv_path = tab.get("csv")
            if not isinstance(csv_path, str):
                raise AircraftError(f"{where}: a tabulated polar needs csv = \"file.csv\"")
            return TabulatedPolar.from_csv(base_dir / csv_path)
        from . import polar360  # the 360-degree polars of seed 001

        return polar360.build_polar(kind, {k: v for k, v in tab.items() if k != "kind"})
    except PolarError as exc:
        raise AircraftError(f"{where}: {exc}") from None
    except (ImportError, KeyError) as exc:
        raise AircraftError(f"{where}: unknown polar kind {kind!r} ({exc})") from None


def load_aircraft(name_or_path: str | os.PathLike) -> Aircraft:
    """Load and check an aircraft parameter file (format: the README, "Aircraft files")."""
    path = resolve_aircraft_path(name_or_path)
    where = str(path)
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise AircraftError(f"{where}: not valid TOML ({exc})") from None
    except OSError as exc:
        raise AircraftError(f"{where}: cannot read ({exc.strerror})") from None
    for section in ("mass", "geometry", "polar"):
        if not isinstance(data.get(section), dict):
            raise AircraftError(f"{where}: missing section [{section}]")
    m, g, pol = data["mass"], data["geometry"], data["polar"]

    mass = _num(m, "mass_kg", where + " [mass]", positive=True)
    Ixx = _num(m, "Ixx_kgm2", where + " [mass]", positive=True)
    Iyy = _num(m, "Iyy_kgm2", where + " [mass]", positive=True)
    Izz = _num(m, "Izz_kgm2", where + " [mass]", positive=True)
    Ixy = _num(m, "Ixy_frd_kgm2", where + " [mass]", 0.0)
    Ixz = _num(m, "Ixz_frd_kgm2", where + " [mass]", 0.0)
    Iyz = _num(m, "Iyz_frd_kgm2", where + " [mass]", 0.0)
    # Products are integrals in FRD axes (Ixz = int x z dm, z down), as aeronautical tables give them.
    I_FRD = np.array([[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]])
    if np.linalg.eigvalsh(I_FRD).min() <= 0:
        raise AircraftError(f"{where} [mass]: the inertia tensor is not positive definite")

    S = _num(g, "S_m2", where + " [geometry]", positive=True)
    if "b_m" in g:
        b = _num(g, "b_m", where + " [geometry]", positive=True)
    else:
        b = math.sqrt(_num(g, "AR", where + " [geometry]", positive=True) * S)
    c = _num(g, "c_m", where + " [geometry]", S / b, positive=True)

    pol = dict(pol)
    if pol.get("kind", "linear-parabolic") == "linear-parabolic" and "k_alpha_per_rad2" not in pol:
        pol.setdefault("AR", b * b / S)
    polar = polar_from_table(pol, path.parent, where + " [polar]")

    dtab = data.get("derivatives", {})
    known = {f.name for f in fields(StabilityDerivatives)}
    unknown = set(dtab) - known
    if unknown:
        raise AircraftError(f"{where} [derivatives]: unknown keys {sorted(unknown)}; known: {sorted(known)}")
    derivs = StabilityDerivatives(**{k: _num(dtab, k, where + " [derivatives]") for k in dtab})

    prop = data.get("propulsion", {})
    T_max = _num(prop, "T_max_N", where + " [propulsion]", math.inf, positive=True)
    ctl = data.get("controls", {})
    dmax = np.radians([_num(ctl, f"{k}_max_deg", where + " [controls]", 25.0, positive=True)
                       for k in ("aileron", "elevator", "rudder")])

    meta = data.get("meta", {})
    return Aircraft(
        name=str(meta.get("name", path.stem)), mass_kg=mass, I_B=inertia_frd_to_flu(I_FRD), S_m2=S,
        b_m=b, c_m=c, polar=polar, derivatives=derivs, T_max_N=T_max, deflection_max_rad=dmax,
        description=str(meta.get("description", "")), sources=tuple(meta.get("sources", ())), path=path, raw=data,
    )
