"""The one figure-saving helper: headless backend, atomic write, the figure closed."""

from __future__ import annotations

from pathlib import Path

from ..io import atomic_path

__all__ = ["pyplot", "save_figure"]


def pyplot():
    """``matplotlib.pyplot`` on the headless Agg backend (no display needed).

    Returns
    -------
    module
        ``matplotlib.pyplot``.
    """
    import matplotlib  # lazy: start-up time (~0.3 s, paid only when a figure is drawn)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # lazy: start-up time
    return plt


def save_figure(fig, path: str | Path, *, dpi: int = 110, tight_layout: bool = True) -> Path:
    """Write ``fig`` to ``path`` as PNG and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure; closed afterwards, also on failure.
    path : str or Path
        The PNG file, written via :func:`fowtfd.io.atomic_path` (never half-written).
    dpi : int
        Resolution [dots per inch].
    tight_layout : bool
        Call ``fig.tight_layout()`` first (False for figures made with a layout engine, e.g.
        ``constrained_layout=True``).

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    try:
        if tight_layout:
            fig.tight_layout()
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi, format="png")
    finally:
        pyplot().close(fig)
    return path
