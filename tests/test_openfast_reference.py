"""The committed OpenFAST reference runs (tests/data/openfast, made by
benchmarks/openfast/reference_runs.py with OpenFAST 4.1.2, see docs/openfast_reference.md).

Without OpenFAST: each file against its manifest entry (settings, size, 20 Hz uniform time, every
channel with the units OpenFAST wrote), and physical checks that fail if a run went wrong:

* failure cases: the failed line's fairlead tension falls below 5 % of its pre-failure mean within
  1 s of the failure time and its median after that is below 1 %; the other two stay above 50 %;
* healthy cases above rated (16, 20, 24 m/s): mean rotor speed within 0.2 rpm of ROSCO's rated
  7.56 rpm (DISCON.IN ``PC_RefSpd`` = 0.79168 rad/s, gearbox ratio 1) and mean electrical power
  within 3 % of 15 MW (``VS_RtPwr``), after the start-up transient;
* every wave case of at least 400 s: the standard deviation of ``Wave1Elev`` equals Hs/4 (the
  spectral definition Hs = 4 sqrt(m0)) within 15 %;
* the raw smoke files (.out text and .outb binary written by the same run) agree with each other
  and with smoke.h5.

The live test runs a 20 s case through the script; it is skipped where OpenFAST is absent.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "openfast"
SCRIPT = ROOT / "benchmarks" / "openfast" / "reference_runs.py"
MANIFEST = json.loads((DATA / "manifest.json").read_text())["cases"]
RATED_RPM = 0.79168 * 60 / (2 * np.pi)  # DISCON.IN PC_RefSpd [rad/s] -> rpm (gearbox ratio 1)
RATED_KW = 15e3  # DISCON.IN VS_RtPwr 1.5e7 W
TRANSIENT_S = 200.0  # s: start-up transient left out (platform surge period ~140 s)
DT = 0.05  # s: the runs' DT_Out


def _script():
    spec = importlib.util.spec_from_file_location("reference_runs", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("reference_runs", mod)  # dataclasses look the module up by name
    spec.loader.exec_module(mod)
    return mod


RR = _script()


def _load(name):
    with h5py.File(DATA / MANIFEST[name]["file"]) as h:
        t = h["time"][:]
        ch = {k: d[:].astype(float) for k, d in h["channels"].items()}
        units = {k: d.attrs["units"] for k, d in h["channels"].items()}
        attrs = dict(h.attrs)
    return t, ch, units, attrs


def _cases(kind=None):
    return [n for n, e in MANIFEST.items() if kind is None or e["settings"]["kind"] == kind]


def test_manifest_lists_committed_files():
    files = {p.name for p in DATA.glob("*.h5")}
    assert files == {e["file"] for e in MANIFEST.values()}
    assert "smoke" in MANIFEST


@pytest.mark.parametrize("name", _cases())
def test_file_matches_manifest(name):
    e = MANIFEST[name]
    path = DATA / e["file"]
    assert path.stat().st_size == e["size_bytes"]
    t, ch, units, attrs = _load(name)
    settings = json.loads(attrs["case"])
    assert settings == e["settings"]
    assert settings["duration"] == e["duration_s"]
    # the case table of the script still describes this file
    case = RR.CASES[name]
    for key in ("kind", "wind", "ts_seed", "wave_seed", "duration", "fail_line", "fail_time"):
        assert settings[key] == getattr(case, key), key
    assert (settings["Hs"], settings["Tp"]) == case.sea_state
    # 20 Hz, uniform, from 0 to TMax
    assert t.size == e["n_samples"] == round(e["duration_s"] / DT) + 1
    assert t[0] == 0.0 and abs(t[-1] - e["duration_s"]) < 1e-9
    assert np.max(np.abs(np.diff(t) - DT)) < 1e-9
    # every requested channel, with the units OpenFAST wrote matching OutListParameters'
    expected = RR.expected_channels(case)
    assert sorted(ch) == sorted(expected)
    for n in expected:
        assert units[n] == RR.ALL_CHANNELS[n][1], n
        assert np.all(np.isfinite(ch[n])), n
    assert attrs["openfast_commit"] == RR.OPENFAST_COMMIT
    assert attrs["openfast_version"] == "OpenFAST v4.1.2"


@pytest.mark.parametrize("name", _cases("failure"))
def test_failed_fairlead_goes_slack_others_hold(name):
    t, ch, _, _ = _load(name)
    s = MANIFEST[name]["settings"]
    tf, bad = s["fail_time"], s["fail_line"]
    pre = (t >= TRANSIENT_S) & (t < tf)
    post = t > tf + 1.0
    for line in (1, 2, 3):
        ten = ch[f"FAIRTEN{line}"]
        mean_pre = ten[pre].mean()
        assert ten[pre].min() > 0.5 * mean_pre, f"line {line} slack before the failure"
        if line == bad:
            first = t[np.argmax((t > tf) & (ten < 0.05 * mean_pre))]
            assert tf < first <= tf + 1.0, f"line {line}: tension drop at {first} s"
            # the detached line hangs from a free end: its median tension stays ~0 (measured
            # < 0.01 %; brief snap peaks of 6-22 % when the free end whips, t ~ 330 s at 16 m/s)
            assert np.median(ten[post]) < 0.01 * mean_pre
        else:
            assert ten[t > tf].min() > 0.5 * mean_pre, f"line {line} went slack too"


@pytest.mark.parametrize("name", [n for n in _cases("healthy")
                                  if MANIFEST[n]["settings"]["wind"] >= 16
                                  and MANIFEST[n]["duration_s"] > 2 * TRANSIENT_S])
def test_above_rated_speed_and_power(name):
    t, ch, _, _ = _load(name)
    keep = t >= TRANSIENT_S
    assert abs(ch["RotSpeed"][keep].mean() - RATED_RPM) < 0.2
    assert abs(ch["GenSpeed"][keep].mean() - RATED_RPM) < 0.2  # gearbox ratio 1
    assert abs(ch["GenPwr"][keep].mean() / RATED_KW - 1) < 0.03


@pytest.mark.parametrize("name", [n for n in _cases() if MANIFEST[n]["settings"]["wave_seed"]
                                  and MANIFEST[n]["duration_s"] >= 400])
def test_wave_elevation_std_is_hs_over_4(name):
    _, ch, _, _ = _load(name)
    hs = MANIFEST[name]["settings"]["Hs"]
    assert abs(ch["Wave1Elev"].std() / (hs / 4) - 1) < 0.15


def test_raw_smoke_files_agree():
    from weio.fast_output_file import FASTOutputFile

    txt, binary = FASTOutputFile(str(DATA / "raw" / "smoke.out")), FASTOutputFile(
        str(DATA / "raw" / "smoke.outb"))
    for f in (DATA / "raw" / "smoke.out", DATA / "raw" / "smoke.outb"):
        assert f.stat().st_size < 300_000
    assert txt.channels == binary.channels  # OpenFAST's order: by module
    assert binary.channels[0] == "Time" and sorted(binary.channels[1:]) == sorted(RR.SMOKE_CHANNELS)
    assert txt.units == binary.units
    a, b = txt.data.to_numpy(), binary.data.to_numpy()
    assert a.shape == b.shape == (1201, 1 + len(RR.SMOKE_CHANNELS))
    # text: 4 significant digits (ES10.3E2); binary: 16-bit per channel over its range
    step = np.ptp(b, axis=0) / 65535
    assert np.all(np.abs(a - b) <= 1e-3 * np.abs(b) + step + 1e-12)
    t, ch, _, _ = _load("smoke")
    np.testing.assert_allclose(t, b[:, 0], atol=1e-6)
    for k, n in enumerate(binary.channels[1:], start=1):
        np.testing.assert_array_equal(ch[n], b[:, k].astype(np.float32), err_msg=n)


def test_sea_state_table_interpolation():
    """The brief's interpolated values of the DTU normal sea state table (WEIS dlc_generator)."""
    assert RR.sea_state(12.0) == (1.46, 6.2)
    assert RR.sea_state(16.0) == (1.95, 6.2)
    assert RR.sea_state(20.0) == (2.50, 6.9)
    assert RR.sea_state(24.0) == (3.13, 7.4)


def test_live_short_run(tmp_path):
    """A 20 s run through the script, where OpenFAST is given (``OPENFAST_BIN_DIR``: the tests
    never look for it themselves, so CI, which must not need OpenFAST, skips this)."""
    if "OPENFAST_BIN_DIR" not in os.environ:
        pytest.skip("OpenFAST not given (set OPENFAST_BIN_DIR to its bin folder)")
    tools = Path(os.environ["OPENFAST_BIN_DIR"])
    if not (tools / "openfast").exists() or not (tools / "turbsim").exists():
        pytest.skip(f"OpenFAST/TurbSim not found in {tools} (set OPENFAST_BIN_DIR)")
    if not RR.DEFAULT_DECK.exists() or not RR.DEFAULT_DISCON.exists():
        pytest.skip(f"deck {RR.DEFAULT_DECK} or controller {RR.DEFAULT_DISCON} not found")
    cmd = [sys.executable, str(SCRIPT), "--cases", "f16_l2", "--duration", "20",
           "--tools", str(tools), "--out", str(tmp_path / "out"), "--work", str(tmp_path / "w"),
           "--wind-dir", str(tmp_path / "wind")]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    subprocess.run(cmd, check=True, env=env, timeout=600)
    with h5py.File(tmp_path / "out" / "f16_l2_T20.h5") as h:
        t = h["time"][:]
        ten = h["channels/FAIRTEN2"][:]
        assert h["channels/RotSpeed"].attrs["units"] == "rpm"
    assert t.size == 401 and abs(t[-1] - 20.0) < 1e-9
    # --duration 20 puts the failure at 10 s: line 2's fairlead goes slack
    assert ten[t > 11].max() < 0.05 * ten[(t > 5) & (t < 10)].mean()
