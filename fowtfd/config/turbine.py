"""Configuration sections of the turbine's rotor and drivetrain: ``[rotor]``, ``[drivetrain]``
(the DTU 10MW reference wind turbine, Bak et al. 2013, and its HAWC2 model ``DTU_10MW_RWT.htc``)."""

from __future__ import annotations

import math

from .schema import param, section

__all__ = ["RotorConfig", "DrivetrainConfig"]

_HTC = "DTU_10MW_RWT.htc"


@section("rotor")
class RotorConfig:
    """Rotor geometry used by the aerodynamics (blade data: ``fowtfd/data/dtu10mw``)."""

    n_blades: int = param(3, unit="-", lo=1, doc="number of blades",
                          source="DTU 10MW report (Bak et al. 2013) and paper Table 1")
    hub_radius_m: float = param(
        2.8, unit="m", lo=0.0, doc="hub radius (the blade root's distance from the rotor centre)",
        source=f"paper Table 1 hub diameter 5.6 m; {_HTC} hub1 c2_def")
    cone_deg: float = param(2.5, unit="deg", lo=-30.0, hi=30.0, doc="rotor cone angle",
                            source=f"{_HTC} orientation: 2.5 deg cone")
    tilt_deg: float = param(5.0, unit="deg", lo=-30.0, hi=30.0, doc="shaft tilt angle",
                            source=f"{_HTC} orientation: 5 deg tilt")
    hub_height_m: float = param(119.0, unit="m", lo=0.0, lo_open=True,
                                doc="hub height above SWL", source="paper Table 1")
    hub_overhang_m: float = param(
        7.1, unit="m", lo=0.0, doc="rotor centre's distance from the tower top along the shaft",
        source=f"{_HTC} shaft c2_def: rotor centre 7.1 m from the tower top along the (tilted) "
        "shaft, upwind")
    air_density_kg_m3: float = param(1.225, unit="kg/m^3", lo=0.0, lo_open=True,
                                     doc="air density", source="Bak et al. 2013 (standard air)")
    tables_file: str = param(
        "", unit="", doc="the rotor's Cp/Ct/Cq table (fowtfd rotor tables); \"\" = the shipped one",
        source='"" = the shipped DTU 10MW Cp/Ct/Cq table (fowtfd rotor tables)')

    shear_tilt_moment: bool = param(
        False, unit="", doc="the rotor's aerodynamic tilt moment in the sheared wind "
        "([inflow] shear_exponent), from the table's cmy_shear (fowtfd.models.rotor.shear)",
        source="the paper's rotor: none (one wind over the disc); an imported deck: true, its "
        "table computed by BEM (issue 26: the steady pitch against OpenFAST)")

    def hub_position_body_m(self) -> tuple[float, float, float]:
        """Rotor centre in the platform frame: upwind of the tower by the overhang along the
        tilted shaft, at hub height."""
        return (-self.hub_overhang_m * math.cos(math.radians(self.tilt_deg)), 0.0,
                self.hub_height_m)


@section("drivetrain")
class DrivetrainConfig:
    """Rigid drivetrain: gearbox ratio, generator inertia (high-speed shaft), hub inertia."""

    gearbox_ratio: float = param(50.0, unit="-", lo=0.0, lo_open=True, doc="gearbox ratio",
                                 source="DTU 10MW report: medium-speed drivetrain, ratio 50")
    generator_inertia_hss_kg_m2: float = param(
        1500.5, unit="kg m^2", lo=0.0, doc="generator inertia on the high-speed shaft",
        source=f"{_HTC} shaft concentrated_mass: 3,751,000 kg m^2 on the low-speed shaft = "
        "1500.5 kg m^2 x 50^2")
    hub_inertia_kg_m2: float = param(
        325700.0, unit="kg m^2", lo=0.0, doc="hub inertia about the shaft",
        source=f"{_HTC} shaft concentrated_mass: hub 105,520 kg, 325,700 kg m^2")
    blade_mass_file: str = param(
        "", unit="", doc="the blades' mass distribution: \"\" = the DTU 10MW blade's st file; "
        "else a CSV span_m, mass_kg_m",
        source="The blades' inertia is integrated from DTU_10MW_RWT_Blade_st.dat "
        "(fowtfd.models.rotor.drivetrain)")
