"""``fowtfd platform``: mass budget, restoring stiffness and natural periods."""

from __future__ import annotations

from ..config import load_config
from .common import add_common, check_input


def add_parser(sub) -> None:
    p = sub.add_parser("platform", help="mass budget, restoring stiffness, natural periods",
                       description="The platform's mass budget (the ballast closes the vertical "
                       "balance with the mooring's pull), its hydrostatic, gravity and mooring "
                       "stiffness and the natural periods with frequency-dependent added mass.")
    p.add_argument("--hydro", help="hydrodynamic database (default: the shipped TripleSpar one)")
    add_common(p)
    p.set_defaults(func=run)


def run(args) -> dict:
    from ..models.hydro.database import load_database           # lazy: start-up time
    from ..models.platform import platform_report  # lazy: start-up time

    cfg = load_config(args.config)
    check_input(args.hydro, "--hydro")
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
