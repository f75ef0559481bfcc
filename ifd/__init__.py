"""ifd: geometric inverse flight dynamics on SO(3), tethered flight on spherical parallels, JSBSim cross-checks.

Layers (see ARCHITECTURE in the README): ``frames``/``polar``/``aircraft`` (foundations), ``aero``,
``moments``, ``dynamics``, ``balance``, ``existence`` (physics), ``inverse``, ``parallel`` (inversion),
``ifd.jsbsim`` (cross-check), ``ifd.report`` (comparison and output), ``ifd.cli`` (interfaces).
"""
__version__ = "0.1.0"
