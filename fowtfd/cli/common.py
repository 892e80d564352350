"""What every command module shares: the parser class of the JSON contract, the common options
(``--json``, ``--config``, ``-q``, ``-v``), the MoorDyn and turbulence options, the one parser of
lists and ranges, the check of an output path before any work, and the logger.

One spelling per concept: a list of numbers is always ``U``, ``a,b,c`` or ``START:STOP:STEP``
(STOP included) and parsed by :func:`parse_values`; a list of names is ``a,b,c``
(:func:`parse_names`).
"""

from __future__ import annotations

import argparse
import logging
import math
import os
import sys
import tempfile
from pathlib import Path

from ..errors import FowtfdError, InputError

__all__ = ["FowtfdParser", "UsageError", "add_common", "add_option", "check_input",
           "check_output", "log", "moordyn_options", "parse_names", "parse_values", "pose",
           "progress_kwargs", "stderr_log", "values", "wind_options", "MOORDYN_OPTIONS",
           "WIND_OPTIONS", "VALUES_ALLOWED"]

#: the logger of the command line (stderr; -q: warnings only, -v: debug)
log = logging.getLogger("fowtfd.cli")

VALUES_ALLOWED = "a number, a list a,b,c or a range START:STOP:STEP with STEP > 0"


class UsageError(FowtfdError):
    """A command line argparse refuses (unknown command or option, bad value, missing option);
    raised instead of argparse's exit when the command line has ``--json``."""

    def __init__(self, prog: str, message: str, usage: str = ""):
        self.prog, self.message, self.usage = prog, message, usage
        super().__init__(f"{prog}: {message}")


class FowtfdParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors keep the JSON contract: with ``--json`` among the arguments
    it parses, :meth:`error` raises :class:`UsageError` (the CLI prints one JSON object and exits
    with 2) instead of printing the usage and exiting."""

    _json_errors = False

    def parse_known_args(self, args=None, namespace=None):
        argv = sys.argv[1:] if args is None else list(args)
        self._json_errors = "--json" in argv
        return super().parse_known_args(argv, namespace)

    def error(self, message):
        if self._json_errors:
            raise UsageError(self.prog, message, self.format_usage())
        super().error(message)


# ----------------------------------------------------------------------------- values
def parse_values(text: str, name: str = "value", cast=float) -> list:
    """``U``, ``a,b,c`` or ``START:STOP:STEP`` (STOP included) as a list of ``cast``.

    The range's values are ``START + k STEP``; an ``int`` list takes integral values only.
    Raises :class:`InputError` naming ``name``."""
    allowed = VALUES_ALLOWED if cast is float else VALUES_ALLOWED.replace("number", "integer")
    try:
        if ":" in text:
            start, stop, step = (float(v) for v in text.split(":"))
            if not (step > 0 and stop >= start and math.isfinite(stop)):
                raise ValueError
            n = int(math.floor((stop - start) / step + 1e-9)) + 1
            vals = [start + k * step for k in range(n)]
        elif cast is float:
            vals = [float(v) for v in text.split(",")]
        else:
            vals = [int(v) for v in text.split(",")]
        if cast is not float:
            if any(float(v) != int(v) for v in vals):
                raise ValueError
            vals = [cast(v) for v in vals]
    except ValueError:
        raise InputError(name, text, allowed) from None
    return vals


def values(text: str) -> list[float]:
    """argparse type of a list of numbers (:func:`parse_values`)."""
    try:
        return parse_values(text)
    except InputError:
        raise argparse.ArgumentTypeError(f"{text!r}: give {VALUES_ALLOWED}") from None


def parse_names(text: str) -> tuple[str, ...]:
    """``a,b,c`` as a tuple of names."""
    return tuple(text.split(","))


def pose(text: str) -> list[float]:
    """argparse type of ``--pose``: six comma-separated numbers."""
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        vals = []
    if len(vals) != 6:
        raise argparse.ArgumentTypeError(
            "--pose needs six comma-separated numbers: surge,sway,heave[m],roll,pitch,yaw[rad] "
            "(use --pose=-5,0,0,0,0,0 for a leading minus sign)")
    return vals


# ----------------------------------------------------------------------------- options
def add_option(p, flags, kwargs, hidden: bool = False) -> None:
    """``p.add_argument(*flags, **kwargs)``; ``hidden``: not in the help, its value to
    ``ignored_<dest>`` and absent unless given (the options of other studies:
    :func:`fowtfd.cli.study.options.other_options`)."""
    if hidden:
        dest = kwargs.get("dest") or flags[0].lstrip("-").replace("-", "_")
        kwargs = {k: v for k, v in kwargs.items() if k not in ("metavar", "required")}
        kwargs.update(dest=f"ignored_{dest}", help=argparse.SUPPRESS, default=argparse.SUPPRESS)
    p.add_argument(*flags, **kwargs)


def add_common(p: argparse.ArgumentParser) -> None:
    """``--json``, ``--config FILE``, ``-q/--quiet``, ``-v/--verbose`` (every command)."""
    p.add_argument("--json", action="store_true",
                   help="print one JSON object on stdout, logs on stderr")
    p.add_argument("--config", metavar="FILE", help="TOML configuration overriding the built-in "
                   "default (the paper's DTU 10MW on the TripleSpar); see fowtfd/data/default.toml")
    g = p.add_mutually_exclusive_group()
    g.add_argument("-q", "--quiet", action="store_true", help="log warnings and errors only "
                   "(no progress lines on stderr)")
    g.add_argument("-v", "--verbose", action="store_true", help="log debugging detail too")


MOORDYN_OPTIONS = [
    (("--segments",), dict(type=int, default=80, help="MoorDyn: the suspended section's "
     "segment length is that of a uniform line of this many segments (80: 8.8 m; fairlead "
     "tensions within 1 %% of 160 segments, docs/moordyn.md)")),
    (("--grounded",), dict(type=float, default=250.0, metavar="M", help="MoorDyn: length of "
     "each line's coarse section from the anchor, which must stay on the seabed (250 m, in 5 "
     "segments; 0: uniform lines)")),
    (("--moordyn-dt",), dict(type=float, default=2e-3, help="MoorDyn internal step [s] (2 ms; "
     "3 ms is unstable at 8.8 m segments)")),
    (("--anchor-fault",), dict(choices=["grounded", "whole-line"], default="grounded",
     help="MoorDyn anchor fault: lengthen the grounded section only (the slack appears at the "
     "anchor, as behind a sliding anchor; default) or every segment (the whole line sags at "
     "once); ramped over 5 s")),
]

WIND_OPTIONS = [
    (("--turbulence",), dict(default=None, metavar="CLASS", help="IEC 61400-1 ed. 4 normal "
     "turbulence of class A+, A, B or C (I_ref 0.18, 0.16, 0.14, 0.12): a Kaimal/IEC-coherence "
     "field over the rotor disc generated by pyconturb, reduced to the rotor-effective wind; "
     "--wind is the mean wind at the hub. Default: constant wind")),
    (("--turbulence-seed",), dict(type=int, default=None, metavar="N", help="seed of the "
     "turbulence field (default: the wave seed); the same seeds and settings give "
     "bit-identical results")),
    (("--ti",), dict(type=float, default=None, metavar="TI", help="hub turbulence intensity "
     "sigma_u / V_hub instead of the class's NTM value (e.g. 0.12); alone it implies generated "
     "turbulence")),
    (("--wind-file",), dict(default=None, metavar="BOX.bts", help="TurbSim full-field binary "
     "file to take the wind from (the same wind as an OpenFAST run); the grid must cover the "
     "rotor disc and the run; the mean wind is the file's")),
]


def moordyn_options(p) -> None:
    """The MoorDyn discretization options (``simulate``; ``study paper`` through
    :data:`fowtfd.cli.study.options.STUDY_OPTIONS`)."""
    for flags, kwargs in MOORDYN_OPTIONS:
        add_option(p, flags, kwargs)


def wind_options(p) -> None:
    """Turbulent inflow (``simulate``; ``study paper`` as :func:`moordyn_options`); constant wind
    by default."""
    for flags, kwargs in WIND_OPTIONS:
        add_option(p, flags, kwargs)


def progress_kwargs(args) -> dict:
    """``{"progress": False}`` under ``-q`` (the library's own progress lines), else nothing."""
    return {"progress": False} if getattr(args, "quiet", False) else {}


# ----------------------------------------------------------------------------- files
def check_output(path, option: str = "--out", *, directory: bool = False) -> None:
    """Raise :class:`InputError` unless ``path`` (a file, or a ``directory``) can be written:
    checked before any work, so that a bad ``--out`` does not lose a run at its end.  Nothing is
    created (a probe file is made and removed in the nearest existing directory)."""
    p = Path(path)
    if p.exists() and p.is_dir() != directory:
        raise InputError(option, str(path), "a directory" if directory else
                         "a file name (this is a directory)")
    d = p if directory else p.parent
    d = d if str(d) else Path(".")
    while not d.exists() and d != d.parent:
        d = d.parent
    if not d.is_dir():
        raise InputError(option, str(path), "a path whose directories can be created",
                         f"{d} is not a directory")
    try:
        fd, probe = tempfile.mkstemp(prefix=".fowtfd-probe-", dir=d)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(option, str(path), "a location that can be written",
                         f"{d}: {exc.strerror}") from None


def check_input(path, option: str) -> None:
    """Raise :class:`InputError` unless ``path`` is an existing file."""
    if path is not None and not Path(path).is_file():
        raise InputError(option, str(path), "an existing file")


def stderr_log(msg: str) -> None:
    """A library's ``log=`` callback: one line on stderr through :data:`log`."""
    log.info(msg)
