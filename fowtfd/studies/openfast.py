"""fowtfd's plant side by side with OpenFAST on the same wind and the same waves (issue 26, item 5).

For each committed healthy OpenFAST reference run (``<data_dir>/<case>.h5``, made by
``benchmarks/openfast/reference_runs.py``: OpenFAST 4.1.2, the VolturnUS-S deck of ROSCO's test
case, flexible tower and blades, ROSCO, MoorDyn, second-order waves) the plant of the given
configuration (the import of that deck, ``fowtfd import openfast``) is run

* on the **same wind**: the rotor-effective wind of the run's TurbSim box computed by fowtfd's own
  inflow code (``<data_dir>/rews/<field>.h5``, ``benchmarks/openfast/rews_from_bts.py``: what
  ``fowtfd simulate --wind-file BOX.bts`` gives), shifted by the box's Taylor shift (InflowWind
  starts a non-periodic box half a grid width upstream of the rotor: at time ``t`` the rotor sees
  the box's ``t + W / (2 U)``, 13.1 s for the 420 m boxes at 16 m/s);
* on the **same waves**: OpenFAST's ``Wave1Elev`` at the platform origin, turned into components
  (:func:`fowtfd.models.waves.components_from_elevation`, inside the hydrodynamic database's band;
  the second-order part of the record taken as first order) and given to
  :meth:`fowtfd.models.simulate.Plant.run` (``waves=``; the plant's sea ramps up over
  ``[plant] wave_ramp_s``, OpenFAST's starts at full height: both are inside the skipped start);

for the case's duration (or ``duration_s``), and both are compared after ``skip_s`` (200 s): means
and standard deviations of surge, platform pitch, rotor speed, blade pitch and the three fairlead
tensions; the std split into the low-frequency (below 0.05 Hz: the slow drift and the
surge/pitch/rotor modes) and wave-frequency parts (0.05-0.5 Hz); Welch spectra of surge, pitch and
rotor speed; the driving REWS against OpenFAST's rotor-disc average ``RtVAvgxh``.  The targets
(issue 26): mean surge and pitch within 10 %, rotor speed within 0.1 rpm above rated, blade pitch
within 1 deg, std of surge, pitch and rotor speed within 20 %; natural periods within 5 % (needs
OpenFAST decay runs: reported as not measured until they are committed; fowtfd's periods from
:func:`fowtfd.models.platform.platform_report` are given).

Outputs in ``out_dir``: ``summary.json`` (also returned), ``summary.md``, ``results.h5`` (per
case: both series at the plant's output times, the spectra) and ``openfast_<case>.png``.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import h5py
import numpy as np
import scipy.signal

from ..config import Config, load_config
from ..errors import InputError
from ..importers.logs import read_log
from .openfast_attribution import MODELLED, attribution, attribution_markdown, variants_present
from .openfast_decay import (SWEEP, decay_comparison, steady_comparison, steady_sweep,
                             sweep_markdown)
from ..io import atomic_path, dataset, provenance
from ..models.hydro.database import database_for
from ..models.platform import platform_report
from ..models.rotor.operating import operating_points
from ..models.simulate import Plant
from ..models.waves import components_from_elevation
from ..plots.openfast import openfast_spectra_figure
from ..runs.progress import step_logger
from .settings import OpenFASTSettings

__all__ = [
    "QUANTITIES",
    "TARGETS",
    "OpenFASTSettings",
    "compare_case",
    "reference_cases",
    "rews_file_of",
    "run_openfast_comparison",
]

_log = step_logger("study openfast")

#: fowtfd name -> (shown unit, factor from SI); OpenFAST's channel via the log reader's map
QUANTITIES = {"surge": ("m", 1.0), "pitch": ("deg", 180 / math.pi),
              "rotor_speed": ("rpm", 30 / math.pi), "blade_pitch": ("deg", 180 / math.pi),
              "fairlead_tension_1": ("kN", 1e-3), "fairlead_tension_2": ("kN", 1e-3),
              "fairlead_tension_3": ("kN", 1e-3)}
#: issue 26 "Targets": (statistic, quantity) -> ("rel" relative / "abs" in the shown unit, bound)
TARGETS = {("mean", "surge"): ("rel", 0.10), ("mean", "pitch"): ("rel", 0.10),
           ("mean", "rotor_speed"): ("abs", 0.1), ("mean", "blade_pitch"): ("abs", 1.0),
           ("std", "surge"): ("rel", 0.20), ("std", "pitch"): ("rel", 0.20),
           ("std", "rotor_speed"): ("rel", 0.20)}
SPECTRA = ("surge", "pitch", "rotor_speed")
#: the split of the std: low frequency (slow drift, platform and rotor-speed modes) and waves
LOW_HZ, WAVE_HZ = 0.05, 0.5


def _case_settings(path: Path) -> dict:
    with h5py.File(path, "r") as f:
        if "case" not in f.attrs:
            raise InputError("openfast.data_dir", str(path), "an OpenFAST reference run with a "
                             "'case' attribute (benchmarks/openfast/reference_runs.py)")
        return json.loads(f.attrs["case"])


def rews_file_of(data_dir: Path, case: dict) -> Path | None:
    """The REWS file of a case's TurbSim box (``rews/U<wind>_S<seed>_T<dur>.h5``, the shortest
    box covering the case), or None."""
    best = None
    for p in sorted((data_dir / "rews").glob(f"U{case['wind']:g}_S{case['ts_seed']}_T*.h5")):
        try:
            length = float(p.stem.rsplit("_T", 1)[1])
        except ValueError:
            continue
        if length >= case["duration"] and (best is None or length < best[0]):
            best = (length, p)
    return None if best is None else best[1]


def reference_cases(st: OpenFASTSettings) -> list[tuple[str, Path, dict, Path]]:
    """(name, run file, case settings, REWS file) of the cases the study compares."""
    data = Path(st.data_dir)
    if not data.is_dir():
        raise InputError("openfast.data_dir (--openfast-data)", str(data),
                         "a folder of OpenFAST reference runs (tests/data/openfast)")
    found = {}
    for p in sorted(data.glob("*.h5")):
        with h5py.File(p, "r") as f:
            if "case" not in f.attrs:
                continue
        c = _case_settings(p)
        if c.get("kind") == "healthy" and c.get("duration", 0) > st.skip_s + 60:
            r = rews_file_of(data, c)
            if r is not None:
                found[c["name"]] = (c["name"], p, c, r)
    # an attribution variant (a part of OpenFAST's model switched off) and a run of another
    # controller tuning (split "tuned") are compared only by name
    names = st.cases or tuple(n for n, v in found.items()
                              if v[2].get("split") not in ("attribution", "tuned"))
    for n in names:
        if n not in found:
            raise InputError("openfast.cases (--openfast-cases)", n, "a healthy case longer "
                             f"than {st.skip_s + 60:g} s with its REWS in {data}/rews: "
                             f"{', '.join(found) or 'none'}")
    if not names:
        raise InputError("openfast.data_dir (--openfast-data)", str(data), "at least one healthy "
                         "case with its REWS (benchmarks/openfast/rews_from_bts.py)")
    return [found[n] for n in names]


def driving_wind(rews_path: Path, n: int, dt: float) -> tuple[np.ndarray, dict]:
    """The REWS at the rotor at ``t = k dt`` (``k < n``): the box's ``t + taylor_shift``."""
    with h5py.File(rews_path, "r") as f:
        tb, rews = f["time"][:].astype(float), f["rews"][:].astype(float)
        attrs = {k: (v.item() if hasattr(v, "item") else v) for k, v in f.attrs.items()
                 if k != "provenance"}
    t = np.arange(n) * dt + attrs["taylor_shift_s"]
    if t[-1] > tb[-1] + 1e-9:
        raise InputError("REWS file", str(rews_path), f"a box covering {t[-1]:.1f} s (it ends "
                         f"at {tb[-1]:.1f} s)")
    return np.interp(t, tb, rews), attrs


def _stats(x: np.ndarray, fs: float) -> dict:
    f, p = scipy.signal.welch(x - x.mean(), fs=fs, nperseg=min(2048, len(x)))
    df = f[1] - f[0]
    low = float(np.sqrt(np.sum(p[(f > 0) & (f < LOW_HZ)]) * df))
    wave = float(np.sqrt(np.sum(p[(f >= LOW_HZ) & (f <= WAVE_HZ)]) * df))
    return {"mean": float(x.mean()), "std": float(x.std()), "std_low": low, "std_wave": wave}


def _verdict(stat: str, q: str, fw: float, of: float) -> dict:
    kind, bound = TARGETS[(stat, q)]
    err = (fw - of) / abs(of) if kind == "rel" else fw - of
    return {"fowtfd": fw, "openfast": of, "error": err, "kind": kind, "bound": bound,
            "met": bool(abs(err) <= bound)}


def compare_case(plant: Plant, path: Path, case: dict, rews_path: Path,
                 st: OpenFASTSettings) -> tuple[dict, dict]:
    """One case: the plant on the run's wind and waves, and the comparison (row, series)."""
    log = read_log(path)
    dur = float(st.duration_s or case["duration"])
    dt = plant.dt
    n = round(dur / dt)
    t_of = log.time - log.time[0]
    rec = t_of < case["duration"] - 1e-9          # one period: the last sample is t = T
    band = (float(plant.db.omega[0]), float(plant.db.omega[-1]))
    waves = components_from_elevation(t_of[rec], log.signals["wave_elevation"][rec],
                                      omega_band=band)
    eta = log.signals["wave_elevation"][rec]
    wind, wattrs = driving_wind(rews_path, n, dt)
    res = plant.run(wind=wind, duration_s=dur, waves=waves, progress=st.progress)
    if res.status != "ok":
        raise InputError("openfast plant run", res.status, "a run that completes")
    t = res.time
    k0 = round(st.skip_s / dt)
    series, row = {"time": t}, {"case": case["name"], "wind_m_s": case["wind"],
                                "hs_m": case.get("Hs"), "tp_s": case.get("Tp"),
                                "duration_s": dur, "skip_s": st.skip_s, "stats": {},
                                "targets": {}}
    for q, (unit, k) in QUANTITIES.items():
        if q not in log.signals:
            continue
        fw = res.outputs[q] * k
        of = np.interp(t, t_of, log.signals[q]) * k
        series[q] = (fw, of)
        sf, so = _stats(fw[k0:], 1 / dt), _stats(of[k0:], 1 / dt)
        row["stats"][q] = {"unit": unit, "fowtfd": sf, "openfast": so}
        for stat in ("mean", "std"):
            if (stat, q) in TARGETS:
                row["targets"][f"{stat}_{q}"] = {"unit": unit, **_verdict(stat, q, sf[stat],
                                                                          so[stat])}
    with h5py.File(path, "r") as f:
        rt = f["channels/RtVAvgxh"][:].astype(float) if "channels/RtVAvgxh" in f else None
    row["inflow"] = {"rews_file": rews_path.name, "bts_sha256": wattrs.get("bts_sha256"),
                     "taylor_shift_s": wattrs["taylor_shift_s"],
                     "rews_mean_m_s": float(wind[k0:].mean()),
                     "rews_std_m_s": float(wind[k0:].std())}
    if rt is not None:
        r = np.interp(t, t_of, rt)[k0:]
        row["inflow"].update({"openfast_RtVAvgxh_mean_m_s": float(r.mean()),
                              "openfast_RtVAvgxh_std_m_s": float(r.std()),
                              "correlation": float(np.corrcoef(r, wind[k0:])[0, 1])})
    kept = float(np.sum(waves.amplitude**2) / 2 / np.var(eta))
    row["waves"] = {"record_hs_m": float(4 * np.std(eta)), "band_hs_m": waves.hs_m,
                    "band_rad_s": list(band), "variance_kept": kept,
                    "components": len(waves.omega)}
    spectra = {}
    for q in SPECTRA:
        fw, of = series[q]
        f, pf = scipy.signal.welch(fw[k0:] - fw[k0:].mean(), fs=1 / dt, nperseg=min(2048, n - k0))
        _, po = scipy.signal.welch(of[k0:] - of[k0:].mean(), fs=1 / dt, nperseg=min(2048, n - k0))
        spectra[q] = (f, pf, po)
    series["spectra"] = spectra
    row["plant_seconds"] = res.seconds
    return row, series


def run_openfast_comparison(config: Config | None = None, out_dir: str | Path = "results/openfast",
                            settings: OpenFASTSettings | None = None, **kwargs) -> dict:
    """fowtfd's plant beside the OpenFAST reference runs (the module's description).

    Parameters
    ----------
    config : Config, optional
        The configuration: the import of the reference deck (default: the built-in one, which is
        not that turbine: pass the import).
    out_dir : str or Path
        Where ``summary.json``, ``summary.md``, ``results.h5`` and the figures are written.
    settings : OpenFASTSettings, optional
        The study's settings (default: ``OpenFASTSettings()``).
    **kwargs
        Fields of :class:`~fowtfd.studies.settings.OpenFASTSettings` replacing those of
        ``settings``.

    Returns
    -------
    dict
        The summary (also ``summary.json``).
    """
    t0 = time.perf_counter()
    st = OpenFASTSettings.resolve(settings, kwargs)
    config = config if config is not None else load_config()
    cases = reference_cases(st)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    db = database_for(config)
    plant = Plant(config, db=db)
    rows, all_series = [], {}
    for name, path, case, rews in cases:
        _log(f"{name}: {case['wind']:g} m/s, Hs {case.get('Hs')} m, "
             f"{st.duration_s or case['duration']:g} s", st.progress)
        row, series = compare_case(plant, path, case, rews, st)
        row["figure"] = openfast_spectra_figure(out / f"openfast_{name}.png", row, series).name
        rows.append(row)
        all_series[name] = series
    periods = platform_report(config, db)["natural_periods_s"]
    decays = decay_comparison(st.data_dir, periods)
    steady = steady_comparison(plant, st.data_dir)
    sweep = steady_sweep(plant, st.data_dir, _rated_wind(config))
    met = [t["met"] for r in rows for t in r["targets"].values()]
    met += [d["met"] for d in decays.values()]
    met += [r["met"] for r in (steady or {}).get("rows", {}).values() if r["met"] is not None]
    met += [r[q]["met"] for r in (sweep or {}).get("rows", []) for q in SWEEP
            if r[q]["met"] is not None and r["case"] != (steady or {}).get("case")]
    summary = {"cases": rows, "targets_met": int(sum(met)), "targets_checked": len(met),
               "natural_periods": {"fowtfd_s": periods,
                                   "openfast_s": {k: d["openfast_period_s"]
                                                  for k, d in decays.items()} or None,
                                   "decays": decays,
                                   "status": "measured" if decays else "not measured: no "
                                             f"OpenFAST free-decay runs in {st.data_dir}"},
               "steady": steady, "steady_sweep": sweep,
               "attribution": attribution(steady, st.data_dir, rows, st.skip_s,
                                          _fowtfd_parts_off(config, db, cases, st)),
               "settings": {"data_dir": st.data_dir, "skip_s": st.skip_s,
                            "duration_s": st.duration_s},
               "seconds": time.perf_counter() - t0}
    _write(out, summary, all_series)
    return summary


def _rated_wind(config: Config) -> float:
    """The lowest wind [m/s] of region 3 (pitch control) on a 0.05 m/s grid from 8 m/s (below,
    the rotor at minimum speed can leave the table's tip-speed ratios)."""
    ops = operating_points(config, np.round(np.arange(8.0, config.controller.cut_out_wind_m_s,
                                                      0.05), 2))
    return float(next(o.wind_speed_m_s for o in ops if o.region == 3))


def _fowtfd_parts_off(config: Config, db, cases: list, st: OpenFASTSettings) -> dict:
    """fowtfd's plant with each part it models switched off where an attribution run switches
    it off in OpenFAST (:data:`.openfast_attribution.MODELLED`): the st16 comparison, and the
    h16_s1 case when the study compares it."""
    have = variants_present(st.data_dir)
    h16 = next((c for c in cases if c[0] == "h16_s1"), None)
    out = {"steady": {}, "turbulent": {}}
    for tag, edit in MODELLED.items():
        cfg = edit(config)
        if cfg is None:
            continue
        if tag in have["steady"]:
            out["steady"][tag] = steady_comparison(Plant(cfg, db=db), st.data_dir)
        if tag in have["turbulent"] and h16 is not None:
            out["turbulent"][tag] = compare_case(Plant(cfg, db=db), *h16[1:], st)[0]
    return out


def _write(out: Path, s: dict, all_series: dict) -> None:
    with atomic_path(out / "results.h5") as tmp, h5py.File(tmp, "w") as h:
        h.attrs["summary"] = json.dumps(s)
        h.attrs["provenance"] = json.dumps(provenance())
        for name, ser in all_series.items():
            g = h.create_group(f"cases/{name}")
            dataset(g, "time", ser["time"], units="s", description="the plant's output times")
            for q, (unit, _) in QUANTITIES.items():
                if q not in ser:
                    continue
                for who, v in zip(("fowtfd", "openfast"), ser[q]):
                    dataset(g, f"{who}/{q}", v, units=unit,
                            description=f"{q} of {who} at the plant's output times"
                                        + (" (interpolated from 20 Hz)" if who == "openfast"
                                           else ""))
            for q, (f, pf, po) in ser["spectra"].items():
                unit = QUANTITIES[q][0]
                dataset(g, f"spectra/{q}/frequency", f, units="Hz", description="Welch frequency")
                for who, p in (("fowtfd", pf), ("openfast", po)):
                    dataset(g, f"spectra/{q}/{who}", p, units=f"{unit}^2/Hz",
                            description=f"Welch PSD of {q} ({who}) after the skipped start")
    with atomic_path(out / "summary.md") as tmp:
        tmp.write_text(summary_markdown(s))
    with atomic_path(out / "summary.json") as tmp:
        tmp.write_text(json.dumps(s, indent=2))


def summary_markdown(s: dict) -> str:
    """The tables of the summary (Markdown)."""
    lines = ["# fowtfd's plant beside OpenFAST (same wind, same waves)", ""]
    for r in s["cases"]:
        lines += [(f"## {r['case']}: {r['wind_m_s']:g} m/s, Hs {r['hs_m']} m, Tp {r['tp_s']} s, "
                  f"{r['duration_s']:g} s (statistics after {r['skip_s']:g} s)"), "",
                  ("| quantity | unit | mean fowtfd | mean OpenFAST | std fowtfd | std OpenFAST "
                  "| std <0.05 Hz fowtfd / OpenFAST | std 0.05-0.5 Hz fowtfd / OpenFAST |"),
                  "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for q, v in r["stats"].items():
            a, b = v["fowtfd"], v["openfast"]
            lines.append(f"| {q} | {v['unit']} | {a['mean']:.4g} | {b['mean']:.4g} | "
                         f"{a['std']:.3g} | {b['std']:.3g} | {a['std_low']:.3g} / "
                         f"{b['std_low']:.3g} | {a['std_wave']:.3g} / {b['std_wave']:.3g} |")
        lines += ["", "| target | fowtfd | OpenFAST | error | bound | met |",
                  "| --- | --- | --- | --- | --- | --- |"]
        for k, t in r["targets"].items():
            err = (f"{100 * t['error']:+.1f} %" if t["kind"] == "rel"
                   else f"{t['error']:+.3f} {t['unit']}")
            bound = (f"{100 * t['bound']:.0f} %" if t["kind"] == "rel"
                     else f"{t['bound']:g} {t['unit']}")
            lines.append(f"| {k} | {t['fowtfd']:.4g} | {t['openfast']:.4g} | {err} | {bound} | "
                         f"{'yes' if t['met'] else 'no'} |")
        i, w = r["inflow"], r["waves"]
        lines += ["", f"Wind: REWS {i['rews_mean_m_s']:.3f} m/s mean, {i['rews_std_m_s']:.3f} std "
                  f"(box {i['rews_file']}, Taylor shift {i['taylor_shift_s']:.3f} s)"
                  + (f"; OpenFAST's RtVAvgxh {i['openfast_RtVAvgxh_mean_m_s']:.3f} / "
                     f"{i['openfast_RtVAvgxh_std_m_s']:.3f}, correlation {i['correlation']:.3f}"
                     if "correlation" in i else "") + ".",
                  (f"Waves: record Hs {w['record_hs_m']:.3f} m, in the band {w['band_hs_m']:.3f} m "
                  f"({100 * w['variance_kept']:.2f} % of the variance, {w['components']} "
                  "components)."), ""]
    p = s["natural_periods"]
    lines += [f"Targets met: {s['targets_met']} of {s['targets_checked']}.", "",
              "Natural periods (fowtfd, s): " + ", ".join(f"{k} {v:.1f}" for k, v in
                                                         p["fowtfd_s"].items())
              + f"; OpenFAST: {p['status']}.", ""]
    for dof, d in p.get("decays", {}).items():
        lines.append(f"- {dof} decay ({d['case']}): OpenFAST {d['openfast_period_s']:.2f} s "
                     f"(damping ratio {d['openfast_damping_ratio']:.3f}), fowtfd "
                     f"{d['fowtfd_period_s']:.2f} s, {100 * d['error']:+.1f} % "
                     f"({'met' if d['met'] else 'missed'})")
    if s.get("steady"):
        st = s["steady"]
        lines += ["", f"Steady {st['wind_m_s']:g} m/s, still water ({st['case']}, OpenFAST's "
                  f"last {st['window_s']:g} s):", "",
                  "| quantity | fowtfd | OpenFAST (std) | error | target |", "|---|---|---|---|---|"]
        for q, r in st["rows"].items():
            e = f"{100 * r['error']:+.1f} %" if r["kind"] == "relative" else f"{r['error']:+.3f}"
            tgt = "-" if r["met"] is None else ("met" if r["met"] else "missed")
            lines.append(f"| {q} [{r['unit']}] | {r['fowtfd']:.4g} | {r['openfast']:.4g} "
                         f"({r['openfast_std']:.3g}) | {e} | {tgt} |")
    lines += sweep_markdown(s.get("steady_sweep"))
    lines += attribution_markdown(s.get("attribution"))
    lines.append("")
    return "\n".join(lines)
