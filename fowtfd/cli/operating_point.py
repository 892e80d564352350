"""``fowtfd operating-point``: the steady rotor and controller state at mean wind speeds."""

from __future__ import annotations

from ..config import load_config
from .common import add_common, parse_values


def add_parser(sub) -> None:
    p = sub.add_parser("operating-point",
                       help="steady rotor + controller state at mean wind speeds",
                       description="Steady operating point of the rigid rotor with its baseline "
                       "controller: rotor speed, pitch, generator torque (high-speed shaft), "
                       "aerodynamic torque, power and thrust. --wind U prints one object; a range "
                       "or list prints {\"operating_points\": [...]}.")
    p.add_argument("--wind", required=True, metavar="U|START:STOP:STEP|a,b",
                   help="mean wind speed(s) at the hub [m/s], within cut-in..cut-out (4..25)")
    add_common(p)
    p.set_defaults(func=run)


def run(args) -> dict:
    from ..models.rotor import operating_points                 # lazy: start-up time

    winds = parse_values(args.wind, "--wind")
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
