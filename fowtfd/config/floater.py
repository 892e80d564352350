"""Configuration sections of the floater: ``[platform]`` (the TripleSpar's geometry, paper Table 1,
and its mass budget; or an imported deck's rigid platform) and ``[plant]`` (the nonlinear model's
hydrodynamic options and the time-domain plant's numerics)."""

from __future__ import annotations

from ..errors import InputError
from .schema import check_number, param, section

__all__ = ["PlatformConfig", "PlantConfig"]

_HTC = "DTU_10MW_RWT.htc"
_DECK = "an imported deck (fowtfd import openfast)"
_MATRIX = "empty or a 6x6 matrix (six rows of six)"


@section("platform", note="Geometry: paper Table 1.  Masses: the paper gives none and no public "
         "TripleSpar mass data was found, so the budget below is built up item by item "
         "(fowtfd.models.platform); the ballast closes the vertical balance of buoyancy, weight "
         "and the mooring's vertical pull at the neutral pose.")
class PlatformConfig:
    """TripleSpar geometry (paper Table 1) and the mass budget's assumptions (default.toml)."""

    column_radius_m: float = param(7.5, unit="m", lo=0.0, lo_open=True, doc="column radius",
                                   source="paper Table 1: single column diameter 15 m")
    draft_m: float = param(56.0, unit="m", lo=0.0, lo_open=True, doc="draft",
                           source="paper Table 1")
    column_height_above_swl_m: float = param(10.0, unit="m", lo=0.0,
                                             doc="column top's elevation above SWL",
                                             source="paper Table 1: column elevation above SWL")
    column_distance_m: float = param(26.0, unit="m", lo=0.0,
                                     doc="columns' distance from the tower centre line",
                                     source="paper Table 1: distance from the tower centre line")
    tower_base_height_m: float = param(
        25.0, unit="m", lo=0.0, doc="tower base's elevation above SWL",
        bound="<= tower_top_height_m",
        source="paper Table 1: elevation of the tower base above SWL")
    displacement_m3: float = param(
        29497.7, unit="m^3", lo=0.0, lo_open=True, doc="displaced volume",
        source="paper Table 1 (the 4128-panel mesh gives the same volume)")
    concrete_density_kg_m3: float = param(2500.0, unit="kg/m^3", lo=0.0, lo_open=True,
                                          doc="density of the columns' concrete",
                                          source="assumption: reinforced concrete")
    column_wall_thickness_m: float = param(
        0.4, unit="m", lo=0.0, lo_open=True, doc="column wall thickness",
        bound="<= column_radius_m / 2",
        source="assumption: concrete spar walls are 0.4-0.7 m thick")
    column_bottom_slab_m: float = param(1.0, unit="m", lo=0.0, doc="column bottom slab thickness",
                                        source="assumption: bottom slab carrying the ballast")
    column_top_cap_m: float = param(0.4, unit="m", lo=0.0, doc="column top cap thickness",
                                    source="assumption: top cap")
    deck_mass_kg: float = param(
        1.0e6, unit="kg", lo=0.0, doc="mass of the deck joining the columns to the tower",
        source="assumption: steel transition from the column tops (10 m) to the tower base "
        "(25 m), ~2.3x the floating tower's mass")
    deck_cog_height_m: float = param(17.5, unit="m", doc="deck centre of gravity above SWL",
                                     source="assumption: midway between 10 m and 25 m")
    ballast_density_kg_m3: float = param(
        2500.0, unit="kg/m^3", lo=0.0, lo_open=True, doc="ballast density",
        source="assumption: solid ballast (olivine / iron-ore concrete) as deep concrete spars "
        "use; seawater (1025) also keeps pitch restoring positive, with 2.4x less metacentric "
        "height")
    nacelle_mass_kg: float = param(446040.0, unit="kg", lo=0.0, lo_open=True,
                                   doc="nacelle mass", source=f"{_HTC} towertop concentrated_mass")
    nacelle_cog_downwind_m: float = param(
        2.687, unit="m", doc="nacelle centre of gravity downwind of the tower axis",
        source=f"{_HTC} towertop concentrated_mass offset")
    nacelle_cog_above_tower_top_m: float = param(
        2.449, unit="m", lo=0.0, doc="nacelle centre of gravity above the tower top",
        source=f"{_HTC}: node 2 of the 2.75 m towertop body, 0.30061 m below it: 2.75 - 0.30061")
    nacelle_inertia_kg_m2: tuple[float, float, float] = param(
        (410600.0, 4106000.0, 4106000.0), unit="kg m^2",
        doc="nacelle's principal inertias about the roll, pitch, yaw axes", bound="three numbers",
        source=f"about roll, pitch, yaw axes: {_HTC} towertop concentrated_mass Iyy (HAWC2 y is "
        "downwind), Ixx (x lateral), Izz (along the tower)")
    hub_mass_kg: float = param(105520.0, unit="kg", lo=0.0, doc="hub mass",
                               source=f"{_HTC} shaft concentrated_mass")
    tower_top_height_m: float = param(
        115.63, unit="m", lo=0.0, lo_open=True, doc="tower top's elevation above SWL",
        source="DTU 10MW land tower top (DTU_10MW_RWT_Tower_st.dat); the floating tower is its "
        "upper part, from tower_base_height_m up")
    mass_model: str = param(
        "budget", unit="", choices=("budget", "rigid"),
        doc="the platform's mass: \"budget\" (TripleSpar, item by item) or \"rigid\" "
        "(platform_mass_kg, platform_cog_m, platform_inertia_kg_m2)",
        heading="An imported deck (fowtfd import openfast): the platform as one rigid mass, its "
        "own tower and hydrodynamic database, and HydroDyn's additional loads; the defaults keep "
        "the TripleSpar budget.",
        source="the TripleSpar's budget (paper Table 1 and the assumptions above); \"rigid\": "
        f"{_DECK}")
    platform_mass_kg: float = param(
        0.0, unit="kg", doc="the rigid platform's mass", bound="> 0 with mass_model = \"rigid\"",
        source=f"unused by the budget; {_DECK}: ElastoDyn PtfmMass")
    platform_cog_m: tuple[float, float, float] = param(
        (0.0, 0.0, 0.0), unit="m", doc="the rigid platform's centre of gravity", bound="three "
        "numbers", source=f"unused by the budget; {_DECK}: ElastoDyn PtfmCMxt, PtfmCMyt, PtfmCMzt")
    platform_inertia_kg_m2: tuple[float, float, float] = param(
        (0.0, 0.0, 0.0), unit="kg m^2", doc="the rigid platform's roll, pitch, yaw inertia about "
        "its centre of gravity", bound="three numbers, each >= 0 with mass_model = \"rigid\"",
        source=f"unused by the budget; {_DECK}: ElastoDyn PtfmRIner, PtfmPIner, PtfmYIner "
        "(about the platform CoG)")
    yaw_bearing_mass_kg: float = param(
        0.0, unit="kg", lo=0.0, doc="yaw bearing mass",
        source=f"none in the TripleSpar budget; {_DECK}: ElastoDyn YawBrMass (at the tower "
        "top)")
    tower_mass_file: str = param(
        "", unit="", doc="the tower's mass distribution: \"\" = the DTU 10MW tower's st file; else "
        "a CSV height_m, mass_kg_m", source="\"\" = the DTU 10MW tower's st file")
    hydro_database_file: str = param(
        "", unit="", doc="the hydrodynamic database: \"\" = the shipped TripleSpar database",
        source="\"\" = the shipped TripleSpar database")
    identification_file: str = param(
        "", unit="", doc="\"\" = fit the database (cached); else an ident.h5 of fowtfd identify on "
        "that database (its fingerprint is checked)",
        source="\"\" = fit the database (cached)")
    additional_preload: tuple[float, ...] = param(
        (), unit="N, N m", doc="HydroDyn's additional preload AddF0 (six numbers)",
        bound="empty or six numbers", source="HydroDyn AddF0 (6) [N, N m]; empty: none")
    additional_stiffness: tuple[tuple[float, ...], ...] = param(
        (), unit="SI", doc="HydroDyn's additional linear stiffness AddCLin (6x6)",
        bound=_MATRIX, source="HydroDyn AddCLin (6x6); empty: none")
    additional_linear_damping: tuple[tuple[float, ...], ...] = param(
        (), unit="SI", doc="HydroDyn's additional linear damping AddBLin (6x6)",
        bound=_MATRIX, source="HydroDyn AddBLin (6x6); empty: none")
    additional_quadratic_damping: tuple[tuple[float, ...], ...] = param(
        (), unit="SI", doc="HydroDyn's additional quadratic damping AddBQuad (6x6)",
        bound=_MATRIX, source="HydroDyn AddBQuad (6x6); empty: none")

    rotor_cog_with_cone: bool = param(
        False, unit="", doc="the rotor's centre of mass upwind of the rotor centre by the coned "
        "blades' (false: at the rotor centre)",
        source="the paper's budget: the rotor at its centre; an imported deck: true (ElastoDyn's "
        "blades are straight on the precone: their mass lies upwind of the apex)")
    tower_drag_elevation_m: tuple[float, ...] = param(
        (), unit="m", doc="heights above SWL of the tower's aerodynamic drag nodes; empty: no "
        "tower drag", bound="empty or >= 2 increasing heights",
        heading="The tower's aerodynamic drag (AeroDyn TwrAero, fowtfd.models.tower_aero); empty: "
        "none, as the paper's model.",
        source=f"none in the paper's model; {_DECK}: AeroDyn15 TwrElev (TwrAero = True)")
    tower_drag_diameter_m: tuple[float, ...] = param(
        (), unit="m", doc="the tower's diameter at each drag node",
        bound="one > 0 per tower_drag_elevation_m",
        source=f"none; {_DECK}: AeroDyn15 TwrDiam")
    tower_drag_coefficient: tuple[float, ...] = param(
        (), unit="-", doc="the tower's drag coefficient at each drag node",
        bound="one in [0, 5] per tower_drag_elevation_m",
        source=f"none; {_DECK}: AeroDyn15 TwrCd")

    def _check_tower_drag(self):
        z = self.tower_drag_elevation_m
        if z and (len(z) < 2 or any(b <= a for a, b in zip(z, z[1:]))):
            raise InputError("platform.tower_drag_elevation_m", z, "empty or >= 2 increasing "
                             "heights [m]")
        for name, lo, hi in (("tower_drag_diameter_m", 0.0, None),
                             ("tower_drag_coefficient", 0.0, 5.0)):
            v = getattr(self, name)
            if len(v) != len(z):
                raise InputError(f"platform.{name}", v, f"{len(z)} numbers, one per "
                                 "tower_drag_elevation_m")
            for x in v:
                check_number(f"platform.{name}", x, lo, hi, lo_open=name.endswith("_m"))

    def _check_shapes(self):
        self._check_tower_drag()
        for name in ("platform_cog_m", "platform_inertia_kg_m2"):
            if len(getattr(self, name)) != 3:
                raise InputError(f"platform.{name}", getattr(self, name), "three numbers")
        if len(self.additional_preload) not in (0, 6):
            raise InputError("platform.additional_preload", self.additional_preload,
                             "empty or six numbers")
        for name in ("additional_stiffness", "additional_linear_damping",
                     "additional_quadratic_damping"):
            m = getattr(self, name)
            if m and (len(m) != 6 or any(len(r) != 6 for r in m)):
                raise InputError(f"platform.{name}", m, _MATRIX)
        if len(self.nacelle_inertia_kg_m2) != 3:
            raise InputError("platform.nacelle_inertia_kg_m2", self.nacelle_inertia_kg_m2,
                             "three principal inertias [kg m^2]")

    def _check_relations(self):
        if self.mass_model == "rigid":
            check_number("platform.platform_mass_kg", self.platform_mass_kg, 0.0, lo_open=True)
            for v in self.platform_inertia_kg_m2:
                check_number("platform.platform_inertia_kg_m2", v, 0.0)
        check_number("platform.column_wall_thickness_m", self.column_wall_thickness_m, 0.0,
                     self.column_radius_m / 2, lo_open=True)
        check_number("platform.tower_base_height_m", self.tower_base_height_m, 0.0,
                     self.tower_top_height_m)


@section("plant", note="The nonlinear model's viscous drag and the numerics of the time-domain "
         "plant (fowtfd.models.fowt, fowtfd.models.simulate).")
class PlantConfig:
    """Hydrodynamic options of the nonlinear model and the numerics of the time-domain plant."""

    drag_coefficient: float = param(
        0.6, unit="-", lo=0.0, hi=5.0, doc="transverse Morison drag coefficient of the columns; "
        "0 switches drag off",
        source="transverse Morison drag coefficient of the columns: the value the OC3-Hywind "
        "spar's HydroDyn model uses (Jonkman 2010, NREL/TP-500-47535) for a concrete/steel column "
        "of similar diameter; 0 switches drag off")
    drag_strips_per_column: int = param(
        8, unit="-", lo=1, hi=100, doc="strips of the drag's strip theory over each column",
        source="derivation: strip theory over the 56 m draft in 7 m strips (midpoint rule); the "
        "loads are within 1.3 % of 64 strips' (tests/test_fowt.py), well inside the uncertainty "
        "of Cd itself")
    radiation_memory_s: float = param(
        90.0, unit="s", lo=0.0, hi=200.0, lo_open=True,
        doc="length of the retardation kernel in the plant's radiation convolution",
        source="derivation: length of the retardation kernel K(t) in the plant's convolution, "
        "Tukey-windowed over its second half; keeps the damping in the wave band within 1 % and "
        "the slow modes' damping errors negligible (fowtfd.models.simulate.retardation_taps, its "
        "test)")
    output_step_s: float = param(0.1, unit="s", lo=0.0, hi=1.0, lo_open=True,
                                 doc="the plant's output (sampling) step",
                                 source="paper section 4: 0.1 s sampling")
    substeps: int = param(
        2, unit="-", lo=1, hi=64, doc="RK4 substeps per output step",
        source="RK4 substeps per output step (0.05 s): 600 s of the paper's case differ from 4 "
        "substeps by < 0.05 % of each output's std (1 substep: 0.26 %); tests/test_simulate.py")
    wave_ramp_s: float = param(
        60.0, unit="s", lo=0.0, hi=1000.0, doc="length of the raised-cosine ramp of the sea",
        source="derivation: the sea builds up over 60 s (8 peak periods of the paper's Tp "
        "7.42 s, raised cosine) so that switching it on does not ring the 300-600 s surge/sway "
        "modes; fowtfd.models.simulate")
    second_order: str = param(
        "none", unit="", choices=("none", "newman"),
        doc="second-order wave loads: \"none\" or \"newman\" (slow drift from mean_drift_file)",
        source="no second-order wave loads: the TripleSpar has no QTF data (its database is first "
        "order); \"newman\" = slow drift by Newman's approximation from mean_drift_file "
        "(fowtfd.models.hydro.qtf)")
    mean_drift_file: str = param(
        "", unit="", doc="the mean-drift CSV of Newman's approximation",
        bound="a file when second_order = \"newman\"",
        source="\"\" = none (second_order = \"none\"); Newman's approximation from this file "
        "(fowtfd.models.hydro.qtf)")

    def _check_relations(self):
        if self.second_order == "newman" and not self.mean_drift_file:
            raise InputError("plant.mean_drift_file", self.mean_drift_file,
                             "a mean-drift CSV when second_order = 'newman'")
