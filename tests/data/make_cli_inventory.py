"""Write ``tests/data/cli_inventory.json``: every command and option of the pre-refactor CLI
(``fowtfd/cli.py`` of commit c6cf154, before ``fowtfd/cli/`` replaced it) with one or more
command lines per option and what each gave then: the parsed namespace and the library calls it
ended in (:mod:`cli_contract_support`).  ``tests/test_cli_contract.py`` replays them on today's
CLI.  Run it on the old tree, from an empty directory:

    git archive c6cf154 | tar -x -C /tmp/base
    cd "$(mktemp -d)" && PYTHONPATH=/tmp/base python /path/to/tests/data/make_cli_inventory.py \\
        > /path/to/tests/data/cli_inventory.json
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))      # tests/

import cli_contract_support as ccs                                 # noqa: E402
import fowtfd.cli as old                                           # noqa: E402

BASE = "c6cf1546c4dffea7f55e0e052da4cdc94dd9731b"

#: valid values of each option (or positional dest), by option string; a tuple key
#: (command words, option) overrides it for one command
SAMPLES = {
    "--pose": ["1,0,0,0,0.01,0"], "--config": ["cfg.toml"], "--wind": ["12"],
    "--seed": ["3"], "--lines": ["1", "2,3"], "--far": ["0.05"], "--theta": ["100"],
    "--healthy-runs": ["2"], "--calibration-runs": ["3"], "--persistence": ["2"],
    "--segments": ["40"], "--grounded": ["200"], "--moordyn-dt": ["0.001"],
    "--turbulence": ["B"], "--turbulence-seed": ["5"], "--ti": ["0.1"],
    "--wind-file": ["box.bts"], "--jobs": ["2"], "--scheduler": ["tcp://127.0.0.1:8786"],
    "--hours": ["2"], "--seeds": ["1"], "--turbulence-winds": ["12,16", "12:16:4"],
    "--schedule-winds": ["8:25:1"], "--turbulence-calibration-runs": ["2"],
    "--target-years": ["2"], "--observer-states": ["32"], "--winds": ["12,16", "12:16:4"],
    "--classes": ["C,B"], "--duration": ["1000"], "--inflows": ["constant"],
    "--drags": ["50,100", "100"], "--isolation-lines": ["1,2"], "--sensors": ["paper"],
    "--window": ["30"], "--size-window": ["120"], "--out": ["outdir"],
    "--tsr": ["2:16:0.5", "3,4,5"], "--pitch-deg": ["-4:32:1"],
    "--panel-size": ["2"], "--panels": ["1000"], "--omega-min": ["0.1"],
    "--omega-max": ["2"], "--omega-step": ["0.05"], "--depth": ["200", "inf"],
    "--hydro": ["{PKG}/data/triplespar_hydro.h5"], "--radiation-r2": ["0.98"],
    "--excitation-r2": ["0.99"], "--hs": ["1.5"], "--tp": ["8"], "--gamma": ["2"],
    "--ident": ["ident.h5"], "--mat": ["l.mat"], "--workers": ["2"],
    "--connect-timeout": ["5"], "--max-in-flight": ["4"], "--report-out": ["rep"],
    "design": ["design.toml"], "dir": ["camp"], "model": ["MODEL.fst"], "file": ["db.h5"],
    (("mooring",), "--fault"): ["1:fairlead", "2:anchor:100"],
    (("simulate",), "--fault"): ["1:fairlead@100", "2:anchor:50@200"],
    (("simulate",), "--duration"): ["300"],
    (("operating-point",), "--wind"): ["12", "4:6:1", "12,14"],
    (("sweep",), "--wind"): ["10,12", "10:12:1"],
    (("rotor", "tables"), "--out"): ["tables.h5"], (("hydro", "compute"), "--out"): ["db2.h5"],
    (("identify",), "--out"): ["id.h5"], (("simulate",), "--out"): ["s.h5"],
    (("linearize",), "--out"): ["l.h5"], (("sweep",), "--out"): ["sw.h5"],
    (("import", "openfast"), "--tsr"): ["2:16:0.5", "3:10:1"],
}

#: what every command line of a command starts with (its required arguments)
REQUIRED = {
    ("operating-point",): ["--wind", "16"], ("hydro", "compute"): ["--out", "db2.h5"],
    ("hydro", "convergence"): ["--out", "conv"], ("identify",): ["--out", "id.h5"],
    ("codegen",): ["--out", "cg"], ("campaign", "run"): ["design.toml", "--out", "camp"],
    ("campaign", "report"): ["camp"], ("import", "openfast"): ["MODEL.fst", "--out", "imp"],
}

#: command lines of several options together, or with options before the study's name
EXTRA = [
    ["mooring", "--pose", "-5,0,0,0,0,0"], ["mooring", "--pose=-5,0,0,0,0,0", "--fault",
                                            "1:fairlead", "--fault", "3:anchor:50"],
    ["study", "--wind", "12", "paper"], ["study", "--out", "x", "--no-plot", "mooring"],
    ["study", "--quick", "isolation"], ["study", "--seeds", "4", "turbulence"],
    ["study", "turbulence", "--hours", "10", "--duration", "1000", "--turbulence-winds", "12,16"],
    ["study", "turbulence", "--hours", "100"],
    ["study", "isolation", "--quick", "--winds", "12,16", "--seeds", "5"],
    ["study", "isolation", "--seeds", "5", "--drags", "100,150", "--inflows", "constant,A"],
    ["study", "paper", "--turbulence", "B", "--observer-wind", "mean"],
    ["study", "paper", "--mooring", "moordyn", "--segments", "40", "--lines", "1,2,3"],
    ["study", "turbulence-baseline", "--winds", "16", "--classes", "B", "--seed", "2"],
    ["simulate", "--turbulence", "B", "--turbulence-seed", "3", "--out", "turb.h5"],
    ["simulate", "--wind-file", "box.bts", "--out", "turb.h5"],
    ["simulate", "--ti", "0.12", "--wind", "14"],
    ["simulate", "--mooring", "moordyn", "--save-lines", "--fault", "1:anchor:150@1500",
     "--out", "md.h5"],
    ["simulate", "--wind", "16", "--hs", "2.66", "--tp", "7.42", "--duration", "1600", "--seed",
     "1", "--fault", "1:fairlead@1500", "--out", "sim.h5"],
    ["operating-point", "--wind", "4:25:1"], ["linearize", "--wind", "16", "--closed-loop"],
    ["campaign", "run", "design.toml", "--out", "camp", "--dry-run"],
]


def _plain_ns(ns, cwd) -> dict:
    return {k: ccs.plain(v, cwd) for k, v in sorted(vars(ns).items()) if k != "func"}


def _leaves(parser, path=()):
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        yield path, parser
        return
    for name, p in subs[0].choices.items():
        yield from _leaves(p, path + (name,))


def _samples(path, action) -> list[list[str]]:
    """The arguments that give ``action`` a value: one list per case."""
    if isinstance(action, argparse._StoreTrueAction):
        return [[action.option_strings[0]]]
    key = action.option_strings[0] if action.option_strings else action.dest
    if action.choices is not None:
        values = list(action.choices)
    else:
        values = SAMPLES.get((path, key)) or SAMPLES.get(key)
        if values is None:
            raise SystemExit(f"no sample value of {' '.join(path)} {key}")
    if not action.option_strings:
        return [[v] for v in values]
    return [[f"{s}={v}"] if v.startswith("-") else [s, v]       # argparse: a value, not an option
            for s in action.option_strings for v in values]


def _cases(parser) -> tuple[list, list]:
    commands, cases = [], []
    for path, p in _leaves(parser):
        options = []
        studies = [None]
        for a in p._actions:
            if isinstance(a, (argparse._HelpAction, argparse._VersionAction)):
                continue
            options.append({"strings": list(a.option_strings), "dest": a.dest,
                            "kind": type(a).__name__, "default": ccs.plain(a.default, ""),
                            "choices": None if a.choices is None else list(a.choices),
                            "required": a.required})
            if path == ("study",) and a.dest == "name":
                studies = list(a.choices)
        commands.append({"command": list(path), "options": options})
        for study in studies:
            head = [*path, *([study] if study else []), *REQUIRED.get(path, [])]
            cases.append({"argv": head, "command": list(path), "option": None, "given": None})
            for a in p._actions:
                if (isinstance(a, (argparse._HelpAction, argparse._VersionAction))
                        or a.dest == "name" and path == ("study",)
                        or a.required or (not a.option_strings and path in REQUIRED)):
                    continue            # in every case already
                for extra in _samples(path, a):
                    cases.append({"argv": [*head, *extra], "command": list(path),
                                  "option": a.dest, "given": extra[0]})
    for argv in EXTRA:
        cases.append({"argv": argv, "command": argv[:1], "option": None, "given": None})
    return commands, cases


def main() -> None:
    cwd = os.getcwd()
    ccs.make_files(cwd)
    parser = old.build_parser()
    commands, cases = _cases(parser)
    heads = {}
    for i, c in enumerate(cases):
        argv = ccs.expand(c["argv"])
        ns = _plain_ns(parser.parse_args(old._join_negative_values(argv)), cwd)
        if c["option"] is None and c["given"] is None and tuple(c["argv"]) not in map(tuple, EXTRA):
            heads[tuple(c["argv"])] = i
            c["namespace"] = ns
        else:                   # what differs from the command's defaults (its head case)
            head = next((h for h in sorted(heads, key=len, reverse=True)
                         if tuple(c["argv"][:len(h)]) == h), None)
            c["head"] = heads[head] if head else None
            base = cases[heads[head]]["namespace"] if head else {}
            c["namespace"] = {k: v for k, v in ns.items() if base.get(k, ns) != v}
        c.update(ccs.record(old.main, argv + ["--json"], cwd))
    lines = [json.dumps(c) for c in cases]
    sys.stdout.write(json.dumps({
        "generated_from": f"fowtfd/cli.py of {BASE}", "generator":
        "tests/data/make_cli_inventory.py", "files": list(ccs.FILES),
        "commands": commands}, indent=1)[:-2]
        + ',\n "cases": [\n' + ",\n".join(lines) + "\n ]\n}\n")


if __name__ == "__main__":
    main()
