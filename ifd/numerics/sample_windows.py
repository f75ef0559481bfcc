"""Windows of samples: a computation that is pointwise in the sample except for second-order central differences
over the samples (``np.gradient`` with ``edge_order=2``) gives, run window by window, the same numbers bit for bit
as one run over all the samples -- when each window carries enough context rows and sees the same spacing rule.

Used by :func:`ifd.inverse.invert.invert` (windows of :data:`WINDOW_ROWS` samples keep its ~100 passes over the arrays in
the processor's cache: the cost of a long trajectory is memory traffic, not arithmetic) and by ``ifd trajectory``'s
streamed CSV (:mod:`ifd.cli.trajectory_stream`, windows of a file too large for memory).

Context (:data:`STENCIL`): ``omega_B`` from ``dR/dt`` needs the neighbours ``i +- 1``, ``omega_dot_B`` from
``d omega_B / dt`` ``i +- 2``, the wind's and the external force's first and second rates when differentiated
``i +- 1`` and ``i +- 2``; next to the ends of the whole, ``np.gradient``'s one-sided second-order formula reaches
one sample further inward. A row whose window holds three samples on each side of it (or reaches the end of the
whole) is therefore computed exactly as in the whole; a window's context rows are computed and dropped.

The spacing rule: for exactly equal time steps ``np.gradient`` switches to its uniform-spacing formula (the same
derivative, other rounding). A window whose steps are all equal while the whole's are not (a stretch of equally
spaced samples in an irregular trajectory) gets one extra sample beyond its context rows (a copy of its edge row,
1.5 steps further out): the window is then irregular like the whole, and the rows it keeps do not see the extra.

Where the controls change lift or drag (``CL_de`` or ``CD_de`` non-zero: the models identified from JSBSim
aircraft) and the rates are differenced from the attitude (no jerk column, or jerk without snap), Steps 5-9 are
iterated and each pass differences the attitude the pass before left: a sample's answer reaches one stencil
farther with every pass. Each sample comes to rest on its own (:func:`ifd.inverse.core.steps_5_to_9`), so it
depends on the samples within ``STENCIL * (max_iter + 1)`` of it only, and windows with that much context give
the whole's numbers bit for bit too (:func:`ifd.inverse.invert.window_context`).
"""
from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass
from typing import Callable, Iterator

import numpy as np

#: Samples on each side that a row's outputs depend on (see the module docstring).
STENCIL = 3
#: Samples per window of the in-memory inversion: small enough that its working set (~2.7 KB a sample) stays in
#: the processor's caches, large enough that the ~1300 numpy calls of a window cost little against its arithmetic.
#: 8192 was the fastest of 4096-32768 on 1e6 helix samples (``scripts/bench_ifd.py`` times one window of all beside).
WINDOW_ROWS = 8_192


def uniform_spacing(t: np.ndarray) -> bool:
    """``np.gradient``'s own test for a uniform spacing: every step equal to the first."""
    d = np.diff(t)
    return bool(d.size) and bool((d == d[0]).all())


def extra_sample(t_win: np.ndarray, first: bool, last: bool, whole_uniform: Callable[[], bool]) -> tuple[int, float]:
    """The spacing rule for a window with times ``t_win`` (``first``/``last``: it reaches the whole's start/end):
    ``(0, nan)`` when it needs no extra sample, else ``(side, t)``: ``+1`` after its end, ``-1`` before its start,
    at time ``t``. ``whole_uniform()`` is asked only when the window itself is uniform."""
    if (first and last) or t_win.size < 2 or not uniform_spacing(t_win) or whole_uniform():
        return 0, float("nan")
    if first:  # the window's end is context here
        return 1, float(t_win[-1] + 1.5 * (t_win[-1] - t_win[-2]))
    return -1, float(t_win[0] - 1.5 * (t_win[1] - t_win[0]))


@dataclass(frozen=True)
class Window:
    """Rows ``lo <= i < hi`` of the whole, computed from rows ``start <= i < stop`` and, when ``side != 0``, one
    extra sample (a copy of the edge row at time ``t_extra``) after (``+1``) or before (``-1``) them."""

    start: int
    stop: int
    lo: int
    hi: int
    side: int = 0
    t_extra: float = float("nan")

    def take(self, x: np.ndarray, is_time: bool = False) -> np.ndarray:
        """The window's samples of ``x`` (leading axis = samples), the extra one included."""
        part = x[self.start:self.stop]
        if self.side == 0:
            return part
        edge = np.full(1, self.t_extra) if is_time else (part[-1:] if self.side > 0 else part[:1])
        return np.concatenate([part, edge] if self.side > 0 else [edge, part])

    @property
    def keep(self) -> slice:
        """The rows of the window's outputs that belong to ``lo <= i < hi``."""
        first = self.lo - self.start + (1 if self.side < 0 else 0)
        return slice(first, first + self.hi - self.lo)


def windows(t: np.ndarray, rows: int = WINDOW_ROWS, context: int = STENCIL) -> Iterator[Window]:
    """Windows of at most ``rows`` kept samples each covering the times ``t`` (shape (N,)), with ``context`` rows
    of context on each side (where the whole has them)."""
    n = t.size
    whole_uniform = functools.cache(lambda: uniform_spacing(t))  # read once, and only if a window asks
    for lo in range(0, n, rows):
        hi = min(n, lo + rows)
        start, stop = max(0, lo - context), min(n, hi + context)
        side, t_extra = extra_sample(t[start:stop], start == 0, stop == n, whole_uniform)
        yield Window(start, stop, lo, hi, side, t_extra)


def _empty_like_rows(x, n: int):
    """Room for ``n`` samples shaped like the window result ``x`` (arrays along their leading axis; dicts and
    frozen dataclasses as dicts of their fields; other values need no room)."""
    if isinstance(x, np.ndarray) and x.ndim:
        return np.empty((n,) + x.shape[1:], x.dtype)
    if isinstance(x, dict):
        return {k: _empty_like_rows(v, n) for k, v in x.items()}
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return {f.name: _empty_like_rows(getattr(x, f.name), n) for f in dataclasses.fields(x) if f.init}
    return None


def pad_value(a: np.ndarray):
    """What fills the missing entries of a per-root list (shape (n, K)): NaN for floats, False otherwise."""
    return np.nan if a.dtype.kind == "f" else False


def widen(a: np.ndarray, K: int) -> np.ndarray:
    """``a`` (shape (n, K0)) with at least ``K`` columns, the new ones :func:`pad_value` (the root search pads
    lists of different widths so, and so do the windows)."""
    if a.shape[1] >= K:
        return a
    return np.concatenate([a, np.full((a.shape[0], K - a.shape[1]), pad_value(a), dtype=a.dtype)], axis=1)


def _write(dst, src, keep: slice, rows: slice):
    """Rows ``keep`` of ``src`` into rows ``rows`` of ``dst``; per-root lists of shape (n, K) are widened to the
    larger K, padded with NaN (floats) or False, as the root search pads them. Returns ``dst`` (or its widening)."""
    if isinstance(src, np.ndarray) and src.ndim:
        if src.ndim == 2:
            dst = widen(dst, src.shape[1])
        if src.ndim == 2 and src.shape[1] < dst.shape[1]:
            dst[rows, src.shape[1]:] = pad_value(dst)
            dst[rows, :src.shape[1]] = src[keep]
        else:
            dst[rows] = src[keep]
        return dst
    if isinstance(dst, dict):
        get = src.get if isinstance(src, dict) else (lambda k: getattr(src, k))
        for k in dst:
            dst[k] = _write(dst[k], get(k), keep, rows)
    return dst


def _build(template, dst):
    if isinstance(template, np.ndarray) and template.ndim:
        return dst
    if isinstance(template, dict):
        return {k: _build(v, dst[k]) for k, v in template.items()}
    if dataclasses.is_dataclass(template) and not isinstance(template, type):
        return dataclasses.replace(template, **{k: _build(getattr(template, k), v) for k, v in dst.items()})
    return template


class Assembly:
    """The result over all ``n`` samples, assembled from window results (frozen dataclasses of per-sample arrays,
    dicts of them, counts and strings) as they come: each window's kept rows are written into arrays of the
    whole's length at once, so that a window's memory is reused by the next one. A window may be written again
    (its rows are overwritten). Values other than arrays come from the window written last: the caller makes
    them agree (e.g. every window's iteration count equal)."""

    def __init__(self, n: int):
        self.n = n
        self._dst = self._template = None

    def put(self, part, w: Window) -> None:
        if self._dst is None:
            self._dst = _empty_like_rows(part, self.n)
        self._dst = _write(self._dst, part, w.keep, slice(w.lo, w.hi))
        self._template = part

    def result(self):
        return _build(self._template, self._dst)
