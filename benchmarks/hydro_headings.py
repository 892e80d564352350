"""Compute the TripleSpar's wave excitation at more headings (Capytaine, diffraction only) and
write ``fowtfd/data/triplespar_excitation_headings.h5``.

The shipped database (``fowtfd/data/triplespar_hydro.h5``) holds the excitation at heading 0 only.
This script solves the diffraction problems with the solver of ``bem.py`` (direct method,
Delhommeau with the Fortran Prony decomposition) on the database's frequency grid, on a coarser
mesh than the database's (``--panel``, 2.0 m against 1.5 m: the 1.5 m mesh took 45-145 s per
frequency on this busy machine, 2-3.5 hours for the grid), in infinite depth from ``--deep``
(0.6 rad/s: k h >= 6.6 in 180 m, the depth's effect ~exp(-2 k h) = 2e-6; Capytaine's finite-depth
Green function at 2.3 rad/s took 4x the time of 0.8 rad/s), at the headings 0, 5, .., 60 deg:
the hull's fundamental domain (three
columns at 60, 180, 300 deg: symmetric under a 120 deg turn about z and the mirror y -> -y, so
0..60 deg determines every heading; ``fowtfd.models.hydro.headings`` expands it).  Three more
headings, 7.5, 32.5 and 90 deg, are solved as checks: 7.5 and 32.5 of the interpolation between
5-deg headings, 90 of the symmetry (90 = 120 - 30).  Heading 0 is compared with the shipped
database: the coarser mesh's error, stored in the file's attributes and checked in
tests/test_sea_directional.py.

Run (about 45 s per frequency on a busy 2-core machine, 90 frequencies)::

    PYTHONPATH=$PWD nice -n 15 .venv/bin/python benchmarks/hydro_headings.py [--checkpoint F]

Capytaine's results use exp(-i omega t) and are conjugated (WAMIT/HydroDyn's exp(+i omega t)),
as in ``bem.compute_database``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from fowtfd.config import load_config
from fowtfd.io import atomic_path, dataset, provenance
from fowtfd.models.hydro.bem import _body, hull_geometry
from fowtfd.models.hydro.database import load_database

HEADINGS = tuple(float(h) for h in np.arange(0.0, 60.0 + 1e-9, 5.0))
CHECKS = (7.5, 32.5, 90.0)
OUT = Path(__file__).resolve().parents[1] / "fowtfd" / "data" / "triplespar_excitation_headings.h5"


def main() -> None:
    import capytaine as cpt
    import h5py
    import xarray as xr

    ap = argparse.ArgumentParser()
    ap.add_argument("--checkpoint", default="/tmp/sea/headings.npz")
    ap.add_argument("--out", default=str(OUT))
    ap.add_argument("--panel", type=float, default=3.0, help="panel size [m]")
    ap.add_argument("--deep", type=float, default=0.6,
                    help="infinite depth from this frequency on [rad/s]")
    a = ap.parse_args()
    cfg = load_config()
    db = load_database()
    panel = a.panel
    body = _body(hull_geometry(cfg), panel)
    env = cfg.environment
    solver = cpt.BEMSolver(method="direct", green_function=cpt.Delhommeau(
        finite_depth_prony_decomposition_method="fortran"))
    deep_solver = cpt.BEMSolver(method="direct")
    heads = HEADINGS + CHECKS
    ck = Path(a.checkpoint)
    X = []
    if ck.exists():
        z = np.load(ck)
        if np.array_equal(z["omega"], db.omega[:len(z["omega"])]) and \
                np.array_equal(z["headings"], heads) and float(z["panel"]) == panel:
            X = np.asarray(z["X"])
            if "ordered" not in z:       # a first run's checkpoint: Capytaine's sorted order
                Xo = np.empty_like(X)
                Xo[:, np.argsort(heads)] = X
                X = Xo
            X = list(X)
    t0 = time.perf_counter()
    for n in range(len(X), len(db.omega)):
        w = float(db.omega[n])
        deep = w >= a.deep
        ds = (deep_solver if deep else solver).fill_dataset(xr.Dataset(coords={
            "omega": [w], "wave_direction": np.radians(heads),
            "water_depth": [np.inf if deep else db.water_depth],
            "rho": [env.water_density_kg_m3], "g": [env.gravity_m_s2]}), body, progress_bar=False)
        x = np.conj(ds.diffraction_force.values[0] + ds.Froude_Krylov_force.values[0])  # (M, 6)
        # Capytaine returns the wave directions sorted: back to the order of ``heads``
        got = np.degrees(np.asarray(ds.wave_direction.values, float))
        x = x[[int(np.argmin(np.abs(got - h))) for h in heads]]
        X.append(x)
        ck.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(ck) as tmp, open(tmp, "wb") as fh:
            np.savez(fh, omega=db.omega[:n + 1], headings=np.array(heads), X=np.array(X),
                     panel=panel, ordered=True)
        print(f"{n + 1}/{len(db.omega)} omega {w:.3f}: {time.perf_counter() - t0:.0f} s",
              file=sys.stderr, flush=True)
    X = np.array(X)                                   # (N, M, 6)
    err = np.abs(X[:, 0] - db.excitation).max(axis=0) / np.abs(db.excitation).max(axis=0)
    print(f"heading 0 against the shipped database: max error per DOF {err.round(4)} of its "
          "largest |X|", file=sys.stderr)
    m = len(HEADINGS)
    with atomic_path(a.out) as tmp, h5py.File(tmp, "w") as h:
        dataset(h, "omega", db.omega, units="rad/s", description="the shipped database's grid")
        dataset(h, "headings_deg", np.array(HEADINGS), units="deg",
                description="wave headings (direction waves travel to, from +x towards +y)")
        dataset(h, "excitation", X[:, :m], units="N/m, N m/m (per unit wave amplitude)",
                description="complex excitation (frequency x heading x 6), F = Re{X a e^{+i w t}}")
        dataset(h, "check_headings_deg", np.array(CHECKS), units="deg",
                description="headings solved only to check interpolation and symmetry")
        dataset(h, "check_excitation", X[:, m:], units="N/m, N m/m (per unit wave amplitude)",
                description="complex excitation at the check headings")
        h.attrs.update({"symmetry": "C3 about z (120 deg) and the mirror y -> -y",
                        "symmetry_rotations": 3, "symmetry_mirror": True,
                        "fundamental_domain_deg": np.array([0.0, 60.0]),
                        "database_fingerprint": db.fingerprint(),
                        "heading0_max_error_per_dof": err,
                        "panel_size_m": panel, "infinite_depth_from_rad_s": a.deep,
                        "panels": int(body.mesh.nb_faces), "lid_panels": int(body.lid_mesh.nb_faces),
                        "metadata": json.dumps({
                            "capytaine_version": cpt.__version__, "bem_method": "direct",
                            "green_function": "Delhommeau, fortran Prony decomposition "
                            "(finite depth), infinite depth from infinite_depth_from_rad_s",
                            "source": "benchmarks/hydro_headings.py (Capytaine, diffraction)",
                            "seconds": time.perf_counter() - t0}),
                        **provenance()})
    print(f"wrote {a.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
