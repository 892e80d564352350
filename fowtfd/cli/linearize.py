"""``fowtfd linearize``: the wave-excited linear model (A_c, B_c) at a mean wind speed."""

from __future__ import annotations

import json
import time

from ..config import load_config
from .common import add_common, check_input, check_output, log

_HELP = ("Exact linearization (CasADi) of the nonlinear FOWT at the steady operating point of a "
         "mean wind speed, with the identified radiation and wave-excitation models appended "
         "(the paper's eq. ssmodel). States: rotor speed, platform velocities and positions, "
         "radiation, excitation; inputs: blade pitch, wind speed, generator torque, the wave "
         "elevation delay_s ahead; outputs: rotor speed, surge, pitch. All deviations from the "
         "operating point. Writes OUT (HDF5) and optionally a MATLAB file.")


def model_sources(p) -> None:
    """The hydrodynamic inputs of the linear model (linearize, sweep)."""
    p.add_argument("--ident", help="ident.h5 of fowtfd identify (default: identify the database, "
                   "cached)")
    p.add_argument("--hydro", help="hydrodynamic database (default: the shipped TripleSpar one)")


def add_parser(sub) -> None:
    p = sub.add_parser("linearize", help="the wave-excited linear model (A_c, B_c) at a wind speed",
                       description=_HELP)
    p.add_argument("--wind", type=float, default=16.0, help="mean wind speed [m/s] (default 16)")
    model_sources(p)
    p.add_argument("--out", default="lin.h5", help="output HDF5 (default lin.h5)")
    p.add_argument("--mat", help="also write this MATLAB .mat file")
    p.add_argument("--closed-loop", action="store_true",
                   help="linearize with the baseline controller's states (inputs: wind, wave)")
    add_common(p)
    p.set_defaults(func=run)


def _text(args, lin, out) -> str:
    rows = [f"{m['name']:>12s} {m['frequency_hz']:10.5f} Hz  "
            f"damping {100 * m['damping_ratio']:7.3f} %" for m in out["modes"]]
    text = (f"linear model at {args.wind} m/s: {lin.n_states} states, inputs "
            f"{', '.join(lin.input_names)}; outputs {', '.join(lin.output_names)}\n"
            f"operating point: {json.dumps(out['operating_point'])}\n"
            + "\n".join(rows) + f"\nwritten {args.out}")
    for key, what in (("unstable_modes", "unstable (growing)"),
                      ("marginal_modes", "marginal (a zero eigenvalue)")):
        if out[key]:
            text += f"\n{what}: " + ", ".join(
                f"{m['name']} {m['frequency_hz']:.5f} Hz ({100 * m['damping_ratio']:.3f} %)"
                for m in out[key])
    if "drag_linearization" in out:
        d = out["drag_linearization"]
        text += (f"\nquadratic drag: equivalent linear damping ({d['terms']} terms, "
                 f"{d.get('iterations', 0)} iterations)")
    return text


def run(args) -> dict:
    from ..linearize import linearize                           # lazy: start-up time
    from ..models.hydro.database import database_for, load_database  # lazy: start-up time

    t0 = time.perf_counter()
    cfg = load_config(args.config)
    check_input(args.hydro, "--hydro")
    check_input(args.ident, "--ident")
    check_output(args.out)
    if args.mat:
        check_output(args.mat, "--mat")
    db = load_database(args.hydro) if args.hydro else database_for(cfg)
    log.info(f"[linearize] the linear model at {args.wind:g} m/s")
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
        out["_text"] = _text(args, lin, out)
    return out
