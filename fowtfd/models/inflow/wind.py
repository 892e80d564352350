"""The wind a run takes: constant, generated turbulence, or a TurbSim file, as one
:class:`~.turbulence.WindField` on the rotor disc's quadrature points at the plant's output step.

:func:`run_wind` is what the CLI and the studies call: it takes the run's options
(``--turbulence``, ``--turbulence-seed``, ``--ti``, ``--wind-file``) and the configuration's
``[inflow]`` section and returns the field, or ``None`` for constant wind (the default).  A
TurbSim file is read by :mod:`.bts`, checked to cover the disc and the run, interpolated
bilinearly onto the same quadrature points as a generated field and linearly in time onto the
output step, so that a file and a generated field reduce to the REWS by the same weighting.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ...config import Config
from ...errors import InputError
from ..rotor.aero import rotor_aero
from .bts import check_covers, interpolate, read_bts
from .turbulence import TurbulenceSpec, WindField, generate_field, rotor_points

__all__ = ["run_wind", "field_from_bts", "rotor_radius"]


def rotor_radius(config: Config) -> float:
    """Radius of the swept disc [m]: the rotor table's (blade tip, coned)."""
    return float(rotor_aero(config).radius_m)


def field_from_bts(config: Config, path: str | Path, *, duration_s: float,
                   dt_s: float) -> WindField:
    """The streamwise wind of a TurbSim file on the disc's quadrature points, at ``dt_s``."""
    inf = config.inflow
    box = read_bts(path)
    R, zh = rotor_radius(config), config.rotor.hub_height_m
    y, z, w = rotor_points(R, zh, inf.rings, inf.points_per_ring)
    # the whole disc, not only the quadrature points, must lie inside the grid
    psi = np.linspace(0, 2 * np.pi, 73)
    try:
        check_covers(box, np.r_[y, R * np.sin(psi)], np.r_[z, zh + R * np.cos(psi)],
                     duration_s=duration_s - dt_s)
    except InputError as exc:
        raise InputError("--wind-file", str(path), f"a TurbSim grid that covers the rotor disc "
                         f"(radius {R:.1f} m at hub height {zh:g} m) for the run's "
                         f"{duration_s:g} s", str(exc)) from None
    n = int(round(duration_s / dt_s))
    u = interpolate(box, y, z, t=np.arange(n) * dt_s)
    if not np.all(np.isfinite(u)):
        raise InputError("--wind-file", str(path), "finite wind speeds")
    info = {"source": "TurbSim file", "file": str(Path(path).resolve()),
            "description": box.description, "periodic": box.periodic,
            "file_dt_s": box.dt_s, "file_u_hub_m_s": box.u_hub_m_s,
            "file_hub_height_m": box.hub_height_m, "grid_ny_nz": [len(box.y_m), len(box.z_m)],
            "resolution_m_s": list(box.resolution_m_s), "rings": inf.rings,
            "points_per_ring": inf.points_per_ring,
            "rews_weighting": "equal-area average of u over the disc (equal-area polar rings)"}
    return WindField(time_s=np.arange(n) * dt_s, y_m=y, z_m=z, weights=w,
                     u=np.ascontiguousarray(u), hub_index=len(y) - 1, info=info)


def run_wind(config: Config, *, wind: float, duration_s: float, turbulence: str | None = None,
             turbulence_seed: int = 0, ti: float | None = None,
             wind_file: str | Path | None = None) -> WindField | None:
    """The field of a run, or ``None`` for constant wind ``wind``.

    ``turbulence``: an IEC class (A+, A, B, C); ``ti``: a hub turbulence intensity instead of the
    class's NTM value (alone it implies generated turbulence); ``wind_file``: a TurbSim ``.bts``
    (then ``turbulence`` and ``ti`` must not be given; the mean wind is the file's)."""
    dt = config.plant.output_step_s
    if wind_file is not None:
        if turbulence is not None or ti is not None:
            raise InputError("--wind-file", str(wind_file), "either a wind file or generated "
                             "turbulence (--turbulence/--ti), not both")
        return field_from_bts(config, wind_file, duration_s=duration_s, dt_s=dt)
    if turbulence is None and ti is None:
        return None
    if not (isinstance(wind, (int, float)) and math.isfinite(wind)):
        raise InputError("--wind", wind, "a finite mean wind speed [m/s]")
    spec = TurbulenceSpec(turbulence_class=turbulence, intensity=ti, seed=turbulence_seed)
    inf = config.inflow
    return generate_field(spec, float(wind), duration_s=duration_s, dt_s=dt,
                          radius_m=rotor_radius(config), hub_height_m=config.rotor.hub_height_m,
                          shear_exponent=inf.shear_exponent, lambda_1_m=inf.lambda_1_m or None,
                          rings=inf.rings, points_per_ring=inf.points_per_ring)


def steady_rews(config: Config, hub_wind_m_s: float) -> float:
    """The rotor-effective wind [m/s] of the steady power-law profile ``U (z / z_hub)^alpha``
    (``[inflow] shear_exponent``) with ``hub_wind_m_s`` at hub height: the disc average by the
    same equal-area quadrature a turbulent field is reduced with (``[inflow] rings``,
    ``points_per_ring``), so that a steady case sees the wind a TurbSim box of that profile would
    give (0.4 % below the hub wind for the IEA 15 MW at alpha 0.14)."""
    c = config.inflow
    _, z, w = rotor_points(rotor_radius(config), config.rotor.hub_height_m, c.rings,
                           c.points_per_ring)
    return float(np.sum(w * hub_wind_m_s * (z / config.rotor.hub_height_m) ** c.shear_exponent))
