"""The TurbSim fields of the OpenFAST reference runs (``reference_runs.py`` runs them): one IEC
61400-1 ed. 3 class B NTM field per (mean wind, seed), shared by the cases that use it, written
once under a lock so parallel jobs wait for each other.

``reference_runs`` re-exports every public name here.
"""

from __future__ import annotations

import fcntl
import hashlib
import math
import os
import subprocess
import time
from pathlib import Path

from reference_cases import CASES, Case

TOOLS = Path(os.environ.get("OPENFAST_BIN_DIR", "/work/shared/tools/openfast/bin"))
HUB_HEIGHT = 150.0  # m: ElastoDyn TowerHt 144.386 + Twr2Shft 4.3495 - OverHang(-12.098) sin(6 deg)
PL_EXP = 0.14  # IEC 61400-3:2009 / 61400-3-1:2019 offshore normal wind profile: power law alpha = 0.14
TS_DT = 0.1  # s: TurbSim time step
# TurbSim box: 15 m spacing, wide (a platform drifting sideways after a line failure at 20 m/s took
# the rotor out of a 270 m wide box within 37 s); 285 m high so its bottom (7.5 m) is below
# AeroDyn's lowest tower node (TowerBsHt 15 m, which heaves below 15 m; a 270 m box ending at 15 m
# stopped OpenFAST at t = 0.95 s, and TurbSim writes no tower points above the ground there)
GRID_W, GRID_H, GRID_NY, GRID_NZ = 420.0, 285.0, 29, 20  # m, m, -, -


TS_TEMPLATE = """---------TurbSim v2 (OpenFAST) Input File------------------
fowtfd reference field: IEC 61400-1 ed. 3 class B NTM, U = {u} m/s at {hub} m, seed {seed}
---------Runtime Options-----------------------------------
False         Echo            - Echo input data to <RootName>.ech (flag)
{seed:<13d} RandSeed1       - First random seed  (-2147483648 to 2147483647)
"RanLux"      RandSeed2       - Second random seed or an alternative pRNG: "RanLux" or "RNSNLW"
False         WrBHHTP         - Output hub-height turbulence parameters in binary form?
False         WrFHHTP         - Output hub-height turbulence parameters in formatted form?
False         WrADHH          - Output hub-height time-series data in AeroDyn form?
True          WrADFF          - Output full-field time-series data in TurbSim/AeroDyn form? (.bts)
False         WrBLFF          - Output full-field time-series data in BLADED/AeroDyn form?
False         WrADTWR         - Output tower time-series data?
False         WrHAWCFF        - Output full-field time-series data in HAWC form?
False         WrFMTFF         - Output full-field time-series data in formatted (readable) form?
False         WrACT           - Output coherent turbulence time steps in AeroDyn form?
          0   ScaleIEC        - Scale IEC turbulence models to exact target standard deviation?

--------Turbine/Model Specifications-----------------------
{nz:>11d}   NumGrid_Z       - Vertical grid-point matrix dimension
{ny:>11d}   NumGrid_Y       - Horizontal grid-point matrix dimension
{dt:>11g}   TimeStep        - Time step [seconds]
{tan:>11g}   AnalysisTime    - Length of analysis time series [seconds]
{tuse:>11g}   UsableTime      - Usable length of output time series [seconds] (+ GridWidth/MeanHHWS)
{hub:>11g}   HubHt           - Hub height [m] (should be > 0.5*GridHeight)
{gh:>11g}   GridHeight      - Grid height [m]
{gw:>11g}   GridWidth       - Grid width [m]
          0   VFlowAng        - Vertical mean flow (uptilt) angle [degrees]
          0   HFlowAng        - Horizontal mean flow (skew) angle [degrees]

--------Meteorological Boundary Conditions-------------------
"IECKAI"      TurbModel       - Turbulence model
"unused"      UserFile        - Name of the file that contains inputs for user-defined spectra
"1-ED3"       IECstandard     - Number of IEC 61400-x standard
"B"           IECturbc        - IEC turbulence characteristic
"NTM"         IEC_WindType    - IEC turbulence type
"default"     ETMc            - IEC Extreme Turbulence Model "c" parameter [m/s]
"PL"          WindProfileType - Velocity profile type
"unused"      ProfileFile     - Name of the file that contains input profiles
{hub:>11g}   RefHt           - Height of the reference velocity (URef) [m]
{u:>11g}   URef            - Mean (total) velocity at the reference height [m/s]
        350   ZJetMax         - Jet height [m] (used only for JET velocity profile)
{plexp:>11g}   PLExp           - Power law exponent [-]
"default"     Z0              - Surface roughness length [m]

--------Non-IEC Meteorological Boundary Conditions------------
"default"     Latitude        - Site latitude [degrees]
       0.05   RICH_NO         - Gradient Richardson number [-]
"default"     UStar           - Friction or shear velocity [m/s]
"default"     ZI              - Mixing layer depth [m]
"default"     PC_UW           - Hub mean u'w' Reynolds stress [m^2/s^2]
"default"     PC_UV           - Hub mean u'v' Reynolds stress [m^2/s^2]
"default"     PC_VW           - Hub mean v'w' Reynolds stress [m^2/s^2]

--------Spatial Coherence Parameters----------------------------
"default"     SCMod1          - u-component coherence model
"default"     SCMod2          - v-component coherence model
"default"     SCMod3          - w-component coherence model
"default"     InCDec1         - u-component coherence parameters
"default"     InCDec2         - v-component coherence parameters
"default"     InCDec3         - w-component coherence parameters
"default"     CohExp          - Coherence exponent for general model [-]

--------Coherent Turbulence Scaling Parameters------------------- [used only when WrACT=TRUE]
"unused"      CTEventPath     - Name of the path where event data files are located
"les"         CTEventFile     - Type of event files ("LES", "DNS", or "RANDOM")
true          Randomize       - Randomize the disturbance scale and locations? (true/false)
          1   DistScl         - Disturbance scale [-]
        0.5   CTLy            - Fractional location of tower centerline from right [-]
        0.5   CTLz            - Fractional location of hub height from the bottom of the dataset [-]
         10   CTStartTime     - Minimum start time for coherent structures in RootName.cts [seconds]

====================================================
! NOTE: Do not add or remove any lines in this file!
====================================================
"""


def field_duration(case: Case) -> float:
    """TMax of the longest case sharing ``case``'s (wind, seed) field."""
    return max(c.duration for c in CASES.values()
               if (c.wind, c.ts_seed) == (case.wind, case.ts_seed)) if case.name in CASES \
        else case.duration


def turbsim_input(wind: float, seed: int, tmax: float) -> str:
    """The TurbSim input text for a field covering ``tmax`` s of simulation (plus the box's own
    travel GridWidth/U, which TurbSim adds to UsableTime)."""
    tuse = math.ceil(tmax + 10.0)
    return TS_TEMPLATE.format(u=wind, hub=HUB_HEIGHT, seed=seed, nz=GRID_NZ, ny=GRID_NY, dt=TS_DT,
                              tan=tuse + math.ceil(GRID_W / wind), tuse=tuse, gh=GRID_H, gw=GRID_W,
                              plexp=PL_EXP)


def ensure_field(case: Case, wind_dir: Path, log, tools: Path = TOOLS) -> tuple[Path, str, float]:
    """Run TurbSim for ``case``'s (wind, seed) field unless it exists; returns (bts, sha256 of the
    input, wall time [s], 0 if reused).  A lock file serialises parallel jobs on the same field."""
    tmax = field_duration(case)
    name = f"U{case.wind:g}_S{case.ts_seed}_T{tmax:g}"
    inp = wind_dir / f"{name}.inp"
    text = turbsim_input(case.wind, case.ts_seed, tmax)
    digest = hashlib.sha256(text.encode()).hexdigest()
    bts = inp.with_suffix(".bts")
    wind_dir.mkdir(parents=True, exist_ok=True)
    with open(wind_dir / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        done = wind_dir / f"{name}.done"
        if done.exists() and done.read_text().strip() == digest and bts.exists():
            return bts, digest, 0.0
        inp.write_text(text)
        log(f"{case.name}: TurbSim {name} ...")
        t0 = time.perf_counter()
        run_tool([str(tools / "turbsim"), inp.name], wind_dir, inp.with_suffix(".log"))
        wall = time.perf_counter() - t0
        done.write_text(digest + "\n")
    return bts, digest, wall


def run_tool(cmd, cwd: Path, logfile: Path) -> None:
    """Run ``cmd`` in ``cwd`` with its output to ``logfile``; its log's tail in the error if it fails."""
    with open(logfile, "w") as fh:
        rc = subprocess.run(cmd, cwd=cwd, stdout=fh, stderr=subprocess.STDOUT, check=False).returncode
    if rc != 0:
        tail = logfile.read_text(errors="replace").splitlines()[-15:]
        raise RuntimeError(f"{cmd[0]} failed (rc {rc}), log {logfile}:\n" + "\n".join(tail))
