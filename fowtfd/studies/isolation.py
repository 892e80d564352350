"""Isolation and identification after the alarm, over lines, faults, drags, winds, inflows, seeds.

For every mean wind and inflow (constant wind, or IEC turbulence of a class) and every
measurement set (:data:`fowtfd.fd.isolability.SENSOR_SETS`):

1. the fault model (linear model, isolation observer, exact fault inputs) at that wind;
2. one healthy calibration run (wave and turbulence seed ``seed + 1000``): the innovations'
   mean, covariance and colour (:func:`fowtfd.fd.isolation.calibrate`) and the paper's detector
   on them (Mahalanobis distance, Chebyshev threshold at ``far``);
3. the isolability table with that covariance (:func:`fowtfd.fd.isolability.isolability_table`):
   each case is *distinguishable* or not, *detectable* or not, before any fault run;
4. the fault runs: line 1-3 x {fairlead break, anchor drag of each of ``drags``} x ``seeds``
   (wave and turbulence seed ``seed + i``), fault at ``fault_time_s``; the alarm is the
   detector's first exceedance from the fault on (within ``max_delay_s``); the isolator
   (:func:`fowtfd.fd.isolation.isolate_sequential`) decides on the data up to 10, 20, 30, 45,
   60 s after the alarm (the first window that isolates: the time from alarm to isolation) and
   sizes a drag on ``size_window_s`` after the alarm.

**On the campaign engine** (:class:`fowtfd.runs.engine.Engine`): the calibrations,
then the fault runs, each one task (the plant run and the isolation with every measurement
set), in this process below :data:`~fowtfd.runs.engine.MIN_RUNS_FOR_CLUSTER` runs, else on a dask
``LocalCluster`` (``jobs``) or an existing scheduler (``scheduler``).  Every run is seeded, so
the rows do not depend on where they ran.  **Resumable**: each finished fault run's rows are
written at once (``rows/<case>.json``, atomically); a study started again in the same ``out_dir``
with the same settings (``study.json``) runs only the missing ones (the calibrations, seeded, are
recomputed).  Progress (done, rate, ETA) on stderr.

The instruments are ``[sensors]`` with noise; the observer is given the rotor-effective wind and
the previewed elevation (the paper's assumptions, :func:`fowtfd.runs.signals.measured`).

Outputs in ``out_dir``: ``summary.json`` (returned), ``summary.md``, ``results.h5`` (one row per
case and sensor set, the isolability tables as JSON attributes), ``confusion.png`` and
``size_errors.png``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import time
from pathlib import Path

import numpy as np

from .. import fd
from ..config import Config, load_config
from ..errors import InputError
from ..fd.isolability import fault_model, isolability_table
from ..fd.isolation import calibrate as calibrate_isolator, isolate_sequential
from ..io import atomic_path, dataset, provenance
from ..models.inflow.wind import run_wind
from ..models.mooring.faults import Fault, FaultKind
from ..plots.isolation import isolation_figures
from ..runs.engine import Engine, PlantSpec, default_workers
from ..runs.plants import config_hash
from ..runs.progress import Progress
from ..runs.signals import SEA, measured
from .settings import IsolationSettings
from ..runs.progress import step_logger

__all__ = ["run_isolation_study", "IsolationSettings"]

LABELS = ("1:fairlead", "1:anchor", "2:fairlead", "2:anchor", "3:fairlead", "3:anchor")
_FMS: dict = {}             # this process's fault models: (config hash, wind, sensors)


_log = step_logger("study isolation")


def _fault_model(ctx: dict, wind: float, sensors: str):
    """This process's fault model of ``wind`` and ``sensors`` (built once, kept)."""
    key = (ctx["config_hash"], float(wind), sensors)
    if key not in _FMS:             # its database and identification: the configuration's
        _FMS[key] = fault_model(ctx["config"], wind, sensors=sensors)
    return _FMS[key]


def _plant_run(plant, ctx, wind, inflow, s, dur, faults=()):
    f = None if inflow == "constant" else run_wind(
        ctx["config"], wind=wind, duration_s=dur, turbulence=inflow, turbulence_seed=s)
    run = plant.run(wind=wind if f is None else f, duration_s=dur, seed=s,
                    faults=tuple(faults), **SEA)
    if run.status != "ok":
        raise RuntimeError(f"plant run {run.status} ({wind:g} m/s, {inflow}, seed {s})")
    return run


def _calibration_task(plant, spec: dict, ctx: dict) -> dict:
    """One wind and inflow: the healthy run, each sensor set's calibration, detector and
    isolability table (on the engine)."""
    wind, inflow = spec["wind"], spec["inflow"]
    healthy = _plant_run(plant, ctx, wind, inflow, ctx["seed"] + 1000, ctx["calibration_s"])
    k_settle = int(round(ctx["settle_s"] / plant.dt))
    out = {"cal": {}, "det": {}, "tables": {}}
    for s in ctx["sensors"]:
        fm = _fault_model(ctx, wind, s)
        U, Y = measured(healthy, fm.obs, ctx["seed"], 1000)
        z = fm.obs.run(U, Y)["z"][k_settle:]
        out["cal"][s] = calibrate_isolator(fm, [z], window_s=ctx["window_s"])
        out["det"][s] = fd.detector_params(fd.calibrate([z]), ctx["far"])
        out["tables"][s] = isolability_table(fm, window_s=ctx["window_s"], drags=ctx["drags"],
                                             sigma=out["cal"][s].sigma,
                                             gamma=out["cal"][s].gamma)
    return out


def _fault_task(plant, spec: dict, ctx: dict, cals: dict) -> dict:
    """One fault run and its isolation with every sensor set (on the engine): the rows."""
    t0, c0 = time.perf_counter(), time.process_time()
    wind, inflow, line, kind, theta = (spec[k] for k in ("wind", "inflow", "line", "kind",
                                                         "theta"))
    cal = cals[f"{wind:g}/{inflow}"]
    flt = Fault(line=line, kind=FaultKind(kind), magnitude_m=theta, time_s=ctx["fault_time_s"])
    run = _plant_run(plant, ctx, wind, inflow, spec["seed"], ctx["duration_s"], (flt,))
    dt = plant.dt
    k_fault = int(round(ctx["fault_time_s"] / dt))
    rows = []
    for s in ctx["sensors"]:
        row = _one_case(_fault_model(ctx, wind, s), cal["cal"][s], cal["det"][s], run,
                        spec["seed"], spec["i_case"], k_fault, dt, ctx, cal["tables"][s],
                        line, kind, theta, isolate_sequential)
        row.update(wind_m_s=wind, inflow=inflow, sensors=s, seed=spec["seed"])
        rows.append(row)
    return {"key": spec["key"], "rows": json.loads(json.dumps(rows, default=_plain)),
            "wall_s": time.perf_counter() - t0, "cpu_s": time.process_time() - c0}


def _settings_hash(settings: dict) -> str:
    return hashlib.sha256(json.dumps(settings, sort_keys=True).encode()).hexdigest()[:16]


def run_isolation_study(config: Config | None = None, out_dir: str | Path = "results/isolation",
                        settings: IsolationSettings | None = None, **kwargs) -> dict:
    """Isolation and identification after the alarm (the module's description).

    Parameters
    ----------
    config : Config, optional
        The configuration (default: the built-in one).
    out_dir : str or Path
        The study's directory (resumable: ``study.json``, ``rows/``, then the outputs).
    settings : IsolationSettings, optional
        The study's settings (default: ``IsolationSettings()``).
    **kwargs
        Fields of ``IsolationSettings`` replacing those of ``settings`` (an unknown one is an
        :class:`~fowtfd.errors.InputError`).

    Returns
    -------
    dict
        The summary (also ``summary.json``).
    """
    t_start = time.perf_counter()
    st = IsolationSettings.resolve(settings, kwargs)
    config = config if config is not None else load_config()
    if any("tension" in s for s in st.sensors) and not config.sensors.tension_cells:
        # the fairlead load cells are read only where fitted (the other channels' noise is
        # drawn from their own seeds, so it is the same with or without them)
        config = dataclasses.replace(config, sensors=dataclasses.replace(config.sensors,
                                                                          tension_cells=True))
    ctx, cases = _context(config, st)
    out = Path(out_dir)
    rows_dir = _open_study(out, ctx, st)
    specs = [{"key": (f"{wind:g}_{inflow}_{line}{kind}" + (f"{theta:g}" if kind == "anchor"
                                                            else "") + f"_s{st.seed + i}"),
              "wind": float(wind), "inflow": inflow, "i_case": i_case, "line": line,
              "kind": kind, "theta": theta, "seed": st.seed + i}
             for wind in st.winds for inflow in st.inflows
             for i_case, (line, kind, theta) in enumerate(cases) for i in range(st.seeds)]
    cals, n_todo, where = _engine_runs(config, st, ctx, specs, rows_dir)
    summary, rows, tables = _collect(st, specs, rows_dir, cals, n_todo, where, t_start)
    _write(out, rows, tables, summary)
    isolation_figures(out, rows, st.sensors, LABELS)
    summary["files"] = [str(out / f) for f in ("results.h5", "summary.json", "summary.md",
                                               "confusion.png", "size_errors.png")]
    with atomic_path(out / "summary.json") as tmp:
        tmp.write_text(json.dumps(summary, indent=2))
    _summary_md(out / "summary.md", summary)
    return summary


def _context(config, st: IsolationSettings) -> tuple[dict, list]:
    """The context every task is given, and the cases (line, kind, drag) of each wind."""
    steps = sorted({float(s) for s in st.steps_s if 0 < s < st.window_s} | {float(st.window_s)})
    duration = st.fault_time_s + st.max_delay_s + max(st.window_s, st.size_window_s) + 10.0
    cases = []
    for line in st.lines:
        cases.append((line, "fairlead", 0.0))
        cases.extend((line, "anchor", float(t)) for t in st.drags)
    ctx = {"config": config, "config_hash": config_hash(config), "sensors": tuple(st.sensors),
           "seed": st.seed, "calibration_s": st.calibration_s, "settle_s": st.settle_s,
           "window_s": st.window_s, "steps_s": steps, "size_window_s": st.size_window_s,
           "drags": tuple(st.drags), "far": st.far, "fault_time_s": st.fault_time_s,
           "max_delay_s": st.max_delay_s, "duration_s": duration}
    return ctx, cases


def _open_study(out: Path, ctx: dict, st: IsolationSettings) -> Path:
    """``out``'s rows directory; its ``study.json`` written, or checked to hold these settings."""
    settings = {k: v for k, v in ctx.items() if k != "config"}
    settings.update(winds=list(st.winds), inflows=list(st.inflows), lines=list(st.lines),
                    seeds=st.seeds)
    settings = json.loads(json.dumps(settings))
    out.mkdir(parents=True, exist_ok=True)
    rows_dir = out / "rows"
    rows_dir.mkdir(exist_ok=True)
    stored = out / "study.json"
    if stored.exists():
        old = json.loads(stored.read_text())
        if old.get("hash") != _settings_hash(settings):
            raise InputError("--out", str(out), "a new directory, or one of a study with the "
                             "same settings (this one holds a study with others: "
                             f"{stored})")
    else:
        with atomic_path(stored) as tmp:
            tmp.write_text(json.dumps({"hash": _settings_hash(settings), "settings": settings},
                                      indent=1))
    return rows_dir


def _engine_runs(config, st: IsolationSettings, ctx, specs, rows_dir):
    """The calibrations, then the fault runs not done before (each one's rows written at
    once), on the campaign engine: ``(calibrations, runs done now, where)``."""
    done = {p.stem for p in rows_dir.glob("*.json")}
    todo = [sp for sp in specs if sp["key"] not in done]
    n_cal = len(st.winds) * len(st.inflows)
    workers = None if st.scheduler is not None else default_workers(len(todo) + n_cal) \
        if st.jobs is None else max(1, min(st.jobs, len(todo) + n_cal))
    _log(f"{len(specs)} fault runs ({len(specs) - len(todo)} done before), {n_cal} "
         f"calibrations, sensors {', '.join(st.sensors)}: "
         + ("in this process" if workers == 1 else "starting dask workers"), st.progress)
    with Engine(PlantSpec.of(config), workers=workers, scheduler=st.scheduler) as engine:
        sctx = engine.share(ctx)
        cal_specs = [{"wind": float(w), "inflow": inf} for w in st.winds for inf in st.inflows]
        cals = {}
        for sp, c in zip(cal_specs, engine.map(_calibration_task, cal_specs, sctx)):
            cals[f"{sp['wind']:g}/{sp['inflow']}"] = c
            _log(f"calibration {sp['wind']:g} m/s, {sp['inflow']} ({engine.where})", st.progress)
        prog = Progress(len(specs), len(specs) - len(todo), enabled=st.progress)
        n_done = 0
        if todo:
            scals = engine.share(cals)
            for res in engine.map(_fault_task, todo, sctx, scals):
                with atomic_path(rows_dir / f"{res['key']}.json") as tmp:
                    tmp.write_text(json.dumps(res))
                n_done += 1
                prog.update(n_done, min(engine.workers, len(todo) - n_done), 0, 0)
        prog.update(n_done, 0, 0, 0, final=True)
        where = engine.where
    return cals, len(todo), where


def _collect(st: IsolationSettings, specs, rows_dir, cals, n_todo, where, t_start):
    """``(summary, rows, isolability tables)`` of every run's rows."""
    rows, run_seconds, timings = [], [], []
    for sp in specs:
        res = json.loads((rows_dir / f"{sp['key']}.json").read_text())
        rows.extend(res["rows"])
        run_seconds.append((res["wall_s"], res["cpu_s"]))
    for r in rows:
        if r["seconds_60"] is not None:
            timings.append((r["seconds_60"], r["cpu_seconds_60"], r.get("decision_cpu_s"),
                            r.get("size_cpu_s")))
    keys = [(f"{w:g}/{inf}", s) for w in st.winds for inf in st.inflows for s in st.sensors]
    tables = {f"{c}/{s}": cals[c]["tables"][s] for c, s in keys}
    thresholds = {f"{c}/{s}": float(cals[c]["det"][s].threshold) for c, s in keys}
    summary = _summarise(rows, st.sensors, st.window_s)
    summary["by_fault"] = _by_fault(rows, st.sensors)
    rs = np.array(run_seconds, float)
    summary.update(winds_m_s=list(st.winds), inflows=list(st.inflows), lines=list(st.lines),
                   drags_m=list(st.drags), seeds=st.seeds, seed=st.seed, window_s=st.window_s,
                   size_window_s=st.size_window_s, fault_time_s=st.fault_time_s, far=st.far,
                   sea=SEA, sensors=list(st.sensors), detector_thresholds=thresholds,
                   isolation_seconds=_timing(timings),
                   fault_run_seconds={"runs": len(rs), "wall_median": float(np.median(rs[:, 0])),
                                      "cpu_median": float(np.median(rs[:, 1])),
                                      "cpu_total": float(rs[:, 1].sum())},
                   ran_now=n_todo, where=where, seconds=time.perf_counter() - t_start)
    summary = json.loads(json.dumps(summary, default=_plain))      # numpy scalars -> JSON
    return summary, rows, tables


def _timing(t) -> dict:
    """Wall and CPU seconds of the isolation (the whole sequence), of its decision (the
    windows up to 60 s) and of the sizing (on ``size_window_s``, drags only)."""
    def stats(v):
        v = np.array([x for x in v if x is not None], float)
        return (None, None) if not len(v) else (float(np.median(v)), float(v.max()))
    cols = list(zip(*t)) if t else [[], [], [], []]
    out = {}
    for name, v in zip(("", "cpu_", "decision_cpu_", "size_cpu_"), cols):
        out[f"{name}median"], out[f"{name}max"] = stats(v)
    return out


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


def _one_case(fm, cal, det, run, s_run, i_case, k_fault, dt, ctx, table, line, kind, theta,
              isolate):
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
           "peak_sample_distance": tr["peak_sample_distance"],
           "threshold": float(det.threshold),
           "d_max_after_fault": float(np.max(d[k_fault:k_fault + int(round(
               (ctx["max_delay_s"] + ctx["window_s"]) / dt))])),
           "size_identifiable": tr["size_identifiable"], "detection_s": td,
           "status": "not detected", "answer": None, "correct": False,
           "confident_wrong": False, "theta_hat_m": None, "theta_std_m": None,
           "theta_interval_m": None, "onset_error_s": None, "time_to_isolation_s": None,
           "candidates": [], "reason": "", "seconds_60": None,
           "cpu_seconds_60": None}
    if td is None or td > ctx["max_delay_s"]:
        row["reason"] = "no alarm within the allowed delay"
        return row
    ka = k_fault + int(round(td / dt))
    res = isolate(fm, cal, U, Y, ka, windows=ctx["steps_s"], observed=obs_out,
                  size_window_s=ctx["size_window_s"])
    row["time_to_isolation_s"] = res.detail.get("time_to_isolation_s")
    row.update({k: res.detail.get(k) for k in ("size_window_s", "taut_margin", "decision_cpu_s",
                                               "size_cpu_s", "theta_refined_m")})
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
        cover = [r["theta_lower_m"] <= r["theta_m"] <= r["theta_upper_m"] for r in sized]
        bounded = [r for r in drag if r["theta_std_m"] is not None]     # wherever the data say
        b_errs = [(r["theta_hat_m"] - r["theta_m"]) / r["theta_m"] for r in bounded]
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
                     "interval_covers_truth": int(sum(cover)), "with_interval": len(cover),
                     "all_bounded": {"cases": len(bounded),
                                     "within_15_percent": sum(abs(e) <= 0.15 for e in b_errs),
                                     "median_abs_rel_error": float(np.median(np.abs(b_errs)))
                                     if b_errs else None,
                                     "max_abs_rel_error": float(np.max(np.abs(b_errs)))
                                     if b_errs else None,
                                     "interval_covers_truth": sum(
                                         r["theta_lower_m"] <= r["theta_m"] <= r["theta_upper_m"]
                                         for r in bounded)},
                     "by_drag": {f"{t:g}": {"correct": sum(1 for r in drag if r["theta_m"] == t),
                                            "sized": sum(1 for r in bounded if r["theta_m"] == t)}
                                 for t in sorted({r["theta_m"] for r in drag})}},
            "time_to_isolation_s": {"median": float(np.median(tti)) if tti else None,
                                    "max": float(np.max(tti)) if tti else None,
                                    "within_s": window_s},
            "confusion": conf}
    return {"by_sensors": out}


def _by_fault(rows, sensors) -> dict:
    """Per sensor set and fault (line, kind, drag), over winds, inflows and seeds: how many
    runs alarmed, what the table says (detectable over the window, the largest one-sample
    distance against the detector's threshold, distinguishable) and how many were right."""
    out = {}
    for s in sensors:
        faults = {}
        for r in rows:
            if r["sensors"] != s:
                continue
            name = r["truth"] + (f":{r['theta_m']:g}" if r["kind"] == "anchor" else "")
            f = faults.setdefault(name, {"runs": 0, "alarmed": 0, "detectable": 0,
                                         "distinguishable": 0, "right": 0, "partial": 0,
                                         "confident_wrong": 0, "sized": 0, "lower_bound": 0,
                                         "peak_over_threshold": [], "detection_s": []})
            f["runs"] += 1
            f["detectable"] += bool(r["detectable"])
            f["distinguishable"] += bool(r["distinguishable"])
            f["peak_over_threshold"].append(r["peak_sample_distance"] / r["threshold"])
            if r["status"] == "not detected":
                continue
            f["alarmed"] += 1
            f["detection_s"].append(r["detection_s"])
            f["right"] += bool(r["correct"])
            f["partial"] += r["status"] == "partial"
            f["confident_wrong"] += bool(r["confident_wrong"])
            if r["correct"] and r["kind"] == "anchor":
                f["sized" if r["theta_std_m"] is not None else "lower_bound"] += 1
        for f in faults.values():
            p = f.pop("peak_over_threshold")
            f["peak_over_threshold"] = [float(min(p)), float(max(p))]
            d = f.pop("detection_s")
            f["detection_s"] = [float(min(d)), float(max(d))] if d else None
        out[s] = faults
    return out



#: ``units`` and ``description`` of the per-case datasets of results.h5 (one value per case;
#: numbers NaN where the case has none).
_CASE_ATTRS = {
    "kind": ("1", "the true fault's kind (fairlead: break, anchor: drag)"),
    "truth": ("1", "the true fault, line:kind"),
    "status": ("1", "the outcome: isolated, partial, undetermined or not detected"),
    "answer": ("1", "the isolator's answer, line:kind"),
    "reason": ("1", "why the isolator answered so"),
    "inflow": ("1", "the inflow (constant or a turbulence class)"),
    "sensors": ("1", "the sensor set"),
    "line": ("1", "the faulted line (1-based)"),
    "theta_m": ("m", "the true anchor drag (NaN: a break)"),
    "detection_s": ("s", "the detection delay after the onset"),
    "theta_hat_m": ("m", "the estimated anchor drag"),
    "theta_std_m": ("m", "the standard deviation of the estimated drag"),
    "theta_lower_m": ("m", "the lower bound of the drag's 95 % interval"),
    "theta_upper_m": ("m", "the upper bound of the drag's 95 % interval; NaN: no upper bound "
                           "(the line is slack)"),
    "onset_error_s": ("s", "the estimated onset minus the true onset"),
    "time_to_isolation_s": ("s", "the time to isolation (NaN: not isolated)"),
    "seconds_60": ("s", "wall time of the isolation sequence (60 s of data)"),
    "cpu_seconds_60": ("s", "CPU time of the isolation sequence (60 s of data)"),
    "decision_cpu_s": ("s", "CPU time of the decision"),
    "size_cpu_s": ("s", "CPU time of the size estimate"),
    "size_window_s": ("s", "the data window of the size estimate"),
    "taut_margin": ("1", "the refined size's taut-line margin (part of the signature)"),
    "peak_sample_distance": ("1", "the isolability table's largest one-sample distance of the "
                             "fault"),
    "threshold": ("1", "the per-sample detector's threshold (Mahalanobis distance)"),
    "d_max_after_fault": ("1", "the largest Mahalanobis distance after the onset"),
    "wind_m_s": ("m/s", "the mean wind speed"),
    "seed": ("1", "the run's random seed"),
    "distinguishable": ("1", "the isolability table: distinguishable from every competitor"),
    "detectable": ("1", "the isolability table: detectable over the window"),
    "slack_at_theta": ("1", "the dragged line is slack at the true drag"),
    "size_identifiable": ("1", "the drag's size is identifiable (the line taut)"),
    "correct": ("1", "the isolator's answer is the true line and kind"),
    "confident_wrong": ("1", "the isolator answered confidently and wrongly")}


def _case_attrs(key: str) -> dict:
    units, description = _CASE_ATTRS[key]
    return {"units": units, "description": description}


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
                    "decision_cpu_s", "size_cpu_s", "size_window_s", "taut_margin",
                    "peak_sample_distance", "threshold", "d_max_after_fault",
                    "wind_m_s", "seed")
        bool_keys = ("distinguishable", "detectable", "slack_at_theta", "size_identifiable",
                     "correct", "confident_wrong")
        for k in str_keys:
            dataset(g, k, np.array([str(r.get(k) or "") for r in rows],
                                   dtype=h5py.string_dtype()), **_case_attrs(k))
        for k in num_keys:
            dataset(g, k, np.array([np.nan if r.get(k) is None else float(r[k]) for r in rows]),
                    **_case_attrs(k))
        for k in bool_keys:
            dataset(g, k, np.array([bool(r.get(k)) for r in rows]), **_case_attrs(k))
        g.attrs["candidates"] = json.dumps([r["candidates"] for r in rows])
        t = h.create_group("isolability")
        for k, tab in tables.items():
            t.attrs[k] = json.dumps(tab)


def _summary_md(path: Path, s: dict) -> None:
    fmt = lambda v, f=".2f": "-" if v is None else format(v, f)
    lines = ["# fowtfd: isolation and identification after the alarm", "",
             f"Winds {s['winds_m_s']} m/s, inflows {s['inflows']}, lines {s['lines']}, drags "
             f"{s['drags_m']} m, {s['seeds']} seed(s), decision on up to {s['window_s']:g} s "
             f"after the alarm, drag size on {s['size_window_s']:g} s, JONSWAP Hs {SEA['hs']} m, "
             f"Tp {SEA['tp']} s.", "",
             "| sensors | alarmed | distinguishable | right line+kind | confident in "
             "not-distinguishable | confident wrong | taut drags sized within 15 % | all bounded "
             "sizes within 15 % (max error) | median / max time to isolation [s] |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for k, v in s["by_sensors"].items():
        frac = "-" if v["correct_fraction"] is None else f"{100 * v['correct_fraction']:.1f} %"
        t = v["time_to_isolation_s"]
        z, b = v["size"], v["size"]["all_bounded"]
        lines.append(f"| {k} | {v['alarmed']}/{v['cases']} | {v['distinguishable_cases']} | "
                     f"{v['correct_in_distinguishable']} ({frac}) | "
                     f"{v['confident_in_not_distinguishable']}/{v['not_distinguishable_cases']}"
                     f" | {v['confident_wrong_total']} | {z['within_15_percent']}/"
                     f"{z['taut_cases']} ({z['lower_bound_only']} lower bound only) | "
                     f"{b['within_15_percent']}/{b['cases']} ({fmt(b['max_abs_rel_error'], '.1%')})"
                     f" | {fmt(t['median'], 'g')} / {fmt(t['max'], 'g')} |")
    lines += ["", "Per fault (all winds, inflows and seeds): runs alarmed; the table's view "
              "(detectable over the window; the fault's largest one-sample distance over the "
              "per-sample detector's threshold); right line and kind; drags sized / lower bound "
              "only.", ""]
    for k, faults in s["by_fault"].items():
        lines += [f"**{k}**", "", "| fault | alarmed | table: detectable | peak / threshold | "
                  "right | partial | sized / lower bound |", "| --- | --- | --- | --- | --- | --- "
                  "| --- |"]
        for name, f in faults.items():
            p = f["peak_over_threshold"]
            lines.append(f"| {name} | {f['alarmed']}/{f['runs']} | {f['detectable']}/{f['runs']}"
                         f" | {p[0]:.2f}-{p[1]:.2f} | {f['right']} | {f['partial']} | "
                         + (f"{f['sized']} / {f['lower_bound']}" if ":anchor" in name else "-")
                         + " |")
        lines.append("")
    it = s["isolation_seconds"]
    lines += [f"Isolation (one core): the decision (up to {s['window_s']:g} s of data) CPU median "
              f"{fmt(it['decision_cpu_median'])} s, max {fmt(it['decision_cpu_max'])} s; the size "
              f"({s['size_window_s']:g} s) CPU median {fmt(it['size_cpu_median'])} s, max "
              f"{fmt(it['size_cpu_max'])} s; the whole sequence wall median {fmt(it['median'])} s,"
              f" max {fmt(it['max'])} s. Fault runs: {s['fault_run_seconds']['runs']}, CPU "
              f"median {s['fault_run_seconds']['cpu_median']:.1f} s each ({s['ran_now']} run "
              f"now, {s['where']}). Total {s['seconds']:.0f} s."]
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines) + "\n")
