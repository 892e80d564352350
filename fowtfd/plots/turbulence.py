"""Figure of the turbulence study (``fowtfd study turbulence``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .save import pyplot, save_figure

__all__ = ["turbulence_figure"]


def turbulence_figure(path: str | Path, s: dict, results: list[dict], k0: int) -> Path:
    """The healthy runs' CUSUM statistic against its threshold, and the worst detection delay
    of every fault for the new detector and the paper's (true REWS, mean wind).

    Parameters
    ----------
    path : str or Path
        The PNG file (``turbulence_study.png``).
    s : dict
        The study's summary.
    results : list of dict
        The runs (``spec``, the CUSUM statistic ``g`` at 10 Hz).
    k0 : int
        The first sample drawn (after the settling time).

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    thr = s["cusum"]["threshold"]
    for r in results:
        if r["spec"]["kind"] == "healthy":
            axes[0].plot(np.arange(len(r["g"]))[k0:] * 0.1, r["g"][k0:], lw=0.4, color="0.5")
    axes[0].axhline(thr, color="r", lw=1, label=f"threshold {thr:.1f} (1 per "
                    f"{s['target_years']:g} y)")
    axes[0].set_xlabel("time [s]")
    axes[0].set_ylabel("CUSUM g [nats]")
    axes[0].set_title("healthy runs", fontsize=9)
    axes[0].legend(fontsize=7)
    labels, med = [], {k: [] for k in ("cusum", "paper_rews", "paper_mean")}
    for r in s["faults"]:
        labels.append(f"{r['fault']} @ {r['wind_m_s']:g}")
        for k in med:
            c = r[k]
            med[k].append(c["max_s"] if c["detected"] == r["runs"] else np.nan)
    x = np.arange(len(labels))
    for j, (k, lab) in enumerate((("cusum", "new (CUSUM)"), ("paper_rews", "paper, true REWS"),
                                  ("paper_mean", "paper, mean wind"))):
        axes[1].bar(x + (j - 1) * 0.27, med[k], 0.27, label=lab)
    axes[1].set_xticks(x, labels, rotation=75, fontsize=6)
    axes[1].set_ylabel("worst detection delay [s] (blank: missed in a run)")
    axes[1].set_yscale("log")
    axes[1].legend(fontsize=7)
    return save_figure(fig, path, dpi=110)
