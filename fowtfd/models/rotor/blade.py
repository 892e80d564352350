"""Blade geometry and airfoil polars of a HAWC2-format rotor (the DTU 10MW by default).

Readers for HAWC2's ``_ae.dat`` (planform), ``_pc.dat`` (polars) and the blade's ``c2_def`` centre
line (twist), and the polar interpolation HAWC2 uses: each polar set is interpolated linearly in
angle of attack, then the section's coefficients linearly in relative thickness between the two
sets whose thickness brackets it (Bak et al. 2013; HAWC2 manual, "pc file").
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from ...config import RotorConfig
from ...errors import ConfigError

__all__ = ["Blade", "PolarSet", "read_ae", "read_pc", "read_c2_def", "read_st", "data_dir",
           "dtu10mw_blade"]


@dataclass(frozen=True)
class PolarSet:
    """Polars of several airfoils: ``cl[k, i]`` at ``alpha_rad[i]`` for thickness ``t_c[k]`` [-]."""

    t_c: np.ndarray
    alpha_rad: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    names: tuple[str, ...]

    def section_tables(self, t_c) -> tuple[np.ndarray, np.ndarray]:
        """Cl and Cd tables (rows: sections of thickness ``t_c``; columns: ``alpha_rad``),
        blended linearly in thickness between the two bracketing sets, as HAWC2 does."""
        t_c = np.clip(np.atleast_1d(np.asarray(t_c, float)), self.t_c[0], self.t_c[-1])
        k = np.clip(np.searchsorted(self.t_c, t_c, side="right") - 1, 0, len(self.t_c) - 2)
        f = ((t_c - self.t_c[k]) / (self.t_c[k + 1] - self.t_c[k]))[:, None]
        return ((1 - f) * self.cl[k] + f * self.cl[k + 1],
                (1 - f) * self.cd[k] + f * self.cd[k + 1])


@dataclass(frozen=True)
class Blade:
    """Aerodynamic stations of one blade; lengths in m, angles in rad."""

    span_m: np.ndarray          # distance along the blade from its root
    chord_m: np.ndarray
    t_c: np.ndarray             # relative thickness [-]
    twist_rad: np.ndarray       # aerodynamic twist (positive towards feather), at span_m
    hub_radius_m: float
    n_blades: int
    cone_rad: float
    tilt_rad: float
    polars: PolarSet
    #: out-of-plane offset of each station from the (coned) pitch axis, positive in the direction
    #: the cone tilts the blade (upwind for an upwind rotor; AeroDyn's ``-BlCrvAC``); None: zero
    prebend_m: np.ndarray | None = None

    @property
    def tip_radius_m(self) -> float:
        """Distance from the rotor apex to the tip along the pitch axis."""
        return self.hub_radius_m + float(self.span_m[-1])

    def geometry(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The blade as the BEM sees it, per station: ``rho`` (distance from the apex along the
        coned pitch axis), ``r`` (distance to the shaft axis), the local cone angle (precone plus
        the prebend's slope) and the lengths of the segments between stations along the curved
        blade.  With a prebend ``p(rho)`` a station lies at ``rho cos(cone) - p sin(cone)`` from
        the shaft, its local cone is ``cone + atan(dp/drho)`` (central differences), and the
        segments are ``hypot(d rho, d p)`` (CCBlade's geometry, Ning 2013).  Without prebend this
        is ``rho cos(cone)``, the precone everywhere and ``diff(rho)``, to the last bit."""
        rho = self.hub_radius_m + self.span_m
        c = self.cone_rad
        p = np.zeros(len(rho)) if self.prebend_m is None else np.asarray(self.prebend_m, float)
        r = rho * np.cos(c) - p * np.sin(c)
        cone = c + np.arctan(np.gradient(p, rho))
        return rho, r, cone, np.hypot(np.diff(rho), np.diff(p))

    @property
    def rotor_radius_m(self) -> float:
        """Radius of the swept disc: the tip's distance to the shaft axis (cone and prebend)."""
        return float(self.geometry()[1][-1])


def _numbers(path: Path) -> list[list[str]]:
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ConfigError(f"rotor data file not found: {path}") from None
    rows = []
    for line in text.splitlines():
        line = line.split(";")[0].split("#")[0].strip()
        if line:
            rows.append(line.split())
    return rows


def read_ae(path: Path, set_number: int = 1) -> np.ndarray:
    """HAWC2 ``_ae.dat``: rows (span [m], chord [m], t/c [%], polar set) of ``set_number``."""
    rows = _numbers(path)
    try:
        i, n_sets = 1, int(rows[0][0])
        for _ in range(n_sets):
            num, n = int(rows[i][0]), int(rows[i][1])
            block = [[float(v) for v in r[:4]] for r in rows[i + 1:i + 1 + n]]
            if len(block) != n or any(len(r) != 4 for r in block):
                raise ValueError(f"set {num} announces {n} rows of 4 numbers")
            if num == set_number:
                return np.array(block)
            i += n + 1
    except (IndexError, ValueError) as exc:
        raise ConfigError(f"{path}: malformed HAWC2 ae file ({exc})") from None
    raise ConfigError(f"{path}: no ae set {set_number}")


def read_pc(path: Path) -> PolarSet:
    """HAWC2 ``_pc.dat`` (first set of polar sets): thickness-sorted polars."""
    try:
        text = path.read_text().splitlines()
    except FileNotFoundError:
        raise ConfigError(f"rotor data file not found: {path}") from None
    try:
        n_tables = int(text[1].split()[0])
        i = 2
        t_c, tabs, names = [], [], []
        for _ in range(n_tables):
            head = text[i].split()
            n_rows, thick = int(head[1]), float(head[2])
            data = np.array([[float(v) for v in text[i + 1 + j].split()[:4]] for j in range(n_rows)])
            if data.ndim != 2 or data.shape[1] != 4:
                raise ValueError(f"polar {head[0]} needs rows of alpha, Cl, Cd, Cm")
            t_c.append(thick / 100)
            tabs.append(data)
            names.append(" ".join(head[3:]))
            i += n_rows + 1
    except (IndexError, ValueError) as exc:
        raise ConfigError(f"{path}: malformed HAWC2 pc file ({exc})") from None
    alpha = np.radians(tabs[0][:, 0])
    cl = np.array([np.interp(alpha, np.radians(t[:, 0]), t[:, 1]) for t in tabs])
    cd = np.array([np.interp(alpha, np.radians(t[:, 0]), t[:, 2]) for t in tabs])
    order = np.argsort(t_c)
    return PolarSet(t_c=np.array(t_c)[order], alpha_rad=alpha, cl=cl[order], cd=cd[order],
                    names=tuple(np.array(names)[order]))


def read_st(path: Path, set_number: int = 1) -> np.ndarray:
    """HAWC2 structural file (``_st.dat``): the numeric rows of set ``$set_number`` (19 columns:
    r [m], m [kg/m], x_cg, y_cg, ri_x, ri_y, ... as in the HAWC2 manual)."""
    try:
        lines = path.read_text().splitlines()
    except FileNotFoundError:
        raise ConfigError(f"rotor data file not found: {path}") from None
    for i, line in enumerate(lines):
        head = line.split()
        if head and head[0] == f"${set_number}":
            n = int(head[1])
            return np.array([[float(v) for v in lines[i + 1 + j].split()[:19]] for j in range(n)])
    raise ConfigError(f"{path}: no structural set ${set_number}")


def read_c2_def(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Blade ``c2_def`` rows ``sec x y z twist``: (z [m], aerodynamic twist [rad] = -twist)."""
    rows = np.array([[float(v) for v in r[:5]] for r in _numbers(path)])
    return rows[:, 3], -np.radians(rows[:, 4])


def data_dir() -> Path:
    """The package's copy of the DTU 10MW data (``fowtfd/data/dtu10mw``)."""
    return Path(str(resources.files("fowtfd") / "data" / "dtu10mw"))


def dtu10mw_blade(rotor: RotorConfig = RotorConfig()) -> Blade:
    """The DTU 10MW blade from the package's copy of its HAWC2 data (Bak et al. 2013), with the
    hub radius, blade count, cone and tilt of ``rotor``."""
    root = data_dir()
    ae = read_ae(root / "DTU_10MW_RWT_ae.dat")
    z, twist = read_c2_def(root / "blade_c2_def.txt")
    return Blade(span_m=ae[:, 0], chord_m=ae[:, 1], t_c=ae[:, 2] / 100,
                 twist_rad=np.interp(ae[:, 0], z, twist), hub_radius_m=rotor.hub_radius_m,
                 n_blades=rotor.n_blades, cone_rad=np.radians(rotor.cone_deg),
                 tilt_rad=np.radians(rotor.tilt_deg),
                 polars=read_pc(root / "DTU_10MW_RWT_pc.dat"))
