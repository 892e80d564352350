"""Shared test helpers: the paper's configuration, and MoorPy systems built from it (the oracle)."""

import dataclasses
import warnings

import numpy as np
import pytest

from fowtfd.config import Config, load_config
from fowtfd.models.mooring.system import line_set

# the IEA 15 MW deck's module-scoped import (iea15_imported, iea15_cfg)
pytest_plugins = ("iea15_deck_support",)


@pytest.fixture(scope="session")
def config() -> Config:
    return load_config()


def with_mooring(config: Config, **changes) -> Config:
    return dataclasses.replace(config, mooring=dataclasses.replace(config.mooring, **changes))


def moorpy_system(config: Config, *, air_segment_lengths=None, dry_weight_as_wet=False):
    """A MoorPy System of ``config``'s mooring, with a coupled body at the reference point.

    ``air_segment_lengths``: if given (one per line), each line is split into a submerged segment
    and a top segment of that unstretched length whose line type has no buoyancy (d_vol = 0), so
    it weighs its dry weight; the two meet at a free point that MoorPy places by equilibrium.
    """
    moorpy = pytest.importorskip("moorpy")
    m, env = config.mooring, config.environment
    lines = line_set(config)
    ms = moorpy.System(depth=env.water_depth_m, rho=env.water_density_kg_m3, g=env.gravity_m_s2)
    ms.setLineType(dnommm=m.diameter_m * 1000, name="wet", mass=m.mass_per_length_kg_m,
                   d_vol=m.diameter_m, EA=m.axial_stiffness_N)
    ms.setLineType(dnommm=m.diameter_m * 1000, name="dry", mass=m.mass_per_length_kg_m,
                   d_vol=0.0, EA=m.axial_stiffness_N, w=m.mass_per_length_kg_m * env.gravity_m_s2)
    body = ms.addBody(-1, np.zeros(6))
    for i in range(lines.n_lines):
        anchor = ms.addPoint(1, lines.anchors_m[i])
        fair = ms.addPoint(1, lines.fairleads_body_m[i])
        body.attachPoint(fair.number, lines.fairleads_body_m[i])
        L = m.unstretched_length_m
        if air_segment_lengths is None:
            ms.addLine(L, "wet", pointA=anchor.number, pointB=fair.number)
        else:
            la = air_segment_lengths[i]
            r_j = lines.fairleads_body_m[i] * np.array([1, 1, 0])
            junction = ms.addPoint(0, r_j)
            ms.addLine(L - la, "wet", pointA=anchor.number, pointB=junction.number)
            ms.addLine(la, "dry", pointA=junction.number, pointB=fair.number)
    ms.initialize()
    return ms, body


def moorpy_forces(ms, body, pose):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        body.setPosition(np.asarray(pose, float))
        for line in ms.lineList:
            line.staticSolve(tol=1e-10)
        if any(p.type == 0 for p in ms.pointList):
            ms.solveEquilibrium(tol=1e-7)
        return np.array(body.getForces(lines_only=True))


def central_jacobian(fun, x, steps):
    x = np.asarray(x, float)
    cols = []
    for j, h in enumerate(steps):
        e = np.zeros_like(x)
        e[j] = h
        cols.append((fun(x + e) - fun(x - e)) / (2 * h))
    return np.column_stack(cols)


@pytest.fixture(scope="session")
def iea15_v4_config(tmp_path_factory):
    """The IEA 15 MW / VolturnUS-S deck (OpenFAST 4.x, tests/data/iea15mw_v4) imported once per
    session with its identification: ``(Config, ident.h5 path)`` (about 45 s)."""
    from pathlib import Path

    from fowtfd.importers.openfast import import_openfast

    deck = (Path(__file__).resolve().parent / "data" / "iea15mw_v4" / "IEA-15-240-RWT-UMaineSemi"
            / "IEA-15-240-RWT-UMaineSemi.fst")
    out = tmp_path_factory.mktemp("iea15v4_identified")
    import_openfast(deck, out, identify=True)
    return load_config(out / "fowtfd.toml"), out / "ident.h5"
