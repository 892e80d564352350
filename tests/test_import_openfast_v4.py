"""``fowtfd import openfast`` on the OpenFAST 4.x deck of the VolturnUS-S (tests/data/iea15mw_v4:
ROSCO's test case, the deck OpenFAST 4.1.2 runs here; README there), against its own numbers and
against the import of the OpenFAST 3.5 deck (tests/data/iea15mw).

What fowtfd did not write: the deck files, read here by this test's own line reader (``_deck``:
the value left of its key, ``!`` in ROSCO's DISCON.IN), and ``weio`` for the 3.5/4.x key diffs.
The BEM table is computed on the coarse grid of tests/test_import_openfast.py.
"""

from __future__ import annotations

import json
import math
import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest

from fowtfd.config import load_config
from fowtfd.errors import InputError

DATA = Path(__file__).parent / "data"
V4 = DATA / "iea15mw_v4"
SEMI4 = V4 / "IEA-15-240-RWT-UMaineSemi"
FST4 = SEMI4 / "IEA-15-240-RWT-UMaineSemi.fst"
SEMI3 = DATA / "iea15mw" / "OpenFAST" / "IEA-15-240-RWT-UMaineSemi"
FST3 = SEMI3 / "IEA-15-240-RWT-UMaineSemi.fst"
TSR = np.arange(2.0, 16.0 + 1e-9, 1.0)
PITCH = np.radians(np.arange(-4.0, 32.0 + 1e-9, 2.0))
R = "IEA-15-240-RWT-UMaineSemi"


def _import(fst, out, **kw):
    from fowtfd.importers.openfast import import_openfast
    return import_openfast(fst, out, tsr=TSR, pitch_rad=PITCH, **kw)


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    """The two decks imported once: ``{"3.5": (folder, summary), "4.x": (folder, summary)}``."""
    root = tmp_path_factory.mktemp("v3v4")
    return {v: (root / v, _import(f, root / v)) for v, f in (("3.5", FST3), ("4.x", FST4))}


def _toml(folder) -> dict:
    """The imported TOML flattened to ``{"section.key": value}``."""
    data = tomllib.loads((Path(folder) / "fowtfd.toml").read_text())
    return {f"{s}.{k}": v for s, rows in data.items() for k, v in rows.items()}


def _number(tok: str):
    try:
        return float(tok.replace("D", "E").replace("d", "e"))
    except ValueError:
        return tok.strip('"')


def _deck(name: str, key: str, folder: Path = SEMI4):
    """The value of ``key`` in deck file ``name``: the token left of the key (OpenFAST), or every
    number left of ``! key`` (ROSCO's DISCON.IN; a list when there are several)."""
    path = folder / name
    for raw in path.read_text().splitlines():
        if name.endswith("DISCON.IN"):
            vals, bang, rest = raw.partition("!")
            if bang and rest.split()[:1] == [key]:
                v = [_number(t) for t in vals.split()]
                return v[0] if len(v) == 1 else v
        else:
            tok = raw.split()
            if len(tok) >= 2 and tok[1] == key:
                return _number(tok[0])
    raise KeyError(f"{name} has no {key}")


def _table(name: str, header: tuple, n: int, folder: Path = SEMI4):
    """``(names, rows)``: the header row that starts with ``header`` and the ``n`` rows after its
    units row."""
    lines = (folder / name).read_text().splitlines()
    for k, raw in enumerate(lines):
        if tuple(raw.split()[:len(header)]) == header:
            return raw.split(), [r.split() for r in lines[k + 2:k + 2 + n]]
    raise KeyError(f"{name} has no table {header}")


def _matrix(name: str, label: str, folder: Path = SEMI4) -> list[list[float]]:
    """HydroDyn's 6-row block whose first row carries ``label``: each row's leading numbers."""
    lines = (folder / name).read_text().splitlines()
    k = next(i for i, raw in enumerate(lines) if label in raw.split()[1:])
    out = []
    for raw in lines[k:k + 6]:
        row = []
        for t in raw.split():
            v = _number(t)
            if isinstance(v, str):
                break
            row.append(v)
        out.append(row)
    return out


# --- the 4.x import against the deck's own numbers ---------------------------------------------

ED, HD, MD, DC = f"{R}_ElastoDyn.dat", f"{R}_HydroDyn.dat", f"{R}_MoorDyn.dat", f"{R}_DISCON.IN"
YAML = f"{R}_ROSCO.yaml"


def _expected(out: Path) -> dict:
    """Every value of the 4.x import, computed here from the deck's keys (and the derivations the
    TOML's comments name; the torque law's gain from the imported rotor table in ``out``)."""
    from fowtfd.models.rotor.tables import load_tables
    ed = lambda k: _deck(ED, k)
    dc = lambda k: _deck(DC, k)
    twr = lambda k: _deck(f"{R}_ElastoDyn_tower.dat", k)
    bld = lambda k: _deck("../IEA-15-240-RWT/IEA-15-240-RWT_ElastoDyn_blade.dat", k)
    assert all(str(ed(k)).lower() == "true" for k in ("TwFADOF1", "TwFADOF2", "TwSSDOF1",
                                                      "TwSSDOF2"))
    gb = ed("GBRatio")
    rpm = 30 / math.pi / gb
    names, rows = _table(MD, ("Name", "Diam"), 1)
    md_type = dict(zip(names, rows[0]))
    pts = {int(r[0]): [float(x) for x in r[2:5]] for r in _table(MD, ("ID", "Type"), 6)[1]}
    line = _table(MD, ("ID", "LineType"), 1)[1][0]                       # line 1
    yaml = _yaml()
    ps_wind, ps_pitch = dc("PS_WindSpeeds"), dc("PS_BldPitchMin")
    mat = lambda lab: _matrix(HD, lab)
    # VS_ControlMode = 2: k = rho/2 pi R^5 Cp(VS_TSRopt, PC_FinePit) / VS_TSRopt^3, both on nodes
    # of the coarse grid (TSR 9, pitch 0)
    tab, tsr_opt = load_tables(out / "rotor_tables.h5"), dc("VS_TSRopt")
    assert dc("VS_ControlMode") == 2 and dc("PC_FinePit") == 0.0
    cp_opt = tab.cp[int(np.flatnonzero(tab.tsr == tsr_opt)[0]),
                    int(np.flatnonzero(np.isclose(tab.pitch_rad, 0.0, atol=1e-15))[0])]
    rho = _deck(f"{R}.fst", "AirDens")
    assert _deck(f"{R}_AeroDyn15.dat", "TwrAero") == "True"
    twr_ad = _table(f"{R}_AeroDyn15.dat", ("TwrElev", "TwrDiam", "TwrCd"),
                 int(_deck(f"{R}_AeroDyn15.dat", "NumTwrNds")))[1]
    return {
        "environment.water_density_kg_m3": _deck(f"{R}.fst", "WtrDens"),
        "environment.gravity_m_s2": _deck(f"{R}.fst", "Gravity"),
        "environment.water_depth_m": _deck(f"{R}.fst", "WtrDpth"),
        "rotor.n_blades": ed("NumBl"),
        "rotor.hub_radius_m": ed("HubRad"),
        "rotor.cone_deg": -ed("PreCone(1)"),
        "rotor.tilt_deg": -ed("ShftTilt"),
        "rotor.shear_tilt_moment": True,       # AeroDyn sees the shear: the table's cmy_shear
        "rotor.hub_height_m": ed("TowerHt") + ed("Twr2Shft")
        + ed("OverHang") * math.sin(math.radians(ed("ShftTilt"))),
        "rotor.hub_overhang_m": -ed("OverHang"),
        "rotor.tables_file": "rotor_tables.h5",
        "rotor.air_density_kg_m3": _deck(f"{R}.fst", "AirDens"),    # AeroDyn's is "default"
        "drivetrain.gearbox_ratio": gb,
        "drivetrain.generator_inertia_hss_kg_m2": ed("GenIner"),
        "drivetrain.hub_inertia_kg_m2": ed("HubIner"),
        "drivetrain.blade_mass_file": "blade_mass.csv",
        "platform.mass_model": "rigid",
        "platform.rotor_cog_with_cone": True,      # ElastoDyn's straight blades on PreCone
        "platform.platform_mass_kg": ed("PtfmMass"),
        "platform.platform_cog_m": [ed("PtfmCMxt"), ed("PtfmCMyt"), ed("PtfmCMzt")],
        "platform.platform_inertia_kg_m2": [ed("PtfmRIner"), ed("PtfmPIner"), ed("PtfmYIner")],
        "platform.yaw_bearing_mass_kg": ed("YawBrMass"),
        "platform.nacelle_mass_kg": ed("NacMass"),
        "platform.nacelle_cog_downwind_m": ed("NacCMxn"),
        "platform.nacelle_cog_above_tower_top_m": ed("NacCMzn"),
        "platform.nacelle_inertia_kg_m2": [0.0, 0.0, ed("NacYIner") - ed("NacMass")
                                           * (ed("NacCMxn")**2 + ed("NacCMyn")**2)],
        "platform.hub_mass_kg": ed("HubMass"),
        "platform.tower_top_height_m": ed("TowerHt"),
        "platform.tower_base_height_m": ed("TowerBsHt"),
        "platform.tower_mass_file": "tower_mass.csv",
        "platform.displacement_m3": _deck(HD, "PtfmVol0"),
        "platform.hydro_database_file": "hydro.h5",
        "platform.additional_preload": [r[0] for r in mat("AddF0")],
        "platform.additional_stiffness": mat("AddCLin"),
        "platform.additional_linear_damping": mat("AddBLin"),
        "platform.additional_quadratic_damping": mat("AddBQuad"),
        "plant.second_order": "newman" if _deck(HD, "DiffQTF") == 12 else None,
        "plant.mean_drift_file": "mean_drift.csv",
        "plant.drag_coefficient": 0.0,                     # NMembers = 0: AddBQuad is the drag
        "plant.radiation_memory_s": _deck(HD, "RdtnTMax"),
        "linearize.drag_linearization": "stochastic",      # AddBQuad is nonzero
        "mooring.line_angles_deg": [math.degrees(math.atan2(pts[k][1], pts[k][0])) % 360
                                    for k in (2, 4, 6)],   # the Fixed points of lines 1-3
        # ElastoDyn's tower DOFs (TwFADOF1/2, TwSSDOF1/2 True) and its tower file
        "tower.fore_aft_modes": 2, "tower.side_side_modes": 2,
        "tower.stiffness_file": "tower_stiffness.csv",
        **{f"tower.{d}_mode_{k}": [twr(f"{key}{k}Sh({j})") for j in range(2, 7)]
           for d, key in (("fore_aft", "TwFAM"), ("side_side", "TwSSM")) for k in (1, 2)},
        "tower.fore_aft_damping_percent": [twr("TwrFADmp(1)"), twr("TwrFADmp(2)")],
        "tower.side_side_damping_percent": [twr("TwrSSDmp(1)"), twr("TwrSSDmp(2)")],
        "tower.fore_aft_stiffness_tuners": [twr("FAStTunr(1)"), twr("FAStTunr(2)")],
        "tower.side_side_stiffness_tuners": [twr("SSStTunr(1)"), twr("SSStTunr(2)")],
        "tower.elements": ed("TwrNodes"),
        # ElastoDyn's FlapDOF1, EdgeDOF (True) and its blade file (the collective modes), written
        # but left off without --flexible-blades (docs/blades.md)
        "blades.flap_modes": 0,
        "blades.edge_modes": 0,
        "blades.properties_file": "blade_properties.csv",
        "blades.flap_mode_1": [bld(f"BldFl1Sh({j})") for j in range(2, 7)],
        "blades.edge_mode_1": [bld(f"BldEdgSh({j})") for j in range(2, 7)],
        "blades.flap_damping_percent": bld("BldFlDmp1"),
        "blades.edge_damping_percent": bld("BldEdDmp1"),
        "blades.flap_stiffness_tuner": bld("FlStTunr1"),
        "mooring.upwind_heading_deg": 0.0,
        "mooring.anchor_radius_m": math.hypot(*pts[2][:2]),
        "mooring.anchor_depth_m": -pts[2][2],
        "mooring.fairlead_radius_m": math.hypot(*pts[1][:2]),
        "mooring.fairlead_height_m": pts[1][2],
        "mooring.unstretched_length_m": float(line[4]),
        "mooring.diameter_m": float(md_type["Diam"]),
        "mooring.mass_per_length_kg_m": float(md_type["MassDen"]),
        "mooring.axial_stiffness_N": float(md_type["EA"]),
        "mooring.seabed_friction": 0.0,                    # MoorDyn's seabed has none
        "mooring.moordyn_internal_damping": float(md_type["BA/-zeta"]),
        "mooring.moordyn_cd": float(md_type["Cd"]),
        "mooring.moordyn_ca": float(md_type["Ca"]),
        "mooring.moordyn_cd_axial": float(md_type["CdAx"]),
        "mooring.moordyn_ca_axial": float(md_type["CaAx"]),
        "mooring.moordyn_seabed_stiffness_Pa_m": _deck(MD, "kbot"),
        "mooring.moordyn_seabed_damping_Pa_s_m": _deck(MD, "cbot"),
        "controller.rated_power_W": dc("VS_RtPwr"),
        "controller.generator_efficiency": dc("VS_GenEff") / 100,
        "controller.min_rotor_speed_rpm": dc("VS_MinOMSpd") * rpm,
        "controller.rated_rotor_speed_rpm": dc("PC_RefSpd") * rpm,
        "controller.cut_in_wind_m_s": yaml["v_min"],
        "controller.cut_out_wind_m_s": yaml["v_max"],
        "controller.min_pitch_deg": math.degrees(dc("PC_MinPit")),
        "controller.max_pitch_deg": min(math.degrees(dc("PC_MaxPit")),
                                        math.degrees(PITCH[-1]) - 2.0),
        "controller.above_rated": "constant_torque" if dc("VS_ConstPower") == 0 else "?",
        "controller.torque_pi_kp_Nm_s": abs(dc("VS_KP")) * gb**2,
        "controller.torque_pi_ki_Nm": abs(dc("VS_KI")) * gb**2,
        "controller.torque_ramp_slope_Nm_s": 100 * abs(dc("VS_KP")) * gb**2,
        "controller.speed_filter_frequency_Hz": dc("F_LPFCornerFreq") / (2 * math.pi),
        "controller.speed_filter_damping": dc("F_LPFDamping"),
        "controller.pitch_natural_frequency_rad_s": yaml["omega_pc"],
        "controller.pitch_damping_ratio": yaml["zeta_pc"],
        "controller.min_pitch_table_wind_m_s": ps_wind,
        "controller.min_pitch_table_deg": [max(math.degrees(x), math.degrees(dc("PC_MinPit")))
                                           for x in ps_pitch],
        "controller.min_pitch_max_cp_near_rated": False,   # PS_Mode = 1: ROSCO's own table
        "controller.min_pitch_wind_filter_s": 1 / dc("F_WECornerFreq"),
        "controller.floating_feedback_signal": {1: "translational", 2: "rotational"}[
            dc("Fl_Mode")],
        "controller.floating_feedback_gain_s": [-dc("Fl_Kp")],
        "controller.floating_feedback_lowpass_rad_s": dc("F_FlCornerFreq")[0],
        "controller.floating_feedback_lowpass_damping": dc("F_FlCornerFreq")[1],
        "controller.floating_feedback_highpass_rad_s": dc("F_FlHighPassFreq"),
        "controller.floating_feedback_notch_rad_s": [dc("F_NotchFreqs")],
        "controller.floating_feedback_notch_beta_num": [dc("F_NotchBetaNum")],
        "controller.floating_feedback_notch_beta_den": [dc("F_NotchBetaDen")],
        "controller.setpoint_smoothing": dc("SS_Mode") == 1,
        "controller.setpoint_smoother_torque_gain": dc("SS_VSGain"),
        "controller.setpoint_smoother_pitch_gain": dc("SS_PCGain"),
        "controller.setpoint_smoother_corner_rad_s": dc("F_SSCornerFreq"),
        "controller.pitch_actuator": {0: "none", 1: "first_order", 2: "second_order"}[
            dc("PA_Mode")],
        "controller.pitch_actuator_corner_rad_s": dc("PA_CornerFreq"),
        "controller.pitch_actuator_damping": dc("PA_Damping"),
        # AeroDyn15 TwrAero = True: its tower table (11 nodes)
        "platform.tower_drag_elevation_m": [float(r[0]) for r in twr_ad],
        "platform.tower_drag_diameter_m": [float(r[1]) for r in twr_ad],
        "platform.tower_drag_coefficient": [float(r[2]) for r in twr_ad],
        "controller.optimal_torque_gain_Nm_s2": 0.5 * rho * math.pi * tab.rotor_radius_m**5
        * cp_opt / tsr_opt**3,
        "sensors.generator_torque_std_Nm": 0.005 * dc("VS_RtTq"),
    }


def _yaml() -> dict:
    import yaml
    data = yaml.safe_load((SEMI4 / YAML).read_text())
    return {"v_min": data["turbine_params"]["v_min"], "v_max": data["turbine_params"]["v_max"],
            "omega_pc": data["controller_params"]["omega_pc"],
            "zeta_pc": data["controller_params"]["zeta_pc"]}


def test_v4_deck_is_read_as_openfast_4(both):
    out, s = both["4.x"]
    assert s["openfast_format"] == "4.x" and both["3.5"][1]["openfast_format"] == "3.5"
    assert s["formats"]["HydroDyn"].startswith("OpenFAST 4.x")
    assert s["formats"]["SeaState"].startswith("OpenFAST 4.x")
    assert s["formats"]["ElastoDyn blade"].startswith("6 columns")       # PitchAxis still there
    assert Path(s["files_read"]["SeaState"]).name == f"{R}_SeaState.dat"
    assert s["mooring_failures"] == []
    lines = (out / "fowtfd.toml").read_text().splitlines()
    for k, line in enumerate(lines):
        if "=" in line and not line.startswith(("#", " ")):
            assert lines[k + 1].strip().startswith("# "), line     # the source follows
    # the wave heading's source is the SeaState file, where 4.x put it
    toml = (out / "fowtfd.toml").read_text()
    assert f"PotFile (WAMIT .1, .3 at {R}_SeaState.dat WaveDir = 0.0 deg" in toml
    assert json.loads((out / "import.json").read_text())["warnings"] == s["warnings"]
    # what the 4.x deck runs that fowtfd's model has not: each warned with its file and line
    for text in (f"{R}_AeroDyn15.dat:43 DBEMT_Mod = 2 with Wake_Mod = 1",
                 f"{R}_AeroDyn15.dat:49 UA_Mod = 3", f"{R}_HydroDyn.dat:30 DiffQTF = 12"):
        assert any(w.startswith(text) for w in s["warnings"]), text
    # ROSCO's pitch actuator and AeroDyn's tower drag are modelled now: imported, not warned
    assert not any("PA_Mode" in w or "TwrAero" in w for w in s["warnings"])


def test_v4_toml_against_the_deck(both):
    got, want = _toml(both["4.x"][0]), _expected(both["4.x"][0])
    assert sorted(got) == sorted(want)                 # every imported value is traced here
    for key, w in want.items():
        g = got[key]
        if isinstance(w, (list, float)) and not isinstance(w, bool):
            np.testing.assert_allclose(np.asarray(g, float), np.asarray(w, float), rtol=1e-12,
                                       atol=2e-9 if "line_angles" in key else 0, err_msg=key)
        else:
            assert g == w, key
    # the config loads and holds what the reference runs see (literal deck numbers)
    cfg = load_config(both["4.x"][0] / "fowtfd.toml")
    assert cfg.platform.platform_mass_kg == 1.7838e7 and cfg.platform.displacement_m3 == 20206.34889
    assert cfg.controller.setpoint_smoother_pitch_gain == 0.05       # DISCON SS_PCGain, ROSCO 2.10
    assert cfg.mooring.headings_rad() == pytest.approx(np.radians([180.0, 60.0, 300.0]))


# --- the 4.x import against the 3.5 import -----------------------------------------------------

# every value the two imports differ in, and the deck key (DISCON.IN, both ROSCO's tuning of the
# same turbine: 2.9.4 wrote the 3.5 deck's, 2.10.1 the 4.x deck's) it differs because of
IMPORT_DIFFERENCES = {
    "controller.setpoint_smoother_pitch_gain": "SS_PCGain",      # 0.001 -> 0.05
    "controller.torque_pi_kp_Nm_s": "VS_KP",                     # -35730593.18196 -> -3.57306e+07
    "controller.torque_ramp_slope_Nm_s": "VS_KP",                # 100 |VS_KP|
    "controller.torque_pi_ki_Nm": "VS_KI",                       # -4499370.31680 -> -4.49937e+06
    "controller.min_pitch_table_wind_m_s": "PS_WindSpeeds",      # 3 decimals -> 4
    "controller.min_pitch_table_deg": "PS_BldPitchMin",          # 3 decimals -> 4
    "sensors.generator_torque_std_Nm": "VS_RtTq",                # 19786767.46773 -> 1.97868e+07
    "controller.pitch_actuator": "PA_Mode",                      # 0 (3.5 deck) -> 2
    "controller.pitch_actuator_corner_rad_s": "PA_CornerFreq",   # 3.14 -> 1.5708 rad/s
}

# every deck difference that does not reach the import, and why; the keys found by diffing the
# two decks' files (weio's keys, values compared as numbers)
DECK_DIFFERENCES_LEFT_OUT = {
    (".fst", "OutFileFmt"): "output format",
    (".fst", "CompSeaSt"): "4.x layout", (".fst", "SeaStFile"): "4.x layout",
    ("ElastoDyn", "PtfmXYIner"): "4.x key, 0", ("ElastoDyn", "PtfmYZIner"): "4.x key, 0",
    ("ElastoDyn", "PtfmXZIner"): "4.x key, 0",
    **{("ElastoDyn", k): "4.x yaw friction, YawDOF = False" for k in (
        "YawFrctMod", "M_CSmax", "M_FCSmax", "M_MCSmax", "M_CD", "M_FCD", "M_MCD", "sig_v",
        "sig_v2", "OmgCut")},
    **{("AeroDyn", k): "3.5 model switches (renamed in 4.x); UA warned in both" for k in (
        "WakeMod", "AFAeroMod", "FrozenWake", "SkewMod", "SkewModFactor", "UAMod")},
    **{("AeroDyn", k): "4.x model switches: DBEMT_Mod = 2 is now active (warned), the rest "
       "equal 3.5's models or are off" for k in (
        "Wake_Mod", "NacelleDrag", "BEM_Mod", "Skew_Mod", "SkewMomCorr", "SkewRedistr_Mod",
        "SkewRedistrFactor", "SectAvg", "SectAvgWeighting", "SectAvgNPoints", "SectAvgPsiBwd",
        "SectAvgPsiFwd", "AoA34", "UA_Mod", "IntegrationMethod", "NacArea", "NacCd",
        "NacDragAC")},
    ("ServoDyn", "DLL_FileName"): "ROSCO's library path (not used)",
    ("DISCON", "LoggingLevel"): "ROSCO's debug output",
    ("DISCON", "IPC_KI"): "IPC_ControlMode = 0 in both",
    ("DISCON", "VS_Rgn2K"): "used by VS_ControlMode 1, 3, 4; both decks are 2 (TSR tracking)",
    ("DISCON", "SD_MaxPit"): "shutdown, SD_Mode = 0 in both",
    ("DISCON", "PC_GS_angles"): "rounding; fowtfd designs its gains from omega_pc, zeta_pc",
    ("DISCON", "PC_GS_KP"): "rounding; not used (fowtfd's own schedule)",
    ("DISCON", "PC_GS_KI"): "rounding; not used (fowtfd's own schedule)",
    ("DISCON", "WE_FOPoles"): "rounding; ROSCO's wind estimator, not used",
    ("DISCON", "WE_FOPoles_v"): "rounding; ROSCO's wind estimator, not used",
    ("DISCON", "VS_ArSatTq"): "rounding (19786767.46773 -> 1.97868e+07); not read",
    ("DISCON", "VS_MaxTq"): "rounding (21765444.21450 -> 2.17654e+07); not read",
    ("DISCON", "PRC_GenSpeeds"): "rounding; PRC_Mode = 0 in both",
    ("DISCON", "VS_PwrFiltF"): "3.5 key, VS_ControlMode = 3 only",
    ("DISCON", "SD_CornerFreq"): "3.5 key, shutdown off",
}
_V4_ONLY_DISCON = "ROSCO 2.10 keys of modes off in the deck (startup, shutdown, PRC, FBP, AWC, " \
                  "open loop, pitch faults) and F_VSRefSpdCornerFreq (the TSR reference's filter)"


def test_the_imports_differ_only_where_the_decks_do(both):
    a, b = _toml(both["3.5"][0]), _toml(both["4.x"][0])
    assert sorted(a) == sorted(b)
    differ = {k for k in a if a[k] != b[k]}
    assert differ == set(IMPORT_DIFFERENCES)
    for key, deck_key in IMPORT_DIFFERENCES.items():
        old, new = _deck(DC, deck_key, SEMI3), _deck(DC, deck_key, SEMI4)
        assert old != new, deck_key                               # the decks differ there too
        if key in ("controller.min_pitch_table_wind_m_s", "controller.min_pitch_table_deg"):
            # a rounding: the same table to the 3.5 deck's 3 decimals
            np.testing.assert_allclose(new, old, atol=5.1e-4)
            continue
        if key == "controller.pitch_actuator":                 # ROSCO's PA_Mode 0 -> 2
            assert (a[key], b[key], old, new) == ("none", "second_order", 0, 2)
            continue
        # the import moved by the deck's ratio
        assert b[key] / a[key] == pytest.approx(abs(new / old), rel=1e-12), key
    # the files beside the TOML are the same: mass tables, rotor table, hydro database and drift
    for f in ("blade_mass.csv", "tower_mass.csv", "mean_drift.csv"):
        rows = [[r for r in (both[v][0] / f).read_text().splitlines() if not r.startswith("#")]
                for v in ("3.5", "4.x")]                 # the header names the source's path
        assert rows[0] == rows[1] and len(rows[0]) >= 10, f
    from fowtfd.models.hydro.database import HydroDatabase
    from fowtfd.models.rotor.tables import load_tables
    d3, d4 = (HydroDatabase.from_hdf5(both[v][0] / "hydro.h5") for v in ("3.5", "4.x"))
    assert d3.fingerprint() == d4.fingerprint()     # one identification (ident.h5) serves both
    t3, t4 = (load_tables(both[v][0] / "rotor_tables.h5") for v in ("3.5", "4.x"))
    for k in ("cp", "ct", "cq"):
        np.testing.assert_array_equal(getattr(t3, k), getattr(t4, k))


def test_every_deck_difference_is_imported_or_explained():
    """The two decks diffed key by key (weio's readers; the 4.x HydroDyn, which weio cannot
    read, through SeaState and by label): each difference is an import difference above or
    left out for a stated reason."""
    from weio.fast_input_file import FASTInputFile
    from weio.rosco_discon_file import ROSCODISCONFile

    def diff(read, name):
        x, y = read(str(SEMI3 / name)), read(str(SEMI4 / name))
        kx, ky = set(x.keys()), set(y.keys())
        out = set()
        for k in kx | ky:
            if k not in kx or k not in ky:
                out.add(k)
                continue
            u, v = x[k], y[k]
            try:
                same = np.array_equal(np.asarray(u, float), np.asarray(v, float))
            except (TypeError, ValueError):
                same = str(u).strip('"').lower() == str(v).strip('"').lower()
            if not same:
                out.add(k)
        return out

    found = set()
    for role, name in ((".fst", f"{R}.fst"), ("ElastoDyn", ED), ("AeroDyn", f"{R}_AeroDyn15.dat"),
                       ("ServoDyn", f"{R}_ServoDyn.dat"),
                       ("ElastoDyn tower", f"{R}_ElastoDyn_tower.dat")):
        found |= {(role, k) for k in diff(FASTInputFile, name)}
    discon = diff(ROSCODISCONFile, DC)
    keys3 = set(ROSCODISCONFile(str(SEMI3 / DC)).keys())
    v4_only = {k for k in discon if k not in keys3}
    assert v4_only and all(k.startswith(("SU_", "SD_", "PRC_", "VS_FBP", "AWC_", "OL_", "Ind_R",
                                         "PF_", "F_VSRefSpd")) for k in v4_only), _V4_ONLY_DISCON
    found |= {("DISCON", k) for k in discon - v4_only}
    explained = set(DECK_DIFFERENCES_LEFT_OUT) | {("DISCON", k) for k in
                                                  IMPORT_DIFFERENCES.values()}
    assert found == explained
    # the files both decks share byte for byte: MoorDyn, the ROSCO tuning, ElastoDyn's tower
    for name in (MD, YAML, f"{R}_ElastoDyn_tower.dat"):
        assert (SEMI3 / name).read_bytes() == (SEMI4 / name).read_bytes(), name
    # HydroDyn: the numbers 3.5 and 4.x share are equal; the 3.5 wave section is SeaState's now
    hd3 = FASTInputFile(str(SEMI3 / HD))
    for key in ("PotMod", "ExctnMod", "RdtnMod", "RdtnTMax", "NBody", "NBodyMod", "WAMITULEN",
                "PtfmRefxt", "PtfmRefyt", "PtfmRefzt", "PtfmRefztRot", "PtfmVol0", "PtfmCOBxt",
                "PtfmCOByt", "MnDrift", "NewmanApp", "DiffQTF", "SumQTF", "NMembers", "NJoints"):
        assert float(hd3[key]) == _deck(HD, key), key
    for lab in ("AddF0", "AddCLin", "AddBLin", "AddBQuad"):
        assert _matrix(HD, lab, SEMI3) == _matrix(HD, lab), lab
    ss = FASTInputFile(str(SEMI4 / f"{R}_SeaState.dat"))
    for key in ("WtrDens", "WtrDpth", "WaveMod", "WaveHs", "WaveTp", "WvLowCOff", "WvHiCOff",
                "WaveDir", "WaveDirMod", "WaveSeed(1)", "WvDiffQTF", "WvSumQTF", "WvHiCOffD",
                "CurrMod"):
        assert str(hd3[key]).lower() == str(ss[key]).lower(), key


# --- what 4.x added: formats, failures, rectangular members, 5.0 --------------------------------

def _copy(tmp_path) -> Path:
    """A copy of the 4.x deck (the symlinked shared folders copied as files)."""
    dst = tmp_path / "v4"
    shutil.copytree(V4, dst)
    return dst / R / f"{R}.fst"


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))


FAILURE = ("---------------------- FAILURE ---------------------------------------\n"
           "FailureID  Point   Line(s)  FailTime   FailTen\n"
           "()         ()      (,)      (s or 0)   (N or 0)\n"
           "{row}\n"
           "---------------------- SOLVER OPTIONS")


def test_moordyn_failure_is_recorded_not_modelled(both, tmp_path):
    fst = _copy(tmp_path)
    _edit(fst.parent / MD, "---------------------- SOLVER OPTIONS",
          FAILURE.format(row="1          1       1        200        0"))
    s = _import(fst, tmp_path / "cfg")
    fail_line = (fst.parent / MD).read_text().splitlines().index(
        "1          1       1        200        0") + 1
    assert s["mooring_failures"] == [{
        "id": 1, "point": 1, "lines": [1], "fowtfd_line_index": [0], "fail_time_s": 200.0,
        "fail_tension_N": 0.0, "trigger": "t >= 200 s", "source": f"{MD}:{fail_line} FAILURE"}]
    assert s["formats"]["MoorDyn"] == "v2 with a FAILURE section"
    assert any(w.startswith(f"{MD}:{fail_line} FAILURE 1: line(s) [1] detached from point 1")
               for w in s["warnings"])
    # the intact mooring, as without the section
    assert _toml(tmp_path / "cfg") == _toml(both["4.x"][0])


@pytest.mark.parametrize("row, match", [
    ("1          1       2        200        0", (r"MoorDyn\.dat:\d+ \(FAILURE\) Line\(s\) = 2 "
                                                  r".*attached to point 1")),
    ("2          1       1        200        0", r"FailID = 2 .*IDs 1, 2"),
    ("1          9       1        200        0", r"Point = '9'"),
    ("1          1       1        200", r"5 columns"),
])
def test_bad_moordyn_failure_names_its_line(tmp_path, row, match):
    from fowtfd.importers.moordyn_file import read_moordyn

    fst = _copy(tmp_path)
    _edit(fst.parent / MD, "---------------------- SOLVER OPTIONS", FAILURE.format(row=row))
    with pytest.raises(InputError, match=match):
        read_moordyn(fst.parent / MD)


def test_failure_on_two_lines_and_by_tension(tmp_path):
    from fowtfd.importers.moordyn_file import read_moordyn

    fst = _copy(tmp_path)
    # point 1 holds only line 1 in this deck: a shared point is made by attaching line 2 to it
    _edit(fst.parent / MD, "2     main       4         3     850.00",
          "2     main       4         1     850.00")
    _edit(fst.parent / MD, "---------------------- SOLVER OPTIONS", FAILURE.format(
        row="1          1       1,2      0          3.5e6"))
    f = read_moordyn(fst.parent / MD).failures
    assert len(f) == 1 and f[0].lines == (1, 2) and f[0].trigger == "tension >= 3.5e+06 N"


def test_rectangular_member_with_drag_is_warned_with_its_line(tmp_path):
    fst = _copy(tmp_path)
    hd = fst.parent / HD
    text = hd.read_text()
    # the simple rectangular-member coefficients: SimplCdA 1.2, SimplCdB 0.9 (the row after the
    # header and units rows)
    lines = text.splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.split()[:1] == ["SimplCdA"])
    lines[k + 2] = "1.2 0.0 0.9 0.0 1.0 0.0 1.0 0.0 1.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0"
    m = next(i for i, ln in enumerate(lines) if ln.split()[1:2] == ["NMembers"])
    lines[m] = "1           NMembers    - Number of members (-)"
    lines.insert(m + 3, "1  1  2  1  1  2  0.0  0.5  1  2  FALSE")
    hd.write_text("\n".join(lines) + "\n")
    s = _import(fst, tmp_path / "cfg")
    want = (f"{HD}:{m + 4} member 1 (rectangular, MCoefMod = 1: SimplCdA = 1.2, SimplCdB = 0.9) "
            "carries Morison drag that fowtfd does not import")
    assert any(w.startswith(want) for w in s["warnings"]), s["warnings"]
    assert any("NMembers = 1" in w for w in s["warnings"])


def test_members_of_both_formats_are_read_by_their_header():
    """A 3.5 member row (8 columns, no MSecGeom: cylindrical) and a 4.2 one (16 columns), with
    member-based and depth-based drag."""
    import tempfile

    from fowtfd.importers.hydrodyn_members import read_members

    v35 = """0 NCoefDpth - n
Dpth DpthCd DpthCdMG DpthCa DpthCaMG DpthCp DpthCpMG DpthAxCd DpthAxCdMG DpthAxCa DpthAxCaMG
(m) (-) (-) (-) (-) (-) (-) (-) (-) (-) (-)
---------------------- MEMBER-BASED HYDRODYNAMIC COEFFICIENTS (model 3) --------
1 NCoefMembers - n
MemberID_HydC MemberCd1 MemberCd2 MemberCdMG1 MemberCdMG2 MemberCa1 MemberCa2
(-) (-) (-) (-) (-) (-) (-)
7 0.6 0.8 0 0 1 1
-------------------- MEMBERS -------------------------------------------------
1 NMembers - n
MemberID MJointID1 MJointID2 MPropSetID1 MPropSetID2 MDivSize MCoefMod PropPot [MCoefMod=1: ...]
(-) (-) (-) (-) (-) (m) (switch) (flag)
7 1 2 1 1 0.5 3 TRUE
"""
    v42 = """2 NCoefDpthRec - n
Dpth DpthCdA DpthCdAMG DpthCdB DpthCdBMG
(m) (-) (-) (-) (-)
-20 1.1 0 0.7 0
-10 1.3 0 0.4 0
-------------------- MEMBERS -------------------------------------------------
1 NMembers - n
MemberID MJointID1 MJointID2 MPropSetID1 MPropSetID2 MSecGeom MSpinOrient MDivSize MCoefMod MHstLMod PropPot FDMod VnCOffA VnCOffB FDLoFScA FDLoFScB
(-) (-) (-) (-) (-) (switch) (deg) (m) (switch) (switch) (flag) (switch) (Hz) (Hz) (-) (-)
3 1 2 1 1 2 0 0.5 2 2 FALSE 0 -1 -1 1 1
"""
    with tempfile.TemporaryDirectory() as d:
        for text, want in ((v35, [(7, 13, "cylindrical", 3, {"MemberCd1": 0.6,
                                                              "MemberCd2": 0.8})]),
                           (v42, [(3, 10, "rectangular", 2, {"DpthCdA": 1.3,
                                                              "DpthCdB": 0.7})])):
            p = Path(d) / "hd.dat"
            p.write_text(text)
            got = [(m.id, m.line, m.shape, m.coef_model, m.drag) for m in read_members(p)]
            assert got == want


def test_elastodyn_blade_without_pitch_axis_gives_the_same_mass(both, tmp_path):
    """OpenFAST 4.x's 5-column BldProp (PitchAxis removed) reads BMassDen from column 3."""
    fst = _copy(tmp_path)
    blade = fst.parent.parent / "IEA-15-240-RWT" / "IEA-15-240-RWT_ElastoDyn_blade.dat"
    lines = blade.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.split()[:2] == ["BlFract", "PitchAxis"])
    n = int(lines[3].split()[0])                                           # NBlInpSt
    for i in range(k, k + 2 + n):
        tok = lines[i].split()
        lines[i] = "  ".join(tok[:1] + tok[2:])
    blade.write_text("\n".join(lines) + "\n")
    s = _import(fst, tmp_path / "cfg")
    assert s["formats"]["ElastoDyn blade"].startswith("5 columns")
    assert (tmp_path / "cfg" / "blade_mass.csv").read_bytes() == \
        (both["4.x"][0] / "blade_mass.csv").read_bytes()


V5_LINES = """2                      InterpOrder - Interpolation order for input/output time history (-) {1=linear, 2=quadratic}
3                      ModCoupling - Module coupling method (switch) {1=loose; 2=tight with fixed Jacobian updates (DT_UJac); 3=tight with automatic Jacobian updates}
0                      NumCrctn    - Number of correction iterations (-) {0=explicit calculation, i.e., no corrections}
1.0                    RhoInf      - Numerical damping parameter for tight coupling generalized-alpha integrator (-) [0.0 to 1.0]
1e-4                   ConvTol     - Convergence iteration error tolerance for tight coupling generalized alpha integrator (-)
6                      MaxConvIter - Maximum number of convergence iterations for tight coupling generalized alpha integrator (-)"""


def test_an_openfast_5_deck_is_an_error_naming_the_key_and_the_versions(tmp_path):
    """A 5.0-style .fst (api_change.rst v5.0.0: ModCoupling, RhoInf, ConvTol, MaxConvIter,
    NRotors, CompSoil added to the 4.x file): an error naming ModCoupling's line and the
    versions read; nothing written."""
    fst = _copy(tmp_path)
    text = fst.read_text()
    old = [ln for ln in text.splitlines() if ln.split()[1:2] in (["InterpOrder"], ["NumCrctn"])]
    text = text.replace(old[0] + "\n" + old[1], V5_LINES)
    text = text.replace("1                      CompElast", "1                      NRotors     "
                        "- Number of rotors in turbine (-)\n1                      CompElast")
    fst.write_text(text)
    n = text.splitlines().index(V5_LINES.splitlines()[1]) + 1
    with pytest.raises(InputError, match=rf"{R}\.fst:{n} ModCoupling = '3' is not allowed: a "
                       r"deck of OpenFAST 3\.5 or 4\.x .*ModCoupling is OpenFAST 5\.0's"):
        _import(fst, tmp_path / "cfg")
    assert not (tmp_path / "cfg").exists()
    # 5.0's HydroDyn (HstMod) behind a 4.x .fst: the same, naming HstMod
    fst = _copy(tmp_path / "b")
    _edit(fst.parent / HD, "             0   AMMod", "             1   HstMod         - "
          "hydrostatics\n             0   AMMod")
    with pytest.raises(InputError, match=r"HydroDyn\.dat:\d+ HstMod .*OpenFAST 5\.0's"):
        _import(fst, tmp_path / "b" / "cfg")


def test_a_4x_fst_needs_seastate_and_a_4x_hydrodyn(tmp_path):
    fst = _copy(tmp_path)
    _edit(fst, "1                      CompSeaSt", "0                      CompSeaSt")
    with pytest.raises(InputError, match=r"\.fst:\d+ CompSeaSt = 0 .*SeaState"):
        _import(fst, tmp_path / "cfg")
    fst = _copy(tmp_path / "b")
    shutil.copy(SEMI3 / HD, fst.parent / HD)             # the 3.5 HydroDyn behind a 4.x .fst
    with pytest.raises(InputError, match=r"\.fst:\d+ HydroFile .*OpenFAST 4\.x's.*3\.5's"):
        _import(fst, tmp_path / "b" / "cfg")


def test_water_and_waves_come_from_the_seastate_file(tmp_path):
    """4.x: HydroDyn's database takes SeaState's WtrDens, WtrDpth and WaveDir (its "default" the
    .fst's), not the .fst's alone: edited in the SeaState file, they reach the database."""
    from fowtfd.importers.deck import read_fast
    from fowtfd.importers.hydrodyn import hydrodyn

    class Sink:
        def set(self, *args):
            pass

    fst = _copy(tmp_path)
    ss = fst.parent / f"{R}_SeaState.dat"
    _edit(ss, '        "default"     WtrDens', "           1030     WtrDens")
    _edit(ss, '        "default"     WtrDpth', "            210     WtrDpth")
    main = read_fast(fst, "OpenFAST main (.fst)")
    files, formats = {}, {}
    _, db, _ = hydrodyn(main, 9.81, 1025.0, 200.0, Sink(), files, [], formats)
    assert (db.rho, db.water_depth, db.wave_heading_deg) == (1030.0, 210.0, 0.0)
    assert Path(files["SeaState"]) == ss and formats["SeaState"].startswith("OpenFAST 4.x")
    # a heading the WAMIT file does not hold (the test copy's .3 keeps 0 deg only): read from
    # SeaState, so named there
    _edit(ss, "           0.00  WaveDir", "          10.00  WaveDir")
    with pytest.raises(InputError, match=r"HydroDyn\.dat:\d+ PotFile .*heading 10\.0 deg"):
        hydrodyn(read_fast(fst, "OpenFAST main (.fst)"), 9.81, 1025.0, 200.0, Sink(), {}, [])
