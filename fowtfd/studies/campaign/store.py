"""A campaign's directory: its design, one Parquet file per finished task, the time series.

Layout::

    DIR/design.toml        the design file as given (first run)
    DIR/design.json        its canonical form and hash: a later run with another design fails
    DIR/rows/<task_id>.parquet     one row per finished task (status "ok" or "failed")
    DIR/series/<task_id>.h5        time series (save_series = true)
    DIR/results.parquet, DIR/report/   written by ``fowtfd campaign report``
    DIR/.lock              held (flock) by the running client

Why one Parquet file per task: a row is written to a temporary name and renamed (POSIX rename is
atomic), so a row exists entirely or not at all whatever is killed when; a task that runs twice
(a worker lost after writing, a resumed client) renames onto the same name, so a row never
appears twice; nothing is ever appended to a shared file, so there is no file to corrupt or lock
between workers on different machines; and Parquet is columnar, typed (NaN and nulls), compact
and read by pyarrow, pandas, polars, DuckDB or Spark without fowtfd.  HDF5 would need one writer
(or a lock) per file for the same table and is kept for the (large, optional) time series.
"""

from __future__ import annotations

import fcntl
import json
import os
import time
from pathlib import Path

from ...errors import FowtfdError, InputError
from ...io import atomic_path
from .design import check_design_unchanged
from .detectors import DETECTORS, STANDARD_COLUMNS
from .factors import FACTORS

__all__ = ["CampaignDir", "load_results", "write_row", "row_schema", "results_schema",
           "BASE_COLUMNS", "META_COLUMNS", "NONDETERMINISTIC"]

_FACTOR_TYPES = {float: "float64", int: "int64", str: "string"}

#: task identity, every factor, the campaign settings a row depends on
BASE_COLUMNS = {"task_id": "string", "task_index": "int64", "campaign": "string",
                **{name: _FACTOR_TYPES[spec.kind] for name, spec in FACTORS.items()},
                "settle_s": "float64", "calibration_seed": "int64"}
#: how the task ran
META_COLUMNS = {"status": "string", "error": "string", "plant_status": "string",
                "wall_time_s": "float64", "cpu_time_s": "float64", "setup_s": "float64",
                "fowtfd_version": "string",
                "config_hash": "string", "worker": "string", "host": "string", "pid": "int64",
                "started_utc": "string", "series_file": "string"}
#: the columns that depend on where and when a task ran (all others are bit-reproducible)
NONDETERMINISTIC = ("wall_time_s", "cpu_time_s", "setup_s", "worker", "host", "pid",
                    "started_utc")


_TYPES = ("float64", "int64", "string", "bool")


def _schema(cols: dict):
    import pyarrow as pa  # lazy: optional dependency (pyarrow, extra "campaign")
    types = dict(zip(_TYPES, (pa.float64(), pa.int64(), pa.string(), pa.bool_())))
    return pa.schema([(k, types[t]) for k, t in cols.items()])


def row_schema(detector: str):
    """The columns of a row of ``detector``: base, standard, the detector's own, meta."""
    extra = DETECTORS[detector].columns if detector in DETECTORS else {}
    return _schema({**BASE_COLUMNS, **STANDARD_COLUMNS, **extra, **META_COLUMNS})


def results_schema():
    """The columns of the results table: every registered detector's columns."""
    extra = {k: t for det in DETECTORS.values() for k, t in det.columns.items()}
    return _schema({**BASE_COLUMNS, **STANDARD_COLUMNS, **extra, **META_COLUMNS})


def write_row(out_dir: str | Path, row: dict) -> Path:
    """Write one row atomically as ``rows/<task_id>.parquet``."""
    import pyarrow as pa  # lazy: optional dependency (pyarrow, extra "campaign")
    import pyarrow.parquet as pq  # lazy: optional dependency (pyarrow, extra "campaign")
    path = Path(out_dir) / "rows" / f"{row['task_id']}.parquet"
    table = pa.Table.from_pylist([row], schema=row_schema(row["detector"]))
    with atomic_path(path) as tmp:          # one row: no statistics, dictionaries, compression
        pq.write_table(table, tmp, store_schema=False, write_statistics=False,
                       compression="none", use_dictionary=False)
    return path


def load_results(out_dir: str | Path, *, as_pandas: bool = True):
    """Every row of the campaign in ``out_dir``, sorted by task index (a pandas DataFrame, or a
    pyarrow Table with ``as_pandas=False``), in the columns of :func:`results_schema` (a
    detector's columns are null in the rows of the others)."""
    import pyarrow.dataset as ds  # lazy: optional dependency (pyarrow, extra "campaign")
    rows = Path(out_dir) / "rows"
    if not rows.is_dir():
        raise InputError("campaign directory", str(out_dir), "a directory written by "
                         "fowtfd campaign run (with a rows/ subdirectory)")
    try:        # temporaries (.name.pid.part.parquet) are skipped: ignore_prefixes "." and "_"
        table = ds.dataset(rows, format="parquet", schema=results_schema()).to_table()
    except Exception as exc:        # atomic renames make this an outside corruption
        raise FowtfdError(f"unreadable row file in {rows}: {exc}") from None
    table = table.sort_by("task_index")
    return table.to_pandas() if as_pandas else table


class CampaignDir:
    """The directory of a campaign, opened by the client that runs it (module docstring)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.rows = self.path / "rows"
        self.series = self.path / "series"
        self._lock = None

    def open(self, design) -> "CampaignDir":
        """Create or check the directory for ``design`` and take its lock."""
        if self.path.exists() and not self.path.is_dir():
            raise InputError("--out", str(self.path), "a directory")
        self.rows.mkdir(parents=True, exist_ok=True)
        self._lock = open(self.path / ".lock", "a")
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self._lock.close()
            self._lock = None
            raise InputError("--out", str(self.path), "a campaign directory that no other "
                             "fowtfd campaign run is using") from None
        stored = self.path / "design.json"
        if stored.exists():
            check_design_unchanged(json.loads(stored.read_text()), design, "--out")
        else:
            with atomic_path(self.path / "design.toml") as tmp:
                tmp.write_text(design.text)
            with atomic_path(stored) as tmp:
                tmp.write_text(json.dumps(design.canonical, indent=1, default=str))
        if design.settings.save_series:
            self.series.mkdir(exist_ok=True)
        self.clean_stale()
        return self

    def close(self) -> None:
        if self._lock is not None:
            self._lock.close()          # releases the flock
            self._lock = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def clean_stale(self, age_s: float = 300.0) -> int:
        """Remove temporaries (``.*.part*``) older than ``age_s`` left by killed writers."""
        n, now = 0, time.time()
        for d in (self.rows, self.series):
            for p in d.glob(".*.part*") if d.is_dir() else ():
                try:
                    if now - p.stat().st_mtime > age_s:
                        p.unlink()
                        n += 1
                except FileNotFoundError:
                    pass
        return n

    def finished(self, retry_failed: bool = False) -> set[str]:
        """Task ids with a row (without the failed ones if ``retry_failed``)."""
        ids = {p.name[:-8] for p in os.scandir(self.rows)
               if p.name.endswith(".parquet") and not p.name.startswith(".")}
        if retry_failed and ids:
            import pyarrow.parquet as pq  # lazy: optional dependency (pyarrow, extra "campaign")
            for i in list(ids):
                st = pq.read_table(self.rows / f"{i}.parquet", columns=["status"])
                if st.column("status")[0].as_py() != "ok":
                    ids.discard(i)
        return ids

    def has_row(self, task_id: str) -> bool:
        return (self.rows / f"{task_id}.parquet").exists()
