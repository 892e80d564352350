"""``fowtfd rotor tables``: regenerate the Cp/Ct/Cq tables by BEM."""

from __future__ import annotations

import time

from ..config import load_config
from .common import add_common, check_output, log, stderr_log, values


def add_parser(sub) -> None:
    p = sub.add_parser("rotor", help="rotor utilities", description="Rotor utilities.")
    rsub = p.add_subparsers(dest="rotor_command", required=True, metavar="ROTOR_COMMAND")
    q = rsub.add_parser("tables", help="regenerate the Cp/Ct/Cq tables by BEM",
                        description="Run the BEM over a grid of tip-speed ratio and pitch and write "
                        "the Cp, Ct, Cq surfaces to HDF5 (default: the package's shipped table). "
                        "Takes about half a minute for the default 57 x 73 grid.")
    q.add_argument("--out", help="output HDF5 file (default: the shipped table in the package)")
    q.add_argument("--tsr", type=values, help="tip-speed ratios, e.g. 2:16:0.25 (default)")
    q.add_argument("--pitch-deg", type=values, help="pitch angles [deg], e.g. -4:32:0.5 (default)")
    add_common(q)
    q.set_defaults(func=run)


def run(args) -> dict:
    import numpy as np                                          # lazy: start-up time

    from ..models.rotor import BEMSettings, compute_tables, dtu10mw_blade, save_tables  # lazy: start-up time
    from ..models.rotor.tables import DEFAULT_PITCH_RAD, DEFAULT_TSR, default_tables_path  # lazy: start-up time

    cfg = load_config(args.config)
    tsr = np.array(args.tsr) if args.tsr else DEFAULT_TSR
    pitch = np.radians(args.pitch_deg) if args.pitch_deg else DEFAULT_PITCH_RAD
    out_path = args.out or str(default_tables_path())
    check_output(out_path)
    t0 = time.perf_counter()
    log.info(f"[rotor tables] BEM over {len(tsr)} tip-speed ratios x {len(pitch)} pitch angles")
    tables = compute_tables(dtu10mw_blade(cfg.rotor), tsr, pitch,
                            BEMSettings(air_density_kg_m3=cfg.rotor.air_density_kg_m3),
                            log=stderr_log,
                            source="DTU 10MW RWT, Bak et al. 2013 (HAWC2 ae/pc/c2_def v6.0)")
    save_tables(out_path, tables)
    k = np.unravel_index(np.argmax(tables.cp), tables.cp.shape)
    return {"tables": out_path, "n_tsr": len(tsr), "n_pitch": len(pitch),
            "seconds": time.perf_counter() - t0, "cp_max": float(tables.cp[k]),
            "tsr_at_cp_max": float(tables.tsr[k[0]]),
            "pitch_deg_at_cp_max": float(np.degrees(tables.pitch_rad[k[1]])),
            "rotor_radius_m": tables.rotor_radius_m}
