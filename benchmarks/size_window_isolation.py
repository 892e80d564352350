"""Measurement: how much data after the alarm a line-1 anchor drag needs to be sized.

Prints one JSON object.  Run: ``.venv/bin/python benchmarks/size_window_isolation.py [--winds
12,16] [--inflow constant] [--drags 50,100,150,250] [--windows 30,60,120,180,240]``.

For each wind: line 1's horizontal load change at the operating pose for a drag of each size
(the fault model's exact ``g``: how much of the line's load a drag releases before the platform
moves), then one plant run per drag (fault at 400 s, JONSWAP Hs 2.66 m, sensor noise, the
paper's detector for the alarm) and the pose-corrected size fit
(:func:`fowtfd.fd.isolation.isolate` with ``size_of=(1, "anchor")``) on each window after the
alarm: the estimate, its interval, the linear fit's, and the *taut margin* (the part of the
fitted signature a slack line could not explain; a size is claimed where it is >= 0.3 and the
misfit beyond the noise is at most 0.09 of the fault energy explained).
Sensors: platform6 (GNSS + IMU).  docs/isolation.md quotes it.
"""

import argparse
import json
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--winds", default="12,16")
    ap.add_argument("--inflow", default="constant")
    ap.add_argument("--drags", default="50,100,150,250")
    ap.add_argument("--windows", default="30,60,120,180,240")
    ap.add_argument("--sensors", default="platform6")
    a = ap.parse_args()

    from fowtfd import fd
    from fowtfd.config import load_config
    from fowtfd.fd.isolability import fault_model
    from fowtfd.fd.isolation import calibrate, isolate
    from fowtfd.models.inflow.wind import run_wind
    from fowtfd.models.mooring.faults import Fault, FaultKind
    from fowtfd.models.simulate import Plant
    from fowtfd.runs.signals import SEA, measured

    t0 = time.perf_counter()
    cfg = load_config()
    plant = Plant(cfg)
    windows = [float(w) for w in a.windows.split(",")]
    out = {"measurement": "size_window_isolation", "inflow": a.inflow, "sensors": a.sensors,
           "windows_s": windows, "winds": {}}

    def prun(wind, s, dur, faults=()):
        f = None if a.inflow == "constant" else run_wind(
            cfg, wind=wind, duration_s=dur, turbulence=a.inflow, turbulence_seed=s)
        return plant.run(wind=wind if f is None else f, duration_s=dur, seed=s,
                         faults=faults, **SEA)

    for wind in (float(w) for w in a.winds.split(",")):
        fm = fault_model(cfg, wind, sensors=a.sensors)
        res = {"line1_load_released_kN": {f"{t:g}": float(fm.g(1, "anchor", t)[0] / 1e3)
                                          for t in (25, 50, 75, 100, 125, 150, 250)},
               "drags": {}}
        h = prun(wind, 1001, 1000.0)
        U, Y = measured(h, fm.obs, 1, 1000)
        z = fm.obs.run(U, Y)["z"][2000:]
        cal, det = calibrate(fm, [z]), fd.detector_params(fd.calibrate([z]), 0.01)
        for theta in (float(t) for t in a.drags.split(",")):
            run = prun(wind, 1, 400.0 + 30.0 + max(windows) + 10.0, (Fault(
                line=1, kind=FaultKind.ANCHOR, magnitude_m=theta, time_s=400.0),))
            U, Y = measured(run, fm.obs, 1, 11)
            o = fm.obs.run(U, Y)
            d = fd.mahalanobis(o["z"], det.z_mean, det.sigma_inv)
            td = fd.detect(d, det.threshold, 4000, plant.dt)
            rows = {"detection_s": td}
            if td is not None:
                ka = 4000 + int(round(td / plant.dt))
                for w in windows:
                    r = isolate(fm, cal, U, Y, ka, window_s=w, observed=o, size_of=(1, "anchor"))
                    dd = r.detail
                    rows[f"{w:g}"] = {"claimed": r.theta_std_m is not None,
                                      "theta_m": r.theta_m, "interval_m": r.theta_interval_m,
                                      "refined_m": dd["theta_refined_m"],
                                      "refined_interval_m": dd["theta_refined_interval_m"],
                                      "linear_m": dd["theta_linear_m"],
                                      "linear_interval_m": dd["theta_linear_interval_m"],
                                      "taut_margin": dd["taut_margin"],
                                      "misfit": dd["size_misfit"],
                                      "cpu_s": r.cpu_seconds}
            res["drags"][f"{theta:g}"] = rows
        out["winds"][f"{wind:g}"] = res
    out["seconds"] = time.perf_counter() - t0
    print(json.dumps(out, default=float))


if __name__ == "__main__":
    main()
