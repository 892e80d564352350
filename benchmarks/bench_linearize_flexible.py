"""Benchmark: ``linearize`` and the 4-25 m/s sweep of an imported deck with its flexible tower
and blades.

Issue 27's speed targets: a linearization with the flexible DOFs in <= 50 ms, a 4-25 m/s sweep
in < 10 s.  On the imported VolturnUS-S (``fowtfd import openfast ... --identify``: the tower's
first and second fore-aft and side-side modes on, as the deck's ElastoDyn file has them, and the
blades' collective first flap and edge modes turned on here, as ``--flexible-blades`` imports
them, docs/blades.md; timed also with the blades rigid) with
the plant's quadratic drag dropped (``drag_linearization = "none"``, as the comparison with
OpenFAST's linearization uses it: docs/openfast_linearization.md); the deck's default
``"stochastic"`` drag (Borgman's fixed point, closed-loop linearizations inside) is timed once
beside it, and the same with the tower off.  Prints one JSON object: per configuration the
per-linearization time a script or ``fowtfd sweep`` gets once the model is built (wall and this
process's CPU time, median of the repeats), the first call's (model build included) and the
4-25 m/s sweep's; ``--cli`` adds the wall and CPU time of ``fowtfd linearize`` run as a command
on the configuration as it is (a fresh process: the model built once more, and the deck's
drag linearization).

    fowtfd import openfast tests/data/iea15mw_v4/IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi.fst --out CFG --identify
    python benchmarks/bench_linearize_flexible.py --config CFG/fowtfd.toml [--repeat 7] [--cli]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy: one BLAS thread (2 cores shared)

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fowtfd.config import load_config
from fowtfd.identify import load_identification
from fowtfd.linearize import linearize, sweep

WINDS = np.arange(4.0, 25.01, 0.5)      # 43 points, as benchmarks/bench_linearize.py


def _times(cfg, ident, repeat: int) -> dict:
    t0 = time.perf_counter()
    lin = linearize(cfg, 16.0, ident=ident)
    first = time.perf_counter() - t0
    times, cpu = [], []
    for u in ([16.0, 8.0, 12.0, 20.0, 24.0] * repeat)[:max(repeat, 5)]:
        t0, c0 = time.perf_counter(), time.process_time()
        linearize(cfg, u, ident=ident)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    t0, c0 = time.perf_counter(), time.process_time()
    res = sweep(cfg, WINDS, ident=ident)
    t_sweep, c_sweep = time.perf_counter() - t0, time.process_time() - c0
    return {"states": int(lin.A.shape[0]), "modes": [s for s in lin.state_names
                                                      if s.startswith(("tower_", "blade_")) and
                                                      not s.endswith("_rate")],
            "first_linearization_seconds_incl_model_build": first,
            "linearization_seconds": times, "median_linearization_seconds": float(np.median(times)),
            "best_linearization_seconds": min(times),
            "median_linearization_cpu_seconds": float(np.median(cpu)),
            "sweep_points": len(res.models), "sweep_failures": len(res.failures),
            "sweep_seconds": t_sweep, "sweep_cpu_seconds": c_sweep}


def _cli_linearize(config: str, ident: str) -> dict:
    """``fowtfd linearize --json`` in a fresh process: its wall and CPU time (rusage of the
    child) and the ``seconds`` it reports (the linearization, model build included)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, "-c", "import sys; from fowtfd.cli import main; sys.exit(main())",
             "linearize", "--config", config, "--ident", ident, "--out", str(Path(tmp) / "l.h5"),
             "--json", "-q"], capture_output=True, text=True, check=True,
            env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])})
        wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = json.loads(proc.stdout)
    return {"wall_seconds": wall,
            "cpu_seconds": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
            "reported_seconds": out.get("seconds"),
            "drag_linearization": (out.get("drag_linearization") or {}).get("method", "none")}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", required=True, help="fowtfd.toml of the imported deck")
    ap.add_argument("--ident", default=None, help="ident.h5 (default: beside the config)")
    ap.add_argument("--repeat", type=int, default=7, help="timed linearizations")
    ap.add_argument("--skip-stochastic", action="store_true")
    ap.add_argument("--cli", action="store_true", help="also time `fowtfd linearize` as a command")
    opts = ap.parse_args(argv)
    load0 = os.getloadavg()
    cfg = load_config(opts.config)
    ident = load_identification(opts.ident or Path(opts.config).parent / "ident.h5")
    # the blades on, as --flexible-blades imports them (the importer leaves them off by default)
    cfg = dataclasses.replace(cfg, blades=dataclasses.replace(cfg.blades, flap_modes=1,
                                                              edge_modes=1))
    none = dataclasses.replace(cfg, linearize=dataclasses.replace(cfg.linearize,
                                                                  drag_linearization="none"))
    tower_only = dataclasses.replace(none, blades=dataclasses.replace(none.blades, flap_modes=0,
                                                                      edge_modes=0))
    rigid = dataclasses.replace(tower_only, tower=dataclasses.replace(none.tower,
                                                                      fore_aft_modes=0,
                                                                      side_side_modes=0))
    out = {"benchmark": "linearize_flexible", "config": str(opts.config),
           "drag_none_flexible": _times(none, ident, opts.repeat),
           "drag_none_tower_only": _times(tower_only, ident, opts.repeat),
           "drag_none_rigid": _times(rigid, ident, opts.repeat)}
    if not opts.skip_stochastic:
        t0 = time.perf_counter()
        linearize(cfg, 16.0, ident=ident)
        out["stochastic_drag_flexible_one_point_seconds"] = time.perf_counter() - t0
    if opts.cli:
        out["cli_linearize"] = _cli_linearize(
            str(opts.config), str(opts.ident or Path(opts.config).parent / "ident.h5"))
    out["targets"] = {"linearization_s": 0.05, "sweep_4_25_s": 10.0}
    f = out["drag_none_flexible"]
    out["met"] = {"linearization": f["median_linearization_seconds"] <= 0.05,
                  "sweep": f["sweep_seconds"] < 10.0,
                  # the process's own CPU time: what the wall time would be on an idle core
                  "linearization_cpu": f["median_linearization_cpu_seconds"] <= 0.05,
                  "sweep_cpu": f["sweep_cpu_seconds"] < 10.0}
    out["machine"] = {"processor": platform.processor() or platform.machine(),
                      "cpus": os.cpu_count(), "load_average_start": load0,
                      "load_average": os.getloadavg()}
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
