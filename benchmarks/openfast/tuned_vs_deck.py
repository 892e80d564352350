"""Issue 30 item 4 in OpenFAST: ``fowtfd tune``'s DISCON.IN against the deck's own ROSCO tuning
on the same turbulent fields and seas (the committed runs ``h<U>_s1_tuned`` and ``h<U>_s1``,
made by reference_runs.py; tests/data/openfast/tuned/README.md); prints one JSON object.

Per wind, after the start-up transient (``--skip``, default 200 s): the std of rotor speed,
electrical power, platform pitch and the tower-base fore-aft moment (``TwrBsMyt``), the blade
pitch travel (the integral of ``|d BldPitch1 / dt|``) and the largest rotor speed; tuned / deck
ratios, and the issue's targets (rotor-speed std and platform-pitch std no larger, pitch travel
at most 10 % more).

    python benchmarks/openfast/tuned_vs_deck.py [--data tests/data/openfast] [--skip 200]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "openfast"


def metrics(path: Path, skip: float) -> dict:
    """The run's statistics after ``skip`` seconds (module docstring), in SI units."""
    with h5py.File(path, "r") as h:
        t = h["time"][:].astype(float)
        c = {k: h["channels"][k][:].astype(float)
             for k in ("RotSpeed", "GenPwr", "PtfmPitch", "BldPitch1", "TwrBsMyt")}
    k = t >= skip
    pitch = np.radians(c["BldPitch1"][k])
    return {"rotor_speed_std_rpm": float(c["RotSpeed"][k].std()),
            "rotor_speed_max_rpm": float(c["RotSpeed"][k].max()),
            "power_std_MW": float(c["GenPwr"][k].std() / 1e3),
            "platform_pitch_std_deg": float(c["PtfmPitch"][k].std()),
            "pitch_travel_deg": float(np.degrees(np.abs(np.diff(pitch)).sum())),
            "tower_base_fa_moment_std_MNm": float(c["TwrBsMyt"][k].std() / 1e3),
            "seconds": float(t[k][-1] - t[k][0])}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", default=str(DATA), help="folder of the runs (default %(default)s)")
    ap.add_argument("--skip", type=float, default=200.0, help="transient left out [s]")
    a = ap.parse_args(argv)
    data = Path(a.data)
    rows = []
    for tuned in sorted(data.glob("h*_s1_tuned.h5")):
        deck = data / tuned.name.replace("_tuned", "")
        if not deck.exists():
            continue
        mt, md = metrics(tuned, a.skip), metrics(deck, a.skip)
        ratio = {k: mt[k] / md[k] for k in mt if k != "seconds"}
        rows.append({"case": tuned.stem, "wind_m_s": float(tuned.stem.split("_")[0][1:]),
                     "tuned": mt, "deck": md, "ratio": ratio,
                     "met": {"rotor_speed_std": ratio["rotor_speed_std_rpm"] <= 1.0,
                             "platform_pitch_std": ratio["platform_pitch_std_deg"] <= 1.0,
                             "pitch_travel": ratio["pitch_travel_deg"] <= 1.10}})
    if not rows:
        raise SystemExit(f"no h*_s1_tuned.h5 with its h*_s1.h5 in {data}")
    rows.sort(key=lambda r: r["wind_m_s"])
    print(json.dumps({"skip_s": a.skip, "winds": rows,
                      "all_met": all(all(r["met"].values()) for r in rows)}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
