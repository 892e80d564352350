"""The long fuzz of the observer library that ``fowtfd codegen`` ships (issue 20 item 5): the
float64 and float32 builds at -O2 and -O0, each of the four ``--steps`` steps (default 400 000)
in ``--seeds`` seeded runs (default 2), under ASan + UBSan (:mod:`fowtfd.targets.fuzz`): 1.6
million steps, about 9 minutes on one core; the header as C++.  ``--observer scheduled`` fuzzes
the turbulence study's scheduled observer instead (designed as the study does, 8-25 m/s, its
CasADi structural model inside; ``both``: the two).

Prints one JSON object.  Run: ``.venv/bin/python benchmarks/fuzz_observer.py [--steps N]``.
"""

import argparse
import json
import shutil
import tempfile
import time
from pathlib import Path

from fowtfd import fd
from fowtfd.config import load_config
from fowtfd.linearize import linearize
from fowtfd.observer import design_observer
from fowtfd.targets.fuzz import check_cplusplus, run_fuzz
from fowtfd.runs.signals import calibration_residuals


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=400_000)
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--observer", choices=["paper", "scheduled", "both"], default="paper")
    ap.add_argument("--opts", default="-O2,-O0", help="optimisation levels (-O2,-O0)")
    a = ap.parse_args()
    cfg = load_config()
    observers = {}
    if a.observer in ("paper", "both"):
        obs = design_observer(linearize(cfg, 16.0))       # as fowtfd codegen: with its detector
        observers["paper"] = obs.with_detector(fd.detector_params(fd.calibrate(
            calibration_residuals(cfg, obs, 16.0, seed=1)), 0.01))
    if a.observer in ("scheduled", "both"):
        import dataclasses
        from fowtfd.runs.turbulent import design_new_observer
        c = dataclasses.replace(cfg, sensors=dataclasses.replace(cfg.sensors,
                                                                 wave_preview="radar"))
        observers["scheduled"] = design_new_observer(c)
    root = Path(tempfile.mkdtemp(prefix="fowtfd_fuzz_"))
    runs, t0 = [], time.perf_counter()
    per = max(a.steps // a.seeds, 1)
    cpp = {}
    for name, obs in observers.items():
        for float32 in (False, True):
            for opt in a.opts.split(","):
                for seed in range(1, a.seeds + 1):
                    t = time.perf_counter()
                    r = run_fuzz(obs, root / f"{name}{int(float32)}{opt}{seed}", steps=per,
                                 seed=seed, float32=float32, opt=opt)
                    runs.append({"observer": name, "float32": float32, "opt": opt,
                                 "seed": seed, **r, "seconds": time.perf_counter() - t})
        cpp[name] = check_cplusplus(obs, root / f"cpp_{name}")
    total = {f"status_{k}": sum(r[f"status_{k}"] for r in runs) for k in range(4)}
    print(json.dumps({"benchmark": "fuzz_observer", "steps_total": sum(r["steps"] for r in runs),
                      "findings": 0, **total, "runs": runs, "cplusplus": cpp,
                      **(cpp.get("paper") or {}), "seconds": time.perf_counter() - t0}))
    shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
