"""Benchmark: an OpenFAST deck to a detection table, cold (issue 19).  Prints one JSON object.

What a user runs, as subprocesses of the installed CLI: ``fowtfd import openfast DECK.fst --out
DIR --json``, then ``fowtfd study paper --config DIR/fowtfd.toml --out P --json`` with a fresh,
empty ``FOWTFD_CACHE`` (so that the identification is fitted and the plant and the observer are
compiled, as on a new machine).  The deck is the repository's copy of the IEA 15 MW / VolturnUS-S
(``tests/data/iea15mw``; ``--deck`` for another).  Reported: the wall time of each command, the
study's detection times, false alarms, VAF and its C-observer check.  Target: the study in under
3 minutes.

Run: ``.venv/bin/python benchmarks/bench_import_study.py`` (about 1 minute on 2 cores).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DECK = (Path(__file__).resolve().parents[1] / "tests/data/iea15mw/OpenFAST/"
        "IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi.fst")
FOWTFD = [str(Path(sys.executable).with_name("fowtfd"))]      # the installed command


def _timed(cmd, env) -> tuple[dict, float]:
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(map(str, cmd))} failed:\n{proc.stderr[-2000:]}")
    return json.loads(proc.stdout), wall


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--deck", default=str(DECK), help="the .fst (default: the repository's copy)")
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, FOWTFD_CACHE=str(Path(tmp) / "cache"))
        imp, t_imp = _timed([*FOWTFD, "import", "openfast", a.deck, "--out",
                             str(Path(tmp) / "deck"), "--json"], env)
        s, t_study = _timed([*FOWTFD, "study", "paper", "--config", imp["config"], "--out",
                             str(Path(tmp) / "paper"), "--no-plot", "--json"], env)
    return {"deck": a.deck, "import_wall_s": t_imp, "study_paper_cold_wall_s": t_study,
            "target_s": 180.0, "met": t_study < 180.0,
            "detection_s": [c["detection_time_s"] for c in s["load_cases"]],
            "false_alarms_before_fault": [c["false_alarms_before_fault"]
                                          for c in s["load_cases"]],
            "healthy_false_alarms": s["healthy"]["false_alarms"],
            "vaf_percent": s["vaf_percent"], "c_observer": s["c_observer"],
            "observer_states": s["observer_states"], "preview_s": s["delay_s"],
            "import_warnings": len(imp["warnings"])}


if __name__ == "__main__":
    print(json.dumps(main()))
