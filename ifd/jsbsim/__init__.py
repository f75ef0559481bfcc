"""The JSBSim cross-check: the only place in ``ifd`` that knows ft, lbf, slug and JSBSim property names.

* :mod:`ifd.jsbsim.units` -- exact conversion factors; :mod:`ifd.jsbsim.planet` -- the non-rotating sphere;
* :mod:`ifd.jsbsim.model` -- ``ifd/data/aircraft/NAME/NAME.xml`` generated from ``NAME.toml``
  (:mod:`ifd.jsbsim.functions`: the 360-degree polars as JSBSim ``<function>``);
* :mod:`ifd.jsbsim.bridge` -- load JSBSim, transfer an IFD state (SI/FLU) in, read derivatives out
  (:mod:`ifd.jsbsim.geodesy`, :mod:`ifd.jsbsim.state`);
* the checks, one module each: :mod:`ifd.jsbsim.circle` (the circle every check starts from),
  :mod:`ifd.jsbsim.residuals` (check 1), :mod:`ifd.jsbsim.flight` and :mod:`ifd.jsbsim.modes` (check 2),
  :mod:`ifd.jsbsim.turn_trim` (check 3), :mod:`ifd.jsbsim.signs` (check 4);
* :mod:`ifd.jsbsim.suite` -- :func:`~ifd.jsbsim.suite.run_suite`, every check part by part;
  :mod:`ifd.jsbsim.verdict` -- the suite against tolerances (``ifd check``'s exit code);
* :mod:`ifd.jsbsim.results` -- the frozen result types, each with ``to_summary()`` (the JSON);
* unmodified JSBSim aircraft (issue 12): :mod:`ifd.jsbsim.foreign` (their bridge, the other module with property
  names; split into :mod:`ifd.jsbsim.foreign_locate`, :mod:`ifd.jsbsim.foreign_engines`,
  :mod:`ifd.jsbsim.foreign_trim`, :mod:`ifd.jsbsim.foreign_types`; :mod:`ifd.jsbsim.loading` shared with the
  bridge), :mod:`ifd.jsbsim.shipped_conditions` (the six aircraft of the issue and their conditions),
  :mod:`ifd.jsbsim.probe` and :mod:`ifd.jsbsim.identify` (an IFD model identified by probing),
  :mod:`ifd.jsbsim.steady` (the IFD answer for a steady flight), :mod:`ifd.jsbsim.identified_file` (the
  parameter file, the ``jsbsim:NAME`` hook), :mod:`ifd.jsbsim.trim_compare` and :mod:`ifd.jsbsim.trim_grid`
  (against FGTrim).
* closed-loop flight (issue 13): :mod:`ifd.jsbsim.fly` with :mod:`ifd.jsbsim.actuators` (rate- and position-limited
  actuators in the model) and :mod:`ifd.jsbsim.fly_results`; :mod:`ifd.jsbsim.path_residuals` (the IFD along
  any path in wind, every sample put into JSBSim).
"""
