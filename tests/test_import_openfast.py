"""``fowtfd import openfast`` on the IEA 15 MW / VolturnUS-S deck (tests/data/iea15mw, README there).

Checked against what fowtfd did not write: the deck's own numbers (each value of the TOML), the
published rotor performance of the IEA 15 MW (fowtfd/data/iea15mw/rotor_performance.csv), the
VolturnUS-S natural periods (natural_periods.csv) and a MoorPy force balance on the deck's MoorDyn
file.  The BEM table is computed on a coarse grid (1 in tip-speed ratio, 2 deg in pitch: the
steady pitch at 4-25 m/s is within 0.02 deg of the default 0.25 x 0.5 deg grid's).
"""


from __future__ import annotations

import dataclasses
import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from iea15_deck_support import (
    DATA,
    DECK,
    FST,
    PITCH,
    SEMI,
    TSR,
    copy_deck,
    edit_file,
    import_deck,
)

from fowtfd.config import load_config


@pytest.fixture(scope="module")
def imported(iea15_imported):
    return iea15_imported


@pytest.fixture(scope="module")
def cfg(iea15_cfg):
    return iea15_cfg


def _csv(path):
    rows = [r for r in Path(path).read_text().splitlines() if r and not r.startswith("#")]
    names = rows[0].split(",")
    cols = list(zip(*(r.split(",") for r in rows[1:])))
    out = {}
    for n, col in zip(names, cols):
        try:
            out[n] = np.array([float(v) for v in col])
        except ValueError:
            out[n] = list(col)
    return out


# --- the import and a round trip of every file it writes --------------------------------------

def test_import_writes_the_folder_and_every_value_has_its_source(imported):
    out, s = imported
    assert sorted(p.name for p in out.iterdir()) == ["blade_mass.csv", "blade_properties.csv",
                                                    "fowtfd.toml", "hydro.h5", "import.json",
                                                    "mean_drift.csv", "rotor_tables.h5",
                                                    "tower_mass.csv", "tower_stiffness.csv"]
    lines = (out / "fowtfd.toml").read_text().splitlines()
    for k, line in enumerate(lines):
        if "=" in line and not line.startswith("#") and not line.startswith(" "):
            assert lines[k + 1].strip().startswith("# "), line     # the source follows
    assert not list(out.parent.glob(".cfg.*"))                     # no temporary left
    assert any("DiffQTF" in w for w in s["warnings"])
    assert not any("Fl_Mode" in w for w in s["warnings"])        # Fl_Mode = 2 is imported
    assert not any("F_TwrTopNotch" in w for w in s["warnings"])    # nor are its notches
    assert not any("SS_Mode" in w for w in s["warnings"])          # nor the set-point smoother
    assert not any("TwFADOF1" in w for w in s["warnings"])         # the tower modes: [tower]
    assert any("EdgeDOF = True: the blades' collective modes are written to [blades] but left "
               "off" in w for w in s["warnings"])                 # the blade modes: [blades], off
    assert any("FlapDOF2" in w for w in s["warnings"])             # the second flap mode is not
    assert any("BlSwpAC" in w for w in s["warnings"])              # sweep is not modelled
    assert json.loads((out / "import.json").read_text())["warnings"] == s["warnings"]


def test_toml_round_trip_against_the_deck(imported, cfg):
    data = tomllib.loads((imported[0] / "fowtfd.toml").read_text())
    assert cfg.environment.water_depth_m == 200.0 and cfg.environment.gravity_m_s2 == 9.81
    assert cfg.rotor.n_blades == 3 and cfg.rotor.hub_radius_m == 3.97
    assert cfg.rotor.cone_deg == 4.0 and cfg.rotor.tilt_deg == 6.0
    # ElastoDyn's apex: TowerHt + Twr2Shft + OverHang sin(ShftTilt) = 150 m (the report's hub)
    assert cfg.rotor.hub_height_m == pytest.approx(150.0, abs=0.01)
    assert cfg.platform.platform_mass_kg == 1.7838e7
    assert cfg.platform.platform_cog_m == (0.0, 0.0, -14.4)
    assert cfg.platform.platform_inertia_kg_m2 == (1.2507e10, 1.2507e10, 2.3667e10)
    assert cfg.platform.displacement_m3 == 20206.34889
    assert cfg.platform.additional_quadratic_damping[0][0] == 9.23e5
    assert cfg.platform.additional_quadratic_damping[4][0] == -8.92e6
    assert cfg.platform.additional_quadratic_damping[5][5] == 4.80e10
    m = cfg.mooring
    assert (m.anchor_radius_m, m.anchor_depth_m, m.fairlead_radius_m, m.fairlead_height_m) == \
        pytest.approx((837.6, 200.0, 58.0, -14.0), abs=1e-3)
    assert m.headings_rad() == pytest.approx(np.radians([180.0, 60.0, 300.0]))
    assert (m.unstretched_length_m, m.diameter_m, m.mass_per_length_kg_m,
            m.axial_stiffness_N) == (850.0, 0.333, 685.0, 3.27e9)
    assert (m.moordyn_cd, m.moordyn_ca, m.moordyn_cd_axial, m.moordyn_ca_axial,
            m.moordyn_internal_damping) == (2.0, 0.82, 0.4, 0.27, -1.0)
    assert (m.moordyn_seabed_stiffness_Pa_m, m.moordyn_seabed_damping_Pa_s_m) == (3.0e6, 3.0e5)
    c = cfg.controller
    assert c.rated_power_W == 15e6 and c.generator_efficiency == pytest.approx(0.95756)
    assert c.rated_rotor_speed_rpm == pytest.approx(0.79168 * 30 / math.pi)
    assert c.min_rotor_speed_rpm == pytest.approx(0.5236 * 30 / math.pi)
    assert c.min_pitch_table_deg[-1] == pytest.approx(math.degrees(0.301))
    assert c.setpoint_smoothing is True
    assert (c.setpoint_smoother_torque_gain, c.setpoint_smoother_pitch_gain,
            c.setpoint_smoother_corner_rad_s) == (1.0, 0.001, 0.6283)
    assert (c.floating_feedback_notch_rad_s, c.floating_feedback_notch_beta_num,
            c.floating_feedback_notch_beta_den) == ((3.355,), (0.0,), (0.25,))
    assert data["drivetrain"]["gearbox_ratio"] == 1.0


def test_data_files_round_trip(imported, cfg):
    from weio.fast_input_file import FASTInputFile

    from fowtfd.models.hydro.database import HydroDatabase
    from fowtfd.models.hydro.wamit import read_wamit
    from fowtfd.models.rotor.drivetrain import drivetrain, mass_distribution
    from fowtfd.models.rotor.tables import load_tables

    out = imported[0]
    # hydro.h5 == the WAMIT files read directly (WAMITULEN 1, rho 1025, g 9.81)
    db = HydroDatabase.from_hdf5(out / "hydro.h5")
    ref = read_wamit(SEMI / "HydroData" / "IEA-15-240-RWT-UMaineSemi", rho=1025.0, g=9.81,
                     water_depth=200.0)
    for key in ("omega", "added_mass", "radiation_damping", "added_mass_inf", "excitation",
                "hydrostatic_stiffness"):
        np.testing.assert_array_equal(getattr(db, key), getattr(ref, key))
    assert db.displaced_volume_m3 == 20206.34889
    assert db.metadata["identification"] == "compact"       # docs/identify_compact.md
    # the .hst's C33 = rho g A_wp
    assert db.waterplane_area_m2 == pytest.approx(db.hydrostatic_stiffness[2, 2] / (1025 * 9.81))
    # rotor table: grid and radius as asked, coefficients finite, Cp max of a modern rotor
    t = load_tables(out / "rotor_tables.h5")
    np.testing.assert_array_equal(t.tsr, TSR)
    # the tip's distance to the shaft: TipRad cos(4 deg) less the tip's 4 m upwind prebend x sin
    # (HubRad + AeroDyn's last BlSpn, 120.96993 m, along the pitch axis; BlCrvAC negative upwind)
    spn_tip, crv_tip = FASTInputFile(str(DECK / "IEA-15-240-RWT" / "IEA-15-240-RWT_AeroDyn15_"
                                         "blade.dat"))["BldAeroNodes"][-1, :2]
    assert crv_tip == pytest.approx(-3.9987, abs=1e-4)
    assert t.rotor_radius_m == pytest.approx((3.97 + spn_tip) * math.cos(math.radians(4.0))
                                             + crv_tip * math.sin(math.radians(4.0)), rel=1e-12)
    assert 0.45 < t.cp.max() < 0.52
    # mass files == the ElastoDyn tables
    bl = FASTInputFile(str(DECK / "IEA-15-240-RWT" / "IEA-15-240-RWT_ElastoDyn_blade.dat"))
    s, mden = mass_distribution(str(out / "blade_mass.csv"), "blade")
    np.testing.assert_allclose(s, bl["BldProp"][:, 0] * (120.97 - 3.97), rtol=1e-15)
    np.testing.assert_array_equal(mden, bl["BldProp"][:, 3])
    tw = FASTInputFile(str(SEMI / "IEA-15-240-RWT-UMaineSemi_ElastoDyn_tower.dat"))
    z, mt = mass_distribution(str(out / "tower_mass.csv"), "tower")
    assert z[0] == 15.0 and z[-1] == pytest.approx(144.386)
    np.testing.assert_array_equal(mt, tw["TowProp"][:, 1])
    # mean_drift.csv == the .12d diagonal (heading 0) x rho g ULEN^m, read back
    from fowtfd.models.hydro.qtf import load_mean_drift, read_wamit_mean_drift
    assert cfg.plant.second_order == "newman"
    d = load_mean_drift(cfg.plant.mean_drift_file)
    ref = read_wamit_mean_drift(SEMI / "HydroData" / "IEA-15-240-RWT-UMaineSemi.12d", rho=1025.0,
                                g=9.81)
    np.testing.assert_array_equal(d.omega, ref.omega)
    np.testing.assert_array_equal(d.coefficient, ref.coefficient)
    assert len(d.omega) == 46 and d.coefficient[0, 0] == pytest.approx(1025 * 9.81 * 4.01132e-1)
    # the drivetrain integrates that table: blade mass = trapezoid of BMassDen over the span
    assert drivetrain(cfg).blade_mass_kg == pytest.approx(np.trapezoid(mden, s), rel=1e-12)


# --- the model on the imported configuration against published values ------------------------

# WISDEM's inflow for the published table: power-law shear exponent 0.12 (IEA-15-240-RWT
# WT_Ontology/IEA-15-240-RWT.yaml, environment.shear_exp, the deck's commit 6b3fd8a) at the
# 150 m hub height, the rotor averaged over 4 azimuth sectors (WISDEM's default n_sector; 8
# sectors move the torque by 0.15 %)
WISDEM_SHEAR, WISDEM_HUB_M, WISDEM_SECTORS = 0.12, 150.0, 4


def _published():
    pub = _csv(DATA / "rotor_performance.csv")
    keep = (pub["wind_m_s"] >= 4.0) & (pub["wind_m_s"] <= 25.0)
    return {k: np.asarray(v)[keep] for k, v in pub.items()}


def _errors(cfg, pub):
    """fowtfd's steady pitch and rpm minus the table's, and its thrust / the table's - 1."""
    from fowtfd.models.rotor import operating_points
    ops = operating_points(cfg, pub["wind_m_s"])
    pitch = np.array([math.degrees(o.blade_pitch_rad) for o in ops])
    rpm = np.array([o.rotor_speed_rad_s * 30 / math.pi for o in ops])
    thrust = np.array([o.thrust_N for o in ops]) / 1e6
    return (pitch - pub["pitch_deg"], rpm - pub["rotor_speed_rpm"],
            thrust / pub["thrust_MN"] - 1)


def _no_peak_shaving(cfg):
    """The deck's controller with ROSCO's peak shaving taken out of its minimum-pitch table (0 deg
    at 9-12 m/s) and fowtfd's maximum-Cp floor near rated on: what the table's WISDEM does."""
    c = cfg.controller
    th = tuple(0.0 if 9.0 <= w <= 12.0 else v
               for w, v in zip(c.min_pitch_table_wind_m_s, c.min_pitch_table_deg))
    return dataclasses.replace(cfg, controller=dataclasses.replace(
        c, min_pitch_table_deg=th, min_pitch_max_cp_near_rated=True))


def _wind_factors(blade, n_sectors=WISDEM_SECTORS):
    """Per-station factor of the hub wind in WISDEM's sheared inflow, at each azimuth sector."""
    _, r, _, _ = blade.geometry()
    return [(1 + r * math.cos(2 * math.pi * k / n_sectors) * math.cos(blade.tilt_rad)
             / WISDEM_HUB_M) ** WISDEM_SHEAR for k in range(n_sectors)]


def test_bem_against_wisdem_at_the_same_operating_conditions():
    """At the table's own wind, rotor speed and pitch (region 2, pitch 0), fowtfd's BEM on the
    deck's blade gives WISDEM's aerodynamic torque and thrust within 0.5 % in WISDEM's sheared
    inflow (measured -0.27 % and -0.06 %).  In uniform inflow (fowtfd's rotor table) the torque is
    +2.7 % and the thrust +1.1 %; without the blade's prebend it was +4.25 % and +2.2 %."""
    from fowtfd.importers.openfast import deck_blade
    from fowtfd.models.rotor import BEMSettings, bem

    blade = deck_blade(FST)
    flat = dataclasses.replace(blade, prebend_m=None)
    pub = _published()
    st = BEMSettings(air_density_kg_m3=1.225)
    for i in np.flatnonzero((pub["wind_m_s"] > 7.2) & (pub["wind_m_s"] < 9.5))[::4]:
        args = (pub["wind_m_s"][i], pub["rotor_speed_rpm"][i] * math.pi / 30,
                math.radians(pub["pitch_deg"][i]), st)
        q_ref, t_ref = pub["torque_MNm"][i] * 1e6, pub["thrust_MN"][i] * 1e6
        sheared = [bem(blade, *args, wind_factor=f) for f in _wind_factors(blade)]
        q = np.mean([x.torque_Nm for x in sheared])
        t = np.mean([x.thrust_N for x in sheared])
        assert q / q_ref - 1 == pytest.approx(-0.0027, abs=0.002)
        assert t / t_ref - 1 == pytest.approx(-0.0006, abs=0.002)
        uni, no_bend = bem(blade, *args), bem(flat, *args)
        assert uni.torque_Nm / q_ref - 1 == pytest.approx(0.0266, abs=0.002)
        assert uni.thrust_N / t_ref - 1 == pytest.approx(0.0113, abs=0.002)
        assert no_bend.torque_Nm / q_ref - 1 == pytest.approx(0.0425, abs=0.002)


def test_steady_operating_points_against_the_published_table(cfg):
    """Pitch within 1 deg, rotor speed within 0.1 rpm above rated, thrust within 5 % of the IEA
    15 MW's published table at 4-25 m/s, except where the deck's ROSCO does what the table (WISDEM,
    power-maximising, no peak shaving) does not: ROSCO's 80 % peak shaving raises the minimum
    pitch at 9.5-10.7 m/s (pitch up to +2.9 deg, thrust down to -19 %), and its minimum pitch
    table holds 3.44 deg below 4.3 m/s where WISDEM's optimum is 3.71 (thrust +5.1 % at 4.07 on
    this test's grid, +4.9 % on the default one).  With the shaving off, 9.5-10.2 m/s match and
    10.66/10.67 m/s still miss (pitch +1.65/+1.25 deg, thrust -8.8/-6.7 %): fowtfd's rotor table
    is for uniform inflow, the published one for WISDEM's sheared inflow, 3 % less power (next
    test)."""
    pub = _published()
    u = pub["wind_m_s"]
    dp, dr, dt = _errors(cfg, pub)
    shaving = (u > 9.5) & (u < 10.7)
    assert np.all(np.abs(dp[~shaving]) < 1.0), dp
    above = u > 11.0
    assert np.all(np.abs(dr[above]) < 0.1)
    ok = ~shaving & (u > 4.1)
    assert np.all(np.abs(dt[ok]) < 0.05), dt
    assert abs(dt[np.argmin(u)]) < 0.06                  # 4.07 m/s: +5.1 %, see the docstring
    assert np.all(dt[shaving] < 0) and np.all(dp[shaving] > 0)     # the peak is shaved
    region2 = (u > 7.2) & (u < 9.5)                      # TSR tracking: speed within 0.05 rpm
    assert np.all(np.abs(dr[region2]) < 0.05)
    # peak shaving off: the target everywhere but at 10.66 and 10.67 m/s
    dp, dr, dt = _errors(_no_peak_shaving(cfg), pub)
    miss = (u > 10.6) & (u < 10.7)
    assert np.all(np.abs(dp[~miss]) < 1.0) and np.all(np.abs(dr[above]) < 0.1)
    assert np.all(np.abs(dt[~miss & (u > 4.1)]) < 0.05)
    assert np.all((dp[miss] > 1.0) & (dp[miss] < 1.8)) and np.all(dt[miss] > -0.10), (dp, dt)


def test_steady_operating_points_in_wisdems_inflow(cfg, tmp_path):
    """The same comparison with fowtfd's rotor table computed in the inflow WISDEM computed the
    published table in (shear 0.12, 4 azimuth sectors; the k omega^2 gain re-derived on it as the
    importer does) and the peak shaving off: the target holds at every point 4-25 m/s (measured:
    pitch within 0.27 deg, rotor speed +0.061 rpm above rated, thrust within 3.6 %)."""
    from fowtfd.importers.openfast import deck_blade
    from fowtfd.models.rotor import BEMSettings, bem, save_tables
    from fowtfd.models.rotor.tables import RotorTables, aero_interpolants

    blade = deck_blade(FST)
    R, st = blade.rotor_radius_m, BEMSettings(air_density_kg_m3=1.225)
    factors = _wind_factors(blade)
    cp, ct = np.zeros((len(TSR), len(PITCH))), np.zeros((len(TSR), len(PITCH)))
    for i, lam in enumerate(TSR):
        for j, th in enumerate(PITCH):
            loads = [bem(blade, 10.0, lam * 10.0 / R, th, st, wind_factor=f) for f in factors]
            cp[i, j], ct[i, j] = np.mean([x.cp for x in loads]), np.mean([x.ct for x in loads])
    tables = RotorTables(tsr=TSR, pitch_rad=PITCH, cp=cp, ct=ct, cq=cp / TSR[:, None],
                         rotor_radius_m=R, bem_settings=dataclasses.asdict(st))
    path = save_tables(tmp_path / "sheared.h5", tables)
    assert 0.460 < cp.max() < 0.465                       # WISDEM's: 0.4636 at 9.39 m/s
    tsr_opt = 9.0                                         # the deck's VS_TSRopt, PC_FinePit 0
    k = 0.5 * 1.225 * math.pi * R**5 * float(aero_interpolants(tables)["cp"]([tsr_opt, 0.0])) \
        / tsr_opt**3
    sheared = dataclasses.replace(
        _no_peak_shaving(cfg), rotor=dataclasses.replace(cfg.rotor, tables_file=str(path)),
        controller=dataclasses.replace(_no_peak_shaving(cfg).controller,
                                       optimal_torque_gain_Nm_s2=k))
    pub = _published()
    u = pub["wind_m_s"]
    dp, dr, dt = _errors(sheared, pub)
    assert np.all(np.abs(dp) < 0.3), dp
    assert np.all(np.abs(dr[u > 10.7]) < 0.1)
    assert np.all(np.abs(dt) < 0.04), dt


def test_natural_periods_against_the_volturnus_s_report(cfg):
    from fowtfd.models.platform import platform_report

    tab = _csv(DATA / "natural_periods.csv")
    ref = dict(zip(tab["dof"], tab["period_s"]))
    T = platform_report(cfg)["natural_periods_s"]
    for dof in ("heave", "roll", "pitch", "yaw"):
        assert T[dof] == pytest.approx(ref[dof], rel=0.05), dof
    # surge: 135.2 s against 142.9 s = 1/0.007 Hz, a frequency given to one digit (133-154 s)
    assert 133.0 < T["surge"] < 154.0 and T["surge"] == pytest.approx(ref["surge"], rel=0.06)


def test_mean_offset_at_16_m_s_against_moorpy(cfg):
    """fowtfd's steady state against MoorPy's own catenaries and statics (its System read from the
    deck's MoorDyn file), with the same mass, hydrostatics and rotor load: surge and pitch within
    10 % (measured: 0.3 % and 0.1 %)."""
    mp = pytest.importorskip("moorpy")
    from fowtfd.models.fowt import fowt_model
    from fowtfd.models.hydro.database import database_for
    from fowtfd.models.steady import steady_state

    model = fowt_model(cfg)
    ss = steady_state(model, 16.0)
    db, env = database_for(cfg), cfg.environment
    rho, g = env.water_density_kg_m3, env.gravity_m_s2
    C = db.hydrostatic_stiffness
    T = float(ss.y[model.output_index("thrust")])
    tilt = math.radians(cfg.rotor.tilt_deg)
    e = np.array([math.cos(tilt), 0.0, -math.sin(tilt)])
    F = T * e
    M = np.cross(np.array(cfg.rotor.hub_position_body_m()), F) + ss.u_open[2] * e
    # the deck's other aerodynamic loads fowtfd applies, at the neutral pose as the thrust above:
    # AeroDyn's tower drag and the rotor's tilt moment in shear
    import casadi as ca

    from fowtfd.models.rotor.aero import shear_tilt_moment
    from fowtfd.models.rotor.operating import rotor_model
    from fowtfd.models.tower_aero import tower_drag_enabled, tower_drag_load
    wind, omega, blade = ss.u_open[1], ss.x[0], ss.u_open[0]
    if tower_drag_enabled(cfg):
        twr = np.asarray(ca.DM(tower_drag_load(cfg, wind, ca.DM.zeros(6), ca.DM.zeros(6)))).ravel()
        F, M = F + twr[:3], M + twr[3:]
    if cfg.rotor.shear_tilt_moment:
        M[1] += float(shear_tilt_moment(rotor_model(cfg).aero, wind, omega, blade,
                                        cfg.inflow.shear_exponent))
    ms = mp.System(file=str(SEMI / "IEA-15-240-RWT-UMaineSemi_MoorDyn.dat"),
                   depth=env.water_depth_m, rho=rho, g=g)
    body = ms.addBody(0, np.zeros(6), m=model.budget.total_mass_kg, v=db.displaced_volume_m3,
                      rCG=model.budget.cog_m, AWP=C[2, 2] / (rho * g),
                      rM=[0, 0, C[4, 4] / (rho * g * db.displaced_volume_m3)], f6Ext=np.r_[F, M])
    for p in ms.pointList:
        if p.type == -1:                                 # MoorDyn's Vessel points
            rel = np.array(p.r, float)
            p.type = 1
            body.attachPoint(p.number, rel)
    ms.initialize()
    ms.solveEquilibrium(tol=1e-6)
    surge, pitch = ss.pose()[0], ss.pose()[4]
    assert 5.0 < surge < 30.0
    assert surge == pytest.approx(body.r6[0], rel=0.10)
    assert pitch == pytest.approx(body.r6[4], rel=0.10)


def test_map_deck_gives_the_moordyn_decks_mooring(cfg, tmp_path):
    """The deck switched to its MAP++ file (CompMooring = 1) against the MoorDyn import: the same
    lines but MAP's anchor radius (837.8 m, MoorDyn's 837.6 m) and seabed friction (CB = 1,
    MoorDyn's seabed has none).  With those two set to MoorDyn's, the mooring stiffness at the
    neutral pose and the 16 m/s steady state are MoorDyn's to 1e-6; as imported, surge stiffness
    +1.7 % and mean surge -1.4 % (measured; half each from the radius and from CB)."""
    from fowtfd.models.fowt import fowt_model
    from fowtfd.models.mooring.system import MooringSystem
    from fowtfd.models.steady import steady_state

    fst = copy_deck(tmp_path)
    edit_file(fst, "      3   CompMooring", "      1   CompMooring")
    edit_file(fst, '"IEA-15-240-RWT-UMaineSemi_MoorDyn.dat"      MooringFile',
          '"IEA-15-240-RWT-UMaineSemi_MAP.dat"      MooringFile')
    s = import_deck(fst, tmp_path / "cfg")
    assert "MAP++" in s["files_read"] and "MoorDyn" not in s["files_read"]
    text = (tmp_path / "cfg" / "fowtfd.toml").read_text()
    assert "IEA-15-240-RWT-UMaineSemi_MAP.dat:4 LINE DICTIONARY EA" in text
    mp = load_config(tmp_path / "cfg" / "fowtfd.toml")
    a, b = mp.mooring, cfg.mooring
    assert a.line_angles_deg == pytest.approx(b.line_angles_deg, abs=1e-4)
    for key in ("anchor_depth_m", "fairlead_radius_m", "fairlead_height_m",
                "unstretched_length_m", "diameter_m", "mass_per_length_kg_m",
                "axial_stiffness_N"):
        assert getattr(a, key) == pytest.approx(getattr(b, key), rel=1e-12), key
    assert (a.anchor_radius_m, b.anchor_radius_m) == pytest.approx((837.8, 837.6), abs=1e-3)
    assert (a.seabed_friction, b.seabed_friction) == (1.0, 0.0)

    def measure(c):
        K = np.diag(MooringSystem(c).evaluate(np.zeros(6)).stiffness_6x6)
        return K, steady_state(fowt_model(c), 16.0).pose()

    K_md, pose_md = measure(cfg)
    K_map, pose_map = measure(mp)
    np.testing.assert_allclose(K_map, K_md, rtol=0.025)              # measured 0.6-1.7 %
    assert pose_map[0] == pytest.approx(pose_md[0], rel=0.02)        # measured -1.4 %
    assert pose_map[4] == pytest.approx(pose_md[4], rel=0.005)       # measured +0.07 %
    same = dataclasses.replace(mp, mooring=dataclasses.replace(
        a, anchor_radius_m=b.anchor_radius_m, seabed_friction=0.0))
    K_same, pose_same = measure(same)
    np.testing.assert_allclose(K_same, K_md, rtol=1e-6)
    np.testing.assert_allclose(pose_same, pose_md, rtol=1e-5, atol=1e-8)


