"""The paper's sea state, declared once: the JONSWAP sea of every paper run.

:data:`PAPER_SEA` is the one place its numbers live: the ``[linearize]`` drag sea's defaults, the
plant's and the wave model's default peak enhancement (:mod:`fowtfd.models.simulate`,
:mod:`fowtfd.models.waves`), the studies' ``SEA`` and the ``simulate`` command's defaults read it.
"""

from __future__ import annotations

from .schema import param, section

__all__ = ["SeaState", "SeaConfig", "PAPER_SEA", "JONSWAP_GAMMA"]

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


_GODA = ("Goda, Random Seas and Design of Maritime Structures (2000), sec. 2.3: S_max")
_OFF_SPREAD = "unused while directions = 1 (long-crested, the paper's sea)"
_OFF_SWELL = "unused while swell_hs_m = 0 (one peak, the paper's sea)"


@section("sea", note="Directions and a second peak (fowtfd.models.sea_directional, "
         "docs/sea.md).  The defaults are the paper's sea: long-crested waves travelling to "
         "+x (with the wind), one JONSWAP peak (its Hs, Tp, gamma are the run's: "
         "fowtfd simulate --hs --tp, a study's sea).")
class SeaConfig:
    """The sea's directions and its optional swell: the wind sea's mean heading and cos-2s
    spreading (DNV-RP-C205 sec. 3.5.8), a second JONSWAP component (swell) with its own Hs, Tp,
    gamma, heading and spreading, and the excitation's heading table."""

    heading_deg: float = param(
        0.0, unit="deg", lo=-180.0, hi=180.0,
        doc="the wind sea's mean heading: the direction the waves travel to, from +x towards +y "
        "(0 = with the wind, downwind along +x)",
        source="OpenFAST SeaState WaveDir (docs/source/user/seastate/input_files.rst: 0 = "
        "propagation along +X, 90 along +Y); 0: the paper's waves travel with the wind")
    directions: int = param(
        1, unit="-", lo=1, hi=181,
        doc="direction bins of each spread component (1 = long-crested)",
        source="1: the paper's long-crested sea (OpenFAST WaveNDir = 1, no spreading)")
    spreading_exponent: float = param(
        10.0, unit="-", lo=0.0, hi=200.0,
        doc="the wind sea's cos-2s spreading exponent s: D(theta) = C(s) cos^2s((theta - "
        "heading) / 2), C(s) = Gamma(s+1) / (2 sqrt(pi) Gamma(s+1/2)) (DNV-RP-C205 3.5.8.4)",
        source=f"10: wind waves, {_GODA}; {_OFF_SPREAD}")
    spreading_range_deg: float = param(
        360.0, unit="deg", lo=1.0, hi=360.0,
        doc="the total width of the direction bins around each component's heading; "
        "D is renormalised over it (360: the whole support of cos-2s of the half angle)",
        source=f"360: no truncation (DNV-RP-C205 3.5.8.4 normalises over |theta| <= pi); "
               f"{_OFF_SPREAD}")
    swell_hs_m: float = param(
        0.0, unit="m", lo=0.0, hi=30.0, doc="the swell's significant wave height (0 = no swell)",
        source="0: the paper's one-peak sea")
    swell_tp_s: float = param(
        14.0, unit="s", lo=1.0, hi=40.0, doc="the swell's peak period",
        source=f"assumption, a typical swell period; {_OFF_SWELL}")
    swell_gamma: float = param(
        JONSWAP_GAMMA, unit="-", lo=1.0, hi=7.0, doc="the swell's JONSWAP peak enhancement",
        source=f"DNV-RP-C205 default peak enhancement; {_OFF_SWELL}")
    swell_heading_deg: float = param(
        0.0, unit="deg", lo=-180.0, hi=180.0,
        doc="the swell's mean heading (the direction it travels to, as heading_deg)",
        source=f"0: with the wind; {_OFF_SWELL}")
    swell_spreading_exponent: float = param(
        25.0, unit="-", lo=0.0, hi=200.0, doc="the swell's cos-2s spreading exponent s",
        source=f"25: swell with a short decay distance, {_GODA}; {_OFF_SWELL}, "
               f"{_OFF_SPREAD}")
    excitation_headings_file: str = param(
        "", unit="", doc="the excitation X(omega, heading) on the hydrodynamic database's "
        "frequencies (HDF5, fowtfd.models.hydro.headings)",
        source="\"\" = for the shipped TripleSpar database its shipped heading table "
        "(fowtfd/data/triplespar_excitation_headings.h5, benchmarks/hydro_headings.py); for "
        "another database its own heading only")

    @property
    def is_default(self) -> bool:
        """True for the paper's sea: long-crested, heading 0, no swell (today's waves)."""
        return (self.heading_deg == 0.0 and self.directions == 1 and self.swell_hs_m == 0.0)
