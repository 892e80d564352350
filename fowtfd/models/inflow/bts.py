"""TurbSim full-field binary wind files (``.bts``): a reader, a writer, coverage checks and
interpolation of the streamwise component at arbitrary points of the grid.

**Format** (as written by TurbSim's ``WrBinTURBSIM`` in OpenFAST ``modules/turbsim/src/
TS_FileIO.f90`` and read by InflowWind's ``IfW_TurbSim_Init`` in ``modules/inflowwind/src/
InflowWind_IO.f90``), little-endian, no record markers (stream access):

* int16 file ID: 7 = not periodic, 8 = periodic;
* int32 ``nz, ny, n_tower, nt``; float32 ``dz, dy, dt, u_hub, hub_height, z_bottom``;
* float32 ``slope_u, offset_u, slope_v, offset_v, slope_w, offset_w``; int32 ``nchar``;
  ``nchar`` bytes of ASCII description;
* per time step: the grid points, ``y`` varying fastest, then ``z`` from the bottom up, each point
  three int16 ``(u, v, w)``; then that step's ``n_tower`` tower points (same layout), the first at
  the grid bottom ``z_bottom`` (centre of the grid), going down by ``dz``.

A velocity is ``(int16 - offset) / slope``; ``1 / slope`` is the quantization step.

**Frame.**  ``y_m = -(ny - 1) dy / 2 + j dy`` (TurbSim's ``Y(IY) = -GridWidth/2 + (IY-1) dy``),
``z_m = z_bottom + i dz``.  TurbSim's frame is x downwind, z up, so its y points to the left
looking downwind; InflowWind indexes the grid from ``-GridWidth/2`` with no flip, so TurbSim's y
*is* OpenFAST's global (and fowtfd's) y.  ``time_s`` is the file's time from 0: InflowWind's
Taylor shift (a non-periodic grid starts half a grid width upstream of the rotor) is not applied.

**Limits.**  Only the .bts format (no Bladed ``.wnd``, HAWC or formatted files); the tower points
are read and written but not interpolated; :func:`interpolate` neither extrapolates outside the
grid nor interpolates towards the ground.  :func:`write_bts` scales each component as TurbSim
does (its range over grid and tower onto the int16 range) and rounds to the nearest integer.
"""

from __future__ import annotations

import datetime
import os
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...errors import InputError
from ...io import atomic_path
from ...version import __version__

__all__ = ["TurbSimField", "read_bts", "write_bts", "check_covers", "interpolate"]

_HEAD = struct.Struct("<h4i12fi")  # ID; nz, ny, n_tower, nt; 6 grid floats; 6 scalings; nchar
_IDS = {7: False, 8: True}         # file ID -> periodic


@dataclass(frozen=True)
class TurbSimField:
    """A full-field wind: ``u, v, w`` of shape ``(nt, ny, nz)`` in m/s on ``y_m x z_m``.

    ``y_m`` is lateral, positive to the left looking downwind (TurbSim's y, the same as OpenFAST's
    global y); ``z_m`` the height above the ground / still-water level, increasing.
    ``resolution_m_s`` is ``1 / slope`` per component (the int16 step; 0 for a field not read from
    a file).  ``tower_uvw`` is ``(nt, n_tower, 3)`` at heights ``z_tower_m`` or None.
    """

    time_s: np.ndarray
    y_m: np.ndarray
    z_m: np.ndarray
    u: np.ndarray
    v: np.ndarray
    w: np.ndarray
    hub_height_m: float
    u_hub_m_s: float
    dt_s: float
    periodic: bool = False
    description: str = ""
    path: str = ""
    resolution_m_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    z_tower_m: np.ndarray | None = None
    tower_uvw: np.ndarray | None = None

    @property
    def duration_s(self) -> float:
        """The time covered: ``nt dt`` for a periodic field (it wraps), ``(nt - 1) dt`` otherwise."""
        n = len(self.time_s)
        return n * self.dt_s if self.periodic else (n - 1) * self.dt_s


def _bad(path, what: str, value, allowed: str, hint: str = "") -> InputError:
    return InputError(f"{what} of TurbSim file '{path}'", value, allowed, hint)


def read_bts(path: str | os.PathLike) -> TurbSimField:
    """Read a TurbSim ``.bts`` file; every malformed file raises :class:`InputError`."""
    path = Path(path)
    if not path.is_file():
        raise InputError("TurbSim file", str(path), "an existing .bts file")
    try:
        return _read(path, path.stat().st_size)
    except OSError as exc:
        raise InputError("TurbSim file", str(path), "a readable .bts file", str(exc)) from exc


def _read(path: Path, size: int) -> TurbSimField:
    with open(path, "rb") as f:
        head = f.read(_HEAD.size)
        if len(head) < _HEAD.size:
            raise _bad(path, "size", size, f">= {_HEAD.size} bytes (the header)", "not a .bts file?")
        fid, nz, ny, ntwr, nt, *flt, nchar = _HEAD.unpack(head)
        dz, dy, dt, u_hub, z_hub, z_bot = flt[:6]
        slope, offset = np.array(flt[6::2]), np.array(flt[7::2])
        if fid not in _IDS:
            raise _bad(path, "file ID", fid, "7 (not periodic) or 8 (periodic)", "not a .bts file?")
        for name, n, lo in (("nz", nz, 1), ("ny", ny, 1), ("n_tower", ntwr, 0), ("nt", nt, 1),
                            ("description length", nchar, 0)):
            if n < lo:
                raise _bad(path, name, n, f">= {lo}")
        if not np.all(np.isfinite(flt)):
            raise _bad(path, "header (dz, dy, dt, u_hub, hub height, z_bottom, slopes, offsets)",
                       flt, "finite numbers")
        for name, x in (("dz", dz), ("dy", dy), ("dt", dt)):
            if x <= 0:
                raise _bad(path, name, x, "> 0")
        if np.any(slope == 0):
            raise _bad(path, "slopes", tuple(slope), "non-zero")
        n_pt = ny * nz + ntwr
        want = _HEAD.size + nchar + 6 * nt * n_pt
        if size != want:
            raise _bad(path, "size", size, f"{want} bytes as its header promises (nz={nz}, ny={ny}, "
                       f"n_tower={ntwr}, nt={nt}, description {nchar} bytes)",
                       "truncated" if size < want else "trailing bytes")
        desc = f.read(nchar).decode("ascii", errors="replace")
        raw = np.fromfile(f, dtype="<i2", count=3 * nt * n_pt).reshape(nt, n_pt, 3)
    vel = (raw.astype(np.float64) - offset) / slope
    grid = vel[:, :ny * nz].reshape(nt, nz, ny, 3).transpose(0, 2, 1, 3)
    return TurbSimField(
        time_s=np.arange(nt) * float(dt), y_m=(np.arange(ny) - 0.5 * (ny - 1)) * float(dy),
        z_m=z_bot + np.arange(nz) * float(dz), u=grid[..., 0].copy(), v=grid[..., 1].copy(),
        w=grid[..., 2].copy(), hub_height_m=float(z_hub), u_hub_m_s=float(u_hub),
        dt_s=float(dt), periodic=_IDS[fid], description=desc, path=str(path),
        resolution_m_s=tuple(float(x) for x in 1.0 / np.abs(slope)),
        z_tower_m=z_bot - np.arange(ntwr) * float(dz) if ntwr else None,
        tower_uvw=vel[:, ny * nz:].copy() if ntwr else None)


def _spacing(name: str, x: np.ndarray) -> float:
    d = np.diff(x)
    if len(x) < 2 or d[0] <= 0 or not np.allclose(d, d[0], rtol=1e-6, atol=0):
        raise InputError(name, x, ">= 2 uniformly spaced, increasing coordinates")
    return float(d[0])


def write_bts(path: str | os.PathLike, field: TurbSimField) -> Path:
    """Write ``field`` as a TurbSim ``.bts`` file (atomically); return the path.

    ``y_m`` must be centred and ``y_m``, ``z_m`` uniform (the format stores only ``dy``, ``dz``
    and ``z_bottom``); ``z_tower_m`` is implied (``z_bottom - k dz``) and not written.
    """
    y, z = np.asarray(field.y_m, float), np.asarray(field.z_m, float)
    dy, dz = _spacing("y_m", y), _spacing("z_m", z)
    if abs(y[0] + y[-1]) > 1e-6 * dy:
        raise InputError("y_m", y, "a grid centred on y = 0 (the .bts format implies it)")
    nt = len(field.time_s)
    comps = [np.asarray(c, float) for c in (field.u, field.v, field.w)]
    if any(c.shape != (nt, len(y), len(z)) for c in comps):
        raise InputError("u, v, w shapes", [c.shape for c in comps],
                         f"(nt, ny, nz) = {(nt, len(y), len(z))}")
    uvw = np.stack(comps, axis=-1)
    twr = np.zeros((nt, 0, 3)) if field.tower_uvw is None else np.asarray(field.tower_uvw, float)
    if twr.ndim != 3 or twr.shape[0::2] != (nt, 3):
        raise InputError("tower_uvw shape", twr.shape, f"(nt, n_tower, 3) with nt = {nt}")
    pts = np.concatenate([uvw.transpose(0, 2, 1, 3).reshape(nt, -1, 3), twr], axis=1)
    scalars = (field.dt_s, field.hub_height_m, field.u_hub_m_s)
    if not (np.all(np.isfinite(pts)) and np.all(np.isfinite(scalars))):
        raise InputError("TurbSim field", "non-finite values", "finite velocities, dt, hub data")
    if nt < 1 or field.dt_s <= 0:
        raise InputError("dt_s / time steps", (field.dt_s, nt), "dt > 0 and at least one step")
    lo, hi = pts.min(axis=(0, 1)), pts.max(axis=(0, 1))
    slope = np.where(hi > lo, 65535.0 / np.where(hi > lo, hi - lo, 1.0), 1.0).astype(np.float32)
    offset = np.where(hi > lo, -32768.0 - slope * lo, -lo).astype(np.float32)
    ints = np.clip(np.rint(pts * slope + offset), -32768, 32767).astype("<i2")
    desc = field.description or (f"Generated by fowtfd {__version__} on "
                                 f"{datetime.datetime.now():%d-%b-%Y at %H:%M:%S}.")
    desc_b = desc.encode("ascii", errors="replace")
    head = _HEAD.pack(8 if field.periodic else 7, len(z), len(y), twr.shape[1], nt, dz, dy,
                      field.dt_s, field.u_hub_m_s, field.hub_height_m, z[0],
                      *np.column_stack([slope, offset]).ravel().tolist(), len(desc_b))
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            f.write(head + desc_b)
            f.write(ints.tobytes())
    return Path(path)


def _points(y_points, z_points) -> tuple[np.ndarray, np.ndarray]:
    try:
        y, z = np.broadcast_arrays(np.atleast_1d(np.asarray(y_points, float)).ravel(),
                                   np.atleast_1d(np.asarray(z_points, float)).ravel())
    except ValueError as exc:
        raise InputError("y_points, z_points", (np.shape(y_points), np.shape(z_points)),
                         "two arrays of the same length") from exc
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        raise InputError("y_points, z_points", "non-finite", "finite coordinates in m")
    return y, z


def check_covers(field: TurbSimField, y_points, z_points, duration_s: float | None = None) -> None:
    """Raise :class:`InputError` unless the grid covers every point ``(y, z)`` and ``duration_s``.

    A non-periodic field covers ``(nt - 1) dt`` (its last sample; InflowWind's limit too); a
    periodic field (file ID 8) wraps, so it covers any duration.
    """
    y, z = _points(y_points, z_points)
    for name, p, g in (("y_points", y, field.y_m), ("z_points", z, field.z_m)):
        tol = 1e-4 * (g[1] - g[0]) if len(g) > 1 else 1e-6
        out = (p < g[0] - tol) | (p > g[-1] + tol)
        if np.any(out):
            raise InputError(name, float(p[out][0]), f"inside the grid [{g[0]:g}, {g[-1]:g}] m "
                             f"of TurbSim file '{field.path}'", f"{int(out.sum())} points outside")
    if duration_s is not None:
        if not np.isfinite(duration_s) or duration_s < 0:
            raise InputError("duration_s", duration_s, "a finite duration >= 0 s")
        if not field.periodic and duration_s > field.duration_s * (1 + 1e-9) + 1e-9:
            raise InputError("duration_s", duration_s, f"<= {field.duration_s:g} s, the length "
                             f"of the non-periodic TurbSim file '{field.path}'")


def _weights(p: np.ndarray, g: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    if len(g) == 1:
        i = np.zeros(len(p), int)
        return i, i, np.zeros(len(p))
    f = np.clip((p - g[0]) / (g[1] - g[0]), 0, len(g) - 1)
    i0 = np.minimum(np.floor(f).astype(int), len(g) - 2)
    return i0, i0 + 1, f - i0


def interpolate(field: TurbSimField, y_points, z_points, t=None, component: str = "u"):
    """A component at the points ``(y_points[k], z_points[k])``: ``(nt, npoints)``, bilinear in
    y and z; at times ``t`` (``(len(t), npoints)``, linear in time, periodic fields wrap) if given.
    """
    if component not in ("u", "v", "w"):
        raise InputError("component", component, "u, v or w")
    y, z = _points(y_points, z_points)
    check_covers(field, y, z)
    c = getattr(field, component)
    j0, j1, fy = _weights(y, field.y_m)
    i0, i1, fz = _weights(z, field.z_m)
    out = ((c[:, j0, i0] * (1 - fz) + c[:, j0, i1] * fz) * (1 - fy)
           + (c[:, j1, i0] * (1 - fz) + c[:, j1, i1] * fz) * fy)
    if t is None:
        return out
    t = np.atleast_1d(np.asarray(t, float))
    nt, ft = len(field.time_s), t / field.dt_s
    if not np.all(np.isfinite(ft)):
        raise InputError("t", t, "finite times in s")
    if field.periodic:
        k0 = np.floor(ft).astype(int)
        frac, k0 = ft - k0, k0 % nt
        k1 = (k0 + 1) % nt
    else:
        if np.any(ft < -1e-6) or np.any(ft > nt - 1 + 1e-6):
            raise InputError("t", t, f"times in [0, {field.duration_s:g}] s, the span of the "
                             f"non-periodic TurbSim file '{field.path}'")
        ft = np.clip(ft, 0, nt - 1)
        k0 = np.minimum(np.floor(ft).astype(int), max(nt - 2, 0))
        k1, frac = np.minimum(k0 + 1, nt - 1), ft - k0
    return out[k0] * (1 - frac[:, None]) + out[k1] * frac[:, None]
