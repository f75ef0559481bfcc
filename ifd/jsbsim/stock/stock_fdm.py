"""A bridge for UNMODIFIED JSBSim aircraft: load, set a state, read the residual by source, trim.

Besides :mod:`ifd.jsbsim.bridge.fdm` this is the only module that knows JSBSim property names. The aircraft's
folder is copied into a temporary root (JSBSim's installed folders are only read); engines and systems are
read from JSBSim's own folders. The planet is JSBSim's default rotating WGS84 Earth (FGTrim's world).

Facts about JSBSim 1.3.3 this module relies on (each checked in ``tests/jsbsim/test_identify.py`` or
``tests/jsbsim/test_stock_facts.py``):

* ``run_ic()`` runs the models twice at zero time step (``FGFDMExec::RunIC``: ``Initialize`` runs once, then
  ``Run``), and ``aero/alphadot-rad_sec`` in the second pass is computed from the first pass's accelerations:
  a state far from equilibrium feels its own imbalance through the alpha-dot terms. The value read back
  after ``run_ic()`` is the one the aerodynamics used, so probes can remove it (:mod:`ifd.jsbsim.stock.identify`).
* engines run only after ``propulsion/set-running`` (which also sets throttle and mixture to 1) and a
  propeller reaches its steady state for a throttle only through ``FGPropulsion::GetSteadyState``;
* control actuators with lag are bypassed only while the trim status is on, so every probe runs with it on;
* ``simulation/do_simple_trim``: 0 longitudinal, 1 full, 5 turn; it raises when FGTrim fails; FGTrim moves
  ``fcs/pitch-trim-cmd-norm``, not the elevator command; its alpha axis searches ``[aero/alpha-min-rad,
  aero/alpha-max-rad]``, -5..20 deg when an aircraft leaves both at 0 (the 737: at 153 m/s, 9000 m that bracket
  fails, alpha-max lowered to 15 deg converges);
* some aerodynamics also take ``aero/cl-squared`` (an induced drag, J3Cub) from the previous pass;
* a constant-speed propeller's governor (``Pitch -= dRPM * dt``) diverges under ``GetSteadyState``'s 0.5 s step,
  which FGTrim uses too (c310: the blade angle bangs between its limits and FGTrim reports that udot "doesn't
  appear to be trimmable"): :meth:`ForeignAircraft.freeze_governors`;
* a failed FGTrim can leave a piston engine's state NaN (c172x turning at 65 m/s): the aircraft is reloaded.

Frames: JSBSim body axes are FRD; everything returned is SI in FLU (``D`` flips y and z).

Split by idea: :mod:`ifd.jsbsim.stock.locate` (where an aircraft lives), :mod:`ifd.jsbsim.stock.engine_control`
(starting, settling and freezing the engines), :mod:`ifd.jsbsim.stock.fgtrim_outcome` (FGTrim and its model passes),
:mod:`ifd.jsbsim.stock.readings` (the typed readings); their public names are re-exported here.
"""
from __future__ import annotations

import math
import re
import warnings

import numpy as np

from ifd.io.atomic import private_temp_dir
from ifd.jsbsim.bridge.loading import PrivateModelFolder, load_error, load_model, run_ic
from ifd.jsbsim.bridge.quiet_import import CollectingLogger, JSBSimError, import_jsbsim, reraise_interrupt
from ifd.jsbsim.bridge.units import FT_M, LBF_N, LBFFT_NM, SLUGFT2_KGM2, SLUGFT3_KGM3, SLUG_KG
from ifd.jsbsim.stock.engine_control import EngineControls
from ifd.jsbsim.stock.fgtrim_outcome import TRIM_MODES, TRIM_TOL_FT_S2, TRIM_TOL_RAD_S2, TrimOutcome, counted_trim
from ifd.jsbsim.stock.locate import ForeignError, copy_model_folder, jsbsim_root, locate, shipped_names
from ifd.jsbsim.stock.readings import SOURCES, MassProperties, Reading, euler321
from ifd.numerics.frames import D

#: 1 inch in m (JSBSim's structural frame is in inches).
IN_M = FT_M / 12.0

#: Re-exported: the public names of the split-off modules (callers import them from here).
__all__ = ["ForeignAircraft", "ForeignError", "Reading", "MassProperties", "TRIM_MODES", "TRIM_TOL_FT_S2",
           "TRIM_TOL_RAD_S2", "TrimOutcome", "SURFACE_CANDIDATES", "IN_M", "jsbsim_root", "locate", "shipped_names"]
_SOURCES = SOURCES
#: Where each surface's position [rad] may live, in order of preference (the IFD deflections delta_a, delta_e,
#: delta_r); the first that exists and moves with its command is used (``ifd/*-rad``: ifd's own generated models).
SURFACE_CANDIDATES = (("fcs/left-aileron-pos-rad", "fcs/aileron-pos-rad", "ifd/da-rad"),
                      ("fcs/elevator-pos-rad", "ifd/de-rad"), ("fcs/rudder-pos-rad", "ifd/dr-rad"))
_AERO_NOW = tuple([f"forces/fb{c}-aero-lbs" for c in "xyz"] + [f"moments/{c}-aero-lbsft" for c in "lmn"]
                  + ["aero/alphadot-rad_sec", "aero/betadot-rad_sec"])
_READ_FIXED = tuple(
    [f"forces/fb{c}-{s}-lbs" for s in _SOURCES + ("weight",) for c in "xyz"]
    + [f"moments/{c}-{s}-lbsft" for s in _SOURCES for c in "lmn"]
    + [f"accelerations/{c}dot-ft_sec2" for c in "uvw"] + [f"accelerations/{c}dot-rad_sec2" for c in "pqr"]
    + ["attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad", "aero/alpha-rad", "aero/beta-rad",
       "aero/alphadot-rad_sec", "aero/betadot-rad_sec", "aero/qbar-psf", "atmosphere/rho-slugs_ft3",
       "velocities/vt-fps", "inertia/mass-slugs"]
    + [f"velocities/{c}-rad_sec" for c in "pqr"] + [f"velocities/{c}-fps" for c in "uvw"])


def _zero() -> float:
    """The reading of a property the aircraft lacks."""
    return 0.0


class ForeignAircraft(PrivateModelFolder, EngineControls):
    """One unmodified JSBSim aircraft in its own FGFDMExec (a temporary copy of its folder)."""

    def __init__(self, name_or_path: str, *, flaps_norm: float = 0.0, gear_down: bool | None = None):
        self.name, src = locate(name_or_path)
        self.source_dir = src
        self._tmp = private_temp_dir("foreign")
        try:
            copy_model_folder(src, self._tmp / "aircraft" / self.name)
        except BaseException:  # a refusal, or a Ctrl-C / SIGTERM during the copy: the partial copy goes too
            self.close()
            raise
        self.flaps_norm = float(flaps_norm)
        self.gear_down = gear_down
        self.reloads = 0
        self._load()

    def _load(self):
        """A fresh FGFDMExec on the temporary copy (the installed folders are only read)."""
        jsbsim = import_jsbsim()
        try:
            root = jsbsim_root()
            CollectingLogger.take()
            fdm = jsbsim.FGFDMExec(str(self._tmp))
            fdm.set_engine_path(str(root / "engine"))
            fdm.set_systems_path(str(root / "systems"))
            fdm.disable_output()
            load_model(fdm, self.name, ForeignError)
            fdm.disable_output()  # the model's own <output> elements would write files
        except Exception as exc:  # jsbsim raises its own BaseError subclasses: one line (ifd.jsbsim.bridge.loading)
            reraise_interrupt(exc)  # a signal inside a JSBSim callback is no JSBSim error
            err = load_error(exc, self.name, ForeignError, keep=(JSBSimError,))
            copy = re.compile(rf"\S*{re.escape(self._tmp.name)}/aircraft/{re.escape(self.name)}")
            self.close()  # JSBSim's messages name the copy it read, gone now: name the user's folder instead
            raise type(err)(copy.sub(lambda _: str(self.source_dir), str(err))) from None
        self.fdm = fdm
        self._pm = fdm.get_property_manager()
        self.n_engines = fdm.get_propulsion().get_num_engines()
        self._node_cache: dict = {}
        self._reader_cache: dict = {}  # names -> the nodes' bound readers (values())
        self._governed = None
        self.blade_angles_deg: list | None = None  # set by freeze_governors
        self.engines_running = False
        self._mixture = None
        self.surface_props = tuple(c[0] for c in SURFACE_CANDIDATES)

    def origin(self) -> str:
        """Where the definition came from: "shipped with JSBSim" or the folder given."""
        try:
            if self.source_dir.resolve() == (jsbsim_root() / "aircraft" / self.name).resolve():
                return "shipped with JSBSim"
        except OSError:
            pass
        return str(self.source_dir)

    def reload(self):
        """Start over after JSBSim's engine state became NaN (FGTrim can leave it so): a new FGFDMExec configured
        as before (flaps, gear, engines, frozen blade angles, surface properties)."""
        surfaces, angles, governed = self.surface_props, self.blade_angles_deg, self._governed
        running, mixture = self.engines_running, self._mixture
        self._load()
        self.configure()
        self.set_state(vt_mps=50.0, altitude_m=1000.0, alpha_rad=0.05)
        self.run_ic()
        self.surface_props = surfaces
        if running:
            self.start_engines(mixture)
        if angles:
            self.hold_blade_angles(governed, angles)
        self._governed, self.blade_angles_deg = governed, angles
        self.reloads += 1

    # --- plumbing -------------------------------------------------------------------------------
    def has(self, name: str) -> bool:
        return self._pm.hasNode(name)

    def get(self, name: str) -> float:
        if not self._pm.hasNode(name):
            raise ForeignError(f"JSBSim aircraft {self.name!r} has no property {name!r}")
        return float(self.fdm[name])

    def set(self, name: str, value: float) -> None:
        self.fdm[name] = float(value)

    # --- configuration --------------------------------------------------------------------------
    def configure(self):
        """Flaps and gear SET (position and command), trim status on (actuator lags bypassed)."""
        self.set("fcs/flap-cmd-norm", self.flaps_norm)
        self.set("fcs/flap-pos-norm", self.flaps_norm)
        if self.gear_down is not None and self.has("gear/gear-cmd-norm"):
            v = 1.0 if self.gear_down else 0.0
            self.set("gear/gear-cmd-norm", v)
            self.set("gear/gear-pos-norm", v)
        self.fdm.set_trim_status(True)

    def choose_surfaces(self) -> tuple:
        """Pick the position property of each surface (see ``SURFACE_CANDIDATES``); call after a ``run_ic``."""
        chosen = []
        for i, cands in enumerate(SURFACE_CANDIDATES):
            have = [c for c in cands if self.has(c)]
            pick = have[0] if have else None
            for c in have:
                vals = []
                for cmd in (0.5, -0.5):
                    self.set_controls(**{("aileron", "elevator", "rudder")[i]: cmd})
                    self.run_ic()
                    vals.append(self.get(c))
                if abs(vals[0] - vals[1]) > 1e-9:
                    pick = c
                    break
            chosen.append(pick)
        self.set_controls()
        self.surface_props = tuple(chosen)
        return self.surface_props

    def surface_positions(self) -> np.ndarray:
        """(delta_a, delta_e, delta_r) [rad] as the aircraft's FCS set them (0 for a surface it does not have)."""
        return np.array([self.get(p) if p else 0.0 for p in self.surface_props])

    def trim_outputs(self) -> dict:
        """What FGTrim leaves besides the state: throttle, attitude, the pitch-trim command, the turn rate."""
        return {"throttle": self.get("fcs/throttle-cmd-norm") if self.n_engines else 0.0,
                "theta_rad": self.get("attitude/theta-rad"), "phi_rad": self.get("attitude/phi-rad"),
                "pitch_trim_cmd": self.get("fcs/pitch-trim-cmd-norm"),
                "psidot_radps": self.get("velocities/psidot-rad_sec")}

    def alpha_bracket(self) -> tuple[float, float]:
        """FGTrim's alpha axis searches ``[aero/alpha-min-rad, aero/alpha-max-rad]`` from its midpoint
        (``FGTrimAxis``; -5..20 deg when the aircraft leaves them unset)."""
        return self.get("aero/alpha-min-rad"), self.get("aero/alpha-max-rad")

    def set_alpha_bracket(self, lo_rad: float, hi_rad: float):
        self.set("aero/alpha-min-rad", lo_rad)
        self.set("aero/alpha-max-rad", hi_rad)

    def set_flight_path(self, gamma_rad: float):
        self.set("ic/gamma-rad", gamma_rad)

    def set_controls(self, aileron=0.0, elevator=0.0, rudder=0.0):
        """Normalised commands; the trim commands are zeroed."""
        self.set("fcs/aileron-cmd-norm", aileron)
        self.set("fcs/elevator-cmd-norm", elevator)
        self.set("fcs/rudder-cmd-norm", rudder)
        for k in ("pitch", "roll", "yaw"):
            self.set(f"fcs/{k}-trim-cmd-norm", 0.0)

    def set_state(self, *, vt_mps, altitude_m, alpha_rad=0.0, beta_rad=0.0, theta_rad=None, phi_rad=0.0,
                  psi_rad=0.0, omega_FRD=(0.0, 0.0, 0.0)):
        """IC at lat = lon = 0: body velocity from (V, alpha, beta), attitude, body rates (FRD, ECEF-relative)."""
        V = vt_mps / FT_M
        u = V * math.cos(alpha_rad) * math.cos(beta_rad)
        v = V * math.sin(beta_rad)
        w = V * math.sin(alpha_rad) * math.cos(beta_rad)
        s = self.set
        s("ic/lat-gc-rad", 0.0)
        s("ic/long-gc-rad", 0.0)
        s("ic/h-sl-ft", altitude_m / FT_M)
        s("ic/phi-rad", phi_rad)
        s("ic/theta-rad", alpha_rad if theta_rad is None else theta_rad)
        s("ic/psi-true-rad", psi_rad)
        s("ic/u-fps", u)
        s("ic/v-fps", v)
        s("ic/w-fps", w)
        for k, x in zip("pqr", omega_FRD):
            s(f"ic/{k}-rad_sec", x)

    def run_ic(self):
        run_ic(self.fdm, ForeignError, f" on {self.name!r}")

    # --- read-back ------------------------------------------------------------------------------
    def mass_properties(self) -> MassProperties:
        """Mass, inertia (JSBSim's J, FRD), CG and reference geometry (valid after a ``run_ic``)."""
        with warnings.catch_warnings():  # the jsbsim module hands back a numpy.matrix
            warnings.simplefilter("ignore", PendingDeprecationWarning)
            J = np.array(self.fdm.get_mass_balance().get_J(), dtype=float)
        return MassProperties(
            mass_kg=self.get("inertia/mass-slugs") * SLUG_KG, I_FRD_kgm2=J * SLUGFT2_KGM2,
            cg_structural_m=np.array([self.get(f"inertia/cg-{c}-in") for c in "xyz"]) * IN_M,
            S_m2=self.get("metrics/Sw-sqft") * FT_M ** 2, b_m=self.get("metrics/bw-ft") * FT_M,
            c_m=self.get("metrics/cbarw-ft") * FT_M)

    def _nodes_for(self, names: tuple) -> list:
        nodes = self._node_cache.get(names)
        if nodes is None:
            nodes = [self._pm.get_node(n) if self._pm.hasNode(n) else None for n in names]
            self._node_cache[names] = nodes
        return nodes

    def values(self, names: tuple) -> np.ndarray:
        """The current values of ``names`` (the nodes' readers cached per tuple; 0 for a property the aircraft
        lacks, e.g. the propulsion forces of a glider)."""
        readers = self._reader_cache.get(names)
        if readers is None:
            readers = [_zero if n is None else n.get_double_value for n in self._nodes_for(names)]
            self._reader_cache[names] = readers
        return np.array([r() for r in readers])

    def aero_now(self) -> np.ndarray:
        """(F_aero FRD lbf, M_aero FRD lbf ft, alpha-dot, beta-dot): the quick read of a repeated probe."""
        return self.values(_AERO_NOW)

    def read(self) -> Reading:
        x = self.values(_READ_FIXED + tuple(f"propulsion/engine[{i}]/thrust-lbs" for i in range(self.n_engines)))
        k = 0

        def take(n):
            nonlocal k
            out = x[k:k + n]
            k += n
            return out

        F = {s: D @ take(3) * LBF_N for s in _SOURCES + ("weight",)}
        M = {s: D @ take(3) * LBFFT_NM for s in _SOURCES}
        vdot, wdot = take(3) * FT_M, take(3)
        phi, theta, psi = take(3)
        alpha, beta, adot, bdot, qbar, rho, vt, mass = take(8)
        omega, uvw = take(3), take(3)
        thrust = float(take(self.n_engines).sum()) * LBF_N
        return Reading(
            F_B=F, M_B=M, v_dot_B=D @ vdot, omega_dot_B=D @ wdot, alpha_rad=alpha, beta_rad=beta,
            alphadot_radps=adot, betadot_radps=bdot, qbar_Pa=qbar * LBF_N / FT_M ** 2, rho_kgm3=rho * SLUGFT3_KGM3,
            vt_mps=vt * FT_M, R_NED_FRD=euler321(phi, theta, psi), omega_FRD=omega, thrust_N=thrust,
            mass_kg=mass * SLUG_KG, v_B=D @ uvw * FT_M)

    def evaluate(self) -> Reading:
        """``run_ic()`` at the current IC and inputs, then read (engines keep their current state)."""
        self.run_ic()
        return self.read()

    # --- FGTrim ---------------------------------------------------------------------------------
    def trim(self, mode: str) -> TrimOutcome:
        """FGTrim from the current IC (``simulation/do_simple_trim``, :mod:`ifd.jsbsim.stock.fgtrim_outcome`): converged or
        not, JSBSim's last message, the model passes it took. A trim that left the engines NaN reloads the aircraft."""
        try:
            ok, why, passes = counted_trim(self.fdm, mode)
        finally:
            self.fdm.set_trim_status(True)
        if not self.engines_finite():
            if not ok:
                why += " (FGTrim left the engine state NaN; the aircraft was reloaded)"
            self.reload()
        return TrimOutcome(ok, why, passes)
