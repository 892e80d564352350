"""``fowtfd study site``: mooring fault detection over a site's metocean conditions."""

from __future__ import annotations

import math

from ...errors import InputError
from ...studies.settings import SiteSettings
from ..common import check_input, check_output
from .options import add_study_options, settings_from

_HELP = ("Mooring fault detection over a site's metocean conditions: the site's joint "
         "distribution of wind, Hs and Tp (--site norway5: Li, Gao & Moan, OMAE2013-10156) or "
         "a CSV of samples (--csv), sampled with --seed; ONE CUSUM threshold calibrated on a "
         "sample of healthy runs of the site, then false alarms per year of the site and the "
         "detection delay of every fault (lines 1-3 at the fairlead, anchor drags) in every "
         "sampled condition, mapped by wind-wave misalignment.  Runs on the campaign engine "
         "and resumes: run it again with the same options (results/site: report.md, "
         "summary.json, results.h5, site_map.png, docs/site.md).")

#: the settings class: the defaults and units of the options below
SETTINGS = SiteSettings

USED = {
    "out": dict(default="results/site", help="output directory (results/site)"),
    "site": {}, "csv": {}, "csv_wind_height": {}, "seed": {}, "duration": {},
    "hours": dict(help="healthy test hours of the site in all (4; the issue's target is 100)"),
    "calibration_samples": {}, "fault_samples": {},
    "turbulence_class": dict(choices=["none", "A+", "A", "B", "C"]),
    "wind_bin": {}, "misalignment_mean": {}, "misalignment_std": {}, "target_years": {},
    "whitening": {}, "detector": {}, "excitation": {},
    "schedule_min": {}, "hs_bin": {}, "threshold_model": {}, "calibration_tail_hs": {},
    "calibration_tail_samples": {}, "unmonitored_hs": {}, "unmonitored_tp": {},
    "jobs": dict(help="local dask workers (default: one per CPU); the results do not depend "
                 "on it"),
    "scheduler": {},
}
HINTS = {"calibration_runs": "--calibration-samples", "seeds": "--fault-samples"}


def add_parser(sub) -> None:
    p = sub.add_parser("site", help="fault detection over a site's metocean conditions",
                       description=_HELP)
    add_study_options(p, USED, SETTINGS)


def run(args) -> dict:
    from ...studies.site import run_site_study      # lazy: start-up time

    per_run_h = (args.duration - SETTINGS.settle_s) / 3600
    if not per_run_h > 0:
        raise InputError("--duration", args.duration, f"longer than the {SETTINGS.settle_s:g} s "
                         "every run settles for")
    if not (math.isfinite(args.hours) and args.hours >= 0):
        raise InputError("--hours", args.hours, "a number of hours >= 0")
    if args.csv is not None:
        check_input(args.csv, "--csv")
    check_output(args.out, directory=True)
    healthy = math.ceil(round(args.hours / per_run_h, 9))
    return run_site_study(args.config, args.out, settings=settings_from(
        args, USED, SETTINGS, healthy_samples=healthy))
