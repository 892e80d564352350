"""Rotor report: steady operating points of the DTU 10MW over the wind range, and its Cp surface.

Writes ``rotor_report.h5`` and ``rotor_report.png`` into an output directory and returns a JSON-able
summary.  HDF5 layout (every dataset has ``units``; file attributes hold the configuration as JSON,
the versions and the creation time)::

    /operating_points/<field>   (k,)  one dataset per OperatingPoint field, over /operating_points/wind_speed_m_s
    /controller/schedule_pitch_rad, kp_s, ki     the pitch loop's gain schedule
    /tables/tsr, pitch_rad, cp, ct                the rotor table in use
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import h5py
import numpy as np

from ..config import Config
from ..io import atomic_path, dataset, provenance
from ..models.rotor import operating_points, rotor_model
from ..plots.rotor import rotor_report_figure

__all__ = ["run_rotor_report"]

# Units and descriptions of the operating points' fields (one value per wind speed).
_UNITS = {"wind_speed_m_s": ("m/s", "hub-height wind speed of each operating point"),
          "rotor_speed_rad_s": ("rad/s", "steady rotor speed"),
          "blade_pitch_rad": ("rad", "steady collective blade pitch"),
          "generator_torque_Nm": ("N m (high-speed shaft)", "steady generator torque"),
          "aero_torque_Nm": ("N m", "steady aerodynamic rotor torque"),
          "thrust_N": ("N", "steady rotor thrust"),
          "aero_power_W": ("W", "steady aerodynamic power"),
          "electrical_power_W": ("W", "steady electrical power"),
          "region": ("1", "control region: 1 minimum speed, 2 below rated, 3 pitch-regulated"),
          "tsr": ("1", "steady tip-speed ratio")}


def run_rotor_report(config: Config, out_dir: str | Path, *, step_m_s: float = 0.25,
                     plot: bool = True, log=None) -> dict:
    log = log or (lambda msg: print(msg, file=sys.stderr))
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    c = config.controller
    winds = np.arange(c.cut_in_wind_m_s, c.cut_out_wind_m_s + 1e-9, step_m_s)
    log(f"[rotor report] {len(winds)} operating points, {winds[0]}..{winds[-1]} m/s")
    model = rotor_model(config)
    ops = operating_points(config, winds)
    h5 = out_dir / "rotor_report.h5"
    with atomic_path(h5) as tmp, h5py.File(tmp, "w") as f:
        f.attrs.update(provenance(config))
        g = f.create_group("operating_points")
        for field in dataclasses.fields(ops[0]):
            dataset(g, field.name, [getattr(o, field.name) for o in ops],
                    units=_UNITS[field.name][0], description=_UNITS[field.name][1])
        d = model.design
        g = f.create_group("controller")
        g.attrs["optimal_gain_Nm_s2"] = d.optimal_gain_Nm_s2
        g.attrs["rated_torque_Nm"] = d.rated_torque_Nm
        for key, unit, what in (
                ("schedule_pitch_rad", "rad", "blade pitch of the gain schedule's points"),
                ("kp_s", "rad/(rad/s)", "proportional pitch gain at each schedule point"),
                ("ki", "rad/rad", "integral pitch gain at each schedule point")):
            dataset(g, key, np.asarray(getattr(d, key)), units=unit, description=what)
        g = f.create_group("tables")
        t = model.aero.tables
        for key, unit, what in (("tsr", "1", "tip-speed ratios of the table grid (rows)"),
                                ("pitch_rad", "rad", "blade pitch angles of the table grid"),
                                ("cp", "1", "power coefficient over (tsr, pitch)"),
                                ("ct", "1", "thrust coefficient over (tsr, pitch)")):
            dataset(g, key, getattr(t, key), units=unit, description=what)
    png = out_dir / "rotor_report.png"
    if plot:
        rotor_report_figure(png, ops, model)
    op16 = min(ops, key=lambda o: abs(o.wind_speed_m_s - 16.0))
    log(f"[rotor report] wrote {h5}" + (f" and {png}" if plot else ""))
    return {"report": "rotor", "hdf5": str(h5), "figure": str(png) if plot else None,
            "n_points": len(ops),
            "rated_wind_m_s": next(o.wind_speed_m_s for o in ops if o.region == 3),
            "at_16_m_s": op16.to_dict(),
            "rotor_inertia_kg_m2": model.drivetrain.rotor_inertia_kg_m2,
            "drivetrain_inertia_kg_m2": model.drivetrain.total_inertia_kg_m2,
            "optimal_gain_Nm_s2": model.design.optimal_gain_Nm_s2}
