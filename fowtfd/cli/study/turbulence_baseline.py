"""``fowtfd study turbulence-baseline``: the paper's detector in IEC turbulence."""

from __future__ import annotations

from ...config import load_config
from ...studies.settings import TurbulenceBaselineSettings
from ..common import check_output, values
from .options import add_study_options, settings_from

_HELP = ("The platform's response to IEC turbulence (classes C, B, A at 12, 16, 20 m/s) and the "
         "false alarms of the paper's detector, calibrated in constant wind, with the observer "
         "given the true rotor-effective wind, the nacelle anemometer or the mean wind "
         "(results/turbulence_baseline: summary.md/.json, results.h5, a PNG).")

#: the settings class: the defaults and units of the options below
SETTINGS = TurbulenceBaselineSettings

USED = {
    "out": dict(default="results/turbulence_baseline",
                help="output directory (results/turbulence_baseline)"),
    "wind": dict(dest="winds", type=values, metavar="SPEC"), "classes": {}, "seed": {},
    "duration": {}, "far": {},
}
HINTS = {"winds_turb": "--wind", "turbulence_class": "--classes"}


def add_parser(sub) -> None:
    p = sub.add_parser("turbulence-baseline", help="the paper's detector in IEC turbulence",
                       description=_HELP)
    add_study_options(p, USED, SETTINGS)


def run(args) -> dict:
    from ...studies.turbulence_baseline import run_turbulence_baseline  # lazy: start-up time

    cfg = load_config(args.config)
    check_output(args.out, directory=True)
    return run_turbulence_baseline(cfg, args.out, settings=settings_from(
        args, USED, SETTINGS))
