"""The starting point for detection in turbulence: the platform's response to IEC turbulence and
what the paper's detector, calibrated as in the paper (constant wind), makes of it.

At each mean wind (12, 16, 20 m/s by default): the linear model and the Kalman observer at that
wind, the paper's Mahalanobis + Chebyshev detector calibrated on two constant-wind healthy runs
(seeds ``seed + 1000 + i``, the paper study's), then healthy test runs of the same wave seed
``seed``: constant wind, and IEC classes C, B, A (turbulence seed ``seed``).  For each run: the
standard deviations of surge, platform pitch and rotor speed (after the first ``settle_s``), and
the detector's false alarms with the observer given (a) the true rotor-effective wind, (b) the
nacelle anemometer as read, (b') the same divided by the steady nacelle transfer function (its
mean induction bias removed), (c) the constant mean wind of its operating point; as the fraction of samples
above the threshold (the paper's design rate is 0.01) and as alarm onsets per hour.  The
instruments are the configured ``[sensors]`` (noise on), as in the paper study.

Outputs in ``out_dir``: ``summary.json`` (also returned), ``summary.md`` (the tables),
``turbulence_baseline.png`` (false-alarm fraction and response per class) and ``results.h5``
(per run: the wind, rotor speed, surge, pitch and the three ``d`` series).
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np

from .. import fd
from ..config import Config, load_config
from ..identify import identification_for
from ..io import atomic_path, dataset, provenance
from ..linearize import linearize
from ..models.hydro.database import database_for
from ..models.inflow.wind import run_wind
from ..models.simulate import Plant
from ..observer import design_observer
from ..plots.turbulence_baseline import turbulence_baseline_figure
from ..runs.signals import SEA, WIND_SOURCES, calibration_residuals, measured
from .settings import CLASSES, TurbulenceBaselineSettings
from ..runs.progress import step_logger

__all__ = ["run_turbulence_baseline", "TurbulenceBaselineSettings", "CLASSES"]


_log = step_logger("study turbulence-baseline")


def run_turbulence_baseline(config: Config | None = None, out_dir: str | Path = "results/tb",
                            settings: TurbulenceBaselineSettings | None = None,
                            **kwargs) -> dict:
    """The paper's detector, calibrated in constant wind, in turbulence (the module's
    description).

    Parameters
    ----------
    config : Config, optional
        The configuration (default: the built-in one).
    out_dir : str or Path
        Where ``summary.json``, ``summary.md``, ``results.h5`` and the figure are written.
    settings : TurbulenceBaselineSettings, optional
        The study's settings (default: ``TurbulenceBaselineSettings()``).
    **kwargs
        Fields of :class:`~fowtfd.studies.settings.TurbulenceBaselineSettings` replacing those
        of ``settings`` (an unknown one is an :class:`~fowtfd.errors.InputError`).

    Returns
    -------
    dict
        The summary (also ``summary.json``).
    """
    t0 = time.perf_counter()
    st = TurbulenceBaselineSettings.resolve(settings, kwargs)
    winds, classes, seed, duration_s, settle_s, far, progress = (
        st.winds, st.classes, st.seed, st.duration_s, st.settle_s, st.far, st.progress)
    config = config if config is not None else load_config()
    db = database_for(config)
    ident = identification_for(db, config.platform.identification_file)
    plant = Plant(config, db=db)
    k0 = int(round(settle_s / plant.dt))
    rows, series = [], {}
    for wind in winds:
        _log(f"{wind:g} m/s: linear model, observer, calibration (2 constant-wind runs)", progress)
        lin = linearize(config, wind, ident=ident, db=db)
        obs = design_observer(lin, dt=plant.dt)
        stats = fd.calibrate(calibration_residuals(config, obs, wind, seed=seed, plant=plant,
                                                   duration_s=duration_s, settle_s=settle_s))
        det = fd.detector_params(stats, far)
        obs = obs.with_detector(det)
        for cls in (None, *classes):
            field = None if cls is None else run_wind(
                config, wind=wind, duration_s=duration_s, turbulence=cls, turbulence_seed=seed)
            _log(f"{wind:g} m/s, {'constant wind' if cls is None else 'class ' + cls}", progress)
            run = plant.run(wind=wind if field is None else field, duration_s=duration_s,
                            seed=seed, **SEA)
            row = {"wind_speed_m_s": wind, "turbulence": cls or "none",
                   "rews_std_m_s": float(np.std(run.wind[k0:])), "status": run.status,
                   "std": {k: float(np.std(run.outputs[k][k0:]))
                           for k in ("surge", "pitch", "rotor_speed")},
                   "threshold": det.threshold, "false_alarms": {}}
            key = f"{wind:g}_{cls or 'none'}"
            series[key] = {"wind": run.wind, "rotor_speed": run.outputs["rotor_speed"],
                           "surge": run.outputs["surge"], "pitch": run.outputs["pitch"]}
            for src in WIND_SOURCES:
                U, Y = measured(run, obs, seed, 0, True, src)
                d = obs.run(U, Y)["d"][k0:]
                hours = len(d) * plant.dt / 3600
                row["false_alarms"][src] = {
                    "fraction": float(np.mean(d > det.threshold)),
                    "alarms_per_hour": fd.false_alarms(d, det.threshold) / hours,
                    "d_max": float(np.max(d))}
                series[key][f"d_{src}"] = d
            rows.append(row)
    summary = {"winds_m_s": list(winds), "classes": list(classes), "seed": seed,
               "duration_s": duration_s, "settle_s": settle_s, "far": far,
               "detector": "the paper's: Mahalanobis distance, Chebyshev threshold, calibrated on "
                           "2 constant-wind healthy runs", "runs": rows,
               "seconds": time.perf_counter() - t0, "out_dir": str(out_dir)}
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _write(out, summary, series, plant.dt)
    return summary


_SERIES = {"wind": ("m/s", "the rotor-effective wind speed (REWS) of the plant"),
           "rotor_speed": ("rad/s", "the plant's rotor speed"),
           "surge": ("m", "the plant's surge"), "pitch": ("rad", "the plant's pitch")}


def _series_attrs(key: str) -> dict:
    """``units`` and ``description`` of a run's series in results.h5."""
    if key.startswith("d_"):
        return {"units": "1", "description": "the Mahalanobis distance of the innovation after "
                f"the settling time, observer wind from '{key[2:]}'"}
    units, description = _SERIES[key]
    return {"units": units, "description": description}


def _write(out: Path, s: dict, series: dict, dt: float) -> None:
    import h5py
    with atomic_path(out / "results.h5") as tmp, h5py.File(tmp, "w") as h:
        h.attrs["summary"] = json.dumps(s)
        h.attrs.update(provenance())
        for key, d in series.items():
            g = h.create_group(f"runs/{key}")
            g.attrs["dt_s"] = dt
            for k, v in d.items():
                dataset(g, k, v, **_series_attrs(k))
    rows = ["| wind [m/s] | turbulence | REWS std [m/s] | surge std [m] | pitch std [deg] | "
            "rotor speed std [rpm] | false alarms: true REWS | anemometer | anemometer, NTF | "
            "mean wind |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in s["runs"]:
        fa = r["false_alarms"]
        rows.append(f"| {r['wind_speed_m_s']:g} | {r['turbulence']} | {r['rews_std_m_s']:.2f} | "
                    f"{r['std']['surge']:.2f} | {math.degrees(r['std']['pitch']):.3f} | "
                    f"{r['std']['rotor_speed'] * 30 / math.pi:.3f} | "
                    + " | ".join(f"{100 * fa[k]['fraction']:.1f} % ({fa[k]['alarms_per_hour']:.0f}/h)"
                                 for k in WIND_SOURCES) + " |")
    text = f"""# fowtfd: the paper's detector in turbulence (the baseline)

{s['detector']}, design false-alarm rate {s['far']} per sample; healthy runs of {s['duration_s']:g} s
(the first {s['settle_s']:g} s skipped), JONSWAP Hs 2.66 m, Tp 7.42 s, wave and turbulence seed
{s['seed']}; sensor noise on.  False alarms: the fraction of samples above the threshold (and
alarm onsets per hour) with the observer given the true rotor-effective wind, the nacelle
anemometer (as read, and divided by the steady nacelle transfer function), or the constant mean
wind.

{chr(10).join(rows)}

Total time {s['seconds']:.1f} s.
"""
    with atomic_path(out / "summary.md") as tmp:
        tmp.write_text(text)
    with atomic_path(out / "summary.json") as tmp:
        tmp.write_text(json.dumps(s, indent=2))
    turbulence_baseline_figure(out / "turbulence_baseline.png", s, WIND_SOURCES)
