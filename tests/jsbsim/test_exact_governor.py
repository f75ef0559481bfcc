"""The constant-speed governor's fixed point (``SteadyEngines._solve_governor``) on hand-set RPM readings: no JSBSim,
so each path of the search is reached on purpose."""
from __future__ import annotations

import pytest

from ifd.jsbsim.exact.engines import Governor, SteadyEngines


class _Blade:
    """The one property the search reads itself: the blade angle it starts from."""

    def __init__(self, deg: float):
        self.deg = deg

    def get(self, name: str) -> float:
        assert name.endswith("/blade-angle"), name
        return self.deg


def _engines(start_deg: float, readings: list) -> tuple[SteadyEngines, list]:
    """A SteadyEngines whose settled RPM at each asked blade angle is the next of ``readings``; returns it and the
    list of the blade angles asked."""
    eng = object.__new__(SteadyEngines)
    eng.fa, eng.fast, eng._slope = _Blade(start_deg), False, {}
    asked, it = [], iter(readings)

    def rpm_of(g, pitch):
        asked.append(pitch)
        return next(it)

    eng._rpm_of = rpm_of
    return eng, asked


def test_a_reading_that_flips_on_the_stop_rests_there():
    """Started on the coarse stop (27 deg) with the RPM above the lever's, the search steps coarser, i.e. nowhere:
    JSBSim's propeller then read 2600 rpm where it had read 2800 (its steady state depends on its history). The
    search rests on the stop; it divided by a zero bracket before (c310 level at 77.2 m/s, 1000 m, gear down:
    ZeroDivisionError out of ``ifd trim``)."""
    eng, asked = _engines(27.0, [2800.0, 2600.0, 2600.0])
    g = Governor(engine=0, rpm_req=2700.0, pitch_min_deg=11.0, pitch_max_deg=27.0)
    assert eng._solve_governor(g) == 27.0
    assert asked == [27.0]  # the one reading at the start: no step beyond the stop is asked for


def test_a_root_inside_the_range_is_found():
    """RPM falling linearly with the blade angle (2900 rpm at 15 deg, -100 rpm a degree): 2700 rpm at 17 deg."""
    eng, _ = _engines(15.0, [])
    eng._rpm_of = lambda g, pitch: 2900.0 - 100.0 * (pitch - 15.0)
    g = Governor(engine=0, rpm_req=2700.0, pitch_min_deg=11.0, pitch_max_deg=27.0)
    assert eng._solve_governor(g) == pytest.approx(17.0, abs=1e-9)
