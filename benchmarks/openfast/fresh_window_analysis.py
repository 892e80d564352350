"""Why the fresh held-out hours false-alarm (docs/detect.md): the two CUSUM excursions of
h24_s9 (near 928 s) and h20_s9 (near 1483 s), taken apart.

What it measures, per run, in the excursion window (from the last time the CUSUM was zero before
its peak to the peak) against the run's whole evaluated span:

1. **Which innovation grows the CUSUM.**  ``z`` of every output divided by its run standard
   deviation; the window's mean and mean square of that, and each output's exact share of the
   window's summed ``d2_emp = z^T Sigma^-1 z`` with ``Sigma`` the run's empirical innovation
   covariance (the terms ``z_i (Sigma^-1 z)_i`` sum to ``d2_emp``; the detector's own ``S`` is
   the observer's, not stored in detect.h5, so the run's covariance stands in for it).
2. **What the observer was fed.**  The observer's inputs are the *logged* blade pitch and
   generator torque (fowtfd.runs.recorded ``_DIRECT``; ScheduledObserver.run passes ``U[k, 0]``
   and ``U[k, 1]`` to the structural model): fowtfd's controller model is not in the loop, so
   its share of the innovation is zero by construction; the script reports the logged pitch,
   its rate against ROSCO's ``PC_MaxRat``, the torque, the rotor speed.
3. **Which ROSCO branches were active** (optional, ``--run-dir``: ROSCO's ``RO.dbg2`` of the run,
   outside the repository; never read at test time): the fraction of samples with the pitch
   command at the minimum-pitch (peak-shaving) limit, the set-point smoother's shift, the
   torque-controller state, the floating feedback's pitch, in the window and over the run.
4. **Which part of OpenFAST makes the band that grows** (committed attribution runs: the same
   field with the blades and/or the tower rigid).
5. **The wind the observer estimated** against the box's rotor-effective wind
   (tests/data/openfast/rews/, shifted by its ``taylor_shift_s``), when that file exists.

Run::

    python benchmarks/openfast/fresh_window_analysis.py \
        --detect /work/scratch/fresh/r2b/detect_cusum/detect.h5 \
        --run-dir h24_s9=/work/of_runs/cases/h24_s9/IEA-15-240-RWT-UMaineSemi \
        --run-dir h20_s9=/work/of_runs/cases/h20_s9/IEA-15-240-RWT-UMaineSemi

It prints one JSON object.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
from scipy.signal import butter, sosfiltfilt, welch

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "openfast"
OUTPUTS = ("rotor_speed", "surge", "sway", "heave", "roll", "pitch", "yaw")
#: ROSCO's PC_MaxRat of the deck's DISCON.IN [rad/s] (IEA-15-240-RWT-UMaineSemi_DISCON.IN)
PC_MAX_RAT = 0.0349
#: ROSCO's PC_RefSpd / VS_RefSpd (same DISCON.IN) [rad/s], rated 7.56 rpm
RATED_RAD_S = 0.79168
#: frequency bands of the rotor-speed innovation [Hz] (Nyquist 5 Hz at the observer's 0.1 s)
BANDS = ((0.0, 0.5), (0.5, 1.5), (1.5, 3.0), (3.0, 5.0))
#: RO.dbg2 columns read (1-based in the file's header; names as ROSCO writes them)
DBG_COLS = ("BlPitch", "PC_RefSpd", "PC_RefSpd_SS", "VS_RefSpd", "GenTq", "PC_MinPit",
            "PC_PitComT", "PC_State", "PitCom", "PitComAct", "SS_DelOmegaF", "VS_State",
            "WE_Vw", "PS_Min_Pitch", "Fl_PitCom", "RotSpeedF")


def window(g: np.ndarray, t: np.ndarray) -> tuple[int, int]:
    """(start, peak) indices of the largest CUSUM excursion: the peak and the last zero before."""
    k = int(np.nanargmax(g))
    zeros = np.nonzero(~(g[:k] > 0))[0]
    return (int(zeros[-1]) + 1 if len(zeros) else 0), k


def innovation_shares(z: np.ndarray, d2: np.ndarray, a: int, b: int) -> dict:
    ok = np.isfinite(d2) & np.all(np.isfinite(z), axis=1)
    zr = z[ok]
    sd = zr.std(axis=0)
    Si = np.linalg.inv(np.cov(zr.T))
    zw = z[a:b + 1][ok[a:b + 1]]
    terms = zw * (zw @ Si)                       # z_i (Sigma^-1 z)_i: sums to d2_emp
    share = terms.sum(axis=0) / terms.sum()
    n = zw / sd
    excess = (n ** 2).mean(axis=0) - 1.0         # over the run's mean square (1 by construction)
    return {name: {"window_mean_sigma": round(float(n[:, j].mean()), 3),
                   "window_ms_sigma2": round(float((n[:, j] ** 2).mean()), 3),
                   "share_of_window_d2_emp": round(float(share[j]), 3),
                   "share_of_window_excess": round(float(excess[j] / excess.sum()), 3)}
            for j, name in enumerate(OUTPUTS)} | {
        "window_mean_d2_detector": round(float(np.nanmean(d2[a:b + 1])), 2),
        "run_mean_d2_detector": round(float(np.nanmean(d2)), 2),
        "window_mean_d2_emp": round(float(terms.sum(axis=1).mean()), 2)}


def rotor_band(t: np.ndarray, z: np.ndarray, d2: np.ndarray, a: int, b: int, run: str) -> dict:
    """The rotor-speed innovation split into bands (zero-phase 4th-order Butterworth over the
    whole run): each band's share of the run's variance, and the window's mean square of the
    band over the run's whole-innovation variance (these add up to the window's mean square in
    run-sigma^2, up to the bands' overlap); and the peak of the logged rotor speed's spectrum."""
    ok = np.isfinite(d2) & np.isfinite(z[:, 0])
    fs = 1.0 / float(np.median(np.diff(t)))
    x = np.zeros(len(t))
    x[ok] = z[ok, 0] - z[ok, 0].mean()
    var = x[ok].var()
    out = {}
    for lo, up in BANDS:
        if lo == 0.0:
            sos = butter(4, up, "lowpass", fs=fs, output="sos")
        elif up >= fs / 2:
            sos = butter(4, lo, "highpass", fs=fs, output="sos")
        else:
            sos = butter(4, (lo, up), "bandpass", fs=fs, output="sos")
        y = sosfiltfilt(sos, x)
        out[f"{lo}-{up} Hz"] = {
            "run_share": round(float(y[ok].var() / var), 3),
            "window_ms_over_run_var": round(float((y[a:b + 1] ** 2).mean() / var), 3)}
    with h5py.File(DATA / f"{run}.h5") as f:
        tl, rs = f["time"][:], f["channels"]["RotSpeed"][:].astype(float)
    sel = tl >= 200.0
    fl, Pl = welch(rs[sel] - rs[sel].mean(), fs=1.0 / float(tl[1] - tl[0]), nperseg=2048)
    hi = (fl > 1.0) & (fl < 4.0)
    out["logged_rotor_speed_peak_1_4_Hz"] = round(float(fl[hi][np.argmax(Pl[hi])]), 3)
    y = sosfiltfilt(butter(4, (1.5, 3.0), "bandpass", fs=1.0 / float(tl[1] - tl[0]),
                           output="sos"), rs - rs[sel].mean())
    w = (tl >= t[a]) & (tl <= t[b])
    out["logged_rotor_speed_1.5-3_Hz_window_ms_over_run_var"] = round(float(
        (y[w] ** 2).mean() / y[sel].var()), 2)
    return out


def blade_attribution() -> dict:
    """The logged rotor speed's 1.5-3 Hz std [rpm] in committed OpenFAST runs with and without
    ElastoDyn's flexibility (same fields; benchmarks/openfast/reference_runs.py's attribution
    variants): which part of OpenFAST makes that band."""
    out = {}
    for run in ("h16_s1", "h16_s1_rigid", "st16", "st16_noblade", "st16_notower", "st16_rigid"):
        with h5py.File(DATA / f"{run}.h5") as f:
            tl, rs = f["time"][:], f["channels"]["RotSpeed"][:].astype(float)
        sel = tl >= max(200.0, tl[-1] / 3)
        y = sosfiltfilt(butter(4, (1.5, 3.0), "bandpass", fs=1.0 / float(tl[1] - tl[0]),
                               output="sos"), rs - rs[sel].mean())
        out[run] = round(float(y[sel].std()), 5)
    return out


def logged(run: str, t0: float, t1: float) -> dict:
    with h5py.File(DATA / f"{run}.h5") as f:
        t = f["time"][:]
        c = {k: f["channels"][k][:].astype(float) for k in
             ("BldPitch1", "GenTq", "RotSpeed", "PtfmYaw", "Wind1VelX", "Wind1VelY", "RtVAvgxh")}
    rate = np.gradient(np.radians(c["BldPitch1"]), t)
    w = (t >= t0) & (t <= t1)
    run_span = t >= 200.0
    wdir = np.degrees(np.arctan2(c["Wind1VelY"], c["Wind1VelX"]))

    def stats(m):
        return {"rotor_speed_max_rpm": round(float(c["RotSpeed"][m].max()), 3),
                "pitch_deg_range": [round(float(c["BldPitch1"][m].min()), 2),
                                    round(float(c["BldPitch1"][m].max()), 2)],
                "pitch_rate_at_PC_MaxRat_frac": round(float(
                    np.mean(np.abs(rate[m]) > 0.95 * PC_MAX_RAT)), 4),
                "gen_torque_kNm_range": [round(float(c["GenTq"][m].min()), 1),
                                         round(float(c["GenTq"][m].max()), 1)],
                "yaw_minus_wind_dir_deg_max_abs": round(float(
                    np.abs(c["PtfmYaw"][m] - wdir[m]).max()), 2),
                "RtVAvgxh_mean_m_s": round(float(c["RtVAvgxh"][m].mean()), 2)}
    return {"window": stats(w), "run": stats(run_span)}


def rosco(run_dir: Path, t0: float, t1: float) -> dict:
    dbg = next(run_dir.glob("*.RO.dbg2"))
    with open(dbg) as f:
        f.readline()
        names = f.readline().split()
    idx = [0] + [names.index(n) for n in DBG_COLS]
    a = pd.read_csv(dbg, sep=r"\s+", skiprows=3, header=None, usecols=idx).to_numpy()[:, np.argsort(np.argsort(idx))]
    t, cols = a[:, 0], {n: a[:, i + 1] for i, n in enumerate(DBG_COLS)}
    w, r = (t >= t0) & (t <= t1), t >= 200.0
    at_min = np.abs(cols["PitCom"] - cols["PC_MinPit"]) < 1e-4
    ps_binds = cols["PS_Min_Pitch"] > 1e-4

    def stats(m):
        return {"pitch_command_at_min_pitch_frac": round(float(at_min[m].mean()), 4),
                "PS_Min_Pitch_deg_max": round(float(np.degrees(cols["PS_Min_Pitch"][m]).max()), 3),
                "PS_active_frac": round(float(ps_binds[m].mean()), 4),
                "PitCom_minus_PitComAct_deg_max_abs": round(float(np.degrees(
                    np.abs(cols["PitCom"][m] - cols["PitComAct"][m])).max()), 3),
                "SS_DelOmegaF_rad_s_range": [round(float(cols["SS_DelOmegaF"][m].min()), 4),
                                             round(float(cols["SS_DelOmegaF"][m].max()), 4)],
                "PC_RefSpd_SS_rad_s_range": [round(float(cols["PC_RefSpd_SS"][m].min()), 4),
                                             round(float(cols["PC_RefSpd_SS"][m].max()), 4)],
                "VS_State_values": sorted({int(v) for v in cols["VS_State"][m]}),
                "GenTq_Nm_range": [round(float(cols["GenTq"][m].min())),
                                   round(float(cols["GenTq"][m].max()))],
                "Fl_PitCom_deg_range": [round(float(np.degrees(cols["Fl_PitCom"][m]).min()), 2),
                                        round(float(np.degrees(cols["Fl_PitCom"][m]).max()), 2)],
                "WE_Vw_m_s_mean": round(float(cols["WE_Vw"][m].mean()), 2)}
    return {"window": stats(w), "run": stats(r)}


def wind_error(run: str, t: np.ndarray, wind_hat: np.ndarray, a: int, b: int) -> dict | None:
    with h5py.File(DATA / f"{run}.h5") as f:
        case = json.loads(f.attrs["case"])
    box = DATA / "rews" / f"U{int(case['wind'])}_S{case['ts_seed']}_T{int(case['duration'])}.h5"
    if not box.exists():
        return None
    with h5py.File(box) as f:
        rews = np.interp(t + float(f.attrs["taylor_shift_s"]), f["time"][:], f["rews"][:])
    e = wind_hat - rews
    ok = np.isfinite(e) & (t >= 200.0)
    return {"run_bias_m_s": round(float(e[ok].mean()), 3), "run_std_m_s": round(float(e[ok].std()), 3),
            "window_mean_m_s": round(float(e[a:b + 1].mean()), 3),
            "window_rews_max_m_s": round(float(rews[a:b + 1].max()), 2)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--detect", required=True, type=Path, help="detect.h5 of `fowtfd detect`")
    ap.add_argument("--run-dir", action="append", default=[], help="RUN=DIR of the RO.dbg2")
    args = ap.parse_args(argv)
    dirs = dict(s.split("=", 1) for s in args.run_dir)
    out = {}
    with h5py.File(args.detect) as f:
        for grp in f:
            run = grp.split("_", 1)[1]
            if run not in ("h24_s9", "h20_s9"):
                continue
            g, t = f[grp]["statistic"][:], f[grp]["time"][:]
            z, d2, wh = f[grp]["z"][:], f[grp]["d2"][:], f[grp]["wind_hat"][:]
            a, b = window(g, t)
            res = {"window_s": [round(float(t[a]), 1), round(float(t[b]), 1)],
                   "cusum_peak": round(float(g[b]), 2),
                   "innovations": innovation_shares(z, d2, a, b),
                   "rotor_speed_innovation_bands": rotor_band(t, z, d2, a, b, run),
                   "logged": logged(run, t[a], t[b]),
                   "wind_hat_minus_rews": wind_error(run, t, wh, a, b)}
            if run in dirs:
                res["rosco"] = rosco(Path(dirs[run]), t[a], t[b])
            out[run] = res
    out["rotor_speed_1.5-3_Hz_std_rpm_by_openfast_variant"] = blade_attribution()
    json.dump(out, sys.stdout, indent=1)
    print()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
