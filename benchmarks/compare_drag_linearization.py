"""The closed-loop linear model with the plant's quadratic drag dropped (``none``) and replaced by
its equivalent linear damping (``stochastic``, :mod:`fowtfd.linearize.drag`) against the
nonlinear plant in the same irregular sea: surge and pitch std and VAF after ``--settle`` s of a
``--duration`` s run (the paper's JONSWAP, ``--seed``, constant wind; both linear models driven by
the run's own previewed elevation), at each ``--winds``; the plant with ``second_order = "none"``
(the linear model has no slow-drift input) and, if the configuration has it, with its own slow
drift.  Also the slow surge mode and the fixed point's report.  Prints one JSON object.

    PYTHONPATH=. python benchmarks/compare_drag_linearization.py --config DIR/fowtfd.toml \
        [--winds 12,16,20]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys

import numpy as np

from fowtfd.config import load_config
from fowtfd.linearize import linearize
from fowtfd.models.sensors import measure, noiseless
from fowtfd.models.simulate import Plant

OUT = ("surge", "pitch")


def _surge(lin) -> dict:
    m = [m for m in lin.modes() if m["name"] == "surge"][0]
    return {"period_s": 1 / m["frequency_hz"], "damping_ratio": m["damping_ratio"]}


def _damped(lin) -> bool:
    lam = np.linalg.eigvals(lin.A)              # (the frozen torque integrator's 0 left out)
    return bool(np.all(lam[np.abs(lam.imag) > 1e-9].real < 0))


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default=None)
    ap.add_argument("--winds", default="12,16,20")
    ap.add_argument("--duration", type=float, default=1600.0)
    ap.add_argument("--settle", type=float, default=200.0)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)
    cfg0 = load_config(a.config)
    out = {"config": cfg0.source, "seed": a.seed, "duration_s": a.duration,
           "settle_s": a.settle, "sea": {"hs_m": 2.66, "tp_s": 7.42}, "cases": []}
    for so in dict.fromkeys(("none", cfg0.plant.second_order)):
        cfg = dataclasses.replace(cfg0, plant=dataclasses.replace(cfg0.plant, second_order=so))
        dt = cfg.plant.output_step_s
        k0 = int(round(a.settle / dt))
        plant = Plant(cfg)
        for wind in (float(w) for w in a.winds.split(",")):
            print(f"[compare] second_order = {so}, {wind:g} m/s", file=sys.stderr)
            run = plant.run(wind=wind, duration_s=a.duration, seed=a.seed, hs=2.66, tp=7.42)
            row = {"second_order": so, "wind_m_s": wind,
                   "plant_std": {n: float(np.std(run.outputs[n][k0:])) for n in OUT}}
            m = None
            for mode in ("none", "stochastic"):
                # without the slow-drift inputs: this compares the drag's damping alone
                lin = linearize(cfg, wind, closed_loop=True, drag_linearization=mode, outputs=OUT,
                                slow_drift=False)
                if m is None:           # the preview at the identification's delay, both modes
                    m = measure(run, noiseless(cfg.sensors), seed=a.seed, run_id=0,
                                preview_horizon_s=lin.delay_s)
                y = lin.simulate(np.column_stack([np.zeros(len(run.time)), m["wave_preview"]]), dt)
                ref = np.column_stack([run.outputs[n] - lin.y_op[k] for k, n in enumerate(OUT)])
                e = y[k0:] - ref[k0:]
                row[mode] = {"std": dict(zip(OUT, np.std(y[k0:], axis=0).tolist())),
                             "vaf_percent": dict(zip(OUT, (100 * (1 - np.var(e, axis=0) / np.var(
                                 ref[k0:], axis=0))).tolist())),
                             "surge_mode": _surge(lin), "oscillatory_modes_damped": _damped(lin)}
                if mode == "stochastic":
                    rep = lin.meta["drag_linearization"]
                    row[mode]["fixed_point"] = {k: rep[k] for k in (
                        "iterations", "relative_change", "rate_sigma", "damping_diagonal")}
            out["cases"].append(row)
    return out


if __name__ == "__main__":
    print(json.dumps(main()))
