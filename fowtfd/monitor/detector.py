r"""A detector calibrated on healthy recorded logs, and run on others (``fowtfd detect``).

An operator has no fault runs and no plant model to trust beyond the one the observer is built
from; what they have is the turbine's own healthy months.  So the detector is set from healthy
records only, in two steps:

1. **The noise model** of the wind-estimating scheduled observer
   (:mod:`fowtfd.observer.scheduled`): its process and measurement covariances stand for what
   the model misses, and on a plant it was not built from (OpenFAST) the design's values make
   the normalised innovation squared 2.6-3.8 times its model's (issue 26).  They are identified
   from the healthy innovations by autocovariance least squares
   (:mod:`fowtfd.observer.noise_fit`) and the observer redesigned with them.
2. **The CUSUM threshold** (:mod:`fowtfd.fd.cusum`) for one false alarm per ``target_years`` of
   operation, from the healthy CUSUM excursions of the redesigned observer on the same logs,
   extrapolated by their exponential tail; the extrapolation factor is reported with it.

The paper's detector (``kind = "paper"``: the observer of one mean wind, its Mahalanobis
distance and Chebyshev threshold, Liu et al. section 3) is calibrated the same way from the
same logs; it is told the wind by the log's wind channel if there is one, else the mean wind.

A :class:`Detector` is saved as one JSON file (:func:`save_detector`): the configuration it was
designed from (path and content hash), the fitted noise model, the thresholds and what they were
set on.  Loading it redesigns the observer from the configuration (seconds) and refuses a
configuration whose content changed since.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import pickle
import time
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..config import load_config
from ..errors import InputError
from ..fd import calibrate as residual_stats
from ..fd import mahalanobis
from ..fd import threshold as paper_threshold
from ..fd.cusum import SECONDS_PER_YEAR, calibrate_cusum, cusum
from ..codegen import cache_dir
from ..io import atomic_path
from ..linearize.noise import DEFAULT_TUNING, ObserverTuning
from ..runs.plants import config_hash
from ..runs.recorded import recorded_inputs
from ..targets.scheduled_c import run_compiled
from ..version import __version__
from .isolate import calibrate_isolators, isolate_alarm
from .settings import DetectorSettings

__all__ = [
    "FORMAT",
    "Detector",
    "DetectorSettings",
    "calibrate_detector",
    "load_detector",
    "run_detector",
    "save_detector",
]

FORMAT = "fowtfd-detector/1"


@dataclass(frozen=True, kw_only=True)
class Detector:
    """A calibrated detector (module docstring); ``observer`` is rebuilt, not saved."""

    settings: DetectorSettings
    config_path: str | None      # None: the built-in default configuration
    config_hash: str
    design: dict                 # the observer's design keywords (the fitted noise model)
    threshold: float             # CUSUM h [nats], or the paper's Mahalanobis threshold
    calibration: dict            # what it was set on, and how well the noise model fits
    cusum: dict = field(default_factory=dict)       # CusumParams.to_dict() (kind "cusum")
    paper: dict = field(default_factory=dict)       # z_mean, sigma_inv, wind (kind "paper")
    isolators: dict = field(default_factory=dict)   # wind -> isolation calibration (.isolate)
    observer: object = None

    def to_dict(self) -> dict:
        return {"format": FORMAT, "fowtfd": __version__,
                "settings": dataclasses.asdict(self.settings),
                "config_path": self.config_path, "config_hash": self.config_hash,
                "design": self.design, "threshold": self.threshold,
                "calibration": self.calibration, "cusum": self.cusum, "paper": self.paper,
                "isolators": self.isolators}


def _json_design(design: dict) -> dict:
    """Design keywords as JSON (the tuning as a dict, tuples as lists)."""
    out = {}
    for k, v in design.items():
        if isinstance(v, ObserverTuning):
            v = {f: (list(x) if isinstance(x, tuple) else x)
                 for f, x in dataclasses.asdict(v).items()}
        out[k] = list(v) if isinstance(v, tuple) else v
    return out


def _kwargs(design: dict) -> dict:
    """The design keywords back from JSON (:func:`_json_design`'s inverse)."""
    kw = dict(design)
    def tuning(d):
        return ObserverTuning(**{k: tuple(v) if isinstance(v, list) else v for k, v in d.items()})

    kw["tuning"] = tuning(design["tuning"])
    if kw.get("noise_schedule"):
        kw["noise_schedule"] = tuple((float(w), tuning(t), float(sc), float(pv))
                                     for w, t, sc, pv in kw["noise_schedule"])
    if "winds" in kw:
        kw["winds"] = tuple(kw["winds"])
    return kw


def _design(config, kind: str, design: dict, cache: dict | None = None):
    """The observer of ``kind`` with the design keywords ``design`` (JSON); ``cache``: the
    grid's linear models, shared by the redesigns of one calibration."""
    kw = _kwargs(design)
    if kind == "paper":
        from ..linearize import linearize  # lazy: start-up time
        from ..observer import design_observer  # lazy: start-up time
        out = {} if kw.get("outputs") is None else {"outputs": tuple(kw["outputs"])}
        return design_observer(linearize(config, float(kw["wind_m_s"]), **out), dt=kw["dt"],
                               tuning=kw["tuning"])
    from ..observer.scheduled import design_scheduled_observer  # lazy: start-up time
    return design_scheduled_observer(config, **kw, linear_models=cache)


def _code_hash() -> str:
    """sha256 of the sources an observer's design depends on (fowtfd's models, linearization,
    observers, identification and configuration), for :func:`_design_cached`."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for sub in ("models", "linearize", "observer", "identify", "config"):
        for f in sorted((root / sub).rglob("*.py")):
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


def _cache_path(config, kind: str, design: dict) -> Path:
    key = hashlib.sha256(json.dumps([config_hash(config), kind, design, _code_hash(),
                                     __version__], sort_keys=True).encode()).hexdigest()[:24]
    return cache_dir() / "detect" / f"observer_{key}.pkl"


def _keep(path: Path, obs) -> None:
    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        pickle.dump(obs, f, protocol=pickle.HIGHEST_PROTOCOL)


def _design_cached(config, kind: str, design: dict):
    """:func:`_design`, kept on disk (``cache_dir()/detect``) under the hash of the
    configuration's content, the design and the code: a detection reloads the observer its
    calibration designed instead of linearizing the grid again (6 s of the VolturnUS-S's ~14 s
    on a 900 s log).  The pickle holds no compiled code (``ScheduledObserver.__getstate__``)."""
    path = _cache_path(config, kind, design)
    if path.is_file():
        try:
            with path.open("rb") as f:
                return pickle.load(f)
        except (OSError, pickle.UnpicklingError, EOFError, AttributeError):
            pass                                    # a broken cache entry: design again
    obs = _design(config, kind, design)
    _keep(path, obs)
    return obs


def _initial_design(settings: DetectorSettings) -> dict:
    """The design before any fit: the turbulence study's (:func:`fowtfd.runs.turbulent.
    design_new_observer`: the grid 8-25 m/s, the default tuning with its process noise x3, the
    nonlinear prediction), the preview's error set by :func:`_radar_std` for the radar preview;
    the measured outputs the settings' (each output's measurement noise the default tuning's:
    the configured instruments')."""
    lp, stat = settings.rotor_speed_lowpass_hz, settings.statistic_outputs
    return _json_design({"winds": [float(w) for w in range(8, 26)],
                         "turbulence_class": settings.turbulence_class, "dt": 0.1,
                         "tuning": DEFAULT_TUNING, "accel_scale": 3.0, "near_rated_scale": 3.0,
                         "preview_error_std_m": 0.0, "preview_error_scale": 10.0,
                         "outputs": tuple(settings.outputs),
                         **({"rotor_speed_lowpass_hz": lp} if lp else {}),
                         **({"statistic_outputs": stat} if stat else {})})


def _radar_std(config, logs, horizon_s: float) -> float:
    """The radar preview's error std ``sqrt(2 (1 - g) m0)``, ``m0`` the logs' elevation variance
    (:func:`fowtfd.runs.turbulent.preview_error_std` with the logged sea)."""
    m0 = float(np.mean([np.var(g.signals["wave_elevation"]) for g in logs]))
    g = math.exp(-horizon_s / config.sensors.wave_preview_coherence_s)
    return math.sqrt(2 * (1 - g) * m0)


def _start_wind(obs, run) -> float:
    """The grid wind whose operating point is nearest the log's first 10 s (blade pitch and,
    if measured, rotor speed, each scaled by its spread over the grid): where the observer
    starts."""
    k = max(1, int(round(10.0 / run.dt)))
    if not hasattr(obs, "winds"):
        return float(obs.wind_speed_m_s)
    names = list(obs.output_names)
    j = names.index("rotor_speed") if "rotor_speed" in names else None
    pitch, up = np.mean(run.U[:k, 0]), obs.u_op[:, 0]
    e = ((up - pitch) / (np.ptp(up) or 1.0)) ** 2
    if j is not None:
        speed, yp = np.mean(run.Y[:k, j]), obs.y_op[:, j]
        e = e + ((yp - speed) / (np.ptp(yp) or 1.0)) ** 2
    return float(obs.winds[int(np.argmin(e))])


def _residuals(obs, run, kind: str, warm: int) -> dict:
    """The observer on one recorded run: ``d2`` (NaN in the warm-up), ``z``, the wind estimate."""
    if kind == "paper":
        o = obs.run(run.U, run.Y)
        z = o["z"].astype(float)
        z[:warm] = np.nan
        return {"z": z, "wind_hat": np.full(len(z), obs.wind_speed_m_s)}
    o = run_compiled(obs, run.U, run.Y, wind0=_start_wind(obs, run))
    d2 = np.asarray(o["d2"], float).copy()
    d2[:warm] = np.nan
    return {"z": o["z"], "d2": d2, "wind_hat": o["wind_hat"],
            "outside_envelope": int(o["outside_envelope"])}


def _inputs(obs, config, logs, settings, wind=None):
    return [recorded_inputs(g, obs, config, preview=settings.preview,
                            seed=_log_seed(settings.seed, g), start_s=g.time[0] + settings.skip_s,
                            wind=wind, sensor_noise=settings.sensor_noise)
            for g in logs]


def _log_seed(seed: int, log) -> int:
    """A log's own seed (the radar error's, the instruments' noise): ``seed`` with the crc32 of
    the log's samples (its clock and signals, not its file, whose metadata may hold a date), so
    that two logs draw independent noise and a log always the same."""
    c = zlib.crc32(np.ascontiguousarray(log.time, float).tobytes())
    for k in sorted(log.signals):
        c = zlib.crc32(np.ascontiguousarray(log.signals[k], float).tobytes(), c)
    return int(seed) * 2**32 + c


def _mean_wind(logs) -> float:
    """The paper detector's design wind: the mean of the logs' wind channel."""
    if not all("wind" in g.signals for g in logs):
        raise InputError("paper detector's wind", "no wind channel in the healthy logs",
                         "a wind measurement in every calibration log (channel map key "
                         "'wind'), or the design wind given (--wind)")
    return float(np.mean(np.concatenate([g.signals["wind"] for g in logs])))


def calibrate_detector(config_path, logs, settings: DetectorSettings | None = None, *,
                       wind: float | None = None, progress=None) -> Detector:
    """A detector set on the healthy recorded ``logs`` (module docstring).

    Parameters
    ----------
    config_path : path or None
        The configuration the observer is designed from (``fowtfd import openfast`` writes
        one); None: the built-in default.
    logs : list of RecordedLog
        Healthy records only (:func:`fowtfd.importers.logs.read_log`), checked.
    settings : DetectorSettings
    wind : float, optional
        The paper detector's design wind [m/s] (default: the logs' mean wind channel).
    progress : callable, optional
        Receives one line per step.
    """
    st = settings or DetectorSettings()
    say = progress or (lambda msg: None)
    t0 = time.perf_counter()
    config = load_config(config_path)
    design, cache = _initial_design(st), {}
    if st.kind == "paper":
        design = {"dt": 0.1, "tuning": design["tuning"], "outputs": design["outputs"],
                  "wind_m_s": float(wind) if wind is not None else _mean_wind(logs)}
    say(f"designing the {st.kind} observer")
    obs = _design(config, st.kind, design, cache)
    if st.preview == "radar" and st.kind == "cusum":
        design["preview_error_std_m"] = _radar_std(config, logs, obs.delay_s)
        obs = _design(config, st.kind, design, cache)
    warm = round(st.warmup_s / obs.dt)
    runs = _inputs(obs, config, logs, st, None if st.kind == "cusum" else _wind_of(logs))
    before = [_residuals(obs, r, st.kind, warm) for r in runs]
    fit = {}
    if st.fit_noise and st.kind == "cusum":
        design, fit = _fit_noise(config, obs, design, runs, before, st, cache, warm, say)
        obs = _design(config, st.kind, design, cache)
    _keep(_cache_path(config, st.kind, design), obs)     # the detections' observer
    after = [_residuals(obs, r, st.kind, warm) for r in runs]
    seconds = float(sum(len(r.time) - warm for r in runs) * obs.dt)
    cal = {"logs": [_log_entry(g) for g in logs], "healthy_seconds": seconds,
           "nis_before": [_nis(o, obs, st.kind) for o in before],
           "nis_after": [_nis(o, obs, st.kind) for o in after],
           "outputs": list(obs.output_names), "noise_fit": fit,
           "preview_s": float(obs.delay_s), "dt_s": float(obs.dt),
           "seconds_to_calibrate": None}
    if st.kind == "cusum":
        say("setting the CUSUM threshold")
        p = len(obs.statistic_outputs)
        cp = calibrate_cusum([o["d2"][warm:] for o in after], obs.dt, p,
                             variance_ratio=st.variance_ratio,
                             target_mtbfa_s=st.target_years * SECONDS_PER_YEAR)
        thr, extra = cp.threshold, {"cusum": cp.to_dict()}
    else:
        stats = residual_stats([o["z"][warm:] for o in after])
        thr = paper_threshold(stats, st.far)
        extra = {"paper": {"z_mean": stats.z_mean.tolist(), "sigma": stats.sigma.tolist(),
                           "wind_m_s": design["wind_m_s"]}}
    if st.isolate:
        extra["isolators"], cal["isolation"] = _isolators(config, logs, runs, after, st, warm,
                                                          say)
    cal["seconds_to_calibrate"] = time.perf_counter() - t0
    return Detector(settings=st, config_path=None if config_path is None else str(
        Path(config_path).resolve()),
                    config_hash=config_hash(config), design=design, threshold=float(thr),
                    calibration=cal, observer=obs, **extra)


def _fit_noise(config, obs, design, runs, before, st, cache, warm, say):
    """The noise model fitted to the healthy runs (:func:`fowtfd.observer.noise_fit.
    calibrate_noise`): one for all winds, or (``noise_model`` "per_wind") one per grid wind
    nearest a run's median wind estimate, each fitted on that wind's runs alone and scheduled
    over the grid (:func:`fowtfd.linearize.noise.scheduled_noise`).  Returns the design (JSON)
    and the fit's report."""
    from ..observer import noise_fit  # lazy: scipy.optimize, on demand
    terms = noise_fit.fit_terms(obs.output_names)
    if st.fit_platform == "per_dof":
        terms = (*(t for t in terms if t != "platform_accel"), *noise_fit.PLATFORM_TERMS)
    records = [(r.U, r.Y, _start_wind(obs, r)) for r in runs]
    kw = {"terms": terms, "skip_s": st.warmup_s, "max_iter": st.fit_iterations,
          "linear_models": cache, "progress": say}
    if st.noise_model == "one":
        say(f"fitting the noise model on {len(runs)} healthy log(s)")
        res = noise_fit.calibrate_noise(config, obs, records, **kw)
        return _json_design(res.design), res.to_dict()
    groups = {}
    for rec, o in zip(records, before):
        v = float(np.nanmedian(o["wind_hat"][warm:]))
        groups.setdefault(float(obs.winds[int(np.argmin(np.abs(obs.winds - v)))]), []).append(rec)
    schedule, fits = [], {}
    for w, recs in sorted(groups.items()):
        say(f"fitting the noise model at {w:g} m/s on {len(recs)} healthy log(s)")
        res = noise_fit.calibrate_noise(config, obs, recs, **kw)
        d = res.design
        schedule.append((w, d["tuning"], float(d["wind_noise_scale"]),
                         float(d["preview_error_scale"] * d["preview_error_std_m"] ** 2)))
        fits[f"{w:g}"] = res.to_dict()
    return dict(design, noise_schedule=_json_schedule(schedule)), {"per_wind": fits}


def _json_schedule(schedule) -> list:
    """A noise schedule (:func:`fowtfd.linearize.noise.check_schedule`) as JSON."""
    return [[w, _json_design({"tuning": t})["tuning"], s, pv] for w, t, s, pv in schedule]


def _isolators(config, logs, runs, residuals, st, warm, say):
    """The isolators of the healthy logs' winds (:mod:`.isolate`), or why there are none."""
    need = ("sway", "heave", "roll", "yaw")
    lack = sorted({n for g in logs for n in need if n not in g.signals})
    if lack:
        return {}, f"not calibrated: the logs have no {', '.join(lack)}"
    say("calibrating the isolators")
    return calibrate_isolators(config, logs, runs, residuals, st, warm), "calibrated"


def _wind_of(logs):
    return None if all("wind" in g.signals for g in logs) else "mean"


def _nis(o: dict, obs, kind: str) -> float | None:
    """Mean normalised innovation squared over the finite samples (``p`` is consistent); the
    paper's observer has no innovation covariance of its own (its detector whitens by the
    calibrated one): None."""
    d2 = o.get("d2")
    if kind != "cusum" or d2 is None or not np.any(np.isfinite(d2)):
        return None
    return float(np.nanmean(d2))


def _log_entry(g) -> dict:
    h = hashlib.sha256(Path(g.path).read_bytes()).hexdigest()
    return {"path": str(g.path), "sha256": h, "seconds": float(g.time[-1] - g.time[0])}


def _alarms(stat: np.ndarray, thr: float, t: np.ndarray) -> list:
    """Every rising edge of ``stat > thr``: its time, the statistic there, and the peak and
    end of that stretch."""
    above = np.asarray(stat) > thr
    edges = np.diff(np.concatenate([[0], above.astype(int), [0]]))
    out = []
    for a, b in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
        out.append({"time_s": float(t[a]), "statistic": float(stat[a]),
                    "peak": float(np.max(stat[a:b])), "until_s": float(t[b - 1])})
    return out


def run_detector(det: Detector, log) -> dict:
    """The calibrated detector on one recorded ``log``: the statistic per sample (the CUSUM
    ``g`` [nats], or the paper's Mahalanobis distance), ``d2``, the residuals ``z``, the wind
    estimate, and ``alarms`` (each rising edge above the threshold)."""
    st, obs = det.settings, det.observer
    config = load_config(det.config_path)
    wind = None
    if st.kind == "paper" and "wind" not in log.signals:
        wind = "mean"
    run = _inputs(obs, config, [log], st, wind)[0]
    warm = int(round(st.warmup_s / obs.dt))
    o = _residuals(obs, run, st.kind, warm)
    if st.kind == "cusum":
        stat = cusum(o["d2"], len(obs.statistic_outputs), st.variance_ratio)
    else:
        p = det.paper
        zi = np.linalg.inv(np.asarray(p["sigma"]))
        z = np.where(np.isfinite(o["z"]), o["z"], np.asarray(p["z_mean"]))
        stat = mahalanobis(z, np.asarray(p["z_mean"]), zi)
        stat[:warm] = 0.0
    alarms = _alarms(stat, det.threshold, run.time)
    if alarms and det.isolators:
        k = run.index_at(alarms[0]["time_s"])
        alarms[0]["isolation"] = isolate_alarm(config, det.isolators, log, run, o["wind_hat"],
                                               k, st)
    return {"time": run.time, "statistic": stat, "d2": o.get("d2"), "z": o["z"],
            "wind_hat": o["wind_hat"], "alarms": alarms,
            "first_alarm_s": alarms[0]["time_s"] if alarms else None,
            "nis_mean": _nis(o, obs, st.kind), "threshold": det.threshold,
            "outside_envelope": o.get("outside_envelope", 0), "run": run}


def save_detector(det: Detector, path) -> Path:
    """The detector as one JSON file (written whole or not at all)."""
    path = Path(path)
    with atomic_path(path) as tmp:
        Path(tmp).write_text(json.dumps(det.to_dict(), indent=1, allow_nan=False) + "\n")
    return path


def load_detector(path) -> Detector:
    """A detector saved by :func:`save_detector`, its observer redesigned from its
    configuration (refused if that configuration's content changed since)."""
    path = Path(path)
    try:
        d = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise InputError("detector file", str(path), f"a readable {FORMAT} JSON file ({exc})") \
            from None
    if not isinstance(d, dict) or d.get("format") != FORMAT:
        raise InputError(f"detector file {path}: format", d.get("format") if isinstance(
            d, dict) else type(d).__name__, FORMAT)
    cpath = d["config_path"]
    if cpath is not None and not Path(cpath).is_absolute():
        cpath = path.parent / cpath
    config = load_config(cpath)
    if config_hash(config) != d["config_hash"]:
        raise InputError(f"detector file {path}: configuration {cpath}", "changed since the "
                         "calibration", "the configuration the detector was calibrated on "
                         "(calibrate again: fowtfd detect --calibrate)")
    st = DetectorSettings(**d["settings"])
    obs = _design_cached(config, st.kind, d["design"])
    return Detector(settings=st, config_path=None if cpath is None else str(cpath),
                    config_hash=d["config_hash"],
                    design=d["design"], threshold=float(d["threshold"]),
                    calibration=d["calibration"], cusum=d.get("cusum", {}),
                    paper=d.get("paper", {}), isolators=d.get("isolators", {}), observer=obs)
