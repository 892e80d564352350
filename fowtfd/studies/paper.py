"""The paper's case study (its section 4), end to end from the package's own data.

Chain: shipped hydrodynamic database -> identification (cached) -> linearization at the wind
speed -> Kalman observer -> healthy calibration runs of the plant (their own wave seeds) ->
residual statistics and threshold -> the healthy test run and the fault runs -> detection.

Runs: constant wind (16 m/s), JONSWAP Hs 2.66 m, Tp 7.42 s, 1600 s at 0.1 s, faults at 1500 s.
Load cases (the paper's Table 2): 1 fairlead fault of line 1, 2 anchor fault of line 1
(theta 150 m), 3 fairlead fault of line 2, 4 anchor fault of line 2 (theta 250 m); other lines
(``lines``) get cases numbered on from 5, anchor slide ``theta`` (150 m).

Measurements are the plant's outputs plus seeded Gaussian sensor noise of the observer's
measurement standard deviations (``sensor_noise=True``; the paper's FAST outputs had none, and a
detector that only works on noise-free signals is of no use on a turbine).  The observer and the
statistics skip the first ``settle_s`` (200 s: the sea's 60 s ramp and the observer's start).

Seeds: the test runs (healthy and faulty) use ``seed``; calibration runs ``seed + 1000 + i``;
the Monte Carlo healthy runs ``seed + 2000 + i``; sensor noise ``seed``-derived per run.  The same
arguments give bit-identical results.
"""

from __future__ import annotations

import dataclasses
import json
import time
from pathlib import Path

import numpy as np

from .. import fd
from ..config import Config, load_config
from ..errors import InputError
from ..identify import identification_for
from ..io import atomic_path, dataset, provenance
from ..linearize import linearize
from ..linearize.reduce import observer_model
from ..models.fowt import unit_of
from ..models.hydro.database import database_for
from ..models.inflow.wind import run_wind
from ..models.mooring.faults import Fault, FaultKind
from ..models.mooring.moordyn import check_moordyn
from ..observer import design_observer
from ..plots.paper import paper_figures
from ..runs.engine import Engine, PlantSpec, default_workers
from ..runs.signals import SEA, WIND_SOURCES, calibration_residuals, measured, observe
from ..targets.observer_c import build
from .settings import PaperSettings
from ..runs.progress import step_logger

__all__ = ["PAPER_CASES", "PaperSettings", "run_paper_study", "load_cases",
           "calibration_residuals", "measured", "WIND_SOURCES"]

#: case -> (line, kind, theta_m, the paper's detection time [s])
PAPER_CASES = {1: (1, "fairlead", None, 6.0), 2: (1, "anchor", 150.0, 2.6),
               3: (2, "fairlead", None, 1.4), 4: (2, "anchor", 250.0, 2.3)}


def load_cases(lines, theta: float, n_lines: int) -> list[dict]:
    """The load cases for ``lines`` (1-based): the paper's numbering for lines 1 and 2."""
    cases, nxt = [], 5
    for line in lines:
        if not (isinstance(line, int) and 1 <= line <= n_lines):
            raise InputError("--lines", line, f"line numbers in 1..{n_lines}")
        for kind in ("fairlead", "anchor"):
            paper = [(c, v) for c, v in PAPER_CASES.items() if v[0] == line and v[1] == kind]
            if paper:
                c, (_, _, th, t_paper) = paper[0]
            else:
                c, th, t_paper = nxt, (theta if kind == "anchor" else None), None
                nxt += 1
            cases.append({"case": c, "line": line, "fault": kind, "theta_m": th,
                          "paper_detection_time_s": t_paper})
    return sorted(cases, key=lambda c: c["case"])


def _run_one(plant, spec):
    wind, duration_s, s, faults, inflow = spec
    field = None
    if inflow is not None:              # turbulence: each run its own field (seeded)
        opts = dict(inflow)
        # the run's turbulence seed is offset from the study's as its wave seed is
        opts["turbulence_seed"] += s - opts.pop("study_seed")
        field = run_wind(plant.config, wind=wind, duration_s=duration_s, **opts)
    return plant.run(wind=wind if field is None else field, duration_s=duration_s, seed=s,
                     faults=faults, **SEA)


def _plant_runs(engine, specs: dict, wind: float, duration_s: float, progress: bool,
                inflow: dict | None = None):
    """Every plant run of the study, ``{key: (seed, faults)}``, yielded in order as
    ``SimulationResult``s (a generator, so that a long Monte Carlo is not held in memory), on the
    campaign engine (:class:`fowtfd.runs.engine.Engine`: in this process, or on dask
    workers, each with its own compiled plant).  The runs are submitted now, so that the workers
    run them while this process designs the observer.  Each run is seeded, so the results do not
    depend on the number of workers.  Closing the generator closes the engine."""
    keys = list(specs)
    args = [(wind, duration_s, specs[k][0], tuple(specs[k][1]), inflow) for k in keys]
    results = engine.map(_run_one, args)

    def ordered():
        try:
            for i, (k, res) in enumerate(zip(keys, results)):
                _log(f"plant run {i + 1}/{len(keys)} done ({engine.where}): {k}", progress)
                yield res
        finally:                    # consumed, closed or collected: the cluster goes
            engine.close()
    return ordered()


_log = step_logger("study paper")


def run_paper_study(config: Config | None = None, out_dir: str | Path = "results/paper",
                    settings: PaperSettings | None = None, **kwargs) -> dict:
    """The paper's case study, end to end (the module's description).

    Parameters
    ----------
    config : Config, optional
        The configuration (default: the built-in one).
    out_dir : str or Path
        Where ``results.h5``, the figures, ``summary.md`` and ``summary.json`` are written.
    settings : PaperSettings, optional
        The study's settings (default: ``PaperSettings()``).
    **kwargs
        Fields of :class:`~fowtfd.studies.settings.PaperSettings` replacing those of
        ``settings`` (an unknown one is an :class:`~fowtfd.errors.InputError`).

    Returns
    -------
    dict
        The summary (also ``summary.json``).
    """
    t0 = time.perf_counter()
    st = PaperSettings.resolve(settings, kwargs)
    config = config if config is not None else load_config()
    cases = load_cases(list(st.lines), st.theta, config.mooring.n_lines)
    if st.mooring == "moordyn":     # before any work (the plant checks them when it is built)
        check_moordyn(config, segments=st.segments, dt_internal=st.moordyn_dt,
                      grounded_m=st.grounded_m, anchor_fault=st.anchor_fault)
    inflow = _inflow(config, st)
    out = Path(out_dir)
    dt = config.plant.output_step_s
    k_settle, k_fault = int(round(st.settle_s / dt)), int(round(st.fault_time_s / dt))

    # --- every plant run (seeded: the results do not depend on how many processes run them),
    # submitted first: the workers start and run them while this process designs the observer
    faults, specs = _design(st, cases)
    engine, results, lin, obs = _start(config, st, specs, inflow, out, dt)
    stats, det = _calibrate(results, obs, st, k_settle)
    obs = obs.with_detector(det)
    thr = det.threshold
    runs = _test_runs(results, obs, st, cases, faults)
    healthy_d = runs["healthy"][3]["d"]
    healthy_fa = fd.false_alarms(healthy_d, thr, start_index=k_settle)
    _detections(runs, cases, thr, k_settle, k_fault, dt, st.persistence)
    vaf, y_lin = _linear_vs_plant(runs["healthy"], lin, dt, k_settle)
    mc = _monte_carlo(results, obs, st, thr, k_settle)
    results.close()                 # every run consumed: the workers are stopped
    c_check = _c_check(obs, runs, stats, thr, k_fault, dt, st)

    seconds = time.perf_counter() - t0
    summary = {
        "wind_speed_m_s": st.wind, "seed": st.seed, "far": st.far, "threshold": thr,
        "method": st.method, "mooring": st.mooring, "plant_runs_on": engine.where,
        **({"moordyn": {"segments": st.segments, "dt_internal_s": st.moordyn_dt,
                        "grounded_m": st.grounded_m, "anchor_fault": st.anchor_fault}}
           if st.mooring == "moordyn" else {}),
        "persistence": st.persistence, "sensor_noise": st.sensor_noise,
        "wind": {"observer_wind": st.observer_wind, **({"source": "constant"} if inflow is None
                 else {k: v for k, v in inflow.items() if k != "study_seed"}),
                 "healthy_run": runs["healthy"][0].wind_info},
        "sensors": dataclasses.asdict(config.sensors),
        "healthy": {"samples": int(len(healthy_d) - k_settle), "false_alarms": healthy_fa,
                    "false_alarms_per_hour": healthy_fa / ((st.duration_s - st.settle_s) / 3600)},
        "vaf_percent": vaf, "load_cases": cases, "calibration": {**stats.to_dict(),
                                                                "runs": st.calibration_runs},
        "monte_carlo": mc, "c_observer": c_check, "observer_states": obs.n,
        "observer_spectral_radius": obs.spectral_radius, "delay_s": lin.delay_s,
        "operating_point": lin.operating_point, "seconds": seconds, "out_dir": str(out)}
    _write_all(out, runs, thr, summary, dt, lin, y_lin, k_settle, st.fault_time_s, cases)
    return summary


def _inflow(config, st: PaperSettings) -> dict | None:
    """The plant's turbulent inflow options (``None``: constant wind), checked once here,
    before any plant run (a bad class or file fails fast)."""
    if st.turbulence is None and st.ti is None and st.wind_file is None:
        return None
    inflow = {"turbulence": st.turbulence, "ti": st.ti, "wind_file": st.wind_file,
              "turbulence_seed": st.seed if st.turbulence_seed is None else st.turbulence_seed,
              "study_seed": st.seed}
    probe = dict(inflow)
    probe.pop("study_seed")
    run_wind(config, wind=st.wind, duration_s=st.duration_s, **probe)
    return inflow


def _design(st: PaperSettings, cases: list) -> tuple[dict, dict]:
    """The faults of the load cases and every plant run, ``{key: (seed, faults)}``, in the
    order they are consumed: calibration, healthy, the cases, Monte Carlo."""
    faults = {}
    for c in cases:
        kind = FaultKind.FAIRLEAD if c["fault"] == "fairlead" else FaultKind.ANCHOR
        faults[c["case"]] = Fault(line=c["line"], kind=kind, magnitude_m=c["theta_m"] or 0.0,
                                  time_s=st.fault_time_s)
    seed = st.seed
    specs = {f"calibration {i + 1} (seed {seed + 1000 + i})": (seed + 1000 + i, ())
             for i in range(st.calibration_runs)}
    specs[f"healthy (seed {seed})"] = (seed, ())
    specs.update({f"case {c}: {flt}": (seed, (flt,)) for c, flt in faults.items()})
    specs.update({f"Monte Carlo {i + 1} (seed {seed + 2000 + i})": (seed + 2000 + i, ())
                  for i in range(st.healthy_runs)})
    return faults, specs


def _start(config, st: PaperSettings, specs: dict, inflow, out: Path, dt: float):
    """The engine with every plant run submitted, then (while they run) the observer:
    ``(engine, results, linear model, observer)``; once the runs are consumed, the results'
    generator closes the engine."""
    options = dict(segments=st.segments, dt_internal=st.moordyn_dt, grounded_m=st.grounded_m,
                   anchor_fault=st.anchor_fault) if st.mooring == "moordyn" else {}
    workers = None if st.scheduler is not None else \
        default_workers(len(specs)) if st.jobs is None else max(1, min(st.jobs, len(specs)))
    _log("the plant runs: " + ("in this process (the plant compiled once, cached)"
                               if workers == 1 else "starting dask workers"), st.progress)
    engine = Engine(PlantSpec.of(config, st.mooring, **options), workers=workers,
                    scheduler=st.scheduler)
    try:
        out.mkdir(parents=True, exist_ok=True)
        results = _plant_runs(engine, specs, st.wind, st.duration_s, st.progress, inflow)
        db = database_for(config)
        _log("identification (cached after the first run)", st.progress)
        ident = identification_for(db, config.platform.identification_file)
        _log(f"linearizing at {st.wind} m/s", st.progress)
        lin = observer_model(linearize(config, st.wind, ident=ident, db=db), config)
        obs = design_observer(lin, dt=dt)
    except BaseException:
        engine.close()
        raise
    return engine, results, lin, obs


def _residuals(run, obs, st: PaperSettings, run_id: int) -> tuple:
    """``(run, U, Y, observer output)`` of one plant run."""
    return (run, *observe(run, obs, st.seed, run_id, st.sensor_noise, st.observer_wind))


def _calibrate(results, obs, st: PaperSettings, k_settle: int):
    """The residual statistics of the calibration runs and the detector set on them."""
    stats = fd.calibrate([_residuals(next(results), obs, st, 1000 + i)[3]["z"][k_settle:]
                          for i in range(st.calibration_runs)])
    return stats, fd.detector_params(stats, st.far, st.method)


def _test_runs(results, obs, st: PaperSettings, cases, faults) -> dict:
    """The healthy test run and the fault runs: ``{name: (run, U, Y, output, fault)}``."""
    runs = {"healthy": (*_residuals(next(results), obs, st, 0), None)}
    for c in cases:
        runs[f"case_{c['case']}"] = (*_residuals(next(results), obs, st, c["case"]),
                                     faults[c["case"]])
    return runs


def _detections(runs, cases, thr, k_settle, k_fault, dt, persistence) -> None:
    """Each case's detection time, false alarms before the fault and largest distance after
    it (into ``cases``)."""
    for c in cases:
        o = runs[f"case_{c['case']}"][3]
        c["detection_time_s"] = fd.detect(o["d"], thr, k_fault, dt, persistence)
        c["false_alarms_before_fault"] = fd.false_alarms(o["d"], thr, stop_index=k_fault,
                                                        start_index=k_settle)
        c["d_max_after_fault"] = float(np.max(o["d"][k_fault:]))


def _linear_vs_plant(healthy, lin, dt, k_settle):
    """The linear model against the plant on the healthy run (the paper's Fig. 3): the
    variance accounted for per output [%] and the model's outputs."""
    run, U, _, _, _ = healthy
    y_lin = lin.simulate(U - lin.u_op, dt)
    vaf = {}
    for k, name in enumerate(lin.output_names):
        ref = run.outputs[name][k_settle:] - lin.y_op[k]
        vaf[name] = float(100 * (1 - np.var(y_lin[k_settle:, k] - ref) / np.var(ref)))
    return vaf, y_lin


def _monte_carlo(results, obs, st: PaperSettings, thr, k_settle) -> dict | None:
    """The Monte Carlo false-alarm rate of the healthy runs (``None`` without them)."""
    if not st.healthy_runs:
        return None
    exceed, total, per_run = 0, 0, []
    for i in range(st.healthy_runs):
        dd = _residuals(next(results), obs, st, 2000 + i)[3]["d"][k_settle:]
        exceed += int(np.sum(dd > thr))
        total += len(dd)
        per_run.append(fd.false_alarms(dd, thr))
    return {"runs": st.healthy_runs, "samples": total, "exceedances": exceed,
            "empirical_rate": exceed / total, "design_rate": st.far,
            "chebyshev_bound": st.far, "false_alarms_per_run": per_run,
            "note": "the Chebyshev bound is the design rate: P(d - mu_d >= alpha S_d) <= far"}


def _c_check(obs, runs, stats, thr, k_fault, dt, st: PaperSettings) -> dict | None:
    """The generated C observer against the Python one on every run (and the float32 build
    against the float64 one); ``None`` when not asked."""
    if not (st.check_c or st.float32):
        return None
    _log("compiling the generated C observer (cached)", st.progress)
    comp = build(obs)
    worst, same = 0.0, True
    for key in runs:
        _, U, Y, o, _ = runs[key]
        comp.reset()
        oc = comp.run(U, Y)
        worst = max(worst, float(np.max(np.abs(oc["d"] - o["d"]))),
                    float(np.max(np.abs(oc["z"] - o["z"]))))
        same &= bool(np.array_equal(oc["alarm"], o["alarm"]))
    c_check = {"max_abs_difference": worst, "alarms_identical": same}
    if st.float32:
        c_check["float32"] = _float32_check(obs, comp, runs, stats, thr, k_fault, dt,
                                            st.persistence, st.progress)
    return c_check


def _write_all(out, runs, thr, summary, dt, lin, y_lin, k_settle, fault_time_s, cases) -> None:
    """``results.h5``, the figures, ``summary.md`` and ``summary.json`` (the file list added
    to ``summary``)."""
    _write_results(out / "results.h5", runs, thr, summary, dt, lin, y_lin)
    paper_figures(out, runs, thr, lin, y_lin, fault_time_s, cases)
    _summary_md(out / "summary.md", summary)
    summary["files"] = [str(out / n) for n in ("results.h5", "fig3_linear_vs_plant.png",
                                                "fig4_detection.png", "summary.md")]
    with atomic_path(out / "summary.json") as tmp:
        tmp.write_text(json.dumps(summary, indent=2))


def _float32_check(obs, comp64, runs, stats, thr, k_fault, dt, persistence, progress) -> dict:
    """Every run through the float32 build of the generated library against the float64 one:
    the worst residual difference in units of each residual's healthy standard deviation (the
    calibration's), alarms and detection times."""
    _log("compiling the float32 C observer (cached)", progress)
    comp32 = build(obs, float32=True)
    std = np.sqrt(np.diag(stats.sigma))
    worst = np.zeros(len(std))
    same, det32 = True, {}
    for key in runs:
        _, U, Y, _, _ = runs[key]
        comp64.reset()
        comp32.reset()
        o64, o32 = comp64.run(U, Y), comp32.run(U, Y)
        worst = np.maximum(worst, np.max(np.abs(o32["z"].astype(float) - o64["z"]), axis=0) / std)
        same &= bool(np.array_equal(o32["alarm"], o64["alarm"]))
        if key.startswith("case_"):
            det32[key] = fd.detect(o32["d"].astype(float), thr, k_fault, dt, persistence)
    return {"max_residual_difference_over_healthy_std": dict(zip(obs.output_names,
                                                                 map(float, worst))),
            "worst": float(worst.max()), "target": 0.01, "alarms_identical": same,
            "detection_time_s": det32}


#: The observer's datasets of every run in results.h5: name, units ("": the outputs'), what.
_OBSERVER_DATASETS = (
    ("y_hat", "", "the observer's output estimate, columns as measured_y"),
    ("z", "", "the innovation measured_y - y_hat, columns as measured_y"),
    ("d", "1", "the Mahalanobis distance of the innovation (the detector's statistic)"),
    ("alarm", "1", "the detector's alarm per sample (1: alarm)"),
    ("status", "1", "the detector's status code per sample"))
_PREVIEW_UNITS = {"wave_elevation_preview": "m"}


def _column_units(names) -> str:
    """The SI units of named columns, in order (comma-separated)."""
    return ", ".join(unit_of(n) or _PREVIEW_UNITS.get(n, "SI") for n in names)


def _write_results(path, runs, thr, summary, dt, lin, y_lin):
    import h5py
    y_units = _column_units(lin.output_names)
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as h:
        h.attrs["summary"] = json.dumps(summary)
        h.attrs.update(provenance())
        h.attrs["threshold"] = thr
        for name, (run, U, Y, o, flt) in runs.items():
            g = h.create_group(f"runs/{name}")
            g.attrs["fault"] = str(flt) if flt else ""
            dataset(g, "time", run.time, units="s", description="sample times of the run")
            for k in ("rotor_speed", "surge", "pitch", "blade_pitch", "generator_torque") + tuple(
                    k for k in run.outputs if k.startswith("fairlead")):
                dataset(g, f"plant/{k}", run.outputs[k], units=unit_of(k),
                        description=f"the nonlinear plant's {k} (noise-free)")
            dataset(g, "measured_y", Y, units=y_units,
                    description="the measured outputs (sensor noise on) given to the observer"
                    ).attrs["columns"] = json.dumps(list(lin.output_names))
            dataset(g, "inputs_u", U, units=_column_units(lin.input_names),
                    description="the inputs given to the observer").attrs["columns"] = json.dumps(
                list(lin.input_names))
            for k, un, what in _OBSERVER_DATASETS:
                dataset(g, k, o[k], units=un or y_units, description=what)
        dataset(h, "runs/healthy/linear_model_y", y_lin + lin.y_op, units=y_units,
                description="the wave-excited linear model's outputs on the healthy run "
                            "(absolute: operating point added), columns as measured_y")


def _moordyn_text(s: dict) -> str:
    md = s.get("moordyn")
    return (f" ({md['segments']}-segment resolution, {md['grounded_m']:g} m grounded section, "
            f"dtM {1e3 * md['dt_internal_s']:g} ms, anchor fault: {md['anchor_fault']})"
            if md else "")


def _summary_md(path, s):
    rows = ["| case | line | fault | theta [m] | detection time [s] | paper [s] |",
            "| --- | --- | --- | --- | --- | --- |"]
    for c in s["load_cases"]:
        det = "not detected" if c["detection_time_s"] is None else f"{c['detection_time_s']:.1f}"
        paper = "-" if c["paper_detection_time_s"] is None else f"{c['paper_detection_time_s']:g}"
        rows.append(f"| {c['case']} | {c['line']} | {c['fault']} | {c['theta_m'] or '-'} | "
                    f"{det} | {paper} |")
    vaf = ", ".join(f"{k} {v:.1f} %" for k, v in s["vaf_percent"].items())
    mc = s["monte_carlo"]
    text = f"""# fowtfd: the paper's case study

Wind {s['wind_speed_m_s']} m/s, JONSWAP Hs 2.66 m, Tp 7.42 s, 1600 s at 0.1 s, faults at 1500 s;
plant mooring: {s['mooring']}{_moordyn_text(s)};
wave seed {s['seed']}; sensor noise {'on' if s['sensor_noise'] else 'off'}.
Threshold ({s['method']}, design false-alarm rate {s['far']}): d > {s['threshold']:.3f}
(healthy d: mean {s['calibration']['d_mean']:.3f}, std {s['calibration']['d_std']:.3f},
{s['calibration']['samples']} samples from {s['calibration']['runs']} calibration runs).

## Detection times

{chr(10).join(rows)}

False alarms in the healthy test run (after the first 200 s): {s['healthy']['false_alarms']}.
Linear model vs plant, variance accounted for: {vaf}.
{'' if mc is None else f"Monte Carlo: {mc['runs']} healthy runs, empirical rate {mc['empirical_rate']:.2e} per sample (design {mc['design_rate']})."}
{'' if s['c_observer'] is None else f"Generated C observer vs Python: max |difference| {s['c_observer']['max_abs_difference']:.2e}, alarms identical: {s['c_observer']['alarms_identical']}."}
{'' if not (s['c_observer'] or {}).get('float32') else f"float32 C library vs float64: residuals within {100 * s['c_observer']['float32']['worst']:.3f} % of their healthy std, alarms identical: {s['c_observer']['float32']['alarms_identical']}."}

Total time {s['seconds']:.1f} s.
"""
    with atomic_path(path) as tmp:
        tmp.write_text(text)
