r"""Fault detection: Mahalanobis distance of the observer residual against a threshold.

Residual ``z(k) = y(k) - y_hat(k)`` (:mod:`fowtfd.observer`).  From healthy runs (whose wave
seeds differ from the evaluated ones) the mean ``z_bar`` and covariance ``Sigma`` of ``z`` give

.. math::  d(k) = \sqrt{(z(k) - \bar z)^T \Sigma^{-1} (z(k) - \bar z)}

and its healthy mean ``mu_d`` and standard deviation ``S_d``.

Thresholds for a design false-alarm rate ``far`` (a per-sample probability):

* ``"chebyshev"`` (the paper's, distribution-free, the default).  The paper writes
  ``P(|d - z_bar| >= alpha S) <= 1/alpha^2`` with ``S`` "the standard deviation of z"; read
  consistently (Chebyshev's inequality for the random variable ``d``), the centre is ``d``'s own
  healthy mean and ``S`` its standard deviation: ``P(|d - mu_d| >= alpha S_d) <= 1/alpha^2``.
  With ``alpha = 1/sqrt(far)`` the threshold is ``mu_d + alpha S_d`` (one-sided use of a two-sided
  bound: the rate of ``d`` above it is at most ``far``, whatever ``d``'s distribution).
* ``"chi2"``: for Gaussian residuals ``d^2 ~ chi^2_p``, threshold ``sqrt(chi2.ppf(1 - far, p))``.

Detection: the first sample at or after the fault time at which ``d`` has exceeded the threshold
for ``persistence`` consecutive samples (default 1); detection time = that sample's time minus the
fault time.  False alarms: rising edges of the alarm before the fault (or in a healthy run),
counted per run and per hour.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.stats import chi2

from ..errors import InputError
from ..observer import DetectorParams

__all__ = ["ResidualStats", "calibrate", "threshold", "mahalanobis", "detect", "false_alarms",
           "chebyshev_alpha"]


def chebyshev_alpha(far: float) -> float:
    _check_far(far)
    return 1.0 / math.sqrt(far)


def _check_far(far: float) -> None:
    if not (isinstance(far, (int, float)) and math.isfinite(far) and 0 < far < 1):
        raise InputError("far", far, "a false-alarm rate strictly between 0 and 1")


@dataclass(frozen=True)
class ResidualStats:
    z_mean: np.ndarray
    sigma: np.ndarray
    sigma_inv: np.ndarray
    d_mean: float
    d_std: float
    samples: int

    def to_dict(self) -> dict:
        return {"z_mean": self.z_mean.tolist(), "sigma": self.sigma.tolist(),
                "d_mean": self.d_mean, "d_std": self.d_std, "samples": self.samples}


def mahalanobis(z: np.ndarray, z_mean: np.ndarray, sigma_inv: np.ndarray) -> np.ndarray:
    e = np.asarray(z, float) - z_mean
    return np.sqrt(np.maximum(np.einsum("ki,ij,kj->k", e, sigma_inv, e), 0.0))


def calibrate(residuals: list[np.ndarray]) -> ResidualStats:
    """Statistics of healthy residuals (a list of (N_i, p) arrays; non-finite rows dropped)."""
    Z = np.vstack([np.asarray(r, float) for r in residuals])
    Z = Z[np.all(np.isfinite(Z), axis=1)]
    p = Z.shape[1] if Z.ndim == 2 else 0
    if p == 0 or len(Z) < max(10 * p, 30):
        raise InputError("calibration data", f"{len(Z)} finite samples",
                         f"at least {max(10 * p, 30)} samples to estimate a {p}x{p} covariance")
    mean = Z.mean(axis=0)
    S = np.cov(Z.T).reshape(p, p)
    # singular or not is a property of the correlation: channels in N and in rad (fairlead
    # tensions next to roll) put the covariance's own condition number near 1e16 by scale alone
    sd = np.sqrt(np.diag(S)) if np.all(np.isfinite(S)) else np.zeros(p)
    if not np.all(sd > 0) or np.linalg.cond(S / np.outer(sd, sd)) > 1e14:
        raise InputError("calibration data", "a singular residual covariance",
                         "residuals that vary in every output")
    Si = np.linalg.inv(S / np.outer(sd, sd)) / np.outer(sd, sd)
    d = mahalanobis(Z, mean, Si)
    return ResidualStats(z_mean=mean, sigma=S, sigma_inv=Si, d_mean=float(d.mean()),
                         d_std=float(d.std()), samples=len(Z))


def threshold(stats: ResidualStats, far: float, method: str = "chebyshev") -> float:
    _check_far(far)
    if method == "chebyshev":
        return stats.d_mean + chebyshev_alpha(far) * stats.d_std
    if method == "chi2":
        return float(math.sqrt(chi2.ppf(1 - far, len(stats.z_mean))))
    raise InputError("threshold method", method, "'chebyshev' or 'chi2'")


def detector_params(stats: ResidualStats, far: float, method: str = "chebyshev") -> DetectorParams:
    return DetectorParams(z_mean=stats.z_mean, sigma_inv=stats.sigma_inv,
                          threshold=threshold(stats, far, method), d_mean=stats.d_mean,
                          d_std=stats.d_std, method=method)


def detect(d: np.ndarray, thr: float, fault_index: int, dt: float,
           persistence: int = 1) -> float | None:
    """Detection time [s] after the fault sample ``fault_index``, or None if never detected."""
    d = np.asarray(d, float)
    if not 0 <= fault_index < len(d):
        raise InputError("fault time", fault_index * dt, f"within the run [0, {len(d) * dt}) s")
    if persistence < 1:
        raise InputError("persistence", persistence, "an integer >= 1")
    above = d[fault_index:] > thr
    run = 0
    for k, a in enumerate(above):
        run = run + 1 if a else 0
        if run >= persistence:
            return k * dt
    return None


def false_alarms(d: np.ndarray, thr: float, stop_index: int | None = None,
                 start_index: int = 0) -> int:
    """Rising edges of ``d > thr`` in ``[start_index, stop_index)``."""
    a = np.asarray(d[start_index:stop_index], float) > thr
    return int(a[0]) + int(np.sum(a[1:] & ~a[:-1])) if len(a) else 0
