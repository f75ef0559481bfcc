"""Atomic report folders: everything is written into a temporary sibling folder and moved into place at the end.

``with atomic_dir(out) as tmp: ...`` yields a fresh folder next to ``out`` (same file system, so the final
rename is atomic). On success the previous ``out`` is renamed aside, the new folder renamed to ``out`` and
the old one deleted; on any exception the temporary folder is deleted and ``out`` is left exactly as it was.
"""
from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import shutil
import tempfile
from pathlib import Path

from ..jsonsafe import jsonable


class ReportWriteError(ValueError):
    """The report could not be written (the previous report is untouched)."""


@contextlib.contextmanager
def atomic_dir(out: str | os.PathLike):
    out = Path(out).resolve()
    parent = out.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ReportWriteError(f"cannot create {parent} ({exc.strerror})") from None
    if out.exists() and not out.is_dir():
        raise ReportWriteError(f"{out} exists and is not a folder")
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".tmp-{out.name}-", dir=parent))
    except OSError as exc:
        raise ReportWriteError(f"cannot write into {parent} ({exc.strerror})") from None
    try:
        yield tmp
        os.chmod(tmp, 0o755)
        old = None
        if out.exists():
            old = Path(tempfile.mkdtemp(prefix=f".tmp-{out.name}-old-", dir=parent))
            os.rmdir(old)
            os.rename(out, old)
        try:
            os.rename(tmp, out)
        except OSError:
            if old is not None:
                os.rename(old, out)
            raise
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def write_json(path: Path, obj) -> None:
    path.write_text(json.dumps(jsonable(obj), indent=2, sort_keys=False, allow_nan=False) + "\n")


def fmt_csv(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("nan" if math.isnan(v) else ("inf" if v > 0 else "-inf"))
    return "" if v is None else str(v)


def write_csv(path: Path, columns: list[str], rows: list[list]) -> None:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for r in rows:
        w.writerow([fmt_csv(jsonable(v)) for v in r])
    path.write_text(buf.getvalue())
