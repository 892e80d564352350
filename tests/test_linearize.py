"""The wave-excited linear model: assembly, exactness, fidelity against the plant, CLI, sweeps."""

import json
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import scipy.io
import scipy.signal as sig

import fowtfd
from fowtfd.errors import FowtfdError, InputError
from fowtfd.identify import identification_for
from fowtfd.linearize import linearize, sweep
from fowtfd.models.hydro.database import HydroDatabase, load_database
from fowtfd.models.simulate import Plant

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def lin16(config):
    return linearize(config, 16.0)


def test_structure_and_names(lin16):
    lin = lin16
    n = lin.n_states
    assert lin.A.shape == (n, n) and lin.B.shape == (n, 4) and lin.C.shape == (3, n)
    assert lin.input_names == ("blade_pitch", "wind_speed", "generator_torque",
                               "wave_elevation_preview")
    assert lin.output_names == ("rotor_speed", "surge", "pitch")
    assert lin.state_names[:13] == ("rotor_speed", "surge_rate", "sway_rate", "heave_rate",
                                    "roll_rate", "pitch_rate", "yaw_rate", "surge", "sway",
                                    "heave", "roll", "pitch", "yaw")
    r, w = lin.blocks["radiation"], lin.blocks["excitation"]
    ident = identification_for(load_database())
    np.testing.assert_array_equal(lin.A[r, r], ident.radiation.A)
    np.testing.assert_array_equal(lin.A[r, 1:7], ident.radiation.B)
    np.testing.assert_array_equal(lin.A[w, w], ident.excitation.A)
    assert np.all(lin.A[w, :w.start] == 0) and np.all(lin.A[r, 7:13] == 0)
    # C picks the states (the paper's unit-diagonal C), D = 0
    assert lin.C[0, 0] == 1 and lin.C[1, 7] == 1 and lin.C[2, 11] == 1
    assert np.count_nonzero(lin.C) == 3 and np.all(lin.D == 0)
    assert lin.delay_s == pytest.approx(ident.excitation.delay_s)
    sys_ = lin.to_statespace()
    np.testing.assert_allclose(np.sort_complex(sys_.poles()),
                               np.sort_complex(np.linalg.eigvals(lin.A)), rtol=1e-8, atol=1e-12)


def test_wave_response_matches_the_frequency_domain(config, lin16):
    """End-to-end check of the assembly and the identification: the linear model's response to
    the previewed elevation equals the frequency-domain solution of the same structural
    Jacobians with the database's exact K(w) and X(w): within 5 % over 0.5-1.2 rad/s (the
    paper's sea, Tp 7.42 s), 8 % at 0.4 rad/s.  At 0.4 rad/s the pitch response is off by
    6.7 %: the cost of making the radiation model passive (the non-passive 60-state model was
    within 3.8 % there); the identified excitation is looser still at 0.2-0.3 rad/s (10-13 %)
    and 1.5 rad/s (7 %), where the sea has little energy."""
    lin = lin16
    db = load_database()
    ident = identification_for(db)
    ns = 13
    A1 = lin.A[:ns, :ns]
    # B2 (memory load column) and B3 (wave load column): from the assembled blocks
    r, w = lin.blocks["radiation"], lin.blocks["excitation"]
    B2 = lin.A[:ns, r] @ np.linalg.pinv(ident.radiation.C)
    B3 = lin.A[:ns, w] @ np.linalg.pinv(ident.excitation.C)
    corr = ident.radiation.added_mass_inf_correction
    for om, tol in ((0.4, 0.08), (0.5, 0.05), (0.6, 0.05), (0.8, 0.05), (1.0, 0.05),
                    (1.2, 0.05)):
        k = lambda arr: np.array([[np.interp(om, db.omega, arr[:, i, j]) for j in range(6)]
                                  for i in range(6)])
        K = k(db.radiation_damping) + 1j * om * (k(db.added_mass) - db.added_mass_inf - corr)
        X = np.array([np.interp(om, db.omega, np.abs(db.excitation[:, j]))
                      * np.exp(1j * np.interp(om, db.omega,
                                              np.unwrap(np.angle(db.excitation[:, j]))))
                      for j in range(6)])
        S = np.zeros((6, ns))
        S[:, 1:7] = np.eye(6)
        x = np.linalg.solve(1j * om * np.eye(ns) - A1 - B2 @ K @ S, B3 @ X)
        exact = x[[0, 7, 11]] * np.exp(-1j * om * lin.delay_s)     # input is eta(t + t_d)
        H = lin.C @ np.linalg.solve(1j * om * np.eye(lin.n_states) - lin.A, lin.B[:, 3])
        for j, name in enumerate(lin.output_names):
            assert abs(H[j] - exact[j]) < tol * abs(exact[j]), (om, name)


def test_bad_inputs(config):
    with pytest.raises(InputError, match="wind_speed"):
        linearize(config, 3.0)
    db = load_database()
    other = HydroDatabase(omega=db.omega, added_mass=db.added_mass,
                          radiation_damping=db.radiation_damping,
                          added_mass_inf=db.added_mass_inf, excitation=1.01 * db.excitation,
                          hydrostatic_stiffness=db.hydrostatic_stiffness, rho=db.rho, g=db.g,
                          water_depth=db.water_depth,
                          displaced_volume_m3=db.displaced_volume_m3,
                          center_of_buoyancy=db.center_of_buoyancy)
    with pytest.raises(FowtfdError, match="another hydrodynamic database"):
        linearize(config, 16.0, db=other, ident=identification_for(db))
    with pytest.raises(InputError, match="outputs"):
        linearize(config, 16.0, outputs=("nonsense",))


# ----------------------------------------------------------------------------- fidelity
@pytest.fixture(scope="module")
def open_plant(config):
    return Plant(config, closed_loop=False)


def test_pitch_step_matches_the_plant(lin16, open_plant):
    """The same 0.5 deg blade-pitch step in the open-loop plant and the linear model: rotor
    speed, surge and pitch within 5 % of the plant's largest response."""
    lin, n, dt = lin16, 3000, 0.1
    step = np.where(np.arange(n) * dt >= 10, np.radians(0.5), 0.0)
    r = open_plant.run(wind=16.0, duration_s=n * dt, hs=0.0,
                       open_loop_inputs={"blade_pitch": lin.u_op[0] + step})
    u = np.zeros((n, 4))
    u[:, 0] = step
    y = lin.simulate(u, dt)
    for k, name in enumerate(lin.output_names):
        ynl = r.outputs[name] - lin.y_op[k]
        assert np.max(np.abs(y[:, k] - ynl)) < 0.05 * np.max(np.abs(ynl)), name


def _vaf(y, ref):
    return 100 * (1 - np.var(y - ref) / np.var(ref))


def test_small_waves_match_the_plant(lin16, open_plant):
    """Small irregular waves (Hs 0.5 m), open loop: the linear model fed with the previewed
    elevation.  Above 0.05 Hz (the wave response) VAF >= 98 % on every output; whole signal
    VAF >= 90 % (the slow surge, below 0.05 Hz, differs most: the 0.003 Hz surge mode)."""
    lin, n, dt = lin16, 3000, 0.1
    r = open_plant.run(wind=16.0, duration_s=n * dt, hs=0.5, tp=7.42, seed=3)
    u = np.zeros((n, 4))
    u[:, 3] = r.elevation_at(r.time + lin.delay_s)
    y = lin.simulate(u, dt)
    b, a = sig.butter(4, 0.05 / 5, "high")
    for k, name in enumerate(lin.output_names):
        ynl = r.outputs[name] - lin.y_op[k]
        assert _vaf(y[:, k], ynl) >= 90, name
        hp, hpn = sig.filtfilt(b, a, y[:, k]), sig.filtfilt(b, a, ynl)
        assert _vaf(hp[600:], hpn[600:]) >= 98, name


@pytest.mark.slow
def test_paper_scenario_vaf(config, lin16):
    """The paper's scenario (16 m/s, Hs 2.66 m, Tp 7.42 s, 1600 s, controller in the loop): the
    linear model fed with the plant's blade pitch, generator torque and the previewed
    elevation tracks rotor speed, surge and pitch with VAF >= 90 %."""
    lin, dt = lin16, 0.1
    r = Plant(config).run(wind=16.0, duration_s=1600.0, hs=2.66, tp=7.42, seed=1)
    n = r.samples
    u = np.zeros((n, 4))
    u[:, 0] = r.outputs["blade_pitch"] - lin.u_op[0]
    u[:, 2] = r.outputs["generator_torque"] - lin.u_op[2]
    u[:, 3] = r.elevation_at(r.time + lin.delay_s)
    y = lin.simulate(u, dt)
    for k, name in enumerate(lin.output_names):
        assert _vaf(y[:, k], r.outputs[name] - lin.y_op[k]) >= 90, name


# ----------------------------------------------------------------------------- CLI, sweep
def test_linearize_cli(tmp_path, capsys):
    from fowtfd.cli import main
    out, mat = tmp_path / "lin.h5", tmp_path / "lin.mat"
    assert main(["linearize", "--wind", "16", "--out", str(out), "--mat", str(mat), "--json"]) == 0
    js = json.loads(capsys.readouterr().out)
    for key in ("wind_speed_m_s", "states", "inputs", "outputs", "operating_point", "modes",
                "seconds"):
        assert key in js
    for key in ("rotor_speed_rpm", "blade_pitch_deg", "surge_m", "heave_m", "pitch_deg",
                "fairlead_tension_N"):
        assert key in js["operating_point"]
    names = {m["name"] for m in js["modes"]}
    assert {"surge", "heave", "pitch", "rotor"} <= names
    with h5py.File(out) as h:
        for key in ("A", "B", "C", "D", "x_op", "u_op", "y_op", "state_names", "input_names",
                    "output_names"):
            assert key in h
        assert h["A"].shape == (len(js["states"]),) * 2
    m = scipy.io.loadmat(mat)
    assert m["A"].shape == (len(js["states"]),) * 2
    assert fowtfd.linearize.LinearModel.from_hdf5(out).A.shape == m["A"].shape


def test_sweep_tracks_modes_and_keeps_finished_points(tmp_path, config):
    res = sweep(config, [10.0, 12.0, 14.0, 26.0])
    assert list(res.wind_speeds) == [10.0, 12.0, 14.0]
    assert len(res.failures) == 1 and res.failures[0]["wind_speed_m_s"] == 26.0
    assert {"surge", "heave", "pitch", "roll", "yaw", "rotor"} <= set(res.mode_names)
    k = res.mode_names.index("heave")
    # heave hardly depends on the wind: tracked, its frequency stays within 2 %
    f = res.frequency_hz[:, k]
    assert np.ptp(f) < 0.02 * f.mean()
    path = res.to_hdf5(tmp_path / "sw.h5")
    with h5py.File(path) as h:
        assert h["modes/frequency_hz"].shape == (3, len(res.mode_names))
        assert json.loads(h.attrs["failures"])[0]["wind_speed_m_s"] == 26.0
    # the Bode figure's response, every input at once in stacked solves, is C (jwI - A)^-1 B + D
    from fowtfd.linearize.sweep import _frequency_response
    from fowtfd.plots.sweep import plot_bode
    m, w = res.models[1], np.array([0.003, 0.1, 0.63, 2.9])
    H = _frequency_response(m, w, chunk=3)
    for k, ww in enumerate(w):
        ref = m.C @ np.linalg.solve(1j * ww * np.eye(m.n_states) - m.A, m.B) + m.D
        assert np.allclose(H[k], ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())
    assert plot_bode(res, tmp_path / "bode.png").stat().st_size > 10_000


def test_sweep_cli_bad_spec():
    proc = subprocess.run([sys.executable, "-m", "fowtfd.cli", "sweep", "--wind", "4:x", "--json"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "START:STOP:STEP" in proc.stderr


def test_example_study_runs():
    proc = subprocess.run([sys.executable, str(ROOT / "examples" / "pitch_bandwidth.py")],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    res = json.loads(proc.stdout)["results"]
    # the classic result: a pitch loop faster than the platform-pitch mode damps it negatively
    slow = np.mean([r["damping_ratio"] for r in res["0.10"]])
    fast = np.mean([r["damping_ratio"] for r in res["0.40"]])
    assert slow > 0.02 and fast < 0
