"""``fowtfd tune``: the pitch, torque and floating-feedback gains designed on the configuration's
exact linear models over the wind range, their closed-loop checks, and the export to ROSCO's
DISCON.IN and fowtfd's TOML.  The library: :mod:`fowtfd.control` (docs/tune.md)."""

from __future__ import annotations

import json
from pathlib import Path

from ..config import load_config
from ..errors import InputError
from .common import add_common, check_input, check_output, log, values
from .linearize import model_sources

__all__ = ["add_parser", "run"]

_FLAGS = {  # setting -> (flag, help); defaults and units from TuneSettings
    "wind_min_m_s": ("--wind-min", "lowest wind of the grid (at least the cut-in)"),
    "wind_step_m_s": ("--wind-step", "step of the wind grid up to the cut-out"),
    "pitch_natural_frequency_rad_s": ("--omega-pc", ("pitch loop's natural frequency; 0: the "
                                                     "configuration's")),
    "pitch_damping_ratio": ("--zeta-pc", "pitch loop's damping ratio; 0: the configuration's"),
    "pitch_plant": ("--pitch-plant", ("the pitch PI's rotor model: fowtfd's linearization, or "
                                      "ROSCO's from the DISCON.IN's Cp table (its gains)")),
    "torque_natural_frequency_rad_s": ("--omega-vs", "torque PI's natural frequency"),
    "torque_damping_ratio": ("--zeta-vs", "torque PI's damping ratio"),
    "platform_damping_target": ("--platform-damping", ("platform-pitch damping the floating "
                                                       "gain is chosen for")),
    "floating_gain_max_s": ("--floating-gain-max", "largest floating gain searched"),
    "floating_gain_points": ("--floating-gain-points", "points of the floating-gain search"),
    "drag_points": ("--drag-points", "winds of the stochastic drag damping (0: every wind)"),
    "damping_target": ("--damping-target", "damping every closed-loop mode should reach"),
    "disk_margin_target": ("--disk-margin-target", "disk margin the pitch loop should reach"),
    "min_mode_frequency_Hz": ("--min-mode-frequency", "modes below it are not checked"),
    "proof_seeds": ("--proof-seeds", "--proof: turbulent runs a wind"),
    "proof_duration_s": ("--proof-duration", "--proof: length of each run"),
    "proof_transient_s": ("--proof-transient", "--proof: start of each run left out"),
    "proof_turbulence_class": ("--proof-turbulence", "--proof: IEC turbulence class"),
}


def add_parser(sub) -> None:
    from ..config.schema import specs  # lazy: start-up time
    from ..control.settings import TuneSettings  # lazy: start-up time

    p = sub.add_parser(
        "tune", help="design the controller's gains on the exact linear models; check; export",
        description="Design the pitch PI gain schedule (pole placement on the exact rotor "
        "linearization, ROSCO's convention), the below-rated torque controller and the floating "
        "feedback gain (on the coupled closed loop, for a platform-pitch damping target) over "
        "the wind range; check closed-loop poles, margins, disk margin, sensitivity peak, the "
        "Nyquist criterion and the non-minimum-phase zero at every wind; write OUT/DISCON.IN "
        "(the deck's, tuned keys replaced, with a diff), OUT/fowtfd.toml, OUT/tune.json and "
        "figures. See docs/tune.md.")
    p.add_argument("--out", default="results/tune", help="output folder (default results/tune)")
    p.add_argument("--discon", metavar="DISCON.IN",
                   help="the deck's ROSCO DISCON.IN to compare with and export into (default: "
                        "the one an imported configuration's import.json names)")
    model_sources(p)
    p.add_argument("--no-floating", action="store_true",
                   help="keep the configuration's floating feedback gain")
    p.add_argument("--rosco-no-fit", action="store_true",
                   help="each wind's own rotor model, not ROSCO's straight-line fit over wind")
    p.add_argument("--no-plot", action="store_true", help="no figures")
    p.add_argument("--proof", action="store_true",
                   help="also run the tuned controller and the deck's DISCON.IN tuning on "
                        "fowtfd's plant in the same turbulent runs (needs a DISCON.IN)")
    p.add_argument("--proof-winds", type=values, default=None, metavar="SPEC",
                   help="--proof: mean winds, START:STOP:STEP or a,b,c (default 12:24:2)")
    fields = {f.name: (f, spec) for f, spec in specs(TuneSettings)}
    for name, (flag, text) in _FLAGS.items():
        f, spec = fields[name]
        unit = f" {spec.unit}" if spec.unit not in ("", "-") else ""
        kind = {"choices": spec.choices} if spec.choices else {"type": type(f.default)}
        p.add_argument(flag, dest=name, default=f.default, **kind,
                       help=f"{text} (default {f.default}{unit})")
    add_common(p)
    p.set_defaults(func=run)


def _discon_path(args, cfg) -> Path | None:
    """``--discon``, else the DISCON.IN the configuration's import.json names, else none."""
    if args.discon:
        check_input(args.discon, "--discon")
        return Path(args.discon)
    if cfg.source == "built-in default":
        return None
    info = Path(cfg.source).parent / "import.json"
    if not info.exists():
        return None
    try:
        name = json.loads(info.read_text()).get("files_read", {}).get("DISCON")
    except json.JSONDecodeError:
        return None
    return Path(name) if name and Path(name).exists() else None


def _summary(res, files: dict) -> dict:
    """The command's JSON: the key numbers, the targets, the files (the whole in tune.json)."""
    out = res.to_dict()
    t = out["targets"]
    brief = {k: v for k, v in t.items() if k not in ("modes_below_target",)}
    brief["modes_below_target"] = len(t["modes_below_target"])
    brief["modes_below_target_moved_by_controller"] = [
        f for f in t["modes_below_target"] if not f["plant_mode_unmoved_by_controller"]]
    return {"winds_m_s": out["winds_m_s"], "pitch": out["pitch"], "torque": {
                k: v for k, v in out["torque"].items() if not k.endswith("_schedule")},
            "floating": out["floating"], "targets": brief,
            "baselines": {k: {kk: vv for kk, vv in v["targets"].items()
                              if kk != "modes_below_target"}
                          for k, v in out["baselines"].items()},
            "disk_margin": {c["wind_m_s"]: c["disk_margin"] for c in out["checks"]
                            if c["disk_margin"] is not None},
            "seconds": out["seconds"], **files}


def run(args) -> dict:
    from ..control.discon_export import (  # lazy: start-up time
        export_discon,
        export_toml,
    )
    from ..control.settings import TuneSettings  # lazy: start-up time
    from ..control.tune import tune  # lazy: start-up time
    from ..identify import load_identification  # lazy: start-up time
    from ..importers.deck import read_discon  # lazy: start-up time
    from ..io import atomic_path  # lazy: start-up time
    from ..models.hydro.database import (  # lazy: start-up time
        database_for,
        load_database,
    )

    cfg = load_config(args.config)
    check_input(args.hydro, "--hydro")
    check_input(args.ident, "--ident")
    out = Path(args.out)
    check_output(out, directory=True)
    extra = {"proof_winds": tuple(args.proof_winds)} if args.proof_winds else {}
    settings = TuneSettings(**{k: getattr(args, k) for k in _FLAGS}, **extra,
                            floating=not args.no_floating,
                            rosco_linear_fit=not args.rosco_no_fit)
    db = load_database(args.hydro) if args.hydro else database_for(cfg)
    ident = None if args.ident is None else load_identification(args.ident, db)
    dpath = _discon_path(args, cfg)
    if args.proof and dpath is None:
        raise InputError("--proof", True, "a DISCON.IN to compare with (--discon, or an "
                         "imported configuration's)")
    discon = read_discon(dpath) if dpath is not None else None
    res = tune(cfg, settings, ident=ident, db=db, discon=discon, progress=log.info)
    files = {"toml": export_toml(cfg, out / "fowtfd.toml", res,
                                 "fowtfd tune (docs/tune.md): " + (
                                     "exported with DISCON.IN" if discon else "designed"))}
    if discon is not None:
        files["discon"] = export_discon(dpath, out / "DISCON.IN", res)
    else:
        log.info("[tune] no DISCON.IN (--discon): only fowtfd's TOML is written")
    full = res.to_dict()
    if args.proof:
        from ..control.proof import time_domain_proof  # lazy: start-up time
        log.info(f"[tune] the proof: {len(settings.proof_winds)} winds x "
                 f"{settings.proof_seeds} turbulent runs, tuned and the deck's")
        s = settings
        full["proof"] = time_domain_proof(
            cfg, res, discon, s.proof_winds, seeds=tuple(range(1, s.proof_seeds + 1)),
            duration_s=s.proof_duration_s, transient_s=s.proof_transient_s,
            turbulence_class=s.proof_turbulence_class)
    with atomic_path(out / "tune.json") as tmp:
        tmp.write_text(json.dumps(full, indent=1))
    files["json"] = str(out / "tune.json")
    if not args.no_plot:
        from ..plots.tune import plot_all  # lazy: start-up time (matplotlib)
        files["figures"] = plot_all(full, res.curves, out / "tune")
    summary = _summary(res, files)
    if "proof" in full:
        summary["proof"] = full["proof"]
    return summary
