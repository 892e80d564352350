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


def _save(fig, path: Path) -> str:
    import matplotlib.pyplot as plt  # lazy: start-up time (matplotlib takes about 0.3 s to import)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    return str(path)


def _figures(df, s: dict, out: Path) -> list[str]:
    import matplotlib  # lazy: start-up time (matplotlib takes about 0.3 s to import)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # lazy: start-up time (matplotlib takes about 0.3 s to import)

    files = []
    dets = sorted({r["detector"] for r in s["detectors"]})
    colours = {d: f"C{i}" for i, d in enumerate(dets)}
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    pts = [r for r in s["tradeoff"] if r["delay_median_s"] is not None]
    cases = sorted({r["case"] for r in pts})
    marks = {c: "osv^DPX*<>"[i % 10] for i, c in enumerate(cases)}
    for r in pts:
        ax.scatter(r["false_alarms_per_hour"] or 0.0, r["delay_median_s"], alpha=0.7,
                   color=colours[r["detector"]], marker=marks[r["case"]])
    for d in dets:
        ax.scatter([], [], color=colours[d], marker="o", label=f"detector {d}")
    for c in cases:
        ax.scatter([], [], color="0.4", marker=marks[c], label=c)
    ax.set_xscale("symlog", linthresh=0.1)
    ax.set_xlim(left=-0.05)
    ax.set_xlabel("false alarms per hour (pooled, before the fault)")
    ax.set_ylabel("median detection delay [s]")
    ax.set_title("false alarms against detection delay: one point per fault and operating "
                 "condition\n(observer wind, turbulence, mean wind, Hs)", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    files.append(_save(fig, out / "far_vs_delay.png"))

    ok = df[(df["status"] == "ok") & (df["fault_kind"] != "none")]
    groups = [((d, c), g["detection_time_s"].to_numpy(float))
              for (d, c), g in ok.assign(_case=[_case(r) for _, r in ok.iterrows()])
              .groupby(["detector", "_case"], sort=True)] if len(ok) else []
    fig, ax = plt.subplots(figsize=(max(6, 1.2 * len(groups) + 2), 4.5))
    if groups:
        data = [v[np.isfinite(v)] for _, v in groups]
        ax.boxplot([d if len(d) else [np.nan] for d in data], showfliers=True)
        ax.set_xticks(range(1, len(groups) + 1),
                      [f"{d}\n{c}\n{len(v)}/{len(raw)} detected"
                       for ((d, c), raw), v in zip(groups, data)], fontsize=7)
    ax.set_ylabel("detection delay [s]")
    ax.set_title("detection delay per fault (detected runs)", fontsize=9)
    ax.grid(alpha=0.3, axis="y")
    files.append(_save(fig, out / "delay_by_fault.png"))

    rows = s["map"]
    fig, axes = plt.subplots(max(len(dets), 1), 2, figsize=(10, 3.8 * max(len(dets), 1)),
                             squeeze=False)
    for i, d in enumerate(dets):
        rr = [r for r in rows if r["detector"] == d]
        for j, (key, label, cmap) in enumerate(
                (("false_alarms_per_hour", "false alarms per hour", "viridis"),
                 ("detection_rate", "detection rate", "RdYlGn"))):
            ax = axes[i, j]
            vals = np.array([np.nan if r[key] is None else r[key] for r in rr], float)
            sc = ax.scatter([r["wind_m_s"] for r in rr], [r["hs_m"] for r in rr], c=vals,
                            cmap=cmap, marker="s", s=400, edgecolors="k",
                            **({"vmin": 0, "vmax": 1} if j else {}))
            fig.colorbar(sc, ax=ax, label=label)
            ax.set_xlabel("mean wind [m/s]")
            ax.set_ylabel("Hs [m]")
            ax.set_title(f"{d}: {label}", fontsize=9)
            ax.margins(0.2)
            ax.grid(alpha=0.3)
    files.append(_save(fig, out / "map_wind_sea.png"))
    return files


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
    files = _figures(df, s, rep) if s["rows"] else []
    with atomic_path(rep / "summary.md") as tmp:
        tmp.write_text(_markdown(s, name))
    s["files"] = [str(out_dir / "results.parquet"), str(rep / "summary.md"),
                  str(rep / "summary.json"), *files]
    with atomic_path(rep / "summary.json") as tmp:
        tmp.write_text(json.dumps(s, indent=1))
    return s
