"""Tethered-circle throughput (issue 3): the bank law over a 1000 x 1000 (eta, theta) grid (target
>= 1e7 evaluations/s) and full circle solutions incl. the trim solver over 1e5 circles (target >= 1e5/s)."""

import numpy as np
from bench import best_rate

from ifd.aircraft import load_aircraft
from ifd.bank import bank_angle
from ifd.parallel import solve_parallel


def bench():
    rows = []
    eta, theta = np.meshgrid(np.linspace(0.0, 5.0, 1000), np.linspace(0.01, np.pi / 2, 1000))
    rows.append(dict(name="bank law eq. 41 on a 1000 x 1000 (eta, theta) grid",
                     value=best_rate(lambda: bank_angle(eta, 0.7, theta), eta.size, repeat=5), unit="evals/s", target=1e7))
    ac = load_aircraft("paper-2kg")
    rng = np.random.default_rng(0)
    n = 100_000
    L = rng.uniform(10, 100, n)
    th = rng.uniform(0.3, 1.5, n)
    v0 = rng.uniform(12, 30, n)
    F = rng.uniform(0, 40, n)
    for branches, target in (("physical", 1e5), ("all", None)):
        rate = best_rate(lambda: solve_parallel(ac, L, v0, F, colatitude=th, branches=branches), n,
                     repeat=3 if branches == "physical" else 1)
        rows.append(dict(name=f"solve_parallel incl. trim, branches={branches} (1e5 circles)", value=rate,
                         unit="circles/s", target=target))
    return rows


if __name__ == "__main__":
    for r in bench():
        print(r)
