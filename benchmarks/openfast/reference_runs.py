"""OpenFAST reference runs of the IEA 15 MW RWT on the UMaine VolturnUS-S: prepare, run, convert.

A reference plant for fowtfd's validation and fault-detection studies, not a dependency: this
script needs OpenFAST 4.x, TurbSim and ROSCO's ``libdiscon.so``; what it leaves in the project is
one compact HDF5 per case (``tests/data/openfast/<case>.h5``) and ``manifest.json`` beside them.

Per case (``--list`` prints the table) it

1. copies the deck (ROSCO's ``Examples/Test_Cases/IEA-15-240-RWT``, folders
   ``IEA-15-240-RWT-UMaineSemi`` and ``IEA-15-240-RWT``; ``--deck`` names the first) into
   ``--work/NAME`` and edits keys there (the source is never written): TMax, DT_Out 0.05 s,
   OutFileFmt, InflowWind (WindType 3 TurbSim or 1 steady), SeaState (WaveMod 2 JONSWAP, Hs/Tp of
   :data:`SEA_STATES`, WavePkShp 3.3, WaveSeed(1), WaveTMax >= TMax, wave elevation at (0, 0)),
   the OutLists (:data:`CHANNELS`), the initial blade pitch (:func:`initial_pitch`), ServoDyn's
   DLL_FileName, and for a failure case a MoorDyn v2 ``FAILURE`` section;
2. writes a TurbSim input (``turbsim_field.py``: IEC 61400-1 ed. 3 class B NTM, one field per
   (wind, seed), shared by the cases that use it) and runs TurbSim, then OpenFAST (logs in the run dir, wall times kept);
3. converts the ``.outb`` (read with weio) into ``<case>.h5``: dataset ``time`` and group
   ``channels/`` (one float32 dataset per OpenFAST channel with its ``units`` and ``description``),
   gzip + shuffle, root attributes with the settings and provenance; updates ``manifest.json``.

Examples::

    python benchmarks/openfast/reference_runs.py --list
    python benchmarks/openfast/reference_runs.py --cases smoke h16_s1 --commit
    python benchmarks/openfast/reference_runs.py --queue --jobs 1 --commit   # all, in order

Sources of the numbers are given where they are defined; see docs/openfast_reference.md.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import dataclasses
import datetime
import fcntl
import json
import math
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from fowtfd.control.rosco_table import read_rotor_performance

REPO = Path(__file__).resolve().parents[2]
OUT_DIR = REPO / "tests" / "data" / "openfast"
DEFAULT_DECK = Path("/work/of_runs/src/Examples/Test_Cases/IEA-15-240-RWT/IEA-15-240-RWT-UMaineSemi")
DEFAULT_WORK = Path("/work/of_runs/cases")
DEFAULT_WIND = Path("/work/of_runs/wind")
DEFAULT_DISCON = Path("/work/of_runs/rosco_lib/rosco/lib/libdiscon.so")
FST = "IEA-15-240-RWT-UMaineSemi.fst"
OPENFAST_VERSION = "OpenFAST v4.1.2"
OPENFAST_COMMIT = "02847314dfdc4069d70b8b493e37b12b810a11e2"  # tag v4.1.2 (shared tools README)
ROSCO_COMMIT = "fc11f43984876559c8b355e5070dd8147c4225da"  # NREL/ROSCO snapshot the deck is from

DT_OUT = 0.05  # s: 20 Hz output (task brief)
WAVE_PKSHP = 3.3  # JONSWAP peak shape (DTU offshore DLB normal sea state)
RATED_RPM = 0.79168 * 60 / (2 * math.pi)  # DISCON.IN PC_RefSpd 0.79168 rad/s (gearbox 1) = 7.56 rpm
FAIL_FLOOR = 0.0  # N: MoorDyn FailTen 0 = time-triggered failure only (MoorDyn.f90 v4.1.2)

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the case table beside this script
from reference_cases import (  # noqa: F401  (re-exported: linearize_runs and the tests use them)
    ALL_CHANNELS,
    CASES,
    CHANNELS,
    LOAD_CHANNELS,
    SEA_STATES,
    SMOKE_CHANNELS,
    STEADY_WINDS,
    TUNED_DISCON,
    TWR_OUT_NODES,
    VARIANTS,
    Case,
    _cases,
    expected_channels,
    sea_state,
)
from turbsim_field import (  # noqa: F401  (re-exported)
    GRID_H,
    GRID_NY,
    GRID_NZ,
    GRID_W,
    HUB_HEIGHT,
    PL_EXP,
    TOOLS,
    TS_DT,
    TS_TEMPLATE,
    ensure_field,
    field_duration,
    run_tool,
    turbsim_input,
)

MODULE_FILES = {"ED": "_ElastoDyn.dat", "AD": "_AeroDyn15.dat", "SrvD": "_ServoDyn.dat",
                "SeaSt": "_SeaState.dat", "MD": "_MoorDyn.dat"}




# ----------------------------------------------------------------------------- deck editing
_KEY = r'^(\s*)("[^"]*"|\S+)(\s+)({key})(\s|$)'


def set_key(path: Path, key: str, value) -> None:
    """Replace the value of ``key`` (an OpenFAST ``VALUE  KEY  - comment`` line) in ``path``."""
    text = path.read_text()
    pat = re.compile(_KEY.format(key=re.escape(key)), re.MULTILINE)
    if isinstance(value, bool):
        value = "True" if value else "False"
    elif isinstance(value, str) and not value.startswith('"') and ("/" in value or "." in value):
        value = f'"{value}"'
    new, n = pat.subn(lambda m: f"{m[1]}{value}{m[3]}{m[4]}{m[5]}", text, count=1)
    if n != 1:
        raise SystemExit(f"{path.name}: key {key!r} not found (is this an OpenFAST 4.x deck?)")
    path.write_text(new)


def replace_outlist(path: Path, names, start: str) -> None:
    """Replace the channel lines after the first line containing ``start`` up to the ``END`` line."""
    lines = path.read_text().splitlines()
    i = next(k for k, ln in enumerate(lines) if start in ln)
    j = next(k for k in range(i + 1, len(lines)) if lines[k].strip().upper().startswith("END"))
    lines[i + 1:j] = [f'"{n}"' for n in names]
    path.write_text("\n".join(lines) + "\n")


def fairlead_point(md: Path, line: int) -> int:
    """The MoorDyn point ID at the vessel end of ``line`` (from the deck's POINTS / LINES tables)."""
    rows, section = {"POINTS": {}, "LINES": {}}, None
    for ln in md.read_text().splitlines():
        if ln.startswith("---"):
            section = next((s for s in rows if s in ln.upper()), None)
            continue
        w = ln.split()
        if section and w and w[0].isdigit():
            rows[section][int(w[0])] = w
    a, b = int(rows["LINES"][line][2]), int(rows["LINES"][line][3])
    return b if rows["POINTS"][b][1].lower().startswith("vessel") else a


def add_failure(md: Path, line: int, t_fail: float) -> int:
    """Insert a MoorDyn v2 FAILURE section (before SOLVER OPTIONS): the fairlead of ``line`` fails
    at ``t_fail`` (columns ``FailureID Point Lines FailTime FailTen``, MoorDyn.f90 of v4.1.2)."""
    pt = fairlead_point(md, line)
    text = md.read_text()
    sec = ("---------------------- FAILURE ----------------------------------------\n"
           "FailureID  Point  Lines  FailTime  FailTen\n(-)        (-)    (-)    (s)       (N)\n"
           f"1          {pt}      {line}      {t_fail:.3f}   {FAIL_FLOOR:g}\n")
    k = text.index("---------------------- SOLVER OPTIONS")
    md.write_text(text[:k] + sec + text[k:])
    return pt


def initial_rotor_speed(wind: float) -> float:
    """Rotor speed [rpm] to start a run at ``wind``: the optimal tip-speed ratio (DISCON.IN
    VS_TSRopt 9.0, ElastoDyn TipRad 120.97 m) clamped to ROSCO's speed range (VS_MinOMSpd 0.5236
    rad/s, PC_RefSpd 0.79168 rad/s): rated at and above 10.6 m/s, as every run before the steady
    sweep started."""
    omega = min(max(9.0 * wind / 120.97, 0.5236), 0.79168)
    return round(RATED_RPM if omega >= 0.79168 else omega * 60 / (2 * math.pi), 3)


def initial_pitch(deck_root: Path, wind: float) -> float:
    """Blade pitch [deg] at which the rotor at rated speed gives rated mechanical power at ``wind``
    (ROSCO's Cp table of the deck, high-pitch branch): a start close to the operating point, so the
    start-up transient is short.  Returns 0 at or below rated wind (10.74 m/s, the table's header)."""
    pitch, tsr, cp, _, _ = read_rotor_performance(deck_root / "IEA-15-240-RWT"
                                                  / "Cp_Ct_Cq.IEA15MW.txt")
    beta = np.degrees(pitch)
    radius, eff, prated = 120.97, 0.95756, 15e6  # ElastoDyn TipRad; ServoDyn GenEff; DISCON VS_RtPwr
    lam = RATED_RPM * 2 * math.pi / 60 * radius / max(wind, 0.1)
    need = prated / eff / (0.5 * 1.225 * math.pi * radius ** 2 * wind ** 3)  # AirDens in the .fst
    cp_l = np.array([np.interp(lam, tsr, cp[:, j]) for j in range(beta.size)])
    if wind <= 10.74 or cp_l.max() < need:
        return 0.0
    j = int(np.argmax(cp_l))
    b, c = beta[j:], cp_l[j:]  # decreasing Cp with pitch beyond the optimum
    k = int(np.argmax(c < need))
    return round(float(np.interp(need, [c[k], c[k - 1]], [b[k], b[k - 1]])), 2)


def prepare(case: Case, deck: Path, work: Path, discon: Path, bts: Path | None) -> Path:
    """Copy the deck into ``work`` and edit it for ``case``; returns the .fst path."""
    root = deck.parent
    if work.exists():
        shutil.rmtree(work)
    for sub in (deck.name, "IEA-15-240-RWT"):
        shutil.copytree(root / sub, work / sub, symlinks=True,
                        ignore=shutil.ignore_patterns("HydroData", "Airfoils", "linearizations",
                                                      "Wind", "*.so", "__init__.py"))
    for sub, big in ((deck.name, "HydroData"), ("IEA-15-240-RWT", "Airfoils")):
        (work / sub / big).symlink_to(root / sub / big)
    d = work / deck.name
    fst = d / FST
    stem = FST[:-4]
    smoke = case.raw
    set_key(fst, "TMax", f"{case.duration:.1f}")
    set_key(fst, "DT_Out", f"{DT_OUT}")
    set_key(fst, "OutFileFmt", 3 if smoke else 2)
    set_key(fst, "SttsTime", 30.0)
    f = {m: d / (stem + s) for m, s in MODULE_FILES.items()}
    f["IfW"] = work / "IEA-15-240-RWT" / "IEA-15-240-RWT_InflowFile.dat"
    names = SMOKE_CHANNELS if smoke else tuple(CHANNELS)  # OutLists (decay: 3 modules unused)
    if case.loads:  # issue 28: the load channels, HydroDyn's among them (its OutList else empty)
        names += tuple(LOAD_CHANNELS)
        f["HD"] = d / (stem + "_HydroDyn.dat")
        set_key(f["AD"], "NTwOuts", len(TWR_OUT_NODES))
        set_key(f["AD"], "TwOutNd", ",".join(map(str, TWR_OUT_NODES)))
    for m, path in f.items():
        chans = [n for n in names if ALL_CHANNELS[n][0] == m]
        replace_outlist(path, chans, "OUTPUTS" if m == "MD" else
                        "OUTPUT CHANNELS" if m in ("SeaSt", "HD") else "OutList")
    for m in ("ED", "AD"):
        set_key(f[m], "BldNd_BladesOut", 0)
    set_key(f["SrvD"], "DLL_FileName", str(discon))
    # wind
    if case.kind == "decay":
        set_key(fst, "CompInflow", 0)
        set_key(fst, "CompAero", 0)
        set_key(fst, "CompServo", 0)
        set_key(f["ED"], "GenDOF", False)
        set_key(f["ED"], "RotSpeed", 0.0)
        for key, val in case.init:
            set_key(f["ED"], key, val)
    elif bts is not None:
        set_key(f["IfW"], "WindType", 3)
        set_key(f["IfW"], "FileName_BTS", str(bts))
    else:
        set_key(f["IfW"], "WindType", 1)
        set_key(f["IfW"], "HWindSpeed", case.wind)
        set_key(f["IfW"], "PLexp", PL_EXP)
    if case.kind != "decay":
        p0 = initial_pitch(root, case.wind)
        for b in (1, 2, 3):
            set_key(f["ED"], f"BlPitch({b})", p0)
        set_key(f["ED"], "RotSpeed", initial_rotor_speed(case.wind))
    # waves
    ss = f["SeaSt"]
    if case.wave_seed:
        hs, tp = case.sea_state
        set_key(ss, "WaveMod", 2)
        set_key(ss, "WaveHs", hs)
        set_key(ss, "WaveTp", tp)
        set_key(ss, "WavePkShp", WAVE_PKSHP)
        set_key(ss, r"WaveSeed(1)", case.wave_seed)
        set_key(ss, "WaveTMax", f"{max(case.duration, 850.0) + 50.0:.1f}")
    else:
        set_key(ss, "WaveMod", 0)
        set_key(d / (stem + "_HydroDyn.dat"), "DiffQTF", 0)  # no waves: no 2nd-order forces
    set_key(ss, "NWaveElev", 1)
    set_key(ss, "WaveElevxi", 0)
    set_key(ss, "WaveElevyi", 0)
    if case.fail_line:
        add_failure(f["MD"], case.fail_line, case.fail_time)
    f["HD"] = d / (stem + "_HydroDyn.dat")
    f["DISCON"] = d / (stem + "_DISCON.IN")
    if case.discon_file:
        shutil.copyfile(REPO / case.discon_file, f["DISCON"])
    for m, key, val in case.edits:
        if m == "DISCON":
            set_discon(f[m], key, val)
        elif m == "MD_OPT":
            add_moordyn_option(f["MD"], key, val)
        else:
            set_key(f[m], key, val)
    return fst


def add_moordyn_option(md: Path, key: str, value) -> None:
    """Insert a MoorDyn v2 option line ``VALUE  KEY`` at the top of SOLVER OPTIONS (MoorDyn.f90 of
    v4.1.2 reads options as value then name; ``SEASTATE WaterKin`` couples the lines to SeaState's
    wave field and current, MoorDyn_Misc.f90 setupWaterKin)."""
    text = md.read_text()
    k = text.index("---------------------- SOLVER OPTIONS")
    k = text.index("\n", k) + 1
    md.write_text(text[:k] + f"{value:<8} {key}   - set by fowtfd reference_runs\n" + text[k:])


def set_discon(path: Path, key: str, value) -> None:
    """Replace ``key``'s value in a ROSCO ``DISCON.IN`` (``VALUE  ! KEY  - comment`` lines)."""
    text = path.read_text()
    pat = re.compile(rf"^(\s*)(\S+)(\s+!\s*{re.escape(key)}\s)", re.MULTILINE)
    new, n = pat.subn(lambda m: f"{m[1]}{value}{m[3]}", text, count=1)
    if n != 1:
        raise SystemExit(f"{path.name}: key {key!r} not found")
    path.write_text(new)


# ----------------------------------------------------------------------------- convert
def _version_line(log: Path, pattern: str) -> str:
    for ln in log.read_text(errors="replace").splitlines():
        if re.search(pattern, ln):
            return ln.strip()
    return ""


def convert(case: Case, outb: Path, dest: Path, attrs: dict) -> dict:
    """``outb`` -> ``dest`` (HDF5, written to a temporary name and renamed); returns a summary."""
    import h5py
    from weio.fast_output_file import FASTOutputFile

    from fowtfd.io import (  # lazy: benchmark script, repo on PYTHONPATH
        atomic_path,
        dataset,
    )

    fo = FASTOutputFile(str(outb))
    df = fo.data
    names, units = fo.channels, fo.units
    t = df.iloc[:, 0].to_numpy(dtype=float)
    if names[0].lower() != "time":
        raise RuntimeError(f"{outb}: first channel {names[0]!r}, expected Time")
    gz = {"compression": "gzip", "compression_opts": 6, "shuffle": True}
    with atomic_path(dest) as tmp, h5py.File(tmp, "w") as h5:
        dataset(h5, "time", np.round(t, 6), units="s",
                description=f"simulation time, uniform at {1 / DT_OUT:g} Hz (OpenFAST Time)",
                dtype="f8", **gz)
        g = h5.create_group("channels")
        for k, (n, u) in enumerate(zip(names, units)):
            if k == 0:
                continue
            desc = ALL_CHANNELS.get(n, ALL_CHANNELS.get(n.upper(), ("", "", f"OpenFAST channel {n}")))[2]
            ds = dataset(g, n, df.iloc[:, k].to_numpy(dtype=np.float32), units=u.strip("()") or "-",
                         description=desc, dtype="f4", chunks=True, **gz)
            ds.attrs["openfast_name"] = n
        for key, val in attrs.items():
            h5.attrs[key] = val
    return {"n_samples": int(t.size), "t_end": float(t[-1]), "channels": names[1:]}


def trim_raw(case: Case, d: Path, raw_dir: Path) -> list[str]:
    """Copy the smoke case's ``.out`` and ``.outb`` to ``raw_dir`` (their OutList is the reduced
    :data:`SMOKE_CHANNELS`)."""
    raw_dir.mkdir(parents=True, exist_ok=True)
    out = []
    for ext in (".out", ".outb"):
        src = d / (FST[:-4] + ext)
        dst = raw_dir / f"{case.name}{ext}"
        shutil.copyfile(src, dst)
        out.append(f"{dst.name}: {dst.stat().st_size} B")
    return out


def run_case(case: Case, opts) -> dict:
    """Prepare, run TurbSim (if needed) and OpenFAST, convert; returns the manifest entry."""
    log = _logger(opts.log)
    work = Path(opts.work) / case.name
    bts, ts_hash, ts_wall = (None, "", 0.0)
    if case.ts_seed and case.kind in ("healthy", "failure"):
        bts, ts_hash, ts_wall = ensure_field(case, Path(opts.wind_dir), log, Path(opts.tools))
    fst = prepare(case, Path(opts.deck), work, Path(opts.discon), bts)
    log(f"{case.name}: OpenFAST {case.duration:g} s ...")
    t0 = time.perf_counter()
    run_tool([str(Path(opts.tools) / "openfast"), fst.name], fst.parent, work / "openfast.log")
    of_wall = time.perf_counter() - t0
    txt = (work / "openfast.log").read_text(errors="replace")
    if "terminated normally" not in txt:
        raise RuntimeError(f"{case.name}: OpenFAST did not terminate normally, see {work}/openfast.log")
    outb = fst.with_suffix(".outb")
    dest = Path(opts.out) / f"{case.name}.h5"
    settings = dataclasses.asdict(case)
    settings["Hs"], settings["Tp"] = case.sea_state
    settings["WavePkShp"] = WAVE_PKSHP if case.wave_seed else None
    settings["turbulence"] = "IEC 61400-1 ed.3 class B NTM, PL 0.14" if bts else None
    attrs = {
        "case": json.dumps(settings), "openfast_version": OPENFAST_VERSION,
        "openfast_commit": OPENFAST_COMMIT, "turbsim_version": (
            f"TurbSim of {OPENFAST_VERSION} ({OPENFAST_COMMIT[:8]}); its log: " + _version_line(
                Path(opts.wind_dir) / (bts.stem + ".log"), r"Running TurbSim")) if bts else "",
        "deck_source": f"NREL/ROSCO {ROSCO_COMMIT}: Examples/Test_Cases/IEA-15-240-RWT/"
                       "IEA-15-240-RWT-UMaineSemi (+ ../IEA-15-240-RWT), keys edited by "
                       "benchmarks/openfast/reference_runs.py",
        "controller": f"ROSCO 2.10.6 libdiscon.so (wheel), {Path(opts.discon).name}",
        "turbsim_input_sha256": ts_hash, "wall_time_openfast_s": round(of_wall, 1),
        "wall_time_turbsim_s": round(ts_wall, 1),
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }
    summ = convert(case, outb, dest, attrs)
    if summ["t_end"] < case.duration - 1e-6 - DT_OUT:
        raise RuntimeError(f"{case.name}: output ends at {summ['t_end']} s < TMax {case.duration}")
    entry = {"file": dest.name, "settings": settings, "duration_s": case.duration,
             "n_samples": summ["n_samples"], "n_channels": len(summ["channels"]),
             "size_bytes": dest.stat().st_size, "wall_time_openfast_s": round(of_wall, 1),
             "wall_time_turbsim_s": round(ts_wall, 1), "openfast": f"{OPENFAST_VERSION} "
             f"({OPENFAST_COMMIT})", "turbsim": attrs["turbsim_version"],
             "date": attrs["date"]}
    if case.raw:
        entry["raw"] = trim_raw(case, fst.parent, Path(opts.out) / "raw")
    log(f"{case.name}: done, OpenFAST {of_wall:.0f} s wall for {case.duration:g} s, "
        f"{entry['size_bytes'] / 1e6:.2f} MB")
    return entry


def _logger(path):
    def log(msg):
        line = f"[{datetime.datetime.now().strftime('%H:%M:%S')}] {msg}"
        print(line, file=sys.stderr, flush=True)
        if path:
            with open(path, "a") as fh:
                fh.write(line + "\n")
    return log


def update_manifest(out: Path, name: str, entry: dict) -> Path:
    """Add/replace ``name`` in ``out/manifest.json`` (atomic rewrite, under a lock)."""
    path = out / "manifest.json"
    # a lock beside it: two queues (processes) that finish at once must not lose an entry
    with open(out / ".manifest.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        return _update_manifest(path, name, entry)


def _update_manifest(path: Path, name: str, entry: dict) -> Path:
    from fowtfd.io import atomic_path  # lazy: benchmark script, repo on PYTHONPATH

    man = json.loads(path.read_text()) if path.exists() else {"cases": {}}
    man["description"] = ("OpenFAST reference runs of the IEA 15 MW RWT / VolturnUS-S made by "
                          "benchmarks/openfast/reference_runs.py; see docs/openfast_reference.md")
    man["cases"][name] = entry
    man["cases"] = dict(sorted(man["cases"].items()))
    hours = sum(c["duration_s"] for c in man["cases"].values()) / 3600
    size = sum(c["size_bytes"] for c in man["cases"].values())
    man["total"] = {"simulated_hours": round(hours, 3), "size_bytes": size,
                    "MB_per_simulated_hour": round(size / 1e6 / hours, 2) if hours else None}
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(man, indent=1) + "\n")
    return path


def _commit(paths, msg: str) -> None:
    subprocess.run(["git", "-C", str(REPO), "add", "--", *map(str, paths)], check=True)
    subprocess.run(["git", "-C", str(REPO), "commit", "-q", "-m", msg, "--", *map(str, paths)],
                   check=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="Cases (priority order): see --list.")
    ap.add_argument("--list", action="store_true", help="print the case table and exit")
    ap.add_argument("--status", action="store_true", help="print the finished cases (manifest) "
                    "and the simulated time reached by unfinished run directories, and exit")
    ap.add_argument("--cases", nargs="+", metavar="NAME", help="run these cases")
    ap.add_argument("--queue", action="store_true", help="run all cases in priority order, "
                    "skipping those already in the manifest")
    ap.add_argument("--jobs", type=int, default=1, help="cases run in parallel (default 1)")
    ap.add_argument("--deck", default=str(DEFAULT_DECK),
                    help="folder holding IEA-15-240-RWT-UMaineSemi.fst (default %(default)s)")
    ap.add_argument("--discon", default=None, help="ROSCO libdiscon.so (default: the installed "
                    f"rosco package's, else {DEFAULT_DISCON})")
    ap.add_argument("--tools", default=str(TOOLS), help="folder with the openfast and turbsim "
                    "executables (default $OPENFAST_BIN_DIR or %(default)s)")
    ap.add_argument("--work", default=str(DEFAULT_WORK), help="run directories (default %(default)s)")
    ap.add_argument("--wind-dir", default=str(DEFAULT_WIND), help="TurbSim fields (default %(default)s)")
    ap.add_argument("--out", default=str(OUT_DIR), help="HDF5 + manifest (default %(default)s)")
    ap.add_argument("--log", default=None, help="also append progress lines to this file")
    ap.add_argument("--duration", type=float, default=None, help="override TMax of the given cases "
                    "(a short live test; such outputs are not added to the manifest)")
    ap.add_argument("--commit", action="store_true", help="git add + commit each case's .h5 and "
                    "the manifest in this repository when it finishes")
    opts = ap.parse_args(argv)
    if opts.list:
        print(f"{'name':12s} {'kind':8s} {'U':>5s} {'TSseed':>6s} {'Wseed':>6s} {'T[s]':>6s} "
              f"{'Hs':>5s} {'Tp':>5s} {'fail':>10s} split")
        for c in CASES.values():
            hs, tp = c.sea_state
            fail = f"L{c.fail_line}@{c.fail_time:g}s" if c.fail_line else "-"
            print(f"{c.name:12s} {c.kind:8s} {c.wind:5g} {c.ts_seed:6d} {c.wave_seed:6d} "
                  f"{c.duration:6g} {hs:5.2f} {tp:5.2f} {fail:>10s} {c.split}")
        return 0
    if opts.status:
        return print_status(Path(opts.out), Path(opts.work))
    opts.discon = str(find_discon(opts.discon))
    for exe in ("openfast", "turbsim"):
        if not (Path(opts.tools) / exe).exists():
            raise SystemExit(f"{Path(opts.tools) / exe} missing (see docs/openfast_reference.md)")
    if opts.queue:
        man = Path(opts.out) / "manifest.json"
        done = set(json.loads(man.read_text())["cases"]) if man.exists() else set()
        todo = [c for c in CASES.values() if c.name not in done]
    elif opts.cases:
        bad = [n for n in opts.cases if n not in CASES]
        if bad:
            raise SystemExit(f"unknown case(s) {bad}; --list shows the table")
        todo = [CASES[n] for n in opts.cases]
    else:
        ap.error("give --list, --cases NAME... or --queue")
    if opts.duration:
        todo = [dataclasses.replace(c, name=f"{c.name}_T{opts.duration:g}", duration=opts.duration,
                                    fail_time=min(c.fail_time, opts.duration / 2)) for c in todo]
    return _run_all(todo, opts)


def print_status(out: Path, work: Path) -> int:
    """Finished cases with wall times and sizes, then how far unfinished runs are (MoorDyn's own
    text output, ``*.MD.out``, is written as the run goes; OpenFAST's ``.outb`` only at the end)."""
    man = out / "manifest.json"
    done = json.loads(man.read_text())["cases"] if man.exists() else {}
    for n, e in done.items():
        print(f"done     {n:12s} {e['duration_s']:6g} s simulated in "
              f"{e['wall_time_openfast_s']:6.0f} s (+ TurbSim {e['wall_time_turbsim_s']:.0f} s), {e['size_bytes'] / 1e6:5.2f} MB")
    for n, case in CASES.items():
        md = work / n / FST[:-4] / (FST[:-4] + ".MD.out")
        if n not in done and md.exists():
            with open(md, "rb") as fh:
                fh.seek(max(0, md.stat().st_size - 4000))
                last = fh.read().decode(errors="replace").strip().splitlines()[-1].split()
            t = last[0] if last else "?"
            print(f"running? {n:12s} t = {t} of {case.duration:g} s "
                  f"(MD.out modified {time.time() - md.stat().st_mtime:.0f} s ago)")
    return 0


def find_discon(given):
    """``given``, else the installed ``rosco`` package's ``lib/libdiscon.so``, else the default."""
    if given:
        p = Path(given)
    else:
        try:
            import rosco
            p = Path(rosco.__file__).parent / "lib" / "libdiscon.so"
        except ImportError:
            p = DEFAULT_DISCON
    if not p.exists():
        raise SystemExit(f"--discon: {p} does not exist (ROSCO's libdiscon.so)")
    return p.resolve()


def _run_all(todo, opts) -> int:
    log = _logger(opts.log)
    log(f"queue: {len(todo)} case(s): {' '.join(c.name for c in todo)}")
    failed = 0
    with concurrent.futures.ProcessPoolExecutor(max_workers=max(1, opts.jobs)) as ex:
        futs = {ex.submit(run_case, c, opts): c for c in todo}
        for fut in concurrent.futures.as_completed(futs):
            c = futs[fut]
            try:
                entry = fut.result()
            except Exception as exc:  # noqa: BLE001  (report any failure, keep the queue going)
                failed += 1
                log(f"{c.name}: FAILED: {exc}")
                continue
            if opts.duration:
                continue
            man = update_manifest(Path(opts.out), c.name, entry)
            if opts.commit:
                paths = [Path(opts.out) / entry["file"], man]
                paths += [Path(opts.out) / "raw" / r.split(":")[0] for r in entry.get("raw", [])]
                _commit(paths, f"OpenFAST reference case {c.name} ({c.kind}, {c.wind:g} m/s, "
                        f"{c.duration:g} s): {entry['size_bytes'] / 1e6:.2f} MB, "
                        f"{entry['wall_time_openfast_s']:.0f} s wall")
    log(f"queue finished, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
