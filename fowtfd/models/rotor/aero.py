"""Aerodynamic torque and thrust of the rigid rotor as CasADi expressions (pure builders).

The loads use the wind relative to the moving hub, ``U_rel = U - u_hub`` with ``u_hub`` the hub's
fore-aft (x) velocity, so that platform surge and pitch rates enter the model
(:func:`hub_relative_wind`).  Coefficients come from the rotor table through cubic B-spline
interpolants (:mod:`.tables`):

    Q = rho/2 pi R^3 U_rel^2 Cq(tsr, pitch),  T = rho/2 pi R^2 U_rel^2 Ct(tsr, pitch),
    tsr = Omega R / U_rel.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import casadi as ca
import numpy as np

from ...config import Config
from ..kinematics import point_velocity
from ...errors import ConfigError
from .shear import shear_moment_interpolant
from .yawload import shear_load_interpolant, yaw_load_interpolant
from .tables import RotorTables, aero_interpolants, load_tables

__all__ = ["RotorAero", "rotor_aero", "aero_loads", "hub_relative_wind", "shear_tilt_moment"]


@dataclass(frozen=True)
class RotorAero:
    tables: RotorTables
    cp: ca.Function
    ct: ca.Function
    cq: ca.Function
    radius_m: float
    air_density_kg_m3: float
    cmy: ca.Function | None = None    # the tilt moment in shear per unit exponent (.shear)
    yawload: ca.Function | None = None  # the yawed rotor's in-plane loads (.yawload)
    yawshear: ca.Function | None = None  # the shear's in-plane loads (.yawload)


@lru_cache(maxsize=8)
def _cached(path: str | None, rho: float) -> RotorAero:
    tables = load_tables(path)
    fns = aero_interpolants(tables)
    cmy = None if tables.cmy_shear is None else shear_moment_interpolant(
        tables.shear_tsr, tables.shear_pitch_rad, tables.cmy_shear)
    yl = None if tables.yaw_loads is None else yaw_load_interpolant(
        tables.yaw_tsr, tables.yaw_pitch_rad, tables.yaw_sin2_skew, tables.yaw_loads)
    ys = None if tables.yaw_shear_loads is None else shear_load_interpolant(
        tables.yaw_tsr, tables.yaw_pitch_rad, tables.yaw_shear_loads)
    return RotorAero(tables=tables, cp=fns["cp"], ct=fns["ct"], cq=fns["cq"],
                     radius_m=tables.rotor_radius_m, air_density_kg_m3=rho, cmy=cmy, yawload=yl,
                     yawshear=ys)


def rotor_aero(config: Config) -> RotorAero:
    """The rotor's table and interpolants for ``config`` (cached per table file and density)."""
    path = config.rotor.tables_file or None
    return _cached(str(Path(path)) if path else None, config.rotor.air_density_kg_m3)


def aero_loads(aero: RotorAero, wind_rel, rotor_speed, pitch) -> dict:
    """Aerodynamic ``torque`` [N m], ``thrust`` [N], ``power`` [W] and ``tsr`` at the hub."""
    R, rho = aero.radius_m, aero.air_density_kg_m3
    tsr = rotor_speed * R / wind_rel
    arg = ca.vertcat(tsr, pitch)
    qa = 0.5 * rho * np.pi * R**2 * wind_rel**2
    torque = qa * R * aero.cq(arg)
    return {"torque": torque, "thrust": qa * aero.ct(arg), "power": torque * rotor_speed,
            "tsr": tsr}


def shear_tilt_moment(aero: RotorAero, wind_rel, rotor_speed, pitch, shear_exponent: float):
    """The rotor's tilt moment [N m] in the power-law shear (:mod:`.shear`), positive pitching
    the rotor's top downwind: ``rho/2 pi R^3 U^2 C_my(tsr, pitch) alpha``."""
    t = aero.tables
    if aero.cmy is None:
        raise ConfigError("rotor.shear_tilt_moment = true needs a rotor table with the shear "
                          f"moment (cmy_shear): {t.source or 'the shipped table'} has none "
                          "(fowtfd import openfast computes it)")
    R, rho = aero.radius_m, aero.air_density_kg_m3
    tsr = rotor_speed * R / wind_rel
    return (0.5 * rho * np.pi * R**3 * wind_rel**2 * aero.cmy(ca.vertcat(tsr, pitch))
            * shear_exponent)


def hub_relative_wind(config: Config, wind, pose, pose_rate):
    """Wind speed relative to the hub along x: ``U - x'_hub`` (large-angle kinematics)."""
    hub = ca.DM(config.rotor.hub_position_body_m())
    return wind - point_velocity(pose, pose_rate, hub)[0]
