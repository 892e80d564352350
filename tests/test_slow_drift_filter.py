"""Newman's slow drift from the previewed elevation
(:class:`fowtfd.models.hydro.qtf.SlowDriftFilter`) against the same load from the wave components
(:func:`~fowtfd.models.hydro.qtf.slow_drift_record`, which the plant adds), on the VolturnUS-S
mean-drift coefficients of the deck's ``.12d`` (tests/data/iea15mw) and on smooth analytic
coefficients."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from fowtfd.errors import InputError
from fowtfd.models.hydro.qtf import (MeanDrift, drift_dofs, read_wamit_mean_drift,
                                     slow_drift_filter, slow_drift_inputs, slow_drift_record)
from fowtfd.models.waves import WaveComponents, elevation_at, wave_components

QTF = (Path(__file__).parent / "data" / "iea15mw" / "OpenFAST" / "IEA-15-240-RWT-UMaineSemi"
       / "HydroData" / "IEA-15-240-RWT-UMaineSemi.12d")
DT = 0.1


@pytest.fixture(scope="module")
def drift():
    return read_wamit_mean_drift(QTF, rho=1025.0, g=9.81)


def _agreement(drift, preview_s, seed):
    """Correlation and error std / drift std per DOF after the filter's start (3 D)."""
    waves = wave_components(2.66, 7.42, seed=seed, record_s=2000.0, omega_band=(0.05, 5.0))
    n = int(round(waves.record_s / DT))
    t = np.arange(n) * DT
    F = slow_drift_record(waves, drift, DT)
    f = slow_drift_filter(drift, dt=DT, preview_s=preview_s)
    Fh = f.load(elevation_at(waves, t + preview_s))
    s = slice(int(3 * preview_s / DT), n)
    corr = [np.corrcoef(F[s, j], Fh[s, i])[0, 1] for i, j in enumerate(f.dofs)]
    err = [np.std(Fh[s, i] - F[s, j]) / np.std(F[s, j]) for i, j in enumerate(f.dofs)]
    return f, np.array(corr), np.array(err)


def test_a_head_sea_drifts_in_surge_heave_and_pitch(drift):
    # sway, roll and yaw coefficients of the 0 deg heading are numerical noise (< 1e-4)
    assert drift_dofs(drift) == (0, 2, 4)


@pytest.mark.parametrize("preview_s, tol", [(18.0, (0.16, 0.08, 0.16)),
                                            (24.8, (0.10, 0.05, 0.14))])
def test_the_preview_fir_follows_the_components_slow_drift(drift, preview_s, tol):
    """The paper's sea (Hs 2.66 m, Tp 7.42 s), two seeds: the FIR on the elevation previewed
    ``preview_s`` against Newman's load of the components.  Measured at 18 s (the imported
    VolturnUS-S identification's delay): correlation 0.992-0.998, error std 11-12.5 / 6 /
    12-14 % of the surge / heave / pitch drift's; at 24.8 s 7.5 / 3.7 / 11-13 %."""
    for seed in (1, 2):
        f, corr, err = _agreement(drift, preview_s, seed)
        assert f.names == ("surge", "heave", "pitch")
        assert np.all(corr > 0.985), corr
        assert np.all(err < np.array(tol)), err


def _smooth_drift() -> MeanDrift:
    """Smooth coefficients, one of them changing sign (as the VolturnUS-S pitch's does)."""
    w = np.linspace(0.2, 3.0, 300)
    bump = np.exp(-((w - 1.1) / 0.5) ** 2)
    c = np.zeros((len(w), 6))
    c[:, 0] = 1e5 * bump
    c[:, 2] = 4e4 * (1 + 0.5 * np.cos(w)) * bump
    c[:, 4] = 5e5 * (w - 1.0) * bump
    return MeanDrift(omega=w, coefficient=c)


@pytest.mark.parametrize("w", [0.8, 1.1, 1.4])
def test_a_regular_wave_gives_its_mean_drift(w):
    """One component of amplitude a: the FIR's load averages a^2 T(w) for coefficients smooth on
    the filter's frequency resolution (2 pi / 54 s; the raw VolturnUS-S ones are not, and one
    frequency there is off by up to 45 %, docs/import_openfast.md), its ripple at 2 w (the
    negative frequencies' leakage) small."""
    d = _smooth_drift()
    rec = 2000.0
    k = round(w * rec / (2 * math.pi))
    wave = WaveComponents(omega=np.array([2 * math.pi * k / rec]), amplitude=np.array([1.5]),
                          phase=np.array([0.3]), record_s=rec, hs_m=0.0, tp_s=0.0, gamma=1.0,
                          seed=0)
    f = slow_drift_filter(d, dt=DT, preview_s=18.0)
    assert f.dofs == (0, 2, 4)
    t = np.arange(int(rec / DT)) * DT
    F = f.load(elevation_at(wave, t + 18.0))[600:]
    ref = 1.5**2 * d.at(wave.omega)[0, [0, 2, 4]]
    # surge, heave (no sign change): within 1 % (measured 0.2-0.6 %); pitch, whose sqrt|T| has
    # a kink where T changes sign (at 1 rad/s), within 5 % of a^2 max|T| (measured 2-3 %)
    np.testing.assert_allclose(F.mean(axis=0)[:2], ref[:2], rtol=0.01)
    peak = 1.5**2 * np.abs(d.coefficient[:, [0, 2, 4]]).max(axis=0)
    assert abs(F.mean(axis=0)[2] - ref[2]) < 0.05 * peak[2]
    assert np.all(F.std(axis=0) < 0.01 * peak)             # measured < 0.4 %
    # and the same wave through the components' formula is exact (the plant's)
    np.testing.assert_allclose(slow_drift_record(wave, d, DT).mean(axis=0)[[0, 2, 4]], ref,
                               rtol=1e-12)


def test_the_fir_is_causal_in_the_preview_and_its_step_is_the_reference(drift):
    """F(t_k) uses the preview samples up to k only: a record cut at k gives the same loads up
    to k; the embedded caller's one-sample form (a buffer of K samples) agrees."""
    waves = wave_components(2.66, 7.42, seed=3, record_s=600.0, omega_band=(0.05, 5.0))
    p = elevation_at(waves, np.arange(6000) * DT + 18.0)
    f = slow_drift_filter(drift, dt=DT, preview_s=18.0)
    full = f.load(p)
    np.testing.assert_allclose(f.load(p[:3001]), full[:3001], rtol=1e-9,
                               atol=1e-9 * np.abs(full).max())
    K = f.taps.shape[1]
    assert K == 541                                      # 18 s ahead, 36 s back, at 0.1 s
    for k in (K - 1, 4000):
        np.testing.assert_allclose(f.step_reference(p[k - K + 1:k + 1]), full[k], rtol=1e-9)


def test_inputs_by_name_and_bad_arguments(drift, tmp_path):
    path = tmp_path / "md.csv"
    drift.to_csv(path, "test")
    p = np.zeros(100)
    assert slow_drift_inputs(("blade_pitch", "wave_elevation_preview"), str(path), p, dt=DT,
                             preview_s=18.0).shape == (100, 0)
    got = slow_drift_inputs(("wave_elevation_preview", "slow_drift_pitch", "slow_drift_surge"),
                            str(path), p + 1.0, dt=DT, preview_s=18.0)
    f = slow_drift_filter(drift, dt=DT, preview_s=18.0, dofs=(4, 0))
    np.testing.assert_array_equal(got, f.load(p + 1.0))
    with pytest.raises(InputError, match="preview_s"):
        slow_drift_filter(drift, dt=DT, preview_s=0.0)
    with pytest.raises(InputError, match="dt"):
        slow_drift_filter(drift, dt=-1.0, preview_s=18.0)
    with pytest.raises(InputError, match="wave preview"):
        f.load(np.array([0.0, np.nan]))


def test_generated_c_of_the_fir_equals_python_and_is_nan_safe(drift, tmp_path):
    """``fowtfd_slow_drift.c`` (what ``fowtfd codegen`` writes beside an observer with drift
    inputs): strict C99, the same loads as :meth:`SlowDriftFilter.load` (measured 4e-15 of the
    largest), a non-finite preview sample taken as 0."""
    import subprocess

    from fowtfd.targets.drift_c import build_drift, generate_drift

    f = slow_drift_filter(drift, dt=DT, preview_s=18.0)
    waves = wave_components(2.66, 7.42, seed=3, record_s=600.0, omega_band=(0.05, 5.0))
    p = elevation_at(waves, np.arange(6000) * DT + 18.0)
    lib = build_drift(f)
    ref = f.load(p)
    np.testing.assert_allclose(lib.run(p), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    bad, zero = p.copy(), p.copy()
    bad[100], zero[100] = np.nan, 0.0
    np.testing.assert_array_equal(lib.run(bad), lib.run(zero))
    files = generate_drift(f, tmp_path, float32=True)
    assert "#define FOWTFD_DRIFT_K 541" in Path(files["fowtfd_slow_drift.h"]).read_text()
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-c",
                    files["fowtfd_slow_drift.c"], "-o", str(tmp_path / "d.o")], check=True)
