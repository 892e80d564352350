"""Benchmark: one operating point plus exact linearization, and the 43-point wind sweep.

Prints one JSON object.  Run: ``.venv/bin/python benchmarks/bench_linearize.py``.  The first call
builds the CasADi model and its Jacobian Function (and, on a fresh cache, identifies the
hydrodynamics); later calls reuse them, as a user's script or sweep does.
"""

import json
import os
import platform
import time

import numpy as np

from fowtfd.config import load_config
from fowtfd.identify import identification_for
from fowtfd.linearize import linearize, sweep
from fowtfd.models.hydro.database import load_database


def main():
    cfg = load_config()
    db = load_database()
    t0 = time.perf_counter()
    ident = identification_for(db)
    t_ident = time.perf_counter() - t0
    t0 = time.perf_counter()
    lin = linearize(cfg, 16.0, ident=ident, db=db)
    t_first = time.perf_counter() - t0
    times = []
    for u in (16.0, 14.0, 20.0, 8.0, 24.0):
        t0 = time.perf_counter()
        linearize(cfg, u, ident=ident, db=db)
        times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    res = sweep(cfg, np.arange(4.0, 25.01, 0.5), ident=ident, db=db)
    t_sweep = time.perf_counter() - t0
    print(json.dumps({
        "benchmark": "linearize", "states": lin.n_states,
        "identification_seconds_cached_or_fresh": t_ident,
        "first_linearization_seconds_incl_model_build": t_first,
        "linearization_seconds": times, "best_linearization_seconds": min(times),
        "sweep_points": len(res.models), "sweep_seconds": t_sweep,
        "sweep_failures": len(res.failures), "targets": {"point_s": 1.0, "sweep_43_s": 10.0},
        "machine": platform.processor() or platform.machine(), "cpus": os.cpu_count()}))


if __name__ == "__main__":
    main()
