"""Validation report, summary and regression (layer: comparison and output).

- :mod:`ifd.report.case` -- case files (TOML) and the embedded default case.
- :mod:`ifd.report.sections` -- one module per section, each rendering one result that
  :class:`ifd.report.sections.Context` computes once (with :mod:`ifd.compare`); a section whose input is switched
  off or absent says so and its checks count as not run.
- :mod:`ifd.report.figures`, :mod:`ifd.report.render` -- PNG/SVG figures (one style, one saver), html and markdown.
- :mod:`ifd.report.paper_folder` -- the seed reproduction's folder (``reports/paper/``, ``paper/`` in a report).
- :mod:`ifd.report.writer` -- the atomic report folder; :mod:`ifd.report.build` -- the whole run.
- :mod:`ifd.report.regress` -- compare two summary.json files leaf by leaf.
"""
from .case import DEFAULT_CASE_TOML, Case, CaseError, default_case, load_case  # noqa: F401
from .build import SCHEMA_VERSION, write_report  # noqa: F401
