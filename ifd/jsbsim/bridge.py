"""The JSBSim bridge: load an aircraft, transfer an IFD state (SI, FLU/NWU) in, read derivatives out.

State transfer (CONVENTIONS.md): the IFD's world frame ``W`` (NWU) has its origin at the anchor,
the sphere's centre of seed 000 Sec. IV. In JSBSim the anchor sits at latitude = longitude = 0 at
height ``anchor_height_m`` above the planet's surface; its NED frame is ``D W``. A point ``p_W`` is put
at ``r_ECEF = r_anchor + R_ECEF_W p_W`` with ``R_ECEF_W = T_l2ec(anchor) D``. The attitude goes
``R_W_B -> R_NED_FRD = T_ec2l(aircraft) R_ECEF_W R_W_B D`` (the NED frame AT THE AIRCRAFT, which on a
sphere differs from the anchor's by about r/R_planet) ``-> Euler 3-2-1``; velocity and rates go to
body FRD with ``D`` (``uvw = D R_W_B^T v_W``, ``pqr = D omega_B``); thrust to throttle
(``T / T_max``); deflections to ``fcs/*-cmd-norm`` (``u / u_max``); the tether tension and the unit
vector from the aircraft to the anchor to the LOCAL-frame force ``tether``.

After ``run_ic()`` (which evaluates every model at the IC without moving time, notes Sec. 4) the six
state derivatives and the force/moment breakdown are read and converted back to SI and FLU.
"""
from __future__ import annotations

import math
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..aircraft import Aircraft
from ..atomic import private_temp_dir
from ..frames import D, rotation_to_euler321, euler321_to_rotation
from . import model as _model
from .planet import SpherePlanet
from .units import FT_M, LBF_N, LBFFT_NM, SLUG_KG, SLUGFT2_KGM2, SLUGFT3_KGM3

_jsbsim = None


class JSBSimError(ValueError):
    """JSBSim refused a model, a state or a trim (one-line reason)."""


class TrimError(JSBSimError):
    """FGTrim did not converge."""


def _import_jsbsim():
    global _jsbsim
    if _jsbsim is None:
        import jsbsim

        jsbsim.FGJSBBase().debug_lvl = 0  # before any FGFDMExec: silences the banner (notes Sec. 6)
        jsbsim.set_logger(_CollectingLogger.instance(jsbsim))
        _jsbsim = jsbsim
    return _jsbsim


class _CollectingLogger:
    """A JSBSim logger that prints nothing and keeps the WARN/ERROR/FATAL records (for error messages)."""

    _inst = None

    @classmethod
    def instance(cls, jsbsim):
        if cls._inst is None:
            class Logger(jsbsim.FGLogger):
                def __init__(self):
                    super().__init__()
                    self.records: list[tuple[int, str]] = []
                    self._level = 0
                    self._buf: list[str] = []

                def set_level(self, level):
                    self._level = int(level)
                    self._buf = []

                def file_location(self, filename, line):
                    self._buf.append(f"{filename}:{line}: ")

                def message(self, message):
                    self._buf.append(message)

                def format(self, format):
                    pass

                def flush(self):
                    if self._level >= int(jsbsim.LogLevel.WARN):
                        text = " ".join("".join(self._buf).split())
                        if text:
                            self.records.append((self._level, text))
                            del self.records[:-50]
                    self._buf = []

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
    return _import_jsbsim().__version__


# --- geometry of the anchor frame ------------------------------------------------------------

def T_ec2l(lat, lon) -> np.ndarray:
    """ECEF -> local NED at (geodetic) latitude/longitude (``FGLocation.cpp``, Stevens & Lewis 1.4-13)."""
    sa, ca, so, co = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    return np.array([[-co * sa, -so * sa, ca], [-so, co, 0.0], [-co * ca, -so * ca, -sa]])


#: JSBSim's default WGS84 ellipsoid (``src/models/FGInertial.cpp``), ft.
WGS84_A_FT = 20925646.32546
WGS84_B_FT = 20855486.5951


def geodetic_latitude(r_ecef, a: float, b: float) -> float:
    """Geodetic latitude of an ECEF point on the ellipsoid (a, b) (fixed-point iteration to rounding).

    JSBSim's local NED frame uses the geodetic latitude (``FGLocation::ComputeDerivedUnconditional``);
    on a sphere it equals the geocentric one.
    """
    x, y, z = (float(v) for v in r_ecef)
    p = math.hypot(x, y)
    if a == b:
        return math.atan2(z, p)
    e2 = 1.0 - (b / a) ** 2
    lat = math.atan2(z, p * (1.0 - e2))
    for _ in range(20):
        sl = math.sin(lat)
        N = a / math.sqrt(1.0 - e2 * sl * sl)
        h = p / math.cos(lat) - N
        new = math.atan2(z, p * (1.0 - e2 * N / (N + h)))
        if new == lat:
            break
        lat = new
    return lat


@dataclass(frozen=True)
class JSBSimState:
    """What JSBSim reports after ``run_ic()``/``run()``, in SI and FLU (body ``B``) / NWU (``W``)."""

    v_dot_B: np.ndarray  # body-frame derivative of the body velocity, FLU (m/s^2): D (udot, vdot, wdot)
    omega_dot_B: np.ndarray  # FLU (rad/s^2): D (pdot, qdot, rdot)
    F_total_B: np.ndarray  # all non-gravity forces, FLU (N)
    F_aero_B: np.ndarray
    F_prop_B: np.ndarray
    F_ext_B: np.ndarray
    weight_B: np.ndarray  # m g in body axes (N)
    tau_total_B: np.ndarray  # (N m) about the CG
    tau_aero_B: np.ndarray
    tau_ext_B: np.ndarray
    alpha: float
    beta: float
    rho: float  # kg/m^3
    g: float  # |gravitational acceleration| at the vehicle (m/s^2)
    g_W: np.ndarray  # gravity vector in W (m/s^2), from JSBSim's weight vector
    mass: float  # kg
    qbar: float  # Pa
    vt: float  # m/s
    p_W: np.ndarray
    v_W: np.ndarray
    R_W_B: np.ndarray
    omega_B: np.ndarray
    euler_frd: tuple  # (phi, theta, psi) at the local NED frame of the aircraft
    throttle: float
    thrust: float  # N


_DERIV = ["accelerations/udot-ft_sec2", "accelerations/vdot-ft_sec2", "accelerations/wdot-ft_sec2",
          "accelerations/pdot-rad_sec2", "accelerations/qdot-rad_sec2", "accelerations/rdot-rad_sec2"]


class Bridge:
    """One JSBSim instance flying ``aircraft`` on the spherical planet (or JSBSim's rotating Earth).

    ``earth=True`` skips the planet file: JSBSim's default WGS84 rotating Earth with J2, whose extra
    terms (Coriolis, centrifugal, J2) then appear in the residuals. ``model_dir`` loads existing XML
    files (``NAME.xml`` and ``planet.xml``) instead of generating them from ``aircraft``.
    """

    def __init__(self, aircraft: Aircraft, *, planet: SpherePlanet | None = None, earth: bool = False,
                 anchor_height_m: float = 0.0, model_dir: str | Path | None = None):
        jsbsim = _import_jsbsim()
        self.aircraft = aircraft
        self.earth = bool(earth)
        self.planet = None if earth else (planet or SpherePlanet())
        self._tmp = private_temp_dir("jsbsim")
        try:
            ac_dir = self._tmp / "aircraft" / aircraft.name
            if model_dir is None:
                _model.write_model(aircraft, ac_dir, self.planet)
            else:
                ac_dir.mkdir(parents=True)
                for f in Path(model_dir).glob("*.xml"):
                    shutil.copy2(f, ac_dir / f.name)
            _CollectingLogger.take()
            fdm = jsbsim.FGFDMExec(str(self._tmp))
            fdm.disable_output()
            if not fdm.load_model(aircraft.name):
                raise JSBSimError(f"JSBSim could not load aircraft {aircraft.name!r}: " + self._reason())
            if not earth:
                planet_path = ac_dir / _model.PLANET_FILE
                if not fdm.load_planet(str(planet_path), False):
                    raise JSBSimError(f"JSBSim could not load the planet {planet_path}: " + self._reason())
        except JSBSimError:
            self.close()
            raise
        except Exception as exc:  # jsbsim raises its own BaseError subclasses
            self.close()
            raise JSBSimError(f"JSBSim failed loading {aircraft.name!r}: {' '.join(str(exc).split())}") from None
        self.fdm = fdm
        self._pm = fdm.get_property_manager()
        self._nodes: dict = {}
        self.T_scale_N = _model.thrust_scale_N(aircraft)
        self.u_max = np.asarray(aircraft.deflection_max_rad, dtype=float)
        self._deriv_nodes = [self.node(k) for k in _DERIV]
        self._setup_anchor(anchor_height_m)

    # --- plumbing ---------------------------------------------------------------------------
    @staticmethod
    def _reason() -> str:
        recs = _CollectingLogger.take()
        errs = [t for lvl, t in recs if lvl >= 4] or [t for _, t in recs]
        return (errs[-1] if errs else "no message from JSBSim")[:300]

    def node(self, name: str):
        """A cached property node; raises :class:`JSBSimError` for a property JSBSim does not have."""
        n = self._nodes.get(name)
        if n is None:
            if not self._pm.hasNode(name):
                raise JSBSimError(f"JSBSim has no property {name!r}")
            n = self._pm.get_node(name)
            self._nodes[name] = n
        return n

    def get(self, name: str) -> float:
        return self.node(name).get_double_value()

    def set(self, name: str, value: float) -> None:
        self.node(name).set_double_value(float(value))

    def close(self):
        if getattr(self, "_tmp", None) is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None

    def __del__(self):  # pragma: no cover - best effort
        try:
            self.close()
        except Exception:
            pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # --- anchor frame ----------------------------------------------------------------------
    def _setup_anchor(self, h_m: float):
        """Place the anchor at lat = lon = 0, ``h_m`` above sea level; build ``R_ECEF_W``."""
        for k, v in (("ic/lat-gc-rad", 0.0), ("ic/long-gc-rad", 0.0), ("ic/h-sl-ft", h_m / FT_M),
                     ("ic/u-fps", 0.0), ("ic/v-fps", 0.0), ("ic/w-fps", 0.0)):
            self.set(k, v)
        self.fdm.run_ic()  # only positions are read: the derivatives at the anchor may be NaN (on the terrain)
        self.anchor_height_m = float(h_m)
        self.sea_level_radius_ft = self.get("inertial/sea-level-radius_ft")
        self.r_anchor_ecef_ft = np.array([self.get(f"position/ecef-{c}-ft") for c in "xyz"])
        lat, lon = self.get("position/lat-geod-rad"), self.get("position/long-gc-rad")
        self.R_ECEF_W = T_ec2l(lat, lon).T @ D
        # the IC at the anchor is a throw-away state; anchor values for the XML tether system:
        for c, v in zip("xyz", self.r_anchor_ecef_ft):
            self.set(f"tether/anchor-ecef-{c}-ft", v)

    def ecef_ft(self, p_W) -> np.ndarray:
        return self.r_anchor_ecef_ft + (self.R_ECEF_W @ np.asarray(p_W, dtype=float)) / FT_M

    def W_from_ecef_ft(self, r_ecef_ft) -> np.ndarray:
        return self.R_ECEF_W.T @ ((np.asarray(r_ecef_ft, dtype=float) - self.r_anchor_ecef_ft) * FT_M)

    def local_frame(self, p_W):
        """(lat_gc, lon, height above sea level [ft], T_ec2l) of the point ``p_W``.

        The local NED frame uses the geodetic latitude, as JSBSim's (on the sphere it is the geocentric
        one; on the WGS84 Earth the two differ by ~2 f lat, 1.8e-8 rad at 20 m from the equator).
        """
        r = self.ecef_ft(p_W)
        rxy = math.hypot(r[0], r[1])
        lat, lon = math.atan2(r[2], rxy), math.atan2(r[1], r[0])
        radius = float(np.linalg.norm(r))
        if self.earth:
            a, b = WGS84_A_FT, WGS84_B_FT
            e2 = 1.0 - (b / a) ** 2
            slr = b / math.sqrt(1.0 - e2 * math.cos(lat) ** 2)  # FGLocation::GetSeaLevelRadius
            lat_geod = geodetic_latitude(r, a, b)
        else:
            slr, lat_geod = self.sea_level_radius_ft, lat
        return lat, lon, radius - slr, T_ec2l(lat_geod, lon)

    # --- state transfer --------------------------------------------------------------------
    def set_state(self, p_W, v_W, R_W_B, omega_B, *, thrust_N=0.0, u=(0.0, 0.0, 0.0),
                  tether_N=0.0, tether_dir_W=None, C_extra_B=(0.0, 0.0, 0.0)):
        """Write an IFD state into JSBSim's IC and inputs (SI, FLU/NWU). Call :meth:`run_ic` next.

        ``tether_dir_W``: unit vector of the tether force in W (default: from ``p_W`` to the anchor);
        ``C_extra_B``: extra moment coefficients (C_l, C_m, C_n) in FLU, written to ``ifd/C?-extra`` in FRD.
        """
        p_W = np.asarray(p_W, dtype=float)
        R_W_B = np.asarray(R_W_B, dtype=float)
        lat, lon, h_ft, Tl = self.local_frame(p_W)
        R_NED_FRD = Tl @ self.R_ECEF_W @ R_W_B @ D
        phi, theta, psi = (float(x) for x in rotation_to_euler321(R_NED_FRD))
        uvw = D @ (R_W_B.T @ np.asarray(v_W, dtype=float)) / FT_M
        pqr = D @ np.asarray(omega_B, dtype=float)
        s = self.set
        s("ic/lat-gc-rad", lat)
        s("ic/long-gc-rad", lon)
        s("ic/h-sl-ft", h_ft)
        s("ic/phi-rad", phi)
        s("ic/theta-rad", theta)
        s("ic/psi-true-rad", psi)
        s("ic/u-fps", uvw[0])
        s("ic/v-fps", uvw[1])
        s("ic/w-fps", uvw[2])
        s("ic/p-rad_sec", pqr[0])
        s("ic/q-rad_sec", pqr[1])
        s("ic/r-rad_sec", pqr[2])
        self.set_inputs(thrust_N=thrust_N, u=u, C_extra_B=C_extra_B)
        if tether_dir_W is None:
            d = -p_W
            n = np.linalg.norm(d)
            tether_dir_W = d / n if n > 0 else np.zeros(3)
        d_ned = Tl @ self.R_ECEF_W @ np.asarray(tether_dir_W, dtype=float)
        s("external_reactions/tether/magnitude", tether_N / LBF_N)
        s("external_reactions/tether/x", d_ned[0])
        s("external_reactions/tether/y", d_ned[1])
        s("external_reactions/tether/z", d_ned[2])

    def set_inputs(self, *, thrust_N=0.0, u=(0.0, 0.0, 0.0), C_extra_B=(0.0, 0.0, 0.0)):
        """Throttle, control commands and extra moment coefficients (FLU in, FRD written)."""
        s = self.set
        s("fcs/throttle-cmd-norm", thrust_N / self.T_scale_N)
        cmd = np.asarray(u, dtype=float) / self.u_max
        s("fcs/aileron-cmd-norm", cmd[0])
        s("fcs/elevator-cmd-norm", cmd[1])
        s("fcs/rudder-cmd-norm", cmd[2])
        for k in ("roll", "pitch", "yaw"):
            s(f"fcs/{k}-trim-cmd-norm", 0.0)
        C = D @ np.asarray(C_extra_B, dtype=float)
        s("ifd/Cl-extra", C[0])
        s("ifd/Cm-extra", C[1])
        s("ifd/Cn-extra", C[2])

    def set_tether_direction_from_state(self):
        """Point the LOCAL-frame tether at the anchor from JSBSim's CURRENT position (Python side; JSBSim
        uses it in the next ``run()``, i.e. one step late)."""
        r = self._vec("position/ecef-{}-ft")
        d = self.r_anchor_ecef_ft - r
        d /= np.linalg.norm(d)
        lat, lon = self.get("position/lat-geod-rad"), self.get("position/long-gc-rad")
        d_ned = T_ec2l(lat, lon) @ d
        self.set("external_reactions/tether/x", d_ned[0])
        self.set("external_reactions/tether/y", d_ned[1])
        self.set("external_reactions/tether/z", d_ned[2])

    def set_tether_system(self, enable: bool, T0_N: float = 0.0, k_N_m: float = 0.0, L0_m: float = 0.0):
        """The XML tether (direction and spring tension computed inside JSBSim's step)."""
        self.set("tether/enable", 1.0 if enable else 0.0)
        self.set("tether/T0-lbs", T0_N / LBF_N)
        self.set("tether/k-lbs_ft", k_N_m * FT_M / LBF_N)
        self.set("tether/L0-ft", L0_m / FT_M)

    def run_ic(self):
        try:
            ok = self.fdm.run_ic()
        except Exception as exc:
            raise JSBSimError(f"JSBSim run_ic failed: {' '.join(str(exc).split())}") from None
        if ok is False:
            raise JSBSimError("JSBSim run_ic failed: " + self._reason())
        if not np.isfinite(self.derivatives_raw()).all():
            h = self.get("position/h-agl-ft") * FT_M
            raise JSBSimError(f"JSBSim returned NaN state derivatives (height above the terrain {h:.6g} m; "
                              "JSBSim needs the aircraft above the terrain: raise the anchor height)")

    def run(self):
        if not self.fdm.run():
            raise JSBSimError("JSBSim run() stopped: " + self._reason())

    # --- read-back -------------------------------------------------------------------------
    def derivatives_raw(self) -> np.ndarray:
        """(udot, vdot, wdot [ft/s^2], pdot, qdot, rdot [rad/s^2]) as JSBSim reports them (FRD)."""
        return np.array([n.get_double_value() for n in self._deriv_nodes])

    def residual_SI(self) -> np.ndarray:
        """The six derivatives as forces and moments in FLU: ``m v_dot_B`` (N), ``I_B omega_dot_B`` (N m)."""
        d = self.derivatives_raw()
        f = D @ (d[:3] * FT_M) * self.aircraft.mass_kg
        tau = self.aircraft.I_B @ (D @ d[3:])
        return np.concatenate([f, tau])

    def _vec(self, fmt: str, comps="xyz") -> np.ndarray:
        return np.array([self.get(fmt.format(c)) for c in comps])

    def attitude_W_B(self) -> np.ndarray:
        """``R_W_B`` from JSBSim's Euler angles at the aircraft's position."""
        r = self._vec("position/ecef-{}-ft")
        lat, lon = self.get("position/lat-geod-rad"), self.get("position/long-gc-rad")
        R_NED_FRD = euler321_to_rotation(self.get("attitude/phi-rad"), self.get("attitude/theta-rad"),
                                         self.get("attitude/psi-rad"))
        return self.R_ECEF_W.T @ T_ec2l(lat, lon).T @ R_NED_FRD @ D, r

    def read(self) -> JSBSimState:
        d = self.derivatives_raw()
        R_W_B, r_ecef = self.attitude_W_B()
        lbf = LBF_N
        F_total = D @ self._vec("forces/fb{}-total-lbs") * lbf
        weight = D @ self._vec("forces/fb{}-weight-lbs") * lbf
        mass = self.get("inertia/mass-slugs") * SLUG_KG
        uvw = self._vec("velocities/{}-fps", "uvw") * FT_M
        return JSBSimState(
            v_dot_B=D @ d[:3] * FT_M, omega_dot_B=D @ d[3:],
            F_total_B=F_total, F_aero_B=D @ self._vec("forces/fb{}-aero-lbs") * lbf,
            F_prop_B=D @ self._vec("forces/fb{}-prop-lbs") * lbf,
            F_ext_B=D @ self._vec("forces/fb{}-external-lbs") * lbf, weight_B=weight,
            tau_total_B=D @ self._vec("moments/{}-total-lbsft", "lmn") * LBFFT_NM,
            tau_aero_B=D @ self._vec("moments/{}-aero-lbsft", "lmn") * LBFFT_NM,
            tau_ext_B=D @ self._vec("moments/{}-external-lbsft", "lmn") * LBFFT_NM,
            alpha=self.get("aero/alpha-rad"), beta=self.get("aero/beta-rad"),
            rho=self.get("atmosphere/rho-slugs_ft3") * SLUGFT3_KGM3,
            g=self.get("accelerations/gravity-ft_sec2") * FT_M,
            g_W=R_W_B @ weight / mass, mass=mass,
            qbar=self.get("aero/qbar-psf") * LBF_N / FT_M ** 2, vt=self.get("velocities/vt-fps") * FT_M,
            p_W=self.W_from_ecef_ft(r_ecef), v_W=R_W_B @ (D @ uvw), R_W_B=R_W_B,
            omega_B=D @ self._vec("velocities/{}-rad_sec", "pqr"),
            euler_frd=(self.get("attitude/phi-rad"), self.get("attitude/theta-rad"), self.get("attitude/psi-rad")),
            throttle=self.get("fcs/throttle-pos-norm"), thrust=self.get("propulsion/engine/thrust-lbs") * lbf,
        )

    def environment(self, p_W) -> tuple[float, np.ndarray]:
        """(rho, g_W) that JSBSim uses at ``p_W`` (read after a ``run_ic()`` at rest there, level attitude)."""
        lat, lon, h_ft, Tl = self.local_frame(p_W)
        R_level = (Tl @ self.R_ECEF_W).T @ D  # body axes = local NED turned to FLU
        self.set_state(p_W, np.zeros(3), R_level, np.zeros(3))
        self.run_ic()
        st = self.read()
        return st.rho, st.g_W

    def inertia_FRD_read(self) -> np.ndarray:
        """JSBSim's inertia tensor J (FRD, kg m^2) (valid after a run_ic)."""
        import warnings

        with warnings.catch_warnings():  # the jsbsim module hands back a numpy.matrix
            warnings.simplefilter("ignore", PendingDeprecationWarning)
            J = np.array(self.fdm.get_mass_balance().get_J(), dtype=float)
        return J * SLUGFT2_KGM2
