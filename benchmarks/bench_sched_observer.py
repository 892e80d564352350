"""Benchmark: one step of the generated scheduled, wind-estimating observer with its CUSUM (the
library ``fowtfd study turbulence`` checks), in instructions (valgrind's callgrind, stable on a
noisy machine) and ns per step, against its multiply-adds: two fused products of
``n x (n + m + p)`` (the two grid points it interpolates between), ``C dx`` and the interpolations;
with the nonlinear prediction (the default) also the residual's products (``Acs``, ``Bcs``,
``Gam``, the hydrodynamic loads) and, counted apart, the structural model's CasADi C
(``casadi_f0``: the BEM rotor, the rigid body, three implicit catenaries by Newton).  Each build
is split into the linear part (the interpolated products, the residual's products, the CUSUM:
everything but the structural model) and the nonlinear structural model (CasADi's functions
and the libm they call).  Builds: ``-O2`` and ``-O3 -march=native`` in double (callgrind cannot
decode the AVX-512 of this machine's native code, so that one is only timed and ``-O3
-march=haswell``, AVX2, is counted instead), ``-O2`` in float32 (``float32=True``: the
Cortex-M4F's library; its CasADi part is float too, and its catenary Newton iterations run to
their limit of 50 because the tolerance 1e-13 is below float's resolution) and ``-O2
-DFOWTFD_SCALAR`` in float32 (the loops the M4 runs).

Prints one JSON object.  Run: ``.venv/bin/python benchmarks/bench_sched_observer.py``.
"""

import json
import os
import platform
import tempfile
import time
from pathlib import Path

from _callgrind import build_and_measure, self_instructions
from fowtfd.config import load_config
from fowtfd.fd.cusum import CusumParams
from fowtfd.targets.scheduled_c import generate_scheduled
from fowtfd.observer.scheduled import design_scheduled_observer

HARNESS = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "fowtfd_sched.h"
int main(int argc, char **argv) {
    long n = argc > 1 ? atol(argv[1]) : 100000, k;
    fowtfd_sched_state s;
    fowtfd_sched_real u[FOWTFD_SCHED_NU] = {@U0@}, y[FOWTFD_SCHED_NY] = {@Y0@};
    fowtfd_sched_real yh[FOWTFD_SCHED_NY], z[FOWTFD_SCHED_NY], d2, w, g;
    double acc = 0;
    int alarm;
    clock_t t0;
    fowtfd_sched_init(&s, 16.0);
    t0 = clock();
    for (k = 0; k < n; ++k) {
        u[2] = (fowtfd_sched_real)(0.5 * ((k % 70) - 35) / 35.0);
        y[1] = (fowtfd_sched_real)(@Y1@ + 1e-3 * (k % 5));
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
    # the 16 m/s operating point with a wave-like preview: innovations of the healthy size, so
    # that the nonlinear term is evaluated at every step (as in operation)
    j = int(list(sobs.winds).index(16.0))
    u0, y0 = sobs.u_op[j], sobs.y_op[j]
    harness = (HARNESS.replace("@U0@", ", ".join(repr(float(v)) for v in u0))
               .replace("@Y0@", ", ".join(repr(float(v)) for v in y0))
               .replace("@Y1@", repr(float(y0[1]))))
    res = {}
    for label, float32, flags, count in (
            ("O2", False, ["-O2"], True), ("O3_native", False, ["-O3", "-march=native"], False),
            ("O3_haswell", False, ["-O3", "-march=haswell"], True),
            ("O2_float32", True, ["-O2"], True),
            ("O2_float32_scalar", True, ["-O2", "-DFOWTFD_SCALAR"], True)):
        d = work / ("f32" if float32 else "f64")
        if not (d / "fowtfd_sched.c").exists():
            generate_scheduled(sobs, cus, d, float32=float32)
            (d / "bench.c").write_text(harness)
        ns, instr = build_and_measure(d, label, flags, (d / "bench.c", d / "fowtfd_sched.c"),
                                      "fowtfd_sched_step", 20000, count)
        if instr is None:          # valgrind cannot run some -march=native instructions
            res[label] = {"ns_per_step": ns, "instructions_per_step": None,
                          "note": "timed only: callgrind cannot run this machine's AVX-512 "
                                  "code; O3_haswell (AVX2) is its instruction count"}
            continue
        res[label] = {"ns_per_step": ns, "instructions_per_step": instr}
        if sobs.nonlinear:      # CasADi's functions (prefixed) and the libm they call
            nl = self_instructions(d / f"cg_{label}.out", ("fowtfd_sched_sf_", "libm.so"), 2000)
            res[label]["structural_model_instructions_per_step"] = nl
            res[label]["linear_part_instructions_per_step"] = instr - (nl or 0)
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
            "linear_part_instructions_per_multiply_add": {
            k: v["linear_part_instructions_per_step"] / macs for k, v in res.items()
            if v.get("linear_part_instructions_per_step")},
        "instructions_per_multiply_add_O2": (
            (res["O2"]["instructions_per_step"]
             - (res["O2"].get("structural_model_instructions_per_step") or 0)) / macs
            if res["O2"]["instructions_per_step"] else None),
        "library_bytes": (work / "f64" / "fowtfd_sched.c").stat().st_size,
        "design_seconds": t_design, "codegen_compile_seconds": t_build,
        "machine": platform.processor() or platform.machine(), "cpus": os.cpu_count()}))


if __name__ == "__main__":
    main()
