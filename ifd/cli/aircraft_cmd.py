"""``ifd aircraft build NAME|--all``: write ``aircraft/NAME/NAME.xml`` (and ``planet.xml``) from the TOML."""
from __future__ import annotations

from . import CliError
from .import_jsbsim import register_action as _register_import_jsbsim


def register(subparsers) -> None:
    p = subparsers.add_parser("aircraft", help="aircraft definitions: build the JSBSim XML from the TOML")
    sub = p.add_subparsers(dest="aircraft_command", metavar="ACTION")
    b = sub.add_parser("build", help="generate aircraft/NAME/NAME.xml and planet.xml from NAME.toml")
    b.add_argument("name", nargs="?", help="aircraft name (aircraft/NAME/NAME.toml) or path to a TOML file")
    b.add_argument("--all", action="store_true", help="every aircraft/NAME/NAME.toml in the repository")
    b.add_argument("--out", help="output folder (default: beside the TOML file)")
    b.set_defaults(func=_build)
    _register_import_jsbsim(sub)  # ifd aircraft import-jsbsim (issue 12)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def _build(args) -> int:
    from ..jsbsim import model

    if args.all == bool(args.name):
        raise CliError("give either an aircraft NAME or --all")
    names = model.all_aircraft_names() if args.all else [args.name]
    if not names:
        raise CliError("no aircraft/NAME/NAME.toml found")
    for name in names:
        for path in model.build(name, args.out):
            print(path)
    return 0
