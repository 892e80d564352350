"""Figure of the rotor report (``fowtfd report rotor``)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .save import pyplot, save_figure

__all__ = ["rotor_report_figure"]


def rotor_report_figure(path: str | Path, ops, model) -> Path:
    """Rotor speed, pitch, power, thrust and generator torque against wind speed, and the Cp
    table with the operating points (PNG).

    Parameters
    ----------
    path : str or Path
        The PNG file.
    ops : sequence of fowtfd.models.rotor.OperatingPoint
        The steady operating points.
    model : fowtfd.models.rotor.RotorModel
        The rotor model (its BEM tables).

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot()

    U = np.array([o.wind_speed_m_s for o in ops])
    fig, ax = plt.subplots(2, 3, figsize=(14, 7.5), constrained_layout=True)
    series = [("rotor speed [rpm]", [o.rotor_speed_rad_s * 30 / math.pi for o in ops]),
              ("blade pitch [deg]", [math.degrees(o.blade_pitch_rad) for o in ops]),
              ("power [MW]", None), ("thrust [kN]", [o.thrust_N / 1e3 for o in ops]),
              ("generator torque [kN m, HSS]", [o.generator_torque_Nm / 1e3 for o in ops])]
    for a, (label, y) in zip(ax.flat, series):
        if y is None:
            a.plot(U, [o.aero_power_W / 1e6 for o in ops], label="aerodynamic")
            a.plot(U, [o.electrical_power_W / 1e6 for o in ops], label="electrical")
            a.legend(fontsize=8)
        else:
            a.plot(U, y)
        a.set(xlabel="wind speed [m/s]", ylabel=label)
        a.grid(True, alpha=0.3)
    ax[0, 1].plot([16.0], [11.74], "k*", label="HAWCStab2 16 m/s")
    ax[1, 0].plot([16.0], [832.0], "k*", label="HAWCStab2 16 m/s")
    ax[0, 1].legend(fontsize=8)
    ax[1, 0].legend(fontsize=8)
    t = model.aero.tables
    cs = ax[1, 2].contourf(t.tsr, np.degrees(t.pitch_rad), np.clip(t.cp.T, 0, None), levels=20)
    ax[1, 2].plot([o.tsr for o in ops], [math.degrees(o.blade_pitch_rad) for o in ops], "w.-",
                  ms=3, label="operating points")
    ax[1, 2].set(xlabel="tip-speed ratio [-]", ylabel="pitch [deg]", title="Cp (BEM table)")
    ax[1, 2].legend(fontsize=8)
    fig.colorbar(cs, ax=ax[1, 2])
    fig.suptitle("fowtfd rotor report: DTU 10MW, rigid rotor, BEM tables, baseline controller")
    return save_figure(fig, path, dpi=110, tight_layout=False)
