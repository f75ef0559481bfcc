"""``frame_csv`` writes the same characters as pandas' ``to_csv(index=False)``: for every float64 (NaN, infinities,
signed zeros, subnormals, any bit pattern), booleans, integers, strings that need quoting, missing strings, and
for the dtypes it leaves to pandas."""
import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ifd.cli.frame_csv import frame_csv

text = st.text(alphabet=st.sampled_from(list('ab ,"\n\r;x1-')), max_size=6)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True),
                          st.floats(min_value=-1e-3, max_value=1e-3), st.booleans(),
                          st.integers(-2 ** 62, 2 ** 62), st.one_of(st.none(), text)),
                min_size=0, max_size=6),
       st.booleans())
def test_the_same_text_as_pandas(rows, header):
    df = pd.DataFrame(rows, columns=["f", "g", "b", "i", "s"])
    if rows:
        df = df.astype({"f": "float64", "g": "float64", "b": "bool", "i": "int64"})
    assert frame_csv(df, header) == df.to_csv(index=False, header=header)


def test_random_bit_patterns_and_special_values_as_pandas():
    rng = np.random.default_rng(7)
    x = rng.integers(0, 2 ** 64, size=20000, dtype=np.uint64).view(np.float64)  # every sign, NaNs among them
    special = [0.0, -0.0, np.inf, -np.inf, np.nan, 5e-324, 1e16, 9.999999999999998e15, 1e-4, 9.999999999999999e-5]
    df = pd.DataFrame({"x": np.concatenate([x, special]), "y": np.concatenate([x[::-1], special[::-1]])})
    assert frame_csv(df, True) == df.to_csv(index=False, header=True)


@pytest.mark.parametrize("column", [pd.Categorical(["u", "v"]), pd.array([1, None], dtype="Int64"),
                                    [1, "a"], pd.to_datetime(["2020-01-01", "2021-06-30"]), np.float32([0.1, 2.5])])
def test_other_dtypes_are_pandas_own(column):
    df = pd.DataFrame({"f": [0.1, np.nan], "c": column})
    assert frame_csv(df, True) == df.to_csv(index=False, header=True)
