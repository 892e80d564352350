"""ServoDyn + ROSCO's ``DISCON.IN`` (and the ROSCO tuning ``.yaml`` beside it) as fowtfd's baseline
controller, for :func:`fowtfd.importers.openfast.import_openfast`: the torque law, the
gain-scheduled pitch PI, the minimum-pitch schedule, the floating feedback (``Fl_Mode = 1`` or ``2``, with
its tower-top notches), the set-point smoother (``SS_Mode = 1``);
what fowtfd's controller has no counterpart for is warned with its file and key.  ``t`` is the
importer's annotated TOML writer (``t.set(section, key, value, source)``)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..errors import InputError
from .deck import DeckFile, read_discon, read_fast

__all__ = ["controller"]


def _yaml_tuning(discon: Path, warnings: list) -> dict:
    """ROSCO's tuning file beside the DISCON.IN (``*_ROSCO.yaml``), if any."""
    cands = sorted(discon.parent.glob("*ROSCO*.yaml")) + sorted(discon.parent.glob("*tuning*.yaml"))
    if not cands:
        warnings.append(f"{discon.name}: no ROSCO tuning .yaml beside it; the pitch loop's "
                        "natural frequency and damping keep fowtfd's defaults")
        return {}
    import yaml  # lazy: optional dependency (pyyaml, extra "openfast")
    try:
        data = yaml.safe_load(cands[0].read_text()) or {}
    except yaml.YAMLError as exc:
        raise InputError(cands[0].name, "YAML", f"a readable ROSCO tuning file ({exc})") from None
    return {"file": cands[0].name, **data}


def controller(main: DeckFile, gb: float, pitch_grid: np.ndarray, t, files: dict,
                warnings: list):
    """ServoDyn + ROSCO's ``DISCON.IN`` (and its tuning ``.yaml``) as fowtfd's baseline
    controller: ``(dc, VS_TSRopt or None)`` (the TSR law's gain needs the rotor table)."""
    sd = read_fast(main.file("ServoFile"), "ServoDyn")
    files["ServoDyn"] = str(sd.path)
    if int(sd.number("PCMode")) != 5 or int(sd.number("VSContrl")) != 5:
        raise InputError(sd.where("PCMode"), (sd["PCMode"], sd["VSContrl"]), "5 and 5 (a "
                         "Bladed-style DLL, ROSCO)", "only a ROSCO DISCON.IN is read")
    dc = read_discon(sd.file("DLL_InFile"))
    files["DISCON"] = str(dc.path)
    dcn = dc.path.name
    tune = _yaml_tuning(dc.path, warnings)
    cp = tune.get("controller_params", {}) if tune else {}
    tp = tune.get("turbine_params", {}) if tune else {}
    c = "controller"
    eff = dc.number("VS_GenEff") / 100.0
    t.set(c, "rated_power_W", dc.number("VS_RtPwr"), f"{dcn} VS_RtPwr (electrical: VS_RtTq = "
          "VS_RtPwr / (VS_GenEff VS_RefSpd))")
    t.set(c, "generator_efficiency", eff, f"{dcn} VS_GenEff / 100")
    t.set(c, "min_rotor_speed_rpm", dc.number("VS_MinOMSpd") / gb * 30 / math.pi,
          f"{dcn} VS_MinOMSpd / GBRatio")
    t.set(c, "rated_rotor_speed_rpm", dc.number("PC_RefSpd") / gb * 30 / math.pi,
          f"{dcn} PC_RefSpd / GBRatio")
    vmin, vmax = float(tp.get("v_min", 3.0)), float(tp.get("v_max", 25.0))
    src = tune.get("file", "assumption")
    t.set(c, "cut_in_wind_m_s", vmin, f"{src} turbine_params.v_min")
    t.set(c, "cut_out_wind_m_s", vmax, f"{src} turbine_params.v_max")
    pmin = math.degrees(dc.number("PC_MinPit"))
    t.set(c, "min_pitch_deg", pmin, f"{dcn} PC_MinPit")
    pmax = math.degrees(dc.number("PC_MaxPit"))
    table_top = math.degrees(float(pitch_grid[-1])) - 2.0
    if pmax > table_top:
        warnings.append(f"{dc.where('PC_MaxPit')} = {pmax:.1f} deg: limited to {table_top:.1f} "
                        "deg, 2 deg inside the rotor table")
    t.set(c, "max_pitch_deg", min(pmax, table_top), f"{dcn} PC_MaxPit, limited to the rotor "
          "table's pitch range less 2 deg")
    t.set(c, "above_rated", "constant_power" if int(dc.number("VS_ConstPower")) else
          "constant_torque", f"{dcn} VS_ConstPower")
    vs_mode = int(dc.number("VS_ControlMode"))
    if vs_mode not in (1, 2, 3):
        raise InputError(dc.where("VS_ControlMode"), vs_mode, "1, 2 or 3 (k omega^2 or TSR "
                         "tracking below rated)")
    tsr_opt = dc.number("VS_TSRopt", lo=0.1) if vs_mode == 2 else None
    if vs_mode != 2:
        t.set(c, "optimal_torque_gain_Nm_s2", dc.number("VS_Rgn2K") * gb**3,
              f"{dcn} VS_Rgn2K x GBRatio^3 (low-speed shaft)")
    t.set(c, "torque_pi_kp_Nm_s", abs(dc.number("VS_KP")) * gb**2, f"{dcn} |VS_KP| x GBRatio^2 "
          "(ROSCO's gains are negative on the speed error)")
    t.set(c, "torque_pi_ki_Nm", abs(dc.number("VS_KI")) * gb**2, f"{dcn} |VS_KI| x GBRatio^2")
    if vs_mode == 2:
        t.set(c, "torque_ramp_slope_Nm_s", 100 * abs(dc.number("VS_KP")) * gb**2,
              "derivation: VS_ControlMode = 2 tracks the optimal tip-speed ratio up to rated "
              "speed (no region 2.5): 100 x |VS_KP| keeps fowtfd's ramp to rated torque within "
              "1 % of rated speed")
    if int(dc.number("F_LPFType")) != 2:
        warnings.append(f"{dc.where('F_LPFType')}: a first-order speed filter is taken as "
                        "fowtfd's second-order one at the same corner frequency")
    t.set(c, "speed_filter_frequency_Hz", dc.number("F_LPFCornerFreq") / (2 * math.pi),
          f"{dcn} F_LPFCornerFreq / 2 pi")
    t.set(c, "speed_filter_damping", dc.number("F_LPFDamping", 0.7), f"{dcn} F_LPFDamping")
    if "omega_pc" in cp:
        om = cp["omega_pc"]
        om = float(om[0] if isinstance(om, list) else om)
        ze = cp.get("zeta_pc", 0.7)
        ze = float(ze[0] if isinstance(ze, list) else ze)
        t.set(c, "pitch_natural_frequency_rad_s", om, f"{src} controller_params.omega_pc "
              "(ROSCO's tuning; fowtfd designs its scheduled gains from it, DISCON.IN's "
              "PC_GS_KP/KI are not used)")
        t.set(c, "pitch_damping_ratio", ze, f"{src} controller_params.zeta_pc")
    _min_pitch_schedule(dc, pmin, t)
    _floating_feedback(dc, t, warnings)
    _setpoint_smoother(dc, t)
    _pitch_actuator(dc, t)
    for key, ok, what in (("IPC_ControlMode", 0, "individual pitch control"),
                          ("Y_ControlMode", 0, "yaw control"),
                          ("Flp_Mode", 0, "flap control")):
        v = int(dc.number(key, 0))
        if v != ok:
            warnings.append(f"{dc.where(key)} = {v}: ROSCO's {what} has no counterpart in "
                            "fowtfd's baseline controller and is left out")
    if int(dc.number("WE_Mode", 0)) != 0:
        warnings.append(f"{dc.where('WE_Mode')} = {int(dc.number('WE_Mode'))}: the minimum-pitch "
                        "schedule reads the filtered rotor-effective wind, not ROSCO's estimate")
    return dc, tsr_opt


def _floating_feedback(dc: DeckFile, t, warnings: list) -> None:
    """ROSCO's floating feedback into fowtfd's (:mod:`fowtfd.models.rotor.controller`):
    ``Fl_Mode = 2`` the nacelle's rotational velocity, ``1`` its translational velocity
    (``floating_feedback_signal``); ROSCO accepts no other (``ReadSetParameters.f90``)."""
    c, dcn = "controller", dc.path.name
    mode = int(dc.number("Fl_Mode", 0))
    if mode not in (0, 1, 2):
        raise InputError(dc.where("Fl_Mode"), mode, "0, 1 or 2 (ROSCO's floating feedback modes)")
    if mode == 0:
        t.set(c, "floating_feedback_gain_s", [], f"{dcn} Fl_Mode = 0 (no floating feedback)")
        return
    signal = "translational" if mode == 1 else "rotational"
    t.set(c, "floating_feedback_signal", signal, f"{dcn} Fl_Mode = {mode} (the nacelle's "
          f"{signal} fore-aft velocity)")
    n = int(dc.number("Fl_n", 1)) or 1
    kp = np.atleast_1d(np.asarray(dc["Fl_Kp"], float))
    if len(kp) != n:
        raise InputError(dc.where("Fl_n"), n, f"the length of Fl_Kp ({len(kp)})")
    t.set(c, "floating_feedback_gain_s", (-kp).tolist(), f"{dcn} -Fl_Kp (ROSCO adds -Fl_Kp x "
          f"the filtered nacelle {signal} velocity to the pitch command)")
    if n > 1:
        u = np.atleast_1d(np.asarray(dc["Fl_U"], float))
        if len(u) != n:
            raise InputError(dc.where("Fl_U"), len(u), f"Fl_n = {n} wind speeds")
        t.set(c, "floating_feedback_wind_m_s", u.tolist(), f"{dcn} Fl_U (ROSCO schedules on its "
              "wind estimate; fowtfd on the filtered rotor-effective wind)")
    corner = np.atleast_1d(np.asarray(dc["F_FlCornerFreq"], float))
    if len(corner) != 2:
        raise InputError(dc.where("F_FlCornerFreq"), corner.tolist(), "a frequency and a damping")
    t.set(c, "floating_feedback_lowpass_rad_s", float(corner[0]), f"{dcn} F_FlCornerFreq(1)")
    t.set(c, "floating_feedback_lowpass_damping", float(corner[1]), f"{dcn} F_FlCornerFreq(2)")
    t.set(c, "floating_feedback_highpass_rad_s", dc.number("F_FlHighPassFreq", lo=0.0),
          f"{dcn} F_FlHighPassFreq")
    _tower_top_notches(dc, t)


def _tower_top_notches(dc: DeckFile, t) -> None:
    """ROSCO's notch filters on the floating feedback's signal (``F_TwrTopNotch_Ind`` into
    ``F_NotchFreqs``, ``F_NotchBetaNum``, ``F_NotchBetaDen``)."""
    c, dcn = "controller", dc.path.name
    n_all, n = int(dc.number("F_NumNotchFilts", 0)), int(dc.number("F_TwrTopNotch_N", 0))
    if n_all <= 0 or n <= 0:
        return
    ind = np.atleast_1d(np.asarray(dc["F_TwrTopNotch_Ind"], int))
    if len(ind) != n or ind.min() < 1 or ind.max() > n_all:
        raise InputError(dc.where("F_TwrTopNotch_Ind"), ind.tolist(), f"F_TwrTopNotch_N = {n} "
                         f"indices in 1..F_NumNotchFilts = {n_all}")
    cols = {}
    for key in ("F_NotchFreqs", "F_NotchBetaNum", "F_NotchBetaDen"):
        v = np.atleast_1d(np.asarray(dc[key], float))
        if len(v) != n_all:
            raise InputError(dc.where(key), v.tolist(), f"F_NumNotchFilts = {n_all} values")
        cols[key] = v[ind - 1].tolist()
    why = ("(on the low- and high-passed nacelle pitch acceleration, before ROSCO integrates it; "
           "linear, so on fowtfd's filtered pitch rate)")
    t.set(c, "floating_feedback_notch_rad_s", cols["F_NotchFreqs"],
          f"{dcn} F_NotchFreqs(F_TwrTopNotch_Ind) {why}")
    t.set(c, "floating_feedback_notch_beta_num", cols["F_NotchBetaNum"],
          f"{dcn} F_NotchBetaNum(F_TwrTopNotch_Ind)")
    t.set(c, "floating_feedback_notch_beta_den", cols["F_NotchBetaDen"],
          f"{dcn} F_NotchBetaDen(F_TwrTopNotch_Ind)")


def _setpoint_smoother(dc: DeckFile, t) -> None:
    """ROSCO's set-point smoother: ``SS_Mode``, ``SS_VSGain``, ``SS_PCGain``, ``F_SSCornerFreq``."""
    c, dcn = "controller", dc.path.name
    mode = int(dc.number("SS_Mode", 0))
    if mode not in (0, 1):
        raise InputError(dc.where("SS_Mode"), mode, "0 or 1 (ROSCO's set-point smoother off, on)")
    t.set(c, "setpoint_smoothing", mode == 1, f"{dcn} SS_Mode = {mode}")
    if mode == 0:
        return
    t.set(c, "setpoint_smoother_torque_gain", dc.number("SS_VSGain", lo=0.0), f"{dcn} SS_VSGain")
    t.set(c, "setpoint_smoother_pitch_gain", dc.number("SS_PCGain", lo=0.0), f"{dcn} SS_PCGain")
    t.set(c, "setpoint_smoother_corner_rad_s", dc.number("F_SSCornerFreq", lo=1e-9),
          f"{dcn} F_SSCornerFreq (first-order low-pass of the speed-reference shift)")


def _pitch_actuator(dc: DeckFile, t) -> None:
    """ROSCO's pitch actuator: ``PA_Mode`` (0 none, 1 first-, 2 second-order low-pass of the
    command), ``PA_CornerFreq``, ``PA_Damping`` (Controllers.f90: PitComAct)."""
    c, dcn = "controller", dc.path.name
    mode = int(dc.number("PA_Mode", 0))
    kinds = {0: "none", 1: "first_order", 2: "second_order"}
    if mode not in kinds:
        raise InputError(dc.where("PA_Mode"), mode, "0, 1 or 2 (ROSCO's pitch actuator off, "
                         "first-order, second-order)")
    t.set(c, "pitch_actuator", kinds[mode], f"{dcn} PA_Mode = {mode}")
    for key, name in (("PA_CornerFreq", "pitch_actuator_corner_rad_s"),
                      ("PA_Damping", "pitch_actuator_damping")):
        if mode > 0 or key in dc:      # kept with the mode off too: the deck's numbers
            t.set(c, name, dc.number(key, lo=1e-9), f"{dcn} {key}"
                  + ("" if mode > 0 else " (unused: PA_Mode = 0)"))


def _min_pitch_schedule(dc: DeckFile, pmin: float, t) -> None:
    """ROSCO's minimum-pitch table (peak shaving, ``PS_Mode``) and its wind filter."""
    c, dcn = "controller", dc.path.name
    if int(dc.number("PS_Mode", 0)) > 0:
        ws = np.atleast_1d(np.asarray(dc["PS_WindSpeeds"], float))
        th = np.degrees(np.atleast_1d(np.asarray(dc["PS_BldPitchMin"], float)))
        n_ps = int(dc.number("PS_BldPitchMin_N"))
        if len(ws) != n_ps or len(th) != n_ps:
            raise InputError(dc.where("PS_BldPitchMin_N"), n_ps, f"the lengths of PS_WindSpeeds "
                             f"and PS_BldPitchMin ({len(ws)}, {len(th)})")
        t.set(c, "min_pitch_table_wind_m_s", ws.tolist(), f"{dcn} PS_WindSpeeds")
        t.set(c, "min_pitch_table_deg", np.clip(th, pmin, None).tolist(),
              f"{dcn} PS_BldPitchMin (peak shaving and Cp-maximising minimum pitch)")
        t.set(c, "min_pitch_max_cp_near_rated", False, f"{dcn} PS_Mode = "
              f"{int(dc.number('PS_Mode'))}: ROSCO's own minimum-pitch table is used")
    else:
        t.set(c, "min_pitch_table_wind_m_s", [], f"{dcn} PS_Mode = 0")
        t.set(c, "min_pitch_table_deg", [], f"{dcn} PS_Mode = 0")
    t.set(c, "min_pitch_wind_filter_s", 1.0 / dc.number("F_WECornerFreq", 0.2),
          f"{dcn} 1 / F_WECornerFreq (ROSCO's wind-speed-estimate low-pass)")
