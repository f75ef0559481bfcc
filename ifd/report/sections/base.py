"""What every section module shares: its declaration, the "not available" signal, number formatting."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..model import Section


class NotAvailable(Exception):
    """A section's input is switched off or absent: the section says so and its checks count as not run."""


@dataclass(frozen=True)
class SectionSpec:
    """One section: its id and title, the function that renders it, the checks it declares (id, title) -- they
    count as not run when the section is not available and fail when it raises -- and the ``[checks]`` switch of the
    case file that turns it off."""
    id: str
    title: str
    render: Callable[..., Section]
    checks: tuple[tuple[str, str], ...] = ()
    switch: str | None = None


def deg(x) -> float:
    return float(np.degrees(x))


def short(v) -> str:
    """A compact text for a value inside a sentence or a table cell."""
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, float):
        return "0" if v == 0.0 else f"{v:.4g}"  # no "-0"
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(short(x) for x in v) + ")"
    return str(v)

