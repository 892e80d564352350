"""The time-domain plant: waves, radiation convolution, equilibria, free decay, RAO, faults."""

import dataclasses
import json

import casadi as ca
import h5py
import numpy as np
import pytest

from fowtfd.errors import InputError
from fowtfd.models.hydro.database import load_database
from fowtfd.models.mooring import parse_fault
from fowtfd.models.platform import natural_periods_with_added_mass
from fowtfd.models.simulate import Plant, retardation_taps
from fowtfd.models.steady import steady_state
from fowtfd.models.waves import (band_energy_fraction, elevation_at, excitation_record, jonswap,
                                 wave_components)

PAPER_SEA = dict(hs=2.66, tp=7.42)


@pytest.fixture(scope="module")
def db():
    return load_database()


@pytest.fixture(scope="module")
def plant(config):
    return Plant(config)


@pytest.fixture(scope="module")
def parked(config):
    return Plant(config, aerodynamics=False, closed_loop=False)


@pytest.fixture(scope="module")
def parked_nodrag(config):
    return Plant(config, aerodynamics=False, closed_loop=False, drag=False)


# ----------------------------------------------------------------------------- waves
def test_jonswap_variance():
    w = np.linspace(1e-3, 30, 300001)
    for gamma in (1.0, 3.3, 5.0):
        m0 = np.trapezoid(jonswap(w, 2.66, 7.42, gamma), w)
        assert m0 == pytest.approx(2.66**2 / 16, rel=5e-3)   # the normalisation is approximate


def test_wave_record_statistics_and_elevation(db):
    band = (db.omega[0], db.omega[-1])
    waves = wave_components(2.66, 7.42, seed=4, record_s=4000.0, omega_band=band)
    eta, F = excitation_record(waves, db, 0.05)
    frac = band_energy_fraction(2.66, 7.42, 3.3, band)
    assert 0.97 < frac < 1.0
    assert np.std(eta) == pytest.approx(2.66 / 4 * np.sqrt(frac), rel=0.05)
    t = np.array([0.0, 17.35, 1234.5, 3999.95])
    assert np.allclose(elevation_at(waves, t), eta[np.rint(t / 0.05).astype(int)], atol=1e-9)
    # one component alone: the load is Re{X a e^{i(w t + phi)}} (WAMIT convention)
    one = dataclasses.replace(waves, omega=waves.omega[200:201], amplitude=np.array([1.0]),
                              phase=np.array([0.3]))
    eta1, F1 = excitation_record(one, db, 0.05)
    tt = np.arange(len(eta1)) * 0.05
    X = np.array([np.interp(one.omega[0], db.omega, np.abs(db.excitation[:, j]))
                  * np.exp(1j * np.interp(one.omega[0], db.omega,
                                          np.unwrap(np.angle(db.excitation[:, j]))))
                  for j in range(6)])
    ref = (np.exp(1j * (one.omega[0] * tt + 0.3))[:, None] * X[None]).real
    assert np.allclose(F1, ref, atol=1e-9 * np.abs(X).max())


def test_bad_sea_is_rejected(db):
    with pytest.raises(InputError, match="hs"):
        wave_components(-1.0, 7.42, seed=0, record_s=100.0, omega_band=(0.02, 2.3))
    with pytest.raises(InputError, match="gamma"):
        wave_components(2.0, 7.42, seed=0, record_s=100.0, omega_band=(0.02, 2.3), gamma=0.5)


# ----------------------------------------------------------------------------- radiation
def test_windowed_kernel_damping(db):
    """The plant's convolution taps reproduce B(w) in the wave band within 1.5 % of each
    diagonal's peak, add no significant damping at the slow modes' frequencies, and stay passive
    (Re K >= 0) below 0.3 rad/s."""
    dt = 0.1
    taps = retardation_taps(db, dt, 90.0)
    t = np.arange(taps.shape[0]) * dt
    w = np.linspace(0.3, 1.5, 25)
    Kw = np.einsum("wj,jab->wab", np.exp(-1j * np.outer(w, t)), taps)
    for i in range(6):
        B = np.interp(w, db.omega, db.radiation_damping[:, i, i])
        peak = db.radiation_damping[:, i, i].max()
        assert np.max(np.abs(Kw[:, i, i].real - B)) < 0.015 * peak, i
    wl = np.linspace(0.002, 0.3, 150)
    Kl = np.einsum("wj,jab->wab", np.exp(-1j * np.outer(wl, t)), taps)
    for i in (0, 1, 5):            # surge, sway, yaw: periods of 290-620 s
        peak = db.radiation_damping[:, i, i].max()
        assert np.max(np.abs(Kl[wl < 0.05, i, i].real)) < 1e-4 * peak
    eig = [np.linalg.eigvalsh(((k + k.conj().T) / 2).real).min() for k in Kl]
    scale = np.abs(db.radiation_damping).max()
    assert min(eig) > -1e-5 * scale


# ----------------------------------------------------------------------------- equilibria
def test_still_water_parked_stays_put(parked):
    s = steady_state(parked.model, None)
    r = parked.run(wind=0.0, duration_s=600.0, hs=0.0)
    pose = np.column_stack([r.outputs[d] for d in ("surge", "sway", "heave", "roll", "pitch",
                                                    "yaw")])
    assert np.max(np.abs(pose - s.pose())) < 1e-9
    assert r.status == "ok"


def test_steady_16_closed_loop_stays(plant, config):
    s = steady_state(plant.model, 16.0)
    r = plant.run(wind=16.0, duration_s=300.0, hs=0.0)
    X = r.states
    # exact equilibrium to the Newton tolerance of the steady solve (|xdot| ~ 1e-11)
    assert np.max(np.abs(X - s.x) / np.maximum(np.abs(s.x), 1.0)) < 1e-7
    assert r.outputs["rotor_speed"][-1] == pytest.approx(9.6 * np.pi / 30, rel=1e-9)


def _stiffness(plant):
    m = plant.model
    s = steady_state(m, None)
    pose = ca.MX.sym("pose", 6)
    xd = m.f(ca.vertcat(ca.DM(s.x[:7]), pose), s.u, ca.DM.zeros(12), s.p)[0]
    J = np.asarray(ca.Function("J", [pose], [ca.jacobian(xd[1:7], pose)])(s.x[7:13]))
    return s, -(m.budget.rigid_body_mass_matrix() + m.added_mass_inf) @ J


def _periods(t, y):
    y = y - np.mean(y[len(y) // 2:])
    z = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    tz = t[z] - y[z] * (t[z + 1] - t[z]) / (y[z + 1] - y[z])
    return np.diff(tz)


def test_free_decay_periods(parked):
    """Free decay from an offset: periods within 3 % of the small-motion natural periods of the
    model's mass, frequency-dependent added mass and exact (CasADi) stiffness, and decaying."""
    s, K = _stiffness(parked)
    ref = natural_periods_with_added_mass(parked.model.budget.rigid_body_mass_matrix(), K,
                                          parked.db)
    for dof, amp, dur in ((2, 2.0, 200.0), (4, np.radians(3), 300.0), (0, 10.0, 2000.0),
                          (5, np.radians(5), 1200.0)):
        x0 = s.x.copy()
        x0[7 + dof] += amp
        r = parked.run(wind=0.0, duration_s=dur, hs=0.0, x0=x0)
        name = parked.model.state_names[7 + dof]
        y = r.outputs[name]
        periods = _periods(r.time, y)
        assert len(periods) >= 2, name
        assert np.median(periods) == pytest.approx(ref[name], rel=0.03), name
        n3 = len(y) // 3
        assert np.ptp(y[-n3:]) < np.ptp(y[:n3]), name


def test_regular_wave_rao(parked_nodrag):
    """Regular waves (ramped in over 200 s): surge, heave and pitch amplitudes match the
    frequency-domain RAO of the database within 2 % (the convolution is the radiation model)."""
    pl = parked_nodrag
    s, K = _stiffness(pl)
    db, m = pl.db, pl.model
    M = m.budget.rigid_body_mass_matrix()
    interp = lambda arr, w: np.array([[np.interp(w, db.omega, arr[:, i, j]) for j in range(6)]
                                      for i in range(6)])
    for w in (0.3, 0.6):
        X = np.array([np.interp(w, db.omega, np.abs(db.excitation[:, j]))
                      * np.exp(1j * np.interp(w, db.omega, np.unwrap(np.angle(db.excitation[:, j]))))
                      for j in range(6)])
        Z = -w**2 * (M + interp(db.added_mass, w)) + 1j * w * interp(db.radiation_damping, w) + K
        xi = np.linalg.solve(Z, X)
        dur = 800.0
        nf = int(2 * pl.ns * dur / pl.dt) + 1
        tf = np.arange(nf) * pl.dt / (2 * pl.ns)
        ramp = 0.5 * (1 - np.cos(np.pi * np.clip(tf / 200, 0, 1)))
        r = pl.run(wind=0.0, duration_s=dur, wave_force=np.outer(np.exp(1j * w * tf) * ramp, X).real)
        sel = r.time >= 400
        basis = np.column_stack([np.cos(w * r.time[sel]), np.sin(w * r.time[sel]),
                                 np.ones(sel.sum())])
        for k, name in ((0, "surge"), (2, "heave"), (4, "pitch")):
            c = np.linalg.lstsq(basis, r.outputs[name][sel] - s.x[7 + k], rcond=None)[0]
            assert np.hypot(c[0], c[1]) == pytest.approx(abs(xi[k]), rel=0.02), (w, name)


# ----------------------------------------------------------------------------- numerics
def test_deterministic_and_seeded(plant):
    a = plant.run(wind=16.0, duration_s=100.0, seed=7, **PAPER_SEA)
    b = plant.run(wind=16.0, duration_s=100.0, seed=7, **PAPER_SEA)
    c = plant.run(wind=16.0, duration_s=100.0, seed=8, **PAPER_SEA)
    for k in a.outputs:
        assert np.array_equal(a.outputs[k], b.outputs[k]), k
    assert not np.array_equal(a.outputs["surge"], c.outputs["surge"])


def test_substep_convergence_and_linearized_mooring(config, plant):
    """2 RK4 substeps per 0.1 s against 4, and the step-linearized mooring against the catenary
    at every stage: both below 1e-3 of each output's standard deviation over 300 s."""
    fine = Plant(dataclasses.replace(config, plant=dataclasses.replace(config.plant, substeps=4)))
    stage = Plant(config, mooring_per_stage=True)
    runs = [p.run(wind=16.0, duration_s=300.0, seed=2, **PAPER_SEA) for p in (plant, fine, stage)]
    for k in ("rotor_speed", "surge", "heave", "pitch", "fairlead_tension_1"):
        ref = runs[0].outputs[k]
        for other in runs[1:]:
            assert np.max(np.abs(other.outputs[k] - ref)) < 1e-3 * np.std(ref), k


# ----------------------------------------------------------------------------- faults
def test_faults_run_through_and_move_the_platform(plant):
    """The paper's timing: faults at 1500 s, runs to 1600 s.  A parted line 1 (upwind) lets the
    platform drift downwind; its anchor dragged 150 m towards the platform does too, less.  At
    the 68 m mean offset line 2 (heading 300 deg) already lies slack (H = 0), so dragging its
    anchor 250 m changes no force: the run is the healthy one, exactly (case 4 of docs/observer.md)."""
    before = slice(14000, 15000)
    after = slice(15700, 16000)
    r0 = plant.run(wind=16.0, duration_s=1600.0, seed=5, **PAPER_SEA)
    r1 = plant.run(wind=16.0, duration_s=1600.0, seed=5, faults=(parse_fault("1:fairlead@1500"),),
                   **PAPER_SEA)
    assert r1.status == "ok"
    assert np.all(r1.outputs["fairlead_tension_1"][15000:] == 0)
    assert np.mean(r1.outputs["surge"][after]) > np.mean(r1.outputs["surge"][before]) + 5
    ra = plant.run(wind=16.0, duration_s=1600.0, seed=5,
                   faults=(parse_fault("1:anchor:150@1500"),), **PAPER_SEA)
    drift = np.mean(ra.outputs["surge"][after] - r0.outputs["surge"][after])
    assert 0.5 < drift < np.mean(r1.outputs["surge"][after] - r0.outputs["surge"][after])
    assert np.array_equal(ra.outputs["surge"][:15000], r0.outputs["surge"][:15000])
    r2 = plant.run(wind=16.0, duration_s=1600.0, seed=5,
                   faults=(parse_fault("2:anchor:250@1500"),), **PAPER_SEA)
    assert r2.status == "ok"
    for k in ("surge", "sway", "yaw", "fairlead_tension_2"):
        assert np.array_equal(r2.outputs[k], r0.outputs[k]), k


def test_bad_run_inputs(plant):
    with pytest.raises(InputError, match="duration"):
        plant.run(wind=16.0, duration_s=10.05)
    with pytest.raises(InputError, match="fault time"):
        plant.run(wind=16.0, duration_s=100.0, faults=(parse_fault("1:fairlead@150"),))
    with pytest.raises(InputError, match="wind"):
        plant.run(wind=np.ones(7), duration_s=100.0)


# ----------------------------------------------------------------------------- CLI and HDF5
def test_simulate_cli_json_and_layout(tmp_path, capsys, monkeypatch):
    from fowtfd.cli import main
    out = tmp_path / "sim.h5"
    rc = main(["simulate", "--duration", "50", "--seed", "3", "--fault", "3:anchor:100@20",
               "--out", str(out), "--json"])
    assert rc == 0
    text = capsys.readouterr().out
    js = json.loads(text)
    for k in ("seconds", "realtime_factor", "samples", "mean", "std"):
        assert k in js
    assert js["samples"] == 500
    with h5py.File(out) as h:
        assert h["time"].attrs["units"] == "s"
        for name in ("rotor_speed", "surge", "pitch", "fairlead_tension_1"):
            assert len(h["outputs"][name]) == 500 and "units" in h["outputs"][name].attrs
        for name in ("blade_pitch", "generator_torque", "wind_speed", "wave_elevation"):
            assert h["inputs"][name].attrs["units"]
        assert json.loads(h.attrs["faults"]) == ["3:anchor:100@20"]
        assert "omega" in h["waves"] and h.attrs["seed"] == 3
        # the wave components reproduce the stored elevation
        w, a, ph = (h["waves"][k][()] for k in ("omega", "amplitude", "phase"))
        t = h["time"][()]
        from fowtfd.models.simulate import wave_ramp
        eta = (np.cos(np.outer(t, w) + ph) @ a) * wave_ramp(t, h.attrs["wave_ramp_s"])
        assert np.allclose(eta, h["inputs"]["wave_elevation"][()], atol=1e-9)
    assert (tmp_path / "sim.png").exists()
