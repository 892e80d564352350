"""``fowtfd campaign run|report``: the command line of :mod:`fowtfd.studies.campaign`."""

from __future__ import annotations

from pathlib import Path

from .common import add_common, check_output

_RUN_HELP = """\
Run a campaign: every task of the TOML design file (docs/campaign.md) that has no row in DIR yet,
on a dask LocalCluster of --workers processes (one per core by default) or on the cluster of
--scheduler. One row per task in DIR/rows/<task_id>.parquet, written atomically: a killed client
or worker loses only its tasks in flight, and running the same command again resumes. A different
design in the same DIR is an error. Progress on stderr."""

_REPORT_HELP = ("Concatenate a campaign's rows into DIR/results.parquet and write DIR/report/: "
                "summary.md and summary.json (false alarms per hour, detection rates and delays "
                "per detector, fault, observer wind, turbulence, wind and sea state) and figures "
                "(false alarms against delay, delay distributions per fault, a map over wind and "
                "sea state).")


def add_parser(sub) -> None:
    """Add ``campaign run`` and ``campaign report`` to ``sub``."""
    p = sub.add_parser("campaign", help="campaigns of many runs on dask (run, report)",
                       description="Campaigns: thousands of plant runs with their observer and "
                       "fault detector, from a TOML design file, on a dask.distributed cluster "
                       "(pip install 'fowtfd[campaign]'). See docs/campaign.md.")
    csub = p.add_subparsers(dest="campaign_command", required=True,
                            metavar="CAMPAIGN_COMMAND")
    q = csub.add_parser("run", help="run (or resume) a campaign", description=_RUN_HELP)
    q.add_argument("design", metavar="DESIGN.toml", help="the campaign's design file")
    q.add_argument("--out", required=True, metavar="DIR", help="the campaign directory "
                   "(created; an existing one of the same design is resumed)")
    g = q.add_mutually_exclusive_group()
    g.add_argument("--workers", type=int, default=None, metavar="N", help="local worker "
                   "processes, one thread each (default: one per core)")
    g.add_argument("--scheduler", default=None, metavar="tcp://HOST:8786",
                   help="use the running dask scheduler at this address (its workers: dask "
                   "worker or dask-jobqueue) instead of a local cluster")
    q.add_argument("--connect-timeout", type=float, default=10.0, metavar="S",
                   help="seconds to wait for --scheduler to answer (10)")
    q.add_argument("--retry-failed", action="store_true", help="run the tasks whose row says "
                   "'failed' again (by default a finished task is never rerun)")
    q.add_argument("--max-in-flight", type=int, default=None, metavar="N",
                   help="tasks submitted at a time (default 4 x worker threads + 8)")
    q.add_argument("--no-progress", action="store_true", help="no progress line on stderr "
                   "(also -q)")
    q.add_argument("--dry-run", action="store_true", help="check and expand the design, count "
                   "its tasks and calibrations, run nothing")
    add_common(q)
    q.epilog = ("--config FILE: the configuration that the design's config = \"default\" "
                "stands for (default: the built-in one)")
    q.set_defaults(func=run)

    q = csub.add_parser("report", help="summary tables and figures of a campaign",
                        description=_REPORT_HELP)
    q.add_argument("dir", metavar="DIR", help="the campaign directory")
    q.add_argument("--report-out", default=None, metavar="DIR2", help="write the report here "
                   "instead of DIR/report")
    add_common(q)
    q.epilog = "--config is accepted for uniformity and not used"
    q.set_defaults(func=run)


def _run(args) -> dict:
    from ..studies.campaign import load_design, run_campaign   # lazy: start-up time
    from ..studies.campaign.store import CampaignDir  # lazy: start-up time

    design = load_design(args.design, default_config=args.config)
    if args.dry_run:
        rows = CampaignDir(args.out).rows
        done = len(list(rows.glob("*.parquet"))) if rows.is_dir() else 0
        out = {"campaign": design.name, "design_hash": design.design_hash,
               "tasks": len(design.tasks), "duplicates_merged": design.duplicates,
               "calibrations": len(design.calibrations), "rows_in_out": done,
               "config_hashes": design.config_hashes}
        out["_text"] = (f"{design.name}: {len(design.tasks)} tasks ({design.duplicates} "
                        f"duplicates merged), {len(design.calibrations)} calibrations, "
                        f"{done} rows already in {args.out}")
        return out
    check_output(args.out, directory=True)
    s = run_campaign(design, args.out, workers=args.workers, scheduler=args.scheduler,
                     connect_timeout=args.connect_timeout, retry_failed=args.retry_failed,
                     progress=not (args.no_progress or args.quiet),
                     max_in_flight=args.max_in_flight)
    s["_text"] = (f"campaign {s['campaign']}: {s['rows']}/{s['tasks']} rows in {s['out_dir']} "
                  f"({s['skipped']} from before, {s['ok']} ok and {s['failed']} failed now"
                  + (f", {s['lost']} lost: run again to retry them" if s["lost"] else "")
                  + f") in {s['wall_s']:.1f} s on {s['workers']} workers")
    return s


def _f(v) -> str:
    return "-" if v is None else f"{v:.3g}"


def _report(args) -> dict:
    from ..studies.campaign import write_report                 # lazy: start-up time

    check_output(args.report_out or Path(args.dir) / "report", "--report-out", directory=True)
    s = write_report(args.dir, out=args.report_out)
    d = s["detectors"]
    s["_text"] = (f"{s['rows']} rows; " + "; ".join(
        f"{r['detector']}: {_f(r['false_alarms_per_hour'])} false alarms/h, detection rate "
        f"{_f(r['detection_rate'])}, median delay {_f(r['delay_median_s'])} s" for r in d)
        + "\n" + "\n".join(s["files"]))
    return s


_RUN = {"run": _run, "report": _report}


def run(args) -> dict:
    return _RUN[args.campaign_command](args)
