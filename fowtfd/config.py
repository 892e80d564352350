"""Configuration: TOML files loaded into frozen, keyword-only dataclasses.

The default configuration (``fowtfd/data/default.toml``) is the paper's DTU 10MW turbine on the
TripleSpar platform; every number in it carries its source in a comment.  A user passes another file
with ``--config FILE``; a file may give only the sections and fields it changes, the rest keep their
defaults.  Unknown sections or fields are errors (a typo must not be silently ignored).
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from .errors import ConfigError, InputError

__all__ = ["Environment", "MooringConfig", "RotorConfig", "DrivetrainConfig", "ControllerConfig",
           "PlatformConfig", "PlantConfig", "InflowConfig", "SensorsConfig", "ObserverConfig",
           "LinearizeConfig", "Config", "load_config", "default_config_path"]


def _check(name: str, value: float, lo: float | None = None, hi: float | None = None,
           lo_open: bool = False) -> None:
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        raise InputError(name, value, "a finite number")
    if lo is not None and (value < lo or (lo_open and value == lo)):
        rng = f"{'>' if lo_open else '>='} {lo}" + (f" and <= {hi}" if hi is not None else "")
        raise InputError(name, value, rng)
    if hi is not None and value > hi:
        raise InputError(name, value, f"<= {hi}")


@dataclass(frozen=True, kw_only=True)
class Environment:
    """Sea and gravity: one object passed to every subsystem (no repeated ``rho`` defaults)."""

    water_density_kg_m3: float = 1025.0
    gravity_m_s2: float = 9.80665
    water_depth_m: float = 180.0

    def __post_init__(self):
        _check("environment.water_density_kg_m3", self.water_density_kg_m3, 0.0, lo_open=True)
        _check("environment.gravity_m_s2", self.gravity_m_s2, 0.0, lo_open=True)
        _check("environment.water_depth_m", self.water_depth_m, 0.0, lo_open=True)


@dataclass(frozen=True, kw_only=True)
class MooringConfig:
    """A spread mooring of identical, radially laid lines (the paper's Table 1).

    Line ``i`` (1-based in user-facing output) has its anchor at heading
    ``upwind_heading_deg + line_angles_deg[i-1]`` (degrees from +x towards +y), at radius
    ``anchor_radius_m`` and depth ``anchor_depth_m`` below SWL; its fairlead at the same heading in
    the platform frame, at radius ``fairlead_radius_m`` and height ``fairlead_height_m`` above SWL.
    """

    line_angles_deg: tuple[float, ...] = (0.0, 120.0, 240.0)
    upwind_heading_deg: float = 180.0
    anchor_radius_m: float = 599.98
    anchor_depth_m: float = 180.0
    fairlead_radius_m: float = 47.181
    fairlead_height_m: float = 8.7
    unstretched_length_m: float = 707.0
    diameter_m: float = 0.18
    mass_per_length_kg_m: float = 594.0
    axial_stiffness_N: float = 2.76696e9
    seabed_friction: float = 0.0
    max_strain: float = 0.2
    # the MoorDyn plant's line hydrodynamics and seabed (fowtfd.models.mooring.moordyn)
    moordyn_cd: float = 1.333
    moordyn_ca: float = 1.0
    moordyn_cd_axial: float = 0.64
    moordyn_ca_axial: float = 0.5
    moordyn_internal_damping: float = -1.0   # BA [N s], negative: -zeta (fraction of critical)
    moordyn_seabed_stiffness_Pa_m: float = 3.0e6
    moordyn_seabed_damping_Pa_s_m: float = 3.0e5

    def __post_init__(self):
        object.__setattr__(self, "line_angles_deg", tuple(float(a) for a in self.line_angles_deg))
        if len(self.line_angles_deg) < 1:
            raise InputError("mooring.line_angles_deg", self.line_angles_deg, "at least one line")
        for a in self.line_angles_deg:
            _check("mooring.line_angles_deg", a)
        _check("mooring.upwind_heading_deg", self.upwind_heading_deg)
        _check("mooring.anchor_radius_m", self.anchor_radius_m, 0.0, lo_open=True)
        _check("mooring.anchor_depth_m", self.anchor_depth_m, 0.0, lo_open=True)
        _check("mooring.fairlead_radius_m", self.fairlead_radius_m, 0.0)
        _check("mooring.fairlead_height_m", self.fairlead_height_m, -self.anchor_depth_m,
               lo_open=True)
        _check("mooring.unstretched_length_m", self.unstretched_length_m, 0.0, lo_open=True)
        _check("mooring.diameter_m", self.diameter_m, 0.0)
        _check("mooring.mass_per_length_kg_m", self.mass_per_length_kg_m, 0.0, lo_open=True)
        _check("mooring.axial_stiffness_N", self.axial_stiffness_N, 0.0, lo_open=True)
        _check("mooring.seabed_friction", self.seabed_friction, 0.0)
        _check("mooring.max_strain", self.max_strain, 0.0, 1.0, lo_open=True)
        for name in ("moordyn_cd", "moordyn_ca", "moordyn_cd_axial", "moordyn_ca_axial",
                     "moordyn_seabed_stiffness_Pa_m", "moordyn_seabed_damping_Pa_s_m"):
            _check(f"mooring.{name}", getattr(self, name), 0.0)
        _check("mooring.moordyn_internal_damping", self.moordyn_internal_damping)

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


@dataclass(frozen=True, kw_only=True)
class RotorConfig:
    """Rotor geometry used by the aerodynamics (blade data: ``fowtfd/data/dtu10mw``)."""

    n_blades: int = 3
    hub_radius_m: float = 2.8
    cone_deg: float = 2.5
    tilt_deg: float = 5.0
    hub_height_m: float = 119.0
    hub_overhang_m: float = 7.1
    air_density_kg_m3: float = 1.225
    tables_file: str = ""

    def hub_position_body_m(self) -> tuple[float, float, float]:
        """Rotor centre in the platform frame: upwind of the tower by the overhang along the
        tilted shaft, at hub height."""
        import math
        return (-self.hub_overhang_m * math.cos(math.radians(self.tilt_deg)), 0.0, self.hub_height_m)

    def __post_init__(self):
        if not isinstance(self.n_blades, int) or self.n_blades < 1:
            raise InputError("rotor.n_blades", self.n_blades, "an integer >= 1")
        _check("rotor.hub_radius_m", self.hub_radius_m, 0.0)
        _check("rotor.cone_deg", self.cone_deg, -30.0, 30.0)
        _check("rotor.tilt_deg", self.tilt_deg, -30.0, 30.0)
        _check("rotor.hub_height_m", self.hub_height_m, 0.0, lo_open=True)
        _check("rotor.hub_overhang_m", self.hub_overhang_m, 0.0)
        _check("rotor.air_density_kg_m3", self.air_density_kg_m3, 0.0, lo_open=True)


@dataclass(frozen=True, kw_only=True)
class DrivetrainConfig:
    """Rigid drivetrain: gearbox ratio, generator inertia (high-speed shaft), hub inertia."""

    gearbox_ratio: float = 50.0
    generator_inertia_hss_kg_m2: float = 1500.5
    hub_inertia_kg_m2: float = 325700.0
    blade_mass_file: str = ""      # "" = the DTU 10MW blade's st file; else a CSV span_m, mass_kg_m

    def __post_init__(self):
        _check("drivetrain.gearbox_ratio", self.gearbox_ratio, 0.0, lo_open=True)
        _check("drivetrain.generator_inertia_hss_kg_m2", self.generator_inertia_hss_kg_m2, 0.0)
        _check("drivetrain.hub_inertia_kg_m2", self.hub_inertia_kg_m2, 0.0)


@dataclass(frozen=True, kw_only=True)
class ControllerConfig:
    """Baseline variable-speed, collective-pitch controller (the DTU 10MW's, detuned)."""

    rated_power_W: float = 10.0e6
    generator_efficiency: float = 0.94
    min_rotor_speed_rpm: float = 6.0
    rated_rotor_speed_rpm: float = 9.6
    cut_in_wind_m_s: float = 4.0
    cut_out_wind_m_s: float = 25.0
    min_pitch_deg: float = 0.0
    max_pitch_deg: float = 30.0
    above_rated: str = "constant_torque"
    optimal_torque_gain_Nm_s2: float = 0.0
    torque_pi_kp_Nm_s: float = 70.84e6
    torque_pi_ki_Nm: float = 15.9e6
    torque_ramp_slope_Nm_s: float = 0.0   # slope of the region-2.5 ramp; 0 = torque_pi_kp_Nm_s
    speed_filter_frequency_Hz: float = 0.4
    speed_filter_damping: float = 0.7
    pitch_natural_frequency_rad_s: float = 0.10
    pitch_damping_ratio: float = 0.7
    min_pitch_table_wind_m_s: tuple[float, ...] = ()
    min_pitch_table_deg: tuple[float, ...] = ()
    min_pitch_max_cp_near_rated: bool = True
    min_pitch_wind_filter_s: float = 12.5
    # floating feedback (ROSCO's Fl_Mode = 2): pitch += gain(U_f) x filtered platform pitch rate;
    # no gain (the default, the paper's controller): off, and no filter states
    floating_feedback_gain_s: tuple[float, ...] = ()
    floating_feedback_wind_m_s: tuple[float, ...] = ()   # schedule over the filtered wind
    # its filters; defaults (used only with a gain) ROSCO's IEA-15-240-RWT-UMaineSemi_DISCON.IN
    # F_FlCornerFreq (0.213 rad/s, damping 1.0) and F_FlHighPassFreq (0.01042 rad/s)
    floating_feedback_lowpass_rad_s: float = 0.213
    floating_feedback_lowpass_damping: float = 1.0
    floating_feedback_highpass_rad_s: float = 0.01042
    # ROSCO's tower-top notch filters on the floating feedback's signal (F_TwrTopNotch_Ind of
    # F_NotchFreqs, F_NotchBetaNum, F_NotchBetaDen); empty: none
    floating_feedback_notch_rad_s: tuple[float, ...] = ()
    floating_feedback_notch_beta_num: tuple[float, ...] = ()
    floating_feedback_notch_beta_den: tuple[float, ...] = ()
    # ROSCO's set-point smoother (SS_Mode = 1); off (the default, the paper's controller): no state.
    # Its numbers, used only with it on, default to IEA-15-240-RWT-UMaineSemi_DISCON.IN's
    # SS_VSGain, SS_PCGain and F_SSCornerFreq
    setpoint_smoothing: bool = False
    setpoint_smoother_torque_gain: float = 1.0
    setpoint_smoother_pitch_gain: float = 0.001
    setpoint_smoother_corner_rad_s: float = 0.6283

    def __post_init__(self):
        _check("controller.rated_power_W", self.rated_power_W, 0.0, lo_open=True)
        _check("controller.generator_efficiency", self.generator_efficiency, 0.0, 1.0, lo_open=True)
        _check("controller.min_rotor_speed_rpm", self.min_rotor_speed_rpm, 0.0, lo_open=True)
        _check("controller.rated_rotor_speed_rpm", self.rated_rotor_speed_rpm,
               self.min_rotor_speed_rpm, lo_open=True)
        _check("controller.cut_in_wind_m_s", self.cut_in_wind_m_s, 0.0, lo_open=True)
        _check("controller.cut_out_wind_m_s", self.cut_out_wind_m_s, self.cut_in_wind_m_s,
               lo_open=True)
        _check("controller.min_pitch_deg", self.min_pitch_deg, -10.0, 30.0)
        _check("controller.max_pitch_deg", self.max_pitch_deg, self.min_pitch_deg, 90.0,
               lo_open=True)
        if self.above_rated not in ("constant_power", "constant_torque"):
            raise InputError("controller.above_rated", self.above_rated,
                             "'constant_power' or 'constant_torque'")
        _check("controller.optimal_torque_gain_Nm_s2", self.optimal_torque_gain_Nm_s2, 0.0)
        _check("controller.torque_pi_kp_Nm_s", self.torque_pi_kp_Nm_s, 0.0, lo_open=True)
        _check("controller.torque_pi_ki_Nm", self.torque_pi_ki_Nm, 0.0, lo_open=True)
        _check("controller.torque_ramp_slope_Nm_s", self.torque_ramp_slope_Nm_s, 0.0)
        _check("controller.speed_filter_frequency_Hz", self.speed_filter_frequency_Hz, 0.0,
               lo_open=True)
        _check("controller.speed_filter_damping", self.speed_filter_damping, 0.0, lo_open=True)
        _check("controller.pitch_natural_frequency_rad_s", self.pitch_natural_frequency_rad_s,
               0.0, lo_open=True)
        _check("controller.pitch_damping_ratio", self.pitch_damping_ratio, 0.0, lo_open=True)
        for name in ("min_pitch_table_wind_m_s", "min_pitch_table_deg"):
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        u, th = self.min_pitch_table_wind_m_s, self.min_pitch_table_deg
        if len(u) != len(th) or len(u) == 1 or any(b <= a for a, b in zip(u, u[1:])):
            raise InputError("controller.min_pitch_table_wind_m_s", u, "empty, or >= 2 strictly "
                             "increasing wind speeds, as many as min_pitch_table_deg")
        for v in th:
            _check("controller.min_pitch_table_deg", v, self.min_pitch_deg, self.max_pitch_deg)
        if not isinstance(self.min_pitch_max_cp_near_rated, bool):
            raise InputError("controller.min_pitch_max_cp_near_rated",
                             self.min_pitch_max_cp_near_rated, "true or false")
        _check("controller.min_pitch_wind_filter_s", self.min_pitch_wind_filter_s, 0.1, 600.0)
        for name in ("floating_feedback_gain_s", "floating_feedback_wind_m_s"):
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        kf, uf = self.floating_feedback_gain_s, self.floating_feedback_wind_m_s
        if len(kf) > 1 and (len(uf) != len(kf) or any(b <= a for a, b in zip(uf, uf[1:]))):
            raise InputError("controller.floating_feedback_wind_m_s", uf, "as many strictly "
                             "increasing wind speeds as floating_feedback_gain_s (for two or more "
                             "gains)")
        for v in kf:
            _check("controller.floating_feedback_gain_s", v, -100.0, 100.0)
        _check("controller.floating_feedback_lowpass_rad_s", self.floating_feedback_lowpass_rad_s,
               0.0, 100.0, lo_open=True)
        _check("controller.floating_feedback_lowpass_damping",
               self.floating_feedback_lowpass_damping, 0.0, 10.0, lo_open=True)
        _check("controller.floating_feedback_highpass_rad_s",
               self.floating_feedback_highpass_rad_s, 0.0, 100.0)
        notch = ("floating_feedback_notch_rad_s", "floating_feedback_notch_beta_num",
                 "floating_feedback_notch_beta_den")
        for name in notch:
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        if len({len(getattr(self, name)) for name in notch}) != 1:
            raise InputError("controller.floating_feedback_notch_beta_num",
                             self.floating_feedback_notch_beta_num, "as many numerator and "
                             "denominator dampings as floating_feedback_notch_rad_s frequencies")
        for v in self.floating_feedback_notch_rad_s:
            _check("controller.floating_feedback_notch_rad_s", v, 0.0, 1000.0, lo_open=True)
        for v in self.floating_feedback_notch_beta_num:
            _check("controller.floating_feedback_notch_beta_num", v, 0.0, 10.0)
        for v in self.floating_feedback_notch_beta_den:
            _check("controller.floating_feedback_notch_beta_den", v, 0.0, 10.0, lo_open=True)
        if not isinstance(self.setpoint_smoothing, bool):
            raise InputError("controller.setpoint_smoothing", self.setpoint_smoothing,
                             "true or false")
        _check("controller.setpoint_smoother_torque_gain", self.setpoint_smoother_torque_gain,
               0.0, 100.0)
        _check("controller.setpoint_smoother_pitch_gain", self.setpoint_smoother_pitch_gain,
               0.0, 100.0)
        _check("controller.setpoint_smoother_corner_rad_s", self.setpoint_smoother_corner_rad_s,
               0.0, 100.0, lo_open=True)


@dataclass(frozen=True, kw_only=True)
class PlatformConfig:
    """TripleSpar geometry (paper Table 1) and the mass budget's assumptions (default.toml)."""

    column_radius_m: float = 7.5
    draft_m: float = 56.0
    column_height_above_swl_m: float = 10.0
    column_distance_m: float = 26.0
    tower_base_height_m: float = 25.0
    displacement_m3: float = 29497.7
    concrete_density_kg_m3: float = 2500.0
    column_wall_thickness_m: float = 0.4
    column_bottom_slab_m: float = 1.0
    column_top_cap_m: float = 0.4
    deck_mass_kg: float = 1.0e6
    deck_cog_height_m: float = 17.5
    ballast_density_kg_m3: float = 2500.0
    nacelle_mass_kg: float = 446040.0
    nacelle_cog_downwind_m: float = 2.687
    nacelle_cog_above_tower_top_m: float = 2.449
    nacelle_inertia_kg_m2: tuple[float, float, float] = (410600.0, 4106000.0, 4106000.0)
    hub_mass_kg: float = 105520.0
    tower_top_height_m: float = 115.63
    # an imported deck (fowtfd import openfast): the platform as one rigid mass, its own tower and
    # hydrodynamic database, and HydroDyn's additional loads; the defaults keep the TripleSpar budget
    mass_model: str = "budget"     # "budget" (TripleSpar, item by item) or "rigid" (the fields below)
    platform_mass_kg: float = 0.0
    platform_cog_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    platform_inertia_kg_m2: tuple[float, float, float] = (0.0, 0.0, 0.0)   # roll, pitch, yaw about CoG
    yaw_bearing_mass_kg: float = 0.0
    tower_mass_file: str = ""      # "" = the DTU 10MW tower's st file; else a CSV height_m, mass_kg_m
    hydro_database_file: str = ""  # "" = the shipped TripleSpar database
    identification_file: str = ""  # "" = fit the database (cached); else an ident.h5 of fowtfd
    #                                identify on that database (its fingerprint is checked)
    additional_preload: tuple[float, ...] = ()            # HydroDyn AddF0 (6) [N, N m]
    additional_stiffness: tuple[tuple[float, ...], ...] = ()         # AddCLin (6x6)
    additional_linear_damping: tuple[tuple[float, ...], ...] = ()    # AddBLin (6x6)
    additional_quadratic_damping: tuple[tuple[float, ...], ...] = ()  # AddBQuad (6x6)

    def __post_init__(self):
        object.__setattr__(self, "nacelle_inertia_kg_m2",
                           tuple(float(v) for v in self.nacelle_inertia_kg_m2))
        if self.mass_model not in ("budget", "rigid"):
            raise InputError("platform.mass_model", self.mass_model, "'budget' or 'rigid'")
        for name in ("platform_cog_m", "platform_inertia_kg_m2"):
            v = tuple(float(x) for x in getattr(self, name))
            if len(v) != 3:
                raise InputError(f"platform.{name}", v, "three numbers")
            object.__setattr__(self, name, v)
        if self.mass_model == "rigid":
            _check("platform.platform_mass_kg", self.platform_mass_kg, 0.0, lo_open=True)
            for v in self.platform_inertia_kg_m2:
                _check("platform.platform_inertia_kg_m2", v, 0.0)
        _check("platform.yaw_bearing_mass_kg", self.yaw_bearing_mass_kg, 0.0)
        pre = tuple(float(x) for x in self.additional_preload)
        if len(pre) not in (0, 6):
            raise InputError("platform.additional_preload", pre, "empty or six numbers")
        object.__setattr__(self, "additional_preload", pre)
        for name in ("additional_stiffness", "additional_linear_damping",
                     "additional_quadratic_damping"):
            m = tuple(tuple(float(x) for x in row) for row in getattr(self, name))
            if m and (len(m) != 6 or any(len(r) != 6 for r in m)):
                raise InputError(f"platform.{name}", m, "empty or a 6x6 matrix (six rows of six)")
            for row in m:
                for x in row:
                    _check(f"platform.{name}", x)
            object.__setattr__(self, name, m)
        for name in ("column_radius_m", "draft_m", "displacement_m3", "concrete_density_kg_m3",
                     "column_wall_thickness_m", "ballast_density_kg_m3", "nacelle_mass_kg",
                     "tower_top_height_m"):
            _check(f"platform.{name}", getattr(self, name), 0.0, lo_open=True)
        for name in ("column_height_above_swl_m", "column_distance_m", "tower_base_height_m",
                     "column_bottom_slab_m", "column_top_cap_m", "deck_mass_kg", "hub_mass_kg",
                     "nacelle_cog_above_tower_top_m"):
            _check(f"platform.{name}", getattr(self, name), 0.0)
        _check("platform.column_wall_thickness_m", self.column_wall_thickness_m, 0.0,
               self.column_radius_m / 2, lo_open=True)
        _check("platform.tower_base_height_m", self.tower_base_height_m, 0.0,
               self.tower_top_height_m)
        if len(self.nacelle_inertia_kg_m2) != 3:
            raise InputError("platform.nacelle_inertia_kg_m2", self.nacelle_inertia_kg_m2,
                             "three principal inertias [kg m^2]")


@dataclass(frozen=True, kw_only=True)
class PlantConfig:
    """Hydrodynamic options of the nonlinear model and the numerics of the time-domain plant."""

    drag_coefficient: float = 0.6
    drag_strips_per_column: int = 8
    radiation_memory_s: float = 90.0
    output_step_s: float = 0.1
    substeps: int = 2
    wave_ramp_s: float = 60.0
    second_order: str = "none"    # "none" or "newman" (slow drift from mean_drift_file)
    mean_drift_file: str = ""

    def __post_init__(self):
        _check("plant.drag_coefficient", self.drag_coefficient, 0.0, 5.0)
        if not isinstance(self.drag_strips_per_column, int) or not 1 <= self.drag_strips_per_column <= 100:
            raise InputError("plant.drag_strips_per_column", self.drag_strips_per_column,
                             "an integer in [1, 100]")
        _check("plant.radiation_memory_s", self.radiation_memory_s, 0.0, 200.0, lo_open=True)
        _check("plant.output_step_s", self.output_step_s, 0.0, 1.0, lo_open=True)
        _check("plant.wave_ramp_s", self.wave_ramp_s, 0.0, 1000.0)
        if not isinstance(self.substeps, int) or not 1 <= self.substeps <= 64:
            raise InputError("plant.substeps", self.substeps, "an integer in [1, 64]")
        if self.second_order not in ("none", "newman"):
            raise InputError("plant.second_order", self.second_order, "'none' or 'newman'")
        if self.second_order == "newman" and not self.mean_drift_file:
            raise InputError("plant.mean_drift_file", self.mean_drift_file,
                             "a mean-drift CSV when second_order = 'newman'")


@dataclass(frozen=True, kw_only=True)
class InflowConfig:
    """How a turbulent field is built and reduced to the rotor-effective wind
    (:mod:`fowtfd.models.inflow.turbulence`)."""

    shear_exponent: float = 0.14
    lambda_1_m: float = 0.0
    rings: int = 4
    points_per_ring: int = 8

    def __post_init__(self):
        _check("inflow.shear_exponent", self.shear_exponent, -0.5, 1.0)
        _check("inflow.lambda_1_m", self.lambda_1_m, 0.0, 1000.0)
        if not isinstance(self.rings, int) or not 1 <= self.rings <= 20:
            raise InputError("inflow.rings", self.rings, "an integer in [1, 20]")
        if not isinstance(self.points_per_ring, int) or not 3 <= self.points_per_ring <= 64:
            raise InputError("inflow.points_per_ring", self.points_per_ring,
                             "an integer in [3, 64]")


@dataclass(frozen=True, kw_only=True)
class SensorsConfig:
    """The turbine's instruments: noise (standard deviations) and sample times
    (:mod:`fowtfd.models.sensors`)."""

    rotor_speed_std_rad_s: float = 1e-3
    rotor_speed_sample_s: float = 0.1
    blade_pitch_std_deg: float = 0.02
    blade_pitch_sample_s: float = 0.1
    generator_torque_std_Nm: float = 1.06e3
    generator_torque_sample_s: float = 0.1
    gnss_horizontal_std_m: float = 0.05
    gnss_vertical_std_m: float = 0.10
    gnss_yaw_std_deg: float = 0.1
    gnss_sample_s: float = 0.1
    imu_roll_pitch_std_deg: float = 0.01
    imu_sample_s: float = 0.1
    tension_cells: bool = False
    tension_std_N: float = 10.0e3
    tension_sample_s: float = 0.1
    anemometer_std_m_s: float = 0.1
    anemometer_sample_s: float = 0.1
    anemometer_distance_constant_m: float = 2.5
    anemometer_induction_fraction: float = 1.0
    wave_preview: str = "perfect"
    wave_preview_coherence_s: float = 130.0

    def __post_init__(self):
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if "_std" in f.name:
                _check(f"sensors.{f.name}", v, 0.0)
            elif f.name.endswith("_sample_s"):
                _check(f"sensors.{f.name}", v, 0.0, 60.0, lo_open=True)
        _check("sensors.anemometer_distance_constant_m", self.anemometer_distance_constant_m, 0.0,
               50.0)
        _check("sensors.anemometer_induction_fraction", self.anemometer_induction_fraction, 0.0,
               2.0)
        _check("sensors.wave_preview_coherence_s", self.wave_preview_coherence_s, 0.0, 1e6,
               lo_open=True)
        if not isinstance(self.tension_cells, bool):
            raise InputError("sensors.tension_cells", self.tension_cells, "true or false")
        if self.wave_preview not in ("perfect", "radar", "none"):
            raise InputError("sensors.wave_preview", self.wave_preview,
                             "'perfect' (the paper's), 'radar' or 'none'")


@dataclass(frozen=True, kw_only=True)
class ObserverConfig:
    """The observer's model (:func:`fowtfd.linearize.reduce.observer_model`): ``states = 0`` the
    full linear model, ``n`` its balanced truncation to ``n`` states."""

    states: int = 0

    def __post_init__(self):
        if not (isinstance(self.states, int) and not isinstance(self.states, bool)
                and 0 <= self.states <= 10000):
            raise InputError("observer.states", self.states,
                             "0 (the full model) or a number of states in [1, 10000]")


@dataclass(frozen=True, kw_only=True)
class LinearizeConfig:
    """How the linear model holds the plant's quadratic drag (:mod:`fowtfd.linearize.drag`):
    ``"none"`` drops it (its derivative at rest is zero; the paper's model), ``"stochastic"``
    replaces it by Borgman's equivalent linear damping for the response to this sea state (and,
    with ``drag_turbulence_class``, the IEC turbulence of that class)."""

    drag_linearization: str = "none"
    drag_sea_hs_m: float = 2.66
    drag_sea_tp_s: float = 7.42
    drag_sea_gamma: float = 3.3
    drag_turbulence_class: str = ""
    drag_max_iterations: int = 30
    drag_tolerance: float = 1e-3

    def __post_init__(self):
        if self.drag_linearization not in ("none", "stochastic"):
            raise InputError("linearize.drag_linearization", self.drag_linearization,
                             "'none' or 'stochastic'")
        _check("linearize.drag_sea_hs_m", self.drag_sea_hs_m, 0.0, 30.0)
        _check("linearize.drag_sea_tp_s", self.drag_sea_tp_s, 1.0, 40.0)
        _check("linearize.drag_sea_gamma", self.drag_sea_gamma, 1.0, 7.0)
        if self.drag_turbulence_class not in ("", "A+", "A", "B", "C"):
            raise InputError("linearize.drag_turbulence_class", self.drag_turbulence_class,
                             "'' (no turbulence) or an IEC 61400-1 class: 'A+', 'A', 'B', 'C'")
        if not (isinstance(self.drag_max_iterations, int) and not isinstance(
                self.drag_max_iterations, bool) and 1 <= self.drag_max_iterations <= 200):
            raise InputError("linearize.drag_max_iterations", self.drag_max_iterations,
                             "an integer in [1, 200]")
        _check("linearize.drag_tolerance", self.drag_tolerance, 1e-9, 0.1)


@dataclass(frozen=True, kw_only=True)
class Config:
    """The whole configuration: one object handed down to every builder."""

    environment: Environment = field(default_factory=Environment)
    mooring: MooringConfig = field(default_factory=MooringConfig)
    rotor: RotorConfig = field(default_factory=RotorConfig)
    drivetrain: DrivetrainConfig = field(default_factory=DrivetrainConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    platform: PlatformConfig = field(default_factory=PlatformConfig)
    plant: PlantConfig = field(default_factory=PlantConfig)
    inflow: InflowConfig = field(default_factory=InflowConfig)
    sensors: SensorsConfig = field(default_factory=SensorsConfig)
    observer: ObserverConfig = field(default_factory=ObserverConfig)
    linearize: LinearizeConfig = field(default_factory=LinearizeConfig)
    source: str = "built-in default"

    def __post_init__(self):
        m, env = self.mooring, self.environment
        if m.anchor_depth_m > env.water_depth_m + 1e-9:
            raise InputError("mooring.anchor_depth_m", m.anchor_depth_m,
                             f"<= environment.water_depth_m = {env.water_depth_m}")
        if m.wet_weight_N_m(env) <= 0:
            raise InputError("mooring.mass_per_length_kg_m", m.mass_per_length_kg_m,
                             "> the displaced mass rho*pi*d^2/4 = "
                             f"{env.water_density_kg_m3 * math.pi * m.diameter_m**2 / 4:.6g} kg/m",
                             "buoyant lines are not modelled")

    def to_dict(self) -> dict:
        out = {name: dataclasses.asdict(getattr(self, name)) for name in _SECTIONS}
        out["source"] = self.source
        return out


_SECTIONS = {"environment": Environment, "mooring": MooringConfig, "rotor": RotorConfig,
             "drivetrain": DrivetrainConfig, "controller": ControllerConfig,
             "platform": PlatformConfig, "plant": PlantConfig, "inflow": InflowConfig,
             "sensors": SensorsConfig, "observer": ObserverConfig, "linearize": LinearizeConfig}


def default_config_path() -> Path:
    return Path(str(resources.files("fowtfd") / "data" / "default.toml"))


def _read_toml(path: Path) -> dict:
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise ConfigError(f"configuration file not found: {path}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"configuration file {path} is not valid TOML: {exc}") from None


def _build(data: dict, origin: str) -> Config:
    unknown = set(data) - set(_SECTIONS)
    if unknown:
        raise ConfigError(f"{origin}: unknown section(s) {sorted(unknown)}; "
                          f"allowed: {sorted(_SECTIONS)}")
    parts = {}
    for name, cls in _SECTIONS.items():
        section = data.get(name, {})
        if not isinstance(section, dict):
            raise ConfigError(f"{origin}: [{name}] must be a table")
        allowed = {f.name for f in dataclasses.fields(cls)}
        bad = set(section) - allowed
        if bad:
            raise ConfigError(f"{origin}: unknown field(s) {sorted(bad)} in [{name}]; "
                              f"allowed: {sorted(allowed)}")
        try:
            parts[name] = cls(**section)
        except InputError as exc:
            raise ConfigError(f"{origin}: {exc}") from None
        except TypeError as exc:
            raise ConfigError(f"{origin}: [{name}]: {exc}") from None
    try:
        return Config(**parts, source=origin)
    except InputError as exc:
        raise ConfigError(f"{origin}: {exc}") from None


#: Fields naming a file: a relative path in a configuration file is relative to that file.
_PATH_FIELDS = (("rotor", "tables_file"), ("drivetrain", "blade_mass_file"),
                ("platform", "tower_mass_file"), ("platform", "hydro_database_file"),
                ("platform", "identification_file"), ("plant", "mean_drift_file"))


def load_config(path: str | Path | None = None) -> Config:
    """Load the default configuration, overlaid with ``path`` if given.

    Fields missing from ``path`` keep their default values.  File names in ``path``
    (:data:`_PATH_FIELDS`) are taken relative to its directory.  Raises :class:`ConfigError` for a
    missing or malformed file, an unknown field, or a value out of range.
    """
    data = _read_toml(default_config_path())
    origin = "built-in default"
    if path is not None:
        user = _read_toml(Path(path))
        for sec, key in _PATH_FIELDS:
            value = user.get(sec, {}).get(key) if isinstance(user.get(sec), dict) else None
            if isinstance(value, str) and value and not Path(value).is_absolute():
                user[sec][key] = str(Path(path).resolve().parent / value)
        for name, section in user.items():
            if isinstance(section, dict) and isinstance(data.get(name), dict):
                data[name] = {**data[name], **section}
            else:
                data[name] = section
        origin = str(path)
    return _build(data, origin)
