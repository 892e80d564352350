"""The IEA 15 MW rotor's in-plane load table for a yawed wind (issue 28), committed for the tests.

``fowtfd.models.rotor.yawload.yaw_load_table`` of the AeroDyn blade of the committed deck
(tests/data/iea15mw_v4, ``fowtfd.importers.openfast.deck_blade``) on the module's default grid,
with AeroDyn's air density (the deck's ``AirDens``, as ``fowtfd import openfast`` builds the
rotor table): written to ``tests/data/iea15mw_v4_yaw_loads.h5`` (datasets ``yaw_tsr``,
``yaw_pitch_rad``, ``yaw_sin2_skew``, ``yaw_loads``, as in a rotor table): the quasi-steady
induction with Pitt and Peters' skew (the deck's ``Skew_Mod = 1``; quasi-steady: the BEM's rigid
rotor is AeroDyn's with DBEMT_Mod and UA_Mod 0 and no tower influence to 1 %, OpenFAST case
st12_wd30_loads_qs; the frozen wake put 2.9 MN m more yaw moment on it), the flexible blades
quasi-static at each azimuth (the deck's first flap mode, ElastoDyn ``BldFl1Sh``: deflection and
flap velocity, ``hub_loads(modes=...)``; each tip-speed ratio at the rated rotor speed, the
wind ``Omega R / tsr``: their deflection is dimensional) and, under ``/rigid/``, the rigid
blades; ``yaw_shear_loads``: the power-law shear's (0.14 about 150 m) in-plane loads on the
aligned rotor with the flexible blades, per unit exponent.

    PYTHONPATH=$PWD python benchmarks/yaw_loads_table.py      # about 8 min on one core
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import h5py
import numpy as np

from fowtfd.config import load_config
from fowtfd.importers.openfast import deck_blade, import_openfast
from fowtfd.io import atomic_path, dataset, provenance
from fowtfd.models.blades import blade_modes
from fowtfd.models.rotor.bem import BEMSettings
from fowtfd.models.rotor.yawload import (
    YAW_PITCH_RAD,
    YAW_SIN2_SKEW,
    YAW_TSR,
    shear_load_table,
    yaw_load_table,
)

REPO = Path(__file__).resolve().parents[1]
DECK = REPO / "tests/data/iea15mw_v4/IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi.fst"
OUT = REPO / "tests/data/iea15mw_v4_yaw_loads.h5"
AIR_DENSITY = 1.225  # IEA-15-240-RWT-UMaineSemi.fst AirDens
AZIMUTHS = 8
SHEAR, HUB_HEIGHT = 0.14, 150.0  # the reference runs' PLexp (IEC 61400-3) and hub height
RATED = 0.79168  # rad/s: the deck's DISCON.IN PC_RefSpd (the flexible blades' table, each tsr at it)


def deck_modes(work: Path):
    """The deck's first flap mode (ElastoDyn BldFl1Sh, its blade properties) as fowtfd imports
    it: ``fowtfd import openfast`` into ``work`` with ``[blades] flap_modes = 1``."""
    import dataclasses

    import_openfast(DECK, work, identify=False)
    cfg = load_config(work / "fowtfd.toml")
    return blade_modes(dataclasses.replace(cfg, blades=dataclasses.replace(cfg.blades,
                                                                          flap_modes=1)))


def main() -> int:
    import tempfile

    blade = deck_blade(DECK)
    with tempfile.TemporaryDirectory() as tmp:
        modes = deck_modes(Path(tmp))
    s = BEMSettings(air_density_kg_m3=AIR_DENSITY)
    tabs = {}
    fallback: list = []
    variants = {"": {"modes": modes, "rigid_nodes": fallback, "rotor_speed_rad_s": RATED},
                "rigid": {}}
    for name, kw in variants.items():
        t0 = time.perf_counter()
        tabs[name] = yaw_load_table(blade, YAW_TSR, YAW_PITCH_RAD, YAW_SIN2_SKEW, skew=True,
                                    frozen=False, azimuths=AZIMUTHS, settings=s,
                                    log=lambda m: print(m, file=sys.stderr, flush=True), **kw)
        print(f"{name or 'deflected'}: {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    t0 = time.perf_counter()
    shear = shear_load_table(blade, YAW_TSR, YAW_PITCH_RAD, hub_height_m=HUB_HEIGHT,
                             shear_exponent=SHEAR, modes=modes, rotor_speed_rad_s=RATED,
                             azimuths=AZIMUTHS, settings=s,
                             log=lambda m: print(m, file=sys.stderr, flush=True))
    print(f"shear: {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    with atomic_path(OUT) as tmp, h5py.File(tmp, "w") as f:
        dataset(f, "yaw_shear_loads", shear, units="1", description="the shear's in-plane loads "
                "per unit exponent, the flexible blades (fowtfd.models.rotor.yawload."
                "shear_load_table)")
        f.attrs.update({"shear_exponent": SHEAR, "hub_height_m": HUB_HEIGHT})
        for g, name in ((f, ""), (f.create_group("rigid"), "rigid")):
            dataset(g, "yaw_tsr", YAW_TSR, units="1", description="tip-speed ratios")
            dataset(g, "yaw_pitch_rad", YAW_PITCH_RAD, units="rad", description="blade pitch")
            dataset(g, "yaw_sin2_skew", YAW_SIN2_SKEW, units="1",
                    description="squared sine of the wind's skew from the shaft")
            dataset(g, "yaw_loads", np.asarray(tabs[name]), units="1",
                    description="cf_par, cf_perp, cm_par, cm_perp per sine of the skew "
                    "(fowtfd.models.rotor.yawload.yaw_load_table)")
            if not name:
                g.attrs["rigid_nodes"] = json.dumps(fallback)   # (tsr, pitch, skew) indices
                g.attrs["rotor_speed_rad_s"] = RATED
            g.attrs["blades"] = ("rigid" if name else "flexible, quasi-static at each azimuth "
                                 "(first flap mode: deflection and flap velocity, "
                                 "fowtfd.models.rotor.yawload.hub_loads)")
        f.attrs.update({"deck": str(DECK.relative_to(REPO)), "azimuths": AZIMUTHS,
                        "air_density_kg_m3": AIR_DENSITY, **provenance()})
    print(OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
