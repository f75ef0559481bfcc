"""The 2D force balance of seed 000 Step 6 (eqs. 21-23), solved for ALL its roots over the circle.

With the required force split along the flow (``f_par``) and along the lift direction
(``f_perp``), thrust along the chord and ``Q = q S``, the balance is (eq. 21)::

    f_par  = T cos(alpha) - Q C_D(alpha)
    f_perp = T sin(alpha) + Q C_L(alpha)

With eq. 22's required thrust components ``T_par(alpha) = f_par + Q C_D``, ``T_perp(alpha) = f_perp - Q C_L``
the thrust vector must be parallel to the chord ``(cos alpha, sin alpha)``, so the roots are the zeros of::

    g(alpha) = T_par(alpha) sin(alpha) - T_perp(alpha) cos(alpha)           (balance_residual)

and the (signed) thrust at a root is ``T = T_par cos(alpha) + T_perp sin(alpha)``. The residuals of the two
lines of eq. 21 at any alpha (``T cos - Q C_D - f_par`` and ``T sin + Q C_L - f_perp``) are exactly ``-sin(alpha) g`` and
``cos(alpha) g``, so ``|g|`` is the force
error. Eq. 23 (``T = |(T_par, T_perp)|``, ``alpha = atan2(T_perp, T_par)``) is the ``T >= 0`` half of
these roots; the other half are the reversed-thrust branches (``T < 0``). Seed 001 explains why a
360-degree polar always has several (Theorem 1: at least two for a symmetric body with thrust along
the zero-lift line); see :mod:`ifd.existence`.

:func:`solve_balance` brackets the sign changes of ``g`` on a grid over the whole circle (plus the
extrema of ``g`` found from ``g'``, to split close pairs and to catch tangent double roots) and polishes
each bracket with safeguarded Newton/bisection; it then picks one root by :data:`PICK_RULE`.
With ``branches="physical"`` and a :class:`~ifd.polar.LinearParabolicPolar` it uses a fast path
(Newton from the Cardano value, verified unique inside the polar's validity range) and falls back
to the full search for the samples that fail the verification.

Also here: the small-angle equation 29 (:func:`small_angle_alpha`), the Cardano closed form of
eqs. 38-39 (:func:`cardano_alpha_thrust`, with the corrected ``d = f_perp/(Q k_alpha)``) and the error
of each against the exact root (:func:`approximation_errors`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .frames import wrap_angle  # noqa: F401 (also part of this module's API)
from .polar import LinearParabolicPolar, Polar

#: The rule :func:`solve_balance` uses to pick one root per sample.
PICK_RULE = (
    "among the roots with T >= 0 inside the polar's validity range, the one nearest (angular distance "
    "on the circle) to alpha_prev (default 0); else among the roots with T >= 0, the one nearest to "
    "alpha_prev (then flagged valid=False); else none (branch = -1, alpha = T = NaN)"
)

#: The rule with ``prefer_valid=False``: a chosen branch (e.g. post-stall), validity only reported.
PICK_RULE_NEAREST = (
    "among the roots with T >= 0, the one nearest (angular distance on the circle) to alpha_prev, "
    "inside the polar's validity range or not (valid says which); else none"
)

#: Grid evaluations (samples x grid points) per chunk of the full search.
_CHUNK_ELEMS = 1 << 21


def _bcast(*xs):
    arrs = np.broadcast_arrays(*[np.asarray(x, dtype=float) for x in xs])
    return [np.array(a, dtype=float) for a in arrs]


def balance_residual(alpha, f_par, f_perp, Q, polar: Polar, dC_L=0.0, dC_D=0.0):
    """``g(alpha) = T_par sin(alpha) - T_perp cos(alpha)`` with eq. 22's ``T_par, T_perp``.

    Its zeros are the solutions of eq. 21; ``dC_L, dC_D`` are per-sample increments of the coefficients
    (control effects, Steps 5-9), added to ``polar.CL(alpha), polar.CD(alpha)``.
    """
    alpha = np.asarray(alpha, dtype=float)
    T_par = f_par + Q * (polar.CD(alpha) + dC_D)
    T_perp = f_perp - Q * (polar.CL(alpha) + dC_L)
    return T_par * np.sin(alpha) - T_perp * np.cos(alpha)


def balance_thrust(alpha, f_par, f_perp, Q, polar: Polar, dC_L=0.0, dC_D=0.0):
    """Signed thrust ``T = T_par cos(alpha) + T_perp sin(alpha)`` (eqs. 21-22; exact at a root of g)."""
    alpha = np.asarray(alpha, dtype=float)
    T_par = f_par + Q * (polar.CD(alpha) + dC_D)
    T_perp = f_perp - Q * (polar.CL(alpha) + dC_L)
    return T_par * np.cos(alpha) + T_perp * np.sin(alpha)


def balance_partials(alpha, f_par, f_perp, Q, C_L, C_D, dCL, dCD):
    """Partial derivatives of :func:`balance_residual` ``g = T_par sin(a) - T_perp cos(a)`` with respect to
    ``(alpha, f_par, f_perp, Q)``, given the coefficients (increments included) and their alpha-derivatives
    at ``alpha``. ``g_alpha`` polishes the roots; all four give ``alpha_dot`` by implicit differentiation
    (:mod:`ifd.inverse`, Step 7)."""
    sa, ca = np.sin(alpha), np.cos(alpha)
    T_par = f_par + Q * C_D
    T_perp = f_perp - Q * C_L
    g_a = Q * dCD * sa + T_par * ca + Q * dCL * ca + T_perp * sa
    return g_a, sa, -ca, C_D * sa + C_L * ca


def _coefficients(polar, alpha):
    """``(C_L, C_D, C_L', C_D')``: in one pass when the polar offers it (``coefficients``), else four calls."""
    f = getattr(polar, "coefficients", None)
    if f is not None:
        return f(alpha)
    return polar.CL(alpha), polar.CD(alpha), polar.dCL(alpha), polar.dCD(alpha)


def _g_dg(alpha, f_par, f_perp, Q, polar, dC_L, dC_D):
    """g, g' and the force scale (for relative tolerances) at alpha."""
    CL, CD, dCL, dCD = _coefficients(polar, alpha)
    CL = CL + dC_L
    CD = CD + dC_D
    dg, s, minus_c, _ = balance_partials(alpha, f_par, f_perp, Q, CL, CD, dCL, dCD)
    g = (f_par + Q * CD) * s + (f_perp - Q * CL) * minus_c
    scale = np.abs(f_par) + np.abs(f_perp) + Q * (np.abs(CL) + np.abs(CD)) + 1e-300
    return g, dg, scale


@dataclass(frozen=True, eq=False)
class BalanceSolution:
    """All roots of eq. 21 per sample and the one picked by :data:`PICK_RULE`.

    Per sample (shape ``...``): ``alpha, T`` of the picked root (NaN if none), ``branch`` its index into
    ``alphas`` (-1 if none), ``n_branches`` the number of roots listed, ``valid`` whether the picked root
    is inside the polar's validity range, ``converged`` whether every listed root was polished to
    tolerance, ``all_branches`` whether the list is complete (False for the fast path's samples, which
    list only the physical root). Per root (shape ``(..., K)``, sorted by alpha, NaN/False padded):
    ``alphas, thrusts, positive_thrust (T >= 0), in_validity, tangent`` (a double root where g touches 0).
    """

    alpha: np.ndarray
    T: np.ndarray
    branch: np.ndarray
    n_branches: np.ndarray
    alphas: np.ndarray
    thrusts: np.ndarray
    positive_thrust: np.ndarray
    in_validity: np.ndarray
    tangent: np.ndarray
    converged: np.ndarray
    valid: np.ndarray
    all_branches: np.ndarray
    pick_rule: str = PICK_RULE

    @property
    def found(self) -> np.ndarray:
        """True where a root was picked."""
        return self.branch >= 0


def pick_nearest_positive(sol: BalanceSolution, alpha_prev) -> BalanceSolution:
    """Re-pick every sample of a full-search solution by :data:`PICK_RULE_NEAREST`: the ``T >= 0`` root
    nearest to ``alpha_prev`` whatever the polar's validity range says (to follow a chosen branch, e.g.
    the post-stall one of a 360-degree polar)."""
    ap = np.broadcast_to(np.asarray(alpha_prev, dtype=float), sol.alpha.shape)[..., None]
    dist = np.where(sol.positive_thrust, np.abs(wrap_angle(sol.alphas - ap)), np.inf)
    k = np.argmin(dist, axis=-1)
    ok = np.isfinite(np.take_along_axis(dist, k[..., None], -1)[..., 0])
    take = lambda a: np.take_along_axis(a, k[..., None], -1)[..., 0]  # noqa: E731
    return replace(sol, alpha=np.where(ok, take(sol.alphas), np.nan), T=np.where(ok, take(sol.thrusts), np.nan),
                   branch=np.where(ok, k, -1), valid=ok & take(sol.in_validity), pick_rule=PICK_RULE_NEAREST)


# ----------------------------------------------------------------------------------------------
# full search
# ----------------------------------------------------------------------------------------------

def _polish(alpha_lo, alpha_hi, g_lo, f_par, f_perp, Q, dC_L, dC_D, polar, max_iter=100):
    """Safeguarded Newton/bisection on brackets ``[lo, hi]`` with ``g(lo) = g_lo`` (vectorised)."""
    lo, hi, glo = alpha_lo.copy(), alpha_hi.copy(), g_lo.copy()
    x = 0.5 * (lo + hi)
    done = np.zeros(x.shape, bool)
    idx = np.arange(x.size)
    for _ in range(max_iter):
        a = idx[~done]
        if a.size == 0:
            break
        xa = x[a]
        g, dg, _ = _g_dg(xa, f_par[a], f_perp[a], Q[a], polar, dC_L[a], dC_D[a])
        same = np.signbit(g) == np.signbit(glo[a])
        lo_a = np.where(same, xa, lo[a])
        hi_a = np.where(same, hi[a], xa)
        glo[a] = np.where(same, g, glo[a])
        lo[a], hi[a] = lo_a, hi_a
        with np.errstate(divide="ignore", invalid="ignore"):
            step = g / dg
        xn = xa - step
        inside = (xn >= lo_a) & (xn <= hi_a)
        tol = 1e-13 * np.maximum(1.0, np.abs(xa))
        # converged: a Newton step below tol (it may round to xa itself), a collapsed bracket, or g == 0
        fin = (np.abs(step) <= tol) | (hi_a - lo_a <= 2 * tol) | (g == 0)
        x[a] = np.where(fin, np.where(inside, xn, xa),
                        np.where(inside & (xn != lo_a) & (xn != hi_a), xn, 0.5 * (lo_a + hi_a)))
        done[a] = fin
    return x


def _extremum(lo, hi, dglo, f_par, f_perp, Q, dC_L, dC_D, polar, n_iter=42):
    """Bisection on g' inside ``[lo, hi]`` where g' changes sign (an extremum of g)."""
    lo, hi, dlo = lo.copy(), hi.copy(), dglo.copy()
    for _ in range(n_iter):
        m = 0.5 * (lo + hi)
        _, dg, _ = _g_dg(m, f_par, f_perp, Q, polar, dC_L, dC_D)
        same = np.sign(dg) == np.sign(dlo)
        lo = np.where(same, m, lo)
        dlo = np.where(same, dg, dlo)
        hi = np.where(same, hi, m)
    return 0.5 * (lo + hi)


def _grid(polar: Polar, n_grid: int, lo: float = -math.pi, hi: float = math.pi):
    """Grid over the circle and the polar's part of g and g' on it.

    ``g = u sin - w cos + Q H`` and ``g' = u cos + w sin + Q H'`` with per-sample ``u = f_par + Q dC_D``,
    ``w = f_perp - Q dC_L`` and the grid rows ``H = C_D sin + C_L cos``, ``H' = C_D' sin + C_D cos + C_L' cos
    - C_L sin``: both are (m, 3) @ (3, N) products.
    """
    A = np.linspace(lo, hi, n_grid + 1)
    sA, cA = np.sin(A), np.cos(A)
    CL, CD, dCL, dCD = _coefficients(polar, A)
    H = CD * sA + CL * cA
    dH = dCD * sA + CD * cA + dCL * cA - CL * sA
    closed = bool(polar.periodic and lo == -math.pi and hi == math.pi)
    if closed:  # alpha = pi and -pi are the same point: make the last node the first one
        sA[-1], cA[-1], H[-1], dH[-1] = sA[0], cA[0], H[0], dH[0]
    return A, np.stack([sA, -cA, H]), np.stack([cA, sA, dH]), closed


def _search_chunk(fp, fq, Q, dL, dD, polar, grid, tangent_tol):
    """All roots for one chunk of samples: returns flat (sample, alpha, tangent) lists."""
    A, MG, MD, closed = grid
    h = A[1] - A[0]
    u = fp + Q * dD
    w = fq - Q * dL
    G = np.stack([u, w, Q], axis=1) @ MG
    dG = np.stack([u, w, Q], axis=1) @ MD
    g0, g1 = G[:, :-1], G[:, 1:]
    d0, d1 = dG[:, :-1], dG[:, 1:]
    sb = np.signbit(G)
    db = np.signbit(dG)
    # (a) sign changes (a zero on a node counts as positive; the bracket then ends or starts on it)
    sc = sb[:, :-1] != sb[:, 1:]
    if not closed:
        # the last node of an open range (alpha = pi of a non-periodic circle): a zero exactly there is a root
        sc_end = G[:, -1] == 0
    else:
        sc_end = np.zeros(G.shape[0], bool)
    # (b) same-sign intervals where g' changes sign and g first heads towards zero: maybe two close
    # roots or a tangent root
    ext = (~sc) & (db[:, :-1] != db[:, 1:]) & (db[:, :-1] != sb[:, :-1])
    if ext.any():
        # cubic Hermite estimate of the extremum; keep only intervals where it comes near zero
        i_s, i_j = np.nonzero(ext)
        G0, G1, D0, D1 = g0[i_s, i_j], g1[i_s, i_j], d0[i_s, i_j] * h, d1[i_s, i_j] * h
        t = np.linspace(0.1, 0.9, 9)[None, :]
        t2, t3 = t * t, t * t * t
        p = ((2 * t3 - 3 * t2 + 1) * G0[:, None] + (t3 - 2 * t2 + t) * D0[:, None]
             + (-2 * t3 + 3 * t2) * G1[:, None] + (t3 - t2) * D1[:, None])
        near = (np.sign(G0)[:, None] * p).min(axis=1) <= 0.1 * np.minimum(np.abs(G0), np.abs(G1))
        i_s, i_j = i_s[near], i_j[near]
    else:
        i_s = i_j = np.zeros(0, int)

    samp, alphas, tang = [], [], []
    # polish the plain brackets
    b_s, b_j = np.nonzero(sc)
    lo_list = [A[b_j]]
    hi_list = [A[b_j + 1]]
    glo_list = [g0[b_s, b_j]]
    s_list = [b_s]
    if i_s.size:
        lo_e, hi_e = A[i_j], A[i_j + 1]
        xe = _extremum(lo_e, hi_e, d0[i_s, i_j], fp[i_s], fq[i_s], Q[i_s], dL[i_s], dD[i_s], polar)
        ge, _, scale = _g_dg(xe, fp[i_s], fq[i_s], Q[i_s], polar, dL[i_s], dD[i_s])
        G0 = g0[i_s, i_j]
        cross = (ge == 0) | (np.sign(ge) != np.sign(G0))
        # two roots: [lo, xe] and [xe, hi]
        c_s = i_s[cross]
        lo_list += [lo_e[cross], xe[cross]]
        hi_list += [xe[cross], hi_e[cross]]
        glo_list += [G0[cross], ge[cross]]
        s_list += [c_s, c_s]
        touch = (~cross) & (np.abs(ge) <= tangent_tol * scale)
        samp.append(i_s[touch])
        alphas.append(xe[touch])
        tang.append(np.ones(int(touch.sum()), bool))
    lo = np.concatenate(lo_list)
    hi = np.concatenate(hi_list)
    glo = np.concatenate(glo_list)
    ss = np.concatenate(s_list)
    if ss.size:
        xr = _polish(lo, hi, glo, fp[ss], fq[ss], Q[ss], dL[ss], dD[ss], polar)
        samp.append(ss)
        alphas.append(xr)
        tang.append(np.zeros(ss.size, bool))
    e_s = np.nonzero(sc_end)[0]
    if e_s.size:
        samp.append(e_s)
        alphas.append(np.full(e_s.size, A[-1]))
        tang.append(np.zeros(e_s.size, bool))
    if not samp:
        return np.zeros(0, int), np.zeros(0), np.zeros(0, bool)
    return np.concatenate(samp), np.concatenate(alphas), np.concatenate(tang)


def _full_search(fp, fq, Q, dL, dD, polar, n_grid, tangent_tol, lo=-math.pi, hi=math.pi):
    """Flat arrays of (sample index, alpha, tangent) for all samples, chunked. ``n_grid`` intervals per full
    circle; a range ``[lo, hi]`` narrower than the circle gets the same spacing."""
    n = fp.size
    if lo != -math.pi or hi != math.pi:
        n_grid = max(8, int(math.ceil(n_grid * (hi - lo) / (2.0 * math.pi))))
    grid = _grid(polar, n_grid, lo, hi)
    chunk = max(1, _CHUNK_ELEMS // (n_grid + 1))
    S, Al, Tg = [], [], []
    for start in range(0, n, chunk):
        sl = slice(start, min(n, start + chunk))
        s, a, t = _search_chunk(fp[sl], fq[sl], Q[sl], dL[sl], dD[sl], polar, grid, tangent_tol)
        S.append(s + start)
        Al.append(a)
        Tg.append(t)
    return np.concatenate(S), np.concatenate(Al), np.concatenate(Tg)


def _pack(n, samp, alph, tang, fp, fq, Q, dL, dD, polar, alpha_prev):
    """Sort, deduplicate and pad the flat root lists; evaluate thrust, validity, convergence; pick."""
    alph = wrap_angle(alph)
    order = np.lexsort((alph, samp))
    samp, alph, tang = samp[order], alph[order], tang[order]
    # merge duplicates (the same root reached from two brackets, e.g. a zero on a shared node)
    if samp.size > 1:
        dup = np.zeros(samp.size, bool)
        dup[1:] = (samp[1:] == samp[:-1]) & (np.abs(alph[1:] - alph[:-1]) < 1e-10)
        samp, alph, tang = samp[~dup], alph[~dup], tang[~dup]
    counts = np.bincount(samp, minlength=n)
    K = max(1, int(counts.max()) if counts.size else 1)
    first = np.zeros(n + 1, int)
    np.cumsum(counts, out=first[1:])
    col = np.arange(samp.size) - first[samp]
    alphas = np.full((n, K), np.nan)
    thrusts = np.full((n, K), np.nan)
    tangent = np.zeros((n, K), bool)
    conv = np.zeros((n, K), bool)
    alphas[samp, col] = alph
    tangent[samp, col] = tang
    if samp.size:
        a = alph
        g, _, scale = _g_dg(a, fp[samp], fq[samp], Q[samp], polar, dL[samp], dD[samp])
        thrusts[samp, col] = balance_thrust(a, fp[samp], fq[samp], Q[samp], polar, dL[samp], dD[samp])
        conv[samp, col] = np.abs(g) <= 1e-10 * scale
    has = ~np.isnan(alphas)
    positive = has & (thrusts >= 0)
    valid = np.zeros((n, K), bool)
    valid[has] = polar.in_validity(alphas[has])
    return _pick(alphas, thrusts, positive, valid, tangent, counts, conv, has, alpha_prev,
                 np.ones(n, bool))


def _pick(alphas, thrusts, positive, valid, tangent, counts, conv, has, alpha_prev, complete):
    n, K = alphas.shape
    dist = np.abs(wrap_angle(alphas - alpha_prev[:, None]))
    d1 = np.where(positive & valid, dist, np.inf)
    d2 = np.where(positive, dist, np.inf)
    b1, b2 = np.argmin(d1, axis=1), np.argmin(d2, axis=1)
    r = np.arange(n)
    ok1 = np.isfinite(d1[r, b1])
    ok2 = np.isfinite(d2[r, b2])
    branch = np.where(ok1, b1, np.where(ok2, b2, -1))
    bb = np.maximum(branch, 0)
    alpha = np.where(branch >= 0, alphas[r, bb], np.nan)
    T = np.where(branch >= 0, thrusts[r, bb], np.nan)
    converged = np.all(conv | ~has, axis=1)
    return dict(alpha=alpha, T=T, branch=branch, n_branches=counts, alphas=alphas, thrusts=thrusts,
                positive_thrust=positive, in_validity=valid, tangent=tangent, converged=converged,
                valid=ok1, all_branches=complete)


# ----------------------------------------------------------------------------------------------
# fast path for the linear-parabolic polar
# ----------------------------------------------------------------------------------------------

def _cubic_root(p, d):
    """The real root of ``alpha^3 + p alpha = d`` for p > 0 (Cardano, cancellation-free form)."""
    sq = np.sqrt((0.5 * d) ** 2 + (p / 3.0) ** 3)
    s = np.cbrt(0.5 * np.abs(d) + sq)  # cube root of the larger-magnitude term (sign handled below)
    t = (p / 3.0) / s
    # alpha = s + t' with s^3 + t'^3 = |d|, s t' = -p/3  =>  alpha = |d| / (s^2 + p/3 + t^2)
    return np.sign(d) * np.abs(d) / (s * s + p / 3.0 + t * t)


def _fast_physical(fp, fq, Q, dL, dD, polar: LinearParabolicPolar, n_newton=3, chunk=1 << 14):
    """Newton from the small-angle cubic, verified to be the unique root inside the validity range.

    Returns (alpha, T, ok). ``ok`` holds where: after ``n_newton`` Newton steps the residual at the returned
    alpha is ``|g| <= 1e-10`` x force scale, the root is inside ``alpha_valid`` with ``T >= 0``, and a lower
    bound of ``g'`` over the whole validity range is positive (so no other root lies inside it, and the pick
    rule must select this one whatever alpha_prev is). Processed in cache-sized chunks.
    """
    n = fp.size
    x_out = np.empty(n)
    T_out = np.empty(n)
    ok_out = np.empty(n, bool)
    a, k = float(polar.CL_alpha), float(polar.k_alpha)
    lo, hi = polar.alpha_valid
    bounded = -0.5 * math.pi < lo and hi < 0.5 * math.pi and k >= 0
    if bounded:
        cmin = min(math.cos(lo), math.cos(hi))
        smax = max(abs(math.sin(lo)), abs(math.sin(hi)))
        amax = max(abs(lo), abs(hi))
    for st in range(0, n, chunk):
        sl = slice(st, min(n, st + chunk))
        f_par, f_perp, q = fp[sl], fq[sl], Q[sl]
        A = f_par + q * (polar.CD0 + dD[sl])  # T_par = A + Qk x^2
        Bc = f_perp - q * (polar.CL0 + dL[sl])  # T_perp = Bc - Qa x
        Qa, Qk = q * a, q * k
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            # small-angle cubic with f_par and CL0: Qk x^3 + (A + Qa) x = Bc
            P = A + Qa
            x = _cubic_root(P / Qk, Bc / Qk) if k > 0 else Bc / P
            x[~(P > 0) | ~np.isfinite(x)] = 0.0
            np.clip(x, -1.0, 1.0, out=x)
            for it in range(n_newton + 1):
                s, c = np.sin(x), np.cos(x)
                T_par = A + Qk * x * x
                T_perp = Bc - Qa * x
                g = T_par * s - T_perp * c
                if it == n_newton:
                    break
                dg = (2.0 * Qk * x + T_perp) * s + (T_par + Qa) * c
                x = x - g / dg
        T = T_par * c + T_perp * s
        scale = np.abs(f_par) + np.abs(f_perp) + np.abs(q * (polar.CL0 + dL[sl]) + Qa * x) + np.abs(T_par - f_par)
        ok = (np.abs(g) <= 1e-10 * scale) & (x >= lo - 1e-12) & (x <= hi + 1e-12) & (T >= 0)
        if bounded:
            P0 = A + Qa
            lb = cmin * P0 - smax * (np.abs(Bc) + np.abs(Qa) * amax)
            ok &= (P0 > 0) & (lb > 0)
        else:
            ok[:] = False
        x_out[sl], T_out[sl], ok_out[sl] = x, T, ok
    return x_out, T_out, ok_out


# ----------------------------------------------------------------------------------------------
# public solver
# ----------------------------------------------------------------------------------------------

def _empty(n: int, K: int = 1) -> dict:
    return dict(alpha=np.full(n, np.nan), T=np.full(n, np.nan), branch=np.full(n, -1), n_branches=np.zeros(n, int),
                alphas=np.full((n, K), np.nan), thrusts=np.full((n, K), np.nan),
                positive_thrust=np.zeros((n, K), bool), in_validity=np.zeros((n, K), bool),
                tangent=np.zeros((n, K), bool), converged=np.zeros(n, bool), valid=np.zeros(n, bool),
                all_branches=np.zeros(n, bool))


def _merge(out: dict, idx: np.ndarray, sub: dict) -> None:
    """Write the per-sample results ``sub`` into rows ``idx`` of ``out``, widening the root lists if needed."""
    K_out, K_sub = out["alphas"].shape[1], sub["alphas"].shape[1]
    if K_sub > K_out:
        for key in ("alphas", "thrusts", "positive_thrust", "in_validity", "tangent"):
            v = out[key]
            pad = np.full((v.shape[0], K_sub - K_out), np.nan if v.dtype.kind == "f" else False, dtype=v.dtype)
            out[key] = np.concatenate([v, pad], axis=1)
    for key, v in sub.items():
        if v.ndim == 2:
            out[key][idx, : v.shape[1]] = v
        else:
            out[key][idx] = v


def solve_balance(f_par, f_perp, Q, polar: Polar, *, dC_L=0.0, dC_D=0.0, alpha_prev=None,
                  branches: str = "all", n_grid: int = 720, tangent_tol: float = 1e-10,
                  prefer_valid: bool = True) -> BalanceSolution:
    """All solutions ``(alpha, T)`` of eq. 21 over alpha in (-pi, pi], and the physical one.

    Parameters broadcast against each other (any leading shape). ``Q = q S`` [N]. ``alpha_prev``
    (default 0) steers the pick (:data:`PICK_RULE`): positive thrust and within ``polar.alpha_valid``,
    nearest to ``alpha_prev``; else positive thrust nearest to ``alpha_prev`` (``valid = False``); else none.

    ``branches="all"``: grid of ``n_grid`` intervals over the circle; every sign change of
    ``g = T_par sin(alpha) - T_perp cos(alpha)`` (:func:`balance_residual`) is polished by safeguarded
    Newton/bisection to ~1e-13 rad; intervals where ``g'`` changes sign and ``g`` comes near zero are
    split at the extremum of ``g`` (close root pairs) and an extremum with ``|g| <= tangent_tol`` x
    force scale is listed as a tangent (double) root. Roots closer than the grid spacing to a third
    one may be missed; ``n_grid`` raises the resolution.

    ``branches="physical"`` gives the same pick with less work: (1) for a
    :class:`~ifd.polar.LinearParabolicPolar`, Newton from the small-angle cubic (eq. 38 generalised to
    ``f_par`` and ``C_L0``) and a proof that it is the only root inside the validity range (a lower bound of
    g' there is > 0); (2) for the remaining samples (and any other polar) the search on the validity range
    only, which decides tier 1 of the pick rule; (3) the samples without a T >= 0 root there get the full
    search of the circle. Samples settled by (1) or (2) list only the roots they found
    (``all_branches = False``).

    ``prefer_valid=False`` picks by :data:`PICK_RULE_NEAREST` instead (always the full search): the
    positive-thrust root nearest to ``alpha_prev`` even outside the validity range, to follow a chosen branch.
    """
    if branches not in ("all", "physical"):
        raise ValueError(f"branches must be 'all' or 'physical', got {branches!r}")
    if not prefer_valid:
        full = solve_balance(f_par, f_perp, Q, polar, dC_L=dC_L, dC_D=dC_D, alpha_prev=alpha_prev,
                             n_grid=n_grid, tangent_tol=tangent_tol)
        return pick_nearest_positive(full, 0.0 if alpha_prev is None else alpha_prev)
    ap = 0.0 if alpha_prev is None else alpha_prev
    fp, fq, Qa, dL, dD, apa = _bcast(f_par, f_perp, Q, dC_L, dC_D, ap)
    shape = fp.shape
    fp, fq, Qa, dL, dD, apa = (x.reshape(-1) for x in (fp, fq, Qa, dL, dD, apa))
    n = fp.size
    if n == 0:
        z = np.zeros(shape)
        zk = np.zeros(shape + (1,))
        return BalanceSolution(z, z, z.astype(int), z.astype(int), zk, zk, zk.astype(bool), zk.astype(bool),
                               zk.astype(bool), z.astype(bool), z.astype(bool), z.astype(bool))
    bad = ~(np.isfinite(fp) & np.isfinite(fq) & np.isfinite(Qa) & np.isfinite(dL) & np.isfinite(dD))
    if np.any(Qa[~bad] < 0):
        raise ValueError("dynamic pressure times area Q must be >= 0")
    # non-finite inputs give no root (NaN), never a crash
    fp, fq, Qa, dL, dD = (np.where(bad, 0.0, x) for x in (fp, fq, Qa, dL, dD))
    apa = np.where(np.isfinite(apa), apa, 0.0)

    if branches == "physical":
        out = _empty(n)
        todo = np.nonzero(~bad)[0]
        if isinstance(polar, LinearParabolicPolar) and todo.size:
            x, T, ok = _fast_physical(fp[todo], fq[todo], Qa[todo], dL[todo], dD[todo], polar)
            idx = todo[ok]
            out["alpha"][idx], out["T"][idx], out["branch"][idx] = x[ok], T[ok], 0
            out["n_branches"][idx] = 1
            out["alphas"][idx, 0], out["thrusts"][idx, 0] = x[ok], T[ok]
            for key in ("positive_thrust", "in_validity"):
                out[key][idx, 0] = True
            out["converged"][idx] = out["valid"][idx] = True
            todo = todo[~ok]
        lo, hi = (max(-math.pi, float(polar.alpha_valid[0])), min(math.pi, float(polar.alpha_valid[1])))
        if todo.size and lo < hi and (lo > -math.pi or hi < math.pi):
            # tier 1 of the pick rule only concerns roots inside the validity range: search there first
            s, a, t = _full_search(fp[todo], fq[todo], Qa[todo], dL[todo], dD[todo], polar, n_grid, tangent_tol,
                                   lo, hi)
            sub = _pack(todo.size, s, a, t, fp[todo], fq[todo], Qa[todo], dL[todo], dD[todo], polar, apa[todo])
            good = sub["valid"]
            sub["all_branches"][:] = False
            _merge(out, todo[good], {k: v[good] for k, v in sub.items()})
            todo = todo[~good]
        if todo.size:
            s, a, t = _full_search(fp[todo], fq[todo], Qa[todo], dL[todo], dD[todo], polar, n_grid, tangent_tol)
            _merge(out, todo, _pack(todo.size, s, a, t, fp[todo], fq[todo], Qa[todo], dL[todo], dD[todo], polar,
                                    apa[todo]))
    else:
        s, a, t = _full_search(fp, fq, Qa, dL, dD, polar, n_grid, tangent_tol)
        out = _pack(n, s, a, t, fp, fq, Qa, dL, dD, polar, apa)

    if bad.any():
        out["alpha"][bad] = np.nan
        out["T"][bad] = np.nan
        out["branch"][bad] = -1
        out["n_branches"][bad] = 0
        out["alphas"][bad] = np.nan
        out["thrusts"][bad] = np.nan
        for key in ("positive_thrust", "in_validity", "tangent"):
            out[key][bad] = False
        out["converged"][bad] = False
        out["valid"][bad] = False
    K = out["alphas"].shape[1]
    res = {k: (v.reshape(shape + (K,)) if v.ndim == 2 else v.reshape(shape)) for k, v in out.items()}
    return BalanceSolution(**res)


# ----------------------------------------------------------------------------------------------
# small-angle approximations (Sec. III-C and IV-A)
# ----------------------------------------------------------------------------------------------

def small_angle_alpha(f_par, f_perp, Q, CL_alpha, CD0, k_alpha, *, n_iter: int = 30):
    """Eq. 29 solved exactly: ``tan(alpha) = (f_perp - Q a alpha) / (f_par + Q (CD0 + k alpha^2))``.

    Written as ``h(alpha) = (f_par + Q(CD0 + k alpha^2)) sin(alpha) - (f_perp - Q a alpha) cos(alpha) = 0``
    (eq. 29 times the denominator and cos(alpha)) and solved by Newton from the small-angle cubic,
    vectorised. Eq. 29 is the exact balance (eq. 21) of the linear-parabolic polar; its error against a
    real polar is that of the polar. The root returned is the one on the T_par > 0 side near zero;
    NaN where Newton did not converge.
    """
    fp, fq, Qa = _bcast(f_par, f_perp, Q)
    a, c0, k = float(CL_alpha), float(CD0), float(k_alpha)
    with np.errstate(divide="ignore", invalid="ignore"):
        P = c0 + a + fp / Qa
        x = np.where(P > 0, _cubic_root(P / k, (fq / Qa) / k) if k > 0 else (fq / Qa) / P, 0.0)
    x = np.where(np.isfinite(x), np.clip(x, -1.0, 1.0), 0.0)
    for _ in range(n_iter):
        s, c = np.sin(x), np.cos(x)
        T_par = fp + Qa * (c0 + k * x * x)
        T_perp = fq - Qa * a * x
        h = T_par * s - T_perp * c
        dh = Qa * 2.0 * k * x * s + T_par * c + Qa * a * c + T_perp * s
        with np.errstate(divide="ignore", invalid="ignore"):
            step = h / dh
        x = x - np.where(np.isfinite(step), step, 0.0)
    s, c = np.sin(x), np.cos(x)
    h = (fp + Qa * (c0 + k * x * x)) * s - (fq - Qa * a * x) * c
    scale = np.abs(fp) + np.abs(fq) + Qa * (abs(c0) + abs(a * x) + k * x * x) + 1e-300
    return np.where(np.abs(h) <= 1e-10 * scale, x, np.nan)


def cardano_alpha_thrust(f_perp, Q, a, CD0, k_alpha):
    """Eqs. 38-39: ``k_alpha alpha^3 + (CD0 + a) alpha = f_perp/Q`` by Cardano, ``T = Q(CD0 + k_alpha alpha^2)/cos``.

    ``p = (CD0 + a)/k_alpha``, ``d = f_perp/(Q k_alpha)`` -- the CORRECTED d (the seed prints
    ``d = f_perp/(Q k)``, which does not solve eq. 38; CONVENTIONS.md "Known defects").
    ``Delta = (d/2)^2 + (p/3)^3``, ``u_pm = d/2 +- sqrt(Delta)``, ``alpha = cbrt(u_+) + cbrt(u_-)``, evaluated
    in the algebraically equal form ``d / (s^2 + p/3 + t^2)`` (``s = cbrt(u_+)``, ``t = -cbrt(u_-)``)
    that has no cancellation for small ``d``. Premises of Sec. IV-A: ``f_par = 0``, ``k_alpha > 0``,
    ``CD0 + a > 0``. With ``k_alpha = 0`` the cubic is linear and ``alpha = f_perp/(Q (CD0 + a))``.
    """
    fq, Qa = _bcast(f_perp, Q)
    a, CD0, k = float(a), float(CD0), float(k_alpha)
    if not CD0 + a > 0 or k < 0:
        raise ValueError(f"Cardano (eq. 38) needs CD0 + a > 0 and k_alpha >= 0, got CD0 + a = {CD0 + a}, k_alpha = {k}")
    with np.errstate(divide="ignore", invalid="ignore"):
        if k > 0:
            alpha = _cubic_root((CD0 + a) / k, fq / (Qa * k))
        else:
            alpha = fq / (Qa * (CD0 + a))
    T = Qa * (CD0 + k * alpha * alpha) / np.cos(alpha)
    return alpha, T


def cardano_alpha_seed_printed_d(f_perp, Q, a, CD0, k_alpha, k):
    """Eq. 38's Cardano formula with the d AS PRINTED in the seed, ``d = f_perp/(Q k)`` (a defect, kept
    only to show the difference it makes): returns the alpha that formula gives."""
    fq, Qa = _bcast(f_perp, Q)
    p = (CD0 + a) / k_alpha
    d = fq / (Qa * k)
    return _cubic_root(p, d)


@dataclass(frozen=True, eq=False)
class ApproximationErrors:
    """The exact root (full solver) and the two approximations, with their errors (approx - exact)."""

    alpha_exact: np.ndarray
    T_exact: np.ndarray
    alpha_eq29: np.ndarray
    T_eq29: np.ndarray
    alpha_cardano: np.ndarray
    T_cardano: np.ndarray
    err_alpha_eq29: np.ndarray
    err_T_eq29: np.ndarray
    err_alpha_cardano: np.ndarray
    err_T_cardano: np.ndarray
    CL_alpha: float
    CD0: float
    k_alpha: float


def small_angle_coefficients(polar: Polar, h: float = 1e-4) -> tuple[float, float, float]:
    """``(CL_alpha, CD0, k_alpha)`` of the small-angle law for a polar: its own for a linear-parabolic
    polar, else ``C_L'(0)``, ``C_D(0)``, ``C_D''(0)/2`` (central difference of ``C_D'``)."""
    if isinstance(polar, LinearParabolicPolar):
        return polar.CL_alpha, polar.CD0, polar.k_alpha
    a = float(polar.dCL(np.array(0.0)))
    c0 = float(polar.CD(np.array(0.0)))
    k = float((polar.dCD(np.array(h)) - polar.dCD(np.array(-h))) / (4.0 * h))
    return a, c0, k


def approximation_errors(f_par, f_perp, Q, polar: Polar, *, alpha_prev=None) -> ApproximationErrors:
    """Error of eq. 29 (exact solution of the small-angle polar) and of Cardano (eqs. 38-39) against
    the exact root of eq. 21 for ``polar`` (picked by :func:`solve_balance`). Cardano's premise is
    ``f_par = 0``; it is NaN where ``f_par != 0``. The small-angle coefficients come from
    :func:`small_angle_coefficients`."""
    fp, fq, Qa = _bcast(f_par, f_perp, Q)
    a, c0, k = small_angle_coefficients(polar)
    sol = solve_balance(fp, fq, Qa, polar, alpha_prev=alpha_prev)
    al29 = small_angle_alpha(fp, fq, Qa, a, c0, k)
    T29 = (fp + Qa * (c0 + k * al29**2)) * np.cos(al29) + (fq - Qa * a * al29) * np.sin(al29)
    alc, Tc = cardano_alpha_thrust(fq, Qa, a, c0, k)
    alc = np.where(fp == 0, alc, np.nan)
    Tc = np.where(fp == 0, Tc, np.nan)
    return ApproximationErrors(sol.alpha, sol.T, al29, T29, alc, Tc, al29 - sol.alpha, T29 - sol.T,
                               alc - sol.alpha, Tc - sol.T, a, c0, k)
