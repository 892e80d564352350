"""Runs in turbulent wind for the wind-estimating scheduled observer: its design as the studies
and the embedded replay use it (the wave preview's error modelled), and one turbulent plant run
read by the instruments into that observer's inputs and measurements.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..identify import identification_for
from ..linearize.noise import DEFAULT_TUNING
from ..models.hydro.database import database_for
from ..models.inflow.wind import run_wind
from ..models.sensors import measure
from ..observer.scheduled import design_scheduled_observer
from .signals import SEA, drift_inputs

__all__ = ["preview_error_std", "design_new_observer", "turbulent_run"]


def preview_error_std(config, horizon_s: float, hs_m: float | None = None) -> float:
    """The std of the configured wave preview's error [m] in the study's sea (what the new
    observer's design models): 0 for a perfect preview, the radar's ``2 (1 - g) m0`` with
    ``g = exp(-horizon / coherence)`` (the horizon the excitation model previews, the
    identification's delay: the one the plant's preview is measured at,
    :func:`fowtfd.models.sensors.measure`), the whole sea ``m0 = (Hs / 4)^2`` without a preview.
    ``hs_m``: the sea's Hs instead of the study's (``SEA["hs"]``, 2.66 m), as a buoy or the
    radar measures it (issue 28: the site's observer scheduled on Hs)."""
    s = config.sensors
    g = math.exp(-horizon_s / s.wave_preview_coherence_s)
    m0 = ((SEA["hs"] if hs_m is None else float(hs_m)) / 4) ** 2
    return math.sqrt({"perfect": 0.0, "radar": 2 * (1 - g) * m0, "none": m0}[s.wave_preview])


def design_new_observer(config, schedule_winds=range(8, 26), turbulence_class: str = "B", *,
                        linear: bool = False, wind_known: bool = False, ident=None, db=None,
                        linear_models: dict | None = None, states: int = 0,
                        hs_m: float | None = None):
    """The new detector's scheduled wind-estimating observer as the study designs it (the
    preview's error modelled; the linear prediction with the cautious noise near rated);
    ``states``: 0 the full model, n its common-basis reduction (:mod:`fowtfd.observer.reduce_scheduled`);
    ``hs_m``: the design at this measured Hs (None: the study's sea): the preview's error
    there (:func:`preview_error_std`), and the platform's process noise (the velocity states'
    "what the models miss", ``platform_accel_std``) times ``max(1, hs_m / SEA["hs"])``: the
    noise was chosen by measurement in the study's sea (Hs 2.66 m,
    :func:`fowtfd.observer.scheduled.design_scheduled_observer`), and the wave loads the linear
    model misses grow with the wave amplitude (an ASSUMPTION of proportionality, checked by
    the innovation's consistency per Hs, docs/site.md); never below the study's in calmer seas.
    The rotor's process noise (the wind estimate's) is left as designed."""
    kw = {}
    if hs_m is not None and hs_m > SEA["hs"]:
        f = float(hs_m) / SEA["hs"]
        kw["tuning"] = dataclasses.replace(DEFAULT_TUNING, platform_accel_std=tuple(
            f * float(x) for x in DEFAULT_TUNING.platform_accel_std))
    if ident is None:
        db = db if db is not None else database_for(config)
        ident = identification_for(db, config.platform.identification_file)
    horizon = ident.excitation.delay_s
    return design_scheduled_observer(config, winds=schedule_winds,
                                     turbulence_class=turbulence_class, ident=ident, db=db,
                                     preview_error_std_m=preview_error_std(config, horizon, hs_m),
                                     preview_error_scale=10.0, nonlinear=not linear,
                                     near_rated_scale=10.0 if linear else None,
                                     wind_known=wind_known, linear_models=linear_models,
                                     states=states, **kw)


def turbulent_run(config, plant, sobs, wind: float, seed: int, run_id, duration_s: float,
                  turbulence_class: str = "B", fault=None):
    """One of the study's runs: the turbulent field (its seed the wave seed), the plant in the
    study's sea, the readings; returns ``(run, readings, U, Y)`` with the new observer's inputs
    ``U`` (blade pitch, generator torque, previewed elevation, and the slow drift's load computed
    from that preview when the model has it) and measurements ``Y``."""
    field = run_wind(config, wind=wind, duration_s=duration_s, turbulence=turbulence_class,
                     turbulence_seed=seed)
    run = plant.run(wind=field, duration_s=duration_s, seed=seed,
                    faults=(fault,) if fault else (), **SEA)
    m = measure(run, seed=seed, run_id=run_id, preview_horizon_s=sobs.delay_s,
                preview_on_grid=True)
    U = np.column_stack([m["blade_pitch"], m["generator_torque"], m["wave_preview"],
                         drift_inputs(config, sobs, m["wave_preview"], run.dt)])
    return run, m, U, np.column_stack([m[n] for n in sobs.output_names])
