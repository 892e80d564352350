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

from .errors import InputError

__all__ = ["atomic_path", "provenance"]


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; rename it to ``path`` if the block succeeds.

    A directory that cannot be created raises :class:`~fowtfd.errors.InputError` naming
    ``path`` (one error, not pathlib's chain of one per missing parent)."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError("output file", str(path), "a path whose directory can be created",
                         f"{exc.strerror}: {exc.filename}") from None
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
    import casadi

    from . import __version__

    attrs = {"fowtfd_version": __version__, "casadi_version": casadi.__version__,
             "created_utc": _now().isoformat()}
    if config is not None:
        attrs["config"] = json.dumps(config.to_dict())
    return attrs
