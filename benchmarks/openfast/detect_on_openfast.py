"""The whole chain on OpenFAST data: ``fowtfd detect`` calibrated on the healthy calibration runs
of the VolturnUS-S (tests/data/openfast, made by reference_runs.py) and run on the held-out
healthy runs and the fairlead failures; prints one JSON object (issue 26's targets).

Only what a user runs is measured: the two ``fowtfd detect`` command lines (calibration, then
detection), their JSON and their wall time.  Then, from each case's own settings (the HDF5 file's
``case`` attribute): false alarms and hours of the held-out healthy runs, and for each failure
the delay from the MoorDyn failure time to the first alarm (an alarm already raised in the 10 s
before the failure counts as not detected, as in the turbulence study).

    python benchmarks/openfast/detect_on_openfast.py [--config CFG] [--work DIR] [--kind cusum]
        [--outputs rotor_speed,surge,pitch,sway,yaw]

Without ``--config`` the configuration is imported from the deck the runs were made with
(``fowtfd import openfast``, about a minute with the identification).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

import h5py

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "openfast"
DECK = (ROOT / "tests" / "data" / "iea15mw_v4" / "IEA-15-240-RWT-UMaineSemi"
        / "IEA-15-240-RWT-UMaineSemi.fst")


def _fowtfd(*args) -> tuple[dict, float]:
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "fowtfd.cli", *map(str, args), "--json"],
                       check=False, capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - t0
    try:
        out = json.loads(p.stdout)
    except json.JSONDecodeError:
        raise SystemExit(f"fowtfd {' '.join(map(str, args))} failed:\n{p.stderr[-3000:]}")
    if p.returncode != 0:
        raise SystemExit(f"fowtfd {' '.join(map(str, args))}: {out}")
    return out, wall


def _case(path: Path) -> dict:
    with h5py.File(path, "r") as f:
        return json.loads(f.attrs["case"])


def cases(kind: str, split: str | None = None, data=(DATA,)) -> list[Path]:
    """The runs of ``kind`` in ``data`` of at least 300 s, of the comma-separated ``split``s
    (None: any)."""
    splits = None if split is None else {x.strip() for x in split.split(",")}
    out = []
    for p in sorted((q for d in data for q in Path(d).glob("*.h5")), key=lambda q: q.name):
        c = _case(p)
        if c["kind"] == kind and (splits is None or c.get("split") in splits) \
                and c["duration"] >= 300:
            out.append(p)
    return out


def evaluate(summary: dict) -> dict:
    """False alarms of the healthy logs and detection delays of the failures."""
    healthy, failures = [], []
    for row in summary["logs"]:
        c = _case(Path(row["path"]))
        alarms = [a["time_s"] for a in row["alarms"]]
        if c["kind"] == "healthy":
            healthy.append({"case": c["name"], "wind": c["wind"], "seconds": row["seconds"],
                            "false_alarms": len(alarms), "nis_mean": row["nis_mean"],
                            "max_statistic": row["max_statistic"]})
        elif c["kind"] == "failure":
            tf = c["fail_time"]
            before = [a for a in row["alarms"] if a["time_s"] < tf and a["until_s"] >= tf - 10]
            after = [t for t in alarms if t >= tf]
            delay = None if before or not after else after[0] - tf
            iso = (row["alarms"][0].get("isolation") or {}) if after and not before else {}
            failures.append({"case": c["name"], "wind": c["wind"], "line": c["fail_line"],
                             "detection_s": delay, "alarm_before_failure": bool(before),
                             "nis_mean": row["nis_mean"], "isolation": iso.get("status"),
                             "isolated_line": iso.get("line"), "answer": iso.get("answer"),
                             "correct": iso.get("status") == "isolated"
                             and iso.get("line") == c["fail_line"],
                             "confident_wrong": iso.get("status") == "isolated"
                             and iso.get("line") != c["fail_line"]})
    delays = [f["detection_s"] for f in failures if f["detection_s"] is not None]
    h = sum(r["seconds"] for r in healthy) / 3600
    return {"healthy_hours": h, "false_alarms": sum(r["false_alarms"] for r in healthy),
            "healthy": healthy, "failures": failures,
            "detected": len(delays), "failures_total": len(failures),
            "median_detection_s": statistics.median(delays) if delays else None,
            "isolated_right": sum(f["correct"] for f in failures),
            "confident_wrong": sum(f["confident_wrong"] for f in failures),
            "worst_detection_s": max(delays) if delays else None}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", help="fowtfd configuration of the VolturnUS-S (default: import "
                    "the deck into WORK/iea15)")
    ap.add_argument("--work", default="results/openfast_detect", help="working folder")
    ap.add_argument("--kind", default="cusum", choices=("cusum", "paper"))
    ap.add_argument("--skip", type=float, default=200.0,
                    help="start-up transient of the OpenFAST runs left out [s]")
    ap.add_argument("--data", action="append", default=None, metavar="DIR",
                    help=f"folder of reference runs, repeatable (default {DATA.relative_to(ROOT)})")
    ap.add_argument("--fit-platform", default=None, choices=("factor", "per_dof"),
                    help="fowtfd detect --fit-platform (default its default)")
    ap.add_argument("--variance-ratio", type=float, default=None,
                    help="fowtfd detect --variance-ratio (default its default)")
    ap.add_argument("--noise-model", default=None, choices=("one", "per_wind"),
                    help="fowtfd detect --noise-model (default its default)")
    ap.add_argument("--outputs", default=None,
                    help="the observer's measured outputs, comma-separated (fowtfd detect "
                         "--outputs; default its default, the paper's rotor speed, surge, pitch)")
    ap.add_argument("--test-split", default="test",
                    help="the healthy runs' split(s) read as held-out, comma-separated (default "
                         "%(default)s; 'fresh': the hours run after R = 2 was chosen)")
    ap.add_argument("--cal-split", default="cal",
                    help="the healthy runs' split(s) calibrated on, comma-separated (default "
                         "%(default)s)")
    ap.add_argument("--failures", default=None,
                    help="only these failure cases, comma-separated (default: every failure run)")
    ap.add_argument("--rotor-speed-lowpass", type=float, default=None, metavar="HZ",
                    help="fowtfd detect --rotor-speed-lowpass: the observer's low-pass on the "
                         "rotor speed (0.16 Hz: ROSCO's on the deck's generator speed)")
    ap.add_argument("--statistic", default=None, choices=("all", "platform"),
                    help="fowtfd detect --statistic: the CUSUM over every output or all but the "
                         "rotor speed")
    ap.add_argument("--detector", default=None,
                    help="a detector file made by an earlier run of this script: skip the "
                         "calibration (its settings, outputs and calibration cases are the file's)")
    a = ap.parse_args(argv)
    work = Path(a.work).resolve()
    work.mkdir(parents=True, exist_ok=True)
    cfg = a.config
    timing = {}
    if cfg is None:
        _, timing["import_s"] = _fowtfd("import", "openfast", DECK, "--out", work / "iea15",
                                        "--force", "--identify", "-q")
        cfg = work / "iea15" / "fowtfd.toml"
    data = [Path(d) for d in (a.data or [DATA])]
    cal, test = (cases("healthy", sp, data) for sp in (a.cal_split, a.test_split))
    fail = cases("failure", None, data)
    if a.failures:
        keep = {n.strip() for n in a.failures.split(",")}
        fail = [p for p in fail if p.stem in keep]
        if missing := keep - {p.stem for p in fail}:
            raise SystemExit(f"--failures: no failure run {sorted(missing)} in the data")
    if not cal:
        raise SystemExit(f"no healthy calibration case in {', '.join(map(str, data))}")
    det = work / f"detector_{a.kind}.json"
    noise = ["--sensor-noise"]      # OpenFAST's outputs are exact: read them as instruments
    outputs = [] if a.outputs is None else ["--outputs", a.outputs]
    if a.fit_platform:
        outputs += ["--fit-platform", a.fit_platform]
    if a.noise_model:
        outputs += ["--noise-model", a.noise_model]
    if a.variance_ratio:
        outputs += ["--variance-ratio", a.variance_ratio]
    if a.rotor_speed_lowpass:
        outputs += ["--rotor-speed-lowpass", a.rotor_speed_lowpass]
    if a.statistic:
        outputs += ["--statistic", a.statistic]
    if a.detector:
        det = Path(a.detector).resolve()
        dj = json.loads(det.read_text())
        c = dj["calibration"]
        calib = {"threshold": dj["threshold"], "cusum": dj.get("cusum", {}),
                 **{k: c.get(k) for k in ("healthy_seconds", "nis_before", "nis_after")}}
        cal = [Path(x["path"]) for x in c.get("logs", [])] or cal
    else:
        calib, timing["calibrate_s"] = _fowtfd("detect", "--calibrate", *cal, "--detector", det,
                                               "--config", cfg, "--skip", a.skip,
                                               "--kind", a.kind, *noise, *outputs, "-q")
    logs = test + fail
    res, timing["detect_s"] = _fowtfd("detect", *logs, "--detector", det, "--skip", a.skip,
                                      *noise, "--out", work / f"detect_{a.kind}", "-q")
    ev = evaluate(res)
    log_h = sum(r["seconds"] for r in res["logs"]) / 3600
    written = json.loads(det.read_text())
    outs, used = written["calibration"]["outputs"], written["settings"]
    out = {"kind": a.kind, "config": str(cfg), "outputs": outs,
           "fit_platform": used.get("fit_platform"), "noise_model": used.get("noise_model"),
           "variance_ratio": used.get("variance_ratio"),
           "rotor_speed_lowpass_hz": used.get("rotor_speed_lowpass_hz", 0.0),
           "statistic": used.get("statistic", "all"),
           "calibration": {"cases": [p.stem for p in cal], "threshold": calib["threshold"],
                           "healthy_hours": calib["healthy_seconds"] / 3600,
                           "nis_before": calib["nis_before"], "nis_after": calib["nis_after"],
                           "extrapolation_factor": calib.get("cusum", {}).get(
                               "extrapolation_factor")},
           "test_cases": [p.stem for p in logs], **ev,
           "timing_s": timing, "detect_seconds_per_log_hour": timing["detect_s"] / log_h}
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
