"""The rotor-effective wind estimate against the true one (issue 30 item 5; docs/tune.md, "The
wind-speed estimate"): bias, error std and lag of an estimate, and fowtfd's wind-estimating
scheduled observer beside ROSCO's extended Kalman filter on the committed OpenFAST runs.

**The metrics** (:func:`estimate_errors`), on the samples where both signals are finite, the
error ``e = estimate - truth``:

* ``bias_m_s`` = mean(e); ``std_m_s`` = std(e) (about its mean); ``rms_m_s``;
* ``lag_s``: the delay of the estimate behind the truth, the peak of the cross-correlation of the
  two de-meaned signals, ``c(L) = sum_k est'(k) truth'(k - L)``, over ``|L| <= max_lag_s``,
  refined between samples by the parabola through the peak and its two neighbours (the
  estimate of a delay of a sampled sinusoid this way is exact to O(dt^2)); positive: the estimate
  comes later; ``peak_correlation`` the normalised peak (1: the estimate is the truth delayed
  and scaled); ``std_lag_removed_m_s`` the error std with the truth delayed by ``lag_s``
  (linear interpolation): what the lag costs.

**The comparison** (:func:`compare_on_openfast`) reads only committed files of ``data_dir``
(``tests/data/openfast``): the true REWS of each run's TurbSim box (``rews/<box>.h5``,
``benchmarks/openfast/rews_from_bts.py``; at the rotor at time ``t`` the box's
``t + taylor_shift_s``, :func:`fowtfd.studies.openfast.rews_file_of`), ROSCO's estimate
(``rosco_we/<case>.h5``, ``benchmarks/openfast/rosco_we_reference.py``: ``WE_Vw`` of the run's
``.RO.dbg``, and the same estimator driven off-line through its library) and fowtfd's
(``fowtfd_we/<case>.h5``, ``benchmarks/openfast/wind_estimate_on_openfast.py``: the
``wind_hat`` of ``fowtfd detect``), on the same 0.1 s clock, from ``start_s`` on.  Per run, per
wind (the runs at one wind pooled: the bias the sample-weighted mean, the std the pooled std
about it, the lag the weighted mean) and over all runs; the target: fowtfd's error std below
ROSCO's.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import h5py
import numpy as np

from ..errors import InputError
from .openfast import rews_file_of

__all__ = [
    "ESTIMATORS",
    "compare_on_openfast",
    "estimate_errors",
    "pool_errors",
    "summary_markdown",
    "true_rews",
]

#: the estimators compared: name -> (folder under data_dir, dataset, what it is)
ESTIMATORS = {
    "fowtfd": ("fowtfd_we", "wind_hat", "fowtfd's scheduled observer (fowtfd detect)"),
    "rosco": ("rosco_we", "we_vw_inloop", "ROSCO 2.10.6 EKF (WE_Mode = 2), in the loop"),
}


def _lag_peak(c: np.ndarray, lags: np.ndarray, dt: float) -> float:
    """The sub-sample lag [s] of the largest ``c``: the vertex of the parabola through it and its
    neighbours (the sample itself at the window's edge)."""
    j = int(np.argmax(c))
    if 0 < j < len(c) - 1:
        a, b, d = c[j - 1], c[j], c[j + 1]
        den = a - 2 * b + d
        off = 0.5 * (a - d) / den if den < 0 else 0.0
        return float((lags[j] + off) * dt)
    return float(lags[j] * dt)


def estimate_errors(truth, estimate, dt: float, *, max_lag_s: float = 10.0) -> dict:
    """Bias, error std, rms and lag of ``estimate`` against ``truth`` (both (N,), m/s, on one
    clock of step ``dt`` [s]); the module's docstring defines them.

    Raises :class:`InputError` for arrays of different shapes, fewer than ``4 max_lag`` finite
    samples, or a constant signal (no lag defined)."""
    x, y = np.asarray(estimate, float), np.asarray(truth, float)
    if x.shape != y.shape or x.ndim != 1:
        raise InputError("estimate", f"shape {x.shape}", f"the truth's shape {y.shape}, 1-D")
    if not (dt > 0 and max_lag_s >= dt):
        raise InputError("max_lag_s", max_lag_s, f"at least the step dt = {dt}")
    ok = np.isfinite(x) & np.isfinite(y)
    nl = round(max_lag_s / dt)
    if ok.sum() < 4 * nl + 4:
        raise InputError("estimate", f"{int(ok.sum())} finite samples",
                         f"at least {4 * nl + 4} (four times the lag window)")
    k = np.flatnonzero(ok)
    x, y = x[k[0]:k[-1] + 1], y[k[0]:k[-1] + 1]
    ok = ok[k[0]:k[-1] + 1]
    e = (x - y)[ok]
    xd = np.where(ok, x - x[ok].mean(), 0.0)
    yd = np.where(ok, y - y[ok].mean(), 0.0)
    sx, sy = math.sqrt(float(xd @ xd)), math.sqrt(float(yd @ yd))
    if sx == 0 or sy == 0:
        raise InputError("estimate", "a constant signal", "signals that vary (a lag needs it)")
    lags = np.arange(-nl, nl + 1)
    n = len(x)
    c = np.array([float(xd[max(L, 0):n + min(L, 0)] @ yd[max(-L, 0):n - max(L, 0)])
                  for L in lags]) / (sx * sy)
    lag = _lag_peak(c, lags, dt)
    t = np.arange(n) * dt
    y_lag = np.interp(t - lag, t, y, left=np.nan, right=np.nan)
    el = (x - y_lag)[ok & np.isfinite(y_lag)]
    return {"n": int(ok.sum()), "bias_m_s": float(e.mean()), "std_m_s": float(e.std()),
            "rms_m_s": float(np.sqrt(np.mean(e ** 2))), "lag_s": lag,
            "peak_correlation": float(c.max()), "std_lag_removed_m_s": float(el.std()),
            "truth_std_m_s": float(y[ok].std()), "estimate_std_m_s": float(x[ok].std())}


def pool_errors(rows: list[dict]) -> dict:
    """Several runs' :func:`estimate_errors` as one: the bias weighted by samples, the std the
    pooled std about that bias (each run's variance plus its bias's spread), the lag weighted."""
    n = np.array([r["n"] for r in rows], float)
    b = np.array([r["bias_m_s"] for r in rows])
    s = np.array([r["std_m_s"] for r in rows])
    w = n / n.sum()
    bias = float(w @ b)
    return {"n": int(n.sum()), "runs": len(rows), "bias_m_s": bias,
            "std_m_s": float(math.sqrt(w @ (s ** 2 + (b - bias) ** 2))),
            "rms_m_s": float(math.sqrt(w @ np.array([r["rms_m_s"] ** 2 for r in rows]))),
            "lag_s": float(w @ np.array([r["lag_s"] for r in rows])),
            "std_lag_removed_m_s": float(math.sqrt(w @ np.array(
                [r["std_lag_removed_m_s"] ** 2 for r in rows])))}


def true_rews(rews_path: Path, t: np.ndarray) -> np.ndarray:
    """The true REWS at the rotor at the run's times ``t`` [s]: the box's ``t + taylor_shift_s``
    (NaN outside the box)."""
    with h5py.File(rews_path, "r") as f:
        tb, r = f["time"][:].astype(float), f["rews"][:].astype(float)
        shift = float(f.attrs["taylor_shift_s"])
    return np.interp(np.asarray(t, float) + shift, tb, r, left=np.nan, right=np.nan)


def _series(path: Path, name: str) -> tuple[np.ndarray, np.ndarray]:
    with h5py.File(path, "r") as f:
        if name not in f:
            raise InputError("wind estimate file", str(path), f"a file with dataset '{name}'")
        return f["time"][:].astype(float), f[name][:].astype(float)


def _case_of(path: Path) -> dict:
    with h5py.File(path, "r") as f:
        return json.loads(f.attrs["case"])


def compare_case(data_dir: Path, name: str, *, start_s: float, dt: float = 0.1,
                 max_lag_s: float = 10.0, keep_series: bool = False) -> dict:
    """Both estimators of run ``name`` against its true REWS from ``start_s`` on."""
    case = _case_of(data_dir / f"{name}.h5")
    rews = rews_file_of(data_dir, case)
    if rews is None:
        raise InputError("case", name, f"a run whose box's REWS is in {data_dir / 'rews'}")
    t_end = min(_series(data_dir / d / f"{name}.h5", ds)[0][-1]
                for d, ds, _ in ESTIMATORS.values())
    t = np.arange(math.ceil(start_s / dt - 1e-9), math.floor(t_end / dt + 1e-9) + 1) * dt
    truth = true_rews(rews, t)
    row = {"case": name, "wind_m_s": float(case["wind"]), "split": case.get("split"),
           "rews_file": rews.name, "from_s": float(t[0]), "to_s": float(t[-1])}
    series = {"time": t, "truth": truth}
    for key, (folder, ds, _) in ESTIMATORS.items():
        te, xe = _series(data_dir / folder / f"{name}.h5", ds)
        x = np.interp(t, te, xe, left=np.nan, right=np.nan)
        row[key] = estimate_errors(truth, x, dt, max_lag_s=max_lag_s)
        series[key] = x
    if keep_series:
        row["series"] = series
    return row


def _available(data_dir: Path) -> list[str]:
    have = [{p.stem for p in (data_dir / d).glob("*.h5")} for d, _, _ in ESTIMATORS.values()]
    return sorted(set.intersection(*have))


def compare_on_openfast(data_dir: str | Path = "tests/data/openfast", *, cases=None,
                        split: str | None = "test", start_s: float = 260.0,
                        max_lag_s: float = 10.0, keep_series: bool = False) -> dict:
    """fowtfd's and ROSCO's REWS estimates against the truth on the committed runs
    (``cases``, default every run with both estimates, of ``split`` unless None).  Returns
    ``{"runs": [...], "per_wind": {wind: {"fowtfd": ..., "rosco": ...}}, "all": ...,
    "target": {...}}``."""
    data_dir = Path(data_dir)
    names = list(cases) if cases else [n for n in _available(data_dir)
                                       if split is None or _case_of(data_dir / f"{n}.h5")
                                       .get("split") == split]
    if not names:
        raise InputError("data_dir", str(data_dir), "runs with both estimates committed "
                         f"({', '.join(d for d, _, _ in ESTIMATORS.values())}/<case>.h5)")
    runs = [compare_case(data_dir, n, start_s=start_s, max_lag_s=max_lag_s,
                         keep_series=keep_series) for n in names]
    winds = sorted({r["wind_m_s"] for r in runs})
    per_wind = {f"{w:g}": {k: pool_errors([r[k] for r in runs if r["wind_m_s"] == w])
                           for k in ESTIMATORS} for w in winds}
    overall = {k: pool_errors([r[k] for r in runs]) for k in ESTIMATORS}
    met_w = {w: v["fowtfd"]["std_m_s"] < v["rosco"]["std_m_s"] for w, v in per_wind.items()}
    target = {"what": "fowtfd's error std below ROSCO's EKF's on the same runs",
              "met_overall": overall["fowtfd"]["std_m_s"] < overall["rosco"]["std_m_s"],
              "met_per_wind": met_w, "met_every_wind": all(met_w.values()),
              "met_every_run": all(r["fowtfd"]["std_m_s"] < r["rosco"]["std_m_s"] for r in runs)}
    return {"data_dir": str(data_dir), "start_s": start_s, "max_lag_s": max_lag_s,
            "estimators": {k: v[2] for k, v in ESTIMATORS.items()}, "runs": runs,
            "per_wind": per_wind, "all": overall, "target": target}


def summary_markdown(s: dict) -> str:
    """The per-wind table of :func:`compare_on_openfast` (fowtfd / ROSCO in each cell)."""
    lines = [("| wind [m/s] | runs | bias [m/s] | error std [m/s] | lag [s] | "
              "std, lag removed [m/s] |"), "| --- | --- | --- | --- | --- | --- |"]
    rows = list(s["per_wind"].items()) + [("all", s["all"])]
    for w, v in rows:
        f, r = v["fowtfd"], v["rosco"]
        lines.append(f"| {w} | {f['runs']} | {f['bias_m_s']:+.3f} / {r['bias_m_s']:+.3f} | "
                     f"{f['std_m_s']:.3f} / {r['std_m_s']:.3f} | {f['lag_s']:.2f} / "
                     f"{r['lag_s']:.2f} | {f['std_lag_removed_m_s']:.3f} / "
                     f"{r['std_lag_removed_m_s']:.3f} |")
    return "\n".join(lines) + "\n"
