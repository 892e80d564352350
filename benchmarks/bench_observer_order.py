"""Benchmark: the paper study's detection against the observer's order (balanced truncation of
the whole linear model, :mod:`fowtfd.linearize.reduce`).

The paper study's seven plant runs (two calibration runs, the healthy test run, the four load
cases; seed 1, 1600 s, faults at 1500 s, sensor noise) are simulated once; for each order ``n``
the observer is designed on the truncated model, calibrated and run as the study does
(:func:`fowtfd.studies.paper.run_paper_study`; the full model's numbers equal the study's).
Per order: the linear model's frequency-response error from wind and previewed wave elevation to
rotor speed, surge and pitch over 0.3-1.5 rad/s against the full model (pointwise relative, and
relative to each channel's peak in the band), the detection times, false alarms, VAF.

Prints one JSON object.  Run: ``python benchmarks/bench_observer_order.py [n1 n2 ...]
[--figure docs/observer_order.png]``.
"""

import json
import sys
import time

import numpy as np

from fowtfd import fd
from fowtfd.config import load_config
from fowtfd.identify import identification_for
from fowtfd.linearize import linearize, reduce_model
from fowtfd.models.hydro.database import load_database
from fowtfd.models.mooring.faults import Fault, FaultKind
from fowtfd.models.simulate import Plant
from fowtfd.observer import design_observer
from fowtfd.runs.signals import observe as _observe
from fowtfd.studies.paper import _plant_runs, load_cases

BAND = np.linspace(0.3, 1.5, 121)


def frf(lin, w=BAND):
    """From wind speed and the previewed elevation (inputs 1, 3) to the outputs: (N, 3, 2)."""
    n = lin.n_states
    return np.array([lin.C @ np.linalg.solve(1j * x * np.eye(n) - lin.A, lin.B[:, [1, 3]])
                     for x in w])


def main(argv):
    fig = None
    if "--figure" in argv:
        i = argv.index("--figure")
        fig, argv = argv[i + 1], argv[:i] + argv[i + 2:]
    config, wind, seed, dt = load_config(), 16.0, 1, 0.1
    db = load_database()
    lin = linearize(config, wind, ident=identification_for(db), db=db)
    orders = [int(a) for a in argv] or [20, 30, 40, 45, 50, 55, 60, 70, 80, lin.n_states]
    H0 = frf(lin)
    t0 = time.perf_counter()
    plant = Plant(config, db=db)
    cases = load_cases([1, 2], 150.0, config.mooring.n_lines)
    specs = {"cal1": (seed + 1000, ()), "cal2": (seed + 1001, ()), "healthy": (seed, ())}
    for c in cases:
        kind = FaultKind.FAIRLEAD if c["fault"] == "fairlead" else FaultKind.ANCHOR
        specs[c["case"]] = (seed, (Fault(line=c["line"], kind=kind,
                                         magnitude_m=c["theta_m"] or 0.0, time_s=1500.0),))
    runs = dict(zip(specs, _plant_runs(plant, specs, wind, 1600.0, 2, False)))
    t_plant = time.perf_counter() - t0
    k_settle, k_fault = 2000, 15000
    rows = []
    for n in orders:
        t1 = time.perf_counter()
        red = reduce_model(lin, n)
        obs = design_observer(red, dt=dt)
        stats = fd.calibrate([_observe(runs[k], obs, seed, 1000 + i, True)[2]["z"][k_settle:]
                              for i, k in enumerate(("cal1", "cal2"))])
        obs = obs.with_detector(fd.detector_params(stats, 0.01, "chebyshev"))
        thr = obs.detector.threshold
        d_h = _observe(runs["healthy"], obs, seed, 0, True)[2]["d"]
        det = {}
        for c in cases:
            d = _observe(runs[c["case"]], obs, seed, c["case"], True)[2]["d"]
            det[str(c["case"])] = fd.detect(d, thr, k_fault, dt, 1)
        H = frf(red)
        e = np.abs(H - H0)
        rows.append({"states": red.n_states,
                     "frf_error_pointwise_max": float((e / np.abs(H0)).max()),
                     "frf_error_of_peak_max": float((e.max(axis=0) / np.abs(H0).max(axis=0)).max()),
                     "discarded_hsv_bound": red.meta.get("discarded_hsv_bound", 0.0),
                     "threshold": thr, "detection_time_s": det,
                     "healthy_false_alarms": fd.false_alarms(d_h, thr, start_index=k_settle),
                     "spectral_radius": obs.spectral_radius,
                     "seconds": time.perf_counter() - t1})
    full = rows[-1] if rows[-1]["states"] == lin.n_states else None
    out = {"benchmark": "observer_order", "wind_m_s": wind, "seed": seed,
           "full_states": lin.n_states, "plant_runs_s": t_plant, "orders": rows,
           "full_detection_time_s": full and full["detection_time_s"]}
    if fig:
        _figure(rows, fig)
        out["figure"] = fig
    print(json.dumps(out, indent=2))


def _figure(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = [r["states"] for r in rows]
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    red = [r for r in rows if r["frf_error_pointwise_max"] > 0]        # not the full model
    a.semilogy([r["states"] for r in red], [100 * r["frf_error_pointwise_max"] for r in red],
               "o-", label="pointwise max")
    a.semilogy([r["states"] for r in red], [100 * r["frf_error_of_peak_max"] for r in red],
               "s-", label="of the peak")
    a.axhline(3, color="k", ls=":", lw=1)
    a.set_ylabel("FRF error vs full [%]\n(wind, wave -> outputs, 0.3-1.5 rad/s)")
    a.legend(fontsize=8)
    for case in rows[0]["detection_time_s"]:
        t = [r["detection_time_s"][case] for r in rows]
        b.plot([x for x, v in zip(n, t) if v is not None], [v for v in t if v is not None], "o-",
               label=f"case {case}")
    b.set_ylabel("detection time [s]")
    b.set_xlabel("observer states n")
    b.legend(fontsize=8, title="not plotted: not detected")
    for ax in (a, b):
        ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1:])
