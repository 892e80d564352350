"""Configuration section ``[tower]``: the tower's first (and second) fore-aft and side-side bending
modes as ElastoDyn describes them (its tower file: distributed stiffness, mode-shape polynomials,
damping ratios, stiffness tuners).  Off by default: the paper's DTU 10MW turbine is rigid; an
imported deck turns on the modes its ElastoDyn file turns on (``fowtfd import openfast``).  The
physics: :mod:`fowtfd.models.tower` (docs/tower.md)."""

from __future__ import annotations

from ..errors import InputError
from .schema import param, section

__all__ = ["TowerConfig"]

_ED = "ElastoDyn tower file"
_IMPORT = "an imported deck (fowtfd import openfast)"
_SHAPE = ("five coefficients of (h/L)^2 .. (h/L)^6, h the height above the tower base, L the "
          "flexible length; they sum to 1 (unit tip deflection)")
_OFF = "the paper's DTU 10MW turbine is rigid (no tower data in the paper)"


@section("tower", note="The tower's bending modes (fowtfd.models.tower, docs/tower.md).  0 modes "
         "(the default) is the rigid turbine of the paper; the mass per length is "
         "[platform] tower_mass_file's, the tower spans [platform] tower_base_height_m .. "
         "tower_top_height_m.")
class TowerConfig:
    """Tower bending modes (ElastoDyn's assumed modes): how many, their shapes, the tower's
    bending stiffness, structural damping and stiffness tuners (:mod:`fowtfd.models.tower`)."""

    fore_aft_modes: int = param(
        0, unit="-", lo=0, hi=2, doc="number of fore-aft bending modes (0 = rigid)",
        source=f"0: {_OFF}; {_IMPORT}: ElastoDyn TwFADOF1, TwFADOF2")
    side_side_modes: int = param(
        0, unit="-", lo=0, hi=2, doc="number of side-side bending modes (0 = rigid)",
        source=f"0: {_OFF}; {_IMPORT}: ElastoDyn TwSSDOF1, TwSSDOF2")
    stiffness_file: str = param(
        "", unit="", doc="the tower's bending stiffness: a CSV height_m (above SWL), "
        "fore_aft_EI_Nm2, side_side_EI_Nm2", bound="a file when a mode is on",
        source=f"\"\" = none (rigid); {_IMPORT}: {_ED} TwFAStif x AdjFASt, TwSSStif x AdjSSSt "
        "at TowerBsHt + HtFract (TowerHt - TowerBsHt)")
    fore_aft_mode_1: tuple[float, ...] = param(
        (), unit="-", doc=f"first fore-aft mode shape: {_SHAPE}",
        bound="five numbers summing to 1 when fore_aft_modes >= 1",
        source=f"empty: none; {_IMPORT}: {_ED} TwFAM1Sh(2..6)")
    fore_aft_mode_2: tuple[float, ...] = param(
        (), unit="-", doc="second fore-aft mode shape (as fore_aft_mode_1)",
        bound="five numbers summing to 1 when fore_aft_modes = 2",
        source=f"empty: none; {_IMPORT}: {_ED} TwFAM2Sh(2..6)")
    side_side_mode_1: tuple[float, ...] = param(
        (), unit="-", doc="first side-side mode shape (as fore_aft_mode_1)",
        bound="five numbers summing to 1 when side_side_modes >= 1",
        source=f"empty: none; {_IMPORT}: {_ED} TwSSM1Sh(2..6)")
    side_side_mode_2: tuple[float, ...] = param(
        (), unit="-", doc="second side-side mode shape (as fore_aft_mode_1)",
        bound="five numbers summing to 1 when side_side_modes = 2",
        source=f"empty: none; {_IMPORT}: {_ED} TwSSM2Sh(2..6)")
    fore_aft_damping_percent: tuple[float, ...] = param(
        (1.0, 1.0), unit="%", lo=0.0, hi=100.0,
        doc="structural damping ratio of the fore-aft modes 1, 2 in % of critical "
        "(ElastoDyn's: C = zeta K / (pi f), f the mode's frequency without gravity or tower-top "
        "mass)", bound="two numbers",
        source=f"1 % of critical (the IEA 15 MW deck's value); {_IMPORT}: {_ED} TwrFADmp(1..2)")
    side_side_damping_percent: tuple[float, ...] = param(
        (1.0, 1.0), unit="%", lo=0.0, hi=100.0,
        doc="structural damping ratio of the side-side modes 1, 2 in % of critical",
        bound="two numbers",
        source=f"1 % of critical (the IEA 15 MW deck's value); {_IMPORT}: {_ED} TwrSSDmp(1..2)")
    fore_aft_stiffness_tuners: tuple[float, ...] = param(
        (1.0, 1.0), unit="-", lo=0.0, lo_open=True,
        doc="modal stiffness tuners of the fore-aft modes 1, 2 (K_ij x sqrt(t_i t_j))",
        bound="two numbers", source=f"1 (none); {_IMPORT}: {_ED} FAStTunr(1..2)")
    side_side_stiffness_tuners: tuple[float, ...] = param(
        (1.0, 1.0), unit="-", lo=0.0, lo_open=True,
        doc="modal stiffness tuners of the side-side modes 1, 2", bound="two numbers",
        source=f"1 (none); {_IMPORT}: {_ED} SSStTunr(1..2)")
    elements: int = param(
        20, unit="-", lo=2, hi=500,
        doc="tower elements: lumped masses at their midpoints, the midpoint rule for the "
        "modal integrals (as ElastoDyn's TwrNodes)",
        source=f"ElastoDyn's TwrNodes of the IEA 15 MW deck (20); {_IMPORT}: ElastoDyn TwrNodes")

    @property
    def n_modes(self) -> int:
        return self.fore_aft_modes + self.side_side_modes

    @property
    def flexible(self) -> bool:
        return self.n_modes > 0

    def modes(self) -> tuple[tuple[str, int, tuple[float, ...]], ...]:
        """``(name, direction (0 fore-aft, 1 side-side), coefficients)`` of every mode on, in the
        state order: fa1, ss1, fa2, ss2 (those on)."""
        out = []
        for k in (1, 2):
            if self.fore_aft_modes >= k:
                out.append((f"tower_fa{k}", 0, getattr(self, f"fore_aft_mode_{k}")))
            if self.side_side_modes >= k:
                out.append((f"tower_ss{k}", 1, getattr(self, f"side_side_mode_{k}")))
        return tuple(out)

    def _check_shapes(self):
        for name in ("fore_aft_damping_percent", "side_side_damping_percent",
                     "fore_aft_stiffness_tuners", "side_side_stiffness_tuners"):
            if len(getattr(self, name)) != 2:
                raise InputError(f"tower.{name}", getattr(self, name), "two numbers (modes 1, 2)")
        for name in ("fore_aft_mode_1", "fore_aft_mode_2", "side_side_mode_1",
                     "side_side_mode_2"):
            if len(getattr(self, name)) not in (0, 5):
                raise InputError(f"tower.{name}", getattr(self, name), "empty or five numbers")

    def _check_relations(self):
        for direction, n in (("fore_aft", self.fore_aft_modes), ("side_side",
                                                                 self.side_side_modes)):
            for k in range(1, n + 1):
                name = f"{direction}_mode_{k}"
                c = getattr(self, name)
                if len(c) != 5 or abs(sum(c) - 1.0) > 1e-3:
                    raise InputError(f"tower.{name}", c, "five coefficients summing to 1 "
                                     f"(within 1e-3) when {direction}_modes >= {k}",
                                     "ElastoDyn's mode shapes have a unit tip deflection")
        if self.flexible and not self.stiffness_file:
            raise InputError("tower.stiffness_file", self.stiffness_file,
                             "a stiffness CSV when a tower mode is on")
