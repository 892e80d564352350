"""A subset of a site study's healthy test runs as a campaign of its own, with a given threshold:
the runs of the 100-hour sample that alarmed before (issue 28), re-run with the new settings.

The plan is the study's own (:func:`fowtfd.studies.site.site_designs` of the settings: the same
conditions and seeds as ``fowtfd study site --hours H``); the healthy runs kept are those at a
grid wind of at most ``--max-wind`` or with Hs of at least ``--min-hs`` (``--complement``:
the others).  Writes ``OUT/design.toml``;
run it with ``fowtfd campaign run OUT/design.toml --out OUT/runs``.

    python benchmarks/site_subset.py OUT --hours 100 --threshold 26.74 --max-wind 5 --min-hs 4 \\
        --schedule-min 4 --hs-bin 2
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from fowtfd.config import load_config
from fowtfd.studies.settings import SiteSettings
from fowtfd.studies.site import _design_text, site_designs


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out")
    p.add_argument("--hours", type=float, default=100.0)
    p.add_argument("--threshold", type=float, required=True)
    p.add_argument("--max-wind", type=float, default=5.0)
    p.add_argument("--min-hs", type=float, default=4.0)
    p.add_argument("--schedule-min", type=float, default=8.0)
    p.add_argument("--hs-bin", type=float, default=0.0)
    p.add_argument("--complement", action="store_true", help="the other healthy runs instead")
    a = p.parse_args()
    st = SiteSettings(detector="scheduled", excitation="sea", calibration_samples=45,
                      fault_samples=0, schedule_min_m_s=a.schedule_min, hs_bin_m=a.hs_bin,
                      healthy_samples=math.ceil(round(a.hours / (800 / 3600), 9)))
    plan = site_designs(load_config(), st)
    rows = [c["row"] for c in plan["healthy"]
            if (c["row"]["wind_m_s"] <= a.max_wind or c["row"]["hs_m"] >= a.min_hs)
            != a.complement]
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "design.toml").write_text(_design_text("site-subset", st, rows, a.threshold))
    print(f"{len(rows)} of {len(plan['healthy'])} healthy runs -> {out / 'design.toml'}")


if __name__ == "__main__":
    main()
