"""Benchmark: campaigns on dask (issue 17).  Prints one JSON object.

* ``paper_runs``: 40 paper-length runs (1600 s, constant wind 16 m/s, Hs 2.66 m, Tp 7.42 s, wave
  seeds 1..40, line 1 parted at the fairlead at 1500 s), each with its observer and the paper's
  detector, on a LocalCluster of 1 and of 2 workers (fresh clusters, fresh directories; the
  compiled plant comes from fowtfd's disk cache).  ``wall_s``: the whole ``run_campaign`` call
  including the cluster's start; ``campaign_s``: after the cluster is up (calibration included);
  ``speedup``: the ratio of the 1-worker to the 2-worker time.  ``rows_identical``: the numeric
  columns of the two campaigns compared bit for bit.
* ``overhead``: scheduling overhead per task, two ways: (a) 1,000 trivial tasks (the whole
  machinery: design expansion, submission window, worker, row file written and renamed, result
  back to the client, progress; only the plant run and the observer replaced by a no-op) on 2
  workers: ``(wall x workers - sum of task times) / tasks``; (b) the same from the 40-run
  campaigns: ``(campaign time after calibration x workers - sum of task wall times) / tasks``.
* ``memory``: for the 1,000-task campaign: the client's resident memory before and at its peak
  (sampled every 20 ms by psutil), the rows on disk, and the 1,000-row table in memory
  (pyarrow ``nbytes``) and the time to load it.

* ``memory_short_runs``: 1,000 real tasks (plant, observer, detector, row), short ones (30 s
  runs, 10 s settling; 250 wave seeds x healthy / line 1 parted x the paper and CUSUM
  detectors) on a fresh 2-worker LocalCluster started by ``run_campaign`` as ``fowtfd campaign
  run`` does: the resident memory of the client (with the scheduler and nannies) and of the two
  worker processes, after 100 rows and at the end, peaks, and the growth per 1,000 tasks.

``machine_parallelism_*``: 2 x (a CPU loop alone) / (two at once), measured before and after: 2.0
on two idle cores, less when other jobs share the machine (the speed-up cannot exceed it).

Run: ``.venv/bin/python benchmarks/bench_campaign.py`` (about 4 minutes on 2 cores;
``--parts memory`` for the short-run memory campaign alone, ``--parts paper,overhead`` without).
Targets: speed-up >= 1.8x on 2 cores, overhead < 50 ms per task, bounded client memory.
"""

import json
import math
import os
import platform
import shutil
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

PAPER = """
[campaign]
name = "bench-paper-40"
[factors]
wind_m_s = 16.0
hs_m = 2.66
tp_s = 7.42
duration_s = 1600
wave_seed = {start = 1, stop = 40}
fault_kind = "fairlead"
fault_line = 1
fault_time_s = 1500
"""

#: 1,000 real but short tasks: 250 wave seeds x healthy / line 1 parted at 20 s x the two
#: detectors, 30 s runs (10 s settling), one calibration of two 200 s runs for both detectors
SHORT = """
[campaign]
name = "bench-short-1000"
settle_s = 10
calibration_duration_s = 200
[factors]
duration_s = 30
wave_seed = {start = 1, stop = 250}
detector = ["paper", "cusum"]
fault_kind = ["none", "fairlead"]
fault_line = 1
fault_time_s = 20
"""

TINY = """
[campaign]
name = "bench-tiny-1000"
[factors]
wave_seed = {start = 1, stop = 1000}
"""


def trivial(task, settings):
    """A no-op task: the standard columns, no plant."""
    return {"detection_time_s": math.nan, "detected": False, "false_alarms_before_fault": 0,
            "false_alarms_per_hour": 0.0, "d_max_before_fault": 0.0,
            "d_max_after_fault": math.nan, "threshold": 1.0, "plant_status": "skipped",
            "setup_s": 0.0}


class PeakRSS:
    def __init__(self):
        import psutil
        self.proc = psutil.Process()
        self.start = self.peak = self.proc.memory_info().rss
        self._stop = threading.Event()
        self._t = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.is_set():
            self.peak = max(self.peak, self.proc.memory_info().rss)
            time.sleep(0.02)

    def __enter__(self):
        self._t.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._t.join()


class TreeRSS:
    """The resident memory of this process and of its children (the LocalCluster's worker
    processes), and the rows written, every ``every`` seconds."""

    def __init__(self, rows_dir: Path, every: float = 0.25):
        import psutil
        self.proc, self.rows_dir, self.every = psutil.Process(), rows_dir, every
        self.samples = []           # (seconds, rows, client MB, workers MB, workers)
        self._stop = threading.Event()
        self._t = threading.Thread(target=self._run, daemon=True)
        self.t0 = time.perf_counter()

    def _sample(self):
        import psutil
        own = self.proc.memory_info().rss
        kids = 0
        procs = self.proc.children(recursive=True)
        for c in procs:
            try:
                kids += c.memory_info().rss
            except psutil.Error:
                pass
        rows = sum(1 for _ in os.scandir(self.rows_dir)) if self.rows_dir.is_dir() else 0
        self.samples.append((time.perf_counter() - self.t0, rows, own / 2**20, kids / 2**20,
                             len(procs)))

    def _run(self):
        while not self._stop.is_set():
            self._sample()
            time.sleep(self.every)

    def __enter__(self):
        self._t.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._t.join()
        self._sample()

    def at_rows(self, n: int):
        """The first sample with at least ``n`` rows written."""
        return next((s for s in self.samples if s[1] >= n), self.samples[-1])


def memory_short_runs(tmp: Path) -> dict:
    """1,000 real short tasks (:data:`SHORT`, no time series) on a fresh 2-worker LocalCluster
    (:func:`fowtfd.studies.campaign.runner.connect`, as ``fowtfd campaign run``): the memory of
    the client and of the workers after 100 rows and at the end, and their peaks."""
    from fowtfd.studies.campaign import load_results, parse_design, run_campaign
    design = parse_design(SHORT, name="bench")
    out = tmp / "short"
    with TreeRSS(out / "rows") as mem:
        s = run_campaign(design, out, workers=2, progress=False)
    df = load_results(out)
    # the end: the first sample with every row written (before the cluster is closed)
    early, last = mem.at_rows(100), mem.at_rows(len(design.tasks))
    peak_c = max(x[2] for x in mem.samples)
    peak_w = max(x[3] for x in mem.samples if x[4] > 0)
    disk = sum(p.stat().st_size for p in (out / "rows").glob("*.parquet"))
    return {"tasks": len(design.tasks), "ok": int((df["status"] == "ok").sum()),
            "workers": 2, "wall_s": round(s["wall_s"], 1),
            "task_wall_mean_ms": round(1e3 * float(df["wall_time_s"].mean()), 1),
            "client_mb_before": round(mem.samples[0][2], 1),
            "client_mb_after_100_rows": round(early[2], 1),
            "client_mb_at_end": round(last[2], 1), "client_mb_peak": round(peak_c, 1),
            "workers_mb_after_100_rows": round(early[3], 1),
            "workers_mb_at_end": round(last[3], 1), "workers_mb_peak": round(peak_w, 1),
            "growth_mb_per_1000_tasks_client": round(
                (last[2] - early[2]) / max(last[1] - early[1], 1) * 1000, 1),
            "growth_mb_per_1000_tasks_workers": round(
                (last[3] - early[3]) / max(last[1] - early[1], 1) * 1000, 1),
            "rows_on_disk_mb": round(disk / 2**20, 2),
            "note": "real plant runs, 30 s each (10 s settling): the memory does not depend on "
                    "the run length but on the number of tasks; the workers' figure is the sum "
                    "of the two worker processes (each holds its compiled plant and the "
                    "calibration)"}


def _spin(n=6_000_000):
    t0 = time.perf_counter()
    x = 0
    for i in range(n):
        x += i
    return time.perf_counter() - t0


def parallelism() -> float:
    """What 2 processes get on this machine now: 2 x (one spin alone) / (two spins at once).
    2.0 on two idle cores; less when other jobs share the machine."""
    import multiprocessing as mp
    solo = min(_spin() for _ in range(2))
    with mp.get_context("spawn").Pool(2) as pool:
        pool.map(_spin, [10_000] * 2)               # start-up outside the timing
        t0 = time.perf_counter()
        pool.map(_spin, [6_000_000] * 2)
        both = time.perf_counter() - t0
    return round(2 * solo / both, 2)


def campaign(text, out, workers, **kw):
    from distributed import Client, LocalCluster

    from fowtfd.studies.campaign import parse_design, run_campaign
    design = parse_design(text, name="bench")
    t0 = time.perf_counter()
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      host="127.0.0.1", dashboard_address="127.0.0.1:0",
                      silence_logs=40) as cluster, \
            Client(cluster) as client:
        client.wait_for_workers(workers)
        t1 = time.perf_counter()
        s = run_campaign(design, out, client=client, progress=False, **kw)
        t2 = time.perf_counter()
    return {"wall_s": t2 - t0, "campaign_s": t2 - t1, "summary": s}


def task_phase(df):
    """Seconds from the first task's start to the last one's end (calibration excluded)."""
    import pandas as pd
    start = pd.to_datetime(df["started_utc"])
    end = start + pd.to_timedelta(df["wall_time_s"], unit="s")
    return (end.max() - start.min()).total_seconds()


def main(parts=("paper", "overhead", "memory")):
    from fowtfd.studies.campaign import load_results
    from fowtfd.studies.campaign.store import NONDETERMINISTIC

    tmp = Path(tempfile.mkdtemp(prefix="fowtfd_bench_campaign_"))
    res = {"benchmark": "campaign", "machine": platform.machine(), "cpus": os.cpu_count(),
           "python": platform.python_version(), "parts": list(parts)}
    res["machine_parallelism_before"] = parallelism()
    res["load_average_before"] = os.getloadavg()[0]
    if "memory" in parts:
        res["memory_short_runs"] = memory_short_runs(tmp)
    if "paper" not in parts and "overhead" not in parts:
        res["machine_parallelism_after"] = parallelism()
        res["load_average_after"] = os.getloadavg()[0]
        shutil.rmtree(tmp, ignore_errors=True)
        print(json.dumps(res, default=str))
        return
    runs = {}
    for w in (1, 2):
        r = campaign(PAPER, tmp / f"paper_{w}", w)
        df = load_results(tmp / f"paper_{w}")
        phase = task_phase(df)
        runs[w] = (r, df)
        res[f"paper_runs_{w}_workers"] = {
            "wall_s": round(r["wall_s"], 2), "campaign_s": round(r["campaign_s"], 2),
            "task_phase_s": round(phase, 2), "ok": r["summary"]["ok"],
            "task_wall_mean_s": round(float(df["wall_time_s"].mean()), 3),
            "task_cpu_mean_s": round(float(df["cpu_time_s"].mean()), 3),
            "workers_busy_fraction": round(float(df["wall_time_s"].sum()) / (phase * w), 3),
            "overhead_per_task_ms": round(1e3 * (phase * w - df["wall_time_s"].sum())
                                          / len(df), 1),
            "detected": int(df["detected"].sum())}
    (r1, d1), (r2, d2) = runs[1], runs[2]
    cols = [c for c in d1.columns if c not in NONDETERMINISTIC]
    same = d1[cols].equals(d2[cols])
    res["paper_runs"] = {
        "runs": len(d1), "speedup_wall": round(r1["wall_s"] / r2["wall_s"], 2),
        "speedup_campaign": round(r1["campaign_s"] / r2["campaign_s"], 2),
        "speedup_task_phase": round(res["paper_runs_1_workers"]["task_phase_s"]
                                    / res["paper_runs_2_workers"]["task_phase_s"], 2),
        "rows_identical": bool(same), "target_speedup": 1.8}

    with PeakRSS() as mem:
        r = campaign(TINY, tmp / "tiny", 2, custom=trivial)
    df = load_results(tmp / "tiny")
    n = len(df)
    t0 = time.perf_counter()
    table = load_results(tmp / "tiny", as_pandas=False)
    load_s = time.perf_counter() - t0
    disk = sum(p.stat().st_size for p in (tmp / "tiny" / "rows").glob("*.parquet"))
    res["overhead"] = {
        "tiny_tasks": n, "workers": 2, "campaign_s": round(r["campaign_s"], 2),
        "tasks_per_s": round(n / r["campaign_s"], 1),
        "per_task_ms": round(1e3 * (r["campaign_s"] * 2 - df["wall_time_s"].sum()) / n, 1),
        "task_function_mean_ms": round(1e3 * float(df["wall_time_s"].mean()), 2),
        "from_paper_runs_ms": [res["paper_runs_1_workers"]["overhead_per_task_ms"],
                               res["paper_runs_2_workers"]["overhead_per_task_ms"]],
        "target_ms": 50}
    res["memory"] = {
        "tasks": n, "client_rss_before_mb": round(mem.start / 2**20, 1),
        "client_rss_peak_mb": round(mem.peak / 2**20, 1),
        "client_rss_growth_mb": round((mem.peak - mem.start) / 2**20, 1),
        "note": "the client process also hosts the LocalCluster's scheduler and nannies",
        "rows_on_disk_mb": round(disk / 2**20, 2),
        "row_file_kb": round(disk / n / 1024, 1),
        "table_in_memory_mb": round(table.nbytes / 2**20, 3),
        "columns": table.num_columns, "load_results_s": round(load_s, 2)}
    res["machine_parallelism_after"] = parallelism()
    res["load_average_after"] = os.getloadavg()[0]
    res["paper_rows_example"] = {k: (None if isinstance(v, float) and np.isnan(v) else v)
                                 for k, v in d2.iloc[0].items()
                                 if k in ("detection_time_s", "false_alarms_per_hour",
                                          "d_max_before_fault", "d_max_after_fault",
                                          "threshold")}
    shutil.rmtree(tmp, ignore_errors=True)
    print(json.dumps(res, default=str))


if __name__ == "__main__":
    import argparse
    ap = argparse.ArgumentParser(description="campaign benchmark (one JSON object on stdout)")
    ap.add_argument("--parts", default="paper,overhead,memory",
                    help="comma-separated: paper (40 runs on 1 and 2 workers, needs overhead "
                    "too), overhead (1,000 trivial tasks), memory (1,000 short real tasks)")
    a = ap.parse_args()
    main(tuple(a.parts.split(",")))
