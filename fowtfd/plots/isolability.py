"""Figure of the isolability table (``fowtfd isolability``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..fd.isolability import HYPOTHESES, hypothesis_name
from .save import pyplot, save_figure

__all__ = ["plot_isolability"]


def plot_isolability(table: dict, path: str | Path) -> Path:
    """Heat map of ``rel`` (colour) and ``d`` (numbers) of every fault against every
    competitor; crosses where a pair is not distinguishable.

    Parameters
    ----------
    table : dict
        :func:`fowtfd.fd.isolability.isolability_table`'s result.
    path : str or Path
        The PNG file.

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot()
    rows = table["faults"]
    labels = [f"{r['line']}:{'break' if r['kind'] == 'fairlead' else 'drag %g' % r['theta_m']}"
              for r in rows]
    cols = [hypothesis_name(*h) for h in HYPOTHESES]
    R = np.full((len(rows), len(cols)), np.nan)
    D = np.full_like(R, np.nan)
    bad = np.zeros_like(R, bool)
    for i, r in enumerate(rows):
        for c in r["competitors"]:
            j = cols.index(c["fault"])
            R[i, j], D[i, j], bad[i, j] = c["rel"], c["d"], not c["distinguishable"]
    fig, ax = plt.subplots(figsize=(7.5, 0.38 * len(rows) + 2))
    im = ax.imshow(np.minimum(R, 1.0), cmap="viridis", vmin=0, vmax=1, aspect="auto")
    for i in range(len(rows)):
        for j in range(len(cols)):
            if np.isfinite(D[i, j]):
                ax.text(j, i, f"{D[i, j]:.0f}" + (" x" if bad[i, j] else ""), ha="center",
                        va="center", fontsize=6.5, color="w" if R[i, j] < 0.5 else "k")
    ax.set_xticks(range(len(cols)), cols, fontsize=8)
    ax.set_yticks(range(len(rows)), labels, fontsize=7)
    ax.set_xlabel("competing hypothesis (its size fitted)")
    ax.set_ylabel("true fault")
    fig.colorbar(im, ax=ax, label="rel: unexplained part of the signature")
    ax.set_title(f"isolability at {table['wind_speed_m_s']:g} m/s, sensors {table['sensors']}, "
                 f"{table['window_s']:g} s; numbers: d, x: not distinguishable", fontsize=8)
    return save_figure(fig, path, dpi=110)
