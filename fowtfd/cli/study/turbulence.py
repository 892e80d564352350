"""``fowtfd study turbulence``: mooring fault detection in turbulence without a wind sensor."""

from __future__ import annotations

import math

from ...config import load_config
from ...errors import InputError
from ...studies.settings import TurbulenceSettings
from ..common import check_output, values
from .options import add_study_options, settings_from

_HELP = ("Mooring fault detection in turbulence without a wind sensor: the wind-estimating "
         "observer scheduled over 8-25 m/s and a CUSUM whose threshold is set for one false "
         "alarm per --target-years, beside the paper's detector, on healthy hours and fault runs "
         "at 12, 16, 20, 24 m/s (results/turbulence: summary.md/.json, results.h5, a PNG).")

SETTLE_S = TurbulenceSettings.settle_s     # what run_turbulence_study discards of every run

#: the settings class: the defaults and units of the options below
SETTINGS = TurbulenceSettings

USED = {
    "out": dict(default="results/turbulence", help="output directory (results/turbulence)"),
    "wind": dict(dest="winds", type=values, metavar="SPEC"),
    "turbulence_class": {}, "seed": {}, "duration": {}, "hours": {},
    "calibration_runs": {}, "target_years": {}, "preview": {}, "far": {},
    "jobs": {}, "observer_model": {}, "scheduler": {},
    "float32": dict(help="also run every run through the float32 C library of the new "
                    "detector, its CUSUM included, and compare it with the float64 one"),
    "observer_states": {},
    "seeds": {},
    "schedule_winds": {},
}
HINTS = {"winds": "--wind", "turbulence": "--class"}


def add_parser(sub) -> None:
    p = sub.add_parser("turbulence", help="fault detection in turbulence (wind-estimating "
                       "observer, CUSUM)", description=_HELP)
    add_study_options(p, USED, SETTINGS)


def run(args) -> dict:
    from ...studies.turbulence import run_turbulence_study      # lazy: start-up time

    cfg = load_config(args.config)
    per_run_h = (args.duration - SETTLE_S) / 3600
    if not per_run_h > 0:
        raise InputError("--duration", args.duration, f"longer than the {SETTLE_S:g} s every "
                         "run settles for")
    healthy = max(0, math.ceil(args.hours / per_run_h / len(args.winds)))
    check_output(args.out, directory=True)
    return run_turbulence_study(cfg, args.out, settings=settings_from(
        args, USED, SETTINGS, healthy_runs=healthy))
