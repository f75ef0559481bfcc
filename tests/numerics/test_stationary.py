"""ifd.numerics.stationary in floats gives numpy's answer for every reading, NaN and infinities included."""
import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from ifd.numerics.stationary import stationary

_F = st.floats(allow_nan=True, allow_infinity=True, width=64)


@given(arrays(np.float64, 8, elements=_F), arrays(np.float64, 8, elements=_F),
       st.sampled_from([0.0, 1e-13, 1e-11, 1e-3]), st.sampled_from([None, 1, 6, 8]), st.data())
def test_equals_the_numpy_expression(y, prev, rtol, n, data):
    if data.draw(st.booleans()):  # near each other: the case the loops meet
        prev = y + data.draw(arrays(np.float64, 8, elements=st.floats(-1e-12, 1e-12)))
    with np.errstate(invalid="ignore", over="ignore"):
        want = bool(np.all(np.abs(y[:n] - prev[:n]) <= rtol * (1.0 + np.abs(y[:n]))))
    assert stationary(y, prev, rtol, n) is want


def test_a_moving_value_is_not_stationary():
    y = np.array([1.0, 2.0, 3.0])
    assert stationary(y, y.copy(), 0.0)
    assert not stationary(y, y + np.array([0.0, 0.0, 1e-9]), 1e-13)
    assert stationary(y, y + np.array([0.0, 0.0, 1e-9]), 1e-13, 2)  # only the first two compared
