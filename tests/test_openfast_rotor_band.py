"""The fresh hours' false alarms (docs/detect.md, "Why the fresh hours false-alarm"): the band that
grows the rotor-speed innovation is OpenFAST's blade vibration near 1.75 Hz, which fowtfd's
rigid blades lack.  Checked on committed OpenFAST runs (tests/data/openfast; made by
benchmarks/openfast/reference_runs.py, the attribution variants with ElastoDyn's DOFs off)."""

from pathlib import Path

import h5py
import numpy as np
import pytest
from scipy.signal import butter, sosfiltfilt, welch

DATA = Path(__file__).parent / "data" / "openfast"


def _rotor_speed(run: str):
    path = DATA / f"{run}.h5"
    if not path.exists():
        pytest.skip(f"{path} not committed")
    with h5py.File(path) as f:
        t, rs = f["time"][:], f["channels"]["RotSpeed"][:].astype(float)
    sel = t >= max(200.0, t[-1] / 3)            # past the start-up transient
    return t, rs, sel


def band_std_rpm(run: str, lo: float = 1.5, hi: float = 3.0) -> float:
    t, rs, sel = _rotor_speed(run)
    sos = butter(4, (lo, hi), "bandpass", fs=1.0 / float(t[1] - t[0]), output="sos")
    return float(sosfiltfilt(sos, rs - rs[sel].mean())[sel].std())


def test_the_band_is_made_by_the_blades_not_the_tower():
    # turbulent 16 m/s, same field: flexible against blades and tower rigid
    assert band_std_rpm("h16_s1") > 10 * band_std_rpm("h16_s1_rigid")
    # steady 16 m/s: the blades' DOFs off remove it, the tower's (negative control) do not
    st = band_std_rpm("st16")
    assert band_std_rpm("st16_noblade") < st / 5
    assert band_std_rpm("st16_notower") == pytest.approx(st, rel=0.2)


@pytest.mark.parametrize("run", ["h20_s9", "h24_s9"])
def test_the_fresh_runs_ring_near_1_75_hz(run):
    t, rs, sel = _rotor_speed(run)
    f, p = welch(rs[sel] - rs[sel].mean(), fs=1.0 / float(t[1] - t[0]), nperseg=2048)
    band = (f > 1.0) & (f < 4.0)
    assert 1.6 < f[band][np.argmax(p[band])] < 1.9


def test_the_line_is_the_blades_edgewise_mode():
    """Which blade DOF: with ElastoDyn's EdgeDOF alone off the 1.5-3 Hz band falls tenfold (seen
    0.0025 against 0.0252 rpm, the spectrum's peak leaves 1.73 Hz); with FlapDOF2 alone off
    (the negative control) it stays (0.0270 rpm, peak 1.71 Hz).  Same field and sea as h16_s1."""
    full = band_std_rpm("h16_s1")
    assert band_std_rpm("h16_s1_noedge") < full / 5
    assert band_std_rpm("h16_s1_noflap2") == pytest.approx(full, rel=0.2)
