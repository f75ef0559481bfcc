"""The run of ``ifd trim`` (its options: :mod:`ifd.cli.trim`): the exact trim of an unmodified JSBSim aircraft,
beside the closed-form IFD and FGTrim, the verdict first."""
from __future__ import annotations

import json
import math
import sys

from ifd.io.jsonsafe import jsonable
from ifd.jsbsim.exact.engines import EngineError
from ifd.jsbsim.exact.tables import table_ranges
from ifd.jsbsim.exact.text import report_lines
from ifd.jsbsim.exact.exact_trim import Motion, exact_trim

from . import CliError
from .defaults import Input, condition_inputs, defaults_text, inputs_summary, take
from .jsbsim_args import condition_from_args, open_aircraft
from .trim import CONSTRAINTS, MAX_BANK_DEG, MAX_CLIMB_DEG, TRACKED, TURN


def _inputs(args, given: dict) -> list[Input]:
    """The condition, the climb, the turn (or straight flight) and the constraint, given or defaulted."""
    out = condition_inputs(args, given)
    out.append(Input("climb_deg", "climb", float(args.climb_deg), "deg", given["climb_deg"],
                     "" if given["climb_deg"] else "level"))
    turn = next((d for d in TURN if getattr(args, d) is not None), None)
    if turn is None:
        out.append(Input("bank_deg", "bank", 0.0, "deg", False,
                         "straight: no --bank-deg, --turn-rate-dps or --load-factor"))
    else:
        key, label, unit = TURN[turn]
        out.append(Input(key, label, float(getattr(args, turn)), unit))
    out.append(Input("constraint", "constraint", args.constraint, "", given["constraint"],
                     "" if given["constraint"] else "zero sideslip, the IFD's coordinated flight"))
    return out


def _check(args) -> None:
    if not (math.isfinite(args.climb_deg) and abs(args.climb_deg) <= MAX_CLIMB_DEG):
        raise CliError(f"--climb-deg must be between -{MAX_CLIMB_DEG:g} and {MAX_CLIMB_DEG:g} deg, "
                       f"got {args.climb_deg:g}")
    if args.bank_deg is not None and not (math.isfinite(args.bank_deg) and abs(args.bank_deg) < MAX_BANK_DEG):
        raise CliError(f"--bank-deg must be above -{MAX_BANK_DEG:g} and below {MAX_BANK_DEG:g} deg, "
                       f"got {args.bank_deg:g}")
    if args.turn_rate_dps is not None and not (math.isfinite(args.turn_rate_dps) and abs(args.turn_rate_dps) < 90):
        raise CliError(f"--turn-rate-dps must be below 90 deg/s in magnitude, got {args.turn_rate_dps:g}")
    if args.load_factor is not None and not (math.isfinite(args.load_factor) and 0.0 <= args.load_factor <= 20.0):
        raise CliError(f"--load-factor must be between 0 and 20, got {args.load_factor:g}")
    if args.load_factor is not None and args.constraint == "euler-roll":
        raise CliError("--load-factor flies wings level at zero sideslip: --constraint euler-roll does not apply")


def _check_envelope(fa, cond) -> None:
    """Refuse a Mach number or an altitude beyond every table of the aircraft that takes it (JSBSim would hold its
    tables there)."""
    ranges = table_ranges(fa.source_dir / f"{fa.name}.xml")
    if "altitude" in ranges and not ranges["altitude"][0] <= cond.altitude_m <= ranges["altitude"][1]:
        lo, hi = ranges["altitude"]
        raise CliError(f"--altitude-m {cond.altitude_m:g} is beyond {fa.name}'s tables ({lo:g} to {hi:g} m)")
    if "mach" not in ranges:
        return
    fa.set_state(vt_mps=cond.speed_mps, altitude_m=cond.altitude_m, alpha_rad=0.0)
    fa.run_ic()
    mach = fa.get("velocities/mach")
    lo, hi = ranges["mach"]
    if not lo <= mach <= hi:
        raise CliError(f"--speed-mps {cond.speed_mps:g} at --altitude-m {cond.altitude_m:g} is Mach {mach:.4g}, "
                       f"beyond {fa.name}'s tables (Mach {lo:g} to {hi:g})")


def run(args) -> int:
    given = {d: take(args, d)[1] for d in TRACKED}
    cond = condition_from_args(args)
    _check(args)
    inputs = _inputs(args, given)
    fa = open_aircraft(args.jsbsim_aircraft, cond)  # one JSBSim refuses is refused before any progress output
    try:
        _check_envelope(fa, cond)
        if given["climb_deg"] and not fa.n_engines:
            raise CliError(f"--climb-deg: {fa.name} has no engine: its steady flight is the glide whose angle the "
                           "exact trim solves (an answer, not an input)")
    finally:
        fa.close()
    rad = lambda x: None if x is None else math.radians(x)  # noqa: E731
    motion = Motion(cond.speed_mps, cond.altitude_m, climb_rad=math.radians(args.climb_deg),
                    bank_rad=rad(args.bank_deg), turn_rate_radps=rad(args.turn_rate_dps),
                    load_factor=args.load_factor, constraint=CONSTRAINTS[args.constraint])
    print(f"ifd trim: identifying {args.jsbsim_aircraft} and trimming ...", file=sys.stderr)
    try:
        run = exact_trim(args.jsbsim_aircraft, cond, motion, with_fgtrim=not args.no_fgtrim)
    except EngineError as exc:  # not bad input: the aircraft's engines have no steady state to trim at
        verdict = f"verdict: NO EXACT TRIM: {exc}"
        if args.json:
            json.dump(jsonable({"verdict": verdict, "converged": False, "reason": str(exc),
                                "inputs": inputs_summary(inputs)}), sys.stdout, allow_nan=False)
            sys.stdout.write("\n")
        else:
            print(verdict)
            print(defaults_text(inputs))
        return 1
    if args.json:
        json.dump(jsonable(run.to_summary() | {"inputs": inputs_summary(inputs)}), sys.stdout, allow_nan=False)
        sys.stdout.write("\n")
    else:
        first, *rest = report_lines(run)  # the verdict first, then what was taken by default
        print("\n".join([first, defaults_text(inputs), *rest]))
    return 0 if run.converged else 1
