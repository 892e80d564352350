"""Small I/O helpers shared by every writer: atomic files, provenance attributes and HDF5
datasets with their units.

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
from .version import __version__

__all__ = ["atomic_path", "dataset", "provenance"]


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


def dataset(group, name: str, data, *, units: str, description: str, **kw):
    """Create an HDF5 dataset that says what it holds: attributes ``units`` and ``description``.

    Parameters
    ----------
    group : h5py.Group or h5py.File
        Where to create it.
    name : str
        The dataset's name (a path relative to ``group``).
    data : array_like
        The values, stored as ``group.create_dataset`` stores them (dtype and shape unchanged).
    units : str
        SI units (``"1"`` for a dimensionless quantity; for columns of different units, the
        units in column order or a pointer to the attribute naming them).
    description : str
        What the values are.
    **kw
        Passed on to ``create_dataset`` (e.g. ``dtype``).

    Returns
    -------
    h5py.Dataset
        The dataset (further attributes may be added).

    Raises
    ------
    InputError
        ``units`` or ``description`` empty.
    """
    for key, value in (("units", units), ("description", description)):
        if not isinstance(value, str) or not value.strip():
            raise InputError(f"dataset {name!r}: {key}", value,
                             "a non-empty string (units: SI, \"1\" if dimensionless)")
    ds = group.create_dataset(name, data=data, **kw)
    ds.attrs["units"] = units
    ds.attrs["description"] = description
    return ds


def _now() -> datetime.datetime:
    """The creation time, or ``SOURCE_DATE_EPOCH`` if set (the reproducible-builds convention:
    with it, the same inputs give byte-identical files)."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch is not None and epoch.strip().isdigit():
        return datetime.datetime.fromtimestamp(int(epoch), datetime.timezone.utc)
    return datetime.datetime.now(datetime.timezone.utc)


def provenance(config=None) -> dict:
    """HDF5 attributes naming what produced a file: versions, time, and the configuration."""
    import casadi  # lazy: start-up time (casadi takes ~0.3 s; `fowtfd --help` and `config` need none)

    attrs = {"fowtfd_version": __version__, "casadi_version": casadi.__version__,
             "created_utc": _now().isoformat()}
    if config is not None:
        attrs["config"] = json.dumps(config.to_dict())
    return attrs
