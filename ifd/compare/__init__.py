"""Comparisons (layer: comparison): the computations the report shows, each returning a small frozen result.

- :mod:`ifd.compare.sweep` -- the IFD circle over the case's tension sweep (plus the eq. 43 zero-bank tension and
  the untethered eta = 0 circle).
- :mod:`ifd.compare.forward` -- the IFD solution fed back through the forward dynamics (eq. 1, eq. 2, eq. 3).
- :mod:`ifd.compare.existence_at_circle` -- seed 001's existence analysis ((P) eq. 17) at the highlighted circle.
- :mod:`ifd.compare.conventions_live` -- the conventions table checked live, JSBSim's sign experiments attached.
- :mod:`ifd.compare.paper` -- the reproduction of seed 000's figures and numbers.
- :mod:`ifd.compare.jsbsim_aircraft` -- the IFD on unmodified JSBSim aircraft against FGTrim (issue 12).

The JSBSim checks are :func:`ifd.jsbsim.suite.run_suite` (typed results of :mod:`ifd.jsbsim.results`).
Nothing here draws or writes files: :mod:`ifd.report` renders these results.
"""
