"""What ``fowtfd detect`` writes for a set of logs: ``detect.h5`` (per log the statistic, the
residuals, the wind estimate and the alarms, every dataset with its units), ``detect.json`` (the
summary printed with ``--json``) and a figure per log; each file written whole or not at all."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..io import atomic_path, dataset, provenance
from ..plots.detect import detection_figure

__all__ = ["write_detection"]


def _group_name(i: int, path) -> str:
    return f"log{i:03d}_{Path(path).stem}"


def write_detection(out_dir, det, results, *, plot: bool = True) -> dict:
    """Write the detection of ``results`` (``[(log, run_detector(...)), ...]``) to ``out_dir``;
    returns the summary (also ``out_dir/detect.json``)."""
    import h5py  # lazy: start-up time

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    kind = det.settings.kind
    stat_units = "nats" if kind == "cusum" else "1"
    rows = []
    with atomic_path(out / "detect.h5") as tmp, h5py.File(tmp, "w") as f:
        f.attrs.update(provenance())
        f.attrs["detector"] = json.dumps(det.to_dict())
        for i, (g, r) in enumerate(results):
            name = _group_name(i, g.path)
            grp = f.create_group(name)
            grp.attrs["log"] = str(g.path)
            grp.attrs["alarms"] = json.dumps(r["alarms"])
            dataset(grp, "time", r["time"], units="s", description="the log's clock, resampled "
                    "to the observer's step")
            dataset(grp, "statistic", r["statistic"], units=stat_units,
                    description="the CUSUM g of the whitened residual" if kind == "cusum"
                    else "the paper's Mahalanobis distance of the residual")
            if r["d2"] is not None:
                dataset(grp, "d2", r["d2"], units="1", description="normalised innovation "
                        "squared z^T S^-1 z of " + ", ".join(det.observer.statistic_outputs)
                        + " (NaN in the warm-up)")
            dataset(grp, "z", r["z"], units="rad/s, m, rad",
                    description="innovations y - y_hat of " + ", ".join(
                        det.observer.output_names))
            dataset(grp, "wind_hat", r["wind_hat"], units="m/s",
                    description="the observer's rotor-effective wind")
            png = None
            if plot:
                png = out / f"{name}.png"
                detection_figure(png, time=r["time"], statistic=r["statistic"],
                                 threshold=det.threshold, d2=r["d2"], wind_hat=r["wind_hat"],
                                 wind=r["run"].signals.get("wind"), alarms=r["alarms"],
                                 p=len(det.observer.statistic_outputs), title=str(g.path),
                                 statistic_label="CUSUM g [nats]" if kind == "cusum"
                                 else "Mahalanobis d [-]")
            rows.append({"path": str(g.path), "group": name, "alarms": r["alarms"],
                         "first_alarm_s": r["first_alarm_s"],
                         "nis_mean": r["nis_mean"],
                         "max_statistic": float(np.max(r["statistic"], initial=0.0)),
                         "seconds": float(r["time"][-1] - r["time"][0]),
                         "outside_envelope": r["outside_envelope"],
                         "figure": str(png) if png else None})
    summary = {"detector": det.to_dict(), "threshold": det.threshold, "kind": kind,
               "logs": rows, "h5": str(out / "detect.h5")}
    with atomic_path(out / "detect.json") as tmp:
        Path(tmp).write_text(json.dumps(summary, indent=1, default=_json) + "\n")
    return summary


def _json(x):
    if isinstance(x, np.generic):
        return x.item()
    raise TypeError(type(x).__name__)
