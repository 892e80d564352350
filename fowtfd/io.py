"""Small I/O helpers shared by every writer: atomic files and provenance attributes.

Results are written to a temporary name beside the target and renamed when complete, so an
interrupted run never leaves a half-written file under the real name (and the temporary is removed
on failure).
"""

from __future__ import annotations

import contextlib
import datetime
import json
import os
from pathlib import Path
from typing import Iterator

import casadi

from .version import __version__

__all__ = ["atomic_path", "provenance"]


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; rename it to ``path`` if the block succeeds."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.part{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def _now() -> datetime.datetime:
    """The creation time, or ``SOURCE_DATE_EPOCH`` if set (the reproducible-builds convention:
    with it, the same inputs give byte-identical files)."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch is not None and epoch.strip().isdigit():
        return datetime.datetime.fromtimestamp(int(epoch), datetime.timezone.utc)
    return datetime.datetime.now(datetime.timezone.utc)


def provenance(config=None) -> dict:
    """HDF5 attributes naming what produced a file: versions, time, and the configuration."""
    attrs = {"fowtfd_version": __version__, "casadi_version": casadi.__version__,
             "created_utc": _now().isoformat()}
    if config is not None:
        attrs["config"] = json.dumps(config.to_dict())
    return attrs
