"""``fowtfd study isolation``: after the alarm, which line, which fault, how large."""

from __future__ import annotations

from ...config import load_config
from ...studies.settings import IsolationSettings
from ..common import check_output, values
from .options import add_study_options, settings_from

_HELP = ("After the alarm, which line, which fault, how large (results/isolation; "
         "docs/isolation.md).")

#: the settings class: the defaults and units of the options below
SETTINGS = IsolationSettings

USED = {
    "out": dict(default="results/isolation", help="output directory (results/isolation)"),
    "wind": dict(dest="winds", type=values, metavar="SPEC"), "inflows": {}, "drags": {},
    "isolation_lines": {}, "seeds": {}, "seed": {}, "sensors": {},
    "window": {}, "size_window": {}, "far": {}, "jobs": {}, "scheduler": {}, "quick": {},
}
HINTS = {"lines": "--isolation-lines", "winds_turb": "--wind"}


def add_parser(sub) -> None:
    p = sub.add_parser("isolation", help="fault isolation after the alarm (line, kind, size)",
                       description=_HELP)
    add_study_options(p, USED, SETTINGS)


def run(args) -> dict:
    from ...studies.isolation import run_isolation_study        # lazy: start-up time

    cfg = load_config(args.config)
    quick = dict(winds=(16.0,), inflows=("constant",), drags=(100.0,), seeds=1) \
        if args.quick else {}
    check_output(args.out, directory=True)
    return run_isolation_study(cfg, args.out, settings=settings_from(
        args, USED, SETTINGS, **quick))
