"""The imported VolturnUS-S deck's controller: ROSCO's floating feedback, its tower-top notch
and set-point smoother (against ROSCO's compiled controller), and a run of the imported model."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from fowtfd.errors import InputError


@pytest.fixture(scope="module")
def cfg(iea15_cfg):
    return iea15_cfg


def _closed_loop_modes(cfg, wind=16.0):
    """(period [s], damping ratio) of the oscillatory modes of the closed-loop plant's exact
    Jacobian at the steady state of ``wind`` (radiation memory at zero: the added mass at infinite
    frequency; the full ``linearize --closed-loop`` needs the identification's fit, and gives the
    same platform-pitch mode: 32.7 s, zeta -0.031, docs/import_openfast.md)."""
    import casadi as ca

    from fowtfd.models.fowt import fowt_model
    from fowtfd.models.steady import steady_state

    m = fowt_model(cfg, closed_loop=True)
    ss = steady_state(m, wind)
    x, n = ca.MX.sym("x", m.nx), m.n_fault // 2
    f = m.f(x, ss.u, np.zeros(12), np.r_[np.ones(n), np.zeros(n)])[0]
    ev = np.linalg.eigvals(np.array(ca.Function("A", [x], [ca.jacobian(f, x)])(ss.x)))
    ev = ev[ev.imag > 1e-6]
    return m.nx, 2 * np.pi / ev.imag, -ev.real / np.abs(ev)


def test_floating_feedback_is_imported_and_damps_the_platform_pitch_mode(cfg):
    """ROSCO's Fl_Mode = 2 of the deck's DISCON.IN (Fl_Kp = -9.1984 s, F_FlCornerFreq 0.213 rad/s
    and 1.0, F_FlHighPassFreq 0.01042 rad/s) in the baseline controller: without it the closed loop
    at 16 m/s has a negatively damped platform-pitch / pitch-controller mode (32.5 s, zeta -0.030
    here); with it that mode is gone and nothing below 100 s is unstable (1e-3: the undamped sway
    and roll modes, -0.0004 here, +0.0012 with the radiation damping).  The surge mode (109 s,
    zeta -0.020 with, -0.018 without) is the loop's negative aerodynamic damping of surge, which the
    rotational feedback does not address (in the plant AddBQuad bounds it)."""
    c = cfg.controller
    assert c.floating_feedback_gain_s == (9.1984,) and c.floating_feedback_wind_m_s == ()
    assert (c.floating_feedback_lowpass_rad_s, c.floating_feedback_lowpass_damping,
            c.floating_feedback_highpass_rad_s) == (0.213, 1.0, 0.01042)
    off = dataclasses.replace(cfg, controller=dataclasses.replace(c, floating_feedback_gain_s=()))
    nx_off, T_off, z_off = _closed_loop_modes(off)
    nt = 2 * (cfg.tower.n_modes + cfg.blades.n_modes)                  # tower's, blades' (12)
    assert nx_off == 19 + nt                                           # 18 and the smoother's
    assert np.any((T_off > 25) & (T_off < 45) & (z_off < -0.02))       # the test can fail
    nx, T, z = _closed_loop_modes(cfg)
    assert nx == 24 + nt                                   # three filter states, a notch's two
    assert np.all(z[T < 100] > -1e-3), list(zip(T[z < 0], z[z < 0]))
    assert np.sum(z < -1e-3) == 1 and 100 < T[np.argmin(z)] < 120      # surge, named above


@pytest.mark.slow
def test_stochastic_drag_linearization_damps_the_imported_surge_mode(cfg):
    """The importer writes ``drag_linearization = "stochastic"`` (the deck has AddBQuad).  The
    closed-loop linear model at 16 m/s without it has the negatively damped slow surge mode
    (115 s, zeta -0.016) the plant does not have; with AddBQuad's equivalent damping for the
    paper's sea every oscillatory mode is damped (surge +0.029).  Slow only with a cold
    identification cache (the fit of the deck's database, ~60 s; then ~2 s)."""
    from fowtfd.linearize import linearize

    assert cfg.linearize.drag_linearization == "stochastic"
    text = (Path(cfg.source)).read_text()
    assert "AddBQuad is nonzero" in text.split("drag_linearization")[1].splitlines()[1]
    lin = {m: linearize(cfg, 16.0, closed_loop=True, drag_linearization=m)
           for m in ("none", "stochastic")}
    surge = {k: [m for m in v.modes() if m["name"] == "surge"][0] for k, v in lin.items()}
    assert 100 < 1 / surge["none"]["frequency_hz"] < 130
    assert surge["none"]["damping_ratio"] < -0.01 and surge["stochastic"]["damping_ratio"] > 0.02
    lam = np.linalg.eigvals(lin["stochastic"].A)
    assert np.all(lam[np.abs(lam.imag) > 1e-9].real < 0)
    rep = lin["stochastic"].meta["drag_linearization"]
    assert rep["terms"] == 6 and rep["iterations"] <= 10
    # B_eq[i, j] = sqrt(8/pi) sigma_j AddBQuad[i, j], column by column
    bq = np.array(cfg.platform.additional_quadratic_damping)
    sig = np.array([rep["rate_sigma"][d] for d in ("surge", "sway", "heave", "roll", "pitch",
                                                   "yaw")])
    assert rep["damping_diagonal"] == pytest.approx(math.sqrt(8 / math.pi) * sig * np.diag(bq),
                                                    rel=1e-3)


def test_floating_feedback_schedule_must_match_its_gains(cfg):
    with pytest.raises(InputError, match="floating_feedback_wind_m_s"):
        dataclasses.replace(cfg.controller, floating_feedback_gain_s=(9.0, 8.0),
                            floating_feedback_wind_m_s=(12.0,))


def _smoother(cfg, on: bool):
    return dataclasses.replace(cfg, controller=dataclasses.replace(cfg.controller,
                                                                   setpoint_smoothing=on))


def test_tower_top_notch_is_roscos_transfer_function(cfg):
    """The floating feedback's path from the platform pitch rate to the pitch command, from the
    controller's exact Jacobian at 16 m/s, against ROSCO's filters written out (F_FlCornerFreq's
    low-pass, F_FlHighPassFreq's high-pass, the F_TwrTopNotch notch, -Fl_Kp) to 1e-9."""
    import casadi as ca

    from fowtfd.models.rotor.controller import (
        controller_ode,
        controller_steady_state,
        n_states,
    )
    from fowtfd.models.rotor.operating import operating_point, rotor_model

    d, op = rotor_model(cfg).design, operating_point(cfg, 16.0)
    x, r = ca.SX.sym("x", n_states(d)), ca.SX.sym("r")
    dx, pitch, _ = controller_ode(d, x, op.rotor_speed_rad_s, op.wind_speed_m_s, r)
    x0 = controller_steady_state(d, op.rotor_speed_rad_s, op.blade_pitch_rad,
                                 op.generator_torque_Nm * d.gearbox_ratio, op.wind_speed_m_s)
    A, B, C, D = (np.array(ca.Function("j", [x, r], [m])(x0, 0.0)) for m in (
        ca.jacobian(dx, x), ca.jacobian(dx, r), ca.jacobian(pitch, x), ca.jacobian(pitch, r)))
    wl, zl, wh = 0.213, 1.0, 0.01042
    wn, bn, bd = 3.355, 0.0, 0.25
    for w in (0.05, 0.2, 1.0, 3.355, 10.0):
        s = 1j * w
        g = (C @ np.linalg.solve(s * np.eye(len(x0)) - A, B) + D)[0, 0]
        lp_hp = 9.1984 * wl**2 / (s**2 + 2 * zl * wl * s + wl**2) * s / (s + wh)
        notch = (s**2 + 2 * bn * wn * s + wn**2) / (s**2 + 2 * bd * wn * s + wn**2)
        assert abs(g - lp_hp * notch) < 1e-9 * abs(lp_hp), (w, g, lp_hp * notch)
    # the phase it costs at 0.2 rad/s (the platform pitch) and 1 rad/s (waves)
    phase = [np.degrees(np.angle((wn**2 - w**2) / (wn**2 - w**2 + 2j * bd * wn * w)))
             for w in (0.2, 1.0)]
    assert phase == pytest.approx([-1.71, -9.29], abs=0.01)


def test_setpoint_smoother_against_roscos_compiled_controller(cfg):
    """fowtfd's speed-reference shift and its filter on the inputs ROSCO's own smoother read in a
    run of ROSCO 2.10.6's compiled controller (tests/data/rosco_smoother: pitch, minimum pitch,
    power, speed and ROSCO's SS_DelOmegaF over a 9-13-9 m/s ramp), discretised as ROSCO does
    (bilinear, 0.1 s): within 2e-6 rad/s of ROSCO's (its log's 7 digits; the shift reaches
    0.18 rad/s)."""
    from fowtfd.models.rotor.controller import setpoint_shift
    from fowtfd.models.rotor.operating import rotor_model

    d = rotor_model(cfg).design
    ref = np.loadtxt(Path(__file__).parent / "data" / "rosco_smoother" / "smoother_reference.csv",
                     delimiter=",")
    _, pitch, pmin, power, speed, rosco = ref.T
    # at step k ROSCO's smoother reads that step's pitch (its previous command) and the previous
    # step's minimum pitch and power (set after it)
    torque = power / (d.generator_efficiency * speed)
    u = np.array([float(setpoint_shift(d, *a)) for a in zip(pitch[1:], pmin[:-1], torque[:-1],
                                                            speed[:-1])])
    wd = d.smoother_corner_rad_s * 0.1
    s = [rosco[1]]
    for k in range(1, len(u)):
        s.append(((2 - wd) * s[-1] + wd * (u[k] + u[k - 1])) / (2 + wd))
    assert rosco.max() > 0.17 and rosco.min() < 0                      # both of its signs
    assert np.max(np.abs(np.array(s) - rosco[1:])) < 2e-6


@pytest.mark.parametrize("blades", [
    "rigid",
    pytest.param("flexible", marks=pytest.mark.xfail(strict=True, reason=(
        "measured 5.5 s with the blades' collective flap and edge modes (--flexible-blades): "
        "1.3 s of it as with the blades rigid, 4.4 s at 57-61 s on the 13 m/s plateau, where the "
        "rotor speed dips below rated while the pitch is still off its minimum (the pitch loop "
        "with the blades' above-rated thrust participation, which the ideal rotor's weights "
        "overestimate: docs/blades.md); without the smoother 36.0 s")))])
def test_setpoint_smoother_separates_torque_and_pitch_across_rated(cfg, blades):
    """A 9 -> 13 -> 9 m/s wind ramp in fowtfd's plant: with ROSCO's smoother (the deck's SS_Mode 1)
    the pitch is above its minimum (by > 0.1 deg) while the torque is below 99 % of rated for
    1.4 s (the filter's lag as the wind falls; measured with the blades rigid 1.3 s); without it
    for 37 s (the torque dips to 89 % with the pitch 3 deg above its minimum)."""
    import casadi as ca

    if blades == "flexible":                   # the importer leaves them off (docs/blades.md)
        cfg = dataclasses.replace(cfg, blades=dataclasses.replace(cfg.blades, flap_modes=1,
                                                                  edge_modes=1))

    from fowtfd.models.rotor.controller import min_pitch
    from fowtfd.models.rotor.operating import rotor_model
    from fowtfd.models.simulate import Plant
    from fowtfd.models.steady import steady_state

    overlap = {}
    for on in (True, False):
        c = _smoother(cfg, on)
        plant, d = Plant(c), rotor_model(c).design
        t = np.arange(2000) * plant.dt
        wind = 9.0 + 4.0 * (np.clip((t - 10) / 20, 0, 1) - np.clip((t - 110) / 20, 0, 1))
        res = plant.run(wind=wind, duration_s=len(t) * plant.dt, hs=0.0, seed=1,
                        x0=steady_state(plant.model, 9.0).x)
        assert res.status == "ok"
        u_f = res.states[:, res.state_names.index("wind_filtered")]
        U = ca.MX.sym("U")
        floor = np.asarray(ca.Function("m", [U], [min_pitch(d, U)]).map(len(t))(u_f[None])).ravel()
        q = res.outputs["generator_torque"] * d.gearbox_ratio
        both = (res.outputs["blade_pitch"] > floor + np.radians(0.1)) & \
            (q < 0.99 * d.rated_torque_Nm)
        overlap[on] = both.sum() * plant.dt
    assert overlap[True] < 3.0 and overlap[False] > 20.0, overlap


def test_setpoint_smoother_moves_no_steady_state_and_no_mode(cfg):
    """The closed loop's steady state with the smoother is the one without (rotor speed, pitch,
    torque, pose: bit for bit), its state at rest (|x'| < 1e-9) on the shift of the operating
    point (> 0 above rated: 0.047 rad/s at 12 m/s; < 0 below), and the exact Jacobian is the one
    without, bordered by the smoother's row: its eigenvalues are those without plus
    -F_SSCornerFreq (the filter's 1.59 s time constant); no mode moves."""
    import casadi as ca

    from fowtfd.models.fowt import fowt_model
    from fowtfd.models.steady import steady_state

    for wind, sign in ((8.0, -1), (12.0, 1), (16.0, 1)):
        jac = {}
        for on in (True, False):
            m = fowt_model(_smoother(cfg, on), closed_loop=True)
            ss = steady_state(m, wind)
            p = np.r_[np.ones(3), np.zeros(3)]
            xd = np.asarray(m.f(ss.x, ss.u, np.zeros(12), p)[0]).ravel()
            assert np.max(np.abs(xd)) < 1e-9
            x = ca.MX.sym("x", m.nx)
            A = np.array(ca.Function("A", [x], [ca.jacobian(m.f(x, ss.u, np.zeros(12), p)[0],
                                                             x)])(ss.x))
            jac[on] = (A, ss)
        (A_on, ss_on), (A_off, ss_off) = jac[True], jac[False]
        assert np.array_equal(ss_on.x[:-1], ss_off.x) and np.array_equal(ss_on.u_open,
                                                                            ss_off.u_open)
        assert np.sign(ss_on.x[-1]) == sign
        # block triangular: the loop without the smoother, which reads but does not feed back
        assert np.array_equal(A_on[:-1, :-1], A_off) and not np.any(A_on[:-1, -1])
        assert A_on[-1, -1] == pytest.approx(-0.6283, rel=1e-12)
        assert np.any(A_on[-1, :-1])                                   # it reads pitch, power


def test_simulate_on_the_imported_model(cfg):
    """The closed-loop plant on the VolturnUS-S stays at its steady state in calm water and wind."""
    from fowtfd.models.simulate import Plant

    res = Plant(cfg).run(wind=16.0, duration_s=30.0, hs=0.0, seed=1)
    assert res.status == "ok"
    surge = res.outputs["surge"]
    assert np.all(np.isfinite(surge))
    assert np.ptp(surge) < 0.05 and np.ptp(res.outputs["rotor_speed"]) < 1e-3


