"""Wind direction and nacelle yaw (issue 28, part 1; fowtfd.models.rotor.yaw,
docs/wind_direction.md).

The oracles: MoorPy's mooring (tests/conftest.py) with the rotor's load written here from the
geometry (thrust along the yawed, tilted shaft at the yawed hub) for the mean offset; the rotor
table read directly for the cosine model; fowtfd's BEM resolved in azimuth with the in-plane
wind for the skewed-inflow model's error; central differences for the exact Jacobians; the
plant's own time series for the yaw controller's dead band."""

from __future__ import annotations

import dataclasses
import math
import re
import shutil
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from conftest import moorpy_forces, moorpy_system, with_mooring
from scipy.optimize import fsolve

from fowtfd.config import YawConfig, load_config
from fowtfd.errors import ConfigError, InputError
from fowtfd.importers.deck import read_fast
from fowtfd.importers.openfast import _Toml
from fowtfd.importers.yaw import import_yaw
from fowtfd.linearize import linearize
from fowtfd.models.fowt import POSE, fowt_model, rigid_body_function
from fowtfd.models.hydro.database import database_for
from fowtfd.models.kinematics import rotation_matrix
from fowtfd.models.platform import additional_loads, buoyancy_load, gravity_load
from fowtfd.models.rotor.aero import aero_loads, rotor_aero
from fowtfd.models.rotor.bem import bem
from fowtfd.models.rotor.blade import dtu10mw_blade
from fowtfd.models.rotor.operating import operating_point, rotor_model
from fowtfd.models.rotor.yaw import (
    bem_yawed,
    check_rigid,
    with_nacelle_yaw,
    yawed_rotor,
)
from fowtfd.models.simulate import Plant
from fowtfd.models.steady import steady_state
from fowtfd.models.tower_aero import tower_drag_load

WIND = 16.0


def yawed(cfg, direction, nacelle, mode="fixed", **ctrl):
    return dataclasses.replace(cfg, yaw=dataclasses.replace(
        cfg.yaw, mode=mode, wind_direction_deg=direction, nacelle_yaw_deg=nacelle, **ctrl))


@pytest.fixture(scope="module")
def cfg():
    return load_config()


def _state(model, seed=3):
    """A state off equilibrium (rates, angles; platform yaw 0), and open-loop inputs."""
    rng = np.random.default_rng(seed)
    x = np.zeros(model.nx)
    x[0] = 0.95
    x[1:7] = rng.normal(0, [0.3, 0.3, 0.1, 0.01, 0.01, 0.0])
    x[7:13] = [40.0, -3.0, -0.1, 0.01, 0.05, 0.0]
    return x, np.array([0.12, WIND, 1.0e5])


def test_default_is_off(cfg):
    assert cfg.yaw.mode == "off" and not cfg.yaw.on
    assert (cfg.yaw.wind_direction_deg, cfg.yaw.nacelle_yaw_deg) == (0.0, 0.0)


def test_zero_direction_and_yaw_reproduce_today(cfg):
    """mode fixed, wind along +x, nacelle 0, platform yaw 0: the same xdot and outputs as the
    model of today (mode off) to rounding; at wind 30 deg with the nacelle at -30 deg (yaw error
    0, the platform at rest and level) the rotor's speed derivative, thrust, torque and normal
    wind are today's too."""
    m0 = fowt_model(cfg)
    x, u = _state(m0)
    d, p = np.zeros(12), np.r_[np.ones(3), np.zeros(3)]
    xd0, y0 = (np.asarray(v).ravel() for v in m0.f(x, u, d, p))
    m1 = fowt_model(yawed(cfg, 0.0, 0.0))
    xd1, y1 = (np.asarray(v).ravel() for v in m1.f(x, u, d, p))
    np.testing.assert_allclose(xd1, xd0, rtol=1e-12, atol=1e-12 * np.abs(xd0).max())
    np.testing.assert_allclose(y1, y0, rtol=1e-12)
    x2 = x.copy()
    x2[1:7] = 0.0                                    # at rest: the hub's velocity is along x
    x2[10:12] = 0.0      # level: a tilted platform turns a yawed nacelle's heading (second order)
    xd0, y0 = (np.asarray(v).ravel() for v in m0.f(x2, u, d, p))
    m2 = fowt_model(yawed(cfg, 30.0, -30.0))
    xd2, y2 = (np.asarray(v).ravel() for v in m2.f(x2, u, d, p))
    for name in ("thrust", "aero_torque", "wind_relative"):
        k = m0.output_index(name)
        assert y2[k] == pytest.approx(y0[k], rel=1e-12), name
    assert xd2[0] == pytest.approx(xd0[0], rel=1e-12)


def _moorpy_equilibrium(cfg, model, steady, direction, nacelle_deg):
    """The pose where MoorPy's mooring balances gravity, buoyancy and the rotor's load written
    here: thrust ``T`` along ``R Rz(nacelle) [cos tilt, 0, -sin tilt]`` at ``R Rz(nacelle) p_hub``,
    the drivetrain's reaction ``tau Q_g`` about the shaft; ``T`` from the rotor table at the
    wind normal to the disc, the rotor's speed, pitch and torque at that wind's operating point."""
    db = database_for(cfg)
    ms, body = moorpy_system(cfg)
    tilt, psi_n = math.radians(cfg.rotor.tilt_deg), math.radians(nacelle_deg)
    chi = -math.radians(direction)                 # PropagationDir: positive towards -y
    aero = rotor_aero(cfg)
    tau = cfg.drivetrain.gearbox_ratio
    q = ca.SX.sym("q", 6)
    rest = gravity_load(model.budget, cfg.environment.gravity_m_s2, q) + buoyancy_load(db, q)
    extra = additional_loads(cfg, q, ca.SX.zeros(6))
    rest = rest if extra is None else rest + extra
    rest_f = ca.Function("rest", [q], [rest])

    def rotor_load(pose):
        c, s = math.cos(psi_n), math.sin(psi_n)
        Rn = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
        RR = np.asarray(rotation_matrix(*pose[3:6])) @ Rn
        e = RR @ [math.cos(tilt), 0.0, -math.sin(tilt)]
        hub = RR @ np.asarray(cfg.rotor.hub_position_body_m())
        eh = RR[:2, 0] / np.hypot(*RR[:2, 0])
        u_n = WIND * (eh[0] * math.cos(chi) + eh[1] * math.sin(chi))
        op = operating_point(cfg, u_n)
        T = float(aero_loads(aero, u_n, op.rotor_speed_rad_s, op.blade_pitch_rad)["thrust"])
        f = T * e
        return np.r_[f, np.cross(hub, f) + tau * op.generator_torque_Nm * e]

    def residual(pose):
        F = np.asarray(rest_f(pose)).ravel() + moorpy_forces(ms, body, pose) + rotor_load(pose)
        return F / [1e6, 1e6, 1e6, 1e8, 1e8, 1e8]
    return fsolve(residual, steady.x[POSE], xtol=1e-12)


@pytest.mark.parametrize("direction", [30.0])
def test_mean_offset_at_30deg_against_moorpy(cfg, direction):
    """Wind 30 deg (PropagationDir), nacelle aligned (the platform's mean yaw included): the
    offset follows the thrust's direction; the pose agrees with MoorPy's equilibrium under the
    same load to 1e-4 m and 1e-5 deg (measured 1.7e-7 m, 3e-8 deg: surge 73.03 m, sway
    -89.14 m, yaw -3.56 deg with the nacelle at -26.44 deg).  The fairleads 8.7 m below the
    surface (no line in air: MoorPy's line is one wet segment, tests/test_mooring_system.py).
    Negative control: today's model (thrust along x) is tens of metres away in sway."""
    c0 = yawed(with_mooring(cfg, fairlead_height_m=-8.7), direction, -direction)
    m0 = fowt_model(c0)
    s0 = steady_state(m0, WIND)
    # align the nacelle with the wind on the yawed platform (two passes: the yaw moves little)
    nac = -direction
    for _ in range(3):
        nac = -direction - math.degrees(s0.x[POSE][5])
        c = with_nacelle_yaw(c0, nac)
        m = fowt_model(c)
        s0 = steady_state(m, WIND)
    pose = s0.x[POSE]
    ref = _moorpy_equilibrium(c, m, s0, direction, nac)
    np.testing.assert_allclose(pose[:3], ref[:3], atol=1e-4)
    np.testing.assert_allclose(np.degrees(pose[3:]), np.degrees(ref[3:]), atol=1e-5)
    assert pose[1] < -40.0            # towards -y: the thrust's lateral component
    # negative control: the thrust along +x
    off = steady_state(fowt_model(dataclasses.replace(c0, yaw=cfg.yaw)), WIND).x[POSE]
    assert abs(off[1] - ref[1]) > 40.0


def test_thrust_follows_the_cosine_model(cfg):
    """At a held rotor speed and pitch, the model's thrust and torque at yaw error gamma are the
    table's at ``U cos(gamma)`` (the chosen model, to rounding); at a held tip-speed ratio the
    thrust is ``cos^2 gamma`` of the aligned rotor's, the power ``cos^3``."""
    aero = rotor_aero(cfg)
    m0 = fowt_model(cfg)
    x, u = _state(m0)
    x[1:7] = 0.0
    x[10:12] = 0.0                          # level: the nacelle's heading is its yaw
    d, p = np.zeros(12), np.r_[np.ones(3), np.zeros(3)]
    kT, kQ = m0.output_index("thrust"), m0.output_index("aero_torque")
    T0 = np.asarray(m0.f(x, u, d, p)[1]).ravel()
    for g in (5.0, 15.0, 30.0):
        m = fowt_model(yawed(cfg, 0.0, g))
        y = np.asarray(m.f(x, u, d, p)[1]).ravel()
        ref = aero_loads(aero, WIND * math.cos(math.radians(g)), x[0], u[0])
        assert y[kT] == pytest.approx(float(ref["thrust"]), rel=1e-12)
        assert y[kQ] == pytest.approx(float(ref["torque"]), rel=1e-12)
        c = math.cos(math.radians(g))
        held = x.copy()
        held[0] = x[0] * c                              # the same tip-speed ratio
        yh = np.asarray(m.f(held, u, d, p)[1]).ravel()
        assert yh[kT] / T0[kT] == pytest.approx(c**2, rel=1e-12)
        assert yh[kQ] * held[0] / (T0[kQ] * x[0]) == pytest.approx(c**3, rel=1e-12)


BEM_CASES = [(8.0, 10.0, 0.01, 0.01), (8.0, 30.0, 0.01, 0.025), (16.0, 10.0, 0.01, 0.01),
             (16.0, 20.0, 0.03, 0.05)]


def _bem_pair(cfg, wind, gamma_deg):
    blade = dtu10mw_blade(cfg.rotor)
    op = operating_point(cfg, wind)
    om, th, g = op.rotor_speed_rad_s, op.blade_pitch_rad, math.radians(gamma_deg)
    aligned = bem(blade, wind, om, th)
    resolved = bem_yawed(blade, wind, om, th, g)
    cosine = bem(blade, wind * math.cos(g), om, th)
    return aligned, resolved, cosine


@pytest.mark.parametrize("wind,gamma,tol_t,tol_q", BEM_CASES)
def test_cosine_model_against_azimuth_resolved_bem(cfg, wind, gamma, tol_t, tol_q):
    """The cosine model against fowtfd's BEM resolved in 24 azimuths with the in-plane wind (no
    skewed-wake correction), at the aligned operating point's speed and pitch held: the thrust
    and torque within the stated fractions of the aligned rotor's (measured: 8 m/s 30 deg
    0.29 % and 0.18 %; 16 m/s 20 deg 1.5 % and 0.4 %; before the BEM took the root's reversed
    in-plane flow past phi = pi/2, 0.7 / 2.2 % and 2.8 / 4.6 %)."""
    aligned, resolved, cosine = _bem_pair(cfg, wind, gamma)
    assert abs(cosine.thrust_N - resolved["thrust_N"]) / aligned.thrust_N < tol_t
    assert abs(cosine.torque_Nm - resolved["torque_Nm"]) / aligned.torque_Nm < tol_q
    # the in-plane wind matters: at 30 deg and 16 m/s it takes 5 % of the thrust more
    assert resolved["thrust_N"] < cosine.thrust_N


@pytest.mark.xfail(strict=True, reason="measured: above rated (16 m/s) at 30 deg the cosine "
                   "model's thrust is 3.3 % of the aligned rotor's above the azimuth-resolved "
                   "BEM's (0.603 against 0.570), its torque 1.0 % (0.483 against 0.474)")
def test_cosine_model_within_3_percent_at_30deg_above_rated(cfg):
    aligned, resolved, cosine = _bem_pair(cfg, 16.0, 30.0)
    assert abs(cosine.thrust_N - resolved["thrust_N"]) / aligned.thrust_N < 0.03


@pytest.fixture(scope="module")
def follow_plant(cfg):
    c = yawed(cfg, 30.0, -10.0, mode="follow")
    return c, Plant(c, chunk=100)


def test_yaw_controller_dead_band_in_the_plant(cfg, follow_plant):
    """The nacelle 16.7 deg off the wind (outside the 8 deg band): it yaws towards the wind at
    exactly 0.5 deg/s, and stops when the filtered error is back inside the band; the nacelle
    inside the band (2.6 deg off): it does not move."""
    c, plant = follow_plant
    i = plant.model.state_names.index("nacelle_yaw")
    r = plant.run(wind=WIND, duration_s=120.0)
    psi, ef = np.degrees(r.states[:, i]), np.degrees(r.states[:, i + 1])
    rate = np.diff(psi) / plant.dt
    moving = np.abs(ef[:-1]) > c.yaw.dead_band_deg + 0.1
    still = np.abs(ef[:-1]) < c.yaw.dead_band_deg - 0.1
    assert moving[:5].all() and still[-50:].all()
    np.testing.assert_allclose(rate[moving], -c.yaw.rate_deg_s, rtol=1e-9)
    np.testing.assert_allclose(rate[still], 0.0, atol=1e-12)
    assert psi[-1] < -19.0 and abs(ef[-1]) < c.yaw.dead_band_deg
    # inside the band from the start: the nacelle holds
    x0 = r.states[0].copy()
    x0[i] = math.radians(-24.0)
    x0[i + 1] = math.radians(-2.6)
    r2 = plant.run(wind=WIND, duration_s=60.0, x0=x0)
    assert np.ptp(r2.states[:, i]) == 0.0


def test_yaw_controller_rates(cfg):
    """The closed-loop model's yaw states' derivatives: 0 inside the band, +-rate outside, the
    filter (gamma - e_f) / tau."""
    c = yawed(cfg, 30.0, -30.0, mode="follow")
    m = fowt_model(c, closed_loop=True, yaw_control=True)
    s = steady_state(m, WIND)
    i = m.state_names.index("nacelle_yaw")
    for ef, want in ((7.9, 0.0), (8.1, 0.5), (-8.1, -0.5), (-7.9, 0.0)):
        x = s.x.copy()
        x[i + 1] = math.radians(ef)
        xd = np.asarray(m.f(x, s.u, np.zeros(12), s.p)[0]).ravel()
        assert math.degrees(xd[i]) == pytest.approx(want, abs=1e-12)
        gamma = s.x[i + 1]                   # the steady filter rests on the vane's error
        assert xd[i + 1] == pytest.approx((gamma - x[i + 1]) / c.yaw.filter_time_constant_s,
                                          rel=1e-9)
    # the open-loop (linear) model has no yaw states: the nacelle's yaw is a parameter
    assert "nacelle_yaw" not in fowt_model(c).state_names
    assert "nacelle_yaw" not in fowt_model(c, closed_loop=True).state_names


def test_exact_jacobian_against_finite_differences(cfg):
    """d xdot / d (x, u) of the yawed model (wind 30 deg, nacelle -20: a 10 deg yaw error) at
    its steady state, CasADi's against central differences (no Morison drag: its ``|v| v`` is
    not differentiable at rest, the same in today's model).  Negative control: the aligned
    model's Jacobian differs from it by far more than the tolerance."""
    m = fowt_model(yawed(cfg, 30.0, -20.0), drag=False)   # |v| v's kink at rest spoils FD
    s = steady_state(m, WIND)
    x, u, p = ca.MX.sym("x", m.nx), ca.MX.sym("u", 3), ca.DM(s.p)
    xd = m.f(x, u, ca.DM.zeros(12), p)[0]
    J = ca.Function("J", [x, u], [ca.jacobian(xd, ca.vertcat(x, u))])
    Jx = np.asarray(J(s.x, s.u))
    z0 = np.r_[s.x, s.u]
    h = np.r_[1e-6, [1e-4] * 6, [1e-3] * 3, [1e-6] * 3, 1e-6, 1e-4, 10.0] * 1.0
    fd = np.zeros_like(Jx)
    for k in range(len(z0)):
        e = np.zeros(len(z0))
        e[k] = h[k]
        fp = np.asarray(m.f((z0 + e)[:m.nx], (z0 + e)[m.nx:], np.zeros(12), s.p)[0]).ravel()
        fm = np.asarray(m.f((z0 - e)[:m.nx], (z0 - e)[m.nx:], np.zeros(12), s.p)[0]).ravel()
        fd[:, k] = (fp - fm) / (2 * h[k])
    scale = np.abs(Jx).max(axis=1, keepdims=True) + 1e-30
    err = float(np.max(np.abs(fd - Jx) / scale))
    assert err < 1e-5, err
    m0 = fowt_model(cfg, drag=False)
    s0 = steady_state(m0, WIND)
    J0 = np.asarray(ca.Function("J0", [x, u], [ca.jacobian(
        m0.f(x, u, ca.DM.zeros(12), ca.DM(s0.p))[0], ca.vertcat(x, u))])(s0.x, s0.u))
    assert float(np.max(np.abs(J0 - Jx) / scale)) > 100 * err


@pytest.mark.parametrize("changes,field,allowed", [
    ({"mode": "sideways"}, "yaw.mode", "'off', 'fixed' or 'follow'"),
    ({"mode": "fixed", "wind_direction_deg": 200.0}, "yaw.wind_direction_deg", "<= 180"),
    ({"mode": "fixed", "nacelle_yaw_deg": -181.0}, "yaw.nacelle_yaw_deg", ">= -180"),
    ({"wind_direction_deg": 30.0}, "yaw.wind_direction_deg", "0 when yaw.mode = 'off'"),
    ({"mode": "follow", "rate_deg_s": 0.0}, "yaw.rate_deg_s", "> 0"),
    ({"mode": "follow", "dead_band_deg": -1.0}, "yaw.dead_band_deg", ">= 0"),
    ({"mode": "follow", "filter_time_constant_s": float("nan")},
     "yaw.filter_time_constant_s", "a finite number"),
])
def test_bad_input_names_the_field(changes, field, allowed):
    with pytest.raises(InputError) as exc:
        YawConfig(**changes)
    assert exc.value.parameter == field
    assert allowed in str(exc.value)


def test_flexible_tower_refused(cfg):
    """The yawed rotor is built on the rigid tower and blades only: a flexible one is refused
    (control: the rigid one and the flexible one with the yaw off pass)."""
    with pytest.raises(ConfigError, match=r"\[tower\] and \[blades\]"):
        check_rigid(yawed(cfg, 30.0, -30.0), True)
    check_rigid(yawed(cfg, 30.0, -30.0), False)
    check_rigid(cfg, True)


def test_linear_model_at_a_wind_direction(cfg):
    """The paper's linear model (fowtfd.linearize) at wind 30 deg, nacelle -20 deg: built about
    the yawed steady state (its operating point's sway, the nacelle a parameter, no yaw
    state); control: today's linear model's operating point has the platform near the x axis."""
    c = yawed(cfg, 30.0, -20.0)
    lm = linearize(c, WIND)
    s = steady_state(fowt_model(c), WIND)
    assert lm.operating_point["sway_m"] == pytest.approx(float(s.x[POSE][1]), abs=1e-9)
    assert lm.operating_point["sway_m"] < -40.0
    assert not any(n.startswith(("nacelle", "yaw_error")) for n in lm.state_names)
    assert np.all(np.isfinite(lm.A))
    assert linearize(cfg, WIND).operating_point["sway_m"] > -10.0


def test_yawing_nacelle_gyroscopic_moment(cfg):
    """While the nacelle yaws (the filtered error outside the band) the platform feels the
    rotor's gyroscopic moment ``-(yaw rate e_z) x h``, ``h = (J_R + tau J_G) Omega e_shaft``: the
    platform's accelerations differ from the holding nacelle's (the same state, the error inside
    the band) by exactly the rigid body's response to that moment (control: nonzero)."""
    c = yawed(cfg, 30.0, -30.0, mode="follow")
    m = fowt_model(c, closed_loop=True, yaw_control=True)
    s = steady_state(m, WIND)
    i = m.state_names.index("nacelle_yaw")
    xs = []
    for ef in (7.9, 8.1):
        x = s.x.copy()
        x[i + 1] = math.radians(ef)
        xs.append(np.asarray(m.f(x, s.u, np.zeros(12), s.p)[0]).ravel())
    d_acc = xs[1][1:7] - xs[0][1:7]
    dt = rotor_model(c).drivetrain
    pose = s.x[POSE]
    e = np.asarray(yawed_rotor(c, WIND, pose, np.zeros(6), s.x[i])["e_shaft"]).ravel()
    h = (dt.rotor_inertia_kg_m2 + c.drivetrain.gearbox_ratio * dt.generator_inertia_hss_kg_m2) \
        * s.x[0] * e
    w = math.radians(c.yaw.rate_deg_s) * np.asarray(rotation_matrix(*pose[3:6]))[:, 2]
    rb = rigid_body_function(m.budget.rigid_body_mass_matrix(), m.added_mass_inf)
    dF = np.r_[np.zeros(3), -np.cross(w, h)]
    ref = np.asarray(rb(pose, np.zeros(6), dF)[0] - rb(pose, np.zeros(6), np.zeros(6))[0]).ravel()
    np.testing.assert_allclose(d_acc, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())
    assert np.abs(ref[3:5]).max() > 1e-5


DECK = Path(__file__).resolve().parent / "data" / "iea15mw_v4"
FST = "IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi.fst"


def _yaw_rows(fst: Path) -> dict:
    t = _Toml()
    import_yaw(read_fast(fst, "OpenFAST"), t, {}, [])
    return {k: v for k, v, _ in t.sections.get("yaw", [])}


def test_import_reads_nacyaw_and_propagationdir(tmp_path):
    """``fowtfd import openfast`` takes ElastoDyn's NacYaw and InflowWind's PropagationDir into
    [yaw] (mode fixed, the same signs); the shipped deck (both 0, its InflowWind file not in
    tests/data) imports with no [yaw] at all, as before."""
    assert _yaw_rows(DECK / FST) == {}
    shutil.copytree(DECK, tmp_path / "d")
    deck = tmp_path / "d" / FST
    ed = deck.parent / "IEA-15-240-RWT-UMaineSemi_ElastoDyn.dat"
    ed.write_text(re.sub(r"^\s*0\s+NacYaw", "        -30   NacYaw", ed.read_text(), flags=re.MULTILINE))
    assert _yaw_rows(deck) == {"mode": "fixed", "wind_direction_deg": 0.0,
                               "nacelle_yaw_deg": -30.0}
    ifw = tmp_path / "d" / "IEA-15-240-RWT" / "IEA-15-240-RWT_InflowFile.dat"
    shutil.copy(Path(__file__).parent / "data" / "inflowwind_propagationdir30.dat", ifw)
    assert _yaw_rows(deck) == {"mode": "fixed", "wind_direction_deg": 30.0,
                               "nacelle_yaw_deg": -30.0}


def test_tower_drag_follows_the_wind_direction(cfg):
    """The tower's drag (where configured) along the wind's direction: at rest, upright, the
    load at PropagationDir 30 is today's turned by -30 deg about z (force and moment); control:
    not today's unturned."""
    from test_tower_aero import _with_tower  # lazy: the VolturnUS-S tower table
    c0 = _with_tower(cfg)
    c30 = yawed(c0, 30.0, -30.0)
    q = ca.DM.zeros(6)
    f0 = np.asarray(ca.evalf(tower_drag_load(c0, WIND, q, q))).ravel()
    f30 = np.asarray(ca.evalf(tower_drag_load(c30, WIND, q, q))).ravel()
    a = math.radians(-30.0)
    Rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    np.testing.assert_allclose(f30, np.r_[Rz @ f0[:3], Rz @ f0[3:]], rtol=1e-12,
                               atol=1e-9 * np.abs(f0).max())
    assert np.abs(f30 - f0).max() > 0.1 * np.abs(f0).max()
