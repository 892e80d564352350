"""MoorDyn convergence and speed: static fairlead tensions against the catenary at the neutral
pose and at the 16 m/s offset, and the dynamic tension under a prescribed surge motion
(2 m at 0.8 rad/s, 60 s), for segment counts and internal steps; the cost of 100 s of coupled
stepping.  Prints one JSON object.  Run: ``.venv/bin/python benchmarks/bench_moordyn.py``.
"""

import json
import time

import numpy as np

from fowtfd.config import load_config
from fowtfd.models.mooring import MooringSystem
from fowtfd.models.mooring.moordyn import MoorDynMooring

OFFSET = np.array([68.05, -8.25, -0.095, 0.00335, 0.01889, -0.02915])   # the 16 m/s steady pose


def main():
    cfg = load_config()
    out = {"benchmark": "moordyn_convergence", "catenary": {}, "cases": []}
    for name, pose in (("neutral", np.zeros(6)), ("offset_16", OFFSET)):
        out["catenary"][name] = [ln.fairlead_tension_N for ln in
                                 MooringSystem(cfg).evaluate(pose).lines]
    for seg, dtm in ((10, 2e-3), (20, 2e-3), (40, 2e-3), (20, 1e-3), (40, 1e-3)):
        row = {"segments": seg, "dt_internal": dtm}
        for name, pose in (("neutral", np.zeros(6)), ("offset_16", OFFSET)):
            m = MoorDynMooring(cfg, segments=seg, dt_internal=dtm)
            _, T = m.start(pose, settle_s=100.0)
            row[f"static_{name}_N"] = T.tolist()
            if name == "neutral":
                t0 = time.perf_counter()
                Ts = []
                for k in range(600):
                    t = (k + 1) * 0.1
                    p = pose.copy()
                    p[0] = 2.0 * np.sin(0.8 * t)
                    r = np.zeros(6)
                    r[0] = 1.6 * np.cos(0.8 * t)
                    Ts.append(m.step(p, r, 0.1)[1])
                row["seconds_per_60_s"] = time.perf_counter() - t0
                Ts = np.array(Ts)[200:]
                row["dynamic_tension_std_N"] = Ts.std(axis=0).tolist()
            m.close()
        out["cases"].append(row)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
