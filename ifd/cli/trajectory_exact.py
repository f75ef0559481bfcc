"""``ifd trajectory --aircraft jsbsim:NAME --exact``: the closed-form IFD's rows (on the identified model) and, beside
them, the exact inverse on the unmodified aircraft (:class:`ifd.jsbsim.exact.path.ExactPath`), streamed.

The aircraft is identified once at its condition (``jsbsim:NAME[@V,H]``, as every ``jsbsim:`` aircraft); the
path's altitude is that condition's plus ``p_W_z - p_W_z[0]`` (the path starts at the identified altitude; its
density then follows JSBSim's atmosphere, the identified model's stays the condition's).
"""
from __future__ import annotations

import math
import time
from collections import deque
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ifd.aircraft.parameters import Aircraft
from ifd.io.limits import LIMITS
from ifd.jsbsim.stock.identified_file import identify_and_load, parse_spec
from ifd.jsbsim.stock.identify import Identification
from ifd.jsbsim.stock.probe import _SURFACES, _deflection_map
from ifd.jsbsim.stock.stock_fdm import ForeignAircraft
from ifd.jsbsim.exact.path import ExactPath, PathInput, PathSample, exact_columns
from ifd.jsbsim.exact.residual import ExactModel
from ifd.jsbsim.exact.solver import TOL
from . import CliError
from .frame_csv import frame_csv

if TYPE_CHECKING:
    import pandas as pd


#: The exact inverse differences the attitude over the samples: at least this many.
MIN_SAMPLES = 3


@dataclass(frozen=True)
class ExactSetup:
    """The identified model (for the closed form) and the unmodified aircraft prepared for exact solves."""

    aircraft: Aircraft
    ident: Identification
    model: ExactModel
    maps: dict


@contextmanager
def exact_setup(spec: str):
    """Identify ``jsbsim:NAME[@V,H]`` and open the unmodified aircraft for exact solves (closed at the end)."""
    name, cond = parse_spec(spec)
    ac, ident = identify_and_load(spec)  # the identified model, as ``jsbsim:NAME`` loads it
    with ForeignAircraft(name, flaps_norm=cond.flaps_norm, gear_down=cond.gear_down) as fa:
        model = ExactModel(fa, cond)
        yield ExactSetup(aircraft=ac, ident=ident, model=model, maps={s: _deflection_map(fa, s) for s in _SURFACES})


@dataclass
class ExactStats:
    """What the summary states: the worst residual, the sweeps' changes, the differencing error, the cost."""

    n: int = 0
    not_converged: int = 0
    max_residual: float = 0.0
    sweep_change: list = field(default_factory=list)  # per sweep: max over samples
    omega_error: float = 0.0
    omega_dot_error: float = 0.0
    passes: int = 0
    seconds: float = 0.0
    whole_attitude: bool = False  # the error estimate is of the whole attitude's differences (a sampled CSV)

    def add(self, s: PathSample) -> None:
        self.n += 1
        self.not_converged += not s.result.converged
        self.max_residual = max(self.max_residual, s.result.max_residual)
        for k, c in enumerate(s.changes):
            if k == len(self.sweep_change):
                self.sweep_change.append(0.0)
            self.sweep_change[k] = max(self.sweep_change[k], c)
        self.omega_error = _nanmax(self.omega_error, s.omega_error_radps)
        self.omega_dot_error = _nanmax(self.omega_dot_error, s.omega_dot_error_radps2)
        self.passes += s.passes

    def line(self) -> str:
        changes = ", ".join(f"{c:.1e}" for c in self.sweep_change) or "none"
        rate = self.n / self.seconds if self.seconds > 0 else math.nan
        return (f"exact: {self.n - self.not_converged}/{self.n} samples within {TOL:g} (max residual "
                f"{self.max_residual:.2e}); attitude <-> rates sweeps, max change of the unknowns per sweep: "
                f"{changes}; Richardson estimate of the error of the differenced "
                f"{'attitude (the closed form differences it too: no jerk and snap columns)' if self.whole_attitude else 'correction (the closed form has jets)'}: omega {self.omega_error:.1e} "
                f"rad/s, omega_dot {self.omega_dot_error:.1e} rad/s^2; {self.passes / max(self.n, 1):.1f} model "
                f"passes and {1e3 * self.seconds / max(self.n, 1):.2f} ms a sample ({rate:.0f} samples/s)")


def _nanmax(a: float, b: float) -> float:
    return a if not math.isfinite(b) else max(a, b)


class ExactRows:
    """Takes the IFD's finished rows with their input rows (:meth:`add`), pushes each sample through the exact
    pipeline and writes the rows whose exact answer is finished, today's columns first (``write(text)``)."""

    def __init__(self, setup: ExactSetup, write, sweeps: int, source: str = "the path"):
        self.setup, self.write, self.source = setup, write, source
        self.path = ExactPath(setup.model, setup.ident.propulsion, setup.maps, sweeps=sweeps)
        self.pending: deque = deque()
        self.stats = ExactStats()
        self.z0: float | None = None
        self.h0 = parse_altitude(setup)
        self.header = True
        self.rows_in = 0  # input rows taken so far (the next block's first row is row rows_in + 1)

    def add(self, frame: pd.DataFrame, cols: dict) -> None:
        t0 = time.perf_counter()
        if self.path.n == 0:  # the closed form's rates are differences of its attitude without jerk and snap
            self.path.whole_attitude = self.stats.whole_attitude = not ("j_W" in cols and "s_W" in cols)
        self.pending.append(frame)
        done = []
        for x in self._inputs(frame, cols):
            done += self.path.push(x)
        self._write(done, t0)

    def finish(self) -> None:
        t0 = time.perf_counter()
        self._write(self.path.finish(), t0)

    def _inputs(self, frame: pd.DataFrame, cols: dict) -> list[PathInput]:
        """The exact inverse's inputs of the closed form's rows and their input rows."""
        if self.z0 is None:
            self.z0 = float(cols["p_W"][0][2])
        m = len(frame)
        z = lambda key: cols[key] if key in cols else np.zeros((m, 3))  # noqa: E731
        # C order: every sample's vectors and matrix contiguous, whatever the frame's layout (numpy's products of
        # small arrays may round differently on another layout)
        arr = lambda names: np.ascontiguousarray(frame[list(names)].to_numpy(dtype=float))  # noqa: E731
        R = arr(f"R_W_B_{i}{j}" for i in range(3) for j in range(3)).reshape(m, 3, 3)
        omega, omega_dot = arr(f"omega_B_{a}" for a in "xyz"), arr(f"omega_dot_B_{a}" for a in "xyz")
        thrust, u = arr(("thrust_N",))[:, 0], arr(("delta_a_rad", "delta_e_rad", "delta_r_rad"))
        t, p_z = np.asarray(cols["t"], dtype=float), np.asarray(cols["p_W"], dtype=float)[:, 2]
        wind, f_ext, tau = z("w_W"), z("f_ext_W"), z("tau_ext_B")
        altitude_m = self.h0 + p_z - self.z0
        self._check_altitude(altitude_m)
        self.rows_in += m
        return [PathInput(t=float(t[k]), altitude_m=float(altitude_m[k]), v_W=cols["v_W"][k],
                          a_W=cols["a_W"][k], wind_W=wind[k], f_ext_W=f_ext[k], R_W_B=R[k], omega_B=omega[k],
                          omega_dot_B=omega_dot[k], thrust_N=float(thrust[k]), u_rad=u[k], tau_ext_B=tau[k])
                for k in range(m)]

    def _check_altitude(self, altitude_m: np.ndarray) -> None:
        """One line naming the first row whose altitude leaves JSBSim's standard atmosphere (its tables, and the
        bound every identification is held to): there JSBSim's residual means nothing, so no sample is solved."""
        bound = LIMITS["altitude"]
        bad = np.flatnonzero(bound.outside(altitude_m))
        if bad.size:
            k = int(bad[0])
            raise CliError(f"{self.source}: row {self.rows_in + k + 1}: the altitude the exact inverse flies it at "
                           f"(the identification's {self.h0:g} m plus p_W_z - p_W_z[0]) "
                           f"{bound.complaint(float(altitude_m[k]))}")

    def _base(self, m: int) -> pd.DataFrame:
        """The next ``m`` of the closed form's rows waiting for their exact answer (removed from the queue)."""
        import pandas as pd  # heavy: imported where the path that needs it starts

        parts = []
        while m:
            head = self.pending[0]
            take = min(m, len(head))
            parts.append(head.iloc[:take])
            m -= take
            if take == len(head):
                self.pending.popleft()
            else:
                self.pending[0] = head.iloc[take:]
        return pd.concat(parts, ignore_index=True) if len(parts) > 1 else parts[0].reset_index(drop=True)

    def _write(self, done: list[PathSample], t0: float) -> None:
        import pandas as pd  # heavy: imported where the path that needs it starts

        for s in done:
            self.stats.add(s)
        if done:
            base = self._base(len(done))
            ex = exact_columns(done)
            for k in ("phi_rad", "theta_rad", "thrust_N"):
                ex[f"diff_{k}"] = base[k].to_numpy(dtype=float) - np.asarray(ex[f"exact_{k}"], dtype=float)
            ex["diff_psi_rad"] = [math.remainder(a - b, 2 * math.pi)
                                  for a, b in zip(base["psi_rad"].tolist(), ex["exact_psi_rad"].tolist())]
            for c in "aer":
                ex[f"diff_delta_{c}_rad"] = (base[f"delta_{c}_rad"].to_numpy(dtype=float)
                                             - np.asarray(ex[f"exact_delta_{c}_rad"], dtype=float))
            out = pd.concat([base, pd.DataFrame(ex)], axis=1)
        self.stats.seconds += time.perf_counter() - t0
        if done:
            self.write(frame_csv(out, self.header))
            self.header = False


def parse_altitude(setup: ExactSetup) -> float:
    return float(setup.model.cond.altitude_m)
