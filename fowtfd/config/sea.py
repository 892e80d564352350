"""The paper's sea state, declared once: the JONSWAP sea of every paper run.

:data:`PAPER_SEA` is the one place its numbers live: the ``[linearize]`` drag sea's defaults, the
plant's and the wave model's default peak enhancement (:mod:`fowtfd.models.simulate`,
:mod:`fowtfd.models.waves`), the studies' ``SEA`` and the ``simulate`` command's defaults read it.
"""

from __future__ import annotations

from .schema import param, section

__all__ = ["SeaState", "PAPER_SEA", "JONSWAP_GAMMA"]

#: the DNV-RP-C205 / IEC 61400-3 default JONSWAP peak enhancement factor
JONSWAP_GAMMA = 3.3


@section("sea")
class SeaState:
    """A JONSWAP sea: significant wave height, peak period, peak enhancement factor."""

    hs_m: float = param(2.66, unit="m", lo=0.0, hi=30.0, doc="significant wave height",
                        source="the paper, section 4 (the case study's JONSWAP sea)")
    tp_s: float = param(7.42, unit="s", lo=1.0, hi=40.0, doc="peak period",
                        source="the paper, section 4 (the case study's JONSWAP sea)")
    gamma: float = param(JONSWAP_GAMMA, unit="-", lo=1.0, hi=7.0,
                         doc="JONSWAP peak enhancement factor",
                         source="DNV-RP-C205 / IEC 61400-3 default peak enhancement (the plant's)")


#: The paper's sea: JONSWAP Hs 2.66 m, Tp 7.42 s, gamma 3.3 (section 4)
PAPER_SEA = SeaState()
