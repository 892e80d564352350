"""``fowtfd hydro compute|info|convergence``: the hydrodynamic database."""

from __future__ import annotations

from pathlib import Path

from ..config import load_config
from ..errors import InputError
from .common import add_common, check_output, stderr_log


def add_parser(sub) -> None:
    p = sub.add_parser("hydro",
                       help="hydrodynamic database: compute (Capytaine), info, convergence",
                       description="The TripleSpar's hydrodynamic database (radiation, excitation, "
                       "hydrostatics). 'compute' runs Capytaine (pip install 'fowtfd[hydro]'); "
                       "'info' summarises a database file; 'convergence' reruns the mesh study "
                       "behind the shipped database (also: fowtfd study hydro-convergence).")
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
    add_common(q)
    q.set_defaults(func=run)
    q = hsub.add_parser("info", help="summarise a database (default: the shipped one)")
    q.add_argument("file", nargs="?", help="database HDF5 file")
    add_common(q)
    q.set_defaults(func=run)
    q = hsub.add_parser("convergence", help="mesh convergence study (coarse/medium/fine)")
    q.add_argument("--out", required=True, help="output directory")
    add_common(q)
    q.set_defaults(func=run)


def _info(args) -> dict:
    from ..models.hydro import HydroDatabase                     # lazy: start-up time
    from ..models.hydro.database import default_database_path  # lazy: start-up time

    path = args.file or str(default_database_path())
    out = HydroDatabase.from_hdf5(path).summary()
    out["file"] = path
    return out


def _compute(args) -> dict:
    from ..models.hydro.bem import (compute_database, default_omegas,  # lazy: start-up time
                                    hull_geometry, panel_size_for)

    cfg = load_config(args.config)
    try:
        depth = float(args.depth) if args.depth is not None else None
    except ValueError:
        raise InputError("--depth", args.depth, "a depth in m, or inf") from None
    check_output(args.out)
    size = panel_size_for(hull_geometry(cfg), args.panels) if args.panels else args.panel_size
    db = compute_database(cfg, panel_size_m=size,
                          omegas=default_omegas(args.omega_max, args.omega_step, args.omega_min),
                          water_depth=depth, log=stderr_log,
                          checkpoint=Path(args.out).with_suffix(".raw.npz"))
    db.to_hdf5(args.out)
    out = db.summary()
    out["file"] = args.out
    return out


def _convergence(args) -> dict:
    from ..studies.hydro_convergence import run_convergence     # lazy: start-up time

    cfg = load_config(args.config)
    check_output(args.out, directory=True)
    return run_convergence(cfg, args.out, log=stderr_log)


_RUN = {"compute": _compute, "info": _info, "convergence": _convergence}


def run(args) -> dict:
    return _RUN[args.hydro_command](args)
