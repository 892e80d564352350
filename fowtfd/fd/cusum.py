r"""A sequential test on the whitened residual, with its threshold set from a false-alarm budget.

**The test** (Basseville & Nikiforov, *Detection of Abrupt Changes*, 1993, sections 2.2 and
7.2): Page's CUSUM of the log-likelihood ratio of a change in the residual's covariance, from the
whitened healthy residual (``d2 = z^T S^-1 z`` ~ chi-square(p)) to ``r`` times its covariance
(``variance_ratio``, 4 by default: a fault that doubles the residual's amplitude):

.. math::  s_k = \tfrac12 (1 - 1/r)\, d2_k - \tfrac p2 \ln r,\qquad
           g_k = \max(0,\ g_{k-1} + s_k),\qquad \text{alarm: } g_k > h.

Healthy, ``E[s] < 0`` and ``g`` keeps returning to 0; after a fault the residual grows and ``g``
climbs at ``E[s]`` per sample.  A fault's residual is a mean change in an unknown direction; the
covariance LLR is the direction-free statistic that catches it (its ``d2`` grows with the mean).

**The threshold from a budget.**  An operator counts false alarms per year, so ``h`` is set for a
target mean time between false alarms ``T_FA`` (one year of operation by default), calibrated on
healthy runs and extrapolated, because a year of simulation is out of reach:

1. the CUSUM of every healthy run is cut into its *excursions* (maximal stretches with ``g > 0``)
   and the maximum of each is kept, with the total healthy time ``T``;
2. the maxima above ``u``, their upper ``tail_fraction`` (10 %, at least 20 of them), are fitted
   by an exponential tail, ``P(M > h | M > u) = exp(-(h - u) / beta)``, ``beta`` their mean
   excess (maximum likelihood);
3. the false-alarm rate at ``h`` is ``lambda(h) = (n_u / T) exp(-(h - u) / beta)``; solving
   ``lambda(h) = 1 / T_FA`` gives ``h = u + beta ln(n_u T_FA / T)``;
4. its uncertainty: ``2 n_u beta_hat / beta`` is chi-square(2 n_u) for exponential excesses, so
   ``beta``'s 90 % interval, and with it ``h``'s (``threshold_90``), is reported beside ``h``.

Why an exponential tail: for increments with a light upper tail the maxima of CUSUM excursions
have one (Siegmund 1985, *Sequential Analysis*, ch. X), and when ``s`` is the true LLR its rate is
exactly 1 (Wald's identity: ``E[e^s] = 1``), i.e. ``beta = 1`` nat.  ``tests/test_cusum.py``
checks the fit (``beta``) and the extrapolation (the false-alarm rate predicted from 2 hours
against the one counted over 400 hours) on synthetic chi-square residuals, where the truth is
known.  The extrapolation factor ``T_FA / T`` is reported with every threshold: it says how far
beyond its data the calibration reaches.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy.stats import chi2

from ..errors import InputError

__all__ = ["CusumParams", "llr_increments", "cusum", "excursion_maxima", "calibrate_cusum",
           "calibrate_from_strata",
           "calibrate_from_excursions",
           "SECONDS_PER_YEAR", "first_alarm"]

SECONDS_PER_YEAR = 365.25 * 86400.0


@dataclass(frozen=True)
class CusumParams:
    p: int                       # residual dimension
    variance_ratio: float        # r of the alternative
    threshold: float             # h [nats]
    target_mtbfa_s: float        # the budget the threshold is set for
    beta: float                  # fitted exponential tail scale [nats]
    u: float                     # tail start [nats]
    rate_above_u_per_s: float
    healthy_seconds: float
    excursions: int
    extrapolation_factor: float
    max_healthy: float           # the largest g seen in calibration
    threshold_90: tuple = (math.nan, math.nan)   # h for beta at its 90 % confidence bounds
    model: str = "exponential"   # "exponential": one tail; "strata": calibrate_from_strata
    floored: bool = False        # h raised to max_healthy (calibrate_from_strata)
    strata: tuple = ()           # per stratum: {weight, seconds, u, beta, rate_above_u_per_s}

    def to_dict(self) -> dict:
        """The fields; those added for :func:`calibrate_from_strata` only when it set them (the
        dict of every other calibration is as before)."""
        d = asdict(self)
        if self.model == "exponential":
            for key in ("model", "floored", "strata"):
                d.pop(key)
        return d


def llr_increments(d2: np.ndarray, p: int, variance_ratio: float = 4.0) -> np.ndarray:
    """``s_k`` of the covariance-change LLR (module docstring)."""
    r = float(variance_ratio)
    if not (math.isfinite(r) and r > 1):
        raise InputError("variance_ratio", variance_ratio, "> 1")
    return 0.5 * (1 - 1 / r) * np.asarray(d2, float) - 0.5 * p * math.log(r)


def cusum(d2: np.ndarray, p: int, variance_ratio: float = 4.0, g0: float = 0.0) -> np.ndarray:
    """Page's CUSUM ``g_k = max(0, g_{k-1} + s_k)`` over ``d2`` (non-finite samples add 0)."""
    s = llr_increments(d2, p, variance_ratio)
    s = np.where(np.isfinite(s), s, 0.0)
    g = np.empty(len(s))
    acc = g0
    for k, v in enumerate(s):
        acc = max(0.0, acc + v)
        g[k] = acc
    return g


def excursion_maxima(g: np.ndarray) -> np.ndarray:
    """The maximum of each maximal stretch of ``g > 0`` (a stretch still open at the end counts)."""
    pos = np.asarray(g) > 0
    if not np.any(pos):
        return np.zeros(0)
    edges = np.diff(np.concatenate([[0], pos.astype(int), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return np.array([g[a:b].max() for a, b in zip(starts, stops)])


def calibrate_cusum(healthy_d2: list, dt: float, p: int, *, variance_ratio: float = 4.0,
                    target_mtbfa_s: float = SECONDS_PER_YEAR,
                    tail_fraction: float = 0.1, min_tail: int = 20) -> CusumParams:
    """The threshold for ``target_mtbfa_s`` between false alarms from healthy ``d2`` series."""
    maxima, T, gmax = [], 0.0, 0.0
    for d2 in healthy_d2:
        g = cusum(d2, p, variance_ratio)
        maxima.append(excursion_maxima(g))
        T += len(d2) * dt
        gmax = max(gmax, float(g.max(initial=0.0)))
    return calibrate_from_excursions(maxima, T, p, variance_ratio=variance_ratio,
                                     target_mtbfa_s=target_mtbfa_s, tail_fraction=tail_fraction,
                                     min_tail=min_tail, max_healthy=gmax)


def calibrate_from_excursions(maxima: list, healthy_seconds: float, p: int, *,
                              variance_ratio: float = 4.0,
                              target_mtbfa_s: float = SECONDS_PER_YEAR,
                              tail_fraction: float = 0.1, min_tail: int = 20,
                              max_healthy: float | None = None) -> CusumParams:
    """:func:`calibrate_cusum` from the healthy CUSUM's excursion maxima (one array per run,
    :func:`excursion_maxima`) and the healthy seconds they came from (what a campaign's rows
    carry, ``fowtfd study site``)."""
    if not (math.isfinite(target_mtbfa_s) and target_mtbfa_s > 0):
        raise InputError("target mean time between false alarms", target_mtbfa_s, "> 0 s")
    T = float(healthy_seconds)
    M = np.sort(np.concatenate([np.asarray(m, float) for m in maxima])) if maxima \
        else np.zeros(0)
    gmax = float(M.max(initial=0.0)) if max_healthy is None else max_healthy
    n_tail = max(min_tail, int(math.ceil(tail_fraction * len(M))))
    if len(M) < n_tail or T <= 0:
        raise InputError("healthy calibration data", f"{len(M)} CUSUM excursions",
                         f"at least {n_tail} excursions (more or longer healthy runs)")
    u = float(M[-n_tail - 1]) if len(M) > n_tail else 0.0
    tail = M[M > u]
    beta = float(np.mean(tail - u))
    rate_u = len(tail) / T
    h = u + beta * math.log(max(rate_u * target_mtbfa_s, 1.0))
    # the exponential MLE's sampling law, 2 n beta_hat / beta ~ chi-square(2 n): beta's and so
    # h's 90 % interval (the tail's start u and the rate above it taken as known)
    nt = len(tail)
    b_lo, b_hi = (2 * nt * beta / chi2.ppf(q, 2 * nt) for q in (0.95, 0.05))
    ln = math.log(max(rate_u * target_mtbfa_s, 1.0))
    return CusumParams(threshold_90=(float(u + b_lo * ln), float(u + b_hi * ln)),p=p, variance_ratio=float(variance_ratio), threshold=float(h),
                       target_mtbfa_s=float(target_mtbfa_s), beta=beta, u=u,
                       rate_above_u_per_s=rate_u, healthy_seconds=T, excursions=int(len(M)),
                       extrapolation_factor=target_mtbfa_s / T, max_healthy=gmax)


def _pot(maxima: list, seconds: float, tail_fraction: float, min_tail: int, where: str):
    M = np.sort(np.concatenate([np.asarray(m, float) for m in maxima])) if maxima \
        else np.zeros(0)
    n_tail = max(min_tail, int(math.ceil(tail_fraction * len(M))))
    if len(M) <= n_tail or not seconds > 0:
        raise InputError(where, f"{len(M)} CUSUM excursions",
                         f"more than {n_tail} excursions (more or longer healthy runs)")
    u = float(M[-n_tail - 1])
    tail = M[M > u]
    return u, float(np.mean(tail - u)), len(tail) / float(seconds), len(tail), M


def _mixture_threshold(fits, target_rate: float) -> float:
    """The ``h`` of ``sum_b w_b rate_b exp(-(h - u_b) / beta_b) = target_rate`` (bisection:
    the left side decreases in ``h``), ``fits`` of ``(w, u, beta, rate_u)``."""
    def rate(h):
        return sum(w * r * math.exp(-max(h - u, 0.0) / b) for w, u, b, r in fits)
    lo = min(u for _, u, _, _ in fits)
    hi = max(u + b * math.log(max(r * w / target_rate, 1.0)) for w, u, b, r in fits) + 1.0
    if rate(lo) <= target_rate:
        return lo
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if rate(mid) > target_rate else (lo, mid)
    return hi


def calibrate_from_strata(strata: list, p: int, *, variance_ratio: float = 4.0,
                          target_mtbfa_s: float = SECONDS_PER_YEAR,
                          tail_fraction: float = 0.1, min_tail: int = 20) -> CusumParams:
    """ONE threshold for a population of conditions calibrated by strata (issue 28: the site).

    ``strata``: one dict per stratum of conditions (a bin of Hs), ``{"maxima": [arrays of a
    run's excursion maxima], "seconds": its healthy seconds, "weight": its share of the
    population's hours}``, the weights summing to 1.  Each stratum's excursions above its own
    start ``u_b`` (the largest ``tail_fraction``, at least ``min_tail``) are fitted by an
    exponential tail as :func:`calibrate_from_excursions` fits one (the peaks-over-threshold
    model of the CUSUM's excursions, whose tail is exponential for a stationary residual); the
    population's rate of excursions above ``h`` is the weighted sum of the strata's, and ``h``
    is where it is one per ``target_mtbfa_s``.  One tail for the pooled excursions instead is
    set by the many calm conditions and falls below the rough ones' (measured at Norway 5:
    21.5 nats against a calibration maximum of 90).  The threshold is then floored at the
    largest CUSUM of the calibration sample (``max_healthy``; ``floored`` says so): an
    excursion above ``h`` in ``T`` calibration seconds means a rate of about ``1 / T`` there,
    far more than the target, whatever the tail model says.  ``threshold_90``: every
    stratum's ``beta`` at its 90 % bounds (the chi-square law of
    :func:`calibrate_from_excursions`), floored alike."""
    if not (math.isfinite(target_mtbfa_s) and target_mtbfa_s > 0):
        raise InputError("target mean time between false alarms", target_mtbfa_s, "> 0 s")
    w_sum = sum(float(s["weight"]) for s in strata)
    if not strata or not all(float(s["weight"]) >= 0 for s in strata) \
            or not abs(w_sum - 1.0) < 1e-9:
        raise InputError("calibration strata weights", [s.get("weight") for s in strata],
                         "one or more weights >= 0 summing to 1")
    fits, out, n_exc, gmax, T = [], [], 0, 0.0, 0.0
    for i, s in enumerate(strata):
        if float(s["weight"]) == 0.0:
            continue
        u, beta, rate_u, nt, M = _pot(s["maxima"], s["seconds"], tail_fraction, min_tail,
                                      f"healthy calibration stratum {i}")
        b_lo, b_hi = (2 * nt * beta / chi2.ppf(q, 2 * nt) for q in (0.95, 0.05))
        fits.append((float(s["weight"]), u, beta, rate_u, b_lo, b_hi))
        out.append({"weight": float(s["weight"]), "seconds": float(s["seconds"]), "u": u,
                    "beta": beta, "rate_above_u_per_s": rate_u, "excursions": len(M),
                    "max_healthy": float(M[-1])})
        n_exc, gmax, T = n_exc + len(M), max(gmax, float(M[-1])), T + float(s["seconds"])
    target = 1.0 / target_mtbfa_s
    h_tail = _mixture_threshold([f[:4] for f in fits], target)
    h90 = tuple(max(_mixture_threshold([(f[0], f[1], f[4 + k], f[3]) for f in fits], target),
                    gmax) for k in (0, 1))
    top = max(range(len(fits)), key=lambda j: fits[j][0] * fits[j][3]
              * math.exp(-max(h_tail - fits[j][1], 0.0) / fits[j][2]))
    return CusumParams(p=p, variance_ratio=float(variance_ratio), threshold=max(h_tail, gmax),
                       target_mtbfa_s=float(target_mtbfa_s), beta=fits[top][2], u=fits[top][1],
                       rate_above_u_per_s=fits[top][3], healthy_seconds=T, excursions=n_exc,
                       extrapolation_factor=target_mtbfa_s / T, max_healthy=gmax,
                       threshold_90=h90, model="strata", floored=bool(gmax > h_tail),
                       strata=tuple(out))


def first_alarm(g: np.ndarray, threshold: float, start_index: int = 0) -> int | None:
    """Index of the first ``g > threshold`` at or after ``start_index`` (None if none)."""
    k = np.flatnonzero(np.asarray(g)[start_index:] > threshold)
    return None if len(k) == 0 else int(start_index + k[0])
