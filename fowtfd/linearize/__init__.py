"""Automatic linearization: the wave-excited linear model at any wind speed (:mod:`.model`) and
sweeps over the wind range with tracked modes (:mod:`.sweep`); its balanced truncation for a
smaller observer (:mod:`.reduce`).

    >>> from fowtfd.linearize import linearize, sweep
    >>> lin = linearize(wind_speed=16.0)          # the paper's A_c, B_c (default configuration)
    >>> sys = lin.to_statespace()                 # python-control
"""

from .model import PAPER_OUTPUTS, LinearModel, linearize, mode_table
from .reduce import reduce_model
from .sweep import SweepResult, sweep

__all__ = ["LinearModel", "linearize", "mode_table", "PAPER_OUTPUTS", "SweepResult", "sweep",
           "reduce_model"]
