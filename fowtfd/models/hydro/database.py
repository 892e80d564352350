"""The hydrodynamic database of a floating body: one dataclass, one documented HDF5 layout.

Conventions (those of WAMIT and OpenFAST's HydroDyn): a regular wave of amplitude ``a`` at the
reference point, ``eta(t) = Re{a exp(i omega t)}``, exerts ``F(t) = Re{X(omega) a exp(i omega t)}``;
a body motion ``xi(t) = Re{xi_a exp(i omega t)}`` causes the radiation force
``-(A(omega) xi'' + B(omega) xi')``.  Capytaine's results, which use ``exp(-i omega t)``, are
conjugated on the way in.  Six rigid-body DOFs about ``reference_point`` (surge, sway, heave, roll,
pitch, yaw); SI units.

HDF5 layout (all datasets carry a ``units`` attribute)::

    /omega                  (N,)      rad/s, sorted increasing, finite
    /added_mass             (N,6,6)   kg, kg m, kg m^2
    /radiation_damping      (N,6,6)   kg/s, kg m/s, kg m^2/s
    /added_mass_inf         (6,6)     infinite-frequency added mass
    /excitation             (N,6)     complex, N/m and N m/m per unit wave amplitude
    /hydrostatic_stiffness  (6,6)     buoyancy only (no gravity terms), as WAMIT's .hst
    attributes: rho, g, water_depth (m, inf for deep water), wave_heading_deg,
                reference_point (3,), displaced_volume_m3, center_of_buoyancy (3,),
                waterplane_area_m2, source, plus any provenance (mesh, panels, versions)
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import h5py
import numpy as np

from ...errors import ConfigError
from ...io import atomic_path, dataset, provenance

__all__ = ["HydroDatabase", "DOF_NAMES", "default_database_path", "load_database",
           "database_for"]

DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")

_UNITS = {"omega": "rad/s", "added_mass": "kg, kg m, kg m^2", "radiation_damping":
          "kg/s, kg m/s, kg m^2/s", "added_mass_inf": "kg, kg m, kg m^2",
          "excitation": "N/m, N m/m (per unit wave amplitude)",
          "hydrostatic_stiffness": "N/m, N/rad, N m/m, N m/rad"}
_DESCRIPTIONS = {
    "omega": "wave frequencies, strictly increasing",
    "added_mass": "frequency-dependent added mass (frequency x 6 x 6, surge..yaw)",
    "radiation_damping": "frequency-dependent radiation damping (frequency x 6 x 6, surge..yaw)",
    "added_mass_inf": "infinite-frequency added mass (6 x 6, surge..yaw)",
    "excitation": "complex wave excitation force per unit wave amplitude (frequency x 6)",
    "hydrostatic_stiffness": "hydrostatic restoring stiffness (6 x 6, surge..yaw)"}


@dataclass(frozen=True)
class HydroDatabase:
    omega: np.ndarray
    added_mass: np.ndarray
    radiation_damping: np.ndarray
    added_mass_inf: np.ndarray
    excitation: np.ndarray
    hydrostatic_stiffness: np.ndarray
    rho: float
    g: float
    water_depth: float
    wave_heading_deg: float = 0.0
    reference_point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    displaced_volume_m3: float = float("nan")
    center_of_buoyancy: tuple[float, float, float] = (float("nan"),) * 3
    waterplane_area_m2: float = float("nan")
    metadata: dict = field(default_factory=dict)

    def __post_init__(self):
        self.validate("HydroDatabase")

    def validate(self, origin: str) -> None:
        """Raise :class:`ConfigError` naming ``origin`` and the field that is inconsistent."""
        n = len(self.omega)
        shapes = {"added_mass": (n, 6, 6), "radiation_damping": (n, 6, 6),
                  "added_mass_inf": (6, 6), "excitation": (n, 6), "hydrostatic_stiffness": (6, 6)}
        om = np.asarray(self.omega)
        if om.ndim != 1 or n == 0 or not np.all(np.isfinite(om)) or np.any(om <= 0):
            raise ConfigError(f"{origin}: omega must be a non-empty vector of positive finite "
                              "frequencies in rad/s")
        if np.any(np.diff(om) <= 0):
            raise ConfigError(f"{origin}: omega must be sorted strictly increasing")
        for key, shape in shapes.items():
            arr = np.asarray(getattr(self, key))
            if arr.shape != shape:
                raise ConfigError(f"{origin}: {key} has shape {arr.shape}, expected {shape} "
                                  f"(omega has {n} frequencies)")
            if not np.all(np.isfinite(arr)):
                raise ConfigError(f"{origin}: {key} holds non-finite values")
        if not np.iscomplexobj(self.excitation):
            raise ConfigError(f"{origin}: excitation must be complex (amplitude and phase)")
        for key in ("added_mass", "radiation_damping", "added_mass_inf", "hydrostatic_stiffness"):
            if np.iscomplexobj(getattr(self, key)):
                raise ConfigError(f"{origin}: {key} must be real")
        for key in ("rho", "g"):
            if not getattr(self, key) > 0:
                raise ConfigError(f"{origin}: attribute {key} must be > 0")
        if not self.water_depth > 0:
            raise ConfigError(f"{origin}: attribute water_depth must be > 0 m (inf for deep water)")

    @property
    def n_frequencies(self) -> int:
        return len(self.omega)

    def to_hdf5(self, path: str | Path) -> Path:
        """Write the layout of the module docstring (temporary name, then rename)."""
        path = Path(path)
        with atomic_path(path) as tmp, h5py.File(tmp, "w") as f:
            for key, unit in _UNITS.items():
                dataset(f, key, np.asarray(getattr(self, key)), units=unit,
                        description=_DESCRIPTIONS[key])
            f.attrs.update({
                "rho": self.rho, "g": self.g, "water_depth": self.water_depth,
                "wave_heading_deg": self.wave_heading_deg,
                "reference_point": np.asarray(self.reference_point, float),
                "displaced_volume_m3": self.displaced_volume_m3,
                "center_of_buoyancy": np.asarray(self.center_of_buoyancy, float),
                "waterplane_area_m2": self.waterplane_area_m2,
                "dofs": ",".join(DOF_NAMES),
                "convention": "F = Re{X a exp(+i omega t)} (WAMIT/HydroDyn)",
                "metadata": json.dumps(self.metadata), **provenance()})
        return path

    @classmethod
    def from_hdf5(cls, path: str | Path) -> "HydroDatabase":
        path = Path(path)
        try:
            with h5py.File(path, "r") as f:
                missing = [k for k in _UNITS if k not in f]
                if missing:
                    raise ConfigError(f"{path}: hydrodynamic database lacks dataset(s) {missing}")
                data = {k: f[k][()] for k in _UNITS}
                a = dict(f.attrs)
        except FileNotFoundError:
            raise ConfigError(f"hydrodynamic database not found: {path}") from None
        except OSError as exc:
            raise ConfigError(f"{path}: not a readable HDF5 file ({exc})") from None
        for key in ("rho", "g", "water_depth"):
            if key not in a:
                raise ConfigError(f"{path}: hydrodynamic database lacks attribute {key!r}")
        if not np.iscomplexobj(data["excitation"]):
            raise ConfigError(f"{path}: /excitation is stored as real; it must be complex")
        kwargs = dict(data, rho=float(a["rho"]), g=float(a["g"]),
                      water_depth=float(a["water_depth"]),
                      wave_heading_deg=float(a.get("wave_heading_deg", 0.0)),
                      reference_point=tuple(np.asarray(a.get("reference_point", (0, 0, 0)), float)),
                      displaced_volume_m3=float(a.get("displaced_volume_m3", math.nan)),
                      center_of_buoyancy=tuple(np.asarray(a.get("center_of_buoyancy",
                                                                (math.nan,) * 3), float)),
                      waterplane_area_m2=float(a.get("waterplane_area_m2", math.nan)),
                      metadata=json.loads(a.get("metadata", "{}")))
        try:
            return cls(**kwargs)
        except ConfigError as exc:
            raise ConfigError(str(exc).replace("HydroDatabase", str(path))) from None

    def fingerprint(self) -> str:
        """A short hash of the numbers (grid, coefficients, stiffness, environment): identified
        models carry it so that they are never used with another database."""
        h = hashlib.sha256()
        for key in _UNITS:
            h.update(np.ascontiguousarray(getattr(self, key)).tobytes())
        h.update(np.array([self.rho, self.g, self.water_depth, self.wave_heading_deg]).tobytes())
        return h.hexdigest()[:16]

    def summary(self, at_omega=(0.05, 0.3, 0.6, 1.0, 2.0)) -> dict:
        """A JSON-able summary: grid, diagonal A, B, |X| at a few frequencies, A_inf, stiffness."""
        rows = []
        for w in at_omega:
            if not self.omega[0] <= w <= self.omega[-1]:
                continue
            k = int(np.argmin(np.abs(self.omega - w)))
            rows.append({"omega_rad_s": float(self.omega[k]),
                         "added_mass_diag": np.diag(self.added_mass[k]).tolist(),
                         "radiation_damping_diag": np.diag(self.radiation_damping[k]).tolist(),
                         "excitation_abs": np.abs(self.excitation[k]).tolist()})
        return {"n_frequencies": self.n_frequencies, "omega_min_rad_s": float(self.omega[0]),
                "omega_max_rad_s": float(self.omega[-1]), "rho": self.rho, "g": self.g,
                "water_depth_m": self.water_depth, "wave_heading_deg": self.wave_heading_deg,
                "reference_point": list(self.reference_point),
                "displaced_volume_m3": self.displaced_volume_m3,
                "waterplane_area_m2": self.waterplane_area_m2, "dofs": list(DOF_NAMES),
                "added_mass_inf": self.added_mass_inf.tolist(),
                "hydrostatic_stiffness": self.hydrostatic_stiffness.tolist(),
                "at": rows, "metadata": self.metadata}


def default_database_path() -> Path:
    """The shipped TripleSpar database (``fowtfd/data/triplespar_hydro.h5``)."""
    return Path(str(resources.files("fowtfd") / "data" / "triplespar_hydro.h5"))


def load_database(path: str | Path | None = None) -> HydroDatabase:
    """A database file, or the shipped TripleSpar database."""
    return HydroDatabase.from_hdf5(path or default_database_path())


_BY_PATH: dict = {}


def database_for(config) -> HydroDatabase:
    """The database of ``config`` (``[platform] hydro_database_file``; "" = the shipped one),
    read once per file."""
    path = str(config.platform.hydro_database_file or default_database_path())
    if path not in _BY_PATH:
        _BY_PATH[path] = load_database(path)
    return _BY_PATH[path]
