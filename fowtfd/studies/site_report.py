"""The site study's numbers and files (:mod:`.site`): false alarms per year of the site, every
fault's detection delay in every sampled condition, the map by misalignment; ``summary.json``,
``report.md``, ``results.h5`` and ``site_map.png``."""

from __future__ import annotations

import json
import math

import numpy as np

from ..io import atomic_path, dataset, provenance
from ..plots.site import site_figure

__all__ = ["evaluate", "write_outputs", "misalignment_map", "monitored"]

_HOURS_PER_YEAR = 365.25 * 24.0


def monitored(hs_m, tp_s, st) -> np.ndarray:
    """Whether the detector monitors the sea states ``(hs_m, tp_s)`` (arrays): all but those
    with Hs >= ``st.unmonitored_hs_m`` AND Tp >= ``st.unmonitored_tp_s`` (the operating
    envelope, off by default: both infinite); an operator has Hs and Tp from a buoy or the
    wave radar."""
    hs, tp = np.asarray(hs_m, float), np.asarray(tp_s, float)
    return ~((hs >= st.unmonitored_hs_m) & (tp >= st.unmonitored_tp_s))


def _band(mis: float, bands) -> int:
    a = abs(mis)
    for j in range(len(bands) - 1):
        if bands[j] <= a <= bands[j + 1]:
            return j
    return len(bands) - 2


def misalignment_map(cells: list[dict], faults, bands) -> dict:
    """Per fault and band of |misalignment|: runs, detected (no alarm before the fault), share
    and median delay of the detected."""
    out = {}
    for label in faults:
        row = []
        for j in range(len(bands) - 1):
            cs = [c for c in cells if c["fault"] == label
                  and _band(c["misalignment_deg"], bands) == j]
            det = [c["detection_s"] for c in cs if c["detectable"]]
            row.append({"band_deg": [bands[j], bands[j + 1]], "runs": len(cs),
                        "detected": len(det),
                        "share": len(det) / len(cs) if cs else None,
                        "median_delay_s": float(np.median(det)) if det else None})
        out[label] = row
    return out


def _fault_cells(plan, test_df, st) -> list[dict]:
    n_h = len(plan["healthy"])
    cells = []
    for j, f in enumerate(plan["faults"]):
        r = test_df.iloc[n_h + j]
        if not monitored(r["hs_m"], r["tp_s"], st):
            c = f["condition"]
            cells.append({"fault": f["fault"], "task_id": r["task_id"], "status": "not monitored",
                          "wind_m_s": float(r["wind_m_s"]), "hub_wind_m_s": c["hub_wind_m_s"],
                          "hs_m": c["hs_m"], "tp_s": c["tp_s"],
                          "misalignment_deg": c["misalignment_deg"],
                          "fault_time_s": float(r["fault_time_s"]), "alarm_before_fault": False,
                          "detectable": False, "detection_s": None,
                          "cusum_max_after_nats": None})
            continue
        ok = r["status"] == "ok"
        early = ok and int(r["false_alarms_before_fault"]) > 0
        det = ok and bool(r["detected"]) and not early
        c = f["condition"]
        cells.append({"fault": f["fault"], "task_id": r["task_id"], "status": r["status"],
                      "wind_m_s": float(r["wind_m_s"]), "hub_wind_m_s": c["hub_wind_m_s"],
                      "hs_m": c["hs_m"], "tp_s": c["tp_s"],
                      "misalignment_deg": c["misalignment_deg"],
                      "fault_time_s": float(r["fault_time_s"]),
                      "alarm_before_fault": bool(early), "detectable": bool(det),
                      "detection_s": float(r["detection_time_s"]) if det else None,
                      "cusum_max_after_nats": float(r["d_max_after_fault"]) if ok else None})
    return cells


#: the healthy runs' bins of Hs [m] (the largest CUSUM per bin: how the residual grows)
HS_BINS_M = (0.0, 1.0, 2.0, 3.0, 4.0, 6.0, 30.0)


def healthy_by_condition(plan, healthy, prefix: str, bands) -> dict:
    """Per bin of Hs (:data:`HS_BINS_M`) and band of |misalignment| (``bands``) of the healthy
    test runs: runs, false alarms, the largest and the median of the runs' largest CUSUM."""
    rows = []
    for i, r in healthy.iterrows():      # the index: the healthy run's place in the plan
        if r["status"] == "ok":
            c = plan["healthy"][i]["condition"]
            rows.append((c["hs_m"], abs(c["misalignment_deg"]), c["tp_s"],
                         int(r["false_alarms_before_fault"]), float(r[f"{prefix}_max_nats"])))
    out = {}
    for key, col, edges in (("hs_m", 0, HS_BINS_M), ("misalignment_deg", 1, bands)):
        cells = []
        for j in range(len(edges) - 1):
            sel = [q for q in rows if (edges[j] <= q[col] < edges[j + 1])
                   or (j == len(edges) - 2 and q[col] == edges[-1])]
            g = [q[4] for q in sel]
            cells.append({"bin": [edges[j], edges[j + 1]], "runs": len(sel),
                          "false_alarms": sum(q[3] for q in sel),
                          "max_cusum_nats": max(g) if g else None,
                          "median_max_cusum_nats": float(np.median(g)) if g else None})
        out[key] = cells
    if len(rows) > 2:                  # rank correlations of the run's largest CUSUM
        from scipy.stats import spearmanr
        a = np.array(rows, float)
        out["spearman_max_cusum"] = {k: float(spearmanr(a[:, j], a[:, 4])[0]) for k, j in
                                     (("hs_m", 0), ("abs_misalignment_deg", 1), ("tp_s", 2))}
    return out


def evaluate(plan, st, cus, cal_df, test_df, faults, bands) -> dict:
    """The summary's numbers (module docstring); ``faults``: the fault table of
    :data:`fowtfd.studies.site.FAULTS`, ``bands``: the map's |misalignment| band edges."""
    n_h = len(plan["healthy"])
    det = st.detector
    every = test_df.iloc[:n_h]
    on = monitored(every["hs_m"], every["tp_s"], st)
    healthy, off = every[on], every[~on & (every["status"] == "ok")]
    ok = healthy[healthy["status"] == "ok"]
    hours = float(ok[f"{det}_healthy_s"].sum()) / 3600.0
    n_fa = int(ok["false_alarms_before_fault"].sum())
    per_h = n_fa / hours if hours > 0 else None
    share = plan["operating_share"]
    per_wind = {}
    for _, r in ok.iterrows():
        w = per_wind.setdefault(f"{r['wind_m_s']:g}", {"runs": 0, "hours": 0.0,
                                                        "false_alarms": 0, "cusum_max_nats": 0.0})
        w["runs"] += 1
        w["hours"] += float(r[f"{det}_healthy_s"]) / 3600.0
        w["false_alarms"] += int(r["false_alarms_before_fault"])
        w["cusum_max_nats"] = max(w["cusum_max_nats"], float(r[f"{det}_max_nats"]))
    cells = _fault_cells(plan, test_df, st)
    labels = [f[0] for f in faults]
    faults = {}
    watched = [c for c in cells if c["status"] != "not monitored"]
    for label in labels:
        cs = [c for c in watched if c["fault"] == label]
        d = [c["detection_s"] for c in cs if c["detectable"]]
        faults[label] = {"runs": len(cs), "detected": len(d),
                         "alarm_before_fault": sum(c["alarm_before_fault"] for c in cs),
                         "failed": sum(c["status"] not in ("ok", "not monitored")
                                       for c in cs),
                         "not_monitored": sum(c["fault"] == label for c in cells)
                         - len(cs),
                         "median_delay_s": float(np.median(d)) if d else None,
                         "max_delay_s": float(np.max(d)) if d else None}
    site = plan["site"]
    return {
        "site": {"name": site.name, "source": site.source,
                 "wind_height_m": site.wind_height_m, "sea": dict(site.sea),
                 "misalignment": plan["misalignment"], "operating_share": share,
                 "draws": plan["draws"]},
        "cusum": cus.to_dict(), "target_years": st.target_years,
        "calibration": {"runs": int(len(cal_df)), "ok": int((cal_df["status"] == "ok").sum()),
                        "hours": cus.healthy_seconds / 3600.0},
        "healthy": {"runs": int(len(healthy)), "ok": int(len(ok)), "hours": hours,
                    "false_alarms": n_fa, "per_operating_hour": per_h,
                    "per_year_of_operation": None if per_h is None else per_h * _HOURS_PER_YEAR,
                    "per_calendar_year": None if per_h is None
                    else per_h * _HOURS_PER_YEAR * share,
                    "per_wind": per_wind,
                    "by_condition": healthy_by_condition(plan, healthy, det, bands)},
        "envelope": {"unmonitored_hs_m": st.unmonitored_hs_m,
                     "unmonitored_tp_s": st.unmonitored_tp_s,
                     "healthy_runs_not_monitored": int(len(off)),
                     "healthy_hours_not_monitored": float(off[f"{det}_healthy_s"].sum()) / 3600,
                     "false_alarms_not_monitored": int(off["false_alarms_before_fault"].sum()),
                     "site_share_not_monitored": plan.get("unmonitored_share", 0.0)},
        "faults": faults, "fault_runs": cells,
        "map": {"bands_deg": list(bands), "faults": misalignment_map(watched, labels, bands)},
        "isolation": "not computed by this study (see fowtfd.studies.headings)",
    }


def _num(x, fmt="{:.3g}") -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else fmt.format(x)


def _whitening_text(w: dict) -> str:
    if w["mode"] == "innovation":
        return ("Whitening: the scheduled observer's own innovation covariance (no calibration "
                "sample needed).")
    return (f"Whitening ({w['mode']}): the residual's mean and covariance from the calibration "
            f"sample's {w['samples']} samples"
            + (f", of their own at the grid winds {', '.join(w['own_winds_m_s'])} m/s (the "
               "others pooled)" if w['own_winds_m_s'] else ", pooled") + ".")


def _envelope_text(e) -> list:
    if e is None or not (math.isfinite(e["unmonitored_hs_m"])
                         or math.isfinite(e["unmonitored_tp_s"])):
        return []
    return [(f"Not monitored (Hs >= {e['unmonitored_hs_m']:g} m and Tp >= "
             f"{e['unmonitored_tp_s']:g} s): {e['healthy_runs_not_monitored']} healthy runs, "
             f"{e['healthy_hours_not_monitored']:.2f} h ({e['false_alarms_not_monitored']} "
             f"alarms there, not counted); {100 * e['site_share_not_monitored']:.2f} % of the "
             "site's operating hours."), ""]


def _report(s: dict) -> str:
    si, h, cu = s["site"], s["healthy"], s["cusum"]
    mis = si["misalignment"]
    lines = [f"# fowtfd: mooring fault detection over the site {si['name']}", "",
             f"Site model: {si['source']} (wind at {si['wind_height_m']:g} m). Wind-wave "
             f"misalignment: normal, mean {mis['mean_deg']:g} deg, std {mis['std_deg']:g} deg "
             f"({mis['source']}). Operating share of the site's hours (hub wind in "
             f"[cut-in, cut-out]): {si['operating_share']:.3f}.", "",
             f"Detector: {s.get('detector', 'sitecusum')}. " + _whitening_text(s["whitening"]),
             "",
             f"ONE CUSUM threshold {cu['threshold']:.2f} nats for one false alarm per "
             f"{s['target_years']:g} year(s) of operation, from {s['calibration']['ok']} healthy "
             f"runs of the site ({s['calibration']['hours']:.2f} h; extrapolated "
             f"x{cu['extrapolation_factor']:.0f}; 90 % interval {cu['threshold_90'][0]:.1f}-"
             f"{cu['threshold_90'][1]:.1f} nats).", "",
             f"## False alarms: {h['false_alarms']} in {h['hours']:.2f} healthy hours of the "
             f"site ({h['ok']} runs)", "", *_envelope_text(s.get("envelope")),
             f"Per operating hour {_num(h['per_operating_hour'])}, per year of operation "
             f"{_num(h['per_year_of_operation'])}, per calendar year of the site "
             f"{_num(h['per_calendar_year'])} (the target: {1 / s['target_years']:g} per year "
             "of operation).", "",
             "| hub wind (grid) [m/s] | runs | hours | false alarms | largest CUSUM [nats] |",
             "| --- | --- | --- | --- | --- |"]
    for w, v in sorted(h["per_wind"].items(), key=lambda kv: float(kv[0])):
        lines.append(f"| {w} | {v['runs']} | {v['hours']:.2f} | {v['false_alarms']} | "
                     f"{v['cusum_max_nats']:.1f} |")
    bc = h.get("by_condition", {})
    for key, name in (("hs_m", "Hs [m]"), ("misalignment_deg", "|misalignment| [deg]")):
        lines += ["", f"| healthy runs by {name} | runs | false alarms | largest CUSUM [nats] "
                  "| median of the runs' largest |", "| --- | --- | --- | --- | --- |"]
        for c in bc.get(key, []):
            lines.append(f"| {c['bin'][0]:g}-{c['bin'][1]:g} | {c['runs']} | "
                         f"{c['false_alarms']} | {_num(c['max_cusum_nats'], '{:.1f}')} | "
                         f"{_num(c['median_max_cusum_nats'], '{:.1f}')} |")
    lines += ["", "## Every fault run (detection delay [s]; '-' not detected, 'early' an alarm "
              "before the fault)", "",
              "| fault | hub wind [m/s] (grid) | Hs [m] | Tp [s] | misalignment [deg] | "
              "delay [s] |", "| --- | --- | --- | --- | --- | --- |"]
    for c in s["fault_runs"]:
        d = "early" if c["alarm_before_fault"] else ("failed" if c["status"] != "ok" else
                                                     _num(c["detection_s"], "{:.1f}"))
        lines.append(f"| {c['fault']} | {c['hub_wind_m_s']:.1f} ({c['wind_m_s']:g}) | "
                     f"{c['hs_m']:.2f} | {c['tp_s']:.2f} | {c['misalignment_deg']:.1f} | {d} |")
    bands = s["map"]["bands_deg"]
    lines += ["", "## Map: detected (no alarm before) of runs per |misalignment| band", "",
              "| fault | " + " | ".join(f"{a:g}-{b:g} deg" for a, b in zip(bands, bands[1:]))
              + " |", "| --- " * len(bands) + "|"]
    for label, row in s["map"]["faults"].items():
        lines.append(f"| {label} | " + " | ".join(
            "-" if c["runs"] == 0 else f"{c['detected']}/{c['runs']}" for c in row) + " |")
    lines += ["", f"Isolation: {s['isolation']}.",
              f"Wall time {s['seconds']:.0f} s; CPU of the tasks {s['task_cpu_s']:.0f} s "
              f"(rows, every session), of this client {s['client_cpu_s']:.0f} s.", ""]
    return "\n".join(lines)


def write_outputs(out, summary: dict, plan, cal_df, test_df) -> None:
    """``summary.json``, ``report.md``, ``results.h5`` (the conditions and the rows' numbers) and
    ``site_map.png`` in ``out``."""
    import h5py
    with atomic_path(out / "results.h5") as tmp, h5py.File(tmp, "w") as h:
        h.attrs["summary"] = json.dumps(summary, default=float)
        h.attrs.update(provenance())
        sets = {"calibration": (plan["calibration"], cal_df, 0),
                "healthy": (plan["healthy"], test_df, 0),
                "faults": (plan["faults"], test_df, len(plan["healthy"]))}
        for name, (items, df, off) in sets.items():
            g = h.create_group(name)
            rows = df.iloc[off:off + len(items)]
            for key, unit, what in (("hub_wind_m_s", "m/s", "hub-height mean wind drawn"),
                                    ("u_ref_m_s", "m/s", "reference-height mean wind drawn"),
                                    ("hs_m", "m", "significant wave height drawn"),
                                    ("tp_s", "s", "peak period drawn"),
                                    ("misalignment_deg", "deg",
                                     "wave heading relative to the wind drawn")):
                dataset(g, key, np.array([c["condition"][key] for c in items], float),
                        units=unit, description=what)
            dataset(g, "task_wind_m_s", rows["wind_m_s"].to_numpy(float), units="m/s",
                    description="the task's mean hub wind (the grid's)")
            extra = (("current_speed_m_s", "m/s", "the task's current"),
                     ("current_heading_deg", "deg", "where the current flows to (WaveDir)"),
                     ("wind_direction_deg", "deg", "the wind direction (PropagationDir)"),
                     ("yaw_error_deg", "deg", "the nacelle off the wind (NacYaw's sign)"))
            for key, unit, what in extra:
                if key in rows and rows[key].notna().any():     # where the site gives them
                    dataset(g, f"task_{key}", rows[key].to_numpy(float), units=unit,
                            description=f"{what}; NaN: the configuration's")
            for key, unit, what in (("detection_time_s", "s", "delay after the fault; NaN: "
                                     "none"), ("false_alarms_before_fault", "1",
                                               "alarm onsets before the fault or the end"),
                                    (f"{summary.get('detector', 'sitecusum')}_max_nats", "1",
                                     "largest CUSUM [nats]")):
                dataset(g, key, rows[key].to_numpy(float), units=unit, description=what)
            g.attrs["task_ids"] = json.dumps(list(rows["task_id"]))
    with atomic_path(out / "summary.json") as tmp:
        tmp.write_text(json.dumps(summary, indent=2, default=float))
    with atomic_path(out / "report.md") as tmp:
        tmp.write_text(_report(summary))
    site_figure(out / "site_map.png", summary)
