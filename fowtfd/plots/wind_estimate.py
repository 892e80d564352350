"""The figure of the wind-estimate comparison (:func:`fowtfd.studies.wind_estimate.
compare_on_openfast`): a time trace, the error spectra, and per wind the error std, bias and
lag of each estimator."""

from __future__ import annotations

import numpy as np

from .save import pyplot, save_figure

__all__ = ["wind_estimate_figure"]

_COLOURS = {"fowtfd": "tab:blue", "rosco": "tab:orange"}


def _welch(e: np.ndarray, dt: float):
    from scipy.signal import welch  # lazy: start-up time
    e = e[np.isfinite(e)]
    return welch(e - e.mean(), fs=1.0 / dt, nperseg=min(len(e), 2048))


def wind_estimate_figure(path, summary: dict, *, trace_case: str | None = None,
                         trace_s: float = 300.0, dt: float = 0.1):
    """Write the figure of ``summary`` (with ``keep_series=True``) to ``path``: the first
    ``trace_s`` seconds of ``trace_case`` (default the first run), the Welch spectra of each
    estimator's error over all runs, and bars per wind of error std, bias and lag."""
    plt = pyplot()
    runs = summary["runs"]
    names = list(summary["estimators"])
    fig = plt.figure(figsize=(12, 7))
    gs = fig.add_gridspec(2, 3)
    ax_t = fig.add_subplot(gs[0, :2])
    run = next((r for r in runs if r["case"] == trace_case), runs[0])
    s = run["series"]
    k = s["time"] <= s["time"][0] + trace_s
    ax_t.plot(s["time"][k], s["truth"][k], "k", lw=1.2, label="true REWS (TurbSim box)")
    for n in names:
        ax_t.plot(s["time"][k], s[n][k], color=_COLOURS.get(n), lw=0.9,
                  label=summary["estimators"][n])
    ax_t.set(xlabel="time [s]", ylabel="rotor-effective wind [m/s]",
             title=f"{run['case']} ({run['wind_m_s']:g} m/s)")
    ax_t.legend(fontsize=8, loc="upper right")
    ax_s = fig.add_subplot(gs[0, 2])
    for n in names:
        ps = [(_welch(r["series"][n] - r["series"]["truth"], dt)) for r in runs]
        f = ps[0][0]
        p = np.mean([q[1] for q in ps if len(q[1]) == len(f)], axis=0)
        ax_s.loglog(f[1:], p[1:], color=_COLOURS.get(n), lw=1, label=n)
    ax_s.set(xlabel="frequency [Hz]", ylabel="error PSD [(m/s)^2/Hz]", title="error spectra")
    ax_s.legend(fontsize=8)
    winds = list(summary["per_wind"])
    x = np.arange(len(winds))
    for j, (key, lab) in enumerate((("std_m_s", "error std [m/s]"), ("bias_m_s", "bias [m/s]"),
                                    ("lag_s", "lag [s]"))):
        ax = fig.add_subplot(gs[1, j])
        for i, n in enumerate(names):
            ax.bar(x + (i - 0.5) * 0.38, [summary["per_wind"][w][n][key] for w in winds], 0.38,
                   color=_COLOURS.get(n), label=n)
        ax.set_xticks(x, [f"{w} m/s" for w in winds])
        ax.axhline(0, color="k", lw=0.5)
        ax.set(ylabel=lab)
        if j == 0:
            ax.legend(fontsize=8)
    return save_figure(fig, path)
