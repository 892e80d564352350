"""Benchmark: one step of the generated scheduled, wind-estimating observer with its CUSUM (the
library ``fowtfd study turbulence`` checks), in instructions (valgrind's callgrind, stable on a
noisy machine) and ns per step, against its multiply-adds: two fused products of
``n x (n + m + p)`` (the two grid points it interpolates between), ``C dx`` and the interpolations;
with the nonlinear prediction (the default) also the residual's products (``Acs``, ``Bcs``,
``Gam``, the hydrodynamic loads) and, counted apart, the structural model's CasADi C
(``casadi_f0``: the BEM rotor, the rigid body, three implicit catenaries by Newton).

Prints one JSON object.  Run: ``.venv/bin/python benchmarks/bench_sched_observer.py``.
"""

import json
import os
import platform
import subprocess
import tempfile
import time
from pathlib import Path

from _callgrind import instructions_per_call, self_instructions
from fowtfd.config import load_config
from fowtfd.fd.cusum import CusumParams
from fowtfd.observer.codegen_scheduled import generate_scheduled
from fowtfd.observer.scheduled import design_scheduled_observer

HARNESS = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "fowtfd_sched.h"
int main(int argc, char **argv) {
    long n = argc > 1 ? atol(argv[1]) : 100000, k;
    fowtfd_sched_state s;
    double u[FOWTFD_SCHED_NU] = {@U0@}, y[FOWTFD_SCHED_NY] = {@Y0@};
    double yh[FOWTFD_SCHED_NY], z[FOWTFD_SCHED_NY], d2, w, g, acc = 0;
    int alarm;
    clock_t t0;
    fowtfd_sched_init(&s, 16.0);
    t0 = clock();
    for (k = 0; k < n; ++k) {
        u[2] = 0.5 * ((k % 70) - 35) / 35.0; y[1] = @Y1@ + 1e-3 * (k % 5);
        fowtfd_sched_step(&s, u, y, yh, z, &d2, &w, &g, &alarm);
        acc += w;
    }
    printf("%.6g %.17g\n", (double)(clock() - t0) / CLOCKS_PER_SEC / n * 1e9, acc);
    return 0;
}
"""


def main():
    cfg = load_config()
    t0 = time.perf_counter()
    sobs = design_scheduled_observer(cfg, winds=range(8, 26))
    t_design = time.perf_counter() - t0
    cus = CusumParams(p=3, variance_ratio=4.0, threshold=25.0, target_mtbfa_s=3.15e7, beta=1.0,
                      u=10.0, rate_above_u_per_s=1e-3, healthy_seconds=1.0, excursions=1,
                      extrapolation_factor=1.0, max_healthy=0.0)
    work = Path(tempfile.mkdtemp(prefix="fowtfd_sched_bench_"))
    t0 = time.perf_counter()
    generate_scheduled(sobs, cus, work)
    # the 16 m/s operating point with a wave-like preview: innovations of the healthy size, so
    # that the nonlinear term is evaluated at every step (as in operation)
    j = int(list(sobs.winds).index(16.0))
    u0, y0 = sobs.u_op[j], sobs.y_op[j]
    (work / "bench.c").write_text(HARNESS.replace("@U0@", ", ".join(repr(float(v)) for v in u0))
                                  .replace("@Y0@", ", ".join(repr(float(v)) for v in y0))
                                  .replace("@Y1@", repr(float(y0[1]))))
    res = {}
    for label, flags in (("O2", ["-O2"]), ("O3_native", ["-O3", "-march=native"])):
        exe = work / f"bench_{label}"
        subprocess.run(["gcc", "-std=c99", *flags, "-o", str(exe), str(work / "bench.c"),
                        str(work / "fowtfd_sched.c"), "-lm"], check=True, cwd=work)
        ns = min(float(subprocess.run([str(exe), "100000"], capture_output=True, text=True,
                                      check=True).stdout.split()[0]) for _ in range(3))
        instr = instructions_per_call(exe, "fowtfd_sched_step", 2000, work / f"cg_{label}.out")
        if instr is None:          # valgrind cannot run some -march=native instructions
            res[label] = {"ns_per_step": ns, "instructions_per_step": None,
                          "note": "callgrind could not run this build"}
            continue
        res[label] = {"ns_per_step": ns, "instructions_per_step": instr}
        if sobs.nonlinear:      # CasADi's functions (prefixed) and the libm they call
            res[label]["structural_model_instructions_per_step"] = self_instructions(
                work / f"cg_{label}.out", ("fowtfd_sched_sf_", "libm.so"), 2000)
    t_build = time.perf_counter() - t0
    G, n, m = sobs.B.shape
    p = sobs.C.shape[0]
    macs = 2 * n * (n + m + p) + p * n + 2 * n + p * p
    if sobs.nonlinear:                     # Acs dx, Bcs du, Gam r at both points; the loads
        ns_, h = sobs.Gam.shape[2], sobs.hydro
        macs += 2 * ns_ * (n + m) + 2 * n * ns_ + 6 * (h["rad_C"].shape[1] + h["exc_C"].shape[1])
    print(json.dumps({
        "benchmark": "scheduled_observer_step", "grid_points": G, "states": n, "inputs": m,
        "outputs": p, "nonlinear_prediction": sobs.nonlinear,
        "multiply_adds_per_step": macs, **res,
        "instructions_per_multiply_add_O2": (
            (res["O2"]["instructions_per_step"]
             - (res["O2"].get("structural_model_instructions_per_step") or 0)) / macs
            if res["O2"]["instructions_per_step"] else None),
        "library_bytes": (work / "fowtfd_sched.c").stat().st_size,
        "design_seconds": t_design, "codegen_compile_seconds": t_build,
        "machine": platform.processor() or platform.machine(), "cpus": os.cpu_count()}))


if __name__ == "__main__":
    main()
