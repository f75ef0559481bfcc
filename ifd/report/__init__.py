"""Validation report, summary and regression (layer: comparison and output).

- :mod:`ifd.report.case` -- case files (TOML) and the embedded default case.
- :mod:`ifd.report.sections` -- one producer per section, each from the results of another layer; a missing
  producer is shown as "not available" and its checks count as not run.
- :mod:`ifd.report.figures`, :mod:`ifd.report.render` -- PNG/SVG figures, html and markdown.
- :mod:`ifd.report.writer` -- the atomic report folder; :mod:`ifd.report.build` -- the whole run.
- :mod:`ifd.report.regress` -- compare two summary.json files leaf by leaf.
"""
from .case import DEFAULT_CASE_TOML, Case, CaseError, default_case, load_case  # noqa: F401
from .build import SCHEMA_VERSION, write_report  # noqa: F401
