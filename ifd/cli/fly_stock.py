"""``ifd fly --aircraft jsbsim:NAME``: the path flown on the unmodified JSBSim aircraft, with the exact, the
closed-form and no feed-forward on the same controller (:mod:`ifd.jsbsim.fly.stock_flight`).

The path options are ``ifd fly``'s, with a stock aircraft's defaults: the identification speed, a 300 m circle
(400 m helix) on a 400 m tether at 500 N, the anchor below the path's mean height by the identification altitude.
Text: the set-up, one line per feed-forward (RMS and largest position error, attitude error, saturation, how it
ended), the ratios and the exact feed-forward's residuals and cost; ``--json`` the same as one object. Exit 0 when
the exact feed-forward's flight was flown to the end, 1 when it stopped early or the IFD marks a sample flown
infeasible (without ``--allow-infeasible``), 2 on bad input.
"""
from __future__ import annotations

import json
import sys

from ifd.io.jsonsafe import jsonable
from ifd.jsbsim.fly.closed_loop import FlyError, InfeasiblePath
from ifd.jsbsim.fly.stock_flight import FlyStockError, NoExactTrim, StockComparison, fly_stock, identified_anchor_m
from ifd.jsbsim.stock.identified_file import IdentifiedFileError, parse_spec
from ifd.paths.sampled import TableWind
from . import CliError
from .defaults import defaults_text, inputs_summary
from .fly import PATHS
from .fly_paths import _Progress, _check_flight, build_path_and_wind, path_values
from .fly_inputs import fly_inputs

#: ``ifd fly`` options a stock aircraft's flight does not take, and why.
NOT_FOR_STOCK = {"no_feedforward": "the three feed-forwards are always compared",
                 "open_loop": "the three feed-forwards are always compared",
                 "mismatch": "the model is identified from the aircraft itself",
                 "turbulence": "not flown on a stock aircraft", "regeneration": "the stock propeller's own",
                 "residuals": "the exact feed-forward's residuals are always given", "out": "not written yet"}
_UNSET = {"no_feedforward": False, "open_loop": False, "mismatch": "", "turbulence": None, "regeneration": 0.0,
          "residuals": 0, "out": None}


def run_stock(args, given: dict) -> int:
    """The stock aircraft's flight; ``given``: which of ``ifd fly``'s tracked options were typed
    (:func:`ifd.cli.defaults.take`, already applied to ``args``)."""
    for key, why in NOT_FOR_STOCK.items():
        if getattr(args, key) != _UNSET[key]:
            raise CliError(f"--{key.replace('_', '-')}: not with a jsbsim: aircraft ({why})")
    try:
        _, cond = parse_spec(args.aircraft)
    except IdentifiedFileError as exc:
        raise CliError(str(exc)) from None

    def anchor(path):
        return args.anchor_height if args.anchor_height is not None else identified_anchor_m(cond, path,
                                                                                              args.revolutions,
                                                                                              args.dt)

    path, wind = build_path_and_wind(args, None, cond.speed_mps, anchor, given)
    args.anchor_height = anchor(path)
    _check_flight(args, path)
    inputs = fly_inputs(args, given, path_values(args, None, cond.speed_mps) if args.path in PATHS else None,
                        stock=True, csv_wind=isinstance(wind, TableWind))
    try:
        res = fly_stock(args.aircraft, path, wind=wind, laps=args.revolutions, dt_s=args.dt,
                        anchor_height_m=args.anchor_height, allow_infeasible=args.allow_infeasible,
                        progress=_Progress())
    except (InfeasiblePath, NoExactTrim) as exc:  # verdicts on the path, not user errors: exit 1, nothing flown
        raise CliError(str(exc), code=1) from None
    except (FlyError, FlyStockError) as exc:
        raise CliError(str(exc)) from None
    if args.json:
        json.dump(jsonable(res.to_summary() | {"inputs": inputs_summary(inputs)}), sys.stdout, allow_nan=False)
        sys.stdout.write("\n")
    else:
        print(defaults_text(inputs))
        print_comparison(res)
    return 1 if res.flights["exact"].diverged else 0


def print_comparison(res: StockComparison) -> None:
    """The comparison in a few lines, read from the typed results."""
    p = res.plan
    if p.feasible_fraction < 1.0:
        print(f"IFD-infeasible at {100 * p.infeasible_fraction:.1f} % of the {p.samples} samples flown "
              f"({p.reason_text()}); flown with --allow-infeasible")
    if not res.exact.converged.all():
        print(f"no exact trim (the unmodified aircraft) at {res.exact.unsolved_text()}; flown with --allow-infeasible")
    f0 = next(iter(res.flights.values()))
    on = res.path.get("path")
    on = f"the path of {res.path.get('source')}" if on == "table" else on  # a CSV path: its file
    print(f"{res.aircraft} (the unmodified JSBSim aircraft) on {on}, {f0.total.duration_s:.4g} s "
          f"at dt = {res.dt_s:.4g} s, anchor {res.anchor_height_m:.5g} m above sea level; the same controller:")
    for name, f in res.flights.items():
        t = f.total
        sat = max(t.saturation_fraction.values())
        print(f"  {name:<12} position error rms {t.rms_position_error_m:.3g} m, max {t.max_position_error_m:.3g} m; "
              f"attitude max {t.max_attitude_error_deg:.3g} deg; saturation {100 * sat:.1f} %; {f.stop_reason}")
    e = res.exact
    print(f"RMS ratio exact / none {res.ratio('exact', 'none'):.3g}, exact / closed-form "
          f"{res.ratio('exact', 'closed-form'):.3g}; exact feed-forward at {e.throttle.size} samples: "
          f"{int(e.converged.sum())} converged, max residual {float(e.max_residual.max()):.2e}, "
          f"{e.throttle.size / e.seconds:.0f} samples/s")
