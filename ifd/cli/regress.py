"""``ifd regress``: compare a summary.json with a baseline, leaf by leaf; exit 0 / 1 (moved) / 2 (unusable)."""
from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from . import CliError


def register(sub) -> None:
    p = sub.add_parser("regress", help="compare a report summary with a baseline (exit 0 same, 1 moved, 2 bad input)",
                       description="Compare every numeric leaf of a summary.json with a baseline using "
                                   "|new - old| <= atol + rtol |old| (per-key tolerances from --tolerances); print "
                                   "what moved and by how much. Exit 0 when all are within tolerance, 1 otherwise, "
                                   "2 for unusable input.")
    p.add_argument("--baseline", required=True, metavar="FILE", help="baseline summary.json")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--summary", metavar="FILE", help="summary.json to check (default: reports/latest/summary.json)")
    src.add_argument("--case", metavar="FILE.toml", help="run this case now (into a temporary folder) and check it")
    p.add_argument("--rtol", type=float, help="relative tolerance (default 1e-9, or the tolerance file's)")
    p.add_argument("--atol", type=float, help="absolute tolerance (default 1e-12, or the tolerance file's)")
    p.add_argument("--tolerances", metavar="FILE.toml", help="per-key tolerances and ignore patterns")
    p.add_argument("--json", action="store_true", help="print the differences as JSON")
    p.add_argument("--update", action="store_true",
                   help="after comparing, replace the baseline file with the new summary (atomic) and exit 0")
    p.set_defaults(func=run)


def run(args) -> int:
    import json

    from ..report import regress as rg

    try:
        tol = rg.load_tolerances(args.tolerances, args.rtol, args.atol)
        base = None
        if not (args.update and not Path(args.baseline).exists()):
            try:
                base = rg.load_summary(args.baseline)
            except rg.RegressError:
                if not args.update:
                    raise
        if args.case:
            from ..report import load_case, write_report

            case = load_case(args.case)
            with tempfile.TemporaryDirectory(prefix="ifd-regress-") as tmp:
                write_report(case, Path(tmp) / "report", lambda m: print(f"ifd regress: {m}", file=sys.stderr))
                new = rg.load_summary(Path(tmp) / "report" / "summary.json")
        else:
            new = rg.load_summary(args.summary or "reports/latest/summary.json")
        try:
            cmp = rg.compare(base, new, tol) if base is not None else None
        except rg.RegressError:
            if not args.update:
                raise
            cmp = None
    except rg.RegressError as exc:
        raise CliError(str(exc)) from None
    if args.update:
        from ..report.writer import write_json

        dest = Path(args.baseline)
        dest.parent.mkdir(parents=True, exist_ok=True)
        tmpf = dest.with_name(f".tmp-{dest.name}")
        write_json(tmpf, new)
        tmpf.replace(dest)
        if cmp is not None:
            print(rg.format_table(cmp))
        print(f"ifd regress: baseline {dest} updated")
        return 0
    if args.json:
        print(json.dumps({"ok": cmp.ok, "compared": cmp.compared,
                          "differences": [vars(d) for d in cmp.differences]}, indent=2, default=str))
    else:
        print(rg.format_table(cmp))
    return 0 if cmp.ok else 1
