"""``fowtfd study paper``: the paper's case study end to end."""

from __future__ import annotations

from ...config import load_config
from ...studies.settings import PaperSettings
from ..common import check_output
from .options import add_study_options, settings_from

_HELP = ("The paper's case study end to end (identification, linearization, observer, healthy "
         "calibration runs, the healthy test run and the fault runs of the paper's Table 2, "
         "detection) into OUT (default results/paper): results.h5, fig3_linear_vs_plant.png, "
         "fig4_detection.png, summary.md, summary.json. Prints the detection table (the whole "
         "summary with --json).")

#: the settings class: the defaults and units of the options below
SETTINGS = PaperSettings

USED = {
    "out": dict(default="results/paper", help="output directory (results/paper)"),
    "wind": {}, "seed": {}, "lines": {}, "far": {}, "theta": {}, "healthy_runs": {},
    "calibration_runs": {}, "method": {}, "persistence": {}, "no_sensor_noise": {},
    "mooring": {}, "segments": {}, "grounded": {}, "moordyn_dt": {}, "anchor_fault": {},
    "turbulence": {}, "turbulence_seed": {}, "ti": {}, "wind_file": {}, "observer_wind": {},
    "jobs": {}, "scheduler": {}, "no_c_check": {}, "float32": {},
}
HINTS = {"calibration_runs_turb": "--calibration-runs", "winds": "--wind",
         "winds_turb": "--wind"}


def add_parser(sub) -> None:
    p = sub.add_parser("paper", help="the paper's case study (detection of four mooring faults)",
                       description=_HELP)
    add_study_options(p, USED, SETTINGS)


def _text(s: dict) -> str:
    rows = [f"{'case':>4s}  {'line':>4s}  {'fault':9s}  {'theta [m]':>9s}  "
            f"{'detection [s]':>13s}  {'paper [s]':>9s}"]
    for c in s["load_cases"]:
        det = "not detected" if c["detection_time_s"] is None else f"{c['detection_time_s']:.1f}"
        paper = "-" if c["paper_detection_time_s"] is None else f"{c['paper_detection_time_s']:g}"
        rows.append(f"{c['case']!s:>4s}  {c['line']!s:>4s}  {c['fault']!s:9s}  "
                    f"{c['theta_m'] or '-'!s:>9s}  {det:>13s}  {paper:>9s}")
    c_obs = s.get("c_observer")
    return "\n".join([
        f"paper study at {s['wind_speed_m_s']:g} m/s, wave seed {s['seed']}: threshold "
        f"d > {s['threshold']:.3f} ({s['method']}, design false-alarm rate {s['far']:g})",
        *rows,
        f"false alarms in the healthy test run: {s['healthy']['false_alarms']}",
        *([] if c_obs is None else [f"C observer vs Python: max |difference| "
                                    f"{c_obs['max_abs_difference']:.2e}, alarms identical: "
                                    f"{c_obs['alarms_identical']}"]),
        f"{s['seconds']:.1f} s; files: " + ", ".join(s.get("files", []))])


def run(args) -> dict:
    from ...studies.paper import run_paper_study                # lazy: start-up time

    cfg = load_config(args.config)
    check_output(args.out, directory=True)
    s = run_paper_study(cfg, args.out, settings=settings_from(args, USED, SETTINGS))
    if not args.json:
        s["_text"] = _text(s)
    return s
