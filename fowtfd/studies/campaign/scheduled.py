"""The campaign detector ``scheduled``: the detector of ``fowtfd study turbulence`` on a campaign's
runs (issue 28: ``fowtfd study site --detector scheduled``).

The observer is the wind-estimating one scheduled over ``schedule_min_m_s``-``schedule_max_m_s``
(:func:`fowtfd.runs.turbulent.design_new_observer`: the turbulence study's design, its wave
preview's error modelled for that study's sea, the nonlinear prediction, no wind measurement),
designed ONCE per worker process and configuration (about 27 s of CPU here, then kept), run
through its generated C library (:func:`fowtfd.targets.scheduled_c.run_compiled`) from the wind
of the task.  Its residual is whitened by its own innovation covariance (the ``d2`` of the
library): no calibration sample is needed for the whitening.  The statistic is Page's CUSUM of
``d2`` (:func:`fowtfd.fd.cusum.cusum`, ``variance_ratio``) from ``settle_s``; ``threshold_nats``
is ONE number for the campaign (default 1e9: never alarming), set by the caller from the healthy
excursions this detector records (``scheduled_excursions``, as ``sitecusum`` does;
:func:`fowtfd.fd.cusum.calibrate_from_excursions`).

The instruments are read as the turbulence study reads them (:func:`fowtfd.runs.turbulent
.turbulent_run`: :func:`fowtfd.models.sensors.measure` with the observer's preview horizon, its
noise seeded by the task's ``noise_seed``; the campaign's ``sensor_noise`` does not switch it
off), the plant's run being the campaign's (the task's wind, turbulence, sea state and heading).
The campaign's own observer (of the task's grid wind) is not used.

``hs_bin_m`` (0: off, the design of before): the design's preview error at the task's Hs, the
sea state an operator measures (a buoy, the wave radar), rounded to the centre of its
``hs_bin_m`` bin (one design per bin; the linear models of a heading shared by its bins: only
the Kalman gains are designed again), instead of the turbulence study's Hs 2.66 m, and its
platform process noise scaled with that Hs (:func:`fowtfd.runs.turbulent.design_new_observer`);
a bin centred at or below 2.66 m keeps the design of before (never below the study's sea).
The innovation covariance, and with it the CUSUM's normalization, then follows the sea state.  ``scheduled_nis``: the normalised
innovation squared per output, the mean of ``d2 / p`` over the healthy span (1 for a
consistent filter).  A new setting at its default is left out of the task's settings, so
every task id of before is unchanged.
"""

from __future__ import annotations

import json
import math

import numpy as np

from ...errors import InputError
from ...fd.cusum import cusum, excursion_maxima
from ...identify import identification_for
from ...identify.heading import at_heading
from ...models.hydro.database import database_for
from ...models.hydro.headings import heading_table_for
from ...models.sensors import measure
from ...runs.signals import SEA, drift_inputs
from ...runs.turbulent import design_new_observer
from ...targets.scheduled_c import run_compiled
from .detectors import Detector, register, standard_columns

__all__ = ["ScheduledDetector", "scheduled_observer", "heading_bin", "hs_bin"]

_OBSERVERS: dict = {}          # (config hash, schedule, class, heading, Hs) -> the observer
_MAX_OBSERVERS = 32           # about 10 MB each (22 grid points of 108 states)
_LINEAR: dict = {}             # (config hash, heading) -> {wind: linear model}
#: the settings added since the detector's first version, with their "off" defaults: left out
#: of a task's settings at that default (the task ids of before)
_ADDED = {"hs_bin_m": 0.0}


def scheduled_observer(config, config_hash: str, lo: float, hi: float, turbulence_class: str,
                       heading_deg: float | None = None, hs_m: float | None = None):
    """The turbulence study's scheduled observer over the integer winds ``lo``-``hi`` m/s for
    ``config`` (its C library built), designed once per process (kept in a module cache).
    ``heading_deg``: its excitation model (and preview horizon) at that wave heading
    (:func:`fowtfd.identify.heading.at_heading`, the heading table of ``config``; in the
    linearization and the nonlinear prediction alike) instead of the identification's own.
    ``hs_m``: the preview's error modelled at that Hs (None: the turbulence study's sea)."""

    key = (config_hash, lo, hi, turbulence_class, heading_deg, hs_m)
    if key not in _OBSERVERS:
        db = database_for(config)
        ident = identification_for(db, config.platform.identification_file)
        if heading_deg is not None:
            ident = at_heading(ident, db, heading_table_for(config, db), heading_deg)
        lin_key = (config_hash, heading_deg)
        while lin_key not in _LINEAR and len(_LINEAR) >= _MAX_OBSERVERS:
            _LINEAR.pop(next(iter(_LINEAR)))
        sobs = design_new_observer(config, range(int(lo), int(hi) + 1), turbulence_class,
                                   ident=ident, db=db, hs_m=hs_m,
                                   linear_models=_LINEAR.setdefault(lin_key, {}))
        run_compiled(sobs, np.zeros((1, len(sobs.input_names))),
                     np.zeros((1, len(sobs.output_names))))          # its library built
        while len(_OBSERVERS) >= _MAX_OBSERVERS:
            _OBSERVERS.pop(next(iter(_OBSERVERS)))
        _OBSERVERS[key] = sobs
    return _OBSERVERS[key]


def hs_bin(hs_m: float, bin_m: float) -> float:
    """The centre of ``hs_m``'s bin ``[k bin_m, (k + 1) bin_m)`` (one design per bin)."""
    k = math.floor(float(hs_m) / bin_m)
    return float(f"{(k + 0.5) * bin_m:.9g}")


def heading_bin(heading_deg: float, bin_deg: float) -> float:
    """``heading_deg`` wrapped to (-180, 180] and rounded to the ``bin_deg`` grid (one design
    per bin)."""
    h = 180.0 - float(np.mod(180.0 - heading_deg, 360.0))
    return float(f"{round(h / bin_deg) * bin_deg:.9g}")


class ScheduledDetector(Detector):
    """The turbulence study's detector as a campaign detector (module docstring).  A row carries
    the healthy CUSUM's excursion maxima over ``[settle_s, fault or end)``
    (``scheduled_excursions``), its healthy seconds and outputs, the largest CUSUM, the samples
    whose wind estimate left the schedule (clipped) and the wind estimate's error std."""

    name = "scheduled"
    #: the schedule: fowtfd.studies.settings.TurbulenceSettings.schedule_winds (8-25 m/s); the
    #: design's turbulence class: the study's default "B" (the covariance of the wind state)
    settings = {"threshold_nats": (float, 1e9, 0.0, 1e12),
                "variance_ratio": (float, 4.0, 1.000001, 1e6),
                "schedule_min_m_s": (float, 8.0, 3.0, 25.0),
                "schedule_max_m_s": (float, 25.0, 4.0, 30.0),
                "design_class": (str, "B", ("A+", "A", "B", "C"), None),
                "excitation": (str, "database", ("database", "sea"), None),
                "heading_bin_deg": (float, 10.0, 0.1, 180.0),
                "hs_bin_m": (float, 0.0, 0.0, 20.0)}
    columns = {"scheduled_max_nats": "float64", "scheduled_excursions": "string",
               "scheduled_healthy_s": "float64", "scheduled_outputs": "int64",
               "scheduled_outside_envelope": "int64", "scheduled_wind_error_std": "float64",
               "scheduled_nis": "float64"}

    def check_settings(self, raw, where):
        out = super().check_settings(raw, where)
        if not out["schedule_max_m_s"] >= out["schedule_min_m_s"] + 1.0:
            raise InputError(f"{where}.schedule_max_m_s", out["schedule_max_m_s"],
                             f"at least schedule_min_m_s + 1 = {out['schedule_min_m_s'] + 1:g}")
        for key, off in _ADDED.items():
            if out[key] == off:
                del out[key]
        return out

    def calibrate(self, settings, data):
        return None                   # whitened by its own innovation covariance

    def evaluate(self, settings, state, ctx):

        config = ctx.config if ctx.config is not None else ctx.run.config
        heading = None
        if settings["excitation"] == "sea":          # the task's wave heading, binned
            h = ctx.task.wave_heading_deg
            heading = heading_bin(config.sea.heading_deg if h is None else h,
                                  settings["heading_bin_deg"])
        hs = None
        if settings.get("hs_bin_m", 0.0) > 0.0:        # the task's Hs, binned
            hs = hs_bin(config.sea.hs_m if ctx.task.hs_m is None else ctx.task.hs_m,
                        settings["hs_bin_m"])
            hs = hs if hs > SEA["hs"] else None         # never below the study's sea
        sobs = scheduled_observer(config, ctx.task.config_hash, settings["schedule_min_m_s"],
                                  settings["schedule_max_m_s"], settings["design_class"],
                                  heading, hs)
        run = ctx.run
        m = measure(run, seed=ctx.task.noise_seed, run_id=0, preview_horizon_s=sobs.delay_s,
                    preview_on_grid=True)
        U = np.column_stack([m["blade_pitch"], m["generator_torque"], m["wave_preview"],
                             drift_inputs(config, sobs, m["wave_preview"], run.dt)])
        Y = np.column_stack([m[n] for n in sobs.output_names])
        o = run_compiled(sobs, U, Y, wind0=float(ctx.task.wind_m_s))
        d2 = np.asarray(o["d2"], float)               # NaN where no update: the CUSUM holds
        k0, p = ctx.k_settle, len(sobs.output_names)
        g = np.zeros(len(d2))
        g[k0:] = cusum(d2[k0:], p, settings["variance_ratio"])
        cols = standard_columns(g, settings["threshold_nats"], ctx)
        stop = len(g) if ctx.k_fault is None else ctx.k_fault
        err = o["wind_hat"][k0:] - np.asarray(run.wind, float)[k0:len(o["wind_hat"])]
        cols.update(scheduled_max_nats=float(np.max(g[k0:])) if len(g) > k0 else math.nan,
                    scheduled_excursions=json.dumps([float(x) for x in
                                                     excursion_maxima(g[k0:stop])]),
                    scheduled_healthy_s=max(stop - k0, 0) * ctx.dt, scheduled_outputs=p,
                    scheduled_outside_envelope=int(o["outside_envelope"]),
                    scheduled_wind_error_std=float(np.std(err)) if len(err) else math.nan,
                    scheduled_nis=_nis(d2[k0:stop], p))
        return cols, {"g": g, "d2": d2, "z": o["z"]}


def _nis(d2, p: int) -> float:
    """The normalised innovation squared per output: the mean of the finite ``d2 / p``."""
    d = np.asarray(d2, float)
    d = d[np.isfinite(d)]
    return float(np.mean(d) / p) if len(d) else math.nan


register(ScheduledDetector())
