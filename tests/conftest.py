import os

import numpy as np
import pytest
from hypothesis import settings

# Property tests: a fixed, moderate budget so the suite stays fast and reproducible.
#   "ifd" (local default): the draws are derived from each test's own code (derandomize), so they do not
#                          depend on which tests ran before it.
#   "ci"  (selected when $CI is set; locally: pytest --hypothesis-profile=ci): the same draws, and a failing
#                          example is printed with its reproduction blob (@reproduce_failure) for the log.
# No deadline in either: a wall-clock limit would make the suite's verdict depend on the machine's load.
settings.register_profile("ifd", max_examples=60, deadline=None, derandomize=True)
settings.register_profile("ci", parent=settings.get_profile("ifd"), print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE") or ("ci" if os.environ.get("CI") else "ifd"))


@pytest.fixture(scope="session")
def paper():
    from ifd.aircraft import load_aircraft

    return load_aircraft("paper-2kg")


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
