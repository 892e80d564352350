"""Fault detection: thresholds, detection, false alarms, bad input."""

import numpy as np
import pytest

from fowtfd import fd
from fowtfd.errors import InputError


def gaussian_residuals(n=200000, seed=0):
    rng = np.random.default_rng(seed)
    L = np.array([[1.0, 0, 0], [0.5, 2.0, 0], [-0.3, 0.2, 0.5]])
    return rng.normal(size=(n, 3)) @ L.T + [0.1, -0.2, 0.05]


def test_chebyshev_bounds_the_false_alarm_rate():
    """Gaussian residuals (d ~ chi with 3 dof): the distribution-free Chebyshev threshold keeps
    the empirical rate far below the design rate; the chi-square threshold meets it closely."""
    cal, test = gaussian_residuals(seed=0), gaussian_residuals(seed=1)
    stats = fd.calibrate([cal[:100000], cal[100000:]])
    np.testing.assert_allclose(stats.z_mean, [0.1, -0.2, 0.05], atol=0.02)
    d = fd.mahalanobis(test, stats.z_mean, stats.sigma_inv)
    for far in (0.2, 0.05, 0.01):
        thr = fd.threshold(stats, far)
        assert thr == pytest.approx(stats.d_mean + stats.d_std / np.sqrt(far))
        assert np.mean(d > thr) <= far
        thr2 = fd.threshold(stats, far, "chi2")
        assert np.mean(d > thr2) == pytest.approx(far, rel=0.1)


def test_step_fault_is_detected_at_the_right_sample():
    rng = np.random.default_rng(3)
    z = rng.normal(size=(3000, 2))
    stats = fd.calibrate([z[:1000]])
    thr = fd.threshold(stats, 0.01)
    z[2000:, 0] += 20.0                       # a step at sample 2000
    d = fd.mahalanobis(z, stats.z_mean, stats.sigma_inv)
    assert fd.detect(d, thr, 2000, 0.1) == 0.0
    assert fd.detect(d, thr, 2000, 0.1, persistence=3) == pytest.approx(0.2)
    assert fd.detect(d, thr, 1000, 0.1, persistence=5) == pytest.approx(100.4)
    assert fd.false_alarms(d, thr, stop_index=2000) == 0
    assert fd.detect(d[:2000], thr, 1500, 0.1) is None


def test_false_alarm_counting():
    d = np.array([0, 2, 2, 0, 2, 0, 0, 2.0])
    assert fd.false_alarms(d, 1.0) == 3
    assert fd.false_alarms(d, 1.0, stop_index=4) == 1
    assert fd.false_alarms(d, 1.0, start_index=2) == 3


def test_bad_input():
    stats = fd.calibrate([gaussian_residuals(1000)])
    for far in (0.0, 1.0, -0.1, float("nan"), 2):
        with pytest.raises(InputError, match="far"):
            fd.threshold(stats, far)
    with pytest.raises(InputError, match="calibration data"):
        fd.calibrate([np.ones((10, 3))])
    with pytest.raises(InputError, match="calibration data"):
        fd.calibrate([np.ones((1000, 3))])           # singular covariance
    with pytest.raises(InputError, match="fault time"):
        fd.detect(np.zeros(100), 1.0, 150, 0.1)
    with pytest.raises(InputError, match="method"):
        fd.threshold(stats, 0.01, "gauss")


def test_channels_of_any_scale():
    """Fairlead tensions [N] next to roll [rad]: the Mahalanobis distance does not depend on the
    units (the covariance's condition number by scale alone is ~1e16); a channel that repeats
    another is still singular."""
    z = gaussian_residuals(20000, seed=4)
    ref = fd.calibrate([z])
    scale = np.array([1e4, 1.7e-4, 1.0])
    s = fd.calibrate([z * scale])
    # (sigma^-1 sigma)_ij is of the size scale_j / scale_i: compare it in those units
    np.testing.assert_allclose(np.outer(scale, 1 / scale) * (s.sigma_inv @ s.sigma), np.eye(3),
                               atol=1e-12)
    np.testing.assert_allclose(fd.mahalanobis(z[:50] * scale, s.z_mean, s.sigma_inv),
                               fd.mahalanobis(z[:50], ref.z_mean, ref.sigma_inv), rtol=1e-9)
    with pytest.raises(InputError, match="singular"):
        fd.calibrate([np.column_stack([z, 3e4 * z[:, 0]])])
