"""Free decay of a platform mode in the nonlinear plant: quasi-static catenary against MoorDyn.

A floating platform's natural periods are usually quoted from free-decay simulations (OpenFAST
with MoorDyn, for the VolturnUS-S report).  fowtfd's ``fowtfd platform`` gives them from the
linear model (added mass at each mode's frequency, the catenary's stiffness at the neutral pose);
this example measures them the way the reports do: the parked turbine in still water and still
air, the platform released from an offset, the period taken between upward zero crossings about
the final mean.  It runs the quasi-static plant and, if the ``moordyn`` extra is installed, the
MoorDyn plant, whose lumped-mass lines add their inertia and drag.

Run::

    .venv/bin/python examples/free_decay.py --config DIR/fowtfd.toml --dof surge --offset 5

(the built-in TripleSpar without ``--config``); prints one JSON object: per plant the periods of
the cycles [s], their mean, and the wall time.
"""

import argparse
import json
import sys
import time

import numpy as np

from fowtfd.config import load_config
from fowtfd.models.simulate import Plant
from fowtfd.models.steady import steady_state

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def periods(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Periods between upward zero crossings of ``y`` about its mean over the second half."""
    y = y - np.mean(y[len(y) // 2:])
    z = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    tz = t[z] - y[z] * (t[z + 1] - t[z]) / (y[z + 1] - y[z])
    return np.diff(tz)


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", help="fowtfd.toml (default: the built-in DTU 10 MW TripleSpar)")
    ap.add_argument("--dof", choices=DOFS, default="surge")
    ap.add_argument("--offset", type=float, default=5.0,
                    help="initial offset [m, or deg for roll, pitch, yaw] (5)")
    ap.add_argument("--duration", type=float, default=1200.0, help="run length [s] (1200)")
    ap.add_argument("--quasi-static-only", action="store_true", help="skip the MoorDyn plant")
    a = ap.parse_args(argv)
    cfg = load_config(a.config)
    plants = [("quasi-static", Plant)]
    if not a.quasi_static_only:
        try:
            from fowtfd.models.simulate_moordyn import MoorDynPlant
            plants.append(("moordyn", MoorDynPlant))
        except ImportError as exc:
            print(f"free_decay: MoorDyn plant skipped ({exc})", file=sys.stderr)
    k = DOFS.index(a.dof)
    out = {"config": a.config or "built-in", "dof": a.dof, "offset": a.offset,
           "duration_s": a.duration}
    for name, cls in plants:
        t0 = time.perf_counter()
        plant = cls(cfg, aerodynamics=False, closed_loop=False)
        x0 = steady_state(plant.model, None).x.copy()
        i = plant.model.state_names.index(a.dof)
        x0[i] += a.offset if k < 3 else np.radians(a.offset)
        res = plant.run(wind=0.0, duration_s=a.duration, hs=0.0, x0=x0)
        p = periods(res.time, res.outputs[a.dof])
        out[name] = {"status": res.status, "periods_s": [round(float(v), 3) for v in p],
                     "mean_period_s": float(np.mean(p)) if len(p) else None,
                     "wall_s": round(time.perf_counter() - t0, 1)}
    print(json.dumps(out))
    return out


if __name__ == "__main__":
    main()
