"""The tower's aerodynamic drag (fowtfd.models.tower_aero, AeroDyn's TwrAero) against a direct
numpy evaluation of AeroDyn's formula, written here from the AeroDyn manual (not the library's
code): the trapezoidal line load of ``rho Cd D |v_n| v_n / 2`` over the tower nodes, the wind at
each node by the power law, ``v_n`` the relative wind normal to the tower axis."""

from __future__ import annotations

import dataclasses

import casadi as ca
import numpy as np
import pytest

from fowtfd.config import load_config
from fowtfd.errors import InputError
from fowtfd.models.fowt import fowt_model
from fowtfd.models.steady import steady_state
from fowtfd.models.tower_aero import tower_drag_load

#: AeroDyn15 tower table of the VolturnUS-S deck (TwrElev, TwrDiam, TwrCd)
Z = (15.0, 28.0, 41.0, 54.0, 67.0, 80.0, 93.0, 106.0, 119.0, 132.0, 144.386)
D = (10.0,) * 10 + (6.5,)
CD = (0.5,) * 11


def _with_tower(cfg, z=Z, d=D, cd=CD):
    p = dataclasses.replace(cfg.platform, tower_drag_elevation_m=z, tower_drag_diameter_m=d,
                            tower_drag_coefficient=cd)
    return dataclasses.replace(cfg, platform=p)


def _rot(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = (np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch),
                              np.cos(yaw), np.sin(yaw))
    return (np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
            @ np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
            @ np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]]))


def _numpy_drag(cfg, wind, pose, vel_lin, omega):
    """AeroDyn's tower load by hand: trapezoid of the line load, node velocity v_O + omega x r."""
    z, d, cd = (np.array(v, float) for v in (Z, D, CD))
    R = _rot(*pose[3:])
    e_t = R[:, 2]
    z_hub = cfg.rotor.hub_position_body_m()[2]
    f_line, m_line = [], []
    for zk, dk, ck in zip(z, d, cd):
        r = R @ np.array([0.0, 0.0, zk])
        u = wind * ((pose[2] + r[2]) / z_hub) ** cfg.inflow.shear_exponent
        v = np.array([u, 0.0, 0.0]) - (vel_lin + np.cross(omega, r))
        vn = v - (v @ e_t) * e_t
        f = 0.5 * cfg.rotor.air_density_kg_m3 * ck * dk * np.linalg.norm(vn) * vn
        f_line.append(f)
        m_line.append(np.cross(r, f))
    return np.concatenate([np.trapezoid(np.array(f_line), z, axis=0),
                           np.trapezoid(np.array(m_line), z, axis=0)])


def _casadi_drag(cfg, wind, pose, rate):
    x, dx = ca.SX.sym("x", 6), ca.SX.sym("dx", 6)
    fn = ca.Function("twr", [x, dx], [tower_drag_load(cfg, wind, x, dx)])
    return np.asarray(fn(pose, rate)).ravel()


def test_tower_drag_at_rest_matches_the_quadrature():
    """Platform at rest, 16 m/s: 80.9 kN downwind and 6.82 MN m of pitch moment (the module
    docstring's numbers), to rounding."""
    cfg = _with_tower(load_config())
    got = _casadi_drag(cfg, 16.0, np.zeros(6), np.zeros(6))
    ref = _numpy_drag(cfg, 16.0, np.zeros(6), np.zeros(3), np.zeros(3))
    np.testing.assert_allclose(got, ref, rtol=1e-10, atol=1e-6)
    assert got[0] > 0 and got[4] > 0 and np.allclose(got[[1, 2, 3, 5]], 0.0, atol=1e-6)


def test_tower_drag_moving_and_tilted_matches_the_quadrature():
    """A tilted, yawed, moving platform: the node velocities (rate through the Tait-Bryan
    kinematics) and the normal projection on the tilted axis agree with the hand evaluation."""
    cfg = _with_tower(load_config())
    pose = np.array([3.0, -1.0, 0.5, 0.04, 0.07, 0.2])
    rate = np.array([0.6, -0.3, 0.1, 0.01, -0.02, 0.005])
    from fowtfd.models.kinematics import angular_velocity
    omega = np.asarray(angular_velocity(ca.DM(pose), ca.DM(rate)), float).ravel()
    got = _casadi_drag(cfg, 12.0, pose, rate)
    ref = _numpy_drag(cfg, 12.0, pose, rate[:3], omega)
    np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-6)


def test_tower_drag_moves_the_steady_state_by_its_moment():
    """The model with the tower table pitches further at 16 m/s than without it, by about the
    drag's moment over the pitch stiffness (drag's own surge force and its damping aside)."""
    base = load_config()
    s0 = steady_state(fowt_model(base, closed_loop=True), 16.0)
    s1 = steady_state(fowt_model(_with_tower(base), closed_loop=True), 16.0)
    i = fowt_model(base, closed_loop=True).state_names.index("pitch")
    j = fowt_model(base, closed_loop=True).state_names.index("surge")
    assert s1.x[i] > s0.x[i] and s1.x[j] > s0.x[j]
    assert 0.01 < (s1.x[i] - s0.x[i]) / s0.x[i] < 0.08        # ~4 % of the thrust's moment


@pytest.mark.parametrize("z,d,cd,match", [
    ((15.0,), (10.0,), (0.5,), "tower_drag_elevation_m"),
    ((15.0, 10.0), (10.0, 10.0), (0.5, 0.5), "tower_drag_elevation_m"),
    ((15.0, 30.0), (10.0,), (0.5, 0.5), "tower_drag_diameter_m"),
    ((15.0, 30.0), (10.0, 0.0), (0.5, 0.5), "tower_drag_diameter_m"),
    ((15.0, 30.0), (10.0, 8.0), (0.5, 9.0), "tower_drag_coefficient"),
])
def test_bad_tower_table_is_an_input_error(z, d, cd, match):
    with pytest.raises(InputError, match=match):
        _with_tower(load_config(), z, d, cd)
