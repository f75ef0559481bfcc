"""The angular velocity and acceleration of the exact attitude along a path, from the attitude history.

The exact attitude of sample ``i`` is the closed-form IFD's turned by a small correction,
``R_exact = R_IFD E`` (``E = R_IFD^T R_exact``, the model-form error as a rotation). Then (Franchi and Gabellieri,
"Geometric Inverse Flight Dynamics on SO(3) and Application to Tethered Fixed-Wing Aircraft", arXiv 2602.17166,
eq. 24 is ``omega_B = vee(R^T R_dot)``)::

    omega_exact     = E^T omega_IFD + vee(E^T E_dot)
    omega_dot_exact = E_dot^T omega_IFD + E^T omega_dot_IFD + d/dt vee(E^T E_dot)

so the IFD's rates keep whatever it computed them with (the jets of the jerk and snap columns when given,
``np.gradient`` otherwise) and only the small correction is differenced: the three-point (quadratic) derivative,
central inside, one-sided at the two ends of the path, on any spacing. ``E_dot`` at ``i`` reads the samples
``i +- 1``; the rate of ``vee(E^T E_dot)`` reads ``i +- 2``.

The error of those differences is estimated by Richardson's rule: the same central difference on the samples
``i +- 2`` (twice the step) minus the one on ``i +- 1``, over 3 (the error of a second-order difference goes as
the step squared), where both exist.
"""
from __future__ import annotations

import numpy as np

from ifd.numerics.frames import vee


def stencil(i: int, n: int, wide: bool = False) -> tuple[int, int, int] | None:
    """The three samples the derivative at ``i`` of ``n`` reads (``wide``: twice the step; None where there are
    not enough samples)."""
    s = 2 if wide else 1
    if n < 2 * s + 1:
        return None
    if i - s >= 0 and i + s < n:
        return (i - s, i, i + s)
    if wide:
        return None  # the error estimate is made where the central difference exists
    return (i, i + 1, i + 2) if i == 0 else (i - 2, i - 1, i)


def weights(t: tuple, at: float) -> tuple[float, float, float]:
    """The weights of the derivative at ``at`` of the quadratic through three samples at times ``t``."""
    t0, t1, t2 = t
    return (((at - t1) + (at - t2)) / ((t0 - t1) * (t0 - t2)), ((at - t0) + (at - t2)) / ((t1 - t0) * (t1 - t2)),
            ((at - t0) + (at - t1)) / ((t2 - t0) * (t2 - t1)))


def _derivative_at(t, y, idx: tuple, i: int):
    """The derivative at sample ``i`` of the quadratic through the samples ``idx``: times ``t[k]`` (floats),
    values ``y(k)`` (arrays)."""
    a, b, c = idx
    w0, w1, w2 = weights((t[a], t[b], t[c]), t[i])
    return w0 * y(a) + w1 * y(b) + w2 * y(c)


def correction_rate(t, E: dict, i: int, n: int, wide: bool = False, memo: dict | None = None):
    """``(E_dot_i, vee(E_i^T E_dot_i))``; ``t`` and ``E`` indexed by sample number (dicts or arrays; ``t`` of
    floats); ``memo``: the answers already computed on the same ``E`` (keyed by the stencil, so the same whatever
    ``n``)."""
    idx = stencil(i, n, wide)
    key = (i, idx)
    if memo is not None:
        hit = memo.get(key)
        if hit is not None:
            return hit
    Ed = _derivative_at(t, E.__getitem__, idx, i)
    out = Ed, vee(E[i].T @ Ed)  # vee takes the skew-symmetric part
    if memo is not None:
        memo[key] = out
    return out


def exact_rates(t, E: dict, omega_ifd: np.ndarray, omega_dot_ifd: np.ndarray, i: int, n: int,
                memo: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(omega_B, omega_dot_B)`` of the exact attitude at sample ``i`` (the module's formulas) from the IFD's
    ``omega_ifd`` and ``omega_dot_ifd`` at ``i``."""
    Ed, dw = correction_rate(t, E, i, n, memo=memo)
    dw_dot = _derivative_at(t, lambda k: correction_rate(t, E, k, n, memo=memo)[1], stencil(i, n), i)
    E_T = E[i].T
    omega = E_T @ omega_ifd + dw
    omega_dot = Ed.T @ omega_ifd + E_T @ omega_dot_ifd + dw_dot
    return omega, omega_dot


def richardson_error(t, E: dict, i: int, n: int, memo: dict | None = None) -> tuple[float, float]:
    """Richardson's estimate of the differencing error of ``vee(E^T E_dot)`` [rad/s] and of its rate [rad/s^2] at
    ``i`` (NaN where the wide stencil does not exist)."""
    idw = stencil(i, n, True)
    if idw is None:
        return float("nan"), float("nan")
    _, narrow = correction_rate(t, E, i, n, memo=memo)
    _, broad = correction_rate(t, E, i, n, wide=True, memo=memo)
    e_omega = float(np.abs(broad - narrow).max()) / 3.0
    if i - 4 < 0 or i + 4 >= n:  # the wide rate of the wide correction reads i +- 4
        return e_omega, float("nan")
    d_n = _derivative_at(t, lambda k: correction_rate(t, E, k, n, memo=memo)[1], stencil(i, n), i)
    d_w = _derivative_at(t, lambda k: correction_rate(t, E, k, n, wide=True, memo=memo)[1], idw, i)
    return e_omega, float(np.abs(d_w - d_n).max()) / 3.0


def forget(memo: dict, before: int) -> None:
    """Drop the memo's answers that read a sample before ``before``."""
    for key in [k for k in memo if k[1][0] < before]:
        del memo[key]
