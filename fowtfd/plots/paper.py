"""Figures of the paper study (``fowtfd study paper``): Fig. 3 and Fig. 4."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .save import pyplot, save_figure

__all__ = ["paper_figures"]


def paper_figures(out: Path, runs: dict, thr: float, lin, y_lin: np.ndarray, t_fault: float,
                  cases: list[dict]) -> list[Path]:
    """Fig. 3 (the healthy plant against the wave-excited linear model) and Fig. 4 (the
    Mahalanobis distance of every load case against the threshold).

    Parameters
    ----------
    out : Path
        The output directory (``fig3_linear_vs_plant.png``, ``fig4_detection.png``).
    runs : dict
        The study's runs by name: ``(result, U, Y, observer output, fault)``.
    thr : float
        The detection threshold (dimensionless distance).
    lin : fowtfd.linearize.LinearModel
        The linear model (its outputs, operating point and wind speed).
    y_lin : ndarray
        The linear model's output variation on the healthy run (time, outputs) [SI].
    t_fault : float
        The fault onset [s].
    cases : list of dict
        The load cases with their detection times.

    Returns
    -------
    list of Path
        The two figures.
    """
    plt = pyplot()

    run = runs["healthy"][0]
    t = run.time
    labels = {"rotor_speed": ("rotor speed [rpm]", 30 / np.pi), "surge": ("surge [m]", 1.0),
              "pitch": ("pitch [deg]", 180 / np.pi)}
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for k, name in enumerate(lin.output_names):
        lab, sc = labels[name]
        axes[k].plot(t, (run.outputs[name] - lin.y_op[k]) * sc, lw=0.8, label="nonlinear plant")
        axes[k].plot(t, y_lin[:, k] * sc, lw=0.8, ls="--", label="wave-excited linear model")
        axes[k].set_ylabel(f"variation of {lab}")
        axes[k].grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(f"Fig. 3: plant vs linear model, {lin.wind_speed_m_s:g} m/s, "
                      "Hs 2.66 m, Tp 7.42 s", fontsize=9)
    files = [save_figure(fig, out / "fig3_linear_vs_plant.png", dpi=110)]

    n = len(cases)
    fig, axes = plt.subplots(n, 1, figsize=(9, 2.2 * n + 1), sharex=True, squeeze=False)
    for ax, c in zip(axes[:, 0], cases):
        o = runs[f"case_{c['case']}"][3]
        ax.semilogy(t, np.maximum(o["d"], 1e-3), lw=0.7, label="d (Mahalanobis distance)")
        ax.axhline(thr, color="r", lw=1, label=f"threshold {thr:.2f}")
        ax.axvline(t_fault, color="k", ls="--", lw=0.8)
        det = c["detection_time_s"]
        ax.set_title(f"load case {c['case']}: line {c['line']} {c['fault']}"
                     + (f" ({c['theta_m']:g} m)" if c["theta_m"] else "")
                     + (f", detected after {det:.1f} s" if det is not None else ", not detected"),
                     fontsize=9)
        ax.set_xlim(t_fault - 150, t[-1])
        ax.grid(alpha=0.3, which="both")
    axes[0, 0].legend(fontsize=7, loc="upper left")
    axes[-1, 0].set_xlabel("time [s]")
    files.append(save_figure(fig, out / "fig4_detection.png", dpi=110))
    return files
