"""The JSBSim cross-check: the only place in ``ifd`` that knows ft, lbf, slug and JSBSim property names.

* :mod:`ifd.jsbsim.units` -- exact conversion factors;
* :mod:`ifd.jsbsim.planet` -- the non-rotating spherical planet;
* :mod:`ifd.jsbsim.model` -- ``aircraft/NAME/NAME.xml`` generated from ``NAME.toml``;
* :mod:`ifd.jsbsim.bridge` -- load JSBSim, transfer an IFD state (SI/FLU) in, read derivatives out;
* :mod:`ifd.jsbsim.checks` -- trim residuals, flight along the parallel, turn trim, sign experiments.
"""
