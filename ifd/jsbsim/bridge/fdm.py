"""The JSBSim bridge: load an aircraft, transfer an IFD state (SI, FLU/NWU) in, read derivatives out. The only
place in ``ifd`` with JSBSim property names, IC writes and JSBSim units (the logger: :mod:`ifd.jsbsim.bridge.quiet_import`;
the vectorised arithmetic of a batch of state transfers: :mod:`ifd.jsbsim.bridge.transfer`).

State transfer (docs/conventions.md): W (NWU) has its origin at the anchor, which JSBSim places at lat = lon = 0,
``anchor_height_m`` above the planet's surface, with NED frame ``D W``. ``r_ECEF = r_anchor + R_ECEF_W p_W``
(``R_ECEF_W = T_l2ec(anchor) D``); attitude ``R_NED_FRD = T_ec2l(aircraft) R_ECEF_W R_W_B D`` at the NED frame OF
THE AIRCRAFT (on a sphere it turns by ~r/R_planet) -> Euler 3-2-1; ``uvw = D R_W_B^T v_W``, ``pqr = D omega_B``;
thrust -> throttle ``T / T_max``; deflections -> ``fcs/*-cmd-norm`` (``u / u_max``); the tether -> the LOCAL-frame
force ``tether``. After ``run_ic()`` (every model evaluated at the IC, no time step) the derivatives and forces are
read back in SI and FLU; the attitude comes from JSBSim's own body-from-ECEF matrix (Tec2b).

Every transfer starts from the same initial condition (:data:`RESET_IC_FILE`, loaded before the IC is written).
JSBSim's ``FGInitialCondition`` derives each value it is given from those it already holds: ``ic/lat-gc-rad``
rescales the previous ECEF vector, and every velocity or attitude write keeps the wind implied by the previous
true airspeed and aerodynamic angles (``vt_NED - v_NED``), which ``run_ic`` hands to the atmosphere as its wind.
Written one after another, the same state landed one ulp of the ECEF radius apart depending on what came before
(rho then changed by 1.4e-11 relative between reading it and using it), and the implied wind grew by ~1e-13 ft/s
with each transfer (measured: 1.7e-11 ft/s after 200, a 1.3e-12 m g force residual). From the reset the placement
is a function of the state alone and the wind is one transfer's rounding.
"""
from __future__ import annotations

import functools
import math
import shutil
import warnings
from pathlib import Path

import numpy as np

from ifd.aircraft.parameters import Aircraft
from ifd.io.atomic import private_temp_dir
from ifd.jsbsim.bridge.geodesy import WGS84_A_FT, WGS84_B_FT, T_ec2l, geodetic_latitude, sea_level_radius
from ifd.jsbsim.bridge.loading import PrivateModelFolder, jsbsim_reason, load_error, load_model, run_ic
from ifd.jsbsim.bridge.quiet_import import CollectingLogger, JSBSimError, import_jsbsim, reraise_interrupt
from ifd.jsbsim.bridge.state import JSBSimState, TurnTrimState
from ifd.jsbsim.bridge.transfer import euler321_one, flip_frd, ic_rows
from ifd.jsbsim.bridge.units import FT_M, LBF_N, LBFFT_NM, SLUG_KG, SLUGFT2_KGM2, SLUGFT3_KGM3
from ifd.jsbsim.xml import aircraft_xml as _model
from ifd.jsbsim.xml.planet import SpherePlanet
from ifd.numerics.frames import D, euler321_to_rotation

_INTEGRATORS = {0: "none", 1: "rectangular Euler", 2: "trapezoidal", 3: "Adams-Bashforth 2", 4: "Adams-Bashforth 3",
                5: "Adams-Bashforth 4", 6: "Buss 1", 7: "Buss 2", 8: "local linearization", 9: "Adams-Bashforth 5"}

_IC_STATE = ("ic/lat-gc-rad", "ic/long-gc-rad", "ic/h-sl-ft", "ic/phi-rad", "ic/theta-rad", "ic/psi-true-rad",
             "ic/u-fps", "ic/v-fps", "ic/w-fps", "ic/p-rad_sec", "ic/q-rad_sec", "ic/r-rad_sec")
_INPUTS = ("fcs/aileron-cmd-norm", "fcs/elevator-cmd-norm", "fcs/rudder-cmd-norm", "fcs/roll-trim-cmd-norm",
           "fcs/pitch-trim-cmd-norm", "fcs/yaw-trim-cmd-norm", "ifd/Cl-extra", "ifd/Cm-extra", "ifd/Cn-extra")
_TETHER_DIR = ("external_reactions/tether/x", "external_reactions/tether/y", "external_reactions/tether/z")
#: The initial condition every state transfer starts from (FGInitialCondition file format 2): an exact ECEF
#: position, level attitude, no velocity (so no implied wind). Written into the bridge's private folder.
RESET_IC_FILE = "ifd-reset-ic.xml"
_DERIV = ["accelerations/udot-ft_sec2", "accelerations/vdot-ft_sec2", "accelerations/wdot-ft_sec2",
          "accelerations/pdot-rad_sec2", "accelerations/qdot-rad_sec2", "accelerations/rdot-rad_sec2"]


class Bridge(PrivateModelFolder):
    """One JSBSim instance flying ``aircraft`` on the spherical planet (or JSBSim's rotating Earth).

    ``earth=True`` skips the planet file: JSBSim's default WGS84 rotating Earth with J2, whose extra
    terms (Coriolis, centrifugal, J2) then appear in the residuals. ``model_dir`` loads existing XML
    files (``NAME.xml`` and ``planet.xml``) instead of generating them from ``aircraft``.
    """

    FT_M, LBF_N = FT_M, LBF_N  # for the vectorised state transfer (ifd.jsbsim.bridge.transfer)

    def __init__(self, aircraft: Aircraft, *, planet: SpherePlanet | None = None, earth: bool = False,
                 anchor_height_m: float = 0.0, model_dir: str | Path | None = None):
        jsbsim = import_jsbsim()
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
            self._reset_ic_path = self._tmp / RESET_IC_FILE
            self._reset_ic_path.write_text(_reset_ic_xml(WGS84_A_FT if earth else self.planet.radius_ft))
            CollectingLogger.take()
            fdm = jsbsim.FGFDMExec(str(self._tmp))
            fdm.disable_output()
            load_model(fdm, aircraft.name, JSBSimError)
            if not earth:
                planet_path = ac_dir / _model.PLANET_FILE
                if not fdm.load_planet(str(planet_path), False):
                    raise JSBSimError(f"JSBSim could not load the planet {planet_path}: " + jsbsim_reason())
        except Exception as exc:  # jsbsim raises its own BaseError subclasses: one line (ifd.jsbsim.bridge.loading)
            reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
            self.close()
            raise load_error(exc, aircraft.name, JSBSimError) from None
        self.fdm = fdm
        self._pm = fdm.get_property_manager()
        self._nodes: dict = {}
        self.T_scale_N = _model.thrust_scale_N(aircraft)
        self.u_max = np.asarray(aircraft.deflection_max_rad, dtype=float)
        self._deriv_nodes = [self.node(k) for k in _DERIV]
        self._setup_anchor(anchor_height_m)

    # --- plumbing ---------------------------------------------------------------------------
    # bound methods of the nodes every state transfer writes and reads, looked up once (not per call)
    @functools.cached_property
    def _set_ic(self) -> list:
        return [self.node(k).set_double_value for k in _IC_STATE]

    @functools.cached_property
    def _set_in(self) -> list:
        return [self.node(k).set_double_value for k in ("fcs/throttle-cmd-norm", *_INPUTS)]

    @functools.cached_property
    def _set_tether(self) -> list:
        return [self.node(k).set_double_value for k in ("external_reactions/tether/magnitude", *_TETHER_DIR)]

    @functools.cached_property
    def _get_deriv(self) -> list:
        return [n.get_double_value for n in self._deriv_nodes]

    @staticmethod
    def _last_message() -> str:
        """JSBSim's last WARN/ERROR message since the previous call (or a placeholder)."""
        recs = CollectingLogger.take()
        return recs[-1][1] if recs else "no message from JSBSim"

    def reset_ic(self) -> None:
        """Load :data:`RESET_IC_FILE` into JSBSim's initial condition (before writing a state into it)."""
        if not self.fdm.load_ic(str(self._reset_ic_path), False):
            raise JSBSimError("JSBSim could not load its reset initial condition: " + jsbsim_reason())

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

    # --- anchor frame ----------------------------------------------------------------------
    def _setup_anchor(self, h_m: float):
        """Place the anchor at lat = lon = 0, ``h_m`` above sea level; build ``R_ECEF_W``."""
        self.reset_ic()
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

    def local_frame(self, p_W):
        """(lat_gc, lon, height above sea level [ft], T_ec2l) of the point ``p_W``.

        The local NED frame uses the geodetic latitude, as JSBSim's (on the sphere it is the geocentric
        one; on the WGS84 Earth the two differ by ~2 f lat, 1.8e-8 rad at 20 m from the equator).
        """
        r = self.ecef_ft(p_W)
        x, y, z = r.tolist()
        lat, lon = math.atan2(z, math.hypot(x, y)), math.atan2(y, x)
        radius = math.sqrt(r.dot(r))  # np.linalg.norm's own arithmetic for a vector
        if self.earth:
            slr = sea_level_radius(lat, WGS84_A_FT, WGS84_B_FT)
            lat_geod = geodetic_latitude(r, WGS84_A_FT, WGS84_B_FT)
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
        Tl_R = Tl @ self.R_ECEF_W
        phi, theta, psi = euler321_one(Tl_R @ R_W_B @ D)
        uvw = D @ (R_W_B.T @ np.asarray(v_W, dtype=float)) / FT_M
        pqr = D @ np.asarray(omega_B, dtype=float)
        self.reset_ic()
        for f, v in zip(self._set_ic, (lat, lon, h_ft, phi, theta, psi, *uvw.tolist(), *pqr.tolist())):
            f(v)
        self.set_inputs(thrust_N=thrust_N, u=u, C_extra_B=C_extra_B)
        if tether_dir_W is None:
            d = -p_W
            n = np.linalg.norm(d)
            tether_dir_W = d / n if n > 0 else np.zeros(3)
        d_ned = Tl_R @ np.asarray(tether_dir_W, dtype=float)
        for f, v in zip(self._set_tether, (tether_N / LBF_N, *d_ned.tolist())):
            f(v)

    def _set_tether_ned(self, d_ned) -> None:
        for k, v in zip(_TETHER_DIR, d_ned):
            self.set(k, v)

    def set_inputs(self, *, thrust_N=0.0, u=(0.0, 0.0, 0.0), C_extra_B=(0.0, 0.0, 0.0)):
        """Throttle, control commands and extra moment coefficients (FLU in, FRD written)."""
        cmd = np.asarray(u, dtype=float) / self.u_max
        C = D @ np.asarray(C_extra_B, dtype=float)
        for f, v in zip(self._set_in, (thrust_N / self.T_scale_N, *cmd.tolist(), 0.0, 0.0, 0.0, *C.tolist())):
            f(float(v))

    def set_tether_direction_from_state(self):
        """Point the LOCAL-frame tether at the anchor from JSBSim's CURRENT position (Python side; JSBSim
        uses it in the next ``run()``, i.e. one step late)."""
        d = self.r_anchor_ecef_ft - self._vec("position/ecef-{}-ft")
        self._set_tether_ned(self._T_ec2l_here() @ (d / np.linalg.norm(d)))

    def set_tether_system(self, enable: bool, T0_N: float = 0.0, k_N_m: float = 0.0, L0_m: float = 0.0):
        """The XML tether (direction and spring tension computed inside JSBSim's step)."""
        self.set("tether/enable", 1.0 if enable else 0.0)
        self.set("tether/T0-lbs", T0_N / LBF_N)
        self.set("tether/k-lbs_ft", k_N_m * FT_M / LBF_N)
        self.set("tether/L0-ft", L0_m / FT_M)

    def run_ic(self):
        run_ic(self.fdm, JSBSimError, "")
        if not all(map(math.isfinite, [g() for g in self._get_deriv])):
            h = self.get("position/h-agl-ft") * FT_M
            raise JSBSimError(f"JSBSim returned NaN state derivatives (height above the terrain {h:.6g} m; "
                              "JSBSim needs the aircraft above the terrain: raise the anchor height)")

    def run(self):
        if not self.fdm.run():
            raise JSBSimError("JSBSim run() stopped: " + jsbsim_reason())

    def set_dt(self, dt_s: float) -> None:
        """JSBSim's integration time step [s]."""
        self.fdm.set_dt(dt_s)

    def integrators(self) -> dict:
        """The names of JSBSim's four integrators (``simulation/integrator/...``)."""
        return {k: _INTEGRATORS.get(int(self.get(f"simulation/integrator/{k}")), "?")
                for k in ("rate/rotational", "rate/translational", "position/rotational", "position/translational")}

    def trim_turn(self, speed_mps: float, phi_rad: float, height_m: float) -> TurnTrimState:
        """FGTrim mode 5 (turn) at speed ``speed_mps`` [m/s] and Euler roll ``phi_rad`` [rad], ``height_m`` [m]
        above the anchor, heading North, no tether; JSBSim's own roll/yaw pairing needs the lateral mixing
        (see :func:`ifd.jsbsim.xml.aircraft_xml.lateral_mixing_matrix`), switched off again afterwards."""
        jsbsim = import_jsbsim()
        self.set_tether_system(False)
        self.set_inputs()
        V_fps = speed_mps / FT_M
        ic = {"lat-gc-rad": 0.0, "long-gc-rad": 0.0, "h-sl-ft": height_m / FT_M + self.anchor_height_m / FT_M,
              "psi-true-rad": 0.0, "theta-rad": 0.0, "phi-rad": phi_rad,
              "u-fps": V_fps, "v-fps": 0.0, "w-fps": 0.0,  # a clean velocity before vt/alpha/gamma
              "p-rad_sec": 0.0, "q-rad_sec": 0.0, "r-rad_sec": 0.0,
              "vt-fps": V_fps, "alpha-rad": 0.05, "beta-rad": 0.0, "gamma-rad": 0.0}
        self.set("external_reactions/tether/magnitude", 0.0)
        self.reset_ic()
        for k, v in ic.items():
            self.set(f"ic/{k}", v)
        self.set("fcs/throttle-cmd-norm", 0.2)
        self.set("ifd/lateral-mixing", 1.0)
        self.run_ic()
        try:
            ok = jsbsim.FGTrim(self.fdm, jsbsim.TrimMode.TURN).do_trim()
            why = "" if ok else self._last_message()
        except Exception as exc:  # TrimFailureError
            reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
            ok, why = False, " ".join(str(exc).split())
        state = self.read()
        deriv = self.derivatives_raw()
        defl = (self.get("ifd/da-rad"), self.get("ifd/de-rad"), self.get("ifd/dr-rad"))
        self.set("ifd/lateral-mixing", 0.0)
        return TurnTrimState(bool(ok), why, state, deriv, defl)

    # --- places and scales -----------------------------------------------------------------
    def ecef_m(self, p_W) -> np.ndarray:
        """ECEF position [m] (from the planet's centre) of the point ``p_W``."""
        return self.ecef_ft(p_W) * FT_M

    @property
    def sea_level_radius_m(self) -> float:
        return self.sea_level_radius_ft * FT_M

    @property
    def planet_radius_m(self) -> float | None:
        """The sphere's radius [m] (None on JSBSim's rotating Earth)."""
        return None if self.earth else self.planet.radius_m

    def position_quantum_x_m(self) -> float:
        """One ulp [m] of the anchor's ECEF x coordinate (JSBSim stores positions in ft)."""
        return float(np.spacing(self.r_anchor_ecef_ft[0]) * FT_M)

    def position_quantum_radius_m(self) -> float:
        """One ulp [m] of the anchor's ECEF radius."""
        return float(np.spacing(np.linalg.norm(self.r_anchor_ecef_ft)) * FT_M)

    # --- read-back -------------------------------------------------------------------------
    def derivatives_raw(self) -> np.ndarray:
        """(udot, vdot, wdot [ft/s^2], pdot, qdot, rdot [rad/s^2]) as JSBSim reports them (FRD)."""
        return np.array([g() for g in self._get_deriv])

    def derivatives_SI(self) -> np.ndarray:
        """The six derivatives in SI and FLU: ``(v_dot_B [m/s^2], omega_dot_B [rad/s^2])``."""
        d = self.derivatives_raw()
        return np.concatenate([D @ d[:3] * FT_M, D @ d[3:]])

    def residuals_SI(self, p_W, v_W, R_W_B, omega_B, *, thrust_N, u, tether_N, tether_dir_W):
        """:meth:`set_state`, :meth:`run_ic` and :meth:`residual_SI` for N states at once (arrays (N, 3), (N, 3, 3);
        thrust, deflections and tension per state or shared): the state values are computed vectorised
        (:func:`ifd.jsbsim.bridge.transfer.ic_rows`), JSBSim runs the N initial conditions through the cached setters.
        Returns ``(residuals (N, 6), {i: error})``; a state JSBSim refuses has NaN residuals and its error."""
        rows = ic_rows(self, p_W, v_W, R_W_B, omega_B, thrust_N, u, tether_N, tether_dir_W).tolist()
        setters = self._set_ic + self._set_in + self._set_tether
        raw = np.full((len(rows), 6), np.nan)
        errors = {}
        for i, row in enumerate(rows):
            self.reset_ic()
            for f, v in zip(setters, row):
                f(v)
            try:
                self.run_ic()
            except JSBSimError as exc:
                errors[i] = str(exc)
                continue
            raw[i] = [g() for g in self._get_deriv]
        f = flip_frd(raw[:, :3] * FT_M) * self.aircraft.mass_kg
        tau = flip_frd(raw[:, 3:]) @ np.asarray(self.aircraft.I_B).T
        return np.hstack([f, tau]), errors

    def residual_SI(self) -> np.ndarray:
        """The six derivatives as forces and moments in FLU: ``m v_dot_B`` (N), ``I_B omega_dot_B`` (N m)."""
        d = self.derivatives_raw()
        f = D @ (d[:3] * FT_M) * self.aircraft.mass_kg
        tau = self.aircraft.I_B @ (D @ d[3:])
        return np.concatenate([f, tau])

    def _vec(self, fmt: str, comps="xyz") -> np.ndarray:
        return np.array([self.get(fmt.format(c)) for c in comps])

    @staticmethod
    def _matrix(getter) -> np.ndarray:
        """``getter()`` as an array: the jsbsim module hands back a numpy.matrix (a PendingDeprecationWarning)."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", PendingDeprecationWarning)
            return np.array(getter(), dtype=float)

    def attitude_W_B(self) -> np.ndarray:
        """``R_W_B`` from JSBSim's own body-from-ECEF matrix (``FGPropagate::GetTec2b``, FRD body axes):
        ``R_W_B = R_ECEF_W^T Tec2b^T D``."""
        return self.R_ECEF_W.T @ self._matrix(self.fdm.get_propagate().get_Tec2b).T @ D

    def attitude_W_B_from_euler(self) -> np.ndarray:
        """``R_W_B`` rebuilt from JSBSim's Euler angles 3-2-1 at the aircraft's local NED frame (the convention
        check beside :meth:`attitude_W_B`)."""
        R_NED_FRD = euler321_to_rotation(*(self.get(f"attitude/{a}-rad") for a in ("phi", "theta", "psi")))
        return self.R_ECEF_W.T @ self._T_ec2l_here().T @ R_NED_FRD @ D

    def _T_ec2l_here(self) -> np.ndarray:
        """ECEF -> the local NED frame at JSBSim's current position."""
        return T_ec2l(self.get("position/lat-geod-rad"), self.get("position/long-gc-rad"))

    def W_from_local_ned(self, p_W) -> np.ndarray:
        """``R_W_NED``: the local NED frame JSBSim uses at ``p_W`` (geodetic latitude) expressed in W."""
        return (self.local_frame(p_W)[3] @ self.R_ECEF_W).T

    def read(self) -> JSBSimState:
        """JSBSim's current state, derivatives and forces in SI and FLU/NWU (the attitude from Tec2b)."""
        d = self.derivatives_raw()
        R_W_B = self.attitude_W_B()
        r_ecef = self._vec("position/ecef-{}-ft")
        F_total = D @ self._vec("forces/fb{}-total-lbs") * LBF_N
        weight = D @ self._vec("forces/fb{}-weight-lbs") * LBF_N
        mass = self.get("inertia/mass-slugs") * SLUG_KG
        uvw = self._vec("velocities/{}-fps", "uvw") * FT_M
        return JSBSimState(
            v_dot_B=D @ d[:3] * FT_M, omega_dot_B=D @ d[3:],
            F_total_B=F_total, F_aero_B=D @ self._vec("forces/fb{}-aero-lbs") * LBF_N,
            F_prop_B=D @ self._vec("forces/fb{}-prop-lbs") * LBF_N,
            F_ext_B=D @ self._vec("forces/fb{}-external-lbs") * LBF_N, weight_B=weight,
            tau_total_B=D @ self._vec("moments/{}-total-lbsft", "lmn") * LBFFT_NM,
            tau_aero_B=D @ self._vec("moments/{}-aero-lbsft", "lmn") * LBFFT_NM,
            tau_ext_B=D @ self._vec("moments/{}-external-lbsft", "lmn") * LBFFT_NM,
            alpha=self.get("aero/alpha-rad"), beta=self.get("aero/beta-rad"),
            rho=self.get("atmosphere/rho-slugs_ft3") * SLUGFT3_KGM3,
            g=self.get("accelerations/gravity-ft_sec2") * FT_M,
            g_W=R_W_B @ weight / mass, mass=mass,
            qbar=self.get("aero/qbar-psf") * LBF_N / FT_M ** 2, vt=self.get("velocities/vt-fps") * FT_M,
            p_W=self.R_ECEF_W.T @ ((r_ecef - self.r_anchor_ecef_ft) * FT_M), v_W=R_W_B @ (D @ uvw), R_W_B=R_W_B,
            omega_B=D @ self._vec("velocities/{}-rad_sec", "pqr"),
            euler_frd=(self.get("attitude/phi-rad"), self.get("attitude/theta-rad"), self.get("attitude/psi-rad")),
            throttle=self.get("fcs/throttle-pos-norm"), thrust=self.get("propulsion/engine/thrust-lbs") * LBF_N,
        )

    def environment(self, p_W) -> tuple[float, np.ndarray]:
        """(rho, g_W) that JSBSim uses at ``p_W`` (read after a ``run_ic()`` at rest there, level attitude)."""
        R_level = self.W_from_local_ned(p_W) @ D  # body axes = local NED turned to FLU
        self.set_state(p_W, np.zeros(3), R_level, np.zeros(3))
        self.run_ic()
        st = self.read()
        return st.rho, st.g_W

    def inertia_FRD_read(self) -> np.ndarray:
        """JSBSim's inertia tensor J (FRD, kg m^2) (valid after a run_ic)."""
        return self._matrix(self.fdm.get_mass_balance().get_J) * SLUGFT2_KGM2


def _reset_ic_xml(x_ft: float) -> str:
    """:data:`RESET_IC_FILE`'s text: ECEF position ``(x_ft, 0, 0)`` [ft], level attitude, no velocity."""
    return ('<?xml version="1.0"?>\n<!-- Generated by ifd (ifd/jsbsim/bridge/fdm.py): the state every transfer starts '
            'from. -->\n<initialize name="ifd-reset" version="2.0">\n'
            f'  <position frame="ECEF"> <x unit="FT"> {float(x_ft)!r} </x> <y unit="FT"> 0.0 </y> '
            '<z unit="FT"> 0.0 </z> </position>\n'
            '  <orientation unit="RAD" frame="LOCAL"> <roll> 0.0 </roll> <pitch> 0.0 </pitch> <yaw> 0.0 </yaw> '
            '</orientation>\n</initialize>\n')
