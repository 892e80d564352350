"""Figures of the isolation study (``fowtfd study isolation``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .save import pyplot, save_figure

__all__ = ["isolation_figures"]


def isolation_figures(out: Path, rows: list[dict], sensors, labels) -> list[Path]:
    """The confusion matrix per sensor set (``confusion.png``) and the anchor-drag size
    estimates against the truth (``size_errors.png``).

    Parameters
    ----------
    out : Path
        The output directory.
    rows : list of dict
        The study's cases.
    sensors : sequence of str
        The sensor sets.
    labels : sequence of str
        The fault labels (``"1:fairlead"``, ...), the rows of the confusion matrix.

    Returns
    -------
    list of Path
        The two figures.
    """
    plt = pyplot()
    labels = tuple(labels)

    cols = labels + ("partial", "undetermined")
    fig, axes = plt.subplots(1, len(sensors), figsize=(6.5 * len(sensors), 4.8), squeeze=False)
    for ax, s in zip(axes[0], sensors):
        M = np.zeros((len(labels), len(cols)))
        for r in rows:
            if r["sensors"] != s or r["status"] == "not detected":
                continue
            a = r["answer"] if r["status"] == "isolated" else r["status"]
            M[labels.index(r["truth"]), cols.index(a if a in cols else "undetermined")] += 1
        ax.imshow(M, cmap="Blues")
        for i in range(M.shape[0]):
            for j in range(M.shape[1]):
                if M[i, j]:
                    ax.text(j, i, f"{M[i, j]:.0f}", ha="center", va="center", fontsize=8)
        ax.set_xticks(range(len(cols)), cols, rotation=40, fontsize=8)
        ax.set_yticks(range(len(labels)), labels, fontsize=8)
        ax.set_xlabel("answer")
        ax.set_ylabel("true fault")
        ax.set_title(f"sensors {s}: alarmed cases", fontsize=9)
    files = [save_figure(fig, out / "confusion.png", dpi=110)]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    colours = dict(zip(sensors, ("C0", "C1", "C2", "C3")))
    for i, s in enumerate(sensors):
        rr = [r for r in rows if r["sensors"] == s and r["correct"] and r["kind"] == "anchor"
              and r["theta_hat_m"] is not None]
        off = lambda r: r["theta_m"] + (r["wind_m_s"] - 16) * 1.5 + 4 * (i - 1)
        b = [r for r in rr if r["theta_std_m"] is not None]
        lb = [r for r in rr if r["theta_std_m"] is None]
        if b:
            ax.errorbar([off(r) for r in b], [r["theta_hat_m"] for r in b],
                        yerr=[[r["theta_hat_m"] - r["theta_lower_m"] for r in b],
                              [r["theta_upper_m"] - r["theta_hat_m"] for r in b]],
                        fmt="o", ms=3.5, lw=0.7, capsize=2, color=colours[s],
                        label=f"{s}: size (95 % interval)")
        if lb:
            ax.plot([off(r) for r in lb], [r["theta_lower_m"] for r in lb], "^", ms=4,
                    color=colours[s], mfc="none", label=f"{s}: 'at least' (line slack)")
    ax.plot([0, 300], [0, 300], "k--", lw=0.7)
    ax.set_xlabel("true anchor drag [m] (offset by wind)")
    ax.set_ylabel("estimate [m]")
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    files.append(save_figure(fig, out / "size_errors.png", dpi=110))
    return files
