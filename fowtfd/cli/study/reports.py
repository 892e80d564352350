"""``fowtfd study mooring``, ``study rotor`` and ``study all`` (both): the model reports."""

from __future__ import annotations

from ...config import load_config
from ..common import check_output
from .options import add_study_options

USED = {"out": dict(default="results", help="output directory (results)"), "no_plot": {}}

_MOORING = ("The mooring report (neutral tensions, stiffness, offset-force curves healthy and "
            "with the paper's four faults) in OUT/mooring_report.h5 and .png.")
_ROTOR = ("Steady operating points over the wind range, gain schedule and Cp surface in "
          "OUT/rotor_report.h5 and .png.")


def add_mooring(sub) -> None:
    add_study_options(sub.add_parser("mooring", help="the mooring report", description=_MOORING),
                      USED)


def add_rotor(sub) -> None:
    add_study_options(sub.add_parser("rotor", help="the rotor report", description=_ROTOR),
                      USED)


def add_all(sub) -> None:
    add_study_options(sub.add_parser("all", help="the mooring and rotor reports",
                                     description="Both reports: " + _MOORING + " " + _ROTOR),
                      USED)


def _report(name: str):
    # lazy: start-up time
    if name == "mooring":
        from ...studies.mooring_report import run_mooring_report as f  # lazy: start-up time
    else:
        from ...studies.rotor_report import run_rotor_report as f  # lazy: start-up time
    return f


def run_mooring(args) -> dict:
    cfg = load_config(args.config)
    check_output(args.out, directory=True)
    return _report("mooring")(cfg, args.out, plot=not args.no_plot)


def run_rotor(args) -> dict:
    cfg = load_config(args.config)
    check_output(args.out, directory=True)
    return _report("rotor")(cfg, args.out, plot=not args.no_plot)


def run_all(args) -> dict:
    cfg = load_config(args.config)
    check_output(args.out, directory=True)
    return {"studies": {k: _report(k)(cfg, args.out, plot=not args.no_plot)
                        for k in ("mooring", "rotor")}}
