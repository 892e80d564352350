"""``fowtfd campaign report``: a campaign's rows as summary tables (markdown + JSON) and figures.

Rates are pooled, not averaged per run: the false-alarm rate of a group of runs is its alarm
onsets over its healthy hours (from ``settle_s`` to the fault, or to the end of a healthy run),
the detection rate is the detected faulty runs over the faulty runs, and delays are over the
detected ones.  Only rows with ``status = "ok"`` enter the statistics; the failed ones are
counted and listed.

Files (in ``DIR/report/`` unless ``out``): ``summary.md``, ``summary.json``,
``far_vs_delay.png`` (false alarms per hour against detection delay, per detector and fault),
``delay_by_fault.png`` (delay distributions per fault), ``map_wind_sea.png`` (false alarms per
hour and detection rate over mean wind and significant wave height); and ``DIR/results.parquet``,
every row in one file.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ...io import atomic_path
from ...plots.campaign import campaign_figures
from .store import load_results

__all__ = ["write_report", "summarise"]


def _case(r) -> str:
    if r["fault_kind"] == "none":
        return "healthy"
    size = f" {r['fault_size_m']:g} m" if r["fault_kind"] == "anchor" else ""
    return f"line {int(r['fault_line'])} {r['fault_kind']}{size}"


def _num(x):
    x = float(x)
    return None if not math.isfinite(x) else x


def _stats(g) -> dict:
    """Pooled statistics of a group of ok rows (module docstring)."""
    hours = float(g["_healthy_h"].sum())
    fa = int(g["false_alarms_before_fault"].sum())
    faulty = g[g["fault_kind"] != "none"]
    delays = faulty["detection_time_s"].to_numpy(float)
    delays = delays[np.isfinite(delays)]
    q = (lambda p: _num(np.percentile(delays, p))) if len(delays) else (lambda p: None)
    return {"runs": int(len(g)), "healthy_hours": hours, "false_alarms": fa,
            "false_alarms_per_hour": fa / hours if hours > 0 else None,
            "faulty_runs": int(len(faulty)), "detected": int(len(delays)),
            "detection_rate": len(delays) / len(faulty) if len(faulty) else None,
            "delay_median_s": q(50), "delay_p90_s": q(90),
            "delay_max_s": _num(delays.max()) if len(delays) else None,
            "delay_mean_s": _num(delays.mean()) if len(delays) else None}


def summarise(df) -> dict:
    """The summary tables of a results DataFrame (:func:`~.store.load_results`)."""
    total = len(df)
    status = {str(k): int(v) for k, v in df["status"].value_counts().items()} if total else {}
    failed = df[df["status"] != "ok"]
    errors = [{"task_id": r["task_id"], "error": r["error"]} for _, r in failed.head(20).iterrows()]
    ok = df[df["status"] == "ok"].copy()
    out = {"rows": total, "status": status, "failed_examples": errors, "detectors": [],
           "faults": [], "map": [], "conditions": [], "tradeoff": []}
    if not len(ok):
        return out
    end = np.where(ok["fault_kind"] == "none", ok["duration_s"], ok["fault_time_s"])
    ok["_healthy_h"] = np.maximum(end - ok["settle_s"], 0) / 3600
    ok["_case"] = [_case(r) for _, r in ok.iterrows()]
    for det, g in ok.groupby("detector", sort=True):
        out["detectors"].append({"detector": det, **_stats(g)})
    for (det, case), g in ok.groupby(["detector", "_case"], sort=True):
        out["faults"].append({"detector": det, "case": case, **_stats(g)})
    for (det, w, hs), g in ok.groupby(["detector", "wind_m_s", "hs_m"], sort=True):
        out["map"].append({"detector": det, "wind_m_s": float(w), "hs_m": float(hs),
                           **_stats(g)})
    for (det, ow, tu), g in ok.groupby(["detector", "observer_wind", "turbulence"], sort=True):
        out["conditions"].append({"detector": det, "observer_wind": ow, "turbulence": tu,
                                  **_stats(g)})
    # the false alarm / delay trade-off: one point per fault and operating condition
    keys = ["detector", "_case", "observer_wind", "turbulence", "wind_m_s", "hs_m"]
    for k, g in ok[ok["fault_kind"] != "none"].groupby(keys, sort=True):
        out["tradeoff"].append({**dict(zip(["detector", "case", "observer_wind", "turbulence",
                                            "wind_m_s", "hs_m"], k)), **_stats(g)})
    return out


def _fmt(v, spec=".3g") -> str:
    return "-" if v is None else (f"{v:{spec}}" if isinstance(v, float) else str(v))


def _table(rows, keys) -> list[str]:
    head = [k for k, _ in keys]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for r in rows:
        lines.append("| " + " | ".join(_fmt(r[k]) for _, k in keys) + " |")
    return lines


_STAT_KEYS = [("runs", "runs"), ("FA/h", "false_alarms_per_hour"),
              ("faulty", "faulty_runs"), ("detection rate", "detection_rate"),
              ("delay median [s]", "delay_median_s"), ("delay p90 [s]", "delay_p90_s"),
              ("delay max [s]", "delay_max_s")]


def _markdown(s: dict, name: str) -> str:
    parts = [f"# Campaign {name}: {s['rows']} rows", "",
             "Status: " + ", ".join(f"{k} {v}" for k, v in s["status"].items()), "",
             "False alarms per hour (FA/h) are pooled over the healthy part of every run (after "
             "settle_s, before the fault); delays are over the detected faulty runs.", "",
             "## Per detector", "", *_table(s["detectors"], [("detector", "detector"),
                                                              *_STAT_KEYS]),
             "", "## Per detector and fault", "",
             *_table(s["faults"], [("detector", "detector"), ("case", "case"), *_STAT_KEYS]),
             "", "## Per detector, observer wind and turbulence", "",
             *_table(s["conditions"], [("detector", "detector"), ("observer wind",
                                                                  "observer_wind"),
                                       ("turbulence", "turbulence"), *_STAT_KEYS]),
             "", "## Over wind and sea state", "",
             *_table(s["map"], [("detector", "detector"), ("wind [m/s]", "wind_m_s"),
                                ("Hs [m]", "hs_m"), *_STAT_KEYS])]
    if s["failed_examples"]:
        parts += ["", "## Failed tasks (first 20)", ""]
        parts += [f"* `{e['task_id']}`: {e['error']}" for e in s["failed_examples"]]
    return "\n".join(parts) + "\n"


def _delay_groups(df) -> list:
    """Per (detector, fault case) the detection times of the fault runs that ran [s]."""
    ok = df[(df["status"] == "ok") & (df["fault_kind"] != "none")]
    return [((d, c), g["detection_time_s"].to_numpy(float))
            for (d, c), g in ok.assign(_case=[_case(r) for _, r in ok.iterrows()])
            .groupby(["detector", "_case"], sort=True)] if len(ok) else []


def write_report(out_dir: str | Path, out: str | Path | None = None) -> dict:
    """Write the report of the campaign in ``out_dir`` (module docstring); returns the summary
    with the written files."""
    out_dir = Path(out_dir)
    rep = Path(out) if out is not None else out_dir / "report"
    rep.mkdir(parents=True, exist_ok=True)
    table = load_results(out_dir, as_pandas=False)
    import pyarrow.parquet as pq  # lazy: optional dependency (pyarrow, extra "campaign")
    with atomic_path(out_dir / "results.parquet") as tmp:
        pq.write_table(table, tmp)
    df = table.to_pandas()
    design = out_dir / "design.json"
    name = json.loads(design.read_text()).get("name", out_dir.name) if design.exists() \
        else out_dir.name
    s = summarise(df)
    s["campaign"] = name
    if design.exists():
        s["design_tasks"] = json.loads(design.read_text()).get("tasks")
    files = campaign_figures(s, _delay_groups(df), rep) if s["rows"] else []
    with atomic_path(rep / "summary.md") as tmp:
        tmp.write_text(_markdown(s, name))
    s["files"] = [str(out_dir / "results.parquet"), str(rep / "summary.md"),
                  str(rep / "summary.json"), *files]
    with atomic_path(rep / "summary.json") as tmp:
        tmp.write_text(json.dumps(s, indent=1))
    return s
