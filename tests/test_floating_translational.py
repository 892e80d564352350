"""ROSCO's translational floating feedback (``Fl_Mode = 1``, ``[controller]
floating_feedback_signal = "translational"``): its measurement, the nacelle's fore-aft velocity
(fowtfd/models/nacelle.py), held against finite differences of the tower top's position and
against OpenFAST's own kinematics (its yaw-bearing acceleration ``YawBrTAxp``, which ROSCO
integrates, on the reference run h16_s1); the tuner's linear closed loop with it against
``linearize(closed_loop=True)``; the importer's ``Fl_Mode``."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import casadi as ca
import h5py
import numpy as np
import pytest
from scipy import signal

from fowtfd.config import load_config
from fowtfd.control.plant import closed_loop, design_of, operating_models
from fowtfd.errors import ConfigError
from fowtfd.linearize import linearize
from fowtfd.models.kinematics import rotation_matrix, transform_point
from fowtfd.models.nacelle import floating_measurement

OPENFAST = Path(__file__).parent / "data" / "openfast"
#: ElastoDyn TowerHt of the VolturnUS-S deck (IEA-15-240-RWT-UMaineSemi_ElastoDyn.dat): the yaw
#: bearing, where YawBrTAxp is measured
TOWER_HT_M = 144.386


def _translational(config, gain=0.05):
    c = dataclasses.replace(config.controller, floating_feedback_gain_s=(gain,),
                            floating_feedback_signal="translational")
    return dataclasses.replace(config, controller=c)


def _rigid_measurement(config):
    cfg = _translational(config)
    pose, rate = ca.SX.sym("pose", 6), ca.SX.sym("rate", 6)
    v = floating_measurement(cfg, None, pose, rate, ca.SX(0, 1), ca.SX(0, 1))
    return ca.Function("v", [pose, rate], [v])


def test_rigid_measurement_is_the_tower_tops_velocity_along_the_nacelle(config):
    """At any pose and rate the measurement is the tower top's velocity (central differences of
    its position, step 1e-6 s, along the pose's rate) on the nacelle's x axis (1e-7 of it); for
    roll = yaw = 0 the closed form ``cos(theta) x' - sin(theta) z' + h theta'``; the negative
    control: the platform's own velocity along x misses by the tower's lever arm."""
    f = _rigid_measurement(config)
    h = config.platform.tower_top_height_m
    top = ca.DM([0.0, 0.0, h])
    rng = np.random.default_rng(7)
    for _ in range(5):
        pose = rng.normal(0, [5, 5, 1, 0.05, 0.08, 0.1])
        rate = rng.normal(0, [1, 1, 0.3, 0.02, 0.03, 0.02])
        dt = 1e-6
        p1 = np.asarray(transform_point(ca.DM(pose + dt * rate), top)).ravel()
        p0 = np.asarray(transform_point(ca.DM(pose - dt * rate), top)).ravel()
        ex = np.asarray(rotation_matrix(*pose[3:])[:, 0]).ravel()
        ref = ex @ (p1 - p0) / (2 * dt)
        got = float(f(pose, rate))
        assert got == pytest.approx(ref, rel=1e-7, abs=1e-9)
        assert abs(rate[0] - ref) > 0.05 * abs(h * rate[4])
    pose, rate = np.array([3.0, 0, -0.4, 0, 0.07, 0]), np.array([0.5, 0, 0.2, 0, 0.01, 0])
    closed = np.cos(0.07) * 0.5 - np.sin(0.07) * 0.2 + h * 0.01
    assert float(f(pose, rate)) == pytest.approx(closed, rel=1e-12)


def test_the_measurement_is_what_openfast_integrates():
    """OpenFAST h16_s1 (16 m/s class B, the VolturnUS-S with its flexible tower): ROSCO's
    ``Fl_Mode = 1`` integrates ``YawBrTAxp``; fowtfd's rigid measurement on OpenFAST's own platform
    motion (pose and pose rates differentiated from its channels) plus the tower top's
    deflection rate (``TTDspFA``) is that integral, both band-passed 0.02-0.4 Hz: error std
    within 3 % of the velocity's (measured 1.4 %); the negative control, the platform's own
    velocity instead, misses by more than half."""
    base = load_config()
    cfg = dataclasses.replace(base, platform=dataclasses.replace(
        base.platform, tower_top_height_m=TOWER_HT_M))
    f = _rigid_measurement(cfg)
    with h5py.File(OPENFAST / "h16_s1.h5") as h5:
        t = h5["time"][:]
        ch = {k: h5["channels"][k][:].astype(float) for k in (
            "PtfmSurge", "PtfmSway", "PtfmHeave", "PtfmRoll", "PtfmPitch", "PtfmYaw",
            "YawBrTAxp", "TTDspFA")}
    dt = float(t[1] - t[0])
    pose = np.vstack([ch["PtfmSurge"], ch["PtfmSway"], ch["PtfmHeave"],
                      *(np.radians(ch[k]) for k in ("PtfmRoll", "PtfmPitch", "PtfmYaw"))])
    rate = np.gradient(pose, dt, axis=1)
    v = np.asarray(f.map(t.size)(pose, rate)).ravel() + np.gradient(ch["TTDspFA"], dt)
    b, a = signal.butter(2, [0.02, 0.4], btype="band", fs=1 / dt)
    keep = t > 100.0
    ref = signal.filtfilt(b, a, (np.cumsum(ch["YawBrTAxp"]) * dt)[keep])
    got = signal.filtfilt(b, a, v[keep])
    assert np.std(got - ref) < 0.03 * np.std(ref)
    platform_only = signal.filtfilt(b, a, (rate[0] + np.gradient(ch["TTDspFA"], dt))[keep])
    assert np.std(platform_only - ref) > 0.5 * np.std(ref)


def test_translational_closed_loop_is_fowtfds_closed_loop_linearization(config):
    """The tuner's closed loop with the translational signal (``OperatingModel.floating_row``,
    the exact Jacobian) = ``linearize(closed_loop=True)`` of the same configuration (eigenvalues
    to 1e-9) below and above rated; the negative control: the rotational design on the same
    models moves them by more than 1e-4."""
    cfg = _translational(config)
    d = design_of(cfg)
    for wind in (8.0, 16.0):
        m = operating_models(cfg, [wind])[0]
        assert m.floating_row is not None
        ref = np.sort_complex(np.linalg.eigvals(linearize(cfg, wind, closed_loop=True).A))
        got = np.sort_complex(np.linalg.eigvals(closed_loop(d, m).A))
        assert np.max(np.abs(got - ref)) < 1e-9
    rot = dataclasses.replace(d, floating_signal="rotational")
    got = np.sort_complex(np.linalg.eigvals(closed_loop(rot, m).A))
    assert np.max(np.abs(got - ref)) > 1e-4
    assert operating_models(config, [16.0])[0].floating_row is None
    with pytest.raises(ValueError, match="translational"):
        closed_loop(d, operating_models(config, [16.0])[0])


def test_translational_signal_with_a_yawed_nacelle_is_a_config_error(config):
    cfg = _translational(config)
    cfg = dataclasses.replace(cfg, yaw=dataclasses.replace(cfg.yaw, mode="fixed",
                                                           nacelle_yaw_deg=10.0))
    with pytest.raises(ConfigError, match="floating_feedback_signal"):
        linearize(cfg, 16.0, closed_loop=True)
