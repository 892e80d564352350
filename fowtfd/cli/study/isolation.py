"""``fowtfd study isolation``: after the alarm, which line, which fault, how large."""

from __future__ import annotations

from ...config import load_config
from ..common import check_output, parse_names, parse_values, progress_kwargs
from .options import add_study_options

_HELP = ("After the alarm, which line, which fault, how large (results/isolation; "
         "docs/isolation.md).")

USED = {
    "out": dict(default="results/isolation", help="output directory (results/isolation)"),
    "winds": {}, "inflows": {}, "drags": {}, "isolation_lines": {},
    "seeds": dict(default=3, help="fault runs per case (3)"), "seed": {}, "sensors": {},
    "window": {}, "size_window": {}, "far": {}, "jobs": {}, "scheduler": {}, "quick": {},
}
HINTS = {"wind": "--winds", "lines": "--isolation-lines", "winds_turb": "--winds"}


def add_parser(sub) -> None:
    p = sub.add_parser("isolation", help="fault isolation after the alarm (line, kind, size)",
                       description=_HELP)
    add_study_options(p, USED)


def run(args) -> dict:
    from ...studies.isolation import run_isolation_study        # lazy: start-up time

    cfg = load_config(args.config)
    winds, inflows = args.winds, parse_names(args.inflows)
    drags = tuple(parse_values(args.drags, "--drags"))
    lines = tuple(parse_values(args.isolation_lines, "--isolation-lines", int))
    seeds = args.seeds
    if args.quick:
        winds, inflows, drags, seeds = [16.0], ("constant",), (100.0,), 1
    check_output(args.out, directory=True)
    return run_isolation_study(cfg, args.out, winds=tuple(winds),
                               inflows=inflows, drags=drags, lines=lines,
                               seeds=seeds, seed=args.seed,
                               sensors=parse_names(args.sensors), window_s=args.window,
                               size_window_s=args.size_window, far=args.far, jobs=args.jobs,
                               scheduler=args.scheduler, **progress_kwargs(args))
