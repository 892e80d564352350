"""``fowtfd isolability``: which mooring faults can be told apart (signatures, table, figure)."""

from __future__ import annotations

import json
from pathlib import Path

from ..config import load_config
from ..errors import InputError
from .common import add_common, check_output, log, parse_values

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


def add_parser(sub) -> None:
    p = sub.add_parser("isolability", help="which mooring faults can be told apart "
                       "(signatures, table, figure)", description=_HELP)
    p.add_argument("--wind", type=float, default=16.0, help="mean wind speed [m/s] (16)")
    p.add_argument("--sensors", choices=["paper", "platform6", "platform6+tension"],
                   default="platform6", help="measurement set (platform6)")
    p.add_argument("--window", type=float, default=60.0, help="window after the onset [s] (60)")
    p.add_argument("--drags", default="50,100,150,250", metavar="SPEC",
                   help="anchor drags [m], a list or START:STOP:STEP (50,100,150,250)")
    p.add_argument("--calibrate", action="store_true", help="measure the residual covariance "
                   "and colour on a healthy plant run (1000 s, a few seconds)")
    p.add_argument("--seed", type=int, default=1, help="seed of --calibrate's run (+1000)")
    p.add_argument("--out", default="results/isolability", help="output directory")
    p.add_argument("--no-plot", action="store_true", help="skip the PNG")
    add_common(p)
    p.set_defaults(func=run)


def _calibrated(cfg, fm, args) -> tuple:
    """The residual's measured covariance and colour from a healthy plant run (--calibrate)."""
    from ..fd.isolation import calibrate                        # lazy: start-up time
    from ..models.simulate import Plant  # lazy: start-up time
    from ..runs.signals import SEA, measured  # lazy: start-up time

    log.info(f"[isolability] calibrating on a healthy 1000 s plant run (seed {args.seed + 1000})")
    run = Plant(cfg).run(wind=args.wind, duration_s=1000.0, seed=args.seed + 1000, **SEA)
    U, Y = measured(run, fm.obs, args.seed, 1000)
    cal = calibrate(fm, [fm.obs.run(U, Y)["z"][2000:]], window_s=args.window)
    return cal.sigma, cal.gamma


def _text(args, fm, table, files) -> str:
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
    return (f"isolability at {args.wind:g} m/s, sensors {args.sensors} "
            f"({', '.join(fm.outputs)}), {args.window:g} s window:\n"
            + "\n".join(rows) + "\nfiles: " + ", ".join(files))


def run(args) -> dict:
    from ..fd.isolability import fault_model, isolability_table  # lazy: start-up time
    from ..plots.isolability import plot_isolability  # lazy: start-up time
    from ..io import atomic_path  # lazy: start-up time

    cfg = load_config(args.config)
    drags = tuple(parse_values(args.drags, "--drags"))
    if any(not (0 < d <= 400) for d in drags):
        raise InputError("--drags", args.drags, "anchor drags in (0, 400] m")
    check_output(args.out, directory=True)
    log.info(f"[isolability] the fault model at {args.wind:g} m/s (linearization, observer, "
             f"fault inputs; sensors {args.sensors})")
    fm = fault_model(cfg, args.wind, sensors=args.sensors)
    sigma, gamma = _calibrated(cfg, fm, args) if args.calibrate else (None, 1.0)
    log.info(f"[isolability] signatures and pairwise separations of the faults "
             f"(drags {', '.join(f'{d:g}' for d in drags)} m, {args.window:g} s window)")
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
        table["_text"] = _text(args, fm, table, files)
    return table
