"""ROSCO's own rotor-effective wind estimate (its extended Kalman filter, ``WE_Mode = 2``) on the
OpenFAST reference runs, stored compactly for ``tests/test_wind_estimate.py`` and
``benchmarks/openfast/wind_estimate_on_openfast.py`` (issue 30 item 5).

For each case it reads two estimates:

* **in the loop**: column ``WE_Vw`` of ROSCO's ``.RO.dbg`` that OpenFAST's run wrote
  (``/work/of_runs/cases/<case>/IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi.RO.dbg``, ROSCO
  2.10.6, one row per controller call, 0.025 s);
* **off-line**: ROSCO's compiled library (``libdiscon.so`` of the ``rosco`` 2.10.6 wheel) driven
  by the committed log's rotor speed, blade pitch, generator torque and power and hub wind
  (:func:`fowtfd.control.rosco_offline.drive_rosco`, at the loop's 0.025 s step) on the deck's
  ``DISCON.IN`` with the deck's Cp table (``Cp_Ct_Cq.IEA15MW.txt``, copied beside the output);

and writes ``tests/data/openfast/rosco_we/<case>.h5``::

    /time             (N,) float32 s     0, 0.1, ... (every 4th controller call: point samples)
    /we_vw_inloop     (N,) float32 m/s   ROSCO's WE_Vw in the OpenFAST run
    /we_vw_offline    (N,) float32 m/s   the same estimator driven off-line (NaN past --offline-s)
    attrs   case (JSON), dbg_file, dbg_sha256, rosco_version, rosco_lib, rosco_lib_sha256,
            discon_sha256, perf_file_sha256, drive_dt_s, offline_s, agreement (JSON: mean, std
            and largest |off-line - in-loop| after 200 s), script, fowtfd_commit, provenance

Run (not at test time; about 1-3 min per 900 s run, the open-loop table's look-up is linear)::

    PYTHONPATH=. python benchmarks/openfast/rosco_we_reference.py [--cases h12_s2 ...]
        [--lib /work/of_runs/rosco_lib/rosco/lib/libdiscon.so] [--offline-s 0]

without ``--cases``: every healthy case of split "test" whose run folder holds a ``.RO.dbg``.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "openfast"
OUT = DATA / "rosco_we"
RUNS = Path("/work/of_runs/cases")
DECK = ROOT / "tests" / "data" / "iea15mw_v4" / "IEA-15-240-RWT-UMaineSemi"
DISCON = DECK / "IEA-15-240-RWT-UMaineSemi_DISCON.IN"
#: the deck's PerfFileName (../IEA-15-240-RWT/Cp_Ct_Cq.IEA15MW.txt), from ROSCO's repository at
#: the deck's commit (the copy the reference runs used, reference_runs.py DEFAULT_DECK)
PERF_SRC = Path("/work/of_runs/src/Examples/Test_Cases/IEA-15-240-RWT/IEA-15-240-RWT/"
                "Cp_Ct_Cq.IEA15MW.txt")
LIB = Path("/work/of_runs/rosco_lib/rosco/lib/libdiscon.so")
SKIP_S = 200.0           # the runs' start-up transient (detect_on_openfast.py --skip)


def sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def log_signals(path: Path) -> tuple[np.ndarray, dict]:
    """The committed log's time and the signals ROSCO reads, in SI."""
    with h5py.File(path, "r") as f:
        c, t = f["channels"], f["time"][:].astype(float)
        rpm = np.pi / 30
        sig = {"blade_pitch": np.radians(c["BldPitch1"][:].astype(float)),
               "rotor_speed": c["RotSpeed"][:].astype(float) * rpm,
               "generator_speed": c["GenSpeed"][:].astype(float) * rpm,
               "generator_torque": c["GenTq"][:].astype(float) * 1e3,      # kN-m
               "power": c["GenPwr"][:].astype(float) * 1e3,                # kW
               "wind": c["Wind1VelX"][:].astype(float)}
    return t, sig


def make_case(name: str, lib: Path, offline_s: float, perf: Path) -> dict:
    from fowtfd.control.rosco_offline import (  # lazy: a script
        drive_rosco,
        read_rosco_dbg,
    )
    from fowtfd.io import atomic_path, dataset, provenance  # lazy: as above
    dbg = RUNS / name / "IEA-15-240-RWT-UMaineSemi" / "IEA-15-240-RWT-UMaineSemi.RO.dbg"
    log = DATA / f"{name}.h5"
    inloop = read_rosco_dbg(dbg, ("Time", "WE_Vw"))
    tt = inloop["Time"]
    step = float(np.median(np.diff(tt)))
    keep = np.flatnonzero(np.abs(tt / 0.1 - np.round(tt / 0.1)) < 1e-3)    # t = 0, 0.1, ...
    t10 = np.round(tt[keep] / 0.1) * 0.1
    t, sig = log_signals(log)
    dur = t[-1] if offline_s <= 0 else min(offline_s, t[-1])
    k = t <= dur + 1e-9
    t0 = time.perf_counter()
    off = drive_rosco(lib, DISCON, time=t[k], signals={a: b[k] for a, b in sig.items()},
                      dt=step, perf_file=perf)
    wall = time.perf_counter() - t0
    off10 = np.interp(t10, off["Time"], off["WE_Vw"], right=np.nan)
    off10[t10 > off["Time"][-1] + 1e-6] = np.nan
    start = SKIP_S if dur >= SKIP_S + 60 else 60.0       # a short drive: after its first minute
    m = (t10 >= start) & np.isfinite(off10)
    d = off10[m] - inloop["WE_Vw"][keep][m]
    agreement = {"from_s": start, "to_s": float(t10[m][-1]) if m.any() else None,
                 "mean_m_s": float(d.mean()), "std_m_s": float(d.std()),
                 "max_abs_m_s": float(np.abs(d).max()),
                 "inloop_std_m_s": float(inloop["WE_Vw"][keep][m].std())}
    with open(dbg) as fh:
        version = fh.readline().strip()
    with h5py.File(log, "r") as f:
        case = f.attrs["case"]
    commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, check=False,
                            text=True).stdout.strip()
    out = OUT / f"{name}.h5"
    with atomic_path(out) as tmp, h5py.File(tmp, "w") as h:
        dataset(h, "time", t10.astype(np.float32), units="s",
                description="every 4th controller call of the run (0.1 s), point samples")
        dataset(h, "we_vw_inloop", inloop["WE_Vw"][keep].astype(np.float32), units="m/s",
                description="ROSCO's EKF wind estimate WE_Vw in the OpenFAST run (.RO.dbg)")
        dataset(h, "we_vw_offline", off10.astype(np.float32), units="m/s",
                description="the same estimator driven off-line by the committed log "
                            "(fowtfd.control.rosco_offline.drive_rosco)")
        h.attrs.update({
            "case": case, "dbg_file": str(dbg), "dbg_sha256": sha256(dbg),
            "rosco_version": version, "rosco_lib": str(lib), "rosco_lib_sha256": sha256(lib),
            "discon_sha256": sha256(DISCON), "perf_file_sha256": sha256(perf),
            "drive_dt_s": step, "offline_s": float(dur), "agreement": json.dumps(agreement),
            "script": "benchmarks/openfast/rosco_we_reference.py", "fowtfd_commit": commit,
            "provenance": json.dumps(provenance())})
    return {"case": name, "out": str(out.relative_to(ROOT)), "bytes": out.stat().st_size,
            "offline_wall_s": round(wall, 1), "agreement": agreement}


def default_cases() -> list[str]:
    out = []
    for p in sorted(DATA.glob("h*.h5")):
        with h5py.File(p, "r") as f:
            c = json.loads(f.attrs["case"])
        dbg = RUNS / p.stem / "IEA-15-240-RWT-UMaineSemi" / "IEA-15-240-RWT-UMaineSemi.RO.dbg"
        if c.get("kind") == "healthy" and c.get("split") == "test" and dbg.exists():
            out.append(p.stem)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", nargs="+", default=None)
    ap.add_argument("--lib", type=Path, default=LIB, help="ROSCO 2.10.6's libdiscon.so")
    ap.add_argument("--offline-s", type=float, default=0.0,
                    help="drive the library over the first S seconds only (0: the whole run)")
    a = ap.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    perf = OUT / PERF_SRC.name
    if not perf.exists():
        shutil.copyfile(PERF_SRC, perf)
    if sha256(perf) != sha256(PERF_SRC):
        raise SystemExit(f"{perf} differs from {PERF_SRC}")
    for name in a.cases or default_cases():
        print(json.dumps(make_case(name, a.lib, a.offline_s, perf)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
