"""The targets of the exact trim, each line computed from the fleet table (never a number typed in).

* convergence: the exact solve converges on every row where FGTrim converges (on the same problem); and on at
  least half of the rows where FGTrim fails but a trim exists. That a trim exists is known only from an exact
  solution whose residuals and limits show it, so the share is taken over the rows where the exact solve did not
  show the trim NOT to exist (category ``no-trim``): converged / (converged + failed otherwise), a lower bound;
* agreement: where both converge, alpha, theta, the throttle and the three commands within FGTrim's own
  tolerances converted to those variables (the ``tol_*`` columns, through the exact solution's Jacobian);
* cost: the median model passes of the exact solve at most 1/5 of FGTrim's, the median wall time at most 1/3
  (on the rows where both converge; the identification that gives the exact solve its start is reported beside).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pandas as pd


AGREE = ("alpha", "theta", "throttle", "aileron_cmd", "elevator_cmd", "rudder_cmd")


def difference_column(k: str) -> str:
    """The table's column of FGTrim minus the exact trim for the agreement variable ``k`` of :data:`AGREE` (the
    angles in degrees, the commands normalised)."""
    return f"fg_minus_exact_{k}_deg" if k in ("alpha", "theta") else f"fg_minus_exact_{k}"


@dataclass(frozen=True)
class Target:
    name: str
    met: bool | None  # None: not computable (the reason is in text)
    text: str

    def to_summary(self) -> dict:
        return {"name": self.name, "met": self.met, "text": self.text}


def _ratio(a: float, b: float) -> float:
    return a / b if b else float("nan")


def _convergence(df: pd.DataFrame) -> list[Target]:
    fg = df[df.fgtrim_problem]
    claimed = fg[fg.fgtrim_converged]
    ok = claimed[claimed.fgtrim_holds]
    both = int(ok.exact_converged.sum())
    text = f"FGTrim converges on {len(claimed)} rows"
    if len(ok) < len(claimed):
        no = claimed[~claimed.fgtrim_holds]
        text += (f", {len(ok)} of them with an answer that holds in the unmodified aircraft as the exact trim "
                 f"evaluates it (engines settled, the FCS at rest); {len(no)} ({', '.join(sorted(set(no.aircraft)))}) "
                 f"leave up to {float(no.fgtrim_in_exact_ratio.max()):.3g} times FGTrim's own tolerance there, and "
                 f"the exact solve converges on {int(no.exact_converged.sum())} of those")
    t1 = Target("convergence where FGTrim converges", both == len(ok) if len(ok) else None,
                f"{text}; the exact solve converges on {both} of the {len(ok)} where FGTrim's answer holds")
    bad = fg[~fg.fgtrim_converged]
    conv = int(bad.exact_converged.sum())
    none = int((bad.exact_category == "no-trim").sum())
    other = len(bad) - conv - none
    share = _ratio(conv, conv + other)
    t2 = Target("convergence where FGTrim fails", bool(share >= 0.5) if conv + other else None,
                f"FGTrim fails on {len(bad)} rows; the exact solve converges on {conv}, shows no trim exists on "
                f"{none}, fails otherwise on {other}: {conv}/{conv + other} = {share:.3g} (target >= 0.5)")
    return [t1, t2]


def comparable_rows(df: pd.DataFrame) -> pd.DataFrame:
    """The rows where FGTrim and the exact solve both converged on the same problem: FGTrim's answer holds in the
    unmodified aircraft as the exact trim evaluates it (``fgtrim_holds``)."""
    return df[df.fgtrim_problem & df.fgtrim_converged & df.fgtrim_holds & df.exact_converged]


def _agreement(df: pd.DataFrame) -> Target:
    both = comparable_rows(df)
    if not len(both):
        return Target("agreement", None, "no row where both FGTrim and the exact solve converge")
    within, worst = [], []
    for k in AGREE:
        diff = both[difference_column(k)].abs()
        tol = both[f"tol_{k}"]
        within.append((diff <= tol).to_numpy())
        worst.append(f"{k} {float((diff / tol).max()):.3g}")
    n_ok = int(np.logical_and.reduce(within).sum())
    return Target("agreement", n_ok == len(both),
                  f"{n_ok} of {len(both)} rows where both converge agree within FGTrim's tolerances; largest "
                  f"difference / tolerance: {', '.join(worst)}")


def _cost(df: pd.DataFrame) -> list[Target]:
    both = comparable_rows(df)
    if not len(both):
        return [Target("cost", None, "no row where both FGTrim and the exact solve converge")]
    p_fg, p_ex = float(both.fgtrim_passes.median()), float(both.exact_passes.median())
    s_fg, s_ex = float(both.fgtrim_s.median()), float(both.exact_s.median())
    s_id = float(both.ident_s.median()) if both.ident_s.notna().any() else float("nan")
    return [Target("cost: model passes", p_ex <= p_fg / 5,
                   f"median model passes: exact {p_ex:.4g}, FGTrim {p_fg:.4g}; ratio {_ratio(p_ex, p_fg):.3g} "
                   "(target <= 0.2)"),
            Target("cost: wall time", s_ex <= s_fg / 3,
                   f"median wall time: exact {s_ex:.3g} s, FGTrim {s_fg:.3g} s; ratio {_ratio(s_ex, s_fg):.3g} "
                   f"(target <= 0.333); the identification that starts it: median {s_id:.3g} s more")]


def targets(df: pd.DataFrame) -> list[Target]:
    """The target lines of the pair rows of ``df`` (the fleet table)."""
    rows = df[df.status == "flown"]
    if not len(rows):
        return [Target("targets", None, "no pair was flown")]
    if not rows.exact_available.any():
        return [Target("targets", None, "not computable: no exact solve ran (every exact column is empty)")]
    return [*_convergence(rows), _agreement(rows), *_cost(rows)]
