"""The healthy runs of a finished ``fowtfd study site --detector scheduled`` study, one line each,
and the innovation's consistency per Hs bin (issue 28: the site's threshold).

For every ok healthy run of its ``calibration/`` and ``test/`` campaigns (the fault runs are left
out): the grid wind, Hs, Tp, wave heading, the largest CUSUM [nats], the alarms, the wind
estimate's error std [m/s] and the normalised innovation squared per output (``scheduled_nis``:
1 for a consistent filter; a row of before this column has none).  Then per Hs bin of
:data:`fowtfd.studies.site_report.HS_BINS_M`: runs, runs alarming, the median and the largest
NIS and CUSUM.  ``--alarming`` lists only the runs above the threshold of ``summary.json``.  ``--thresholds``
(a study with ``--threshold-model strata``): the threshold each model gives on the same
calibration rows (one exponential tail of the base sample, of every row, and the strata) and
the healthy test runs above each (runs whose largest CUSUM exceeds it: each has an alarm).

    python benchmarks/site_runs.py OUT [--alarming] [--thresholds]
"""

from __future__ import annotations

import argparse
import json
from itertools import pairwise
from pathlib import Path

import numpy as np

from fowtfd.studies.campaign import load_results
from fowtfd.studies.settings import SiteSettings
from fowtfd.studies.site_report import HS_BINS_M


def _thresholds(out: Path, frames) -> None:
    import dataclasses

    from fowtfd.config import load_config
    from fowtfd.studies.site import _site, _threshold, operating_share
    summary = json.loads((out / "summary.json").read_text())
    st = SiteSettings(**{k: v for k, v in summary["settings"].items()
                         if k in {f.name for f in dataclasses.fields(SiteSettings)}})
    cal = load_results(out / "calibration")
    cal = cal[cal["status"] == "ok"]
    n0 = st.calibration_samples
    share = operating_share(_site(st), load_config(), st.seed,
                            hs_min_m=st.calibration_tail_hs_m)[1]
    expo = dataclasses.replace(st, threshold_model="exponential", calibration_tail_samples=0)
    test = next(df for df in frames if df["campaign"].iloc[0] == "test")
    for name, c in (("exponential, base sample", _threshold(cal.iloc[:n0], expo)),
                    ("exponential, every row", _threshold(cal, expo)),
                    (f"strata (Hs share >= {st.calibration_tail_hs_m:g} m: {share:.4f})",
                     _threshold(cal, st, share))):
        above = test[test["scheduled_max_nats"] > c.threshold]
        print(f"{name}: {c.threshold:.2f} nats (90 %: {c.threshold_90[0]:.1f}-"
              f"{c.threshold_90[1]:.1f}; calibration max {c.max_healthy:.1f}); healthy test "
              f"runs above it: {len(above)} of {len(test)}")


def _rows(out: Path):
    thr = json.loads((out / "summary.json").read_text())["cusum"]["threshold"] \
        if (out / "summary.json").exists() else None
    frames = []
    for name in ("calibration", "test"):
        if (out / name / "rows").is_dir():
            df = load_results(out / name)
            df = df[(df["status"] == "ok") & (df["fault_kind"].isna() | (df["fault_kind"] == "none"))].copy()
            df["campaign"] = name
            if len(df):
                frames.append(df)
    return frames, thr


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out")
    p.add_argument("--alarming", action="store_true")
    p.add_argument("--thresholds", action="store_true")
    a = p.parse_args()
    frames, thr = _rows(Path(a.out))
    if a.thresholds:
        _thresholds(Path(a.out), frames)
    print(f"threshold {thr} nats")
    for df in frames:
        name = df["campaign"].iloc[0]
        print(f"== {name}: {len(df)} healthy runs")
        print(" wind    Hs    Tp  head    max_nats  alarms  werr    nis")
        for _, r in df.sort_values("hs_m").iterrows():
            if a.alarming and not (thr is not None and r["scheduled_max_nats"] > thr):
                continue
            print(f"{r['wind_m_s']:5g} {r['hs_m']:5.2f} {r['tp_s']:5.1f} "
                  f"{r['wave_heading_deg'] if r['wave_heading_deg'] == r['wave_heading_deg'] else 0:5.0f} "
                  f"{r['scheduled_max_nats']:11.4g} {int(r['false_alarms_before_fault']):6d} "
                  f"{r['scheduled_wind_error_std']:6.2f} {r['scheduled_nis']:6.3f}")
        print(" Hs bin     runs alarming  nis_med nis_max  cusum_med cusum_max")
        for lo, hi in pairwise(HS_BINS_M):
            g = df[(df["hs_m"] >= lo) & (df["hs_m"] < hi)]
            if g.empty:
                continue
            al = int((g["false_alarms_before_fault"] > 0).sum())
            nis = g["scheduled_nis"].to_numpy(float)
            print(f" {lo:4g}-{hi:<4g} {len(g):6d} {al:8d} {np.nanmedian(nis):8.3f} "
                  f"{np.nanmax(nis):7.3f} {g['scheduled_max_nats'].median():10.4g} "
                  f"{g['scheduled_max_nats'].max():9.4g}")


if __name__ == "__main__":
    main()
