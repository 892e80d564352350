"""Figures of a simulation (``fowtfd simulate``): the time series and the MoorDyn line shapes."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .save import pyplot, save_figure

__all__ = ["plot_simulation", "plot_line_shapes"]


def plot_simulation(res, path: str | Path) -> Path:
    """Rotor speed, surge, pitch, fairlead tensions and wave elevation against time (PNG).

    Parameters
    ----------
    res : fowtfd.models.simulate.SimulationResult
        The run.
    path : str or Path
        The PNG file.

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot()
    t, o = res.time, res.outputs
    tens = [k for k in o if k.startswith("fairlead_tension")]
    panels = [("wind [m/s]", [res.wind] + ([res.wind_hub] if res.wind_hub is not None else []),
               ["REWS", "hub point"] if res.wind_hub is not None else None),
              ("rotor speed [rpm]", [o["rotor_speed"] * 30 / np.pi], None),
              ("blade pitch [deg]", [np.degrees(o["blade_pitch"])], None),
              ("surge [m]", [o["surge"]], None), ("pitch [deg]", [np.degrees(o["pitch"])], None),
              ("fairlead tension [kN]", [o[k] / 1e3 for k in tens], [k[-1] for k in tens]),
              ("wave elevation [m]", [res.wave_elevation], None)]
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 12), sharex=True)
    for ax, (label, series, legend) in zip(axes, panels):
        for k, v in enumerate(series):
            lab = None if legend is None else (legend[k] if len(legend[k]) > 1
                                                else f"line {legend[k]}")
            ax.plot(t, v, lw=0.7, label=lab)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        for f in res.faults:
            ax.axvline(f.time_s, color="r", ls="--", lw=0.8)
        if legend:
            ax.legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("time [s]")
    wi = res.wind_info
    axes[0].set_title(f"fowtfd plant: {np.mean(res.wind):.1f} m/s"
                      + (f" ({wi.get('turbulence', wi.get('source'))}, seed {wi.get('seed', '-')})"
                         if wi else "")
                      + (f", Hs {res.waves.hs_m} m, Tp {res.waves.tp_s} s, seed {res.waves.seed}"
                         if res.waves is not None else "")
                      + (", faults: " + ", ".join(str(f) for f in res.faults) if res.faults else ""),
                      fontsize=9)
    return save_figure(fig, path, dpi=110)


def plot_line_shapes(res, path: str | Path) -> Path:
    """Line shapes (horizontal distance from the anchor against height) at the first saved time,
    just before the first fault and at the end (PNG).

    Parameters
    ----------
    res : fowtfd.models.simulate.SimulationResult
        A MoorDyn run with saved line nodes (``res.extra["line_time"]``, ``["line_nodes"]``).
    path : str or Path
        The PNG file.

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot()
    t, nodes = res.extra["line_time"], res.extra["line_nodes"]
    picks = [0]
    if res.faults:
        before = np.flatnonzero(t < min(f.time_s for f in res.faults))
        if len(before):
            picks.append(int(before[-1]))
    picks.append(len(t) - 1)
    fig, axes = plt.subplots(1, nodes.shape[1], figsize=(4 * nodes.shape[1], 3.5), squeeze=False)
    for li, ax in enumerate(axes[0]):
        for k in dict.fromkeys(picks):
            p = nodes[k, li]
            dist = np.hypot(p[:, 0] - p[0, 0], p[:, 1] - p[0, 1])
            ax.plot(dist, p[:, 2], lw=1, label=f"t = {t[k]:.0f} s")
        ax.set_title(f"line {li + 1}", fontsize=9)
        ax.set_xlabel("distance from the anchor [m]")
        ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("z [m]")
    axes[0, 0].legend(fontsize=7)
    return save_figure(fig, path, dpi=100)
