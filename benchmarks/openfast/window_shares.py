"""Where a healthy log's CUSUM peak comes from: each output's innovation in the window (the CUSUM's
last zero before its peak, to the peak) against its run variance, split by frequency band, and the
CUSUM the platform outputs alone would give (their marginal chi-square, normalised by the run's
empirical covariance).  Reads the ``detect.h5`` a ``fowtfd detect`` run writes; prints one JSON
object.  Used for docs/detect.md, "The rotor-speed low-pass, then the platform statistic":

    python benchmarks/openfast/window_shares.py DETECT_H5 [--logs h24_s9,h16_s8] [--r 2]
"""

from __future__ import annotations

import argparse
import json
import sys

import h5py
import numpy as np
from scipy.signal import butter, sosfiltfilt

from fowtfd.fd.cusum import cusum

BANDS = ((0.001, 0.05), (0.05, 0.3), (0.3, 1.5), (1.5, 4.9))     # Hz, below the 5 Hz Nyquist


def shares(grp, names, ratio: float) -> dict:
    t, g, z, d2 = (grp[k][:] for k in ("time", "statistic", "z", "d2"))
    ok = np.isfinite(d2)
    kp = int(np.nanargmax(g))
    k0 = kp
    while k0 > 0 and g[k0 - 1] > 0:
        k0 -= 1
    sd = np.std(z[ok], 0)
    win = slice(k0, kp + 1)
    zz = np.where(ok[:, None], z, 0.0)
    bands = {}
    for lo, hi in BANDS:
        b = sosfiltfilt(butter(4, (lo, hi), "bandpass", fs=1.0 / (t[1] - t[0]), output="sos"),
                        zz, axis=0)
        bands[f"{lo:g}-{hi:g} Hz"] = {n: {"run": float(np.var(b[ok, i]) / sd[i] ** 2),
                                          "window": float(np.mean(b[win, i] ** 2) / sd[i] ** 2)}
                                      for i, n in enumerate(names)}
    plat = [i for i, n in enumerate(names) if n != "rotor_speed"]
    zs = zz[:, plat]
    si = np.linalg.inv(np.cov(zs[ok].T))
    m = np.einsum("ij,jk,ik->i", zs, si, zs)
    return {"peak": float(g[kp]), "peak_time_s": float(t[kp]),
            "window_s": [float(t[k0]), float(t[kp])],
            "window_over_run_variance": {n: float(np.mean((z[win, i] / sd[i]) ** 2))
                                         for i, n in enumerate(names)},
            "bands": bands,
            "platform_only_cusum_max": float(cusum(m[ok], len(plat), ratio).max())}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("detect_h5")
    ap.add_argument("--logs", default=None, help="comma-separated parts of the log names")
    ap.add_argument("--r", type=float, default=2.0, help="the CUSUM's variance ratio")
    a = ap.parse_args(argv)
    out = {}
    with h5py.File(a.detect_h5, "r") as f:
        for key in f:
            grp = f[key]
            if a.logs and not any(s in key for s in a.logs.split(",")):
                continue
            desc = grp["z"].attrs["description"]
            names = [s.strip() for s in desc.split(" of ", 1)[1].split(",")]
            out[key] = shares(grp, names, a.r)
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
