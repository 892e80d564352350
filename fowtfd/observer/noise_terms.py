"""The noise covariances of one grid point of the scheduled observer, term by term.

Each tuning parameter of :class:`fowtfd.linearize.noise.ObserverTuning` gives one term, a
positive semi-definite unit times its weight, so that the design (:mod:`.scheduled`) sums them and
the autocovariance least squares fit (:mod:`.noise_fit`) takes each as one basis element.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..linearize.noise import ObserverTuning

__all__ = ["ACCEL_TERMS", "NoiseTerm", "noise_covariances", "noise_terms"]


@dataclass(frozen=True)
class NoiseTerm:
    """One term of a grid point's noise covariances, ``weight * unit`` added to ``Q`` (``target``
    "Q", n x n) or to ``R`` ("R", p x p); ``weight`` is the design's (0 for a term it leaves out:
    the wind's for ``wind_known``, the preview's when its error is 0), ``unit`` is PSD."""

    name: str
    target: str
    unit: np.ndarray
    weight: float


#: the velocity states' process-noise terms, in the state order (rotor, surge .. yaw)
ACCEL_TERMS = ("rotor_accel", "surge_accel", "sway_accel", "heave_accel", "roll_accel",
               "pitch_accel", "yaw_accel")


def noise_terms(output_names, n: int, wm, b_preview: np.ndarray, v: float, *,
                dt: float, tuning: ObserverTuning, accel_scale: float, near_rated_scale: float,
                near_rated_until_m_s: float, preview_error_std_m: float,
                preview_error_scale: float, wind_known: bool,
                wind_noise_scale: float = 1.0) -> tuple:
    """The noise covariances of one grid point at the wind ``v`` (``wm`` its
    :class:`.scheduled.WindModel`), one :class:`NoiseTerm` per
    tuning parameter: the measurement variances (one per output), the velocity states'
    ``(std * scale * dt)^2`` (:data:`ACCEL_TERMS`, ``scale`` blended from ``near_rated_scale``
    to ``accel_scale`` above ``near_rated_until_m_s``), the floor on the other states, the wind
    state's ``wind_noise_scale * 2 sigma_R^2 dt / tau`` (its shaping filter's) and the preview
    error's ``preview_error_scale * preview_error_std_m^2 b b^T`` (``b`` the elevation's column of
    the discrete ``B``).  :func:`noise_covariances` sums them; the autocovariance
    least squares fit (:mod:`.noise_fit`) takes each as one basis element."""
    p = len(output_names)
    eye_p, eye_n = np.eye(p), np.eye(n)
    terms = [NoiseTerm(o, "R", np.outer(eye_p[i], eye_p[i]), float(s) ** 2) for i, (o, s) in
             enumerate(zip(output_names, tuning.measurement_std(output_names)))]
    blend = min(max(v - near_rated_until_m_s, 0.0), 1.0)
    scale = near_rated_scale + blend * (accel_scale - near_rated_scale)
    acc = np.concatenate([[tuning.rotor_accel_std],
                          np.asarray(tuning.platform_accel_std, float)]) * scale
    q = (acc * dt) ** 2
    terms += [NoiseTerm(name, "Q", np.outer(eye_n[i], eye_n[i]), float(q[i]))
              for i, name in enumerate(ACCEL_TERMS)]
    floor = np.zeros((n, n))          # every state but the velocities and the wind: the
    floor[range(7, n - 1), range(7, n - 1)] = 1.0   # positions, hydro and low-pass states
    wind = 0.0 if wind_known else wind_noise_scale * 2 * wm.sigma_m_s**2 * dt / wm.tau_s
    b = np.asarray(b_preview, float).reshape(-1, 1)
    terms += [NoiseTerm("state_floor", "Q", floor, float(tuning.state_floor)),
              NoiseTerm("wind", "Q", np.outer(eye_n[n - 1], eye_n[n - 1]), float(wind)),
              NoiseTerm("preview", "Q", b @ b.T,
                        float(preview_error_scale * preview_error_std_m**2))]
    return tuple(terms)


def noise_covariances(terms, n: int, p: int) -> tuple:
    """``(Q, R)``: the sums of ``terms``' ``weight * unit`` (:func:`noise_terms`)."""
    Q, R = np.zeros((n, n)), np.zeros((p, p))
    for t in terms:
        if t.target == "Q":
            Q = Q + t.weight * t.unit
        else:
            R = R + t.weight * t.unit
    return Q, R
