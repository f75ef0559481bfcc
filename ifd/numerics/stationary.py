"""Whether an iterated reading has stopped moving: ``|y - prev| <= rtol (1 + |y|)`` element by element, the test of
every settling loop around JSBSim (its passes at zero time step, its engines' steady state).

In floats, not numpy: the readings are a few numbers, read once a model pass, where numpy's per-call cost (about
7 us for ``np.all(np.abs(...) <= ...)`` on six values) would be several times the comparison's (under 2 us). The
same operations as numpy's in float64, so the same answer, NaN included (never stationary).
"""
from __future__ import annotations

import numpy as np


def stationary(y: np.ndarray, prev: np.ndarray, rtol: float, n: int | None = None) -> bool:
    """``np.all(np.abs(y[:n] - prev[:n]) <= rtol * (1 + np.abs(y[:n])))`` (all of them when ``n`` is None)."""
    a, b = y[:n].tolist(), prev[:n].tolist()
    for x, x0 in zip(a, b):
        if not abs(x - x0) <= rtol * (1.0 + abs(x)):
            return False
    return True
