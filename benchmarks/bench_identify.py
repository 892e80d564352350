"""Benchmark: radiation and excitation identification on the shipped TripleSpar database.

Prints one JSON object.  Run: ``.venv/bin/python benchmarks/bench_identify.py [FILE.h5]``.
"""

import json
import sys
import time

from fowtfd.identify import fit_excitation, fit_radiation
from fowtfd.models.hydro.database import load_database


def main():
    db = load_database(sys.argv[1] if len(sys.argv) > 1 else None)
    t0 = time.perf_counter()
    rad = fit_radiation(db)
    t1 = time.perf_counter()
    exc = fit_excitation(db, target_r2=0.995)        # the default of fowtfd.identify.identify
    t2 = time.perf_counter()
    print(json.dumps({
        "benchmark": "identification", "n_frequencies": db.n_frequencies,
        "radiation_s": t1 - t0, "excitation_s": t2 - t1, "total_s": t2 - t0,
        "radiation_states": rad.states, "radiation_passive": rad.passive,
        "radiation_r2": {f"{i + 1}{j + 1}": rad.pair_r2.get((i, j), f.r2)
                         for (i, j), f in rad.fits.items()},
        "radiation_states_before_reduction": rad.fitted_states,
        "excitation_states": exc.states, "excitation_delay_s": exc.delay_s,
        "excitation_r2": exc.fit_r2}, indent=2))


if __name__ == "__main__":
    main()
