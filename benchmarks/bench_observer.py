"""Benchmark: one observer step in the generated C (ns and instructions per step) against the
arithmetic it needs, n (n + m + p) multiply-adds, and the best numpy step (one fused
matrix-vector product); codegen and compile time.

Prints one JSON object.  Run: ``.venv/bin/python benchmarks/bench_observer.py``.
Instructions are counted by valgrind's callgrind (stable on a noisy machine) when installed.
"""

import json
import os
import platform
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from _callgrind import instructions_per_call
from fowtfd.config import load_config
from fowtfd.linearize import linearize
from fowtfd.observer import design_observer
from fowtfd.observer.codegen import generate

HARNESS = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "fowtfd_observer.h"
int main(int argc, char **argv) {
    long n = argc > 1 ? atol(argv[1]) : 100000, k;
    fowtfd_observer_t s;
    fowtfd_real u[FOWTFD_OBSERVER_NU] = {0}, y[FOWTFD_OBSERVER_NY] = {0}, yh[FOWTFD_OBSERVER_NY],
                z[FOWTFD_OBSERVER_NY], d, acc = 0;
    int alarm;
    clock_t t0;
    fowtfd_observer_init(&s);
    t0 = clock();
    for (k = 0; k < n; ++k) {
        u[0] = 0.2 + 1e-4 * (k % 7); y[1] = 68.0 + 1e-3 * (k % 5);
        fowtfd_observer_step(&s, u, y, yh, z, &d, &alarm);
        acc += yh[0];
    }
    printf("%.6g %.17g\n", (double)(clock() - t0) / CLOCKS_PER_SEC / n * 1e9, (double)acc);
    return 0;
}
"""


def main():
    lin = linearize(load_config(), 16.0)
    obs = design_observer(lin)
    n, m, p = obs.n, obs.B.shape[1], obs.C.shape[0]
    work = Path(tempfile.mkdtemp(prefix="fowtfd_obs_bench_"))
    t0 = time.perf_counter()
    generate(obs, work)
    (work / "bench.c").write_text(HARNESS)
    cmd = ["gcc", "-std=c99", "-O2", "-o", str(work / "bench"), str(work / "bench.c"),
           str(work / "fowtfd_observer.c"), "-lm"]
    subprocess.run(cmd, check=True, cwd=work)
    t_build = time.perf_counter() - t0
    ns = min(float(subprocess.run([str(work / "bench"), "200000"], capture_output=True,
                                  text=True, check=True).stdout.split()[0]) for _ in range(3))
    instr = instructions_per_call(work / "bench", "fowtfd_observer_step", 2000, work / "cg.out")
    # the best numpy step: one fused product [A - LC, B, L] @ [x; u; y]
    M = np.hstack([obs.A - obs.L @ obs.C, obs.B, obs.L])
    v = np.zeros(n + m + p)
    best = np.inf
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(20000):
            v[:n] = M @ v
        best = min(best, (time.perf_counter() - t) / 20000)
    macs = n * (n + m + p)
    print(json.dumps({
        "benchmark": "observer_step", "states": n, "inputs": m, "outputs": p,
        "multiply_adds": macs, "c_ns_per_step": ns,
        "c_instructions_per_step": instr,
        "instructions_per_multiply_add": None if instr is None else instr / macs,
        "numpy_fused_ns_per_step": best * 1e9,
        "codegen_and_compile_seconds": t_build, "target_codegen_compile_s": 10.0,
        "target_instructions": 2 * macs,
        "machine": platform.processor() or platform.machine(), "cpus": os.cpu_count()}))
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
