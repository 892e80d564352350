"""The IEA 15 MW rotor's in-plane load table for a yawed wind (issue 28), committed for the tests.

``fowtfd.models.rotor.yawload.yaw_load_table`` of the AeroDyn blade of the committed deck
(tests/data/iea15mw_v4, ``fowtfd.importers.openfast.deck_blade``) on the module's default grid,
with AeroDyn's air density (the deck's ``AirDens``, as ``fowtfd import openfast`` builds the
rotor table): written to ``tests/data/iea15mw_v4_yaw_loads.h5`` (datasets ``yaw_tsr``,
``yaw_pitch_rad``, ``yaw_sin2_skew``, ``yaw_loads``, as in a rotor table): the frozen wake with
Pitt and Peters' skew (the deck's ``DBEMT_Mod = 2``, ``Skew_Mod = 1``), the blades deflected by
their mean loads (the deck's first flap mode, ElastoDyn ``BldFl1Sh``) and, under ``/rigid/``,
the rigid blades.

    PYTHONPATH=$PWD python benchmarks/yaw_loads_table.py      # about 6 min on one core
"""

from __future__ import annotations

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
    yaw_load_table,
)

REPO = Path(__file__).resolve().parents[1]
DECK = REPO / "tests/data/iea15mw_v4/IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi.fst"
OUT = REPO / "tests/data/iea15mw_v4_yaw_loads.h5"
AIR_DENSITY = 1.225  # IEA-15-240-RWT-UMaineSemi.fst AirDens
AZIMUTHS = 8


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
    variants = {"": {"modes": modes}, "rigid": {}}
    for name, kw in variants.items():
        t0 = time.perf_counter()
        tabs[name] = yaw_load_table(blade, YAW_TSR, YAW_PITCH_RAD, YAW_SIN2_SKEW, skew=True,
                                    frozen=True, azimuths=AZIMUTHS, settings=s,
                                    log=lambda m: print(m, file=sys.stderr, flush=True), **kw)
        print(f"{name or 'deflected'}: {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    with atomic_path(OUT) as tmp, h5py.File(tmp, "w") as f:
        for g, name in ((f, ""), (f.create_group("rigid"), "rigid")):
            dataset(g, "yaw_tsr", YAW_TSR, units="1", description="tip-speed ratios")
            dataset(g, "yaw_pitch_rad", YAW_PITCH_RAD, units="rad", description="blade pitch")
            dataset(g, "yaw_sin2_skew", YAW_SIN2_SKEW, units="1",
                    description="squared sine of the wind's skew from the shaft")
            dataset(g, "yaw_loads", np.asarray(tabs[name]), units="1",
                    description="cf_par, cf_perp, cm_par, cm_perp per sine of the skew "
                    "(fowtfd.models.rotor.yawload.yaw_load_table)")
            g.attrs["blades"] = ("rigid" if name else "deflected by their mean loads (first "
                                 "flap mode, fowtfd.models.rotor.yawload.deflected_blade)")
        f.attrs.update({"deck": str(DECK.relative_to(REPO)), "azimuths": AZIMUTHS,
                        "air_density_kg_m3": AIR_DENSITY, **provenance()})
    print(OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
