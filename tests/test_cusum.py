"""The sequential detector: the CUSUM recursion, and the threshold's extrapolation to a
false-alarm budget checked on synthetic residuals whose truth is known."""

import math

import numpy as np
import pytest

from fowtfd.errors import InputError
from fowtfd.fd.cusum import (calibrate_cusum, cusum, excursion_maxima, first_alarm,
                             llr_increments)


def test_recursion_and_excursions():
    d2 = np.array([0.0, 0.0, 40.0] + [0.0] * 8 + [40.0, 40.0])
    s = llr_increments(d2, 3, 4.0)
    assert s[0] == pytest.approx(-1.5 * math.log(4.0))
    g = cusum(d2, 3, 4.0)
    ref, acc = [], 0.0
    for v in s:
        acc = max(0.0, acc + v)
        ref.append(acc)
    np.testing.assert_allclose(g, ref)
    m = excursion_maxima(g)
    assert len(m) == 2 and m[0] == pytest.approx(g[2]) and m[1] == pytest.approx(g[-1])
    assert g[10] == 0 and first_alarm(g, 20.0) == 12 and first_alarm(g, 1e9) is None
    with pytest.raises(InputError, match="variance_ratio"):
        llr_increments(d2, 3, 1.0)


def test_exponential_tail_and_extrapolated_false_alarm_rate():
    """chi-square(3) residuals at 10 Hz: the LLR's excursion maxima have an exponential tail of
    scale 1 nat (Wald); the threshold calibrated on 2 hours for one false alarm per 20 hours
    gives, counted over 400 synthetic hours, a rate within a factor 2 of the budget."""
    rng = np.random.default_rng(7)
    dt, p = 0.1, 3
    hours = lambda h: [np.sum(rng.normal(size=(int(3600 / dt), p)) ** 2, axis=1)   # noqa: E731
                       for _ in range(h)]
    cal = calibrate_cusum(hours(2), dt, p, target_mtbfa_s=20 * 3600.0)
    assert cal.beta == pytest.approx(1.0, rel=0.25)
    assert cal.extrapolation_factor == pytest.approx(10.0)
    lo, hi = cal.threshold_90                 # brackets h, and the true beta's threshold
    h_true = cal.u + 1.0 * math.log(cal.rate_above_u_per_s * 20 * 3600.0)
    assert lo < cal.threshold < hi and lo < h_true < hi
    alarms, T = 0, 0.0
    for chunk in range(8):                               # 400 h in 8 chunks of 50 h
        d2 = np.concatenate(hours(50))
        g = cusum(d2, p)
        M = excursion_maxima(g)
        alarms += int(np.sum(M > cal.threshold))
        T += len(d2) * dt
    rate_per_20h = alarms / (T / (20 * 3600.0))
    assert 0.5 < rate_per_20h < 2.0, (alarms, cal.threshold)


def test_calibration_needs_enough_data():
    with pytest.raises(InputError, match="excursions"):
        calibrate_cusum([np.zeros(10)], 0.1, 3)
    with pytest.raises(InputError, match="false alarms"):
        calibrate_cusum([np.ones(1000) * 3], 0.1, 3, target_mtbfa_s=-1.0)
