"""What the observers are fed: a plant run read by the configured instruments, and the healthy
calibration residuals a threshold is set on.

Shared by every study (the paper's, the turbulence studies, isolation), the campaign's tasks and
the embedded replay: one definition of the observer's inputs ``U`` (blade pitch, the wind as the
observer is told it, generator torque, previewed elevation, the slow drift's load from that
preview) and measurements ``Y``, and of the calibration runs' seeds (``seed + 1000 + i``).
"""

from __future__ import annotations


import numpy as np

from ..config import PAPER_SEA, Config
from ..errors import InputError
from ..models.hydro.qtf import slow_drift_inputs
from ..models.rotor import operating_point
from ..models.sensors import axial_induction, measure, noiseless
from ..models.simulate import Plant
from .progress import step_logger

__all__ = ["SEA", "WIND_SOURCES", "measured", "drift_inputs", "observe",
           "calibration_residuals", "calibration_residual"]


#: the paper's JONSWAP sea as Plant.run's keywords (gamma: the plant's default, PAPER_SEA's)
SEA = dict(hs=PAPER_SEA.hs_m, tp=PAPER_SEA.tp_s)


WIND_SOURCES = ("rews", "anemometer", "anemometer-ntf", "mean")


def _ntf(config, wind: float) -> float:
    """The steady nacelle transfer function's factor at ``wind``: ``1 - k a`` with ``a`` the
    momentum-theory induction of the operating point's thrust coefficient (what an operator's
    calibrated nacelle anemometer divides by)."""
    a = float(axial_induction(config, operating_point(config, wind).thrust_N, wind))
    return 1 - config.sensors.anemometer_induction_fraction * a


def measured(run, obs, seed: int, run_id: int, sensor_noise: bool = True,
             wind_source: str = "rews", m=None):
    """Observer inputs U (blade pitch, wind, generator torque, previewed elevation, and the
    slow-drift load computed from it if the model has it, :func:`drift_inputs`) and
    measurements Y (``obs.output_names``), all read from the configured instruments
    (:mod:`fowtfd.models.sensors`; noise-free with ``sensor_noise=False``).

    ``wind_source``: what the observer is told the wind is: ``rews`` the true rotor-effective
    wind (the paper's assumption), ``anemometer`` the nacelle anemometer as read,
    ``anemometer-ntf`` the same divided by the steady nacelle transfer function of the operating
    point (its mean induction bias removed, as a calibrated anemometer is), ``mean`` the constant
    wind of the observer's operating point.  ``m``: the run's readings if already taken (the
    same seeds and preview horizon), not taken again."""
    if wind_source not in WIND_SOURCES:
        raise InputError("--observer-wind", wind_source, f"one of {', '.join(WIND_SOURCES)}")
    if m is None:
        s = run.config.sensors if sensor_noise else noiseless(run.config.sensors)
        m = measure(run, s, seed=seed, run_id=run_id, preview_horizon_s=obs.delay_s)
    wind = {"rews": lambda: run.wind, "anemometer": lambda: m["anemometer"],
            "anemometer-ntf": lambda: m["anemometer"] / _ntf(run.config, float(obs.u_op[1])),
            "mean": lambda: np.full(len(run.time), obs.u_op[1])}[wind_source]()
    U = np.column_stack([m["blade_pitch"], wind, m["generator_torque"], m["wave_preview"],
                         drift_inputs(run.config, obs, m["wave_preview"], run.dt)])
    Y = np.column_stack([m[n] for n in obs.output_names])
    return U, Y


def drift_inputs(config, obs, preview, dt: float) -> np.ndarray:
    """The slow-drift inputs of ``obs`` (none for a model without them) from the preview it is
    given: Newman's load by the causal FIR of :class:`fowtfd.models.hydro.qtf.SlowDriftFilter`
    over the observer's own preview ``obs.delay_s``, never from the plant's wave components."""
    return slow_drift_inputs(obs.input_names, config.plant.mean_drift_file, preview, dt=dt,
                             preview_s=obs.delay_s)


def calibration_residuals(config: Config, obs, wind: float, *, seed: int = 1, runs: int = 2,
                          plant=None, duration_s: float = 1600.0, settle_s: float = 200.0,
                          sensor_noise: bool = True, progress: bool = False) -> list:
    """Observer residuals of ``runs`` healthy plant runs (seeds ``seed + 1000 + i``)."""
    plant = plant if plant is not None else Plant(config)
    out = []
    for i in range(runs):
        _log(f"healthy calibration run {i + 1}/{runs} (seed {seed + 1000 + i})", progress)
        out.append(calibration_residual(plant, obs, wind, i, seed=seed, duration_s=duration_s,
                                        settle_s=settle_s, sensor_noise=sensor_noise))
    return out


def calibration_residual(plant, obs, wind: float, i: int, *, seed: int = 1,
                         duration_s: float = 1600.0, settle_s: float = 200.0,
                         sensor_noise: bool = True):
    """The ``i``-th run of :func:`calibration_residuals` alone (its residual after settling)."""
    run = plant.run(wind=wind, duration_s=duration_s, seed=seed + 1000 + i, **SEA)
    k = int(round(settle_s / plant.dt))
    return observe(run, obs, seed, 1000 + i, sensor_noise)[2]["z"][k:]


def observe(run, obs, seed: int, run_id: int, sensor_noise: bool, wind_source: str = "rews"):
    """``(U, Y, observer output)`` of one plant run (:func:`measured`, then ``obs.run``)."""
    U, Y = measured(run, obs, seed, run_id, sensor_noise, wind_source)
    return U, Y, obs.run(U, Y)


_log = step_logger("study paper")
