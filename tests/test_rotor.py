"""Rotor tables, interpolants, drivetrain, controller and steady operating points of the DTU 10MW."""

import dataclasses
import json
import math

import casadi as ca
import h5py
import numpy as np
import pytest

from fowtfd import ConfigError, InputError
from fowtfd.cli import main
from fowtfd.models.rotor import (aero_loads, bem, compute_tables, controller_ode,
                                 controller_steady_state, drivetrain,
                                 dtu10mw_blade, hub_relative_wind, load_tables, operating_point,
                                 operating_points, rotor_model, save_tables)
from fowtfd.models.rotor.tables import default_tables_path


@pytest.fixture(scope="module")
def model(config):
    return rotor_model(config)


def test_shipped_table_is_the_bem(config):
    """Spot checks: the shipped table holds exactly what the BEM gives at its grid points."""
    t = load_tables()
    blade = dtu10mw_blade(config.rotor)
    R = blade.tip_radius_m * math.cos(blade.cone_rad)
    assert t.rotor_radius_m == pytest.approx(R, rel=1e-12)
    for i, j in [(0, 0), (20, 8), (14, 40), (len(t.tsr) - 1, len(t.pitch_rad) - 1)]:
        loads = bem(blade, 10.0, t.tsr[i] * 10.0 / R, t.pitch_rad[j])
        assert t.cp[i, j] == pytest.approx(loads.cp, rel=1e-10, abs=1e-12)
        assert t.ct[i, j] == pytest.approx(loads.ct, rel=1e-10, abs=1e-12)
    np.testing.assert_allclose(t.cq, t.cp / t.tsr[:, None])
    assert json.loads(h5py.File(default_tables_path()).attrs["bem_settings"])["tip_loss"] is True


def test_table_roundtrip_and_errors(tmp_path, config):
    t = compute_tables(dtu10mw_blade(config.rotor), [6.0, 7.0, 8.0], np.radians([0.0, 5.0]))
    path = save_tables(tmp_path / "t.h5", t)
    back = load_tables(path)
    np.testing.assert_array_equal(back.cp, t.cp)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
    with pytest.raises(ConfigError, match="not found"):
        load_tables(tmp_path / "missing.h5")
    (tmp_path / "bad.h5").write_bytes(b"not hdf5")
    with pytest.raises(ConfigError, match="malformed"):
        load_tables(tmp_path / "bad.h5")
    with pytest.raises(InputError, match="tip_speed_ratio"):
        t.check_range(9.0, 0.0)
    with pytest.raises(InputError, match="blade_pitch_rad"):
        t.check_range(7.0, 0.2)


def test_interpolants_reproduce_the_table(model):
    t = model.aero.tables
    for i, j in [(3, 5), (20, 8), (40, 60)]:
        assert float(model.aero.cp([t.tsr[i], t.pitch_rad[j]])) == pytest.approx(t.cp[i, j], abs=1e-9)
        assert float(model.aero.ct([t.tsr[i], t.pitch_rad[j]])) == pytest.approx(t.ct[i, j], abs=1e-9)


@pytest.mark.parametrize("U, om, th", [(8.0, 0.70, 0.0), (16.0, 1.005, 0.2169), (24.0, 1.005, 0.38)])
def test_ad_derivatives_of_torque_and_thrust(model, U, om, th):
    x = ca.MX.sym("x", 3)
    loads = aero_loads(model.aero, x[0], x[1], x[2])
    y = ca.vertcat(loads["torque"], loads["thrust"])
    f = ca.Function("f", [x], [y])
    J = np.asarray(ca.Function("J", [x], [ca.jacobian(y, x)])([U, om, th]))
    x0 = np.array([U, om, th])
    h = np.array([1e-4, 1e-6, 1e-6])
    Jfd = np.column_stack([(np.asarray(f(x0 + e)) - np.asarray(f(x0 - e))).ravel() / (2 * e.max())
                           for e in np.diag(h)])
    np.testing.assert_allclose(J, Jfd, rtol=1e-5, atol=1e-6 * np.abs(J).max())
    if th > 0.1:                                           # above rated: feathering lowers torque
        assert J[0, 2] < 0


def test_16_m_s_against_hawcstab2(config):
    """Bak et al. 2013 (HAWCStab2): 9.6 rpm, 11.74 deg, 10.60 MW aero power, 832 kN thrust.
    Targets: pitch within 1 deg, thrust within 8 %."""
    op = operating_point(config, 16.0)
    assert op.region == 3
    assert op.rotor_speed_rad_s * 30 / math.pi == pytest.approx(9.6, rel=1e-9)
    assert abs(math.degrees(op.blade_pitch_rad) - 11.74) < 1.0
    assert op.thrust_N == pytest.approx(832e3, rel=0.08)
    assert op.electrical_power_W == pytest.approx(10e6, rel=1e-9)
    assert op.aero_power_W == pytest.approx(10e6 / 0.94, rel=1e-9)
    assert op.aero_torque_Nm == pytest.approx(50 * op.generator_torque_Nm, rel=1e-9)


def test_sweep_is_continuous_and_monotone(config):
    winds = np.arange(4.0, 25.0 + 1e-9, 0.1)
    ops = operating_points(config, winds)

    def columns(ops):
        return {"omega": np.array([o.rotor_speed_rad_s for o in ops]),
                "pitch": np.array([o.blade_pitch_rad for o in ops]),
                "thrust": np.array([o.thrust_N for o in ops]),
                "power": np.array([o.electrical_power_W for o in ops])}

    c = columns(ops)
    for key in ("omega", "power"):
        assert np.all(np.diff(c[key]) >= -1e-6 * np.abs(c[key]).max()), key
    # the pitch falls along the DTU minimum-pitch table up to 7 m/s, then never falls
    low = winds < 7.0 - 1e-9
    assert np.all(np.diff(c["pitch"][low]) < 0)
    assert np.all(np.diff(c["pitch"][~low]) >= -1e-6 * np.abs(c["pitch"]).max())
    # continuity: the largest step of the 0.1 m/s sweep shrinks when that step is refined 100x
    # (a jump would not).  At rated wind the steady pitch rises like a square root from the
    # torque peak (the maximum-Cp floor; tests/test_controller_rated.py), so it shrinks there too.
    rated_k = next(i for i, o in enumerate(ops) if o.region == 3) - 1
    for key, arr in c.items():
        steps = np.abs(np.diff(arr))
        k = int(np.argmax(steps))
        fine = columns(operating_points(config, np.linspace(winds[k], winds[k + 1], 101)))[key]
        assert np.abs(np.diff(fine)).max() < 0.2 * abs(arr[k + 1] - arr[k]), key
    fine = operating_points(config, np.linspace(winds[rated_k], winds[rated_k + 1], 201))
    jump = max(abs(b.blade_pitch_rad - a.blade_pitch_rad) for a, b in zip(fine, fine[1:]))
    assert jump < math.radians(2.0)
    model = rotor_model(config)
    th, om, u = ca.MX.sym("th"), ca.MX.sym("om"), ca.MX.sym("u")
    dq = ca.Function("dq", [u, om, th], [ca.jacobian(aero_loads(model.aero, u, om, th)["torque"], th)])
    for o in ops:
        if o.region == 3:                                   # stable branch of the pitch loop
            assert float(dq(o.wind_speed_m_s, o.rotor_speed_rad_s, o.blade_pitch_rad)) < 0
    k = int(np.argmax(c["thrust"]))
    assert 10.5 < ops[k].wind_speed_m_s < 12.5              # thrust peaks at rated wind
    held = [o for o in ops if o.region == 1]
    assert held and all(o.rotor_speed_rad_s * 30 / math.pi == pytest.approx(6.0, rel=1e-9)
                        for o in held)                       # the torque PI holds 6 rpm
    assert 7.0 < held[-1].wind_speed_m_s < 8.5               # until optimal tracking takes over
    rated = [o.wind_speed_m_s for o in ops if o.region == 3][0]
    assert 11.0 < rated < 12.0                              # DTU 10MW: rated at 11.4 m/s


def test_steady_state_is_an_equilibrium_of_rotor_and_controller(config, model):
    """The steady solve and the controller ODE agree: all derivatives vanish there."""
    J = model.drivetrain.total_inertia_kg_m2
    for U in (4.0, 5.0, 7.0, 9.0, 11.2, 16.0, 24.0):
        op = operating_point(config, U)
        x_c = ca.DM(controller_steady_state(model.design, op.rotor_speed_rad_s,
                                            op.blade_pitch_rad, 50 * op.generator_torque_Nm, U))
        dx, pitch, q_g = controller_ode(model.design, x_c, op.rotor_speed_rad_s, op.wind_speed_m_s)
        q = aero_loads(model.aero, U, op.rotor_speed_rad_s, pitch)["torque"]
        omega_dot = float((q - 50 * q_g) / J)
        assert abs(omega_dot) < 1e-9
        np.testing.assert_allclose(np.asarray(dx).ravel(), 0, atol=1e-9)
        assert float(pitch) == pytest.approx(op.blade_pitch_rad, abs=1e-12)


@pytest.mark.parametrize("U", [12.0, 13.0])   # K_p > 0 there (clipped at 0 from 16 m/s)
def test_closed_loop_poles_match_the_design(config, model, U):
    """Linearized rotor + filter + PI at an above-rated point: the slow pole pair has the design
    natural frequency and damping (the 0.4 Hz filter barely moves it)."""
    op = operating_point(config, U)
    x = ca.MX.sym("x", 6)     # Omega, filter (2), pitch and torque integrators, filtered wind
    dx_c, pitch, q_g = controller_ode(model.design, x[1:], x[0], U)
    q = aero_loads(model.aero, U, x[0], pitch)["torque"]
    f = ca.vertcat((q - 50 * q_g) / model.drivetrain.total_inertia_kg_m2, dx_c)
    x0 = [op.rotor_speed_rad_s, *controller_steady_state(
        model.design, op.rotor_speed_rad_s, op.blade_pitch_rad, 50 * op.generator_torque_Nm, U)]
    A = np.asarray(ca.Function("A", [x], [ca.jacobian(f, x)])(x0))
    assert np.all(A[4] == 0)                  # the torque integrator is frozen above rated
    # the wind filter is decoupled above rated (the minimum pitch is not active there)
    assert np.all(A[:5, 5] == 0) and A[5, 5] == pytest.approx(-1 / model.design.wind_filter_s)
    A = np.delete(np.delete(A, [4, 5], 0), [4, 5], 1)
    ev = np.linalg.eigvals(A)
    assert np.all(ev.real < 0)
    slow = ev[np.argmin(np.abs(ev))] if np.all(np.abs(ev.imag) < 1e-12) else \
        ev[np.argmin(np.where(np.abs(ev.imag) > 1e-9, np.abs(ev), np.inf))]
    wn = abs(slow)
    assert wn == pytest.approx(config.controller.pitch_natural_frequency_rad_s, rel=0.15)
    assert -slow.real / wn == pytest.approx(config.controller.pitch_damping_ratio, abs=0.12)


def test_drivetrain_from_blade_data(config):
    d = drivetrain(config)
    assert d.blade_mass_kg == pytest.approx(41.7e3, rel=5e-3)   # DTU 10MW data README: ~41.7 t
    assert d.total_inertia_kg_m2 == pytest.approx(d.rotor_inertia_kg_m2 + 50**2 * 1500.5)
    # a blade is a rod of 86 m with most mass inboard: between root and tip point-mass bounds
    assert d.blade_mass_kg * 2.8**2 < d.blade_inertia_kg_m2 < d.blade_mass_kg * 89.2**2 / 3


def test_hub_relative_wind(config):
    pose, rate = ca.MX.sym("p", 6), ca.MX.sym("r", 6)
    f = ca.Function("f", [pose, rate], [hub_relative_wind(config, 16.0, pose, rate)])
    assert float(f([0] * 6, [1.5, 0, 0, 0, 0, 0])) == pytest.approx(14.5)
    assert float(f([0] * 6, [0, 0, 0, 0, 0.01, 0])) == pytest.approx(16.0 - 0.01 * 119.0)
    assert float(f([0] * 6, [0, 0, 0.3, 0, 0, 0])) == pytest.approx(16.0)   # heave: no effect


def test_wind_out_of_range(config):
    for U in (3.9, 25.5, float("nan")):
        with pytest.raises(InputError, match="wind_speed_m_s"):
            operating_point(config, U)


def test_constant_power_setting(config):
    """The default is constant torque above rated (the DTU dll's constant 15 = 2); constant
    power has the same steady state and other dynamics."""
    assert config.controller.above_rated == "constant_torque"
    cfg = dataclasses.replace(config, controller=dataclasses.replace(
        config.controller, above_rated="constant_power"))
    a, b = operating_point(config, 16.0), operating_point(cfg, 16.0)
    assert a.blade_pitch_rad == pytest.approx(b.blade_pitch_rad, rel=1e-9)   # same steady state
    assert rotor_model(cfg).design.kp_s != rotor_model(config).design.kp_s   # other dynamics


def test_cli_operating_point(capsys):
    assert main(["operating-point", "--wind", "16", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    for key in ("wind_speed_m_s", "rotor_speed_rpm", "blade_pitch_deg", "generator_torque_Nm",
                "aero_torque_Nm", "aero_power_W", "electrical_power_W", "thrust_N"):
        assert key in d
    assert main(["operating-point", "--wind", "4:25:1", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert [o["wind_speed_m_s"] for o in d["operating_points"]] == list(range(4, 26))
    assert main(["operating-point", "--wind", "26", "--json"]) == 2
    assert "4.0, 25.0" in json.loads(capsys.readouterr().out)["error"]


@pytest.mark.parametrize("order", ["first_order", "second_order"])
def test_pitch_actuator_is_the_rosco_low_pass(config, order):
    """ROSCO's PA_Mode 1/2 (Controllers.f90 PitComAct): the controller's command-to-blade path
    linearized at 16 m/s is w/(s+w) or w^2/(s^2+2 zeta w s+w^2) (poles -w, or -zeta w +- i w
    sqrt(1-zeta^2)), the pitch in use at rest on the steady pitch, and the rest of the
    controller unchanged (the same command with the actuator off)."""
    from fowtfd.models.rotor.controller import ACTUATOR_STATES, controller_steady_state, n_states
    from fowtfd.models.rotor.operating import operating_point, rotor_model
    c = dataclasses.replace(config.controller, pitch_actuator=order,
                            pitch_actuator_corner_rad_s=1.5708, pitch_actuator_damping=0.707)
    cfg = dataclasses.replace(config, controller=c)
    d0, d = rotor_model(config).design, rotor_model(cfg).design
    k = {"first_order": 1, "second_order": 2}[order]
    assert n_states(d) == n_states(d0) + k
    op = operating_point(cfg, 16.0)
    x0 = controller_steady_state(d, op.rotor_speed_rad_s, op.blade_pitch_rad,
                                 op.generator_torque_Nm * d.gearbox_ratio, 16.0)
    xs = ca.SX.sym("x", n_states(d))
    dx, pitch, _ = controller_ode(d, xs, op.rotor_speed_rad_s, 16.0)
    f = ca.Function("f", [xs], [dx, pitch, ca.jacobian(dx, xs)])
    r, p, J = (np.asarray(v) for v in f(x0))
    np.testing.assert_allclose(r, 0.0, atol=1e-9)          # at rest, on the steady pitch
    assert float(p.item()) == pytest.approx(op.blade_pitch_rad, abs=1e-12)
    na = n_states(d) - k
    Ja = J[na:, na:]
    w, z = 1.5708, 0.707
    want = [-w] if k == 1 else [complex(-z * w, w * math.sqrt(1 - z * z)),
                                complex(-z * w, -w * math.sqrt(1 - z * z))]
    got = sorted(np.linalg.eigvals(Ja), key=lambda v: v.imag)
    np.testing.assert_allclose(got, sorted(want, key=lambda v: complex(v).imag), rtol=1e-12)
    from fowtfd.models.rotor.controller import optional_states
    assert optional_states(d)[-k:] == ACTUATOR_STATES[:k]
    # the actuator's input is the controller's command: d(top derivative)/d(pitch integrator)
    # is w^k times d(command)/d(x_i), which without the actuator is d(pitch)/d(x_i)
    xs0 = ca.SX.sym("x0", na)
    _, p_off, _ = controller_ode(d0, xs0, op.rotor_speed_rad_s, 16.0)
    g_off = float(np.asarray(ca.Function("g", [xs0], [ca.jacobian(p_off, xs0)])(x0[:na]))[0, 2])
    assert g_off == pytest.approx(1.0, rel=1e-12)
    assert J[-1, 2] == pytest.approx(w ** k * g_off, rel=1e-12)
