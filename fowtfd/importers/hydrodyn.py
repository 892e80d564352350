"""HydroDyn as fowtfd's hydrodynamics, for :func:`fowtfd.importers.openfast.import_openfast`:
the WAMIT database (``PotFile`` ``.1``/``.3``/``.hst`` with ``WAMITULEN``), the mean-drift
coefficients of Newman's slow drift (``.12d``) when second-order forces are on, ``PtfmVol0`` and
the additional loads ``AddF0``/``AddCLin``/``AddBLin``/``AddBQuad``.  ``t`` is the importer's
annotated TOML writer (``t.set(section, key, value, source)``)."""

from __future__ import annotations

import dataclasses

from ..errors import ConfigError, InputError
from ..models.hydro.qtf import read_wamit_mean_drift
from ..models.hydro.wamit import read_wamit
from .deck import DeckFile, line_of, read_fast, read_matrix, resolve

__all__ = ["hydrodyn"]


def hydrodyn(main: DeckFile, g: float, rho_w: float, depth: float, t, files: dict,
             warnings: list):
    """HydroDyn: the WAMIT database, the mean-drift coefficients of Newman's slow drift when
    second-order forces are on, the additional loads: ``(hd, database, drift or None)``."""
    hd = read_fast(main.file("HydroFile"), "HydroDyn")
    files["HydroDyn"] = str(hd.path)
    hdn, p = hd.path.name, "platform"
    if int(hd.number("PotMod")) != 1:
        raise InputError(hd.where("PotMod"), hd["PotMod"], "1 (WAMIT potential flow)")
    if int(hd.number("NBody", 1)) != 1:
        raise InputError(hd.where("NBody"), hd["NBody"], "1", "a multi-body HydroDyn is not "
                         "modelled: the platform is one rigid body")
    for key in ("PtfmRefxt", "PtfmRefyt", "PtfmRefzt", "PtfmRefztRot"):
        if abs(hd.number(key, 0.0)) > 1e-9:
            raise InputError(hd.where(key), hd[key], "0 (the WAMIT body at the reference point)")
    drift_src = None
    for key in ("NewmanApp", "DiffQTF", "MnDrift"):
        v = int(hd.number(key, 0))
        if v == 12 and drift_src is None:
            drift_src = key
            if key != "NewmanApp":
                warnings.append(f"{hd.where(key)} = 12: fowtfd's plant takes the slow drift by "
                                "Newman's approximation from the .12d file's diagonal"
                                + (" (the full QTF is not used)" if key == "DiffQTF" else
                                   " (slowly varying, not only the mean)"))
        elif v != 0:
            warnings.append(f"{hd.where(key)} = {v}: only WAMIT file 12 (.12d) is read for "
                            "second-order forces; this one is left out")
    if int(hd.number("SumQTF", 0)) != 0:
        warnings.append(f"{hd.where('SumQTF')}: sum-frequency forces are not modelled")
    if int(hd.number("NMembers", 0)) > 0:
        warnings.append(f"{hd.where('NMembers')} = {int(hd.number('NMembers'))}: HydroDyn's "
                        "strip-theory members (Morison drag) are not imported")
    ulen = hd.number("WAMITULEN", 1.0, lo=1e-9)
    rho_h = hd.number("WtrDens", rho_w)
    depth_h = hd.number("WtrDpth", depth)
    heading = hd.number("WaveDir", 0.0)
    pot = resolve(hd, "PotFile", str(hd["PotFile"]).strip('"') + ".1")
    base = pot.with_suffix("")
    for suf in (".3", ".hst"):
        resolve(hd, "PotFile", str(base) + suf)
    try:
        db = read_wamit(base, rho=rho_h, g=g, water_depth=depth_h, ulen=ulen,
                        wave_heading_deg=heading)
    except ConfigError as exc:
        raise InputError(f"{hd.where('PotFile')}", str(base), f"readable WAMIT files ({exc})") \
            from None
    vol = hd.number("PtfmVol0", lo=0.0)
    cob = (hd.number("PtfmCOBxt", 0.0), hd.number("PtfmCOByt", 0.0), float("nan"))
    db = dataclasses.replace(db, displaced_volume_m3=vol, center_of_buoyancy=cob,
                             waterplane_area_m2=float(db.hydrostatic_stiffness[2, 2]
                                                      / (rho_h * g)),
                             metadata={**db.metadata, "source": f"WAMIT {base.name}.1/.3/.hst "
                                       f"via {hdn} PotFile, WAMITULEN {ulen}, WaveDir {heading}",
                                       "PtfmVol0": vol,
                                       # fewer states than the deck's own .ss/.ssexctn at a
                                       # better fit (docs/identify_compact.md)
                                       "identification": "compact"})
    files["WAMIT"] = str(base) + ".1/.3/.hst"
    drift = None
    if drift_src is not None:
        qtf = resolve(hd, "PotFile", str(hd["PotFile"]).strip('"') + ".12d")
        drift = (read_wamit_mean_drift(qtf, rho=rho_h, g=g, ulen=ulen, heading_deg=heading),
                 f"{qtf} diagonal, heading {heading} deg")
        files["WAMIT QTF"] = str(qtf)
        t.set("plant", "second_order", "newman", f"{hdn} {drift_src} = 12: Newman's "
              "approximation from the mean-drift coefficients")
        t.set("plant", "mean_drift_file", "mean_drift.csv", f"WAMIT {qtf.name}: rows PER_i = "
              f"PER_j at heading {heading} deg (the QTF's diagonal), x rho g ULEN^m")
    t.set(p, "displacement_m3", vol, f"{hdn} PtfmVol0")
    t.set(p, "hydro_database_file", "hydro.h5", f"{hdn} PotFile (WAMIT .1, .3 at WaveDir = "
          f"{heading} deg, .hst; WAMITULEN = {ulen})")
    f0 = read_matrix(hd.path, "AddF0", 6)
    t.set(p, "additional_preload", [r[0] for r in f0], f"{hdn} AddF0")
    for key, label in (("additional_stiffness", "AddCLin"),
                       ("additional_linear_damping", "AddBLin"),
                       ("additional_quadratic_damping", "AddBQuad")):
        m = read_matrix(hd.path, label, 6)
        if any(len(r) < 6 for r in m):
            raise InputError(f"{hdn}:{line_of(hd.path, label)} {label}", None, "six rows of six")
        t.set(p, key, [list(r[:6]) for r in m], f"{hdn} {label}")
        if label == "AddBQuad" and any(x != 0.0 for r in m for x in r[:6]):
            t.set("linearize", "drag_linearization", "stochastic", f"{hdn} AddBQuad is nonzero: "
                  "the linear model gets its equivalent linear damping (Borgman, for the "
                  "[linearize] sea state; fowtfd.linearize.drag), which the exact "
                  "linearization at rest drops")
    return hd, db, drift
