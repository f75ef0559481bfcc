import os

import numpy as np
import pytest
from hypothesis import settings

# Property tests: a fixed, moderate budget so the suite stays fast and reproducible in CI.
settings.register_profile("ifd", max_examples=60, deadline=None, derandomize=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ifd"))


@pytest.fixture(scope="session")
def paper():
    from ifd.aircraft import load_aircraft

    return load_aircraft("paper-2kg")


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
