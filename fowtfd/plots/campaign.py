"""Figures of a campaign report (``fowtfd campaign report``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .save import pyplot, save_figure

__all__ = ["campaign_figures"]


def _save(fig, path: Path) -> str:
    return str(save_figure(fig, path, dpi=110))


def campaign_figures(s: dict, delay_groups: list, out: Path) -> list[str]:
    """The campaign report's figures: ``far_vs_delay.png`` (false alarms per hour against the
    median detection delay), ``delay_by_fault.png`` (the delay distributions per detector and
    fault) and ``map_wind_sea.png`` (false alarms and detection rate over wind and Hs).

    Parameters
    ----------
    s : dict
        The campaign's summary (``detectors``, ``tradeoff``, ``map``).
    delay_groups : list of ((str, str), ndarray)
        Per (detector, fault case) the detection times of the fault runs [s] (NaN: missed).
    out : Path
        The report directory.

    Returns
    -------
    list of str
        The written figures.
    """
    plt = pyplot()

    files = []
    dets = sorted({r["detector"] for r in s["detectors"]})
    colours = {d: f"C{i}" for i, d in enumerate(dets)}
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    pts = [r for r in s["tradeoff"] if r["delay_median_s"] is not None]
    cases = sorted({r["case"] for r in pts})
    marks = {c: "osv^DPX*<>"[i % 10] for i, c in enumerate(cases)}
    for r in pts:
        ax.scatter(r["false_alarms_per_hour"] or 0.0, r["delay_median_s"], alpha=0.7,
                   color=colours[r["detector"]], marker=marks[r["case"]])
    for d in dets:
        ax.scatter([], [], color=colours[d], marker="o", label=f"detector {d}")
    for c in cases:
        ax.scatter([], [], color="0.4", marker=marks[c], label=c)
    ax.set_xscale("symlog", linthresh=0.1)
    ax.set_xlim(left=-0.05)
    ax.set_xlabel("false alarms per hour (pooled, before the fault)")
    ax.set_ylabel("median detection delay [s]")
    ax.set_title("false alarms against detection delay: one point per fault and operating "
                 "condition\n(observer wind, turbulence, mean wind, Hs)", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    files.append(_save(fig, out / "far_vs_delay.png"))

    groups = delay_groups
    fig, ax = plt.subplots(figsize=(max(6, 1.2 * len(groups) + 2), 4.5))
    if groups:
        data = [v[np.isfinite(v)] for _, v in groups]
        ax.boxplot([d if len(d) else [np.nan] for d in data], showfliers=True)
        ax.set_xticks(range(1, len(groups) + 1),
                      [f"{d}\n{c}\n{len(v)}/{len(raw)} detected"
                       for ((d, c), raw), v in zip(groups, data)], fontsize=7)
    ax.set_ylabel("detection delay [s]")
    ax.set_title("detection delay per fault (detected runs)", fontsize=9)
    ax.grid(alpha=0.3, axis="y")
    files.append(_save(fig, out / "delay_by_fault.png"))

    rows = s["map"]
    fig, axes = plt.subplots(max(len(dets), 1), 2, figsize=(10, 3.8 * max(len(dets), 1)),
                             squeeze=False)
    for i, d in enumerate(dets):
        rr = [r for r in rows if r["detector"] == d]
        for j, (key, label, cmap) in enumerate(
                (("false_alarms_per_hour", "false alarms per hour", "viridis"),
                 ("detection_rate", "detection rate", "RdYlGn"))):
            ax = axes[i, j]
            vals = np.array([np.nan if r[key] is None else r[key] for r in rr], float)
            sc = ax.scatter([r["wind_m_s"] for r in rr], [r["hs_m"] for r in rr], c=vals,
                            cmap=cmap, marker="s", s=400, edgecolors="k",
                            **({"vmin": 0, "vmax": 1} if j else {}))
            fig.colorbar(sc, ax=ax, label=label)
            ax.set_xlabel("mean wind [m/s]")
            ax.set_ylabel("Hs [m]")
            ax.set_title(f"{d}: {label}", fontsize=9)
            ax.margins(0.2)
            ax.grid(alpha=0.3)
    files.append(_save(fig, out / "map_wind_sea.png"))
    return files
