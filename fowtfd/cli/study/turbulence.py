"""``fowtfd study turbulence``: mooring fault detection in turbulence without a wind sensor."""

from __future__ import annotations

import math

from ...config import load_config
from ...errors import InputError
from ..common import check_output, progress_kwargs
from .options import add_study_options

_HELP = ("Mooring fault detection in turbulence without a wind sensor: the wind-estimating "
         "observer scheduled over 8-25 m/s and a CUSUM whose threshold is set for one false "
         "alarm per --target-years, beside the paper's detector, on healthy hours and fault runs "
         "at 12, 16, 20, 24 m/s (results/turbulence: summary.md/.json, results.h5, a PNG).")

WINDS = [12.0, 16.0, 20.0, 24.0]
SETTLE_S = 200.0            # what run_turbulence_study discards of every run

USED = {
    "out": dict(default="results/turbulence", help="output directory (results/turbulence)"),
    "winds_turb": dict(dest="winds", default=WINDS),
    "turbulence_class": {}, "seed": {}, "duration": {}, "hours": {},
    "calibration_runs_turb": dict(dest="calibration_runs", metavar="N"),
    "target_years": {}, "preview": {},
    "jobs": {}, "observer_model": {}, "scheduler": {},
    "float32": dict(help="also run every run through the float32 C library of the new "
                    "detector, its CUSUM included, and compare it with the float64 one"),
    "observer_states": {},
    "seeds": dict(help="fault runs per fault and wind (default: the study's, 2)"),
    "schedule_winds": {},
}
HINTS = {"winds": "--turbulence-winds", "calibration_runs": "--turbulence-calibration-runs",
         "turbulence": "--class"}


def add_parser(sub) -> None:
    p = sub.add_parser("turbulence", help="fault detection in turbulence (wind-estimating "
                       "observer, CUSUM)", description=_HELP)
    add_study_options(p, USED)


def run(args) -> dict:
    from ...studies.turbulence import run_turbulence_study      # lazy: start-up time

    cfg = load_config(args.config)
    per_run_h = (args.duration - SETTLE_S) / 3600
    if not per_run_h > 0:
        raise InputError("--duration", args.duration, f"longer than the {SETTLE_S:g} s every "
                         "run settles for")
    healthy = max(0, math.ceil(args.hours / per_run_h / len(args.winds)))
    check_output(args.out, directory=True)
    given = {k: v for k, v in (("fault_seeds", args.seeds),
                               ("schedule_winds", args.schedule_winds)) if v is not None}
    return run_turbulence_study(cfg, args.out, winds=args.winds,
                                turbulence_class=args.turbulence_class, seed=args.seed,
                                duration_s=args.duration, healthy_runs=healthy,
                                calibration_runs=args.calibration_runs,
                                target_years=args.target_years,
                                preview=args.preview, jobs=args.jobs,
                                observer_model=args.observer_model,
                                scheduler=args.scheduler, float32=args.float32,
                                observer_states=args.observer_states, **given,
                                **progress_kwargs(args))
