"""``fowtfd study hydro-convergence``: the mesh study behind the shipped hydrodynamic database
(the same as ``fowtfd hydro convergence``)."""

from __future__ import annotations

from ...config import load_config
from ..common import check_output, stderr_log
from .options import add_study_options

USED = {"out": dict(default="results/hydro_convergence",
                    help="output directory (results/hydro_convergence)")}


def add_parser(sub) -> None:
    p = sub.add_parser("hydro-convergence", help="the hydrodynamic database's mesh convergence "
                       "(Capytaine, minutes)", description="The mesh convergence study "
                       "(coarse/medium/fine panels) behind the shipped hydrodynamic database; "
                       "also fowtfd hydro convergence.")
    add_study_options(p, USED)


def run(args) -> dict:
    from ...studies.hydro_convergence import run_convergence   # lazy: start-up time

    cfg = load_config(args.config)
    check_output(args.out, directory=True)
    return run_convergence(cfg, args.out, log=stderr_log)
