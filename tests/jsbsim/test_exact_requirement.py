"""``Requirement.with_rates`` (the attitude <-> rate sweeps' requirement): the constructor's requirement with the
other rates, field for field, and the same refusals; the requirement it starts from is left as it was."""
import math

import numpy as np
import pytest
from hypothesis import given

from ifd.jsbsim.exact.requirement import Requirement
from strategies import vectors

FIELDS = ("altitude_m", "v_W", "a_W", "omega_W", "omega_dot_W", "wind_W", "f_ext_W", "r_ext_B", "constraint",
          "value_rad", "label")
BASE = Requirement(altitude_m=1000.0, v_W=(50.0, 3.0, 1.0), a_W=(0.1, -4.0, 0.0), omega_W=(0.0, 0.0, -0.08),
                   omega_dot_W=(1e-3, 0.0, 0.0), wind_W=(2.0, -1.0, 0.0), f_ext_W=(0.0, 100.0, -50.0),
                   r_ext_B=(0.5, 0.0, 0.1), value_rad=0.01, label="path sample")


def _fields(r: Requirement) -> dict:
    return {k: getattr(r, k) for k in FIELDS}


@given(vectors, vectors)
def test_with_rates_is_the_constructors_requirement(omega_W, omega_dot_W):
    before = {k: np.copy(v) if isinstance(v, np.ndarray) else v for k, v in _fields(BASE).items()}
    new = BASE.with_rates(omega_W, omega_dot_W)
    built = Requirement(**{**_fields(BASE), "omega_W": omega_W, "omega_dot_W": omega_dot_W})
    for k in FIELDS:
        a, b = getattr(new, k), getattr(built, k)
        if isinstance(b, np.ndarray):
            assert isinstance(a, np.ndarray) and a.shape == b.shape and np.array_equal(a, b), k
            assert not a.flags.writeable, k
        else:
            assert a == b, k
    assert type(new) is Requirement and new.v_air_W.tolist() == built.v_air_W.tolist()
    for k, v in before.items():  # the requirement it was made from is unchanged
        assert np.array_equal(getattr(BASE, k), v) if isinstance(v, np.ndarray) else getattr(BASE, k) == v


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_with_rates_refuses_what_the_constructor_refuses(bad):
    for omega, omega_dot in (((0.0, bad, 0.0), (0.0, 0.0, 0.0)), ((0.0, 0.0, 0.0), (bad, 0.0, 0.0))):
        with pytest.raises(ValueError, match="finite vectors"):
            Requirement(**{**_fields(BASE), "omega_W": omega, "omega_dot_W": omega_dot})
        with pytest.raises(ValueError, match="finite vectors"):
            BASE.with_rates(omega, omega_dot)
    with pytest.raises(ValueError):
        BASE.with_rates((0.0, 0.0), (0.0, 0.0, 0.0))  # not a 3-vector
