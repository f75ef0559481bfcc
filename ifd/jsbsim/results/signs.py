"""Result types of check 4 and of the verdict: sign experiments, judgements against tolerances."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SignCheck:
    """One sign or angle experiment inside JSBSim against the conventions' prediction.

    ``row``: the id of the row of :mod:`ifd.conventions` it proves (None: no row, it is shown on its own);
    ``expected``/``observed``: a sign (+1/-1), an angle [deg], a relative error or a vector, as ``name`` says
    (``expected`` None: no prediction, ``ok`` is a bound on ``observed``); ``rel_error``: relative difference of
    the observed and predicted magnitudes (None when not measured).
    """

    name: str
    expected: object
    observed: object
    ok: bool
    row: str | None = None
    rel_error: float | None = None

    def to_summary(self) -> dict:
        out = dict(name=self.name, expected=self.expected, observed=self.observed)
        if self.rel_error is not None:
            out["rel_error"] = self.rel_error
        out.update(ok=self.ok, row=self.row)
        return out


# --- verdict against tolerances ----------------------------------------------------------------------------------

@dataclass(frozen=True)
class Judgement:
    """One check of ``ifd check`` against its tolerance: ``value <= tolerance`` (``unit`` of both), or a
    pass/fail ``ok`` with ``tolerance`` None; ``detail``: where the worst value is."""

    name: str
    value: float | None
    tolerance: float | None
    unit: str
    ok: bool
    detail: str = ""

    def to_summary(self) -> dict:
        return dict(name=self.name, value=self.value, tolerance=self.tolerance, unit=self.unit, ok=self.ok,
                    detail=self.detail)


@dataclass(frozen=True)
class Verdict:
    """Every judgement of one suite; ``ok`` when all hold (``ifd check`` exit code 0, else 1)."""

    judgements: tuple[Judgement, ...]

    @property
    def ok(self) -> bool:
        return all(j.ok for j in self.judgements)

    @property
    def failed(self) -> tuple[Judgement, ...]:
        return tuple(j for j in self.judgements if not j.ok)

    def line(self) -> str:
        """The one-line verdict ``ifd check`` prints last."""
        if self.ok:
            return f"verdict: PASS ({len(self.judgements)} checks within tolerance)"
        return "verdict: FAIL: " + "; ".join(f"{j.name} ({j.detail})" if j.detail else j.name for j in self.failed)

    def to_summary(self) -> dict:
        return dict(ok=self.ok, line=self.line(), judgements=[j.to_summary() for j in self.judgements])
