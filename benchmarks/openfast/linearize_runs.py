"""OpenFAST 4.1.2's own linearization of the IEA 15 MW / VolturnUS-S deck: prepare, run, reduce.

A reference for fowtfd's linear model (issue 27, item 3), not a dependency: this script needs
OpenFAST 4.x; what it leaves in the project is one compact HDF5 per (wind, DOF set),
``tests/data/openfast/lin/lin_<wind>[_rigid].h5``, and ``manifest.json`` beside them, read by
:mod:`fowtfd.studies.openfast_linear` with numpy/h5py only.

Per case (``--list`` prints them) it

1. copies the deck with :func:`reference_runs.prepare` (steady uniform wind, power law 0.14, still
   water, no second-order loads) and then edits it for linearization (:func:`lin_edits`,
   docs/openfast_linearization.md has the table with the reasons): ``Linearize`` with
   ``CalcSteady`` off and ``NLinTimes`` azimuths over the last rotor revolution of a run long
   enough for the platform to settle; AeroDyn quasi-steady (``UA_Mod`` 0, ``DBEMT_Mod`` 0);
   HydroDyn state-space radiation and excitation (``RdtnMod`` 2, ``ExctnMod`` 2, which gives the
   wave-elevation input); ServoDyn open loop (``PCMode`` 0: the blade pitch held at the trimmed
   value; ``VSContrl`` 1: ROSCO's constant rated torque above rated, its k omega^2 below);
   initial platform offsets near the equilibrium; ``--rigid`` also switches ElastoDyn's tower
   and blade DOFs off;
2. runs OpenFAST (one process; wall time kept);
3. reads the ``.lin`` files with weio's :class:`FASTLinearizationFile` (a maintained reader),
   applies the multi-blade coordinate transform to rotating states (:func:`mbc3`, Bir 2008), averages
   over the azimuths and writes A, B, C, D (A sparse: MoorDyn's node states are most of it) with
   the state/input/output names, operating point, units and provenance.

Examples::

    python benchmarks/openfast/linearize_runs.py --list
    python benchmarks/openfast/linearize_runs.py --cases lin16 --commit
    python benchmarks/openfast/linearize_runs.py --cases lin16 --tmax 40 --nlin 2 --out /tmp/x  # a try
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import json
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy: one BLAS thread (2 cores shared)

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import reference_runs as rr

REPO = rr.REPO
OUT_DIR = REPO / "tests" / "data" / "openfast" / "lin"
DEFAULT_WORK = Path("/work/of_runs/lin")
# OpenFAST's glue code forms the full-system matrices with dense LAPACK on every module input
# (FAST_Lin.f90 Glue_StateMatrices: an LU of dU/du, about 5000 x 5000 for this deck, and solves with
# as many right-hand sides): with the reference BLAS the binary links one linearization took more
# than 5 minutes; OpenBLAS (Debian libopenblas0-pthread) loaded for this process only, one thread
DEFAULT_BLAS = Path("/usr/lib/x86_64-linux-gnu/openblas-pthread")

# ROSCO's DISCON.IN of the deck (IEA-15-240-RWT-UMaineSemi_DISCON.IN): VS_RtTq 1.97868e7 N m
# (HSS, gearbox 1, VS_ConstPower 0: constant torque above rated), VS_Rgn2K 3.28052e7 N m/(rad/s)^2,
# PC_RefSpd 0.79168 rad/s
ROSCO_RTTQ = 1.97868e7  # N m
ROSCO_RGN2K = 3.28052e7 * (math.pi / 30) ** 2  # N m / rpm^2 (ServoDyn's unit)
VS_RTGNSP = 7.0  # rpm: ServoDyn's region 3 (constant torque) from 7.0 rpm on, so small speed
# perturbations about 7.56 rpm stay in region 3 (ServoDyn.f90: HSS_Spd >= VS_RtGnSp); ServoDyn also
# requires VS_Rgn2K VS_RtGnSp^2 <= VS_RtTq, which ROSCO's k at 7.56 rpm (20.6 MN m) would break;
# at 8 m/s (5.7 rpm) the speed is in region 2 (k omega^2) either way
ROTOR_RADIUS = 120.97  # m, ElastoDyn TipRad
TSR_OPT = 9.0  # DISCON.IN VS_TSRopt

# ElastoDyn outputs kept as linearization outputs (LinOutputs 1 = the OutList channels)
LIN_CHANNELS = {
    "ED": ["RotSpeed", "GenSpeed", "BldPitch1", "PtfmSurge", "PtfmSway", "PtfmHeave", "PtfmRoll",
           "PtfmPitch", "PtfmYaw", "TTDspFA", "TTDspSS", "YawBrTAxp", "YawBrTAyp", "RotThrust",
           "TwrBsMyt"],
    "SrvD": ["GenTq", "GenPwr"], "AD": ["RtVAvgxh"], "IfW": ["Wind1VelX"],
    "SeaSt": ["Wave1Elev"], "MD": ["FAIRTEN1", "FAIRTEN2", "FAIRTEN3"],
}

# equilibrium guesses for the initial platform offsets (surge m, heave m, pitch deg), so the run
# starts near its equilibrium (the first runs, lin16 and lin20 with trim=False): at 16 m/s
# OpenFAST's own steady run st16 (tests/data/openfast/st16.h5, mean over 400-600 s: 13.56, -0.415,
# 2.150); at the other winds fowtfd's steady operating point of the imported deck (8: 15.25 m,
# -0.431 m, 2.551 deg; 12: 17.25, -0.456, 3.265; 20: 11.14, -0.394, 1.268; fowtfd.linearize, drag
# off) times the st16 ratios OpenFAST/fowtfd (surge 13.56/13.17, pitch 2.150/1.877).  Only where
# the run starts: the linearization is at the state reached.
_SURGE, _PITCH = 13.56 / 13.17, 2.150 / 1.877
IC = {16.0: (13.56, -0.415, 2.15),
      8.0: (round(15.25 * _SURGE, 2), -0.431, round(2.551 * _PITCH, 3)),
      12.0: (round(17.25 * _SURGE, 2), -0.456, round(3.265 * _PITCH, 3)),
      20.0: (round(11.14 * _SURGE, 2), -0.394, round(1.268 * _PITCH, 3))}

# the trim of the later runs (trim=True): OpenFAST's own closed-loop steady runs with ROSCO,
# st8/st12/st16/st20 of reference_runs.py (600 s, steady wind with PLexp 0.14, still water; means
# over 400-600 s, tests/data/openfast/st<U>.h5 as committed on main at 17e6ef2): blade pitch [deg],
# rotor speed [rpm], surge [m], heave [m], platform pitch [deg].  The open-loop linearization holds
# that pitch and ROSCO's rated torque, and starts from those offsets.
TRIM = {8.0: (0.021, 5.649, 15.257, -0.435, 2.584),
        12.0: (6.048, 7.559, 17.556, -0.467, 3.575),
        16.0: (12.841, 7.559, 13.562, -0.415, 2.150),
        20.0: (17.560, 7.562, 12.183, -0.397, 1.633)}


@dataclasses.dataclass(frozen=True)
class LinCase:
    """One linearization. ``rigid``: ElastoDyn's tower and blade DOFs off."""
    name: str
    wind: float  # m/s at hub height
    rigid: bool = False
    tmax: float = 200.0  # s: settling time before the linearizations
    nlin: int = 4  # azimuths over the last third of a revolution (each one about 70 s of wall time)
    span: float = 1 / 3  # revolutions the linearizations span, ending at TMax
    trim: bool = True  # TRIM's pitch, rotor speed and offsets (else the Cp table's pitch and IC)
    variant: str = ""  # "notower" / "noblade": reference_runs.VARIANTS' DOFs off (diagnosis)

    def rotor_rpm(self) -> float:
        """The rotor speed the run starts at: TRIM's, else rated above rated wind and TSR_OPT
        below."""
        if self.trim:
            return TRIM[self.wind][1]
        return min(rr.RATED_RPM, TSR_OPT * self.wind / ROTOR_RADIUS * 30 / math.pi)

    def initial(self) -> tuple:
        """(surge m, heave m, pitch deg) the run starts from."""
        return TRIM[self.wind][2:] if self.trim else IC.get(self.wind, (0.0, 0.0, 0.0))

    def lin_times(self) -> list[float]:
        """``nlin`` equally spaced times over the last ``span`` revolutions.  For a three-bladed
        rotor the MBC model is periodic over a third of a revolution (3P), so 4 azimuths 30 deg
        apart average out its 3P, 6P and 9P harmonics."""
        w = self.span * 60.0 / self.rotor_rpm()
        return [round(self.tmax - w + w * (k + 1) / self.nlin, 3) for k in range(self.nlin)]


# lin16, the first run, was planned with 12 azimuths over the last revolution of 150 s and stopped
# after its first 4 (30 deg apart, a third of a revolution: the scheme of the other cases) for time
# lin20 (deck DOFs) was the first with the 4-azimuth scheme, still with the Cp table's pitch
CASES = {c.name: c for c in [LinCase("lin16", 16.0, tmax=150.0, nlin=12, span=1.0, trim=False),
                             LinCase("lin20", 20.0, trim=False)] + [
    LinCase(f"lin{u:g}{'_rigid' if r else ''}", float(u), rigid=r)
    for r in (False, True) for u in (12, 8, 16, 20) if (u, r) not in ((16, False), (20, False))] + [
    # diagnosis: the rigid linearization's platform modes disagree with the deck's and with the
    # nonlinear runs (docs/openfast_linearization.md): the tower's DOFs off, or the blades' only
    LinCase(f"lin16_{v}", 16.0, variant=v) for v in ("notower", "noblade")]}


def _dt_multiple(t: float, dt: float = 0.025) -> float:
    return round(round(t / dt) * dt, 6)


def lin_edits(case: LinCase, fst: Path, ic) -> list[tuple[str, str, object]]:
    """Set the linearization keys in the prepared deck copy ``fst``; returns (file, key, value)."""
    d, stem = fst.parent, fst.stem
    f = {m: d / (stem + s) for m, s in rr.MODULE_FILES.items()}
    f["HD"], f["IfW"] = d / (stem + "_HydroDyn.dat"), d.parent / "IEA-15-240-RWT" / \
        "IEA-15-240-RWT_InflowFile.dat"
    times = [_dt_multiple(t) for t in case.lin_times()]
    rpm = case.rotor_rpm()
    edits = [
        ("fst", "TMax", f"{case.tmax:.1f}"), ("fst", "Linearize", True),
        ("fst", "CalcSteady", False), ("fst", "NLinTimes", case.nlin),
        ("fst", "LinTimes", ", ".join(f"{t:.3f}" for t in times)),
        ("fst", "LinInputs", 1), ("fst", "LinOutputs", 1), ("fst", "LinOutJac", False),
        ("fst", "LinOutMod", False), ("fst", "OutFileFmt", 2), ("fst", "DT_Out", 0.05),
        ("AD", "UA_Mod", 0), ("AD", "DBEMT_Mod", 0),
        ("HD", "RdtnMod", 2), ("HD", "ExctnMod", 2), ("HD", "DiffQTF", 0),
        ("SeaSt", "WvDiffQTF", False), ("SeaSt", "WvSumQTF", False),
        ("SrvD", "PCMode", 0), ("SrvD", "VSContrl", 1),
        ("SrvD", "VS_RtGnSp", VS_RTGNSP),
        ("SrvD", "VS_RtTq", ROSCO_RTTQ), ("SrvD", "VS_Rgn2K", round(ROSCO_RGN2K, 2)),
        ("SrvD", "VS_SlPc", 2.0),
        ("ED", "RotSpeed", round(rpm, 4)),
        *([("ED", f"BlPitch({b})", TRIM[case.wind][0]) for b in (1, 2, 3)] if case.trim else []),
        ("ED", "PtfmSurge", ic[0]), ("ED", "PtfmHeave", ic[1]), ("ED", "PtfmPitch", ic[2]),
    ]
    if case.rigid or case.variant:  # reference_runs.VARIANTS: the tower's and/or blades' DOFs
        edits += list(rr.VARIANTS["rigid" if case.rigid else case.variant])
    for m, key, val in edits:
        if m == "fst" and key == "LinTimes":
            _set_lintimes(fst, val)
        else:
            rr.set_key(fst if m == "fst" else f[m], key, val)
    for m, names in LIN_CHANNELS.items():
        rr.replace_outlist(f[m], names, "OUTPUTS" if m == "MD" else
                           "OUTPUT CHANNELS" if m == "SeaSt" else "OutList")
    return edits


def _set_lintimes(fst: Path, value: str) -> None:
    """``LinTimes`` holds a comma-separated list: replace the whole value field of its line."""
    lines = fst.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if re.search(r"\sLinTimes\s", ln))
    lines[k] = f"{value}   LinTimes    - List of times at which to linearize (s)"
    fst.write_text("\n".join(lines) + "\n")


def prepare(case: LinCase, deck: Path, work: Path, discon: Path, ic) -> tuple[Path, list]:
    """Copy and edit the deck for ``case`` (reference_runs.prepare's steady case, then
    :func:`lin_edits`); returns the .fst path and the edits."""
    base = rr.Case(case.name, "steady", case.wind, 0, 0, case.tmax)
    fst = rr.prepare(base, deck, work, discon, None)
    return fst, lin_edits(case, fst, ic)


def run(case: LinCase, opts, ic) -> dict:
    """Prepare and run OpenFAST; returns the wall time and the .lin files."""
    work = Path(opts.work) / case.name
    fst, edits = prepare(case, Path(opts.deck), work, Path(opts.discon), ic)
    t0 = time.perf_counter()
    rr._run([str(Path(opts.tools) / "openfast"), fst.name], fst.parent, work / "openfast.log")
    wall = time.perf_counter() - t0
    txt = (work / "openfast.log").read_text(errors="replace")
    if "terminated normally" not in txt:
        raise RuntimeError(f"{case.name}: OpenFAST did not terminate normally, see {work}/openfast.log")
    lins = sorted(fst.parent.glob(fst.stem + ".*.lin"), key=lambda p: int(p.suffixes[-2][1:]))
    return {"fst": fst, "wall": wall, "lins": lins, "edits": edits}


# ----------------------------------------------------------------------------- reduce
# the inputs kept in B and D (OpenFAST's names up to the first comma); the outputs are all the
# OutList channels of LIN_CHANNELS
KEEP_INPUTS = {
    "wind_speed": "IfW Extended input: horizontal wind speed (steady/uniform wind) (hub)",
    "generator_torque": "ED Generator torque",
    "blade_pitch": "ED Extended input: collective blade-pitch command",
    # OpenFAST 4.1.2 writes the state-space wave excitation's input column (SS_Exctn%B) into
    # HydroDyn's *last* extended input, which v4 made the current's propagation direction: in
    # HydroDyn.f90 HD_JacobianPInput, dXdu(offsetI+i, n_du_extend) = SS_Exctn%B(i), while the
    # WaveElev0 column n_du_norm+1 is left zero (and dYdu's four extended columns are set to zero).
    # Measured in the .lin files: "wave elevation at platform ref point" has no nonzero in B or D,
    # "propagation direction" has the 38 excitation states' B.  So the wave input is that column.
    "wave_elevation": "HD Extended input: propagation direction",
}
_BLADE = re.compile(r"([Bb]lade |DOF_B[FE]\(|B)([123])(?=\D)")


def _blade_key(desc: str):
    """(description with the blade number replaced by '#', blade number) or None."""
    m = _BLADE.search(desc)
    return None if m is None else (_BLADE.sub(lambda k: k[1] + "#", desc), int(m[2]))


def _triplets(info, second_order: bool):
    """Index triplets (blades 1, 2, 3) of the rotating entries of a weio ``*_info`` dict; for
    states, :class:`fowtfd.linearize.mbc.Triplet` s pairing each displacement with its velocity."""
    from fowtfd.linearize.mbc import Triplet  # lazy: benchmark script, repo on sys.path

    desc = list(info["Description"])
    rot = [str(r).upper().startswith("T") for r in info["RotatingFrame"]]
    groups: dict[str, dict[int, int]] = {}
    for i, (d, r) in enumerate(zip(desc, rot)):
        key = _blade_key(d) if r else None
        if key:
            groups.setdefault(key[0], {})[key[1]] = i
    trip = {k: tuple(v[b] for b in (1, 2, 3)) for k, v in groups.items() if len(v) == 3}
    if not second_order:
        return list(trip.values())
    order = list(info["DerivativeOrder"])
    out, used = [], set()
    for k, idx in trip.items():
        if k.startswith("ED First time derivative of") or order[idx[0]] != 2 or k in used:
            continue
        vel = next((trip[j] for j in trip if j.startswith("ED First time derivative of")
                    and j.replace("First time derivative of ", "").rsplit(",", 1)[0]
                    == k.rsplit(",", 1)[0]), None)
        out.append(Triplet(idx, vel))
    first = [Triplet(idx) for k, idx in trip.items() if order[idx[0]] == 1]
    return out + first


def _mbc_names(desc, triplets) -> list[str]:
    names = list(desc)
    for t in triplets:
        flat = [t] if isinstance(t[0], int) else [t[0]] + ([t[1]] if t[1] else [])
        for idx in flat:
            for i, tag in zip(idx, ("collective", "cosine", "sine")):
                k = _blade_key(names[i])
                names[i] = k[0].replace("#", f"[{tag}]") if k else names[i]
    return names


def reduce_lins(lins, keep_inputs=KEEP_INPUTS) -> dict:
    """Read the ``.lin`` files (weio's FASTLinearizationFile), MBC-transform each
    (:func:`fowtfd.linearize.mbc.mbc_transform`) and average over the azimuths."""
    from weio.fast_linearization_file import FASTLinearizationFile

    from fowtfd.linearize.mbc import (
        mbc_transform,  # lazy: benchmark script, repo on sys.path
    )

    acc, per = None, {"azimuth_rad": [], "rotor_speed_rad_s": [], "time_s": [], "x_op_ed": []}
    for path in lins:
        f = FASTLinearizationFile(str(path))
        udesc = [str(d) for d in f["u_info"]["Description"]]
        cols = [next(i for i, d in enumerate(udesc) if d.startswith(v)) for v in keep_inputs.values()]
        sx, su = _triplets(f["x_info"], True), _triplets(f["u_info"], False)
        sy = _triplets(f["y_info"], False)
        An, Bn, Cn, Dn = mbc_transform(f["A"], f["B"], f["C"], f["D"], float(f["Azimuth"]),
                                       float(f["RotSpeed"]), states=sx, inputs=su, outputs=sy)
        mats = {"A": An, "B": Bn[:, cols], "C": Cn, "D": Dn[:, cols], "x_op": np.asarray(f["x"]),
                "y_op": np.asarray(f["y"]), "u_op": np.asarray(f["u"])[cols]}
        acc = mats if acc is None else {k: acc[k] + v for k, v in mats.items()}
        ed = [i for i, d in enumerate(f["x_info"]["Description"]) if str(d).startswith("ED ")]
        per.setdefault("a_ed", []).append(An[np.ix_(ed, ed)])
        per["azimuth_rad"].append(float(f["Azimuth"]))
        per["rotor_speed_rad_s"].append(float(f["RotSpeed"]))
        per["time_s"].append(float(f["t"]))
        per["x_op_ed"].append(np.asarray(f["x"])[ed])
    n = len(lins)
    out = {k: v / n for k, v in acc.items()}
    a_ed = np.array(per.pop("a_ed"))
    # how time-invariant the MBC model is: the ElastoDyn block's spread over the azimuths relative
    # to its mean (0 for an isotropic rotor in uniform wind; the blade order 1, 3, 2 gives ~1.7)
    out["mbc_azimuth_spread"] = float(np.abs(a_ed.std(axis=0)).sum() / np.abs(a_ed.mean(axis=0)).sum())
    xd = [str(d) for d in f["x_info"]["Description"]]
    out.update({k: np.array(v) for k, v in per.items()})
    out["state_names"] = _mbc_names(xd, sx)
    out["state_rotating"] = np.array([str(r).upper().startswith("T") for r in f["x_info"]["RotatingFrame"]])
    out["state_derivative_order"] = np.array(f["x_info"]["DerivativeOrder"], dtype=np.int8)
    out["input_names"] = [udesc[i] for i in cols]
    out["input_keys"] = list(keep_inputs)
    out["output_names"] = [str(d) for d in f["y_info"]["Description"]]
    out["rotating_state_triplets"] = len(sx)
    out["wind_speed_m_s"] = float(f["WindSpeed"])
    return out


def _sparse(A: np.ndarray, rel: float = 1e-12):
    """COO of ``A`` without the entries below ``rel`` times their row's largest (MBC round-off)."""
    scale = np.abs(A).max(axis=1, keepdims=True)
    keep = np.abs(A) > rel * np.where(scale > 0, scale, 1.0)
    r, c = np.nonzero(keep)
    return r.astype(np.int32), c.astype(np.int32), A[r, c]


def write_reference(red: dict, dest: Path, attrs: dict) -> int:
    """The compact reference (HDF5, gzip): A as COO, B, C, D dense, names, operating point."""
    import h5py

    from fowtfd.io import (  # lazy: benchmark script, repo on sys.path
        atomic_path,
        dataset,
    )

    gz = {"compression": "gzip", "compression_opts": 9, "shuffle": True}
    s = h5py.string_dtype()
    r, c, v = _sparse(red["A"])
    dest.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(dest) as tmp, h5py.File(tmp, "w") as h:
        g = h.create_group("A")
        g.attrs["shape"] = red["A"].shape
        g.attrs["description"] = ("state matrix of x' = A x + B u, azimuth-averaged after MBC, as "
                                  "COO (row, col, value); entries below 1e-12 of their row's "
                                  "largest dropped")
        dataset(g, "row", r, units="1", description="row index", **gz)
        dataset(g, "col", c, units="1", description="column index", **gz)
        dataset(g, "value", v, units="SI, per state_names (OpenFAST's units)", description="A[row, col]", **gz)
        units = "OpenFAST's: per state_names, input_names, output_names (rad, m, N, rpm, deg, kN)"
        for k in ("B", "C", "D"):
            dataset(h, k, red[k], units=units, description=f"{k} of the azimuth-averaged MBC model", **gz)
        for k in ("x_op", "u_op", "y_op"):
            dataset(h, k, red[k], units=units, description=f"operating point ({k}), azimuth average", **gz)
        for k in ("state_names", "input_names", "output_names", "input_keys"):
            dataset(h, k, np.array(red[k], dtype=s), units="1", description=f"OpenFAST's {k}", **gz)
        dataset(h, "state_rotating", red["state_rotating"], units="1",
                description="OpenFAST's rotating-frame flag (MBC-transformed here)")
        dataset(h, "state_derivative_order", red["state_derivative_order"], units="1",
                description="OpenFAST's derivative order of each state")
        g = h.create_group("azimuths")
        for k, u in (("azimuth_rad", "rad"), ("rotor_speed_rad_s", "rad/s"), ("time_s", "s")):
            dataset(g, k, red[k], units=u, description=f"per linearization: {k}")
        dataset(g, "x_op_ed", red["x_op_ed"], units="per ElastoDyn state_names",
                description="per linearization: the ElastoDyn states' operating point", **gz)
        for k, val in attrs.items():
            h.attrs[k] = val
        h.attrs["mbc_azimuth_spread"] = red["mbc_azimuth_spread"]
        h.attrs["wave_input_note"] = (
            "input_keys 'wave_elevation' is OpenFAST's column 'HD Extended input: propagation "
            "direction': OpenFAST 4.1.2 writes the state-space wave excitation's B there "
            "(HydroDyn.f90 HD_JacobianPInput, dXdu(:, n_du_extend)); the 'wave elevation at "
            "platform ref point' column is zero")
    _add_modes(dest)
    return dest.stat().st_size


def _add_modes(dest: Path) -> None:
    """Decompose the written A once and store its ElastoDyn-dominated modes (tests read them
    instead of decomposing a 1020-state matrix each time; they check them against A)."""
    import h5py

    from fowtfd.studies.openfast_linear import (  # lazy: benchmark script, repo on sys.path
        load_reference,
        openfast_modes,
        write_modes,
    )

    modes = openfast_modes(load_reference(dest), recompute=True)
    with h5py.File(dest, "a") as h:
        if "modes" in h:
            del h["modes"]
        write_modes(h.create_group("modes"), modes)


def settling(outb: Path, rev_s: float) -> dict:
    """Means and standard deviations over the last ``rev_s`` seconds and the 30 s before of a few
    channels of the run's ``.outb``: how settled the linearization's operating point is."""
    from weio.fast_output_file import FASTOutputFile

    if not outb.exists():  # a run stopped after its linearizations (lin16) wrote no .outb
        return {}
    fo = FASTOutputFile(str(outb))
    df = fo.data
    t = df.iloc[:, 0].to_numpy(float)
    out = {}
    for n in ("RotSpeed", "BldPitch1", "GenTq", "PtfmSurge", "PtfmHeave", "PtfmPitch", "TTDspFA"):
        if n not in fo.channels:
            continue
        y = df[n].to_numpy(float) if n in df else df.iloc[:, fo.channels.index(n)].to_numpy(float)
        last = t >= t[-1] - rev_s
        prev = (t >= t[-1] - rev_s - 30.0) & ~last
        out[n] = {"mean_last_rev": round(float(y[last].mean()), 5),
                  "std_last_rev": round(float(y[last].std()), 5),
                  "mean_30s_before": round(float(y[prev].mean()), 5),
                  "unit": fo.units[fo.channels.index(n)].strip("()")}
    return out


def reference_attrs(case: LinCase, res: dict, ic, opts) -> dict:
    """Provenance and settings of one reference file (HDF5 root attributes)."""
    return {
        "case": json.dumps(dataclasses.asdict(case)), "wind_speed_m_s": case.wind,
        "rigid": case.rigid, "variant": case.variant or ("rigid" if case.rigid else "deck"),
        "openfast_version": rr.OPENFAST_VERSION,
        "openfast_commit": rr.OPENFAST_COMMIT,
        "deck_source": f"NREL/ROSCO {rr.ROSCO_COMMIT}: Examples/Test_Cases/IEA-15-240-RWT/"
                       "IEA-15-240-RWT-UMaineSemi (+ ../IEA-15-240-RWT), keys edited by "
                       "benchmarks/openfast/linearize_runs.py (reference_runs.prepare, then "
                       "lin_edits)",
        "deck_edits": json.dumps([[m, k, v if isinstance(v, (int, float, bool)) else str(v)]
                                  for m, k, v in res["edits"]]),
        "initial_platform": json.dumps({"surge_m": ic[0], "heave_m": ic[1], "pitch_deg": ic[2]}),
        "initial_blade_pitch_deg": TRIM[case.wind][0] if case.trim else
        rr.initial_pitch(Path(opts.deck).parent, case.wind),
        "lin_times_s": json.dumps(case.lin_times()),
        "mbc": "multi-blade coordinates (Bir 2008, NREL/CP-500-42553): fowtfd.linearize.mbc, "
               "then the mean over the azimuths",
        "settling": json.dumps(res.get("settling", {})),
        "wall_time_openfast_s": round(res["wall"], 1),
        "blas": os.environ.get("LD_LIBRARY_PATH", "system") + " (glue-code LAPACK only)",
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "reader": "weio 2.0.0 FASTLinearizationFile",
    }


def update_manifest(out: Path, name: str, entry: dict) -> Path:
    """Add/replace ``name`` in ``out/manifest.json``."""
    path = out / "manifest.json"
    man = json.loads(path.read_text()) if path.exists() else {"cases": {}}
    man["description"] = ("OpenFAST 4.1.2 linearizations of the IEA 15 MW / VolturnUS-S deck made by "
                          "benchmarks/openfast/linearize_runs.py; see docs/openfast_linearization.md")
    man["cases"][name] = entry
    man["cases"] = dict(sorted(man["cases"].items()))
    man["total_size_bytes"] = sum(c["size_bytes"] for c in man["cases"].values())
    path.write_text(json.dumps(man, indent=1) + "\n")
    return path


def do_case(case: LinCase, opts) -> dict:
    """Run (unless ``--reduce-only``), reduce, write ``lin_<name>.h5``; returns the manifest entry."""
    ic = case.initial()
    work = Path(opts.work) / case.name
    if opts.reduce_only:
        fst = work / Path(opts.deck).name / rr.FST
        prev = json.loads((work / "run.json").read_text())
        res = {"fst": fst, "wall": prev["wall"], "edits": prev["edits"],
               "lins": sorted(fst.parent.glob(fst.stem + ".*.lin"),
                              key=lambda p: int(p.suffixes[-2][1:]))}
    else:
        res = run(case, opts, ic)
        (work / "run.json").write_text(json.dumps(
            {"wall": res["wall"], "edits": [[m, k, v if isinstance(v, (int, float, bool)) else
                                             str(v)] for m, k, v in res["edits"]]}))
    res["settling"] = settling(res["fst"].with_suffix(".outb"), 60.0 / case.rotor_rpm())
    red = reduce_lins(res["lins"])
    dest = Path(opts.out) / f"{case.name.replace('lin', 'lin_', 1)}.h5"
    size = write_reference(red, dest, reference_attrs(case, res, ic, opts))
    return {"file": dest.name, "wind_speed_m_s": case.wind, "rigid": case.rigid,
            "variant": case.variant or ("rigid" if case.rigid else "deck"),
            "n_states": int(red["A"].shape[0]), "n_lin": len(res["lins"]),
            "tmax_s": case.tmax, "wall_time_openfast_s": round(res["wall"], 1),
            "size_bytes": size, "rotor_speed_rpm": round(float(np.mean(
                red["rotor_speed_rad_s"])) * 30 / math.pi, 4)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--cases", nargs="+", default=[])
    ap.add_argument("--tmax", type=float, default=None, help="override TMax (a try)")
    ap.add_argument("--nlin", type=int, default=None, help="override NLinTimes (a try)")
    ap.add_argument("--deck", default=str(rr.DEFAULT_DECK))
    ap.add_argument("--discon", default=None)
    ap.add_argument("--tools", default=str(rr.TOOLS))
    ap.add_argument("--work", default=str(DEFAULT_WORK))
    ap.add_argument("--out", default=str(OUT_DIR))
    ap.add_argument("--commit", action="store_true", help="git-commit each reference file")
    ap.add_argument("--reduce-only", action="store_true", help="only read the run directories' "
                    ".lin files again and rewrite the references")
    ap.add_argument("--blas", default=str(DEFAULT_BLAS), help="folder with libblas.so.3 and "
                    "liblapack.so.3 for OpenFAST (default %(default)s; '' for the system's)")
    opts = ap.parse_args(argv)
    if opts.list:
        for c in CASES.values():
            print(f"{c.name:12s} U {c.wind:5g} m/s rigid {c.rigid!s:5s} TMax {c.tmax:g} s "
                  f"NLinTimes {c.nlin} at {c.lin_times()[0]:.2f}..{c.lin_times()[-1]:.2f} s")
        return 0
    opts.discon = str(rr.find_discon(opts.discon))
    if opts.blas and Path(opts.blas).is_dir():  # inherited by the OpenFAST subprocess only
        os.environ["LD_LIBRARY_PATH"] = opts.blas
        os.environ["OPENBLAS_NUM_THREADS"] = "1"
    failed = 0
    for name in opts.cases:
        case = CASES[name]
        if opts.tmax or opts.nlin:
            case = dataclasses.replace(case, tmax=opts.tmax or case.tmax, nlin=opts.nlin or case.nlin)
        t = datetime.datetime.now(datetime.UTC).strftime("%H:%M:%S")
        print(f"[{t}] {case.name}: OpenFAST TMax {case.tmax:g} s, {case.nlin} linearizations",
              file=sys.stderr, flush=True)
        try:
            entry = do_case(case, opts)
        except Exception as exc:  # noqa: BLE001  (report, keep going with the next case)
            failed += 1
            print(f"{case.name}: FAILED: {exc}", file=sys.stderr, flush=True)
            continue
        t = datetime.datetime.now(datetime.UTC).strftime("%H:%M:%S")
        print(f"[{t}] {case.name}: {entry}", file=sys.stderr, flush=True)
        if opts.tmax or opts.nlin:
            continue
        man = update_manifest(Path(opts.out), case.name, entry)
        if opts.commit:
            paths = [Path(opts.out) / entry["file"], man]
            subprocess.run(["git", "-C", str(REPO), "add", "--", *map(str, paths)], check=True)
            subprocess.run(["git", "-C", str(REPO), "commit", "-q", "-m",
                            (f"OpenFAST linearization {case.name} ({case.wind:g} m/s"
                            f"{', rigid' if case.rigid else ''}): {entry['n_states']} states, "
                            f"{entry['n_lin']} azimuths, {entry['size_bytes'] / 1e3:.0f} kB, "
                            f"{entry['wall_time_openfast_s']:.0f} s wall"), "--",
                            *map(str, paths)], check=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
