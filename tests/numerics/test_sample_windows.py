"""``invert`` window by window (:mod:`ifd.numerics.sample_windows`) gives, bit for bit, the result of one window over all the
samples: every array of the result, the flags, the balance's root lists, each sample's Steps 5-9 passes and the method --
for analytic, snap-jet and numerical omega, differentiated wind and force rates, irregular times with a stretch of
equal steps, a followed branch, controls that change lift and drag, and every position of the last window."""
import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ifd.aircraft.parameters import load_aircraft
from ifd.inverse import invert as inverse
from ifd.numerics.sample_windows import STENCIL, Assembly, Window, extra_sample, uniform_spacing, windows
from ifd.paths import analytic as tr

PAPER = load_aircraft("paper-2kg")


def _controls_aircraft():
    d = dataclasses.replace(PAPER.derivatives, CL_de=-0.36, CD_de=0.02)
    return dataclasses.replace(PAPER, derivatives=d)


def _equal(a, b, where="result"):
    """Every field of two results equal, NaN where NaN (the windowed run against the one-window run)."""
    if isinstance(a, np.ndarray):
        assert a.shape == b.shape and a.dtype == b.dtype, where
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), where
    elif isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for k in a:
            _equal(a[k], b[k], f"{where}.{k}")
    elif dataclasses.is_dataclass(a):
        for f in dataclasses.fields(a):
            _equal(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
    else:
        assert a == b, where


def _both(monkeypatch, rows, ac, **kw):
    monkeypatch.setattr(inverse, "WINDOW_ROWS", 10 ** 9)
    whole = inverse.invert(ac, **kw)
    monkeypatch.setattr(inverse, "WINDOW_ROWS", rows)
    return inverse.invert(ac, **kw), whole


def _irregular_t(n, rng):
    """Random steps with a stretch of exactly equal (dyadic) steps in the middle."""
    dt = rng.uniform(0.01, 0.03, n - 1)
    dt[n // 3: n // 3 + 60] = 0.015625
    return np.concatenate([[0.0], np.cumsum(dt)])


def _case(name, n, rng):
    t = np.linspace(0.0, 40.0, n) if name != "irregular" else _irregular_t(n, rng)
    T = tr.helix(t, radius=40, speed=14, climb=0.8)
    if name == "jerk":
        return PAPER, T.kwargs(3)
    if name == "snap":
        return PAPER, T.kwargs(4)
    if name == "numerical":
        return PAPER, T.kwargs(2)
    if name == "branch":
        return PAPER, dict(T.kwargs(3), alpha_prev=rng.uniform(-0.2, 0.3, n), branches="all")
    if name == "controls":
        return _controls_aircraft(), T.kwargs(3)
    if name == "controls-numerical":  # the rates differenced from each pass's attitude: one stencil a pass
        return _controls_aircraft(), T.kwargs(2)
    w = np.stack([np.sin(0.3 * t + i) * (1.0 + i) for i in range(3)], axis=1)
    f = np.stack([np.cos(0.2 * t + i) * (2.0 + i) for i in range(3)], axis=1)
    tau = rng.normal(0.0, 0.05, (n, 3))
    return PAPER, dict(T.kwargs(4 if n % 2 else 3), w_W=w, f_ext_W=f, tau_ext_B=tau)


@pytest.mark.parametrize("name", ["jerk", "snap", "numerical", "branch", "controls", "controls-numerical", "wind"])
@pytest.mark.parametrize("n, rows", [(400, 64), (321, 40), (257, 128), (130, 64), (900, 100)])
def test_windowed_invert_equals_one_window(monkeypatch, name, n, rows):
    ac, kw = _case(name, n, np.random.default_rng(n))
    got, want = _both(monkeypatch, rows, ac, **kw)
    _equal(got, want)


@pytest.mark.parametrize("name", ["jerk", "numerical", "wind"])
def test_irregular_times_with_an_equal_step_stretch(monkeypatch, name):
    rng = np.random.default_rng(7)
    ac, kw = _case(name, 500, rng)
    kw["t"] = _irregular_t(500, rng)
    for rows in (30, 60, 61, 97):  # windows that fall inside, across and at the edges of the equal steps
        got, want = _both(monkeypatch, rows, ac, **kw)
        _equal(got, want)


def test_controls_every_sample_comes_to_rest_on_its_own(monkeypatch):
    """Straight flight at 14 m/s needs more Steps 5-9 passes than at 40 m/s (the deflections start farther from
    the tolerance at low speed): each sample counts its own passes, a sample's answer does not depend on samples
    farther than the window context (the fast half alone gives the batch's numbers there), and the windowed result
    equals the one-window result."""
    n = 600
    t = np.arange(n) * 0.1
    v_W = np.zeros((n, 3))
    v_W[:, 0] = np.where(np.arange(n) < n // 2, 14.0, 40.0)
    a_W = np.zeros((n, 3))
    kw = dict(t=t, p_W=v_W * t[:, None], v_W=v_W, a_W=a_W)
    ac = _controls_aircraft()
    got, want = _both(monkeypatch, 50, ac, **kw)
    _equal(got, want)
    slow, fast = want.passes[:n // 2], want.passes[n // 2:]
    # the case exercises what it claims (next to the jump in speed the samples see each other)
    assert fast[10:].max() < slow[:-10].min() and want.iterations == slow.max()
    ctx = inverse.window_context(ac, jerk=False, snap=False)
    assert ctx > STENCIL
    alone = inverse.invert(ac, **{k: v[n // 2:] for k, v in kw.items()})
    keep = slice(ctx, None)  # farther than the context from the cut
    assert np.array_equal(alone.u[keep], want.u[n // 2:][keep])
    assert np.array_equal(alone.R_W_B[keep], want.R_W_B[n // 2:][keep])


def test_window_context_is_the_stencil_unless_each_pass_differences_the_attitude():
    ac = _controls_aircraft()
    assert inverse.window_context(PAPER, jerk=False, snap=False) == STENCIL
    assert inverse.window_context(ac, jerk=True, snap=True) == STENCIL
    assert inverse.window_context(ac, jerk=True, snap=False) == STENCIL * (inverse.MAX_ITER + 1)
    assert inverse.window_context(ac, jerk=False, snap=False, max_iter=4) == STENCIL * 5


def test_windows_cover_every_row_once_with_context():
    t = np.linspace(0.0, 1.0, 1001)
    ws = list(windows(t, 128))
    kept = np.concatenate([np.arange(w.lo, w.hi) for w in ws])
    assert np.array_equal(kept, np.arange(1001))
    for w in ws:
        assert w.lo - w.start == min(STENCIL, w.lo) and w.stop - w.hi == min(STENCIL, 1001 - w.hi)
        assert w.side == 0  # uniform whole: no extra sample


def test_extra_sample_only_where_the_window_is_uniform_and_the_whole_is_not():
    t = np.array([0.0, 0.5, 1.0, 1.5])
    asked = []

    def whole(value):
        return lambda: asked.append(1) or value

    assert extra_sample(np.array([0.0, 0.3, 1.0]), False, False, whole(False))[0] == 0 and not asked
    assert extra_sample(t, False, False, whole(True))[0] == 0
    assert extra_sample(t, True, False, whole(False)) == (1, 2.25)
    assert extra_sample(t, False, True, whole(False)) == (-1, -0.75)
    assert extra_sample(t, True, True, whole(False))[0] == 0


def test_window_take_and_keep():
    w = Window(start=2, stop=9, lo=5, hi=7, side=-1, t_extra=-3.0)
    x = np.arange(12.0)
    assert w.take(x).tolist() == [2.0, 2, 3, 4, 5, 6, 7, 8]
    assert w.take(x, is_time=True).tolist() == [-3.0, 2, 3, 4, 5, 6, 7, 8]
    assert w.take(x)[w.keep].tolist() == [5.0, 6.0]
    assert uniform_spacing(x) and not uniform_spacing(np.array([0.0, 1.0, 3.0]))


def test_assembly_pads_root_lists_and_overwrites_a_window_written_again():
    @dataclasses.dataclass(frozen=True)
    class R:
        a: np.ndarray
        roots: np.ndarray
        flags: dict
        label: str = "x"

    w1, w2 = Window(0, 5, 0, 3), Window(0, 5, 3, 5)  # the second keeps its rows 3-4
    whole = Assembly(5)
    whole.put(R(np.arange(5.0), np.ones((5, 1)), {"f": np.array([True, False, True, True, True])}), w1)
    whole.put(R(np.arange(10.0, 15.0), np.full((5, 2), 2.0), {"f": np.zeros(5, bool)}, "y"), w2)
    j = whole.result()
    assert j.a.tolist() == [0, 1, 2, 13, 14] and j.label == "y"
    assert np.array_equal(j.roots, np.array([[1, np.nan]] * 3 + [[2, 2]] * 2), equal_nan=True)
    assert j.flags["f"].tolist() == [True, False, True, False, False]
    whole.put(R(np.arange(20.0, 25.0), np.full((5, 1), 3.0), {"f": np.ones(5, bool)}), w1)  # rows 0-2 again
    j = whole.result()
    assert j.a.tolist() == [20, 21, 22, 13, 14] and j.label == "x"
    assert np.array_equal(j.roots[:3], np.array([[3, np.nan]] * 3), equal_nan=True)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(n=st.integers(4, 200), rows=st.integers(1, 80), derivs=st.sampled_from([2, 3, 4]))
def test_any_window_size(monkeypatch, n, rows, derivs):
    t = np.linspace(0.0, 10.0, n)
    kw = tr.helix(t, radius=30, speed=13, climb=0.5).kwargs(derivs)
    got, want = _both(monkeypatch, rows, PAPER, **kw)
    _equal(got, want)
