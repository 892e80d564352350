"""``fowtfd study turbulence-baseline``: the paper's detector in IEC turbulence."""

from __future__ import annotations

from ...config import load_config
from ..common import check_output, parse_names, progress_kwargs
from .options import add_study_options

_HELP = ("The platform's response to IEC turbulence (classes C, B, A at 12, 16, 20 m/s) and the "
         "false alarms of the paper's detector, calibrated in constant wind, with the observer "
         "given the true rotor-effective wind, the nacelle anemometer or the mean wind "
         "(results/turbulence_baseline: summary.md/.json, results.h5, a PNG).")

USED = {
    "out": dict(default="results/turbulence_baseline",
                help="output directory (results/turbulence_baseline)"),
    "winds": {}, "classes": {}, "seed": {}, "duration": {}, "far": {},
}
HINTS = {"winds_turb": "--winds", "turbulence_class": "--classes", "wind": "--winds"}


def add_parser(sub) -> None:
    p = sub.add_parser("turbulence-baseline", help="the paper's detector in IEC turbulence",
                       description=_HELP)
    add_study_options(p, USED)


def run(args) -> dict:
    from ...studies.turbulence_baseline import run_turbulence_baseline  # lazy: start-up time

    cfg = load_config(args.config)
    check_output(args.out, directory=True)
    return run_turbulence_baseline(cfg, args.out, winds=args.winds,
                                   classes=parse_names(args.classes), seed=args.seed,
                                   duration_s=args.duration, far=args.far,
                                   **progress_kwargs(args))
