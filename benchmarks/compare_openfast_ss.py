"""fowtfd's identified radiation and excitation models against OpenFAST's own (the IEA 15 MW /
VolturnUS-S deck's ``.ss``: SS_Fitting FDI, 60 states; ``.ssexctn``: 38 states, t_c = 12 s), fit
quality computed the same way for both: ``R^2 = 1 - sum|Y - Y_hat|^2 / sum|Y - mean Y|^2`` of the
complex frequency response over the WAMIT grid (100 frequencies, 0.05-5 rad/s), ``Y = K_ij(jw)``
for every pair fowtfd's identification keeps and ``Y = X_d(w)`` for surge, heave, pitch.

Conventions of OpenFAST's files, measured here (the files do not state them): the ``.ss`` output
is the radiation *force*, ``-mu`` (its response matches ``-K``; ``+K`` gives R^2 < 0); the
``.ssexctn`` response times ``e^{jw t_c}`` matches ``X`` in heave and ``-X`` in surge and pitch
(the x-mirrored heading).

Both radiation models are judged against the same kernel, ``K = B + jw (A - A_inf)`` with the
WAMIT file's own infinite-frequency added mass (HydroDyn's, and the one SS_Fitting fitted to;
fowtfd's compact fit makes no ``A_inf`` correction); ``K_all`` is the ``R^2`` of all 36 entries
together (the pairs below the coupling threshold, which fowtfd models as zero, included).  Each
excitation model is judged with its own delay (its input is the elevation that far ahead);
``equal_delay`` is fowtfd's fit at the deck's 12 s; ``wave_band_error`` the largest error over
0.3-1.5 rad/s relative to the largest ``|X|`` there.  ``--method`` (default ``compact``, the one
the importer asks for) selects fowtfd's identification.  Prints one JSON object.

    PYTHONPATH=. python benchmarks/compare_openfast_ss.py [--method compact|default] [BASE]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from fowtfd.identify import METHODS, identification_for
from fowtfd.identify.compact import fit_excitation_compact
from fowtfd.identify.radiation import retardation_frf, significant_pairs
from fowtfd.identify.vectfit import r2_complex
from fowtfd.importers.openfast_ss import read_ss_excitation, read_ss_radiation
from fowtfd.models.hydro.wamit import read_wamit

DOF = ("surge", "sway", "heave", "roll", "pitch", "yaw")
BASE = Path("/work/shared/data/iea15mw-umainesemi/OpenFAST/IEA-15-240-RWT-UMaineSemi/HydroData/"
            "IEA-15-240-RWT-UMaineSemi")


def main(base: Path, method: str = "compact") -> dict:
    t0 = time.perf_counter()
    tests = Path(__file__).parent.parent / "tests/data/iea15mw/OpenFAST/IEA-15-240-RWT-UMaineSemi"
    wamit = tests / "HydroData" / "IEA-15-240-RWT-UMaineSemi"      # the .3 at heading 0
    db = read_wamit(wamit, rho=1025.0, g=9.81, water_depth=200.0)   # the deck's HydroDyn
    ident = identification_for(db, method=method)
    of_r, of_e = read_ss_radiation(base.with_suffix(".ss")), read_ss_excitation(
        base.with_suffix(".ssexctn"))
    w = db.omega
    K = retardation_frf(db)
    ours = ident.radiation.frequency_response(w)
    theirs = -of_r.frequency_response(w)
    pairs = {}
    for (i, j) in sorted(significant_pairs(K)):       # the pairs fowtfd's fit keeps
        pairs[f"K{i + 1}{j + 1}"] = {"fowtfd": r2_complex(K[:, i, j], ours[:, i, j]),
                                     "openfast": r2_complex(K[:, i, j], theirs[:, i, j])}
    allp = [(i, j) for i in range(6) for j in range(6)]
    pairs["K_all"] = {who: r2_complex(np.concatenate([K[:, i, j] for i, j in allp]),
                                      np.concatenate([H[:, i, j] for i, j in allp]))
                      for who, H in (("fowtfd", ours), ("openfast", theirs))}
    X = db.excitation
    xo = ident.excitation.frequency_response(w)
    xt = of_e.frequency_response(w)[:, :, 0] * np.array([-1, 1, 1, 1, -1, 1])[None, :]
    exc = {DOF[d]: {"fowtfd": r2_complex(X[:, d], xo[:, d]),
                    "openfast": r2_complex(X[:, d], xt[:, d])} for d in (0, 2, 4)}
    band = (w >= 0.3) & (w <= 1.5)         # the wave band: max |X - X_hat| / max |X| there
    band_err = {DOF[d]: {who: float(np.abs(X[band, d] - H[band, d]).max()
                                    / np.abs(X[band, d]).max())
                         for who, H in (("fowtfd", xo), ("openfast", xt))} for d in (0, 2, 4)}
    eq = fit_excitation_compact(db, target_r2=METHODS["compact"][1],
                                delay_s=of_e.time_offset_s)
    xq = eq.frequency_response(w)
    equal = {"delay_s": eq.delay_s, "states": eq.states,
             "r2": {DOF[d]: r2_complex(X[:, d], xq[:, d]) for d in (0, 2, 4)}}
    worst = lambda tab, who: min(v[who] for k, v in tab.items() if k != "K_all")  # noqa: E731
    return {"benchmark": "compare_openfast_ss", "method": method,
            "hydro_fingerprint": db.fingerprint(),
            "radiation": {"states": {"fowtfd": ident.radiation.states,
                                     "openfast": of_r.states},
                          "r2_min": {"fowtfd": worst(pairs, "fowtfd"),
                                     "openfast": worst(pairs, "openfast")},
                          "pairs": pairs},
            "excitation": {"states": {"fowtfd": ident.excitation.states,
                                      "openfast": of_e.states},
                           "delay_s": {"fowtfd": ident.excitation.delay_s,
                                       "openfast": of_e.time_offset_s},
                           "r2_min": {"fowtfd": worst(exc, "fowtfd"),
                                      "openfast": worst(exc, "openfast")},
                           "dofs": exc, "wave_band_error_0.3_1.5": band_err,
                           "equal_delay": equal},
            "seconds": time.perf_counter() - t0}


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("base", nargs="?", default=str(BASE), help="the deck's .ss/.ssexctn root")
    ap.add_argument("--method", choices=sorted(METHODS), default="compact")
    a = ap.parse_args()
    print(json.dumps(main(Path(a.base), a.method)))
