"""Existence of flight equilibria in longitudinal dynamics (seed 001, Pucci), marked (P) below.

Model of (P) Secs. II-III, in (P)'s own frame: inertial ``(i0, j0)`` with gravity ``g i0`` (``i0`` points
DOWN; we take ``j0`` horizontal forward), body ``(i, j)`` at angle ``theta`` from ``i0``, thrust force
``-T i`` (so ``T > 0`` pushes along ``-i``), zero-lift line at angle ``delta`` from the thrust line.
With the air velocity ``x_a = v_r - v_w`` at angle ``gamma`` from ``i0``:

* ``alpha = theta - gamma + pi - delta`` ((P) eq. 18e),
* ``F_a = k_a |x_a| [c_L(alpha) S - c_D(alpha) I] x_a`` ((P) eq. 18c), ``S = R(pi/2)``, ``k_a = rho Sigma / 2``,
* ``F = m g e1 - m a_r + F_a`` ((P) eqs. 10, 18a-b),
* ``f_t(theta) = F^T R(theta) e2`` ((P) eq. 17); its zeros on the circle are the equilibrium orientations
  ((P) eq. 13), the thrust there is ``T = F^T R(theta) e1`` ((P) eq. 12a), positive in (P) eq. 14's sense
  when ``T >= 0``.

**Link to seed 000's 2D balance (eqs. 21-23).** Put ``e_a = x_a/|x_a|``, ``n = S e_a`` (lift direction,
+90 deg from the flow), ``c = -i`` (thrust direction), ``F_req = m a_r - m g e1 = -(m g e1 - m a_r)``
(seed 000 eq. 14), ``f_par = F_req . e_a``, ``f_perp = F_req . n`` (signed: the plane's orientation is fixed)
and ``Q = k_a |x_a|^2``. Seed 000's angle of attack is the angle from ``e_a`` to the thrust line ``c``,
``alpha_000 = theta - gamma + pi = alpha_P + delta``, and the polar seen from the thrust line is
``C(alpha_000) = c(alpha_000 - delta)`` (:func:`thrust_line_polar`). Then ``F = -T_par e_a - T_perp n``
and ``j = sin(alpha_000) e_a - cos(alpha_000) n``, so **``f_t(theta) = -g(alpha_000)``** with ``g`` seed 000's
:func:`ifd.balance.balance_residual`, and **``T_P = T_000``** (same sign: the thrust force is ``T c``).
Hence ``theta_e = alpha_000 + gamma - pi`` for every root ``alpha_000`` of :func:`ifd.balance.solve_balance`.
:func:`equilibria_via_balance` uses this mapping; :func:`find_equilibria` scans ``f_t`` itself, and the
tests check that the two agree.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .polar import Polar

_TWO_PI = 2.0 * math.pi


def wrap(a):
    """Wrap angles into (-pi, pi]."""
    a = np.asarray(a, dtype=float)
    return math.pi - np.mod(math.pi - a, _TWO_PI)


def _R(theta):
    c, s = np.cos(theta), np.sin(theta)
    return c, s


@dataclass(frozen=True, eq=False)
class LongitudinalProblem:
    """One reference condition of (P): vectors in (P)'s inertial frame ``(i0 down, j0 horizontal forward)``."""

    polar: Polar
    delta: float = 0.0  # rad, angle from the zero-lift line to the thrust line
    v_r: tuple = (0.0, 10.0)  # reference velocity (m/s)
    a_r: tuple = (0.0, 0.0)  # reference acceleration (m/s^2)
    v_w: tuple = (0.0, 0.0)  # wind (m/s)
    m: float = 1.0  # kg
    g: float = 9.80665  # m/s^2
    k_a: float = 0.5 * 1.225 * 0.25  # rho Sigma / 2 (kg/m)

    @classmethod
    def from_flight(cls, polar: Polar, *, speed: float, flight_path: float = 0.0, accel_h: float = 0.0,
                    accel_up: float = 0.0, wind_h: float = 0.0, wind_up: float = 0.0, delta: float = 0.0,
                    mass: float = 1.0, rho: float = 1.225, area: float = 0.25, g: float = 9.80665):
        """A condition from the usual flight variables: air speed ``speed`` at flight-path angle
        ``flight_path`` (rad, climb positive) relative to the air, reference acceleration and wind by their
        horizontal-forward and up components. In (P)'s frame ``gamma = pi/2 + flight_path``."""
        for name, v in (("speed", speed), ("mass", mass), ("rho", rho), ("area", area)):
            if not math.isfinite(v) or v < 0 or (name in ("mass",) and v == 0):
                raise ValueError(f"{name} must be finite and {'> 0' if name == 'mass' else '>= 0'}, got {v}")
        gam = 0.5 * math.pi + flight_path
        x_a = (speed * math.cos(gam), speed * math.sin(gam))
        v_w = (-wind_up, wind_h)
        v_r = (x_a[0] + v_w[0], x_a[1] + v_w[1])
        return cls(polar, delta, v_r, (-accel_up, accel_h), v_w, mass, g, 0.5 * rho * area)

    @classmethod
    def lemma1_reference(cls, polar: Polar, m: float = 1.0, g: float = 9.80665):
        """The reference condition of (P)'s proof of Lemma 1 for the polar ``c_L = sin, c_D = c0 + 1 - cos``:
        A1 ``delta = pi/2``; A2 i) ``gamma = pi/2``, ``k_a |x_rw|^2 = 1``; A2 ii) ``F_gr = (0, c0 + 1)``."""
        c0 = float(polar.CD(np.array(0.0)))  # c_D(0) = c0
        # F_gr = m g e1 - m a_r = (0, c0 + 1)  =>  a_r = (g, -(c0 + 1)/m)
        return cls(polar, 0.5 * math.pi, (0.0, 1.0), (g, -(c0 + 1.0) / m), (0.0, 0.0), m, g, 1.0)

    # ---- quantities of (P) eq. 18 ----
    @property
    def x_a(self) -> np.ndarray:
        return np.asarray(self.v_r, float) - np.asarray(self.v_w, float)

    @property
    def gamma(self) -> float:
        """(P) eq. 18f: ``gamma = atan2(x_a2, x_a1)`` (0 when the air velocity vanishes: alpha is then arbitrary
        and the aerodynamic force zero)."""
        xa = self.x_a
        if xa[0] == 0.0 and xa[1] == 0.0:
            return 0.0
        return math.atan2(xa[1], xa[0])

    @property
    def F_ar(self) -> np.ndarray:
        """(P) eq. 18b: ``F_ar = m g e1 - m a_r``."""
        return self.m * (np.array([self.g, 0.0]) - np.asarray(self.a_r, float))

    def alpha(self, theta):
        """(P) eq. 18e: ``alpha = theta - gamma + pi - delta`` (wrapped into (-pi, pi])."""
        return wrap(np.asarray(theta, float) - self.gamma + math.pi - self.delta)

    def apparent_force(self, theta) -> np.ndarray:
        """(P) eq. 18a: ``F(theta) = F_ar + F_a(alpha(theta))``, shape (..., 2)."""
        xa = self.x_a
        V = float(np.hypot(*xa))
        al = self.alpha(theta)
        cL, cD = self.polar.CL(al), self.polar.CD(al)
        Sxa = np.array([-xa[1], xa[0]])  # S x_a, S = R(pi/2)
        Fa = self.k_a * V * (cL[..., None] * Sxa - cD[..., None] * xa)
        return self.F_ar + Fa

    def f_t(self, theta):
        """(P) eq. 17: ``f_t(theta) = F^T R(theta) e2``."""
        F = self.apparent_force(theta)
        c, s = _R(np.asarray(theta, float))
        return -F[..., 0] * s + F[..., 1] * c

    def thrust(self, theta):
        """(P) eq. 12a: ``T = F^T R(theta) e1``."""
        F = self.apparent_force(theta)
        c, s = _R(np.asarray(theta, float))
        return F[..., 0] * c + F[..., 1] * s

    # ---- the seed-000 view of the same problem ----
    def seed000_forces(self) -> tuple[float, float, float]:
        """``(f_par, f_perp, Q)`` of seed 000 eqs. 14-15 and 21 for this condition (see the module docstring)."""
        xa = self.x_a
        V = float(np.hypot(*xa))
        F_req = -self.F_ar
        if V == 0.0:
            return float(F_req[0]), float(F_req[1]), 0.0  # e_a := i0 (Q = 0, the choice is immaterial)
        e_a = xa / V
        n = np.array([-e_a[1], e_a[0]])
        return float(F_req @ e_a), float(F_req @ n), self.k_a * V * V


@dataclass(frozen=True, eq=False)
class _ShiftedPolar(Polar):
    base: Polar = None
    delta: float = 0.0
    name: str = "thrust-line"
    periodic: bool = True
    alpha_valid: tuple = (-math.pi, math.pi)

    def CL(self, a):
        return self.base.CL(wrap(np.asarray(a, float) - self.delta))

    def CD(self, a):
        return self.base.CD(wrap(np.asarray(a, float) - self.delta))

    def dCL(self, a):
        return self.base.dCL(wrap(np.asarray(a, float) - self.delta))

    def dCD(self, a):
        return self.base.dCD(wrap(np.asarray(a, float) - self.delta))


def thrust_line_polar(polar: Polar, delta: float) -> Polar:
    """The polar as a function of seed 000's alpha (flow to thrust line): ``C(alpha_000) = c(alpha_000 - delta)``."""
    if delta == 0.0:
        return polar
    return _ShiftedPolar(base=polar, delta=float(delta), periodic=polar.periodic)


# ----------------------------------------------------------------------------------------------
# zeros of f_t on the circle
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Equilibrium:
    theta: float
    alpha: float  # (P)'s alpha (from the flow to the zero-lift line)
    thrust: float
    positive_thrust: bool
    tangent: bool = False

    def as_dict(self) -> dict:
        return {"theta_deg": math.degrees(self.theta), "alpha_deg": math.degrees(self.alpha),
                "thrust_N": self.thrust, "positive_thrust": bool(self.positive_thrust),
                "tangent": bool(self.tangent)}


def _brent(f, a, b, fa, fb, tol=1e-14, maxiter=200):
    from scipy.optimize import brentq

    fa, fb = f(a), f(b)  # re-evaluate: the grid's value at +pi is the one at -pi
    if fa == 0:
        return a
    if fb == 0:
        return b
    if np.signbit(fa) == np.signbit(fb):  # the zero sits on an end point up to rounding
        return a if abs(fa) < abs(fb) else b
    return brentq(f, a, b, xtol=tol, rtol=4 * np.finfo(float).eps, maxiter=maxiter)


def find_equilibria(problem: LongitudinalProblem, n_grid: int = 7200, tangent_tol: float = 1e-10) -> list[Equilibrium]:
    """All zeros of ``f_t`` ((P) eq. 17) on the circle: sign changes on a grid of ``n_grid`` intervals
    polished by Brent's method; grid minima of ``|f_t|`` that touch zero (``<= tangent_tol`` x force scale,
    after a golden-section refinement) are listed as tangent zeros. Returns them sorted by theta; an empty
    list also when ``f_t`` vanishes identically (a continuum of equilibria, reported by :func:`analyse`)."""
    from scipy.optimize import minimize_scalar

    th = np.linspace(-math.pi, math.pi, n_grid + 1)
    f = problem.f_t(th)
    f[-1] = f[0]  # theta = +-pi is one point
    scale = _force_scale(problem)
    if np.max(np.abs(f)) <= tangent_tol * scale:
        return []  # f_t is identically zero: every orientation is an equilibrium (see analyse: continuum)
    f_scalar = lambda t: float(problem.f_t(np.array(t)))
    out: list[float] = []
    tang: list[bool] = []
    sb = np.signbit(f)
    for j in np.nonzero(sb[:-1] != sb[1:])[0]:
        out.append(_brent(f_scalar, th[j], th[j + 1], f[j], f[j + 1]))
        tang.append(False)
    # interior local minima of |f| without a sign change nearby: maybe a pair of close zeros or a tangent
    af = np.abs(f[:-1])
    prev, nxt = np.roll(af, 1), np.roll(af, -1)
    cand = np.nonzero((af <= prev) & (af <= nxt) & (af < 1e-3 * scale))[0]
    if cand.size > 256:  # a nearly flat f_t: refine only the deepest minima
        cand = cand[np.argsort(af[cand])[:256]]
    for j in cand:
        lo, hi = th[j] - (th[1] - th[0]), th[j] + (th[1] - th[0])
        if any(lo <= z <= hi for z in out):
            continue
        r = minimize_scalar(lambda t: abs(f_scalar(t)), bounds=(lo, hi), method="bounded",
                            options={"xatol": 1e-13})
        t = float(r.x)
        ft = f_scalar(t)
        if abs(ft) <= tangent_tol * scale:
            out.append(t)
            tang.append(True)
        elif np.sign(ft) != np.sign(f[j]):  # two close zeros around t
            out.append(_brent(f_scalar, lo, t, f_scalar(lo), ft))
            out.append(_brent(f_scalar, t, hi, ft, f_scalar(hi)))
            tang += [False, False]
    return _distinct_zeros(problem, out, tang, tangent_tol * scale)


def _distinct_zeros(problem: LongitudinalProblem, thetas, tangent, zero_tol: float) -> list[Equilibrium]:
    """The candidate zeros of ``f_t`` ((P) eq. 17) as a sorted list of distinct equilibria, judged on the
    residual's own scale ``zero_tol`` (the force scale times the tangency tolerance), not on an angle:

    * a candidate whose ``|f_t|`` exceeds ``zero_tol`` is not a zero (a bracket end kept by the end-point
      fallback of :func:`_brent`) and is dropped;
    * two neighbouring zeros (also across ``theta = +-pi``) are one zero when ``f_t`` at their midpoint is
      within ``zero_tol`` too: no excursion of the residual separates them.
    """
    pairs = sorted(zip(wrap(np.array(thetas)) if thetas else [], tangent))
    f = lambda t: float(problem.f_t(np.array(t)))  # noqa: E731
    kept = [(float(t), tg) for t, tg in pairs if abs(f(t)) <= zero_tol]

    def same(a, b):
        return abs(f(a + 0.5 * float(wrap(b - a)))) <= zero_tol

    merged: list = []
    for t, tg in kept:
        if merged and same(merged[-1][0], t):
            merged[-1] = (merged[-1][0], merged[-1][1] or tg)
            continue
        merged.append((t, tg))
    if len(merged) > 1 and same(merged[-1][0], merged[0][0]):
        merged.pop()
    eqs = []
    for t, tg in merged:
        T = float(problem.thrust(np.array(t)))
        eqs.append(Equilibrium(t, float(problem.alpha(np.array(t))), T, T >= 0, tg))
    return eqs


def _force_scale(problem: LongitudinalProblem) -> float:
    V2 = float(problem.x_a @ problem.x_a)
    a = np.linspace(-math.pi, math.pi, 721)
    cmax = float(np.max(np.abs(problem.polar.CL(a))) + np.max(np.abs(problem.polar.CD(a))))
    return float(np.hypot(*problem.F_ar)) + problem.k_a * V2 * cmax + 1e-300


def equilibria_via_balance(problem: LongitudinalProblem, n_grid: int = 1440) -> list[Equilibrium]:
    """The same equilibria from seed 000's all-branch solver (:func:`ifd.balance.solve_balance`) through the
    mapping of the module docstring: ``theta = alpha_000 + gamma - pi``, ``alpha_P = alpha_000 - delta``, ``T`` equal."""
    from .balance import solve_balance

    f_par, f_perp, Q = problem.seed000_forces()
    pol = thrust_line_polar(problem.polar, problem.delta)
    sol = solve_balance(f_par, f_perp, Q, pol, n_grid=n_grid)
    n = int(sol.n_branches)
    gam = problem.gamma  # 0 when the air velocity vanishes, as seed000_forces' e_a := i0
    out = []
    for k in range(n):
        a000 = float(sol.alphas[k])
        th = float(wrap(a000 + gam - math.pi))
        out.append(Equilibrium(th, float(wrap(a000 - problem.delta)), float(sol.thrusts[k]),
                               bool(sol.positive_thrust[k]), bool(sol.tangent[k])))
    return sorted(out, key=lambda e: e.theta)


# ----------------------------------------------------------------------------------------------
# premises and theorems
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SymmetryCheck:
    holds: bool
    worst: float  # largest violation of the property's identities (coefficient units)
    worst_alpha_deg: float
    which: str  # the identity that is violated most

    def as_dict(self):
        return {"holds": self.holds, "worst_violation": self.worst, "worst_alpha_deg": self.worst_alpha_deg,
                "worst_identity": self.which}


def _worst(items):
    best = max(items, key=lambda t: t[0])
    return best


def check_symmetric(polar: Polar, n: int = 3600, tol: float = 1e-9) -> SymmetryCheck:
    """Property 1 ((P) eq. 6): ``c_D(a) = c_D(-a)``, ``c_L(a) = -c_L(-a)``, ``c_L(0) = c_L(pi) = 0``, checked on
    ``n`` points of the circle; holds when the worst violation is ``<= tol`` x (1 + max |c|)."""
    a = np.linspace(-math.pi, math.pi, n + 1)
    cl, cd = polar.CL(a), polar.CD(a)
    cl_m, cd_m = polar.CL(-a), polar.CD(-a)
    v_odd, v_even = np.abs(cl + cl_m), np.abs(cd - cd_m)
    cl0, clpi = abs(float(polar.CL(np.array(0.0)))), abs(float(polar.CL(np.array(math.pi))))
    i1, i2 = int(np.argmax(v_odd)), int(np.argmax(v_even))
    worst = _worst([(float(v_odd[i1]), math.degrees(a[i1]), "c_L(a) = -c_L(-a)"),
                    (float(v_even[i2]), math.degrees(a[i2]), "c_D(a) = c_D(-a)"),
                    (cl0, 0.0, "c_L(0) = 0"), (clpi, 180.0, "c_L(pi) = 0")])
    ref = 1.0 + float(np.max(np.abs(cl)) + np.max(np.abs(cd)))
    return SymmetryCheck(worst[0] <= tol * ref, worst[0], worst[1], worst[2])


def check_bisymmetric(polar: Polar, n: int = 3600, tol: float = 1e-9) -> SymmetryCheck:
    """Property 2 ((P) eqs. 6-7): Property 1 and ``c_D(a) = c_D(a + pi)``, ``c_L(a) = c_L(a + pi)``."""
    s = check_symmetric(polar, n, tol)
    a = np.linspace(-math.pi, math.pi, n + 1)
    v_L = np.abs(polar.CL(a) - polar.CL(a + math.pi))
    v_D = np.abs(polar.CD(a) - polar.CD(a + math.pi))
    i1, i2 = int(np.argmax(v_L)), int(np.argmax(v_D))
    worst = _worst([(s.worst, s.worst_alpha_deg, s.which),
                    (float(v_L[i1]), math.degrees(a[i1]), "c_L(a) = c_L(a + pi)"),
                    (float(v_D[i2]), math.degrees(a[i2]), "c_D(a) = c_D(a + pi)")])
    ref = 1.0 + float(np.max(np.abs(polar.CL(a))) + np.max(np.abs(polar.CD(a))))
    return SymmetryCheck(worst[0] <= tol * ref, worst[0], worst[1], worst[2])


def theorem2_alpha_s(polar: Polar, n: int = 9000) -> float | None:
    """The smallest ``alpha_s`` in (0, pi/2) with ``c_L(alpha_s) > 0`` and condition (16),
    ``tan(alpha_s) <= (c_D(alpha_s) - c_D(pi)) / c_L(alpha_s)``, i.e. ``h(a) = c_L sin a - (c_D - c_D(pi)) cos a <= 0``
    (the form of (P)'s proof; equal to (16) times ``c_L cos a > 0``). Grid of ``n`` points, the first crossing
    refined by bisection to 1e-13 rad (at the crossing (16) holds with equality). None if there is none."""
    cDpi = float(polar.CD(np.array(math.pi)))

    def h(a):
        return polar.CL(a) * np.sin(a) - (polar.CD(a) - cDpi) * np.cos(a)

    a = np.linspace(0.0, 0.5 * math.pi, n + 1)[1:-1]
    ok = (polar.CL(a) > 0) & (h(a) <= 0)
    if not ok.any():
        return None
    j = int(np.argmax(ok))
    if j == 0:
        return float(a[0])
    lo, hi = float(a[j - 1]), float(a[j])
    if polar.CL(np.array(lo)) <= 0:  # the first admissible point is where c_L turns positive
        return hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if h(np.array(mid)) <= 0:
            hi = mid
        else:
            lo = mid
        if hi - lo < 1e-13:
            break
    return hi


@dataclass(frozen=True, eq=False)
class ExistenceResult:
    problem: LongitudinalProblem
    equilibria: list
    symmetric: SymmetryCheck
    bisymmetric: SymmetryCheck
    theorem1: dict
    theorem2: dict
    alpha_s: float | None
    verdict: str
    theta_grid: np.ndarray = field(repr=False)
    ft_grid: np.ndarray = field(repr=False)
    #: f_t vanishes identically: every orientation is an equilibrium (``count`` is then None in as_dict)
    continuum: bool = False

    @property
    def count(self) -> int:
        """Number of isolated equilibria listed (0 also for a continuum; see ``continuum``)."""
        return len(self.equilibria)

    @property
    def count_positive(self) -> int:
        return sum(e.positive_thrust for e in self.equilibria)

    def as_dict(self) -> dict:
        """A JSON-ready dict (plain Python types; NaN/inf never occur in it)."""
        return _plain(self._dict())

    def _dict(self) -> dict:
        p = self.problem
        return {
            "polar": p.polar.describe() if hasattr(p.polar, "describe") else {"name": getattr(p.polar, "name", "")},
            "conditions": {"delta_deg": math.degrees(p.delta), "gamma_deg": math.degrees(p.gamma),
                           "v_r": list(map(float, p.v_r)), "a_r": list(map(float, p.a_r)),
                           "v_w": list(map(float, p.v_w)), "m": p.m, "g": p.g, "k_a": p.k_a,
                           "frame": "(P): i0 down, j0 horizontal forward; T > 0 pushes along -i"},
            "equilibria": [e.as_dict() for e in self.equilibria],
            "count": None if self.continuum else self.count,
            "count_positive_thrust": None if self.continuum else self.count_positive,
            "continuum": self.continuum,
            "symmetric": self.symmetric.holds,
            "bisymmetric": self.bisymmetric.holds,
            "symmetry_check": self.symmetric.as_dict(),
            "bisymmetry_check": self.bisymmetric.as_dict(),
            "theorem1": self.theorem1,
            "theorem2": self.theorem2,
            "alpha_s_deg": None if self.alpha_s is None else math.degrees(self.alpha_s),
            "ft_min": float(np.min(self.ft_grid)),
            "ft_max": float(np.max(self.ft_grid)),
            "verdict": self.verdict,
        }


def _plain(x):
    """numpy scalars/arrays -> Python types, recursively (strict JSON)."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return [_plain(v) for v in x.tolist()]
    if isinstance(x, np.generic):
        return x.item()
    return x


def analyse(problem: LongitudinalProblem, n_grid: int = 7200, sym_tol: float = 1e-9) -> ExistenceResult:
    """Equilibria of (P) eq. 13 with thrust and sign (eqs. 12a, 14), the premises (Properties 1-2), which
    theorem applies and whether its guarantee is met, and a one-line verdict."""
    pol = problem.polar
    if not getattr(pol, "periodic", False):
        raise ValueError(f"polar {getattr(pol, 'name', '?')!r} does not cover the whole circle of alpha; "
                         "the existence analysis needs a 360-degree polar")
    eqs = find_equilibria(problem, n_grid=n_grid)
    sym = check_symmetric(pol, tol=sym_tol)
    bis = check_bisymmetric(pol, tol=sym_tol)
    n, npos = len(eqs), sum(e.positive_thrust for e in eqs)
    d_par = abs(math.sin(problem.delta)) < 1e-12  # thrust parallel to the zero-lift line (delta = 0 or pi)
    t1i = sym.holds and d_par
    t1 = {
        "i": {"applies": bool(t1i), "premise": "symmetric (Property 1) and thrust along the zero-lift line (sin delta = 0)",
              "guarantee": "count >= 2", "met": bool(n >= 2) if t1i else None},
        "ii": {"applies": bool(bis.holds), "premise": "bisymmetric (Property 2), any delta",
               "guarantee": "count with T >= 0 >= 1", "met": bool(npos >= 1) if bis.holds else None},
    }
    cD0 = float(pol.CD(np.array(0.0)))
    cDpi = float(pol.CD(np.array(math.pi)))
    a_s = theorem2_alpha_s(pol) if sym.holds else None
    t2_applies = bool(sym.holds and cDpi > cD0 and a_s is not None)
    t2 = {"applies": t2_applies,
          "premise": "symmetric, c_D(pi) > c_D(0), and some alpha_s in (0, 90 deg) with c_L > 0 satisfies (16); any delta",
          "c_D0": cD0, "c_Dpi": cDpi,
          "alpha_s_deg": None if a_s is None else math.degrees(a_s),
          "guarantee": "count >= 1", "met": bool(n >= 1) if t2_applies else None}
    th = np.linspace(-math.pi, math.pi, 1441)
    ft = problem.f_t(th)
    continuum = n == 0 and float(np.max(np.abs(problem.f_t(np.linspace(-math.pi, math.pi, n_grid + 1))))) \
        <= 1e-10 * _force_scale(problem)
    if continuum:
        verdict = "every orientation is an equilibrium (f_t is identically 0)"
        for d in (t1["i"], t1["ii"], t2):
            if d["applies"]:
                d["met"] = True
    elif n == 0:
        const = float(np.ptp(ft)) <= 1e-12 * (1.0 + float(np.max(np.abs(ft))))
        verdict = "no equilibrium" + (f" (f_t is identically {float(np.mean(ft)):.12g})" if const else "")
    else:
        verdict = f"{n} equilibri{'um' if n == 1 else 'a'}, {npos} with positive thrust"
    guaranteed = [k for k, ok in (("Theorem 1 i)", t1["i"]["applies"]), ("Theorem 1 ii)", t1["ii"]["applies"]),
                                  ("Theorem 2", t2_applies)) if ok]
    verdict += "; guaranteed by " + ", ".join(guaranteed) if guaranteed else "; no theorem applies"
    return ExistenceResult(problem, eqs, sym, bis, t1, t2, a_s, verdict, th, ft, continuum)


# ----------------------------------------------------------------------------------------------
# the full-envelope map and the figure
# ----------------------------------------------------------------------------------------------


def equilibrium_map(polar: Polar, speeds, flight_paths, *, delta: float = 0.0, mass: float = 1.0,
                    rho: float = 1.225, area: float = 0.25, g: float = 9.80665, n_grid: int = 720) -> dict:
    """Number of equilibria (and of those with ``T >= 0``) over a grid of air speeds x flight-path angles
    (unaccelerated, no wind), from seed 000's all-branch solver through the (P) mapping (vectorised).
    Returns ``speeds``, ``flight_paths`` (rad) and ``count``, ``count_positive`` arrays ``(len(speeds), len(fp))``."""
    from .balance import solve_balance

    V, G = np.meshgrid(np.asarray(speeds, float), np.asarray(flight_paths, float), indexing="ij")
    # seed 000 view: F_req = -m g e1 (i0 down) => in (e_a, n) axes with e_a at gamma = pi/2 + fp from i0
    gam = 0.5 * math.pi + G
    e_a = np.stack([np.cos(gam), np.sin(gam)], -1)
    n_ = np.stack([-e_a[..., 1], e_a[..., 0]], -1)
    F_req = np.array([-mass * g, 0.0])
    f_par, f_perp = e_a @ F_req, n_ @ F_req
    Q = 0.5 * rho * area * V * V
    sol = solve_balance(f_par, f_perp, Q, thrust_line_polar(polar, delta), n_grid=n_grid)
    return {"speeds": V[:, 0], "flight_paths": G[0], "count": sol.n_branches,
            "count_positive": sol.positive_thrust.sum(axis=-1), "solution": sol}


def _save_atomic(fig, path) -> None:
    import os
    import tempfile
    from pathlib import Path

    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=folder)
    os.close(fd)
    try:
        fig.savefig(tmp, format=path.suffix.lstrip(".") or "png", dpi=120)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def plot_equilibrium_map(emap: dict, path, title: str = "") -> None:
    """Draw an :func:`equilibrium_map`: number of equilibria with T >= 0 (colour) and in total (numbers) over
    air speed x flight-path angle, to ``path`` (atomically)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    V, G = np.asarray(emap["speeds"]), np.degrees(np.asarray(emap["flight_paths"]))
    cp, ct = np.asarray(emap["count_positive"]), np.asarray(emap["count"])
    fig, ax = plt.subplots(figsize=(7.0, 4.0))
    m = ax.pcolormesh(G, V, cp, shading="nearest", cmap="viridis", vmin=0, vmax=max(1, int(cp.max())))
    fig.colorbar(m, ax=ax, label="equilibria with T >= 0")
    if ct.size <= 400:
        for i in range(ct.shape[0]):
            for j in range(ct.shape[1]):
                ax.text(G[j], V[i], str(int(ct[i, j])), ha="center", va="center", fontsize=6, color="w")
    ax.set_xlabel("flight-path angle [deg]")
    ax.set_ylabel("air speed [m/s]")
    ax.set_title(title or "equilibria over the envelope (numbers: all, colour: T >= 0)", fontsize=9)
    fig.tight_layout()
    try:
        _save_atomic(fig, path)
    finally:
        plt.close(fig)


def plot_ft(result: ExistenceResult, path) -> None:
    """Draw ``f_t(theta)`` ((P) eq. 17) over the circle with its zeros marked (filled: T >= 0, open: T < 0),
    to ``path`` (format from the suffix; written to a temporary file first, then renamed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.0, 3.6))
    ax.plot(np.degrees(result.theta_grid), result.ft_grid, lw=1.4, color="C0", label=r"$f_t(\theta)$ (P eq. 17)")
    ax.axhline(0.0, color="k", lw=0.6)
    for e in result.equilibria:
        ax.plot(math.degrees(e.theta), 0.0, "o", ms=7, color="C3",
                mfc="C3" if e.positive_thrust else "white", zorder=3)
    ax.plot([], [], "o", color="C3", label="equilibrium, T >= 0")
    ax.plot([], [], "o", color="C3", mfc="white", label="equilibrium, T < 0")
    ax.set_xlim(-180, 180)
    ax.set_xticks(range(-180, 181, 45))
    ax.set_xlabel(r"$\theta$ [deg]")
    ax.set_ylabel(r"$f_t$ [N]")
    name = getattr(result.problem.polar, "name", "polar")
    ax.set_title(f"{name}, delta = {math.degrees(result.problem.delta):.4g} deg: {result.verdict.split(';')[0]}",
                 fontsize=9)
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    try:
        _save_atomic(fig, path)
    finally:
        plt.close(fig)
