"""MoorDyn convergence study and speed.  Prints one JSON object.

Run: ``.venv/bin/python benchmarks/bench_moordyn.py`` (about 12 minutes on one core;
``--quick`` skips the 160-segment discretizations and the surge stiffness, about 5 minutes).

For uniform lines of 20 to 160 segments and for the default graded lines (a 250 m grounded
section in 5 segments, the suspended section at the segment length of a uniform line of N):

* static: MoorDyn's fairlead tension at the neutral pose (its initial solve) and at the 16 m/s
  steady pose (after 100 s with the fairleads held), against the implicit catenary;
* surge stiffness: the surge force at +-10 m (held, averaged over 200 s) against the catenary's;
* coupled: 600 s of the paper's healthy case (16 m/s, Hs 2.66 m, Tp 7.42 s, seed 1) in the
  MoorDyn plant; each fairlead tension's mean, standard deviation and the RMS of its difference
  from the finest discretization's (uniform, 160 segments, 1 ms), over the last 540 s;
* speed: the paper's 1600 s at the default discretization, seconds and times faster than real time;
* free decay in surge, parked in still water, from 10 m, 3000 s, MoorDyn (default) against the
  quasi-static plant: periods, peak-to-peak per cycle, damping ratio per cycle
  (``--decay`` runs only this, ~2 minutes).
"""

import json
import sys
import time

import numpy as np

from fowtfd.config import load_config
from fowtfd.models.mooring import MooringSystem
from fowtfd.models.mooring.moordyn import MoorDynMooring, _stdout_to_stderr
from fowtfd.models.simulate_moordyn import MoorDynPlant

OFFSET = np.array([68.05, -8.25, -0.095, 0.00335, 0.01889, -0.02915])   # the 16 m/s steady pose
SEA = dict(wind=16.0, hs=2.66, tp=7.42, seed=1)
TENSIONS = ("fairlead_tension_1", "fairlead_tension_2", "fairlead_tension_3")


def surge_force(cfg, x, **kw):
    """The mean surge force over 200 s with the fairleads held at ``x`` after the initial solve
    and 100 s: the grounded chain keeps a slow, lightly damped sliding oscillation after
    MoorDyn's initial solve (+-2 kN; graded lines more than uniform ones), so one sample is
    biased (graded: +3 % on the stiffness)."""
    m = MoorDynMooring(cfg, **kw)
    pose = np.r_[x, 0, 0, 0, 0, 0]
    try:
        m.start(pose, settle_s=100.0)
        return float(np.mean([m.step(pose, np.zeros(6), 0.1)[0][0] for _ in range(2000)]))
    finally:
        m.close()


def coupled(cfg, **kw):
    pl = MoorDynPlant(cfg, **kw)
    t0 = time.perf_counter()
    r = pl.run(duration_s=600.0, **SEA)
    T = np.column_stack([r.outputs[k] for k in TENSIONS])[600:]
    return T, time.perf_counter() - t0


def decay() -> dict:
    from fowtfd.models.simulate import Plant
    from fowtfd.models.steady import steady_state
    cfg, out = load_config(), {}
    for name, cls in (("quasi_static", Plant), ("moordyn", MoorDynPlant)):
        pl = cls(cfg, aerodynamics=False, closed_loop=False)
        x0 = steady_state(pl.model, None).x.copy()
        x0[7] += 10.0
        r = pl.run(wind=0.0, duration_s=3000.0, hs=0.0, x0=x0)
        y = r.outputs["surge"] - np.mean(r.outputs["surge"][len(r.time) // 2:])
        z = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
        tz = r.time[z] - y[z] * (r.time[z + 1] - r.time[z]) / (y[z + 1] - y[z])
        ptp = np.array([np.ptp(y[a:b + 1]) for a, b in zip(z[:-1], z[1:])])
        delta = np.log(ptp[:-1] / ptp[1:])
        out[name] = {"periods_s": np.diff(tz).tolist(), "peak_to_peak_m": ptp.tolist(),
                     "damping_ratio": (delta / np.sqrt(4 * np.pi ** 2 + delta ** 2)).tolist(),
                     "status": r.status}
    return out


def main(quick: bool):
    cfg = load_config()
    qs = MooringSystem(cfg)
    k_qs = (qs.evaluate(np.r_[-10, 0, 0, 0, 0, 0]).force_6dof[0]
            - qs.evaluate(np.r_[10, 0, 0, 0, 0, 0]).force_6dof[0]) / 20
    out = {"benchmark": "moordyn_convergence",
           "catenary": {"neutral_N": qs.evaluate(np.zeros(6)).lines[0].fairlead_tension_N,
                        "offset_16_N": [ln.fairlead_tension_N for ln in qs.evaluate(OFFSET).lines],
                        "surge_stiffness_N_m": k_qs},
           "reference": "uniform, 160 segments, 1 ms", "cases": []}
    cases = [(20, 0.0, 2e-3), (40, 0.0, 2e-3), (80, 0.0, 2e-3), (40, 250.0, 2e-3),
             (80, 250.0, 2e-3)]
    if not quick:
        cases += [(160, 250.0, 1e-3)]
    ref, _ = coupled(cfg, segments=160, grounded_m=0.0, dt_internal=1e-3)
    with _stdout_to_stderr():
        for seg, grounded, dtm in cases:
            kw = dict(segments=seg, grounded_m=grounded, dt_internal=dtm)
            row = {"segments": seg, "grounded_m": grounded, "dt_internal_s": dtm}
            m = MoorDynMooring(cfg, **kw)
            row["nodes_per_line"] = sum(m.n_upper[:1] + m.n_lower[:1]) + 1
            row["static_neutral_N"] = float(m.start(np.zeros(6), settle_s=0.0)[1][0])
            m.close()
            m = MoorDynMooring(cfg, **kw)
            row["static_offset_16_N"] = m.start(OFFSET, settle_s=100.0)[1].tolist()
            m.close()
            if not quick:
                row["surge_stiffness_N_m"] = (surge_force(cfg, -10.0, **kw)
                                              - surge_force(cfg, 10.0, **kw)) / 20
            T, sec = coupled(cfg, **kw)
            row["coupled_600_s"] = {
                "seconds": sec, "mean_N": T.mean(0).tolist(), "std_N": T.std(0).tolist(),
                "rms_difference_from_reference_N": np.sqrt(((T - ref) ** 2).mean(0)).tolist(),
                "rms_difference_percent_of_mean": (100 * np.sqrt(((T - ref) ** 2).mean(0))
                                                   / ref.mean(0)).tolist()}
            out["cases"].append(row)
            print(json.dumps(row), file=sys.stderr, flush=True)
    out["reference_coupled_600_s"] = {"mean_N": ref.mean(0).tolist(), "std_N": ref.std(0).tolist()}
    pl = MoorDynPlant(cfg)
    t0 = time.perf_counter()
    r = pl.run(duration_s=1600.0, **SEA)
    sec = time.perf_counter() - t0
    out["speed_1600_s"] = {"seconds": sec, "realtime_factor": 1600.0 / sec, "status": r.status,
                           "discretization": r.extra["moordyn"]}
    out["surge_decay"] = decay()
    print(json.dumps(out))


if __name__ == "__main__":
    if "--decay" in sys.argv:
        print(json.dumps({"benchmark": "moordyn_surge_decay", **decay()}))
    else:
        main("--quick" in sys.argv)
