"""``ifd trajectory`` in bounded memory: the CSV is inverted in overlapping windows of rows and the output appended
window by window, so that a file of 1e7 rows needs the memory of one window, and the rows written equal, bit for
bit, the rows of one :func:`ifd.inverse.invert.invert` call over the whole file.

Why windows overlap, by how much (:func:`ifd.inverse.invert.window_context`: the stencil, or one per Steps 5-9 pass
where the controls change lift or drag and the rates are differenced), and the one extra sample of a window whose
time steps are all equal while the file's are not: :mod:`ifd.numerics.sample_windows` (the same rules serve
``invert``'s own windows in memory). Whether the whole file is uniform is read, only when such a window occurs, by
one pass over the ``t`` column.
"""
from __future__ import annotations

import numpy as np

from ifd.compare.dataframes import trajectory_frame
from ifd.inverse.invert import IFDResult, invert, window_context
from ifd.numerics.sample_windows import extra_sample


class FileSpacing:
    """Whether the time steps of the whole file are all equal (read once, on first use, from the ``t`` column)."""

    def __init__(self, path: str, rows: int):
        self.path, self.rows = path, rows
        self._uniform: bool | None = None

    def uniform(self) -> bool:
        if self._uniform is None:
            self._uniform = self._read()
        return self._uniform

    def _read(self) -> bool:
        import pandas as pd  # heavy: imported where the path that needs it starts

        d0 = last = None
        for df in pd.read_csv(self.path, usecols=["t"], dtype=str, keep_default_na=False, encoding="utf-8-sig",
                              chunksize=self.rows):
            t = pd.to_numeric(df["t"].astype(str).str.strip(), errors="coerce").to_numpy(dtype=float)
            d = np.diff(t if last is None else np.concatenate([[last], t]))
            if d.size:
                d0 = d[0] if d0 is None else d0
                if not (d == d0).all():
                    return False
            last = t[-1] if t.size else last
        return True


def _cat(a: dict | None, b: dict) -> dict:
    return dict(b) if a is None else {k: np.concatenate([a[k], b[k]]) for k in b}


def _rows(cols: dict, lo: int, hi: int | None = None) -> dict:
    return {k: v[lo:hi] for k, v in cols.items()}


def _padded(win: dict, first: bool, last: bool, spacing: FileSpacing) -> tuple[dict, int]:
    """The window with the extra sample of :func:`ifd.numerics.sample_windows.extra_sample` when it needs one, and the
    number of samples added in front (0 or 1)."""
    side, t_extra = extra_sample(win["t"], first, last, spacing.uniform)
    if side == 0:
        return win, 0
    extra = {k: (v[-1:] if side > 0 else v[:1]) for k, v in win.items()}
    extra["t"] = np.array([t_extra])
    return (_cat(win, extra), 0) if side > 0 else (_cat(extra, win), 1)


def invert_columns(ac, cols: dict, rho: float, g: float) -> IFDResult:
    """:func:`ifd.inverse.invert.invert` on the columns of a trajectory CSV (as :func:`ifd.cli.trajectory_run._blocks` gives)."""
    return invert(ac, cols["t"], cols["p_W"], cols["v_W"], cols["a_W"], j_W=cols.get("j_W"), s_W=cols.get("s_W"),
                  w_W=cols.get("w_W"), w_dot_W=cols.get("w_dot_W"), w_ddot_W=cols.get("w_ddot_W"),
                  f_ext_W=cols.get("f_ext_W"), f_ext_dot_W=cols.get("f_ext_dot_W"),
                  f_ext_ddot_W=cols.get("f_ext_ddot_W"), tau_ext_B=cols.get("tau_ext_B"), rho=rho, g=g)


class StreamedInversion:
    """Feed blocks of rows (:meth:`add`), then :meth:`finish`; each window's finished rows go to ``write(text)``
    as CSV (the header with the first). ``n`` rows and ``n_infeasible`` so far; ``omega_method`` of the rows.
    ``rows``: instead of writing, hand each window's finished rows (a frame) and their input rows (the columns of
    :func:`ifd.cli.trajectory_run._blocks`) to ``rows(frame, cols)`` (the exact inverse beside them)."""

    def __init__(self, ac, rho: float, g: float, write, spacing: FileSpacing, rows=None):
        self.ac, self.rho, self.g, self.write, self.spacing = ac, rho, g, write, spacing
        self.rows = rows
        self.buf: dict | None = None
        self.buf_start = self.out_next = self.n = self.n_infeasible = 0
        self.omega_method = ""
        self.context: int | None = None  # rows of context on each side (from the first block's columns)

    def add(self, block: dict) -> None:
        if self.context is None:
            self.context = window_context(self.ac, jerk=block.get("j_W") is not None,
                                          snap=block.get("s_W") is not None)
        self.buf = _cat(self.buf, block)
        hi = self.buf_start + self.buf["t"].size - self.context
        # a window is inverted once it has as many finished rows as context on each side: blocks smaller than the
        # context (--chunk-rows 1) cost at most three times their rows, not 2 context + 1 rows each
        if hi - self.out_next >= self.context:
            self._emit(hi, final=False)
            keep = max(0, self.out_next - self.context)
            self.buf, self.buf_start = _rows(self.buf, keep - self.buf_start), keep

    def finish(self) -> None:
        if self.buf is not None:
            self._emit(self.buf_start + self.buf["t"].size, final=True)

    def _emit(self, hi: int, final: bool) -> None:
        """Invert the window and write its rows ``out_next <= i < hi`` (file row numbers)."""
        win, shift = _padded(self.buf, self.buf_start == 0, final, self.spacing)
        res = invert_columns(self.ac, win, self.rho, self.g)
        lo = self.out_next - self.buf_start + shift
        frame = trajectory_frame(res).iloc[lo:lo + hi - self.out_next]
        if self.rows is None:
            self.write(frame.to_csv(index=False, header=self.n == 0))
        else:
            self.rows(frame, _rows(self.buf, self.out_next - self.buf_start, hi - self.buf_start))
        self.omega_method = self.omega_method or res.omega_method
        self.n += len(frame)
        self.n_infeasible += int((~frame["feasible"].to_numpy(dtype=bool)).sum())
        self.out_next = hi
