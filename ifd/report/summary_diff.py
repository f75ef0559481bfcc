"""Compare two summary.json files leaf by leaf (``ifd regress``).

Every numeric leaf of the baseline is compared with the same path in the new summary with
``|new - old| <= atol + rtol |old|`` (numpy's ``isclose`` rule). NaN (``null`` in strict JSON) against a number
is a difference; NaN against NaN is equal, and the verdict line counts those leaves. Booleans must be
equal. A leaf missing from the new summary fails; a leaf only in the new summary is listed as added (it does
not fail: new results are not a regression). Strings are compared only for paths listed in
``exact_strings`` (e.g. verdict words), others are ignored (timestamps, paths). The verdict's counts are taken
over the baseline's checks (:func:`_counts_over_baseline_checks`): a check added since is listed, not counted.
The text (:func:`format_table`) leads with the verdict and its counts, then lists what moved beyond tolerance.

Per-key tolerances come from a TOML file::

    rtol = 1e-9            # defaults for every numeric leaf
    atol = 1e-12
    ignore = ["timings_s.*", "generated_utc", "git_commit", "versions.*"]   # glob patterns on dotted paths
    exact_strings = ["verdict.overall", "sections.*.status"]
    [keys]                 # the first matching pattern wins
    "sections.jsbsim_flight.*" = { rtol = 1e-6, atol = 1e-9 }

Paths are dotted with list indices in brackets: ``sections.ifd.results.solutions[2].alpha_deg``.
A check's ``margin`` (``|value| / tolerance``) that no pattern names is allowed its value's and its tolerance's
allowances carried through that quotient (:func:`_allowed`), not a tolerance of its own.

Keys renamed since a baseline was written are compared under their new name (:data:`ALIASES`, old -> new,
applied to every dotted segment of both summaries), so a committed baseline keeps passing after a rename.
A summary without the sections every report has (:data:`REPORT_KEYS`), or a comparison with no comparable
leaf, is unusable (exit 2), never a pass.
"""
from __future__ import annotations

import fnmatch
import functools
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from ifd.io.tomlfile import read_toml

#: Leaves that change on every run and are never a regression.
DEFAULT_IGNORE = ("generated_utc", "git_commit", "timings_s", "timings_s.*", "versions.*", "inputs.case.source",
                  "sections.*.reason", "*.detail", "*.wall_s", "*wall_s", "*cpu_s", "*precompute_s",
                  "*realtime_factor", "*realtime_factor_wall",
                  # wall times of the JSBSim aircraft (identification, FGTrim, a row): they measure the machine
                  "*.seconds", "*seconds_compare", "*identification_seconds", "checks.*_identification_s.value")
DEFAULT_EXACT_STRINGS = ("verdict.overall", "sections.*.status", "checks.*.status")
#: The top-level keys every ``ifd report`` summary has.
REPORT_KEYS = ("schema_version", "inputs", "verdict", "checks", "sections")
#: Renamed keys, old spelling -> new (the project's unit suffixes: ``_mps`` for m/s, ``_mps2`` for m/s^2).
ALIASES = {
    "speed_ms": "speed_mps",
    "g_ms2": "g_mps2",
    "speed_err_ms": "speed_err_mps",
    "max_speed_error_ms": "max_speed_error_mps",
    "min_resolved_vertical_speed_ms": "min_resolved_vertical_speed_mps",
}


class RegressError(ValueError):
    """Unusable input (missing file, not JSON, no schema_version, bad tolerance file): exit code 2."""


@dataclass
class Tolerances:
    rtol: float = 1e-9
    atol: float = 1e-12
    ignore: tuple = DEFAULT_IGNORE
    exact_strings: tuple = DEFAULT_EXACT_STRINGS
    keys: list = field(default_factory=list)  # [(pattern, rtol, atol)]

    def for_path(self, path: str) -> tuple[float, float]:
        return self.named(path) or (self.rtol, self.atol)

    def named(self, path: str) -> tuple[float, float] | None:
        """``(rtol, atol)`` of the first ``[keys]`` pattern matching ``path``; None where none does."""
        for pat, r, a in self.keys:
            if fnmatch.fnmatchcase(path, pat):
                return r, a
        return None

    def ignored(self, path: str) -> bool:
        return _globs(self.ignore).match(path) is not None

    def exact(self, path: str) -> bool:
        return _globs(self.exact_strings).match(path) is not None


@functools.lru_cache(maxsize=32)
def _globs(patterns: tuple) -> re.Pattern:
    """One compiled regex matching what any of the glob ``patterns`` matches (``fnmatchcase``, once per leaf)."""
    return re.compile("|".join(f"(?:{fnmatch.translate(p)})" for p in patterns) or "(?!)")


def _tol_number(v, what: str, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
        raise RegressError(f"{where}: {what} must be a finite number >= 0, got {v!r}")
    return float(v)


def _tol_patterns(v, what: str, where: str) -> tuple:
    if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
        raise RegressError(f"{where}: {what} must be a list of glob patterns (strings), got {v!r}")
    return tuple(v)


def load_tolerances(path: str | Path | None, rtol: float | None = None, atol: float | None = None) -> Tolerances:
    """Tolerances from a TOML file (see the module docstring); every value of the wrong type is refused."""
    tol = Tolerances()
    if path is not None:
        p = Path(path)
        where = f"tolerance file {p}"
        data = read_toml(p, where, RegressError)
        known = ("rtol", "atol", "ignore", "exact_strings", "keys")
        for k in data:
            if k not in known:
                raise RegressError(f"{where}: unknown key {k!r} (known: {', '.join(known)})")
        tol.rtol = _tol_number(data.get("rtol", tol.rtol), "rtol", where)
        tol.atol = _tol_number(data.get("atol", tol.atol), "atol", where)
        tol.ignore = tuple(DEFAULT_IGNORE) + _tol_patterns(data.get("ignore", []), "ignore", where)
        tol.exact_strings = tuple(DEFAULT_EXACT_STRINGS) + _tol_patterns(data.get("exact_strings", []),
                                                                         "exact_strings", where)
        keys = data.get("keys", {})
        if not isinstance(keys, dict):
            raise RegressError(f"{where}: keys must be a [keys] table, got {keys!r}")
        for pat, spec in keys.items():
            if not isinstance(spec, dict):
                raise RegressError(f"{where}: [keys] {pat!r} must be {{ rtol = ..., atol = ... }}, got {spec!r}")
            for k in spec:
                if k not in ("rtol", "atol"):
                    raise RegressError(f"{where}: [keys] {pat!r}: unknown key {k!r} (known: rtol, atol)")
            tol.keys.append((pat, _tol_number(spec.get("rtol", tol.rtol), f"[keys] {pat!r} rtol", where),
                             _tol_number(spec.get("atol", tol.atol), f"[keys] {pat!r} atol", where)))
    if rtol is not None:
        tol.rtol = _tol_number(rtol, "--rtol", "ifd regress")
    if atol is not None:
        tol.atol = _tol_number(atol, "--atol", "ifd regress")
    return tol


#: How deep a summary's JSON may nest (an ifd summary nests a few levels; the limit keeps every walk over it,
#: :func:`flatten` among them, far from Python's recursion limit).
MAX_DEPTH = 64


def _depth(obj) -> int:
    """How deep ``obj`` (parsed JSON) nests: 0 for a leaf (counted without recursion)."""
    deepest, stack = 0, [(obj, 0)]
    while stack:
        o, d = stack.pop()
        deepest = max(deepest, d)
        if d <= MAX_DEPTH and isinstance(o, (dict, list)):
            stack.extend((v, d + 1) for v in (o.values() if isinstance(o, dict) else o))
    return deepest


def load_summary(path: str | Path, require_report_keys: bool = True) -> dict:
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise RegressError(f"summary file {p} does not exist") from None
    except IsADirectoryError:
        raise RegressError(f"summary file {p} is a folder") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise RegressError(f"summary file {p}: cannot read ({exc})") from None
    except json.JSONDecodeError as exc:
        raise RegressError(f"summary file {p}: not valid JSON ({exc})") from None
    except RecursionError:
        data = None
    if data is None or _depth(data) > MAX_DEPTH:
        raise RegressError(f"summary file {p}: nested more than {MAX_DEPTH} levels deep (not an ifd summary.json); "
                           "unusable")
    if not isinstance(data, dict) or "schema_version" not in data:
        raise RegressError(f"summary file {p}: no schema_version (not an ifd summary.json)")
    if require_report_keys:
        missing = [k for k in REPORT_KEYS if not isinstance(data.get(k), dict) and k != "schema_version"]
        if missing:
            raise RegressError(f"summary file {p}: no {', '.join(missing)} (every ifd report summary has them); "
                               "unusable")
    return data


def flatten(obj, prefix: str = "") -> dict:
    """``{dotted.path[i]: leaf}`` of a JSON tree (dict keys sorted by insertion, list items by index)."""
    out = {}
    if isinstance(obj, dict):
        if not obj and prefix:
            out[prefix] = obj
        for k, v in obj.items():
            out.update(flatten(v, f"{prefix}.{k}" if prefix else str(k)))
    elif isinstance(obj, list):
        if not obj and prefix:
            out[prefix] = obj
        for i, v in enumerate(obj):
            out.update(flatten(v, f"{prefix}[{i}]"))
    else:
        out[prefix] = obj
    return out


@dataclass
class Difference:
    path: str
    kind: str  # moved | missing | added | type | changed
    old: object = None
    new: object = None
    abs_diff: float | None = None
    rel_diff: float | None = None
    allowed: float | None = None  # atol + rtol |old|
    fails: bool = True


@dataclass(frozen=True)
class Leaf:
    """One numeric leaf compared: ``|new - old|`` against ``allowed = atol + rtol |old|``."""

    path: str
    old: float
    new: float
    abs_diff: float
    allowed: float

    @property
    def margin(self) -> float | None:
        """``|new - old| / allowed`` (1 at the tolerance, 0 unmoved); None when nothing is allowed."""
        return self.abs_diff / self.allowed if self.allowed > 0 else None


@dataclass
class Comparison:
    compared: int
    differences: list
    both_null: int = 0  # leaves NaN (null) in both summaries: equal
    numeric: list = field(default_factory=list)  # every numeric leaf compared (:class:`Leaf`)
    held: int = 0  # leaves equal without a margin to show: booleans, exact strings (NaN in both: ``both_null``)


    @property
    def moved_within(self) -> int:
        """Numeric leaves that moved, by no more than their tolerance."""
        return sum(1 for x in self.numeric if 0 < x.abs_diff <= x.allowed)

    def count(self, *kinds: str) -> int:
        return sum(1 for d in self.differences if d.kind in kinds)

    @property
    def failures(self) -> list:
        return [d for d in self.differences if d.fails]

    @property
    def ok(self) -> bool:
        return not self.failures


def _is_num(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _missing_root(path: str, new: dict) -> str:
    """The shortest prefix of ``path`` that the new summary lacks."""
    parts = re.findall(r"[^.\[\]]+|\[\d+\]", path)
    node, acc = new, ""
    for p in parts:
        if p.startswith("["):
            i = int(p[1:-1])
            acc += p
            if not isinstance(node, list) or i >= len(node):
                return acc
            node = node[i]
        else:
            acc = f"{acc}.{p}" if acc else p
            if not isinstance(node, dict) or p not in node:
                return acc
            node = node[p]
    return acc


def _null_nan(x):
    return None if isinstance(x, float) and math.isnan(x) else x


#: A dotted segment spelled the old way (:data:`ALIASES`): the whole segment, between separators.
_ALIAS_RE = re.compile(r"(?<![^.\[\]])(" + "|".join(map(re.escape, ALIASES)) + r")(?![^.\[\]])")


def _rename(path: str) -> str:
    return _ALIAS_RE.sub(lambda m: ALIASES[m.group(0)], path)


def _canonical(flat: dict) -> dict:
    """Flattened leaves with every renamed key segment spelled the new way (:data:`ALIASES`)."""
    return {_rename(p): v for p, v in flat.items()}


#: The verdict's counts (``verdict.passed`` ...) and the check status each counts.
VERDICT_COUNTS = {"passed": "pass", "failed": "fail", "not_run": "not_run", "info": "info"}


def _counts_over_baseline_checks(baseline: dict, new: dict) -> dict:
    """``new`` with its verdict counts taken over the baseline's checks only.

    A check added since the baseline is listed as added (not a regression); counting it in ``verdict.passed``
    would make every new check a difference. Each baseline check's status is compared on its own
    (``checks.*.status``) and ``verdict.overall`` stays exact, so a new failing check still changes the verdict.
    """
    checks_b, checks_n, verdict = baseline.get("checks"), new.get("checks"), new.get("verdict")
    if not (isinstance(checks_b, dict) and isinstance(checks_n, dict) and isinstance(verdict, dict)):
        return new
    shared = [c for k, c in checks_n.items() if k in checks_b and isinstance(c, dict)]
    counts = {k: sum(c.get("status") == st for c in shared) for k, st in VERDICT_COUNTS.items() if k in verdict}
    return {**new, "verdict": {**verdict, **counts}}


def _allowed(path: str, old: float, base: dict, tol: Tolerances) -> float:
    """``|new - old|`` allowed for the numeric leaf ``path`` of the (flattened) baseline ``base``: ``atol + rtol |old|``
    of the first matching pattern. A check's margin (``|value| / tolerance``, derived from the two) that no pattern
    names is allowed what its value and tolerance are allowed, carried through that quotient: a value that is
    rounding noise has a margin that is rounding noise too."""
    if path.startswith("checks.") and path.endswith(".margin") and tol.named(path) is None:
        check = path[:-len(".margin")]
        value, limit = base.get(check + ".value"), base.get(check + ".tolerance")
        if _is_num(value) and _is_num(limit) and limit > 0:
            dv, dl = (_allowed(check + k, abs(float(x)), base, tol) for k, x in ((".value", value),
                                                                                 (".tolerance", limit)))
            return dv / limit + abs(value) * dl / (limit * limit)
    r, a = tol.for_path(path)
    return a + r * abs(old)


def compare(baseline: dict, new: dict, tol: Tolerances) -> Comparison:
    if baseline.get("schema_version") != new.get("schema_version"):
        raise RegressError(f"schema_version differs: baseline {baseline.get('schema_version')!r}, "
                           f"new {new.get('schema_version')!r}")
    new = _counts_over_baseline_checks(baseline, new)
    fb, fn = _canonical(flatten(baseline)), _canonical(flatten(new))
    diffs: list[Difference] = []
    numeric: list[Leaf] = []
    n = 0
    both_null = held = 0
    missing_roots: list[str] = []
    for path, old in fb.items():
        if tol.ignored(path) or path == "schema_version":  # schema_version: checked above, not a result
            continue
        if path not in fn:
            root = _missing_root(path, new)
            if root not in missing_roots:  # one line per missing subtree, not one per leaf
                missing_roots.append(root)
                diffs.append(Difference(root, "missing", old if root == path else "(subtree)", None))
            continue
        cur = fn[path]
        old, cur = _null_nan(old), _null_nan(cur)
        if old is None or cur is None:  # NaN/inf are stored as null; NaN against a number is a difference
            n += 1
            if (old is None) != (cur is None):
                diffs.append(Difference(path, "changed", old, cur))
            else:
                both_null += 1
            continue
        if isinstance(old, bool) or isinstance(cur, bool):
            n += 1
            if old is not cur:
                diffs.append(Difference(path, "changed", old, cur))
            else:
                held += 1
            continue
        if _is_num(old):
            n += 1
            if not _is_num(cur):
                diffs.append(Difference(path, "type", old, cur))
                continue
            d = abs(float(cur) - float(old))
            allowed = _allowed(path, float(old), fb, tol)
            numeric.append(Leaf(path, float(old), float(cur), d, allowed))
            if d > allowed:
                rel = d / abs(float(old)) if old != 0 else math.inf
                diffs.append(Difference(path, "moved", old, cur, d, rel, allowed))
            continue
        if isinstance(old, str):
            if tol.exact(path):
                n += 1
                if cur != old:
                    diffs.append(Difference(path, "changed", old, cur))
                else:
                    held += 1
            continue
        # empty list/dict leaves
        if type(old) is not type(cur) or old != cur:
            diffs.append(Difference(path, "changed", old, cur))
    for path in fn:
        if path not in fb and not tol.ignored(path):
            diffs.append(Difference(path, "added", None, fn[path], fails=False))
    return Comparison(n, diffs, both_null, numeric, held)


def _short(v) -> str:
    if _is_num(v):
        return f"{v:.10g}"
    s = json.dumps(v) if not isinstance(v, str) else v
    return s if len(s) <= 40 else s[:37] + "..."


def verdict_line(cmp: Comparison) -> str:
    """The first line: the verdict and the counts it rests on."""
    nf = len(cmp.failures)
    word = f"REGRESSION ({nf} beyond tolerance or missing)" if nf else "PASS (all within tolerance)"
    return (f"verdict: {word}; {cmp.compared} leaves compared: {cmp.moved_within} moved within tolerance, "
            f"{cmp.count('moved', 'changed', 'type')} beyond tolerance, {cmp.count('added')} added, "
            f"{cmp.count('missing')} removed" + (f", {cmp.both_null} NaN (null) in both, equal" if cmp.both_null else ""))


def difference_row(d: Difference, w: int) -> str:
    """One difference as the table prints it (also the message of its JUnit failure)."""
    st = "FAIL" if d.fails else "note"
    ad = "" if d.abs_diff is None else f"{d.abs_diff:.3e}"
    rd = "" if d.rel_diff is None else f"{d.rel_diff:.3e}"
    al = "" if d.allowed is None else f"{d.allowed:.3e}"
    return (f"{st:6s}  {d.kind:7s}  {d.path:{w}s}  {_short(d.old):>16s}  {_short(d.new):>16s}  "
            f"{ad:>10s}  {rd:>10s}  {al:>10s}")


def format_table(cmp: Comparison, verbose: bool = False) -> str:
    """The verdict and its counts first, then every failing difference; ``verbose``: the notes (added leaves) too."""
    lines = [verdict_line(cmp)]
    shown = sorted((d for d in cmp.differences if d.fails or verbose), key=lambda d: (not d.fails, d.kind, d.path))
    if shown:
        w = min(max(len(d.path) for d in shown), 90)
        lines.append(f"{'status':6s}  {'kind':7s}  {'key':{w}s}  {'baseline':>16s}  {'new':>16s}  {'|diff|':>10s}  "
                     f"{'rel':>10s}  {'allowed':>10s}")
        lines += [difference_row(d, w) for d in shown]
    notes = sum(1 for d in cmp.differences if not d.fails)
    if notes and not verbose:
        lines.append(f"({notes} notes (leaves added since the baseline) not listed; --verbose lists them)")
    return "\n".join(lines)
