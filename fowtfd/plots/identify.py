"""Figure of a radiation/excitation identification (``fowtfd identify``): the fits against BEM."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..identify.excitation import impulse_response
from ..identify.radiation import retardation_frf
from .save import pyplot, save_figure

__all__ = ["plot_identification"]


def plot_identification(ident, db, path: str | Path) -> Path:
    """Retardation fits per DOF pair (magnitude and phase), the excitation fits and the
    excitation impulse responses before and after the delay (PNG).

    Parameters
    ----------
    ident : fowtfd.identify.Identification
        The identification.
    db : fowtfd.models.hydro.database.HydroDatabase
        The BEM database it was fitted to.
    path : str or Path
        The PNG file.

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot()
    K = retardation_frf(db)
    H = ident.radiation.frequency_response(db.omega)
    pairs = list(ident.radiation.fits)
    cols = (len(pairs) + 1) // 2                  # pair panels; the last column: excitation
    fig, ax = plt.subplots(4, cols + 1, figsize=(20, 11), constrained_layout=True)
    for n, (i, j) in enumerate(pairs):
        a = ax[(n // cols) * 2, n % cols]
        b = ax[(n // cols) * 2 + 1, n % cols]
        f = ident.radiation.fits[(i, j)]
        a.semilogy(db.omega, np.abs(K[:, i, j]), "k.", ms=3, label="BEM")
        a.semilogy(db.omega, np.abs(H[:, i, j]), "r-", label=f"order {f.order}")
        a.set_title(f"K{i + 1}{j + 1}  R2={f.r2:.4f}", fontsize=9)
        b.plot(db.omega, np.degrees(np.angle(K[:, i, j])), "k.", ms=3)
        b.plot(db.omega, np.degrees(np.angle(H[:, i, j])), "r-")
        b.set_xlabel("omega [rad/s]", fontsize=8)
        a.legend(fontsize=7)
    last = ax[:, -1]
    He = ident.excitation.frequency_response(db.omega)
    for d, c in zip((0, 2, 4), ("C0", "C1", "C2")):
        last[0].semilogy(db.omega, np.abs(db.excitation[:, d]), ".", color=c, ms=3)
        last[0].semilogy(db.omega, np.abs(He[:, d]), "-", color=c, label=f"X{d + 1}")
        last[1].plot(db.omega, np.degrees(np.angle(db.excitation[:, d])), ".", color=c, ms=3)
        last[1].plot(db.omega, np.degrees(np.angle(He[:, d])), "-", color=c)
    last[0].set_title(f"excitation, delay {ident.excitation.delay_s:.1f} s", fontsize=9)
    last[0].legend(fontsize=7)
    t, x = impulse_response(db.omega, db.excitation[:, [0, 2, 4]])
    for k, c in enumerate(("C0", "C1", "C2")):
        sc = np.abs(x[:, k]).max()
        last[2].plot(t, x[:, k] / sc, color=c, lw=0.8)
        last[3].plot(t + ident.excitation.delay_s, x[:, k] / sc, color=c, lw=0.8)
    last[2].set(xlim=(-60, 60), title="excitation IRF (normalised)")
    last[3].set(xlim=(-10, 110), title="shifted by the delay", xlabel="t [s]")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
        a.tick_params(labelsize=7)
    return save_figure(fig, path, dpi=90, tight_layout=False)
