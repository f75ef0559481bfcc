"""An FCS whose own state moves at zero time step, marched to rest at every evaluation of the exact trim.

JSBSim 1.3.3's FCS components take their time step when the aircraft loads, not from ``set_dt``, so an
``<integrator>`` keeps integrating through the exact trim's passes at zero time step, while the rest of the
aircraft stands still. Short_S23's boost controller is such a one: ``fcs/boost/throttle-adjustment-norm[i]``
integrates the difference between the manifold pressure and the boost its throttle lever asks for, and moves the
throttle position. Its state cannot be written (a value written into the property is overwritten by the
integrator's own state at the next pass), and the engine answers the moved throttle only when it is settled
(``GetSteadyState``), so the residual at a point depends on the evaluations before it: no function of the unknowns.

A trim with that FCS at rest is one where the integrator's input is zero (or its output clipped), with the engine
settled at the throttle position it leaves. :class:`FcsMarch` finds it the way the aircraft would: cycles of
``PASSES`` passes at zero time step (the FCS integrates, the state held), the engines settled, one pass read, until
JSBSim's six accelerations stop moving from one cycle to the next (the same relative 1e-13 as a certified
evaluation's passes). Measured on Short_S23 level at 77 m/s, 913 m: 12 to 29 cycles (0.6 to 1.5 thousand passes,
40-85 ms) from one throttle to another; the resting residual is the same to 2e-11 ft/s^2 whatever the cycle's
length (10 to 80 passes). Used only where the residual was seen to move at a fixed point
(:func:`ifd.jsbsim.exact.seed.solve_seeded`); an FCS that does not come to rest within ``CYCLES`` keeps its reason.
"""
from __future__ import annotations

import numpy as np

from ifd.numerics.stationary import stationary

#: Passes at zero time step per cycle (Short_S23's boost: a cycle cuts its error about threefold at 50; at 80 and
#: more the cycle overshoots on some throttles and takes longer).
PASSES = 50
#: Cycles at most before the FCS is said not to come to rest.
CYCLES = 60
#: Stationary: the accelerations' change over one cycle within this, relative (a certified evaluation's).
RTOL = 1e-13


class FcsMarch:
    """Marches the FCS of one :class:`ifd.jsbsim.exact.residual.ExactModel` to rest at the state it holds."""

    def __init__(self, model):
        self.model = model
        self.cycles = 0  # cycles of the last march
        self.at_rest = True  # whether the last march came to rest

    def run(self, y: np.ndarray) -> np.ndarray:
        """From the pass ``y`` at the state just written (engines settled): cycles until stationary; returns the
        last pass read. :attr:`at_rest` says whether it came to rest within :data:`CYCLES`."""
        m = self.model
        for c in range(CYCLES):
            for _ in range(PASSES):
                m._pass()
            m.engines.settle()
            prev, y = y, m._pass()
            if stationary(y, prev, RTOL, 6):
                self.cycles, self.at_rest = c + 1, True
                return y
        self.cycles, self.at_rest = CYCLES, False
        return y
