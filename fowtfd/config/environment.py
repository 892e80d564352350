"""Configuration sections of the site: ``[environment]`` (sea and gravity), ``[mooring]`` (the
spread mooring, the paper's Table 1) and ``[inflow]`` (how a turbulent wind field is built)."""

from __future__ import annotations

import math

from ..errors import InputError
from .schema import check_number, param, section

__all__ = ["Environment", "MooringConfig", "InflowConfig"]

_T1 = "paper Table 1"


@section("environment")
class Environment:
    """Sea and gravity: one object passed to every subsystem (no repeated ``rho`` defaults)."""

    water_density_kg_m3: float = param(
        1025.0, unit="kg/m^3", lo=0.0, lo_open=True, doc="sea water density",
        source="OpenFAST HydroDyn default WtrDens (sea water); the paper gives none")
    gravity_m_s2: float = param(
        9.80665, unit="m/s^2", lo=0.0, lo_open=True, doc="gravitational acceleration",
        source="standard gravity, OpenFAST default Gravity")
    water_depth_m: float = param(
        180.0, unit="m", lo=0.0, lo_open=True, doc="water depth (a flat seabed)",
        source="paper Table 1: anchor depth 180 m (anchors lie on a flat seabed)")


@section("mooring", note="Line i points at heading upwind_heading_deg + line_angles_deg[i], "
         "measured from +x towards +y.")
class MooringConfig:
    """A spread mooring of identical, radially laid lines (the paper's Table 1).

    Line ``i`` (1-based in user-facing output) has its anchor at heading
    ``upwind_heading_deg + line_angles_deg[i-1]`` (degrees from +x towards +y), at radius
    ``anchor_radius_m`` and depth ``anchor_depth_m`` below SWL; its fairlead at the same heading in
    the platform frame, at radius ``fairlead_radius_m`` and height ``fairlead_height_m`` above SWL.
    """

    line_angles_deg: tuple[float, ...] = param(
        (0.0, 120.0, 240.0), unit="deg", doc="each line's heading from the upwind direction",
        source='paper Table 1, "line angles from upwind direction"', bound="at least one line")
    upwind_heading_deg: float = param(
        180.0, unit="deg", doc="heading of the upwind direction, from +x towards +y",
        source="derivation: wind and waves travel along +x, so upwind is -x and line 1's anchor "
        "lies at negative x; 0.0 gives the other reading")
    anchor_radius_m: float = param(
        599.98, unit="m", lo=0.0, lo_open=True, doc="anchor radius from the platform centre line",
        source=f"{_T1}, anchor radius from the platform centre line")
    anchor_depth_m: float = param(
        180.0, unit="m", lo=0.0, lo_open=True, doc="anchor depth below SWL",
        source=f"{_T1}, anchor depth below SWL", bound="<= environment.water_depth_m")
    fairlead_radius_m: float = param(
        47.181, unit="m", lo=0.0, doc="fairlead radius from the platform centre line",
        source=f"{_T1}, fairlead radius")
    fairlead_height_m: float = param(
        8.7, unit="m", doc="fairlead height above SWL", bound="> -anchor_depth_m",
        source=f"{_T1}, fairleads 8.7 m above SWL")
    unstretched_length_m: float = param(
        707.0, unit="m", lo=0.0, lo_open=True, doc="unstretched length of a line",
        source=f"{_T1}, total line length")
    diameter_m: float = param(
        0.18, unit="m", lo=0.0, doc="volume-equivalent line diameter",
        source=f"{_T1}, line diameter; used as the volume-equivalent diameter for buoyancy, as "
        "FAST's MAP++/MoorDyn read their Diam input")
    mass_per_length_kg_m: float = param(
        594.0, unit="kg/m", lo=0.0, lo_open=True, doc="line mass per length in air",
        source=f"{_T1}, mass per length in air",
        bound="> the displaced mass rho pi d^2 / 4 (buoyant lines are not modelled)")
    axial_stiffness_N: float = param(
        2.76696e9, unit="N", lo=0.0, lo_open=True, doc="axial stiffness EA of a line",
        source="derivation: no published TripleSpar EA was found; studless-chain estimate "
        "EA = 8.54e10 N/m^2 * d^2 = 8.54e10 * 0.18^2 (MoorPy's and Orcaflex's R3 studless chain "
        "scaling)")
    seabed_friction: float = param(
        0.0, unit="-", lo=0.0, doc="seabed friction coefficient",
        source="the paper gives none; 0 = frictionless seabed (MoorPy's default CB)")
    max_strain: float = param(
        0.2, unit="-", lo=0.0, hi=1.0, lo_open=True, doc="largest line strain accepted",
        source="derivation: the linear-elastic line is not trusted past 20 % strain (chain breaks "
        "below 1 %, nylon rope near 20 %); larger is an input error")
    moordyn_cd: float = param(
        1.333, unit="-", lo=0.0, doc="MoorDyn plant: transverse drag coefficient",
        heading="The MoorDyn plant's chain (--mooring moordyn, fowtfd.models.mooring.moordyn), "
        "relative to the volume-equivalent diameter:",
        source="MoorPy's studless-chain defaults (MoorProps_default.yaml), scaled to that "
        "diameter: transverse drag")
    moordyn_ca: float = param(
        1.0, unit="-", lo=0.0, doc="MoorDyn plant: transverse added-mass coefficient",
        source="MoorPy's studless-chain defaults (MoorProps_default.yaml), scaled to that "
        "diameter: transverse added mass")
    moordyn_cd_axial: float = param(
        0.64, unit="-", lo=0.0, doc="MoorDyn plant: axial drag coefficient",
        source="MoorPy's studless-chain defaults (MoorProps_default.yaml), scaled to that "
        "diameter: axial drag")
    moordyn_ca_axial: float = param(
        0.5, unit="-", lo=0.0, doc="MoorDyn plant: axial added-mass coefficient",
        source="MoorPy's studless-chain defaults (MoorProps_default.yaml), scaled to that "
        "diameter: axial added mass")
    moordyn_internal_damping: float = param(
        -1.0, unit="N s", doc="MoorDyn plant: internal damping BA; negative: -zeta, the "
        "fraction of critical damping per segment",
        source="BA = -1: 100 % of critical per segment (the OpenFAST MoorDyn examples' choice)")
    moordyn_seabed_stiffness_Pa_m: float = param(
        3.0e6, unit="Pa/m", lo=0.0, doc="MoorDyn plant: seabed stiffness kBot",
        source="MoorDyn's default kBot")
    moordyn_seabed_damping_Pa_s_m: float = param(
        3.0e5, unit="Pa s/m", lo=0.0, doc="MoorDyn plant: seabed damping cBot",
        source="MoorDyn's default cBot")

    def _check_shapes(self):
        if len(self.line_angles_deg) < 1:
            raise InputError("mooring.line_angles_deg", self.line_angles_deg, "at least one line")

    def _check_relations(self):
        check_number("mooring.fairlead_height_m", self.fairlead_height_m, -self.anchor_depth_m,
                     lo_open=True)

    @property
    def n_lines(self) -> int:
        return len(self.line_angles_deg)

    def headings_rad(self) -> tuple[float, ...]:
        """Heading of each line's anchor from +x towards +y [rad]."""
        return tuple(math.radians(self.upwind_heading_deg + a) for a in self.line_angles_deg)

    def wet_weight_N_m(self, env: Environment) -> float:
        """Submerged weight per length [N/m]: (m - rho pi d^2 / 4) g."""
        return (self.mass_per_length_kg_m
                - env.water_density_kg_m3 * math.pi * self.diameter_m**2 / 4) * env.gravity_m_s2

    def dry_weight_N_m(self, env: Environment) -> float:
        """Weight per length in air [N/m]: m g."""
        return self.mass_per_length_kg_m * env.gravity_m_s2


@section("inflow", note="Turbulent wind (fowtfd simulate --turbulence CLASS / --wind-file "
         "box.bts): how the field is built and reduced to the rotor-effective wind speed "
         "(fowtfd.models.inflow.turbulence).")
class InflowConfig:
    """How a turbulent field is built and reduced to the rotor-effective wind
    (:mod:`fowtfd.models.inflow.turbulence`)."""

    shear_exponent: float = param(
        0.14, unit="-", lo=-0.5, hi=1.0, doc="power-law wind shear exponent alpha",
        source="IEC 61400-3-1 normal wind profile offshore: power law, alpha = 0.14")
    lambda_1_m: float = param(
        0.0, unit="m", lo=0.0, hi=1000.0, doc="turbulence scale parameter Lambda_1; 0 = the "
        "standard's value",
        source="IEC 61400-1 ed. 4 turbulence scale parameter Lambda_1; 0 = the standard's value: "
        "0.7 z_hub below 60 m, 42 m above (119 m here)")
    rings: int = param(
        4, unit="-", lo=1, hi=20, doc="rings of the rotor disc's quadrature",
        source="derivation: equal-area polar quadrature of the disc, 4 rings x 8 points: the REWS "
        "std is within 0.9 % of the continuous disc average's (1.549 vs 1.536 m/s, class B, "
        "16 m/s), 6 x 12 within 0.3 % at 3.5x the generation time (tests/test_inflow.py)")
    points_per_ring: int = param(
        8, unit="-", lo=3, hi=64, doc="points on each ring of the rotor disc's quadrature",
        source="derivation: the same quadrature as rings (4 rings x 8 points; "
        "tests/test_inflow.py)")
