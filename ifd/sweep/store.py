"""The sweep's output folder: the rows as a Parquet dataset written one chunk at a time, and what makes it resumable.

Layout of ``--out DIR``::

    DIR/.ifd-sweep          marker: the identity of the sweep (JSON of :meth:`SweepSpec.identity`)
    DIR/points/chunk-000042.parquet   the rows of chunk 42 (points 42*chunk_size ...), one file per chunk
    DIR/summary.json, DIR/index.html, DIR/figures/   written at the end

A chunk file appears only complete (temp file beside it, then rename; temp names start with a dot, which
Parquet readers skip). A chunk's file name is its identity, so a restarted sweep computes exactly the chunks
whose file is missing: no point is lost and none is written twice. The folder is refused when it holds
anything else than a sweep of the same identity (never destroy what the tool did not write).
"""
from __future__ import annotations

import json
import os
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from ..atomic import atomic_write_bytes, atomic_write_text
from ..jsonsafe import jsonable

MARKER = ".ifd-sweep"
POINTS = "points"
_CHUNK_RE = re.compile(r"^chunk-(\d{6,})\.parquet$")
FIGURES = "figures"
#: Files and folders the sweep writes at the end (a resumed sweep may replace them).
OUTPUTS = ("summary.json", "index.html", FIGURES)


class StoreError(ValueError):
    """An output folder the sweep cannot use (one line naming it)."""


def chunk_name(k: int) -> str:
    return f"chunk-{k:06d}.parquet"


def _is_ours(name: str) -> bool:
    return name in (MARKER, POINTS) or name in OUTPUTS or name.startswith(".")


class SweepStore:
    """The folder ``out`` of one sweep of identity ``identity`` (a JSON-ready dict)."""

    def __init__(self, out: str | os.PathLike, identity: dict):
        self.out = Path(out)
        self.identity = jsonable(identity)
        self.points_dir = self.out / POINTS

    def check(self) -> bool:
        """Refuse an unusable folder before any work; True when it holds a sweep to resume."""
        out = self.out
        if not out.exists():
            if not out.parent.is_dir():
                raise StoreError(f"--out {out}: the folder {out.parent} does not exist")
            return False
        if not out.is_dir():
            raise StoreError(f"--out {out}: exists and is not a folder")
        names = os.listdir(out)
        marker = out / MARKER
        if not marker.is_file():
            if names:
                raise StoreError(f"--out {out}: the folder is not empty and holds no ifd sweep (nothing is replaced)")
            return False
        try:
            old = json.loads(marker.read_text())
        except (OSError, ValueError):
            raise StoreError(f"--out {out}: {MARKER} is unreadable; not a sweep this version can resume") from None
        if old != self.identity:
            diff = sorted(k for k in set(old) | set(self.identity) if old.get(k) != self.identity.get(k))
            raise StoreError(f"--out {out}: holds a different sweep (differs in {', '.join(diff)}); "
                             "resume with the same arguments or choose another folder")
        strange = [n for n in names if not _is_ours(n)]
        if strange:
            raise StoreError(f"--out {out}: holds {strange[0]!r}, which the sweep did not write")
        return True

    def open(self) -> None:
        """Create the folder and the marker (after :meth:`check`)."""
        self.out.mkdir(exist_ok=True)
        self.points_dir.mkdir(exist_ok=True)
        marker = self.out / MARKER
        if not marker.exists():
            atomic_write_text(marker, json.dumps(self.identity, indent=1, sort_keys=True) + "\n")

    def done_chunks(self) -> set[int]:
        if not self.points_dir.is_dir():
            return set()
        return {int(m.group(1)) for m in map(_CHUNK_RE.match, os.listdir(self.points_dir)) if m}

    def write_chunk(self, k: int, columns: dict) -> pa.Table:
        """Write chunk ``k`` (columns as :func:`to_table` takes them); returns the table written."""
        table = to_table(columns)
        sink = pa.BufferOutputStream()
        pq.write_table(table, sink, compression="zstd")
        atomic_write_bytes(self.points_dir / chunk_name(k), sink.getvalue().to_pybytes())
        return table

    def read_chunk(self, k: int, columns=None) -> pa.Table:
        """Chunk ``k`` as written (``columns``: only those)."""
        return pq.read_table(self.points_dir / chunk_name(k), columns=None if columns is None else list(columns))

    def read(self, columns=None, filters=None):
        """All rows (sorted by ``point_id``) as a pyarrow Table."""
        files = sorted(self.points_dir.glob("chunk-*.parquet"))
        if not files:
            return None
        tables = [pq.read_table(f, columns=None if columns is None else list(dict.fromkeys(["point_id", *columns])),
                                filters=filters) for f in files]
        table = pa.concat_tables(tables)
        return table.sort_by("point_id")


#: Object columns that hold booleans with missing values (every other object column holds strings).
NULLABLE_BOOL = ("jsbsim_ok", "fly_lost")


def to_table(columns: dict) -> pa.Table:
    """Columns (numpy arrays; object arrays of str, or of bool/None for :data:`NULLABLE_BOOL`) as a pyarrow
    Table, the order kept, with the same schema for every chunk."""
    arrays = {}
    for k, v in columns.items():
        v = np.asarray(v)
        if v.dtype == object and k in NULLABLE_BOOL:
            arrays[k] = pa.array(v.tolist(), type=pa.bool_())
        elif v.dtype == object:  # few distinct strings: encoded by pandas' hashing, decoded by arrow (fast)
            cat = pd.Categorical(v)
            codes = pa.array(cat.codes.astype(np.int32))
            arrays[k] = pa.DictionaryArray.from_arrays(codes, pa.array(cat.categories.astype(str), type=pa.string())
                                                       ).cast(pa.string())
        else:
            arrays[k] = pa.array(v)
    return pa.table(arrays)
