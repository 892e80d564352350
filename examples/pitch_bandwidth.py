"""How the platform-pitch mode's damping depends on the pitch controller's bandwidth.

A floating turbine's blade-pitch loop must stay slower than the platform-pitch mode, or it damps
that mode negatively (Larsen & Hanson 2007).  This study linearizes the closed-loop model (the
baseline controller's states included) across the above-rated wind speeds for a few pitch-loop
natural frequencies and prints the damping ratio of the platform-pitch mode.

Run: ``.venv/bin/python examples/pitch_bandwidth.py`` (a few seconds; prints one JSON object).
"""

import dataclasses
import json

import numpy as np

import fowtfd

BANDWIDTHS_RAD_S = (0.10, 0.15, 0.25, 0.40)
WINDS_M_S = np.arange(13.0, 25.0, 2.0)


def platform_pitch_damping(lin):
    """Damping ratio of the mode named 'pitch' nearest the platform-pitch frequency."""
    modes = [m for m in lin.modes() if m["name"] == "pitch"]
    best = min(modes, key=lambda m: abs(m["frequency_hz"] - 0.039))
    return best["damping_ratio"], best["frequency_hz"]


def main():
    base = fowtfd.load_config()
    table = {}
    for wn in BANDWIDTHS_RAD_S:
        cfg = dataclasses.replace(base, controller=dataclasses.replace(
            base.controller, pitch_natural_frequency_rad_s=wn))
        rows = []
        for u in WINDS_M_S:
            lin = fowtfd.linear_model(cfg, float(u), closed_loop=True)
            zeta, f = platform_pitch_damping(lin)
            rows.append({"wind_m_s": float(u), "damping_ratio": zeta, "frequency_hz": f})
        table[f"{wn:.2f}"] = rows
    print(json.dumps({"study": "platform-pitch damping vs pitch-loop natural frequency",
                      "pitch_loop_rad_s": list(BANDWIDTHS_RAD_S), "results": table}))
    return table


if __name__ == "__main__":
    main()
