"""Benchmark: one step of the observer library that ``fowtfd codegen`` ships (the detector
calibrated and included, exactly the files the command writes) in instructions and ns, against
the arithmetic it needs, ``n (n + m + p)`` multiply-adds, and the best numpy step (one fused
matrix-vector product); codegen and compile time.

Builds: ``-O2`` (the Makefile's flags; instructions counted by valgrind's callgrind, stable on a
noisy machine), ``-O3 -march=native`` (timed; callgrind cannot decode the AVX-512 this machine's
native code uses, so its instructions are counted on ``-O3 -march=haswell``, AVX2, which valgrind
runs) and the float32 library at ``-O2``.  ``curve``: the same counts for the observer at other
orders (``[observer] states``: 30, 60 and the full model, 0 = no truncation; ``--curve`` to
choose, ``--curve ''`` for none), each beside numpy's fused product of its size.

Prints one JSON object.  Run: ``.venv/bin/python benchmarks/bench_observer.py``.
"""

import argparse
import contextlib
import io
import json
import os
import platform
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from _callgrind import build_and_measure
from fowtfd.cli import main as fowtfd_main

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


def _codegen(out: Path, *extra) -> dict:
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = fowtfd_main(["codegen", "--out", str(out), "--json", *extra])
    if rc != 0:
        raise SystemExit(f"fowtfd codegen failed: {buf.getvalue()}")
    return json.loads(buf.getvalue())


def _measure(work: Path, label: str, flags, count: bool = True) -> dict:
    ns, instr = build_and_measure(work, label, flags, (work / "bench.c", work / "fowtfd_observer.c"),
                                  "fowtfd_observer_step", 100000, count)
    return {"flags": " ".join(flags), "ns_per_step": ns, "instructions_per_step": instr}


def _numpy_fused_ns(n: int, width: int) -> float:
    """The best numpy step: one fused product [A - LC, B, L] @ [x; u; y] of the same size."""
    rng = np.random.default_rng(0)
    M = rng.normal(size=(n, width)) * 1e-2
    v = np.zeros(width)
    best = np.inf
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(20000):
            v[:n] = M @ v
        best = min(best, (time.perf_counter() - t) / 20000)
    return best * 1e9


def _curve_point(root: Path, states: int) -> dict:
    """The artifact at ``[observer] states = states`` (0: the full model): -O2 and -O3 AVX2
    counted, -O3 -march=native timed."""
    work = root / f"n{states}"
    work.mkdir(parents=True)
    cfg = work / "observer.toml"
    cfg.write_text(f"[observer]\nstates = {states}\n")
    js = _codegen(work, "--config", str(cfg))
    (work / "bench.c").write_text(HARNESS)
    n, m, p = js["states"], len(js["inputs"]), len(js["outputs"])
    macs = n * (n + m + p)
    row = {"config_states": states, "states": n, "multiply_adds": macs}
    for label, flags, count in (("O2", ["-O2"], True),
                                ("O3_haswell", ["-O3", "-march=haswell"], True),
                                ("O3_native", ["-O3", "-march=native"], False)):
        r = _measure(work, label, flags, count=count)
        row[f"{label}_ns_per_step"] = r["ns_per_step"]
        if count:
            row[f"{label}_instructions_per_step"] = r["instructions_per_step"]
            row[f"{label}_instructions_per_multiply_add"] = (
                None if r["instructions_per_step"] is None else r["instructions_per_step"] / macs)
    row["numpy_fused_ns_per_step"] = _numpy_fused_ns(n, n + m + p)
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--curve", default="30,60,0",
                    help="observer orders ([observer] states; 0 = the full model) also counted")
    args = ap.parse_args()
    root = Path(tempfile.mkdtemp(prefix="fowtfd_obs_bench_"))
    work, work32 = root / "f64", root / "f32"
    t0 = time.perf_counter()
    js = _codegen(work)                                   # the shipped artifact, detector included
    t_codegen = time.perf_counter() - t0
    _codegen(work32, "--float32")
    for w in (work, work32):
        (w / "bench.c").write_text(HARNESS)
    t0 = time.perf_counter()
    subprocess.run(["make", "-s", "-C", str(work)], check=True, capture_output=True)
    t_make = time.perf_counter() - t0
    n, m, p = js["states"], len(js["inputs"]), len(js["outputs"])
    macs = n * (n + m + p)
    builds = {"O2": _measure(work, "O2", ["-O2"]),
              "O3_native": _measure(work, "O3_native", ["-O3", "-march=native"], count=False),
              "O3_haswell": _measure(work, "O3_haswell", ["-O3", "-march=haswell"]),
              "float32_O2": _measure(work32, "f32_O2", ["-O2"])}
    builds["O3_native"]["note"] = ("timed only: callgrind cannot run this machine's AVX-512 "
                                   "code; O3_haswell (AVX2) is its instruction count")
    for b in builds.values():
        b["instructions_per_multiply_add"] = (None if b["instructions_per_step"] is None
                                              else b["instructions_per_step"] / macs)
    best = _numpy_fused_ns(n, n + m + p) * 1e-9
    curve = [_curve_point(root, int(k)) for k in args.curve.split(",") if k.strip()]
    print(json.dumps({
        "benchmark": "observer_step", "artifact": "fowtfd codegen (detector included)",
        "states": n, "inputs": m, "outputs": p, "multiply_adds": macs,
        "detector_threshold": js["detector"]["threshold"], **builds,
        "c_ns_per_step": builds["O2"]["ns_per_step"],
        "c_instructions_per_step": builds["O2"]["instructions_per_step"],
        "instructions_per_multiply_add": builds["O2"]["instructions_per_multiply_add"],
        "target_instructions_per_multiply_add": 2.0,
        "numpy_fused_ns_per_step": best * 1e9,
        "fowtfd_codegen_seconds": t_codegen,     # linearize, calibrate on 2 plant runs, write
        "make_seconds": t_make, "target_make_s": 10.0, "curve": curve,
        "library_c_bytes": (work / "fowtfd_observer.c").stat().st_size,
        "machine": platform.processor() or platform.machine(), "cpus": os.cpu_count()}))
    shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
