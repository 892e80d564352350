"""``fowtfd detect``: the shipped observer and detector on recorded data.

Two steps, as an operator works: ``--calibrate HEALTHY...`` sets a detector from healthy logs
only (the observer's noise model identified from the innovations, then the CUSUM threshold for
the per-year false-alarm budget) and writes it to ``--detector FILE``; ``LOG... --detector FILE``
runs it on other logs and writes the statistic, residuals and alarms (HDF5 + JSON + a figure per
log).  Logs: OpenFAST ``.outb``/``.out``, CSV, HDF5 (fowtfd's ``sim.h5`` included), read through a
channel map (docs/recorded_logs.md).  The library: :mod:`fowtfd.monitor.detector`.
"""

from __future__ import annotations

from pathlib import Path

from .common import add_common, check_input, check_output, log, parse_names, stderr_log

__all__ = ["add_parser", "run"]

_FLAGS = {  # setting -> (flag, help); defaults and units from DetectorSettings
    "kind": ("--kind", "detector: the wind-estimating observer's CUSUM, or the paper's"),
    "target_years": ("--target-years", "one false alarm per this many years"),
    "variance_ratio": ("--variance-ratio", "the CUSUM's alternative covariance ratio"),
    "far": ("--far", "the paper detector's false-alarm rate per sample"),
    "skip_s": ("--skip", "seconds left out at the start of every log"),
    "warmup_s": ("--warmup", "the observer's start transient, no statistic before it"),
    "preview": ("--preview", "the wave preview from the logged elevation"),
    "fit_iterations": ("--fit-iterations", "noise fit: fit-redesign passes at most"),
    "fit_platform": ("--fit-platform", "noise fit: platform accelerations, one factor or each"),
    "noise_model": ("--noise-model", "noise fit: one model for all winds, or one per wind"),
    "rotor_speed_lowpass_hz": ("--rotor-speed-lowpass",
                               "calibration: the observer's low-pass on the rotor speed [Hz], 0 off"),
    "statistic": ("--statistic", "calibration: the CUSUM over every output, or all but the rotor speed"),
    "turbulence_class": ("--turbulence-class", "IEC class of the wind state's shaping filter"),
    "seed": ("--seed", "seed of the radar preview's error"),
}


def add_parser(sub) -> None:
    from ..config.schema import specs  # lazy: start-up time
    from ..monitor.settings import DetectorSettings  # lazy: start-up time

    p = sub.add_parser(
        "detect", help="the detector on recorded logs (OpenFAST, CSV, HDF5)",
        description="Calibrate a mooring-fault detector on healthy recorded logs "
        "(--calibrate HEALTHY... --detector FILE), or run one on other logs (LOG... --detector "
        "FILE). Logs: OpenFAST .outb/.out, CSV, HDF5 (fowtfd's sim.h5 too), read through a "
        "channel map (built-in for OpenFAST and fowtfd; --channel-map for others). Calibration "
        "identifies the observer's noise model from the healthy innovations and sets the CUSUM "
        "threshold for one false alarm per --target-years. Detection writes OUT/detect.h5, "
        "OUT/detect.json and a figure per log. See docs/detect.md.")
    p.add_argument("logs", nargs="*", metavar="LOG", help="logs to run the detector on")
    p.add_argument("--calibrate", nargs="+", metavar="HEALTHY",
                   help="healthy logs to calibrate on (writes --detector)")
    p.add_argument("--detector", required=True, metavar="FILE",
                   help="the detector file (JSON): written by --calibrate, read otherwise")
    p.add_argument("--channel-map", metavar="MAP.toml",
                   help="channel map of the logs (default: built-in by format)")
    p.add_argument("--out", default="results/detect", help="output folder of a detection run")
    p.add_argument("--wind", type=float, default=None,
                   help="the paper detector's design wind [m/s] (default: the logs' wind "
                        "channel's mean)")
    p.add_argument("--no-fit-noise", action="store_true",
                   help="keep the design's noise model (no fit to the healthy innovations)")
    p.add_argument("--sensor-noise", action="store_true",
                   help="read the logs through the configuration's instruments (sample times, "
                        "noise): for a simulation's noise-free output such as OpenFAST's")
    p.add_argument("--no-isolate", action="store_true",
                   help="no isolator (calibration): alarms without the line's answer")
    p.add_argument("--no-plot", action="store_true", help="no figures")
    fields = {f.name: (f, spec) for f, spec in specs(DetectorSettings)}
    for name, (flag, text) in _FLAGS.items():
        f, spec = fields[name]
        kw = {"default": f.default, "dest": name,
              "help": f"{text} (default {f.default}{' ' + spec.unit if spec.unit not in ('', '-') else ''})"}
        if spec.choices:
            kw["choices"] = spec.choices
        else:
            kw["type"] = type(f.default)
        p.add_argument(flag, **kw)
    f, spec = fields["outputs"]
    p.add_argument("--outputs", type=parse_names, default=None, metavar="A,B,..",
                   help="calibration: the observer's measured outputs, comma-separated, among "
                        f"{','.join(spec.choices)} (default {','.join(f.default)}); a "
                        "detection run takes the detector file's (given, they must agree)")
    add_common(p)
    p.set_defaults(func=run)


def _settings(args):
    from ..monitor.settings import DetectorSettings  # lazy: start-up time

    kw = {name: getattr(args, name) for name in _FLAGS}
    if args.outputs is not None:
        kw["outputs"] = args.outputs
    return DetectorSettings(**kw, fit_noise=not args.no_fit_noise,
                            isolate=not args.no_isolate, sensor_noise=args.sensor_noise)


def _read(paths, args, config, observer_dt: float):
    from ..importers.logs import check_log, load_channel_map, read_log  # lazy: start-up time

    cmap = load_channel_map(args.channel_map) if args.channel_map else None
    logs = []
    for p in paths:
        check_input(p, "LOG")
        g = read_log(p, cmap)
        check_log(g, observer_dt=observer_dt, config=config)
        logs.append(g)
    return logs


def run(args) -> dict:
    if args.calibrate and args.logs:
        from ..errors import InputError  # lazy: start-up time
        raise InputError("fowtfd detect", "both --calibrate and LOG", "one of them: calibrate "
                         "on healthy logs first, then detect on others")
    if args.calibrate:
        return _calibrate(args)
    if not args.logs:
        from ..errors import InputError  # lazy: start-up time
        raise InputError("fowtfd detect", "no LOG", "at least one log (or --calibrate HEALTHY)")
    return _detect(args)


def _calibrate(args) -> dict:
    from ..config import load_config  # lazy: start-up time
    from ..monitor.detector import calibrate_detector, save_detector  # lazy: start-up time

    st = _settings(args)
    check_output(args.detector, "--detector")
    if args.config is None:
        log.warning("no --config: the detector is designed from the built-in DTU 10MW")
    config = load_config(args.config)
    logs = _read(args.calibrate, args, config, 0.1)
    det = calibrate_detector(args.config, logs, st, wind=args.wind,
                             progress=None if args.quiet else stderr_log)
    save_detector(det, args.detector)
    c = det.calibration
    out = {"detector": str(args.detector), "kind": st.kind, "threshold": det.threshold,
           "healthy_seconds": c["healthy_seconds"], "preview_s": c["preview_s"],
           "nis_before": c["nis_before"],
           "nis_after": c["nis_after"], "cusum": det.cusum, "noise_fit": c["noise_fit"],
           "logs": [g["path"] for g in c["logs"]],
           "seconds": c["seconds_to_calibrate"]}
    if not args.json:
        out["_text"] = (f"detector {args.detector}: {st.kind}, threshold {det.threshold:.3g}, "
                        f"on {c['healthy_seconds'] / 3600:.2f} healthy h; NIS "
                        f"{_fmt(c['nis_before'])} -> {_fmt(c['nis_after'])}")
    return out


def _fmt(xs) -> str:
    return "/".join("-" if x is None else f"{x:.2f}" for x in xs)


def _detect(args) -> dict:
    import time  # lazy: start-up time

    from ..monitor.detector import load_detector, run_detector  # lazy: start-up time
    from ..monitor.report import write_detection  # lazy: start-up time

    t0 = time.perf_counter()
    check_output(args.out, "--out", directory=True)
    det = load_detector(args.detector)
    if args.outputs is not None and tuple(args.outputs) != tuple(det.settings.outputs):
        from ..errors import InputError  # lazy: start-up time
        raise InputError("--outputs", ",".join(args.outputs), f"those of the detector "
                         f"{args.detector}: {','.join(det.settings.outputs)} (or none given)")
    from ..config import load_config  # lazy: start-up time
    logs = _read(args.logs, args, load_config(det.config_path), det.observer.dt)
    results = []
    for g in logs:
        stderr_log(f"[detect] {g.path}")
        results.append((g, run_detector(det, g)))
    out_dir = Path(args.out)
    summary = write_detection(out_dir, det, results, plot=not args.no_plot)
    summary["seconds"] = time.perf_counter() - t0
    if not args.json:
        rows = [f"{r['path']}: " + (f"ALARM at {r['first_alarm_s']:.1f} s"
                                    if r["first_alarm_s"] is not None else "no alarm")
                + f" (NIS {_fmt([r['nis_mean']])})" for r in summary["logs"]]
        summary["_text"] = "\n".join(rows)
    return summary
