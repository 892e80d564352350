"""``fowtfd sweep``: linearize over wind speeds; tracked modes, Campbell and Bode plots."""

from __future__ import annotations

from pathlib import Path

from ..config import load_config
from ..errors import InputError
from .common import add_common, check_input, check_output, progress_kwargs, values
from .linearize import model_sources

_HELP = ("Linearize at every wind speed of --wind, track the modes from point to point "
         "(eigenvector MAC), write OUT (HDF5) and PNGs of natural frequency and damping against "
         "wind speed and of Bode magnitudes at a few wind speeds. A point that fails is reported "
         "and the others are kept.")


def add_parser(sub) -> None:
    p = sub.add_parser("sweep", help="linearize over wind speeds; tracked modes, Campbell plot",
                       description=_HELP)
    p.add_argument("--wind", type=values, default=values("4:25:0.5"), metavar="SPEC",
                   help="START:STOP:STEP (STOP included) or a,b,c (default 4:25:0.5)")
    model_sources(p)
    p.add_argument("--out", default="sweep.h5", help="output HDF5 (default sweep.h5)")
    p.add_argument("--closed-loop", action="store_true", help="with the controller's states")
    p.add_argument("--no-plot", action="store_true", help="skip the PNGs")
    add_common(p)
    p.set_defaults(func=run)


def run(args) -> dict:
    from ..identify import load_identification                 # lazy: start-up time
    from ..linearize import sweep  # lazy: start-up time
    from ..plots.sweep import plot_bode, plot_campbell  # lazy: start-up time
    from ..models.hydro.database import database_for, load_database  # lazy: start-up time

    cfg = load_config(args.config)
    check_input(args.hydro, "--hydro")
    check_input(args.ident, "--ident")
    check_output(args.out)
    db = load_database(args.hydro) if args.hydro else database_for(cfg)
    ident = None if args.ident is None else load_identification(args.ident, db)
    res = sweep(cfg, args.wind, ident=ident, db=db, closed_loop=args.closed_loop,
                **({"progress": True} | progress_kwargs(args)))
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
