"""The noise model of the linear model: the measurement noise of each measured output and the
process noise on the velocity states (what a Kalman design weighs by, and what a balanced
truncation for an observer normalises by, :mod:`fowtfd.linearize.reduce`).

Values and their sources: :mod:`fowtfd.observer.kalman`'s module docstring (the encoder, RTK GNSS
and motion reference unit's stds; the process noise tuned for a consistent filter on the healthy
16 m/s paper case, ``tests/test_observer.py``).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..config import SensorsConfig
from ..errors import InputError

__all__ = ["DEFAULT_TUNING", "MEASURED_OUTPUTS", "ObserverTuning", "check_schedule",
           "scheduled_noise"]

#: the outputs whose measurement noise :class:`ObserverTuning` holds (the field ``<name>_std``)
MEASURED_OUTPUTS = ("rotor_speed", "surge", "sway", "heave", "roll", "pitch", "yaw",
                    "nacelle_acceleration_fa", "nacelle_acceleration_ss")


#: the declared instruments (``[sensors]``): the paper observer's measurement noise is theirs
_SENSORS = SensorsConfig()


@dataclass(frozen=True)
class ObserverTuning:
    rotor_speed_std: float = _SENSORS.rotor_speed_std_rad_s     # rad/s
    surge_std: float = _SENSORS.gnss_horizontal_std_m           # m
    # the IMU's 0.01 deg (imu_roll_pitch_std_deg) rounded: radians(0.01) = 1.745e-4; the
    # paper study's gain and numbers are those of 1.7e-4
    pitch_std: float = 1.7e-4              # rad
    # the outputs beyond the paper's three, from the same instruments as
    # fowtfd.fd.isolability.sensor_stds: GNSS horizontal (sway), vertical (heave) and compass
    # (yaw), the IMU (roll)
    sway_std: float = _SENSORS.gnss_horizontal_std_m            # m
    heave_std: float = _SENSORS.gnss_vertical_std_m             # m
    roll_std: float = math.radians(_SENSORS.imu_roll_pitch_std_deg)     # rad
    yaw_std: float = math.radians(_SENSORS.gnss_yaw_std_deg)            # rad
    # the nacelle accelerometer (a flexible tower's outputs, fowtfd.models.tower)
    nacelle_acceleration_fa_std: float = _SENSORS.accelerometer_std_m_s2   # m/s^2
    nacelle_acceleration_ss_std: float = _SENSORS.accelerometer_std_m_s2   # m/s^2
    rotor_accel_std: float = 2e-3          # rad/s^2
    platform_accel_std: tuple = (2e-3, 2e-3, 2e-3, 2e-5, 2e-5, 2e-5)   # m/s^2, rad/s^2
    # the flexible tower's modal rates (fowtfd.models.tower; each coordinate is the tower top's
    # deflection in m, the mode shapes being 1 at the top): what the model leaves out of the
    # tower's loads (turbulence over the rotor, the blades' flexibility) taken at the platform's
    # translational level above, 2e-3 m/s^2; the rigid model has no such state (unchanged)
    tower_accel_std: float = 2e-3          # m/s^2
    state_floor: float = 1e-10

    def accel_std(self, columns: int = 7) -> np.ndarray:
        """The process noise's stds of ``columns`` noise inputs: rotor, surge..yaw
        accelerations, then ``columns - 7`` tower modal accelerations (``tower_accel_std``)."""
        return np.concatenate([[self.rotor_accel_std], np.asarray(self.platform_accel_std, float),
                               np.full(columns - 7, float(self.tower_accel_std))])

    def measurement_std(self, outputs) -> np.ndarray:
        """The measurement noise std of each of ``outputs`` (SI units): the field
        ``<output>_std`` (:data:`MEASURED_OUTPUTS`)."""
        table = {o: getattr(self, f"{o}_std") for o in MEASURED_OUTPUTS}
        try:
            return np.array([table[o] for o in outputs])
        except KeyError as exc:
            raise InputError("observer outputs", list(outputs),
                             f"measured outputs among {sorted(table)}") from exc


DEFAULT_TUNING = ObserverTuning()


def check_schedule(schedule) -> tuple:
    """``schedule`` as a tuple of ``(wind, ObserverTuning, wind_noise_scale, preview_variance)``
    at increasing winds, or an :class:`InputError` naming it."""
    try:
        out = tuple((float(w), t, float(s), float(p)) for w, t, s, p in schedule)
    except (TypeError, ValueError) as exc:
        raise InputError("noise_schedule", repr(schedule)[:80], "(wind [m/s], ObserverTuning, "
                         "wind_noise_scale, preview variance [m^2]) per wind") from exc
    ws = [w for w, *_ in out]
    if any(not isinstance(t, ObserverTuning) for _, t, _, _ in out) or \
            any(b <= a for a, b in itertools.pairwise(ws)) or \
            any(not (math.isfinite(x) and x >= 0) for _, _, s, p in out for x in (s, p)):
        raise InputError("noise_schedule", ws, "increasing winds, each with an ObserverTuning "
                         "and finite non-negative scales")
    return out


def scheduled_noise(schedule, v: float) -> tuple:
    """The noise model at the wind ``v`` [m/s] from a per-wind ``schedule`` of
    ``(wind, tuning, wind_noise_scale, preview_variance)``: every variance (the squared
    standard deviations of the tuning, the wind scale, the preview's variance) interpolated
    linearly between the two nearest winds, held at the ends.  Variances, not standard
    deviations, because the covariances are linear in them
    (:func:`fowtfd.observer.scheduled.noise_terms`) and a fitted zero stays one.  Returns ``(ObserverTuning, wind_noise_scale, preview_variance)``."""
    ws = np.array([w for w, *_ in schedule])
    j = int(np.searchsorted(ws, v))
    if j == 0 or j == len(ws):
        i = j = 0 if j == 0 else len(ws) - 1
        a = 0.0
    else:
        i, a = j - 1, (v - ws[j - 1]) / (ws[j] - ws[j - 1])
    (_, ti, si, pi), (_, tj, sj, pj) = schedule[i], schedule[j]

    def mix(x, y, square=True):
        if isinstance(x, tuple):
            return tuple(mix(p, q, square) for p, q in zip(x, y))
        if not square:
            return (1 - a) * x + a * y
        return math.sqrt((1 - a) * x * x + a * y * y)

    fields = {f: mix(getattr(ti, f), getattr(tj, f), f != "state_floor")
              for f in ti.__dataclass_fields__}
    return ObserverTuning(**fields), mix(si, sj, False), mix(pi, pj, False)
