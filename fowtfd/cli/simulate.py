"""``fowtfd simulate``: a time-domain run of the closed-loop plant (waves, wind, faults).

The command line is checked before the plant is built (seconds, minutes on a cold cache): the
run's length and faults (:func:`fowtfd.models.simulate.check_run`), the sea
(:func:`fowtfd.models.waves.check_sea`), a constant wind's operating range
(:func:`fowtfd.models.rotor.operating.check_wind`), MoorDyn's options with ``--mooring moordyn``
(:func:`fowtfd.models.mooring.moordyn.check_moordyn`), the output path; the wind field (turbulence
or a TurbSim file, with their own checks: a missing file is the first) is made before the plant
too.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from ..config import PAPER_SEA, load_config
from .common import add_common, check_output, log, moordyn_options, wind_options

_HELP = ("Simulate the closed-loop nonlinear FOWT (rotor, 6-DOF platform, implicit catenary "
         "mooring, radiation by convolution, JONSWAP wave loads by superposition, baseline "
         "controller) from the steady state of the mean wind. Output every 0.1 s to OUT (HDF5, "
         "layout in fowtfd.models.simulate) and a PNG next to it. The step is generated C, "
         "compiled once and cached. The command line is checked before the plant is built.")


#: the sea's directions and swell on the command line: flag, [sea] field, type, help
SEA_FLAGS = (
    ("--wave-heading", "heading_deg", float, ("the wind sea's heading [deg]: the direction the "
     "waves travel to, from +x (the wind's direction) towards +y; the wind-wave misalignment")),
    ("--directions", "directions", int, ("cos-2s direction bins of each component (1: "
     "long-crested)")),
    ("--spreading", "spreading_exponent", float, "the wind sea's cos-2s exponent s"),
    ("--swell-hs", "swell_hs_m", float, "the swell's significant wave height [m] (0: none)"),
    ("--swell-tp", "swell_tp_s", float, "the swell's peak period [s]"),
    ("--swell-gamma", "swell_gamma", float, "the swell's JONSWAP peak enhancement"),
    ("--swell-heading", "swell_heading_deg", float, ("the swell's heading [deg], as "
     "--wave-heading")),
    ("--swell-spreading", "swell_spreading_exponent", float, "the swell's cos-2s exponent s"))


def with_sea_flags(cfg, args):
    """``cfg`` with the command line's ``[sea]`` flags (:data:`SEA_FLAGS`) applied (checked by
    the section: an out-of-range value names ``sea.<field>``)."""
    given = {field: getattr(args, f"sea_{field}") for _, field, _, _ in SEA_FLAGS
             if getattr(args, f"sea_{field}", None) is not None}
    if not given:
        return cfg
    return dataclasses.replace(cfg, sea=dataclasses.replace(cfg.sea, **given))


def add_parser(sub) -> None:
    p = sub.add_parser("simulate", help="time-domain plant run (closed loop, waves, faults)",
                       description=_HELP)
    p.add_argument("--wind", type=float, default=16.0, help="mean wind speed [m/s] (default 16; "
                   "with --turbulence the mean at the hub; ignored with --wind-file)")
    sea = PAPER_SEA                 # the paper's sea, declared once (fowtfd.config.sea)
    p.add_argument("--hs", type=float, default=sea.hs_m,
                   help=f"significant wave height [m] ({sea.hs_m})")
    p.add_argument("--tp", type=float, default=sea.tp_s, help=f"peak period [s] ({sea.tp_s})")
    p.add_argument("--gamma", type=float, default=sea.gamma,
                   help=f"JONSWAP peak enhancement ({sea.gamma})")
    for flag, field, kind, what in SEA_FLAGS:
        p.add_argument(flag, type=kind, default=None, dest=f"sea_{field}",
                       help=f"{what} (overrides [sea] {field}; default: the configuration's)")
    p.add_argument("--duration", type=float, default=1600.0, help="run length [s] (1600)")
    p.add_argument("--seed", type=int, default=0, help="wave phase seed (bit-reproducible)")
    p.add_argument("--fault", action="append", default=[], metavar="SPEC",
                   help="LINE:fairlead@T (line parts at the fairlead at T s) or "
                   "LINE:anchor:THETA@T (anchor slides THETA m towards the platform); repeatable")
    p.add_argument("--mooring", choices=["quasi-static", "moordyn"], default="quasi-static",
                   help="mooring model of the plant: the implicit catenary (default) or MoorDyn's "
                   "lumped-mass lines (needs the moordyn extra; see docs/moordyn.md)")
    moordyn_options(p)
    wind_options(p)
    p.add_argument("--save-lines", action="store_true", help="with MoorDyn: store every line's "
                   "node positions each second (/lines in the HDF5) and plot the line shapes")
    p.add_argument("--out", default="sim.h5", help="output HDF5 file (default sim.h5)")
    p.add_argument("--no-plot", action="store_true", help="skip the PNG")
    add_common(p)
    p.set_defaults(func=run)


def turbulent(args) -> bool:
    """Whether the command line asks for a wind field (turbulence or a TurbSim file)."""
    return not (args.turbulence is None and args.ti is None and args.wind_file is None)


def check(cfg, args) -> tuple:
    """The checks of :meth:`Plant.run` on this command line, before a plant exists; the faults."""
    from ..models.mooring import parse_fault                    # lazy: start-up time
    from ..models.rotor.operating import check_wind  # lazy: start-up time
    from ..models.simulate import check_run  # lazy: start-up time
    from ..models.waves import check_sea  # lazy: start-up time

    faults = tuple(parse_fault(f) for f in args.fault)
    check_run(args.duration, cfg.plant.output_step_s, faults, cfg.mooring.n_lines)
    if args.mooring == "moordyn":
        from ..models.mooring.moordyn import check_moordyn  # lazy: start-up time
        check_moordyn(cfg, segments=args.segments, dt_internal=args.moordyn_dt,
                      grounded_m=args.grounded, anchor_fault=args.anchor_fault)
    check_sea(args.hs, args.tp, args.gamma)
    if not turbulent(args):
        check_wind(cfg, [args.wind])
    check_output(args.out)
    return faults


def wind_field(cfg, args, wind, duration_s, seed):
    """The turbulent field of ``--turbulence/--ti/--wind-file``, or None (constant wind)."""
    from ..models.inflow.wind import run_wind                   # lazy: start-up time
    if not turbulent(args):
        return None
    tseed = seed if args.turbulence_seed is None else args.turbulence_seed
    log.info("[wind] " + (f"reading {args.wind_file}" if args.wind_file else
                          f"generating the turbulence field (seed {tseed})"))
    return run_wind(cfg, wind=wind, duration_s=duration_s, turbulence=args.turbulence,
                    turbulence_seed=tseed, ti=args.ti, wind_file=args.wind_file)


def _plant(cfg, args):
    from ..models.simulate import Plant                         # lazy: start-up time
    log.info("[simulate] building the compiled plant (cached after the first time)")
    if args.mooring == "moordyn":
        from ..models.simulate_moordyn import MoorDynPlant  # lazy: start-up time
        plant = MoorDynPlant(cfg, segments=args.segments, dt_internal=args.moordyn_dt,
                             grounded_m=args.grounded, anchor_fault=args.anchor_fault,
                             save_lines_every_s=1.0 if args.save_lines else 0.0)
    else:
        plant = Plant(cfg)
    log.info(f"[simulate] plant ready in {plant.compile_seconds:.1f} s "
             f"({'compiled' if plant.compiled_now else 'from the cache'}); running "
             f"{args.duration:g} s")
    return plant


def run(args) -> dict:
    cfg = with_sea_flags(load_config(args.config), args)
    faults = check(cfg, args)
    wfield = wind_field(cfg, args, args.wind, args.duration, args.seed)
    plant = _plant(cfg, args)
    res = plant.run(wind=args.wind if wfield is None else wfield, duration_s=args.duration,
                    hs=args.hs, tp=args.tp, gamma=args.gamma, seed=args.seed, faults=faults,
                    progress=not args.quiet)
    res.to_hdf5(args.out)
    out = res.summary()
    out.update({"compile_seconds": plant.compile_seconds, "file": args.out,
                "mooring": args.mooring,
                "faults": [str(f) for f in faults],
                "wind_speed_m_s": float(res.wind.mean()) if wfield is not None else args.wind,
                "seed": args.seed,
                "hs_m": args.hs, "tp_s": args.tp, "gamma": args.gamma})
    if not cfg.sea.is_default:
        out["sea"] = dataclasses.asdict(cfg.sea)
    if "moordyn" in res.extra:
        out["moordyn"] = res.extra["moordyn"]
    if not args.no_plot:
        from ..plots.simulation import plot_line_shapes, plot_simulation  # lazy: start-up time
        png = str(Path(args.out).with_suffix(".png"))
        plot_simulation(res, png)
        out["figure"] = png
        if "line_nodes" in res.extra:
            lines_png = str(Path(args.out).with_name(Path(args.out).stem + "_lines.png"))
            plot_line_shapes(res, lines_png)
            out["line_figure"] = lines_png
    return out
