"""Mooring report: the paper's mooring at rest, its offset-force curves, healthy and faulted.

Produces ``mooring_report.h5`` (layout below) and ``mooring_report.png`` in an output directory,
and returns a JSON-able summary.  This is the main job of ``make study`` until the paper's case
study exists.

HDF5 layout (every dataset has a ``units`` attribute; the file's attributes hold the configuration
as JSON, the fowtfd and CasADi versions and the creation time)::

    /neutral/force_6dof            (6,)      N, N m      healthy, neutral pose
    /neutral/stiffness_6x6         (6, 6)    SI          -dF/dpose
    /neutral/fairlead_tension_N    (n,)      N
    /sweep/surge_m                 (k,)      m           surge offsets of the sweep
    /sweep/<case>/force_6dof       (k, 6)    N, N m      case in healthy, 1_fairlead, 1_anchor_150 ...
    /sweep/<case>/fairlead_tension_N (k, n)  N
    /sweep/<case>/length_on_seabed_m (k, n)  m
    /sweep/<case>/surge_stiffness_N_m (k,)   N/m         K[0, 0] along the sweep
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import h5py
import numpy as np

from ..config import Config
from ..io import atomic_path, dataset, provenance
from ..models.mooring import Fault, FaultKind, MooringSystem
from ..plots.mooring import mooring_report_figure

__all__ = ["PAPER_FAULTS", "run_mooring_report"]

#: The paper's Table 2 fault scenarios, applied from the start (static report).
PAPER_FAULTS = {
    "1_fairlead": Fault(line=1, kind=FaultKind.FAIRLEAD),
    "1_anchor_150m": Fault(line=1, kind=FaultKind.ANCHOR, magnitude_m=150.0),
    "2_fairlead": Fault(line=2, kind=FaultKind.FAIRLEAD),
    "2_anchor_250m": Fault(line=2, kind=FaultKind.ANCHOR, magnitude_m=250.0),
}


def _sweep(ms: MooringSystem, surge: np.ndarray, faults: tuple[Fault, ...]) -> dict:
    n = ms.lines.n_lines
    out = {"force_6dof": np.zeros((len(surge), 6)), "fairlead_tension_N": np.zeros((len(surge), n)),
           "length_on_seabed_m": np.zeros((len(surge), n)), "surge_stiffness_N_m": np.zeros(len(surge))}
    for k, x in enumerate(surge):
        st = ms.evaluate([x, 0, 0, 0, 0, 0], faults)
        out["force_6dof"][k] = st.force_6dof
        out["fairlead_tension_N"][k] = [ln.fairlead_tension_N for ln in st.lines]
        out["length_on_seabed_m"][k] = [ln.length_on_seabed_m for ln in st.lines]
        out["surge_stiffness_N_m"][k] = st.stiffness_6x6[0, 0]
    return out


_NEUTRAL = {
    "force_6dof": {"units": "N, N, N, N m, N m, N m",
                   "description": "mooring force and moment on the platform at the neutral pose "
                                  "(surge..yaw)"},
    "stiffness_6x6": {"units": "SI (N/m, N/rad, N m/m, N m/rad)",
                      "description": "mooring stiffness matrix at the neutral pose (surge..yaw)"},
    "fairlead_tension_N": {"units": "N",
                           "description": "fairlead tension of each line at the neutral pose"}}
_SWEEP = {
    "force_6dof": {"units": "N, N, N, N m, N m, N m",
                   "description": "mooring force and moment on the platform per surge offset "
                                  "(surge..yaw)"},
    "fairlead_tension_N": {"units": "N",
                           "description": "fairlead tension of each line per surge offset"},
    "length_on_seabed_m": {"units": "m",
                           "description": "length of each line resting on the seabed per surge "
                                          "offset"},
    "surge_stiffness_N_m": {"units": "N/m",
                            "description": "surge-surge mooring stiffness per surge offset"}}


def run_mooring_report(config: Config, out_dir: str | Path, *, surge_range_m: float = 40.0,
                       n_points: int = 81, plot: bool = True, log=None) -> dict:
    """Compute the report into ``out_dir``; return a JSON-able summary."""
    log = log or (lambda msg: print(msg, file=sys.stderr))
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ms = MooringSystem(config)
    neutral = ms.evaluate()
    surge = np.linspace(-surge_range_m, surge_range_m, n_points)
    cases = {"healthy": (), **{k: (f,) for k, f in PAPER_FAULTS.items()}}
    sweeps = {}
    for i, (name, faults) in enumerate(cases.items()):
        log(f"[mooring report] sweep {i + 1}/{len(cases)}: {name} ({n_points} poses)")
        sweeps[name] = _sweep(ms, surge, faults)

    h5 = out_dir / "mooring_report.h5"
    with atomic_path(h5) as tmp, h5py.File(tmp, "w") as f:
        f.attrs.update({**provenance(config),
                        "frame": "OpenFAST: x downwind, z up, origin at SWL on the centre line",
                        "dofs": "surge, sway, heave [m], roll, pitch, yaw [rad]"})
        g = f.create_group("neutral")
        for key, val in (("force_6dof", neutral.force_6dof),
                         ("stiffness_6x6", neutral.stiffness_6x6),
                         ("fairlead_tension_N", [ln.fairlead_tension_N for ln in neutral.lines])):
            dataset(g, key, np.asarray(val), **_NEUTRAL[key])
        s = f.create_group("sweep")
        dataset(s, "surge_m", surge, units="m",
                description="platform surge offsets of the sweep (other DOFs zero)")
        for name, data in sweeps.items():
            c = s.create_group(name)
            if name in PAPER_FAULTS:
                c.attrs["fault"] = json.dumps(PAPER_FAULTS[name].to_dict())
            for key, val in data.items():
                dataset(c, key, val, **_SWEEP[key])
    png = out_dir / "mooring_report.png"
    if plot:
        mooring_report_figure(png, surge, sweeps)
    zero = n_points // 2
    summary = {
        "report": "mooring",
        "hdf5": str(h5),
        "figure": str(png) if plot else None,
        "neutral": {"lines": [{k: v for k, v in ln.to_dict().items()} for ln in neutral.lines],
                    "force_6dof": neutral.force_6dof.tolist(),
                    "stiffness_6x6": neutral.stiffness_6x6.tolist()},
        "cases": {name: {"force_6dof_at_neutral": d["force_6dof"][zero].tolist(),
                         "fairlead_tension_N_at_neutral": d["fairlead_tension_N"][zero].tolist(),
                         "surge_stiffness_N_m_at_neutral": float(d["surge_stiffness_N_m"][zero])}
                  for name, d in sweeps.items()},
    }
    log(f"[mooring report] wrote {h5}" + (f" and {png}" if plot else ""))
    return summary
