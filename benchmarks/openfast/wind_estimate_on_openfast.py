"""fowtfd's rotor-effective wind estimate against ROSCO's on the held-out OpenFAST runs (issue 30
item 5): prints one JSON object, writes ``WORK/wind_estimate.json``, ``WORK/wind_estimate.md``
and ``WORK/wind_estimate.png``.

1. ``fowtfd detect --calibrate`` on the healthy runs of split "cal" (or ``--detector FILE``,
   made so), with the detector chosen in docs/detect.md: ``--outputs
   rotor_speed,surge,sway,heave,roll,pitch,yaw --noise-model per_wind --variance-ratio 2``,
   ``--sensor-noise``, ``--skip 200``;
2. ``fowtfd detect`` on the healthy runs of split "test" that have ROSCO's estimate committed
   (``tests/data/openfast/rosco_we/``, ``rosco_we_reference.py``), or ``--detect-h5 FILE``: the
   ``detect.h5`` of such a detection already made (``detect_on_openfast.py --work W`` writes
   ``W/detect_cusum/detect.h5`` with the detector ``W/detector_cusum.json``); each run's ``wind_hat``
   (``detect.h5``) is written compactly to ``tests/data/openfast/fowtfd_we/<case>.h5`` (float32,
   0.1 s; with ``--commit``, else into ``WORK/fowtfd_we``);
3. :func:`fowtfd.studies.wind_estimate.compare_on_openfast`: bias, error std and lag of both
   estimates against the true REWS of the runs' TurbSim boxes (``tests/data/openfast/rews/``),
   from 260 s on (the 200 s skip and the observer's 60 s warm-up), per run and per wind.

    PYTHONPATH=. python benchmarks/openfast/wind_estimate_on_openfast.py --config CFG
        [--detector DET.json [--detect-h5 DETECT.h5]] [--work results/wind_estimate] [--commit]

``CFG``: ``fowtfd import openfast tests/data/iea15mw_v4/IEA-15-240-RWT-UMaineSemi/
IEA-15-240-RWT-UMaineSemi.fst --out DIR --identify``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from detect_on_openfast import _fowtfd, cases  # a sibling script

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "openfast"
DETECTOR = ("--outputs", "rotor_speed,surge,sway,heave,roll,pitch,yaw", "--noise-model",
            "per_wind", "--variance-ratio", "2")          # docs/detect.md: the R = 2 choice
SKIP_S = 200.0


def write_fowtfd_estimates(detect_h5: Path, out_dir: Path, detector: Path,
                           keep: set) -> list[str]:
    """The ``time`` and ``wind_hat`` of each log of ``detect.h5`` named in ``keep`` as
    ``out_dir/<case>.h5``."""
    from fowtfd.io import atomic_path, dataset, provenance  # lazy: a script
    det = json.loads(detector.read_text())
    commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, check=False,
                            text=True).stdout.strip()
    out_dir.mkdir(parents=True, exist_ok=True)
    names = []
    with h5py.File(detect_h5, "r") as f:
        for g in f.values():
            log = Path(g.attrs["log"])
            if log.stem not in keep:
                continue
            log = DATA / log.name                 # the committed log (the same file)
            with h5py.File(log, "r") as lf:
                case = lf.attrs["case"]
            t = np.round(g["time"][:] / 0.1) * 0.1
            with atomic_path(out_dir / f"{log.stem}.h5") as tmp, h5py.File(tmp, "w") as h:
                dataset(h, "time", t.astype(np.float32), units="s",
                        description="the log's clock resampled to the observer's 0.1 s")
                dataset(h, "wind_hat", g["wind_hat"][:].astype(np.float32), units="m/s",
                        description="fowtfd's scheduled observer's rotor-effective wind "
                                    "(fowtfd detect, detect.h5 wind_hat)")
                h.attrs.update({
                    "case": case, "log": str(log.relative_to(ROOT)) if log.is_relative_to(ROOT)
                    else str(log), "detector_settings": json.dumps(det["settings"]),
                    "config_hash": det.get("config_hash", ""), "detect_h5": str(detect_h5),
                    "detector_file": str(detector),
                    "calibration_logs": json.dumps([Path(c["path"]).stem for c in
                                                    det["calibration"].get("logs", [])]),
                    "script": "benchmarks/openfast/wind_estimate_on_openfast.py",
                    "fowtfd_commit": commit, "provenance": json.dumps(provenance())})
            names.append(log.stem)
    return names


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", required=True, help="the imported deck's fowtfd.toml")
    ap.add_argument("--detector", type=Path, default=None,
                    help="a detector calibrated as step 1 says (default: calibrate one)")
    ap.add_argument("--detect-h5", type=Path, default=None,
                    help="the detect.h5 of a detection with --detector already made")
    ap.add_argument("--work", type=Path, default=Path("results/wind_estimate"))
    ap.add_argument("--commit", action="store_true",
                    help=f"write fowtfd's estimates to {(DATA / 'fowtfd_we').relative_to(ROOT)}")
    a = ap.parse_args(argv)
    from fowtfd.plots.wind_estimate import wind_estimate_figure  # lazy: a script
    from fowtfd.studies.wind_estimate import (  # lazy
        compare_on_openfast,
        summary_markdown,
    )
    work = a.work.resolve()
    work.mkdir(parents=True, exist_ok=True)
    det = a.detector
    if det is None:
        det = work / "detector.json"
        _fowtfd("detect", "--calibrate", *cases("healthy", "cal"), "--detector", det,
                "--config", a.config, "--skip", SKIP_S, "--sensor-noise", *DETECTOR, "-q")
    have = {p.stem for p in (DATA / "rosco_we").glob("*.h5")}
    test = [p for p in cases("healthy", "test") if p.stem in have]
    if not test:
        raise SystemExit("no held-out run with ROSCO's estimate (run rosco_we_reference.py)")
    detect_h5 = a.detect_h5
    if detect_h5 is None:
        _fowtfd("detect", *test, "--detector", det, "--skip", SKIP_S, "--sensor-noise",
                "--out", work / "detect", "--no-plot", "-q")
        detect_h5 = work / "detect" / "detect.h5"
    out_dir = DATA / "fowtfd_we" if a.commit else work / "fowtfd_we"
    write_fowtfd_estimates(detect_h5, out_dir, det, keep={p.stem for p in test})
    data = DATA
    if not a.commit:                     # compare on a copy holding the fresh estimates
        data = work / "data"
        data.mkdir(exist_ok=True)
        for p in test:
            (data / p.name).unlink(missing_ok=True)
            (data / p.name).symlink_to(p)
        for sub in ("rews", "rosco_we"):
            (data / sub).unlink(missing_ok=True)
            (data / sub).symlink_to(DATA / sub)
        shutil.rmtree(data / "fowtfd_we", ignore_errors=True)
        shutil.copytree(out_dir, data / "fowtfd_we")
    s = compare_on_openfast(data, cases=[p.stem for p in test], keep_series=True)
    wind_estimate_figure(work / "wind_estimate.png", s)
    for r in s["runs"]:
        r.pop("series")
    s["detector"] = str(det)
    (work / "wind_estimate.json").write_text(json.dumps(s, indent=1))
    (work / "wind_estimate.md").write_text(summary_markdown(s))
    print(json.dumps(s, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
