"""Isolation and identification after the alarm, over lines, faults, drags, winds and inflows.

For every mean wind and inflow (constant wind, or IEC turbulence of a class) and every
measurement set (:data:`fowtfd.fd.isolability.SENSOR_SETS`):

1. the fault model (linear model, isolation observer, exact fault inputs) at that wind;
2. one healthy calibration run (wave and turbulence seed ``seed + 1000``): the innovations'
   mean, covariance and colour (:func:`fowtfd.fd.isolation.calibrate`) and the paper's detector
   on them (Mahalanobis distance, Chebyshev threshold at ``far``);
3. the isolability table with that covariance (:func:`fowtfd.fd.isolability.isolability_table`):
   each case is *distinguishable* or not before any fault run;
4. the fault runs: line 1-3 x {fairlead break, anchor drag of each of ``drags``} x ``seeds``
   (wave and turbulence seed ``seed + i``), fault at ``fault_time_s``; the alarm is the
   detector's first exceedance from the fault on (within ``max_delay_s``); the isolator
   (:func:`fowtfd.fd.isolation.isolate`) on the data up to ``window_s`` after the alarm, and at
   shorter windows (``steps_s``): :func:`fowtfd.fd.isolation.isolate_sequential` stops at the
   first window that isolates (the time from alarm to isolation) and sizes a drag on the
   longest.

The instruments are ``[sensors]`` with noise; the observer is given the rotor-effective wind and
the previewed elevation (the paper's assumptions, :func:`fowtfd.studies.paper.measured`).

Outputs in ``out_dir``: ``summary.json`` (returned), ``summary.md``, ``results.h5`` (one row per
case and sensor set, the isolability tables as JSON attributes), ``confusion.png`` and
``size_errors.png``.
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from .. import fd
from ..config import Config, load_config
from ..errors import InputError
from ..io import atomic_path, provenance
from .paper import SEA, measured

__all__ = ["run_isolation_study"]

LABELS = ("1:fairlead", "1:anchor", "2:fairlead", "2:anchor", "3:fairlead", "3:anchor")


def _log(msg: str, progress: bool) -> None:
    if progress:
        print(f"[study isolation] {msg}", file=sys.stderr, flush=True)


def run_isolation_study(config: Config | None = None, out_dir: str | Path = "results/isolation",
                        *, winds=(12.0, 16.0, 20.0), inflows=("constant", "B"), lines=(1, 2, 3),
                        drags=(50.0, 100.0, 150.0, 250.0), seeds: int = 1, seed: int = 1,
                        sensors=("platform6", "paper"), window_s: float = 60.0,
                        steps_s=(10.0, 20.0, 30.0, 45.0), fault_time_s: float = 400.0,
                        max_delay_s: float = 30.0, calibration_s: float = 1000.0,
                        settle_s: float = 200.0, far: float = 0.01,
                        progress: bool = True) -> dict:
    from ..fd.isolability import SENSOR_SETS, fault_model, isolability_table
    from ..fd.isolation import calibrate, isolate_sequential as isolate
    from ..identify import identification_for
    from ..models.hydro.database import database_for
    from ..models.inflow.wind import run_wind
    from ..models.mooring.faults import Fault, FaultKind
    from ..models.simulate import Plant

    t_start = time.perf_counter()
    config = config if config is not None else load_config()
    fd._check_far(far)
    for s in sensors:
        if s not in SENSOR_SETS:
            raise InputError("--sensors", s, f"among {', '.join(SENSOR_SETS)}")
    for inf in inflows:
        if inf not in ("constant", "A+", "A", "B", "C"):
            raise InputError("--inflows", inf, "constant or an IEC class (A+, A, B, C)")
    for ln in lines:
        if ln not in (1, 2, 3):
            raise InputError("--lines", ln, "lines among 1, 2, 3")
    if not (isinstance(seeds, int) and 1 <= seeds <= 100):
        raise InputError("--seeds", seeds, "an integer in [1, 100]")
    if not (math.isfinite(fault_time_s) and settle_s + 60 <= fault_time_s <= 3600):
        raise InputError("fault time", fault_time_s, f"[{settle_s + 60}, 3600] s")
    steps = sorted({float(s) for s in steps_s if 0 < s < window_s} | {float(window_s)})
    duration = fault_time_s + max_delay_s + window_s + 10.0
    db = database_for(config)
    ident = identification_for(db, config.platform.identification_file)
    plant = Plant(config, db=db)
    dt = plant.dt
    k_settle, k_fault = int(round(settle_s / dt)), int(round(fault_time_s / dt))
    cases = []
    for line in lines:
        cases.append((line, "fairlead", 0.0))
        cases.extend((line, "anchor", float(t)) for t in drags)
    rows, tables, timings = [], {}, []

    def inflow_field(wind, inflow, s, dur):
        return None if inflow == "constant" else run_wind(
            config, wind=wind, duration_s=dur, turbulence=inflow, turbulence_seed=s)

    def plant_run(wind, inflow, s, dur, faults=()):
        f = inflow_field(wind, inflow, s, dur)
        return plant.run(wind=wind if f is None else f, duration_s=dur, seed=s,
                         faults=tuple(faults), **SEA)

    for wind in winds:
        fms = {s: fault_model(config, wind, sensors=s, ident=ident, db=db) for s in sensors}
        for inflow in inflows:
            _log(f"{wind:g} m/s, {inflow}: calibration run, isolability tables", progress)
            healthy = plant_run(wind, inflow, seed + 1000, calibration_s)
            cal, det = {}, {}
            for s, fm in fms.items():
                U, Y = measured(healthy, fm.obs, seed, 1000)
                z = fm.obs.run(U, Y)["z"][k_settle:]
                cal[s] = calibrate(fm, [z], window_s=window_s)
                det[s] = fd.detector_params(fd.calibrate([z]), far)
                tab = isolability_table(fm, window_s=window_s, drags=drags, sigma=cal[s].sigma,
                                        gamma=cal[s].gamma)
                tables[f"{wind:g}/{inflow}/{s}"] = tab
            for i_case, (line, kind, theta) in enumerate(cases):
                for i in range(seeds):
                    s_run = seed + i
                    flt = Fault(line=line, kind=FaultKind(kind), magnitude_m=theta,
                                time_s=fault_time_s)
                    run = plant_run(wind, inflow, s_run, duration, (flt,))
                    for s, fm in fms.items():
                        row = _one_case(fm, cal[s], det[s], run, s_run, i_case, k_fault, dt,
                                        window_s, steps, max_delay_s, tables[
                                            f"{wind:g}/{inflow}/{s}"], line, kind, theta,
                                        isolate)
                        row.update(wind_m_s=wind, inflow=inflow, sensors=s, seed=s_run)
                        rows.append(row)
                        if row["seconds_60"] is not None:
                            timings.append((row["seconds_60"], row["cpu_seconds_60"]))
                _log(f"  {wind:g} m/s {inflow}: case {line}:{kind}"
                     + (f":{theta:g}" if kind == "anchor" else "") + " done", progress)
    summary = _summarise(rows, sensors, window_s)
    summary.update(winds_m_s=list(winds), inflows=list(inflows), lines=list(lines),
                   drags_m=list(drags), seeds=seeds, seed=seed, window_s=window_s,
                   fault_time_s=fault_time_s, far=far, sea=SEA,
                   isolation_seconds=_timing(timings),
                   seconds=time.perf_counter() - t_start)
    summary = json.loads(json.dumps(summary, default=_plain))      # numpy scalars -> JSON
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _write(out, rows, tables, summary)
    _figures(out, rows, sensors)
    summary["files"] = [str(out / f) for f in ("results.h5", "summary.json", "summary.md",
                                               "confusion.png", "size_errors.png")]
    with atomic_path(out / "summary.json") as tmp:
        tmp.write_text(json.dumps(summary, indent=2))
    _summary_md(out / "summary.md", summary)
    return summary


def _timing(t) -> dict:
    if not t:
        return {"median": None, "max": None, "cpu_median": None, "cpu_max": None}
    w, c = np.array(t, float).T
    return {"median": float(np.median(w)), "max": float(w.max()),
            "cpu_median": float(np.median(c)), "cpu_max": float(c.max())}


def _plain(o):
    if hasattr(o, "item"):
        return o.item()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def _table_row(table, line, kind, theta):
    for r in table["faults"]:
        if r["line"] == line and r["kind"] == kind and (kind == "fairlead"
                                                          or abs(r["theta_m"] - theta) < 1e-9):
            return r
    raise InputError("isolability table", f"{line}:{kind}:{theta}", "a fault of the table")


def _one_case(fm, cal, det, run, s_run, i_case, k_fault, dt, window_s, steps, max_delay_s,
              table, line, kind, theta, isolate):
    U, Y = measured(run, fm.obs, s_run, 10 + i_case)
    obs_out = fm.obs.run(U, Y)
    e = obs_out["z"] - det.z_mean
    d = np.sqrt(np.maximum(np.einsum("ki,ij,kj->k", e, det.sigma_inv, e), 0.0))
    td = fd.detect(d, det.threshold, k_fault, dt)
    tr = _table_row(table, line, kind, theta)
    truth = f"{line}:{kind}"
    row = {"line": line, "kind": kind, "theta_m": theta if kind == "anchor" else None,
           "truth": truth, "distinguishable": tr["distinguishable"],
           "detectable": tr["detectable"], "slack_at_theta": tr["slack_at_theta"],
           "size_identifiable": tr["size_identifiable"], "detection_s": td,
           "status": "not detected", "answer": None, "correct": False,
           "confident_wrong": False, "theta_hat_m": None, "theta_std_m": None,
           "theta_interval_m": None, "onset_error_s": None, "time_to_isolation_s": None,
           "candidates": [], "reason": "", "seconds_60": None,
           "cpu_seconds_60": None}
    if td is None or td > max_delay_s:
        row["reason"] = "no alarm within the allowed delay"
        return row
    ka = k_fault + int(round(td / dt))
    res = isolate(fm, cal, U, Y, ka, windows=steps, observed=obs_out)
    row["time_to_isolation_s"] = res.detail.get("time_to_isolation_s")
    ans = None if res.line is None or res.kind is None else f"{res.line}:{res.kind}"
    row.update(status=res.status, answer=ans, candidates=res.candidates, reason=res.reason,
               correct=bool(res.status == "isolated" and ans == truth),
               confident_wrong=bool(res.status == "isolated" and ans != truth),
               theta_hat_m=res.theta_m, theta_std_m=res.theta_std_m,
               theta_interval_m=res.theta_interval_m, seconds_60=res.seconds,
               theta_lower_m=None if res.theta_interval_m is None else res.theta_interval_m[0],
               theta_upper_m=None if res.theta_interval_m is None else res.theta_interval_m[1],
               cpu_seconds_60=res.cpu_seconds,
               onset_error_s=None if res.onset_time_s is None
               else res.onset_time_s - k_fault * dt,
               truth_in_candidates=truth in res.candidates)
    return row


def _summarise(rows, sensors, window_s) -> dict:
    out = {}
    for s in sensors:
        rs = [r for r in rows if r["sensors"] == s]
        alarmed = [r for r in rs if r["status"] != "not detected"]
        dist = [r for r in alarmed if r["distinguishable"]]
        nd = [r for r in alarmed if not r["distinguishable"]]
        drag = [r for r in dist if r["kind"] == "anchor" and r["correct"]]
        taut = [r for r in drag if r["size_identifiable"]]
        sized = [r for r in taut if r["theta_std_m"] is not None]      # a bounded size given
        errs = [(r["theta_hat_m"] - r["theta_m"]) / r["theta_m"] for r in sized]
        cover = [abs(r["theta_hat_m"] - r["theta_m"]) <= 1.96 * r["theta_std_m"] for r in sized]
        conf = {t: {a: 0 for a in LABELS + ("partial", "undetermined")} for t in LABELS}
        for r in alarmed:
            a = r["answer"] if r["status"] == "isolated" else r["status"]
            conf[r["truth"]][a if a in conf[r["truth"]] else "undetermined"] += 1
        tti = [r["time_to_isolation_s"] for r in dist if r["correct"]
               and r["time_to_isolation_s"] is not None]
        out[s] = {
            "cases": len(rs), "alarmed": len(alarmed),
            "not_detected": len(rs) - len(alarmed),
            "not_detected_but_table_detectable": sum(1 for r in rs if r["status"] ==
                                                     "not detected" and r["detectable"]),
            "distinguishable_cases": len(dist),
            "correct_in_distinguishable": sum(r["correct"] for r in dist),
            "correct_fraction": (sum(r["correct"] for r in dist) / len(dist)) if dist else None,
            "not_distinguishable_cases": len(nd),
            "confident_in_not_distinguishable": sum(r["status"] == "isolated" for r in nd),
            "confident_wrong_in_not_distinguishable": sum(r["confident_wrong"] for r in nd),
            "confident_wrong_total": sum(r["confident_wrong"] for r in alarmed),
            "truth_in_candidates_when_not_isolated": sum(
                1 for r in alarmed if r["status"] != "isolated" and r.get("truth_in_candidates")),
            "size": {"taut_cases": len(taut), "cases": len(sized),
                     "lower_bound_only": len(taut) - len(sized),
                     "bounded_where_slack": sum(1 for r in drag if not r["size_identifiable"]
                                                and r["theta_std_m"] is not None),
                     "lower_bound_above_truth": sum(
                         1 for r in drag if r["theta_std_m"] is None
                         and r.get("theta_lower_m") is not None
                         and r["theta_lower_m"] > r["theta_m"]),
                     "within_15_percent": sum(abs(e) <= 0.15 for e in errs),
                     "median_abs_rel_error": float(np.median(np.abs(errs))) if errs else None,
                     "max_abs_rel_error": float(np.max(np.abs(errs))) if errs else None,
                     "interval_covers_truth": int(sum(cover)), "with_interval": len(cover)},
            "time_to_isolation_s": {"median": float(np.median(tti)) if tti else None,
                                    "max": float(np.max(tti)) if tti else None,
                                    "within_s": window_s},
            "confusion": conf}
    return {"by_sensors": out}


def _write(out: Path, rows, tables, summary) -> None:
    import h5py
    with atomic_path(out / "results.h5") as tmp, h5py.File(tmp, "w") as h:
        h.attrs.update(provenance())
        h.attrs["summary"] = json.dumps(summary)
        g = h.create_group("cases")
        str_keys = ("kind", "truth", "status", "answer", "reason", "inflow", "sensors")
        num_keys = ("line", "theta_m", "detection_s", "theta_hat_m", "theta_std_m",
                    "theta_lower_m", "theta_upper_m",
                    "onset_error_s", "time_to_isolation_s", "seconds_60", "cpu_seconds_60",
                    "wind_m_s", "seed")
        bool_keys = ("distinguishable", "detectable", "slack_at_theta", "size_identifiable",
                     "correct", "confident_wrong")
        for k in str_keys:
            g.create_dataset(k, data=np.array([str(r.get(k) or "") for r in rows],
                                              dtype=h5py.string_dtype()))
        for k in num_keys:
            g.create_dataset(k, data=np.array([np.nan if r.get(k) is None else float(r[k])
                                               for r in rows]))
        for k in bool_keys:
            g.create_dataset(k, data=np.array([bool(r.get(k)) for r in rows]))
        for k in ("theta_m", "theta_hat_m", "theta_std_m", "theta_lower_m", "theta_upper_m"):
            g[k].attrs["units"] = "m"
        g["theta_upper_m"].attrs["description"] = "NaN: no upper bound (the line is slack)"
        for k in ("detection_s", "onset_error_s", "time_to_isolation_s", "seconds_60",
                  "cpu_seconds_60"):
            g[k].attrs["units"] = "s"
        g["wind_m_s"].attrs["units"] = "m/s"
        g.attrs["candidates"] = json.dumps([r["candidates"] for r in rows])
        t = h.create_group("isolability")
        for k, tab in tables.items():
            t.attrs[k] = json.dumps(tab)


def _figures(out: Path, rows, sensors) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = LABELS + ("partial", "undetermined")
    fig, axes = plt.subplots(1, len(sensors), figsize=(6.5 * len(sensors), 4.8), squeeze=False)
    for ax, s in zip(axes[0], sensors):
        M = np.zeros((len(LABELS), len(cols)))
        for r in rows:
            if r["sensors"] != s or r["status"] == "not detected":
                continue
            a = r["answer"] if r["status"] == "isolated" else r["status"]
            M[LABELS.index(r["truth"]), cols.index(a if a in cols else "undetermined")] += 1
        ax.imshow(M, cmap="Blues")
        for i in range(M.shape[0]):
            for j in range(M.shape[1]):
                if M[i, j]:
                    ax.text(j, i, f"{M[i, j]:.0f}", ha="center", va="center", fontsize=8)
        ax.set_xticks(range(len(cols)), cols, rotation=40, fontsize=8)
        ax.set_yticks(range(len(LABELS)), LABELS, fontsize=8)
        ax.set_xlabel("answer")
        ax.set_ylabel("true fault")
        ax.set_title(f"sensors {s}: alarmed cases", fontsize=9)
    fig.tight_layout()
    with atomic_path(out / "confusion.png") as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for s, mk in zip(sensors, "os^"):
        rr = [r for r in rows if r["sensors"] == s and r["correct"] and r["kind"] == "anchor"
              and r["theta_hat_m"] is not None]
        if not rr:
            continue
        x = [r["theta_m"] + (r["wind_m_s"] - 16) * 1.5 for r in rr]
        y = [r["theta_hat_m"] for r in rr]
        e = [1.96 * r["theta_std_m"] if r["theta_std_m"] else 0 for r in rr]
        ax.errorbar(x, y, yerr=e, fmt=mk, ms=4, lw=0.7, capsize=2, label=s)
    ax.plot([0, 300], [0, 300], "k--", lw=0.7)
    ax.set_xlabel("true anchor drag [m] (offset by wind)")
    ax.set_ylabel("estimate [m] (95 % bars; slack lines: lower bound only)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    with atomic_path(out / "size_errors.png") as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)


def _summary_md(path: Path, s: dict) -> None:
    lines = [f"# fowtfd: isolation and identification after the alarm", "",
             f"Winds {s['winds_m_s']} m/s, inflows {s['inflows']}, lines {s['lines']}, drags "
             f"{s['drags_m']} m, {s['seeds']} seed(s), window {s['window_s']:g} s after the "
             f"alarm, JONSWAP Hs {SEA['hs']} m, Tp {SEA['tp']} s.", "",
             "| sensors | alarmed | distinguishable | right line+kind | confident in "
             "not-distinguishable | confident wrong | taut drags sized within 15 % | median time to "
             "isolation [s] |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for k, v in s["by_sensors"].items():
        frac = "-" if v["correct_fraction"] is None else f"{100 * v['correct_fraction']:.1f} %"
        tti = v["time_to_isolation_s"]["median"]
        lines.append(f"| {k} | {v['alarmed']}/{v['cases']} | {v['distinguishable_cases']} | "
                     f"{v['correct_in_distinguishable']} ({frac}) | "
                     f"{v['confident_in_not_distinguishable']}/{v['not_distinguishable_cases']}"
                     f" | {v['confident_wrong_total']} | {v['size']['within_15_percent']}/"
                     f"{v['size']['taut_cases']} ({v['size']['lower_bound_only']} lower bound only) | "
                     f"{'-' if tti is None else f'{tti:g}'} |")
    it = s["isolation_seconds"]
    fmt = lambda v: "-" if v is None else f"{v:.2f}"
    lines += ["", f"Isolation of {s['window_s']:g} s of data: wall median {fmt(it['median'])} s, "
              f"max {fmt(it['max'])} s; CPU median {fmt(it['cpu_median'])} s, max "
              f"{fmt(it['cpu_max'])} s. Total {s['seconds']:.0f} s."]
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines) + "\n")
