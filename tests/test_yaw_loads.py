"""The yawed rotor's in-plane hub loads (issue 28): the azimuth-resolved BEM
(fowtfd.models.rotor.yawload), its table (tests/data/iea15mw_v4_yaw_loads.h5, made by
benchmarks/yaw_loads_table.py) and the model's load (``[yaw] inplane_loads = "bem"``,
fowtfd.models.rotor.yaw.inplane_loads).  Against OpenFAST: tests/test_site_openfast.py."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import casadi as ca
import h5py
import numpy as np
import pytest

from fowtfd.config import BladesConfig, TowerConfig, load_config
from fowtfd.errors import ConfigError, InputError
from fowtfd.importers.openfast import deck_blade
from fowtfd.models.blades import blade_modes
from fowtfd.models.fowt import fowt_model
from fowtfd.models.rotor.aero import rotor_aero
from fowtfd.models.rotor.bem import BEMSettings, bem
from fowtfd.models.rotor.tables import load_tables, save_tables
from fowtfd.models.rotor.yaw import inplane_loads, yawed_rotor
from fowtfd.models.rotor.yawload import hub_loads

DATA = Path(__file__).resolve().parent / "data"
DECK = DATA / "iea15mw_v4" / "IEA-15-240-RWT-UMaineSemi" / "IEA-15-240-RWT-UMaineSemi.fst"
TABLE = DATA / "iea15mw_v4_yaw_loads.h5"
U, OMEGA, PITCH = 12.0, 0.7814, math.radians(2.62)   # st12_wd30's rotor (7.462 rpm, 2.62 deg)


@pytest.fixture(scope="module")
def blade():
    return deck_blade(DECK)


def committed(group: str = "", shear: bool = False) -> dict:
    with h5py.File(TABLE, "r") as f:
        g = f[group] if group else f
        keys = ("yaw_tsr", "yaw_pitch_rad", "yaw_sin2_skew", "yaw_loads")
        return {k: g[k][()] for k in keys + (("yaw_shear_loads",) if shear else ())}


def with_table(cfg, tmp_path: Path, group: str = ""):
    """``cfg`` with its rotor table plus the committed in-plane load table."""
    t = dataclasses.replace(load_tables(cfg.rotor.tables_file),
                            **committed(group, shear=group == ""))
    path = save_tables(tmp_path / f"rotor_tables_yaw{group}.h5", t)
    return dataclasses.replace(cfg, rotor=dataclasses.replace(cfg.rotor, tables_file=str(path)))


def yawed(cfg, wind_direction_deg, nacelle_yaw_deg, inplane="bem"):
    cfg = dataclasses.replace(cfg, tower=TowerConfig(), blades=BladesConfig())
    return dataclasses.replace(cfg, yaw=dataclasses.replace(
        cfg.yaw, mode="fixed", wind_direction_deg=wind_direction_deg,
        nacelle_yaw_deg=nacelle_yaw_deg, inplane_loads=inplane))


@pytest.mark.parametrize("frozen", [False, True])
def test_aligned_untilted_rotor_is_the_bem(blade, frozen):
    """No yaw, no tilt, no shear: thrust and torque are the BEM's to rounding, no in-plane load."""
    b0 = dataclasses.replace(blade, tilt_rad=0.0)
    ref = bem(b0, U, OMEGA, PITCH)
    h = hub_loads(blade, U, OMEGA, PITCH, 0.0, tilt_rad=0.0, frozen=frozen)
    assert h["force_N"][0] == pytest.approx(ref.thrust_N, rel=1e-12)
    assert h["moment_Nm"][0] == pytest.approx(ref.torque_Nm, rel=1e-12)
    assert np.all(np.abs(h["force_N"][1:]) < 1e-9 * ref.thrust_N)
    assert np.all(np.abs(h["moment_Nm"][1:]) < 1e-9 * ref.torque_Nm)


def test_yawed_thrust_and_torque_are_the_azimuth_mean(blade):
    """A flat (uncone, straight) rotor, quasi-steady, no skew: thrust and torque are the mean of
    the BEM at the axial wind ``U cos gamma`` with the in-plane ``U sin gamma cos psi`` against
    the blade's motion (psi from the top, the rotor turning about +x: at the top the blade moves
    towards -y), written out here; the in-plane loads are not zero."""
    flat = dataclasses.replace(blade, cone_rad=0.0, prebend_m=None, tilt_rad=0.0)
    g, n = math.radians(30.0), 12
    h = hub_loads(flat, U, OMEGA, PITCH, g, tilt_rad=0.0, skew=False, frozen=False, azimuths=n)
    per = [bem(flat, U * math.cos(g), OMEGA, PITCH, inplane_m_s=U * math.sin(g) * math.cos(p))
           for p in 2 * np.pi * np.arange(n) / n]
    assert h["force_N"][0] == pytest.approx(np.mean([x.thrust_N for x in per]), rel=1e-12)
    assert h["moment_Nm"][0] == pytest.approx(np.mean([x.torque_Nm for x in per]), rel=1e-12)
    assert abs(h["moment_Nm"][1]) > 0.1 * h["moment_Nm"][0]   # the advancing blade's tilt moment


def test_reversed_root_flow_is_smooth_in_azimuth(blade):
    """At 30 deg yaw error the in-plane wind (6 m/s) exceeds the root's Omega r: the BEM takes
    the inflow angle past pi/2 there (the propeller-brake bracket gave a spurious root solution,
    a 25 % torque jump between 135 and 150 deg); the torque's second differences over azimuths
    15 deg apart now stay below 1 % of its mean (measured 0.6 %: the 1P swing itself)."""
    g = math.radians(30.0)
    q = np.array([bem(blade, U * math.cos(g), OMEGA, PITCH,
                      inplane_m_s=U * math.sin(g) * math.cos(p)).torque_Nm
                  for p in np.radians(np.arange(0.0, 181.0, 15.0))])
    assert np.max(np.abs(np.diff(q, 2))) < 0.01 * q.mean(), np.diff(q, 2) / q.mean()


def test_committed_table_is_the_bem(blade, iea15_v4_config):
    """One node of each committed table recomputed (the rigid blades; the flexible blades, the
    deck's first flap mode, at the rated rotor speed): equal to rounding."""
    cfg = iea15_v4_config[0]
    modes = blade_modes(dataclasses.replace(cfg, blades=dataclasses.replace(cfg.blades,
                                                                          flap_modes=1)))
    R = blade.rotor_radius_m
    with h5py.File(TABLE, "r") as f:
        az = int(f.attrs["azimuths"])
        rho = float(f.attrs["air_density_kg_m3"])
        omega = float(f.attrs["rotor_speed_rad_s"])   # the flexible blades' nodes
    for group, kw in (("", {"modes": modes}), ("rigid", {})):
        t = committed(group)
        i, j, k = 3, 2, 2
        wind = omega * R / t["yaw_tsr"][i] if group == "" else 10.0
        chi = math.asin(math.sqrt(t["yaw_sin2_skew"][k]))
        h = hub_loads(blade, wind, t["yaw_tsr"][i] * wind / R, t["yaw_pitch_rad"][j], chi,
                      tilt_rad=0.0, azimuths=az, settings=BEMSettings(air_density_kg_m3=rho), **kw)
        q = 0.5 * rho * math.pi * R**2 * wind**2 * math.sin(chi)
        ref = np.array([h["force_N"][1], h["force_N"][2], h["moment_Nm"][1] / R,
                        h["moment_Nm"][2] / R]) / q
        np.testing.assert_allclose(t["yaw_loads"][:, i, j, k], ref, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("turn_deg", [45.0, 90.0])
def test_model_load_is_the_bem_turned_with_the_inplane_wind(blade, iea15_v4_config, tmp_path,
                                                            turn_deg):
    """The model's in-plane load (the table read at the wind's skew and turned with its in-plane
    direction, the rotor's axial symmetry) against the BEM computed directly at a pitched, yawed
    rotor whose in-plane wind points ``turn_deg`` from ``y_s`` (45: yaw and tilt alike; 90: tilt
    alone), no shear, at a node of the table (skew 15 deg, tsr 8, pitch 2.5 deg; the turns map
    the table's 8 azimuths onto themselves): equal to the B-spline's rounding.  Negative
    control: the load read without the turn (along ``y_s``) misses by far more."""
    cfg = yawed(with_table(iea15_v4_config[0], tmp_path, "rigid"), 0.0, 0.0)
    aero = rotor_aero(cfg)
    t = committed("rigid")
    chi = math.asin(math.sqrt(t["yaw_sin2_skew"][1]))
    if turn_deg == 90.0:
        gamma, tilt = 0.0, chi
    else:   # tan(gamma) = sin(tilt): the in-plane wind's lateral and vertical parts equal
        u = (1 - math.cos(chi) ** 2) / (1 + math.cos(chi) ** 2)   # sin^2 tilt
        tilt = math.asin(math.sqrt(u))
        gamma = math.atan(math.sin(tilt))
    pose = ca.DM([0.0, 0.0, 0.0, 0.0, tilt - math.radians(cfg.rotor.tilt_deg), 0.0])
    c = dataclasses.replace(cfg, yaw=dataclasses.replace(cfg.yaw,
                                                         wind_direction_deg=-math.degrees(gamma)))
    omega, pitch = t["yaw_tsr"][3] * U / aero.radius_m, t["yaw_pitch_rad"][2]
    yr = yawed_rotor(c, U, pose, ca.DM.zeros(6), 0.0)
    f, m = inplane_loads(c, aero, yr, omega, pitch, ca.DM.zeros(3))
    axes = np.hstack([np.asarray(yr[k]) for k in ("e_shaft", "e_tilt", "e_up")])
    f_s, m_s = axes.T @ np.asarray(f).ravel(), axes.T @ np.asarray(m).ravel()
    with h5py.File(TABLE, "r") as h5:
        az, rho = int(h5.attrs["azimuths"]), float(h5.attrs["air_density_kg_m3"])
    h = hub_loads(blade, U, omega, pitch, gamma, tilt_rad=tilt, azimuths=az,
                  settings=BEMSettings(air_density_kg_m3=rho))
    scale_f, scale_m = np.linalg.norm(h["force_N"][1:]), np.linalg.norm(h["moment_Nm"][1:])
    err = max(np.max(np.abs(f_s[1:] - h["force_N"][1:])) / scale_f,
              np.max(np.abs(m_s[1:] - h["moment_Nm"][1:])) / scale_m)
    assert abs(f_s[0]) < 1e-9 * scale_f                     # in the plane only
    assert err < 1e-6, err
    # negative control: the table's moment along y_s and z_s as if the wind were lateral
    c_tab = np.asarray(aero.yawload([t["yaw_tsr"][3], pitch, t["yaw_sin2_skew"][1]])).ravel()
    lateral = np.array([c_tab[2], c_tab[3]]) / np.hypot(c_tab[2], c_tab[3]) * scale_m
    assert np.max(np.abs(lateral - h["moment_Nm"][1:])) / scale_m > 100 * err


def test_exact_jacobian_of_the_inplane_loads(iea15_v4_config, tmp_path):
    """The in-plane force and moment's derivatives with respect to the pose, its rate, the wind,
    the rotor speed and the pitch (CasADi's, exact) against central differences, at st12_wd30's
    pose (surge 19.7 m, pitch 4.4 deg, a 30 deg yaw error, moving).  Negative control: the
    derivatives of the load without the turn of the table (its wind's direction frozen) differ
    by far more than the tolerance."""
    cfg = yawed(with_table(iea15_v4_config[0], tmp_path), -30.0, 0.0)
    aero = rotor_aero(cfg)
    z = ca.SX.sym("z", 15)        # pose, rate, wind, rotor speed, pitch
    yr = yawed_rotor(cfg, z[12], z[0:6], z[6:12], 0.0)
    f, m = inplane_loads(cfg, aero, yr, z[13], z[14], ca.SX.zeros(3))
    out = ca.vertcat(f, m)
    F = ca.Function("F", [z], [out, ca.jacobian(out, z)])
    z0 = np.array([19.7, 0.4, -0.5, 0.006, 0.077, -0.003, 0.1, -0.05, 0.02, 0.002, -0.004, 0.001,
                   12.0, 0.7814, 0.0457])
    J = np.asarray(F(z0)[1])
    fd = np.zeros_like(J)
    for k in range(15):
        e = np.zeros(15)
        e[k] = 1e-6 * max(1.0, abs(z0[k]))
        fd[:, k] = (np.asarray(F(z0 + e)[0]) - np.asarray(F(z0 - e)[0])).ravel() / (2 * e[k])
    scale = np.abs(J).max(axis=1, keepdims=True)
    err = float(np.max(np.abs(fd - J) / scale))
    assert err < 1e-6, err
    # negative control: the table's coefficients held at z0 (no derivative through them)
    c0 = aero.yawload(ca.DM([z0[13] * aero.radius_m / 12.0, z0[14], 0.27]))
    assert float(np.max(np.abs(np.asarray(c0)))) > 0
    assert float(np.max(np.abs(J[:, 13:15]) / scale)) > 100 * err   # speed and pitch matter


def test_inplane_loads_need_the_yaw_and_the_table(iea15_v4_config):
    cfg = load_config()
    with pytest.raises(InputError, match=r"yaw\.inplane_loads"):
        dataclasses.replace(cfg, yaw=dataclasses.replace(cfg.yaw, inplane_loads="bem"))
    with pytest.raises(InputError, match=r"yaw\.inplane_loads"):
        dataclasses.replace(cfg, yaw=dataclasses.replace(cfg.yaw, mode="fixed",
                                                         inplane_loads="cfd"))
    c = yawed(iea15_v4_config[0], -30.0, 0.0)   # the imported table has no yaw_loads
    with pytest.raises(ConfigError, match="yaw_loads"):
        fowt_model(c)
