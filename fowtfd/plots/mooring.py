"""Figure of the mooring report (``fowtfd report mooring``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .save import pyplot, save_figure

__all__ = ["mooring_report_figure"]


def mooring_report_figure(path: str | Path, surge: np.ndarray, sweeps: dict) -> Path:
    """Restoring force, surge stiffness, healthy line tensions and lengths on the seabed
    against the surge offset (PNG).

    Parameters
    ----------
    path : str or Path
        The PNG file.
    surge : ndarray
        The surge offsets [m].
    sweeps : dict
        Per scenario (``"healthy"`` and the faults) the swept quantities [SI].

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot()

    fig, axes = plt.subplots(2, 2, figsize=(11, 8), constrained_layout=True)
    for name, s in sweeps.items():
        ls = "--" if "anchor" in name else "-"
        axes[0, 0].plot(surge, s["force_6dof"][:, 0] / 1e3, ls, label=name)
        axes[0, 1].plot(surge, s["surge_stiffness_N_m"] / 1e3, ls, label=name)
    axes[0, 0].set(xlabel="surge offset [m]", ylabel="mooring surge force Fx [kN]",
                   title="Restoring force")
    axes[0, 1].set(xlabel="surge offset [m]", ylabel="K_11 [kN/m]", title="Surge stiffness (AD)")
    h = sweeps["healthy"]
    for i in range(h["fairlead_tension_N"].shape[1]):
        axes[1, 0].plot(surge, h["fairlead_tension_N"][:, i] / 1e6, label=f"line {i + 1}")
        axes[1, 1].plot(surge, h["length_on_seabed_m"][:, i], label=f"line {i + 1}")
    axes[1, 0].set(xlabel="surge offset [m]", ylabel="fairlead tension [MN]",
                   title="Healthy line tensions")
    axes[1, 1].set(xlabel="surge offset [m]", ylabel="length on seabed [m]",
                   title="Healthy line length on the seabed")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("fowtfd mooring report: TripleSpar, 3 catenary lines (paper Table 1)")
    return save_figure(fig, path, dpi=110, tight_layout=False)
