"""The report's sections, each produced from a dict of results computed by another layer.

A producer is ``produce_<id>(ctx) -> Section``. When the module that computes its results is not in the
checkout yet (or lacks the agreed function), the section says "not available: <why>" and its checks are
counted as not run -- nothing is ever filled in by hand. A producer that raises is shown as an error and its
checks fail. Shared inputs (the aircraft, the IFD sweep, the JSBSim checks) are computed once by ``Context``.
"""
from __future__ import annotations

import contextlib
import importlib
import importlib.util
import inspect
import math
import time
import traceback
from pathlib import Path

import numpy as np

from .case import Case
from .fig_existence import ft_figure_files
from .model import FAIL, INFO, NOT_RUN, PASS, Check, Figure, Section, Table

REPO = Path(__file__).resolve().parents[2]


class Unavailable(Exception):
    """A producer's input module or function is not there (yet)."""


def need(modname: str, *attrs: str):
    """Import ``modname`` and check it has ``attrs``; raise :class:`Unavailable` naming what is missing."""
    try:
        mod = importlib.import_module(modname)
    except ModuleNotFoundError as exc:
        if exc.name and (modname == exc.name or modname.startswith(exc.name + ".")):
            raise Unavailable(f"module {modname} is not in this checkout yet") from None
        raise
    for a in attrs:
        if not hasattr(mod, a):
            raise Unavailable(f"{modname}.{a} does not exist yet")
    return mod


def need_script(name: str, *attrs: str):
    """Load ``scripts/<name>.py`` of the repository as a module."""
    path = REPO / "scripts" / f"{name}.py"
    if not path.is_file():
        raise Unavailable(f"scripts/{name}.py is not in this checkout yet")
    spec = importlib.util.spec_from_file_location(f"_ifd_script_{name}", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    for a in attrs:
        if not hasattr(mod, a):
            raise Unavailable(f"scripts/{name}.py has no {a}() yet")
    return mod


def call_with_accepted(fn, **kwargs):
    """Call ``fn`` with the keyword arguments its signature accepts (the producers' options differ)."""
    try:
        params = inspect.signature(fn).parameters
    except (TypeError, ValueError):  # pragma: no cover
        return fn(**kwargs)
    if any(p.kind is p.VAR_KEYWORD for p in params.values()):
        return fn(**kwargs)
    return fn(**{k: v for k, v in kwargs.items() if k in params})


class Context:
    """Shared state of one report run: the case, the output folder, cached results, timings, progress."""

    def __init__(self, case: Case, out: Path, progress=None):
        self.case = case
        self.out = out
        self.progress = progress if progress is not None else (lambda msg: None)
        self.timings: dict[str, float] = {}
        self._cache: dict[str, tuple[bool, object]] = {}
        self._stack: list[float] = []

    @contextlib.contextmanager
    def step(self, name: str):
        """Time a step; ``timings`` records exclusive times (a nested step's time is not counted twice)."""
        self.progress(f"{name} ...")
        t0 = time.perf_counter()
        self._stack.append(0.0)
        try:
            yield
        finally:
            dt = time.perf_counter() - t0
            nested = self._stack.pop()
            if self._stack:
                self._stack[-1] += dt
            self.timings[name] = self.timings.get(name, 0.0) + dt - nested
            if dt >= 1.0:
                self.progress(f"{name}: {dt:.1f} s")

    def cached(self, key: str, fn):
        if key not in self._cache:
            try:
                with self.step(key):
                    self._cache[key] = (True, fn())
            except Exception as exc:  # noqa: BLE001 - recorded, re-raised to each user
                self._cache[key] = (False, exc)
        ok, val = self._cache[key]
        if not ok:
            raise val
        return val

    # ----- shared inputs -------------------------------------------------------------------------
    @property
    def aircraft(self):
        from ..aircraft import load_aircraft

        return self.cached("load aircraft", lambda: load_aircraft(self.case.aircraft))

    @property
    def sweep(self) -> dict:
        return self.cached("IFD sweep (ifd.parallel)", self._sweep)

    @property
    def jsbsim(self) -> dict:
        return self.cached("JSBSim checks (ifd.jsbsim)", self._jsbsim)

    def _solve(self, par, F):
        c = self.case
        return par.solve_parallel(self.aircraft, c.tether_length_m, c.speed_ms, F, clockwise=c.clockwise,
                                  rho=c.rho_kgm3, g=c.g_ms2, **c.geometry_kwargs())

    def _sweep(self) -> dict:
        par = need("ifd.parallel", "solve_parallel")
        c = self.case
        tensions = list(c.tensions_N)
        first = self._solve(par, tensions[0]).to_summary()
        zb = first.get("zero_bank_tension_N")
        highlight = None
        if c.include_zero_bank and zb is not None and math.isfinite(zb):
            close = [t for t in tensions if abs(t - zb) <= 1e-9 * max(1.0, abs(zb))]
            if close:
                highlight = close[0]
            else:
                tensions = sorted(tensions + [float(zb)])
                highlight = float(zb)
        sols = [self._solve(par, F) for F in tensions]
        return {"tensions_N": tensions, "zero_bank_tension_N": zb, "highlight_N": highlight,
                "solutions": sols, "dicts": [s.to_summary() for s in sols],
                "eta0": self._solve(par, 0.0)}

    def _jsbsim(self) -> dict:
        """The JSBSim suite (:func:`ifd.jsbsim.suite.run_suite`) for the highlighted circle, with the residuals over
        the whole sweep, every branch, the rotating Earth and the frame experiments of :mod:`ifd.conventions`; a part
        that raised is None and ``errors[part]`` says why (the sections that need it say so)."""
        suite_mod = need("ifd.jsbsim.suite", "run_suite")
        from ..jsbsim.circle import Circle
        from .. import conventions as conv

        c = self.case
        sw = self.sweep
        F = sw["highlight_N"] if sw["highlight_N"] is not None else c.tensions_N[-1]
        circle = Circle(L=c.tether_length_m, v0=c.speed_ms, F_ext=F, clockwise=c.clockwise, **c.geometry_kwargs())
        suite = suite_mod.run_suite(self.aircraft, circle, points=c.checks["jsbsim_points"],
                                    revolutions=c.checks["flight_revolutions"],
                                    turn_speeds=None if c.checks["turn_trim"] else (),
                                    sweep_tensions_N=sw["tensions_N"], branches=True,
                                    earth_residuals=c.checks.get("jsbsim_earth", True),
                                    frame_checks=conv.jsbsim_frame_checks, progress=self.progress)
        return suite.to_summary()


# ----- helpers ---------------------------------------------------------------------------------------

def _deg(x):
    return float(np.degrees(x))


def _f(d: dict, *keys, default=float("nan")):
    for k in keys:
        if k in d and d[k] is not None:
            return d[k]
    return default


def _planet_text(pl) -> str:
    if isinstance(pl, dict):
        return (f"non-rotating sphere, radius {_short(pl.get('radius_m'))} m, g0 {_short(pl.get('g0'))} m/s^2, "
                f"J2 = {_short(pl.get('J2'))}")
    return str(pl)


def _short(v) -> str:
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(_short(x) for x in v) + ")"
    return str(v)


def _defl(d: dict) -> np.ndarray:
    """(delta_a, delta_e, delta_r) rad from a solution dict (``deflections_rad`` as a dict or a list)."""
    u = d.get("deflections_rad")
    if isinstance(u, dict):
        u = [u.get("aileron"), u.get("elevator"), u.get("rudder")]
    if u is None:
        u = [np.nan] * 3
    return np.array([np.nan if x is None else x for x in u], dtype=float)


def produce(ctx: Context, sid: str, title: str, fn, declared: list[tuple[str, str]]) -> Section:
    """Run one producer; turn a missing input into "not available" and an exception into an error."""
    t0 = time.perf_counter()
    try:
        with ctx.step(f"section {sid}"):
            sec = fn(ctx)
    except Unavailable as exc:
        sec = Section(sid, title, "not_available", str(exc))
        sec.checks = [Check.not_run(i, t, f"not available: {exc}") for i, t in declared]
    except Exception as exc:  # noqa: BLE001 - a producer bug is shown, and fails its checks
        tb = traceback.extract_tb(exc.__traceback__)
        where = f" at {Path(tb[-1].filename).name}:{tb[-1].lineno}" if tb else ""
        msg = f"{type(exc).__name__}: {exc}{where}"
        sec = Section(sid, title, "error", msg)
        sec.checks = [Check(i, t, FAIL, detail=f"producer failed: {msg}") for i, t in declared]
    sec.id, sec.title = sid, title
    sec.seconds = time.perf_counter() - t0
    return sec


# ----- inputs ----------------------------------------------------------------------------------------

def inputs(ctx: Context) -> Section:
    c = ctx.case
    ac = ctx.aircraft
    sec = Section("inputs", "Inputs")
    geo_key, geo_val = next(iter(c.geometry.items()))
    rows = [
        ["case", c.name, ""], ["case source", c.source, ""], ["aircraft", ac.name, str(ac.path or "")],
        ["tether length L", c.tether_length_m, "m"], [f"circle ({geo_key})", geo_val, ""],
        ["direction", "clockwise" if c.clockwise else "counter-clockwise seen from above (seed)", ""],
        ["speed v0", c.speed_ms, "m/s"], ["air density rho", c.rho_kgm3, "kg/m^3"], ["gravity g", c.g_ms2, "m/s^2"],
        ["tension sweep", ", ".join(f"{t:g}" for t in c.tensions_N), "N"],
        ["zero-bank tension added", c.include_zero_bank, ""],
    ]
    sec.tables.append(Table("inputs_case", "Case", ["quantity", "value", "unit"], rows))
    pol = ac.polar
    arows = [["mass", ac.mass_kg, "kg"], ["wing area S", ac.S_m2, "m^2"], ["span b", ac.b_m, "m"],
             ["chord c", ac.c_m, "m"], ["T_max", ac.T_max_N, "N"]]
    for k in ("CL_alpha", "CD0", "k_alpha", "CL0"):
        if hasattr(pol, k):
            arows.append([f"polar {k}", float(getattr(pol, k)), ""])
    lo, hi = pol.alpha_valid
    arows.append(["polar validity alpha", f"[{_deg(lo):g}, {_deg(hi):g}]", "deg"])
    I = ac.I_B
    for (i, j), n in {(0, 0): "Ixx", (1, 1): "Iyy", (2, 2): "Izz", (0, 1): "I_B[0,1] (FLU)",
                      (0, 2): "I_B[0,2] (FLU)", (1, 2): "I_B[1,2] (FLU)"}.items():
        if i == j or I[i, j]:
            arows.append([n, float(I[i, j]), "kg m^2"])
    arows.append(["deflection limits (a, e, r)", ", ".join(f"{_deg(x):g}" for x in ac.deflection_max_rad), "deg"])
    sec.tables.append(Table("inputs_aircraft", "Aircraft (from the parameter file)", ["quantity", "value", "unit"], arows))
    drows = [[k, float(v)] for k, v in vars(ac.derivatives).items() if v]
    sec.tables.append(Table("inputs_derivatives", "Stability and control derivatives (FRD, per rad)",
                            ["derivative", "value"], drows,
                            note="Rates nondimensionalised as p b/2V, q c/2V, r b/2V; zero entries left out."))
    sec.layout = "row"
    sec.results = {"case": c.data, "aircraft": {"name": ac.name, "mass_kg": ac.mass_kg, "S_m2": ac.S_m2,
                                                "b_m": ac.b_m, "c_m": ac.c_m, "I_B": I.tolist(),
                                                "T_max_N": ac.T_max_N}}
    return sec


# ----- IFD solution ---------------------------------------------------------------------------------

IFD_CHECKS = [("zero_bank_mu", "bank mu = 0 at the eq. 43 zero-bank tension"),
              ("inverse_forward", "IFD solution fed through the forward dynamics (eqs. 1-3): residual / (m g)"),
              ("inverse_forward_rot", "IFD solution fed through the forward dynamics: angular-acceleration residual")]


def _forward_residual(ctx: Context, sol, d: dict, n_phase: int = 8):
    """Largest translational (/ m g) and rotational (|I omega_dot| / q S b) residual over ``n_phase`` phases."""
    dyn = need("ifd.dynamics", "state_derivative")
    ac, c = ctx.aircraft, ctx.case
    T = getattr(sol, "T", None)
    T = d.get("thrust_N") if T is None else T
    u = getattr(sol, "u", None)
    u = _defl(d) if u is None else u
    worst_f = worst_m = 0.0
    q = 0.5 * c.rho_kgm3 * c.speed_ms**2
    for psi in np.linspace(0.0, 2 * np.pi, n_phase, endpoint=False):
        st = sol.state_at(psi)
        der = dyn.state_derivative(ac, st["p_W"], st["v_W"], st["R_W_B"], st["omega_B"], T, u, c.rho_kgm3, c.g_ms2,
                                   f_ext_W=st.get("f_ext_W"))
        rf = np.linalg.norm(ac.mass_kg * (np.asarray(der.v_dot_W) - np.asarray(st["a_W"]))) / (ac.mass_kg * c.g_ms2)
        rm = np.linalg.norm(ac.I_B @ np.asarray(der.omega_dot_B)) / (q * ac.S_m2 * ac.b_m)
        worst_f, worst_m = max(worst_f, float(rf)), max(worst_m, float(rm))
    return worst_f, worst_m


def ifd_solution(ctx: Context) -> Section:
    c, tol = ctx.case, ctx.case.tolerances
    sw = ctx.sweep
    sec = Section("ifd", "IFD solution along the tension sweep")
    hl = sw["highlight_N"]
    ds = sw["dicts"]
    cols = ["F_ext_N", "eta", "regime", "mu_deg", "phi_deg", "theta_deg", "psi_deg", "alpha_deg", "alpha_cardano_deg",
            "thrust_N", "thrust_cardano_N", "drag_N", "C_L", "omega_B_x", "omega_B_y", "omega_B_z", "C_l", "C_m", "C_n",
            "delta_a_deg", "delta_e_deg", "delta_r_deg", "saturated", "feasible", "reasons"]
    rows, hi_rows = [], []
    for i, (F, d) in enumerate(zip(sw["tensions_N"], ds)):
        e = d.get("euler_frd_deg", {})
        om = d.get("omega_B_flu", [np.nan] * 3)
        u = np.degrees(_defl(d))
        rows.append([F, d.get("eta"), d.get("regime"), d.get("bank_deg"), e.get("phi"), e.get("theta"), e.get("psi"),
                     d.get("alpha_deg"), d.get("alpha_cardano_deg"), d.get("thrust_N"), d.get("thrust_cardano_N"),
                     d.get("drag_N"), d.get("C_L"), *om, d.get("C_l"), d.get("C_m"), d.get("C_n"), *u.tolist(),
                     ", ".join(n for n, f in zip(("aileron", "elevator", "rudder"), d.get("deflections_saturated") or [])
                               if f) or "none", d.get("feasible"),
                     "; ".join(d.get("reason_text") or d.get("reasons") or [])])
        if hl is not None and F == hl:
            hi_rows.append(i)
    d0 = ds[0]
    sec.paragraphs.append(
        f"Circle: L = {c.tether_length_m:g} m, r = {_f(d0, 'radius_m'):.6g} m, colatitude "
        f"{_f(d0, 'colatitude_deg'):.6g} deg, v0 = {c.speed_ms:g} m/s, kappa = v0^2/(g L) = {_f(d0, 'kappa'):.6g}. "
        f"Zero-bank tension (eq. 43): {sw['zero_bank_tension_N']:.6g} N"
        + (" (highlighted row)." if hl is not None else ".")
        + " Euler angles are JSBSim's 3-2-1 angles of R_NED_FRD at phase 0; mu is the seed's wind-axis bank "
          "(positive inward); rates and C_l, C_m, C_n are FLU; the Cardano columns are eqs. 38-39 beside the "
          "exact all-branch solution of eq. 37.")
    sec.tables.append(Table("ifd_attitude", "Attitude and trim per tension (phase 0)", cols, rows, highlight=hi_rows,
                            display=["F_ext_N", "eta", "regime", "mu_deg", "phi_deg", "theta_deg", "psi_deg",
                                     "alpha_deg", "alpha_cardano_deg", "thrust_N", "thrust_cardano_N", "drag_N",
                                     "C_L", "feasible"]))
    sec.tables.append(Table("ifd_moments", "Body rates, required moment coefficients (eq. 26) and deflections (eq. 28)",
                            cols, rows, highlight=hi_rows,
                            display=["F_ext_N", "omega_B_x", "omega_B_y", "omega_B_z", "C_l", "C_m", "C_n",
                                     "delta_a_deg", "delta_e_deg", "delta_r_deg", "saturated"],
                            note="omega_B in rad/s and C_l, C_m, C_n in FLU body axes; the FRD values are in the "
                                 "next section."))
    if hl is not None or ds:
        i_h = sw["tensions_N"].index(hl) if hl is not None else len(ds) - 1
        dh = ds[i_h]
        R = dh.get("R_W_B") or [[np.nan] * 3] * 3
        sf = dh.get("specific_force_B") or [np.nan] * 3
        hrows = [["R_W_B row 1 (x_W = R_W_B x_B)", _short(R[0]), ""], ["R_W_B row 2", _short(R[1]), ""],
                 ["R_W_B row 3", _short(R[2]), ""],
                 ["omega_B (FLU)", _short(dh.get("omega_B_flu")), "rad/s"],
                 ["omega_cir (about e3)", dh.get("omega_cir_radps"), "rad/s"],
                 ["A_h, A_z (eq. 33)", f"{_short(dh.get('A_h_N'))}, {_short(dh.get('A_z_N'))}", "N"],
                 ["f_par, f_perp (eq. 15, 35)", f"{_short(dh.get('f_par_N'))}, {_short(dh.get('f_perp_N'))}", "N"],
                 ["lift, drag", f"{_short(dh.get('lift_N'))}, {_short(dh.get('drag_N'))}", "N"],
                 ["q", dh.get("q_Pa"), "Pa"],
                 ["specific force (App. B, FLU)", _short(sf), "m/s^2"],
                 ["lateral specific force / ball angle", f"{_short(dh.get('lateral_specific_force_mps2'))} m/s^2, "
                  f"{_short(dh.get('ball_deg'))} deg", ""],
                 ["pick rule of the trim solver", dh.get("pick_rule"), ""]]
        sec.tables.append(Table("ifd_highlight", f"The circle at F_ext = {sw['tensions_N'][i_h]:.6g} N, phase 0",
                                ["quantity", "value", "unit"], hrows,
                                note="The accelerometer's lateral reading (App. B) is not zero although beta = 0."))
    brows = []
    for F, d in zip(sw["tensions_N"], ds):
        for k, b in enumerate(d.get("branches") or []):
            brows.append([F, k, b.get("alpha_deg"), b.get("thrust_N"), b.get("positive_thrust"), b.get("in_validity"),
                          b.get("picked", None)])
    sec.tables.append(Table("ifd_branches", "All branches of the force balance (eq. 37) per tension",
                            ["F_ext_N", "branch", "alpha_deg", "thrust_N", "positive_thrust", "in_validity", "picked"],
                            brows, note="Every solution over alpha in (-180, 180] deg; the solver's pick rule "
                                        "takes the physical one (positive thrust, inside the polar's validity)."))
    arr = lambda key: np.array([np.nan if d.get(key) is None else float(d.get(key)) for d in ds])  # noqa: E731
    phi = np.array([float(d.get("euler_frd_deg", {}).get("phi", np.nan)) for d in ds])
    U = np.degrees(np.array([_defl(d) for d in ds], dtype=float))
    F = np.array(sw["tensions_N"])
    from . import figures

    fig = Figure("ifd_sweep", "Attitude, thrust and deflections against the tether tension",
                 "Compare with seed 000 Fig. 2.", data=["ifd_attitude"])
    fig.files = figures.sweep_figure(ctx.out / "figures" / fig.id, F, {
        "bank [deg]": {"wind-axis bank mu (seed)": arr("bank_deg"), "Euler roll phi (JSBSim)": phi},
        "angle of attack [deg]": {"exact (eq. 37)": arr("alpha_deg"), "Cardano (eqs. 38-39)": arr("alpha_cardano_deg")},
        "thrust and drag [N]": {"thrust (eq. 37)": arr("thrust_N"), "thrust Cardano (eqs. 38-39)": arr("thrust_cardano_N"),
                                "drag": arr("drag_N")},
        "control deflections [deg]": {"delta_a": U[:, 0], "delta_e": U[:, 1], "delta_r": U[:, 2]},
    }, hl)
    sec.figures.append(fig)

    if hl is not None:
        i = sw["tensions_N"].index(hl)
        mu = math.radians(_f(ds[i], "bank_deg"))
        sec.checks.append(Check.within("zero_bank_mu", IFD_CHECKS[0][1], mu, tol["zero_bank_mu_rad"], "rad",
                                       f"F_ext = {hl:.9g} N"))
    else:
        sec.checks.append(Check.not_run("zero_bank_mu", IFD_CHECKS[0][1], "the case does not include the zero-bank tension"))
    try:
        res = [_forward_residual(ctx, s, d) for s, d in zip(sw["solutions"], ds)]
        wf = max(r[0] for r in res)
        wm = max(r[1] for r in res)
        sec.checks.append(Check.within("inverse_forward", IFD_CHECKS[1][1], wf, tol["inverse_forward_rel"], "",
                                       f"max over {len(res)} tensions x 8 phases"))
        sec.checks.append(Check.within("inverse_forward_rot", IFD_CHECKS[2][1] + " / (q S b)", wm,
                                       tol["inverse_forward_rel"], "", f"max over {len(res)} tensions x 8 phases"))
        sec.results["inverse_forward"] = {"max_force_rel": wf, "max_moment_rel": wm,
                                          "per_tension": [{"F_ext_N": t, "force_rel": r[0], "moment_rel": r[1]}
                                                          for t, r in zip(sw["tensions_N"], res)]}
    except Unavailable as exc:
        for i_, t_ in IFD_CHECKS[1:]:
            sec.checks.append(Check.not_run(i_, t_, str(exc)))
    bad = {}
    for d, F_ in zip(ds, sw["tensions_N"]):
        if not d.get("feasible", True):
            why = "; ".join(d.get("reason_text") or d.get("reasons") or ["infeasible"])
            bad.setdefault(why, []).append(F_)
    for k, (why, Fs) in enumerate(bad.items()):
        sec.checks.append(Check(f"feasibility_{k}", f"IFD verdict: not feasible at {len(Fs)} of {len(ds)} tensions",
                                INFO, detail=f"F_ext = {', '.join(f'{x:.6g}' for x in Fs)} N: {why}"))
    sec.results.update({"tensions_N": sw["tensions_N"], "zero_bank_tension_N": sw["zero_bank_tension_N"],
                        "highlight_N": hl, "solutions": ds})
    return sec


# ----- FLU -> FRD -----------------------------------------------------------------------------------

FRD_CHECKS = [("frd_moment_signs", "C_m and C_n change sign FLU -> FRD, C_l does not (footnote to eq. 26)"),
              ("frd_rates", "p_FRD = p, q_FRD = -q, r_FRD = -r (omega_FRD = D omega_B)")]


def frd_table(ctx: Context) -> Section:
    from .. import frames

    sw = ctx.sweep
    hl = sw["highlight_N"] if sw["highlight_N"] is not None else sw["tensions_N"][-1]
    i = sw["tensions_N"].index(hl)
    d = sw["dicts"][i]
    sec = Section("frd", "FLU -> FRD at the JSBSim boundary")
    C_B = np.array([d["C_l"], d["C_m"], d["C_n"]], dtype=float)
    C_FRD_map = frames.moment_coefficients_flu_to_frd(C_B)
    C_FRD_sol = np.array([d["C_l"], d.get("C_m_frd", np.nan), d.get("C_n_frd", np.nan)], dtype=float)
    om = np.asarray(d["omega_B_flu"], dtype=float)
    om_frd = frames.flu_to_frd(om)

    def meaning(name, v, frame):
        if name == "C_m":
            up = (v > 0) == (frame == "FRD")
            return "nose-up" if up else "nose-down"
        if name == "C_n":
            right = (v > 0) == (frame == "FRD")
            return "nose right" if right else "nose left"
        return "right wing down" if v > 0 else "right wing up"

    rows = []
    for k, n in enumerate(("C_l", "C_m", "C_n")):
        rows.append([n, C_B[k], meaning(n, C_B[k], "FLU"), C_FRD_sol[k], meaning(n, C_FRD_sol[k], "FRD"),
                     "same" if k == 0 else "sign flips"])
    for k, n in enumerate(("p", "q", "r")):
        rows.append([f"{n} [rad/s]", om[k], "", om_frd[k], "", "same" if k == 0 else "sign flips"])
    e = d.get("euler_frd_deg", {})
    rows.append(["Euler (phi, theta, psi) [deg]", "", "", f"{e.get('phi', np.nan):.6g}, {e.get('theta', np.nan):.6g}, "
                 f"{e.get('psi', np.nan):.6g}", "", "3-2-1 of R_NED_FRD = D R_W_B D"])
    sec.tables.append(Table("frd_signs", f"Moment coefficients and rates at F_ext = {hl:.6g} N, phase 0",
                            ["quantity", "FLU (IFD)", "meaning FLU", "FRD (JSBSim)", "meaning FRD", "rule"], rows,
                            note="FRD values of C_m, C_n are those the IFD solution reports (C_m_frd, C_n_frd); the "
                                 "check compares them with D applied to the FLU values."))
    scale = max(1e-300, float(np.abs(C_B).max()))
    err = float(np.abs(C_FRD_sol - C_FRD_map).max()) / scale if np.all(np.isfinite(C_FRD_sol)) else float("nan")
    sec.checks.append(Check.within("frd_moment_signs", FRD_CHECKS[0][1], err, 1e-15, "",
                                   "relative difference of the solution's FRD coefficients from D C_B"))
    # The rates: omega_B of the solution through frames.flu_to_frd against the component rule of CONVENTIONS.md.
    rule = np.array([om[0], -om[1], -om[2]])
    sec.checks.append(Check.within("frd_rates", FRD_CHECKS[1][1], float(np.abs(om_frd - rule).max()), 0.0, "rad/s"))
    sec.results = {"F_ext_N": hl, "C_B_flu": C_B, "C_frd": C_FRD_sol, "omega_B_flu": om, "omega_frd": om_frd}
    return sec


# ----- eta = 0 --------------------------------------------------------------------------------------

ETA0_CHECKS = [("classical_turn", "eta = 0: tan(mu) = v0^2/(g r) (eq. 41 at eta = 0)"),
               ("turn_trim_alpha", "JSBSim turn trim vs IFD: alpha difference within the trim tolerance")]


def eta0(ctx: Context) -> Section:
    c, tol = ctx.case, ctx.case.tolerances
    sw = ctx.sweep
    d = sw["eta0"].to_summary()
    sec = Section("eta0", "No tether (eta = 0): IFD, classical turn and JSBSim's turn trim")
    r = float(d["radius_m"])
    mu_cl = math.atan(c.speed_ms**2 / (c.g_ms2 * r))
    mu = math.radians(d["bank_deg"])
    rel = abs(math.tan(mu) - math.tan(mu_cl)) / abs(math.tan(mu_cl))
    e = d.get("euler_frd_deg", {})
    sec.tables.append(Table("eta0_ifd", "IFD at F_ext = 0 on the case circle beside the classical turn",
                            ["quantity", "IFD", "classical", "unit"],
                            [["wind-axis bank mu", d["bank_deg"], math.degrees(mu_cl), "deg"],
                             ["Euler roll phi (JSBSim convention)", e.get("phi"), "", "deg"],
                             ["Euler pitch theta", e.get("theta"), "", "deg"],
                             ["alpha", d.get("alpha_deg"), "", "deg"], ["thrust", d.get("thrust_N"), "", "N"]]))
    sec.checks.append(Check.within("classical_turn", ETA0_CHECKS[0][1], rel, tol["classical_turn_rel"], "",
                                   "relative difference of tan(mu)"))
    sec.paragraphs.append(
        "The seed's bank mu is the wind-axis bank; JSBSim's turn trim holds the Euler roll phi and imposes "
        "psi_dot = g tan(phi)/V. The two agree only at alpha = 0, so the JSBSim trim needs a sideslip to fly the "
        "IFD's turn rate.")
    sec.results["ifd"] = {"bank_deg": d["bank_deg"], "mu_classical_deg": math.degrees(mu_cl), "tan_mu_rel": rel,
                          "euler_frd_deg": e, "alpha_deg": d.get("alpha_deg"), "thrust_N": d.get("thrust_N")}
    try:
        if not (c.checks["jsbsim"] and c.checks["turn_trim"]):
            raise Unavailable("switched off in the case file ([checks] jsbsim / turn_trim)")
        js = ctx.jsbsim
    except Unavailable as exc:
        sec.paragraphs.append(f"JSBSim turn trim: not available: {exc}")
        sec.checks.append(Check.not_run("turn_trim_alpha", ETA0_CHECKS[1][1], f"not available: {exc}"))
        return sec
    except Exception as exc:  # noqa: BLE001 - the JSBSim run failed: that check fails, the IFD part stands
        sec.paragraphs.append(f"JSBSim turn trim failed: {type(exc).__name__}: {exc}")
        sec.checks.append(Check("turn_trim_alpha", ETA0_CHECKS[1][1], FAIL, detail=f"JSBSim checks failed: {exc}"))
        return sec
    tt = js.get("turn_trim") or []
    if js.get("errors", {}).get("turn_trim_comparison"):
        why = js["errors"]["turn_trim_comparison"]
        sec.paragraphs.append(f"JSBSim turn trim failed: {why}")
        sec.checks.append(Check("turn_trim_alpha", ETA0_CHECKS[1][1], FAIL, detail=f"JSBSim turn trim failed: {why}"))
        return sec
    if not tt:
        sec.checks.append(Check.not_run("turn_trim_alpha", ETA0_CHECKS[1][1], "the JSBSim checks returned no turn_trim"))
        return sec
    failed = [r_ for r_ in tt if r_.get("trim_ok") is False or "mu_deg_ifd" not in r_]
    for r_ in failed:
        sec.checks.append(Check(f"turn_trim_failed_{r_.get('speed_mps', 0):g}_{r_.get('phi_cmd_deg', 0):g}",
                                f"JSBSim turn trim at V = {_short(r_.get('speed_mps'))} m/s, phi = "
                                f"{_short(r_.get('phi_cmd_deg'))} deg did not converge", INFO,
                                detail=str(r_.get("trim_failure") or "no IFD comparison for this grid point")))
    tt = [r_ for r_ in tt if r_ not in failed]
    if not tt:
        sec.checks.append(Check("turn_trim_alpha", ETA0_CHECKS[1][1], FAIL, detail="no JSBSim turn trim converged"))
        return sec
    cols = ["speed_mps", "phi_cmd_deg", "radius_m", "phi_deg_jsbsim", "beta_deg_jsbsim", "alpha_deg_jsbsim",
            "thrust_N_jsbsim", "mu_deg_ifd", "phi_deg_ifd", "alpha_deg_ifd", "thrust_N_ifd", "mu_classical_deg",
            "d_alpha_deg", "d_thrust_N", "tol_alpha_deg", "tol_thrust_N"]
    cols = [k for k in cols if k in tt[0]]
    sec.tables.append(Table("eta0_turn_trim", "JSBSim turn trim (FGTrim mode 5) beside the IFD coordinated turn at "
                            "the same speed and turn rate", cols, [[row.get(k) for k in cols] for row in tt],
                            note="tol_* convert FGTrim's own tolerance (udot..wdot 1e-3 ft/s^2, pdot..rdot 1e-4 "
                                 "rad/s^2) into alpha and thrust."))
    level = [row for row in tt if abs(row.get("phi_cmd_deg", 1.0)) == 0.0]
    banked = [row for row in tt if abs(row.get("phi_cmd_deg", 0.0)) > 0.0]
    if level:
        worst = max(level, key=lambda row: abs(row["d_alpha_deg"]) / row["tol_alpha_deg"])
        ratio = abs(worst["d_alpha_deg"]) / worst["tol_alpha_deg"]
        sec.checks.append(Check.within("turn_trim_alpha", ETA0_CHECKS[1][1] + " (wings level, where the models agree)",
                                       ratio, 1.0, "x trim tol",
                                       f"|d_alpha| = {abs(worst['d_alpha_deg']):.3g} deg against FGTrim's "
                                       f"{worst['tol_alpha_deg']:.3g} deg at V = {worst['speed_mps']:g} m/s"))
    else:
        sec.checks.append(Check.not_run("turn_trim_alpha", ETA0_CHECKS[1][1], "no wings-level trim in the grid"))
    if banked:
        worst = max(abs(r_["mu_deg_ifd"] - r_["phi_deg_jsbsim"]) for r_ in banked)
        sec.checks.append(Check.within("turn_trim_rate", "banked turns: the IFD's wind-axis bank mu equals JSBSim's "
                                       "trimmed Euler roll (same turn rate, psi_dot = g tan(phi)/V = g tan(mu)/V)",
                                       worst, 1e-9, "deg", f"{len(banked)} banked trims; the Euler rolls differ, "
                                       "see the findings"))
    for row in banked:
        sec.checks.append(Check(f"turn_trim_{row['speed_mps']:g}_{row['phi_cmd_deg']:g}",
                                f"banked turn V = {row['speed_mps']:g} m/s, phi = {row['phi_cmd_deg']:g} deg", INFO,
                                detail=f"JSBSim needs beta = {row['beta_deg_jsbsim']:.4g} deg; alpha differs by "
                                       f"{row['d_alpha_deg']:.3g} deg (trim tol {row['tol_alpha_deg']:.2g}), thrust "
                                       f"by {row['d_thrust_N']:.3g} N; IFD mu = {row['mu_deg_ifd']:.4g} deg vs "
                                       f"Euler phi {row['phi_deg_ifd']:.4g} deg"))
    from . import figures

    get = lambda rows, k: np.array([np.nan if r_.get(k) is None else r_.get(k) for r_ in rows], dtype=float)  # noqa
    panels = {"Euler roll: IFD - JSBSim trim [deg]": {}, "sideslip JSBSim's trim needs [deg]": {},
              "alpha: JSBSim - IFD [deg]": {}}
    for phi_cmd in sorted({row["phi_cmd_deg"] for row in tt}):
        rows = sorted([r_ for r_ in tt if r_["phi_cmd_deg"] == phi_cmd], key=lambda r_: r_["speed_mps"])
        v = get(rows, "speed_mps")
        lab = f"phi = {phi_cmd:g} deg"
        panels["Euler roll: IFD - JSBSim trim [deg]"][lab] = (v, get(rows, "phi_deg_ifd") - get(rows, "phi_deg_jsbsim"))
        panels["sideslip JSBSim's trim needs [deg]"][lab] = (v, get(rows, "beta_deg_jsbsim"))
        panels["alpha: JSBSim - IFD [deg]"][lab] = (v, get(rows, "d_alpha_deg"))
    fig = Figure("eta0_turn_trim", "JSBSim turn trim beside the IFD coordinated turn",
                 "JSBSim's turn trim holds the Euler roll phi with psi_dot = g tan(phi)/V; the IFD's coordinated turn "
                 "at that rate has wind-axis bank mu = phi_JSBSim but a larger Euler roll, and JSBSim's trim flies "
                 "the turn with a sideslip instead.", data=["eta0_turn_trim"])
    fig.files = figures.xy_figure(ctx.out / "figures" / fig.id, panels, "speed [m/s]")
    sec.figures.append(fig)
    sec.results["turn_trim"] = [{k: row.get(k) for k in cols} for row in tt]
    return sec


# ----- JSBSim residuals / flight / signs --------------------------------------------------------------

RES_CHECKS = [("jsbsim_force_residual", "JSBSim trim residual, forces / (m g)"),
              ("jsbsim_moment_residual", "JSBSim trim residual, moments / (q S b)"),
              ("jsbsim_branches", "every T >= 0 branch in JSBSim: largest residual")]


def jsbsim_residuals(ctx: Context) -> Section:
    tol = ctx.case.tolerances
    js = ctx.jsbsim
    sec = Section("jsbsim_residuals", "JSBSim trim residuals along the circle")
    res = js.get("residuals") or []
    if js.get("errors", {}).get("trim_residuals"):
        raise RuntimeError(f"JSBSim trim residuals failed: {js['errors']['trim_residuals']}")
    if not res:
        raise Unavailable("the JSBSim checks returned no residuals")
    trim = js.get("trim") or {}
    fscale = float(trim["force_scale_N"])
    mscale = float(trim["moment_scale_Nm"])
    F = np.array([r["force_N"] for r in res], dtype=float)
    M = np.array([r["moment_Nm"] for r in res], dtype=float)
    ph = np.array([r["phase_deg"] for r in res], dtype=float)
    cols = ["phase_deg", "udot", "vdot", "wdot", "pdot", "qdot", "rdot", "F_x_N", "F_y_N", "F_z_N", "M_x_Nm",
            "M_y_Nm", "M_z_Nm", "force_rel", "moment_rel"]
    rows = [[r["phase_deg"], r["udot"], r["vdot"], r["wdot"], r["pdot"], r["qdot"], r["rdot"], *F[i], *M[i],
             float(np.abs(F[i]).max() / fscale), float(np.abs(M[i]).max() / mscale)] for i, r in enumerate(res)]
    sec.paragraphs.append(
        f"JSBSim {js.get('jsbsim_version', '')} evaluates its six state derivatives (run_ic, no time step) at the "
        f"IFD state transferred through the CONVENTIONS map at {len(res)} phases, F_ext = {js['tension_N']:.6g} N. "
        f"Forces are scaled by m g = {fscale:.6g} N, moments by q S b = {mscale:.6g} N m; rho = "
        f"{trim.get('rho_kgm3', float('nan')):.7g} kg/m^3 and g = {trim.get('g_mps2', float('nan')):.8g} m/s^2 are "
        "read from JSBSim at the aircraft so that both sides solve the same problem. Planet: "
        + _planet_text(js.get("planet")) + ".")
    sec.tables.append(Table("jsbsim_residuals", "JSBSim state derivatives at the IFD state (SI, FLU)", cols, rows,
                            display=["phase_deg", "udot", "vdot", "wdot", "pdot", "qdot", "rdot", "force_rel",
                                     "moment_rel"],
                            note="udot..wdot in m/s^2 and pdot..rdot in rad/s^2 (FLU body axes); F, M are m a and "
                                 "I omega_dot."))
    curves = {f"F_{a} / m g": F[:, j] / fscale for j, a in enumerate("xyz")}
    curves.update({f"M_{a} / q S b": M[:, j] / mscale for j, a in enumerate("xyz")})
    from . import figures

    fig = Figure("jsbsim_residuals", "JSBSim residuals against the phase (log scale)",
                 "Exact zeros are drawn at 1e-18.", data=["jsbsim_residuals"])
    fig.files = figures.residual_figure(ctx.out / "figures" / fig.id, ph, curves, tol["jsbsim_force_residual_rel"])
    sec.figures.append(fig)
    fr = js.get("max_force_residual_rel")
    mr = js.get("max_moment_residual_rel")
    where = f"at F_ext = {js['tension_N']:.6g} N, {len(res)} phases"
    sweep = js.get("residual_sweep")
    if js.get("errors", {}).get("trim_sweep"):
        raise RuntimeError(f"JSBSim residuals over the sweep failed: {js['errors']['trim_sweep']}")
    if sweep:
        fr = max([fr] + [r_["max_force_residual_rel"] for r_ in sweep])
        mr = max([mr] + [r_["max_moment_residual_rel"] for r_ in sweep])
        where = f"max over {len(sweep)} tensions x {len(res)} phases"
        scols = list(sweep[0].keys())
        hl_rows = [i for i, r_ in enumerate(sweep) if r_["F_ext_N"] == js["tension_N"]]
        sec.tables.insert(0, Table("jsbsim_residual_sweep", "Largest JSBSim residual per tension of the sweep", scols,
                                   [[r_.get(k) for k in scols] for r_ in sweep], highlight=hl_rows,
                                   note="closed_form_force_rel: the same check with the Sec. IV closed-form state, "
                                        "which assumes uniform gravity (JSBSim's points to the planet's centre)."))
    if js.get("errors", {}).get("run_checks"):
        sec.checks.append(Check("jsbsim_run_checks", "ifd.jsbsim.checks.run_checks() completed", FAIL,
                                detail=f"{js['errors']['run_checks']} (the checks below ran part by part instead)"))
    sec.checks.append(Check.within("jsbsim_force_residual", RES_CHECKS[0][1], fr, tol["jsbsim_force_residual_rel"],
                                   "", where))
    sec.checks.append(Check.within("jsbsim_moment_residual", RES_CHECKS[1][1], mr, tol["jsbsim_moment_residual_rel"],
                                   "", where))
    for key in ("closed_form", "exact"):
        part = trim.get(key)
        if isinstance(part, dict):
            sec.checks.append(Check(f"residual_{key}", f"residuals with the {key.replace('_', ' ')} IFD state", INFO,
                                    part.get("max_force_residual_rel"), None, "", "",
                                    f"forces/(m g) {part.get('max_force_residual_rel', float('nan')):.3g}, "
                                    f"moments/(q S b) {part.get('max_moment_residual_rel', float('nan')):.3g}: "
                                    f"{part.get('note', '')}"))
    br_res = js.get("branch_residuals") or {}
    if js.get("errors", {}).get("branch_residuals"):
        sec.checks.append(Check("jsbsim_branches", "every T >= 0 branch in JSBSim: residual / (m g)", FAIL,
                                detail=f"failed: {js['errors']['branch_residuals']}"))
    elif br_res.get("branches"):
        bl = br_res["branches"]
        bcols = ["alpha_deg", "thrust_N", "positive_thrust", "in_validity", "picked", "max_force_residual_rel",
                 "max_moment_residual_rel", "saturated", "deflections_deg"]
        sec.tables.append(Table("jsbsim_branches", f"Every branch of eq. 37 at F_ext = {br_res.get('F_ext_N', 0):.6g} N; "
                                "each T >= 0 branch put into JSBSim", bcols, [[b.get(k) for k in bcols] for b in bl],
                                note=f"{br_res.get('points')} phases per branch, with the deflections eq. 28 "
                                     "requires (beyond the limits where a branch needs more: saturated)."))
        pos = [b for b in bl if b.get("positive_thrust")]
        if pos:
            worst = max(max(b.get("max_force_residual_rel", float("nan")),
                            b.get("max_moment_residual_rel", float("nan"))) for b in pos)
            sec.checks.append(Check.within("jsbsim_branches", "every T >= 0 branch in JSBSim: largest residual "
                                           "(forces / m g, moments / q S b)", worst, tol["jsbsim_force_residual_rel"],
                                           "", f"{len(pos)} of {len(bl)} branches have T >= 0"))
    if js.get("trim", {}).get("limit"):
        sec.paragraphs.append(f"What limits the figure: {js['trim']['limit']}")
    sec.results = {"jsbsim_version": js.get("jsbsim_version"), "tension_N": js["tension_N"],
                   "max_force_residual_rel": fr, "max_moment_residual_rel": mr, "per_tension": sweep,
                   "branches": (js.get("branch_residuals") or {}).get("branches"),
                   "rho_kgm3": trim.get("rho_kgm3"), "g_mps2": trim.get("g_mps2"),
                   "residuals": [dict(zip(cols, r)) for r in rows]}
    return sec


EARTH_CHECKS = [("earth_force_minus_terms", "rotating Earth: force residual minus Coriolis/centrifugal terms / (m g)"),
                ("earth_moment_minus_terms", "rotating Earth: moment residual minus the ECEF-rate terms / (q S b)")]


def jsbsim_earth(ctx: Context) -> Section:
    tol = ctx.case.tolerances
    if not ctx.case.checks.get("jsbsim_earth", True):
        raise Unavailable("switched off in the case file ([checks] jsbsim_earth = false)")
    js = ctx.jsbsim
    if js.get("errors", {}).get("earth"):
        raise RuntimeError(f"JSBSim on the rotating Earth failed: {js['errors']['earth']}")
    tr = js.get("earth")
    et = (tr or {}).get("earth_terms")
    if not et:
        raise Unavailable("the JSBSim bridge gave no Earth-term breakdown")
    sec = Section("jsbsim_earth", "The same residuals on JSBSim's rotating Earth")
    sec.paragraphs.append(
        "The residual check again, with JSBSim's default rotating WGS84 Earth instead of the non-rotating sphere: "
        "the IFD knows no Earth rotation, so JSBSim's derivatives now contain the Coriolis and centrifugal terms "
        "(and the Earth-rate terms of the rotational equation). They are shown separately; what remains after "
        f"subtracting them is the residual proper. {et.get('note', '')}.")
    rows = et.get("rows") or []
    fs, ms = float(tr["force_scale_N"]), float(tr["moment_scale_Nm"])
    trows = [[r["phase_deg"], float(np.linalg.norm(r["force_N"])) / fs, float(np.linalg.norm(r["moment_Nm"])) / ms,
              float(np.linalg.norm(r["force_minus_terms_N"])) / fs,
              float(np.linalg.norm(r["moment_minus_terms_Nm"])) / ms] for r in rows]
    sec.tables.append(Table("jsbsim_earth", "Earth terms and what is left after subtracting them, per phase",
                            ["phase_deg", "earth_terms_force_rel", "earth_terms_moment_rel",
                             "residual_minus_terms_force_rel", "residual_minus_terms_moment_rel"], trows,
                            render=len(trows) <= 12))
    sec.checks.append(Check("earth_terms", "size of the Earth terms, forces / (m g)", INFO, et.get("max_terms_force_rel"),
                            detail=f"moments / (q S b): {_short(et.get('max_terms_moment_rel'))}"))
    sec.checks.append(Check.within("earth_force_minus_terms", EARTH_CHECKS[0][1],
                                   et.get("max_force_residual_minus_terms_rel"), tol["jsbsim_force_residual_rel"]))
    sec.checks.append(Check.within("earth_moment_minus_terms", EARTH_CHECKS[1][1],
                                   et.get("max_moment_residual_minus_terms_rel"), tol["jsbsim_moment_residual_rel"]))
    sec.results = {k: v for k, v in et.items() if k != "rows"}
    return sec


FLIGHT_CHECKS = [("flight_radius", "open-loop flight along the parallel: radius deviation at the finest step")]


def jsbsim_flight(ctx: Context) -> Section:
    tol = ctx.case.tolerances
    js = ctx.jsbsim
    runs = js.get("flight") or []
    if js.get("errors", {}).get("flight_along_parallel"):
        raise RuntimeError(f"JSBSim flight failed: {js['errors']['flight_along_parallel']}")
    if not runs:
        raise Unavailable("the JSBSim checks returned no flight run")
    sec = Section("jsbsim_flight", "Flight along the parallel in JSBSim")
    cols = [k for k in runs[0].keys() if not isinstance(runs[0][k], (list, dict))]
    shown = [k for k in ("dt_s", "steps", "max_radius_error_m", "max_height_error_m", "max_speed_error_mps",
                         "max_bank_error_deg", "max_alpha_error_deg", "max_beta_deg") if k in cols]
    sec.paragraphs.append(
        "From the IFD state at phase 0, JSBSim flies the IFD's constant thrust and deflections with the tether "
        "direction computed inside its own time step, for each time step below. A deviation that shrinks with the "
        "step is integration error; one that does not is the aircraft's own open-loop instability.")
    sec.tables.append(Table("jsbsim_flight", "Largest deviation from the IFD circle per time step", cols,
                            [[r.get(k) for k in cols] for r in runs], display=shown or None))
    py = js.get("flight_python_tether") or []
    if py:
        pcols = [k for k in py[0].keys() if not isinstance(py[0][k], (list, dict))]
        pshown = [k for k in shown if k in pcols]
        sec.tables.append(Table("jsbsim_flight_python_tether", "The same flight with the tether direction written "
                                "from Python before each step", pcols, [[r.get(k) for k in pcols] for r in py],
                                display=pshown or None, note=str(js.get("flight_python_tether_note") or "")))
    extra = []
    if js.get("flight_planet_radius_m"):
        extra.append(f"planet radius for the flight {js['flight_planet_radius_m']:.3g} m")
    if js.get("flight_integrators"):
        extra.append(f"JSBSim integrators {_short(js['flight_integrators'])}")
    if extra:
        sec.paragraphs.append("Set-up: " + "; ".join(extra) + ".")
    panels = {}
    srows, skeys = [], None
    for r in runs:
        ts = r.get("series")
        if not ts:
            continue
        t = np.asarray(ts["t_s"], dtype=float)
        keys = [k for k in ts if k != "t_s"]
        skeys = skeys or keys
        for k in keys:
            panels.setdefault(k, {})[f"dt = 1/{1 / r['dt_s']:.0f} s"] = (t, np.asarray(ts[k], dtype=float))
        for j in range(len(t)):
            srows.append([r["dt_s"], ts["t_s"][j]] + [ts[k][j] for k in skeys])
    if panels:
        from . import figures

        sec.tables.append(Table("jsbsim_flight_series", "Flight time series (deviation from the IFD circle)",
                                ["dt_s", "t_s"] + skeys, srows))
        sec.tables[-1].render = False
        fig = Figure("jsbsim_flight", "Deviation from the IFD circle over time, per time step",
                     data=["jsbsim_flight_series"])
        fig.files = figures.timeseries_figure(ctx.out / "figures" / fig.id, panels)
        sec.figures.append(fig)
    finest = min(runs, key=lambda r: r.get("dt_s", 1.0))
    sec.checks.append(Check.within("flight_radius", FLIGHT_CHECKS[0][1], finest.get("max_radius_error_m"),
                                   tol["flight_radius_error_m"], "m", f"dt = {finest.get('dt_s'):.6g} s"))
    verdict = js.get("flight_verdict") or {}
    if verdict:
        sec.checks.append(Check("flight_cause", "cause of the deviation", INFO,
                                detail=f"{verdict.get('kind')}: {verdict.get('reason')}"))
        sec.paragraphs.append(f"Verdict: {verdict.get('kind')}: {verdict.get('reason')}.")
        for key, title, unit in (("observed_order", "observed convergence order of the deviation with dt", ""),
                                 ("max_mode_real_part_per_s", "largest real part of the circle's open-loop modes",
                                  "1/s"),
                                 ("mode_growth_over_run", "growth of that mode over the run", "x")):
            if isinstance(verdict.get(key), (int, float)):
                sec.checks.append(Check(f"flight_{key}", title, INFO, float(verdict[key]), None, "", unit))
    sec.results = {"runs": [{k: r.get(k) for k in cols} for r in runs], "verdict": verdict}
    return sec


# ----- conventions ---------------------------------------------------------------------------------

def conventions(ctx: Context) -> Section:
    from .. import conventions as conv

    sign_checks = None
    why = "switched off in the case file ([checks] jsbsim = false)"
    try:
        if ctx.case.checks["jsbsim"]:
            js = ctx.jsbsim
            sign_checks = js.get("sign_checks")
            for key in ("sign_checks", "frame_checks"):
                if js.get("errors", {}).get(key):
                    why = f"JSBSim {key.replace('_', ' ')} failed: {js['errors'][key]}"
                    sign_checks = (sign_checks or []) + [{"name": f"JSBSim {key.replace('_', ' ')}", "expected": "run",
                                                          "observed": why, "ok": False}]
    except Unavailable as exc:
        why = str(exc)
    except Exception as exc:  # noqa: BLE001 - shown as a failed JSBSim row, the numpy rows stand
        why = f"JSBSim checks failed: {type(exc).__name__}: {exc}"
        sign_checks = [{"name": "JSBSim sign experiments", "expected": "run", "observed": why, "ok": False}]
    rows = conv.check_all(jsbsim_sign_checks=sign_checks)
    sec = Section("conventions", "Conventions, checked live")
    def jdetail(r):
        return "; ".join(f"{x.get('name')}: expected {_short(x.get('expected'))}, observed {_short(x.get('observed'))}"
                         f" -> {'ok' if x.get('ok') else 'FAIL'}" for x in r.jsbsim)

    sec.paragraphs.append("Each row is checked live: pure numpy with ifd.frames / ifd.aero / ifd.inverse / "
                          "ifd.parallel, and, where the JSBSim bridge is there, by experiments inside JSBSim "
                          "(same as `ifd conventions`).")
    def numpy_cell(r):
        if r.value is None or r.tolerance is None:
            return r.numpy_status
        return f"{r.numpy_status} ({_short(r.value)} <= {_short(r.tolerance)})"

    sec.tables.append(Table("conventions", "CONVENTIONS.md, row by row",
                            ["quantity", "convention", "check", "numpy", "error", "tolerance", "detail", "JSBSim",
                             "JSBSim experiments", "numpy (error <= tolerance)"],
                            [[r.quantity, r.convention, r.check, r.numpy_status, r.value, r.tolerance, r.detail,
                              r.jsbsim_status, jdetail(r), numpy_cell(r)] for r in rows],
                            display=["quantity", "convention", "check", "numpy (error <= tolerance)", "JSBSim"],
                            note="The CSV also has each row's detail (the measured numbers) and the JSBSim "
                                 "experiments' text."))
    exp = [[r.quantity, x.get("name"), _short(x.get("expected")), _short(x.get("observed")), bool(x.get("ok"))]
           for r in rows for x in r.jsbsim]
    if exp:
        sec.tables.append(Table("conventions_jsbsim", "The experiments inside JSBSim",
                                ["row", "experiment", "expected", "observed", "ok"], exp))
    sec.show_checks = False
    for r in rows:
        title = r.convention if r.quantity == "JSBSim experiment" else f"{r.quantity}: {r.check}"
        st = PASS if r.ok else FAIL
        if r.status == "not_run" and r.ok:
            st = NOT_RUN
        sec.checks.append(Check(f"conv_{r.id}", title, st, r.value, r.tolerance, "<=", "", r.detail))
    if sign_checks is None:
        sec.checks.append(Check.not_run("conv_jsbsim", "sign experiments inside JSBSim", why))
    sec.results = {"rows": [r.to_dict() for r in rows]}
    return sec


# ----- seed 001 existence ----------------------------------------------------------------------------

EXISTENCE_CHECKS = [("existence_positive", "seed 001: an equilibrium with T >= 0 exists at the highlighted circle")]


def existence(ctx: Context) -> Section:
    ex = need("ifd.existence", "analyse", "LongitudinalProblem")
    ac, c = ctx.aircraft, ctx.case
    pol = ac.polar
    sec = Section("existence", "Existence of equilibria (seed 001): f_t")
    if getattr(pol, "periodic", False):
        polar, how = pol, f"the aircraft's own 360-degree polar ({getattr(pol, 'name', '')})"
    else:
        if not all(hasattr(pol, k) for k in ("CL_alpha", "CD0", "k_alpha")):
            raise Unavailable(f"the aircraft's polar ({getattr(pol, 'name', '?')}) is neither a 360-degree polar nor "
                              "a linear-parabolic one that could be extended to the whole circle")
        p360 = need("ifd.polar360", "build_polar")
        params = {"CL_alpha_per_rad": float(pol.CL_alpha), "CD0": float(pol.CD0), "k_per_rad2": float(pol.k_alpha),
                  "alpha_stall_deg": _deg(pol.alpha_valid[1])}
        polar = p360.build_polar("stall-symmetric", params)
        how = ("the aircraft's small-angle polar extended over the whole circle by ifd.polar360's stall-symmetric "
               f"model (attached part C_L = {pol.CL_alpha:.4g} alpha, C_D = {pol.CD0:.4g} + {pol.k_alpha:.4g} alpha^2 up "
               f"to the file's validity limit {_deg(pol.alpha_valid[1]):g} deg, then a blend to a flat plate)")
    sw = ctx.sweep
    hl = sw["highlight_N"] if sw["highlight_N"] is not None else sw["tensions_N"][-1]
    d = sw["dicts"][sw["tensions_N"].index(hl)]
    f_perp = float(d["f_perp_N"])
    # The steady circle is a 2D balance in the plane (e_a, n_curve) with f_par = 0 and |F_req| = f_perp: seed 001's
    # longitudinal problem in level flight at v0 with an effective gravity f_perp / m along -n_curve.
    prob = ex.LongitudinalProblem.from_flight(polar, speed=c.speed_ms, flight_path=0.0, mass=ac.mass_kg,
                                              rho=c.rho_kgm3, area=ac.S_m2, g=f_perp / ac.mass_kg)
    res = ex.analyse(prob)
    stem = ctx.out / "figures" / "existence_ft"
    ft_figure_files(stem, res)
    sec.paragraphs.append(
        f"At F_ext = {hl:.6g} N the steady circle needs f_perp = {f_perp:.6g} N perpendicular to the flow and "
        "nothing along it, which is seed 001's longitudinal problem in level flight at v0 with an effective gravity "
        f"f_perp/m. Polar: {how}. Verdict of ifd.existence: {res.verdict}.")
    fig = Figure("existence_ft", f"f_t(theta) of seed 001 (eq. 17) at F_ext = {hl:.6g} N",
                 "Zeros are the equilibrium orientations; filled markers have T >= 0.", data=["existence_equilibria"])
    fig.files = {"png": "figures/existence_ft.png", "svg": "figures/existence_ft.svg"}
    sec.figures.append(fig)
    eqs = [e.to_summary() for e in res.equilibria]
    sec.tables.append(Table("existence_equilibria", "Equilibria (zeros of f_t); the IFD alpha is in the first section",
                            ["theta_deg", "alpha_deg", "thrust_N", "positive_thrust", "tangent"],
                            [[e["theta_deg"], e["alpha_deg"], e["thrust_N"], e["positive_thrust"], e["tangent"]]
                             for e in eqs]))
    sec.checks.append(Check.truth("existence_positive", EXISTENCE_CHECKS[0][1], res.count_positive >= 1,
                                  res.verdict))
    pos = [e["alpha_deg"] for e in eqs if e["positive_thrust"]]
    if pos:
        near = min(pos, key=lambda a_: abs(a_ - d["alpha_deg"]))
        sec.checks.append(Check("existence_vs_ifd", "alpha of the nearest T >= 0 equilibrium minus the IFD's alpha",
                                INFO, near - d["alpha_deg"], None, "", "deg",
                                f"equilibrium {near:.6g} deg, IFD {d['alpha_deg']:.6g} deg "
                                + ("(the IFD's branch is a zero of f_t: same polar)"
                                   if abs(near - d["alpha_deg"]) <= 1e-6 else
                                   "(the IFD uses the aircraft's polar beyond its validity limit, the existence "
                                   "polar stalls there)")))
    sec.results = {"F_ext_N": hl, "f_perp_N": f_perp, **res.to_summary()}
    return sec


# ----- seed reproduction -----------------------------------------------------------------------------

PAPER_CHECKS = [("paper_table1", "Table I: signs of the sensitivities computed = the seed's printed signs")]


def _relpaths(x, root: Path):
    """Absolute paths inside the report folder -> paths relative to it (the temp folder name must not leak)."""
    if isinstance(x, dict):
        return {k: _relpaths(v, root) for k, v in x.items()}
    if isinstance(x, list):
        return [_relpaths(v, root) for v in x]
    if isinstance(x, str) and x.startswith(str(root)):
        return str(Path(x).relative_to(root))
    return x


def paper(ctx: Context) -> Section:
    mod = need_script("reproduce_paper", "reproduce")
    sec = Section("paper", "Reproduction of the seed's figures and numbers")
    out = ctx.out / "paper"
    res = call_with_accepted(mod.reproduce, out_dir=out, progress=ctx.progress)
    if not isinstance(res, dict):
        raise TypeError(f"reproduce() returned {type(res).__name__}, not a dict")
    for d in [out, *[p for p in out.rglob("*") if p.is_dir()]]:
        d.chmod(0o755)  # the producer's temporary folder is private; the report is for reading
    res = _relpaths({k: v for k, v in res.items() if k != "out_dir"}, ctx.out.resolve())
    mr = res.get("matching_reading")
    readings = res.get("sec5_readings") or []
    desc = {r.get("reading"): r.get("description") for r in readings}
    sec.paragraphs.append(
        "scripts/reproduce_paper.py recomputes seed 000's Fig. 1, Fig. 2, Table I, the Sec. V numbers for both "
        "readings of its geometry and Table IV's derived quantities; every number below is computed, the seed's "
        "printed values sit beside them. Its own write-up is paper/paper.md.")
    if mr:
        sec.paragraphs.append(f"The reading that matches the seed's other claims (bank near zero at 16 N) is "
                              f"{mr}: {desc.get(mr, '')}.")
    for k, f in (res.get("figures") or {}).items():
        png = Path(f)
        sec.figures.append(Figure(f"paper_{k}", {"fig1a": "Fig. 1a: bank mu against eta",
                                                 "fig1b": "Fig. 1b: bank mu against the colatitude",
                                                 "fig1c": "Fig. 1c: mu over (eta, theta) with the zero-bank contour"}
                                  .get(k, k.replace("_", " ").replace("fig2", "Fig. 2")),
                                  files={"png": str(png.with_suffix(".png")), "svg": str(png.with_suffix(".svg"))}))
    for key, title in (("sec5_readings", "Sec. V: both readings of the geometry"),
                       ("table1", "Table I: sensitivity signs, computed and printed"),
                       ("table4", "Table IV: derived quantities recomputed beside the printed values")):
        rows = res.get(key) or []
        if rows:
            cols = list(dict.fromkeys(c for r in rows for c in r))
            sec.tables.append(Table(f"paper_{key}", title, cols, [[r.get(c) for c in cols] for r in rows]))
    t1 = res.get("table1") or []
    if t1:
        bad = [r.get("parameter") for r in t1 if not r.get("agrees")]
        sec.checks.append(Check.truth("paper_table1", PAPER_CHECKS[0][1], not bad,
                                      "disagree: " + ", ".join(map(str, bad)) if bad else f"{len(t1)} parameters"))
    else:
        sec.checks.append(Check.not_run("paper_table1", PAPER_CHECKS[0][1], "reproduce() returned no table1"))
    for k, v in (res.get("table1_extra") or {}).items():
        if isinstance(v, bool):
            sec.checks.append(Check.truth(f"paper_{k}", k.replace("_", " "), v))
        elif isinstance(v, (int, float)):
            sec.checks.append(Check(f"paper_{k}", k.replace("_", " "), INFO, float(v)))
    for k, dsc in enumerate(res.get("discrepancies") or []):
        text = dsc if isinstance(dsc, str) else "; ".join(f"{a} = {b}" for a, b in dsc.items())
        sec.checks.append(Check(f"paper_discrepancy_{k}", "discrepancy with the seed", INFO, detail=text))
    sec.results = {k: v for k, v in res.items() if k not in ("files",)}
    return sec


SECTIONS = [
    ("inputs", "Inputs", inputs, []),
    ("ifd", "IFD solution along the tension sweep", ifd_solution, IFD_CHECKS),
    ("frd", "FLU -> FRD at the JSBSim boundary", frd_table, FRD_CHECKS),
    ("jsbsim_residuals", "JSBSim trim residuals along the circle", jsbsim_residuals, RES_CHECKS),
    ("jsbsim_earth", "The same residuals on JSBSim's rotating Earth", jsbsim_earth, EARTH_CHECKS),
    ("jsbsim_flight", "Flight along the parallel in JSBSim", jsbsim_flight, FLIGHT_CHECKS),
    ("eta0", "No tether (eta = 0): IFD, classical turn and JSBSim's turn trim", eta0, ETA0_CHECKS),
    ("conventions", "Conventions, checked live", conventions, [("conv_all", "convention table")]),
    ("existence", "Existence of equilibria (seed 001): f_t", existence, EXISTENCE_CHECKS),
    ("paper", "Reproduction of the seed's figures and numbers", paper, PAPER_CHECKS),
]

#: Which [checks] switch of the case file turns a section off.
SWITCH = {"ifd": "ifd", "frd": "ifd", "jsbsim_residuals": "jsbsim", "jsbsim_earth": "jsbsim", "jsbsim_flight": "jsbsim", "eta0": "ifd",
          "conventions": "conventions", "existence": "existence", "paper": "paper"}


def produce_all(ctx: Context) -> list[Section]:
    out = []
    for sid, title, fn, declared in SECTIONS:
        sw = SWITCH.get(sid)
        if sw is not None and not ctx.case.checks.get(sw, True):
            sec = Section(sid, title, "not_available", f"switched off in the case file ([checks] {sw} = false)")
            sec.checks = [Check.not_run(i, t, sec.reason) for i, t in declared]
            out.append(sec)
            continue
        out.append(produce(ctx, sid, title, fn, declared))
    return out
