r"""Short-crested and two-peaked seas: components per (frequency, direction), and their loads.

The sea (``[sea]``, :class:`fowtfd.config.SeaConfig`) is the wind sea (the run's JONSWAP ``Hs``,
``Tp``, ``gamma``) with its mean heading, and optionally a swell (a second JONSWAP component with
its own ``Hs``, ``Tp``, ``gamma``, heading), each spread over directions by

.. math::  S(\omega, \theta) = S(\omega)\, D(\theta - \bar\theta), \qquad
    D(\theta) = \frac{\Gamma(s + 1)}{2\sqrt{\pi}\,\Gamma(s + \tfrac12)}\cos^{2s}\frac{\theta}{2},
    \quad |\theta| \le \pi,

the cos-2s spreading of DNV-RP-C205 (sec. 3.5.8.4; the normalisation makes ``int D = 1`` over
the circle).  Headings follow OpenFAST's ``WaveDir``: the direction the waves travel to, from +x
towards +y.

**Discretisation.**  ``directions`` equal bins of width ``spreading_range_deg / directions``
centred on ``theta_j`` around the mean heading (the middle one on it for an odd count); bin ``j``
carries ``w_j = int_bin D`` (Gauss-Legendre, 16 points per bin), renormalised to ``sum w_j = 1`` (the
range holds all of the variance; :func:`spreading_weights` reports the fraction a narrower range
cut off).  Components ``a_kj = sqrt(2 S(omega_k) d omega w_j)`` on the record's frequency grid
(:func:`fowtfd.models.waves.wave_components`'s), phases uniform in ``[0, 2 pi)``: the wind sea's
from ``default_rng(seed)`` drawn as a (frequency, direction) array over every ``k`` of the grid
(one direction: the very draw of a long-crested sea), the swell's from ``default_rng([seed, 1])``
(independent of the wind sea's: adding a swell leaves the wind sea's phases as they were).

**Loads.**  ``F(t) = Re sum_k sum_j X(omega_k, theta_j) a_kj e^{i(omega_k t + phi_kj)}`` with ``X``
from the heading table (:mod:`.hydro.headings`: linear in the complex value between headings,
magnitude and unwrapped phase in frequency).  The directions of a frequency are summed first,
``C_k = sum_j X(omega_k, theta_j) a_kj e^{i phi_kj}``, then one inverse FFT per DOF: the cost of a
long-crested sea's (the summing is ``K J`` products).  At the reference point every direction's
elevation is in phase with its own component, so the elevation (and the preview of
:meth:`~.simulate.SimulationResult.elevation_at`) is the same sum without ``X``
(:func:`fowtfd.models.waves.at_reference_point`).

The default ``[sea]`` (one direction, heading 0, no swell) never comes here: the plant draws the
long-crested sea of :func:`fowtfd.models.waves.wave_components` as before, bit for bit.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.special import gammaln

from ..errors import InputError
from .waves import WaveComponents, check_sea, directional_record, jonswap

__all__ = ["cos2s", "spreading_weights", "directional_components", "directional_record"]


def cos2s(theta_rad, s: float) -> np.ndarray:
    """DNV-RP-C205's cos-2s spreading ``D(theta)`` [1/rad] of the angle from the mean heading
    (module docstring), zero outside ``|theta| <= pi``."""
    th = np.asarray(theta_rad, float)
    c = math.exp(gammaln(s + 1) - gammaln(s + 0.5)) / (2 * math.sqrt(math.pi))
    inside = np.abs(th) <= math.pi
    return np.where(inside, c * np.abs(np.cos(th / 2)) ** (2 * s), 0.0)


def spreading_weights(s: float, directions: int, range_deg: float = 360.0
                      ) -> tuple[np.ndarray, np.ndarray, float]:
    """Bin centres [deg from the mean heading], weights (sum 1) and the fraction of ``D``'s
    integral the range holds (before the renormalisation).  One direction: ``([0], [1], 1)``."""
    if directions < 1:
        raise InputError("sea.directions", directions, "an integer >= 1")
    if directions == 1:
        return np.zeros(1), np.ones(1), 1.0
    if not 0 < range_deg <= 360:
        raise InputError("sea.spreading_range_deg", range_deg, "(0, 360] deg")
    centre = (np.arange(directions) - (directions - 1) / 2) * (range_deg / directions)   # deg
    width = math.radians(range_deg) / directions
    x, gw = np.polynomial.legendre.leggauss(16)
    w = np.array([np.sum(gw * cos2s(math.radians(c) + x * width / 2, s)) * width / 2
                  for c in centre])
    held = float(w.sum())
    return centre, w / held, held


def _wrap(deg: np.ndarray) -> np.ndarray:
    """Headings in (-180, 180]."""
    out = np.mod(np.asarray(deg, float) + 180.0, 360.0) - 180.0
    return np.where(out == -180.0, 180.0, out)


def _spread(hs, tp, gamma, heading, s, sea, rng, dw, k) -> tuple[np.ndarray, ...]:
    """One spread JONSWAP component on the grid ``k dw``: flat (omega, amplitude, phase,
    direction), the phases drawn as a (frequency, direction) array over every ``k``."""
    offs, wts, _ = spreading_weights(s, sea.directions, sea.spreading_range_deg)
    w = k * dw
    phase = rng.uniform(0.0, 2 * math.pi, size=(len(w), len(wts)))
    amp = np.sqrt(2 * jonswap(w, hs, tp, gamma)[:, None] * dw * wts[None, :])
    dirs = np.broadcast_to(_wrap(heading + offs)[None, :], amp.shape)
    return (np.broadcast_to(w[:, None], amp.shape), amp, phase, dirs)


def directional_components(sea, hs: float, tp: float, *, seed: int, record_s: float,
                           omega_band: tuple[float, float], gamma: float) -> WaveComponents:
    """The components of ``sea`` (a :class:`~fowtfd.config.SeaConfig`) with the wind sea ``hs``,
    ``tp``, ``gamma``, on the grid of a ``record_s`` record inside ``omega_band`` (module
    docstring)."""
    check_sea(hs, tp, gamma)
    dw = 2 * math.pi / record_s
    k = np.arange(1, int(omega_band[1] / dw) + 1)
    keep = k * dw >= omega_band[0]
    parts = [_spread(hs, tp, gamma, sea.heading_deg, sea.spreading_exponent, sea,
                     np.random.default_rng(seed), dw, k)]
    if sea.swell_hs_m > 0:
        check_sea(sea.swell_hs_m, sea.swell_tp_s, sea.swell_gamma)
        parts.append(_spread(sea.swell_hs_m, sea.swell_tp_s, sea.swell_gamma,
                             sea.swell_heading_deg, sea.swell_spreading_exponent, sea,
                             np.random.default_rng([seed, 1]), dw, k))
    flat = [np.concatenate([p[i][keep].ravel() for p in parts]) for i in range(4)]
    desc = dataclasses.asdict(sea)
    return WaveComponents(omega=flat[0], amplitude=flat[1], phase=flat[2], record_s=record_s,
                          hs_m=hs, tp_s=tp, gamma=gamma, seed=int(seed), direction_deg=flat[3],
                          sea=desc)
