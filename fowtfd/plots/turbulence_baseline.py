"""Figure of the turbulence baseline (the paper's detector in turbulence)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .save import pyplot, save_figure

__all__ = ["turbulence_baseline_figure"]


def turbulence_baseline_figure(path: str | Path, s: dict, sources) -> Path:
    """False-alarm fraction per wind source and the platform/rotor response per run (PNG).

    Parameters
    ----------
    path : str or Path
        The PNG file (``turbulence_baseline.png``).
    s : dict
        The study's summary (``runs``, ``far``).
    sources : sequence of str
        The observer's wind sources, in the order of the bars
        (:data:`fowtfd.runs.signals.WIND_SOURCES`).

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot()

    runs = s["runs"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    labels = [f"{r['wind_speed_m_s']:g}/{r['turbulence']}" for r in runs]
    x = np.arange(len(runs))
    for j, src in enumerate(sources):
        axes[0].bar(x + (j - 1.5) * 0.2, [100 * r["false_alarms"][src]["fraction"] for r in runs],
                    0.2, label={"rews": "true REWS", "anemometer": "nacelle anemometer",
                                "anemometer-ntf": "anemometer / NTF", "mean": "mean wind"}[src])
    axes[0].axhline(100 * s["far"], color="k", lw=0.8, ls="--", label="design rate")
    axes[0].set_ylabel("healthy samples above the threshold [%]")
    for j, (k, sc, lab) in enumerate((("surge", 1.0, "surge [m]"),
                                      ("pitch", 180 / math.pi, "pitch [deg]"),
                                      ("rotor_speed", 30 / math.pi, "rotor speed [rpm]"))):
        axes[1].bar(x + (j - 1) * 0.27, [r["std"][k] * sc for r in runs], 0.27, label=lab)
    axes[1].set_ylabel("standard deviation")
    axes[1].set_yscale("log")
    axes[0].set_ylim(0, 125)
    for ax in axes:
        ax.set_xticks(x, labels, rotation=60, fontsize=7)
        ax.set_xlabel("mean wind [m/s] / IEC class")
        ax.legend(fontsize=7, loc="upper center", ncol=3)
        ax.grid(alpha=0.3, axis="y")
    axes[1].set_ylim(top=100)
    axes[0].set_title("the paper's detector (calibrated in constant wind)", fontsize=9)
    axes[1].set_title("platform and rotor response", fontsize=9)
    return save_figure(fig, path, dpi=110)
