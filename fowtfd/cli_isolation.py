"""``fowtfd isolability`` and ``fowtfd study isolation``: the command line of fault isolation.

:func:`add_isolability_parser` adds the ``isolability`` subcommand to the subparsers of
:func:`fowtfd.cli.build_parser`; :func:`add_study_options` the ``study isolation`` options to the
``study`` parser; the functions follow :mod:`fowtfd.cli`'s convention (``func(args) -> dict``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["add_isolability_parser", "add_study_options", "cmd_study_isolation"]

_HELP = """\
Fault signatures of the mooring faults at the steady operating point of a mean wind, from the model
(exact CasADi fault inputs: the change of the mooring load and of the outputs for a line parted at
its fairlead or its anchor dragged towards the platform), their steady output shift and their
transient in the Kalman observer's innovation over a window after the onset, and which pairs can
be told apart: d (the separation in noise standard deviations, the competitor's size fitted) and
rel (the part of the signature the competitor cannot explain). A pair is distinguishable if
d >= 4.65 (< 1 %% error between two Gaussian hypotheses) and rel >= 0.3 (beyond the linear
model's error). Measurement sets: paper (rotor speed, surge, pitch), platform6 (rotor speed and
the six platform DOFs: GNSS + IMU), platform6+tension (and the three fairlead tensions).
Noise: the [sensors] standard deviations through the observer's innovation covariance (white);
--calibrate runs a healthy plant run for the residual's measured covariance and colour.
Writes OUT/isolability.json and OUT/isolability.png. See docs/isolation.md."""


def _cmd_isolability(args) -> dict:
    import json

    from .config import load_config
    from .errors import InputError
    from .fd.isolability import fault_model, isolability_table
    from .plots.isolability import plot_isolability
    from .io import atomic_path

    cfg = load_config(args.config)
    drags = _numbers(args.drags, "--drags")
    if any(not (0 < d <= 400) for d in drags):
        raise InputError("--drags", args.drags, "anchor drags in (0, 400] m")
    fm = fault_model(cfg, args.wind, sensors=args.sensors)
    sigma, gamma = None, 1.0
    if args.calibrate:
        from .fd.isolation import calibrate
        from .models.simulate import Plant
        from .runs.signals import SEA, measured
        run = Plant(cfg).run(wind=args.wind, duration_s=1000.0, seed=args.seed + 1000, **SEA)
        U, Y = measured(run, fm.obs, args.seed, 1000)
        cal = calibrate(fm, [fm.obs.run(U, Y)["z"][2000:]], window_s=args.window)
        sigma, gamma = cal.sigma, cal.gamma
    table = isolability_table(fm, window_s=args.window, drags=drags, sigma=sigma, gamma=gamma)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with atomic_path(out / "isolability.json") as tmp:
        tmp.write_text(json.dumps(table, indent=2))
    files = [str(out / "isolability.json")]
    if not args.no_plot:
        files.append(str(plot_isolability(table, out / "isolability.png")))
    table["files"] = files
    if not args.json:
        rows = []
        for r in table["faults"]:
            c = min(r["competitors"], key=lambda c: c["d"] if c["distinguishable"] else -1)
            name = f"{r['line']}:{r['kind']}" + (f":{r['theta_m']:g}" if r["theta_m"] else "")
            verdict = ("distinguishable" if r["distinguishable"] else
                       "not detectable" if not r["detectable"] else
                       "not distinguishable from " + ", ".join(
                           x["fault"] for x in r["competitors"] if not x["distinguishable"]))
            rows.append(f"{name:16s} |s| = {r['signature_norm']:9.1f}  peak 1-sample d = "
                        f"{r['peak_sample_distance']:6.1f}  nearest {c['fault']:11s}"
                        f" d = {c['d']:8.1f} rel = {c['rel']:.2f}  {verdict}"
                        + ("  (slack: size not identifiable)" if r["slack_at_theta"] else ""))
        table["_text"] = (f"isolability at {args.wind:g} m/s, sensors {args.sensors} "
                          f"({', '.join(fm.outputs)}), {args.window:g} s window:\n"
                          + "\n".join(rows) + "\nfiles: " + ", ".join(files))
    return table


def add_isolability_parser(sub, common) -> argparse.ArgumentParser:
    """Add ``isolability`` to ``sub``; ``common`` adds --json and --config."""
    p = sub.add_parser("isolability", help="which mooring faults can be told apart "
                       "(signatures, table, figure)", description=_HELP)
    p.add_argument("--wind", type=float, default=16.0, help="mean wind speed [m/s] (16)")
    p.add_argument("--sensors", choices=["paper", "platform6", "platform6+tension"],
                   default="platform6", help="measurement set (platform6)")
    p.add_argument("--window", type=float, default=60.0, help="window after the onset [s] (60)")
    p.add_argument("--drags", default="50,100,150,250", help="anchor drags [m] (50,100,150,250)")
    p.add_argument("--calibrate", action="store_true", help="measure the residual covariance "
                   "and colour on a healthy plant run (1000 s, a few seconds)")
    p.add_argument("--seed", type=int, default=1, help="seed of --calibrate's run (+1000)")
    p.add_argument("--out", default="results/isolability", help="output directory")
    p.add_argument("--no-plot", action="store_true", help="skip the PNG")
    common(p)
    p.set_defaults(func=_cmd_isolability)
    return p


def add_study_options(p: argparse.ArgumentParser) -> None:
    """The ``study isolation`` options (``--winds``, ``--seed``, ``--far`` are shared)."""
    g = p.add_argument_group("isolation study (also --winds, --seed, --far, --seeds: fault "
                             "runs per case, 3; --jobs, --scheduler)")
    g.add_argument("--inflows", default="constant,B", help="constant and/or IEC turbulence "
                   "classes (constant,B)")
    g.add_argument("--drags", default="50,100,150,250", help="anchor drags [m] (50,100,150,250)")
    g.add_argument("--isolation-lines", default="1,2,3", help="faulted lines (1,2,3)")
    g.add_argument("--sensors", default="platform6,paper", help="measurement sets "
                   "(platform6,paper; also platform6+tension)")
    g.add_argument("--window", type=float, default=60.0, help="data after the alarm the "
                   "decision may use [s] (60)")
    g.add_argument("--size-window", type=float, default=240.0, help="data after the alarm a "
                   "drag is sized on [s] (240: a line slack after the drag tightens again as the "
                   "platform drifts)")
    g.add_argument("--quick", action="store_true", help="test size: 16 m/s, constant wind, "
                   "drag 100 m only, 1 seed (6 fault runs, about a minute)")


def _numbers(text: str, name: str, cast=float) -> tuple:
    from .errors import InputError
    try:
        return tuple(cast(v) for v in text.split(","))
    except ValueError:
        raise InputError(name, text, "a comma-separated list of numbers") from None


def cmd_study_isolation(args, cfg) -> dict:
    from .studies.isolation import run_isolation_study
    winds = args.winds
    inflows = tuple(args.inflows.split(","))
    drags = _numbers(args.drags, "--drags")
    seeds = 3 if args.seeds is None else args.seeds
    if args.quick:
        winds, inflows, drags, seeds = [16.0], ("constant",), (100.0,), 1
    return run_isolation_study(cfg, args.out or "results/isolation", winds=tuple(winds),
                               inflows=inflows, drags=drags,
                               lines=_numbers(args.isolation_lines, "--isolation-lines", int),
                               seeds=seeds, seed=args.seed,
                               sensors=tuple(args.sensors.split(",")), window_s=args.window,
                               size_window_s=args.size_window, far=args.far, jobs=args.jobs,
                               scheduler=args.scheduler)
