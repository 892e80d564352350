"""The ``fowtfd`` command line: a thin front end over the library.

Every subcommand takes ``--json`` and then prints exactly one JSON object on stdout (logs go to
stderr); on an error that object is ``{"error": "...", "error_type": "..."}`` and the exit code is 2.
Every subcommand takes ``--config FILE`` to replace the built-in configuration (the paper's DTU 10MW
on the TripleSpar) by another turbine, platform or mooring.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from .version import __version__
from .cli_pipeline import (_cmd_codegen, _cmd_linearize, _cmd_simulate, _cmd_study_paper,
                           _cmd_sweep)
from .config import load_config
from .errors import FowtfdError, InputError

DESCRIPTION = """\
fowtfd: control-oriented modelling and mooring fault detection of floating offshore wind turbines.

Frame (OpenFAST): x downwind, z up, origin at the still-water level on the platform centre line.
Pose = surge, sway, heave [m], roll, pitch, yaw [rad]. SI units everywhere.
"""


def _pose(text: str) -> list[float]:
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        vals = []
    if len(vals) != 6:
        raise argparse.ArgumentTypeError(
            "--pose needs six comma-separated numbers: surge,sway,heave[m],roll,pitch,yaw[rad] "
            "(use --pose=-5,0,0,0,0,0 for a leading minus sign)")
    return vals


def _values(text: str) -> list[float]:
    """``U`` or ``START:STOP:STEP`` (STOP included) or ``a,b,c``."""
    try:
        if ":" in text:
            start, stop, step = (float(v) for v in text.split(":"))
            if step <= 0 or stop < start:
                raise ValueError
            n = int(math.floor((stop - start) / step + 1e-9)) + 1
            return [start + k * step for k in range(n)]
        return [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r}: give a number, a list a,b,c or a range START:STOP:STEP with STEP > 0") from None


def _moordyn_options(p) -> None:
    """The MoorDyn discretization options, shared by ``simulate`` and ``study paper``."""
    p.add_argument("--segments", type=int, default=80, help="MoorDyn: the suspended section's "
                   "segment length is that of a uniform line of this many segments (80: 8.8 m; "
                   "fairlead tensions within 1 %% of 160 segments, docs/moordyn.md)")
    p.add_argument("--grounded", type=float, default=250.0, metavar="M",
                   help="MoorDyn: length of each line's coarse section from the anchor, which "
                   "must stay on the seabed (250 m, in 5 segments; 0: uniform lines)")
    p.add_argument("--moordyn-dt", type=float, default=2e-3, help="MoorDyn internal step [s] "
                   "(2 ms; 3 ms is unstable at 8.8 m segments)")
    p.add_argument("--anchor-fault", choices=["grounded", "whole-line"], default="grounded",
                   help="MoorDyn anchor fault: lengthen the grounded section only (the slack "
                   "appears at the anchor, as behind a sliding anchor; default) or every segment "
                   "(the whole line sags at once); ramped over 5 s")


def _wind_options(p) -> None:
    """Turbulent inflow, shared by ``simulate`` and ``study paper`` (constant wind by default)."""
    p.add_argument("--turbulence", default=None, metavar="CLASS",
                   help="IEC 61400-1 ed. 4 normal turbulence of class A+, A, B or C (I_ref 0.18, "
                   "0.16, 0.14, 0.12): a Kaimal/IEC-coherence field over the rotor disc generated "
                   "by pyconturb, reduced to the rotor-effective wind; --wind is the mean wind at "
                   "the hub. Default: constant wind")
    p.add_argument("--turbulence-seed", type=int, default=None, metavar="N",
                   help="seed of the turbulence field (default: the wave seed); the same seeds "
                   "and settings give bit-identical results")
    p.add_argument("--ti", type=float, default=None, metavar="TI", help="hub turbulence "
                   "intensity sigma_u / V_hub instead of the class's NTM value (e.g. 0.12); "
                   "alone it implies generated turbulence")
    p.add_argument("--wind-file", default=None, metavar="BOX.bts", help="TurbSim full-field "
                   "binary file to take the wind from (the same wind as an OpenFAST run); the "
                   "grid must cover the rotor disc and the run; the mean wind is the file's")


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout, logs on stderr")
    p.add_argument("--config", metavar="FILE", help="TOML configuration overriding the built-in "
                   "default (the paper's DTU 10MW on the TripleSpar); see fowtfd/data/default.toml")


def _model_sources(p: argparse.ArgumentParser) -> None:
    """The hydrodynamic inputs of the linear model (linearize, sweep)."""
    p.add_argument("--ident", help="ident.h5 of fowtfd identify (default: identify the database, "
                   "cached)")
    p.add_argument("--hydro", help="hydrodynamic database (default: the shipped TripleSpar one)")


def _cmd_mooring(args) -> dict:
    from .models.mooring import MooringSystem, parse_fault

    faults = [parse_fault(f) for f in args.fault]
    state = MooringSystem(load_config(args.config)).evaluate(args.pose, faults)
    out = state.to_dict()
    out["units"] = {"force_6dof": "N, N, N, N m, N m, N m (moments about the platform reference "
                    "point, inertial axes)", "stiffness_6x6": "-dF/dpose, SI",
                    "pose": "m, m, m, rad, rad, rad"}
    if not args.json:
        lines = [f"line {ln['line']}: T = {ln['fairlead_tension_N'] / 1e3:10.2f} kN  "
                 f"H = {ln['H_N'] / 1e3:9.2f} kN  V = {ln['V_N'] / 1e3:9.2f} kN  "
                 f"on seabed {ln['length_on_seabed_m']:7.2f} m" + ("" if ln["intact"] else "  (broken)")
                 for ln in out["lines"]]
        with np.printoptions(precision=4, suppress=False, linewidth=140):
            text = "\n".join(lines + ["force_6dof [N, N m]: " + str(np.array(out["force_6dof"])),
                                      "stiffness_6x6 (-dF/dpose):", str(np.array(out["stiffness_6x6"]))])
        out["_text"] = text
    return out


def _cmd_study(args) -> dict:
    from .studies.mooring_report import run_mooring_report
    from .studies.rotor_report import run_rotor_report

    cfg = load_config(args.config)
    runs = {"mooring": run_mooring_report, "rotor": run_rotor_report}
    if args.name == "paper":
        args.out = args.out or "results/paper"
        return _cmd_study_paper(args)
    if args.name == "turbulence":
        from .studies.turbulence import run_turbulence_study
        winds = args.winds_turb or [12.0, 16.0, 20.0, 24.0]
        per_run_h = (args.duration - 200.0) / 3600
        healthy = max(0, math.ceil(args.hours / per_run_h / len(winds)))
        given = {k: v for k, v in (("fault_seeds", args.seeds),
                                   ("schedule_winds", args.schedule_winds)) if v is not None}
        return run_turbulence_study(cfg, args.out or "results/turbulence", winds=winds,
                                    turbulence_class=args.turbulence_class, seed=args.seed,
                                    duration_s=args.duration, healthy_runs=healthy,
                                    calibration_runs=args.calibration_runs_turb,
                                    target_years=args.target_years,
                                    preview=args.preview, jobs=args.jobs,
                                    observer_model=args.observer_model,
                                    scheduler=args.scheduler, float32=args.float32,
                                    observer_states=args.observer_states, **given)
    if args.name == "turbulence-baseline":
        from .studies.turbulence_baseline import run_turbulence_baseline
        return run_turbulence_baseline(cfg, args.out or "results/turbulence_baseline",
                                       winds=args.winds, classes=tuple(args.classes.split(",")),
                                       seed=args.seed, duration_s=args.duration, far=args.far)
    if args.name == "isolation":
        from .cli_isolation import cmd_study_isolation
        return cmd_study_isolation(args, cfg)
    args.out = args.out or "results"
    if args.name == "all":
        return {"studies": {k: f(cfg, args.out, plot=not args.no_plot) for k, f in runs.items()}}
    if args.name not in runs:
        raise InputError("study", args.name, "one of: paper, all, mooring, rotor")
    return runs[args.name](cfg, args.out, plot=not args.no_plot)


def _cmd_operating_point(args) -> dict:
    from .models.rotor import operating_points

    try:
        winds = _values(args.wind)
    except argparse.ArgumentTypeError as exc:
        raise InputError("--wind", args.wind, "a number, a list a,b,c or START:STOP:STEP") from exc
    ops = [op.to_dict() for op in operating_points(load_config(args.config), winds)]
    if ":" not in args.wind and "," not in args.wind:
        out = dict(ops[0])
    else:
        out = {"operating_points": ops}
    if not args.json:
        rows = [f"{o['wind_speed_m_s']:6.2f} m/s  {o['rotor_speed_rpm']:6.3f} rpm  "
                f"{o['blade_pitch_deg']:7.3f} deg  Q_gen {o['generator_torque_Nm'] / 1e3:8.2f} kN m  "
                f"P_aero {o['aero_power_W'] / 1e6:7.3f} MW  P_el {o['electrical_power_W'] / 1e6:7.3f} MW"
                f"  T {o['thrust_N'] / 1e3:8.1f} kN" for o in ops]
        out["_text"] = "\n".join(rows)
    return out


def _cmd_rotor_tables(args) -> dict:
    import time

    import numpy as np

    from .models.rotor import BEMSettings, compute_tables, dtu10mw_blade, save_tables
    from .models.rotor.tables import DEFAULT_PITCH_RAD, DEFAULT_TSR, default_tables_path

    cfg = load_config(args.config)
    tsr = np.array(args.tsr) if args.tsr else DEFAULT_TSR
    pitch = np.radians(args.pitch_deg) if args.pitch_deg else DEFAULT_PITCH_RAD
    out_path = args.out or str(default_tables_path())
    t0 = time.perf_counter()
    tables = compute_tables(dtu10mw_blade(cfg.rotor), tsr, pitch,
                            BEMSettings(air_density_kg_m3=cfg.rotor.air_density_kg_m3),
                            log=lambda m: print(m, file=sys.stderr, flush=True),
                            source="DTU 10MW RWT, Bak et al. 2013 (HAWC2 ae/pc/c2_def v6.0)")
    save_tables(out_path, tables)
    k = np.unravel_index(np.argmax(tables.cp), tables.cp.shape)
    return {"tables": out_path, "n_tsr": len(tsr), "n_pitch": len(pitch),
            "seconds": time.perf_counter() - t0, "cp_max": float(tables.cp[k]),
            "tsr_at_cp_max": float(tables.tsr[k[0]]),
            "pitch_deg_at_cp_max": float(np.degrees(tables.pitch_rad[k[1]])),
            "rotor_radius_m": tables.rotor_radius_m}


def _cmd_hydro(args) -> dict:
    from .models.hydro import HydroDatabase

    if args.hydro_command == "info":
        from .models.hydro.database import default_database_path
        path = args.file or str(default_database_path())
        out = HydroDatabase.from_hdf5(path).summary()
        out["file"] = path
        return out
    cfg = load_config(args.config)
    log = lambda m: print(m, file=sys.stderr, flush=True)          # noqa: E731
    if args.hydro_command == "compute":
        from .models.hydro.bem import (compute_database, default_omegas, hull_geometry,
                                       panel_size_for)
        try:
            depth = float(args.depth) if args.depth is not None else None
        except ValueError:
            raise InputError("--depth", args.depth, "a depth in m, or inf") from None
        size = panel_size_for(hull_geometry(cfg), args.panels) if args.panels else args.panel_size
        db = compute_database(cfg, panel_size_m=size,
                              omegas=default_omegas(args.omega_max, args.omega_step,
                                                    args.omega_min),
                              water_depth=depth, log=log,
                              checkpoint=Path(args.out).with_suffix(".raw.npz"))
        db.to_hdf5(args.out)
        out = db.summary()
        out["file"] = args.out
        return out
    from .studies.hydro_convergence import run_convergence
    return run_convergence(cfg, args.out, log=log)


def _cmd_platform(args) -> dict:
    from .models.hydro.database import load_database
    from .models.platform import platform_report

    cfg = load_config(args.config)
    out = platform_report(cfg, load_database(args.hydro) if args.hydro else None)
    if not args.json:
        mb, T = out["mass_budget"], out["natural_periods_s"]
        rows = [f"{it['name']:28s} {it['mass_kg'] / 1e3:10.1f} t   z_G {it['cog_m'][2]:8.2f} m"
                for it in mb["items"]]
        rows += [f"total {mb['total_mass_kg'] / 1e3:.1f} t, CoG {mb['cog_m']} m, "
                 f"ballast fill {mb['ballast_fill_height_m']:.2f} m, "
                 f"GM {out['metacentric_height_m']:.2f} m",
                 "natural periods [s]: " + ", ".join(f"{k} {v:.1f}" for k, v in T.items())]
        out["_text"] = "\n".join(rows)
    return out


def _cmd_identify(args) -> dict:
    from .identify import identify
    from .models.hydro.database import database_for, load_database

    db = load_database(args.hydro) if args.hydro else database_for(load_config(args.config))
    print(f"[identify] {db.n_frequencies} frequencies from {args.hydro or 'the shipped database'}",
          file=sys.stderr)
    method = args.method or db.metadata.get("identification", "default")
    result = identify(db, radiation_r2=args.radiation_r2, excitation_r2=args.excitation_r2,
                      method=method)
    result.to_hdf5(args.out)
    out = result.summary()
    if not out["targets"]["met"]:
        print(f"[identify] WARNING: target fit not reached for {', '.join(out['targets']['missed'])}"
              " (the best fits up to the maximum order are written)", file=sys.stderr)
    out["file"] = args.out
    if not args.no_plot:
        png = str(Path(args.out).with_suffix(".png"))
        from .plots.identify import plot_identification
        plot_identification(result, db, png)
        out["figure"] = png
    return out


def _cmd_config(args) -> dict:
    return load_config(args.config).to_dict()


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="fowtfd", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"fowtfd {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("mooring", help="mooring line tensions, 6-DOF force and stiffness at a pose",
                       description="Quasi-static catenary mooring at one platform pose: per-line "
                       "fairlead tension, H, V and length on the seabed; the 6-DOF load on the "
                       "platform about its reference point and its exact 6x6 stiffness -dF/dpose.")
    p.add_argument("--pose", type=_pose, default=[0.0] * 6, metavar="S,SW,H,R,P,Y",
                   help="surge,sway,heave [m],roll,pitch,yaw [rad]; default the neutral pose")
    p.add_argument("--fault", action="append", default=[], metavar="SPEC",
                   help="LINE:fairlead (line parted at the fairlead) or LINE:anchor:THETA (anchor "
                   "slid THETA m towards the platform); repeatable; lines are numbered from 1")
    _common(p)
    p.set_defaults(func=_cmd_mooring)

    p = sub.add_parser("study", help="run a study and write its results (HDF5 + PNG)",
                       description="Run a named study. 'mooring': the mooring report (neutral "
                       "tensions, stiffness, offset-force curves healthy and with the paper's four "
                       "faults) in OUT/mooring_report.h5 and .png. 'rotor': steady operating "
                       "points over the wind range, gain schedule and Cp surface in "
                       "OUT/rotor_report.h5 and .png. 'all': both. 'paper': the paper's case "
                       "study end to end (identification, linearization, observer, healthy "
                       "calibration runs, the healthy test run and the fault runs of the paper's "
                       "Table 2, detection) into OUT (default results/paper): results.h5, "
                       "fig3_linear_vs_plant.png, fig4_detection.png, summary.md. "
                       "'turbulence': mooring fault detection in turbulence without a wind "
                       "sensor: the wind-estimating observer scheduled over 8-25 m/s and a CUSUM "
                       "whose threshold is set for one false alarm per --target-years, beside the "
                       "paper's detector, on healthy hours and fault runs at 12, 16, 20, 24 m/s "
                       "(results/turbulence: summary.md/.json, results.h5, a PNG). "
                       "'turbulence-baseline': the platform's response to IEC turbulence "
                       "(classes C, B, A at 12, 16, 20 m/s) and the false alarms of the paper's "
                       "detector, calibrated in constant wind, with the observer given the true "
                       "rotor-effective wind, the nacelle anemometer or the mean wind "
                       "(results/turbulence_baseline: summary.md/.json, results.h5, a PNG). "
                       "'isolation': after the alarm, which line, which fault, how large "
                       "(results/isolation; docs/isolation.md).")
    p.add_argument("name", choices=["paper", "turbulence", "turbulence-baseline", "isolation",
                                    "all", "mooring", "rotor"], help="which study")
    p.add_argument("--out", default=None, help="output directory (default: results, or "
                   "results/paper for 'paper')")
    p.add_argument("--no-plot", action="store_true", help="skip the PNG figure")
    g = p.add_argument_group("paper study")
    g.add_argument("--wind", type=float, default=16.0, help="mean wind speed [m/s] (16)")
    g.add_argument("--seed", type=int, default=1, help="wave seed of the test runs (1)")
    g.add_argument("--lines", default="1,2", help="lines whose two faults are run (1,2: the "
                   "paper's four load cases)")
    g.add_argument("--far", type=float, default=0.01, help="design false-alarm rate (0.01)")
    g.add_argument("--theta", type=float, default=150.0,
                   help="anchor slide [m] for lines other than 1 and 2 (150)")
    g.add_argument("--healthy-runs", type=int, default=0,
                   help="Monte Carlo: healthy runs for the empirical false-alarm rate")
    g.add_argument("--calibration-runs", type=int, default=2, help="healthy calibration runs (2)")
    g.add_argument("--method", choices=["chebyshev", "chi2"], default="chebyshev",
                   help="threshold: Chebyshev (the paper's) or chi-square")
    g.add_argument("--persistence", type=int, default=1, help="consecutive samples above the "
                   "threshold to raise an alarm (1)")
    g.add_argument("--no-sensor-noise", action="store_true", help="noise-free measurements")
    g.add_argument("--mooring", choices=["quasi-static", "moordyn"], default="quasi-static",
                   help="mooring of the plant (the observer's linear model is the same)")
    _moordyn_options(g)
    _wind_options(g)
    g.add_argument("--observer-wind", choices=["rews", "anemometer", "anemometer-ntf", "mean"],
                   default="rews", help="the wind speed the observer is given: the true "
                   "rotor-effective wind (rews, the paper's assumption), the nacelle anemometer "
                   "as read or with its steady induction bias removed (anemometer-ntf), or the "
                   "constant mean of its operating point")
    g.add_argument("--jobs", type=int, default=None, metavar="N", help="plant runs on a dask "
                   "LocalCluster of N worker processes (1: in this process, no dask; default: "
                   "one per CPU for 16 runs or more, else 1); the results do not depend on N")
    g.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT", help="run the plant "
                   "runs on this dask scheduler's workers instead (docs/campaign.md)")
    g.add_argument("--no-c-check", action="store_true",
                   help="skip comparing the generated C observer with the Python one")
    g.add_argument("--float32", action="store_true", help="also run every run through the "
                   "float32 C library and compare it with the float64 one (residuals in units "
                   "of their healthy std, alarms, detection times); for 'turbulence' the new "
                   "detector's library, its CUSUM included")
    g = p.add_argument_group("turbulence study (also --seed, --far, --jobs, --scheduler, "
                            "--duration)")
    g.add_argument("--class", dest="turbulence_class", default="B", choices=["A+", "A", "B", "C"],
                   help="IEC turbulence class of every run (B)")
    g.add_argument("--hours", type=float, default=4.0, help="healthy test hours in all, spread "
                   "over the winds (4; the issue's target is 100)")
    g.add_argument("--seeds", type=int, default=None, help="fault runs per fault and wind "
                   "(turbulence: 2; isolation: 3 per case)")
    g.add_argument("--turbulence-winds", dest="winds_turb", type=_values, default=None,
                   metavar="SPEC", help="mean winds [m/s] (12,16,20,24)")
    g.add_argument("--schedule-winds", type=_values, default=None, metavar="SPEC",
                   help="the scheduled observer's wind grid [m/s] (8:25:1); a scheduling wind "
                   "outside it is clipped and counted (scheduling_samples_outside_envelope): "
                   "extend it down for a turbine rated lower than the DTU 10MW's 11.4 m/s")
    g.add_argument("--turbulence-calibration-runs", dest="calibration_runs_turb", type=int,
                   default=4, help="healthy CUSUM calibration runs per wind (4)")
    g.add_argument("--target-years", type=float, default=1.0, help="mean time between false "
                   "alarms the CUSUM threshold is set for [years of operation] (1)")
    g.add_argument("--preview", choices=["perfect", "radar", "none"], default="radar",
                   help="the wave preview the observer gets (radar: with the prediction error)")
    g.add_argument("--observer-model", choices=["nonlinear", "linear"], default="nonlinear",
                   help="the new observer's prediction: the linear models plus the nonlinear "
                   "model's residual (nonlinear, default) or the scheduled linear models alone")
    g.add_argument("--observer-states", type=int, default=0, metavar="N",
                   help="the new observer's states: 0 the full model (108, default), N its "
                   "reduction to N on one basis for the whole grid (hydro states reduced; 32 "
                   "fits a 256 kB-flash microcontroller: docs/embedded.md)")
    g = p.add_argument_group("turbulence-baseline study (also --seed, --far)")
    g.add_argument("--winds", type=_values, default=[12.0, 16.0, 20.0], metavar="SPEC",
                   help="mean winds [m/s] (12,16,20)")
    g.add_argument("--classes", default="C,B,A", help="IEC turbulence classes (C,B,A)")
    g.add_argument("--duration", type=float, default=1600.0, help="run length [s] (1600)")
    from .cli_isolation import add_isolability_parser, add_study_options
    add_study_options(p)            # 'isolation': after the alarm, which line, which fault
    _common(p)
    p.set_defaults(func=_cmd_study)

    p = sub.add_parser("operating-point", help="steady rotor + controller state at mean wind speeds",
                       description="Steady operating point of the rigid rotor with its baseline "
                       "controller: rotor speed, pitch, generator torque (high-speed shaft), "
                       "aerodynamic torque, power and thrust. --wind U prints one object; a range "
                       "or list prints {\"operating_points\": [...]}.")
    p.add_argument("--wind", required=True, metavar="U|START:STOP:STEP|a,b",
                   help="mean wind speed(s) at the hub [m/s], within cut-in..cut-out (4..25)")
    _common(p)
    p.set_defaults(func=_cmd_operating_point)

    p = sub.add_parser("rotor", help="rotor utilities", description="Rotor utilities.")
    rsub = p.add_subparsers(dest="rotor_command", required=True, metavar="ROTOR_COMMAND")
    q = rsub.add_parser("tables", help="regenerate the Cp/Ct/Cq tables by BEM",
                        description="Run the BEM over a grid of tip-speed ratio and pitch and write "
                        "the Cp, Ct, Cq surfaces to HDF5 (default: the package's shipped table). "
                        "Takes about half a minute for the default 57 x 73 grid.")
    q.add_argument("--out", help="output HDF5 file (default: the shipped table in the package)")
    q.add_argument("--tsr", type=_values, help="tip-speed ratios, e.g. 2:16:0.25 (default)")
    q.add_argument("--pitch-deg", type=_values, help="pitch angles [deg], e.g. -4:32:0.5 (default)")
    _common(q)
    q.set_defaults(func=_cmd_rotor_tables)

    p = sub.add_parser("hydro", help="hydrodynamic database: compute (Capytaine), info, convergence",
                       description="The TripleSpar's hydrodynamic database (radiation, excitation, "
                       "hydrostatics). 'compute' runs Capytaine (pip install 'fowtfd[hydro]'); "
                       "'info' summarises a database file; 'convergence' reruns the mesh study "
                       "behind the shipped database.")
    hsub = p.add_subparsers(dest="hydro_command", required=True, metavar="HYDRO_COMMAND")
    q = hsub.add_parser("compute", help="run Capytaine and write a database (minutes)",
                        description="Radiation of all six DOFs and diffraction for the wave "
                        "heading over omega_step..omega_max, plus omega = inf; frequencies whose "
                        "damping is not positive semi-definite are dropped. Progress on stderr.")
    g = q.add_mutually_exclusive_group()
    g.add_argument("--panel-size", type=float, default=1.5,
                   help="panel size [m] (default 1.5: 4128 panels, resolves up to 2.72 rad/s)")
    g.add_argument("--panels", type=int, help="about this many hull panels (sets the panel size)")
    q.add_argument("--omega-min", type=float, default=0.02, help="lowest frequency [rad/s]")
    q.add_argument("--omega-max", type=float, default=2.5, help="highest frequency [rad/s]")
    q.add_argument("--omega-step", type=float, default=0.025, help="frequency step [rad/s]")
    q.add_argument("--depth", default=None, help="water depth [m] or inf (default: config, 180)")
    q.add_argument("--out", required=True, help="output HDF5 file")
    _common(q)
    q.set_defaults(func=_cmd_hydro)
    q = hsub.add_parser("info", help="summarise a database (default: the shipped one)")
    q.add_argument("file", nargs="?", help="database HDF5 file")
    _common(q)
    q.set_defaults(func=_cmd_hydro)
    q = hsub.add_parser("convergence", help="mesh convergence study (coarse/medium/fine)")
    q.add_argument("--out", required=True, help="output directory")
    _common(q)
    q.set_defaults(func=_cmd_hydro)

    p = sub.add_parser("platform", help="mass budget, restoring stiffness, natural periods",
                       description="The platform's mass budget (the ballast closes the vertical "
                       "balance with the mooring's pull), its hydrostatic, gravity and mooring "
                       "stiffness and the natural periods with frequency-dependent added mass.")
    p.add_argument("--hydro", help="hydrodynamic database (default: the shipped TripleSpar one)")
    _common(p)
    p.set_defaults(func=_cmd_platform)

    p = sub.add_parser("identify", help="fit radiation and excitation state-space models",
                       description="Radiation memory (vector fitting of K(jw) = B + jw(A - A_inf) per "
                       "significant DOF pair, stable, passive, K(0) = 0) and wave excitation (the "
                       "paper's four steps: IRF, causalising delay, integration and "
                       "differentiator, ERA subspace realization refined by prediction-error "
                       "minimisation). The excitation model's input is the wave elevation delay_s "
                       "ahead. Writes OUT (HDF5) and OUT with .png.")
    p.add_argument("--hydro", help="hydrodynamic database (default: the shipped TripleSpar one)")
    p.add_argument("--out", required=True, help="output HDF5 file, e.g. ident.h5")
    p.add_argument("--radiation-r2", type=float, default=None, help="target fit per pair "
                   "(default 0.99; compact 0.985)")
    p.add_argument("--excitation-r2", type=float, default=None, help="target fit per DOF "
                   "(default 0.995: the wave band within ~2 %% of the peak; compact 0.95)")
    p.add_argument("--method", choices=("default", "compact"), default=None,
                   help="compact: common-pole group fits balanced-truncated, frequency-domain "
                   "excitation fits (docs/identify_compact.md); default: the database's choice "
                   "(an imported OpenFAST deck asks for compact), else default")
    p.add_argument("--no-plot", action="store_true", help="skip the PNG")
    _common(p)
    p.set_defaults(func=_cmd_identify)

    p = sub.add_parser("simulate", help="time-domain plant run (closed loop, waves, faults)",
                       description="Simulate the closed-loop nonlinear FOWT (rotor, 6-DOF platform, "
                       "implicit catenary mooring, radiation by convolution, JONSWAP wave loads by "
                       "superposition, baseline controller) from the steady state of the mean wind. "
                       "Output every 0.1 s to OUT (HDF5, layout in fowtfd.models.simulate) and a PNG "
                       "next to it. The step is generated C, compiled once and cached.")
    p.add_argument("--wind", type=float, default=16.0, help="mean wind speed [m/s] (default 16; "
                   "with --turbulence the mean at the hub; ignored with --wind-file)")
    p.add_argument("--hs", type=float, default=2.66, help="significant wave height [m] (2.66)")
    p.add_argument("--tp", type=float, default=7.42, help="peak period [s] (7.42)")
    p.add_argument("--gamma", type=float, default=3.3, help="JONSWAP peak enhancement (3.3)")
    p.add_argument("--duration", type=float, default=1600.0, help="run length [s] (1600)")
    p.add_argument("--seed", type=int, default=0, help="wave phase seed (bit-reproducible)")
    p.add_argument("--fault", action="append", default=[], metavar="SPEC",
                   help="LINE:fairlead@T (line parts at the fairlead at T s) or "
                   "LINE:anchor:THETA@T (anchor slides THETA m towards the platform); repeatable")
    p.add_argument("--mooring", choices=["quasi-static", "moordyn"], default="quasi-static",
                   help="mooring model of the plant: the implicit catenary (default) or MoorDyn's "
                   "lumped-mass lines (needs the moordyn extra; see docs/moordyn.md)")
    _moordyn_options(p)
    _wind_options(p)
    p.add_argument("--save-lines", action="store_true", help="with MoorDyn: store every line's "
                   "node positions each second (/lines in the HDF5) and plot the line shapes")
    p.add_argument("--out", default="sim.h5", help="output HDF5 file (default sim.h5)")
    p.add_argument("--no-plot", action="store_true", help="skip the PNG")
    _common(p)
    p.set_defaults(func=_cmd_simulate)

    p = sub.add_parser("linearize", help="the wave-excited linear model (A_c, B_c) at a wind speed",
                       description="Exact linearization (CasADi) of the nonlinear FOWT at the steady "
                       "operating point of a mean wind speed, with the identified radiation and "
                       "wave-excitation models appended (the paper's eq. ssmodel). States: rotor "
                       "speed, platform velocities and positions, radiation, excitation; inputs: "
                       "blade pitch, wind speed, generator torque, the wave elevation delay_s "
                       "ahead; outputs: rotor speed, surge, pitch. All deviations from the "
                       "operating point. Writes OUT (HDF5) and optionally a MATLAB file.")
    p.add_argument("--wind", type=float, default=16.0, help="mean wind speed [m/s] (default 16)")
    _model_sources(p)
    p.add_argument("--out", default="lin.h5", help="output HDF5 (default lin.h5)")
    p.add_argument("--mat", help="also write this MATLAB .mat file")
    p.add_argument("--closed-loop", action="store_true",
                   help="linearize with the baseline controller's states (inputs: wind, wave)")
    _common(p)
    p.set_defaults(func=_cmd_linearize)

    p = sub.add_parser("sweep", help="linearize over wind speeds; tracked modes, Campbell plot",
                       description="Linearize at every wind speed of --wind, track the modes from "
                       "point to point (eigenvector MAC), write OUT (HDF5) and PNGs of natural "
                       "frequency and damping against wind speed and of Bode magnitudes at a few "
                       "wind speeds. A point that fails is reported and the others are kept.")
    p.add_argument("--wind", type=_values, default=_values("4:25:0.5"), metavar="SPEC",
                   help="START:STOP:STEP (STOP included) or a,b,c (default 4:25:0.5)")
    _model_sources(p)
    p.add_argument("--out", default="sweep.h5", help="output HDF5 (default sweep.h5)")
    p.add_argument("--closed-loop", action="store_true", help="with the controller's states")
    p.add_argument("--no-plot", action="store_true", help="skip the PNGs")
    _common(p)
    p.set_defaults(func=_cmd_sweep)

    p = sub.add_parser("codegen", help="generate the observer (+ fault detector) as C99",
                       description="Write a self-contained C99 library of the Kalman observer step "
                       "with the Mahalanobis fault detector (fowtfd_observer.c/.h), a Makefile, an "
                       "example main.c and a replay program (stdin rows 'u1..um y1..yp' -> stdout "
                       "rows 'y_hat z d alarm'). Inputs in physical units: blade pitch [rad], "
                       "wind speed [m/s], generator torque [N m], wave elevation previewed by "
                       "delay_s [m]; measurements rotor speed [rad/s], surge [m], pitch [rad].")
    p.add_argument("--wind", type=float, default=16.0, help="mean wind speed [m/s] (16)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--far", type=float, default=0.01, help="design false-alarm rate (0.01)")
    p.add_argument("--seed", type=int, default=1, help="seed of the calibration runs")
    p.add_argument("--no-detector", action="store_true",
                   help="skip the detector's calibration (d is then the plain residual norm and "
                   "alarm is never raised)")
    p.add_argument("--float32", action="store_true", help="single-precision build")
    p.add_argument("--compile", action="store_true", help="also run make in OUT")
    _common(p)
    p.set_defaults(func=_cmd_codegen)

    p = sub.add_parser("config", help="print the configuration in use",
                       description="Print the configuration (built-in default or --config FILE).")
    _common(p)
    p.set_defaults(func=_cmd_config)

    from .cli_campaign import add_campaign_parser       # fowtfd campaign run / report
    add_campaign_parser(sub)
    from .cli_import import add_import_parser           # fowtfd import openfast
    add_import_parser(sub)
    add_isolability_parser(sub, _common)                # fowtfd isolability
    return parser


def _join_negative_values(argv: list[str]) -> list[str]:
    """``--pose -5,0,...`` -> ``--pose=-5,0,...``: argparse would take the value for an option."""
    out, i = [], 0
    while i < len(argv):
        a = argv[i]
        if a == "--pose" and i + 1 < len(argv) and argv[i + 1][:2].lstrip("-")[:1] in "0123456789.":
            out.append(f"{a}={argv[i + 1]}")
            i += 2
        else:
            out.append(a)
            i += 1
    return out


def _one_blas_thread() -> None:
    """One BLAS thread in this process and its children, unless the user set a thread count:
    fowtfd's matrices have at most a few hundred rows, where threads gain nothing, and on a
    loaded machine OpenBLAS's spinning threads cost 5x the CPU (the VolturnUS-S identification:
    235 s CPU with two threads, 42 s with one; dask's workers are single-threaded already)."""
    import os
    if any(os.environ.get(k) for k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS",
                                       "MKL_NUM_THREADS")):
        return
    os.environ["OPENBLAS_NUM_THREADS"] = "1"        # for the processes this one starts
    from threadpoolctl import threadpool_limits
    threadpool_limits(limits=1, user_api="blas")    # numpy's BLAS, loaded already


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else list(argv)))
    _one_blas_thread()
    try:
        out = args.func(args)
    except FowtfdError as exc:
        print(f"fowtfd {args.command}: error: {exc}", file=sys.stderr)
        if args.json:
            print(json.dumps({"error": str(exc), "error_type": type(exc).__name__}))
        return 2
    text = out.pop("_text", None)
    if args.json:
        print(json.dumps(out))
    else:
        print(text if text is not None else json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
