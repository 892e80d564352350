"""Mooring fault detection over a site's metocean conditions: ``fowtfd study site`` (issue 28).

The site (:mod:`.site_metocean`: a published joint distribution of wind, Hs and Tp, or a CSV of
samples) is sampled, seeded, into three independent sets of operating conditions (hub wind
between the controller's cut-in and cut-out; the others are not run, their share of the site's
hours is reported): a **calibration** sample of healthy runs, a **healthy test** sample and, per
fault of :data:`FAULTS` (lines 1-3 parted at the fairlead, anchors dragged), a **fault** sample.
Each condition becomes one campaign task by ONE function, :func:`condition_factors` (hub wind by
the configuration's shear law, Hs, Tp, the wave heading relative to the wind, the site's
``[sea]`` spreading and swell, the turbulence class, and by the hook
:func:`current_and_wind_direction_factors` the site's current and wind direction / yaw error,
where it gives them: then the waves keep their misalignment relative to the wind's direction).

Everything runs on the campaign engine (:mod:`.campaign`) in two campaign directories, both
resumable (``fowtfd campaign run`` on their design files, or this study again):

1. ``whitening/``: the calibration sample with the ``sitecusum`` detector (never alarming);
   the whitening, the residual's mean and covariance pooled over its runs
   (:func:`fowtfd.studies.campaign.detectors.pool_residual_stats`, as the heading study pools
   its headings): one for the whole site (``whitening = "site"``, the default), or per grid
   wind with ``whitening_min_runs`` runs or more and the pooled one for the other winds
   (``"wind"``; measured on a 10-hour study, docs/site.md: 10x the false alarms of "site");
2. ``calibration/``: the same runs whitened so; ONE CUSUM threshold for one false alarm per
   ``target_years`` of operation is set from the excursions of all of them
   (:func:`fowtfd.fd.cusum.calibrate_from_excursions`);
3. ``test/``: the healthy and the fault samples, with that whitening and threshold.

With ``detector = "scheduled"`` (:mod:`.campaign.scheduled`: the turbulence study's
wind-estimating scheduled observer, whitened by its own innovation covariance; ``excitation =
"sea"``: its excitation model at each run's wave heading) phase 1 is skipped and phases 2 and 3
run that detector (docs/site.md, "The scheduled detector").

Reported: the false alarms per operating hour and per year of the site (healthy hours drawn
from the distribution; a calendar year has the operating share of its hours), the detection
delay of every fault in every sampled condition, and a map of the share of each fault detected
(no alarm before it) per misalignment band.  Isolation is not part of this study (the
heading study's :func:`fowtfd.studies.headings.detectability_map` isolates at fixed headings).

The observer of a task is the campaign's: linearized at the task's (binned) wind (its
calibration, ``calibration_runs`` healthy constant-wind runs there, serves only phase 1's rows),
its excitation model today's head-sea one (an operator's one observer for every sea).  Whitened
by the paper sea's constant-wind runs instead, the site's healthy CUSUM never returned to zero
(2 excursions, 38 000 nats in 400 s at 50 deg misalignment): phase 1 exists for that.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from ..config import load_config
from ..errors import InputError
from ..fd.cusum import (
    SECONDS_PER_YEAR,
    calibrate_from_excursions,
    calibrate_from_strata,
)
from ..io import atomic_path
from ..runs.progress import step_logger
from .campaign import load_results, parse_design, run_campaign
from .campaign.detectors import pool_residual_stats
from .campaign.factors import SEA_FACTORS
from .settings import SiteSettings
from .site_metocean import CONDITION_COLUMNS, SITES, load_site, read_samples_csv
from .site_metocean import wrap_deg as _wrap
from .site_report import evaluate, monitored, write_outputs

__all__ = ["SiteSettings", "FAULTS", "run_site_study", "condition_factors",
           "current_and_wind_direction_factors", "wind_travel_deg", "draw_conditions",
           "site_designs", "MISALIGNMENT_BANDS_DEG", "CURRENT_BIN_M_S", "ANGLE_BIN_DEG"]

#: the faults (label, line, kind, anchor drag [m]): the heading study's set
#: (fowtfd.studies.headings.FAULTS: the paper's Table 2 drags for lines 1 and 2)
FAULTS = (("L1 fairlead", 1, "fairlead", 0.0), ("L2 fairlead", 2, "fairlead", 0.0),
          ("L3 fairlead", 3, "fairlead", 0.0), ("L1 anchor 150 m", 1, "anchor", 150.0),
          ("L2 anchor 250 m", 2, "anchor", 250.0), ("L3 anchor 150 m", 3, "anchor", 150.0))
#: the map's bands of |misalignment| [deg]
MISALIGNMENT_BANDS_DEG = (0.0, 15.0, 30.0, 60.0, 90.0, 180.0)
_HOURS_PER_YEAR = SECONDS_PER_YEAR / 3600.0

_log = step_logger("study site")


#: the bins of the conditions' current and directions: each distinct value is a configuration
#: of its own (:data:`.campaign.factors.CONFIG_FACTORS`: its compiled plant, linearization and
#: calibration runs), so they are gridded as the wind is (``wind_bin_m_s``); the misalignment
#: stays exact relative to the gridded wind direction
CURRENT_BIN_M_S = 0.1
ANGLE_BIN_DEG = 5.0


def _grid(x: float, step: float) -> float:
    return float(f"{round(x / step) * step:.12g}")


def current_and_wind_direction_factors(condition: dict, config) -> dict:
    """The campaign factors of a condition's current and wind direction / nacelle yaw (issue 28):
    ``wind_direction_deg`` (PropagationDir) and ``yaw_error_deg`` where the condition gives them
    (:data:`ANGLE_BIN_DEG` grid), ``current_speed_m_s`` (:data:`CURRENT_BIN_M_S` grid) with
    ``current_heading_deg`` (the WaveDir convention, grid :data:`ANGLE_BIN_DEG`): the
    condition's absolute heading (a CSV's column), or its heading relative to the wind
    (``current_relative_heading_deg``, a site file's ``[current]``) added to the wind's travel
    direction ``-wind_direction_deg``.  A condition with none of them gives ``{}`` (the task of
    before)."""
    out = {}
    for key in ("wind_direction_deg", "yaw_error_deg"):
        if key in condition:
            out[key] = float(_wrap(_grid(condition[key], ANGLE_BIN_DEG)))
    if "current_speed_m_s" in condition:
        speed = min(_grid(condition["current_speed_m_s"], CURRENT_BIN_M_S), 5.0)
        out["current_speed_m_s"] = speed
        if "current_heading_deg" in condition:
            head = condition["current_heading_deg"]
        else:
            head = wind_travel_deg(out, config) + condition["current_relative_heading_deg"]
        if speed > 0.0:
            out["current_heading_deg"] = float(_wrap(_grid(float(_wrap(head)), ANGLE_BIN_DEG)))
    return out


def wind_travel_deg(factors: dict, config) -> float:
    """The heading the task's wind travels to, from +x towards +y (WaveDir's convention):
    ``-PropagationDir`` of the factor ``wind_direction_deg``, else of the configuration's
    ``[yaw]`` (0 with ``mode = "off"``)."""
    d = factors.get("wind_direction_deg")
    if d is None:
        d = config.yaw.wind_direction_deg if config.yaw.on else 0.0
    return -float(d)


def condition_factors(condition: dict, config, st: SiteSettings) -> dict:
    """THE mapping of one site condition to a campaign task's factors (module docstring).

    * ``wind_m_s``: the hub-height mean wind, ``u_ref (z_hub / z_ref)^alpha`` (the power law of
      ``[inflow] shear_exponent``, ``[rotor] hub_height_m``), rounded to the
      ``wind_bin_m_s`` grid and kept 1 m/s inside [cut-in, cut-out] and in the campaign's
      4-25 m/s;
    * ``hs_m``, ``tp_s``: the condition's, rounded to 1 mm and 1 ms (``tp_s`` kept in the
      campaign's 1-40 s);
    * :func:`current_and_wind_direction_factors` (the hook: current, wind direction, yaw error);
    * ``wave_heading_deg``: the wind's travel direction (:func:`wind_travel_deg`: ``-``
      PropagationDir, 0 for the wind along +x) plus the misalignment (0.1 deg, wrapped): the
      waves stay where the site puts them relative to the wind;
    * the site's ``[sea]`` fields (directions, spreading, swell: :data:`SEA_FACTORS`), where it
      gives them, the swell's heading relative to the wind as the misalignment; any equal to
      the configuration's is left at its default by the campaign;
    * ``turbulence``: ``st.turbulence``."""
    cc = config.controller
    # 1 m/s inside cut-in and cut-out: a turbulent field's mean REWS at the cut-in itself fell
    # below it (3.96 m/s at 4 m/s, class B: the task failed "within the operating range")
    lo, hi = max(4.0, cc.cut_in_wind_m_s + 1.0), min(25.0, cc.cut_out_wind_m_s - 1.0)
    hub = condition["hub_wind_m_s"]
    wind = float(np.clip(round(hub / st.wind_bin_m_s) * st.wind_bin_m_s, lo, hi))
    out = {"wind_m_s": float(f"{wind:.12g}"), "turbulence": st.turbulence,
           "hs_m": round(float(condition["hs_m"]), 3),
           "tp_s": round(float(np.clip(condition["tp_s"], 1.0, 40.0)), 3)}
    extra = current_and_wind_direction_factors(condition, config)
    travel = wind_travel_deg(extra, config)
    # relative to the wind's travel direction (unrotated as before for the wind along +x)
    rel = (lambda a: a) if travel == 0.0 else (lambda a: float(_wrap(travel + a)))
    out["wave_heading_deg"] = round(rel(float(condition["misalignment_deg"])), 1)
    by_field = {f: name for name, f in SEA_FACTORS.items()}
    for key, value in condition.get("sea", {}).items():
        if key == "swell_heading_deg":
            value = rel(float(value))
        out[by_field[key]] = value
    out.update(extra)
    return out


def hub_wind(u_ref, ref_height_m: float, config):
    """The hub-height mean wind of the reference-height wind ``u_ref`` (the power law)."""
    return np.asarray(u_ref, float) * (config.rotor.hub_height_m / ref_height_m) \
        ** config.inflow.shear_exponent


def _site(st: SiteSettings):
    if st.csv is not None:
        return read_samples_csv(st.csv, st.csv_wind_height_m)
    return load_site(st.site)


def _misalignment_law(site, st: SiteSettings) -> dict:
    if site.misalignment is not None:
        return site.misalignment
    return {"mean_deg": st.misalignment_mean_deg, "std_deg": st.misalignment_std_deg,
            "source": "ASSUMPTION of the study's settings (misalignment_mean_deg, "
                      "misalignment_std_deg): the site gives no misalignment"}


def draw_conditions(site, n: int, rng: np.random.Generator, config, st: SiteSettings,
                    hs_min_m: float = 0.0) -> dict:
    """``n`` operating conditions of ``site`` (hub wind in [cut-in, cut-out]; draws outside are
    dropped and counted) and the count of draws made: ``{"conditions": [...], "draws": N,
    "redrawn": M}``.  ``hs_min_m``: only conditions with Hs at least this (the site's
    distribution conditioned on it: the calibration's rough-sea stratum)."""
    cc = config.controller
    law = _misalignment_law(site, st)
    conds, draws, redrawn = [], 0, 0
    while len(conds) < n:
        m = max(8, 2 * (n - len(conds)))
        d = site.sample(m, rng)
        extra = rng.standard_normal(m)          # drawn for every sample: reproducible
        more = _direction_draws(site, d, m, rng)
        draws += m
        redrawn += d["redrawn"]
        hub = hub_wind(d["u_ref"], site.wind_height_m, config)
        for i in range(m):
            if len(conds) == n or not cc.cut_in_wind_m_s <= hub[i] <= cc.cut_out_wind_m_s \
                    or d["hs"][i] < hs_min_m:
                continue
            mis = d["misalignment_deg"][i]
            if not np.isfinite(mis):
                mis = float(_wrap(law["mean_deg"] + law["std_deg"] * extra[i]))
            conds.append({"u_ref_m_s": float(d["u_ref"][i]), "hub_wind_m_s": float(hub[i]),
                          "hs_m": float(d["hs"][i]), "tp_s": float(d["tp"][i]),
                          "misalignment_deg": float(mis), "sea": dict(site.sea),
                          **{k: float(v[i]) for k, v in more.items()}})
    return {"conditions": conds, "draws": draws, "redrawn": redrawn}


def _direction_draws(site, d: dict, m: int, rng: np.random.Generator) -> dict:
    """The current and wind direction of ``m`` samples (condition keys -> arrays): a CSV's
    columns (:data:`.site_metocean.CONDITION_COLUMNS`), or drawn from a site file's
    ``[wind_direction]`` (normal, wrapped) and ``[current]`` (its speed law, its heading
    relative to the wind normal, wrapped).  Drawn only where the site gives them, after the
    draws of before: a site without them samples as before, bit for bit."""
    out = {k: d[k] for k in CONDITION_COLUMNS if k in d}
    law = getattr(site, "wind_direction", None)
    if law is not None:
        out["wind_direction_deg"] = _wrap(law["mean_deg"] + law["std_deg"]
                                          * rng.standard_normal(m))
    cur = getattr(site, "current", None)
    if cur is not None:
        q, z = rng.random(m), rng.standard_normal(m)
        if cur["distribution"] == "weibull":
            # inverse transform; above 5 m/s ([sea] current_speed_m_s's range) held at 5
            speed = cur["weibull_scale_m_s"] * (-np.log1p(-q)) ** (1.0 / cur["weibull_shape"])
            out["current_speed_m_s"] = np.minimum(speed, 5.0)
        else:
            out["current_speed_m_s"] = np.full(m, cur["speed_m_s"])
        out["current_relative_heading_deg"] = _wrap(cur["heading_mean_deg"]
                                                    + cur["heading_std_deg"] * z)
    return out


def operating_share(site, config, seed: int, n: int = 100_000, hs_min_m: float | None = None):
    """The share of the site's hours with the hub wind in [cut-in, cut-out] (``n`` draws); with
    ``hs_min_m``, ``(that share, the share of those hours with Hs >= hs_min_m)`` (the same
    draws)."""
    d = site.sample(n, np.random.default_rng([seed, 99]))
    hub = hub_wind(d["u_ref"], site.wind_height_m, config)
    cc = config.controller
    on = (hub >= cc.cut_in_wind_m_s) & (hub <= cc.cut_out_wind_m_s)
    if hs_min_m is None:
        return float(np.mean(on))
    return float(np.mean(on)), float(np.mean(np.asarray(d["hs"])[on] >= hs_min_m))


def _toml(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)
    return repr(value)


def _design_text(name: str, st: SiteSettings, rows: list[dict], threshold: float | None,
                 whitening: str = "") -> str:
    lines = ["# written by fowtfd study site: resume with fowtfd campaign run (same --config)",
             "[campaign]", f"name = {_toml(name)}", f"settle_s = {_toml(float(st.settle_s))}",
             f"calibration_seed = {st.seed}", f"calibration_runs = {st.calibration_runs}",
             f"calibration_duration_s = {_toml(float(st.calibration_duration_s))}",
             f"[detectors.{st.detector}]"]
    if threshold is not None:
        lines.append(f"threshold_nats = {_toml(float(threshold))}")
    if whitening:
        lines.append(f"whitening = {_toml(whitening)}")
    if st.detector == "scheduled" and st.excitation != "database":
        lines.append(f"excitation = {_toml(st.excitation)}")
    if st.detector == "scheduled" and st.schedule_min_m_s != 8.0:
        lines.append(f"schedule_min_m_s = {_toml(float(st.schedule_min_m_s))}")
    if st.detector == "scheduled" and st.hs_bin_m > 0.0:
        lines.append(f"hs_bin_m = {_toml(float(st.hs_bin_m))}")
    for r in rows:
        lines.append("[[rows]]")
        lines += [f"{k} = {_toml(v)}" for k, v in r.items()]
    return "\n".join(lines) + "\n"


def site_designs(config, st: SiteSettings) -> dict:
    """The samples and the rows of both campaigns (module docstring): ``{"calibration",
    "healthy", "faults": [...], "operating_share", "draws"}``; every row's factors are
    :func:`condition_factors` of its condition, its seeds from the study's seed."""
    site = _site(st)
    base = {"duration_s": float(st.duration_s), "detector": st.detector}
    out = {"site": site, "draws": {}, "misalignment": _misalignment_law(site, st)}

    def sample(key, n, stream, hs_min_m=0.0):
        d = draw_conditions(site, n, np.random.default_rng([st.seed, *stream]), config, st,
                            hs_min_m)
        out["draws"][key] = {"draws": d["draws"], "redrawn": d["redrawn"]}
        return d["conditions"]

    for key, n, stream, seed0 in (("calibration", st.calibration_samples, (1,), 100000),
                                  ("healthy", st.healthy_samples, (2,), 200000)):
        conds = sample(key, n, stream)
        out[key] = [{"condition": c, "row": {**condition_factors(c, config, st), **base,
                                             "wave_seed": st.seed * 1_000_000 + seed0 + i}}
                    for i, c in enumerate(conds)]
    if st.calibration_tail_samples:     # the rough-sea stratum's own draws (own stream, seeds)
        conds = sample("calibration tail", st.calibration_tail_samples, (5,),
                       st.calibration_tail_hs_m)
        out["calibration"] += [{"condition": c, "row": {
            **condition_factors(c, config, st), **base,
            "wave_seed": st.seed * 1_000_000 + 500000 + i}} for i, c in enumerate(conds)]
    out["faults"] = []
    for f_i, (label, line, kind, drag) in enumerate(FAULTS):
        conds = sample(label, st.fault_samples, (3, f_i))
        rng = np.random.default_rng([st.seed, 4, f_i])
        for i, c in enumerate(conds):
            # uniform in the run's last 5/8 after settling (for 1000 s runs: 500-900 s, the
            # turbulence study's span)
            t_f = round(st.settle_s + float(rng.uniform(0.375, 0.875))
                        * (st.duration_s - st.settle_s), 1)
            row = {**condition_factors(c, config, st), **base,
                   "wave_seed": st.seed * 1_000_000 + 300000 + 1000 * f_i + i,
                   "fault_kind": kind, "fault_line": line, "fault_time_s": t_f}
            if kind == "anchor":
                row["fault_size_m"] = drag
            out["faults"].append({"condition": c, "row": row, "fault": label})
    out["operating_share"] = operating_share(site, config, st.seed)
    if st.threshold_model == "strata":
        out["tail_share"] = operating_share(site, config, st.seed,
                                            hs_min_m=st.calibration_tail_hs_m)[1]
    if np.isfinite(st.unmonitored_hs_m) or np.isfinite(st.unmonitored_tp_s):
        out["unmonitored_share"] = _unmonitored_share(site, config, st)
    return out


def _unmonitored_share(site, config, st: SiteSettings, n: int = 100_000) -> float:
    """The share of the operating hours outside the detector's envelope (the draws of
    :func:`operating_share`; the site's Tp as drawn)."""
    d = site.sample(n, np.random.default_rng([st.seed, 99]))
    hub = hub_wind(d["u_ref"], site.wind_height_m, config)
    cc = config.controller
    on = (hub >= cc.cut_in_wind_m_s) & (hub <= cc.cut_out_wind_m_s)
    return float(np.mean(~monitored(np.asarray(d["hs"])[on], np.asarray(d["tp"])[on], st)))


def _campaign(name: str, text: str, out: Path, config_path, client, st: SiteSettings):
    path = out / f"design_{name}.toml"
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    design = parse_design(text, base_dir=out, name=f"site-{name}",
                          default_config=config_path)
    _log(f"{name}: {len(design.tasks)} tasks in {out / name} (design {path.name})", st.progress)
    summary = run_campaign(design, out / name, client=client, progress=st.progress)
    if not summary["complete"]:
        raise InputError(f"campaign {out / name}", f"{summary['rows']}/{summary['tasks']} rows",
                         "every task run (run the study again to resume)")
    df = load_results(out / name)
    ids = {t.task_id: t.index for t in design.tasks}
    df = df[df["task_id"].isin(ids)].copy()
    df["order"] = df["task_id"].map(ids)
    return design, df.sort_values("order").reset_index(drop=True), summary


def _whitening(df, st: SiteSettings):
    """The whitening of phase 2 and 3 from phase 1's rows: pooled over the whole calibration
    sample, and with ``st.whitening == "wind"`` per grid wind of at least
    ``st.whitening_min_runs`` calibration runs (the other winds take the pooled one).
    ``(summary, the detector's JSON setting)``."""
    ok = df[df["status"] == "ok"]
    pooled = pool_residual_stats(list(ok["sitecusum_residual"]))
    by_wind = {}
    if st.whitening == "wind":
        for w, g in ok.groupby("wind_m_s"):
            if len(g) >= st.whitening_min_runs:
                b = pool_residual_stats(list(g["sitecusum_residual"]))
                by_wind[f"{w:g}"] = {"z_mean": b["z_mean"], "sigma": b["sigma"]}
    text = {"z_mean": pooled["z_mean"], "sigma": pooled["sigma"]}
    if by_wind:
        text["by_wind"] = by_wind
    return {"samples": pooled["samples"], "by_wind": sorted(by_wind, key=float)}, \
        json.dumps(text)


def _whitening_phase(cal_rows, out: Path, config_path, client, st: SiteSettings):
    """Phase 1 (``sitecusum`` only: ``scheduled`` whitens by its own innovation covariance and
    skips it): ``(rows, campaign summary, whitening summary, the detector's setting)``."""
    if st.detector == "scheduled":
        _log("the scheduled observer whitens by its own innovation covariance: no phase 1",
             st.progress)
        return None, None, {"samples": 0, "by_wind": [], "mode": "innovation"}, ""
    _, w_df, w_sum = _campaign("whitening", _design_text(
        "site-whitening", st, cal_rows, None), out, config_path, client, st)
    white, whitening = _whitening(w_df, st)
    _log(f"the site's whitening ({st.whitening}): residual mean and covariance of "
         f"{white['samples']} samples of the calibration sample"
         + (f", {len(white['by_wind'])} grid winds of their own" if white["by_wind"] else ""),
         st.progress)
    return w_df, w_sum, {**white, "mode": st.whitening}, whitening


def _threshold(df, st: SiteSettings, tail_share: float | None = None):
    """ONE threshold from the calibration rows: one exponential tail of all their excursions,
    or (``threshold_model = "strata"``) one per Hs stratum, below and at or above
    ``calibration_tail_hs_m``, weighted by the site's share of hours (``1 - tail_share``,
    ``tail_share``) and floored at the largest CUSUM (:func:`calibrate_from_strata`)."""
    ok = df[df["status"] == "ok"]
    ok = ok[monitored(ok["hs_m"], ok["tp_s"], st)]      # the envelope's runs only
    if ok.empty:
        raise InputError("site calibration sample", "no healthy run completed",
                         "at least one completed run", "; ".join(df["error"].head(3)))
    d = st.detector
    target = st.target_years * SECONDS_PER_YEAR
    p = int(ok[f"{d}_outputs"].iloc[0])
    if st.threshold_model == "strata":
        rough = ok["hs_m"].to_numpy(float) >= st.calibration_tail_hs_m
        strata = [{"maxima": [np.array(json.loads(s)) for s in g[f"{d}_excursions"]],
                   "seconds": float(g[f"{d}_healthy_s"].sum()), "weight": w}
                  for g, w in ((ok[~rough], 1.0 - tail_share), (ok[rough], tail_share))]
        return calibrate_from_strata(strata, p, target_mtbfa_s=target)
    maxima = [np.array(json.loads(s)) for s in ok[f"{d}_excursions"]]
    return calibrate_from_excursions(maxima, float(ok[f"{d}_healthy_s"].sum()), p,
                                     target_mtbfa_s=target)


def run_site_study(config_path=None, out_dir="results/site", settings: SiteSettings | None = None,
                   client=None, **kwargs) -> dict:
    """The site study (module docstring) into ``out_dir``: ``summary.json``, ``report.md``,
    ``results.h5``, ``site_map.png`` and the two campaign directories with their designs.

    Parameters
    ----------
    config_path : str or Path, optional
        The configuration file (default: the built-in one), the campaigns' ``config =
        "default"``.
    out_dir : str or Path
        The output directory; a second call with the same settings resumes.
    settings : SiteSettings, optional
        The settings (default ``SiteSettings()``); ``**kwargs`` replace its fields.
    client : distributed.Client, optional
        A dask client to run on (default: a new local cluster of ``jobs`` workers, or
        ``scheduler``'s).
    """
    from ..runs.cluster import connect      # lazy: dask is needed only here

    t0, c0 = time.perf_counter(), time.process_time()
    st = SiteSettings.resolve(settings, kwargs)
    config = load_config(config_path)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _log(f"sampling the site ({st.csv or st.site}, seed {st.seed})", st.progress)
    plan = site_designs(config, st)
    own = client is None
    cluster = None
    if own:
        client, cluster = connect(st.scheduler, st.jobs, workers_flag="--jobs")
    try:
        cal_rows = [c["row"] for c in plan["calibration"]]
        w_df, w_sum, white, whitening = _whitening_phase(cal_rows, out, config_path, client,
                                                         st)
        _, cal_df, cal_sum = _campaign("calibration", _design_text(
            "site-calibration", st, cal_rows, None, whitening), out, config_path, client, st)
        cus = _threshold(cal_df, st, plan.get("tail_share"))
        _log(f"ONE CUSUM threshold {cus.threshold:.2f} nats for one false alarm per "
             f"{st.target_years:g} year(s) from {cus.healthy_seconds / 3600:.2f} calibration "
             f"hours (extrapolated x{cus.extrapolation_factor:.0f})", st.progress)
        test_rows = [c["row"] for c in plan["healthy"]] + [c["row"] for c in plan["faults"]]
        _, test_df, test_sum = _campaign("test", _design_text("site-test", st, test_rows,
                                                              cus.threshold, whitening),
                                         out, config_path, client, st)
    finally:
        if own:
            client.close()
            if cluster is not None:
                cluster.close()
    summary = evaluate(plan, st, cus, cal_df, test_df, FAULTS, MISALIGNMENT_BANDS_DEG)
    cpu_rows = float(sum(df["cpu_time_s"].sum() for df in (w_df, cal_df, test_df)
                         if df is not None))
    summary.update(seconds=time.perf_counter() - t0, client_cpu_s=time.process_time() - c0,
                   task_cpu_s=cpu_rows, out_dir=str(out),
                   campaigns={name: {k: cs[k] for k in ("tasks", "ran", "skipped", "ok",
                                                        "failed", "wall_s")}
                              for name, cs in (("whitening", w_sum), ("calibration", cal_sum),
                                               ("test", test_sum)) if cs is not None},
                   detector=st.detector,
                   whitening={"mode": white["mode"], "samples": white["samples"],
                              "own_winds_m_s": white["by_wind"]},
                   settings={k: getattr(st, k) for k in st.__dataclass_fields__},
                   sites_shipped=list(SITES))
    write_outputs(out, summary, plan, cal_df, test_df)
    return summary
