"""``fowtfd codegen``: the Kalman observer and its fault detector as a C99 library."""

from __future__ import annotations

import subprocess
import time

from ..config import load_config
from ..errors import InputError
from .common import add_common, check_output, log, parse_names

_HELP = ("Write a self-contained C99 library of the Kalman observer step with the Mahalanobis "
         "fault detector (fowtfd_observer.c/.h), a Makefile, an example main.c and a replay "
         "program (stdin rows 'u1..um y1..yp' -> stdout rows 'y_hat z d alarm'). Inputs in "
         "physical units: blade pitch [rad], wind speed [m/s], generator torque [N m], wave "
         "elevation previewed by delay_s [m]; measurements rotor speed [rad/s], surge [m], "
         "pitch [rad].")


def add_parser(sub) -> None:
    p = sub.add_parser("codegen", help="generate the observer (+ fault detector) as C99",
                       description=_HELP)
    p.add_argument("--wind", type=float, default=16.0, help="mean wind speed [m/s] (16)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--far", type=float, default=0.01, help="design false-alarm rate (0.01)")
    p.add_argument("--seed", type=int, default=1, help="seed of the calibration runs")
    p.add_argument("--no-detector", action="store_true",
                   help="skip the detector's calibration (d is then the plain residual norm and "
                   "alarm is never raised)")
    p.add_argument("--outputs", type=parse_names, default=None, metavar="A,B,..",
                   help="the observer's measured outputs, comma-separated (default: linearize's, "
                   "rotor_speed,surge,pitch); with a flexible tower also nacelle_acceleration_fa,"
                   "nacelle_acceleration_ss (their feedthrough D is in the C)")
    p.add_argument("--float32", action="store_true", help="single-precision build")
    p.add_argument("--compile", action="store_true", help="also run make in OUT")
    add_common(p)
    p.set_defaults(func=run)


def _observer(cfg, args):
    """The observer, with its detector calibrated on two healthy plant runs unless
    ``--no-detector``; the calibration's seconds."""
    from .. import fd                                           # lazy: start-up time
    from ..linearize import linearize  # lazy: start-up time
    from ..linearize.reduce import observer_model  # lazy: start-up time
    from ..observer import design_observer  # lazy: start-up time
    from ..runs.signals import calibration_residuals  # lazy: start-up time

    log.info(f"[codegen] linearizing at {args.wind:g} m/s and designing the observer")
    kw = {} if args.outputs is None else {"outputs": args.outputs}
    obs = design_observer(observer_model(linearize(cfg, args.wind, **kw), cfg))
    if args.no_detector:
        return obs, 0.0
    log.info("[codegen] calibrating the detector on 2 healthy plant runs")
    t1 = time.perf_counter()
    stats = fd.calibrate(calibration_residuals(cfg, obs, args.wind, seed=args.seed,
                                               progress=not args.quiet))
    obs = obs.with_detector(fd.detector_params(stats, args.far))
    return obs, time.perf_counter() - t1


def run(args) -> dict:
    from ..targets.observer_c import generate  # lazy: start-up time

    t0 = time.perf_counter()
    cfg = load_config(args.config)
    check_output(args.out, directory=True)
    obs, t_cal = _observer(cfg, args)
    t1 = time.perf_counter()
    log.info(f"[codegen] writing the C library to {args.out}")
    files = generate(obs, args.out, float32=args.float32,
                     mean_drift_file=cfg.plant.mean_drift_file)
    out = {"out_dir": args.out, "files": files, "states": obs.n, "inputs": list(obs.input_names),
           "outputs": list(obs.output_names), "wind_speed_m_s": args.wind,
           "preview_s": obs.delay_s, "float32": args.float32,
           "detector": None if obs.detector is None else
           {"threshold": obs.detector.threshold, "far": args.far}}
    if args.compile:
        log.info(f"[codegen] make -C {args.out}")
        proc = subprocess.run(["make", "-C", args.out], capture_output=True, text=True)
        if proc.returncode != 0:
            raise InputError("generated C", "a compile error", "code that compiles",
                             proc.stderr[-1500:])
        out["compiled"] = True
    out["calibration_seconds"] = t_cal
    out["codegen_compile_seconds"] = time.perf_counter() - t1
    out["seconds"] = time.perf_counter() - t0
    return out
