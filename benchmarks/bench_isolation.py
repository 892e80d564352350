"""Benchmark: isolation and identification of 60 s of data after an alarm, on one core.

Prints one JSON object.  Run: ``.venv/bin/python benchmarks/bench_isolation.py``.  Single
threaded (the BLAS thread count is set to 1 before numpy loads).  The fault model (linearization,
isolation observer, fault inputs) is built once per operating point before any alarm, as a
supervisory computer would at start-up; the timed call is what runs after the alarm: the
isolation observer over the record (640 s) and :func:`fowtfd.fd.isolation.isolate_sequential`
(windows of 10-60 s after the alarm until one isolates, onset search over 30 s, six hypotheses,
then the drag sized on 240 s after the alarm by the pose-corrected fit), for a line-1 anchor
drag of 50 m at 16 m/s on the plant with sensor noise.  Wall and CPU (process) seconds of the
whole, and CPU of the decision (on up to 60 s of data: the target, 10 s) and of the sizing.
"""

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_v] = "1"

import json          # noqa: E402
import platform      # noqa: E402
import time          # noqa: E402


def main():
    from fowtfd.config import load_config
    from fowtfd.fd.isolability import fault_model
    from fowtfd.fd.isolation import calibrate, isolate_sequential
    from fowtfd.models.mooring.faults import Fault, FaultKind
    from fowtfd.models.simulate import Plant
    from fowtfd.runs.signals import SEA, measured

    import dataclasses
    cfg = load_config()
    cfg = dataclasses.replace(cfg, sensors=dataclasses.replace(cfg.sensors, tension_cells=True))
    plant = Plant(cfg)
    run = plant.run(wind=16.0, duration_s=660.0, seed=1, **SEA, faults=(
        Fault(line=1, kind=FaultKind.ANCHOR, magnitude_m=50.0, time_s=400.0),))
    healthy = plant.run(wind=16.0, duration_s=800.0, seed=1001, **SEA)
    out = {"benchmark": "isolation", "case": "1:anchor:50@400 s, 16 m/s, Hs 2.66 m",
           "window_s": 60.0, "target_s": 10.0}
    for sensors in ("platform6", "paper", "platform6+tension"):
        t0 = time.perf_counter()
        fm = fault_model(cfg, 16.0, sensors=sensors)
        t_build = time.perf_counter() - t0
        U, Y = measured(healthy, fm.obs, 1, 1000)
        cal = calibrate(fm, [fm.obs.run(U, Y)["z"][2000:]])
        U, Y = measured(run, fm.obs, 1, 7)
        walls, cpus, dec, size = [], [], [], []
        for _ in range(3):
            w0, c0 = time.perf_counter(), time.process_time()
            r = isolate_sequential(fm, cal, U, Y, 4020)
            walls.append(time.perf_counter() - w0)
            cpus.append(time.process_time() - c0)
            dec.append(r.detail.get("decision_cpu_s"))
            size.append(r.detail.get("size_cpu_s"))
        out[sensors] = {"fault_model_build_s": t_build, "isolate_wall_s": walls,
                        "isolate_cpu_s": cpus, "best_wall_s": min(walls),
                        "decision_cpu_s": dec, "size_cpu_s": size,
                        "size_window_s": r.detail.get("size_window_s"),
                        "answer": f"{r.status} {r.line}:{r.kind}",
                        "theta_m": r.theta_m, "theta_interval_m": r.theta_interval_m}
    out.update(machine=platform.processor() or platform.machine(), cpus=os.cpu_count(),
               load_average=os.getloadavg()[0])
    print(json.dumps(out))


if __name__ == "__main__":
    main()
