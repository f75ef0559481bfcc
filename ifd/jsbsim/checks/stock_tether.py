"""The tethered circle on a REAL JSBSim aircraft.

``ifd check --aircraft jsbsim:NAME`` runs the usual suite on the identified model's generated XML (the spline polar
of :mod:`ifd.jsbsim.xml.polar_functions`: residuals at rounding level, which proves the conversion) and, here, the same IFD
states on a COPY of the aircraft's own definition with the tether added:

* the aircraft's folder is copied into a private temporary folder (JSBSim's installed folders are only read), its
  XML gets the ``tether`` force of ifd's own generated aircraft (``<external_reactions>``, LOCAL frame, at the CG
  JSBSim reports at t = 0; magnitude and NED direction set from Python) and JSBSim loads it with the non-rotating
  spherical planet of the existing checks (:class:`ifd.jsbsim.xml.planet.SpherePlanet`);
* at each phase the general IFD's state (:func:`ifd.jsbsim.checks.circle.exact_ifd_state`, JSBSim's gravity vector and rho
  at the aircraft, from a bridge on the identified model) is put in: attitude relative to the local NED frame of the
  circle point, body velocity and rates, the deflections through the aircraft's command-to-position maps, and the
  throttle solved so that JSBSim's propulsive force along body x is the IFD thrust (the IFD's thrust acts along body
  x through the CG; JSBSim's propeller force direction, its moment and the gyroscopic terms are therefore residual);
* JSBSim's six derivatives are the residual. They are MODEL-FORM errors of the identified model (the real
  aircraft's tables, propwash and cross terms against a model identified in straight and level flight): shown as
  information. What is judged is the EXACT state of the same circle on the unmodified aircraft
  (:func:`ifd.jsbsim.exact.tether.exact_tether`: the exact trim's solver on one phase), at 1e-9. The model-form
  errors are split by source (aerodynamics,
  propulsion, gravity, tether, gear, kinematics) and, for the aerodynamics, by axis (drag/side/lift,
  roll/pitch/yaw) and by kind of term (static, sideslip, rate, control): JSBSim's own per-function outputs of
  each ``<axis>`` (each function is a property) against the identified model's terms.
"""
from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ifd.aircraft.parameters import Aircraft
from ifd.io.atomic import private_temp_folder
from ifd.jsbsim.bridge.fdm import Bridge
from ifd.jsbsim.bridge.units import FT_M, LBF_N, LBFFT_NM
from ifd.jsbsim.checks.circle import Circle, exact_ifd_state, phases, prepare, scalar
from ifd.jsbsim.exact.tether import exact_tether
from ifd.jsbsim.results.stock_tether_types import (AXES, KINDS, AeroTerm, AxisSplit, RealPhase, RealTetherCheck,
                                                   SourceSplit)
from ifd.jsbsim.stock.identified_file import parse_spec
from ifd.jsbsim.stock.locate import copy_model_folder, locate
from ifd.jsbsim.stock.probe import Condition, Prober, _cmd_for, _deflection_map
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft
from ifd.jsbsim.xml.planet import SpherePlanet
from ifd.numerics.bracket_root import illinois
from ifd.numerics.frames import D, rotation_to_euler321

#: 1 inch in m (JSBSim's structural frame is in inches).
IN_M = FT_M / 12.0
#: The tether force added to the copy: the one of ifd's generated aircraft (ifd/jsbsim/xml/aircraft_xml.py), LOCAL frame.
TETHER_MAGNITUDE = "external_reactions/tether/magnitude"
TETHER_DIRECTION = tuple(f"external_reactions/tether/{c}" for c in "xyz")
_AXIS_PROPS = {"DRAG": "drag", "SIDE": "side", "LIFT": "lift", "ROLL": "roll", "PITCH": "pitch", "YAW": "yaw"}


class ForeignTetherError(ValueError):
    """A JSBSim aircraft that cannot carry the tethered-circle check (one line, exit 2)."""


class BeyondFullThrottle(ForeignTetherError):
    """The closed form's thrust is beyond what the real aircraft's full throttle gives at the circle's state."""

    def __init__(self, name: str, T_N: float, T_max_N: float):
        self.T_N, self.T_max_N = T_N, T_max_N
        super().__init__(f"{name}: the circle needs {T_N:.5g} N of thrust, full throttle gives {T_max_N:.5g} N there")


# --- the copy with the tether -------------------------------------------------------------------
def tether_force_xml(cg_structural_m) -> str:
    """The ``tether`` force of ifd's generated aircraft, at the CG (structural inches)."""
    x, y, z = (float(v) / IN_M for v in cg_structural_m)
    return ('    <force name="tether" frame="LOCAL">\n'
            f'      <location unit="IN"> <x>{x!r}</x> <y>{y!r}</y> <z>{z!r}</z> </location>\n'
            "      <direction> <x>0.0</x> <y>0.0</y> <z>1.0</z> </direction>\n"
            "    </force>\n")


def with_tether(xml_text: str, cg_structural_m) -> str:
    """``xml_text`` (an ``fdm_config``) with the tether force added to its ``<external_reactions>`` (created before
    ``</fdm_config>`` when the aircraft has none); the rest of the text is unchanged."""
    force = tether_force_xml(cg_structural_m)
    if re.search(r'<force\s+name="tether"', xml_text):
        raise ForeignTetherError("the aircraft already defines an external force named 'tether'")
    if re.search(r"<external_reactions\s*/>", xml_text):
        return re.sub(r"<external_reactions\s*/>", "<external_reactions>\n" + force + "  </external_reactions>",
                      xml_text, count=1)
    m = re.search(r"<external_reactions\s*>", xml_text)
    if m:
        return xml_text[:m.end()] + "\n" + force + xml_text[m.end():]
    end = xml_text.rfind("</fdm_config>")
    if end < 0:
        raise ForeignTetherError("the aircraft file has no </fdm_config>")
    return xml_text[:end] + "  <external_reactions>\n" + force + "  </external_reactions>\n" + xml_text[end:]


def _cg_at_t0(name: str, cond: Condition) -> np.ndarray:
    with ForeignAircraft(name, flaps_norm=cond.flaps_norm, gear_down=cond.gear_down) as fa:
        _initial_state(fa, cond)
        return fa.mass_properties().cg_structural_m


def _initial_state(fa: ForeignAircraft, cond: Condition) -> None:
    """Configure the aircraft and run its initial condition at the condition's speed and altitude (alpha 0.05 rad):
    where the centre of gravity is read at t = 0 and where the tethered copy starts."""
    fa.configure()
    fa.set_state(vt_mps=cond.speed_mps, altitude_m=cond.altitude_m, alpha_rad=0.05)
    fa.run_ic()


# --- the aerodynamic terms of the copy ------------------------------------------------------------
def axis_functions(xml_text: str) -> dict[str, list[str]]:
    """``axis -> [function property]`` of the ``<aerodynamics>`` axes (DRAG ... YAW) of an aircraft file."""
    aero = ET.fromstring(xml_text).find("aerodynamics")
    if aero is None:
        raise ForeignTetherError("the aircraft has no <aerodynamics> section")
    out: dict[str, list] = {a: [] for a in AXES}
    for axis in aero.findall("axis"):
        key = _AXIS_PROPS.get((axis.get("name") or "").upper())
        if key is None:
            raise ForeignTetherError(f"aerodynamic axis {axis.get('name')!r}: only DRAG/SIDE/LIFT and ROLL/PITCH/YAW "
                                     "axes are split by term")
        for f in axis.findall("function"):
            if not f.get("name"):
                raise ForeignTetherError(f"an unnamed function in the {key} axis (its value is not a property)")
            out[key].append(f.get("name"))
    return out


def ifd_terms(ac: Aircraft, alpha: float, beta: float, omega_FRD, u, qbar_Pa: float, V: float) -> dict:
    """The identified model's aerodynamic terms in JSBSim's axes (drag, side, lift [N]; roll, pitch, yaw about the
    CG, FRD [N m]) by kind: the formulas of :func:`ifd.jsbsim.xml.aircraft_xml.aerodynamics_xml` (eq. 10, eq. 12 with the linear
    model of eq. 27)."""
    d, qS = ac.derivatives, qbar_Pa * ac.S_m2
    da, de, dr = (float(x) for x in u)
    p, q, r = (float(x) for x in omega_FRD)
    bh, ch = ac.b_m / (2 * V), ac.c_m / (2 * V)
    sgn = math.copysign(1.0, math.cos(alpha))
    CL, CD = float(ac.polar.CL(alpha)), float(ac.polar.CD(alpha))
    z = dict.fromkeys(KINDS, 0.0)
    return {
        "drag": z | {"static": qS * CD, "control": qS * d.CD_de * de},
        "side": z | {"sideslip": qS * d.CY_beta * beta * sgn},
        "lift": z | {"static": qS * CL * sgn, "control": qS * d.CL_de * de * sgn},
        "roll": z | {"static": qS * ac.b_m * d.Cl0, "sideslip": qS * ac.b_m * d.Cl_beta * beta,
                     "rate": qS * ac.b_m * (d.Cl_p * bh * p + d.Cl_r * bh * r),
                     "control": qS * ac.b_m * (d.Cl_da * da + d.Cl_dr * dr)},
        "pitch": z | {"static": qS * ac.c_m * (d.Cm0 + d.Cm_alpha * alpha), "rate": qS * ac.c_m * d.Cm_q * ch * q,
                      "control": qS * ac.c_m * d.Cm_de * de},
        "yaw": z | {"static": qS * ac.b_m * d.Cn0, "sideslip": qS * ac.b_m * d.Cn_beta * beta,
                    "rate": qS * ac.b_m * (d.Cn_p * bh * p + d.Cn_r * bh * r),
                    "control": qS * ac.b_m * (d.Cn_da * da + d.Cn_dr * dr)},
    }


# --- the check ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Inputs:
    """One state for the real aircraft in JSBSim's terms (SI; FRD rates; angles against the local NED frame)."""

    V_mps: float
    alpha_rad: float
    beta_rad: float
    euler_rad: tuple
    h_m: float
    omega_FRD: np.ndarray
    u_rad: np.ndarray
    tether_N: float
    tether_NED: np.ndarray


def inputs_at(br: Bridge, p_W, v_W, R_W_B, omega_B, u, F_ext: float, tether_dir_W) -> _Inputs:
    """The IFD state at ``p_W`` (the bridge's anchor frame) as attitude against the local NED frame there, body
    velocity and rates, deflections and the tether's NED direction."""
    _, _, h_ft, Tl = br.local_frame(p_W)
    R_NED_FRD = Tl @ br.R_ECEF_W @ R_W_B @ D
    v_FRD = D @ (R_W_B.T @ v_W)
    V = float(np.linalg.norm(v_FRD))
    return _Inputs(V_mps=V, alpha_rad=math.atan2(v_FRD[2], v_FRD[0]), beta_rad=math.asin(v_FRD[1] / V),
                   euler_rad=tuple(float(a) for a in rotation_to_euler321(R_NED_FRD)), h_m=h_ft * FT_M,
                   omega_FRD=D @ omega_B, u_rad=np.asarray(u, dtype=float), tether_N=float(F_ext),
                   tether_NED=Tl @ br.R_ECEF_W @ np.asarray(tether_dir_W, dtype=float))


class _Tethered:
    """The tethered copy in its own FGFDMExec on the sphere, configured as the identification configures it
    (``freeze_governors``: a constant-speed propeller held at its full-throttle blade angle, as identified; a flight's
    plant keeps its governors working)."""

    def __init__(self, name: str, cond: Condition, planet: SpherePlanet, tmp: Path, freeze_governors: bool = True):
        self.freeze_governors = freeze_governors
        src_name, src = locate(name)
        cg = _cg_at_t0(name, cond)
        folder = tmp / src_name
        copy_model_folder(src, folder)
        xml_path = folder / f"{src_name}.xml"
        self.xml_text = with_tether(xml_path.read_text(errors="replace"), cg)
        xml_path.write_text(self.xml_text)
        (tmp / "planet.xml").write_text(planet.xml())
        self.fa = ForeignAircraft(str(folder), flaps_norm=cond.flaps_norm, gear_down=cond.gear_down)
        self.cond, self.cg_structural_m = cond, cg
        try:
            self._configure(tmp / "planet.xml")
        except BaseException:
            self.fa.close()
            raise

    def _configure(self, planet_xml: Path):
        fa, cond = self.fa, self.cond
        if not fa.fdm.load_planet(str(planet_xml), False):
            raise ForeignTetherError(f"JSBSim could not load the planet for {fa.name!r}")
        _initial_state(fa, cond)
        self.aero_rp_m = np.array([fa.get(f"metrics/aero-rp-{c}-in") for c in "xyz"]) * IN_M
        fa.start_engines(cond.mixture)
        fa.choose_surfaces()
        self.maps = {s: _deflection_map(fa, s) for s in ("aileron", "elevator", "rudder")}
        if self.freeze_governors and fa.n_engines and fa.governed_engines():  # as identified: frozen, full throttle
            fa.set_throttle(1.0)
            fa.freeze_governors()
        self.prober = Prober(fa, cond)

    def close(self):
        self.fa.close()

    def apply(self, x: "_Inputs"):
        """Write one state: IC at lat = lon = 0 at its height (same gravity in body axes on the sphere), deflections
        through the command maps, the tether's magnitude and NED direction."""
        self.fa.set_state(vt_mps=x.V_mps, altitude_m=x.h_m, alpha_rad=x.alpha_rad, beta_rad=x.beta_rad,
                          theta_rad=x.euler_rad[1], phi_rad=x.euler_rad[0], psi_rad=x.euler_rad[2],
                          omega_FRD=x.omega_FRD)
        self.fa.set_controls(*(_cmd_for(*self.maps[s], x.u_rad[i]) for i, s in enumerate(("aileron", "elevator",
                                                                                           "rudder"))))
        self.fa.set(TETHER_MAGNITUDE, x.tether_N / LBF_N)
        for k, c in zip(TETHER_DIRECTION, x.tether_NED):
            self.fa.set(k, c)

    def evaluate(self, x: "_Inputs", throttle: float):
        """JSBSim at ``x`` and ``throttle``, engines settled, run_ic repeated until it forgets the previous state."""
        self.apply(x)
        self.fa.set_throttle(throttle)
        self.fa.settle_engines()
        return self.prober.settled()

    def term_values(self, funcs: dict, F_aero_B) -> dict:
        """Each axis function's value [N, N m] and, for the moments, the aerodynamic force moved from AERORP to
        the CG (JSBSim's axes give moments about AERORP)."""
        d = self.aero_rp_m - self.cg_structural_m  # structural: x aft, y right, z up -> FRD: x fwd, y right, z down
        transfer = np.cross(np.array([-d[0], d[1], -d[2]]), D @ F_aero_B)
        out = {}
        for i, axis in enumerate(AXES):
            scale = LBFFT_NM if i >= 3 else LBF_N
            out[axis] = [self.fa.get(n) * scale for n in funcs[axis]] + ([float(transfer[i - 3])] if i >= 3 else [])
        return out

    def thrust_at(self, x: "_Inputs", throttle: float) -> float:
        return float(self.evaluate(x, throttle).F_B["prop"][0])

    def solve_throttle(self, x: "_Inputs", T_N: float) -> float:
        """The throttle at which JSBSim's propulsive force along body x is ``T_N`` (:func:`ifd.numerics.bracket_root.illinois` on [0, 1])."""
        if self.fa.n_engines == 0:
            if T_N > 1e-9:
                raise ForeignTetherError(f"{self.fa.name} has no engine and the circle needs {T_N:.4g} N of thrust")
            return 0.0
        lo, hi = 0.0, 1.0
        f_lo, f_hi = self.thrust_at(x, lo) - T_N, self.thrust_at(x, hi) - T_N
        if f_hi < 0:
            raise BeyondFullThrottle(self.fa.name, T_N, f_hi + T_N)
        if f_lo > 0:
            return 0.0  # idle thrust exceeds the IFD thrust: the excess is a propulsion residual
        return illinois(lambda t: self.thrust_at(x, t) - T_N, lo, hi, f_lo, f_hi, ftol=1e-9 * max(T_N, 1.0),
                        xtol=1e-13)


def _wind_axes_FLU(alpha: float, beta: float) -> np.ndarray:
    """Rows: JSBSim's drag, side and lift directions in FLU body axes (drag along -x_wind, lift along -z_wind)."""
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    x_w = D @ np.array([ca * cb, sb, sa * cb])
    y_w = D @ np.array([-ca * sb, cb, -sa * sb])
    z_w = D @ np.array([-sa, 0.0, ca])
    return np.array([-x_w, y_w, -z_w])


def _source_split(ac: Aircraft, r, ex_state: dict) -> SourceSplit:
    """JSBSim's forces and moments minus the IFD's, by source; their sum against JSBSim's ``m v_dot``, ``J w_dot``."""
    m, I = ac.mass_kg, ac.I_B
    R, w, v = ex_state["R_W_B"], ex_state["omega_B"], ex_state["v_B"]
    g_B, f_B, T = R.T @ ex_state["g_W"], R.T @ ex_state["f_ext_W"], ex_state["T"]
    T_B = np.array([T, 0.0, 0.0])
    F_aero_ifd = m * np.cross(w, v) - T_B - m * g_B - f_B
    w_js = D @ r.omega_FRD
    force = {"aero": r.F_B["aero"] - F_aero_ifd, "prop": r.F_B["prop"] - T_B, "gravity": r.F_B["weight"] - m * g_B,
             "tether": r.F_B["external"] - f_B, "gear": r.F_B["gear"],
             "kinematics": -(r.mass_kg * np.cross(w_js, r.v_B) - m * np.cross(w, v))}
    M_aero_ifd = np.cross(w, I @ w)  # the IFD's thrust acts through the CG and the tether at it
    moment = {"aero": r.M_B["aero"] - M_aero_ifd, "prop": r.M_B["prop"], "tether": r.M_B["external"],
              "gear": r.M_B["gear"], "kinematics": -(np.cross(w_js, I @ w_js) - np.cross(w, I @ w))}
    return SourceSplit(force_N=force, moment_Nm=moment, total_force_N=r.mass_kg * r.v_dot_B,
                       total_moment_Nm=I @ r.omega_dot_B, wind_axes_B=_wind_axes_FLU(r.alpha_rad, r.beta_rad),
                       F_aero_ifd_B=F_aero_ifd, M_aero_ifd_B=M_aero_ifd)


def _axis_split(tc: _Tethered, funcs: dict, ac: Aircraft, x: _Inputs, throttle: float, qbar_Pa: float
                ) -> tuple[AxisSplit, ...]:
    """Per axis: JSBSim's functions (moments: and the transfer from AERORP to the CG) split by kind against the
    identified model's terms. JSBSim's split is an ordered decomposition of each function's value: ``rate`` = the
    value minus its value with zero rates, ``control`` = that minus its value with zero deflections too, ``sideslip``
    = that minus its value at beta = 0 too, ``static`` = what is left (so the kinds add up to the value; a cross term
    is counted with the first variable removed). The identified model's terms add up by construction."""
    z = np.zeros(3)
    variants = (x, replace(x, omega_FRD=z), replace(x, omega_FRD=z, u_rad=z), replace(x, omega_FRD=z, u_rad=z,
                                                                                        beta_rad=0.0))
    vals = []
    for v in variants:
        r = tc.evaluate(v, throttle)
        vals.append(tc.term_values(funcs, r.F_B["aero"]))
    tc.evaluate(x, throttle)
    ifd = ifd_terms(ac, x.alpha_rad, x.beta_rad, x.omega_FRD, x.u_rad, qbar_Pa, x.V_mps)
    out = []
    for axis in AXES:
        names = list(funcs[axis]) + (["(aerodynamic force moved from AERORP to the CG)"] if axis in AXES[3:] else [])
        terms = []
        for j, name in enumerate(names):
            full, no_rate, no_ctl, no_beta = (v[axis][j] for v in vals)
            terms.append(AeroTerm(name, full, {"static": no_beta, "sideslip": no_ctl - no_beta,
                                               "control": no_rate - no_ctl, "rate": full - no_rate}))
        js = {k: float(sum(t.by_kind[k] for t in terms)) for k in KINDS}
        out.append(AxisSplit(axis=axis, unit="N m" if axis in AXES[3:] else "N", jsbsim=js, ifd=ifd[axis],
                             terms=tuple(terms)))
    return tuple(out)


def identification_anchor_m(spec: str, circle: Circle) -> float:
    """The anchor height [m] that puts ``circle`` at the altitude ``spec`` (``jsbsim:NAME[@V,H]``) was identified at:
    that altitude minus the circle's height above its anchor, not below the ground (0)."""
    return max(parse_spec(spec)[1].altitude_m - float(circle.geometry().z0), 0.0)


def real_aircraft_check(spec: str, ac: Aircraft, circle: Circle, *, points: int = 36,
                        planet: SpherePlanet | None = None, anchor_height_m: float = 0.0) -> RealTetherCheck:
    """The IFD's circle of ``ac`` (the model identified from ``spec`` = ``jsbsim:NAME[@V,H]``) flown on a tethered
    copy of the real aircraft: JSBSim's residuals along the circle, split by source, axis and term kind."""
    name, cond = parse_spec(spec)
    planet = planet or SpherePlanet()
    with private_temp_folder("tether") as tmp, Bridge(ac, planet=planet, anchor_height_m=anchor_height_m) as br:
        tc = _Tethered(name, cond, planet, tmp)
        try:
            funcs = axis_functions(tc.xml_text)
            cs = prepare(br, ac, circle)
            F = cs.F_ext
            rows, split, axes, throttle, throttle_note = [], None, None, None, ""
            for psi in phases(points):
                st = cs.state_at(psi)
                ex, g_W = exact_ifd_state(br, ac, st, cs.omega_W)
                rho, _ = br.environment(st["p_W"])
                R, w, u, T = ex.R_W_B[0], ex.omega_B[0], ex.u[0], float(ex.T[0])
                x = inputs_at(br, st["p_W"], st["v_W"], R, w, u, F, -st["e_r_W"])
                if throttle is None:  # the same flight condition at every phase: solved once
                    try:
                        throttle = tc.solve_throttle(x, T)
                    except BeyondFullThrottle as exc:  # flown at the stop: the split shows the shortfall, and
                        throttle = 1.0  # the exact state below says whether the real aircraft flies the circle
                        throttle_note = (f"the closed form's thrust {exc.T_N:.5g} N is beyond full throttle's "
                                         f"{exc.T_max_N:.5g} N: flown at full throttle")
                r = tc.evaluate(x, throttle)
                ex_state = {"R_W_B": R, "omega_B": w, "v_B": R.T @ st["v_W"], "g_W": g_W, "T": T,
                            "f_ext_W": -F * st["e_r_W"]}
                s = _source_split(ac, r, ex_state)
                rows.append(RealPhase(math.degrees(psi), s.total_force_N, s.total_moment_Nm, r.alphadot_radps,
                                      float(r.F_B["prop"][0])))
                if split is None:
                    split = s
                    axes = _axis_split(tc, funcs, ac, x, throttle, 0.5 * rho * x.V_mps ** 2)
            sol = cs.solution
            geo = cs.geometry
            exact = exact_tether(name, cond, speed_mps=float(circle.v0), altitude_m=anchor_height_m + float(geo.z0),
                                 radius_m=float(geo.r), tether_m=float(geo.L), tension_N=float(F),
                                 clockwise=bool(circle.clockwise))
            return RealTetherCheck(
                aircraft=tc.fa.name, spec=spec, condition=cond, throttle=float(throttle), ifd_thrust_N=scalar(sol.T),
                throttle_note=throttle_note,
                tension_N=F, alpha_deg=math.degrees(scalar(sol.alpha)), bank_deg=math.degrees(scalar(sol.mu)),
                planet_radius_m=planet.radius_m, anchor_height_m=anchor_height_m,
                force_scale_N=ac.mass_kg * cs.g, moment_scale_Nm=scalar(sol.q) * ac.S_m2 * ac.b_m,
                phases=tuple(rows), split=split, axes=axes, exact=exact)
        finally:
            tc.close()
