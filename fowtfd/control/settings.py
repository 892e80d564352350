"""The settings of ``fowtfd tune`` (:mod:`fowtfd.control`): one frozen keyword-only dataclass, each
field declared once with its unit, range, default and source (:func:`fowtfd.config.schema.param`),
checked when made (an :class:`~fowtfd.errors.InputError` naming ``tune.<field>``).  Light to
import: the command line reads it while building its parser."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..config.schema import param, validate

__all__ = ["TuneSettings"]

_ROSCO = "ROSCO's toolbox, rosco/toolbox/controller.py (NREL/ROSCO, Controller.tune_controller)"
_YAML = "IEA-15-240-RWT-UMaineSemi_ROSCO.yaml"


@dataclass(frozen=True, kw_only=True)
class TuneSettings:
    """How ``fowtfd tune`` designs and checks the controller (its options)."""

    SECTION: ClassVar[str] = "tune"

    wind_min_m_s: float = param(
        4.0, unit="m/s", lo=0.0, hi=100.0,
        doc="lowest wind of the grid (at least the cut-in); the grid ends at the cut-out",
        source="issue 30: 4-25 m/s (the IEA 15 MW deck's 3 m/s cut-in runs at 5 rpm, a "
               "tip-speed ratio of 21 beyond its rotor table's 16)")
    wind_step_m_s: float = param(
        1.0, unit="m/s", lo=0.05, hi=10.0,
        doc="step of the wind grid, wind_min_m_s to cut-out (both included)",
        source="the 4-25 m/s range of issue 30 at 1 m/s: 22 linear models")
    pitch_natural_frequency_rad_s: float = param(
        0.0, unit="rad/s", lo=0.0, hi=10.0,
        doc="closed-loop natural frequency of the pitch loop; 0 = [controller] "
            "pitch_natural_frequency_rad_s (an imported deck's omega_pc)",
        source=f"{_YAML} controller_params.omega_pc = 0.2 rad/s, through the importer")
    pitch_damping_ratio: float = param(
        0.0, unit="-", lo=0.0, hi=10.0,
        doc="closed-loop damping ratio of the pitch loop; 0 = [controller] pitch_damping_ratio",
        source=f"{_YAML} controller_params.zeta_pc = 1.0, through the importer")
    rosco_linear_fit: bool = param(
        True, unit="",
        doc="fit the rotor's A and B_beta by straight lines in wind speed before the pole "
            "placement, as ROSCO does (second_order_PI(linearize=True)); false: each wind's own",
        source=f"{_ROSCO}, ControllerTypes.second_order_PI: np.polyfit(v, A, 1), (v, B, 1)")
    pitch_plant: str = param(
        "linearization", unit="", choices=("linearization", "rosco_table"),
        doc="the rotor model the pitch PI is placed on: fowtfd's exact linearization (its rotor "
            "row: rotor-only, the platform held), or ROSCO's own rigid model from the DISCON.IN's "
            "Cp table and turbine numbers (WE_Jtot, WE_BladeRadius, PC_RefSpd, WE_FOPoles_v; "
            "fowtfd.control.rosco_table), which reproduces the deck's PC_GS_KP/KI",
        source=f"{_ROSCO}; docs/tune.md: the deck's WE_Jtot is 11.3 % below ElastoDyn's rotor "
               "inertia, which makes most of the 24 % in PC_GS_KP")
    torque_natural_frequency_rad_s: float = param(
        0.12, unit="rad/s", lo=0.0, lo_open=True, hi=10.0,
        doc="closed-loop natural frequency of the torque PI below rated (ROSCO's omega_vs)",
        source=f"{_YAML} controller_params.omega_vs")
    torque_damping_ratio: float = param(
        0.85, unit="-", lo=0.0, lo_open=True, hi=10.0,
        doc="closed-loop damping ratio of the torque PI below rated (ROSCO's zeta_vs)",
        source=f"{_YAML} controller_params.zeta_vs")
    platform_damping_target: float = param(
        0.30, unit="-", lo=0.0, lo_open=True, hi=1.0,
        doc="damping ratio of the platform-pitch mode the floating feedback gain is chosen for "
            "(the smallest gain that reaches it within disk_margin_target; the gain of the "
            "largest damping within it where none does)",
        source="derivation on the IEA 15 MW (docs/tune.md): on the rigid model 0.3 kept the "
               "pitch loop's disk margin >= 0.5 at every wind (0.2 left 0.45 at 12 m/s, 0.1 "
               "0.31) and the platform-pitch std in turbulence at or below the deck's to 18 m/s; "
               "with the tower modes the margin is a constraint of the search (0.29 at 12 m/s "
               "without it); the deck's Fl_Kp = -9.1984 s gives 0.16-0.35 at 14-19 m/s with "
               "fowtfd's own pitch gains")
    floating_gain_max_s: float = param(
        40.0, unit="s", lo=0.0, lo_open=True, hi=200.0,
        doc="largest floating feedback gain searched (fowtfd's sign, = -Fl_Kp)",
        source="about 4 x the deck's |Fl_Kp| = 9.1984 s (DISCON.IN)")
    floating_gain_points: int = param(
        41, unit="", lo=3, hi=5001,
        doc="points of the floating-gain search, 0 to floating_gain_max_s (then bisection "
            "between two of them to 1/4096 of a step)",
        source="1 s steps at the default maximum")
    drag_points: int = param(
        4, unit="", lo=0, hi=1000,
        doc="winds at which the stochastic drag linearization's equivalent damping is computed "
            "and interpolated between (0: at every wind; only with [linearize] "
            "drag_linearization = \"stochastic\")",
        source="about 1.5 s a wind on the VolturnUS-S (fowtfd.linearize.drag); 4 winds keep "
               "the 4-25 m/s tuning under 30 s (benchmarks/bench_tune.py)")
    floating: bool = param(
        True, unit="",
        doc="design the floating feedback (ROSCO's Fl_Mode = 2); false: keep the configuration's",
        source="issue 30")
    min_mode_frequency_Hz: float = param(
        0.01, unit="Hz", lo=0.0, hi=10.0,
        doc="modes below this frequency are left out of the damping target (slow drift of surge, "
            "sway and yaw, integrators)", source="issue 30: every closed-loop mode above 0.01 Hz")
    damping_target: float = param(
        0.05, unit="-", lo=0.0, hi=1.0, doc="damping ratio every closed-loop mode should reach",
        source="issue 30")
    disk_margin_target: float = param(
        0.5, unit="-", lo=0.0, hi=2.0, doc="symmetric disk margin the pitch loop should reach "
        "(also the floating gain search's constraint; 0: none)",
        source="issue 30; Seiler, Packard & Gahinet (2020), IEEE Control Systems 40(3): "
               "alpha = 0.5 is gain margin [0.6, 1.67] and phase margin 28 deg at once")

    proof_winds: tuple[float, ...] = param(
        (12.0, 14.0, 16.0, 18.0, 20.0, 22.0, 24.0), unit="m/s", lo=0.0, lo_open=True, hi=100.0,
        doc="mean winds of the time-domain proof (fowtfd tune --proof)",
        source="issue 30: above rated, where the gains differ")
    proof_seeds: int = param(1, unit="", lo=1, hi=100,
                             doc="turbulent runs a wind in the proof (seeds 1..n)",
                             source="one 700 s run: 10 min after the transient, as IEC 61400-1")
    proof_duration_s: float = param(700.0, unit="s", lo=100.0, hi=36000.0,
                                    doc="length of each proof run",
                                    source="600 s of statistics after proof_transient_s")
    proof_transient_s: float = param(100.0, unit="s", lo=0.0, hi=3600.0,
                                     doc="start of each proof run left out",
                                     source="the plant's wave ramp and the controller's start")
    proof_turbulence_class: str = param("B", unit="", choices=("A+", "A", "B", "C"),
                                        doc="IEC turbulence class of the proof's wind",
                                        source="IEC 61400-1 ed. 4 (the turbulence study's)")

    def __post_init__(self):
        validate(self)
