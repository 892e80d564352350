"""``fowtfd embedded``: the float32 observer on a Cortex-M4F under QEMU (``make embedded``).

The library functions of :mod:`fowtfd.targets.embedded`.  Exit code 0 if every replay is within
its target with identical alarms, 1 if one is not (the report is printed all the same), 2 on an
error (the toolchain missing).
"""

from __future__ import annotations

from pathlib import Path

from ..errors import FowtfdError
from .common import add_common, check_output, log

_HELP = ("Cross-compile the float32 observer for a Cortex-M4F, replay a fault run on QEMU's "
         "mps2-an386 and compare with the host's float32 build: the paper's observer on a "
         "paper-study run, the turbulence study's scheduled observer on a turbulent run, or "
         "both. Needs gcc-arm-none-eabi, libnewlib-arm-none-eabi and qemu-system-arm. Exit code "
         "1 if a replay is off its target (docs/embedded.md).")


def add_parser(sub) -> None:
    p = sub.add_parser("embedded", help="the float32 observer on a Cortex-M4F under QEMU",
                       description=_HELP)
    p.add_argument("--out", default="build/embedded", help="build directory (both: its "
                   "paper/ and scheduled/ subdirectories)")
    p.add_argument("--observer", choices=["paper", "scheduled", "both"], default="paper",
                   help="which library (paper)")
    p.add_argument("--duration", type=float, default=1600.0, help="run length [s] (1600)")
    p.add_argument("--fault-time", type=float, default=None, help="fault time [s] (paper: "
                   "1500, scheduled: 1200)")
    p.add_argument("--seed", type=int, default=1, help="the study's seed (1)")
    p.add_argument("--states", type=int, default=0, help="the scheduled observer's states: "
                   "0 the full model (108), n its common-basis reduction (32 fits 256 kB)")
    add_common(p)
    p.set_defaults(func=run)


def _paper(args, d: Path) -> dict:
    import numpy as np                                          # lazy: start-up time

    from ..targets.embedded import RECORD, detection_report, paper_run, replay_check  # lazy: start-up time
    t_f = 1500.0 if args.fault_time is None else args.fault_time
    log.info(f"[embedded] the paper observer: a {args.duration:g} s fault run, then QEMU")
    obs, U, Y = paper_run(args.duration, t_f, args.seed)
    res = replay_check(obs, U, Y, d)
    res.update(detection_report(np.fromfile(d / "outputs.bin", dtype=RECORD), obs.dt, t_f))
    return res


def _scheduled(args, d: Path) -> dict:
    import numpy as np                                          # lazy: start-up time

    from ..targets.embedded import RECORD_SCHED, detection_report, replay_check, scheduled_run  # lazy: start-up time
    t_f = 1200.0 if args.fault_time is None else args.fault_time
    log.info(f"[embedded] the scheduled observer: a {args.duration:g} s turbulent fault run, "
             "then QEMU")
    sobs, cus, U, Y = scheduled_run(args.duration, t_f, args.seed, states=args.states)
    res = replay_check(sobs, U, Y, d, cusum=cus, wind0=16.0)
    res.update(detection_report(np.fromfile(d / "outputs.bin", dtype=RECORD_SCHED), sobs.dt, t_f),
               grid_points=len(sobs.winds), states=sobs.n, cusum_threshold_nats=cus.threshold)
    return res


def run(args) -> dict:
    from ..targets.embedded import toolchain_missing  # lazy: start-up time

    why = toolchain_missing()
    if why:
        raise FowtfdError(why)
    check_output(args.out, directory=True)
    both = args.observer == "both"
    results = {}
    if args.observer in ("paper", "both"):
        results["paper"] = _paper(args, Path(args.out) / ("paper" if both else ""))
    if args.observer in ("scheduled", "both"):
        results["scheduled"] = _scheduled(args, Path(args.out) / ("scheduled" if both else ""))
    out = dict(results) if both else dict(results[args.observer])
    ok = all(r["within_target"] and r["alarms_identical"] for r in results.values())
    if not ok:
        out["_exit"] = 1
    return out
