"""The command-line front ends of the pipeline's later stages (plant, linearization, observer C,
the paper study); :mod:`fowtfd.cli` holds the parser and the dispatch."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from .config import load_config
from .errors import InputError
from .models.hydro.database import database_for, load_database

def _cmd_simulate(args) -> dict:
    from .models.mooring import parse_fault
    from .models.simulate import Plant
    from .plots.simulation import plot_simulation

    cfg = load_config(args.config)
    faults = tuple(parse_fault(f) for f in args.fault)
    print("[simulate] building the compiled plant (cached after the first time)", file=sys.stderr)
    if args.mooring == "moordyn":
        from .models.simulate_moordyn import MoorDynPlant
        plant = MoorDynPlant(cfg, segments=args.segments, dt_internal=args.moordyn_dt,
                             grounded_m=args.grounded, anchor_fault=args.anchor_fault,
                             save_lines_every_s=1.0 if args.save_lines else 0.0)
    else:
        plant = Plant(cfg)
    print(f"[simulate] plant ready in {plant.compile_seconds:.1f} s "
          f"({'compiled' if plant.compiled_now else 'from the cache'}); running "
          f"{args.duration:g} s", file=sys.stderr)
    wfield = _wind_field(cfg, args, args.wind, args.duration, args.seed)
    res = plant.run(wind=args.wind if wfield is None else wfield, duration_s=args.duration,
                    hs=args.hs, tp=args.tp, gamma=args.gamma, seed=args.seed, faults=faults,
                    progress=True)
    res.to_hdf5(args.out)
    out = res.summary()
    out.update({"compile_seconds": plant.compile_seconds, "file": args.out,
                "mooring": args.mooring,
                "faults": [str(f) for f in faults],
                "wind_speed_m_s": float(res.wind.mean()) if wfield is not None else args.wind,
                "seed": args.seed,
                "hs_m": args.hs, "tp_s": args.tp, "gamma": args.gamma})
    if "moordyn" in res.extra:
        out["moordyn"] = res.extra["moordyn"]
    if not args.no_plot:
        png = str(Path(args.out).with_suffix(".png"))
        plot_simulation(res, png)
        out["figure"] = png
        if "line_nodes" in res.extra:
            from .plots.simulation import plot_line_shapes
            lines_png = str(Path(args.out).with_name(Path(args.out).stem + "_lines.png"))
            plot_line_shapes(res, lines_png)
            out["line_figure"] = lines_png
    return out


def _wind_field(cfg, args, wind, duration_s, seed):
    """The turbulent field of ``--turbulence/--ti/--wind-file``, or None (constant wind)."""
    from .models.inflow.wind import run_wind
    if args.turbulence is None and args.ti is None and args.wind_file is None:
        return None
    tseed = seed if args.turbulence_seed is None else args.turbulence_seed
    print("[wind] " + (f"reading {args.wind_file}" if args.wind_file else
                       f"generating the turbulence field (seed {tseed})"), file=sys.stderr)
    return run_wind(cfg, wind=wind, duration_s=duration_s, turbulence=args.turbulence,
                    turbulence_seed=tseed, ti=args.ti, wind_file=args.wind_file)


def _cmd_linearize(args) -> dict:
    import time

    from .linearize import linearize

    t0 = time.perf_counter()
    cfg = load_config(args.config)
    db = load_database(args.hydro) if args.hydro else database_for(cfg)
    lin = linearize(cfg, args.wind, ident=args.ident, db=db, closed_loop=args.closed_loop)
    lin.to_hdf5(args.out)
    out = lin.summary()
    op = out["operating_point"]
    out["operating_point"] = {k: op[k] for k in ("rotor_speed_rpm", "blade_pitch_deg", "surge_m",
                                                 "heave_m", "pitch_deg", "fairlead_tension_N")}
    out["operating_point_full"] = op
    out["modes"] = [{"name": m["name"], "frequency_hz": m["frequency_hz"],
                     "damping_ratio": m["damping_ratio"]} for m in out["modes"]]
    out["file"] = args.out
    if args.mat:
        lin.to_mat(args.mat)
        out["mat_file"] = args.mat
    out["seconds"] = time.perf_counter() - t0
    if not args.json:
        rows = [f"{m['name']:>12s} {m['frequency_hz']:10.5f} Hz  damping {100 * m['damping_ratio']:7.3f} %"
                for m in out["modes"]]
        out["_text"] = (f"linear model at {args.wind} m/s: {lin.n_states} states, inputs "
                        f"{', '.join(lin.input_names)}; outputs {', '.join(lin.output_names)}\n"
                        f"operating point: {json.dumps(out['operating_point'])}\n"
                        + "\n".join(rows) + f"\nwritten {args.out}")
        for key, what in (("unstable_modes", "unstable (growing)"),
                          ("marginal_modes", "marginal (a zero eigenvalue)")):
            if out[key]:
                out["_text"] += f"\n{what}: " + ", ".join(
                    f"{m['name']} {m['frequency_hz']:.5f} Hz ({100 * m['damping_ratio']:.3f} %)"
                    for m in out[key])
        if "drag_linearization" in out:
            d = out["drag_linearization"]
            out["_text"] += (f"\nquadratic drag: equivalent linear damping ({d['terms']} terms, "
                             f"{d.get('iterations', 0)} iterations)")
    return out


def _cmd_sweep(args) -> dict:
    from .linearize import sweep
    from .plots.sweep import plot_bode, plot_campbell

    cfg = load_config(args.config)
    db = load_database(args.hydro) if args.hydro else database_for(cfg)
    from .identify import load_identification
    ident = None if args.ident is None else load_identification(args.ident, db)
    res = sweep(cfg, args.wind, ident=ident, db=db, closed_loop=args.closed_loop, progress=True)
    out = res.to_dict()
    if res.models:
        res.to_hdf5(args.out)
        out["file"] = args.out
        if not args.no_plot:
            stem = Path(args.out).with_suffix("")
            out["figures"] = [str(plot_campbell(res, f"{stem}_campbell.png")),
                              str(plot_bode(res, f"{stem}_bode.png"))]
    elif res.failures:
        raise InputError("--wind", [f["wind_speed_m_s"] for f in res.failures],
                         "wind speeds whose operating point exists", res.failures[0]["error"])
    return out


def _cmd_study_paper(args) -> dict:
    from .studies.paper import run_paper_study

    try:
        lines = tuple(int(v) for v in args.lines.split(","))
    except ValueError:
        raise InputError("--lines", args.lines, "comma-separated line numbers, e.g. 1,2") from None
    return run_paper_study(load_config(args.config), args.out, wind=args.wind, seed=args.seed,
                           lines=lines, far=args.far, theta=args.theta,
                           healthy_runs=args.healthy_runs, calibration_runs=args.calibration_runs,
                           method=args.method, persistence=args.persistence,
                           sensor_noise=not args.no_sensor_noise, check_c=not args.no_c_check,
                           mooring=args.mooring, segments=args.segments,
                           moordyn_dt=args.moordyn_dt, grounded_m=args.grounded,
                           anchor_fault=args.anchor_fault, jobs=args.jobs,
                           turbulence=args.turbulence, turbulence_seed=args.turbulence_seed,
                           ti=args.ti, wind_file=args.wind_file,
                           observer_wind=args.observer_wind, scheduler=args.scheduler,
                           float32=getattr(args, "float32", False))


def _cmd_codegen(args) -> dict:
    import time

    from .linearize import linearize
    from .linearize.reduce import observer_model
    from .observer import design_observer
    from .targets.observer_c import generate

    t0 = time.perf_counter()
    cfg = load_config(args.config)
    obs = design_observer(observer_model(linearize(cfg, args.wind), cfg))
    t_cal = 0.0
    if not args.no_detector:
        from . import fd
        from .runs.signals import calibration_residuals
        print("[codegen] calibrating the detector on 2 healthy plant runs", file=sys.stderr)
        t1 = time.perf_counter()
        stats = fd.calibrate(calibration_residuals(cfg, obs, args.wind, seed=args.seed))
        obs = obs.with_detector(fd.detector_params(stats, args.far))
        t_cal = time.perf_counter() - t1
    t1 = time.perf_counter()
    files = generate(obs, args.out, float32=args.float32,
                     mean_drift_file=cfg.plant.mean_drift_file)
    out = {"out_dir": args.out, "files": files, "states": obs.n, "inputs": list(obs.input_names),
           "outputs": list(obs.output_names), "wind_speed_m_s": args.wind,
           "preview_s": obs.delay_s, "float32": args.float32,
           "detector": None if obs.detector is None else
           {"threshold": obs.detector.threshold, "far": args.far}}
    if args.compile:
        import subprocess
        proc = subprocess.run(["make", "-C", args.out], capture_output=True, text=True)
        if proc.returncode != 0:
            raise InputError("generated C", "a compile error", "code that compiles",
                             proc.stderr[-1500:])
        out["compiled"] = True
    out["calibration_seconds"] = t_cal
    out["codegen_compile_seconds"] = time.perf_counter() - t1
    out["seconds"] = time.perf_counter() - t0
    return out
