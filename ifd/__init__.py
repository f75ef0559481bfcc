"""ifd: geometric inverse flight dynamics on SO(3), tethered flight on spherical parallels, JSBSim cross-checks.

The notebook API (walked through in docs/api.md)::

    import ifd
    ac = ifd.load_aircraft("paper-2kg")                      # an Aircraft (SI, FLU body axes)
    res = ifd.invert(ac, t, p_W, v_W, a_W, j_W=j_W)          # Steps 0-9 of seed 000 on a sampled trajectory
    sol = ifd.solve_parallel(ac, 20.0, 11.7, 16.0, radius=18.544)   # the tethered circle of Sec. IV
    ifd.views.parallel_table(sol)                            # a pandas table of a batch of circles

and, imported on first use because they load JSBSim or the report machinery, ``ifd.run_suite`` (the JSBSim
check suite of a circle) and ``ifd.write_report`` (the HTML/Markdown report of a case).

Layers (docs/architecture.md): ``frames``/``polar``/``aircraft`` (foundations); ``aero``, ``moments``,
``dynamics``, ``balance`` (with ``force_balance``, ``root_search``, ``small_angle``), ``bank``, and seed 001's
``longitudinal``, ``equilibria``, ``theorems``, ``existence`` (physics); ``flow``, ``steps``, ``inverse``,
``parallel`` (inversion); ``views``, ``ifd.jsbsim`` (cross-check), ``ifd.report`` (comparison and output),
``ifd.cli`` (interfaces).
"""
from __future__ import annotations

import importlib

from . import views  # noqa: F401 (API)
from .aircraft import Aircraft, load_aircraft  # noqa: F401 (API)
from .inverse import IFDResult, invert  # noqa: F401 (API)
from .parallel import ParallelSolution, solve_parallel  # noqa: F401 (API)

__version__ = "0.1.0"

#: Entry points that import JSBSim or the report on first use: name -> (module, attribute).
_LAZY = {
    "run_suite": ("ifd.jsbsim.suite", "run_suite"),
    "Circle": ("ifd.jsbsim.circle", "Circle"),
    "write_report": ("ifd.report.build", "write_report"),
    "Case": ("ifd.report.case", "Case"),
}

__all__ = ["Aircraft", "IFDResult", "ParallelSolution", "invert", "load_aircraft", "solve_parallel", "views",
           *_LAZY]


def __getattr__(name: str):
    # The JSBSim suite and the report import JSBSim and matplotlib, heavy optional parts of a notebook
    # session: they are imported here, on first use, not with ``import ifd``.
    if name in _LAZY:
        module, attr = _LAZY[name]
        value = getattr(importlib.import_module(module), attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'ifd' has no attribute {name!r}")
