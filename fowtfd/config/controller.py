"""Configuration section ``[controller]``: the baseline variable-speed, collective-pitch controller
(the DTU 10MW's HAWC2 controller, detuned for the floating turbine; ROSCO's floating feedback and
set-point smoother for imported decks)."""

from __future__ import annotations

from ..errors import InputError
from .schema import param, section

__all__ = ["ControllerConfig"]

_HTC = "DTU_10MW_RWT.htc"
_IEA = "ROSCO's IEA-15-240-RWT-UMaineSemi_DISCON.IN"
_FF = "used only with a floating_feedback_gain_s"


@section("controller")
class ControllerConfig:
    """Baseline variable-speed, collective-pitch controller (the DTU 10MW's, detuned)."""

    rated_power_W: float = param(10.0e6, unit="W", lo=0.0, lo_open=True,
                                 doc="rated electrical power",
                                 source=f"{_HTC} dll constant 1 (10,000 kW, electrical)")
    generator_efficiency: float = param(0.94, unit="-", lo=0.0, hi=1.0, lo_open=True,
                                        doc="generator efficiency",
                                        source=f"{_HTC} generator_servo constant 4")
    min_rotor_speed_rpm: float = param(
        6.0, unit="rpm", lo=0.0, lo_open=True, doc="minimum rotor speed",
        source="paper Table 1 and Bak et al. 2013 (the HAWC2 dll's constant 2 is 5 rpm)")
    rated_rotor_speed_rpm: float = param(9.6, unit="rpm", lo="min_rotor_speed_rpm",
                                         lo_open=True, doc="rated rotor speed",
                                         source="paper Table 1; dll constant 3 (1.005 rad/s)")
    cut_in_wind_m_s: float = param(4.0, unit="m/s", lo=0.0, lo_open=True,
                                   doc="cut-in wind speed", source="paper Table 1")
    cut_out_wind_m_s: float = param(25.0, unit="m/s", lo="cut_in_wind_m_s", lo_open=True,
                                    doc="cut-out wind speed", source="paper Table 1")
    min_pitch_deg: float = param(0.0, unit="deg", lo=-10.0, hi=30.0,
                                 doc="fine (minimum) blade pitch",
                                 source="DTU 10MW fine pitch (Bak et al. 2013, 0 deg below rated)")
    max_pitch_deg: float = param(
        30.0, unit="deg", lo="min_pitch_deg", hi=90.0, lo_open=True, doc="maximum blade pitch",
        source="derivation: the operating range needs < 25 deg at 25 m/s; the shipped rotor table "
        "ends at 32 deg")
    above_rated: str = param(
        "constant_torque", unit="", choices=("constant_power", "constant_torque"),
        doc="generator torque law above rated speed",
        source=f"{_HTC} dll constant 15 = 2 (constant torque above rated); constant power "
        "(P/Omega) adds negative speed damping: with it the floating closed loop's "
        "platform-pitch/controller mode is unstable below 12 m/s (README, \"The controller "
        "across rated\")")
    optimal_torque_gain_Nm_s2: float = param(
        0.0, unit="N m s^2", lo=0.0, doc="K in Q = K Omega^2 (low-speed shaft); 0 = derived from "
        "the rotor table",
        source="K in Q = K Omega^2 (low-speed shaft); 0 = derived from the rotor table, rho/2 pi "
        "R^5 Cp_max / tsr_opt^3 (the HAWC2 dll uses 11.75e6)")
    torque_pi_kp_Nm_s: float = param(
        70.84e6, unit="N m s", lo=0.0, lo_open=True,
        doc="proportional gain of the torque PI holding the minimum speed",
        source="torque PI holding the minimum speed: HAWC2 dll constant 12 (also the slope of the "
        "ramp to rated torque at rated speed)")
    torque_pi_ki_Nm: float = param(15.9e6, unit="N m", lo=0.0, lo_open=True,
                                   doc="integral gain of the torque PI",
                                   source="HAWC2 dll constant 13")
    torque_ramp_slope_Nm_s: float = param(
        0.0, unit="N m s", lo=0.0, doc="slope of the region-2.5 ramp; 0 = torque_pi_kp_Nm_s",
        source="0 = torque_pi_kp_Nm_s, the HAWC2 dll's ramp to rated torque at rated speed")
    speed_filter_frequency_Hz: float = param(
        0.4, unit="Hz", lo=0.0, lo_open=True, doc="corner frequency of the rotor speed filter",
        source="HAWC2 dll constant 8: 2nd-order low-pass on the rotor speed")
    speed_filter_damping: float = param(0.7, unit="-", lo=0.0, lo_open=True,
                                        doc="damping ratio of the rotor speed filter",
                                        source="HAWC2 dll constant 9")
    pitch_natural_frequency_rad_s: float = param(
        0.10, unit="rad/s", lo=0.0, lo_open=True, doc="natural frequency of the pitch loop",
        source="derivation: pitch loop detuned below the platform pitch frequency (0.25 rad/s) of "
        "a floating turbine (Larsen & Hanson 2007; Jonkman 2008); the onshore DTU 10MW loop uses "
        "0.06 Hz = 0.38 rad/s. 0.15 rad/s left the floating closed loop's "
        "platform-pitch/controller mode at -42 % damping at 11.5 m/s and -9 % at 12 m/s (a limit "
        "cycle of 0.5-6 deg pitch at 11.6 m/s); 0.10 with constant torque damps it at every wind "
        "speed (tests/test_controller_rated.py)")
    pitch_damping_ratio: float = param(
        0.7, unit="-", lo=0.0, lo_open=True, doc="damping ratio of the pitch loop",
        source="Hansen et al. (2005) and the DTU 10MW design choice")
    pitch_schedule_deg: tuple[float, ...] = param(
        (), unit="deg", lo=-10.0, hi=90.0,
        doc="explicit pitch-PI gain schedule: the pitch angles (strictly increasing); empty = "
        "gains by pole placement from pitch_natural_frequency_rad_s and pitch_damping_ratio",
        bound="empty, or >= 2 strictly increasing, as many as pitch_kp_s and pitch_ki",
        source="empty: fowtfd designs its gains (fowtfd.models.rotor.operating); written by "
        "fowtfd tune (fowtfd.control, docs/tune.md) as ROSCO's PC_GS_angles")
    pitch_kp_s: tuple[float, ...] = param(
        (), unit="s", lo=-1e3, hi=1e3,
        doc="explicit schedule: proportional gains on the low-speed-shaft speed error "
        "(Omega - Omega_r), rad per rad/s",
        source="fowtfd tune: -PC_GS_KP x GBRatio (ROSCO's error is reference minus speed, on the "
        "generator speed); empty: designed")
    pitch_ki: tuple[float, ...] = param(
        (), unit="-", lo=-1e3, hi=1e3, doc="explicit schedule: integral gains, rad per rad",
        source="fowtfd tune: -PC_GS_KI x GBRatio; empty: designed")
    min_pitch_table_wind_m_s: tuple[float, ...] = param(
        (0.0, 4.0, 5.0, 6.0, 7.0, 8.0, 50.0), unit="m/s",
        doc="minimum pitch schedule: the (filtered) wind speeds; empty = min_pitch_deg everywhere",
        bound="empty, or >= 2 strictly increasing, as many as min_pitch_table_deg",
        source="Minimum pitch over (filtered) wind speed: the DTU controller's table, DTU 10MW RWT "
        "v1 control/wpdata.100 (HAWCStab2's power-optimal pitch at the 6 rpm minimum speed; dll "
        "constant 5 = 100 selects it); empty = min_pitch_deg everywhere")
    min_pitch_table_deg: tuple[float, ...] = param(
        (2.680706, 2.680706, 1.896366, 0.862669, 0.000078, 0.000048, 0.000048), unit="deg",
        lo="min_pitch_deg", hi="max_pitch_deg",
        doc="minimum pitch schedule: the minimum pitch at each wind speed",
        source="DTU 10MW RWT v1 control/wpdata.100, the same table as min_pitch_table_wind_m_s")
    min_pitch_max_cp_near_rated: bool = param(
        True, unit="", doc="raise the pitch floor to the pitch of maximum Cp where the rotor runs "
        "torque-limited or at rated speed",
        source="derivation (fowtfd.models.rotor.operating): where the rotor runs torque-limited "
        "or at rated speed the floor is raised to the pitch of maximum Cp at the steady tip-speed "
        "ratio (0.6 deg just above rated): with a 0 deg floor this rigid rotor's steady pitch "
        "jumps 0 -> 1.35 deg at rated, where dQ/dpitch > 0 reverses the speed loop's sign")
    min_pitch_wind_filter_s: float = param(
        12.5, unit="s", lo=0.1, hi=600.0, doc="time constant of the schedule's wind speed filter",
        source=f"{_HTC} dll constant 36: the schedule's wind speed filtered by a first-order "
        "filter of 2 rotor periods (2 x 6.25 s at 9.6 rpm)")
    floating_feedback_gain_s: tuple[float, ...] = param(
        (), unit="s", lo=-100.0, hi=100.0,
        doc="floating feedback (ROSCO's Fl_Mode = 2): pitch += gain(U_f) x filtered platform "
        "pitch rate; empty = off, and no filter states",
        source=f"{_HTC} and the paper: the baseline controller has no floating feedback (ROSCO's "
        "Fl_Mode = 0): off, no filter states")
    floating_feedback_signal: str = param(
        "rotational", unit="", choices=("rotational", "translational"),
        doc="what the floating feedback measures: the nacelle's fore-aft rotational velocity "
        "[rad/s] (ROSCO's Fl_Mode = 2) or its fore-aft translational velocity [m/s] (Fl_Mode = 1: "
        "the tower top's, along the nacelle's x axis); the gain's unit is then s or rad s/m",
        source="ROSCO Controllers.f90 FloatingFeedback (Fl_Mode 1: FA_AccF integrated, 2: "
        "NacIMU_FA_AccF integrated; both through F_FlCornerFreq, F_FlHighPassFreq and the "
        "tower-top notches, Filters.f90); rotational: the feedback as before; an imported deck: "
        "DISCON.IN Fl_Mode")
    floating_feedback_wind_m_s: tuple[float, ...] = param(
        (), unit="m/s", doc="the floating feedback gain's schedule over the filtered wind",
        bound="as many strictly increasing as floating_feedback_gain_s, for two or more gains",
        source="no floating feedback (floating_feedback_gain_s): no schedule")
    floating_feedback_lowpass_rad_s: float = param(
        0.213, unit="rad/s", lo=0.0, hi=100.0, lo_open=True,
        doc="floating feedback's low-pass corner frequency",
        source=f"{_IEA} F_FlCornerFreq (0.213 rad/s, damping 1.0); {_FF}")
    floating_feedback_lowpass_damping: float = param(
        1.0, unit="-", lo=0.0, hi=10.0, lo_open=True, doc="floating feedback's low-pass damping",
        source=f"{_IEA} F_FlCornerFreq (0.213 rad/s, damping 1.0); {_FF}")
    floating_feedback_highpass_rad_s: float = param(
        0.01042, unit="rad/s", lo=0.0, hi=100.0,
        doc="floating feedback's high-pass corner frequency",
        source=f"{_IEA} F_FlHighPassFreq (0.01042 rad/s); {_FF}")
    floating_feedback_notch_rad_s: tuple[float, ...] = param(
        (), unit="rad/s", lo=0.0, hi=1000.0, lo_open=True,
        doc="tower-top notch filters on the floating feedback's signal: frequencies; empty: none",
        source="ROSCO's tower-top notch filters on the floating feedback's signal "
        "(F_TwrTopNotch_Ind of F_NotchFreqs); empty: none (the paper's controller)")
    floating_feedback_notch_beta_num: tuple[float, ...] = param(
        (), unit="-", lo=0.0, hi=10.0, doc="the notches' numerator dampings",
        bound="as many as floating_feedback_notch_rad_s",
        source="ROSCO's F_NotchBetaNum of the tower-top notches; empty: none")
    floating_feedback_notch_beta_den: tuple[float, ...] = param(
        (), unit="-", lo=0.0, hi=10.0, lo_open=True, doc="the notches' denominator dampings",
        bound="as many as floating_feedback_notch_rad_s",
        source="ROSCO's F_NotchBetaDen of the tower-top notches; empty: none")
    setpoint_smoothing: bool = param(
        False, unit="", doc="ROSCO's set-point smoother (SS_Mode = 1); off: no state",
        source=f"{_HTC} and the paper: no set-point smoother (ROSCO's SS_Mode = 0): torque and "
        "pitch loops share rated speed, no state")
    setpoint_smoother_torque_gain: float = param(
        1.0, unit="-", lo=0.0, hi=100.0, doc="set-point smoother's torque gain",
        source=f"{_IEA} SS_VSGain; used only with setpoint_smoothing")
    setpoint_smoother_pitch_gain: float = param(
        0.001, unit="-", lo=0.0, hi=100.0, doc="set-point smoother's pitch gain",
        source=f"{_IEA} SS_PCGain; used only with setpoint_smoothing")
    setpoint_smoother_corner_rad_s: float = param(
        0.6283, unit="rad/s", lo=0.0, hi=100.0, lo_open=True,
        doc="set-point smoother's corner frequency",
        source=f"{_IEA} F_SSCornerFreq; used only with setpoint_smoothing")

    pitch_actuator: str = param(
        "none", unit="", choices=("none", "first_order", "second_order"),
        doc="the pitch actuator between the command and the blade (ROSCO's PA_Mode 0, 1, 2)",
        heading="ROSCO's pitch actuator model (PA_Mode): a low-pass filter of the pitch command; "
        "none: the blades follow the command, as the paper's controller.",
        source=f"{_HTC} and the paper: none (the command is the pitch); an imported deck: "
        "DISCON.IN PA_Mode")
    pitch_actuator_corner_rad_s: float = param(
        1.5708, unit="rad/s", lo=0.0, hi=1000.0, lo_open=True,
        doc="the pitch actuator's corner (natural) frequency",
        source=f"{_IEA} PA_CornerFreq; used only with pitch_actuator")
    pitch_actuator_damping: float = param(
        0.707, unit="-", lo=0.0, hi=10.0, lo_open=True,
        doc="the second-order pitch actuator's damping ratio",
        source=f"{_IEA} PA_Damping; used only with pitch_actuator = \"second_order\"")

    def _check_shapes(self):
        u, th = self.min_pitch_table_wind_m_s, self.min_pitch_table_deg
        if len(u) != len(th) or len(u) == 1 or any(b <= a for a, b in zip(u, u[1:])):
            raise InputError("controller.min_pitch_table_wind_m_s", u, "empty, or >= 2 strictly "
                             "increasing wind speeds, as many as min_pitch_table_deg")
        ps = self.pitch_schedule_deg
        if (len({len(ps), len(self.pitch_kp_s), len(self.pitch_ki)}) != 1 or len(ps) == 1
                or any(b <= a for a, b in zip(ps, ps[1:]))):
            raise InputError("controller.pitch_schedule_deg", ps, "empty, or >= 2 strictly "
                             "increasing pitch angles, as many as pitch_kp_s and pitch_ki")
        kf, uf = self.floating_feedback_gain_s, self.floating_feedback_wind_m_s
        if len(kf) > 1 and (len(uf) != len(kf) or any(b <= a for a, b in zip(uf, uf[1:]))):
            raise InputError("controller.floating_feedback_wind_m_s", uf, "as many strictly "
                             "increasing wind speeds as floating_feedback_gain_s (for two or more "
                             "gains)")
        notch = ("floating_feedback_notch_rad_s", "floating_feedback_notch_beta_num",
                 "floating_feedback_notch_beta_den")
        if len({len(getattr(self, name)) for name in notch}) != 1:
            raise InputError("controller.floating_feedback_notch_beta_num",
                             self.floating_feedback_notch_beta_num, "as many numerator and "
                             "denominator dampings as floating_feedback_notch_rad_s frequencies")
