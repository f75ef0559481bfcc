"""When a sample's Steps 5-9 deflections are at rest (:func:`ifd.inverse.core.steps_5_to_9`, controls that change lift
and drag): within the tolerance, or at the rounding floor, where a pass moves them no less than the pass before.
A processor whose rounding makes the iteration cycle between two values just above the tolerance (measured: 1.2e-12
rad on a c172x helix in wind) must not turn a converged sample into ``controls_not_converged``."""
import dataclasses
import itertools

import numpy as np

from ifd.inverse import core
from ifd.inverse.invert import invert
from ifd.paths import analytic as tr


def _controls(paper):
    return dataclasses.replace(paper, derivatives=dataclasses.replace(paper.derivatives, CL_de=-0.36, CD_de=0.02))


def _cycling(monkeypatch, amplitude_rad: float):
    """Every allocation's deflections offset by +-amplitude, alternating pass by pass: a two-cycle of that size
    on top of the converging iteration, as a processor's rounding can leave it."""
    real = core.moments.allocate_controls
    calls = itertools.count()

    def allocate(*args, **kwargs):
        r = real(*args, **kwargs)
        return dataclasses.replace(r, u=r.u + (-1.0) ** next(calls) * amplitude_rad)

    monkeypatch.setattr(core.moments, "allocate_controls", allocate)


def _helix():
    return tr.helix(np.linspace(0.0, 20.0, 81), radius=50, speed=15, climb=1.0).kwargs(2)


def test_a_cycle_at_the_rounding_floor_comes_to_rest(monkeypatch, paper):
    ac = _controls(paper)
    calm = invert(ac, **_helix())
    _cycling(monkeypatch, 0.6e-12)  # passes 1.2e-12 apart: above u_tol = 1e-12, far below FLOOR_FACTOR u_tol
    r = invert(ac, **_helix())
    assert not r.flags["controls_not_converged"].any()
    assert r.passes.max() < core.MAX_ITER
    # at rest where the iteration without the cycle is, to the cycle's size and the few passes it adds
    assert np.abs(r.u - calm.u).max() < 1e-10


def test_without_the_floor_rule_the_cycle_never_comes_to_rest(monkeypatch, paper):
    """The detector fires: the same cycle, the rule switched off, leaves every sample not converged."""
    _cycling(monkeypatch, 0.6e-12)
    monkeypatch.setattr(core, "FLOOR_FACTOR", 0.0)
    r = invert(_controls(paper), **_helix())
    assert r.flags["controls_not_converged"].all() and (r.passes == core.MAX_ITER).all()


def test_a_cycle_above_the_floor_is_not_taken_for_rest(monkeypatch, paper):
    _cycling(monkeypatch, 0.6 * core.FLOOR_FACTOR * core.U_TOL * 2)  # 1.2 FLOOR_FACTOR u_tol apart
    r = invert(_controls(paper), **_helix())
    assert r.flags["controls_not_converged"].all()


def test_each_sample_counts_its_own_passes(paper):
    r = invert(_controls(paper), **_helix())
    assert r.passes.shape == r.alpha.shape and r.passes.min() >= 2 and r.iterations == r.passes.max()
    assert invert(paper, **_helix()).iterations == 1  # controls that do not change lift or drag: one pass
