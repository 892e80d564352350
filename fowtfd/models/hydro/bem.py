"""The TripleSpar's hydrodynamic database computed with Capytaine (imported lazily).

Hull (paper Table 1): three vertical columns of 15 m diameter and 56 m draft whose centres lie
26 m from the tower centre line, at the headings of the mooring lines (line 1 upwind: columns at
180, 300 and 60 degrees from +x).  Only the wetted surface is meshed: each column is meshed one
slice taller than its draft and clipped at z = 0 exactly on a slice boundary, so no lid at z = 0
remains.  A lid inside each column just below the free surface (``generate_lid``) removes the
irregular frequencies: a 15 m column has its first one near ``omega^2 = g k tanh(k T)``,
``k = j01 / R = 0.32 1/m``, i.e. 1.77 rad/s, inside the band the identification needs.

Solver: Capytaine's *direct* boundary-integral formulation, with the Fortran Prony decomposition
of the finite-depth Green function (the default Python one gives NaN below about 0.03 rad/s in
180 m of water; the two agree to 1e-4 where both work).  Its default, the indirect (source)
formulation, violated the deep-water energy (Haskind) relation ``B33 = omega^3 |X3|^2 / (2 rho
g^3)`` of a single column by 2-9 % at 0.4-1.2 rad/s, and did not improve under mesh refinement
(280 to 1240 panels); the direct one meets it within 0.3 % (tests/test_hydro.py).

Positive semi-definiteness of the damping is checked in consistent units (rotations scaled by a
10 m length): a frequency whose most negative eigenvalue exceeds 1e-4 of the largest (a mesh too
coarse for that wavelength) is dropped with a warning, never passed on; noise-level negative
eigenvalues (e.g. yaw damping of -11 N m s/rad at 0.1 rad/s, physically ~0) are clipped to zero
and counted in the metadata.  The grid's upper end must stay below the frequency whose
wavelength is Capytaine's minimal computable wavelength for the mesh.
"""

from __future__ import annotations

import logging
import math
import sys
import time
from dataclasses import dataclass

import numpy as np

from ...config import Config
from ...errors import FowtfdError, InputError
from ...io import atomic_path
from .database import HydroDatabase

__all__ = ["HullGeometry", "hull_geometry", "triplespar_mesh", "compute_database",
           "wavelength", "default_omegas", "panel_size_for", "panel_count"]


@dataclass(frozen=True, kw_only=True)
class HullGeometry:
    column_radius_m: float = 7.5          # paper Table 1: 15 m diameter
    draft_m: float = 56.0                 # paper Table 1
    column_distance_m: float = 26.0       # paper Table 1: distance from the tower centre line
    headings_deg: tuple[float, ...] = (180.0, 300.0, 60.0)


def hull_geometry(config: Config) -> HullGeometry:
    """Columns of ``config.platform`` at the mooring lines' headings (``config.mooring``)."""
    p = config.platform
    return HullGeometry(column_radius_m=p.column_radius_m, draft_m=p.draft_m,
                        column_distance_m=p.column_distance_m,
                        headings_deg=tuple(math.degrees(h) % 360 for h in
                                           config.mooring.headings_rad()))


def wavelength(omega: float, depth: float, g: float = 9.80665) -> float:
    """Linear-wave wavelength [m] at ``omega`` [rad/s] in water of ``depth`` [m] (inf: deep)."""
    k = omega**2 / g
    if math.isfinite(depth):
        for _ in range(100):                        # Newton on omega^2 = g k tanh(k h)
            f = g * k * math.tanh(k * depth) - omega**2
            df = g * math.tanh(k * depth) + g * k * depth / math.cosh(k * depth) ** 2
            k -= f / df
    return 2 * math.pi / k


def default_omegas(omega_max: float = 2.5, step: float = 0.025,
                   omega_min: float = 0.02) -> np.ndarray:
    """``omega_min`` and then ``step, 2 step, ..`` up to ``omega_max`` [rad/s]."""
    if not 0 < omega_min <= omega_max and step > 0:
        raise InputError("omega range", (omega_min, omega_max, step),
                         "0 < omega_min <= omega_max and step > 0 (rad/s)")
    grid = np.arange(step, omega_max + 1e-9, step)
    return np.unique(np.round(np.concatenate([[omega_min], grid[grid > omega_min]]), 10))


def triplespar_mesh(hull: HullGeometry, panel_size_m: float):
    """Capytaine mesh of the wetted hull and the lid, panels of about ``panel_size_m``."""
    import capytaine as cpt  # lazy: optional dependency (capytaine, extra "hydro")

    _log_capytaine_to_stderr()
    if not 0.2 <= panel_size_m <= 20:
        raise InputError("panel_size_m", panel_size_m, "between 0.2 and 20 m")
    R, T = hull.column_radius_m, hull.draft_m
    n_theta, k, n_r = _resolution(hull, panel_size_m)
    h = T / k
    columns = []
    for hd in hull.headings_deg:
        c = (hull.column_distance_m * math.cos(math.radians(hd)),
             hull.column_distance_m * math.sin(math.radians(hd)), (h - T) / 2)
        columns.append(cpt.mesh_vertical_cylinder(length=T + h, radius=R, center=c,
                                                  resolution=(n_r, n_theta, k + 1)))
    mesh = columns[0].join_meshes(*columns[1:]).immersed_part()
    lid = mesh.generate_lid(z=-0.01 * h)
    return mesh, lid


def _resolution(hull: HullGeometry, panel_size_m: float) -> tuple[int, int, int]:
    """(panels around, slices over the draft, rings on the bottom) for a panel size."""
    R, T = hull.column_radius_m, hull.draft_m
    return (max(8, math.ceil(2 * math.pi * R / panel_size_m)), max(2, math.ceil(T / panel_size_m)),
            max(2, math.ceil(R / panel_size_m)))


def panel_count(hull: HullGeometry, panel_size_m: float) -> int:
    """Hull panels of :func:`triplespar_mesh` (sides and bottoms of all columns, no lid)."""
    n_theta, k, n_r = _resolution(hull, panel_size_m)
    return len(hull.headings_deg) * n_theta * (k + n_r)


def panel_size_for(hull: HullGeometry, n_panels: int) -> float:
    """The panel size [m] whose hull mesh has the panel count closest to ``n_panels``."""
    if not 100 <= n_panels <= 50000:
        raise InputError("--panels", n_panels, "between 100 and 50000")
    sizes = np.geomspace(0.25, 15.0, 4000)
    return float(min(sizes, key=lambda s: abs(panel_count(hull, s) - n_panels)))


def _mirrored(mesh):
    """The mesh as a ``ReflectionSymmetricMesh`` about y = 0 if it is one (the TripleSpar with a
    column on the x axis is): identical results to 1e-15, about half the cost.  Else unchanged."""
    import capytaine as cpt  # lazy: optional dependency (capytaine, extra "hydro")

    y = mesh.faces_centers[:, 1]
    upper, lower = np.flatnonzero(y > 1e-9), np.flatnonzero(y < -1e-9)
    if len(upper) != len(lower) or len(upper) * 2 != mesh.nb_faces:
        return mesh
    mirror = mesh.faces_centers[lower] * np.array([1, -1, 1])
    a = np.lexsort(np.round(mesh.faces_centers[upper], 6).T)
    b = np.lexsort(np.round(mirror, 6).T)
    if not np.allclose(mesh.faces_centers[upper][a], mirror[b], atol=1e-6):
        return mesh
    return cpt.ReflectionSymmetricMesh(mesh.extract_faces(upper), plane="xOz")


def _body(hull: HullGeometry, panel_size_m: float):
    import capytaine as cpt  # lazy: optional dependency (capytaine, extra "hydro")

    mesh, lid = triplespar_mesh(hull, panel_size_m)
    mesh, lid = _mirrored(mesh), _mirrored(lid)
    # centre of mass at the reference point: the hydrostatic stiffness is then buoyancy only
    return cpt.FloatingBody(mesh=mesh, lid_mesh=lid,
                            dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)),
                            center_of_mass=(0, 0, 0), mass=1.0, name="TripleSpar")


def _log_capytaine_to_stderr() -> None:
    """Capytaine's ``set_logging`` installs a rich handler on stdout, which would break the CLI's
    one-JSON-object-on-stdout contract: route its warnings to stderr instead."""
    logger = logging.getLogger("capytaine")
    logger.handlers = [logging.StreamHandler(sys.stderr)]
    logger.setLevel(logging.WARNING)
    logger.propagate = False


def _check_damping(B: np.ndarray, tol: float) -> tuple[np.ndarray, int]:
    """Drop frequencies with non-PSD damping beyond ``tol``; clip noise-level negatives (in place).

    Each DOF is scaled by its peak damping over the band, ``D = diag(max_w B_ii)^-1/2``, so that a
    negative eigenvalue of ``D B D`` is measured against the size that DOF's damping reaches: the
    TripleSpar's yaw damping is ~1e4 N m s/rad below 0.4 rad/s (the columns' tangential dipoles
    cancel in the far field) against a 5e9 peak, and its BEM noise of +-2e5 there is clipped, while
    a coarse mesh's negative heave damping near its resolution limit (7e-4 of the heave peak) is
    dropped.  Returns the mask of kept frequencies and how many were clipped."""
    finite = np.array([np.all(np.isfinite(b)) for b in B])
    peak = np.array([np.abs(B[finite, i, i]).max() if finite.any() else 1.0 for i in range(6)])
    D = np.diag(1 / np.sqrt(np.where(peak > 0, peak, 1.0)))
    keep = finite.copy()
    clipped = 0
    for n in np.flatnonzero(finite):
        Bs = D @ (0.5 * (B[n] + B[n].T)) @ D
        lam, V = np.linalg.eigh(Bs)
        if lam.min() < -tol:
            keep[n] = False
        elif lam.min() < 0:
            Di = np.linalg.inv(D)
            B[n] = Di @ (V @ np.diag(np.clip(lam, 0, None)) @ V.T) @ Di
            clipped += 1
    return keep, clipped


def compute_database(config: Config, *, panel_size_m: float = 1.2, omegas=None,
                     water_depth: float | None = None, wave_heading_deg: float = 0.0,
                     log=None, psd_tol: float = 1e-4, checkpoint=None) -> HydroDatabase:
    """Radiation (6 DOFs) and diffraction over ``omegas``, A_inf, hydrostatics, by Capytaine."""
    try:
        import capytaine as cpt  # lazy: optional dependency (capytaine, extra "hydro")
        import xarray as xr  # lazy: comes with the optional capytaine (extra "hydro")
    except ImportError:
        raise FowtfdError("Capytaine is needed to compute a database: pip install "
                          "'fowtfd[hydro]' (the shipped database needs no Capytaine)") from None
    _log_capytaine_to_stderr()
    log = log or (lambda m: None)
    env = config.environment
    rho, g = env.water_density_kg_m3, env.gravity_m_s2
    depth = env.water_depth_m if water_depth is None else water_depth
    if not depth > hull_geometry(config).draft_m:
        raise InputError("water_depth", depth, "> the 56 m draft (or inf)")
    omegas = default_omegas() if omegas is None else np.asarray(omegas, float)
    if omegas.ndim != 1 or len(omegas) == 0 or np.any(omegas <= 0) or np.any(np.diff(omegas) <= 0):
        raise InputError("omegas", omegas.tolist()[:5], "positive, strictly increasing rad/s")
    hull = hull_geometry(config)
    body = _body(hull, panel_size_m)
    mcw = float(body.minimal_computable_wavelength)
    lam = wavelength(float(omegas[-1]), depth, g)
    if lam < mcw:
        raise InputError("omega_max", float(omegas[-1]),
                         f"a frequency whose wavelength ({lam:.3g} m) exceeds the mesh's minimal "
                         f"computable wavelength {mcw:.3g} m", "use smaller panels")
    _log_capytaine_to_stderr()
    # Capytaine's default Python Prony decomposition of the finite-depth Green function returns
    # NaN at very low k h (0.02-0.03 rad/s in 180 m); the Fortran one agrees with it to 1e-4
    # where both work and stays finite there
    solver = cpt.BEMSolver(method="direct", green_function=cpt.Delhommeau(
        finite_depth_prony_decomposition_method="fortran"))
    n_panels = body.mesh.nb_faces
    log(f"[hydro] {n_panels} panels + {body.lid_mesh.nb_faces} lid panels, {len(omegas)} "
        f"frequencies {omegas[0]:.3g}..{omegas[-1]:.3g} rad/s, depth {depth} m")
    t0 = time.perf_counter()
    A, B, X = [], [], []
    for n, w in enumerate(omegas):
        ds = solver.fill_dataset(xr.Dataset(coords={
            "omega": [w], "radiating_dof": list(body.dofs), "wave_direction":
            [math.radians(wave_heading_deg)], "water_depth": [depth], "rho": [rho], "g": [g]}),
            body, progress_bar=False)
        A.append(ds.added_mass.values[0])
        B.append(ds.radiation_damping.values[0])
        # Capytaine's exp(-i omega t) -> WAMIT/HydroDyn's exp(+i omega t): conjugate
        X.append(np.conj(ds.excitation_force.values[0, 0]))
        if not (np.all(np.isfinite(A[-1])) and np.all(np.isfinite(X[-1]))):
            log(f"[hydro] omega = {w:.3f} rad/s: non-finite results, dropped")
            B[-1] = np.full((6, 6), np.nan)
        if checkpoint is not None and (n % 10 == 9 or n == len(omegas) - 1):
            with atomic_path(checkpoint) as tmp:
                with open(tmp, "wb") as fh:
                    np.savez(fh, omega=omegas[:n + 1], A=np.array(A), B=np.array(B),
                             X=np.array(X))
        if n % max(1, len(omegas) // 20) == 0 or n == len(omegas) - 1:
            el = time.perf_counter() - t0
            log(f"[hydro] {n + 1}/{len(omegas)} omega = {w:.3f} rad/s, {el:.0f} s elapsed, "
                f"~{el / (n + 1) * (len(omegas) - n - 1):.0f} s left")
    return assemble_database(config, body, omegas, np.array(A), np.array(B), np.array(X),
                             depth=depth, wave_heading_deg=wave_heading_deg,
                             panel_size_m=panel_size_m, psd_tol=psd_tol, log=log,
                             seconds=time.perf_counter() - t0)


def assemble_database(config: Config, body, omegas, A, B, X, *, depth, wave_heading_deg,
                      panel_size_m, psd_tol=1e-4, log=None, seconds=float("nan")) -> HydroDatabase:
    """From the raw BEM results over ``omegas``: drop or clip (damping check), add A_inf and the
    hydrostatics, and build the database (also used to finish a run from its ``.raw.npz``)."""
    import capytaine as cpt  # lazy: optional dependency (capytaine, extra "hydro")
    import xarray as xr  # lazy: comes with the optional capytaine (extra "hydro")

    log = log or (lambda m: None)
    env = config.environment
    rho, g = env.water_density_kg_m3, env.gravity_m_s2
    omegas = np.asarray(omegas, float)
    B = np.array(B)
    keep, clipped = _check_damping(B, psd_tol)
    bad = ~(np.isfinite(A).all(axis=(1, 2)) & np.isfinite(X).all(axis=1))
    keep &= ~bad
    # resolution limit: the first dropped frequency in the upper half of the band above which
    # most frequencies are dropped; the database ends below it (an isolated frequency that
    # passes the check up there is not trusted either)
    limit = float("inf")
    for n in np.flatnonzero(~keep):
        if omegas[n] > omegas[-1] / 2 and (~keep[n:]).mean() > 0.5:
            limit = float(omegas[n])
            keep &= omegas < limit
            log(f"[hydro] the mesh stops resolving the waves at {limit:.3f} rad/s: database "
                f"ends at {omegas[keep][-1]:.3f} rad/s")
            break
    if not keep.all():
        log(f"[hydro] dropped {int((~keep).sum())} frequencies with non-PSD or non-finite "
            f"results: {omegas[~keep].round(3).tolist()}")
    # omega -> inf does not depend on the depth: solved in infinite depth, which needs no Prony
    # decomposition (the Fortran one returns NaN at omega = inf)
    logging.getLogger("capytaine").setLevel(logging.ERROR)
    inf = cpt.BEMSolver(method="direct").fill_dataset(xr.Dataset(coords={
        "omega": [np.inf], "radiating_dof": list(body.dofs), "water_depth": [np.inf],
        "rho": [rho], "g": [g]}), body, progress_bar=False)
    logging.getLogger("capytaine").setLevel(logging.WARNING)
    hs = body.compute_hydrostatics(rho=rho, g=g)
    C = np.asarray(hs["hydrostatic_stiffness"])
    hull = hull_geometry(config)
    symmetric = type(body.mesh).__name__ == "ReflectionSymmetricMesh"
    n_panels = body.mesh.nb_faces
    mcw = float(body.minimal_computable_wavelength)
    return HydroDatabase(
        omega=omegas[keep], added_mass=np.asarray(A)[keep], radiation_damping=B[keep],
        added_mass_inf=inf.added_mass.values[0], excitation=np.asarray(X)[keep],
        hydrostatic_stiffness=C,
        rho=rho, g=g, water_depth=depth, wave_heading_deg=wave_heading_deg,
        reference_point=(0.0, 0.0, 0.0), displaced_volume_m3=float(hs["disp_volume"]),
        center_of_buoyancy=tuple(float(v) for v in hs["center_of_buoyancy"]),
        waterplane_area_m2=float(hs["waterplane_area"]),
        metadata={"source": "Capytaine BEM, fowtfd.models.hydro.bem", "capytaine_version":
                  cpt.__version__, "panels": int(n_panels), "lid_panels":
                  int(body.lid_mesh.nb_faces), "panel_size_m": panel_size_m,
                  "mirror_symmetry_used": symmetric, "bem_method": "direct",
                  "green_function": "Delhommeau, fortran Prony decomposition",
                  "noise_clipped_frequencies": clipped, "resolution_limit_rad_s": limit,
                  "minimal_computable_wavelength_m": mcw, "dropped_omegas":
                  omegas[~keep].tolist(), "seconds": seconds,
                  "hull": {"column_radius_m": hull.column_radius_m, "draft_m": hull.draft_m,
                           "column_distance_m": hull.column_distance_m,
                           "headings_deg": list(hull.headings_deg)}})
