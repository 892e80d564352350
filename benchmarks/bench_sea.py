"""Benchmark: the plant with a short-crested, two-peaked sea (issue 28), and the platform's
response to the wave heading.

Speed: the paper's case (16 m/s, JONSWAP Hs 2.66 m, Tp 7.42 s, 1600 s at 0.1 s output) with the
wind sea spread over ``--directions`` (10) cos-2s bins (s = 10) and a swell (Hs 1.5 m, Tp 14 s,
heading 60 deg, s = 25, as many bins): its wave loads (synthesis and the per-DOF inverse FFTs)
and its runs, against the long-crested default sea on the same compiled plant (target: >= 800x
real time, issue 28).

Response: the same wind with long-crested waves travelling to 0, 30, 60 and 90 deg: the std of
each DOF (after 200 s).  The check of the wave-band response against the database's RAO is
tests/test_sea_directional.py's (the parked plant without drag).  ``--table`` (default: the
shipped heading table) gives another excitation heading table.

Prints one JSON object.  Run: ``PYTHONPATH=$PWD nice -n 15 .venv/bin/python
benchmarks/bench_sea.py``.
"""

import argparse
import dataclasses
import json
import os
import platform
import time

import numpy as np

from fowtfd.config import SeaConfig, load_config
from fowtfd.models.simulate import Plant

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def _with_sea(plant, sea):
    p = object.__new__(type(plant))
    p.__dict__.update(plant.__dict__)
    p.config = dataclasses.replace(plant.config, sea=sea)
    return p


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--directions", type=int, default=10)
    ap.add_argument("--duration", type=float, default=1600.0)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--table", default="", help="[sea] excitation_headings_file")
    a = ap.parse_args()
    cfg = load_config()
    plant = Plant(cfg)
    sea = SeaConfig(directions=a.directions, spreading_exponent=10.0, swell_hs_m=1.5,
                    swell_tp_s=14.0, swell_heading_deg=60.0, swell_spreading_exponent=25.0,
                    excitation_headings_file=a.table)
    spread = _with_sea(plant, sea)
    spread.run(wind=16.0, duration_s=100.0, hs=2.66, tp=7.42, seed=99)  # table read once
    n_fine = 2 * plant.ns * round(a.duration / plant.dt) + 1
    t0 = time.perf_counter()
    waves, _, _ = spread._wave_loads(None, None, n_fine, 2.66, 7.42, 3.3, 0, a.duration + 300)
    loads_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    plant._wave_loads(None, None, n_fine, 2.66, 7.42, 3.3, 0, a.duration + 300)
    loads_default_s = time.perf_counter() - t0
    runs, runs_default, cpu, cpu_default = [], [], [], []
    for seed in range(a.seeds):        # wall (SimulationResult.seconds) and this process's CPU
        c0 = time.process_time()
        runs.append(spread.run(wind=16.0, duration_s=a.duration, hs=2.66, tp=7.42,
                               seed=seed).seconds)
        c1 = time.process_time()
        runs_default.append(plant.run(wind=16.0, duration_s=a.duration, hs=2.66, tp=7.42,
                                      seed=seed).seconds)
        cpu += [c1 - c0]
        cpu_default += [time.process_time() - c1]
    response = {}
    for beta in (0.0, 30.0, 60.0, 90.0):
        r = _with_sea(plant, SeaConfig(heading_deg=beta, excitation_headings_file=a.table)).run(
            wind=16.0, duration_s=a.duration, hs=2.66, tp=7.42, seed=0)
        sel = r.time >= 200.0
        response[f"{beta:g}"] = {k: float(np.std(r.outputs[k][sel])) for k in DOFS}
    print(json.dumps({
        "benchmark": "plant_directional_sea",
        "simulated_s": a.duration, "directions": a.directions, "components": len(waves.omega),
        "sea": dataclasses.asdict(sea), "table": a.table or "shipped",
        "wave_loads_seconds": loads_s, "wave_loads_default_seconds": loads_default_s,
        "run_seconds": runs, "realtime_factor_best": a.duration / min(runs),
        "run_seconds_default_sea": runs_default,
        "realtime_factor_best_default_sea": a.duration / min(runs_default),
        "run_cpu_seconds": cpu, "realtime_factor_cpu_best": a.duration / min(cpu),
        "run_cpu_seconds_default_sea": cpu_default,
        "realtime_factor_cpu_best_default_sea": a.duration / min(cpu_default),
        "target_realtime_factor": 800.0,
        "response_std_by_heading_deg": response,
        "machine": platform.processor() or platform.machine(), "cpus": os.cpu_count(),
        "load_average": os.getloadavg()}))


if __name__ == "__main__":
    main()
