"""The rotor-effective wind estimate against the truth (issue 30 item 5; docs/tune.md, "The
wind-speed estimate"): the metrics on analytic signals, ROSCO's estimator reproduced off-line
through its library, and fowtfd's observer against ROSCO's EKF on the committed held-out
OpenFAST runs."""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np
import pytest
from scipy.signal import lfilter

from fowtfd.control.rosco_offline import drive_rosco
from fowtfd.errors import InputError
from fowtfd.studies.wind_estimate import (
    compare_on_openfast,
    estimate_errors,
    pool_errors,
    true_rews,
)

DATA = Path(__file__).parent / "data" / "openfast"
ROSCO_WE = DATA / "rosco_we"
FOWTFD_WE = DATA / "fowtfd_we"
DISCON = (Path(__file__).parent / "data" / "iea15mw_v4" / "IEA-15-240-RWT-UMaineSemi"
          / "IEA-15-240-RWT-UMaineSemi_DISCON.IN")
ROSCO_LIB = Path("/work/of_runs/rosco_lib/rosco/lib/libdiscon.so")   # rosco==2.10.6's wheel
DT = 0.1


def _turbulence(n, seed, corner=0.02):
    """A low-passed random signal of unit-ish std: a wind-like test signal."""
    rng = np.random.default_rng(seed)
    return lfilter([corner], [1, -(1 - corner)], rng.standard_normal(n + 500))[500:] * 8


# --- the metrics -------------------------------------------------------------------------------

def test_metrics_recover_a_known_delay_and_bias():
    t = np.arange(12000) * DT
    truth = 15.0 + _turbulence(t.size, 1)
    delay, bias = 1.37, 0.42
    est = np.interp(t - delay, t, truth) + bias
    m = estimate_errors(truth[200:], est[200:], DT)
    assert m["lag_s"] == pytest.approx(delay, abs=0.02)         # sub-sample: 0.2 of a step
    assert m["bias_m_s"] == pytest.approx(bias, abs=0.01)        # + the window's own drift
    assert m["peak_correlation"] > 0.99
    assert m["std_lag_removed_m_s"] < 0.05 * m["std_m_s"]       # the error is the lag's
    lead = estimate_errors(truth[200:], np.interp(t + 0.8, t, truth)[200:], DT)
    assert lead["lag_s"] == pytest.approx(-0.8, abs=0.02)        # an estimate ahead: negative


def test_metrics_negative_controls():
    t = np.arange(12000) * DT
    truth = 15.0 + _turbulence(t.size, 2)
    same = estimate_errors(truth, truth.copy(), DT)
    assert abs(same["lag_s"]) < 1e-9 and same["std_m_s"] == 0.0 and same["bias_m_s"] == 0.0
    other = estimate_errors(truth, 15.0 + _turbulence(t.size, 3), DT)   # an unrelated signal
    assert other["peak_correlation"] < 0.15
    assert other["std_m_s"] > truth.std()


def test_pooled_std_is_the_std_of_the_concatenated_errors():
    t = np.arange(6000) * DT
    rows, errs = [], []
    for seed, b in ((4, 0.3), (5, -0.5)):
        truth = 12 + _turbulence(t.size, seed)
        est = truth + b + 0.2 * _turbulence(t.size, seed + 10, corner=0.3)
        rows.append(estimate_errors(truth, est, DT))
        errs.append(est - truth)
    pooled = pool_errors(rows)
    e = np.concatenate(errs)
    assert pooled["std_m_s"] == pytest.approx(e.std(), rel=1e-9)
    assert pooled["bias_m_s"] == pytest.approx(e.mean(), rel=1e-9)
    assert pooled["std_m_s"] > max(r["std_m_s"] for r in rows)   # the biases' spread counts


def test_drive_rosco_bad_input_is_an_input_error(tmp_path):
    t = np.arange(10) * 0.05
    sig = {k: np.ones(10) for k in ("blade_pitch", "rotor_speed", "generator_speed",
                                     "generator_torque", "power", "wind")}
    with pytest.raises(InputError, match="ROSCO library"):
        drive_rosco(tmp_path / "none.so", DISCON, time=t, signals=sig)
    with pytest.raises(InputError, match="missing"):
        drive_rosco(DISCON, DISCON, time=t, signals={"wind": t})      # any existing file
    with pytest.raises(InputError, match="pitch_floor_rad"):
        drive_rosco(DISCON, DISCON, time=t, signals=sig, pitch_floor_rad=-1.0)
    with pytest.raises(InputError, match="time"):
        drive_rosco(DISCON, DISCON, time=t[::-1], signals=sig)


def test_bad_input_is_an_input_error():
    with pytest.raises(InputError, match="estimate"):
        estimate_errors(np.zeros(10), np.zeros(11), DT)
    with pytest.raises(InputError, match="finite samples"):
        estimate_errors(np.ones(100), np.ones(100), DT)
    with pytest.raises(InputError, match="constant"):
        estimate_errors(np.ones(5000), np.ones(5000), DT)


# --- ROSCO's estimate: the committed reference -------------------------------------------------

def _rosco_files():
    return sorted(ROSCO_WE.glob("h*.h5"))


def _agrees(d) -> bool:
    return abs(d.mean()) < 0.03 and d.std() < 0.03 and np.abs(d).max() < 0.15


@pytest.mark.parametrize("name", [p.stem for p in sorted(ROSCO_WE.glob("h*.h5"))])
def test_committed_rosco_reference_offline_equals_in_loop(name):
    """The committed off-line drive of ROSCO's library (rosco_we_reference.py) reproduces the
    in-loop WE_Vw of the run after the 200 s start (mean and std of the difference below
    0.03 m/s, 5 % of the estimator's error std, the largest below 0.15 m/s); a 1 s shift of the
    in-loop estimate does not (negative control)."""
    with h5py.File(ROSCO_WE / f"{name}.h5", "r") as f:
        t, inl, off = f["time"][:], f["we_vw_inloop"][:], f["we_vw_offline"][:]
        stated = json.loads(f.attrs["agreement"])
    m = (t >= 200) & np.isfinite(off)
    d = (off - inl)[m]
    assert m.sum() > 5000
    assert d.std() == pytest.approx(stated["std_m_s"], rel=1e-3, abs=1e-5)
    shifted = (off[10:] - inl[:-10])[m[10:]]
    assert not _agrees(shifted)
    assert _agrees(d), stated


@pytest.mark.skipif(not ROSCO_LIB.exists(), reason="ROSCO's libdiscon.so (pip download --no-deps "
                    "rosco==2.10.6) is not on this machine")
def test_rosco_library_driven_offline_reproduces_the_committed_estimate():
    """ROSCO 2.10.6's library driven by the committed log's first 100 s gives the committed
    off-line estimate (h12_s2, made the same way over the whole run, which equals the in-loop
    one after 200 s: test above) to the debug log's six digits; the estimate 1 s later does not
    (negative control)."""
    p = ROSCO_WE / "h12_s2.h5"
    with h5py.File(DATA / "h12_s2.h5", "r") as f:
        c, t = f["channels"], f["time"][:].astype(float)
        k = t <= 100.0
        sig = {"blade_pitch": np.radians(c["BldPitch1"][k].astype(float)),
               "rotor_speed": c["RotSpeed"][k].astype(float) * np.pi / 30,
               "generator_speed": c["GenSpeed"][k].astype(float) * np.pi / 30,
               "generator_torque": c["GenTq"][k].astype(float) * 1e3,
               "power": c["GenPwr"][k].astype(float) * 1e3, "wind": c["Wind1VelX"][k]}
    with h5py.File(p, "r") as f:
        tr, ref = f["time"][:].astype(float), f["we_vw_offline"][:].astype(float)
        dt = float(f.attrs["drive_dt_s"])
    out = drive_rosco(ROSCO_LIB, DISCON, time=t[k], signals=sig, dt=dt,
                      perf_file=ROSCO_WE / "Cp_Ct_Cq.IEA15MW.txt")
    m = (tr >= 40) & (tr <= 99)
    est = np.interp(tr[m], out["Time"], out["WE_Vw"])
    d = est - ref[m]
    assert np.abs(d).max() < 2e-4 * np.abs(ref[m]).max(), np.abs(d).max()
    late = est - np.interp(tr[m] + 1.0, tr, ref)
    assert np.abs(late).max() > 100 * 2e-4 * np.abs(ref[m]).max()


# --- fowtfd against ROSCO on the held-out runs -------------------------------------------------

def _both_committed():
    return sorted({p.stem for p in _rosco_files()} & {p.stem for p in FOWTFD_WE.glob("*.h5")})


def test_the_true_rews_is_aligned_by_the_taylor_shift():
    """ROSCO's estimate follows the true REWS at the rotor with a lag of a few seconds (below
    8 s; 5.1 s measured on h12_s2) and a correlation above 0.8; without the box's Taylor shift
    (17.5 s at 12 m/s) the lag is off by it."""
    from fowtfd.studies.openfast import rews_file_of

    name = _both_committed()[0] if _both_committed() else _rosco_files()[0].stem
    with h5py.File(DATA / f"{name}.h5", "r") as f:
        case = json.loads(f.attrs["case"])
    rews = rews_file_of(DATA, case)
    with h5py.File(ROSCO_WE / f"{name}.h5", "r") as f:
        t, x = f["time"][:].astype(float), f["we_vw_inloop"][:].astype(float)
    k = t >= 260
    m = estimate_errors(true_rews(rews, t[k]), x[k], DT, max_lag_s=20.0)
    assert 0.0 < m["lag_s"] < 8.0 and m["peak_correlation"] > 0.8, m
    with h5py.File(rews, "r") as f:
        tb, r, shift = f["time"][:], f["rews"][:], float(f.attrs["taylor_shift_s"])
    unshifted = estimate_errors(np.interp(t[k], tb, r), x[k], DT, max_lag_s=30.0)
    assert unshifted["lag_s"] == pytest.approx(m["lag_s"] - shift, abs=0.5)   # the box is ahead


@pytest.fixture(scope="module")
def comparison():
    names = _both_committed()
    if not names:
        pytest.fail("no held-out run with both estimates committed (rosco_we/, fowtfd_we/)")
    return compare_on_openfast(DATA, cases=names)


def test_the_comparison_covers_the_held_out_runs(comparison):
    assert {r["split"] for r in comparison["runs"]} == {"test"}
    assert set(comparison["per_wind"]) == {"12", "16", "20", "24"}
    for r in comparison["runs"]:
        for k in ("fowtfd", "rosco"):
            assert r[k]["n"] > 5000 and r[k]["peak_correlation"] > 0.5, (r["case"], k)


def test_fowtfd_error_std_below_roscos(comparison):
    """The issue's target: the wind estimate's error std below ROSCO's estimator's on the same
    runs, over all held-out runs and at every wind."""
    a = comparison["all"]
    assert a["fowtfd"]["std_m_s"] < a["rosco"]["std_m_s"], a
    for w, v in comparison["per_wind"].items():
        assert v["fowtfd"]["std_m_s"] < v["rosco"]["std_m_s"], (w, v)
