"""The options of the studies, each defined once.

Until each study had a sub-parser of its own, ``fowtfd study NAME`` had one parser for every study
and took every option of :data:`STUDY_OPTIONS` whichever the study.  Each study's sub-parser now
shows only the options it uses (:func:`add_study_options`); the others are still accepted, so
that every command line of before runs as it did, but hidden from the help, unused, and named in a
warning on stderr (:func:`warn_ignored`).
"""

from __future__ import annotations

import argparse

from ..common import (MOORDYN_OPTIONS, WIND_OPTIONS, FowtfdParser, add_common, add_option, log,
                      values)

__all__ = ["STUDY_OPTIONS", "add_study_options", "flag_takes_value", "other_options",
           "warn_ignored"]

_MOORDYN = {kw.get("dest") or f[0][2:].replace("-", "_"): (f, kw) for f, kw in MOORDYN_OPTIONS}
_WIND = {kw.get("dest") or f[0][2:].replace("-", "_"): (f, kw) for f, kw in WIND_OPTIONS}

#: key (the destination of the one ``study`` parser of before) -> (option strings, add_argument
#: keywords); a study may change the help, the default and the destination of those it uses
STUDY_OPTIONS = {
    "out": (("--out",), dict(default=None, help="output directory")),
    "no_plot": (("--no-plot",), dict(action="store_true", help="skip the PNG figure")),
    "wind": (("--wind",), dict(type=float, default=16.0, help="mean wind speed [m/s] (16)")),
    "seed": (("--seed",), dict(type=int, default=1, help="wave seed of the test runs (1)")),
    "lines": (("--lines",), dict(default="1,2", metavar="SPEC", help="lines whose two faults "
              "are run, a list or START:STOP:STEP (1,2: the paper's four load cases)")),
    "far": (("--far",), dict(type=float, default=0.01, help="design false-alarm rate (0.01)")),
    "theta": (("--theta",), dict(type=float, default=150.0,
              help="anchor slide [m] for lines other than 1 and 2 (150)")),
    "healthy_runs": (("--healthy-runs",), dict(type=int, default=0, help="Monte Carlo: healthy "
                     "runs for the empirical false-alarm rate")),
    "calibration_runs": (("--calibration-runs",), dict(type=int, default=2,
                         help="healthy calibration runs (2)")),
    "method": (("--method",), dict(choices=["chebyshev", "chi2"], default="chebyshev",
               help="threshold: Chebyshev (the paper's) or chi-square")),
    "persistence": (("--persistence",), dict(type=int, default=1, help="consecutive samples "
                    "above the threshold to raise an alarm (1)")),
    "no_sensor_noise": (("--no-sensor-noise",), dict(action="store_true",
                        help="noise-free measurements")),
    "mooring": (("--mooring",), dict(choices=["quasi-static", "moordyn"], default="quasi-static",
                help="mooring of the plant (the observer's linear model is the same)")),
    **_MOORDYN,
    **_WIND,
    "observer_wind": (("--observer-wind",), dict(
        choices=["rews", "anemometer", "anemometer-ntf", "mean"], default="rews",
        help="the wind speed the observer is given: the true rotor-effective wind (rews, the "
        "paper's assumption), the nacelle anemometer as read or with its steady induction bias "
        "removed (anemometer-ntf), or the constant mean of its operating point")),
    "jobs": (("--jobs",), dict(type=int, default=None, metavar="N", help="plant runs on a dask "
             "LocalCluster of N worker processes (1: in this process, no dask; default: one per "
             "CPU for 16 runs or more, else 1); the results do not depend on N")),
    "scheduler": (("--scheduler",), dict(default=None, metavar="tcp://HOST:PORT", help="run the "
                  "plant runs on this dask scheduler's workers instead (docs/campaign.md)")),
    "no_c_check": (("--no-c-check",), dict(action="store_true", help="skip comparing the "
                   "generated C observer with the Python one")),
    "float32": (("--float32",), dict(action="store_true", help="also run every run through the "
                "float32 C library and compare it with the float64 one (residuals in units of "
                "their healthy std, alarms, detection times)")),
    "turbulence_class": (("--class",), dict(dest="turbulence_class", default="B",
                         choices=["A+", "A", "B", "C"],
                         help="IEC turbulence class of every run (B)")),
    "hours": (("--hours",), dict(type=float, default=4.0, help="healthy test hours in all, "
              "spread over the winds (4; the issue's target is 100)")),
    "seeds": (("--seeds",), dict(type=int, default=None, help="fault runs per case")),
    "winds_turb": (("--turbulence-winds",), dict(dest="winds_turb", type=values, default=None,
                   metavar="SPEC", help="mean winds [m/s] (12,16,20,24)")),
    "schedule_winds": (("--schedule-winds",), dict(type=values, default=None, metavar="SPEC",
                       help="the scheduled observer's wind grid [m/s] (8:25:1); a scheduling "
                       "wind outside it is clipped and counted "
                       "(scheduling_samples_outside_envelope): extend it down for a turbine "
                       "rated lower than the DTU 10MW's 11.4 m/s")),
    "calibration_runs_turb": (("--turbulence-calibration-runs",), dict(
        dest="calibration_runs_turb", type=int, default=4,
        help="healthy CUSUM calibration runs per wind (4)")),
    "target_years": (("--target-years",), dict(type=float, default=1.0, help="mean time "
                     "between false alarms the CUSUM threshold is set for [years of operation] "
                     "(1)")),
    "preview": (("--preview",), dict(choices=["perfect", "radar", "none"], default="radar",
                help="the wave preview the observer gets (radar: with the prediction error)")),
    "observer_model": (("--observer-model",), dict(choices=["nonlinear", "linear"],
                       default="nonlinear", help="the new observer's prediction: the linear "
                       "models plus the nonlinear model's residual (nonlinear, default) or the "
                       "scheduled linear models alone")),
    "observer_states": (("--observer-states",), dict(type=int, default=0, metavar="N",
                        help="the new observer's states: 0 the full model (108, default), N its "
                        "reduction to N on one basis for the whole grid (hydro states reduced; "
                        "32 fits a 256 kB-flash microcontroller: docs/embedded.md)")),
    "winds": (("--winds",), dict(type=values, default=[12.0, 16.0, 20.0], metavar="SPEC",
              help="mean winds [m/s] (12,16,20)")),
    "classes": (("--classes",), dict(default="C,B,A", help="IEC turbulence classes (C,B,A)")),
    "duration": (("--duration",), dict(type=float, default=1600.0,
                 help="run length [s] (1600)")),
    "inflows": (("--inflows",), dict(default="constant,B", help="constant and/or IEC "
                "turbulence classes (constant,B)")),
    "drags": (("--drags",), dict(default="50,100,150,250", metavar="SPEC", help="anchor drags "
              "[m], a list or START:STOP:STEP (50,100,150,250)")),
    "isolation_lines": (("--isolation-lines",), dict(default="1,2,3", metavar="SPEC",
                        help="faulted lines (1,2,3)")),
    "sensors": (("--sensors",), dict(default="platform6,paper", help="measurement sets "
                "(platform6,paper; also platform6+tension)")),
    "window": (("--window",), dict(type=float, default=60.0, help="data after the alarm the "
               "decision may use [s] (60)")),
    "size_window": (("--size-window",), dict(type=float, default=240.0, help="data after the "
                    "alarm a drag is sized on [s] (240: a line slack after the drag tightens "
                    "again as the platform drifts)")),
    "quick": (("--quick",), dict(action="store_true", help="test size: 16 m/s, constant wind, "
              "drag 100 m only, 1 seed (6 fault runs, about a minute)")),
}

#: option string -> whether it takes a value (the common options included)
_TAKES_VALUE = {s: kw.get("action") != "store_true"
                for flags, kw in STUDY_OPTIONS.values() for s in flags}
_TAKES_VALUE.update({"--config": True, "--json": False, "-q": False, "--quiet": False,
                     "-v": False, "--verbose": False, "-h": False, "--help": False})


def flag_takes_value(arg: str) -> bool:
    """Whether the study option ``arg`` (or a unique prefix of one) takes the next argument."""
    if arg in _TAKES_VALUE:
        return _TAKES_VALUE[arg]
    match = [s for s in _TAKES_VALUE if s.startswith(arg) and s.startswith("--")]
    return len(match) == 1 and _TAKES_VALUE[match[0]]


def add_study_options(p: argparse.ArgumentParser, used: dict) -> None:
    """Add the options ``used`` (key -> changes of the help, default or destination) to the
    study parser ``p``, and the common ones."""
    for key, (flags, kwargs) in STUDY_OPTIONS.items():
        if key in used:
            add_option(p, flags, {**kwargs, **used[key]})
    add_common(p)


def other_options(name: str, used: dict) -> FowtfdParser:
    """A parser of the options of :data:`STUDY_OPTIONS` that study ``name`` does not use, each
    to ``ignored_<key>`` (absent unless given); built only when a command line has them."""
    p = FowtfdParser(prog=f"fowtfd study {name}", add_help=False)
    for key, (flags, kwargs) in STUDY_OPTIONS.items():
        if key not in used:
            add_option(p, flags, kwargs, hidden=True)
    return p


def warn_ignored(args, hints: dict | None = None) -> None:
    """Name on stderr every option given that the study does not use; ``hints``: key -> the
    option the user may have meant."""
    flags = {kw.get("dest", key): f[0] for key, (f, kw) in STUDY_OPTIONS.items()}
    for dest in sorted(k for k in vars(args) if k.startswith("ignored_")):
        key = dest[len("ignored_"):]
        hint = (hints or {}).get(key)
        log.warning(f"fowtfd study {args.name}: {flags.get(key, key)} is not an option of this "
                    f"study (ignored{'; did you mean ' + hint + '?' if hint else ''})")
