"""``fowtfd mooring``: line tensions, 6-DOF force and stiffness of the mooring at one pose."""

from __future__ import annotations

import numpy as np

from ..config import load_config
from .common import add_common, pose


def add_parser(sub) -> None:
    p = sub.add_parser("mooring", help="mooring line tensions, 6-DOF force and stiffness at a pose",
                       description="Quasi-static catenary mooring at one platform pose: per-line "
                       "fairlead tension, H, V and length on the seabed; the 6-DOF load on the "
                       "platform about its reference point and its exact 6x6 stiffness -dF/dpose.")
    p.add_argument("--pose", type=pose, default=[0.0] * 6, metavar="S,SW,H,R,P,Y",
                   help="surge,sway,heave [m],roll,pitch,yaw [rad]; default the neutral pose")
    p.add_argument("--fault", action="append", default=[], metavar="SPEC",
                   help="LINE:fairlead (line parted at the fairlead) or LINE:anchor:THETA (anchor "
                   "slid THETA m towards the platform); repeatable; lines are numbered from 1")
    add_common(p)
    p.set_defaults(func=run)


def run(args) -> dict:
    from ..models.mooring import MooringSystem, parse_fault     # lazy: start-up time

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
