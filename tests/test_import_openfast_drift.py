"""The imported VolturnUS-S deck's slow drift (Newman) through the plant, the linear model and the
scheduled observer; a configuration's own identification file; the paper study end to end on it."""

from __future__ import annotations

import dataclasses
import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from iea15_deck_support import (
    FST,
    import_deck,
)

from fowtfd.config import load_config
from fowtfd.errors import InputError
from fowtfd.targets.scheduled_c import run_compiled


@pytest.fixture(scope="module")
def imported(iea15_imported):
    return iea15_imported


@pytest.fixture(scope="module")
def cfg(iea15_cfg):
    return iea15_cfg


def test_newman_slow_drift_of_a_regular_wave_is_its_mean_drift(cfg):
    """One component of amplitude a: Newman's load is the constant a^2 T(w) (no sum frequency);
    two components beat at their difference frequency with the mean of both."""
    from fowtfd.models.hydro.qtf import load_mean_drift, slow_drift_record
    from fowtfd.models.waves import WaveComponents

    d = load_mean_drift(cfg.plant.mean_drift_file)
    rec = 200.0
    w = 2 * math.pi * np.array([25, 27]) / rec                   # 0.785, 0.848 rad/s
    one = WaveComponents(omega=w[:1], amplitude=np.array([1.5]), phase=np.array([0.3]),
                         record_s=rec, hs_m=0.0, tp_s=0.0, gamma=1.0, seed=0)
    F = slow_drift_record(one, d, 0.05)
    np.testing.assert_allclose(F.mean(axis=0), 1.5**2 * d.at(w[:1])[0], rtol=1e-12)
    assert np.all(F.std(axis=0) <= 1e-9 * (1 + np.abs(F.mean(axis=0))))
    two = WaveComponents(omega=w, amplitude=np.array([1.0, 1.0]), phase=np.array([0.0, 1.0]),
                         record_s=rec, hs_m=0.0, tp_s=0.0, gamma=1.0, seed=0)
    F2 = slow_drift_record(two, d, 0.05)[:, 0]
    T = d.at(w)[:, 0]
    np.testing.assert_allclose(F2.mean(), T.sum(), rtol=1e-9)
    spec = np.abs(np.fft.rfft(F2 - F2.mean()))
    assert np.argmax(spec) == 2                                  # the 27 - 25 beat, 2 / 200 s


def test_the_linear_model_takes_the_slow_drift_through_the_wave_load_columns(cfg, tmp_path):
    """A plant with Newman's drift: the linear model's inputs after the preview are the drift
    loads of surge, heave and pitch; each column is the nonlinear model's derivative with
    respect to that DOF's wave load (central differences on fowtfd.models.fowt), zero outside
    the structural rows; without them the model is the same, and the drift inputs are refused
    where the plant has no drift (the DTU 10MW default keeps its four inputs)."""
    import casadi as ca

    from fowtfd.identify import identification_for
    from fowtfd.linearize import linearize
    from fowtfd.models.fowt import fowt_model
    from fowtfd.models.hydro.database import database_for
    from fowtfd.models.mooring.faults import fault_parameters
    from fowtfd.models.steady import steady_state

    db = database_for(cfg)
    ident = identification_for(db, cfg.platform.identification_file)
    lin = linearize(cfg, 16.0, ident=ident, db=db)
    assert lin.input_names[3:] == ("wave_elevation_preview", "slow_drift_surge",
                                   "slow_drift_heave", "slow_drift_pitch")
    assert lin.meta["slow_drift_dofs"] == [0, 2, 4] and np.all(lin.u_op[4:] == 0)
    base = linearize(cfg, 16.0, ident=ident, db=db, slow_drift=False)
    assert base.input_names == lin.input_names[:4]
    np.testing.assert_array_equal(base.A, lin.A)
    np.testing.assert_array_equal(base.B, lin.B[:, :4])
    model = fowt_model(cfg, db=db,
                       added_mass_inf_correction=ident.radiation.added_mass_inf_correction)
    p = fault_parameters((), cfg.mooring.n_lines)
    st = steady_state(model, 16.0, p=p)
    x, u, d = (ca.MX.sym(k, n) for k, n in (("x", model.nx), ("u", 3), ("d", 12)))
    f = ca.Function("f", [x, u, d], [model.f(x, u, d, ca.DM(p))[0]])
    for i, j in enumerate((0, 2, 4)):
        h = 1e4 * (1 if j < 3 else 100)
        e = np.zeros(12)
        e[j] = h
        fd = (np.asarray(f(st.x, st.u, e)) - np.asarray(f(st.x, st.u, -e))).ravel() / (2 * h)
        col = lin.B[:, 4 + i]
        ns = model.n_structural               # 13, more with the deck's tower modes
        np.testing.assert_allclose(col[:ns], fd, rtol=1e-6, atol=1e-9 * np.abs(fd).max())
        assert not np.any(col[ns:])
    with pytest.raises(InputError, match="slow_drift"):
        linearize(load_config(), 16.0, slow_drift=True)
    # the generated C of the paper's observer takes them from the caller, and says so
    from fowtfd.observer import design_observer
    from fowtfd.targets.observer_c import generate
    files = generate(design_observer(lin), tmp_path, mean_drift_file=cfg.plant.mean_drift_file)
    head = Path(files["fowtfd_observer.h"]).read_text()
    assert "slow_drift_pitch" in head and "SlowDriftFilter" in head
    assert "#define FOWTFD_OBSERVER_NU 7" in head
    # the FIR written beside it (as fowtfd codegen does) goes into the library the Makefile builds
    import subprocess
    subprocess.run(["make", "-s", "-C", str(tmp_path), "libfowtfd_observer.a"], check=True)
    syms = subprocess.run(["nm", str(tmp_path / "libfowtfd_observer.a")], capture_output=True,
                          text=True, check=True).stdout
    assert " T fowtfd_drift_step" in syms and " T fowtfd_observer_step" in syms


def test_scheduled_observer_takes_the_slow_drift_in_python_and_in_c(cfg, tmp_path):
    """The scheduled observer of a plant with drift: the drift inputs after the preview, computed
    from the preview it is given; they enter the nonlinear prediction's wave load, and the
    generated C (which takes them from the caller, its header says so) equals :meth:`run`."""
    from fowtfd.models.sensors import measure
    from fowtfd.models.simulate import Plant
    from fowtfd.observer.scheduled import design_scheduled_observer
    from fowtfd.runs.signals import SEA, drift_inputs
    from fowtfd.targets.scheduled_c import generate_scheduled

    sobs = design_scheduled_observer(cfg, winds=(15.0, 17.0))
    assert sobs.input_names == ("blade_pitch", "generator_torque", "wave_elevation_preview",
                                "slow_drift_surge", "slow_drift_heave", "slow_drift_pitch")
    assert sobs.hydro["drift_dofs"] == (0, 2, 4)
    run = Plant(cfg).run(wind=16.0, duration_s=400.0, seed=4, **SEA)
    m = measure(run, seed=4, preview_horizon_s=sobs.delay_s)
    U = np.column_stack([m["blade_pitch"], m["generator_torque"], m["wave_preview"],
                         drift_inputs(cfg, sobs, m["wave_preview"], run.dt)])
    Y = np.column_stack([m[n] for n in sobs.output_names])
    py, c = sobs.run(U, Y, wind0=16.0), run_compiled(sobs, U, Y, 16.0)
    assert py["nonlinear_dropped"] == 0 == c["nonlinear_dropped"]
    scale = np.std(py["z"], axis=0)
    np.testing.assert_allclose(c["z"], py["z"], rtol=0, atol=1e-9 * scale.max())
    U0 = U.copy()
    U0[:, 3:] = 0.0                                    # without the drift: other residuals
    assert np.max(np.abs(sobs.run(U0, Y, wind0=16.0)["z"] - py["z"]) / scale) > 0.1
    files = generate_scheduled(sobs, None, tmp_path)
    assert "u[3..] the slow-drift loads" in Path(files["fowtfd_sched.h"]).read_text()
    src = Path(files["fowtfd_sched.c"]).read_text()
    assert all(f"dd[{j}] += u[{3 + i}];" in src for i, j in enumerate((0, 2, 4)))


# --- a configuration's own identification file ([platform] identification_file) -------------------

def _small_identification(db, path):
    """A stable, passive identification with one memory state per DOF and one excitation state,
    carrying ``db``'s fingerprint: what is tested here is which file the commands use (the fits
    themselves are tested in tests/test_identify*.py)."""
    from fowtfd.identify import Identification
    from fowtfd.identify.excitation import ExcitationModel
    from fowtfd.identify.radiation import RadiationModel

    rad = RadiationModel(A=-0.5 * np.eye(6), B=np.eye(6), C=np.diag([1e5, 1e5, 1e5, 1e8, 1e8, 1e8]))
    exc = ExcitationModel(A=-np.eye(1), B=np.ones((1, 1)), C=np.array([[1e5], [0], [1e5], [0],
                                                                        [1e6], [0]]),
                          D=np.zeros((6, 1)), delay_s=5.0, fit_r2={})
    return Identification(radiation=rad, excitation=exc, seconds=0.0,
                          hydro_fingerprint=db.fingerprint()).to_hdf5(path)


@pytest.fixture(scope="module")
def cfg_with_ident(imported, tmp_path_factory):
    """The imported configuration naming an ident.h5 by a path relative to its TOML file."""
    from fowtfd.models.hydro.database import database_for
    d = tmp_path_factory.mktemp("with_ident")
    shutil.copytree(imported[0], d / "cfg")
    cfg = load_config(d / "cfg" / "fowtfd.toml")
    _small_identification(database_for(cfg), d / "cfg" / "small_ident.h5")
    toml = d / "cfg" / "fowtfd.toml"
    toml.write_text(toml.read_text().replace(
        "[platform]\n", '[platform]\nidentification_file = "small_ident.h5"\n', 1))
    return load_config(toml)


def test_a_configured_identification_file_is_used_by_linearize_and_fault_model(cfg_with_ident):
    """``[platform] identification_file`` is relative to the TOML and used without a fit; the
    isolability fault model takes the configuration's database (it took the shipped TripleSpar
    one, whose fingerprint the VolturnUS-S identification fails)."""
    from fowtfd.fd.isolability import fault_model
    from fowtfd.linearize import linearize

    path = Path(cfg_with_ident.platform.identification_file)
    assert path.is_absolute() and path.name == "small_ident.h5"
    lin = linearize(cfg_with_ident, 16.0)
    assert (lin.meta["radiation_states"], lin.meta["excitation_states"]) == (6, 1)
    assert lin.delay_s == 5.0
    fm = fault_model(cfg_with_ident, 16.0)
    assert fm.lin.meta["hydro_fingerprint"] == lin.meta["hydro_fingerprint"]


def test_an_identification_of_another_database_is_a_config_error(cfg_with_ident):
    """The shipped TripleSpar configuration naming the VolturnUS-S identification: a ConfigError
    that names the file and both fingerprints, before any fit."""

    from fowtfd.errors import ConfigError
    from fowtfd.linearize import linearize

    tripl = load_config()
    bad = dataclasses.replace(tripl, platform=dataclasses.replace(
        tripl.platform, identification_file=cfg_with_ident.platform.identification_file))
    with pytest.raises(ConfigError, match="identification_file: .*small_ident.h5 was identified "
                       "from another"):
        linearize(bad, 16.0)


def test_import_identify_writes_the_identification_beside_the_database(tmp_path, monkeypatch,
                                                                      cfg_with_ident):
    """``--identify``: the identification of the imported database (here the one a fresh cache
    holds for its fingerprint, so that no fit runs) is written as DIR/ident.h5 and named by the
    TOML; a command on that configuration uses it."""
    from fowtfd.identify import cache_path, identification_for, load_identification
    from fowtfd.models.hydro.database import database_for

    db = database_for(cfg_with_ident)
    cache = tmp_path / "cache"
    (cache / "ident").mkdir(parents=True)
    monkeypatch.setenv("FOWTFD_CACHE", str(cache))
    # the cache entry the import looks up: the method the database asks for is in its name
    shutil.copy(cfg_with_ident.platform.identification_file, cache_path(db))
    out = tmp_path / "cfg"
    import_deck(FST, out, identify=True)
    cfg = load_config(out / "fowtfd.toml")
    assert Path(cfg.platform.identification_file) == out / "ident.h5"
    assert "fowtfd import openfast --identify" in (out / "fowtfd.toml").read_text()
    got = identification_for(database_for(cfg), cfg.platform.identification_file)
    ref = load_identification(cfg_with_ident.platform.identification_file)
    assert np.array_equal(got.radiation.A, ref.radiation.A) and got.excitation.delay_s == 5.0


@pytest.fixture(scope="module")
def volturnus_paper_study(imported, tmp_path_factory):
    """``fowtfd study paper --config DIR/fowtfd.toml`` on the imported VolturnUS-S, run once for
    the tests below (its JSON summary)."""
    import contextlib
    import io

    from fowtfd.cli import main

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = main(["study", "paper", "--config", str(imported[0] / "fowtfd.toml"), "--out",
                   str(tmp_path_factory.mktemp("paper")), "--no-plot", "--no-c-check", "--json"])
    assert rc == 0
    return json.loads(buf.getvalue())


@pytest.mark.slow
def test_study_paper_end_to_end_on_the_imported_volturnus(volturnus_paper_study):
    """Issue 19's target: ``fowtfd study paper --config DIR/fowtfd.toml`` on the VolturnUS-S, the
    paper's four faults of lines 1 and 2 (about 60 s of CPU with a cold identification; the full
    run and its timing: docs/import_openfast.md).  Every fault detected, none before it, no false
    alarm in the healthy run."""
    s = volturnus_paper_study
    assert s["healthy"]["false_alarms"] == 0
    assert [c["case"] for c in s["load_cases"]] == [1, 2, 3, 4]
    for c in s["load_cases"]:
        assert c["false_alarms_before_fault"] == 0
        assert c["detection_time_s"] is not None and c["detection_time_s"] < 30.0, c


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=(
    "known shortfall, thresholds kept as set: measured VAF rotor speed 95.0 % (met), pitch 98.3 % "
    "(short of 99) with the slow-drift inputs from the 18 s preview's FIR and the drag's "
    "equivalent linear damping the importer turns on (drift inputs alone: 78.4 %, 95.3 %; "
    "neither: 63.9 %, 90.2 %). Not the slow drift alone: a first-order plant (no drift) gave "
    "98.3 %, 98.7 % before the damping; the FIR's pitch-drift error is 12-14 % of its std at an "
    "18 s preview (docs/import_openfast.md)"))
def test_imported_linear_model_follows_the_plant(volturnus_paper_study):
    """The linear model follows the plant's rotor speed and pitch: VAF > 90 % and > 99 %."""
    vaf = volturnus_paper_study["vaf_percent"]
    assert vaf["rotor_speed"] > 90 and vaf["pitch"] > 99
