"""Figures of a linearization sweep (``fowtfd sweep``): Campbell diagram and Bode magnitudes."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..linearize.sweep import _frequency_response
from .save import pyplot, save_figure

__all__ = ["plot_campbell", "plot_bode"]

_BODE_PAIRS = (("blade_pitch", "rotor_speed"), ("blade_pitch", "pitch"), ("wind_speed", "surge"),
               ("wave_elevation_preview", "surge"), ("wave_elevation_preview", "pitch"),
               ("generator_torque", "rotor_speed"))


def plot_campbell(res, path: str | Path) -> Path:
    """Natural frequency and damping ratio of each tracked mode against wind speed (PNG).

    Parameters
    ----------
    res : fowtfd.linearize.sweep.SweepResult
        The sweep.
    path : str or Path
        The PNG file.

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot()
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 8), sharex=True)
    for k, name in enumerate(res.mode_names):
        a.semilogy(res.wind_speeds, res.frequency_hz[:, k], ".-", ms=3, label=name)
        b.plot(res.wind_speeds, 100 * res.damping_ratio[:, k], ".-", ms=3, label=name)
    a.set_ylabel("natural frequency [Hz]")
    b.set_ylabel("damping ratio [%]")
    b.set_xlabel("mean wind speed [m/s]")
    b.axhline(0, color="k", lw=0.6)
    a.legend(fontsize=7, ncol=3)
    for ax in (a, b):
        ax.grid(alpha=0.3, which="both")
    a.set_title("fowtfd linearization sweep: modes of the wave-excited linear model", fontsize=9)
    return save_figure(fig, path, dpi=110)


def plot_bode(res, path: str | Path, winds=(8.0, 12.0, 16.0, 24.0),
              pairs=_BODE_PAIRS) -> Path:
    """Bode magnitude of the main input-output pairs at a few of the sweep's wind speeds (PNG).

    Parameters
    ----------
    res : fowtfd.linearize.sweep.SweepResult
        The sweep.
    path : str or Path
        The PNG file.
    winds : sequence of float
        Wind speeds [m/s]; the sweep's nearest points are drawn.
    pairs : sequence of (str, str)
        (input, output) names; the pairs the models do not have are left out.

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot()
    w = np.logspace(-3, np.log10(3.0), 400)
    pairs = [p for p in pairs if res.models and p[0] in res.models[0].input_names
             and p[1] in res.models[0].output_names]
    fig, axes = plt.subplots((len(pairs) + 1) // 2, 2, figsize=(10, 3 * ((len(pairs) + 1) // 2)),
                             squeeze=False)
    near = sorted({int(np.argmin(np.abs(res.wind_speeds - u))) for u in winds})
    resp = {k: _frequency_response(res.models[k], w) for k in near}
    for ax, (inp, out) in zip(axes.flat, pairs):
        for k in near:
            m = res.models[k]
            i, o = m.input_names.index(inp), m.output_names.index(out)
            ax.loglog(w / (2 * np.pi), np.abs(resp[k][:, o, i]), lw=0.9,
                      label=f"{m.wind_speed_m_s:g} m/s")
        ax.set_title(f"{inp} -> {out}", fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.set_xlabel("frequency [Hz]", fontsize=8)
        ax.legend(fontsize=7)
    return save_figure(fig, path, dpi=100)
