"""The 0.044 Hz oscillation of ``fowtfd tune``'s DISCON.IN in OpenFAST at 12 m/s (issue 30):
which loop oscillates and why fowtfd's plant does not show it; prints one JSON object
(docs/tune.md, "The 12 m/s oscillation in OpenFAST"; docs/results/oscillation_12_openfast.json).

1. ``runs`` (committed data only): the tuned run ``h12_s1_tuned`` against the deck's ``h12_s1``
   (tests/data/openfast/*.h5, the same TurbSim box and sea): the Welch peak in 0.005-0.2 Hz, the
   band 0.035-0.055 Hz's amplitude and each channel's phase against the platform pitch rate at
   the peak (cross-spectrum), after ``--skip`` s.
2. ``rosco`` (with ``--run-dir``, the run folder OpenFAST wrote, outside the repository, e.g.
   ``/work/of_runs/cases/h12_s1_tuned``; ``--deck-run-dir`` a deck run at 12 m/s, e.g.
   ``/work/of_runs/cases/h12_s2``: h12_s1's folder is gone): ROSCO's own signals from its
   ``.RO.dbg2`` (every 2nd 0.025 s row): the floating feedback ``Fl_PitCom`` against the PI's
   command, the time at the minimum pitch, the scheduled ``Kp_Float`` and the estimated wind.
3. ``linear`` (with ``--config``, a configuration of the VolturnUS-S deck: ``fowtfd import openfast
   tests/data/iea15mw_v4/IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi.fst --out CFG
   --identify``): fowtfd's controller (the deck's and the tuned DISCON.IN's gains,
   :func:`fowtfd.control.tune.deck_design`) linearized and closed around (a) fowtfd's linear plant
   and (b) OpenFAST 4.1.2's own linearization (tests/data/openfast/lin/, quasi-steady aerodynamics:
   ``DBEMT_Mod 0``, ``UA_Mod 0``) with all its DOFs, with rigid tower and blades (``_rigid``),
   with rigid blades (``_noblade``) or tower (``_notower``); per floating gain the closed-loop
   modes of 0.015-0.12 Hz with rotor-speed or platform-pitch participation (the pitch-loop mode
   and the platform-pitch mode).  OpenFAST's rotor speed is its generator DOF's rate (direct
   drive), the floating feedback's measurement its platform pitch rate; the controller is
   linearized at OpenFAST's operating point.

    PYTHONPATH=. python benchmarks/openfast/oscillation_12.py [--config CFG/fowtfd.toml]
        [--run-dir /work/of_runs/cases/h12_s1_tuned] [--deck-run-dir /work/of_runs/cases/h12_s2]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from pathlib import Path

import h5py
import numpy as np
from scipy import signal

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "openfast"
DECK_DISCON = (ROOT / "tests" / "data" / "iea15mw_v4" / "IEA-15-240-RWT-UMaineSemi"
               / "IEA-15-240-RWT-UMaineSemi_DISCON.IN")
TUNED_DISCON = DATA / "tuned" / "IEA-15-240-RWT-UMaineSemi_DISCON.IN"
BAND_HZ = (0.035, 0.055)
FS = 20.0                        # Hz: the committed runs' and the thinned debug log's rate
CHANNELS = ("RotSpeed", "BldPitch1", "GenTq", "PtfmPitch", "PtfmSurge", "RtVAvgxh")


def _welch(x, nper):
    return signal.welch(x - x.mean(), fs=FS, nperseg=nper)


def spectra(t, chans: dict, ref: np.ndarray, skip: float) -> dict:
    """Per channel: std, Welch peak in 0.005-0.2 Hz, the band's rms and the phase and gain
    against ``ref`` (the platform pitch rate) at the band's largest ``ref`` power."""
    k = t >= skip
    r = ref[k] - ref[k].mean()
    f, prr = _welch(r, 4000)
    band = (f >= BAND_HZ[0]) & (f <= BAND_HZ[1])
    i = int(np.flatnonzero(band)[np.argmax(prr[band])])
    out = {"reference_peak_hz": float(f[i])}
    for name, x in chans.items():
        x = x[k] - x[k].mean()
        fw, p = _welch(x, 8000)
        m = (fw > 0.005) & (fw < 0.2)
        _, pxy = signal.csd(r, x, fs=FS, nperseg=4000)
        _, pxx = _welch(x, 4000)
        inb = (fw >= BAND_HZ[0]) & (fw <= BAND_HZ[1])
        out[name] = {"std": float(x.std()), "peak_hz": float(fw[m][np.argmax(p[m])]),
                     "band_rms": float(np.sqrt(p[inb].sum() * (fw[1] - fw[0]))),
                     "phase_vs_pitch_rate_deg": float(np.degrees(np.angle(pxy[i]))),
                     "gain_vs_pitch_rate": float(np.sqrt(pxx[i] / prr[i])),   # units of x per rate
                     "coherence": float(abs(pxy[i]) ** 2 / max(pxx[i] * prr[i], 1e-300))}
    return out


def runs(skip: float) -> dict:
    out = {}
    for case in ("h12_s1", "h12_s1_tuned"):
        with h5py.File(DATA / f"{case}.h5", "r") as h:
            t = h["time"][:].astype(float)
            c = {n: h["channels"][n][:].astype(float) for n in CHANNELS + ("PtfmRVyt",)}
        k = t >= skip
        out[case] = {"mean_rotor_speed_rpm": float(c["RotSpeed"][k].mean()),
                     "mean_pitch_deg": float(c["BldPitch1"][k].mean()),
                     "min_pitch_deg": float(c["BldPitch1"][k].min()),
                     **spectra(t, {n: c[n] for n in CHANNELS}, c["PtfmRVyt"], skip)}
    return out


def read_dbg2(path: Path, cols: tuple[str, ...]) -> dict:
    """Columns of ROSCO's ``.RO.dbg2`` (first occurrence of each name), every 2nd row (20 Hz)."""
    import pandas as pd  # lazy: only this part needs it

    with open(path) as f:
        f.readline()
        names = f.readline().split()
    idx = {}
    for i, n in enumerate(names):
        idx.setdefault(n, i)
    use = sorted(idx[c] for c in cols)
    df = pd.read_csv(path, sep=r"\s+", skiprows=3, header=None, usecols=use, engine="c")
    df.columns = [names[i] for i in use]
    return {c: df[c].to_numpy()[::2] for c in cols}


ROSCO = ("Time", "PC_PitComT", "PC_MinPit", "Fl_PitCom", "Kp_Float", "WE_Vw_F", "GenSpeedF",
         "GenTq", "PtfmRVY", "BlPitch", "SS_DelOmegaF", "VS_RefSpd")


def rosco(run_dir: Path, skip: float) -> dict:
    """ROSCO's signals of one run (module docstring, part 2)."""
    path = next((run_dir / "IEA-15-240-RWT-UMaineSemi").glob("*.RO.dbg2"))
    d = read_dbg2(path, ROSCO)
    t = d["Time"]
    k = t >= skip
    rest = d["PC_PitComT"] - d["Fl_PitCom"]   # the command less the feedback (the PI's, clipped)
    out = {"run": run_dir.name,
           "std_rad": {c: float(d[c][k].std()) for c in ("Fl_PitCom", "PC_PitComT", "BlPitch")},
           "command_less_floating_std_rad": float(rest[k].std()),
           "at_min_pitch_fraction": float(np.mean(d["PC_PitComT"][k] - d["PC_MinPit"][k] < 1e-4)),
           "Kp_Float_s": {"mean": float(d["Kp_Float"][k].mean()),
                          "min": float(d["Kp_Float"][k].min()),
                          "max": float(d["Kp_Float"][k].max())},
           "WE_Vw_F_m_s": {"mean": float(d["WE_Vw_F"][k].mean()),
                           "std": float(d["WE_Vw_F"][k].std())}}
    out["spectra"] = spectra(t, {c: d[c] for c in ("Fl_PitCom", "PC_PitComT", "GenSpeedF",
                                                    "GenTq", "WE_Vw_F", "Kp_Float",
                                                    "PC_MinPit", "SS_DelOmegaF")},
                             d["PtfmRVY"], skip)
    # the oscillation's envelope per 100 s against the gain ROSCO scheduled then
    b, a = signal.butter(2, BAND_HZ, btype="band", fs=FS)
    env = np.abs(signal.hilbert(signal.filtfilt(b, a, d["GenSpeedF"] - d["GenSpeedF"].mean())))
    out["per_100_s"] = [{"t0_s": s, "speed_band_amplitude_rad_s": float(env[(t >= s) & (t < s + 100)].mean()),
                         "Kp_Float_mean_s": float(d["Kp_Float"][(t >= s) & (t < s + 100)].mean()),
                         "WE_Vw_F_mean_m_s": float(d["WE_Vw_F"][(t >= s) & (t < s + 100)].mean())}
                        for s in range(0, int(t[-1]) - 99, 100)]
    return out


LIN_FILES = (("lin_12", 12.0), ("lin_12_rigid", 12.0), ("lin_16", 16.0),
             ("lin_16_noblade", 16.0), ("lin_16_notower", 16.0), ("lin_16_rigid", 16.0))
GAINS_S = (0.0, 9.1984, 14.0, 16.0, 20.0, 26.0, 32.0, 39.0)   # -Fl_Kp; 9.1984 the deck's


def _modes(A, groups: dict, fmin=0.015, fmax=0.12) -> list[dict]:
    """Oscillatory modes of ``A`` in ``[fmin, fmax]`` Hz with at least 0.1 participation
    ``|v w|`` (normalised per mode) in the rotor speed or the platform pitch, damping < 0.99."""
    lam, V = np.linalg.eig(A)
    W = np.linalg.inv(V).T
    P = np.abs(V * W)
    P = P / P.sum(0)
    out = []
    for k, lk in enumerate(lam):
        f = abs(lk) / (2 * math.pi)
        if lk.imag <= 0 or not fmin <= f <= fmax:
            continue
        share = {g: float(P[i, k].sum()) for g, i in groups.items()}
        z = float(-lk.real / abs(lk))
        if z < 0.99 and (share["rotor"] >= 0.1 or share["platform_pitch"] >= 0.1):
            out.append({"frequency_hz": float(f), "damping_ratio": z,
                        "participation": {g: round(v, 3) for g, v in share.items()}})
    return sorted(out, key=lambda m: m["frequency_hz"])


def _closed(Ap, Bb, Bq, i_om, i_rate, d, op):
    """fowtfd's controller ``d`` (linearized at ``op``) closed around a plant ``(Ap, [Bb Bq])``
    measured at its states ``i_om`` (rotor speed) and ``i_rate`` (platform pitch rate)."""
    from fowtfd.control.plant import controller_linear

    Ac, Bc, Cc, Dc = controller_linear(d, op)
    n = Ap.shape[0]
    S = np.zeros((3, n))
    S[0, i_om], S[2, i_rate] = 1.0, 1.0
    Bpq = np.hstack([Bb, Bq])
    return np.block([[Ap + Bpq @ Dc @ S, Bpq @ Cc], [Bc @ S, Ac]]), n


def mode_shape(r, d, op, i_om, i_rate, i_pitch, near_hz: float) -> dict:
    """The closed-loop mode of ``d`` around OpenFAST's ``r`` nearest ``near_hz`` (an oscillatory
    one): rotor speed, platform pitch and the floating feedback's pitch command ``k_f v``
    (:mod:`fowtfd.models.rotor.controller`: ``v = y_l - h`` through the tower-top notch) as
    gain and phase against the platform pitch rate, as the run's cross-spectra are."""
    Bb = r.B[:, [r.input_keys.index("blade_pitch")]]
    Bq = r.B[:, [r.input_keys.index("generator_torque")]]
    A, n = _closed(r.A, Bb, Bq, i_om, i_rate, d, op)
    lam, V = np.linalg.eig(A)
    k = int(np.argmin(np.where(lam.imag > 0, np.abs(np.abs(lam) / (2 * math.pi) - near_hz), np.inf)))
    v, xc = V[:, k], V[n:, k]
    g = d.floating_gain_s[0]
    fl = xc[5] - xc[7]
    for j, (wn, bn, bd) in enumerate(zip(d.floating_notch_rad_s, d.floating_notch_beta_num,
                                         d.floating_notch_beta_den)):
        fl = fl + 2 * (bn - bd) * wn * xc[9 + 2 * j]

    def rel(x):
        q = x / v[i_rate]
        return {"gain": float(abs(q)), "phase_deg": float(np.degrees(np.angle(q)))}
    return {"frequency_hz": float(abs(lam[k]) / (2 * math.pi)),
            "damping_ratio": float(-lam[k].real / abs(lam[k])), "rotor_speed": rel(v[i_om]),
            "platform_pitch": rel(v[i_pitch]), "floating_command": rel(g * fl)}


def linear(config_path: Path) -> dict:
    """Part 3 of the module docstring."""
    from fowtfd.config import load_config
    from fowtfd.control.floating import design_with
    from fowtfd.control.plant import (
        PITCH_RATE_STATE,
        PITCH_STATE,
        design_of,
        operating_models,
    )
    from fowtfd.control.tune import deck_design
    from fowtfd.importers.deck import read_discon
    from fowtfd.studies.openfast_linear import load_reference, openfast_rotor_state

    cfg = load_config(config_path)
    d0 = design_of(cfg)
    deck, _ = deck_design(d0, read_discon(DECK_DISCON))
    tuned, _ = deck_design(d0, read_discon(TUNED_DISCON))
    models = {m.wind_m_s: m for m in operating_models(cfg, [12.0, 16.0], drag_points=0)}
    out = {"config": str(config_path), "gains_s": list(GAINS_S), "plants": {}}
    for u, m in models.items():
        groups = {"rotor": [0], "platform_pitch": [PITCH_RATE_STATE, PITCH_STATE]}
        rows = {}
        for pi_name, pi in (("tuned_pi", tuned), ("deck_pi", deck)):
            for g in GAINS_S:
                d = design_with(pi, floating=((u,), (g,)))
                A, _ = _closed(m.lin.A, m.lin.B[:, [0]], m.lin.B[:, [2]], 0, PITCH_RATE_STATE, d, m)
                rows[f"{pi_name} {g:g}"] = _modes(A, groups)
        out["plants"][f"fowtfd_{u:g}"] = rows
    for name, u in LIN_FILES:
        r = load_reference(DATA / "lin" / f"{name}.h5")
        def si(key, names=r.state_names):
            return next(i for i, s in enumerate(names) if key in s)
        i_om = si("First time derivative of Variable speed generator DOF")
        i_rate = si("First time derivative of Platform pitch tilt rotation DOF")
        groups = {"rotor": [i_om], "platform_pitch": [i_rate, si("Platform pitch tilt rotation DOF (")],
                  "blade_flap": [i for i, s in enumerate(r.state_names) if "flapwise" in s]}
        om, pitch, torque = openfast_rotor_state(r)
        op = dataclasses.replace(models[u], omega_rad_s=om, pitch_rad=pitch, torque_hss_Nm=torque)
        Bb = r.B[:, [r.input_keys.index("blade_pitch")]]
        Bq = r.B[:, [r.input_keys.index("generator_torque")]]
        rows = {}
        pis = (("tuned_pi", tuned), ("deck_pi", deck)) if name == "lin_12" else (("tuned_pi", tuned),)
        gains = GAINS_S if name in ("lin_12", "lin_16") else (9.1984, 16.0, 26.0, 39.0)
        for pi_name, pi in pis:
            for g in gains:
                A, _ = _closed(r.A, Bb, Bq, i_om, i_rate, design_with(pi, floating=((u,), (g,))), op)
                rows[f"{pi_name} {g:g}"] = _modes(A, groups)
        out["plants"][name] = rows
        if name == "lin_12":
            out["lin_12_mode_shape_tuned_26s"] = mode_shape(
                r, design_with(tuned, floating=((u,), (26.0,))), op, i_om, i_rate,
                si("Platform pitch tilt rotation DOF ("), 0.066)
        print(f"[oscillation_12] {name} done", file=sys.stderr, flush=True)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--skip", type=float, default=200.0, help="transient left out [s]")
    ap.add_argument("--run-dir", type=Path, help="the tuned run's OpenFAST folder (part 2)")
    ap.add_argument("--deck-run-dir", type=Path, help="a deck run's folder at 12 m/s (part 2)")
    ap.add_argument("--config", type=Path, help="fowtfd.toml of the imported deck (part 3)")
    a = ap.parse_args(argv)
    out = {"band_hz": list(BAND_HZ), "skip_s": a.skip, "runs": runs(a.skip)}
    if a.run_dir:
        out["rosco_tuned"] = rosco(a.run_dir, a.skip)
    if a.deck_run_dir:
        out["rosco_deck"] = rosco(a.deck_run_dir, a.skip)
    if a.config:
        out["linear"] = linear(a.config)
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
