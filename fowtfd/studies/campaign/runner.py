"""The client: run a design's unfinished tasks on a dask.distributed cluster.

* **Cluster**: a ``LocalCluster`` of ``workers`` processes (default: one per core), one thread
  each, or an existing scheduler (``scheduler="tcp://HOST:8786"``; it must answer within
  ``connect_timeout`` seconds or :class:`~fowtfd.errors.InputError` is raised before anything
  is submitted).  Workers need fowtfd installed and the campaign directory on a shared file
  system (they write the rows; the client writes a row itself if it cannot see the worker's).
* **Resume**: the tasks whose row exists are skipped (``retry_failed``: those with status
  "failed" are run again).  Nothing depends on the order or place tasks run in: every seed is a
  factor of the task, so the rows are the same whatever the number of workers.
* **Bounded**: at most ``max_in_flight`` tasks (default ``4 x threads + 8``) are submitted at a
  time, so the client's and the scheduler's memory do not grow with the campaign.  A calibration
  (one per configuration, mooring model and wind) is submitted with the first task that needs it,
  at a high priority, and released after the last.
* **Losses**: a worker killed mid-task has its tasks rerun elsewhere by the scheduler (up to
  dask's ``distributed.scheduler.allowed-failures``); a task lost beyond that gets no row and is
  reported as "lost", to be run by the next ``fowtfd campaign run``.  A killed client loses only
  its tasks in flight.
"""

from __future__ import annotations

import time
import uuid
from collections import Counter, deque
from pathlib import Path

from ...runs.cluster import connect
from ...runs.progress import Progress
from .store import CampaignDir, write_row
from .task import calibrate, execute_task
from ...runs.plants import warm_plant

__all__ = ["run_campaign", "connect"]


def _running(client) -> int:
    """Tasks executing now: those the scheduler has on workers, at most one per thread."""
    try:
        on = sum(sum(1 for k in keys if str(k).startswith("fowtfd-task-"))
                 for keys in client.processing().values())
        return min(on, sum(client.nthreads().values()))
    except Exception:           # a progress figure is not worth failing for
        return -1


def run_campaign(design, out_dir: str | Path, *, workers: int | None = None,
                 scheduler: str | None = None, connect_timeout: float = 10.0,
                 retry_failed: bool = False, progress: bool = True,
                 max_in_flight: int | None = None, custom=None, client=None) -> dict:
    """Run every unfinished task of ``design`` (a :class:`~.design.Design`) into ``out_dir``
    (module docstring); returns the session's summary.

    ``client``: use this dask client instead of connecting (tests, notebooks).
    ``custom``: ``(task, settings) -> columns`` replacing the computation (no calibrations;
    the benchmark's trivial tasks)."""
    t0 = time.perf_counter()
    out = CampaignDir(out_dir)
    with out.open(design):
        finished = out.finished(retry_failed)
        todo = [t for t in design.tasks if t.task_id not in finished]
        summary = {"campaign": design.name, "out_dir": str(out.path),
                   "design_hash": design.design_hash, "tasks": len(design.tasks),
                   "skipped": len(design.tasks) - len(todo), "ran": 0, "ok": 0, "failed": 0,
                   "lost": 0, "lost_errors": [], "calibrations": 0, "workers": 0,
                   "scheduler": scheduler or "local"}
        if todo:
            own = client is None
            if own:
                client, cluster = connect(scheduler, workers, connect_timeout)
            try:
                summary["workers"] = len(client.nthreads())
                with client.as_current():       # distributed.wait uses the current client
                    _drive(client, design, todo, out, summary, progress, max_in_flight, custom)
            finally:
                if own:
                    client.close()
                    if cluster is not None:
                        cluster.close()
        summary["rows"] = len(out.finished())
        summary["complete"] = summary["rows"] == len(design.tasks) and not summary["lost"]
        summary["wall_s"] = time.perf_counter() - t0
    return summary


def _drive(client, design, todo, out: CampaignDir, summary: dict, progress: bool,
           max_in_flight: int | None, custom) -> None:
    from distributed import wait  # lazy: start-up time (distributed takes about a second to import)

    pending = deque(todo)
    refs = Counter(t.calibration_key for t in todo)
    cals, inflight = {}, {}
    prog = Progress(len(design.tasks), summary["skipped"], enabled=progress)
    out_dir = str(out.path)
    # keys are unique per session: a scheduler may still hold a result of an earlier session
    # (a retried failed task must not get its old row back)
    session = uuid.uuid4().hex[:8]

    def window() -> int:
        if max_in_flight:
            return max_in_flight
        return 4 * sum(client.nthreads().values()) + 8

    def submit() -> None:
        t = pending.popleft()
        dep = None
        if custom is None:
            dep = cals.get(t.calibration_key)
            if dep is None:
                spec = design.calibrations[t.calibration_key]
                dep = cals[t.calibration_key] = client.submit(
                    calibrate, spec, key=f"fowtfd-calibration-{spec.key}-{session}", priority=100,
                    pure=False)
                summary["calibrations"] += 1
        f = client.submit(execute_task, t, dep, out_dir, design.name, design.settings, custom,
                          key=f"fowtfd-task-{t.task_id}-{session}", pure=False)
        inflight[f] = t

    # every worker present loads the plants it will need while the calibrations run
    warm = []
    if custom is None:
        plants = {}
        for t in todo:
            spec = design.calibrations[t.calibration_key]
            plants.setdefault((spec.config_hash, spec.mooring), spec)
        for j, spec in enumerate(list(plants.values())[:4]):
            for i, addr in enumerate(client.nthreads()):
                warm.append(client.submit(
                    warm_plant, spec.config, spec.config_hash, spec.mooring, workers=[addr],
                    allow_other_workers=False, priority=200, pure=False,
                    key=f"fowtfd-warm-{j}-{i}-{session}"))
    w, last_w = window(), time.perf_counter()
    while pending and len(inflight) < w:
        submit()
    running = 0
    while inflight:
        try:
            done, _ = wait(list(inflight), timeout=0.5, return_when="FIRST_COMPLETED")
        except TimeoutError:
            done = ()
        for f in done:
            t = inflight.pop(f)
            if f.status == "finished":
                row = f.result()
                if not out.has_row(t.task_id):     # the worker's file system is not ours
                    write_row(out_dir, row)
                summary["ran"] += 1
                summary["ok" if row["status"] == "ok" else "failed"] += 1
            else:
                exc = f.exception()
                summary["lost"] += 1
                if len(summary["lost_errors"]) < 10:
                    summary["lost_errors"].append(f"{t.task_id}: {type(exc).__name__}: {exc}")
            f.release()
            refs[t.calibration_key] -= 1
            if refs[t.calibration_key] == 0:
                cals.pop(t.calibration_key, None)
        now = time.perf_counter()
        if now - last_w > 5.0:              # workers may join or leave (dask-jobqueue)
            w, last_w = window(), now
        while pending and len(inflight) < w:
            submit()
        if progress and (now - prog._last >= prog.interval):
            running = _running(client)
        prog.update(summary["ran"], running, summary["failed"], summary["lost"])
    prog.update(summary["ran"], 0, summary["failed"], summary["lost"], final=True)
    client.cancel(warm)
