"""Benchmark: the paper's case on the compiled plant (16 m/s, JONSWAP Hs 2.66 m, Tp 7.42 s,
1600 s at 0.1 s output), compilation reported separately from the runs.

Prints one JSON object.  Run: ``.venv/bin/python benchmarks/bench_plant.py``.  Forces a fresh
compile in a temporary cache so that ``compile_seconds`` is the real cost.
"""

import json
import os
import platform
import tempfile
import time

os.environ["FOWTFD_CACHE"] = tempfile.mkdtemp(prefix="fowtfd_bench_")

from fowtfd.config import load_config  # noqa: E402
from fowtfd.models.mooring import parse_fault  # noqa: E402
from fowtfd.models.simulate import Plant  # noqa: E402


def main():
    cfg = load_config()
    t0 = time.perf_counter()
    plant = Plant(cfg)
    compile_s = time.perf_counter() - t0
    runs = []
    for seed in range(3):
        r = plant.run(wind=16.0, duration_s=1600.0, hs=2.66, tp=7.42, seed=seed)
        runs.append(r.seconds)
    fault = plant.run(wind=16.0, duration_s=1600.0, hs=2.66, tp=7.42, seed=0,
                      faults=(parse_fault("1:fairlead@1500"),))
    best = min(runs)
    print(json.dumps({
        "benchmark": "plant_paper_case",
        "simulated_s": 1600.0, "output_step_s": plant.dt, "substeps": plant.ns,
        "radiation_taps": plant.n_hist + 1,
        "compile_seconds": compile_s,
        "run_seconds": runs, "best_run_seconds": best,
        "realtime_factor_best": 1600.0 / best,
        "microseconds_per_output_step": best / 16000 * 1e6,
        "fairlead_fault_run_seconds": fault.seconds, "fairlead_fault_status": fault.status,
        "target_seconds": 2.0,
        "machine": platform.processor() or platform.machine(), "cpus": os.cpu_count()}))


if __name__ == "__main__":
    main()
