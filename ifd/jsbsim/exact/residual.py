"""The exact trim's residual: JSBSim's own six accelerations at a candidate state minus what the motion requires.

Unknowns (:data:`VARIABLES`): alpha, beta, the wind-axis bank mu (:mod:`ifd.jsbsim.exact.attitude`), one
throttle command for every engine, and the pilot's elevator, aileron and rudder commands (``fcs/*-cmd-norm``,
through the aircraft's own FCS; the trim commands stay 0). The requirement's constraint fixes one of beta and mu,
so six unknowns meet six equations (:func:`free_names`). An aircraft without engines glides: its flight-path
angle replaces the throttle.

One evaluation (four model passes):

1. the state: attitude from the flow angles about the required air velocity, the body velocity over the ground,
   the body rates ``R^T omega`` (Earth-relative, as JSBSim's ``ic/p-rad_sec``), wind, altitude, at lat = lon = 0;
2. ``run_ic()`` (two passes at zero time step: the FCS and the models run at the state, control actuators
   bypassed as in FGTrim: the trim status is on);
3. the engines at steady state at that inflow (:class:`ifd.jsbsim.exact.engines.SteadyEngines`: JSBSim's
   ``GetSteadyState`` repeated to stationarity, constant-speed governors at their fixed point);
4. two more passes at zero time step (``run()`` with dt = 0) so that the accelerations see the settled engines.

JSBSim evaluates alpha-dot (and some aircraft ``aero/cl-squared``) from the previous pass's accelerations, so an
evaluation remembers its predecessor: after one pass by 5e-5 to 1e-3 of the change of residual between the two
(c172x, f16, J3Cub, a jump of 1e-3 in alpha), after two by 1e-6 to 2e-5, which is why a solver step runs two; at
the solution every pass has the required accelerations and the memory is exact. :meth:`ExactModel.evaluate` with
``settle=True`` repeats the passes until the accelerations are stationary (the certified residual).

Scaling (the six residuals returned, JSBSim's body axes FRD):
``r[0:3] = (u,v,w-dot_JSBSim + f_ext/m - required) / g0`` with g0 = 9.80665 m/s^2, and
``r[3:6] = (p,q,r-dot_JSBSim + J^-1 (r_ext x f_ext) - required) I_axis / (qbar S b)`` with I_axis the diagonal of
JSBSim's inertia (Ixx, Iyy, Izz) and b the span for all three axes: an angular residual of 1 is the angular
acceleration a moment coefficient of 1 (on the span) would give. The required values are
``v_dot_B = R^T a - omega_B x v_B`` and ``omega_dot_B = R^T omega_dot`` (body-frame derivatives of the Earth-relative
velocity and rates, which JSBSim's ``accelerations/{u,v,w}dot-ft_sec2`` and ``{p,q,r}dot-rad_sec2`` are).
The external force is added to JSBSim's totals here, as its ``<external_reactions>`` would sum it.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace

import numpy as np

from ifd.jsbsim.bridge.units import FT_M, LBF_N
from ifd.jsbsim.stock.probe import Condition
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft
from ifd.numerics.frames import D, cross3
from ifd.numerics.stationary import stationary
from .attitude import attitude_on_path, mu_for_roll, path_angles
from .engines import SteadyEngines
from .fcs_march import FcsMarch
from .requirement import Requirement

#: Standard gravity [m/s^2], the scale of the translational residuals.
G0 = 9.80665
#: Every unknown, in the order of a full vector.
VARIABLES = ("alpha", "beta", "mu", "throttle", "elevator", "aileron", "rudder")
#: The limits of the commands (normalised, as FGTrim's axes: throttle 0..1, surfaces -1..1).
LIMITS = {"throttle": (0.0, 1.0), "elevator": (-1.0, 1.0), "aileron": (-1.0, 1.0), "rudder": (-1.0, 1.0)}
_ACCEL = tuple(f"accelerations/{c}dot-ft_sec2" for c in "uvw") + tuple(f"accelerations/{c}dot-rad_sec2" for c in "pqr")
_READ = _ACCEL + ("aero/qbar-psf", "inertia/mass-slugs", "aero/alpha-rad", "aero/beta-rad",
                  "attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad")
_CMD = ("fcs/elevator-cmd-norm", "fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm")
_SETTLE_RTOL = 1e-13
#: Passes at most to let the flow settle after the wind is written into the atmosphere.
_MAX_WIND_PASSES = 8
_MAX_SETTLE = 8
#: The diagonal of :data:`ifd.numerics.frames.D` (a diagonal matrix: FLU -> FRD, NWU -> NED).
_D_DIAG = np.diag(D).copy()
#: The FCS's control positions among its properties (what moves the forces), for :meth:`ExactModel.moving_states`.
_POSITION = re.compile(r"-pos-(norm|rad|deg)(\[\d+\])?$")
#: lbf/ft^2 -> Pa, slug -> kg.
_PSF_PA = LBF_N / FT_M ** 2
_SLUG_KG = LBF_N / FT_M


def free_names(constraint: str, glider: bool = False) -> tuple[str, ...]:
    """The six unknowns the solver moves: beta held -> (alpha, mu, ...), Euler roll held -> (alpha, beta, ...);
    an aircraft without engines has no throttle: the flight-path angle ``gamma`` takes its place (a steady glide,
    :meth:`Requirement.at_climb`)."""
    held = "beta" if constraint == "beta" else "mu"
    names = tuple(v for v in VARIABLES if v != held)
    return tuple("gamma" if (glider and v == "throttle") else v for v in names)


@dataclass(frozen=True)
class ReadLayout:
    """Where the pieces of one pass's read (:attr:`ExactModel._read`) are: :data:`_READ`, then every engine's
    thrust [lbf], then the surfaces' positions [rad], carried to (aileron, elevator, rudder) by ``surface_index``."""

    n_engines: int
    surface_index: np.ndarray  # (3, surfaces present)


@dataclass(frozen=True)
class Evaluation:
    """One evaluation of the residual: the full unknowns, the six residuals and JSBSim's pass read back (the rest
    derived from it when asked: a solver step needs only the residual)."""

    values: dict  # VARIABLES -> value (rad, normalised commands)
    residual: np.ndarray  # (6,) scaled, FRD: udot, vdot, wdot, pdot, qdot, rdot
    scale: np.ndarray  # (6,) what each raw residual was divided by
    reading: np.ndarray  # the pass read back (:class:`ReadLayout`), JSBSim's units
    layout: ReadLayout
    engines: dict  # RPM, blade angles, the governors' set-points (a settled evaluation's; else empty)
    drift: float = 0.0  # a settled evaluation's last pass against the one before (scaled): 0 when stationary

    @property
    def max_abs(self) -> float:
        return float(np.abs(self.residual).max())

    @property
    def v_dot_FRD(self) -> np.ndarray:
        """JSBSim's (u, v, w)-dot [m/s^2]."""
        return self.reading[0:3] * FT_M

    @property
    def omega_dot_FRD(self) -> np.ndarray:
        """JSBSim's (p, q, r)-dot [rad/s^2]."""
        return self.reading[3:6].copy()

    @property
    def qbar_Pa(self) -> float:
        return float(self.reading[6]) * _PSF_PA

    @property
    def alpha_jsbsim_rad(self) -> float:
        """``aero/alpha-rad`` as JSBSim computed it (and :attr:`beta_jsbsim_rad`)."""
        return float(self.reading[8])

    @property
    def beta_jsbsim_rad(self) -> float:
        return float(self.reading[9])

    @property
    def euler_rad(self) -> tuple:
        """JSBSim's (phi, theta, psi)."""
        return float(self.reading[10]), float(self.reading[11]), float(self.reading[12])

    @property
    def thrust_N(self) -> np.ndarray:
        """Per engine."""
        n = len(_READ)
        return self.reading[n:n + self.layout.n_engines] * LBF_N

    @property
    def surfaces_rad(self) -> np.ndarray:
        """(aileron, elevator, rudder) positions the FCS set."""
        surf = self.reading[len(_READ) + self.layout.n_engines:]
        return self.layout.surface_index @ surf if surf.size else np.zeros(3)


class ExactModel:
    """One unmodified JSBSim aircraft prepared for exact trims: configured (flaps, gear, trim status on), engines
    started, surfaces chosen, governors probed (:class:`SteadyEngines`). It owns ``fa`` from here on."""

    def __init__(self, fa: ForeignAircraft, cond: Condition):
        self.fa, self.cond = fa, cond
        fa.configure()
        fa.set_state(vt_mps=cond.speed_mps, altitude_m=cond.altitude_m, alpha_rad=0.05)
        fa.run_ic()
        fa.start_engines(cond.mixture)
        fa.set_throttle(0.7)
        fa.choose_surfaces()
        fa.set_controls()
        fa.set_state(vt_mps=cond.speed_mps, altitude_m=cond.altitude_m, alpha_rad=0.05)
        fa.run_ic()
        self.engines = SteadyEngines(fa)
        self.engines.probe_governors()
        self.engines.settle()
        self.mass = fa.mass_properties()
        self.J_FRD = self.mass.I_FRD_kgm2
        self.J_inv = np.linalg.inv(self.J_FRD)
        self.passes = 0  # model passes of evaluate() (run_ic: 2, run: 1)
        self.evaluations = 0
        self._dt = fa.fdm.get_delta_t()
        self._thrust = tuple(f"propulsion/engine[{i}]/thrust-lbs" for i in range(fa.n_engines))
        self._Sb_over_I = self.mass.S_m2 * self.mass.b_m / np.diag(self.J_FRD)
        self._Sb_over_I_t = tuple(self._Sb_over_I.tolist())
        self._names = {}  # constraint -> free_names (the model's glider flag is fixed): asked at every evaluation
        names = (["ic/lat-gc-rad", "ic/long-gc-rad", "ic/h-sl-ft", "ic/vw-north-fps", "ic/vw-east-fps",
                  "ic/vw-down-fps", "ic/phi-rad", "ic/theta-rad", "ic/psi-true-rad", "ic/u-fps", "ic/v-fps",
                  "ic/w-fps", "ic/p-rad_sec", "ic/q-rad_sec", "ic/r-rad_sec", *_CMD]
                 + [f"fcs/throttle-cmd-norm[{i}]" for i in range(fa.n_engines)])
        pm = fa.fdm.get_property_manager()
        missing = [n for n in names if not pm.hasNode(n)]
        if missing:
            raise ValueError(f"JSBSim aircraft {fa.name!r} has no property {missing[0]!r}")
        self._ic_nodes = [pm.get_node(n) for n in names]
        self._cmd_nodes = self._ic_nodes[15:]  # elevator, aileron, rudder, then every engine's throttle
        self._body = None  # the body rows of the last state written
        # the surfaces the aircraft has, and where each goes in (aileron, elevator, rudder)
        self._surfaces = tuple(p for p in fa.surface_props if p)
        self._read = _READ + self._thrust + self._surfaces  # one read a pass: accelerations, flow, engines, surfaces
        self._surface_index = np.zeros((3, len(self._surfaces)))
        for j, p in enumerate(self._surfaces):
            self._surface_index[fa.surface_props.index(p), j] = 1.0
        self._layout = ReadLayout(fa.n_engines, self._surface_index)
        self._ned_req = None
        self._ned_rows = None
        self._path = (0.0, 0.0)  # the air path's (chi, gamma_a) of the last requirement
        self._wind_fps = None  # the last requirement's wind [ft/s] NED, None in calm air
        self._r_ext_FRD = None
        self._engine_key = self._settled_key = self._steady_key = None
        self.attitude_free_engines = self._engines_ignore_attitude(cond)
        self._wind_nodes = [pm.get_node(f"atmosphere/wind-{c}-fps") for c in ("north", "east", "down")]
        self._state_names = None  # the FCS's and engines' properties (moving_states), read from the catalog once
        self.fcs_march: FcsMarch | None = None  # set where the FCS's own state moves at zero time step

    def _engines_ignore_attitude(self, cond: Condition) -> bool:
        """Measured once: do the settled engines give the same thrust at two angles of attack (same airspeed,
        altitude, throttle)? True for turbines and rockets (their state depends on the flight condition and the
        throttle only), False for propellers and rotors (the inflow through the disc moves with the attitude). Then
        an evaluation whose attitude or rates alone changed keeps the engines' steady state."""
        fa = self.fa
        if not fa.n_engines:
            return True
        thrust = []
        for alpha in (0.15, 0.05):  # the second leaves the state as the constructor had it
            fa.set_state(vt_mps=cond.speed_mps, altitude_m=cond.altitude_m, alpha_rad=alpha)
            fa.run_ic()
            self.engines.settle()
            thrust.append(fa.values(self._thrust))
        return bool(np.allclose(thrust[0], thrust[1], rtol=1e-12, atol=0.0))

    def moving_states(self, req: Requirement, x, top: int = 3) -> list[tuple[str, float]]:
        """What moves between two certified evaluations at one point (the free unknowns ``x``) of what the forces
        see: the FCS's control positions (``fcs/...-pos-norm``, ``-pos-rad``, ``-pos-deg``) and the engines' thrust,
        largest relative change first, at most ``top`` (name, change; a change below 1e-9 of the value is JSBSim's
        rounding). Empty where nothing moves. For a reason, not for a solver step."""
        if self._state_names is None:
            catalog = self.fa.fdm.query_property_catalog("")
            self._state_names = tuple(n for n in (line.split(" (")[0] for line in catalog.splitlines())
                                      if (n.startswith("fcs/") and _POSITION.search(n))
                                      or (n.startswith("propulsion/engine") and n.endswith("/thrust-lbs")))
        self.evaluate(req, x, settle=True)
        before = self.fa.values(self._state_names)
        self.evaluate(req, x, settle=True)
        after = self.fa.values(self._state_names)
        change = after - before
        rel = np.abs(change) / (1.0 + np.abs(after))
        order = [i for i in np.argsort(-rel) if np.isfinite(rel[i]) and rel[i] > 1e-9]
        return [(self._state_names[i], float(change[i])) for i in order[:top]]

    def forget_engines(self) -> None:
        """The engines were moved outside :meth:`evaluate` (a flight in time): the next evaluation settles them."""
        self._settled_key = self._steady_key = None

    @property
    def name(self) -> str:
        return self.fa.name

    def gravity_mps2(self) -> float:
        """|gravitational acceleration| JSBSim applies at the last state (FGTrim's g of its turn rate)."""
        return self.fa.get("accelerations/gravity-ft_sec2") * FT_M

    @property
    def glider(self) -> bool:
        return self.fa.n_engines == 0

    def free_names(self, req: Requirement) -> tuple[str, ...]:
        key = req.constraint
        names = self._names.get(key)
        if names is None:
            names = self._names[key] = free_names(key, self.glider)
        return names

    def flown(self, req: Requirement, x) -> Requirement:
        """The requirement as flown at ``x``: a glider's at the flight-path angle it glides at."""
        return req.at_climb(float(x[self.free_names(req).index("gamma")])) if self.glider else req

    def full_values(self, req: Requirement, x) -> dict:
        """The seven unknowns of the six free ones (the held one from the constraint; a glider's throttle 0)."""
        names = self.free_names(req)
        vals = dict(zip(names, np.asarray(x, dtype=float).tolist()))
        vals.setdefault("throttle", 0.0)
        if req.constraint == "beta":
            vals["beta"] = req.value_rad
        else:
            vals["mu"] = mu_for_roll(D @ req.v_air_W, vals["alpha"], vals["beta"], req.value_rad)
        return {k: vals[k] for k in VARIABLES + (("gamma",) if self.glider else ())}

    def _ned(self, req: Requirement) -> np.ndarray:
        """The requirement's vectors in NED (rows: v, omega, f_ext, a, omega_dot, v_air, wind), kept for the last
        requirement (the solver evaluates one requirement many times)."""
        if self._ned_req is not req:
            self._ned_req = req
            self._r_ext_FRD = D @ req.r_ext_B if np.any(req.f_ext_W) else None  # no external force: no moment
            # D is diagonal: every row carried by one product with its diagonal
            self._ned_rows = np.array([req.v_W, req.omega_W, req.f_ext_W, req.a_W, req.omega_dot_W, req.v_air_W,
                                       req.wind_W], dtype=float) * _D_DIAG
            self._path = path_angles(self._ned_rows[5])
            self._wind_fps = self._ned_rows[6] / FT_M if self._ned_rows[6].any() else None
        return self._ned_rows

    def _write_state(self, req: Requirement, vals: dict) -> tuple[np.ndarray, np.ndarray]:
        """Write the IC and the commands; returns R_NED_FRD and the body rows (v, omega, f_ext, a, omega_dot)."""
        ned = self._ned(req)
        R = attitude_on_path(*self._path, vals["alpha"], vals["beta"], vals["mu"])
        body = ned[:5] @ R  # each row carried to FRD: R^T x
        k = 1.0 / FT_M
        (r00, _, _), (r10, _, _), (r20, r21, r22) = R.tolist()
        (u, v, w), (p, q, r) = (body[0] * k).tolist(), body[1].tolist()
        wind = (0.0, 0.0, 0.0) if self._wind_fps is None else self._wind_fps.tolist()
        thr = vals["throttle"]
        values = [0.0, 0.0, req.altitude_m * k, *wind,
                  math.atan2(r21, r22), -math.asin(max(-1.0, min(1.0, r20))), math.atan2(r10, r00),
                  u, v, w, p, q, r, vals["elevator"], vals["aileron"], vals["rudder"]] + [thr] * self.fa.n_engines
        for node, v in zip(self._ic_nodes, values):
            node.set_double_value(v)
        # what the engines' steady state depends on: the whole state, or (jets, rockets) the flight condition only
        self._engine_key = ((values[2], *values[3:6], math.hypot(u, v, w), thr) if self.attitude_free_engines
                            else tuple(values[:15]) + (thr,))
        self._body = body
        return R, body

    def _pass(self) -> np.ndarray:
        """One model pass at zero time step at the current state (the engines keep theirs)."""
        fdm = self.fa.fdm
        fdm.set_dt(0.0)
        try:
            fdm.run()
        finally:
            fdm.set_dt(self._dt)
        self.passes += 1
        return self.fa.values(self._read)

    def _stationary(self) -> np.ndarray:
        """Passes at zero time step until JSBSim's accelerations stop moving (its alpha-dot remembers the last)."""
        y = self._pass()
        for _ in range(_MAX_WIND_PASSES):
            prev, y = y, self._pass()
            if stationary(y, prev, 1e-13, 6):
                break
        return y

    def _passes(self) -> np.ndarray:
        """The initial condition run, the engines settled, one pass read. In wind: JSBSim 1.3.3 reads the IC's wind
        back as 0 once the body velocity is written, so ``run_ic`` would leave the air calm at the ground velocity
        (c172x, 45 m/s north in a 3 m/s tail wind: vt 45.0 m/s, not 42); the wind is written into the atmosphere
        after ``run_ic`` and the passes repeated until stationary, before and after the engines settle."""
        w_NED = self._wind_fps
        self.fa.run_ic()
        self.passes += 2
        if w_NED is not None:
            for node, x in zip(self._wind_nodes, w_NED.tolist()):
                node.set_double_value(x)
            self._stationary()  # the flow and the propeller's inflow with the wind
        # the engines depend on the state and the throttle, not on the surface commands: a differenced column of a
        # command finds them settled already (a certified evaluation settles them to stationarity regardless)
        key = self._engine_key
        if not (key == self._steady_key or (self.engines.fast and key == self._settled_key)):
            self.engines.settle()
            self._settled_key, self._steady_key = key, (None if self.engines.fast else key)
        return self._stationary() if w_NED is not None else self._pass()

    def evaluate_commands(self, req: Requirement, x) -> Evaluation:
        """The residual at ``x`` when it differs from the last evaluation's unknowns in the commands only (elevator,
        aileron, rudder, throttle): JSBSim holds the state already, so the commands are written and two passes are run
        (the engines settled once more when the throttle moved: a pass for the FCS to carry the throttle, the
        settling, two passes) instead of the initial condition's run. What a differenced Jacobian's command columns
        need (as :meth:`evaluate` without ``settle``); the caller guarantees the state is the last evaluation's."""
        if self.fcs_march is not None:  # a command moves what the FCS marches to: the full evaluation
            return self.evaluate(req, x)
        vals = self.full_values(req, x)
        thr = vals["throttle"]
        for node, v in zip(self._cmd_nodes, [vals["elevator"], vals["aileron"], vals["rudder"]]
                           + [thr] * self.fa.n_engines):
            node.set_double_value(v)
        self._engine_key = self._engine_key[:-1] + (thr,)
        if self.fa.n_engines and self._engine_key not in (self._settled_key, self._steady_key):
            self._pass()
            with self.engines.quick(True):
                self.engines.settle()
            self._settled_key, self._steady_key = self._engine_key, None
        self._pass()
        y = self._pass()  # the second: the column's memory of the centre 1e-2 -> 1e-4 of its size (c172x)
        self.evaluations += 1
        return self._evaluation(req, vals, self._body, y, False)

    def evaluate(self, req: Requirement, x, *, settle: bool = False) -> Evaluation:
        """The residual at the free unknowns ``x`` (:func:`free_names` order); ``settle``: the engines settled to
        stationarity and the passes repeated until JSBSim's accelerations are stationary (no memory of the previous
        evaluation left): the certified residual. Without it the engines get one ``GetSteadyState`` call
        (:meth:`SteadyEngines.quick`), enough for a solver step."""
        vals = self.full_values(req, x)
        req = self.flown(req, x)
        if not all(math.isfinite(v) for v in vals.values()):
            raise ValueError(f"no attitude with the Euler roll {math.degrees(req.value_rad):g} deg at "
                             f"alpha {math.degrees(vals['alpha']):.4g} deg, beta {math.degrees(vals['beta']):.4g} deg")
        R, body = self._write_state(req, vals)
        with self.engines.quick(not settle):
            y = self._passes()
            if self.fcs_march is not None:
                y = self.fcs_march.run(y)
                self.forget_engines()  # they followed the FCS's throttle, not the key's
        if not settle:  # one more pass: the memory of the previous evaluation ~1e-3 -> ~1e-6 of the change
            self.evaluations += 1
            return self._evaluation(req, vals, body, self._pass(), False)
        prev = y
        for _ in range(_MAX_SETTLE):  # the same state again: only JSBSim's memory moves
            prev = y
            y = self._pass()
            if stationary(y, prev, _SETTLE_RTOL, 6):
                prev = y
                break
        self.evaluations += 1
        ev = self._evaluation(req, vals, body, y, True)
        if prev is y:
            return ev
        dy = np.abs(y[:6] - prev[:6])
        drift = max(float(dy[:3].max()) * FT_M / G0, float((dy[3:] / ev.scale[3:]).max()))
        return replace(ev, drift=drift)

    def _evaluation(self, req: Requirement, vals: dict, body: np.ndarray, y: np.ndarray, full: bool) -> Evaluation:
        """The residual of the pass ``y`` (:attr:`_read`) at the state whose body rows are ``body`` (in floats: six
        numbers, where numpy's per-call cost would be most of the time)."""
        u_dot, v_dot, w_dot, p_dot, q_dot, r_dot, qbar_psf, mass_slug = y[:8].tolist()
        (vx, vy, vz), (wx, wy, wz), (fx, fy, fz), (ax, ay, az), (pa, qa, ra) = body.tolist()
        inv_m = 1.0 / (mass_slug * _SLUG_KG)
        qbar = qbar_psf * _PSF_PA
        sp, sq, sr = self._Sb_over_I_t
        # v-dot required: a - omega x v (body-frame derivative of the Earth-relative velocity)
        raw = [(u_dot * FT_M + fx * inv_m - ax + (wy * vz - wz * vy)) / G0,
               (v_dot * FT_M + fy * inv_m - ay + (wz * vx - wx * vz)) / G0,
               (w_dot * FT_M + fz * inv_m - az + (wx * vy - wy * vx)) / G0,
               p_dot - pa, q_dot - qa, r_dot - ra]
        if self._r_ext_FRD is not None:
            raw[3:] = (np.array(raw[3:]) + self.J_inv @ np.array(cross3(self._r_ext_FRD, (fx, fy, fz)))).tolist()
        scale = np.array([G0, G0, G0, qbar * sp, qbar * sq, qbar * sr])
        residual = np.array(raw)
        residual[3:] /= scale[3:]
        return Evaluation(values=vals, residual=residual, scale=scale, reading=y, layout=self._layout,
                          engines=self.engines.state() if full else {})
