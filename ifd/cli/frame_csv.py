"""A table's CSV text, the same characters as ``frame.to_csv(index=False)``, in half its time for the columns the
exact inverse writes (``ifd trajectory --exact``: about 85 columns a row, 0.09 ms a row by pandas).

pandas writes a float64 column as numpy's ``str`` of each value (the shortest repr that reads back the same
double, which is Python's ``repr``), NaN as an empty field; booleans and integers as ``str``; strings as they are,
a missing one empty; through the csv module with minimal quoting (a field with a comma, a double quote or the line
end is quoted, its quotes doubled). Those rules are applied here directly. A column of any other dtype (or an
object column holding anything but strings) hands the whole table to pandas, so the text is pandas' in every case.
"""
from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pandas as pd


def _quoted(text: str) -> str:
    if "," in text or '"' in text or "\n" in text or (os.linesep != "\n" and os.linesep in text):
        return '"' + text.replace('"', '""') + '"'
    return text


def _column(values, dtype) -> list[str] | None:
    """The fields of one column, or None for a dtype these rules do not cover."""
    if isinstance(dtype, np.dtype) and dtype == np.float64:
        return ["" if v != v else repr(v) for v in values.tolist()]
    if isinstance(dtype, np.dtype) and dtype.kind in "biu":  # numpy's: no missing values
        return [str(v) for v in values.tolist()]
    if dtype.name in ("object", "str", "string"):
        out = []
        for v in values.tolist():
            if isinstance(v, str):
                out.append(_quoted(v))
            elif v is None or (isinstance(v, float) and v != v):
                out.append("")
            else:
                return None
        return out
    return None


def frame_csv(frame: pd.DataFrame, header: bool) -> str:
    """``frame.to_csv(index=False, header=header)``, character for character."""
    if frame.shape[1] < 2 or not frame.columns.is_unique:  # pandas' special cases (a lone empty field is quoted)
        return frame.to_csv(index=False, header=header)
    cols = []
    for name in frame.columns:
        col = frame[name]
        fields = _column(col, col.dtype)
        if fields is None:
            return frame.to_csv(index=False, header=header)
        cols.append(fields)
    lines = [",".join(_quoted(str(c)) for c in frame.columns)] if header else []
    lines += [",".join(row) for row in zip(*cols)]
    return os.linesep.join(lines) + os.linesep if lines else ""
