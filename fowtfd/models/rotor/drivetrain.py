r"""Rigid drivetrain of the paper: :math:`(J_R + \tau^2 J_G)\,\dot\Omega = Q_{aero} - \tau Q_G`.

Rotor inertia about the shaft, derived from the DTU 10MW blade mass distribution
(``DTU_10MW_RWT_Blade_st.dat``, column 2, set 1; Bak et al. 2013):

.. math::  J_R = B \int_0^{L_b} m(s)\,\big((R_{hub} + s)\cos\gamma\big)^2\,ds + J_{hub},

with ``s`` the distance along the blade from its root, ``gamma`` the cone angle and ``J_hub`` the
hub's inertia from the HAWC2 model.  The section's own inertia about its centre of mass (radii of
gyration of ~1-2 m against lever arms of 3-89 m) and the prebend are neglected: they change
``J_R`` by less than 0.1 %.  Integration by the trapezoidal rule over the 51 structural stations.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...config import Config
from ...errors import ConfigError
from .blade import data_dir, read_st

__all__ = ["Drivetrain", "drivetrain"]


@dataclass(frozen=True)
class Drivetrain:
    blade_mass_kg: float
    blade_inertia_kg_m2: float        # one blade about the shaft axis
    rotor_inertia_kg_m2: float        # J_R: blades and hub
    generator_inertia_hss_kg_m2: float
    gearbox_ratio: float
    #: one blade's centre of mass upwind of the rotor centre along the shaft [m]: the coned
    #: straight blade's (ElastoDyn's), ``int m (R_hub + s) sin(gamma) ds / m_blade``
    blade_cog_upwind_m: float = 0.0

    @property
    def total_inertia_kg_m2(self) -> float:
        """J_R + tau^2 J_G, the inertia of the whole drivetrain on the low-speed shaft."""
        return self.rotor_inertia_kg_m2 + self.gearbox_ratio**2 * self.generator_inertia_hss_kg_m2


def mass_distribution(path: str, what: str) -> tuple[np.ndarray, np.ndarray]:
    """A two-column CSV (``#`` comments; position [m], mass per length [kg/m]), as
    ``fowtfd import openfast`` writes for a deck's blade and tower."""
    try:
        data = np.loadtxt(path, delimiter=",", comments="#", ndmin=2)
    except (OSError, ValueError) as exc:
        raise ConfigError(f"{what} mass file {path}: {exc}") from None
    if data.shape[1] != 2 or len(data) < 2 or np.any(np.diff(data[:, 0]) < 0) \
            or not np.all(np.isfinite(data)) or np.any(data[:, 1] < 0):
        raise ConfigError(f"{what} mass file {path}: needs >= 2 rows of (position, mass per "
                          "length >= 0), positions increasing")
    return data[:, 0], data[:, 1]


def drivetrain(config: Config) -> Drivetrain:
    if config.drivetrain.blade_mass_file:
        s, m = mass_distribution(config.drivetrain.blade_mass_file, "blade")
    else:
        st = read_st(data_dir() / "DTU_10MW_RWT_Blade_st.dat")
        s, m = st[:, 0], st[:, 1]
    rot = config.rotor
    arm = (rot.hub_radius_m + s) * np.cos(np.radians(rot.cone_deg))
    j_blade = float(np.trapezoid(m * arm**2, s))
    dt = config.drivetrain
    m_blade = float(np.trapezoid(m, s))
    up = float(np.trapezoid(m * (rot.hub_radius_m + s), s)) * np.sin(np.radians(rot.cone_deg))
    return Drivetrain(blade_mass_kg=m_blade, blade_inertia_kg_m2=j_blade,
                      blade_cog_upwind_m=up / m_blade,
                      rotor_inertia_kg_m2=rot.n_blades * j_blade + dt.hub_inertia_kg_m2,
                      generator_inertia_hss_kg_m2=dt.generator_inertia_hss_kg_m2,
                      gearbox_ratio=dt.gearbox_ratio)
