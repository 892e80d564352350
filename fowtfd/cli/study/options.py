"""The options of the studies, each defined once; their defaults in the studies' settings.

Until each study had a sub-parser of its own, ``fowtfd study NAME`` had one parser for every study
and took every option of :data:`STUDY_OPTIONS` whichever the study.  Each study's sub-parser now
shows only the options it uses (:func:`add_study_options`); the others are still accepted, so
that every command line of before runs as it did, but hidden from the help, unused, and named in a
warning on stderr (:func:`warn_ignored`).

An option that sets a field of the study's settings dataclass (:mod:`fowtfd.studies.settings`,
the field's ``flag``) takes its option strings (the flag and its ``aliases``: one spelling per
concept, the old spellings kept), its default and its unit from the field (:func:`bindings`);
:func:`settings_from` builds the settings object from the parsed command line, the one mapping
of flags to settings.
"""

from __future__ import annotations

import argparse
import dataclasses

from ..common import (MOORDYN_OPTIONS, WIND_OPTIONS, FowtfdParser, add_common, add_option, log,
                      parse_names, parse_values, progress_kwargs, values)

__all__ = ["STUDY_OPTIONS", "add_study_options", "bindings", "flag_takes_value",
           "other_options", "settings_from", "settings_values", "used_flags", "warn_ignored"]

_MOORDYN = {kw.get("dest") or f[0][2:].replace("-", "_"): (f, kw) for f, kw in MOORDYN_OPTIONS}
_WIND = {kw.get("dest") or f[0][2:].replace("-", "_"): (f, kw) for f, kw in WIND_OPTIONS}
#: the options whose help, shared with ``simulate``, states their default and unit itself
_SELF_DESCRIBED = set(_MOORDYN) | set(_WIND)

#: key (the destination of the one ``study`` parser of before) -> (option strings, add_argument
#: keywords); a study may change the help, the default and the destination of those it uses
STUDY_OPTIONS = {
    "out": (("--out",), dict(default=None, help="output directory")),
    "no_plot": (("--no-plot",), dict(action="store_true", help="skip the PNG figure")),
    "wind": (("--wind",), dict(type=float, help=None)),
    "seed": (("--seed",), dict(type=int, help=None)),
    "lines": (("--lines",), dict(metavar="SPEC", help="lines whose two faults are run, a list or "
              "START:STOP:STEP ({default}: the paper's four load cases)")),
    "far": (("--far",), dict(type=float, help=None)),
    "theta": (("--theta",), dict(type=float, help="anchor slide for lines other than 1 and 2")),
    "healthy_runs": (("--healthy-runs",), dict(type=int, help="Monte Carlo: healthy runs for "
                     "the empirical false-alarm rate")),
    "calibration_runs": (("--calibration-runs",), dict(type=int, metavar="N",
                         help=None)),
    "method": (("--method",), dict(choices=["chebyshev", "chi2"], help="threshold: Chebyshev "
               "(the paper's) or chi-square")),
    "persistence": (("--persistence",), dict(type=int, help="consecutive samples above the "
                    "threshold to raise an alarm")),
    "no_sensor_noise": (("--no-sensor-noise",), dict(action="store_true",
                        help="noise-free measurements")),
    "mooring": (("--mooring",), dict(choices=["quasi-static", "moordyn"], help="mooring of the "
                "plant (the observer's linear model is the same)")),
    **_MOORDYN,
    **_WIND,
    "observer_wind": (("--observer-wind",), dict(
        choices=["rews", "anemometer", "anemometer-ntf", "mean"],
        help="the wind speed the observer is given: the true rotor-effective wind (rews, the "
        "paper's assumption), the nacelle anemometer as read or with its steady induction bias "
        "removed (anemometer-ntf), or the constant mean of its operating point")),
    "jobs": (("--jobs",), dict(type=int, metavar="N", help="plant runs on a dask "
             "LocalCluster of N worker processes (1: in this process, no dask; default: one per "
             "CPU for 16 runs or more, else 1); the results do not depend on N")),
    "scheduler": (("--scheduler",), dict(metavar="tcp://HOST:PORT", help="run the "
                  "plant runs on this dask scheduler's workers instead (docs/campaign.md)")),
    "no_c_check": (("--no-c-check",), dict(action="store_true", help="skip comparing the "
                   "generated C observer with the Python one")),
    "float32": (("--float32",), dict(action="store_true", help="also run every run through the "
                "float32 C library and compare it with the float64 one (residuals in units of "
                "their healthy std, alarms, detection times)")),
    "turbulence_class": (("--class",), dict(dest="turbulence_class", choices=["A+", "A", "B", "C"],
                         help="IEC turbulence class of every run")),
    "hours": (("--hours",), dict(type=float, default=4.0, help="healthy test hours in all, "
              "spread over the winds (4; the issue's target is 100)")),
    "seeds": (("--seeds",), dict(type=int, metavar="N", help=None)),
    "winds_turb": (("--turbulence-winds",), dict(dest="winds_turb", type=values,
                   metavar="SPEC", help=None)),
    "schedule_winds": (("--schedule-winds",), dict(type=values, metavar="SPEC",
                       help="the scheduled observer's wind grid [{unit}] ({default}); a scheduling "
                       "wind outside it is clipped and counted "
                       "(scheduling_samples_outside_envelope): extend it down for a turbine "
                       "rated lower than the DTU 10MW's 11.4 m/s")),
    "calibration_runs_turb": (("--turbulence-calibration-runs",), dict(
        dest="calibration_runs_turb", type=int, help="healthy CUSUM calibration runs per wind")),
    "target_years": (("--target-years",), dict(type=float, help="mean time between false "
                     "alarms the CUSUM threshold is set for [{unit}s of operation] ({default})")),
    "preview": (("--preview",), dict(choices=["perfect", "radar", "none"], help="the wave "
                "preview the observer gets (radar: with the prediction error)")),
    "observer_model": (("--observer-model",), dict(choices=["nonlinear", "linear"],
                       help="the new observer's prediction: the linear "
                       "models plus the nonlinear model's residual (nonlinear) or the "
                       "scheduled linear models alone")),
    "observer_states": (("--observer-states",), dict(type=int, metavar="N",
                        help="the new observer's states: 0 the full model (108), N its "
                        "reduction to N on one basis for the whole grid (hydro states reduced; "
                        "32 fits a 256 kB-flash microcontroller: docs/embedded.md)")),
    "winds": (("--winds",), dict(type=values, metavar="SPEC", help=None)),
    "classes": (("--classes",), dict(help="IEC turbulence classes")),
    "duration": (("--duration",), dict(type=float, help=None)),
    "inflows": (("--inflows",), dict(help="constant and/or IEC turbulence classes")),
    "drags": (("--drags",), dict(metavar="SPEC", help="anchor drags, a list or "
              "START:STOP:STEP")),
    "isolation_lines": (("--isolation-lines",), dict(metavar="SPEC", help="faulted lines")),
    "sensors": (("--sensors",), dict(help="measurement sets ({default}; also platform6+tension)")),
    "window": (("--window",), dict(type=float, help="data after the alarm the decision may "
               "use")),
    "size_window": (("--size-window",), dict(type=float, help="data after the alarm a drag is "
                    "sized on ({default}: a line slack after the drag tightens again as the "
                    "platform drifts)")),
    "openfast_data": (("--openfast-data",), dict(metavar="DIR", help=None)),
    "openfast_cases": (("--openfast-cases",), dict(metavar="NAMES", help=None)),
    "site": (("--site",), dict(metavar="NAME|FILE", help=None)),
    "csv": (("--csv",), dict(metavar="FILE", help=None)),
    "csv_wind_height": (("--csv-wind-height",), dict(type=float, help=None)),
    "calibration_samples": (("--calibration-samples",), dict(type=int, metavar="N", help=None)),
    "fault_samples": (("--fault-samples",), dict(type=int, metavar="N", help=None)),
    "wind_bin": (("--wind-bin",), dict(type=float, help=None)),
    "misalignment_mean": (("--misalignment-mean",), dict(type=float, help=None)),
    "misalignment_std": (("--misalignment-std",), dict(type=float, help=None)),
    "whitening": (("--whitening",), dict(choices=["wind", "site"], help=None)),
    "detector": (("--detector",), dict(choices=["sitecusum", "scheduled"], help=None)),
    "excitation": (("--excitation",), dict(choices=["database", "sea"], help=None)),
    "schedule_min": (("--schedule-min",), dict(type=float, help=None)),
    "hs_bin": (("--hs-bin",), dict(type=float, help=None)),
    "threshold_model": (("--threshold-model",), dict(choices=["exponential", "strata"],
                        help=None)),
    "calibration_tail_hs": (("--calibration-tail-hs",), dict(type=float, help=None)),
    "unmonitored_hs": (("--unmonitored-hs",), dict(type=float, help=None)),
    "unmonitored_tp": (("--unmonitored-tp",), dict(type=float, help=None)),
    "calibration_tail_samples": (("--calibration-tail-samples",), dict(type=int, metavar="N",
                                 help=None)),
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


def _fmt(v) -> str:
    if isinstance(v, range):
        return f"{v.start}:{v.stop - v.step}:{v.step}"
    if isinstance(v, (tuple, list)):
        return ",".join(_fmt(x) for x in v)
    return f"{v:g}" if isinstance(v, float) else str(v)


def bindings(used: dict, settings=None) -> dict:
    """``{key: (option strings, add_argument keywords, settings field or None)}`` of the options
    ``used`` (key -> changes of the help or destination) of a study whose settings class is
    ``settings``: an option that sets a field (the field's ``flag``) takes its option strings
    (the flag and its ``aliases``), default and unit from the field."""
    fields = {} if settings is None else {
        f.metadata["flag"]: f for f in dataclasses.fields(settings) if f.metadata.get("flag")}
    out = {}
    for key, (flags, kwargs) in STUDY_OPTIONS.items():
        if key not in used:
            continue
        kw, field = {**kwargs, **used[key]}, fields.get(flags[0])
        if field is not None:
            meta = field.metadata
            flags = (meta["flag"], *meta.get("aliases", ()))
            if kw.get("action") != "store_true":
                kw["default"] = field.default
            help_ = kw.get("help") or meta["doc"]
            if key not in _SELF_DESCRIBED and kw.get("action") != "store_true":
                unit = f" [{meta['unit']}]" if meta["unit"] else ""
                shown = "" if field.default is None else _fmt(field.default)
                help_ = (help_.format(default=shown, unit=meta["unit"]) if "{" in help_
                         else help_ + unit + (f" ({shown})" if shown else ""))
            if len(flags) > 1:
                help_ += "; alias: " + ", ".join(flags[1:])
            kw["help"] = help_
        out[key] = (flags, kw, field)
    return out


def add_study_options(p: argparse.ArgumentParser, used: dict, settings=None) -> None:
    """Add the options ``used`` (:func:`bindings`) to the study parser ``p``, and the common
    ones."""
    for flags, kwargs, _ in bindings(used, settings).values():
        add_option(p, flags, kwargs)
    add_common(p)


def used_flags(used: dict, settings=None) -> set:
    """The option strings of a study's own options (aliases included)."""
    return {s for flags, _, _ in bindings(used, settings).values() for s in flags}


def other_options(name: str, own: set) -> FowtfdParser:
    """A parser of the options of :data:`STUDY_OPTIONS` that study ``name`` does not have (none
    of their strings in ``own``, :func:`used_flags`), each to ``ignored_<key>`` (absent unless
    given); built only when a command line has them."""
    p = FowtfdParser(prog=f"fowtfd study {name}", add_help=False)
    for key, (flags, kwargs) in STUDY_OPTIONS.items():
        if not own & set(flags):
            add_option(p, flags, kwargs, hidden=True)
    return p


#: the option strings whose value is a string parsed into the setting's tuple (named in errors)
_PARSE = {"--lines": lambda t, f: tuple(parse_values(t, f, int)),
          "--isolation-lines": lambda t, f: tuple(parse_values(t, f, int)),
          "--drags": lambda t, f: tuple(parse_values(t, f)),
          "--classes": lambda t, f: parse_names(t), "--inflows": lambda t, f: parse_names(t),
          "--sensors": lambda t, f: parse_names(t),
          "--openfast-cases": lambda t, f: parse_names(t)}


def settings_values(args, used: dict, settings) -> dict:
    """The settings fields the parsed command line ``args`` sets, by the one mapping of
    :func:`bindings`: a ``--no-...`` switch inverted, a list given as a string parsed
    (:data:`_PARSE`), a list to a tuple where the field is one; ``progress`` from ``-q``."""
    out = {}
    for flags, kw, field in bindings(used, settings).values():
        if field is None:
            continue
        v = getattr(args, kw.get("dest") or flags[0][2:].replace("-", "_"))
        if field.metadata.get("invert"):
            v = not v
        if isinstance(v, str) and flags[0] in _PARSE:
            v = _PARSE[flags[0]](v, flags[0])
        if isinstance(v, list) and field.type == "tuple":
            v = tuple(v)
        out[field.name] = v
    return {**out, **progress_kwargs(args)}


def settings_from(args, used: dict, settings, **derived):
    """The settings object (class ``settings``) of the parsed command line ``args``
    (:func:`settings_values`), with the values the study's CLI ``derived`` (``--hours``,
    ``--quick``) replacing or adding fields; checked once, by the settings class."""
    return settings(**{**settings_values(args, used, settings), **derived})


def warn_ignored(args, hints: dict | None = None) -> None:
    """Name on stderr every option given that the study does not use; ``hints``: key -> the
    option the user may have meant."""
    flags = {kw.get("dest", key): f[0] for key, (f, kw) in STUDY_OPTIONS.items()}
    for dest in sorted(k for k in vars(args) if k.startswith("ignored_")):
        key = dest[len("ignored_"):]
        hint = (hints or {}).get(key)
        log.warning(f"fowtfd study {args.name}: {flags.get(key, key)} is not an option of this "
                    f"study (ignored{'; did you mean ' + hint + '?' if hint else ''})")
