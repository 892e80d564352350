r"""Why fowtfd's tuned ``PC_GS_KP`` is 24 % above the IEA 15 MW deck's at the first scheduling
point (issue 30): ROSCO's toolbox's rotor model reproduced from the deck's Cp table, then swapped
for fowtfd's one ingredient at a time.

1. ROSCO's model (:mod:`fowtfd.control.rosco_table`: the method of NREL/ROSCO's toolbox,
   ``Controller.tune_controller``, commit ``fc11f439``; every turbine number from the DISCON.IN)
   against the deck's ``PC_GS_angles``/``PC_GS_KP``/``PC_GS_KI`` and ``WE_FOPoles``.
2. The swaps, each one step from the previous, all with ROSCO's straight-line fit and
   ``omega_pc`` 0.2, ``zeta_pc`` 1; the first scheduling point's ``K_p``, ``K_i`` and pitch:

   * ``J``: fowtfd's drivetrain inertia for the DISCON.IN's ``WE_Jtot``;
   * aerodynamics: fowtfd's exact BEM derivatives (CasADi, ``aero_loads``) at ROSCO's operating
     points (the same wind, rotor speed and pitch) for the Cp table's;
   * operating point: fowtfd's steady operating points at ROSCO's winds (its own pitch), the
     rotor row of the tuning's linearization (``control.plant.operating_models``);
   * grid: fowtfd's tuning grid (``fowtfd tune``'s default, its above-rated winds of 4-25 m/s
     at 1 m/s) for ROSCO's 30 winds: this is ``fowtfd tune``'s own schedule.

3. The table's, fowtfd's and OpenFAST's ``dQ/dbeta`` at OpenFAST's 12/16/20 m/s trims
   (docs/openfast_linearization.md, "Each part on its own").

Writes ``tests/data/rosco_tuning/iea15mw_rosco_pitch.json`` with ``--write`` (its numbers are
quoted by docs/tune.md; tests/test_tune_rosco_table.py holds the library's reproduction on the
committed DISCON.IN and table).

Run (about 1 min; a deck imported by ``fowtfd import openfast ... --out DIR``; the DISCON.IN's
``PerfFileName`` default: the committed copy of the deck's table)::

    PYTHONPATH=. python benchmarks/rosco_pitch_tuning.py DIR/fowtfd.toml [--write]
"""

from __future__ import annotations

import argparse
import json
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np

from fowtfd.config import load_config
from fowtfd.control.pitch import (
    deck_pitch_gains,
    pitch_schedule,
    rosco_pitch_gains,
    rosco_table_schedule,
)
from fowtfd.control.plant import operating_models
from fowtfd.control.rosco_table import (
    rosco_rotor,
    rosco_turbine,
    table_torque_derivatives,
)
from fowtfd.importers.deck import read_discon
from fowtfd.models.rotor.aero import aero_loads
from fowtfd.models.rotor.operating import rotor_model

ROOT = Path(__file__).resolve().parents[1]
DISCON = ROOT / "tests" / "data" / "iea15mw_v4" / "IEA-15-240-RWT-UMaineSemi" / \
    "IEA-15-240-RWT-UMaineSemi_DISCON.IN"
#: the deck's PerfFileName, committed unchanged (tests/data/openfast/rosco_we/README.md)
PERF = ROOT / "tests" / "data" / "openfast" / "rosco_we" / "Cp_Ct_Cq.IEA15MW.txt"
OUT = ROOT / "tests" / "data" / "rosco_tuning" / "iea15mw_rosco_pitch.json"
WN, ZETA = 0.2, 1.0
#: the pitches the schedules are compared at: fowtfd's steady pitch at these winds
AT_WINDS = (11.0, 12.0, 14.0, 16.0)            # the deck's _ROSCO.yaml omega_pc, zeta_pc
#: OpenFAST 4.1.2's linearizations (docs/openfast_linearization.md, "Each part on its own"):
#: wind, rotor speed [rpm] and pitch [deg] of the trim, dQ/dpitch [N m/rad] of OpenFAST, fowtfd
OPENFAST_DQDB = [(12.0, 7.559, 6.048, -1.073e8, -1.126e8), (16.0, 7.495, 12.841, -2.214e8,
                                                            -2.213e8),
                 (20.0, 7.542, 17.560, -3.212e8, -3.097e8)]


def schedule(v, A, B):
    """ROSCO's fitted gains at every ``v``: ``(K_p, K_i, A_fit, B_fit)`` arrays."""
    a = np.polyval(np.polyfit(v, A, 1), v)
    b = np.polyval(np.polyfit(v, B, 1), v)
    kp, ki = rosco_pitch_gains(a, b, ZETA, WN)
    return kp, ki, a, b


def step(name, v, pitch, dq_o, dq_b, J, what, at_pitch):
    """One row of the attribution: the first point's numbers and the schedule's gains at the
    pitches ``at_pitch`` (interpolated in pitch, saturated at the ends as ROSCO's controller
    does: the scheduling variable is the pitch)."""
    v, pitch = np.asarray(v, float), np.asarray(pitch, float)
    kp, ki, a, b = schedule(v, np.asarray(dq_o) / J, np.asarray(dq_b) / J)
    return {"step": name, "what": what, "first_wind_m_s": float(v[0]),
            "first_pitch_deg": float(np.degrees(pitch[0])), "J_kg_m2": float(J),
            "dQdOmega_raw_Nm_s": float(dq_o[0]), "dQdbeta_raw_Nm": float(dq_b[0]),
            "A_fit_per_s": float(a[0]), "B_fit_per_s2": float(b[0]),
            "PC_GS_KP_s": float(kp[0]), "PC_GS_KI": float(ki[0]),
            "KP_at_pitch_s": np.interp(at_pitch, pitch, kp).tolist(),
            "KI_at_pitch": np.interp(at_pitch, pitch, ki).tolist()}


def attribution(config_path: str, discon, perf: Path) -> dict:
    cfg = load_config(config_path)
    rm = rotor_model(cfg)
    Jf = rm.drivetrain.total_inertia_kg_m2
    t = rosco_turbine(discon, perf)
    r = rosco_rotor(t)
    v = r.wind_m_s
    U, om, th = ca.MX.sym("U"), ca.MX.sym("om"), ca.MX.sym("th")
    q = aero_loads(rm.aero, U, om, th)["torque"]
    f = ca.Function("dq", [U, om, th], [ca.jacobian(q, om), ca.jacobian(q, th)])
    bem = np.array([[float(x) for x in f(u, t.rated_speed_rad_s, b)]
                    for u, b in zip(v, r.pitch_rad)])
    ms = [m for m in operating_models(cfg, v) if m.region == 3]
    if len(ms) != len(v):
        raise SystemExit("fowtfd's rotor is below rated at a ROSCO scheduling wind")
    own = np.array([[m.A_rotor * Jf, m.B_pitch * Jf] for m in ms])
    own_rotor_only = np.array([[float(x) for x in f(m.wind_m_s, m.omega_rad_s, m.pitch_rad)]
                               for m in ms])
    pitch_own = np.array([m.pitch_rad for m in ms])
    grid = np.arange(4.0, 25.0 + 1e-9, 1.0)            # fowtfd tune's default grid
    gm = [m for m in operating_models(cfg, grid) if m.region == 3]
    d0 = rm.design
    ps = pitch_schedule(gm, natural_frequency_rad_s=WN, damping_ratio=ZETA,
                        gearbox_ratio=d0.gearbox_ratio, constant_power=d0.constant_power,
                        rated_mech_power_W=d0.rated_mech_power_W)
    vg = np.array([m.wind_m_s for m in gm])
    ang, kp_d, ki_d = deck_pitch_gains(discon)
    at = np.array([m.pitch_rad for m in gm if m.wind_m_s in AT_WINDS])
    steps = [
        step("rosco", v, r.pitch_rad, r.dq_domega_Nm_s, r.dq_dbeta_Nm, t.inertia_kg_m2,
             "ROSCO's model: the DISCON.IN's WE_Jtot, its Cp table, its operating points", at),
        step("inertia", v, r.pitch_rad, r.dq_domega_Nm_s, r.dq_dbeta_Nm, Jf,
             "+ fowtfd's drivetrain inertia", at),
        step("aerodynamics", v, r.pitch_rad, bem[:, 0], bem[:, 1], Jf,
             "+ fowtfd's BEM derivatives at ROSCO's operating points", at),
        step("operating_point", v, pitch_own, own[:, 0], own[:, 1], Jf,
             "+ fowtfd's steady operating points at ROSCO's winds", at),
        step("grid", vg, np.array([m.pitch_rad for m in gm]),
             np.array([m.A_rotor * Jf for m in gm]), np.array([m.B_pitch * Jf for m in gm]),
             Jf, "+ fowtfd tune's wind grid: fowtfd's own schedule", at),
    ]
    # the other order of the last two: ROSCO's own operating points on fowtfd's grid
    rg = np.array([[float(x) for x in f(u, t.rated_speed_rad_s, b)] for u, b in zip(
        vg, np.interp(vg, v, r.pitch_rad))])
    for k in range(1, len(steps)):
        steps[k]["KP_ratio_to_previous"] = steps[k]["PC_GS_KP_s"] / steps[k - 1]["PC_GS_KP_s"]
        steps[k]["KI_ratio_to_previous"] = steps[k]["PC_GS_KI"] / steps[k - 1]["PC_GS_KI"]
        steps[k]["KP_at_pitch_ratio_to_previous"] = (np.array(steps[k]["KP_at_pitch_s"]) / np.array(
            steps[k - 1]["KP_at_pitch_s"])).tolist()
    b0 = ps.pitch_rad[0]
    table = {
        "at_winds_m_s": list(AT_WINDS), "at_pitch_deg": np.degrees(at).tolist(),
        "deck_KP_at_pitch_s": np.interp(at, ang, kp_d).tolist(),
        "deck_KI_at_pitch": np.interp(at, ang, ki_d).tolist(),
        "steps": steps,
        "fowtfd_tune_first_point": {"wind_m_s": float(ps.wind_m_s[0]),
                                    "pitch_deg": float(np.degrees(b0)),
                                    "PC_GS_KP_s": float(ps.rosco_kp[0]),
                                    "PC_GS_KI": float(ps.rosco_ki[0])},
        "deck_at_that_pitch": {"PC_GS_KP_s": float(np.interp(b0, ang, kp_d)),
                               "PC_GS_KI": float(np.interp(b0, ang, ki_d)),
                               "note": "ROSCO saturates the schedule below its first angle "
                                       f"({np.degrees(ang[0]):.3f} deg)"},
        "other_order": {"grid_before_operating_point": step(
            "grid_on_rosco_points", vg, np.interp(vg, v, r.pitch_rad), rg[:, 0], rg[:, 1], Jf,
            "fowtfd's J and BEM at ROSCO's pitch schedule on fowtfd's grid", at)},
        "coupled_row_vs_rotor_only_max_rel": float(np.max(np.abs(own / own_rotor_only - 1))),
        "rosco_aero_torque_above_rated_Nm": float(0.5 * t.air_density_kg_m3 * np.pi
                                                  * t.radius_m**3 * v[0]**2 * r.cp[0]
                                                  / r.tsr[0]),
        "fowtfd_rated_aero_torque_Nm": float(d0.rated_torque_Nm),
        "J_fowtfd_over_rosco": Jf / t.inertia_kg_m2,
    }
    of = []
    for u, rpm, deg, dq_of, dq_fo in OPENFAST_DQDB:
        _, dq_t = table_torque_derivatives(t, u, rpm * np.pi / 30, np.radians(deg))
        of.append({"wind_m_s": u, "openfast": dq_of, "fowtfd": dq_fo, "cp_table": float(dq_t[0]),
                   "table_over_openfast": float(dq_t[0]) / dq_of,
                   "fowtfd_over_openfast": dq_fo / dq_of})
    table["dQdbeta_at_openfast_trims"] = of
    return table


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config", help="an imported IEA 15 MW deck's fowtfd.toml")
    ap.add_argument("--discon", default=str(DISCON))
    ap.add_argument("--perf", default=str(PERF), help="the DISCON.IN's Cp table")
    ap.add_argument("--write", action="store_true", help=f"write {OUT.relative_to(ROOT)}")
    a = ap.parse_args()
    discon = read_discon(Path(a.discon))
    t = rosco_turbine(discon, a.perf)
    r = rosco_rotor(t)
    ang, kp, ki = deck_pitch_gains(discon)
    fo = np.asarray(discon["WE_FOPoles"], float)[-len(r.A):]
    ps = rosco_table_schedule(r, natural_frequency_rad_s=WN, damping_ratio=ZETA)
    big = np.abs(kp) > 0.1                   # KP crosses zero near 22 m/s
    out = {"against_deck": {
        "pitch_max_abs_rad": float(np.max(np.abs(ps.pitch_rad - ang))),
        "kp_max_rel_where_abs_gt_0.1": float(np.max(np.abs(ps.rosco_kp[big] / kp[big] - 1))),
        "kp_max_abs_s": float(np.max(np.abs(ps.rosco_kp - kp))),
        "ki_max_rel": float(np.max(np.abs(ps.rosco_ki / ki - 1))),
        "A_max_rel_vs_WE_FOPoles": float(np.max(np.abs(r.A / fo - 1)))},
        "attribution": attribution(a.config, discon, Path(a.perf)),
        "discon": str(Path(a.discon).relative_to(ROOT)), "perf": str(Path(a.perf).relative_to(
            ROOT)), "script": "benchmarks/rosco_pitch_tuning.py",
        "fowtfd_commit": subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True,
                                        text=True, cwd=ROOT, check=False).stdout.strip()}
    print(json.dumps(out, indent=1))
    if a.write:
        OUT.parent.mkdir(parents=True, exist_ok=True)
        OUT.write_text(json.dumps(out, indent=1) + "\n")
        print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
