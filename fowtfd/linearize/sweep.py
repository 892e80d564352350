"""Linearization sweeps over wind speeds: modes tracked from point to point (figures: fowtfd.plots).

Tracking: the modes of neighbouring wind speeds are paired by the Hungarian assignment
(``scipy.optimize.linear_sum_assignment``) on ``1 - MAC`` of their eigenvectors restricted to the
structural (and controller) states, plus a small penalty on the relative frequency change, so that
crossing modes keep their identity.  Each tracked mode is named by the group that dominates it most
often along the sweep (participation factors, :func:`.model.mode_table`).  The identified
radiation and excitation modes do not depend on the wind and are not tracked.

A point that fails (e.g. an operating point that does not converge) is recorded with its error and
the sweep goes on; the finished points are kept.

Serial on purpose: one point costs ~15 ms (steady state and exact Jacobians of a cached CasADi
Function), less than starting a worker process (``benchmarks/bench_linearize.py``).
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np
from scipy.optimize import linear_sum_assignment

from ..config import Config, load_config
from ..errors import FowtfdError
from ..identify import identification_for
from ..io import atomic_path, dataset, provenance
from ..models.hydro.database import database_for
from .model import (PAPER_OUTPUTS, LinearModel, _write_matrices, _write_names, dominant_groups,
                    linearize)

__all__ = ["SweepResult", "sweep"]


@dataclass
class SweepResult:
    wind_speeds: np.ndarray                 # the points that succeeded
    models: list[LinearModel]
    mode_names: list[str]
    frequency_hz: np.ndarray                # (points, modes)
    damping_ratio: np.ndarray               # (points, modes)
    failures: list[dict] = field(default_factory=list)
    seconds: float = 0.0

    def to_dict(self) -> dict:
        return {"wind_speeds_m_s": self.wind_speeds.tolist(), "points": len(self.models),
                "modes": [{"name": n, "frequency_hz": self.frequency_hz[:, k].tolist(),
                           "damping_ratio": self.damping_ratio[:, k].tolist()}
                          for k, n in enumerate(self.mode_names)],
                "failures": self.failures, "seconds": self.seconds}

    def to_hdf5(self, path: str | Path) -> Path:
        with atomic_path(path) as tmp, h5py.File(tmp, "w") as h:
            dataset(h, "wind_speed", self.wind_speeds, units="m/s",
                    description="mean wind speeds of the points that succeeded")
            g = h.create_group("modes")
            dataset(g, "names", np.array(self.mode_names, dtype=h5py.string_dtype()), units="1",
                    description="names of the tracked modes (their dominant group)")
            dataset(g, "frequency_hz", self.frequency_hz, units="Hz",
                    description="natural frequency of each tracked mode (points, modes)")
            dataset(g, "damping_ratio", self.damping_ratio, units="1",
                    description="damping ratio of each tracked mode (points, modes)")
            pts = h.create_group("points")
            for k, m in enumerate(self.models):
                p = pts.create_group(f"{k:03d}")
                p.attrs["wind_speed_m_s"] = m.wind_speed_m_s
                _write_matrices(p, m)
                p.attrs["operating_point"] = json.dumps(m.operating_point)
            if self.models:
                _write_names(h, self.models[0])
            h.attrs["failures"] = json.dumps(self.failures)
            h.attrs.update(provenance())
        return Path(path)


def _tracked_vectors(model: LinearModel):
    """Eigenvalues (upper half plane, radiation and excitation modes left out), their
    eigenvectors on the structural/controller states (unit norm) and their names."""
    lam, V, names, _ = dominant_groups(model.A, model.blocks, model.state_names)
    sel = [k for k in range(len(lam)) if lam[k].imag >= -1e-12
           and names[k] not in ("radiation", "excitation")]
    vecs = V[:model.blocks["radiation"].start, sel]
    return lam[sel], vecs / np.linalg.norm(vecs, axis=0), [names[k] for k in sel]


def sweep(config: Config | None = None, wind_speeds=(), *, ident=None, db=None,
          closed_loop: bool = False, outputs=PAPER_OUTPUTS, progress: bool = False) -> SweepResult:
    """Linearize at each of ``wind_speeds`` and track the modes (module docstring)."""
    t0 = time.perf_counter()
    config = config if config is not None else load_config()
    db = db if db is not None else database_for(config)
    ident = ident if ident is not None else identification_for(
        db, config.platform.identification_file)
    winds, models, failures = [], [], []
    for k, u in enumerate(np.atleast_1d(np.asarray(wind_speeds, float))):
        try:
            models.append(linearize(config, float(u), ident=ident, db=db,
                                    closed_loop=closed_loop, outputs=tuple(outputs)))
            winds.append(float(u))
        except FowtfdError as exc:
            failures.append({"wind_speed_m_s": float(u), "error": str(exc),
                             "error_type": type(exc).__name__})
        if progress and (k % 10 == 9):
            print(f"  sweep: {k + 1} points", file=sys.stderr, flush=True)
    if not models:
        return SweepResult(np.array([]), [], [], np.zeros((0, 0)), np.zeros((0, 0)), failures,
                           time.perf_counter() - t0)
    lam0, V0, names0 = _tracked_vectors(models[0])
    n = len(lam0)
    freq = np.full((len(models), n), np.nan)
    damp = np.full((len(models), n), np.nan)
    votes = [[nm] for nm in names0]
    prev_lam, prev_V = lam0, V0
    order = np.arange(n)
    for i, m in enumerate(models):
        lam, V, nm = _tracked_vectors(m)
        if i > 0:
            mac = np.abs(prev_V.conj().T @ V) ** 2          # (n_prev, n_new)
            df = np.abs(np.abs(lam)[None] - np.abs(prev_lam)[:, None]) / np.maximum(
                np.abs(prev_lam)[:, None], 1e-6)
            rows, cols = linear_sum_assignment(1 - mac + 0.1 * np.minimum(df, 1.0))
            order = np.full(n, -1)
            order[rows] = cols
        for j in range(n):
            c = order[j]
            if c < 0 or c >= len(lam):
                continue
            wn = abs(lam[c])
            freq[i, j] = wn / (2 * np.pi)
            damp[i, j] = -lam[c].real / wn if wn > 0 else 1.0
            if i > 0:
                votes[j].append(nm[c])
        if i > 0:
            valid = order >= 0
            prev_lam = np.where(valid, lam[np.clip(order, 0, len(lam) - 1)], prev_lam)
            prev_V = np.where(valid[None], V[:, np.clip(order, 0, len(lam) - 1)], prev_V)
    names = []
    for v in votes:
        best = max(set(v), key=v.count)
        k = 2
        base = best
        while best in names:
            best = f"{base}_{k}"
            k += 1
        names.append(best)
    srt = np.argsort(np.nanmedian(freq, axis=0))
    return SweepResult(np.array(winds), models, [names[k] for k in srt], freq[:, srt],
                       damp[:, srt], failures, time.perf_counter() - t0)


def _frequency_response(m, w: np.ndarray, chunk: int = 50) -> np.ndarray:
    """``C (jw I - A)^-1 B + D`` of a linear model at ``w``: (len(w), outputs, inputs), every
    input at once and ``chunk`` frequencies per stacked solve (one solve per frequency and pair
    took the Bode figure of an 8-point VolturnUS-S sweep 10 min on a loaded machine)."""
    n = m.n_states
    out = np.empty((len(w), m.C.shape[0], m.B.shape[1]), complex)
    for s in range(0, len(w), chunk):
        ww = w[s:s + chunk]
        X = np.linalg.solve(1j * ww[:, None, None] * np.eye(n)[None] - m.A[None],
                            np.broadcast_to(m.B, (len(ww),) + m.B.shape))
        out[s:s + chunk] = m.C @ X + m.D
    return out
